//! `regusc.compile`, `regusc.Program` with `run` and `eval`, and their results.

use crate::diag::{self, Diagnostic};
use crate::{domain_info, unknown_task, CompileError, WorldError};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use regusc::cli::env::Env;
use regusc::eval::{self, CancelWith, Limits, Outcome};
use regusc::session::Session;
use regusc::span::SourceMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A session for `env` (checked) with `lib` searched for imported modules.
pub fn session(env: Option<&str>, lib: Vec<PathBuf>) -> PyResult<Session> {
    let mut s = Session::new();
    if let Some(env) = env {
        domain_info(env)?;
        s.env = Some(env.to_string());
    }
    s.loader.lib_dirs = lib;
    Ok(s)
}

/// Compile a program; raise `CompileError` (with `.diagnostics`) if it has errors. Warnings stay
/// on the program as `Program.warnings`.
#[pyfunction]
#[pyo3(signature = (source, env=None, *, name=None, lib=None, check_annotations=false))]
pub fn compile(
    py: Python<'_>,
    source: &str,
    env: Option<&str>,
    name: Option<String>,
    lib: Option<Vec<PathBuf>>,
    check_annotations: bool,
) -> PyResult<Program> {
    let mut s = session(env, lib.unwrap_or_default())?;
    s.options.keep_annotations = check_annotations;
    let name = name.unwrap_or_else(|| "<string>".into());
    let id = s.add_source(name.clone(), source);
    let compiled = s.compile(id);
    let diagnostics = diag::convert_all(&s.map, &compiled.diagnostics);
    match compiled.program {
        Some(p) => Ok(Program {
            program: Arc::new(p),
            name,
            source: source.to_string(),
            warnings: diagnostics,
        }),
        None => Err(diag::error_with::<CompileError>(
            py,
            "the program does not compile",
            diagnostics,
        )),
    }
}

/// A checked program of one domain, ready to run. Made by `regusc.compile`.
#[pyclass(module = "regusc", frozen)]
pub struct Program {
    program: Arc<regusc::ir::Program>,
    name: String,
    source: String,
    warnings: Vec<Diagnostic>,
}

/// What one run reports: the reward (on top of the domain's initial reward), the domain's fuel
/// counter `steps`, how many skills ran, why it stopped (`"end"`, `"return"`, `"fuel"`, `"goal"`,
/// `"failure"`, `"limit"`, `"annotation"`), whether that counts as success, and where it started.
#[pyclass(module = "regusc", frozen, get_all, eq)]
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    pub reward: f64,
    pub steps: u64,
    pub skills: u64,
    pub terminated_by: &'static str,
    pub success: bool,
    pub task: &'static str,
    /// The seed of the initial state; `None` for a run from a world file.
    pub seed: Option<u64>,
}

#[pymethods]
impl RunResult {
    /// The fields as a plain dict (picklable, JSON-ready).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("reward", self.reward)?;
        d.set_item("steps", self.steps)?;
        d.set_item("skills", self.skills)?;
        d.set_item("terminated_by", self.terminated_by)?;
        d.set_item("success", self.success)?;
        d.set_item("task", self.task)?;
        d.set_item("seed", self.seed)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let start = match self.seed {
            Some(s) => format!("seed={s}"),
            None => "world".to_string(),
        };
        format!(
            "RunResult(reward={:?}, steps={}, skills={}, terminated_by={:?}, task={:?}, {start})",
            self.reward, self.steps, self.skills, self.terminated_by, self.task
        )
    }
}

/// What an evaluation reports: per-episode lists in the order of `seeds`, and the summary
/// figures of `regusc eval` (mean and population standard deviation of the reward, the fraction
/// of successful episodes).
#[pyclass(module = "regusc", frozen, get_all, eq)]
#[derive(Clone, Debug, PartialEq)]
pub struct EvalResult {
    pub task: &'static str,
    pub seeds: Vec<u64>,
    pub rewards: Vec<f64>,
    pub steps: Vec<u64>,
    pub skills: Vec<u64>,
    pub terminated_by: Vec<&'static str>,
    pub successes: Vec<bool>,
    pub mean_reward: f64,
    pub std_reward: f64,
    pub success_rate: f64,
}

#[pymethods]
impl EvalResult {
    /// The fields as a plain dict (picklable, JSON-ready).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("task", self.task)?;
        d.set_item("seeds", &self.seeds)?;
        d.set_item("rewards", &self.rewards)?;
        d.set_item("steps", &self.steps)?;
        d.set_item("skills", &self.skills)?;
        d.set_item("terminated_by", &self.terminated_by)?;
        d.set_item("successes", &self.successes)?;
        d.set_item("mean_reward", self.mean_reward)?;
        d.set_item("std_reward", self.std_reward)?;
        d.set_item("success_rate", self.success_rate)?;
        Ok(d)
    }

    #[getter]
    fn episodes(&self) -> usize {
        self.seeds.len()
    }

    fn __len__(&self) -> usize {
        self.seeds.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "EvalResult(task={:?}, episodes={}, mean_reward={:.4}, std_reward={:.4}, success_rate={:.4})",
            self.task,
            self.seeds.len(),
            self.mean_reward,
            self.std_reward,
            self.success_rate
        )
    }
}

