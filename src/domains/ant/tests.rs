//! Unit tests of the ant domain: the map predicates on hand-computed positions, the line of sight,
//! the physics (walls stop and slide the robot), determinism, the stall guard, world files.

use super::maze::{Heading, Sensing, GOAL_REACH, GOAL_SIGHT};
use super::sim::{Robot, Scene};
use super::*;
use crate::diag::IntoDiagnostic;

fn sensing(task: Task, front: f64) -> Sensing {
    let s = task.setting();
    Sensing {
        front,
        side: s.side,
        probe: s.probe,
        goal_reach: GOAL_REACH,
        goal_sight: GOAL_SIGHT,
    }
}

#[test]
fn headings_turn_as_the_artifact() {
    // POS_X → POS_Y → NEG_X → NEG_Y for left.
    assert_eq!(Heading::PosX.left(), Heading::PosY);
    assert_eq!(Heading::NegY.left(), Heading::PosX);
    assert_eq!(Heading::PosX.right(), Heading::NegY);
    for h in Heading::ALL {
        assert_eq!(h.left().right(), h);
        assert_eq!(Heading::from_name(h.name()), Some(h));
        assert_eq!(Heading::from_name(h.artifact_name()), Some(h));
    }
    assert_eq!(Heading::from_name("north"), Some(Heading::PosY));
    assert_eq!(Heading::from_name("up"), None);
}

#[test]
fn front_reads_the_corridor_map_with_both_thresholds() {
    let m = Task::AntU.maze();
    // The left corridor's area reads its bottom at -9: 1.4 m ahead at y = -7.6.
    let search = sensing(Task::AntU, FRONT_SEARCH);
    let eval = sensing(Task::AntU, FRONT_EVAL);
    assert!(!m.percept(-2.25, -7.6, Heading::NegY, &search).front);
    assert!(m.percept(-2.25, -7.6, Heading::NegY, &eval).front);
    assert!(m.percept(-2.25, 7.5, Heading::NegY, &eval).front);
    // The map, not a ray: the left corridor's right bound is 0.75, past the middle wall
    // (x ∈ [-0.75, 0.75]); at x = -2.25 that reads 3.0 to +x.
    assert_eq!(m.reading(-2.25, 0.0).map(|r| r[0]), Some(3.0));
    assert!(m.percept(-2.25, 0.0, Heading::PosX, &eval).front);
    // At the top, 1.0 m below y = 9.
    assert!(!m.percept(-2.25, 8.0, Heading::PosY, &eval).front);
}

#[test]
fn side_probes_follow_the_artifact_rule() {
    let m = Task::AntU.maze();
    let s = sensing(Task::AntU, FRONT_EVAL);
    // Heading -y in the left corridor: left is +x. The probes at x = -1.25 read 0.75 + 1.25 = 2.0
    // to +x, under the threshold 3: not clear. Right (-x) reads 0.5: not clear.
    let p = m.percept(-2.25, 0.0, Heading::NegY, &s);
    assert!(!p.left && !p.right);
    // Near the bottom the rear probe (-1.25, -6.5) is in the bottom corridor, reading 3.75 + 1.25
    // = 5.0 to +x: clear.
    let p = m.percept(-2.25, -7.5, Heading::NegY, &s);
    assert!(p.left);
    assert!(!p.right);
    // Rear probe off the map (beyond the top wall): then front and centre decide, and the front
    // probe must be on the map too. Heading +y at y = 8.5: rear (x, 7.5), on the map.
    let s2 = Sensing { side: 1.0, ..s };
    let p = m.percept(-2.25, 8.5, Heading::PosY, &s2);
    // Left of +y is -x: probes at x = -3.25 read 0.5 to -x: not clear; right (+x) at -1.25
    // reads 2.0 > 1: clear.
    assert!(!p.left && p.right);
    // Off the map (a point in a wall), every predicate is false.
    assert_eq!(m.percept(0.0, 0.0, Heading::PosX, &s), Percept::default());
}

