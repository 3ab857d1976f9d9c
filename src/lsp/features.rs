//! What the language server answers, computed from one compilation of a document: diagnostics,
//! hover, go to definition, document symbols, completion and formatting.
//!
//! Everything here reads the pipeline's data — the syntax tree with its byte spans, the checker's
//! [`Names`](crate::check::Names), [`Diagnostic`](crate::diag::Diagnostic)s — and converts byte
//! offsets to LSP positions only at the end, with [`LineIndex`].

use super::convert::{path_to_uri, LineIndex};
use crate::ast::{Block, Item, Module, Stmt, StmtKind};
use crate::check::{DefKind, Definition};
use crate::diag::{self, Severity};
use crate::session::{Compiled, Session};
use crate::span::{FileId, Span};
use lsp_types as lsp;
use lsp_types::Uri;
use std::path::{Path, PathBuf};

/// Where the server looks for what a document needs.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// The domain in scope for files that import none (like `regusc check --env`).
    pub env: Option<String>,
    /// Library folders (like `regusc check --lib`).
    pub lib_dirs: Vec<PathBuf>,
}

/// One compilation of a document's text.
pub struct Analysis {
    pub uri: Uri,
    pub session: Session,
    pub main: FileId,
    pub compiled: Compiled,
}

/// Compile a document's text as `regusc check` compiles the file: imports are searched in the
/// standard library, the library folders and the file's folder.
pub fn analyze(uri: &Uri, path: Option<&Path>, text: &str, opts: &Options) -> Analysis {
    let mut session = Session::new();
    session.env = opts.env.clone();
    session.loader.lib_dirs = opts.lib_dirs.clone();
    let main = match path {
        Some(p) => session.add_source_at(p, text),
        None => session.add_source(uri.as_str(), text),
    };
    let compiled = session.compile(main);
    Analysis {
        uri: uri.clone(),
        session,
        main,
        compiled,
    }
}

impl Analysis {
    fn text(&self) -> &str {
        self.session.map.text(self.main)
    }

    fn ast(&self) -> Option<&Module> {
        self.compiled
            .modules
            .iter()
            .find(|m| m.file == self.main)
            .map(|m| &m.ast)
    }

    /// The LSP location of a span. Spans in the standard library point into a copy of the embedded
    /// module written to the user's cache when `materialize` is set, and nowhere otherwise.
    fn location(&self, span: Span, materialize: bool) -> Option<lsp::Location> {
        if (span.file.0 as usize) >= self.session.map.len() {
            return None;
        }
        let file = self.session.map.get(span.file);
        let range = LineIndex::new(&file.text).range(span.range());
        if span.file == self.main {
            return Some(lsp::Location::new(self.uri.clone(), range));
        }
        let uri = match file.name.strip_prefix("<stdlib>/") {
            Some(rel) if materialize => path_to_uri(&stdlib_copy(rel, &file.text)?)?,
            Some(_) => return None,
            None => path_to_uri(Path::new(&file.name))?,
        };
        Some(lsp::Location::new(uri, range))
    }
}

