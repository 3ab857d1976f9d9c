use super::*;
use crate::span::FileId;
use std::collections::{BTreeSet, VecDeque};

const SEEDS: u64 = 3000;

fn marked(w: &World) -> Vec<(usize, usize)> {
    w.cells().filter(|&(r, c)| w.markers(r, c) > 0).collect()
}

#[test]
fn names_round_trip() {
    for t in Task::ALL {
        assert_eq!(Task::from_name(t.name()), Some(t));
    }
    let names: Vec<&str> = Task::ALL.iter().map(|t| t.name()).collect();
    assert_eq!(
        names,
        [
            "stairClimber",
            "fourCorners",
            "topOff",
            "maze",
            "cleanHouse",
            "harvester",
            "seeder",
            "doorKey"
        ]
    );
    assert_eq!(Task::from_name("doorkey"), None);
    assert_eq!(Task::from_name("randomMaze"), None);
    assert_eq!(Task::CleanHouse.max_steps(), 1000);
    assert_eq!(Task::DoorKey.max_steps(), 250);
    assert_eq!(Task::Maze.max_steps(), 100);
}

#[test]
fn generated_worlds_are_valid_and_deterministic() {
    for t in Task::ALL {
        for seed in 0..50 {
            let w = t.generate(seed);
            assert_eq!(w, t.generate(seed), "same seed, same world");
            assert_eq!((w.rows(), w.cols()), t.size());
            assert_eq!(w.task, Some(t));
            assert_eq!(w.max_steps, None);
            let spans = WorldSpans::none(FileId(0));
            assert_eq!(w.validate(&spans), Ok(()), "{} {seed}", t.name());
            assert_eq!(t.check_world(&w, &spans), Ok(()), "{} {seed}", t.name());
            assert_eq!(World::parse(&w.to_text(), FileId(0)), Ok(w));
        }
    }
    for t in [Task::FourCorners, Task::Harvester] {
        assert_eq!(
            t.generate(0),
            t.generate(12345),
            "{} is deterministic",
            t.name()
        );
    }
    assert_ne!(Task::Maze.generate(0), Task::Maze.generate(1));
}

#[test]
fn stair_climber_draws_45_pairs() {
    let stairs = stair_cells();
    let mut pairs = BTreeSet::new();
    for seed in 0..SEEDS {
        let w = Task::StairClimber.generate(seed);
        let (hr, hc, f) = w.hero();
        assert_eq!(f, Dir::East);
        let goal = marked(&w);
        assert_eq!(goal.len(), 1);
        let hi = stairs.iter().position(|&p| p == (hr, hc));
        let gi = goal
            .first()
            .and_then(|g| stairs.iter().position(|p| p == g));
        let (Some(hi), Some(gi)) = (hi, gi) else {
            panic!("seed {seed}: hero or goal off the stairs")
        };
        assert!(hi < gi, "the hero is on the lower stair");
        pairs.insert((hi, gi));
        // Walls: the staircase.
        for c in 2..=11 {
            assert!(w.is_wall(12 - c, c) && w.is_wall(13 - c, c));
        }
    }
    assert_eq!(pairs.len(), 45);
}

#[test]
fn four_corners_and_harvester_layouts() {
    let w = Task::FourCorners.generate(3);
    assert_eq!(w.hero(), (10, 2, Dir::East));
    assert_eq!(w.marked_cells(), 0);
    assert_eq!(w.cells().filter(|&(r, c)| !w.is_wall(r, c)).count(), 100);
    let h = Task::Harvester.generate(3);
    assert_eq!(h.hero(), (10, 1, Dir::East));
    assert_eq!(h.marked_cells(), 100);
    assert!(h
        .cells()
        .all(|(r, c)| h.is_wall(r, c) || h.markers(r, c) == 1));
}