#[test]
fn a_reading_of_zero_counts_as_none() {
    // The artifact tests readings for truth: a probe exactly on its corridor's bound reads 0,
    // which counts as off the map. A side threshold of 0 then still fails there.
    let m = Task::AntU.maze();
    let s = Sensing {
        side: 0.0,
        probe: (1.5, 1.0),
        ..sensing(Task::AntU, FRONT_EVAL)
    };
    // Heading +y at x = -2.25: left (-x) probes at x = -3.75 read exactly 0.
    let p = m.percept(-2.25, 0.0, Heading::PosY, &s);
    assert!(!p.left);
    // Right (+x) probes at -0.75 read 1.5 > 0.
    assert!(p.right);
}

#[test]
fn the_goal_is_seen_past_no_wall_within_four_metres() {
    let m = Task::AntU.maze();
    let s = sensing(Task::AntU, FRONT_EVAL);
    let goal = (2.25, 7.5);
    // Across the middle wall: 4.5 m, and blocked.
    assert!(!m.goal_present((-2.25, 7.5), goal, &s));
    assert!(!m.visible((-2.25, 7.5), goal));
    // Straight below it in the right corridor: in sight at 3.5 m, not at 4.5 m.
    assert!(m.goal_present((2.25, 4.0), goal, &s));
    assert!(!m.goal_present((2.25, 3.0), goal, &s));
    // Within 0.5 m counts without sight.
    assert!(m.goal_present((2.0, 7.3), goal, &s));
    // The walls are inflated by the robot's radius: a segment ending 0.45 m short of the middle
    // wall (x = -0.75) is blocked, one ending 0.85 m short is not.
    assert!(!m.visible((-2.25, 7.5), (-1.2, 7.5)));
    assert!(m.visible((-2.25, 7.5), (-1.6, 7.5)));
    // As the artifact: only edges count, so a segment wholly inside an inflated wall is "visible".
    assert!(m.visible((-1.0, 9.5), (1.0, 9.5)));
}

#[test]
fn walls_stop_and_slide_the_robot() {
    let scene = Scene::new(&Task::AntU.maze().walls);
    // Straight into the bottom wall (y = -9): the centre stops 0.75 above it.
    let mut p = (-2.25, -7.0);
    for _ in 0..50 {
        p = scene.sweep(p, (0.0, -0.1));
    }
    assert!(p.1 >= -9.0 + 0.75 - 1e-3, "penetrated: {p:?}");
    assert!(p.1 <= -9.0 + 0.75 + 0.02, "stopped early: {p:?}");
    // Diagonally into the left wall (x = -3.75): it slides down at full vertical speed.
    let mut q = (-2.9, 0.0);
    for _ in 0..20 {
        q = scene.sweep(q, (-0.1, -0.1));
    }
    assert!(q.0 >= -3.75 + 0.75 - 1e-3, "penetrated: {q:?}");
    assert!((q.1 + 2.0).abs() < 0.05, "did not slide: {q:?}");
    // Into a corner: it stays there.
    let mut c = (-2.5, -7.5);
    for _ in 0..50 {
        c = scene.sweep(c, (-0.1, -0.1));
    }
    assert!(
        c.0 >= -3.0 - 1e-3 && c.1 >= -8.25 - 1e-3,
        "left the corner: {c:?}"
    );
}

#[test]
fn a_noiseless_robot_moves_a_nominal_step_along_its_heading() {
    let scene = Scene::new(&Task::AntU.maze().walls);
    let mut r = Robot::new(-2.25, 5.0, 3, 0.0);
    for _ in 0..10 {
        let d = r.step(Heading::NegY, &scene);
        assert!((d - sim::SPEED).abs() < 1e-4);
    }
    assert!((r.x + 2.25).abs() < 1e-5 && (r.y - 4.0).abs() < 1e-4);
}

