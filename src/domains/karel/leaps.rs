//! LEAPS interop: the Karel DSL token format of LEAPS, HPRL and their successors, to and from ReGuS.
//!
//! A LEAPS program is a string of whitespace-separated tokens:
//!
//! ```text
//! DEF run m( WHILE c( noMarkersPresent c) w( IF c( frontIsClear c) i( move i) turnLeft w) m)
//! ```
//!
//! [`parse_leaps`] reads one into a ReGuS [`Module`] whose items are top-level statements (its spans point
//! into the LEAPS text); [`to_leaps`] writes a ReGuS module as LEAPS tokens, single-spaced and wrapped in
//! `DEF run m( … m)`. The body without the `DEF run m( … m)` wrapper, as some corpora store programs, is
//! accepted too.
//!
//! # The mapping
//!
//! | LEAPS | ReGuS |
//! |---|---|
//! | `move` `turnLeft` `turnRight` | `move();` `turnLeft();` `turnRight();` |
//! | `pickMarker` `putMarker` | `pickUp(marker);` `put(marker);` |
//! | `frontIsClear` `leftIsClear` `rightIsClear` | `frontIsClear()` `leftIsClear()` `rightIsClear()` |
//! | `markersPresent` / `noMarkersPresent` | `present(marker)` / `not present(marker)` |
//! | `not c( X c)` | `not X` |
//! | `WHILE c( b c) w( s w)` | `while (b) { s }` |
//! | `IF c( b c) i( s i)` | `if (b) { s }` |
//! | `IFELSE c( b c) i( s i) ELSE e( t e)` | `if (b) { s } else { t }` |
//! | `REPEAT R=n r( s r)` | `s` written n times |
//!
//! # Design decisions
//!
//! * **REPEAT** has no ReGuS counterpart (ReGuS has no counted loop): `REPEAT R=n r( s r)` is expanded
//!   into n copies of `s`, and `R=0` into `skip;`. The expansion is bounded ([`MAX_STATEMENTS`]); nested
//!   REPEATs beyond it are an error, not an exhausted memory. LEAPS → ReGuS → LEAPS is therefore the
//!   identity only on programs without REPEAT (and writing `noMarkersPresent`, not the equivalent
//!   `not c( markersPresent c)`, which the export normalizes to `noMarkersPresent`).
//! * **`else if`**: an `ELSE e( … e)` block that holds exactly one `IF`/`IFELSE` is read as an `else if`
//!   arm, and an `else if` chain is written as nested `IFELSE`s, so both round trips are the identity.
//! * **Negation**: LEAPS allows one level (`not c( atom c)`); on import deeper nesting is accepted, as
//!   GandRL's parser does. On export `not present(marker)` becomes `noMarkersPresent`, `not X` becomes
//!   `not c( X c)`, `not not present(marker)` becomes `not c( noMarkersPresent c)`, and any other double
//!   negation is dropped (`not not X` is `X`).
//! * **Procedures** defined in the same file are inlined at each call (their parameters replaced by the
//!   arguments); recursion is reported. Imported libraries (other than `import karel;`) are not read:
//!   they are an error.
//! * **Empty blocks** (LEAPS blocks are never empty): `skip;` is dropped (it costs no fuel), an empty
//!   `else` makes an `IF`, an empty then-branch with a non-empty `else` becomes an `IF` on the negated
//!   condition, an `if` with nothing on either side is dropped (conditions cost nothing). An empty
//!   `while` body is an error: dropping it would change what the program does (it spins until fuel runs
//!   out), and so is a program with no statement at all.
//! * **Annotations and comments** are dropped on export: they do not change what a program does.
//!
//! # Error codes
//!
//! | code | meaning | example that triggers it |
//! |---|---|---|
//! | E0601 | unknown token (with a did-you-mean) | `DEF run m( turn_left m)` |
//! | E0602 | a closing bracket that does not match the open one, or closes nothing | `WHILE c( frontIsClear c) w( move i)` |
//! | E0603 | the program ends too early | `DEF run m( WHILE c( frontIsClear c) w( move` |
//! | E0604 | an empty block | `DEF run m( WHILE c( frontIsClear c) w( w) m)` |
//! | E0605 | a REPEAT count that is not `R=0` … `R=19` | `REPEAT R=20 r( move r)` |
//! | E0606 | tokens after the closing `m)` | `DEF run m( move m) turnLeft` |
//! | E0607 | a known token where it cannot stand | `DEF run m( WHILE c( move c) w( move w) m)` |
//! | E0608 | nesting deeper than [`MAX_DEPTH`] (blocks and `not`s on import, inlined calls on export) | `WHILE c( frontIsClear c) w(` repeated 100 times |
//! | E0609 | REPEAT expands into more than [`MAX_STATEMENTS`] statements, or inlining into more than [`MAX_TOKENS`] tokens | `REPEAT R=19 r(` nested 6 deep |
//! | E0610 | (export) a ReGuS construct LEAPS cannot express | `while (frontIsClear() and leftIsClear()) move();` |
//! | E0611 | (export) a skill or predicate with no LEAPS name | `pickUp(key);` |
//! | E0612 | (export) a recursive procedure | `def f() { f(); } f();` |
//! | E0613 | (export) an empty `while` body, or no statement at all | `while (frontIsClear()) {}` |

