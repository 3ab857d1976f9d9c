//! `regusc synth`: the paper's search finds the artifact's programs for the first Karel tasks, the
//! programs it emits check, run and keep their annotations, and a search is deterministic.

use regusc::domain::Domain;
use regusc::karel::{Karel, Task, KAREL};
use regusc::session::Session;
use regusc::synth::{self, Config, Synthesis, Vocabulary};

fn compile(source: &str) -> regusc::ir::Program {
    let mut s = Session::with_env("karel");
    s.options.keep_annotations = true;
    let id = s.add_source("synthesized.regus", source);
    let c = s.compile(id);
    c.program
        .unwrap_or_else(|| panic!("{source}\n{}", crate::support::render(&s, &c.diagnostics)))
}

fn run_synth(task: Task, cfg: &Config) -> Synthesis {
    let mut s = Session::with_env("karel");
    let id = s.add_source("empty.regus", "");
    let decls = s.compile(id).program.expect("empty program").declarations;
    let vocab = Vocabulary::new(&decls, &KAREL);
    let make = |seed: u64| {
        let mut k = Karel::new(task);
        k.reset_seed(seed);
        k
    };
    let validate = |source: &str, seeds: std::ops::Range<u64>| -> Vec<f64> {
        let p = compile(source);
        seeds
            .map(|seed| {
                let mut k = make(seed);
                regusc::eval::run(&p, &mut k, regusc::eval::Limits::default()).reward
            })
            .collect()
    };
    synth::synthesize(&vocab, &KAREL, &make, &validate, cfg, &mut |_| {})
}

fn config() -> Config {
    Config {
        holdout: 200,
        ..Config::default()
    }
}

