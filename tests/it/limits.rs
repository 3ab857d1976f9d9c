//! Bad and huge input: each is a diagnostic with a code and a span, never a panic or a stack overflow.

use regusc::diag::Diagnostic;
use regusc::session::Session;

fn compile(src: &str) -> Vec<Diagnostic> {
    let mut s = Session::with_env("karel");
    let id = s.add_source("input.regus", src);
    let c = s.compile(id);
    // Rendering must not fail either.
    let _ = s.render(&c.diagnostics, regusc::diag::ColorChoice::Never);
    c.diagnostics
}

fn codes(d: &[Diagnostic]) -> Vec<&'static str> {
    d.iter().map(|d| d.code).collect()
}

#[test]
fn deep_nesting_of_every_kind() {
    let n = 100_000;
    let cases = [
        "while (frontIsClear()) {".repeat(n) + &"}".repeat(n),
        "if (frontIsClear()) ".repeat(n) + "move();",
        format!("if ({}frontIsClear()) move();", "not ".repeat(n)),
        format!(
            "if ({}frontIsClear(){}) move();",
            "(".repeat(n),
            ")".repeat(n)
        ),
        "while (frontIsClear()) ".repeat(n) + "move();",
        "if (frontIsClear()) move(); else while (frontIsClear()) ".repeat(n / 5) + "move();",
    ];
    for src in &cases {
        let d = compile(src);
        assert_eq!(codes(&d), ["E0004"], "{}", &src[..40]);
        assert!(d[0].span().is_some());
    }
}

#[test]
fn nesting_within_the_limit_runs() {
    // 60 nested loops: deep, but within the limit; checking and running must not overflow.
    let n = 60;
    let src = "while (frontIsClear()) {".repeat(n) + "move();" + &"}".repeat(n);
    let mut s = Session::with_env("karel");
    let id = s.add_source("deep.regus", src);
    let c = s.compile(id);
    let program = c.program.expect("compiles");
    let mut k = regusc::karel::Karel::new(regusc::karel::Task::Harvester);
    let o = regusc::eval::run(&program, &mut k, regusc::eval::Limits::default());
    assert!(o.steps > 0);
}

#[test]
fn long_else_if_chains_and_conjunctions_are_flat() {
    let n = 20_000;
    let chain = "if (frontIsClear()) { move(); } else ".repeat(n) + "{ turnLeft(); }";
    assert!(compile(&chain).is_empty());
    let unbraced = "if (frontIsClear()) move(); else ".repeat(n) + "turnLeft();";
    assert!(compile(&unbraced).is_empty());
    let conj = format!("if ({}) move();", vec!["frontIsClear()"; n].join(" and "));
    assert!(compile(&conj).is_empty());
}

#[test]
fn a_ten_megabyte_file_is_refused() {
    let src = "move();\n".repeat(10 * 1024 * 1024 / 8);
    let d = compile(&src);
    assert_eq!(codes(&d), ["E0005"]);
}

#[test]
fn a_large_valid_file_is_accepted() {
    // About 2 MB of statements, under the 4 MiB limit.
    let src = "move(); turnLeft();\n".repeat(100_000);
    assert!(compile(&src).is_empty());
}

#[test]
fn a_long_chain_of_procedures_is_bounded() {
    let n = 20_000;
    let mut src = String::new();
    for i in 0..n {
        src.push_str(&format!("def p{i}() {{ p{}(); }}\n", i + 1));
    }
    src.push_str(&format!("def p{n}() {{ move(); }}\np0();\n"));
    assert_eq!(codes(&compile(&src)), ["E0113"]);
    // A ring of them is recursion, reported once.
    let mut ring = String::new();
    for i in 0..n {
        ring.push_str(&format!("def p{i}() {{ p{}(); }}\n", (i + 1) % n));
    }
    assert_eq!(codes(&compile(&ring)), ["E0108"]);
}

