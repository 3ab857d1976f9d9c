//! Partial programs as the synthesizer builds them: skill calls carrying their inferred pre- and
//! postconditions, loops, branches and holes; the abstract domain of conjunctions of predicate
//! literals; and the printing of a finished program as annotated ReGuS.

use crate::domain::Id;
use crate::ir::Args;

/// A conjunction of predicate literals over at most 64 predicate instances, or `false` (⊥, the
/// condition of a statement that never ran). `known` has a bit per literal present, `value` its sign.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Abs {
    pub bottom: bool,
    pub known: u64,
    pub value: u64,
}

impl Abs {
    pub const BOTTOM: Abs = Abs {
        bottom: true,
        known: 0,
        value: 0,
    };

    /// α(σ): every instance, with its truth value in `state` (a bit per instance).
    pub fn of_state(state: u64, n: usize) -> Abs {
        let all = if n >= 64 { u64::MAX } else { (1u64 << n) - 1 };
        Abs {
            bottom: false,
            known: all,
            value: state & all,
        }
    }

    /// The join: the literals on which both agree (⊥ is the unit).
    pub fn join(self, other: Abs) -> Abs {
        if self.bottom {
            return other;
        }
        if other.bottom {
            return self;
        }
        let known = self.known & other.known & !(self.value ^ other.value);
        Abs {
            bottom: false,
            known,
            value: self.value & known,
        }
    }

    /// Does the state (a bit per instance) satisfy this condition? ⊥ admits no state.
    /// Make the instances of `mask` unknown.
    pub fn forget(&mut self, mask: u64) {
        self.known &= !mask;
        self.value &= !mask;
    }

    pub fn admits(self, state: u64) -> bool {
        !self.bottom && (state ^ self.value) & self.known == 0
    }

    /// `self ⇒ other`: every literal of `other` is in `self` (⊥ implies everything).
    pub fn implies(self, other: Abs) -> bool {
        if self.bottom {
            return true;
        }
        if other.bottom {
            return false;
        }
        other.known & !self.known == 0 && (self.value ^ other.value) & other.known == 0
    }
}

/// A literal: predicate instance `inst`, negated or not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Lit {
    pub inst: u16,
    pub negated: bool,
}

impl Lit {
    /// `true` as a loop condition (`while (true)`: the artifact's `WHILE(all_true)`), which no
    /// instance is; `negated` is always false.
    pub const TRUE: Lit = Lit {
        inst: u16::MAX,
        negated: false,
    };

    pub fn holds(self, state: u64) -> bool {
        if self.inst == Lit::TRUE.inst {
            return !self.negated;
        }
        ((state >> self.inst) & 1 == 1) != self.negated
    }
}

/// Every literal over `n` predicate instances: each instance, then its negation.
pub fn literals(n: usize) -> Vec<Lit> {
    (0..n as u16)
        .flat_map(|inst| {
            [
                Lit {
                    inst,
                    negated: false,
                },
                Lit {
                    inst,
                    negated: true,
                },
            ]
        })
        .collect()
}

/// What a hole will become.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum HoleKind {
    /// A block hole `??C` of the sketch.
    Block,
    /// The open end of a branch inserted at a breakpoint: it closes by merging (IF-MERGE).
    Branch,
    /// A hole that becomes exactly one skill call (the artifact's `set_unit` sketches).
    Unit,
}

/// A statement of a partial program.
#[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Stmt {
    /// A skill applied to objects (an index into the completer's action table), with its inferred
    /// precondition and postcondition.
    Act {
        action: u16,
        pre: Abs,
        post: Abs,
    },
    While {
        cond: Lit,
        body: Vec<Stmt>,
    },
    If {
        cond: Lit,
        then: Vec<Stmt>,
        otherwise: Vec<Stmt>,
    },
    Hole(HoleKind),
}