#[test]
fn noise_varies_speed_and_drifts_sideways() {
    let scene = Scene::new(&Task::AntU.maze().walls);
    let mut sideways = 0.0f64;
    let mut steps = Vec::new();
    for seed in 0..20 {
        let mut r = Robot::new(-2.25, 7.0, seed, 1.0);
        for _ in 0..30 {
            steps.push(r.step(Heading::NegY, &scene));
        }
        sideways = sideways.max((r.x + 2.25).abs());
    }
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    let sd = (steps.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / steps.len() as f64).sqrt();
    assert!((mean - sim::SPEED).abs() < 0.01, "mean step {mean}");
    assert!(sd > 0.005, "no speed variation: {sd}");
    assert!(sideways > 0.05, "no drift: {sideways}");
}

/// Runs `source` on `ant`, returning the outcome.
fn run(source: &str, ant: &mut Ant) -> crate::eval::Outcome {
    let mut s = crate::session::Session::with_env("ant");
    let id = s.add_source("<test>", format!("import ant;\n{source}"));
    let c = s.compile(id);
    let p = c.program.unwrap_or_else(|| panic!("{:?}", c.diagnostics));
    crate::eval::run(&p, ant, crate::eval::Limits::default())
}

const ARTIFACT_U: &str =
    "while (not present(goal)) { if (not frontIsClear()) { turnLeft(); } move(); }";

#[test]
fn runs_are_a_function_of_the_seed() {
    let trace = |seed: u64| {
        let mut a = Ant::new(Task::AntU);
        a.reset_seed(seed);
        let o = run(ARTIFACT_U, &mut a);
        (o.steps, a.position())
    };
    assert_eq!(trace(5), trace(5));
    assert_ne!(trace(5).1, trace(6).1);
}

#[test]
fn a_copy_mid_run_goes_on_exactly_as_the_original() {
    let mut a = Ant::new(Task::AntS);
    a.reset_seed(11);
    for _ in 0..100 {
        a.skill(MOVE, &[]);
    }
    let mut b = a.clone();
    for _ in 0..100 {
        a.skill(MOVE, &[]);
        b.skill(MOVE, &[]);
    }
    assert_eq!(a.position(), b.position());
}

#[test]
fn the_artifacts_u_program_reaches_the_u_goal_and_not_the_s_goal() {
    let mut a = Ant::new(Task::AntU);
    let mut ok = 0;
    for seed in 0..20 {
        a.reset_seed(seed);
        let o = run(ARTIFACT_U, &mut a);
        if o.terminated_by == Termination::Goal {
            ok += 1;
            assert_eq!(o.reward, 1.0);
            assert!(o.steps > 250 && o.steps < 800, "{} moves", o.steps);
        }
    }
    assert!(ok >= 19, "{ok}/20");
    let mut s = Ant::new(Task::AntS);
    s.reset_seed(0);
    let o = run(ARTIFACT_U, &mut s);
    assert_eq!(o.terminated_by, Termination::Fuel);
    assert_eq!(o.reward, 0.0);
}

#[test]
fn turning_costs_no_fuel_and_turning_forever_stops_as_limit() {
    let mut a = Ant::new(Task::AntU);
    let o = run("turnLeft(); turnRight(); turnLeft();", &mut a);
    assert_eq!(o.steps, 0);
    assert_eq!(a.heading(), Heading::PosX);
    let o = run("while (not present(goal)) { turnLeft(); }", &mut a);
    assert_eq!(o.terminated_by, Termination::Limit);
    assert_eq!(o.steps, 0);
    a.reset_seed(0);
    let o = run("while (true) { }", &mut a);
    assert_eq!(o.terminated_by, Termination::Limit);
    a.reset_seed(0);
    // A loop of turns and moves runs out of fuel instead: 800 moves.
    let o = run(
        "while (not present(goal)) { turnLeft(); turnLeft(); move(); }",
        &mut a,
    );
    assert_eq!(o.terminated_by, Termination::Fuel);
    assert_eq!(o.steps, tasks::FUEL);
}

#[test]
fn present_goal_is_false_before_the_first_move() {
    let text = "wall 0 -3 5 1\nstart 0 0\ngoal 0.2 0\nheading +x\nnoise 0\n";
    let w = World::parse(text).unwrap();
    let mut a = Ant::new(Task::AntU);
    a.reset_state(&w);
    assert!(!a.predicate(PRESENT, &[0]));
    assert_eq!(a.skill(MOVE, &[]), 1.0);
    assert_eq!(a.status(), Some(Termination::Goal));
}

