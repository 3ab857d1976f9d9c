//! Property tests (proptest) on generated programs and worlds, with a fixed seed and no failure
//! files, so that every run (and CI) tries the same cases:
//! - `fmt` is idempotent, and it keeps the meaning: messy and canonical layouts of one program
//!   format to the same text, which checks to the same program;
//! - the interpreter keeps the fuel protocol of `domain::Domain` (its calls of the domain are those
//!   of a reference interpreter written from the protocol's text) and is deterministic, in every
//!   domain;
//! - `synth::exec` (the synthesizer's runs) agrees with `eval`, outcome and domain calls;
//! - world files: write → read is the identity, in every domain.

use proptest::prelude::*;
use proptest::test_runner::{RngAlgorithm, RngSeed};
use regusc::cli::env::Env;
use regusc::domain::{Domain, DomainInfo, Id, Termination};
use regusc::domains::{ant, fetch, highway, karel, minigrid};
use regusc::eval::{self, Limits, Outcome};
use regusc::session::{Compiled, Session};
use regusc::span::FileId;
use regusc::synth::{self, exec, Vocabulary};

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(20),
        max_shrink_iters: 200,
        ..ProptestConfig::default()
    }
}

// ------------------------------------------------------------------------------------------------
// Generated programs over a domain's vocabulary.

/// What a generated program may say in one domain: predicate instances and skill applications,
/// as written in ReGuS.
struct Vocab {
    env: &'static str,
    conds: &'static [&'static str],
    actions: &'static [&'static str],
}

const KAREL: Vocab = Vocab {
    env: "karel",
    conds: &[
        "frontIsClear()",
        "leftIsClear()",
        "rightIsClear()",
        "present(marker)",
    ],
    actions: &[
        "move()",
        "turnLeft()",
        "turnRight()",
        "pickUp(marker)",
        "put(marker)",
    ],
};
const MINIGRID: Vocab = Vocab {
    env: "minigrid",
    conds: &[
        "frontIsClear()",
        "leftIsClear()",
        "frontIsLava()",
        "present(goal)",
        "present(key)",
        "present(door)",
        "onLeft(door)",
        "carrying(key)",
        "clearToDrop()",
    ],
    actions: &[
        "move()",
        "turnLeft()",
        "turnRight()",
        "pickup(key)",
        "drop(key)",
        "toggle(door)",
    ],
};
const HIGHWAY: Vocab = Vocab {
    env: "highway",
    conds: &["frontIsClear()", "leftIsClear()", "rightIsClear()"],
    actions: &[
        "laneLeft()",
        "idle()",
        "laneRight()",
        "faster()",
        "slower()",
    ],
};
const ANT: Vocab = Vocab {
    env: "ant",
    conds: &[
        "frontIsClear()",
        "leftIsClear()",
        "rightIsClear()",
        "present(goal)",
    ],
    actions: &["move()", "turnLeft()", "turnRight()"],
};
const FETCH: Vocab = Vocab {
    env: "fetch",
    conds: &[
        "atGoal(block)",
        "grasped(block)",
        "inGripper(block)",
        "belowGripper(block)",
        "gripperOpen()",
    ],
    actions: &[
        "moveAbove(block)",
        "moveDown(block)",
        "moveToGoal(block)",
        "openGripper()",
        "closeGripper()",
        "idle()",
    ],
};
const VOCABS: [&Vocab; 5] = [&KAREL, &MINIGRID, &HIGHWAY, &ANT, &FETCH];

#[derive(Clone, Debug)]
enum Cond {
    Const(bool),
    Lit(usize),
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
}

#[derive(Clone, Debug)]
enum Stmt {
    Act(usize),
    Skip,
    While(Cond, Vec<Stmt>),
    If(Vec<(Cond, Vec<Stmt>)>, Option<Vec<Stmt>>),
}

