//! `regusc run` and `regusc eval`.

use super::check::new_session;
use super::env::Env;
use super::{print_plain, CompileArgs, Ctx, Format};
use crate::diag::{self, Diagnostic};
use crate::domain::Termination;
use crate::eval::{self, Limits, Outcome, Trace};
use crate::ir::Program;
use crate::session::Session;
use crate::span::FileId;
use rayon::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The program to run.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    #[command(flatten)]
    pub compile: CompileArgs,
    /// The task whose reward applies (default: the world's `task` line, else the file's stem).
    #[arg(long)]
    pub task: Option<String>,
    /// The seed of the initial state.
    #[arg(long, conflicts_with = "world")]
    pub seed: Option<u64>,
    /// Start from a world file instead of a seeded initial state.
    #[arg(long, value_name = "WORLD")]
    pub world: Option<PathBuf>,
    /// Draw the seeded world at this side, border included, with the fuel scaled to the area
    /// (Karel's stairClimber, fourCorners, topOff, maze, harvester and seeder).
    #[arg(long, value_name = "N", conflicts_with = "world")]
    pub size: Option<usize>,
    /// Draw the world in the terminal after each step.
    #[arg(long)]
    pub render: bool,
    /// Print every step: the statement, the skill, its reward.
    #[arg(long)]
    pub trace: bool,
    /// Write the final state as SVG to this file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// With `--svg`: animate the whole trajectory.
    #[arg(long, requires = "svg")]
    pub animate: bool,
    /// Check every `@pre` on entry and `@post` on exit; stop at the first violated one.
    #[arg(long)]
    pub check_annotations: bool,
    /// The robot's body, for domains that have several (ant: `planar`, the default, or
    /// `quadruped`; fetch: the gripper, `rapier`, the default, or `mujoco`, MuJoCo's fingers); overrides a world file's `body` line.
    #[arg(long, value_name = "BODY")]
    pub body: Option<String>,
    /// Steps per episode instead of the task's (ant: moves; default 800, the artifact's). A
    /// deviation from the paper's setting, for bodies slower than the planar robot.
    #[arg(long, value_name = "N")]
    pub fuel: Option<u64>,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
}

#[derive(clap::Args, Debug)]
pub struct EvalArgs {
    /// The program to evaluate.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    #[command(flatten)]
    pub compile: CompileArgs,
    /// The task (default: the file's stem, when it names a task).
    #[arg(long)]
    pub task: Option<String>,
    /// Seeds as a half-open range `A..B` (default `0..1000`).
    #[arg(long, value_name = "A..B", conflicts_with = "worlds")]
    pub seeds: Option<String>,
    /// World files, or folders of them, to evaluate on instead of seeds.
    #[arg(long, value_name = "PATH", num_args = 1..)]
    pub worlds: Vec<PathBuf>,
    /// Draw the seeded worlds at this side, border included, with the fuel scaled to the area
    /// (Karel's stairClimber, fourCorners, topOff, maze, harvester and seeder).
    #[arg(long, value_name = "N", conflicts_with = "worlds")]
    pub size: Option<usize>,
    /// Check every `@pre` on entry and `@post` on exit: a run stops at its first violated one
    /// (`annotation`), and the summary counts the episodes on which one was.
    #[arg(long)]
    pub check_annotations: bool,
    /// Worker threads (default: one per core). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Write one self-contained HTML page: the program, the success rate, the reward histogram,
    /// why runs ended, every episode worst first, and a player for the worst and a sample.
    #[arg(long, value_name = "FILE.html")]
    pub report: Option<PathBuf>,
    /// With `--report`: how many episodes it draws and animates (the worst half, then an even
    /// sample of the rest; at most 200, and 4 MB of pictures).
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub report_episodes: usize,
    /// The robot's body, for domains that have several (ant: `planar`, the default, or
    /// `quadruped`; fetch: the gripper, `rapier`, the default, or `mujoco`, MuJoCo's fingers); overrides the worlds' `body` lines.
    #[arg(long, value_name = "BODY")]
    pub body: Option<String>,
    /// Steps per episode instead of the task's (ant: moves; default 800, the artifact's). A
    /// deviation from the paper's setting, for bodies slower than the planar robot.
    #[arg(long, value_name = "N")]
    pub fuel: Option<u64>,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
}

