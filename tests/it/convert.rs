//! LEAPS interop (`regusc::convert`, `regusc convert`): the canonical LEAPS task programs, exact ReGuS
//! output, REPEAT expansion, every error code with its span, the command line, and the behaviour of
//! converted programs on Karel.

use regusc::ast::Module;
use regusc::diag::IntoDiagnostic;
use regusc::domain::Domain;
use regusc::karel::leaps::{leaps_to_regus, parse_leaps, to_leaps, LeapsError};
use regusc::karel::{Karel, Task};
use regusc::session::Session;
use regusc::span::FileId;
use std::io::Write;
use std::process::{Command, Output, Stdio};

// The canonical programs of peers.md §5 (LEAPS `tasks/*.txt` and generator docstrings).
const MAZE: &str = "DEF run m( WHILE c( noMarkersPresent c) w( IFELSE c( rightIsClear c) i( turnRight i) ELSE e( WHILE c( not c( frontIsClear c) c) w( turnLeft w) e) move w) m)";
const STAIR_CLIMBER: &str =
    "DEF run m( WHILE c( noMarkersPresent c) w( turnLeft move turnRight move w) m)";
const TOP_OFF: &str =
    "DEF run m( WHILE c( frontIsClear c) w( IF c( markersPresent c) i( putMarker i) move w) m)";
const FOUR_CORNERS: &str = "DEF run m( WHILE c( noMarkersPresent c) w( WHILE c( frontIsClear c) w( move w) IF c( noMarkersPresent c) i( putMarker turnLeft move i) w) m)";
const HARVESTER: &str = "DEF run m( WHILE c( markersPresent c) w( WHILE c( markersPresent c) w( pickMarker move w) turnRight move turnLeft WHILE c( markersPresent c) w( pickMarker move w) turnLeft move turnRight w) m)";
// cleanHouse from the generator docstring (regus-karel.md §6), written in LEAPS tokens.
const CLEAN_HOUSE: &str = "DEF run m( WHILE c( frontIsClear c) w( IF c( markersPresent c) i( pickMarker i) IFELSE c( leftIsClear c) i( turnLeft i) ELSE e( move e) w) m)";

const CANONICAL: [(&str, &str); 6] = [
    ("maze", MAZE),
    ("stairClimber", STAIR_CLIMBER),
    ("topOff", TOP_OFF),
    ("fourCorners", FOUR_CORNERS),
    ("harvester", HARVESTER),
    ("cleanHouse", CLEAN_HOUSE),
];

fn to_regus(leaps: &str) -> String {
    leaps_to_regus(leaps, FileId(0)).unwrap_or_else(|e| panic!("{leaps}: {e:?}"))
}

fn parse_regus(src: &str) -> Module {
    let (m, errs) = regusc::syntax::parse(src, FileId(0));
    assert!(errs.is_empty(), "{src}: {errs:?}");
    m
}

fn export(src: &str) -> Result<String, Vec<LeapsError>> {
    to_leaps(&parse_regus(src))
}

fn to_leaps_ok(src: &str) -> String {
    export(src).unwrap_or_else(|e| panic!("{src}: {e:?}"))
}

/// The canonical layout of a ReGuS program without its comments.
fn canonical_regus(src: &str) -> String {
    let mut m = parse_regus(src);
    m.comments.clear();
    regusc::fmt::format_module(&m, "")
}

fn compile(src: &str) -> regusc::ir::Program {
    let mut s = Session::with_env("karel");
    let id = s.add_source("converted.regus", src);
    let c = s.compile(id);
    c.program
        .unwrap_or_else(|| panic!("{src}\n{}", crate::support::render(&s, &c.diagnostics)))
}

#[test]
fn canonical_programs_round_trip() {
    for (task, leaps) in CANONICAL {
        let regus = to_regus(leaps);
        // The ReGuS text is canonical and passes `check --env karel`.
        assert_eq!(
            regusc::fmt::format_source(&regus).as_deref(),
            Some(regus.as_str()),
            "{task}"
        );
        compile(&regus);
        // LEAPS → ReGuS → LEAPS is the identity.
        assert_eq!(to_leaps_ok(&regus), leaps, "{task}");
        // ReGuS → LEAPS → ReGuS is the identity.
        assert_eq!(to_regus(&to_leaps_ok(&regus)), regus, "{task}");
        // Extra whitespace and a missing wrapper change nothing.
        let body = leaps
            .strip_prefix("DEF run m( ")
            .and_then(|b| b.strip_suffix(" m)"))
            .expect("wrapped");
        assert_eq!(to_regus(&body.replace(' ', "\n\t  ")), regus, "{task}");
    }
}

