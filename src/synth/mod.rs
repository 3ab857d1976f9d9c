//! Reward-guided synthesis (paper Sec. 4): a Monte Carlo tree search over loop sketches whose
//! rollouts are completed by the reward-guided completer.

pub mod checkpoint;
pub mod complete;
pub mod curve;
pub mod exec;
pub mod lift;
pub mod mcts;
pub mod prog;
pub mod rules;
#[cfg(test)]
mod tests;

use crate::domain::{Domain, DomainInfo, Id};
use crate::ir::{Args, Declarations};
use complete::{Budget, Completion, Counters, Elite, Env, Params};
use exec::Table;
use mcts::{Sk, Tree, UctValue};
use prog::{Action, Lit, Names, Stmt};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The search strategies of the paper's Table 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Strategy {
    /// ReGuS: tree search over loop sketches, each completed by the reward-guided completer with
    /// conditionals synthesized on demand.
    #[default]
    Regus,
    /// Sketches enumerated by cost (no tree search), completed by the reward-guided completer.
    EnumSProg,
    /// Tree search over sketches, completed by reward-ranked enumeration without lazy branches
    /// (holes may become `if`s).
    SketEnumR,
    /// Top-down enumeration ranked by reward and cost: no sketches, no lazy branches (holes may
    /// become `if`s and `while`s).
    EnumR,
    /// Top-down enumeration in order of size alone.
    EnumS,
}

/// How to search.
#[derive(Clone, Debug)]
pub struct Config {
    pub strategy: Strategy,
    /// The first search seed; every random choice of the search flows from it too.
    pub seed: u64,
    /// How many seeds a program must solve: `seed`, `seed + 1000`, ... (the artifact's five).
    pub seeds: usize,
    /// Sketch rollouts (completer runs) at most, per round.
    pub rollouts: usize,
    /// At most this many loops in a sketch.
    pub max_loops: usize,
    pub params: Params,
    /// Wall-clock budget of the whole synthesis.
    pub timeout: Option<Duration>,
    /// Held-out seeds `holdout_start..holdout_start + holdout` a solution is validated on.
    pub holdout: u64,
    pub holdout_start: u64,
    /// Held-out seeds `larger_start..larger_start + larger` on which the domain draws larger
    /// worlds than its default (Karel: twice and three times the default side for the tasks
    /// whose generator scales, [`crate::domains::karel::synth::side_for`]). A solution must
    /// succeed on them too; the first that fails joins the search seeds as a held-out seed does.
    /// 0: none.
    pub larger: u64,
    pub larger_start: u64,
    /// Search seeds drawn larger from the start (`larger_search_seeds`): past the held-out
    /// larger seeds, even, so that Karel draws them at twice the default side. A program that
    /// walks the default room by luck scores below 1 on them in the first round, instead of
    /// passing every search seed and failing a larger held-out world a round later.
    pub larger_search: u64,
    /// Rounds of "validate, add a failing held-out seed to the search seeds, search again".
    pub rounds: usize,
    /// The held-out success that ends the rounds (`None`: every held-out seed). A task whose
    /// runs are random beyond the initial state (Fetch's slip) may fail a seed whatever the
    /// program does, and would otherwise search again until its rounds or time run out. The
    /// artifact accepts Fetch programs at 85% (its hook at 90%).
    pub enough: Option<f64>,
    /// Complete this sketch instead of searching for one (`regusc synth --sketch`).
    pub sketch: Option<Vec<Stmt>>,
    /// The sketch `regusc synth` completes when it is given none (`--sketch`), as ReGuS source:
    /// the artifact's start sketch where its search has one (Fetch:
    /// `while (not atGoal(block)) { ?? idle(); }`). `None`: the tree search over sketches.
    pub start_sketch: Option<&'static str>,
    /// Goals below the task's to reach first, in order (doorKey: 0.5, the key).
    pub sub_goals: Vec<f64>,
    /// How many more seeds (`seed + 500`, `seed + 1500`, ...) a program must also reach each goal
    /// on before it counts; the first that fails joins the search seeds and the search goes on
    /// (0: the artifact's way). Unlike held-out validation, this happens inside the completer.
    pub checks: usize,
    /// Sketches put a unit hole (one skill call) before every loop: the artifact's `set_unit`,
    /// which it asks for doorKey but loses to a bug in its settings (`regus-karel.md` §7).
    pub unit_holes: bool,
    /// Sketches put a unit hole (one skill call) between two loops that follow each other, and
    /// nowhere else (doorKey's `pickUp(marker)` between its two loops).
    pub unit_between_loops: bool,
    /// The tree search grows a sketch's top level before its loop bodies: loops in sequence
    /// before loops in loops ([`mcts::children_sequence_first`]).
    pub sequence_first: bool,
    /// The tree search tries unvisited sketches in the order of the reward their newest loop's
    /// condition earned as a sketch's only loop (the artifact's `cond_cost`, which it uses for
    /// cleanHouse alone).
    pub condition_prior: bool,
    /// A round after the first completes the sketch that solved the round before first (with
    /// the failing held-out seed among the search seeds now), and searches the tree from the
    /// root only when that fails. Off: every round searches from the root. On for the Karel
    /// tasks (seeder: 1.8 s instead of 4.7 s); not for MiniGrid, where it kept lockedRoom on a
    /// sketch that only ever reached 96.7%.
    pub keep_sketch: bool,
    /// The exploration constant Cp of the tree search.
    pub cp: f64,
    /// What a sketch node's score is made of.
    pub uct: UctValue,
    /// Raised by another thread (Ctrl-C) to stop the search; the best program so far is returned.
    pub cancel: Option<Arc<AtomicBool>>,
    /// A last word on a solution, as ReGuS source without annotations: `false` rejects it and the
    /// search goes on (the curriculum's `also`: the skill must serve later tasks too).
    pub accept: Option<Accept>,
    /// Library modules the program imports (curriculum skills offered as actions).
    pub imports: Vec<String>,
    /// Told of every pop of the completer's queue, in order (`regusc synth --search-log`).
    pub search_log: Option<SearchLog>,
    /// Before the solution is written, widen its calls' conditions over every seed it was run on
    /// (search, check and held-out seeds): the artifact's `execute_and_update`, which its
    /// curriculum applies to each program, so that the annotations hold on all of them.
    /// Otherwise they are what the search inferred.
    pub widen: bool,
    /// Stop the tree search once this many skills were applied in all (the artifact's highway
    /// search stops after 2·10⁵ environment steps); checked between rollouts.
    pub max_env_steps: Option<u64>,
    /// Deepening (0 or 1: off): once 16 fresh completions in a row brought no better reward,
    /// the completed sketch of the best reward is completed again with twice the pops it had
    /// last, up to this many times the pops. A round of the artifact's search completes each
    /// sketch once with the same pops, and a search seed whose sketch needs more than that (maze
    /// `--seed 1`: 50 000 pops on `while (not present(marker)) { ?? }`) never finds it, however
    /// long it runs.
    pub deepen: u32,
    /// Sketches may also loop on `true` (`while (true) { ?? }`, the artifact's `WHILE(all_true)`),
    /// which runs until the fuel is spent: highway's way.
    pub loop_true: bool,
    /// Maximizing: how many selection seeds (`select_start..select_start + select`, never a
    /// search or held-out seed) the best complete programs of the search (`Params::elite` of
    /// them) are run on; the one with the best mean there is the result. 0: the best on the
    /// search seeds is the result (the artifact's way).
    pub select: u64,
    pub select_start: u64,
    /// The horizon curriculum: before the task's fuel, the search drives these many skills and
    /// a program counts once it survives that long on every search seed (highway: the
    /// artifact's 10 and 20 before its 30). Empty: none.
    pub horizons: Vec<u64>,
    /// The task's vocabulary when it is narrower than the domain's: the predicate instances and
    /// actions the search may use, as written (`atGoal(block)`, `idle()`). `None`: all of them.
    /// The artifact's Fetch pick-and-place searches over the block's predicates and skills
    /// alone; the domain also declares the hook's.
    pub vocabulary: Option<TaskVocabulary>,
    /// Stop the search, as at a timeout, once the process holds this much memory.
    pub max_memory: Option<Arc<complete::MemoryBound>>,
    /// Write the search's state to a file between rollouts ([`checkpoint`]).
    pub checkpoint: Option<checkpoint::Checkpointing>,
    /// Go on from this state instead of starting afresh: a search with the same settings
    /// resumed from any of its checkpoints finds what it would have found uninterrupted.
    pub resume: Option<Box<checkpoint::Checkpoint>>,
}

