//! Kept derived functions: a recursive `bool` function of one object (of a type of more than
//! 64, where walks can be long) whose body reads the
//! state only at its parameter (`done(b) = pos(b) == goal(b) && (goal(b) == table ||
//! done(goal(b)))`) is also kept in the state, a value per object, updated where a fact
//! changes what it reads; a call outside the function reads the kept value instead of walking
//! its loop, so its cost no longer grows with the length of the chain it follows.
//!
//! The kept value of `o` is always what the function's loop gives for `o` (its failure too):
//! a fact on `v(k)` that the function reads changes the loop's value at `k` only, and then at
//! the objects whose recursive call names `k` (found by a scan of the type, only where the
//! value changed), and so on. What the update cannot follow in its bounds (more than
//! [`WORK`] objects waiting, or more changes than objects: the calls cycle) marks the kept
//! values stale, and calls walk the loop again until the next fact recomputes them all. A
//! state not yet touched by a fact (`State::INITIAL`, `State::build`) is stale too.
//!
//! A problem whose kept types have 64 active objects or fewer (a capacity type's problem
//! of a few objects) keeps nothing at all: its first fact marks the kept values off, and its
//! walks and scans, short there, run as they did (measured on the blocks world: keeping costs
//! more per node than it saves at 50 blocks, less at 100).
//!
//! Where a recursive call's argument is a variable at the parameter (`goal(b)`), that variable
//! is kept inverted too (a list per object of the objects whose `goal` it is), so the objects
//! calling one that changed are found without a scan.
//!
//! Kept quantifiers: an `if exists(|b: T| cond)` of a body over more than 64 objects, whose
//! condition reads the state at `b` or at `w(b)` for an inverted `w`, and calls kept functions
//! there only (`todo(b) && done(goal(b)) && clear(goal(b)) == true`), keeps its condition's
//! value per object and a bit set of the objects where it holds (or has no value); a fact
//! recomputes it at the objects that read what changed, a kept function's change at those that
//! call it, and the quantifier takes the first set bit (a word at a time) instead of scanning
//! from the first object. Its first witness is the scan's; where the first has no value, the
//! scan runs and fails as before.

use super::*;
use crate::lower::{EKind, TExpr};
use std::collections::BTreeSet;

/// The objects an update keeps waiting at most.
const WORK: usize = 32;

/// A quantifier's condition kept in the state: its key (the quantifier as written), its
/// type, the condition over parameter 0, and what it reads and calls, each at the object or
/// through an inverted variable.
pub(super) struct KeptCond {
    pub key: String,
    pub ty: usize,
    pub cond: TExpr,
    pub vars: BTreeSet<(usize, Option<usize>)>,
    pub fns: BTreeSet<(usize, Option<usize>)>,
}

/// A quantifier's key: its local, type and condition.
fn cond_key(local: usize, ty: usize, cond: &TExpr) -> String {
    format!("{local}/{ty}/{cond:?}")
}

/// `e` with local `local` as parameter 0; `None` where it names another parameter, local or
/// bound variable.
fn subst(e: &TExpr, local: usize) -> Option<TExpr> {
    let sub = |a: &TExpr| subst(a, local).map(Box::new);
    let kind = match &e.kind {
        EKind::Local(l) if *l == local => EKind::Param(0),
        EKind::Const(c) => EKind::Const(*c),
        EKind::Read { var, args } => EKind::Read {
            var: *var,
            args: args
                .iter()
                .map(|a| subst(a, local))
                .collect::<Option<_>>()?,
        },
        EKind::Rigid { rel, args } => EKind::Rigid {
            rel: *rel,
            args: args
                .iter()
                .map(|a| subst(a, local))
                .collect::<Option<_>>()?,
        },
        EKind::Call { f, args, again } => EKind::Call {
            f: *f,
            args: args
                .iter()
                .map(|a| subst(a, local))
                .collect::<Option<_>>()?,
            again: *again,
        },
        EKind::Cmp { op, a, b } => EKind::Cmp {
            op: *op,
            a: sub(a)?,
            b: sub(b)?,
        },
        EKind::Arith { op, a, b } => EKind::Arith {
            op: *op,
            a: sub(a)?,
            b: sub(b)?,
        },
        EKind::And(a, b) => EKind::And(sub(a)?, sub(b)?),
        EKind::Or(a, b) => EKind::Or(sub(a)?, sub(b)?),
        EKind::Not(a) => EKind::Not(sub(a)?),
        EKind::Narrow { inner, to, what } => EKind::Narrow {
            inner: sub(inner)?,
            to: to.clone(),
            what: what.clone(),
        },
        _ => return None,
    };
    Some(TExpr {
        kind,
        ty: e.ty.clone(),
    })
}

/// The pieces of the kept values' items, gathered per inverted variable, kept function and
/// kept quantifier.
#[derive(Default)]
struct Parts {
    fields: Vec<TokenStream>,
    stale: Vec<TokenStream>,
    getters: Vec<TokenStream>,
    keeps: Vec<TokenStream>,
    alls: Vec<TokenStream>,
    relinks: Vec<TokenStream>,
    rebuilds: Vec<TokenStream>,
    checks: Vec<TokenStream>,
    cond_items: Vec<TokenStream>,
    cond_alls: Vec<TokenStream>,
    queries: Vec<TokenStream>,
}

