//! Synthesis: `cargo bench --bench synth` runs `regusc synth`'s search on all eight Karel tasks, with
//! every strategy of the paper's Table 1, and writes a Markdown table (`bench/synth.md` unless
//! `--out FILE` says otherwise; `--budget SECS` bounds each cell, default 60; `--tasks a,b` and
//! `--strategies x,y` pick rows).
//!
//! ReGuS rows run the command line's defaults: held-out validation on 1000 seeds and rounds that
//! add a failing held-out seed. The ablation rows search the same five seeds and are validated the
//! same way, but get no rounds: they answer how fast a strategy reaches a full-reward program.
//! The paper's Table 1 (Python, the authors' machine) and the artifact rebuilt on a 2-core machine
//! like ours are copied beside them for orientation; they were not measured in this run.

use regusc::karel::{self, Task};
use regusc::synth::{self, Strategy};
use std::fmt::Write;
use std::time::{Duration, Instant};

const STRATEGIES: [(&str, Strategy); 5] = [
    ("regus", Strategy::Regus),
    ("enum-s+prog", Strategy::EnumSProg),
    ("sket+enum-r", Strategy::SketEnumR),
    ("enum-r", Strategy::EnumR),
    ("enum-s", Strategy::EnumS),
];

/// Paper Table 1 (ReGuS, EnumS+ReGuS_Prog, EnumS rows) and the artifact rebuilt here, in seconds.
fn reference(task: Task, strategy: Strategy) -> &'static str {
    use Task::*;
    match (strategy, task) {
        (Strategy::Regus, StairClimber) => "22.02 / 90",
        (Strategy::Regus, FourCorners) => "3.52 / 1.3",
        (Strategy::Regus, TopOff) => "2.85 / 1.4",
        (Strategy::Regus, Maze) => "124.83 / 232",
        (Strategy::Regus, CleanHouse) => "537.67 / 743",
        (Strategy::Regus, Harvester) => "171.38 / 452",
        (Strategy::Regus, DoorKey) => "2623.51 / –",
        (Strategy::Regus, Seeder) => "259.54 / 801",
        (Strategy::EnumSProg, StairClimber) => "20.13",
        (Strategy::EnumSProg, FourCorners) => "3.76",
        (Strategy::EnumSProg, TopOff) => "3.10",
        (Strategy::EnumSProg, Maze) => "135.04",
        (Strategy::EnumSProg, CleanHouse) => "890.12",
        (Strategy::EnumSProg, Harvester) => "1262.79",
        (Strategy::EnumSProg, DoorKey) => "> 7200",
        (Strategy::EnumSProg, Seeder) => "1599.97",
        (Strategy::EnumS, FourCorners) => "1170.82",
        (Strategy::EnumS, TopOff) => "1609.06",
        (Strategy::EnumS, Maze) => "3611.09",
        (Strategy::EnumS, _) => "> 7200",
        _ => "",
    }
}

