//! The sketch completer (paper Algorithm 2, ReGuS_Prog): best-first search over partial programs that
//! fill a loop sketch's holes, ranked by mean reward over the search seeds and structural cost, with
//! conditionals synthesized on demand where a skill call meets a state its precondition does not admit
//! (ACTION-LAZYBRANCH, IF-ERASE, IF-MERGE of Fig. 10).

use super::exec::{self, Mode, Stop, Table};
use super::prog::{self, Abs, HoleKind, Path, Stmt};
use super::rules;
use crate::domain::{Domain, Termination};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};
use std::sync::Arc;
use std::time::Instant;

/// When a search must stop early: a wall-clock deadline, a flag another thread raises (Ctrl-C),
/// or a bound on the memory the process holds.
#[derive(Clone, Copy, Debug, Default)]
pub struct Budget<'a> {
    pub deadline: Option<Instant>,
    pub cancel: Option<&'a AtomicBool>,
    pub memory: Option<&'a MemoryBound>,
}

impl Budget<'_> {
    /// True once the deadline has passed, the flag is raised or the memory bound is reached.
    pub fn now(&self) -> bool {
        self.cancelled()
            || self.deadline.is_some_and(|d| Instant::now() >= d)
            || self.memory.is_some_and(MemoryBound::reached)
    }

    /// True once the memory bound was reached.
    pub fn out_of_memory(&self) -> bool {
        self.memory.is_some_and(MemoryBound::was_reached)
    }

    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(AtomicOrdering::Relaxed))
    }
}

/// A bound on the memory the process holds (`--max-memory`): its resident set, as Linux reports
/// it in `/proc/self/status`, read every 64th time the search asks (the queues of candidates,
/// with the environment states their runs paused in, are what grows). Where the resident set
/// cannot be read, the bound is never reached.
#[derive(Debug)]
pub struct MemoryBound {
    pub bytes: u64,
    asked: std::sync::atomic::AtomicU64,
    hit: AtomicBool,
}

impl MemoryBound {
    pub fn new(bytes: u64) -> MemoryBound {
        MemoryBound {
            bytes,
            asked: std::sync::atomic::AtomicU64::new(0),
            hit: AtomicBool::new(false),
        }
    }

    /// Whether the process holds `bytes` or more (once true, always true).
    pub fn reached(&self) -> bool {
        if self.was_reached() {
            return true;
        }
        if !self
            .asked
            .fetch_add(1, AtomicOrdering::Relaxed)
            .is_multiple_of(64)
        {
            return false;
        }
        let over = resident_bytes().is_some_and(|r| r >= self.bytes);
        if over {
            self.hit.store(true, AtomicOrdering::Relaxed);
        }
        over
    }

    pub fn was_reached(&self) -> bool {
        self.hit.load(AtomicOrdering::Relaxed)
    }
}

/// The process's resident set in bytes (Linux), or `None`.
pub fn resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The completer's knobs (the artifact's defaults in [`Params::default`]).
#[derive(Clone, Copy, Debug)]
pub struct Params {
    /// λ: the weight of the structural cost (skill calls) against the mean reward.
    pub lambda: f64,
    /// Candidates with more skill calls are not queued.
    pub max_actions: usize,
    /// Pops of the queue per sketch with one loop.
    pub pops: usize,
    /// Pops of the queue per sketch with two or more loops.
    pub pops_multi_loop: usize,
    /// Synthesize conditionals on demand at breakpoints (the paper's lazy branches).
    pub lazy_branches: bool,
    /// Which control structures a hole may also become, for the enumerative ablations.
    pub structures: Structures,
    /// A loop body's hole may also close where the loop has not moved the agent and its condition
    /// no longer holds (the artifact closes bodies only once the agent has moved, so a body of
    /// turns, like `while (not leftIsClear()) { turnRight(); }`, could never end).
    pub close_exiting_loops: bool,
    /// Children go on from where their parent's runs paused instead of running from the start
    /// (the same search, fewer environment steps).
    pub resume: bool,
    /// Rank candidates by reward and cost; without it, by size alone (plain enumeration).
    pub reward_guided: bool,
    /// At most this many loops and branches a hole may introduce (with `structures`).
    pub max_structures: usize,
    /// Backtracking over sub-goals: a later stage that has not reached its goal after this many
    /// pops gives the search back to the previous stage's queue, which goes on to its next
    /// program. `None`: the artifact's way, where a sub-goal commits the search to the first
    /// program that reaches it.
    pub stage_pops: Option<usize>,
    /// ACTION-LAZYBRANCH may also put the branch before the run of `if`s that precedes the call,
    /// up to the enclosing loop body (the artifact's case 1), so that it can merge further on.
    pub branch_before_ifs: bool,
    /// The shape of the branches ACTION-LAZYBRANCH opens ([`rules::Shape`]): plain
    /// `if (ℓ) { a; ?? }` (the default), or the artifact's Ant completer's
    /// `if (ℓ) { a; while (ℓ) { ?? } ?? }`.
    pub branch_shape: rules::Shape,
    /// IF-MERGE may also join a branch with the call right after the enclosing branch, when
    /// the branch's own block has no merge point (`rules::if_merge`'s `beyond`): the effect of
    /// the hidden copies of the merged call the artifact's case 2 leaves at the end of both sides
    /// of an `IF … ELSE`. Off by default (measured on Fetch only).
    pub merge_after_branch: bool,
    /// ACTION-LAZYBRANCH also opens `if (ℓ) { a } else { c }` in place of the call `c`
    /// ([`rules::action_lazybranch_else`]): the new state gets `a` instead of `c`. Not the
    /// paper's rule; on for highway, whose policies are one decision per second.
    pub branch_else: bool,
    /// A sub-goal counts only where a statement outside every loop reaches it, so that the
    /// program's parts run one after the other, as the paper's doorKey program does (a loop that
    /// reached it would go on where the next part should begin). Off: the artifact's way.
    pub subgoal_top_level: bool,
    /// A loop's body never calls a skill that always makes the loop's exit condition true: no
    /// `put(marker)` anywhere inside `while (not present(marker))` (the domain says which skill
    /// makes which predicate true). A loop that marks its own exit stops where it happens to
    /// be, on a cell it passed before, not where the task needs it. Off: the artifact's way.
    pub keep_loop_exits: bool,
    /// Maximize the mean reward instead of reaching a goal (highway: no task is ever "solved";
    /// the artifact keeps the best program its budget finds). A run that ends — by fuel, at the
    /// program's end, or in a failure such as a crash, with its reward — is finished on that seed,
    /// not dropped; a candidate finished on every search seed is a complete program, kept if its
    /// mean is the best so far (`Completion::best_program`), and never expanded. Nothing is a
    /// solution: the search runs until its budget is spent.
    pub maximize: bool,
    /// Maximizing: a run must drive until its fuel is spent on every search seed, as in the
    /// artifact's highway search. A candidate whose run on any seed ends otherwise — in a crash
    /// (`eval_program`: a reward of −1 on any seed is `FAIL_TYPE`), or at the program's end
    /// before the fuel (the artifact queues only programs that still have work, and keeps only
    /// those out of fuel on every seed) — is dropped, instead of that seed counting with its
    /// reward. The search then maximizes the mean reward among programs that survive every
    /// search seed. Off: a crash is only a low reward.
    pub survive: bool,
    /// Maximizing: a program that ends before its fuel is spent on a search seed (not by a
    /// crash: by running off its end or out of a loop) is dropped, the artifact's rule for an
    /// ending (`eval_program` keeps only programs out of fuel), without `survive`'s for a crash.
    /// A program that stops driving in front of a blocked lane keeps the reward so far and
    /// never crashes there; on for highway.
    pub drive_to_fuel: bool,
    /// Maximizing: how many of the best complete programs to keep for selection (see [`Elite`]).
    pub elite: usize,
    /// Maximizing with check seeds (`synth::Config::checks`): how many of a completion's best
    /// complete programs by their mean on the search seeds are scored by their mean over the
    /// search and the check seeds together (see `Search::rescore`). 0: the search seeds alone,
    /// the artifact's way.
    pub screen: usize,
    /// At most this many queued candidates keep the runs they paused in (an environment state
    /// and the conditions per search seed, for their children to go on from). Past it, the
    /// worst half loses them: a child of one of those runs from the start — the same program
    /// and verdict, more environment steps. The queue of a long search (doorKey's 150,000 pops)
    /// would otherwise hold gigabytes.
    pub cached_runs: usize,
}

