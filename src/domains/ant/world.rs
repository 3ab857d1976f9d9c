//! Ant world files: one maze (its walls and optionally its corridor map), a start, a goal and an
//! initial heading, so that users can draw their own mazes.
//!
//! ```text
//! // comments start with //
//! task antU                 // optional: the task the world belongs to
//! wall 0 1.5 0.75 7.5       // a wall box: centre x y, half-extents hx hy [m]
//! wall 0 10 3.75 1
//! area -3.75 -6 -0.75 9  9 -9 -3.75 0.75
//!                           // optional, a corridor-map rectangle: x0 y0 x1 y1, then the bounds
//!                           // its readings use: top bottom left right
//! start -2.25 7.5           // the robot's centre
//! goal 2.25 7.5
//! heading -y                // +x, +y, -x, -y (or POS_X ..., or east, north, west, south)
//! front 1.2                 // optional: the front threshold (default: 1.2 in runs, 1.5 in the search)
//! side 3                    // optional: the side probes' threshold (default 3)
//! probe 1 1                 // optional: the probes' sideways and lengthwise offsets (default 0.5625 1.125)
//! fuel 800                  // optional: moves per episode (default 800)
//! noise 1                   // optional: scales the motion noise (default 1; 0 is deterministic)
//! seed 7                    // optional: the motion noise's seed (default 0)
//! body quadruped            // optional: `planar` (default) or `quadruped`; `--body` overrides it
//! ```
//!
//! Areas are searched in file order (the first containing a point gives its reading); a world
//! without areas reads the real distance to the nearest wall along each axis. Errors use the
//! world-file codes the other domains use: `E0401` unknown directive, `E0402` a second line of a
//! directive that appears once, `E0403` wrong number of arguments, `E0404` a bad number, `E0405` a
//! bad heading, `E0406` an unknown task, `E0411` too large (more than 1000 walls or areas,
//! coordinates beyond ±1000 m, a fuel above 10⁶, a noise above 10), `E0412` no `start` or no
//! `goal` line, `E0413` a robot that does not fit where it starts (overlapping a wall, or where
//! the map has no reading), a wall or area of no size, or a negative threshold, `E0417` a task
//! mismatch, `E0420` an unknown body.

use super::maze::{Area, Heading, Maze, Rect, ANT_RADIUS};
use super::task::Task;
use super::BodyKind;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::span::{FileId, Span};
use crate::worldtext::{self, Word};
use std::fmt::Write as _;

/// The most walls, and the most areas, a world may have.
pub const MAX_BOXES: usize = 1000;
/// Coordinates lie in `-MAX_COORD..=MAX_COORD` metres.
pub const MAX_COORD: f64 = 1000.0;
/// The largest fuel a world file may set.
pub const MAX_FUEL: u64 = 1_000_000;
/// The largest noise factor.
pub const MAX_NOISE: f64 = 10.0;
/// The default side threshold and probe offsets (the artifact's S, π and W mazes').
pub const DEFAULT_SIDE: f64 = 3.0;
pub const DEFAULT_PROBE: (f64, f64) = (2.25 * 0.25, 2.25 * 0.5);

/// One maze episode's initial state.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    pub task: Option<Task>,
    pub maze: Maze,
    pub start: (f64, f64),
    pub goal: (f64, f64),
    pub heading: Heading,
    /// The front threshold; `None` is the domain's (1.2, or 1.5 in the synthesizer's search).
    pub front: Option<f64>,
    pub side: f64,
    pub probe: (f64, f64),
    /// Moves per episode; `None` is the task's 800.
    pub fuel: Option<u64>,
    pub noise: f64,
    pub seed: u64,
    /// The robot the world asks for (`None`: the planar robot unless `--body` says otherwise).
    pub body: Option<BodyKind>,
}

