//! `regusc._native.Episode`: one task of one domain stepped a skill application at a time, the
//! core of `regusc.gym` (which wraps it as a Gymnasium environment).
//!
//! The actions are the synthesizer's: every skill applied to every object its parameter types
//! admit (`Vocabulary::actions`, `pickUp(marker)`), in the vocabulary's order; the observation is
//! the synthesizer's abstract state, one bit per predicate instance (`Vocabulary::instances`,
//! `present(marker)`). A step applies one skill through `Domain::skill`, as the interpreter does
//! for a skill call, and asks `Domain::status` after it: no loop runs, so no loop iteration is
//! counted (Karel's fuel counts iterations too; here it counts the skills).

use crate::{domain_info, unknown_task, vocabulary};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use regusc::cli::env::Env;
use regusc::domain::{Id, Termination};
use regusc::ir::{Args, MAX_ARGS};
use regusc::span::SourceMap;
use std::sync::Mutex;

/// What a step reports besides the observation.
struct Step {
    reward: f64,
    status: Option<Termination>,
}

/// One domain's episode behind a trait object, so that the Python class has one type.
trait Core: Send {
    fn reset(&mut self, seed: u64);
    /// Start from a world file's text; `Err` is its diagnostic, placed in the returned map.
    fn reset_world(&mut self, text: &str) -> Result<(), (SourceMap, regusc::diag::Diagnostic)>;
    fn observe(&self) -> Vec<u8>;
    fn step(&mut self, action: usize) -> Step;
    fn status(&self) -> Option<Termination>;
    fn steps(&self) -> u64;
    fn initial_reward(&self) -> f64;
    fn success(&self, reward: f64, by: Termination) -> bool;
    fn ansi(&self) -> Option<String>;
    fn svg(&self) -> String;
}

struct Live<D: Env>
where
    D::State: Clone + Send + Sync,
{
    d: D,
    task: D::Task,
    instances: Vec<(Id, Args)>,
    actions: Vec<(Id, Args)>,
}

impl<D: Env> Core for Live<D>
where
    D::State: Clone + Send + Sync,
{
    fn reset(&mut self, seed: u64) {
        self.d.reset_seed(seed);
    }
    fn reset_world(&mut self, text: &str) -> Result<(), (SourceMap, regusc::diag::Diagnostic)> {
        let mut map = SourceMap::new();
        let id = map.add("<world>", text);
        let parsed = D::parse_world(text, id).and_then(|(w, spans)| {
            // The world must fit this environment's task (a `task` line naming another is an
            // error, as `regusc run --task` makes it).
            D::world_task(&w, &spans, Some(self.task), None).map(|_| w)
        });
        match parsed {
            Ok(w) => {
                self.d.reset_state(&w);
                Ok(())
            }
            Err(d) => Err((map, d)),
        }
    }
    fn observe(&self) -> Vec<u8> {
        let mut buf = [0; MAX_ARGS];
        self.instances
            .iter()
            .map(|(p, args)| u8::from(self.d.predicate(*p, args.resolve(&[], &mut buf))))
            .collect()
    }
    fn step(&mut self, action: usize) -> Step {
        // The interpreter's protocol: a skill runs only while the status allows it.
        if let Some(t) = self.d.status() {
            return Step {
                reward: 0.0,
                status: Some(t),
            };
        }
        let mut buf = [0; MAX_ARGS];
        let (skill, args) = self.actions[action];
        let reward = self.d.skill(skill, args.resolve(&[], &mut buf));
        Step {
            reward,
            status: self.d.status(),
        }
    }
    fn status(&self) -> Option<Termination> {
        self.d.status()
    }
    fn steps(&self) -> u64 {
        self.d.steps()
    }
    fn initial_reward(&self) -> f64 {
        self.d.initial_reward()
    }
    fn success(&self, reward: f64, by: Termination) -> bool {
        self.d.success(reward, by)
    }
    fn ansi(&self) -> Option<String> {
        self.d.ascii_frames(false).pop()
    }
    fn svg(&self) -> String {
        self.d.svg(false)
    }
}

/// One task of one domain, stepped one skill application at a time (the core of
/// `regusc.gym.ReGuSEnv`). `render=True` records frames for `ansi()`.
#[pyclass(module = "regusc._native", frozen)]
pub struct Episode {
    core: Mutex<Box<dyn Core>>,
    env: &'static str,
    task: &'static str,
    observations: Vec<String>,
    actions: Vec<String>,
    /// The reward of the episode so far, on top of the initial reward (for `success`).
    total: Mutex<f64>,
}

