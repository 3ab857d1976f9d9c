use super::sim::{polygons_intersecting, speed_to_index, Meta, Road, Scene, Vehicle, V2};
use super::*;
use crate::domain::Domain;

fn scene(ego: (usize, f64, f64), others: &[(usize, f64, f64)]) -> Scene {
    let road = Road { lanes: 8 };
    let at = |lane: usize, x: f64| V2::new(x, road.lane_y(lane));
    let mut vehicles = vec![Vehicle::ego(&road, at(ego.0, ego.1), ego.2)];
    for &(l, x, v) in others {
        vehicles.push(Vehicle::idm(&road, at(l, x), v, sim::DELTA));
    }
    Scene::new(road, vehicles)
}

#[test]
fn speed_index_rounds_half_to_even_as_numpy() {
    assert_eq!(speed_to_index(22.5), 0);
    assert_eq!(speed_to_index(22.6), 1);
    assert_eq!(speed_to_index(27.5), 2);
    assert_eq!(speed_to_index(27.4), 1);
    assert_eq!(speed_to_index(5.0), 0);
    assert_eq!(speed_to_index(45.0), 2);
}

#[test]
fn the_ego_alone_tracks_its_target_speed_and_lane() {
    let mut s = scene((3, 100.0, 25.0), &[]);
    s.step(Meta::Faster);
    s.step(Meta::Idle);
    s.step(Meta::Idle);
    let e = s.ego();
    assert!((e.speed - 30.0).abs() < 0.1, "speed {}", e.speed);
    assert_eq!(e.lane, 3);
    s.step(Meta::LaneRight);
    assert_eq!(s.ego().target_lane, 4);
    s.step(Meta::Idle);
    s.step(Meta::Idle);
    let e = s.ego();
    assert_eq!(e.lane, 4);
    assert!((e.position.y - 16.0).abs() < 0.3, "y {}", e.position.y);
    assert!(e.heading.abs() < 0.05);
    // No lane beyond the road: the target stays.
    let mut s = scene((0, 100.0, 25.0), &[]);
    s.step(Meta::LaneLeft);
    assert_eq!(s.ego().target_lane, 0);
    let mut s = scene((7, 100.0, 25.0), &[]);
    s.step(Meta::LaneRight);
    assert_eq!(s.ego().target_lane, 7);
    // SLOWER from 25 m/s targets 20.
    let mut s = scene((2, 100.0, 25.0), &[]);
    s.step(Meta::Slower);
    s.step(Meta::Idle);
    assert!((s.ego().speed - 20.0).abs() < 0.5);
}

#[test]
fn an_idm_car_brakes_behind_a_slow_one_and_overtakes_when_it_can() {
    // Two IDM cars in lane 2, the follower faster; lane 1 and 3 free: MOBIL changes lane.
    let mut s = scene((6, 0.0, 25.0), &[(2, 100.0, 24.0), (2, 130.0, 15.0)]);
    let start_lane = s.vehicles[1].lane;
    for _ in 0..8 {
        s.step(Meta::Idle);
    }
    let follower = s.vehicles[1];
    assert!(!follower.crashed);
    assert_ne!(follower.lane, start_lane, "MOBIL should have changed lane");
    // One lane only: it must brake instead and keep a gap.
    let road = Road { lanes: 1 };
    let mut s = Scene::new(
        road,
        vec![
            Vehicle::ego(&road, V2::new(0.0, 0.0), 20.0),
            Vehicle::idm(&road, V2::new(100.0, 0.0), 24.0, sim::DELTA),
            Vehicle::idm(&road, V2::new(130.0, 0.0), 15.0, sim::DELTA),
        ],
    );
    for _ in 0..10 {
        s.step(Meta::Slower);
    }
    let gap = s.vehicles[2].position.x - s.vehicles[1].position.x;
    assert!(gap > LENGTH_GAP, "gap {gap}");
    assert!(s.vehicles[1].speed < 17.0, "speed {}", s.vehicles[1].speed);
}

const LENGTH_GAP: f64 = 5.0;

