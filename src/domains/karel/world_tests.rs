use super::*;
use crate::diag::{render, ColorChoice};
use crate::span::{SourceFile, SourceMap};
use std::path::PathBuf;

const ROOM: &str = "#####\n#...#\n#.2.#\n#####\n";

fn err(text: &str) -> WorldError {
    match World::parse(text, FileId(0)) {
        Ok(w) => panic!("accepted a bad world:\n{text}\n{w:?}"),
        Err(e) => e,
    }
}

fn at(text: &str, offset: u32) -> (usize, usize) {
    SourceFile::new("w", text).line_col(offset as usize)
}

#[test]
fn parses_the_format() {
    let text = "// a comment\ntask topOff   // trailing comment\nhero 2 3 south\nmax_steps 7\ngrid\n#####\n#...#\n#..3#\n#####\n\n";
    let (w, spans) = match World::parse_spanned(text, FileId(0)) {
        Ok(x) => x,
        Err(e) => panic!("{e:?}"),
    };
    assert_eq!((w.rows(), w.cols()), (4, 5));
    assert_eq!(w.task, Some(Task::TopOff));
    assert_eq!(w.max_steps, Some(7));
    assert_eq!(w.hero(), (2, 3, Dir::South));
    assert_eq!(w.markers(2, 3), 3);
    assert!(w.is_wall(0, 0) && !w.is_wall(1, 1));
    assert!(w.is_wall(99, 99), "outside is wall");
    assert_eq!(w.markers(99, 99), 0);
    assert_eq!(spans.task.map(|s| at(text, s.start)), Some((2, 6)));
    assert_eq!(at(text, spans.cell(2, 3).start), (8, 4));
    assert_eq!(spans.row_starts.len(), 4);
    // CRLF line ends, indented rows, blank lines inside the grid, upper-case facing.
    let crlf = "hero 1 1 EAST\r\ngrid\r\n  #####\r\n\r\n  #...#\r\n  #####  \r\n";
    let w2 = World::parse(crlf, FileId(0));
    assert!(
        matches!(&w2, Ok(w) if w.rows() == 3 && w.hero().2 == Dir::East),
        "{w2:?}"
    );
}

#[test]
fn text_round_trip() {
    let mut w = World::new(5, 7);
    w.set_markers(2, 3, 9);
    w.set_markers(3, 5, 1);
    w.set_wall(2, 2, true);
    w.set_hero(3, 1, Dir::West);
    w.task = Some(Task::Seeder);
    w.max_steps = Some(0);
    let text = w.to_text();
    assert_eq!(
        text,
        "task seeder\nhero 3 1 west\nmax_steps 0\ngrid\n#######\n#.....#\n#.#9..#\n#....1#\n#######\n"
    );
    assert_eq!(World::parse(&text, FileId(0)), Ok(w.clone()));
    assert!(w.fits_text_format());
    w.set_markers(1, 1, 12);
    assert!(!w.fits_text_format());
    assert!(w.to_text().contains("#9..."), "saturated at 9");
}

fn sample_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data/karel-artifact-sample")
}

#[test]
fn artifact_sample_worlds_round_trip() {
    let dir = sample_dir();
    let tasks = std::fs::read_dir(&dir).unwrap_or_else(|e| {
        panic!(
            "the artifact sample must be at {} ({e}); it is part of the project's shared data",
            dir.display()
        )
    });
    let mut count = 0;
    for task_dir in tasks.flatten() {
        let Ok(files) = std::fs::read_dir(task_dir.path()) else {
            continue;
        };
        for f in files.flatten() {
            let p = f.path();
            if p.extension().and_then(|e| e.to_str()) != Some("world") {
                continue;
            }
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            let (w, spans) = World::parse_spanned(&text, FileId(0))
                .unwrap_or_else(|e| panic!("{}: {e:?}", p.display()));
            let again = World::parse(&w.to_text(), FileId(0));
            assert_eq!(again.as_ref(), Ok(&w), "{}", p.display());
            let task = w.task.unwrap_or_else(|| panic!("{}: no task", p.display()));
            assert_eq!(task.check_world(&w, &spans), Ok(()), "{}", p.display());
            assert_eq!((w.rows(), w.cols()), task.size(), "{}", p.display());
            count += 1;
        }
    }
    assert!(count >= 20, "only {count} sample worlds found");
}

