//! Fetch's adapter for the command line (`cli::env::Env`): its tasks, world files, pictures and
//! synthesis settings.

use crate::cli::env::Env;
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domain::DomainInfo;
use crate::domains::fetch;
use crate::span::FileId;

impl Env for fetch::Fetch {
    type Task = fetch::Task;
    type Spans = fetch::WorldSpans;

    fn domain_info() -> &'static DomainInfo {
        &fetch::FETCH
    }
    fn tasks() -> Vec<fetch::Task> {
        fetch::Task::ALL.to_vec()
    }
    fn task_name(t: fetch::Task) -> &'static str {
        t.name()
    }
    fn task_from_name(name: &str) -> Option<fetch::Task> {
        fetch::Task::from_name(name)
    }
    fn new(task: fetch::Task) -> Self {
        fetch::Fetch::new(task)
    }
    fn world_text(task: fetch::Task, seed: u64) -> String {
        task.generate(seed).to_text()
    }
    fn parse_world(
        text: &str,
        file: FileId,
    ) -> Result<(fetch::World, fetch::WorldSpans), Diagnostic> {
        fetch::World::parse_spanned(text, file).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn world_task(
        w: &fetch::World,
        spans: &fetch::WorldSpans,
        flag: Option<fetch::Task>,
        stem: Option<fetch::Task>,
    ) -> Result<fetch::Task, Diagnostic> {
        let requested = flag.or(if w.task.is_none() { stem } else { None });
        fetch::resolve_task(w, spans, requested).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn synth_config(task: fetch::Task) -> crate::synth::Config {
        fetch::synth::config(task)
    }
    fn bodies() -> &'static [&'static str] {
        &fetch::Gripper::NAMES
    }
    fn set_body(&mut self, name: &str) {
        if let Some(g) = fetch::Gripper::from_name(name) {
            fetch::Fetch::set_gripper(self, g);
        }
    }
    fn set_recording(&mut self, on: bool) {
        fetch::Fetch::set_recording(self, on);
    }
    fn ascii_frames(&self, _colour: bool) -> Vec<String> {
        self.frames().iter().map(fetch::render::ascii).collect()
    }
    fn svg(&self, animate: bool) -> String {
        let table = self.world().layout().table;
        if animate {
            fetch::render::svg(self.frames(), table, self.bumps(), true)
        } else {
            fetch::render::svg(&[self.frame()], table, self.bumps(), false)
        }
    }
    fn svg_timing(&self) -> (usize, f64) {
        (self.frames().len(), fetch::render::STEP_SECONDS)
    }
}
