//! The sketch completer (paper Algorithm 2, ReGuS_Prog): best-first search over partial programs that
//! fill a loop sketch's holes, ranked by mean reward over the search seeds and structural cost, with
//! conditionals synthesized on demand where a skill call meets a state its precondition does not admit
//! (ACTION-LAZYBRANCH, IF-ERASE, IF-MERGE of Fig. 10).

use super::exec::{self, Mode, Stop, Table};
use super::prog::{self, Abs, HoleKind, Lit, Path, Stmt};
use crate::domain::{Domain, Termination};
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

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
    /// Rank candidates by reward and cost; without it, by size alone (plain enumeration).
    pub reward_guided: bool,
    /// At most this many loops and branches a hole may introduce (with `structures`).
    pub max_structures: usize,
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
            structures: Structures::None,
            reward_guided: true,
            max_structures: 3,
        }
    }
}

/// The environments of the search: one initial state per search seed.
pub struct Env<'a, D> {
    pub starts: &'a [D],
    pub table: &'a Table<'a>,
    /// The goals in turn: a program reaching one on every seed is searched on for the next (the
    /// artifact's sub-goals, doorKey's 0.5 then 1.0); the last is the task's goal.
    pub goals: &'a [f64],
    /// Pairs of action indices that undo each other (`turnLeft`/`turnRight`, `pickUp`/`put`).
    pub inverse: &'a [(u16, u16)],
}

/// Counters over a whole synthesis.
#[derive(Clone, Copy, Debug, Default)]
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
}

struct Cand {
    prog: Vec<Stmt>,
    search: usize,
    stop: Stop,
    priority: f64,
    order: u64,
}

impl PartialEq for Cand {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Cand {}
impl PartialOrd for Cand {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cand {
    /// A max-heap pops the lowest priority first, ties by insertion order.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .priority
            .total_cmp(&self.priority)
            .then(other.order.cmp(&self.order))
    }
}

enum Verdict {
    Fail,
    Queue {
        prog: Vec<Stmt>,
        search: usize,
        stop: Stop,
        mean: f64,
    },
    Success {
        prog: Vec<Stmt>,
        mean: f64,
    },
}

struct Search<'e, 'a, D> {
    env: &'e Env<'a, D>,
    /// The search seeds' initial states, stopping at the current goal.
    starts: Vec<D>,
    goal: f64,
    params: Params,
    counters: &'e mut Counters,
    queue: BinaryHeap<Cand>,
    order: u64,
    best: f64,
    best_program: Option<Vec<Stmt>>,
}

/// Complete `sketch` (statements with `Hole(Block)` holes). Deterministic given `rng`'s state.
pub fn complete<D: Domain + Clone>(
    sketch: Vec<Stmt>,
    env: &Env<'_, D>,
    params: Params,
    rng: &mut ChaCha8Rng,
    counters: &mut Counters,
    deadline: Option<Instant>,
) -> Completion {
    let goals: Vec<f64> = if env.goals.is_empty() {
        vec![1.0]
    } else {
        env.goals.to_vec()
    };
    let staged = |g: f64| -> Vec<D> {
        env.starts
            .iter()
            .map(|d| {
                let mut d = d.clone();
                d.set_goal(g);
                d
            })
            .collect()
    };
    let mut s = Search {
        env,
        starts: staged(goals[0]),
        goal: goals[0],
        params,
        counters,
        queue: BinaryHeap::new(),
        order: 0,
        best: f64::NEG_INFINITY,
        best_program: None,
    };
    let budget = if count_loops(&sketch) >= 2 {
        params.pops_multi_loop
    } else {
        params.pops
    };
    let mut stage = 0;
    let mut start = Some(sketch);
    let mut pops = 0;
    'stages: loop {
        if let Some(first) = start.take() {
            if let Some(found) = s.consider(first, 0) {
                match s.next_stage(&goals, &mut stage, &staged) {
                    true => {
                        start = Some(found);
                        continue 'stages;
                    }
                    false => return s.done(Some(found)),
                }
            }
        }
        while pops < budget {
            if deadline.is_some_and(|d| Instant::now() >= d) {
                break 'stages;
            }
            pops += 1;
            let Some(c) = s.queue.pop() else {
                break 'stages;
            };
            let children = s.expand(c, rng);
            for (prog, search) in children {
                if let Some(found) = s.consider(prog, search) {
                    if s.next_stage(&goals, &mut stage, &staged) {
                        // A sub-goal on every seed: search on from this program, with a new queue.
                        start = Some(found);
                        continue 'stages;
                    }
                    return s.done(Some(found));
                }
            }
        }
        break;
    }
    s.done(None)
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

impl<D: Domain + Clone> Search<'_, '_, D> {
    /// After a success: move on to the next goal if there is one (clearing the queue).
    fn next_stage(
        &mut self,
        goals: &[f64],
        stage: &mut usize,
        staged: &dyn Fn(f64) -> Vec<D>,
    ) -> bool {
        if *stage + 1 >= goals.len() {
            return false;
        }
        *stage += 1;
        self.goal = goals[*stage];
        self.starts = staged(self.goal);
        self.queue.clear();
        true
    }

