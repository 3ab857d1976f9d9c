//! What happens to the block after a slip, counted as `bench/fetch/reference.py` counts it in
//! MuJoCo: a slip's outcome is `lost` (the block left the gripper, `inGripper` false) or
//! `regrasped` (`grasped` again first), with the skills it took; split by whether the goal is on
//! the table or in the air. Also the drops (the block left the gripper away from the goal) with
//! and without a slip since the last grasp.
//!
//! `cargo run --release --example fetch_slips -- [seeds] [program]` (default 300 seeds and the
//! artifact's `programs/fetch/artifact/pickAndPlace.regus`), on the task `pickAndPlace`
//! (`pickAndPlaceNoSlip` with `NOSLIP=1`); `TRACE=<seed>` prints that episode skill by skill.

use nalgebra::{Quaternion, UnitQuaternion};
use regusc::domains::fetch::sim::V3;
use regusc::domains::fetch::{Fetch, Task};
use regusc::session::Session;
use std::collections::BTreeMap;

/// The goal's table height (`height_offset`): a goal above it is in the air.
const TABLE_GOAL_Z: f64 = 0.4247;

#[derive(Default)]
struct Counts {
    slips: u64,
    lost: BTreeMap<u64, u64>,
    regrasped: u64,
    unresolved: u64,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(300);
    let path = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "programs/fetch/artifact/pickAndPlace.regus".into());
    let src = std::fs::read_to_string(&path).expect("the program");
    let mut s = Session::with_env("fetch");
    let id = s.add_source(path.clone(), &src);
    let program = s.compile(id).program.expect("the program compiles");

    let (mut table, mut air) = (Counts::default(), Counts::default());
    let (mut successes, mut drops_after_slip, mut drops_unforced, mut steps) = (0u64, 0, 0, 0);
    // Failures whose last ten physical skills or more were `closeGripper`.
    let mut jams = 0;
    let task = if std::env::var_os("NOSLIP").is_some() {
        Task::PickAndPlaceNoSlip
    } else {
        Task::PickAndPlace
    };
    let trace: Option<u64> = std::env::var("TRACE").ok().and_then(|v| v.parse().ok());
    for seed in 0..seeds {
        let mut f = Fetch::new(task);
        f.set_recording(true);
        regusc::domain::Domain::reset_seed(&mut f, seed);
        let o = regusc::eval::run(&program, &mut f, regusc::eval::Limits::default());
        successes += u64::from(o.reward >= 1.0 - 1e-9);
        steps += o.steps;
        let frames = f.frames();
        let in_air = frames[0].goal.z > TABLE_GOAL_Z + 1e-3;
        if trace == Some(seed) {
            for fr in frames {
                let r = fr.block_rotation;
                println!(
                    "{:>3} {:<13} {} grip ({:.3}, {:.3}, {:.3}) block ({:.3}, {:.3}, {:.3}) rot [{:.2} {:.2} {:.2} {:.2}] fingers {:.4} {:.4} in {} grasped {}",
                    fr.skills, fr.skill.unwrap_or("-"), if fr.slipped { "SLIP" } else { "    " },
                    fr.grip.x, fr.grip.y, fr.grip.z, fr.block.x, fr.block.y, fr.block.z,
                    r[0], r[1], r[2], r[3], fr.fingers[0], fr.fingers[1], fr.block_inside, fr.block_grasped
                );
            }
        }
        let trailing = frames
            .iter()
            .rev()
            .filter(|f| f.skill.is_some_and(|s| s != "idle"))
            .take_while(|f| f.skill == Some("closeGripper"))
            .count();
        if o.reward < 1.0 - 1e-9 {
            jams += u64::from(trailing >= 10);
            let last = frames.last().expect("a frame");
            let goal = &frames[0].goal;
            let [w, x, y, z] = last.block_rotation;
            let q = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
            // The cube's axes in the world: the tilt is the least angle of one to the vertical,
            // the yaw a horizontal one's heading modulo 90°.
            let axes = [V3::x(), V3::y(), V3::z()].map(|a| q * a);
            let up = axes.iter().map(|a| a.z.abs()).fold(0.0, f64::max);
            let tilt = up.min(1.0).acos().to_degrees();
            let flat = axes
                .iter()
                .find(|a| a.z.abs() < 0.5)
                .expect("a horizontal axis");
            let yaw = flat.y.atan2(flat.x).to_degrees().rem_euclid(90.0);
            println!("rotation seed {seed}: tilt {tilt:.1} yaw {yaw:.1}");
            println!(
                "failure seed {seed}: goal {} ({:.3}, {:.3}, {:.3}), block at end ({:.3}, {:.3}, {:.3}){}, {} skills, {} slips",
                if in_air { "air" } else { "table" },
                goal.x, goal.y, goal.z, last.block.x, last.block.y, last.block.z,
                if last.block.z < 0.3 { " on the floor" } else { "" },
                o.steps,
                frames.iter().filter(|f| f.slipped).count()
            );
        }
        let c = if in_air { &mut air } else { &mut table };
        // Every skill is a frame, idle included, as the reference counts `steps`.
        let mut pending: Option<u64> = None;
        let (mut holding, mut slip_since_grasp) = (false, false);
        for (t, fr) in frames.iter().enumerate().skip(1) {
            let t = t as u64;
            if let Some(at) = pending {
                if !fr.slipped {
                    if !fr.block_inside {
                        *c.lost.entry(t - at).or_default() += 1;
                        pending = None;
                    } else if fr.block_grasped {
                        c.regrasped += 1;
                        pending = None;
                    }
                }
            }
            if fr.block_grasped {
                holding = true;
                slip_since_grasp = false;
            }
            if fr.slipped {
                slip_since_grasp = true;
            }
            if holding && !fr.block_inside {
                holding = false;
                if (fr.block - fr.goal).norm() >= 0.03 {
                    if slip_since_grasp {
                        drops_after_slip += 1;
                    } else {
                        drops_unforced += 1;
                    }
                }
            }
            if fr.slipped {
                c.slips += 1;
                if pending.take().is_some() {
                    c.unresolved += 1;
                }
                if !fr.block_inside {
                    *c.lost.entry(0).or_default() += 1;
                } else {
                    pending = Some(t);
                }
            }
        }
        c.unresolved += u64::from(pending.is_some());
    }
    println!(
        "{path}, {seeds} seeds: success {successes}/{seeds}, mean steps {:.1}, drops after a slip {:.3}/episode, unforced {drops_unforced} in all",
        steps as f64 / seeds as f64,
        drops_after_slip as f64 / seeds as f64
    );
    println!("failures ending in 10 or more closeGripper: {jams}");
    println!("| goal | slips | lost in the slip's step | lost later (skills later: count) | re-grasped | unresolved (another slip or the end came first) |");
    println!("|---|---:|---:|---|---:|---:|");
    for (name, c) in [("table", &table), ("air", &air)] {
        let pct = |n: u64| 100.0 * n as f64 / c.slips.max(1) as f64;
        let at0 = c.lost.get(&0).copied().unwrap_or(0);
        let later: Vec<String> = c
            .lost
            .iter()
            .filter(|(&k, _)| k > 0)
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        println!(
            "| {name} | {} | {at0} ({:.1}%) | {} | {} ({:.1}%) | {} |",
            c.slips,
            pct(at0),
            later.join(", "),
            c.regrasped,
            pct(c.regrasped),
            c.unresolved
        );
    }
}
