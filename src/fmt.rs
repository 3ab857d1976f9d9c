//! The printer: any syntax tree back to source, in one canonical layout.
//!
//! Four-space indentation, braces on every body, `} else {` on one line, one statement per line,
//! no `;` after blocks, minimal parentheses in conditions, single spaces around `and`/`or`. Comments
//! are kept: a comment on its own line stays on its own line before what follows it, a comment after
//! code on the same line stays there. Single blank lines between statements are kept; a blank line
//! surrounds every `def`. Formatting is idempotent: `format(format(x)) == format(x)`.

use crate::ast::*;

struct Printer<'a> {
    src: &'a str,
    comments: &'a [Comment],
    next: usize,
    out: String,
    indent: usize,
    /// Source offset of the end of the last thing printed (for blank-line detection).
    last_end: usize,
    /// Nothing printed yet in the current block (no blank line at its top).
    at_block_start: bool,
}

/// Format a parsed module. `src` is the text it was parsed from (for comments and blank lines).
pub fn format_module(m: &Module, src: &str) -> String {
    let mut p = Printer {
        src,
        comments: &m.comments,
        next: 0,
        out: String::new(),
        indent: 0,
        last_end: 0,
        at_block_start: true,
    };
    let mut prev_was_def = false;
    for item in &m.items {
        let is_def = matches!(item, Item::Def(_));
        let start = item_start(item);
        p.leading(start, !p.at_block_start && (is_def || prev_was_def));
        p.item(item);
        prev_was_def = is_def;
    }
    p.leading(src.len(), false);
    let mut out = p.out;
    while out.ends_with("\n\n") {
        out.pop();
    }
    if !out.is_empty() && !out.ends_with('\n') {
        out.push('\n');
    }
    out
}

/// Parse and format source text; `None` if it has syntax errors (nothing is formatted then).
pub fn format_source(src: &str) -> Option<String> {
    let (m, errs) = crate::syntax::parse(src, crate::span::FileId(0));
    errs.is_empty().then(|| format_module(&m, src))
}

/// A condition in the canonical layout (`not present(marker) and frontIsClear()`).
pub fn format_cond(c: &Cond) -> String {
    let mut p = Printer {
        src: "",
        comments: &[],
        next: 0,
        out: String::new(),
        indent: 0,
        last_end: 0,
        at_block_start: true,
    };
    p.cond(c, 0);
    p.out
}

fn item_start(item: &Item) -> usize {
    match item {
        Item::Stmt(s) => stmt_start(s),
        other => other.span().start as usize,
    }
}

fn stmt_start(s: &Stmt) -> usize {
    s.annotations
        .first()
        .map_or(s.span.start, |a| a.span.start.min(s.span.start)) as usize
}