#[test]
fn top_off_marker_distribution() {
    let mut empty = 0u64;
    let mut per_cell = [0u64; 11];
    for seed in 0..SEEDS {
        let w = Task::TopOff.generate(seed);
        assert_eq!(w.hero(), (10, 1, Dir::East));
        let m = marked(&w);
        assert!(m
            .iter()
            .all(|&(r, c)| r == 10 && (1..=9).contains(&c) && w.markers(r, c) == 1));
        for &(_, c) in &m {
            if let Some(p) = per_cell.get_mut(c) {
                *p += 1;
            }
        }
        if m.is_empty() {
            empty += 1;
        }
    }
    // 0.9^9 = 0.387; the standard error over 3000 seeds is 0.009, so 0.04 is over 4 sigma.
    let frac = empty as f64 / SEEDS as f64;
    assert!(
        (frac - 0.9f64.powi(9)).abs() < 0.04,
        "empty fraction {frac}"
    );
    for (c, &n) in per_cell.iter().enumerate().skip(1).take(9) {
        let p = n as f64 / SEEDS as f64;
        assert!((p - 0.1).abs() < 0.025, "column {c}: {p}");
    }
    assert_eq!(per_cell.get(10), Some(&0), "(10, 10) is always empty");
}

fn open_cells(w: &World) -> Vec<(usize, usize)> {
    w.cells().filter(|&(r, c)| !w.is_wall(r, c)).collect()
}

#[test]
fn mazes_are_connected_trees() {
    let mut goal_on_start = 0;
    let mut shapes = BTreeSet::new();
    for seed in 0..SEEDS {
        let w = Task::Maze.generate(seed);
        assert_eq!(w.hero(), (6, 1, Dir::East));
        let open = open_cells(&w);
        // 9 lattice cells and the 8 links of a spanning tree.
        assert_eq!(open.len(), 17, "seed {seed}");
        for r in [2, 4, 6] {
            for c in [1, 3, 5] {
                assert!(!w.is_wall(r, c));
            }
        }
        for i in 0..8 {
            assert!(
                w.is_wall(1, i) && w.is_wall(i, 6),
                "row 1 and column 6 stay wall"
            );
        }
        // Breadth-first search from the start reaches every open cell.
        let mut seen = BTreeSet::from([(6usize, 1usize)]);
        let mut queue = VecDeque::from([(6usize, 1usize)]);
        while let Some((r, c)) = queue.pop_front() {
            for (nr, nc) in [(r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)] {
                if !w.is_wall(nr, nc) && seen.insert((nr, nc)) {
                    queue.push_back((nr, nc));
                }
            }
        }
        assert_eq!(seen.len(), open.len(), "seed {seed}: not connected");
        let goal = marked(&w);
        assert_eq!(goal.len(), 1);
        let g = goal.first().copied().unwrap_or((0, 0));
        assert!(!w.is_wall(g.0, g.1), "the goal is on an open cell");
        if g == (6, 1) {
            goal_on_start += 1;
        }
        shapes.insert(open);
    }
    // Uniform over 17 open cells: about 176 of 3000 on the start.
    assert!((100..260).contains(&goal_on_start), "{goal_on_start}");
    // The artifact's search (claim all unvisited neighbours of the popped cell) can build 6 trees of
    // the 3×3 lattice from the corner; all occur. (A classic backtracker would build 14 others.)
    assert_eq!(shapes.len(), 6);
    // The artifact's own mazes are among them.
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/karel-artifact-sample/maze");
    for i in 0..3 {
        let p = dir.join(format!("{i}.world"));
        let text = std::fs::read_to_string(&p)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
        let w = World::parse(&text, FileId(0)).unwrap_or_else(|e| panic!("{e:?}"));
        assert!(shapes.contains(&open_cells(&w)), "{}", p.display());
    }
}

