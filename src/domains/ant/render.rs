//! Drawing ant episodes: the maze as text for the terminal, and SVG (animated with SMIL) for a
//! browser — the walls, the corridor map, the goal and its sight range, the trajectory, the robot
//! with its heading, its front reach and its side probes.

use super::maze::{probes, Heading};
use super::{Ant, Frame};
use std::fmt::Write as _;

/// Metres per character: columns, rows (a character is about twice as tall as wide).
const COL_M: f64 = 0.5;
const ROW_M: f64 = 1.0;

/// The character grid of a maze: its size, and where a point falls.
struct Grid {
    x0: f64,
    y1: f64,
    cols: usize,
    rows: usize,
}

impl Grid {
    fn of(ant: &Ant) -> Grid {
        let b = ant.maze().bounds();
        Grid {
            x0: b.x0,
            y1: b.y1,
            cols: (((b.x1 - b.x0) / COL_M).ceil() as usize).clamp(1, 400),
            rows: (((b.y1 - b.y0) / ROW_M).ceil() as usize).clamp(1, 400),
        }
    }

    fn cell(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let c = ((x - self.x0) / COL_M).floor();
        let r = ((self.y1 - y) / ROW_M).floor();
        (c >= 0.0 && r >= 0.0 && (c as usize) < self.cols && (r as usize) < self.rows)
            .then_some((r as usize, c as usize))
    }

    /// The walls (`#`) and the free space (`.`).
    fn base(&self, ant: &Ant) -> Vec<Vec<char>> {
        let mut grid = vec![vec!['.'; self.cols]; self.rows];
        for w in &ant.maze().walls {
            // Only the cells whose centre the wall covers.
            let c0 = (((w.x0 - self.x0) / COL_M - 0.5).ceil().max(0.0)) as usize;
            let c1 = (((w.x1 - self.x0) / COL_M - 0.5).floor()).min(self.cols as f64 - 1.0);
            let r0 = (((self.y1 - w.y1) / ROW_M - 0.5).ceil().max(0.0)) as usize;
            let r1 = (((self.y1 - w.y0) / ROW_M - 0.5).floor()).min(self.rows as f64 - 1.0);
            if c1 < 0.0 || r1 < 0.0 {
                continue;
            }
            for row in grid.iter_mut().take(r1 as usize + 1).skip(r0) {
                for ch in row.iter_mut().take(c1 as usize + 1).skip(c0) {
                    *ch = '#';
                }
            }
        }
        grid
    }
}

/// The maze as text after `frames` (the last is the current state): `#` walls, `*` where the
/// robot has been, `G` the goal, the robot as an arrow of its heading; below, the moves, the
/// position and the predicates.
pub fn ascii(ant: &Ant, frames: &[Frame]) -> String {
    let g = Grid::of(ant);
    let mut grid = g.base(ant);
    for f in frames {
        if let Some((r, c)) = g.cell(f.x, f.y) {
            grid[r][c] = '*';
        }
    }
    let now = frames.last().copied().unwrap_or_else(|| ant.frame());
    picture(ant, &g, &grid, now)
}

/// One picture per entry of `at` (indices into `frames`, increasing): the maze after that frame.
/// The grid is drawn once and the trail added as the frames go.
pub fn ascii_at(ant: &Ant, frames: &[Frame], at: &[usize]) -> Vec<String> {
    let g = Grid::of(ant);
    let mut grid = g.base(ant);
    let mut out = Vec::with_capacity(at.len());
    let mut next = 0;
    for &k in at {
        for f in frames.iter().take(k + 1).skip(next) {
            if let Some((r, c)) = g.cell(f.x, f.y) {
                grid[r][c] = '*';
            }
        }
        next = next.max(k + 1);
        if let Some(&now) = frames.get(k) {
            out.push(picture(ant, &g, &grid, now));
        }
    }
    out
}

fn picture(ant: &Ant, g: &Grid, grid: &[Vec<char>], now: Frame) -> String {
    let mut grid = grid.to_vec();
    let goal = ant.goal();
    if let Some((r, c)) = g.cell(goal.0, goal.1) {
        grid[r][c] = 'G';
    }
    if let Some((r, c)) = g.cell(now.x, now.y) {
        grid[r][c] = match now.heading {
            Heading::PosX => '>',
            Heading::PosY => '^',
            Heading::NegX => '<',
            Heading::NegY => 'v',
        };
    }
    let mut s = String::new();
    for row in grid {
        s.extend(row);
        s.push('\n');
    }
    let p = ant.maze().percept(now.x, now.y, now.heading, ant.sensing());
    let _ = writeln!(
        s,
        "moves {}  at ({:.2}, {:.2}) heading {}  front {} left {} right {}  goal {}",
        now.moves,
        now.x,
        now.y,
        now.heading.name(),
        p.front,
        p.left,
        p.right,
        now.reached
    );
    s
}

