//! The sketch generator (paper Sec. 4.4, ReGuS_Sket): Monte Carlo tree search over loop sketches
//! `??S ::= while (b) { ??S } ; ??S | ??C`, with the artifact's details: `S → C` only once the top level
//! holds a loop, unvisited children first (fewest loops, ties at random), otherwise the child of best
//! `best reward − 0.2·depth + Cp·sqrt(ln N / n)`; rollouts turn the remaining `??S` into holes, are
//! completed by the completer, and are cached by sketch.

use super::prog::{HoleKind, Lit, Stmt};
use rand::seq::IndexedRandom;
use rand_chacha::ChaCha8Rng;

/// A sketch statement.
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Sk {
    While(Lit, Vec<Sk>),
    /// A nonterminal `??S`, still to be expanded.
    S,
    /// A block hole `??C` for the completer.
    C,
    /// A unit hole: exactly one skill call (the artifact's `set_unit` sketches put one before
    /// every loop).
    U,
}

/// Loops in a sketch.
pub fn loops(s: &[Sk]) -> usize {
    s.iter()
        .map(|x| match x {
            Sk::While(_, b) => 1 + loops(b),
            _ => 0,
        })
        .sum()
}

/// The conditions of a sketch's loops, in order.
fn conditions(s: &[Sk]) -> Vec<Lit> {
    let mut out = Vec::new();
    for x in s {
        if let Sk::While(l, b) = x {
            out.push(*l);
            out.extend(conditions(b));
        }
    }
    out
}

/// The condition in `child` that `parent` does not have (a production adds one loop at most).
fn newest(parent: &[Lit], child: &[Lit]) -> Option<Lit> {
    let mut rest = parent.to_vec();
    for l in child {
        match rest.iter().position(|p| p == l) {
            Some(i) => {
                rest.remove(i);
            }
            None => return Some(*l),
        }
    }
    None
}

/// Whether the sketch still has a nonterminal `??S`.
pub fn has_s(s: &[Sk]) -> bool {
    s.iter().any(|x| match x {
        Sk::S => true,
        Sk::While(_, b) => has_s(b),
        Sk::C | Sk::U => false,
    })
}

/// Replace the leftmost `S` by `with`; false if there is none.
fn replace_leftmost(s: &mut Vec<Sk>, with: &[Sk]) -> bool {
    for i in 0..s.len() {
        match &mut s[i] {
            Sk::S => {
                s.splice(i..=i, with.iter().cloned());
                return true;
            }
            Sk::While(_, body) => {
                if replace_leftmost(body, with) {
                    return true;
                }
            }
            Sk::C | Sk::U => {}
        }
    }
    false
}

/// The sketches one production away: the leftmost `S` becomes `while (ℓ) { S }; S` for every literal
/// (while fewer than `max_loops` loops; with `unit`, `U; while (ℓ) { S }; S`), or `C` once the top
/// level holds a loop.
pub fn children(s: &[Sk], literals: &[Lit], max_loops: usize, unit: bool) -> Vec<Vec<Sk>> {
    let mut out = Vec::new();
    if !has_s(s) {
        return out;
    }
    if loops(s) < max_loops {
        for &l in literals {
            let mut c = s.to_vec();
            let production = [Sk::U, Sk::While(l, vec![Sk::S]), Sk::S];
            replace_leftmost(&mut c, &production[usize::from(!unit)..]);
            out.push(c);
        }
    }
    if s.iter().any(|x| matches!(x, Sk::While(..))) {
        let mut c = s.to_vec();
        replace_leftmost(&mut c, &[Sk::C]);
        out.push(c);
    }
    out
}