#[test]
fn every_error_kind_has_its_code_and_place() {
    let g = "grid\n#####\n#...#\n#####\n";
    let h = "hero 1 1 east\n";
    let cases: Vec<(String, &str, (usize, usize))> = vec![
        (format!("heroes 1 1 east\n{g}"), "E0401", (1, 1)),
        (format!("{h}#####\n"), "E0401", (2, 1)),
        (format!("{h}  hero 1 2 north\n{g}"), "E0402", (2, 3)),
        (format!("task maze\ntask maze\n{h}{g}"), "E0402", (2, 1)),
        (format!("hero 1 1\n{g}"), "E0403", (1, 1)),
        (format!("{h}grid 5\n"), "E0403", (2, 1)),
        (format!("task\n{h}{g}"), "E0403", (1, 1)),
        (format!("hero x 1 east\n{g}"), "E0404", (1, 6)),
        (format!("{h}max_steps -3\n{g}"), "E0404", (2, 11)),
        (
            format!("hero 1 99999999999999999999 east\n{g}"),
            "E0404",
            (1, 8),
        ),
        (format!("hero 1 1 up\n{g}"), "E0405", (1, 10)),
        (format!("task mazes\n{h}{g}"), "E0406", (1, 6)),
        (h.to_string(), "E0407", (2, 1)),
        (format!("{h}grid\n\n// nothing\n"), "E0408", (2, 1)),
        (format!("{h}grid\n#####\n#.x.#\n#####\n"), "E0409", (4, 3)),
        (format!("{h}grid\n#####\n#.é.#\n#####\n"), "E0409", (4, 3)),
        (format!("{h}grid\n#####\n#..#\n#####\n"), "E0410", (4, 1)),
        (format!("{h}max_steps 2000000000\n{g}"), "E0411", (2, 11)),
        (format!("{h}grid\n{}\n", "#".repeat(1025)), "E0411", (3, 1)),
        (
            format!("{h}grid\n{}", "#\n".repeat(1025)),
            "E0411",
            (1027, 1),
        ),
        (g.to_string(), "E0412", (1, 1)),
        (format!("task maze\n{g}"), "E0412", (2, 1)),
        (format!("hero 3 1 east\n{g}"), "E0413", (1, 6)),
        (format!("hero 1 5 east\n{g}"), "E0413", (1, 6)),
        (format!("hero 0 0 east\n{g}"), "E0414", (1, 1)),
        (format!("{h}grid\n#####\n#....\n#####\n"), "E0415", (4, 5)),
        (format!("{h}grid\n##.##\n#...#\n#####\n"), "E0415", (3, 3)),
    ];
    for (text, code, pos) in cases {
        let e = err(&text);
        assert_eq!(
            (e.code(), at(&text, e.span.start)),
            (code, pos),
            "{text:?}: {e:?}"
        );
        let d = e.clone().into_diagnostic();
        assert_eq!(d.code, code);
        assert!(d.hint.as_deref().is_some_and(|h| !h.is_empty()));
        assert!(d.primary.is_some());
        let mut map = SourceMap::new();
        map.add("t.world", text.clone());
        let shown = render(&map, &[d], ColorChoice::Never);
        assert!(shown.contains(code), "{shown}");
    }
}

#[test]
fn error_details() {
    let e = err("task randomMaze\nhero 1 1 east\ngrid\n###\n#.#\n###\n");
    assert_eq!(
        e.kind,
        WorldErrorKind::UnknownTask {
            name: "randomMaze".into(),
            suggestion: Some("maze")
        }
    );
    assert!(e
        .into_diagnostic()
        .hint
        .is_some_and(|h| h.contains("`maze`")));
    let e = err("task doorkey\nhero 1 1 east\ngrid\n###\n#.#\n###\n");
    assert!(e
        .into_diagnostic()
        .hint
        .is_some_and(|h| h.contains("`doorKey`")));
    let text = "hero 1 1 east\nhero 1 1 east\ngrid\n###\n#.#\n###\n";
    let d = err(text).into_diagnostic();
    assert_eq!(
        d.secondary.first().map(|l| at(text, l.span.start)),
        Some((1, 1))
    );
    let text = "hero 0 1 east\ngrid\n###\n#.#\n###\n";
    let e = err(text);
    assert_eq!(e.kind, WorldErrorKind::HeroOnWall { row: 0, col: 1 });
    assert_eq!(e.related.map(|s| at(text, s.start)), Some((3, 2)));
    let text = "hero 1 1 east\ngrid\n#####\n#...#\n####\n";
    let e = err(text);
    assert_eq!(
        e.kind,
        WorldErrorKind::RaggedRow {
            row: 2,
            expected: 5,
            found: 4
        }
    );
    assert_eq!(e.related.map(|s| at(text, s.start)), Some((3, 1)));
    assert_eq!(e.span.len(), 4);
}