/// `clone_from` reuses the blocks of a program of the same shape: the completer copies a candidate
/// once per search seed into one buffer (see `Search::run_candidate`), without allocating.
impl Clone for Stmt {
    fn clone(&self) -> Self {
        match self {
            Stmt::Act { action, pre, post } => Stmt::Act {
                action: *action,
                pre: *pre,
                post: *post,
            },
            Stmt::While { cond, body } => Stmt::While {
                cond: *cond,
                body: body.clone(),
            },
            Stmt::If {
                cond,
                then,
                otherwise,
            } => Stmt::If {
                cond: *cond,
                then: then.clone(),
                otherwise: otherwise.clone(),
            },
            Stmt::Hole(kind) => Stmt::Hole(*kind),
        }
    }

    fn clone_from(&mut self, source: &Self) {
        match (self, source) {
            (Stmt::While { cond, body }, Stmt::While { cond: c, body: b }) => {
                *cond = *c;
                body.clone_from(b);
            }
            (
                Stmt::If {
                    cond,
                    then,
                    otherwise,
                },
                Stmt::If {
                    cond: c,
                    then: t,
                    otherwise: o,
                },
            ) => {
                *cond = *c;
                then.clone_from(t);
                otherwise.clone_from(o);
            }
            (this, source) => *this = source.clone(),
        }
    }
}

/// One application of a skill to objects, or a call of a library procedure (a curriculum skill):
/// what `Act::action` indexes.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub skill: Id,
    pub args: Args,
    /// As written in ReGuS: `pickUp(marker)`, `get(key)`.
    pub text: String,
    /// The skill's or procedure's name, for the "do not undo the previous action" rule.
    pub name: String,
    /// For a procedure call: the compiled call, run by the interpreter as one action.
    pub call: Option<Callee>,
    /// Its pre- and postcondition are never inferred but stay `true`: it admits every state
    /// (never a breakpoint) and every branch's call of it merges with the main path's. The
    /// artifact's Fetch `idle` (`expand_actions` gives every `idle` it inserts all-DNC states).
    pub unconditioned: bool,
}

/// A compiled call of a library procedure (`get(key);` with its module imported), which the
/// synthesizer runs as one action: with the caller's fuel, without condition checks inside, and a
/// `return` in it ends the call only.
#[derive(Clone)]
pub struct Callee(pub std::sync::Arc<crate::ir::Program>);

impl PartialEq for Callee {
    fn eq(&self, other: &Callee) -> bool {
        std::sync::Arc::ptr_eq(&self.0, &other.0)
    }
}

impl std::fmt::Debug for Callee {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Callee(..)")
    }
}

/// The number of skill calls (the structural cost; control structures cost nothing).
pub fn actions(block: &[Stmt]) -> usize {
    block
        .iter()
        .map(|s| match s {
            Stmt::Act { .. } => 1,
            Stmt::While { body, .. } => actions(body),
            Stmt::If {
                then, otherwise, ..
            } => actions(then) + actions(otherwise),
            Stmt::Hole(_) => 0,
        })
        .sum()
}

/// The number of loops and branches.
pub fn structures(block: &[Stmt]) -> usize {
    block
        .iter()
        .map(|s| match s {
            Stmt::While { body, .. } => 1 + structures(body),
            Stmt::If {
                then, otherwise, ..
            } => 1 + structures(then) + structures(otherwise),
            _ => 0,
        })
        .sum()
}

/// A path to a statement: for every enclosing compound statement, its index in its block and which
/// of its blocks (0: the loop body or the `then` branch, 1: the `else` branch); then the index in the
/// innermost block.
pub type Path = Vec<(u16, u8)>;

/// The block a path leads into (all but its last step), and the index there.
pub fn block_at<'a>(
    prog: &'a mut Vec<Stmt>,
    path: &[(u16, u8)],
) -> Option<(&'a mut Vec<Stmt>, usize)> {
    let (&(last, _), outer) = path.split_last()?;
    let mut block = prog;
    for &(i, which) in outer {
        block = match block.get_mut(i as usize)? {
            Stmt::While { body, .. } => body,
            Stmt::If {
                then, otherwise, ..
            } => {
                if which == 0 {
                    then
                } else {
                    otherwise
                }
            }
            _ => return None,
        };
    }
    Some((block, last as usize))
}