/// The control structures a hole may become, besides skill calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Structures {
    /// None: loops come from the sketch, branches from breakpoints.
    None,
    /// `if (ℓ) { ?? }` for every literal ℓ.
    Branches,
    /// `if (ℓ) { ?? }` and `while (ℓ) { ?? }`.
    BranchesAndLoops,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            lambda: 0.04,
            max_actions: 20,
            pops: 500,
            pops_multi_loop: 500,
            lazy_branches: true,
            resume: true,
            close_exiting_loops: false,
            structures: Structures::None,
            reward_guided: true,
            max_structures: 3,
            stage_pops: None,
            subgoal_top_level: false,
            branch_before_ifs: false,
            branch_shape: rules::Shape::Plain,
            merge_after_branch: false,
            branch_else: false,
            keep_loop_exits: false,
            maximize: false,
            survive: false,
            drive_to_fuel: false,
            elite: 0,
            screen: 0,
            cached_runs: 20_000,
        }
    }
}

/// One pop of the completer's queue, as a search log sees it (`Env::on_pop`).
pub struct Pop<'p> {
    /// Pops so far in this completion, this one included.
    pub pops: usize,
    /// The goal being searched for (0: the first sub-goal, or the task's goal).
    pub stage: usize,
    /// Candidates left in the queue.
    pub queue: usize,
    pub priority: f64,
    /// The candidate's mean reward over the search seeds.
    pub mean: f64,
    /// The index of the search seed its run paused on.
    pub search: usize,
    pub stop: &'p Stop,
    pub prog: &'p [Stmt],
    pub children: usize,
}

/// Called at every pop (a search log); the search is the same with or without it.
pub type PopFn<'a> = dyn Fn(&Pop<'_>) + Sync + 'a;

/// A last word on a solution (`Env::accept`).
pub type AcceptFn<'a> = dyn Fn(&[Stmt]) -> bool + Sync + 'a;

/// The environments of the search: one initial state per search seed.
pub struct Env<'a, D> {
    pub starts: &'a [D],
    pub table: &'a Table<'a>,
    /// The goals in turn: a program reaching one on every seed is searched on for the next (the
    /// artifact's sub-goals, doorKey's 0.5 then 1.0); the last is the task's goal.
    pub goals: &'a [f64],
    /// Pairs of action indices that undo each other (`turnLeft`/`turnRight`, `pickUp`/`put`).
    pub inverse: &'a [(u16, u16)],
    /// Per action, the predicate instances it always makes true, a bit each
    /// ([`Params::keep_loop_exits`]); may be empty.
    pub establishes: &'a [u64],
    /// Initial states a program must also reach each goal on before it counts (before the search
    /// moves on to the next goal, or as the solution); the first that fails joins the search
    /// seeds instead. Empty: the artifact's way.
    pub checks: &'a [D],
    /// A last word on a program that reaches the task's goal everywhere: `false` rejects it and
    /// the search goes on (the artifact's post-conditions on a task's program, §1.5).
    pub accept: Option<&'a AcceptFn<'a>>,
    /// Told of every pop of the queue (`regusc synth --search-log`).
    pub on_pop: Option<&'a PopFn<'a>>,
    /// The horizon curriculum (`Domain::set_horizon`): stages before the goals in which runs stop
    /// after this many skills, and a program counts once it has survived that long — no
    /// failure, such as a crash — on every search seed (highway: 10, then 20, then the full
    /// fuel). Empty: none.
    pub horizons: &'a [u64],
}

impl Counters {
    pub fn add(&mut self, other: Counters) {
        self.programs += other.programs;
        self.env_steps += other.env_steps;
    }
}

/// Counters over a whole synthesis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Counters {
    /// Candidate programs executed (each on every search seed it needed).
    pub programs: u64,
    /// Skills applied in the environment, over all runs.
    pub env_steps: u64,
}

/// What completing one sketch gave.
pub struct Completion {
    /// A program that reaches the goal on every search seed.
    pub solution: Option<Vec<Stmt>>,
    /// The best mean reward of any candidate seen, and that candidate.
    pub best: f64,
    pub best_program: Option<Vec<Stmt>>,
    /// Maximizing: the best distinct complete programs seen, for selection on other seeds.
    pub elite: Elite,
}

