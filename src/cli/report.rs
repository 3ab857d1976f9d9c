//! `synth --report` and `eval --report`: the episodes a report shows, run again with the domain's
//! pictures, and the page (`crate::report`) written.

use super::env::Env;
use super::{print_plain, Ctx};
use crate::diag::Diagnostic;
use crate::eval::{self, Limits, Outcome};
use crate::ir::Program;
use crate::report::{self, Animation, Page, Run, Shown};
use rayon::prelude::*;
use std::path::Path;

/// The pictures a page holds at most, in bytes of SVG: an episode past it shows its initial state
/// only, and one whose initial state does not fit either is left out of the gallery.
pub(super) const PICTURE_BUDGET: usize = 4_000_000;
/// Episodes drawn at most, whatever `--report-episodes` says.
pub(super) const MAX_SHOWN: usize = 200;

/// Builds the environment of episode `i`, recording its frames or not.
pub(super) type Start<'a, D> = dyn Fn(usize, bool) -> D + Sync + 'a;

/// Runs `program` on episodes `0..n`, in parallel, results in order.
pub(super) fn outcomes<D: Env>(program: &Program, n: usize, start: &Start<'_, D>) -> Vec<Outcome>
where
    D::State: Clone + Send + Sync,
{
    (0..n)
        .into_par_iter()
        .map(|i| eval::run(program, &mut start(i, false), Limits::default()))
        .collect()
}

/// The pictures of the episodes `chosen` (the first [`MAX_SHOWN`]): each one's initial state, and
/// its run animated, within [`PICTURE_BUDGET`] (in the order chosen).
pub(super) fn pictures<D: Env>(
    program: &Program,
    chosen: &[usize],
    start: &Start<'_, D>,
) -> Vec<Shown>
where
    D::State: Clone + Send + Sync,
{
    let chosen = &chosen[..chosen.len().min(MAX_SHOWN)];
    let drawn: Vec<(String, Animation)> = chosen
        .par_iter()
        .map(|&i| {
            let initial = start(i, false).svg(false);
            let mut env = start(i, true);
            eval::run(program, &mut env, Limits::default());
            let (frames, seconds) = env.svg_timing();
            let svg = env.svg(true);
            (
                initial,
                Animation {
                    svg,
                    frames,
                    seconds,
                },
            )
        })
        .collect();
    let mut left = PICTURE_BUDGET;
    let mut shown = Vec::new();
    for (&run, (initial, a)) in chosen.iter().zip(drawn) {
        if initial.len() > left {
            break;
        }
        left -= initial.len();
        let fits = a.svg.len() <= left;
        if fits {
            left -= a.svg.len();
        }
        shown.push(Shown {
            run,
            initial,
            animation: fits.then_some(a),
        });
    }
    shown
}

/// The figures of each episode, for the page.
pub(super) fn runs<D: Env>(
    task: D::Task,
    outcomes: &[Outcome],
    label: impl Fn(usize) -> (String, String, report::Set),
) -> Vec<Run>
where
    D::State: Clone + Send + Sync,
{
    let judge = D::new(task);
    outcomes
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let (label, start, set) = label(i);
            Run {
                label,
                start,
                set,
                reward: o.reward,
                steps: o.steps,
                terminated_by: o.terminated_by.as_str(),
                success: judge.success(o.reward, o.terminated_by),
            }
        })
        .collect()
}

/// The command line as typed, without the binary's path: `regusc eval ...`.
pub(super) fn command_line() -> String {
    // `args_os`: a path that is not UTF-8 is shown lossily, never a panic.
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let quoted: Vec<String> = args
        .iter()
        .map(|a| {
            if !a.is_empty()
                && a.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
            {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', r"'\''"))
            }
        })
        .collect();
    format!("regusc {}", quoted.join(" "))
}

/// Writes the page to `path`; a file that cannot be written is E0503, as for the other outputs.
pub(super) fn write(ctx: &Ctx, path: &Path, page: &Page<'_>) -> Result<(), u8> {
    let html = report::render(page);
    std::fs::write(path, html).map_err(|e| {
        print_plain(
            ctx,
            &Diagnostic::error("E0503", format!("cannot write `{}`: {e}", path.display()))
                .with_hint("check that the folder exists and can be written"),
        );
        1
    })
}
