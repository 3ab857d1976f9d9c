//! Running a partial program (paper Fig. 10, the EXEC procedure): the semantics of `eval`, plus
//! holes that stop the run, and — on the search seed — the inference of every skill call's pre- and
//! postcondition and the breakpoints where a call meets a state its precondition does not admit.

use super::prog::{Action, HoleKind, Lit, Path, Stmt};
use super::rules;
use crate::domain::{Domain, Id, Termination};
use crate::ir::{Args, MAX_ARGS};

/// Why a run of a partial program stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum Stop {
    /// A hole was reached. `closes_loop`: the innermost enclosing loop has moved the agent off the
    /// cell where it started and its condition still holds (the artifact's loop-closing rule).
    /// `exits_loop`: the innermost enclosing loop has not moved the agent, and its condition no
    /// longer holds (the loop would end if its body ended here) — a body the artifact's rule can
    /// never close.
    Hole {
        path: Path,
        kind: HoleKind,
        closes_loop: bool,
        exits_loop: bool,
    },
    /// A skill call met a state its precondition does not admit (`state`: a bit per instance).
    Breakpoint { path: Path, state: u64 },
    /// The run ended: goal, failure, fuel, or the end of the program.
    Done(Termination),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub reward: f64,
    pub stop: Stop,
    /// Environment steps (skills) taken.
    pub skills: u64,
    /// The run ended (goal, failure, fuel) at a skill inside a loop.
    pub done_in_loop: bool,
    /// Taken with [`Capture::At`], the run paused at another path, where
    /// [`Capture::Anywhere`] would have taken a checkpoint.
    pub paused_elsewhere: bool,
}

/// The predicate instances and actions a program is made of.
pub struct Table<'a> {
    pub instances: &'a [(Id, Args)],
    pub actions: &'a [Action],
    /// Instances left out of the abstract state (a bit each): usable in conditions, never part of
    /// an inferred pre- or postcondition.
    pub unobserved: u64,
}

impl Table<'_> {
    /// α(σ) as a bit per predicate instance.
    pub fn state<D: Domain + ?Sized>(&self, d: &D) -> u64 {
        d.predicate_bits(self.instances)
    }

    fn lit<D: Domain + ?Sized>(&self, d: &D, l: Lit) -> bool {
        if l.inst == Lit::TRUE.inst {
            return !l.negated;
        }
        let Some((pred, args)) = self.instances.get(l.inst as usize) else {
            return false;
        };
        let mut buf = [0 as Id; MAX_ARGS];
        d.predicate(*pred, args.resolve(&[], &mut buf)) != l.negated
    }
}

/// How a run treats the inferred conditions of skill calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Check them (a call its precondition does not admit is a breakpoint) and widen them: the search
    /// seed of the reward-guided completer.
    Infer,
    /// Widen them, never stop: completers without on-demand conditionals.
    Record,
    /// Ignore them.
    Forced,
}

/// Runs that pause after fewer skills than this keep no checkpoint: copying the state costs more
/// than running them again.
const MIN_PREFIX: u64 = 32;

/// Which checkpoint a run takes where it pauses.
#[derive(Clone, Copy, Debug)]
pub enum Capture<'p> {
    /// None ([`run`]).
    Never,
    /// Wherever it pauses, with a copy of the program's conditions then.
    Anywhere,
    /// Only a pause at this path, without the program's conditions: the run is on a copy of
    /// the program, which the caller hands over with [`Checkpoint::set_conditions`] (one copy
    /// fewer). A candidate keeps only the checkpoints its children can go on from, those at
    /// the path where they differ from it; the others cost a copy of the world and the program.
    At(&'p [(u16, u8)]),
}

/// Guards against loops that cost no fuel.
const MAX_ITERATIONS: u64 = 1_000_000;

struct Machine<'t, 'a, D> {
    table: &'t Table<'a>,
    domain: &'t mut D,
    mode: Mode,
    reward: f64,
    skills: u64,
    iterations: u64,
    /// Enclosing loops: their condition and the agent's position when the loop was entered.
    loops: Vec<(Lit, u64)>,
    /// Take a checkpoint where the run pauses (before the enclosing loops unwind).
    capture: Capture<'t>,
    paused: Option<Checkpoint<D>>,
    done_in_loop: bool,
    paused_elsewhere: bool,
    /// α(σ) after the last skill: the state before the next one, as nothing but a skill changes
    /// a predicate (`Domain::end_iteration` does not); `None` before the first skill of a run.
    after: Option<u64>,
}

