//! Synthesis: `cargo bench --bench synth` prints, per Karel task, the time `regusc synth` takes with its
//! default settings (search seed 0), what it evaluated, and how well the program generalizes.
//!
//! The paper's Table 1 (Python, the authors' machine) and the artifact rebuilt on a 2-core machine like
//! ours are printed beside it for orientation; they were not measured in this run.

use rayon::prelude::*;
use regusc::domain::Domain;
use regusc::karel::{Karel, Task, KAREL};
use regusc::session::Session;
use regusc::synth::{self, Config, Strategy, Vocabulary};

fn main() {
    let mut s = Session::with_env("karel");
    let id = s.add_source("empty.regus", "");
    let decls = s.compile(id).program.expect("empty program").declarations;
    let vocab = Vocabulary::new(&decls, &KAREL);
    println!("regusc synth, Karel, search seed 0, default settings (release build)\n");
    println!(
        "{:<13} {:>7} {:>9} {:>10} {:>12} {:>8} {:>9}   {:>10} {:>10}",
        "task",
        "found",
        "seconds",
        "programs",
        "env steps",
        "rounds",
        "held-out",
        "paper (s)",
        "artifact"
    );
    // Paper Table 1 (ReGuS row) and the artifact rebuilt here (spec/synthesis.md), in seconds.
    let reference = [
        (Task::FourCorners, "3.52", "1.3"),
        (Task::TopOff, "2.85", "1.4"),
        (Task::StairClimber, "22.02", "90"),
        (Task::Maze, "124.83", "232"),
        (Task::CleanHouse, "537.67", "743"),
        (Task::Harvester, "171.38", "452"),
        (Task::Seeder, "259.54", "801"),
        (Task::DoorKey, "2623.51", "-"),
    ];
    for (task, paper, artifact) in reference {
        let make = |seed: u64| {
            let mut k = Karel::new(task);
            k.reset_seed(seed);
            k
        };
        let validate = |source: &str, seeds: std::ops::Range<u64>| -> Vec<f64> {
            let mut s = Session::with_env("karel");
            let id = s.add_source("synthesized.regus", source);
            let p = s.compile(id).program.expect("synthesized programs compile");
            seeds
                .into_par_iter()
                .map(|seed| {
                    regusc::eval::run(&p, &mut make(seed), regusc::eval::Limits::default()).reward
                })
                .collect()
        };
        let hard = matches!(task, Task::Seeder | Task::DoorKey);
        let mut cfg = Config {
            seeds: if task == Task::Harvester { 1 } else { 5 },
            timeout: Some(std::time::Duration::from_secs(if hard { 120 } else { 60 })),
            ..Config::default()
        };
        if task == Task::DoorKey {
            cfg.sub_goals = vec![0.5];
        }
        if hard {
            cfg.params.lambda = 0.2;
            cfg.params.pops = 600;
            cfg.params.pops_multi_loop = 3500;
        }
        let r = synth::synthesize(&vocab, &KAREL, &make, &validate, &cfg, &mut |_| {});
        let held = r.validation.as_ref().map_or("-".to_string(), |v| {
            format!("{:.1}%", v.success_rate * 100.0)
        });
        println!(
            "{:<13} {:>7} {:>9.3} {:>10} {:>12} {:>8} {:>9}   {:>10} {:>10}",
            task.name(),
            if r.source.is_some() { "yes" } else { "no" },
            r.elapsed.as_secs_f64(),
            r.counters.programs,
            r.counters.env_steps,
            r.rounds,
            held,
            paper,
            artifact
        );
    }

    // The ablations of Table 1: each strategy, 30 s at most, one round, search seed 0.
    println!("\nthe ablations of the paper's Table 1 (seconds to a program on the 5 search seeds; 30 s budget)\n");
    let strategies = [
        ("regus", Strategy::Regus),
        ("enum-s+prog", Strategy::EnumSProg),
        ("sket+enum-r", Strategy::SketEnumR),
        ("enum-r", Strategy::EnumR),
        ("enum-s", Strategy::EnumS),
    ];
    print!("{:<13}", "strategy");
    let tasks = [
        Task::FourCorners,
        Task::TopOff,
        Task::StairClimber,
        Task::Maze,
        Task::CleanHouse,
    ];
    for t in tasks {
        print!(" {:>13}", t.name());
    }
    println!();
    for (name, strategy) in strategies {
        print!("{name:<13}");
        for task in tasks {
            let make = |seed: u64| {
                let mut k = Karel::new(task);
                k.reset_seed(seed);
                k
            };
            // No held-out validation in this table (`holdout: 0`): only the time to a program counts.
            let validate = |_: &str, _: std::ops::Range<u64>| -> Vec<f64> { Vec::new() };
            let cfg = Config {
                strategy,
                rounds: 1,
                holdout: 0,
                timeout: Some(std::time::Duration::from_secs(30)),
                ..Config::default()
            };
            let r = synth::synthesize(&vocab, &KAREL, &make, &validate, &cfg, &mut |_| {});
            let cell = if r.source.is_some() {
                format!("{:.3}", r.elapsed.as_secs_f64())
            } else {
                ">30".to_string()
            };
            print!(" {cell:>13}");
        }
        println!();
    }
}