/// The `capacity` best distinct programs by mean reward on the search seeds, best first (the
/// earlier one first on ties). Maximizing on a few stochastic seeds, the best of them there is
/// not the best elsewhere: `synthesize` picks among these by their mean on selection seeds.
#[derive(Clone, Debug, Default)]
pub struct Elite {
    pub capacity: usize,
    pub programs: Vec<(f64, Vec<Stmt>)>,
}

impl Elite {
    pub fn new(capacity: usize) -> Elite {
        Elite {
            capacity,
            programs: Vec::new(),
        }
    }

    /// Offer a program with its mean: kept if it is among the best and not already there (up
    /// to its inferred conditions).
    pub fn offer(&mut self, mean: f64, prog: &[Stmt]) {
        if self.capacity == 0 || !mean.is_finite() {
            return;
        }
        if self.programs.len() == self.capacity
            && self.programs.last().is_some_and(|(m, _)| *m >= mean)
        {
            return;
        }
        if self.programs.iter().any(|(_, p)| prog::same_shape(p, prog)) {
            return;
        }
        let at = self.programs.partition_point(|(m, _)| *m >= mean);
        self.programs.insert(at, (mean, prog.to_vec()));
        self.programs.truncate(self.capacity);
    }

    /// Another elite's programs offered to this one, in its order.
    pub fn merge(&mut self, other: Elite) {
        for (m, p) in other.programs {
            self.offer(m, &p);
        }
    }
}

/// How a candidate's runs ended, one per search seed: where its children's runs may go on from.
struct Runs<D> {
    /// Per seed: the run and what is kept of its checkpoint.
    seeds: Vec<(exec::Run, Kept<D>)>,
}

/// What a queued candidate keeps of a run's checkpoint: only one taken at the path where its
/// children differ can be resumed, so one taken elsewhere is only remembered. A queue of 20,000
/// candidates with runs is what a long search holds, so this is what it holds them in.
enum Kept<D> {
    /// The run finished, or paused too early to keep a checkpoint.
    Nothing,
    /// The run paused, with a checkpoint, at another path than the children's difference.
    Elsewhere,
    /// The checkpoint at the children's difference.
    Here(Box<exec::Checkpoint<D>>),
}

impl<D> Runs<D> {
    /// The runs of a candidate whose children differ from it at `at` (its stop on its search
    /// seed).
    fn new(at: &Path, mut seeds: Vec<(exec::Run, Option<exec::Checkpoint<D>>)>) -> Runs<D> {
        exec::share_conditions(&mut seeds);
        let seeds = seeds
            .into_iter()
            .map(|(run, cp)| {
                let kept = match cp {
                    Some(cp) if cp.path == *at => Kept::Here(Box::new(cp)),
                    Some(_) => Kept::Elsewhere,
                    // Taken with `Capture::At(at)`, a run that paused elsewhere holds none.
                    None if run.paused_elsewhere => Kept::Elsewhere,
                    None => Kept::Nothing,
                };
                (run, kept)
            })
            .collect();
        Runs { seeds }
    }
}

impl<D: Domain + Clone> Runs<D> {
    /// A child's run on seed `s` (a child differs from the candidate only where its checkpoints
    /// [`Kept::Here`] were taken): resumed
    /// from the checkpoint when the candidate paused exactly there; the candidate's own run when
    /// that never reached `at` and ended without depending on the inferred conditions (at another
    /// hole, or done); `None` when it must run from the start.
    fn child_run(
        &self,
        s: usize,
        prog: &mut [Stmt],
        table: &Table<'_>,
        mode: Mode,
        capture: exec::Capture<'_>,
    ) -> Option<(exec::Run, Option<exec::Checkpoint<D>>, u64)> {
        let (run, checkpoint) = self.seeds.get(s)?;
        match (&run.stop, checkpoint) {
            (_, Kept::Here(cp)) => {
                // Paused exactly where the child differs: go on from there.
                let before = cp.skills();
                let (r, c) = exec::resume(prog, (**cp).clone(), table, mode, capture);
                let new = r.skills - before;
                Some((r, c, new))
            }
            // The child's statements after `at` may sit at other paths than the candidate's: the
            // checkpoint's path means nothing there, so the child keeps the run but no checkpoint.
            // The reused run has no checkpoint of its own: to this child's children it is one
            // that took none (`Kept::Nothing`).
            (Stop::Hole { .. }, Kept::Elsewhere) | (Stop::Done(_), _) => Some((
                exec::Run {
                    paused_elsewhere: false,
                    ..run.clone()
                },
                None,
                0,
            )),
            _ => None,
        }
    }
}

struct Cand<D> {
    prog: Vec<Stmt>,
    search: usize,
    stop: Stop,
    priority: f64,
    mean: f64,
    order: u64,
    runs: Option<Arc<Runs<D>>>,
}

impl<D> PartialEq for Cand<D> {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl<D> Eq for Cand<D> {}
impl<D> PartialOrd for Cand<D> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl<D> Ord for Cand<D> {
    /// A max-heap pops the lowest priority first, ties by insertion order.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .priority
            .total_cmp(&self.priority)
            .then(other.order.cmp(&self.order))
    }
}

enum Verdict<D> {
    Fail,
    Queue {
        prog: Vec<Stmt>,
        search: usize,
        stop: Stop,
        mean: f64,
        runs: Option<Runs<D>>,
    },
    Success {
        prog: Vec<Stmt>,
        mean: f64,
    },
    /// Maximizing: finished on every search seed, with this mean reward.
    Complete {
        prog: Vec<Stmt>,
        mean: f64,
    },
}

struct Search<'e, 'a, D> {
    env: &'e Env<'a, D>,
    /// The search seeds' initial states: the environment's, then the checks that joined.
    base: Vec<D>,
    /// The checks that have not joined the search seeds.
    checks: Vec<D>,
    /// Whether the current goal is the last one.
    last: bool,
    /// The search seeds' initial states, stopping at the current goal.
    starts: Vec<D>,
    goal: f64,
    /// In a stage of the horizon curriculum: its horizon.
    horizon: Option<u64>,
    params: Params,
    counters: &'e mut Counters,
    queue: BinaryHeap<Cand<D>>,
    /// How many of `queue`'s candidates hold their runs (`Params::cached_runs`).
    cached: usize,
    order: u64,
    best: f64,
    best_program: Option<Vec<Stmt>>,
    elite: Elite,
    /// Maximizing with check seeds: the search-seed means of the programs re-scored so far, the
    /// best [`Params::screen`] of them, best first.
    screen: Vec<f64>,
    /// The programs re-scored so far with their means over the search and check seeds.
    rescored: Vec<(f64, Vec<Stmt>)>,
}

