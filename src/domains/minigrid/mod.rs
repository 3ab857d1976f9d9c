//! The MiniGrid domain (paper Sec. 5.2; the artifact's semantics in `regus-other-domains.md` §1):
//! a grid of walls, lava, doors, keys, balls, boxes and a goal; one agent with a facing that can
//! carry one object; the eight tasks of the artifact's curriculum.
//!
//! [`MiniGrid`] implements [`Domain`] over a flat row-major `Vec<Cell>` (the [`World`] itself, with a
//! wall border, so that every neighbour of the agent is in range); a skill changes at most two cells
//! and never allocates.
//!
//! Object-typed predicates replace the artifact's predicate-name rewriting (`goal_on_right` →
//! `key_on_right`): `present(o)`, `onLeft(o)` and `onRight(o)` take an object of type `target`, and
//! `pickup`/`drop` take an `item`, `toggle` a `door`, so that `pickup(door)` is a type error.
//!
//! - `present(goal)` means the agent **stands on** the goal; `present(o)` for every other object
//!   means the agent **faces** it (keys, balls, boxes and closed doors cannot be entered) — the
//!   artifact's `goal_present` against `key_present`/`front_is_key`.
//! - `door` is any door that is not open (closed or locked: `front_is_closed_door`); `lockedDoor`
//!   only a locked one (`front_is_locked_door`).
//! - `onLeft(o)`/`onRight(o)`: along the side up to 3 cells, the first cell that is not empty
//!   decides (an open door or a wall stops the ray and is no object).
//! - `frontIsClear()`: the front cell is empty, the goal, a key (sic: the agent cannot enter it) or a
//!   door that is not locked; `leftIsClear()`/`rightIsClear()`: empty, the goal or any door (locked
//!   ones too). These are the artifact's truth conditions, quirks included.

mod env;
pub mod render;
pub mod task;
pub mod tasks;
pub mod world;

pub use task::Task;
pub use tasks::Reward;
pub use world::{resolve_task, Cell, Colour, Kind, World, WorldError, WorldErrorKind, WorldSpans};

use crate::domain::{Domain, DomainInfo, Id, Termination};
use crate::domains::geom::Dir;

/// The MiniGrid domain's declarations; host ids are positions in these lists.
pub static MINIGRID: DomainInfo = DomainInfo {
    name: "minigrid",
    module: include_str!("../../../stdlib/minigrid.regus"),
    predicates: &[
        "frontIsClear",
        "leftIsClear",
        "rightIsClear",
        "frontIsLava",
        "present",
        "onLeft",
        "onRight",
        "carrying",
        "clearToDrop",
    ],
    skills: &["move", "turnLeft", "turnRight", "pickup", "drop", "toggle"],
    objects: &["goal", "key", "ball", "box", "door", "lockedDoor"],
    tasks: &[
        "randomCrossing",
        "lavaCrossing",
        "multiRoomNoDoor",
        "multiRoom",
        "lockedRoom",
        "doorKey8x8",
        "putNearTwoRoom",
        "unlockPickup",
    ],
    aliases: &[
        ("front_is_clear", "frontIsClear()"),
        ("left_is_clear", "leftIsClear()"),
        ("right_is_clear", "rightIsClear()"),
        ("front_is_lava", "frontIsLava()"),
        ("goal_present", "present(goal)"),
        ("goal_on_left", "onLeft(goal)"),
        ("goal_on_right", "onRight(goal)"),
        ("front_is_closed_door", "present(door)"),
        ("front_is_locked_door", "present(lockedDoor)"),
        ("locked_door_present", "present(lockedDoor)"),
        ("locked_door_on_right", "onRight(lockedDoor)"),
        ("front_is_key", "present(key)"),
        ("key_present", "present(key)"),
        ("key_on_right", "onRight(key)"),
        ("front_is_ball", "present(ball)"),
        ("ball_present", "present(ball)"),
        ("ball_on_right", "onRight(ball)"),
        ("has_key", "carrying(key)"),
        ("hasKey", "carrying(key)"),
        ("clear_to_drop", "clearToDrop()"),
        ("turn_left", "turnLeft()"),
        ("turn_right", "turnRight()"),
        ("pickUp", "pickup"),
    ],
    inverse_skills: &[("turnLeft", "turnRight"), ("pickup", "drop")],
    establishes: &[],
};

