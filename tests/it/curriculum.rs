//! `regusc curriculum`: tasks synthesized in order, solutions lifted to typed library modules that
//! `check` accepts, reruns that go on from what is written, and descriptions that are refused.

use crate::support::regusc;

use crate::support::write;

fn scratch(name: &str) -> std::path::PathBuf {
    crate::support::scratch("curriculum", name)
}

/// Run the curriculum `description` in a fresh scratch folder, expecting every task solved:
/// (the folder, the description's path, the output folder, the JSON report).
fn synthesize(
    name: &str,
    description: &str,
) -> (
    std::path::PathBuf,
    String,
    std::path::PathBuf,
    serde_json::Value,
) {
    synthesize_exiting(name, description, 0)
}

/// [`synthesize`], with the exit code expected (1: a task was not solved).
fn synthesize_exiting(
    name: &str,
    description: &str,
    code: i32,
) -> (
    std::path::PathBuf,
    String,
    std::path::PathBuf,
    serde_json::Value,
) {
    let d = scratch(name);
    let file = write(&d, "curriculum.json", description);
    let out = d.join("out");
    let out_s = out.display().to_string();
    let o = regusc(&["curriculum", &file, "--out", &out_s, "--format", "json"]);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v = serde_json::from_slice(&o.stdout).expect("JSON");
    (d, file, out, v)
}

/// The first task of the curriculum, as both descriptions here write it.
macro_rules! crossing_task {
    () => {
        r#"
    {
      "task": "randomCrossing",
      "predicates": ["present(goal)", "onLeft(goal)", "onRight(goal)", "frontIsClear()", "leftIsClear()", "rightIsClear()"],
      "actions": ["move()", "turnLeft()", "turnRight()"],
      "lift": { "name": "crossingGet", "object": "goal", "type": "target", "until": "present" },
      "timeout": 60
    }"#
    };
}

const CROSSING: &str = concat!(
    r#"{ "env": "minigrid", "eval_seeds": "1..300", "tasks": ["#,
    crossing_task!(),
    "] }"
);

