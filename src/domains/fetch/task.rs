//! The Fetch tasks' names, apart from their generators (`tasks.rs`), so that world files can name a
//! task without depending on them.

/// A Fetch task (`--task`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Task {
    /// The artifact's pick-and-place: the block on the table, the goal on it or in the air, a
    /// grasped block slips out with probability 0.2 on every step.
    PickAndPlace,
    /// The same without the slip, for reference.
    PickAndPlaceNoSlip,
    /// The artifact's hook: the block beyond the arm's reach, a fixed goal, and an L-shaped hook
    /// to pull the block in with.
    Hook,
    /// The hook on a table scattered with rigid bumps (the paper's variant).
    HookBumps,
}

impl Task {
    pub const ALL: [Task; 4] = [
        Task::PickAndPlace,
        Task::PickAndPlaceNoSlip,
        Task::Hook,
        Task::HookBumps,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Task::PickAndPlace => "pickAndPlace",
            Task::PickAndPlaceNoSlip => "pickAndPlaceNoSlip",
            Task::Hook => "hook",
            Task::HookBumps => "hookBumps",
        }
    }

    /// The task of a CLI name.
    pub fn from_name(name: &str) -> Option<Task> {
        Task::ALL.into_iter().find(|t| t.name() == name)
    }

    /// Whether the scene has the hook.
    pub fn has_hook(self) -> bool {
        matches!(self, Task::Hook | Task::HookBumps)
    }

    /// The probability that a grasped block slips out on a step.
    pub fn slip(self) -> f64 {
        match self {
            Task::PickAndPlace => 0.2,
            _ => 0.0,
        }
    }
}
