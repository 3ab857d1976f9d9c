//! What the checker reports: one error type, each variant with its code, label and hint.

use super::MAX_CALL_DEPTH;
use crate::diag::{Diagnostic, IntoDiagnostic};
use crate::ir::MAX_ARGS;
use crate::span::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    Statement,
    Condition,
}

#[derive(Clone, Debug, thiserror::Error)]
pub enum CheckError {
    #[error("unknown name")]
    UnknownCallable {
        name: String,
        span: Span,
        place: Place,
        suggestion: Option<String>,
    },
    #[error("unknown object")]
    UnknownObject {
        name: String,
        span: Span,
        suggestion: Option<String>,
        objects: Vec<String>,
    },
    #[error("unknown type")]
    UnknownType {
        name: String,
        span: Span,
        suggestion: Option<String>,
    },
    #[error("duplicate definition")]
    Duplicate {
        what: &'static str,
        name: String,
        span: Span,
        first: Span,
    },
    #[error("recursion")]
    Recursion { chain: Vec<String>, span: Span },
    #[error("no domain")]
    NoDomain { span: Span },
    #[error("declaration outside a domain module")]
    DeclOutsideDomain { span: Span },
    #[error("statement in a library module")]
    StmtInLibrary { module: String, span: Span },
    #[error("call chain too deep")]
    CallTooDeep { name: String, span: Span },
    #[error("missing parameter type")]
    MissingParamType {
        name: String,
        span: Span,
        types: Vec<String>,
    },
    #[error("wrong number of arguments")]
    Arity {
        what: &'static str,
        name: String,
        expected: usize,
        found: usize,
        span: Span,
        decl: Span,
    },
    #[error("wrong object type")]
    WrongType {
        arg: String,
        expected: String,
        found: String,
        callee: String,
        span: Span,
        /// `arg` is a parameter of the procedure being checked.
        is_param: bool,
        /// The expected type is below the found one (a parameter declared too wide).
        wider: bool,
        /// The objects the callee accepts there.
        accepted: Vec<String>,
    },
    #[error("two domains")]
    TwoDomains {
        first: &'static str,
        second: &'static str,
        span: Span,
    },
    #[error("cyclic type hierarchy")]
    TypeCycle { chain: Vec<String>, span: Span },
    #[error("not a predicate")]
    NotAPredicate {
        name: String,
        what: &'static str,
        span: Span,
    },
    #[error("not a statement")]
    NotAStatement { name: String, span: Span },
    #[error("bad annotation")]
    BadAnnotation { span: Span },
    #[error("declared but not implemented")]
    NotImplemented {
        what: &'static str,
        name: String,
        domain: &'static str,
        span: Span,
    },
    #[error("hole outside a sketch")]
    HoleOutsideSketch { span: Span },
    #[error("too many parameters")]
    TooManyParams { span: Span },
    #[error("unknown domain")]
    UnknownDomain { name: String, span: Span },
    #[error("unreachable statement")]
    Unreachable { span: Span, ret: Span },
}

