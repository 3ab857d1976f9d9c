//! Finding, reading and parsing the modules a program imports, in dependency order.
//!
//! A module path `a.b` names `a/b.regus` in the embedded standard library (the domain declaration
//! modules such as `karel`, and library modules such as `karel.moves`), then in each `--lib` folder in
//! order, then in the folder of the importing file. Missing modules and import cycles are diagnostics; the walk is iterative, so a long chain of
//! imports cannot overflow the stack.

use crate::ast::{Item, Module};
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::domain::DomainInfo;
use crate::span::{FileId, SourceMap, Span};
use crate::syntax;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// At most this many modules take part in one program.
pub const MAX_MODULES: usize = 1000;

/// The domains this build of regusc knows.
pub fn domains() -> &'static [&'static DomainInfo] {
    &crate::domains::ALL
}

/// The library modules of the standard library (besides the domains), by dotted name.
pub const STDLIB: &[(&str, &str)] = &[("karel.moves", include_str!("../stdlib/karel/moves.regus"))];

pub fn find_domain(name: &str) -> Option<&'static DomainInfo> {
    domains().iter().copied().find(|d| d.name == name)
}

#[derive(Clone, Debug, thiserror::Error)]
pub enum ResolveError {
    #[error("module `{name}` not found")]
    NotFound {
        name: String,
        span: Span,
        searched: Vec<String>,
        suggestion: Option<String>,
    },
    #[error("import cycle")]
    Cycle { span: Span, chain: Vec<String> },
    #[error("cannot read module")]
    Unreadable {
        name: String,
        span: Span,
        reason: String,
    },
    #[error("too many modules")]
    TooMany { span: Span },
}

impl IntoDiagnostic for ResolveError {
    fn into_diagnostic(self) -> Diagnostic {
        match self {
            ResolveError::NotFound {
                name,
                span,
                searched,
                suggestion,
            } => {
                let mut d = Diagnostic::error("E0105", format!("module `{name}` not found"))
                    .with_label(span, "no such module");
                if !searched.is_empty() {
                    d = d.with_note(format!("searched: {}", searched.join(", ")));
                }
                match suggestion {
                    Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                    None => d.with_hint("pass the folder that holds it with `--lib DIR`"),
                }
            }
            ResolveError::Cycle { span, chain } => {
                Diagnostic::error("E0106", "modules import each other in a cycle")
                    .with_label(span, "this import closes the cycle")
                    .with_note(format!("cycle: {}", chain.join(" -> ")))
                    .with_hint("move what both modules need into a third module")
            }
            ResolveError::Unreadable { name, span, reason } => {
                Diagnostic::error("E0501", format!("cannot read module `{name}`: {reason}"))
                    .with_label(span, "imported here")
            }
            ResolveError::TooMany { span } => Diagnostic::error(
                "E0116",
                format!("more than {MAX_MODULES} modules are imported"),
            )
            .with_label(span, "the limit is passed here"),
        }
    }
}

type Imports = Vec<(String, Span)>;

/// One loaded module.
#[derive(Clone, Debug)]
pub struct LoadedModule {
    /// The dotted name (the main file's is its file stem).
    pub name: String,
    pub file: FileId,
    pub ast: Module,
    /// The domain it declares (`domain karel;`), if any.
    pub domain: Option<&'static DomainInfo>,
    pub is_main: bool,
}

/// Where to look for library modules.
#[derive(Clone, Debug, Default)]
pub struct Loader {
    pub lib_dirs: Vec<PathBuf>,
}

/// The result of loading: every module (main first), and every diagnostic met on the way.
pub struct Loaded {
    pub modules: Vec<LoadedModule>,
    pub diagnostics: Vec<Diagnostic>,
}

fn parse_into(map: &SourceMap, file: FileId, diags: &mut Vec<Diagnostic>) -> Module {
    let (m, errs) = syntax::parse(map.text(file), file);
    diags.extend(errs.into_iter().map(IntoDiagnostic::into_diagnostic));
    m
}

fn imports(m: &Module) -> Vec<(String, Span)> {
    m.items
        .iter()
        .filter_map(|i| match i {
            Item::Import(imp) => Some((imp.dotted(), imp.path_span())),
            _ => None,
        })
        .collect()
}

/// Read a file's bytes into the source map; invalid UTF-8 becomes a diagnostic.
pub fn add_file_bytes(
    map: &mut SourceMap,
    name: String,
    bytes: Vec<u8>,
    diags: &mut Vec<Diagnostic>,
) -> FileId {
    let next = FileId(map.len() as u32);
    let (text, err) = syntax::decode(bytes, next);
    let id = map.add(name, text);
    if let Some(e) = err {
        diags.push(e.into_diagnostic());
    }
    id
}

