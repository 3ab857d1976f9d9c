//! Source text to syntax tree: the scanner, the pest grammar (`grammar/regus.pest`) and lowering.
//!
//! **Architecture invariant:** this module is the only one that knows pest. Parsing never fails: it
//! returns a (possibly partial) [`Module`] and every syntax error it found.

mod lower;
pub mod scan;

use crate::ast::Module;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::span::{FileId, Span};
use pest::Parser;
use scan::ScanError;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/regus.pest"]
struct RegusParser;

/// Everything that can be wrong with the text of a file.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SyntaxError {
    #[error("syntax error")]
    Parse {
        span: Span,
        expected: Vec<String>,
        found: Option<String>,
        hint: Option<String>,
    },
    #[error("file is not valid UTF-8")]
    NotUtf8 { span: Span },
    #[error("{0:?}")]
    Scan(ScanError),
    #[error("internal error while lowering: {what}")]
    Internal { span: Span, what: String },
    #[error("stray `;`")]
    StraySemicolon { span: Span },
    #[error("not allowed inside a block")]
    ItemInBlock { span: Span, what: &'static str },
}

impl IntoDiagnostic for SyntaxError {
    fn into_diagnostic(self) -> Diagnostic {
        match self {
            SyntaxError::Parse {
                span,
                expected,
                found,
                hint,
            } => {
                let exp = match expected.len() {
                    0 => String::new(),
                    1 => format!("expected {}", expected[0]),
                    _ => format!(
                        "expected {} or {}",
                        expected[..expected.len() - 1].join(", "),
                        expected[expected.len() - 1]
                    ),
                };
                let found_txt =
                    found.map_or_else(|| "end of file".to_string(), |f| format!("`{f}`"));
                let message = if exp.is_empty() {
                    format!("unexpected {found_txt}")
                } else {
                    format!("{exp}, found {found_txt}")
                };
                let label = if exp.is_empty() {
                    "unexpected here".to_string()
                } else {
                    exp
                };
                Diagnostic::error("E0001", message)
                    .with_label(span, label)
                    .maybe_hint(hint)
            }
            SyntaxError::NotUtf8 { span } => Diagnostic::error("E0003", "file is not valid UTF-8")
                .with_label(span, "this byte does not start a UTF-8 character")
                .with_hint("save the file as UTF-8"),
            SyntaxError::Scan(s) => scan_diagnostic(s),
            SyntaxError::Internal { span, what } => {
                Diagnostic::error("E0000", format!("internal error: {what}"))
                    .with_label(span, "while reading this")
                    .with_hint("this is a bug in regusc; please report it with this file")
            }
            SyntaxError::StraySemicolon { span } => Diagnostic::error("E0008", "stray `;`")
                .with_label(span, "this `;` ends no statement")
                .with_hint("remove it"),
            SyntaxError::ItemInBlock { span, what } => {
                Diagnostic::error("E0009", format!("a {what} cannot stand inside a block"))
                    .with_label(span, format!("{what} inside a block"))
                    .with_hint(format!("move the {what} to the top level of the file"))
            }
        }
    }
}