/// Compile `file`; on errors, show them and return the exit code.
fn compile(
    ctx: &Ctx,
    c: &CompileArgs,
    file: &Path,
    annotations: bool,
    format: Format,
) -> Result<(Session, Program), u8> {
    let mut s = new_session(c);
    s.options.keep_annotations = annotations;
    if let Some(env) = &c.env {
        if crate::resolve::find_domain(env).is_none() {
            print_plain(ctx, &crate::session::unknown_env(env));
            return Err(2);
        }
    }
    let id = match s.add_path(file) {
        Ok(id) => id,
        Err(d) => {
            print_plain(ctx, &d);
            return Err(1);
        }
    };
    let compiled = s.compile(id);
    if !compiled.diagnostics.is_empty() {
        report(ctx, &s, &compiled.diagnostics, format);
    }
    let program = compiled.program.ok_or(1u8)?;
    Ok((s, program))
}

fn report(ctx: &Ctx, s: &Session, diags: &[Diagnostic], format: Format) {
    err!("{}", s.render(diags, ctx.color));
    if format == Format::Json && diags.iter().any(Diagnostic::is_error) {
        let list: Vec<_> = diags.iter().map(|d| diag::to_json(&s.map, d)).collect();
        outln!("{}", json!({ "diagnostics": list }));
    }
}

/// The `--task` flag, if given (an unknown name is a usage error).
pub(super) fn task_flag<D: Env>(ctx: &Ctx, flag: Option<&str>) -> Result<Option<D::Task>, u8>
where
    D::State: Clone + Send + Sync,
{
    let Some(name) = flag else { return Ok(None) };
    match D::task_from_name(name) {
        Some(t) => Ok(Some(t)),
        None => {
            let names: Vec<&str> = D::tasks().into_iter().map(D::task_name).collect();
            let hint = match diag::did_you_mean(name, names.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the tasks are: {}", names.join(", ")),
            };
            print_plain(
                ctx,
                &Diagnostic::error("E0504", format!("unknown task `{name}`")).with_hint(hint),
            );
            Err(2)
        }
    }
}

/// `--body`: one of the domain's bodies, else a usage error.
pub(super) fn body_flag<D: Env>(ctx: &Ctx, flag: Option<&str>) -> Result<Option<&'static str>, u8>
where
    D::State: Clone + Send + Sync,
{
    let Some(name) = flag else { return Ok(None) };
    let bodies = D::bodies();
    if let Some(b) = bodies.iter().find(|b| **b == name) {
        return Ok(Some(b));
    }
    let domain = D::domain_info().name;
    let hint = if bodies.is_empty() {
        format!("the `{domain}` domain has one body: drop `--body`")
    } else {
        match diag::did_you_mean(name, bodies.iter().copied()) {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("the `{domain}` bodies are: {}", bodies.join(", ")),
        }
    };
    print_plain(
        ctx,
        &Diagnostic::error("E0515", format!("unknown body `{name}`")).with_hint(hint),
    );
    Err(2)
}

/// `--fuel`: a positive number of steps, for domains that have a fuel; else a usage error.
pub(super) fn fuel_flag<D: Env>(ctx: &Ctx, flag: Option<u64>) -> Result<Option<u64>, u8>
where
    D::State: Clone + Send + Sync,
{
    let Some(n) = flag else { return Ok(None) };
    if D::has_fuel() && (1..=1_000_000).contains(&n) {
        return Ok(Some(n));
    }
    let domain = D::domain_info().name;
    let hint = if D::has_fuel() {
        "give a fuel from 1 to 1000000".to_string()
    } else {
        format!("the `{domain}` domain sets its own budget: drop `--fuel`")
    };
    print_plain(
        ctx,
        &Diagnostic::error("E0514", format!("bad fuel `{n}`")).with_hint(hint),
    );
    Err(2)
}

/// What `--body` and `--fuel` ask of every episode.
#[derive(Clone, Copy, Debug, Default)]
pub struct Overrides {
    pub body: Option<&'static str>,
    pub fuel: Option<u64>,
}

impl Overrides {
    /// The flags that give these overrides (` --body B --fuel F`, empty for none).
    pub fn flags(&self) -> String {
        let mut s = String::new();
        if let Some(b) = self.body {
            s.push_str(&format!(" --body {b}"));
        }
        if let Some(f) = self.fuel {
            s.push_str(&format!(" --fuel {f}"));
        }
        s
    }

    pub(super) fn of<D: Env>(
        ctx: &Ctx,
        body: Option<&str>,
        fuel: Option<u64>,
    ) -> Result<Overrides, u8>
    where
        D::State: Clone + Send + Sync,
    {
        Ok(Overrides {
            body: body_flag::<D>(ctx, body)?,
            fuel: fuel_flag::<D>(ctx, fuel)?,
        })
    }

