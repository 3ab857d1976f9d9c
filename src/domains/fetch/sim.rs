//! The Fetch scene on rapier3d: a table, a 5 cm block, an optional L-shaped hook and bumps, and the
//! Fetch end effector as gymnasium-robotics drives it (`regus-other-domains.md` §3).
//!
//! - **The gripper** is a palm (the grip site is its origin) with two dynamic finger pads on
//!   slide joints: each pad's rotations are locked and its joint locks only the two other linear
//!   axes, as MuJoCo's slide joints allow no rotation (a prismatic joint's soft angular rows let
//!   the pads turn a little, and cost a third of the solver's time). One env step takes a 4-D action clipped to [−1, 1]: the mocap target is
//!   put 0.05 m × the first three components from where the gripper is (gymnasium-robotics'
//!   `reset_mocap2body_xpos`, then `mocap_pos += delta`), and MuJoCo's soft weld (solref 0.02, 1)
//!   drags the gripper toward it: a critically damped spring, ẍ = 2500·(target − x) − 100·ẋ.
//!   Measured in MuJoCo: a 5 cm command moves the grip 2.9 cm on the first step and 3.2 cm on the
//!   next (`bench/fetch/NOTES.md`); the spring gives 3.1 and 3.3. The palm is a dynamic body (no
//!   gravity, no rotation) pulled by that spring as a force on the whole gripper's mass, so that
//!   what it meets (the table, the block under a pad) stops it, as MuJoCo's soft weld yields; a
//!   kinematic palm would drive a pad through the block and the block into the table. The target
//!   stays inside the arm's reach (`REACH`).
//! - **The fingers** are MuJoCo's position actuators: each pad's motor pulls its joint toward
//!   `clamp(q + a₄, 0, 0.2)` with the actuator's gain (30 000 N/m) and the joint's damping
//!   (1000 N·s/m), where q is the joint's position at the start of the step (gymnasium-robotics'
//!   `ctrl_set_action` sets `ctrl = qpos + action` once per step); the joint range is [0, 0.05].
//!   +1 opens fully, −1 squeezes, 0 holds the fingers where they are.
//! - **The block** is held by the pads' contact and friction only: nothing welds it to the gripper.
//! - **Two grippers** ([`Gripper`], `--body`): the default (`rapier`) as above, fingers open at
//!   reset; `mujoco`, MuJoCo's fingers: closed at reset, a free finger moving at the pace of its
//!   link and the joint's armature (104 kg along the slide, so a close takes two steps), and the
//!   pad–block friction's creep ([`CREEP`]). Programs' success with `mujoco` is what they have in
//!   MuJoCo (`bench/fetch.md`, "Programs in MuJoCo"); the default's is not.
//!
//! Positions are reported in MuJoCo's world frame (z up, the table top at 0.4).

use crate::domains::physics3d::Physics;
use ::nalgebra::Vector3;
use rapier3d::prelude::*;

/// A point or offset in the world frame (metres).
pub type V3 = Vector3<f64>;

