use super::*;
use crate::span::FileId;
use std::path::PathBuf;

fn sid(name: &str) -> Id {
    KAREL.skill_id(name).unwrap_or(Id::MAX)
}

fn pid(name: &str) -> Id {
    KAREL.predicate_id(name).unwrap_or(Id::MAX)
}

fn world(text: &str) -> World {
    match World::parse(text, FileId(0)) {
        Ok(w) => w,
        Err(e) => panic!("bad test world: {e:?}"),
    }
}

fn karel_on(task: Task, text: &str) -> Karel {
    let mut k = Karel::new(task);
    k.reset_state(&world(text));
    k
}

/// Runs skills by name, returning the sum of their rewards (protocol: a skill only when status is None).
fn run(k: &mut Karel, skills: &[&str]) -> f64 {
    let mut total = 0.0;
    for s in skills {
        if k.status().is_some() {
            break;
        }
        total += k.skill(sid(s), &[0]);
    }
    total
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn info_lists_match_the_declarations() {
    assert_eq!(KAREL.name, "karel");
    for name in KAREL
        .predicates
        .iter()
        .chain(KAREL.skills)
        .chain(KAREL.objects)
    {
        assert!(KAREL.module.contains(name), "{name} not declared");
    }
    let names: Vec<&str> = Task::ALL.iter().map(|t| t.name()).collect();
    assert_eq!(KAREL.tasks, names.as_slice());
    assert_eq!(sid("move"), MOVE);
    assert_eq!(sid("put"), PUT);
    assert_eq!(pid("present"), PRESENT);
    assert_eq!(pid("rightIsClear"), RIGHT_IS_CLEAR);
}

#[test]
fn predicates_follow_the_facing() {
    // Hero in a corridor facing east: front clear, left (north) and right (south) walls.
    let mut k = karel_on(Task::Maze, "hero 1 2 east\ngrid\n#####\n#1..#\n#####\n");
    assert!(k.predicate(pid("frontIsClear"), &[]));
    assert!(!k.predicate(pid("leftIsClear"), &[]));
    assert!(!k.predicate(pid("rightIsClear"), &[]));
    assert!(!k.predicate(pid("present"), &[0]));
    run(&mut k, &["turnLeft"]);
    // Facing north: front wall, left (west) clear, right (east) clear.
    assert!(!k.predicate(pid("frontIsClear"), &[]));
    assert!(k.predicate(pid("leftIsClear"), &[]));
    assert!(k.predicate(pid("rightIsClear"), &[]));
    assert_eq!(k.hero(), (1, 2, Dir::North));
    run(&mut k, &["turnRight", "turnRight"]);
    assert_eq!(k.hero(), (1, 2, Dir::South));
    run(&mut k, &["move"]); // into the wall: nothing, but a step
    assert_eq!(k.hero(), (1, 2, Dir::South));
    assert_eq!(k.steps(), 4);
}

#[test]
fn stair_climber_scores() {
    let text = "hero 10 1 east\ngrid\n############\n#..........#\n#.........##\n#........###\n#.......##.#\n#......##..#\n#.....##...#\n#....##....#\n#..1##.....#\n#..##......#\n#.##.......#\n############\n";
    let mut k = karel_on(Task::StairClimber, text);
    assert_eq!(k.initial_reward(), 0.0);
    assert!(close(run(&mut k, &["move"]), 0.0)); // (10, 2) is wall
    assert_eq!(k.hero(), (10, 1, Dir::East));
    let r = run(
        &mut k,
        &["turnLeft", "move", "turnRight", "move", "turnLeft", "move"],
    );
    assert!(close(r, 0.0));
    assert_eq!(k.status(), None);
    assert!(close(run(&mut k, &["turnRight", "move"]), 1.0));
    assert_eq!(k.hero(), (8, 3, Dir::East));
    assert_eq!(k.status(), Some(Termination::Goal));
    assert_eq!(k.steps(), 9);
    // Off the stairs: (8, 1) is not one of the 19 valid cells.
    let mut k = karel_on(Task::StairClimber, text);
    assert!(close(run(&mut k, &["turnLeft", "move", "move"]), -1.0));
    assert_eq!(k.hero(), (8, 1, Dir::North));
    assert_eq!(k.status(), Some(Termination::Failure));
    assert!(close(k.skill(MOVE, &[]), 0.0), "no skill after the stop");
    assert_eq!(k.steps(), 3);
}

#[test]
fn stair_climber_valid_cells_are_the_nineteen() {
    let k = {
        let mut k = Karel::new(Task::StairClimber);
        k.reset_seed(3);
        k
    };
    let Scorer::StairClimber { valid, .. } = &k.scorer else {
        panic!("wrong scorer")
    };
    let mut got: Vec<(usize, usize)> = (0..valid.len())
        .filter(|&i| valid.get(i).copied().unwrap_or(false))
        .map(|i| k.board.coords(i))
        .collect();
    got.sort_unstable();
    let mut want: Vec<(usize, usize)> = (1..=9).flat_map(|r| [(r, 10 - r), (r, 11 - r)]).collect();
    want.push((10, 1));
    want.sort_unstable();
    assert_eq!(got, want);
}

#[test]
fn four_corners_scores() {
    let mut k = Karel::new(Task::FourCorners);
    k.reset_seed(0);
    assert_eq!(k.hero(), (10, 2, Dir::East));
    let r = run(&mut k, &["turnLeft", "turnLeft", "move", "put"]);
    assert!(close(r, 0.25));
    assert_eq!(k.hero(), (10, 1, Dir::West));
    assert!(
        close(run(&mut k, &["put"]), -0.25),
        "a corner with 2 scores 0"
    );
    assert!(close(k.score(), 0.0));
    assert!(close(run(&mut k, &["pickUp"]), 0.25));
    // A stray marker zeroes the score.
    assert!(close(run(&mut k, &["turnRight", "move", "put"]), -0.25));
    assert!(close(run(&mut k, &["pickUp"]), 0.25));
    // Three corners marked initially; the fourth completes it.
    let mut w = Task::FourCorners.generate(0);
    for (r, c) in [(1, 1), (1, 10), (10, 10)] {
        w.set_markers(r, c, 1);
    }
    w.set_hero(10, 1, Dir::North);
    k.reset_state(&w);
    assert!(close(k.initial_reward(), 0.75));
    assert!(close(run(&mut k, &["put"]), 0.25));
    assert_eq!(k.status(), Some(Termination::Goal));
    assert_eq!(k.steps(), 1);
}

#[test]
fn top_off_prefix_rule() {
    let text = "hero 10 1 east\ngrid\n############\n#..........#\n#..........#\n#..........#\n#..........#\n#..........#\n#..........#\n#..........#\n#..........#\n#..........#\n#..1.1.....#\n############\n";
    let mut k = karel_on(Task::TopOff, text);
    assert!(close(k.initial_reward(), 0.0));
    let r = run(&mut k, &["move", "move", "put"]);
    assert!(close(r, 1.0 / 3.0));
    let r = run(&mut k, &["move", "move", "put"]);
    assert!(close(r, 1.0 / 3.0));
    let r = run(&mut k, &["move", "move", "move", "move"]);
    assert!(close(r, 0.0));
    assert_eq!(k.status(), None);
    assert!(close(run(&mut k, &["move"]), 1.0 / 3.0));
    assert_eq!(k.hero(), (10, 10, Dir::East));
    assert_eq!(k.status(), Some(Termination::Goal));
    assert!(close(k.score(), 1.0));
    // A marker on an initially empty cell before the first target clears the flag.
    let mut k = karel_on(Task::TopOff, text);
    let r = run(&mut k, &["move", "put", "move", "put"]);
    assert!(close(r, 0.0));
    // Three markers on a target clear it too.
    let mut k = karel_on(Task::TopOff, text);
    run(&mut k, &["move", "move", "put"]);
    assert!(close(k.score(), 1.0 / 3.0));
    run(&mut k, &["put"]);
    assert!(close(k.score(), 0.0));
    // The second target after a broken first does not count.
    run(&mut k, &["move", "move", "put"]);
    assert!(close(k.score(), 0.0));
}

#[test]
fn top_off_empty_board_goal_is_reaching_the_end() {
    let mut w = World::new(12, 12);
    w.set_hero(10, 1, Dir::East);
    let mut k = Karel::new(Task::TopOff);
    k.reset_state(&w);
    let r = run(&mut k, &["move"; 9]);
    assert!(close(r, 1.0));
    assert_eq!(k.status(), Some(Termination::Goal));
    assert_eq!(k.steps(), 9);
}

#[test]
fn maze_goal_drop_and_initial_state() {
    let text = "hero 1 3 west\ngrid\n#####\n#1..#\n#####\n";
    let mut k = karel_on(Task::Maze, text);
    assert!(close(run(&mut k, &["move", "move"]), 1.0));
    assert_eq!(k.status(), Some(Termination::Goal));
    let mut k = karel_on(Task::Maze, text);
    assert!(close(run(&mut k, &["move", "put"]), -1.0));
    assert_eq!(k.status(), Some(Termination::Failure));
    // Start on the goal: reported 1.0 if no skill runs, never scored before a skill.
    let on_goal = "hero 1 1 east\ngrid\n#####\n#1..#\n#####\n";
    let mut k = karel_on(Task::Maze, on_goal);
    assert!(close(k.initial_reward(), 1.0));
    assert_eq!(k.status(), None, "the initial state is not scored");
    let r = run(&mut k, &["move"]);
    assert!(close(k.initial_reward() + r, 0.0));
    assert_eq!(k.status(), None);
    // A turn keeps the hero on the goal: the score after the skill is 1.
    let mut k = karel_on(Task::Maze, on_goal);
    assert!(close(run(&mut k, &["turnLeft"]), 0.0));
    assert_eq!(k.status(), Some(Termination::Goal));
}

#[test]
fn clean_house_counts_garbage_cells_only() {
    let text = "hero 1 1 east\ngrid\n######\n#112.#\n######\n";
    let mut k = karel_on(Task::CleanHouse, text);
    assert!(close(run(&mut k, &["pickUp"]), 0.5));
    assert!(close(run(&mut k, &["pickUp"]), 0.0), "empty cell: no-op");
    assert_eq!(k.steps(), 2);
    assert!(
        close(run(&mut k, &["move", "move", "pickUp", "pickUp"]), 0.0),
        "dustbin"
    );
    assert!(close(
        run(&mut k, &["turnLeft", "turnLeft", "move", "put", "put"]),
        0.0
    ));
    assert!(close(run(&mut k, &["pickUp", "pickUp"]), 0.0));
    assert!(
        close(run(&mut k, &["move", "put"]), -0.5),
        "garbage put back"
    );
    let r = run(
        &mut k,
        &["pickUp", "turnLeft", "turnLeft", "move", "pickUp"],
    );
    assert!(close(r, 1.0));
    assert_eq!(k.status(), Some(Termination::Goal));
}

#[test]
fn harvester_fraction_of_empty_cells() {
    let mut k = Karel::new(Task::Harvester);
    k.reset_seed(7);
    assert!(close(k.initial_reward(), 0.0));
    assert!(close(run(&mut k, &["pickUp"]), 0.01));
    assert!(close(run(&mut k, &["pickUp"]), 0.0));
    assert!(close(run(&mut k, &["put", "put"]), -0.01));
    assert!(close(
        run(&mut k, &["pickUp", "pickUp", "move", "pickUp"]),
        0.02
    ));
    assert_eq!(k.steps(), 8);
}

#[test]
fn seeder_cut_at_two_markers() {
    let mut k = Karel::new(Task::Seeder);
    k.reset_seed(0);
    assert!(close(run(&mut k, &["put"]), 1.0 / 36.0));
    assert_eq!(k.status(), None);
    let before = k.steps();
    assert_eq!(before, 1);
    let r = run(&mut k, &["put"]);
    assert!(close(r, -1.0 / 36.0));
    assert_eq!(k.steps(), k.max_steps() + 1);
    assert_eq!(k.status(), Some(Termination::Fuel));
    // Enclosing loops still add their +1.
    k.end_iteration();
    assert_eq!(k.steps(), 1002);
    assert_eq!(k.status(), Some(Termination::Fuel));
    assert!(close(k.score(), 0.0));
}

#[test]
fn seeder_full_board_is_the_goal() {
    let mut w = Task::Seeder.generate(0);
    for r in 1..=6 {
        for c in 1..=6 {
            w.set_markers(r, c, 1);
        }
    }
    w.set_markers(1, 1, 0);
    w.set_hero(1, 1, Dir::North);
    let mut k = Karel::new(Task::Seeder);
    k.reset_state(&w);
    assert!(close(k.initial_reward(), 35.0 / 36.0));
    assert!(close(run(&mut k, &["put"]), 1.0 / 36.0));
    assert_eq!(k.status(), Some(Termination::Goal));
}

#[test]
fn door_key_latch_door_and_cap() {
    let text = "hero 2 2 east\ngrid\n########\n#...#..#\n#..1#1.#\n#...#..#\n#...#..#\n#7..#..#\n#...#..#\n########\n";
    let mut k = karel_on(Task::DoorKey, text);
    assert!(close(run(&mut k, &["move"]), 0.0));
    assert!(!k.predicate(FRONT_IS_CLEAR, &[]), "the door is closed");
    assert!(k.is_wall(2, 4) && k.is_wall(3, 4));
    assert!(close(run(&mut k, &["pickUp"]), 0.5));
    assert!(k.predicate(FRONT_IS_CLEAR, &[]), "the door opened");
    assert!(!k.is_wall(2, 4) && !k.is_wall(3, 4));
    assert!(k.is_wall(1, 4) && k.is_wall(4, 4));
    assert_eq!(k.markers(5, 1), 5, "capped at 5 when the door opens");
    assert!(close(run(&mut k, &["put"]), 0.0), "latched");
    assert!(close(k.score(), 0.5));
    assert_eq!(k.status(), None);
    assert!(close(run(&mut k, &["move", "move", "put"]), 0.5));
    assert_eq!(k.hero(), (2, 5, Dir::East));
    assert_eq!(k.status(), Some(Termination::Goal));
    assert_eq!(k.steps(), 6);
    // Later puts are not capped.
    let text2 = "hero 5 1 north\ngrid\n########\n#...#..#\n#...#1.#\n#...#..#\n#...#..#\n#1..#..#\n#...#..#\n########\n";
    let mut k = karel_on(Task::DoorKey, text2);
    run(&mut k, &["pickUp"]);
    assert!(close(k.score(), 0.5));
    run(&mut k, &["put"; 7]);
    assert_eq!(k.markers(5, 1), 7, "puts after the opening are not capped");
}

#[test]
fn door_key_target_needs_the_latch() {
    // The hero starts in the right room: a second marker on the target before the key is picked
    // up scores nothing (the score is 0 until the key cell is empty).
    let text = "hero 2 5 east\ngrid\n########\n#...#..#\n#..1#1.#\n#...#..#\n#...#..#\n#...#..#\n#...#..#\n########\n";
    let mut k = karel_on(Task::DoorKey, text);
    assert!(close(run(&mut k, &["put"]), 0.0));
    assert!(k.is_wall(2, 4));
}

#[test]
fn fuel_rules() {
    let mut w = Task::FourCorners.generate(0);
    w.max_steps = Some(3);
    let mut k = Karel::new(Task::FourCorners);
    k.reset_state(&w);
    assert_eq!(k.max_steps(), 3);
    for _ in 0..3 {
        assert_eq!(k.status(), None);
        k.skill(TURN_LEFT, &[]);
    }
    assert_eq!(k.steps(), 3);
    assert_eq!(k.status(), None, "a skill still runs at steps == max_steps");
    k.skill(TURN_LEFT, &[]);
    assert_eq!(k.steps(), 4);
    assert_eq!(k.hero().2, Dir::East, "four left turns");
    assert_eq!(k.status(), Some(Termination::Fuel));
    k.skill(TURN_LEFT, &[]);
    assert_eq!(k.steps(), 4, "no skill at max_steps + 1");
    assert_eq!(k.hero().2, Dir::East);
    k.end_iteration();
    assert_eq!(k.steps(), 5);
    // Without the override the task budget applies again.
    k.reset_seed(0);
    assert_eq!(k.max_steps(), 100);
    assert_eq!(k.steps(), 0);
    assert_eq!(k.status(), None);
    // Loop iterations cost fuel: 100 empty iterations and one skill leave one more skill.
    for _ in 0..100 {
        k.end_iteration();
    }
    assert_eq!(k.status(), None);
    k.skill(TURN_LEFT, &[]);
    assert_eq!(k.status(), Some(Termination::Fuel));
}

#[test]
fn goal_wins_over_fuel_on_the_last_skill() {
    let mut w = World::new(3, 4);
    w.set_markers(1, 2, 1);
    w.max_steps = Some(0);
    let mut k = Karel::new(Task::Maze);
    k.reset_state(&w);
    run(&mut k, &["move"]);
    assert_eq!(k.steps(), 1);
    assert_eq!(k.status(), Some(Termination::Goal));
}

#[test]
fn snapshot_and_recording() {
    let mut k = Karel::new(Task::Harvester);
    k.set_recording(true);
    k.reset_seed(0);
    run(&mut k, &["pickUp", "move", "turnLeft"]);
    let w = k.world();
    assert_eq!(w.markers(10, 1), 0);
    assert_eq!(w.markers(10, 2), 1);
    assert_eq!(w.hero(), (10, 2, Dir::North));
    assert_eq!(w.task, Some(Task::Harvester));
    assert_eq!(k.frames().len(), 4);
    assert_eq!(k.frames().first().map(|f| f.markers(10, 1)), Some(1));
    assert_eq!(k.frames().last(), Some(&w));
    let mut k2 = Karel::new(Task::Harvester);
    k2.reset_state(&w);
    assert!(close(k2.initial_reward(), 0.01));
}

/// An independent, from-scratch score of `now` (karel.md read literally), for checking the
/// incremental one. `latched`: doorKey's key cell has been empty after some skill.
fn reference_score(task: Task, init: &World, now: &World, latched: bool) -> f64 {
    let (hr, hc, _) = now.hero();
    let cells: Vec<(usize, usize)> = init.cells().collect();
    let marked: Vec<(usize, usize)> = cells
        .iter()
        .copied()
        .filter(|&(r, c)| init.markers(r, c) > 0)
        .collect();
    let ones = cells
        .iter()
        .filter(|&&(r, c)| now.markers(r, c) == 1)
        .count();
    let any = cells
        .iter()
        .filter(|&&(r, c)| now.markers(r, c) > 0)
        .count();
    match task {
        Task::StairClimber => {
            let valid: Vec<(usize, usize)> = (1..=9)
                .flat_map(|r| [(r, 10 - r), (r, 11 - r)])
                .chain([(10, 1)])
                .collect();
            if marked.first() == Some(&(hr, hc)) {
                1.0
            } else if !valid.contains(&(hr, hc)) {
                -1.0
            } else {
                0.0
            }
        }
        Task::FourCorners => {
            let c = [(1, 1), (10, 1), (10, 10), (1, 10)]
                .iter()
                .filter(|&&(r, c)| now.markers(r, c) == 1)
                .count();
            if any > c {
                0.0
            } else {
                0.25 * c as f64
            }
        }
        Task::TopOff => {
            let mut flag = true;
            let mut total = 0.0;
            let mut initial = 0.0;
            for c in 1..=10 {
                if init.markers(10, c) > 0 {
                    initial += 1.0;
                    if now.markers(10, c) == 2 && flag {
                        total += 1.0;
                    } else {
                        flag = false;
                    }
                } else if now.markers(10, c) > 0 {
                    flag = false;
                }
            }
            if (hr, hc) == (10, 10) && flag {
                total += 1.0;
            }
            total / (initial + 1.0)
        }
        Task::Maze => {
            if marked.first() == Some(&(hr, hc)) {
                1.0
            } else if ones > 1 {
                -1.0
            } else {
                0.0
            }
        }
        Task::CleanHouse => {
            let garbage: Vec<_> = marked
                .iter()
                .filter(|&&(r, c)| init.markers(r, c) == 1)
                .collect();
            let clean = garbage
                .iter()
                .filter(|&&&(r, c)| now.markers(r, c) == 0)
                .count();
            clean as f64 / garbage.len() as f64
        }
        Task::Harvester => (100 - any) as f64 / 100.0,
        Task::Seeder => ones as f64 / 36.0,
        Task::DoorKey => {
            let target = marked.iter().find(|p| p.1 >= 5);
            if !latched {
                0.0
            } else if target.is_some_and(|&(r, c)| now.markers(r, c) == 2) {
                1.0
            } else {
                0.5
            }
        }
    }
}

#[test]
fn incremental_score_matches_a_full_recomputation() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    for task in Task::ALL {
        for seed in 0..40u64 {
            let init = task.generate(seed);
            let mut k = Karel::new(task);
            k.reset_state(&init);
            let mut total = k.initial_reward();
            let mut latched = false;
            let key = init
                .cells()
                .find(|&(r, c)| c <= 3 && init.markers(r, c) > 0)
                .unwrap_or((0, 0));
            assert!(close(k.score(), reference_score(task, &init, &init, false)));
            for _ in 0..400 {
                if k.status().is_some() {
                    break;
                }
                // Bias towards markers so that seeder/cleanHouse/doorKey events happen.
                let s = match rng.random_range(0..10u32) {
                    0..=3 => MOVE,
                    4 => TURN_LEFT,
                    5 => TURN_RIGHT,
                    6 | 7 => PICK_UP,
                    _ => PUT,
                };
                total += k.skill(s, &[0]);
                let now = k.world();
                if now.markers(key.0, key.1) == 0 {
                    latched = true;
                }
                let want = reference_score(task, &init, &now, latched);
                assert!(
                    close(k.score(), want),
                    "{} seed {seed}: incremental {} vs {want}",
                    task.name(),
                    k.score()
                );
                assert!(close(total, k.score()), "rewards add up to the score");
            }
        }
    }
}

