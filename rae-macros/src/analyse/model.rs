//! The model the analysis builds: object types, objects, ranges, variables, signatures, methods.

use proc_macro2::Span;
use std::collections::{BTreeMap, BTreeSet};
use syn::{Attribute, Expr, Ident, Stmt};

/// A set of object values: whole object types, single symbols (by number), and `nil`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ObjSet {
    pub types: BTreeSet<usize>,
    pub syms: BTreeSet<u32>,
    pub nil: bool,
}

/// The range of a value: what the checker reasons with.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Ty {
    Obj(ObjSet),
    Bool,
    Int { lo: i64, hi: i64 },
}

/// How a value is stored in the generated structs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    Obj,
    Bool,
    Int(IntKind),
}

/// The integer types a range may be stored in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IntKind {
    U8,
    I8,
    U16,
    I16,
    I32,
}

impl IntKind {
    /// The kind a Rust type name stands for, if it is one of ours.
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "u8" => Self::U8,
            "i8" => Self::I8,
            "u16" => Self::U16,
            "i16" => Self::I16,
            "i32" => Self::I32,
            _ => return None,
        })
    }

    /// The Rust type's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::U8 => "u8",
            Self::I8 => "i8",
            Self::U16 => "u16",
            Self::I16 => "i16",
            Self::I32 => "i32",
        }
    }

    /// The range of integers the type holds.
    pub fn bounds(self) -> (i64, i64) {
        match self {
            Self::U8 => (0, u8::MAX as i64),
            Self::I8 => (i8::MIN as i64, i8::MAX as i64),
            Self::U16 => (0, u16::MAX as i64),
            Self::I16 => (i16::MIN as i64, i16::MAX as i64),
            Self::I32 => (i32::MIN as i64, i32::MAX as i64),
        }
    }

    /// Bytes on the wire (little-endian, as the type is laid out).
    pub fn bytes(self) -> usize {
        match self {
            Self::U8 | Self::I8 => 1,
            Self::U16 | Self::I16 => 2,
            Self::I32 => 4,
        }
    }
}

impl quote::ToTokens for IntKind {
    fn to_tokens(&self, tokens: &mut proc_macro2::TokenStream) {
        Ident::new(self.name(), Span::call_site()).to_tokens(tokens);
    }
}

/// A value known at compile time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Const {
    Obj(u32),
    Bool(bool),
    Int(i64),
}

pub struct ObjType {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    /// Number of the type's first object.
    pub first: u32,
    /// How many objects the type has; for a capacity type, the most a problem may have.
    pub count: u32,
    pub named: bool,
    /// `type T = ..=N;`: a problem sets how many of the `count` objects are active when it
    /// builds the state.
    pub capacity: bool,
}

pub struct Object {
    /// The name as written (counted objects: type name in lower case plus index).
    pub name: String,
    pub ident: Option<Ident>,
    pub ty: Option<usize>,
}

pub struct ParamInfo {
    pub name: Ident,
    pub ty: Ty,
    pub storage: Storage,
}

pub struct Var {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<ParamInfo>,
    pub ty: Ty,
    pub storage: Storage,
    pub default: Const,
    /// Declared `rigid`: given when the state is built, never assigned, no fact for it.
    pub rigid: Option<Rigidity>,
}

/// A rigid declaration given when the state is built.
#[derive(Clone, Copy)]
pub struct Rigidity {
    /// Written `rigid name(params);`: a relation, given as the tuples that hold.
    pub relation: bool,
    /// A function written without `= default`: every active argument tuple must be given.
    pub complete: bool,
}

