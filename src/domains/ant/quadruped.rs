//! The legged body on rapier3d: MuJoCo's Ant (Gymnasium's `ant.xml`) walking the maze on four
//! direction gaits.
//!
//! - **The robot** is the Ant's tree of rigid bodies: a torso (a ball of radius 0.25 with the four
//!   legs' first capsules, `aux_i` in the XML, as extra colliders) whose centre starts 0.75 above
//!   the floor; per leg a thigh (capsule of radius 0.08 from the hip at `0.2·(±1, ±1)` to
//!   `0.4·(±1, ±1)`) on a hip joint about z (range ±30°), and a shin (capsule of radius 0.08 of
//!   length `0.4·√2`) on an ankle joint about the horizontal axis perpendicular to the leg (range
//!   30°–70° towards the floor; the XML's per-leg signs are one convention here: the axis is
//!   `z × leg`, a positive angle lowers the foot). Density 5 (0.91 kg in all), friction 1. The
//!   joints are rapier impulse joints (`rapier.md` §4: as stable as multibody joints for this
//!   robot and 3.6× cheaper) with `ForceBased` position motors, torque bounded by MuJoCo's gear
//!   (150 N·m at `ctrl = ±1`).
//! - **The world** is a floor (a half-space: no edge to walk off) and the maze's walls as fixed
//!   boxes 1 m tall. The robot's colliders are in a group that meets only the floor and the walls
//!   (not each other, as MuJoCo's `conaffinity 0`).
//! - **The timestep** is the artifact's: its ant models (`ant_gear10_dt3_*.xml`) include
//!   multiworld's `config_dt3.xml`, whose `timestep` is 0.03 s, so one `move()` of `FRAME_SKIP` = 5
//!   physics steps (the artifact's frame skip) lasts 0.15 s, three times the planar robot's
//!   control step. Rapier integrates each physics step in `Gait::substeps` = 3 steps of 0.01 s,
//!   the timestep at which this robot's contact and motors were measured stable (Gymnasium's
//!   `ant.xml`). Before 2026-12-25 a physics step was 0.01 s and a move 0.05 s (`bench/ant.md`).
//! - **The gaits** replace the artifact's four learned direction primitives (whose weights it does
//!   not ship): a trot from a central pattern generator, diagonal legs in phase, the two pairs in
//!   anti-phase, at 5.5 Hz, the hip swinging ±20°. A leg's hip's target swings by `hip_amp · c_i · cos ψ` and its
//!   ankle's by `ankle_mid + ankle_amp · sin(ψ + ankle_lead)`; with the lead of −90° the ankle's
//!   target is a quarter cycle behind the 1.75 Hz trot's (whose foot was down while `sin ψ > 0`,
//!   when the hip sweeps the foot backwards), which presumably makes up for the motors' lag at
//!   this frequency: it was found by measuring, not derived (`bench/ant.md`). `c_i` is the
//!   leg's swing tangent (`z × leg`) projected on the walking
//!   direction *in the torso's frame*, so the gait walks in world directions whatever the torso's
//!   yaw, plus a common term that turns the torso back to yaw 0. The walking direction itself is the
//!   heading's world unit vector bent back towards the line of travel (the torso's lateral
//!   coordinate when the heading was last changed) by `LATERAL_GAIN` per metre of offset, so the
//!   drift stays bounded; for the first `line_settle` moves after a turn (3, 0.45 s) the line
//!   follows the torso, so the old heading's momentum is not walked back. The steering is taken
//!   anew at every physics step (0.03 s). Options off in `Gait::DEFAULT` (examples and
//!   measurements set them): the direction bent against the torso's velocity across the new
//!   heading (`turn_vel_gain` per m/s, at most `vel_max`; `vel_gain` outside those moves), which
//!   brakes the old heading's momentum, and for the first `turn_kd_moves` moves after a turn
//!   the motors' damping `turn_kd` instead of `kd`. The gait's phase runs on between moves; a
//!   turn only changes the direction.
//! - **A flip** (the torso's up axis has z below [`FLIP_UP_Z`], or the state is not finite) ends
//!   the run as a failure.
//!
//! A state is `Clone` (a clone starts a fresh `PhysicsPipeline`, a workspace) and a run is a pure
//! function of its start, its seed and its commands (`enhanced-determinism`). The gait
//! controller allocates nothing; rapier3d's `PhysicsPipeline::step` allocates about 10 times a
//! rapier step (`bench/ant.md`).