// ---- A test-only interpreter for the artifact sample's programs (the protocol of domain.rs). ----

#[derive(Debug)]
enum Cond {
    Pred(Id),
    Not(Box<Cond>),
    And(Box<Cond>, Box<Cond>),
    Or(Box<Cond>, Box<Cond>),
}

#[derive(Debug)]
enum Stmt {
    Skill(Id),
    While(Cond, Vec<Stmt>),
    If(Cond, Vec<Stmt>, Vec<Stmt>),
    Skip,
}

struct MiniParser {
    toks: Vec<String>,
    pos: usize,
}

impl MiniParser {
    fn new(src: &str) -> MiniParser {
        let mut toks = Vec::new();
        let b: Vec<char> = src.chars().collect();
        let mut i = 0;
        while i < b.len() {
            let ch = b.get(i).copied().unwrap_or(' ');
            let next = b.get(i + 1).copied().unwrap_or(' ');
            if ch.is_whitespace() {
                i += 1;
            } else if ch == '/' && next == '/' {
                while i < b.len() && b.get(i) != Some(&'\n') {
                    i += 1;
                }
            } else if ch == '/' && next == '*' {
                i += 2;
                while i < b.len() && !(b.get(i) == Some(&'*') && b.get(i + 1) == Some(&'/')) {
                    i += 1;
                }
                i += 2;
            } else if ch.is_alphanumeric() || ch == '_' {
                let s = i;
                while b.get(i).is_some_and(|c| c.is_alphanumeric() || *c == '_') {
                    i += 1;
                }
                toks.push(b.get(s..i).unwrap_or(&[]).iter().collect());
            } else {
                toks.push(ch.to_string());
                i += 1;
            }
        }
        MiniParser { toks, pos: 0 }
    }