/// Write an embedded standard-library module to `<cache>/regusc/<version>/stdlib/<rel>` (unless an
/// identical copy is there) so that an editor can open it. The cache is `$XDG_CACHE_HOME`, else
/// `~/.cache` (`%LOCALAPPDATA%` on Windows), else the temporary folder.
fn stdlib_copy(rel: &str, text: &str) -> Option<PathBuf> {
    if rel.split('/').any(|seg| seg.is_empty() || seg == "..") {
        return None;
    }
    let var = |name: &str| {
        std::env::var_os(name)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    let cache = var("XDG_CACHE_HOME")
        .or_else(|| var("LOCALAPPDATA"))
        .or_else(|| var("HOME").map(|h| h.join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    let path = cache
        .join("regusc")
        .join(env!("CARGO_PKG_VERSION"))
        .join("stdlib")
        .join(rel);
    if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
        std::fs::create_dir_all(path.parent()?).ok()?;
        std::fs::write(&path, text).ok()?;
    }
    Some(path)
}

/// The diagnostics of the compilation, with the codes and messages of `regusc check`. A problem in
/// another file (an imported module) is shown at the import that brings it in, or at the top.
pub fn diagnostics(a: &Analysis) -> Vec<lsp::Diagnostic> {
    let index = LineIndex::new(a.text());
    let imports: Vec<(String, Span)> = a
        .ast()
        .map(|m| {
            m.items
                .iter()
                .filter_map(|i| match i {
                    Item::Import(imp) => Some((imp.dotted(), imp.span)),
                    _ => None,
                })
                .collect()
        })
        .unwrap_or_default();
    a.compiled
        .diagnostics
        .iter()
        .map(|d| {
            let span = d.span();
            let range = match span {
                Some(s) if s.file == a.main => index.range(s.range()),
                Some(s) => {
                    let module = a.compiled.modules.iter().find(|m| m.file == s.file);
                    let import = module
                        .and_then(|m| imports.iter().find(|(name, _)| *name == m.name))
                        .map(|(_, sp)| sp.range());
                    index.range(import.unwrap_or(0..0))
                }
                None => index.range(0..0),
            };
            let mut related = Vec::new();
            let labels = d.primary.iter().chain(&d.secondary);
            for l in labels.filter(|l| !l.message.is_empty()) {
                if let Some(location) = a.location(l.span, false) {
                    related.push(lsp::DiagnosticRelatedInformation {
                        location,
                        message: l.message.clone(),
                    });
                }
            }
            lsp::Diagnostic {
                range,
                severity: Some(match d.severity {
                    Severity::Error => lsp::DiagnosticSeverity::ERROR,
                    Severity::Warning => lsp::DiagnosticSeverity::WARNING,
                }),
                code: Some(lsp::NumberOrString::String(d.code.to_string())),
                source: Some("regusc".to_string()),
                message: message(d),
                related_information: (!related.is_empty()).then_some(related),
                ..lsp::Diagnostic::default()
            }
        })
        .collect()
}

/// A diagnostic's message as an editor shows it: the message of `regusc check`, then its notes and
/// its hint, one a line.
pub fn message(d: &diag::Diagnostic) -> String {
    let mut m = d.message.clone();
    for n in &d.notes {
        m.push('\n');
        m.push_str(n);
    }
    if let Some(h) = &d.hint {
        m.push_str("\nhint: ");
        m.push_str(h);
    }
    m
}

/// The `//` comment lines right above a declaration (no blank line between), without their `//`.
fn doc_comment(a: &Analysis, def: &Definition) -> String {
    let Some(module) = a.compiled.modules.iter().find(|m| m.file == def.decl.file) else {
        return String::new();
    };
    let text = a.session.map.text(def.decl.file);
    let mut end = def.decl.start as usize;
    let mut lines = Vec::new();
    for c in module.ast.comments.iter().rev() {
        let c_end = c.span.end as usize;
        if c_end > end {
            continue;
        }
        let gap = text.get(c_end..end).unwrap_or("x");
        if !gap.trim().is_empty() || gap.matches('\n').count() > 1 {
            break;
        }
        let Some(body) = c.text.strip_prefix("//") else {
            break;
        };
        // Only a comment that starts its line documents what follows.
        let line_start = text[..c.span.start as usize]
            .rfind('\n')
            .map_or(0, |i| i + 1);
        if !text[line_start..c.span.start as usize].trim().is_empty() {
            break;
        }
        lines.push(
            body.strip_prefix(' ')
                .unwrap_or(body)
                .trim_end()
                .to_string(),
        );
        end = c.span.start as usize;
    }
    lines.reverse();
    lines.join("\n")
}

/// The innermost statement of the main module that is a call whose name covers `offset`.
fn call_at(items: &[Item], offset: usize) -> Option<&Stmt> {
    fn in_block(b: &Block, offset: usize) -> Option<&Stmt> {
        b.stmts.iter().find_map(|s| in_stmt(s, offset))
    }
    fn in_stmt(s: &Stmt, offset: usize) -> Option<&Stmt> {
        if !(s.span.start as usize..=s.span.end as usize).contains(&offset) {
            return None;
        }
        match &s.kind {
            StmtKind::Call(c) => {
                let r = c.name.span.start as usize..=c.name.span.end as usize;
                r.contains(&offset).then_some(s)
            }
            StmtKind::While { body, .. } => in_block(body, offset),
            StmtKind::If { arms, otherwise } => arms
                .iter()
                .find_map(|(_, b)| in_block(b, offset))
                .or_else(|| otherwise.as_ref().and_then(|b| in_block(b, offset))),
            _ => None,
        }
    }
    items.iter().find_map(|i| match i {
        Item::Stmt(s) => in_stmt(s, offset),
        Item::Def(d) => in_block(&d.body, offset),
        _ => None,
    })
}

fn covers(span: Span, offset: usize) -> bool {
    (span.start as usize..=span.end as usize).contains(&offset)
}

/// The signature of the name under the cursor, its documentation comment, and for a call written
/// with `@pre`/`@post` annotations (the output of `regusc synth`), those conditions.
pub fn hover(a: &Analysis, offset: usize) -> Option<lsp::Hover> {
    let index = LineIndex::new(a.text());
    if let Some(def) = a.compiled.names.at(a.main, offset) {
        let span = a
            .compiled
            .names
            .refs
            .iter()
            .map(|(s, _)| *s)
            .find(|s| s.file == a.main && covers(*s, offset))
            .unwrap_or(def.span);
        let mut value = format!("```regus\n{}\n```", def.signature());
        if let Some(stmt) = a.ast().and_then(|m| call_at(&m.items, offset)) {
            if !stmt.annotations.is_empty() {
                value.push_str("\n\n```regus\n");
                for ann in &stmt.annotations {
                    let cond = crate::fmt::format_cond(&ann.cond);
                    value.push_str(&format!("@{}({cond})\n", ann.kind.keyword()));
                }
                value.push_str("```");
            }
        }
        let doc = doc_comment(a, def);
        if !doc.is_empty() {
            value.push_str("\n\n");
            value.push_str(&doc);
        }
        return Some(lsp::Hover {
            contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                kind: lsp::MarkupKind::Markdown,
                value,
            }),
            range: (span.file == a.main).then(|| index.range(span.range())),
        });
    }
    let (name, span) = import_at(a, offset)?;
    let module = a.compiled.modules.iter().find(|m| m.name == name)?;
    let what = if module.domain.is_some() && module.file != a.main {
        "domain"
    } else {
        "module"
    };
    let file = a.session.map.name(module.file);
    Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: format!("{what} `{name}` — `{file}`"),
        }),
        range: Some(index.range(span.range())),
    })
}

