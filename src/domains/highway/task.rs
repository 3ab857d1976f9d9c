//! The highway tasks' names, apart from their generators (`tasks.rs`), so that world files can name a
//! task without depending on them.

/// A highway task (`--task`): the traffic density the scene is drawn with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Task {
    /// `vehicles_density` 1.0, the artifact's evaluation setting.
    Highway,
    /// `vehicles_density` 0.2, the artifact's search seed's setting.
    HighwaySparse,
}

impl Task {
    pub const ALL: [Task; 2] = [Task::Highway, Task::HighwaySparse];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Task::Highway => "highway",
            Task::HighwaySparse => "highwaySparse",
        }
    }

    /// The task of a CLI name.
    pub fn from_name(name: &str) -> Option<Task> {
        Task::ALL.into_iter().find(|t| t.name() == name)
    }
}
