//! Names, arities, object types and procedure structure: from loaded modules to a runnable
//! [`Program`].
//!
//! **Architecture invariant:** checking never stops at the first problem; it returns every diagnostic
//! of the program in one pass, and a program is built only when there is no error.

use crate::ast::{self, CondKind, Item, StmtKind};
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};

mod error;
mod names;
use crate::domain::{DomainInfo, Id};
use crate::ir::{self, Arg, Args, Node, Program, MAX_ARGS};
use crate::resolve::{find_domain, LoadedModule};
use crate::span::Span;
pub use error::{CheckError, Place};
pub use names::{DefKind, Definition, Names};
use std::collections::HashMap;

/// Procedures may call each other at most this deep.
pub const MAX_CALL_DEPTH: usize = 16;

/// What to build.
#[derive(Clone, Copy, Debug, Default)]
pub struct CheckOptions {
    /// Accept `??` holes (for `synth --sketch`).
    pub sketch: bool,
    /// Keep `@pre`/`@post` in the program so that the interpreter checks them.
    pub keep_annotations: bool,
}

struct Sig {
    params: Vec<String>, // types
    host: Id,
    span: Span,
}

struct ProcInfo {
    params: Vec<(String, String)>,
    index: u32,
    span: Span,
}

enum Callable {
    Pred,
    Skill,
    Proc,
}

struct Scope {
    /// Object types: name → (span of the name, supertype once checked).
    types: HashMap<String, (Span, Option<String>)>,
    objects: HashMap<String, (String, Id, Span)>,
    preds: HashMap<String, Sig>,
    skills: HashMap<String, Sig>,
    procs: HashMap<String, ProcInfo>,
}

impl Scope {
    fn declarations(&self) -> ir::Declarations {
        let decls = |m: &HashMap<String, Sig>| {
            let mut v: Vec<ir::Decl> = m
                .iter()
                .map(|(name, s)| ir::Decl {
                    name: name.clone(),
                    host: s.host,
                    params: s.params.clone(),
                })
                .collect();
            v.sort_by_key(|d| d.host);
            v
        };
        let mut objects: Vec<(String, String, Id)> = self
            .objects
            .iter()
            .map(|(n, (t, h, _))| (n.clone(), t.clone(), *h))
            .collect();
        objects.sort();
        let mut supertypes: Vec<(String, String)> = self
            .types
            .iter()
            .filter_map(|(n, (_, sup))| sup.as_ref().map(|s| (n.clone(), s.clone())))
            .collect();
        supertypes.sort();
        ir::Declarations {
            predicates: decls(&self.preds),
            skills: decls(&self.skills),
            objects,
            supertypes,
        }
    }

    /// `sub <: sup`: equal, or `sup` is reached by following supertypes (which are acyclic once
    /// checked; the walk is bounded anyway).
    fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        let mut cur = sub;
        for _ in 0..=self.types.len() {
            if cur == sup {
                return true;
            }
            match self.types.get(cur).and_then(|(_, s)| s.as_deref()) {
                Some(next) => cur = next,
                None => return false,
            }
        }
        false
    }

    fn kind(&self, name: &str) -> Option<Callable> {
        if self.preds.contains_key(name) {
            Some(Callable::Pred)
        } else if self.skills.contains_key(name) {
            Some(Callable::Skill)
        } else if self.procs.contains_key(name) {
            Some(Callable::Proc)
        } else {
            None
        }
    }
}

struct Checker {
    errors: Vec<CheckError>,
    scope: Scope,
    opts: CheckOptions,
    domain: Option<&'static DomainInfo>,
    /// Parameters of the procedure being checked: name → (index, type).
    params: Vec<(String, String)>,
    /// Calls made by the procedure being checked: (callee index, span).
    calls: Vec<(u32, Span)>,
    names: Names,
    /// Definitions in scope by kind and name: index into `names.defs`.
    def_index: HashMap<(DefKind, String), usize>,
    /// `names.defs` index of each parameter of the procedure being checked.
    param_defs: Vec<usize>,
}