#[test]
fn a_solution_becomes_a_typed_library_skill_and_reruns_resume() {
    let (d, file, out, v) = synthesize("crossing", CROSSING);
    let out_s = out.display().to_string();
    assert_eq!(v["tasks"][0]["status"], "solved");
    assert_eq!(v["tasks"][0]["success_rate"], 1.0);
    // The program, and the skill lifted from it: the goal became a `target` parameter.
    let program = std::fs::read_to_string(out.join("randomCrossing.regus")).expect("program");
    assert!(
        program.contains("// measured on seeds 1..300: success 100.0%"),
        "{program}"
    );
    let lib = std::fs::read_to_string(out.join("lib/crossingGet.regus")).expect("module");
    assert!(lib.contains("def crossingGet(o: target) {"), "{lib}");
    assert!(
        !lib.contains("goal"),
        "every use of the object is the parameter: {lib}"
    );
    assert!(lib.contains("@pre("), "the annotations are kept: {lib}");
    // Later programs call it on any target, and the type checker keeps items apart from doors.
    let caller = write(
        &d,
        "caller.regus",
        "import minigrid;\nimport lib.crossingGet;\ncrossingGet(key);\ncrossingGet(lockedDoor);\n",
    );
    let o = regusc(&["check", &caller, "--lib", &out_s]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let lib_path = out.join("lib/crossingGet.regus").display().to_string();
    assert_eq!(
        regusc(&["check", &lib_path, "--lib", &out_s]).status.code(),
        Some(0)
    );
    // It solves the task when run as the program.
    let o = regusc(&[
        "eval",
        &caller,
        "--env",
        "minigrid",
        "--task",
        "randomCrossing",
        "--seeds",
        "1..50",
        "--lib",
        &out_s,
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // A rerun goes on from what is written.
    let o = regusc(&["curriculum", &file, "--out", &out_s, "--format", "json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["tasks"][0]["status"], "resumed");
    assert_eq!(v["tasks"][0]["success_rate"], 1.0);
}

#[test]
fn bad_descriptions_are_refused() {
    let d = scratch("bad");
    let out = d.join("out").display().to_string();
    for (text, what) in [
        ("{ \"env\": \"minigrid\" ", "not JSON"),
        (
            r#"{ "env": "minigrid", "tasks": [], "colour": 1 }"#,
            "unknown field",
        ),
        (
            r#"{ "env": "minigrid", "tasks": [ { "task": "randomCrossing", "predicates": ["present(gaol)"], "actions": ["move()"] } ] }"#,
            "unknown predicate",
        ),
        (
            r#"{ "env": "minigrid", "tasks": [ { "task": "randomCrossing", "predicates": [], "actions": ["move()"], "uses": ["fly(goal)"] } ] }"#,
            "a skill no task lifts",
        ),
        (
            r#"{ "env": "minigrid", "tasks": [ { "task": "crossing", "predicates": [], "actions": [] } ] }"#,
            "unknown task",
        ),
        (
            r#"{ "env": "fetch", "tasks": [ { "task": "hook", "predicates": [], "actions": ["align()"], "unconditioned": ["idle()"] } ] }"#,
            "an unconditioned action the task does not have",
        ),
        (
            r#"{ "env": "fetch", "tasks": [ { "task": "hook", "predicates": [], "actions": ["idle()"], "enough": 1.5 } ] }"#,
            "a success rate above 1",
        ),
    ] {
        let file = write(&d, "c.json", text);
        let o = regusc(&["curriculum", &file, "--out", &out]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert!(err.contains("error[E0511]"), "{what}: {err}");
    }
}

const ROOMS: &str = concat!(
    r#"{ "env": "minigrid", "eval_seeds": "1..300", "tasks": ["#,
    crossing_task!(),
    r#",
    {
      "task": "multiRoomNoDoor",
      "predicates": ["present(goal)", "onLeft(goal)", "onRight(goal)", "frontIsClear()", "leftIsClear()", "rightIsClear()"],
      "actions": ["move()", "turnLeft()", "turnRight()"],
      "uses": ["crossingGet(goal)"],
      "lambda": 0.5,
      "timeout": 60
    },
    {
      "task": "multiRoom",
      "predicates": ["present(goal)", "onLeft(goal)", "onRight(goal)", "frontIsClear()", "leftIsClear()", "rightIsClear()", "present(door)"],
      "actions": ["move()", "turnLeft()", "turnRight()", "toggle(door)"],
      "start": "multiRoomNoDoor",
      "lift": {"name": "roomGet", "object": "goal", "type": "target", "until": "present"},
      "lambda": 0.5,
      "timeout": 60
    },
    {
      "task": "lockedRoom",
      "predicates": ["present(goal)", "frontIsClear()", "present(door)", "present(lockedDoor)", "present(key)"],
      "actions": ["move()", "turnLeft()", "toggle(door)", "pickup(key)"],
      "uses": ["roomGet(goal)", "roomGet(key)", "roomGet(lockedDoor)"],
      "lambda": 0.5,
      "pops": 7000,
      "timeout": 60
    }
  ]
}"#
);

#[test]
fn a_later_task_extends_an_earlier_program_with_conditionals() {
    // multiRoom starts from multiRoomNoDoor's program (its call of crossingGet inlined, its
    // conditions replayed on multiRoomNoDoor's seeds, where no door is ever in front): the closed
    // doors of multiRoom are new states there, and the conditionals that open them are
    // synthesized on demand.
    let (_, _, out, v) = synthesize("rooms", ROOMS);
    for i in 0..4 {
        assert_eq!(v["tasks"][i]["status"], "solved", "{}", v["tasks"][i]);
        assert_eq!(v["tasks"][i]["success_rate"], 1.0);
    }
    let program = std::fs::read_to_string(out.join("multiRoom.regus")).expect("written");
    assert!(program.contains("toggle(door);"), "{program}");
    assert!(
        !program.contains("crossingGet(goal);"),
        "inlined: {program}"
    );
    // Lifted with `until`, roomGet returns once it faces its object: roomGet(key) stops at the
    // key, where multiRoom's program would walk on into it for ever (a key counts as clear), and
    // lockedRoom is a line of calls. The stops are dead where the goal ends the run, so
    // multiRoomNoDoor's calls of crossingGet(goal) (lifted so too) inlined into multiRoom.
    let skill = std::fs::read_to_string(out.join("lib/roomGet.regus")).expect("written");
    assert!(skill.contains("if (present(o)) {\n"), "{skill}");
    let program = std::fs::read_to_string(out.join("lockedRoom.regus")).expect("written");
    for call in [
        "roomGet(key);",
        "pickup(key);",
        "roomGet(lockedDoor);",
        "roomGet(goal);",
    ] {
        assert!(program.contains(call), "{call}: {program}");
    }
}

#[test]
fn also_rejects_a_solution_that_does_not_serve_a_later_use() {
    // randomCrossing's solution must also find `o` when `goal` is replaced by it: for the goal
    // itself it does; there is no ball in the crossing, so nothing can pass that.
    let with = |object: &str, timeout: u32| {
        CROSSING.replace(
            r#""timeout": 60"#,
            &format!(
                r#""timeout": {timeout}, "also": [{{"task": "randomCrossing", "object": "{object}", "seeds": "1..20"}}]"#
            ),
        )
    };
    let (_, _, _, v) = synthesize("also-goal", &with("goal", 60));
    assert_eq!(v["tasks"][0]["status"], "solved", "{}", v["tasks"][0]);
    let (_, _, _, v) = synthesize_exiting("also-ball", &with("ball", 5), 1);
    assert_eq!(v["tasks"][0]["status"], "unsolved", "{}", v["tasks"][0]);
}

#[test]
fn search_logs_are_written_per_task() {
    let d = scratch("search-log");
    let file = write(&d, "curriculum.json", CROSSING);
    let out = d.join("out").display().to_string();
    let logs = d.join("logs");
    let o = regusc(&[
        "curriculum",
        &file,
        "--out",
        &out,
        "--search-log",
        &logs.display().to_string(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(logs.join("randomCrossing.jsonl")).expect("written");
    let first: serde_json::Value =
        serde_json::from_str(text.lines().next().expect("a pop")).expect("JSON");
    assert_eq!(first["pop"], 1);
    assert!(
        first["program"].as_str().is_some_and(|p| p.contains("??")),
        "{first}"
    );
    assert!(text.lines().count() > 10);
}

/// The Fetch curriculum as `regusc curriculum programs/fetch/curriculum.json --out programs/fetch`
/// wrote it: the library module is exactly pick-and-place's program lifted over `o: graspable`
/// (the lift, on the committed program), and the hook program imports it and calls it on the
/// hook, checked by the type checker (the `uses` wiring). Nothing is synthesized here.
#[test]
fn the_fetch_hook_calls_the_lifted_pick_and_place() {
    let root = crate::support::root();
    let read = |p: &str| std::fs::read_to_string(root.join(p)).expect(p);
    let c = read("programs/fetch/curriculum.json");
    let v: serde_json::Value = serde_json::from_str(&c).expect("JSON");
    let lift = &v["tasks"][0]["lift"];
    assert_eq!(v["tasks"][0]["task"], "pickAndPlace");
    assert_eq!(v["tasks"][1]["task"], "hook");
    assert_eq!(v["tasks"][1]["uses"][0], "pickUp(hook)");
    // The program without its header comments, as the curriculum lifted it.
    let program = read("programs/fetch/pickAndPlace.regus");
    let body: String = program
        .lines()
        .skip_while(|l| l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let how = regusc::synth::lift::Lift {
        name: lift["name"].as_str().expect("name"),
        object: lift["object"].as_str().expect("object"),
        param: "o",
        ty: lift["type"].as_str().expect("type"),
        until: None,
    };
    let lifted = regusc::synth::lift::lift(&body, &how).expect("lifts");
    let module = read("programs/fetch/lib/pickUp.regus");
    let module_body: String = module
        .lines()
        .skip_while(|l| l.starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(
        module_body, lifted,
        "lib/pickUp.regus is the lifted program"
    );
    assert!(lifted.contains("def pickUp(o: graspable) {"), "{lifted}");
    assert!(lifted.contains("while (not atGoal(o)) {"), "{lifted}");
    assert!(!lifted.contains("block"), "{lifted}");
    // The hook program calls it on the hook, and it checks (its import found beside it).
    let hook = read("programs/fetch/hook.regus");
    assert!(hook.contains("import lib.pickUp;"), "{hook}");
    assert!(hook.contains("pickUp(hook);"), "{hook}");
    let mut s = regusc::session::Session::with_env("fetch");
    let id = s
        .add_path(&root.join("programs/fetch/hook.regus"))
        .expect("readable");
    let compiled = s.compile(id);
    assert!(
        compiled.program.is_some(),
        "{}",
        crate::support::render(&s, &compiled.diagnostics)
    );
    // Without the library module the hook program does not check.
    let d = scratch("fetch-no-lib");
    let alone = write(&d, "hook.regus", &hook);
    let o = regusc(&["check", &alone, "--env", "fetch"]);
    assert_ne!(o.status.code(), Some(0));
    // With it, it runs: the hook is picked up and the block swept to the goal on seed 0.
    let o = regusc(&[
        "run",
        &root.join("programs/fetch/hook.regus").display().to_string(),
        "--env",
        "fetch",
        "--task",
        "hook",
        "--seed",
        "0",
        "--format",
        "json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let out: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(out["terminated_by"], "goal", "{out}");
}
