//! The eight Karel tasks of the paper (Table 1): their budgets, their seeded initial-state generators and
//! their scores, exactly as `spec/karel.md` states them.
//!
//! Scores are kept incrementally: [`Scorer`] holds what a task reads from its initial state (the goal
//! cell, the garbage cells, ...) and counters, and is updated after each skill from the cell that changed,
//! so that a skill step never scans the grid (topOff scans its bottom row, at most the grid's width).

use super::task::Task;
use super::world::{Dir, World, WorldError, WorldErrorKind, WorldSpans};
use super::Board;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// cleanHouse's fixed map.
const CLEAN_HOUSE_MAP: [&str; 14] = [
    "######################",
    "#..##########.#......#",
    "#..#..........#####.##",
    "##.#................##",
    "##........#.........##",
    "###.#.###.#..###.#.###",
    "#...#...#....#...#..##",
    "#...#...#....#...#...#",
    "#...#...#....#...##..#",
    "#...#...##..##...##.##",
    "#...#...##..##...#..##",
    "#...#...##..##...#..##",
    "#...#...##..##...#..##",
    "######################",
];

/// cleanHouse cells that never hold garbage (the start, the dustbin, four more).
const CLEAN_HOUSE_EXCLUDED: [(usize, usize); 6] =
    [(1, 13), (2, 12), (3, 10), (4, 11), (5, 11), (6, 10)];

/// The smallest side `--size` accepts.
pub const MIN_SIDE: usize = 5;
/// The largest side `--size` accepts.
pub const MAX_SIDE: usize = 64;

/// Why a task cannot draw worlds of a side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SideError {
    /// Its layout is fixed (cleanHouse, doorKey).
    Fixed,
    /// The side is outside `MIN_SIDE..=MAX_SIDE`.
    OutOfRange,
}

/// doorKey's door: the wall cells that open when the key is picked up.
pub const DOOR_CELLS: [(usize, usize); 2] = [(2, 4), (3, 4)];

impl Task {
    /// The default fuel budget.
    pub fn max_steps(self) -> u64 {
        match self {
            Task::StairClimber | Task::FourCorners | Task::TopOff | Task::Maze => 100,
            Task::CleanHouse | Task::Harvester | Task::Seeder => 1000,
            Task::DoorKey => 250,
        }
    }

    /// `(rows, cols)` of the generated worlds, border included.
    pub fn size(self) -> (usize, usize) {
        match self {
            Task::StairClimber | Task::FourCorners | Task::TopOff | Task::Harvester => (12, 12),
            Task::Maze | Task::Seeder | Task::DoorKey => (8, 8),
            Task::CleanHouse => (14, 22),
        }
    }

    /// The default side of the worlds of the tasks whose generator draws other sizes too
    /// (stairClimber, fourCorners, topOff, maze, harvester, seeder), border included; `None` for
    /// the fixed layouts (cleanHouse's map, doorKey's rooms).
    pub fn default_side(self) -> Option<usize> {
        match self {
            Task::StairClimber | Task::FourCorners | Task::TopOff | Task::Harvester => Some(12),
            Task::Maze | Task::Seeder => Some(8),
            Task::CleanHouse | Task::DoorKey => None,
        }
    }

    /// Whether `side` is a size this task's generator draws: a task that scales, and a side in
    /// [`MIN_SIDE`]`..=`[`MAX_SIDE`].
    pub fn check_side(self, side: usize) -> Result<(), SideError> {
        if self.default_side().is_none() {
            Err(SideError::Fixed)
        } else if !(MIN_SIDE..=MAX_SIDE).contains(&side) {
            Err(SideError::OutOfRange)
        } else {
            Ok(())
        }
    }

    /// The fuel of worlds of side `side`: the default fuel scaled by the ratio of the inner areas
    /// (the cells inside the border), rounded up; the default fuel at the default side.
    pub fn max_steps_at(self, side: usize) -> u64 {
        let base = self.max_steps();
        match self.default_side() {
            Some(d) if side != d => {
                let inner = |n: usize| (n.saturating_sub(2) as u64).pow(2).max(1);
                (base * inner(side)).div_ceil(inner(d))
            }
            _ => base,
        }
    }