/// Pixels per metre.
const SCALE: f64 = 24.0;
/// Seconds of animation per recorded frame (a planar move is 0.05 s, a quadruped's 0.15 s: the
/// animation runs 2.5 or 7.5 times faster).
const FRAME_S: f64 = 0.02;

/// Seconds between two of `n` frames in the animated SVG (the trajectory takes `n * FRAME_S`).
pub fn frame_seconds(n: usize) -> f64 {
    if n > 1 {
        n as f64 * FRAME_S / (n - 1) as f64
    } else {
        FRAME_S
    }
}

/// A standalone SVG document of the episode. Without `animate` it shows the last state (the
/// probes coloured green where they read clear); with `animate` the robot follows the recorded
/// trajectory, its heading and probes turning with it, and holds the last frame for a second.
pub fn svg(ant: &Ant, frames: &[Frame], animate: bool) -> String {
    let b = ant.maze().bounds();
    let (w, h) = ((b.x1 - b.x0) * SCALE, (b.y1 - b.y0) * SCALE);
    let px = |x: f64| (x - b.x0) * SCALE;
    let py = |y: f64| (b.y1 - y) * SCALE;
    let mut s = String::new();
    let legged = frames.iter().any(|f| f.posture.is_some()) || ant.frame().posture.is_some();
    let total = h + 20.0 + if legged { PANEL_H } else { 0.0 };
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{total:.0}" viewBox="0 0 {w:.1} {total:.1}">"#
    );
    let _ = writeln!(s, r##"<rect width="100%" height="100%" fill="#fafafa"/>"##);
    for a in &ant.maze().areas {
        let r = a.rect;
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#c8d6e5" stroke-dasharray="3 3"/>"##,
            px(r.x0),
            py(r.y1),
            (r.x1 - r.x0) * SCALE,
            (r.y1 - r.y0) * SCALE
        );
    }
    for wall in &ant.maze().walls {
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#4a4a4a"/>"##,
            px(wall.x0),
            py(wall.y1),
            (wall.x1 - wall.x0) * SCALE,
            (wall.y1 - wall.y0) * SCALE
        );
    }
    let sensing = ant.sensing();
    let g = ant.goal();
    let _ = writeln!(
        s,
        r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="none" stroke="#2e8b57" stroke-dasharray="6 4"/>"##,
        px(g.0),
        py(g.1),
        sensing.goal_sight * SCALE
    );
    let _ = writeln!(
        s,
        r##"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="#2e8b57"/>"##,
        px(g.0),
        py(g.1),
        sensing.goal_reach * SCALE
    );
    let st = ant.start();
    let _ = writeln!(
        s,
        r##"<circle cx="{:.1}" cy="{:.1}" r="4" fill="none" stroke="#888"/>"##,
        px(st.0),
        py(st.1)
    );
    if frames.len() > 1 {
        let mut pts = String::new();
        for f in frames {
            let _ = write!(pts, "{:.1},{:.1} ", px(f.x), py(f.y));
        }
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#1f6fd1" stroke-width="1.5"/>"##,
            pts.trim_end()
        );
    }
    let now = frames.last().copied().unwrap_or_else(|| ant.frame());
    // The robot, drawn at the origin heading +x, moved and turned into place.
    let p = ant.maze().percept(now.x, now.y, now.heading, sensing);
    let r = super::maze::ANT_RADIUS * SCALE;
    let colour = |clear: bool| {
        if animate {
            "#999"
        } else if clear {
            "#2ca02c"
        } else {
            "#d62728"
        }
    };
    let mut robot = String::new();
    let _ = writeln!(
        robot,
        r##"<circle r="{r:.1}" fill="#f4a62a" fill-opacity="0.8" stroke="#8a5a00"/>"##
    );
    let _ = writeln!(
        robot,
        r##"<line x1="0" y1="0" x2="{:.1}" y2="0" stroke="{}" stroke-width="2"/>"##,
        sensing.front * SCALE,
        colour(p.front)
    );
    for (side, clear) in [(Heading::PosY, p.left), (Heading::NegY, p.right)] {
        // In the robot's frame heading +x: left is +y (up in the world, -y in SVG).
        for (x, y) in probes(0.0, 0.0, Heading::PosX, side, sensing.probe) {
            let _ = writeln!(
                robot,
                r##"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{}"/>"##,
                x * SCALE,
                -y * SCALE,
                colour(clear)
            );
        }
    }
    let angle = |h: Heading| -> f64 {
        match h {
            Heading::PosX => 0.0,
            Heading::PosY => -90.0,
            Heading::NegX => 180.0,
            Heading::NegY => 90.0,
        }
    };
    if animate && frames.len() > 1 {
        let dur = frames.len() as f64 * FRAME_S + 1.0;
        let hold = (frames.len() as f64 * FRAME_S) / dur;
        let mut keys = String::new();
        let mut moves = String::new();
        let mut turns = String::new();
        for (k, f) in frames.iter().enumerate() {
            let t = k as f64 / (frames.len() - 1) as f64 * hold;
            let _ = write!(keys, "{t:.5};");
            let _ = write!(moves, "{:.1} {:.1};", px(f.x), py(f.y));
            let _ = write!(turns, "{};", angle(f.heading));
        }
        keys.push('1');
        let _ = write!(moves, "{:.1} {:.1}", px(now.x), py(now.y));
        let _ = write!(turns, "{}", angle(now.heading));
        let _ = writeln!(
            s,
            r#"<g><animateTransform attributeName="transform" type="translate" values="{moves}" keyTimes="{keys}" dur="{dur:.2}s" fill="freeze"/>"#
        );
        let _ = writeln!(
            s,
            r#"<g><animateTransform attributeName="transform" type="rotate" calcMode="discrete" values="{turns}" keyTimes="{keys}" dur="{dur:.2}s" fill="freeze"/>"#
        );
        s.push_str(&robot);
        s.push_str("</g></g>\n");
    } else {
        let _ = writeln!(
            s,
            r#"<g transform="translate({:.1} {:.1}) rotate({})">"#,
            px(now.x),
            py(now.y),
            angle(now.heading)
        );
        s.push_str(&robot);
        s.push_str("</g>\n");
    }
    let _ = writeln!(
        s,
        r##"<text x="4" y="{:.1}" font-family="monospace" font-size="12" fill="#333">{} · moves {} · goal {}</text>"##,
        h + 15.0,
        ant.task().name(),
        now.moves,
        if now.reached {
            "reached"
        } else {
            "not reached"
        }
    );
    if legged {
        legs_view(&mut s, frames, now, animate, w.min(PANEL_W), h + 20.0);
    }
    s.push_str("</svg>\n");
    s
}

