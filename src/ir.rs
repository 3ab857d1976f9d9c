//! The checked program the interpreter runs: names resolved to host ids and procedure indices,
//! arguments resolved to objects or parameter slots. Built only by `check`.

use crate::domain::{DomainInfo, Id};
use crate::span::Span;

/// Skills, predicates and procedures take at most this many arguments.
pub const MAX_ARGS: usize = 8;

/// An argument: an object's host id, or (high bit set) the index of a parameter of the running
/// procedure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Arg(pub u16);

impl Arg {
    const PARAM: u16 = 0x8000;
    pub fn object(id: Id) -> Arg {
        Arg(id & !Self::PARAM)
    }
    pub fn param(i: usize) -> Arg {
        Arg(Self::PARAM | i as u16)
    }
    /// The object this argument stands for, given the running procedure's arguments.
    #[inline]
    pub fn resolve(self, frame: &[Id]) -> Id {
        if self.0 & Self::PARAM == 0 {
            self.0
        } else {
            frame
                .get((self.0 & !Self::PARAM) as usize)
                .copied()
                .unwrap_or(0)
        }
    }
}

/// A fixed-capacity argument list (no allocation on the hot path).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Args {
    len: u8,
    items: [u16; MAX_ARGS],
}

impl Args {
    pub fn new(args: &[Arg]) -> Args {
        let mut a = Args::default();
        for (slot, arg) in a.items.iter_mut().zip(args) {
            *slot = arg.0;
        }
        a.len = args.len().min(MAX_ARGS) as u8;
        a
    }
    pub fn len(&self) -> usize {
        self.len as usize
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    pub fn iter(&self) -> impl Iterator<Item = Arg> + '_ {
        self.items[..self.len as usize].iter().map(|&a| Arg(a))
    }
    /// Resolve into `out`; returns the filled prefix.
    #[inline]
    pub fn resolve<'o>(&self, frame: &[Id], out: &'o mut [Id; MAX_ARGS]) -> &'o [Id] {
        let n = self.len as usize;
        for (slot, &a) in out.iter_mut().zip(&self.items[..n]) {
            *slot = Arg(a).resolve(frame);
        }
        &out[..n]
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    Pred { id: Id, args: Args },
    Not(Box<Cond>),
    And(Vec<Cond>),
    Or(Vec<Cond>),
    Const(bool),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    Skill {
        id: Id,
        args: Args,
        span: Span,
    },
    Call {
        proc: u32,
        args: Args,
        span: Span,
    },
    While {
        cond: Cond,
        body: Vec<Node>,
        span: Span,
    },
    If {
        arms: Vec<(Cond, Vec<Node>)>,
        otherwise: Vec<Node>,
        span: Span,
    },
    Skip {
        span: Span,
    },
    Return {
        span: Span,
    },
    /// A sketch hole (only in programs compiled as sketches).
    Hole {
        name: Option<String>,
        span: Span,
    },
    /// A statement with `@pre`/`@post` conditions (only kept when annotations are checked).
    Checked {
        pre: Vec<(Cond, Span)>,
        post: Vec<(Cond, Span)>,
        node: Box<Node>,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Proc {
    pub name: String,
    pub params: Vec<(String, String)>,
    pub body: Vec<Node>,
    pub span: Span,
}

/// A declared predicate or skill: its name, its host id and its parameter types.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Decl {
    pub name: String,
    pub host: Id,
    pub params: Vec<String>,
}

/// What the domain module declares, as checked (for tools that enumerate programs, like `synth`).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Declarations {
    pub predicates: Vec<Decl>,
    pub skills: Vec<Decl>,
    /// `(name, type, host id)`
    pub objects: Vec<(String, String, Id)>,
    /// `(type, its supertype)` for every type declared with one (`type item: target;`).
    pub supertypes: Vec<(String, String)>,
}

impl Declarations {
    /// `sub <: sup`: the same type, or `sup` is reached through supertypes.
    pub fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        let mut cur = sub;
        for _ in 0..=self.supertypes.len() {
            if cur == sup {
                return true;
            }
            match self.supertypes.iter().find(|(t, _)| t == cur) {
                Some((_, next)) => cur = next,
                None => return false,
            }
        }
        false
    }

    /// Every way to apply a declaration to objects of the right types (an object fits a parameter
    /// when its type is the parameter's or below it): `(host id, arguments, text)`, such as
    /// `(3, [0], "pickUp(marker)")`, in host-id order, objects in name order.
    pub fn instances(&self, decls: &[Decl]) -> Vec<(Id, Vec<Id>, String)> {
        let mut out = Vec::new();
        for d in decls {
            let mut tuples: Vec<(Vec<Id>, Vec<&str>)> = vec![(Vec::new(), Vec::new())];
            for ty in &d.params {
                let objs: Vec<&(String, String, Id)> = self
                    .objects
                    .iter()
                    .filter(|(_, t, _)| self.is_subtype(t, ty))
                    .collect();
                tuples = tuples
                    .into_iter()
                    .flat_map(|(ids, names)| {
                        objs.iter().map(move |(n, _, h)| {
                            let mut ids = ids.clone();
                            ids.push(*h);
                            let mut names = names.clone();
                            names.push(n.as_str());
                            (ids, names)
                        })
                    })
                    .collect();
            }
            for (ids, names) in tuples {
                out.push((d.host, ids, format!("{}({})", d.name, names.join(", "))));
            }
        }
        out
    }
}

/// A checked, runnable program.
#[derive(Clone, Debug)]
pub struct Program {
    pub domain: &'static DomainInfo,
    pub procs: Vec<Proc>,
    pub body: Vec<Node>,
    /// The domain's declarations the program was checked against.
    pub declarations: Declarations,
}

impl Program {
    pub fn skill_name(&self, id: Id) -> &'static str {
        self.domain.skills.get(id as usize).copied().unwrap_or("?")
    }
}
