//! The synthesis rules on the paper's own small cases (Figs. 11–15, FourCorners): a room, the
//! hero in the bottom-left corner facing east, and the partial programs of the figures.

use super::exec::{self, Mode, Stop, Table};
use super::prog::{self, Abs, HoleKind, Lit, Stmt};
use super::rules;
use super::Vocabulary;
use crate::domain::Domain;
use crate::domains::karel::{Karel, Task, World, KAREL};
use crate::session::Session;

fn vocab() -> Vocabulary {
    let mut s = Session::with_env("karel");
    let id = s.add_source("empty.regus", "");
    let decls = s.compile(id).program.expect("compiles").declarations;
    Vocabulary::new(&decls, &KAREL)
}

/// A 4 × 5 interior room; the hero in its bottom-left corner, facing east.
fn room() -> Karel {
    let mut w = World::new(6, 7);
    w.set_hero(4, 1, crate::domains::karel::Dir::East);
    let mut k = Karel::new(Task::FourCorners);
    k.reset_state(&w);
    k
}

fn inst(v: &Vocabulary, name: &str) -> u16 {
    v.instance_names
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no instance {name}: {:?}", v.instance_names)) as u16
}

fn action(v: &Vocabulary, text: &str) -> u16 {
    v.actions
        .iter()
        .position(|a| a.text == text)
        .unwrap_or_else(|| panic!("no action {text}")) as u16
}

fn act(a: u16) -> Stmt {
    Stmt::Act {
        action: a,
        pre: Abs::BOTTOM,
        post: Abs::BOTTOM,
    }
}

/// The program's text, one statement per line, without indentation.
fn source(v: &Vocabulary, p: &[Stmt], annotate: bool) -> String {
    v.names()
        .source(p, annotate)
        .lines()
        .map(|l| format!("{}\n", l.trim()))
        .collect()
}

/// Fig. 11: `while (not present(marker)) { move(); }; ??`.
fn fig11(v: &Vocabulary) -> Vec<Stmt> {
    vec![
        Stmt::While {
            cond: Lit {
                inst: inst(v, "present(marker)"),
                negated: true,
            },
            body: vec![act(action(v, "move()"))],
        },
        Stmt::Hole(HoleKind::Block),
    ]
}

fn run(v: &Vocabulary, p: &mut [Stmt]) -> exec::Run {
    let table = v.table();
    exec::run(p, &mut room(), &table, Mode::Infer)
}

fn move_conditions(p: &[Stmt]) -> (Abs, Abs) {
    match p {
        [Stmt::While { body, .. }, ..] => match body.last() {
            Some(Stmt::Act { pre, post, .. }) => (*pre, *post),
            other => panic!("not a call: {other:?}"),
        },
        other => panic!("not Fig. 11: {other:?}"),
    }
}

#[test]
fn action_hoare_infers_and_widens_figs_11_and_12() {
    let v = vocab();
    let mut p = fig11(&v);
    let r = run(&v, &mut p);
    let (pre, post) = move_conditions(&p);
    // Fig. 11: before every move so far, front and left clear, a wall on the right, no marker.
    assert_eq!(
        v.names().abs(pre),
        "frontIsClear() and leftIsClear() and not rightIsClear() and not present(marker)"
    );
    // Fig. 12: after the move that reaches the east wall, `frontIsClear` no longer holds.
    assert_eq!(
        v.names().abs(post),
        "leftIsClear() and not rightIsClear() and not present(marker)"
    );
    // Fig. 12 (right): the next move meets a wall in front, which its precondition does not admit.
    let Stop::Breakpoint { path, state } = r.stop else {
        panic!("no breakpoint: {:?}", r.stop)
    };
    assert_eq!(path, vec![(0, 0), (0, 0)]);
    assert!(!pre.admits(state));
    assert_eq!(r.skills, 4, "four moves along the bottom row");
}

/// Fig. 11's loop with its `move` unconditioned (as Fetch's `idle` is): its conditions stay
/// `true`, so the move into the wall is no breakpoint, and the run goes on to the fuel.
#[test]
fn an_unconditioned_action_admits_every_state() {
    let mut v = vocab();
    let mv = action(&v, "move()") as usize;
    v.actions[mv].unconditioned = true;
    let mut p = fig11(&v);
    let r = run(&v, &mut p);
    let (pre, post) = move_conditions(&p);
    assert!(!pre.bottom && pre.known == 0, "{pre:?}");
    assert!(!post.bottom && post.known == 0, "{post:?}");
    assert!(matches!(r.stop, Stop::Done(_)), "{:?}", r.stop);
}

