//! `regusc.synth`: the library's synthesizer with the domain's defaults, the `regusc synth`
//! options as keyword arguments, the GIL released, and Ctrl-C polled from a watcher.

use crate::{domain_info, unknown_task, vocabulary, SynthInterrupted};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyRange};
use regusc::cli::env::Env;
use regusc::session::Session;
use regusc::synth::rules::Shape;
use regusc::synth::{self as search, Config, Strategy, Synthesis};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

/// The keyword options `synth` accepts beyond its named parameters (the `regusc synth` flags).
const OPTIONS: &[&str] = &[
    "seeds",
    "rollouts",
    "max_env_steps",
    "pops",
    "multi_loop_pops",
    "lambda_",
    "max_loops",
    "holdout",
    "larger",
    "larger_search",
    "rounds",
    "cp",
    "uct",
    "close_exiting_loops",
    "checks",
    "stage_pops",
    "unit_holes",
    "unit_between_loops",
    "sequence_first",
    "condition_prior",
    "keep_sketch",
    "subgoal_top_level",
    "keep_loop_exits",
    "resume",
    "widen",
    "branch_before_ifs",
    "branch_loops",
    "merge_after_branch",
    "branch_else",
    "drive_to_fuel",
    "survive",
    "max_memory",
    "enough",
    "select",
    "elite",
    "screen",
    "horizons",
    "strategy",
    "sketch",
    "start_sketch",
    "threads",
];

/// One row of the learning curve: after a rollout, the best mean reward on the round's search
/// seeds against the programs run, the environment steps and the seconds so far.
#[derive(Clone, Copy, Debug)]
struct Point {
    round: usize,
    rollouts: usize,
    best: f64,
    programs: u64,
    env_steps: u64,
    seconds: f64,
}

/// What `regusc.synth` found, and the search's figures (the fields of `regusc synth --format
/// json`). `source` is the program as `regusc synth` writes it: a header saying how it was found
/// and how well it does, then the program with the inferred `@pre`/`@post` of every skill call.
#[pyclass(module = "regusc", frozen)]
pub struct SynthResult {
    env: &'static str,
    task: &'static str,
    seed: u64,
    source: String,
    r: Synthesis,
    curve: Vec<Point>,
}

/// Held-out figures as a dict: `seeds` a `range`, `counted`, `mean_reward`, `success_rate`,
/// `first_failure`.
fn figures<'py>(py: Python<'py>, v: &search::Validation) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "seeds",
        PyRange::new(py, v.seeds.start as isize, v.seeds.end as isize)?,
    )?;
    d.set_item("counted", v.counted)?;
    d.set_item("mean_reward", v.mean_reward)?;
    d.set_item("success_rate", v.success_rate)?;
    d.set_item("first_failure", v.first_failure)?;
    Ok(d)
}

