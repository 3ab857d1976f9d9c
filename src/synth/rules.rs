//! The synthesis rules of the paper's Fig. 10 that rewrite a partial program, each under its own
//! name. The rules that only run a program live in [`super::exec`]: ACTION-HOARE
//! ([`action_hoare`], called by EXEC before and after every skill call), COMPOUND-HOARE, COMP1/2 and
//! WHILE-SKETCH1/2 (the structure of `exec::Machine`: a hole or a breakpoint anywhere stops the
//! whole run, inside a loop's first iteration or a later one). The completer
//! ([`super::complete`]) decides when each rule below applies:
//!
//! - at a **breakpoint** (a skill call meets a state its precondition does not admit):
//!   [`if_erase`] and [`action_lazybranch`] give the children;
//! - when a **branch** opened by ACTION-LAZYBRANCH has received a skill: [`if_merge`] closes it at
//!   a merge point, or reports IF-MERGE-FAIL (`None`): the branch cannot end there, so the only
//!   children are longer branches.

use super::prog::{self, Abs, HoleKind, Lit, Path, Stmt};

/// ACTION-HOARE: widen a skill call's precondition with the state before it (`before`) and its
/// postcondition with the state after it (`after`), both a bit per predicate instance. A call
/// that never ran has `⊥` for both.
pub fn action_hoare(pre: &mut Abs, post: &mut Abs, before: u64, after: u64, n: usize) {
    *pre = pre.join(Abs::of_state(before, n));
    *post = post.join(Abs::of_state(after, n));
}

/// The literals ACTION-LAZYBRANCH may guard a new branch with: those that hold in `state` but are
/// contradicted by the call's precondition `pre` (so the branch is taken in the new state and not
/// in the states seen so far).
pub fn branch_literals(pre: Abs, state: u64, n: usize) -> Vec<Lit> {
    (0..n as u16)
        .filter(|&inst| {
            let bit = 1u64 << inst;
            pre.known & bit != 0 && (pre.value ^ state) & bit != 0
        })
        .map(|inst| Lit {
            inst,
            negated: state & (1u64 << inst) == 0,
        })
        .collect()
}

/// What a branch opened by ACTION-LAZYBRANCH looks like.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Shape {
    /// `if (ℓ) { a; ?? }`, the hole a [`HoleKind::Branch`] that ends only through IF-MERGE (the
    /// paper's rule, and the artifact's Karel, MiniGrid, Highway and Fetch completers).
    #[default]
    Plain,
    /// `if (ℓ) { a; while (ℓ) { ?? } ?? }`, and `if (ℓ) { while (ℓ) { ?? } ?? }` once per
    /// literal: the branch goes on doing what it started for as long as its condition holds.
    /// This is the artifact's Ant completer (`search_karel_new_while.py`, whose `get_specific_if`
    /// builds every new branch so; the AntU log's candidates have this shape). Both holes are
    /// block holes: the loop's body closes as any loop body does, the hole after the loop may
    /// close at once, so the branch needs no merge point.
    Loop,
}

impl Shape {
    /// [`Shape::Loop`] when `on`, else [`Shape::Plain`].
    pub fn looping(on: bool) -> Shape {
        if on {
            Shape::Loop
        } else {
            Shape::Plain
        }
    }
}

/// ACTION-LAZYBRANCH: before the call at `path`, `if (ℓ) { a; ?? }` for every literal ℓ of
/// [`branch_literals`] and every action `a` in `actions` other than the call's own (that one is
/// IF-ERASE). The branch's hole is a [`HoleKind::Branch`]: it ends only through IF-MERGE. With
/// [`Shape::Loop`], the branches have that shape instead.
pub fn action_lazybranch(
    prog: &[Stmt],
    path: &Path,
    state: u64,
    n: usize,
    actions: &[u16],
    shape: Shape,
) -> Vec<Vec<Stmt>> {
    let mut base = prog.to_vec();
    let Some(Stmt::Act { action: at, .. }) = prog::stmt_at(&mut base, path).cloned() else {
        return Vec::new();
    };
    let others: Vec<u16> = actions.iter().copied().filter(|&a| a != at).collect();
    action_lazybranch_at(prog, path, path, state, n, &others, shape)
}

