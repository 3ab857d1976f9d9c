//! `regusc synth`: synthesize a program for a task from its rewards.

use super::env::Env;
use super::run::{new_env, required_task, unknown_env, Overrides};
use super::{print_plain, Ctx, Format};
use crate::diag::Diagnostic;
use crate::session::Session;
use crate::synth::curve::Curve;
use crate::synth::{self, Config, Synthesis, Vocabulary};
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

#[derive(clap::Args, Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SynthArgs {
    /// The environment.
    #[arg(long, default_value = "karel")]
    pub env: String,
    /// The robot's body, for domains that have several (ant: `planar`, the default, or
    /// `quadruped`; fetch: the gripper, `rapier`, the default, or `mujoco`, MuJoCo's fingers): the search and the validation run with it.
    #[arg(long, value_name = "BODY")]
    #[serde(default)]
    pub body: Option<String>,
    /// Steps per episode instead of the task's (ant: moves; default 800, the artifact's): a
    /// deviation from the paper's setting, for bodies slower than the planar robot.
    #[arg(long, value_name = "N")]
    #[serde(default)]
    pub fuel: Option<u64>,
    /// The task to solve.
    #[arg(long, required_unless_present = "resume", default_value = "")]
    pub task: String,
    /// The first search seed (the search also draws its random choices from it).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// How many seeds a program must solve: SEED, SEED+1000, ... (default 5; 1 for harvester).
    #[arg(long)]
    pub seeds: Option<usize>,
    /// Write the program to this file (default: stdout).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Sketch rollouts at most (per round).
    #[arg(long, default_value_t = 1000)]
    pub rollouts: usize,
    /// Stop the tree search after this many skills applied in all (highway's default: the
    /// artifact's 200000).
    #[arg(long, value_name = "N")]
    pub max_env_steps: Option<u64>,
    /// Completer pops per sketch (default 500; seeder and doorKey: 600, or with two loops 3500 for
    /// seeder and 150000 for doorKey); sets `--multi-loop-pops` too.
    #[arg(long)]
    pub pops: Option<usize>,
    /// Completer pops per sketch with two or more loops (default: as `--pops`; seeder 3500,
    /// doorKey 150000).
    #[arg(long, value_name = "N")]
    pub multi_loop_pops: Option<usize>,
    /// The weight of program size against reward (default 0.04; every Karel task: 0.2).
    #[arg(long)]
    pub lambda: Option<f64>,
    /// At most this many loops in a sketch.
    #[arg(long, default_value_t = 3)]
    pub max_loops: usize,
    /// Wall-clock budget in seconds.
    #[arg(long, value_name = "SECS")]
    pub timeout: Option<f64>,
    /// Stop the search, as at a timeout, once the process holds this much memory (its resident
    /// set: mostly the completer's queue of candidates and the states their runs paused in):
    /// bytes, or with a unit, `512M`, `4G` (powers of 1024).
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<u64>,
    /// Held-out seeds a solution is validated on (disjoint from the search seeds).
    #[arg(long, default_value_t = 1000)]
    pub holdout: u64,
    /// Held-out worlds larger than the default a solution must also solve: seeds 300000.. at
    /// twice (even seeds) and three times (odd seeds) the default side, with the fuel scaled
    /// to the area (default 100 for Karel's stairClimber, fourCorners, topOff, maze, harvester
    /// and seeder, 0 otherwise; 0: none). The first that fails joins the search seeds.
    #[arg(long, value_name = "N")]
    pub larger: Option<u64>,
    /// Search seeds of larger worlds (twice the default side) beside the SEEDS of the default
    /// size, from the first round on (default 1 where `--larger` is, 0 otherwise).
    #[arg(long, value_name = "N")]
    pub larger_search: Option<u64>,
    /// Deepening: a sketch the tree search has passed through 2, 4, 8, ... times, up to N, is
    /// completed again with that many times the pops (0: off, each sketch completed once).
    #[arg(long, value_name = "N")]
    pub deepen: Option<u32>,
    /// Rounds of: validate, add a failing held-out seed to the search seeds, search again.
    #[arg(long, default_value_t = 20)]
    pub rounds: usize,
    /// The exploration constant Cp of the tree search over sketches (default 0.2; seeder 1.0).
    #[arg(long)]
    pub cp: Option<f64>,
    /// The value term of a sketch's score: the best rollout below it (the artifact) or the mean
    /// (the paper's UCT).
    #[arg(long, value_enum, default_value_t = UctArg::Best)]
    pub uct: UctArg,
    /// Also close a loop body where the loop has not moved the agent and would end (the artifact
    /// never closes such a body, so `while (not leftIsClear()) { turnRight(); }` cannot be found;
    /// on by default for seeder; `--close-exiting-loops false` gives the artifact's rule).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub close_exiting_loops: Option<bool>,
    /// A program must also reach each goal (doorKey: the key, then the target) on this many more
    /// seeds before it counts; the first that fails joins the search seeds and the search goes on
    /// (default 50 for the Karel tasks, 1000 for doorKey, 0 for harvester; 0 is the artifact's way).
    #[arg(long, value_name = "N")]
    pub checks: Option<usize>,
    /// Let a later stage give the search back to the sub-goal's queue after this many pops
    /// without reaching its goal (default: never, the artifact's way; doorKey 20000).
    #[arg(long, value_name = "N")]
    pub stage_pops: Option<usize>,
    /// Sketches put a unit hole, one skill call, before every loop: the artifact's `set_unit`,
    /// asked for doorKey and lost to a bug in its settings (default false).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub unit_holes: Option<bool>,
    /// Sketches put a unit hole, one skill call, between two loops that follow each other
    /// (default false; true for doorKey; the tree search's sketches only, not `--sketch`).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub unit_between_loops: Option<bool>,
    /// The tree search tries loops one after the other before loops inside loops (default
    /// false, the artifact's order; true for doorKey; `regus` and `sket+enum-r` only).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub sequence_first: Option<bool>,
    /// The tree search tries unvisited sketches in the order of the reward their newest loop's
    /// condition earned as a sketch's only loop, the artifact's `cond_cost` (default false; true
    /// for doorKey; `regus` and `sket+enum-r` only).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub condition_prior: Option<bool>,
    /// A round after the first completes the last round's sketch before searching the tree
    /// again (default true for Karel, false for MiniGrid; false: every round searches from the
    /// root).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub keep_sketch: Option<bool>,
    /// A sub-goal counts only where a statement outside every loop reaches it (default false, the
    /// artifact's way; true for doorKey).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub subgoal_top_level: Option<bool>,
    /// No skill inside a loop's body that always makes the loop's exit condition true: no
    /// `put(marker)` inside `while (not present(marker))` (default false, the artifact's way;
    /// true for doorKey).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub keep_loop_exits: Option<bool>,
    /// Maximizing (highway): run the best complete programs of the search on this many selection
    /// seeds (200000, 200001, ...) and keep the best there, instead of the best on the search
    /// seeds (default 200 for highway; 0: the artifact's way).
    #[arg(long, value_name = "N")]
    pub select: Option<u64>,
    /// Maximizing: how many of the search's best complete programs `--select` compares
    /// (default 32 for highway).
    #[arg(long, value_name = "N")]
    pub elite: Option<usize>,
    /// Maximizing with `--checks`: how many of each completion's best complete programs on the
    /// search seeds are scored by their mean over the search and the check seeds together, the
    /// others dropped (default 0: the search seeds alone, the artifact's way).
    #[arg(long, value_name = "N")]
    #[serde(default)]
    pub screen: Option<usize>,
    /// ACTION-LAZYBRANCH may also put a branch before the run of `if`s that precedes the call,
    /// up to the enclosing loop body: the artifact's case 1 (default false; the ant curriculum's
    /// steps turn it on).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub branch_before_ifs: Option<bool>,
    /// ACTION-LAZYBRANCH opens `if (ℓ) { a; while (ℓ) { ?? } ?? }` instead of `if (ℓ) { a; ?? }`:
    /// the artifact's Ant completer (default false; true for ant).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub branch_loops: Option<bool>,
    /// IF-MERGE may also join a branch with the call right after its enclosing branch (default
    /// false; true for fetch).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub merge_after_branch: Option<bool>,
    /// ACTION-LAZYBRANCH also turns the call into `if (ℓ) { a } else { call }`, so that the new
    /// state gets another skill instead of the call (not the paper's rule; default false, true
    /// for highway)
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub branch_else: Option<bool>,
    /// Maximizing: a program that ends before its fuel is spent (not by a crash) on a search
    /// seed is dropped, the artifact's rule for an ending without `--survive`'s for a crash
    /// (default true for highway, false otherwise)
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub drive_to_fuel: Option<bool>,
    /// Maximizing: a program must drive until its fuel is spent on every search seed; one that
    /// crashes (or ends early) on any of them is dropped, as in the artifact's highway search,
    /// instead of the crash counting as that seed's reward (default false).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub survive: Option<bool>,
    /// The held-out success rate, from 0 to 1, that ends the rounds of validation (default: 1,
    /// every held-out seed; 0.95 for fetch, whose slip can fail any program).
    #[arg(long, value_name = "RATE")]
    pub enough: Option<f64>,
    /// The horizon curriculum: comma-separated skill counts the search drives first, each
    /// program surviving that long on every search seed before the next (default: none; the
    /// artifact's highway search drives 10, then 20 skills before its fuel of 30: `10,20`).
    #[arg(long, value_name = "N,N,...", value_parser = parse_horizons)]
    pub horizons: Option<Horizons>,
    /// Run every candidate from the start, as the artifact does, instead of going on from where
    /// its parent's runs paused (the same programs, more environment steps; for measurements).
    #[arg(long)]
    pub no_resume: bool,
    /// Worker threads for held-out validation, and for the search seeds of a maximizing search
    /// (highway) (default: one per core). The program found does
    /// not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Complete this sketch (a program with `??` holes) instead of searching for one.
    #[arg(long, value_name = "FILE")]
    pub sketch: Option<PathBuf>,
    /// Without `--sketch`, complete the domain's start sketch where it has one (Fetch: the
    /// artifact's `while (not atGoal(block)) { ?? idle(); }`) (default true; false: the tree
    /// search over sketches, as for the other domains). The ReGuS strategy only.
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub start_sketch: Option<bool>,
    /// The search: ReGuS, or one of the ablations of the paper's Table 1.
    #[arg(long, value_enum, default_value_t = StrategyArg::Regus)]
    pub strategy: StrategyArg,
    /// Write the learning curve (best reward against environment steps and seconds, one row per
    /// rollout): JSON if FILE ends in `.json`, CSV otherwise.
    #[arg(long, value_name = "FILE")]
    pub curve: Option<PathBuf>,
    /// Draw the learning curve as an SVG plot.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write every pop of the completer's queue as a line of JSON: the round, the pop, the queue's
    /// length, the candidate's priority, mean reward, size, where its run paused, and its program.
    /// Large; for seeing why a search does not find what it should.
    #[arg(long, value_name = "FILE")]
    pub search_log: Option<PathBuf>,
    /// Write one self-contained HTML page: the program with its annotations, the learning curve,
    /// the sketches tried, the rounds of validation, and the episodes on the search seeds and the
    /// held-out seeds with a player.
    #[arg(long, value_name = "FILE.html")]
    pub report: Option<PathBuf>,
    /// With `--report`: how many episodes it draws and animates (the search seeds, the worst
    /// held-out ones, a sample; at most 200, and 4 MB of pictures).
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub report_episodes: usize,
    /// Widen the written annotations over every seed the program was run on, held-out ones
    /// included (the artifact's `execute_and_update`), so that `run --check-annotations` holds
    /// there (default true; `--widen false`: the conditions the search inferred, which held on
    /// 57 of 100 unseen seeds for seeder's program, against 100 widened).
    #[arg(long, value_name = "BOOL", num_args = 0..=1, default_missing_value = "true")]
    pub widen: Option<bool>,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Write the search's whole state to FILE between rollouts — at most every
    /// `--checkpoint-every` seconds, and when the search ends or is stopped (Ctrl-C, SIGTERM) —
    /// atomically (a temporary file, then a rename); `--resume FILE` goes on from it.
    #[arg(long, value_name = "FILE")]
    pub checkpoint: Option<PathBuf>,
    /// Seconds between two checkpoint writes at least (default 30; 0: after every rollout).
    #[arg(long, value_name = "SECS", value_parser = parse_interval)]
    pub checkpoint_every: Option<f64>,
    /// Go on with the search saved in a checkpoint, with the settings it was started with (give
    /// no other option), to the program the uninterrupted search finds; it checkpoints to FILE
    /// as it goes.
    #[arg(long, value_name = "FILE")]
    pub resume: Option<PathBuf>,
}

