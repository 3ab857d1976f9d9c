//! The `regusc` command line: argument parsing (clap derive) and dispatch. Each command is a small
//! function over the library; output goes to stdout, diagnostics to stderr (or into the JSON object with
//! `--format json`).
//!
//! Exit codes: 0 success, 1 diagnostics (the program or an input is wrong), 2 usage errors.

/// Output that never panics: a closed pipe (`regusc eval ... | head`) is not an error of ours.
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout().lock(), $($t)*);
    }};
}
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($t)*);
    }};
}
macro_rules! err {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stderr().lock(), $($t)*);
    }};
}
macro_rules! errln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($t)*);
    }};
}

mod check;
mod convert;
#[doc(hidden)]
pub mod curriculum;
pub mod env;
mod lsp;
mod report;
mod run;
mod synth;
mod world;

/// The header `regusc synth` writes above a synthesized program (for the Python bindings too).
pub use run::Overrides;
pub use synth::{program_text, validate_companions, with_flags, SearchFlags};

use crate::diag::{ColorChoice, Diagnostic};
use clap::{Parser, Subcommand, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// regusc: parse, check, format, run and evaluate ReGuS programs.
#[derive(Parser, Debug)]
#[command(name = "regusc", version, about, long_about = None)]
pub struct Cli {
    /// When to colour diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto, global = true)]
    pub color: Color,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Color {
    Auto,
    Always,
    Never,
}

#[derive(
    Clone, Copy, Debug, PartialEq, Eq, ValueEnum, Default, serde::Serialize, serde::Deserialize,
)]
pub enum Format {
    #[default]
    Human,
    Json,
}

#[derive(Subcommand, Debug)]
// The commands' arguments are parsed once; boxing the large ones buys nothing.
#[allow(clippy::large_enum_variant)]
pub enum Command {
    /// Report every problem in the given programs (exit 1 on any error).
    Check(check::CheckArgs),
    /// Rewrite programs in the canonical layout (`-` reads stdin and writes stdout).
    Fmt(check::FmtArgs),
    /// Run a program in an environment and report its reward.
    Run(run::RunArgs),
    /// Evaluate a program on many seeds or worlds, in parallel.
    Eval(run::EvalArgs),
    /// Synthesize a program for a task from its rewards alone.
    Synth(synth::SynthArgs),
    /// Synthesize a curriculum of tasks in order, each solution a library skill for the next ones.
    Curriculum(curriculum::CurriculumArgs),
    /// Write a task's seeded initial state as a world file.
    World(world::WorldArgs),
    /// Convert a program between ReGuS and the LEAPS Karel DSL token format.
    Convert(convert::ConvertArgs),
    /// Serve the Language Server Protocol on stdin/stdout (for editors).
    Lsp(lsp::LspArgs),
}

/// Options every compiling command shares.
#[derive(clap::Args, Debug, Clone)]
pub struct CompileArgs {
    /// The domain whose declarations are in scope (`karel`, ...); a file may `import` it instead.
    #[arg(long)]
    pub env: Option<String>,
    /// A folder of library modules (searched in order, after the standard library).
    #[arg(long = "lib", value_name = "DIR")]
    pub lib: Vec<PathBuf>,
}

pub(crate) struct Ctx {
    pub color: ColorChoice,
}

/// Entry point of the binary.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let color = match cli.color {
        Color::Always => ColorChoice::Always,
        Color::Never => ColorChoice::Never,
        Color::Auto => {
            if std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none() {
                ColorChoice::Always
            } else {
                ColorChoice::Never
            }
        }
    };
    let ctx = Ctx { color };
    let code = match cli.command {
        Command::Check(a) => check::check(&ctx, a),
        Command::Fmt(a) => check::fmt(&ctx, a),
        Command::Run(a) => run::run(&ctx, a),
        Command::Eval(a) => run::eval(&ctx, a),
        Command::Synth(a) => synth::synth(&ctx, a),
        Command::Curriculum(a) => curriculum::curriculum(&ctx, a),
        Command::World(a) => world::world(&ctx, a),
        Command::Convert(a) => convert::convert(&ctx, a),
        Command::Lsp(a) => lsp::lsp(&ctx, a),
    };
    ExitCode::from(code)
}

/// Print a diagnostic that belongs to no source (bad flag values, unreadable files).
pub(crate) fn print_plain(ctx: &Ctx, d: &Diagnostic) {
    let map = crate::span::SourceMap::new();
    err!(
        "{}",
        crate::diag::render(&map, std::slice::from_ref(d), ctx.color)
    );
}