/// Conditions: with `rich`, any `not`/`and`/`or` nesting; without, what the synthesizer's
/// language has (`true` or one literal, perhaps negated).
fn cond(rich: bool) -> BoxedStrategy<Cond> {
    let leaf = prop_oneof![
        1 => any::<bool>().prop_map(Cond::Const),
        6 => (0usize..16).prop_map(Cond::Lit),
    ];
    if !rich {
        return prop_oneof![
            1 => Just(Cond::Const(true)),
            3 => (0usize..16).prop_map(Cond::Lit),
            2 => (0usize..16).prop_map(|i| Cond::Not(Box::new(Cond::Lit(i)))),
        ]
        .boxed();
    }
    leaf.prop_recursive(3, 12, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(|c| Cond::Not(Box::new(c))),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Cond::And),
            prop::collection::vec(inner, 2..4).prop_map(Cond::Or),
        ]
    })
    .boxed()
}

fn stmts(rich: bool) -> BoxedStrategy<Vec<Stmt>> {
    let leaf = prop_oneof![
        6 => (0usize..16).prop_map(Stmt::Act),
        1 => Just(Stmt::Skip),
    ];
    let stmt = leaf.prop_recursive(3, 24, 4, move |inner| {
        let block = prop::collection::vec(inner, 0..4);
        let arms = if rich { 1..3usize } else { 1..2usize };
        prop_oneof![
            (cond(rich), block.clone()).prop_map(|(c, b)| Stmt::While(c, b)),
            (
                prop::collection::vec((cond(rich), block.clone()), arms),
                prop::option::of(block)
            )
                .prop_map(|(a, o)| Stmt::If(a, o)),
        ]
    });
    prop::collection::vec(stmt, 1..6).boxed()
}

/// How a program is laid out: `canonical` is plain (one space, braces everywhere); otherwise
/// the bytes choose newlines, blank lines, bare bodies, optional `;`, extra parentheses.
struct Layout<'a> {
    choices: &'a [u8],
    next: usize,
    comments: bool,
}

impl Layout<'_> {
    fn pick(&mut self, n: u8) -> u8 {
        if self.choices.is_empty() {
            return 0;
        }
        let c = self.choices[self.next % self.choices.len()];
        self.next += 1;
        c % n
    }
}

fn print(v: &Vocab, prog: &[Stmt], layout: &mut Layout<'_>) -> String {
    let mut out = format!("import {};\n", v.env);
    for s in prog {
        print_stmt(v, s, layout, &mut out);
        sep(layout, &mut out);
    }
    out
}

fn sep(l: &mut Layout<'_>, out: &mut String) {
    match l.pick(6) {
        0 | 1 => out.push(' '),
        2 | 3 => out.push('\n'),
        // Blank lines and comments are kept by `fmt`: only in the decorated layouts.
        4 if l.comments => out.push_str("\n\n"),
        5 if l.comments => out.push_str(" // note\n"),
        _ => out.push_str("\n  \t"),
    }
}

fn print_block(v: &Vocab, b: &[Stmt], l: &mut Layout<'_>, out: &mut String, braces: bool) {
    if !braces && b.len() == 1 && l.pick(2) == 1 {
        print_stmt(v, &b[0], l, out);
        return;
    }
    out.push('{');
    sep(l, out);
    for s in b {
        print_stmt(v, s, l, out);
        sep(l, out);
    }
    out.push('}');
}

fn print_stmt(v: &Vocab, s: &Stmt, l: &mut Layout<'_>, out: &mut String) {
    match s {
        Stmt::Act(i) => {
            out.push_str(v.actions[i % v.actions.len()]);
            out.push(';');
        }
        Stmt::Skip => out.push_str("skip;"),
        Stmt::While(c, b) => {
            out.push_str("while (");
            print_cond(v, c, l, out);
            out.push_str(") ");
            print_block(v, b, l, out, false);
            if l.pick(4) == 3 {
                out.push(';');
            }
        }
        Stmt::If(arms, otherwise) => {
            for (k, (c, b)) in arms.iter().enumerate() {
                out.push_str(if k == 0 { "if (" } else { " else if (" });
                print_cond(v, c, l, out);
                out.push_str(") ");
                print_block(v, b, l, out, true);
            }
            if let Some(b) = otherwise {
                out.push_str(" else ");
                // A bare `if` after `else` would read as an `else if` arm.
                let nested_if = matches!(b.as_slice(), [Stmt::If(..)]);
                print_block(v, b, l, out, nested_if);
            }
            if l.pick(4) == 3 {
                out.push(';');
            }
        }
    }
}

