//! Highway's settings for the synthesizer: the artifact's (`regus-other-domains.md` §2.3), where it
//! has them.
//!
//! - The search maximizes the mean episode reward (`Params::maximize`): the artifact keeps the best
//!   program its budget finds, and no highway task is ever "solved".
//! - Six search seeds mixing the densities, as the artifact's search seed and support seeds do (two
//!   at 0.2 and three at 1.0 besides its 0.2 search seed): for `--task highway`, a seed `s` is drawn
//!   at density 0.2 when `s / 1000` is even and at 1.0 when it is odd (with `--seed 0`, the seeds
//!   `1000·k` alternate).
//! - Loops may run on `true` (the artifact's `WHILE(all_true)`).
//! - λ 0.2, 80 pops per sketch, the tree's Cp 0.2, and the budget of 2·10⁵ environment steps.
//! - One round: held-out validation measures the program (success: no crash); failing seeds do
//!   not join the search (every program crashes somewhere in dense traffic).

use super::{Highway, Task};
use crate::domain::Domain;
use crate::synth::Config;

/// The initial state of search seed `seed`: for `highway`, the density alternates per thousand.
pub fn start(task: Task, seed: u64) -> Highway {
    let t = match task {
        Task::Highway if (seed / 1000).is_multiple_of(2) => Task::HighwaySparse,
        t => t,
    };
    let mut h = Highway::new(t);
    h.reset_seed(seed);
    h
}

/// The search settings for `task`.
pub fn config(_task: Task) -> Config {
    let mut c = Config {
        seeds: 6,
        rounds: 1,
        cp: 0.2,
        max_env_steps: Some(200_000),
        loop_true: true,
        ..Config::default()
    };
    c.params.maximize = true;
    c.params.lambda = 0.2;
    c.params.pops = 80;
    c.params.pops_multi_loop = 80;
    c
}