#[test]
fn rectangles_collide_by_separating_axes() {
    let road = Road { lanes: 8 };
    let a = Vehicle::ego(&road, V2::new(0.0, 0.0), 0.0);
    let mut b = Vehicle::idm(&road, V2::new(4.9, 0.0), 0.0, 4.0);
    let (i, w, t) = polygons_intersecting(&a.polygon(), &b.polygon(), V2::zeros(), V2::zeros());
    assert!(i && w);
    // The smallest separating translation pushes a back along x by the 0.1 m overlap.
    assert!((t.x + 0.1).abs() < 1e-9 && t.y.abs() < 1e-9, "{t:?}");
    b.position = V2::new(5.1, 0.0);
    let (i, w, _) = polygons_intersecting(&a.polygon(), &b.polygon(), V2::zeros(), V2::zeros());
    assert!(!i && !w);
    // Not intersecting now, but a's next displacement closes the gap: will intersect.
    let (i, w, _) =
        polygons_intersecting(&a.polygon(), &b.polygon(), V2::new(1.0, 0.0), V2::zeros());
    assert!(!i && w);
    // Side by side in neighbouring lanes (4 m apart, 2 m wide): never.
    b.position = V2::new(0.0, 4.0);
    let (i, w, _) = polygons_intersecting(&a.polygon(), &b.polygon(), V2::zeros(), V2::zeros());
    assert!(!i && !w);
}

#[test]
fn driving_into_a_standing_car_crashes_and_ends_the_run() {
    let w = World {
        task: None,
        lanes: 8,
        fuel: None,
        ego: world::Placed {
            lane: 2,
            x: 100.0,
            speed: 30.0,
            delta: None,
        },
        others: vec![world::Placed {
            lane: 2,
            x: 140.0,
            speed: 0.0,
            delta: Some(4.0),
        }],
    };
    let mut h = Highway::new(Task::Highway);
    h.reset_state(&w);
    assert!(h.predicate(1, &[]), "left is clear");
    let mut total = 0.0;
    while h.status().is_none() {
        total += h.skill(3, &[]);
    }
    assert_eq!(h.status(), Some(Termination::Failure));
    assert_eq!(total, -1.0);
    assert!(h.steps() <= 3, "crashed after {} skills", h.steps());
}

#[test]
fn time_to_collision_predicates() {
    // A car 12 m ahead at 20 m/s, the ego at 25 m/s: 12 / 5 = 2.4 s, in the first 3 bins.
    let mut h = Highway::new(Task::Highway);
    let place = |lane, x, speed| world::Placed {
        lane,
        x,
        speed,
        delta: None,
    };
    let mut w = World {
        task: None,
        lanes: 8,
        fuel: None,
        ego: place(3, 100.0, 25.0),
        others: vec![place(3, 112.0, 20.0)],
    };
    h.reset_state(&w);
    assert!(!h.predicate(0, &[]), "front");
    assert!(h.predicate(1, &[]) && h.predicate(2, &[]));
    // 40 m ahead: 8 s, and its rear 7 s: clear.
    w.others[0].x = 140.0;
    h.reset_state(&w);
    assert!(h.predicate(0, &[]));
    // With 8 bins, not clear (the rear point's 7 s falls in).
    let h8 = Highway::new(Task::Highway).with_ttc_bins(8);
    let mut h8 = h8;
    h8.reset_state(&w);
    assert!(!h8.predicate(0, &[]));
    // A faster car behind in the right lane closes in: right is not clear.
    w.others[0] = place(4, 90.0, 30.0);
    h.reset_state(&w);
    assert!(h.predicate(0, &[]) && h.predicate(1, &[]) && !h.predicate(2, &[]));
    // The leftmost lane: left is never clear; the rightmost: right never.
    w.ego = place(0, 100.0, 25.0);
    w.others.clear();
    h.reset_state(&w);
    assert!(!h.predicate(1, &[]) && h.predicate(2, &[]));
    w.ego = place(7, 100.0, 25.0);
    h.reset_state(&w);
    assert!(h.predicate(1, &[]) && !h.predicate(2, &[]));
}

#[test]
fn the_reward_pays_for_the_rightmost_lane_at_speed() {
    let place = |lane, x, speed| world::Placed {
        lane,
        x,
        speed,
        delta: None,
    };
    let mut h = Highway::new(Task::Highway);
    let w = World {
        task: None,
        lanes: 8,
        fuel: Some(5),
        ego: place(7, 100.0, 30.0),
        others: vec![],
    };
    h.reset_state(&w);
    let rewards: Vec<f64> = (0..5).map(|_| h.skill(3, &[])).collect();
    assert_eq!(rewards, vec![1.0; 5]);
    assert_eq!(h.status(), Some(Termination::Fuel));
    // Lane 6: nothing, however fast.
    h.reset_state(&World {
        ego: place(6, 100.0, 30.0),
        ..w.clone()
    });
    assert_eq!(h.skill(3, &[]), 0.0);
    // Targeting the rightmost lane counts at once (the artifact reads the target lane).
    assert_eq!(h.skill(2, &[]), 1.0);
    // 25 m/s is below 29: nothing.
    h.reset_state(&World {
        ego: place(7, 100.0, 25.0),
        ..w
    });
    assert_eq!(h.skill(1, &[]), 0.0);
}