/// Where a condition stands: the operand of a `not`, of an `and`, of an `or`, or alone.
#[derive(Clone, Copy, PartialEq)]
enum Ctx {
    Alone,
    Not,
    And,
    Or,
}

fn print_cond(v: &Vocab, c: &Cond, l: &mut Layout<'_>, out: &mut String) {
    print_in(v, c, l, out, Ctx::Alone)
}

fn print_in(v: &Vocab, c: &Cond, l: &mut Layout<'_>, out: &mut String, ctx: Ctx) {
    // The parentheses the structure needs (`not` takes a primary; `or` binds looser than `and`;
    // a nested `and`/`or` of the same kind stays nested), and in messy layouts a few more.
    let needed = !matches!(
        (ctx, c),
        (_, Cond::Const(_) | Cond::Lit(_) | Cond::Not(_))
            | (Ctx::Alone, _)
            | (Ctx::Or, Cond::And(_))
    );
    let extra = ctx != Ctx::Alone && l.pick(5) == 4;
    if needed || extra {
        out.push('(');
    }
    match c {
        Cond::Const(b) => out.push_str(if *b { "true" } else { "false" }),
        Cond::Lit(i) => out.push_str(v.conds[i % v.conds.len()]),
        Cond::Not(c) => {
            out.push_str("not ");
            print_in(v, c, l, out, Ctx::Not);
        }
        Cond::And(cs) | Cond::Or(cs) => {
            let (op, inner) = if matches!(c, Cond::And(_)) {
                (" and ", Ctx::And)
            } else {
                (" or ", Ctx::Or)
            };
            for (k, x) in cs.iter().enumerate() {
                if k > 0 {
                    out.push_str(op);
                }
                print_in(v, x, l, out, inner);
            }
        }
    }
    if needed || extra {
        out.push(')');
    }
}

fn compile(env: &str, text: &str) -> Compiled {
    let mut s = Session::with_env(env);
    let id = s.add_source("prop.regus", text);
    s.compile(id)
}

/// `prog` printed in the canonical layout, and checked (generated programs always check).
fn canonical(v: &Vocab, prog: &[Stmt]) -> (String, regusc::ir::Program) {
    let layout = &mut Layout {
        choices: &[],
        next: 0,
        comments: false,
    };
    let text = print(v, prog, layout);
    let p = compile(v.env, &text)
        .program
        .expect("a generated program checks");
    (text, p)
}

/// A checked program's `Debug` form without its spans (`file@start..end`).
fn meaning(c: &Compiled) -> String {
    let p = c.program.as_ref().expect("a checked program");
    let text = format!("{:?}", (&p.procs, &p.body));
    let mut out = String::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let digits = |mut j: usize| {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            j
        };
        let a = digits(i);
        if a > i && b.get(a) == Some(&b'@') {
            let c = digits(a + 1);
            if b.get(c..c + 2) == Some(b"..") {
                let d = digits(c + 2);
                out.push('_');
                i = d;
                continue;
            }
        }
        out.push(b[i] as char);
        i += 1;
    }
    out
}

proptest! {
    #![proptest_config(config(96))]

    /// Every layout of a program formats to the canonical layout's formatting, which is a fixed
    /// point of `fmt` and checks to the same program as the input.
    #[test]
    fn fmt_is_idempotent_and_keeps_the_program(
        d in 0usize..VOCABS.len(),
        prog in stmts(true),
        choices in prop::collection::vec(any::<u8>(), 1..32),
        comments in any::<bool>(),
    ) {
        let v = VOCABS[d];
        let messy = print(v, &prog, &mut Layout { choices: &choices, next: 0, comments });
        let plain = print(v, &prog, &mut Layout { choices: &[], next: 0, comments: false });
        let once = regusc::fmt::format_source(&messy).expect("a generated program parses");
        let twice = regusc::fmt::format_source(&once);
        prop_assert_eq!(twice.as_deref(), Some(once.as_str()));
        if !comments {
            let canonical = regusc::fmt::format_source(&plain);
            prop_assert_eq!(canonical.as_deref(), Some(once.as_str()), "{}", messy);
        }
        let before = compile(v.env, &messy);
        prop_assert!(before.program.is_some(), "{:?}\n{}", before.diagnostics, messy);
        let after = compile(v.env, &once);
        prop_assert_eq!(meaning(&before), meaning(&after), "{}\n---\n{}", messy, once);
    }
}

