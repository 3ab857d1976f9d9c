//! The maze geometry and the artifact's map-based predicates (`regus-other-domains.md` §4.3).
//!
//! A maze is a list of wall boxes (the artifact's `Wall`s, outer walls included) and a corridor
//! map: overlapping rectangles ("areas") covering the free space, each with the bounds (top,
//! bottom, left, right) of the corridor it belongs to. The "range sensor" the predicates read is
//! not a ray cast: in an area, the reading towards `+y` is `top - y`, towards `-y` `y - bottom`,
//! towards `-x` `x - left` and towards `+x` `right - x`, with the area's own bounds — so a map may
//! see past a wall (the U maze's left corridor reads its right bound at 0.75, the far side of the
//! middle wall), exactly as the artifact's hand-made maps do. A point in no area has no reading.
//!
//! A maze drawn without a map (a world file with no `area` line) reads a real range instead: the
//! distance along the axis from the point to the nearest wall box.

/// One of the four abstract headings, in the artifact's order (`turnLeft` goes one forward).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Heading {
    PosX,
    PosY,
    NegX,
    NegY,
}

impl Heading {
    pub const ALL: [Heading; 4] = [Heading::PosX, Heading::PosY, Heading::NegX, Heading::NegY];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn from_index(i: usize) -> Heading {
        Heading::ALL[i % 4]
    }

    /// A quarter turn counter-clockwise (the artifact's `get_left_direction`).
    pub fn left(self) -> Heading {
        Heading::from_index(self.index() + 1)
    }

    /// A quarter turn clockwise.
    pub fn right(self) -> Heading {
        Heading::from_index(self.index() + 3)
    }

    /// The unit vector.
    pub fn unit(self) -> (f64, f64) {
        match self {
            Heading::PosX => (1.0, 0.0),
            Heading::PosY => (0.0, 1.0),
            Heading::NegX => (-1.0, 0.0),
            Heading::NegY => (0.0, -1.0),
        }
    }

    /// The world-file name (`+x`, `+y`, `-x`, `-y`).
    pub fn name(self) -> &'static str {
        match self {
            Heading::PosX => "+x",
            Heading::PosY => "+y",
            Heading::NegX => "-x",
            Heading::NegY => "-y",
        }
    }

    /// The artifact's name (`POS_X`, ...).
    pub fn artifact_name(self) -> &'static str {
        match self {
            Heading::PosX => "POS_X",
            Heading::PosY => "POS_Y",
            Heading::NegX => "NEG_X",
            Heading::NegY => "NEG_Y",
        }
    }

    /// Parses `+x`, `+y`, `-x`, `-y`, the artifact's `POS_X`... or `east`, `north`, `west`, `south`.
    pub fn from_name(s: &str) -> Option<Heading> {
        Heading::ALL.into_iter().find(|h| {
            h.name() == s
                || h.artifact_name().eq_ignore_ascii_case(s)
                || s.eq_ignore_ascii_case(match h {
                    Heading::PosX => "east",
                    Heading::PosY => "north",
                    Heading::NegX => "west",
                    Heading::NegY => "south",
                })
        })
    }
}

/// An axis-aligned box: the corners `(x0, y0)` (lower left) and `(x1, y1)` (upper right).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    /// A box from its centre and half-extents (the artifact's `Wall(x, y, hx, hy)`).
    pub fn centred(x: f64, y: f64, hx: f64, hy: f64) -> Rect {
        Rect {
            x0: x - hx,
            y0: y - hy,
            x1: x + hx,
            y1: y + hy,
        }
    }

    pub fn centre(&self) -> (f64, f64) {
        ((self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0)
    }

    pub fn half(&self) -> (f64, f64) {
        ((self.x1 - self.x0) / 2.0, (self.y1 - self.y0) / 2.0)
    }

    /// Closed containment, as the artifact's `get_area` tests it.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 && y <= self.y1 && x <= self.x1 && y >= self.y0
    }

    /// Open containment, as the artifact's `Wall.contains_point` tests it.
    pub fn contains_open(&self, x: f64, y: f64) -> bool {
        self.x0 < x && x < self.x1 && self.y0 < y && y < self.y1
    }

    pub fn inflated(&self, r: f64) -> Rect {
        Rect {
            x0: self.x0 - r,
            y0: self.y0 - r,
            x1: self.x1 + r,
            y1: self.y1 + r,
        }
    }
}

