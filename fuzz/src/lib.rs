//! What the fuzz targets share: compiling a text in a domain, comparing programs without their
//! spans, and a mirror of the ReGuS syntax that `arbitrary` can generate and print as source.

use arbitrary::Arbitrary;
use regusc::diag::{self, ColorChoice};
use regusc::domain::DomainInfo;
use regusc::domains::ALL;
use regusc::session::{Compiled, Session};
use std::fmt::Write as _;

/// The domain a selector byte names.
pub fn domain(selector: u8) -> &'static DomainInfo {
    ALL[selector as usize % ALL.len()]
}

/// Compile `text` as the main file of a session of domain `env`, rendering every diagnostic (as
/// the command line and the JSON output would) so that their spans are exercised too.
pub fn compile(env: &str, text: &str) -> (Session, Compiled) {
    let mut session = Session::with_env(env);
    let file = session.add_source("fuzz.regus", text);
    let compiled = session.compile(file);
    let _ = session.render(&compiled.diagnostics, ColorChoice::Never);
    for d in &compiled.diagnostics {
        let _ = diag::to_json(&session.map, d);
    }
    (session, compiled)
}

/// A checked program's meaning: its `Debug` form with every span (`file@start..end`) removed.
pub fn meaning(c: &Compiled) -> Option<String> {
    let p = c.program.as_ref()?;
    Some(strip_spans(&format!(
        "{:?}",
        (p.domain.name, &p.procs, &p.body, &p.declarations)
    )))
}