/// Physics substeps per env step (gymnasium-robotics' `n_substeps`).
pub const SUBSTEPS: usize = 20;
/// MuJoCo's timestep in the Fetch models.
pub const DT: f64 = 0.002;
/// The palm moves at most this far per env step (per axis): gymnasium-robotics' `pos_ctrl *= 0.05`.
pub const MAX_MOVE: f64 = 0.05;
/// The table top's height.
pub const TABLE_TOP: f64 = 0.4;
/// Half the block's edge (a 5 cm cube).
pub const BLOCK_HALF: f64 = 0.025;
/// The block's mass (kg), as in `pick_and_place.xml`.
pub const BLOCK_MASS: f64 = 2.0;
/// The finger joints' range.
pub const FINGER_MAX: f64 = 0.05;
/// The finger actuators' control range (`ctrlrange="0 0.2"`).
const CTRL_MAX: f64 = 0.2;
/// The finger actuators' gain (N/m), as in MuJoCo.
const FINGER_KP: f64 = 30_000.0;
/// A finger link's mass (kg), as in MuJoCo. MuJoCo adds the joint's armature (100) to the
/// finger's inertia along its slide only; a rapier body has one mass for every direction, and a
/// 104 kg pad would be thrown about by the palm's accelerations (the weld reaches ~125 m/s²).
const FINGER_MASS: f64 = 4.0;
/// MuJoCo's finger inertia along its slide: the link and the joint's armature (100).
const FINGER_INERTIA: f64 = 104.0;
/// The finger joints' damping (N·s/m), MuJoCo's. On the 4 kg pad the fingers close on the block
/// in one step (MuJoCo, with the armature: two) and open in one (as MuJoCo); 3000 closed in two but
/// let a held block creep toward one finger until `gripperOpen()` held mid-carry.
const FINGER_KD: f64 = 1_000.0;
/// The most a finger motor pushes (N). MuJoCo's actuator has no limit; closing on the block it
/// squeezes with kp·q ≈ 720 N, and the difference between the two fingers' forces keeps the block
/// centred. The bound only keeps a pathological contact finite.
const FINGER_MAX_FORCE: f64 = 5_000.0;
/// The `mujoco` gripper's pad velocity servo's gain (N·s/m): far above a pad's mass over a
/// substep, so a free pad reaches the velocity MuJoCo's finger would have.
const FINGER_SERVO: f64 = 1.0e5;
/// The weld's spring: stiffness (1/s²) and damping (1/s) per unit mass.
const WELD_K: f64 = 2500.0;
const WELD_C: f64 = 100.0;
/// Finger pad half extents: along x (width), y (thickness, the slide direction) and z (length).
const PAD_HALF: [f64; 3] = [0.0135, 0.007, 0.0385];
/// The palm's own mass (kg); the weld's force moves it and the two 4 kg fingers.
const PALM_MASS: f64 = 2.0;
/// The pads' centres are 2 cm above the grip site, so their tips reach 1.85 cm below it.
const PAD_ABOVE_GRIP: f64 = 0.02;
const TIP_BELOW_GRIP: f64 = PAD_HALF[2] - PAD_ABOVE_GRIP;
/// The pad's inner face is this far from the grip site's centre line at joint position 0.
const FACE_AT_ZERO: f64 = 0.0009;
/// Where the palm may go: the arm's reach (the hook task's block at x ≥ 1.75 is beyond it) and,
/// over the table, no lower than the fingertips touching it (`Scene::reach_floor`; beside the
/// table, no lower than the fingertips touching the floor).
pub const REACH: ([f64; 3], [f64; 3]) = (
    [1.0, 0.2, TABLE_TOP + TIP_BELOW_GRIP + 0.0005],
    [1.65, 1.3, 1.0],
);
/// The floor's top.
const FLOOR_TOP: f64 = 0.0;
/// How far from the grip site's centre line the pads reach across the table's edge: in x a
/// pad's half length, in y the finger actuators' control range (not the fingers' 0.05 m range:
/// a known over-estimate, left so that the shipped programs' figures stand) plus a pad's half
/// thickness, each with 5 mm to spare.
const PAD_FOOTPRINT: [f64; 2] = [PAD_HALF[0] + 0.005, CTRL_MAX + PAD_HALF[1] + 0.005];
/// Friction of every surface (MuJoCo's default sliding friction).
const FRICTION: f64 = 1.0;
/// The contact springs' natural frequency (Hz): stiffer than rapier's default 30 Hz, so that the
/// pads do not sink into the block (`rapier.md` §3).
const CONTACT_HZ: f64 = 240.0;

/// MuJoCo's soft friction between a pad and the block, as a slip velocity along the load:
/// `(1 − d) / (d·b)` seconds times the acceleration the friction holds back. MuJoCo's contact
/// constraints are soft: the solver cancels only the fraction d (the impedance) of what would
/// accelerate the contact, and damps what is left with b = 2 / (d_max·timeconst), so a sticking
/// contact creeps at that velocity. With the pad's and the block's parameters mixed 1:1
/// (solimp (0.99, 0.99, 0.01) and (0.9, 0.95, 0.001): d 0.945–0.97; solref 0.01 and 0.02:
/// timeconst 0.015 s), d ≈ 0.96 and b ≈ 137/s. The creep is what squares up a block turned
/// between the closing pads (its corners carry a large torque), while a held block sags by a few
/// millimetres per second only. rapier's friction is exact Coulomb: with μ 1 it jams a block
/// turned by 20° or more for ever (`bench/fetch.md`).
const CREEP: f64 = (1.0 - 0.96) / (0.96 * (2.0 / (0.97 * 0.015)));