fn scan_diagnostic(s: ScanError) -> Diagnostic {
    match s {
        ScanError::TooLarge { len, span } => Diagnostic::error(
            "E0005",
            format!(
                "file is too large ({len} bytes; the limit is {} bytes)",
                scan::MAX_SOURCE_LEN
            ),
        )
        .with_label(span, "the limit ends here")
        .with_hint("ReGuS programs are small; split the file into modules"),
        ScanError::UnterminatedComment { span } => {
            Diagnostic::error("E0002", "unterminated block comment")
                .with_label(span, "this comment is never closed")
                .with_hint("close it with `*/`")
        }
        ScanError::UnexpectedChar { ch, span } => {
            let hint = match ch {
                '∧' | '&' => "write `and`".to_string(),
                '∨' | '|' => "write `or`".to_string(),
                '¬' | '!' => "write `not`".to_string(),
                '"' | '\'' => "ReGuS has no strings; arguments are object names".to_string(),
                c if c.is_ascii_digit() => "numbers are not part of ReGuS".to_string(),
                _ => {
                    "only ASCII names, `(){};,.:` and `@` annotations are allowed outside comments"
                        .to_string()
                }
            };
            Diagnostic::error("E0006", format!("unexpected character `{ch}`"))
                .with_label(span, "not part of the language")
                .with_hint(hint)
        }
        ScanError::Unclosed { open, span } => {
            let close = if open == '{' { '}' } else { ')' };
            Diagnostic::error("E0007", format!("unclosed `{open}`"))
                .with_label(span, "opened here and never closed")
                .with_hint(format!("add the missing `{close}`"))
        }
        ScanError::Unmatched { close, span } => {
            Diagnostic::error("E0007", format!("unmatched `{close}`"))
                .with_label(span, "nothing to close here")
                .with_hint("remove it, or add the opening bracket it belongs to")
        }
        ScanError::Mismatched {
            open,
            open_span,
            close,
            span,
        } => Diagnostic::error("E0007", format!("`{close}` does not close `{open}`"))
            .with_label(
                span,
                format!("expected `{}` here", if open == '{' { '}' } else { ')' }),
            )
            .with_secondary(open_span, "opened here"),
        ScanError::TooDeep { span } => Diagnostic::error(
            "E0004",
            format!(
                "nesting is too deep (the limit is {} levels)",
                scan::MAX_NESTING
            ),
        )
        .with_label(span, "the limit is passed here")
        .with_hint("move inner parts into procedures (`def`)"),
    }
}

/// Decode a file's bytes. Invalid UTF-8 yields the text with replacement characters and an error at the
/// first bad byte (its offset is the same in both).
pub fn decode(bytes: Vec<u8>, file: FileId) -> (String, Option<SyntaxError>) {
    match String::from_utf8(bytes) {
        Ok(s) => (s, None),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            (
                text,
                Some(SyntaxError::NotUtf8 {
                    span: Span::new(file, at, at + 1),
                }),
            )
        }
    }
}

/// Parse one file. Never fails: returns what could be read and every syntax error.
pub fn parse(text: &str, file: FileId) -> (Module, Vec<SyntaxError>) {
    let scanned = scan::scan(text, file);
    let mut module = Module {
        items: Vec::new(),
        comments: scanned.comments,
        span: Span::new(file, 0, text.len()),
    };
    if !scanned.errors.is_empty() {
        return (
            module,
            scanned.errors.into_iter().map(SyntaxError::Scan).collect(),
        );
    }
    pest::set_error_detail(true);
    let mut errors = Vec::new();
    let mut bad = Vec::new();
    match RegusParser::parse(Rule::file, text) {
        Ok(mut pairs) => {
            if let Some(file_pair) = pairs.next() {
                let mut lower = lower::Lower {
                    file,
                    offset: 0,
                    errors: &mut errors,
                    bad: &mut bad,
                };
                module.items = lower.file(file_pair);
            }
        }
        Err(e) => errors.push(from_pest(e, text, 0, file)),
    }
    for (start, slice, in_block) in bad {
        errors.push(explain_bad(&slice, start, in_block, text, file));
    }
    errors.sort_by_key(|e| match e {
        SyntaxError::Parse { span, .. }
        | SyntaxError::Internal { span, .. }
        | SyntaxError::StraySemicolon { span }
        | SyntaxError::ItemInBlock { span, .. } => span.start,
        _ => 0,
    });
    (module, errors)
}