const FRONT_IS_CLEAR: Id = 0;
const LEFT_IS_CLEAR: Id = 1;
const RIGHT_IS_CLEAR: Id = 2;
const FRONT_IS_LAVA: Id = 3;
const PRESENT: Id = 4;
const ON_LEFT: Id = 5;
const ON_RIGHT: Id = 6;
const CARRYING: Id = 7;
const CLEAR_TO_DROP: Id = 8;

const MOVE: Id = 0;
const TURN_LEFT: Id = 1;
const TURN_RIGHT: Id = 2;
const PICKUP: Id = 3;
const DROP: Id = 4;
const TOGGLE: Id = 5;

const GOAL: Id = 0;
const KEY: Id = 1;
const BALL: Id = 2;
const BOX: Id = 3;
const DOOR: Id = 4;
const LOCKED_DOOR: Id = 5;

/// How far `onLeft`/`onRight` look.
pub const RAY: usize = 3;

/// At most this many frames are recorded (see [`MiniGrid::set_recording`]).
pub const MAX_FRAMES: usize = 20_000;

/// Whether `cell` is the object `obj` (goal, key, ball, box, a door that is not open, a locked door).
#[inline]
fn is_object(obj: Id, cell: Cell) -> bool {
    match obj {
        GOAL => cell.kind == Kind::Goal,
        KEY => cell.kind == Kind::Key,
        BALL => cell.kind == Kind::Ball,
        BOX => cell.kind == Kind::Box,
        DOOR => matches!(cell.kind, Kind::ClosedDoor | Kind::LockedDoor),
        LOCKED_DOOR => cell.kind == Kind::LockedDoor,
        _ => false,
    }
}

/// The MiniGrid domain running one task.
#[derive(Clone, Debug)]
pub struct MiniGrid {
    task: Task,
    w: World,
    /// putNearTwoRoom's target cells (computed at reset).
    targets: Vec<usize>,
    score: f64,
    initial_score: f64,
    steps: u64,
    max_steps: u64,
    stop: Option<Termination>,
    frames: Option<Vec<World>>,
    /// The reward at which a run stops as `goal` (1.0; the synthesizer may set a sub-goal).
    goal: f64,
}

impl MiniGrid {
    /// The domain for `task`, reset to the task's initial state for seed 0.
    pub fn new(task: Task) -> MiniGrid {
        let mut m = MiniGrid {
            task,
            w: World::new(3, 3),
            targets: Vec::with_capacity(8),
            score: 0.0,
            initial_score: 0.0,
            steps: 0,
            max_steps: task.max_steps(),
            stop: None,
            frames: None,
            goal: 1.0,
        };
        m.reset_seed(0);
        m
    }

    pub fn task(&self) -> Task {
        self.task
    }

    /// The task's reward of the current state.
    pub fn score(&self) -> f64 {
        self.score
    }

    /// The fuel budget of this episode.
    pub fn max_steps(&self) -> u64 {
        self.max_steps
    }

    /// The current state (naming the task).
    pub fn world(&self) -> World {
        let mut w = self.w.clone();
        w.task = Some(self.task);
        w
    }

    /// putNearTwoRoom's target cells as `(row, col)`.
    pub fn targets(&self) -> Vec<(usize, usize)> {
        let c = self.w.cols().max(1);
        self.targets.iter().map(|&i| (i / c, i % c)).collect()
    }

