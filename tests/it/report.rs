//! `synth --report` and `eval --report`: one self-contained HTML page (the browser test in
//! `tests/browser/` opens such pages in Chromium; these check what they hold).

use crate::support::regusc;
use std::path::PathBuf;
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    crate::support::scratch("report", name)
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\nstdout: {}\nstderr: {}",
        o.status.code(),
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// What every report must be: one HTML document, its tags balanced, nothing fetched from
/// anywhere (no URL at all, no `src`, no stylesheet link), one inline script.
fn assert_self_contained(html: &str) {
    assert!(html.starts_with("<!DOCTYPE html>\n<html lang=\"en\">"));
    assert!(html.ends_with("</html>\n"));
    for bad in ["http://", "https://", " src=", "<link", "url(", "@import"] {
        assert!(!html.contains(bad), "the page holds `{bad}`");
    }
    assert_eq!(html.matches("<script").count(), 1);
    assert_balanced(html);
}

/// Every element closed in order (void and self-closed elements aside; the script and the style
/// are skipped).
fn assert_balanced(html: &str) {
    const VOID: &[&str] = &["meta", "input", "br", "hr", "img", "link", "!DOCTYPE"];
    let mut stack: Vec<String> = Vec::new();
    let mut rest = html;
    while let Some(at) = rest.find('<') {
        rest = &rest[at + 1..];
        let end = rest.find('>').expect("a tag ends");
        let tag = &rest[..end];
        let name: String = tag
            .trim_start_matches('/')
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '!' || *c == '-')
            .collect();
        if let Some(n) = name.strip_prefix('!') {
            assert_eq!(n, "DOCTYPE", "{tag}");
        } else if let Some(closing) = tag.strip_prefix('/') {
            let open = stack.pop();
            assert_eq!(
                open.as_deref(),
                Some(closing.trim()),
                "</{closing}> closes {open:?}"
            );
        } else if !tag.ends_with('/') && !VOID.contains(&name.as_str()) {
            if name == "script" || name == "style" {
                let close = format!("</{name}>");
                let stop = rest.find(&close).expect("closed");
                rest = &rest[stop + close.len()..];
                continue;
            }
            stack.push(name);
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "never closed: {stack:?}");
}