impl SynthArgs {
    /// The settings of the artifact's kinds given on the command line and a sketch given or
    /// refused ([`SearchFlags`]).
    pub fn search_flags(&self) -> String {
        SearchFlags {
            seeds: self.seeds,
            pops: self.pops,
            multi_loop_pops: self.multi_loop_pops,
            lambda: self.lambda,
            sketch: self.sketch.as_ref().map(|p| p.display().to_string()),
            start_sketch: self.start_sketch,
        }
        .flags()
    }
}

/// The search settings of the artifact's kinds (the number of search seeds, the pops, λ) and a
/// sketch given or refused, as given to `regusc synth` or to Python's `regusc.synth`: what a
/// header must name for its command to find the program again.
#[derive(Clone, Debug, Default)]
pub struct SearchFlags {
    pub seeds: Option<usize>,
    pub pops: Option<usize>,
    pub multi_loop_pops: Option<usize>,
    pub lambda: Option<f64>,
    /// A sketch file's path.
    pub sketch: Option<String>,
    pub start_sketch: Option<bool>,
}

impl SearchFlags {
    /// The flags (` --pops 10000 --lambda 0.5`, empty for none), in `regusc synth`'s order.
    pub fn flags(&self) -> String {
        let mut s = String::new();
        for (flag, n) in [
            ("--seeds", self.seeds),
            ("--pops", self.pops),
            ("--multi-loop-pops", self.multi_loop_pops),
        ] {
            if let Some(n) = n {
                s.push_str(&format!(" {flag} {n}"));
            }
        }
        if let Some(l) = self.lambda {
            s.push_str(&format!(" --lambda {l}"));
        }
        if let Some(p) = &self.sketch {
            s.push_str(&format!(" --sketch {p}"));
        }
        if self.start_sketch == Some(false) {
            s.push_str(" --start-sketch false");
        }
        s
    }
}

