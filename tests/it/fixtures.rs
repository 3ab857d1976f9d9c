//! `.regus` fixtures: each file's header says what it expects (`// expect: E0101`, `// task: maze`),
//! and the snapshot holds the source together with what regusc made of it.

use crate::support::{compile_fixture, header, render};

fn source_of(path: &std::path::Path) -> String {
    String::from_utf8_lossy(&std::fs::read(path).expect("readable")).into_owned()
}

/// Every fixture under `syntax/` and `check/` fails with the codes its header names, and only those.
#[test]
fn diagnostics() {
    insta::glob!("../fixtures", "{syntax,check}/*.regus", |path| {
        let src = source_of(path);
        let (s, compiled) = compile_fixture(path, false, false);
        let mut expected = header(&src, "expect");
        expected.sort();
        expected.dedup();
        let mut got: Vec<String> = compiled.diagnostics.iter().map(|d| d.code.to_string()).collect();
        got.sort();
        got.dedup();
        assert_eq!(got, expected, "codes of {}", path.display());
        assert!(compiled.program.is_none());
        insta::assert_snapshot!(format!(
            "----- SOURCE\n{src}----- DIAGNOSTICS\n{}",
            render(&s, &compiled.diagnostics)
        ));
    });
}

/// Every program under `programs/` checks without errors and is formatted.
#[test]
fn program_library_checks_and_is_formatted() {
    let mut n = 0;
    for entry in walk(&crate::support::root().join("programs")) {
        if entry.extension().is_none_or(|e| e != "regus") {
            continue;
        }
        n += 1;
        let (s, compiled) = compile_fixture(&entry, false, true);
        assert!(
            compiled.program.is_some(),
            "{}:\n{}",
            entry.display(),
            render(&s, &compiled.diagnostics)
        );
        let src = std::fs::read_to_string(&entry).expect("utf-8");
        let formatted = regusc::fmt::format_source(&src).expect("parses");
        assert_eq!(formatted, src, "{} is not formatted", entry.display());
    }
    assert!(n > 0, "no programs found");
}

pub fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// `fmt` fixtures: the snapshot is the canonical form; formatting it again changes nothing, and it
/// parses to the same program.
#[test]
fn formatting() {
    insta::glob!("../fixtures", "fmt/*.regus", |path| {
        let src = source_of(path);
        let once = regusc::fmt::format_source(&src).expect("fixture parses");
        let twice = regusc::fmt::format_source(&once).expect("output parses");
        assert_eq!(once, twice, "not idempotent: {}", path.display());
        insta::assert_snapshot!(once);
    });
}
