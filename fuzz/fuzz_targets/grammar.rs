//! Grammar-aware: a generated syntax tree printed as ReGuS, parsed and checked in its domain. The
//! printed text is well-formed by construction, so it must parse without a syntax error; a program
//! that checks is formatted (the result must check to the same program) and run on a few skills.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regusc::eval::{self, Limits};
use regusc::span::FileId;
use regusc_fuzz::{compile, meaning, Module};

fuzz_target!(|m: Module| {
    let (text, d) = m.print();
    let (_, errs) = regusc::syntax::parse(&text, FileId(0));
    assert!(
        errs.is_empty(),
        "syntax errors {errs:?} in generated\n{text}"
    );
    let (_, compiled) = compile(d.name, &text);
    let Some(program) = compiled.program.as_ref() else {
        return;
    };
    let formatted = regusc::fmt::format_source(&text).expect("it parsed");
    let (_, again) = compile(d.name, &formatted);
    assert_eq!(
        meaning(&compiled),
        meaning(&again),
        "formatting changed the program\n{text}\n---\n{formatted}"
    );
    // Karel and MiniGrid are cheap to run: a short run must end within its limits.
    let limits = Limits {
        max_skills: 200,
        max_iterations: 2_000,
    };
    let outcome = match d.name {
        "karel" => {
            let mut w = regusc::karel::Karel::new(regusc::karel::Task::CleanHouse);
            regusc::domain::Domain::reset_seed(&mut w, 1);
            eval::run(program, &mut w, limits)
        }
        "minigrid" => {
            let mut w = regusc::minigrid::MiniGrid::new(regusc::minigrid::Task::ALL[0]);
            regusc::domain::Domain::reset_seed(&mut w, 1);
            eval::run(program, &mut w, limits)
        }
        _ => return,
    };
    assert!(outcome.skills <= limits.max_skills, "{outcome:?}");
});