/// Predicate instances and actions of a task's search, as written.
#[derive(Clone, Copy, Debug)]
pub struct TaskVocabulary {
    pub predicates: &'static [&'static str],
    pub actions: &'static [&'static str],
    /// Those of `actions` whose conditions stay `true` ([`prog::Action::unconditioned`]).
    pub unconditioned: &'static [&'static str],
}

impl TaskVocabulary {
    /// `full` narrowed to these names.
    pub fn narrow(&self, full: &Vocabulary) -> Result<Vocabulary, String> {
        let own = |names: &[&str]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let mut v = full.restrict(&own(self.predicates), &own(self.actions))?;
        for a in v.actions.iter_mut() {
            a.unconditioned = self.unconditioned.contains(&a.text.as_str());
        }
        Ok(v)
    }
}

impl Config {
    /// The held-out seeds.
    pub fn holdout_range(&self) -> std::ops::Range<u64> {
        self.holdout_start..self.holdout_start + self.holdout
    }

    /// The held-out seeds of larger worlds (empty unless `larger`).
    pub fn larger_range(&self) -> std::ops::Range<u64> {
        self.larger_start..self.larger_start + self.larger
    }

    /// The search seeds of larger worlds ([`Config::larger_search`]): even seeds from
    /// `larger_start + larger + 2·larger_search·seed` on, disjoint from the held-out ones.
    pub fn larger_search_seeds(&self) -> impl Iterator<Item = u64> + '_ {
        let first = self.larger_start + self.larger + 2 * self.larger_search * self.seed;
        (0..self.larger_search).map(move |k| first + 2 * k)
    }

    /// The seeds goals are checked on: between the search seeds, never held-out ones.
    pub fn select_range(&self) -> std::ops::Range<u64> {
        self.select_start..self.select_start + self.select
    }

    pub fn check_seeds(&self) -> impl Iterator<Item = u64> + '_ {
        (0..self.checks as u64)
            .map(|k| self.seed + 500 + 1000 * k)
            .filter(|s| !self.holdout_range().contains(s))
    }
}

impl Config {
    /// The start sketch a search with `strategy` completes when it is given no sketch of its own:
    /// [`Config::start_sketch`] for the ReGuS strategy; the ablations search as they are.
    pub fn start_for(&self, strategy: Strategy) -> Option<&'static str> {
        self.start_sketch.filter(|_| strategy == Strategy::Regus)
    }
}

impl Default for Config {
    fn default() -> Config {
        Config {
            strategy: Strategy::Regus,
            seed: 0,
            seeds: 5,
            rollouts: 1000,
            max_loops: 3,
            params: Params::default(),
            timeout: None,
            holdout: 1000,
            holdout_start: 100_000,
            larger: 0,
            larger_start: 300_000,
            larger_search: 0,
            rounds: 20,
            sketch: None,
            start_sketch: None,
            sub_goals: Vec::new(),
            checks: 0,
            unit_holes: false,
            unit_between_loops: false,
            sequence_first: false,
            condition_prior: false,
            keep_sketch: false,
            cp: 0.2,
            uct: UctValue::Best,
            cancel: None,
            accept: None,
            imports: Vec::new(),
            search_log: None,
            widen: false,
            max_env_steps: None,
            deepen: 0,
            loop_true: false,
            select: 0,
            select_start: 200_000,
            horizons: Vec::new(),
            vocabulary: None,
            enough: None,
            max_memory: None,
            checkpoint: None,
            resume: None,
        }
    }
}

/// One pop of the completer's queue: what it popped and why it stopped there.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LoggedPop {
    /// The round of held-out validation (from 1).
    pub round: usize,
    /// Pops so far in this completion, this one included (1: a new completion began).
    pub pop: usize,
    /// The goal searched for: 0 is the first sub-goal (or the task's goal without sub-goals).
    pub stage: usize,
    pub queue: usize,
    pub priority: f64,
    pub mean_reward: f64,
    /// The index of the search seed its run paused on (check seeds that joined come last).
    pub seed_index: usize,
    /// Skill calls in the program (its structural cost).
    pub size: usize,
    /// `hole block at 0/1.1`, `breakpoint at 2`, `done fuel`: where its run paused, as a path of
    /// statement indices (`.1`: the `else` branch).
    pub stop: String,
    pub children: usize,
    /// The program, holes as `??`, without annotations.
    pub program: String,
}

/// A search log (`Config::search_log`).
#[derive(Clone)]
pub struct SearchLog(pub Arc<dyn Fn(&LoggedPop) + Send + Sync>);

impl std::fmt::Debug for SearchLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SearchLog(..)")
    }
}

fn path_text(path: &prog::Path) -> String {
    path.iter()
        .map(|(i, b)| {
            if *b == 0 {
                i.to_string()
            } else {
                format!("{i}.{b}")
            }
        })
        .collect::<Vec<_>>()
        .join("/")
}

fn stop_text(stop: &exec::Stop) -> String {
    match stop {
        exec::Stop::Hole { path, kind, .. } => {
            let kind = match kind {
                prog::HoleKind::Block => "block",
                prog::HoleKind::Branch => "branch",
                prog::HoleKind::Unit => "unit",
            };
            format!("hole {kind} at {}", path_text(path))
        }
        exec::Stop::Breakpoint { path, .. } => format!("breakpoint at {}", path_text(path)),
        exec::Stop::Done(t) => format!("done {}", t.as_str()),
    }
}

/// A predicate on solutions (`Config::accept`).
#[derive(Clone)]
pub struct Accept(pub Arc<dyn Fn(&str) -> bool + Send + Sync>);

impl std::fmt::Debug for Accept {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Accept(..)")
    }
}

/// Figures of the validation on held-out seeds.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Validation {
    pub seeds: std::ops::Range<u64>,
    /// How many of `seeds` count: those that never joined the search seeds.
    pub counted: usize,
    #[serde(with = "checkpoint::bits")]
    pub mean_reward: f64,
    #[serde(with = "checkpoint::bits")]
    pub success_rate: f64,
    pub first_failure: Option<u64>,
    /// The same figures on the held-out seeds of larger worlds (`Config::larger`), if any.
    #[serde(default)]
    pub larger: Option<Box<Validation>>,
}

impl Validation {
    /// The share of every counted held-out seed, larger worlds included, that succeeded.
    pub fn overall_success(&self) -> f64 {
        let (mut good, mut n) = (self.success_rate * self.counted as f64, self.counted as f64);
        if let Some(l) = &self.larger {
            good += l.success_rate * l.counted as f64;
            n += l.counted as f64;
        }
        if n > 0.0 {
            good / n
        } else {
            self.success_rate
        }
    }

