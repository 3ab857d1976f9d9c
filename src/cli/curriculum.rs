//! `regusc curriculum FILE`: curriculum synthesis (paper Sec. 4.5). The tasks of a curriculum are
//! synthesized in order; each solution is lifted to a procedure over a typed parameter and written
//! as a library module, and later tasks are offered those procedures as actions (each with the
//! objects the description names). A rerun goes on from the programs already written.

use super::env::Env;
use super::run::unknown_env;
use super::{print_plain, Ctx, Format};
use crate::diag::Diagnostic;
use crate::session::Session;
use crate::synth::{self, lift, Vocabulary};
use serde::Deserialize;
use serde_json::json;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// How many seeds an earlier task's program is replayed on, in its task and in the one that starts
/// from it.
const REPLAY: usize = 200;

#[derive(clap::Args, Debug)]
pub struct CurriculumArgs {
    /// The curriculum description (JSON: the domain, the tasks in order, each task's vocabulary,
    /// the earlier skills it may call, and how its solution is lifted).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Where the programs (`<task>.regus`) and library modules (`lib/<skill>.regus`) are written,
    /// and read back by a rerun.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// The ablation: no task may call the skills of earlier ones or start from their programs.
    #[arg(long)]
    pub no_curriculum: bool,
    /// Synthesize every task again, also where a program is already written.
    #[arg(long)]
    pub fresh: bool,
    /// Go on past a task whose program solves the search seeds but not every evaluation seed:
    /// write it (its header says how well it does) and lift it like the others.
    #[arg(long)]
    pub keep_going: bool,
    /// Write each task's search, a JSON line per pop of the completer's queue, to `DIR/<task>.jsonl`
    /// (as `regusc synth --search-log`).
    #[arg(long, value_name = "DIR")]
    pub search_log: Option<PathBuf>,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
    /// Seconds between two writes of a task's checkpoint (`DIR/<task>.checkpoint.json`, written
    /// while its search runs and when it is stopped, removed once the task is done; a rerun
    /// goes on from it) at least (default 30; 0: after every rollout).
    #[arg(long, value_name = "SECS", value_parser = super::synth::parse_interval)]
    pub checkpoint_every: Option<f64>,
    /// Stop a task's search, as at its timeout, once the process holds this much memory (as
    /// `regusc synth --max-memory`: `512M`, `4G`).
    #[arg(long, value_name = "SIZE", value_parser = super::synth::parse_size)]
    pub max_memory: Option<u64>,
    /// Shift every task's search seed by N (a step's `seed`, default 0, plus N): another search
    /// of the same curriculum. Write each shift to its own `--out` (a rerun keeps the programs
    /// already there).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
}

