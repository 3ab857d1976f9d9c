//! One Fetch episode skill by skill, as `bench/fetch/hook.py --trace` and `reference.py --trace`
//! print theirs in MuJoCo: the grip site, the block, the hook's site and yaw, the fingers.
//!
//! `cargo run --release --example fetch_trace -- WORLD PROGRAM` (a world file as `regusc world
//! --env fetch` writes it, with the block or goal set to the MuJoCo episode's).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use regusc::domain::Domain;
use regusc::domains::fetch::sim::HOOK_SITE;
use regusc::domains::fetch::world::World;
use regusc::domains::fetch::{Fetch, Task};
use regusc::session::Session;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [world, path] = [0, 1].map(|i| args.get(i).cloned().expect("WORLD PROGRAM"));
    let text = std::fs::read_to_string(&world).expect("the world file");
    let w = World::parse(&text).expect("a Fetch world");
    let mut s = Session::with_env("fetch");
    let id = s
        .add_path(std::path::Path::new(&path))
        .expect("the program");
    let program = s.compile(id).program.expect("the program compiles");
    let mut f = Fetch::new(Task::PickAndPlace);
    f.set_recording(true);
    f.reset_state(&w);
    let o = regusc::eval::run(&program, &mut f, regusc::eval::Limits::default());
    for fr in f.frames() {
        let hook = fr.hook.map(|(p, [w, x, y, z])| {
            // The site in the world: the origin plus the rotated offset along the handle.
            let r = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
            let site = r * Vector3::new(HOOK_SITE[0], HOOK_SITE[1], HOOK_SITE[2]);
            let (roll, pitch, yaw) = r.euler_angles();
            format!(
                " hook site ({:.4}, {:.4}, {:.4}) roll {:.2}° pitch {:.2}° yaw {:.2}°",
                p.x + site.x,
                p.y + site.y,
                p.z + site.z,
                roll.to_degrees(),
                pitch.to_degrees(),
                yaw.to_degrees()
            )
        });
        println!(
            "{:>3} {:<13} grip ({:.4}, {:.4}, {:.4}) block ({:.4}, {:.4}, {:.4}) fingers {:.4} {:.4}{}",
            fr.skills,
            fr.skill.unwrap_or("-"),
            fr.grip.x,
            fr.grip.y,
            fr.grip.z,
            fr.block.x,
            fr.block.y,
            fr.block.z,
            fr.fingers[0],
            fr.fingers[1],
            hook.unwrap_or_default()
        );
    }
    println!("reward {} after {} skills", o.reward, o.steps);
}
