use super::*;
use crate::span::FileId;

fn sid(name: &str) -> Id {
    MINIGRID.skill_id(name).unwrap_or(Id::MAX)
}
fn pid(name: &str) -> Id {
    MINIGRID.predicate_id(name).unwrap_or(Id::MAX)
}
fn oid(name: &str) -> Id {
    MINIGRID.object_id(name).unwrap_or(Id::MAX)
}

fn on(task: Task, text: &str) -> MiniGrid {
    let w = World::parse(text, FileId(0)).unwrap_or_else(|e| panic!("bad test world: {e:?}"));
    let mut m = MiniGrid::new(task);
    m.reset_state(&w);
    m
}

fn holds(m: &MiniGrid, pred: &str, obj: &str) -> bool {
    let args: Vec<Id> = if obj.is_empty() {
        vec![]
    } else {
        vec![oid(obj)]
    };
    m.predicate(pid(pred), &args)
}

fn step(m: &mut MiniGrid, skill: &str, obj: &str) -> f64 {
    let args: Vec<Id> = if obj.is_empty() {
        vec![]
    } else {
        vec![oid(obj)]
    };
    m.skill(sid(skill), &args)
}

#[test]
fn info_lists_match_the_declarations() {
    assert_eq!(MINIGRID.name, "minigrid");
    for name in MINIGRID
        .predicates
        .iter()
        .chain(MINIGRID.skills)
        .chain(MINIGRID.objects)
    {
        assert!(MINIGRID.module.contains(name), "{name} not declared");
    }
    let names: Vec<&str> = Task::ALL.iter().map(|t| t.name()).collect();
    assert_eq!(MINIGRID.tasks, names.as_slice());
    assert_eq!(
        (pid("present"), pid("onRight"), pid("clearToDrop")),
        (PRESENT, ON_RIGHT, CLEAR_TO_DROP)
    );
    assert_eq!((sid("move"), sid("toggle")), (MOVE, TOGGLE));
    assert_eq!((oid("goal"), oid("lockedDoor")), (GOAL, LOCKED_DOOR));
}

/// Each front cell against the predicates that look at the front (the agent faces east).
#[test]
fn front_predicates_truth_table() {
    // (cell, frontIsClear, frontIsLava, clearToDrop, present(o) for goal key ball box door lockedDoor)
    let table: [(&str, bool, bool, bool, [bool; 6]); 10] = [
        ("..", true, false, true, [false; 6]),
        ("##", false, false, false, [false; 6]),
        ("GG", true, false, false, [false; 6]), // present(goal) is standing on it
        ("~~", false, true, false, [false; 6]),
        (
            "Ky",
            true,
            false,
            false,
            [false, true, false, false, false, false],
        ),
        (
            "Ar",
            false,
            false,
            false,
            [false, false, true, false, false, false],
        ),
        (
            "Bb",
            false,
            false,
            false,
            [false, false, false, true, false, false],
        ),
        (
            "Dg",
            true,
            false,
            false,
            [false, false, false, false, true, false],
        ),
        (
            "Lp",
            false,
            false,
            false,
            [false, false, false, false, true, true],
        ),
        ("Oe", true, false, false, [false; 6]),
    ];
    for (cell, clear, lava, drop, present) in table {
        let m = on(
            Task::DoorKey8x8,
            &format!("agent 1 1 east\ngrid\n##########\n##..{cell}..##\n##########\n"),
        );
        assert_eq!(holds(&m, "frontIsClear", ""), clear, "frontIsClear {cell}");
        assert_eq!(holds(&m, "frontIsLava", ""), lava, "frontIsLava {cell}");
        assert_eq!(holds(&m, "clearToDrop", ""), drop, "clearToDrop {cell}");
        for (o, want) in MINIGRID.objects.iter().zip(present) {
            assert_eq!(holds(&m, "present", o), want, "present({o}) facing {cell}");
        }
    }
}

/// The side cells: empty, the goal and every door (locked too) are clear; keys and lava are not.
#[test]
fn side_predicates_truth_table() {
    for (cell, clear) in [
        ("..", true),
        ("##", false),
        ("GG", true),
        ("~~", false),
        ("Ky", false),
        ("Ar", false),
        ("Dg", true),
        ("Lp", true),
        ("Oe", true),
    ] {
        // The agent faces north beside the cell: at (2, 1) it is on its right (and the wall on its
        // left), at (2, 3) on its left.
        let text = |col: usize| {
            format!(
                "agent 2 {col} north\ngrid\n##########\n##......##\n##..{cell}..##\n##########\n"
            )
        };
        let right = on(Task::DoorKey8x8, &text(1));
        assert_eq!(holds(&right, "rightIsClear", ""), clear, "right {cell}");
        assert!(!holds(&right, "leftIsClear", ""), "the wall on the left");
        let left = on(Task::DoorKey8x8, &text(3));
        assert_eq!(holds(&left, "leftIsClear", ""), clear, "left {cell}");
    }
}