/// The seeds every accepted program is also measured on, apart from the evaluation seeds (which
/// the search validates on, and whose failures join its search seeds): 100000..101000, or the
/// first later block of 1000 (200000.., 300000.., ...) that the evaluation seeds leave alone. No
/// search or check seed counts among them either.
pub fn fresh_seeds(eval: &std::ops::Range<u64>) -> std::ops::Range<u64> {
    const BLOCK: u64 = 100_000;
    if !(BLOCK < eval.end && eval.start < BLOCK + 1000) {
        return BLOCK..BLOCK + 1000;
    }
    // The first block that starts at or after the evaluation seeds' end.
    match eval.end.div_ceil(BLOCK).checked_mul(BLOCK) {
        Some(start) if start.checked_add(1000).is_some() => start..start + 1000,
        _ => 0..0,
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
#[doc(hidden)]
pub struct Curriculum {
    env: String,
    /// The seeds every solution is accepted on, `A..B` (the artifact: 1..1000).
    #[serde(default = "default_eval_seeds")]
    eval_seeds: String,
    tasks: Vec<Step>,
}

fn default_eval_seeds() -> String {
    "1..1000".to_string()
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct Step {
    task: String,
    /// The predicate instances of the task's conditions and abstract states (`present(goal)`).
    predicates: Vec<String>,
    /// The skill applications the completer may use (`move()`, `pickup(key)`).
    actions: Vec<String>,
    /// Calls of earlier tasks' skills offered as actions (`crossingGet(goal)`).
    #[serde(default)]
    uses: Vec<String>,
    /// How the solution becomes a skill for later tasks.
    lift: Option<LiftSpec>,
    /// A sketch to complete instead of searching for one (the artifact starts some tasks so).
    sketch: Option<String>,
    /// Start from an earlier task's program: the completer extends it with conditionals where it
    /// meets states it has not seen (the artifact starts lockedRoom and doorKey so).
    start: Option<String>,
    /// With `start`: widen the earlier program's conditions over this task's runs too (default
    /// true). False keeps the conditions the earlier task saw, so that every situation new in this
    /// task is a breakpoint where a conditional may go (the artifact's Ant hand-over, where both
    /// tasks have the same predicates).
    replay_here: Option<bool>,
    /// Wall-clock budget in seconds (default 120).
    timeout: Option<f64>,
    seed: Option<u64>,
    seeds: Option<usize>,
    rollouts: Option<usize>,
    pops: Option<usize>,
    lambda: Option<f64>,
    /// Check seeds a solution must also pass inside the completer (`regusc synth --checks`).
    checks: Option<usize>,
    /// Rounds of held-out validation, each adding a failing seed to the search (default 20).
    rounds: Option<usize>,
    /// Predicates conditions may test but the abstract state leaves out (the artifact leaves
    /// `has_key` out of LockedRoom's).
    #[serde(default)]
    unobserved: Vec<String>,
    /// Actions whose inferred conditions stay `true`, never a breakpoint (Fetch's `idle()`, as
    /// the artifact gives every `idle` all-DNC states). Default: those the domain's own
    /// vocabulary for the task leaves unconditioned.
    unconditioned: Option<Vec<String>>,
    /// The success on the evaluation seeds at which a solution is accepted (default: the
    /// domain's `--enough` for the task, else 1: every seed). Fetch's slip can fail any program.
    enough: Option<f64>,
    /// Candidates with more skill calls are not queued (default 20, the artifact's).
    max_actions: Option<usize>,
    /// Conditionals on demand may also go before the `if`s that precede the call (the
    /// artifact's case 1; default false).
    branch_before_ifs: Option<bool>,
    /// Conditionals on demand open a loop on their condition, `if (ℓ) { a; while (ℓ) { ?? } ?? }`
    /// (the artifact's Ant completer; the domain's default otherwise).
    branch_loops: Option<bool>,
    /// Later uses the solution must serve too (the artifact's post-conditions): the lifted skill,
    /// called on `object`, must end facing it (or at `task`'s goal) on `seeds` of `task`, never
    /// out of fuel.
    #[serde(default)]
    also: Vec<Also>,
}

impl Step {
    /// The predicate instances whose truth ends this task's runs (its lift's `until`, of the
    /// lifted object).
    fn ends(&self, full: &Vocabulary) -> Vec<(crate::domain::Id, crate::ir::Args)> {
        self.lift
            .iter()
            .filter_map(|l| {
                let until = l.until.as_ref()?;
                full.instance_named(&format!("{until}({})", l.object))
            })
            .collect()
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct Also {
    task: String,
    object: String,
    seeds: String,
}

#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
struct LiftSpec {
    name: String,
    object: String,
    #[serde(default = "default_param")]
    param: String,
    #[serde(rename = "type")]
    ty: String,
    /// A predicate (`present`): the task's run ends once it holds of the object, and the lifted
    /// skill returns once it holds of its parameter (`roomGet(key)` stops facing the key).
    until: Option<String>,
}

impl LiftSpec {
    fn how(&self) -> lift::Lift<'_> {
        lift::Lift {
            name: &self.name,
            object: &self.object,
            param: &self.param,
            ty: &self.ty,
            until: self.until.as_deref(),
        }
    }
}

fn default_param() -> String {
    "o".to_string()
}

/// One task's outcome, for the table.
struct Row {
    task: String,
    status: &'static str,
    seconds: f64,
    rollouts: usize,
    programs: u64,
    env_steps: u64,
    success: Option<f64>,
    /// The written program's success on the [`fresh_seeds`].
    fresh: Option<f64>,
    /// The search's seeds (none for a program read back).
    search_seeds: Vec<u64>,
}

pub(crate) fn curriculum(ctx: &Ctx, a: CurriculumArgs) -> u8 {
    let text = match std::fs::read_to_string(&a.file) {
        Ok(t) => t,
        Err(e) => {
            print_plain(
                ctx,
                &Diagnostic::error("E0501", format!("cannot read `{}`: {e}", a.file.display())),
            );
            return 1;
        }
    };
    let c = match read(&text) {
        Ok(c) => c,
        Err(e) => {
            print_plain(
                ctx,
                &Diagnostic::error(
                    "E0511",
                    format!("`{}` is not a curriculum: {e}", a.file.display()),
                )
                .with_hint("see programs/minigrid/curriculum.json for the fields"),
            );
            return 2;
        }
    };
    crate::with_env!(c.env.as_str(), D => run_curriculum::<D>(ctx, &a, &c))
        .unwrap_or_else(|| unknown_env(ctx, &c.env))
}

/// A curriculum file's text as a [`Curriculum`] (the JSON reader `regusc curriculum` uses).
#[doc(hidden)]
pub fn read(text: &str) -> Result<Curriculum, serde_json::Error> {
    serde_json::from_str(text)
}

/// The seeds after the evaluation ones on which an earlier task's program is replayed in this
/// task (empty where the evaluation seeds end at the last seed).
fn replay_seeds(eval: &std::ops::Range<u64>) -> std::ops::Range<u64> {
    eval.end..eval.end.saturating_add(REPLAY as u64)
}

/// For the fuzz targets: read a curriculum and make the checks of its fields that need no search
/// (the domain, the seed ranges, each task's name and vocabulary, its sketch, its lift), as
/// `regusc curriculum` makes them. `Err` names the first problem.
#[doc(hidden)]
pub fn preflight(text: &str) -> Result<usize, String> {
    let c = read(text).map_err(|e| e.to_string())?;
    crate::with_env!(c.env.as_str(), D => preflight_in::<D>(&c))
        .unwrap_or_else(|| Err(format!("unknown env `{}`", c.env)))
}

fn preflight_in<D: Env + Sync + 'static>(c: &Curriculum) -> Result<usize, String>
where
    D::State: Clone + Send + Sync,
    D::Task: 'static,
{
    let eval = super::run::parse_seeds(&c.eval_seeds).ok_or("bad eval_seeds")?;
    let _ = replay_seeds(&eval);
    let info = D::domain_info();
    let mut s = Session::with_env(info.name);
    let id = s.add_source("<curriculum>", "");
    let full = match s.compile(id).program {
        Some(p) => Vocabulary::new(&p.declarations, info),
        None => return Err("the domain does not check".to_string()),
    };
    for step in &c.tasks {
        D::task_from_name(&step.task).ok_or("unknown task")?;
        let mut vocab = full.restrict(&step.predicates, &step.actions)?;
        vocab.leave_out(&step.unobserved)?;
        let task = D::task_from_name(&step.task).ok_or("unknown task")?;
        unconditioned(&mut vocab, step, D::synth_config(task).vocabulary)?;
        if step.enough.is_some_and(|e| !(0.0..=1.0).contains(&e)) {
            return Err("bad enough".to_string());
        }
        for also in &step.also {
            D::task_from_name(&also.task).ok_or("unknown task")?;
            super::run::parse_seeds(&also.seeds).ok_or("bad seeds")?;
        }
        if let Some(text) = &step.sketch {
            let mut s = Session::with_env(info.name);
            s.options.sketch = true;
            let id = s.add_source("<sketch>", format!("import {};\n{text}", info.name));
            let compiled = s.compile(id);
            let p = compiled.program.ok_or("the sketch does not check")?;
            synth::sketch_from_ir_ending(&p, &vocab, &step.ends(&full))
                .map_err(|_| "the synthesizer cannot complete this sketch")?;
        }
        if let Some(l) = &step.lift {
            let first = vocab.actions.first().map(|a| a.text.clone());
            let source = format!("import {};\n{};\n", info.name, first.unwrap_or_default());
            let module = lift::lift(&source, &l.how())?;
            let mut s = Session::with_env(info.name);
            let id = s.add_source("<lifted>", module);
            let _ = s.compile(id);
        }
    }
    Ok(c.tasks.len())
}

/// Mark the step's unconditioned actions (its own list, or the domain's for the task); `Err`
/// names one that is not among the step's actions.
fn unconditioned(
    vocab: &mut Vocabulary,
    step: &Step,
    domain: Option<synth::TaskVocabulary>,
) -> Result<(), String> {
    let names: Vec<String> = match &step.unconditioned {
        Some(names) => names.clone(),
        None => domain
            .map(|v| v.unconditioned.iter().map(|s| s.to_string()).collect())
            .unwrap_or_default(),
    };
    for name in &names {
        let Some(a) = vocab.actions.iter_mut().find(|a| a.text == *name) else {
            if step.unconditioned.is_some() {
                return Err(format!(
                    "`unconditioned` names `{name}`, not one of the actions"
                ));
            }
            continue;
        };
        a.unconditioned = true;
    }
    Ok(())
}

fn bad(ctx: &Ctx, msg: String, hint: &str) -> u8 {
    print_plain(ctx, &Diagnostic::error("E0511", msg).with_hint(hint));
    2
}

fn run_curriculum<D: Env + Sync + 'static>(ctx: &Ctx, a: &CurriculumArgs, c: &Curriculum) -> u8
where
    D::State: Clone + Send + Sync,
    D::Task: 'static,
{
    let Some(eval) = super::run::parse_seeds(&c.eval_seeds) else {
        return bad(
            ctx,
            format!("bad eval_seeds `{}`", c.eval_seeds),
            "write a half-open range such as `1..1000`",
        );
    };
    let fresh_range = fresh_seeds(&eval);
    let out = a.out.clone();
    if let Err(e) = std::fs::create_dir_all(out.join("lib")) {
        print_plain(
            ctx,
            &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", out.display())),
        );
        return 1;
    }
    let info = D::domain_info();
    let session = || {
        let mut s = Session::with_env(info.name);
        s.loader.lib_dirs = vec![out.clone()];
        s
    };
    let full = {
        let mut s = session();
        let id = s.add_source("<curriculum>", "");
        match s.compile(id).program {
            Some(p) => Vocabulary::new(&p.declarations, info),
            None => return 1,
        }
    };
    // The skills lifted so far: procedure name → module path.
    let mut skills: Vec<(String, String)> = Vec::new();
    let mut rows = Vec::new();
    let every = Duration::from_secs_f64(a.checkpoint_every.unwrap_or(30.0));
    let interrupt = super::synth::interrupt_flag();
    let memory = a
        .max_memory
        .map(|b| std::sync::Arc::new(synth::complete::MemoryBound::new(b)));
    let started = Instant::now();
    let mut failed = false;
    for step in &c.tasks {
        let Some(task) = D::task_from_name(&step.task) else {
            return bad(
                ctx,
                format!("unknown task `{}`", step.task),
                &format!(
                    "the tasks of {}: {}",
                    info.name,
                    D::tasks()
                        .into_iter()
                        .map(D::task_name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
        };
        let name = D::task_name(task);
        let program_path = out.join(format!("{name}.regus"));
        let record = |skills: &mut Vec<(String, String)>| {
            if let Some(l) = &step.lift {
                skills.push((l.name.clone(), format!("lib.{}", l.name)));
            }
        };
        let validate = |source: &str, seeds: std::ops::Range<u64>| -> Vec<f64> {
            synth::validate(session(), source, seeds, &|| D::new(task))
        };
        let lifted_ok = step
            .lift
            .as_ref()
            .is_none_or(|l| out.join("lib").join(format!("{}.regus", l.name)).exists());
        if !a.fresh && program_path.exists() && lifted_ok {
            // Written by an earlier run: go on from it.
            let source = std::fs::read_to_string(&program_path).unwrap_or_default();
            let rewards = validate(&source, eval.clone());
            let ok = rewards.iter().filter(|r| **r >= 1.0 - 1e-9).count();
            rows.push(Row {
                task: name.to_string(),
                status: "resumed",
                seconds: 0.0,
                rollouts: 0,
                programs: 0,
                env_steps: 0,
                success: Some(ok as f64 / rewards.len().max(1) as f64),
                fresh: {
                    let f = validate(&source, fresh_range.clone());
                    let ok = f.iter().filter(|r| **r >= 1.0 - 1e-9).count();
                    Some(ok as f64 / f.len().max(1) as f64)
                },
                search_seeds: Vec::new(),
            });
            record(&mut skills);
            continue;
        }
        // The task's vocabulary, and the earlier skills it may call.
        let mut vocab = match full.restrict(&step.predicates, &step.actions) {
            Ok(v) => v,
            Err(e) => {
                return bad(
                    ctx,
                    format!("{name}: {e}"),
                    "write predicates and actions as in ReGuS, e.g. `present(goal)`, `move()`",
                )
            }
        };
        if let Err(e) = vocab.leave_out(&step.unobserved) {
            return bad(
                ctx,
                format!("{name}: {e}"),
                "`unobserved` names some of the task's `predicates`",
            );
        }
        if let Err(e) = unconditioned(&mut vocab, step, D::synth_config(task).vocabulary) {
            return bad(
                ctx,
                format!("{name}: {e}"),
                "`unconditioned` names some of the task's `actions`",
            );
        }
        if step.enough.is_some_and(|e| !(0.0..=1.0).contains(&e)) {
            return bad(
                ctx,
                format!("{name}: bad enough"),
                "`enough` is a success rate between 0 and 1",
            );
        }
        let mut imports = Vec::new();
        if !a.no_curriculum {
            for call in &step.uses {
                let callee = call.split('(').next().unwrap_or("").trim().to_string();
                let Some((_, module)) = skills.iter().find(|(n, _)| *n == callee) else {
                    return bad(
                        ctx,
                        format!("{name}: `{call}` is no skill of an earlier task"),
                        "`uses` names calls of skills that earlier tasks `lift`",
                    );
                };
                let mut s = session();
                let src = format!("import {};\nimport {module};\n{call};\n", info.name);
                let id = s.add_source("<call>", src);
                let compiled = s.compile(id);
                let Some(program) = compiled.program else {
                    err!("{}", s.render(&compiled.diagnostics, ctx.color));
                    return 1;
                };
                vocab.add_call(call.clone(), callee.clone(), program);
                if !imports.contains(module) {
                    imports.push(module.clone());
                }
            }
        }
        let start_text = match step.start.as_ref().filter(|_| !a.no_curriculum) {
            None => None,
            Some(t) => {
                let path = out.join(format!("{t}.regus"));
                match std::fs::read_to_string(&path) {
                    Ok(text) => Some(text),
                    Err(_) => {
                        return bad(
                            ctx,
                            format!("{name}: no program of `{t}` to start from"),
                            "`start` names an earlier task of the curriculum",
                        )
                    }
                }
            }
        };
        let sketch = match start_text.as_ref().or(step.sketch.as_ref()) {
            None => None,
            Some(text) => {
                let mut s = session();
                s.options.sketch = true;
                let text = if text.contains(&format!("import {};", info.name)) {
                    text.clone()
                } else {
                    format!("import {};\n{text}", info.name)
                };
                let id = s.add_source("<sketch>", text);
                let compiled = s.compile(id);
                let Some(p) = compiled.program else {
                    err!("{}", s.render(&compiled.diagnostics, ctx.color));
                    return 1;
                };
                // Reaching the goal ends this task's runs: the skills' stops there are dead.
                match synth::sketch_from_ir_ending(&p, &vocab, &step.ends(&full)) {
                    Ok(mut sk) => {
                        // An earlier task's program: its conditions are those of its own task.
                        let earlier = step.start.as_ref().and_then(|s| {
                            D::task_from_name(s).map(|t| (s, t))
                        });
                        if let Some((start, t)) = earlier {
                            // Where the earlier task's program has been, and where it goes in
                            // this task (seeds after the evaluation ones) — but a predicate the
                            // earlier task did not know stays false, as the artifact copies
                            // abstract states over: those are the situations to handle anew.
                            let known: Vec<String> = c
                                .tasks
                                .iter()
                                .find(|s| s.task == *start)
                                .map(|s| s.predicates.clone())
                                .unwrap_or_default();
                            let fresh = vocab.instances_outside(&known);
                            let before = eval.clone().take(REPLAY).map(|s| D::at_seed(t, s));
                            synth::replay(&mut sk, &vocab, before);
                            if step.replay_here.unwrap_or(true) {
                                let here = replay_seeds(&eval).map(|s| D::at_seed(task, s));
                                synth::replay(&mut sk, &vocab, here);
                            }
                            synth::assume_false(&mut sk, fresh);
                        }
                        Some(sk)
                    }
                    Err(_) => {
                        return bad(
                            ctx,
                            format!("{name}: the synthesizer cannot complete this sketch"),
                            "sketches are loops and branches on one literal of the task's predicates, its actions and `??`",
                        )
                    }
                }
            }
        };
        let mut cfg = D::synth_config(task);
        cfg.seed = step.seed.unwrap_or(0).saturating_add(a.seed);
        if let Some(n) = step.seeds {
            cfg.seeds = n;
        }
        if let Some(r) = step.rollouts {
            cfg.rollouts = r;
        }
        if let Some(p) = step.pops {
            cfg.params.pops = p;
            cfg.params.pops_multi_loop = p;
        }
        if let Some(l) = step.lambda {
            cfg.params.lambda = l;
        }
        if let Some(n) = step.checks {
            cfg.checks = n;
        }
        if let Some(n) = step.rounds {
            cfg.rounds = n;
        }
        if let Some(e) = step.enough {
            cfg.enough = Some(e);
        }
        // The success at which a solution is accepted: every seed, unless the domain or the step
        // says less (the rounds of validation end there too).
        let accept_at = cfg.enough.unwrap_or(1.0);
        if let Some(n) = step.max_actions {
            cfg.params.max_actions = n;
        }
        if let Some(on) = step.branch_before_ifs {
            cfg.params.branch_before_ifs = on;
        }
        if let Some(on) = step.branch_loops {
            cfg.params.branch_shape = crate::synth::rules::Shape::looping(on);
        }
        if !step.also.is_empty() {
            let Some(lift) = step.lift.as_ref() else {
                return bad(
                    ctx,
                    format!("{name}: `also` needs a `lift` object to replace"),
                    "write `lift` with the object the solution is about",
                );
            };
            let mut later = Vec::new();
            for also in &step.also {
                let (Some(t), Some(seeds)) = (
                    D::task_from_name(&also.task),
                    super::run::parse_seeds(&also.seeds),
                ) else {
                    return bad(
                        ctx,
                        format!("{name}: `also` names a task or seeds that do not exist"),
                        "`also` entries are `{\"task\": T, \"object\": O, \"seeds\": \"A..B\"}`",
                    );
                };
                later.push((t, also.object.clone(), seeds));
            }
            let lib = out.clone();
            let env_name = info.name;
            let spec = lift.clone();
            cfg.accept = Some(synth::Accept(std::sync::Arc::new(move |source: &str| {
                // The skill as later tasks will call it: lifted (with its stops), on `object`.
                let Ok(module) = lift::lift(source, &spec.how()) else {
                    return false;
                };
                let name = &spec.name;
                later.iter().all(|(t, object, seeds)| {
                    let text = format!(
                        "{module}\n{name}({object});\n@pre(present({object}))\nturnLeft();\n"
                    );
                    let mut s = Session::with_env(env_name);
                    s.options.keep_annotations = true;
                    s.loader.lib_dirs = vec![lib.clone()];
                    let id = s.add_source("<also>", text);
                    let Some(p) = s.compile(id).program else {
                        return false;
                    };
                    seeds.clone().all(|seed| {
                        let mut d = D::at_seed(*t, seed);
                        let o = crate::eval::run(&p, &mut d, crate::eval::Limits::default());
                        matches!(
                            o.terminated_by,
                            crate::domain::Termination::End | crate::domain::Termination::Goal
                        )
                    })
                })
            })));
        }
        cfg.timeout = Some(Duration::from_secs_f64(step.timeout.unwrap_or(120.0)));
        cfg.holdout_start = eval.start;
        cfg.holdout = eval.end.saturating_sub(eval.start);
        cfg.sketch = sketch;
        cfg.imports = imports;
        let mut log = None;
        if let Some(dir) = &a.search_log {
            let path = dir.join(format!("{name}.jsonl"));
            match std::fs::create_dir_all(dir).and_then(|_| super::synth::open_search_log(&path)) {
                Ok((file, l)) => {
                    cfg.search_log = Some(l);
                    log = Some((file, path));
                }
                Err(e) => {
                    print_plain(
                        ctx,
                        &Diagnostic::error(
                            "E0503",
                            format!("cannot write `{}`: {e}", path.display()),
                        ),
                    );
                    return 1;
                }
            }
        }
        // The task's search checkpoints as it goes; a rerun goes on from where it stopped, if the
        // step is the same (its settings as written, and the ablation or not).
        let checkpoint = out.join(format!("{name}.checkpoint.json"));
        let settings = json!({
            "curriculum_task": rows.len(),
            "step": format!("{step:?}"),
            "no_curriculum": a.no_curriculum,
            "seed_shift": a.seed,
        });
        if !a.fresh && checkpoint.exists() {
            match synth::checkpoint::load(&checkpoint) {
                Ok(cp) if cp.settings == settings => {
                    errln!("{name}: going on from {}", checkpoint.display());
                    cfg.resume = Some(Box::new(cp));
                }
                Ok(_) => errln!(
                    "{name}: {} is another search's; starting afresh",
                    checkpoint.display()
                ),
                Err(e) => errln!("{name}: {e}; starting afresh"),
            }
        }
        cfg.checkpoint = Some(synth::checkpoint::Checkpointing {
            path: checkpoint.clone(),
            every,
            settings,
        });
        cfg.cancel = Some(interrupt.clone());
        cfg.max_memory = memory.clone();
        // The search's own initial states (the ant search's front threshold).
        let make = |seed: u64| D::synth_start(task, seed);
        if a.format == Format::Human && cfg.resume.is_none() {
            errln!("{name}: synthesizing ...");
        }
        let r = synth::synthesize(&vocab, info, &make, &validate, &cfg, &mut |_| {});
        if let Some(e) = &r.checkpoint_error {
            print_plain(
                ctx,
                &Diagnostic::error("E0503", format!("cannot write the checkpoint {e}")),
            );
            return 1;
        }
        if r.cancelled {
            errln!(
                "{name}: stopped; rerun the curriculum to go on from {}",
                checkpoint.display()
            );
            return 130;
        }
        // Done with: the program (or its failure) is the record now.
        let _ = std::fs::remove_file(&checkpoint);
        if let Some((file, path)) = &log {
            if !super::synth::flush_search_log(file) {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0503", format!("cannot write `{}`", path.display())),
                );
                return 1;
            }
        }
        let success = r.validation.as_ref().map(|v| v.success_rate);
        let solved = r.source.is_some() && success.is_some_and(|s| s >= accept_at - 1e-12);
        rows.push(Row {
            task: name.to_string(),
            status: if solved {
                "solved"
            } else if r.source.is_some() {
                "not general"
            } else {
                "unsolved"
            },
            seconds: r.elapsed.as_secs_f64(),
            rollouts: r.rollouts,
            programs: r.counters.programs,
            env_steps: r.counters.env_steps,
            success,
            fresh: None,
            search_seeds: r.search_seeds.clone(),
        });
        let Some(source) = r.source.as_ref().filter(|_| solved || a.keep_going) else {
            // For the record: the best program, which later tasks do not use.
            if let Some(best) = r.source.as_ref().or(r.best_source.as_ref()) {
                let path = out.join(format!("{name}.partial.regus"));
                let rate = success.map_or("no program solved the search seeds".to_string(), |s| {
                    format!("success {:.1}% on seeds {}", s * 100.0, c.eval_seeds)
                });
                let _ = std::fs::write(
                    &path,
                    format!("// {name}: the best program of `regusc curriculum`, not accepted: {rate}.\n{best}"),
                );
            }
            failed = true;
            if a.no_curriculum {
                // Without earlier skills no task needs another's: the ablation goes on.
                continue;
            }
            // Later tasks may need this one's skill: the curriculum stops here.
            break;
        };
        if !solved {
            failed = true;
        }
        // On every evaluation seed, those that joined the search included (the library's tests
        // hold the header to this).
        let rewards = validate(source, eval.clone());
        // Leaving out any seed the search or its checks used (many checks reach this far).
        let fresh: Vec<f64> = fresh_range
            .clone()
            .zip(validate(source, fresh_range.clone()))
            .filter(|(s, _)| !r.search_seeds.contains(s) && !r.check_seeds.contains(s))
            .map(|(_, reward)| reward)
            .collect();
        let rate = |rs: &[f64]| {
            rs.iter().filter(|r| **r >= 1.0 - 1e-9).count() as f64 / rs.len().max(1) as f64
        };
        let mean = |rs: &[f64]| rs.iter().sum::<f64>() / rs.len().max(1) as f64;
        if let Some(row) = rows.last_mut() {
            row.fresh = Some(rate(&fresh));
        }
        let header = format!(
            "// {name}: synthesized by `regusc curriculum` (task {} of {}), {:.2} s, {} programs evaluated.\n// measured on seeds {}: success {:.1}%, mean reward {:.3}\n// measured on seeds {}..{}: success {:.1}%, mean reward {:.3}\n",
            rows.len(),
            c.tasks.len(),
            r.elapsed.as_secs_f64(),
            r.counters.programs,
            c.eval_seeds,
            rate(&rewards) * 100.0,
            mean(&rewards),
            fresh_range.start,
            fresh_range.end,
            rate(&fresh) * 100.0,
            mean(&fresh),
        );
        if let Err(e) = std::fs::write(&program_path, format!("{header}{source}")) {
            print_plain(
                ctx,
                &Diagnostic::error(
                    "E0503",
                    format!("cannot write `{}`: {e}", program_path.display()),
                ),
            );
            return 1;
        }
        if let Some(l) = &step.lift {
            let module = match lift::lift(source, &l.how()) {
                Ok(m) => m,
                Err(e) => {
                    return bad(
                        ctx,
                        format!("{name}: cannot lift: {e}"),
                        "lift names an object the program uses",
                    )
                }
            };
            let path = out.join("lib").join(format!("{}.regus", l.name));
            let text = format!(
                "// `{}`: the solution of {name} lifted over `{}: {}` (regusc curriculum). The\n// annotations are the pre-states under which its calls were seen.\n{module}",
                l.name, l.param, l.ty
            );
            if let Err(e) = std::fs::write(&path, text) {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
                );
                return 1;
            }
        }
        record(&mut skills);
    }
    let total = started.elapsed().as_secs_f64();
    match a.format {
        Format::Json => {
            let v = json!({
                "env": c.env,
                "curriculum": !a.no_curriculum,
                "seed": a.seed,
                "fresh_seeds": format!("{}..{}", fresh_range.start, fresh_range.end),
                "seconds": total,
                "tasks": rows.iter().map(|r| json!({
                    "task": r.task,
                    "status": r.status,
                    "seconds": r.seconds,
                    "rollouts": r.rollouts,
                    "programs_evaluated": r.programs,
                    "environment_steps": r.env_steps,
                    "success_rate": r.success,
                    "fresh_success_rate": r.fresh,
                    "search_seeds": r.search_seeds,
                })).collect::<Vec<_>>(),
            });
            outln!("{v}");
        }
        Format::Human => {
            outln!(
                "| task | status | seconds | rollouts | programs | env steps | success on {} | on {}..{} |",
                c.eval_seeds,
                fresh_range.start,
                fresh_range.end
            );
            outln!("|---|---|---:|---:|---:|---:|---:|---:|");
            let pct =
                |s: Option<f64>| s.map_or("–".to_string(), |s| format!("{:.1}%", s * 100.0));
            for r in &rows {
                outln!(
                    "| {} | {} | {:.2} | {} | {} | {} | {} | {} |",
                    r.task,
                    r.status,
                    r.seconds,
                    r.rollouts,
                    r.programs,
                    r.env_steps,
                    pct(r.success),
                    pct(r.fresh)
                );
            }
            outln!("\n{} task(s), {total:.1} s in all", rows.len());
        }
    }
    u8::from(failed)
}

#[cfg(test)]
mod tests {
    use super::{fresh_seeds, preflight, replay_seeds, REPLAY};

    #[test]
    fn replay_seeds_follow_the_evaluation_seeds_and_stop_at_the_last_seed() {
        assert_eq!(replay_seeds(&(1..1000)), 1000..1000 + REPLAY as u64);
        // Evaluation seeds that end near the last seed: no overflow, fewer replay seeds.
        assert_eq!(
            replay_seeds(&(u64::MAX - 10..u64::MAX - 5)),
            u64::MAX - 5..u64::MAX
        );
    }

    #[test]
    fn preflight_reads_the_shipped_curricula_and_rejects_bad_ones() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        for c in [
            "programs/minigrid/curriculum.json",
            "programs/ant/curriculum.json",
            "programs/fetch/curriculum.json",
        ] {
            let text = std::fs::read_to_string(root.join(c)).unwrap();
            assert!(
                preflight(&text).is_ok_and(|n| n > 1),
                "{c}: {:?}",
                preflight(&text)
            );
        }
        assert!(preflight("{\"env\": \"nowhere\", \"tasks\": []}").is_err());
        let bad_task =
            r#"{"env": "karel", "tasks": [{"task": "nope", "predicates": [], "actions": []}]}"#;
        assert_eq!(preflight(bad_task), Err("unknown task".to_string()));
        let bad_seeds = r#"{"env": "karel", "eval_seeds": "9..1", "tasks": []}"#;
        // The fresh seeds leave the evaluation seeds alone.
        assert_eq!(fresh_seeds(&(1..1000)), 100_000..101_000);
        assert_eq!(fresh_seeds(&(100_000..101_000)), 200_000..201_000);
        assert_eq!(fresh_seeds(&(99_500..200_001)), 300_000..301_000);
        assert_eq!(fresh_seeds(&(0..u64::MAX)), 0..0);
        assert_eq!(preflight(bad_seeds), Err("bad eval_seeds".to_string()));
    }
}
