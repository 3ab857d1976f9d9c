//! The program library: every program of `programs/karel/` re-evaluated on seeds 0..1000, every
//! program of `programs/minigrid/` on seeds 1..1000 (the artifact's evaluation seeds 1-999). Each
//! file's header states what it measures (`// measured on seeds 0..1000: success 92.4%, mean reward
//! 0.950`); the test holds the header to it, and the snapshots keep the whole tables.

use rayon::prelude::*;
use regusc::domain::Domain;
use regusc::karel::{Karel, Task};
use regusc::minigrid::MiniGrid;
use regusc::session::Session;
use std::ops::Range;

struct Row {
    name: String,
    mean: f64,
    std: f64,
    success: f64,
    terminations: String,
}

fn file_name(path: &std::path::Path) -> String {
    path.file_name()
        .and_then(|n| n.to_str())
        .expect("name")
        .to_string()
}

/// Run the program at `path` (in domain `env`) on `seeds`, in a domain made by `make`.
fn evaluate<D: Domain + Send>(
    path: &std::path::Path,
    env: &str,
    seeds: Range<u64>,
    make: impl Fn() -> D + Sync + Send,
) -> Row {
    let name = file_name(path);
    let mut s = Session::with_env(env);
    let id = s.add_path(path).expect("readable");
    let c = s.compile(id);
    let program = c
        .program
        .unwrap_or_else(|| panic!("{name}:\n{}", crate::support::render(&s, &c.diagnostics)));
    let outcomes: Vec<regusc::eval::Outcome> = seeds
        .into_par_iter()
        .map_init(&make, |k, seed| {
            k.reset_seed(seed);
            regusc::eval::run(&program, k, regusc::eval::Limits::default())
        })
        .collect();
    let n = outcomes.len() as f64;
    let mean = outcomes.iter().map(|o| o.reward).sum::<f64>() / n;
    let std = (outcomes
        .iter()
        .map(|o| (o.reward - mean).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    // The domain's success (Karel and MiniGrid: the goal reward; highway: the whole fuel driven).
    let judge = make();
    let success = outcomes
        .iter()
        .filter(|o| judge.success(o.reward, o.terminated_by))
        .count() as f64
        / n;
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    for o in &outcomes {
        *counts.entry(o.terminated_by.as_str()).or_default() += 1;
    }
    let terminations = counts
        .iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect::<Vec<_>>()
        .join(", ");
    Row {
        name,
        mean,
        std,
        success,
        terminations,
    }
}

/// The `.regus` files of a folder of the library, sorted.
fn programs(folder: &str) -> Vec<std::path::PathBuf> {
    let dir = crate::support::root().join(folder);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect(folder)
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "regus"))
        .collect();
    files.sort();
    files
}

/// The header of a program states what `row` measured on `on` (`seeds 0..1000`).
fn assert_claim(src: &str, row: &Row, on: &str) {
    let claim = format!(
        "// measured on {on}: success {:.1}%, mean reward {:.3}",
        row.success * 100.0,
        row.mean
    );
    assert!(
        src.lines().any(|l| l == claim),
        "{}: the header must state `{claim}`",
        row.name
    );
}

/// The programs of one folder as a table; every header states its figures, and (with `solved`)
/// every `<task>.regus` solves every seed. Returns the table and the number of main programs.
fn table(
    folder: &str,
    seeds: Range<u64>,
    solved: bool,
    eval: impl Fn(&std::path::Path, &str, Range<u64>) -> Row,
) -> (String, usize) {
    let files = programs(folder);
    let mut table = String::from(
        "program                               mean    std     success  terminated by\n",
    );
    let mut mains = 0;
    for f in &files {
        let name = file_name(f);
        let task = name.split('.').next().expect("stem").to_string();
        let row = eval(f, &task, seeds.clone());
        let src = std::fs::read_to_string(f).expect("utf-8");
        assert_claim(&src, &row, &format!("seeds {}..{}", seeds.start, seeds.end));
        // The main program of each task (`<task>.regus`) solves every seed.
        if row.name.matches('.').count() == 1 {
            mains += 1;
            if solved {
                assert_eq!(row.success, 1.0, "{} is a task's main program", row.name);
            }
        }
        table.push_str(&format!(
            "{:<37} {:.4}  {:.4}  {:>6.1}%  {}\n",
            row.name,
            row.mean,
            row.std,
            row.success * 100.0,
            row.terminations
        ));
    }
    (table, mains)
}

#[test]
fn every_program_on_1000_seeds() {
    let (table, mains) = table("programs/karel", 0..1000, true, |f, task, seeds| {
        let task = Task::from_name(task).expect("file named after a task");
        evaluate(f, "karel", seeds, || Karel::new(task))
    });
    assert_eq!(mains, Task::ALL.len(), "one main program per task");
    insta::assert_snapshot!(table);
}

/// The MiniGrid curriculum's programs, as `regusc curriculum programs/minigrid/curriculum.json
/// --out programs/minigrid` wrote them (`bench/curriculum.sh programs/minigrid`), on the artifact's
/// evaluation seeds 1-999: every task solved on every seed.
#[test]
fn every_minigrid_program_on_seeds_1_to_999() {
    use regusc::minigrid::Task;
    let (table, mains) = table("programs/minigrid", 1..1000, true, |f, task, seeds| {
        let task = Task::from_name(task).expect("file named after a task");
        evaluate(f, "minigrid", seeds, || MiniGrid::new(task))
    });
    assert_eq!(mains, Task::ALL.len(), "one main program per task");
    insta::assert_snapshot!(table);
}