/// What checking produces.
pub struct Checked {
    /// Present only when there is no error.
    pub program: Option<Program>,
    pub diagnostics: Vec<Diagnostic>,
    /// What every name refers to (for tools), also when there are errors.
    pub names: Names,
}

/// Check loaded modules against a domain. `env` is the domain named by `--env`, if any.
pub fn check(
    modules: &[LoadedModule],
    env: Option<&'static DomainInfo>,
    opts: CheckOptions,
) -> Checked {
    let mut c = Checker {
        errors: Vec::new(),
        scope: Scope {
            types: HashMap::new(),
            objects: HashMap::new(),
            preds: HashMap::new(),
            skills: HashMap::new(),
            procs: HashMap::new(),
        },
        opts,
        domain: env,
        params: Vec::new(),
        calls: Vec::new(),
        names: Names::default(),
        def_index: HashMap::new(),
        param_defs: Vec::new(),
    };
    // 1. The domain: from --env and from the modules that declare one; they must agree.
    for m in modules {
        for item in &m.ast.items {
            if let Item::Domain(name, _) = item {
                match find_domain(&name.name) {
                    None => c.errors.push(CheckError::UnknownDomain {
                        name: name.name.clone(),
                        span: name.span,
                    }),
                    // A program runs in one domain: `--env` and every imported domain agree.
                    Some(d) => {
                        match c.domain {
                            Some(prev) if prev.name != d.name => {
                                // Point at the import that brings it in, if there is one.
                                let import = modules.iter().flat_map(|m| &m.ast.items).find_map(
                                    |i| match i {
                                        Item::Import(imp) if imp.dotted() == d.name => {
                                            Some(imp.path_span())
                                        }
                                        _ => None,
                                    },
                                );
                                c.errors.push(CheckError::TwoDomains {
                                    first: prev.name,
                                    second: d.name,
                                    span: import.unwrap_or(name.span),
                                })
                            }
                            _ => c.domain = Some(d),
                        }
                    }
                }
            }
        }
    }
    // 2. Declarations (only in domain modules), then procedure signatures from every module.
    for m in modules {
        let is_domain = m.ast.items.iter().any(|i| matches!(i, Item::Domain(..)));
        for item in &m.ast.items {
            match item {
                Item::Type { .. } | Item::Object { .. } | Item::Pred(_) | Item::Skill(_)
                    if !is_domain =>
                {
                    c.errors
                        .push(CheckError::DeclOutsideDomain { span: item.span() });
                }
                _ => {}
            }
        }
        // A second domain (already reported, E0119) is not declared: its names would only clash.
        let other_domain = m.ast.items.iter().any(|i| match i {
            Item::Domain(n, _) => {
                find_domain(&n.name).is_some_and(|d| c.domain.is_some_and(|cur| cur.name != d.name))
            }
            _ => false,
        });
        if is_domain && !other_domain {
            c.declare_domain(m);
        }
    }
    let mut defs: Vec<&ast::Def> = Vec::new();
    for m in modules {
        for item in &m.ast.items {
            if let Item::Def(d) = item {
                c.declare_proc(d, defs.len() as u32);
                if c.scope.procs.get(&d.name.name).map(|p| p.index) == Some(defs.len() as u32) {
                    defs.push(d);
                }
            }
            if let Item::Stmt(s) = item {
                if !m.is_main {
                    c.errors.push(CheckError::StmtInLibrary {
                        module: m.name.clone(),
                        span: s.span,
                    });
                }
            }
        }
    }
    // 3. Bodies.
    let mut procs = Vec::with_capacity(defs.len());
    let mut call_graph: Vec<Vec<(u32, Span)>> = Vec::with_capacity(defs.len());
    for d in &defs {
        // The checked signature: unknown types are blank there, so their uses raise no more errors.
        c.params = c
            .scope
            .procs
            .get(&d.name.name)
            .map(|p| p.params.clone())
            .unwrap_or_default();
        c.calls.clear();
        c.param_defs = d
            .params
            .iter()
            .map(|p| {
                let ty = p.ty.as_ref().map(|t| t.name.clone());
                c.define(DefKind::Parameter, &p.name, p.span, Vec::new(), ty)
            })
            .collect();
        let body = c.block(&d.body);
        call_graph.push(std::mem::take(&mut c.calls));
        procs.push(ir::Proc {
            name: d.name.name.clone(),
            params: c.params.clone(),
            body,
            span: d.span,
        });
    }
    c.params.clear();
    c.param_defs.clear();
    let mut body = Vec::new();
    if let Some(main) = modules.first() {
        let top: Vec<ast::Stmt> = main
            .ast
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Stmt(s) => Some(s.clone()),
                _ => None,
            })
            .collect();
        c.check_reachable(&top);
        for item in &main.ast.items {
            if let Item::Stmt(s) = item {
                if let Some(n) = c.stmt(s) {
                    body.push(n);
                }
            }
        }
    }
    // 4. No recursion, bounded call depth.
    c.check_calls(&defs, &call_graph);
    let diags: Vec<Diagnostic> = c
        .errors
        .into_iter()
        .map(IntoDiagnostic::into_diagnostic)
        .collect();
    let program = match c.domain {
        Some(domain) if !crate::diag::has_errors(&diags) => Some(Program {
            domain,
            procs,
            body,
            declarations: c.scope.declarations(),
        }),
        _ => None,
    };
    Checked {
        program,
        diagnostics: diags,
        names: c.names,
    }
}

