//! Karel throughput: `cargo bench --bench karel` prints a table.
//!
//! Figures are reported against baselines measured in the same run: the interpreter against the domain
//! driven directly (its overhead), and parallel evaluation against one thread (its speedup). Each figure
//! is the best of three timed rounds of about half a second.

use rayon::prelude::*;
use regusc::domain::Domain;
use regusc::eval::{self, Limits};
use regusc::karel::{Karel, Task, KAREL};
use regusc::session::Session;
use std::time::{Duration, Instant};

fn compile(path: &str) -> regusc::ir::Program {
    let mut s = Session::with_env("karel");
    let id = s
        .add_path(std::path::Path::new(path))
        .expect("program file");
    let c = s.compile(id);
    c.program.expect("library program compiles")
}

/// Best-of-three rate (units per second) of `f`, which returns how many units it did.
fn rate(mut f: impl FnMut() -> u64) -> f64 {
    let mut best = 0.0f64;
    for _ in 0..3 {
        let start = Instant::now();
        let mut units = 0u64;
        while start.elapsed() < Duration::from_millis(500) {
            units += f();
        }
        best = best.max(units as f64 / start.elapsed().as_secs_f64());
    }
    best
}

fn main() {
    // Baseline: the harvester's own sweep driven straight through the Domain trait, no interpreter.
    let (mv, left, right, pick) = (
        KAREL.skill_id("move").expect("move"),
        KAREL.skill_id("turnLeft").expect("turnLeft"),
        KAREL.skill_id("turnRight").expect("turnRight"),
        KAREL.skill_id("pickUp").expect("pickUp"),
    );
    let front = KAREL.predicate_id("frontIsClear").expect("frontIsClear");
    let mut k = Karel::new(Task::Harvester);
    let direct = rate(|| {
        k.reset_seed(0);
        let mut n = 0;
        let mut row = 0;
        while k.status().is_none() && row < 10 {
            while k.predicate(front, &[]) {
                k.skill(pick, &[0]);
                k.skill(mv, &[]);
                n += 2;
            }
            k.skill(pick, &[0]);
            let turn = if row % 2 == 0 { left } else { right };
            k.skill(turn, &[]);
            k.skill(mv, &[]);
            k.skill(turn, &[]);
            n += 4;
            row += 1;
        }
        n
    });

    let harvester = compile("programs/karel/harvester.regus");
    let mut k = Karel::new(Task::Harvester);
    let interp = rate(|| {
        k.reset_seed(0);
        eval::run(&harvester, &mut k, Limits::default()).skills
    });

    println!("Karel throughput (release build, one core unless noted)\n");
    println!("{:<52} {:>14}", "measure", "figure");
    println!(
        "{:<52} {:>12.1} M",
        "harvester sweep, domain driven directly (skills/s)",
        direct / 1e6
    );
    println!(
        "{:<52} {:>12.1} M",
        "harvester.regus through the interpreter (skills/s)",
        interp / 1e6
    );
    println!(
        "{:<52} {:>13.2}x",
        "  interpreter / direct",
        interp / direct
    );

    println!("\nwhole episodes per task, library programs, seeds cycling 0..1000 (one core)\n");
    println!(
        "{:<16} {:>12} {:>14} {:>14} {:>10}",
        "task", "episodes/s", "skills/s", "fuel steps/s", "skills/ep"
    );
    for task in Task::ALL {
        let program = compile(&format!("programs/karel/{}.regus", task.name()));
        let mut k = Karel::new(task);
        let mut seed = 0u64;
        let (mut skills, mut fuel, mut episodes) = (0u64, 0u64, 0u64);
        let eps = rate(|| {
            let mut n = 0;
            for _ in 0..64 {
                k.reset_seed(seed % 1000);
                seed += 1;
                let o = eval::run(&program, &mut k, Limits::default());
                skills += o.skills;
                fuel += o.steps;
                episodes += 1;
                n += 1;
            }
            n
        });
        let per_ep = skills as f64 / episodes as f64;
        println!(
            "{:<16} {:>12.0} {:>12.1} M {:>12.1} M {:>10.1}",
            task.name(),
            eps,
            eps * per_ep / 1e6,
            eps * (fuel as f64 / episodes as f64) / 1e6,
            per_ep
        );
    }

    // Parallel evaluation: cleanHouse (the longest episodes) on seeds 0..1000, one thread vs all.
    let program = compile("programs/karel/cleanHouse.regus");
    let run_all = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        rate(|| {
            pool.install(|| {
                (0..1000u64)
                    .into_par_iter()
                    .map_init(
                        || Karel::new(Task::CleanHouse),
                        |k, s| {
                            k.reset_seed(s);
                            eval::run(&program, k, Limits::default()).reward
                        },
                    )
                    .sum::<f64>();
            });
            1000
        })
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let one = run_all(1);
    let all = run_all(cores);
    println!("\nregusc eval, cleanHouse on seeds 0..1000 (episodes/s)\n");
    println!("{:<52} {:>14.0}", "1 thread", one);
    println!("{:<52} {:>14.0}", format!("{cores} threads"), all);
    println!("{:<52} {:>13.2}x", "  speedup", all / one);
}
