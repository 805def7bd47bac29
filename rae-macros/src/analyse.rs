//! Stage 2: names and types of the declarations.
//!
//! Objects get their global numbers (0 is `nil`), ranges become [`Ty`] sets, every call name is
//! resolved once, and method headers are checked against the task they serve. Bodies are checked
//! in [`crate::lower`], which needs this model.

use crate::parse::{self, Alt, Objects, TypeExpr};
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
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Storage {
    Obj,
    Bool,
    Int(Ident),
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
    pub count: u32,
    pub named: bool,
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
    /// Priority on the agenda (tasks and events), 0 by default.
    pub priority: u8,
    /// Declared `#[external]`: accepted from the wire.
    pub external: bool,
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
    pub body: Vec<Stmt>,
}

/// What a called name refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Callable {
    Var(usize),
    Rigid(usize),
    Command(usize),
    Task(usize),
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
    pub callables: BTreeMap<String, Callable>,
    pub type_names: BTreeMap<String, usize>,
    pub object_names: BTreeMap<String, u32>,
    pub hash: u32,
}

impl Model {
    /// The objects of a type, by number.
    pub fn type_range(&self, t: usize) -> (u32, u32) {
        let ty = &self.types[t];
        (ty.first, ty.first + ty.count)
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

/// The range of integers a storage type holds.
pub fn storage_bounds(storage: &str) -> Option<(i64, i64)> {
    Some(match storage {
        "u8" => (0, u8::MAX as i64),
        "i8" => (i8::MIN as i64, i8::MAX as i64),
        "u16" => (0, u16::MAX as i64),
        "i16" => (i16::MIN as i64, i16::MAX as i64),
        "i32" => (i32::MIN as i64, i32::MAX as i64),
        _ => return None,
    })
}

fn is_upper(i: &Ident) -> bool {
    i.to_string()
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_uppercase())
}

struct Analyser {
    errors: Vec<syn::Error>,
    m: Model,
}

impl Analyser {
    fn err(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, msg));
    }

    fn declare_object(&mut self, ident: Option<Ident>, name: String, ty: Option<usize>) -> u32 {
        let id = self.m.objects.len() as u32 + 1;
        if let Some(i) = &ident {
            if self.m.object_names.insert(name.clone(), id).is_some() {
                self.err(
                    i.span(),
                    format!(
                        "object `{name}` is declared twice; object names are unique across types"
                    ),
                );
            }
        }
        self.m.objects.push(Object { name, ident, ty });
        id
    }

    /// The range a written type stands for. Unknown lower-case names are symbols, declared on
    /// first use; unknown capitalised names are unknown types.
    fn ty(&mut self, te: &TypeExpr) -> Option<(Ty, Storage)> {
        let mut set = ObjSet::default();
        let mut scalar = None;
        for alt in &te.alts {
            match alt {
                Alt::Name(i) => {
                    let name = i.to_string();
                    if name == "int" || name == "u32" || name == "i64" || name == "u64" {
                        self.err(i.span(), format!("`{name}` is not a range here; write an integer range such as `u8 in 0..=100` (storage u8, i8, u16, i16 or i32)"));
                        return None;
                    }
                    if let Some(t) = self.m.type_names.get(&name) {
                        set.types.insert(*t);
                    } else if is_upper(i) {
                        self.err(i.span(), format!("unknown object type `{name}`; declare it in `state!` with `type {name} = {{ ... }};`"));
                        return None;
                    } else if let Some(id) = self.m.object_names.get(&name) {
                        set.syms.insert(*id);
                    } else {
                        let id = self.declare_object(Some(i.clone()), name, None);
                        set.syms.insert(id);
                    }
                }
                Alt::Nil => set.nil = true,
                Alt::Bool(s) => scalar = Some((*s, Ty::Bool, Storage::Bool)),
                Alt::Int {
                    storage,
                    lo,
                    hi,
                    span,
                } => {
                    let (min, max) = storage_bounds(&storage.to_string()).unwrap_or((0, 0));
                    if lo > hi {
                        self.err(
                            *span,
                            format!(
                                "empty integer range {lo}..={hi}; write `lo..=hi` with lo <= hi"
                            ),
                        );
                        return None;
                    }
                    if *lo < min || *hi > max {
                        self.err(*span, format!("range {lo}..={hi} does not fit in `{storage}` ({min}..={max}); use a wider storage type"));
                        return None;
                    }
                    scalar = Some((
                        *span,
                        Ty::Int { lo: *lo, hi: *hi },
                        Storage::Int(storage.clone()),
                    ));
                }
            }
        }
        match scalar {
            Some((span, ty, storage)) => {
                if te.alts.len() > 1 {
                    self.err(
                        span,
                        "`bool` and integer ranges cannot be joined with other values by `|`",
                    );
                    return None;
                }
                Some((ty, storage))
            }
            None => Some((Ty::Obj(set), Storage::Obj)),
        }
    }

    fn params(&mut self, ps: &[parse::Param], what: &str) -> Vec<ParamInfo> {
        let mut out: Vec<ParamInfo> = Vec::new();
        for p in ps {
            if out.iter().any(|q| q.name == p.name) {
                self.err(
                    p.name.span(),
                    format!("parameter `{}` appears twice in {what}", p.name),
                );
            }
            if self.m.object_names.contains_key(&p.name.to_string()) {
                self.err(
                    p.name.span(),
                    format!(
                        "parameter `{}` has the name of an object; rename it",
                        p.name
                    ),
                );
            }
            if p.name == "value" && what.starts_with("state variable") {
                self.err(
                    p.name.span(),
                    "`value` is reserved for the value of a fact; rename the parameter",
                );
            }
            if let Some((ty, storage)) = self.ty(&p.ty) {
                out.push(ParamInfo {
                    name: p.name.clone(),
                    ty,
                    storage,
                });
            }
        }
        out
    }

    fn declare_callable(&mut self, name: &Ident, c: Callable) {
        if let Some(prev) = self.m.callables.insert(name.to_string(), c) {
            let what = |c: Callable| match c {
                Callable::Var(_) => "a state variable",
                Callable::Rigid(_) => "a rigid relation",
                Callable::Command(_) => "a command",
                Callable::Task(_) => "a task or event",
            };
            self.err(name.span(), format!("`{name}` is declared twice (it is already {}); names of state variables, relations, commands, tasks and events are unique", what(prev)));
        }
    }

    /// A default value, or a rigid tuple element: a constant of `ty`.
    fn constant(&mut self, e: &Expr, ty: &Ty, what: &str) -> Option<Const> {
        let c = match e {
            Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Bool(b),
                ..
            }) => Const::Bool(b.value),
            Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Int(i),
                ..
            }) => Const::Int(i.base10_parse().ok()?),
            Expr::Unary(syn::ExprUnary {
                op: syn::UnOp::Neg(_),
                expr,
                ..
            }) => match &**expr {
                Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Int(i),
                    ..
                }) => Const::Int(-i.base10_parse::<i64>().ok()?),
                _ => {
                    self.err(
                        syn::spanned::Spanned::span(e),
                        format!("the value of {what} must be a constant"),
                    );
                    return None;
                }
            },
            Expr::Path(p) if p.path.get_ident().is_some() => {
                let name = p
                    .path
                    .get_ident()
                    .map(|i| i.to_string())
                    .unwrap_or_default();
                if name == "nil" {
                    Const::Obj(0)
                } else if let Some(id) = self.m.object_names.get(&name) {
                    Const::Obj(*id)
                } else {
                    self.err(
                        syn::spanned::Spanned::span(e),
                        format!("unknown object `{name}`"),
                    );
                    return None;
                }
            }
            _ => {
                self.err(syn::spanned::Spanned::span(e), format!("the value of {what} must be a constant: an object, `nil`, `true`, `false` or an integer"));
                return None;
            }
        };
        if !self.m.const_in(c, ty) {
            let shown = match c {
                Const::Obj(id) => self.m.obj_name(id),
                Const::Bool(b) => b.to_string(),
                Const::Int(v) => v.to_string(),
            };
            self.err(
                syn::spanned::Spanned::span(e),
                format!(
                    "`{shown}` is outside the range of {what} ({})",
                    self.m.describe(ty)
                ),
            );
            return None;
        }
        Some(c)
    }

    fn first_value(&self, ty: &Ty) -> Const {
        match ty {
            Ty::Bool => Const::Bool(false),
            Ty::Int { lo, hi } => Const::Int(if *lo <= 0 && 0 <= *hi { 0 } else { *lo }),
            Ty::Obj(s) => {
                if s.nil {
                    Const::Obj(0)
                } else if let Some(t) = s.types.iter().next() {
                    Const::Obj(self.m.types[*t].first)
                } else {
                    Const::Obj(s.syms.iter().next().copied().unwrap_or(0))
                }
            }
        }
    }
}

