//! `--report FILE.html`: one self-contained HTML page for a synthesis or an evaluation.
//!
//! This module only writes HTML, from data the command line already has: the program text, the
//! [`Synthesis`] and its [`Curve`], the episodes' outcomes and, for a bounded number of them, the
//! domain's SVG pictures (the initial state, and the animated run the player seeks in). It runs
//! nothing. The page needs no network: its CSS and script are inline, its pictures inline SVG
//! (without the `xmlns` attribute, which HTML does not need, so the page holds no URL at all).
//!
//! What is embedded: every episode's figures (in the table, worst first, at most
//! [`MAX_TABLE_ROWS`] rows), and the pictures of the episodes [`choose`] picks (the command's
//! `--report-episodes`, 16 by default): the search seeds first, then the worst, then an even
//! sample of the rest. An episode's animation is kept in an inert `<template>` and put in the page
//! only when the player shows it, so a page with many long episodes still opens at once.

mod charts;
mod highlight;

use crate::domain::DomainInfo;
use crate::synth::curve::{Axis, Curve};
use crate::synth::Synthesis;
use std::fmt::Write as _;

pub use charts::histogram;
pub use highlight::program_html;

/// Rows of the episode table at most (worst first); the rest are counted, not listed.
pub const MAX_TABLE_ROWS: usize = 2000;
/// Rows of the table of sketches at most.
pub const MAX_SKETCH_ROWS: usize = 5000;

/// Which seeds an episode belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Set {
    /// An evaluation's seed or world.
    Eval,
    /// A synthesis's search seed.
    Search,
    /// A synthesis's held-out validation seed.
    HeldOut,
}

impl Set {
    fn name(self) -> &'static str {
        match self {
            Set::Eval => "",
            Set::Search => "search",
            Set::HeldOut => "held-out",
        }
    }
}

/// One episode's figures.
#[derive(Clone, Debug)]
pub struct Run {
    /// `seed 3`, or a world file's name.
    pub label: String,
    /// What `regusc run` needs to start it: `--seed 3` or `--world FILE`.
    pub start: String,
    pub set: Set,
    pub reward: f64,
    pub steps: u64,
    pub terminated_by: &'static str,
    pub success: bool,
}

/// The animated run, as the domain draws it (`Env::svg(true)`, `Env::svg_timing`).
#[derive(Clone, Debug)]
pub struct Animation {
    pub svg: String,
    pub frames: usize,
    /// Seconds from one frame to the next in `svg`'s animation.
    pub seconds: f64,
}

/// An episode whose pictures the page holds.
#[derive(Clone, Debug)]
pub struct Shown {
    /// Its index in [`Page::runs`].
    pub run: usize,
    /// The initial state, as SVG.
    pub initial: String,
    /// `None` when it would have made the page too large.
    pub animation: Option<Animation>,
}

/// What a synthesis report adds.
pub struct SynthPart<'a> {
    pub result: &'a Synthesis,
    pub curve: &'a Curve,
    /// A maximizing search (highway): no goal to reach, the best mean is the result.
    pub maximize: bool,
}

/// Everything the page shows.
pub struct Page<'a> {
    /// `synth` or `eval`.
    pub kind: &'static str,
    /// The command line that made it (without the binary's path).
    pub command: String,
    pub info: &'static DomainInfo,
    pub task: String,
    /// The program, as written (header comments and annotations included); empty when there
    /// is none.
    pub program: String,
    /// How `regusc run` names the program in the commands the page suggests.
    pub program_file: String,
    pub synth: Option<SynthPart<'a>>,
    pub runs: Vec<Run>,
    pub shown: Vec<Shown>,
}

/// HTML-escape text (also for attributes).
pub(crate) fn escape(t: &str) -> String {
    let mut s = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&#39;"),
            c => s.push(c),
        }
    }
    s
}

/// An SVG document as inline markup: without the XML namespace attribute (HTML puts `<svg>` in
/// it anyway) and surrounding whitespace.
fn inline_svg(svg: &str) -> String {
    svg.trim()
        .replacen(r#" xmlns="http://www.w3.org/2000/svg""#, "", 1)
}

/// Indices of `runs`, worst first: failures before successes, then by reward, then the longest
/// (closest to running out of fuel), then in order.
pub fn worst_first(runs: &[Run]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..runs.len()).collect();
    order.sort_by(|&a, &b| {
        let (x, y) = (&runs[a], &runs[b]);
        x.success
            .cmp(&y.success)
            .then(x.reward.total_cmp(&y.reward))
            .then(y.steps.cmp(&x.steps))
            .then(a.cmp(&b))
    });
    order
}