fn written_params(params: &[ast::Param]) -> Vec<(String, String)> {
    params
        .iter()
        .map(|p| {
            let ty = p.ty.as_ref().map(|t| t.name.clone()).unwrap_or_default();
            (p.name.name.clone(), ty)
        })
        .collect()
}

impl Checker {
    /// Record a definition that is now in scope; returns its index in `names.defs`.
    fn define(
        &mut self,
        kind: DefKind,
        name: &ast::Ident,
        decl: Span,
        params: Vec<(String, String)>,
        ty: Option<String>,
    ) -> usize {
        let index = self.names.defs.len();
        self.names.defs.push(Definition {
            kind,
            name: name.name.clone(),
            span: name.span,
            decl,
            params,
            ty,
        });
        if kind != DefKind::Parameter {
            self.def_index.insert((kind, name.name.clone()), index);
        }
        index
    }

    /// Record that the name at `span` refers to the definition of `name` of that kind.
    fn refer(&mut self, kind: DefKind, name: &str, span: Span) {
        if let Some(&d) = self.def_index.get(&(kind, name.to_string())) {
            self.names.refs.push((span, d));
        }
    }

    fn declare_domain(&mut self, m: &LoadedModule) {
        let info = m.ast.items.iter().find_map(|i| match i {
            Item::Domain(n, _) => find_domain(&n.name),
            _ => None,
        });
        let mut declared: Vec<(&ast::Ident, &ast::Ident)> = Vec::new();
        for item in &m.ast.items {
            if let Item::Type {
                name, supertype, ..
            } = item
            {
                if let Some((first, _)) = self.scope.types.get(&name.name) {
                    self.errors.push(CheckError::Duplicate {
                        what: "type",
                        name: name.name.clone(),
                        span: name.span,
                        first: *first,
                    });
                } else {
                    self.scope
                        .types
                        .insert(name.name.clone(), (name.span, None));
                    self.define(DefKind::Type, name, item.span(), Vec::new(), None);
                    if let Some(sup) = supertype {
                        declared.push((name, sup));
                    }
                }
            }
        }
        self.declare_supertypes(&declared);
        for item in &m.ast.items {
            match item {
                Item::Object { name, ty, span } => {
                    self.known_type(ty);
                    let host = info.and_then(|d| d.object_id(&name.name));
                    if host.is_none() {
                        self.errors.push(CheckError::NotImplemented {
                            what: "object",
                            name: name.name.clone(),
                            domain: info.map_or("?", |d| d.name),
                            span: name.span,
                        });
                    }
                    if let Some((_, _, first)) = self.scope.objects.get(&name.name) {
                        self.errors.push(CheckError::Duplicate {
                            what: "object",
                            name: name.name.clone(),
                            span: name.span,
                            first: *first,
                        });
                    } else {
                        self.scope.objects.insert(
                            name.name.clone(),
                            (ty.name.clone(), host.unwrap_or(0), name.span),
                        );
                        self.define(
                            DefKind::Object,
                            name,
                            *span,
                            Vec::new(),
                            Some(ty.name.clone()),
                        );
                    }
                }
                Item::Pred(sig) | Item::Skill(sig) => {
                    let is_pred = matches!(item, Item::Pred(_));
                    let what = if is_pred { "predicate" } else { "skill" };
                    let host = info.and_then(|d| {
                        if is_pred {
                            d.predicate_id(&sig.name.name)
                        } else {
                            d.skill_id(&sig.name.name)
                        }
                    });
                    if host.is_none() {
                        self.errors.push(CheckError::NotImplemented {
                            what,
                            name: sig.name.name.clone(),
                            domain: info.map_or("?", |d| d.name),
                            span: sig.name.span,
                        });
                    }
                    let params = self.param_types(&sig.params, sig.span);
                    if let Some(first) = self.first_definition(&sig.name.name) {
                        self.errors.push(CheckError::Duplicate {
                            what,
                            name: sig.name.name.clone(),
                            span: sig.name.span,
                            first,
                        });
                        continue;
                    }
                    let s = Sig {
                        params,
                        host: host.unwrap_or(0),
                        span: sig.span,
                    };
                    let kind = if is_pred {
                        self.scope.preds.insert(sig.name.name.clone(), s);
                        DefKind::Predicate
                    } else {
                        self.scope.skills.insert(sig.name.name.clone(), s);
                        DefKind::Skill
                    };
                    self.define(kind, &sig.name, sig.span, written_params(&sig.params), None);
                }
                _ => {}
            }
        }
    }

