//! The planar robot on rapier2d: a disk of the ant's radius in a maze of fixed wall boxes.
//!
//! The walls are fixed cuboid colliders of a rapier2d world that is built once per maze and
//! shared (read-only) by every episode in it. The robot is a kinematic ball of radius 0.75: each
//! `move()` is one control step of [`CONTROL_DT`] seconds in which the robot is commanded a
//! velocity towards its abstract heading; the commanded displacement is swept against the walls
//! with rapier's shape casts (`QueryPipeline::cast_shape`), and what remains of it after a hit
//! loses its part into the wall and goes on along it ("collide and slide", at most four hits a
//! step), so the robot never passes through a wall, keeps a gap of [`SKIN`] to it and slides at
//! full tangential speed. There is no gravity and no rotation: the disk's pose is its centre. A
//! step allocates nothing.
//!
//! Why a kinematic ball and not a dynamic body: the synthesizer pauses runs and resumes copies of
//! them (`synth::exec` checkpoints), so a state must be copied exactly and cheaply. A dynamic body
//! lives in rapier's solver state, which 0.36 cannot clone (`PhysicsPipeline` is not `Clone`); the
//! kinematic robot's state is its position alone. (rapier's own kinematic character controller
//! does the same sweep, but it measures slopes against a gravity axis, which a top-down maze has
//! not, and its ground detection allocates contact manifolds whenever the ball touches a wall.)
//!
//! The speed, 0.1 m per move, is calibrated in `bench/ant.md`: the artifact's primitives' speed is
//! unknown (their weights are not in the artifact), and at this speed the π maze, the one maze for
//! which the artifact's evaluation raised the fuel, is the one whose paths take most of the 800
//! moves.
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
use rapier2d::parry::query::ShapeCastOptions;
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

/// The gap a sweep keeps between the robot and a wall [m].
pub const SKIN: f32 = 0.005;
/// After a hit, what remains of a step is nudged this far away from the wall, so that the next
/// cast sees the robot leave it and does not stop it at once.
const NUDGE: f32 = 1e-4;
/// Hits a step may slide along (a corner takes two).
const MAX_HITS: usize = 4;

/// The walls of one maze as a rapier2d world (fixed colliders only), ready for shape casts.
pub struct Scene {
    walls: Vec<Rect>,
    world: PhysicsWorld,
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
        Scene {
            walls: walls.to_vec(),
            world,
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
        let options = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: SKIN,
            stop_at_penetration: false,
            compute_impact_geometry_on_penetration: true,
        };
        let mut pos = Vector::new(from.0 as f32, from.1 as f32);
        let mut rest = Vector::new(delta.0 as f32, delta.1 as f32);
        for _ in 0..MAX_HITS {
            if rest.length_squared() < 1e-14 {
                break;
            }
            let at = Pose::from_translation(pos);
            match queries.cast_shape(&at, rest, &self.ball, options) {
                None => {
                    pos += rest;
                    rest = Vector::ZERO;
                    break;
                }
                Some((_, hit)) => {
                    let t = hit.time_of_impact.clamp(0.0, 1.0);
                    pos += rest * t;
                    rest *= 1.0 - t;
                    // The wall's outward normal at the contact: drop the part of the step into
                    // the wall, keep the part along it.
                    let n = hit.normal1;
                    let into = rest.dot(n);
                    if into < 0.0 {
                        rest -= n * into;
                    }
                    rest += n * NUDGE;
                }
            }
        }
        let _ = rest;
        (f64::from(pos.x), f64::from(pos.y))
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
