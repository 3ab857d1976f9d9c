//! The ant tasks' names, apart from their mazes (`tasks.rs`), so that world files can name a task
//! without depending on them.

/// An ant maze (`--task`), named after the shape the paper gives it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Task {
    /// The artifact's `AntULongTestEnv` (`u_long`): one wall in the middle of a long box.
    AntU,
    /// `AntFbMedTestEnv` (`fb_med`): two offset walls, an S.
    AntS,
    /// `AntMazeMedTestEnv` (`maze_med`): a middle wall and four bars, a π.
    AntPi,
    /// `AntFgMedTestEnv` (`fg_med`): a bar on two posts over a short middle wall, a W.
    AntW,
}

impl Task {
    pub const ALL: [Task; 4] = [Task::AntU, Task::AntS, Task::AntPi, Task::AntW];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Task::AntU => "antU",
            Task::AntS => "antS",
            Task::AntPi => "antPi",
            Task::AntW => "antW",
        }
    }

    /// The artifact's maze name.
    pub fn artifact_name(self) -> &'static str {
        match self {
            Task::AntU => "u_long",
            Task::AntS => "fb_med",
            Task::AntPi => "maze_med",
            Task::AntW => "fg_med",
        }
    }

    /// The task of a CLI name.
    pub fn from_name(name: &str) -> Option<Task> {
        Task::ALL.into_iter().find(|t| t.name() == name)
    }
}
