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
        Self::at_seed(task, seed)
    }

    /// The synthesizer's settings for a task (the artifact's, where it has them).
    fn synth_config(_task: Self::Task) -> crate::synth::Config {
        crate::synth::Config::default()
    }
}