    /// The first failing seed: of the default worlds, else of the larger ones.
    pub fn first_failing(&self) -> Option<u64> {
        self.first_failure
            .or_else(|| self.larger.as_ref().and_then(|l| l.first_failure))
    }
}

/// How the result of a maximizing search was chosen among its best complete programs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Selection {
    pub seeds: std::ops::Range<u64>,
    /// How many of `seeds` count (those that are not search seeds).
    pub counted: usize,
    /// How many programs were compared.
    pub candidates: usize,
    /// The chosen one's rank on the search seeds (0: the best there) and its mean reward on
    /// the selection seeds.
    pub rank: usize,
    #[serde(with = "checkpoint::bits")]
    pub mean_reward: f64,
    /// The mean on the selection seeds of the best program on the search seeds.
    #[serde(with = "checkpoint::bits")]
    pub first_mean_reward: f64,
}

/// What a synthesis found and what it cost.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Synthesis {
    /// A program reaching the goal on every search seed, as annotated ReGuS (canonical layout).
    pub source: Option<String>,
    /// The same, or else the best partial program seen, without holes and annotations, for the
    /// record.
    pub best_source: Option<String>,
    pub search_seeds: Vec<u64>,
    /// The check seeds a solution also reached the goal on (`Config::check_seeds`).
    pub check_seeds: Vec<u64>,
    /// Mean reward of the program on the search seeds (the best one seen when nothing was found).
    #[serde(with = "checkpoint::bits")]
    pub search_reward: f64,
    pub validation: Option<Validation>,
    /// Maximizing with selection seeds: how the result was chosen.
    pub selection: Option<Selection>,
    /// The rounds ended because the held-out success reached this rate ([`Config::enough`]).
    #[serde(with = "checkpoint::bits_opt")]
    pub enough: Option<f64>,
    pub rollouts: usize,
    pub rounds: usize,
    pub counters: Counters,
    pub elapsed: Duration,
    /// True when the time budget ran out.
    pub timed_out: bool,
    /// True when the cancel flag stopped the search.
    pub cancelled: bool,
    /// True when the memory bound stopped the search (`Config::max_memory`).
    #[serde(default)]
    pub out_of_memory: bool,
    /// Every sketch the search completed, in order, over all rounds (for reports).
    pub rollout_log: Vec<Rollout>,
    /// Every round of search and held-out validation, in order (for reports).
    pub round_log: Vec<Round>,
    /// Why a checkpoint could not be written (the first failure), when one could not.
    #[serde(skip)]
    pub checkpoint_error: Option<String>,
    /// The program on the held-out seeds of the domain's other tasks it is also meant for
    /// (highway: the other density), filled in by the command line.
    #[serde(default)]
    pub companions: Vec<Companion>,
}

/// A found program's held-out figures on another task than the one searched ([`Synthesis`]),
/// counted as the searched task's are ([`held_out`]).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Companion {
    pub task: String,
    pub figures: Validation,
}

/// One sketch the search completed (a rollout), and what its completion reached.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Rollout {
    /// The round (1-based).
    pub round: usize,
    /// The sketch as ReGuS, holes as `??`.
    pub sketch: String,
    /// The best mean reward its completion reached on the round's search seeds.
    #[serde(with = "checkpoint::bits")]
    pub reward: f64,
    /// Whether its completion solved the round's search seeds.
    pub solved: bool,
    /// The search's counters and time after it.
    pub counters: Counters,
    pub elapsed: Duration,
}

/// One round: a search on `search_seeds`, then the validation of what it found.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Round {
    /// 1-based.
    pub round: usize,
    pub search_seeds: Vec<u64>,
    /// Rollouts in this round.
    pub rollouts: usize,
    /// Whether the round's search found a program (for a maximizing search: its best one).
    pub found: bool,
    pub validation: Option<Validation>,
    /// Whether this round's program became the result (it generalized best so far).
    pub kept: bool,
    /// The held-out seed that joined the search seeds for the next round.
    pub joined: Option<u64>,
}

/// What the progress callback sees after every rollout.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// The round (1-based): each round searches on one more seed than the last.
    pub round: usize,
    /// Rollouts so far, over all rounds.
    pub rollouts: usize,
    /// The best mean reward on this round's search seeds.
    pub best: f64,
    pub counters: Counters,
    pub elapsed: Duration,
}

/// The predicate instances and actions of a domain, as the synthesizer enumerates them.
pub struct Vocabulary {
    pub instances: Vec<(Id, Args)>,
    pub instance_names: Vec<String>,
    pub actions: Vec<Action>,
    pub inverse: Vec<(u16, u16)>,
    inverse_names: &'static [(&'static str, &'static str)],
    /// The domain's `establishes`, as (skill, predicate) host ids.
    establish: Vec<(Id, Id)>,
    /// Instances left out of the abstract state, a bit each (the artifact leaves `has_key` out
    /// of LockedRoom's): conditions may test them, inferred conditions never mention them.
    pub unobserved: u64,
}

impl Vocabulary {
    pub fn new(decls: &Declarations, info: &DomainInfo) -> Vocabulary {
        let mut instances = Vec::new();
        let mut instance_names = Vec::new();
        for (host, args, text) in decls.instances(&decls.predicates).into_iter().take(64) {
            let a: Vec<crate::ir::Arg> = args.iter().map(|&o| crate::ir::Arg::object(o)).collect();
            instances.push((host, Args::new(&a)));
            instance_names.push(text);
        }
        let mut actions = Vec::new();
        for (host, args, text) in decls.instances(&decls.skills) {
            let name = decls
                .skills
                .iter()
                .find(|d| d.host == host)
                .map_or_else(String::new, |d| d.name.clone());
            let a: Vec<crate::ir::Arg> = args.iter().map(|&o| crate::ir::Arg::object(o)).collect();
            actions.push(Action {
                skill: host,
                args: Args::new(&a),
                text,
                name,
                call: None,
                unconditioned: false,
            });
        }
        let mut v = Vocabulary {
            instances,
            instance_names,
            actions,
            inverse: Vec::new(),
            inverse_names: info.inverse_skills,
            establish: info
                .establishes
                .iter()
                .filter_map(|(skill, pred)| Some((info.skill_id(skill)?, info.predicate_id(pred)?)))
                .collect(),
            unobserved: 0,
        };
        v.index_inverses();
        v
    }

    fn index_inverses(&mut self) {
        self.inverse.clear();
        for (x, y) in self.inverse_names {
            for (i, a) in self.actions.iter().enumerate() {
                for (j, b) in self.actions.iter().enumerate() {
                    if a.name == *x && b.name == *y && a.call.is_none() && b.call.is_none() {
                        self.inverse.push((i as u16, j as u16));
                    }
                }
            }
        }
    }

