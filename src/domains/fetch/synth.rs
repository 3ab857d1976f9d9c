//! Fetch's settings for the synthesizer.
//!
//! The artifact searches on five support seeds and accepts a program at 85% success on its
//! evaluation seeds; regusc asks the held-out 1000 seeds for 100% over up to 20 rounds, each adding
//! a failing held-out seed to the search seeds (the defaults).

use super::Task;
use crate::synth::Config;

/// The search settings for `task`.
pub fn config(_task: Task) -> Config {
    Config::default()
}