/// Complete `sketch` (statements with `Hole(Block)` holes). Deterministic given `rng`'s state.
pub fn complete<D: Domain + Clone + Send + Sync>(
    sketch: Vec<Stmt>,
    env: &Env<'_, D>,
    params: Params,
    rng: &mut ChaCha8Rng,
    counters: &mut Counters,
    stop: &Budget,
) -> Completion {
    let goals: Vec<f64> = if env.goals.is_empty() {
        vec![1.0]
    } else {
        env.goals.to_vec()
    };
    // The stages: the horizons (survival, whatever the reward), then the goals.
    let horizons: Vec<Option<u64>> = env
        .horizons
        .iter()
        .map(|&h| Some(h))
        .chain(goals.iter().map(|_| None))
        .collect();
    let goals: Vec<f64> = env
        .horizons
        .iter()
        .map(|_| f64::NEG_INFINITY)
        .chain(goals)
        .collect();
    let mut s = Search {
        env,
        base: env.starts.to_vec(),
        checks: env.checks.to_vec(),
        last: goals.len() == 1,
        starts: Vec::new(),
        goal: goals[0],
        horizon: None,
        params,
        counters,
        queue: BinaryHeap::new(),
        cached: 0,
        order: 0,
        best: f64::NEG_INFINITY,
        best_program: None,
        elite: Elite::new(if params.maximize { params.elite } else { 0 }),
        screen: Vec::new(),
        rescored: Vec::new(),
    };
    s.set_stage(&goals, &horizons, 0);
    let budget = if count_loops(&sketch) >= 2 {
        params.pops_multi_loop
    } else {
        params.pops
    };
    let mut stage = 0;
    // With backtracking: the queues of the earlier stages, and the pops at which this one began.
    let mut saved: Vec<BinaryHeap<Cand<D>>> = Vec::new();
    let mut stage_began = 0;
    let mut start = Some(sketch);
    let mut pops = 0;
    'stages: loop {
        let found = match start.take() {
            Some(first) => s.consider(first, 0),
            None => None,
        };
        let found = match found {
            Some(found) => Some(found),
            None => 'pop: {
                while pops < budget {
                    if stop.now() {
                        break 'stages;
                    }
                    if stage > 0 && params.stage_pops.is_some_and(|n| pops - stage_began >= n) {
                        break;
                    }
                    pops += 1;
                    let Some(c) = s.queue.pop() else {
                        break;
                    };
                    s.cached -= usize::from(c.runs.is_some());
                    let children = s.expand(&c, rng);
                    if let Some(log) = s.env.on_pop {
                        log(&Pop {
                            pops,
                            stage,
                            queue: s.queue.len(),
                            priority: c.priority,
                            mean: c.mean,
                            search: c.search,
                            stop: &c.stop,
                            prog: &c.prog,
                            children: children.len(),
                        });
                    }
                    // One after the other: evaluating them in parallel (rayon) was measured at the
                    // same wall time for 1.5x the CPU, as one evaluation takes microseconds.
                    let parent = c.runs.as_deref();
                    let evaluated: Vec<(Verdict<D>, Counters)> = children
                        .into_iter()
                        .map(|(prog, search, resumable)| {
                            s.evaluate(prog, search, parent.filter(|_| resumable))
                        })
                        .collect();
                    for e in evaluated {
                        if let Some(found) = s.consider_evaluated(e) {
                            break 'pop Some(found);
                        }
                    }
                    s.prune(budget - pops);
                }
                None
            }
        };
        match found {
            Some(found) if stage + 1 < goals.len() => {
                // A sub-goal on every seed: search on from this program, with a new queue (the
                // old one kept when a later stage may give the search back).
                let queue = std::mem::take(&mut s.queue);
                if params.stage_pops.is_some() {
                    // Kept for later, with fewer runs: it may never be searched again.
                    let (queue, cached) = truncate(queue, s.cached, budget - pops);
                    let (queue, _) = shed(queue, cached, params.cached_runs / 8);
                    saved.push(queue);
                }
                s.cached = 0;
                stage += 1;
                s.set_stage(&goals, &horizons, stage);
                stage_began = pops;
                start = Some(found);
            }
            Some(found) => return s.done(Some(found)),
            None => match saved.pop() {
                // This stage found nothing in its share: back to the previous stage's queue.
                Some(queue) if pops < budget => {
                    stage -= 1;
                    s.set_stage(&goals, &horizons, stage);
                    s.queue = queue;
                    s.cached = s.queue.iter().filter(|c| c.runs.is_some()).count();
                    stage_began = pops;
                }
                _ => break,
            },
        }
    }
    s.done(None)
}

/// Below this many queued candidates beyond twice the pops left, the queue is not pruned.
const PRUNE_FLOOR: usize = 4096;

/// `queue` with runs kept by its best `keep` candidates at most (`cached` hold them now), and
/// how many hold them then.
fn shed<D>(
    queue: BinaryHeap<Cand<D>>,
    mut cached: usize,
    keep: usize,
) -> (BinaryHeap<Cand<D>>, usize) {
    // Ascending: the worst (popped last) first.
    let mut all = queue.into_sorted_vec();
    for c in &mut all {
        if cached <= keep {
            break;
        }
        if c.runs.take().is_some() {
            cached -= 1;
        }
    }
    (BinaryHeap::from(all), cached)
}

/// `queue` without the candidates that cannot be popped in `pops` more pops: all but its best
/// `pops`, as every pop takes the best and a candidate queued later only pushes the others down.
/// With how many of those kept hold their runs (`cached` hold them now).
fn truncate<D>(
    queue: BinaryHeap<Cand<D>>,
    cached: usize,
    pops: usize,
) -> (BinaryHeap<Cand<D>>, usize) {
    if queue.len() <= pops {
        return (queue, cached);
    }
    // Ascending: the worst (popped last) first.
    let mut all = queue.into_sorted_vec();
    let dropped = all.len() - pops;
    let lost = all.drain(..dropped).filter(|c| c.runs.is_some()).count();
    (BinaryHeap::from(all), cached - lost)
}

