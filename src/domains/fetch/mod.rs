//! The Fetch domain (paper Sec. 5.3; the artifact's setting in `regus-other-domains.md` §3): a
//! gripper over a table picks up a slippery block and places it at a goal that may be in the air,
//! or grasps a hook to pull in a block beyond its reach.
//!
//! - [`sim`] is the scene on rapier3d (the table, the block, the hook, the kinematic palm and its
//!   two friction pads). The block is held by the pads' contact and friction only.
//! - Every skill but `idle` is one env step (20 substeps of 2 ms) with the artifact's
//!   P-controller action `10·(target − grip)` (clipped to ±1, i.e. at most 5 cm) and a gripper
//!   command. `idle` runs no physics but costs one unit of fuel, as in the artifact.
//! - The objects `block` and `hook` are `graspable`; each predicate and skill over `o` uses the
//!   artifact's constants for that object (the block's from its pick-and-place DSL, the hook's from
//!   its hook DSL and its `pick_up_hook` procedure). A hook predicate in a scene without a hook is
//!   false and a hook skill there only costs fuel.
//! - **Slip** (task `pickAndPlace`): before each skill that steps the physics, if the block is
//!   grasped, with probability 0.2 that step's gripper command becomes +1 (open).
//! - **Reward** is sticky, as the search sees it in the artifact: 1 once the block is at the goal,
//!   else 0.5 once the block (in `hook`: the hook) has been grasped, else 0; each skill returns the
//!   increase. A run stops (`goal`) when the reward reaches 1, and after 200 skills (`fuel`).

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
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
pub use sim::Gripper;
use sim::{Scene, V3};

/// The Fetch domain's declarations; host ids are positions in these lists.
pub static FETCH: DomainInfo = DomainInfo {
    name: "fetch",
    module: include_str!("../../../stdlib/fetch.regus"),
    predicates: &[
        "atGoal",
        "grasped",
        "inGripper",
        "belowGripper",
        "aboveGoal",
        "gripperOpen",
        "hookAligned",
    ],
    skills: &[
        "moveAbove",
        "moveDown",
        "moveToGoal",
        "openGripper",
        "closeGripper",
        "idle",
        "align",
        "sweep",
    ],
    objects: &["block", "hook"],
    tasks: &["pickAndPlace", "pickAndPlaceNoSlip", "hook", "hookBumps"],
    aliases: &[
        ("block_at_goal", "atGoal(block)"),
        ("block_is_grasped", "grasped(block)"),
        ("block_inside_gripper", "inGripper(block)"),
        ("block_below_gripper", "belowGripper(block)"),
        ("block_above_goal", "aboveGoal(block)"),
        ("gripper_are_open", "gripperOpen()"),
        ("hook_grasped", "grasped(hook)"),
        ("hook_aligned", "hookAligned()"),
        ("object_at_target", "atGoal(o)"),
        ("object_is_grasped", "grasped(o)"),
        ("object_inside_gripper", "inGripper(o)"),
        ("object_below_gripper", "belowGripper(o)"),
        ("move_to_block", "moveAbove(block)"),
        ("move_to_object", "moveAbove(o)"),
        ("move_down", "moveDown(block)"),
        ("move_to_goal", "moveToGoal(block)"),
        ("move_to_target", "moveToGoal(o)"),
        ("open_gripper", "openGripper()"),
        ("close_gripper", "closeGripper()"),
        (
            "pick_up_hook",
            "a procedure over `o: graspable` called as `pickUp(hook)`",
        ),
    ],
    inverse_skills: &[("openGripper", "closeGripper")],
    establishes: &[],
};

const AT_GOAL: Id = 0;
const GRASPED: Id = 1;
const IN_GRIPPER: Id = 2;
const BELOW_GRIPPER: Id = 3;
const ABOVE_GOAL: Id = 4;
const GRIPPER_OPEN: Id = 5;
const HOOK_ALIGNED: Id = 6;

const MOVE_ABOVE: Id = 0;
const MOVE_DOWN: Id = 1;
const MOVE_TO_GOAL: Id = 2;
const OPEN_GRIPPER: Id = 3;
const CLOSE_GRIPPER: Id = 4;
const IDLE: Id = 5;
const ALIGN: Id = 6;
const SWEEP: Id = 7;

const BLOCK: Id = 0;
const HOOK: Id = 1;