/// Where else ACTION-LAZYBRANCH may put the branch for the call at `path` (the artifact's case 1:
/// "or before any run of IFs that precedes it"): before each `if` of the run right before the
/// call, and, when only `if`s precede the call in a branch, before that branch's `if` and the run
/// before it, up to the enclosing loop body. Nearest first; the call's own place is not listed.
pub fn lazybranch_points(prog: &[Stmt], path: &Path) -> Vec<Path> {
    let mut out = Vec::new();
    let mut probe = prog.to_vec();
    let mut at = path.clone();
    while let Some(&(i, _)) = at.last() {
        let parent = at[..at.len() - 1].to_vec();
        let Some((block, _)) = prog::block_at(&mut probe, &at) else {
            break;
        };
        let mut j = i as usize;
        while j > 0 && matches!(block.get(j - 1), Some(Stmt::If { .. })) {
            j -= 1;
            let mut p = parent.clone();
            p.push((j as u16, 0));
            out.push(p);
        }
        // Only `if`s before it in a branch: the branch's `if` is the next place up.
        if j > 0 || parent.is_empty() {
            break;
        }
        let Some(Stmt::If { .. }) = prog::stmt_at(&mut probe, &parent) else {
            break;
        };
        let (k, _) = parent[parent.len() - 1];
        let mut up = parent[..parent.len() - 1].to_vec();
        up.push((k, 0));
        out.push(up.clone());
        at = up;
    }
    out
}

/// ACTION-LAZYBRANCH at the place `at` (the call's own, or one of [`lazybranch_points`]):
/// `if (ℓ) { a; ?? }` for every literal ℓ of the breakpoint at the call on `path` and every
/// action `a` of `actions`, in the given [`Shape`].
pub fn action_lazybranch_at(
    prog: &[Stmt],
    path: &Path,
    at: &Path,
    state: u64,
    n: usize,
    actions: &[u16],
    shape: Shape,
) -> Vec<Vec<Stmt>> {
    let mut base = prog.to_vec();
    let Some(Stmt::Act { pre, .. }) = prog::stmt_at(&mut base, path).cloned() else {
        return Vec::new();
    };
    let call = |a: u16| Stmt::Act {
        action: a,
        pre: Abs::BOTTOM,
        post: Abs::BOTTOM,
    };
    let mut out = Vec::new();
    for lit in branch_literals(pre, state, n) {
        // `while (ℓ) { ?? } ??`: how a branch of the loop shape goes on after its first call.
        let goes_on = || {
            vec![
                Stmt::While {
                    cond: lit,
                    body: vec![Stmt::Hole(HoleKind::Block)],
                },
                Stmt::Hole(HoleKind::Block),
            ]
        };
        let mut bodies: Vec<Vec<Stmt>> = actions
            .iter()
            .map(|&a| match shape {
                Shape::Plain => vec![call(a), Stmt::Hole(HoleKind::Branch)],
                Shape::Loop => std::iter::once(call(a)).chain(goes_on()).collect(),
            })
            .collect();
        if shape == Shape::Loop {
            bodies.push(goes_on());
        }
        for then in bodies {
            let mut child = prog.to_vec();
            if let Some((block, i)) = prog::block_at(&mut child, at) {
                block.insert(
                    i,
                    Stmt::If {
                        cond: lit,
                        then,
                        otherwise: Vec::new(),
                    },
                );
                out.push(child);
            }
        }
    }
    out
}

/// ACTION-LAZYBRANCH's `else` form (not the paper's rule, `Params::branch_else`): the call at
/// `path` becomes `if (ℓ) { a } else { c }` for every literal ℓ of [`branch_literals`] and every
/// action `a` of `actions` other than the call's own, so that the new state gets another skill
/// *instead of* the call. The paper's branch goes before the call and falls through to it, so a
/// branch can skip the call only through a merge point after it (IF-MERGE); a loop body that is
/// one decision (a reactive policy: highway's "if the front is blocked, brake, else ...") has
/// none. The branch is closed: each side is one call, and later breakpoints grow either side.
pub fn action_lazybranch_else(
    prog: &[Stmt],
    path: &Path,
    state: u64,
    n: usize,
    actions: &[u16],
) -> Vec<Vec<Stmt>> {
    let mut base = prog.to_vec();
    let Some(
        call @ Stmt::Act {
            action: at, pre, ..
        },
    ) = prog::stmt_at(&mut base, path).cloned()
    else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for lit in branch_literals(pre, state, n) {
        for &a in actions.iter().filter(|&&a| a != at) {
            let mut child = prog.to_vec();
            if let Some(slot) = prog::stmt_at(&mut child, path) {
                *slot = Stmt::If {
                    cond: lit,
                    then: vec![Stmt::Act {
                        action: a,
                        pre: Abs::BOTTOM,
                        post: Abs::BOTTOM,
                    }],
                    otherwise: vec![call.clone()],
                };
                out.push(child);
            }
        }
    }
    out
}