pub struct Rigid {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<ParamInfo>,
    /// Row-major truth table over the parameters' objects.
    pub table: Vec<bool>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SigKind {
    Command,
    Task,
    Event,
    /// `achieve(condition)`: the condition is kept in `pre`.
    Goal,
}

pub struct Signature {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<ParamInfo>,
    pub kind: SigKind,
    /// The descriptive model of a command: its precondition and effects, unchecked yet.
    pub pre: Option<Expr>,
    pub eff: Option<Vec<Stmt>>,
    /// `senses: x, y` of a command's model: its keyword and the names, unchecked yet.
    pub senses: Option<(Ident, Vec<Ident>)>,
    /// Priority on the agenda (tasks and events), 0 by default.
    pub priority: u8,
    /// Ticks a command may run before it fails (commands only).
    pub timeout: Option<u32>,
    /// Declared `#[external]`: accepted from the wire.
    pub external: bool,
    /// A command's declared cost (1 by default).
    pub cost: u16,
    /// A command's cost where it is an expression, not a number (`cost dist(from, to)`).
    pub cost_expr: Option<Expr>,
    /// The chance, in 65536ths, that a command's weighted model fails (0: deterministic).
    pub failure: u16,
}

pub struct MethodInfo {
    pub docs: Vec<Attribute>,
    pub name: Ident,
    pub params: Vec<ParamInfo>,
    /// Index into `Model::tasks`.
    pub target: usize,
    /// For each task argument, the method parameter it binds.
    pub bound: Vec<usize>,
    /// Parameters not bound by the task, enumerated by Instances, in order.
    pub free: Vec<usize>,
    pub offset: u32,
    pub count: u32,
    pub pre: Option<Expr>,
    pub stop: Option<Expr>,
    /// What an instance holds while it runs (`reserves:`), in the clause's order.
    pub reserves: Vec<Reserve>,
    pub body: Vec<Stmt>,
}

/// One object a method reserves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reserve {
    /// The method's parameter at this position (an object type).
    Param(usize),
    /// A named object, by number.
    Object(u32),
}

/// What a called name refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callable {
    Var(usize),
    Rigid(usize),
    Command(usize),
    Task(usize),
    /// A derived function: an index into `Model::functions`.
    Function(usize),
}

/// A derived function: checked, then inlined where it is called; one that calls itself is
/// generated once as a bounded loop and called.
pub struct Function {
    pub name: Ident,
    pub params: Vec<ParamInfo>,
    pub ty: Ty,
    pub body: Expr,
    /// Whether the body calls the function itself (by name, anywhere in it).
    pub recursive: bool,
    /// The derived functions the body names in a call, itself included.
    pub calls: Vec<usize>,
    /// The body, lowered: set once it is checked, for a recursive function's loop.
    pub lowered: Option<crate::lower::TExpr>,
}

pub struct Model {
    pub types: Vec<ObjType>,
    /// Object number `n` is `objects[n - 1]`; 0 is `nil`.
    pub objects: Vec<Object>,
    pub vars: Vec<Var>,
    pub rigids: Vec<Rigid>,
    pub commands: Vec<Signature>,
    /// Tasks, then events.
    pub tasks: Vec<Signature>,
    pub methods: Vec<MethodInfo>,
    pub functions: Vec<Function>,
    pub callables: BTreeMap<String, Callable>,
    pub type_names: BTreeMap<String, usize>,
    pub object_names: BTreeMap<String, u32>,
    pub hash: u32,
    /// What the analysis found that may be meant: given to rustc as warnings.
    pub warnings: Vec<crate::error::Warning>,
}

impl Model {
    /// Whether derived function `from` calls `to`, through any number of calls.
    pub fn reaches(&self, from: usize, to: usize) -> bool {
        let mut seen = vec![false; self.functions.len()];
        let mut todo = vec![from];
        while let Some(f) = todo.pop() {
            for &g in &self.functions[f].calls {
                if g == to {
                    return true;
                }
                if !std::mem::replace(&mut seen[g], true) {
                    todo.push(g);
                }
            }
        }
        false
    }

    /// The names of the callables `keep` accepts, alphabetically: what a misspelled call is
    /// compared with.
    pub fn names(&self, keep: impl Fn(Callable) -> bool) -> Vec<&str> {
        self.callables
            .iter()
            .filter(|(_, c)| keep(**c))
            .map(|(n, _)| n.as_str())
            .collect()
    }