/// One rectangle of the corridor map and its corridor's bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Area {
    pub rect: Rect,
    pub top: f64,
    pub bottom: f64,
    pub left: f64,
    pub right: f64,
}

/// Four readings, indexed by [`Heading::index`].
pub type Reading = [f64; 4];

/// A maze: its walls and its corridor map.
#[derive(Clone, Debug, PartialEq)]
pub struct Maze {
    pub walls: Vec<Rect>,
    pub areas: Vec<Area>,
}

/// The artifact's ant radius, by which walls are inflated for the line of sight (`wall_radius`).
pub const ANT_RADIUS: f64 = 0.75;

impl Maze {
    /// The first area containing the point (the artifact's `get_area`).
    pub fn area(&self, x: f64, y: f64) -> Option<&Area> {
        self.areas.iter().find(|a| a.rect.contains(x, y))
    }

    /// The sensor readings at a point, or `None` where the map has none.
    pub fn reading(&self, x: f64, y: f64) -> Option<Reading> {
        if self.areas.is_empty() {
            return self.ray_reading(x, y);
        }
        let a = self.area(x, y)?;
        Some([a.right - x, a.top - y, x - a.left, y - a.bottom])
    }

    /// Without a map: the distance along each axis to the nearest wall box; `None` inside a wall.
    fn ray_reading(&self, x: f64, y: f64) -> Option<Reading> {
        if self.walls.iter().any(|w| w.contains_open(x, y)) {
            return None;
        }
        let mut r = [f64::INFINITY; 4];
        for w in &self.walls {
            let in_y = w.y0 <= y && y <= w.y1;
            let in_x = w.x0 <= x && x <= w.x1;
            if in_y && w.x0 >= x {
                r[0] = r[0].min(w.x0 - x);
            }
            if in_x && w.y0 >= y {
                r[1] = r[1].min(w.y0 - y);
            }
            if in_y && w.x1 <= x {
                r[2] = r[2].min(x - w.x1);
            }
            if in_x && w.y1 <= y {
                r[3] = r[3].min(y - w.y1);
            }
        }
        Some(r)
    }

    /// Whether the segment from `a` to `b` crosses no edge of a wall inflated by the ant's radius
    /// (the artifact's `is_goal_visible`: an edge touched counts as crossed).
    pub fn visible(&self, a: (f64, f64), b: (f64, f64)) -> bool {
        self.walls.iter().all(|w| {
            let w = w.inflated(ANT_RADIUS);
            let (pa, pb, pc, pd) = ((w.x0, w.y1), (w.x0, w.y0), (w.x1, w.y0), (w.x1, w.y1));
            !(intersect(a, b, pa, pb)
                || intersect(a, b, pb, pc)
                || intersect(a, b, pc, pd)
                || intersect(a, b, pd, pa))
        })
    }

    /// The smallest box around every wall.
    pub fn bounds(&self) -> Rect {
        let mut b = Rect {
            x0: f64::INFINITY,
            y0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y1: f64::NEG_INFINITY,
        };
        for w in &self.walls {
            b.x0 = b.x0.min(w.x0);
            b.y0 = b.y0.min(w.y0);
            b.x1 = b.x1.max(w.x1);
            b.y1 = b.y1.max(w.y1);
        }
        if !b.x0.is_finite() {
            return Rect {
                x0: -1.0,
                y0: -1.0,
                x1: 1.0,
                y1: 1.0,
            };
        }
        b
    }
}

/// 0 collinear, 1 clockwise, 2 counter-clockwise.
fn orientation(p: (f64, f64), q: (f64, f64), r: (f64, f64)) -> u8 {
    let v = (q.1 - p.1) * (r.0 - q.0) - (q.0 - p.0) * (r.1 - q.1);
    if v > 0.0 {
        1
    } else if v < 0.0 {
        2
    } else {
        0
    }
}

/// Whether `q` lies in the bounding box of `p` and `r` (for collinear points).
fn on_segment(p: (f64, f64), q: (f64, f64), r: (f64, f64)) -> bool {
    q.0 <= p.0.max(r.0) && q.0 >= p.0.min(r.0) && q.1 <= p.1.max(r.1) && q.1 >= p.1.min(r.1)
}

