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
    Hole {
        path: Path,
        kind: HoleKind,
        closes_loop: bool,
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
}

/// The predicate instances and actions a program is made of.
pub struct Table<'a> {
    pub instances: &'a [(Id, Args)],
    pub actions: &'a [Action],
}

impl Table<'_> {
    /// α(σ) as a bit per predicate instance.
    pub fn state<D: Domain + ?Sized>(&self, d: &D) -> u64 {
        let mut bits = 0u64;
        let mut buf = [0 as Id; MAX_ARGS];
        for (i, (pred, args)) in self.instances.iter().enumerate() {
            if d.predicate(*pred, args.resolve(&[], &mut buf)) {
                bits |= 1 << i;
            }
        }
        bits
    }

    fn lit<D: Domain + ?Sized>(&self, d: &D, l: Lit) -> bool {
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

/// Guards against loops that cost no fuel.
const MAX_ITERATIONS: u64 = 1_000_000;

struct Machine<'t, 'a, D: ?Sized> {
    table: &'t Table<'a>,
    domain: &'t mut D,
    mode: Mode,
    reward: f64,
    skills: u64,
    iterations: u64,
    /// Enclosing loops: their condition and the agent's position when the loop was entered.
    loops: Vec<(Lit, u64)>,
}

enum Flow {
    Normal,
    Stop(Stop),
}

/// Run `prog` in `domain` (already reset), treating inferred conditions as `mode` says.
pub fn run<D: Domain + ?Sized>(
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
    }
}

impl<D: Domain + ?Sized> Machine<'_, '_, D> {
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
                    let state = self.table.state(self.domain);
                    // ACTION-LAZYBRANCH applies here: the completer inserts the branch.
                    if self.mode == Mode::Infer && !pre.bottom && !pre.admits(state) {
                        return Flow::Stop(Stop::Breakpoint {
                            path: path.clone(),
                            state,
                        });
                    }
                    state
                };
                let mut buf = [0 as Id; MAX_ARGS];
                let r = self.domain.skill(a.skill, a.args.resolve(&[], &mut buf));
                self.reward += r;
                self.skills += 1;
                if self.mode != Mode::Forced {
                    let after = self.table.state(self.domain);
                    rules::action_hoare(pre, post, before, after, self.table.instances.len());
                }
                match self.domain.status() {
                    Some(t) => Flow::Stop(Stop::Done(t)),
                    None => Flow::Normal,
                }
            }
            Stmt::While { cond, body } => {
                let cond = *cond;
                self.loops.push((cond, self.domain.agent_position()));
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
                let closes_loop = self.loops.last().is_some_and(|&(cond, start)| {
                    self.domain.agent_position() != start && self.table.lit(self.domain, cond)
                });
                Flow::Stop(Stop::Hole {
                    path: path.clone(),
                    kind: *kind,
                    closes_loop,
                })
            }
        }
    }
}