    /// What synthesized programs are made of, for `exec`.
    pub fn table(&self) -> Table<'_> {
        Table {
            instances: &self.instances,
            actions: &self.actions,
            unobserved: self.unobserved,
        }
    }

    /// The index of the predicate instance written `name` (`present(goal)`).
    fn instance_index(&self, name: &str) -> Result<usize, String> {
        self.instance_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| format!("no predicate instance `{name}`"))
    }

    /// The instances whose names are not in `names`, a bit each.
    pub fn instances_outside(&self, names: &[String]) -> u64 {
        self.instance_names
            .iter()
            .enumerate()
            .filter(|(_, n)| !names.contains(n))
            .fold(0, |m, (i, _)| m | 1 << i)
    }

    /// The predicate instance written `name` (`present(goal)`), if there is one.
    pub fn instance_named(&self, name: &str) -> Option<(Id, Args)> {
        self.instance_index(name).ok().map(|i| self.instances[i])
    }

    /// Leave these predicate instances out of the abstract state.
    pub fn leave_out(&mut self, predicates: &[String]) -> Result<(), String> {
        for p in predicates {
            self.unobserved |= 1 << self.instance_index(p)?;
        }
        Ok(())
    }

    /// Keep only the predicate instances and actions named (as written: `present(goal)`,
    /// `turnLeft()`); `Err` names one that is not in the vocabulary.
    pub fn restrict(
        &self,
        predicates: &[String],
        actions: &[String],
    ) -> Result<Vocabulary, String> {
        let mut v = Vocabulary {
            instances: Vec::new(),
            instance_names: Vec::new(),
            actions: Vec::new(),
            inverse: Vec::new(),
            inverse_names: self.inverse_names,
            establish: self.establish.clone(),
            unobserved: 0,
        };
        for p in predicates {
            let i = self.instance_index(p)?;
            v.instances.push(self.instances[i]);
            v.instance_names.push(p.clone());
        }
        for a in actions {
            let action = self
                .actions
                .iter()
                .find(|x| x.text == *a)
                .ok_or_else(|| format!("no action `{a}`"))?;
            v.actions.push(action.clone());
        }
        v.index_inverses();
        Ok(v)
    }

    /// Offer a library procedure call as one more action (`text`: `get(key)`).
    pub fn add_call(&mut self, text: String, name: String, program: crate::ir::Program) {
        self.actions.push(Action {
            skill: 0,
            args: Args::default(),
            text,
            name,
            call: Some(prog::Callee(std::sync::Arc::new(program))),
            unconditioned: false,
        });
    }

    pub fn literals(&self) -> Vec<Lit> {
        prog::literals(self.instances.len())
    }

    /// Per action, the predicate instances it always makes true, a bit each (the domain's
    /// `establishes`: `put(marker)` makes `present(marker)` true). Procedure calls make none.
    pub fn establishes(&self) -> Vec<u64> {
        self.actions
            .iter()
            .map(|a| {
                if a.call.is_some() {
                    return 0;
                }
                // The instances of a predicate the skill establishes, on the skill's objects.
                self.instances
                    .iter()
                    .enumerate()
                    .filter(|(_, (pred, args))| {
                        *args == a.args && self.establish.contains(&(a.skill, *pred))
                    })
                    .fold(0, |m, (i, _)| m | 1 << i)
            })
            .collect()
    }

    fn names(&self) -> Names<'_> {
        Names {
            instances: &self.instance_names,
            actions: &self.actions,
        }
    }
}

/// The held-out validation of a synthesized program through the real pipeline: compile `source` in
/// `session` and run it on `seeds` in parallel, each from `fresh()` reset on the seed; the rewards
/// come in seed order. A program that does not compile scores −∞ everywhere.
pub fn validate<D: Domain + Send>(
    session: crate::session::Session,
    source: &str,
    seeds: std::ops::Range<u64>,
    fresh: &(dyn Fn() -> D + Sync),
) -> Vec<f64> {
    validate_with(session, source, seeds, fresh, &|d: &mut D, seed| {
        d.reset_seed(seed)
    })
}

/// [`validate`] with each episode started by `reset(episode, seed)` instead of its
/// `reset_seed` (the synthesizer's seeds of larger worlds, `Config::larger`).
pub fn validate_with<D: Domain + Send>(
    mut session: crate::session::Session,
    source: &str,
    seeds: std::ops::Range<u64>,
    fresh: &(dyn Fn() -> D + Sync),
    reset: &(dyn Fn(&mut D, u64) + Sync),
) -> Vec<f64> {
    use rayon::prelude::*;
    let id = session.add_source("<synthesized>", source);
    let Some(program) = session.compile(id).program else {
        return seeds.map(|_| f64::NEG_INFINITY).collect();
    };
    seeds
        .into_par_iter()
        .map_init(fresh, |d, seed| {
            reset(d, seed);
            crate::eval::run(&program, d, crate::eval::Limits::default()).reward
        })
        .collect()
}

