//! The authors' artifact on Karel: every (world, program) row of
//! `../shared/data/karel-artifact-sample/expected.tsv` must give the artifact's reward (within 1e-9) and
//! fuel counter exactly.

use regusc::domain::Domain;
use regusc::karel::{Karel, Task, World};
use regusc::session::Session;
use std::path::PathBuf;

fn sample_dir() -> PathBuf {
    crate::support::root().join("../shared/data/karel-artifact-sample")
}

#[test]
fn reproduces_every_row_of_the_artifact_sample() {
    let dir = sample_dir();
    let tsv = std::fs::read_to_string(dir.join("expected.tsv"))
        .expect("the artifact sample (../shared/data/karel-artifact-sample) must be present");
    let mut rows = 0;
    let mut failures = Vec::new();
    for line in tsv.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let cols: Vec<&str> = line.split('\t').collect();
        let [task, world, program, reward, steps] = cols[..] else {
            panic!("bad row {line:?}");
        };
        let task = Task::from_name(task).expect("task name");
        let world_text = std::fs::read_to_string(dir.join(world)).expect("world");
        let w = World::parse(&world_text, regusc::span::FileId(0)).expect("world parses");
        let mut s = Session::with_env("karel");
        let id = s.add_path(&dir.join(program)).expect("program");
        let compiled = s.compile(id);
        let p = compiled.program.unwrap_or_else(|| {
            panic!(
                "{program}: {}",
                crate::support::render(&s, &compiled.diagnostics)
            )
        });
        let mut k = Karel::new(task);
        k.reset_state(&w);
        let o = regusc::eval::run(&p, &mut k, regusc::eval::Limits::default());
        let want_reward: f64 = reward.parse().expect("reward");
        let want_steps: u64 = steps.parse().expect("steps");
        if (o.reward - want_reward).abs() > 1e-9 || o.steps != want_steps {
            failures.push(format!(
                "{world} {program}: got reward {} steps {}, artifact {want_reward} {want_steps}",
                o.reward, o.steps
            ));
        }
        // The additive rewards sum to the task's score at the stop.
        assert!((o.reward - k.score()).abs() < 1e-9, "{world} {program}");
        rows += 1;
    }
    assert!(rows >= 100, "only {rows} rows");
    assert!(
        failures.is_empty(),
        "{} of {rows} rows differ:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