    fn peek(&self) -> &str {
        self.toks.get(self.pos).map(String::as_str).unwrap_or("")
    }

    fn next(&mut self) -> String {
        let t = self.peek().to_string();
        self.pos += 1;
        t
    }

    fn eat(&mut self, t: &str) {
        let got = self.next();
        assert_eq!(got, t, "mini parser: expected {t}");
    }

    fn program(&mut self) -> Vec<Stmt> {
        let mut out = Vec::new();
        while self.pos < self.toks.len() {
            out.push(self.stmt());
        }
        out
    }

    fn block(&mut self) -> Vec<Stmt> {
        if self.peek() != "{" {
            return vec![self.stmt()];
        }
        self.eat("{");
        let mut out = Vec::new();
        while self.peek() != "}" {
            out.push(self.stmt());
        }
        self.eat("}");
        if self.peek() == ";" {
            self.next();
        }
        out
    }

    fn stmt(&mut self) -> Stmt {
        let t = self.next();
        match t.as_str() {
            "while" => {
                self.eat("(");
                let c = self.cond();
                self.eat(")");
                Stmt::While(c, self.block())
            }
            "if" => {
                self.eat("(");
                let c = self.cond();
                self.eat(")");
                let then = self.block();
                let els = if self.peek() == "else" {
                    self.next();
                    self.block()
                } else {
                    Vec::new()
                };
                Stmt::If(c, then, els)
            }
            "skip" => {
                self.eat(";");
                Stmt::Skip
            }
            name => {
                let id = KAREL.skill_id(name);
                assert!(id.is_some(), "mini parser: unknown skill {name}");
                self.args();
                self.eat(";");
                Stmt::Skill(id.unwrap_or(0))
            }
        }
    }

