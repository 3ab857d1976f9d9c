//! The Karel domain (PLDI 2024 ReGuS paper, Sec. 5.1), with the semantics of `spec/karel.md`: a grid of
//! walls and markers, one hero, eight tasks with their scores and the artifact's fuel rules.
//!
//! [`Karel`] implements [`Domain`] over a flat, padded grid (one ring of wall around the world, so a
//! neighbour index is always in range) and keeps each task's score incrementally, so a skill costs a few
//! nanoseconds.

mod env;
pub mod leaps;
pub mod render;
pub mod synth;
pub mod task;
pub mod tasks;
pub mod world;

pub use task::Task;
pub use world::{resolve_task, Dir, World, WorldError, WorldErrorKind, WorldSpans};

use crate::domain::{Domain, DomainInfo, Id, Termination};
use tasks::{Change, Scorer};

/// The Karel domain's declarations; host ids are positions in these lists.
pub static KAREL: DomainInfo = DomainInfo {
    name: "karel",
    module: include_str!("../../../stdlib/karel.regus"),
    predicates: &["frontIsClear", "leftIsClear", "rightIsClear", "present"],
    skills: &["move", "turnLeft", "turnRight", "pickUp", "put"],
    objects: &["marker"],
    tasks: &[
        "stairClimber",
        "fourCorners",
        "topOff",
        "maze",
        "cleanHouse",
        "harvester",
        "seeder",
        "doorKey",
    ],
    aliases: &[
        ("pickMarker", "pickUp(marker)"),
        ("pick_marker", "pickUp(marker)"),
        ("putMarker", "put(marker)"),
        ("put_marker", "put(marker)"),
        ("markersPresent", "present(marker)"),
        ("markers_present", "present(marker)"),
        ("noMarkersPresent", "not present(marker)"),
        ("front_is_clear", "frontIsClear()"),
        ("left_is_clear", "leftIsClear()"),
        ("right_is_clear", "rightIsClear()"),
        ("turn_left", "turnLeft()"),
        ("turn_right", "turnRight()"),
    ],
    inverse_skills: &[("turnLeft", "turnRight"), ("pickUp", "put")],
    establishes: &[("put", "present")],
};

const FRONT_IS_CLEAR: Id = 0;
const LEFT_IS_CLEAR: Id = 1;
const RIGHT_IS_CLEAR: Id = 2;
const PRESENT: Id = 3;

const MOVE: Id = 0;
const TURN_LEFT: Id = 1;
const TURN_RIGHT: Id = 2;
const PICK_UP: Id = 3;
const PUT: Id = 4;

/// At most this many frames are recorded (see [`Karel::set_recording`]).
pub const MAX_FRAMES: usize = 20_000;

/// The grid as the domain runs it: row-major with a ring of wall around the world (`stride = cols + 2`),
/// the hero as a cell index and a facing (0 north, 1 east, 2 south, 3 west), and marker counters.
#[derive(Clone, Debug, Default)]
pub(crate) struct Board {
    pub(crate) rows: usize,
    pub(crate) cols: usize,
    pub(crate) stride: usize,
    /// Shared between the copies of a run (the synthesizer's checkpoints): only doorKey's
    /// door changes it, copying it then.
    pub(crate) walls: std::sync::Arc<Vec<bool>>,
    pub(crate) markers: Vec<u32>,
    pub(crate) hero: usize,
    pub(crate) dir: usize,
    /// Index offsets of the four facings (wrapping arithmetic).
    pub(crate) delta: [usize; 4],
    /// Cells holding at least one marker.
    pub(crate) marked: u32,
    /// Cells holding exactly one marker.
    pub(crate) ones: u32,
    /// Cells holding two or more markers.
    pub(crate) multi: u32,
    /// Cells that are not wall.
    pub(crate) free: u32,
}

impl Board {
    /// Fill from `w`, reusing the buffers. Markers on wall cells are dropped (a wall holds none).
    fn load(&mut self, w: &World) {
        let (rows, cols) = (w.rows(), w.cols());
        self.rows = rows;
        self.cols = cols;
        self.stride = cols + 2;
        let n = (rows + 2) * self.stride;
        // Reused when no copy shares it, else replaced (a copy keeps the old walls).
        match std::sync::Arc::get_mut(&mut self.walls) {
            Some(walls) => {
                walls.clear();
                walls.resize(n, true);
            }
            None => self.walls = std::sync::Arc::new(vec![true; n]),
        }
        self.markers.clear();
        self.markers.resize(n, 0);
        self.marked = 0;
        self.ones = 0;
        self.multi = 0;
        self.free = 0;
        for (r, c) in w.cells() {
            let i = self.idx(r, c);
            if w.is_wall(r, c) {
                continue;
            }
            if let Some(x) = std::sync::Arc::make_mut(&mut self.walls).get_mut(i) {
                *x = false;
            }
            self.free += 1;
            self.set_count(i, w.markers(r, c));
        }
        let (hr, hc, facing) = w.hero();
        self.hero = self.idx(hr, hc);
        self.dir = facing.index();
        let s = self.stride;
        self.delta = [s.wrapping_neg(), 1, s, usize::MAX];
    }