/// Fig. 11's loop run to its breakpoint (Fig. 12, right): the program with its inferred
/// conditions, the call's path and the state there.
fn fig11_breakpoint(v: &Vocabulary) -> (Vec<Stmt>, super::prog::Path, u64) {
    let mut p = fig11(v);
    let Stop::Breakpoint { path, state } = run(v, &mut p).stop else {
        panic!("no breakpoint")
    };
    (p, path, state)
}

/// The one of `children` whose branch puts a marker, as source.
fn branch_that_puts(v: &Vocabulary, children: &[Vec<Stmt>]) -> String {
    children
        .iter()
        .map(|c| source(v, c, false))
        .find(|s| s.contains("put(marker)"))
        .expect("a branch that puts")
}

#[test]
fn action_lazybranch_inserts_an_if_before_the_call_fig_13() {
    let v = vocab();
    let (p, path, state) = fig11_breakpoint(&v);
    let (pre, _) = move_conditions(&p);
    let n = v.instances.len();
    // The only literal that holds now and contradicts the precondition: `not frontIsClear()`.
    let lits = rules::branch_literals(pre, state, n);
    assert_eq!(
        lits,
        vec![Lit {
            inst: inst(&v, "frontIsClear()"),
            negated: true
        }]
    );
    let all: Vec<u16> = (0..v.actions.len() as u16).collect();
    let children = rules::action_lazybranch(&p, &path, state, n, &all, rules::Shape::Plain);
    // One child per skill other than `move` itself (that one is IF-ERASE).
    assert_eq!(children.len(), v.actions.len() - 1);
    let put = branch_that_puts(&v, &children);
    assert_eq!(
        put,
        "while (not present(marker)) {\nif (not frontIsClear()) {\nput(marker);\n??\n}\nmove();\n}\n??\n"
    );
}

/// The `else` form (`Params::branch_else`) puts the other skill in place of the call: the
/// state the call's precondition does not admit runs it instead, the others still run the
/// call with its conditions.
#[test]
fn action_lazybranch_else_replaces_the_call_with_a_decision() {
    let v = vocab();
    let (p, path, state) = fig11_breakpoint(&v);
    let n = v.instances.len();
    let all: Vec<u16> = (0..v.actions.len() as u16).collect();
    let children = rules::action_lazybranch_else(&p, &path, state, n, &all);
    assert_eq!(children.len(), v.actions.len() - 1);
    let put = branch_that_puts(&v, &children);
    assert_eq!(
        put,
        "while (not present(marker)) {\nif (not frontIsClear()) {\nput(marker);\n} else {\nmove();\n}\n}\n??\n"
    );
    // The call keeps what it learnt: its conditions move with it into the `else`.
    let (pre, _) = move_conditions(&p);
    let moved = children.iter().all(|c| {
        let mut c = c.clone();
        matches!(
            prog::stmt_at(&mut c, &path),
            Some(Stmt::If { otherwise, .. })
                if matches!(otherwise.as_slice(), [Stmt::Act { pre: q, .. }] if *q == pre)
        )
    });
    assert!(moved);
}

#[test]
fn if_erase_widens_the_precondition_instead_of_branching() {
    let v = vocab();
    let (p, path, state) = fig11_breakpoint(&v);
    let mut erased = rules::if_erase(&p, &path, state, v.instances.len()).expect("a call");
    let (pre, _) = move_conditions(&erased);
    assert!(pre.admits(state));
    assert_eq!(
        v.names().abs(pre),
        "leftIsClear() and not rightIsClear() and not present(marker)"
    );
    assert_eq!(
        source(&v, &erased, false),
        source(&v, &p, false),
        "no new statement"
    );
    // The same run now goes on into the wall, where a move does nothing, until fuel runs out.
    let r = run(&v, &mut erased);
    assert_eq!(r.stop, Stop::Done(crate::domain::Termination::Fuel));
}

/// Fig. 14: the branch of Fig. 13 filled with `put(marker); turnLeft(); move();`, run until its
/// open end.
fn fig14(v: &Vocabulary) -> (Vec<Stmt>, Vec<(u16, u8)>) {
    let mut p = fig11(v);
    let Stop::Breakpoint { path, state } = run(v, &mut p).stop else {
        panic!("no breakpoint")
    };
    let put = action(v, "put(marker)");
    let mut p = rules::action_lazybranch(
        &p,
        &path,
        state,
        v.instances.len(),
        &[put],
        rules::Shape::Plain,
    )
    .remove(0);
    if let Stmt::While { body, .. } = &mut p[0] {
        if let Stmt::If { then, .. } = &mut body[0] {
            then.insert(1, act(action(v, "turnLeft()")));
            then.insert(2, act(action(v, "move()")));
        }
    }
    let r = run(v, &mut p);
    let Stop::Hole {
        path,
        kind: HoleKind::Branch,
        ..
    } = r.stop
    else {
        panic!("the branch's end is not reached: {:?}", r.stop)
    };
    (p, path)
}