/// The dotted name and span of the import path under the cursor.
fn import_at(a: &Analysis, offset: usize) -> Option<(String, Span)> {
    a.ast()?.items.iter().find_map(|i| match i {
        Item::Import(imp) if covers(imp.path_span(), offset) => {
            Some((imp.dotted(), imp.path_span()))
        }
        _ => None,
    })
}

/// Where the name under the cursor is defined: a procedure, skill, predicate, object, type or
/// parameter, or the file of an imported module.
pub fn definition(a: &Analysis, offset: usize) -> Option<lsp::Location> {
    if let Some(def) = a.compiled.names.at(a.main, offset) {
        return a.location(def.span, true);
    }
    let (name, _) = import_at(a, offset)?;
    let module = a.compiled.modules.iter().find(|m| m.name == name)?;
    a.location(Span::new(module.file, 0, 0), true)
}

/// The outline: imports, the domain's declarations and the procedures with their parameters.
#[allow(deprecated)] // `DocumentSymbol::deprecated` must be written, though it is deprecated.
pub fn symbols(a: &Analysis) -> Vec<lsp::DocumentSymbol> {
    let index = LineIndex::new(a.text());
    let symbol = |name: &str,
                  detail: Option<String>,
                  kind: lsp::SymbolKind,
                  span: Span,
                  sel: Span,
                  children: Option<Vec<lsp::DocumentSymbol>>| {
        lsp::DocumentSymbol {
            name: if name.is_empty() { "?" } else { name }.to_string(),
            detail,
            kind,
            tags: None,
            deprecated: None,
            range: index.range(span.range()),
            selection_range: index.range(sel.range()),
            children,
        }
    };
    let Some(ast) = a.ast() else {
        return Vec::new();
    };
    let sig = |kind: DefKind, name: &str, params: &[crate::ast::Param]| {
        Definition {
            kind,
            name: name.to_string(),
            span: Span::default(),
            decl: Span::default(),
            params: params
                .iter()
                .map(|p| {
                    let ty = p.ty.as_ref().map(|t| t.name.clone()).unwrap_or_default();
                    (p.name.name.clone(), ty)
                })
                .collect(),
            ty: None,
        }
        .signature()
    };
    let mut out = Vec::new();
    for item in &ast.items {
        match item {
            Item::Import(imp) => out.push(symbol(
                &imp.dotted(),
                Some("import".into()),
                lsp::SymbolKind::MODULE,
                imp.span,
                imp.path_span(),
                None,
            )),
            Item::Domain(name, span) => out.push(symbol(
                &name.name,
                Some("domain".into()),
                lsp::SymbolKind::NAMESPACE,
                *span,
                name.span,
                None,
            )),
            Item::Type {
                name,
                supertype,
                span,
            } => out.push(symbol(
                &name.name,
                Some(match supertype {
                    Some(sup) => format!("type {}: {}", name.name, sup.name),
                    None => "type".into(),
                }),
                lsp::SymbolKind::CLASS,
                *span,
                name.span,
                None,
            )),
            Item::Object { name, ty, span } => out.push(symbol(
                &name.name,
                Some(format!("object {}: {}", name.name, ty.name)),
                lsp::SymbolKind::CONSTANT,
                *span,
                name.span,
                None,
            )),
            Item::Pred(s) | Item::Skill(s) => {
                let kind = if matches!(item, Item::Pred(_)) {
                    DefKind::Predicate
                } else {
                    DefKind::Skill
                };
                out.push(symbol(
                    &s.name.name,
                    Some(sig(kind, &s.name.name, &s.params)),
                    lsp::SymbolKind::FUNCTION,
                    s.span,
                    s.name.span,
                    None,
                ))
            }
            Item::Def(d) => {
                let params = d
                    .params
                    .iter()
                    .map(|p| {
                        let detail = p.ty.as_ref().map(|t| t.name.clone());
                        symbol(
                            &p.name.name,
                            detail,
                            lsp::SymbolKind::VARIABLE,
                            p.span,
                            p.name.span,
                            None,
                        )
                    })
                    .collect();
                out.push(symbol(
                    &d.name.name,
                    Some(sig(DefKind::Procedure, &d.name.name, &d.params)),
                    lsp::SymbolKind::FUNCTION,
                    d.span,
                    d.name.span,
                    Some(params),
                ))
            }
            Item::Stmt(_) => {}
        }
    }
    out
}

