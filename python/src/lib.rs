//! `regusc._native`: the Python extension over the regusc library (not over the binary).
//!
//! The pure-Python package `regusc` (in `python/regusc/`) re-exports what is here and adds the
//! Gymnasium environments. Every entry point goes through the library's own pipeline: a `Session`
//! compiles, `eval::run` runs, `synth::synthesize` searches, and the domains are dispatched by the
//! library's one registry, `regusc::with_env!`, over the command line's adapter
//! `regusc::cli::env::Env`.
//!
//! Errors: a bad program is a `CompileError` carrying its diagnostics; a bad world file a
//! `WorldError`; an unknown domain, task or option value a `ValueError` that says what exists;
//! nothing the caller passes makes Rust panic.

// As in the library: diagnostics are large, and returned only on the error path.
#![allow(clippy::result_large_err)]

use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use regusc::domain::DomainInfo;
use regusc::session::Session;
use std::sync::atomic::{AtomicBool, Ordering};

mod diag;
mod gym;
mod program;
mod synth;

pyo3::create_exception!(
    regusc,
    CompileError,
    PyValueError,
    "A program that does not compile. `.diagnostics` holds every diagnostic, errors and warnings."
);
pyo3::create_exception!(
    regusc,
    WorldError,
    PyValueError,
    "A world file that does not parse or does not fit the task. `.diagnostics` says where."
);
pyo3::create_exception!(
    regusc,
    SynthInterrupted,
    PyKeyboardInterrupt,
    "Ctrl-C stopped `regusc.synth`; `.result` is the `SynthResult` with the best program so far."
);

/// The domain named `env`, or a `ValueError` that names the domains.
pub(crate) fn domain_info(env: &str) -> PyResult<&'static DomainInfo> {
    regusc::resolve::find_domain(env).ok_or_else(|| {
        let d = regusc::session::unknown_env(env);
        PyValueError::new_err(with_hint(&d.message, d.hint.as_deref()))
    })
}

/// "message (hint)" for a `ValueError` built from a diagnostic.
pub(crate) fn with_hint(message: &str, hint: Option<&str>) -> String {
    match hint {
        Some(h) => format!("{message}: {h}"),
        None => message.to_string(),
    }
}

/// The `ValueError` for a task name no task of the domain has.
pub(crate) fn unknown_task(info: &DomainInfo, task: &str) -> PyErr {
    let hint = match regusc::diag::did_you_mean(task, info.tasks.iter().copied()) {
        Some(s) => format!("did you mean `{s}`?"),
        None => format!("the tasks are: {}", info.tasks.join(", ")),
    };
    PyValueError::new_err(format!("unknown task `{task}` of {}: {hint}", info.name))
}

/// The declarations of a domain as the checker sees them (what the synthesizer's vocabulary and
/// the Gymnasium environments enumerate).
pub(crate) fn vocabulary(info: &'static DomainInfo) -> PyResult<regusc::synth::Vocabulary> {
    let mut s = Session::with_env(info.name);
    let id = s.add_source("<declarations>", "");
    let decls = s
        .compile(id)
        .program
        .map(|p| p.declarations)
        .ok_or_else(|| {
            PyValueError::new_err(format!("the declarations of {} do not check", info.name))
        })?;
    Ok(regusc::synth::Vocabulary::new(&decls, info))
}

/// How often the watcher asks Python whether a signal (Ctrl-C) arrived.
const POLL: std::time::Duration = std::time::Duration::from_millis(20);

/// Run `work` (a search, an evaluation) on a thread of its own while this one, the caller's,
/// asks Python every [`POLL`] whether a signal handler raised (Ctrl-C's `KeyboardInterrupt`); if
/// one did, raise `cancel`, which `work` polls, and wait for what it has so far. Returns as soon
/// as `work` ends.
pub(crate) fn watch<T: Send>(
    work: impl FnOnce() -> T + Send,
    cancel: &AtomicBool,
) -> (T, Option<PyErr>) {
    std::thread::scope(|s| {
        let (done, ended) = std::sync::mpsc::channel::<()>();
        let handle = s.spawn(move || {
            let t = work();
            let _ = done.send(());
            t
        });
        let mut signal = None;
        while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) = ended.recv_timeout(POLL) {
            if signal.is_none() {
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    cancel.store(true, Ordering::SeqCst);
                    signal = Some(e);
                }
            }
        }
        match handle.join() {
            Ok(t) => (t, signal),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    })
}

/// The names of every domain, in the registry's order.
#[pyfunction]
fn domains() -> Vec<&'static str> {
    regusc::resolve::domains().iter().map(|d| d.name).collect()
}

/// The task names of the domain `env`, in the domain's order.
#[pyfunction]
fn tasks(env: &str) -> PyResult<Vec<&'static str>> {
    Ok(domain_info(env)?.tasks.to_vec())
}

/// The seeded initial state `seed` of `task` of `env` as the text of a world file (what
/// `regusc world` writes, without its comment line); `Program.run(world=...)` takes it back.
#[pyfunction]
#[pyo3(signature = (env, task, seed=0))]
fn world(env: &str, task: &str, seed: u64) -> PyResult<String> {
    let info = domain_info(env)?;
    regusc::with_env!(info.name, D => world_in::<D>(task, seed))
        .unwrap_or_else(|| Err(PyValueError::new_err("the domain is not registered")))
}

fn world_in<D: regusc::cli::env::Env>(task: &str, seed: u64) -> PyResult<String>
where
    D::State: Clone + Send + Sync,
{
    let t = D::task_from_name(task).ok_or_else(|| unknown_task(D::domain_info(), task))?;
    Ok(D::world_text(t, seed))
}

/// Check a program and return every diagnostic (errors and warnings), in source order; an empty
/// list means it compiles cleanly.
#[pyfunction]
#[pyo3(signature = (source, env=None, *, name=None, lib=None, sketch=false))]
fn check(
    source: &str,
    env: Option<&str>,
    name: Option<String>,
    lib: Option<Vec<std::path::PathBuf>>,
    sketch: bool,
) -> PyResult<Vec<diag::Diagnostic>> {
    let mut s = program::session(env, lib.unwrap_or_default())?;
    s.options.sketch = sketch;
    let id = s.add_source(name.unwrap_or_else(|| "<string>".into()), source);
    let compiled = s.compile(id);
    Ok(diag::convert_all(&s.map, &compiled.diagnostics))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("CompileError", py.get_type::<CompileError>())?;
    m.add("WorldError", py.get_type::<WorldError>())?;
    m.add("SynthInterrupted", py.get_type::<SynthInterrupted>())?;
    m.add_function(wrap_pyfunction!(domains, m)?)?;
    m.add_function(wrap_pyfunction!(tasks, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(world, m)?)?;
    m.add_function(wrap_pyfunction!(program::compile, m)?)?;
    m.add_function(wrap_pyfunction!(crate::synth::synth, m)?)?;
    m.add_class::<diag::Diagnostic>()?;
    m.add_class::<program::Program>()?;
    m.add_class::<program::RunResult>()?;
    m.add_class::<program::EvalResult>()?;
    m.add_class::<synth::SynthResult>()?;
    m.add_class::<gym::Episode>()?;
    Ok(())
}
