//! The domains regusc runs programs in, one folder each, and the one place they are registered.
//!
//! A domain is a folder `src/domains/<name>/` with its declarations (`stdlib/<name>.regus`), its tasks,
//! its world files, its pictures and its synthesis settings; it implements [`crate::domain::Domain`]
//! and the command line's adapter (`cli::env::Env`). Adding one means its folder, a line in
//! [`ALL`] and an arm in [`with_env!`](crate::with_env): `--env`, `import`, the CLI commands and the
//! language server all read these two.

use crate::domain::DomainInfo;

pub mod ant;
pub mod fetch;
pub mod geom;
pub mod highway;
pub mod karel;
pub mod minigrid;
pub mod physics3d;

/// Every domain this build knows, in the order `--help` and diagnostics list them.
pub static ALL: [&DomainInfo; 5] = [
    &karel::KAREL,
    &minigrid::MINIGRID,
    &highway::HIGHWAY,
    &fetch::FETCH,
    &ant::ANT,
];

/// Runs `$body` with the type alias `$D` bound to the domain named `$name` (a `&str`), as
/// `Some(body)`; `None` for a name no domain has. The one dispatch from a name to a domain's type.
#[macro_export]
macro_rules! with_env {
    ($name:expr, $D:ident => $body:expr) => {
        match $name {
            "karel" => {
                type $D = $crate::domains::karel::Karel;
                Some($body)
            }
            "minigrid" => {
                type $D = $crate::domains::minigrid::MiniGrid;
                Some($body)
            }
            "highway" => {
                type $D = $crate::domains::highway::Highway;
                Some($body)
            }
            "fetch" => {
                type $D = $crate::domains::fetch::Fetch;
                Some($body)
            }
            "ant" => {
                type $D = $crate::domains::ant::Ant;
                Some($body)
            }
            _ => None,
        }
    };
}