    fn args(&mut self) {
        self.eat("(");
        while self.peek() != ")" {
            self.next();
        }
        self.eat(")");
    }

    fn cond(&mut self) -> Cond {
        let mut c = self.conj();
        while self.peek() == "or" {
            self.next();
            c = Cond::Or(Box::new(c), Box::new(self.conj()));
        }
        c
    }

    fn conj(&mut self) -> Cond {
        let mut c = self.unary();
        while self.peek() == "and" {
            self.next();
            c = Cond::And(Box::new(c), Box::new(self.unary()));
        }
        c
    }

    fn unary(&mut self) -> Cond {
        match self.peek() {
            "not" => {
                self.next();
                Cond::Not(Box::new(self.unary()))
            }
            "(" => {
                self.next();
                let c = self.cond();
                self.eat(")");
                c
            }
            _ => {
                let name = self.next();
                let id = KAREL.predicate_id(&name);
                assert!(id.is_some(), "mini parser: unknown predicate {name}");
                self.args();
                Cond::Pred(id.unwrap_or(0))
            }
        }
    }
}

fn eval_cond(c: &Cond, d: &Karel) -> bool {
    match c {
        Cond::Pred(p) => d.predicate(*p, &[0]),
        Cond::Not(c) => !eval_cond(c, d),
        Cond::And(a, b) => eval_cond(a, d) && eval_cond(b, d),
        Cond::Or(a, b) => eval_cond(a, d) || eval_cond(b, d),
    }
}

