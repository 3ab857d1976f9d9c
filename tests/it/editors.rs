//! The editor package's grammar fixtures of synthesized programs (`editors/vscode/tests/synth_*`)
//! hold exactly what `regusc synth` writes, so the highlighting is tested on the real output.

use std::process::Command;

/// A grammar test file without its header line and its assertion lines.
fn source_of(fixture: &str) -> String {
    fixture
        .lines()
        .skip(1)
        .filter(|l| {
            let rest = l.strip_prefix("//").map(str::trim_start);
            !matches!(rest, Some(r) if r.starts_with('^') || r.starts_with('<'))
        })
        .map(|l| format!("{l}\n"))
        .collect()
}

/// The search's running time differs from run to run, and its cost figures change whenever the
/// search gets cheaper; the program must not.
fn without_time(text: &str) -> String {
    text.lines()
        .map(|l| {
            if l.starts_with("// ") && l.contains(" rollouts in ") {
                "// <cost figures>".to_string()
            } else {
                l.to_string()
            }
        })
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn grammar_fixtures_are_what_synth_writes() {
    for (task, file) in [
        ("topOff", "synth_top_off.regus"),
        ("cleanHouse", "synth_clean_house.regus"),
    ] {
        let path = crate::support::root()
            .join("editors/vscode/tests")
            .join(file);
        let fixture = std::fs::read_to_string(&path).expect("fixture");
        assert!(fixture.starts_with("// SYNTAX TEST \"source.regus\""));
        let out = Command::new(env!("CARGO_BIN_EXE_regusc"))
            .args(["synth", "--env", "karel", "--task", task])
            .output()
            .expect("synth runs");
        assert!(out.status.success(), "{task}");
        let written = String::from_utf8(out.stdout).expect("UTF-8");
        assert!(written.contains("@pre("), "{task}: annotated");
        assert_eq!(
            without_time(&source_of(&fixture)),
            without_time(&written),
            "{file}: regenerate it from `regusc synth --env karel --task {task}`"
        );
    }
}
