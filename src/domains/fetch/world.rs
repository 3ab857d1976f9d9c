//! Fetch world files: one initial scene — the table, the gripper, the block, the goal, and the
//! hook and bumps where the task has them.
//!
//! ```text
//! // comments start with //
//! task pickAndPlace            // optional: the task (default: hook if there is a hook line, else pickAndPlace)
//! fuel 200                     // optional: skills per episode (default 200)
//! seed 7                       // optional: the slip's random stream (default 0)
//! table 1.3 0.75 0.25 0.35     // optional: the table's centre x y and half extents x y (its top is at z 0.4)
//! gripper 1.3419 0.7491 0.5347 // optional: the grip site (default: Fetch's start pose)
//! block 1.25 0.70 0.425        // the block's centre
//! goal 1.35 0.80 0.60          // where the block must go
//! hook 1.10 0.35 0.415         // optional: the hook's grasp site (it lies along +x, its head toward +y)
//! bump 1.6 0.9 0.405 0.02 0.02 0.005   // any number: a fixed box on the table (centre, half extents)
//! body mujoco                  // optional: the gripper, `rapier` (default) or `mujoco`; `--body` overrides it
//! ```
//!
//! Errors use the world-file codes of the other domains: `E0401` unknown directive, `E0402` a second
//! line of a kind that takes one, `E0403` wrong number of arguments, `E0404` a bad number, `E0406`
//! an unknown task, `E0411` too large (more than 100 bumps, a fuel above 10⁶), `E0412` no `block`
//! or `goal` line, `E0413` outside the workspace (a position outside x 0.5..2.5, y −0.5..2, z
//! 0.4..1.5, a block below the table top, a half extent outside 0.001..0.5), `E0417` a task
//! mismatch (the world's task is another, or a hook task without a `hook` line), `E0420` an
//! unknown body.

use super::sim::{Gripper, BLOCK_HALF, TABLE_TOP, V3};
use super::task::Task;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::span::{FileId, Span};
use crate::worldtext::{self, Word};
use std::fmt::Write as _;

/// The most bumps a world may have.
pub const MAX_BUMPS: usize = 100;
/// The largest fuel a world file may set.
pub const MAX_FUEL: u64 = 1_000_000;
/// Where positions may lie: x, y, z ranges.
const WORKSPACE: [(f64, f64); 3] = [(0.5, 2.5), (-0.5, 2.0), (TABLE_TOP, 1.5)];

/// One initial scene.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub task: Option<Task>,
    /// Skills per episode; `None` is the task's 200.
    pub fuel: Option<u64>,
    /// The slip's random stream.
    pub seed: u64,
    /// The table's centre and half extents (its top at `TABLE_TOP`).
    pub table: (V3, V3),
    pub gripper: V3,
    pub block: V3,
    pub goal: V3,
    /// The hook's grasp site.
    pub hook: Option<V3>,
    /// Fixed boxes: centre and half extents.
    pub bumps: Vec<(V3, V3)>,
    /// The gripper the world asks for (`None`: the default unless `--body` says otherwise).
    pub body: Option<Gripper>,
}