#[test]
fn if_merge_turns_fig_14_into_fig_15() {
    let v = vocab();
    let (p, hole) = fig14(&v);
    let merged = rules::if_merge(&p, &hole, false).expect("`move` is a merge point");
    assert_eq!(
        source(&v, &merged, false),
        "while (not present(marker)) {\nif (not frontIsClear()) {\nput(marker);\nturnLeft();\n}\nmove();\n}\n??\n"
    );
    // The merged move's precondition is joined with the branch's (there the hero stands on the
    // marker it put), so `not present(marker)` goes.
    let (pre, _) = move_conditions(&merged);
    assert_eq!(
        v.names().abs(pre),
        "frontIsClear() and leftIsClear() and not rightIsClear()"
    );
    // Fig. 15 puts a marker in every corner of the room.
    let mut done = merged;
    done.pop();
    let r = run(&v, &mut done);
    assert!((r.reward - 1.0).abs() < 1e-9, "{r:?}");
}

#[test]
fn if_merge_fail_leaves_the_branch_open() {
    let v = vocab();
    let (mut p, hole) = fig14(&v);
    // Take the branch's last move away: it now ends in `turnLeft()`, which the main path never
    // calls, so there is no merge point and the branch may not end here.
    if let Stmt::While { body, .. } = &mut p[0] {
        if let Stmt::If { then, .. } = &mut body[0] {
            then.remove(2);
        }
    }
    let mut hole = hole;
    if let Some(last) = hole.last_mut() {
        last.0 -= 1;
    }
    assert_eq!(rules::if_merge(&p, &hole, false), None);
    // Nor does a branch merge at a call of the same skill whose postcondition it does not imply.
    let (mut p, hole) = fig14(&v);
    if let Stmt::While { body, .. } = &mut p[0] {
        if let Some(Stmt::Act { post, .. }) = body.last_mut() {
            // The main move's postcondition, narrowed to `not leftIsClear()`.
            *post = Abs {
                bottom: false,
                known: 1 << inst(&v, "leftIsClear()"),
                value: 0,
            };
        }
    }
    assert_eq!(rules::if_merge(&p, &hole, false), None);
}

#[test]
fn pre_and_postconditions_join_to_the_literals_both_agree_on() {
    let n = 4;
    let a = Abs::of_state(0b1011, n);
    let b = Abs::of_state(0b0011, n);
    let j = a.join(b);
    assert_eq!((j.known, j.value), (0b0111, 0b0011));
    assert!(j.admits(0b1011) && j.admits(0b0011) && !j.admits(0b0001));
    assert!(a.implies(j) && b.implies(j) && !j.implies(a));
    assert_eq!(Abs::BOTTOM.join(a), a, "⊥ is the unit");
    assert!(!Abs::BOTTOM.admits(0), "⊥ admits no state");
    let mut pre = Abs::BOTTOM;
    let mut post = Abs::BOTTOM;
    rules::action_hoare(&mut pre, &mut post, 0b1011, 0b0001, n);
    rules::action_hoare(&mut pre, &mut post, 0b0011, 0b0001, n);
    assert_eq!((pre, post), (j, Abs::of_state(0b0001, n)));
}

#[test]
fn a_vocabulary_restricted_to_the_tasks_names() {
    let v = vocab();
    let r = v
        .restrict(
            &["frontIsClear()".to_string(), "present(marker)".to_string()],
            &[
                "move()".to_string(),
                "turnLeft()".to_string(),
                "turnRight()".to_string(),
            ],
        )
        .expect("all known");
    assert_eq!(r.instance_names, vec!["frontIsClear()", "present(marker)"]);
    assert_eq!(r.actions.len(), 3);
    // turnLeft and turnRight undo each other (the completer reads a pair both ways), at their new
    // indices.
    assert!(
        r.inverse.contains(&(1, 2)) || r.inverse.contains(&(2, 1)),
        "{:?}",
        r.inverse
    );
    assert_eq!(
        v.restrict(&["frontIsClaer()".to_string()], &[]).err(),
        Some("no predicate instance `frontIsClaer()`".to_string())
    );
    assert!(v.restrict(&[], &["jump()".to_string()]).is_err());
}