#[test]
fn present_goal_means_standing_on_it() {
    let mut m = on(
        Task::RandomCrossing,
        "agent 1 1 east\ngrid\n##########\n##..GG..##\n##########\n",
    );
    assert!(
        !holds(&m, "present", "goal"),
        "facing the goal is not present"
    );
    assert_eq!(step(&mut m, "move", ""), 1.0);
    assert!(holds(&m, "present", "goal"));
    assert_eq!(m.status(), Some(Termination::Goal));
}

/// `onRight(o)`/`onLeft(o)`: three cells to the side; the first cell that is not empty decides.
#[test]
fn side_rays() {
    // The agent at row 1 col 1 facing north: right is east along row 1, `cells` from col 2 on.
    let ray = |cells: &str| {
        let border = "##".repeat(cells.len() / 2 + 3);
        on(
            Task::RandomCrossing,
            &format!("agent 1 1 north\ngrid\n{border}\n##..{cells}##\n{border}\n"),
        )
    };
    assert!(holds(&ray("....GG.."), "onRight", "goal"), "third cell");
    assert!(
        !holds(&ray("......GG"), "onRight", "goal"),
        "fourth cell is too far"
    );
    assert!(
        !holds(&ray("..##GG.."), "onRight", "goal"),
        "a wall stops the ray"
    );
    assert!(
        !holds(&ray("..OyGG.."), "onRight", "goal"),
        "so does an open door"
    );
    assert!(holds(&ray("..Ly...."), "onRight", "lockedDoor"));
    assert!(
        holds(&ray("..Ly...."), "onRight", "door"),
        "a locked door is a door"
    );
    assert!(!holds(&ray("..Dy...."), "onRight", "lockedDoor"));
    assert!(holds(&ray("..Ab...."), "onRight", "ball"));
    assert!(
        !holds(&ray("..KyAb.."), "onRight", "ball"),
        "the key comes first"
    );
    assert!(!holds(&ray("........"), "onRight", "goal"));
    assert!(
        !holds(&ray("....GG.."), "onLeft", "goal"),
        "left is the wall"
    );
    let left = on(
        Task::RandomCrossing,
        "agent 1 1 south\ngrid\n############\n##....GG..##\n############\n",
    );
    // (From (1, 1) facing south, left is east: the goal at (1, 3) is the second cell.)
    assert!(holds(&left, "onLeft", "goal") && !holds(&left, "onRight", "goal"));
}

#[test]
fn moves_turns_and_lava() {
    let mut m = on(
        Task::LavaCrossing,
        "agent 1 1 east\ngrid\n############\n##....Dy~~##\n##GG......##\n############\n",
    );
    let fuel = m.steps();
    assert_eq!(step(&mut m, "move", ""), 0.0);
    assert_eq!(m.world().agent(), (1, 2, Dir::East));
    assert_eq!(
        step(&mut m, "move", ""),
        0.0,
        "a closed door stops the agent"
    );
    assert_eq!(m.world().agent(), (1, 2, Dir::East));
    assert_eq!(m.steps(), fuel + 2, "a blocked move costs fuel too");
    step(&mut m, "turnRight", "");
    assert_eq!(m.world().agent().2, Dir::South);
    step(&mut m, "turnLeft", "");
    assert!(holds(&m, "frontIsClear", ""), "a closed door is clear");
    step(&mut m, "toggle", "lockedDoor");
    assert_eq!(m.world().get(1, 3).kind, Kind::ClosedDoor, "not locked");
    step(&mut m, "toggle", "door");
    assert_eq!(m.world().get(1, 3).kind, Kind::OpenDoor);
    assert!(holds(&m, "frontIsClear", ""), "an open door is clear");
    step(&mut m, "move", "");
    assert_eq!(m.world().agent().1, 3, "onto the open door");
    assert!(holds(&m, "frontIsLava", "") && !holds(&m, "frontIsClear", ""));
    assert_eq!(step(&mut m, "move", ""), -1.0, "lava");
    assert_eq!(m.status(), Some(Termination::Failure));
    assert_eq!(
        step(&mut m, "turnLeft", ""),
        0.0,
        "nothing runs after the end"
    );
}