/// The 3-D view's panel under the maze: its height, and its width at most [px].
const PANEL_H: f64 = 200.0;
const PANEL_W: f64 = 300.0;
/// Pixels per metre in the 3-D view, and the camera's elevation above the floor [rad]; the camera
/// looks along +y at the torso.
const VIEW_SCALE: f64 = 80.0;
const ELEVATION: f64 = 30.0 * std::f64::consts::PI / 180.0;
/// At most this many key frames of the legs in an animated 3-D view.
const LEG_KEYS: usize = 1500;

/// The quadruped seen from −y, 30° above the floor, following its torso: the floor under it, the
/// legs' shadows, the legs (hip, knee, foot) and the torso; animated with the trajectory.
fn legs_view(s: &mut String, frames: &[Frame], now: Frame, animate: bool, w: f64, top: f64) {
    let Some(pose) = now.posture else {
        return;
    };
    let (cx, ground) = (w / 2.0, top + PANEL_H - 70.0);
    let (sin, cos) = ELEVATION.sin_cos();
    // A point relative to the torso's (x, y), as drawn.
    let project = |f: &Frame, p: [f32; 3]| -> (f64, f64) {
        let (dx, dy, z) = (
            f64::from(p[0]) - f.x,
            f64::from(p[1]) - f.y,
            f64::from(p[2]),
        );
        (
            cx + dx * VIEW_SCALE,
            ground - (z * cos + dy * sin) * VIEW_SCALE,
        )
    };
    let leg_points = |f: &Frame, pose: &super::quadruped::Posture, k: usize, shadow: bool| {
        let torso = [f.x as f32, f.y as f32, if shadow { 0.0 } else { pose.z }];
        let mut pts = String::new();
        for p in std::iter::once(torso).chain(pose.legs[k]) {
            let p = if shadow { [p[0], p[1], 0.0] } else { p };
            let (u, v) = project(f, p);
            let _ = write!(pts, "{u:.1},{v:.1} ");
        }
        pts.trim_end().to_string()
    };
    let _ = writeln!(
        s,
        r##"<rect x="0" y="{top:.1}" width="{w:.1}" height="{PANEL_H:.1}" fill="#f0f0f0" stroke="#ccc"/>"##
    );
    // The floor around the torso: a square of 2.4 m with lines every 0.4 m.
    for i in -3..=3 {
        let d = f64::from(i) * 0.4;
        let (a, b) = (
            project(&now, [(now.x + d) as f32, (now.y - 1.2) as f32, 0.0]),
            project(&now, [(now.x + d) as f32, (now.y + 1.2) as f32, 0.0]),
        );
        let (c, e) = (
            project(&now, [(now.x - 1.2) as f32, (now.y + d) as f32, 0.0]),
            project(&now, [(now.x + 1.2) as f32, (now.y + d) as f32, 0.0]),
        );
        for ((x1, y1), (x2, y2)) in [(a, b), (c, e)] {
            let _ = writeln!(
                s,
                r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#d4d4d4"/>"##
            );
        }
    }
    // Key frames of the animation: every frame's time as the trajectory's, at most LEG_KEYS.
    let posed: Vec<(usize, &Frame)> = frames
        .iter()
        .enumerate()
        .filter(|(_, f)| f.posture.is_some())
        .collect();
    let animated = animate && frames.len() > 1 && posed.len() > 1;
    let stride = posed.len().div_ceil(LEG_KEYS).max(1);
    let keys: Vec<(usize, &Frame)> = posed.iter().copied().step_by(stride).collect();
    let dur = frames.len() as f64 * FRAME_S + 1.0;
    let hold = (frames.len() as f64 * FRAME_S) / dur;
    let times: String = keys
        .iter()
        .map(|(k, _)| format!("{:.5}", *k as f64 / (frames.len() - 1).max(1) as f64 * hold))
        .chain(std::iter::once("1".to_string()))
        .collect::<Vec<_>>()
        .join(";");
    let animation = |s: &mut String, attr: &str, value: &dyn Fn(&Frame) -> String| {
        if !animated {
            return;
        }
        let values: Vec<String> = keys
            .iter()
            .map(|(_, f)| value(f))
            .chain(std::iter::once(value(&now)))
            .collect();
        let _ = write!(
            s,
            r#"<animate attributeName="{attr}" calcMode="discrete" values="{}" keyTimes="{times}" dur="{dur:.2}s" fill="freeze"/>"#,
            values.join(";")
        );
    };
    // The legs behind the torso (away from the camera) first, then the torso, then the others.
    let behind = |k: usize| pose.legs[k][0][1] as f64 > now.y;
    let draw_leg = |s: &mut String, k: usize, shadow: bool| {
        let style = if shadow {
            r##"stroke="#000" stroke-opacity="0.12" stroke-width="10""##
        } else {
            r##"stroke="#b07818" stroke-width="11""##
        };
        let _ = write!(
            s,
            r#"<polyline points="{}" fill="none" {style} stroke-linecap="round" stroke-linejoin="round">"#,
            leg_points(&now, &pose, k, shadow)
        );
        animation(s, "points", &|f: &Frame| match &f.posture {
            Some(p) => leg_points(f, p, k, shadow),
            None => String::new(),
        });
        s.push_str("</polyline>\n");
    };
    for k in 0..4 {
        draw_leg(s, k, true);
    }
    for k in (0..4).filter(|&k| behind(k)) {
        draw_leg(s, k, false);
    }
    let torso_y = |f: &Frame| {
        let z = f.posture.map_or(0.0, |p| p.z);
        format!("{:.1}", project(f, [f.x as f32, f.y as f32, z]).1)
    };
    let _ = write!(
        s,
        r##"<circle cx="{cx:.1}" cy="{}" r="{:.1}" fill="#f4a62a" stroke="#8a5a00">"##,
        torso_y(&now),
        f64::from(super::quadruped::TORSO_R) * VIEW_SCALE
    );
    animation(s, "cy", &torso_y);
    s.push_str("</circle>\n");
    for k in (0..4).filter(|&k| !behind(k)) {
        draw_leg(s, k, false);
    }
    let _ = writeln!(
        s,
        r##"<text x="4" y="{:.1}" font-family="monospace" font-size="11" fill="#555">quadruped from -y, 30° up; 0.4 m squares</text>"##,
        top + PANEL_H - 6.0
    );
}