/// IF-ERASE: a branch before the call at `path` that would start with the same call is no branch
/// at all; the call's precondition is widened to admit `state` instead.
pub fn if_erase(prog: &[Stmt], path: &Path, state: u64, n: usize) -> Option<Vec<Stmt>> {
    let mut erased = prog.to_vec();
    match prog::stmt_at(&mut erased, path) {
        Some(Stmt::Act { pre, .. }) => {
            *pre = pre.join(Abs::of_state(state, n));
            Some(erased)
        }
        _ => None,
    }
}

/// IF-MERGE: the branch whose open end is at `hole` ends in a skill call `s`; find the first later
/// call of the same skill on the main path whose postcondition `s`'s implies. Then the branch
/// closes there: `if (b) { S1 } else { S2 before the merge point }`, the merged call (its
/// precondition joined with `s`'s), the rest. With `beyond`, where the block has no merge point
/// and is itself a branch, the main path goes on after it ([`after_block`]): if the call there is
/// a merge point, the whole rest of the block becomes the `else`. `None` is IF-MERGE-FAIL: no merge point, so
/// the branch may not end here.
pub fn if_merge(prog: &[Stmt], hole: &Path, beyond: bool) -> Option<Vec<Stmt>> {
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
    let merges = |s: &Stmt| match s {
        Stmt::Act { action, post, .. } => *action == last_action && last_post.implies(*post),
        _ => false,
    };
    let rest = &block[if_index + 1..];
    let Some(j) = rest.iter().position(merges) else {
        // No merge point in the block: the main path goes on after the enclosing `if`s.
        if !beyond {
            return None;
        }
        let after = after_block(prog, if_path)?;
        let mut probe = prog.to_vec();
        if !prog::stmt_at(&mut probe, &after).is_some_and(|s| merges(s)) {
            return None;
        }
        then.pop();
        let otherwise = block.split_off(if_index + 1);
        block[if_index] = Stmt::If {
            cond,
            then,
            otherwise,
        };
        if let Some(Stmt::Act { pre, .. }) = prog::stmt_at(&mut out, &after) {
            *pre = pre.join(last_pre);
        }
        return Some(out);
    };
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

/// Where the main path goes on after the block that holds the statement at `at`, when that block
/// is a branch: the statement after the enclosing `if`, or, if that `if` ends its own block
/// (a branch too), after the `if` enclosing it, and so on. `None` at the top level or at the end
/// of a loop's body (the path goes back to the loop's condition). The artifact gets the same
/// effect from the hidden copy of the merged call (`HIDE_ACTION`) that case 2 leaves at the end
/// of both sides of a new `IF … ELSE`: a later branch in one of them can merge with it.
fn after_block(prog: &[Stmt], at: &[(u16, u8)]) -> Option<Path> {
    let mut probe = prog.to_vec();
    let mut at = at.to_vec();
    loop {
        let (_, outer) = at.split_last()?;
        let (&(k, _), _) = outer.split_last()?;
        if !matches!(prog::stmt_at(&mut probe, outer), Some(Stmt::If { .. })) {
            return None;
        }
        let mut next = outer.to_vec();
        if let Some(last) = next.last_mut() {
            *last = (k + 1, 0);
        }
        if prog::stmt_at(&mut probe, &next).is_some() {
            return Some(next);
        }
        at = outer.to_vec();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::prog::Lit;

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
    fn a_branch_may_go_before_the_ifs_that_precede_the_call_up_to_the_loop_body() {
        let general = Abs {
            bottom: false,
            known: 0,
            value: 0,
        };
        let branch = |body: Vec<Stmt>| Stmt::If {
            cond: COND,
            then: body,
            otherwise: vec![],
        };
        // while (c) { if (a) { turnLeft } if (b) { put } move }: the breakpoint is `put`.
        let prog = vec![Stmt::While {
            cond: COND,
            body: vec![
                branch(vec![act(1, general)]),
                branch(vec![act(4, general)]),
                act(0, general),
            ],
        }];
        let call = vec![(0, 0), (1, 0), (0, 0)];
        assert_eq!(
            lazybranch_points(&prog, &call),
            vec![vec![(0, 0), (1, 0)], vec![(0, 0), (0, 0)]]
        );
        // A skill before the call in its branch: only the call's own place.
        let prog = vec![Stmt::While {
            cond: COND,
            body: vec![branch(vec![act(1, general), act(4, general)])],
        }];
        assert!(lazybranch_points(&prog, &vec![(0, 0), (0, 0), (1, 0)]).is_empty());
        // The branch goes in at the place asked for, guarded by the breakpoint's literals.
        let prog = vec![
            branch(vec![act(1, general)]),
            Stmt::Act {
                action: 4,
                pre: Abs::of_state(0b00, 2),
                post: general,
            },
        ];
        let kids = action_lazybranch_at(
            &prog,
            &vec![(1, 0)],
            &vec![(0, 0)],
            0b01,
            2,
            &[2],
            Shape::Plain,
        );
        assert_eq!(kids.len(), 1);
        assert!(matches!(&kids[0][0], Stmt::If { cond, then, .. }
            if cond.inst == 0 && !cond.negated && then.len() == 2));
    }

    #[test]
    fn a_loop_shaped_branch_goes_on_while_its_condition_holds() {
        // `move` (action 0) met state 0b01 where its precondition says p0 is false.
        let prog = vec![Stmt::Act {
            action: 0,
            pre: Abs::of_state(0b00, 2),
            post: Abs::BOTTOM,
        }];
        let at = vec![(0, 0)];
        let kids = action_lazybranch(&prog, &at, 0b01, 2, &[2, 0, 1], Shape::Loop);
        // One literal (p0), the two other actions and the branch that starts with the loop.
        assert_eq!(kids.len(), 3);
        let lit = Lit {
            inst: 0,
            negated: false,
        };
        let goes_on = vec![
            Stmt::While {
                cond: lit,
                body: vec![Stmt::Hole(HoleKind::Block)],
            },
            Stmt::Hole(HoleKind::Block),
        ];
        let call = |a| Stmt::Act {
            action: a,
            pre: Abs::BOTTOM,
            post: Abs::BOTTOM,
        };
        let then: Vec<Vec<Stmt>> = kids
            .iter()
            .map(|k| match &k[0] {
                Stmt::If {
                    cond,
                    then,
                    otherwise,
                } if *cond == lit && otherwise.is_empty() => then.clone(),
                other => panic!("not a branch on p0: {other:?}"),
            })
            .collect();
        let with = |a| {
            std::iter::once(call(a))
                .chain(goes_on.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(then, vec![with(2), with(1), goes_on.clone()]);
        // The call itself stays after the branch.
        assert!(kids.iter().all(|k| k.len() == 2 && k[1] == prog[0]));
        // The plain shape: `if (p0) { a; ?? }`, the hole one that only IF-MERGE ends.
        let plain = action_lazybranch(&prog, &at, 0b01, 2, &[2, 0, 1], Shape::Plain);
        assert_eq!(plain.len(), 2);
        assert!(plain.iter().all(|k| matches!(&k[0], Stmt::If { then, .. }
            if then.len() == 2 && then[1] == Stmt::Hole(HoleKind::Branch))));
    }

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
        let merged = if_merge(&prog, &vec![(0, 0), (3, 0)], false).expect("a merge point");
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
    fn a_branch_may_merge_after_its_enclosing_branch() {
        let general = Abs {
            bottom: false,
            known: 0,
            value: 0,
        };
        let inner = Lit {
            inst: 1,
            negated: false,
        };
        // if (not p0) { if (p1) { turnLeft; idle; ?? } move } else { turnRight } idle
        let prog = |outer_loop: bool| {
            let then = vec![
                Stmt::If {
                    cond: inner,
                    then: vec![
                        act(2, general),
                        act(4, general),
                        Stmt::Hole(HoleKind::Branch),
                    ],
                    otherwise: vec![],
                },
                act(0, general),
            ];
            let outer = if outer_loop {
                Stmt::While {
                    cond: COND,
                    body: then,
                }
            } else {
                Stmt::If {
                    cond: COND,
                    then,
                    otherwise: vec![act(3, general)],
                }
            };
            vec![outer, act(4, general)]
        };
        let hole = vec![(0, 0), (0, 0), (2, 0)];
        assert_eq!(if_merge(&prog(false), &hole, false), None);
        let merged = if_merge(&prog(false), &hole, true).expect("`idle` after the branch");
        assert_eq!(
            merged,
            vec![
                Stmt::If {
                    cond: COND,
                    then: vec![Stmt::If {
                        cond: inner,
                        then: vec![act(2, general)],
                        otherwise: vec![act(0, general)],
                    }],
                    otherwise: vec![act(3, general)],
                },
                act(4, general),
            ]
        );
        // After a loop's body the path goes back to the loop's condition: no merge there.
        assert_eq!(if_merge(&prog(true), &hole, true), None);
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
        assert_eq!(if_merge(&prog, &vec![(0, 0), (1, 0)], false), None);
        // Nor when the later call is of another skill.
        let prog = vec![
            Stmt::If {
                cond: COND,
                then: vec![act(0, a), Stmt::Hole(HoleKind::Branch)],
                otherwise: vec![],
            },
            act(1, a),
        ];
        assert_eq!(if_merge(&prog, &vec![(0, 0), (1, 0)], false), None);
    }
}