/// [`children`], but a sketch whose top level still ends in `S` grows there first: loops one
/// after the other (`while (a) { S }; while (b) { S }; S`) come before loops inside loops, which
/// wait until the top level is closed by `C`. For tasks whose parts run in turn (doorKey: a
/// loop to the key, then one to the target).
pub fn children_sequence_first(
    s: &[Sk],
    literals: &[Lit],
    max_loops: usize,
    unit: bool,
) -> Vec<Vec<Sk>> {
    if s.last() != Some(&Sk::S) {
        return children(s, literals, max_loops, unit);
    }
    let head = &s[..s.len() - 1];
    let mut out = Vec::new();
    if loops(s) < max_loops {
        for &l in literals {
            let mut c = head.to_vec();
            let production = [Sk::U, Sk::While(l, vec![Sk::S]), Sk::S];
            c.extend_from_slice(&production[usize::from(!unit)..]);
            out.push(c);
        }
    }
    if head.iter().any(|x| matches!(x, Sk::While(..))) {
        let mut c = head.to_vec();
        c.push(Sk::C);
        out.push(c);
    }
    out
}

/// What a rollout of the sketch completes: every `S` taken as `C` (rollouts are cached by it).
pub fn rollout_key(s: &[Sk]) -> Vec<Sk> {
    s.iter()
        .map(|x| match x {
            Sk::While(l, b) => Sk::While(*l, rollout_key(b)),
            Sk::S | Sk::C => Sk::C,
            Sk::U => Sk::U,
        })
        .collect()
}

/// The rollout's terminal sketch, as a partial program: every `S` and `C` becomes a block hole.
pub fn to_program(s: &[Sk]) -> Vec<Stmt> {
    let mut out = Vec::new();
    for x in s {
        match x {
            Sk::While(l, body) => out.push(Stmt::While {
                cond: *l,
                body: to_program(body),
            }),
            Sk::U => out.push(Stmt::Hole(HoleKind::Unit)),
            Sk::S | Sk::C => {
                // Two holes in a row are one.
                if !matches!(out.last(), Some(Stmt::Hole(_))) {
                    out.push(Stmt::Hole(HoleKind::Block));
                }
            }
        }
    }
    out
}

/// A unit hole between every two loops that follow each other (`while (a) { .. } ??1 while (b)
/// { .. }`): the one skill call that takes the agent from the first loop's end to the second's
/// start (doorKey's `pickUp(marker)`), where the artifact's `set_unit` puts one before every
/// loop, the first too.
pub fn units_between_loops(block: Vec<Stmt>) -> Vec<Stmt> {
    let mut out: Vec<Stmt> = Vec::with_capacity(block.len() + 1);
    for stmt in block {
        let stmt = match stmt {
            Stmt::While { cond, body } => {
                if matches!(out.last(), Some(Stmt::While { .. })) {
                    out.push(Stmt::Hole(HoleKind::Unit));
                }
                Stmt::While {
                    cond,
                    body: units_between_loops(body),
                }
            }
            other => other,
        };
        out.push(stmt);
    }
    out
}

/// The value term of a node's score.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum UctValue {
    /// The best rollout reward seen below the node (the artifact); −∞ before the first (a
    /// maximizing search's rewards may be negative: a highway crash is −1).
    #[default]
    Best,
    /// The mean rollout reward below the node (the paper's UCT).
    Mean,
}

/// One node of the search tree.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Node {
    pub sketch: Vec<Sk>,
    pub parent: Option<usize>,
    pub children: Option<Vec<usize>>,
    pub visits: u32,
    #[serde(with = "super::checkpoint::bits")]
    pub best: f64,
    /// The sum of the rollout rewards below the node.
    #[serde(with = "super::checkpoint::bits")]
    pub total: f64,
    pub depth: u32,
    /// Nothing more to learn below this node.
    pub exhausted: bool,
}

/// The tree and its selection rule.
pub struct Tree {
    pub nodes: Vec<Node>,
    pub literals: Vec<Lit>,
    pub max_loops: usize,
    /// Sketches put a unit hole before every loop.
    pub unit: bool,
    /// Grow the top level first ([`children_sequence_first`]).
    pub sequence_first: bool,
    /// Unvisited siblings are tried in the order of the reward their newest loop's condition
    /// earned as the only loop of a sketch (the artifact's `cond_cost`, which it uses for
    /// cleanHouse alone); otherwise at random.
    pub condition_prior: bool,
    /// The best rollout reward of a one-loop sketch on each condition.
    cond_value: std::collections::HashMap<Lit, f64>,
    /// Weight of the depth in the score (the artifact's `cost_ratio`).
    pub depth_weight: f64,
    /// The exploration constant Cp.
    pub cp: f64,
    pub value: UctValue,
}

