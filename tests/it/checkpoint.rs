//! `regusc synth --checkpoint` and `--resume`: a search killed midway goes on from its last
//! checkpoint to the program the uninterrupted search finds (#20).

use crate::support::{regusc, scratch};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The search every test here runs: maze with λ 0.04 (the artifact's for maze; the default 0.2
/// solves it in 9 rollouts), cut to 40 rollouts so that it takes a few seconds (it finds no
/// program so soon, and exits 1 with the best partial one). It deepens a sketch after its 17th
/// rollout (`synth::Config::deepen`), so a checkpoint after that holds the deepening's state.
const SEARCH: [&str; 11] = [
    "synth",
    "--task",
    "maze",
    "--lambda",
    "0.04",
    "--rollouts",
    "40",
    "--holdout",
    "50",
    "--format",
    "json",
];

/// The JSON a search printed, without what differs between two runs of it: the seconds.
fn outcome(stdout: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(stdout).expect("json");
    let program = v["program"].as_str().expect("program");
    // The header's line of figures ends in the seconds the search took.
    let program: Vec<&str> = program
        .lines()
        .filter(|l| !l.contains("environment steps,"))
        .collect();
    v["program"] = program.join("\n").into();
    for key in ["wall_seconds", "curve"] {
        v.as_object_mut().expect("object").remove(key);
    }
    v
}

/// The rollouts of the round under way that a checkpoint file holds (0 without one).
fn rollouts_in(file: &Path) -> u64 {
    std::fs::read(file)
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|v| v["search"]["rollouts"].as_u64())
        .unwrap_or(0)
}

/// Start the search with a checkpoint written after every rollout, and wait until the
/// checkpoint holds at least `rollouts` rollouts of the search.
fn start_until(file: &Path, rollouts: u64) -> Child {
    let mut child = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(SEARCH)
        .args(["--checkpoint", file.to_str().expect("utf-8")])
        .args(["--checkpoint-every", "0"])
        .current_dir(crate::support::root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let started = Instant::now();
    loop {
        if rollouts_in(file) >= rollouts {
            return child;
        }
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the search ended ({status}) before its checkpoint held {rollouts} rollouts");
        }
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no checkpoint"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The exit code and [`outcome`] of a search run to its end.
fn whole() -> (Option<i32>, serde_json::Value) {
    let out = regusc(&SEARCH);
    (out.status.code(), outcome(&out.stdout))
}

/// The exit code and [`outcome`] of a resumed search, and how many rollouts it ran itself (its
/// learning curve has a row for each).
fn resume(file: &Path) -> ((Option<i32>, serde_json::Value), usize) {
    let out = regusc(&[
        "synth",
        "--resume",
        file.to_str().expect("utf-8"),
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let ran = v["curve"].as_array().map_or(0, Vec::len);
    ((out.status.code(), outcome(&out.stdout)), ran)
}

#[test]
fn a_killed_search_resumes_to_the_program_of_an_uninterrupted_one() {
    let dir = scratch("checkpoint", "killed");
    let whole = whole();
    assert_eq!(whole.1["rollouts"], 40, "{whole:?}");
    assert!(
        whole.1["programs_evaluated"].as_u64() > Some(0),
        "{whole:?}"
    );

    // SIGKILL: nothing is written at the end; the last checkpoint written stands.
    let file = dir.join("killed.json");
    let mut child = start_until(&file, 20);
    child.kill().expect("kill");
    let _ = child.wait();
    let cp: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&file).expect("checkpoint")).expect("json");
    let at = cp["search"]["rollouts"].as_u64().expect("rollouts");
    assert!((20..40).contains(&at), "killed after {at} rollouts");
    let (resumed, ran) = resume(&file);
    assert_eq!(resumed, whole);
    // It went on from the checkpoint: the rollouts before it were not run again.
    assert!(ran <= 40 - at as usize, "{ran} rollouts after {at}");
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["killed.json"], "{names:?}");
}

#[test]
fn sigterm_stops_a_search_with_a_checkpoint_to_resume_from() {
    let dir = scratch("checkpoint", "sigterm");
    let file = dir.join("term.json");
    let child = start_until(&file, 3);
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success());
    let out = child.wait_with_output().expect("wait");
    // Stopped as by Ctrl-C: exit 130, with the best program so far on stdout.
    assert_eq!(out.status.code(), Some(130), "{out:?}");
    let stopped: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(stopped["cancelled"], true);
    assert_eq!(resume(&file).0, whole());
}