fn count_loops(block: &[Stmt]) -> usize {
    block
        .iter()
        .map(|s| match s {
            Stmt::While { body, .. } => 1 + count_loops(body),
            Stmt::If {
                then, otherwise, ..
            } => count_loops(then) + count_loops(otherwise),
            _ => 0,
        })
        .sum()
}

impl<D: Domain + Clone + Send + Sync> Search<'_, '_, D> {
    /// Search for `goals[stage]`: the search seeds stop there.
    fn set_stage(&mut self, goals: &[f64], horizons: &[Option<u64>], stage: usize) {
        self.goal = goals[stage];
        self.horizon = horizons[stage];
        self.last = stage + 1 == goals.len();
        self.starts = self.base.iter().map(|d| self.staged(d)).collect();
    }

    /// Drop the queued candidates that cannot be popped in the `pops` pops left ([`truncate`])
    /// once they are as many again as those that can (and past a floor, so that a short search
    /// never sorts its queue). The search pops the same candidates in the same order, and a long
    /// one (doorKey's 150,000 pops, dozens of children a pop) holds at most about twice its
    /// remaining pops.
    fn prune(&mut self, pops: usize) {
        if self.queue.len() > 2 * pops + PRUNE_FLOOR {
            let queue = std::mem::take(&mut self.queue);
            (self.queue, self.cached) = truncate(queue, self.cached, pops);
        }
    }

    /// The worst queued candidates lose their runs until half of `Params::cached_runs` keep
    /// theirs (the best ones, which are popped first).
    fn shed_runs(&mut self) {
        let queue = std::mem::take(&mut self.queue);
        (self.queue, self.cached) = shed(queue, self.cached, self.params.cached_runs / 2);
    }

    fn staged(&self, d: &D) -> D {
        let mut d = d.clone();
        d.set_goal(self.goal);
        d.set_horizon(self.horizon);
        d
    }

    fn done(self, solution: Option<Vec<Stmt>>) -> Completion {
        Completion {
            solution,
            best: if self.params.maximize {
                self.best
            } else {
                self.best.max(0.0)
            },
            best_program: self.best_program,
            elite: self.elite,
        }
    }

    /// Evaluate a new candidate: queue it, drop it, or return it as a solution. A branch that just
    /// received a skill is merged into the main path when it can be (IF-MERGE); a loop body whose
    /// loop has moved the agent and would go on is closed (the artifact's loop-closing rule).
    fn consider(&mut self, prog: Vec<Stmt>, search: usize) -> Option<Vec<Stmt>> {
        let evaluated = self.evaluate(prog, search, None);
        self.consider_evaluated(evaluated)
    }

    /// [`Search::consider`] for a candidate already evaluated (children are evaluated in parallel,
    /// then considered in order).
    fn consider_evaluated(&mut self, (verdict, cost): (Verdict<D>, Counters)) -> Option<Vec<Stmt>> {
        self.counters.add(cost);
        let mut pending: Vec<(Vec<Stmt>, usize)> = Vec::new();
        let mut next = Some(verdict);
        loop {
            let verdict = match next.take() {
                Some(v) => v,
                None => {
                    let Some((prog, search)) = pending.pop() else {
                        break;
                    };
                    let (v, cost) = self.evaluate(prog, search, None);
                    self.counters.add(cost);
                    v
                }
            };
            match verdict {
                Verdict::Fail => {}
                Verdict::Complete { prog, mean } => self.note_best(&prog, mean),
                Verdict::Success { prog, mean } => {
                    if let Some(i) = self.failing_check(&prog) {
                        // The goal is not reached there: that state joins the search seeds, and
                        // the program is searched on from it.
                        let d = self.checks.remove(i);
                        self.starts.push(self.staged(&d));
                        self.base.push(d);
                        pending.push((prog, self.starts.len() - 1));
                        continue;
                    }
                    if self.last && self.env.accept.is_some_and(|f| !f(&prog)) {
                        continue;
                    }
                    if self.horizon.is_none() {
                        self.note_best(&prog, mean);
                    }
                    return Some(prog);
                }
                Verdict::Queue {
                    prog,
                    search,
                    stop,
                    mean,
                    runs,
                } => {
                    if let Stop::Hole {
                        path,
                        kind: HoleKind::Branch,
                        ..
                    } = &stop
                    {
                        if let Some(merged) =
                            rules::if_merge(&prog, path, self.params.merge_after_branch)
                        {
                            pending.push((merged, search));
                            continue;
                        }
                    }
                    if let Stop::Hole {
                        path,
                        kind: HoleKind::Block,
                        closes_loop: true,
                        ..
                    } = &stop
                    {
                        // The loop body is done: the loop has moved the agent on and would go on.
                        let mut closed = prog.clone();
                        if let Some((block, i)) = prog::block_at(&mut closed, path) {
                            if i < block.len() {
                                block.remove(i);
                                pending.push((closed, search));
                                continue;
                            }
                        }
                    }
                    if prog::actions(&prog) <= self.params.max_actions {
                        // A horizon stage's means are over fewer skills: not the task's.
                        if self.horizon.is_some() {
                        } else if self.params.maximize {
                            self.note_completed(&prog);
                        } else {
                            self.note_best(&prog, mean);
                        }
                        let size = prog::actions(&prog) as f64;
                        let priority = if self.params.reward_guided {
                            -mean + self.params.lambda * size
                        } else {
                            size + prog::structures(&prog) as f64
                        };
                        self.order += 1;
                        let cached = runs.is_some();
                        self.queue.push(Cand {
                            prog,
                            search,
                            stop,
                            priority,
                            mean,
                            order: self.order,
                            runs: runs.map(Arc::new),
                        });
                        self.cached += usize::from(cached);
                        if self.cached > self.params.cached_runs {
                            self.shed_runs();
                        }
                    }
                }
            }
        }
        None
    }

    /// Whether a finished run drops its program: with `survive`, any end but the fuel's; with
    /// `drive_to_fuel`, any end but the fuel's or a failure's (a crash still counts, as a low
    /// reward).
    fn ends_early(&self, stop: &Stop) -> bool {
        match stop {
            Stop::Done(Termination::Fuel) => false,
            Stop::Done(Termination::Failure) => self.params.survive,
            Stop::Done(_) => self.params.survive || self.params.drive_to_fuel,
            _ => false,
        }
    }

