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
        let mut got: Vec<String> = compiled
            .diagnostics
            .iter()
            .map(|d| d.code.to_string())
            .collect();
        got.sort();
        got.dedup();
        assert_eq!(got, expected, "codes of {}", path.display());
        let errors = compiled.diagnostics.iter().any(|d| d.is_error());
        assert_eq!(
            compiled.program.is_none(),
            errors,
            "a program is built exactly when there is no error"
        );
        insta::assert_snapshot!(format!(
            "----- SOURCE\n{src}----- DIAGNOSTICS\n{}",
            render(&s, &compiled.diagnostics)
        ));
    });
}

/// Every program under `programs/` and every module under `stdlib/` checks without errors and is
/// formatted.
#[test]
fn program_library_checks_and_is_formatted() {
    let mut n = 0;
    let root = crate::support::root();
    let files = walk(&root.join("programs"))
        .into_iter()
        .chain(walk(&root.join("stdlib")));
    for entry in files {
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
        same_behaviour(&src, &once);
        insta::assert_snapshot!(once);
    });
}

/// `run/` fixtures: the header names the task and seed (`// task:`, `// seed:`, `// args:`); the
/// snapshot holds the source, the outcome and the first steps of the trace.
#[test]
fn runs() {
    use regusc::domain::Domain;
    insta::glob!("../fixtures", "run/*.regus", |path| {
        let src = source_of(path);
        let args = header(&src, "args");
        let annotations = args.iter().any(|a| a == "check-annotations");
        let (s, compiled) = compile_fixture(path, false, annotations);
        let program = compiled.program.unwrap_or_else(|| {
            panic!("{}:\n{}", path.display(), render(&s, &compiled.diagnostics))
        });
        let task = header(&src, "task")
            .into_iter()
            .next()
            .expect("// task: header");
        let task = regusc::karel::Task::from_name(&task).expect("task");
        let seed: u64 = header(&src, "seed")
            .first()
            .map_or(0, |v| v.parse().expect("seed"));
        let mut k = regusc::karel::Karel::new(task);
        k.reset_seed(seed);
        let mut trace = regusc::eval::Trace::default();
        let o = regusc::eval::run_observed(
            &program,
            &mut k,
            regusc::eval::Limits::default(),
            &mut trace,
        );
        assert!(
            (o.reward - k.score()).abs() < 1e-9,
            "rewards add up to the score"
        );
        assert_eq!(o.skills as usize, trace.steps.len());
        let mut out = format!(
            "reward {:.6}\nsteps {}\nterminated_by {}\nskills {}\n",
            o.reward, o.steps, o.terminated_by, o.skills
        );
        if let Some(v) = o.violation {
            let (line, col) = s
                .map
                .get(v.annotation.file)
                .line_col(v.annotation.start as usize);
            out.push_str(&format!(
                "violated {} at {line}:{col}: {}\n",
                if v.is_pre { "@pre" } else { "@post" },
                s.map.snippet(v.annotation)
            ));
        }
        out.push_str("trace (first 12 steps):\n");
        for t in trace.steps.iter().take(12) {
            let (line, col) = s.map.get(t.span.file).line_col(t.span.start as usize);
            out.push_str(&format!(
                "  {line}:{col} {} {:+.6}\n",
                program.skill_name(t.skill),
                t.reward
            ));
        }
        insta::assert_snapshot!(format!("----- SOURCE\n{src}----- OUTCOME\n{out}"));
    });
}

/// `docs/errors.md` has exactly one entry per code that the sources can emit.
#[test]
fn every_code_is_documented() {
    let mut in_src = std::collections::BTreeSet::new();
    for f in walk(&crate::support::root().join("src")) {
        let text = std::fs::read_to_string(&f).expect("source");
        let bytes = text.as_bytes();
        let hits = text.match_indices("\"E").chain(text.match_indices("\"W"));
        for (i, _) in hits {
            let code = &text[i + 1..(i + 6).min(text.len())];
            if code.len() == 5
                && code[1..].bytes().all(|b| b.is_ascii_digit())
                && bytes.get(i + 6) == Some(&b'"')
            {
                in_src.insert(code.to_string());
            }
        }
    }
    let docs = std::fs::read_to_string(crate::support::root().join("docs/errors.md"))
        .expect("docs/errors.md");
    let mut documented = std::collections::BTreeSet::new();
    for line in docs.lines() {
        if let Some(rest) = line.strip_prefix("### ") {
            let code = &rest[..5.min(rest.len())];
            assert!(
                documented.insert(code.to_string()),
                "{code} documented twice"
            );
        }
    }
    assert_eq!(in_src, documented);
}

/// A formatted program behaves exactly as the original: same reward, fuel and stop on a few tasks and
/// seeds (for fixtures that are runnable Karel programs).
fn same_behaviour(original: &str, formatted: &str) {
    use regusc::domain::Domain;
    let compile = |src: &str| {
        let mut s = regusc::session::Session::with_env("karel");
        let id = s.add_source("f.regus", src);
        s.compile(id).program
    };
    let (Some(a), Some(b)) = (compile(original), compile(formatted)) else {
        return;
    };
    for task in [
        regusc::karel::Task::CleanHouse,
        regusc::karel::Task::FourCorners,
        regusc::karel::Task::Maze,
    ] {
        for seed in 0..5 {
            let run = |p: &regusc::ir::Program| {
                let mut k = regusc::karel::Karel::new(task);
                k.reset_seed(seed);
                let o = regusc::eval::run(p, &mut k, regusc::eval::Limits::default());
                (o.reward, o.steps, o.terminated_by, o.skills)
            };
            assert_eq!(run(&a), run(&b), "{task:?} seed {seed}");
        }
    }
}

/// Every file under `stdlib/` is embedded, under its dotted name, with the same text.
#[test]
fn the_stdlib_folder_is_what_is_embedded() {
    let root = crate::support::root().join("stdlib");
    let mut n = 0;
    for f in walk(&root) {
        let rel = f
            .strip_prefix(&root)
            .expect("under stdlib")
            .with_extension("");
        let name: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        let name = name.join(".");
        let text = std::fs::read_to_string(&f).expect("utf-8");
        let embedded = regusc::resolve::find_domain(&name)
            .map(|d| d.module)
            .or_else(|| {
                regusc::resolve::STDLIB
                    .iter()
                    .find(|(m, _)| *m == name)
                    .map(|(_, t)| *t)
            })
            .unwrap_or_else(|| panic!("stdlib/{} is not embedded", rel.display()));
        assert_eq!(embedded, text, "{name}");
        n += 1;
    }
    assert_eq!(
        n,
        regusc::resolve::domains().len() + regusc::resolve::STDLIB.len()
    );
}