    /// Link each `type a: b;` to its supertype: an unknown supertype is reported (and left out), and
    /// so is every link that closes a cycle, so that the hierarchy the checker uses is a forest.
    fn declare_supertypes(&mut self, declared: &[(&ast::Ident, &ast::Ident)]) {
        for (name, sup) in declared {
            if !self.known_type(sup) {
                continue;
            }
            // Would `name <: sup` close a cycle (is `name` already above `sup`)?
            if self.scope.is_subtype(&sup.name, &name.name) {
                let mut chain = vec![name.name.clone()];
                let mut cur = sup.name.clone();
                while cur != name.name && chain.len() <= self.scope.types.len() {
                    chain.push(cur.clone());
                    cur = match self.scope.types.get(&cur).and_then(|(_, s)| s.clone()) {
                        Some(n) => n,
                        None => break,
                    };
                }
                chain.push(name.name.clone());
                self.errors.push(CheckError::TypeCycle {
                    chain,
                    span: sup.span,
                });
                continue;
            }
            if let Some(entry) = self.scope.types.get_mut(&name.name) {
                entry.1 = Some(sup.name.clone());
            }
        }
    }

    /// The objects whose type is `ty` or below it, by name.
    fn objects_of(&self, ty: &str) -> Vec<String> {
        let mut v: Vec<String> = self
            .scope
            .objects
            .iter()
            .filter(|(_, (t, _, _))| self.scope.is_subtype(t, ty))
            .map(|(n, _)| n.clone())
            .collect();
        v.sort();
        v
    }

    fn first_definition(&self, name: &str) -> Option<Span> {
        self.scope
            .preds
            .get(name)
            .map(|s| s.span)
            .or_else(|| self.scope.skills.get(name).map(|s| s.span))
            .or_else(|| self.scope.procs.get(name).map(|p| p.span))
    }

