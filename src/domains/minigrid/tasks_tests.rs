use super::*;
use crate::span::FileId;

const SEEDS: std::ops::Range<u64> = 0..300;

fn count(w: &World, kind: Kind) -> usize {
    w.find(kind).len()
}

/// The cells the agent can walk to, opening every door (locked ones too): the layout is solvable
/// when the goal (or ball) is among them.
fn walkable_from_agent(w: &World) -> Vec<(usize, usize)> {
    let mut open = w.clone();
    for (r, c) in w.cells() {
        if matches!(w.get(r, c).kind, Kind::ClosedDoor | Kind::LockedDoor) {
            open.set(r, c, Cell::new(Kind::OpenDoor, w.get(r, c).colour));
        }
    }
    let mut seen = vec![(open.agent().0, open.agent().1)];
    let mut i = 0;
    while let Some(&(r, c)) = seen.get(i) {
        i += 1;
        for (dr, dc) in [(-1isize, 0isize), (1, 0), (0, -1), (0, 1)] {
            let (rr, cc) = (r.wrapping_add_signed(dr), c.wrapping_add_signed(dc));
            let k = open.get(rr, cc).kind;
            if matches!(k, Kind::Empty | Kind::Goal | Kind::OpenDoor) && !seen.contains(&(rr, cc)) {
                seen.push((rr, cc));
            }
        }
    }
    seen
}

fn valid(w: &World) {
    assert!(
        w.validate(&WorldSpans::none(FileId(0))).is_ok(),
        "{}",
        w.to_text()
    );
}

#[test]
fn generators_are_deterministic_and_vary() {
    for t in Task::ALL {
        assert_eq!(t.generate(7), t.generate(7), "{t:?}");
        let distinct: std::collections::HashSet<String> =
            (0..20).map(|s| t.generate(s).to_text()).collect();
        assert!(
            distinct.len() > 10,
            "{t:?} draws only {} layouts",
            distinct.len()
        );
        assert_eq!(t.generate(3).task, Some(t));
        assert_eq!(Task::from_name(t.name()), Some(t));
        assert_eq!(Task::from_name(t.gym_id()), Some(t));
    }
}

#[test]
fn crossings() {
    for (t, obstacle) in [
        (Task::RandomCrossing, Kind::Wall),
        (Task::LavaCrossing, Kind::Lava),
    ] {
        for seed in SEEDS {
            let w = t.generate(seed);
            valid(&w);
            assert_eq!((w.rows(), w.cols()), (11, 11));
            assert_eq!(w.agent(), (1, 1, Dir::East));
            assert_eq!(count(&w, Kind::Goal), 1);
            assert_ne!(w.get(1, 1).kind, Kind::Goal, "not on the agent");
            if obstacle == Kind::Lava {
                assert!(count(&w, Kind::Lava) > 0);
                assert!(w.cells().all(|(r, c)| {
                    let border = r == 0 || c == 0 || r == 10 || c == 10;
                    border || w.get(r, c).kind != Kind::Wall
                }));
            }
            // Five rivers of 9 cells, with exactly five openings in all.
            let inner_obstacles = w
                .cells()
                .filter(|&(r, c)| r > 0 && c > 0 && r < 10 && c < 10)
                .filter(|&(r, c)| w.get(r, c).kind == obstacle)
                .count();
            assert!(
                (30..=45).contains(&inner_obstacles),
                "seed {seed}: {inner_obstacles}"
            );
            let goal = w.find(Kind::Goal)[0];
            assert!(walkable_from_agent(&w).contains(&goal), "seed {seed}");
        }
    }
}

#[test]
fn multi_rooms() {
    for (t, doors) in [(Task::MultiRoomNoDoor, false), (Task::MultiRoom, true)] {
        for seed in SEEDS {
            let w = t.generate(seed);
            valid(&w);
            assert_eq!((w.rows(), w.cols()), (25, 25));
            assert_eq!(count(&w, Kind::Goal), 1);
            let n_doors = count(&w, Kind::ClosedDoor);
            assert_eq!(
                n_doors,
                if doors { 5 } else { 0 },
                "seed {seed}: six rooms, five doors"
            );
            assert_eq!(count(&w, Kind::LockedDoor), 0);
            let goal = w.find(Kind::Goal)[0];
            assert!(walkable_from_agent(&w).contains(&goal), "seed {seed}");
            // The agent starts in the first room: the goal is not reachable without doors.
            if doors {
                let mut shut = w.clone();
                for (r, c) in w.find(Kind::ClosedDoor) {
                    shut.set(r, c, Cell::WALL);
                }
                assert!(!walkable_from_agent(&shut).contains(&goal), "seed {seed}");
            }
        }
    }
}