#[test]
fn exact_regus_text() {
    assert_eq!(
        to_regus(MAZE),
        "while (not present(marker)) {
    if (rightIsClear()) {
        turnRight();
    } else {
        while (not frontIsClear()) {
            turnLeft();
        }
    }
    move();
}
"
    );
    assert_eq!(
        to_regus(STAIR_CLIMBER),
        "while (not present(marker)) {
    turnLeft();
    move();
    turnRight();
    move();
}
"
    );
    assert_eq!(
        to_regus(CLEAN_HOUSE),
        "while (frontIsClear()) {
    if (present(marker)) {
        pickUp(marker);
    }
    if (leftIsClear()) {
        turnLeft();
    } else {
        move();
    }
}
"
    );
    assert_eq!(
        to_regus(FOUR_CORNERS),
        "while (not present(marker)) {
    while (frontIsClear()) {
        move();
    }
    if (not present(marker)) {
        put(marker);
        turnLeft();
        move();
    }
}
"
    );
}

#[test]
fn repeat_is_expanded() {
    // HPRL's TopOff solution.
    let hprl =
        "DEF run m( REPEAT R=5 r( move WHILE c( noMarkersPresent c) w( move w) putMarker r) m)";
    let one = "move();\nwhile (not present(marker)) {\n    move();\n}\nput(marker);\n";
    assert_eq!(to_regus(hprl), one.repeat(5));
    compile(&to_regus(hprl));
    assert_eq!(
        to_regus("REPEAT R=2 r( turnLeft REPEAT R=3 r( move r) r)"),
        "turnLeft();\nmove();\nmove();\nmove();\n".repeat(2)
    );
    assert_eq!(to_regus("REPEAT R=1 r( move r)"), "move();\n");
    // R=0 is an empty expansion: `skip;`.
    assert_eq!(
        to_regus("DEF run m( move REPEAT R=0 r( turnLeft r) move m)"),
        "move();\nskip;\nmove();\n"
    );
    assert_eq!(
        to_regus("IF c( frontIsClear c) i( REPEAT R=19 r( move r) i)"),
        format!("if (frontIsClear()) {{\n{}}}\n", "    move();\n".repeat(19))
    );
    // The expansion's LEAPS form is the copies; a lone `skip;` has no LEAPS form.
    assert_eq!(
        to_leaps_ok(&to_regus("REPEAT R=2 r( move r) REPEAT R=0 r( move r)")),
        "DEF run m( move move m)"
    );
}

#[test]
fn else_if_chains_and_negation() {
    let src = "if (frontIsClear()) {
    move();
} else if (not leftIsClear()) {
    turnRight();
} else if (not not present(marker)) {
    pickUp(marker);
} else {
    turnLeft();
}
";
    let leaps = to_leaps_ok(src);
    assert_eq!(
        leaps,
        "DEF run m( IFELSE c( frontIsClear c) i( move i) ELSE e( IFELSE c( not c( leftIsClear c) c) i( turnRight i) ELSE e( IFELSE c( not c( noMarkersPresent c) c) i( pickMarker i) ELSE e( turnLeft e) e) e) m)"
    );
    assert_eq!(to_regus(&leaps), src);
    // Without a final else the last arm is an IF.
    let src =
        "if (frontIsClear()) {\n    move();\n} else if (leftIsClear()) {\n    turnLeft();\n}\n";
    let leaps = to_leaps_ok(src);
    assert_eq!(
        leaps,
        "DEF run m( IFELSE c( frontIsClear c) i( move i) ELSE e( IF c( leftIsClear c) i( turnLeft i) e) m)"
    );
    assert_eq!(to_regus(&leaps), src);
    // An else block with more than one statement stays an else block.
    let leaps = "DEF run m( IFELSE c( frontIsClear c) i( move i) ELSE e( IF c( leftIsClear c) i( turnLeft i) move e) m)";
    assert_eq!(to_leaps_ok(&to_regus(leaps)), leaps);
    // `not c( markersPresent c)` and `noMarkersPresent` are both `not present(marker)`; the export
    // writes the latter.
    assert_eq!(
        to_leaps_ok(&to_regus("WHILE c( not c( markersPresent c) c) w( move w)")),
        "DEF run m( WHILE c( noMarkersPresent c) w( move w) m)"
    );
    // Nested `not` is accepted on import; double negation is simplified on export.
    assert_eq!(
        to_regus("IF c( not c( not c( frontIsClear c) c) c) i( move i)"),
        "if (not not frontIsClear()) {\n    move();\n}\n"
    );
    assert_eq!(
        to_leaps_ok("if (not not frontIsClear()) { move(); }"),
        "DEF run m( IF c( frontIsClear c) i( move i) m)"
    );
    assert_eq!(
        to_leaps_ok("while (not not not present(marker)) { move(); }"),
        "DEF run m( WHILE c( noMarkersPresent c) w( move w) m)"
    );
}

