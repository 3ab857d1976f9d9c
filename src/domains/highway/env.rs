//! Highway's adapter for the command line (`cli::env::Env`): its tasks, world files, pictures and
//! synthesis settings.

use crate::cli::env::Env;
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domain::DomainInfo;
use crate::domains::highway;
use crate::span::FileId;

impl Env for highway::Highway {
    type Task = highway::Task;
    type Spans = highway::WorldSpans;

    fn domain_info() -> &'static DomainInfo {
        &highway::HIGHWAY
    }
    fn tasks() -> Vec<highway::Task> {
        highway::Task::ALL.to_vec()
    }
    fn task_name(t: highway::Task) -> &'static str {
        t.name()
    }
    fn task_from_name(name: &str) -> Option<highway::Task> {
        highway::Task::from_name(name)
    }
    fn new(task: highway::Task) -> Self {
        highway::Highway::new(task)
    }
    fn world_text(task: highway::Task, seed: u64) -> String {
        task.generate(seed).to_text()
    }
    fn parse_world(
        text: &str,
        file: FileId,
    ) -> Result<(highway::World, highway::WorldSpans), Diagnostic> {
        highway::World::parse_spanned(text, file).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn world_task(
        w: &highway::World,
        spans: &highway::WorldSpans,
        flag: Option<highway::Task>,
        stem: Option<highway::Task>,
    ) -> Result<highway::Task, Diagnostic> {
        let requested = flag.or(if w.task.is_none() { stem } else { None });
        highway::resolve_task(w, spans, requested).map_err(IntoDiagnostic::into_diagnostic)
    }
    fn synth_start(task: highway::Task, seed: u64) -> Self {
        highway::synth::start(task, seed)
    }
    fn companions(task: highway::Task) -> Vec<highway::Task> {
        highway::Task::ALL
            .into_iter()
            .filter(|&t| t != task)
            .collect()
    }
    fn synth_config(task: highway::Task) -> crate::synth::Config {
        highway::synth::config(task)
    }
    fn set_recording(&mut self, on: bool) {
        highway::Highway::set_recording(self, on);
    }
    fn ascii_frames(&self, _colour: bool) -> Vec<String> {
        let frames = self.frames();
        // One picture per skill (every fifth frame), and the first.
        frames
            .iter()
            .enumerate()
            .filter(|(k, _)| k % super::sim::FRAMES == 0)
            .map(|(_, f)| highway::render::ascii(f))
            .collect()
    }
    fn svg(&self, animate: bool) -> String {
        if animate {
            highway::render::svg(self.frames(), true)
        } else {
            highway::render::svg(&[self.frame()], false)
        }
    }
    fn svg_timing(&self) -> (usize, f64) {
        (self.frames().len(), highway::render::FRAME_SECONDS)
    }
}
