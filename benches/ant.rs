//! Ant figures: `cargo bench --bench ant` prints Markdown tables (`bench/ant.md` quotes them).
//!
//! - Throughput: moves per second of the robot alone (one control step: noise, the rapier2d
//!   sweep) and of whole `eval` episodes of the library programs on one thread, per maze.
//! - Success per maze of every library program on seeds 0..1000, with the mean number of moves
//!   of the episodes that reach the goal (the calibration's check: how much of the 800 moves of
//!   fuel a maze takes).
//! - The quadruped (`--body quadruped`): physics steps per second on one thread, the wall time of
//!   one 800-move episode against the planar robot's in the same run, and allocations per move
//!   (resets left out: a reset builds the rapier3d world). `--quadruped` prints this section only.
//! - Synthesis: the wall time of each stage of `programs/ant/curriculum.json` (run through the
//!   binary, which must be built: `cargo build --release`). Pass `--no-synth` to leave it out.

use rayon::prelude::*;
use regusc::domain::{Domain, Termination};
use regusc::domains::ant::{quadruped, sim, Ant, BodyKind, Heading, Task};
use regusc::eval::{self, Limits};
use regusc::session::Session;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Counts the allocations of this process (to report allocations per move).
struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: forwarded to the system allocator with the caller's layout.
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` was allocated by `alloc` above with this layout.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations per move: `n` moves of `p` on `task` (episodes from seed 0), reset included.
fn allocations_per_move(p: &regusc::ir::Program, task: Task) -> f64 {
    let mut a = Ant::new(task);
    let mut moves = 0u64;
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for seed in 0..20 {
        a.reset_seed(seed);
        moves += eval::run(p, &mut a, Limits::default()).steps;
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / moves.max(1) as f64
}

fn compile(path: &str) -> regusc::ir::Program {
    let mut s = Session::with_env("ant");
    let id = s
        .add_path(std::path::Path::new(path))
        .expect("program file");
    s.compile(id).program.expect("library program compiles")
}

fn library() -> Vec<String> {
    let mut files: Vec<String> = std::fs::read_dir("programs/ant")
        .expect("programs/ant")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "regus"))
        .map(|p| p.display().to_string())
        .collect();
    files.sort();
    files
}

/// Best of three: robot steps per second, back and forth along a corridor of `task`.
fn robot_steps_per_second(task: Task) -> f64 {
    let ant = Ant::new(task);
    let scene = sim::Scene::new(&ant.maze().walls);
    let (x, y) = ant.start();
    let mut best = 0.0f64;
    for round in 0..3 {
        let mut r = sim::Robot::new(x, y, round, 1.0);
        let start = Instant::now();
        let mut n = 0u64;
        while start.elapsed() < Duration::from_millis(500) {
            for k in 0..1000 {
                // Into the walls half of the time: sweeps that hit and slide.
                let h = if (k / 100) % 2 == 0 {
                    Heading::NegY
                } else {
                    Heading::PosY
                };
                r.step(h, &scene);
            }
            n += 1000;
        }
        best = best.max(n as f64 / start.elapsed().as_secs_f64());
    }
    best
}

/// Best of three: moves per second of whole episodes of `p` on one thread.
fn episode_moves_per_second(p: &regusc::ir::Program, task: Task) -> f64 {
    let mut best = 0.0f64;
    let mut a = Ant::new(task);
    for round in 0..3u64 {
        let start = Instant::now();
        let mut moves = 0u64;
        let mut seed = round * 100_000;
        while start.elapsed() < Duration::from_millis(700) {
            a.reset_seed(seed);
            moves += eval::run(p, &mut a, Limits::default()).steps;
            seed += 1;
        }
        best = best.max(moves as f64 / start.elapsed().as_secs_f64());
    }
    best
}

/// Best of three rounds of a second: (physics steps per second, seconds per 800 moves,
/// allocations per move) of `body` running `p` on `task`'s seeds with a fuel of 800 (the
/// planar robot's episodes end at the goal: its time is per move, times 800).
fn body_figures(p: &regusc::ir::Program, task: Task, body: BodyKind) -> (f64, f64, f64) {
    let mut a = Ant::new(task).with_body(body);
    a.set_fuel(800);
    let (mut best_steps, mut best_episode, mut allocs) = (0.0f64, f64::MAX, 0.0f64);
    for round in 0..3u64 {
        let mut moves = 0u64;
        let mut secs = 0.0;
        let mut episodes = 0u64;
        let mut seed = round * 1000;
        while secs < 1.0 {
            a.reset_seed(seed);
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            let start = Instant::now();
            let o = eval::run(p, &mut a, Limits::default());
            secs += start.elapsed().as_secs_f64();
            let after = ALLOCATIONS.load(Ordering::Relaxed);
            allocs = allocs.max((after - before) as f64 / o.steps.max(1) as f64);
            moves += o.steps;
            episodes += 1;
            seed += 1;
        }
        let steps = quadruped::FRAME_SKIP * quadruped::Gait::DEFAULT.substeps;
        best_steps = best_steps.max((moves * steps as u64) as f64 / secs);
        best_episode = best_episode.min(secs / moves as f64 * 800.0);
        let _ = episodes;
    }
    (best_steps, best_episode, allocs)
}

fn quadruped_section() {
    println!("## The quadruped (release, one thread)\n");
    println!("Episodes of `antS.regus` (fuel 800; both bodies' episodes end at the goal): the wall time per move times 800 (the interpreter and the predicates included, resets not), and the planar robot's in the same run. A quadruped move is 5 physics steps of 0.03 s, each 3 rapier steps of 0.01 s.\n");
    println!("| maze | quadruped rapier steps/s | quadruped s per 800-move episode | planar s per 800 moves | ratio | allocations per move (quadruped, resets excluded) |");
    println!("|---|---:|---:|---:|---:|---:|");
    let p = compile("programs/ant/antS.regus");
    for task in Task::ALL {
        let (steps, ep, allocs) = body_figures(&p, task, BodyKind::Quadruped);
        let (_, planar, _) = body_figures(&p, task, BodyKind::Planar);
        println!(
            "| {} | {:.0} | {:.3} | {:.5} | {:.0}× | {:.3} |",
            task.name(),
            steps,
            ep,
            planar,
            ep / planar,
            allocs
        );
    }
    println!();
}

fn main() {
    let no_synth = std::env::args().any(|a| a == "--no-synth");
    if std::env::args().any(|a| a == "--quadruped") {
        quadruped_section();
        return;
    }
    quadruped_section();
    let files = library();
    println!("## Throughput (release, one thread)\n");
    println!("| maze | robot steps/s | episode moves/s (`antS.regus`) | allocations per move (20 episodes, resets included) |");
    println!("|---|---:|---:|---:|");
    let s_prog = compile("programs/ant/antS.regus");
    for task in Task::ALL {
        println!(
            "| {} | {:.0} | {:.0} | {:.3} |",
            task.name(),
            robot_steps_per_second(task),
            episode_moves_per_second(&s_prog, task),
            allocations_per_move(&s_prog, task)
        );
    }
    println!("\n## Success on seeds 0..1000 (front threshold 1.2, fuel 800)\n");
    println!("| program | maze | success | mean moves to the goal | max | terminated by |");
    println!("|---|---|---:|---:|---:|---|");
    for f in &files {
        let p = compile(f);
        for task in Task::ALL {
            let outcomes: Vec<eval::Outcome> = (0..1000u64)
                .into_par_iter()
                .map_init(
                    || Ant::new(task),
                    |a, s| {
                        a.reset_seed(s);
                        eval::run(&p, a, Limits::default())
                    },
                )
                .collect();
            let goals: Vec<u64> = outcomes
                .iter()
                .filter(|o| o.terminated_by == Termination::Goal)
                .map(|o| o.steps)
                .collect();
            let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
            for o in &outcomes {
                *counts.entry(o.terminated_by.as_str()).or_default() += 1;
            }
            let ends = counts
                .iter()
                .map(|(k, v)| format!("{k} {v}"))
                .collect::<Vec<_>>()
                .join(", ");
            let mean = if goals.is_empty() {
                "–".to_string()
            } else {
                format!(
                    "{:.0}",
                    goals.iter().sum::<u64>() as f64 / goals.len() as f64
                )
            };
            println!(
                "| {} | {} | {:.1}% | {} | {} | {} |",
                f.trim_start_matches("programs/ant/"),
                task.name(),
                goals.len() as f64 / 10.0,
                mean,
                goals.iter().max().map_or("–".into(), |m| m.to_string()),
                ends
            );
        }
    }
    if no_synth {
        return;
    }
    println!("\n## Synthesis: `regusc curriculum programs/ant/curriculum.json`\n");
    let out = std::env::temp_dir().join(format!("regusc-ant-bench-{}", std::process::id()));
    let started = Instant::now();
    let o = std::process::Command::new("target/release/regusc")
        .args([
            "curriculum",
            "programs/ant/curriculum.json",
            "--fresh",
            "--format",
            "json",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("target/release/regusc (cargo build --release)");
    let wall = started.elapsed().as_secs_f64();
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    println!("| stage | status | search seconds | programs evaluated | environment steps | success on 1..1000 |");
    println!("|---|---|---:|---:|---:|---:|");
    for t in v["tasks"].as_array().into_iter().flatten() {
        println!(
            "| {} | {} | {:.2} | {} | {} | {:.1}% |",
            t["task"].as_str().unwrap_or("?"),
            t["status"].as_str().unwrap_or("?"),
            t["seconds"].as_f64().unwrap_or(0.0),
            t["programs_evaluated"],
            t["environment_steps"],
            t["success_rate"].as_f64().unwrap_or(0.0) * 100.0
        );
    }
    println!(
        "\nThe whole command (validations on 1000 seeds and the header figures included): {wall:.1} s."
    );
    let _ = std::fs::remove_dir_all(&out);
}
