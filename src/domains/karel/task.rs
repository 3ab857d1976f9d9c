//! The names of the eight Karel tasks, apart from what they do (`tasks.rs`), so that world files
//! can name a task without depending on its generators.

/// A Karel task (`--task`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Task {
    StairClimber,
    FourCorners,
    TopOff,
    Maze,
    CleanHouse,
    Harvester,
    Seeder,
    DoorKey,
}

impl Task {
    pub const ALL: [Task; 8] = [
        Task::StairClimber,
        Task::FourCorners,
        Task::TopOff,
        Task::Maze,
        Task::CleanHouse,
        Task::Harvester,
        Task::Seeder,
        Task::DoorKey,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Task::StairClimber => "stairClimber",
            Task::FourCorners => "fourCorners",
            Task::TopOff => "topOff",
            Task::Maze => "maze",
            Task::CleanHouse => "cleanHouse",
            Task::Harvester => "harvester",
            Task::Seeder => "seeder",
            Task::DoorKey => "doorKey",
        }
    }

    /// The task of a CLI name (exactly as [`Task::name`] spells it).
    pub fn from_name(name: &str) -> Option<Task> {
        Task::ALL.into_iter().find(|t| t.name() == name)
    }
}
