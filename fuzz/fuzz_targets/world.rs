//! Each domain's world-file reader on arbitrary text (the first byte chooses the domain, in
//! the order of `domains::ALL`), through
//! the path `regusc run --world` takes: read, resolve the task, load the world into the domain and
//! run a short program from it. Nothing may panic; a world that reads writes back (`to_text`) to a
//! text that reads to the same world.
#![no_main]

use libfuzzer_sys::fuzz_target;
use regusc::cli::env::Env;
use regusc::domains::{ant, fetch, highway, karel, minigrid};
use regusc::eval::{self, Limits};
use regusc::span::FileId;

/// A short program in each domain's vocabulary.
fn program(env: &str) -> &'static str {
    match env {
        "karel" => "move(); turnLeft(); pickUp(marker); put(marker); while (frontIsClear()) { move(); }",
        "minigrid" => "move(); pickup(key); toggle(door); turnRight(); drop(key); while (frontIsClear()) { move(); }",
        "highway" => "faster(); laneLeft(); idle(); laneRight(); slower();",
        "ant" => "while (not present(goal)) { if (frontIsClear()) { move(); } else { turnLeft(); } }",
        _ => "moveAbove(block); openGripper(); moveDown(block); closeGripper(); moveToGoal(block);",
    }
}

fn read<D: Env>(text: &str, write: impl Fn(&D::State) -> String, max_skills: u64)
where
    D::State: Clone + Send + Sync + PartialEq + std::fmt::Debug,
{
    let f = FileId(0);
    let Ok((w, spans)) = D::parse_world(text, f) else {
        return;
    };
    let written = write(&w);
    let again = match D::parse_world(&written, f) {
        Ok((again, _)) => again,
        Err(e) => panic!("own output does not read: {e:?}\n{written}"),
    };
    assert_eq!(w, again, "write → read changed the world\n{written}");
    assert_eq!(written, write(&again));
    let Ok(task) = D::world_task(&w, &spans, None, D::tasks().first().copied()) else {
        return;
    };
    let info = D::domain_info();
    let (_, compiled) = regusc_fuzz::compile(info.name, program(info.name));
    let program = compiled.program.expect("the stock program checks");
    let mut d = D::new(task);
    d.reset_state(&w);
    let limits = Limits {
        max_skills,
        max_iterations: 200,
    };
    let outcome = eval::run(&program, &mut d, limits);
    assert!(outcome.skills <= max_skills);
}

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    match selector % 5 {
        0 => read::<karel::Karel>(text, karel::World::to_text, 100),
        1 => read::<minigrid::MiniGrid>(text, minigrid::World::to_text, 100),
        2 => read::<highway::Highway>(text, highway::World::to_text, 5),
        3 => read::<fetch::Fetch>(text, fetch::World::to_text, 2),
        _ => read::<ant::Ant>(text, ant::World::to_text, 30),
    }
});
