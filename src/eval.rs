//! The reward-tracking interpreter: the big-step semantics of the paper's Fig. 9 over a checked
//! [`Program`], with the fuel protocol of [`Domain`].
//!
//! **Architecture invariants:** `eval` never prints and never allocates per step; it talks to the
//! environment only through [`Domain`], so it never knows which domain it runs.

use crate::domain::{Domain, Id, Termination};
use crate::ir::{Cond, Node, Program, MAX_ARGS};
use crate::span::Span;

/// Interpreter limits, on top of the domain's own fuel.
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    /// Stop (with `limit`) after this many skills.
    pub max_skills: u64,
    /// Stop (with `limit`) after this many loop iterations in all (guards domains whose fuel ignores
    /// loops against `while (true) { skip; }`).
    pub max_iterations: u64,
}

impl Default for Limits {
    fn default() -> Limits {
        Limits {
            max_skills: u64::MAX,
            max_iterations: 100_000_000,
        }
    }
}

/// A violated `@pre`/`@post` found with annotation checking on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Violation {
    /// The annotation's span.
    pub annotation: Span,
    /// The annotated statement's span.
    pub statement: Span,
    pub is_pre: bool,
}

/// What a run reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// The sum of the step rewards, on top of the domain's initial reward.
    pub reward: f64,
    /// The domain's fuel counter.
    pub steps: u64,
    pub terminated_by: Termination,
    /// How many skills ran.
    pub skills: u64,
    pub violation: Option<Violation>,
}

/// Watches a run: every skill that ran, and a chance to cancel. The default does nothing and costs
/// nothing.
pub trait Observer {
    /// A skill ran at `span` with `args` and earned `reward`.
    #[inline]
    fn on_skill(&mut self, _span: Span, _skill: Id, _args: &[Id], _reward: f64) {}
    /// Asked before every skill and loop iteration; `true` stops the run with `cancelled`.
    #[inline]
    fn cancel(&mut self) -> bool {
        false
    }
}

/// The observer that observes nothing.
pub struct Quiet;
impl Observer for Quiet {}

/// One step of a trace: the skill call's span, the skill, and its reward.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceStep {
    pub span: Span,
    pub skill: Id,
    pub args: Vec<Id>,
    pub reward: f64,
}

/// Records every step.
#[derive(Default)]
pub struct Trace {
    pub steps: Vec<TraceStep>,
}

impl Observer for Trace {
    fn on_skill(&mut self, span: Span, skill: Id, args: &[Id], reward: f64) {
        self.steps.push(TraceStep {
            span,
            skill,
            args: args.to_vec(),
            reward,
        });
    }
}

/// A cancel hook from a closure (polled before every skill and loop iteration).
pub struct CancelWith<F: FnMut() -> bool>(pub F);
impl<F: FnMut() -> bool> Observer for CancelWith<F> {
    fn cancel(&mut self) -> bool {
        (self.0)()
    }
}

enum Flow {
    Normal,
    Return,
    Stop(Termination),
}

struct Machine<'p, D: ?Sized, O: ?Sized> {
    program: &'p Program,
    domain: &'p mut D,
    observer: &'p mut O,
    limits: Limits,
    reward: f64,
    skills: u64,
    iterations: u64,
    violation: Option<Violation>,
}

/// Run `program` in `domain` (already reset) to its end or its stop.
pub fn run<D: Domain + ?Sized>(program: &Program, domain: &mut D, limits: Limits) -> Outcome {
    run_observed(program, domain, limits, &mut Quiet)
}

/// Run with an observer (trace, cancel hook).
pub fn run_observed<D: Domain + ?Sized, O: Observer + ?Sized>(
    program: &Program,
    domain: &mut D,
    limits: Limits,
    observer: &mut O,
) -> Outcome {
    let reward = domain.initial_reward();
    let mut m = Machine {
        program,
        domain,
        observer,
        limits,
        reward,
        skills: 0,
        iterations: 0,
        violation: None,
    };
    let terminated_by = match m.block(&program.body, &[]) {
        Flow::Normal => Termination::End,
        Flow::Return => Termination::Return,
        Flow::Stop(t) => t,
    };
    Outcome {
        reward: m.reward,
        steps: m.domain.steps(),
        terminated_by,
        skills: m.skills,
        violation: m.violation,
    }
}