/// `regusc synth --resume FILE` as clap reads it, to tell whether anything else was given.
#[derive(clap::Parser)]
struct Bare {
    #[command(flatten)]
    a: SynthArgs,
}

#[derive(
    Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
pub enum StrategyArg {
    /// Tree search over loop sketches, reward-guided completion, conditionals on demand.
    Regus,
    /// Sketches enumerated by size, completed by the reward-guided completer.
    #[value(name = "enum-s+prog")]
    EnumSProg,
    /// Tree search over sketches, completed by reward-ranked enumeration without lazy branches.
    #[value(name = "sket+enum-r")]
    SketEnumR,
    /// Top-down enumeration ranked by reward and size, no sketches, no lazy branches.
    #[value(name = "enum-r")]
    EnumR,
    /// Top-down enumeration by size alone.
    #[value(name = "enum-s")]
    EnumS,
}

#[derive(
    Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
pub enum UctArg {
    Best,
    Mean,
}

impl From<StrategyArg> for synth::Strategy {
    fn from(s: StrategyArg) -> synth::Strategy {
        match s {
            StrategyArg::Regus => synth::Strategy::Regus,
            StrategyArg::EnumSProg => synth::Strategy::EnumSProg,
            StrategyArg::SketEnumR => synth::Strategy::SketEnumR,
            StrategyArg::EnumR => synth::Strategy::EnumR,
            StrategyArg::EnumS => synth::Strategy::EnumS,
        }
    }
}

pub fn synth(ctx: &Ctx, a: SynthArgs) -> u8 {
    let (a, resume) = match a.resume.clone() {
        None => (a, None),
        Some(path) => match resumed(ctx, &a, &path) {
            Ok((a, cp)) => (a, Some(cp)),
            Err(code) => return code,
        },
    };
    let env = a.env.clone();
    crate::with_env!(env.as_str(), D => synth_in::<D>(ctx, a, resume))
        .unwrap_or_else(|| unknown_env(ctx, &env))
}