/// The contact hook that gives the pad–block contacts MuJoCo's creep ([`CREEP`]).
#[derive(Clone, Copy, Debug)]
struct SoftPads {
    block: ColliderHandle,
    pads: [ColliderHandle; 2],
    /// The solver's step (s): impulses over it are forces.
    dt: f32,
}

impl PhysicsHooks for SoftPads {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let (c1, c2) = (context.collider1, context.collider2);
        let pair = |a, b| a == self.block && self.pads.contains(&b);
        let block_first = pair(c1, c2);
        if !block_first && !pair(c2, c1) {
            return;
        }
        let block_body = if block_first {
            context.rigid_body1
        } else {
            context.rigid_body2
        };
        let Some(block) = block_body.and_then(|h| context.bodies.get(h)) else {
            return;
        };
        let com = block.center_of_mass();
        let mprops = block.mass_properties();
        let inv_mass = 1.0 / block.mass();
        let inv_inertia = mprops.effective_world_inv_inertia;
        let Some(rigid) = context.rigid_mut() else {
            return;
        };
        // The friction impulse on the first body at the last step, over the manifold.
        let impulse: Vector = rigid
            .manifold
            .points
            .iter()
            .map(|p| p.data.warmstart_tangent_world)
            .fold(Vector::ZERO, |a, b| a + b);
        let n = rigid.solver_contacts.len();
        if n == 0 || impulse.length_squared() == 0.0 {
            return;
        }
        let force = impulse / self.dt;
        let centre = rigid
            .solver_contacts
            .iter()
            .map(|c| if block_first { c.anchor1 } else { c.anchor2 })
            .fold(Vector::ZERO, |a, b| a + b)
            / n as f32;
        // The block's inverse effective mass at the manifold's centre along the force.
        let t = force.normalize();
        let arm = (centre - com).cross(t);
        let inv_eff = inv_mass + arm.dot(inv_inertia * arm);
        // The first body slips along its load, against the friction on it: v1 − v2 = −creep,
        // which rapier's friction reaches with `tangent_velocity` = +creep.
        let creep = force * (CREEP as f32 * inv_eff);
        for c in rigid.solver_contacts.iter_mut() {
            c.tangent_velocity = creep;
        }
    }
}

/// The gripper's model (`--body`). Both are the palm and two pads on slide joints driven by
/// MuJoCo's actuator gains; they differ where MuJoCo's finger differs from a rapier body.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Gripper {
    /// The default, the synthesizer's: the fingers start open, a pad is its link's 4 kg (a close
    /// grasps the block in one step) and the pads' friction is rapier's exact Coulomb friction.
    #[default]
    Rapier,
    /// MuJoCo's fingers (`bench/fetch.md`, "Programs in MuJoCo"): closed at reset, moving at the
    /// pace of the link and the joint's armature (104 kg along the slide: a close takes two
    /// steps), and the pad–block friction's creep ([`CREEP`]). A program's success with it is
    /// what it has in MuJoCo, within sampling error for five of six programs measured.
    Mujoco,
}

impl Gripper {
    /// The names `--body` takes, the default first.
    pub const NAMES: [&'static str; 2] = ["rapier", "mujoco"];

    pub fn from_name(name: &str) -> Option<Gripper> {
        match name {
            "rapier" => Some(Gripper::Rapier),
            "mujoco" => Some(Gripper::Mujoco),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Gripper::Rapier => "rapier",
            Gripper::Mujoco => "mujoco",
        }
    }
}

/// How far apart two shapes get a (speculative) contact (m).
const PREDICTION: f64 = 0.002;

/// The hook: a handle along x and a head at its far end along +y (half extents and the head's
/// centre in the hook's frame), grasped at `HOOK_SITE` on the handle.
pub const HOOK_HANDLE: [f64; 3] = [0.4, 0.015, 0.015];
pub const HOOK_HEAD: [f64; 3] = [0.015, 0.1, 0.015];
pub const HOOK_HEAD_AT: [f64; 3] = [0.4, 0.085, 0.0];
/// The hook's position (its observation, `site hook`) in its own frame.
pub const HOOK_SITE: [f64; 3] = [-0.25, 0.0, 0.0];
/// Each of the hook's two parts weighs 2 kg (the residual-policy-learning scene).
const HOOK_PART_MASS: f64 = 2.0;

/// What a scene is built from.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The table's centre and half extents (its top is at `TABLE_TOP`).
    pub table: (V3, V3),
    /// The gripper's grip site at the start.
    pub gripper: V3,
    /// The block's centre.
    pub block: V3,
    /// The hook's site (the hook lies along +x from it, its head toward +y), if the task has one.
    pub hook: Option<V3>,
    /// Fixed boxes on the table: centre and half extents.
    pub bumps: Vec<(V3, V3)>,
}