/// The text of the highlighted program: tags stripped, entities decoded, fold stubs left out.
fn program_text(html: &str) -> String {
    let start = html
        .find(r#"<pre class="code" id="code">"#)
        .expect("the program")
        + 28;
    let end = start + html[start..].find("</pre>").expect("closed");
    let mut code = html[start..end].to_string();
    while let Some(a) = code.find(r#"<span class="stub""#) {
        let b = a + code[a..].find("</span>").expect("stub closed") + 7;
        code.replace_range(a..b, "");
    }
    let mut text = String::new();
    let mut in_tag = false;
    for c in code.chars() {
        match c {
            '<' => in_tag = true,
            '>' => in_tag = false,
            c if !in_tag => text.push(c),
            _ => {}
        }
    }
    text.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

fn rows(html: &str, table: &str) -> usize {
    let start = html
        .find(&format!("<table class=\"{table}\""))
        .expect("table");
    let end = start + html[start..].find("</table>").expect("closed");
    html[start..end].matches("<tr").count() - 1
}

/// A Karel synthesis: the page holds the program exactly as written (its annotations foldable),
/// both learning curves, a row per rollout and per round, and held-out figures equal to the
/// synthesis's own validation (the page runs the program again on those seeds).
#[test]
fn a_synth_report_holds_the_program_the_search_and_the_episodes() {
    let d = scratch("synth");
    let page = d.join("fourCorners.html");
    let o = regusc(&[
        "synth",
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--format",
        "json",
        "--report",
        page.to_str().expect("utf-8"),
    ]);
    ok(&o);
    let v = json(&o);
    let html = std::fs::read_to_string(&page).expect("the report");
    assert_self_contained(&html);
    assert_eq!(program_text(&html), v["program"].as_str().expect("program"));
    assert!(html.contains("<span class=\"ann\">"), "annotations grouped");
    assert!(html.contains("id=\"ann-toggle\""));
    for pane in ["curve-steps", "curve-programs"] {
        let at = html.find(&format!("id=\"{pane}\"")).expect("curve pane");
        let svg = &html[at..at + html[at..].find("</svg>").expect("svg")];
        assert!(svg.contains("<path d=\"M"), "{pane} has no curve");
    }
    assert!(html.contains("programs evaluated</text>"));
    assert_eq!(
        rows(&html, "sortable sketches") as u64,
        v["rollouts"].as_u64().expect("rollouts")
    );
    assert_eq!(
        rows(&html, "rounds") as u64,
        v["rounds"].as_u64().expect("rounds")
    );
    let success = v["holdout"]["success_rate"].as_f64().expect("validated");
    assert!(
        html.contains(&format!(
            "success <b id=\"success-rate\">{:.1}%</b>",
            success * 100.0
        )),
        "the page's held-out success differs from the validation's {success}"
    );
    // The search seeds (five and one larger world) and the held-out seeds are listed; the
    // search seeds are drawn first.
    let search = v["search_seeds"].as_array().expect("search seeds").len();
    assert_eq!(search, 6, "{}", v["search_seeds"]);
    let counted = v["holdout"]["counted"].as_u64().expect("counted") as usize;
    assert_eq!(rows(&html, "sortable runs"), search + counted);
    assert_eq!(html.matches("<template id=\"anim-").count(), 16);
    assert_eq!(html.matches(" (search) · reward").count(), search);
}

/// A large evaluation stays small: every episode in the table, worst first, pictures of only
/// `--report-episodes` of them; the figures are `eval`'s.
#[test]
fn a_thousand_seed_eval_report_is_bounded_and_worst_first() {
    let d = scratch("eval");
    let page = d.join("topOff.html");
    let prog = "programs/karel/topOff.leftwall.regus";
    let args = ["eval", prog, "--env", "karel", "--seeds", "0..1000"];
    let plain = regusc(&[&args[..], &["--format", "json"]].concat());
    ok(&plain);
    let v = json(&plain);
    let o = regusc(&[&args[..], &["--report", page.to_str().expect("utf-8")]].concat());
    ok(&o);
    let html = std::fs::read_to_string(&page).expect("the report");
    assert_self_contained(&html);
    assert!(html.len() < 3_000_000, "{} bytes", html.len());
    assert_eq!(
        program_text(&html),
        std::fs::read_to_string(regusc_root().join(prog)).expect("program")
    );
    assert_eq!(rows(&html, "sortable runs"), 1000);
    assert_eq!(html.matches("<template id=\"anim-").count(), 16);
    let success = v["success_rate"].as_f64().expect("success");
    assert!(html.contains(&format!("{:.1}%</b>", success * 100.0)));
    assert!(success < 1.0, "the program fails some seeds");
    // Worst first: the first row is a failure with the lowest reward of all.
    let min = v["results"]
        .as_array()
        .expect("results")
        .iter()
        .map(|r| r["reward"].as_f64().expect("reward"))
        .fold(f64::INFINITY, f64::min);
    let body = &html[html.find("<table class=\"sortable runs\"").expect("table")..];
    let first = &body[body.find("<tbody>").expect("body")..];
    assert!(
        first.starts_with("<tbody><tr class=\"fail\">"),
        "{}",
        &first[..200]
    );
    assert!(first.contains(&format!("<td data-v=\"{min}\">")));
    // Fewer pictures on request.
    let small = d.join("small.html");
    ok(&regusc(
        &[
            &args[..],
            &[
                "--report",
                small.to_str().expect("utf-8"),
                "--report-episodes",
                "3",
            ],
        ]
        .concat(),
    ));
    let html = std::fs::read_to_string(&small).expect("the report");
    assert_eq!(html.matches("<template id=\"anim-").count(), 3);
    // Many more on request: at most 200, within 4 MB of pictures.
    let big = d.join("big.html");
    ok(&regusc(
        &[
            &args[..],
            &[
                "--report",
                big.to_str().expect("utf-8"),
                "--report-episodes",
                "100000",
            ],
        ]
        .concat(),
    ));
    let html = std::fs::read_to_string(&big).expect("the report");
    let drawn = html.matches("<template id=\"anim-").count();
    assert!((16..=200).contains(&drawn), "{drawn} episodes drawn");
    assert!(html.len() < 5_000_000, "{} bytes", html.len());
    assert_self_contained(&html);
}

fn regusc_root() -> PathBuf {
    crate::support::root()
}

/// Every domain's report plays the domain's own animation: the player's episode is exactly what
/// `run --svg --animate` draws for that seed, with its frame count and timing.
#[test]
fn every_domain_plays_its_own_animation() {
    let d = scratch("domains");
    for (env, prog, task, seeds) in [
        ("karel", "programs/karel/maze.regus", "maze", "3..5"),
        (
            "minigrid",
            "programs/minigrid/lockedRoom.regus",
            "lockedRoom",
            "1..3",
        ),
        (
            "highway",
            "programs/highway/highway.artifact.regus",
            "highway",
            "0..2",
        ),
        ("ant", "programs/ant/antS.regus", "antU", "0..2"),
        (
            "fetch",
            "programs/fetch/artifact/pickAndPlace.regus",
            "pickAndPlaceNoSlip",
            "0..2",
        ),
    ] {
        let page = d.join(format!("{env}.html"));
        ok(&regusc(&[
            "eval",
            prog,
            "--env",
            env,
            "--task",
            task,
            "--seeds",
            seeds,
            "--report",
            page.to_str().expect("utf-8"),
        ]));
        let html = std::fs::read_to_string(&page).expect("the report");
        assert_self_contained(&html);
        // Both episodes are drawn (two only, so the sample is every one); take the first seed's.
        let first: u64 = seeds
            .split("..")
            .next()
            .and_then(|s| s.parse().ok())
            .expect("seed");
        let svg_path = d.join(format!("{env}.svg"));
        ok(&regusc(&[
            "run",
            prog,
            "--env",
            env,
            "--task",
            task,
            "--seed",
            &first.to_string(),
            "--svg",
            svg_path.to_str().expect("utf-8"),
            "--animate",
        ]));
        let svg = std::fs::read_to_string(&svg_path).expect("svg");
        let inline = svg
            .trim()
            .replacen(r#" xmlns="http://www.w3.org/2000/svg""#, "", 1);
        let rerun = format!("--seed {first} --svg run.svg --animate");
        let template = html
            .split("<template ")
            .skip(1)
            .find(|t| t.contains(&rerun))
            .unwrap_or_else(|| panic!("{env}: no episode of seed {first}"));
        let body = &template[template.find('>').expect("tag") + 1..];
        let body = &body[..body.find("</template>").expect("closed")];
        assert_eq!(
            body, inline,
            "{env}: the player's SVG is not `run --svg --animate`'s"
        );
        let frames: usize = attr(template, "data-frames").parse().expect("frames");
        let dt: f64 = attr(template, "data-dt").parse().expect("dt");
        assert!(frames > 3 && dt > 0.0, "{env}: {frames} frames of {dt} s");
        assert!(body.contains("<animate"), "{env}: not animated");
    }
}

fn attr<'a>(tag: &'a str, name: &str) -> &'a str {
    let at = tag.find(&format!("{name}=\"")).expect("attribute") + name.len() + 2;
    &tag[at..at + tag[at..].find('"').expect("closed")]
}

/// A report that cannot be written is E0503, as every other output, for both commands.
#[test]
fn a_report_that_cannot_be_written_is_e0503() {
    let d = scratch("unwritable");
    let bad = d.join("no/such/dir/r.html");
    let bad = bad.to_str().expect("utf-8");
    for args in [
        vec![
            "eval",
            "programs/karel/maze.regus",
            "--env",
            "karel",
            "--seeds",
            "0..3",
            "--report",
            bad,
        ],
        vec![
            "synth", "--env", "karel", "--task", "topOff", "--report", bad,
        ],
    ] {
        let o = regusc(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("error[E0503]: cannot write"), "{err}");
        assert!(err.contains("hint:"), "{err}");
    }
}

/// A report is a function of its inputs: the same page with one worker thread or two (but for
/// the command line it names).
#[test]
fn an_eval_report_does_not_depend_on_the_thread_count() {
    let d = scratch("threads");
    let page = |threads: &str| {
        let path = d.join(format!("t{threads}.html"));
        ok(&regusc(&[
            "eval",
            "programs/karel/topOff.leftwall.regus",
            "--env",
            "karel",
            "--seeds",
            "0..200",
            "--threads",
            threads,
            "--report",
            path.to_str().expect("utf-8"),
        ]));
        let html = std::fs::read_to_string(&path).expect("the report");
        let cmd = html.find("<code class=\"cmd\">").expect("command");
        let end = cmd + html[cmd..].find("</code>").expect("closed");
        format!("{}{}", &html[..cmd], &html[end..])
    };
    let (one, two) = (page("1"), page("2"));
    assert!(one.contains("<template id=\"anim-15\""));
    assert!(one == two, "the pages differ with the thread count");
}

/// A report path that is not UTF-8 is written like any other (the page shows it lossily).
#[cfg(unix)]
#[test]
fn a_report_path_need_not_be_utf8() {
    use std::os::unix::ffi::OsStrExt;
    let d = scratch("non-utf8");
    let page = d.join(std::ffi::OsStr::from_bytes(b"r\xff.html"));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(["eval", "programs/karel/maze.regus", "--env", "karel"])
        .args(["--seeds", "0..2", "--report"])
        .arg(&page)
        .current_dir(crate::support::root())
        .output()
        .expect("binary runs");
    ok(&o);
    let html = std::fs::read_to_string(&page).expect("the report");
    assert!(html.contains("r\u{fffd}.html"));
}
