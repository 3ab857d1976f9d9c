//! The rapier3d world the 3-D domains (Fetch, the quadruped ant) step: every set rapier's
//! pipeline needs, `Clone` so that the synthesizer can copy an episode.

use rapier3d::prelude::*;

/// The physics state. `PhysicsPipeline` is a workspace, so a clone starts a fresh one.
pub struct Physics {
    pub params: IntegrationParameters,
    pub pipeline: PhysicsPipeline,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub joints: ImpulseJointSet,
    pub multibody: MultibodyJointSet,
    pub soft: SoftBodySet,
    pub ccd: CCDSolver,
}

impl Clone for Physics {
    fn clone(&self) -> Physics {
        Physics {
            params: self.params,
            pipeline: PhysicsPipeline::new(),
            islands: self.islands.clone(),
            broad_phase: self.broad_phase.clone(),
            narrow_phase: self.narrow_phase.clone(),
            bodies: self.bodies.clone(),
            colliders: self.colliders.clone(),
            joints: self.joints.clone(),
            multibody: self.multibody.clone(),
            soft: self.soft.clone(),
            ccd: self.ccd.clone(),
        }
    }
}

impl Physics {
    /// One step under gravity (−9.81 m/s² along z).
    pub fn step(&mut self) {
        self.step_with(&());
    }

    /// One step under gravity with `hooks` (contact modification).
    pub fn step_with(&mut self, hooks: &dyn PhysicsHooks) {
        self.pipeline.step(
            Vector::new(0.0, 0.0, -9.81),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.joints,
            &mut self.multibody,
            &mut self.soft,
            &mut self.ccd,
            hooks,
            &(),
        );
    }
}

impl std::fmt::Debug for Physics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Physics { .. }")
    }
}
