//! `regusc synth`: synthesize a program for a task from its rewards.

use super::env::Env;
use super::run::{env_name, required_task, EnvName};
use super::{print_plain, Ctx, Format};
use crate::diag::Diagnostic;
use crate::session::Session;
use crate::synth::{self, Config, Synthesis, Vocabulary};
use rayon::prelude::*;
use serde_json::json;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

#[derive(clap::Args, Debug)]
pub struct SynthArgs {
    /// The environment.
    #[arg(long, default_value = "karel")]
    pub env: String,
    /// The task to solve.
    #[arg(long)]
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
    /// Completer pops per sketch (default 500; seeder and doorKey: 600, or 3500 with two loops).
    #[arg(long)]
    pub pops: Option<usize>,
    /// The weight of program size against reward (default 0.04; seeder and doorKey: 0.2).
    #[arg(long)]
    pub lambda: Option<f64>,
    /// At most this many loops in a sketch.
    #[arg(long, default_value_t = 3)]
    pub max_loops: usize,
    /// Wall-clock budget in seconds.
    #[arg(long, value_name = "SECS")]
    pub timeout: Option<f64>,
    /// Held-out seeds a solution is validated on (disjoint from the search seeds).
    #[arg(long, default_value_t = 1000)]
    pub holdout: u64,
    /// Rounds of: validate, add a failing held-out seed to the search seeds, search again.
    #[arg(long, default_value_t = 5)]
    pub rounds: usize,
    /// Complete this sketch (a program with `??` holes) instead of searching for one.
    #[arg(long, value_name = "FILE")]
    pub sketch: Option<PathBuf>,
    /// The search: ReGuS, or one of the ablations of the paper's Table 1.
    #[arg(long, value_enum, default_value_t = StrategyArg::Regus)]
    pub strategy: StrategyArg,
    /// Write the learning curve (best reward against environment steps, one row per rollout) as CSV.
    #[arg(long, value_name = "FILE")]
    pub curve: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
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
    match env_name(ctx, &a.env) {
        Ok(EnvName::Karel) => synth_in::<crate::karel::Karel>(ctx, a),
        Ok(EnvName::MiniGrid) => synth_in::<crate::minigrid::MiniGrid>(ctx, a),
        Err(code) => code,
    }
}

