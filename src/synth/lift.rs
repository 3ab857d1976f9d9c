//! Lifting a solved program to a library procedure (paper Sec. 4.5, curriculum synthesis): its
//! statements become the body of `def name(param: type)`, and every use of one object becomes the
//! parameter — in calls, conditions and the `@pre`/`@post` annotations — so that later tasks call it
//! on other objects of the type (`get(key)`, `get(door)`), checked by the type checker.

use crate::ast::{Block, Call, Cond, CondKind, Def, Ident, Item, Module, Param, Stmt, StmtKind};
use crate::span::FileId;

/// What to lift, and as what.
#[derive(Clone, Debug)]
pub struct Lift<'a> {
    /// The procedure's name.
    pub name: &'a str,
    /// The object that becomes the parameter (`goal`).
    pub object: &'a str,
    /// The parameter's name and type (`o`, `target`).
    pub param: &'a str,
    pub ty: &'a str,
    /// A predicate of the parameter that ends the procedure (`present`): after every call in the
    /// body but the last, `if (present(o)) { return; }`. In a task whose run ends once
    /// `present(goal)` holds, the solution never acts past that point; the check keeps the lifted
    /// skill to the same behaviour on other objects (`get(key)` stops facing the key, where the
    /// solution would have walked on, never having had to stop).
    pub until: Option<&'a str>,
}

/// `source` (a program: imports and statements) as a module that defines the lifted procedure,
/// keeping its imports and annotations; `Err` with a message when it does not parse or has
/// procedures of its own.
pub fn lift(source: &str, how: &Lift<'_>) -> Result<String, String> {
    let (module, errors) = crate::syntax::parse(source, FileId(0));
    if let Some(e) = errors.first() {
        return Err(format!("the program does not parse: {e}"));
    }
    let mut items = Vec::new();
    let mut body = Vec::new();
    for item in module.items {
        match item {
            Item::Stmt(mut s) => {
                rename_stmt(&mut s, how.object, how.param);
                body.push(s);
            }
            Item::Def(d) => return Err(format!("the program defines `{}`", d.name.name)),
            other => items.push(other),
        }
    }
    let span = module.span;
    if let Some(pred) = how.until {
        let check = Stmt {
            annotations: Vec::new(),
            kind: StmtKind::If {
                arms: vec![(
                    Cond {
                        kind: CondKind::Pred(Call {
                            name: Ident::new(pred, span),
                            args: vec![Ident::new(how.param, span)],
                            span,
                        }),
                        span,
                    },
                    Block {
                        stmts: vec![Stmt {
                            annotations: Vec::new(),
                            kind: StmtKind::Return,
                            span,
                        }],
                        span,
                        braced: true,
                    },
                )],
                otherwise: None,
            },
            span,
        };
        stop_after_calls(&mut body, &check, true);
    }
    items.push(Item::Def(Def {
        name: Ident::new(how.name, span),
        params: vec![Param {
            name: Ident::new(how.param, span),
            ty: Some(Ident::new(how.ty, span)),
            span,
        }],
        body: Block {
            stmts: body,
            span,
            braced: true,
        },
        span,
    }));
    let lifted = Module {
        items,
        comments: Vec::new(),
        span,
    };
    Ok(crate::fmt::format_module(&lifted, source))
}

/// `check` after every call in `stmts`, at every depth; not after the last statement of the
/// procedure's body (`last`), where the procedure ends anyway.
fn stop_after_calls(stmts: &mut Vec<Stmt>, check: &Stmt, last: bool) {
    let old = std::mem::take(stmts);
    let n = old.len();
    for (i, mut s) in old.into_iter().enumerate() {
        let is_call = matches!(s.kind, StmtKind::Call(_));
        match &mut s.kind {
            StmtKind::While { body, .. } => stop_after_calls(&mut body.stmts, check, false),
            StmtKind::If { arms, otherwise } => {
                let ends = last && i + 1 == n;
                for (_, b) in arms {
                    stop_after_calls(&mut b.stmts, check, ends);
                }
                if let Some(b) = otherwise {
                    stop_after_calls(&mut b.stmts, check, ends);
                }
            }
            _ => {}
        }
        stmts.push(s);
        if is_call && !(last && i + 1 == n) {
            stmts.push(check.clone());
        }
    }
}