/// Where a parsed world's parts are, for diagnostics after parsing.
#[derive(Clone, Debug)]
pub struct WorldSpans {
    pub file: FileId,
    pub task: Option<Span>,
    pub start: Span,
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
    BadHeading(String),
    BadBody(String),
    UnknownTask {
        name: String,
        suggestion: Option<String>,
    },
    TooLarge(String),
    Missing(&'static str),
    Misplaced(String),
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
            BadHeading(w) => write!(f, "`{w}` is not a heading"),
            BadBody(w) => write!(f, "unknown body `{w}`"),
            UnknownTask { name, .. } => write!(f, "unknown task `{name}`"),
            TooLarge(what) => write!(f, "too large: {what}"),
            Missing(d) => write!(f, "the world has no `{d}` line"),
            Misplaced(what) => write!(f, "{what}"),
            TaskMismatch { world, requested } => write!(
                f,
                "the world is a `{}` maze but `--task {}` was given",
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
            BadHeading(_) => "E0405",
            BadBody(_) => "E0420",
            UnknownTask { .. } => "E0406",
            TooLarge(_) => "E0411",
            Missing(_) => "E0412",
            Misplaced(_) => "E0413",
            TaskMismatch { .. } => "E0417",
        };
        let hint = match &self.kind {
            UnknownDirective(_) => "the directives are `task`, `wall`, `area`, `start`, `goal`, `heading`, `front`, `side`, `probe`, `fuel`, `noise`, `seed` and `body`".to_string(),
            Duplicate(_) => "keep one of them".into(),
            Arity { .. } => "see `regusc world --env ant --task antU` for an example".into(),
            BadNumber(_) => "coordinates and sizes are decimals in metres; fuel and seed are whole numbers".into(),
            BadHeading(_) => "write `+x`, `+y`, `-x` or `-y`".into(),
            BadBody(w) => match did_you_mean(w, BodyKind::NAMES.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => "the bodies are `planar` and `quadruped`".into(),
            },
            UnknownTask { suggestion, .. } => match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => "the tasks are antU, antS, antPi, antW".into(),
            },
            TooLarge(_) => format!(
                "at most {MAX_BOXES} walls and areas, coordinates within ±{MAX_COORD} m, a fuel of {MAX_FUEL} and a noise of {MAX_NOISE}"
            ),
            Missing(d) => format!("add a line `{d} X Y`"),
            Misplaced(_) => format!(
                "the robot is a disk of radius {ANT_RADIUS} m: it must start clear of every wall, inside an area if the world has any"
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

/// A number as a world file writes it: the shortest text that reads back the same.
/// A wall's corners where writing them back (`to_text`, as a centre and half-extents) reads to
/// the same corners: the file's numbers are rounded through `x ± hx`, and writing the rounded
/// corners' centre and half-extents can round them once more (write → read must be the identity).
fn settled(mut r: Rect) -> Rect {
    for _ in 0..8 {
        let ((cx, cy), (hx, hy)) = (r.centre(), r.half());
        let next = Rect::centred(cx, cy, hx, hy);
        if next == r {
            break;
        }
        r = next;
    }
    r
}

fn num(x: f64) -> String {
    format!("{x}")
}

impl World {
    /// The world file's text.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        if let Some(t) = self.task {
            let _ = writeln!(s, "task {}", t.name());
        }
        for w in &self.maze.walls {
            let (cx, cy) = w.centre();
            let (hx, hy) = w.half();
            let _ = writeln!(s, "wall {} {} {} {}", num(cx), num(cy), num(hx), num(hy));
        }
        for a in &self.maze.areas {
            let r = a.rect;
            let _ = writeln!(
                s,
                "area {} {} {} {}  {} {} {} {}",
                num(r.x0),
                num(r.y0),
                num(r.x1),
                num(r.y1),
                num(a.top),
                num(a.bottom),
                num(a.left),
                num(a.right)
            );
        }
        let _ = writeln!(s, "start {} {}", num(self.start.0), num(self.start.1));
        let _ = writeln!(s, "goal {} {}", num(self.goal.0), num(self.goal.1));
        let _ = writeln!(s, "heading {}", self.heading.name());
        if let Some(f) = self.front {
            let _ = writeln!(s, "front {}", num(f));
        }
        let _ = writeln!(s, "side {}", num(self.side));
        let _ = writeln!(s, "probe {} {}", num(self.probe.0), num(self.probe.1));
        if let Some(f) = self.fuel {
            let _ = writeln!(s, "fuel {f}");
        }
        let _ = writeln!(s, "noise {}", num(self.noise));
        if let Some(b) = self.body {
            let _ = writeln!(s, "body {}", b.name());
        }
        let _ = writeln!(s, "seed {}", self.seed);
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
        let mut walls: Vec<Rect> = Vec::new();
        let mut areas: Vec<Area> = Vec::new();
        let mut start: Option<((f64, f64), Word<'_>)> = None;
        let mut goal: Option<(f64, f64)> = None;
        let mut heading: Option<Heading> = None;
        let mut front: Option<f64> = None;
        let mut side: Option<f64> = None;
        let mut probe: Option<(f64, f64)> = None;
        let mut fuel: Option<u64> = None;
        let mut noise: Option<f64> = None;
        let mut body: Option<BodyKind> = None;
        let mut seed: Option<u64> = None;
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
            let once = |seen: bool, directive: &'static str| {
                if seen {
                    Err(err(head, WorldErrorKind::Duplicate(directive)))
                } else {
                    Ok(())
                }
            };
            let coord = |w: Word<'_>| -> Result<f64, WorldError> {
                let x = decimal(w).map_err(|k| err(w, k))?;
                if x.abs() > MAX_COORD {
                    return Err(err(
                        w,
                        WorldErrorKind::TooLarge(format!("a coordinate of {x} m")),
                    ));
                }
                Ok(x)
            };
            let positive = |w: Word<'_>, what: &str| -> Result<f64, WorldError> {
                let x = coord(w)?;
                if x <= 0.0 {
                    return Err(err(
                        w,
                        WorldErrorKind::Misplaced(format!("{what} of {x} m")),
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
                "wall" => {
                    arity(4, "wall", "a centre x y and half-extents hx hy")?;
                    if walls.len() >= MAX_BOXES {
                        return Err(err(
                            head,
                            WorldErrorKind::TooLarge(format!("more than {MAX_BOXES} walls")),
                        ));
                    }
                    let (x, y) = (coord(args[0])?, coord(args[1])?);
                    let hx = positive(args[2], "a wall half-extent")?;
                    let hy = positive(args[3], "a wall half-extent")?;
                    walls.push(settled(Rect::centred(x, y, hx, hy)));
                }
                "area" => {
                    arity(
                        8,
                        "area",
                        "corners x0 y0 x1 y1 and the bounds top bottom left right",
                    )?;
                    if areas.len() >= MAX_BOXES {
                        return Err(err(
                            head,
                            WorldErrorKind::TooLarge(format!("more than {MAX_BOXES} areas")),
                        ));
                    }
                    let mut v = [0.0; 8];
                    for (k, w) in args.iter().enumerate() {
                        v[k] = coord(*w)?;
                    }
                    if v[2] < v[0] || v[3] < v[1] {
                        return Err(err(
                            head,
                            WorldErrorKind::Misplaced(
                                "an area whose x1 or y1 is below its x0 or y0".into(),
                            ),
                        ));
                    }
                    areas.push(Area {
                        rect: Rect {
                            x0: v[0],
                            y0: v[1],
                            x1: v[2],
                            y1: v[3],
                        },
                        top: v[4],
                        bottom: v[5],
                        left: v[6],
                        right: v[7],
                    });
                }
                "start" => {
                    arity(2, "start", "a position x y")?;
                    once(start.is_some(), "start")?;
                    start = Some(((coord(args[0])?, coord(args[1])?), head));
                }
                "goal" => {
                    arity(2, "goal", "a position x y")?;
                    once(goal.is_some(), "goal")?;
                    goal = Some((coord(args[0])?, coord(args[1])?));
                }
                "body" => {
                    arity(1, "body", "one body")?;
                    once(body.is_some(), "body")?;
                    body = Some(BodyKind::from_name(args[0].text).ok_or_else(|| {
                        err(args[0], WorldErrorKind::BadBody(args[0].text.into()))
                    })?);
                }
                "heading" => {
                    arity(1, "heading", "one heading")?;
                    once(heading.is_some(), "heading")?;
                    heading = Some(Heading::from_name(args[0].text).ok_or_else(|| {
                        err(args[0], WorldErrorKind::BadHeading(args[0].text.into()))
                    })?);
                }
                "front" => {
                    arity(1, "front", "one threshold")?;
                    once(front.is_some(), "front")?;
                    let x = coord(args[0])?;
                    if x < 0.0 {
                        return Err(err(
                            args[0],
                            WorldErrorKind::Misplaced(format!("a front threshold of {x} m")),
                        ));
                    }
                    front = Some(x);
                }
                "side" => {
                    arity(1, "side", "one threshold")?;
                    once(side.is_some(), "side")?;
                    let x = coord(args[0])?;
                    if x < 0.0 {
                        return Err(err(
                            args[0],
                            WorldErrorKind::Misplaced(format!("a side threshold of {x} m")),
                        ));
                    }
                    side = Some(x);
                }
                "probe" => {
                    arity(2, "probe", "a sideways and a lengthwise offset")?;
                    once(probe.is_some(), "probe")?;
                    let a = coord(args[0])?;
                    let b = coord(args[1])?;
                    for (x, w) in [(a, args[0]), (b, args[1])] {
                        if x < 0.0 {
                            return Err(err(
                                w,
                                WorldErrorKind::Misplaced(format!("a probe offset of {x} m")),
                            ));
                        }
                    }
                    probe = Some((a, b));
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
                "noise" => {
                    arity(1, "noise", "one factor")?;
                    once(noise.is_some(), "noise")?;
                    let x = decimal(args[0]).map_err(|k| err(args[0], k))?;
                    if !(0.0..=MAX_NOISE).contains(&x) {
                        return Err(err(
                            args[0],
                            WorldErrorKind::TooLarge(format!("a noise factor of {x}")),
                        ));
                    }
                    noise = Some(x);
                }
                "seed" => {
                    arity(1, "seed", "one number")?;
                    once(seed.is_some(), "seed")?;
                    seed = Some(whole(args[0]).map_err(|k| err(args[0], k))?);
                }
                other => {
                    return Err(err(head, WorldErrorKind::UnknownDirective(other.into())));
                }
            }
        }
        let end = Span::new(file, text.len(), text.len());
        let Some((start, start_word)) = start else {
            return Err(WorldError {
                span: end,
                kind: WorldErrorKind::Missing("start"),
            });
        };
        let Some(goal) = goal else {
            return Err(WorldError {
                span: end,
                kind: WorldErrorKind::Missing("goal"),
            });
        };
        let maze = Maze { walls, areas };
        if let Some(why) = misplaced(&maze, start) {
            return Err(err(start_word, WorldErrorKind::Misplaced(why)));
        }
        let world = World {
            task: task.map(|(t, _)| t),
            maze,
            start,
            goal,
            heading: heading.unwrap_or(Heading::PosX),
            front,
            side: side.unwrap_or(DEFAULT_SIDE),
            probe: probe.unwrap_or(DEFAULT_PROBE),
            fuel,
            noise: noise.unwrap_or(1.0),
            seed: seed.unwrap_or(0),
            body,
        };
        let spans = WorldSpans {
            file,
            task: task.map(|(_, s)| s),
            start: span(start_word),
        };
        Ok((world, spans))
    }
}

/// Why the robot cannot start at `p`, if it cannot.
pub fn misplaced(maze: &Maze, p: (f64, f64)) -> Option<String> {
    if let Some(w) = maze
        .walls
        .iter()
        .find(|w| w.inflated(ANT_RADIUS).contains_open(p.0, p.1) && overlaps(w, p))
    {
        let (cx, cy) = w.centre();
        return Some(format!(
            "a robot at ({}, {}) overlaps the wall centred at ({cx}, {cy})",
            p.0, p.1
        ));
    }
    if maze.reading(p.0, p.1).is_none() {
        return Some(format!(
            "the map has no reading at ({}, {}): no area contains it",
            p.0, p.1
        ));
    }
    None
}

/// Whether the disk at `p` overlaps the box (strictly).
fn overlaps(w: &Rect, p: (f64, f64)) -> bool {
    let dx = (w.x0 - p.0).max(0.0).max(p.0 - w.x1);
    let dy = (w.y0 - p.1).max(0.0).max(p.1 - w.y1);
    dx * dx + dy * dy < ANT_RADIUS * ANT_RADIUS - 1e-9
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
/// else `antU` (a world sets everything a task would; the task only names it).
pub fn resolve_task(
    w: &World,
    spans: &WorldSpans,
    requested: Option<Task>,
) -> Result<Task, WorldError> {
    match (w.task, requested) {
        (Some(world), Some(requested)) if world != requested => Err(WorldError {
            span: spans.task.unwrap_or(spans.start),
            kind: WorldErrorKind::TaskMismatch { world, requested },
        }),
        (Some(t), _) | (None, Some(t)) => Ok(t),
        (None, None) => Ok(Task::AntU),
    }
}
