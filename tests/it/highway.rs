//! Highway against highway-env itself: on highway-env's own initial scenes (exported as world files
//! by `bench/highway/reference.py`), every program scores exactly what it scored in highway-env —
//! the same reward, the same crash, the same number of skills (`tests/fixtures/highway-reference`).

use regusc::domain::{Domain, Termination};
use regusc::domains::highway::{Highway, Task, World};
use regusc::session::Session;

#[test]
fn every_episode_matches_highway_env_on_its_own_scenes() {
    let dir = crate::support::root().join("tests/fixtures/highway-reference");
    let expected = std::fs::read_to_string(dir.join("expected.tsv")).expect("expected.tsv");
    let mut checked = 0;
    let mut programs = std::collections::HashMap::new();
    for line in expected.lines().skip(1) {
        let f: Vec<&str> = line.split('\t').collect();
        let [program, task, seed, reward, crashed, skills] = f[..] else {
            panic!("bad row {line}");
        };
        let p = programs.entry(program.to_string()).or_insert_with(|| {
            let mut s = Session::with_env("highway");
            let path = crate::support::root().join(format!("programs/highway/{program}.regus"));
            let id = s.add_path(&path).expect("program");
            s.compile(id).program.expect("compiles")
        });
        let task = Task::from_name(task).expect("task");
        let world = std::fs::read_to_string(dir.join(task.name()).join(format!(
            "seed-{:06}.world",
            seed.parse::<u64>().expect("seed")
        )))
        .expect("world");
        let world = World::parse(&world).expect("world parses");
        let mut h = Highway::new(task);
        h.reset_state(&world);
        let o = regusc::eval::run(p, &mut h, regusc::eval::Limits::default());
        let want: f64 = reward.parse().expect("reward");
        assert_eq!(o.reward, want, "{line}");
        assert_eq!(
            o.terminated_by == Termination::Failure,
            crashed == "true",
            "{line}"
        );
        assert_eq!(o.steps.to_string(), skills, "{line}");
        checked += 1;
    }
    assert_eq!(checked, 4 * 2 * 20);
}