    /// Apply to `d` (its current episode starts again).
    pub(super) fn apply<D: Env>(self, d: &mut D)
    where
        D::State: Clone + Send + Sync,
    {
        if let Some(b) = self.body {
            d.set_body(b);
        }
        if let Some(f) = self.fuel {
            d.set_fuel(f);
        }
    }
}

/// A new episode of `task` with the overrides.
pub(super) fn new_env<D: Env>(task: D::Task, o: Overrides) -> D
where
    D::State: Clone + Send + Sync,
{
    let mut d = D::new(task);
    o.apply(&mut d);
    d
}

/// `--env` of the commands that run no program file (`synth`, `world`, `curriculum`): an unknown
/// name is a usage error.
pub(super) fn unknown_env(ctx: &Ctx, env: &str) -> u8 {
    print_plain(ctx, &crate::session::unknown_env(env));
    2
}

/// `--task` of the commands that need one and run no program file (`synth`, `world`).
pub(super) fn required_task<D: Env>(ctx: &Ctx, task: &str) -> Result<D::Task, u8>
where
    D::State: Clone + Send + Sync,
{
    task_flag::<D>(ctx, Some(task))?.ok_or(2)
}

/// The task a program file's name suggests: its stem up to the first dot (`maze.regus`,
/// `maze.leftwall.regus` → `maze`).
fn stem_task<D: Env>(file: &Path) -> Option<D::Task>
where
    D::State: Clone + Send + Sync,
{
    let name = file.file_name().and_then(|s| s.to_str()).unwrap_or("");
    D::task_from_name(name.split('.').next().unwrap_or(""))
}

fn no_task<D: Env>(ctx: &Ctx) -> u8
where
    D::State: Clone + Send + Sync,
{
    let names: Vec<&str> = D::tasks().into_iter().map(D::task_name).collect();
    print_plain(
        ctx,
        &Diagnostic::error("E0505", "no task given")
            .with_hint(format!("pass `--task T` (one of {})", names.join(", "))),
    );
    2
}

/// Pick the task of a world: the flag, else the world's `task` line, else the program's stem; then
/// check that the world has what the task reads.
fn world_task<D: Env>(
    w: &D::State,
    spans: &D::Spans,
    flag: Option<D::Task>,
    file: &Path,
) -> Result<D::Task, Diagnostic>
where
    D::State: Clone + Send + Sync,
{
    D::world_task(w, spans, flag, stem_task::<D>(file))
}

/// Read and check a world file; its diagnostics are rendered against the session's source map.
fn load_world<D: Env>(
    ctx: &Ctx,
    s: &mut Session,
    path: &Path,
    format: Format,
) -> Result<(D::State, FileId, D::Spans), u8>
where
    D::State: Clone + Send + Sync,
{
    let bytes = std::fs::read(path).map_err(|e| {
        print_plain(
            ctx,
            &Diagnostic::error("E0501", format!("cannot read `{}`: {e}", path.display())),
        );
        1u8
    })?;
    let mut pre = Vec::new();
    let id =
        crate::resolve::add_file_bytes(&mut s.map, path.display().to_string(), bytes, &mut pre);
    if !pre.is_empty() {
        report(ctx, s, &pre, format);
        return Err(1);
    }
    match D::parse_world(s.map.text(id), id) {
        Ok((w, spans)) => Ok((w, id, spans)),
        Err(d) => {
            report(ctx, s, &[d], format);
            Err(1)
        }
    }
}

fn outcome_json(o: &Outcome) -> serde_json::Value {
    json!({
        "reward": o.reward,
        "steps": o.steps,
        "terminated_by": o.terminated_by.as_str(),
    })
}

pub fn run(ctx: &Ctx, a: RunArgs) -> u8 {
    let (s, program) = match compile(ctx, &a.compile, &a.file, a.check_annotations, a.format) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let name = program.domain.name;
    crate::with_env!(name, D => run_in::<D>(ctx, a, s, program))
        .expect("a compiled program's domain is registered")
}