/// A run paused at a hole or a breakpoint: what it takes to go on from the statement at `path`
/// (that statement not yet run), in a program that differs from the paused one only there.
#[derive(Clone, Debug)]
pub struct Checkpoint<D> {
    pub domain: D,
    pub path: Path,
    /// The program's inferred conditions when the run paused (for a run on a copy, they are the
    /// copy's, and a resumed run must start from them).
    conditions: std::sync::Arc<Vec<Stmt>>,
    reward: f64,
    skills: u64,
    iterations: u64,
    loops: Vec<(Lit, u64)>,
}

impl<D> Checkpoint<D> {
    /// Environment steps (skills) taken before the pause.
    pub fn skills(&self) -> u64 {
        self.skills
    }

    /// The program's conditions at the pause, for a checkpoint taken with [`Capture::At`]: the
    /// copy the run was on.
    pub fn set_conditions(&mut self, prog: Vec<Stmt>) {
        self.conditions = std::sync::Arc::new(prog);
    }
}

/// Let the checkpoints of one candidate's runs that hold equal conditions share one copy of
/// them. Most seeds of a candidate widen no condition the others did not, and a queue holding
/// the runs of 20,000 candidates held mostly copies of their programs.
pub fn share_conditions<D>(seeds: &mut [(Run, Option<Checkpoint<D>>)]) {
    let mut distinct: Vec<std::sync::Arc<Vec<Stmt>>> = Vec::new();
    for c in seeds.iter_mut().filter_map(|(_, c)| c.as_mut()) {
        match distinct.iter().find(|d| **d == c.conditions) {
            Some(d) => c.conditions = d.clone(),
            None => distinct.push(c.conditions.clone()),
        }
    }
}

/// Run `prog` from `start` (a fresh domain, already reset) as [`run`] does; when the run stops at a
/// hole or a breakpoint, also return the [`Checkpoint`] there.
pub fn run_capture<D: Domain + Clone>(
    prog: &mut [Stmt],
    mut start: D,
    table: &Table<'_>,
    mode: Mode,
    capture: Capture<'_>,
) -> (Run, Option<Checkpoint<D>>) {
    let reward = start.initial_reward();
    let mut m = Machine {
        table,
        domain: &mut start,
        mode,
        reward,
        skills: 0,
        iterations: 0,
        loops: Vec::new(),
        capture,
        paused: None,
        done_in_loop: false,
        paused_elsewhere: false,
        after: None,
    };
    let mut path = Vec::new();
    let flow = m.block(prog, &mut path);
    m.finish(flow, prog)
}

/// Go on from `at` in `prog`, a program that may differ from the paused one at `at.path` only
/// (a statement inserted there, or the call there with a wider precondition). The result is the
/// run from the start, as [`run_capture`] would give it, without repeating the steps before.
pub fn resume<D: Domain + Clone>(
    prog: &mut [Stmt],
    at: Checkpoint<D>,
    table: &Table<'_>,
    mode: Mode,
    capture: Capture<'_>,
) -> (Run, Option<Checkpoint<D>>) {
    let Checkpoint {
        mut domain,
        path: target,
        conditions,
        reward,
        skills,
        iterations,
        loops,
    } = at;
    let mut m = Machine {
        table,
        domain: &mut domain,
        mode,
        reward,
        skills,
        iterations,
        loops,
        capture,
        paused: None,
        done_in_loop: false,
        paused_elsewhere: false,
        after: None,
    };
    join_conditions(prog, &conditions, Some(&target));
    let mut path = Vec::new();
    let flow = m.resume_block(prog, &mut path, &target);
    m.finish(flow, prog)
}