/// A Fetch scene.
#[derive(Clone, Debug)]
pub struct Scene {
    phys: Physics,
    palm: RigidBodyHandle,
    /// The +y pad and the −y pad.
    pads: [RigidBodyHandle; 2],
    fingers: [ImpulseJointHandle; 2],
    block: RigidBodyHandle,
    hook: Option<RigidBodyHandle>,
    gripper: Gripper,
    /// The table's centre and half extents.
    table: (V3, V3),
    /// The `mujoco` gripper's pad–block creep.
    soft: SoftPads,
    /// The `mujoco` gripper: each finger's slide velocity as MuJoCo's finger (link and armature)
    /// carries it, and whether a closing pad met something (it then squeezes with the actuator's
    /// position servo until the next opening command).
    finger_vel: [f64; 2],
    finger_blocked: [bool; 2],

    /// Env steps taken.
    steps: u64,
}

fn v(p: V3) -> Vector {
    Vector::new(p.x as f32, p.y as f32, p.z as f32)
}

fn p3(a: [f64; 3]) -> V3 {
    V3::new(a[0], a[1], a[2])
}

fn from(p: Vector) -> V3 {
    V3::new(p.x as f64, p.y as f64, p.z as f64)
}

fn cuboid(half: V3) -> ColliderBuilder {
    ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32).friction(FRICTION as f32)
}

impl Scene {
    /// The scene with the default gripper ([`Gripper::Rapier`]).
    pub fn new(layout: &Layout) -> Scene {
        Scene::with_gripper(layout, Gripper::Rapier)
    }