use super::maze::{Heading, Rect};
use crate::domains::physics3d::Physics;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::*;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

/// The artifact's physics timestep: its ant models (`ant_gear10_dt3_*.xml`) include multiworld's
/// `config_dt3.xml`, `timestep="0.03"` (RK4), so one `move()` of `FRAME_SKIP` steps lasts 0.15 s.
pub const DT: f64 = 0.03;
/// Physics steps per control step (the artifact's `frame_skip`).
pub const FRAME_SKIP: usize = 5;
/// A flipped robot: the torso's up axis' z below this (about 72° of tilt).
pub const FLIP_UP_Z: f64 = 0.3;

/// The torso ball's radius and the legs' capsules' radius.
pub(crate) const TORSO_R: f32 = 0.25;
const LEG_R: f32 = 0.08;
/// The torso's centre above the floor at the start.
const TORSO_Z: f32 = 0.75;
/// MuJoCo's `density="5.0"`.
const DENSITY: f32 = 5.0;
const FRICTION: f32 = 1.0;
/// MuJoCo's gear: the most a joint's motor applies (N·m).
const GEAR: f32 = 150.0;
/// The wall boxes' height.
const WALL_HEIGHT: f32 = 1.0;

const HIP_RANGE: f64 = 30.0 * PI / 180.0;
const ANKLE_RANGE: (f64, f64) = (30.0 * PI / 180.0, 70.0 * PI / 180.0);

/// The quadruped in one recorded frame (world coordinates, metres): the torso's height, and per
/// leg the hip, the knee (the ankle joint) and the foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Posture {
    pub z: f32,
    pub legs: [[[f32; 3]; 3]; 4],
}

/// A gait's parameters (the tuning is in `bench/ant.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gait {
    /// Cycles per second.
    pub freq: f64,
    /// The hip's swing amplitude [rad].
    pub hip_amp: f64,
    /// The ankle's mid angle and amplitude [rad].
    pub ankle_mid: f64,
    pub ankle_amp: f64,
    /// Position motors' stiffness [N·m/rad] and damping [N·m·s/rad].
    pub kp: f64,
    pub kd: f64,
    /// Steering: direction bend per metre of lateral offset, and its most.
    pub lateral_gain: f64,
    pub lateral_max: f64,
    /// Yaw correction: swing share per radian of yaw error.
    pub yaw_gain: f64,
    /// The torso's yaw the correction holds [rad].
    pub yaw_target: f64,
    /// Rapier steps per physics step of `DT` (each integrates `DT / substeps`).
    pub substeps: usize,
    /// Solver iterations per rapier step.
    pub iterations: usize,
    /// The most a motor applies [N·m] (MuJoCo's gear is 150).
    pub max_torque: f64,
    /// Multibody (reduced-coordinate) joints instead of impulse joints.
    pub multibody: bool,
    /// The ankle's phase lead over the hip's swing [rad] (0: the foot is lowest mid-stance).
    pub ankle_lead: f64,
    /// The second diagonal pair's phase behind the first [rad] (π: a trot).
    pub pair_offset: f64,
    /// Moves after a turn during which the walking direction blends from the old heading into
    /// the new one (0: it switches at once).
    pub turn_blend: u32,
    /// Moves after a turn during which the line of travel follows the torso (the sideways
    /// momentum of the old heading is not walked back).
    pub line_settle: u32,
    /// Lateral damping: direction bend per m/s of the torso's velocity across the heading.
    pub vel_gain: f64,
    /// The same for the `line_settle` moves after a turn (the old heading's momentum).
    pub turn_vel_gain: f64,
    /// The velocity term's most.
    pub vel_max: f64,
    /// The motors' damping for the `turn_kd_moves` moves after a turn [N·m·s/rad].
    pub turn_kd: f64,
    pub turn_kd_moves: u32,
}