/// The body of a program without its annotations and header.
fn plain(source: &str) -> String {
    source
        .lines()
        .filter(|l| !l.trim_start().starts_with('@') && !l.starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn finds_the_artifacts_programs_for_the_first_tasks() {
    for (task, expected) in [
        (
            Task::FourCorners,
            "while (not rightIsClear()) {\n    if (not frontIsClear()) {\n        put(marker);\n        turnLeft();\n    }\n    move();\n}",
        ),
        (
            Task::TopOff,
            "while (not rightIsClear()) {\n    if (present(marker)) {\n        put(marker);\n    }\n    move();\n}",
        ),
        (
            Task::StairClimber,
            "while (not rightIsClear()) {\n    turnLeft();\n    move();\n    turnRight();\n    move();\n}",
        ),
    ] {
        let r = run_synth(task, &config());
        let source = r.source.clone().unwrap_or_else(|| panic!("{task:?}: nothing found"));
        assert_eq!(plain(&source), format!("import karel;\n\n{expected}"), "{task:?}");
        let v = r.validation.expect("validated");
        assert_eq!(v.success_rate, 1.0, "{task:?}");
        // The emitted program, annotations and all, runs to the goal on every search seed, and its
        // annotations hold there: they were inferred from these runs.
        let p = compile(&source);
        for &seed in &r.search_seeds {
            let mut k = Karel::new(task);
            k.reset_seed(seed);
            let o = regusc::eval::run(&p, &mut k, regusc::eval::Limits::default());
            assert_eq!(o.reward, 1.0, "{task:?} seed {seed}");
        }
        let last = *r.search_seeds.first().expect("a search seed");
        let mut k = Karel::new(task);
        k.reset_seed(last);
        let o = regusc::eval::run(&p, &mut k, regusc::eval::Limits::default());
        assert_eq!(o.violation, None, "{task:?}: annotations hold on the search seed");
        insta::assert_snapshot!(format!("{task:?}"), source);
    }
}

#[test]
fn the_search_is_deterministic() {
    let cfg = Config {
        rounds: 3,
        ..config()
    };
    let a = run_synth(Task::Maze, &cfg);
    let b = run_synth(Task::Maze, &cfg);
    assert_eq!(a.source, b.source);
    assert_eq!(a.counters.programs, b.counters.programs);
    assert_eq!(a.counters.env_steps, b.counters.env_steps);
    assert_eq!(a.search_seeds, b.search_seeds);
    // Another seed is another search.
    let c = run_synth(Task::Maze, &Config { seed: 3, ..cfg });
    assert_ne!(a.search_seeds, c.search_seeds);
}

#[test]
fn resuming_from_the_parents_runs_changes_nothing_but_the_cost() {
    // Children go on from where their parent's runs paused; the search must be exactly the one
    // that runs every candidate from the start, as the artifact does.
    for (task, rounds) in [(Task::Maze, 3), (Task::CleanHouse, 1), (Task::Seeder, 1)] {
        let mut cfg = Config {
            rounds,
            rollouts: if task == Task::Seeder { 4 } else { 1000 },
            ..config()
        };
        let resumed = run_synth(task, &cfg);
        cfg.params.resume = false;
        let scratch = run_synth(task, &cfg);
        assert_eq!(resumed.source, scratch.source, "{task:?}");
        assert_eq!(resumed.best_source, scratch.best_source, "{task:?}");
        assert_eq!(
            resumed.counters.programs, scratch.counters.programs,
            "{task:?}"
        );
        assert_eq!(resumed.search_seeds, scratch.search_seeds, "{task:?}");
        // Runs that pause early keep no checkpoint (cleanHouse's mostly do); seeder's long runs
        // save most of their steps.
        let factor = if task == Task::Seeder { 2 } else { 1 };
        assert!(
            resumed.counters.env_steps * factor < scratch.counters.env_steps,
            "{task:?}: {} against {} steps",
            resumed.counters.env_steps,
            scratch.counters.env_steps
        );
    }
}

#[test]
fn held_out_failures_join_the_search_seeds() {
    // One search seed is not enough for maze: the first program overfits, the validation finds a
    // failing held-out seed, and the next round searches with it.
    let cfg = Config {
        seeds: 1,
        rounds: 6,
        ..config()
    };
    let r = run_synth(Task::Maze, &cfg);
    assert!(r.rounds > 1, "{} round(s)", r.rounds);
    assert!(r.search_seeds.len() > 1);
    assert!(r.search_seeds[1..]
        .iter()
        .all(|s| (100_000..100_200).contains(s)));
}

#[test]
fn a_later_round_completes_the_sketch_that_solved_the_last_one_first() {
    // The maze of the test above. With `keep_sketch` a round after the first begins by
    // completing the sketch whose completion solved the round before; without it, the tree
    // search begins again at the root.
    use std::sync::{Arc, Mutex};
    let run = |keep: bool| {
        let firsts: Arc<Mutex<Vec<(usize, String)>>> = Arc::default();
        let log = firsts.clone();
        let cfg = Config {
            seeds: 1,
            rounds: 2,
            keep_sketch: keep,
            search_log: Some(synth::SearchLog(Arc::new(move |p: &synth::LoggedPop| {
                if p.pop == 1 {
                    log.lock().expect("log").push((p.round, p.program.clone()));
                }
            }))),
            ..config()
        };
        let r = run_synth(Task::Maze, &cfg);
        assert!(r.rounds > 1);
        let firsts = firsts.lock().expect("log").clone();
        // The sketch that solved round 1, and the first one round 2 completes.
        let solved = firsts.iter().rev().find(|(round, _)| *round == 1).cloned();
        let next = firsts.iter().find(|(round, _)| *round == 2).cloned();
        (solved.expect("round 1").1, next.expect("round 2").1)
    };
    let (solved, next) = run(true);
    assert_eq!(next, solved);
    let (solved, next) = run(false);
    assert_ne!(
        next, solved,
        "a fresh round starts at the root's first child"
    );
}

#[test]
fn an_exhausted_budget_is_reported_as_partial() {
    let cfg = Config {
        rollouts: 1,
        params: regusc::synth::complete::Params {
            pops: 3,
            pops_multi_loop: 3,
            ..Default::default()
        },
        ..config()
    };
    let r = run_synth(Task::CleanHouse, &cfg);
    assert!(r.source.is_none());
    assert!(r.validation.is_none());
    assert_eq!(r.rollouts, 1);
    assert!(r.best_source.is_some(), "the best partial program is kept");
}

#[test]
fn completing_the_papers_clean_house_sketch_gives_fig_5b() {
    // Equation (2) of the paper; the completer alone must find the program of Fig. 5b.
    let mut s = Session::with_env("karel");
    s.options.sketch = true;
    let id = s.add_source(
        "sketch.regus",
        "while (not present(marker)) {\n    while (not present(marker)) {\n        ??C1\n    }\n    ??C2\n}\n??C3\n",
    );
    let ir = s
        .compile(id)
        .program
        .expect("a sketch compiles with holes allowed");
    let vocab = Vocabulary::new(&ir.declarations, &KAREL);
    let sketch = synth::sketch_from_ir(&ir, &vocab).expect("a sketch of loops and holes");
    let cfg = Config {
        sketch: Some(sketch),
        ..config()
    };
    let r = run_synth(Task::CleanHouse, &cfg);
    let source = r.source.expect("completed");
    assert_eq!(
        plain(&source),
        "import karel;\n\nwhile (not present(marker)) {\n    while (not present(marker)) {\n        if (leftIsClear()) {\n            turnLeft();\n        }\n        if (not frontIsClear()) {\n            turnRight();\n        }\n        move();\n    }\n    pickUp(marker);\n}"
    );
    assert_eq!(r.validation.expect("validated").success_rate, 1.0);
}

#[test]
fn closing_loops_that_would_end_completes_the_general_seeder_sketch() {
    // The artifact's seeder program fails every start with a wall on the left; a first loop that
    // turns until the left is clear fixes that, but the artifact's loop-closing rule never ends a
    // body that does not move the agent.
    let mut s = Session::with_env("karel");
    s.options.sketch = true;
    let id = s.add_source(
        "sketch.regus",
        "while (not leftIsClear()) {\n    ??\n}\nwhile (leftIsClear()) {\n    ??\n}\n",
    );
    let ir = s.compile(id).program.expect("a sketch");
    let vocab = Vocabulary::new(&ir.declarations, &KAREL);
    let sketch = synth::sketch_from_ir(&ir, &vocab).expect("loops and holes");
    let mut cfg = regusc::karel::synth::config(Task::Seeder);
    cfg.sketch = Some(sketch);
    cfg.holdout = 300;
    cfg.params.close_exiting_loops = false;
    // The command line's validation (the annotations are not checked on held-out seeds).
    let make = regusc::karel::synth::environment(Task::Seeder);
    let validate = regusc::karel::synth::validator(Task::Seeder);
    let run = |cfg: &Config| synth::synthesize(&vocab, &KAREL, &make, &validate, cfg, &mut |_| {});
    let faithful = run(&cfg);
    assert!(faithful.source.is_none(), "{:?}", faithful.source);
    cfg.params.close_exiting_loops = true;
    let r = run(&cfg);
    let source = r.source.expect("completed");
    assert!(
        plain(&source).starts_with("import karel;\n\nwhile (not leftIsClear()) {\n    turn"),
        "{source}"
    );
    assert_eq!(
        r.validation.expect("validated").success_rate,
        1.0,
        "{source}"
    );
}

#[test]
fn a_loop_keeping_its_exit_never_marks_it_itself() {
    // fourCorners' artifact program (seed 2000) puts its markers inside `while (not
    // present(marker))`. With `keep_loop_exits` no `put(marker)` may go in that loop, so the
    // one-loop sketch cannot be completed; a loop on `leftIsClear()` may still put them.
    let sketch_of = |text: &str| {
        let mut s = Session::with_env("karel");
        s.options.sketch = true;
        let id = s.add_source("sketch.regus", text);
        let ir = s.compile(id).program.expect("a sketch");
        let vocab = Vocabulary::new(&ir.declarations, &KAREL);
        synth::sketch_from_ir(&ir, &vocab).expect("loops and holes")
    };
    let marker = sketch_of("while (not present(marker)) {\n    ??\n}\n??\n");
    let left = sketch_of("while (leftIsClear()) {\n    ??\n}\n??\n");
    let cfg = |sketch: &Vec<synth::prog::Stmt>, keep: bool| {
        let mut c = Config {
            sketch: Some(sketch.clone()),
            rounds: 1,
            ..config()
        };
        c.params.keep_loop_exits = keep;
        c
    };
    let source = run_synth(Task::FourCorners, &cfg(&marker, false))
        .source
        .expect("the artifact's way");
    // The loop's body: from `while` to its closing brace, the first at the top level.
    let in_loop = |source: &str| {
        let body = plain(source);
        let start = body.find("while").expect("a loop");
        let end = start + body[start..].find("\n}").expect("its end");
        body[start..end].to_string()
    };
    assert!(in_loop(&source).contains("put(marker);"), "{source}");
    let kept = run_synth(Task::FourCorners, &cfg(&marker, true));
    assert!(kept.source.is_none(), "{:?}", kept.source);
    assert!(kept.counters.programs > 0);
    let source = run_synth(Task::FourCorners, &cfg(&left, true))
        .source
        .expect("a loop on leftIsClear() may put markers");
    assert!(in_loop(&source).contains("put(marker);"), "{source}");
}

/// Runs `p` with `eval` and its sketch `sk` with `synth::exec` from the state `d`, and asserts the
/// same reward, fuel counter, stop and skills; returns the stop.
fn exec_agrees_with_eval<D: Domain + Clone>(
    p: &regusc::ir::Program,
    sk: &[regusc::synth::prog::Stmt],
    table: &regusc::synth::exec::Table<'_>,
    mut d: D,
    what: &str,
) -> regusc::domain::Termination {
    use regusc::synth::exec::{self, Stop};
    let mut b = d.clone();
    let o = regusc::eval::run(p, &mut d, regusc::eval::Limits::default());
    let mut prog = sk.to_vec();
    let r = exec::run(&mut prog, &mut b, table, exec::Mode::Forced);
    let Stop::Done(t) = r.stop else {
        panic!("{what}: a program without holes stopped at {:?}", r.stop)
    };
    assert_eq!(
        (o.reward, o.steps, o.terminated_by, o.skills),
        (r.reward, b.steps(), t, r.skills),
        "{what}"
    );
    t
}

/// `synth::exec` (the synthesizer's runs) and `eval` (the interpreter) agree: on every library program
/// the synthesizer can express, the same reward, fuel and stop on 50 seeds.
#[test]
fn the_synthesizers_runs_agree_with_the_interpreter() {
    let dir = crate::support::root().join("programs/karel");
    let mut compared = 0;
    for f in crate::fixtures::walk(&dir) {
        let name = f
            .file_name()
            .and_then(|n| n.to_str())
            .expect("name")
            .to_string();
        let task = Task::from_name(name.split('.').next().expect("stem")).expect("task");
        let mut s = Session::with_env("karel");
        let id = s.add_path(&f).expect("readable");
        let p = s.compile(id).program.expect("library programs compile");
        let vocab = Vocabulary::new(&p.declarations, &KAREL);
        let Ok(sk) = synth::sketch_from_ir(&p, &vocab) else {
            continue; // `and`, `return`s: not in the synthesizer's language
        };
        let table = vocab.table();
        for seed in 0..50 {
            let mut d = Karel::new(task);
            d.reset_seed(seed);
            exec_agrees_with_eval(&p, &sk, &table, d, &format!("{name} seed {seed}"));
        }
        compared += 1;
    }
    assert!(compared >= 15, "only {compared} programs compared");
}

#[test]
fn sub_goals_are_reached_in_turn() {
    // fourCorners pays 0.25 a corner: with a sub-goal the completer first solves two corners, then
    // searches on from that program for all four.
    let cfg = Config {
        sub_goals: vec![0.5],
        ..config()
    };
    let r = run_synth(Task::FourCorners, &cfg);
    assert!(r.source.is_some());
    assert_eq!(r.validation.expect("validated").success_rate, 1.0);
    // A sub-goal stops a run as the goal does.
    let mut k = Karel::new(Task::Harvester);
    k.set_goal(0.02);
    k.reset_seed(0);
    let pick = KAREL.skill_id("pickUp").expect("pickUp");
    let mv = KAREL.skill_id("move").expect("move");
    k.skill(pick, &[0]);
    assert_eq!(k.status(), None);
    k.skill(mv, &[]);
    k.skill(pick, &[0]);
    assert_eq!(k.status(), Some(regusc::domain::Termination::Goal));
}

#[test]
fn the_ablations_of_table_1_search_too() {
    use regusc::synth::Strategy;
    // Each strategy finds a topOff program for one search seed; plain enumeration evaluates many more
    // programs than the reward-guided search to get there.
    let mut evaluated = Vec::new();
    for strategy in [
        Strategy::Regus,
        Strategy::EnumSProg,
        Strategy::SketEnumR,
        Strategy::EnumR,
        Strategy::EnumS,
    ] {
        let cfg = Config {
            strategy,
            seeds: 1,
            rounds: 1,
            holdout: 20,
            ..config()
        };
        let r = run_synth(Task::TopOff, &cfg);
        assert!(r.source.is_some(), "{strategy:?} found nothing");
        evaluated.push((strategy, r.counters.programs));
    }
    let regus = evaluated[0].1;
    let enum_s = evaluated[4].1;
    assert!(enum_s > 10 * regus, "{evaluated:?}");
}

#[test]
fn check_seeds_inside_the_completer_make_one_round_enough_for_maze() {
    // Without checks the first round's maze program fails on held-out states; with 50 check
    // seeds the completer goes on from each failing one and the first round generalizes.
    let cfg = Config {
        rounds: 1,
        ..config()
    };
    let plain = run_synth(Task::Maze, &cfg);
    let checked = run_synth(
        Task::Maze,
        &Config {
            checks: 50,
            ..cfg.clone()
        },
    );
    let rate = |r: &Synthesis| r.validation.as_ref().expect("validated").success_rate;
    assert!(rate(&plain) < 0.9, "{}", rate(&plain));
    assert_eq!(rate(&checked), 1.0);
    assert_eq!(checked.check_seeds.len(), 50);
    // The check seeds sit between the search seeds, away from the held-out ones.
    let seeds: Vec<u64> = cfg.check_seeds().collect();
    assert!(seeds.is_empty());
    let seeds: Vec<u64> = Config { checks: 3, ..cfg }.check_seeds().collect();
    assert_eq!(seeds, vec![500, 1500, 2500]);
}

#[test]
fn unit_holes_put_one_skill_call_before_every_loop() {
    let r = run_synth(
        Task::FourCorners,
        &Config {
            unit_holes: true,
            ..config()
        },
    );
    let source = r.source.expect("fourCorners is solved with unit holes too");
    // At the top level, each `while` follows exactly one skill call.
    let body = plain(&source);
    let top: Vec<&str> = body
        .lines()
        .filter(|l| !l.starts_with(' ') && !l.starts_with('}') && !l.is_empty())
        .filter(|l| !l.starts_with("import"))
        .collect();
    for (i, l) in top.iter().enumerate() {
        if l.starts_with("while") {
            assert!(i > 0 && top[i - 1].ends_with(");"), "{source}");
            assert!(i < 2 || !top[i - 2].ends_with(");"), "{source}");
        }
    }
    assert!(top.iter().any(|l| l.starts_with("while")), "{source}");
}

#[test]
fn a_later_stage_without_pops_gives_the_search_back_to_the_sub_goal() {
    // fourCorners with a sub-goal of one corner: found as usual; when every later stage must give
    // up at once, the search goes back to the sub-goal's queue again and again and finds nothing.
    let cfg = Config {
        rounds: 1,
        sub_goals: vec![0.25],
        ..config()
    };
    assert!(run_synth(Task::FourCorners, &cfg).source.is_some());
    let mut stuck = Config {
        rollouts: 5,
        ..cfg.clone()
    };
    stuck.params.stage_pops = Some(0);
    let r = run_synth(Task::FourCorners, &stuck);
    assert!(r.source.is_none());
    assert!(r.counters.programs > 0);
}

#[test]
fn a_starting_program_has_its_procedure_calls_inlined() {
    let mut s = Session::with_env("karel");
    let id = s.add_source("empty.regus", "");
    let decls = s.compile(id).program.expect("empty program").declarations;
    let vocab = Vocabulary::new(&decls, &KAREL);
    let called = compile(
        "def along() { while (frontIsClear()) { move(); } return; }\n\
         along(); turnLeft(); along();\n",
    );
    let written = compile(
        "while (frontIsClear()) { move(); }\nturnLeft();\nwhile (frontIsClear()) { move(); }\n",
    );
    let a = synth::sketch_from_ir(&called, &vocab).expect("inlined");
    let b = synth::sketch_from_ir(&written, &vocab).expect("plain");
    assert_eq!(a, b);
    // A `return` that does not end its procedure cannot be inlined.
    let early = compile("def f() { if (present(marker)) { return; } move(); }\nf();\n");
    assert!(synth::sketch_from_ir(&early, &vocab).is_err());
    // Unless its condition ends the run anyway (a skill lifted with `until`, at the goal).
    let present = vocab
        .instance_named("present(marker)")
        .expect("an instance");
    let moved = synth::sketch_from_ir(&compile("move();\n"), &vocab).expect("plain");
    let dropped = synth::sketch_from_ir_ending(&early, &vocab, &[present]).expect("inlined");
    assert_eq!(dropped, moved);
    let other = vocab.instance_named("frontIsClear()").expect("an instance");
    assert!(synth::sketch_from_ir_ending(&early, &vocab, &[other]).is_err());
}

/// The program file `file` on each highway search seed, run through `regusc run` with the
/// density the search gives it (0.2 for even thousands, 1.0 for odd ones): its JSON outcomes.
fn highway_search_runs(file: &str, seeds: &[u64]) -> Vec<serde_json::Value> {
    use crate::support::regusc;
    seeds
        .iter()
        .map(|s| {
            let task = if (s / 1000) % 2 == 0 {
                "highwaySparse"
            } else {
                "highway"
            };
            let run = regusc(&[
                "run",
                file,
                "--env",
                "highway",
                "--task",
                task,
                "--seed",
                &s.to_string(),
                "--format",
                "json",
            ]);
            serde_json::from_slice(&run.stdout).expect("json")
        })
        .collect()
}

/// The mean reward of the program file `file` on highway search seeds ([`highway_search_runs`]).
fn highway_search_mean(file: &str, seeds: &[u64]) -> f64 {
    let runs = highway_search_runs(file, seeds);
    runs.iter()
        .map(|r| r["reward"].as_f64().expect("reward"))
        .sum::<f64>()
        / runs.len() as f64
}

/// Highway's search maximizes the mean reward: the program it writes scores on the search seeds
/// exactly the best mean it reports (re-run through `regusc run`, with the density the search gave
/// each seed), and its held-out figure is `eval`'s.
#[test]
fn the_highway_search_keeps_the_best_program_and_reports_its_real_figures() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("synth", "highway-max");
    let search = |threads: &str| -> serde_json::Value {
        let out = regusc(&[
            "synth",
            "--env",
            "highway",
            "--task",
            "highway",
            "--max-env-steps",
            "20000",
            // So small a budget finds no program that drives the whole fuel on every seed.
            "--drive-to-fuel",
            "false",
            "--holdout",
            "100",
            "--threads",
            threads,
            "--format",
            "json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).expect("json")
    };
    let v = search("3");
    let program = v["program"].as_str().expect("program");
    assert!(program.contains("import highway;"));
    // The other seeds run in parallel; one thread finds the same program after the same work.
    let w = search("1");
    let body = |p: &str| {
        p.lines()
            .filter(|l| !l.starts_with("// "))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(body(program), body(w["program"].as_str().expect("program")));
    assert_eq!(v["environment_steps"], w["environment_steps"]);
    assert_eq!(v["programs_evaluated"], w["programs_evaluated"]);
    let file = write(&dir, "found.regus", program);
    let seeds: Vec<u64> = v["search_seeds"]
        .as_array()
        .expect("seeds")
        .iter()
        .map(|s| s.as_u64().expect("seed"))
        .collect();
    assert_eq!(seeds, vec![0, 1000, 2000, 3000, 4000, 5000]);
    let mean = highway_search_mean(&file, &seeds);
    let best = v["search_reward"].as_f64().expect("search reward");
    assert!((mean - best).abs() < 1e-9, "{mean} vs {best}");
    // Better than doing nothing: idling earns nothing and crashes.
    assert!(best > 1.0, "best {best}");
    // The program was chosen among the best on the search seeds by its mean on the selection
    // seeds: no worse there than the best on the search seeds, and that mean is `eval`'s.
    let sel = &v["selection"];
    assert_eq!(sel["seeds"], "200000..200200");
    let chosen = sel["mean_reward"].as_f64().expect("selection mean");
    let first = sel["first_mean_reward"].as_f64().expect("first mean");
    assert!(chosen >= first, "{chosen} < {first}");
    assert!(sel["rank"].as_u64().expect("rank") < sel["candidates"].as_u64().expect("n"));
    let eval = |seeds: &str| -> serde_json::Value {
        let out = regusc(&[
            "eval", &file, "--env", "highway", "--task", "highway", "--seeds", seeds, "--format",
            "json",
        ]);
        serde_json::from_slice(&out.stdout).expect("json")
    };
    let m = eval("200000..200200")["mean_reward"]
        .as_f64()
        .expect("mean");
    assert!((m - chosen).abs() < 1e-9, "{m} vs {chosen}");
    // Validated on the other density's held-out seeds too, as `eval` runs them.
    let c = &v["companions"][0];
    assert_eq!(c["task"], "highwaySparse");
    assert_eq!(c["seeds"], "100000..100100");
    let out = regusc(&[
        "eval",
        &file,
        "--env",
        "highway",
        "--task",
        "highwaySparse",
        "--seeds",
        "100000..100100",
        "--format",
        "json",
    ]);
    let sparse: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let (a, b) = (c["mean_reward"].as_f64(), sparse["mean_reward"].as_f64());
    assert!(
        (a.expect("mean") - b.expect("mean")).abs() < 1e-9,
        "{a:?} vs {b:?}"
    );
    assert!(program.contains("// Held-out seeds 100000..100100 of highwaySparse: mean reward"));
    let e = eval("100000..100100");
    // The same runs, summed in another order.
    let (a, b) = (
        v["holdout"]["mean_reward"].as_f64(),
        e["mean_reward"].as_f64(),
    );
    assert!(
        (a.expect("mean") - b.expect("mean")).abs() < 1e-9,
        "{a:?} vs {b:?}"
    );
    // The search's held-out rate counts runs without a crash; eval's success also needs the
    // whole fuel driven.
    let results = e["results"].as_array().expect("results");
    let share = |f: &dyn Fn(&serde_json::Value) -> bool| {
        results.iter().filter(|r| f(r)).count() as f64 / results.len() as f64
    };
    let no_crash = share(&|r| r["terminated_by"] != "failure");
    let driven = share(&|r| r["terminated_by"] == "fuel");
    let rate = v["holdout"]["success_rate"].as_f64().expect("rate");
    assert!((rate - no_crash).abs() < 1e-9, "{rate} vs {no_crash}");
    assert!((e["success_rate"].as_f64().expect("rate") - driven).abs() < 1e-9);
}

/// `--screen`: the best complete programs of a maximizing search are ranked by their mean over
/// the search and the check seeds together, and the reported best is that mean (re-run through
/// `regusc run`); without it, the check seeds do not count.
#[test]
fn a_screened_highway_search_ranks_its_best_programs_on_the_check_seeds_too() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("synth", "highway-screen");
    let search = |screen: &str| -> serde_json::Value {
        let out = regusc(&[
            "synth",
            "--env",
            "highway",
            "--task",
            "highway",
            "--max-env-steps",
            "20000",
            // So small a budget finds no program that drives the whole fuel on every seed.
            "--drive-to-fuel",
            "false",
            "--holdout",
            "20",
            "--select",
            "0",
            "--checks",
            "4",
            "--screen",
            screen,
            "--format",
            "json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).expect("json")
    };
    let seeds_of = |v: &serde_json::Value, key: &str| -> Vec<u64> {
        v[key]
            .as_array()
            .expect("seeds")
            .iter()
            .map(|s| s.as_u64().expect("seed"))
            .collect()
    };
    let mean_on = |program: &str, name: &str, seeds: &[u64]| -> f64 {
        highway_search_mean(&write(&dir, name, program), seeds)
    };
    let screened = search("2");
    let checks = seeds_of(&screened, "check_seeds");
    assert_eq!(checks, vec![500, 1500, 2500, 3500]);
    let mut all = seeds_of(&screened, "search_seeds");
    all.extend(&checks);
    let program = screened["program"].as_str().expect("program");
    assert!(
        program.contains("and on 4 check seeds (500, 1500, ...)"),
        "{program}"
    );
    let best = screened["search_reward"].as_f64().expect("reward");
    let m = mean_on(program, "screened.regus", &all);
    assert!((m - best).abs() < 1e-9, "{m} vs {best}");
    let plain = search("0");
    let program = plain["program"].as_str().expect("program");
    let best = plain["search_reward"].as_f64().expect("reward");
    let m = mean_on(program, "plain.regus", &seeds_of(&plain, "search_seeds"));
    assert!((m - best).abs() < 1e-9, "{m} vs {best}");
}

/// `while (true)` is a sketch the completer accepts (the artifact's `WHILE(all_true)`), and the
/// program it completes keeps the loop.
#[test]
fn a_while_true_sketch_is_completed() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("synth", "while-true");
    let sketch = write(
        &dir,
        "s.regus",
        "import highway;\nwhile (true) {\n    ??\n}\n",
    );
    let out = regusc(&[
        "synth",
        "--env",
        "highway",
        "--task",
        "highwaySparse",
        "--sketch",
        &sketch,
        "--pops",
        "40",
        "--holdout",
        "50",
        "--format",
        "json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    let program = v["program"].as_str().expect("program");
    assert!(program.contains("while (true) {"), "{program}");
    assert!(
        v["search_reward"].as_f64().expect("reward") > 5.0,
        "{program}"
    );
}

/// The same agreement on highway: its library programs (`while (true)`, crashes, fuel) and a
/// program whose loop stalls, on 50 seeds of both tasks.
#[test]
fn the_synthesizers_runs_agree_with_the_interpreter_on_highway() {
    use regusc::domains::highway::{Highway, Task as HTask, HIGHWAY};
    let dir = crate::support::root().join("programs/highway");
    let mut sources: Vec<(String, String)> = crate::fixtures::walk(&dir)
        .into_iter()
        .map(|f| {
            let name = f.display().to_string();
            (name, std::fs::read_to_string(&f).expect("readable"))
        })
        .collect();
    sources.push((
        "stalls".into(),
        "import highway;\nwhile (true) {\n    if (frontIsClear()) {\n        faster();\n    }\n}\n"
            .into(),
    ));
    let mut stalled = 0;
    let mut compared = 0;
    for (name, src) in &sources {
        let mut s = Session::with_env("highway");
        let id = s.add_source(name, src);
        let p = s.compile(id).program.expect("compiles");
        let vocab = Vocabulary::new(&p.declarations, &HIGHWAY);
        let Ok(sk) = synth::sketch_from_ir(&p, &vocab) else {
            continue; // `else if`: not in the synthesizer's language
        };
        compared += 1;
        let table = vocab.table();
        for task in HTask::ALL {
            for seed in 0..50 {
                let mut d = Highway::new(task);
                d.reset_seed(seed);
                let t =
                    exec_agrees_with_eval(&p, &sk, &table, d, &format!("{name} {task:?} {seed}"));
                stalled += usize::from(t == regusc::domain::Termination::Limit);
            }
        }
    }
    assert!(stalled > 0, "the stalling program never stalled");
    assert!(compared >= 5, "only {compared} programs compared");
}

/// The same agreement on the ant mazes: the library programs (the goal, the fuel) and a loop of
/// turns only (the stall guard), on 20 seeds of every maze.
#[test]
fn the_synthesizers_runs_agree_with_the_interpreter_on_ant() {
    use regusc::domains::ant::{Ant, Task as ATask, ANT};
    let dir = crate::support::root().join("programs/ant");
    let mut sources: Vec<(String, String)> = crate::fixtures::walk(&dir)
        .into_iter()
        .filter(|f| f.extension().is_some_and(|e| e == "regus"))
        .map(|f| {
            let name = f.display().to_string();
            (name, std::fs::read_to_string(&f).expect("readable"))
        })
        .collect();
    sources.push((
        "turns".into(),
        "import ant;\nwhile (not present(goal)) {\n    if (frontIsClear()) {\n        turnLeft();\n    } else {\n        turnRight();\n    }\n}\n".into(),
    ));
    let mut ends = std::collections::BTreeSet::new();
    let mut compared = 0;
    for (name, src) in &sources {
        let mut s = Session::with_env("ant");
        let id = s.add_source(name, src);
        let p = s.compile(id).program.expect("compiles");
        let vocab = Vocabulary::new(&p.declarations, &ANT);
        let Ok(sk) = synth::sketch_from_ir(&p, &vocab) else {
            continue;
        };
        compared += 1;
        let table = vocab.table();
        for task in ATask::ALL {
            for seed in 0..20 {
                let mut d = Ant::new(task);
                d.reset_seed(seed);
                let t =
                    exec_agrees_with_eval(&p, &sk, &table, d, &format!("{name} {task:?} {seed}"));
                ends.insert(t.as_str());
            }
        }
    }
    assert!(compared >= 4, "only {compared} programs compared");
    assert!(
        ends.contains("goal") && ends.contains("fuel") && ends.contains("limit"),
        "{ends:?}"
    );
}

/// The same agreement on Fetch, where the synthesizer copies physics mid-run: the artifact's
/// pick-and-place, a search's partial program (it drops what it holds), and a loop without a skill
/// (the stall guard), on seeds 0..8 with and without the slip (the artifact's program runs out of
/// fuel on seed 7 with the slip).
#[test]
fn the_synthesizers_runs_agree_with_the_interpreter_on_fetch() {
    use regusc::domains::fetch::{Fetch, Task as FTask, FETCH};
    let sources = [
        (
            "artifact",
            std::fs::read_to_string(
                crate::support::root().join("programs/fetch/artifact/pickAndPlace.regus"),
            )
            .expect("readable"),
        ),
        (
            "partial",
            "import fetch;\nwhile (not atGoal(block)) {\n    if (belowGripper(block)) {\n        moveDown(block);\n    } else {\n        moveAbove(block);\n    }\n    if (inGripper(block)) {\n        closeGripper();\n        moveToGoal(block);\n        openGripper();\n    }\n    idle();\n}\n".to_string(),
        ),
        (
            "stalls",
            "import fetch;\nwhile (true) {\n    if (grasped(block)) {\n        idle();\n    }\n}\n".to_string(),
        ),
    ];
    let mut ends = std::collections::BTreeSet::new();
    for (name, src) in &sources {
        let mut s = Session::with_env("fetch");
        let id = s.add_source(*name, src.as_str());
        let p = s.compile(id).program.expect("compiles");
        let vocab = Vocabulary::new(&p.declarations, &FETCH);
        let sk = synth::sketch_from_ir(&p, &vocab).expect("in the synthesizer's language");
        let table = vocab.table();
        for task in [FTask::PickAndPlace, FTask::PickAndPlaceNoSlip] {
            for seed in 0..8 {
                let mut d = Fetch::new(task);
                d.reset_seed(seed);
                let t =
                    exec_agrees_with_eval(&p, &sk, &table, d, &format!("{name} {task:?} {seed}"));
                ends.insert(t.as_str());
            }
        }
    }
    assert!(
        ends.contains("goal") && ends.contains("fuel") && ends.contains("limit"),
        "{ends:?}"
    );
}

/// `--survive` is the artifact's highway rule: a candidate that crashes on any search seed is
/// dropped, so the program found drives until its fuel on every search seed. Without it, the
/// same search keeps a faster program that crashes on two of the dense seeds.
#[test]
fn survive_drops_every_program_that_crashes_on_a_search_seed() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("synth", "survive");
    let sketch = write(
        &dir,
        "s.regus",
        "import highway;\nwhile (true) {\n    ??\n}\n",
    );
    let crashes = |survive: bool| {
        let mut args = vec![
            "synth",
            "--env",
            "highway",
            "--task",
            "highway",
            "--sketch",
            &sketch,
            "--pops",
            "15",
            "--holdout",
            "10",
            "--select",
            "0",
            // The paper's branches and endings: with highway's `else` branches and whole-fuel
            // rule this small search finds a program that crashes on no search seed either way.
            "--branch-else",
            "false",
            "--drive-to-fuel",
            "false",
            "--format",
            "json",
        ];
        if survive {
            args.push("--survive");
        }
        let out = regusc(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        let file = write(
            &dir,
            &format!("p{survive}.regus"),
            v["program"].as_str().expect("program"),
        );
        let seeds: Vec<u64> = v["search_seeds"]
            .as_array()
            .expect("seeds")
            .iter()
            .map(|s| s.as_u64().expect("seed"))
            .collect();
        assert_eq!(seeds, [0, 1000, 2000, 3000, 4000, 5000]);
        highway_search_runs(&file, &seeds)
            .iter()
            .filter(|r| r["terminated_by"] == "failure")
            .count()
    };
    assert_eq!(crashes(true), 0);
    assert!(crashes(false) > 0);
}

/// `--drive-to-fuel` (on for highway) drops a program that ends before its fuel is spent on a
/// search seed: from `while (frontIsClear()) { ?? }` the program found drives the whole fuel (or
/// crashes) on every search seed. Without it, the same search keeps a program that leaves its
/// loop in front of a blocked lane, with the reward so far.
#[test]
fn drive_to_fuel_drops_every_program_that_stops_early_on_a_search_seed() {
    use crate::support::{regusc, scratch, write};
    let dir = scratch("synth", "drive-to-fuel");
    let sketch = write(
        &dir,
        "s.regus",
        "import highway;\nwhile (frontIsClear()) {\n    ??\n}\n",
    );
    let ends = |on: &str| -> Vec<String> {
        let out = regusc(&[
            "synth",
            "--env",
            "highway",
            "--task",
            "highway",
            "--sketch",
            &sketch,
            "--pops",
            "15",
            "--holdout",
            "10",
            "--select",
            "0",
            "--drive-to-fuel",
            on,
            "--format",
            "json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
        assert_eq!(v["found"], true);
        let file = write(
            &dir,
            &format!("p{on}.regus"),
            v["program"].as_str().expect("program"),
        );
        let seeds: Vec<u64> = v["search_seeds"]
            .as_array()
            .expect("seeds")
            .iter()
            .map(|s| s.as_u64().expect("seed"))
            .collect();
        highway_search_runs(&file, &seeds)
            .iter()
            .map(|r| r["terminated_by"].as_str().expect("end").to_string())
            .collect()
    };
    let on = ends("true");
    assert!(on.iter().all(|t| t == "fuel" || t == "failure"), "{on:?}");
    let off = ends("false");
    assert!(off.iter().any(|t| t == "end"), "{off:?}");
}

/// Candidates deep in the queue lose the runs they paused in (`Params::cached_runs`): a child of
/// one runs from the start. The search is the same — same program, same programs evaluated —
/// with more environment steps when a shed candidate is popped.
#[test]
fn shedding_the_queues_runs_keeps_the_search() {
    let mut cfg = regusc::karel::synth::config(Task::Harvester);
    cfg.holdout = 50;
    let whole = run_synth(Task::Harvester, &cfg);
    cfg.params.cached_runs = 4;
    let shed = run_synth(Task::Harvester, &cfg);
    assert!(whole.source.is_some());
    assert_eq!(
        plain(whole.source.as_deref().unwrap_or("")),
        plain(shed.source.as_deref().unwrap_or(""))
    );
    assert_eq!(whole.counters.programs, shed.counters.programs);
    assert!(
        shed.counters.env_steps > whole.counters.env_steps,
        "{} vs {}",
        shed.counters.env_steps,
        whole.counters.env_steps
    );
}

/// A maze search through the real checker and interpreter, with `cfg`.
fn synthesize_maze(cfg: &Config) -> synth::Synthesis {
    use regusc::karel::synth as ks;
    synth::synthesize(
        &ks::vocabulary(),
        &KAREL,
        &ks::environment(Task::Maze),
        &ks::validator(Task::Maze),
        cfg,
        &mut |_| {},
    )
}

#[test]
fn a_larger_search_seed_makes_the_first_round_general() {
    // maze, search seed 8, with the task's defaults (one search seed of a world twice the
    // default side): the first round's program solves the larger held-out mazes too, where
    // without that seed it solves every 8×8 maze but not every larger one (the next test).
    use regusc::karel::synth as ks;
    let cfg = Config {
        seed: 8,
        holdout: 200,
        ..ks::config(Task::Maze)
    };
    assert_eq!(cfg.larger_search, 1);
    let r = synthesize_maze(&cfg);
    let larger: Vec<u64> = cfg.larger_search_seeds().collect();
    assert_eq!(larger, [ks::LARGER_START + ks::LARGER + 16]);
    assert_eq!(ks::side_for(Task::Maze, larger[0]), Some(16));
    assert_eq!(&r.search_seeds[..], &[8, 1008, 2008, 3008, 4008, larger[0]]);
    assert_eq!(r.rounds, 1);
    let v = r.validation.as_ref().expect("validated");
    let l = v.larger.as_ref().expect("larger worlds validated");
    assert_eq!((v.success_rate, l.success_rate, l.counted), (1.0, 1.0, 100));
}

#[test]
fn larger_held_out_worlds_join_the_search_seeds() {
    // maze, search seed 8, with the task's defaults but no larger search seed: the first round's program solves every
    // held-out 8×8 maze but not every larger one; the first larger maze it fails joins the
    // search seeds, and the next round's program solves the larger held-out mazes too.
    use regusc::karel::synth as ks;
    let cfg = Config {
        seed: 8,
        holdout: 200,
        larger_search: 0,
        ..ks::config(Task::Maze)
    };
    assert_eq!(cfg.larger, ks::LARGER);
    let r = synthesize_maze(&cfg);
    let joined: Vec<u64> = r
        .search_seeds
        .iter()
        .copied()
        .filter(|s| *s >= ks::LARGER_START)
        .collect();
    assert_eq!(joined.len(), 1, "{:?}", r.search_seeds);
    assert!(r.round_log.first().is_some_and(|round| round
        .validation
        .as_ref()
        .and_then(|v| v.larger.as_ref())
        .is_some_and(|l| l.success_rate < 1.0)));
    let v = r.validation.as_ref().expect("validated");
    let larger = v.larger.as_ref().expect("larger worlds validated");
    assert_eq!((v.success_rate, larger.success_rate), (1.0, 1.0));
    assert_eq!(larger.counted, 99, "the joined seed is left out");
    // The seeds of larger worlds are twice and three times the default side.
    assert_eq!(ks::side_for(Task::Maze, ks::LARGER_START), Some(16));
    assert_eq!(ks::side_for(Task::Maze, ks::LARGER_START + 1), Some(24));
    assert_eq!(ks::side_for(Task::Maze, ks::LARGER_START - 1), None);
    assert_eq!(ks::side_for(Task::DoorKey, ks::LARGER_START), None);
    // The kept program solves mazes of three times the side through the interpreter.
    let p = compile(&plain(r.source.as_deref().expect("a program")));
    for seed in 0..20 {
        let mut k = Karel::with_side(Task::Maze, 24).expect("maze scales");
        k.reset_seed(seed);
        assert_eq!(
            regusc::eval::run(&p, &mut k, regusc::eval::Limits::default()).reward,
            1.0
        );
    }
}

#[test]
fn deepening_completes_the_sketches_the_search_returns_to_again_with_more_pops() {
    // maze with the artifact's λ 0.04 on search seed 0: 17 completions without a better
    // reward, and then the best sketch is completed again with twice the pops.
    use regusc::karel::synth as ks;
    let mut base = Config {
        seed: 0,
        rounds: 1,
        rollouts: 20,
        holdout: 50,
        larger: 0,
        ..ks::config(Task::Maze)
    };
    base.params.lambda = 0.04;
    let run = |deepen| {
        synth::synthesize(
            &ks::vocabulary(),
            &KAREL,
            &ks::environment(Task::Maze),
            &ks::validator(Task::Maze),
            &Config {
                deepen,
                ..base.clone()
            },
            &mut |_| {},
        )
    };
    // Per completion: its sketch and the programs it evaluated.
    let completions = |r: &Synthesis| -> Vec<(String, u64)> {
        let mut before = 0;
        r.rollout_log
            .iter()
            .map(|x| {
                let n = x.counters.programs - before;
                before = x.counters.programs;
                (x.sketch.clone(), n)
            })
            .collect()
    };
    let repeated = |c: &[(String, u64)]| -> Vec<(u64, u64)> {
        c.iter()
            .enumerate()
            .filter_map(|(i, (s, n))| {
                let first = c[..i].iter().find(|(t, _)| t == s)?;
                Some((first.1, *n))
            })
            .collect()
    };
    let off = completions(&run(0));
    assert!(repeated(&off).is_empty(), "each sketch is completed once");
    let on = completions(&run(64));
    let again = repeated(&on);
    assert!(!again.is_empty(), "no sketch was completed again");
    assert!(
        again.iter().any(|(first, later)| later > first),
        "a deeper completion evaluates more programs: {again:?}"
    );
    // Both are the same search until the first sketch is completed again.
    let same = off.iter().zip(&on).take_while(|(a, b)| a == b).count();
    assert_eq!(same, 17);
}
