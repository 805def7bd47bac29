//! Narrowing: what a test that held (or failed) says about a value, so that a read whose
//! argument may be `nil` or a symbol is accepted once a test rules those out.
//!
//! A comparison `e != table` (or `e == v`, `e != nil`) records, under `e`'s text, the range `e`
//! has when the test is true and when it is false. The right side of `&&` (and of `||`, for a
//! false left side), the then-branch of `if`/`while` and the else-branch see those ranges. A
//! step or a local's assignment may change what `e` reads, so it forgets them all.

use super::*;
use crate::analyse::{Const, ObjSet, Ty};
use syn::Expr;

/// What a comparison says about the expression `key`: its range if the test holds, if not.
#[derive(Clone)]
pub(super) struct CmpFact {
    key: String,
    if_true: Option<Ty>,
    if_false: Option<Ty>,
}

/// The identity of a syntax node for the length of one lowering: its address.
pub(super) fn node_id<T>(node: &T) -> usize {
    node as *const T as usize
}

impl Lower<'_> {
    /// Records what comparison `b` (lowered to `op` between `l` and `r`) says about its side
    /// that is not a constant.
    pub(super) fn record_comparison(
        &mut self,
        b: &syn::ExprBinary,
        op: CmpOp,
        l: &TExpr,
        r: &TExpr,
    ) {
        if let Some((key, lo, hi, op, c)) = int_test(b, op, l, r) {
            let fact = CmpFact {
                key,
                if_true: holding(lo, hi, op, c),
                if_false: holding(lo, hi, negate(op), c),
            };
            self.cmp_facts.insert(node_id(b), fact);
            return;
        }
        if !matches!(op, CmpOp::Eq | CmpOp::Ne) {
            return;
        }
        let (e, e_syn, other) = match (&l.kind, &r.kind) {
            (EKind::Const(_), _) => (r, &*b.right, l),
            _ => (l, &*b.left, r),
        };
        let Ty::Obj(set) = &e.ty else { return };
        // Equal to one object, `e` is that object alone.
        let equal = match other.kind {
            EKind::Const(Const::Obj(id)) if self.m.obj_in(id, set) => {
                let mut one = ObjSet::default();
                if id == 0 {
                    one.nil = true;
                } else {
                    one.syms.insert(id);
                }
                Some(Ty::Obj(one))
            }
            _ => self.intersect(set, &other.ty).map(Ty::Obj),
        };
        let unequal = match other.kind {
            EKind::Const(Const::Obj(id)) => Some(Ty::Obj(without(set, id))),
            _ => None,
        };
        let (if_true, if_false) = match op {
            CmpOp::Eq => (equal, unequal),
            _ => (unequal, equal),
        };
        let fact = CmpFact {
            key: spin::text(quote::quote!(#e_syn)),
            if_true,
            if_false,
        };
        self.cmp_facts.insert(node_id(b), fact);
    }

    /// The narrowings `cond` gives when it is `holds`.
    pub(super) fn facts_of(&self, cond: &Expr, holds: bool) -> Vec<(String, Ty)> {
        match cond {
            Expr::Paren(p) => self.facts_of(&p.expr, holds),
            Expr::Group(g) => self.facts_of(&g.expr, holds),
            Expr::Unary(u) if matches!(u.op, syn::UnOp::Not(_)) => self.facts_of(&u.expr, !holds),
            Expr::Binary(b) => match b.op {
                syn::BinOp::And(_) if holds => {
                    let mut f = self.facts_of(&b.left, true);
                    f.extend(self.facts_of(&b.right, true));
                    f
                }
                syn::BinOp::Or(_) if !holds => {
                    let mut f = self.facts_of(&b.left, false);
                    f.extend(self.facts_of(&b.right, false));
                    f
                }
                _ => self
                    .cmp_facts
                    .get(&node_id(b))
                    .and_then(|f| {
                        let ty = if holds { &f.if_true } else { &f.if_false };
                        ty.clone().map(|t| (f.key.clone(), t))
                    })
                    .into_iter()
                    .collect(),
            },
            _ => Vec::new(),
        }
    }

    /// Makes `facts` hold until [`Lower::forget`] or until the returned mark is restored.
    pub(super) fn assume(&mut self, facts: Vec<(String, Ty)>) -> usize {
        let mark = self.facts.len();
        self.facts.extend(facts);
        mark
    }

    /// Drops the facts assumed since `mark` (those a step already forgot stay forgotten).
    pub(super) fn restore(&mut self, mark: usize) {
        self.facts.truncate(mark);
    }

    /// A step or an assignment may change any value read: nothing assumed holds after it.
    pub(super) fn forget(&mut self) {
        let gone = self.facts.drain(..).map(|(k, _)| k);
        self.forgotten.extend(gone);
        self.forgets += 1;
    }

    /// A warning for `e == v` that a test before it settled: where `e` is assumed to lie in a
    /// range `v` cannot meet (`loc(r) == l1 && loc(r) == l2`, or the same in nested `if`s with
    /// no step between), it can never hold, and what it guards never runs. A `!=` settled true
    /// is only redundant (`e == table || (e != table && ..)` spells the case out), and is not
    /// reported.
    pub(super) fn settled_comparison(
        &mut self,
        b: &syn::ExprBinary,
        op: CmpOp,
        l: &TExpr,
        r: &TExpr,
    ) {
        if let Some((key, _, _, op, c)) = int_test(b, op, l, r) {
            let e_syn = if matches!(l.kind, EKind::Const(_)) {
                &*b.right
            } else {
                &*b.left
            };
            if let Some(Ty::Int { lo, hi }) = self.assumed(e_syn) {
                if holding(lo, hi, op, c).is_none() {
                    let test = spin::text(quote::quote!(#b));
                    self.warnings.push(Warning {
                        span: b.op.span(),
                        item: "test_whose_value_is_fixed",
                        note: format!(
                            "a test before this one leaves `{key}` only in {lo}..={hi}, with no step between, so `{test}` is always false and what it guards never runs; test what was meant"
                        ),
                    });
                }
            }
            return;
        }
        if op != CmpOp::Eq {
            return;
        }
        let (e_syn, other) = match (&l.kind, &r.kind) {
            (EKind::Const(_), _) => (&*b.right, l),
            _ => (&*b.left, r),
        };
        let Some(Ty::Obj(set)) = self.assumed(e_syn) else {
            return;
        };
        let meets = match other.kind {
            EKind::Const(Const::Obj(id)) => self.m.obj_in(id, &set),
            _ => self.m.overlap(&Ty::Obj(set.clone()), &other.ty),
        };
        if meets {
            return;
        }
        let assumed = Ty::Obj(set);
        let test = spin::text(quote::quote!(#b));
        let e = spin::text(quote::quote!(#e_syn));
        self.warnings.push(Warning {
            span: b.op.span(),
            item: "test_whose_value_is_fixed",
            note: format!(
                "a test before this one leaves `{e}` only {}, with no step between, so `{test}` is always false and what it guards never runs; test what was meant",
                self.m.describe(&assumed)
            ),
        });
    }

    /// The range assumed for the expression `e`: what every fact about it allows.
    pub(super) fn assumed(&self, e: &Expr) -> Option<Ty> {
        let key = spin::text(quote::quote!(#e));
        let mut found: Option<Ty> = None;
        for (_, t) in self.facts.iter().filter(|(k, _)| *k == key) {
            found = Some(match (&found, t) {
                (Some(Ty::Obj(a)), b) => self.intersect(a, b).map_or_else(|| t.clone(), Ty::Obj),
                (Some(Ty::Int { lo, hi }), Ty::Int { lo: l2, hi: h2 })
                    if lo.max(l2) <= hi.min(h2) =>
                {
                    Ty::Int {
                        lo: *lo.max(l2),
                        hi: *hi.min(h2),
                    }
                }
                _ => t.clone(),
            });
        }
        found
    }

    /// The values of `set` that are also in `other`.
    fn intersect(&self, set: &ObjSet, other: &Ty) -> Option<ObjSet> {
        let Ty::Obj(o) = other else { return None };
        let mut out = ObjSet {
            types: set.types.intersection(&o.types).copied().collect(),
            syms: set
                .syms
                .iter()
                .copied()
                .filter(|s| self.m.obj_in(*s, o))
                .collect(),
            nil: set.nil && o.nil,
        };
        out.syms
            .extend(o.syms.iter().copied().filter(|s| self.m.obj_in(*s, set)));
        Some(out)
    }

    /// Why `v` cannot be a read's argument of range `p`: the values it may take outside it,
    /// and one of them to test against, if it is `nil` or a symbol.
    pub(super) fn outside(&self, v: &Ty, p: &Ty) -> Option<(String, Option<String>)> {
        let (Ty::Obj(x), Ty::Obj(y)) = (v, p) else {
            return None;
        };
        let mut extra: Vec<String> = Vec::new();
        if x.nil && !y.nil {
            extra.push("`nil`".into());
        }
        for s in &x.syms {
            if !self.m.obj_in(*s, y) {
                extra.push(format!("`{}`", self.m.obj_name(*s)));
            }
        }
        for t in x.types.difference(&y.types) {
            extra.push(format!("a {}", self.m.types[*t].name));
        }
        let first = extra
            .first()
            .filter(|e| e.starts_with('`'))
            .map(|e| e.trim_matches('`').to_string());
        (!extra.is_empty()).then(|| (extra.join(" or "), first))
    }
}

/// `set` without the single value `id` (a type keeps its objects: only `nil` and symbols go).
fn without(set: &ObjSet, id: u32) -> ObjSet {
    let mut out = set.clone();
    if id == 0 {
        out.nil = false;
    } else {
        out.syms.remove(&id);
    }
    out
}

/// An integer test of an expression against a constant, as (the expression's text, its range,
/// the operator with the expression on the left, the constant).
fn int_test(
    b: &syn::ExprBinary,
    op: CmpOp,
    l: &TExpr,
    r: &TExpr,
) -> Option<(String, i64, i64, CmpOp, i64)> {
    let (e, e_syn, c, op) = match (&l.kind, &r.kind) {
        (_, EKind::Const(Const::Int(c))) => (l, &*b.left, *c, op),
        (EKind::Const(Const::Int(c)), _) => (r, &*b.right, *c, flip(op)),
        _ => return None,
    };
    let Ty::Int { lo, hi } = e.ty else {
        return None;
    };
    Some((spin::text(quote::quote!(#e_syn)), lo, hi, op, c))
}

/// `c op e` as `e op' c`.
fn flip(op: CmpOp) -> CmpOp {
    match op {
        CmpOp::Lt => CmpOp::Gt,
        CmpOp::Le => CmpOp::Ge,
        CmpOp::Gt => CmpOp::Lt,
        CmpOp::Ge => CmpOp::Le,
        other => other,
    }
}

/// The test that holds exactly when `op` does not.
fn negate(op: CmpOp) -> CmpOp {
    match op {
        CmpOp::Eq => CmpOp::Ne,
        CmpOp::Ne => CmpOp::Eq,
        CmpOp::Lt => CmpOp::Ge,
        CmpOp::Le => CmpOp::Gt,
        CmpOp::Gt => CmpOp::Le,
        CmpOp::Ge => CmpOp::Lt,
    }
}

/// The values of `lo..=hi` for which `e op c` holds, as one range: `None` when none does. A
/// `!=` of a value inside the range, not at its ends, leaves the whole range (one range cannot
/// hold the hole).
fn holding(lo: i64, hi: i64, op: CmpOp, c: i64) -> Option<Ty> {
    let (a, b) = match op {
        CmpOp::Eq => (lo.max(c), hi.min(c)),
        CmpOp::Lt => (lo, hi.min(c - 1)),
        CmpOp::Le => (lo, hi.min(c)),
        CmpOp::Gt => (lo.max(c + 1), hi),
        CmpOp::Ge => (lo.max(c), hi),
        CmpOp::Ne if c == lo => (lo + 1, hi),
        CmpOp::Ne if c == hi => (lo, hi - 1),
        CmpOp::Ne => (lo, hi),
    };
    (a <= b).then_some(Ty::Int { lo: a, hi: b })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_integer_test_keeps_the_values_that_pass() {
        let r = |lo, hi| Some(Ty::Int { lo, hi });
        assert_eq!(holding(0, 100, CmpOp::Lt, 10), r(0, 9));
        assert_eq!(holding(0, 100, negate(CmpOp::Lt), 10), r(10, 100));
        assert_eq!(holding(0, 9, CmpOp::Gt, 20), None, "nothing passes");
        assert_eq!(holding(0, 100, CmpOp::Ne, 0), r(1, 100), "an end is cut");
        assert_eq!(holding(0, 100, CmpOp::Ne, 15), r(0, 100), "a hole is not");
        assert_eq!(holding(0, 100, CmpOp::Eq, 3), r(3, 3));
        assert_eq!(flip(CmpOp::Le), CmpOp::Ge, "`50 <= b` is `b >= 50`");
    }

    /// The settled-comparison warnings of a method body `body` (one robot, two places, a
    /// ripeness the platform reports).
    fn settled(body: proc_macro2::TokenStream) -> usize {
        let b = crate::lower::built::build(quote::quote! { mod d {
            state! {
                type Row = { a1 };
                ripeness(s: Row) -> ripe | green | unknown = unknown;
                battery() -> u8 in 0..=100 = 100;
            }
            action! { pick(s: Row); }
            task! { go(s: Row); }
            method! { m(s: Row) for go(s) { #body } }
        } })
        .clean();
        b.lowered[0]
            .warnings
            .iter()
            .filter(|w| w.item == "test_whose_value_is_fixed")
            .count()
    }

    #[test]
    fn a_wait_is_for_the_value_a_test_before_it_found_missing() {
        assert_eq!(
            settled(quote::quote! {
                if ripeness(s) == green { wait_until(ripeness(s) == ripe); pick(s) }
            }),
            0
        );
        assert_eq!(
            settled(quote::quote! {
                if battery() < 20 { wait_until(battery() > 50); pick(s) }
            }),
            0
        );
        // Without the wait, the same test is settled.
        assert_eq!(
            settled(quote::quote! {
                if ripeness(s) == green { if ripeness(s) == ripe { pick(s) } }
            }),
            1
        );
    }
}
