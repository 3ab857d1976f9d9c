//! The one trait every domain implements, and the static facts a domain declares.
//!
//! A domain's object types, objects, predicates and skills are declared in ReGuS, in a module under
//! `stdlib/` (for Karel: `stdlib/karel.regus`). The host binds each declared predicate, skill and object to
//! a small integer id: its position in the [`DomainInfo`] name lists. The checker verifies that the module
//! and the host agree, and compiled programs carry host ids, so that the interpreter calls straight into
//! the domain without looking anything up.
//!
//! **Architecture invariant:** the interpreter (`eval`) only ever talks to a domain through [`Domain`]; it
//! never knows which domain it runs.

use serde::Serialize;
use std::fmt;

/// A host id of a predicate, skill or object (its index in the [`DomainInfo`] lists).
pub type Id = u16;

/// What a domain tells the checker and the CLI about itself.
#[derive(Debug)]
pub struct DomainInfo {
    /// The name used by `--env` and `import`.
    pub name: &'static str,
    /// The declaration module's source (`stdlib/<name>.regus`).
    pub module: &'static str,
    /// Predicate names; a predicate's host id is its index here.
    pub predicates: &'static [&'static str],
    /// Skill names; a skill's host id is its index here.
    pub skills: &'static [&'static str],
    /// Object names; an object's host id is its index here.
    pub objects: &'static [&'static str],
    /// The task names `--task` accepts.
    pub tasks: &'static [&'static str],
    /// Names other systems use (LEAPS, the artifact's Python DSL), and what to write instead; offered as
    /// hints when a program uses one of them.
    pub aliases: &'static [(&'static str, &'static str)],
    /// Pairs of skills that undo each other; the synthesizer never puts one right after the other.
    pub inverse_skills: &'static [(&'static str, &'static str)],
    /// Skills after which a predicate on the same objects always holds (`put(marker)` makes
    /// `present(marker)` true): facts the synthesizer may use to keep a loop from ending itself.
    pub establishes: &'static [(&'static str, &'static str)],
}

impl DomainInfo {
    pub fn predicate_id(&self, name: &str) -> Option<Id> {
        position(self.predicates, name)
    }
    pub fn skill_id(&self, name: &str) -> Option<Id> {
        position(self.skills, name)
    }
    pub fn object_id(&self, name: &str) -> Option<Id> {
        position(self.objects, name)
    }
    /// What to write instead of a name from another system (`pickMarker` → `pickUp(marker)`).
    pub fn alias(&self, name: &str) -> Option<&'static str> {
        self.aliases
            .iter()
            .find(|(a, _)| *a == name)
            .map(|(_, to)| *to)
    }

    pub fn has_task(&self, name: &str) -> bool {
        self.tasks.contains(&name)
    }
}

fn position(list: &[&str], name: &str) -> Option<Id> {
    list.iter().position(|n| *n == name).map(|i| i as Id)
}

/// Why a run stopped (`terminated_by` in the CLI's JSON).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// The program's body ran to its end.
    End,
    /// A top-level `return`.
    Return,
    /// The domain's budget is spent.
    Fuel,
    /// The task's goal was reached.
    Goal,
    /// The task failed (Karel: a score of −1).
    Failure,
    /// An interpreter limit (`Limits`) was hit.
    Limit,
    /// The cancel hook asked to stop.
    Cancelled,
    /// `--check-annotations` found a violated `@pre`/`@post`.
    Annotation,
}

impl Termination {
    pub fn as_str(self) -> &'static str {
        match self {
            Termination::End => "end",
            Termination::Return => "return",
            Termination::Fuel => "fuel",
            Termination::Goal => "goal",
            Termination::Failure => "failure",
            Termination::Limit => "limit",
            Termination::Cancelled => "cancelled",
            Termination::Annotation => "annotation",
        }
    }
}