/// Whether the segments `p1 q1` and `p2 q2` intersect (touching counts).
pub fn intersect(p1: (f64, f64), q1: (f64, f64), p2: (f64, f64), q2: (f64, f64)) -> bool {
    let o1 = orientation(p1, q1, p2);
    let o2 = orientation(p1, q1, q2);
    let o3 = orientation(p2, q2, p1);
    let o4 = orientation(p2, q2, q1);
    (o1 != o2 && o3 != o4)
        || (o1 == 0 && on_segment(p1, p2, q1))
        || (o2 == 0 && on_segment(p1, q2, q1))
        || (o3 == 0 && on_segment(p2, p1, q2))
        || (o4 == 0 && on_segment(p2, q1, q2))
}

/// The thresholds and probe sizes a maze's predicates use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensing {
    /// `frontIsClear()`: the reading ahead is at least this (1.5 in search, 1.2 in evaluation).
    pub front: f64,
    /// `leftIsClear()` / `rightIsClear()`: the side probes' threshold.
    pub side: f64,
    /// The probes' sideways offset and their offset along the heading (`box_size`).
    pub probe: (f64, f64),
    /// `present(goal)`: closer than this to the goal...
    pub goal_reach: f64,
    /// ... or the goal in sight and closer than this.
    pub goal_sight: f64,
}

/// The artifact's `goal_threshold`.
pub const GOAL_REACH: f64 = 0.5;
/// The artifact's `goal_detection_threshold`.
pub const GOAL_SIGHT: f64 = 4.0;

/// The predicates in one state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Percept {
    pub front: bool,
    pub left: bool,
    pub right: bool,
}

/// Where the side probes of one side are: rear, centre, top (front).
pub fn probes(x: f64, y: f64, h: Heading, side: Heading, probe: (f64, f64)) -> [(f64, f64); 3] {
    let (sx, sy) = side.unit();
    let (hx, hy) = h.unit();
    let base = (x + probe.0 * sx, y + probe.0 * sy);
    [
        (base.0 - probe.1 * hx, base.1 - probe.1 * hy),
        base,
        (base.0 + probe.1 * hx, base.1 + probe.1 * hy),
    ]
}

impl Maze {
    /// `frontIsClear()`, `leftIsClear()`, `rightIsClear()` at `(x, y)` heading `h`, as the
    /// artifact computes them. Where the map has no reading at the robot, all three are false
    /// (the artifact stops with an assertion there).
    pub fn percept(&self, x: f64, y: f64, h: Heading, s: &Sensing) -> Percept {
        let Some(here) = self.reading(x, y) else {
            return Percept::default();
        };
        Percept {
            front: here[h.index()] >= s.front,
            left: self.side_clear(x, y, h, h.left(), s),
            right: self.side_clear(x, y, h, h.right(), s),
        }
    }

    /// The artifact's `direction_is_clear`: the rear probe decides when it has a reading (strictly
    /// above the threshold); otherwise the front and centre probes must both have readings at
    /// least the threshold. A reading of exactly 0 counts as none (Python's truthiness).
    fn side_clear(&self, x: f64, y: f64, h: Heading, side: Heading, s: &Sensing) -> bool {
        let [rear, centre, top] = probes(x, y, h, side, s.probe);
        let read = |p: (f64, f64)| {
            self.reading(p.0, p.1)
                .map(|r| r[side.index()])
                .filter(|v| *v != 0.0)
        };
        match read(rear) {
            Some(v) => v > s.side,
            None => {
                matches!((read(top), read(centre)), (Some(t), Some(c)) if t >= s.side && c >= s.side)
            }
        }
    }

    /// `present(goal)` (without the artifact's heading latch, which only ever sets where this is
    /// already true, and the run stops there).
    pub fn goal_present(&self, p: (f64, f64), goal: (f64, f64), s: &Sensing) -> bool {
        let d = ((p.0 - goal.0).powi(2) + (p.1 - goal.1).powi(2)).sqrt();
        d < s.goal_reach || (d < s.goal_sight && self.visible(p, goal))
    }
}
