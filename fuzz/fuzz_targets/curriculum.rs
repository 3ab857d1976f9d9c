//! The curriculum JSON reader on arbitrary text, with the checks `regusc curriculum` makes of its
//! fields before any search (seed ranges, task names, vocabularies, sketches, lifts). Nothing may
//! panic: a bad curriculum is an error.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = regusc::cli::curriculum::preflight(text);
});
