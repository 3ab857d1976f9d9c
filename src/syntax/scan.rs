//! The scanner that runs before pest: it collects comments (for the formatter), and rejects input that
//! the grammar must never see: oversized files, unterminated block comments, characters outside the
//! language, unbalanced brackets, and nesting beyond [`MAX_NESTING`].
//!
//! Bounding the nesting here is what keeps every later pass (lowering, checking, formatting, the
//! interpreter) free of stack overflows: the syntax tree can never be deeper than this bound.

use crate::ast::{Comment, CommentKind};
use crate::span::{FileId, Span};

/// Largest accepted source file, in bytes.
pub const MAX_SOURCE_LEN: usize = 4 * 1024 * 1024;
/// Largest accepted nesting: every open `{` or `(` counts one level, and so does every `if`, `else`,
/// `while` or `not` that is still waiting for its body or operand.
pub const MAX_NESTING: usize = 128;
/// At most this many character errors are reported per file.
const MAX_CHAR_ERRORS: usize = 20;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ScanError {
    TooLarge {
        len: usize,
        span: Span,
    },
    UnterminatedComment {
        span: Span,
    },
    UnexpectedChar {
        ch: char,
        span: Span,
    },
    Unclosed {
        open: char,
        span: Span,
    },
    Unmatched {
        close: char,
        span: Span,
    },
    Mismatched {
        open: char,
        open_span: Span,
        close: char,
        span: Span,
    },
    TooDeep {
        span: Span,
    },
}

pub struct Scan {
    pub comments: Vec<Comment>,
    pub errors: Vec<ScanError>,
}

fn is_ident_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_'
}

fn is_ident_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

pub fn scan(text: &str, file: FileId) -> Scan {
    let mut comments = Vec::new();
    let mut errors = Vec::new();
    if text.len() > MAX_SOURCE_LEN {
        errors.push(ScanError::TooLarge {
            len: text.len(),
            span: Span::new(file, MAX_SOURCE_LEN, MAX_SOURCE_LEN),
        });
        return Scan { comments, errors };
    }
    let bytes = text.as_bytes();
    let mut i = 0;
    // Brackets: (char, offset, pending keywords at the moment it opened).
    let mut stack: Vec<(u8, usize, usize)> = Vec::new();
    let mut outer: usize = 0; // sum of the pending counts saved on the stack
    let mut pending: usize = 0;
    let mut char_errors = 0;
    let mut too_deep = false;
    // After `;`, an `else` may still continue an `if` whose body was one unbraced statement: keep the
    // pending count the `;` cleared, to restore it then.
    let mut after_semi: Option<usize> = None;
    // An `else` counts one level unless an `if` follows it (`else if` chains do not nest).
    let mut else_waiting = false;
    let depth_check = |stack: &Vec<(u8, usize, usize)>, outer: usize, pending: usize| {
        stack.len() + outer + pending > MAX_NESTING
    };
    while i < bytes.len() {
        let b = bytes[i];
        let mut else_if = false;
        let comment = b == b'/' && matches!(bytes.get(i + 1), Some(b'/') | Some(b'*'));
        let significant = !(matches!(b, b' ' | b'\t' | b'\r' | b'\n') || comment);
        if significant {
            let word_end = if is_ident_start(b) {
                bytes[i..]
                    .iter()
                    .position(|c| !is_ident_char(*c))
                    .map_or(bytes.len(), |n| i + n)
            } else {
                i
            };
            let word = &text[i..word_end];
            if word == "else" {
                if let Some(p) = after_semi.take() {
                    pending = p;
                }
            } else {
                after_semi = None;
                if else_waiting && word != "if" {
                    pending += 1;
                }
                else_if = else_waiting && word == "if";
            }
            else_waiting = false;
        }
        match b {
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
                let end_trim = if end > i && bytes.get(end - 1) == Some(&b'\r') {
                    end - 1
                } else {
                    end
                };
                comments.push(Comment {
                    kind: CommentKind::Line,
                    text: text[i..end_trim].to_string(),
                    span: Span::new(file, i, end_trim),
                });
                i = end;
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => match text[i + 2..].find("*/") {
                Some(n) => {
                    let end = i + 2 + n + 2;
                    comments.push(Comment {
                        kind: CommentKind::Block,
                        text: text[i..end].to_string(),
                        span: Span::new(file, i, end),
                    });
                    i = end;
                }
                None => {
                    errors.push(ScanError::UnterminatedComment {
                        span: Span::new(file, i, i + 2),
                    });
                    break;
                }
            },
            b'{' | b'(' => {
                stack.push((b, i, pending));
                outer += pending;
                pending = 0;
                if !too_deep && depth_check(&stack, outer, pending) {
                    too_deep = true;
                    errors.push(ScanError::TooDeep {
                        span: Span::new(file, i, i + 1),
                    });
                }
                i += 1;
            }
            b'}' | b')' => {
                let want = if b == b'}' { b'{' } else { b'(' };
                match stack.pop() {
                    Some((open, at, saved)) => {
                        outer -= saved;
                        if open != want {
                            errors.push(ScanError::Mismatched {
                                open: open as char,
                                open_span: Span::new(file, at, at + 1),
                                close: b as char,
                                span: Span::new(file, i, i + 1),
                            });
                            return Scan { comments, errors };
                        }
                        // After `)` the keyword that opened it still waits for its body; after `}` the
                        // construct is complete.
                        pending = if b == b')' { saved } else { 0 };
                    }
                    None => {
                        errors.push(ScanError::Unmatched {
                            close: b as char,
                            span: Span::new(file, i, i + 1),
                        });
                        return Scan { comments, errors };
                    }
                }
                i += 1;
            }
            b';' => {
                after_semi = Some(pending);
                pending = 0;
                i += 1;
            }
            _ if is_ident_start(b) => {
                let start = i;
                while i < bytes.len() && is_ident_char(bytes[i]) {
                    i += 1;
                }
                let word = &text[start..i];
                if word == "else" {
                    else_waiting = true;
                } else if matches!(word, "if" | "while" | "not") && !else_if {
                    pending += 1;
                    if !too_deep && depth_check(&stack, outer, pending) {
                        too_deep = true;
                        errors.push(ScanError::TooDeep {
                            span: Span::new(file, start, i),
                        });
                    }
                }
            }
            b' ' | b'\t' | b'\r' | b'\n' | b',' | b'.' | b':' | b'@' | b'?' => i += 1,
            _ if b.is_ascii_digit() => i += 1,
            _ => {
                let ch = text[i..].chars().next().unwrap_or('\u{fffd}');
                let len = ch.len_utf8();
                if ch != '\u{feff}' && char_errors < MAX_CHAR_ERRORS {
                    char_errors += 1;
                    errors.push(ScanError::UnexpectedChar {
                        ch,
                        span: Span::new(file, i, i + len),
                    });
                }
                i += len;
            }
        }
    }
    if let Some(&(open, at, _)) = stack.last() {
        if !errors
            .iter()
            .any(|e| matches!(e, ScanError::UnterminatedComment { .. }))
        {
            errors.push(ScanError::Unclosed {
                open: open as char,
                span: Span::new(file, at, at + 1),
            });
        }
    }
    Scan { comments, errors }
}