    #[inline]
    pub(crate) fn idx(&self, row: usize, col: usize) -> usize {
        (row + 1) * self.stride + col + 1
    }

    /// `(row, col)` of a board index inside the world (the ring maps to wrapped values).
    pub(crate) fn coords(&self, i: usize) -> (usize, usize) {
        let s = self.stride.max(1);
        ((i / s).wrapping_sub(1), (i % s).wrapping_sub(1))
    }

    #[inline]
    pub(crate) fn wall(&self, i: usize) -> bool {
        self.walls.get(i).copied().unwrap_or(true)
    }

    #[inline]
    pub(crate) fn count(&self, i: usize) -> u32 {
        self.markers.get(i).copied().unwrap_or(0)
    }

    /// Set a count, keeping the counters.
    #[inline]
    fn set_count(&mut self, i: usize, after: u32) {
        let Some(m) = self.markers.get_mut(i) else {
            return;
        };
        let before = *m;
        *m = after;
        self.marked = self.marked + u32::from(after > 0) - u32::from(before > 0);
        self.ones = self.ones + u32::from(after == 1) - u32::from(before == 1);
        self.multi = self.multi + u32::from(after >= 2) - u32::from(before >= 2);
    }

    #[inline]
    fn neighbour(&self, turn: usize) -> usize {
        let d = self.delta.get((self.dir + turn) & 3).copied().unwrap_or(0);
        self.hero.wrapping_add(d)
    }

    /// Make a wall cell free (doorKey's door).
    pub(crate) fn open(&mut self, i: usize) {
        if self.wall(i) {
            if let Some(w) = std::sync::Arc::make_mut(&mut self.walls).get_mut(i) {
                *w = false;
                self.free += 1;
            }
        }
    }

    /// Cap every cell's count at `cap`.
    pub(crate) fn cap_markers(&mut self, cap: u32) {
        for i in 0..self.markers.len() {
            if self.count(i) > cap {
                self.set_count(i, cap);
            }
        }
    }

    fn to_world(&self, task: Option<Task>, max_steps: Option<u64>) -> World {
        let mut w = World::new(self.rows, self.cols);
        for r in 0..self.rows {
            for c in 0..self.cols {
                let i = self.idx(r, c);
                w.set_wall(r, c, self.wall(i));
                w.set_markers(r, c, self.count(i));
            }
        }
        let (hr, hc) = self.coords(self.hero);
        w.set_hero(hr, hc, Dir::from_index(self.dir));
        w.task = task;
        w.max_steps = max_steps;
        w
    }
}

/// The Karel domain running one task.
#[derive(Clone, Debug)]
pub struct Karel {
    task: Task,
    board: Board,
    scorer: Scorer,
    score: f64,
    initial_score: f64,
    steps: u64,
    max_steps: u64,
    stop: Option<Termination>,
    /// The `max_steps` line of the initial world, kept for snapshots.
    world_max_steps: Option<u64>,
    frames: Option<Vec<World>>,
    /// The reward at which a run stops as `goal` (1.0; the synthesizer may set a sub-goal).
    goal: f64,
    /// The side of the seeded worlds (`--size`; `None`: the task's default).
    side: Option<usize>,
}

impl Karel {
    /// The domain for `task`, reset to the task's initial state for seed 0.
    pub fn new(task: Task) -> Karel {
        let mut k = Karel {
            task,
            board: Board::default(),
            scorer: Scorer::Maze { goal: None },
            score: 0.0,
            initial_score: 0.0,
            steps: 0,
            max_steps: task.max_steps(),
            stop: None,
            world_max_steps: None,
            frames: None,
            goal: 1.0,
            side: None,
        };
        k.reset_seed(0);
        k
    }

    /// The domain for `task` drawing its seeded worlds at side `side` (border included; the fuel
    /// scaled to the area, [`Task::max_steps_at`]), reset to seed 0.
    pub fn with_side(task: Task, side: usize) -> Result<Karel, tasks::SideError> {
        task.check_side(side)?;
        let mut k = Karel::new(task);
        k.side = Some(side);
        k.reset_seed(0);
        Ok(k)
    }

    /// Draw the seeded worlds at `side` from the next reset on (`None`: the default; a side the
    /// task cannot draw is clamped, [`Task::generate_at`]).
    pub(crate) fn set_side(&mut self, side: Option<usize>) {
        self.side = side;
    }

    /// The side of the seeded worlds, if set (`--size`).
    pub fn side(&self) -> Option<usize> {
        self.side
    }

    pub fn task(&self) -> Task {
        self.task
    }

    /// The task's score of the current state (the reward a run reports when it stops here).
    pub fn score(&self) -> f64 {
        self.score
    }

    /// The fuel budget of this episode (the task's, or the world's `max_steps`).
    pub fn max_steps(&self) -> u64 {
        self.max_steps
    }

    /// A snapshot of the current state as a world (naming the task, and the initial world's
    /// `max_steps` if it had one).
    pub fn world(&self) -> World {
        self.board.to_world(Some(self.task), self.world_max_steps)
    }