#[test]
fn scenes_follow_create_random() {
    // Every vehicle ahead of the one before it, the gaps as create_random spaces them.
    for task in Task::ALL {
        let mut gaps = Vec::new();
        let mut lanes = [0usize; 8];
        for seed in 0..200 {
            let w = task.generate(seed);
            assert_eq!(w.others.len(), 20);
            assert!((79.6..83.8).contains(&w.ego.x), "ego at {}", w.ego.x);
            let mut prev = w.ego.x;
            for o in &w.others {
                assert!((21.0..24.0).contains(&o.speed));
                assert!(o.delta.is_some_and(|d| (3.5..4.5).contains(&d)));
                gaps.push(o.x - prev);
                prev = o.x;
                lanes[o.lane] += 1;
            }
        }
        let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
        // (1 / density) · (12 + 22.5) · e^-1 · 1.0
        let expected = (12.0 + 22.5) * (-1.0f64).exp() / task.density();
        assert!(
            (mean - expected).abs() < 0.01 * expected,
            "{task:?}: {mean} vs {expected}"
        );
        assert!(lanes.iter().all(|&n| (400..600).contains(&n)), "{lanes:?}");
    }
}

#[test]
fn world_files_round_trip_and_runs_are_deterministic() {
    for seed in [0, 7, 12345] {
        let w = Task::HighwaySparse.generate(seed);
        let text = w.to_text();
        assert_eq!(World::parse(&text).expect("parses"), w);
        let mut a = Highway::new(Task::HighwaySparse);
        let mut b = Highway::new(Task::HighwaySparse);
        a.reset_seed(seed);
        b.reset_state(&w);
        for k in 0..30u16 {
            let skill = (k * 7 + seed as u16) % 5;
            assert_eq!(a.skill(skill, &[]), b.skill(skill, &[]));
            assert_eq!(a.scene(), b.scene());
        }
    }
}

#[test]
fn bad_world_files_are_diagnostics() {
    use crate::diag::IntoDiagnostic;
    let code = |text: &str| {
        World::parse(text)
            .map(|_| "ok".to_string())
            .unwrap_or_else(|e| e.into_diagnostic().code.to_string())
    };
    assert_eq!(code("ego 1 10 25\n"), "ok");
    assert_eq!(code("egos 1 10 25\n"), "E0401");
    assert_eq!(code("ego 1 10 25\nego 1 10 25\n"), "E0402");
    assert_eq!(code("ego 1 10\n"), "E0403");
    assert_eq!(code("ego x 10 25\n"), "E0404");
    assert_eq!(code("ego 1 nan 25\n"), "E0404");
    assert_eq!(code("task highways\nego 1 10 25\n"), "E0406");
    assert_eq!(code("lanes 99\nego 1 10 25\n"), "E0411");
    assert_eq!(code("vehicle 1 10 25\n"), "E0412");
    assert_eq!(code("lanes 2\nego 2 10 25\n"), "E0413");
    assert_eq!(code("ego 1 -5 25\n"), "E0413");
    assert_eq!(code("ego 1 10 25\nvehicle 1 20 20 0.5\n"), "E0413");
    assert_eq!(code("ego 99999999999999999999 10 25\n"), "E0404");
    assert_eq!(code("ego 18446744073709551615 10 25\n"), "E0413");
    assert_eq!(code("lanes 0\nego 0 10 25\n"), "E0413");
    assert_eq!(code("ego 5 10 25\nlanes 4\n"), "E0413");
    assert_eq!(code("ego 1 inf 25\n"), "E0404");
    assert_eq!(code("fuel 1000001\nego 1 10 25\n"), "E0411");
    let crowd = "vehicle 1 10 20\n".repeat(world::MAX_VEHICLES + 1);
    assert_eq!(code(&format!("ego 1 5 25\n{crowd}")), "E0411");
}

#[test]
fn a_horizon_ends_runs_early_as_fuel_and_survives_resets() {
    let mut h = Highway::new(Task::HighwaySparse);
    h.set_horizon(Some(7));
    h.reset_seed(3);
    let mut skills = 0;
    while h.status().is_none() {
        h.skill(2, &[]);
        skills += 1;
    }
    assert_eq!((skills, h.status()), (7, Some(Termination::Fuel)));
    // Beyond the task's fuel, the fuel wins; `None` gives it back.
    for (horizon, expect) in [(Some(1000), tasks::FUEL), (None, tasks::FUEL)] {
        h.set_horizon(horizon);
        h.reset_seed(3);
        let mut skills = 0;
        while h.status().is_none() {
            h.skill(2, &[]);
            skills += 1;
        }
        assert_eq!(skills, expect);
    }
}