// ------------------------------------------------------------------------------------------------
// The fuel protocol, by a log of the domain's calls.

#[derive(Clone, Debug, PartialEq)]
enum Call {
    Status(Option<Termination>),
    Skill(Id, Vec<Id>),
    Predicate(Id, Vec<Id>, bool),
    EndIteration,
}

/// A domain that logs every call made of it and holds the caller to the protocol: a skill only
/// right after `status()` said the run may go on.
#[derive(Clone)]
struct Logged<D> {
    inner: D,
    log: std::cell::RefCell<Vec<Call>>,
    /// The last call was a `status()` that answered `None`.
    may_act: std::cell::Cell<bool>,
}

impl<D: Domain> Logged<D> {
    fn new(inner: D) -> Self {
        Logged {
            inner,
            log: Default::default(),
            may_act: std::cell::Cell::new(false),
        }
    }
    fn calls(&self) -> Vec<Call> {
        self.log.borrow().clone()
    }
}

impl<D: Domain> Domain for Logged<D> {
    type State = D::State;
    fn info(&self) -> &'static DomainInfo {
        self.inner.info()
    }
    fn reset_seed(&mut self, seed: u64) {
        self.inner.reset_seed(seed)
    }
    fn reset_state(&mut self, state: &Self::State) {
        self.inner.reset_state(state)
    }
    fn predicate(&self, pred: Id, args: &[Id]) -> bool {
        let r = self.inner.predicate(pred, args);
        self.log
            .borrow_mut()
            .push(Call::Predicate(pred, args.to_vec(), r));
        r
    }
    fn skill(&mut self, skill: Id, args: &[Id]) -> f64 {
        assert!(
            self.may_act.get(),
            "skill {skill} applied without `status()` allowing it first"
        );
        self.may_act.set(false);
        self.log
            .borrow_mut()
            .push(Call::Skill(skill, args.to_vec()));
        self.inner.skill(skill, args)
    }
    fn status(&self) -> Option<Termination> {
        let s = self.inner.status();
        self.may_act.set(s.is_none());
        self.log.borrow_mut().push(Call::Status(s));
        s
    }
    fn end_iteration(&mut self) {
        self.may_act.set(false);
        self.log.borrow_mut().push(Call::EndIteration);
        self.inner.end_iteration()
    }
    fn steps(&self) -> u64 {
        self.inner.steps()
    }
    fn initial_reward(&self) -> f64 {
        self.inner.initial_reward()
    }
    fn goal_reward(&self) -> f64 {
        self.inner.goal_reward()
    }
    fn success(&self, reward: f64, terminated_by: Termination) -> bool {
        self.inner.success(reward, terminated_by)
    }
    fn set_goal(&mut self, goal: f64) {
        self.inner.set_goal(goal)
    }
    fn set_horizon(&mut self, skills: Option<u64>) {
        self.inner.set_horizon(skills)
    }
    fn agent_position(&self) -> u64 {
        self.inner.agent_position()
    }
}

/// The protocol of `domain::Domain`, as its documentation states it, over the generated syntax:
/// `status` before each skill and each loop iteration (a `Some` stops the run), `status` again
/// after each skill, `end_iteration` after every entered iteration; the `Limits` are checked
/// after `status`. Returns the reward, the termination and the skills run.
struct Reference<'a, D> {
    v: &'a Vocab,
    info: &'static DomainInfo,
    d: &'a mut D,
    limits: Limits,
    reward: f64,
    skills: u64,
    iterations: u64,
}

/// A skill application or predicate instance (`pickUp(marker)`) as host ids.
fn host(info: &DomainInfo, text: &str, skill: bool) -> (Id, Vec<Id>) {
    let (name, rest) = text.split_once('(').expect("a call");
    let args = rest.trim_end_matches(')');
    let id = if skill {
        info.skill_id(name)
    } else {
        info.predicate_id(name)
    }
    .expect("a host name");
    let args = args
        .split(',')
        .map(str::trim)
        .filter(|a| !a.is_empty())
        .map(|a| info.object_id(a).expect("an object"))
        .collect();
    (id, args)
}