    /// A run that reached a sub-goal inside a loop, where that does not count.
    fn misplaced(&self, run: &exec::Run) -> bool {
        self.params.subgoal_top_level
            && !self.last
            && run.done_in_loop
            && matches!(run.stop, Stop::Done(Termination::Goal))
    }

    /// The first check on which `prog`, run without condition checks, stays below the current
    /// goal.
    fn failing_check(&mut self, prog: &[Stmt]) -> Option<usize> {
        let goal = self.goal - 1e-9;
        // A forced run leaves the program as it is: one copy serves every check.
        let mut copy = prog.to_vec();
        for i in 0..self.checks.len() {
            let mut d = self.staged(&self.checks[i]);
            let run = exec::run(&mut copy, &mut d, self.env.table, Mode::Forced);
            self.counters.env_steps += run.skills;
            if run.reward < goal || self.misplaced(&run) {
                return Some(i);
            }
        }
        None
    }

    /// Maximizing: the candidate with its holes dropped is a program too; run it on every
    /// search seed without condition checks and keep it if its mean is the best so far.
    fn note_completed(&mut self, prog: &[Stmt]) {
        let mut done = prog.to_vec();
        prog::strip_holes(&mut done);
        let mut total = 0.0;
        for i in 0..self.starts.len() {
            let mut d = self.starts[i].clone();
            let run = exec::run(&mut done, &mut d, self.env.table, Mode::Forced);
            self.counters.env_steps += run.skills;
            if self.ends_early(&run.stop) {
                return;
            }
            total += run.reward;
        }
        let mean = total / self.starts.len().max(1) as f64;
        self.note_best(&done, mean);
    }

    fn note_best(&mut self, prog: &[Stmt], mean: f64) {
        let mean = if self.params.maximize && self.params.screen > 0 && !self.checks.is_empty() {
            match self.rescore(prog, mean) {
                Some(m) => m,
                None => return,
            }
        } else {
            mean
        };
        self.elite.offer(mean, prog);
        if mean > self.best {
            self.best = mean;
            self.best_program = Some(prog.to_vec());
        }
    }

    /// Maximizing with check seeds: a complete program among the [`Params::screen`] best of this
    /// completion by its mean on the search seeds is scored by its mean over the search and the
    /// check seeds together (its runs on the checks leave it as it is); `None` for one below
    /// them, which is then neither the best nor in the elite. On a few stochastic seeds the best
    /// means are mostly luck; the checks rank the programs that look best there.
    fn rescore(&mut self, prog: &[Stmt], mean: f64) -> Option<f64> {
        if let Some((m, _)) = self
            .rescored
            .iter()
            .find(|(_, p)| prog::same_shape(p, prog))
        {
            return Some(*m);
        }
        let k = self.params.screen;
        if self.screen.len() >= k && self.screen.last().is_some_and(|&m| mean <= m) {
            return None;
        }
        let at = self.screen.partition_point(|&m| m >= mean);
        self.screen.insert(at, mean);
        self.screen.truncate(k);
        use rayon::prelude::*;
        let table = self.env.table;
        let runs: Vec<(f64, u64)> = self
            .checks
            .par_iter()
            .map(|c| {
                let mut copy = prog.to_vec();
                let mut d = self.staged(c);
                let run = exec::run(&mut copy, &mut d, table, Mode::Forced);
                (run.reward, run.skills)
            })
            .collect();
        let mut total = mean * self.starts.len() as f64;
        for (reward, skills) in runs {
            total += reward;
            self.counters.env_steps += skills;
        }
        let m = total / (self.starts.len() + self.checks.len()) as f64;
        self.rescored.push((m, prog.to_vec()));
        Some(m)
    }

    /// Run a candidate on the search seed (inferring conditions) and on the others (on copies),
    /// and classify it as the artifact does. `parent`: the runs of the candidate it was made from,
    /// which it differs from at one place only.
    fn evaluate(
        &self,
        prog: Vec<Stmt>,
        search: usize,
        parent: Option<&Runs<D>>,
    ) -> (Verdict<D>, Counters) {
        let mut cost = Counters {
            programs: 1,
            env_steps: 0,
        };
        let verdict = self.run_candidate(prog, search, parent, &mut cost);
        (verdict, cost)
    }

    /// One run on seed `s`: resumed from `parent` where that is sound, else from the start.
    fn run_seed(
        &self,
        s: usize,
        prog: &mut [Stmt],
        mode: Mode,
        parent: Option<&Runs<D>>,
        cost: &mut Counters,
        capture: exec::Capture<'_>,
    ) -> (exec::Run, Option<exec::Checkpoint<D>>) {
        if let Some((run, cp, new)) =
            parent.and_then(|p| p.child_run(s, prog, self.env.table, mode, capture))
        {
            cost.env_steps += new;
            return (run, cp);
        }
        let (run, cp) =
            exec::run_capture(prog, self.starts[s].clone(), self.env.table, mode, capture);
        cost.env_steps += run.skills;
        (run, cp)
    }

    /// [`Search::run_seed`] on a copy of `prog` in `copy`, which what it infers leaves as it is: a
    /// checkpoint it takes ([`exec::Capture::At`]) holds the copy's conditions (and takes the
    /// buffer). `copy` is reused across seeds: a copy into it allocates only where its shape differs.
    #[allow(clippy::too_many_arguments)]
    fn run_on_copy(
        &self,
        s: usize,
        prog: &[Stmt],
        copy: &mut Vec<Stmt>,
        mode: Mode,
        parent: Option<&Runs<D>>,
        cost: &mut Counters,
        capture: exec::Capture<'_>,
    ) -> (exec::Run, Option<exec::Checkpoint<D>>) {
        prog.clone_into(copy);
        let (run, mut cp) = self.run_seed(s, copy, mode, parent, cost, capture);
        if let Some(cp) = cp.as_mut() {
            cp.set_conditions(std::mem::take(copy));
        }
        (run, cp)
    }