/// Join the conditions inferred in `from` into `into`, a program that differs from `from` at `at`
/// only: a statement inserted or removed there, or none (`at: None`: the same shape).
pub(super) fn join_conditions(into: &mut [Stmt], from: &[Stmt], at: Option<&[(u16, u8)]>) {
    let Some(((i, branch), rest)) = at.and_then(|a| a.split_first()) else {
        into.iter_mut()
            .zip(from)
            .for_each(|(a, b)| join_stmt(a, b, None));
        return;
    };
    let i = *i as usize;
    if !rest.is_empty() {
        for (k, (a, b)) in into.iter_mut().zip(from).enumerate() {
            if k == i {
                join_stmt(a, b, Some((*branch, rest)));
            } else {
                join_stmt(a, b, None);
            }
        }
        return;
    }
    let (head, tail) = into.split_at_mut(i.min(into.len()));
    head.iter_mut()
        .zip(from)
        .for_each(|(a, b)| join_stmt(a, b, None));
    let from_tail = from.get(i..).unwrap_or_default();
    match tail.len() as isize - from_tail.len() as isize {
        0 => tail
            .iter_mut()
            .zip(from_tail)
            .for_each(|(a, b)| join_stmt(a, b, None)),
        1 => tail[1..]
            .iter_mut()
            .zip(from_tail)
            .for_each(|(a, b)| join_stmt(a, b, None)),
        -1 => tail
            .iter_mut()
            .zip(&from_tail[1..])
            .for_each(|(a, b)| join_stmt(a, b, None)),
        _ => {}
    }
}

/// [`join_conditions`] for one statement; `along`: the branch and the rest of the path to the
/// difference, when it lies inside this statement.
fn join_stmt(into: &mut Stmt, from: &Stmt, along: Option<(u8, &[(u16, u8)])>) {
    match (into, from) {
        (
            Stmt::Act { action, pre, post },
            Stmt::Act {
                action: a2,
                pre: p2,
                post: q2,
            },
        ) if action == a2 => {
            *pre = pre.join(*p2);
            *post = post.join(*q2);
        }
        (Stmt::While { body, .. }, Stmt::While { body: b2, .. }) => {
            join_conditions(body, b2, along.map(|(_, rest)| rest));
        }
        (
            Stmt::If {
                then, otherwise, ..
            },
            Stmt::If {
                then: t2,
                otherwise: o2,
                ..
            },
        ) => {
            let (t_at, o_at) = match along {
                Some((1, rest)) => (None, Some(rest)),
                Some((_, rest)) => (Some(rest), None),
                None => (None, None),
            };
            join_conditions(then, t2, t_at);
            join_conditions(otherwise, o2, o_at);
        }
        _ => {}
    }
}

impl<D: Domain + Clone> Machine<'_, '_, D> {
    fn finish(self, flow: Flow, prog: &[Stmt]) -> (Run, Option<Checkpoint<D>>) {
        let stop = match flow {
            Flow::Normal => Stop::Done(Termination::End),
            Flow::Stop(s) => s,
        };
        // Taken where the run paused, before the enclosing loops ended their iterations.
        let checkpoint = match &stop {
            Stop::Hole { .. } | Stop::Breakpoint { .. } => self.paused.map(|mut c| {
                if matches!(self.capture, Capture::Anywhere) {
                    c.conditions = std::sync::Arc::new(prog.to_vec());
                }
                c
            }),
            Stop::Done(_) => None,
        };
        (
            Run {
                reward: self.reward,
                stop,
                skills: self.skills,
                done_in_loop: self.done_in_loop,
                paused_elsewhere: self.paused_elsewhere,
            },
            checkpoint,
        )
    }
}

enum Flow {
    Normal,
    Stop(Stop),
}

/// Run `prog` in `domain` (already reset), treating inferred conditions as `mode` says.
pub fn run<D: Domain + Clone>(
    prog: &mut [Stmt],
    domain: &mut D,
    table: &Table<'_>,
    mode: Mode,
) -> Run {
    let reward = domain.initial_reward();
    let mut m = Machine {
        table,
        domain,
        mode,
        reward,
        skills: 0,
        iterations: 0,
        loops: Vec::new(),
        capture: Capture::Never,
        paused: None,
        done_in_loop: false,
        paused_elsewhere: false,
        after: None,
    };
    let mut path = Vec::new();
    let stop = match m.block(prog, &mut path) {
        Flow::Normal => Stop::Done(Termination::End),
        Flow::Stop(s) => s,
    };
    Run {
        reward: m.reward,
        stop,
        skills: m.skills,
        done_in_loop: m.done_in_loop,
        paused_elsewhere: false,
    }
}

