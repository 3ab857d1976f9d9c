//! The ant mazes through the binary: world files, pictures, diagnostics, `synth` from the
//! artifact's sketch and the U → S curriculum of `programs/ant/curriculum.json`.

use crate::support::{regusc, regusc_json as json, root, scratch, write};

/// The program text from its `import` on (without the header of figures and timings).
fn body(text: &str) -> String {
    let at = text.find("import ant;").expect("an import");
    text[at..].to_string()
}

/// A seed's maze as a world file runs exactly as the seed does; `--render` draws the maze and
/// the trail, `--svg --animate` moves and turns the robot; a bad world is a diagnostic.
#[test]
fn ant_worlds_pictures_and_diagnostics_through_the_binary() {
    let dir = scratch("ant", "cli");
    let world = regusc(&["world", "--env", "ant", "--task", "antS", "--seed", "4"]);
    assert!(world.status.success());
    let text = String::from_utf8(world.stdout).expect("utf-8");
    assert_eq!(text.matches("\nwall ").count(), 6, "{text}");
    assert_eq!(text.matches("\narea ").count(), 9, "{text}");
    assert!(text.contains("\nheading -y\n"), "{text}");
    let w = write(&dir, "s4.world", &text);
    let prog = root().join("programs/ant/antS.regus");
    let prog = prog.to_str().expect("path");
    let by_seed = json(&[
        "run", prog, "--env", "ant", "--task", "antS", "--seed", "4", "--format", "json",
    ]);
    let by_world = json(&[
        "run", prog, "--env", "ant", "--world", &w, "--format", "json",
    ]);
    assert_eq!(by_seed["terminated_by"], "goal");
    for key in ["reward", "steps", "terminated_by"] {
        assert_eq!(by_seed[key], by_world[key], "{key}");
    }
    // Another noise seed: another run.
    let other = write(&dir, "s4b.world", &text.replace("\nseed 4\n", "\nseed 5\n"));
    let by_other = json(&[
        "run", prog, "--env", "ant", "--world", &other, "--format", "json",
    ]);
    assert_ne!(by_seed["steps"], by_other["steps"]);

    let render = regusc(&[
        "run", prog, "--env", "ant", "--task", "antS", "--seed", "4", "--render",
    ]);
    let shown = String::from_utf8(render.stdout).expect("utf-8");
    assert!(
        shown.contains('G') && shown.contains('*') && shown.contains("goal true"),
        "{shown}"
    );
    let svg = dir.join("maze.svg");
    let svg_arg = svg.display().to_string();
    let out = regusc(&[
        "run",
        prog,
        "--env",
        "ant",
        "--task",
        "antS",
        "--seed",
        "4",
        "--svg",
        &svg_arg,
        "--animate",
    ]);
    assert!(out.status.success());
    let svg = std::fs::read_to_string(&svg).expect("svg");
    assert_eq!(svg.matches(r#"type="translate""#).count(), 1);
    assert_eq!(svg.matches(r#"type="rotate""#).count(), 1);
    assert!(svg.contains("<polyline"), "no trajectory");
    // The walls, the map's nine areas, six probes.
    assert_eq!(svg.matches(r##"fill="#4a4a4a""##).count(), 6);
    assert_eq!(svg.matches("stroke-dasharray=\"3 3\"").count(), 9);
    assert_eq!(svg.matches(r#"r="3""#).count(), 6);

    let bad = write(&dir, "bad.world", "wall 0 -1 5 0.5\nstart 0 0\ngoal 3 0\n");
    let out = regusc(&["run", prog, "--env", "ant", "--world", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error[E0413]") && err.contains("bad.world:2:1"),
        "{err}"
    );
    let out = regusc(&["run", prog, "--env", "ant", "--task", "antX"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A drawn maze without a corridor map: the predicates read real ranges, and the artifact's U
/// program reaches a goal around one wall.
#[test]
fn a_maze_drawn_by_hand_runs() {
    let dir = scratch("ant", "drawn");
    let w = write(
        &dir,
        "l.world",
        "// an L-shaped corridor\nwall 0 -6 6 1\nwall 0 6 6 1\nwall -6 0 1 6\nwall 6 0 1 6\nwall 1.5 1.5 3.5 3.5\nstart -3.5 3.5\ngoal 3.5 -3.5\nheading -y\nseed 2\n",
    );
    let prog = root().join("programs/ant/antU.regus");
    let o = json(&[
        "run",
        prog.to_str().expect("path"),
        "--env",
        "ant",
        "--world",
        &w,
        "--format",
        "json",
    ]);
    assert_eq!(o["terminated_by"], "goal", "{o}");
    assert_eq!(o["reward"], 1.0);
}

/// `regusc synth` from the artifact's sketch finds the artifact's U program; `eval` shows that it
/// fails the other mazes (as the artifact's did).
#[test]
fn synth_from_the_artifacts_sketch_finds_its_u_program() {
    let dir = scratch("ant", "synth");
    let sketch = write(
        &dir,
        "sketch.regus",
        "import ant;\nwhile (not present(goal)) {\n    ??\n}\n??\n",
    );
    let out = json(&[
        "synth",
        "--env",
        "ant",
        "--task",
        "antU",
        "--sketch",
        &sketch,
        "--holdout",
        "50",
        "--format",
        "json",
    ]);
    assert_eq!(out["found"], true);
    let program = out["program"].as_str().expect("text");
    let plain: String = program
        .lines()
        .filter(|l| !l.trim_start().starts_with('@') && !l.starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(
        plain.trim(),
        "import ant;\n\nwhile (not present(goal)) {\n    if (not frontIsClear()) {\n        turnLeft();\n    }\n    move();\n}"
    );
    let p = write(&dir, "u.regus", program);
    for (task, rate) in [("antU", 1.0), ("antS", 0.0), ("antW", 0.0)] {
        let e = json(&[
            "eval", &p, "--env", "ant", "--task", task, "--seeds", "0..30", "--format", "json",
        ]);
        assert_eq!(e["success_rate"], rate, "{task}");
    }
}

/// The U → S curriculum writes exactly the library's programs (the search is seeded), S
/// starting from U's program.
#[test]
fn the_u_then_s_curriculum_writes_the_library_programs() {
    let out = scratch("ant", "curriculum");
    let out_s = out.display().to_string();
    let file = root().join("programs/ant/curriculum.json");
    let o = json(&[
        "curriculum",
        file.to_str().expect("path"),
        "--out",
        &out_s,
        "--fresh",
        "--format",
        "json",
    ]);
    let tasks = o["tasks"].as_array().expect("tasks");
    assert_eq!(tasks.len(), 2);
    for t in tasks {
        assert_eq!(t["status"], "solved", "{t}");
    }
    for name in ["antU", "antS"] {
        let written = std::fs::read_to_string(out.join(format!("{name}.regus"))).expect("written");
        let library = std::fs::read_to_string(root().join(format!("programs/ant/{name}.regus")))
            .expect("library");
        assert_eq!(body(&written), body(&library), "{name}");
    }
}

/// `--body quadruped` walks the legged robot through `run` and `eval` (and a world's `body`
/// line), `--fuel` bounds its episodes, and bad values are diagnostics.
#[test]
fn the_quadruped_body_through_the_binary() {
    let dir = scratch("ant", "body");
    let prog = root().join("programs/ant/antS.regus");
    let prog = prog.to_str().expect("path");
    let o = json(&[
        "run",
        prog,
        "--task",
        "antU",
        "--seed",
        "3",
        "--body",
        "quadruped",
        "--fuel",
        "40",
        "--format",
        "json",
    ]);
    assert_eq!(o["terminated_by"], "fuel", "{o}");
    assert_eq!(o["steps"], 40, "{o}");
    let e = json(&[
        "eval",
        prog,
        "--task",
        "antU",
        "--seeds",
        "0..2",
        "--body",
        "quadruped",
        "--fuel",
        "20",
        "--threads",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(e["episodes"], 2, "{e}");

    // A world naming its body; `--body` overrides it.
    let world = regusc(&["world", "--env", "ant", "--task", "antU", "--seed", "3"]);
    let text = String::from_utf8(world.stdout).expect("utf-8") + "body quadruped\nfuel 30\n";
    let w = write(&dir, "q.world", &text);
    let svg = |extra: &[&str], name: &str| {
        let path = dir.join(name).display().to_string();
        let mut args = vec!["run", prog, "--world", &w, "--svg", &path, "--animate"];
        args.extend_from_slice(extra);
        let out = regusc(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(&path).expect("svg")
    };
    let legged = svg(&[], "q.svg");
    let forced = svg(&["--body", "quadruped"], "q2.svg");
    let planar = svg(&["--body", "planar"], "p.svg");
    assert!(legged.contains("<polyline"), "no track");
    assert_eq!(legged, forced, "the world's body is the quadruped");
    assert_ne!(legged, planar, "--body planar overrides the world");

    let out = regusc(&["run", prog, "--task", "antU", "--body", "quadrupod"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error[E0515]") && err.contains("quadruped"),
        "{err}"
    );
    let karel = root().join("programs/karel/cleanHouse.regus");
    let out = regusc(&[
        "run",
        karel.to_str().expect("path"),
        "--env",
        "karel",
        "--body",
        "quadruped",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error[E0515]") && err.contains("one body"),
        "{err}"
    );
    let out = regusc(&["run", prog, "--task", "antU", "--fuel", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("error[E0514]"));
    let bad = write(
        &dir,
        "bad.world",
        &text.replace("body quadruped", "body legs"),
    );
    let out = regusc(&["run", prog, "--world", &bad]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error[E0420]") && err.contains("bad.world:"),
        "{err}"
    );
}
