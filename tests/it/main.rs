//! The one integration-test binary of regusc.
//!
//! Snapshots live in `tests/it/snapshots/`. With `CI=true`, insta writes none, so new or changed output
//! fails; regenerate locally with `INSTA_UPDATE=always cargo test` or `cargo insta review`, and read
//! every snapshot before committing it.

mod ant;
mod artifact;
mod checkpoint;
mod cli;
mod convert;
mod curriculum;
mod editors;
mod fixtures;
mod fuzz_regressions;
mod highway;
mod library;
mod limits;
mod lsp;
mod props;
mod report;
mod support;
mod synth;
