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

/// The first of the synthesizer's seeds that draw larger worlds ([`side_for`]).
pub const LARGER_START: u64 = 300_000;
/// How many held-out seeds of larger worlds a solution of a task whose generator scales must
/// solve too (`synth::Config::larger`).
pub const LARGER: u64 = 100;

/// Karel's deepening (`synth::Config::deepen`): a sketch is completed again with up to 64 times
/// the pops as the tree search keeps returning to it.
pub const DEEPEN: u32 = 64;

/// The side of the world the synthesizer draws for `seed` of `task`: from [`LARGER_START`] on,
/// twice the default side for even seeds and three times for odd ones, for the tasks whose
/// generator scales; otherwise the default (`None`).
pub fn side_for(task: Task, seed: u64) -> Option<usize> {
    let d = task.default_side()?;
    (seed >= LARGER_START).then_some(if seed.is_multiple_of(2) { 2 * d } else { 3 * d })
}

/// The artifact's settings for `task` (spec/synthesis.md): λ 0.2 and 600/3500 pops for seeder and
/// doorKey (doorKey: 150,000 with two loops), one search seed for the deterministic harvester, doorKey's sub-goal 0.5. seeder also
/// gets two named deviations: loop bodies may end where the loop would exit without having moved
/// the agent (its general program starts by turning until the left is clear), and Cp 1.0, so that
/// the tree search reaches two-loop sketches (measured: 100% held-out in 17 s; with Cp 1.0 alone in
/// 47 s; with the artifact's settings 79.8% after 30 s and 94% after 400 s). Every task but
/// harvester also checks a solution on 50 more seeds (doorKey 1000) inside the completer, which goes on searching from the first that
/// fails (measured, one round each: maze 40% held-out without, 100% with, in 0.4 s instead of 8
/// rounds and 1.0 s; seeder 4.7 s instead of 17 s; the other tasks unchanged). A round after
/// the first completes the sketch that solved the one before first (`keep_sketch`: seeder 1.8 s
/// instead of 4.7 s, the same held-out success).
///
/// doorKey's deviations (see [`door_key`]) make it the paper's two loops in sequence.
pub fn config(task: Task) -> Config {
    // λ 0.2 on every task (the artifact's for seeder and doorKey; its 0.04 for the others let
    // the completer of maze grow memorized paths: with deepening, search seeds 0..9 all solve
    // with 0.2, 7 with 0.04).
    let mut params = Params {
        lambda: 0.2,
        ..Params::default()
    };
    if matches!(task, Task::Seeder | Task::DoorKey) {
        params.pops = 600;
        params.pops_multi_loop = 3500;
    }
    params.close_exiting_loops = task == Task::Seeder;
    let scales = task.default_side().is_some();
    let cfg = Config {
        larger: if scales { LARGER } else { 0 },
        larger_start: LARGER_START,
        // One search seed of a world twice the default side (seeder, 10 s, seeds 0..9: 6-7
        // general programs instead of 4, the failing ones 1.3-2.0x faster at 40 s; two such
        // seeds: 5; the other tasks that scale stay 10 of 10, harvester 1.3 s instead of 0.7;
        // bench/synth-seeds.md).
        larger_search: if scales { 1 } else { 0 },
        deepen: DEEPEN,
        cp: if task == Task::Seeder { 1.0 } else { 0.2 },
        seeds: if task == Task::Harvester { 1 } else { 5 },
        checks: if task == Task::Harvester { 0 } else { 50 },
        keep_sketch: true,
        params,
        ..Config::default()
    };
    if task == Task::DoorKey {
        door_key(cfg)
    } else {
        cfg
    }
}

/// doorKey: the artifact's sub-goals, the key (0.5) and then the target, with the named
/// deviations that make its search find the paper's program of two loops in sequence, one to the
/// key and one to the target, general on the held-out seeds (measured on search seed 0, one
/// round: 100% of 1000 held-out seeds in 43 s, `cargo bench --bench synth`; the artifact's
/// settings: 76% after 30 s):
/// - a sub-goal counts only where a statement outside every loop reaches it
///   (`subgoal_top_level`), and a later stage gives the search back to the sub-goal's queue after
///   20,000 pops (`stage_pops`): the first loop the search finds is not always one after which
///   the target can be reached within the fuel (the sixth was, on seed 0);
/// - no `put(marker)` inside `while (not present(marker))` (`keep_loop_exits`): a second loop
///   that drops a marker stops on it later (37 of 41 failures, 95.9% → 99.8% on the two-loop
///   sketch);
/// - one skill call between two loops (`unit_between_loops`; the artifact asks for a unit hole
///   before every loop, `set_unit`, and loses it to a bug in its settings);
/// - the tree search tries loops in sequence before loops in loops (`sequence_first`), and
///   unvisited sketches in the order their newest loop's condition earned alone
///   (`condition_prior`, the artifact's `cond_cost`): 9 rollouts instead of 16 (603 s with
///   `sequence_first` alone);
/// - 150,000 pops for a sketch with two loops (the right one took 122,000) and 1000 check seeds
///   (with 50, a program that passes them still fails 2–3% of the held-out seeds: the search
///   tries thousands and keeps the first that passes).
pub fn door_key(mut cfg: Config) -> Config {
    cfg.sub_goals = vec![0.5];
    cfg.checks = 1000;
    cfg.unit_between_loops = true;
    cfg.sequence_first = true;
    cfg.condition_prior = true;
    cfg.params.pops_multi_loop = 150_000;
    cfg.params.stage_pops = Some(20_000);
    cfg.params.subgoal_top_level = true;
    cfg.params.keep_loop_exits = true;
    cfg
}

/// The initial state of `task` for a search seed (a larger world from [`LARGER_START`] on).
pub fn environment(task: Task) -> impl Fn(u64) -> Karel + Sync {
    move |seed| {
        let mut k = Karel::new(task);
        k.set_side(side_for(task, seed));
        k.reset_seed(seed);
        k
    }
}

/// Compile a synthesized program and run it on `seeds` in parallel (results in seed order); a
/// program that does not compile scores −∞ everywhere.
pub fn validator(task: Task) -> impl Fn(&str, std::ops::Range<u64>) -> Vec<f64> + Sync {
    move |source, seeds| {
        crate::synth::validate_with(
            Session::with_env("karel"),
            source,
            seeds,
            &|| Karel::new(task),
            &|k: &mut Karel, seed| {
                k.set_side(side_for(task, seed));
                k.reset_seed(seed);
            },
        )
    }
}
