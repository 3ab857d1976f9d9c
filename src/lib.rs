//! regusc: the ReGuS language toolchain.
#![forbid(unsafe_code)]
// Diagnostics are large, and returned only on the error path: boxing them buys nothing.
#![allow(clippy::result_large_err)]

pub mod ast;
pub mod check;
pub mod cli;
pub mod convert;
pub mod diag;
pub mod domain;
pub mod eval;
pub mod fmt;
pub mod ir;
pub mod karel;
pub mod resolve;
pub mod session;
pub mod span;
pub mod syntax;