use crate::ast::*;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::span::{FileId, Span};
use std::collections::HashMap;

/// The deepest accepted nesting of blocks and negations in a LEAPS program (real ones nest 4 deep; the
/// bound keeps the ReGuS output within the ReGuS parser's nesting limit).
pub const MAX_DEPTH: usize = 32;
/// The most statements a LEAPS program may expand into (REPEAT copies its body).
pub const MAX_STATEMENTS: usize = 100_000;
/// The most tokens that inlining procedures may produce on export.
pub const MAX_TOKENS: usize = 1_000_000;
/// The largest REPEAT count of the LEAPS DSL (`R=0` … `R=19`).
pub const MAX_REPEAT: u32 = 19;

/// The 50 tokens of the LEAPS vocabulary.
const VOCAB: &[&str] = &[
    "DEF",
    "run",
    "m(",
    "m)",
    "move",
    "turnRight",
    "turnLeft",
    "pickMarker",
    "putMarker",
    "r(",
    "r)",
    "R=0",
    "R=1",
    "R=2",
    "R=3",
    "R=4",
    "R=5",
    "R=6",
    "R=7",
    "R=8",
    "R=9",
    "R=10",
    "R=11",
    "R=12",
    "R=13",
    "R=14",
    "R=15",
    "R=16",
    "R=17",
    "R=18",
    "R=19",
    "REPEAT",
    "c(",
    "c)",
    "i(",
    "i)",
    "e(",
    "e)",
    "IF",
    "IFELSE",
    "ELSE",
    "frontIsClear",
    "leftIsClear",
    "rightIsClear",
    "markersPresent",
    "noMarkersPresent",
    "not",
    "w(",
    "w)",
    "WHILE",
];

const CLOSERS: &[&str] = &["m)", "c)", "w)", "i)", "e)", "r)"];

/// LEAPS action ↔ ReGuS skill (with its argument, if any).
const ACTIONS: &[(&str, &str, Option<&str>)] = &[
    ("move", "move", None),
    ("turnLeft", "turnLeft", None),
    ("turnRight", "turnRight", None),
    ("pickMarker", "pickUp", Some("marker")),
    ("putMarker", "put", Some("marker")),
];

/// LEAPS perception ↔ ReGuS predicate (with its argument, if any).
const PERCEPTIONS: &[(&str, &str, Option<&str>)] = &[
    ("frontIsClear", "frontIsClear", None),
    ("leftIsClear", "leftIsClear", None),
    ("rightIsClear", "rightIsClear", None),
    ("markersPresent", "present", Some("marker")),
];

/// Everything that can go wrong between LEAPS and ReGuS. Spans point into the LEAPS text (parsing) or
/// into the ReGuS text (export).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LeapsError {
    #[error("unknown LEAPS token `{token}`")]
    UnknownToken {
        token: String,
        span: Span,
        suggestion: Option<&'static str>,
    },
    #[error("`{found}` does not close what is open")]
    MismatchedBracket {
        found: String,
        span: Span,
        /// The bracket that is open, with its span (none when nothing is open).
        open: Option<(&'static str, Span)>,
    },
    #[error("the program ends too early")]
    UnexpectedEnd {
        expected: String,
        span: Span,
        open: Option<(&'static str, Span)>,
    },
    #[error("empty block")]
    EmptyBlock { open: &'static str, span: Span },
    #[error("bad REPEAT count `{token}`")]
    RepeatCount { token: String, span: Span },
    #[error("tokens after the end of the program")]
    TrailingTokens { span: Span, end: Span },
    #[error("unexpected `{found}`")]
    UnexpectedToken {
        expected: String,
        found: String,
        span: Span,
    },
    #[error("nesting is too deep")]
    TooDeep { span: Span },
    #[error("the program expands into too many statements")]
    TooLarge { span: Span },
    #[error("LEAPS cannot express {what}")]
    Unsupported {
        what: &'static str,
        span: Span,
        hint: &'static str,
    },
    #[error("`{name}` has no LEAPS name")]
    NoLeapsName {
        name: String,
        span: Span,
        is_pred: bool,
    },
    #[error("recursive procedure `{name}`")]
    Recursion { name: String, span: Span },
    #[error("{}", if *.program { "the program has no statement to write in LEAPS" } else { "LEAPS cannot express an empty `while` body" })]
    EmptyBody { program: bool, span: Span },
}

impl LeapsError {
    /// The stable diagnostic code.
    pub fn code(&self) -> &'static str {
        match self {
            LeapsError::UnknownToken { .. } => "E0601",
            LeapsError::MismatchedBracket { .. } => "E0602",
            LeapsError::UnexpectedEnd { .. } => "E0603",
            LeapsError::EmptyBlock { .. } => "E0604",
            LeapsError::RepeatCount { .. } => "E0605",
            LeapsError::TrailingTokens { .. } => "E0606",
            LeapsError::UnexpectedToken { .. } => "E0607",
            LeapsError::TooDeep { .. } => "E0608",
            LeapsError::TooLarge { .. } => "E0609",
            LeapsError::Unsupported { .. } => "E0610",
            LeapsError::NoLeapsName { .. } => "E0611",
            LeapsError::Recursion { .. } => "E0612",
            LeapsError::EmptyBody { .. } => "E0613",
        }
    }

    /// Where the problem is.
    pub fn span(&self) -> Span {
        match self {
            LeapsError::UnknownToken { span, .. }
            | LeapsError::MismatchedBracket { span, .. }
            | LeapsError::UnexpectedEnd { span, .. }
            | LeapsError::EmptyBlock { span, .. }
            | LeapsError::RepeatCount { span, .. }
            | LeapsError::TrailingTokens { span, .. }
            | LeapsError::UnexpectedToken { span, .. }
            | LeapsError::TooDeep { span }
            | LeapsError::TooLarge { span }
            | LeapsError::Unsupported { span, .. }
            | LeapsError::NoLeapsName { span, .. }
            | LeapsError::Recursion { span, .. }
            | LeapsError::EmptyBody { span, .. } => *span,
        }
    }
}

fn closer_of(open: &str) -> &'static str {
    match open {
        "m(" => "m)",
        "c(" => "c)",
        "w(" => "w)",
        "i(" => "i)",
        "e(" => "e)",
        _ => "r)",
    }
}