/// The task a program's name suggests: its stem up to the first dot (`maze.leftwall.regus` →
/// `maze`), as `regusc run` does with a file name.
fn stem(name: &str) -> &str {
    let file = name.rsplit(['/', '\\']).next().unwrap_or(name);
    file.split('.').next().unwrap_or("")
}

/// `body` checked against the domain's bodies (`Env::bodies`), as `--body` is.
pub(crate) fn body_of<D: Env>(body: Option<&str>) -> PyResult<Option<&'static str>>
where
    D::State: Clone + Send + Sync,
{
    let Some(name) = body else {
        return Ok(None);
    };
    let bodies = D::bodies();
    match bodies.iter().find(|b| **b == name) {
        Some(b) => Ok(Some(*b)),
        None if bodies.is_empty() => Err(PyValueError::new_err(format!(
            "the `{}` domain has one body: drop body=",
            D::domain_info().name
        ))),
        None => Err(PyValueError::new_err(format!(
            "unknown body `{name}`; the bodies are: {}",
            bodies.join(", ")
        ))),
    }
}

fn task_of<D: Env>(name: Option<&str>) -> PyResult<Option<D::Task>>
where
    D::State: Clone + Send + Sync,
{
    match name {
        None => Ok(None),
        Some(n) => D::task_from_name(n)
            .map(Some)
            .ok_or_else(|| unknown_task(D::domain_info(), n)),
    }
}

fn no_task<D: Env>() -> PyErr
where
    D::State: Clone + Send + Sync,
{
    PyValueError::new_err(format!(
        "no task given: pass task= (one of {})",
        D::domain_info().tasks.join(", ")
    ))
}

fn result<D: Env>(judge: &D, o: &Outcome, task: D::Task, seed: Option<u64>) -> RunResult
where
    D::State: Clone + Send + Sync,
{
    RunResult {
        reward: o.reward,
        steps: o.steps,
        skills: o.skills,
        terminated_by: o.terminated_by.as_str(),
        success: judge.success(o.reward, o.terminated_by),
        task: D::task_name(task),
        seed,
    }
}

impl Program {
    fn run_in<D: Env>(
        &self,
        py: Python<'_>,
        task: Option<&str>,
        seed: Option<u64>,
        world: Option<&str>,
        body: Option<&str>,
    ) -> PyResult<RunResult>
    where
        D::State: Clone + Send + Sync,
    {
        let body = body_of::<D>(body)?;
        let flag = task_of::<D>(task)?;
        let stem = D::task_from_name(stem(&self.name));
        let (mut env, task, seed) = match world {
            Some(text) => {
                let mut map = SourceMap::new();
                let id = map.add("<world>", text);
                let fail = |map: &SourceMap, d: regusc::diag::Diagnostic| {
                    diag::error_with::<WorldError>(
                        py,
                        "the world does not load",
                        vec![diag::convert(map, &d)],
                    )
                };
                let (w, spans) = D::parse_world(text, id).map_err(|d| fail(&map, d))?;
                let task = D::world_task(&w, &spans, flag, stem).map_err(|d| fail(&map, d))?;
                let mut env = D::new(task);
                env.reset_state(&w);
                (env, task, None)
            }
            None => {
                let task = flag.or(stem).ok_or_else(no_task::<D>)?;
                let seed = seed.unwrap_or(0);
                (D::at_seed(task, seed), task, Some(seed))
            }
        };
        if let Some(b) = body {
            env.set_body(b);
        }
        let program = &self.program;
        let outcome = py.detach(|| eval::run(program, &mut env, Limits::default()));
        Ok(result(&env, &outcome, task, seed))
    }

