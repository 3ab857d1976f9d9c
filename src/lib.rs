//! regusc: the ReGuS language toolchain.
#![forbid(unsafe_code)]

pub mod ast;
pub mod diag;
pub mod domain;
pub mod karel;
pub mod span;