/// `--resume FILE`: the settings the checkpoint was started with, and the checkpoint.
fn resumed(
    ctx: &Ctx,
    a: &SynthArgs,
    path: &std::path::Path,
) -> Result<(SynthArgs, Box<synth::checkpoint::Checkpoint>), u8> {
    use clap::Parser;
    let fail = |message: String, hint: &str| {
        print_plain(ctx, &Diagnostic::error("E0512", message).with_hint(hint));
        2
    };
    // What this run writes, and how fast: its own; everything else is the checkpoint's.
    const OWN: [&str; 8] = [
        "format",
        "out",
        "curve",
        "plot",
        "report",
        "report_episodes",
        "threads",
        "checkpoint_every",
    ];
    let given = serde_json::to_value(a).unwrap_or_default();
    let bare = Bare::try_parse_from([
        std::ffi::OsStr::new("synth"),
        std::ffi::OsStr::new("--resume"),
        path.as_os_str(),
    ])
    .ok()
    .and_then(|b| serde_json::to_value(b.a).ok());
    let own = |mut v: serde_json::Value| {
        if let (Some(m), Some(g)) = (v.as_object_mut(), given.as_object()) {
            for k in OWN {
                if let Some(x) = g.get(k) {
                    m.insert(k.to_string(), x.clone());
                }
            }
        }
        v
    };
    if bare.map(own) != Some(given.clone()) {
        return Err(fail(
            "`--resume` takes the search's settings from its checkpoint".to_string(),
            "give `--resume FILE` with at most --format, --out, --curve, --plot, --report, \
             --report-episodes, --threads and --checkpoint-every",
        ));
    }
    let cp = synth::checkpoint::load(path).map_err(|e| {
        fail(
            e.to_string(),
            "give a file that `regusc synth --checkpoint` wrote",
        )
    })?;
    let mut stored: SynthArgs = serde_json::from_value(own(cp.settings.clone())).map_err(|e| {
        fail(
            format!(
                "the settings in `{}` are not this regusc's: {e}",
                path.display()
            ),
            "resume with the regusc that wrote the checkpoint",
        )
    })?;
    stored.checkpoint = Some(path.to_path_buf());
    stored.resume = None;
    Ok((stored, Box::new(cp)))
}