    /// The initial state for `seed`, drawn from the task's distribution (`spec/karel.md`, "Tasks"). The
    /// stream is ChaCha8 seeded with `seed`, the same on every platform. The world names its task and sets
    /// no `max_steps`.
    pub fn generate(self, seed: u64) -> World {
        self.generate_at(seed, self.default_side())
    }

    /// The initial state for `seed` in a world of side `side` (`None` or a fixed-layout task: the
    /// default). At the default side this is [`Task::generate`], draw for draw; at another side the
    /// same layout is drawn larger or smaller (the stairs, the room, the bottom row, the maze's
    /// lattice grow with the side) and the world's `max_steps` is [`Task::max_steps_at`]. A side
    /// that [`Task::check_side`] refuses is clamped into range.
    pub fn generate_at(self, seed: u64, side: Option<usize>) -> World {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let default = self.default_side();
        let n = match (side, default) {
            (Some(n), Some(_)) => n.clamp(MIN_SIDE, MAX_SIDE),
            (_, d) => d.unwrap_or(0),
        };
        let mut w = match self {
            Task::StairClimber => gen_stair_climber(&mut rng, n),
            Task::FourCorners => {
                let mut w = World::new(n, n);
                w.set_hero(n - 2, 2, Dir::East);
                w
            }
            Task::TopOff => {
                let mut w = World::new(n, n);
                w.set_hero(n - 2, 1, Dir::East);
                for c in 1..=n - 3 {
                    if rng.random::<f64>() < 0.1 {
                        w.set_markers(n - 2, c, 1);
                    }
                }
                w
            }
            Task::Maze => gen_maze(&mut rng, n),
            Task::CleanHouse => gen_clean_house(&mut rng),
            Task::Harvester => {
                let mut w = World::new(n, n);
                w.set_hero(n - 2, 1, Dir::East);
                for r in 1..=n - 2 {
                    for c in 1..=n - 2 {
                        w.set_markers(r, c, 1);
                    }
                }
                w
            }
            Task::Seeder => {
                let mut w = World::new(n, n);
                let inner = n - 2;
                let cell = below(&mut rng, inner * inner);
                let facing = random_dir(&mut rng);
                w.set_hero(1 + cell / inner, 1 + cell % inner, facing);
                w
            }
            Task::DoorKey => gen_door_key(&mut rng),
        };
        w.task = Some(self);
        if default.is_some_and(|d| d != n) {
            w.max_steps = Some(self.max_steps_at(n));
        }
        w
    }