/// The episodes whose pictures a page holds, at most `k`: the search seeds, then the worst half
/// of what is left, then an even sample of the rest (in seed order). Deterministic.
pub fn choose(runs: &[Run], k: usize) -> Vec<usize> {
    let mut chosen: Vec<usize> = (0..runs.len())
        .filter(|&i| runs[i].set == Set::Search)
        .take(k)
        .collect();
    let left = k - chosen.len();
    let worst = left.div_ceil(2);
    for i in worst_first(runs) {
        if chosen.len() >= k - (left - worst) {
            break;
        }
        if !chosen.contains(&i) {
            chosen.push(i);
        }
    }
    let rest: Vec<usize> = (0..runs.len()).filter(|i| !chosen.contains(i)).collect();
    let m = (k - chosen.len()).min(rest.len());
    for j in 0..m {
        chosen.push(rest[j * rest.len() / m]);
    }
    chosen
}

fn reward_text(r: f64) -> String {
    if !r.is_finite() {
        return "—".into();
    }
    let s = format!("{:.4}", r + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn percent(x: f64) -> String {
    format!("{:.1}%", x * 100.0)
}

/// Summary figures of some runs.
struct Stats {
    n: usize,
    mean: f64,
    std: f64,
    success: f64,
}

fn stats<'r>(runs: impl Iterator<Item = &'r Run>) -> Stats {
    let runs: Vec<&Run> = runs.collect();
    let n = runs.len();
    let d = n.max(1) as f64;
    let mean = runs.iter().map(|r| r.reward).sum::<f64>() / d;
    let var = runs.iter().map(|r| (r.reward - mean).powi(2)).sum::<f64>() / d;
    Stats {
        n,
        mean,
        std: var.sqrt(),
        success: runs.iter().filter(|r| r.success).count() as f64 / d,
    }
}

fn figure(out: &mut String, label: &str, value: &str, class: &str) {
    let _ = write!(
        out,
        r#"<div class="fig {class}"><div class="v">{}</div><div class="k">{}</div></div>"#,
        escape(value),
        escape(label)
    );
}

/// The page.
pub fn render(p: &Page<'_>) -> String {
    let mut body = String::new();
    let title = format!("regusc {} · {} · {}", p.kind, p.info.name, p.task);
    let _ = write!(
        body,
        r#"<header><h1>{}</h1><code class="cmd">{}</code></header>"#,
        escape(&title),
        escape(&p.command)
    );
    body.push_str(r##"<nav><a href="#program">Program</a>"##);
    if p.synth.is_some() {
        body.push_str(r##"<a href="#search">Search</a>"##);
    }
    body.push_str(r##"<a href="#episodes">Episodes</a></nav>"##);
    summary(&mut body, p);
    program(&mut body, p);
    if let Some(s) = &p.synth {
        search(&mut body, s, p.info);
    }
    episodes(&mut body, p);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>\n{}</style>\n</head>\n<body>\n{}\n<script>\n{}</script>\n</body>\n</html>\n",
        escape(&title),
        include_str!("page.css"),
        body,
        include_str!("page.js")
    )
}

/// The figures at the top.
fn summary(out: &mut String, p: &Page<'_>) {
    out.push_str(r#"<section id="summary" class="figs">"#);
    match &p.synth {
        Some(s) => {
            let r = s.result;
            let (status, class) = match (&r.source, &r.validation) {
                (Some(_), Some(v)) if !s.maximize && v.overall_success() < 1.0 => {
                    ("not general", "warn")
                }
                (Some(_), _) => ("found", "good"),
                _ => ("partial", "bad"),
            };
            figure(out, "result", status, class);
            figure(
                out,
                "reward on the search seeds",
                &reward_text(r.search_reward),
                "",
            );
            if let Some(v) = &r.validation {
                figure(out, "held-out success", &percent(v.success_rate), "");
                figure(out, "held-out mean reward", &reward_text(v.mean_reward), "");
            }
            figure(out, "rounds", &r.rounds.to_string(), "");
            figure(out, "rollouts", &r.rollouts.to_string(), "");
            figure(out, "programs", &r.counters.programs.to_string(), "");
            figure(
                out,
                "environment steps",
                &r.counters.env_steps.to_string(),
                "",
            );
            let mut time = format!("{:.2} s", r.elapsed.as_secs_f64());
            if r.timed_out {
                time.push_str(" (timeout)");
            } else if r.cancelled {
                time.push_str(" (Ctrl-C)");
            }
            figure(out, "time", &time, "");
        }
        None => {
            let st = stats(p.runs.iter());
            figure(
                out,
                "success",
                &percent(st.success),
                if st.success >= 1.0 { "good" } else { "" },
            );
            figure(out, "mean reward", &reward_text(st.mean), "");
            figure(out, "std", &reward_text(st.std), "");
            figure(out, "episodes", &st.n.to_string(), "");
        }
    }
    out.push_str("</section>");
}

fn program(out: &mut String, p: &Page<'_>) {
    out.push_str(r#"<section id="program"><h2>Program</h2>"#);
    if p.program.trim().is_empty() {
        out.push_str("<p>No program.</p></section>");
        return;
    }
    let n = p
        .program
        .lines()
        .filter(|l| {
            let t = l.trim_start();
            t.starts_with("@pre") || t.starts_with("@post")
        })
        .count();
    if n > 0 {
        let _ = write!(
            out,
            r#"<div class="tools"><button id="ann-toggle" type="button" aria-pressed="false">Fold the {n} annotations</button> <span class="hint">or click an annotation to fold it</span></div>"#
        );
    }
    out.push_str(r#"<pre class="code" id="code">"#);
    out.push_str(&program_html(&p.program, p.info));
    out.push_str("</pre></section>");
}

fn search(out: &mut String, s: &SynthPart<'_>, info: &DomainInfo) {
    let r = s.result;
    out.push_str(r#"<section id="search"><h2>Search</h2><h3>Learning curve</h3>"#);
    out.push_str(
        r#"<div class="tabs" role="tablist"><button type="button" class="tab on" data-tab="curve-steps">against environment steps</button><button type="button" class="tab" data-tab="curve-programs">against programs</button></div>"#,
    );
    let _ = write!(
        out,
        r#"<div class="pane" id="curve-steps">{}</div><div class="pane" id="curve-programs" hidden>{}</div>"#,
        inline_svg(
            &s.curve
                .to_svg_against("best reward against environment steps", Axis::EnvSteps)
        ),
        inline_svg(
            &s.curve
                .to_svg_against("best reward against programs evaluated", Axis::Programs)
        )
    );

    out.push_str("<h3>Rounds</h3><p class=\"note\">Each round searches on the search seeds; what it finds is validated on the held-out seeds, and the first held-out seed it fails joins the search seeds of the next round.</p>");
    out.push_str(r#"<table class="rounds"><thead><tr><th>round</th><th>search seeds</th><th>rollouts</th><th>found</th><th>held-out success</th><th>held-out mean</th><th>kept</th><th>seed that joined</th></tr></thead><tbody>"#);
    for round in &r.round_log {
        let seeds: Vec<String> = round.search_seeds.iter().map(u64::to_string).collect();
        let (success, mean) = match &round.validation {
            Some(v) => (
                format!("{} of {}", percent(v.success_rate), v.counted),
                reward_text(v.mean_reward),
            ),
            None => ("—".into(), "—".into()),
        };
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            round.round,
            escape(&seeds.join(", ")),
            round.rollouts,
            if round.found { "yes" } else { "no" },
            success,
            mean,
            if round.kept { "✓" } else { "" },
            round.joined.map(|s| s.to_string()).unwrap_or_default()
        );
    }
    out.push_str("</tbody></table>");

    let _ = write!(
        out,
        r#"<h3>Sketches tried</h3><p class="note">{} rollouts: each is a loop sketch the tree search picked, completed by the reward-guided completer; the reward is the best mean its completion reached on the round's search seeds. Click a heading to sort; open a sketch to read it.</p>"#,
        r.rollout_log.len()
    );
    out.push_str(r#"<div class="scroll"><table class="sortable sketches"><thead><tr><th data-type="n">#</th><th data-type="n">round</th><th data-type="n">reward</th><th>solved</th><th data-type="n">programs</th><th data-type="n">env steps</th><th data-type="n">s</th><th>sketch</th></tr></thead><tbody>"#);
    for (k, ro) in r.rollout_log.iter().take(MAX_SKETCH_ROWS).enumerate() {
        let one_line: Vec<&str> = ro
            .sketch
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        let reward_v = if ro.reward.is_finite() {
            ro.reward
        } else {
            -1e300
        };
        let _ = write!(
            out,
            r#"<tr{}><td>{}</td><td>{}</td><td data-v="{reward_v}">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.3}</td><td><details><summary><code>{}</code></summary><pre class="code">{}</pre></details></td></tr>"#,
            if ro.solved { r#" class="solved""# } else { "" },
            k + 1,
            ro.round,
            reward_text(ro.reward),
            if ro.solved { "✓" } else { "" },
            ro.counters.programs,
            ro.counters.env_steps,
            ro.elapsed.as_secs_f64(),
            escape(&one_line.join(" ")),
            program_html(&ro.sketch, info),
        );
    }
    out.push_str("</tbody></table></div>");
    if r.rollout_log.len() > MAX_SKETCH_ROWS {
        let _ = write!(
            out,
            "<p class=\"note\">{} more not listed.</p>",
            r.rollout_log.len() - MAX_SKETCH_ROWS
        );
    }
    out.push_str("</section>");
}

fn episodes(out: &mut String, p: &Page<'_>) {
    out.push_str(r#"<section id="episodes"><h2>Episodes</h2>"#);
    let counted: Vec<&Run> = if p.synth.is_some() {
        p.runs.iter().filter(|r| r.set == Set::HeldOut).collect()
    } else {
        p.runs.iter().collect()
    };
    let what = if p.synth.is_some() {
        "the held-out seeds"
    } else {
        "every episode"
    };
    if counted.is_empty() && p.runs.is_empty() {
        out.push_str("<p>No episodes.</p></section>");
        return;
    }
    let st = stats(counted.iter().copied());
    let _ = write!(
        out,
        r#"<p class="stats">On {what}: <b>{}</b> episodes, success <b id="success-rate">{}</b>, mean reward <b>{}</b>, std {}.</p>"#,
        st.n,
        percent(st.success),
        reward_text(st.mean),
        reward_text(st.std)
    );
    let rewards: Vec<f64> = counted.iter().map(|r| r.reward).collect();
    let mut ends: Vec<(String, usize)> = Vec::new();
    for r in &counted {
        match ends.iter_mut().find(|(t, _)| t == r.terminated_by) {
            Some(e) => e.1 += 1,
            None => ends.push((r.terminated_by.to_string(), 1)),
        }
    }
    ends.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let _ = write!(
        out,
        r#"<div class="charts"><figure><figcaption>Reward histogram</figcaption>{}</figure><figure><figcaption>Why runs ended</figcaption>{}</figure></div>"#,
        charts::histogram_svg(&histogram(&rewards, 20)),
        charts::bars_svg(&ends, counted.len())
    );

    // The gallery and the player.
    if !p.shown.is_empty() {
        let _ = write!(
            out,
            r#"<h3>Initial states</h3><p class="note">{} of {} episodes are drawn here ({}the worst, then a sample); click one to play it.</p><div class="gallery">"#,
            p.shown.len(),
            p.runs.len(),
            if p.synth.is_some() {
                "the search seeds, "
            } else {
                ""
            }
        );
        for (k, sh) in p.shown.iter().enumerate() {
            let r = &p.runs[sh.run];
            let _ = write!(
                out,
                r#"<button type="button" class="ep {}" data-ep="{k}" title="{}">{}<span class="cap"><b>{}</b> {}{} · reward {} · {}</span></button>"#,
                if r.success { "ok" } else { "fail" },
                escape(&format!("play {}", r.label)),
                inline_svg(&sh.initial),
                if r.success { "✓" } else { "✗" },
                escape(&r.label),
                if r.set.name().is_empty() {
                    String::new()
                } else {
                    format!(" ({})", r.set.name())
                },
                reward_text(r.reward),
                r.terminated_by
            );
        }
        out.push_str("</div>");
        out.push_str(r#"<h3>Player</h3><div class="player" id="player"><div class="ptitle" id="ptitle"></div><div class="stage" id="stage"></div><div class="controls"><button type="button" id="prev" title="step back (←)">◀ step</button><button type="button" id="play" title="play or pause (space)">▶ play</button><button type="button" id="next" title="step (→)">step ▶</button><input type="range" id="scrub" min="0" max="0" value="0" aria-label="frame"><span id="frame">frame 1 / 1</span><label>speed <select id="speed"><option value="0.5">½×</option><option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option></select></label></div><code class="cmd" id="rerun"></code></div>"#);
        for (k, sh) in p.shown.iter().enumerate() {
            let r = &p.runs[sh.run];
            let rerun = format!(
                "regusc run {} --env {} --task {} {} --svg run.svg --animate",
                p.program_file, p.info.name, p.task, r.start
            );
            let label = format!(
                "{}: reward {}, {} steps, ended by {} ·{}",
                r.label,
                reward_text(r.reward),
                r.steps,
                r.terminated_by,
                if r.success {
                    " ✓ success"
                } else {
                    " ✗ no success"
                }
            );
            match &sh.animation {
                Some(a) => {
                    let _ = write!(
                        out,
                        r#"<template id="anim-{k}" data-frames="{}" data-dt="{}" data-label="{}" data-rerun="{}">{}</template>"#,
                        a.frames.max(1),
                        a.seconds,
                        escape(&label),
                        escape(&rerun),
                        inline_svg(&a.svg)
                    );
                }
                None => {
                    let _ = write!(
                        out,
                        r#"<template id="anim-{k}" data-frames="1" data-dt="1" data-label="{}" data-rerun="{}">{}</template>"#,
                        escape(&format!("{label} (not animated here: the page was full)")),
                        escape(&rerun),
                        inline_svg(&sh.initial)
                    );
                }
            }
        }
    }

    // The table, worst first.
    let order = worst_first(&p.runs);
    let shown_at: std::collections::HashMap<usize, usize> = p
        .shown
        .iter()
        .enumerate()
        .map(|(k, s)| (s.run, k))
        .collect();
    let _ = write!(
        out,
        r#"<h3>Every episode, worst first</h3><div class="scroll"><table class="sortable runs"><thead><tr><th data-type="n">rank</th><th>episode</th><th>set</th><th data-type="n">reward</th><th data-type="n">steps</th><th>ended by</th><th>success</th><th></th></tr></thead><tbody>"#
    );
    for (rank, &i) in order.iter().take(MAX_TABLE_ROWS).enumerate() {
        let r = &p.runs[i];
        let play = match shown_at.get(&i) {
            Some(k) => format!(r#"<button type="button" class="go" data-ep="{k}">play</button>"#),
            None => String::new(),
        };
        let _ = write!(
            out,
            r#"<tr class="{}"><td>{}</td><td>{}</td><td>{}</td><td data-v="{}">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{play}</td></tr>"#,
            if r.success { "ok" } else { "fail" },
            rank + 1,
            escape(&r.label),
            if r.set == Set::Eval {
                "eval"
            } else {
                r.set.name()
            },
            r.reward,
            reward_text(r.reward),
            r.steps,
            r.terminated_by,
            if r.success { "✓" } else { "✗" }
        );
    }
    out.push_str("</tbody></table></div>");
    if p.runs.len() > MAX_TABLE_ROWS {
        let _ = write!(
            out,
            r#"<p class="note">{} better episodes not listed.</p>"#,
            p.runs.len() - MAX_TABLE_ROWS
        );
    }
    let _ = write!(
        out,
        r#"<p class="note">Any episode plays with <code>regusc run {} --env {} --task {} {} --svg run.svg --animate</code>.</p></section>"#,
        escape(&p.program_file),
        p.info.name,
        escape(&p.task),
        if p.runs.iter().any(|r| r.start.starts_with("--world")) {
            "--world FILE"
        } else {
            "--seed N"
        }
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(set: Set, reward: f64, success: bool) -> Run {
        Run {
            label: String::new(),
            start: String::new(),
            set,
            reward,
            steps: 0,
            terminated_by: "goal",
            success,
        }
    }

    #[test]
    fn choose_takes_the_search_seeds_the_worst_and_a_sample() {
        let mut runs = vec![run(Set::Search, 1.0, true), run(Set::Search, 1.0, true)];
        for i in 0..100 {
            runs.push(run(Set::HeldOut, f64::from(i) / 100.0, i >= 3));
        }
        let c = choose(&runs, 8);
        assert_eq!(c.len(), 8);
        assert_eq!(&c[..2], &[0, 1]);
        // The three worst (the failures) come next.
        assert_eq!(&c[2..5], &[2, 3, 4]);
        let mut d = c.clone();
        d.sort_unstable();
        d.dedup();
        assert_eq!(d.len(), 8, "no episode twice: {c:?}");
        assert_eq!(choose(&runs[..3], 8).len(), 3);
        assert!(choose(&runs, 0).is_empty());
    }

    #[test]
    fn escaping_and_inline_svg() {
        assert_eq!(
            escape(r#"<a b="c">&'"#),
            "&lt;a b=&quot;c&quot;&gt;&amp;&#39;"
        );
        assert_eq!(
            inline_svg("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1\"/>\n"),
            "<svg width=\"1\"/>"
        );
    }
}
