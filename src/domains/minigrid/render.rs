//! Drawing MiniGrid states: text for the terminal (optionally in colour), SVG (optionally animated
//! with SMIL) for a browser.

use super::world::{Cell, Colour, Kind, World};
use crate::domains::geom::Dir;
use std::fmt::Write as _;

fn agent_glyph(d: Dir) -> &'static str {
    match d {
        Dir::North => "^^",
        Dir::East => ">>",
        Dir::South => "vv",
        Dir::West => "<<",
    }
}

fn ansi(c: Colour) -> &'static str {
    match c {
        Colour::Red => "31",
        Colour::Green => "32",
        Colour::Blue => "34",
        Colour::Purple => "35",
        Colour::Yellow => "33",
        Colour::Grey => "90",
    }
}

/// The state as text, two characters per cell in the world-file notation (`##` wall, `..` empty,
/// `GG` goal, `~~` lava, `Ly` a locked yellow door, ...), the agent as `^^ >> vv <<`; then a line
/// that describes the agent. With `colour`, coloured objects, the goal, lava and the agent are drawn
/// with ANSI colours.
pub fn ascii(world: &World, colour: bool) -> String {
    let (ar, ac, facing) = world.agent();
    let mut out = String::with_capacity((world.cols() * 2 + 12) * world.rows() + 64);
    for r in 0..world.rows() {
        for c in 0..world.cols() {
            let cell = world.get(r, c);
            let (text, paint): (String, Option<&str>) = if (r, c) == (ar, ac) {
                (agent_glyph(facing).to_string(), Some("1;31"))
            } else {
                let code: String = cell.code().iter().collect();
                let paint = match cell.kind {
                    Kind::Empty | Kind::Wall => None,
                    Kind::Goal => Some("32"),
                    Kind::Lava => Some("91"),
                    _ => Some(ansi(cell.colour)),
                };
                (code, paint)
            };
            match (colour, paint) {
                (true, Some(p)) => {
                    let _ = write!(out, "\x1b[{p}m{text}\x1b[0m");
                }
                _ => out.push_str(&text),
            }
        }
        out.push('\n');
    }
    let under = world.get(ar, ac);
    let _ = write!(out, "agent at ({ar}, {ac}) facing {facing}");
    if under.kind != Kind::Empty {
        let _ = write!(out, " on the {}", under.kind.name());
    }
    match world.carrying() {
        Some(item) => {
            let _ = writeln!(
                out,
                ", carrying a {} {}",
                item.colour.name(),
                item.kind.name()
            );
        }
        None => out.push_str(", carrying nothing\n"),
    }
    out
}

const CELL: usize = 32;
const FLOOR_FILL: &str = "#1e1e1e";
const GRID_STROKE: &str = "#3a3a3a";
const WALL_FILL: &str = "#7f7f7f";
const GOAL_FILL: &str = "#3cb44b";
const LAVA_FILL: &str = "#ff8c1a";
const AGENT_FILL: &str = "#e03c3c";