    fn done(self, solution: Option<Vec<Stmt>>) -> Completion {
        Completion {
            solution,
            best: self.best.max(0.0),
            best_program: self.best_program,
        }
    }

    /// Evaluate a new candidate: queue it, drop it, or return it as a solution. A branch that just
    /// received a skill is merged into the main path when it can be (IF-MERGE); a loop body whose
    /// loop has moved the agent and would go on is closed (the artifact's loop-closing rule).
    fn consider(&mut self, prog: Vec<Stmt>, search: usize) -> Option<Vec<Stmt>> {
        let mut pending = vec![(prog, search)];
        while let Some((prog, search)) = pending.pop() {
            match self.evaluate(prog, search) {
                Verdict::Fail => {}
                Verdict::Success { prog, mean } => {
                    self.note_best(&prog, mean);
                    return Some(prog);
                }
                Verdict::Queue {
                    prog,
                    search,
                    stop,
                    mean,
                } => {
                    if let Stop::Hole {
                        path,
                        kind: HoleKind::Branch,
                        ..
                    } = &stop
                    {
                        if let Some(merged) = merge(&prog, path) {
                            pending.push((merged, search));
                            continue;
                        }
                    }
                    if let Stop::Hole {
                        path,
                        kind: HoleKind::Block,
                        closes_loop: true,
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
                        self.note_best(&prog, mean);
                        let size = prog::actions(&prog) as f64;
                        let priority = if self.params.reward_guided {
                            -mean + self.params.lambda * size
                        } else {
                            size + prog::structures(&prog) as f64
                        };
                        self.order += 1;
                        self.queue.push(Cand {
                            prog,
                            search,
                            stop,
                            priority,
                            order: self.order,
                        });
                    }
                }
            }
        }
        None
    }

    fn note_best(&mut self, prog: &[Stmt], mean: f64) {
        if mean > self.best {
            self.best = mean;
            self.best_program = Some(prog.to_vec());
        }
    }