#[pymethods]
impl SynthResult {
    #[getter]
    fn env(&self) -> &'static str {
        self.env
    }
    #[getter]
    fn task(&self) -> &'static str {
        self.task
    }
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }
    /// The annotated program with its header (the best so far if none solved the search seeds).
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }
    /// Whether a program reached the goal on every search seed.
    #[getter]
    fn found(&self) -> bool {
        self.r.source.is_some()
    }
    #[getter]
    fn search_seeds(&self) -> Vec<u64> {
        self.r.search_seeds.clone()
    }
    #[getter]
    fn check_seeds(&self) -> Vec<u64> {
        self.r.check_seeds.clone()
    }
    /// The best mean reward on the search seeds.
    #[getter]
    fn search_reward(&self) -> f64 {
        self.r.search_reward
    }
    /// The held-out validation (`seeds` a `range`, `counted`, `mean_reward`, `success_rate`,
    /// `first_failure`), or `None` when no program was validated.
    #[getter]
    fn holdout<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(v) = &self.r.validation else {
            return Ok(None);
        };
        let d = figures(py, v)?;
        match &v.larger {
            Some(l) => d.set_item("larger", figures(py, l)?)?,
            None => d.set_item("larger", py.None())?,
        }
        Ok(Some(d))
    }
    /// The program on the held-out seeds of the domain's other tasks it is also meant for
    /// (highway: the other density): one dict each, `task` and the figures `holdout` has
    /// (`seeds`, `counted`, `mean_reward`, `success_rate`, `first_failure`).
    #[getter]
    fn companions<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.r
            .companions
            .iter()
            .map(|c| {
                let d = figures(py, &c.figures)?;
                d.set_item("task", &c.task)?;
                Ok(d)
            })
            .collect()
    }

    /// Maximizing searches (highway): how the result was chosen among the search's best complete
    /// programs (`seeds` a `range`, `counted`, `candidates`, `rank` on the search seeds, the
    /// chosen one's `mean_reward` there and the `first_mean_reward` of the best on the search
    /// seeds), or `None` when there was no selection.
    #[getter]
    fn selection<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(s) = &self.r.selection else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item(
            "seeds",
            PyRange::new(py, s.seeds.start as isize, s.seeds.end as isize)?,
        )?;
        d.set_item("counted", s.counted)?;
        d.set_item("candidates", s.candidates)?;
        d.set_item("rank", s.rank)?;
        d.set_item("mean_reward", s.mean_reward)?;
        d.set_item("first_mean_reward", s.first_mean_reward)?;
        Ok(Some(d))
    }
    /// The held-out success rate, or `None` when no program was validated.
    #[getter]
    fn success_rate(&self) -> Option<f64> {
        self.r.validation.as_ref().map(|v| v.success_rate)
    }
    #[getter]
    fn wall_seconds(&self) -> f64 {
        self.r.elapsed.as_secs_f64()
    }
    #[getter]
    fn programs_evaluated(&self) -> u64 {
        self.r.counters.programs
    }
    #[getter]
    fn environment_steps(&self) -> u64 {
        self.r.counters.env_steps
    }
    #[getter]
    fn rollouts(&self) -> usize {
        self.r.rollouts
    }
    #[getter]
    fn rounds(&self) -> usize {
        self.r.rounds
    }
    #[getter]
    fn timed_out(&self) -> bool {
        self.r.timed_out
    }
    /// Whether Ctrl-C stopped the search.
    #[getter]
    fn cancelled(&self) -> bool {
        self.r.cancelled
    }
    /// The learning curve: one dict per rollout (`round`, `rollouts`, `best`, `programs`,
    /// `env_steps`, `seconds`).
    #[getter]
    fn curve<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.curve
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("round", p.round)?;
                d.set_item("rollouts", p.rollouts)?;
                d.set_item("best", p.best)?;
                d.set_item("programs", p.programs)?;
                d.set_item("env_steps", p.env_steps)?;
                d.set_item("seconds", p.seconds)?;
                Ok(d)
            })
            .collect()
    }

    /// Every figure as a plain dict (picklable, JSON-ready): the keys of `regusc synth --format
    /// json` (`program` is `source`), with `env` and `seed`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("env", self.env)?;
        d.set_item("task", self.task)?;
        d.set_item("seed", self.seed)?;
        d.set_item("found", self.found())?;
        d.set_item("program", &self.source)?;
        d.set_item("search_seeds", &self.r.search_seeds)?;
        d.set_item("check_seeds", &self.r.check_seeds)?;
        d.set_item("search_reward", self.r.search_reward)?;
        d.set_item("selection", self.selection(py)?)?;
        d.set_item("holdout", self.holdout(py)?)?;
        d.set_item("companions", self.companions(py)?)?;
        d.set_item("wall_seconds", self.wall_seconds())?;
        d.set_item("programs_evaluated", self.r.counters.programs)?;
        d.set_item("environment_steps", self.r.counters.env_steps)?;
        d.set_item("rollouts", self.r.rollouts)?;
        d.set_item("rounds", self.r.rounds)?;
        d.set_item("timed_out", self.r.timed_out)?;
        d.set_item("cancelled", self.r.cancelled)?;
        d.set_item("curve", self.curve(py)?)?;
        Ok(d)
    }

    /// Compile `source` (it imports its domain).
    fn compile(&self, py: Python<'_>) -> PyResult<crate::program::Program> {
        let name = format!("{}.regus", self.task);
        crate::program::compile(py, &self.source, None, Some(name), None, false)
    }

    fn __repr__(&self) -> String {
        format!(
            "SynthResult(env={:?}, task={:?}, found={}, success_rate={:?}, wall_seconds={:.2}, cancelled={})",
            self.env,
            self.task,
            self.found(),
            self.success_rate(),
            self.wall_seconds(),
            self.r.cancelled
        )
    }
}

/// The value of option `key`, converted, or a `TypeError` that says what it should be.
fn get<'py, T: FromPyObjectOwned<'py>>(
    key: &str,
    v: &Bound<'py, PyAny>,
    what: &str,
) -> PyResult<T> {
    v.extract::<T>()
        .map_err(|_| PyTypeError::new_err(format!("synth option `{key}` must be {what}")))
}