/// Returns false when the run stopped.
fn exec(block: &[Stmt], d: &mut Karel, reward: &mut f64) -> bool {
    for s in block {
        match s {
            Stmt::Skill(id) => {
                if d.status().is_some() {
                    return false;
                }
                *reward += d.skill(*id, &[0]);
                if d.status().is_some() {
                    return false;
                }
            }
            Stmt::While(c, body) => loop {
                if d.status().is_some() {
                    return false;
                }
                if !eval_cond(c, d) {
                    break;
                }
                let go_on = exec(body, d, reward);
                d.end_iteration();
                if !go_on {
                    return false;
                }
            },
            Stmt::If(c, a, b) => {
                let branch = if eval_cond(c, d) { a } else { b };
                if !exec(branch, d, reward) {
                    return false;
                }
            }
            Stmt::Skip => {}
        }
    }
    true
}

fn run_program(src: &str, d: &mut Karel) -> (f64, u64) {
    let prog = MiniParser::new(src).program();
    let mut reward = d.initial_reward();
    exec(&prog, d, &mut reward);
    (reward, d.steps())
}

fn sample_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/data/karel-artifact-sample")
}

fn read(p: &std::path::Path) -> String {
    match std::fs::read_to_string(p) {
        Ok(s) => s,
        Err(e) => panic!(
            "cannot read {} ({e}); the artifact sample must be at ../shared/data/karel-artifact-sample",
            p.display()
        ),
    }
}