    pub fn with_gripper(layout: &Layout, gripper: Gripper) -> Scene {
        let mut params = IntegrationParameters {
            dt: DT as f32,
            ..IntegrationParameters::default()
        };
        params.contact_softness.natural_frequency = CONTACT_HZ as f32;
        params.num_solver_iterations = 4;
        // Speculative contacts start 2 mm out, not rapier's 2 cm: a pad passing 1 cm beside
        // the block's edge on its way down otherwise pushed the block into the table.
        params.normalized_prediction_distance = PREDICTION as f32;
        let mut phys = Physics {
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::default(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            joints: ImpulseJointSet::new(),
            multibody: MultibodyJointSet::new(),
            soft: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        };
        let fixed = |phys: &mut Physics, centre: V3, half: V3| {
            let b = phys
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(v(centre)));
            phys.colliders
                .insert_with_parent(cuboid(half), b, &mut phys.bodies);
        };
        fixed(&mut phys, layout.table.0, layout.table.1);
        // The floor, where a block pushed off the table ends up.
        fixed(
            &mut phys,
            V3::new(1.3, 0.75, -0.05),
            V3::new(3.0, 3.0, 0.05),
        );
        for &(c, h) in &layout.bumps {
            fixed(&mut phys, c, h);
        }

        let grip = clamp_reach(layout.gripper, layout.table);
        let palm = phys.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(v(grip))
                .lock_rotations()
                .gravity_scale(0.0)
                .can_sleep(false),
        );
        // The palm's body above the pads, so that the gripper cannot pass through what it meets
        // from above.
        let palm_half = V3::new(0.02, 0.06, 0.01);
        let palm_z = PAD_ABOVE_GRIP + PAD_HALF[2] + palm_half.z;
        let palm_volume = 8.0 * palm_half.x * palm_half.y * palm_half.z;
        phys.colliders.insert_with_parent(
            cuboid(palm_half)
                .translation(Vector::new(0.0, 0.0, palm_z as f32))
                .density((PALM_MASS / palm_volume) as f32),
            palm,
            &mut phys.bodies,
        );
        let pad_z = PAD_ABOVE_GRIP;
        let mut pads = [palm; 2];
        let mut fingers = [ImpulseJointHandle::invalid(); 2];
        let mut pad_colliders = [ColliderHandle::invalid(); 2];
        // MuJoCo's fingers start closed (q = (4e-6, 0), `bench/fetch/NOTES.md`); the default
        // gripper's start open, which saves a program its first `openGripper()`.
        let start = match gripper {
            Gripper::Rapier => FINGER_MAX,
            Gripper::Mujoco => 0.0,
        };
        for (k, side) in [1.0f64, -1.0].into_iter().enumerate() {
            let offset = FACE_AT_ZERO + start + PAD_HALF[1];
            let centre = grip + V3::new(0.0, side * offset, pad_z);
            let pad = phys.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(v(centre))
                    .lock_rotations()
                    .gravity_scale(0.0)
                    .can_sleep(false),
            );
            let volume = 8.0 * PAD_HALF[0] * PAD_HALF[1] * PAD_HALF[2];
            let mut collider = cuboid(p3(PAD_HALF)).density((FINGER_MASS / volume) as f32);
            if gripper == Gripper::Mujoco {
                collider = collider.active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS);
            }
            pad_colliders[k] = phys
                .colliders
                .insert_with_parent(collider, pad, &mut phys.bodies);
            let axis = Vector::new(0.0, side as f32, 0.0);
            // The slide: the joint frame's x is `axis`; y and z are locked, the rotations are
            // locked on both bodies.
            let joint = GenericJointBuilder::new(JointAxesMask::LIN_Y | JointAxesMask::LIN_Z)
                .local_axis1(axis)
                .local_axis2(axis)
                .local_anchor1(Vector::new(
                    0.0,
                    (side * (FACE_AT_ZERO + PAD_HALF[1])) as f32,
                    pad_z as f32,
                ))
                .local_anchor2(Vector::ZERO)
                .limits(JointAxis::LinX, [0.0, FINGER_MAX as f32])
                .motor_model(JointAxis::LinX, MotorModel::ForceBased)
                .motor_position(
                    JointAxis::LinX,
                    start as f32,
                    FINGER_KP as f32,
                    FINGER_KD as f32,
                )
                .motor_max_force(JointAxis::LinX, FINGER_MAX_FORCE as f32)
                .contacts_enabled(false);
            fingers[k] = phys.joints.insert(palm, pad, joint, true);
            pads[k] = pad;
        }

        let block_half = V3::repeat(BLOCK_HALF);
        let block = phys.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(v(layout.block))
                .can_sleep(false),
        );
        let block_collider = phys.colliders.insert_with_parent(
            cuboid(block_half).density((BLOCK_MASS / (8.0 * BLOCK_HALF.powi(3))) as f32),
            block,
            &mut phys.bodies,
        );

        let hook = layout.hook.map(|site| {
            let origin = site - p3(HOOK_SITE);
            let h = phys.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(v(origin))
                    .can_sleep(false),
            );
            let volume = |a: [f64; 3]| 8.0 * a[0] * a[1] * a[2];
            let density = 2.0 * HOOK_PART_MASS / (volume(HOOK_HANDLE) + volume(HOOK_HEAD));
            let shapes = vec![
                (
                    Pose::IDENTITY,
                    SharedShape::cuboid(
                        HOOK_HANDLE[0] as f32,
                        HOOK_HANDLE[1] as f32,
                        HOOK_HANDLE[2] as f32,
                    ),
                ),
                (
                    Pose::from_translation(v(p3(HOOK_HEAD_AT))),
                    SharedShape::cuboid(
                        HOOK_HEAD[0] as f32,
                        HOOK_HEAD[1] as f32,
                        HOOK_HEAD[2] as f32,
                    ),
                ),
            ];
            phys.colliders.insert_with_parent(
                ColliderBuilder::compound(shapes)
                    .friction(FRICTION as f32)
                    .density(density as f32),
                h,
                &mut phys.bodies,
            );
            h
        });

        Scene {
            phys,
            palm,
            pads,
            fingers,
            block,
            hook,
            gripper,
            table: layout.table,
            soft: SoftPads {
                block: block_collider,
                pads: pad_colliders,
                dt: DT as f32,
            },
            finger_vel: [0.0; 2],
            finger_blocked: [false; 2],
            steps: 0,
        }
    }

    pub fn gripper(&self) -> Gripper {
        self.gripper
    }

    /// One env step with `action` (clipped to [−1, 1]): 20 substeps of 2 ms.
    pub fn step(&mut self, action: [f64; 4]) {
        let a = action.map(|x| x.clamp(-1.0, 1.0));
        let target = clamp_reach(
            self.grip() + V3::new(a[0], a[1], a[2]) * MAX_MOVE,
            self.table,
        );
        let mass = PALM_MASS + 2.0 * FINGER_MASS;
        let ctrl = [0, 1].map(|k| (self.finger(k) + a[3]).clamp(0.0, CTRL_MAX));
        for (k, &c) in ctrl.iter().enumerate() {
            let q = self.finger(k);
            match self.gripper {
                // An opening command frees a pad the block had stopped.
                Gripper::Mujoco if c > q => self.finger_blocked[k] = false,
                Gripper::Mujoco => {}
                Gripper::Rapier => {
                    // Opening, the gains are scaled to the pad's mass over MuJoCo's finger
                    // inertia (the link and its armature), so the pad moves as MuJoCo's finger
                    // does; closing and holding they are MuJoCo's, so the squeeze is MuJoCo's.
                    let scale = if c > q {
                        FINGER_MASS / FINGER_INERTIA
                    } else {
                        1.0
                    };
                    if let Some(j) = self.phys.joints.get_mut(self.fingers[k], true) {
                        j.data.set_motor_position(
                            JointAxis::LinX,
                            c as f32,
                            (FINGER_KP * scale) as f32,
                            (FINGER_KD * scale) as f32,
                        );
                    }
                }
            }
        }
        for _ in 0..SUBSTEPS {
            let mut palm_acc = V3::zeros();
            if let Some(b) = self.phys.bodies.get_mut(self.palm) {
                let x = from(b.translation());
                let vel = from(b.linvel());
                palm_acc = (target - x) * WELD_K - vel * WELD_C;
                b.reset_forces(false);
                b.add_force(v(palm_acc * mass), true);
            }
            match self.gripper {
                Gripper::Rapier => self.phys.step(),
                Gripper::Mujoco => {
                    self.drive_fingers(ctrl, palm_acc);
                    self.phys.step_with(&self.soft);
                }
            }
        }
        self.steps += 1;
    }

    /// MuJoCo's finger for one substep: the velocity its slide reaches under the actuator
    /// (`kp·(ctrl − q)`), the joint's damping (implicit, as MuJoCo's Euler step) and the palm's
    /// acceleration on the link's own 4 kg, against the 104 kg of the link and the armature along
    /// the slide; the pad's motor drives it to that velocity with at most the force that takes,
    /// so a free pad moves at MuJoCo's pace (a close from open takes two steps, as there). A
    /// closing pad that moves at less than half that velocity has met something (the block): it
    /// then squeezes with the actuator's position servo (MuJoCo's kp and damping, so MuJoCo's
    /// squeeze) until the next opening command. (Kept on the velocity servo, the contact's and
    /// the limit's impulses on the 4 kg pad were carried on as if the 104 kg had taken them, and
    /// the grasp walked off sideways: 3% success, `bench/fetch.md`.)
    fn drive_fingers(&mut self, ctrl: [f64; 2], palm_acc: V3) {
        let palm_v = from(self.phys.bodies[self.palm].linvel());
        for (k, side) in [1.0f64, -1.0].into_iter().enumerate() {
            let q = self.finger(k);
            let qd = side * (from(self.phys.bodies[self.pads[k]].linvel()).y - palm_v.y);
            // The armature's velocity, unless what the pad met (the block, the joint's limit)
            // stopped it: then it stopped MuJoCo's finger too, with no rebound.
            let mut w = self.finger_vel[k];
            if w < -0.01 && qd > 0.5 * w {
                self.finger_blocked[k] = true;
            }
            if self.finger_blocked[k] {
                self.finger_vel[k] = qd;
                if let Some(j) = self.phys.joints.get_mut(self.fingers[k], true) {
                    j.data.set_motor(
                        JointAxis::LinX,
                        ctrl[k] as f32,
                        0.0,
                        FINGER_KP as f32,
                        FINGER_KD as f32,
                    );
                    j.data
                        .set_motor_max_force(JointAxis::LinX, FINGER_MAX_FORCE as f32);
                }
                continue;
            }
            if qd * w <= 0.0 {
                w = 0.0;
            } else if qd.abs() < w.abs() {
                w = qd;
            }
            if (q >= FINGER_MAX && w > 0.0) || (q <= 0.0 && w < 0.0) {
                w = 0.0;
            }
            let actuator = FINGER_KP * (ctrl[k] - q) - FINGER_KD * w;
            let inertial = FINGER_MASS * side * palm_acc.y;
            let next = w + DT * (actuator - inertial) / (FINGER_INERTIA + DT * FINGER_KD);
            self.finger_vel[k] = next;
            let most = actuator.abs() + inertial.abs() + FINGER_MASS * (next - qd).abs() / DT;
            if let Some(j) = self.phys.joints.get_mut(self.fingers[k], true) {
                j.data
                    .set_motor(JointAxis::LinX, 0.0, next as f32, 0.0, FINGER_SERVO as f32);
                j.data.set_motor_max_force(JointAxis::LinX, most as f32);
            }
        }
    }

    /// Put the block at rest at `centre`, turned by `yaw` radians about the vertical (for
    /// experiments such as the squeeze test in `tests.rs`, `bench/fetch/squeeze.py`'s twin).
    pub fn place_block(&mut self, centre: V3, yaw: f64) {
        if let Some(b) = self.phys.bodies.get_mut(self.block) {
            let rotation = Rotation::from_rotation_z(yaw as f32);
            b.set_position(Pose::from_parts(v(centre), rotation), true);
            b.set_linvel(Vector::ZERO, true);
            b.set_angvel(Vector::ZERO, true);
        }
    }

    /// The grip site.
    pub fn grip(&self) -> V3 {
        from(self.phys.bodies[self.palm].translation())
    }

    /// The block's centre.
    pub fn block(&self) -> V3 {
        from(self.phys.bodies[self.block].translation())
    }

    /// The hook's site (the point the gripper grasps), if the scene has a hook.
    pub fn hook(&self) -> Option<V3> {
        self.hook.map(|h| {
            let b = &self.phys.bodies[h];
            from(b.position().transform_point(v(p3(HOOK_SITE))))
        })
    }

    /// The hook's pose: its origin and its rotation as a unit quaternion (w, x, y, z).
    pub fn hook_pose(&self) -> Option<(V3, [f64; 4])> {
        self.hook.map(|h| {
            let b = &self.phys.bodies[h];
            let q = b.rotation();
            (
                from(b.translation()),
                [q.w as f64, q.x as f64, q.y as f64, q.z as f64],
            )
        })
    }

    /// The block's rotation as a unit quaternion (w, x, y, z).
    pub fn block_rotation(&self) -> [f64; 4] {
        let q = self.phys.bodies[self.block].rotation();
        [q.w as f64, q.x as f64, q.y as f64, q.z as f64]
    }

    /// Finger `k`'s joint position (0 closed, 0.05 open): its pad's inner face's distance from the
    /// grip site's centre line, less `FACE_AT_ZERO`.
    pub fn finger(&self, k: usize) -> f64 {
        let pad = from(self.phys.bodies[self.pads[k]].translation());
        let side = if k == 0 { 1.0 } else { -1.0 };
        side * (pad.y - self.grip().y) - PAD_HALF[1] - FACE_AT_ZERO
    }

    /// The pads' centres (for pictures).
    pub fn pads(&self) -> [V3; 2] {
        self.pads.map(|p| from(self.phys.bodies[p].translation()))
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }
}