    /// Run a candidate on the search seed (inferring conditions) and on the others (forced), and
    /// classify it as the artifact does.
    fn evaluate(&mut self, mut prog: Vec<Stmt>, mut search: usize) -> Verdict {
        self.counters.programs += 1;
        let n = self.starts.len();
        let goal = self.goal - 1e-9;
        for _ in 0..=n {
            let Some(start) = self.starts.get(search) else {
                return Verdict::Fail;
            };
            let mut d = start.clone();
            let mode = if self.params.lazy_branches {
                Mode::Infer
            } else {
                Mode::Record
            };
            let run = exec::run(&mut prog, &mut d, self.env.table, mode);
            self.counters.env_steps += run.skills;
            let reached = match &run.stop {
                Stop::Done(Termination::Failure) => return Verdict::Fail,
                Stop::Done(_) if run.reward < goal => return Verdict::Fail,
                Stop::Done(_) => true,
                _ => false,
            };
            // The other seeds, each on a copy: a breakpoint stops them too, but what they would infer
            // is discarded (the artifact runs them in separate processes).
            let mut total = run.reward;
            let mut below = None;
            for (i, start) in self.starts.iter().enumerate() {
                if i == search {
                    continue;
                }
                let mut d = start.clone();
                let mut copy = prog.clone();
                let mode = if self.params.lazy_branches {
                    Mode::Infer
                } else {
                    Mode::Forced
                };
                let r = exec::run(&mut copy, &mut d, self.env.table, mode);
                self.counters.env_steps += r.skills;
                match r.stop {
                    Stop::Done(Termination::Failure) => return Verdict::Fail,
                    Stop::Done(_) if r.reward < goal => return Verdict::Fail,
                    _ => {}
                }
                if r.reward < goal && below.is_none() {
                    below = Some(i);
                }
                total += r.reward;
            }
            let mean = total / n as f64;
            if !reached {
                return Verdict::Queue {
                    prog,
                    search,
                    stop: run.stop,
                    mean,
                };
            }
            match below {
                None => return Verdict::Success { prog, mean },
                // The goal on this seed: go on searching on one that is still below it.
                Some(i) => search = i,
            }
        }
        Verdict::Fail
    }

    /// The children of a popped candidate.
    fn expand(&mut self, c: Cand, rng: &mut ChaCha8Rng) -> Vec<(Vec<Stmt>, usize)> {
        match &c.stop {
            Stop::Hole { path, kind, .. } => self
                .fill(&c.prog, path, *kind, rng)
                .into_iter()
                .map(|p| (p, c.search))
                .collect(),
            Stop::Breakpoint { path, state } => self
                .branch(&c.prog, path, *state, rng)
                .into_iter()
                .map(|p| (p, c.search))
                .collect(),
            Stop::Done(_) => Vec::new(),
        }
    }