impl IntoDiagnostic for LeapsError {
    fn into_diagnostic(self) -> Diagnostic {
        let code = self.code();
        let message = self.to_string();
        match self {
            LeapsError::UnknownToken {
                token,
                span,
                suggestion,
            } => {
                let glued = token.len() > 2 && (token.contains('(') || token.contains(')'));
                let hint = if glued {
                    "LEAPS tokens are separated by spaces: write `c( frontIsClear c)`, not `c(frontIsClear`"
                        .to_string()
                } else if let Some(s) = suggestion {
                    format!("did you mean `{s}`?")
                } else if token.contains('(') || token.contains(')') {
                    "LEAPS tokens are separated by spaces: write `c( frontIsClear c)`, not `c(frontIsClear)`"
                        .to_string()
                } else if token.starts_with('<') {
                    "remove model padding tokens such as `<pad>` before converting".to_string()
                } else {
                    "the tokens are: actions move turnLeft turnRight pickMarker putMarker; perceptions \
                     frontIsClear leftIsClear rightIsClear markersPresent noMarkersPresent; WHILE IF \
                     IFELSE ELSE REPEAT R=0..R=19 not DEF run and the brackets m( c( w( i( e( r( with their \
                     closers"
                        .to_string()
                };
                Diagnostic::error(code, message)
                    .with_label(span, "not a token of the LEAPS Karel DSL")
                    .with_hint(hint)
            }
            LeapsError::MismatchedBracket { found, span, open } => match open {
                Some((o, ospan)) => {
                    Diagnostic::error(code, format!("`{found}` does not close `{o}`"))
                        .with_label(span, format!("expected `{}` here", closer_of(o)))
                        .with_secondary(ospan, format!("this `{o}` is still open"))
                        .with_hint(format!(
                            "close the `{o}` with `{}` before `{found}`",
                            closer_of(o)
                        ))
                }
                None => Diagnostic::error(code, format!("unmatched `{found}`"))
                    .with_label(span, "nothing is open here")
                    .with_hint("remove it, or add the opening bracket it belongs to"),
            },
            LeapsError::UnexpectedEnd {
                expected,
                span,
                open,
            } => {
                let mut d = Diagnostic::error(code, message)
                    .with_label(span, format!("expected {expected}"));
                if let Some((o, ospan)) = open {
                    d = d
                        .with_secondary(ospan, format!("this `{o}` is never closed"))
                        .with_hint(format!(
                            "complete the program and close it with `{}`",
                            closer_of(o)
                        ));
                } else {
                    d = d.with_hint(format!("add {expected}"));
                }
                d
            }
            LeapsError::EmptyBlock { open, span } => Diagnostic::error(code, message)
                .with_label(
                    span,
                    format!("this `{open} {}` holds no statement", closer_of(open)),
                )
                .with_hint(
                    "LEAPS blocks are never empty: put a statement in it, or remove the construct",
                ),
            LeapsError::RepeatCount { token, span } => Diagnostic::error(code, message)
                .with_label(
                    span,
                    if token.starts_with("R=") {
                        "out of range".to_string()
                    } else {
                        "expected a count `R=n` here".to_string()
                    },
                )
                .with_hint(format!("REPEAT counts are `R=0` to `R={MAX_REPEAT}`")),
            LeapsError::TrailingTokens { span, end } => Diagnostic::error(code, message)
                .with_label(span, "after the program's end")
                .with_secondary(end, "the program ends here")
                .with_hint("a LEAPS program is one `DEF run m( … m)`; remove the rest"),
            LeapsError::UnexpectedToken {
                expected,
                found,
                span,
            } => Diagnostic::error(code, format!("expected {expected}, found `{found}`"))
                .with_label(span, format!("expected {expected}"))
                .with_hint(if found == "DEF" || found == "run" {
                    "LEAPS programs have a single `DEF run m( … m)`, at the start".to_string()
                } else {
                    format!("write {expected} here")
                }),
            LeapsError::TooDeep { span } => Diagnostic::error(code, message)
                .with_label(span, format!("more than {MAX_DEPTH} levels deep here"))
                .with_hint("LEAPS programs are small; flatten the nesting"),
            LeapsError::TooLarge { span } => Diagnostic::error(code, message)
                .with_label(span, "the expansion passes the limit here")
                .with_hint(
                    "REPEAT (on import) and procedures (on export) are copied out: \
                     use smaller counts, or fewer nested calls",
                ),
            LeapsError::Unsupported { what, span, hint } => Diagnostic::error(code, message)
                .with_label(span, format!("{what} here"))
                .with_hint(hint),
            LeapsError::NoLeapsName {
                name,
                span,
                is_pred,
            } => {
                let (kind, names): (&str, Vec<&str>) = if is_pred {
                    (
                        "predicate",
                        vec![
                            "frontIsClear()",
                            "leftIsClear()",
                            "rightIsClear()",
                            "present(marker)",
                        ],
                    )
                } else {
                    (
                        "skill",
                        vec![
                            "move()",
                            "turnLeft()",
                            "turnRight()",
                            "pickUp(marker)",
                            "put(marker)",
                        ],
                    )
                };
                let base = name.split('(').next().unwrap_or(&name).to_string();
                let close = did_you_mean(
                    &base,
                    names.iter().map(|n| n.split('(').next().unwrap_or(n)),
                );
                let hint = match close {
                    Some(c) if c != base => format!("did you mean `{c}`?"),
                    _ => format!("the {kind}s LEAPS can express are: {}", names.join(", ")),
                };
                Diagnostic::error(code, message)
                    .with_label(span, format!("this {kind} has no LEAPS token"))
                    .with_hint(hint)
            }
            LeapsError::Recursion { name, span } => Diagnostic::error(code, message)
                .with_label(span, format!("`{name}` calls itself here"))
                .with_hint("procedures are inlined into the LEAPS program, so they cannot recurse"),
            LeapsError::EmptyBody { program, span } => Diagnostic::error(code, message)
                .with_label(
                    span,
                    if program {
                        "nothing runs in this program"
                    } else {
                        "this loop's body does nothing"
                    },
                )
                .with_hint(if program {
                    "a LEAPS program needs at least one action or loop (`skip;` is dropped)"
                } else {
                    "LEAPS blocks are never empty: give the loop a statement (`skip;` is dropped)"
                }),
        }
    }
}

