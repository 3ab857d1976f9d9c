//! The highway tasks' seeded initial scenes: highway-env's `HighwayEnv._create_vehicles` with the
//! artifact's configuration (8 lanes, 20 other vehicles, `ego_spacing` 1.5), each vehicle placed as
//! `Vehicle.create_random` places it.
//!
//! The random stream is ChaCha8 seeded with the episode seed, not numpy's PCG64, so a seed draws
//! another scene than highway-env does, from the same distribution. The draws, in order, per vehicle:
//! the lane (uniform over the lanes), the speed (the ego's is 25 m/s; the others' U(0.7, 0.8) × the
//! speed limit of 30), the gap factor U(0.9, 1.1), and for the others the IDM exponent U(3.5, 4.5).

use super::sim::{DELTA_RANGE, SPEED_LIMIT};
use super::task::Task;
use super::world::{Placed, World};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The artifact's road: 8 lanes.
pub const LANES: usize = 8;
/// highway-fast-v0's `vehicles_count`.
pub const VEHICLES: usize = 20;
/// highway-fast-v0's `ego_spacing`.
pub const EGO_SPACING: f64 = 1.5;
/// The ego's initial speed [m/s].
pub const EGO_SPEED: f64 = 25.0;
/// The fuel: skills per episode (the artifact's `max_steps`; highway-fast's `duration` is 30 s too).
pub const FUEL: u64 = 30;

impl Task {
    /// highway-env's `vehicles_density`.
    pub fn density(self) -> f64 {
        match self {
            Task::Highway => 1.0,
            Task::HighwaySparse => 0.2,
        }
    }

    /// The seeded initial scene.
    pub fn generate(self, seed: u64) -> World {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut w = World {
            task: Some(self),
            lanes: LANES,
            fuel: None,
            ego: Placed {
                lane: 0,
                x: 0.0,
                speed: EGO_SPEED,
                delta: None,
            },
            others: Vec::with_capacity(VEHICLES),
        };
        let mut front = f64::NEG_INFINITY;
        let mut place = |rng: &mut ChaCha8Rng, speed: Option<f64>, spacing: f64| {
            let lane = rng.random_range(0..LANES);
            let speed =
                speed.unwrap_or_else(|| rng.random_range(0.7 * SPEED_LIMIT..0.8 * SPEED_LIMIT));
            let default_spacing = 12.0 + speed;
            let offset = spacing * default_spacing * (-5.0 / 40.0 * LANES as f64).exp();
            let mut x = if front.is_finite() {
                front
            } else {
                3.0 * offset
            };
            x += offset * rng.random_range(0.9..1.1);
            front = front.max(x);
            (lane, x, speed)
        };
        let (lane, x, speed) = place(&mut rng, Some(EGO_SPEED), EGO_SPACING);
        w.ego = Placed {
            lane,
            x,
            speed,
            delta: None,
        };
        for _ in 0..VEHICLES {
            let (lane, x, speed) = place(&mut rng, None, 1.0 / self.density());
            let delta = rng.random_range(DELTA_RANGE[0]..DELTA_RANGE[1]);
            w.others.push(Placed {
                lane,
                x,
                speed,
                delta: Some(delta),
            });
        }
        w
    }
}