#[test]
fn a_library_procedure_runs_as_one_action() {
    let mut v = vocab();
    let mut s = Session::with_env("karel");
    let id = s.add_source(
        "<call>",
        "import karel;\nimport karel.moves;\nturnAround();\n",
    );
    let program = s.compile(id).program.expect("compiles");
    v.add_call(
        "turnAround()".to_string(),
        "turnAround".to_string(),
        program,
    );
    let call = (v.actions.len() - 1) as u16;
    let table = v.table();
    // In the room's corner facing east, a wall on the right: after turning around, the wall is on
    // the left, and the call took two skills of the caller's fuel.
    let mut p = vec![act(call), Stmt::Hole(HoleKind::Block)];
    let mut k = room();
    let r = exec::run(&mut p, &mut k, &table, Mode::Infer);
    assert_eq!(r.skills, 2);
    assert_eq!(k.steps(), 2);
    assert!(!k.predicate(
        crate::domains::karel::KAREL
            .predicate_id("leftIsClear")
            .expect("a predicate"),
        &[]
    ));
    // Its conditions are inferred like a skill's.
    let Stmt::Act { pre, post, .. } = &p[0] else {
        panic!("not a call")
    };
    assert_eq!(
        v.names().abs(*pre),
        "frontIsClear() and leftIsClear() and not rightIsClear() and not present(marker)"
    );
    assert_eq!(
        v.names().abs(*post),
        "not frontIsClear() and not leftIsClear() and rightIsClear() and not present(marker)"
    );
    assert_eq!(source(&v, &p, false), "turnAround();\n??\n");
}

#[test]
fn a_run_knows_whether_its_goal_was_reached_inside_a_loop() {
    // fourCorners from its start (row 10, column 2, facing east): one corner (0.25) is the goal.
    let v = vocab();
    let table = v.table();
    let start = || {
        let mut k = Karel::new(Task::FourCorners);
        k.reset_seed(0);
        k.set_goal(0.25);
        k
    };
    let (l, m, p) = (
        action(&v, "turnLeft()"),
        action(&v, "move()"),
        action(&v, "put(marker)"),
    );
    let not_present = Lit {
        inst: inst(&v, "present(marker)"),
        negated: true,
    };
    let corner = || vec![act(l), act(l), act(m), act(p)];
    let mut top = corner();
    let r = exec::run(&mut top, &mut start(), &table, Mode::Forced);
    assert_eq!(r.stop, Stop::Done(crate::domain::Termination::Goal));
    assert!(!r.done_in_loop);
    let mut looped = vec![Stmt::While {
        cond: not_present,
        body: corner(),
    }];
    let r = exec::run(&mut looped, &mut start(), &table, Mode::Forced);
    assert_eq!(r.stop, Stop::Done(crate::domain::Termination::Goal));
    assert!(r.done_in_loop);
}

#[test]
fn unobserved_predicates_stay_out_of_inferred_conditions_and_new_ones_start_false() {
    let v = vocab();
    let front = inst(&v, "frontIsClear()");
    let marker = inst(&v, "present(marker)");
    let table = Table {
        instances: &v.instances,
        actions: &v.actions,
        unobserved: 1 << front,
    };
    let mut p = vec![act(action(&v, "move()"))];
    exec::run(&mut p, &mut room(), &table, Mode::Infer);
    let Stmt::Act { pre, .. } = p[0] else {
        panic!("an action")
    };
    assert!(!pre.bottom);
    assert_eq!(pre.known & 1 << front, 0, "frontIsClear() is left out");
    assert_ne!(pre.known & 1 << marker, 0, "present(marker) is in");
    // A predicate an earlier task never knew is assumed false where it starts from.
    let mut q = p.clone();
    super::assume_false(&mut q, 1 << front);
    let Stmt::Act { pre, post, .. } = q[0] else {
        panic!("an action")
    };
    for c in [pre, post] {
        assert_ne!(c.known & 1 << front, 0);
        assert_eq!(c.value & 1 << front, 0);
    }
    assert_eq!(v.instances_outside(&v.instance_names[1..]), 1);
}