    /// Record a snapshot of the initial state and of the state after every skill (up to
    /// [`MAX_FRAMES`]). Takes effect at the next reset; off by default.
    pub fn set_recording(&mut self, on: bool) {
        self.frames = if on { Some(Vec::new()) } else { None };
    }

    /// The recorded frames of the current episode (empty unless recording).
    pub fn frames(&self) -> &[World] {
        self.frames.as_deref().unwrap_or(&[])
    }

    fn record(&mut self) {
        if self.frames.as_ref().is_some_and(|f| f.len() < MAX_FRAMES) {
            let w = self.world();
            if let Some(f) = self.frames.as_mut() {
                f.push(w);
            }
        }
    }

    /// The cell index `k` steps from the agent in direction `dir` (`None` outside the grid).
    #[inline]
    fn cell_towards(&self, dir: Dir, k: usize) -> Option<usize> {
        let cols = self.w.cols();
        let (r, c) = (self.w.agent / cols, self.w.agent % cols);
        let (dr, dc) = dir.delta();
        let k = k as isize;
        let rr = r.checked_add_signed(dr * k)?;
        let cc = c.checked_add_signed(dc * k)?;
        self.w.index(rr, cc)
    }

    #[inline]
    fn cell(&self, i: Option<usize>) -> Cell {
        i.and_then(|i| self.w.cells.get(i).copied())
            .unwrap_or(Cell::WALL)
    }

    #[inline]
    fn front(&self) -> Option<usize> {
        self.cell_towards(self.w.facing, 1)
    }

    /// The first cell that is not empty, up to [`RAY`] cells towards `dir`.
    #[inline]
    fn ray(&self, dir: Dir) -> Cell {
        for k in 1..=RAY {
            let c = self.cell(self.cell_towards(dir, k));
            if c.kind != Kind::Empty {
                return c;
            }
        }
        Cell::EMPTY
    }

    fn compute_score(&self) -> f64 {
        match self.task.reward() {
            Reward::Goal => f64::from(u8::from(self.cell(Some(self.w.agent)).kind == Kind::Goal)),
            Reward::CarryBall => f64::from(u8::from(
                self.w.carrying.is_some_and(|c| c.kind == Kind::Ball),
            )),
            Reward::KeyNearBall => f64::from(u8::from(
                self.targets
                    .iter()
                    .any(|&i| self.cell(Some(i)).kind == Kind::Key),
            )),
        }
    }
}

impl Domain for MiniGrid {
    type State = World;