impl<D: Domain> Reference<'_, D> {
    fn block(&mut self, b: &[Stmt]) -> Option<Termination> {
        b.iter().find_map(|s| self.stmt(s))
    }

    fn stmt(&mut self, s: &Stmt) -> Option<Termination> {
        match s {
            Stmt::Skip => None,
            Stmt::Act(i) => {
                if let Some(t) = self.d.status() {
                    return Some(t);
                }
                if self.skills >= self.limits.max_skills {
                    return Some(Termination::Limit);
                }
                let (id, args) = host(self.info, self.v.actions[i % self.v.actions.len()], true);
                self.reward += self.d.skill(id, &args);
                self.skills += 1;
                self.d.status()
            }
            Stmt::While(c, body) => loop {
                if let Some(t) = self.d.status() {
                    return Some(t);
                }
                if self.iterations >= self.limits.max_iterations {
                    return Some(Termination::Limit);
                }
                if !self.cond(c) {
                    return None;
                }
                self.iterations += 1;
                let stop = self.block(body);
                self.d.end_iteration();
                if stop.is_some() {
                    return stop;
                }
            },
            Stmt::If(arms, otherwise) => {
                for (c, b) in arms {
                    if self.cond(c) {
                        return self.block(b);
                    }
                }
                self.block(otherwise.as_deref().unwrap_or(&[]))
            }
        }
    }

    fn cond(&mut self, c: &Cond) -> bool {
        match c {
            Cond::Const(b) => *b,
            Cond::Lit(i) => {
                let (id, args) = host(self.info, self.v.conds[i % self.v.conds.len()], false);
                self.d.predicate(id, &args)
            }
            Cond::Not(c) => !self.cond(c),
            Cond::And(cs) => cs.iter().all(|c| self.cond(c)),
            Cond::Or(cs) => cs.iter().any(|c| self.cond(c)),
        }
    }
}

fn key(o: &Outcome) -> (u64, u64, Termination, u64) {
    (o.reward.to_bits(), o.steps, o.terminated_by, o.skills)
}

/// Run `prog` from seed `seed` of task number `task`: twice with `eval` (the same outcome and the
/// same calls of the domain), once with the reference (the same calls again); within the limits.
fn protocol<D: Env>(v: &Vocab, prog: &[Stmt], task: usize, seed: u64, limits: Limits)
where
    D::State: Clone + Send + Sync,
{
    let (text, p) = canonical(v, prog);
    let p = &p;
    let tasks = D::tasks();
    let task = tasks[task % tasks.len()];
    let mut a = Logged::new(D::at_seed(task, seed));
    let first = eval::run(p, &mut a, limits);
    let mut b = Logged::new(D::at_seed(task, seed));
    let second = eval::run(p, &mut b, limits);
    assert_eq!(key(&first), key(&second), "not deterministic:\n{text}");
    assert_eq!(a.calls(), b.calls(), "not deterministic:\n{text}");
    assert!(first.skills <= limits.max_skills, "{first:?}");
    assert_eq!(first.steps, a.steps());
    let skills = a
        .calls()
        .iter()
        .filter(|c| matches!(c, Call::Skill(..)))
        .count();
    assert_eq!(first.skills, skills as u64);

    let mut c = Logged::new(D::at_seed(task, seed));
    let mut r = Reference {
        v,
        info: D::domain_info(),
        d: &mut c,
        limits,
        reward: 0.0,
        skills: 0,
        iterations: 0,
    };
    r.reward = r.d.initial_reward();
    let stop = r.block(prog).unwrap_or(Termination::End);
    let (reward, skills) = (r.reward, r.skills);
    assert_eq!(c.calls(), a.calls(), "the protocol differs:\n{text}");
    assert_eq!(
        (reward.to_bits(), c.steps(), stop, skills),
        key(&first),
        "{text}"
    );
    // A run that ended by the domain's word ended on the status that said so, and nothing ran after it.
    if let Some(Call::Status(Some(t))) = a.calls().last() {
        assert_eq!(*t, first.terminated_by, "{text}");
    }
}

fn protocol_case() -> impl Strategy<Value = (Vec<Stmt>, usize, u64)> {
    (stmts(true), 0usize..16, 0u64..1000)
}

const LIMITS: Limits = Limits {
    max_skills: 400,
    max_iterations: 2_000,
};