/// Say what is wrong with a statement that the grammar's recovery rule swallowed.
fn explain_bad(slice: &str, start: usize, in_block: bool, text: &str, file: FileId) -> SyntaxError {
    let trimmed = slice.trim_end();
    if trimmed == ";" {
        return SyntaxError::StraySemicolon {
            span: Span::new(file, start, start + 1),
        };
    }
    if in_block && RegusParser::parse(Rule::only_item, trimmed).is_ok() {
        // It would parse at the top level: an item inside a block.
        let what = match trimmed
            .split(|c: char| !c.is_ascii_alphanumeric() && c != '_')
            .next()
        {
            Some("def") => "procedure definition",
            Some("import") => "import",
            _ => "declaration",
        };
        return SyntaxError::ItemInBlock {
            span: Span::new(file, start, start + trimmed.len()),
            what,
        };
    }
    if let Some(hint) = keyword_typo(trimmed) {
        let word_len = trimmed
            .find(|c: char| !c.is_ascii_alphanumeric() && c != '_')
            .unwrap_or(trimmed.len());
        let after = trimmed[word_len..].trim_start();
        if after.starts_with('(') || after.starts_with('{') {
            return SyntaxError::Parse {
                span: Span::new(file, start, start + word_len),
                expected: vec!["a statement".to_string()],
                found: Some(trimmed[..word_len].to_string()),
                hint: Some(hint),
            };
        }
    }
    let rule = if in_block {
        Rule::only_stmt
    } else {
        Rule::only_item
    };
    match RegusParser::parse(rule, trimmed) {
        Err(e) => {
            let mut err = from_pest(e, text, start, file);
            if let SyntaxError::Parse { hint, .. } = &mut err {
                if hint.is_none() {
                    *hint = keyword_typo(trimmed);
                }
            }
            err
        }
        // Parses alone but not where it stands (should not happen): say where it is.
        Ok(_) => SyntaxError::Parse {
            span: Span::new(file, start, start + trimmed.len()),
            expected: Vec::new(),
            found: trimmed.split_whitespace().next().map(str::to_string),
            hint: None,
        },
    }
}

/// Make a list of expected tokens readable: no name-internal `_`, statement and condition starters
/// folded into "a statement" and "a condition", rule names only where they add something.
fn tidy_expected(expected: &mut Vec<String>) {
    expected.retain(|x| x != "`_`");
    if expected.iter().any(|x| x == "a condition") {
        expected.retain(|x| {
            !["`(`", "`not`", "`true`", "`false`", "a call", "a name"].contains(&x.as_str())
        });
    }
    let starters = ["`if`", "`while`", "`skip`", "`return`"];
    if expected.iter().any(|x| starters.contains(&x.as_str())) {
        expected.retain(|x| {
            !starters.contains(&x.as_str())
                && !["`??`", "`@`", "a name", "a call", "an annotation"].contains(&x.as_str())
        });
        expected.push("a statement".to_string());
    }
    if expected.iter().any(|x| x == "`;`") {
        expected.retain(|x| x != "a statement");
    }
    let literal = expected.iter().any(|x| x.starts_with('`'));
    expected.retain(|x| {
        x.starts_with('`')
            || matches!(
                x.as_str(),
                "a name" | "a condition" | "a module name" | "a parameter" | "end of file"
            )
            || (x == "a statement")
            || (!literal && x == "a call")
    });
    let mut seen = Vec::new();
    expected.retain(|x| {
        let new = !seen.contains(x);
        seen.push(x.clone());
        new
    });
}

const KEYWORDS: [&str; 7] = ["while", "if", "else", "def", "import", "return", "skip"];

fn keyword_typo(slice: &str) -> Option<String> {
    let word: String = slice
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect();
    if word.is_empty() || KEYWORDS.contains(&word.as_str()) {
        return None;
    }
    let kw = did_you_mean(&word, KEYWORDS)?;
    Some(format!("did you mean `{kw}`?"))
}

/// What a rule stands for, in words; `None` for rules that should not appear in messages.
fn rule_name(rule: Rule) -> Option<&'static str> {
    use Rule::*;
    Some(match rule {
        ident => "a name",
        module_path => "a module name",
        cond | conj | unary | paren | bool_lit | not_op | kw_not => "a condition",
        call => "a call",
        stmt | while_stmt | if_stmt | skip_stmt | return_stmt | hole_stmt | call_stmt | single => {
            "a statement"
        }
        block => "`{`",
        params => "`(`",
        param => "a parameter",
        annotation | annot_kind => "an annotation",
        hole => "`??`",
        else_if | else_clause | kw_else => "`else`",
        kw_and => "`and`",
        kw_or => "`or`",
        EOI => "end of file",
        import | kw_import => "`import`",
        def | kw_def => "`def`",
        kw_while => "`while`",
        kw_if => "`if`",
        kw_return => "`return`",
        kw_skip => "`skip`",
        domain_decl | type_decl | object_decl | pred_decl | skill_decl | kw_domain | kw_type
        | kw_object | kw_pred | kw_skill => "a declaration",
        _ => return None,
    })
}

