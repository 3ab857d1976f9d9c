//! Arbitrary bytes as a program: decoded as a file is (bad UTF-8 is a diagnostic), parsed and
//! checked in a domain the first byte chooses, every diagnostic rendered. Nothing may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regusc::span::FileId;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let (text, _err) = regusc::syntax::decode(rest.to_vec(), FileId(0));
    let d = regusc_fuzz::domain(selector);
    let (_, compiled) = regusc_fuzz::compile(d.name, &text);
    // A program with an error is never built.
    if compiled.program.is_some() {
        assert!(!regusc::diag::has_errors(&compiled.diagnostics));
    }
});
