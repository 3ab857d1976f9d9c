//! MiniGrid's adapter for the command line (`cli::env::Env`): its tasks, world files, pictures and
//! synthesis settings.

use crate::cli::env::Env;
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domain::DomainInfo;
use crate::domains::minigrid;
use crate::span::FileId;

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
    fn svg_timing(&self) -> (usize, f64) {
        (
            self.frames().len(),
            minigrid::render::frame_seconds(self.frames().len()),
        )
    }
}