fn synth_in<D: Env + Sync>(
    ctx: &Ctx,
    a: SynthArgs,
    resume: Option<Box<synth::checkpoint::Checkpoint>>,
) -> u8
where
    D::State: Clone + Send + Sync,
{
    let task = match required_task::<D>(ctx, &a.task) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let body = match Overrides::of::<D>(ctx, a.body.as_deref(), a.fuel) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let info = D::domain_info();
    if a.timeout.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
        print_plain(
            ctx,
            &Diagnostic::error("E0509", "bad timeout")
                .with_hint("give a positive number of seconds"),
        );
        return 2;
    }
    if a.enough.is_some_and(|r| !(0.0..=1.0).contains(&r)) {
        print_plain(
            ctx,
            &Diagnostic::error("E0509", "bad --enough")
                .with_hint("give a success rate from 0 to 1, such as 0.95"),
        );
        return 2;
    }
    if a.cp.is_some_and(|cp| !(cp.is_finite() && cp >= 0.0)) {
        print_plain(
            ctx,
            &Diagnostic::error("E0509", "bad --cp").with_hint("give a number of 0 or more"),
        );
        return 2;
    }
    if a.threads == Some(0) {
        print_plain(
            ctx,
            &Diagnostic::error("E0507", "bad --threads").with_hint("give at least 1"),
        );
        return 2;
    }
    // The declarations as the checker sees them.
    let mut s = Session::with_env(info.name);
    let id = s.add_source("<synth>", "");
    let Some(decls) = s.compile(id).program.map(|p| p.declarations) else {
        return 1;
    };
    let vocab = Vocabulary::new(&decls, info);
    let defaults = D::synth_config(task);
    let vocab = match defaults.vocabulary {
        None => vocab,
        Some(narrow) => match narrow.narrow(&vocab) {
            Ok(v) => v,
            Err(e) => {
                err!("internal error: the task's vocabulary: {e}");
                return 1;
            }
        },
    };
    let start = defaults
        .start_for(a.strategy.into())
        .filter(|_| a.start_sketch.unwrap_or(true));
    let sketch = match (&a.sketch, start) {
        (None, None) => None,
        (path, start) => {
            let mut s = Session::with_env(info.name);
            s.options.sketch = true;
            let id = match path {
                Some(path) => match s.add_path(path) {
                    Ok(id) => id,
                    Err(d) => {
                        print_plain(ctx, &d);
                        return 1;
                    }
                },
                None => s.add_source("<the domain's start sketch>", start.unwrap_or_default()),
            };
            let c = s.compile(id);
            if !c.diagnostics.is_empty() {
                err!("{}", s.render(&c.diagnostics, ctx.color));
            }
            let Some(p) = c.program else { return 1 };
            match synth::sketch_from_ir(&p, &vocab) {
                Ok(sk) => Some(sk),
                Err(span) => {
                    let d = Diagnostic::error("E0510", "the synthesizer cannot complete this sketch")
                        .with_label(span, "not a skill call, a hole, or a loop or branch on one literal or `true`")
                        .with_hint("sketches are made of `while`/`if` on `p()`, `not p()` or `true`, skill calls and `??` holes");
                    err!("{}", s.render(&[d], ctx.color));
                    return 1;
                }
            }
        }
    };
    let mut params = defaults.params;
    if let Some(p) = a.pops {
        params.pops = p;
        params.pops_multi_loop = p;
    }
    if let Some(p) = a.multi_loop_pops {
        params.pops_multi_loop = p;
    }
    if let Some(l) = a.lambda {
        params.lambda = l;
    }
    params.resume = !a.no_resume;
    if let Some(on) = a.branch_before_ifs {
        params.branch_before_ifs = on;
    }
    if let Some(on) = a.merge_after_branch {
        params.merge_after_branch = on;
    }
    if let Some(on) = a.branch_else {
        params.branch_else = on;
    }
    if let Some(on) = a.drive_to_fuel {
        params.drive_to_fuel = on;
    }
    if let Some(on) = a.survive {
        params.survive = on;
    }
    if let Some(on) = a.branch_loops {
        params.branch_shape = crate::synth::rules::Shape::looping(on);
    }
    if let Some(n) = a.elite {
        params.elite = n;
    }
    if let Some(n) = a.screen {
        params.screen = n;
    }
    if let Some(on) = a.close_exiting_loops {
        params.close_exiting_loops = on;
    }
    if let Some(n) = a.stage_pops {
        params.stage_pops = Some(n);
    }
    if let Some(on) = a.subgoal_top_level {
        params.subgoal_top_level = on;
    }
    if let Some(on) = a.keep_loop_exits {
        params.keep_loop_exits = on;
    }
    let (log, search_log) = match &a.search_log {
        None => (None, None),
        Some(path) => match open_search_log(path) {
            Ok((w, l)) => (Some(w), Some(l)),
            Err(e) => {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
                );
                return 1;
            }
        },
    };
    let cfg = Config {
        strategy: a.strategy.into(),
        seed: a.seed,
        seeds: a.seeds.unwrap_or(defaults.seeds),
        rollouts: a.rollouts,
        max_loops: a.max_loops,
        params,
        timeout: a.timeout.map(Duration::from_secs_f64),
        holdout: a.holdout,
        holdout_start: 100_000,
        larger: a.larger.unwrap_or(defaults.larger),
        larger_start: defaults.larger_start,
        larger_search: a.larger_search.unwrap_or(defaults.larger_search),
        rounds: a.rounds,
        sketch,
        start_sketch: defaults.start_sketch,
        // The artifact reaches doorKey's key (0.5) first, then the target.
        sub_goals: defaults.sub_goals,
        checks: a.checks.unwrap_or(defaults.checks),
        unit_holes: a.unit_holes.unwrap_or(defaults.unit_holes),
        unit_between_loops: a.unit_between_loops.unwrap_or(defaults.unit_between_loops),
        sequence_first: a.sequence_first.unwrap_or(defaults.sequence_first),
        keep_sketch: a.keep_sketch.unwrap_or(defaults.keep_sketch),
        condition_prior: a.condition_prior.unwrap_or(defaults.condition_prior),
        cp: a.cp.unwrap_or(defaults.cp),
        uct: match a.uct {
            UctArg::Best => synth::mcts::UctValue::Best,
            UctArg::Mean => synth::mcts::UctValue::Mean,
        },
        cancel: Some(interrupt_flag()),
        accept: None,
        imports: Vec::new(),
        search_log,
        widen: a.widen.unwrap_or(true),
        max_env_steps: a.max_env_steps.or(defaults.max_env_steps),
        deepen: a.deepen.unwrap_or(defaults.deepen),
        loop_true: defaults.loop_true,
        select: a.select.unwrap_or(defaults.select),
        select_start: defaults.select_start,
        horizons: a
            .horizons
            .clone()
            .map_or_else(|| defaults.horizons.clone(), |h| h.0),
        vocabulary: defaults.vocabulary,
        enough: a.enough.or(defaults.enough),
        checkpoint: a
            .checkpoint
            .clone()
            .map(|path| synth::checkpoint::Checkpointing {
                path,
                every: Duration::from_secs_f64(a.checkpoint_every.unwrap_or(30.0)),
                settings: serde_json::to_value(SynthArgs {
                    resume: None,
                    ..a.clone()
                })
                .unwrap_or_default(),
            }),
        resume,
        max_memory: a
            .max_memory
            .map(|b| Arc::new(synth::complete::MemoryBound::new(b))),
    };
    let make = |seed: u64| {
        let mut d = D::synth_start(task, seed);
        body.apply(&mut d);
        d
    };
    let validate = |source: &str, seeds: std::ops::Range<u64>| -> Vec<f64> {
        synth::validate_with(
            Session::with_env(info.name),
            source,
            seeds,
            &|| new_env::<D>(task, body),
            &|d: &mut D, seed| d.synth_reset(seed),
        )
    };
    let show = std::io::stderr().is_terminal() && a.format == Format::Human;
    let mut curve = Curve::default();
    let mut progress = |p: &synth::Progress| {
        curve.push(p);
        if show {
            err!(
                "\r  round {:>2}  rollouts {:>4}  best {:.3}  programs {:>8}  env steps {:>10}  {:>6.1} s ",
                p.round,
                p.rollouts,
                p.best,
                p.counters.programs,
                p.counters.env_steps,
                p.elapsed.as_secs_f64()
            );
        }
    };
    let mut run = || synth::synthesize(&vocab, info, &make, &validate, &cfg, &mut progress);
    let result = match a.threads {
        None => run(),
        Some(n) => match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
            Ok(pool) => pool.install(run),
            Err(_) => run(),
        },
    };
    if show {
        errln!();
    }
    let mut result = result;
    validate_companions::<D>(&mut result, info.name, task, body, &cfg);
    let mut text = program_text(
        &a.env,
        a.seed,
        D::task_name(task),
        &result,
        cfg.params.maximize,
    );
    // `--body` and `--fuel` change what the program was found for, and so do the search's
    // settings given: the header says so.
    let extra = format!("{}{}", body.flags(), a.search_flags());
    text = with_flags(text, a.seed, &extra);
    let title = format!(
        "regusc synth --env {} --task {} --seed {}{extra}",
        info.name,
        D::task_name(task),
        a.seed
    );
    if let (Some(w), Some(path)) = (&log, &a.search_log) {
        if !flush_search_log(w) {
            print_plain(
                ctx,
                &Diagnostic::error("E0503", format!("cannot write `{}`", path.display())),
            );
            return 1;
        }
    }
    let mut files = Vec::new();
    if let Some(path) = &a.curve {
        let body = if path.extension().is_some_and(|e| e == "json") {
            format!("{}\n", curve.to_json())
        } else {
            curve.to_csv()
        };
        files.push((path, body));
    }
    if let Some(path) = &a.plot {
        files.push((path, curve.to_svg(&title)));
    }
    for (path, body) in files {
        if let Err(e) = std::fs::write(path, body) {
            print_plain(
                ctx,
                &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
            );
            return 1;
        }
    }
    if let Some(path) = &a.report {
        let page = SynthReport {
            a: &a,
            task,
            result: &result,
            curve: &curve,
            text: &text,
            cfg: &cfg,
        };
        if let Err(code) = page.write::<D>(ctx, path) {
            return code;
        }
    }
    if let Some(path) = &a.out {
        if let Err(e) = std::fs::write(path, &text) {
            print_plain(
                ctx,
                &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
            );
            return 1;
        }
    }
    match a.format {
        Format::Json => {
            let v = json!({
                "task": D::task_name(task),
                "found": result.source.is_some(),
                "program": text,
                "search_seeds": result.search_seeds,
                "check_seeds": result.check_seeds,
                "search_reward": result.search_reward,
                "enough": result.enough,
                "selection": result.selection.as_ref().map(|s| json!({
                    "seeds": format!("{}..{}", s.seeds.start, s.seeds.end),
                    "counted": s.counted,
                    "candidates": s.candidates,
                    "rank": s.rank,
                    "mean_reward": s.mean_reward,
                    "first_mean_reward": s.first_mean_reward,
                })),
                "holdout": result.validation.as_ref().map(|v| json!({
                    "seeds": format!("{}..{}", v.seeds.start, v.seeds.end),
                    "counted": v.counted,
                    "mean_reward": v.mean_reward,
                    "success_rate": v.success_rate,
                    "larger": v.larger.as_ref().map(|l| json!({
                        "seeds": format!("{}..{}", l.seeds.start, l.seeds.end),
                        "counted": l.counted,
                        "mean_reward": l.mean_reward,
                        "success_rate": l.success_rate,
                    })),
                })),
                "companions": result.companions.iter().map(|c| json!({
                    "task": c.task,
                    "seeds": format!("{}..{}", c.figures.seeds.start, c.figures.seeds.end),
                    "mean_reward": c.figures.mean_reward,
                    "success_rate": c.figures.success_rate,
                })).collect::<Vec<_>>(),
                "wall_seconds": result.elapsed.as_secs_f64(),
                "programs_evaluated": result.counters.programs,
                "environment_steps": result.counters.env_steps,
                "rollouts": result.rollouts,
                "rounds": result.rounds,
                "timed_out": result.timed_out,
                "cancelled": result.cancelled,
                "out_of_memory": result.out_of_memory,
                "curve": curve.to_json(),
            });
            outln!("{v}");
        }
        Format::Human => {
            if a.out.is_none() {
                out!("{text}");
            } else {
                errln!(
                    "wrote {}",
                    a.out
                        .as_ref()
                        .map(|p| p.display().to_string())
                        .unwrap_or_default()
                );
            }
        }
    }
    if result.out_of_memory {
        errln!(
            "note: the search stopped at the memory bound ({} MiB held); the best program so far is written",
            a.max_memory.unwrap_or(0) >> 20
        );
    }
    if let Some(e) = &result.checkpoint_error {
        print_plain(
            ctx,
            &Diagnostic::error("E0503", format!("cannot write the checkpoint {e}"))
                .with_hint("give `--checkpoint` a file in a folder that exists and can be written"),
        );
        return 1;
    }
    if result.cancelled {
        130
    } else {
        u8::from(result.source.is_none())
    }
}