impl Printer<'_> {
    fn blank_between(&self, from: usize, to: usize) -> bool {
        self.src
            .get(from.min(to)..to)
            .is_some_and(|gap| gap.matches('\n').count() >= 2)
    }

    fn write_indent(&mut self) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
    }

    fn newline(&mut self) {
        self.out.push('\n');
    }

    fn blank(&mut self) {
        if !self.out.is_empty() && !self.out.ends_with("\n\n") && !self.out.ends_with("{\n") {
            self.out.push('\n');
        }
    }

    /// Print the comments that come before `pos`, each on its own line, and prepare a line for what
    /// starts at `pos` (keeping one blank line where the source had one, or where `force_blank`).
    fn leading(&mut self, pos: usize, force_blank: bool) {
        let mut first = true;
        while let Some(c) = self.comments.get(self.next) {
            if c.span.start as usize >= pos {
                break;
            }
            let start = c.span.start as usize;
            if !self.at_block_start
                && ((first && force_blank) || self.blank_between(self.last_end, start))
            {
                self.blank();
            }
            first = false;
            self.write_indent();
            self.out.push_str(&c.text);
            self.newline();
            self.last_end = c.span.end as usize;
            self.next += 1;
            self.at_block_start = false;
        }
        if !self.at_block_start
            && pos < self.src.len()
            && ((first && force_blank) || self.blank_between(self.last_end, pos))
        {
            self.blank();
        }
    }

    /// Append the comment that follows `after` on the same source line, if there is one.
    fn trailing(&mut self, after: usize) {
        if let Some(c) = self.comments.get(self.next) {
            let start = c.span.start as usize;
            if start >= after {
                let gap = self.src.get(after..start).unwrap_or("\n");
                if !gap.contains('\n') && !c.text.contains('\n') {
                    self.out.push(' ');
                    self.out.push_str(&c.text);
                    self.last_end = c.span.end as usize;
                    self.next += 1;
                }
            }
        }
    }

    fn end_line(&mut self, end: usize) {
        self.last_end = self.last_end.max(end);
        self.trailing(end);
        self.newline();
        self.at_block_start = false;
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Stmt(s) => return self.stmt(s),
            Item::Def(d) => {
                self.write_indent();
                self.out.push_str("def ");
                self.out.push_str(&d.name.name);
                self.params(&d.params);
                self.out.push(' ');
                self.block(&d.body);
                return self.end_line(d.span.end as usize);
            }
            _ => {}
        }
        self.write_indent();
        match item {
            Item::Import(i) => {
                self.out.push_str("import ");
                self.out.push_str(&i.dotted());
                self.out.push(';');
            }
            Item::Domain(n, _) => {
                self.out.push_str("domain ");
                self.out.push_str(&n.name);
                self.out.push(';');
            }
            Item::Type {
                name, supertype, ..
            } => {
                self.out.push_str("type ");
                self.out.push_str(&name.name);
                if let Some(sup) = supertype {
                    self.out.push_str(": ");
                    self.out.push_str(&sup.name);
                }
                self.out.push(';');
            }
            Item::Object { name, ty, .. } => {
                self.out
                    .push_str(&format!("object {}: {};", name.name, ty.name));
            }
            Item::Pred(sig) | Item::Skill(sig) => {
                self.out.push_str(if matches!(item, Item::Pred(_)) {
                    "pred "
                } else {
                    "skill "
                });
                self.out.push_str(&sig.name.name);
                self.params(&sig.params);
                self.out.push(';');
            }
            Item::Def(_) | Item::Stmt(_) => {}
        }
        self.end_line(item.span().end as usize);
    }

    fn params(&mut self, params: &[Param]) {
        self.out.push('(');
        for (i, p) in params.iter().enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            self.out.push_str(&p.name.name);
            if let Some(t) = &p.ty {
                self.out.push_str(": ");
                self.out.push_str(&t.name);
            }
        }
        self.out.push(')');
    }

    fn stmt(&mut self, s: &Stmt) {
        for a in &s.annotations {
            self.leading(a.span.start as usize, false);
            self.write_indent();
            self.out.push('@');
            self.out.push_str(a.kind.keyword());
            self.out.push('(');
            self.cond(&a.cond, 0);
            self.out.push(')');
            self.end_line(a.span.end as usize);
        }
        self.leading(s.span.start as usize, false);
        self.write_indent();
        match &s.kind {
            StmtKind::While { cond, body } => {
                self.out.push_str("while (");
                self.cond(cond, 0);
                self.out.push_str(") ");
                self.block(body);
            }
            StmtKind::If { arms, otherwise } => {
                for (i, (c, b)) in arms.iter().enumerate() {
                    self.out
                        .push_str(if i == 0 { "if (" } else { " else if (" });
                    self.cond(c, 0);
                    self.out.push_str(") ");
                    self.block(b);
                }
                if let Some(b) = otherwise {
                    self.out.push_str(" else ");
                    self.block(b);
                }
            }
            StmtKind::Call(c) => {
                self.call(c);
                self.out.push(';');
            }
            StmtKind::Skip => self.out.push_str("skip;"),
            StmtKind::Return => self.out.push_str("return;"),
            StmtKind::Hole(name) => {
                self.out.push_str("??");
                if let Some(n) = name {
                    self.out.push_str(&n.name);
                }
            }
        }
        self.end_line(s.span.end as usize);
    }

    fn block(&mut self, b: &Block) {
        let end = b.span.end as usize;
        let has_comments = self
            .comments
            .get(self.next)
            .is_some_and(|c| (c.span.start as usize) < end);
        if b.stmts.is_empty() && !has_comments {
            self.out.push_str("{}");
            self.last_end = end;
            return;
        }
        self.out.push('{');
        if b.braced {
            self.trailing(b.span.start as usize + 1);
            self.last_end = b.span.start as usize + 1;
        }
        self.newline();
        self.indent += 1;
        self.at_block_start = true;
        for s in &b.stmts {
            self.stmt(s);
        }
        // Comments before the closing brace.
        let close = if b.braced { end.saturating_sub(1) } else { end };
        self.leading(close, false);
        self.indent -= 1;
        self.write_indent();
        self.out.push('}');
        self.last_end = end;
        self.at_block_start = false;
    }

    fn call(&mut self, c: &Call) {
        self.out.push_str(&c.name.name);
        self.out.push('(');
        for (i, a) in c.args.iter().enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            self.out.push_str(&a.name);
        }
        self.out.push(')');
    }

    /// Print a condition; `min` is the binding strength its context requires (0 any, 1 `or`
    /// operand, 2 `and` operand, 3 `not` operand).
    fn cond(&mut self, c: &Cond, min: u8) {
        let own = match &c.kind {
            CondKind::Or(_) => 1,
            CondKind::And(_) => 2,
            _ => 3,
        };
        let paren = own < min;
        if paren {
            self.out.push('(');
        }
        match &c.kind {
            CondKind::Pred(call) => self.call(call),
            CondKind::Bool(b) => self.out.push_str(if *b { "true" } else { "false" }),
            CondKind::Not(inner) => {
                self.out.push_str("not ");
                self.cond(inner, 3);
            }
            CondKind::And(parts) | CondKind::Or(parts) => {
                let (op, m) = if own == 2 { (" and ", 2) } else { (" or ", 1) };
                for (i, p) in parts.iter().enumerate() {
                    if i > 0 {
                        self.out.push_str(op);
                    }
                    self.cond(p, m);
                }
            }
        }
        if paren {
            self.out.push(')');
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(src: &str) -> String {
        format_source(src).expect("parses")
    }

    #[test]
    fn canonical_and_idempotent() {
        let src = "// head\nimport karel;\n\nwhile (not present(marker)) {\n    while (not present(marker)) {\n        if (leftIsClear()) turnLeft(); // left\n        if (not frontIsClear()) turnRight();\n        move();\n    } pickUp(marker);\n}; pickUp(marker);\n/* tail */\n";
        let once = fmt(src);
        assert_eq!(
            once,
            "// head\nimport karel;\n\nwhile (not present(marker)) {\n    while (not present(marker)) {\n        if (leftIsClear()) {\n            turnLeft(); // left\n        }\n        if (not frontIsClear()) {\n            turnRight();\n        }\n        move();\n    }\n    pickUp(marker);\n}\npickUp(marker);\n/* tail */\n"
        );
        assert_eq!(fmt(&once), once);
    }

    #[test]
    fn parentheses_are_minimal() {
        let once = fmt("if ((a() or b()) and not (c() and d()) and (e())) skip;");
        assert_eq!(
            once,
            "if ((a() or b()) and not (c() and d()) and e()) {\n    skip;\n}\n"
        );
        assert_eq!(fmt(&once), once);
    }
}