impl<D: Domain + Clone> Machine<'_, '_, D> {
    /// The checkpoint of a pause at `path`, if asked for.
    fn pause(&mut self, path: &Path) {
        // A short prefix is cheaper to run again than to copy.
        if self.skills < MIN_PREFIX {
            return;
        }
        match self.capture {
            Capture::Never => return,
            Capture::At(at) if at != path.as_slice() => {
                self.paused_elsewhere = true;
                return;
            }
            Capture::At(_) | Capture::Anywhere => {}
        }
        self.paused = Some(Checkpoint {
            domain: self.domain.clone(),
            path: path.clone(),
            conditions: std::sync::Arc::default(),
            reward: self.reward,
            skills: self.skills,
            iterations: self.iterations,
            loops: self.loops.clone(),
        });
    }

    /// The iterations of a loop already on `self.loops`, which it leaves.
    fn run_loop(&mut self, cond: Lit, body: &mut [Stmt], path: &mut Path) -> Flow {
        let flow = loop {
            if let Some(t) = self.domain.status() {
                break Flow::Stop(Stop::Done(t));
            }
            if self.iterations >= MAX_ITERATIONS {
                break Flow::Stop(Stop::Done(Termination::Limit));
            }
            if !self.table.lit(self.domain, cond) {
                break Flow::Normal;
            }
            self.iterations += 1;
            let flow = self.block(body, path);
            self.domain.end_iteration();
            if let Flow::Stop(s) = flow {
                break Flow::Stop(s);
            }
        };
        self.loops.pop();
        flow
    }

    /// Go on in `block` from the statement `target` leads to: enter the compound statements on
    /// the way as the paused run was inside them (the loop's iteration goes on, the branch taken
    /// stays taken), then run the rest of each block as usual.
    fn resume_block(&mut self, block: &mut [Stmt], path: &mut Path, target: &[(u16, u8)]) -> Flow {
        let Some((&(first, branch), rest)) = target.split_first() else {
            return self.block(block, path);
        };
        let first = first as usize;
        for (i, s) in block.iter_mut().enumerate().skip(first) {
            path.push((i as u16, 0));
            let flow = if i == first && !rest.is_empty() {
                self.resume_stmt(s, path, branch, rest)
            } else {
                self.stmt(s, path)
            };
            path.pop();
            if let Flow::Stop(stop) = flow {
                return Flow::Stop(stop);
            }
        }
        Flow::Normal
    }

    fn resume_stmt(
        &mut self,
        s: &mut Stmt,
        path: &mut Path,
        branch: u8,
        rest: &[(u16, u8)],
    ) -> Flow {
        match s {
            Stmt::While { cond, body } => {
                // Inside an iteration: the loop is on `self.loops` already.
                let flow = self.resume_block(body, path, rest);
                self.domain.end_iteration();
                if let Flow::Stop(s) = flow {
                    self.loops.pop();
                    return Flow::Stop(s);
                }
                self.run_loop(*cond, body, path)
            }
            Stmt::If {
                then, otherwise, ..
            } => {
                if branch == 1 {
                    if let Some(last) = path.last_mut() {
                        last.1 = 1;
                    }
                    self.resume_block(otherwise, path, rest)
                } else {
                    self.resume_block(then, path, rest)
                }
            }
            // Not a compound statement: the program is not the one paused; run from here.
            other => self.stmt(other, path),
        }
    }

    fn block(&mut self, block: &mut [Stmt], path: &mut Path) -> Flow {
        for (i, s) in block.iter_mut().enumerate() {
            path.push((i as u16, 0));
            let flow = self.stmt(s, path);
            path.pop();
            if let Flow::Stop(stop) = flow {
                return Flow::Stop(stop);
            }
        }
        Flow::Normal
    }

