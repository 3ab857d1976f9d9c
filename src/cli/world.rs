//! `regusc world`: write a task's seeded initial state as a world file.

use super::env::Env;
use super::run::{required_task, unknown_env};
use super::{print_plain, Ctx};
use crate::diag::Diagnostic;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct WorldArgs {
    /// The environment (`karel`, `minigrid`, `highway`, `fetch` or `ant`).
    #[arg(long, default_value = "karel")]
    pub env: String,
    /// The task whose generator draws the state.
    #[arg(long)]
    pub task: String,
    /// The seed of the initial state.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Draw the world at this side, border included; its `max_steps` line is the task's fuel
    /// scaled to the area (Karel's stairClimber, fourCorners, topOff, maze, harvester and seeder).
    #[arg(long, value_name = "N")]
    pub size: Option<usize>,
    /// Write to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

pub fn world(ctx: &Ctx, a: WorldArgs) -> u8 {
    let env = a.env.clone();
    crate::with_env!(env.as_str(), D => world_in::<D>(ctx, a))
        .unwrap_or_else(|| unknown_env(ctx, &env))
}

fn world_in<D: Env>(ctx: &Ctx, a: WorldArgs) -> u8
where
    D::State: Clone + Send + Sync,
{
    let task = match required_task::<D>(ctx, &a.task) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let body = match a.size {
        None => D::world_text(task, a.seed),
        Some(n) => match D::world_text_sized(task, a.seed, n) {
            Ok(t) => t,
            Err(d) => {
                print_plain(ctx, &d);
                return 2;
            }
        },
    };
    let size = a.size.map(|n| format!(", side {n}")).unwrap_or_default();
    let text = format!(
        "// initial state of task {}, seed {}{size}, drawn by regusc\n{}",
        D::task_name(task),
        a.seed,
        body
    );
    match &a.out {
        Some(path) => {
            if let Err(e) = std::fs::write(path, text) {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display())),
                );
                return 1;
            }
        }
        None => out!("{text}"),
    }
    0
}
