//! The highway domain (paper Sec. 5.3; the artifact's setting in `regus-other-domains.md` §2): the
//! ego car on a multilane highway among stochastic IDM/MOBIL traffic, with time-to-collision
//! predicates and highway-env's meta-actions as skills.
//!
//! - [`sim`] is the simulator, a port of highway-env's `highway-fast-v0` (kinematic bicycles, the
//!   `MDPVehicle` ego, `IDMVehicle` traffic, rectangle collisions, the TTC grid).
//! - A skill is one meta-action (1 s, five 0.2 s frames). Its reward is the artifact's
//!   `custom_reward`: 1 when the ego's target lane is the rightmost and its forward speed maps above
//!   0.9 of [20, 30] m/s, else 0. A crash ends the run (`failure`) with an episode reward of −1.
//! - The fuel is 30 skills (`fuel`); loop iterations cost nothing. Since only a skill changes the
//!   state, a loop that runs 10 000 iterations without one can never end: the run stops (`limit`),
//!   where the artifact breaks out of its `WHILE(all_true)`.
//! - Success (`eval`'s success rate) is an episode that drives its whole fuel without a crash.
//!
//! The artifact starts each episode's reward sum at highway-env's own reward for one IDLE step
//! taken before the episode (about 0.8); regusc starts it at 0 (a named deviation).

mod env;
pub mod render;
pub mod sim;
pub mod synth;
pub mod task;
pub mod tasks;
pub mod world;

pub use task::Task;
pub use world::{resolve_task, World, WorldError, WorldErrorKind, WorldSpans};

use crate::domain::{Domain, DomainInfo, Id, Termination};
use sim::{Meta, Road, Scene, Vehicle, V2};

/// The highway domain's declarations; host ids are positions in these lists.
pub static HIGHWAY: DomainInfo = DomainInfo {
    name: "highway",
    module: include_str!("../../../stdlib/highway.regus"),
    predicates: &["frontIsClear", "leftIsClear", "rightIsClear"],
    skills: &["laneLeft", "idle", "laneRight", "faster", "slower"],
    objects: &[],
    tasks: &["highway", "highwaySparse"],
    aliases: &[
        ("front_is_clear", "frontIsClear()"),
        ("left_is_clear", "leftIsClear()"),
        ("right_is_clear", "rightIsClear()"),
        ("front_is_clear_3", "frontIsClear()"),
        ("left_is_clear_3", "leftIsClear()"),
        ("right_is_clear_3", "rightIsClear()"),
        ("lane_left", "laneLeft()"),
        ("lane_right", "laneRight()"),
        ("LANE_LEFT", "laneLeft()"),
        ("LANE_RIGHT", "laneRight()"),
        ("IDLE", "idle()"),
        ("FASTER", "faster()"),
        ("SLOWER", "slower()"),
        ("all_true", "true"),
    ],
    inverse_skills: &[],
    establishes: &[],
};

const FRONT_IS_CLEAR: Id = 0;
const LEFT_IS_CLEAR: Id = 1;
const RIGHT_IS_CLEAR: Id = 2;

/// The artifact's predicate horizon: 3 one-second bins of the TTC grid.
pub const TTC_BINS: usize = 3;
/// Loop iterations without a skill after which a run stops (`limit`).
pub const STALL_ITERATIONS: u64 = 10_000;
/// At most this many vehicle poses are recorded in all (frames × vehicles; a frame is 0.2 s): a
/// world of 1000 vehicles and a large fuel must not fill the memory.
const MAX_POSES: usize = 2_000_000;

/// One recorded frame: every vehicle's pose, the ego first.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub lanes: usize,
    /// `(x, y, heading, crashed)` per vehicle.
    pub vehicles: Vec<(f64, f64, f64, bool)>,
    /// The ego's speed and target lane, and the episode's reward so far.
    pub speed: f64,
    pub target_lane: usize,
    pub reward: f64,
    pub skills: u64,
}

/// A highway episode.
#[derive(Clone, Debug)]
pub struct Highway {
    task: Task,
    scene: Scene,
    fuel: u64,
    /// The synthesizer's horizon (`Domain::set_horizon`), kept across resets.
    horizon: Option<u64>,
    skills: u64,
    reward: f64,
    crashed: bool,
    /// Loop iterations since the last skill.
    idle_iterations: u64,
    bins: usize,
    /// The predicates' values in the current state (computed after each step).
    clear: [bool; 3],
    frames: Option<Vec<Frame>>,
}

impl Highway {
    pub fn new(task: Task) -> Highway {
        let mut h = Highway {
            task,
            scene: Scene::new(
                Road {
                    lanes: tasks::LANES,
                },
                Vec::new(),
            ),
            fuel: tasks::FUEL,
            horizon: None,
            skills: 0,
            reward: 0.0,
            crashed: false,
            idle_iterations: 0,
            bins: TTC_BINS,
            clear: [false; 3],
            frames: None,
        };
        h.reset_seed(0);
        h
    }

    /// The predicates' horizon in one-second TTC bins (the paper's ablation, Sec. 5.4: 2, 3, 4).
    pub fn with_ttc_bins(mut self, bins: usize) -> Highway {
        // highway-env's grid has horizon 10 one-second bins.
        self.bins = bins.min(10);
        self.observe();
        self
    }

