//! `regusc check` and `regusc fmt`.

use super::{print_plain, CompileArgs, Ctx, Format};
use crate::diag::{self, Diagnostic};
use crate::session::Session;
use std::io::Read;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct CheckArgs {
    /// The programs to check.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub compile: CompileArgs,
    /// Accept sketch holes `??`.
    #[arg(long)]
    pub sketch: bool,
    #[arg(long, value_enum, default_value_t = Format::Human)]
    pub format: Format,
}

#[derive(clap::Args, Debug)]
pub struct FmtArgs {
    /// The files to format in place; `-` formats stdin to stdout.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Change nothing; exit 1 and name the files that are not formatted.
    #[arg(long)]
    pub check: bool,
}

pub(crate) fn new_session(c: &CompileArgs) -> Session {
    let mut s = Session::new();
    s.env = c.env.clone();
    s.loader.lib_dirs = c.lib.clone();
    s
}

pub fn check(ctx: &Ctx, a: CheckArgs) -> u8 {
    let mut all: Vec<serde_json::Value> = Vec::new();
    let (mut errors, mut warnings) = (0usize, 0usize);
    let mut human = String::new();
    for file in &a.files {
        let mut s = new_session(&a.compile);
        s.options.sketch = a.sketch;
        let diags: Vec<Diagnostic> = match s.add_path(file) {
            Ok(id) => s.compile(id).diagnostics,
            Err(d) => vec![d],
        };
        errors += diags.iter().filter(|d| d.is_error()).count();
        warnings += diags.iter().filter(|d| !d.is_error()).count();
        match a.format {
            Format::Human => human.push_str(&s.render(&diags, ctx.color)),
            Format::Json => all.extend(
                diags
                    .iter()
                    .map(|d| serde_json::to_value(diag::to_json(&s.map, d)).unwrap_or_default()),
            ),
        }
    }
    match a.format {
        Format::Human => {
            err!("{human}");
            if errors == 0 {
                errln!(
                    "checked {} file{}: no errors{}",
                    a.files.len(),
                    if a.files.len() == 1 { "" } else { "s" },
                    if warnings > 0 {
                        format!(", {warnings} warning(s)")
                    } else {
                        String::new()
                    }
                );
            } else {
                errln!("{errors} error(s), {warnings} warning(s)");
            }
        }
        Format::Json => {
            let v = serde_json::json!({
                "files": a.files.len(),
                "errors": errors,
                "warnings": warnings,
                "diagnostics": all,
            });
            outln!("{v}");
        }
    }
    u8::from(errors > 0)
}

pub fn fmt(ctx: &Ctx, a: FmtArgs) -> u8 {
    let mut failed = false;
    let mut unformatted = Vec::new();
    for file in &a.files {
        let stdin = file.as_os_str() == "-";
        let (name, bytes) = if stdin {
            let mut buf = Vec::new();
            if let Err(e) = std::io::stdin().read_to_end(&mut buf) {
                print_plain(
                    ctx,
                    &Diagnostic::error("E0501", format!("cannot read stdin: {e}")),
                );
                failed = true;
                continue;
            }
            ("<stdin>".to_string(), buf)
        } else {
            match std::fs::read(file) {
                Ok(b) => (file.display().to_string(), b),
                Err(e) => {
                    print_plain(
                        ctx,
                        &Diagnostic::error(
                            "E0501",
                            format!("cannot read `{}`: {e}", file.display()),
                        ),
                    );
                    failed = true;
                    continue;
                }
            }
        };
        let mut s = Session::new();
        let mut diags = Vec::new();
        let id = crate::resolve::add_file_bytes(&mut s.map, name.clone(), bytes, &mut diags);
        if diags.is_empty() {
            let (m, errs) = crate::syntax::parse(s.map.text(id), id);
            diags.extend(errs.into_iter().map(diag::IntoDiagnostic::into_diagnostic));
            if diags.is_empty() {
                let src = s.map.text(id);
                let out = crate::fmt::format_module(&m, src);
                if stdin {
                    out!("{out}");
                } else if out != src {
                    if a.check {
                        unformatted.push(name);
                    } else if let Err(e) = std::fs::write(file, out) {
                        print_plain(
                            ctx,
                            &Diagnostic::error("E0503", format!("cannot write `{name}`: {e}")),
                        );
                        failed = true;
                    }
                }
                continue;
            }
        }
        err!("{}", s.render(&diags, ctx.color));
        failed = true;
    }
    for f in &unformatted {
        outln!("would reformat {f}");
    }
    u8::from(failed || !unformatted.is_empty())
}