#[test]
fn locked_rooms() {
    for seed in SEEDS {
        let w = Task::LockedRoom.generate(seed);
        valid(&w);
        assert_eq!(count(&w, Kind::Goal), 1);
        assert_eq!(count(&w, Kind::LockedDoor), 1);
        assert_eq!(count(&w, Kind::ClosedDoor), 5);
        let colours: std::collections::HashSet<Colour> = w
            .cells()
            .map(|(r, c)| w.get(r, c))
            .filter(|c| matches!(c.kind, Kind::ClosedDoor | Kind::LockedDoor))
            .map(|c| c.colour)
            .collect();
        assert_eq!(colours.len(), 6, "six door colours");
        let locked = w.find(Kind::LockedDoor)[0];
        let key = w.find(Kind::Key);
        assert_eq!(key.len(), 1);
        assert_eq!(
            w.get(key[0].0, key[0].1).colour,
            w.get(locked.0, locked.1).colour
        );
        // The agent is in the hallway; the key is reachable without the locked door, the goal not.
        let (_, ac, _) = w.agent();
        assert!((8..=10).contains(&ac), "seed {seed}");
        let mut shut = w.clone();
        shut.set(locked.0, locked.1, Cell::WALL);
        let reach = walkable_from_agent(&shut);
        let beside_key = [(0isize, 1isize), (0, -1), (1, 0), (-1, 0)]
            .iter()
            .any(|&(dr, dc)| {
                reach.contains(&(
                    key[0].0.wrapping_add_signed(dr),
                    key[0].1.wrapping_add_signed(dc),
                ))
            });
        assert!(beside_key, "seed {seed}: the key is in an unlocked room");
        assert!(!reach.contains(&w.find(Kind::Goal)[0]), "seed {seed}");
    }
}

#[test]
fn door_keys() {
    for seed in SEEDS {
        let w = Task::DoorKey8x8.generate(seed);
        valid(&w);
        assert_eq!(w.get(6, 6).kind, Kind::Goal);
        let door = w.find(Kind::LockedDoor);
        assert_eq!(door.len(), 1);
        let (dr, dc) = door[0];
        assert!(
            (2..=5).contains(&dc) && (1..=5).contains(&dr),
            "seed {seed}"
        );
        assert_eq!(w.get(dr, dc).colour, Colour::Yellow);
        let key = w.find(Kind::Key);
        assert_eq!(key.len(), 1);
        assert!(key[0].1 < dc, "seed {seed}: the key is left of the wall");
        assert!(w.agent().1 < dc, "seed {seed}: so is the agent");
        assert_ne!((w.agent().0, w.agent().1), key[0]);
    }
}

#[test]
fn two_rooms() {
    for t in [Task::PutNearTwoRoom, Task::UnlockPickup] {
        for seed in SEEDS {
            let w = t.generate(seed);
            valid(&w);
            assert_eq!((w.rows(), w.cols()), (6, 11));
            let door = w.find(Kind::LockedDoor);
            assert_eq!(door.len(), 1);
            assert_eq!(door[0].1, 5, "in the shared wall");
            let (ball, key) = (w.find(Kind::Ball), w.find(Kind::Key));
            assert_eq!((ball.len(), key.len()), (1, 1));
            assert!(
                ball[0].1 > 5 && key[0].1 < 5 && w.agent().1 < 5,
                "seed {seed}"
            );
            assert_eq!(
                w.get(key[0].0, key[0].1).colour,
                w.get(door[0].0, door[0].1).colour
            );
            let (r, c, d) = w.agent();
            let (fr, fc) = d.delta();
            let front = w
                .get(r.wrapping_add_signed(fr), c.wrapping_add_signed(fc))
                .kind;
            assert!(
                matches!(front, Kind::Empty | Kind::Wall),
                "seed {seed}: faces {front:?}"
            );
            let mut m = MiniGrid::new(t);
            m.reset_state(&w);
            if t == Task::PutNearTwoRoom {
                assert!(!m.targets().is_empty(), "seed {seed}");
                // A key drawn onto the one target behind the door already pays (the artifact's
                // rule reads only the target cells); otherwise nothing pays at the start.
                let on_target = m.targets().contains(&key[0]);
                assert_eq!(m.score(), f64::from(u8::from(on_target)), "seed {seed}");
                if on_target {
                    assert_eq!(m.targets().len(), 1);
                }
            } else {
                assert_eq!(m.score(), 0.0);
            }
        }
    }
}

#[test]
fn every_generated_world_round_trips_through_its_file() {
    for t in Task::ALL {
        for seed in 0..20 {
            let w = t.generate(seed);
            let text = w.to_text();
            let back =
                World::parse(&text, FileId(0)).unwrap_or_else(|e| panic!("{t:?} {seed}: {e:?}"));
            assert_eq!(back, w);
            let spans = WorldSpans::none(FileId(0));
            assert!(t.check_world(&w, &spans).is_ok(), "{t:?}");
        }
    }
}

#[test]
fn fuel_and_rewards_per_task() {
    let fuel: Vec<u64> = Task::ALL.iter().map(|t| t.max_steps()).collect();
    assert_eq!(fuel, [150, 150, 300, 300, 800, 120, 150, 150]);
    assert_eq!(Task::PutNearTwoRoom.reward(), Reward::KeyNearBall);
    assert_eq!(Task::UnlockPickup.reward(), Reward::CarryBall);
    assert_eq!(Task::LockedRoom.reward(), Reward::Goal);
    let spans = WorldSpans::none(FileId(0));
    let no_goal = World::new(5, 5);
    assert_eq!(
        Task::MultiRoom
            .check_world(&no_goal, &spans)
            .map_err(|e| e.code()),
        Err("E0416")
    );
    assert!(Task::UnlockPickup.check_world(&no_goal, &spans).is_err());
}