    fn run_candidate(
        &self,
        mut prog: Vec<Stmt>,
        mut search: usize,
        mut parent: Option<&Runs<D>>,
        cost: &mut Counters,
    ) -> Verdict<D> {
        let n = self.starts.len();
        let goal = self.goal - 1e-9;
        if !self.params.resume {
            parent = None;
        }
        for _ in 0..=n {
            if search >= n {
                return Verdict::Fail;
            }
            let mode = if self.params.lazy_branches {
                Mode::Infer
            } else {
                Mode::Record
            };
            let mut seeds: Vec<(exec::Run, Option<exec::Checkpoint<D>>)> = Vec::with_capacity(n);
            let (run, mut cp) = self.run_seed(
                search,
                &mut prog,
                mode,
                parent,
                cost,
                exec::Capture::Anywhere,
            );
            if self.misplaced(&run) {
                return Verdict::Fail;
            }
            // A horizon stage: runs end as when maximizing (a crash is that seed's reward, and the
            // candidate stays in the queue for its other seeds), but the stage is reached only by a
            // program that drives to the horizon on every seed.
            let survive = self.horizon.is_some();
            let maximize = self.params.maximize || survive;
            let mut survived = !matches!(run.stop, Stop::Done(t) if t != Termination::Fuel);
            let reached = match &run.stop {
                Stop::Done(_) if self.ends_early(&run.stop) => return Verdict::Fail,
                Stop::Done(_) if maximize => true,
                Stop::Done(Termination::Failure) => return Verdict::Fail,
                Stop::Done(_) if run.reward < goal => return Verdict::Fail,
                Stop::Done(_) => true,
                _ => false,
            };
            // The other seeds, each on a copy: a breakpoint stops them too, but what they would infer
            // is discarded (the artifact runs them in separate processes).
            let mut total = run.reward;
            let mut below = None;
            let other_mode = if self.params.lazy_branches {
                Mode::Infer
            } else {
                Mode::Forced
            };
            // The candidate keeps the other seeds' checkpoints only where its children differ from
            // it, and only if it is queued.
            let capture = match &run.stop {
                Stop::Hole { path, .. } | Stop::Breakpoint { path, .. }
                    if !reached && self.params.resume =>
                {
                    exec::Capture::At(path)
                }
                _ => exec::Capture::Never,
            };
            // Maximizing (a simulator domain, whose runs are long), the other seeds run in
            // parallel; their results are taken in seed order, so the search is the same.
            type Done<D> = (exec::Run, Option<exec::Checkpoint<D>>, Counters);
            let mut parallel: Vec<Option<Done<D>>> = Vec::new();
            let mut copy = Vec::new();
            if self.params.maximize {
                use rayon::prelude::*;
                let prog = &prog;
                let runs: Vec<_> = (0..n)
                    .into_par_iter()
                    .map(|i| {
                        (i != search).then(|| {
                            let mut c = Counters::default();
                            let (r, cp) = self.run_on_copy(
                                i,
                                prog,
                                &mut Vec::new(),
                                other_mode,
                                parent,
                                &mut c,
                                capture,
                            );
                            (r, cp, c)
                        })
                    })
                    .collect();
                parallel = runs;
            }
            for i in 0..n {
                if i == search {
                    seeds.push((run.clone(), cp.take()));
                    continue;
                }
                // A parallel run's cost counts when it is taken, as a sequential one's does.
                let (r, c) = match parallel.get_mut(i).and_then(Option::take) {
                    Some((r, cp, c)) => {
                        cost.add(c);
                        (r, cp)
                    }
                    None => {
                        self.run_on_copy(i, &prog, &mut copy, other_mode, parent, cost, capture)
                    }
                };
                if self.misplaced(&r) {
                    return Verdict::Fail;
                }
                match r.stop {
                    Stop::Done(_) if self.ends_early(&r.stop) => return Verdict::Fail,
                    Stop::Done(_) if maximize => {}
                    Stop::Done(Termination::Failure) => return Verdict::Fail,
                    Stop::Done(_) if r.reward < goal => return Verdict::Fail,
                    _ => {}
                }
                // Maximizing, a seed is "below" while its run has not finished.
                if matches!(r.stop, Stop::Done(t) if t != Termination::Fuel) {
                    survived = false;
                }
                let unfinished = if maximize {
                    !matches!(r.stop, Stop::Done(_))
                } else {
                    r.reward < goal
                };
                if unfinished && below.is_none() {
                    below = Some(i);
                }
                total += r.reward;
                seeds.push((r, c));
            }
            let mean = total / n as f64;
            if !reached {
                let runs = match &run.stop {
                    Stop::Hole { path, .. } | Stop::Breakpoint { path, .. }
                        if self.params.resume =>
                    {
                        Some(Runs::new(path, seeds))
                    }
                    _ => None,
                };
                return Verdict::Queue {
                    prog,
                    search,
                    stop: run.stop,
                    mean,
                    runs,
                };
            }
            match below {
                None if survive && survived => return Verdict::Success { prog, mean },
                None if survive => return Verdict::Fail,
                None if maximize => return Verdict::Complete { prog, mean },
                None => return Verdict::Success { prog, mean },
                // The goal on this seed: go on searching on one that is still below it, from the
                // start (the program has changed since the parent's runs).
                Some(i) => {
                    search = i;
                    parent = None;
                }
            }
        }
        Verdict::Fail
    }

    /// The children of a popped candidate, each with whether its runs may go on from the
    /// candidate's (it differs from the candidate where the candidate's run paused).
    fn expand(&mut self, c: &Cand<D>, rng: &mut ChaCha8Rng) -> Vec<(Vec<Stmt>, usize, bool)> {
        match &c.stop {
            Stop::Hole {
                path,
                kind,
                exits_loop,
                ..
            } => self
                .fill(&c.prog, path, *kind, *exits_loop, rng)
                .into_iter()
                .map(|p| (p, c.search, true))
                .collect(),
            Stop::Breakpoint { path, state } => {
                let mut out: Vec<(Vec<Stmt>, usize, bool)> = self
                    .branch(&c.prog, path, *state, rng)
                    .into_iter()
                    .map(|p| (p, c.search, true))
                    .collect();
                if self.params.branch_before_ifs {
                    let n = self.env.table.instances.len();
                    let actions = self.actions(None, Some((&c.prog, path)), rng);
                    for at in rules::lazybranch_points(&c.prog, path) {
                        out.extend(
                            rules::action_lazybranch_at(
                                &c.prog,
                                path,
                                &at,
                                *state,
                                n,
                                &actions,
                                self.params.branch_shape,
                            )
                            .into_iter()
                            .map(|p| (p, c.search, false)),
                        );
                    }
                }
                out
            }
            Stop::Done(_) => Vec::new(),
        }
    }