    fn known_type(&mut self, ty: &ast::Ident) -> bool {
        if self.scope.types.contains_key(&ty.name) {
            self.refer(DefKind::Type, &ty.name, ty.span);
            return true;
        }
        let suggestion =
            did_you_mean(&ty.name, self.scope.types.keys().map(String::as_str)).map(str::to_string);
        self.errors.push(CheckError::UnknownType {
            name: ty.name.clone(),
            span: ty.span,
            suggestion,
        });
        false
    }

    fn param_types(&mut self, params: &[ast::Param], span: Span) -> Vec<String> {
        if params.len() > MAX_ARGS {
            self.errors.push(CheckError::TooManyParams { span });
        }
        let mut seen: HashMap<&str, Span> = HashMap::new();
        let mut out = Vec::new();
        for p in params {
            if let Some(first) = seen.get(p.name.name.as_str()) {
                self.errors.push(CheckError::Duplicate {
                    what: "parameter",
                    name: p.name.name.clone(),
                    span: p.name.span,
                    first: *first,
                });
            }
            seen.insert(&p.name.name, p.name.span);
            match &p.ty {
                Some(t) => {
                    // An unknown type is reported once, here; its uses are not checked further.
                    let known = self.known_type(t);
                    out.push(if known { t.name.clone() } else { String::new() });
                }
                None => {
                    let mut types: Vec<String> = self.scope.types.keys().cloned().collect();
                    types.sort();
                    self.errors.push(CheckError::MissingParamType {
                        name: p.name.name.clone(),
                        span: p.span,
                        types,
                    });
                    out.push(String::new());
                }
            }
        }
        out
    }

    fn declare_proc(&mut self, d: &ast::Def, index: u32) {
        let types = self.param_types(&d.params, d.name.span);
        if let Some(first) = self.first_definition(&d.name.name) {
            self.errors.push(CheckError::Duplicate {
                what: "procedure",
                name: d.name.name.clone(),
                span: d.name.span,
                first,
            });
            return;
        }
        let params = d
            .params
            .iter()
            .zip(types)
            .map(|(p, t)| (p.name.name.clone(), t))
            .collect();
        self.scope.procs.insert(
            d.name.name.clone(),
            ProcInfo {
                params,
                index,
                span: d.name.span,
            },
        );
        self.define(
            DefKind::Procedure,
            &d.name,
            d.span,
            written_params(&d.params),
            None,
        );
    }

    /// The domain's replacement for a name from another system, if it has one.
    fn alias(&self, name: &str) -> Option<String> {
        self.domain.and_then(|d| d.alias(name)).map(str::to_string)
    }

    fn no_domain(&mut self, span: Span) {
        if self.domain.is_none()
            && !self
                .errors
                .iter()
                .any(|e| matches!(e, CheckError::NoDomain { .. }))
        {
            self.errors.push(CheckError::NoDomain { span });
        }
    }

    fn block(&mut self, b: &ast::Block) -> Vec<Node> {
        self.check_reachable(&b.stmts);
        b.stmts.iter().filter_map(|s| self.stmt(s)).collect()
    }

    /// Warn (once per block) about a statement after a `return` of the same block.
    fn check_reachable(&mut self, stmts: &[ast::Stmt]) {
        if let Some(i) = stmts
            .iter()
            .position(|s| matches!(s.kind, StmtKind::Return))
        {
            if let Some(next) = stmts.get(i + 1) {
                self.errors.push(CheckError::Unreachable {
                    span: next.span,
                    ret: stmts[i].span,
                });
            }
        }
    }