fn synth_in<D: Env>(ctx: &Ctx, a: SynthArgs) -> u8
where
    D::State: Clone + Send + Sync,
{
    let task = match required_task::<D>(ctx, &a.task) {
        Ok(t) => t,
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
    // The declarations as the checker sees them.
    let mut s = Session::with_env(info.name);
    let id = s.add_source("<synth>", "");
    let Some(decls) = s.compile(id).program.map(|p| p.declarations) else {
        return 1;
    };
    let vocab = Vocabulary::new(&decls, info);
    let sketch = match &a.sketch {
        None => None,
        Some(path) => {
            let mut s = Session::with_env(info.name);
            s.options.sketch = true;
            let id = match s.add_path(path) {
                Ok(id) => id,
                Err(d) => {
                    print_plain(ctx, &d);
                    return 1;
                }
            };
            let c = s.compile(id);
            if !c.diagnostics.is_empty() {
                err!("{}", s.render(&c.diagnostics, ctx.color));
            }
            let Some(p) = c.program else { return 1 };
            match synth::sketch_from_ir(&p.body, &vocab) {
                Ok(sk) => Some(sk),
                Err(span) => {
                    let d = Diagnostic::error("E0510", "the synthesizer cannot complete this sketch")
                        .with_label(span, "not a skill call, a hole, or a loop or branch on one literal")
                        .with_hint("sketches are made of `while`/`if` on `p()` or `not p()`, skill calls and `??` holes");
                    err!("{}", s.render(&[d], ctx.color));
                    return 1;
                }
            }
        }
    };
    let (hard, default_seeds, sub_goals) = D::synth_defaults(task);
    let mut params = synth::complete::Params::default();
    if hard {
        params.lambda = 0.2;
        params.pops = 600;
        params.pops_multi_loop = 3500;
    }
    if let Some(p) = a.pops {
        params.pops = p;
        params.pops_multi_loop = p;
    }
    if let Some(l) = a.lambda {
        params.lambda = l;
    }
    let cfg = Config {
        strategy: a.strategy.into(),
        seed: a.seed,
        seeds: a.seeds.unwrap_or(default_seeds),
        rollouts: a.rollouts,
        max_loops: a.max_loops,
        params,
        timeout: a.timeout.map(Duration::from_secs_f64),
        holdout: a.holdout,
        holdout_start: 100_000,
        rounds: a.rounds,
        sketch,
        sub_goals,
    };
    let make = |seed: u64| {
        let mut k = D::new(task);
        k.reset_seed(seed);
        k
    };
    let validate = |source: &str, seeds: std::ops::Range<u64>| -> Vec<f64> {
        let mut s = Session::with_env(info.name);
        let id = s.add_source("<synthesized>", source);
        let Some(program) = s.compile(id).program else {
            return seeds.map(|_| f64::NEG_INFINITY).collect();
        };
        seeds
            .into_par_iter()
            .map_init(
                || D::new(task),
                |k, seed| {
                    k.reset_seed(seed);
                    crate::eval::run(&program, k, crate::eval::Limits::default()).reward
                },
            )
            .collect()
    };
    let show = std::io::stderr().is_terminal() && a.format == Format::Human;
    let mut curve: Vec<synth::Progress> = Vec::new();
    let mut progress = |p: &synth::Progress| {
        curve.push(*p);
        if show {
            err!(
                "\r  rollouts {:>4}  best {:.3}  programs {:>8}  env steps {:>10}  {:>6.1} s ",
                p.rollouts,
                p.best,
                p.counters.programs,
                p.counters.env_steps,
                p.elapsed.as_secs_f64()
            );
        }
    };
    let result = synth::synthesize(&vocab, info, &make, &validate, &cfg, &mut progress);
    if show {
        errln!();
    }
    let text = program_text(&a, D::task_name(task), &result);
    if let Some(path) = &a.curve {
        let mut csv = String::from("rollout,environment_steps,programs,best_reward,seconds\n");
        for p in &curve {
            csv.push_str(&format!(
                "{},{},{},{},{:.6}\n",
                p.rollouts,
                p.counters.env_steps,
                p.counters.programs,
                p.best,
                p.elapsed.as_secs_f64()
            ));
        }
        if let Err(e) = std::fs::write(path, csv) {
            print_plain(
                ctx,
                &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
            );
            return 1;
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
                "search_reward": result.search_reward,
                "holdout": result.validation.as_ref().map(|v| json!({
                    "seeds": format!("{}..{}", v.seeds.start, v.seeds.end),
                    "mean_reward": v.mean_reward,
                    "success_rate": v.success_rate,
                })),
                "wall_seconds": result.elapsed.as_secs_f64(),
                "programs_evaluated": result.counters.programs,
                "environment_steps": result.counters.env_steps,
                "rollouts": result.rollouts,
                "rounds": result.rounds,
                "timed_out": result.timed_out,
                "curve": curve
                    .iter()
                    .map(|p| json!({ "environment_steps": p.counters.env_steps, "best_reward": p.best }))
                    .collect::<Vec<_>>(),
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
    u8::from(result.source.is_none())
}

/// The program with a header that says how it was found and how well it does.
fn program_text(a: &SynthArgs, task: &str, r: &Synthesis) -> String {
    let seeds = r
        .search_seeds
        .iter()
        .map(u64::to_string)
        .collect::<Vec<_>>()
        .join(", ");
    let mut header = vec![format!(
        "// Synthesized by `regusc synth --env {} --task {task} --seed {}`.",
        a.env, a.seed
    )];
    match (&r.source, &r.validation) {
        (Some(_), Some(v)) => {
            header.push(format!("// Reward 1 on the search seeds {seeds}."));
            header.push(format!(
                "// Held-out seeds {}..{}: success {:.1}%, mean reward {:.3}.",
                v.seeds.start,
                v.seeds.end,
                v.success_rate * 100.0,
                v.mean_reward
            ));
        }
        _ => header.push(format!(
            "// PARTIAL: no program reached the goal on the search seeds {seeds}{}; the best mean reward was {:.3}.",
            if r.timed_out { " before the timeout" } else { " within the budget" },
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
