//! What the checker learned about names, for tools (the language server's hover, go to definition
//! and completion): every definition it put in scope, and what each checked name refers to. The
//! checker fills this in as it resolves names, so tools never resolve names a second way.

use crate::span::{FileId, Span};

/// What a name defines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DefKind {
    Type,
    Object,
    Predicate,
    Skill,
    Procedure,
    Parameter,
}

impl DefKind {
    /// The keyword that declares it (`pred`, `skill`, `def`, ...); empty for a parameter.
    pub fn keyword(self) -> &'static str {
        match self {
            DefKind::Type => "type",
            DefKind::Object => "object",
            DefKind::Predicate => "pred",
            DefKind::Skill => "skill",
            DefKind::Procedure => "def",
            DefKind::Parameter => "",
        }
    }
}

/// One definition the checker put in scope.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Definition {
    pub kind: DefKind,
    pub name: String,
    /// The name where it is defined.
    pub span: Span,
    /// The whole declaration (`skill pickUp(o: marker);`, a `def` with its body, `o: marker`).
    pub decl: Span,
    /// Parameters of a predicate, skill or procedure: name and type as written (the type is empty
    /// when the source gives none).
    pub params: Vec<(String, String)>,
    /// The type of an object or a parameter.
    pub ty: Option<String>,
}

impl Definition {
    /// The declaration's head as source: `skill pickUp(o: marker)`, `object marker: marker`,
    /// `def clean(o: marker)`, `o: marker`.
    pub fn signature(&self) -> String {
        let params = || {
            self.params
                .iter()
                .map(|(n, t)| {
                    if t.is_empty() {
                        n.clone()
                    } else {
                        format!("{n}: {t}")
                    }
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self.kind {
            DefKind::Type => format!("type {}", self.name),
            DefKind::Object => format!(
                "object {}: {}",
                self.name,
                self.ty.as_deref().unwrap_or_default()
            ),
            DefKind::Predicate | DefKind::Skill | DefKind::Procedure => {
                format!("{} {}({})", self.kind.keyword(), self.name, params())
            }
            DefKind::Parameter => match self.ty.as_deref() {
                Some(t) if !t.is_empty() => format!("{}: {t}", self.name),
                _ => self.name.clone(),
            },
        }
    }
}

/// Every definition in scope and every resolved use of a name, in the order the checker met them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Names {
    pub defs: Vec<Definition>,
    /// `(where the name is used, index into defs)`; names that resolve to nothing are not here.
    pub refs: Vec<(Span, usize)>,
}

impl Names {
    /// What the name at a byte offset of a file refers to: a use, or a definition's own name.
    pub fn at(&self, file: FileId, offset: usize) -> Option<&Definition> {
        // A cursor just after a name is still on it (`move|();`).
        let covers = |s: &Span| {
            s.file == file && !s.is_empty() && (s.start as usize..=s.end as usize).contains(&offset)
        };
        self.refs
            .iter()
            .find(|(s, _)| covers(s))
            .and_then(|(_, d)| self.defs.get(*d))
            .or_else(|| self.defs.iter().find(|d| covers(&d.span)))
    }

    /// The definitions of one kind, in the order they were declared.
    pub fn of_kind(&self, kind: DefKind) -> impl Iterator<Item = &Definition> {
        self.defs.iter().filter(move |d| d.kind == kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::Session;

    #[test]
    fn uses_resolve_to_their_definitions() {
        let src = "import karel;\ndef f(o: marker) { pickUp(o); }\nwhile (not present(marker)) f(marker);\n";
        let mut s = Session::new();
        let file = s.add_source("t.regus", src);
        let c = s.compile(file);
        assert!(c.diagnostics.is_empty(), "{:?}", c.diagnostics);
        let at = |needle: &str, skip: usize| {
            let off = src.match_indices(needle).nth(skip).map(|(i, _)| i);
            c.names.at(file, off.unwrap_or(usize::MAX))
        };
        let sig = |d: Option<&Definition>| d.map(Definition::signature);
        assert_eq!(
            sig(at("pickUp", 0)).as_deref(),
            Some("skill pickUp(o: marker)")
        );
        assert_eq!(
            sig(at("present", 0)).as_deref(),
            Some("pred present(o: marker)")
        );
        assert_eq!(sig(at("f(marker)", 0)).as_deref(), Some("def f(o: marker)"));
        // The definition's own name, and a parameter's use inside the body.
        assert_eq!(
            at("f(o", 0).map(|d| d.span),
            at("f(marker)", 0).map(|d| d.span)
        );
        let param = at("o)", 0).expect("parameter");
        assert_eq!(
            (param.kind, param.signature().as_str()),
            (DefKind::Parameter, "o: marker")
        );
        assert_eq!(param.span.start as usize, src.find("o:").unwrap_or(0));
        assert_eq!(
            sig(at("marker);", 0)).as_deref(),
            Some("object marker: marker")
        );
        // The type in a parameter list, declared in the domain module.
        let ty = at("marker)", 0).expect("type");
        assert_eq!(ty.kind, DefKind::Type);
        assert_ne!(ty.span.file, file);
        assert!(at("while", 0).is_none());
        assert_eq!(c.names.of_kind(DefKind::Skill).count(), 5);
    }

    #[test]
    fn names_are_recorded_despite_errors() {
        let src = "import karel;\nturnleft();\nmove(marker);\n";
        let mut s = Session::new();
        let file = s.add_source("t.regus", src);
        let c = s.compile(file);
        assert!(c.program.is_none());
        assert!(c.names.at(file, 15).is_none());
        let mv = c.names.at(file, src.find("move").unwrap_or(0));
        assert_eq!(mv.map(|d| d.kind), Some(DefKind::Skill));
    }
}
