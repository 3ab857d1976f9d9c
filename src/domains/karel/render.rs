//! Drawing Karel states: text for the terminal, SVG (optionally animated with SMIL) for a browser.

use super::world::{Dir, World};
use std::fmt::Write as _;

fn hero_glyph(d: Dir) -> char {
    match d {
        Dir::North => '^',
        Dir::East => '>',
        Dir::South => 'v',
        Dir::West => '<',
    }
}

fn count_char(n: u32) -> char {
    match n {
        0 => ' ',
        1..=9 => char::from(b'0' + n as u8),
        _ => '+',
    }
}

/// The state as text, two characters per cell: `##` wall, `. ` empty, `3 ` three markers (`+` for ten or
/// more), the hero as `^ > v <` followed by the count of markers under it; then a line that describes
/// the hero.
pub fn ascii(world: &World) -> String {
    let (hr, hc, facing) = world.hero();
    let mut out = String::with_capacity((world.cols() * 2 + 1) * world.rows() + 64);
    for r in 0..world.rows() {
        let mut line = String::with_capacity(world.cols() * 2);
        for c in 0..world.cols() {
            let n = world.markers(r, c);
            if (r, c) == (hr, hc) {
                line.push(hero_glyph(facing));
                line.push(count_char(n));
            } else if world.is_wall(r, c) {
                line.push_str("##");
            } else if n == 0 {
                line.push_str(". ");
            } else {
                line.push(count_char(n));
                line.push(' ');
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    let here = world.markers(hr, hc);
    let _ = writeln!(
        out,
        "hero at ({hr}, {hc}) facing {facing}, {here} marker{} here",
        if here == 1 { "" } else { "s" }
    );
    out
}

const CELL: usize = 32;
const WALL_FILL: &str = "#44475a";
const FLOOR_FILL: &str = "#f4f1e8";
const MARKER_FILL: &str = "#e0a030";
const HERO_FILL: &str = "#2a7fd4";

/// What one cell shows in one frame.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Look {
    Floor,
    Wall,
    Markers(u32),
}

fn look(w: &World, r: usize, c: usize) -> Look {
    if w.is_wall(r, c) {
        Look::Wall
    } else {
        match w.markers(r, c) {
            0 => Look::Floor,
            n => Look::Markers(n),
        }
    }
}

fn draw_look(out: &mut String, look: Look, r: usize, c: usize) {
    let (x, y) = (c * CELL, r * CELL);
    match look {
        Look::Floor => {}
        Look::Wall => {
            let _ = write!(
                out,
                r#"<rect x="{x}" y="{y}" width="{CELL}" height="{CELL}" fill="{WALL_FILL}"/>"#
            );
        }
        Look::Markers(n) => {
            let (cx, cy) = (x + CELL / 2, y + CELL / 2);
            let _ = write!(
                out,
                r##"<circle cx="{cx}" cy="{cy}" r="{}" fill="{MARKER_FILL}"/><text x="{cx}" y="{}" font-family="sans-serif" font-size="{}" text-anchor="middle" fill="#222">{n}</text>"##,
                CELL * 3 / 8,
                cy + CELL / 6,
                if n < 10 { CELL / 2 } else { CELL * 3 / 8 },
            );
        }
    }
}

fn hero_shape(out: &mut String) {
    let h = (CELL / 2) as i64 - 4;
    let _ = write!(
        out,
        r##"<polygon points="0,{} {},{} {},{}" fill="{HERO_FILL}" fill-opacity="0.8" stroke="#123" stroke-width="1.5"/>"##,
        -h,
        h * 3 / 4,
        h,
        -h * 3 / 4,
        h,
    );
}

fn angle(d: Dir) -> usize {
    d.index() * 90
}

fn hero_pos(w: &World) -> (usize, usize, usize) {
    let (r, c, d) = w.hero();
    (c * CELL + CELL / 2, r * CELL + CELL / 2, angle(d))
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
/// frames in a loop (SMIL: discrete keyframes of the hero's position and facing, and of each cell's
/// walls and markers), about 0.3 s per frame (faster for long runs, at most about a minute in all),
/// holding the last frame for a second.
pub fn svg(frames: &[World], animate: bool) -> String {
    let Some(last) = frames.last() else {
        return r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"/>"#.to_string()
            + "\n";
    };
    let first = if animate {
        frames.first().unwrap_or(last)
    } else {
        last
    };
    let frames: &[World] = if animate {
        frames
    } else {
        std::slice::from_ref(last)
    };
    let (rows, cols) = (first.rows(), first.cols());
    let (width, height) = (cols * CELL, rows * CELL);
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}">"#
    );
    out.push('\n');
    if let Some(t) = first.task {
        let _ = writeln!(out, "<title>Karel: {}</title>", t.name());
    }
    let _ = writeln!(
        out,
        r#"<rect x="0" y="0" width="{width}" height="{height}" fill="{FLOOR_FILL}"/>"#
    );
    // Grid lines.
    out.push_str(r##"<g stroke="#d8d2c0" stroke-width="1">"##);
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

    // Cells: runs of frames with the same look; a run that lasts the whole animation is drawn statically.
    for r in 0..rows {
        for c in 0..cols {
            let mut start = 0usize;
            let mut current = frames.first().map(|w| look(w, r, c));
            for i in 1..=n {
                let next = frames.get(i).map(|w| look(w, r, c));
                if next == current {
                    continue;
                }
                if let Some(l) = current {
                    if l != Look::Floor {
                        if start == 0 && i == n {
                            draw_look(&mut out, l, r, c);
                        } else {
                            let (values, times) = if start == 0 {
                                ("visible;hidden".to_string(), format!("0;{}", key(i)))
                            } else if i == n {
                                ("hidden;visible".to_string(), format!("0;{}", key(start)))
                            } else {
                                (
                                    "hidden;visible;hidden".to_string(),
                                    format!("0;{};{}", key(start), key(i)),
                                )
                            };
                            let initial = if start == 0 { "visible" } else { "hidden" };
                            let _ = write!(
                                out,
                                r#"<g visibility="{initial}"><animate attributeName="visibility" values="{values}" keyTimes="{times}" dur="{dur_s}s" calcMode="discrete" repeatCount="indefinite"/>"#
                            );
                            draw_look(&mut out, l, r, c);
                            out.push_str("</g>");
                        }
                    }
                }
                start = i;
                current = next;
            }
        }
        out.push('\n');
    }

    // The hero.
    let (x0, y0, a0) = hero_pos(first);
    let _ = write!(out, r#"<g transform="translate({x0},{y0})">"#);
    if n > 1 {
        let mut pos_values = Vec::new();
        let mut pos_times = Vec::new();
        let mut rot_values = Vec::new();
        let mut rot_times = Vec::new();
        let mut last_pos = None;
        let mut last_rot = None;
        for (i, w) in frames.iter().enumerate() {
            let (x, y, a) = hero_pos(w);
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
        let _ = write!(out, r#"<g transform="rotate({a0})">"#);
        if rot_values.len() > 1 {
            let _ = write!(
                out,
                r#"<animateTransform attributeName="transform" type="rotate" values="{}" keyTimes="{}" dur="{dur_s}s" calcMode="discrete" repeatCount="indefinite"/>"#,
                rot_values.join(";"),
                rot_times.join(";")
            );
        }
    } else {
        let _ = write!(out, r#"<g transform="rotate({a0})">"#);
    }
    hero_shape(&mut out);
    out.push_str("</g></g>\n</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Domain;
    use crate::domains::karel::{Karel, Task, KAREL};
    use crate::span::FileId;

    fn world(text: &str) -> World {
        World::parse(text, FileId(0)).unwrap_or_else(|e| panic!("{e:?}"))
    }

    #[test]
    fn ascii_draws_walls_markers_and_hero() {
        let w = world("hero 1 2 west\ngrid\n######\n#1223#\n#....#\n######\n");
        let mut w2 = w.clone();
        w2.set_markers(2, 4, 12);
        assert_eq!(
            ascii(&w2),
            "############\n##1 <22 3 ##\n##. . . + ##\n############\nhero at (1, 2) facing west, 2 markers here\n"
        );
        let mut w3 = w;
        w3.set_hero(2, 1, Dir::North);
        assert!(ascii(&w3).contains("##^ . . . ##"));
        assert!(ascii(&w3).ends_with("facing north, 0 markers here\n"));
    }

    fn balanced(svg: &str) -> bool {
        let open = svg.matches("<g ").count() + svg.matches("<g>").count();
        open == svg.matches("</g>").count()
            && svg.starts_with("<svg ")
            && svg.trim_end().ends_with("</svg>")
    }

    #[test]
    fn static_svg_shows_the_last_frame() {
        let w = world("hero 1 1 south\ngrid\n#####\n#.3.#\n#####\n");
        let s = svg(std::slice::from_ref(&w), false);
        assert!(balanced(&s), "{s}");
        assert!(!s.contains("<animate"));
        assert_eq!(
            s.matches("<rect").count(),
            1 + 12,
            "background and 12 walls"
        );
        assert!(s.contains(">3</text>"));
        assert!(s.contains("translate(48,48)") && s.contains("rotate(180)"));
        assert!(svg(&[], true).starts_with("<svg"));
    }

    #[test]
    fn animated_svg_follows_the_trajectory() {
        let text = "hero 2 2 east\ngrid\n########\n#...#..#\n#..1#1.#\n#...#..#\n#...#..#\n#...#..#\n#...#..#\n########\n";
        let mut k = Karel::new(Task::DoorKey);
        k.set_recording(true);
        k.reset_state(&world(text));
        for s in ["move", "pickUp", "move", "turnRight"] {
            k.skill(KAREL.skill_id(s).unwrap_or(0), &[0]);
        }
        let frames = k.frames();
        assert_eq!(frames.len(), 5);
        let s = svg(frames, true);
        assert!(balanced(&s), "{s}");
        assert!(
            s.contains(r#"type="translate" values="80,80;112,80;144,80""#),
            "{s}"
        );
        assert!(s.contains(r#"type="rotate" values="90;180""#), "{s}");
        // The key disappears after frame 2, the door cells after frame 2 too.
        assert_eq!(
            s.matches(r#"values="visible;hidden""#).count(),
            3,
            "key and two door cells"
        );
        assert!(s.contains("<title>Karel: doorKey</title>"));
        // The final state alone has an open door.
        let last = svg(frames, false);
        assert_eq!(
            last.matches("<rect").count(),
            s.matches("<rect").count() - 2
        );
    }
}