fn new_core<D: Env + 'static>(
    task: &str,
    render: bool,
    vocab: &regusc::synth::Vocabulary,
) -> PyResult<(Box<dyn Core>, &'static str)>
where
    D::State: Clone + Send + Sync,
{
    let t = D::task_from_name(task).ok_or_else(|| unknown_task(D::domain_info(), task))?;
    let mut d = D::new(t);
    d.set_recording(render);
    let live = Live {
        d,
        task: t,
        instances: vocab.instances.clone(),
        actions: vocab.actions.iter().map(|a| (a.skill, a.args)).collect(),
    };
    Ok((Box::new(live), D::task_name(t)))
}

/// Why a run stopped, as Gymnasium splits it: the task's own end (goal, failure) terminates, a
/// budget (fuel, the stall guard) truncates.
fn split(t: Option<Termination>) -> (bool, bool) {
    match t {
        None => (false, false),
        Some(Termination::Fuel | Termination::Limit) => (false, true),
        Some(_) => (true, false),
    }
}

impl Episode {
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, Box<dyn Core>>> {
        self.core
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the episode was poisoned by an earlier panic"))
    }
}

#[pymethods]
impl Episode {
    #[new]
    #[pyo3(signature = (env, task, *, render=false))]
    fn new(env: &str, task: &str, render: bool) -> PyResult<Episode> {
        let info = domain_info(env)?;
        let vocab = vocabulary(info)?;
        let (core, task) =
            regusc::with_env!(info.name, D => new_core::<D>(task, render, &vocab))
                .unwrap_or_else(|| Err(PyValueError::new_err("the domain is not registered")))?;
        Ok(Episode {
            core: Mutex::new(core),
            env: info.name,
            task,
            observations: vocab.instance_names.clone(),
            actions: vocab.actions.iter().map(|a| a.text.clone()).collect(),
            total: Mutex::new(0.0),
        })
    }

    #[getter]
    fn env(&self) -> &'static str {
        self.env
    }
    #[getter]
    fn task(&self) -> &'static str {
        self.task
    }
    /// The predicate instances, one per observation bit (`present(marker)`).
    #[getter]
    fn observations(&self) -> Vec<String> {
        self.observations.clone()
    }
    /// The skill applications, one per action (`pickUp(marker)`).
    #[getter]
    fn actions(&self) -> Vec<String> {
        self.actions.clone()
    }

    /// Start the episode from the seeded initial state `seed`, or from `world`, a world file's
    /// text (a `WorldError` if it does not load or fit the task); returns the observation (a
    /// `bytes` of 0/1, one per predicate instance) and the info dict.
    #[pyo3(signature = (seed, *, world=None))]
    fn reset<'py>(
        &self,
        py: Python<'py>,
        seed: u64,
        world: Option<&str>,
    ) -> PyResult<(Vec<u8>, Bound<'py, pyo3::types::PyDict>)> {
        let mut core = self.lock()?;
        match world {
            None => core.reset(seed),
            Some(text) => core.reset_world(text).map_err(|(map, d)| {
                crate::diag::error_with::<crate::WorldError>(
                    py,
                    "the world does not load",
                    vec![crate::diag::convert(&map, &d)],
                )
            })?,
        }
        let initial = core.initial_reward();
        *self
            .total
            .lock()
            .map_err(|_| PyRuntimeError::new_err("poisoned"))? = initial;
        let info = pyo3::types::PyDict::new(py);
        info.set_item("steps", core.steps())?;
        info.set_item("initial_reward", initial)?;
        Ok((core.observe(), info))
    }

    /// Apply action `action`; returns (observation, reward, terminated, truncated, info), the
    /// info holding the fuel counter `steps` and, once the episode is over, `terminated_by` and
    /// `success`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        action: usize,
    ) -> PyResult<(Vec<u8>, f64, bool, bool, Bound<'py, pyo3::types::PyDict>)> {
        if action >= self.actions.len() {
            return Err(PyValueError::new_err(format!(
                "action {action} is out of range: {} has {} actions",
                self.task,
                self.actions.len()
            )));
        }
        let mut core = self.lock()?;
        let step = core.step(action);
        let mut total = self
            .total
            .lock()
            .map_err(|_| PyRuntimeError::new_err("poisoned"))?;
        *total += step.reward;
        let (terminated, truncated) = split(step.status);
        let info = pyo3::types::PyDict::new(py);
        info.set_item("steps", core.steps())?;
        if let Some(t) = step.status {
            info.set_item("terminated_by", t.as_str())?;
            info.set_item("success", core.success(*total, t))?;
        }
        Ok((core.observe(), step.reward, terminated, truncated, info))
    }

    /// Whether the episode is over, as (terminated, truncated).
    fn done(&self) -> PyResult<(bool, bool)> {
        Ok(split(self.lock()?.status()))
    }

    /// The current state drawn as text (with `render=True`; `None` otherwise).
    fn ansi(&self) -> PyResult<Option<String>> {
        Ok(self.lock()?.ansi())
    }

    /// The current state drawn as SVG.
    fn svg(&self) -> PyResult<String> {
        Ok(self.lock()?.svg())
    }

    /// The current state's SVG picture rasterized: (width, height, RGB bytes row by row) on
    /// white, its long side at most [`MAX_SIDE`] pixels. Text is left out (no fonts are
    /// bundled).
    fn rgb(&self) -> PyResult<(u32, u32, Vec<u8>)> {
        let svg = self.lock()?.svg();
        rasterize(&svg)
    }
}

/// The long side of an `rgb_array` picture, at most.
const MAX_SIDE: f32 = 1024.0;

fn rasterize(svg: &str) -> PyResult<(u32, u32, Vec<u8>)> {
    use resvg::{tiny_skia, usvg};
    let bad = |what: &str| PyRuntimeError::new_err(format!("cannot draw the state: {what}"));
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default(), &usvg::Resolvers::default())
        .map_err(|e| bad(&e.to_string()))?;
    let size = tree.size();
    let scale = (MAX_SIDE / size.width().max(size.height())).min(1.0);
    let (w, h) = (
        (size.width() * scale).ceil().max(1.0) as u32,
        (size.height() * scale).ceil().max(1.0) as u32,
    );
    let mut pixmap = tiny_skia::Pixmap::new(w, h).ok_or_else(|| bad("empty picture"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    // Opaque on white, so the premultiplied colour is the colour.
    let rgb = pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    Ok((w, h, rgb))
}