/// Checks the declarations and builds the model. Errors are pushed, and the model is still
/// returned as far as it could be built.
pub fn analyse(d: &parse::Decls, errors: &mut Vec<syn::Error>) -> Model {
    let mut a = Analyser {
        errors: Vec::new(),
        m: Model {
            types: Vec::new(),
            objects: Vec::new(),
            vars: Vec::new(),
            rigids: Vec::new(),
            commands: Vec::new(),
            tasks: Vec::new(),
            methods: Vec::new(),
            callables: BTreeMap::new(),
            type_names: BTreeMap::new(),
            object_names: BTreeMap::new(),
            hash: 0,
        },
    };

    // Object types and their objects, numbered in declaration order from 1.
    for t in &d.types {
        if !is_upper(&t.name) {
            a.err(
                t.name.span(),
                format!(
                    "object type `{}` must start with an upper-case letter",
                    t.name
                ),
            );
        }
        let index = a.m.types.len();
        if a.m.type_names.insert(t.name.to_string(), index).is_some() {
            a.err(
                t.name.span(),
                format!("object type `{}` is declared twice", t.name),
            );
        }
        let first = a.m.objects.len() as u32 + 1;
        let (count, named) = match &t.objects {
            Objects::Named(names) => {
                if names.is_empty() {
                    a.err(
                        t.name.span(),
                        format!("object type `{}` has no objects", t.name),
                    );
                }
                for n in names {
                    if is_upper(n) {
                        a.err(
                            n.span(),
                            format!("object `{n}` must start with a lower-case letter"),
                        );
                    }
                    a.declare_object(Some(n.clone()), n.to_string(), Some(index));
                }
                (names.len() as u32, true)
            }
            Objects::Counted(lit) => {
                let n: u32 = lit.base10_parse().unwrap_or(0);
                if n == 0 || n > 4096 {
                    a.err(lit.span(), "a counted object type holds 1 to 4096 objects");
                }
                let lower = t.name.to_string().to_lowercase();
                for k in 0..n {
                    a.declare_object(None, format!("{lower}{k}"), Some(index));
                }
                (n, false)
            }
        };
        a.m.types.push(ObjType {
            docs: t.docs.clone(),
            name: t.name.clone(),
            first,
            count,
            named,
        });
    }
    if a.m.objects.len() >= u16::MAX as usize {
        a.err(Span::call_site(), "a domain holds at most 65534 objects");
    }

    // State variables.
    for v in &d.vars {
        let params = a.params(&v.params, &format!("state variable `{}`", v.name));
        for p in &params {
            if a.m.single_type(&p.ty).is_none() {
                let s = v
                    .params
                    .iter()
                    .find(|q| q.name == p.name)
                    .map(|q| q.ty.span)
                    .unwrap_or(p.name.span());
                a.err(
                    s,
                    format!(
                        "a parameter of state variable `{}` ranges over one object type",
                        v.name
                    ),
                );
            }
        }
        let Some((ty, storage)) = a.ty(&v.range) else {
            continue;
        };
        let default = match &v.default {
            Some(e) => a
                .constant(e, &ty, &format!("`{}`", v.name))
                .unwrap_or(Const::Bool(false)),
            None => a.first_value(&ty),
        };
        a.declare_callable(&v.name, Callable::Var(a.m.vars.len()));
        a.m.vars.push(Var {
            docs: v.docs.clone(),
            name: v.name.clone(),
            params,
            ty,
            storage,
            default,
        });
    }

    // Rigid relations: truth tables.
    for r in &d.rigids {
        let params = a.params(&r.params, &format!("relation `{}`", r.name));
        let mut dims = Vec::new();
        for p in &params {
            match a.m.single_type(&p.ty) {
                Some(t) => dims.push(t),
                None => a.err(
                    p.name.span(),
                    format!(
                        "a parameter of relation `{}` ranges over one object type",
                        r.name
                    ),
                ),
            }
        }
        let size: usize = dims.iter().map(|t| a.m.types[*t].count as usize).product();
        let mut table = vec![false; if dims.len() == params.len() { size } else { 0 }];
        if dims.len() == params.len() {
            for tuple in &r.tuples {
                if tuple.len() != dims.len() {
                    let span = tuple.first().map(|i| i.span()).unwrap_or(r.name.span());
                    a.err(
                        span,
                        format!(
                            "relation `{}` takes {} objects per tuple, found {}",
                            r.name,
                            dims.len(),
                            tuple.len()
                        ),
                    );
                    continue;
                }
                let mut index = 0usize;
                let mut ok = true;
                for (obj, t) in tuple.iter().zip(&dims) {
                    let (first, end) = a.m.type_range(*t);
                    match a.m.object_names.get(&obj.to_string()) {
                        Some(id) if *id >= first && *id < end => {
                            index = index * a.m.types[*t].count as usize + (*id - first) as usize;
                        }
                        Some(_) => {
                            a.err(
                                obj.span(),
                                format!("`{obj}` is not a {}", a.m.types[*t].name),
                            );
                            ok = false;
                        }
                        None => {
                            a.err(obj.span(), format!("unknown object `{obj}`"));
                            ok = false;
                        }
                    }
                }
                if ok {
                    table[index] = true;
                }
            }
        }
        a.declare_callable(&r.name, Callable::Rigid(a.m.rigids.len()));
        a.m.rigids.push(Rigid {
            docs: r.docs.clone(),
            name: r.name.clone(),
            params,
            table,
        });
    }

    // Commands, tasks, events.
    for (list, kind) in [
        (&d.commands, SigKind::Command),
        (&d.tasks, SigKind::Task),
        (&d.events, SigKind::Event),
        (&d.goals, SigKind::Goal),
    ] {
        for s in list {
            let what = match kind {
                SigKind::Command => "command",
                SigKind::Task => "task",
                SigKind::Event => "event",
                SigKind::Goal => "goal",
            };
            let params = a.params(&s.params, &format!("{what} `{}`", s.name));
            if kind == SigKind::Task || kind == SigKind::Event {
                let model = s
                    .pre
                    .as_ref()
                    .map(syn::spanned::Spanned::span)
                    .or(s.eff.as_ref().map(|(kw, _)| kw.span()));
                if let Some(span) = model {
                    a.err(span, format!("only commands have descriptive models; {what} `{}` is refined by methods", s.name));
                }
            }
            if let (Some(mark), SigKind::Command) = (&s.external, kind) {
                a.err(mark.span(), format!("only tasks, events and goals come from the wire; command `{}` cannot be external", s.name));
            }
            let sig = Signature {
                external: s.external.is_some(),
                docs: s.docs.clone(),
                name: s.name.clone(),
                params,
                kind,
                pre: s.pre.clone(),
                eff: s.eff.as_ref().map(|(_, stmts)| stmts.clone()),
                priority: match (&s.priority, kind) {
                    (None, _) => 0,
                    (Some(p), SigKind::Task | SigKind::Event) => match p.base10_parse::<u8>() {
                        Ok(v) => v,
                        Err(_) => {
                            a.err(p.span(), "a priority is a number from 0 to 255");
                            0
                        }
                    },
                    (Some(p), _) => {
                        a.err(p.span(), format!("only tasks and events have a priority on the agenda; {what} `{}` has none", s.name));
                        0
                    }
                },
            };
            if kind == SigKind::Command {
                a.declare_callable(&s.name, Callable::Command(a.m.commands.len()));
                a.m.commands.push(sig);
            } else {
                a.declare_callable(&s.name, Callable::Task(a.m.tasks.len()));
                a.m.tasks.push(sig);
            }
        }
    }

    // Method headers.
    let mut offset: u32 = 0;
    let mut method_names = BTreeSet::new();
    for md in &d.methods {
        if !method_names.insert(md.name.to_string()) {
            a.err(
                md.name.span(),
                format!("method `{}` is declared twice", md.name),
            );
        }
        let params = a.params(&md.params, &format!("method `{}`", md.name));
        let target = match a.m.callables.get(&md.target.to_string()).copied() {
            Some(Callable::Task(t)) => t,
            Some(_) => {
                a.err(md.target.span(), format!("`{}` is not a task or event; a method serves a task declared in `task!` or an event declared in `event!`", md.target));
                continue;
            }
            None => {
                a.err(
                    md.target.span(),
                    format!(
                        "unknown task `{}`; declare it in `task!` or `event!`",
                        md.target
                    ),
                );
                continue;
            }
        };
        let task_params: Vec<(Ident, Ty)> = a.m.tasks[target]
            .params
            .iter()
            .map(|p| (p.name.clone(), p.ty.clone()))
            .collect();
        if md.target_args.len() != task_params.len() {
            let span = md
                .target_args
                .first()
                .map(|i| i.span())
                .unwrap_or(md.target.span());
            a.err(
                span,
                format!(
                    "task `{}` takes {} argument{}, found {}",
                    md.target,
                    task_params.len(),
                    if task_params.len() == 1 { "" } else { "s" },
                    md.target_args.len()
                ),
            );
            continue;
        }
        let mut bound = Vec::new();
        for (arg, (_, tty)) in md.target_args.iter().zip(&task_params) {
            match params.iter().position(|p| p.name == *arg) {
                Some(j) => {
                    if bound.contains(&j) {
                        a.err(arg.span(), format!("parameter `{arg}` is bound twice by the task"));
                    }
                    if !a.m.subset(tty, &params[j].ty) {
                        a.err(arg.span(), format!("parameter `{arg}` is {} but task `{}` gives it {}", a.m.describe(&params[j].ty), md.target, a.m.describe(tty)));
                    }
                    bound.push(j);
                }
                None => a.err(arg.span(), format!("`{arg}` is not a parameter of method `{}`; the task's arguments name the method's parameters", md.name)),
            }
        }
        let mut free = Vec::new();
        let mut count: u64 = 1;
        for (j, p) in params.iter().enumerate() {
            if bound.contains(&j) {
                continue;
            }
            let n = match (&p.ty, a.m.single_type(&p.ty)) {
                (_, Some(t)) => a.m.types[t].count as u64,
                (Ty::Bool, _) => 2,
                _ => {
                    a.err(p.name.span(), format!("parameter `{}` is not bound by the task, so Instances enumerates it: give it one object type or `bool`", p.name));
                    1
                }
            };
            count *= n;
            free.push(j);
        }
        if offset as u64 + count > u16::MAX as u64 {
            a.err(md.name.span(), format!("method `{}` has {count} instances, which brings the domain past 65535 method instances; bind more parameters through the task", md.name));
            count = 0;
        }
        a.m.methods.push(MethodInfo {
            docs: md.docs.clone(),
            name: md.name.clone(),
            params,
            target,
            bound,
            free,
            offset,
            count: count as u32,
            pre: md.pre.clone(),
            stop: md.stop.clone(),
            body: md.body.clone(),
        });
        offset += count as u32;
    }

    a.m.hash = hash(&a.m);
    errors.append(&mut a.errors);
    a.m
}

