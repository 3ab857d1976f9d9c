//! The planar robot on rapier2d: a disk of the ant's radius in a maze of fixed wall boxes.
//!
//! The walls are fixed cuboid colliders of a rapier2d world that is built once per maze and
//! shared (read-only) by every episode in it. The robot is rapier's kinematic character
//! controller with a ball of radius 0.75: each `move()` is one control step of
//! [`CONTROL_DT`] seconds in which the robot is commanded a velocity towards its abstract heading;
//! the controller sweeps the ball along the commanded displacement against the walls (shape casts)
//! and slides it along what it hits, so it never passes through a wall. There is no gravity and no
//! rotation: the disk's pose is its centre.
//!
//! Why a kinematic controller and not a dynamic body: the synthesizer pauses runs and resumes
//! copies of them (`synth::exec` checkpoints), so a state must be copied exactly and cheaply. A
//! dynamic body lives in rapier's solver state, which 0.36 cannot clone (`PhysicsPipeline` is not
//! `Clone`); the controller's state is the robot's position alone, and its collision resolution
//! is still rapier's.
//!
//! The motion is noisy, seeded per episode, so that runs are stochastic as the artifact's learned
//! primitives are (their statistics are unknown: the weights are not in the artifact). Per move:
//! - the speed is [`SPEED`] times `1 + e`, where `e` follows an AR(1) process with stationary
//!   deviation [`SPEED_SD`] and correlation 0.8 per move;
//! - the direction of motion is the abstract heading turned by a slow drift angle, an AR(1)
//!   process with stationary deviation [`DRIFT_SD`] rad and correlation [`DRIFT_RHO`] per move
//!   (about a hundred moves, 10 m, to forget);
//! - a sideways jitter of deviation [`LATERAL_SD`] times the step is added.
//!
//! A world's `noise` factor scales all three deviations (0: a deterministic robot).

use super::maze::{Heading, Rect, ANT_RADIUS};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier2d::control::KinematicCharacterController;
use rapier2d::prelude::*;
use std::sync::Arc;

/// Seconds per control step (one `move()`).
pub const CONTROL_DT: f64 = 0.05;
/// Metres per `move()` at nominal speed (2 m/s over a 0.05 s control step).
pub const SPEED: f64 = 0.1;
/// The speed factor's stationary deviation.
pub const SPEED_SD: f64 = 0.15;
/// The speed factor's correlation from one move to the next.
pub const SPEED_RHO: f64 = 0.8;
/// The heading drift's stationary deviation [rad].
pub const DRIFT_SD: f64 = 0.1;
/// The heading drift's correlation from one move to the next.
pub const DRIFT_RHO: f64 = 0.99;
/// The sideways jitter's deviation, as a fraction of the step.
pub const LATERAL_SD: f64 = 0.1;

/// The walls of one maze as a rapier2d world (fixed colliders only), ready for shape casts.
pub struct Scene {
    walls: Vec<Rect>,
    world: PhysicsWorld,
    controller: KinematicCharacterController,
    ball: Ball,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene").field("walls", &self.walls).finish()
    }
}

impl Scene {
    pub fn new(walls: &[Rect]) -> Scene {
        let mut world = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        for w in walls {
            let (cx, cy) = w.centre();
            let (hx, hy) = w.half();
            world.insert(
                RigidBodyBuilder::fixed().translation(Vector::new(cx as f32, cy as f32)),
                ColliderBuilder::cuboid(hx.max(1e-3) as f32, hy.max(1e-3) as f32).friction(0.0),
            );
        }
        // One step fills the broad phase the queries read.
        world.step();
        let controller = KinematicCharacterController {
            // Top-down: nothing is ground, nothing to snap to or step onto, and no surface is a
            // slope too steep to climb or too shallow to slide on (the controller's "up" is +y and
            // measures signed angles in 2-D: with its defaults, a robot pushed along a wall of
            // normal ±x would not slide). Every contact slides.
            snap_to_ground: None,
            autostep: None,
            max_slope_climb_angle: 10.0,
            min_slope_slide_angle: -10.0,
            ..KinematicCharacterController::default()
        };
        Scene {
            walls: walls.to_vec(),
            world,
            controller,
            ball: Ball::new(ANT_RADIUS as f32),
        }
    }

    pub fn walls(&self) -> &[Rect] {
        &self.walls
    }

    /// Where the disk at `from` ends when commanded to move by `delta`: swept against the walls,
    /// sliding along them.
    pub fn sweep(&self, from: (f64, f64), delta: (f64, f64)) -> (f64, f64) {
        let queries = self.world.query_pipeline();
        let pose = Pose::from_translation(Vector::new(from.0 as f32, from.1 as f32));
        let mv = self.controller.move_shape(
            CONTROL_DT as f32,
            &queries,
            &self.ball,
            &pose,
            Vector::new(delta.0 as f32, delta.1 as f32),
            |_| {},
        );
        (
            from.0 + f64::from(mv.translation.x),
            from.1 + f64::from(mv.translation.y),
        )
    }
}

/// A standard normal draw (Box–Muller, one of the pair).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let v: f64 = rng.random::<f64>();
    (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
}

/// The robot: its position and the state of its noise.
#[derive(Clone, Debug)]
pub struct Robot {
    pub x: f64,
    pub y: f64,
    /// The speed factor's deviation from 1.
    speed_dev: f64,
    /// The slow heading drift [rad].
    drift: f64,
    /// Scales every deviation.
    noise: f64,
    rng: ChaCha8Rng,
}

impl Robot {
    /// A robot at `(x, y)` whose noise is drawn from `seed`; the drift starts at its stationary
    /// distribution (a primitive is not perfectly aligned from its first step).
    pub fn new(x: f64, y: f64, seed: u64, noise: f64) -> Robot {
        // A stream apart from the one the start and goal were drawn from.
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x616e_745f_6e6f_6973);
        let drift = noise * DRIFT_SD * normal(&mut rng);
        let speed_dev = noise * SPEED_SD * normal(&mut rng);
        Robot {
            x,
            y,
            speed_dev,
            drift,
            noise,
            rng,
        }
    }

    /// One control step towards `h` among the scene's walls; returns the distance moved.
    pub fn step(&mut self, h: Heading, scene: &Scene) -> f64 {
        let n = self.noise;
        if n > 0.0 {
            self.speed_dev = SPEED_RHO * self.speed_dev
                + n * SPEED_SD * (1.0 - SPEED_RHO * SPEED_RHO).sqrt() * normal(&mut self.rng);
            self.drift = DRIFT_RHO * self.drift
                + n * DRIFT_SD * (1.0 - DRIFT_RHO * DRIFT_RHO).sqrt() * normal(&mut self.rng);
        }
        let lateral = if n > 0.0 {
            n * LATERAL_SD * normal(&mut self.rng)
        } else {
            0.0
        };
        let step = SPEED * (1.0 + self.speed_dev).max(0.0);
        let (hx, hy) = h.unit();
        let (c, s) = (self.drift.cos(), self.drift.sin());
        // The heading turned by the drift, and its left normal.
        let (dx, dy) = (hx * c - hy * s, hx * s + hy * c);
        let delta = (
            step * dx - step * lateral * dy,
            step * dy + step * lateral * dx,
        );
        let (x, y) = scene.sweep((self.x, self.y), delta);
        let moved = ((x - self.x).powi(2) + (y - self.y).powi(2)).sqrt();
        self.x = x;
        self.y = y;
        moved
    }
}

/// Scenes are shared between the episodes (and copies) of one maze.
pub type SharedScene = Arc<Scene>;
