//! Placeholder until the Karel domain lands.
use crate::domain::DomainInfo;

pub static KAREL: DomainInfo = DomainInfo {
    name: "karel",
    module: include_str!("../../stdlib/karel.regus"),
    predicates: &["frontIsClear", "leftIsClear", "rightIsClear", "present"],
    skills: &["move", "turnLeft", "turnRight", "pickUp", "put"],
    objects: &["marker"],
    tasks: &[
        "stairClimber",
        "fourCorners",
        "topOff",
        "maze",
        "cleanHouse",
        "harvester",
        "seeder",
        "doorKey",
    ],
};
