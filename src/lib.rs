//! regusc: the ReGuS language toolchain — parse, check, format, run and evaluate robot-control
//! programs whose rewards come from an environment (PLDI 2024, "Reward-Guided Synthesis of Intelligent
//! Agents with Control Structures").
//!
//! The whole pipeline in one example: compile a program against a domain, run it in an environment
//! with limits, and read the reward.
//!
//! ```
//! use regusc::domain::Domain;
//! use regusc::karel::{Karel, Task};
//! use regusc::session::Session;
//!
//! // The paper's Fig. 5b: clean one floor of the house.
//! let source = "
//!     while (not present(marker)) {
//!         while (not present(marker)) {
//!             if (leftIsClear()) turnLeft();
//!             if (not frontIsClear()) turnRight();
//!             move();
//!         } pickUp(marker);
//!     }; pickUp(marker);
//! ";
//! let mut session = Session::with_env("karel");
//! let file = session.add_source("fig5b.regus", source);
//! let compiled = session.compile(file);
//! assert!(compiled.diagnostics.is_empty());
//! let program = compiled.program.expect("no errors, so a program");
//!
//! let mut world = Karel::new(Task::CleanHouse);
//! world.reset_seed(7);
//! let outcome = regusc::eval::run(&program, &mut world, regusc::eval::Limits::default());
//! assert_eq!(outcome.reward, 1.0);
//! assert_eq!(outcome.terminated_by.as_str(), "goal");
//! println!("reward {} after {} steps", outcome.reward, outcome.steps);
//!
//! // A misspelt skill is a diagnostic with a code, a span and a hint, never a panic.
//! let bad = session.add_source("bad.regus", "turnleft();");
//! let compiled = session.compile(bad);
//! assert_eq!(compiled.diagnostics[0].code, "E0101");
//! assert_eq!(compiled.diagnostics[0].hint.as_deref(), Some("did you mean `turnLeft`?"));
//! ```
#![forbid(unsafe_code)]
// Diagnostics are large, and returned only on the error path: boxing them buys nothing.
#![allow(clippy::result_large_err)]

pub mod ast;
pub mod check;
pub mod cli;
pub mod diag;
pub mod domain;
pub mod domains;
pub mod eval;
pub mod fmt;
pub mod ir;
pub mod lsp;
pub mod report;
pub mod resolve;
pub mod session;
pub mod span;
pub mod syntax;
pub mod synth;
pub mod worldtext;

/// The domains at the crate root, as the embedding API names them (`regusc::karel::Karel`).
pub use domains::{karel, minigrid};