// ---------------------------------------------------------------------------------------------------
// LEAPS → ReGuS

struct Token<'a> {
    text: &'a str,
    span: Span,
}

fn tokenize(text: &str, file: FileId) -> Vec<Token<'_>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, ch) in text.char_indices() {
        if ch.is_whitespace() {
            if let Some(s) = start.take() {
                out.push(Token {
                    text: &text[s..i],
                    span: Span::new(file, s, i),
                });
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(s) = start {
        out.push(Token {
            text: &text[s..],
            span: Span::new(file, s, text.len()),
        });
    }
    out
}

struct Parser<'a> {
    toks: Vec<Token<'a>>,
    pos: usize,
    file: FileId,
    end: usize,
    depth: usize,
    statements: usize,
    /// The innermost open bracket.
    open: Vec<(&'static str, Span)>,
}

type R<T> = Result<T, LeapsError>;

fn ident(name: &str, span: Span) -> Ident {
    Ident::new(name, span)
}

fn call(name: &str, arg: Option<&str>, span: Span) -> Call {
    Call {
        name: ident(name, span),
        args: arg.map(|a| ident(a, span)).into_iter().collect(),
        span,
    }
}

/// The number of statements in a list, nested ones included.
fn count(stmts: &[Stmt]) -> usize {
    stmts
        .iter()
        .map(|s| {
            1 + match &s.kind {
                StmtKind::While { body, .. } => count(&body.stmts),
                StmtKind::If { arms, otherwise } => {
                    arms.iter().map(|(_, b)| count(&b.stmts)).sum::<usize>()
                        + otherwise.as_ref().map_or(0, |b| count(&b.stmts))
                }
                _ => 0,
            }
        })
        .sum()
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Option<&Token<'a>> {
        self.toks.get(self.pos)
    }

    fn end_span(&self) -> Span {
        Span::new(self.file, self.end, self.end)
    }

    fn known(&self, t: &Token<'_>) -> R<()> {
        if VOCAB.contains(&t.text) {
            return Ok(());
        }
        if let Some(n) = t.text.strip_prefix("R=") {
            if n.parse::<i64>().is_ok() {
                return Err(LeapsError::RepeatCount {
                    token: t.text.to_string(),
                    span: t.span,
                });
            }
        }
        Err(LeapsError::UnknownToken {
            token: t.text.to_string(),
            span: t.span,
            suggestion: did_you_mean(t.text, VOCAB.iter().copied()),
        })
    }

    /// The next token, known to the vocabulary; `expected` says what the end of input interrupts.
    fn next(&mut self, expected: &str) -> R<(&'a str, Span)> {
        let Some(t) = self.toks.get(self.pos) else {
            return Err(LeapsError::UnexpectedEnd {
                expected: expected.to_string(),
                span: self.end_span(),
                open: self.open.last().copied(),
            });
        };
        self.known(t)?;
        self.pos += 1;
        Ok((t.text, t.span))
    }

    fn expect(&mut self, want: &'static str) -> R<Span> {
        let (t, span) = self.next(&format!("`{want}`"))?;
        if t == want {
            return Ok(span);
        }
        if CLOSERS.contains(&t) && CLOSERS.contains(&want) {
            return Err(LeapsError::MismatchedBracket {
                found: t.to_string(),
                span,
                open: self.open.last().copied(),
            });
        }
        Err(LeapsError::UnexpectedToken {
            expected: format!("`{want}`"),
            found: t.to_string(),
            span,
        })
    }

    fn enter(&mut self, span: Span) -> R<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(LeapsError::TooDeep { span });
        }
        Ok(())
    }

    /// `open` has just been read: statements up to its closer.
    fn block(&mut self, open: &'static str, open_span: Span) -> R<Block> {
        self.enter(open_span)?;
        self.open.push((open, open_span));
        let close = closer_of(open);
        let mut stmts = Vec::new();
        let close_span = loop {
            let Some(t) = self.peek() else {
                return Err(LeapsError::UnexpectedEnd {
                    expected: format!("a statement or `{close}`"),
                    span: self.end_span(),
                    open: Some((open, open_span)),
                });
            };
            if t.text == close {
                let s = t.span;
                self.pos += 1;
                break s;
            }
            if CLOSERS.contains(&t.text) {
                return Err(LeapsError::MismatchedBracket {
                    found: t.text.to_string(),
                    span: t.span,
                    open: Some((open, open_span)),
                });
            }
            self.stmt(&mut stmts)?;
        };
        self.open.pop();
        self.depth -= 1;
        let span = open_span.to(close_span);
        if stmts.is_empty() {
            return Err(LeapsError::EmptyBlock { open, span });
        }
        Ok(Block {
            stmts,
            span,
            braced: true,
        })
    }

    fn cond(&mut self) -> R<Cond> {
        let (t, span) = self.next("a condition")?;
        if let Some((_, name, arg)) = PERCEPTIONS.iter().find(|(l, _, _)| *l == t) {
            return Ok(Cond {
                kind: CondKind::Pred(call(name, *arg, span)),
                span,
            });
        }
        match t {
            "noMarkersPresent" => Ok(Cond {
                kind: CondKind::Not(Box::new(Cond {
                    kind: CondKind::Pred(call("present", Some("marker"), span)),
                    span,
                })),
                span,
            }),
            "not" => {
                let open = self.expect("c(")?;
                self.enter(open)?;
                self.open.push(("c(", open));
                let inner = self.cond()?;
                let close = self.expect("c)")?;
                self.open.pop();
                self.depth -= 1;
                Ok(Cond {
                    kind: CondKind::Not(Box::new(inner)),
                    span: span.to(close),
                })
            }
            _ => Err(self.misplaced("a condition", t, span)),
        }
    }

    fn misplaced(&self, expected: &str, t: &str, span: Span) -> LeapsError {
        if CLOSERS.contains(&t) {
            LeapsError::MismatchedBracket {
                found: t.to_string(),
                span,
                open: self.open.last().copied(),
            }
        } else {
            LeapsError::UnexpectedToken {
                expected: expected.to_string(),
                found: t.to_string(),
                span,
            }
        }
    }

    /// `c( cond c)`
    fn paren_cond(&mut self) -> R<Cond> {
        let open = self.expect("c(")?;
        self.open.push(("c(", open));
        let c = self.cond()?;
        self.expect("c)")?;
        self.open.pop();
        Ok(c)
    }

    fn stmt(&mut self, out: &mut Vec<Stmt>) -> R<()> {
        let (t, span) = self.next("a statement")?;
        if let Some((_, name, arg)) = ACTIONS.iter().find(|(l, _, _)| *l == t) {
            out.push(Stmt {
                annotations: Vec::new(),
                kind: StmtKind::Call(call(name, *arg, span)),
                span,
            });
            return Ok(());
        }
        let kind = match t {
            "WHILE" => {
                let cond = self.paren_cond()?;
                let open = self.expect("w(")?;
                let body = self.block("w(", open)?;
                StmtKind::While { cond, body }
            }
            "IF" => {
                let cond = self.paren_cond()?;
                let open = self.expect("i(")?;
                let body = self.block("i(", open)?;
                StmtKind::If {
                    arms: vec![(cond, body)],
                    otherwise: None,
                }
            }
            "IFELSE" => {
                let cond = self.paren_cond()?;
                let open = self.expect("i(")?;
                let then = self.block("i(", open)?;
                self.expect("ELSE")?;
                let open = self.expect("e(")?;
                let other = self.block("e(", open)?;
                let mut arms = vec![(cond, then)];
                // An else block that is one `if` is an `else if` arm.
                let otherwise = match &other.stmts[..] {
                    [Stmt {
                        kind:
                            StmtKind::If {
                                arms: inner,
                                otherwise,
                            },
                        ..
                    }] => {
                        arms.extend(inner.iter().cloned());
                        otherwise.clone()
                    }
                    _ => Some(other),
                };
                StmtKind::If { arms, otherwise }
            }
            "REPEAT" => {
                let (ct, cspan) = self.next("a count `R=n`")?;
                let n = match ct.strip_prefix("R=").and_then(|n| n.parse::<u32>().ok()) {
                    Some(n) if n <= MAX_REPEAT => n as usize,
                    _ => {
                        return Err(LeapsError::RepeatCount {
                            token: ct.to_string(),
                            span: cspan,
                        })
                    }
                };
                let open = self.expect("r(")?;
                let body = self.block("r(", open)?;
                let whole = span.to(body.span);
                if n == 0 {
                    out.push(Stmt {
                        annotations: Vec::new(),
                        kind: StmtKind::Skip,
                        span: whole,
                    });
                } else {
                    let size = count(&body.stmts);
                    self.add(size.saturating_mul(n - 1), whole)?;
                    for _ in 0..n {
                        out.extend(body.stmts.iter().cloned());
                    }
                }
                return Ok(());
            }
            _ => return Err(self.misplaced("a statement", t, span)),
        };
        let end = self
            .toks
            .get(self.pos.saturating_sub(1))
            .map_or(span, |t| t.span);
        out.push(Stmt {
            annotations: Vec::new(),
            kind,
            span: span.to(end),
        });
        Ok(())
    }

    /// Count the statements a REPEAT adds beyond its body (the input's own are bounded by its size).
    fn add(&mut self, n: usize, span: Span) -> R<()> {
        self.statements = self.statements.saturating_add(n);
        if self.statements > MAX_STATEMENTS {
            return Err(LeapsError::TooLarge { span });
        }
        Ok(())
    }
}

