//! The command line, through the built binary.

use crate::support::regusc;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

fn code(o: &Output) -> i32 {
    o.status.code().expect("exit code")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", stdout(o)))
}

/// A scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    crate::support::scratch("cli", name)
}

use crate::support::write;

const FIG5B: &str = "programs/karel/cleanHouse.regus";

#[test]
fn check_good_and_bad() {
    let o = regusc(&["check", "--env", "karel", FIG5B]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let d = scratch("check");
    let bad = write(&d, "bad.regus", "turnleft();\nwhile (move()) { skip; }\n");
    let o = regusc(&["check", "--env", "karel", &bad]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.contains("error[E0101]") && err.contains("error[E0203]"),
        "{err}"
    );
    assert!(err.contains("did you mean `turnLeft`?"), "{err}");
    let o = regusc(&["check", "--env", "karel", "--format", "json", &bad]);
    assert_eq!(code(&o), 1);
    let v = json(&o);
    assert_eq!(v["errors"], 2);
    assert_eq!(v["diagnostics"][0]["code"], "E0101");
    assert_eq!(v["diagnostics"][0]["start"]["line"], 1);
    assert_eq!(v["diagnostics"][1]["start"]["line"], 2);
    assert_eq!(v["diagnostics"][1]["start"]["column"], 8);
}

#[test]
fn colour_is_a_choice() {
    let d = scratch("color");
    let bad = write(&d, "bad.regus", "jump();\n");
    let always = stderr(&regusc(&[
        "check", "--env", "karel", "--color", "always", &bad,
    ]));
    let never = stderr(&regusc(&[
        "check", "--env", "karel", "--color", "never", &bad,
    ]));
    assert!(always.contains("\u{1b}["), "{always:?}");
    assert!(!never.contains('\u{1b}'), "{never:?}");
}

#[test]
fn fmt_check_names_files_and_changes_nothing() {
    let d = scratch("fmt");
    let messy = "while(frontIsClear()){move();}\n";
    let f = write(&d, "messy.regus", messy);
    let o = regusc(&["fmt", "--check", &f]);
    assert_eq!(code(&o), 1);
    assert!(stdout(&o).contains("messy.regus"), "{}", stdout(&o));
    assert_eq!(std::fs::read_to_string(&f).expect("read"), messy);
    let o = regusc(&["fmt", &f]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&f).expect("read"),
        "while (frontIsClear()) {\n    move();\n}\n"
    );
    assert_eq!(code(&regusc(&["fmt", "--check", &f])), 0);
    // stdin to stdout
    let mut child = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("spawn");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(b"skip ;")
        .expect("write");
    let out = child.wait_with_output().expect("wait");
    assert_eq!(String::from_utf8_lossy(&out.stdout), "skip;\n");
    // A file that does not parse is a diagnostic, and is left alone.
    let broken = write(&d, "broken.regus", "while (x() {\n");
    let o = regusc(&["fmt", &broken]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("E0007"));
}