/// Where a parsed world's parts are, for diagnostics after parsing.
#[derive(Clone, Debug)]
pub struct WorldSpans {
    pub file: FileId,
    pub task: Option<Span>,
    pub block: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum WorldErrorKind {
    UnknownDirective(String),
    Duplicate(&'static str),
    Arity {
        directive: &'static str,
        expected: &'static str,
    },
    BadNumber(String),
    UnknownTask {
        name: String,
        suggestion: Option<String>,
    },
    TooLarge(String),
    Missing(&'static str),
    Outside(String),
    TaskMismatch {
        world: Option<Task>,
        requested: Task,
    },
    BadBody(String),
}

#[derive(Clone, Debug, PartialEq)]
pub struct WorldError {
    pub span: Span,
    pub kind: WorldErrorKind,
}

impl std::fmt::Display for WorldErrorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use WorldErrorKind::*;
        match self {
            UnknownDirective(d) => write!(f, "unknown directive `{d}`"),
            Duplicate(d) => write!(f, "a second `{d}` line"),
            Arity {
                directive,
                expected,
            } => write!(f, "`{directive}` takes {expected}"),
            BadNumber(w) => write!(f, "`{w}` is not a valid number here"),
            UnknownTask { name, .. } => write!(f, "unknown task `{name}`"),
            TooLarge(what) => write!(f, "too large: {what}"),
            Missing(what) => write!(f, "the world has no `{what}` line"),
            Outside(what) => write!(f, "outside the workspace: {what}"),
            TaskMismatch {
                world: Some(world),
                requested,
            } => write!(
                f,
                "the world is a `{}` scene but `--task {}` was given",
                world.name(),
                requested.name()
            ),
            TaskMismatch {
                world: None,
                requested,
            } => write!(
                f,
                "task `{}` needs a hook, and the world has none",
                requested.name()
            ),
            BadBody(w) => write!(f, "unknown body `{w}`"),
        }
    }
}

impl IntoDiagnostic for WorldError {
    fn into_diagnostic(self) -> Diagnostic {
        use WorldErrorKind::*;
        let code = match &self.kind {
            UnknownDirective(_) => "E0401",
            Duplicate(_) => "E0402",
            Arity { .. } => "E0403",
            BadNumber(_) => "E0404",
            UnknownTask { .. } => "E0406",
            TooLarge(_) => "E0411",
            Missing(_) => "E0412",
            Outside(_) => "E0413",
            TaskMismatch { .. } => "E0417",
            BadBody(_) => "E0420",
        };
        let hint = match &self.kind {
            UnknownDirective(_) => {
                "the directives are `task`, `fuel`, `seed`, `table`, `gripper`, `block`, `goal`, `hook`, `bump` and `body`"
                    .to_string()
            }
            Duplicate(_) => "keep one of them".into(),
            Arity { .. } => "see `regusc world --env fetch --task pickAndPlace` for an example".into(),
            BadNumber(_) => "positions are decimals in metres; fuel and seed are whole numbers".into(),
            UnknownTask { suggestion, .. } => match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => "the tasks are pickAndPlace, pickAndPlaceNoSlip, hook, hookBumps".into(),
            },
            TooLarge(_) => format!("at most {MAX_BUMPS} bumps and a fuel of {MAX_FUEL}"),
            Missing(what) => format!("add a line `{what} X Y Z`"),
            Outside(_) => format!(
                "positions lie in x {}..{}, y {}..{}, z {}..{} (the table top is at z {TABLE_TOP}); half extents in 0.001..0.5",
                WORKSPACE[0].0, WORKSPACE[0].1, WORKSPACE[1].0, WORKSPACE[1].1, WORKSPACE[2].0, WORKSPACE[2].1
            ),
            TaskMismatch { world: Some(world), .. } => format!(
                "drop `--task` to use `{}`, or change the world's `task` line",
                world.name()
            ),
            TaskMismatch { world: None, .. } => "add a line `hook X Y Z`".into(),
            BadBody(_) => format!("the bodies are: {}", Gripper::NAMES.join(", ")),
        };
        Diagnostic::error(code, self.kind.to_string())
            .with_label(self.span, "here")
            .with_hint(hint)
    }
}

fn point(p: V3) -> String {
    format!("{} {} {}", p.x, p.y, p.z)
}

