use super::*;

fn regus(leaps: &str) -> String {
    match leaps_to_regus(leaps, FileId(0)) {
        Ok(s) => s,
        Err(e) => panic!("{leaps}: {e:?}"),
    }
}

fn leaps(regus: &str) -> String {
    let (m, errs) = crate::syntax::parse(regus, FileId(0));
    assert!(errs.is_empty(), "{errs:?}");
    match to_leaps(&m) {
        Ok(s) => s,
        Err(e) => panic!("{regus}: {e:?}"),
    }
}

fn err(leaps: &str) -> LeapsError {
    match parse_leaps(leaps, FileId(0)) {
        Ok(m) => panic!("{leaps} parsed: {m:?}"),
        Err(e) => e,
    }
}

#[test]
fn tokens_and_spans() {
    let t = tokenize("  DEF\trun\n m( ", FileId(0));
    let v: Vec<_> = t.iter().map(|t| (t.text, t.span.range())).collect();
    assert_eq!(v, [("DEF", 2..5), ("run", 6..9), ("m(", 11..13)]);
}

#[test]
fn prefixless_body() {
    assert_eq!(regus("move turnLeft"), "move();\nturnLeft();\n");
    assert_eq!(
        regus("DEF run m( move turnLeft m)"),
        "move();\nturnLeft();\n"
    );
}

#[test]
fn negation_levels() {
    assert_eq!(
        regus("IF c( not c( noMarkersPresent c) c) i( move i)"),
        "if (not not present(marker)) {\n    move();\n}\n"
    );
    assert_eq!(
        leaps("if (not not present(marker)) move();"),
        "DEF run m( IF c( not c( noMarkersPresent c) c) i( move i) m)"
    );
    assert_eq!(
        leaps("if (not not frontIsClear()) move();"),
        "DEF run m( IF c( frontIsClear c) i( move i) m)"
    );
}

#[test]
fn empty_branches() {
    assert_eq!(
        leaps("if (frontIsClear()) {} else { move(); }"),
        "DEF run m( IF c( not c( frontIsClear c) c) i( move i) m)"
    );
    assert_eq!(
        leaps("if (not present(marker)) { skip; } else move(); turnLeft();"),
        "DEF run m( IF c( markersPresent c) i( move i) turnLeft m)"
    );
    assert_eq!(
        leaps("if (present(marker)) { move(); } else {} if (leftIsClear()) {} turnLeft();"),
        "DEF run m( IF c( markersPresent c) i( move i) turnLeft m)"
    );
}

#[test]
fn repeat_limits() {
    assert_eq!(err("REPEAT R=20 r( move r)").code(), "E0605");
    let deep = "REPEAT R=19 r( ".repeat(6) + "move" + &" r)".repeat(6);
    let e = err(&deep);
    assert_eq!(e.code(), "E0609");
    let deep = "WHILE c( frontIsClear c) w( ".repeat(100) + "move" + &" w)".repeat(100);
    assert_eq!(err(&deep).code(), "E0608");
}
