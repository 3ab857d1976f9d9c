//! Highway world files: one initial scene — the road, the ego and every other vehicle.
//!
//! ```text
//! // comments start with //
//! task highway             // optional: the task (its traffic density only matters to generators)
//! lanes 8                  // optional: lanes of the road (default 8), lane 0 the leftmost
//! fuel 30                  // optional: skills per episode (default 30)
//! ego 3 81.4 25            // lane, position along the road [m], speed [m/s]
//! vehicle 5 120.25 22.5 4.1   // lane, position, speed, and optionally the IDM exponent (default 4)
//! vehicle 0 133 21.75
//! ```
//!
//! Every vehicle starts on its lane's centre line, heading along the road. Errors use the world-file
//! codes Karel's and MiniGrid's files use: `E0401` unknown directive, `E0402` a second `ego`, `lanes`,
//! `fuel` or `task` line, `E0403` wrong number of arguments, `E0404` a bad number, `E0406` an unknown
//! task, `E0411` too large (more than 16 lanes, 1000 vehicles, a fuel above 10⁶), `E0412` no `ego`
//! line, `E0413` a vehicle off the road (a lane the road does not have, a position outside 0..9000 m,
//! a speed outside -40..40 m/s or an exponent outside 1..10), `E0417` a task mismatch. A world without a task runs as `highway`.

use super::task::Task;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::span::{FileId, Span};
use crate::worldtext::{self, Word};
use std::fmt::Write as _;

/// The most lanes a road may have.
pub const MAX_LANES: usize = 16;
/// The most other vehicles a scene may have.
pub const MAX_VEHICLES: usize = 1000;
/// The largest fuel a world file may set.
pub const MAX_FUEL: u64 = 1_000_000;
/// Positions must lie in `0..MAX_X` (the road is 10 km long; runs are 30 s).
pub const MAX_X: f64 = 9000.0;

/// A vehicle's initial placement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    pub lane: usize,
    pub x: f64,
    pub speed: f64,
    /// The IDM exponent (other vehicles only; `None` is highway-env's default 4).
    pub delta: Option<f64>,
}

/// One initial scene.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub task: Option<Task>,
    pub lanes: usize,
    /// Skills per episode; `None` is the task's 30.
    pub fuel: Option<u64>,
    pub ego: Placed,
    pub others: Vec<Placed>,
}

/// Where a parsed world's parts are, for diagnostics after parsing.
#[derive(Clone, Debug)]
pub struct WorldSpans {
    pub file: FileId,
    pub task: Option<Span>,
    pub ego: Span,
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
    NoEgo,
    OffRoad(String),
    TaskMismatch {
        world: Task,
        requested: Task,
    },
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
            NoEgo => write!(f, "the world has no `ego` line"),
            OffRoad(what) => write!(f, "off the road: {what}"),
            TaskMismatch { world, requested } => write!(
                f,
                "the world is a `{}` scene but `--task {}` was given",
                world.name(),
                requested.name()
            ),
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
            NoEgo => "E0412",
            OffRoad(_) => "E0413",
            TaskMismatch { .. } => "E0417",
        };
        let hint = match &self.kind {
            UnknownDirective(_) => {
                "the directives are `task`, `lanes`, `fuel`, `ego` and `vehicle`".to_string()
            }
            Duplicate(_) => "keep one of them".into(),
            Arity { .. } => "see `regusc world --env highway --task highway` for an example".into(),
            BadNumber(_) => "lanes are whole numbers from 0; positions and speeds are decimals".into(),
            UnknownTask { suggestion, .. } => match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => "the tasks are highway, highwaySparse".into(),
            },
            TooLarge(_) => format!(
                "at most {MAX_LANES} lanes, {MAX_VEHICLES} vehicles and a fuel of {MAX_FUEL}"
            ),
            NoEgo => "add a line `ego LANE X SPEED`".into(),
            OffRoad(_) => format!(
                "lanes count from 0 (the leftmost), positions lie in 0..{MAX_X} m, speeds in -40..40 m/s"
            ),
            TaskMismatch { world, .. } => format!(
                "drop `--task` to use `{}`, or change the world's `task` line",
                world.name()
            ),
        };
        Diagnostic::error(code, self.kind.to_string())
            .with_label(self.span, "here")
            .with_hint(hint)
    }
}

