//! Fetch pictures: a one-line text summary per step, and an SVG with a top view (x–y) and a side
//! view (x–z) of the table, the goal, the block, the hook and the gripper, animated over a run.

use super::sim::{self, V3};
use super::Frame;
use std::fmt::Write as _;

/// Pixels per metre.
const SCALE: f64 = 500.0;
/// The views' window in the world: x, y (top view) and z (side view) ranges.
const X: (f64, f64) = (0.95, 2.15);
const Y: (f64, f64) = (0.25, 1.25);
const Z: (f64, f64) = (0.3, 1.0);
/// Seconds per step in the animation (the env's 40 ms, slowed down 5×).
pub const STEP_SECONDS: f64 = 0.2;

/// A terminal summary of a frame.
pub fn ascii(f: &Frame) -> String {
    let p = |v: V3| format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z);
    let mut s = String::new();
    let _ = write!(
        s,
        "step {:>3}  {:<14} grip {}  fingers {:.3} {:.3}  block {}  goal {} (off {:.3})",
        f.skills,
        f.skill.unwrap_or("start"),
        p(f.grip),
        f.fingers[0],
        f.fingers[1],
        p(f.block),
        p(f.goal),
        (f.block - f.goal).norm()
    );
    if let Some((h, _)) = f.hook {
        let _ = write!(s, "  hook {}", p(h));
    }
    if f.slipped {
        s.push_str("  SLIP");
    }
    let _ = write!(s, "  reward {}", f.reward);
    s.push('\n');
    s
}

fn top(v: V3) -> (f64, f64) {
    ((v.x - X.0) * SCALE, (Y.1 - v.y) * SCALE)
}

fn side(v: V3, top_h: f64) -> (f64, f64) {
    ((v.x - X.0) * SCALE, top_h + 10.0 + (Z.1 - v.z) * SCALE)
}

/// A rectangle of half extents (hx, hy) around a point of a view, as SVG.
fn rect(c: (f64, f64), hx: f64, hy: f64, fill: &str, extra: &str) -> String {
    format!(
        r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{fill}" {extra}/>"#,
        c.0 - hx * SCALE,
        c.1 - hy * SCALE,
        2.0 * hx * SCALE,
        2.0 * hy * SCALE
    )
}

/// The yaw (about z) of a rotation (w, x, y, z), in degrees.
fn yaw(q: [f64; 4]) -> f64 {
    let [w, x, y, z] = q;
    (2.0 * (w * z + x * y))
        .atan2(1.0 - 2.0 * (y * y + z * z))
        .to_degrees()
}

/// The pitch (about y) of a rotation, in degrees, as the side view (x right, z up) shows it.
fn pitch(q: [f64; 4]) -> f64 {
    let [w, x, y, z] = q;
    (2.0 * (w * y - z * x)).clamp(-1.0, 1.0).asin().to_degrees()
}