impl Tree {
    /// What a checkpoint keeps of the tree: its nodes and the conditions' rewards (the rest is
    /// the search's settings).
    pub fn snapshot(&self) -> (Vec<Node>, Vec<(Lit, f64)>) {
        let mut cond: Vec<(Lit, f64)> = self.cond_value.iter().map(|(l, v)| (*l, *v)).collect();
        cond.sort_by_key(|(l, _)| (l.inst, l.negated));
        (self.nodes.clone(), cond)
    }

    /// The tree as [`Tree::snapshot`] saw it.
    pub fn restore(&mut self, nodes: Vec<Node>, cond: Vec<(Lit, f64)>) {
        self.nodes = nodes;
        self.cond_value = cond.into_iter().collect();
    }

    pub fn new(literals: Vec<Lit>, max_loops: usize) -> Tree {
        Tree {
            nodes: vec![Node {
                sketch: vec![Sk::S],
                parent: None,
                children: None,
                visits: 0,
                best: f64::NEG_INFINITY,
                total: 0.0,
                depth: 0,
                exhausted: false,
            }],
            literals,
            max_loops,
            unit: false,
            sequence_first: false,
            condition_prior: false,
            cond_value: std::collections::HashMap::new(),
            depth_weight: 0.2,
            cp: 0.2,
            value: UctValue::Best,
        }
    }

    fn ensure_children(&mut self, n: usize) {
        if self.nodes[n].children.is_some() {
            return;
        }
        let grow = if self.sequence_first {
            children_sequence_first
        } else {
            children
        };
        let kids = grow(
            &self.nodes[n].sketch,
            &self.literals,
            self.max_loops,
            self.unit,
        );
        let depth = self.nodes[n].depth + 1;
        let mut ids = Vec::with_capacity(kids.len());
        for sketch in kids {
            ids.push(self.nodes.len());
            self.nodes.push(Node {
                sketch,
                parent: Some(n),
                children: None,
                visits: 0,
                best: f64::NEG_INFINITY,
                total: 0.0,
                depth,
                exhausted: false,
            });
        }
        if ids.is_empty() {
            self.nodes[n].exhausted = true;
        }
        self.nodes[n].children = Some(ids);
    }

    /// Walk down from the root to the node to roll out next; `None` when the tree is exhausted.
    pub fn select(&mut self, rng: &mut ChaCha8Rng) -> Option<usize> {
        let mut n = 0;
        loop {
            if self.nodes[n].exhausted {
                return None;
            }
            if !has_s(&self.nodes[n].sketch) {
                // A terminal sketch: its rollout is final.
                return Some(n);
            }
            self.ensure_children(n);
            let kids: Vec<usize> = self.nodes[n]
                .children
                .clone()
                .unwrap_or_default()
                .into_iter()
                .filter(|&k| !self.nodes[k].exhausted)
                .collect();
            if kids.is_empty() {
                // Nothing left below: mark it, and start again from the root.
                self.mark_exhausted(n);
                n = 0;
                continue;
            }
            let unvisited: Vec<usize> = kids
                .iter()
                .copied()
                .filter(|&k| self.nodes[k].visits == 0)
                .collect();
            if !unvisited.is_empty() {
                let fewest = unvisited
                    .iter()
                    .map(|&k| loops(&self.nodes[k].sketch))
                    .min()
                    .unwrap_or(0);
                let mut cheapest: Vec<usize> = unvisited
                    .into_iter()
                    .filter(|&k| loops(&self.nodes[k].sketch) == fewest)
                    .collect();
                if self.condition_prior {
                    let parent = conditions(&self.nodes[n].sketch);
                    let value = |k: usize| {
                        newest(&parent, &conditions(&self.nodes[k].sketch))
                            .and_then(|l| self.cond_value.get(&l).copied())
                            .unwrap_or(0.0)
                    };
                    let top = cheapest
                        .iter()
                        .map(|&k| value(k))
                        .fold(f64::NEG_INFINITY, f64::max);
                    cheapest.retain(|&k| value(k) >= top);
                }
                return cheapest.choose(rng).copied();
            }
            let parent_visits = f64::from(self.nodes[n].visits.max(1));
            let score = |k: usize| {
                let c = &self.nodes[k];
                let value = match self.value {
                    UctValue::Best => c.best,
                    UctValue::Mean => c.total / f64::from(c.visits.max(1)),
                };
                value - self.depth_weight * f64::from(c.depth)
                    + self.cp * (parent_visits.ln() / f64::from(c.visits.max(1))).sqrt()
            };
            n = kids
                .iter()
                .copied()
                .max_by(|&a, &b| score(a).total_cmp(&score(b)).then(b.cmp(&a)))
                .unwrap_or(kids[0]);
        }
    }