impl World {
    /// The world file's text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        if let Some(t) = self.task {
            let _ = writeln!(s, "task {}", t.name());
        }
        let _ = writeln!(s, "lanes {}", self.lanes);
        if let Some(f) = self.fuel {
            let _ = writeln!(s, "fuel {f}");
        }
        let e = &self.ego;
        let _ = writeln!(s, "ego {} {} {}", e.lane, e.x, e.speed);
        for v in &self.others {
            let _ = write!(s, "vehicle {} {} {}", v.lane, v.x, v.speed);
            if let Some(d) = v.delta {
                let _ = write!(s, " {d}");
            }
            s.push('\n');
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
        let mut lanes: Option<(usize, Word<'_>)> = None;
        let mut fuel: Option<u64> = None;
        let mut ego: Option<(Placed, Word<'_>)> = None;
        let mut others: Vec<(Placed, Word<'_>)> = Vec::new();
        for (at, line) in worldtext::lines(text) {
            let words = worldtext::words(at, line);
            let Some(&head) = words.first() else { continue };
            let args = &words[1..];
            let arity = |n: usize, m: usize, directive: &'static str, expected: &'static str| {
                if args.len() < n || args.len() > m {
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
            match head.text {
                "task" => {
                    arity(1, 1, "task", "one task name")?;
                    if task.is_some() {
                        return Err(err(head, WorldErrorKind::Duplicate("task")));
                    }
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
                "lanes" => {
                    arity(1, 1, "lanes", "one number")?;
                    if lanes.is_some() {
                        return Err(err(head, WorldErrorKind::Duplicate("lanes")));
                    }
                    let n = whole(args[0]).map_err(|k| err(args[0], k))?;
                    if n == 0 {
                        return Err(err(
                            args[0],
                            WorldErrorKind::OffRoad("a road of 0 lanes".into()),
                        ));
                    }
                    if n > MAX_LANES as u64 {
                        return Err(err(
                            args[0],
                            WorldErrorKind::TooLarge(format!("a road of {n} lanes")),
                        ));
                    }
                    lanes = Some((n as usize, args[0]));
                }
                "fuel" => {
                    arity(1, 1, "fuel", "one number")?;
                    if fuel.is_some() {
                        return Err(err(head, WorldErrorKind::Duplicate("fuel")));
                    }
                    let n = whole(args[0]).map_err(|k| err(args[0], k))?;
                    if n > MAX_FUEL {
                        return Err(err(
                            args[0],
                            WorldErrorKind::TooLarge(format!("a fuel of {n}")),
                        ));
                    }
                    fuel = Some(n);
                }
                "ego" => {
                    arity(3, 3, "ego", "a lane, a position and a speed")?;
                    if ego.is_some() {
                        return Err(err(head, WorldErrorKind::Duplicate("ego")));
                    }
                    ego = Some((placed(args, false).map_err(|(w, k)| err(w, k))?, head));
                }
                "vehicle" => {
                    arity(
                        3,
                        4,
                        "vehicle",
                        "a lane, a position, a speed and optionally an IDM exponent",
                    )?;
                    if others.len() >= MAX_VEHICLES {
                        return Err(err(
                            head,
                            WorldErrorKind::TooLarge(format!("more than {MAX_VEHICLES} vehicles")),
                        ));
                    }
                    others.push((placed(args, true).map_err(|(w, k)| err(w, k))?, head));
                }
                other => {
                    return Err(err(head, WorldErrorKind::UnknownDirective(other.into())));
                }
            }
        }
        let Some((ego, ego_word)) = ego else {
            let end = text.len();
            return Err(WorldError {
                span: Span::new(file, end, end),
                kind: WorldErrorKind::NoEgo,
            });
        };
        let lane_count = lanes.map(|(n, _)| n).unwrap_or(super::tasks::LANES);
        for (p, w) in std::iter::once((ego, ego_word)).chain(others.iter().copied()) {
            if p.lane >= lane_count {
                return Err(err(
                    w,
                    WorldErrorKind::OffRoad(format!(
                        "lane {} on a road of {lane_count} lanes",
                        p.lane
                    )),
                ));
            }
        }
        let world = World {
            task: task.map(|(t, _)| t),
            lanes: lane_count,
            fuel,
            ego,
            others: others.into_iter().map(|(p, _)| p).collect(),
        };
        let spans = WorldSpans {
            file,
            task: task.map(|(_, s)| s),
            ego: span(ego_word),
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

fn placed<'a>(args: &[Word<'a>], other: bool) -> Result<Placed, (Word<'a>, WorldErrorKind)> {
    let lane = whole(args[0]).map_err(|k| (args[0], k))?;
    let x = decimal(args[1]).map_err(|k| (args[1], k))?;
    if !(0.0..MAX_X).contains(&x) {
        return Err((args[1], WorldErrorKind::OffRoad(format!("position {x} m"))));
    }
    let speed = decimal(args[2]).map_err(|k| (args[2], k))?;
    if !(-40.0..=40.0).contains(&speed) {
        return Err((
            args[2],
            WorldErrorKind::OffRoad(format!("a speed of {speed} m/s")),
        ));
    }
    let delta = match args.get(3) {
        Some(&w) if other => {
            let d = decimal(w).map_err(|k| (w, k))?;
            if !(1.0..=10.0).contains(&d) {
                return Err((
                    w,
                    WorldErrorKind::OffRoad(format!("an IDM exponent of {d}")),
                ));
            }
            Some(d)
        }
        _ => None,
    };
    if lane >= MAX_LANES as u64 {
        return Err((
            args[0],
            WorldErrorKind::OffRoad(format!("lane {lane}; a road has at most {MAX_LANES}")),
        ));
    }
    Ok(Placed {
        lane: lane as usize,
        x,
        speed,
        delta,
    })
}

/// The task to run a world with: `requested` (the flag, else the file's stem), else the world's own,
/// else `highway`.
pub fn resolve_task(
    w: &World,
    spans: &WorldSpans,
    requested: Option<Task>,
) -> Result<Task, WorldError> {
    match (w.task, requested) {
        (Some(world), Some(requested)) if world != requested => Err(WorldError {
            span: spans.task.unwrap_or(spans.ego),
            kind: WorldErrorKind::TaskMismatch { world, requested },
        }),
        (Some(t), _) | (None, Some(t)) => Ok(t),
        // The task only sets the generators' density: a world runs the same under either.
        (None, None) => Ok(Task::Highway),
    }
}