#[test]
fn a_world_may_set_the_front_threshold() {
    let mut w = Task::AntU.generate(0);
    w.start = (-2.25, -7.6);
    let mut a = Ant::new(Task::AntU);
    a.reset_state(&w);
    assert!(
        a.predicate(FRONT_IS_CLEAR, &[]),
        "1.4 m ahead, threshold 1.2"
    );
    w.front = Some(1.5);
    a.reset_state(&w);
    assert!(!a.predicate(FRONT_IS_CLEAR, &[]));
    assert_eq!(World::parse(&w.to_text()).unwrap(), w);
    // The search's states keep 1.5 when the world sets none.
    let mut s = synth::start(Task::AntU, 0);
    w.front = None;
    s.reset_state(&w);
    assert!(!s.predicate(FRONT_IS_CLEAR, &[]));
}

#[test]
fn worlds_round_trip() {
    for t in Task::ALL {
        for seed in [0, 7, 123] {
            let w = t.generate(seed);
            let back = World::parse(&w.to_text()).unwrap();
            assert_eq!(back, w, "{}", t.name());
        }
    }
}

#[test]
fn seeded_starts_and_goals_lie_in_the_artifacts_regions() {
    for t in Task::ALL {
        let s = t.setting();
        for seed in 0..200 {
            let w = t.generate(seed);
            let inside = |p: (f64, f64), r: [f64; 4]| {
                p.0 >= r[0] && p.0 <= r[2] && p.1 >= r[1] && p.1 <= r[3]
            };
            assert!(inside(w.start, s.start) && inside(w.goal, s.goal));
            assert!(world::misplaced(&w.maze, w.start).is_none());
        }
    }
}

#[test]
fn the_maps_cover_the_free_space() {
    // Every point where the disk fits has a reading (the artifact asserts it).
    for t in Task::ALL {
        let m = t.maze();
        let b = m.bounds();
        let mut y = b.y0;
        while y <= b.y1 {
            let mut x = b.x0;
            while x <= b.x1 {
                if world::misplaced(
                    &Maze {
                        areas: vec![],
                        ..m.clone()
                    },
                    (x, y),
                )
                .is_none()
                {
                    assert!(m.reading(x, y).is_some(), "{} ({x}, {y})", t.name());
                }
                x += 0.1;
            }
            y += 0.1;
        }
    }
}

fn code(text: &str) -> String {
    World::parse(text)
        .unwrap_err()
        .into_diagnostic()
        .code
        .to_string()
}

#[test]
fn world_errors_are_diagnostics() {
    let ok = "wall 0 -3 5 1\nstart 0 0\ngoal 2 0\n";
    assert!(World::parse(ok).is_ok());
    assert_eq!(code("fly 1\nstart 0 0\ngoal 2 0\n"), "E0401");
    assert_eq!(code("start 0 0\nstart 1 1\ngoal 2 0\n"), "E0402");
    assert_eq!(code("start 0\ngoal 2 0\n"), "E0403");
    assert_eq!(code("start 0 x\ngoal 2 0\n"), "E0404");
    assert_eq!(code("start 0 NaN\ngoal 2 0\n"), "E0404");
    assert_eq!(code("start 0 0\ngoal 2 0\nheading up\n"), "E0405");
    assert_eq!(code("task antV\nstart 0 0\ngoal 2 0\n"), "E0406");
    assert_eq!(code("start 0 1e9\ngoal 2 0\n"), "E0411");
    assert_eq!(code("start 0 0\ngoal 2 0\nfuel 99999999\n"), "E0411");
    assert_eq!(code("goal 2 0\n"), "E0412");
    assert_eq!(code("start 2 0\n"), "E0412");
    // The disk overlaps the wall 0.5 m below.
    assert_eq!(code("wall 0 -1 5 0.5\nstart 0 0\ngoal 2 0\n"), "E0413");
    assert_eq!(code("wall 0 -3 0 1\nstart 0 0\ngoal 2 0\n"), "E0413");
    // An area map that does not contain the start.
    assert_eq!(code("area 5 5 6 6 6 5 5 6\nstart 0 0\ngoal 2 0\n"), "E0413");
    assert_eq!(code("start 0 0\ngoal 2 0\nside -1\n"), "E0413");
    assert_eq!(code("start 0 0\ngoal 2 0\nfront -1\n"), "E0413");
    assert_eq!(code("start 0 0\ngoal 2 0\nfront 1\nfront 2\n"), "E0402");
    let d = World::parse("task antu\nstart 0 0\ngoal 2 0\n")
        .unwrap_err()
        .into_diagnostic();
    assert!(
        d.hint.as_deref().is_some_and(|h| h.contains("antU")),
        "{d:?}"
    );
}