#[test]
fn procedures_are_inlined_and_blocks_filled() {
    let src = "// sweep\ndef step(o: marker) {\n    pickUp(o);\n    move();\n}\n@pre(present(marker))\nwhile (present(marker)) step(marker);\nskip;\n";
    assert_eq!(
        to_leaps_ok(src),
        "DEF run m( WHILE c( markersPresent c) w( pickMarker move w) m)"
    );
    assert_eq!(
        to_leaps_ok("import karel;\ndef a() { b(); b(); }\ndef b() { turnLeft(); }\na(); move();"),
        "DEF run m( turnLeft turnLeft move m)"
    );
    // Empty branches: an empty else drops to IF, an empty then negates, an empty if disappears.
    assert_eq!(
        to_leaps_ok("if (present(marker)) { move(); } else { skip; }"),
        "DEF run m( IF c( markersPresent c) i( move i) m)"
    );
    assert_eq!(
        to_leaps_ok("if (present(marker)) {} else { move(); }"),
        "DEF run m( IF c( noMarkersPresent c) i( move i) m)"
    );
    assert_eq!(
        to_leaps_ok("if (not rightIsClear()) {} else { move(); }"),
        "DEF run m( IF c( rightIsClear c) i( move i) m)"
    );
    assert_eq!(
        to_leaps_ok("if (frontIsClear()) {} move();"),
        "DEF run m( move m)"
    );
}

/// Parse LEAPS that must fail: its code and the text its primary span covers.
fn leaps_error(src: &str) -> (String, String, regusc::diag::Diagnostic) {
    let e = match parse_leaps(src, FileId(0)) {
        Ok(m) => panic!("{src}: parsed as {m:?}"),
        Err(e) => e,
    };
    let span = e.span();
    let d = e.into_diagnostic();
    assert_eq!(d.span(), Some(span));
    assert!(d.hint.is_some(), "{src}: no hint");
    (
        d.code.to_string(),
        src.get(span.range()).unwrap_or("?").to_string(),
        d,
    )
}

