//! The program library `programs/karel/`: every program re-evaluated on seeds 0..1000. Each file's
//! header states what it measures (`// measured on seeds 0..1000: success 92.4%, mean reward 0.950`);
//! the test holds the header to it, and the snapshot keeps the whole table.

use rayon::prelude::*;
use regusc::domain::Domain;
use regusc::karel::{Karel, Task};
use regusc::session::Session;

struct Row {
    name: String,
    mean: f64,
    std: f64,
    success: f64,
    terminations: String,
}

fn evaluate(path: &std::path::Path) -> Row {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .expect("name")
        .to_string();
    let task =
        Task::from_name(name.split('.').next().expect("stem")).expect("file named after a task");
    let mut s = Session::with_env("karel");
    let id = s.add_path(path).expect("readable");
    let c = s.compile(id);
    let program = c
        .program
        .unwrap_or_else(|| panic!("{name}:\n{}", crate::support::render(&s, &c.diagnostics)));
    let outcomes: Vec<regusc::eval::Outcome> = (0..1000u64)
        .into_par_iter()
        .map_init(
            || Karel::new(task),
            |k, seed| {
                k.reset_seed(seed);
                regusc::eval::run(&program, k, regusc::eval::Limits::default())
            },
        )
        .collect();
    let n = outcomes.len() as f64;
    let mean = outcomes.iter().map(|o| o.reward).sum::<f64>() / n;
    let std = (outcomes
        .iter()
        .map(|o| (o.reward - mean).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let success = outcomes.iter().filter(|o| o.reward >= 1.0 - 1e-9).count() as f64 / n;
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

#[test]
fn every_program_on_1000_seeds() {
    let dir = crate::support::root().join("programs/karel");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("programs/karel")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "regus"))
        .collect();
    files.sort();
    let mut table = String::from(
        "program                               mean    std     success  terminated by\n",
    );
    let mut mains = 0;
    for f in &files {
        let row = evaluate(f);
        let src = std::fs::read_to_string(f).expect("utf-8");
        let claim = format!(
            "// measured on seeds 0..1000: success {:.1}%, mean reward {:.3}",
            row.success * 100.0,
            row.mean
        );
        assert!(
            src.lines().any(|l| l == claim),
            "{}: the header must state `{claim}`",
            row.name
        );
        // The main program of each task (`<task>.regus`) solves every seed.
        if row.name.matches('.').count() == 1 {
            mains += 1;
            assert_eq!(row.success, 1.0, "{} is a task's main program", row.name);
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
    assert_eq!(mains, Task::ALL.len(), "one main program per task");
    insta::assert_snapshot!(table);
}