#[test]
fn reproduces_every_row_of_the_artifact_sample() {
    let dir = sample_dir();
    let table = read(&dir.join("expected.tsv"));
    let mut rows = 0;
    let mut failures = Vec::new();
    for line in table.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split('\t').collect();
        let [task, world_path, prog_path, reward, steps] = f.as_slice() else {
            panic!("bad row {line:?}")
        };
        let task = Task::from_name(task).unwrap_or_else(|| panic!("unknown task {task}"));
        let w = world(&read(&dir.join(world_path)));
        assert_eq!(w.task, Some(task), "{world_path}");
        let mut k = Karel::new(task);
        k.reset_state(&w);
        let (got_r, got_s) = run_program(&read(&dir.join(prog_path)), &mut k);
        let want_r: f64 = reward.parse().unwrap_or(f64::NAN);
        let want_s: u64 = steps.parse().unwrap_or(u64::MAX);
        if !close(got_r, want_r) || got_s != want_s {
            failures.push(format!(
                "{world_path} {prog_path}: got ({got_r}, {got_s}), want ({want_r}, {want_s})"
            ));
        }
        assert!(close(got_r, k.score()), "rewards add up to the final score");
        rows += 1;
    }
    assert!(rows >= 100, "only {rows} rows");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn artifact_programs_from_karel_md_solve_their_tasks() {
    // Every seed of the task's own generator, as karel.md's logged solutions claim (maze, cleanHouse
    // and fourCorners are reported at 1.000 on 1000 seeds; here 200 seeds each).
    let cases = [
        (Task::FourCorners, "while (leftIsClear()) { if (not frontIsClear()) { put(marker); turnLeft(); } move(); }"),
        (Task::TopOff, "while (not rightIsClear()) { if (present(marker)) { put(marker); } move(); }"),
        (Task::StairClimber, "while (not frontIsClear()) { turnLeft(); move(); turnRight(); move(); }"),
        (Task::Maze, "while (not present(marker)) { if (rightIsClear()) { turnRight(); } if (not frontIsClear()) { turnLeft(); } move(); }"),
        (Task::CleanHouse, "while (not present(marker)) { while (not present(marker)) { if (leftIsClear()) { turnLeft(); } if (not frontIsClear()) { turnRight(); } move(); } pickUp(marker); }"),
    ];
    for (task, src) in cases {
        let mut k = Karel::new(task);
        for seed in 0..200 {
            k.reset_seed(seed);
            let (r, _) = run_program(src, &mut k);
            assert!(close(r, 1.0), "{} seed {seed}: reward {r}", task.name());
            // A maze whose goal is the start cell ends at once, with the initial score.
            assert!(k.status() == Some(Termination::Goal) || k.steps() == 0);
        }
    }
}

