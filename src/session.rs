//! One compilation: the source map, where libraries are found, the domain, and the options. This is
//! the embedding API's front door: add a file, compile it, run the program.

use crate::check::{self, CheckOptions};
use crate::diag::{self, ColorChoice, Diagnostic};
use crate::ir::Program;
use crate::resolve::{self, LoadedModule, Loader};
use crate::span::{FileId, SourceMap};
use std::path::{Path, PathBuf};

#[derive(Default)]
pub struct Session {
    pub map: SourceMap,
    pub loader: Loader,
    /// The domain named by `--env`, if any.
    pub env: Option<String>,
    pub options: CheckOptions,
    /// Diagnostics met while adding files (bad UTF-8), reported by the next `compile`.
    pending: Vec<Diagnostic>,
    dirs: Vec<(FileId, PathBuf)>,
}

/// The result of compiling one file.
pub struct Compiled {
    /// Present only when there is no error.
    pub program: Option<Program>,
    /// Errors and warnings, in file order.
    pub diagnostics: Vec<Diagnostic>,
    /// The modules read, the main one first.
    pub modules: Vec<LoadedModule>,
    /// What the names of the program refer to (for tools), also when there are errors.
    pub names: check::Names,
}

impl Session {
    pub fn new() -> Session {
        Session::default()
    }

    /// A session for programs of one domain (`karel`, ...).
    pub fn with_env(env: &str) -> Session {
        Session {
            env: Some(env.to_string()),
            ..Session::default()
        }
    }

    /// Add source text under a display name.
    pub fn add_source(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        self.map.add(name, text)
    }

    /// Add the text of the file at `path` without reading the file (an editor's unsaved buffer). As
    /// with [`Session::add_path`], the file's folder is searched for the modules it imports.
    pub fn add_source_at(&mut self, path: &Path, text: impl Into<String>) -> FileId {
        let id = self.map.add(path.display().to_string(), text);
        if let Some(dir) = path.parent() {
            self.dirs.push((id, dir.to_path_buf()));
        }
        id
    }

    /// Read a file (its folder is searched for the modules it imports). Invalid UTF-8 becomes a
    /// diagnostic of the next `compile`; an unreadable file is an error right away.
    pub fn add_path(&mut self, path: &Path) -> Result<FileId, Diagnostic> {
        let bytes = std::fs::read(path).map_err(|e| {
            Diagnostic::error("E0501", format!("cannot read `{}`: {e}", path.display()))
                .with_hint("check the path")
        })?;
        let id = resolve::add_file_bytes(
            &mut self.map,
            path.display().to_string(),
            bytes,
            &mut self.pending,
        );
        if let Some(dir) = path.parent() {
            self.dirs.push((id, dir.to_path_buf()));
        }
        Ok(id)
    }

    /// Parse, resolve and check `main` and everything it imports.
    pub fn compile(&mut self, main: FileId) -> Compiled {
        let dir = self
            .dirs
            .iter()
            .find(|(f, _)| *f == main)
            .map(|(_, d)| d.clone());
        let pre = std::mem::take(&mut self.pending);
        let (pre_main, pre_other): (Vec<_>, Vec<_>) = pre
            .into_iter()
            .partition(|d| d.span().map(|s| s.file) == Some(main));
        let mut loaded = self
            .loader
            .load(&mut self.map, main, dir.as_deref(), pre_main);
        loaded.diagnostics.extend(pre_other);
        let mut env_info = None;
        if let Some(env) = &self.env {
            match resolve::find_domain(env) {
                Some(d) => {
                    env_info = Some(d);
                    if !loaded
                        .modules
                        .iter()
                        .any(|m| m.domain.map(|x| x.name) == Some(d.name))
                    {
                        let file = self.map.add(format!("<stdlib>/{}.regus", d.name), d.module);
                        let (ast, errs) = crate::syntax::parse(d.module, file);
                        loaded
                            .diagnostics
                            .extend(errs.into_iter().map(diag::IntoDiagnostic::into_diagnostic));
                        loaded.modules.push(LoadedModule {
                            name: d.name.to_string(),
                            file,
                            ast,
                            domain: Some(d),
                            is_main: false,
                        });
                    }
                }
                None => loaded.diagnostics.push(unknown_env(env)),
            }
        }
        let checked = check::check(&loaded.modules, env_info, self.options);
        let program = checked.program;
        let mut diagnostics = loaded.diagnostics;
        diagnostics.extend(checked.diagnostics);
        diagnostics.sort_by_key(|d| d.span().map(|s| (s.file, s.start)));
        let program = if diag::has_errors(&diagnostics) {
            None
        } else {
            program
        };
        Compiled {
            program,
            diagnostics,
            modules: loaded.modules,
            names: checked.names,
        }
    }

    /// Render diagnostics for a terminal.
    pub fn render(&self, diags: &[Diagnostic], color: ColorChoice) -> String {
        diag::render(&self.map, diags, color)
    }
}

/// The diagnostic for an `--env` that names no domain.
pub fn unknown_env(env: &str) -> Diagnostic {
    let names: Vec<&str> = resolve::domains().iter().map(|d| d.name).collect();
    Diagnostic::error("E0502", format!("unknown environment `{env}`")).with_hint(
        match diag::did_you_mean(env, names.iter().copied()) {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("the environments are: {}", names.join(", ")),
        },
    )
}