#[test]
fn leaps_errors_have_codes_and_spans() {
    let cases: &[(&str, &str, &str)] = &[
        ("DEF run m( turn_left m)", "E0601", "turn_left"),
        (
            "DEF run m( WHILE c(frontIsClear c) w( move w) m)",
            "E0601",
            "c(frontIsClear",
        ),
        ("move <pad>", "E0601", "<pad>"),
        ("WHILE c( frontIsClear c) w( move i)", "E0602", "i)"),
        ("move w)", "E0602", "w)"),
        ("IF c( frontIsClear w) i( move i)", "E0602", "w)"),
        ("DEF run m( WHILE c( frontIsClear c) w( move", "E0603", ""),
        ("DEF run m( IF c( not c(", "E0603", ""),
        ("", "E0603", ""),
        (
            "DEF run m( WHILE c( frontIsClear c) w( w) m)",
            "E0604",
            "w( w)",
        ),
        ("DEF run m( m)", "E0604", "m( m)"),
        ("REPEAT R=20 r( move r)", "E0605", "R=20"),
        ("REPEAT R=-1 r( move r)", "E0605", "R=-1"),
        ("REPEAT move r( move r)", "E0605", "move"),
        ("R=3", "E0607", "R=3"),
        ("DEF run m( move m) turnLeft move", "E0606", "turnLeft move"),
        ("DEF run m( WHILE c( move c) w( move w) m)", "E0607", "move"),
        (
            "DEF run m( IFELSE c( frontIsClear c) i( move i) e( move e) m)",
            "E0607",
            "e(",
        ),
        ("DEF run m( DEF run m( move m) m)", "E0607", "DEF"),
        ("DEF move m( move m)", "E0607", "move"),
        ("c( frontIsClear c)", "E0607", "c("),
    ];
    for (src, code, text) in cases {
        let (c, t, d) = leaps_error(src);
        assert_eq!((c.as_str(), t.as_str()), (*code, *text), "{src}: {d:?}");
    }
    let (_, _, d) = leaps_error("DEF run m( turn_left m)");
    assert_eq!(d.hint.as_deref(), Some("did you mean `turnLeft`?"));
    let (_, _, d) = leaps_error("move pickmarker");
    assert_eq!(d.hint.as_deref(), Some("did you mean `pickMarker`?"));
    let (_, _, d) = leaps_error("WHILE c( frontIsClear c) w( move i)");
    assert_eq!(
        d.secondary[0].span.range(),
        25..27,
        "points at the open `w(`"
    );
    let (_, t, d) = leaps_error("DEF run m( move m) turnLeft");
    assert_eq!(t, "turnLeft");
    assert_eq!(d.secondary[0].span.range(), 16..18, "points at `m)`");
    // Spans are byte offsets, also after multi-byte text.
    let (c, t, _) = leaps_error("move\u{a0}\u{2003}turnLeftt");
    assert_eq!((c.as_str(), t.as_str()), ("E0601", "turnLeftt"));
    // Nesting and expansion limits.
    let deep = "WHILE c( frontIsClear c) w( ".repeat(40) + "move" + &" w)".repeat(40);
    assert_eq!(leaps_error(&deep).0, "E0608");
    let nots = "IF c( ".to_string() + &"not c( ".repeat(40) + "frontIsClear";
    assert_eq!(leaps_error(&nots).0, "E0608");
    let big = "REPEAT R=19 r( ".repeat(5) + "move" + &" r)".repeat(5);
    let (c, t, _) = leaps_error(&big);
    assert_eq!(c, "E0609");
    assert!(t.starts_with("REPEAT R=19 r( REPEAT"), "{t}");
    let ok = "REPEAT R=19 r( ".repeat(3) + "move" + &" r)".repeat(3);
    assert_eq!(to_regus(&ok).lines().count(), 19 * 19 * 19);
}

/// Export ReGuS that must fail: each error's code and the ReGuS text its span covers.
fn export_errors(src: &str) -> Vec<(String, String)> {
    let errs = match export(src) {
        Ok(s) => panic!("{src}: exported as {s}"),
        Err(e) => e,
    };
    errs.into_iter()
        .map(|e| {
            let span = e.span();
            let d = e.into_diagnostic();
            assert!(d.hint.is_some(), "{src}: no hint");
            (
                d.code.to_string(),
                src.get(span.range()).unwrap_or("?").to_string(),
            )
        })
        .collect()
}