#[test]
fn run_reports_reward_steps_and_why_it_stopped() {
    let o = regusc(&[
        "run", FIG5B, "--env", "karel", "--seed", "3", "--format", "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["reward"], 1.0);
    assert_eq!(v["terminated_by"], "goal");
    assert_eq!(v["task"], "cleanHouse");
    assert!(v["steps"].as_u64().expect("steps") > 10);
    let human = stdout(&regusc(&["run", FIG5B, "--env", "karel", "--seed", "3"]));
    assert!(
        human.contains("reward 1  steps") && human.contains("terminated by goal"),
        "{human}"
    );
}

#[test]
fn run_trace_and_render() {
    let d = scratch("trace");
    let p = write(&d, "walk.regus", "move();\nturnLeft();\nput(marker);\n");
    let o = regusc(&[
        "run",
        &p,
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--trace",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    let trace = v["trace"].as_array().expect("trace");
    assert_eq!(trace.len(), 3);
    assert_eq!(trace[0]["skill"], "move");
    assert_eq!(trace[2]["line"], 3);
    assert_eq!(v["reward"], 0.0);
    let o = regusc(&[
        "run",
        &p,
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--render",
    ]);
    let out = stdout(&o);
    assert!(out.contains("after step 3 (put)"), "{out}");
    let svg = d.join("out.svg");
    let o = regusc(&[
        "run",
        &p,
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--svg",
        &svg.display().to_string(),
        "--animate",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(
        text.contains("<svg") && text.contains("animate"),
        "{}",
        &text[..text.len().min(200)]
    );
}

#[test]
fn annotations_are_checked_on_request() {
    let d = scratch("annot");
    let p = write(
        &d,
        "annot.regus",
        "@pre(frontIsClear())\nmove();\n@post(not frontIsClear())\nmove();\n",
    );
    let o = regusc(&[
        "run",
        &p,
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0);
    let o = regusc(&[
        "run",
        &p,
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--check-annotations",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 1);
    let v = json(&o);
    assert_eq!(v["terminated_by"], "annotation");
    assert_eq!(v["violation"]["code"], "E0301");
    assert_eq!(v["violation"]["start"]["line"], 3);
    assert!(stderr(&o).contains("postcondition violated"));
}

#[test]
fn eval_is_the_same_whatever_the_thread_count() {
    let args = |t: &str| {
        regusc(&[
            "eval",
            "programs/karel/maze.regus",
            "--env",
            "karel",
            "--seeds",
            "0..200",
            "--threads",
            t,
            "--format",
            "json",
        ])
    };
    let one = args("1");
    let two = args("2");
    assert_eq!(code(&one), 0, "{}", stderr(&one));
    assert_eq!(stdout(&one), stdout(&two));
    let v = json(&one);
    assert_eq!(v["episodes"], 200);
    assert_eq!(v["results"].as_array().expect("results").len(), 200);
    assert_eq!(v["results"][7]["seed"], 7);
    assert_eq!(v["success_rate"], 1.0);
}

#[test]
fn eval_on_world_files() {
    let dir = crate::support::root().join("../shared/data/karel-artifact-sample/maze");
    let o = regusc(&[
        "eval",
        "programs/karel/maze.regus",
        "--env",
        "karel",
        "--worlds",
        &dir.display().to_string(),
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    assert!(v["episodes"].as_u64().expect("n") >= 1);
    assert!(v["results"][0]["world"]
        .as_str()
        .expect("world")
        .ends_with(".world"));
}

#[test]
fn bad_world_files_are_diagnostics() {
    let d = scratch("world");
    let w = write(&d, "bad.world", "hero 1 1 east\ngrid\n#####\n#..#\n#####\n");
    let o = regusc(&[
        "run", FIG5B, "--env", "karel", "--task", "maze", "--world", &w,
    ]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.contains("error[E04") && err.contains("bad.world:4:"),
        "{err}"
    );
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(code(&regusc(&["frobnicate"])), 2);
    assert_eq!(code(&regusc(&["run", FIG5B, "--env", "karl"])), 2);
    let o = regusc(&["run", FIG5B, "--env", "karl"]);
    assert!(
        stderr(&o).contains("did you mean `karel`?"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        code(&regusc(&[
            "eval", FIG5B, "--env", "karel", "--seeds", "10..x"
        ])),
        2
    );
    assert_eq!(
        code(&regusc(&["run", FIG5B, "--env", "karel", "--task", "mase"])),
        2
    );
    assert_eq!(code(&regusc(&["check", "no/such/file.regus"])), 1);
}

#[test]
fn library_modules_from_lib_folders() {
    let d = scratch("lib");
    std::fs::create_dir_all(d.join("lib/skills")).expect("mkdir");
    write(
        &d,
        "lib/skills/cleaning.regus",
        "import karel;\n\n// Fig. 16: one floor of the house.\ndef clean_floor(o: marker) {\n    while (not present(o)) {\n        while (not present(o)) {\n            if (leftIsClear()) {\n                turnLeft();\n            }\n            if (not frontIsClear()) {\n                turnRight();\n            }\n            move();\n        }\n        pickUp(o);\n    }\n}\n",
    );
    let main = write(
        &d,
        "house.regus",
        "import skills.cleaning;\nclean_floor(marker);\n",
    );
    let lib = d.join("lib").display().to_string();
    let o = regusc(&[
        "run",
        &main,
        "--lib",
        &lib,
        "--task",
        "cleanHouse",
        "--seed",
        "5",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(json(&o)["reward"], 1.0);
    // Without the folder, the module is not found.
    let o = regusc(&["check", &main]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("E0105"), "{}", stderr(&o));
}

/// `regusc curriculum --seed N` shifts every task's search seed by N, and measures each written
/// program on fresh seeds too (none of them a search, check or evaluation seed), in its header
/// and its row.
#[test]
fn a_curriculum_with_a_shifted_seed_searches_other_seeds_and_measures_fresh_ones() {
    let out = scratch("curriculum-seed");
    let run = |shift: &str| -> serde_json::Value {
        let o = regusc(&[
            "curriculum",
            "programs/ant/curriculum.json",
            "--out",
            out.to_str().expect("path"),
            "--fresh",
            "--seed",
            shift,
            "--format",
            "json",
        ]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        json(&o)
    };
    let seeds = |v: &serde_json::Value| -> Vec<u64> {
        v["tasks"][0]["search_seeds"]
            .as_array()
            .expect("seeds")
            .iter()
            .map(|s| s.as_u64().expect("seed"))
            .collect()
    };
    let base = run("0");
    let shifted = run("3");
    assert_eq!(shifted["seed"], 3);
    assert_eq!(shifted["fresh_seeds"], "100000..101000");
    let (a, b) = (seeds(&base), seeds(&shifted));
    assert_eq!(a.len(), b.len());
    assert!(a.iter().zip(&b).all(|(x, y)| y == &(x + 3)), "{a:?} {b:?}");
    for t in shifted["tasks"].as_array().expect("tasks") {
        assert_eq!(t["status"], "solved", "{t}");
        let rate = t["fresh_success_rate"].as_f64().expect("fresh rate");
        let name = t["task"].as_str().expect("task");
        let written = std::fs::read_to_string(out.join(format!("{name}.regus"))).expect("written");
        let line = format!(
            "// measured on seeds 100000..101000: success {:.1}%",
            rate * 100.0
        );
        assert!(written.contains(&line), "{written}");
    }
    // Bad shifts are usage errors.
    let o = regusc(&[
        "curriculum",
        "programs/ant/curriculum.json",
        "--out",
        "x",
        "--seed",
        "-1",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}

/// A curriculum's program and its `lib/` modules, which import each other as `lib.x`, check and
/// run as they are: every module's imports are searched from the main file's folder, and a module
/// of a folder `lib/` checked on its own finds its siblings.
#[test]
fn curriculum_modules_find_each_other() {
    let o = regusc(&[
        "check",
        "programs/minigrid/lib/roomGet.regus",
        "--env",
        "minigrid",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = regusc(&[
        "run",
        "programs/minigrid/lockedRoom.regus",
        "--env",
        "minigrid",
        "--seed",
        "3",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stdout(&o).contains("terminated by goal"), "{}", stdout(&o));
    // Elsewhere, `lib.x` is still looked for where it says.
    let d = scratch("not-a-package");
    let p = write(
        &d,
        "main.regus",
        "import minigrid;
import lib.roomGet;
roomGet(key);
",
    );
    let o = regusc(&["check", &p]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("E0105"), "{}", stderr(&o));
}

#[test]
fn world_files_written_by_regusc_run_the_same() {
    let d = scratch("worldout");
    let w = d.join("maze3.world").display().to_string();
    let o = regusc(&["world", "--task", "maze", "--seed", "3", "--out", &w]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&w).expect("written");
    assert!(
        text.contains("task maze") && text.contains("\ngrid\n"),
        "{text}"
    );
    let from_seed = json(&regusc(&[
        "run",
        "programs/karel/maze.regus",
        "--env",
        "karel",
        "--seed",
        "3",
        "--format",
        "json",
    ]));
    let from_file = json(&regusc(&[
        "run",
        "programs/karel/maze.regus",
        "--env",
        "karel",
        "--world",
        &w,
        "--format",
        "json",
    ]));
    for k in ["reward", "steps", "terminated_by"] {
        assert_eq!(from_seed[k], from_file[k], "{k}");
    }
}

/// Bad world files, through `regusc run --world`: exit 1, the code named in the file's header, and
/// the rendered diagnostic (with line and column) in the snapshot.
#[test]
fn bad_world_files() {
    let noop = "tests/fixtures/worlds/skip.regus";
    insta::glob!("../fixtures", "worlds/*.world", |path| {
        let rel = path
            .strip_prefix(crate::support::root())
            .expect("in crate")
            .display()
            .to_string();
        let text = std::fs::read_to_string(path).expect("utf-8");
        let expect = crate::support::header(&text, "expect");
        let mut args = vec!["run", noop, "--env", "karel", "--world", rel.as_str()];
        let extra = crate::support::header(&text, "args");
        let extra: Vec<&str> = extra.iter().flat_map(|a| a.split_whitespace()).collect();
        args.extend(extra);
        let o = regusc(&args);
        assert_eq!(code(&o), 1, "{rel}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(
            err.contains(&format!("error[{}]", expect[0])),
            "{rel}: {err}"
        );
        insta::assert_snapshot!(format!("----- WORLD\n{text}----- STDERR\n{err}"));
    });
}

#[test]
fn missing_task_and_unwritable_output() {
    let d = scratch("notask");
    let p = write(&d, "walk.regus", "move();\n");
    let o = regusc(&["run", &p, "--env", "karel"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("error[E0505]"), "{}", stderr(&o));
    let bad = d.join("no/such/dir/out.svg").display().to_string();
    let o = regusc(&["run", &p, "--env", "karel", "--task", "maze", "--svg", &bad]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("error[E0503]"), "{}", stderr(&o));
}

/// `--search-log`: a line of JSON per pop, in order, and the same search as without it.
#[test]
fn synth_search_log_has_every_pop() {
    let d = scratch("search-log");
    let log = d.join("pops.jsonl").display().to_string();
    let args = [
        "synth",
        "--env",
        "karel",
        "--task",
        "fourCorners",
        "--holdout",
        "100",
    ];
    let plain = regusc(&args);
    let mut with = args.to_vec();
    with.extend(["--search-log", log.as_str()]);
    let logged = regusc(&with);
    assert_eq!(code(&logged), 0, "{}", stderr(&logged));
    let program = |o: &std::process::Output| {
        stdout(o)
            .lines()
            .filter(|l| !l.starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(program(&plain), program(&logged), "the log changes nothing");
    let text = std::fs::read_to_string(&log).expect("written");
    let pops: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect();
    assert!(!pops.is_empty());
    assert_eq!(pops[0]["pop"], 1, "{}", pops[0]);
    for w in pops.windows(2) {
        let (a, b) = (w[0]["pop"].as_u64().unwrap(), w[1]["pop"].as_u64().unwrap());
        assert!(
            b == a + 1 || b == 1,
            "pops count up within a completion: {a} then {b}"
        );
    }
    for p in &pops {
        let stop = p["stop"].as_str().expect("stop");
        assert!(
            ["hole block at ", "hole branch at ", "breakpoint at "]
                .iter()
                .any(|k| stop.starts_with(k)),
            "{stop}"
        );
        assert!(p["program"]
            .as_str()
            .is_some_and(|t| t.contains("??") || stop.starts_with("breakpoint")));
        assert_eq!(p["round"], 1);
    }
    let o = regusc(&[
        "synth",
        "--task",
        "fourCorners",
        "--search-log",
        "/nonexistent/dir/x.jsonl",
    ]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("error[E0503]"), "{}", stderr(&o));
}

/// By default the annotations are widened over every seed the program ran on, so that
/// `run --check-annotations` holds on the held-out seeds too; `--widen false` writes the same
/// program with the conditions the search inferred.
#[test]
fn synth_widen_makes_the_annotations_hold_on_held_out_seeds() {
    let d = scratch("widen");
    // Without the default's search seed of a larger maze, whose runs already reach every
    // state the held-out mazes do: the search seeds alone infer narrower conditions.
    let args = [
        "synth",
        "--env",
        "karel",
        "--task",
        "maze",
        "--holdout",
        "100",
        "--larger-search",
        "0",
    ];
    let mut without = args.to_vec();
    without.extend(["--widen", "false"]);
    let plain = stdout(&regusc(&without));
    let path = d.join("maze.regus").display().to_string();
    let mut with = args.to_vec();
    with.extend(["--out", path.as_str()]);
    let o = regusc(&with);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let widened = std::fs::read_to_string(&path).expect("written");
    let body = |t: &str| {
        t.lines()
            .filter(|l| !l.trim_start().starts_with("//") && !l.trim_start().starts_with('@'))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(&plain), body(&widened), "only the annotations differ");
    let annotations = |t: &str| {
        t.lines()
            .filter(|l| l.trim_start().starts_with('@'))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_ne!(
        annotations(&plain),
        annotations(&widened),
        "widening changes some annotation"
    );
    for seed in (100_000..100_100).step_by(5) {
        let o = regusc(&[
            "run",
            &path,
            "--seed",
            &seed.to_string(),
            "--check-annotations",
        ]);
        assert_eq!(code(&o), 0, "seed {seed}: {}", stderr(&o));
    }
}

#[test]
fn synth_writes_a_program_that_runs() {
    let d = scratch("synth");
    let out = d.join("topOff.regus").display().to_string();
    let curve = d.join("curve.csv").display().to_string();
    let plot = d.join("curve.svg").display().to_string();
    let o = regusc(&[
        "synth",
        "--env",
        "karel",
        "--task",
        "topOff",
        "--holdout",
        "100",
        "--out",
        &out,
        "--curve",
        &curve,
        "--plot",
        &plot,
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["found"], true);
    let rows = std::fs::read_to_string(&curve).expect("curve written");
    assert!(
        rows.starts_with("round,rollout,environment_steps,programs,best_reward,seconds\n"),
        "{rows}"
    );
    let svg = std::fs::read_to_string(&plot).expect("plot written");
    assert!(svg.starts_with("<svg") && svg.contains("<path "), "{svg}");
    assert!(svg.contains("--task topOff --seed 0"), "{svg}");
    assert_eq!(
        rows.lines().count(),
        1 + v["rollouts"].as_u64().expect("rollouts") as usize
    );
    assert_eq!(
        v["curve"].as_array().expect("curve").len(),
        rows.lines().count() - 1
    );
    assert_eq!(v["holdout"]["success_rate"], 1.0);
    assert!(v["environment_steps"].as_u64().expect("steps") > 0);
    let text = std::fs::read_to_string(&out).expect("written");
    assert!(
        text.starts_with("// Synthesized by `regusc synth"),
        "{text}"
    );
    assert_eq!(code(&regusc(&["check", &out])), 0);
    assert_eq!(code(&regusc(&["fmt", "--check", &out])), 0);
    let o = regusc(&[
        "run",
        &out,
        "--seed",
        "1000",
        "--check-annotations",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(json(&o)["reward"], 1.0);
    // A sketch the synthesizer cannot complete is a diagnostic.
    let sketch = write(
        &d,
        "bad.sketch.regus",
        "while (frontIsClear() and leftIsClear()) {\n    ??\n}\n",
    );
    let o = regusc(&["synth", "--task", "maze", "--sketch", &sketch]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("error[E0510]"), "{}", stderr(&o));
    for bad in [
        &["--timeout", "-1"][..],
        &["--cp", "nan"],
        &["--threads", "0"],
        &["--uct", "median"],
        &["--close-exiting-loops", "maybe"],
        &["--keep-loop-exits", "maybe"],
        &["--multi-loop-pops", "many"],
        &["--keep-sketch", "sometimes"],
        &["--enough", "1.5"],
        &["--enough", "-0.1"],
        &["--branch-loops", "maybe"],
        &["--merge-after-branch", "maybe"],
    ] {
        let mut args = vec!["synth", "--task", "maze"];
        args.extend_from_slice(bad);
        assert_eq!(code(&regusc(&args)), 2, "{bad:?}");
    }
}

#[test]
fn synth_keep_loop_exits_through_the_binary() {
    // fourCorners' artifact program puts its markers inside `while (not present(marker))`:
    // `--keep-loop-exits` forbids that, so this sketch has no completion with it.
    let d = scratch("synth-exits");
    let sketch = write(
        &d,
        "marker.sketch.regus",
        "while (not present(marker)) {\n    ??\n}\n??\n",
    );
    let run = |extra: &[&str]| {
        let mut args = vec![
            "synth",
            "--task",
            "fourCorners",
            "--sketch",
            &sketch,
            "--rounds",
            "1",
            "--holdout",
            "50",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        let o = regusc(&args);
        json(&o)
    };
    let plain = run(&[]);
    assert_eq!(plain["found"], true, "{plain}");
    assert!(plain["program"]
        .as_str()
        .is_some_and(|p| p.contains("put(marker);")));
    let kept = run(&["--keep-loop-exits"]);
    assert_eq!(kept["found"], false, "{kept}");
    assert!(kept["programs_evaluated"].as_u64().is_some_and(|n| n > 0));
}

#[test]
fn synth_writes_the_curve_as_json_and_does_not_depend_on_threads() {
    let d = scratch("synth-json");
    let mut programs = Vec::new();
    for threads in ["1", "2"] {
        let curve = d.join(format!("curve{threads}.json")).display().to_string();
        let o = regusc(&[
            "synth",
            "--task",
            "fourCorners",
            "--holdout",
            "50",
            "--threads",
            threads,
            "--uct",
            "mean",
            "--cp",
            "0.5",
            "--curve",
            &curve,
        ]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
        let rows: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&curve).expect("curve")).expect("json");
        let rows = rows.as_array().expect("an array");
        assert!(!rows.is_empty());
        assert_eq!(rows.last().expect("a row")["best_reward"], 1.0);
        assert_eq!(rows[0]["round"], 1);
        // The header's wall time differs between runs; the rest must not.
        let text: String = stdout(&o)
            .lines()
            .filter(|l| !l.contains(" s."))
            .map(|l| format!("{l}\n"))
            .collect();
        programs.push(text);
    }
    assert_eq!(programs[0], programs[1]);
}

#[cfg(unix)]
#[test]
fn ctrl_c_writes_the_best_program_so_far_marked_partial() {
    let d = scratch("synth-int");
    let out = d.join("doorKey.regus").display().to_string();
    // doorKey takes far longer than the test waits: the interrupt lands mid-search.
    let child = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(["synth", "--task", "doorKey", "--out", &out])
        .current_dir(crate::support::root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let o = child.wait_with_output().expect("exits");
    assert_eq!(code(&o), 130, "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).expect("written");
    assert!(
        text.contains("// PARTIAL:") && text.contains("before Ctrl-C"),
        "{text}"
    );
    // The partial program is still a program.
    assert_eq!(code(&regusc(&["check", &out])), 0, "{text}");
}

/// MiniGrid through the binary: a run drawn in the terminal and as SVG, a world file written and
/// read back, an evaluation as JSON, and the type error of the paper's Sec. 3.
#[test]
fn minigrid_run_render_and_svg() {
    let p = "programs/minigrid/doorKey8x8.regus";
    let o = regusc(&["run", p, "--env", "minigrid", "--seed", "5", "--render"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.starts_with("initial state:\n################\n"),
        "{out}"
    );
    assert!(out.contains("after step 1 ("), "{out}");
    assert!(out.contains("carrying a yellow key"), "{out}");
    assert!(
        out.trim_end()
            .ends_with("terminated by goal  (task doorKey8x8, seed 5)"),
        "{out}"
    );
    assert!(!out.contains('\x1b'), "no colour into a pipe");
    let coloured = stdout(&regusc(&[
        "--color", "always", "run", p, "--env", "minigrid", "--seed", "5", "--render",
    ]));
    assert!(
        coloured.contains("\x1b[33mLy\x1b[0m"),
        "a yellow locked door"
    );
    let d = scratch("minigrid-svg");
    let svg = d.join("run.svg");
    let o = regusc(&[
        "run",
        p,
        "--env",
        "minigrid",
        "--seed",
        "5",
        "--svg",
        &svg.display().to_string(),
        "--animate",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(
        text.contains("<title>MiniGrid: doorKey8x8</title>") && text.contains("animateTransform")
    );
}

#[test]
fn minigrid_world_files_round_trip_and_eval_json() {
    let d = scratch("minigrid-world");
    let w = d.join("lr.world").display().to_string();
    let o = regusc(&[
        "world",
        "--env",
        "minigrid",
        "--task",
        "lockedRoom",
        "--seed",
        "12",
        "--out",
        &w,
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = std::fs::read_to_string(&w).expect("written");
    assert!(text.contains("task lockedRoom\nagent "), "{text}");
    let run = |start: &[&str]| {
        let mut args = vec![
            "run",
            "programs/minigrid/lockedRoom.regus",
            "--env",
            "minigrid",
            "--format",
            "json",
        ];
        args.extend_from_slice(start);
        json(&regusc(&args))
    };
    let (from_seed, from_file) = (run(&["--seed", "12"]), run(&["--world", &w]));
    for k in ["reward", "steps", "terminated_by", "skills"] {
        assert_eq!(from_seed[k], from_file[k], "{k}");
    }
    assert_eq!(from_seed["terminated_by"], "goal");
    // The gym id is a task name too; a world of one task does not run as another.
    let o = regusc(&[
        "run",
        "programs/minigrid/lockedRoom.regus",
        "--env",
        "minigrid",
        "--world",
        &w,
        "--task",
        "MiniGrid-DoorKey-8x8-v0",
    ]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("error[E0417]"), "{}", stderr(&o));
    let bad = write(
        &d,
        "bad.world",
        "agent 1 1 east\ngrid\n######\n##Kq##\n######\n",
    );
    let o = regusc(&[
        "run",
        "programs/minigrid/lockedRoom.regus",
        "--env",
        "minigrid",
        "--world",
        &bad,
    ]);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("error[E0409]") && stderr(&o).contains(":4:3"),
        "{}",
        stderr(&o)
    );
    let o = regusc(&[
        "eval",
        "programs/minigrid/unlockPickup.regus",
        "--env",
        "minigrid",
        "--seeds",
        "1..41",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["task"], "unlockPickup");
    assert_eq!(v["episodes"], 40);
    assert_eq!(v["success_rate"], 1.0);
    assert_eq!(v["results"][0]["seed"], 1);
}

#[test]
fn minigrid_pickup_door_is_a_type_error() {
    let d = scratch("minigrid-type");
    let p = write(&d, "bad.regus", "import minigrid;\npickup(door);\n");
    let o = regusc(&["check", &p]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(
        err.contains("error[E0202]") && err.contains("`pickup` expects an object of type `item`"),
        "{err}"
    );
    assert!(
        err.contains("hint: pass an object of type `item`: `ball`, `box`, `key`"),
        "{err}"
    );
    let o = regusc(&["run", &p, "--env", "minigrid", "--task", "doorKey8x8"]);
    assert_eq!(code(&o), 1, "a program with an error never runs");
    assert!(stdout(&o).is_empty());
}

/// `synth --env minigrid` runs over the domain's whole vocabulary (a tiny budget: it finds nothing
/// and says so).
#[test]
fn minigrid_synth_runs() {
    let o = regusc(&[
        "synth",
        "--env",
        "minigrid",
        "--task",
        "randomCrossing",
        "--rollouts",
        "1",
        "--pops",
        "20",
        "--lambda",
        "0.5",
        "--rounds",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let v = json(&o);
    assert_eq!(v["task"], "randomCrossing");
    assert_eq!(v["found"], false);
    let program = v["program"].as_str().expect("program text");
    // The header's command names the search settings given, so that it finds the program again.
    assert!(
        program.starts_with("// Synthesized by `regusc synth --env minigrid --task randomCrossing --seed 0 --pops 20 --lambda 0.5`.\n// PARTIAL"),
        "{program}"
    );
    assert!(program.contains("import minigrid;"), "{program}");
}

/// Highway through the binary: a seed's scene as a world file runs exactly as the seed does,
/// `--render` draws the road, `--svg --animate` animates every vehicle, and a bad world file is a
/// diagnostic.
#[test]
fn highway_worlds_pictures_and_diagnostics_through_the_binary() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("cli", "highway");
    let world = regusc(&[
        "world", "--env", "highway", "--task", "highway", "--seed", "3",
    ]);
    assert!(world.status.success());
    let text = String::from_utf8(world.stdout).expect("utf-8");
    assert!(
        text.contains("\nego ") && text.matches("\nvehicle ").count() == 20,
        "{text}"
    );
    let w = write(&dir, "s3.world", &text);
    let prog = "programs/highway/highway.artifact.regus";
    let json = crate::support::regusc_json;
    let by_seed = json(&[
        "run", prog, "--env", "highway", "--seed", "3", "--format", "json",
    ]);
    let by_world = json(&[
        "run", prog, "--env", "highway", "--world", &w, "--format", "json",
    ]);
    assert_eq!(by_seed["reward"], by_world["reward"]);
    assert_eq!(by_seed["steps"], by_world["steps"]);
    assert_eq!(by_seed["terminated_by"], by_world["terminated_by"]);
    let render = regusc(&["run", prog, "--env", "highway", "--seed", "3", "--render"]);
    let shown = String::from_utf8(render.stdout).expect("utf-8");
    assert!(
        shown.contains('E') && shown.contains("target lane"),
        "{shown}"
    );
    let svg = dir.join("road.svg");
    let svg_arg = svg.display().to_string();
    let out = regusc(&[
        "run",
        prog,
        "--env",
        "highway",
        "--seed",
        "3",
        "--svg",
        &svg_arg,
        "--animate",
    ]);
    assert!(out.status.success());
    let svg = std::fs::read_to_string(&svg).expect("svg");
    // Per vehicle, its position and its heading.
    assert_eq!(svg.matches(r#"type="translate""#).count(), 21);
    assert_eq!(svg.matches(r#"type="rotate""#).count(), 21);
    let bad = write(&dir, "bad.world", "ego 9 10 25\n");
    let out = regusc(&["run", prog, "--env", "highway", "--world", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error[E0413]") && err.contains("bad.world:1:1"),
        "{err}"
    );
}

/// `regusc synth --env fetch` completes the artifact's start sketch unless told otherwise: with a
/// budget too small to find anything, the partial program is the sketch with its hole filled by
/// nothing; `--start-sketch false` searches the tree of sketches from the empty program instead.
#[test]
fn fetch_synthesis_starts_from_the_artifacts_sketch() {
    use crate::support::regusc;
    let synth = |start: &str| {
        let out = regusc(&[
            "synth",
            "--env",
            "fetch",
            "--task",
            "pickAndPlace",
            "--rollouts",
            "1",
            "--pops",
            "5",
            "--rounds",
            "1",
            "--holdout",
            "10",
            "--start-sketch",
            start,
        ]);
        // Nothing found within the budget: the partial program is written, with exit code 1.
        assert_eq!(
            out.status.code(),
            Some(1),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).expect("utf-8");
        assert!(text.contains("// PARTIAL"), "{text}");
        text
    };
    let started = synth("true");
    assert!(
        started.contains("\nwhile (not atGoal(block)) {\n") && started.contains("    idle();\n}"),
        "{started}"
    );
    let tree = synth("false");
    assert!(!tree.contains("while (not atGoal(block))"), "{tree}");
}

/// Fetch through the binary: a seed's world file runs as the seed does (the slip's stream is in
/// the file), the terminal summary and the animated SVG show the episode, a bad world file is a
/// diagnostic.
#[test]
fn fetch_worlds_pictures_and_diagnostics_through_the_binary() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("cli", "fetch");
    let world = regusc(&[
        "world",
        "--env",
        "fetch",
        "--task",
        "pickAndPlace",
        "--seed",
        "7",
    ]);
    assert!(world.status.success());
    let text = String::from_utf8(world.stdout).expect("utf-8");
    assert!(
        text.contains("\nblock ") && text.contains("\ngoal ") && text.contains("seed 7"),
        "{text}"
    );
    let w = write(&dir, "s7.world", &text);
    let prog = "programs/fetch/artifact/pickAndPlace.regus";
    let json = crate::support::regusc_json;
    let by_seed = json(&[
        "run",
        prog,
        "--env",
        "fetch",
        "--task",
        "pickAndPlace",
        "--seed",
        "7",
        "--format",
        "json",
    ]);
    let by_world = json(&[
        "run", prog, "--env", "fetch", "--world", &w, "--format", "json",
    ]);
    assert_eq!(by_seed["reward"], by_world["reward"]);
    assert_eq!(by_seed["steps"], by_world["steps"]);
    let render = regusc(&["run", prog, "--env", "fetch", "--seed", "7", "--render"]);
    let shown = String::from_utf8(render.stdout).expect("utf-8");
    assert!(
        shown.contains("closeGripper") && shown.contains("fingers"),
        "{shown}"
    );
    let svg = dir.join("fetch.svg");
    let svg_arg = svg.display().to_string();
    let out = regusc(&[
        "run",
        "programs/fetch/artifact/hook.regus",
        "--env",
        "fetch",
        "--task",
        "hook",
        "--seed",
        "2",
        "--svg",
        &svg_arg,
        "--animate",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&svg).expect("svg");
    // Top and side views of the hook, the block and the pads (two from above, one from the side).
    assert_eq!(svg.matches(r#"type="translate""#).count(), 7, "{svg}");
    let bad = write(&dir, "bad.world", "block 1.3 0.7 0.41\ngoal 1.3 0.7 0.5\n");
    let out = regusc(&["run", prog, "--env", "fetch", "--world", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("E0413") && err.contains("inside the table"),
        "{err}"
    );
}

#[test]
fn karel_worlds_of_other_sizes() {
    // `world --size` writes a larger world whose fuel is scaled to the area, and `run --world`
    // reads it back to the same episode `run --size` draws.
    let o = regusc(&["world", "--task", "maze", "--seed", "3", "--size", "16"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("max_steps 545"), "{text}");
    assert_eq!(
        text.lines()
            .filter(|l| l.len() == 16 && l.starts_with('#'))
            .count(),
        16,
        "{text}"
    );
    let d = crate::support::scratch("cli", "sized");
    let world = crate::support::write(&d, "m16.world", &text);
    let from_world = regusc(&[
        "run",
        "programs/karel/maze.regus",
        "--env",
        "karel",
        "--world",
        &world,
        "--format",
        "json",
    ]);
    let from_size = regusc(&[
        "run",
        "programs/karel/maze.regus",
        "--env",
        "karel",
        "--task",
        "maze",
        "--seed",
        "3",
        "--size",
        "16",
        "--format",
        "json",
    ]);
    assert_eq!(code(&from_size), 0, "{}", stderr(&from_size));
    assert_eq!(json(&from_world)["steps"], json(&from_size)["steps"]);
    assert_eq!(json(&from_size)["reward"], 1.0);
    // The library's wall follower solves mazes three times the default side.
    let o = regusc(&[
        "eval",
        "programs/karel/maze.regus",
        "--env",
        "karel",
        "--task",
        "maze",
        "--size",
        "24",
        "--seeds",
        "0..50",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(json(&o)["success_rate"], 1.0);
    // Fixed layouts and sides out of range are E0513 (a usage error, exit 2).
    for (task, size, message) in [
        ("doorKey", "16", "draws worlds of one size only"),
        ("maze", "4", "cannot draw worlds of side 4"),
        ("seeder", "65", "cannot draw worlds of side 65"),
    ] {
        let o = regusc(&["world", "--task", task, "--size", size]);
        assert_eq!(code(&o), 2, "{task} {size}");
        assert!(
            stderr(&o).contains("E0513") && stderr(&o).contains(message),
            "{}",
            stderr(&o)
        );
        let o = regusc(&[
            "eval",
            &format!("programs/karel/{task}.regus"),
            "--env",
            "karel",
            "--task",
            task,
            "--size",
            size,
            "--seeds",
            "0..3",
        ]);
        assert_eq!(code(&o), 2, "{task} {size}");
        assert!(stderr(&o).contains("E0513"), "{}", stderr(&o));
    }
    let o = regusc(&[
        "world",
        "--env",
        "minigrid",
        "--task",
        "doorKey8x8",
        "--size",
        "10",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("E0513"), "{}", stderr(&o));
}

#[test]
fn eval_counts_the_episodes_that_violate_an_annotation() {
    // seeder's hero starts anywhere, facing any way: on some seeds it faces the border.
    let d = crate::support::scratch("cli", "annotations");
    let prog = crate::support::write(
        &d,
        "seeder.regus",
        "import karel;\n@pre(frontIsClear())\n@post(true)\nmove();\nput(marker);\n",
    );
    let args = [
        "eval",
        prog.as_str(),
        "--env",
        "karel",
        "--seeds",
        "0..200",
        "--format",
        "json",
    ];
    let plain = json(&regusc(&args));
    assert!(plain.get("annotation_violations").is_none());
    let o = regusc(&[&args[..], &["--check-annotations"]].concat());
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v = json(&o);
    let n = v["annotation_violations"].as_u64().expect("a count");
    let results = v["results"].as_array().expect("results");
    let pre = results.iter().filter(|r| r["violation"] == "pre").count() as u64;
    let stopped = results
        .iter()
        .filter(|r| r["terminated_by"] == "annotation")
        .count() as u64;
    assert!((1..200).contains(&n), "{n}");
    assert_eq!((pre, stopped), (n, n));
    // The same count, and where the first one is, in the summary.
    let o = regusc(&[
        "eval",
        prog.as_str(),
        "--env",
        "karel",
        "--seeds",
        "0..200",
        "--check-annotations",
    ]);
    let text = stdout(&o);
    assert!(
        text.contains(&format!(
            "annotations: violated on {n} of 200 episodes (first: seed "
        )) && text.contains("the @pre at 2:1)"),
        "{text}"
    );
}

/// `--body mujoco` gives Fetch MuJoCo's fingers (closed at reset, two closes to grasp, the soft
/// pads' creep) for `eval`: the artifact's program, which opens before it grasps, still succeeds,
/// while the pick-and-place program synthesized with the default gripper until 2026-12-25, which
/// never opens before its first `moveDown` (the default gripper is open at reset and grasps with
/// one close), fails every seed, as it does in MuJoCo (1 of 300, `bench/fetch.md`). An unknown
/// body is a diagnostic.
#[test]
fn fetchs_mujoco_gripper_through_the_binary() {
    use crate::support::{regusc, regusc_json};
    fn body_args<'a>(mut args: Vec<&'a str>, body: Option<&'a str>) -> Vec<&'a str> {
        if let Some(b) = body {
            args.extend(["--body", b]);
        }
        args
    }
    let artifact = "programs/fetch/artifact/pickAndPlace.regus";
    let dir = scratch("fetch-body");
    let never_path = write(
        &dir,
        "never-opens.regus",
        "import fetch;\n\nwhile (not atGoal(block)) {\n    if (belowGripper(block)) {\n        if (inGripper(block)) {\n            if (not grasped(block)) {\n                closeGripper();\n            }\n            if (not inGripper(block)) {\n                if (not belowGripper(block)) {\n                    closeGripper();\n                    moveAbove(block);\n                }\n                openGripper();\n            } else {\n                moveToGoal(block);\n            }\n        } else {\n            moveDown(block);\n        }\n    } else {\n        moveAbove(block);\n    }\n    idle();\n}\n",
    );
    let never = never_path.as_str();
    let eval = |prog: &str, body: Option<&str>| -> f64 {
        let args = vec![
            "eval",
            prog,
            "--env",
            "fetch",
            "--task",
            "pickAndPlaceNoSlip",
            "--seeds",
            "0..8",
            "--format",
            "json",
        ];
        regusc_json(&body_args(args, body))["success_rate"]
            .as_f64()
            .expect("success_rate")
    };
    assert!(eval(artifact, Some("mujoco")) >= 0.75);
    assert!(eval(never, None) >= 0.75);
    assert_eq!(eval(never, Some("rapier")), eval(never, None));
    assert_eq!(eval(never, Some("mujoco")), 0.0);
    let out = regusc(&["eval", artifact, "--env", "fetch", "--body", "mujo"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("mujoco") && err.contains("rapier"), "{err}");

    // A world file's `body` line picks the gripper too, and `--body` overrides it.
    let world = regusc(&[
        "world",
        "--env",
        "fetch",
        "--task",
        "pickAndPlaceNoSlip",
        "--seed",
        "1",
    ]);
    assert!(world.status.success());
    let text = String::from_utf8(world.stdout).expect("utf-8");
    assert!(!text.contains("body"), "{text}");
    let plain = write(&dir, "plain.world", &text);
    let mujoco = write(&dir, "mujoco.world", &format!("{text}body mujoco\n"));
    let end = |world: &str, body: Option<&str>| -> String {
        let args = vec![
            "run", never, "--env", "fetch", "--world", world, "--format", "json",
        ];
        regusc_json(&body_args(args, body))["terminated_by"]
            .as_str()
            .expect("terminated_by")
            .to_string()
    };
    assert_eq!(end(&plain, None), "goal");
    assert_eq!(end(&mujoco, None), "fuel");
    assert_eq!(end(&mujoco, Some("rapier")), "goal");
    assert_eq!(end(&plain, Some("mujoco")), "fuel");
    let bad = write(&dir, "bad.world", &format!("{text}body gripper\n"));
    let out = regusc(&["run", never, "--env", "fetch", "--world", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("error[E0420]") && err.contains("mujoco"),
        "{err}"
    );
}