fn strategy(name: &str) -> PyResult<Strategy> {
    Ok(match name {
        "regus" => Strategy::Regus,
        "enum-s+prog" => Strategy::EnumSProg,
        "sket+enum-r" => Strategy::SketEnumR,
        "enum-r" => Strategy::EnumR,
        "enum-s" => Strategy::EnumS,
        _ => {
            return Err(PyValueError::new_err(format!(
                "unknown strategy `{name}`: the strategies are regus, enum-s+prog, sket+enum-r, enum-r, enum-s"
            )))
        }
    })
}

/// The search settings given as keyword options, as `regusc synth`'s header names them
/// ([`regusc::cli::SearchFlags`]); a sketch given as text has no path to name.
fn search_flags(options: Option<&Bound<'_, PyDict>>) -> PyResult<String> {
    let Some(options) = options else {
        return Ok(String::new());
    };
    let int = |key: &str| -> PyResult<Option<usize>> {
        options.get_item(key)?.map(|v| v.extract()).transpose()
    };
    Ok(regusc::cli::SearchFlags {
        seeds: int("seeds")?,
        pops: int("pops")?,
        multi_loop_pops: int("multi_loop_pops")?,
        lambda: options
            .get_item("lambda_")?
            .map(|v| v.extract())
            .transpose()?,
        sketch: None,
        start_sketch: options
            .get_item("start_sketch")?
            .map(|v| v.extract())
            .transpose()?,
    }
    .flags())
}

/// Apply the keyword options to the domain's defaults. Returns the sketch's source and the
/// thread count, which need the vocabulary and the pool.
fn apply(
    cfg: &mut Config,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<(Option<String>, Option<usize>)> {
    let (mut sketch, mut threads) = (None, None);
    let Some(options) = options else {
        return Ok((sketch, threads));
    };
    let p = &mut cfg.params;
    for (k, v) in options.iter() {
        let key: String = k.extract()?;
        let n = "a non-negative int";
        let b = "a bool";
        match key.as_str() {
            "seeds" => cfg.seeds = get(&key, &v, n)?,
            "rollouts" => cfg.rollouts = get(&key, &v, n)?,
            "max_env_steps" => cfg.max_env_steps = get(&key, &v, "an int or None")?,
            "pops" => {
                p.pops = get(&key, &v, n)?;
                p.pops_multi_loop = p.pops;
            }
            "multi_loop_pops" => p.pops_multi_loop = get(&key, &v, n)?,
            "lambda_" => p.lambda = get(&key, &v, "a float")?,
            "max_loops" => cfg.max_loops = get(&key, &v, n)?,
            "holdout" => cfg.holdout = get(&key, &v, n)?,
            "larger" => cfg.larger = get(&key, &v, n)?,
            "larger_search" => cfg.larger_search = get(&key, &v, n)?,
            "rounds" => cfg.rounds = get(&key, &v, n)?,
            "cp" => {
                let cp: f64 = get(&key, &v, "a float")?;
                if !(cp.is_finite() && cp >= 0.0) {
                    return Err(PyValueError::new_err("cp must be a number of 0 or more"));
                }
                cfg.cp = cp;
            }
            "uct" => {
                cfg.uct = match get::<String>(&key, &v, "\"best\" or \"mean\"")?.as_str() {
                    "best" => search::mcts::UctValue::Best,
                    "mean" => search::mcts::UctValue::Mean,
                    other => {
                        return Err(PyValueError::new_err(format!(
                            "uct must be \"best\" or \"mean\", not {other:?}"
                        )))
                    }
                }
            }
            "close_exiting_loops" => p.close_exiting_loops = get(&key, &v, b)?,
            "checks" => cfg.checks = get(&key, &v, n)?,
            "stage_pops" => p.stage_pops = get(&key, &v, "an int or None")?,
            "unit_holes" => cfg.unit_holes = get(&key, &v, b)?,
            "unit_between_loops" => cfg.unit_between_loops = get(&key, &v, b)?,
            "sequence_first" => cfg.sequence_first = get(&key, &v, b)?,
            "condition_prior" => cfg.condition_prior = get(&key, &v, b)?,
            "keep_sketch" => cfg.keep_sketch = get(&key, &v, b)?,
            "subgoal_top_level" => p.subgoal_top_level = get(&key, &v, b)?,
            "keep_loop_exits" => p.keep_loop_exits = get(&key, &v, b)?,
            "resume" => p.resume = get(&key, &v, b)?,
            "widen" => cfg.widen = get(&key, &v, b)?,
            "branch_before_ifs" => p.branch_before_ifs = get(&key, &v, b)?,
            "enough" => {
                let r: f64 = get(&key, &v, "a success rate from 0 to 1")?;
                if !(0.0..=1.0).contains(&r) {
                    return Err(PyValueError::new_err(
                        "enough must be a success rate from 0 to 1",
                    ));
                }
                cfg.enough = Some(r);
            }
            "merge_after_branch" => p.merge_after_branch = get(&key, &v, b)?,
            "branch_else" => p.branch_else = get(&key, &v, b)?,
            "drive_to_fuel" => p.drive_to_fuel = get(&key, &v, b)?,
            "survive" => p.survive = get(&key, &v, b)?,
            "max_memory" => {
                let bytes: u64 = get(&key, &v, "a number of bytes")?;
                cfg.max_memory = Some(Arc::new(search::complete::MemoryBound::new(bytes)));
            }
            "branch_loops" => p.branch_shape = Shape::looping(get(&key, &v, b)?),
            "select" => cfg.select = get(&key, &v, n)?,
            "elite" => p.elite = get(&key, &v, n)?,
            "screen" => p.screen = get(&key, &v, n)?,
            "horizons" => {
                let h: Vec<u64> = get(&key, &v, "a list of positive ints")?;
                if h.contains(&0) {
                    return Err(PyValueError::new_err(
                        "horizons must be positive numbers of skills",
                    ));
                }
                cfg.horizons = h;
            }
            "strategy" => cfg.strategy = strategy(&get::<String>(&key, &v, "a str")?)?,
            "sketch" => sketch = Some(get::<String>(&key, &v, "the source of a sketch")?),
            "start_sketch" => {
                if !get::<bool>(&key, &v, b)? {
                    cfg.start_sketch = None;
                }
            }
            // Read by `synth_in`, which knows the domain's bodies.
            "body" => {}
            "threads" => {
                let t: usize = get(&key, &v, n)?;
                if t == 0 {
                    return Err(PyValueError::new_err("threads must be at least 1"));
                }
                threads = Some(t);
            }
            other => {
                let hint = match regusc::diag::did_you_mean(other, OPTIONS.iter().copied()) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("the options are: {}", OPTIONS.join(", ")),
                };
                return Err(PyTypeError::new_err(format!(
                    "synth() got an unexpected keyword argument `{other}`: {hint}"
                )));
            }
        }
    }
    Ok((sketch, threads))
}