#[test]
fn export_errors_have_codes_and_spans() {
    let pairs = |v: &[(&str, &str)]| -> Vec<(String, String)> {
        v.iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    };
    assert_eq!(
        export_errors("while (frontIsClear() and leftIsClear()) move();"),
        pairs(&[("E0610", "frontIsClear() and leftIsClear()")])
    );
    assert_eq!(
        export_errors(
            "if (not (present(marker) or leftIsClear())) move();\nreturn;\n??\nif (true) move();"
        ),
        pairs(&[
            ("E0610", "(present(marker) or leftIsClear())"),
            ("E0610", "return;"),
            ("E0610", "??"),
            ("E0610", "true"),
        ])
    );
    assert_eq!(
        export_errors("import skills.cleaning;\nmove();"),
        pairs(&[("E0610", "import skills.cleaning;")])
    );
    assert_eq!(
        export_errors("pickUp(key);\nif (isOpen(door)) jump();\nmove(marker);"),
        pairs(&[
            ("E0611", "pickUp(key)"),
            ("E0611", "isOpen(door)"),
            ("E0611", "jump()"),
            ("E0611", "move(marker)"),
        ])
    );
    let e = export("turn_left();").expect_err("no LEAPS name");
    assert_eq!(
        e[0].clone().into_diagnostic().hint.as_deref(),
        Some("did you mean `turnLeft`?")
    );
    assert_eq!(
        export_errors("def f() { move(); g(); }\ndef g() { f(); }\nf();"),
        pairs(&[("E0612", "f()")])
    );
    // Inlining is bounded: in depth, and in size (each procedure calls the next one twice).
    let chain: String = (0..40)
        .map(|i| format!("def p{i}() {{ p{}(); }}\n", i + 1))
        .collect::<String>()
        + "def p40() { move(); }\np0();\n";
    let errs = export_errors(&chain);
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(errs[0].0, "E0608");
    // Whatever is exported reads back: 31 nested loops do, 32 are too deep.
    let nest =
        |k: usize| "while (not frontIsClear()) {\n".repeat(k) + "move();\n" + &"}\n".repeat(k);
    let leaps = to_leaps_ok(&nest(31));
    assert_eq!(to_regus(&leaps), canonical_regus(&nest(31)));
    assert_eq!(export_errors(&nest(32))[0].0, "E0608");
    let chain = "if (frontIsClear()) { move(); }\n".to_string()
        + &"else if (leftIsClear()) { move(); }\n".repeat(40);
    let errs = export_errors(&chain);
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(errs[0], ("E0608".to_string(), "{ move(); }".to_string()));
    let chain = "if (frontIsClear()) { move(); }\n".to_string()
        + &"else if (leftIsClear()) { move(); }\n".repeat(30);
    assert_eq!(to_regus(&to_leaps_ok(&chain)), canonical_regus(&chain));
    let doubling: String = (0..30)
        .map(|i| format!("def p{i}() {{ p{}(); p{}(); }}\n", i + 1, i + 1))
        .collect::<String>()
        + "def p30() { move(); }\np0();\n";
    let errs = export_errors(&doubling);
    assert_eq!(errs.len(), 1, "{errs:?}");
    assert_eq!(errs[0].0, "E0609");
    assert_eq!(
        export_errors("while (frontIsClear()) { skip; }"),
        pairs(&[("E0613", "while (frontIsClear()) { skip; }")])
    );
    assert_eq!(export_errors("// nothing\nskip;"), pairs(&[("E0613", "")]));
}

#[test]
fn programs_round_trip_through_leaps() {
    // Every program of programs/karel that LEAPS can express: ReGuS → LEAPS → ReGuS is the identity
    // (comments aside).
    let dir = crate::support::root().join("programs/karel");
    let mut n = 0;
    for name in [
        "maze",
        "stairClimber",
        "topOff",
        "fourCorners",
        "cleanHouse",
        "harvester",
        "seeder",
    ] {
        let src = std::fs::read_to_string(dir.join(format!("{name}.regus"))).expect("program");
        let leaps = to_leaps_ok(&src);
        assert!(leaps.starts_with("DEF run m( ") && leaps.ends_with(" m)"));
        assert!(!leaps.contains("  "));
        assert_eq!(to_regus(&leaps), canonical_regus(&src), "{name}");
        n += 1;
    }
    assert_eq!(n, 7);
    // doorKey uses `and`: not expressible.
    let src = std::fs::read_to_string(dir.join("doorKey.regus")).expect("program");
    assert!(export(&src)
        .expect_err("and")
        .iter()
        .all(|e| e.code() == "E0610"));
}

#[test]
fn converted_programs_behave_the_same() {
    let dir = crate::support::root().join("programs/karel");
    for name in [
        "maze",
        "stairClimber",
        "topOff",
        "fourCorners",
        "cleanHouse",
        "harvester",
        "seeder",
    ] {
        let src = std::fs::read_to_string(dir.join(format!("{name}.regus"))).expect("program");
        let back = to_regus(&to_leaps_ok(&src));
        let (a, b) = (compile(&src), compile(&back));
        let task = Task::from_name(name).expect("task");
        let mut goals = 0;
        for seed in 0..50 {
            let run = |p: &regusc::ir::Program| {
                let mut k = Karel::new(task);
                k.reset_seed(seed);
                regusc::eval::run(p, &mut k, regusc::eval::Limits::default())
            };
            let (oa, ob) = (run(&a), run(&b));
            assert_eq!(
                (oa.reward.to_bits(), oa.steps, oa.terminated_by, oa.skills),
                (ob.reward.to_bits(), ob.steps, ob.terminated_by, ob.skills),
                "{name} seed {seed}"
            );
            goals += usize::from(oa.reward >= 1.0);
        }
        assert!(goals > 0, "{name}: the comparison should include successes");
    }
    // A REPEAT program behaves as its expansion written by hand.
    let expanded = compile(&to_regus("REPEAT R=3 r( move putMarker r)"));
    let by_hand = compile("move(); put(marker); move(); put(marker); move(); put(marker);");
    for seed in 0..10 {
        let run = |p: &regusc::ir::Program| {
            let mut k = Karel::new(Task::from_name("seeder").expect("task"));
            k.reset_seed(seed);
            let o = regusc::eval::run(p, &mut k, regusc::eval::Limits::default());
            (o.reward.to_bits(), o.steps)
        };
        assert_eq!(run(&expanded), run(&by_hand));
    }
}