impl World {
    /// The world file's text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        if let Some(t) = self.task {
            let _ = writeln!(s, "task {}", t.name());
        }
        if let Some(f) = self.fuel {
            let _ = writeln!(s, "fuel {f}");
        }
        let _ = writeln!(s, "seed {}", self.seed);
        let (c, h) = self.table;
        let _ = writeln!(s, "table {} {} {} {}", c.x, c.y, h.x, h.y);
        let _ = writeln!(s, "gripper {}", point(self.gripper));
        let _ = writeln!(s, "block {}", point(self.block));
        let _ = writeln!(s, "goal {}", point(self.goal));
        if let Some(hk) = self.hook {
            let _ = writeln!(s, "hook {}", point(hk));
        }
        for (c, h) in &self.bumps {
            let _ = writeln!(s, "bump {} {}", point(*c), point(*h));
        }
        if let Some(b) = self.body {
            let _ = writeln!(s, "body {}", b.name());
        }
        s
    }

    pub fn parse(text: &str) -> Result<World, WorldError> {
        World::parse_spanned(text, FileId::default()).map(|(w, _)| w)
    }

    pub fn parse_spanned(text: &str, file: FileId) -> Result<(World, WorldSpans), WorldError> {
        let span = |w: Word<'_>| Span::new(file, w.at, w.at + w.text.len());
        let err = |w: Word<'_>, kind| WorldError {
            span: span(w),
            kind,
        };
        let mut task: Option<(Task, Span)> = None;
        let mut fuel: Option<u64> = None;
        let mut seed: Option<u64> = None;
        let mut body: Option<Gripper> = None;
        let mut table: Option<(V3, V3)> = None;
        let mut gripper: Option<V3> = None;
        let mut block: Option<(V3, Word<'_>)> = None;
        let mut goal: Option<V3> = None;
        let mut hook: Option<V3> = None;
        let mut bumps: Vec<(V3, V3)> = Vec::new();
        for (at, line) in worldtext::lines(text) {
            let words = worldtext::words(at, line);
            let Some(&head) = words.first() else { continue };
            let args = &words[1..];
            let arity = |n: usize, directive: &'static str, expected: &'static str| {
                if args.len() != n {
                    Err(err(
                        head,
                        WorldErrorKind::Arity {
                            directive,
                            expected,
                        },
                    ))
                } else {
                    Ok(())
                }
            };
            let once = |seen: bool, d: &'static str| {
                if seen {
                    Err(err(head, WorldErrorKind::Duplicate(d)))
                } else {
                    Ok(())
                }
            };
            let at3 = |args: &[Word<'_>]| -> Result<V3, WorldError> {
                let mut p = [0.0; 3];
                for (k, w) in args.iter().take(3).enumerate() {
                    let x = decimal(*w).map_err(|kind| err(*w, kind))?;
                    let (lo, hi) = WORKSPACE[k];
                    if !(lo..=hi).contains(&x) {
                        let axis = ["x", "y", "z"][k];
                        return Err(err(*w, WorldErrorKind::Outside(format!("{axis} = {x}"))));
                    }
                    p[k] = x;
                }
                Ok(V3::new(p[0], p[1], p[2]))
            };
            let half = |w: Word<'_>| -> Result<f64, WorldError> {
                let x = decimal(w).map_err(|kind| err(w, kind))?;
                if !(0.001..=0.5).contains(&x) {
                    return Err(err(
                        w,
                        WorldErrorKind::Outside(format!("a half extent of {x}")),
                    ));
                }
                Ok(x)
            };
            match head.text {
                "task" => {
                    arity(1, "task", "one task name")?;
                    once(task.is_some(), "task")?;
                    let name = args[0];
                    let t = Task::from_name(name.text).ok_or_else(|| {
                        err(
                            name,
                            WorldErrorKind::UnknownTask {
                                name: name.text.to_string(),
                                suggestion: did_you_mean(
                                    name.text,
                                    Task::ALL.iter().map(|t| t.name()),
                                )
                                .map(str::to_string),
                            },
                        )
                    })?;
                    task = Some((t, span(name)));
                }
                "fuel" => {
                    arity(1, "fuel", "one number")?;
                    once(fuel.is_some(), "fuel")?;
                    let n = whole(args[0]).map_err(|k| err(args[0], k))?;
                    if n > MAX_FUEL {
                        return Err(err(
                            args[0],
                            WorldErrorKind::TooLarge(format!("a fuel of {n}")),
                        ));
                    }
                    fuel = Some(n);
                }
                "body" => {
                    arity(1, "body", "one name")?;
                    once(body.is_some(), "body")?;
                    body = Some(Gripper::from_name(args[0].text).ok_or_else(|| {
                        err(args[0], WorldErrorKind::BadBody(args[0].text.to_string()))
                    })?);
                }
                "seed" => {
                    arity(1, "seed", "one number")?;
                    once(seed.is_some(), "seed")?;
                    seed = Some(whole(args[0]).map_err(|k| err(args[0], k))?);
                }
                "table" => {
                    arity(4, "table", "a centre x y and half extents x y")?;
                    once(table.is_some(), "table")?;
                    let mut c = [0.0; 2];
                    for (k, w) in args[..2].iter().enumerate() {
                        let x = decimal(*w).map_err(|kind| err(*w, kind))?;
                        let (lo, hi) = WORKSPACE[k];
                        if !(lo..=hi).contains(&x) {
                            return Err(err(
                                *w,
                                WorldErrorKind::Outside(format!("a table centre at {x}")),
                            ));
                        }
                        c[k] = x;
                    }
                    let (hx, hy) = (half(args[2])?, half(args[3])?);
                    table = Some((
                        V3::new(c[0], c[1], TABLE_TOP / 2.0),
                        V3::new(hx, hy, TABLE_TOP / 2.0),
                    ));
                }
                "gripper" => {
                    arity(3, "gripper", "a position x y z")?;
                    once(gripper.is_some(), "gripper")?;
                    gripper = Some(at3(args)?);
                }
                "block" => {
                    arity(3, "block", "a position x y z")?;
                    once(block.is_some(), "block")?;
                    let p = at3(args)?;
                    if p.z < TABLE_TOP + BLOCK_HALF - 1e-9 {
                        return Err(err(
                            args[2],
                            WorldErrorKind::Outside(format!(
                                "a block centre at z = {} is inside the table (it rests at {})",
                                p.z,
                                TABLE_TOP + BLOCK_HALF
                            )),
                        ));
                    }
                    block = Some((p, head));
                }
                "goal" => {
                    arity(3, "goal", "a position x y z")?;
                    once(goal.is_some(), "goal")?;
                    goal = Some(at3(args)?);
                }
                "hook" => {
                    arity(3, "hook", "a position x y z")?;
                    once(hook.is_some(), "hook")?;
                    hook = Some(at3(args)?);
                }
                "bump" => {
                    arity(6, "bump", "a centre x y z and half extents x y z")?;
                    if bumps.len() >= MAX_BUMPS {
                        return Err(err(
                            head,
                            WorldErrorKind::TooLarge(format!("more than {MAX_BUMPS} bumps")),
                        ));
                    }
                    let c = at3(&args[..3])?;
                    let h = V3::new(half(args[3])?, half(args[4])?, half(args[5])?);
                    bumps.push((c, h));
                }
                other => {
                    return Err(err(head, WorldErrorKind::UnknownDirective(other.into())));
                }
            }
        }
        let end = Span::new(file, text.len(), text.len());
        let Some((block, block_word)) = block else {
            return Err(WorldError {
                span: end,
                kind: WorldErrorKind::Missing("block"),
            });
        };
        let Some(goal) = goal else {
            return Err(WorldError {
                span: end,
                kind: WorldErrorKind::Missing("goal"),
            });
        };
        let default_table = if hook.is_some() {
            super::tasks::hook_table()
        } else {
            super::tasks::pick_table()
        };
        let world = World {
            task: task.map(|(t, _)| t),
            fuel,
            seed: seed.unwrap_or(0),
            table: table.unwrap_or(default_table),
            gripper: gripper.unwrap_or(super::tasks::INITIAL_GRIP),
            block,
            goal,
            hook,
            bumps,
            body,
        };
        let spans = WorldSpans {
            file,
            task: task.map(|(_, s)| s),
            block: span(block_word),
        };
        Ok((world, spans))
    }
}