struct Args {
    out: String,
    budget: f64,
    tasks: Vec<Task>,
    strategies: Vec<(&'static str, Strategy)>,
    /// Run one cell and print its row (the benchmark runs each cell in a process of its own, so
    /// that no cell pays for the memory an earlier one left behind).
    cell: bool,
}

fn args() -> Args {
    let mut a = Args {
        out: "bench/synth.md".to_string(),
        budget: 60.0,
        tasks: Task::ALL.to_vec(),
        strategies: STRATEGIES.to_vec(),
        cell: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        match flag.as_str() {
            "--out" => a.out = it.next().unwrap_or(a.out),
            "--budget" => a.budget = it.next().and_then(|b| b.parse().ok()).unwrap_or(a.budget),
            "--tasks" => {
                let names = it.next().unwrap_or_default();
                a.tasks = names.split(',').filter_map(Task::from_name).collect();
            }
            "--strategies" => {
                let names = it.next().unwrap_or_default();
                a.strategies = STRATEGIES
                    .iter()
                    .copied()
                    .filter(|(n, _)| names.split(',').any(|x| x == *n))
                    .collect();
            }
            "--cell" => a.cell = true,
            _ => {} // `cargo bench` passes `--bench`.
        }
    }
    a
}

/// One cell of the table: a row.
fn cell(task: Task, name: &str, strategy: Strategy, budget: f64) -> String {
    let vocab = karel::synth::vocabulary();
    let make = karel::synth::environment(task);
    let validate = karel::synth::validator(task);
    let mut cfg = karel::synth::config(task);
    cfg.strategy = strategy;
    cfg.timeout = Some(Duration::from_secs_f64(budget));
    if strategy != Strategy::Regus {
        cfg.rounds = 1;
    }
    let r = synth::synthesize(&vocab, &karel::KAREL, &make, &validate, &cfg, &mut |_| {});
    let rate = r.validation.as_ref().map(|v| v.success_rate);
    let held = rate.map_or("–".to_string(), |s| format!("{:.1}%", s * 100.0));
    let found = match (&r.source, rate, r.timed_out) {
        (Some(_), Some(s), _) if s >= 1.0 => "yes",
        (Some(_), _, _) => "not general",
        (None, _, true) => "timeout",
        (None, _, false) => "budget",
    };
    let seconds = if found == "yes" {
        format!("{:.3}", r.elapsed.as_secs_f64())
    } else {
        format!("> {:.0}", r.elapsed.as_secs_f64())
    };
    format!(
        "| {} | {name} | {found} | {seconds} | {} | {} | {} | {} | {held} | {} |",
        task.name(),
        r.rounds,
        r.rollouts,
        r.counters.programs,
        r.counters.env_steps,
        reference(task, strategy)
    )
}

fn main() {
    let a = args();
    if a.cell {
        for &task in &a.tasks {
            for &(name, strategy) in &a.strategies {
                println!("{}", cell(task, name, strategy, a.budget));
            }
        }
        return;
    }
    let exe = std::env::current_exe().expect("the benchmark's own path");
    let started = Instant::now();
    let mut table = String::new();
    let _ = writeln!(
        table,
        "| task | strategy | found | seconds | rounds | rollouts | programs | env steps | held-out success | paper / artifact (s) |"
    );
    let _ = writeln!(table, "|---|---|---|---:|---:|---:|---:|---:|---:|---|");
    for &task in &a.tasks {
        for &(name, _) in &a.strategies {
            let out = std::process::Command::new(&exe)
                .args(["--cell", "--tasks", task.name(), "--strategies", name])
                .args(["--budget", &a.budget.to_string()])
                .output();
            let row = match out {
                Ok(o) if o.status.success() => {
                    String::from_utf8_lossy(&o.stdout).trim().to_string()
                }
                _ => format!("| {} | {name} | crashed | | | | | | | |", task.name()),
            };
            println!("{row}");
            let _ = writeln!(table, "{row}");
        }
    }
    let threads = rayon::current_num_threads();
    let text = format!(
        "# `regusc synth` on the eight Karel tasks\n\n\
         Written by `cargo bench --bench synth -- --budget {}` (release build, search seed 0, {threads} \
         threads, {:.0} s in all). Each cell has a budget of {} s. ReGuS runs the command line's \
         defaults, with rounds of held-out validation (1000 seeds); the ablations search once. \
         Each cell runs in a process of its own. `found` is `yes` for a program of reward 1 on the \
         search seeds that also succeeds on every held-out seed (100000..101000, leaving out any \
         that joined the search seeds), `not general` when it fails some, `timeout`/`budget` when \
         none was found; `seconds` is the time to it (`>` the time spent otherwise); `held-out \
         success` is the kept program's. The last column is the paper's Table 1 (Python, the \
         authors' machine) and the artifact rebuilt on a 2-core machine like ours; not measured here.\n\n{table}",
        a.budget,
        started.elapsed().as_secs_f64(),
        a.budget
    );
    if let Some(dir) = std::path::Path::new(&a.out).parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    // What follows the marker in the file is written by hand (the per-task settings and what
    // each does), and kept.
    const KEPT: &str = "<!-- kept: written by hand, not by this benchmark -->";
    let kept = std::fs::read_to_string(&a.out)
        .ok()
        .and_then(|old| old.find(KEPT).map(|i| old[i..].to_string()));
    let text = match kept {
        Some(k) => format!("{text}\n{k}"),
        None => text,
    };
    match std::fs::write(&a.out, text) {
        Ok(()) => println!("\nwrote {}", a.out),
        Err(e) => eprintln!("cannot write {}: {e}", a.out),
    }
}