#[test]
fn pickup_drop_and_locked_doors() {
    let mut m = on(
        Task::UnlockPickup,
        "agent 1 1 east\ngrid\n############\n##..Kr..Ly##\n##......Ab##\n############\n",
    );
    step(&mut m, "pickup", "ball");
    assert_eq!(
        m.world().carrying(),
        None,
        "pickup(ball) does not take a key"
    );
    step(&mut m, "pickup", "key");
    assert_eq!(
        m.world().carrying(),
        Some(Cell::new(Kind::Key, Colour::Red))
    );
    assert_eq!(m.world().get(1, 2).kind, Kind::Empty);
    assert!(holds(&m, "carrying", "key") && !holds(&m, "carrying", "ball"));
    step(&mut m, "move", "");
    step(&mut m, "toggle", "lockedDoor");
    assert_eq!(
        m.world().get(1, 4).kind,
        Kind::LockedDoor,
        "a red key does not open a yellow door"
    );
    step(&mut m, "drop", "ball");
    assert!(
        m.world().carrying().is_some(),
        "drop(ball) does not drop a key"
    );
    step(&mut m, "turnRight", "");
    step(&mut m, "drop", "key");
    assert_eq!(m.world().get(2, 2).kind, Kind::Key);
    assert_eq!(m.world().carrying(), None);
    // A yellow key opens it; toggle(door) acts on locked doors too.
    let mut m = on(
        Task::UnlockPickup,
        "agent 1 3 east\ncarrying key yellow\ngrid\n############\n##......Ly##\n##....Ab..##\n############\n",
    );
    step(&mut m, "toggle", "door");
    assert_eq!(m.world().get(1, 4).kind, Kind::OpenDoor);
    assert!(!holds(&m, "present", "door"), "an open door is no `door`");
    step(&mut m, "toggle", "door");
    assert_eq!(
        m.world().get(1, 4).kind,
        Kind::OpenDoor,
        "toggle(door) does not close"
    );
    // Carrying the key, the agent cannot pick up the ball; after dropping it, it can (reward 1).
    step(&mut m, "turnRight", "");
    assert!(holds(&m, "present", "ball"));
    assert_eq!(step(&mut m, "pickup", "ball"), 0.0);
    step(&mut m, "turnRight", "");
    step(&mut m, "drop", "key");
    assert_eq!(m.world().get(1, 2).kind, Kind::Key);
    step(&mut m, "turnLeft", "");
    assert_eq!(step(&mut m, "pickup", "ball"), 1.0);
    assert_eq!(m.status(), Some(Termination::Goal));
}

#[test]
fn put_near_targets_and_reward() {
    let text = "agent 1 2 east\ncarrying key yellow\ngrid\n############\n##........##\n##....Ab..##\n##........##\n############\n";
    let mut m = on(Task::PutNearTwoRoom, text);
    assert_eq!(m.targets().len(), 8, "{:?}", m.targets());
    assert_eq!(
        step(&mut m, "drop", "key"),
        1.0,
        "(1, 3) is next to the ball at (2, 3)"
    );
    // Behind a door, the one target is two cells left of the ball.
    let m = on(
        Task::PutNearTwoRoom,
        "agent 1 1 east\ncarrying key yellow\ngrid\n############\n##..Oy....##\n##..##Ab..##\n############\n",
    );
    assert_eq!(
        m.targets(),
        vec![(1, 3), (1, 4), (2, 4)],
        "the ball at (2, 3) is right of a wall: its empty neighbours"
    );
    let m = on(
        Task::PutNearTwoRoom,
        "agent 1 1 east\ncarrying key yellow\ngrid\n############\n##....OyAb##\n##..##....##\n############\n",
    );
    assert_eq!(m.targets(), vec![(1, 2)]);
}

#[test]
fn fuel_counts_skills_and_iterations() {
    let mut m = on(
        Task::DoorKey8x8,
        "agent 1 1 east\nmax_steps 3\ngrid\n############\n##......GG##\n############\n",
    );
    step(&mut m, "turnLeft", "");
    m.end_iteration();
    step(&mut m, "turnRight", "");
    assert_eq!(m.status(), None, "3 of 3 spent");
    m.end_iteration();
    assert_eq!(
        m.status(),
        Some(Termination::Fuel),
        "the artifact's `steps > max_steps`"
    );
    assert_eq!(step(&mut m, "move", ""), 0.0);
    assert_eq!(m.steps(), 4);
    assert_eq!(m.world().agent().1, 1, "the move did not run");
}