/// What `--report` reads of a synthesis.
struct SynthReport<'a, T> {
    a: &'a SynthArgs,
    task: T,
    result: &'a Synthesis,
    curve: &'a Curve,
    text: &'a str,
    cfg: &'a Config,
}

impl<T: Copy + Send + Sync> SynthReport<'_, T> {
    /// The page: the program's episodes on the search seeds (as the search built them) and on the
    /// held-out seeds (as validation ran them), and what the search did.
    fn write<D: Env<Task = T> + Sync>(&self, ctx: &Ctx, path: &std::path::Path) -> Result<(), u8>
    where
        D::State: Clone + Send + Sync,
    {
        let (task, r, info) = (self.task, self.result, D::domain_info());
        let search = r.search_seeds.clone();
        let held: Vec<u64> = self
            .cfg
            .holdout_range()
            .filter(|s| !search.contains(s))
            .collect();
        let seed = |i: usize| -> (u64, bool) {
            match search.get(i) {
                Some(s) => (*s, true),
                None => (held[i - search.len()], false),
            }
        };
        let start = |i: usize, record: bool| {
            let (s, searched) = seed(i);
            let mut k = if searched {
                D::synth_start(task, s)
            } else {
                D::new(task)
            };
            if let Some(b) = &self.a.body {
                k.set_body(b);
            }
            if let Some(f) = self.a.fuel {
                k.set_fuel(f);
            }
            k.set_recording(record);
            k.reset_seed(s);
            k
        };
        let source = r.source.as_ref().or(r.best_source.as_ref());
        let program = source.and_then(|src| {
            let mut s = Session::with_env(info.name);
            let id = s.add_source("<synthesized>", src);
            s.compile(id).program
        });
        let (runs, shown) = match &program {
            Some(p) => {
                let n = search.len() + held.len();
                let outcomes = super::report::outcomes::<D>(p, n, &start);
                let runs = super::report::runs::<D>(task, &outcomes, |i| {
                    let (s, searched) = seed(i);
                    let set = if searched {
                        crate::report::Set::Search
                    } else {
                        crate::report::Set::HeldOut
                    };
                    (format!("seed {s}"), format!("--seed {s}"), set)
                });
                let chosen = crate::report::choose(&runs, self.a.report_episodes);
                let shown = super::report::pictures::<D>(p, &chosen, &start);
                (runs, shown)
            }
            None => (Vec::new(), Vec::new()),
        };
        let page = crate::report::Page {
            kind: "synth",
            command: super::report::command_line(),
            info,
            task: D::task_name(task).to_string(),
            program: self.text.to_string(),
            program_file: self
                .a
                .out
                .as_ref()
                .map_or_else(|| "PROGRAM.regus".to_string(), |p| p.display().to_string()),
            synth: Some(crate::report::SynthPart {
                result: r,
                curve: self.curve,
                maximize: self.cfg.params.maximize,
            }),
            runs,
            shown,
        };
        super::report::write(ctx, path, &page)
    }
}

