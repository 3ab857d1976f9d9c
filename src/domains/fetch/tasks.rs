//! The Fetch tasks' seeded initial states, as the artifact samples them (`regus-other-domains.md`
//! §3.1, §3.4).
//!
//! - **Pick and place**: the goal is the initial grip site + U(−0.15, 0.15)³ with its height set to
//!   the table's (the resting block's centre), raised by U(0, 0.25) with probability 0.5 (a target
//!   in the air); the block's xy is the grip site's + U(−0.15, 0.15)² − 0.05, drawn again until it
//!   is at least 0.1 from the grip site and 0.05 from the goal (in xy).
//! - **Hook**: the goal is fixed at (1.65, 0.75, 0.42); the block at x = 1.8 + U(−0.05, 0.10),
//!   y = 0.75 + U(−0.05, 0.05), beyond the arm's reach; the hook lies at the artifact's
//!   `hook:joint` position (1.35, 0.35) on the table (its grasp site 0.25 m toward the robot).
//! - **Hook with bumps**: the hook's scene with eight low rigid boxes scattered on the table, clear
//!   of the hook, the block and the goal.
//!
//! The random stream is ChaCha8 seeded with the episode seed (not numpy's), so a seed draws another
//! scene than the artifact's; the distributions are the same. The slip's stream is seeded with the
//! same seed (`World::seed`).

use super::sim::{Layout, BLOCK_HALF, TABLE_TOP, V3};
use super::task::Task;
use super::world::World;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Skills per episode (the artifact's `max_steps`; `idle` counts too).
pub const FUEL: u64 = 200;
/// The grip site after gymnasium-robotics' reset (the arm moved to its start pose).
pub const INITIAL_GRIP: V3 = V3::new(1.341935, 0.749101, 0.534724);
/// The resting block's centre height (the goal's height on the table).
pub const HEIGHT_OFFSET: f64 = TABLE_TOP + BLOCK_HALF;
/// The hook task's fixed goal.
pub const HOOK_GOAL: V3 = V3::new(1.65, 0.75, 0.42);
/// Where the hook's grasp site starts (its body at the artifact's (1.35, 0.35), resting on the
/// table).
pub const HOOK_START: V3 = V3::new(1.10, 0.35, TABLE_TOP + super::sim::HOOK_HANDLE[2]);
/// Bumps on the `hookBumps` table.
pub const BUMPS: usize = 8;

/// The pick-and-place table: centre and half extents (`pick_and_place.xml`).
pub fn pick_table() -> (V3, V3) {
    (V3::new(1.3, 0.75, 0.2), V3::new(0.25, 0.35, 0.2))
}

/// The hook task's longer table, reaching past the block (the residual-policy-learning scene).
pub fn hook_table() -> (V3, V3) {
    (V3::new(1.65, 0.75, 0.2), V3::new(0.5, 0.45, 0.2))
}

impl Task {
    /// The initial state of `seed`.
    pub fn generate(self, seed: u64) -> World {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut u = |lo: f64, hi: f64| rng.random_range(lo..hi);
        match self {
            Task::PickAndPlace | Task::PickAndPlaceNoSlip => {
                let g = INITIAL_GRIP;
                let mut goal = g + V3::new(u(-0.15, 0.15), u(-0.15, 0.15), u(-0.15, 0.15));
                goal.z = HEIGHT_OFFSET;
                if u(0.0, 1.0) < 0.5 {
                    goal.z += u(0.0, 0.25);
                }
                let block = loop {
                    let x = g.x + u(-0.15, 0.15) - 0.05;
                    let y = g.y + u(-0.15, 0.15) - 0.05;
                    let far = |p: V3| ((x - p.x).powi(2) + (y - p.y).powi(2)).sqrt();
                    if far(g) >= 0.1 && far(goal) >= 0.05 {
                        break V3::new(x, y, HEIGHT_OFFSET);
                    }
                };
                World {
                    task: Some(self),
                    fuel: None,
                    seed,
                    table: pick_table(),
                    gripper: g,
                    block,
                    goal,
                    hook: None,
                    bumps: Vec::new(),
                    body: None,
                }
            }
            Task::Hook | Task::HookBumps => {
                let block = loop {
                    let x = 1.8 + u(-0.05, 0.10);
                    let y = 0.75 + u(-0.05, 0.05);
                    if (x - HOOK_GOAL.x).powi(2) + (y - HOOK_GOAL.y).powi(2) >= 0.01 {
                        break V3::new(x, y, HEIGHT_OFFSET);
                    }
                };
                let mut bumps = Vec::new();
                if self == Task::HookBumps {
                    let (c, h) = hook_table();
                    while bumps.len() < BUMPS {
                        let half = V3::new(u(0.01, 0.025), u(0.01, 0.025), u(0.004, 0.01));
                        let x = u(c.x - h.x + 0.15, c.x + h.x - 0.05);
                        let y = u(0.6, c.y + h.y - 0.05);
                        let clear = |p: V3| (x - p.x).abs() > 0.09 || (y - p.y).abs() > 0.09;
                        if clear(block) && clear(HOOK_GOAL) {
                            bumps.push((V3::new(x, y, TABLE_TOP + half.z), half));
                        }
                    }
                }
                World {
                    task: Some(self),
                    fuel: None,
                    seed,
                    table: hook_table(),
                    gripper: INITIAL_GRIP,
                    block,
                    goal: HOOK_GOAL,
                    hook: Some(HOOK_START),
                    bumps,
                    body: None,
                }
            }
        }
    }
}

impl World {
    /// The scene the world describes.
    pub fn layout(&self) -> Layout {
        Layout {
            table: self.table,
            gripper: self.gripper,
            block: self.block,
            hook: self.hook,
            bumps: self.bumps.clone(),
        }
    }
}