const KEYWORDS: &[&str] = &[
    "while", "if", "else", "def", "import", "return", "skip", "not", "and", "or", "true", "false",
];

/// The domain's predicates, skills and objects, the procedures, the parameters of the procedure
/// around the cursor, and the keywords.
pub fn completion(a: &Analysis, offset: usize) -> Vec<lsp::CompletionItem> {
    let mut out: Vec<lsp::CompletionItem> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    let names = &a.compiled.names;
    let enclosing = a.ast().and_then(|m| {
        m.items.iter().find_map(|i| match i {
            Item::Def(d) if covers(d.body.span, offset) => Some(d.span),
            _ => None,
        })
    });
    for def in &names.defs {
        let kind = match def.kind {
            DefKind::Predicate | DefKind::Skill | DefKind::Procedure => {
                lsp::CompletionItemKind::FUNCTION
            }
            DefKind::Object => lsp::CompletionItemKind::CONSTANT,
            DefKind::Parameter => lsp::CompletionItemKind::VARIABLE,
            // Types are written only in parameter lists, where nothing is completed.
            DefKind::Type => continue,
        };
        if def.kind == DefKind::Parameter
            && !enclosing.is_some_and(|d| d.file == def.span.file && covers(d, offset))
        {
            continue;
        }
        if !seen.insert(def.name.clone()) {
            continue;
        }
        let doc = doc_comment(a, def);
        out.push(lsp::CompletionItem {
            label: def.name.clone(),
            kind: Some(kind),
            detail: Some(def.signature()),
            documentation: (!doc.is_empty()).then_some(lsp::Documentation::String(doc)),
            ..lsp::CompletionItem::default()
        });
    }
    for k in KEYWORDS {
        if seen.insert(k.to_string()) {
            out.push(lsp::CompletionItem {
                label: k.to_string(),
                kind: Some(lsp::CompletionItemKind::KEYWORD),
                ..lsp::CompletionItem::default()
            });
        }
    }
    out
}

/// The edits that make the document what `regusc fmt` writes: none if it is formatted, and `None`
/// if it has syntax errors (nothing is formatted then, as with `regusc fmt`).
pub fn formatting(text: &str) -> Option<Vec<lsp::TextEdit>> {
    let formatted = crate::fmt::format_source(text)?;
    if formatted == text {
        return Some(Vec::new());
    }
    let range = LineIndex::new(text).full_range();
    Some(vec![lsp::TextEdit::new(range, formatted)])
}