    /// The objects of a type, by number.
    pub fn type_range(&self, t: usize) -> (u32, u32) {
        let ty = &self.types[t];
        (ty.first, ty.first + ty.count)
    }

    /// The object types whose active count a problem sets, with their position among them.
    pub fn capacity_types(&self) -> impl Iterator<Item = (usize, &ObjType)> {
        self.types.iter().filter(|t| t.capacity).enumerate()
    }

    /// The largest object number.
    pub fn max_object(&self) -> u32 {
        self.objects.len() as u32
    }

    /// Text of a range, for messages.
    pub fn describe(&self, ty: &Ty) -> String {
        match ty {
            Ty::Bool => "bool".into(),
            Ty::Int { lo, hi } => format!("integer in {lo}..={hi}"),
            Ty::Obj(set) => {
                let mut parts: Vec<String> = set
                    .types
                    .iter()
                    .map(|t| self.types[*t].name.to_string())
                    .collect();
                parts.extend(
                    set.syms
                        .iter()
                        .map(|s| self.objects[*s as usize - 1].name.clone()),
                );
                if set.nil {
                    parts.push("nil".into());
                }
                if parts.is_empty() {
                    "no value".into()
                } else {
                    parts.join(" | ")
                }
            }
        }
    }

    /// Whether object `id` is in `set`.
    pub fn obj_in(&self, id: u32, set: &ObjSet) -> bool {
        if id == 0 {
            return set.nil;
        }
        set.syms.contains(&id)
            || self.objects[id as usize - 1]
                .ty
                .is_some_and(|t| set.types.contains(&t))
    }

    /// Whether every value of `a` is a value of `b`.
    pub fn subset(&self, a: &Ty, b: &Ty) -> bool {
        match (a, b) {
            (Ty::Bool, Ty::Bool) => true,
            (Ty::Int { lo, hi }, Ty::Int { lo: l2, hi: h2 }) => lo >= l2 && hi <= h2,
            (Ty::Obj(x), Ty::Obj(y)) => {
                (!x.nil || y.nil)
                    && x.types.is_subset(&y.types)
                    && x.syms.iter().all(|s| self.obj_in(*s, y))
            }
            _ => false,
        }
    }

    /// Whether `a` and `b` share a value.
    pub fn overlap(&self, a: &Ty, b: &Ty) -> bool {
        match (a, b) {
            (Ty::Bool, Ty::Bool) => true,
            (Ty::Int { lo, hi }, Ty::Int { lo: l2, hi: h2 }) => lo <= h2 && l2 <= hi,
            (Ty::Obj(x), Ty::Obj(y)) => {
                (x.nil && y.nil)
                    || !x.types.is_disjoint(&y.types)
                    || x.syms.iter().any(|s| self.obj_in(*s, y))
                    || y.syms.iter().any(|s| self.obj_in(*s, x))
            }
            _ => false,
        }
    }

    /// Whether a constant is a value of `ty`.
    pub fn const_in(&self, c: Const, ty: &Ty) -> bool {
        match (c, ty) {
            (Const::Obj(id), Ty::Obj(set)) => self.obj_in(id, set),
            (Const::Bool(_), Ty::Bool) => true,
            (Const::Int(v), Ty::Int { lo, hi }) => *lo <= v && v <= *hi,
            _ => false,
        }
    }

    /// The single object type of `ty`, if it is exactly one.
    pub fn single_type(&self, ty: &Ty) -> Option<usize> {
        match ty {
            Ty::Obj(s) if !s.nil && s.syms.is_empty() && s.types.len() == 1 => {
                s.types.iter().next().copied()
            }
            _ => None,
        }
    }

    /// The name of object `id`.
    pub fn obj_name(&self, id: u32) -> String {
        if id == 0 {
            "nil".into()
        } else {
            self.objects[id as usize - 1].name.clone()
        }
    }
}