fn draw_cell(out: &mut String, cell: Cell, r: usize, c: usize) {
    let (x, y) = (c * CELL, r * CELL);
    let rgb = cell.colour.rgb();
    let (cx, cy) = (x + CELL / 2, y + CELL / 2);
    let _ = match cell.kind {
        Kind::Empty => Ok(()),
        Kind::Wall => write!(
            out,
            r#"<rect x="{x}" y="{y}" width="{CELL}" height="{CELL}" fill="{WALL_FILL}"/>"#
        ),
        Kind::Goal => write!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="{GOAL_FILL}"/>"#,
            x + 1,
            y + 1,
            CELL - 2,
            CELL - 2
        ),
        Kind::Lava => write!(
            out,
            r##"<rect x="{x}" y="{y}" width="{CELL}" height="{CELL}" fill="{LAVA_FILL}"/><path d="M{} {} q4 -4 8 0 t8 0 t8 0" stroke="#222" fill="none"/>"##,
            x + 4,
            cy
        ),
        Kind::ClosedDoor => write!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{rgb}" stroke-width="2"/><circle cx="{}" cy="{cy}" r="2" fill="{rgb}"/>"#,
            x + 2,
            y + 2,
            CELL - 4,
            CELL - 4,
            x + CELL * 3 / 4
        ),
        Kind::LockedDoor => write!(
            out,
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="{rgb}" stroke="{rgb}" stroke-width="2"/><rect x="{}" y="{}" width="6" height="3" fill="#1e1e1e"/>"##,
            x + 2,
            y + 2,
            CELL - 4,
            CELL - 4,
            x + CELL * 3 / 4 - 3,
            cy - 1
        ),
        Kind::OpenDoor => write!(
            out,
            r#"<rect x="{}" y="{}" width="4" height="{}" fill="none" stroke="{rgb}" stroke-width="2"/>"#,
            x + CELL - 6,
            y + 2,
            CELL - 4
        ),
        Kind::Key => write!(
            out,
            r#"<circle cx="{}" cy="{}" r="5" fill="none" stroke="{rgb}" stroke-width="3"/><rect x="{}" y="{}" width="4" height="14" fill="{rgb}"/><rect x="{}" y="{}" width="5" height="3" fill="{rgb}"/>"#,
            cx,
            y + 9,
            cx - 2,
            y + 13,
            cx + 2,
            y + 22
        ),
        Kind::Ball => write!(
            out,
            r#"<circle cx="{cx}" cy="{cy}" r="{}" fill="{rgb}"/>"#,
            CELL * 3 / 10
        ),
        Kind::Box => write!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{rgb}" stroke-width="3"/><line x1="{}" y1="{cy}" x2="{}" y2="{cy}" stroke="{rgb}" stroke-width="2"/>"#,
            x + 5,
            y + 5,
            CELL - 10,
            CELL - 10,
            x + 5,
            x + CELL - 5
        ),
    };
}

fn agent_shape(out: &mut String) {
    let h = (CELL / 2) as i64 - 5;
    let _ = write!(
        out,
        r#"<polygon points="0,{} {},{} {},{}" fill="{AGENT_FILL}"/>"#,
        -h,
        h * 3 / 4,
        h,
        -h * 3 / 4,
        h,
    );
}

fn agent_pos(w: &World) -> (usize, usize, usize) {
    let (r, c, d) = w.agent();
    (c * CELL + CELL / 2, r * CELL + CELL / 2, d.index() * 90)
}

fn fmt_time(t: f64) -> String {
    let s = format!("{t:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() {
        "0".into()
    } else {
        s.to_string()
    }
}

/// Seconds between two of `n` frames in the animated SVG: 0.3 s, faster for runs of more than
/// 200 frames (about a minute in all).
pub fn frame_seconds(n: usize) -> f64 {
    if n <= 200 {
        0.3
    } else {
        60.0 / n as f64
    }
}