/// Synthesize a program for the environment `make(seed)` builds (reset on that seed).
/// `validate(source, seeds)` runs a candidate solution, as ReGuS source, on held-out seeds and returns
/// its rewards (the caller compiles it with the real checker and interpreter). `progress` is called
/// after every rollout.
pub fn synthesize<D: Domain + Clone + Send + Sync>(
    vocab: &Vocabulary,
    info: &DomainInfo,
    make: &dyn Fn(u64) -> D,
    validate: &dyn Fn(&str, std::ops::Range<u64>) -> Vec<f64>,
    cfg: &Config,
    progress: &mut dyn FnMut(&Progress),
) -> Synthesis {
    let resume = cfg.resume.as_deref();
    // A resumed search counts its time on from its checkpoint's.
    let now = Instant::now();
    let started = resume
        .and_then(|c| now.checked_sub(c.elapsed))
        .unwrap_or(now);
    let stop = Budget {
        deadline: cfg.timeout.map(|t| started + t),
        cancel: cfg.cancel.as_deref(),
        memory: cfg.max_memory.as_deref(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
    let table = vocab.table();
    let mut search_seeds: Vec<u64> = (0..cfg.seeds.max(1) as u64)
        .map(|k| cfg.seed + 1000 * k)
        .chain(cfg.larger_search_seeds())
        .collect();
    let mut counters = Counters::default();
    let mut kept: Option<Vec<Stmt>> = None;
    let mut writer = cfg.checkpoint.clone().map(checkpoint::Writer::new);
    let mut result = Synthesis {
        source: None,
        best_source: None,
        search_seeds: search_seeds.clone(),
        check_seeds: cfg.check_seeds().collect(),
        search_reward: 0.0,
        validation: None,
        selection: None,
        enough: None,
        rollouts: 0,
        rounds: 0,
        counters,
        elapsed: Duration::ZERO,
        timed_out: false,
        cancelled: false,
        out_of_memory: false,
        rollout_log: Vec::new(),
        round_log: Vec::new(),
        checkpoint_error: None,
        companions: Vec::new(),
    };
    let names = vocab.names();
    let establishes = vocab.establishes();
    // The sketch that solved the last round (tree strategies only).
    let mut solved_by: Option<Vec<Sk>> = None;
    let mut first_round = 0;
    let mut resumed_search = None;
    if let Some(c) = resume {
        rng = c.rng.clone();
        search_seeds = c.search_seeds.clone();
        counters = c.counters;
        kept = c.kept.clone();
        solved_by = c.solved_by.clone();
        result = c.result.clone();
        first_round = c.round;
        resumed_search = c.search.clone();
    }
    for round in first_round..cfg.rounds.max(1) {
        result.rounds = round + 1;
        // The state as this round starts, for its checkpoints.
        let at_start = writer
            .as_ref()
            .map(|_| (result.clone(), kept.clone(), solved_by.clone()));
        let resumed = resumed_search.take();
        let checkpoint_of = |search: Option<checkpoint::SearchState>,
                             rng: &ChaCha8Rng,
                             counters: &Counters,
                             log: &[Rollout],
                             settings: &serde_json::Value| {
            let (r, kept, solved_by) = at_start.clone().expect("checkpointing");
            checkpoint::Checkpoint {
                version: checkpoint::VERSION,
                settings: settings.clone(),
                round,
                search_seeds: search_seeds.clone(),
                kept,
                solved_by,
                result: Synthesis {
                    rollout_log: log.to_vec(),
                    ..r
                },
                counters: *counters,
                elapsed: started.elapsed(),
                rng: rng.clone(),
                search,
            }
        };
        if resumed.is_none() && !stop.now() {
            if let Some(w) = writer.as_mut() {
                let cp = checkpoint_of(None, &rng, &counters, &result.rollout_log, w.settings());
                w.offer(cp);
            }
        }
        let starts: Vec<D> = search_seeds.iter().map(|&s| make(s)).collect();
        let checks: Vec<D> = result.check_seeds.iter().map(|&s| make(s)).collect();
        let accept = cfg.accept.as_ref().map(|a| {
            let names = &names;
            move |p: &[Stmt]| {
                let mut p = p.to_vec();
                prog::strip_holes(&mut p);
                (a.0)(&render(names, &p, info, &cfg.imports, false))
            }
        });
        // Maximizing, nothing is a solution: the best complete program is the result, and
        // the domain's goal only says which held-out runs succeed.
        let success_goal = starts.first().map_or(1.0, Domain::goal_reward);
        let goal = if cfg.params.maximize {
            f64::INFINITY
        } else {
            success_goal
        };
        let mut goals: Vec<f64> = cfg
            .sub_goals
            .iter()
            .copied()
            .filter(|g| *g < goal)
            .collect();
        goals.push(goal);
        let on_pop = cfg.search_log.as_ref().map(|log| {
            let names = &names;
            move |p: &complete::Pop<'_>| {
                (log.0)(&LoggedPop {
                    round: round + 1,
                    pop: p.pops,
                    stage: p.stage,
                    queue: p.queue,
                    priority: p.priority,
                    mean_reward: p.mean,
                    seed_index: p.search,
                    size: prog::actions(p.prog),
                    stop: stop_text(p.stop),
                    children: p.children,
                    program: {
                        let text = names.source(p.prog, false);
                        crate::fmt::format_source(&text).unwrap_or(text)
                    },
                })
            }
        });
        let env = Env {
            starts: &starts,
            table: &table,
            goals: &goals,
            inverse: &vocab.inverse,
            establishes: &establishes,
            checks: &checks,
            accept: accept.as_ref().map(|f| f as &complete::AcceptFn),
            on_pop: on_pop.as_ref().map(|f| f as &complete::PopFn),
            horizons: &cfg.horizons,
        };
        let before = result.rollouts;
        let mut report = |p: &Progress| {
            progress(&Progress {
                round: round + 1,
                rollouts: before + p.rollouts,
                ..*p
            })
        };
        let mut offer =
            |s: checkpoint::SearchState, rng: &ChaCha8Rng, counters: &Counters, log: &[Rollout]| {
                if let Some(w) = writer.as_mut() {
                    let cp = checkpoint_of(Some(s), rng, counters, log, w.settings());
                    w.offer(cp);
                }
            };
        let (found, mut best, best_program, elite, rollouts) = search(
            &env,
            vocab,
            cfg,
            solved_by.as_deref().filter(|_| cfg.keep_sketch),
            &mut rng,
            &mut counters,
            &stop,
            started,
            &mut report,
            &mut result.rollout_log,
            Boundary {
                resume: resumed,
                offer: if cfg.checkpoint.is_some() {
                    Some(&mut offer)
                } else {
                    None
                },
            },
        );
        let found = match found {
            None if cfg.params.maximize => {
                match select(&elite, cfg, &search_seeds, &names, info, validate) {
                    Some((selection, program, mean)) => {
                        result.selection = Some(selection);
                        best = mean;
                        Some((program, None))
                    }
                    None => best_program.clone().map(|p| (p, None)),
                }
            }
            f => f,
        };
        let found = found.map(|(program, sketch)| {
            solved_by = sketch;
            program
        });
        result.rollouts += rollouts;
        result.counters = counters;
        for r in &mut result.rollout_log[before..] {
            r.round = round + 1;
        }
        let mut record = Round {
            round: round + 1,
            search_seeds: search_seeds.clone(),
            rollouts,
            found: found.is_some(),
            validation: None,
            kept: false,
            joined: None,
        };
        let Some(mut program) = found else {
            result.round_log.push(record);
            if result.source.is_none() {
                // Nothing solved the search seeds yet: keep the best partial program for the record.
                result.search_seeds = search_seeds.clone();
                result.search_reward = best;
                if let Some(mut p) = best_program {
                    prog::strip_holes(&mut p);
                    result.best_source = Some(render(&names, &p, info, &cfg.imports, false));
                }
            }
            break;
        };
        prog::strip_holes(&mut program);
        let source = render(&names, &program, info, &cfg.imports, true);
        let mut validation = validation(
            validate(&source, cfg.holdout_range()),
            cfg.holdout_range(),
            &search_seeds,
            success_goal,
        );
        if cfg.larger > 0 {
            validation.larger = Some(Box::new(self::validation(
                validate(&source, cfg.larger_range()),
                cfg.larger_range(),
                &search_seeds,
                success_goal,
            )));
        }
        // Keep the program that generalizes best (the earliest on ties): a later round may solve
        // its seeds with a program that does worse on the held-out ones.
        let better = result
            .validation
            .as_ref()
            .is_none_or(|v| validation.overall_success() > v.overall_success());
        if better {
            // Widened once, when the rounds are over: only the kept program is written.
            kept = Some(program);
            result.source = Some(source.clone());
            result.best_source = Some(source);
            result.search_seeds = search_seeds.clone();
            result.search_reward = if cfg.params.maximize { best } else { 1.0 };
            result.validation = Some(validation.clone());
        }
        record.kept = better;
        record.validation = Some(validation.clone());
        let enough = cfg
            .enough
            .is_some_and(|rate| validation.overall_success() >= rate);
        if enough && better {
            result.enough = cfg.enough;
        }
        match validation.first_failing() {
            Some(seed)
                if !enough && round + 1 < cfg.rounds && !stop.now() && !cfg.params.maximize =>
            {
                // Search again with the failing state among the search seeds.
                record.joined = Some(seed);
                result.round_log.push(record);
                search_seeds.push(seed);
            }
            _ => {
                result.round_log.push(record);
                break;
            }
        }
    }
    if let Some(mut program) = kept.filter(|_| cfg.widen) {
        let seeds: Vec<u64> = result
            .search_seeds
            .iter()
            .chain(&result.check_seeds)
            .copied()
            .chain(cfg.holdout_range())
            .chain(cfg.larger_range())
            .collect();
        replay_parallel(&mut program, vocab, &seeds, make);
        let source = render(&names, &program, info, &cfg.imports, true);
        result.source = Some(source.clone());
        result.best_source = Some(source);
    }
    result.cancelled = stop.cancelled();
    result.out_of_memory = !result.cancelled && stop.out_of_memory();
    result.timed_out = !result.cancelled && !result.out_of_memory && stop.now();
    result.elapsed = started.elapsed();
    result.checkpoint_error = writer.and_then(checkpoint::Writer::finish);
    result
}

/// A round's tree search and its checkpoints: the state to go on from, and where to offer the
/// state after every rollout.
type Offer<'a> = &'a mut dyn FnMut(checkpoint::SearchState, &ChaCha8Rng, &Counters, &[Rollout]);

struct Boundary<'a> {
    resume: Option<checkpoint::SearchState>,
    offer: Option<Offer<'a>>,
}

