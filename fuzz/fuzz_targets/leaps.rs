//! The LEAPS converter on arbitrary text: reading never panics, and a program it reads survives
//! the round trip: LEAPS → ReGuS → LEAPS → ReGuS gives the same ReGuS text, which checks in Karel.
//! The other direction too: a checked Karel program the exporter accepts reads back to a program
//! that checks.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regusc::domains::karel::leaps;
use regusc::span::FileId;
use regusc_fuzz::compile;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let f = FileId(0);
    if let Ok(m) = leaps::parse_leaps(text, f) {
        let regus = regusc::fmt::format_module(&m, "");
        let exported = leaps::to_leaps(&m)
            .unwrap_or_else(|e| panic!("a program read from LEAPS does not export: {e:?}"));
        let back = leaps::leaps_to_regus(&exported, f)
            .unwrap_or_else(|e| panic!("exported LEAPS does not read: {e:?}\n{exported}"));
        assert_eq!(
            regus, back,
            "LEAPS round trip changed the program\n{exported}"
        );
        let (_, compiled) = compile("karel", &regus);
        assert!(
            compiled.program.is_some(),
            "a LEAPS program does not check: {:?}\n{regus}",
            compiled.diagnostics
        );
    }
    // ReGuS → LEAPS → ReGuS: the exporter inlines procedures, so compare checked programs.
    let (m, errs) = regusc::syntax::parse(text, f);
    if !errs.is_empty() {
        return;
    }
    let (_, original) = compile("karel", text);
    if original.program.is_none() {
        return;
    }
    let Ok(exported) = leaps::to_leaps(&m) else {
        return;
    };
    let back = leaps::leaps_to_regus(&exported, f)
        .unwrap_or_else(|e| panic!("exported LEAPS does not read: {e:?}\n{exported}"));
    let (_, again) = compile("karel", &back);
    assert!(
        again.program.is_some(),
        "exported program does not check: {:?}\n{text}\n---\n{back}",
        again.diagnostics
    );
});
