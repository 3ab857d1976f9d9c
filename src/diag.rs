//! Diagnostics as data, and their rendering. The only module that knows codespan-reporting.
//!
//! Every phase has its own error type; each converts into a [`Diagnostic`]: a stable code, a message, a
//! primary label that says what is wrong at that spot, optional secondary labels, notes and a hint.

use crate::span::{FileId, SourceMap, Span};
use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::{Error as FilesError, Files};
use codespan_reporting::term;
use serde::Serialize;
use std::ops::Range;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

impl Label {
    pub fn new(span: Span, message: impl Into<String>) -> Label {
        Label {
            span,
            message: message.into(),
        }
    }
}

/// One problem found in a program or an input, with everything needed to show it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    pub severity: Severity,
    /// A stable code such as `E0101`; `docs/errors.md` has one entry per code.
    pub code: &'static str,
    pub message: String,
    /// Where the problem is. `None` only for problems that have no place in a source (a missing file).
    pub primary: Option<Label>,
    pub secondary: Vec<Label>,
    pub notes: Vec<String>,
    /// What to do about it ("did you mean `turnLeft`?").
    pub hint: Option<String>,
}

impl Diagnostic {
    pub fn error(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            primary: None,
            secondary: Vec::new(),
            notes: Vec::new(),
            hint: None,
        }
    }

    pub fn warning(code: &'static str, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, message)
        }
    }

    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.primary = Some(Label::new(span, message));
        self
    }

    pub fn with_secondary(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.secondary.push(Label::new(span, message));
        self
    }

    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Diagnostic {
        self.hint = Some(hint.into());
        self
    }

    pub fn maybe_hint(mut self, hint: Option<String>) -> Diagnostic {
        if hint.is_some() {
            self.hint = hint;
        }
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    pub fn span(&self) -> Option<Span> {
        self.primary.as_ref().map(|l| l.span)
    }
}

/// Anything a phase reports converts into diagnostics through this trait.
pub trait IntoDiagnostic {
    fn into_diagnostic(self) -> Diagnostic;
}

/// Whether any of them is an error (warnings do not stop a program from running).
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorChoice {
    #[default]
    Never,
    Always,
}

struct FilesAdapter<'a>(&'a SourceMap);

impl<'a> Files<'a> for FilesAdapter<'a> {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.check(id)?;
        Ok(self.0.name(id))
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, FilesError> {
        self.check(id)?;
        Ok(self.0.text(id))
    }

    fn line_index(&'a self, id: FileId, byte_index: usize) -> Result<usize, FilesError> {
        self.check(id)?;
        let starts = self.0.get(id).line_starts();
        Ok(match starts.binary_search(&byte_index) {
            Ok(l) => l,
            Err(l) => l.saturating_sub(1),
        })
    }

    fn line_range(&'a self, id: FileId, line_index: usize) -> Result<Range<usize>, FilesError> {
        self.check(id)?;
        let file = self.0.get(id);
        let starts = file.line_starts();
        let start = *starts.get(line_index).ok_or(FilesError::LineTooLarge {
            given: line_index,
            max: starts.len().saturating_sub(1),
        })?;
        let end = starts
            .get(line_index + 1)
            .copied()
            .unwrap_or(file.text.len());
        Ok(start..end)
    }
}

impl FilesAdapter<'_> {
    fn check(&self, id: FileId) -> Result<(), FilesError> {
        if (id.0 as usize) < self.0.len() {
            Ok(())
        } else {
            Err(FilesError::FileMissing)
        }
    }
}

/// Clamp a span to its file and to character boundaries, so that rendering never fails.
fn clamp(map: &SourceMap, span: Span) -> Range<usize> {
    if (span.file.0 as usize) >= map.len() {
        return 0..0;
    }
    let text = map.text(span.file);
    let mut start = (span.start as usize).min(text.len());
    let mut end = (span.end as usize).clamp(start, text.len());
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    while !text.is_char_boundary(end) {
        end += 1;
    }
    start..end
}