#[test]
fn the_domain_says_which_skill_makes_which_predicate_true_and_loops_say_what_ends_them() {
    let v = vocab();
    let marker = inst(&v, "present(marker)");
    let est = v.establishes();
    assert_eq!(est.len(), v.actions.len());
    for (i, a) in v.actions.iter().enumerate() {
        let want = if a.text == "put(marker)" {
            1 << marker
        } else {
            0
        };
        assert_eq!(est[i], want, "{}", a.text);
    }
    // `while (not present(marker)) { if (leftIsClear()) { ?? } }`: the hole's loop ends on
    // present(marker); a loop on a positive literal is not counted.
    let left = inst(&v, "leftIsClear()");
    let prog = vec![Stmt::While {
        cond: Lit {
            inst: marker,
            negated: true,
        },
        body: vec![Stmt::If {
            cond: Lit {
                inst: left,
                negated: false,
            },
            then: vec![Stmt::Hole(HoleKind::Block)],
            otherwise: Vec::new(),
        }],
    }];
    assert_eq!(
        super::prog::loop_exits(&prog, &[(0, 0), (0, 0), (0, 0)]),
        1 << marker
    );
    // The loop itself, and a statement after it, are not inside it.
    assert_eq!(super::prog::loop_exits(&prog, &[(0, 0)]), 0);
    assert_eq!(super::prog::loop_exits(&prog, &[(1, 0)]), 0);
    // `if (leftIsClear()) { } else { while (not present(marker)) { ?? } }`: through the `else`.
    let in_else = vec![Stmt::If {
        cond: Lit {
            inst: left,
            negated: false,
        },
        then: Vec::new(),
        otherwise: prog.clone(),
    }];
    let into = [(0, 1), (0, 0), (0, 0), (0, 0)];
    assert_eq!(super::prog::loop_exits(&in_else, &into), 1 << marker);
    // The same path through the `then` branch leads nowhere: no loop on the way.
    assert_eq!(super::prog::loop_exits(&in_else, &[(0, 0), (0, 0)]), 0);
    let positive = vec![Stmt::While {
        cond: Lit {
            inst: left,
            negated: false,
        },
        body: vec![Stmt::Hole(HoleKind::Block)],
    }];
    assert_eq!(super::prog::loop_exits(&positive, &[(0, 0), (0, 0)]), 0);
}

#[test]
fn the_elite_keeps_the_best_distinct_programs_in_order() {
    use super::complete::Elite;
    let v = vocab();
    let a = act(action(&v, "move()"));
    let b = act(action(&v, "turnLeft()"));
    let c = act(action(&v, "turnRight()"));
    let mut e = Elite::new(2);
    e.offer(1.0, std::slice::from_ref(&a));
    e.offer(3.0, std::slice::from_ref(&b));
    // The same program with other inferred conditions is not another one.
    let mut b2 = b.clone();
    if let Stmt::Act { pre, .. } = &mut b2 {
        *pre = Abs::of_state(1, 3);
    }
    e.offer(5.0, &[b2]);
    e.offer(2.0, std::slice::from_ref(&c));
    e.offer(f64::NAN, std::slice::from_ref(&a));
    let kept: Vec<(f64, Vec<Stmt>)> = e.programs.clone();
    assert_eq!(kept, vec![(3.0, vec![b.clone()]), (2.0, vec![c.clone()])]);
    // Ties keep the earlier first; a worse one than the last of a full elite is not taken.
    let mut f = Elite::new(3);
    f.offer(2.0, std::slice::from_ref(&c));
    f.merge(e);
    assert_eq!(f.programs.len(), 2);
    assert_eq!(f.programs[1], (2.0, vec![c]));
    f.offer(0.5, &[a.clone(), a]);
    assert_eq!(f.programs.len(), 3);
    assert_eq!(Elite::new(0).capacity, 0);
}

/// A copy into a buffer that held another program (`Stmt::clone_from`, as the completer copies a
/// candidate per search seed) equals the source, whatever the buffer's shape was.
#[test]
fn clone_into_a_used_buffer_is_the_source() {
    let lit = |inst: u16, negated: bool| Lit { inst, negated };
    let post = Abs::of_state(0b101, 3);
    let a = vec![
        Stmt::While {
            cond: lit(1, true),
            body: vec![
                Stmt::Act {
                    action: 3,
                    pre: Abs::of_state(0b010, 3),
                    post,
                },
                Stmt::If {
                    cond: lit(0, false),
                    then: vec![act(1), Stmt::Hole(HoleKind::Branch)],
                    otherwise: vec![act(2)],
                },
            ],
        },
        Stmt::Hole(HoleKind::Block),
    ];
    let b = vec![
        Stmt::If {
            cond: lit(4, true),
            then: vec![act(0)],
            otherwise: vec![],
        },
        Stmt::While {
            cond: lit(2, false),
            body: vec![act(5), act(6), act(7), Stmt::Hole(HoleKind::Unit)],
        },
        act(9),
    ];
    for (source, buffer) in [(&a, &b), (&b, &a), (&a, &a), (&b, &vec![])] {
        let mut copy = buffer.clone();
        source.as_slice().clone_into(&mut copy);
        assert_eq!(&copy, source);
        let mut copy = buffer.clone();
        copy.clone_from(source);
        assert_eq!(&copy, source);
    }
}