fn from_pest(e: pest::error::Error<Rule>, full: &str, offset: usize, file: FileId) -> SyntaxError {
    let (mut pos, positives) = match (&e.location, &e.variant) {
        (
            pest::error::InputLocation::Pos(p),
            pest::error::ErrorVariant::ParsingError { positives, .. },
        ) => (*p, positives.clone()),
        (
            pest::error::InputLocation::Span((s, _)),
            pest::error::ErrorVariant::ParsingError { positives, .. },
        ) => (*s, positives.clone()),
        (pest::error::InputLocation::Pos(p), _) | (pest::error::InputLocation::Span((p, _)), _) => {
            (*p, Vec::new())
        }
    };
    let mut expected: Vec<String> = Vec::new();
    fn push(expected: &mut Vec<String>, s: String) {
        if !expected.contains(&s) {
            expected.push(s);
        }
    }
    if let Some(attempts) = e.parse_attempts() {
        pos = pos.max(attempts.max_position);
        for t in attempts.expected_tokens() {
            let token = t.to_string();
            let is_range = token.chars().count() == 4 && token.contains("..");
            if token.trim().is_empty()
                || is_range
                || token == "BUILTIN_RULE"
                || token == "//"
                || token == "/*"
                || token == "\u{feff}"
            {
                continue;
            }
            push(&mut expected, format!("`{token}`"));
        }
        for stack in attempts.call_stacks() {
            if let Some(name) = rule_name(stack.deepest.get_rule().copied().unwrap_or(Rule::EOI)) {
                if stack.deepest.get_rule().is_some() {
                    push(&mut expected, name.to_string());
                }
            }
        }
    }
    if expected.is_empty() {
        for r in positives {
            if let Some(name) = rule_name(r) {
                push(&mut expected, name.to_string());
            }
        }
    }
    tidy_expected(&mut expected);
    expected.sort_by_key(|s| (!s.starts_with('`'), s.clone()));
    let abs = offset + pos;
    let rest = full.get(abs..).unwrap_or("").trim_start();
    let found: Option<String> = {
        let tok: String = if rest.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '_') {
            rest.chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        } else {
            rest.chars().take(1).collect()
        };
        if tok.is_empty() {
            None
        } else {
            Some(tok)
        }
    };
    let tok_start = full.len() - rest.len();
    let mut span = Span::new(
        file,
        tok_start,
        tok_start + found.as_ref().map_or(0, |f| f.len().min(rest.len())),
    );
    let mut found = found;
    let before = full.get(..tok_start).unwrap_or("").trim_end();
    // A missing `;` or `)` is best shown right after the token it should follow.
    if expected.iter().any(|x| x == "`;`" || x == "`)`") {
        span = Span::new(file, before.len(), before.len());
    }
    // `def while()`: the keyword just before is what is wrong.
    let mut hint = None;
    let wants_name = expected.iter().any(|x| x == "a name");
    let prev_word: &str = {
        let w = before.len()
            - before
                .chars()
                .rev()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .count();
        &before[w..]
    };
    let is_keyword =
        |w: &str| KEYWORDS.contains(&w) || ["not", "and", "or", "true", "false"].contains(&w);
    if wants_name {
        if found.as_deref().is_some_and(is_keyword) {
            hint = found
                .as_deref()
                .map(|f| format!("`{f}` is a keyword and cannot be used as a name"));
        } else if is_keyword(prev_word) && !prev_word.is_empty() {
            hint = Some(format!(
                "`{prev_word}` is a keyword and cannot be used as a name"
            ));
            span = Span::new(file, before.len() - prev_word.len(), before.len());
            found = Some(prev_word.to_string());
        }
    }
    SyntaxError::Parse {
        span,
        expected,
        found,
        hint,
    }
}

#[cfg(test)]
mod tests;
