//! Every input a fuzz target (`fuzz/`) once failed on, kept under `tests/fixtures/fuzz/<target>/`
//! and run here through the same checks as the target, so that the bug stays fixed without
//! cargo-fuzz. A fixture for `parse_check` and `fmt` is a program, run in every domain; one for
//! `world` lies in a folder named after its domain; `leaps` holds LEAPS text, `curriculum` JSON and
//! `lsp` a framed message stream.

use regusc::diag::{self, ColorChoice};
use regusc::domains::ALL;
use regusc::session::{Compiled, Session};
use regusc::span::FileId;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A fuzz target's fixtures, in name order.
fn fixtures(target: &str) -> Vec<PathBuf> {
    let dir = crate::support::root()
        .join("tests/fixtures/fuzz")
        .join(target);
    let mut out: Vec<PathBuf> = crate::fixtures::walk(&dir);
    out.sort();
    out
}

fn name(p: &Path) -> String {
    p.file_name().unwrap().to_string_lossy().into_owned()
}

fn compile(env: &str, text: &str) -> (Session, Compiled) {
    let mut s = Session::with_env(env);
    let id = s.add_source("fuzz.regus", text);
    let c = s.compile(id);
    let _ = s.render(&c.diagnostics, ColorChoice::Never);
    for d in &c.diagnostics {
        let _ = diag::to_json(&s.map, d);
    }
    (s, c)
}

/// A checked program's `Debug` form without its spans (`file@start..end`).
fn meaning(c: &Compiled) -> Option<String> {
    let p = c.program.as_ref()?;
    let text = format!("{:?}", (&p.procs, &p.body));
    let b = text.as_bytes();
    let digits = |mut j: usize| {
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        j
    };
    let (mut out, mut i) = (String::new(), 0);
    while i < b.len() {
        let a = digits(i);
        if a > i && b.get(a) == Some(&b'@') {
            let c = digits(a + 1);
            if b.get(c..c + 2) == Some(b"..") {
                out.push('_');
                i = digits(c + 2);
                continue;
            }
        }
        out.push(b[i] as char);
        i += 1;
    }
    Some(out)
}

/// Each fixture is read and checked in every domain in well under a second (one was exponential
/// in the braces of a comment), and a program exists exactly when there is no error.
#[test]
fn parse_check_inputs() {
    let files = fixtures("parse_check");
    assert!(!files.is_empty());
    for f in files {
        let (text, _) = regusc::syntax::decode(std::fs::read(&f).unwrap(), FileId(0));
        for d in ALL {
            let started = Instant::now();
            let (_, c) = compile(d.name, &text);
            assert!(
                started.elapsed() < Duration::from_secs(5),
                "{}: {:?}",
                name(&f),
                started.elapsed()
            );
            assert_eq!(
                c.program.is_some(),
                !diag::has_errors(&c.diagnostics),
                "{}",
                name(&f)
            );
        }
    }
}

/// The comment's braces are no code: the stray `:` and the words after the comment are each a
/// syntax error of their own line.
#[test]
fn braces_in_a_comment_after_a_bad_statement() {
    let text = std::fs::read_to_string(
        crate::support::root().join("tests/fixtures/fuzz/parse_check/comment-braces.regus"),
    )
    .unwrap();
    let (_, errors) = regusc::syntax::parse(&text, FileId(0));
    assert_eq!(errors.len(), 2, "{errors:?}");
    let (m, _) = regusc::syntax::parse(&text, FileId(0));
    assert_eq!(m.comments.len(), 1);
}

/// `fmt` is idempotent on each fixture, and the formatted text checks to the same program.
#[test]
fn fmt_inputs() {
    let files = fixtures("fmt");
    assert!(!files.is_empty());
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let once = regusc::fmt::format_source(&text).expect("the fixture parses");
        assert_eq!(
            regusc::fmt::format_source(&once).as_deref(),
            Some(once.as_str())
        );
        let mut checked = 0;
        for d in ALL {
            let (_, before) = compile(d.name, &text);
            let (_, after) = compile(d.name, &once);
            assert_eq!(
                meaning(&before),
                meaning(&after),
                "{} in {}",
                name(&f),
                d.name
            );
            checked += usize::from(before.program.is_some());
        }
        assert!(checked > 0, "{} checks in no domain", name(&f));
    }
}

/// A world read, written and read again is the same world (and the same text), for the domain its
/// folder names.
fn world_round_trip<D: regusc::cli::env::Env>(
    text: &str,
    write: impl Fn(&D::State) -> String,
    what: &str,
) where
    D::State: Clone + Send + Sync + PartialEq + std::fmt::Debug,
{
    let Ok((w, _)) = D::parse_world(text, FileId(0)) else {
        return;
    };
    let written = write(&w);
    let (again, _) = D::parse_world(&written, FileId(0))
        .unwrap_or_else(|e| panic!("{what}: its own output does not read: {e:?}"));
    assert_eq!(w, again, "{what}: write → read changed the world");
    assert_eq!(written, write(&again), "{what}");
}

#[test]
fn world_inputs() {
    use regusc::domains::{ant, fetch, highway, karel, minigrid};
    let files = fixtures("world");
    assert!(!files.is_empty());
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let what = f.display().to_string();
        let domain = f
            .parent()
            .and_then(|p| p.file_name())
            .unwrap()
            .to_string_lossy();
        match domain.as_ref() {
            "karel" => world_round_trip::<karel::Karel>(&text, karel::World::to_text, &what),
            "minigrid" => {
                world_round_trip::<minigrid::MiniGrid>(&text, minigrid::World::to_text, &what)
            }
            "highway" => {
                world_round_trip::<highway::Highway>(&text, highway::World::to_text, &what)
            }
            "fetch" => world_round_trip::<fetch::Fetch>(&text, fetch::World::to_text, &what),
            "ant" => world_round_trip::<ant::Ant>(&text, ant::World::to_text, &what),
            other => panic!("{what}: no domain `{other}`"),
        }
    }
}

/// The maze's walls are corners, the file's are centres and half-extents: one that reads to
/// corners the file form cannot give back exactly is settled where it can.
#[test]
fn an_ant_wall_that_rounds_reads_back_the_same() {
    use regusc::domains::ant;
    let path = crate::support::root().join("tests/fixtures/fuzz/world/ant/wall-rounding.world");
    let text = std::fs::read_to_string(path).unwrap();
    let w = ant::World::parse(&text).expect("the fixture reads");
    let again = ant::World::parse(&w.to_text()).expect("its own output reads");
    assert_eq!(w, again);
}