impl Gait {
    pub const DEFAULT: Gait = Gait {
        freq: 5.5,
        hip_amp: 20.0 * PI / 180.0,
        ankle_mid: 55.0 * PI / 180.0,
        ankle_amp: 15.0 * PI / 180.0,
        kp: 300.0,
        kd: 10.0,
        lateral_gain: 2.0,
        lateral_max: 0.7,
        yaw_gain: 3.0,
        yaw_target: 0.0,
        substeps: 3,
        iterations: 4,
        max_torque: GEAR as f64,
        multibody: false,
        ankle_lead: -90.0 * PI / 180.0,
        pair_offset: PI,
        turn_blend: 0,
        line_settle: 3,
        vel_gain: 0.0,
        turn_vel_gain: 0.0,
        vel_max: 0.0,
        turn_kd: 10.0,
        turn_kd_moves: 0,
    };

    /// Sets the field named `key` (as `examples/ant_gait.rs` names them; angles in degrees) to
    /// `v`; false for an unknown key.
    pub fn set(&mut self, key: &str, v: f64) -> bool {
        let deg = v.to_radians();
        match key {
            "freq" => self.freq = v,
            "hip" => self.hip_amp = deg,
            "mid" => self.ankle_mid = deg,
            "ankle" => self.ankle_amp = deg,
            "kp" => self.kp = v,
            "kd" => self.kd = v,
            "lat" => self.lateral_gain = v,
            "latmax" => self.lateral_max = v,
            "yaw" => self.yaw_gain = v,
            "yawto" => self.yaw_target = deg,
            "sub" => self.substeps = (v as usize).max(1),
            "iter" => self.iterations = v as usize,
            "max" => self.max_torque = v,
            "mb" => self.multibody = v != 0.0,
            "lead" => self.ankle_lead = deg,
            "pair" => self.pair_offset = deg,
            "blend" => self.turn_blend = v as u32,
            "settle" => self.line_settle = v as u32,
            "vlat" => self.vel_gain = v,
            "vturn" => self.turn_vel_gain = v,
            "vmax" => self.vel_max = v,
            "kdturn" => self.turn_kd = v,
            "kdmoves" => self.turn_kd_moves = v as u32,
            _ => return false,
        }
        true
    }
}

/// The four legs' directions in the torso's frame (front left, front right, back left, back
/// right as the XML lists them); legs 0 and 2, and 1 and 3, are diagonal pairs.
const LEGS: [(f64, f64); 4] = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];

/// A joint of either kind.
#[derive(Clone, Copy, Debug)]
enum Joint {
    Impulse(ImpulseJointHandle),
    Multibody(MultibodyJointHandle),
}

/// The robot's colliders' group, and the world's.
const ROBOT: Group = Group::GROUP_1;
const WORLD: Group = Group::GROUP_2;

/// The quadruped in its maze.
#[derive(Clone)]
pub struct Quadruped {
    phys: Physics,
    gait: Gait,
    torso: RigidBodyHandle,
    /// Per leg: the thigh and the shin, and their joints (hip, ankle).
    links: [[RigidBodyHandle; 2]; 4],
    joints: [[Joint; 2]; 4],
    /// The CPG's phase [rad].
    phase: f64,
    /// The heading of the last move and the line of travel's lateral coordinate.
    heading: Option<Heading>,
    line: f64,
    /// The heading before the last turn and the moves since it.
    previous: Option<Heading>,
    since_turn: u32,
    /// Physics steps taken.
    steps: u64,
    flipped: bool,
}

impl std::fmt::Debug for Quadruped {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (x, y) = self.position();
        f.debug_struct("Quadruped")
            .field("x", &x)
            .field("y", &y)
            .field("steps", &self.steps)
            .finish()
    }
}

fn vec(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x as f32, y as f32, z as f32)
}

impl Quadruped {
    /// The robot standing with its torso over `(x, y)` among `walls`; the gait's starting phase
    /// and the torso's yaw (up to 0.1 rad times `noise`) are drawn from `seed`.
    pub fn new(x: f64, y: f64, walls: &[Rect], seed: u64, noise: f64, gait: Gait) -> Quadruped {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7175_6164_7275_7065);
        let phase = TAU * rng.random::<f64>() * noise.min(1.0);
        let yaw = noise * 0.1 * (2.0 * rng.random::<f64>() - 1.0);

        let params = IntegrationParameters {
            dt: (DT / gait.substeps as f64) as f32,
            num_solver_iterations: gait.iterations,
            ..IntegrationParameters::default()
        };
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
        let world_groups = InteractionGroups::new(WORLD, ROBOT, InteractionTestMode::And);
        let robot_groups = InteractionGroups::new(ROBOT, WORLD, InteractionTestMode::And);

