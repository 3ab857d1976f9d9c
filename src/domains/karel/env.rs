//! Karel's adapter for the command line (`cli::env::Env`): its tasks, world files, pictures and
//! synthesis settings.

use crate::cli::env::Env;
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domain::DomainInfo;
use crate::domains::karel;
use crate::span::FileId;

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
    fn with_size(task: karel::Task, side: usize) -> Result<Self, Diagnostic> {
        karel::Karel::with_side(task, side).map_err(|e| {
            let range = match e {
                karel::tasks::SideError::Fixed => None,
                karel::tasks::SideError::OutOfRange => {
                    Some((karel::tasks::MIN_SIDE, karel::tasks::MAX_SIDE))
                }
            };
            crate::cli::env::size_error("karel", task.name(), side, range)
        })
    }
    fn world_text_sized(task: karel::Task, seed: u64, side: usize) -> Result<String, Diagnostic> {
        Self::with_size(task, side)?;
        Ok(task.generate_at(seed, Some(side)).to_text())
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
    fn svg_timing(&self) -> (usize, f64) {
        (
            self.frames().len(),
            karel::render::frame_seconds(self.frames().len()),
        )
    }
    fn synth_reset(&mut self, seed: u64) {
        self.set_side(karel::synth::side_for(self.task(), seed));
        crate::domain::Domain::reset_seed(self, seed);
    }
    fn synth_config(task: karel::Task) -> crate::synth::Config {
        karel::synth::config(task)
    }
}
