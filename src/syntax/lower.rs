//! From pest's pairs to the typed AST. The only code (with `syntax::mod`) that knows pest.
//!
//! Lowering never panics: a pair of an unexpected shape (which would mean the grammar and this file
//! disagree) becomes an internal syntax error at that pair's span.

use super::{Rule, SyntaxError};
use crate::ast::*;
use crate::span::{FileId, Span};
use pest::iterators::{Pair, Pairs};

pub(super) struct Lower<'a> {
    pub file: FileId,
    /// Byte offset of the text pest saw within the file (non-zero when re-parsing a slice).
    pub offset: usize,
    pub errors: &'a mut Vec<SyntaxError>,
    /// Called for every `bad_stmt`: `(slice start, slice text, in_block)`.
    pub bad: &'a mut Vec<(usize, String, bool)>,
}

type R<T> = Result<T, SyntaxError>;

impl Lower<'_> {
    fn span(&self, p: &Pair<'_, Rule>) -> Span {
        let s = p.as_span();
        Span::new(self.file, self.offset + s.start(), self.offset + s.end())
    }

    /// The span of a pair up to the end of its last child: a trailing optional `;` (and the whitespace
    /// and comments pest skipped before trying it) is not part of the node.
    fn trimmed_span(&self, p: &Pair<'_, Rule>) -> Span {
        let mut s = self.span(p);
        if matches!(
            p.as_rule(),
            Rule::while_stmt | Rule::if_stmt | Rule::hole_stmt | Rule::def
        ) {
            if let Some(last) = p.clone().into_inner().last() {
                s.end = self.span(&last).end;
            }
        }
        s
    }

    fn internal(&self, p: &Pair<'_, Rule>, what: &str) -> SyntaxError {
        SyntaxError::Internal {
            span: self.span(p),
            what: format!("{what} (found {:?})", p.as_rule()),
        }
    }

    fn next<'i>(
        &self,
        parent: &Pair<'i, Rule>,
        it: &mut Pairs<'i, Rule>,
        what: &str,
    ) -> R<Pair<'i, Rule>> {
        it.next().ok_or_else(|| self.internal(parent, what))
    }

    fn ident(&self, p: Pair<'_, Rule>) -> R<Ident> {
        if p.as_rule() != Rule::ident {
            return Err(self.internal(&p, "expected a name"));
        }
        Ok(Ident::new(p.as_str(), self.span(&p)))
    }

    pub fn file(&mut self, p: Pair<'_, Rule>) -> Vec<Item> {
        let mut items = Vec::new();
        for child in p.into_inner() {
            match child.as_rule() {
                Rule::EOI => {}
                Rule::bad_stmt => {
                    let start = self.offset + child.as_span().start();
                    self.bad.push((start, child.as_str().to_string(), false));
                }
                _ => match self.item(child) {
                    Ok(item) => items.push(item),
                    Err(e) => self.errors.push(e),
                },
            }
        }
        items
    }

    pub fn item(&mut self, p: Pair<'_, Rule>) -> R<Item> {
        let span = self.span(&p);
        let rule = p.as_rule();
        let parent = p.clone();
        let mut it = p.into_inner();
        match rule {
            Rule::import => {
                let _kw = self.next(&parent, &mut it, "import keyword")?;
                let path = self.next(&parent, &mut it, "module path")?;
                let segs = path
                    .into_inner()
                    .map(|s| self.ident(s))
                    .collect::<R<Vec<_>>>()?;
                Ok(Item::Import(Import { path: segs, span }))
            }
            Rule::domain_decl => {
                let _kw = self.next(&parent, &mut it, "keyword")?;
                let name = self.ident(self.next(&parent, &mut it, "name")?)?;
                Ok(Item::Domain(name, span))
            }
            Rule::type_decl => {
                let _kw = self.next(&parent, &mut it, "keyword")?;
                let name = self.ident(self.next(&parent, &mut it, "name")?)?;
                let supertype = it.next().map(|t| self.ident(t)).transpose()?;
                Ok(Item::Type {
                    name,
                    supertype,
                    span,
                })
            }
            Rule::object_decl => {
                let _kw = self.next(&parent, &mut it, "keyword")?;
                let name = self.ident(self.next(&parent, &mut it, "name")?)?;
                let ty = self.ident(self.next(&parent, &mut it, "type")?)?;
                Ok(Item::Object { name, ty, span })
            }
            Rule::pred_decl | Rule::skill_decl => {
                let _kw = self.next(&parent, &mut it, "keyword")?;
                let name = self.ident(self.next(&parent, &mut it, "name")?)?;
                let params = self.params(self.next(&parent, &mut it, "parameters")?)?;
                let sig = Signature { name, params, span };
                Ok(if rule == Rule::pred_decl {
                    Item::Pred(sig)
                } else {
                    Item::Skill(sig)
                })
            }
            Rule::def => {
                let span = self.trimmed_span(&parent);
                let _kw = self.next(&parent, &mut it, "keyword")?;
                let name = self.ident(self.next(&parent, &mut it, "name")?)?;
                let params = self.params(self.next(&parent, &mut it, "parameters")?)?;
                let body = self.block(self.next(&parent, &mut it, "body")?)?;
                Ok(Item::Def(Def {
                    name,
                    params,
                    body,
                    span,
                }))
            }
            Rule::stmt => Ok(Item::Stmt(self.stmt(parent)?)),
            _ => Err(self.internal(&parent, "expected an item")),
        }
    }

    fn params(&self, p: Pair<'_, Rule>) -> R<Vec<Param>> {
        let mut out = Vec::new();
        for param in p.into_inner() {
            let span = self.span(&param);
            let parent = param.clone();
            let mut it = param.into_inner();
            let name = self.ident(self.next(&parent, &mut it, "parameter name")?)?;
            let ty = it.next().map(|t| self.ident(t)).transpose()?;
            out.push(Param { name, ty, span });
        }
        Ok(out)
    }

    fn block(&mut self, p: Pair<'_, Rule>) -> R<Block> {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::block => {
                let mut stmts = Vec::new();
                for child in p.into_inner() {
                    match child.as_rule() {
                        Rule::bad_stmt => {
                            let start = self.offset + child.as_span().start();
                            self.bad.push((start, child.as_str().to_string(), true));
                        }
                        _ => match self.stmt(child) {
                            Ok(s) => stmts.push(s),
                            Err(e) => self.errors.push(e),
                        },
                    }
                }
                Ok(Block {
                    stmts,
                    span,
                    braced: true,
                })
            }
            Rule::single => {
                let parent = p.clone();
                let mut it = p.into_inner();
                let stmt = self.stmt(self.next(&parent, &mut it, "statement")?)?;
                Ok(Block {
                    stmts: vec![stmt],
                    span,
                    braced: false,
                })
            }
            _ => Err(self.internal(&p, "expected a block")),
        }
    }

    pub fn stmt(&mut self, p: Pair<'_, Rule>) -> R<Stmt> {
        if p.as_rule() != Rule::stmt {
            return Err(self.internal(&p, "expected a statement"));
        }
        let mut annotations = Vec::new();
        let mut kind_pair = None;
        for child in p.clone().into_inner() {
            if child.as_rule() == Rule::annotation {
                annotations.push(self.annotation(child)?);
            } else {
                kind_pair = Some(child);
            }
        }
        let kp = kind_pair.ok_or_else(|| self.internal(&p, "statement without a body"))?;
        let span = self.trimmed_span(&kp);
        let rule = kp.as_rule();
        let parent = kp.clone();
        let mut it = kp.into_inner();
        let kind = match rule {
            Rule::while_stmt => {
                let _kw = self.next(&parent, &mut it, "while")?;
                let cond = self.cond(self.next(&parent, &mut it, "condition")?)?;
                let body = self.block(self.next(&parent, &mut it, "body")?)?;
                StmtKind::While { cond, body }
            }
            Rule::if_stmt => {
                let _kw = self.next(&parent, &mut it, "if")?;
                let cond = self.cond(self.next(&parent, &mut it, "condition")?)?;
                let body = self.block(self.next(&parent, &mut it, "body")?)?;
                let mut arms = vec![(cond, body)];
                let mut otherwise = None;
                for rest in it {
                    let rp = rest.clone();
                    match rest.as_rule() {
                        Rule::else_if => {
                            let mut ri = rest.into_inner();
                            let _e = self.next(&rp, &mut ri, "else")?;
                            let _i = self.next(&rp, &mut ri, "if")?;
                            let c = self.cond(self.next(&rp, &mut ri, "condition")?)?;
                            let b = self.block(self.next(&rp, &mut ri, "body")?)?;
                            arms.push((c, b));
                        }
                        Rule::else_clause => {
                            let mut ri = rest.into_inner();
                            let _e = self.next(&rp, &mut ri, "else")?;
                            otherwise = Some(self.block(self.next(&rp, &mut ri, "body")?)?);
                        }
                        _ => return Err(self.internal(&rp, "expected else")),
                    }
                }
                StmtKind::If { arms, otherwise }
            }
            Rule::skip_stmt => StmtKind::Skip,
            Rule::return_stmt => StmtKind::Return,
            Rule::hole_stmt => {
                let hole = self.next(&parent, &mut it, "hole")?;
                let name = hole
                    .into_inner()
                    .next()
                    .map(|n| self.ident(n))
                    .transpose()?;
                StmtKind::Hole(name)
            }
            Rule::call_stmt => StmtKind::Call(self.call(self.next(&parent, &mut it, "call")?)?),
            _ => return Err(self.internal(&parent, "expected a statement")),
        };
        Ok(Stmt {
            annotations,
            kind,
            span,
        })
    }

    fn annotation(&self, p: Pair<'_, Rule>) -> R<Annotation> {
        let span = self.span(&p);
        let parent = p.clone();
        let mut it = p.into_inner();
        let kind = match self.next(&parent, &mut it, "annotation kind")?.as_str() {
            "@pre" => AnnotationKind::Pre,
            _ => AnnotationKind::Post,
        };
        let cond = self.cond(self.next(&parent, &mut it, "annotation condition")?)?;
        Ok(Annotation { kind, cond, span })
    }

    fn call(&self, p: Pair<'_, Rule>) -> R<Call> {
        let span = self.span(&p);
        let parent = p.clone();
        let mut it = p.into_inner();
        let name = self.ident(self.next(&parent, &mut it, "callee")?)?;
        let args = it.map(|a| self.ident(a)).collect::<R<Vec<_>>>()?;
        Ok(Call { name, args, span })
    }

    fn cond(&self, p: Pair<'_, Rule>) -> R<Cond> {
        let span = self.span(&p);
        match p.as_rule() {
            Rule::cond | Rule::conj => {
                let is_or = p.as_rule() == Rule::cond;
                let mut parts = Vec::new();
                for child in p.into_inner() {
                    match child.as_rule() {
                        Rule::kw_or | Rule::kw_and => {}
                        _ => parts.push(self.cond(child)?),
                    }
                }
                if parts.len() == 1 {
                    return parts.pop().ok_or_else(|| SyntaxError::Internal {
                        span,
                        what: "empty condition".into(),
                    });
                }
                let kind = if is_or {
                    CondKind::Or(parts)
                } else {
                    CondKind::And(parts)
                };
                Ok(Cond { kind, span })
            }
            Rule::unary => {
                let mut nots = Vec::new();
                let mut primary = None;
                for child in p.clone().into_inner() {
                    if child.as_rule() == Rule::not_op {
                        nots.push(self.span(&child).start);
                    } else {
                        primary = Some(self.cond(child)?);
                    }
                }
                let mut c = primary.ok_or_else(|| self.internal(&p, "negation without operand"))?;
                for start in nots.into_iter().rev() {
                    let s = Span {
                        file: self.file,
                        start,
                        end: c.span.end,
                    };
                    c = Cond {
                        kind: CondKind::Not(Box::new(c)),
                        span: s,
                    };
                }
                Ok(c)
            }
            Rule::paren => {
                let parent = p.clone();
                let mut it = p.into_inner();
                let mut inner = self.cond(self.next(&parent, &mut it, "condition")?)?;
                // The parentheses belong to the node: its span includes them.
                inner.span = span;
                Ok(inner)
            }
            Rule::bool_lit => Ok(Cond {
                kind: CondKind::Bool(p.as_str() == "true"),
                span,
            }),
            Rule::call => Ok(Cond {
                kind: CondKind::Pred(self.call(p)?),
                span,
            }),
            _ => Err(self.internal(&p, "expected a condition")),
        }
    }
}
