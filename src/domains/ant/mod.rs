//! The ant maze domain (paper Sec. 5.3, Fig. 1; the artifact's setting in
//! `regus-other-domains.md` §4): a robot must reach a goal in four mazes of different shapes (U,
//! S, π, W) with one program over range-sensor predicates and `move`/`turnLeft`/`turnRight`.
//!
//! - [`maze`] is the geometry and the artifact's map-based predicates, computed exactly as it
//!   computes them from its hand-made corridor maps (thresholds, probes, line of sight).
//! - [`sim`] is the robot: a disk of the ant's radius (0.75 m) on rapier2d, driven towards its
//!   abstract heading with seeded noise. This stands in for the artifact's MuJoCo ant and its
//!   learned direction primitives (whose weights the artifact does not ship).
//! - [`quadruped`] is the other body (`--body quadruped`, a world's `body quadruped`): MuJoCo's
//!   Ant on rapier3d walking on four gait controllers, one per world direction; `move()` is five
//!   physics steps of 0.03 s of its gait (the artifact's frame skip and timestep: 0.15 s, 0.11 to
//!   0.19 m). The predicates read the same map at the torso's position; a robot that falls over
//!   ends its run as a failure (`bench/ant.md`). `--fuel` may change the 800 moves, a named
//!   deviation.
//! - `move()` is one control step (planar: 0.05 s, 0.1 m at nominal speed; the calibration is in [`sim`]
//!   and `bench/ant.md`) and costs one unit of fuel; the fuel is 800 moves. `turnLeft()` and
//!   `turnRight()` only change the abstract heading (`+x → +y → -x → -y`), cost nothing and do not
//!   step the simulation, as in the artifact. Since only a move changes where the robot is, a run
//!   that goes 10 000 turns and loop iterations without a move can never end: it stops (`limit`),
//!   a guard the artifact does not have.
//! - `present(goal)` holds once, after a move, the robot is within 0.5 m of the goal or has the
//!   goal in sight within 4 m (the artifact's success). Reaching it earns reward 1 and ends the
//!   run (`goal`). Before the first move it is false: the artifact's distance is unknown then.
//! - `frontIsClear()` uses the front threshold 1.2 (the artifact's evaluation setting) except in
//!   the synthesizer's search, which uses 1.5 (its search setting; [`synth`]).

mod env;
pub mod maze;
pub mod quadruped;
pub mod render;
pub mod sim;
pub mod synth;
pub mod task;
pub mod tasks;
pub mod world;

pub use maze::Heading;
pub use task::Task;
pub use world::{resolve_task, World, WorldError, WorldErrorKind, WorldSpans};

use crate::domain::{Domain, DomainInfo, Id, Termination};
use maze::{Maze, Percept, Sensing, GOAL_REACH, GOAL_SIGHT};
use quadruped::{Gait, Quadruped};
use sim::{Robot, Scene};
use std::sync::Arc;

/// Which robot walks the maze: the planar disk ([`sim`], the default) or the legged ant
/// ([`quadruped`]). The predicates read the same map at the torso's position either way.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BodyKind {
    #[default]
    Planar,
    Quadruped,
}

impl BodyKind {
    pub const ALL: [BodyKind; 2] = [BodyKind::Planar, BodyKind::Quadruped];
    pub const NAMES: [&'static str; 2] = ["planar", "quadruped"];

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn from_name(s: &str) -> Option<BodyKind> {
        BodyKind::ALL.into_iter().find(|b| b.name() == s)
    }
}

/// The robot of an episode. The planar robot stays inline (a reset of the default body allocates
/// nothing); the quadruped's rapier3d world is boxed.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
enum Body {
    Planar(Robot),
    Quadruped(Box<Quadruped>),
}

impl Body {
    fn position(&self) -> (f64, f64) {
        match self {
            Body::Planar(r) => (r.x, r.y),
            Body::Quadruped(q) => q.position(),
        }
    }
}

/// The ant domain's declarations; host ids are positions in these lists.
pub static ANT: DomainInfo = DomainInfo {
    name: "ant",
    module: include_str!("../../../stdlib/ant.regus"),
    predicates: &["frontIsClear", "leftIsClear", "rightIsClear", "present"],
    skills: &["move", "turnLeft", "turnRight"],
    objects: &["goal"],
    tasks: &["antU", "antS", "antPi", "antW"],
    aliases: &[
        ("front_is_clear", "frontIsClear()"),
        ("left_is_clear", "leftIsClear()"),
        ("right_is_clear", "rightIsClear()"),
        ("present_goal", "present(goal)"),
        ("turn_left", "turnLeft()"),
        ("turn_right", "turnRight()"),
    ],
    inverse_skills: &[("turnLeft", "turnRight"), ("turnRight", "turnLeft")],
    establishes: &[],
};

const FRONT_IS_CLEAR: Id = 0;
const LEFT_IS_CLEAR: Id = 1;
const RIGHT_IS_CLEAR: Id = 2;
const PRESENT: Id = 3;
const MOVE: Id = 0;
const TURN_LEFT: Id = 1;
const TURN_RIGHT: Id = 2;

/// The artifact's front threshold in its search.
pub const FRONT_SEARCH: f64 = 1.5;
/// The artifact's front threshold in its evaluation.
pub const FRONT_EVAL: f64 = 1.2;
/// Turns and loop iterations without a move after which a run stops (`limit`).
pub const STALL: u64 = 10_000;
/// At most this many frames are recorded.
const MAX_FRAMES: usize = 200_000;

/// One recorded state: after a move or a turn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub x: f64,
    pub y: f64,
    pub heading: Heading,
    pub moves: u64,
    pub reached: bool,
    /// The quadruped's legs (`None` for the planar robot).
    pub posture: Option<quadruped::Posture>,
}

