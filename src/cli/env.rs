//! What the commands need from a domain besides [`Domain`]: its tasks, its world files, its pictures
//! and its synthesis settings. One small adapter per domain; `run`, `eval`, `world` and `synth` are
//! generic over it.

use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domain::{Domain, DomainInfo};
use crate::span::FileId;
use crate::{karel, minigrid};

/// A domain as the command line drives it.
pub(crate) trait Env: Domain + Clone + Send + Sized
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

    fn set_recording(&mut self, on: bool);
    /// The recorded frames as text.
    fn ascii_frames(&self, colour: bool) -> Vec<String>;
    /// The recorded run (or its last state) as SVG.
    fn svg(&self, animate: bool) -> String;

    /// The synthesizer's settings for a task (the artifact's, where it has them).
    fn synth_config(_task: Self::Task) -> crate::synth::Config {
        crate::synth::Config::default()
    }
}

impl Env for karel::Karel {
    type Task = karel::Task;
    type Spans = karel::WorldSpans;

    fn domain_info() -> &'static DomainInfo {
        &karel::KAREL
    }
    fn tasks() -> Vec<karel::Task> {
        karel::Task::ALL.to_vec()
    }
    fn task_name(t: karel::Task) -> &'static str {
        t.name()
    }
    fn task_from_name(name: &str) -> Option<karel::Task> {
        karel::Task::from_name(name)
    }
    fn new(task: karel::Task) -> Self {
        karel::Karel::new(task)
    }
    fn world_text(task: karel::Task, seed: u64) -> String {
        task.generate(seed).to_text()
    }
    fn parse_world(
        text: &str,
        file: FileId,
    ) -> Result<(karel::World, karel::WorldSpans), Diagnostic> {
        karel::World::parse_spanned(text, file).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn world_task(
        w: &karel::World,
        spans: &karel::WorldSpans,
        flag: Option<karel::Task>,
        stem: Option<karel::Task>,
    ) -> Result<karel::Task, Diagnostic> {
        let requested = flag.or(if w.task.is_none() { stem } else { None });
        let task =
            karel::resolve_task(w, spans, requested).map_err(IntoDiagnostic::into_diagnostic)?;
        task.check_world(w, spans)
            .map_err(IntoDiagnostic::into_diagnostic)?;
        Ok(task)
    }
    fn set_recording(&mut self, on: bool) {
        karel::Karel::set_recording(self, on);
    }
    fn ascii_frames(&self, _colour: bool) -> Vec<String> {
        self.frames().iter().map(karel::render::ascii).collect()
    }
    fn svg(&self, animate: bool) -> String {
        if animate {
            karel::render::svg(self.frames(), true)
        } else {
            karel::render::svg(&[self.world()], false)
        }
    }
    fn synth_config(task: karel::Task) -> crate::synth::Config {
        karel::synth::config(task)
    }
}

impl Env for minigrid::MiniGrid {
    type Task = minigrid::Task;
    type Spans = minigrid::WorldSpans;

    fn domain_info() -> &'static DomainInfo {
        &minigrid::MINIGRID
    }
    fn tasks() -> Vec<minigrid::Task> {
        minigrid::Task::ALL.to_vec()
    }
    fn task_name(t: minigrid::Task) -> &'static str {
        t.name()
    }
    fn task_from_name(name: &str) -> Option<minigrid::Task> {
        minigrid::Task::from_name(name)
    }
    fn new(task: minigrid::Task) -> Self {
        minigrid::MiniGrid::new(task)
    }
    fn world_text(task: minigrid::Task, seed: u64) -> String {
        task.generate(seed).to_text()
    }
    fn parse_world(
        text: &str,
        file: FileId,
    ) -> Result<(minigrid::World, minigrid::WorldSpans), Diagnostic> {
        minigrid::World::parse_spanned(text, file).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn world_task(
        w: &minigrid::World,
        spans: &minigrid::WorldSpans,
        flag: Option<minigrid::Task>,
        stem: Option<minigrid::Task>,
    ) -> Result<minigrid::Task, Diagnostic> {
        let requested = flag.or(if w.task.is_none() { stem } else { None });
        let task =
            minigrid::resolve_task(w, spans, requested).map_err(IntoDiagnostic::into_diagnostic)?;
        task.check_world(w, spans)
            .map_err(IntoDiagnostic::into_diagnostic)?;
        Ok(task)
    }
    fn set_recording(&mut self, on: bool) {
        minigrid::MiniGrid::set_recording(self, on);
    }
    fn ascii_frames(&self, colour: bool) -> Vec<String> {
        self.frames()
            .iter()
            .map(|w| minigrid::render::ascii(w, colour))
            .collect()
    }
    fn svg(&self, animate: bool) -> String {
        if animate {
            minigrid::render::svg(self.frames(), true)
        } else {
            minigrid::render::svg(&[self.world()], false)
        }
    }
}
