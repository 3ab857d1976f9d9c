use super::*;
use crate::domain::Domain;
use crate::session::Session;

/// The artifact's pick-and-place program (`Fetch_Script/pick.txt`), as the library has it.
pub(crate) const PICK: &str = include_str!("../../../programs/fetch/artifact/pickAndPlace.regus");

fn compile(src: &str) -> crate::ir::Program {
    let mut s = Session::with_env("fetch");
    let id = s.add_source("<test>", src);
    let c = s.compile(id);
    assert!(c.diagnostics.is_empty(), "{:?}", c.diagnostics);
    c.program.expect("compiles")
}

fn run(task: Task, seed: u64, program: &crate::ir::Program) -> (f64, Termination, u64) {
    let mut f = Fetch::new(task);
    f.reset_seed(seed);
    let o = crate::eval::run(program, &mut f, crate::eval::Limits::default());
    (o.reward, o.terminated_by, o.steps)
}

#[test]
fn world_files_round_trip_and_runs_are_deterministic() {
    let p = compile(PICK);
    for (task, seed) in [
        (Task::PickAndPlace, 3),
        (Task::Hook, 5),
        (Task::HookBumps, 11),
    ] {
        let w = task.generate(seed);
        let text = w.to_text();
        assert_eq!(World::parse(&text).expect("parses"), w, "{text}");
        let mut a = Fetch::new(task);
        let mut b = Fetch::new(task);
        a.set_recording(true);
        b.set_recording(true);
        a.reset_seed(seed);
        b.reset_state(&w);
        let oa = crate::eval::run(&p, &mut a, crate::eval::Limits::default());
        let ob = crate::eval::run(&p, &mut b, crate::eval::Limits::default());
        assert_eq!(oa.reward, ob.reward);
        assert_eq!(a.frames(), b.frames());
    }
}

#[test]
fn a_clone_taken_mid_run_goes_on_exactly_as_the_original() {
    let mut a = Fetch::new(Task::PickAndPlace);
    a.reset_seed(4);
    let b0 = a.scene().block();
    // Hover above the block, go down, close: the clone is taken holding the block.
    for _ in 0..12 {
        a.skill(MOVE_ABOVE, &[BLOCK]);
    }
    for _ in 0..6 {
        a.skill(MOVE_DOWN, &[BLOCK]);
    }
    a.skill(CLOSE_GRIPPER, &[]);
    a.skill(CLOSE_GRIPPER, &[]);
    let mut b = a.clone();
    for _ in 0..15 {
        a.skill(MOVE_TO_GOAL, &[BLOCK]);
        b.skill(MOVE_TO_GOAL, &[BLOCK]);
        assert_eq!(a.frame(), b.frame());
    }
    assert_ne!(a.scene().block(), b0);
}

#[test]
fn the_artifacts_program_places_the_block_without_the_slip() {
    let p = compile(PICK);
    let wins = (0..10)
        .filter(|&s| run(Task::PickAndPlaceNoSlip, s, &p).0 >= 1.0)
        .count();
    assert!(wins >= 9, "{wins} of 10");
}

#[test]
fn a_grasped_block_slips_on_about_a_fifth_of_the_steps() {
    // Hold the block in the air and count the slips over many steps of many seeds.
    let (mut grasped_steps, mut slips) = (0u64, 0u64);
    for seed in 0..8 {
        let mut f = Fetch::new(Task::PickAndPlace);
        f.reset_seed(seed);
        for _ in 0..200 {
            if f.status().is_some() {
                break;
            }
            let before = f.slips();
            let g = f.block_grasped();
            // The artifact's program's choice, without its goal test.
            let skill = if !f.eval_pred(BELOW_GRIPPER, BLOCK) {
                MOVE_ABOVE
            } else if f.open() {
                if f.inside(f.scene().block()) {
                    CLOSE_GRIPPER
                } else {
                    MOVE_DOWN
                }
            } else if f.inside(f.scene().block()) {
                MOVE_ABOVE
            } else {
                OPEN_GRIPPER
            };
            f.skill(skill, &[BLOCK]);
            if g {
                grasped_steps += 1;
                slips += f.slips() - before;
            }
        }
    }
    let rate = slips as f64 / grasped_steps as f64;
    assert!(grasped_steps > 100, "{grasped_steps}");
    assert!((0.12..0.28).contains(&rate), "{slips} of {grasped_steps}");
}