    fn stmt(&mut self, s: &ast::Stmt) -> Option<Node> {
        let node = match &s.kind {
            StmtKind::While { cond, body } => {
                let cond = self.cond(cond);
                let body = self.block(body);
                Some(Node::While {
                    cond: cond?,
                    body,
                    span: s.span,
                })
            }
            StmtKind::If { arms, otherwise } => {
                let mut out = Vec::new();
                let mut ok = true;
                for (c, b) in arms {
                    let c = self.cond(c);
                    let b = self.block(b);
                    match c {
                        Some(c) => out.push((c, b)),
                        None => ok = false,
                    }
                }
                let otherwise = otherwise
                    .as_ref()
                    .map(|b| self.block(b))
                    .unwrap_or_default();
                ok.then_some(Node::If {
                    arms: out,
                    otherwise,
                    span: s.span,
                })
            }
            StmtKind::Call(call) => self.call_stmt(call),
            StmtKind::Skip => Some(Node::Skip { span: s.span }),
            StmtKind::Return => Some(Node::Return { span: s.span }),
            StmtKind::Hole(name) => {
                if self.opts.sketch {
                    Some(Node::Hole {
                        name: name.as_ref().map(|n| n.name.clone()),
                        span: s.span,
                    })
                } else {
                    self.errors
                        .push(CheckError::HoleOutsideSketch { span: s.span });
                    None
                }
            }
        };
        let mut pre = Vec::new();
        let mut post = Vec::new();
        for a in &s.annotations {
            if !is_literal_conjunction(&a.cond) {
                self.errors
                    .push(CheckError::BadAnnotation { span: a.cond.span });
                continue;
            }
            if let Some(c) = self.cond(&a.cond) {
                match a.kind {
                    ast::AnnotationKind::Pre => pre.push((c, a.span)),
                    ast::AnnotationKind::Post => post.push((c, a.span)),
                }
            }
        }
        let node = node?;
        if self.opts.keep_annotations && (!pre.is_empty() || !post.is_empty()) {
            Some(Node::Checked {
                pre,
                post,
                node: Box::new(node),
            })
        } else {
            Some(node)
        }
    }

    fn call_stmt(&mut self, call: &ast::Call) -> Option<Node> {
        let name = call.name.name.as_str();
        let kind = self.scope.kind(name);
        self.refer_callable(kind.as_ref(), call);
        match kind {
            Some(Callable::Skill) => {
                let (types, host, decl) = {
                    let s = &self.scope.skills[name];
                    (s.params.clone(), s.host, s.span)
                };
                let args = self.args(call, "skill", &types, decl)?;
                Some(Node::Skill {
                    id: host,
                    args,
                    span: call.span,
                })
            }
            Some(Callable::Proc) => {
                let (types, index, decl): (Vec<String>, u32, Span) = {
                    let p = &self.scope.procs[name];
                    (
                        p.params.iter().map(|(_, t)| t.clone()).collect(),
                        p.index,
                        p.span,
                    )
                };
                let args = self.args(call, "procedure", &types, decl)?;
                self.calls.push((index, call.span));
                Some(Node::Call {
                    proc: index,
                    args,
                    span: call.span,
                })
            }
            Some(Callable::Pred) => {
                self.errors.push(CheckError::NotAStatement {
                    name: name.to_string(),
                    span: call.name.span,
                });
                None
            }
            None => {
                self.no_domain(call.span);
                if self.domain.is_none() && self.scope.procs.is_empty() {
                    return None;
                }
                let candidates = self
                    .scope
                    .skills
                    .keys()
                    .chain(self.scope.procs.keys())
                    .map(String::as_str);
                let suggestion = self
                    .alias(name)
                    .or_else(|| did_you_mean(name, candidates).map(str::to_string));
                self.errors.push(CheckError::UnknownCallable {
                    name: name.to_string(),
                    span: call.name.span,
                    place: Place::Statement,
                    suggestion,
                });
                None
            }
        }
    }

    fn refer_callable(&mut self, kind: Option<&Callable>, call: &ast::Call) {
        let kind = match kind {
            Some(Callable::Pred) => DefKind::Predicate,
            Some(Callable::Skill) => DefKind::Skill,
            Some(Callable::Proc) => DefKind::Procedure,
            None => return,
        };
        self.refer(kind, &call.name.name, call.name.span);
    }

