//! Drawing highway episodes: a strip of road around the ego for the terminal, and SVG (animated with
//! SMIL, the camera following the ego) for a browser.

use super::sim::{LANE_WIDTH, LENGTH, WIDTH};
use super::Frame;
use std::fmt::Write as _;

/// Metres behind and ahead of the ego that a picture shows.
const BEHIND: f64 = 40.0;
const AHEAD: f64 = 160.0;
/// Metres per character of the terminal strip.
const CHAR_M: f64 = 4.0;

/// The road around the ego as text: one row per lane (lane 0 on top), `E` the ego, `>` another
/// vehicle, `X` a crashed one; below, the ego's speed, target lane and reward.
pub fn ascii(f: &Frame) -> String {
    let cols = ((BEHIND + AHEAD) / CHAR_M) as usize;
    let (ex, _, _, _) = f.vehicles.first().copied().unwrap_or_default();
    let mut rows = vec![vec!['.'; cols]; f.lanes];
    for (i, &(x, y, _, crashed)) in f.vehicles.iter().enumerate().rev() {
        let c = ((x - ex + BEHIND) / CHAR_M).floor();
        let lane = (y / LANE_WIDTH).round();
        if c < 0.0 || c >= cols as f64 || lane < 0.0 || lane >= f.lanes as f64 {
            continue;
        }
        let ch = if crashed {
            'X'
        } else if i == 0 {
            'E'
        } else {
            '>'
        };
        rows[lane as usize][c as usize] = ch;
    }
    let mut s = String::new();
    for r in rows {
        s.extend(r);
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "skills {}  speed {:.1} m/s  target lane {}  reward {}",
        f.skills, f.speed, f.target_lane, f.reward
    );
    s
}

/// Pixels per metre.
const SCALE: f64 = 5.0;

/// A standalone SVG document: the road around the ego and every vehicle. Without `animate` it shows
/// the last frame; with `animate` it plays all frames (0.2 s of driving each) at real speed, the
/// camera following the ego, holding the last frame for a second.
/// Seconds between two frames in the animated SVG.
pub const FRAME_SECONDS: f64 = 0.2;

pub fn svg(frames: &[Frame], animate: bool) -> String {
    let Some(last) = frames.last() else {
        return r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="0"/>"#.to_string()
            + "\n";
    };
    let shown: &[Frame] = if animate {
        frames
    } else {
        std::slice::from_ref(last)
    };
    let lanes = last.lanes;
    let w = (BEHIND + AHEAD) * SCALE;
    let road_h = lanes as f64 * LANE_WIDTH * SCALE;
    let h = road_h + 24.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(
        out,
        r##"<rect width="{w}" height="{road_h}" fill="#555"/>"##
    );
    for l in 1..lanes {
        let y = l as f64 * LANE_WIDTH * SCALE;
        let _ = writeln!(
            out,
            r##"<line x1="0" y1="{y}" x2="{w}" y2="{y}" stroke="#ddd" stroke-width="1" stroke-dasharray="15 15"/>"##
        );
    }
    let n = shown.len();
    let dur = n as f64 * FRAME_SECONDS + 1.0;
    let key_times = || {
        let mut t: Vec<String> = (0..n)
            .map(|k| format!("{:.5}", k as f64 * FRAME_SECONDS / dur))
            .collect();
        t.push("1".into());
        t.join(";")
    };
    // The scene relative to the camera (the ego's x, minus BEHIND).
    let pose = |f: &Frame, i: usize| -> Option<(f64, f64, f64, bool)> {
        let ex = f.vehicles.first()?.0;
        let &(x, y, heading, crashed) = f.vehicles.get(i)?;
        let px = (x - ex + BEHIND) * SCALE;
        let py = (y + LANE_WIDTH / 2.0) * SCALE;
        Some((px, py, heading.to_degrees(), crashed))
    };
    let count = shown.iter().map(|f| f.vehicles.len()).max().unwrap_or(0);
    let times = key_times();
    const AWAY: (f64, f64, f64, bool) = (-100.0, -100.0, 0.0, false);
    for i in 0..count {
        let colour = if i == 0 { "#2a7fff" } else { "#e0c341" };
        let first = pose(&shown[0], i).unwrap_or(AWAY);
        // The position on an outer group, the heading on an inner one: an animated transform
        // replaces its element's whole transform.
        let _ = write!(
            out,
            r#"<g transform="translate({:.2} {:.2})">"#,
            first.0, first.1
        );
        let animated = animate && n > 1;
        let track = |f: &dyn Fn((f64, f64, f64, bool)) -> String| {
            let mut v: Vec<String> = (0..n)
                .map(|k| f(pose(&shown[k], i).unwrap_or(AWAY)))
                .collect();
            v.push(f(pose(&shown[n - 1], i).unwrap_or(AWAY)));
            v.join(";")
        };
        if animated {
            let _ = write!(
                out,
                r#"<animateTransform attributeName="transform" type="translate" values="{}" keyTimes="{times}" dur="{dur:.2}s" repeatCount="indefinite"/>"#,
                track(&|p| format!("{:.2} {:.2}", p.0, p.1))
            );
        }
        let _ = write!(out, r#"<g transform="rotate({:.2})">"#, first.2);
        if animated {
            let _ = write!(
                out,
                r#"<animateTransform attributeName="transform" type="rotate" values="{}" keyTimes="{times}" dur="{dur:.2}s" repeatCount="indefinite"/>"#,
                track(&|p| format!("{:.2}", p.2))
            );
        }
        let (l, wd) = (LENGTH * SCALE, WIDTH * SCALE);
        let last_pose = pose(last, i).unwrap_or(first);
        let fill = if last_pose.3 && !animate {
            "#d33"
        } else {
            colour
        };
        let _ = write!(
            out,
            r##"<rect x="{:.1}" y="{:.1}" width="{l}" height="{wd}" rx="2" fill="{fill}" stroke="#222">"##,
            -l / 2.0,
            -wd / 2.0
        );
        if animated {
            if let Some(k) = shown
                .iter()
                .position(|f| f.vehicles.get(i).is_some_and(|v| v.3))
            {
                let _ = write!(
                    out,
                    r##"<set attributeName="fill" to="#d33" begin="{:.2}s"/>"##,
                    k as f64 * 0.2
                );
            }
        }
        out.push_str("</rect></g></g>\n");
    }
    let _ = writeln!(
        out,
        r#"<text x="4" y="{:.0}">speed {:.1} m/s, target lane {}, reward {} after {} skills</text>"#,
        road_h + 16.0,
        last.speed,
        last.target_lane,
        last.reward,
        last.skills
    );
    out.push_str("</svg>\n");
    out
}
