//! Fetch's settings for the synthesizer: the artifact's (`Fetch_Script/search.py`,
//! `search_hook.py`), where it has them.
//!
//! - Pick-and-place searches over the block's predicates and skills alone, as the artifact's
//!   `robot_dsl.py` declares them (`block_at_goal`, `block_is_grasped`, `block_above_goal`,
//!   `block_below_gripper`, `block_inside_gripper`, `gripper_are_open`; `move_to_block`,
//!   `move_down`, `move_to_goal`, `open_gripper`, `close_gripper`, `idle`). The domain declares
//!   the hook's too, for the hook tasks; offered here they would more than double the children
//!   of every hole.
//! - `idle()` has no inferred conditions: the artifact gives every `idle` it inserts, and the
//!   start sketch's, all-DNC states, so it is never a breakpoint and a branch ending in `idle`
//!   always merges with the loop's.
//! - A branch may merge with the call after its enclosing branch (`Params::merge_after_branch`):
//!   how the artifact's nested `IF … ELSE`s of `pick.txt` come about (its case 2 leaves a hidden
//!   copy of the merged `idle` at the end of both sides of each new `IF … ELSE`).
//! - The search completes the artifact's start sketch, `while (not atGoal(block)) { ?? idle(); }`
//!   (`Fetch_Script/search.py` and `search_hook.py` start from it), unless `regusc synth` is given
//!   another (`--sketch`) or none (`--start-sketch false`: the tree search over sketches, which
//!   found no pick-and-place program in 120 s with search seed 0). The hook searched alone, without
//!   the curriculum's `pickUp`, reaches only the grasp (0.5) either way: in 88 s from the sketch
//!   (its one rollout done), at the 120 s timeout from the tree.
//! - The artifact accepts a program at 85% success on its evaluation seeds; regusc's rounds of
//!   held-out validation (each adding a failing held-out seed to the search seeds) end at 95% on
//!   the 1000 held-out seeds ([`ENOUGH`]): with the slip, a seed can fail whatever the program
//!   does, so asking for 100% would search on until the rounds or the time run out.

use super::Task;
use crate::synth::{Config, TaskVocabulary};

/// The block's vocabulary: pick-and-place's.
pub const PICK: TaskVocabulary = TaskVocabulary {
    predicates: &[
        "atGoal(block)",
        "grasped(block)",
        "aboveGoal(block)",
        "belowGripper(block)",
        "inGripper(block)",
        "gripperOpen()",
    ],
    actions: &[
        "moveAbove(block)",
        "moveDown(block)",
        "moveToGoal(block)",
        "openGripper()",
        "closeGripper()",
        "idle()",
    ],
    unconditioned: &["idle()"],
};

/// The artifact's start sketch for every Fetch task.
pub const START: &str = "while (not atGoal(block)) { ?? idle(); }";

/// The held-out success that ends the rounds: the criterion (the artifact accepts at 85%
/// for pick-and-place, 90% for the hook).
pub const ENOUGH: f64 = 0.95;

/// The search settings for `task`.
pub fn config(task: Task) -> Config {
    let mut c = Config {
        vocabulary: match task {
            Task::PickAndPlace | Task::PickAndPlaceNoSlip => Some(PICK),
            Task::Hook | Task::HookBumps => None,
        },
        ..Config::default()
    };
    c.params.merge_after_branch = true;
    c.enough = Some(ENOUGH);
    c.start_sketch = Some(START);
    c
}