/// Synthesize a program for `task` of `env` from its rewards alone, as `regusc synth` does.
#[pyfunction]
#[pyo3(signature = (env, task, seed=0, timeout=None, **options))]
pub fn synth(
    py: Python<'_>,
    env: &str,
    task: &str,
    seed: u64,
    timeout: Option<f64>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<SynthResult> {
    let info = domain_info(env)?;
    if timeout.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
        return Err(PyValueError::new_err(
            "timeout must be a positive number of seconds",
        ));
    }
    regusc::with_env!(info.name, D => synth_in::<D>(py, task, seed, timeout, options))
        .unwrap_or_else(|| Err(PyValueError::new_err("the domain is not registered")))
}

fn synth_in<D: Env + Sync>(
    py: Python<'_>,
    task_name: &str,
    seed: u64,
    timeout: Option<f64>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<SynthResult>
where
    D::State: Clone + Send + Sync,
{
    let info = D::domain_info();
    let task = D::task_from_name(task_name).ok_or_else(|| unknown_task(info, task_name))?;
    let mut cfg = D::synth_config(task);
    cfg.seed = seed;
    // As `regusc synth` does by default: the written annotations are widened over every seed the
    // program ran on unless `widen=False` asks for the conditions the search inferred.
    cfg.widen = true;
    cfg.timeout = timeout.map(Duration::from_secs_f64);
    let (sketch, threads) = apply(&mut cfg, options)?;
    let body: Option<String> = match options.map(|o| o.get_item("body")).transpose()?.flatten() {
        Some(v) if !v.is_none() => Some(v.extract().map_err(|_| {
            PyValueError::new_err("option `body` must be a str (the domain's body)")
        })?),
        _ => None,
    };
    let body = crate::program::body_of::<D>(body.as_deref())?;
    let mut vocab = vocabulary(info)?;
    if let Some(narrow) = cfg.vocabulary {
        vocab = narrow.narrow(&vocab).map_err(PyValueError::new_err)?;
    }
    // Without a sketch of its own, the ReGuS search completes the domain's start sketch (Fetch:
    // the artifact's), as `regusc synth` does; `start_sketch=False` searches the tree instead.
    let start = cfg.start_for(cfg.strategy).map(str::to_string);
    if let Some(text) = sketch.or(start) {
        cfg.sketch = Some(sketch_of(py, info.name, &text, &vocab)?);
    }
    let cancel = Arc::new(AtomicBool::new(false));
    cfg.cancel = Some(cancel.clone());
    let pool = match threads {
        None => None,
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyValueError::new_err(format!("cannot start threads: {e}")))?,
        ),
    };

    // `body="..."` (as `regusc synth --body`): the search and the validation run with it.
    let with_body = |mut d: D| {
        if let Some(b) = body {
            d.set_body(b);
        }
        d
    };
    let make = |seed: u64| with_body(D::synth_start(task, seed));
    let validate = |source: &str, seeds: std::ops::Range<u64>| -> Vec<f64> {
        search::validate_with(
            Session::with_env(info.name),
            source,
            seeds,
            &|| with_body(D::new(task)),
            &|d: &mut D, seed| d.synth_reset(seed),
        )
    };
    let mut curve = Vec::new();
    let (mut result, signal) = py.detach(|| {
        let search = || {
            let mut progress = |p: &search::Progress| {
                curve.push(Point {
                    round: p.round,
                    rollouts: p.rollouts,
                    best: p.best,
                    programs: p.counters.programs,
                    env_steps: p.counters.env_steps,
                    seconds: p.elapsed.as_secs_f64(),
                })
            };
            let mut run =
                || search::synthesize(&vocab, info, &make, &validate, &cfg, &mut progress);
            match &pool {
                Some(pool) => pool.install(run),
                None => run(),
            }
        };
        crate::watch(search, &cancel)
    });
    let overrides = regusc::cli::Overrides { body, fuel: None };
    py.detach(|| {
        regusc::cli::validate_companions::<D>(&mut result, info.name, task, overrides, &cfg)
    });
    let source = regusc::cli::program_text(
        info.name,
        seed,
        D::task_name(task),
        &result,
        cfg.params.maximize,
    );
    // As `regusc synth --body`: the header names the body the program was found for.
    let source = regusc::cli::with_flags(
        source,
        seed,
        &format!("{}{}", overrides.flags(), search_flags(options)?),
    );
    let out = SynthResult {
        env: info.name,
        task: D::task_name(task),
        seed,
        source,
        r: result,
        curve,
    };
    match signal {
        None => Ok(out),
        Some(e) if e.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) => {
            let err = SynthInterrupted::new_err(
                "the synthesis was interrupted; `.result` holds the best program so far",
            );
            err.value(py).setattr("result", out)?;
            Err(err)
        }
        // Another signal handler raised: its exception, as Python would raise it.
        Some(e) => Err(e),
    }
}

/// A sketch (a program with `??` holes) as the synthesizer's starting point.
fn sketch_of(
    py: Python<'_>,
    env: &str,
    text: &str,
    vocab: &search::Vocabulary,
) -> PyResult<Vec<search::prog::Stmt>> {
    let mut s = Session::with_env(env);
    s.options.sketch = true;
    let id = s.add_source("<sketch>", text);
    let c = s.compile(id);
    let diagnostics = crate::diag::convert_all(&s.map, &c.diagnostics);
    let Some(p) = c.program else {
        return Err(crate::diag::error_with::<crate::CompileError>(
            py,
            "the sketch does not compile",
            diagnostics,
        ));
    };
    search::sketch_from_ir(&p, vocab).map_err(|span| {
        let d = regusc::diag::Diagnostic::error("E0510", "the synthesizer cannot complete this sketch")
            .with_label(span, "not a skill call, a hole, or a loop or branch on one literal or `true`")
            .with_hint("sketches are made of `while`/`if` on `p()`, `not p()` or `true`, skill calls and `??` holes");
        crate::diag::error_with::<crate::CompileError>(
            py,
            "the synthesizer cannot complete this sketch",
            vec![crate::diag::convert(&s.map, &d)],
        )
    })
}