fn rename_stmt(s: &mut Stmt, object: &str, param: &str) {
    for a in &mut s.annotations {
        rename_cond(&mut a.cond, object, param);
    }
    match &mut s.kind {
        StmtKind::While { cond, body } => {
            rename_cond(cond, object, param);
            rename_block(body, object, param);
        }
        StmtKind::If { arms, otherwise } => {
            for (c, b) in arms {
                rename_cond(c, object, param);
                rename_block(b, object, param);
            }
            if let Some(b) = otherwise {
                rename_block(b, object, param);
            }
        }
        StmtKind::Call(call) => rename_args(&mut call.args, object, param),
        StmtKind::Skip | StmtKind::Return | StmtKind::Hole(_) => {}
    }
}

fn rename_block(b: &mut Block, object: &str, param: &str) {
    for s in &mut b.stmts {
        rename_stmt(s, object, param);
    }
}

fn rename_cond(c: &mut Cond, object: &str, param: &str) {
    match &mut c.kind {
        CondKind::Pred(call) => rename_args(&mut call.args, object, param),
        CondKind::Not(inner) => rename_cond(inner, object, param),
        CondKind::And(cs) | CondKind::Or(cs) => {
            for c in cs {
                rename_cond(c, object, param);
            }
        }
        CondKind::Bool(_) => {}
    }
}

fn rename_args(args: &mut [Ident], object: &str, param: &str) {
    for a in args {
        if a.name == object {
            a.name = param.to_string();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PROGRAM: &str = "import minigrid;\n\n// found by synth\nwhile (not onRight(goal)) {\n    @pre(not present(goal) and frontIsClear())\n    @post(true)\n    move();\n}\nturnRight();\nwhile (not present(goal)) {\n    move();\n}\n";

    #[test]
    fn the_object_becomes_a_typed_parameter_everywhere() {
        let lifted = lift(
            PROGRAM,
            &Lift {
                name: "get",
                object: "goal",
                param: "o",
                ty: "target",
                until: None,
            },
        )
        .expect("lifts");
        assert_eq!(
            lifted,
            "import minigrid;\n\ndef get(o: target) {\n    while (not onRight(o)) {\n        @pre(not present(o) and frontIsClear())\n        @post(true)\n        move();\n    }\n    turnRight();\n    while (not present(o)) {\n        move();\n    }\n}\n"
        );
        // And it checks, with `get(key)` a well-typed call of it.
        let mut s = crate::session::Session::with_env("minigrid");
        let id = s.add_source("lib.regus", format!("{lifted}\nget(key);\n"));
        let c = s.compile(id);
        assert!(
            c.diagnostics.is_empty(),
            "{}",
            s.render(&c.diagnostics, crate::diag::ColorChoice::Never)
        );
    }

    #[test]
    fn programs_with_procedures_or_errors_are_refused() {
        let how = Lift {
            name: "get",
            object: "goal",
            param: "o",
            ty: "target",
            until: None,
        };
        assert!(lift("def f() { move(); }\nf();\n", &how).is_err());
        assert!(lift("while (", &how).is_err());
    }

    #[test]
    fn until_stops_the_procedure_after_every_call_but_the_last() {
        let lifted = lift(
            "import minigrid;\nwhile (not onRight(goal)) {\n    if (frontIsClear()) {\n        move();\n    } else {\n        turnLeft();\n    }\n}\nturnRight();\nif (frontIsClear()) {\n    move();\n}\n",
            &Lift {
                name: "get",
                object: "goal",
                param: "o",
                ty: "target",
                until: Some("present"),
            },
        )
        .expect("lifts");
        let check = "if (present(o)) {\n";
        // Two calls in the loop, `turnRight`, and none after the `move` that ends the body.
        assert_eq!(lifted.matches(check).count(), 3, "{lifted}");
        assert!(
            lifted.contains("    turnRight();\n    if (present(o)) {\n        return;\n    }\n    if (frontIsClear()) {\n        move();\n    }\n}\n"),
            "{lifted}"
        );
        let mut s = crate::session::Session::with_env("minigrid");
        let id = s.add_source("lib.regus", format!("{lifted}\nget(key);\n"));
        let c = s.compile(id);
        assert!(c.diagnostics.is_empty(), "{lifted}");
    }
}