    /// Whether `world` has what this task reads from it (`spec/karel.md`, "What a task reads from a
    /// `.world` file"): stairClimber and maze need exactly one marked cell (the goal); cleanHouse needs at
    /// least one cell with exactly one marker (the garbage); fourCorners needs at least 4×4 cells; doorKey
    /// needs an 8×8 grid with exactly one marked cell in the left room (columns 1..3, the key) and one in
    /// the right room (columns 5..6, the target). Errors are `E0416`, pointing into the grid.
    pub fn check_world(self, world: &World, spans: &WorldSpans) -> Result<(), WorldError> {
        let req = |span, message: String, hint: &str| {
            Err(WorldError::new(
                span,
                WorldErrorKind::TaskRequirement {
                    task: self,
                    message,
                    hint: hint.to_string(),
                },
            ))
        };
        let marked: Vec<(usize, usize)> = world
            .cells()
            .filter(|&(r, c)| world.markers(r, c) > 0)
            .collect();
        match self {
            Task::StairClimber | Task::Maze => match marked.as_slice() {
                [] => req(
                    spans.grid,
                    "the grid has no marked cell (the goal)".into(),
                    "mark the goal cell with `1`",
                ),
                [_] => Ok(()),
                [first, second, ..] => Err(WorldError::new(
                    spans.cell(second.0, second.1),
                    WorldErrorKind::TaskRequirement {
                        task: self,
                        message: format!(
                            "the goal must be the only marked cell, but {} cells hold markers",
                            marked.len()
                        ),
                        hint: "keep exactly one marked cell, the goal".into(),
                    },
                )
                .with_related(spans.cell(first.0, first.1))),
            },
            Task::CleanHouse => {
                if marked.iter().any(|&(r, c)| world.markers(r, c) == 1) {
                    Ok(())
                } else {
                    req(
                        spans.grid,
                        "no cell holds exactly one marker (the garbage)".into(),
                        "mark each garbage cell with `1` (cells with more markers, such as the dustbin, are not garbage)",
                    )
                }
            }
            Task::FourCorners => {
                if world.rows() >= 4 && world.cols() >= 4 {
                    Ok(())
                } else {
                    req(
                        spans.grid,
                        format!(
                            "the grid is {}×{}, too small for four distinct corners",
                            world.rows(),
                            world.cols()
                        ),
                        "use a grid of at least 4×4 cells",
                    )
                }
            }
            Task::DoorKey => {
                if (world.rows(), world.cols()) != (8, 8) {
                    return req(
                        spans.grid,
                        format!("the grid is {}×{}, not 8×8", world.rows(), world.cols()),
                        "doorKey's rooms and door are fixed: an 8×8 grid, left room columns 1..3, door (2, 4) and (3, 4), right room columns 5..6",
                    );
                }
                let left: Vec<_> = marked.iter().filter(|p| (1..=3).contains(&p.1)).collect();
                let right: Vec<_> = marked.iter().filter(|p| (5..=6).contains(&p.1)).collect();
                for (cells, room, what) in [(left, "left", "key"), (right, "right", "target")] {
                    match cells.as_slice() {
                        [_] => {}
                        [] => {
                            return req(
                                spans.grid,
                                format!("the {room} room has no marked cell (the {what})"),
                                "doorKey needs one marker in the left room (the key) and one in the right room (the target)",
                            )
                        }
                        [_, second, ..] => {
                            return req(
                                spans.cell(second.0, second.1),
                                format!("the {room} room has more than one marked cell"),
                                &format!("keep exactly one marked cell in the {room} room, the {what}"),
                            )
                        }
                    }
                }
                Ok(())
            }
            Task::TopOff | Task::Harvester | Task::Seeder => Ok(()),
        }
    }
}

fn below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    match u32::try_from(n) {
        Ok(0) | Err(_) => 0,
        Ok(n) => rng.random_range(0..n) as usize,
    }
}

fn random_dir(rng: &mut ChaCha8Rng) -> Dir {
    Dir::from_index(below(rng, 4))
}

/// A partial Fisher–Yates shuffle: the first `k` items become a uniform random sample.
fn sample_in_place<T>(items: &mut [T], k: usize, rng: &mut ChaCha8Rng) {
    let n = items.len();
    for i in 0..k.min(n) {
        let j = i + below(rng, n - i);
        items.swap(i, j);
    }
}

/// The ten stair cells `(11 − i, i)`, i = 1..10, lowest first (the default 12×12 world).
pub fn stair_cells() -> [(usize, usize); 10] {
    let mut out = [(0, 0); 10];
    for (k, cell) in stair_cells_at(12).into_iter().enumerate().take(10) {
        out[k] = cell;
    }
    out
}

/// The stair cells of a world of side `n`: `(n − 1 − i, i)`, i = 1..n − 2, lowest first.
pub fn stair_cells_at(n: usize) -> Vec<(usize, usize)> {
    (1..=n.saturating_sub(2)).map(|i| (n - 1 - i, i)).collect()
}

fn stair_walls(n: usize) -> World {
    let mut w = World::new(n, n);
    for c in 2..n {
        w.set_wall(n - c, c, true);
        w.set_wall(n + 1 - c, c, true);
    }
    w
}

fn gen_stair_climber(rng: &mut ChaCha8Rng, n: usize) -> World {
    let mut w = stair_walls(n);
    let cells = stair_cells_at(n);
    let a = below(rng, cells.len());
    let mut b = below(rng, cells.len().saturating_sub(1));
    if b >= a {
        b += 1;
    }
    let (lo, hi) = (a.min(b), a.max(b));
    if let (Some(&(hr, hc)), Some(&(gr, gc))) = (cells.get(lo), cells.get(hi)) {
        w.set_hero(hr, hc, Dir::East);
        w.set_markers(gr, gc, 1);
    }
    w
}