#[test]
fn a_world_without_a_map_reads_real_ranges() {
    let w = World::parse("wall 0 -3 5 1\nwall 4 0 1 5\nstart 0 0\ngoal 2 0\n").unwrap();
    let r = w.maze.reading(0.0, 0.0).unwrap();
    // 3 m to the box at x ≥ 3, 2 m down to y = -2, nothing up or left.
    assert_eq!(r[0], 3.0);
    assert_eq!(r[3], 2.0);
    assert!(r[1].is_infinite() && r[2].is_infinite());
}

#[test]
fn task_mismatch_is_reported() {
    let w = Task::AntS.generate(0);
    let (w, spans) = World::parse_spanned(&w.to_text(), Default::default()).unwrap();
    assert_eq!(resolve_task(&w, &spans, None), Ok(Task::AntS));
    let e = resolve_task(&w, &spans, Some(Task::AntU)).unwrap_err();
    assert_eq!(e.into_diagnostic().code, "E0417");
}

#[test]
fn pictures_show_the_maze_and_the_run() {
    let mut a = Ant::new(Task::AntU);
    a.set_recording(true);
    a.reset_seed(1);
    run(ARTIFACT_U, &mut a);
    let f = a.frames();
    assert!(f.len() > 250);
    let text = render::ascii(&a, f);
    assert!(text.contains('#') && text.contains('*') && text.contains('G'));
    assert!(text.contains("goal true"), "{text}");
    // Drawn incrementally, the pictures are those drawn from scratch.
    let at = [0, f.len() / 2, f.len() - 1];
    let pictures = render::ascii_at(&a, f, &at);
    assert_eq!(pictures.len(), 3);
    for (k, p) in at.iter().zip(&pictures) {
        assert_eq!(*p, render::ascii(&a, &f[..=*k]));
    }
    // The U maze: 23 columns of half a metre, 22 rows of a metre, and the walls' cells.
    let rows: Vec<&str> = text.lines().take(22).collect();
    assert!(rows.iter().all(|r| r.chars().count() == 23), "{text}");
    assert!(
        rows[0].chars().all(|c| c == '#'),
        "the top wall: {}",
        rows[0]
    );
    let svg = render::svg(&a, f, true);
    assert!(svg.contains("<polyline") && svg.contains("animateTransform"));
    let still = render::svg(&a, f, false);
    assert!(!still.contains("animateTransform") && still.contains("#2ca02c"));
}

/// Each direction gait walks its way on a flat floor, with a bounded drift and upright.
#[test]
fn the_quadruped_walks_the_four_directions() {
    use super::quadruped::{Gait, Quadruped};
    for h in Heading::ALL {
        let mut q = Quadruped::new(0.0, 0.0, &[], 3, 1.0, Gait::DEFAULT);
        let (x0, y0) = q.position();
        for _ in 0..120 {
            q.step(h);
            assert!(q.up_z() > 0.9, "{h:?}: up·z {}", q.up_z());
        }
        let (hx, hy) = h.unit();
        let (dx, dy) = (q.position().0 - x0, q.position().1 - y0);
        let along = hx * dx + hy * dy;
        let side = (-hy * dx + hx * dy).abs();
        // 0.11–0.19 m per move (`bench/ant.md`).
        assert!(along > 10.0, "{h:?}: {along} m along");
        assert!(side < 0.6, "{h:?}: {side} m sideways");
        assert!(!q.flipped());
        assert_eq!(q.physics_steps(), 120 * 5 * 3);
    }
}