/// Remove every `digits@digits..digits` (the `Debug` form of a `Span`).
pub fn strip_spans(s: &str) -> String {
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len());
    let mut i = 0;
    while i < b.len() {
        if let Some(end) = span_at(b, i) {
            out.push('_');
            i = end;
        } else {
            let ch = s[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

fn digits(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    i
}

fn span_at(b: &[u8], i: usize) -> Option<usize> {
    if i > 0 && b[i - 1].is_ascii_alphanumeric() {
        return None;
    }
    let a = digits(b, i);
    if a == i || b.get(a) != Some(&b'@') {
        return None;
    }
    let c = digits(b, a + 1);
    if c == a + 1 || b.get(c..c + 2) != Some(b"..") {
        return None;
    }
    let d = digits(b, c + 2);
    (d > c + 2).then_some(d)
}

// ------------------------------------------------------------------------------------------------
// A mirror of the syntax for grammar-aware fuzzing.

/// A name: mostly the domain's own (so that many programs check), sometimes another.
#[derive(Arbitrary, Debug, Clone, Copy)]
pub enum Name {
    Skill(u8),
    Pred(u8),
    Object(u8),
    Proc(u8),
    Param(u8),
    Other(u8),
}

const OTHER: [&str; 8] = ["x", "foo", "turnleft", "go_1", "_", "marker2", "Key", "o"];

impl Name {
    fn print(self, d: &DomainInfo) -> String {
        fn pick(list: &[&str], i: u8, fallback: &str) -> String {
            if list.is_empty() {
                fallback.to_string()
            } else {
                list[i as usize % list.len()].to_string()
            }
        }
        match self {
            Name::Skill(i) => pick(d.skills, i, "move"),
            Name::Pred(i) => pick(d.predicates, i, "p"),
            Name::Object(i) => pick(d.objects, i, "o"),
            Name::Proc(i) => format!("proc{}", i % 4),
            Name::Param(i) => format!("p{}", i % 3),
            Name::Other(i) => OTHER[i as usize % OTHER.len()].to_string(),
        }
    }
}

#[derive(Arbitrary, Debug)]
pub enum Cond {
    Bool(bool),
    Call(Name, Vec<Name>),
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
    /// Parentheses the printer would not need.
    Paren(Box<Cond>),
}

#[derive(Arbitrary, Debug)]
pub enum Stmt {
    Call(Name, Vec<Name>),
    While(Cond, Block),
    If(Vec<(Cond, Block)>, Option<Block>),
    Skip,
    Return,
    Hole(Option<Name>),
    Annotated(Vec<(bool, Cond)>, Box<Stmt>),
}

/// A body: braced, or (with one statement) bare.
#[derive(Arbitrary, Debug)]
pub struct Block {
    pub braced: bool,
    pub stmts: Vec<Stmt>,
}

#[derive(Arbitrary, Debug)]
pub enum Item {
    Import(Vec<Name>),
    Def(Name, Vec<(Name, Option<Name>)>, Block),
    Stmt(Stmt),
    Comment(bool),
}

/// A module, its layout options, and the domain it is checked in.
#[derive(Arbitrary, Debug)]
pub struct Module {
    pub domain: u8,
    pub import_domain: bool,
    pub items: Vec<Item>,
    /// Separators: compact (one space) or one statement a line.
    pub newlines: bool,
}

/// Deeper trees print only this far; below, a statement becomes `skip;` and a condition `true`.
const MAX_DEPTH: usize = 24;

pub struct Printer<'a> {
    d: &'a DomainInfo,
    out: String,
    sep: &'static str,
}

impl Module {
    pub fn print(&self) -> (String, &'static DomainInfo) {
        let d = domain(self.domain);
        let mut p = Printer {
            d,
            out: String::new(),
            sep: if self.newlines { "\n" } else { " " },
        };
        if self.import_domain {
            let _ = write!(p.out, "import {};{}", d.name, p.sep);
        }
        for item in &self.items {
            p.item(item);
        }
        (p.out, d)
    }
}

impl Printer<'_> {
    fn args(&mut self, args: &[Name]) {
        self.out.push('(');
        for (i, a) in args.iter().take(4).enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            let a = a.print(self.d);
            self.out.push_str(&a);
        }
        self.out.push(')');
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Import(path) => {
                self.out.push_str("import ");
                let names: Vec<String> = path.iter().take(3).map(|n| n.print(self.d)).collect();
                let names = if names.is_empty() {
                    vec![self.d.name.to_string()]
                } else {
                    names
                };
                self.out.push_str(&names.join("."));
                self.out.push(';');
            }
            Item::Def(name, params, body) => {
                let _ = write!(self.out, "def {}(", name.print(self.d));
                for (i, (n, ty)) in params.iter().take(3).enumerate() {
                    if i > 0 {
                        self.out.push_str(", ");
                    }
                    let n = n.print(self.d);
                    self.out.push_str(&n);
                    if let Some(t) = ty {
                        let _ = write!(self.out, ": {}", t.print(self.d));
                    }
                }
                self.out.push_str(") ");
                self.block(body, 1, true);
            }
            Item::Stmt(s) => self.stmt(s, 0),
            Item::Comment(line) => {
                if *line {
                    self.out.push_str("// a comment\n");
                } else {
                    self.out.push_str("/* a\ncomment */");
                }
            }
        }
        self.out.push_str(self.sep);
    }

    fn block(&mut self, b: &Block, depth: usize, force_braces: bool) {
        if !force_braces && !b.braced && b.stmts.len() == 1 && depth < MAX_DEPTH {
            self.stmt(&b.stmts[0], depth);
            return;
        }
        self.out.push('{');
        self.out.push_str(self.sep);
        if depth < MAX_DEPTH {
            for s in &b.stmts {
                self.stmt(s, depth);
                self.out.push_str(self.sep);
            }
        }
        self.out.push('}');
    }

    fn stmt(&mut self, s: &Stmt, depth: usize) {
        if depth >= MAX_DEPTH {
            self.out.push_str("skip;");
            return;
        }
        match s {
            Stmt::Call(n, args) => {
                let n = n.print(self.d);
                self.out.push_str(&n);
                self.args(args);
                self.out.push(';');
            }
            Stmt::While(c, b) => {
                self.out.push_str("while (");
                self.cond(c, depth + 1);
                self.out.push_str(") ");
                self.block(b, depth + 1, false);
            }
            Stmt::If(arms, otherwise) => {
                if arms.is_empty() {
                    self.out.push_str("if (true) skip;");
                    return;
                }
                for (i, (c, b)) in arms.iter().take(4).enumerate() {
                    self.out
                        .push_str(if i == 0 { "if (" } else { " else if (" });
                    self.cond(c, depth + 1);
                    self.out.push_str(") ");
                    // A bare body before `else` would take the `else` itself: brace it.
                    self.block(b, depth + 1, true);
                }
                if let Some(b) = otherwise {
                    self.out.push_str(" else ");
                    self.block(b, depth + 1, false);
                }
            }
            Stmt::Skip => self.out.push_str("skip;"),
            Stmt::Return => self.out.push_str("return;"),
            Stmt::Hole(None) => self.out.push_str("??;"),
            Stmt::Hole(Some(n)) => {
                let n = n.print(self.d);
                let _ = write!(self.out, "??{n};");
            }
            Stmt::Annotated(anns, s) => {
                for (pre, c) in anns.iter().take(2) {
                    self.out.push_str(if *pre { "@pre(" } else { "@post(" });
                    self.cond(c, depth + 1);
                    self.out.push_str(") ");
                }
                self.stmt(s, depth + 1);
            }
        }
    }

    fn cond(&mut self, c: &Cond, depth: usize) {
        if depth >= MAX_DEPTH {
            self.out.push_str("true");
            return;
        }
        match c {
            Cond::Bool(b) => self.out.push_str(if *b { "true" } else { "false" }),
            Cond::Call(n, args) => {
                let n = n.print(self.d);
                self.out.push_str(&n);
                self.args(args);
            }
            Cond::Not(c) => {
                self.out.push_str("not ");
                self.operand(c, depth + 1);
            }
            Cond::And(cs) | Cond::Or(cs) => {
                let op = if matches!(c, Cond::And(_)) {
                    " and "
                } else {
                    " or "
                };
                if cs.is_empty() {
                    self.out.push_str("true");
                }
                for (i, x) in cs.iter().take(5).enumerate() {
                    if i > 0 {
                        self.out.push_str(op);
                    }
                    self.operand(x, depth + 1);
                }
            }
            Cond::Paren(c) => {
                self.out.push('(');
                self.cond(c, depth + 1);
                self.out.push(')');
            }
        }
    }

    /// An operand of `not`/`and`/`or`: parenthesized unless it is atomic.
    fn operand(&mut self, c: &Cond, depth: usize) {
        if matches!(c, Cond::Bool(_) | Cond::Call(..) | Cond::Paren(_)) {
            self.cond(c, depth);
        } else {
            self.out.push('(');
            self.cond(c, depth);
            self.out.push(')');
        }
    }
}