impl fmt::Display for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An environment the interpreter can run programs in.
///
/// The protocol, which is exactly what the interpreter does:
/// - before a skill runs and before a `while` enters an iteration, the interpreter asks [`Domain::status`];
///   `Some(t)` stops the run with `t` (the skill does not run, the loop does not enter);
/// - a skill is applied with [`Domain::skill`], which returns its reward (the interpreter adds them up, on
///   top of [`Domain::initial_reward`]); then `status` is asked again;
/// - every loop iteration that was entered ends with [`Domain::end_iteration`], also when its body was cut
///   short (a stop, a `return`), at every enclosing loop level. Domains that count iterations as fuel
///   (Karel) do it there;
/// - evaluating a predicate costs nothing and does not change the state.
pub trait Domain {
    /// An initial state that can be stored and exchanged (Karel: a world file's content).
    type State;

    fn info(&self) -> &'static DomainInfo;

    /// Start a new episode from the task's seeded initial-state distribution.
    fn reset_seed(&mut self, seed: u64);
    /// Start a new episode from a fixed initial state.
    fn reset_state(&mut self, state: &Self::State);

    /// Evaluate predicate `pred` on objects `args` (host ids, already type-checked).
    fn predicate(&self, pred: Id, args: &[Id]) -> bool;
    /// The values of `instances` as bits (bit `i`: `instances[i]` holds; at most 64): the
    /// synthesizer's abstract state, taken after every skill. By default each instance is
    /// evaluated with [`Domain::predicate`]; a domain whose predicates share work may override it
    /// with the same result.
    fn predicate_bits(&self, instances: &[(Id, crate::ir::Args)]) -> u64 {
        let mut bits = 0u64;
        let mut buf = [0 as Id; crate::ir::MAX_ARGS];
        let instances = instances.get(..64).unwrap_or(instances);
        for (i, (pred, args)) in instances.iter().enumerate() {
            if self.predicate(*pred, args.resolve(&[], &mut buf)) {
                bits |= 1 << i;
            }
        }
        bits
    }
    /// Apply skill `skill` to objects `args`; return the reward of this step.
    fn skill(&mut self, skill: Id, args: &[Id]) -> f64;

    /// `None` while the run may go on; otherwise why it must stop.
    fn status(&self) -> Option<Termination>;
    /// One loop iteration ended. It may count toward the fuel or a stall limit, but it changes
    /// no predicate's value: only `skill` does (the synthesizer reuses the abstract state after
    /// one skill as the state before the next).
    fn end_iteration(&mut self);
    /// The fuel counter reported as `steps`.
    fn steps(&self) -> u64;
    /// The reward a run reports when no skill ran (Karel: the score of the initial state).
    fn initial_reward(&self) -> f64 {
        0.0
    }
    /// The reward that counts as success (1.0 for every Karel task).
    fn goal_reward(&self) -> f64 {
        1.0
    }
    /// Whether a run that ended with `reward`, stopped by `terminated_by`, succeeded (`eval`'s
    /// success rate): by default, when it reached the goal reward.
    fn success(&self, reward: f64, _terminated_by: Termination) -> bool {
        reward >= self.goal_reward() - 1e-9
    }
    /// Stop runs (as `goal`) once the reward reaches `goal` instead of the task's goal: the
    /// synthesizer's sub-goals. Kept across resets. Domains without sub-goals may ignore it.
    fn set_goal(&mut self, _goal: f64) {}
    /// Stop runs (as `fuel`) after `skills` skills, if that comes before the task's own fuel;
    /// `None`: the task's fuel. The synthesizer's horizon curriculum (highway: 10, then 20, then
    /// the full 30). Kept across resets. Domains without one may ignore it.
    fn set_horizon(&mut self, _skills: Option<u64>) {}
    /// Where the agent is, as a number that changes when it moves (Karel: the hero's cell). The
    /// synthesizer uses it to tell whether a loop body has made progress; a domain without a notion
    /// of position may keep the default.
    fn agent_position(&self) -> u64 {
        0
    }
}