fn run_in<D: Env>(ctx: &Ctx, a: RunArgs, mut s: Session, program: Program) -> u8
where
    D::State: Clone + Send + Sync,
{
    let flag = match task_flag::<D>(ctx, a.task.as_deref()) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let body = match Overrides::of::<D>(ctx, a.body.as_deref(), a.fuel) {
        Ok(b) => b,
        Err(code) => return code,
    };
    let world = match &a.world {
        Some(p) => match load_world::<D>(ctx, &mut s, p, a.format) {
            Ok(w) => Some(w),
            Err(code) => return code,
        },
        None => None,
    };
    let task = match &world {
        Some((w, _, spans)) => match world_task::<D>(w, spans, flag, &a.file) {
            Ok(t) => t,
            Err(d) => {
                report(ctx, &s, &[d], a.format);
                return 1;
            }
        },
        None => match flag.or_else(|| stem_task::<D>(&a.file)) {
            Some(t) => t,
            None => return no_task::<D>(ctx),
        },
    };
    let mut env = match super::env::episode::<D>(task, a.size) {
        Ok(e) => e,
        Err(d) => {
            print_plain(ctx, &d);
            return 2;
        }
    };
    body.apply(&mut env);
    env.set_recording(a.render || a.svg.is_some());
    match &world {
        Some((w, _, _)) => env.reset_state(w),
        None => env.reset_seed(a.seed.unwrap_or(0)),
    }
    let mut trace = Trace::default();
    let outcome = eval::run_observed(&program, &mut env, Limits::default(), &mut trace);
    if let Some(path) = &a.svg {
        let svg = env.svg(a.animate);
        if let Err(e) = std::fs::write(path, svg) {
            print_plain(
                ctx,
                &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
            );
            return 1;
        }
    }
    let violation = outcome.violation.map(|v| {
        Diagnostic::error(
            "E0301",
            format!(
                "{} violated",
                if v.is_pre {
                    "precondition"
                } else {
                    "postcondition"
                }
            ),
        )
        .with_label(v.annotation, "this condition does not hold")
        .with_secondary(
            v.statement,
            if v.is_pre {
                "on entry to this statement"
            } else {
                "on exit from this statement"
            },
        )
        .with_hint("the annotation does not describe every state this run meets")
    });
    let start = match &world {
        Some((_, id, _)) => json!({ "world": s.map.name(*id) }),
        None => json!({ "seed": a.seed.unwrap_or(0) }),
    };
    match a.format {
        Format::Json => {
            let mut v = outcome_json(&outcome);
            v["task"] = json!(D::task_name(task));
            v["skills"] = json!(outcome.skills);
            if let Some(obj) = start.as_object() {
                for (k, x) in obj {
                    v[k] = x.clone();
                }
            }
            if a.trace {
                v["trace"] = trace
                    .steps
                    .iter()
                    .map(|t| {
                        let (line, col) = s.map.get(t.span.file).line_col(t.span.start as usize);
                        json!({ "skill": program.skill_name(t.skill), "reward": t.reward, "line": line, "column": col })
                    })
                    .collect();
            }
            if let Some(d) = &violation {
                v["violation"] = serde_json::to_value(diag::to_json(&s.map, d)).unwrap_or_default();
            }
            outln!("{v}");
        }
        Format::Human => {
            let frames = if a.render {
                env.ascii_frames(ctx.color == crate::diag::ColorChoice::Always)
            } else {
                Vec::new()
            };
            if let Some(f) = frames.first() {
                outln!("initial state:\n{f}");
            }
            let mut total = initial_reward(&outcome, &trace);
            for (i, t) in trace.steps.iter().enumerate() {
                total += t.reward;
                if a.trace {
                    let (line, col) = s.map.get(t.span.file).line_col(t.span.start as usize);
                    outln!(
                        "{:>6}  {:<12} reward {:+.6}  total {:.6}  at {}:{}:{}",
                        i + 1,
                        program.skill_name(t.skill),
                        t.reward,
                        total,
                        s.map.name(t.span.file),
                        line,
                        col
                    );
                }
                if let Some(f) = frames.get(i + 1) {
                    outln!(
                        "after step {} ({}):\n{f}",
                        i + 1,
                        program.skill_name(t.skill),
                    );
                }
            }
            let from = match &world {
                Some((_, id, _)) => format!("world {}", s.map.name(*id)),
                None => format!("seed {}", a.seed.unwrap_or(0)),
            };
            outln!(
                "reward {}  steps {}  terminated by {}  (task {}, {})",
                fmt_reward(outcome.reward),
                outcome.steps,
                outcome.terminated_by,
                D::task_name(task),
                from
            );
        }
    }
    if let Some(d) = violation {
        err!("{}", s.render(&[d], ctx.color));
        return 1;
    }
    0
}