/// `p` moved into the palm's reach over a table of centre and half extents `table`: the
/// fingertips stay above the table where the pads would be over it, above the floor elsewhere
/// (the hook's handle is grasped beside the table's near edge, as in MuJoCo, where the grip site
/// goes down to 0.408 there).
fn clamp_reach(p: V3, table: (V3, V3)) -> V3 {
    let (lo, hi) = REACH;
    let (x, y) = (p.x.clamp(lo[0], hi[0]), p.y.clamp(lo[1], hi[1]));
    let (c, h) = table;
    let over = (x - c.x).abs() < h.x + PAD_FOOTPRINT[0] && (y - c.y).abs() < h.y + PAD_FOOTPRINT[1];
    let floor = if over {
        lo[2]
    } else {
        FLOOR_TOP + TIP_BELOW_GRIP + 0.0005
    };
    V3::new(x, y, p.z.clamp(floor, hi[2]))
}

/// Pad geometry, for pictures: half extents, and the centre's height above the grip site.
pub fn pad_geometry() -> (V3, f64) {
    (p3(PAD_HALF), PAD_HALF[2] - TIP_BELOW_GRIP)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout() -> Layout {
        Layout {
            table: (V3::new(1.3, 0.75, 0.2), V3::new(0.25, 0.35, 0.2)),
            gripper: V3::new(1.341935, 0.749101, 0.534724),
            block: V3::new(1.3, 0.7, TABLE_TOP + BLOCK_HALF),
            hook: None,
            bumps: Vec::new(),
        }
    }

    fn toward(s: &Scene, target: V3, grip: f64) -> [f64; 4] {
        let d = (target - s.grip()) * 10.0;
        [d.x, d.y, d.z, grip]
    }

    #[test]
    fn the_fingers_open_close_and_hold_a_lifted_block() {
        let mut s = Scene::new(&layout());
        for _ in 0..3 {
            s.step([0.0, 0.0, 0.0, 1.0]);
        }
        assert!(s.finger(0) > 0.045, "open: {}", s.finger(0));
        let b = s.block();
        for _ in 0..30 {
            let a = toward(&s, b + V3::new(0.0, 0.0, 0.08), 0.0);
            s.step(a);
        }
        for _ in 0..20 {
            let mut a = toward(&s, V3::new(s.grip().x, s.grip().y, b.z - 0.02), 0.0);
            let d = (b - s.grip()) * 10.0;
            a[0] = d.x;
            a[1] = d.y;
            s.step(a);
        }
        eprintln!(
            "grip {:?} block {:?} q {}",
            s.grip(),
            s.block(),
            s.finger(0)
        );
        for _ in 0..5 {
            s.step([0.0, 0.0, 0.0, -1.0]);
        }
        let closed = s.finger(0);
        assert!(
            closed < 0.027 && closed > 0.015,
            "closed on the block: {closed}"
        );
        let goal = V3::new(1.4, 0.8, 0.6);
        for _ in 0..40 {
            let a = toward(&s, goal, -1.0);
            s.step(a);
        }
        // Carried in the grasp: the block stays between the pads.
        let held = s.block() - s.grip();
        assert!(
            held.x.abs() < 0.01 && held.y.abs() < 0.005,
            "held at {held:?}"
        );
        assert!((s.block() - goal).norm() < 0.04, "block {:?}", s.block());
        // Opened, the block falls back onto the table and comes to rest there.
        for _ in 0..25 {
            s.step([0.0, 0.0, 0.0, 1.0]);
        }
        assert!(
            s.block().z < TABLE_TOP + BLOCK_HALF + 0.003 && s.grip().z > 0.55,
            "dropped: {:?}",
            s.block()
        );
    }

    /// Pushed down, the grip stops with the fingertips on the table where there is a table under
    /// the pads, and goes lower beside it (the hook's handle is grasped 5 cm beside the table's
    /// near edge, where MuJoCo's grip site goes down to 0.408).
    #[test]
    fn the_grip_goes_below_the_tables_top_only_beside_the_table() {
        let lowest = |x: f64| {
            let mut l = layout();
            l.gripper = V3::new(x, 0.75, 0.5);
            l.block = V3::new(1.45, 0.95, TABLE_TOP + BLOCK_HALF);
            let mut s = Scene::new(&l);
            for _ in 0..20 {
                s.step([0.0, 0.0, -1.0, 1.0]);
            }
            s.grip().z
        };
        // The table spans x 1.05–1.55: over it at 1.3, beside it at 1.0.
        let over = lowest(1.3);
        assert!(
            over > TABLE_TOP + TIP_BELOW_GRIP && over < TABLE_TOP + TIP_BELOW_GRIP + 0.005,
            "over the table: {over}"
        );
        let beside = lowest(1.0);
        assert!(beside < TABLE_TOP, "beside the table: {beside}");
    }
}
