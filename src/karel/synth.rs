//! What `regusc synth` needs to search Karel tasks: the artifact's settings per task, the
//! environments of the search seeds, and the held-out validation through the real checker and
//! interpreter. The command line, the benchmark and the tests share these.

use super::{Karel, Task, KAREL};
use crate::domain::Domain;
use crate::session::Session;
use crate::synth::{complete::Params, Config, Vocabulary};

/// The predicate instances and skill applications of `stdlib/karel.regus`.
pub fn vocabulary() -> Vocabulary {
    let mut s = Session::with_env("karel");
    let id = s.add_source("<synth>", "");
    let decls = s
        .compile(id)
        .program
        .map(|p| p.declarations)
        .unwrap_or_default();
    Vocabulary::new(&decls, &KAREL)
}

/// The artifact's settings for `task` (spec/synthesis.md): λ 0.2 and 600/3500 pops for seeder and
/// doorKey, one search seed for the deterministic harvester, doorKey's sub-goal 0.5. seeder also
/// gets two named deviations: loop bodies may end where the loop would exit without having moved
/// the agent (its general program starts by turning until the left is clear), and Cp 1.0, so that
/// the tree search reaches two-loop sketches (measured: 100% held-out in 17 s; with Cp 1.0 alone in
/// 47 s; with the artifact's settings 79.8% after 30 s and 94% after 400 s). Every task also checks
/// a solution on 50 more seeds inside the completer, which goes on searching from the first that
/// fails (measured, one round each: maze 40% held-out without, 100% with, in 0.4 s instead of 8
/// rounds and 1.0 s; seeder 4.7 s instead of 17 s; the other tasks unchanged). Not doorKey: with
/// them it reaches no program within 60 s, without them a 76%-general one).
pub fn config(task: Task) -> Config {
    let mut params = Params::default();
    if matches!(task, Task::Seeder | Task::DoorKey) {
        params.lambda = 0.2;
        params.pops = 600;
        params.pops_multi_loop = 3500;
    }
    params.close_exiting_loops = task == Task::Seeder;
    Config {
        cp: if task == Task::Seeder { 1.0 } else { 0.2 },
        seeds: if task == Task::Harvester { 1 } else { 5 },
        checks: if matches!(task, Task::Harvester | Task::DoorKey) {
            0
        } else {
            50
        },
        params,
        sub_goals: if task == Task::DoorKey {
            vec![0.5]
        } else {
            Vec::new()
        },
        ..Config::default()
    }
}

/// The initial state of `task` for a seed.
pub fn environment(task: Task) -> impl Fn(u64) -> Karel + Sync {
    move |seed| {
        let mut k = Karel::new(task);
        k.reset_seed(seed);
        k
    }
}

/// Compile a synthesized program and run it on `seeds` in parallel (results in seed order); a
/// program that does not compile scores −∞ everywhere.
pub fn validator(task: Task) -> impl Fn(&str, std::ops::Range<u64>) -> Vec<f64> + Sync {
    move |source, seeds| {
        crate::synth::validate(Session::with_env("karel"), source, seeds, &|| {
            Karel::new(task)
        })
    }
}