impl Loader {
    /// Load `main` (already in `map`) and everything it imports, transitively.
    pub fn load(
        &self,
        map: &mut SourceMap,
        main: FileId,
        main_dir: Option<&Path>,
        pre_diags: Vec<Diagnostic>,
    ) -> Loaded {
        let mut diags = pre_diags;
        let main_bad_utf8 = diags.iter().any(|d| d.code == "E0003");
        let main_ast = if main_bad_utf8 {
            Module {
                items: Vec::new(),
                comments: Vec::new(),
                span: Span::new(main, 0, 0),
            }
        } else {
            parse_into(map, main, &mut diags)
        };
        let stem = Path::new(map.name(main))
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("main")
            .to_string();
        let mut modules = vec![LoadedModule {
            name: stem,
            domain: declared_domain(&main_ast),
            ast: main_ast,
            file: main,
            is_main: true,
        }];
        let mut by_name: HashMap<String, usize> = HashMap::new();
        // Iterative depth-first walk; `state[i]` is 1 while module i is on the path, 2 when done.
        let mut state: Vec<u8> = vec![1];
        // (module index, its imports, the next import to follow)
        let mut path: Vec<(usize, Imports, usize)> = vec![(0, imports(&modules[0].ast), 0)];
        while let Some(top) = path.last_mut() {
            let (cur, list, next) = (top.0, &top.1, top.2);
            if next >= list.len() {
                state[cur] = 2;
                path.pop();
                continue;
            }
            top.2 += 1;
            let (name, span) = list[next].clone();
            if let Some(&idx) = by_name.get(&name) {
                if state.get(idx) == Some(&1) {
                    let mut chain: Vec<String> = path
                        .iter()
                        .skip_while(|(m, _, _)| *m != idx)
                        .map(|(m, _, _)| modules[*m].name.clone())
                        .collect();
                    chain.push(name.clone());
                    diags.push(ResolveError::Cycle { span, chain }.into_diagnostic());
                }
                continue;
            }
            if modules.len() >= MAX_MODULES {
                diags.push(ResolveError::TooMany { span }.into_diagnostic());
                break;
            }
            // Every module's imports are searched in the main file's folder too: the program's
            // root, where a curriculum's `lib/` modules import each other as `lib.x`.
            let importer_dir = main_dir.map(Path::to_path_buf);
            match self.find(map, &name, span, importer_dir.as_deref(), &mut diags) {
                Some((file, domain_info)) => {
                    let ast = parse_into(map, file, &mut diags);
                    let idx = modules.len();
                    let declared = declared_domain(&ast).or(domain_info);
                    let imps = imports(&ast);
                    modules.push(LoadedModule {
                        name: name.clone(),
                        file,
                        ast,
                        domain: declared,
                        is_main: false,
                    });
                    state.push(1);
                    by_name.insert(name, idx);
                    path.push((idx, imps, 0));
                }
                None => {
                    // Remember the failure (as an index no module has) so that it is reported once.
                    by_name.insert(name, usize::MAX);
                }
            }
        }
        Loaded {
            modules,
            diagnostics: diags,
        }
    }

    fn find(
        &self,
        map: &mut SourceMap,
        name: &str,
        span: Span,
        importer_dir: Option<&Path>,
        diags: &mut Vec<Diagnostic>,
    ) -> Option<(FileId, Option<&'static DomainInfo>)> {
        if let Some(d) = find_domain(name) {
            let id = map.add(format!("<stdlib>/{}.regus", d.name), d.module);
            return Some((id, Some(d)));
        }
        if let Some((n, text)) = STDLIB.iter().find(|(n, _)| *n == name) {
            let id = map.add(format!("<stdlib>/{}.regus", n.replace('.', "/")), *text);
            return Some((id, None));
        }
        let rel: PathBuf = name.split('.').collect::<PathBuf>().with_extension("regus");
        let mut searched = Vec::new();
        // A module in a folder `lib/` that imports `lib.x` means its sibling: checked on its own
        // (`regusc check DIR/lib/roomGet.regus`), the folder above is the program's root.
        let first = name.split('.').next().unwrap_or_default();
        let package_root = importer_dir
            .filter(|d| d.file_name().is_some_and(|n| n == first))
            .and_then(Path::parent);
        let dirs = self
            .lib_dirs
            .iter()
            .map(PathBuf::as_path)
            .chain(importer_dir)
            .chain(package_root);
        for dir in dirs {
            let p = dir.join(&rel);
            searched.push(p.display().to_string());
            if p.is_file() {
                return match std::fs::read(&p) {
                    Ok(bytes) => Some((
                        add_file_bytes(map, p.display().to_string(), bytes, diags),
                        None,
                    )),
                    Err(e) => {
                        diags.push(
                            ResolveError::Unreadable {
                                name: name.to_string(),
                                span,
                                reason: e.to_string(),
                            }
                            .into_diagnostic(),
                        );
                        None
                    }
                };
            }
        }
        let known = domains()
            .iter()
            .map(|d| d.name)
            .chain(STDLIB.iter().map(|(n, _)| *n));
        let suggestion = did_you_mean(name, known).map(str::to_string);
        diags.push(
            ResolveError::NotFound {
                name: name.to_string(),
                span,
                searched,
                suggestion,
            }
            .into_diagnostic(),
        );
        None
    }
}

fn declared_domain(m: &Module) -> Option<&'static DomainInfo> {
    m.items.iter().find_map(|i| match i {
        Item::Domain(name, _) => find_domain(&name.name),
        _ => None,
    })
}