#[test]
fn predicates_follow_the_artifacts_thresholds() {
    let mut w = Task::PickAndPlaceNoSlip.generate(0);
    w.block = V3::new(1.3, 0.75, 0.425);
    w.gripper = V3::new(1.3, 0.75 + 0.02, 0.425 - 0.02);
    w.goal = V3::new(1.3 + 0.029, 0.75, 0.425);
    let mut f = Fetch::new(Task::PickAndPlaceNoSlip);
    // The block within 3 cm of the goal: at the goal, and the run has its reward at once.
    f.reset_state(&w);
    assert!(f.predicate(AT_GOAL, &[BLOCK]));
    assert_eq!(f.status(), Some(Termination::Goal));
    w.goal.x = 1.3 + 0.031;
    f.reset_state(&w);
    assert!(!f.predicate(AT_GOAL, &[BLOCK]));
    // 2 cm to the side: below (< 2.6 cm) and inside (< 3.2 cm); the fingers are open.
    assert!(f.predicate(BELOW_GRIPPER, &[BLOCK]));
    assert!(f.predicate(IN_GRIPPER, &[BLOCK]));
    assert!(f.predicate(GRIPPER_OPEN, &[]));
    assert!(!f.predicate(GRASPED, &[BLOCK]));
    w.gripper.y = 0.75 + 0.027;
    f.reset_state(&w);
    assert!(!f.predicate(BELOW_GRIPPER, &[BLOCK]));
    assert!(f.predicate(IN_GRIPPER, &[BLOCK]));
    // No hook in this scene: its predicates are false.
    assert!(!f.predicate(IN_GRIPPER, &[HOOK]));
    assert!(!f.predicate(HOOK_ALIGNED, &[]));
    // aboveGoal: 8 cm above the goal.
    w.goal = V3::new(1.3, 0.75, 0.425 - 0.08);
    w.gripper = V3::new(1.2, 0.6, 0.6);
    f.reset_state(&w);
    assert!(f.predicate(ABOVE_GOAL, &[BLOCK]));
}

#[test]
fn idle_costs_fuel_and_runs_no_physics() {
    let mut f = Fetch::new(Task::PickAndPlace);
    f.reset_seed(2);
    let before = f.frame();
    for _ in 0..tasks::FUEL {
        assert_eq!(f.status(), None);
        f.skill(IDLE, &[]);
    }
    assert_eq!(f.status(), Some(Termination::Fuel));
    assert_eq!(f.frame().block, before.block);
    assert_eq!(f.steps(), tasks::FUEL);
}

#[test]
fn bad_world_files_are_diagnostics() {
    use crate::diag::IntoDiagnostic;
    let code = |text: &str| {
        World::parse(text)
            .map(|_| "ok".to_string())
            .unwrap_or_else(|e| e.into_diagnostic().code.to_string())
    };
    let ok = "block 1.3 0.7 0.425\ngoal 1.4 0.8 0.6\n";
    assert_eq!(code(ok), "ok");
    assert_eq!(code(&format!("{ok}blocks 1 1 1\n")), "E0401");
    assert_eq!(code(&format!("{ok}goal 1.4 0.8 0.6\n")), "E0402");
    assert_eq!(code("block 1.3 0.7\ngoal 1.4 0.8 0.6\n"), "E0403");
    assert_eq!(code("block 1.3 x 0.425\ngoal 1.4 0.8 0.6\n"), "E0404");
    assert_eq!(code("block 1.3 NaN 0.425\ngoal 1.4 0.8 0.6\n"), "E0404");
    assert_eq!(code(&format!("task pickAndPlac\n{ok}")), "E0406");
    assert_eq!(code(&format!("fuel 1000001\n{ok}")), "E0411");
    let bumps = "bump 1.3 1.0 0.405 0.01 0.01 0.005\n".repeat(world::MAX_BUMPS + 1);
    assert_eq!(code(&format!("{ok}{bumps}")), "E0411");
    assert_eq!(code("goal 1.4 0.8 0.6\n"), "E0412");
    assert_eq!(code("block 1.3 0.7 0.425\n"), "E0412");
    assert_eq!(code("block 9 0.7 0.425\ngoal 1.4 0.8 0.6\n"), "E0413");
    assert_eq!(code("block 1.3 0.7 0.41\ngoal 1.4 0.8 0.6\n"), "E0413");
    assert_eq!(
        code(&format!("{ok}bump 1.3 1.0 0.405 0 0.01 0.005\n")),
        "E0413"
    );
    // A hook task needs a hook.
    let (w, spans) =
        World::parse_spanned(&format!("task hook\n{ok}"), Default::default()).expect("parses");
    let e = resolve_task(&w, &spans, None)
        .unwrap_err()
        .into_diagnostic();
    assert_eq!(e.code, "E0417");
    let (w, spans) =
        World::parse_spanned(&format!("{ok}hook 1.1 0.35 0.415\n"), Default::default())
            .expect("parses");
    assert_eq!(resolve_task(&w, &spans, None).expect("a task"), Task::Hook);
}