/// A standalone SVG document. Without `animate` it shows the last frame; with `animate` it plays all
/// frames in a loop (discrete keyframes of the agent and of every cell that changes), about 0.3 s per
/// frame (faster for long runs, about a minute at most), holding the last frame for a second. What
/// the agent carries is drawn small in its cell.
pub fn svg(frames: &[World], animate: bool) -> String {
    let Some(last) = frames.last() else {
        return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"0\" height=\"0\"/>\n"
            .to_string();
    };
    let frames: &[World] = if animate {
        frames
    } else {
        std::slice::from_ref(last)
    };
    let first = frames.first().unwrap_or(last);
    let (rows, cols) = (first.rows(), first.cols());
    let (width, height) = (cols * CELL, rows * CELL);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    if let Some(t) = first.task {
        let _ = writeln!(out, "<title>MiniGrid: {}</title>", t.name());
    }
    let _ = writeln!(
        out,
        r#"<rect x="0" y="0" width="{width}" height="{height}" fill="{FLOOR_FILL}"/>"#
    );
    let _ = write!(out, r#"<g stroke="{GRID_STROKE}" stroke-width="1">"#);
    for c in 1..cols {
        let x = c * CELL;
        let _ = write!(out, r#"<line x1="{x}" y1="0" x2="{x}" y2="{height}"/>"#);
    }
    for r in 1..rows {
        let y = r * CELL;
        let _ = write!(out, r#"<line x1="0" y1="{y}" x2="{width}" y2="{y}"/>"#);
    }
    out.push_str("</g>\n");

    let n = frames.len();
    let dt = frame_seconds(n);
    let dur = n as f64 * dt + 1.0;
    let key = |i: usize| fmt_time(i as f64 * dt / dur);
    let dur_s = fmt_time(dur);
    // Shown during frames start..end (end exclusive) of n.
    let shown = |out: &mut String, start: usize, end: usize, draw: &dyn Fn(&mut String)| {
        if start == 0 && end == n {
            draw(out);
            return;
        }
        let (values, times) = if start == 0 {
            ("visible;hidden".to_string(), format!("0;{}", key(end)))
        } else if end == n {
            ("hidden;visible".to_string(), format!("0;{}", key(start)))
        } else {
            (
                "hidden;visible;hidden".to_string(),
                format!("0;{};{}", key(start), key(end)),
            )
        };
        let initial = if start == 0 { "visible" } else { "hidden" };
        let _ = write!(
            out,
            r#"<g visibility="{initial}"><animate attributeName="visibility" values="{values}" keyTimes="{times}" dur="{dur_s}s" calcMode="discrete" repeatCount="indefinite"/>"#
        );
        draw(out);
        out.push_str("</g>");
    };
    for r in 0..rows {
        for c in 0..cols {
            let mut start = 0usize;
            let mut current = frames.first().map(|w| w.get(r, c));
            for i in 1..=n {
                let next = frames.get(i).map(|w| w.get(r, c));
                if next == current {
                    continue;
                }
                if let Some(cell) = current {
                    if cell.kind != Kind::Empty {
                        shown(&mut out, start, i, &|o: &mut String| {
                            draw_cell(o, cell, r, c)
                        });
                    }
                }
                start = i;
                current = next;
            }
        }
        out.push('\n');
    }

    // The agent.
    let (x0, y0, a0) = agent_pos(first);
    let _ = write!(out, r#"<g transform="translate({x0},{y0})">"#);
    let mut pos_values = Vec::new();
    let mut pos_times = Vec::new();
    let mut rot_values = Vec::new();
    let mut rot_times = Vec::new();
    let (mut last_pos, mut last_rot) = (None, None);
    for (i, w) in frames.iter().enumerate() {
        let (x, y, a) = agent_pos(w);
        if last_pos != Some((x, y)) {
            pos_values.push(format!("{x},{y}"));
            pos_times.push(key(i));
            last_pos = Some((x, y));
        }
        if last_rot != Some(a) {
            rot_values.push(a.to_string());
            rot_times.push(key(i));
            last_rot = Some(a);
        }
    }
    if pos_values.len() > 1 {
        let _ = write!(
            out,
            r#"<animateTransform attributeName="transform" type="translate" values="{}" keyTimes="{}" dur="{dur_s}s" calcMode="discrete" repeatCount="indefinite"/>"#,
            pos_values.join(";"),
            pos_times.join(";")
        );
    }
    // What the agent carries, in runs of frames.
    let mut start = 0usize;
    let mut current = frames.first().map(World::carrying);
    for i in 1..=n {
        let next = frames.get(i).map(World::carrying);
        if next == current {
            continue;
        }
        if let Some(Some(item)) = current {
            shown(&mut out, start, i, &|o: &mut String| {
                let _ = write!(
                    o,
                    r##"<circle cx="8" cy="8" r="5" fill="{}" stroke="#fff" stroke-width="1"/>"##,
                    item.colour.rgb()
                );
            });
        }
        start = i;
        current = next;
    }
    let _ = write!(out, r#"<g transform="rotate({a0})">"#);
    if rot_values.len() > 1 {
        let _ = write!(
            out,
            r#"<animateTransform attributeName="transform" type="rotate" values="{}" keyTimes="{}" dur="{dur_s}s" calcMode="discrete" repeatCount="indefinite"/>"#,
            rot_values.join(";"),
            rot_times.join(";")
        );
    }
    agent_shape(&mut out);
    out.push_str("</g></g>\n</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Domain;
    use crate::domains::minigrid::{MiniGrid, Task, MINIGRID};
    use crate::span::FileId;

    fn world(text: &str) -> World {
        World::parse(text, FileId(0)).unwrap_or_else(|e| panic!("{e:?}"))
    }

    fn balanced(svg: &str) -> bool {
        let open = svg.matches("<g ").count() + svg.matches("<g>").count();
        open == svg.matches("</g>").count()
            && svg.starts_with("<svg ")
            && svg.trim_end().ends_with("</svg>")
    }

    const ROOM: &str = "agent 1 1 east\ncarrying key yellow\ngrid\n##########\n##..LyGG##\n##~~Ab..##\n##########\n";

    #[test]
    fn ascii_draws_cells_and_agent() {
        let w = world(ROOM);
        assert_eq!(
            ascii(&w, false),
            "##########\n##>>LyGG##\n##~~Ab..##\n##########\nagent at (1, 1) facing east, carrying a yellow key\n"
        );
        let coloured = ascii(&w, true);
        assert!(coloured.contains("\x1b[33mLy\x1b[0m"), "{coloured:?}");
        assert!(coloured.contains("\x1b[34mAb\x1b[0m"), "{coloured:?}");
        let mut on_goal = w.clone();
        on_goal.set_agent(1, 3, Dir::South);
        on_goal.set_carrying(None);
        assert!(ascii(&on_goal, false)
            .ends_with("agent at (1, 3) facing south on the goal, carrying nothing\n"));
    }

    #[test]
    fn static_svg_shows_the_last_frame() {
        let w = world(ROOM);
        let s = svg(std::slice::from_ref(&w), false);
        assert!(balanced(&s), "{s}");
        assert!(!s.contains("<animate"));
        // Background, 14 walls, lava, goal, locked door (and its keyhole).
        assert_eq!(s.matches("<rect").count(), 1 + 14 + 1 + 1 + 2, "{s}");
        assert!(s.contains("translate(48,48)") && s.contains("rotate(90)"));
        assert!(svg(&[], true).starts_with("<svg"));
    }

    #[test]
    fn animated_svg_follows_the_trajectory() {
        let text = "agent 1 1 east\ngrid\n############\n##..Ky....##\n##........##\n############\n";
        let mut m = MiniGrid::new(Task::UnlockPickup);
        m.set_recording(true);
        m.reset_state(&world(text));
        let key = MINIGRID.object_id("key").unwrap_or(0);
        for s in ["pickup", "move", "move", "turnRight"] {
            m.skill(MINIGRID.skill_id(s).unwrap_or(0), &[key]);
        }
        assert_eq!(m.frames().len(), 5);
        let s = svg(m.frames(), true);
        assert!(balanced(&s), "{s}");
        assert!(
            s.contains(r#"type="translate" values="48,48;80,48;112,48""#),
            "{s}"
        );
        assert!(s.contains(r#"type="rotate" values="90;180""#), "{s}");
        // The key leaves its cell after frame 1 and is carried from then on.
        assert!(s.contains(r#"values="visible;hidden""#), "{s}");
        assert!(s.contains(r#"values="hidden;visible""#), "{s}");
        assert!(s.contains("<title>MiniGrid: unlockPickup</title>"));
    }
}