    pub fn task(&self) -> Task {
        self.task
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Whether the ego has crashed.
    pub fn crashed(&self) -> bool {
        self.crashed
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

    /// The current state as a frame.
    pub fn frame(&self) -> Frame {
        let ego = self.scene.ego();
        Frame {
            lanes: self.scene.road.lanes,
            vehicles: self
                .scene
                .vehicles
                .iter()
                .map(|v| (v.position.x, v.position.y, v.heading, v.crashed))
                .collect(),
            speed: ego.speed,
            target_lane: ego.target_lane,
            reward: self.reward,
            skills: self.skills,
        }
    }

    fn record(&mut self) {
        let per_frame = self.scene.vehicles.len().max(1);
        if self
            .frames
            .as_ref()
            .is_some_and(|f| (f.len() + 1) * per_frame <= MAX_POSES)
        {
            let f = self.frame();
            if let Some(frames) = self.frames.as_mut() {
                frames.push(f);
            }
        }
    }

    fn observe(&mut self) {
        for (k, c) in self.clear.iter_mut().enumerate() {
            *c = self.scene.clear(k, self.bins);
        }
    }

    /// The artifact's `custom_reward` for the current state.
    fn step_reward(&self) -> f64 {
        let ego = self.scene.ego();
        let lanes = self.scene.road.lanes;
        let lane = ego.target_lane as f64 / (lanes.max(2) - 1) as f64;
        let forward = ego.speed * ego.heading.cos();
        let scaled = (forward - 20.0) / (30.0 - 20.0);
        if lane == 1.0 && scaled > 0.9 {
            1.0
        } else {
            0.0
        }
    }
}

/// The scene a world describes.
fn scene_of(w: &World) -> Scene {
    let road = Road { lanes: w.lanes };
    let at = |lane: usize, x: f64| V2::new(x, road.lane_y(lane));
    let mut vehicles = Vec::with_capacity(1 + w.others.len());
    vehicles.push(Vehicle::ego(&road, at(w.ego.lane, w.ego.x), w.ego.speed));
    for o in &w.others {
        vehicles.push(Vehicle::idm(
            &road,
            at(o.lane, o.x),
            o.speed,
            o.delta.unwrap_or(sim::DELTA),
        ));
    }
    Scene::new(road, vehicles)
}

impl Domain for Highway {
    type State = World;

    fn info(&self) -> &'static DomainInfo {
        &HIGHWAY
    }

    fn reset_seed(&mut self, seed: u64) {
        let w = self.task.generate(seed);
        self.reset_state(&w);
    }

    fn reset_state(&mut self, state: &World) {
        self.scene = scene_of(state);
        self.fuel = state.fuel.unwrap_or(tasks::FUEL);
        self.skills = 0;
        self.reward = 0.0;
        self.crashed = false;
        self.idle_iterations = 0;
        self.observe();
        if let Some(f) = self.frames.as_mut() {
            f.clear();
            self.record();
        }
    }

    #[inline]
    fn predicate(&self, pred: Id, _args: &[Id]) -> bool {
        match pred {
            FRONT_IS_CLEAR => self.clear[1],
            LEFT_IS_CLEAR => self.clear[0],
            RIGHT_IS_CLEAR => self.clear[2],
            _ => false,
        }
    }

    fn skill(&mut self, skill: Id, _args: &[Id]) -> f64 {
        if self.status().is_some() {
            return 0.0;
        }
        let meta = match skill {
            0 => Meta::LaneLeft,
            2 => Meta::LaneRight,
            3 => Meta::Faster,
            4 => Meta::Slower,
            _ => Meta::Idle,
        };
        self.skills += 1;
        self.idle_iterations = 0;
        self.scene.act_meta(meta);
        for _ in 0..sim::FRAMES {
            self.scene.frame();
            if self.frames.is_some() {
                self.record();
            }
        }
        self.observe();
        if self.scene.ego().crashed {
            self.crashed = true;
            let r = -1.0 - self.reward;
            self.reward = -1.0;
            if let Some(last) = self.frames.as_mut().and_then(|f| f.last_mut()) {
                last.reward = -1.0;
            }
            return r;
        }
        let r = self.step_reward();
        self.reward += r;
        if let Some(last) = self.frames.as_mut().and_then(|f| f.last_mut()) {
            last.reward = self.reward;
            last.skills = self.skills;
        }
        r
    }

    fn status(&self) -> Option<Termination> {
        if self.crashed {
            Some(Termination::Failure)
        } else if self.skills >= self.horizon.map_or(self.fuel, |h| h.min(self.fuel)) {
            Some(Termination::Fuel)
        } else if self.idle_iterations >= STALL_ITERATIONS {
            Some(Termination::Limit)
        } else {
            None
        }
    }

    fn end_iteration(&mut self) {
        self.idle_iterations += 1;
    }

    fn steps(&self) -> u64 {
        self.skills
    }

    /// No reward a run can earn is a goal: nothing stops a run early but a crash.
    fn goal_reward(&self) -> f64 {
        0.0
    }

    /// Success is driving the whole fuel without a crash: a program that ends early (or stalls)
    /// has stopped driving, which highway-env's clock would not allow.
    fn success(&self, reward: f64, terminated_by: Termination) -> bool {
        terminated_by == Termination::Fuel && reward >= 0.0
    }

    fn agent_position(&self) -> u64 {
        self.skills
    }

    fn set_horizon(&mut self, skills: Option<u64>) {
        self.horizon = skills;
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