/// An ant maze episode.
#[derive(Clone, Debug)]
pub struct Ant {
    task: Task,
    maze: Arc<Maze>,
    scene: Arc<Scene>,
    body: Body,
    /// The body the command line asked for; else the world's, else the planar robot.
    forced_body: Option<BodyKind>,
    /// The fuel the command line asked for; else the world's, else 800.
    forced_fuel: Option<u64>,
    heading: Heading,
    goal: (f64, f64),
    sensing: Sensing,
    /// The front threshold of runs whose world sets none.
    base_front: f64,
    fuel: u64,
    moves: u64,
    reached: bool,
    /// Turns and loop iterations since the last move.
    idle: u64,
    percept: Percept,
    frames: Option<Vec<Frame>>,
    /// The initial state of the episode (for pictures).
    start: (f64, f64),
    /// The episode's motion seed and noise factor.
    noise_seed: u64,
    noise: f64,
}

impl Ant {
    /// An episode of `task` with the evaluation front threshold (seed 0).
    pub fn new(task: Task) -> Ant {
        let w = task.generate(0);
        let maze = Arc::new(w.maze.clone());
        let scene = Arc::new(Scene::new(&w.maze.walls));
        let mut a = Ant {
            task,
            maze,
            scene,
            body: Body::Planar(Robot::new(w.start.0, w.start.1, 0, 0.0)),
            forced_body: None,
            forced_fuel: None,
            heading: w.heading,
            goal: w.goal,
            sensing: Sensing {
                front: FRONT_EVAL,
                side: w.side,
                probe: w.probe,
                goal_reach: GOAL_REACH,
                goal_sight: GOAL_SIGHT,
            },
            base_front: FRONT_EVAL,
            fuel: tasks::FUEL,
            moves: 0,
            reached: false,
            idle: 0,
            percept: Percept::default(),
            frames: None,
            start: w.start,
            noise_seed: 0,
            noise: 0.0,
        };
        a.reset_state(&w);
        a
    }

    /// The same with another front threshold (the artifact's search uses [`FRONT_SEARCH`]).
    pub fn with_front(mut self, front: f64) -> Ant {
        self.base_front = front;
        self.sensing.front = front;
        self.observe();
        self
    }

    /// The same with `body` whatever the worlds name (the command line's `--body`).
    pub fn with_body(mut self, body: BodyKind) -> Ant {
        self.set_body(body);
        self
    }

    /// Walk with `body` whatever the worlds name; the current episode starts again with it.
    pub fn set_body(&mut self, body: BodyKind) {
        self.forced_body = Some(body);
        self.rebuild_body(body, self.start, self.noise_seed, self.noise);
        self.restart();
    }

    /// Moves per episode whatever the worlds say (the command line's `--fuel`, a deviation from
    /// the artifact's 800 for bodies slower than the planar robot); the current episode starts
    /// again.
    pub fn set_fuel(&mut self, fuel: u64) {
        self.forced_fuel = Some(fuel);
        self.fuel = fuel;
        let kind = self.body_kind();
        self.rebuild_body(kind, self.start, self.noise_seed, self.noise);
        self.restart();
    }

    /// Back to the episode's start (the body already rebuilt there).
    fn restart(&mut self) {
        self.moves = 0;
        self.reached = false;
        self.idle = 0;
        self.observe();
        if let Some(f) = self.frames.as_mut() {
            f.clear();
            self.record();
        }
    }

    /// The body of the current episode.
    pub fn body_kind(&self) -> BodyKind {
        match self.body {
            Body::Planar(_) => BodyKind::Planar,
            Body::Quadruped(_) => BodyKind::Quadruped,
        }
    }

    /// The quadruped, when it walks this episode.
    pub fn quadruped(&self) -> Option<&Quadruped> {
        match &self.body {
            Body::Quadruped(q) => Some(q),
            Body::Planar(_) => None,
        }
    }

    fn rebuild_body(&mut self, kind: BodyKind, at: (f64, f64), seed: u64, noise: f64) {
        self.body = match kind {
            BodyKind::Planar => Body::Planar(Robot::new(at.0, at.1, seed, noise)),
            BodyKind::Quadruped => Body::Quadruped(Box::new(Quadruped::new(
                at.0,
                at.1,
                &self.maze.walls,
                seed,
                noise,
                Gait::DEFAULT,
            ))),
        };
    }