#[test]
fn clean_house_garbage() {
    let candidates = clean_house_candidates();
    assert_eq!(candidates.len(), 73);
    assert!(candidates.iter().all(|&(_, c)| (1..=12).contains(&c)));
    let mut used = BTreeSet::new();
    for seed in 0..SEEDS {
        let w = Task::CleanHouse.generate(seed);
        assert_eq!(w.hero(), (1, 13, Dir::South));
        assert_eq!(w.markers(2, 12), 2, "the dustbin");
        let garbage: Vec<_> = w.cells().filter(|&(r, c)| w.markers(r, c) == 1).collect();
        assert_eq!(garbage.len(), 10, "10 distinct cells");
        assert_eq!(w.marked_cells(), 11);
        for g in &garbage {
            assert!(
                candidates.contains(g),
                "seed {seed}: {g:?} is not a candidate"
            );
            assert!(!CLEAN_HOUSE_EXCLUDED.contains(g));
            used.insert(*g);
        }
        for (r, row) in CLEAN_HOUSE_MAP.iter().enumerate() {
            for (c, ch) in row.bytes().enumerate() {
                assert_eq!(w.is_wall(r, c), ch == b'#');
            }
        }
    }
    assert_eq!(
        used.len(),
        73 - 5,
        "every allowed candidate is drawn sometimes"
    );
}

#[test]
fn seeder_starts_cover_the_interior() {
    let mut cells = BTreeSet::new();
    let mut facings = BTreeSet::new();
    for seed in 0..SEEDS {
        let w = Task::Seeder.generate(seed);
        let (r, c, f) = w.hero();
        assert!((1..=6).contains(&r) && (1..=6).contains(&c));
        assert_eq!(w.marked_cells(), 0);
        cells.insert((r, c));
        facings.insert(f);
    }
    assert_eq!(cells.len(), 36);
    assert_eq!(facings.len(), 4);
}

#[test]
fn door_key_starts_cover_the_rooms() {
    let (mut heroes, mut keys, mut targets, mut facings) = (
        BTreeSet::new(),
        BTreeSet::new(),
        BTreeSet::new(),
        BTreeSet::new(),
    );
    let mut key_under_hero = 0;
    for seed in 0..SEEDS {
        let w = Task::DoorKey.generate(seed);
        let (r, c, f) = w.hero();
        assert!((1..=6).contains(&r) && (1..=3).contains(&c));
        for row in 0..8 {
            assert!(w.is_wall(row, 4));
        }
        let m = marked(&w);
        assert_eq!(m.len(), 2);
        let (Some(&key), Some(&target)) =
            (m.iter().find(|p| p.1 <= 3), m.iter().find(|p| p.1 >= 5))
        else {
            panic!("seed {seed}: no key or target")
        };
        assert!((1..=6).contains(&key.0));
        assert!((1..=5).contains(&target.0) && (5..=6).contains(&target.1));
        if key == (r, c) {
            key_under_hero += 1;
        }
        heroes.insert((r, c));
        keys.insert(key);
        targets.insert(target);
        facings.insert(f);
    }
    assert_eq!(heroes.len(), 18);
    assert_eq!(keys.len(), 18);
    assert_eq!(targets.len(), 10);
    assert_eq!(facings.len(), 4);
    assert!(
        key_under_hero > 50,
        "the key may be under the hero: {key_under_hero}"
    );
}

fn parse(text: &str) -> (World, WorldSpans) {
    match World::parse_spanned(text, FileId(0)) {
        Ok(x) => x,
        Err(e) => panic!("{e:?}"),
    }
}

fn line_col(text: &str, offset: u32) -> (usize, usize) {
    crate::span::SourceFile::new("t", text).line_col(offset as usize)
}