#[test]
fn resume_refuses_other_settings_and_files_that_are_not_checkpoints() {
    let dir = scratch("checkpoint", "bad");
    let other = crate::support::write(&dir, "other.json", "{\"version\": 1, \"round\": 0}");
    let out = regusc(&["synth", "--resume", &other]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("E0512") && err.contains("not a regusc checkpoint"),
        "{err}"
    );

    let newer = crate::support::write(&dir, "newer.json", "{\"version\": 99}");
    let err = String::from_utf8_lossy(&regusc(&["synth", "--resume", &newer]).stderr).into_owned();
    assert!(err.contains("format 99"), "{err}");

    let missing = dir.join("missing.json");
    let out = regusc(&["synth", "--resume", missing.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2));

    // A search setting besides --resume is refused: it would not be the search that was saved.
    let out = regusc(&["synth", "--resume", &other, "--seed", "3"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("takes the search's settings"), "{err}");

    // A negative or unreadable interval is refused before any search, by synth and curriculum.
    for args in [
        &["synth", "--task", "maze", "--checkpoint-every=-1"][..],
        &[
            "curriculum",
            "x.json",
            "--out",
            "y",
            "--checkpoint-every=soon",
        ],
    ] {
        let out = regusc(args);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("give a number of seconds, 0 or more"), "{err}");
    }
}

/// The curriculum resumes inside a task: a run killed while a task's search runs goes on from
/// that task's checkpoint when it is run again, to what an uninterrupted run writes.
#[test]
fn a_killed_curriculum_resumes_inside_its_task() {
    let dir = scratch("checkpoint", "curriculum");
    let file = crate::support::write(
        &dir,
        "maze.json",
        r#"{ "env": "karel", "eval_seeds": "1..50", "tasks": [ { "task": "maze",
             "predicates": ["frontIsClear()", "leftIsClear()", "rightIsClear()", "present(marker)"],
             "actions": ["move()", "turnLeft()", "turnRight()", "put(marker)", "pickUp(marker)"],
             "rollouts": 15, "lambda": 0.04 } ] }"#,
    );
    let run = |out: &Path| {
        let o = regusc(&[
            "curriculum",
            &file,
            "--out",
            out.to_str().expect("utf-8"),
            "--format",
            "json",
        ]);
        let mut v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        v.as_object_mut().expect("object").remove("seconds");
        for t in v["tasks"].as_array_mut().expect("tasks") {
            t.as_object_mut().expect("task").remove("seconds");
        }
        let partial = std::fs::read_to_string(out.join("maze.partial.regus")).expect("partial");
        let resumed = String::from_utf8_lossy(&o.stderr).contains("going on from");
        ((o.status.code(), v, partial), resumed)
    };
    let (whole, resumed) = run(&dir.join("whole"));
    assert!(!resumed);
    assert_eq!(whole.1["tasks"][0]["rollouts"], 15, "{:?}", whole.1);

    let out = dir.join("killed");
    let checkpoint = out.join("maze.checkpoint.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(["curriculum", &file, "--out", out.to_str().expect("utf-8")])
        .args(["--checkpoint-every", "0", "--format", "json"])
        .current_dir(crate::support::root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("binary runs");
    let started = Instant::now();
    while rollouts_in(&checkpoint) < 5 {
        assert!(child.try_wait().expect("wait").is_none(), "ended first");
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no checkpoint"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().expect("kill");
    let _ = child.wait();
    assert_eq!(run(&out), (whole, true));
    // The task is done: its checkpoint is gone.
    assert!(!checkpoint.exists());
}