    pub fn task(&self) -> Task {
        self.task
    }
    pub fn maze(&self) -> &Maze {
        &self.maze
    }
    pub fn position(&self) -> (f64, f64) {
        self.body.position()
    }
    pub fn heading(&self) -> Heading {
        self.heading
    }
    pub fn goal(&self) -> (f64, f64) {
        self.goal
    }
    pub fn start(&self) -> (f64, f64) {
        self.start
    }
    pub fn sensing(&self) -> &Sensing {
        &self.sensing
    }
    pub fn reached(&self) -> bool {
        self.reached
    }
    pub fn percept(&self) -> Percept {
        self.percept
    }

    pub fn set_recording(&mut self, on: bool) {
        self.frames = if on { Some(Vec::new()) } else { None };
        if on {
            self.record();
        }
    }

    /// The recorded frames of the current episode (empty unless recording).
    pub fn frames(&self) -> &[Frame] {
        self.frames.as_deref().unwrap_or(&[])
    }

    pub fn frame(&self) -> Frame {
        let (x, y) = self.position();
        Frame {
            x,
            y,
            heading: self.heading,
            moves: self.moves,
            reached: self.reached,
            posture: match &self.body {
                Body::Quadruped(q) => Some(q.posture()),
                Body::Planar(_) => None,
            },
        }
    }

    fn record(&mut self) {
        let f = self.frame();
        if let Some(frames) = self.frames.as_mut() {
            if frames.len() < MAX_FRAMES {
                frames.push(f);
            }
        }
    }

    fn observe(&mut self) {
        let (x, y) = self.position();
        self.percept = self.maze.percept(x, y, self.heading, &self.sensing);
    }
}

impl Domain for Ant {
    type State = World;

    fn info(&self) -> &'static DomainInfo {
        &ANT
    }

    fn reset_seed(&mut self, seed: u64) {
        let w = self.task.generate(seed);
        self.reset_state(&w);
    }

    fn reset_state(&mut self, w: &World) {
        if *self.maze != w.maze {
            self.maze = Arc::new(w.maze.clone());
        }
        if self.scene.walls() != w.maze.walls.as_slice() {
            self.scene = Arc::new(Scene::new(&w.maze.walls));
        }
        let kind = self.forced_body.or(w.body).unwrap_or_default();
        self.noise_seed = w.seed;
        self.noise = w.noise;
        self.rebuild_body(kind, w.start, w.seed, w.noise);
        self.start = w.start;
        self.heading = w.heading;
        self.goal = w.goal;
        self.sensing.front = w.front.unwrap_or(self.base_front);
        self.sensing.side = w.side;
        self.sensing.probe = w.probe;
        self.fuel = self.forced_fuel.or(w.fuel).unwrap_or(tasks::FUEL);
        self.restart();
    }

    #[inline]
    fn predicate(&self, pred: Id, _args: &[Id]) -> bool {
        match pred {
            FRONT_IS_CLEAR => self.percept.front,
            LEFT_IS_CLEAR => self.percept.left,
            RIGHT_IS_CLEAR => self.percept.right,
            PRESENT => self.reached,
            _ => false,
        }
    }

    fn skill(&mut self, skill: Id, _args: &[Id]) -> f64 {
        if self.status().is_some() {
            return 0.0;
        }
        let mut reward = 0.0;
        match skill {
            MOVE => {
                self.moves += 1;
                self.idle = 0;
                match &mut self.body {
                    Body::Planar(r) => {
                        r.step(self.heading, &self.scene);
                    }
                    Body::Quadruped(q) => q.step(self.heading),
                }
                if self
                    .maze
                    .goal_present(self.position(), self.goal, &self.sensing)
                {
                    self.reached = true;
                    reward = 1.0;
                }
            }
            TURN_LEFT => {
                self.idle += 1;
                self.heading = self.heading.left();
            }
            TURN_RIGHT => {
                self.idle += 1;
                self.heading = self.heading.right();
            }
            _ => {}
        }
        self.observe();
        if self.frames.is_some() {
            self.record();
        }
        reward
    }

    fn status(&self) -> Option<Termination> {
        if self.reached {
            Some(Termination::Goal)
        } else if self.quadruped().is_some_and(|q| q.flipped()) {
            Some(Termination::Failure)
        } else if self.moves >= self.fuel {
            Some(Termination::Fuel)
        } else if self.idle >= STALL {
            Some(Termination::Limit)
        } else {
            None
        }
    }

    fn end_iteration(&mut self) {
        self.idle += 1;
    }

    fn steps(&self) -> u64 {
        self.moves
    }

    /// The robot's centre to the centimetre: unchanged when a move was blocked.
    fn agent_position(&self) -> u64 {
        let q = |v: f64| ((v * 100.0).round() as i64 as u64) & 0xffff_ffff;
        let (x, y) = self.position();
        (q(x) << 32) | q(y)
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