#[test]
fn task_requirements() {
    let two_goals = "hero 1 1 east\ngrid\n#####\n#.1.#\n#..1#\n#####\n";
    let (w, s) = parse(two_goals);
    for t in [Task::Maze, Task::StairClimber] {
        let e = t.check_world(&w, &s).err();
        let Some(e) = e else {
            panic!("{} accepted two goals", t.name())
        };
        assert_eq!(e.code(), "E0416");
        assert_eq!(
            line_col(two_goals, e.span.start),
            (5, 4),
            "the second marked cell"
        );
        assert_eq!(
            e.related.map(|r| line_col(two_goals, r.start)),
            Some((4, 3))
        );
    }
    assert_eq!(Task::CleanHouse.check_world(&w, &s), Ok(()));
    assert_eq!(Task::Seeder.check_world(&w, &s), Ok(()));
    assert_eq!(Task::FourCorners.check_world(&w, &s), Ok(()));

    let dustbin = "hero 1 1 east\ngrid\n#####\n#...#\n#.2.#\n#####\n";
    let (w, s) = parse(dustbin);
    assert!(
        Task::CleanHouse.check_world(&w, &s).is_err(),
        "a 2 is not garbage"
    );
    assert_eq!(
        Task::Maze.check_world(&w, &s),
        Ok(()),
        "the goal may hold 2"
    );
    let none = "hero 1 1 east\ngrid\n#####\n#...#\n#...#\n#####\n";
    let (w, s) = parse(none);
    let codes: Vec<_> = [
        Task::Maze,
        Task::StairClimber,
        Task::CleanHouse,
        Task::DoorKey,
    ]
    .iter()
    .map(|t| {
        t.check_world(&w, &s)
            .err()
            .map(|e| (e.code(), line_col(none, e.span.start)))
    })
    .collect();
    assert!(
        codes.iter().all(|c| *c == Some(("E0416", (2, 1)))),
        "{codes:?}"
    );

    let tiny = "hero 1 1 east\ngrid\n####\n#..#\n####\n";
    let (w, s) = parse(tiny);
    assert!(Task::FourCorners.check_world(&w, &s).is_err());

    let door_two_keys = "hero 1 1 east\ngrid\n########\n#1..#..#\n#..1#..#\n#...#1.#\n#...#..#\n#...#..#\n#...#..#\n########\n";
    let (w, s) = parse(door_two_keys);
    let e = Task::DoorKey.check_world(&w, &s).err();
    assert_eq!(
        e.map(|e| (e.code(), line_col(door_two_keys, e.span.start))),
        Some(("E0416", (5, 4)))
    );
    let door_ok = "hero 1 1 east\ngrid\n########\n#1..#..#\n#...#..#\n#...#1.#\n#...#..#\n#...#..#\n#...#..#\n########\n";
    let (w, s) = parse(door_ok);
    assert_eq!(Task::DoorKey.check_world(&w, &s), Ok(()));
}

/// Every open cell reachable from `from`, and the number of links between open neighbours.
fn component(w: &World, from: (usize, usize)) -> (BTreeSet<(usize, usize)>, usize) {
    let mut seen = BTreeSet::from([from]);
    let mut queue = VecDeque::from([from]);
    while let Some((r, c)) = queue.pop_front() {
        for (nr, nc) in [(r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)] {
            if !w.is_wall(nr, nc) && seen.insert((nr, nc)) {
                queue.push_back((nr, nc));
            }
        }
    }
    let links = seen
        .iter()
        .map(|&(r, c)| {
            usize::from(seen.contains(&(r + 1, c))) + usize::from(seen.contains(&(r, c + 1)))
        })
        .sum();
    (seen, links)
}