/// Pick-and-place searches the block's vocabulary only, as the artifact's `robot_dsl.py` has it,
/// with `idle()` unconditioned; the hook tasks keep the domain's whole vocabulary.
#[test]
fn pick_and_place_searches_the_blocks_vocabulary_with_idle_unconditioned() {
    let mut s = Session::with_env("fetch");
    let id = s.add_source("<decls>", "");
    let decls = s.compile(id).program.expect("compiles").declarations;
    let full = crate::synth::Vocabulary::new(&decls, &FETCH);
    let narrow = synth::config(Task::PickAndPlace)
        .vocabulary
        .expect("a narrower vocabulary")
        .narrow(&full)
        .expect("names the domain has");
    assert!(full.actions.len() > narrow.actions.len());
    let texts: Vec<&str> = narrow.actions.iter().map(|a| a.text.as_str()).collect();
    assert_eq!(texts, synth::PICK.actions);
    assert_eq!(narrow.instance_names, synth::PICK.predicates);
    for a in &narrow.actions {
        assert_eq!(a.unconditioned, a.text == "idle()", "{}", a.text);
    }
    assert!(synth::config(Task::Hook).vocabulary.is_none());
    assert_eq!(synth::config(Task::PickAndPlace).enough, Some(0.95));
    // Every task starts from the artifact's sketch, with the ReGuS strategy only.
    for task in Task::ALL {
        let c = synth::config(task);
        assert_eq!(
            c.start_for(crate::synth::Strategy::Regus),
            Some(synth::START)
        );
        assert_eq!(c.start_for(crate::synth::Strategy::EnumR), None);
    }
}

/// A flat block right under the open gripper, turned by `yaw` degrees about the vertical; the
/// gripper goes down as `moveDown` does and closes ten times (`bench/fetch/squeeze.py` does the
/// same in MuJoCo). Finger 0 after every close, whether `gripperOpen()` and `grasped(block)` hold
/// at the end, and the block's yaw then (degrees, modulo 90).
fn squeeze(yaw: f64, gripper: Gripper) -> (Vec<f64>, bool, bool, f64) {
    let mut f = Fetch::new(Task::PickAndPlaceNoSlip);
    f.set_gripper(gripper);
    f.reset_seed(0);
    let g = f.scene().grip();
    let centre = V3::new(g.x, g.y, sim::TABLE_TOP + sim::BLOCK_HALF);
    f.scene_mut().place_block(centre, yaw.to_radians());
    f.skill(OPEN_GRIPPER, &[]);
    let mut downs = 0;
    while !f.predicate(IN_GRIPPER, &[BLOCK]) && downs < 12 {
        f.skill(MOVE_DOWN, &[BLOCK]);
        downs += 1;
    }
    let fingers: Vec<f64> = (0..10)
        .map(|_| {
            f.skill(CLOSE_GRIPPER, &[]);
            f.scene().finger(0)
        })
        .collect();
    let [w, _, _, z] = f.scene().block_rotation();
    let end = (2.0 * z.atan2(w)).to_degrees().rem_euclid(90.0);
    (
        fingers,
        f.predicate(GRIPPER_OPEN, &[]),
        f.predicate(GRASPED, &[BLOCK]),
        end,
    )
}