/// Raised by the first Ctrl-C: the search stops and the best program so far is written. A second
/// Ctrl-C ends the process at once.
pub(super) fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    // Fails only when a handler is already installed (a second synthesis in one process).
    let _ = ctrlc::set_handler(move || {
        if f.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    flag
}

/// A found program on the held-out seeds of every companion of `task` ([`Env::companions`]),
/// into `result.companions` (the Python module calls it too).
pub fn validate_companions<D: Env + Sync>(
    result: &mut Synthesis,
    env: &str,
    task: D::Task,
    body: Overrides,
    cfg: &Config,
) where
    D::State: Clone + Send + Sync,
{
    let Some(source) = result.source.clone().filter(|_| cfg.holdout > 0) else {
        return;
    };
    let seeds = cfg.holdout_start..cfg.holdout_start + cfg.holdout;
    for other in D::companions(task) {
        result
            .companions
            .push(companion::<D>(env, &source, other, body, seeds.clone()));
    }
}

/// `source` on the held-out `seeds` of `task`, a companion of the searched task
/// ([`Env::companions`]), run and counted as the searched task's held-out seeds are.
fn companion<D: Env + Sync>(
    env: &str,
    source: &str,
    task: D::Task,
    body: Overrides,
    seeds: std::ops::Range<u64>,
) -> synth::Companion
where
    D::State: Clone + Send + Sync,
{
    let rewards = synth::validate_with(
        Session::with_env(env),
        source,
        seeds.clone(),
        &|| new_env::<D>(task, body),
        &|d: &mut D, seed| d.synth_reset(seed),
    );
    let goal = new_env::<D>(task, body).goal_reward();
    synth::Companion {
        task: D::task_name(task).to_string(),
        figures: synth::held_out(rewards, seeds, goal),
    }
}

/// `text` from [`program_text`] with `flags` ([`Overrides::flags`]) added to the command its header
/// names.
pub fn with_flags(text: String, seed: u64, flags: &str) -> String {
    if flags.is_empty() {
        return text;
    }
    let at = format!("--seed {seed}`.");
    text.replacen(&at, &format!("--seed {seed}{flags}`."), 1)
}

/// The program with a header that says how it was found (`regusc synth --env ENV --task TASK
/// --seed SEED`) and how well it does.
pub fn program_text(env: &str, seed: u64, task: &str, r: &Synthesis, maximize: bool) -> String {
    let seeds = r
        .search_seeds
        .iter()
        .map(u64::to_string)
        .collect::<Vec<_>>()
        .join(", ");
    let mut header = vec![format!(
        "// Synthesized by `regusc synth --env {env} --task {task} --seed {seed}`."
    )];
    let stopped = if r.cancelled {
        " before Ctrl-C"
    } else if r.out_of_memory {
        " before the memory bound"
    } else if r.timed_out {
        " before the timeout"
    } else {
        " within the budget"
    };
    let checks = match r.check_seeds.as_slice() {
        [] => String::new(),
        [one] => format!(" and on the check seed {one}"),
        [first, second, ..] => format!(
            " and on {} check seeds ({first}, {second}, ...)",
            r.check_seeds.len()
        ),
    };
    match (&r.source, &r.validation) {
        (Some(_), Some(v)) if maximize => {
            match &r.selection {
                None => header.push(format!(
                    "// The best mean reward found on the search seeds {seeds}{checks}: {:.3}{stopped}.",
                    r.search_reward
                )),
                Some(s) => {
                    header.push(format!(
                        "// Mean reward {:.3} on the search seeds {seeds}{checks}{stopped}: the {} of the {} best there,",
                        r.search_reward,
                        ordinal(s.rank + 1),
                        s.candidates
                    ));
                    header.push(format!(
                        "// chosen by its mean reward on the selection seeds {}..{}: {:.3} (the best on the search seeds: {:.3})."
                        ,
                        s.seeds.start, s.seeds.end, s.mean_reward, s.first_mean_reward
                    ));
                }
            }
            header.push(format!(
                "// Held-out seeds {}..{}: mean reward {:.3}, no crash (nor other failure) on {:.1}%.",
                v.seeds.start,
                v.seeds.end,
                v.mean_reward,
                v.success_rate * 100.0
            ));
            for c in &r.companions {
                let f = &c.figures;
                header.push(format!(
                    "// Held-out seeds {}..{} of {}: mean reward {:.3}, no crash (nor other failure) on {:.1}%.",
                    f.seeds.start,
                    f.seeds.end,
                    c.task,
                    f.mean_reward,
                    f.success_rate * 100.0
                ));
            }
        }
        (Some(_), Some(v)) => {
            header.push(format!("// Reward 1 on the search seeds {seeds}{checks}."));
            let joined = (v.seeds.end - v.seeds.start) as usize - v.counted;
            header.push(format!(
                "// Held-out seeds {}..{}{}: success {:.1}%, mean reward {:.3}.",
                v.seeds.start,
                v.seeds.end,
                if joined > 0 {
                    format!(" (the {} that joined the search seeds left out)", joined)
                } else {
                    String::new()
                },
                v.success_rate * 100.0,
                v.mean_reward
            ));
            if let Some(l) = &v.larger {
                header.push(format!(
                    "// Held-out seeds {}..{} of larger worlds (twice and three times the default side): success {:.1}%, mean reward {:.3}.",
                    l.seeds.start,
                    l.seeds.end,
                    l.success_rate * 100.0,
                    l.mean_reward
                ));
            }
            let all = v.overall_success();
            if let Some(rate) = r.enough.filter(|_| all < 1.0) {
                header.push(format!(
                    "// ACCEPTED at {:.0}% or more of the held-out seeds (`--enough {rate}`); it fails on held-out seed {}.",
                    rate * 100.0,
                    v.first_failing().unwrap_or_default()
                ));
            } else if all < 1.0 {
                header.push(format!(
                    "// NOT GENERAL: it fails on held-out seed {}, and no later round did better{stopped}.",
                    v.first_failing().unwrap_or_default()
                ));
            }
        }
        _ => header.push(format!(
            "// PARTIAL: no program reached the goal on the search seeds {seeds}{stopped}; the best mean reward was {:.3}.",
            r.search_reward
        )),
    }
    header.push(format!(
        "// {} rollouts in {} round(s), {} programs evaluated, {} environment steps, {:.2} s.",
        r.rollouts,
        r.rounds,
        r.counters.programs,
        r.counters.env_steps,
        r.elapsed.as_secs_f64()
    ));
    let body = r
        .source
        .as_ref()
        .or(r.best_source.as_ref())
        .cloned()
        .unwrap_or_default();
    let text = format!("{}\n{body}", header.join("\n"));
    crate::fmt::format_source(&text).unwrap_or(text)
}

/// `--checkpoint-every`: a number of seconds, 0 or more.
pub fn parse_interval(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!("`{s}`: give a number of seconds, 0 or more")),
    }
}