        // The floor: the plane z = 0, without an edge to walk off.
        let floor = phys.bodies.insert(RigidBodyBuilder::fixed());
        phys.colliders.insert_with_parent(
            ColliderBuilder::halfspace(rapier3d::na::Unit::new_unchecked(Vector::Z))
                .friction(FRICTION)
                .collision_groups(world_groups),
            floor,
            &mut phys.bodies,
        );
        for w in walls {
            let (cx, cy) = w.centre();
            let (hx, hy) = w.half();
            let b = phys
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(vec(
                    cx,
                    cy,
                    f64::from(WALL_HEIGHT) / 2.0,
                )));
            phys.colliders.insert_with_parent(
                ColliderBuilder::cuboid(
                    hx.max(1e-3) as f32,
                    hy.max(1e-3) as f32,
                    WALL_HEIGHT / 2.0,
                )
                .friction(0.0)
                .collision_groups(world_groups),
                b,
                &mut phys.bodies,
            );
        }

        // The torso, turned by `yaw` about z: every point of the robot is placed in that frame.
        let rot = Rotation::from_rotation_z(yaw as f32);
        let origin = vec(x, y, f64::from(TORSO_Z));
        let at = |p: Vector| origin + rot * p;
        let torso = phys.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(origin)
                .rotation(Vector::new(0.0, 0.0, yaw as f32))
                .can_sleep(false),
        );
        let part = |shape: ColliderBuilder| {
            shape
                .density(DENSITY)
                .friction(FRICTION)
                .collision_groups(robot_groups)
        };
        phys.colliders.insert_with_parent(
            part(ColliderBuilder::ball(TORSO_R)),
            torso,
            &mut phys.bodies,
        );
        let mut links = [[torso; 2]; 4];
        let mut joints = [[Joint::Impulse(ImpulseJointHandle::invalid()); 2]; 4];
        let insert =
            |phys: &mut Physics, a: RigidBodyHandle, b: RigidBodyHandle, j: GenericJoint| {
                if gait.multibody {
                    match phys.multibody.insert(a, b, j, true) {
                        Some(h) => Joint::Multibody(h),
                        None => Joint::Impulse(phys.joints.insert(a, b, j, true)),
                    }
                } else {
                    Joint::Impulse(phys.joints.insert(a, b, j, true))
                }
            };
        for (i, &(lx, ly)) in LEGS.iter().enumerate() {
            let d = Vector::new(lx as f32, ly as f32, 0.0);
            // aux_i: the leg's first capsule, fixed to the torso.
            phys.colliders.insert_with_parent(
                part(ColliderBuilder::capsule_from_endpoints(
                    Vector::ZERO,
                    d * 0.2,
                    LEG_R,
                )),
                torso,
                &mut phys.bodies,
            );
            // The thigh: its frame at the hip, turned as the torso.
            let thigh = phys.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(at(d * 0.2))
                    .rotation(Vector::new(0.0, 0.0, yaw as f32))
                    .can_sleep(false),
            );
            phys.colliders.insert_with_parent(
                part(ColliderBuilder::capsule_from_endpoints(
                    Vector::ZERO,
                    d * 0.2,
                    LEG_R,
                )),
                thigh,
                &mut phys.bodies,
            );
            let hip = RevoluteJointBuilder::new(Vector::Z)
                .local_anchor1(d * 0.2)
                .local_anchor2(Vector::ZERO)
                .limits([-HIP_RANGE as f32, HIP_RANGE as f32])
                .motor_model(MotorModel::ForceBased)
                .motor_position(0.0, gait.kp as f32, gait.kd as f32)
                .motor_max_force(gait.max_torque as f32)
                .contacts_enabled(false);
            joints[i][0] = insert(&mut phys, torso, thigh, hip.build().into());
            // The shin, horizontal at the start (the ankle's angle 0) as in the XML; the motor
            // lowers it into the range at once.
            let shin = phys.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .translation(at(d * 0.4))
                    .rotation(Vector::new(0.0, 0.0, yaw as f32))
                    .can_sleep(false),
            );
            phys.colliders.insert_with_parent(
                part(ColliderBuilder::capsule_from_endpoints(
                    Vector::ZERO,
                    d * 0.4,
                    LEG_R,
                )),
                shin,
                &mut phys.bodies,
            );
            let axis = Vector::Z.cross(d).normalize();
            let ankle = RevoluteJointBuilder::new(axis)
                .local_anchor1(d * 0.2)
                .local_anchor2(Vector::ZERO)
                .limits([ANKLE_RANGE.0 as f32, ANKLE_RANGE.1 as f32])
                .motor_model(MotorModel::ForceBased)
                .motor_position(gait.ankle_mid as f32, gait.kp as f32, gait.kd as f32)
                .motor_max_force(gait.max_torque as f32)
                .contacts_enabled(false);
            joints[i][1] = insert(&mut phys, thigh, shin, ankle.build().into());
            links[i] = [thigh, shin];
        }
        let mut q = Quadruped {
            phys,
            gait,
            torso,
            links,
            joints,
            phase,
            heading: None,
            line: 0.0,
            previous: None,
            since_turn: 0,
            steps: 0,
            flipped: false,
        };
        // Let it stand: half a second holding the mid pose.
        let stand = (0.5 * q.gait.substeps as f64 / DT).round() as usize;
        for _ in 0..stand {
            q.phys.step();
        }
        q
    }

    /// The torso's centre on the floor plane.
    pub fn position(&self) -> (f64, f64) {
        let t = self.phys.bodies[self.torso].translation();
        (f64::from(t.x), f64::from(t.y))
    }

    /// The torso's height.
    pub fn height(&self) -> f64 {
        f64::from(self.phys.bodies[self.torso].translation().z)
    }

    /// The z component of the torso's up axis (1 upright, −1 on its back).
    pub fn up_z(&self) -> f64 {
        let r = self.phys.bodies[self.torso].rotation();
        f64::from((*r * Vector::Z).z)
    }

    /// The torso's yaw [rad].
    pub fn yaw(&self) -> f64 {
        let r = self.phys.bodies[self.torso].rotation();
        let fwd = *r * Vector::X;
        f64::from(fwd.y).atan2(f64::from(fwd.x))
    }

    pub fn flipped(&self) -> bool {
        self.flipped
    }

    pub fn physics_steps(&self) -> u64 {
        self.steps
    }

    /// The torso's height and the legs' joints, as the 3-D view of a recorded frame draws them.
    pub fn posture(&self) -> Posture {
        let legs = self
            .legs()
            .map(|leg| leg.map(|(x, y, z)| [x as f32, y as f32, z as f32]));
        Posture {
            z: self.height() as f32,
            legs,
        }
    }

    /// The world positions of the robot's capsules' end points: per leg the hip, the knee (the
    /// ankle joint) and the foot (for pictures).
    pub fn legs(&self) -> [[(f64, f64, f64); 3]; 4] {
        let mut out = [[(0.0, 0.0, 0.0); 3]; 4];
        for (i, &(lx, ly)) in LEGS.iter().enumerate() {
            let d = Vector::new(lx as f32, ly as f32, 0.0);
            let thigh = self.phys.bodies[self.links[i][0]].position();
            let shin = self.phys.bodies[self.links[i][1]].position();
            let p = |v: Vector| (f64::from(v.x), f64::from(v.y), f64::from(v.z));
            out[i] = [
                p(thigh.transform_point(Vector::ZERO)),
                p(shin.transform_point(Vector::ZERO)),
                p(shin.transform_point(d * 0.4)),
            ];
        }
        out
    }

    /// Turns the whole robot upside down about the torso's centre (tests of the flip).
    #[cfg(test)]
    pub(crate) fn knock_over(&mut self) {
        let centre = self.phys.bodies[self.torso].translation();
        let turn = Rotation::from_rotation_x(std::f32::consts::PI);
        let mut handles = vec![self.torso];
        handles.extend(self.links.iter().flatten());
        for h in handles {
            let b = &mut self.phys.bodies[h];
            let p = centre + turn * (b.translation() - centre);
            let r = turn * *b.rotation();
            b.set_position(Pose::from_parts(p, r), true);
        }
    }

    /// One rapier step of `DT / Gait::substeps` seconds: the gait's joint targets at its phase, with
    /// each leg's swing share `share` and the motors' damping `kd`.
    fn substep(&mut self, share: &[f64; 4], kd: f64) {
        let g = self.gait;
        for (k, sh) in share.iter().enumerate() {
            let psi = self.phase + if k % 2 == 0 { 0.0 } else { g.pair_offset };
            let hip = g.hip_amp * sh * psi.cos();
            let ankle = g.ankle_mid + g.ankle_amp * (psi + g.ankle_lead).sin();
            for (j, t) in [hip, ankle].into_iter().enumerate() {
                let data = match self.joints[k][j] {
                    Joint::Impulse(h) => self.phys.joints.get_mut(h, false).map(|j| &mut j.data),
                    Joint::Multibody(h) => self
                        .phys
                        .multibody
                        .get_mut(h)
                        .and_then(|(mb, link)| mb.link_mut(link))
                        .map(|l| &mut l.joint.data),
                };
                if let Some(data) = data {
                    data.set_motor_position(JointAxis::AngX, t as f32, g.kp as f32, kd as f32);
                }
            }
        }
        self.phys.step();
        self.steps += 1;
        self.phase = (self.phase + TAU * g.freq * DT / g.substeps as f64) % TAU;
    }

    /// One control step walking towards `h`: `FRAME_SKIP` physics steps of the gait.
    pub fn step(&mut self, h: Heading) {
        if self.flipped {
            return;
        }
        let (hx, hy) = h.unit();
        let (x, y) = self.position();
        // The lateral coordinate: along the heading's left normal.
        let lateral = -hy * x + hx * y;
        if self.heading != Some(h) {
            self.previous = self.heading;
            self.heading = Some(h);
            self.line = lateral;
            self.since_turn = 0;
        }
        let g = self.gait;
        let settling = self.since_turn < g.line_settle;
        let kv = if settling {
            g.turn_vel_gain
        } else {
            g.vel_gain
        };
        let blend = self
            .previous
            .filter(|_| self.since_turn < g.turn_blend)
            .map(|p| {
                // The old heading's share falls linearly over the blend.
                let w = 1.0 - f64::from(self.since_turn + 1) / f64::from(g.turn_blend + 1);
                let (px, py) = p.unit();
                (w * px, w * py)
            });
        let kd = if self.since_turn < g.turn_kd_moves {
            g.turn_kd
        } else {
            g.kd
        };
        self.since_turn = self.since_turn.saturating_add(1);
        for _ in 0..FRAME_SKIP {
            // The steering is the gait's feedback, taken anew at every physics step.
            let (x, y) = self.position();
            let lateral = -hy * x + hx * y;
            if settling {
                self.line = lateral;
            }
            let v = self.phys.bodies[self.torso].linvel();
            let v_lat = -hy * f64::from(v.x) + hx * f64::from(v.y);
            let bend = (-(lateral - self.line) * g.lateral_gain)
                .clamp(-g.lateral_max, g.lateral_max)
                + (-kv * v_lat).clamp(-g.vel_max, g.vel_max);
            // The walking direction in the world, then in the torso's frame.
            let (mut ux, mut uy) = (hx - hy * bend, hy + hx * bend);
            if let Some((px, py)) = blend {
                ux += px;
                uy += py;
            }
            let n = (ux * ux + uy * uy).sqrt();
            let yaw = self.yaw();
            let (c, s) = (yaw.cos(), yaw.sin());
            let (bx, by) = ((c * ux + s * uy) / n, (-s * ux + c * uy) / n);
            // A positive common swing share turns the torso counter-clockwise.
            let err = (yaw - g.yaw_target + PI).rem_euclid(TAU) - PI;
            let turn = (-g.yaw_gain * err).clamp(-0.5, 0.5);
            let mut share = [0.0; 4];
            for (k, &(lx, ly)) in LEGS.iter().enumerate() {
                // The leg's swing tangent z × leg (unit) projected on the direction: ±1/√2 along
                // an axis, scaled so that a leg at 45° to the direction swings by the full
                // amplitude.
                let (tx, ty) = (-ly * FRAC_1_SQRT_2, lx * FRAC_1_SQRT_2);
                share[k] = ((tx * bx + ty * by) / FRAC_1_SQRT_2 + turn).clamp(-1.0, 1.0);
            }
            for _ in 0..g.substeps {
                self.substep(&share, kd);
            }
        }
        let (x, y) = self.position();
        let up = self.up_z();
        if !(x.is_finite() && y.is_finite() && up.is_finite()) || up < FLIP_UP_Z {
            self.flipped = true;
        }
    }
}