    /// The actions in a seeded shuffled order, without the one that undoes `previous`, and, with
    /// [`Params::keep_loop_exits`], without those that would end a loop enclosing `at` (a path
    /// into `prog`).
    fn actions(
        &self,
        previous: Option<u16>,
        at: Option<(&[Stmt], &Path)>,
        rng: &mut ChaCha8Rng,
    ) -> Vec<u16> {
        let mut all: Vec<u16> = (0..self.env.table.actions.len() as u16).collect();
        all.shuffle(rng);
        if let Some((prog, path)) = at.filter(|_| self.params.keep_loop_exits) {
            let exits = prog::loop_exits(prog, path);
            all.retain(|&a| {
                self.env
                    .establishes
                    .get(a as usize)
                    .is_none_or(|&m| m & exits == 0)
            });
        }
        if let Some(p) = previous {
            all.retain(|&a| {
                !self
                    .env
                    .inverse
                    .iter()
                    .any(|&(x, y)| (x == p && y == a) || (y == p && x == a))
            });
        }
        all
    }

    /// Fill the hole at `path`: one child per skill call (`a; ??`), and for a block hole right after a
    /// loop, the child that closes it.
    fn fill(
        &self,
        prog: &[Stmt],
        path: &Path,
        kind: HoleKind,
        exits_loop: bool,
        rng: &mut ChaCha8Rng,
    ) -> Vec<Vec<Stmt>> {
        let mut base = prog.to_vec();
        let Some((block, i)) = prog::block_at(&mut base, path) else {
            return Vec::new();
        };
        let previous = i.checked_sub(1).and_then(|p| match block.get(p) {
            Some(Stmt::Act { action, .. }) => Some(*action),
            _ => None,
        });
        let after_loop = i > 0 && matches!(block.get(i - 1), Some(Stmt::While { .. }));
        // An explicit branch's body may end after its first statements (the ablations' `skip`).
        let ends_branch = i > 0 && {
            let mut probe = prog.to_vec();
            let parent = &path[..path.len().saturating_sub(1)];
            !parent.is_empty() && matches!(prog::stmt_at(&mut probe, parent), Some(Stmt::If { .. }))
        };
        let mut out = Vec::new();
        for a in self.actions(previous, Some((prog, path)), rng) {
            let mut child = prog.to_vec();
            if let Some((block, i)) = prog::block_at(&mut child, path) {
                let call = Stmt::Act {
                    action: a,
                    pre: Abs::BOTTOM,
                    post: Abs::BOTTOM,
                };
                if kind == HoleKind::Unit {
                    // Exactly one skill call, and the hole is gone.
                    block[i] = call;
                } else {
                    block.insert(i, call);
                }
                out.push(child);
            }
        }
        if kind == HoleKind::Unit {
            return out;
        }
        let ends_exiting_loop = self.params.close_exiting_loops && exits_loop && !after_loop;
        if kind == HoleKind::Block
            && (after_loop
                || ends_exiting_loop
                || (ends_branch && self.params.structures != Structures::None))
        {
            let mut child = prog.to_vec();
            if let Some((block, i)) = prog::block_at(&mut child, path) {
                block.remove(i);
                out.push(child);
            }
        }
        // The enumerative ablations: the hole may also open a branch or a loop.
        if self.params.structures != Structures::None
            && prog::structures(prog) < self.params.max_structures
        {
            let lits = prog::literals(self.env.table.instances.len());
            for lit in lits {
                let mut shapes = vec![Stmt::If {
                    cond: lit,
                    then: vec![Stmt::Hole(HoleKind::Block)],
                    otherwise: Vec::new(),
                }];
                if self.params.structures == Structures::BranchesAndLoops {
                    shapes.push(Stmt::While {
                        cond: lit,
                        body: vec![Stmt::Hole(HoleKind::Block)],
                    });
                }
                for shape in shapes {
                    let mut child = prog.to_vec();
                    if let Some((block, i)) = prog::block_at(&mut child, path) {
                        block.insert(i, shape);
                        out.push(child);
                    }
                }
            }
        }
        out
    }

    /// At a breakpoint: IF-ERASE (the call itself, its precondition widened), then
    /// ACTION-LAZYBRANCH (a branch before the call, for every literal and skill).
    fn branch(
        &self,
        prog: &[Stmt],
        path: &Path,
        state: u64,
        rng: &mut ChaCha8Rng,
    ) -> Vec<Vec<Stmt>> {
        let n = self.env.table.instances.len();
        let mut out: Vec<Vec<Stmt>> = rules::if_erase(prog, path, state, n).into_iter().collect();
        let actions = self.actions(None, Some((prog, path)), rng);
        out.extend(rules::action_lazybranch(
            prog,
            path,
            state,
            n,
            &actions,
            self.params.branch_shape,
        ));
        if self.params.branch_else {
            out.extend(rules::action_lazybranch_else(
                prog, path, state, n, &actions,
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn cand(priority: f64, order: u64) -> Cand<()> {
        Cand {
            prog: Vec::new(),
            search: 0,
            stop: Stop::Done(Termination::End),
            priority,
            mean: 0.0,
            order,
            runs: None,
        }
    }

    /// Truncating the queue to the pops left changes nothing the search can see: popped with
    /// new candidates pushed between the pops, the truncated queue gives the same candidates in
    /// the same order as the whole one. A truncation that kept the worst, or the first queued
    /// instead of the best, gives another order.
    #[test]
    fn a_truncated_queue_pops_as_the_whole_one() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mut whole, mut all) = (BinaryHeap::new(), BinaryHeap::new());
        let mut order = 0;
        for _ in 0..500 {
            order += 1;
            // Few distinct priorities: ties are broken by the order of insertion.
            let p = f64::from(rng.random_range(0..40u8));
            whole.push(cand(p, order));
            all.push(cand(p, order));
        }
        let pops = 120;
        let (mut cut, cached) = truncate(all, 0, pops);
        assert_eq!((cut.len(), cached), (pops, 0));
        for _ in 0..pops {
            let (a, b) = (whole.pop().unwrap(), cut.pop().unwrap());
            assert_eq!((a.priority, a.order), (b.priority, b.order));
            for _ in 0..3 {
                order += 1;
                let c = cand(f64::from(rng.random_range(0..40u8)), order);
                whole.push(cand(c.priority, c.order));
                cut.push(c);
            }
        }
    }
}