#[test]
fn invalid_utf8_is_a_diagnostic() {
    let mut s = Session::with_env("karel");
    let dir = std::env::temp_dir().join(format!("regusc-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let f = dir.join("bad.regus");
    std::fs::write(&f, b"move();\n\xff\xfe turnLeft();\n").expect("write");
    let id = s.add_path(&f).expect("readable");
    let c = s.compile(id);
    assert_eq!(codes(&c.diagnostics), ["E0003"]);
    let span = c.diagnostics[0].span().expect("span");
    assert_eq!(span.start, 8);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Random bytes and random token soup never panic (a small deterministic fuzz pass).
#[test]
fn random_input_never_panics() {
    let tokens = [
        "while",
        "if",
        "else",
        "(",
        ")",
        "{",
        "}",
        ";",
        "not",
        "and",
        "or",
        "move",
        "present",
        "marker",
        "frontIsClear",
        "@pre",
        "@post",
        "??",
        "def",
        "import",
        "karel",
        ",",
        ":",
        "return",
        "skip",
        "//",
        "/*",
        "*/",
        "\n",
        " ",
        "é",
        "∧",
        "1",
    ];
    let mut state: u64 = 0x9e3779b97f4a7c15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _ in 0..2000 {
        let len = (next() % 60) as usize;
        let src: String = (0..len)
            .map(|_| tokens[(next() % tokens.len() as u64) as usize])
            .collect::<Vec<_>>()
            .join(" ");
        let _ = compile(&src);
        if let Some(once) = regusc::fmt::format_source(&src) {
            assert_eq!(
                regusc::fmt::format_source(&once).as_deref(),
                Some(once.as_str()),
                "{src:?}"
            );
        }
    }
}

#[test]
fn too_many_modules_is_a_diagnostic() {
    let dir = std::env::temp_dir().join(format!("regusc-modules-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("tmp");
    for i in 0..1001 {
        let body = format!(
            "import karel;\nimport m{};\ndef p{i}() {{ move(); }}\n",
            i + 1
        );
        std::fs::write(dir.join(format!("m{i}.regus")), body).expect("write");
    }
    let mut s = Session::with_env("karel");
    s.loader.lib_dirs.push(dir.clone());
    let id = s.add_source("main.regus", "import m0;\np0();\n");
    let c = s.compile(id);
    assert!(
        codes(&c.diagnostics).contains(&"E0116"),
        "{:?}",
        codes(&c.diagnostics)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn interpreter_limits_and_the_cancel_hook() {
    use regusc::domain::{Domain, Termination};
    use regusc::eval::{run, run_observed, CancelWith, Limits};
    use regusc::karel::{Karel, Task};
    let mut s = Session::with_env("karel");
    let id = s.add_source(
        "spin.regus",
        "while (frontIsClear() or not frontIsClear()) { turnLeft(); }",
    );
    let program = s.compile(id).program.expect("compiles");
    let mut k = Karel::new(Task::Harvester);
    k.reset_seed(0);
    let o = run(
        &program,
        &mut k,
        Limits {
            max_skills: 10,
            ..Limits::default()
        },
    );
    assert_eq!((o.terminated_by, o.skills), (Termination::Limit, 10));
    k.reset_seed(0);
    let o = run(
        &program,
        &mut k,
        Limits {
            max_iterations: 7,
            ..Limits::default()
        },
    );
    assert_eq!((o.terminated_by, o.skills), (Termination::Limit, 7));
    k.reset_seed(0);
    let mut polls = 0;
    let mut cancel = CancelWith(|| {
        polls += 1;
        polls > 25
    });
    let o = run_observed(&program, &mut k, Limits::default(), &mut cancel);
    assert_eq!(o.terminated_by, Termination::Cancelled);
    assert_eq!(o.skills, 12, "polled before each iteration and each skill");
}

/// `--max-memory` stops a search that would grow for gigabytes (doorKey's queue), as a timeout
/// would: the best partial program is written and the output says why it stopped.
#[test]
fn a_search_stops_at_its_memory_bound() {
    use crate::support::regusc;
    let out = regusc(&[
        "synth",
        "--task",
        "doorKey",
        "--max-memory",
        "96M",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["out_of_memory"], true, "{v}");
    assert_eq!(v["timed_out"], false);
    assert_eq!(v["found"], false);
    assert!(
        v["program"]
            .as_str()
            .expect("program")
            .contains("before the memory bound"),
        "{v}"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("stopped at the memory bound (96 MiB"), "{err}");

    // Sizes are bytes or a number with a unit.
    for bad in ["12Q", "-3M", "0", "G"] {
        let out = regusc(&["synth", "--task", "maze", "--max-memory", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
    }
    let out = regusc(&["curriculum", "x.json", "--out", "y", "--max-memory", "1.5Q"]);
    assert_eq!(out.status.code(), Some(2));
}
