use super::*;
use crate::ast::*;

fn parse_ok(src: &str) -> Module {
    let (m, errs) = parse(src, FileId(0));
    assert!(errs.is_empty(), "unexpected errors: {errs:?}");
    m
}

#[test]
fn fig5b_parses() {
    let m = parse_ok(
        "while (not present(marker)) {
    while (not present(marker)) {
        if (leftIsClear()) turnLeft();
        if (not frontIsClear()) turnRight();
        move();
    } pickUp(marker);
}; pickUp(marker);",
    );
    assert_eq!(m.items.len(), 2);
    let Item::Stmt(Stmt {
        kind: StmtKind::While { body, .. },
        ..
    }) = &m.items[0]
    else {
        panic!("not a while: {:?}", m.items[0]);
    };
    assert_eq!(body.stmts.len(), 2);
}

#[test]
fn else_if_chain_is_flat() {
    let m = parse_ok("if (a()) x(); else if (b()) { y(); } else if (c()) z(); else w();");
    let Item::Stmt(Stmt {
        kind: StmtKind::If { arms, otherwise },
        ..
    }) = &m.items[0]
    else {
        panic!()
    };
    assert_eq!(arms.len(), 3);
    assert!(otherwise.is_some());
}

#[test]
fn precedence() {
    let m = parse_ok("if (not a() and b() or c()) skip;");
    let Item::Stmt(Stmt {
        kind: StmtKind::If { arms, .. },
        ..
    }) = &m.items[0]
    else {
        panic!()
    };
    let CondKind::Or(ors) = &arms[0].0.kind else {
        panic!("{:?}", arms[0].0)
    };
    assert_eq!(ors.len(), 2);
    let CondKind::And(ands) = &ors[0].kind else {
        panic!()
    };
    assert!(matches!(ands[0].kind, CondKind::Not(_)));
}

#[test]
fn recovery_reports_each_bad_statement() {
    let (m, errs) = parse("move()\nturnLeft();\njump 3;\nmove();\n", FileId(0));
    assert_eq!(errs.len(), 2, "{errs:?}");
    assert_eq!(m.items.len(), 2);
}

#[test]
fn deep_nesting_is_bounded() {
    let n = 100_000;
    let src = "while (a()) {".repeat(n) + &"}".repeat(n);
    let (_, errs) = parse(&src, FileId(0));
    assert!(matches!(
        errs[0],
        SyntaxError::Scan(ScanError::TooDeep { .. })
    ));
    let src = "if (a()) ".repeat(n) + "skip;";
    let (_, errs) = parse(&src, FileId(0));
    assert!(matches!(
        errs[0],
        SyntaxError::Scan(ScanError::TooDeep { .. })
    ));
    let src = format!("if ({}a()) skip;", "not ".repeat(n));
    let (_, errs) = parse(&src, FileId(0));
    assert!(matches!(
        errs[0],
        SyntaxError::Scan(ScanError::TooDeep { .. })
    ));
}
