//! The ant domain's adapter for the command line (`cli::env::Env`): its tasks, world files,
//! pictures and synthesis settings.

use crate::cli::env::Env;
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domain::DomainInfo;
use crate::domains::ant;
use crate::span::FileId;

impl Env for ant::Ant {
    type Task = ant::Task;
    type Spans = ant::WorldSpans;

    fn domain_info() -> &'static DomainInfo {
        &ant::ANT
    }
    fn tasks() -> Vec<ant::Task> {
        ant::Task::ALL.to_vec()
    }
    fn task_name(t: ant::Task) -> &'static str {
        t.name()
    }
    fn task_from_name(name: &str) -> Option<ant::Task> {
        ant::Task::from_name(name)
    }
    fn new(task: ant::Task) -> Self {
        ant::Ant::new(task)
    }
    fn world_text(task: ant::Task, seed: u64) -> String {
        task.generate(seed).to_text()
    }
    fn parse_world(text: &str, file: FileId) -> Result<(ant::World, ant::WorldSpans), Diagnostic> {
        ant::World::parse_spanned(text, file).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn world_task(
        w: &ant::World,
        spans: &ant::WorldSpans,
        flag: Option<ant::Task>,
        stem: Option<ant::Task>,
    ) -> Result<ant::Task, Diagnostic> {
        let requested = flag.or(if w.task.is_none() { stem } else { None });
        ant::resolve_task(w, spans, requested).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn synth_start(task: ant::Task, seed: u64) -> Self {
        ant::synth::start(task, seed)
    }
    fn synth_config(task: ant::Task) -> crate::synth::Config {
        ant::synth::config(task)
    }
    fn bodies() -> &'static [&'static str] {
        &ant::BodyKind::NAMES
    }
    fn set_body(&mut self, name: &str) {
        if let Some(b) = ant::BodyKind::from_name(name) {
            ant::Ant::set_body(self, b);
        }
    }
    fn has_fuel() -> bool {
        true
    }
    fn set_fuel(&mut self, fuel: u64) {
        ant::Ant::set_fuel(self, fuel);
    }
    fn set_recording(&mut self, on: bool) {
        ant::Ant::set_recording(self, on);
    }
    fn ascii_frames(&self, _colour: bool) -> Vec<String> {
        // The maze after every move (turns are drawn with the move that follows them), and the
        // start.
        let frames = self.frames();
        let at: Vec<usize> = (0..frames.len())
            .filter(|&k| k == 0 || k + 1 == frames.len() || frames[k + 1].moves != frames[k].moves)
            .collect();
        ant::render::ascii_at(self, frames, &at)
    }
    fn svg(&self, animate: bool) -> String {
        ant::render::svg(self, self.frames(), animate)
    }
    fn svg_timing(&self) -> (usize, f64) {
        (
            self.frames().len(),
            ant::render::frame_seconds(self.frames().len()),
        )
    }
}