/// Maximizing: the program of `elite` with the best mean on the selection seeds (the better
/// one on the search seeds on ties), with how it was chosen and its mean on the search seeds.
/// `None` without selection seeds or candidates.
fn select(
    elite: &Elite,
    cfg: &Config,
    search_seeds: &[u64],
    names: &Names<'_>,
    info: &DomainInfo,
    validate: &dyn Fn(&str, std::ops::Range<u64>) -> Vec<f64>,
) -> Option<(Selection, Vec<Stmt>, f64)> {
    if cfg.select == 0 || elite.programs.is_empty() {
        return None;
    }
    let seeds = cfg.select_range();
    let counted = seeds.clone().filter(|s| !search_seeds.contains(s)).count();
    let mut means = Vec::with_capacity(elite.programs.len());
    for (_, p) in &elite.programs {
        let mut p = p.clone();
        prog::strip_holes(&mut p);
        let source = render(names, &p, info, &cfg.imports, false);
        let rewards = validate(&source, seeds.clone());
        let total: f64 = seeds
            .clone()
            .zip(&rewards)
            .filter(|(s, _)| !search_seeds.contains(s))
            .map(|(_, r)| r)
            .sum();
        means.push(total / counted.max(1) as f64);
    }
    // The first of the best (elite is in order of the search seeds' mean).
    let rank = (0..means.len()).fold(0, |b, i| if means[i] > means[b] { i } else { b });
    let (train, program) = elite.programs[rank].clone();
    let selection = Selection {
        seeds,
        counted,
        candidates: means.len(),
        rank,
        mean_reward: means[rank],
        first_mean_reward: means[0],
    };
    Some((selection, program, train))
}

/// Held-out figures of a program from its `rewards` on `seeds`: a run succeeds when it reaches
/// `goal` (the domain's [`Domain::goal_reward`]; highway's 0: no crash).
pub fn held_out(rewards: Vec<f64>, seeds: std::ops::Range<u64>, goal: f64) -> Validation {
    validation(rewards, seeds, &[], goal)
}

/// Held-out figures of a program that reached the goal on `search_seeds`: its rewards on
/// `seeds`, leaving out the seeds that joined the search in earlier rounds.
fn validation(
    rewards: Vec<f64>,
    seeds: std::ops::Range<u64>,
    search_seeds: &[u64],
    goal: f64,
) -> Validation {
    let mut total = 0.0;
    let mut counted = 0usize;
    let mut failures = 0usize;
    let mut first_failure = None;
    for (seed, r) in seeds.clone().zip(&rewards) {
        if search_seeds.contains(&seed) {
            continue;
        }
        counted += 1;
        total += r;
        if *r < goal - 1e-9 {
            failures += 1;
            first_failure.get_or_insert(seed);
        }
    }
    let n = counted.max(1) as f64;
    Validation {
        seeds,
        counted,
        mean_reward: total / n,
        success_rate: 1.0 - failures as f64 / n,
        first_failure,
        larger: None,
    }
}

/// A solution, and the tree's sketch it completes, as rolled out (`None` without a tree).
type Solved = (Vec<Stmt>, Option<Vec<Sk>>);

