//! regusc: the ReGuS language toolchain.
#![forbid(unsafe_code)]

pub mod ast;
pub mod diag;
pub mod domain;
pub mod span;
pub mod syntax;
pub mod check;
pub mod ir;
pub mod karel;
pub mod resolve;
pub mod eval;
pub mod session;
pub mod fmt;