fn quote_list(items: &[String]) -> String {
    items
        .iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl IntoDiagnostic for CheckError {
    fn into_diagnostic(self) -> Diagnostic {
        use CheckError::*;
        match self {
            UnknownCallable {
                name,
                span,
                place,
                suggestion,
            } => {
                let (code, what) = match place {
                    Place::Statement => ("E0101", "skill or procedure"),
                    Place::Condition => ("E0102", "predicate"),
                };
                Diagnostic::error(code, format!("unknown {what} `{name}`"))
                    .with_label(span, format!("no {what} is called `{name}`"))
                    .maybe_hint(suggestion.map(|s| format!("did you mean `{s}`?")))
            }
            UnknownObject {
                name,
                span,
                suggestion,
                objects,
            } => {
                let d = Diagnostic::error("E0103", format!("unknown object `{name}`"))
                    .with_label(span, "not an object of the domain nor a parameter");
                match suggestion {
                    Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                    None if !objects.is_empty() => {
                        d.with_hint(format!("the objects are {}", quote_list(&objects)))
                    }
                    None => d,
                }
            }
            UnknownType {
                name,
                span,
                suggestion,
            } => Diagnostic::error("E0104", format!("unknown type `{name}`"))
                .with_label(span, "no such object type")
                .maybe_hint(suggestion.map(|s| format!("did you mean `{s}`?"))),
            Duplicate {
                what,
                name,
                span,
                first,
            } => Diagnostic::error(
                "E0107",
                format!("{what} `{name}` is defined more than once"),
            )
            .with_label(span, "defined again here")
            .with_secondary(first, "first defined here")
            .with_hint("rename one of them"),
            Recursion { chain, span } => Diagnostic::error(
                "E0108",
                format!(
                    "procedure `{}` is recursive",
                    chain.first().cloned().unwrap_or_default()
                ),
            )
            .with_label(span, "this call leads back to the procedure it stands in")
            .with_note(format!("call chain: {}", chain.join(" -> ")))
            .with_hint("procedures are macros over skills and cannot recurse; use a `while` loop"),
            NoDomain { span } => Diagnostic::error("E0109", "no domain is in scope")
                .with_label(span, "this needs the skills and predicates of a domain")
                .with_hint(format!(
                    "pass `--env {}` or start the file with `import {};`",
                    crate::resolve::domains()
                        .first()
                        .map_or("karel", |d| d.name),
                    crate::resolve::domains()
                        .first()
                        .map_or("karel", |d| d.name)
                )),
            DeclOutsideDomain { span } => Diagnostic::error(
                "E0111",
                "types, objects, predicates and skills are declared only in domain modules",
            )
            .with_label(span, "declaration in a file without `domain NAME;`")
            .with_hint("write procedures with `def`; the host provides skills and predicates"),
            StmtInLibrary { module, span } => Diagnostic::error(
                "E0112",
                format!("library module `{module}` has top-level statements"),
            )
            .with_label(span, "a statement outside any procedure")
            .with_hint("a library module may only define procedures; wrap this in a `def`"),
            CallTooDeep { name, span } => Diagnostic::error(
                "E0113",
                format!("procedure calls nest more than {MAX_CALL_DEPTH} deep"),
            )
            .with_label(
                span,
                format!("`{name}` starts a call chain that is too deep"),
            )
            .with_hint("flatten the chain of procedures"),
            MissingParamType { name, span, types } => {
                Diagnostic::error("E0115", format!("parameter `{name}` has no type"))
                    .with_label(span, "write `name: type`")
                    .with_hint(if types.is_empty() {
                        "parameters are objects of a type of the domain".to_string()
                    } else {
                        format!("the object types are {}", quote_list(&types))
                    })
            }
            Arity {
                what,
                name,
                expected,
                found,
                span,
                decl,
            } => Diagnostic::error(
                "E0201",
                format!(
                    "{what} `{name}` takes {expected} argument{}, but {found} {} given",
                    if expected == 1 { "" } else { "s" },
                    if found == 1 { "was" } else { "were" }
                ),
            )
            .with_label(span, format!("expected {expected}, found {found}"))
            .with_secondary(decl, "declared here"),
            WrongType {
                arg,
                expected,
                found,
                callee,
                span,
                is_param,
                wider,
                accepted,
            } => {
                let hint = if is_param && wider {
                    format!("`{arg}` may be any `{found}`, and not every `{found}` is a `{expected}`: declare the parameter as `{arg}: {expected}`")
                } else if accepted.is_empty() {
                    format!("pass an object of type `{expected}`")
                } else {
                    format!(
                        "pass an object of type `{expected}`: {}",
                        quote_list(&accepted)
                    )
                };
                Diagnostic::error("E0202", format!("`{callee}` expects an object of type `{expected}`, but `{arg}` is of type `{found}`"))
                    .with_label(span, format!("of type `{found}`, not `{expected}`"))
                    .with_hint(hint)
            }
            TwoDomains {
                first,
                second,
                span,
            } => Diagnostic::error(
                "E0119",
                format!("the program brings in two domains, `{first}` and `{second}`"),
            )
            .with_label(
                span,
                format!("this brings in `{second}`, but the program already runs in `{first}`"),
            )
            .with_hint(
                "a program runs in one domain: import only one, and pass the same one with `--env`",
            ),
            TypeCycle { chain, span } => Diagnostic::error(
                "E0118",
                format!(
                    "type `{}` is its own supertype",
                    chain.first().cloned().unwrap_or_default()
                ),
            )
            .with_label(span, "this supertype leads back to the type being declared")
            .with_note(format!("supertypes: {}", chain.join(" : ")))
            .with_hint("object types form a tree: remove one of the `: supertype` links"),
            NotAPredicate { name, what, span } => {
                Diagnostic::error("E0203", format!("{what} `{name}` used as a condition"))
                    .with_label(span, format!("a {what} acts; it has no truth value"))
                    .with_hint("conditions are predicates, `not`, `and`, `or`")
            }
            NotAStatement { name, span } => {
                Diagnostic::error("E0204", format!("predicate `{name}` used as a statement"))
                    .with_label(span, "a predicate only observes the state")
                    .with_hint(format!(
                        "use it in a condition: `if ({name}(...)) {{ ... }}`"
                    ))
            }
            BadAnnotation { span } => Diagnostic::error(
                "E0207",
                "an annotation must be `true`, `false` or a conjunction of predicate literals",
            )
            .with_label(span, "not a conjunction of literals")
            .with_hint(
                "write literals joined by `and`, such as `frontIsClear() and not present(marker)`",
            ),
            NotImplemented {
                what,
                name,
                domain,
                span,
            } => Diagnostic::error(
                "E0208",
                format!(
                    "{what} `{name}` is declared but the `{domain}` host does not implement it"
                ),
            )
            .with_label(span, "no implementation")
            .with_hint("declare only what the host provides"),
            HoleOutsideSketch { span } => {
                Diagnostic::error("E0210", "a hole `??` can only stand in a sketch")
                    .with_label(span, "hole in a program")
                    .with_hint("fill the hole, or pass the file to `regusc synth --sketch`")
            }
            TooManyParams { span } => Diagnostic::error(
                "E0211",
                format!("more than {MAX_ARGS} parameters or arguments"),
            )
            .with_label(span, "too many")
            .with_hint("split the procedure"),
            Unreachable { span, ret } => Diagnostic::warning("W0101", "unreachable statement")
                .with_label(span, "this never runs")
                .with_secondary(ret, "because this `return` comes first")
                .with_hint("remove it, or move the `return`"),
            UnknownDomain { name, span } => {
                Diagnostic::error("E0117", format!("unknown domain `{name}`"))
                    .with_label(span, "this build of regusc has no such domain")
                    .with_hint(format!(
                        "the domains are {}",
                        quote_list(
                            &crate::resolve::domains()
                                .iter()
                                .map(|d| d.name.to_string())
                                .collect::<Vec<_>>()
                        )
                    ))
            }
        }
    }
}