/// The exit conditions of the loops enclosing the statement at `path`, as the instances they
/// wait for, a bit each: `while (not p) { .. }` ends when `p` holds. (A loop on a positive
/// literal waits for its instance to be false, which no skill is known to make true.)
pub fn loop_exits(prog: &[Stmt], path: &[(u16, u8)]) -> u64 {
    let mut exits = 0;
    let mut block = prog;
    for &(i, which) in path.split_last().map_or(&[][..], |(_, outer)| outer) {
        block = match block.get(i as usize) {
            Some(Stmt::While { cond, body }) => {
                if cond.negated {
                    exits |= 1 << cond.inst;
                }
                body
            }
            Some(Stmt::If {
                then, otherwise, ..
            }) => {
                if which == 0 {
                    then
                } else {
                    otherwise
                }
            }
            _ => break,
        };
    }
    exits
}

/// The statement a path leads to.
pub fn stmt_at<'a>(prog: &'a mut Vec<Stmt>, path: &[(u16, u8)]) -> Option<&'a mut Stmt> {
    let (block, i) = block_at(prog, path)?;
    block.get_mut(i)
}

/// Remove every hole: a finished program's holes were never reached. A loop left with an empty body
/// was never entered on the search seeds (entering it would have reached its hole), so it goes too,
/// rather than spin on an unseen state; so does a branch left empty on both sides.
/// The same program up to its inferred conditions.
pub fn same_shape(a: &[Stmt], b: &[Stmt]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| match (x, y) {
            (Stmt::Act { action: p, .. }, Stmt::Act { action: q, .. }) => p == q,
            (Stmt::While { cond: c, body: x }, Stmt::While { cond: d, body: y }) => {
                c == d && same_shape(x, y)
            }
            (
                Stmt::If {
                    cond: c,
                    then: t,
                    otherwise: o,
                },
                Stmt::If {
                    cond: d,
                    then: u,
                    otherwise: e,
                },
            ) => c == d && same_shape(t, u) && same_shape(o, e),
            (Stmt::Hole(h), Stmt::Hole(k)) => h == k,
            _ => false,
        })
}

pub fn strip_holes(block: &mut Vec<Stmt>) {
    block.retain(|s| !matches!(s, Stmt::Hole(_)));
    for s in block.iter_mut() {
        match s {
            Stmt::While { body, .. } => strip_holes(body),
            Stmt::If {
                then, otherwise, ..
            } => {
                strip_holes(then);
                strip_holes(otherwise);
            }
            _ => {}
        }
    }
    block.retain(|s| match s {
        Stmt::While { body, .. } => !body.is_empty(),
        Stmt::If {
            then, otherwise, ..
        } => !(then.is_empty() && otherwise.is_empty()),
        _ => true,
    });
}

/// Printing context: names of the predicate instances and actions.
pub struct Names<'a> {
    pub instances: &'a [String],
    pub actions: &'a [Action],
}

