use super::*;

fn err(text: &str) -> WorldError {
    match World::parse(text, FileId(0)) {
        Ok(w) => panic!("accepted a bad world:\n{text}\n{w:?}"),
        Err(e) => e,
    }
}

const GRID: &str = "grid\n##########\n##..KyLy##\n##GG~~Ab##\n##########\n";

#[test]
fn parses_the_format() {
    let text = format!(
        "// a comment\ntask doorKey8x8 // trailing\nagent 1 1 south\ncarrying ball purple\nmax_steps 9\n{GRID}\n"
    );
    let (w, spans) = World::parse_spanned(&text, FileId(0)).unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!((w.rows(), w.cols()), (4, 5));
    assert_eq!(w.task, Some(Task::DoorKey8x8));
    assert_eq!(w.max_steps, Some(9));
    assert_eq!(w.agent(), (1, 1, Dir::South));
    assert_eq!(w.carrying(), Some(Cell::new(Kind::Ball, Colour::Purple)));
    assert_eq!(w.get(1, 2), Cell::new(Kind::Key, Colour::Yellow));
    assert_eq!(w.get(1, 3), Cell::new(Kind::LockedDoor, Colour::Yellow));
    assert_eq!(w.get(2, 1), Cell::GOAL);
    assert_eq!(w.get(2, 2), Cell::LAVA);
    assert_eq!(w.get(99, 99), Cell::WALL, "outside is wall");
    let cell = spans.cell(1, 2);
    assert_eq!(&text[cell.start as usize..cell.end as usize], "Ky");
    // Gym ids name tasks too.
    let gym = format!("task MiniGrid-DoorKey-8x8-v0\nagent 1 1 east\n{GRID}");
    assert_eq!(
        World::parse(&gym, FileId(0)).map(|w| w.task),
        Ok(Some(Task::DoorKey8x8))
    );
}

#[test]
fn text_round_trip() {
    let mut w = World::new(5, 6);
    w.set(1, 2, Cell::new(Kind::OpenDoor, Colour::Green));
    w.set(2, 3, Cell::new(Kind::Box, Colour::Grey));
    w.set(3, 4, Cell::GOAL);
    w.set_agent(3, 1, Dir::West);
    w.set_carrying(Some(Cell::new(Kind::Key, Colour::Red)));
    w.task = Some(Task::LockedRoom);
    w.max_steps = Some(0);
    let text = w.to_text();
    assert_eq!(
        text,
        "task lockedRoom\nagent 3 1 west\ncarrying key red\nmax_steps 0\ngrid\n############\n##..Og....##\n##....Be..##\n##......GG##\n############\n"
    );
    assert_eq!(World::parse(&text, FileId(0)), Ok(w.clone()));
    assert!(!w.set_carrying(Some(Cell::WALL)), "only items are carried");
    assert_eq!(
        World::from_rows(&["######", "##..##", "######"]).map(|w| w.cols()),
        Some(3)
    );
    assert!(World::from_rows(&["#####"]).is_none(), "half a cell");
}

/// One world per error kind, with its code.
#[test]
fn every_error_kind_has_its_code() {
    let cases: &[(&str, &str)] = &[
        ("hero 1 1 east\ngrid\n######\n", "E0401"),
        ("agent 1 1 east\nagent 1 1 east\ngrid\n######\n", "E0402"),
        ("agent 1 1\ngrid\n######\n", "E0403"),
        ("agent x 1 east\ngrid\n######\n", "E0404"),
        ("agent 1 1 up\ngrid\n######\n", "E0405"),
        ("task doorkey\nagent 1 1 east\ngrid\n######\n", "E0406"),
        ("agent 1 1 east\n", "E0407"),
        ("agent 1 1 east\ngrid\n", "E0408"),
        ("agent 1 1 east\ngrid\n######\n##Kx##\n######\n", "E0409"),
        ("agent 1 1 east\ngrid\n######\n##..#\n######\n", "E0409"),
        ("agent 1 1 east\ngrid\n######\n##....##\n######\n", "E0410"),
        (
            "agent 1 1 east\nmax_steps 99999999999\ngrid\n######\n",
            "E0411",
        ),
        ("grid\n######\n##..##\n######\n", "E0412"),
        ("agent 9 1 east\ngrid\n######\n##..##\n######\n", "E0413"),
        ("agent 1 1 east\ngrid\n######\n##Ky##\n######\n", "E0414"),
        ("agent 1 1 east\ngrid\n######\n##~~##\n######\n", "E0414"),
        ("agent 1 1 east\ngrid\n######\n##....\n######\n", "E0415"),
        (
            "agent 1 1 east\ncarrying door red\ngrid\n######\n##..##\n######\n",
            "E0419",
        ),
        (
            "agent 1 1 east\ncarrying key pink\ngrid\n######\n##..##\n######\n",
            "E0419",
        ),
    ];
    for (text, code) in cases {
        assert_eq!(err(text).code(), *code, "{text}");
    }
    // Non-ASCII never panics and is one bad cell.
    assert_eq!(
        err("agent 1 1 east\ngrid\n######\n##é.##\n######\n").code(),
        "E0409"
    );
    let suggestion = err("task doorKey8x9\nagent 1 1 east\ngrid\n######\n");
    assert!(
        matches!(&suggestion.kind, WorldErrorKind::UnknownTask { suggestion: Some(s), .. } if *s == "doorKey8x8"),
        "{suggestion:?}"
    );
}

#[test]
fn task_resolution() {
    let (w, spans) = World::parse_spanned(
        &format!("task multiRoom\nagent 1 1 east\n{GRID}"),
        FileId(0),
    )
    .unwrap_or_else(|e| panic!("{e:?}"));
    assert_eq!(resolve_task(&w, &spans, None), Ok(Task::MultiRoom));
    assert_eq!(
        resolve_task(&w, &spans, Some(Task::MultiRoom)),
        Ok(Task::MultiRoom)
    );
    assert_eq!(
        resolve_task(&w, &spans, Some(Task::LockedRoom)).map_err(|e| e.code()),
        Err("E0417")
    );
    let mut untasked = w.clone();
    untasked.task = None;
    assert_eq!(
        resolve_task(&untasked, &spans, None).map_err(|e| e.code()),
        Err("E0418")
    );
}