#[test]
fn sized_worlds_grow_the_layout_and_the_fuel() {
    let scalable = [
        Task::StairClimber,
        Task::FourCorners,
        Task::TopOff,
        Task::Maze,
        Task::Harvester,
        Task::Seeder,
    ];
    for t in Task::ALL {
        assert_eq!(
            t.default_side().is_some(),
            scalable.contains(&t),
            "{}",
            t.name()
        );
    }
    assert_eq!(Task::CleanHouse.check_side(20), Err(SideError::Fixed));
    assert_eq!(Task::DoorKey.check_side(8), Err(SideError::Fixed));
    assert_eq!(
        Task::Maze.check_side(MIN_SIDE - 1),
        Err(SideError::OutOfRange)
    );
    assert_eq!(
        Task::Maze.check_side(MAX_SIDE + 1),
        Err(SideError::OutOfRange)
    );
    // The fuel scales with the inner area, rounded up.
    assert_eq!(Task::Maze.max_steps_at(8), 100);
    assert_eq!(Task::Maze.max_steps_at(16), 545); // 100 × 14² / 6²
    assert_eq!(Task::Harvester.max_steps_at(24), 4840); // 1000 × 22² / 10²
    assert_eq!(Task::StairClimber.max_steps_at(36), 1156);
    for t in scalable {
        let d = t.default_side().unwrap_or(0);
        for seed in 0..40 {
            assert_eq!(
                t.generate_at(seed, Some(d)),
                t.generate(seed),
                "default side"
            );
            assert_eq!(t.generate_at(seed, None), t.generate(seed));
        }
        for n in [MIN_SIDE, 9, 16, 24, 37, MAX_SIDE] {
            for seed in 0..20 {
                let w = t.generate_at(seed, Some(n));
                let at = format!("{} side {n} seed {seed}", t.name());
                assert_eq!((w.rows(), w.cols()), (n, n), "{at}");
                assert_eq!(
                    w.max_steps,
                    Some(t.max_steps_at(n)).filter(|_| n != d),
                    "{at}"
                );
                let spans = WorldSpans::none(FileId(0));
                assert_eq!(w.validate(&spans), Ok(()), "{at}");
                assert_eq!(t.check_world(&w, &spans), Ok(()), "{at}");
                assert_eq!(World::parse(&w.to_text(), FileId(0)), Ok(w.clone()), "{at}");
                let (hr, hc, facing) = w.hero();
                match t {
                    Task::StairClimber => {
                        let stairs = stair_cells_at(n);
                        assert_eq!(stairs.len(), n - 2);
                        let hero = stairs.iter().position(|&p| p == (hr, hc));
                        let goal = marked(&w)
                            .first()
                            .and_then(|g| stairs.iter().position(|p| p == g));
                        assert!(hero.is_some() && goal.is_some() && hero < goal, "{at}");
                        assert_eq!(facing, Dir::East);
                    }
                    Task::FourCorners => assert_eq!((hr, hc, facing), (n - 2, 2, Dir::East)),
                    Task::TopOff => {
                        assert_eq!((hr, hc), (n - 2, 1));
                        assert!(
                            marked(&w)
                                .iter()
                                .all(|&(r, c)| r == n - 2 && (1..=n - 3).contains(&c)),
                            "{at}"
                        );
                    }
                    Task::Harvester => assert_eq!(marked(&w).len(), (n - 2) * (n - 2), "{at}"),
                    Task::Seeder => {
                        assert!((1..n - 1).contains(&hr) && (1..n - 1).contains(&hc), "{at}");
                        assert!(marked(&w).is_empty());
                    }
                    Task::Maze => {
                        assert_eq!((hr, hc), (n - 2, 1));
                        // A perfect maze: every open cell reachable from the start, and a tree
                        // (one link fewer than cells), over the lattice of every second cell.
                        let open = open_cells(&w);
                        let (seen, links) = component(&w, (hr, hc));
                        assert_eq!(seen.len(), open.len(), "{at}: not connected");
                        assert_eq!(links + 1, open.len(), "{at}: not a tree");
                        let lattice = (n - 1) / 2;
                        assert_eq!(open.len(), 2 * lattice * lattice - 1, "{at}");
                        assert_eq!(marked(&w).len(), 1);
                    }
                    _ => {}
                }
            }
        }
    }
    // Larger mazes are of many shapes (the default side draws 6).
    let shapes: BTreeSet<_> = (0..200)
        .map(|s| open_cells(&Task::Maze.generate_at(s, Some(16))))
        .collect();
    assert!(shapes.len() > 190, "{}", shapes.len());
}