/// The artifact's thresholds and offsets.
mod k {
    /// `block_at_goal`: ‖block − goal‖ < 0.03.
    pub const AT_GOAL: f64 = 0.03;
    /// The grasp point's offset: the grip site sits 2 cm below a grasped object's centre.
    pub const GRASP_OFFSET: f64 = -0.02;
    /// `*_inside_gripper`: squared distance to the grasp point.
    pub const INSIDE: f64 = 1e-3;
    /// `block_below_gripper`: squared horizontal distance; the hook's procedure uses 1e-3.
    pub const BELOW_BLOCK: f64 = 7e-4;
    pub const BELOW_HOOK: f64 = 1e-3;
    /// `gripper_are_open`: finger 0 beyond 0.026 + 0.001; `gripper_are_closed` at or below it.
    pub const OPEN: f64 = 0.027;
    /// `block_above_goal`: squared distance to goal + (0, 0, −0.02 + 0.1).
    pub const ABOVE: f64 = 1e-3;
    pub const ABOVE_HEIGHT: f64 = 0.1;
    /// `move_to_block`: hover at the object + (0, 0, −0.02 + 0.1).
    pub const HOVER: f64 = 0.08;
    /// The hook's "goal" (`object_at_target`): lifted to z 0.5 above where it is, within 0.05.
    pub const HOOK_LIFT: f64 = 0.5;
    pub const HOOK_AT_TARGET: f64 = 0.05;
    /// `move_down` on the hook goes to the hook + (0, 0, −0.05).
    pub const HOOK_DOWN: f64 = -0.05;
    /// `hook_grasped` (the hook task's top level): squared distance to hook + (0, 0, −0.05) below
    /// 1e−2, finger 0 below 0.024 + 0.01.
    pub const HOOK_GRASP_OFFSET: f64 = -0.05;
    pub const HOOK_GRASPED: f64 = 1e-2;
    pub const HOOK_CLOSED: f64 = 0.034;
    /// `align`: the hook's site to (block x − 0.5, block y − 0.05, 0.45); `hook_aligned` accepts
    /// x below that + 0.1 and y above it − 0.1.
    pub const ALIGN_BACK: f64 = 0.5;
    pub const ALIGN_SIDE: f64 = 0.05;
    pub const ALIGN_Z: f64 = 0.45;
    pub const ALIGN_SLACK: f64 = 0.1;
    /// `sweep`'s gain on the unit direction from the block to the goal.
    pub const SWEEP_GAIN: f64 = 3.0;
    /// The P-controllers' gain.
    pub const GAIN: f64 = 10.0;
}

/// One recorded frame: the scene after a step.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub grip: V3,
    pub fingers: [f64; 2],
    pub block: V3,
    pub block_rotation: [f64; 4],
    /// The hook's origin and rotation.
    pub hook: Option<(V3, [f64; 4])>,
    pub goal: V3,
    /// The skill that led here (`None` for the first frame).
    pub skill: Option<&'static str>,
    /// Whether the slip opened the gripper on this step.
    pub slipped: bool,
    /// The block's `inGripper` and `grasped` here.
    pub block_inside: bool,
    pub block_grasped: bool,
    pub reward: f64,
    pub skills: u64,
}

/// At most this many frames are recorded (a world's fuel may be large).
const MAX_FRAMES: usize = 100_000;

/// A Fetch episode.
#[derive(Clone, Debug)]
pub struct Fetch {
    task: Task,
    world: World,
    scene: Scene,
    /// The gripper's model `--body` asks for, kept across resets (else the world's `body`, else
    /// the default).
    forced_gripper: Option<Gripper>,
    rng: ChaCha8Rng,
    fuel: u64,
    skills: u64,
    /// The sticky reward level.
    reward: f64,
    goal_reward: f64,
    /// Whether the slip ever opened the gripper, and how often.
    slips: u64,
    /// Loop iterations since the last skill.
    idle_iterations: u64,
    frames: Option<Vec<Frame>>,
}

/// Loop iterations without a skill after which a run stops (`limit`): only a skill changes the
/// state, so such a loop can never end.
pub const STALL_ITERATIONS: u64 = 10_000;

impl Fetch {
    pub fn new(task: Task) -> Fetch {
        let world = task.generate(0);
        let scene = Scene::new(&world.layout());
        let mut f = Fetch {
            task,
            rng: ChaCha8Rng::seed_from_u64(0),
            fuel: tasks::FUEL,
            skills: 0,
            reward: 0.0,
            goal_reward: 1.0,
            slips: 0,
            idle_iterations: 0,
            frames: None,
            world,
            scene,
            forced_gripper: None,
        };
        // The fields are seed 0's initial state; only the reward level is left to compute.
        f.reward = f.level();
        f
    }