proptest! {
    #![proptest_config(config(64))]
    #[test]
    fn karel_runs_keep_the_fuel_protocol((prog, task, seed) in protocol_case()) {
        protocol::<karel::Karel>(&KAREL, &prog, task, seed, LIMITS);
    }
    #[test]
    fn minigrid_runs_keep_the_fuel_protocol((prog, task, seed) in protocol_case()) {
        protocol::<minigrid::MiniGrid>(&MINIGRID, &prog, task, seed, LIMITS);
    }
}

proptest! {
    #![proptest_config(config(12))]
    #[test]
    fn highway_runs_keep_the_fuel_protocol((prog, task, seed) in protocol_case()) {
        protocol::<highway::Highway>(&HIGHWAY, &prog, task, seed, Limits { max_skills: 30, ..LIMITS });
    }
    #[test]
    fn ant_runs_keep_the_fuel_protocol((prog, task, seed) in protocol_case()) {
        protocol::<ant::Ant>(&ANT, &prog, task, seed, Limits { max_skills: 60, ..LIMITS });
    }
}

proptest! {
    #![proptest_config(config(6))]
    #[test]
    fn fetch_runs_keep_the_fuel_protocol((prog, task, seed) in protocol_case()) {
        protocol::<fetch::Fetch>(&FETCH, &prog, task, seed, Limits { max_skills: 6, ..LIMITS });
    }
}

// ------------------------------------------------------------------------------------------------
// synth::exec against eval.

/// A complete program in the synthesizer's language, run by `eval` and by `synth::exec` (as a
/// sketch without holes, `Mode::Forced`) from the same state: the same reward, fuel, stop and
/// skills, and the same skills, statuses and iteration ends asked of the domain. Returns whether
/// the program was in the synthesizer's language (else nothing was compared).
fn exec_agrees<D: Env>(
    v: &Vocab,
    prog: &[Stmt],
    task: usize,
    seed: u64,
    max_iterations: u64,
) -> bool
where
    D::State: Clone + Send + Sync,
{
    let (text, p) = canonical(v, prog);
    let p = &p;
    let vocab = Vocabulary::new(&p.declarations, D::domain_info());
    let Ok(mut sketch) = synth::sketch_from_ir(p, &vocab) else {
        return false;
    };
    let table = vocab.table();
    let tasks = D::tasks();
    let task = tasks[task % tasks.len()];
    let limits = Limits {
        max_skills: u64::MAX,
        max_iterations,
    };
    let mut a = Logged::new(D::at_seed(task, seed));
    let o = eval::run(p, &mut a, limits);
    if o.terminated_by == Termination::Limit {
        // A loop that costs no fuel: `exec` would go on to its own, larger guard.
        return true;
    }
    let mut b = Logged::new(D::at_seed(task, seed));
    let r = exec::run(&mut sketch, &mut b, &table, exec::Mode::Forced);
    let exec::Stop::Done(t) = r.stop else {
        panic!("a program without holes stopped at {:?}:\n{text}", r.stop);
    };
    assert_eq!(
        (o.reward.to_bits(), o.steps, o.terminated_by, o.skills),
        (r.reward.to_bits(), b.steps(), t, r.skills),
        "{text}"
    );
    let acts = |l: &Logged<D>| -> Vec<Call> {
        l.calls()
            .into_iter()
            .filter(|c| !matches!(c, Call::Predicate(..)))
            .collect()
    };
    assert_eq!(acts(&a), acts(&b), "the domain calls differ:\n{text}");
    true
}

fn exec_case() -> impl Strategy<Value = (Vec<Stmt>, usize, u64)> {
    (stmts(false), 0usize..16, 0u64..1000)
}

proptest! {
    #![proptest_config(config(64))]
    #[test]
    fn exec_agrees_with_eval_in_karel((prog, task, seed) in exec_case()) {
        prop_assert!(exec_agrees::<karel::Karel>(&KAREL, &prog, task, seed, 100_000));
    }
    #[test]
    fn exec_agrees_with_eval_in_minigrid((prog, task, seed) in exec_case()) {
        prop_assert!(exec_agrees::<minigrid::MiniGrid>(&MINIGRID, &prog, task, seed, 5_000));
    }
}

