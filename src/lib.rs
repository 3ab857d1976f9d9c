//! regusc: the ReGuS language toolchain.
#![forbid(unsafe_code)]

pub mod ast;
pub mod check;
pub mod cli;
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