fn gen_maze(rng: &mut ChaCha8Rng, n: usize) -> World {
    let mut w = World::new(n, n);
    for (r, c) in w.cells().collect::<Vec<_>>() {
        w.set_wall(r, c, true);
    }
    // The artifact's iterative depth-first search over the lattice of cells two apart from the start,
    // inside the border: pop a cell, shuffle its neighbours, and claim every unvisited one (carve the
    // cell between, mark it visited, push it). Claiming at push time, not at pop time, is what makes the
    // artifact's mazes (the root always has two children); a classic backtracker draws other trees.
    let start = (n - 2, 1usize);
    let last = n as isize - 1;
    let inside = |r: isize, c: isize| r > 0 && c > 0 && r < last && c < last;
    let mut visited = vec![start];
    let mut stack = vec![start];
    w.set_wall(start.0, start.1, false);
    while let Some((r, c)) = stack.pop() {
        let mut next: Vec<(usize, usize, usize, usize)> = Vec::with_capacity(4);
        for (dr, dc) in [(-2isize, 0isize), (2, 0), (0, -2), (0, 2)] {
            let (nr, nc) = (r as isize + dr, c as isize + dc);
            if inside(nr, nc) {
                let mid = (
                    (r as isize + dr / 2) as usize,
                    (c as isize + dc / 2) as usize,
                );
                next.push((nr as usize, nc as usize, mid.0, mid.1));
            }
        }
        let n = next.len();
        sample_in_place(&mut next, n, rng);
        for (nr, nc, mr, mc) in next {
            if !visited.contains(&(nr, nc)) {
                visited.push((nr, nc));
                w.set_wall(mr, mc, false);
                w.set_wall(nr, nc, false);
                stack.push((nr, nc));
            }
        }
    }
    w.set_hero(start.0, start.1, Dir::East);
    let open: Vec<(usize, usize)> = w.cells().filter(|&(r, c)| !w.is_wall(r, c)).collect();
    if let Some(&(gr, gc)) = open.get(below(rng, open.len())) {
        w.set_markers(gr, gc, 1);
    }
    w
}

/// cleanHouse's map with no markers, hero or dustbin.
fn clean_house_map() -> World {
    World::from_rows(&CLEAN_HOUSE_MAP).unwrap_or_else(|| World::new(14, 22))
}