    /// The actions in a seeded shuffled order, without the one that undoes `previous`.
    fn actions(&self, previous: Option<u16>, rng: &mut ChaCha8Rng) -> Vec<u16> {
        let mut all: Vec<u16> = (0..self.env.table.actions.len() as u16).collect();
        all.shuffle(rng);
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
        for a in self.actions(previous, rng) {
            let mut child = prog.to_vec();
            if let Some((block, i)) = prog::block_at(&mut child, path) {
                block.insert(
                    i,
                    Stmt::Act {
                        action: a,
                        pre: Abs::BOTTOM,
                        post: Abs::BOTTOM,
                    },
                );
                out.push(child);
            }
        }
        if kind == HoleKind::Block
            && (after_loop || (ends_branch && self.params.structures != Structures::None))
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

    /// At a breakpoint: for every literal that holds now but not in the skill call's precondition,
    /// a branch `if (ℓ) { a; ?? }` before the call, one per skill `a`; and where `a` is the call
    /// itself, the call with its precondition widened instead (IF-ERASE).
    fn branch(
        &self,
        prog: &[Stmt],
        path: &Path,
        state: u64,
        rng: &mut ChaCha8Rng,
    ) -> Vec<Vec<Stmt>> {
        let mut base = prog.to_vec();
        let Some(Stmt::Act {
            action: at, pre, ..
        }) = prog::stmt_at(&mut base, path).cloned()
        else {
            return Vec::new();
        };
        let n = self.env.table.instances.len();
        let mut out = Vec::new();
        // IF-ERASE: the same call in both branches.
        let mut erased = prog.to_vec();
        if let Some(Stmt::Act { pre, .. }) = prog::stmt_at(&mut erased, path) {
            *pre = pre.join(Abs::of_state(state, n));
            out.push(erased);
        }
        let actions = self.actions(None, rng);
        for inst in 0..n as u16 {
            let bit = 1u64 << inst;
            if pre.known & bit == 0 || (pre.value ^ state) & bit == 0 {
                continue;
            }
            let lit = Lit {
                inst,
                negated: state & bit == 0,
            };
            for &a in &actions {
                if a == at {
                    continue;
                }
                let mut child = prog.to_vec();
                if let Some((block, i)) = prog::block_at(&mut child, path) {
                    block.insert(
                        i,
                        Stmt::If {
                            cond: lit,
                            then: vec![
                                Stmt::Act {
                                    action: a,
                                    pre: Abs::BOTTOM,
                                    post: Abs::BOTTOM,
                                },
                                Stmt::Hole(HoleKind::Branch),
                            ],
                            otherwise: Vec::new(),
                        },
                    );
                    out.push(child);
                }
            }
        }
        out
    }
}

/// IF-MERGE: the branch whose open end is at `hole` ends in a skill call `s`; find the first later call
/// of the same skill on the main path whose postcondition `s`'s implies. Then the branch closes there:
/// `if (b) { S1 } else { S2 before the merge point }`, the merged call, the rest.
fn merge(prog: &[Stmt], hole: &Path) -> Option<Vec<Stmt>> {
    let (_, if_path) = hole.split_last()?;
    let mut out = prog.to_vec();
    let (block, if_index) = prog::block_at(&mut out, if_path)?;
    let (cond, mut then) = match block.get(if_index)? {
        Stmt::If {
            cond,
            then,
            otherwise,
        } if otherwise.is_empty() => (*cond, then.clone()),
        _ => return None,
    };
    if !matches!(then.last(), Some(Stmt::Hole(HoleKind::Branch))) {
        return None;
    }
    then.pop();
    let (last_action, last_pre, last_post) = match then.last()? {
        Stmt::Act { action, pre, post } => (*action, *pre, *post),
        _ => return None,
    };
    let rest = &block[if_index + 1..];
    let j = rest.iter().position(|s| match s {
        Stmt::Act { action, post, .. } => *action == last_action && last_post.implies(*post),
        _ => false,
    })?;
    then.pop();
    let mut tail: Vec<Stmt> = block.split_off(if_index + 1);
    let otherwise: Vec<Stmt> = tail.drain(..j).collect();
    if let Some(Stmt::Act { pre, .. }) = tail.first_mut() {
        *pre = pre.join(last_pre);
    }
    block[if_index] = Stmt::If {
        cond,
        then,
        otherwise,
    };
    block.extend(tail);
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn act(action: u16, post: Abs) -> Stmt {
        Stmt::Act {
            action,
            pre: Abs::of_state(0b01, 2),
            post,
        }
    }

    const COND: Lit = Lit {
        inst: 0,
        negated: true,
    };

    #[test]
    fn if_merge_joins_at_the_first_matching_call() {
        // if (not p0) { put; turnLeft; move {p1}; ?? }  turnRight; move {true}; put
        let specific = Abs::of_state(0b10, 2);
        let general = Abs {
            bottom: false,
            known: 0,
            value: 0,
        };
        let prog = vec![
            Stmt::If {
                cond: COND,
                then: vec![
                    act(4, specific),
                    act(1, specific),
                    act(0, specific),
                    Stmt::Hole(HoleKind::Branch),
                ],
                otherwise: vec![],
            },
            act(2, general),
            act(0, general),
            act(4, general),
        ];
        let merged = merge(&prog, &vec![(0, 0), (3, 0)]).expect("a merge point");
        assert_eq!(
            merged,
            vec![
                Stmt::If {
                    cond: COND,
                    then: vec![act(4, specific), act(1, specific)],
                    otherwise: vec![act(2, general)],
                },
                act(0, general),
                act(4, general),
            ]
        );
    }

    #[test]
    fn no_merge_without_an_implied_postcondition() {
        let a = Abs::of_state(0b10, 2);
        let b = Abs::of_state(0b01, 2);
        let prog = vec![
            Stmt::If {
                cond: COND,
                then: vec![act(0, a), Stmt::Hole(HoleKind::Branch)],
                otherwise: vec![],
            },
            act(0, b),
        ];
        assert_eq!(merge(&prog, &vec![(0, 0), (1, 0)]), None);
        // Nor when the later call is of another skill.
        let prog = vec![
            Stmt::If {
                cond: COND,
                then: vec![act(0, a), Stmt::Hole(HoleKind::Branch)],
                otherwise: vec![],
            },
            act(1, a),
        ];
        assert_eq!(merge(&prog, &vec![(0, 0), (1, 0)]), None);
    }
}