    fn info(&self) -> &'static DomainInfo {
        &MINIGRID
    }

    fn reset_seed(&mut self, seed: u64) {
        let w = self.task.generate(seed);
        self.reset_state(&w);
    }

    fn reset_state(&mut self, state: &World) {
        self.w.clone_from(state);
        if self.task.reward() == Reward::KeyNearBall {
            tasks::put_near_targets(&self.w, &mut self.targets);
        } else {
            self.targets.clear();
        }
        self.score = self.compute_score();
        self.initial_score = self.score;
        self.steps = 0;
        self.max_steps = state.max_steps.unwrap_or(self.task.max_steps());
        self.stop = None;
        if let Some(f) = self.frames.as_mut() {
            f.clear();
            self.record();
        }
    }

    #[inline]
    fn predicate(&self, pred: Id, args: &[Id]) -> bool {
        let obj = args.first().copied().unwrap_or(Id::MAX);
        let facing = self.w.facing;
        match pred {
            FRONT_IS_CLEAR => matches!(
                self.cell(self.front()).kind,
                Kind::Empty | Kind::Goal | Kind::Key | Kind::ClosedDoor | Kind::OpenDoor
            ),
            LEFT_IS_CLEAR | RIGHT_IS_CLEAR => {
                let d = if pred == LEFT_IS_CLEAR {
                    facing.left()
                } else {
                    facing.right()
                };
                matches!(
                    self.cell(self.cell_towards(d, 1)).kind,
                    Kind::Empty | Kind::Goal | Kind::ClosedDoor | Kind::LockedDoor | Kind::OpenDoor
                )
            }
            FRONT_IS_LAVA => self.cell(self.front()).kind == Kind::Lava,
            PRESENT => {
                if obj == GOAL {
                    self.cell(Some(self.w.agent)).kind == Kind::Goal
                } else {
                    is_object(obj, self.cell(self.front()))
                }
            }
            ON_LEFT => is_object(obj, self.ray(facing.left())),
            ON_RIGHT => is_object(obj, self.ray(facing.right())),
            CARRYING => self.w.carrying.is_some_and(|c| is_object(obj, c)),
            CLEAR_TO_DROP => self.cell(self.front()).kind == Kind::Empty,
            _ => false,
        }
    }

    #[inline]
    fn skill(&mut self, skill: Id, args: &[Id]) -> f64 {
        if self.stop.is_some() || self.steps > self.max_steps {
            return 0.0;
        }
        let obj = args.first().copied().unwrap_or(Id::MAX);
        let front = self.front();
        let ahead = self.cell(front);
        let mut lava = false;
        match skill {
            MOVE => {
                if let (Some(i), true) = (front, ahead.kind.walkable()) {
                    self.w.agent = i;
                    lava = ahead.kind == Kind::Lava;
                }
            }
            TURN_LEFT => self.w.facing = self.w.facing.left(),
            TURN_RIGHT => self.w.facing = self.w.facing.right(),
            PICKUP => {
                if let (Some(i), None, true) = (front, self.w.carrying, is_object(obj, ahead)) {
                    if ahead.kind.is_item() {
                        self.w.carrying = Some(ahead);
                        if let Some(c) = self.w.cells.get_mut(i) {
                            *c = Cell::EMPTY;
                        }
                    }
                }
            }
            DROP => {
                if let (Some(i), Some(item)) = (front, self.w.carrying) {
                    if ahead.kind == Kind::Empty && is_object(obj, item) {
                        if let Some(c) = self.w.cells.get_mut(i) {
                            *c = item;
                        }
                        self.w.carrying = None;
                    }
                }
            }
            TOGGLE => {
                if let (Some(i), true) = (front, is_object(obj, ahead)) {
                    let opens = match ahead.kind {
                        Kind::ClosedDoor => true,
                        Kind::LockedDoor => self
                            .w
                            .carrying
                            .is_some_and(|c| c.kind == Kind::Key && c.colour == ahead.colour),
                        _ => false,
                    };
                    if opens {
                        if let Some(c) = self.w.cells.get_mut(i) {
                            c.kind = Kind::OpenDoor;
                        }
                    }
                }
            }
            _ => return 0.0,
        }
        self.steps += 1;
        let previous = self.score;
        self.score = if lava { -1.0 } else { self.compute_score() };
        if lava {
            self.stop = Some(Termination::Failure);
        } else if self.score >= self.goal {
            self.stop = Some(Termination::Goal);
        }
        if self.frames.is_some() {
            self.record();
        }
        self.score - previous
    }

    #[inline]
    fn status(&self) -> Option<Termination> {
        if self.stop.is_some() {
            self.stop
        } else if self.steps > self.max_steps {
            Some(Termination::Fuel)
        } else {
            None
        }
    }

    #[inline]
    fn end_iteration(&mut self) {
        self.steps = self.steps.saturating_add(1);
    }

    fn steps(&self) -> u64 {
        self.steps
    }

    fn initial_reward(&self) -> f64 {
        self.initial_score
    }

    fn agent_position(&self) -> u64 {
        // The cell only, as for Karel's hero (turning in place is no progress).
        self.w.agent as u64
    }

    fn goal_reward(&self) -> f64 {
        self.goal
    }

    fn set_goal(&mut self, goal: f64) {
        self.goal = goal;
    }
}

#[cfg(test)]
#[path = "tasks_tests.rs"]
mod tasks_tests;
#[cfg(test)]
mod tests;