/// Read a LEAPS program (with or without its `DEF run m( … m)` wrapper) into a ReGuS module whose items
/// are the program's top-level statements. Stops at the first error.
pub fn parse_leaps(text: &str, file: FileId) -> Result<Module, LeapsError> {
    let mut p = Parser {
        toks: tokenize(text, file),
        pos: 0,
        file,
        end: text.len(),
        depth: 0,
        statements: 0,
        open: Vec::new(),
    };
    let stmts = if p.peek().is_some_and(|t| t.text == "DEF") {
        p.pos += 1;
        p.expect("run")?;
        let open = p.expect("m(")?;
        let body = p.block("m(", open)?;
        if let (Some(first), Some(last)) = (p.toks.get(p.pos), p.toks.last()) {
            let end = p.toks[p.pos - 1].span;
            return Err(LeapsError::TrailingTokens {
                span: first.span.to(last.span),
                end,
            });
        }
        body.stmts
    } else {
        let mut stmts = Vec::new();
        while let Some(t) = p.peek() {
            if CLOSERS.contains(&t.text) {
                return Err(LeapsError::MismatchedBracket {
                    found: t.text.to_string(),
                    span: t.span,
                    open: None,
                });
            }
            p.stmt(&mut stmts)?;
        }
        if stmts.is_empty() {
            return Err(LeapsError::UnexpectedEnd {
                expected: "a statement".to_string(),
                span: p.end_span(),
                open: None,
            });
        }
        stmts
    };
    Ok(Module {
        items: stmts.into_iter().map(Item::Stmt).collect(),
        comments: Vec::new(),
        span: Span::new(file, 0, text.len()),
    })
}