/// `--max-memory`: a number of bytes, or with a unit (K, M, G, T: powers of 1024; `MB`,
/// `GiB` and the like too).
pub fn parse_size(s: &str) -> Result<u64, String> {
    let t = s.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let shift = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 0,
        "k" | "kb" | "kib" => 10,
        "m" | "mb" | "mib" => 20,
        "g" | "gb" | "gib" => 30,
        "t" | "tb" | "tib" => 40,
        _ => return Err(format!("`{s}`: give bytes, or a size such as 512M or 4G")),
    };
    let n: f64 = number
        .parse()
        .map_err(|_| format!("`{s}`: give bytes, or a size such as 512M or 4G"))?;
    let bytes = n * 2f64.powi(shift);
    if !(1.0..1.8e19).contains(&bytes) {
        return Err(format!("`{s}`: give a size of at least one byte"));
    }
    Ok(bytes as u64)
}

/// `--horizons`: skill counts.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Horizons(pub Vec<u64>);

/// `10,20` → [10, 20]; the empty string → none.
fn parse_horizons(s: &str) -> Result<Horizons, String> {
    s.split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| {
            p.parse::<u64>()
                .ok()
                .filter(|&n| n > 0)
                .ok_or_else(|| format!("`{p}` is not a positive number of skills"))
        })
        .collect::<Result<_, _>>()
        .map(Horizons)
}

/// 1st, 2nd, 3rd, 4th, ..., 11th, 12th, 13th, 21st, ...
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// Where a search log goes: a file, written a JSON line per pop.
pub(super) type SearchLogFile = std::sync::Arc<std::sync::Mutex<std::io::BufWriter<std::fs::File>>>;

/// A search log writing to `path` (`--search-log`), and the file to flush at the end.
pub(super) fn open_search_log(
    path: &std::path::Path,
) -> std::io::Result<(SearchLogFile, synth::SearchLog)> {
    let file: SearchLogFile = std::sync::Arc::new(std::sync::Mutex::new(std::io::BufWriter::new(
        std::fs::File::create(path)?,
    )));
    let w = file.clone();
    let log = synth::SearchLog(std::sync::Arc::new(move |p: &synth::LoggedPop| {
        use std::io::Write;
        if let Ok(mut w) = w.lock() {
            if serde_json::to_writer(&mut *w, p).is_ok() {
                let _ = w.write_all(b"\n");
            }
        }
    }));
    Ok((file, log))
}

/// Flush a search log; false if it could not be written.
pub(super) fn flush_search_log(file: &SearchLogFile) -> bool {
    use std::io::Write;
    file.lock().is_ok_and(|mut w| w.flush().is_ok())
}
