//! The eight MiniGrid tasks of the artifact's curriculum (`regus-other-domains.md` §1.3): their fuel,
//! their rewards and their seeded initial-state generators.
//!
//! The generators follow the gym environments the artifact runs (the upstream MiniGrid layouts with
//! ReGuS's changes: RandomCrossing's goal anywhere reachable, MultiRoomNoDoor's openings, the
//! two-room PutNear and the ball of UnlockPickup). Their random stream is ChaCha8 seeded with the
//! episode seed, not numpy's PCG64, so a seed draws a different layout than in the artifact; the
//! distributions are the same.

use super::task::Task;
use super::world::{Cell, Colour, Kind, World, WorldError, WorldErrorKind, WorldSpans};
use crate::domains::geom::Dir;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What a task pays 1 for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reward {
    /// The agent stands on the goal.
    Goal,
    /// The agent carries a ball.
    CarryBall,
    /// A key lies on one of the target cells beside the ball.
    KeyNearBall,
}

impl Task {
    /// The artifact's fuel (`MiniGridRobot`): each skill and each loop iteration costs one.
    pub fn max_steps(self) -> u64 {
        match self {
            Task::RandomCrossing | Task::LavaCrossing => 150,
            Task::MultiRoomNoDoor | Task::MultiRoom => 300,
            Task::LockedRoom => 800,
            Task::DoorKey8x8 => 120,
            Task::PutNearTwoRoom | Task::UnlockPickup => 150,
        }
    }

    pub fn reward(self) -> Reward {
        match self {
            Task::PutNearTwoRoom => Reward::KeyNearBall,
            Task::UnlockPickup => Reward::CarryBall,
            _ => Reward::Goal,
        }
    }

    /// The initial state for `seed`. The world names its task and sets no `max_steps`.
    pub fn generate(self, seed: u64) -> World {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut w = match self {
            Task::RandomCrossing => crossing(&mut rng, Cell::WALL),
            Task::LavaCrossing => crossing(&mut rng, Cell::LAVA),
            Task::MultiRoomNoDoor => multi_room(&mut rng, false),
            Task::MultiRoom => multi_room(&mut rng, true),
            Task::LockedRoom => locked_room(&mut rng),
            Task::DoorKey8x8 => door_key(&mut rng),
            Task::PutNearTwoRoom => two_rooms(&mut rng),
            Task::UnlockPickup => two_rooms(&mut rng),
        };
        w.task = Some(self);
        w
    }

    /// Whether a world has what the task's reward reads: a goal, or a ball (and, for
    /// putNearTwoRoom, exactly one ball and a key). Errors are `E0416`.
    pub fn check_world(self, world: &World, spans: &WorldSpans) -> Result<(), WorldError> {
        let req = |message: &str, hint: &str| {
            Err(WorldError::new(
                spans.grid,
                WorldErrorKind::TaskRequirement {
                    task: self,
                    message: message.to_string(),
                    hint: hint.to_string(),
                },
            ))
        };
        let balls = world.find(Kind::Ball).len()
            + usize::from(world.carrying().is_some_and(|c| c.kind == Kind::Ball));
        match self.reward() {
            Reward::Goal if world.find(Kind::Goal).is_empty() => {
                req("the grid has no goal", "put a goal cell `GG` in the grid")
            }
            Reward::CarryBall if balls == 0 => req(
                "there is no ball to pick up",
                "put a ball (`Ar`, `Ab`, ...) in the grid",
            ),
            Reward::KeyNearBall if world.find(Kind::Ball).len() != 1 => req(
                "the key must be put near the one ball, but the grid does not hold exactly one ball",
                "keep exactly one ball (`Ar`, `Ab`, ...) in the grid",
            ),
            Reward::KeyNearBall
                if world.find(Kind::Key).is_empty()
                    && world.carrying().is_none_or(|c| c.kind != Kind::Key) =>
            {
                req(
                    "there is no key to put near the ball",
                    "put a key (`Ky`, ...) in the grid or write `carrying key COLOUR`",
                )
            }
            _ => Ok(()),
        }
    }
}