/// MuJoCo squares a turned block up between the closing pads and grasps it for every yaw up to
/// 40° (`bench/fetch/squeeze.py`; the table in `bench/fetch.md`). rapier's exact Coulomb friction
/// (μ 1) does so only for small turns: from 20° the pads stay on the block's corners, `gripperOpen()`
/// keeps holding and the artifact's program closes forever. That jam is the measured cause of the
/// slip-0.2 gap to MuJoCo (29 of rapier's 46 failures on seeds 0..300, none of MuJoCo's 25). The
/// second half pins the deviation (the pads stop on the corners and the block is not squared
/// up): when it fails, the jam is gone and `bench/fetch.md` is stale.
#[test]
fn a_turned_block_is_grasped_as_in_mujoco_up_to_10_degrees_and_jams_from_20() {
    for yaw in [0.0, 10.0] {
        let (fingers, open, grasped, _) = squeeze(yaw, Gripper::Rapier);
        assert!(!open && grasped, "yaw {yaw}: fingers {fingers:.4?}");
    }
    for yaw in [20.0, 30.0, 40.0] {
        let (fingers, open, grasped, end) = squeeze(yaw, Gripper::Rapier);
        assert!(
            open && !grasped && end > 5.0 && end < 85.0,
            "yaw {yaw}: fingers {fingers:.4?}, turned to {end:.1}: the known jam is gone"
        );
    }
}

/// The `mujoco` gripper's pad friction creeps as MuJoCo's soft contacts do (`sim::CREEP`), so
/// closing squares up a block turned by up to 40° and grasps it, as MuJoCo does
/// (`bench/fetch/squeeze.py`), where the default gripper jams from 20° (the test above).
#[test]
fn the_mujoco_gripper_squares_up_a_turned_block_as_mujoco_does() {
    for yaw in [0.0, 10.0, 20.0, 30.0, 40.0] {
        let (fingers, open, grasped, end) = squeeze(yaw, Gripper::Mujoco);
        assert!(!open && grasped, "yaw {yaw}: fingers {fingers:.4?}");
        assert!(
            end.min(90.0 - end) < 3.0,
            "yaw {yaw}: fingers {fingers:.4?}, turned to {end:.1} only"
        );
    }
}

/// The two grippers' fingers (`--body`): MuJoCo's start closed and take two closes to grasp
/// (its finger is the 4 kg link and the joint's armature of 100 along the slide:
/// `bench/fetch/NOTES.md` measures 0.0398 after one close from open and 0.0183 after two); the
/// default gripper's start open and close in one. Both open in one step.
#[test]
fn mujocos_fingers_start_closed_and_close_in_two_steps_the_default_ones_in_one() {
    let mut f = Fetch::new(Task::PickAndPlaceNoSlip);
    f.reset_seed(0);
    assert!(f.predicate(GRIPPER_OPEN, &[]), "default: open at reset");
    f.skill(CLOSE_GRIPPER, &[]);
    assert!(
        !f.predicate(GRIPPER_OPEN, &[]),
        "default: closed after one close"
    );

    f.set_gripper(Gripper::Mujoco);
    assert_eq!(f.gripper(), Gripper::Mujoco);
    assert!(f.scene().finger(0).abs() < 1e-3, "{}", f.scene().finger(0));
    assert!(!f.predicate(GRIPPER_OPEN, &[]), "mujoco: closed at reset");
    f.skill(OPEN_GRIPPER, &[]);
    let opened = f.scene().finger(0);
    assert!(
        opened > 0.035,
        "mujoco: open after one step (MuJoCo 0.0407): {opened}"
    );
    for _ in 0..3 {
        f.skill(OPEN_GRIPPER, &[]);
    }
    f.skill(CLOSE_GRIPPER, &[]);
    let once = f.scene().finger(0);
    f.skill(CLOSE_GRIPPER, &[]);
    let twice = f.scene().finger(0);
    assert!(
        (0.035..0.045).contains(&once) && (0.012..0.025).contains(&twice),
        "mujoco: closing from open (MuJoCo 0.0398, 0.0183): {once:.4}, {twice:.4}"
    );
    // A reset keeps the gripper.
    f.reset_seed(3);
    assert_eq!(f.gripper(), Gripper::Mujoco);
    assert!(!f.predicate(GRIPPER_OPEN, &[]));
}