    fn args(
        &mut self,
        call: &ast::Call,
        what: &'static str,
        types: &[String],
        decl: Span,
    ) -> Option<Args> {
        if call.args.len() != types.len() {
            self.errors.push(CheckError::Arity {
                what,
                name: call.name.name.clone(),
                expected: types.len(),
                found: call.args.len(),
                span: call.span,
                decl,
            });
            // Still check the names that are there.
        }
        let mut out = Vec::new();
        let mut ok = call.args.len() == types.len();
        for (i, a) in call.args.iter().enumerate() {
            let found = if let Some(pi) = self.params.iter().position(|(n, _)| *n == a.name) {
                if let Some(&d) = self.param_defs.get(pi) {
                    self.names.refs.push((a.span, d));
                }
                Some((Arg::param(pi), self.params[pi].1.clone()))
            } else if let Some((ty, host, _)) = self.scope.objects.get(&a.name) {
                let found = Some((Arg::object(*host), ty.clone()));
                self.refer(DefKind::Object, &a.name, a.span);
                found
            } else {
                let candidates = self
                    .params
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .chain(self.scope.objects.keys().map(String::as_str));
                let suggestion = did_you_mean(&a.name, candidates).map(str::to_string);
                let mut objects: Vec<String> = self
                    .scope
                    .objects
                    .keys()
                    .cloned()
                    .chain(self.params.iter().map(|(n, _)| n.clone()))
                    .collect();
                objects.sort();
                self.errors.push(CheckError::UnknownObject {
                    name: a.name.clone(),
                    span: a.span,
                    suggestion,
                    objects,
                });
                ok = false;
                None
            };
            if let (Some((arg, ty)), Some(want)) = (found, types.get(i)) {
                if !ty.is_empty() && !want.is_empty() && !self.scope.is_subtype(&ty, want) {
                    let is_param = self.params.iter().any(|(n, _)| *n == a.name);
                    let accepted = self.objects_of(want);
                    self.errors.push(CheckError::WrongType {
                        arg: a.name.clone(),
                        expected: want.clone(),
                        wider: self.scope.is_subtype(want, &ty),
                        found: ty,
                        callee: call.name.name.clone(),
                        span: a.span,
                        is_param,
                        accepted,
                    });
                    ok = false;
                }
                out.push(arg);
            }
        }
        if out.len() > MAX_ARGS {
            self.errors
                .push(CheckError::TooManyParams { span: call.span });
            return None;
        }
        ok.then(|| Args::new(&out))
    }

    fn cond(&mut self, c: &ast::Cond) -> Option<ir::Cond> {
        match &c.kind {
            CondKind::Bool(b) => Some(ir::Cond::Const(*b)),
            CondKind::Not(inner) => self.cond(inner).map(|i| ir::Cond::Not(Box::new(i))),
            CondKind::And(parts) | CondKind::Or(parts) => {
                let conds: Vec<Option<ir::Cond>> = parts.iter().map(|p| self.cond(p)).collect();
                let conds: Option<Vec<ir::Cond>> = conds.into_iter().collect();
                let conds = conds?;
                // `(a and b) and c` is `a and b and c` (the formatter drops those parentheses):
                // an operand of the same kind is spliced in, so both check to the same program.
                let and = matches!(c.kind, CondKind::And(_));
                let mut flat = Vec::with_capacity(conds.len());
                for cond in conds {
                    match cond {
                        ir::Cond::And(inner) if and => flat.extend(inner),
                        ir::Cond::Or(inner) if !and => flat.extend(inner),
                        other => flat.push(other),
                    }
                }
                Some(if and {
                    ir::Cond::And(flat)
                } else {
                    ir::Cond::Or(flat)
                })
            }
            CondKind::Pred(call) => {
                let name = call.name.name.as_str();
                let kind = self.scope.kind(name);
                self.refer_callable(kind.as_ref(), call);
                match kind {
                    Some(Callable::Pred) => {
                        let (types, host, decl) = {
                            let s = &self.scope.preds[name];
                            (s.params.clone(), s.host, s.span)
                        };
                        let args = self.args(call, "predicate", &types, decl)?;
                        Some(ir::Cond::Pred { id: host, args })
                    }
                    Some(Callable::Skill) => {
                        self.errors.push(CheckError::NotAPredicate {
                            name: name.to_string(),
                            what: "skill",
                            span: call.name.span,
                        });
                        None
                    }
                    Some(Callable::Proc) => {
                        self.errors.push(CheckError::NotAPredicate {
                            name: name.to_string(),
                            what: "procedure",
                            span: call.name.span,
                        });
                        None
                    }
                    None => {
                        self.no_domain(call.span);
                        self.domain?;
                        let suggestion = self.alias(name).or_else(|| {
                            did_you_mean(name, self.scope.preds.keys().map(String::as_str))
                                .map(str::to_string)
                        });
                        self.errors.push(CheckError::UnknownCallable {
                            name: name.to_string(),
                            span: call.name.span,
                            place: Place::Condition,
                            suggestion,
                        });
                        None
                    }
                }
            }
        }
    }