    fn eval_in<D: Env + Sync>(
        &self,
        py: Python<'_>,
        task: Option<&str>,
        seeds: Vec<u64>,
        threads: Option<usize>,
        body: Option<&str>,
    ) -> PyResult<EvalResult>
    where
        D::State: Clone + Send + Sync,
    {
        let body = body_of::<D>(body)?;
        let task = task_of::<D>(task)?
            .or_else(|| D::task_from_name(stem(&self.name)))
            .ok_or_else(no_task::<D>)?;
        let program = &self.program;
        let cancel = AtomicBool::new(false);
        let run_all = || -> Vec<Outcome> {
            seeds
                .par_iter()
                .map_init(
                    || {
                        let mut d = D::new(task);
                        if let Some(b) = body {
                            d.set_body(b);
                        }
                        d
                    },
                    |d, &seed| {
                        d.reset_seed(seed);
                        let mut stop = CancelWith(|| cancel.load(Ordering::Relaxed));
                        eval::run_observed(program, d, Limits::default(), &mut stop)
                    },
                )
                .collect()
        };
        let pool = match threads {
            None => None,
            Some(0) => return Err(PyValueError::new_err("threads must be at least 1")),
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| PyValueError::new_err(format!("cannot start threads: {e}")))?,
            ),
        };
        // On its own thread, so that Ctrl-C cancels the runs and raises here.
        let (outcomes, signal) = py.detach(|| {
            let all = || match &pool {
                Some(pool) => pool.install(run_all),
                None => run_all(),
            };
            crate::watch(all, &cancel)
        });
        if let Some(e) = signal {
            return Err(e);
        }
        let judge = D::new(task);
        let results: Vec<RunResult> = seeds
            .iter()
            .zip(&outcomes)
            .map(|(&s, o)| result(&judge, o, task, Some(s)))
            .collect();
        let n = results.len().max(1) as f64;
        let mean = results.iter().map(|r| r.reward).sum::<f64>() / n;
        let var = results
            .iter()
            .map(|r| (r.reward - mean).powi(2))
            .sum::<f64>()
            / n;
        Ok(EvalResult {
            task: D::task_name(task),
            rewards: results.iter().map(|r| r.reward).collect(),
            steps: results.iter().map(|r| r.steps).collect(),
            skills: results.iter().map(|r| r.skills).collect(),
            terminated_by: results.iter().map(|r| r.terminated_by).collect(),
            successes: results.iter().map(|r| r.success).collect(),
            success_rate: results.iter().filter(|r| r.success).count() as f64 / n,
            mean_reward: mean,
            std_reward: var.sqrt(),
            seeds,
        })
    }
}

#[pymethods]
impl Program {
    /// The domain the program runs in (`"karel"`, ...).
    #[getter]
    fn env(&self) -> &'static str {
        self.program.domain.name
    }

    /// The domain's task names.
    #[getter]
    fn tasks(&self) -> Vec<&'static str> {
        self.program.domain.tasks.to_vec()
    }

    /// The source text the program was compiled from.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The display name given to `compile` (its stem names the default task).
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// The warnings the checker reported.
    #[getter]
    fn warnings(&self) -> Vec<Diagnostic> {
        self.warnings.clone()
    }

    /// Run the program once, from the seeded initial state `seed` (default 0) of `task`, or from
    /// `world`, the text of a world file. `task` defaults to the world's `task` line, else to
    /// the stem of the program's name. `body` is the robot's body where the domain has several
    /// (ant: `"planar"`, `"quadruped"`; fetch: `"rapier"`, `"mujoco"`), as `regusc run --body`.
    /// The GIL is released while it runs.
    #[pyo3(signature = (task=None, *, seed=None, world=None, body=None))]
    fn run(
        &self,
        py: Python<'_>,
        task: Option<&str>,
        seed: Option<u64>,
        world: Option<&str>,
        body: Option<&str>,
    ) -> PyResult<RunResult> {
        if seed.is_some() && world.is_some() {
            return Err(PyValueError::new_err("pass seed= or world=, not both"));
        }
        regusc::with_env!(self.env(), D => self.run_in::<D>(py, task, seed, world, body))
            .unwrap_or_else(|| {
                Err(PyValueError::new_err(
                    "the program's domain is not registered",
                ))
            })
    }

    /// Run the program on every seed of `seeds` (default `range(1000)`), in parallel with the GIL
    /// released; the results come in the order of `seeds` and do not depend on `threads`.
    /// Ctrl-C stops the runs and raises `KeyboardInterrupt`. `body` as for `run`.
    #[pyo3(signature = (task=None, *, seeds=None, threads=None, body=None))]
    fn eval(
        &self,
        py: Python<'_>,
        task: Option<&str>,
        seeds: Option<Vec<u64>>,
        threads: Option<usize>,
        body: Option<&str>,
    ) -> PyResult<EvalResult> {
        let seeds = seeds.unwrap_or_else(|| (0..1000).collect());
        regusc::with_env!(self.env(), D => self.eval_in::<D>(py, task, seeds, threads, body))
            .unwrap_or_else(|| {
                Err(PyValueError::new_err(
                    "the program's domain is not registered",
                ))
            })
    }

    fn __repr__(&self) -> String {
        format!("Program(env={:?}, name={:?})", self.env(), self.name)
    }
}