    /// Note a rollout of `sketch`: a sketch with one loop gives its condition a value
    /// ([`Tree::condition_prior`]).
    pub fn note_rollout(&mut self, sketch: &[Sk], reward: f64) {
        if loops(sketch) == 1 {
            if let Some(&l) = conditions(sketch).first() {
                let v = self.cond_value.entry(l).or_insert(reward);
                *v = v.max(reward);
            }
        }
    }

    /// Record a rollout's reward at `n` and every ancestor.
    pub fn backpropagate(&mut self, n: usize, reward: f64) {
        let mut cur = Some(n);
        while let Some(i) = cur {
            let node = &mut self.nodes[i];
            node.visits += 1;
            node.best = node.best.max(reward);
            node.total += reward;
            cur = node.parent;
        }
    }

    /// A terminal sketch has been rolled out: nothing more to learn there.
    pub fn mark_exhausted(&mut self, n: usize) {
        self.nodes[n].exhausted = true;
        let mut cur = self.nodes[n].parent;
        while let Some(p) = cur {
            let all = self.nodes[p]
                .children
                .as_ref()
                .is_some_and(|c| c.iter().all(|&k| self.nodes[k].exhausted));
            if !all {
                break;
            }
            self.nodes[p].exhausted = true;
            cur = self.nodes[p].parent;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::prog::Lit;
    use super::*;
    use rand::SeedableRng;

    fn lits() -> Vec<Lit> {
        super::super::prog::literals(2)
    }

    #[test]
    fn the_sketch_grammar_of_the_artifact() {
        let root = vec![Sk::S];
        // The root: only `while (ℓ) { S }; S`, one per literal (`S → C` needs a loop on top).
        let kids = children(&root, &lits(), 3, false);
        assert_eq!(kids.len(), 4);
        assert!(kids.iter().all(|k| loops(k) == 1));
        // Below it, the leftmost `S` (the loop body) may also become `C`.
        let grand = children(&kids[0], &lits(), 3, false);
        assert_eq!(grand.len(), 5);
        assert_eq!(grand.iter().filter(|k| loops(k) == 1).count(), 1);
        // No loops beyond the limit.
        assert!(children(&kids[0], &lits(), 1, false)
            .iter()
            .all(|k| loops(k) == 1));
    }

    #[test]
    fn unit_holes_come_before_every_loop() {
        let kids = children(&[Sk::S], &lits(), 3, true);
        assert_eq!(kids.len(), 4);
        for k in &kids {
            assert!(matches!(k.as_slice(), [Sk::U, Sk::While(_, b), Sk::S] if b == &vec![Sk::S]));
        }
        // A loop in the body gets its own; the rollout's program keeps the unit hole.
        let grand = children(&kids[0], &lits(), 3, true);
        assert!(grand
            .iter()
            .any(|g| matches!(&g[1], Sk::While(_, b) if b.first() == Some(&Sk::U))));
        let p = to_program(&kids[0]);
        assert!(matches!(p[0], Stmt::Hole(HoleKind::Unit)));
        assert!(matches!(p[1], Stmt::While { .. }));
    }

    #[test]
    fn sequence_first_grows_the_top_level_before_loop_bodies() {
        let l = lits();
        let root = vec![Sk::S];
        // The root is the same either way.
        assert_eq!(
            children_sequence_first(&root, &l, 3, false),
            children(&root, &l, 3, false)
        );
        let one = vec![Sk::While(l[0], vec![Sk::S]), Sk::S];
        let kids = children_sequence_first(&one, &l, 3, false);
        // Every literal for a second loop after the first, and `C` closing the top level; the
        // first loop's body is still `S`.
        assert_eq!(kids.len(), 5);
        for k in &kids[..4] {
            assert!(matches!(
                k.as_slice(),
                [Sk::While(_, b), Sk::While(_, c), Sk::S] if b == &vec![Sk::S] && c == &vec![Sk::S]
            ));
        }
        assert_eq!(kids[4], vec![Sk::While(l[0], vec![Sk::S]), Sk::C]);
        // Once the top level is closed, the bodies grow as before.
        assert_eq!(
            children_sequence_first(&kids[4], &l, 3, false),
            children(&kids[4], &l, 3, false)
        );
        // The leftmost rule would have grown the body first.
        assert!(children(&one, &l, 3, false)
            .iter()
            .all(|k| matches!(&k[0], Sk::While(_, b) if b != &vec![Sk::S])));
    }

    #[test]
    fn a_conditions_one_loop_reward_orders_unvisited_siblings() {
        let l = lits();
        // The sibling chosen after the root's children, with and without the prior.
        let second_loop = |prior: bool, seed: u64| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut t = Tree::new(l.clone(), 3);
            t.condition_prior = prior;
            t.sequence_first = true;
            // The root's children, one loop each: condition l[2] earns the most.
            for _ in 0..4 {
                let n = t.select(&mut rng).expect("a node");
                let sk = t.nodes[n].sketch.clone();
                let reward = if sk[0] == Sk::While(l[2], vec![Sk::S]) {
                    0.5
                } else {
                    0.1
                };
                t.note_rollout(&rollout_key(&sk), reward);
                t.backpropagate(n, reward);
            }
            // Below the best child: first its `C` child (fewest loops), then a second loop.
            let n = t.select(&mut rng).expect("a node");
            assert_eq!(t.nodes[n].sketch, vec![Sk::While(l[2], vec![Sk::S]), Sk::C]);
            t.backpropagate(n, 0.5);
            let n = t.select(&mut rng).expect("a node");
            match t.nodes[n].sketch.as_slice() {
                [Sk::While(a, _), Sk::While(b, _), Sk::S] if *a == l[2] => *b,
                other => panic!("not a second loop: {other:?}"),
            }
        };
        // With the prior, the second loop is on l[2] whatever the random ties; without it, the
        // four conditions come in a random order.
        let with: Vec<Lit> = (0..12).map(|seed| second_loop(true, seed)).collect();
        assert!(with.iter().all(|&c| c == l[2]), "{with:?}");
        let without: std::collections::HashSet<Lit> =
            (0..12).map(|seed| second_loop(false, seed)).collect();
        assert!(without.len() > 1, "{without:?}");
        assert_eq!(newest(&[l[0]], &[l[0], l[1]]), Some(l[1]));
        assert_eq!(newest(&[l[0]], &[l[0]]), None);
    }

    #[test]
    fn unit_holes_between_loops_only() {
        let l = lits();
        let sk = vec![
            Sk::While(
                l[0],
                vec![Sk::While(l[1], vec![Sk::C]), Sk::While(l[2], vec![Sk::C])],
            ),
            Sk::While(l[3], vec![Sk::C]),
            Sk::C,
        ];
        let p = units_between_loops(to_program(&sk));
        // Top level: loop, unit, loop, hole; none before the first loop.
        assert!(matches!(
            p.as_slice(),
            [
                Stmt::While { .. },
                Stmt::Hole(HoleKind::Unit),
                Stmt::While { .. },
                Stmt::Hole(HoleKind::Block)
            ]
        ));
        // Inside the first loop's body too, between its two loops.
        let Stmt::While { body, .. } = &p[0] else {
            unreachable!()
        };
        assert!(matches!(
            body.as_slice(),
            [
                Stmt::While { .. },
                Stmt::Hole(HoleKind::Unit),
                Stmt::While { .. }
            ]
        ));
    }

    #[test]
    fn unvisited_children_first_then_the_best_score() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut t = Tree::new(lits(), 3);
        let mut first = Vec::new();
        for _ in 0..4 {
            let n = t.select(&mut rng).expect("a node");
            assert_eq!(t.nodes[n].parent, Some(0), "the root's children, unvisited");
            assert!(!first.contains(&n), "each unvisited child once");
            first.push(n);
            // One child shines, the others do not.
            let reward = if first.len() == 3 { 0.9 } else { 0.1 };
            t.backpropagate(n, reward);
        }
        assert_eq!(t.nodes[0].visits, 4);
        assert_eq!(t.nodes[0].best, 0.9);
        // All visited: the best child wins (its score 0.9 − 0.2 + Cp·sqrt(ln 4 / 1)), and the
        // walk goes on to its unvisited children.
        let n = t.select(&mut rng).expect("a node");
        assert_eq!(t.nodes[n].parent, Some(first[2]));
    }