/// The gaits' speed: over 200 moves from a standstill every direction advances more than 0.09 m
/// per move (0.11–0.19 measured, `bench/ant.md`). A move is the artifact's 0.15 s (five physics
/// steps of 0.03 s): with the 0.05 s move this body had before (five steps of 0.01 s) the same
/// gait walks about a third as far and fails this, as does the 1.75 Hz trot (0.023 m per 0.05 s).
#[test]
fn the_quadruped_gaits_walk_fast() {
    use super::quadruped::{Gait, Quadruped};
    for h in Heading::ALL {
        let mut q = Quadruped::new(0.0, 0.0, &[], 5, 1.0, Gait::DEFAULT);
        let (x0, y0) = q.position();
        for _ in 0..200 {
            q.step(h);
        }
        let (hx, hy) = h.unit();
        let (dx, dy) = (q.position().0 - x0, q.position().1 - y0);
        let per_move = (hx * dx + hy * dy) / 200.0;
        eprintln!("{h:?}: {per_move:.4} m per move");
        assert!(per_move > 0.09, "{h:?}: {per_move} m per move");
        assert!((-hy * dx + hx * dy).abs() < 1.0, "{h:?}: drift");
        assert!(!q.flipped());
    }
}

/// Seed 2's robot with gait `g`, turning as a maze program does (left or right every 30 moves)
/// for 240 moves: its mean advance per move along the heading of the moment; it must stay
/// upright (up·z above 0.5) on every move.
fn turning_advance(g: super::quadruped::Gait) -> f64 {
    let mut q = super::quadruped::Quadruped::new(0.0, 0.0, &[], 2, 1.0, g);
    let mut h = Heading::ALL[0];
    let mut advance = 0.0;
    for m in 0..240 {
        if m > 0 && m % 30 == 0 {
            h = if (m / 30) % 3 == 0 {
                h.right()
            } else {
                h.left()
            };
        }
        let (x0, y0) = q.position();
        q.step(h);
        let (hx, hy) = h.unit();
        advance += hx * (q.position().0 - x0) + hy * (q.position().1 - y0);
        assert!(q.up_z() > 0.5, "move {m}: up·z {}", q.up_z());
    }
    advance / 240.0
}

/// Turning as a maze program does (left or right every 30 moves), the robot stays upright and
/// keeps advancing along the heading of the moment by more than 0.1 m per move (about 0.15
/// measured, `bench/ant.md`).
#[test]
fn the_quadruped_turns_without_flipping() {
    let per_move = turning_advance(super::quadruped::Gait::DEFAULT);
    eprintln!("{per_move:.4} m per move along the heading");
    assert!(per_move > 0.1, "{per_move} m per move along the heading");
}

/// A quadruped episode is a function of its seed, and a copy taken mid-episode goes on exactly
/// as the original; the predicates read the torso's position.
#[test]
fn quadruped_episodes_are_deterministic_and_copy_exactly() {
    let mut a = Ant::new(Task::AntU).with_body(BodyKind::Quadruped);
    a.reset_seed(5);
    assert_eq!(a.body_kind(), BodyKind::Quadruped);
    let mut b = a.clone();
    for _ in 0..30 {
        a.skill(MOVE, &[]);
        b.skill(MOVE, &[]);
    }
    assert_eq!(a.position(), b.position());
    let mut c = a.clone();
    for k in 0..30 {
        let s = if k == 10 { TURN_LEFT } else { MOVE };
        a.skill(s, &[]);
        c.skill(s, &[]);
        assert_eq!(a.position(), c.position(), "move {k}");
    }
    let (x, y) = a.position();
    assert_eq!(
        a.percept(),
        a.maze().percept(x, y, a.heading(), a.sensing()),
        "the map is read at the torso"
    );
    // Another seed: another start.
    let mut d = Ant::new(Task::AntU).with_body(BodyKind::Quadruped);
    d.reset_seed(6);
    assert_ne!(
        d.position(),
        Ant::new(Task::AntU)
            .with_body(BodyKind::Quadruped)
            .position()
    );
    // A reset keeps the body; the planar robot is the default.
    d.reset_seed(7);
    assert_eq!(d.body_kind(), BodyKind::Quadruped);
    assert_eq!(Ant::new(Task::AntU).body_kind(), BodyKind::Planar);
}