/// The 73 garbage candidates: free cells 4-adjacent to a wall cell of columns 0..12 (a wall's right
/// neighbour only counts when it is in a column below 12), row-major.
pub fn clean_house_candidates() -> Vec<(usize, usize)> {
    let map = clean_house_map();
    let mut out = Vec::new();
    for (r, c) in map.cells() {
        if c > 12 || !map.is_wall(r, c) {
            continue;
        }
        let mut nbs = vec![(r.wrapping_sub(1), c), (r + 1, c), (r, c.wrapping_sub(1))];
        if c + 1 < 12 {
            nbs.push((r, c + 1));
        }
        for (nr, nc) in nbs {
            if nr < map.rows() && nc < map.cols() && !map.is_wall(nr, nc) {
                out.push((nr, nc));
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The cleanHouse state before the garbage is placed (the map, the hero, the dustbin), and the cells
/// the garbage is drawn from; computed once.
fn clean_house_base() -> &'static (World, Vec<(usize, usize)>) {
    static BASE: std::sync::OnceLock<(World, Vec<(usize, usize)>)> = std::sync::OnceLock::new();
    BASE.get_or_init(|| {
        let mut w = clean_house_map();
        w.set_hero(1, 13, Dir::South);
        w.set_markers(2, 12, 2);
        let allowed = clean_house_candidates()
            .into_iter()
            .filter(|p| !CLEAN_HOUSE_EXCLUDED.contains(p))
            .collect();
        (w, allowed)
    })
}

fn gen_clean_house(rng: &mut ChaCha8Rng) -> World {
    let (base, allowed) = clean_house_base();
    let mut w = base.clone();
    let mut allowed = allowed.clone();
    sample_in_place(&mut allowed, 10, rng);
    for &(r, c) in allowed.iter().take(10) {
        w.set_markers(r, c, 1);
    }
    w
}

fn gen_door_key(rng: &mut ChaCha8Rng) -> World {
    let mut w = World::new(8, 8);
    for r in 0..8 {
        w.set_wall(r, 4, true);
    }
    let hero = below(rng, 18);
    let facing = random_dir(rng);
    let key = below(rng, 18);
    let target = below(rng, 10);
    w.set_hero(1 + hero / 3, 1 + hero % 3, facing);
    w.set_markers(1 + key / 3, 1 + key % 3, 1);
    w.set_markers(1 + target / 2, 5 + target % 2, 1);
    w
}

/// What the last skill changed, for the incremental score.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Change {
    /// Nothing the score reads (a turn, a move into a wall, a pickUp on an empty cell).
    Nothing,
    /// The hero moved.
    Moved,
    /// The hero's cell went from `before` to `after` markers.
    Markers {
        cell: usize,
        before: u32,
        after: u32,
    },
}

/// A task's score state: what the task read from the initial state, plus counters.
#[derive(Clone, Debug)]
pub(crate) enum Scorer {
    StairClimber {
        goal: Option<usize>,
        /// Per board cell: one of the valid "on the stairs" cells.
        valid: Vec<bool>,
    },
    FourCorners {
        corners: [usize; 4],
    },
    TopOff {
        /// The bottom row's cells left to right, and whether each was initially marked.
        cells: Vec<(usize, bool)>,
        end: usize,
        denom: f64,
    },
    Maze {
        goal: Option<usize>,
    },
    CleanHouse {
        /// Per board cell: one of the garbage cells.
        garbage: Vec<bool>,
        total: u32,
        cleaned: u32,
    },
    Harvester {
        denom: f64,
    },
    Seeder {
        denom: f64,
    },
    DoorKey {
        key: Option<usize>,
        target: Option<usize>,
        latched: bool,
        opened: bool,
    },
}

impl Scorer {
    /// The score state of `task` for the initial state in `b`.
    pub(crate) fn new(task: Task, b: &Board) -> Scorer {
        let rows = b.rows;
        let cols = b.cols;
        let marked: Vec<usize> = (0..b.markers.len()).filter(|&i| b.count(i) > 0).collect();
        match task {
            Task::StairClimber => {
                let mut valid = vec![false; b.walls.len()];
                // The two cells just west of the first wall of each inner row.
                for r in 1..rows.saturating_sub(1) {
                    let first_wall = (1..cols).find(|&c| b.wall(b.idx(r, c)));
                    if let Some(fw) = first_wall {
                        for c in [fw.wrapping_sub(1), fw.wrapping_sub(2)] {
                            if (1..cols).contains(&c) && !b.wall(b.idx(r, c)) {
                                if let Some(v) = valid.get_mut(b.idx(r, c)) {
                                    *v = true;
                                }
                            }
                        }
                    }
                }
                Scorer::StairClimber {
                    goal: marked.first().copied(),
                    valid,
                }
            }
            Task::FourCorners => {
                let (lr, lc) = (rows.saturating_sub(2), cols.saturating_sub(2));
                Scorer::FourCorners {
                    corners: [b.idx(1, 1), b.idx(lr, 1), b.idx(lr, lc), b.idx(1, lc)],
                }
            }
            Task::TopOff => {
                let r = rows.saturating_sub(2);
                let cells: Vec<(usize, bool)> = (1..cols.saturating_sub(1))
                    .map(|c| {
                        let i = b.idx(r, c);
                        (i, b.count(i) > 0)
                    })
                    .collect();
                let initial = cells.iter().filter(|c| c.1).count();
                Scorer::TopOff {
                    cells,
                    end: b.idx(r, cols.saturating_sub(2)),
                    denom: (initial + 1) as f64,
                }
            }
            Task::Maze => Scorer::Maze {
                goal: marked.first().copied(),
            },
            Task::CleanHouse => {
                let mut garbage = vec![false; b.markers.len()];
                let mut total = 0;
                for &i in &marked {
                    if b.count(i) == 1 {
                        if let Some(g) = garbage.get_mut(i) {
                            *g = true;
                            total += 1;
                        }
                    }
                }
                Scorer::CleanHouse {
                    garbage,
                    total,
                    cleaned: 0,
                }
            }
            Task::Harvester => Scorer::Harvester {
                denom: f64::from(b.free.max(1)),
            },
            Task::Seeder => Scorer::Seeder {
                denom: f64::from(b.free.max(1)),
            },
            Task::DoorKey => {
                let room = |lo: usize, hi: usize| {
                    marked.iter().copied().find(|&i| {
                        let (_, c) = b.coords(i);
                        (lo..=hi).contains(&c)
                    })
                };
                Scorer::DoorKey {
                    key: room(1, 3),
                    target: room(5, 6),
                    latched: false,
                    opened: false,
                }
            }
        }
    }

    /// Tell the score state what the last skill changed (before [`Scorer::score`] is read).
    #[inline]
    pub(crate) fn update(&mut self, b: &mut Board, change: Change) {
        match self {
            Scorer::CleanHouse {
                garbage, cleaned, ..
            } => {
                if let Change::Markers {
                    cell,
                    before,
                    after,
                } = change
                {
                    if garbage.get(cell).copied().unwrap_or(false) {
                        if before == 0 && after > 0 {
                            *cleaned = cleaned.saturating_sub(1);
                        } else if before > 0 && after == 0 {
                            *cleaned += 1;
                        }
                    }
                }
            }
            Scorer::DoorKey {
                key,
                latched,
                opened,
                ..
            } => {
                if !*latched {
                    if let Some(k) = *key {
                        if b.count(k) == 0 {
                            *latched = true;
                        }
                    }
                }
                // The first time the score is above 0: open the door, cap every count at 5 once.
                if *latched && !*opened {
                    *opened = true;
                    for (r, c) in DOOR_CELLS {
                        let i = b.idx(r, c);
                        b.open(i);
                    }
                    b.cap_markers(5);
                }
            }
            _ => {}
        }
    }

    /// The current score.
    #[inline]
    pub(crate) fn score(&self, b: &Board) -> f64 {
        match self {
            Scorer::StairClimber { goal, valid } => {
                if *goal == Some(b.hero) {
                    1.0
                } else if !valid.get(b.hero).copied().unwrap_or(false) {
                    -1.0
                } else {
                    0.0
                }
            }
            Scorer::FourCorners { corners } => {
                let ones = corners.iter().filter(|&&i| b.count(i) == 1).count() as u32;
                if b.marked > ones {
                    0.0
                } else {
                    0.25 * f64::from(ones)
                }
            }
            Scorer::TopOff { cells, end, denom } => {
                let mut flag = true;
                let mut total = 0u32;
                for &(i, initially) in cells {
                    let n = b.count(i);
                    if initially {
                        if n == 2 && flag {
                            total += 1;
                        } else {
                            flag = false;
                        }
                    } else if n > 0 {
                        flag = false;
                    }
                }
                if b.hero == *end && flag {
                    total += 1;
                }
                f64::from(total) / denom
            }
            Scorer::Maze { goal } => {
                if *goal == Some(b.hero) {
                    1.0
                } else if b.ones > 1 {
                    -1.0
                } else {
                    0.0
                }
            }
            Scorer::CleanHouse { total, cleaned, .. } => {
                if *total == 0 {
                    0.0
                } else {
                    f64::from(*cleaned) / f64::from(*total)
                }
            }
            Scorer::Harvester { denom } => f64::from(b.free.saturating_sub(b.marked)) / denom,
            Scorer::Seeder { denom } => f64::from(b.ones) / denom,
            Scorer::DoorKey {
                target, latched, ..
            } => {
                if !*latched {
                    0.0
                } else if target.is_some_and(|t| b.count(t) == 2) {
                    1.0
                } else {
                    0.5
                }
            }
        }
    }

    /// Whether the hero's position enters the score (so a move must recompute it).
    #[inline]
    pub(crate) fn reads_hero(&self) -> bool {
        matches!(
            self,
            Scorer::StairClimber { .. } | Scorer::TopOff { .. } | Scorer::Maze { .. }
        )
    }
}

#[cfg(test)]
#[path = "tasks_tests.rs"]
mod tests;