    /// `(row, col, facing)` of the hero.
    pub fn hero(&self) -> (usize, usize, Dir) {
        let (r, c) = self.board.coords(self.board.hero);
        (r, c, Dir::from_index(self.board.dir))
    }

    /// The marker count of a cell (0 outside the world).
    pub fn markers(&self, row: usize, col: usize) -> u32 {
        if row < self.board.rows && col < self.board.cols {
            self.board.count(self.board.idx(row, col))
        } else {
            0
        }
    }

    /// Whether a cell is wall (everything outside the world is).
    pub fn is_wall(&self, row: usize, col: usize) -> bool {
        row >= self.board.rows
            || col >= self.board.cols
            || self.board.wall(self.board.idx(row, col))
    }

    /// Record a snapshot of the initial state and of the state after every skill (up to
    /// [`MAX_FRAMES`]), for [`render::svg`]. Takes effect at the next reset; off by default.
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
}

impl Domain for Karel {
    type State = World;

    fn info(&self) -> &'static DomainInfo {
        &KAREL
    }

    fn reset_seed(&mut self, seed: u64) {
        let w = self.task.generate_at(seed, self.side);
        self.reset_state(&w);
    }

    fn reset_state(&mut self, state: &World) {
        self.board.load(state);
        self.scorer = Scorer::new(self.task, &self.board);
        self.score = self.scorer.score(&self.board);
        self.initial_score = self.score;
        self.steps = 0;
        self.world_max_steps = state.max_steps;
        self.max_steps = state.max_steps.unwrap_or(self.task.max_steps());
        self.stop = None;
        if let Some(f) = self.frames.as_mut() {
            f.clear();
            self.record();
        }
    }

    #[inline]
    fn predicate(&self, pred: Id, _args: &[Id]) -> bool {
        let b = &self.board;
        match pred {
            FRONT_IS_CLEAR => !b.wall(b.neighbour(0)),
            LEFT_IS_CLEAR => !b.wall(b.neighbour(3)),
            RIGHT_IS_CLEAR => !b.wall(b.neighbour(1)),
            PRESENT => b.count(b.hero) > 0,
            _ => false,
        }
    }

    /// The four predicates once each (none takes arguments): one bit per predicate id, then one
    /// per instance.
    #[inline]
    fn predicate_bits(&self, instances: &[(Id, crate::ir::Args)]) -> u64 {
        let values = [FRONT_IS_CLEAR, LEFT_IS_CLEAR, RIGHT_IS_CLEAR, PRESENT]
            .into_iter()
            .fold(0u64, |v, p| v | u64::from(self.predicate(p, &[])) << p);
        let mut bits = 0u64;
        let instances = instances.get(..64).unwrap_or(instances);
        for (i, (pred, _)) in instances.iter().enumerate() {
            bits |= (values >> pred.min(&63) & 1) << i;
        }
        bits
    }

    #[inline]
    fn skill(&mut self, skill: Id, _args: &[Id]) -> f64 {
        if self.stop.is_some() || self.steps > self.max_steps {
            return 0.0;
        }
        let b = &mut self.board;
        let change = match skill {
            MOVE => {
                let next = b.neighbour(0);
                if b.wall(next) {
                    Change::Nothing
                } else {
                    b.hero = next;
                    Change::Moved
                }
            }
            TURN_LEFT => {
                b.dir = (b.dir + 3) & 3;
                Change::Nothing
            }
            TURN_RIGHT => {
                b.dir = (b.dir + 1) & 3;
                Change::Nothing
            }
            PICK_UP => {
                let cell = b.hero;
                let before = b.count(cell);
                if before == 0 {
                    Change::Nothing
                } else {
                    b.set_count(cell, before - 1);
                    Change::Markers {
                        cell,
                        before,
                        after: before - 1,
                    }
                }
            }
            PUT => {
                let cell = b.hero;
                let before = b.count(cell);
                let after = before.saturating_add(1);
                b.set_count(cell, after);
                Change::Markers {
                    cell,
                    before,
                    after,
                }
            }
            _ => return 0.0,
        };
        self.steps += 1;
        let previous = self.score;
        match change {
            Change::Nothing => {}
            Change::Moved => {
                if self.scorer.reads_hero() {
                    self.score = self.scorer.score(b);
                }
            }
            Change::Markers { .. } => {
                self.scorer.update(b, change);
                self.score = self.scorer.score(b);
            }
        }
        if self.task == Task::Seeder && b.multi > 0 {
            self.steps = self.max_steps.saturating_add(1);
            self.stop = Some(Termination::Fuel);
        } else if self.score >= self.goal {
            self.stop = Some(Termination::Goal);
        } else if self.score <= -1.0 {
            self.stop = Some(Termination::Failure);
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
        self.board.hero as u64
    }

    fn goal_reward(&self) -> f64 {
        self.goal
    }

    fn set_goal(&mut self, goal: f64) {
        self.goal = goal;
    }
}

#[cfg(test)]
mod tests;
