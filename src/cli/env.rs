//! What the commands need from a domain besides [`Domain`]: its tasks, its world files, its pictures
//! and its synthesis settings. One small adapter per domain; `run`, `eval`, `world` and `synth` are
//! generic over it.

use crate::diag::Diagnostic;
use crate::domain::{Domain, DomainInfo};
use crate::span::FileId;

/// A domain as the command line (and the Python bindings, `python/`) drive it.
pub trait Env: Domain + Clone + Send + Sized
where
    Self::State: Clone + Send + Sync,
{
    type Task: Copy + PartialEq + Send + Sync;
    /// Where the parts of a world file are, for diagnostics after parsing.
    type Spans;

    fn domain_info() -> &'static DomainInfo;
    fn tasks() -> Vec<Self::Task>;
    fn task_name(t: Self::Task) -> &'static str;
    fn task_from_name(name: &str) -> Option<Self::Task>;
    fn new(task: Self::Task) -> Self;
    /// The initial state of `task` for `seed`.
    fn at_seed(task: Self::Task, seed: u64) -> Self {
        let mut d = Self::new(task);
        d.reset_seed(seed);
        d
    }

    /// A seeded initial state as a world file (without the comment line).
    fn world_text(task: Self::Task, seed: u64) -> String;

    /// An episode of `task` whose seeded worlds have side `side`, border included (`--size`), for
    /// the tasks whose generator draws other sizes; otherwise E0513.
    fn with_size(task: Self::Task, side: usize) -> Result<Self, Diagnostic> {
        Err(size_error(
            Self::domain_info().name,
            Self::task_name(task),
            side,
            None,
        ))
    }

    /// A seeded initial state of side `side` as a world file (see [`Env::with_size`]).
    fn world_text_sized(task: Self::Task, seed: u64, side: usize) -> Result<String, Diagnostic> {
        Self::with_size(task, side).map(|_| Self::world_text(task, seed))
    }
    fn parse_world(text: &str, file: FileId) -> Result<(Self::State, Self::Spans), Diagnostic>;
    /// The task to run a world with (`flag`, else the world's `task` line, else `stem`), checked
    /// against what the task needs.
    fn world_task(
        w: &Self::State,
        spans: &Self::Spans,
        flag: Option<Self::Task>,
        stem: Option<Self::Task>,
    ) -> Result<Self::Task, Diagnostic>;

    /// The bodies the domain's robot may have (`--body`; the first is the default). Empty: the
    /// domain has one.
    fn bodies() -> &'static [&'static str] {
        &[]
    }
    /// Walk with body `name` (one of [`Env::bodies`]) in this and every later episode, whatever
    /// a world names; the current episode starts again with it.
    fn set_body(&mut self, _name: &str) {}
    /// Whether the domain's episodes have a fuel `--fuel` can set.
    fn has_fuel() -> bool {
        false
    }
    /// Episodes of `fuel` steps whatever a world says; the current episode starts again.
    fn set_fuel(&mut self, _fuel: u64) {}

    fn set_recording(&mut self, on: bool);
    /// The recorded frames as text.
    fn ascii_frames(&self, colour: bool) -> Vec<String>;
    /// The recorded run (or its last state) as SVG.
    fn svg(&self, animate: bool) -> String;
    /// The animation `svg(true)` draws: its number of frames and the seconds from one to the
    /// next (frame `k` shows at `k` times that), for players that seek in it.
    fn svg_timing(&self) -> (usize, f64);

    /// The initial state of search seed `seed` of `task` (the highway search mixes densities).
    fn synth_start(task: Self::Task, seed: u64) -> Self {
        let mut d = Self::new(task);
        d.synth_reset(seed);
        d
    }

    /// Reset to the synthesizer's held-out or search seed `seed`: the seeded state, except for
    /// the seeds on which the domain's search draws other worlds (Karel's larger worlds,
    /// `synth::Config::larger`).
    fn synth_reset(&mut self, seed: u64) {
        self.reset_seed(seed);
    }

    /// Other tasks a program synthesized for `task` is also validated on, on the same held-out
    /// seeds (highway: the other density, as the search mixes both).
    fn companions(_task: Self::Task) -> Vec<Self::Task> {
        Vec::new()
    }

    /// The synthesizer's settings for a task (the artifact's, where it has them).
    fn synth_config(_task: Self::Task) -> crate::synth::Config {
        crate::synth::Config::default()
    }
}

/// An episode of `task`, at side `size` if given (`--size`).
pub fn episode<D: Env>(task: D::Task, size: Option<usize>) -> Result<D, Diagnostic>
where
    D::State: Clone + Send + Sync,
{
    match size {
        None => Ok(D::new(task)),
        Some(n) => D::with_size(task, n),
    }
}

/// E0513: `task` of `domain` cannot draw worlds of side `side`. `range` is the sides it can
/// draw, if it draws any other than its default.
pub fn size_error(
    domain: &str,
    task: &str,
    side: usize,
    range: Option<(usize, usize)>,
) -> Diagnostic {
    match range {
        Some((lo, hi)) => Diagnostic::error(
            "E0513",
            format!("task `{task}` cannot draw worlds of side {side}"),
        )
        .with_hint(format!("give a side from {lo} to {hi} (border included)")),
        None => Diagnostic::error(
            "E0513",
            format!("task `{task}` of `{domain}` draws worlds of one size only"),
        )
        .with_hint(
            "`--size` applies to Karel's stairClimber, fourCorners, topOff, maze, harvester and seeder",
        ),
    }
}