/// `cargo test --release --lib karel::tests::throughput -- --ignored --nocapture`
#[test]
#[ignore]
fn throughput() {
    let src = "while (leftIsClear()) { if (not present(marker)) { if (rightIsClear()) { if (frontIsClear()) { turnRight(); } else { move(); } } else { turnLeft(); } } pickUp(marker); if (not frontIsClear()) { turnLeft(); } move(); }";
    let prog = MiniParser::new(src).program();
    let mut k = Karel::new(Task::Harvester);
    let mut w = Task::Harvester.generate(0);
    w.max_steps = Some(1_000_000_000);
    // Direct skill loop: snake over the field, picking up, forever (harvester-style).
    let start = std::time::Instant::now();
    k.reset_state(&w);
    let mut skills = 0u64;
    let mut acc = 0.0;
    while skills < 200_000_000 {
        if k.predicate(PRESENT, &[0]) {
            acc += k.skill(PICK_UP, &[0]);
        } else {
            acc += k.skill(PUT, &[0]);
        }
        if k.predicate(FRONT_IS_CLEAR, &[]) {
            acc += k.skill(MOVE, &[]);
        } else {
            acc += k.skill(TURN_LEFT, &[]);
        }
        skills += 2;
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "direct: {:.1} M skills/s ({acc})",
        skills as f64 / secs / 1e6
    );
    // The artifact's harvester solution through the mini interpreter, many episodes.
    let start = std::time::Instant::now();
    let mut steps = 0;
    for _ in 0..200_000 {
        k.reset_state(&Task::Harvester.generate(0));
        let mut r = 0.0;
        exec(&prog, &mut k, &mut r);
        steps += k.steps();
    }
    let secs = start.elapsed().as_secs_f64();
    println!("episodes: {:.1} M steps/s", steps as f64 / secs / 1e6);
}