    fn stmt(&mut self, s: &mut Stmt, path: &mut Path) -> Flow {
        match s {
            Stmt::Act { action, pre, post } => {
                if let Some(t) = self.domain.status() {
                    return Flow::Stop(Stop::Done(t));
                }
                let Some(a) = self.table.actions.get(*action as usize) else {
                    return Flow::Normal;
                };
                let before = if self.mode == Mode::Forced {
                    0
                } else {
                    let state = match self.after.take() {
                        Some(state) => state,
                        None => self.table.state(self.domain),
                    };
                    // ACTION-LAZYBRANCH applies here: the completer inserts the branch.
                    if self.mode == Mode::Infer && !pre.bottom && !pre.admits(state) {
                        self.pause(path);
                        return Flow::Stop(Stop::Breakpoint {
                            path: path.clone(),
                            state,
                        });
                    }
                    state
                };
                let r = match &a.call {
                    None => {
                        let mut buf = [0 as Id; MAX_ARGS];
                        self.skills += 1;
                        self.domain.skill(a.skill, a.args.resolve(&[], &mut buf))
                    }
                    Some(callee) => {
                        // The interpreter's reward starts at the episode's initial reward.
                        let base = self.domain.initial_reward();
                        let o = crate::eval::run(
                            &callee.0,
                            self.domain,
                            crate::eval::Limits::default(),
                        );
                        self.skills += o.skills;
                        o.reward - base
                    }
                };
                self.reward += r;
                if self.mode != Mode::Forced {
                    let after = self.table.state(self.domain);
                    self.after = Some(after);
                    rules::action_hoare(pre, post, before, after, self.table.instances.len());
                    if a.unconditioned {
                        pre.forget(u64::MAX);
                        post.forget(u64::MAX);
                    } else if self.table.unobserved != 0 {
                        pre.forget(self.table.unobserved);
                        post.forget(self.table.unobserved);
                    }
                }
                match self.domain.status() {
                    Some(t) => {
                        self.done_in_loop = !self.loops.is_empty();
                        Flow::Stop(Stop::Done(t))
                    }
                    None => Flow::Normal,
                }
            }
            Stmt::While { cond, body } => {
                self.loops.push((*cond, self.domain.agent_position()));
                self.run_loop(*cond, body, path)
            }
            Stmt::If {
                cond,
                then,
                otherwise,
            } => {
                if self.table.lit(self.domain, *cond) {
                    self.block(then, path)
                } else {
                    if let Some(last) = path.last_mut() {
                        last.1 = 1;
                    }
                    self.block(otherwise, path)
                }
            }
            Stmt::Hole(kind) => {
                self.pause(path);
                let closes_loop = self.loops.last().is_some_and(|&(cond, start)| {
                    self.domain.agent_position() != start && self.table.lit(self.domain, cond)
                });
                let exits_loop = self.loops.last().is_some_and(|&(cond, start)| {
                    self.domain.agent_position() == start && !self.table.lit(self.domain, cond)
                });
                Flow::Stop(Stop::Hole {
                    path: path.clone(),
                    kind: *kind,
                    closes_loop,
                    exits_loop,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::prog::Abs;
    use std::sync::Arc;

    fn paused(conditions: Vec<Stmt>) -> (Run, Option<Checkpoint<()>>) {
        let run = Run {
            reward: 0.0,
            stop: Stop::Done(Termination::End),
            skills: 0,
            done_in_loop: false,
            paused_elsewhere: false,
        };
        let cp = Checkpoint {
            domain: (),
            path: Vec::new(),
            conditions: Arc::new(conditions),
            reward: 0.0,
            skills: 0,
            iterations: 0,
            loops: Vec::new(),
        };
        (run, Some(cp))
    }

    /// Checkpoints with equal conditions end up holding one copy; unequal ones keep their own.
    #[test]
    fn equal_conditions_are_shared_and_unequal_ones_kept() {
        let call = |known| Stmt::Act {
            action: 0,
            pre: Abs {
                bottom: false,
                known,
                value: 0,
            },
            post: Abs::BOTTOM,
        };
        let mut seeds = vec![
            paused(vec![call(1)]),
            paused(vec![call(2)]),
            paused(vec![call(1)]),
            (paused(vec![]).0, None),
            paused(vec![call(2)]),
        ];
        share_conditions(&mut seeds);
        let c = |i: usize| seeds[i].1.as_ref().unwrap().conditions.clone();
        assert!(Arc::ptr_eq(&c(0), &c(2)));
        assert!(Arc::ptr_eq(&c(1), &c(4)));
        assert!(!Arc::ptr_eq(&c(0), &c(1)));
        assert_eq!(*c(1), vec![call(2)]);
    }
}