    /// Reject recursion (every cycle of the call graph, once) and call chains deeper than
    /// [`MAX_CALL_DEPTH`]. Iterative, so a long chain of procedures cannot overflow the stack.
    fn check_calls(&mut self, defs: &[&ast::Def], graph: &[Vec<(u32, Span)>]) {
        let n = graph.len();
        // state: 0 unvisited, 1 on the path, 2 done; depth[i] = longest call chain starting at i.
        let mut state = vec![0u8; n];
        let mut depth = vec![0usize; n];
        let mut reported_deep = false;
        for root in 0..n {
            if state[root] != 0 {
                continue;
            }
            let mut path: Vec<(usize, usize)> = vec![(root, 0)];
            state[root] = 1;
            while let Some(&mut (node, ref mut next)) = path.last_mut() {
                if let Some(&(callee, span)) = graph[node].get(*next) {
                    *next += 1;
                    let callee = callee as usize;
                    match state.get(callee) {
                        Some(0) => {
                            state[callee] = 1;
                            path.push((callee, 0));
                        }
                        Some(1) => {
                            let mut chain: Vec<String> = path
                                .iter()
                                .skip_while(|(m, _)| *m != callee)
                                .map(|(m, _)| defs[*m].name.name.clone())
                                .collect();
                            chain.push(defs[callee].name.name.clone());
                            self.errors.push(CheckError::Recursion { chain, span });
                        }
                        _ => {}
                    }
                } else {
                    let d = graph[node]
                        .iter()
                        .filter(|(c, _)| state.get(*c as usize) == Some(&2))
                        .map(|(c, _)| depth[*c as usize] + 1)
                        .max()
                        .unwrap_or(0);
                    depth[node] = d;
                    state[node] = 2;
                    path.pop();
                    if d > MAX_CALL_DEPTH
                        && !reported_deep
                        && !self
                            .errors
                            .iter()
                            .any(|e| matches!(e, CheckError::Recursion { .. }))
                    {
                        reported_deep = true;
                        self.errors.push(CheckError::CallTooDeep {
                            name: defs[node].name.name.clone(),
                            span: defs[node].name.span,
                        });
                    }
                }
            }
        }
    }
}

fn is_literal_conjunction(c: &ast::Cond) -> bool {
    fn literal(c: &ast::Cond) -> bool {
        match &c.kind {
            CondKind::Pred(_) => true,
            CondKind::Not(inner) => matches!(inner.kind, CondKind::Pred(_)),
            _ => false,
        }
    }
    match &c.kind {
        CondKind::Bool(_) => true,
        CondKind::And(parts) => parts.iter().all(literal),
        _ => literal(c),
    }
}
