//! The ant domain's settings for the synthesizer: the artifact's (`regus-other-domains.md` §4.4),
//! where it has them.
//!
//! - The search runs with the front threshold 1.5 (the artifact's search setting); held-out
//!   validation and `eval` run with 1.2 (its evaluation setting).
//! - Five search seeds, the artifact's `max_structural_cost` 20 as the most skill calls, the goal
//!   reward 1 (its `sub_goals` [1.0]).
//! - Conditionals on demand open a loop on their condition, `if (ℓ) { a; while (ℓ) { ?? } ?? }`:
//!   the artifact's Ant search runs the completer of `search_karel_new_while.py`, whose every new
//!   branch is built so (`get_specific_if`).

use super::{Ant, Task, FRONT_SEARCH};
use crate::domain::Domain;
use crate::synth::rules::Shape;
use crate::synth::Config;

/// The initial state of search seed `seed`: the search's front threshold.
pub fn start(task: Task, seed: u64) -> Ant {
    let mut a = Ant::new(task).with_front(FRONT_SEARCH);
    a.reset_seed(seed);
    a
}

/// The search settings for `task`.
pub fn config(_task: Task) -> Config {
    let mut c = Config {
        seeds: 5,
        ..Config::default()
    };
    c.params.max_actions = 20;
    c.params.branch_shape = Shape::Loop;
    c
}