    #[test]
    fn exploration_and_the_mean_value_change_the_choice() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let setup = |value: UctValue, cp: f64, rng: &mut rand_chacha::ChaCha8Rng| {
            let mut t = Tree::new(lits(), 3);
            t.value = value;
            t.cp = cp;
            let kids: Vec<usize> = (0..4)
                .map(|_| {
                    let n = t.select(rng).expect("a node");
                    t.backpropagate(n, 0.0);
                    n
                })
                .collect();
            // Child 0: one lucky rollout of 1.0 among many poor ones; child 1: steady 0.6.
            for _ in 0..9 {
                t.backpropagate(kids[0], 0.0);
                t.backpropagate(kids[1], 0.6);
            }
            t.backpropagate(kids[0], 1.0);
            (t, kids)
        };
        // The artifact's value, the best reward below: child 0.
        let (mut t, kids) = setup(UctValue::Best, 0.0, &mut rng);
        let n = t.select(&mut rng).expect("a node");
        assert_eq!(t.nodes[n].parent, Some(kids[0]));
        // The paper's mean: child 1 (0.54 against 0.1).
        let (mut t, kids) = setup(UctValue::Mean, 0.0, &mut rng);
        let n = t.select(&mut rng).expect("a node");
        assert_eq!(t.nodes[n].parent, Some(kids[1]));
        // A large Cp favours the least visited children (2 and 3, one visit each).
        let (mut t, kids) = setup(UctValue::Mean, 10.0, &mut rng);
        let n = t.select(&mut rng).expect("a node");
        let p = t.nodes[n].parent.expect("a parent");
        assert!(p == kids[2] || p == kids[3], "{p}");
    }

    #[test]
    fn exhausted_subtrees_are_never_selected_again() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut t = Tree::new(lits(), 1);
        let mut terminals = std::collections::HashSet::new();
        let mut selections = 0;
        // With one loop at most, the tree is finite: `while (ℓ) { C }; C` for each of 4 literals.
        while let Some(n) = t.select(&mut rng) {
            selections += 1;
            assert!(selections < 100, "the search terminates");
            t.backpropagate(n, 0.0);
            if !has_s(&t.nodes[n].sketch) {
                assert!(
                    terminals.insert(t.nodes[n].sketch.clone()),
                    "selected again"
                );
                t.mark_exhausted(n);
            }
        }
        assert_eq!(terminals.len(), 4);
        assert!(t.nodes[0].exhausted);
    }
}