/// One round of tree search: (solution, best reward, best program, rollouts). `first`: a sketch
/// to complete before the tree search (the one that solved the last round).
#[allow(clippy::too_many_arguments)]
fn search<D: Domain + Clone + Send + Sync>(
    env: &Env<'_, D>,
    vocab: &Vocabulary,
    cfg: &Config,
    first: Option<&[Sk]>,
    rng: &mut ChaCha8Rng,
    counters: &mut Counters,
    stop: &Budget,
    started: Instant,
    progress: &mut dyn FnMut(&Progress),
    log: &mut Vec<Rollout>,
    boundary: Boundary<'_>,
) -> (Option<Solved>, f64, Option<Vec<Stmt>>, Elite, usize) {
    let Boundary {
        resume,
        offer: mut offer_state,
    } = boundary;
    let names = vocab.names();
    let note = |log: &mut Vec<Rollout>,
                sketch: &[Stmt],
                reward: f64,
                solved: bool,
                counters: &Counters| {
        let text = names.source(sketch, false);
        log.push(Rollout {
            round: 0,
            sketch: crate::fmt::format_source(&text).unwrap_or(text),
            reward,
            solved,
            counters: *counters,
            elapsed: started.elapsed(),
        });
    };
    let single = match cfg.strategy {
        _ if cfg.sketch.is_some() => cfg.sketch.clone().map(|s| (s, cfg.params)),
        Strategy::EnumR | Strategy::EnumS => Some((
            vec![Stmt::Hole(prog::HoleKind::Block)],
            complete::Params {
                lazy_branches: false,
                structures: complete::Structures::BranchesAndLoops,
                reward_guided: cfg.strategy == Strategy::EnumR,
                // One long enumeration instead of many sketches.
                pops: cfg.params.pops.saturating_mul(cfg.rollouts.max(1)),
                pops_multi_loop: cfg.params.pops.saturating_mul(cfg.rollouts.max(1)),
                ..cfg.params
            },
        )),
        _ => None,
    };
    if let Some((sketch, params)) = single {
        let c = complete::complete(sketch.clone(), env, params, rng, counters, stop);
        note(log, &sketch, c.best, c.solution.is_some(), counters);
        progress(&Progress {
            round: 1,
            rollouts: 1,
            best: if c.solution.is_some() { 1.0 } else { c.best },
            counters: *counters,
            elapsed: started.elapsed(),
        });
        let best = if c.solution.is_some() { 1.0 } else { c.best };
        return (
            c.solution.map(|p| (p, None)),
            best,
            c.best_program,
            c.elite,
            1,
        );
    }
    let params = match cfg.strategy {
        Strategy::SketEnumR => complete::Params {
            lazy_branches: false,
            structures: complete::Structures::Branches,
            ..cfg.params
        },
        _ => cfg.params,
    };
    // enum-s+prog: the sketches in order of size, breadth first, instead of the tree search.
    let mut by_size: std::collections::VecDeque<Vec<Sk>> =
        std::collections::VecDeque::from([vec![Sk::S]]);
    let mut literals = vocab.literals();
    if cfg.loop_true {
        literals.insert(0, Lit::TRUE);
    }
    let mut tree = Tree::new(literals, cfg.max_loops);
    tree.unit = cfg.unit_holes;
    tree.sequence_first = cfg.sequence_first;
    tree.condition_prior = cfg.condition_prior;
    tree.cp = cfg.cp;
    tree.value = cfg.uct;
    let mut cache: HashMap<Vec<Sk>, f64> = HashMap::new();
    // What a rollout of a sketch completes.
    let rollout_program = |key: &[Sk]| {
        let program = mcts::to_program(key);
        if cfg.unit_between_loops {
            mcts::units_between_loops(program)
        } else {
            program
        }
    };
    let mut rollouts = 0;
    let mut best = if cfg.params.maximize {
        f64::NEG_INFINITY
    } else {
        0.0f64
    };
    let mut best_program = None;
    let mut elite = Elite::new(params.elite);
    let mut guard = 0;
    // Deepening: the pops factor each sketch was last completed with, and the fresh
    // completions since the best reward last rose.
    let mut deepened: HashMap<Vec<Sk>, u32> = HashMap::new();
    let mut stale = 0usize;
    // Offer where the search stands now as a checkpoint: between two rollouts, never after one
    // the budget cut short.
    macro_rules! checkpoint_here {
        () => {
            if let Some(offer) = offer_state.as_mut().filter(|_| !stop.now()) {
                let (nodes, conditions) = tree.snapshot();
                let state = checkpoint::SearchState {
                    nodes,
                    conditions: conditions
                        .into_iter()
                        .map(|(l, v)| (l, checkpoint::F(v)))
                        .collect(),
                    cache: cache
                        .iter()
                        .map(|(k, v)| (k.clone(), checkpoint::F(*v)))
                        .collect(),
                    by_size: by_size.iter().cloned().collect(),
                    deepened: deepened.iter().map(|(k, f)| (k.clone(), *f)).collect(),
                    stale,
                    rollouts,
                    guard,
                    best: checkpoint::F(best),
                    best_program: best_program.clone(),
                    elite_capacity: elite.capacity,
                    elite: elite
                        .programs
                        .iter()
                        .map(|(m, p)| (checkpoint::F(*m), p.clone()))
                        .collect(),
                };
                offer(state, rng, counters, log);
            }
        };
    }
    let resuming = resume.is_some();
    if let Some(s) = resume {
        // Past the last round's sketch (checkpoints are taken after it).
        tree.restore(
            s.nodes,
            s.conditions.into_iter().map(|(l, v)| (l, v.0)).collect(),
        );
        cache = s.cache.into_iter().map(|(k, v)| (k, v.0)).collect();
        by_size = s.by_size.into_iter().collect();
        deepened = s.deepened.into_iter().collect();
        stale = s.stale;
        rollouts = s.rollouts;
        guard = s.guard;
        best = s.best.0;
        best_program = s.best_program;
        elite = Elite {
            capacity: s.elite_capacity,
            programs: s.elite.into_iter().map(|(m, p)| (m.0, p)).collect(),
        };
    }
    // The sketch of the last round first; where it fails, the tree search never completes it
    // again this round (it is in the cache).
    if let Some(key) = first.filter(|_| cfg.rollouts > 0 && !resuming) {
        rollouts += 1;
        let program = rollout_program(key);
        let c = complete::complete(program.clone(), env, params, rng, counters, stop);
        note(log, &program, c.best, c.solution.is_some(), counters);
        if let Some(s) = c.solution {
            report(progress, rollouts, 1.0, counters, started);
            return (
                Some((s, Some(key.to_vec()))),
                1.0,
                c.best_program,
                c.elite,
                rollouts,
            );
        }
        best = c.best;
        best_program = c.best_program;
        elite.merge(c.elite);
        cache.insert(key.to_vec(), c.best);
        report(progress, rollouts, best, counters, started);
        checkpoint_here!();
    }
    while rollouts < cfg.rollouts && guard < cfg.rollouts * 20 + 100 {
        guard += 1;
        if stop.now() || cfg.max_env_steps.is_some_and(|m| counters.env_steps >= m) {
            break;
        }
        let (n, sketch) = if cfg.strategy == Strategy::EnumSProg {
            let Some(sk) = by_size.pop_front() else { break };
            by_size.extend(mcts::children(
                &sk,
                &tree.literals,
                cfg.max_loops,
                cfg.unit_holes,
            ));
            (None, sk)
        } else {
            let Some(n) = tree.select(rng) else { break };
            (Some(n), tree.nodes[n].sketch.clone())
        };
        let key = mcts::rollout_key(&sketch);
        let program = rollout_program(&key);
        let reward = match cache.get(&key) {
            Some(r) => *r,
            None => {
                rollouts += 1;
                let before = best;
                let Completion {
                    solution,
                    best: b,
                    best_program: bp,
                    elite: e,
                } = complete::complete(program.clone(), env, params, rng, counters, stop);
                note(log, &program, b, solution.is_some(), counters);
                elite.merge(e);
                if b > best || best_program.is_none() {
                    best = best.max(b);
                    best_program = bp.or(best_program);
                }
                if let Some(s) = solution {
                    report(progress, rollouts, 1.0, counters, started);
                    return (Some((s, Some(key))), 1.0, best_program, elite, rollouts);
                }
                cache.insert(key, b);
                stale = if best > before { 0 } else { stale + 1 };
                report(progress, rollouts, best, counters, started);
                b
            }
        };
        if let Some(n) = n {
            tree.note_rollout(&mcts::rollout_key(&sketch), reward);
            tree.backpropagate(n, reward);
            if !mcts::has_s(&sketch) {
                // A terminal sketch: rolling it out again would teach nothing.
                tree.mark_exhausted(n);
            }
        }
        // Deepening: after `STALE` fresh completions without a better reward, the completed
        // sketch of the best reward (the smaller on ties, then the first in the tree) is
        // completed again with twice the pops it had last, up to `cfg.deepen` times the pops.
        if cfg.deepen > 1 && stale >= STALE {
            stale = 0;
            let size = |k: &[Sk]| format!("{k:?}").len();
            let pick = tree
                .nodes
                .iter()
                .map(|node| mcts::rollout_key(&node.sketch))
                .filter(|k| deepened.get(k).copied().unwrap_or(1) * 2 <= cfg.deepen)
                .filter_map(|k| cache.get(&k).map(|r| (*r, k)))
                .fold(None::<(f64, Vec<Sk>)>, |acc, (r, k)| match &acc {
                    Some((br, bk)) if *br > r || (*br == r && size(bk) <= size(&k)) => acc,
                    _ => Some((r, k)),
                });
            if let Some((_, key)) = pick.filter(|_| !stop.now() && rollouts < cfg.rollouts) {
                let factor = deepened.get(&key).copied().unwrap_or(1) * 2;
                deepened.insert(key.clone(), factor);
                rollouts += 1;
                let program = rollout_program(&key);
                let deeper = complete::Params {
                    pops: params.pops.saturating_mul(factor as usize),
                    pops_multi_loop: params.pops_multi_loop.saturating_mul(factor as usize),
                    ..params
                };
                let c = complete::complete(program.clone(), env, deeper, rng, counters, stop);
                note(log, &program, c.best, c.solution.is_some(), counters);
                elite.merge(c.elite);
                if c.best > best || best_program.is_none() {
                    best = best.max(c.best);
                    best_program = c.best_program.or(best_program);
                }
                if let Some(s) = c.solution {
                    report(progress, rollouts, 1.0, counters, started);
                    return (Some((s, Some(key))), 1.0, best_program, elite, rollouts);
                }
                let r = cache.entry(key).or_insert(c.best);
                *r = r.max(c.best);
                report(progress, rollouts, best, counters, started);
            }
        }
        checkpoint_here!();
    }
    (None, best, best_program, elite, rollouts)
}

/// Deepening (`Config::deepen`) waits for this many fresh completions without a better reward.
const STALE: usize = 16;

/// Tell the progress display where one round's tree search stands.
fn report(
    progress: &mut dyn FnMut(&Progress),
    rollouts: usize,
    best: f64,
    counters: &Counters,
    started: Instant,
) {
    progress(&Progress {
        round: 1,
        rollouts,
        best,
        counters: *counters,
        elapsed: started.elapsed(),
    });
}

/// A program as canonical ReGuS: the domain import, the library imports, the statements (annotated
/// on request).
fn render(
    names: &Names<'_>,
    program: &[Stmt],
    info: &DomainInfo,
    imports: &[String],
    annotate: bool,
) -> String {
    let body = names.source(program, annotate);
    let mut text = format!("import {};\n", info.name);
    for i in imports {
        text.push_str(&format!("import {i};\n"));
    }
    text.push('\n');
    text.push_str(&body);
    crate::fmt::format_source(&text).unwrap_or(text)
}

/// A checked sketch (holes allowed) as a partial program: loops and branches on single literals,
/// skill calls, holes. Anything else is refused, with the span of the first statement that is.
/// Calls of the program's procedures (an earlier task's skill, imported) are inlined with their
/// arguments in place of the parameters, as the artifact inlines `RC_get` into `get`; a `return`
/// may only end a procedure's body.
pub fn sketch_from_ir(
    program: &crate::ir::Program,
    vocab: &Vocabulary,
) -> Result<Vec<Stmt>, crate::span::Span> {
    sketch_from_ir_ending(program, vocab, &[])
}

