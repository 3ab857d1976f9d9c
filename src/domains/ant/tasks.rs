//! The four mazes as the artifact sets them up (`regus-other-domains.md` §4.1, §4.3): the wall
//! boxes of multiworld's `AntMazeEnv` (outer walls included), the corridor maps, per-maze side
//! thresholds and probe sizes of `Get_Start/configs.py`, the start and goal regions of test case 1
//! and the initial headings.
//!
//! A seed draws the start and the goal uniformly from their regions (ChaCha8 seeded with the
//! episode seed: the start's x and y, then the goal's), and seeds the motion noise.

use super::maze::{Area, Heading, Maze, Rect};
use super::task::Task;
use super::world::World;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The fuel: moves per episode (the artifact's `max_episode_length`).
pub const FUEL: u64 = 800;

/// `(x, y, hx, hy)` wall boxes.
type Walls = &'static [(f64, f64, f64, f64)];
/// `(x0, y0, x1, y1, top, bottom, left, right)`: an area's corners and its corridor's bounds.
type Areas = &'static [(f64, f64, f64, f64, f64, f64, f64, f64)];

/// One maze's fixed setting.
pub struct Setting {
    pub walls: Walls,
    pub areas: Areas,
    /// `[x0, y0, x1, y1]` of the start and the goal regions.
    pub start: [f64; 4],
    pub goal: [f64; 4],
    pub heading: Heading,
    pub side: f64,
    pub probe: (f64, f64),
}

const U: Setting = Setting {
    walls: &[
        (0.0, 1.5, 0.75, 7.5),
        (0.0, 10.0, 3.75, 1.0),
        (0.0, -10.0, 3.75, 1.0),
        (4.75, 0.0, 1.0, 11.0),
        (-4.75, 0.0, 1.0, 11.0),
    ],
    areas: &[
        (-3.75, -6.0, -0.75, 9.0, 9.0, -9.0, -3.75, 0.75),
        (-3.75, -9.0, -0.75, -6.0, 9.0, -9.0, -3.75, 3.75),
        (-0.75, -9.0, 0.75, -6.0, -6.0, -9.0, -3.75, 3.75),
        (0.75, -9.0, 3.75, -6.0, 9.0, -9.0, -3.75, 3.75),
        (0.75, -6.0, 3.75, 9.0, 9.0, -9.0, 0.75, 3.75),
    ],
    start: [-2.5, 7.25, -2.0, 7.75],
    goal: [2.0, 7.25, 2.5, 7.75],
    heading: Heading::NegY,
    side: 3.0,
    probe: (1.0, 1.0),
};

const S: Setting = Setting {
    walls: &[
        (-2.25, 1.5, 0.75, 4.5),
        (2.25, -1.5, 0.75, 4.5),
        (0.0, 7.0, 6.0, 1.0),
        (0.0, -7.0, 6.0, 1.0),
        (7.0, 0.0, 1.0, 8.0),
        (-7.0, 0.0, 1.0, 8.0),
    ],
    areas: &[
        (-6.0, -3.0, -3.0, 6.0, 6.0, -6.0, -6.0, -3.0),
        (-6.0, -6.0, -3.0, -3.0, 6.0, -6.0, -6.0, 1.5),
        (-3.0, -6.0, -1.5, -3.0, -3.0, -6.0, -6.0, 1.5),
        (-1.5, -6.0, 1.5, -3.0, 6.0, -6.0, -6.0, 1.5),
        (-1.5, -3.0, 1.5, 3.0, 6.0, -6.0, -1.5, 1.5),
        (-1.5, 3.0, 1.5, 6.0, 6.0, -6.0, -1.5, 6.0),
        (1.5, 3.0, 3.0, 6.0, 6.0, 3.0, -1.5, 6.0),
        (3.0, 3.0, 6.0, 6.0, 6.0, -6.0, -1.5, 6.0),
        (3.0, -6.0, 6.0, 3.0, 6.0, -6.0, 3.0, 6.0),
    ],
    start: [-4.75, 4.25, -4.25, 4.75],
    goal: [4.25, -4.75, 4.75, -4.25],
    heading: Heading::NegY,
    side: 3.0,
    probe: (2.25 * 0.25, 2.25 * 0.5),
};

const PI: Setting = Setting {
    walls: &[
        (2.375, 3.25, 1.625, 0.75),
        (-2.375, 3.25, 1.625, 0.75),
        (0.0, 2.0, 0.75, 6.0),
        (6.0, -2.25, 2.0, 0.75),
        (-6.0, -2.25, 2.0, 0.75),
        (0.0, 9.0, 8.0, 1.0),
        (0.0, -9.0, 8.0, 1.0),
        (9.0, 0.0, 1.0, 10.0),
        (-9.0, 0.0, 1.0, 10.0),
    ],
    areas: &[
        (-4.0, 4.0, -0.75, 8.0, 8.0, 4.0, -8.0, -0.75),
        (-8.0, 4.0, -4.0, 8.0, 8.0, -1.5, -8.0, 0.75),
        (-8.0, 2.5, -4.0, 4.0, 8.0, -1.5, -8.0, -4.0),
        (-8.0, -1.5, -4.0, 2.5, 8.0, -1.5, -8.0, -0.75),
        (-4.0, -1.5, -0.75, 2.5, 2.5, -8.0, -8.0, -0.75),
        (-4.0, -3.0, -0.75, -1.5, 2.5, -8.0, -4.0, -0.75),
        (-4.0, -4.0, -0.75, -3.0, 2.5, -8.0, -8.0, -0.75),
        (-8.0, -4.0, -4.0, -3.0, -3.0, -8.0, -8.0, -0.75),
        (-8.0, -8.0, -4.0, -4.0, -3.0, -8.0, -8.0, 8.0),
        (-4.0, -8.0, -0.75, -4.0, 2.5, -8.0, -8.0, 8.0),
        (-0.75, -8.0, 0.75, -4.0, -4.0, -8.0, -8.0, 8.0),
        (0.75, -8.0, 4.0, -4.0, 2.5, -8.0, -8.0, 8.0),
        (4.0, -8.0, 8.0, -4.0, -3.0, -8.0, -8.0, 8.0),
        (4.0, -4.0, 8.0, -3.0, -3.0, -8.0, 0.75, 8.0),
        (0.75, -4.0, 4.0, -3.0, 2.5, -8.0, 0.75, 8.0),
        (0.75, -3.0, 4.0, -1.5, 2.5, -8.0, 0.75, 4.0),
        (0.75, -1.5, 4.0, 2.5, 2.5, -8.0, 0.75, 8.0),
        (4.0, -1.5, 8.0, 2.5, 8.0, -1.5, 0.75, 8.0),
        (4.0, 2.5, 8.0, 4.0, 8.0, -1.5, 4.0, 8.0),
        (4.0, 4.0, 8.0, 8.0, 8.0, -1.5, 0.75, 8.0),
        (0.75, 4.0, 4.0, 8.0, 8.0, 4.0, 0.75, 8.0),
    ],
    start: [-2.5, 6.25, -2.0, 6.75],
    goal: [2.0, 6.25, 2.5, 6.75],
    heading: Heading::NegX,
    side: 4.0,
    probe: (2.25 * 0.25, 2.25 * 0.5),
};

const W: Setting = Setting {
    walls: &[
        (0.0, -3.25, 3.0, 0.75),
        (-3.75, 0.0, 0.75, 4.0),
        (3.75, 0.0, 0.75, 4.0),
        (0.0, -6.0, 0.75, 2.0),
        (0.0, 9.0, 8.0, 1.0),
        (0.0, -9.0, 8.0, 1.0),
        (9.0, 0.0, 1.0, 10.0),
        (-9.0, 0.0, 1.0, 10.0),
    ],
    areas: &[
        (-4.5, -8.0, -0.75, -4.0, -4.0, -8.0, -8.0, -0.75),
        (-8.0, -8.0, -4.5, -4.0, 8.0, -8.0, -8.0, -0.75),
        (-8.0, -4.0, -4.5, 4.0, 8.0, -8.0, -8.0, -4.5),
        (-8.0, 4.0, -4.5, 8.0, 8.0, -8.0, -8.0, 8.0),
        (-4.5, 4.0, -3.0, 8.0, 8.0, 4.0, -8.0, 8.0),
        (-3.0, 4.0, 3.0, 8.0, 8.0, -2.5, -8.0, 8.0),
        (-3.0, -2.5, 3.0, 4.0, 8.0, -2.5, -3.0, 3.0),
        (3.0, 4.0, 4.5, 8.0, 8.0, 4.0, -8.0, 8.0),
        (4.5, 4.0, 8.0, 8.0, 8.0, -8.0, -8.0, 8.0),
        (4.5, -4.0, 8.0, 4.0, 8.0, -8.0, 4.5, 8.0),
        (4.5, -8.0, 8.0, -4.0, 8.0, -8.0, 0.75, 8.0),
        (0.75, -8.0, 4.5, -4.0, -4.0, -8.0, 0.75, 8.0),
    ],
    start: [-2.5, -6.75, -2.0, -6.25],
    goal: [2.0, -6.75, 2.5, -6.25],
    heading: Heading::NegX,
    side: 3.5,
    probe: (2.25 * 0.25, 2.25 * 0.5),
};

impl Task {
    /// The maze's fixed setting.
    pub fn setting(self) -> &'static Setting {
        match self {
            Task::AntU => &U,
            Task::AntS => &S,
            Task::AntPi => &PI,
            Task::AntW => &W,
        }
    }

    /// The maze: its walls and corridor map.
    pub fn maze(self) -> Maze {
        let s = self.setting();
        Maze {
            walls: s
                .walls
                .iter()
                .map(|&(x, y, hx, hy)| Rect::centred(x, y, hx, hy))
                .collect(),
            areas: s
                .areas
                .iter()
                .map(|&(x0, y0, x1, y1, top, bottom, left, right)| Area {
                    rect: Rect { x0, y0, x1, y1 },
                    top,
                    bottom,
                    left,
                    right,
                })
                .collect(),
        }
    }

    /// The seeded initial state.
    pub fn generate(self, seed: u64) -> World {
        let s = self.setting();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut draw = |r: [f64; 4]| {
            let x = rng.random_range(r[0]..=r[2]);
            let y = rng.random_range(r[1]..=r[3]);
            (x, y)
        };
        let start = draw(s.start);
        let goal = draw(s.goal);
        World {
            task: Some(self),
            maze: self.maze(),
            start,
            goal,
            heading: s.heading,
            front: None,
            side: s.side,
            probe: s.probe,
            fuel: None,
            noise: 1.0,
            seed,
            body: None,
        }
    }
}