// ---------------------------------------------------------------------------------------------------
// The command line.

fn regusc(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_regusc"))
        .args(args)
        .current_dir(crate::support::root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    if let Some(mut pipe) = child.stdin.take() {
        pipe.write_all(stdin.unwrap_or("").as_bytes())
            .expect("write stdin");
    }
    child.wait_with_output().expect("binary ends")
}

fn out(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("regusc-convert-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch");
    d
}

#[test]
fn cli_both_directions() {
    let o = regusc(
        &[
            "convert",
            "--from",
            "regus",
            "--to",
            "leaps",
            "programs/karel/maze.regus",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(
        out(&o),
        "DEF run m( WHILE c( noMarkersPresent c) w( IF c( rightIsClear c) i( turnRight i) IF c( not c( frontIsClear c) c) i( turnLeft i) move w) m)\n"
    );
    let d = scratch("both");
    let leaps_file = d.join("maze.leaps");
    std::fs::write(&leaps_file, format!("{MAZE}\n")).expect("write");
    let leaps_path = leaps_file.display().to_string();
    let o = regusc(
        &["convert", "--from", "leaps", "--to", "regus", &leaps_path],
        None,
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(out(&o), to_regus(MAZE));
    // The output passes `regusc check --env karel`.
    let regus_file = d.join("maze.regus");
    std::fs::write(&regus_file, out(&o)).expect("write");
    let regus_path = regus_file.display().to_string();
    let o = regusc(&["check", "--env", "karel", &regus_path], None);
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    // Back again through stdin.
    let o = regusc(
        &["convert", "--from", "regus", "--to", "leaps", "-"],
        Some(&to_regus(MAZE)),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(out(&o), format!("{MAZE}\n"));
    // The same language on both sides reformats.
    let o = regusc(
        &["convert", "--from", "regus", "--to", "regus", "-"],
        Some("while(frontIsClear()) move();"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(out(&o), "while (frontIsClear()) {\n    move();\n}\n");
    let o = regusc(
        &["convert", "--from", "leaps", "--to", "leaps", "-"],
        Some("  move\n\nREPEAT R=2 r( turnLeft r)"),
    );
    assert_eq!(o.status.code(), Some(0), "{}", err(&o));
    assert_eq!(out(&o), "DEF run m( move turnLeft turnLeft m)\n");
}

#[test]
fn cli_errors() {
    let o = regusc(
        &["convert", "--from", "leaps", "--to", "regus", "-"],
        Some("DEF run m( WHILE c( frontIsClear c)\n  w( mvoe w) m)\n"),
    );
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(out(&o), "");
    let e = err(&o);
    assert!(e.contains("error[E0601]"), "{e}");
    assert!(e.contains("<stdin>:2:6"), "{e}");
    assert!(e.contains("did you mean `move`?"), "{e}");
    let o = regusc(
        &[
            "convert",
            "--from",
            "regus",
            "--to",
            "leaps",
            "programs/karel/doorKey.regus",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    let e = err(&o);
    assert!(
        e.contains("error[E0610]") && e.contains("programs/karel/doorKey.regus:6:8"),
        "{e}"
    );
    // ReGuS syntax errors are the parser's.
    let o = regusc(
        &["convert", "--from", "regus", "--to", "leaps", "-"],
        Some("while (frontIsClear() move();"),
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("error[E0"), "{}", err(&o));
    // Not UTF-8, a missing file, a bad flag.
    let d = scratch("errors");
    let bad = d.join("bad.leaps");
    std::fs::write(&bad, b"move \xff turnLeft").expect("write");
    let o = regusc(
        &[
            "convert",
            "--from",
            "leaps",
            "--to",
            "regus",
            &bad.display().to_string(),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("error[E0003]"), "{}", err(&o));
    let o = regusc(
        &[
            "convert",
            "--from",
            "leaps",
            "--to",
            "regus",
            "no/such.leaps",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(err(&o).contains("error[E0501]"), "{}", err(&o));
    let o = regusc(&["convert", "--from", "karel", "--to", "regus", "-"], None);
    assert_eq!(o.status.code(), Some(2));
    let o = regusc(&["convert", "--from", "leaps", "-"], None);
    assert_eq!(o.status.code(), Some(2));
}

/// A small deterministic generator (xorshift), so that the property tests need no dependency.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

fn random_cond(r: &mut Rng, out: &mut Vec<&'static str>) {
    const ATOMS: [&str; 5] = [
        "frontIsClear",
        "leftIsClear",
        "rightIsClear",
        "markersPresent",
        "noMarkersPresent",
    ];
    let atom = ATOMS[r.below(5)];
    // `not c( markersPresent c)` is written `noMarkersPresent` on export: leave it out here.
    if r.below(3) == 0 && atom != "markersPresent" {
        out.extend(["not", "c(", atom, "c)"]);
    } else {
        out.push(atom);
    }
}

fn random_stmts(r: &mut Rng, depth: usize, out: &mut Vec<&'static str>) {
    const ACTIONS: [&str; 5] = ["move", "turnLeft", "turnRight", "pickMarker", "putMarker"];
    for _ in 0..1 + r.below(3) {
        let pick = if depth >= 3 { 0 } else { r.below(4) };
        match pick {
            0 => out.push(ACTIONS[r.below(5)]),
            1 => {
                out.extend(["WHILE", "c("]);
                random_cond(r, out);
                out.extend(["c)", "w("]);
                random_stmts(r, depth + 1, out);
                out.push("w)");
            }
            2 => {
                out.extend(["IF", "c("]);
                random_cond(r, out);
                out.extend(["c)", "i("]);
                random_stmts(r, depth + 1, out);
                out.push("i)");
            }
            _ => {
                out.extend(["IFELSE", "c("]);
                random_cond(r, out);
                out.extend(["c)", "i("]);
                random_stmts(r, depth + 1, out);
                out.extend(["i)", "ELSE", "e("]);
                random_stmts(r, depth + 1, out);
                out.push("e)");
            }
        }
    }
}

#[test]
fn random_programs_round_trip() {
    let mut r = Rng(0x9e37_79b9_7f4a_7c15);
    for i in 0..500 {
        let mut toks = vec!["DEF", "run", "m("];
        random_stmts(&mut r, 0, &mut toks);
        toks.push("m)");
        let leaps = toks.join(" ");
        let regus = to_regus(&leaps);
        assert_eq!(to_leaps_ok(&regus), leaps);
        assert_eq!(to_regus(&to_leaps_ok(&regus)), regus);
        // (Compiling is the slow part in debug builds: check a sample.)
        if i % 10 == 0 {
            compile(&regus);
        }
    }
}

#[test]
fn random_token_soup_never_panics() {
    const SOUP: [&str; 16] = [
        "DEF",
        "run",
        "m(",
        "m)",
        "WHILE",
        "c(",
        "c)",
        "w(",
        "w)",
        "IFELSE",
        "ELSE",
        "e(",
        "R=3",
        "REPEAT",
        "move",
        "noMarkersPresent",
    ];
    let mut r = Rng(42);
    let mut ok = 0;
    for _ in 0..3000 {
        let n = r.below(12);
        let text: Vec<&str> = (0..n).map(|_| SOUP[r.below(SOUP.len())]).collect();
        let text = text.join(" ");
        match parse_leaps(&text, FileId(0)) {
            Ok(m) => {
                ok += 1;
                let _ = to_leaps(&m);
            }
            Err(e) => {
                let span = e.span();
                assert!(span.end as usize <= text.len(), "{text}");
                let _ = e.into_diagnostic();
            }
        }
    }
    assert!(ok > 0);
}
