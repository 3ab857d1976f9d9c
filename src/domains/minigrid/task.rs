//! The names of the eight MiniGrid tasks, apart from what they do (`tasks.rs`), so that world
//! files can name a task without depending on its generators.

/// A MiniGrid task (`--task`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Task {
    RandomCrossing,
    LavaCrossing,
    MultiRoomNoDoor,
    MultiRoom,
    LockedRoom,
    DoorKey8x8,
    PutNearTwoRoom,
    UnlockPickup,
}

impl Task {
    /// In curriculum order.
    pub const ALL: [Task; 8] = [
        Task::RandomCrossing,
        Task::LavaCrossing,
        Task::MultiRoomNoDoor,
        Task::MultiRoom,
        Task::LockedRoom,
        Task::DoorKey8x8,
        Task::PutNearTwoRoom,
        Task::UnlockPickup,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Task::RandomCrossing => "randomCrossing",
            Task::LavaCrossing => "lavaCrossing",
            Task::MultiRoomNoDoor => "multiRoomNoDoor",
            Task::MultiRoom => "multiRoom",
            Task::LockedRoom => "lockedRoom",
            Task::DoorKey8x8 => "doorKey8x8",
            Task::PutNearTwoRoom => "putNearTwoRoom",
            Task::UnlockPickup => "unlockPickup",
        }
    }

    /// The gym id of the artifact's environment.
    pub fn gym_id(self) -> &'static str {
        match self {
            Task::RandomCrossing => "MiniGrid-RandomCrossingS11N5-v0",
            Task::LavaCrossing => "MiniGrid-RandomLavaCrossingS11N5-v0",
            Task::MultiRoomNoDoor => "MiniGrid-MultiRoomNoDoor-N6-v0",
            Task::MultiRoom => "MiniGrid-MultiRoom-N6-v0",
            Task::LockedRoom => "MiniGrid-LockedRoom-v0",
            Task::DoorKey8x8 => "MiniGrid-DoorKey-8x8-v0",
            Task::PutNearTwoRoom => "MiniGrid-PutNearTwoRoom-v0",
            Task::UnlockPickup => "MiniGrid-UnlockPickup-v0",
        }
    }

    /// The task of a CLI name, or of its gym id.
    pub fn from_name(name: &str) -> Option<Task> {
        Task::ALL
            .into_iter()
            .find(|t| t.name() == name || t.gym_id() == name)
    }
}