/// The run as SVG: every frame animated (`animate`), or the last one.
pub fn svg(frames: &[Frame], table: (V3, V3), bumps: &[(V3, V3)], animate: bool) -> String {
    let Some(last) = frames.last() else {
        return String::new();
    };
    let shown = if animate {
        frames
    } else {
        std::slice::from_ref(last)
    };
    let w = (X.1 - X.0) * SCALE;
    let top_h = (Y.1 - Y.0) * SCALE;
    let side_h = (Z.1 - Z.0) * SCALE;
    let h = top_h + side_h + 40.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r##"<rect width="{w}" height="{h}" fill="#f4f4f4"/>"##);
    // The table, from above and from the side.
    let (tc, th) = table;
    out.push_str(&rect(top(tc), th.x, th.y, "#c8a878", r##"stroke="#876""##));
    out.push('\n');
    out.push_str(&rect(
        side(tc, top_h),
        th.x,
        th.z,
        "#c8a878",
        r##"stroke="#876""##,
    ));
    out.push('\n');
    let _ = writeln!(
        out,
        r##"<line x1="0" y1="{top_h:.1}" x2="{w}" y2="{top_h:.1}" stroke="#999"/>"##
    );
    for (c, hb) in bumps {
        out.push_str(&rect(top(*c), hb.x, hb.y, "#8a6", r##"stroke="#463""##));
        out.push_str(&rect(
            side(*c, top_h),
            hb.x,
            hb.z,
            "#8a6",
            r##"stroke="#463""##,
        ));
        out.push('\n');
    }
    // The goal.
    let (gx, gy) = top(last.goal);
    let (sx, sz) = side(last.goal, top_h);
    let _ = writeln!(
        out,
        r##"<circle cx="{gx:.1}" cy="{gy:.1}" r="{r:.1}" fill="none" stroke="#d22" stroke-width="2"/><circle cx="{sx:.1}" cy="{sz:.1}" r="{r:.1}" fill="none" stroke="#d22" stroke-width="2"/>"##,
        r = 0.03 * SCALE
    );

    let n = shown.len();
    let animated = animate && n > 1;
    let dur = n as f64 * STEP_SECONDS + 1.0;
    let times = {
        let mut t: Vec<String> = (0..n)
            .map(|k| format!("{:.5}", k as f64 * STEP_SECONDS / dur))
            .collect();
        t.push("1".into());
        t.join(";")
    };
    // A body drawn at the origin of a group that moves (and turns) with `pose(frame)`.
    let body = |out: &mut String, pose: &dyn Fn(&Frame) -> (f64, f64, f64), shape: &str| {
        let first = pose(&shown[0]);
        let _ = write!(
            out,
            r#"<g transform="translate({:.1} {:.1})">"#,
            first.0, first.1
        );
        let values = |f: &dyn Fn((f64, f64, f64)) -> String| {
            let mut v: Vec<String> = shown.iter().map(|fr| f(pose(fr))).collect();
            v.push(f(pose(&shown[n - 1])));
            v.join(";")
        };
        if animated {
            let _ = write!(
                out,
                r#"<animateTransform attributeName="transform" type="translate" values="{}" keyTimes="{times}" dur="{dur:.2}s" repeatCount="indefinite"/>"#,
                values(&|p| format!("{:.1} {:.1}", p.0, p.1))
            );
        }
        let _ = write!(out, r#"<g transform="rotate({:.1})">"#, first.2);
        if animated {
            let _ = write!(
                out,
                r#"<animateTransform attributeName="transform" type="rotate" values="{}" keyTimes="{times}" dur="{dur:.2}s" repeatCount="indefinite"/>"#,
                values(&|p| format!("{:.1}", p.2))
            );
        }
        out.push_str(shape);
        out.push_str("</g></g>\n");
    };

    // The hook: handle and head, in its own frame.
    if last.hook.is_some() {
        let handle = sim::HOOK_HANDLE;
        let head = sim::HOOK_HEAD;
        let at = sim::HOOK_HEAD_AT;
        let shape_top = format!(
            "{}{}",
            rect((0.0, 0.0), handle[0], handle[1], "#5a5a9a", ""),
            rect(
                (at[0] * SCALE, -at[1] * SCALE),
                head[0],
                head[1],
                "#5a5a9a",
                ""
            )
        );
        let shape_side = format!(
            "{}{}",
            rect((0.0, 0.0), handle[0], handle[2], "#5a5a9a", ""),
            rect(
                (at[0] * SCALE, -at[2] * SCALE),
                head[0],
                head[2],
                "#5a5a9a",
                ""
            )
        );
        let hook = |f: &Frame| f.hook.unwrap_or((V3::zeros(), [1.0, 0.0, 0.0, 0.0]));
        body(
            &mut out,
            &|f| {
                let (c, q) = hook(f);
                let (x, y) = top(c);
                (x, y, -yaw(q))
            },
            &shape_top,
        );
        body(
            &mut out,
            &|f| {
                let (c, q) = hook(f);
                let (x, z) = side(c, top_h);
                (x, z, -pitch(q))
            },
            &shape_side,
        );
    }
    // The block.
    let b = sim::BLOCK_HALF;
    body(
        &mut out,
        &|f| {
            let (x, y) = top(f.block);
            (x, y, -yaw(f.block_rotation))
        },
        &rect((0.0, 0.0), b, b, "#2a7fff", r##"stroke="#124""##),
    );
    body(
        &mut out,
        &|f| {
            let (x, z) = side(f.block, top_h);
            (x, z, -pitch(f.block_rotation))
        },
        &rect((0.0, 0.0), b, b, "#2a7fff", r##"stroke="#124""##),
    );
    // The gripper: the pads from above (at the grip site), and from the side.
    let (pad, pad_z) = sim::pad_geometry();
    for k in 0..2 {
        let sign = if k == 0 { 1.0 } else { -1.0 };
        body(
            &mut out,
            &|f| {
                let y = f.grip.y + sign * (f.fingers[k] + pad.y);
                let (px, py) = top(V3::new(f.grip.x, y, f.grip.z));
                (px, py, 0.0)
            },
            &rect((0.0, 0.0), pad.x, pad.y, "#444", r#"fill-opacity="0.8""#),
        );
    }
    body(
        &mut out,
        &|f| {
            let (x, z) = side(f.grip + V3::new(0.0, 0.0, pad_z), top_h);
            (x, z, 0.0)
        },
        &rect((0.0, 0.0), pad.x, pad.z, "#444", r#"fill-opacity="0.8""#),
    );
    let _ = writeln!(
        out,
        r#"<text x="4" y="{:.0}">{} after {} skills, block {:.3} m from the goal, reward {}</text>"#,
        top_h + side_h + 30.0,
        last.skill.unwrap_or("start"),
        last.skills,
        (last.block - last.goal).norm(),
        last.reward
    );
    out.push_str("</svg>\n");
    out
}
