//! The learning curve of a synthesis (the x-axis of the paper's Fig. 18): the best reward so far
//! against environment steps and wall time, one point per rollout, as CSV, JSON or an SVG plot.

use super::Progress;
use std::fmt::Write;

/// The x-axis of a plot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    EnvSteps,
    Programs,
}

/// One point per rollout.
#[derive(Clone, Debug, Default)]
pub struct Curve {
    pub points: Vec<Progress>,
}

impl Curve {
    pub fn push(&mut self, p: &Progress) {
        self.points.push(*p);
    }

    /// `round,rollout,environment_steps,programs,best_reward,seconds`, one row per point.
    pub fn to_csv(&self) -> String {
        let mut out =
            String::from("round,rollout,environment_steps,programs,best_reward,seconds\n");
        for p in &self.points {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{:.6}",
                p.round,
                p.rollouts,
                p.counters.env_steps,
                p.counters.programs,
                p.best,
                p.elapsed.as_secs_f64()
            );
        }
        out
    }

    /// An array of objects with the CSV's columns as keys.
    pub fn to_json(&self) -> serde_json::Value {
        self.points
            .iter()
            .map(|p| {
                serde_json::json!({
                    "round": p.round,
                    "rollout": p.rollouts,
                    "environment_steps": p.counters.env_steps,
                    "programs": p.counters.programs,
                    "best_reward": p.best,
                    "seconds": p.elapsed.as_secs_f64(),
                })
            })
            .collect()
    }

    /// A step plot of the best reward against environment steps; each round (a seed joined the
    /// search seeds) starts a new segment, marked by a dashed line. `title` goes on top.
    pub fn to_svg(&self, title: &str) -> String {
        self.to_svg_against(title, Axis::EnvSteps)
    }

    /// The same plot against `axis`.
    pub fn to_svg_against(&self, title: &str, axis: Axis) -> String {
        let at = |p: &Progress| match axis {
            Axis::EnvSteps => p.counters.env_steps,
            Axis::Programs => p.counters.programs,
        };
        const W: f64 = 640.0;
        const H: f64 = 360.0;
        const LEFT: f64 = 64.0;
        const RIGHT: f64 = 20.0;
        const TOP: f64 = 40.0;
        const BOTTOM: f64 = 48.0;
        let pw = W - LEFT - RIGHT;
        let ph = H - TOP - BOTTOM;
        let max_steps = self.points.iter().map(at).max().unwrap_or(0).max(1) as f64;
        let (lo, hi) = self.points.iter().fold((0.0f64, 1.0f64), |(lo, hi), p| {
            (lo.min(p.best), hi.max(p.best))
        });
        let x = |steps: u64| LEFT + pw * steps as f64 / max_steps;
        let y = |r: f64| TOP + ph * (1.0 - (r - lo) / (hi - lo).max(1e-9));
        let mut s = String::new();
        let _ = write!(
            s,
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">
<rect width="{W}" height="{H}" fill="#ffffff"/>
<text x="{tx}" y="22" text-anchor="middle" font-size="14">{title}</text>
"##,
            tx = W / 2.0,
            title = escape(title)
        );
        // Axes, ticks and grid.
        for i in 0..=4 {
            let r = lo + (hi - lo) * f64::from(i) / 4.0;
            let yy = y(r);
            let _ = writeln!(
                s,
                r##"<line x1="{LEFT}" y1="{yy:.1}" x2="{x2:.1}" y2="{yy:.1}" stroke="#e0e0e0"/><text x="{tx:.1}" y="{ty:.1}" text-anchor="end">{r:.2}</text>"##,
                x2 = LEFT + pw,
                tx = LEFT - 6.0,
                ty = yy + 4.0
            );
            let steps = max_steps * f64::from(i) / 4.0;
            let xx = LEFT + pw * f64::from(i) / 4.0;
            let _ = writeln!(
                s,
                r##"<text x="{xx:.1}" y="{ty:.1}" text-anchor="middle">{}</text>"##,
                human(steps),
                ty = TOP + ph + 16.0
            );
        }
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{TOP}" x2="{LEFT}" y2="{yb}" stroke="#000"/><line x1="{LEFT}" y1="{yb}" x2="{xr}" y2="{yb}" stroke="#000"/>
<text x="{xm}" y="{yl}" text-anchor="middle">{label}</text>
<text x="16" y="{ym}" text-anchor="middle" transform="rotate(-90 16 {ym})">best mean reward on the search seeds</text>"##,
            yb = TOP + ph,
            xr = LEFT + pw,
            xm = LEFT + pw / 2.0,
            yl = H - 10.0,
            ym = TOP + ph / 2.0,
            label = match axis {
                Axis::EnvSteps => "environment steps",
                Axis::Programs => "programs evaluated",
            }
        );
        // One step line per round.
        let mut round = 0;
        let mut path = String::new();
        let mut last_y = y(0.0);
        for p in &self.points {
            let (px, py) = (x(at(p)), y(p.best));
            if p.round != round {
                flush(&mut s, &mut path);
                if round != 0 {
                    let _ = writeln!(
                        s,
                        r##"<line x1="{px:.1}" y1="{TOP}" x2="{px:.1}" y2="{yb}" stroke="#999" stroke-dasharray="4 3"/>"##,
                        yb = TOP + ph
                    );
                }
                round = p.round;
                let _ = write!(path, "M{px:.1},{py:.1}");
            } else {
                let _ = write!(path, " H{px:.1} V{py:.1}");
            }
            last_y = py;
        }
        flush(&mut s, &mut path);
        if let Some(p) = self.points.last() {
            let _ = writeln!(
                s,
                r##"<circle cx="{:.1}" cy="{last_y:.1}" r="3" fill="#1f6feb"/>"##,
                x(at(p))
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

fn flush(s: &mut String, path: &mut String) {
    if !path.is_empty() {
        let _ = writeln!(
            s,
            r##"<path d="{path}" fill="none" stroke="#1f6feb" stroke-width="2"/>"##
        );
        path.clear();
    }
}

fn human(v: f64) -> String {
    if v >= 1e6 {
        format!("{:.1}M", v / 1e6)
    } else if v >= 1e3 {
        format!("{:.0}k", v / 1e3)
    } else {
        format!("{v:.0}")
    }
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::complete::Counters;
    use std::time::Duration;

    fn point(round: usize, rollouts: usize, steps: u64, best: f64) -> Progress {
        Progress {
            round,
            rollouts,
            best,
            counters: Counters {
                programs: rollouts as u64 * 10,
                env_steps: steps,
            },
            elapsed: Duration::from_millis(rollouts as u64),
        }
    }

    fn curve() -> Curve {
        Curve {
            points: vec![
                point(1, 1, 100, 0.25),
                point(1, 2, 300, 1.0),
                point(2, 3, 700, 0.5),
                point(2, 4, 1000, 1.0),
            ],
        }
    }

    #[test]
    fn csv_has_a_row_per_rollout() {
        let csv = curve().to_csv();
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), 5);
        assert_eq!(rows[2], "1,2,300,20,1,0.002000");
        assert_eq!(rows[3], "2,3,700,30,0.5,0.003000");
    }

    #[test]
    fn json_has_the_csv_columns() {
        let v = curve().to_json();
        assert_eq!(v[3]["environment_steps"], 1000);
        assert_eq!(v[2]["round"], 2);
        assert_eq!(v[0]["best_reward"], 0.25);
    }

    #[test]
    fn the_plot_has_a_segment_per_round_on_scale() {
        let svg = curve().to_svg("maze <seed 0>");
        assert_eq!(svg.matches("<path ").count(), 2, "{svg}");
        assert_eq!(svg.matches("stroke-dasharray").count(), 1);
        assert!(svg.contains("maze &lt;seed 0&gt;"));
        // The last point sits at the right end of the x-axis (640 - 20) and at reward 1 (top).
        assert!(svg.contains(r#"<circle cx="620.0" cy="40.0""#), "{svg}");
        // The first round's step: from 0.25 at 100 steps up to 1.0 at 300 steps.
        let x100 = 64.0 + 556.0 * 100.0 / 1000.0;
        let y025 = 40.0 + 272.0 * 0.75;
        assert!(svg.contains(&format!(
            "M{x100:.1},{y025:.1} H{:.1} V40.0",
            64.0 + 556.0 * 0.3
        )));
    }

    #[test]
    fn an_empty_curve_still_draws_axes() {
        let svg = Curve::default().to_svg("nothing");
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        assert_eq!(svg.matches("<path ").count(), 0);
    }
}