#[test]
fn task_resolution() {
    let text = "task maze\nhero 1 1 east\ngrid\n###\n#1#\n###\n";
    let (w, s) = World::parse_spanned(text, FileId(0)).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(resolve_task(&w, &s, None), Ok(Task::Maze));
    assert_eq!(resolve_task(&w, &s, Some(Task::Maze)), Ok(Task::Maze));
    let e = resolve_task(&w, &s, Some(Task::TopOff)).err();
    assert_eq!(e.as_ref().map(|e| e.code()), Some("E0417"));
    assert_eq!(e.map(|e| at(text, e.span.start)), Some((1, 6)));
    let text = "hero 1 1 east\ngrid\n###\n#1#\n###\n";
    let (w, s) = World::parse_spanned(text, FileId(0)).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(resolve_task(&w, &s, Some(Task::Seeder)), Ok(Task::Seeder));
    let e = resolve_task(&w, &s, None).err();
    assert_eq!(
        e.map(|e| (e.code(), at(text, e.span.start))),
        Some(("E0418", (2, 1)))
    );
}

#[test]
fn codes_are_distinct_and_documented() {
    let src = include_str!("world.rs");
    let kinds = [
        WorldErrorKind::UnknownDirective(String::new()),
        WorldErrorKind::DuplicateDirective("hero"),
        WorldErrorKind::WrongArgCount {
            directive: "hero",
            expected: "",
            found: 0,
        },
        WorldErrorKind::BadNumber {
            what: "row",
            text: String::new(),
        },
        WorldErrorKind::BadFacing(String::new()),
        WorldErrorKind::UnknownTask {
            name: String::new(),
            suggestion: None,
        },
        WorldErrorKind::MissingGrid,
        WorldErrorKind::EmptyGrid,
        WorldErrorKind::BadCell('x'),
        WorldErrorKind::RaggedRow {
            row: 0,
            expected: 0,
            found: 0,
        },
        WorldErrorKind::TooLarge {
            what: "",
            found: 0,
            max: 0,
        },
        WorldErrorKind::MissingHero,
        WorldErrorKind::HeroOutside {
            row: 0,
            col: 0,
            rows: 0,
            cols: 0,
        },
        WorldErrorKind::HeroOnWall { row: 0, col: 0 },
        WorldErrorKind::OpenBorder { row: 0, col: 0 },
        WorldErrorKind::TaskRequirement {
            task: Task::Maze,
            message: String::new(),
            hint: "h".into(),
        },
        WorldErrorKind::TaskMismatch {
            world: Task::Maze,
            requested: Task::TopOff,
        },
        WorldErrorKind::NoTask,
    ];
    let mut codes: Vec<&str> = kinds.iter().map(|k| k.code()).collect();
    for (i, c) in codes.iter().enumerate() {
        assert_eq!(*c, format!("E04{:02}", i + 1));
        assert!(
            src.contains(&format!("//! - `{c}`")),
            "{c} not in the module doc"
        );
    }
    codes.dedup();
    assert_eq!(codes.len(), kinds.len());
}

#[test]
fn mangled_files_never_panic() {
    use rand::{RngExt, SeedableRng};
    let base = format!("task cleanHouse\nhero 1 1 east\nmax_steps 9\ngrid\n{ROOM}");
    let alphabet: Vec<char> = "#.123\n x-/é\r9grid hero task".chars().collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for _ in 0..3000 {
        let mut chars: Vec<char> = base.chars().collect();
        for _ in 0..rng.random_range(1..6u32) {
            let i = rng.random_range(0..chars.len() as u32) as usize;
            let ch = alphabet
                .get(rng.random_range(0..alphabet.len() as u32) as usize)
                .copied()
                .unwrap_or('.');
            match rng.random_range(0..3u32) {
                0 => {
                    chars.remove(i);
                }
                1 => chars.insert(i, ch),
                _ => {
                    if let Some(c) = chars.get_mut(i) {
                        *c = ch;
                    }
                }
            }
        }
        let text: String = chars.into_iter().collect();
        match World::parse_spanned(&text, FileId(0)) {
            Ok((w, s)) => {
                for t in Task::ALL {
                    let _ = t.check_world(&w, &s);
                }
                assert_eq!(World::parse(&w.to_text(), FileId(0)).as_ref(), Ok(&w));
            }
            Err(e) => {
                assert!(e.span.end as usize <= text.len());
                assert!(text.is_char_boundary(e.span.start as usize));
                let mut map = SourceMap::new();
                map.add("t.world", text.clone());
                let _ = render(&map, &[e.into_diagnostic()], ColorChoice::Never);
            }
        }
    }
}

#[test]
fn dir_turns() {
    for d in Dir::ALL {
        assert_eq!(d.left().right(), d);
        assert_eq!(Dir::from_name(d.name()), Some(d));
        let (dr, dc) = d.delta();
        assert_eq!(
            d.left().delta(),
            (-dc, dr),
            "left maps (dr, dc) to (-dc, dr)"
        );
    }
    assert_eq!(Dir::East.left(), Dir::North);
    assert_eq!(Dir::from_name("up"), None);
}