/// The cells (row-major indices) where putNearTwoRoom's key must lie: the empty cells of the ball's
/// 8-neighbourhood, or, when the ball is directly right of a door, the one cell two to its left
/// (the artifact's `target_pos_set`). Empty when the world has no ball.
pub fn put_near_targets(w: &World, out: &mut Vec<usize>) {
    out.clear();
    let Some(&(r, c)) = w.find(Kind::Ball).first() else {
        return;
    };
    let left = w.get(r, c.wrapping_sub(1)).kind;
    if matches!(left, Kind::ClosedDoor | Kind::LockedDoor | Kind::OpenDoor) {
        if let Some(i) = w.index(r, c.wrapping_sub(2)) {
            out.push(i);
        }
        return;
    }
    for dr in [-1isize, 0, 1] {
        for dc in [-1isize, 0, 1] {
            if dr == 0 && dc == 0 {
                continue;
            }
            let (rr, cc) = (r.wrapping_add_signed(dr), c.wrapping_add_signed(dc));
            if w.get(rr, cc).kind == Kind::Empty {
                if let Some(i) = w.index(rr, cc) {
                    out.push(i);
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Random helpers (MiniGrid's `_rand_int` is half-open, as here). Coordinates below are MiniGrid's
// `(x, y)` = (column, row).

fn int(rng: &mut ChaCha8Rng, lo: i64, hi: i64) -> i64 {
    if hi <= lo {
        lo
    } else {
        rng.random_range(lo..hi)
    }
}

fn choice<T: Copy>(rng: &mut ChaCha8Rng, items: &[T]) -> Option<T> {
    let i = int(rng, 0, items.len() as i64) as usize;
    items.get(i).copied()
}

fn shuffle<T>(rng: &mut ChaCha8Rng, items: &mut [T]) {
    for i in (1..items.len()).rev() {
        let j = int(rng, 0, i as i64 + 1) as usize;
        items.swap(i, j);
    }
}

fn random_colour(rng: &mut ChaCha8Rng) -> Colour {
    choice(rng, &Colour::ALL).unwrap_or(Colour::Grey)
}

fn random_dir(rng: &mut ChaCha8Rng) -> Dir {
    Dir::from_index(int(rng, 0, 4) as usize)
}

fn put(w: &mut World, x: i64, y: i64, cell: Cell) {
    if x >= 0 && y >= 0 {
        w.set(y as usize, x as usize, cell);
    }
}

fn at(w: &World, x: i64, y: i64) -> Cell {
    if x < 0 || y < 0 {
        Cell::WALL
    } else {
        w.get(y as usize, x as usize)
    }
}

/// MiniGrid's `place_obj`: a uniform empty cell of the rectangle that is not the agent's (rejection
/// sampling; `None` if none is found in many tries).
fn empty_cell(
    rng: &mut ChaCha8Rng,
    w: &World,
    top: (i64, i64),
    size: (i64, i64),
    avoid_agent: bool,
) -> Option<(i64, i64)> {
    let (ar, ac, _) = w.agent();
    for _ in 0..10_000 {
        let x = int(rng, top.0.max(0), (top.0 + size.0).min(w.cols() as i64));
        let y = int(rng, top.1.max(0), (top.1 + size.1).min(w.rows() as i64));
        if at(w, x, y).kind != Kind::Empty {
            continue;
        }
        if avoid_agent && (y as usize, x as usize) == (ar, ac) {
            continue;
        }
        return Some((x, y));
    }
    None
}

fn place_agent(rng: &mut ChaCha8Rng, w: &mut World, top: (i64, i64), size: (i64, i64)) {
    if let Some((x, y)) = empty_cell(rng, w, top, size, false) {
        let d = random_dir(rng);
        w.set_agent(y as usize, x as usize, d);
    }
}

fn place_obj(rng: &mut ChaCha8Rng, w: &mut World, top: (i64, i64), size: (i64, i64), cell: Cell) {
    if let Some((x, y)) = empty_cell(rng, w, top, size, true) {
        put(w, x, y, cell);
    }
}

// ---------------------------------------------------------------------------------------------
// RandomCrossingS11N5 / RandomLavaCrossingS11N5

/// Upstream SimpleCrossing (11×11, 5 rivers of `obstacle` on even rows and columns, one opening per
/// crossing along a random monotone path), agent at (1, 1) facing east; the goal uniformly among the
/// cells reachable from the agent (not the agent's own).
fn crossing(rng: &mut ChaCha8Rng, obstacle: Cell) -> World {
    const N: i64 = 11;
    let mut w = World::new(N as usize, N as usize);
    w.set_agent(1, 1, Dir::East);
    // (vertical?, position)
    let mut rivers: Vec<(bool, i64)> = (2..N - 2).step_by(2).map(|i| (true, i)).collect();
    rivers.extend((2..N - 2).step_by(2).map(|j| (false, j)));
    shuffle(rng, &mut rivers);
    rivers.truncate(5);
    let mut rv: Vec<i64> = rivers.iter().filter(|r| r.0).map(|r| r.1).collect();
    let mut rh: Vec<i64> = rivers.iter().filter(|r| !r.0).map(|r| r.1).collect();
    rv.sort_unstable();
    rh.sort_unstable();
    for &j in &rh {
        for i in 1..N - 1 {
            put(&mut w, i, j, obstacle);
        }
    }
    for &i in &rv {
        for j in 1..N - 1 {
            put(&mut w, i, j, obstacle);
        }
    }
    // The path: one horizontal step per vertical river, one vertical step per horizontal river.
    let mut path: Vec<bool> = vec![true; rv.len()];
    path.extend(std::iter::repeat_n(false, rh.len()));
    shuffle(rng, &mut path);
    let mut lv = vec![0];
    lv.extend(&rv);
    lv.push(N - 1);
    let mut lh = vec![0];
    lh.extend(&rh);
    lh.push(N - 1);
    let (mut ri, mut rj) = (0usize, 0usize);
    for horizontal in path {
        let (i, j) = if horizontal {
            let i = lv.get(ri + 1).copied().unwrap_or(0);
            let (a, b) = (
                lh.get(rj).copied().unwrap_or(0),
                lh.get(rj + 1).copied().unwrap_or(0),
            );
            ri += 1;
            (i, int(rng, a + 1, b))
        } else {
            let (a, b) = (
                lv.get(ri).copied().unwrap_or(0),
                lv.get(ri + 1).copied().unwrap_or(0),
            );
            let j = lh.get(rj + 1).copied().unwrap_or(0);
            rj += 1;
            (int(rng, a + 1, b), j)
        };
        put(&mut w, i, j, Cell::EMPTY);
    }
    // ReGuS: the goal anywhere the agent can reach.
    let reach = reachable(&w);
    let start = w.agent;
    let cells: Vec<usize> = reach.into_iter().filter(|&i| i != start).collect();
    if let Some(i) = choice(rng, &cells) {
        let cols = w.cols();
        w.set(i / cols, i % cols, Cell::GOAL);
    }
    w
}

/// The empty cells reachable from the agent through empty cells (breadth first, in index order).
pub fn reachable(w: &World) -> Vec<usize> {
    let (rows, cols) = (w.rows(), w.cols());
    let mut seen = vec![false; rows * cols];
    let mut queue = vec![w.agent];
    if let Some(s) = seen.get_mut(w.agent) {
        *s = true;
    }
    let mut head = 0;
    while let Some(&i) = queue.get(head) {
        head += 1;
        let (r, c) = (i / cols, i % cols);
        for (dr, dc) in [(-1isize, 0isize), (1, 0), (0, -1), (0, 1)] {
            let (rr, cc) = (r.wrapping_add_signed(dr), c.wrapping_add_signed(dc));
            let Some(j) = w.index(rr, cc) else { continue };
            if w.get(rr, cc).kind == Kind::Empty && !seen[j] {
                seen[j] = true;
                queue.push(j);
            }
        }
    }
    queue.sort_unstable();
    queue
}

// ---------------------------------------------------------------------------------------------
// MultiRoom-N6 / MultiRoomNoDoor-N6

#[derive(Clone, Copy, Debug)]
struct Room {
    top: (i64, i64),
    size: (i64, i64),
    entry: (i64, i64),
}

const MR_SIDE: i64 = 25;
const MR_ROOMS: usize = 6;

/// Upstream `_placeRoom`: a room of random size 4..=10 whose wall `entry_wall` (0 right, 1 bottom, 2
/// left, 3 top) holds `entry`, not overlapping earlier rooms; then up to 8 tries to attach the next.
fn place_room(
    rng: &mut ChaCha8Rng,
    left: usize,
    rooms: &mut Vec<Room>,
    entry_wall: usize,
    entry: (i64, i64),
) -> bool {
    let sx = int(rng, 4, 11);
    let sy = int(rng, 4, 11);
    let (tx, ty) = if rooms.is_empty() {
        entry
    } else {
        match entry_wall {
            0 => (entry.0 - sx + 1, int(rng, entry.1 - sy + 2, entry.1)),
            1 => (int(rng, entry.0 - sx + 2, entry.0), entry.1 - sy + 1),
            2 => (entry.0, int(rng, entry.1 - sy + 2, entry.1)),
            _ => (int(rng, entry.0 - sx + 2, entry.0), entry.1),
        }
    };
    if tx < 0 || ty < 0 || tx + sx > MR_SIDE || ty + sy >= MR_SIDE {
        return false;
    }
    let n = rooms.len().saturating_sub(1);
    for r in &rooms[..n] {
        let apart = tx + sx < r.top.0
            || r.top.0 + r.size.0 <= tx
            || ty + sy < r.top.1
            || r.top.1 + r.size.1 <= ty;
        if !apart {
            return false;
        }
    }
    rooms.push(Room {
        top: (tx, ty),
        size: (sx, sy),
        entry,
    });
    if left <= 1 {
        return true;
    }
    for _ in 0..8 {
        let walls: Vec<usize> = (0..4).filter(|&x| x != entry_wall).collect();
        let exit_wall = choice(rng, &walls).unwrap_or(0);
        let next_entry = (exit_wall + 2) % 4;
        let exit = match exit_wall {
            0 => (tx + sx - 1, ty + int(rng, 1, sy - 1)),
            1 => (tx + int(rng, 1, sx - 1), ty + sy - 1),
            2 => (tx, ty + int(rng, 1, sy - 1)),
            _ => (tx + int(rng, 1, sx - 1), ty),
        };
        if place_room(rng, left - 1, rooms, next_entry, exit) {
            break;
        }
    }
    true
}

/// Upstream MultiRoom: six rooms chained by doors of changing colours (or openings), the agent in the
/// first, the goal in the last. Everything outside the rooms is wall (upstream leaves it empty, but
/// the rooms are closed, so the agent never sees the difference).
fn multi_room(rng: &mut ChaCha8Rng, doors: bool) -> World {
    let mut rooms: Vec<Room> = Vec::new();
    for _ in 0..100_000 {
        if rooms.len() >= MR_ROOMS {
            break;
        }
        let mut cur = Vec::new();
        let entry = (int(rng, 0, MR_SIDE - 2), int(rng, 0, MR_SIDE - 2));
        place_room(rng, MR_ROOMS, &mut cur, 2, entry);
        if cur.len() > rooms.len() {
            rooms = cur;
        }
    }
    let mut w = World::new(MR_SIDE as usize, MR_SIDE as usize);
    for (r, c) in w.cells().collect::<Vec<_>>() {
        w.set(r, c, Cell::WALL);
    }
    for room in &rooms {
        for x in room.top.0 + 1..room.top.0 + room.size.0 - 1 {
            for y in room.top.1 + 1..room.top.1 + room.size.1 - 1 {
                put(&mut w, x, y, Cell::EMPTY);
            }
        }
    }
    let mut prev: Option<Colour> = None;
    for room in rooms.iter().skip(1) {
        let colours: Vec<Colour> = Colour::ALL
            .into_iter()
            .filter(|c| Some(*c) != prev)
            .collect();
        let colour = choice(rng, &colours).unwrap_or(Colour::Grey);
        prev = Some(colour);
        let cell = if doors {
            Cell::new(Kind::ClosedDoor, colour)
        } else {
            Cell::EMPTY
        };
        put(&mut w, room.entry.0, room.entry.1, cell);
    }
    if let (Some(first), Some(last)) = (rooms.first().copied(), rooms.last().copied()) {
        place_agent(rng, &mut w, first.top, first.size);
        place_obj(rng, &mut w, last.top, last.size, Cell::GOAL);
    }
    w
}

// ---------------------------------------------------------------------------------------------
// LockedRoom

/// Upstream LockedRoom (19×19): a hallway between walls at x = 7 and x = 11, three rooms on each
/// side with closed doors of six different colours; one room, locked, holds the goal; the key of its
/// colour lies in another room; the agent stands in the hallway.
fn locked_room(rng: &mut ChaCha8Rng) -> World {
    const N: i64 = 19;
    let mut w = World::new(N as usize, N as usize);
    let (lx, rx) = (N / 2 - 2, N / 2 + 2);
    for j in 0..N {
        put(&mut w, lx, j, Cell::WALL);
        put(&mut w, rx, j, Cell::WALL);
    }
    // (top, door)
    let mut rooms: Vec<((i64, i64), (i64, i64))> = Vec::new();
    for n in 0..3 {
        let j = n * (N / 3);
        for i in 0..lx {
            put(&mut w, i, j, Cell::WALL);
        }
        for i in rx..N {
            put(&mut w, i, j, Cell::WALL);
        }
        rooms.push(((0, j), (lx, j + 3)));
        rooms.push(((rx, j), (rx, j + 3)));
    }
    let size = (lx + 1, N / 3 + 1);
    let rand_pos = |rng: &mut ChaCha8Rng, top: (i64, i64)| {
        (
            int(rng, top.0 + 1, top.0 + size.0 - 1),
            int(rng, top.1 + 1, top.1 + size.1 - 1),
        )
    };
    let locked = int(rng, 0, rooms.len() as i64) as usize;
    let (gx, gy) = rand_pos(rng, rooms[locked].0);
    put(&mut w, gx, gy, Cell::GOAL);
    let mut colours: Vec<Colour> = Colour::ALL.to_vec();
    let mut locked_colour = Colour::Grey;
    for (k, &(_, door)) in rooms.iter().enumerate() {
        let i = int(rng, 0, colours.len() as i64) as usize;
        let colour = colours.remove(i.min(colours.len().saturating_sub(1)));
        let kind = if k == locked {
            locked_colour = colour;
            Kind::LockedDoor
        } else {
            Kind::ClosedDoor
        };
        put(&mut w, door.0, door.1, Cell::new(kind, colour));
    }
    let key_room = loop {
        let k = int(rng, 0, rooms.len() as i64) as usize;
        if k != locked {
            break k;
        }
    };
    let (kx, ky) = rand_pos(rng, rooms[key_room].0);
    put(&mut w, kx, ky, Cell::new(Kind::Key, locked_colour));
    place_agent(rng, &mut w, (lx, 0), (rx - lx, N));
    w
}

// ---------------------------------------------------------------------------------------------
// DoorKey-8x8

/// Upstream DoorKey (8×8): the goal in the bottom-right corner, a wall at a random column 2..=5 with a
/// locked yellow door, the agent and the yellow key left of the wall.
fn door_key(rng: &mut ChaCha8Rng) -> World {
    const N: i64 = 8;
    let mut w = World::new(N as usize, N as usize);
    put(&mut w, N - 2, N - 2, Cell::GOAL);
    let split = int(rng, 2, N - 2);
    for y in 0..N {
        put(&mut w, split, y, Cell::WALL);
    }
    place_agent(rng, &mut w, (0, 0), (split, N));
    let door = int(rng, 1, N - 2);
    put(
        &mut w,
        split,
        door,
        Cell::new(Kind::LockedDoor, Colour::Yellow),
    );
    place_obj(
        rng,
        &mut w,
        (0, 0),
        (split, N),
        Cell::new(Kind::Key, Colour::Yellow),
    );
    w
}

// ---------------------------------------------------------------------------------------------
// PutNearTwoRoom / UnlockPickup

/// The artifact's two-room grid (RoomGrid, one row of two rooms of size 6: 11×6): a ball of a random
/// colour in the right room, a locked door of a random colour in the shared wall, the key of that
/// colour and the agent in the left room; the agent does not start facing an object.
fn two_rooms(rng: &mut ChaCha8Rng) -> World {
    const S: i64 = 6;
    let mut w = World::new(S as usize, (2 * S - 1) as usize);
    let wall_x = S - 1;
    for y in 0..S {
        put(&mut w, wall_x, y, Cell::WALL);
    }
    let door_y = int(rng, 1, S - 1);
    let ball_colour = random_colour(rng);
    place_obj(
        rng,
        &mut w,
        (wall_x, 0),
        (S, S),
        Cell::new(Kind::Ball, ball_colour),
    );
    let door_colour = random_colour(rng);
    put(
        &mut w,
        wall_x,
        door_y,
        Cell::new(Kind::LockedDoor, door_colour),
    );
    place_obj(
        rng,
        &mut w,
        (0, 0),
        (S, S),
        Cell::new(Kind::Key, door_colour),
    );
    // RoomGrid's `place_agent`: again until the cell in front is empty or wall.
    for _ in 0..1000 {
        place_agent(rng, &mut w, (0, 0), (S, S));
        let (r, c, d) = w.agent();
        let (dr, dc) = d.delta();
        let front = w.get(r.wrapping_add_signed(dr), c.wrapping_add_signed(dc));
        if matches!(front.kind, Kind::Empty | Kind::Wall) {
            break;
        }
    }
    w
}