/// LEAPS text to canonical ReGuS text (what `regusc fmt` prints).
pub fn leaps_to_regus(text: &str, file: FileId) -> Result<String, LeapsError> {
    let m = parse_leaps(text, file)?;
    Ok(crate::fmt::format_module(&m, ""))
}

// ---------------------------------------------------------------------------------------------------
// ReGuS → LEAPS

struct Exporter<'a> {
    defs: HashMap<&'a str, &'a Def>,
    /// Procedures being inlined, innermost last, with their parameter → argument maps.
    frames: Vec<(&'a str, HashMap<String, String>)>,
    errors: Vec<LeapsError>,
    /// The nesting of the block being written (top-level statements: 0).
    depth: usize,
    /// Tokens produced by inlining so far (procedures that call others twice grow exponentially).
    inlined: usize,
}

impl<'a> Exporter<'a> {
    fn arg(&self, a: &Ident) -> String {
        self.frames
            .last()
            .and_then(|(_, m)| m.get(&a.name))
            .cloned()
            .unwrap_or_else(|| a.name.clone())
    }

    fn args(&self, c: &Call) -> Vec<String> {
        c.args.iter().map(|a| self.arg(a)).collect()
    }

    fn lookup(
        &mut self,
        table: &[(&'static str, &'static str, Option<&'static str>)],
        c: &Call,
        is_pred: bool,
    ) -> Option<&'static str> {
        let args = self.args(c);
        let found = table.iter().find(|(_, name, arg)| {
            *name == c.name.name && args.iter().map(String::as_str).eq(arg.iter().copied())
        });
        if found.is_none() {
            let shown = format!("{}({})", c.name.name, args.join(", "));
            self.errors.push(LeapsError::NoLeapsName {
                name: shown,
                span: c.span,
                is_pred,
            });
        }
        found.map(|(l, _, _)| *l)
    }

    fn unsupported(&mut self, what: &'static str, span: Span, hint: &'static str) {
        self.errors
            .push(LeapsError::Unsupported { what, span, hint });
    }

    fn atom(&mut self, c: &Cond, out: &mut Vec<&'static str>) {
        match &c.kind {
            CondKind::Pred(call) => {
                if let Some(t) = self.lookup(PERCEPTIONS, call, true) {
                    out.push(t);
                }
            }
            CondKind::Not(inner) => self.negated(inner, out),
            CondKind::And(_) => self.unsupported(
                "`and`",
                c.span,
                "LEAPS conditions are one perception, perhaps negated: nest `if`s instead",
            ),
            CondKind::Or(_) => self.unsupported(
                "`or`",
                c.span,
                "LEAPS conditions are one perception, perhaps negated: split the branches",
            ),
            CondKind::Bool(_) => self.unsupported(
                "`true` or `false`",
                c.span,
                "LEAPS conditions are perceptions: use one, or drop the test",
            ),
        }
    }

    fn is_present(&self, c: &Cond) -> bool {
        matches!(&c.kind, CondKind::Pred(call)
            if call.name.name == "present" && self.args(call) == ["marker"])
    }

    /// `not inner`.
    fn negated(&mut self, inner: &Cond, out: &mut Vec<&'static str>) {
        match &inner.kind {
            _ if self.is_present(inner) => out.push("noMarkersPresent"),
            CondKind::Not(x) if self.is_present(x) => {
                out.extend(["not", "c(", "noMarkersPresent", "c)"]);
            }
            // Double negation cancels (LEAPS has one level of `not`).
            CondKind::Not(x) => self.atom(x, out),
            _ => {
                out.extend(["not", "c("]);
                self.atom(inner, out);
                out.push("c)");
            }
        }
    }

    fn cond(&mut self, c: &Cond, out: &mut Vec<&'static str>) {
        out.push("c(");
        self.atom(c, out);
        out.push("c)");
    }

    /// One level deeper; false (reported once) when the output would nest deeper than
    /// [`parse_leaps`] accepts (its `m(` is a level too).
    fn deeper(&mut self, span: Span) -> bool {
        self.depth += 1;
        if self.depth < MAX_DEPTH {
            return true;
        }
        if !self
            .errors
            .iter()
            .any(|e| matches!(e, LeapsError::TooDeep { .. }))
        {
            self.errors.push(LeapsError::TooDeep { span });
        }
        self.depth -= 1;
        false
    }

    /// A block's tokens; `None` when it is too deep (reported), so that no empty-body error follows.
    fn block(&mut self, b: &'a Block) -> Option<Vec<&'static str>> {
        if !self.deeper(b.span) {
            return None;
        }
        let mut out = Vec::new();
        for s in &b.stmts {
            self.stmt(s, &mut out);
        }
        self.depth -= 1;
        Some(out)
    }

    /// `if (c) then else rest`, where the rest is the later arms and the `else`.
    fn if_chain(
        &mut self,
        arms: &'a [(Cond, Block)],
        otherwise: &'a Option<Block>,
        out: &mut Vec<&'static str>,
    ) {
        let Some(((c, b), rest)) = arms.split_first() else {
            if let Some(b) = otherwise {
                out.extend(self.block(b).unwrap_or_default());
            }
            return;
        };
        // The condition is written in every case below but the last; check it in that one too.
        let mut cond = Vec::new();
        self.cond(c, &mut cond);
        let Some(then) = self.block(b) else {
            return;
        };
        let mut other = Vec::new();
        // Each later arm is one `e(` deeper.
        if !rest.is_empty() || otherwise.is_some() {
            let at = rest.first().map_or(c.span, |(c, _)| c.span);
            if !self.deeper(at) {
                return;
            }
            self.if_chain(rest, otherwise, &mut other);
            self.depth -= 1;
        }
        match (then.is_empty(), other.is_empty()) {
            (false, false) => {
                out.push("IFELSE");
                out.extend(cond);
                out.push("i(");
                out.extend(then);
                out.extend(["i)", "ELSE", "e("]);
                out.extend(other);
                out.push("e)");
            }
            (false, true) => {
                out.push("IF");
                out.extend(cond);
                out.push("i(");
                out.extend(then);
                out.push("i)");
            }
            (true, false) => {
                // `if (c) {} else { s }` is `if (not c) { s }`.
                out.extend(["IF", "c("]);
                match &c.kind {
                    CondKind::Not(x) => self.atom(x, out),
                    _ => self.negated(c, out),
                }
                out.extend(["c)", "i("]);
                out.extend(other);
                out.push("i)");
            }
            (true, true) => {}
        }
    }

    fn stmt(&mut self, s: &'a Stmt, out: &mut Vec<&'static str>) {
        match &s.kind {
            StmtKind::While { cond, body } => {
                let Some(b) = self.block(body) else {
                    return;
                };
                if b.is_empty() {
                    // (A body cut at the nesting or size limit is not the program's fault.)
                    let cut = self.errors.iter().any(|e| {
                        matches!(e, LeapsError::TooDeep { .. } | LeapsError::TooLarge { .. })
                    });
                    if !cut {
                        self.errors.push(LeapsError::EmptyBody {
                            program: false,
                            span: s.span,
                        });
                    }
                    return;
                }
                out.push("WHILE");
                self.cond(cond, out);
                out.push("w(");
                out.extend(b);
                out.push("w)");
            }
            StmtKind::If { arms, otherwise } => self.if_chain(arms, otherwise, out),
            StmtKind::Call(c) => {
                if let Some(def) = self.defs.get(c.name.name.as_str()).copied() {
                    self.inline(def, c, out);
                } else if let Some(t) = self.lookup(ACTIONS, c, false) {
                    out.push(t);
                }
            }
            StmtKind::Skip => {}
            StmtKind::Return => self.unsupported(
                "`return`",
                s.span,
                "LEAPS programs run to their end: restructure the program without `return`",
            ),
            StmtKind::Hole(_) => self.unsupported(
                "a sketch hole",
                s.span,
                "complete the sketch before converting it",
            ),
        }
    }

    fn inline(&mut self, def: &'a Def, c: &Call, out: &mut Vec<&'static str>) {
        let name = def.name.name.as_str();
        if self.frames.iter().any(|(n, _)| *n == name) {
            self.errors.push(LeapsError::Recursion {
                name: name.to_string(),
                span: c.span,
            });
            return;
        }
        if self.inlined > MAX_TOKENS {
            return;
        }
        if def.params.len() != c.args.len() {
            // The checker reports the arity; here it just has no LEAPS form.
            self.errors.push(LeapsError::NoLeapsName {
                name: format!("{}({})", name, self.args(c).join(", ")),
                span: c.span,
                is_pred: false,
            });
            return;
        }
        let map = def
            .params
            .iter()
            .map(|p| p.name.name.clone())
            .zip(self.args(c))
            .collect();
        self.frames.push((name, map));
        let body = self.block(&def.body).unwrap_or_default();
        self.frames.pop();
        self.inlined = self.inlined.saturating_add(body.len());
        if self.inlined > MAX_TOKENS {
            // Reported once, at the innermost call that passed the limit.
            if !self
                .errors
                .iter()
                .any(|e| matches!(e, LeapsError::TooLarge { .. }))
            {
                self.errors.push(LeapsError::TooLarge { span: c.span });
            }
            return;
        }
        out.extend(body);
    }
}

/// A ReGuS module as a LEAPS program `DEF run m( … m)`, tokens separated by single spaces. Reports every
/// construct that LEAPS cannot express.
pub fn to_leaps(m: &Module) -> Result<String, Vec<LeapsError>> {
    let mut ex = Exporter {
        defs: HashMap::new(),
        frames: Vec::new(),
        errors: Vec::new(),
        inlined: 0,
        depth: 0,
    };
    for item in &m.items {
        if let Item::Def(d) = item {
            ex.defs.entry(d.name.name.as_str()).or_insert(d);
        }
    }
    let mut body = Vec::new();
    for item in &m.items {
        match item {
            Item::Stmt(s) => ex.stmt(s, &mut body),
            Item::Def(_) => {}
            Item::Import(i) if i.dotted() == "karel" => {}
            Item::Import(i) => ex.unsupported(
                "an imported library",
                i.span,
                "LEAPS programs are one method: define the procedures in this file, they are inlined",
            ),
            other => ex.unsupported(
                "a declaration",
                other.span(),
                "LEAPS programs hold statements only; remove the declaration",
            ),
        }
    }
    if body.is_empty() && ex.errors.is_empty() {
        ex.errors.push(LeapsError::EmptyBody {
            program: true,
            span: Span::new(m.span.file, m.span.start as usize, m.span.start as usize),
        });
    }
    if !ex.errors.is_empty() {
        ex.errors
            .sort_by_key(|e| (e.span().start, e.span().end, e.code()));
        // A procedure inlined twice reports its problems once.
        ex.errors.dedup();
        return Err(ex.errors);
    }
    let mut out = vec!["DEF", "run", "m("];
    out.extend(body);
    out.push("m)");
    Ok(out.join(" "))
}

#[cfg(test)]
#[path = "leaps_tests.rs"]
mod tests;