/// `predicate_bits` (the synthesizer's abstract state, all four predicates at once) agrees with
/// `predicate` instance by instance, in every task's worlds along a walk of every skill, also for
/// repeated instances and an id that is no predicate.
#[test]
fn predicate_bits_agree_with_each_predicate() {
    let names = ["frontIsClear", "leftIsClear", "rightIsClear", "present"];
    let mut instances: Vec<(Id, crate::ir::Args)> = names
        .iter()
        .map(|n| (pid(n), crate::ir::Args::default()))
        .collect();
    assert!(
        instances.iter().all(|(p, _)| *p != Id::MAX),
        "{instances:?}"
    );
    instances.push((instances[1].0, crate::ir::Args::default()));
    instances.push((40, crate::ir::Args::default()));
    instances.push((instances[3].0, crate::ir::Args::default()));
    let skills = [
        "move",
        "turnLeft",
        "move",
        "put",
        "turnRight",
        "pickUp",
        "move",
    ];
    let mut seen = std::collections::HashSet::new();
    for task in Task::ALL {
        for seed in 0..20 {
            let mut k = Karel::new(task);
            k.reset_seed(seed);
            for step in 0..60 {
                let expected = instances
                    .iter()
                    .enumerate()
                    .filter(|(_, (p, _))| k.predicate(*p, &[]))
                    .fold(0u64, |bits, (i, _)| bits | 1 << i);
                assert_eq!(
                    k.predicate_bits(&instances),
                    expected,
                    "{task:?} seed {seed}"
                );
                seen.insert(expected);
                if k.status().is_some() {
                    break;
                }
                let s = sid(skills[(step + seed as usize) % skills.len()]);
                k.skill(s, &[]);
            }
        }
    }
    // The walks reach many abstract states, not one.
    assert!(seen.len() > 10, "{}", seen.len());
}
