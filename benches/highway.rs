//! Highway figures: `cargo bench --bench highway` prints Markdown tables (the README and
//! `bench/highway.md` quote them).
//!
//! - Throughput: episodes and skills per second of `eval` on one thread and on all, the parallel
//!   speedup against one thread, measured in the same run.
//! - The paper's predicate-threshold ablation (Sec. 5.4): the TTC horizon of `frontIsClear()`,
//!   `leftIsClear()` and `rightIsClear()` at 2, 3 (the artifact's) and 4 one-second bins, for the
//!   library's programs and for a synthesis with the default settings under each horizon. Pass
//!   `--no-synth` to leave the synthesis out.

use rayon::prelude::*;
use regusc::domain::Domain;
use regusc::domains::highway::{self, Highway, Task};
use regusc::eval::{self, Limits};
use regusc::session::Session;
use regusc::synth::{self, Vocabulary};
use std::time::{Duration, Instant};

const PROGRAMS: [&str; 5] = ["artifact", "cautious", "idle", "rightFaster", ""];

fn path(label: &str) -> String {
    if label.is_empty() {
        "programs/highway/highway.regus".into()
    } else {
        format!("programs/highway/highway.{label}.regus")
    }
}

fn compile(path: &str) -> regusc::ir::Program {
    let mut s = Session::with_env("highway");
    let id = s
        .add_path(std::path::Path::new(path))
        .expect("program file");
    s.compile(id).program.expect("library program compiles")
}

fn mean_and_survival(
    p: &regusc::ir::Program,
    task: Task,
    bins: usize,
    seeds: std::ops::Range<u64>,
) -> (f64, f64) {
    let rs: Vec<f64> = seeds
        .into_par_iter()
        .map_init(
            || Highway::new(task).with_ttc_bins(bins),
            |h, s| {
                h.reset_seed(s);
                eval::run(p, h, Limits::default()).reward
            },
        )
        .collect();
    let n = rs.len() as f64;
    (
        rs.iter().sum::<f64>() / n,
        rs.iter().filter(|r| **r >= 0.0).count() as f64 / n,
    )
}

/// Best-of-three episodes per second over seeds `0..n`.
fn episodes_per_second(p: &regusc::ir::Program, task: Task, threads: usize) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    let mut best = 0.0f64;
    for _ in 0..3 {
        let start = Instant::now();
        let mut n = 0u64;
        while start.elapsed() < Duration::from_millis(700) {
            pool.install(|| {
                (0..200u64).into_par_iter().for_each_init(
                    || Highway::new(task),
                    |h, s| {
                        h.reset_seed(n + s);
                        eval::run(p, h, Limits::default());
                    },
                )
            });
            n += 200;
        }
        best = best.max(n as f64 / start.elapsed().as_secs_f64());
    }
    best
}

fn main() {
    let synth_too = !std::env::args().any(|a| a == "--no-synth");
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let artifact = compile(&path("artifact"));
    println!(
        "## Throughput (`regusc eval`'s loop, the artifact's program, 30 skills an episode)\n"
    );
    println!("| task | episodes/s, 1 thread | skills/s, 1 thread | {threads} threads | speedup |");
    println!("|---|---:|---:|---:|---:|");
    for task in Task::ALL {
        let one = episodes_per_second(&artifact, task, 1);
        let all = episodes_per_second(&artifact, task, threads);
        println!(
            "| {} | {one:.0} | {:.0} | {all:.0} | {:.2}x |",
            task.name(),
            one * 30.0,
            all / one
        );
    }
    println!("\n## Predicate threshold (TTC bins), programs on seeds 0..1000: mean reward (no-crash rate)\n");
    println!("| program | task | 2 bins | 3 bins | 4 bins |");
    println!("|---|---|---:|---:|---:|");
    for label in PROGRAMS {
        let p = compile(&path(label));
        for task in Task::ALL {
            let cells: Vec<String> = [2, 3, 4]
                .iter()
                .map(|&b| {
                    let (m, s) = mean_and_survival(&p, task, b, 0..1000);
                    format!("{m:.2} ({:.1}%)", s * 100.0)
                })
                .collect();
            let name = if label.is_empty() {
                "synthesized"
            } else {
                label
            };
            println!("| {name} | {} | {} |", task.name(), cells.join(" | "));
        }
    }
    if !synth_too {
        return;
    }
    println!(
        "\n## Predicate threshold, synthesis (`synth --env highway --task highway` defaults)\n"
    );
    println!(
        "| bins | s | search mean | highway, held-out 100000..101000 | highwaySparse, held-out |"
    );
    println!("|---:|---:|---:|---:|---:|");
    let mut s = Session::with_env("highway");
    let id = s.add_source("<decls>", "");
    let decls = s.compile(id).program.expect("declarations").declarations;
    let vocab = Vocabulary::new(&decls, &highway::HIGHWAY);
    for bins in [2usize, 3, 4] {
        let cfg = highway::synth::config(Task::Highway);
        let make = |seed: u64| highway::synth::start(Task::Highway, seed).with_ttc_bins(bins);
        let validate = |src: &str, seeds: std::ops::Range<u64>| {
            synth::validate(Session::with_env("highway"), src, seeds, &|| {
                Highway::new(Task::Highway).with_ttc_bins(bins)
            })
        };
        let r = synth::synthesize(
            &vocab,
            &highway::HIGHWAY,
            &make,
            &validate,
            &cfg,
            &mut |_| {},
        );
        let Some(src) = r.source else {
            println!("| {bins} | {:.1} | none | | |", r.elapsed.as_secs_f64());
            continue;
        };
        let mut s = Session::with_env("highway");
        let id = s.add_source("<found>", &src);
        let p = s.compile(id).program.expect("synthesized program compiles");
        let (dense, ds) = mean_and_survival(&p, Task::Highway, bins, 100_000..101_000);
        let (sparse, ss) = mean_and_survival(&p, Task::HighwaySparse, bins, 100_000..101_000);
        println!(
            "| {bins} | {:.1} | {:.3} | {dense:.2} ({:.1}%) | {sparse:.2} ({:.1}%) |",
            r.elapsed.as_secs_f64(),
            r.search_reward,
            ds * 100.0,
            ss * 100.0
        );
    }
}