fn to_codespan(map: &SourceMap, d: &Diagnostic) -> cs::Diagnostic<FileId> {
    let severity = match d.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
    };
    let mut labels = Vec::new();
    if let Some(p) = &d.primary {
        labels.push(
            cs::Label::primary(p.span.file, clamp(map, p.span)).with_message(p.message.clone()),
        );
    }
    for s in &d.secondary {
        labels.push(
            cs::Label::secondary(s.span.file, clamp(map, s.span)).with_message(s.message.clone()),
        );
    }
    let mut notes = d.notes.clone();
    if let Some(h) = &d.hint {
        notes.push(format!("hint: {h}"));
    }
    cs::Diagnostic::new(severity)
        .with_code(d.code)
        .with_message(d.message.clone())
        .with_labels(labels)
        .with_notes(notes)
}

/// Render diagnostics the way a terminal shows them (with or without ANSI colours).
pub fn render(map: &SourceMap, diags: &[Diagnostic], color: ColorChoice) -> String {
    let config = term::Config::default();
    let files = FilesAdapter(map);
    let mut out = String::new();
    for d in diags {
        let cd = to_codespan(map, d);
        let rendered = match color {
            ColorChoice::Never => term::emit_into_string(&config, &files, &cd),
            ColorChoice::Always => {
                let mut buf = termcolor_buffer();
                match term::emit_to_write_style(&mut buf, &config, &files, &cd) {
                    Ok(()) => {
                        String::from_utf8(buf.into_inner()).map_err(|_| FilesError::FileMissing)
                    }
                    Err(e) => Err(e),
                }
            }
        };
        match rendered {
            Ok(s) => out.push_str(&s),
            Err(_) => out.push_str(&format!("error[{}]: {}\n", d.code, d.message)),
        }
    }
    out
}

fn termcolor_buffer() -> term::termcolor::Ansi<Vec<u8>> {
    term::termcolor::Ansi::new(Vec::new())
}

/// The JSON form of a diagnostic (`--format json`): positions are 1-based lines and columns.
#[derive(Clone, Debug, Serialize)]
pub struct JsonDiagnostic {
    pub severity: Severity,
    pub code: &'static str,
    pub message: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<JsonPos>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end: Option<JsonPos>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hint: Option<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct JsonPos {
    pub line: usize,
    pub column: usize,
    pub offset: usize,
}

pub fn to_json(map: &SourceMap, d: &Diagnostic) -> JsonDiagnostic {
    let pos = |span: Span, at_end: bool| {
        let r = clamp(map, span);
        let off = if at_end { r.end } else { r.start };
        let (line, column) = map.get(span.file).line_col(off);
        JsonPos {
            line,
            column,
            offset: off,
        }
    };
    let valid = d
        .primary
        .as_ref()
        .filter(|p| (p.span.file.0 as usize) < map.len());
    JsonDiagnostic {
        severity: d.severity,
        code: d.code,
        message: d.message.clone(),
        file: valid.map(|p| map.name(p.span.file).to_string()),
        start: valid.map(|p| pos(p.span, false)),
        end: valid.map(|p| pos(p.span, true)),
        label: d.primary.as_ref().map(|p| p.message.clone()),
        hint: d.hint.clone(),
        notes: d.notes.clone(),
    }
}

/// Case-insensitive edit distance (optimal string alignment), for "did you mean" hints.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().flat_map(char::to_lowercase).collect();
    let b: Vec<char> = b.chars().flat_map(char::to_lowercase).collect();
    let (n, m) = (a.len(), b.len());
    if n > 64 || m > 64 {
        return n.max(m);
    }
    let mut d = vec![vec![0usize; m + 1]; n + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=n {
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[n][m]
}

/// The closest candidate to `name`, if it is close enough to be a plausible typo. Underscores are
/// ignored, so `turn_left` finds `turnLeft`.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let squash = |s: &str| s.replace('_', "");
    let target = squash(name);
    let limit = (target.chars().count() / 3).clamp(1, 3);
    candidates
        .into_iter()
        .map(|c| (edit_distance(&target, &squash(c)), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, c)| (*d, *c))
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        let names = ["turnLeft", "turnRight", "move", "pickUp", "put"];
        assert_eq!(did_you_mean("turnleft", names), Some("turnLeft"));
        assert_eq!(did_you_mean("turn_left", names), Some("turnLeft"));
        assert_eq!(did_you_mean("mvoe", names), Some("move"));
        assert_eq!(did_you_mean("jump", names), None);
        assert_eq!(edit_distance("abc", "abc"), 0);
        assert_eq!(edit_distance("ab", "ba"), 1);
    }
}