/// [`sketch_from_ir`] for a task whose run ends as soon as one of `ends` holds (`present(goal)`):
/// an `if (c) { return; }` on one of them can never fire, and is dropped. That is how a skill
/// lifted with `until` (which returns once it faces its object) inlines at the goal.
pub fn sketch_from_ir_ending(
    program: &crate::ir::Program,
    vocab: &Vocabulary,
    ends: &[(Id, Args)],
) -> Result<Vec<Stmt>, crate::span::Span> {
    Inliner {
        program,
        vocab,
        ends,
        depth: 0,
    }
    .block(&program.body, &[], false)
}

/// Widen the conditions of `program` (an earlier task's solution, as a starting sketch) over its
/// runs from `starts`, without stopping anywhere: the artifact's `execute_and_update`, which gives
/// the calls of a program the pre- and postconditions under which it was seen to work. A predicate
/// the earlier task never made true stays false in them, so a later task's new situations (a door
/// in front) are breakpoints where conditionals get synthesized.
pub fn replay<D: Domain + Clone>(
    program: &mut [Stmt],
    vocab: &Vocabulary,
    starts: impl IntoIterator<Item = D>,
) {
    let table = vocab.table();
    for mut d in starts {
        exec::run(program, &mut d, &table, exec::Mode::Record);
    }
}

/// [`replay`] on the states `make` builds for `seeds`, in parallel: each run widens a copy of the
/// program's conditions, and the copies are joined into it. The join is commutative, associative
/// and idempotent, so the conditions are those of the sequential replay, whatever the threads.
/// The states are built a chunk at a time (a domain's state can be large).
pub fn replay_parallel<D: Domain + Clone + Send>(
    program: &mut [Stmt],
    vocab: &Vocabulary,
    seeds: &[u64],
    make: &dyn Fn(u64) -> D,
) {
    use rayon::prelude::*;
    const CHUNK: usize = 64;
    let table = vocab.table();
    for chunk in seeds.chunks(CHUNK) {
        let starts: Vec<D> = chunk.iter().map(|&s| make(s)).collect();
        let base: &[Stmt] = program;
        let copies: Vec<Vec<Stmt>> = starts
            .into_par_iter()
            .map(|mut d| {
                let mut p = base.to_vec();
                exec::run(&mut p, &mut d, &table, exec::Mode::Record);
                p
            })
            .collect();
        for c in &copies {
            exec::join_conditions(program, c, None);
        }
    }
}

/// Make the instances of `mask` known false in every call's pre- and postcondition that is not ⊥.
pub fn assume_false(program: &mut [Stmt], mask: u64) {
    for s in program {
        match s {
            Stmt::Act { pre, post, .. } => {
                for c in [pre, post] {
                    if !c.bottom {
                        c.known |= mask;
                        c.value &= !mask;
                    }
                }
            }
            Stmt::While { body, .. } => assume_false(body, mask),
            Stmt::If {
                then, otherwise, ..
            } => {
                assume_false(then, mask);
                assume_false(otherwise, mask);
            }
            Stmt::Hole(_) => {}
        }
    }
}

/// Calls nest at most this deep in a sketch (as in the interpreter).
const MAX_INLINE_DEPTH: usize = 16;

struct Inliner<'p> {
    program: &'p crate::ir::Program,
    vocab: &'p Vocabulary,
    ends: &'p [(Id, Args)],
    depth: usize,
}

impl Inliner<'_> {
    /// The objects `args` stand for inside a call whose arguments are `frame`.
    fn resolve(args: &crate::ir::Args, frame: &[Id]) -> crate::ir::Args {
        let objects: Vec<crate::ir::Arg> = args
            .iter()
            .map(|a| crate::ir::Arg::object(a.resolve(frame)))
            .collect();
        crate::ir::Args::new(&objects)
    }

    fn lit(
        &self,
        c: &crate::ir::Cond,
        frame: &[Id],
        span: crate::span::Span,
    ) -> Result<Lit, crate::span::Span> {
        use crate::ir::Cond;
        let (c, negated) = match c {
            Cond::Not(inner) => (&**inner, true),
            other => (other, false),
        };
        match c {
            Cond::Pred { id, args } => {
                let args = Self::resolve(args, frame);
                self.vocab
                    .instances
                    .iter()
                    .position(|(p, a)| p == id && *a == args)
                    .map(|i| Lit {
                        inst: i as u16,
                        negated,
                    })
                    .ok_or(span)
            }
            Cond::Const(true) if !negated => Ok(Lit::TRUE),
            _ => Err(span),
        }
    }

    /// `if (c) { return; }` where `c` is one of the conditions that end the run.
    fn is_dead_stop(&self, arms: &[(crate::ir::Cond, Vec<crate::ir::Node>)], frame: &[Id]) -> bool {
        let [(crate::ir::Cond::Pred { id, args }, then)] = arms else {
            return false;
        };
        let returns = matches!(then.as_slice(), [crate::ir::Node::Return { .. }]);
        returns && self.ends.contains(&(*id, Self::resolve(args, frame)))
    }

    /// `ends_proc`: the block is a procedure's body, where a last `return` changes nothing.
    fn block(
        &mut self,
        nodes: &[crate::ir::Node],
        frame: &[Id],
        ends_proc: bool,
    ) -> Result<Vec<Stmt>, crate::span::Span> {
        use crate::ir::Node;
        let mut out = Vec::new();
        for (i, n) in nodes.iter().enumerate() {
            let n = match n {
                Node::Checked { node, .. } => &**node,
                other => other,
            };
            match n {
                Node::Skill { id, args, span } => {
                    let args = Self::resolve(args, frame);
                    let action = self
                        .vocab
                        .actions
                        .iter()
                        .position(|a| a.call.is_none() && a.skill == *id && a.args == args)
                        .ok_or(*span)?;
                    out.push(Stmt::Act {
                        action: action as u16,
                        pre: prog::Abs::BOTTOM,
                        post: prog::Abs::BOTTOM,
                    });
                }
                Node::Call { proc, args, span } => {
                    let callee = self.program.procs.get(*proc as usize).ok_or(*span)?;
                    if self.depth >= MAX_INLINE_DEPTH {
                        return Err(*span);
                    }
                    let mut buf = [0 as Id; crate::ir::MAX_ARGS];
                    let inner: Vec<Id> = args.resolve(frame, &mut buf).to_vec();
                    self.depth += 1;
                    let body = self.block(&callee.body, &inner, true);
                    self.depth -= 1;
                    out.extend(body?);
                }
                Node::While { cond, body, span } => out.push(Stmt::While {
                    cond: self.lit(cond, frame, *span)?,
                    body: self.block(body, frame, false)?,
                }),
                Node::If {
                    arms, otherwise, ..
                } if otherwise.is_empty() && self.is_dead_stop(arms, frame) => {}
                Node::If {
                    arms,
                    otherwise,
                    span,
                } if arms.len() == 1 => out.push(Stmt::If {
                    cond: self.lit(&arms[0].0, frame, *span)?,
                    then: self.block(&arms[0].1, frame, false)?,
                    otherwise: self.block(otherwise, frame, false)?,
                }),
                Node::Hole { .. } => out.push(Stmt::Hole(prog::HoleKind::Block)),
                Node::Skip { .. } => {}
                Node::Return { .. } if ends_proc && i + 1 == nodes.len() => {}
                Node::If { span, .. } | Node::Return { span } => return Err(*span),
                Node::Checked { node, .. } => {
                    out.extend(self.block(std::slice::from_ref(&**node), frame, ends_proc)?)
                }
            }
        }
        Ok(out)
    }
}