    pub fn task(&self) -> Task {
        self.task
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene, to set up an experiment (see [`Scene::place_block`]).
    pub fn scene_mut(&mut self) -> &mut Scene {
        &mut self.scene
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    /// How many steps the slip opened the gripper in this episode.
    pub fn slips(&self) -> u64 {
        self.slips
    }

    pub fn bumps(&self) -> &[(V3, V3)] {
        &self.world.bumps
    }

    /// Use `gripper` from now on, whatever a world names; the current episode starts again with
    /// it.
    pub fn set_gripper(&mut self, gripper: Gripper) {
        self.forced_gripper = Some(gripper);
        let w = self.world.clone();
        crate::domain::Domain::reset_state(self, &w);
    }

    /// The gripper of the current episode.
    pub fn gripper(&self) -> Gripper {
        self.scene.gripper()
    }

    pub fn set_recording(&mut self, on: bool) {
        self.frames = if on { Some(Vec::new()) } else { None };
        if on {
            self.record(None, false);
        }
    }

    /// The recorded frames of the current episode (empty unless recording).
    pub fn frames(&self) -> &[Frame] {
        self.frames.as_deref().unwrap_or(&[])
    }

    /// The current state as a frame.
    pub fn frame(&self) -> Frame {
        Frame {
            grip: self.scene.grip(),
            fingers: [self.scene.finger(0), self.scene.finger(1)],
            block: self.scene.block(),
            block_rotation: self.scene.block_rotation(),
            hook: self.scene.hook_pose(),
            goal: self.world.goal,
            skill: None,
            slipped: false,
            block_inside: self.inside(self.scene.block()),
            block_grasped: self.block_grasped(),
            reward: self.reward,
            skills: self.skills,
        }
    }

    fn record(&mut self, skill: Option<&'static str>, slipped: bool) {
        if self.frames.as_ref().is_some_and(|f| f.len() < MAX_FRAMES) {
            let mut f = self.frame();
            f.skill = skill;
            f.slipped = slipped;
            if let Some(frames) = self.frames.as_mut() {
                frames.push(f);
            }
        }
    }

    /// Where object `o` is: the block's centre or the hook's grasp site.
    fn object(&self, o: Id) -> Option<V3> {
        match o {
            BLOCK => Some(self.scene.block()),
            HOOK => self.scene.hook(),
            _ => None,
        }
    }

    /// Where object `o` must go: the task's goal for the block; for the hook, lifted to z 0.5 where
    /// it is (the artifact's `object_at_target`).
    fn target(&self, o: Id, at: V3) -> V3 {
        if o == HOOK {
            V3::new(at.x, at.y, k::HOOK_LIFT)
        } else {
            self.world.goal
        }
    }

    fn open(&self) -> bool {
        self.scene.finger(0) > k::OPEN
    }

    fn inside(&self, at: V3) -> bool {
        let rel = self.scene.grip() - at - V3::new(0.0, 0.0, k::GRASP_OFFSET);
        rel.norm_squared() < k::INSIDE
    }

    fn block_grasped(&self) -> bool {
        self.inside(self.scene.block()) && !self.open()
    }

    fn hook_grasped(&self) -> bool {
        self.scene.hook().is_some_and(|h| {
            let rel = self.scene.grip() - h - V3::new(0.0, 0.0, k::HOOK_GRASP_OFFSET);
            rel.norm_squared() < k::HOOK_GRASPED && self.scene.finger(0) < k::HOOK_CLOSED
        })
    }

    fn eval_pred(&self, pred: Id, o: Id) -> bool {
        if pred == GRIPPER_OPEN {
            return self.open();
        }
        if pred == HOOK_ALIGNED {
            return self.scene.hook().is_some_and(|h| {
                let b = self.scene.block();
                h.x < b.x - k::ALIGN_BACK + k::ALIGN_SLACK
                    && h.y + k::ALIGN_SLACK > b.y - k::ALIGN_SIDE
            });
        }
        let Some(at) = self.object(o) else {
            return false;
        };
        let g = self.scene.grip();
        match pred {
            AT_GOAL => {
                let d = (at - self.target(o, at)).norm();
                if o == HOOK {
                    d <= k::HOOK_AT_TARGET
                } else {
                    d < k::AT_GOAL
                }
            }
            GRASPED if o == HOOK => self.hook_grasped(),
            GRASPED => self.inside(at) && !self.open(),
            IN_GRIPPER => self.inside(at),
            BELOW_GRIPPER => {
                let d2 = (g.x - at.x).powi(2) + (g.y - at.y).powi(2);
                d2 < if o == HOOK {
                    k::BELOW_HOOK
                } else {
                    k::BELOW_BLOCK
                }
            }
            ABOVE_GOAL => {
                let t = self.target(o, at) + V3::new(0.0, 0.0, k::GRASP_OFFSET + k::ABOVE_HEIGHT);
                (at - t).norm_squared() < k::ABOVE
            }
            _ => false,
        }
    }

    /// The P-controller's action toward `target` with gripper command `grip`.
    fn toward(&self, target: V3, grip: f64) -> [f64; 4] {
        let d = (target - self.scene.grip()) * k::GAIN;
        [d.x, d.y, d.z, grip]
    }

    /// The env action of `skill` on `o`, or `None` for a skill that runs no physics.
    fn action(&self, skill: Id, o: Id) -> Option<[f64; 4]> {
        let g = self.scene.grip();
        match skill {
            MOVE_ABOVE => {
                let at = self.object(o)?;
                Some(self.toward(at + V3::new(0.0, 0.0, k::HOVER), 0.0))
            }
            MOVE_DOWN => {
                let at = self.object(o)?;
                let grip = if self.open() { 0.0 } else { -1.0 };
                let target = if o == HOOK {
                    at + V3::new(0.0, 0.0, k::HOOK_DOWN)
                } else {
                    V3::new(g.x, g.y, at.z + k::GRASP_OFFSET)
                };
                Some(self.toward(target, grip))
            }
            MOVE_TO_GOAL => {
                let at = self.object(o)?;
                Some(self.toward(self.target(o, at), -1.0))
            }
            OPEN_GRIPPER => Some([0.0, 0.0, 0.0, 1.0]),
            CLOSE_GRIPPER => Some([0.0, 0.0, 0.0, -1.0]),
            ALIGN => {
                self.scene.hook()?;
                let b = self.scene.block();
                let t = V3::new(b.x - k::ALIGN_BACK, b.y - k::ALIGN_SIDE, k::ALIGN_Z);
                Some(self.toward(t, -1.0))
            }
            SWEEP => {
                self.scene.hook()?;
                let b = self.scene.block();
                let p = self.world.goal;
                let d = nalgebra::Vector2::new(p.x - b.x, p.y - b.y);
                let n = d.norm();
                let u = if n > 0.0 { d / n } else { d };
                Some([k::SWEEP_GAIN * u.x, k::SWEEP_GAIN * u.y, 0.0, -1.0])
            }
            IDLE => None,
            _ => None,
        }
    }

    /// The sticky reward level of the current state.
    fn level(&self) -> f64 {
        let grasped = if self.task.has_hook() {
            self.hook_grasped()
        } else {
            self.block_grasped()
        };
        if self.eval_pred(AT_GOAL, BLOCK) {
            1.0
        } else if grasped {
            self.reward.max(0.5)
        } else {
            self.reward
        }
    }
}

impl Domain for Fetch {
    type State = World;

    fn info(&self) -> &'static DomainInfo {
        &FETCH
    }

    fn reset_seed(&mut self, seed: u64) {
        let w = self.task.generate(seed);
        self.reset_state(&w);
    }

    fn reset_state(&mut self, state: &World) {
        let gripper = self.forced_gripper.or(state.body).unwrap_or_default();
        self.scene = Scene::with_gripper(&state.layout(), gripper);
        self.world = state.clone();
        self.rng = ChaCha8Rng::seed_from_u64(state.seed);
        self.fuel = state.fuel.unwrap_or(tasks::FUEL);
        self.skills = 0;
        self.slips = 0;
        self.idle_iterations = 0;
        self.reward = 0.0;
        self.reward = self.level();
        if let Some(f) = self.frames.as_mut() {
            f.clear();
            self.record(None, false);
        }
    }

    #[inline]
    fn predicate(&self, pred: Id, args: &[Id]) -> bool {
        self.eval_pred(pred, args.first().copied().unwrap_or(BLOCK))
    }

    fn skill(&mut self, skill: Id, args: &[Id]) -> f64 {
        if self.status().is_some() {
            return 0.0;
        }
        let o = args.first().copied().unwrap_or(BLOCK);
        self.skills += 1;
        self.idle_iterations = 0;
        let mut slipped = false;
        if let Some(mut a) = self.action(skill, o) {
            let slip = self.task.slip();
            if slip > 0.0 && self.block_grasped() && self.rng.random::<f64>() < slip {
                a[3] = 1.0;
                slipped = true;
                self.slips += 1;
            }
            self.scene.step(a);
        }
        let before = self.reward;
        self.reward = self.level();
        if self.frames.is_some() {
            self.record(Some(FETCH.skills[skill as usize]), slipped);
        }
        self.reward - before
    }

    fn status(&self) -> Option<Termination> {
        if self.reward >= self.goal_reward - 1e-9 {
            Some(Termination::Goal)
        } else if self.skills >= self.fuel {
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

    fn initial_reward(&self) -> f64 {
        self.reward
    }

    fn set_goal(&mut self, goal: f64) {
        self.goal_reward = goal;
    }

    /// The grip site and the block, to the millimetre.
    fn agent_position(&self) -> u64 {
        let g = self.scene.grip();
        let b = self.scene.block();
        let mm = |x: f64| ((x * 1000.0).round() as i64) as u64;
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        for x in [g.x, g.y, g.z, b.x, b.y, b.z, self.scene.finger(0)] {
            h = (h ^ mm(x)).wrapping_mul(0x0100_0000_01b3);
        }
        h
    }
}

#[cfg(test)]
#[path = "tests.rs"]
mod tests;
