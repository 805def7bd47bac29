//! Stage 2: names and types of the declarations.
//!
//! Objects get their global numbers (0 is `nil`), ranges become [`Ty`] sets, every call name is
//! resolved once, and method headers are checked against the task they serve. Bodies are checked
//! in [`crate::lower`], which needs this model.

use crate::parse::{self, Alt, TypeExpr};
use crate::suggest;
use proc_macro2::Span;
use std::collections::BTreeMap;
use syn::{Expr, Ident};

mod methods;
mod model;
mod objects;
mod reserves;
mod signatures;
mod state;
mod unread;

pub use model::*;
pub use reserves::RESERVE_MAX;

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
            if let Some(prev) = self.m.object_names.insert(name.clone(), id) {
                let first = self.m.objects[prev as usize - 1]
                    .ident
                    .as_ref()
                    .map_or(i.span(), Ident::span);
                self.err(
                    i.span(),
                    format!(
                        "object `{name}` is declared twice; object names are unique across types; {}",
                        suggest::first_at(first)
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
        // Names listed side by side in one range are all meant (`ripe | unripe`).
        let listed: Vec<String> = te
            .alts
            .iter()
            .filter_map(|a| match a {
                Alt::Name(i) => Some(i.to_string()),
                _ => None,
            })
            .collect();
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
                        let declare =
                            format!("; declare it in `state!` with `type {name} = {{ ... }};`");
                        let hint = suggest::hint_or(
                            &name,
                            self.m.type_names.keys().map(String::as_str),
                            &declare,
                        );
                        self.err(i.span(), format!("unknown object type `{name}`{hint}"));
                        return None;
                    } else if let Some(id) = self.m.object_names.get(&name) {
                        set.syms.insert(*id);
                    } else {
                        self.new_symbol(i, &listed);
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
                    let kind = IntKind::from_name(&storage.to_string()).unwrap_or(IntKind::I32);
                    let (min, max) = kind.bounds();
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
                    scalar = Some((*span, Ty::Int { lo: *lo, hi: *hi }, Storage::Int(kind)));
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

    /// A symbol a range names for the first time: if it is near a symbol or object already
    /// declared, it is likely a misspelling of it that would silently make a new value, so it is
    /// warned about (two near names may both be meant: `open`, `opened`). Not a name `listed`
    /// beside it in the same range: those are meant together (`ripe | unripe`).
    fn new_symbol(&mut self, i: &Ident, listed: &[String]) {
        let name = i.to_string();
        let known = self
            .m
            .objects
            .iter()
            .filter(|o| o.ident.is_some() && !listed.contains(&o.name))
            .map(|o| o.name.as_str());
        if let Some(near) = suggest::closest(&name, known) {
            let what = match self
                .m
                .object_names
                .get(near)
                .map(|id| self.m.objects[*id as usize - 1].ty)
            {
                Some(Some(t)) => format!("object of `{}`", self.m.types[t].name),
                _ => "symbol".to_string(),
            };
            self.m.warnings.push(crate::error::Warning {
                span: i.span(),
                item: "new_symbol_near_a_known_one",
                note: format!("`{name}` is a new symbol (a range declares a lower-case name it is the first to use), and it is near the {what} `{near}`; did you mean `{near}`? If both are meant, rename one further apart"),
            });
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
        if let Some(prev) = self.m.callables.get(&name.to_string()).copied() {
            let first = match prev {
                Callable::Var(k) => self.m.vars[k].name.span(),
                Callable::Rigid(k) => self.m.rigids[k].name.span(),
                Callable::Command(k) => self.m.commands[k].name.span(),
                Callable::Task(k) => self.m.tasks[k].name.span(),
                Callable::Function(k) => self.m.functions[k].name.span(),
            };
            let what = |c: Callable| match c {
                Callable::Var(_) => "a state variable",
                Callable::Rigid(_) => "a rigid relation",
                Callable::Command(_) => "a command",
                Callable::Task(_) => "a task or event",
                Callable::Function(_) => "a derived function",
            };
            self.err(name.span(), format!("`{name}` is declared twice (it is already {}); names of state variables, relations, commands, tasks and events are unique; {}", what(prev), suggest::first_at(first)));
            return;
        }
        self.m.callables.insert(name.to_string(), c);
    }

    /// Derived functions: their names, parameters and ranges (bodies are checked where they
    /// are lowered).
    fn functions(&mut self, d: &parse::Decls) {
        for f in &d.functions {
            let params = self.params(&f.params, &format!("derived function `{}`", f.name));
            let Some((ty, _)) = self.ty(&f.range) else {
                continue;
            };
            self.declare_callable(&f.name, Callable::Function(self.m.functions.len()));
            self.m.functions.push(Function {
                name: f.name.clone(),
                params,
                ty,
                body: f.body.clone(),
                recursive: false,
                calls: Vec::new(),
                lowered: None,
            });
        }
        let names: Vec<Ident> = self.m.functions.iter().map(|f| f.name.clone()).collect();
        for f in &mut self.m.functions {
            let body = quote::ToTokens::to_token_stream(&f.body);
            f.calls = (0..names.len())
                .filter(|&j| calls(body.clone(), &names[j]))
                .collect();
            f.recursive = f.calls.iter().any(|&j| names[j] == f.name);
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
                    let hint = self.object_hint(&name);
                    self.err(
                        syn::spanned::Spanned::span(e),
                        format!("unknown object `{name}`{hint}"),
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

    /// "Did you mean" among the objects and symbols, and `nil`.
    fn object_hint(&self, name: &str) -> String {
        let names = self.m.object_names.keys().map(String::as_str);
        suggest::hint(name, names.chain(["nil"]))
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
            functions: Vec::new(),
            callables: BTreeMap::new(),
            type_names: BTreeMap::new(),
            object_names: BTreeMap::new(),
            hash: 0,
            warnings: Vec::new(),
        },
    };

    a.objects(d);
    a.state(d);
    a.signatures(d);
    a.functions(d);
    a.method_headers(d);
    a.unread_elsewhere(d);
    a.m.hash = crate::hash::domain_hash(&a.m);
    errors.append(&mut a.errors);
    a.m
}

/// Whether `tokens` call `name`: the name followed by a parenthesised group, at any depth.
fn calls(tokens: proc_macro2::TokenStream, name: &syn::Ident) -> bool {
    use proc_macro2::{Delimiter, TokenTree};
    let mut prev_is_name = false;
    for t in tokens {
        match &t {
            TokenTree::Group(g) => {
                if prev_is_name && g.delimiter() == Delimiter::Parenthesis {
                    return true;
                }
                if calls(g.stream(), name) {
                    return true;
                }
                prev_is_name = false;
            }
            TokenTree::Ident(i) => prev_is_name = i == name,
            _ => prev_is_name = false,
        }
    }
    false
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
    fn a_capacity_type_numbers_its_whole_capacity_and_rigid_variables_are_marked() {
        let (m, errors) = model(quote! { mod d { state! {
            type Robot = { r1 };
            type Place = ..=8;
            type Tool = { t1 };
            rigid road(a: Place, b: Place);
            rigid dist(a: Place, b: Place) -> u8 in 0..=9;
            at(r: Robot) -> Option<Place> = nil;
        } } });
        assert!(errors.is_empty(), "{errors:?}");
        assert!(m.types[1].capacity && !m.types[0].capacity);
        assert_eq!((m.types[1].first, m.types[1].count), (2, 8));
        assert_eq!(
            m.object_names["t1"], 10,
            "objects after a capacity follow all of it"
        );
        let kinds: Vec<Option<bool>> = m.vars.iter().map(|v| v.rigid.map(|r| r.relation)).collect();
        assert_eq!(kinds, [Some(true), Some(false), None]);
        assert_eq!(m.vars[0].ty, Ty::Bool);
        assert_eq!(
            m.capacity_types()
                .map(|(k, t)| (k, t.name.to_string()))
                .collect::<Vec<_>>(),
            [(0, "Place".to_string())]
        );
    }

    #[test]
    fn a_capacity_past_4096_is_an_error() {
        let (_, errors) = model(quote! { mod d { state! { type Place = ..=4097; } } });
        assert_eq!(
            errors,
            ["a capacity is 1 to 4096 objects: write `..=N` with N in 1..=4096"]
        );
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
