//! `regusc convert --from leaps|regus --to leaps|regus FILE`: LEAPS Karel DSL tokens to and from ReGuS.
//!
//! The output goes to stdout: ReGuS in the canonical layout of `regusc fmt`, LEAPS as one line of
//! single-spaced tokens `DEF run m( … m)`. Diagnostics are rendered against the input, exit 1. The same
//! language on both sides reformats: ReGuS as `fmt` does, LEAPS through the ReGuS tree (so the output is
//! wrapped in `DEF run m( … m)` and REPEAT is expanded, see `crate::domains::karel::leaps`).

use super::{print_plain, Ctx};
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::domains::karel::leaps as convert;
use crate::span::SourceMap;
use clap::ValueEnum;
use std::io::{Read, Write};
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Lang {
    /// The LEAPS Karel DSL token format (`DEF run m( … m)`).
    Leaps,
    /// ReGuS source.
    Regus,
}

#[derive(clap::Args, Debug)]
pub struct ConvertArgs {
    /// The language of the input.
    #[arg(long, value_enum)]
    pub from: Lang,
    /// The language to write.
    #[arg(long, value_enum)]
    pub to: Lang,
    /// The program to convert; `-` reads stdin.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
}

pub fn convert(ctx: &Ctx, a: ConvertArgs) -> u8 {
    let (name, bytes) = if a.file.as_os_str() == "-" {
        let mut buf = Vec::new();
        if let Err(e) = std::io::stdin().read_to_end(&mut buf) {
            print_plain(
                ctx,
                &Diagnostic::error("E0501", format!("cannot read stdin: {e}")),
            );
            return 1;
        }
        ("<stdin>".to_string(), buf)
    } else {
        match std::fs::read(&a.file) {
            Ok(b) => (a.file.display().to_string(), b),
            Err(e) => {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0501", format!("cannot read `{}`: {e}", a.file.display()))
                        .with_hint("check the path"),
                );
                return 1;
            }
        }
    };
    let mut map = SourceMap::new();
    let mut diags = Vec::new();
    let id = crate::resolve::add_file_bytes(&mut map, name, bytes, &mut diags);
    let text = map.text(id);
    let result: Result<String, Vec<Diagnostic>> = if !diags.is_empty() {
        Err(diags)
    } else {
        match a.from {
            Lang::Leaps => match convert::parse_leaps(text, id) {
                Err(e) => Err(vec![e.into_diagnostic()]),
                Ok(m) => match a.to {
                    Lang::Regus => Ok(crate::fmt::format_module(&m, "")),
                    Lang::Leaps => leaps(&m),
                },
            },
            Lang::Regus => {
                let (m, errs) = crate::syntax::parse(text, id);
                if !errs.is_empty() {
                    Err(errs
                        .into_iter()
                        .map(IntoDiagnostic::into_diagnostic)
                        .collect())
                } else {
                    match a.to {
                        Lang::Regus => Ok(crate::fmt::format_module(&m, text)),
                        Lang::Leaps => leaps(&m),
                    }
                }
            }
        }
    };
    // Written without `print!`, which panics on a closed pipe (`regusc convert … | head`).
    match result {
        Ok(out) => {
            let _ = std::io::stdout().lock().write_all(out.as_bytes());
            0
        }
        Err(diags) => {
            let text = crate::diag::render(&map, &diags, ctx.color);
            let _ = std::io::stderr().lock().write_all(text.as_bytes());
            1
        }
    }
}

fn leaps(m: &crate::ast::Module) -> Result<String, Vec<Diagnostic>> {
    convert::to_leaps(m).map(|s| s + "\n").map_err(|errs| {
        errs.into_iter()
            .map(IntoDiagnostic::into_diagnostic)
            .collect()
    })
}