proptest! {
    #![proptest_config(config(10))]
    #[test]
    fn exec_agrees_with_eval_in_highway((prog, task, seed) in exec_case()) {
        prop_assert!(exec_agrees::<highway::Highway>(&HIGHWAY, &prog, task, seed, 5_000));
    }
    #[test]
    fn exec_agrees_with_eval_in_ant((prog, task, seed) in exec_case()) {
        prop_assert!(exec_agrees::<ant::Ant>(&ANT, &prog, task, seed, 5_000));
    }
}

// ------------------------------------------------------------------------------------------------
// World files.

/// A world written and read again is the same world, and writing it again gives the same text.
fn world_round_trip<D: Env>(text: &str, write: impl Fn(&D::State) -> String) -> Result<(), String>
where
    D::State: Clone + Send + Sync + PartialEq + std::fmt::Debug,
{
    let (w, _) = D::parse_world(text, FileId(0)).map_err(|e| format!("{e:?}\n{text}"))?;
    let written = write(&w);
    let (again, _) =
        D::parse_world(&written, FileId(0)).map_err(|e| format!("{e:?}\n{written}"))?;
    if w != again {
        return Err(format!("write → read changed the world:\n{written}"));
    }
    if written != write(&again) {
        return Err(format!("writing is not stable:\n{written}"));
    }
    Ok(())
}

fn generated<D: Env>(
    task: usize,
    seed: u64,
    write: impl Fn(&D::State) -> String,
) -> Result<(), String>
where
    D::State: Clone + Send + Sync + PartialEq + std::fmt::Debug,
{
    let tasks = D::tasks();
    world_round_trip::<D>(&D::world_text(tasks[task % tasks.len()], seed), write)
}

/// A Karel world of any size, walls, markers, hero and facing, as `World`'s own setters build it
/// (the border stays wall; the hero's cell is free).
fn karel_world() -> impl Strategy<Value = karel::World> {
    (3usize..10, 3usize..10).prop_flat_map(|(rows, cols)| {
        (
            prop::collection::vec((0u8..4, 0u32..12), rows * cols),
            1..rows - 1,
            1..cols - 1,
            0usize..4,
            prop::option::of(0u64..10_000),
        )
            .prop_map(move |(cells, hr, hc, facing, max_steps)| {
                let mut w = karel::World::new(rows, cols);
                for (i, (wall, markers)) in cells.into_iter().enumerate() {
                    let (r, c) = (i / cols, i % cols);
                    let border = r == 0 || c == 0 || r + 1 == rows || c + 1 == cols;
                    if border {
                        continue;
                    }
                    if wall == 0 && (r, c) != (hr, hc) {
                        w.set_wall(r, c, true);
                    } else {
                        w.set_markers(r, c, markers);
                    }
                }
                let dirs = [
                    karel::Dir::North,
                    karel::Dir::East,
                    karel::Dir::South,
                    karel::Dir::West,
                ];
                w.set_hero(hr, hc, dirs[facing]);
                w.max_steps = max_steps;
                w
            })
    })
}

proptest! {
    #![proptest_config(config(48))]
    #[test]
    fn generated_worlds_write_and_read_back(task in 0usize..16, seed in 0u64..100_000) {
        generated::<karel::Karel>(task, seed, karel::World::to_text).map_err(TestCaseError::fail)?;
        generated::<minigrid::MiniGrid>(task, seed, minigrid::World::to_text).map_err(TestCaseError::fail)?;
        generated::<highway::Highway>(task, seed, highway::World::to_text).map_err(TestCaseError::fail)?;
        generated::<ant::Ant>(task, seed, ant::World::to_text).map_err(TestCaseError::fail)?;
        generated::<fetch::Fetch>(task, seed, fetch::World::to_text).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn karel_worlds_write_and_read_back(w in karel_world()) {
        prop_assert!(w.validate(&karel::WorldSpans::none(FileId(0))).is_ok());
        prop_assume!(w.fits_text_format());
        let text = w.to_text();
        let again = karel::World::parse(&text, FileId(0)).map_err(|e| TestCaseError::fail(format!("{e:?}\n{text}")))?;
        prop_assert_eq!(&w, &again, "{}", text);
        prop_assert_eq!(text, again.to_text());
    }
}