/// FNV-1a over a canonical description of what crosses the wire: types, objects, variables,
/// commands, tasks and events, with their parameters and ranges.
fn hash(m: &Model) -> u32 {
    let mut text = String::new();
    for t in &m.types {
        text += &format!("type {} {} {};", t.name, t.first, t.count);
    }
    for o in &m.objects {
        text += &format!("obj {};", o.name);
    }
    let sig = |name: &Ident, ps: &[ParamInfo]| {
        let ps: Vec<String> = ps
            .iter()
            .map(|p| format!("{}:{}", p.name, m.describe(&p.ty)))
            .collect();
        format!("{name}({})", ps.join(","))
    };
    for v in &m.vars {
        text += &format!("var {}->{};", sig(&v.name, &v.params), m.describe(&v.ty));
    }
    for s in m.commands.iter().chain(&m.tasks) {
        text += &format!("{:?} {};", s.kind, sig(&s.name, &s.params));
    }
    let mut h: u32 = 0x811c_9dc5;
    for b in text.bytes() {
        h ^= b as u32;
        h = h.wrapping_mul(0x0100_0193);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn model(tokens: proc_macro2::TokenStream) -> (Model, Vec<String>) {
        let mut errors = Vec::new();
        let d = parse::domain(tokens, &mut errors).unwrap();
        let m = analyse(&d.decls, &mut errors);
        (m, errors.into_iter().map(|e| e.to_string()).collect())
    }

    #[test]
    fn objects_are_numbered_from_one_and_symbols_follow() {
        let (m, errors) = model(quote! { mod d { state! {
            type Robot = { r1, r2 };
            type Location = { l1 };
            pos(r: Robot) -> Location | unknown = unknown;
        } } });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(m.object_names["r1"], 1);
        assert_eq!(m.object_names["l1"], 3);
        assert_eq!(m.object_names["unknown"], 4);
        assert_eq!(m.vars[0].default, Const::Obj(4));
    }

    #[test]
    fn subset_and_overlap_of_ranges() {
        let (m, _) = model(quote! { mod d { state! {
            type A = { a1 };
            type B = { b1 };
            x(a: A) -> A | B | nil;
        } } });
        let a = Ty::Obj(ObjSet {
            types: [0].into(),
            ..Default::default()
        });
        let b = Ty::Obj(ObjSet {
            types: [1].into(),
            ..Default::default()
        });
        let x = m.vars[0].ty.clone();
        assert!(m.subset(&a, &x));
        assert!(!m.subset(&x, &a));
        assert!(m.overlap(&x, &a));
        assert!(!m.overlap(&a, &b));
        assert!(m.subset(&Ty::Int { lo: 1, hi: 2 }, &Ty::Int { lo: 0, hi: 100 }));
        assert!(!m.overlap(&Ty::Int { lo: 101, hi: 150 }, &Ty::Int { lo: 0, hi: 100 }));
    }

    #[test]
    fn default_out_of_range_is_an_error() {
        let (_, errors) = model(quote! { mod d { state! {
            type R = { r1 };
            battery(r: R) -> u8 in 0..=100 = 150;
        } } });
        assert_eq!(
            errors,
            ["`150` is outside the range of `battery` (integer in 0..=100)"]
        );
    }

    #[test]
    fn external_marks_are_kept_apart_from_the_docs() {
        let (m, errors) = model(quote! { mod d {
            state! { type L = { l1 }; }
            task! { /// Go.
                    #[external] go(l: L); step(l: L); }
            event! { #[external] alarm(l: L); }
        } });
        assert!(errors.is_empty(), "{errors:?}");
        let marks: Vec<bool> = m.tasks.iter().map(|t| t.external).collect();
        assert_eq!(marks, [true, false, true]);
        assert_eq!(m.tasks[0].docs.len(), 1, "the doc stays, the mark does not");
    }

    #[test]
    fn free_parameters_multiply_instances() {
        let (m, errors) = model(quote! { mod d {
            state! { type R = { r1, r2, r3 }; type L = { l1, l2 }; }
            event! { alarm(l: L); }
            method! { m(r: R, l: L, b: bool) for alarm(l) { } }
        } });
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(m.methods[0].count, 6);
        assert_eq!(m.methods[0].free, [0, 2]);
        assert_eq!(m.methods[0].bound, [1]);
    }
}