/// The artifact's own MiniGrid programs (`results/*.txt`), translated by hand over the skills of
/// `programs/minigrid/artifact/lib/curriculum.regus`: six solve every seed as they are; the two
/// crossings run out of fuel on the longest walks (kept as `<task>.artifact.regus`).
#[test]
fn the_artifact_minigrid_programs_on_seeds_1_to_999() {
    use regusc::minigrid::Task;
    let (table, mains) = table(
        "programs/minigrid/artifact",
        1..1000,
        true,
        |f, task, seeds| {
            let task = Task::from_name(task).expect("file named after a task");
            evaluate(f, "minigrid", seeds, || MiniGrid::new(task))
        },
    );
    assert_eq!(mains, Task::ALL.len(), "one main program per task");
    insta::assert_snapshot!(table);
}

/// The highway programs (the synthesized one, the artifact's, the fidelity table's), each on seeds
/// 0..300 of both tasks (a debug build runs about 70 episodes a second); success is driving the
/// whole fuel without a crash. Each header states both figures.
#[test]
fn every_highway_program_on_300_seeds_of_both_tasks() {
    use regusc::domains::highway::{Highway, Task};
    let files = programs("programs/highway");
    assert!(files.iter().any(|f| file_name(f) == "highway.regus"));
    let mut table = String::from(
        "program                          task           mean     std      success  terminated by\n",
    );
    for f in &files {
        let src = std::fs::read_to_string(f).expect("utf-8");
        for task in Task::ALL {
            let row = evaluate(f, "highway", 0..300, || Highway::new(task));
            assert_claim(&src, &row, &format!("seeds 0..300 of {}", task.name()));
            table.push_str(&format!(
                "{:<32} {:<14} {:>7.4}  {:>7.4}  {:>6.1}%  {}\n",
                row.name,
                task.name(),
                row.mean,
                row.std,
                row.success * 100.0,
                row.terminations
            ));
        }
    }
    insta::assert_snapshot!(table);
}

/// The ant programs (`regusc curriculum programs/ant/curriculum.json --out programs/ant` and the
/// artifact's hand-written one), each on seeds 0..200 of every maze (a debug build runs about
/// 20 000 moves a second); each header states these figures and those on seeds 0..1000.
#[test]
fn every_ant_program_on_200_seeds_of_every_maze() {
    use regusc::domains::ant::{Ant, Task};
    let files = programs("programs/ant");
    assert!(files.iter().any(|f| file_name(f) == "antU.regus"));
    assert!(files.iter().any(|f| file_name(f) == "antS.regus"));
    let mut table = String::from(
        "program                          task    mean     std      success  terminated by\n",
    );
    for f in &files {
        let src = std::fs::read_to_string(f).expect("utf-8");
        for task in Task::ALL {
            let row = evaluate(f, "ant", 0..200, || Ant::new(task));
            assert_claim(&src, &row, &format!("seeds 0..200 of {}", task.name()));
            table.push_str(&format!(
                "{:<32} {:<7} {:>7.4}  {:>7.4}  {:>6.1}%  {}\n",
                row.name,
                task.name(),
                row.mean,
                row.std,
                row.success * 100.0,
                row.terminations
            ));
        }
    }
    insta::assert_snapshot!(table);
}

/// The Fetch programs `files` on `seeds` of their two tasks (hook programs: hook and hookBumps;
/// the others: pick-and-place with and without the slip), each header's claim checked, as a table.
fn fetch_table(files: &[std::path::PathBuf], seeds: std::ops::Range<u64>) -> String {
    use regusc::domains::fetch::{Fetch, Task};
    let mut table = String::from(
        "program                          task                 mean     std      success  terminated by\n",
    );
    for f in files {
        let src = std::fs::read_to_string(f).expect("utf-8");
        let tasks = if file_name(f).starts_with("hook") {
            [Task::Hook, Task::HookBumps]
        } else {
            [Task::PickAndPlace, Task::PickAndPlaceNoSlip]
        };
        for task in tasks {
            let row = evaluate(f, "fetch", seeds.clone(), || Fetch::new(task));
            let claim = format!("seeds {}..{} of {}", seeds.start, seeds.end, task.name());
            assert_claim(&src, &row, &claim);
            table.push_str(&format!(
                "{:<32} {:<20} {:>7.4}  {:>7.4}  {:>6.1}%  {}\n",
                row.name,
                task.name(),
                row.mean,
                row.std,
                row.success * 100.0,
                row.terminations
            ));
        }
    }
    table
}

/// The Fetch programs (the artifact's pick-and-place, and its hook program calling its
/// `pick_up_hook`), each on seeds 0..300 of its two tasks: with and without the slip, and without
/// and with the bumps. Each header states these figures; `bench/fetch.md` sets them beside
/// MuJoCo's.
#[test]
fn every_fetch_program_on_300_seeds_of_its_tasks() {
    let files = programs("programs/fetch/artifact");
    assert_eq!(files.len(), 2, "{files:?}");
    insta::assert_snapshot!(fetch_table(&files, 0..300));
}

/// The Fetch curriculum's programs (`regusc curriculum programs/fetch/curriculum.json --out
/// programs/fetch`): pick-and-place, and the hook calling `lib/pickUp.regus` (pick-and-place's
/// program lifted over `o: graspable`) on the hook, each on seeds 0..50 of its two tasks (few, for
/// a debug build; the headers also state the curriculum's 1000 evaluation seeds, and
/// `bench/fetch.md` the figures on seeds 0..1000).
#[test]
fn every_fetch_curriculum_program_on_50_seeds_of_its_tasks() {
    let files = programs("programs/fetch");
    let names: Vec<String> = files.iter().map(|f| file_name(f)).collect();
    assert_eq!(names, ["hook.regus", "pickAndPlace.regus"]);
    insta::assert_snapshot!(fetch_table(&files, 0..50));
}
