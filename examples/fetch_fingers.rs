//! The Fetch gripper's finger traces with both grippers (`--body rapier`, the default, and
//! `--body mujoco`) beside MuJoCo's (`bench/fetch/NOTES.md`, "Finger q per env step"): finger 0's
//! joint position after each env step, the gripper in the air.
//!
//! `cargo run --release --example fetch_fingers`

use regusc::domains::fetch::sim::{Gripper, Layout, Scene};
use regusc::domains::fetch::Task;

/// Seed 0's scene of pick-and-place: the block lies at least 10 cm from the gripper, which closes
/// on nothing.
fn layout() -> Layout {
    Task::PickAndPlaceNoSlip.generate(0).layout()
}

/// Finger 0 after each of `steps` (the fourth action component), from a fresh scene after
/// `before` steps.
fn trace(gripper: Gripper, before: &[f64], steps: &[f64]) -> String {
    let mut s = Scene::with_gripper(&layout(), gripper);
    for &a in before {
        s.step([0.0, 0.0, 0.0, a]);
    }
    let mut out = format!("from {:.4}:", s.finger(0));
    for &a in steps {
        s.step([0.0, 0.0, 0.0, a]);
        out += &format!(" {:.4}", s.finger(0));
    }
    out
}

fn main() {
    let rows: [(&str, &[f64], &[f64], &str); 3] = [
        (
            "open (+1) from the reset",
            &[],
            &[1.0; 4],
            "from closed: 0.0407 0.0516 0.0501 0.0500",
        ),
        (
            "close (-1) on nothing from open",
            &[1.0; 6],
            &[-1.0; 5],
            "from 0.05: 0.0398 0.0183 -0.0013 0.0003 0.0016",
        ),
        (
            "open one step, then hold (0)",
            &[],
            &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            "from closed: 0.0408 0.0503 0.044 0.041 0.039 0.038",
        ),
    ];
    for (what, before, steps, mujoco) in rows {
        println!("{what}");
        println!("  MuJoCo           {mujoco}");
        for g in [Gripper::Mujoco, Gripper::Rapier] {
            println!("  --body {:<9} {}", g.name(), trace(g, before, steps));
        }
    }
}
