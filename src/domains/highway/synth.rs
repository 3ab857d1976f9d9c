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
//! - Not the paper's rule: ACTION-LAZYBRANCH also opens `if (ℓ) { a } else { c }` in place of
//!   the call `c` (`Params::branch_else`), besides the paper's `if (ℓ) { a; ?? }` before it. A
//!   driving policy is one decision a second, and the paper's branch falls through to the call
//!   unless a merge point follows (the artifact's program has one: the `idle()` after its `if`s).
//!   Every measurement below the next paragraph was taken without it; with it (and before
//!   `drive_to_fuel`, next), search seeds 0..9
//!   give held-out dense means (100000..101000) of 11.15, 1.38, 11.36, 11.36, 3.21, 10.95, 10.44,
//!   10.57, 12.30 and 9.03 (8 of 10 above the artifact program's 8.84; mean 9.2 against 4.5), in
//!   6–9 s each. Seed 0's program is the artifact's core policy (right lane free: go right; else
//!   front free: speed up; else go left, braking first when the left is blocked) without its open-loop
//!   `slower(); slower(); laneLeft(); laneLeft(); laneRight()`: 11.15 dense and 24.84 sparse
//!   held out against the artifact program's 8.84 and 21.39 (standard errors 0.3 and 0.1–0.2).
//!   Seeds 1 and 4 spend the budget on two or six sketches whose best programs brake or weave;
//!   with `--max-env-steps 800000` (about 22 s) they reach 8.62 and 4.62 (seeds 0 and 9: 11.41,
//!   9.03).
//! - A program that ends before its fuel is spent on a search seed, other than by a crash, is
//!   dropped (`Params::drive_to_fuel`): the artifact's rule for an ending (its `eval_program` keeps
//!   only programs out of fuel), without its rule for a crash (`--survive`). Several programs
//!   stopped driving in front of a blocked lane (`while (frontIsClear()) { ... }`), keeping the
//!   reward so far and never crashing there: `--task highwaySparse`'s result was one (22.18 held
//!   out, the whole fuel driven on 67% of the seeds). With it, held-out dense / sparse means for
//!   `--task highway` search seeds 0..9: 12.30 / 24.91, 1.56 / 3.12, 11.36 / 24.87, 11.36 / 24.87,
//!   2.11 / 19.41, 10.95 / 24.87, 10.44 / 24.84, 10.57 / 24.86, 12.30 / 24.91, 9.03 / 24.83 (8 of
//!   10 beat the artifact's program on both; dense mean 9.2; seed 0 is the artifact's core policy
//!   with an `else` for each case); for `--task
//!   highwaySparse`: 10.44 / 24.84, 0.05 / 2.38, 4.91 / 22.27, 3.62 / 24.95.
//! - λ 0.2, 80 pops per sketch, the tree's Cp 0.2, and the budget of 2·10⁵ environment steps.
//! - One round: held-out validation measures the program (success: no crash); failing seeds do
//!   not join the search (every program crashes somewhere in dense traffic).
//! - Not the artifact's: the result is chosen among the 32 best complete programs on the search
//!   seeds by their mean on 200 selection seeds of the task (`Config::select`). Six stochastic
//!   seeds rank programs poorly. Held-out means (dense, 100000..101000) for search seeds 0..5:
//!   without selection 3.9, 3.2, 2.2, 0.2, 6.5, 3.5 (mean 3.2); with it 5.7, 3.1, 4.4, 3.9, 6.6,
//!   3.3 (mean 4.5): better on four seeds, within noise (0.1–0.2 lower) on seeds 1 and 5.
//! - Not the artifact's either: no horizon curriculum by default. `--horizons 10,20` runs the
//!   artifact's (a program must drive 10, then 20 skills without a crash on every search seed
//!   before the full 30); it commits the search to the first program that survives, often one that
//!   only slows down, and measured worse: held-out 4.8, 1.3, 0.0 and 0.0 on search seeds 0..3.
//! - Not the artifact's either: a crash is a low reward (−1 on that seed), not the end of the
//!   candidate. `--survive` is the artifact's rule (`eval_program` drops a candidate with a
//!   reward of −1 on any seed, and keeps only programs out of fuel on every seed). On our seeds
//!   it keeps the programs that slow down: held-out dense means for search seeds 0..3 were 0.0,
//!   0.0, 3.2 and 5.8 (4.4 on average without it: 5.7, 3.1, 4.4, 3.9); with `--horizons 10,20`
//!   too (the artifact's whole configuration) 0.0, none found, 0.0 and 6.5. Every dense seed can
//!   be survived (`while (true) { slower(); }` survives 299 of seeds 0..300), but three dense
//!   seeds that a fast program survives are rare, so the rule mostly selects for slowness.