/// A world's `body` line picks the robot; a bad one is a diagnostic.
#[test]
fn a_world_names_its_body() {
    let mut w = Task::AntS.generate(2);
    w.body = Some(BodyKind::Quadruped);
    let text = w.to_text();
    assert!(text.contains("\nbody quadruped\n"), "{text}");
    let back = World::parse(&text).expect("parses");
    assert_eq!(back, w);
    let mut a = Ant::new(Task::AntS);
    a.reset_state(&back);
    assert_eq!(a.body_kind(), BodyKind::Quadruped);
    // The command line's body wins over the world's.
    let mut p = Ant::new(Task::AntS).with_body(BodyKind::Planar);
    p.reset_state(&back);
    assert_eq!(p.body_kind(), BodyKind::Planar);
    let bad = text.replace("body quadruped", "body quadrupod");
    let d = World::parse(&bad).expect_err("bad body").into_diagnostic();
    assert_eq!(d.code, "E0420");
    assert!(
        d.hint.as_deref().unwrap_or("").contains("quadruped"),
        "{d:?}"
    );
}

/// A robot that falls over ends its run as a failure.
#[test]
fn a_flipped_quadruped_fails() {
    let mut a = Ant::new(Task::AntU).with_body(BodyKind::Quadruped);
    a.reset_seed(1);
    assert_eq!(a.status(), None);
    if let Body::Quadruped(q) = &mut a.body {
        q.knock_over();
    }
    a.skill(MOVE, &[]);
    assert_eq!(a.status(), Some(Termination::Failure));
    // A fuel override bounds the episode.
    let mut f = Ant::new(Task::AntU);
    f.set_fuel(3);
    for _ in 0..3 {
        f.skill(MOVE, &[]);
    }
    assert_eq!(f.status(), Some(Termination::Fuel));
}

/// The quadruped's recorded frames carry its legs, and its pictures add the 3-D view: the legs
/// stand below the torso with the feet near the floor, and the animated view moves them with the
/// trajectory. The planar robot's pictures have no such view.
#[test]
fn quadruped_pictures_show_the_legs() {
    let mut a = Ant::new(Task::AntU).with_body(BodyKind::Quadruped);
    a.set_recording(true);
    a.reset_seed(2);
    for _ in 0..40 {
        a.skill(MOVE, &[]);
    }
    let f = a.frames();
    assert_eq!(f.len(), 41);
    let pose = f
        .last()
        .and_then(|f| f.posture)
        .expect("a quadruped frame has its pose");
    for leg in pose.legs {
        let [hip, knee, foot] = leg;
        assert!(foot[2] < knee[2] && foot[2] < hip[2], "{leg:?}");
        assert!(foot[2] < 0.25, "the foot near the floor: {leg:?}");
    }
    assert!(pose.z > 0.3, "the torso stands: {}", pose.z);
    // The legs move between frames.
    assert_ne!(f[10].posture, f[11].posture);
    let still = render::svg(&a, f, false);
    assert!(still.contains("quadruped from -y"), "{still}");
    // Four legs and their four shadows.
    assert_eq!(still.matches("<polyline points").count(), 1 + 8);
    let moving = render::svg(&a, f, true);
    assert_eq!(moving.matches(r#"attributeName="points""#).count(), 8);
    assert!(moving.contains(r#"attributeName="cy""#));
    let mut p = Ant::new(Task::AntU);
    p.set_recording(true);
    p.reset_seed(2);
    p.skill(MOVE, &[]);
    assert!(p.frames().iter().all(|f| f.posture.is_none()));
    assert!(!render::svg(&p, p.frames(), true).contains("quadruped from -y"));
}