fn whole(w: Word<'_>) -> Result<u64, WorldErrorKind> {
    w.whole()
        .ok_or_else(|| WorldErrorKind::BadNumber(w.text.to_string()))
}

fn decimal(w: Word<'_>) -> Result<f64, WorldErrorKind> {
    w.decimal()
        .ok_or_else(|| WorldErrorKind::BadNumber(w.text.to_string()))
}

/// The task to run a world with: `requested` (the flag, else the file's stem), else the world's own,
/// else `hook` for a world with a hook and `pickAndPlace` for one without.
pub fn resolve_task(
    w: &World,
    spans: &WorldSpans,
    requested: Option<Task>,
) -> Result<Task, WorldError> {
    let at = spans.task.unwrap_or(spans.block);
    let t = match (w.task, requested) {
        (Some(world), Some(requested)) if world != requested => {
            return Err(WorldError {
                span: at,
                kind: WorldErrorKind::TaskMismatch {
                    world: Some(world),
                    requested,
                },
            })
        }
        (Some(t), _) | (None, Some(t)) => t,
        (None, None) if w.hook.is_some() => Task::Hook,
        (None, None) => Task::PickAndPlace,
    };
    if t.has_hook() && w.hook.is_none() {
        return Err(WorldError {
            span: at,
            kind: WorldErrorKind::TaskMismatch {
                world: None,
                requested: t,
            },
        });
    }
    Ok(t)
}
