//! `fmt` on arbitrary text: idempotent (fmt(fmt(x)) == fmt(x)), its output parses, and it keeps
//! the meaning: where the original checks, the formatted text checks to the same program (spans
//! aside); where it does not, neither does the formatted text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regusc_fuzz::{compile, meaning};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let Some(once) = regusc::fmt::format_source(text) else {
        return;
    };
    let twice = regusc::fmt::format_source(&once)
        .unwrap_or_else(|| panic!("formatted text does not parse:\n{once}"));
    assert_eq!(once, twice, "fmt is not idempotent on\n{text}");
    let d = regusc_fuzz::domain(selector);
    let (_, original) = compile(d.name, text);
    let (_, formatted) = compile(d.name, &once);
    assert_eq!(
        meaning(&original),
        meaning(&formatted),
        "fmt changed the meaning of\n{text}\n---\n{once}"
    );
});