impl Names<'_> {
    fn lit(&self, l: Lit) -> String {
        if l.inst == Lit::TRUE.inst {
            return if l.negated { "false" } else { "true" }.to_string();
        }
        let name = self
            .instances
            .get(l.inst as usize)
            .map_or("?", String::as_str);
        if l.negated {
            format!("not {name}")
        } else {
            name.to_string()
        }
    }

    /// A condition as ReGuS text: `true`, `false`, or literals joined by `and`.
    pub fn abs(&self, a: Abs) -> String {
        if a.bottom {
            return "false".into();
        }
        let lits: Vec<String> = (0..self.instances.len())
            .filter(|i| a.known >> i & 1 == 1)
            .map(|i| {
                self.lit(Lit {
                    inst: i as u16,
                    negated: a.value >> i & 1 == 0,
                })
            })
            .collect();
        if lits.is_empty() {
            "true".into()
        } else {
            lits.join(" and ")
        }
    }

    /// The program as ReGuS source (not yet formatted); with `annotate`, every skill call carries its
    /// `@pre`/`@post`.
    pub fn source(&self, block: &[Stmt], annotate: bool) -> String {
        let mut out = String::new();
        self.block(block, annotate, &mut out);
        out
    }

    fn block(&self, block: &[Stmt], annotate: bool, out: &mut String) {
        for s in block {
            match s {
                Stmt::Act { action, pre, post } => {
                    if annotate {
                        out.push_str(&format!(
                            "@pre({}) @post({}) ",
                            self.abs(*pre),
                            self.abs(*post)
                        ));
                    }
                    let text = self
                        .actions
                        .get(*action as usize)
                        .map_or("?", |a| a.text.as_str());
                    out.push_str(text);
                    out.push_str(";\n");
                }
                Stmt::While { cond, body } => {
                    out.push_str(&format!("while ({}) {{\n", self.lit(*cond)));
                    self.block(body, annotate, out);
                    out.push_str("}\n");
                }
                Stmt::If {
                    cond,
                    then,
                    otherwise,
                } => {
                    // `if (c) {} else { S }` reads better as `if (not c) { S }`.
                    if then.is_empty() && !otherwise.is_empty() {
                        let flipped = Lit {
                            negated: !cond.negated,
                            ..*cond
                        };
                        out.push_str(&format!("if ({}) {{\n", self.lit(flipped)));
                        self.block(otherwise, annotate, out);
                        out.push_str("}\n");
                        continue;
                    }
                    out.push_str(&format!("if ({}) {{\n", self.lit(*cond)));
                    self.block(then, annotate, out);
                    if otherwise.is_empty() {
                        out.push_str("}\n");
                    } else {
                        out.push_str("} else {\n");
                        self.block(otherwise, annotate, out);
                        out.push_str("}\n");
                    }
                }
                Stmt::Hole(_) => out.push_str("??\n"),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_abstract_domain() {
        let a = Abs::of_state(0b1011, 4);
        let b = Abs::of_state(0b0011, 4);
        let j = a.join(b);
        assert_eq!((j.known, j.value), (0b0111, 0b0011));
        assert!(j.admits(0b0011) && j.admits(0b1011) && !j.admits(0b0001));
        assert!(a.implies(j) && !j.implies(a));
        assert!(Abs::BOTTOM.implies(a) && !a.implies(Abs::BOTTOM));
        assert_eq!(Abs::BOTTOM.join(a), a);
        assert!(!Abs::BOTTOM.admits(0));
        let l = Lit {
            inst: 3,
            negated: true,
        };
        assert!(l.holds(0b0011) && !l.holds(0b1000));
    }

    #[test]
    fn stripping_holes_drops_loops_that_never_ran() {
        let act = Stmt::Act {
            action: 0,
            pre: Abs::BOTTOM,
            post: Abs::BOTTOM,
        };
        let lit = Lit {
            inst: 0,
            negated: false,
        };
        let mut p = vec![
            Stmt::While {
                cond: lit,
                body: vec![Stmt::Hole(HoleKind::Block)],
            },
            act.clone(),
            Stmt::While {
                cond: lit,
                body: vec![act.clone(), Stmt::Hole(HoleKind::Block)],
            },
            Stmt::If {
                cond: lit,
                then: vec![Stmt::Hole(HoleKind::Branch)],
                otherwise: vec![],
            },
            Stmt::Hole(HoleKind::Block),
        ];
        strip_holes(&mut p);
        assert_eq!(
            p,
            vec![
                act.clone(),
                Stmt::While {
                    cond: lit,
                    body: vec![act]
                }
            ]
        );
    }
}