//! - Measured and left off: re-scoring the best complete programs on check seeds (`--checks 30
//!   --screen 8`: each completion's 8 best programs on the search seeds are ranked by their mean
//!   over the 6 search and 30 check seeds, `complete::Params::screen`). At the default budget the
//!   held-out dense means for search seeds 0..3 are the same (5.7, 3.1, 3.9, 4.4). What changes
//!   them is the budget: with `--max-env-steps 1200000` (six times the artifact's; 35–75 s here
//!   with other work on the cores) they are 3.4, 3.5, 9.1, 9.5 without re-scoring and 5.7, 3.1,
//!   9.1, 11.4 with it (seeds 4..7 with it: 8.6, 4.6, 5.7, 8.6; mean 7.1 over 0..7 against the
//!   artifact program's 8.84). Seeds 0, 1, 5 and 6 end in one program of mean about 15 on the 36
//!   seeds: every completion starts its loop body with `laneRight()` (the first reward), so
//!   the branches grow around `if (not rightIsClear())`, and no completion of 80 (or 200) pops
//!   reaches the shape of the hand-written `highway.cautious.regus` (a front check first).
//! - Measured and left off (2026-12-20; held-out dense / sparse means on 100000..101000 for
//!   search seeds 0..3, against the artifact program's 8.84 / 21.39 and the cautious one's
//!   10.81 / 24.90; the defaults give 5.67 / 24.81, 3.07 / 24.52, 4.35 / 24.50, 3.85 / 21.81):
//!   - More search seeds: `--seeds 20 --max-env-steps 1000000` gives dense 5.67, 4.35, 3.9,
//!     5.67; `--seeds 60` (80 or 200 pops, the sketch `while (true) { ?? }`) gives 5.67 and 2.2
//!     on seeds 0 and 1. On the 20 seeds the cautious program scores 15.65, the artifact's 14.70
//!     and the search's 15.05, so the objective is not what stops it: the completer does not
//!     reach the cautious program. With 1000 or 3000 pops on that sketch it finds programs of
//!     16.8 and 17.15 on the 20 seeds that score 4.1 and 4.2 held out: with more pops, it fits
//!     the search seeds' traffic.
//!   - Why the first choice decides: the five children of `while (true) { ?? }` all stop at a
//!     breakpoint on the loop's second iteration, before any reward, so they tie at 0 and the
//!     one popped first (laneRight on seed 0, faster on seed 1) holds the search; its siblings
//!     are never popped again in 80 pops.
//!   - Ranking a paused candidate by its reward scaled to the whole episode (r·30/k): 5.67,
//!     1.27, 3.91, 3.85. By its least completion (holes removed, preconditions ignored, run to
//!     the end): 0.43, 2.59, 0.01, 0.55 — every one-skill loop crashes or earns nothing, so the
//!     search settles on programs that only slow down. Neither was kept.
//!   - `--branch-before-ifs` (the artifact's case 1): 5.73, 3.59, 4.28, 3.85.
//! - Measured and left off (2026-12-22), which shows the completer's reach, not the ranking, is
//!   what stops it: selection over every complete program the search saw (`--elite 512`, seed
//!   0) picks the same program (6.85 on the selection seeds, 5.67 held out), and so does 1.5·10⁶
//!   steps (28 rollouts, 11,879 programs, `--elite 256`): no program the completer reaches does
//!   better on the 200 dense selection seeds. Search seeds all at density 1.0 (so that the seed
//!   whose run infers the conditions meets a blocked front early) give worse programs: held-out
//!   3.7 and 4.2 (seed 0; 6 and 20 seeds), 4.4 (seed 1). Several found programs end early
//!   (`while (frontIsClear())`): stopping before a crash keeps the reward so far, so such a
//!   program is often among the best on sparse seeds.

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
    c.params.elite = 32;
    c.params.branch_else = true;
    c.params.drive_to_fuel = true;
    c.select = 200;
    c
}