impl<D: Domain + ?Sized, O: Observer + ?Sized> Machine<'_, D, O> {
    fn block(&mut self, nodes: &[Node], frame: &[Id]) -> Flow {
        for n in nodes {
            match self.node(n, frame) {
                Flow::Normal => {}
                other => return other,
            }
        }
        Flow::Normal
    }

    #[inline]
    fn may_go_on(&mut self) -> Option<Termination> {
        if let Some(t) = self.domain.status() {
            return Some(t);
        }
        if self.observer.cancel() {
            return Some(Termination::Cancelled);
        }
        None
    }

    fn node(&mut self, n: &Node, frame: &[Id]) -> Flow {
        match n {
            Node::Skill { id, args, span } => {
                if let Some(t) = self.may_go_on() {
                    return Flow::Stop(t);
                }
                if self.skills >= self.limits.max_skills {
                    return Flow::Stop(Termination::Limit);
                }
                let mut buf = [0 as Id; MAX_ARGS];
                let args = args.resolve(frame, &mut buf);
                let r = self.domain.skill(*id, args);
                self.reward += r;
                self.skills += 1;
                self.observer.on_skill(*span, *id, args, r);
                match self.domain.status() {
                    Some(t) => Flow::Stop(t),
                    None => Flow::Normal,
                }
            }
            Node::While { cond, body, .. } => loop {
                if let Some(t) = self.may_go_on() {
                    return Flow::Stop(t);
                }
                if self.iterations >= self.limits.max_iterations {
                    return Flow::Stop(Termination::Limit);
                }
                if !self.cond(cond, frame) {
                    return Flow::Normal;
                }
                self.iterations += 1;
                let flow = self.block(body, frame);
                self.domain.end_iteration();
                match flow {
                    Flow::Normal => {}
                    other => return other,
                }
            },
            Node::If {
                arms, otherwise, ..
            } => {
                for (c, body) in arms {
                    if self.cond(c, frame) {
                        return self.block(body, frame);
                    }
                }
                self.block(otherwise, frame)
            }
            Node::Call { proc, args, .. } => {
                let Some(p) = self.program.procs.get(*proc as usize) else {
                    return Flow::Normal;
                };
                let mut buf = [0 as Id; MAX_ARGS];
                let args = args.resolve(frame, &mut buf);
                let mut callee = [0 as Id; MAX_ARGS];
                callee[..args.len()].copy_from_slice(args);
                let n = args.len();
                match self.block(&p.body, &callee[..n]) {
                    Flow::Return | Flow::Normal => Flow::Normal,
                    stop => stop,
                }
            }
            Node::Skip { .. } | Node::Hole { .. } => Flow::Normal,
            Node::Return { .. } => Flow::Return,
            Node::Checked { pre, post, node } => {
                let span = node_span(node);
                for (c, at) in pre {
                    if !self.cond(c, frame) {
                        self.violation = Some(Violation {
                            annotation: *at,
                            statement: span,
                            is_pre: true,
                        });
                        return Flow::Stop(Termination::Annotation);
                    }
                }
                let flow = self.node(node, frame);
                if matches!(flow, Flow::Normal) {
                    for (c, at) in post {
                        if !self.cond(c, frame) {
                            self.violation = Some(Violation {
                                annotation: *at,
                                statement: span,
                                is_pre: false,
                            });
                            return Flow::Stop(Termination::Annotation);
                        }
                    }
                }
                flow
            }
        }
    }

    fn cond(&mut self, c: &Cond, frame: &[Id]) -> bool {
        match c {
            Cond::Pred { id, args } => {
                let mut buf = [0 as Id; MAX_ARGS];
                let args = args.resolve(frame, &mut buf);
                self.domain.predicate(*id, args)
            }
            Cond::Not(inner) => !self.cond(inner, frame),
            Cond::And(parts) => parts.iter().all(|p| self.cond(p, frame)),
            Cond::Or(parts) => parts.iter().any(|p| self.cond(p, frame)),
            Cond::Const(b) => *b,
        }
    }
}

fn node_span(n: &Node) -> Span {
    match n {
        Node::Skill { span, .. }
        | Node::Call { span, .. }
        | Node::While { span, .. }
        | Node::If { span, .. }
        | Node::Return { span }
        | Node::Skip { span }
        | Node::Hole { span, .. } => *span,
        Node::Checked { node, .. } => node_span(node),
    }
}