fn initial_reward(o: &Outcome, t: &Trace) -> f64 {
    o.reward - t.steps.iter().map(|s| s.reward).sum::<f64>()
}

/// Rewards print with up to six decimals, without float noise (`1`, `0.25`, `0.333333`).
fn fmt_reward(r: f64) -> String {
    let s = format!("{:.6}", r + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

pub(super) fn parse_seeds(text: &str) -> Option<std::ops::Range<u64>> {
    let (a, b) = text.split_once("..")?;
    let a: u64 = a.trim().parse().ok()?;
    let b: u64 = b.trim().parse().ok()?;
    (a <= b && b - a <= 100_000_000).then_some(a..b)
}

fn collect_worlds(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Diagnostic> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| {
                    Diagnostic::error("E0501", format!("cannot read `{}`: {e}", p.display()))
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "world"))
                .collect();
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

enum Start {
    Seed(u64),
    World(usize),
}

pub fn eval(ctx: &Ctx, a: EvalArgs) -> u8 {
    let (s, program) = match compile(ctx, &a.compile, &a.file, a.check_annotations, a.format) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let name = program.domain.name;
    crate::with_env!(name, D => eval_in::<D>(ctx, a, s, program))
        .expect("a compiled program's domain is registered")
}

fn eval_in<D: Env>(ctx: &Ctx, a: EvalArgs, mut s: Session, program: Program) -> u8
where
    D::State: Clone + Send + Sync,
{
    let flag = match task_flag::<D>(ctx, a.task.as_deref()) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let body = match Overrides::of::<D>(ctx, a.body.as_deref(), a.fuel) {
        Ok(b) => b,
        Err(code) => return code,
    };
    // Every episode runs the same task: the flag's, else the first world's, else the file stem's.
    let mut task = flag;
    let mut worlds: Vec<(D::State, FileId)> = Vec::new();
    let starts: Vec<Start> = if a.worlds.is_empty() {
        let text = a.seeds.as_deref().unwrap_or("0..1000");
        match parse_seeds(text) {
            Some(r) => r.map(Start::Seed).collect(),
            None => {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0507", format!("bad seed range `{text}`"))
                        .with_hint("write a half-open range such as `0..1000`"),
                );
                return 2;
            }
        }
    } else {
        let files = match collect_worlds(&a.worlds) {
            Ok(f) => f,
            Err(d) => {
                print_plain(ctx, &d);
                return 1;
            }
        };
        for f in &files {
            match load_world::<D>(ctx, &mut s, f, a.format) {
                Ok((w, id, spans)) => {
                    match world_task::<D>(&w, &spans, task, &a.file) {
                        Ok(t) => task = Some(t),
                        Err(d) => {
                            report(ctx, &s, &[d], a.format);
                            return 1;
                        }
                    }
                    worlds.push((w, id));
                }
                Err(code) => return code,
            }
        }
        (0..worlds.len()).map(Start::World).collect()
    };
    let task = match task.or_else(|| stem_task::<D>(&a.file)) {
        Some(t) => t,
        None => return no_task::<D>(ctx),
    };
    if let Err(d) = super::env::episode::<D>(task, a.size) {
        print_plain(ctx, &d);
        return 2;
    }
    // Checked above: every worker's episode is drawn at the same side.
    let size = a.size;
    let fresh = move || {
        let mut d = super::env::episode::<D>(task, size).unwrap_or_else(|_| D::new(task));
        body.apply(&mut d);
        d
    };
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads.unwrap_or(0))
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            print_plain(
                ctx,
                &Diagnostic::error("E0508", format!("cannot start worker threads: {e}")),
            );
            return 2;
        }
    };
    let outcomes: Vec<Outcome> = pool.install(|| {
        starts
            .par_iter()
            .map_init(fresh, |k, st| {
                match st {
                    Start::Seed(seed) => k.reset_seed(*seed),
                    Start::World(i) => k.reset_state(&worlds[*i].0),
                }
                eval::run(&program, k, Limits::default())
            })
            .collect()
    });
    let judge = D::new(task);
    let stats = Stats::of(&outcomes, |o| judge.success(o.reward, o.terminated_by));
    if let Some(path) = &a.report {
        let start = |i: usize, record: bool| {
            let mut k = fresh();
            k.set_recording(record);
            match &starts[i] {
                Start::Seed(seed) => k.reset_seed(*seed),
                Start::World(w) => k.reset_state(&worlds[*w].0),
            }
            k
        };
        let runs = super::report::runs::<D>(task, &outcomes, |i| match &starts[i] {
            Start::Seed(seed) => (
                format!("seed {seed}"),
                format!("--seed {seed}"),
                crate::report::Set::Eval,
            ),
            Start::World(w) => {
                let name = s.map.name(worlds[*w].1).to_string();
                (
                    name.clone(),
                    format!("--world {name}"),
                    crate::report::Set::Eval,
                )
            }
        });
        let chosen = crate::report::choose(&runs, a.report_episodes);
        let shown = pool.install(|| super::report::pictures::<D>(&program, &chosen, &start));
        let page = crate::report::Page {
            kind: "eval",
            command: super::report::command_line(),
            info: D::domain_info(),
            task: D::task_name(task).to_string(),
            program: std::fs::read_to_string(&a.file).unwrap_or_default(),
            program_file: a.file.display().to_string(),
            synth: None,
            runs,
            shown,
        };
        if let Err(code) = super::report::write(ctx, path, &page) {
            return code;
        }
    }
    let violated = outcomes.iter().filter(|o| o.violation.is_some()).count();
    let first_violation = starts
        .iter()
        .zip(&outcomes)
        .find_map(|(st, o)| o.violation.map(|v| (st, v)));
    let start_name = |st: &Start| match st {
        Start::Seed(seed) => format!("seed {seed}"),
        Start::World(i) => s.map.name(worlds[*i].1).to_string(),
    };
    match a.format {
        Format::Json => {
            let results: Vec<serde_json::Value> = starts
                .iter()
                .zip(&outcomes)
                .map(|(st, o)| {
                    let mut v = outcome_json(o);
                    match st {
                        Start::Seed(seed) => v["seed"] = json!(seed),
                        Start::World(i) => v["world"] = json!(s.map.name(worlds[*i].1)),
                    }
                    if a.check_annotations {
                        v["violation"] =
                            json!(o.violation.map(|x| if x.is_pre { "pre" } else { "post" }));
                    }
                    v
                })
                .collect();
            let mut v = json!({
                "task": D::task_name(task),
                "episodes": outcomes.len(),
                "mean_reward": stats.mean,
                "std_reward": stats.std,
                "success_rate": stats.success,
                "results": results,
            });
            if a.check_annotations {
                v["annotation_violations"] = json!(violated);
            }
            outln!("{v}");
        }
        Format::Human => {
            outln!(
                "task {}  episodes {}  mean reward {:.4}  std {:.4}  success {:.1}%",
                D::task_name(task),
                outcomes.len(),
                stats.mean,
                stats.std,
                stats.success * 100.0
            );
            let mut counts: Vec<(Termination, usize)> = Vec::new();
            for o in &outcomes {
                match counts.iter_mut().find(|(t, _)| *t == o.terminated_by) {
                    Some(c) => c.1 += 1,
                    None => counts.push((o.terminated_by, 1)),
                }
            }
            let parts: Vec<String> = counts.iter().map(|(t, n)| format!("{t} {n}")).collect();
            outln!("terminated by: {}", parts.join(", "));
            if a.check_annotations {
                match first_violation {
                    None => outln!("annotations: held on every episode"),
                    Some((st, v)) => {
                        let (line, col) = s
                            .map
                            .get(v.annotation.file)
                            .line_col(v.annotation.start as usize);
                        outln!(
                            "annotations: violated on {violated} of {} episodes (first: {}, the {} at {line}:{col})",
                            outcomes.len(),
                            start_name(st),
                            if v.is_pre { "@pre" } else { "@post" }
                        );
                    }
                }
            }
        }
    }
    0
}

/// Summary figures of an evaluation.
pub struct Stats {
    pub mean: f64,
    /// Population standard deviation.
    pub std: f64,
    /// Fraction of episodes whose reward reached `goal` (within 1e-9).
    pub success: f64,
}

impl Stats {
    pub fn of(outcomes: &[Outcome], success: impl Fn(&Outcome) -> bool) -> Stats {
        let n = outcomes.len().max(1) as f64;
        let mean = outcomes.iter().map(|o| o.reward).sum::<f64>() / n;
        let var = outcomes
            .iter()
            .map(|o| (o.reward - mean).powi(2))
            .sum::<f64>()
            / n;
        let success = outcomes.iter().filter(|o| success(o)).count() as f64 / n;
        Stats {
            mean,
            std: var.sqrt(),
            success,
        }
    }
}