/// A kept function: its number, its parameter's type, the variables its body reads, and
/// the argument of each recursive call in it.
pub(super) struct Kept<'m> {
    pub f: usize,
    pub ty: usize,
    pub reads: BTreeSet<usize>,
    pub calls: Vec<&'m TExpr>,
}

impl Gen<'_> {
    /// The functions kept in the state, in declaration order.
    pub(super) fn kept(&self) -> Vec<Kept<'_>> {
        let mut out = Vec::new();
        for (k, f) in self.m.functions.iter().enumerate() {
            let (true, Some(body), Ty::Bool, [p]) =
                (f.recursive, &f.lowered, &f.ty, f.params.as_slice())
            else {
                continue;
            };
            // Over a word of objects or fewer the walks are short: reading a kept value
            // costs more than they do (measured on the blocks world).
            let Some(ty) = self
                .m
                .single_type(&p.ty)
                .filter(|t| self.m.types[*t].count > 64)
            else {
                continue;
            };
            let mut kept = Kept {
                f: k,
                ty,
                reads: BTreeSet::new(),
                calls: Vec::new(),
            };
            if self.local(k, body, &mut kept) {
                out.push(kept);
            }
        }
        out
    }

    /// Whether `e` reads the state at parameter 0 only and calls no function but `f`,
    /// noting what it reads and the recursive calls' arguments.
    fn local<'m>(&self, f: usize, e: &'m TExpr, kept: &mut Kept<'m>) -> bool {
        match &e.kind {
            EKind::Const(_) | EKind::Param(0) => true,
            EKind::Param(_) | EKind::Local(_) | EKind::Bound(_) | EKind::Quant { .. } => false,
            EKind::Read { var, args } => {
                kept.reads.insert(*var);
                matches!(args.as_slice(), [a] if matches!(a.kind, EKind::Param(0)))
            }
            EKind::Rigid { args, .. } => args.iter().all(|a| self.local(f, a, kept)),
            EKind::Cmp { a, b, .. } | EKind::And(a, b) | EKind::Or(a, b) => {
                self.local(f, a, kept) && self.local(f, b, kept)
            }
            EKind::Arith { a, b, .. } => self.local(f, a, kept) && self.local(f, b, kept),
            EKind::Not(a) => self.local(f, a, kept),
            EKind::Narrow { inner, .. } => self.local(f, inner, kept),
            EKind::Call { f: g, args, .. } => {
                if *g != f || args.len() != 1 {
                    return false;
                }
                kept.calls.push(&args[0]);
                self.local(f, &args[0], kept)
            }
        }
    }

    /// The variable `w` where a recursive call's argument is `w(p)`, of the parameter's type:
    /// the objects calling `q` are then those with `w(b) == q`, kept as a list per object.
    fn via(&self, kept: &Kept, c: &TExpr) -> Option<usize> {
        self.via_ty(kept.ty, c)
    }

    /// [`Self::via`] for objects of type `ty`.
    fn via_ty(&self, ty: usize, c: &TExpr) -> Option<usize> {
        let mut c = c;
        while let EKind::Narrow { inner, .. } = &c.kind {
            c = inner;
        }
        let EKind::Read { var, args } = &c.kind else {
            return None;
        };
        let w = &self.m.vars[*var];
        let one = matches!(args.as_slice(), [a] if matches!(a.kind, EKind::Param(0)));
        let param = matches!(w.params.as_slice(), [p] if self.m.single_type(&p.ty) == Some(ty));
        let value = matches!(&w.ty, Ty::Obj(set) if set.types.contains(&ty));
        let small = self.m.types[ty].count < u32::from(u16::MAX);
        (one && param && value && small).then_some(*var)
    }

    /// The variables kept inverted (a list of the objects per value), with their type.
    fn inverted(&self) -> Vec<(usize, usize)> {
        let mut out: Vec<(usize, usize)> = Vec::new();
        for k in self.kept() {
            for c in &k.calls {
                if let Some(w) = self.via(&k, c) {
                    if !out.iter().any(|(v, _)| *v == w) {
                        out.push((w, k.ty));
                    }
                }
            }
        }
        for c in &self.conds {
            for (_, w) in c.vars.iter().chain(&c.fns) {
                if let Some(w) = *w {
                    if !out.iter().any(|(v, _)| *v == w) {
                        out.push((w, c.ty));
                    }
                }
            }
        }
        out
    }

    /// Around a fact's store on variable `var` at `k` (value `value`): its lists where the
    /// variable is inverted, then the kept functions that read it.
    pub(super) fn kept_around(&self, var: usize, k: &Ident, store: TokenStream) -> TokenStream {
        let keeps = self.kept_updates(var, k);
        let sees = self.cond_updates(var, k);
        if keeps.is_empty() && sees.is_empty() {
            return store;
        }
        let v = &self.m.vars[var];
        let getter = &v.name;
        let relink = format_ident!("__rae_relink_{}", v.name);
        let (was, relink) = if self.inverted().iter().any(|(w, _)| *w == var) {
            (
                quote!(let __rae_was = __rae_s.#getter(#k);),
                quote!(#relink(__rae_s, #k, __rae_was, value);),
            )
        } else {
            (quote!(), quote!())
        };
        quote! {
            #was
            let __rae_r = { #store };
            if __rae_r.is_ok() && !__rae_s.__rae_kept.off {
                if !__rae_s.__rae_kept.ok {
                    __rae_keep_all(__rae_s);
                } else {
                    #relink
                    #(#keeps)*
                    if __rae_s.__rae_kept.ok {
                        #(#sees)*
                    }
                }
            }
            __rae_r
        }
    }

    /// The quantifiers kept after a fact on variable `var` at `k`: each one recomputed at the
    /// objects whose condition reads it.
    fn cond_updates(&self, var: usize, k: &Ident) -> Vec<TokenStream> {
        let mut out = Vec::new();
        for (j, c) in self.conds.iter().enumerate() {
            for (v, w) in &c.vars {
                if *v == var {
                    out.push(self.touch(j, *w, quote!(#k)));
                }
            }
        }
        out
    }

    /// Condition `j` recomputed at `q` (`w` none) or at every object `b` with `w(b) == q`.
    fn touch(&self, j: usize, w: Option<usize>, q: TokenStream) -> TokenStream {
        match w {
            None => {
                let see = format_ident!("__rae_see_{}", j);
                quote!(#see(__rae_s, #q);)
            }
            Some(w) => {
                let touch = format_ident!("__rae_touch_{}_{}", j, self.m.vars[w].name);
                quote!(#touch(__rae_s, #q);)
            }
        }
    }

    /// The quantifiers `if exists(|b: T| cond)` of the bodies over more than 64 objects whose
    /// condition reads the state at `b`, or at `w(b)` for an object-valued `w` of `T` (kept
    /// inverted), and calls kept functions there only: their witnesses are kept in the state,
    /// a bit per object, and the quantifier finds the first.
    pub(super) fn kept_conds(&self, lowered: &[crate::lower::Lowered]) -> Vec<KeptCond> {
        let mut out: Vec<KeptCond> = Vec::new();
        for l in lowered {
            for b in &l.blocks {
                let crate::lower::Term::IfExists {
                    local, ty, cond, ..
                } = &b.term
                else {
                    continue;
                };
                let key = cond_key(*local, *ty, cond);
                // Over a word of objects or fewer a scan costs less than keeping its
                // witnesses (and a board's small domain keeps its code as it was).
                let count = self.m.types[*ty].count;
                if out.iter().any(|c| c.key == key) || count <= 64 || count >= u32::from(u16::MAX) {
                    continue;
                }
                let Some(rewritten) = subst(cond, *local) else {
                    continue;
                };
                let mut c = KeptCond {
                    key,
                    ty: *ty,
                    cond: rewritten,
                    vars: BTreeSet::new(),
                    fns: BTreeSet::new(),
                };
                let e = c.cond.clone();
                if self.cond_ok(&e, &mut c) {
                    out.push(c);
                }
            }
        }
        out
    }

    /// Where a term stands: the object itself (`Some(None)`) or `w(b)` (`Some(Some(w))`).
    fn term(&self, ty: usize, e: &TExpr) -> Option<Option<usize>> {
        let mut c = e;
        while let EKind::Narrow { inner, .. } = &c.kind {
            c = inner;
        }
        match &c.kind {
            EKind::Param(0) => Some(None),
            EKind::Read { .. } => self.via_ty(ty, c).map(Some),
            _ => None,
        }
    }

    /// Whether a kept condition may read `e`, noting what it reads and calls where.
    fn cond_ok(&self, e: &TExpr, c: &mut KeptCond) -> bool {
        match &e.kind {
            EKind::Const(_) | EKind::Param(0) => true,
            EKind::Read { var, args } => {
                let [a] = args.as_slice() else { return false };
                let Some(t) = self.term(c.ty, a) else {
                    return false;
                };
                c.vars.insert((*var, t));
                if let Some(w) = t {
                    c.vars.insert((w, None));
                }
                true
            }
            EKind::Call { f, args, .. } => {
                let [a] = args.as_slice() else { return false };
                if !self.is_kept(*f) || self.kept().iter().any(|k| k.f == *f && k.ty != c.ty) {
                    return false;
                }
                let Some(t) = self.term(c.ty, a) else {
                    return false;
                };
                c.fns.insert((*f, t));
                if let Some(w) = t {
                    c.vars.insert((w, None));
                }
                true
            }
            EKind::Rigid { args, .. } => args.iter().all(|a| self.cond_ok(a, c)),
            EKind::Cmp { a, b, .. }
            | EKind::And(a, b)
            | EKind::Or(a, b)
            | EKind::Arith { a, b, .. } => self.cond_ok(a, c) && self.cond_ok(b, c),
            EKind::Not(a) => self.cond_ok(a, c),
            EKind::Narrow { inner, .. } => self.cond_ok(inner, c),
            _ => false,
        }
    }

    /// The kept condition of an `if exists` of the bodies, by its number.
    pub(super) fn kept_cond(&self, local: usize, ty: usize, cond: &TExpr) -> Option<usize> {
        let key = cond_key(local, ty, cond);
        self.conds.iter().position(|c| c.key == key)
    }

    /// Whether function `f` is kept in the state.
    pub(super) fn is_kept(&self, f: usize) -> bool {
        self.kept().iter().any(|k| k.f == f)
    }

    /// The state's field of kept values (none without kept functions) and its initial value.
    pub(super) fn kept_field(&self) -> Option<(TokenStream, TokenStream)> {
        if self.kept().is_empty() && self.conds.is_empty() {
            return None;
        }
        Some((
            quote!(/// The kept derived functions' values.
                __rae_kept: __RaeKept),
            quote!(__rae_kept: __RaeKept::STALE),
        ))
    }

    /// The state's fields and initial values with the kept values' where there are any.
    pub(super) fn with_kept_field(
        &self,
        mut fields: Vec<TokenStream>,
        mut defaults: Vec<TokenStream>,
    ) -> (Vec<TokenStream>, Vec<TokenStream>) {
        if let Some((field, default)) = self.kept_field() {
            fields.push(field);
            defaults.push(default);
        }
        (fields, defaults)
    }

    /// The kept values' type, their reads and updates.
    pub(super) fn kept_items(&self) -> TokenStream {
        let kept = self.kept();
        if kept.is_empty() && self.conds.is_empty() {
            return quote!();
        }
        let mut p = Parts::default();
        for (w, ty) in self.inverted() {
            self.inverse_parts(w, ty, &mut p);
        }
        for k in &kept {
            self.function_parts(k, &mut p);
        }
        for (j, c) in self.conds.iter().enumerate() {
            self.cond_parts(j, c, &mut p);
        }
        let Parts {
            fields,
            stale,
            getters,
            keeps,
            alls,
            relinks,
            rebuilds,
            checks,
            cond_items,
            cond_alls,
            queries,
        } = p;
        let kept_type = Self::kept_type(&fields, &stale);
        let mut types: Vec<usize> = kept.iter().map(|k| k.ty).collect();
        types.extend(self.conds.iter().map(|c| c.ty));
        types.sort_unstable();
        types.dedup();
        let big: Vec<&Ident> = types.iter().map(|t| &self.m.types[*t].name).collect();
        quote! {
            #(#cond_items)*
            #kept_type
            impl State {
                #(#getters)*
                #(#queries)*
                /// Whether every kept value is what its function's loop gives, or the kept
                /// values are stale (so not read): for tests of the updates.
                #[doc(hidden)]
                pub fn __rae_kept_agree(&self) -> bool {
                    if !self.__rae_kept.ok {
                        return true;
                    }
                    #(#checks)*
                    true
                }
                /// Whether the kept values are current (read in place of the loops).
                #[doc(hidden)]
                pub fn __rae_kept_current(&self) -> bool {
                    self.__rae_kept.ok
                }
            }
            /// Every kept value computed again from the loops: the kept values are current.
            #[allow(unused_parens, clippy::all)]
            fn __rae_keep_all(__rae_s: &mut State) {
                __rae_s.__rae_kept.ok = false;
                // A problem of a word of objects or fewer (of a capacity type) keeps nothing:
                // its walks and scans are short, and keeping costs more.
                if !(false #(|| #big::count(__rae_s) > 64)*) {
                    __rae_s.__rae_kept.off = true;
                    return;
                }
                #(#rebuilds)*
                #(#alls)*
                #(#cond_alls)*
                __rae_s.__rae_kept.ok = true;
            }
            #(#relinks)*
            #(#keeps)*
        }
    }

    /// An inverted variable's lists: their fields, update, rebuild and check.
    fn inverse_parts(&self, w: usize, ty: usize, p: &mut Parts) {
        let v = &self.m.vars[w];
        let getter = &v.name;
        let first = format_ident!("__rae_first_{}", v.name);
        let next = format_ident!("__rae_next_{}", v.name);
        let relink = format_ident!("__rae_relink_{}", v.name);
        let n = Literal::usize_unsuffixed(self.m.types[ty].count as usize);
        let t = &self.m.types[ty].name;
        p.fields.push(quote!(#first: [u16; #n]));
        p.fields.push(quote!(#next: [u16; #n]));
        p.stale.push(quote!(#first: [u16::MAX; #n]));
        p.stale.push(quote!(#next: [u16::MAX; #n]));
        p.relinks.push(quote! {
            /// Object `b` moves from the list of `was` to that of `now`.
            #[allow(clippy::all)]
            fn #relink(__rae_s: &mut State, __rae_b: Obj, __rae_was: ::core::option::Option<Obj>, __rae_now: Obj) {
                const END: u16 = u16::MAX;
                let ::core::option::Option::Some(__rae_bi) = #t::index(__rae_b) else { return };
                let __rae_k = &mut __rae_s.__rae_kept;
                if let ::core::option::Option::Some(__rae_oi) = __rae_was.and_then(#t::index) {
                    let mut __rae_prev: ::core::option::Option<usize> = ::core::option::Option::None;
                    let mut __rae_c = __rae_k.#first.get(__rae_oi).copied().unwrap_or(END);
                    let mut __rae_left = #n;
                    while __rae_c != END && __rae_left > 0 {
                        __rae_left -= 1;
                        let __rae_after = __rae_k.#next.get(__rae_c as usize).copied().unwrap_or(END);
                        if __rae_c as usize == __rae_bi {
                            let __rae_at = match __rae_prev {
                                ::core::option::Option::None => __rae_k.#first.get_mut(__rae_oi),
                                ::core::option::Option::Some(__rae_p) => __rae_k.#next.get_mut(__rae_p),
                            };
                            if let ::core::option::Option::Some(__rae_at) = __rae_at {
                                *__rae_at = __rae_after;
                            }
                            break;
                        }
                        __rae_prev = ::core::option::Option::Some(__rae_c as usize);
                        __rae_c = __rae_after;
                    }
                }
                if let ::core::option::Option::Some(__rae_vi) = #t::index(__rae_now) {
                    let __rae_head = __rae_k.#first.get(__rae_vi).copied().unwrap_or(END);
                    if let ::core::option::Option::Some(__rae_x) = __rae_k.#next.get_mut(__rae_bi) {
                        *__rae_x = __rae_head;
                    }
                    if let ::core::option::Option::Some(__rae_x) = __rae_k.#first.get_mut(__rae_vi) {
                        *__rae_x = __rae_bi as u16;
                    }
                }
            }
        });
        p.checks
            .push(Self::inverse_check(getter, t, &first, &next, &n));
        p.rebuilds.push(quote! {
            __rae_s.__rae_kept.#first = [u16::MAX; #n];
            __rae_s.__rae_kept.#next = [u16::MAX; #n];
            let mut __rae_i = 0usize;
            while __rae_i < #t::count(__rae_s) {
                if let ::core::option::Option::Some(__rae_b) = #t::nth(__rae_i) {
                    let __rae_now = __rae_s.#getter(__rae_b);
                    if let ::core::option::Option::Some(__rae_now) = __rae_now {
                        #relink(__rae_s, __rae_b, ::core::option::Option::None, __rae_now);
                    }
                }
                __rae_i += 1;
            }
        });
    }

    /// A kept function's values: their field, read, rebuild, check and update.
    fn function_parts(&self, k: &Kept, p: &mut Parts) {
        let func = &self.m.functions[k.f];
        let name = &func.name;
        let field = format_ident!("{}", name);
        let n = Literal::usize_unsuffixed(self.m.types[k.ty].count as usize);
        let t = &self.m.types[k.ty].name;
        let looped = format_ident!("__rae_fn_{}", name);
        let get = format_ident!("__rae_kept_{}", name);
        p.fields.push(quote!(#field: [u8; #n]));
        p.stale.push(quote!(#field: [2; #n]));
        p.getters.push(quote! {
            /// The kept value of the function at `o`, where it is kept and current.
            #[inline]
            #[allow(dead_code)]
            fn #get(&self, o: Obj) -> ::core::option::Option<::core::option::Option<bool>> {
                if !self.__rae_kept.ok || !#t::live(self, o) {
                    return ::core::option::Option::None;
                }
                let i = #t::index(o)?;
                self.__rae_kept.#field.get(i).map(|v| __RaeKept::value(*v))
            }
        });
        p.alls.push(quote! {
            let mut __rae_i = 0usize;
            while __rae_i < #t::count(__rae_s) {
                if let ::core::option::Option::Some(__rae_o) = #t::nth(__rae_i) {
                    let __rae_v = __RaeKept::code(#looped(__rae_s, __rae_o));
                    if let ::core::option::Option::Some(__rae_slot) = __rae_s.__rae_kept.#field.get_mut(__rae_i) {
                        *__rae_slot = __rae_v;
                    }
                }
                __rae_i += 1;
            }
        });
        p.checks.push(quote! {
            for __rae_o in #t::active(self) {
                let __rae_v = #t::index(__rae_o).and_then(|i| self.__rae_kept.#field.get(i).copied());
                if __rae_v != ::core::option::Option::Some(__RaeKept::code(#looped(self, __rae_o))) {
                    return false;
                }
            }
        });
        let (lists, scan) = self.dependents(k);
        p.keeps.push(self.keep_fn(k, &lists, &scan));
    }

    /// How a kept function's update finds the objects whose recursive calls name `__rae_q`
    /// (index `__rae_i`): through the lists of an inverted variable, else by a scan.
    fn dependents(&self, k: &Kept) -> (Vec<TokenStream>, TokenStream) {
        let func = &self.m.functions[k.f];
        let t = &self.m.types[k.ty].name;
        // Whether object `__rae_b`'s recursive calls name `__rae_q`.
        let param = &func.params[0].name;
        let params = [param.clone()];
        let ctx = Ctx {
            mode: Mode::Function,
            params: &params,
            locals: &[],
            in_self: false,
            loops: false,
        };
        let push = quote! {
            match __rae_work.get_mut(__rae_n) {
                ::core::option::Option::Some(__rae_w) => {
                    *__rae_w = __rae_b;
                    __rae_n += 1;
                }
                ::core::option::Option::None => __rae_full = true,
            }
        };
        let mut names = Vec::new();
        let mut lists = Vec::new();
        for c in &k.calls {
            match self.via(k, c) {
                Some(w) => {
                    let first = format_ident!("__rae_first_{}", self.m.vars[w].name);
                    let next = format_ident!("__rae_next_{}", self.m.vars[w].name);
                    lists.push(quote! {
                        let mut __rae_c = __rae_s.__rae_kept.#first.get(__rae_i).copied().unwrap_or(u16::MAX);
                        let mut __rae_left = #t::count(__rae_s);
                        while __rae_c != u16::MAX && __rae_left > 0 {
                            __rae_left -= 1;
                            let ::core::option::Option::Some(__rae_b) = #t::nth(__rae_c as usize) else { break };
                            #push
                            __rae_c = __rae_s.__rae_kept.#next.get(__rae_c as usize).copied().unwrap_or(u16::MAX);
                        }
                    });
                }
                None => {
                    let c = self.expr(c, ctx);
                    names.push(
                        quote!(if #c == __rae_q { return ::core::option::Option::Some(true); }),
                    );
                }
            }
        }
        let scan = if names.is_empty() {
            quote!()
        } else {
            quote! {
                for __rae_b in #t::active(__rae_s) {
                    let #param = __rae_b;
                    let __rae_calls = (|| -> ::core::option::Option<bool> {
                        #(#names)*
                        ::core::option::Option::Some(false)
                    })();
                    if __rae_calls == ::core::option::Option::Some(true) {
                        #push
                    }
                }
            }
        };
        (lists, scan)
    }

    /// A kept function's update after a fact at `k`.
    fn keep_fn(&self, k: &Kept, lists: &[TokenStream], scan: &TokenStream) -> TokenStream {
        let func = &self.m.functions[k.f];
        let name = &func.name;
        let field = format_ident!("{}", name);
        let t = &self.m.types[k.ty].name;
        let looped = format_ident!("__rae_fn_{}", name);
        let keep = format_ident!("__rae_keep_{}", name);
        let work = Literal::usize_unsuffixed(WORK);
        let mut notify = Vec::new();
        for (j, c) in self.conds.iter().enumerate() {
            for (f, w) in &c.fns {
                if *f == k.f {
                    notify.push(self.touch(j, *w, quote!(__rae_q)));
                }
            }
        }
        quote! {
            /// After a fact on what the function reads at `k`: its kept value there, and
            /// at every object whose calls reach a value that changed.
            #[allow(unused_parens, non_snake_case, clippy::all)]
            fn #keep(__rae_s: &mut State, __rae_k: Obj) {
                if !__rae_s.__rae_kept.ok {
                    if !__rae_s.__rae_kept.off {
                        __rae_keep_all(__rae_s);
                    }
                    return;
                }
                let mut __rae_work: [Obj; #work] = [__rae_k; #work];
                let mut __rae_n = 1usize;
                let mut __rae_changes = #t::count(__rae_s) + 1;
                while __rae_n > 0 {
                    __rae_n -= 1;
                    let ::core::option::Option::Some(&__rae_q) = __rae_work.get(__rae_n) else { break };
                    let ::core::option::Option::Some(__rae_i) = #t::index(__rae_q) else { continue };
                    if !#t::live(__rae_s, __rae_q) {
                        continue;
                    }
                    let __rae_v = __RaeKept::code(#looped(__rae_s, __rae_q));
                    let ::core::option::Option::Some(__rae_slot) = __rae_s.__rae_kept.#field.get_mut(__rae_i) else { continue };
                    if *__rae_slot == __rae_v {
                        continue;
                    }
                    *__rae_slot = __rae_v;
                    #(#notify)*
                    if __rae_changes == 0 {
                        __rae_s.__rae_kept.ok = false;
                        return;
                    }
                    __rae_changes -= 1;
                    let mut __rae_full = false;
                    #(#lists)*
                    #scan
                    if __rae_full {
                        __rae_s.__rae_kept.ok = false;
                        return;
                    }
                }
            }
        }
    }

    /// A kept quantifier's witnesses: their fields, recomputation, rebuild, check and query.
    fn cond_parts(&self, j: usize, c: &KeptCond, p: &mut Parts) {
        let t = &self.m.types[c.ty].name;
        let count = self.m.types[c.ty].count as usize;
        let n = Literal::usize_unsuffixed(count);
        let nw = Literal::usize_unsuffixed(count.div_ceil(64));
        let codes = format_ident!("__rae_codes_{}", j);
        let words = format_ident!("__rae_words_{}", j);
        let see = format_ident!("__rae_see_{}", j);
        let exists = format_ident!("__rae_exists_{}", j);
        p.fields.push(quote!(#codes: [u8; #n]));
        p.fields.push(quote!(#words: [u64; #nw]));
        p.stale.push(quote!(#codes: [0; #n]));
        p.stale.push(quote!(#words: [0; #nw]));
        let x = format_ident!("__rae_x");
        let params = [x.clone()];
        // With the loops, not the kept values: measured, a kept value costs more to read
        // than the loop's first round, where most walks end.
        let ctx = Ctx {
            mode: Mode::Function,
            params: &params,
            locals: &[],
            in_self: false,
            loops: false,
        };
        let e = self.expr(&c.cond, ctx);
        p.cond_items.push(quote! {
            /// The kept condition of a quantifier recomputed at `x`.
            #[allow(unused_parens, clippy::all)]
            fn #see(__rae_s: &mut State, #x: Obj) {
                let ::core::option::Option::Some(__rae_i) = #t::index(#x) else { return };
                if !#t::live(__rae_s, #x) {
                    return;
                }
                let __rae_v = {
                    let __rae_s: &State = &*__rae_s;
                    __RaeKept::code((|| -> ::core::option::Option<bool> { ::core::option::Option::Some(#e) })())
                };
                if let ::core::option::Option::Some(__rae_c) = __rae_s.__rae_kept.#codes.get_mut(__rae_i) {
                    *__rae_c = __rae_v;
                }
                if let ::core::option::Option::Some(__rae_w) = __rae_s.__rae_kept.#words.get_mut(__rae_i / 64) {
                    let __rae_bit = 1u64 << (__rae_i % 64);
                    if __rae_v == 0 { *__rae_w &= !__rae_bit; } else { *__rae_w |= __rae_bit; }
                }
            }
        });
        p.cond_items.extend(self.cond_touches(j, c, t, &see));
        p.cond_alls.push(quote! {
            __rae_s.__rae_kept.#words = [0; #nw];
            let mut __rae_i = 0usize;
            while __rae_i < #t::count(__rae_s) {
                if let ::core::option::Option::Some(__rae_o) = #t::nth(__rae_i) {
                    #see(__rae_s, __rae_o);
                }
                __rae_i += 1;
            }
        });
        p.checks.push(quote! {
            for __rae_o in #t::active(self) {
                let mut __rae_copy = self.clone();
                #see(&mut __rae_copy, __rae_o);
                let ::core::option::Option::Some(__rae_i) = #t::index(__rae_o) else { return false };
                if __rae_copy.__rae_kept.#codes.get(__rae_i) != self.__rae_kept.#codes.get(__rae_i)
                    || __rae_copy.__rae_kept.#words.get(__rae_i / 64) != self.__rae_kept.#words.get(__rae_i / 64)
                {
                    return false;
                }
            }
        });
        p.queries.push(Self::cond_query(&exists, t, &codes, &words));
    }

    /// A kept quantifier's query: its first witness.
    fn cond_query(exists: &Ident, t: &Ident, codes: &Ident, words: &Ident) -> TokenStream {
        quote! {
            /// The first object whose kept condition holds or cannot be evaluated, with its
            /// code (1 holds, 2 no value); `Some(None)` if there is none; `None` where the
            /// conditions are not kept.
            #[allow(dead_code)]
            #[inline]
            fn #exists(&self) -> ::core::option::Option<::core::option::Option<(Obj, u8)>> {
                if !self.__rae_kept.ok {
                    return ::core::option::Option::None;
                }
                let __rae_count = #t::count(self);
                for (__rae_w, __rae_word) in self.__rae_kept.#words.iter().enumerate().take(__rae_count.div_ceil(64)) {
                    if *__rae_word != 0 {
                        let __rae_i = __rae_w * 64 + __rae_word.trailing_zeros() as usize;
                        let __rae_code = self.__rae_kept.#codes.get(__rae_i).copied().unwrap_or(2);
                        return ::core::option::Option::Some(#t::nth(__rae_i).filter(|_| __rae_i < __rae_count).map(|o| (o, __rae_code)));
                    }
                }
                ::core::option::Option::Some(::core::option::Option::None)
            }
        }
    }

    /// The check of an inverted variable's lists: each lists the objects with that value.
    fn inverse_check(
        getter: &Ident,
        t: &Ident,
        first: &Ident,
        next: &Ident,
        n: &Literal,
    ) -> TokenStream {
        quote! {
            let mut __rae_listed = 0usize;
            let mut __rae_valued = 0usize;
            for __rae_q in #t::active(self) {
                if self.#getter(__rae_q).and_then(#t::index).is_some() {
                    __rae_valued += 1;
                }
                let ::core::option::Option::Some(__rae_qi) = #t::index(__rae_q) else { return false };
                let mut __rae_c = self.__rae_kept.#first.get(__rae_qi).copied().unwrap_or(u16::MAX);
                while __rae_c != u16::MAX {
                    let ::core::option::Option::Some(__rae_e) = #t::nth(__rae_c as usize) else { return false };
                    if self.#getter(__rae_e) != ::core::option::Option::Some(__rae_q) || __rae_listed > #n {
                        return false;
                    }
                    __rae_listed += 1;
                    __rae_c = self.__rae_kept.#next.get(__rae_c as usize).copied().unwrap_or(u16::MAX);
                }
            }
            if __rae_listed != __rae_valued {
                return false;
            }
        }
    }

    /// The kept values' type: their fields, the stale value, the codes of a function's value.
    fn kept_type(fields: &[TokenStream], stale: &[TokenStream]) -> TokenStream {
        quote! {
            /// The kept derived functions' values, an entry per object (0 false, 1 true, 2 no
            /// value), current where `ok`. A function of the rest of the state, so two states
            /// compare equal whatever they keep.
            #[derive(Clone, Copy)]
            #[allow(dead_code)]
            struct __RaeKept {
                ok: bool,
                off: bool,
                #(#fields,)*
            }
            #[allow(dead_code)]
            impl __RaeKept {
                const STALE: __RaeKept = __RaeKept { ok: false, off: false, #(#stale,)* };
                #[inline]
                fn code(v: ::core::option::Option<bool>) -> u8 {
                    match v {
                        ::core::option::Option::Some(false) => 0,
                        ::core::option::Option::Some(true) => 1,
                        ::core::option::Option::None => 2,
                    }
                }
                #[inline]
                fn value(v: u8) -> ::core::option::Option<bool> {
                    match v {
                        0 => ::core::option::Option::Some(false),
                        1 => ::core::option::Option::Some(true),
                        _ => ::core::option::Option::None,
                    }
                }
            }
            impl ::core::cmp::PartialEq for __RaeKept {
                fn eq(&self, _: &Self) -> bool {
                    true
                }
            }
            impl ::core::fmt::Debug for __RaeKept {
                fn fmt(&self, __rae_f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    __rae_f.write_str("..")
                }
            }
        }
    }

    /// An `if exists` whose witnesses are kept (condition `j`): the first read, the scan
    /// where the values are stale or the first has none.
    pub(super) fn kept_exists(
        j: usize,
        local: &Ident,
        tn: &Ident,
        then: &Literal,
        els: &Literal,
        scan: &TokenStream,
    ) -> TokenStream {
        let exists = format_ident!("__rae_exists_{}", j);
        quote! {
            match __rae_s.#exists() {
                ::core::option::Option::Some(::core::option::Option::Some((__rae_o, 1))) => {
                    self.#local = __rae_o;
                    self.__rae_pc = #then;
                }
                ::core::option::Option::Some(::core::option::Option::None) => {
                    // Where the scan leaves the local: at the last object.
                    if let ::core::option::Option::Some(__rae_o) = #tn::count(__rae_s).checked_sub(1).and_then(#tn::nth) {
                        self.#local = __rae_o;
                    }
                    self.__rae_pc = #els;
                }
                _ => { #scan }
            }
        }
    }

    /// A kept quantifier recomputed at the objects `b` with `w(b) == q`, for each inverted
    /// `w` its condition reads through.
    fn cond_touches(&self, j: usize, c: &KeptCond, t: &Ident, see: &Ident) -> Vec<TokenStream> {
        let mut out = Vec::new();
        let vias: BTreeSet<usize> = c
            .vars
            .iter()
            .chain(&c.fns)
            .filter_map(|(_, w)| *w)
            .collect();
        for w in vias {
            let touch = format_ident!("__rae_touch_{}_{}", j, self.m.vars[w].name);
            let first = format_ident!("__rae_first_{}", self.m.vars[w].name);
            let next = format_ident!("__rae_next_{}", self.m.vars[w].name);
            out.push(quote! {
                /// The kept condition recomputed at every object `b` with `w(b) == q`.
                #[allow(clippy::all)]
                fn #touch(__rae_s: &mut State, __rae_q: Obj) {
                    let ::core::option::Option::Some(__rae_qi) = #t::index(__rae_q) else { return };
                    let mut __rae_c = __rae_s.__rae_kept.#first.get(__rae_qi).copied().unwrap_or(u16::MAX);
                    let mut __rae_left = #t::count(__rae_s);
                    while __rae_c != u16::MAX && __rae_left > 0 {
                        __rae_left -= 1;
                        let __rae_after = __rae_s.__rae_kept.#next.get(__rae_c as usize).copied().unwrap_or(u16::MAX);
                        if let ::core::option::Option::Some(__rae_b) = #t::nth(__rae_c as usize) {
                            #see(__rae_s, __rae_b);
                        }
                        __rae_c = __rae_after;
                    }
                }
            });
        }
        out
    }

    /// The updates a fact on variable `var` at `k` calls: one per kept function reading it.
    pub(super) fn kept_updates(&self, var: usize, k: &Ident) -> Vec<TokenStream> {
        self.kept()
            .iter()
            .filter(|kept| kept.reads.contains(&var))
            .map(|kept| {
                let keep = format_ident!("__rae_keep_{}", self.m.functions[kept.f].name);
                quote!(#keep(__rae_s, #k);)
            })
            .collect()
    }
}
