//! The typed syntax tree of a ReGuS module.
//!
//! Produced by `syntax` (the only code that knows pest), consumed by `resolve`, `fmt`, `convert` and
//! `synth`. Every node carries a byte-range [`Span`]. Lists that users can make arbitrarily long (statements
//! of a block, `else if` arms, operands of `and`/`or`) are vectors, so the tree's depth is bounded by the
//! nesting limit that `syntax` enforces, never by the length of the input.

use crate::span::Span;

/// A name as written, with its span.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

impl Ident {
    pub fn new(name: impl Into<String>, span: Span) -> Ident {
        Ident {
            name: name.into(),
            span,
        }
    }
}

/// One `.regus` file.
#[derive(Clone, Debug, PartialEq)]
pub struct Module {
    pub items: Vec<Item>,
    /// Every comment of the file in source order (kept for the formatter).
    pub comments: Vec<Comment>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `import a.b.c;`
    Import(Import),
    /// `domain karel;` (only in domain declaration modules)
    Domain(Ident, Span),
    /// `type marker;`, or `type item: target;` (with a supertype)
    Type {
        name: Ident,
        supertype: Option<Ident>,
        span: Span,
    },
    /// `object marker: marker;`
    Object { name: Ident, ty: Ident, span: Span },
    /// `pred present(o: marker);`
    Pred(Signature),
    /// `skill pickUp(o: marker);`
    Skill(Signature),
    /// `def name(params) { ... }`
    Def(Def),
    /// A top-level statement: part of the program's body.
    Stmt(Stmt),
}

impl Item {
    pub fn span(&self) -> Span {
        match self {
            Item::Import(i) => i.span,
            Item::Domain(_, s) => *s,
            Item::Type { span, .. } | Item::Object { span, .. } => *span,
            Item::Pred(s) | Item::Skill(s) => s.span,
            Item::Def(d) => d.span,
            Item::Stmt(s) => s.span,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// The dotted path, one identifier per segment.
    pub path: Vec<Ident>,
    pub span: Span,
}

impl Import {
    pub fn dotted(&self) -> String {
        self.path
            .iter()
            .map(|i| i.name.as_str())
            .collect::<Vec<_>>()
            .join(".")
    }

    pub fn path_span(&self) -> Span {
        match (self.path.first(), self.path.last()) {
            (Some(a), Some(b)) => a.span.to(b.span),
            _ => self.span,
        }
    }
}

/// A typed parameter `name: type`. The type may be missing in source (`def f(o)`), which the checker
/// reports.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: Ident,
    pub ty: Option<Ident>,
    pub span: Span,
}

/// The head of a `pred` or `skill` declaration.
#[derive(Clone, Debug, PartialEq)]
pub struct Signature {
    pub name: Ident,
    pub params: Vec<Param>,
    pub span: Span,
}

/// A procedure definition.
#[derive(Clone, Debug, PartialEq)]
pub struct Def {
    pub name: Ident,
    pub params: Vec<Param>,
    pub body: Block,
    pub span: Span,
}

/// A sequence of statements. `braced` is false for the single statement that may stand without braces
/// after `if (c)`, `else` or `while (c)`; the formatter always prints braces.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub stmts: Vec<Stmt>,
    pub span: Span,
    pub braced: bool,
}

/// A statement with the annotations written before it.
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    pub annotations: Vec<Annotation>,
    pub kind: StmtKind,
    /// The statement itself, without its annotations.
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum StmtKind {
    /// `while (cond) body`
    While { cond: Cond, body: Block },
    /// `if (c1) b1 else if (c2) b2 ... else bn`: the arms in order, then the optional `else`.
    If {
        arms: Vec<(Cond, Block)>,
        otherwise: Option<Block>,
    },
    /// A call of a skill or a procedure.
    Call(Call),
    /// `skip;`
    Skip,
    /// `return;`
    Return,
    /// A sketch hole `??` or `??Name`.
    Hole(Option<Ident>),
}

/// `name(arg, ...)`: a skill or procedure call as a statement, or a predicate in a condition.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub name: Ident,
    pub args: Vec<Ident>,
    pub span: Span,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnnotationKind {
    Pre,
    Post,
}

impl AnnotationKind {
    pub fn keyword(self) -> &'static str {
        match self {
            AnnotationKind::Pre => "pre",
            AnnotationKind::Post => "post",
        }
    }
}

/// `@pre(cond)` or `@post(cond)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Annotation {
    pub kind: AnnotationKind,
    pub cond: Cond,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Cond {
    pub kind: CondKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum CondKind {
    /// A predicate call.
    Pred(Call),
    Not(Box<Cond>),
    /// Two or more operands.
    And(Vec<Cond>),
    /// Two or more operands.
    Or(Vec<Cond>),
    /// `true` or `false`.
    Bool(bool),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommentKind {
    /// `// ...` (the text excludes the line break)
    Line,
    /// `/* ... */`
    Block,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Comment {
    pub kind: CommentKind,
    /// The comment's full text including its delimiters.
    pub text: String,
    pub span: Span,
}
