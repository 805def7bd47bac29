//! Conjunctions and disjunctions whose value is fixed: a test is a function of the values it
//! reads, each of a finite range, so trying every combination tells whether it is always true
//! or never true (`loc(r) != l1 || loc(r) != l2`, `status(d) == open && status(d) == closed`,
//! `clear(b) || !clear(b)`).
//!
//! What the test reads are its *atoms*: a value compared with constants (`loc(r)` in
//! `loc(r) == l1`), or a test of its own (`clear(b)`, `near(a, b)`, an `exists`, a comparison
//! of two values that are not constants). A value need not be tried at every member of its
//! range: only where a comparison can tell members apart. An object is tried as each constant
//! it is compared with and as one other member; an integer at its range's ends and next to
//! each constant. Atoms of the same text are the same value (a test reads the state as one
//! moment), atoms of different texts are tried independently, so a test found fixed is fixed
//! whatever the state (a test that is fixed only through what two atoms have in common is not
//! found). A test with a value checked at run time (`Narrow`) is left alone.

use super::*;
use crate::analyse::{Const, Ty};
use std::collections::BTreeMap;

/// Combinations tried at most: past them, the test is not reported.
const MOST: usize = 4096;

/// A value an atom is tried at: a constant, or (`Other`) a member of its range equal to none of
/// the constants it is compared with.
#[derive(Clone, Copy, PartialEq)]
enum Val {
    C(Const),
    Other,
}

/// A conjunction or disjunction in `e` whose value is fixed, outermost first: (the fixed part,
/// its value, the atoms it reads). `None` if none is, or if `e` has no `&&` or `||`.
pub(super) fn fixed_part<'e>(m: &Model, e: &'e TExpr) -> Option<(&'e TExpr, bool, Vec<&'e TExpr>)> {
    if contains_narrow(e) {
        return None;
    }
    match &e.kind {
        EKind::And(a, b) | EKind::Or(a, b) => {
            if let Some(v) = value(m, e) {
                let mut atoms = BTreeMap::new();
                collect(e, &mut atoms);
                return Some((e, v, atoms.into_values().map(|(x, _)| x).collect()));
            }
            fixed_part(m, a).or_else(|| fixed_part(m, b))
        }
        EKind::Not(a) => fixed_part(m, a),
        _ => None,
    }
}

/// Whether `e` is the same for every combination of its atoms' values. Values compared with
/// each other are tried at every member of their ranges where that is few enough (see
/// `collect`); past `MOST` combinations they are taken as one test of their own instead.
fn value(m: &Model, e: &TExpr) -> Option<bool> {
    value_within(m, e, true).or_else(|| value_within(m, e, false))
}

/// `value`, with values compared with each other tried at their members (`members`) or as one
/// test; `None` too past `MOST` combinations.
fn value_within(m: &Model, e: &TExpr, members: bool) -> Option<bool> {
    let mut atoms = BTreeMap::new();
    collect_with(m, e, &mut atoms, members);
    let tried: Vec<(String, Vec<Val>)> = atoms
        .into_iter()
        .map(|(k, (x, consts, all))| {
            let v = if all {
                every_member(m, &x.ty)
            } else {
                values(m, &x.ty, &consts)
            };
            (k, v)
        })
        .collect();
    let combos = tried
        .iter()
        .try_fold(1usize, |n, (_, v)| n.checked_mul(v.len().max(1)))?;
    if combos > MOST || tried.iter().any(|(_, v)| v.is_empty()) {
        return None;
    }
    let mut first = None;
    let mut at = vec![0usize; tried.len()];
    for _ in 0..combos {
        let env: BTreeMap<&str, Val> = tried
            .iter()
            .zip(&at)
            .map(|((k, v), i)| (k.as_str(), v[*i]))
            .collect();
        let v = eval(e, &env)?;
        match first {
            None => first = Some(v),
            Some(f) if f != v => return None,
            _ => {}
        }
        // The next combination, the first atom turning fastest.
        for (i, (_, v)) in at.iter_mut().zip(&tried) {
            *i += 1;
            if *i < v.len() {
                break;
            }
            *i = 0;
        }
    }
    first
}

/// Members an object value compared with another is tried at, at most: past it, the
/// comparison is one test of its own.
const FEW: u64 = 16;

/// Every member of an object range of at most `FEW` members.
fn every_member(m: &Model, ty: &Ty) -> Vec<Val> {
    let Ty::Obj(set) = ty else { return Vec::new() };
    let mut out: Vec<Val> = Vec::new();
    if set.nil {
        out.push(Val::C(Const::Obj(0)));
    }
    for t in &set.types {
        let (first, end) = m.type_range(*t);
        out.extend((first..end).map(|id| Val::C(Const::Obj(id))));
    }
    out.extend(set.syms.iter().map(|s| Val::C(Const::Obj(*s))));
    out
}

/// Whether an object range has at most `FEW` members, none of a capacity type.
fn few(m: &Model, ty: &Ty) -> bool {
    let Ty::Obj(set) = ty else { return false };
    let n: u64 = set
        .types
        .iter()
        .map(|t| {
            if m.types[*t].capacity {
                FEW + 1
            } else {
                u64::from(m.types[*t].count)
            }
        })
        .sum::<u64>()
        + set.syms.len() as u64
        + u64::from(set.nil);
    n <= FEW
}

/// The atoms `e` reads, by their keys (see `collect`).
pub(super) fn atom_keys(m: &Model, e: &TExpr) -> std::collections::BTreeSet<String> {
    let mut atoms = BTreeMap::new();
    collect_with(m, e, &mut atoms, true);
    atoms.into_keys().collect()
}

/// Whether `a` implies `b` whatever the state, where `a` alone can hold: `a && !b` is never
/// true.
pub(super) fn implies(m: &Model, a: &TExpr, b: &TExpr) -> bool {
    if contains_narrow(a) || contains_narrow(b) || value(m, a) == Some(false) {
        return false;
    }
    let not_b = TExpr {
        kind: EKind::Not(Box::new(b.clone())),
        ty: Ty::Bool,
    };
    let both = TExpr {
        kind: EKind::And(Box::new(a.clone()), Box::new(not_b)),
        ty: Ty::Bool,
    };
    value(m, &both) == Some(false)
}

/// `e` with parameter `k` renamed `to[k]`: a goal's condition read with a method's parameters.
pub(super) fn rename_params(e: &TExpr, to: &[usize]) -> TExpr {
    rewrite(e, &|x| match x.kind {
        EKind::Param(k) => Some(TExpr {
            kind: EKind::Param(to.get(k).copied().unwrap_or(k)),
            ty: x.ty.clone(),
        }),
        _ => None,
    })
}

/// Whether `e` holds in every state, as far as trying its atoms' values can tell.
/// The value of test `e` whatever the state, if it is fixed.
pub(super) fn value_of(m: &Model, e: &TExpr) -> Option<bool> {
    if contains_narrow(e) {
        return None;
    }
    value(m, e)
}

/// A comparison of a value with itself is settled first (`p == p` after an effect put `p`
/// where the test read it).
pub(super) fn always(m: &Model, e: &TExpr) -> bool {
    let settled = rewrite(e, &|x| match &x.kind {
        EKind::Cmp { op, a, b } if key(a) == key(b) => Some(TExpr {
            kind: EKind::Const(Const::Bool(matches!(op, CmpOp::Eq | CmpOp::Le | CmpOp::Ge))),
            ty: Ty::Bool,
        }),
        _ => None,
    });
    !contains_narrow(e) && value(m, &settled) == Some(true)
}

/// `e` with each part that `f` gives a replacement for replaced (outermost first).
pub(super) fn rewrite(e: &TExpr, f: &dyn Fn(&TExpr) -> Option<TExpr>) -> TExpr {
    if let Some(x) = f(e) {
        return x;
    }
    let to = f;
    let r = |x: &TExpr| Box::new(rewrite(x, to));
    let kind = match &e.kind {
        EKind::Const(_) | EKind::Param(_) | EKind::Local(_) | EKind::Bound(_) => e.kind.clone(),
        EKind::Read { var, args } => EKind::Read {
            var: *var,
            args: args.iter().map(|x| rewrite(x, to)).collect(),
        },
        EKind::Rigid { rel, args } => EKind::Rigid {
            rel: *rel,
            args: args.iter().map(|x| rewrite(x, to)).collect(),
        },
        EKind::Call { f, args, again } => EKind::Call {
            f: *f,
            args: args.iter().map(|x| rewrite(x, to)).collect(),
            again: *again,
        },
        EKind::Cmp { op, a, b } => EKind::Cmp {
            op: *op,
            a: r(a),
            b: r(b),
        },
        EKind::Arith { op, a, b } => EKind::Arith {
            op: *op,
            a: r(a),
            b: r(b),
        },
        EKind::And(a, b) => EKind::And(r(a), r(b)),
        EKind::Or(a, b) => EKind::Or(r(a), r(b)),
        EKind::Not(a) => EKind::Not(r(a)),
        EKind::Quant {
            exists,
            bound,
            ty,
            body,
        } => EKind::Quant {
            exists: *exists,
            bound: *bound,
            ty: *ty,
            body: r(body),
        },
        EKind::Narrow { inner, to: t, what } => EKind::Narrow {
            inner: r(inner),
            to: t.clone(),
            what: what.clone(),
        },
    };
    TExpr {
        kind,
        ty: e.ty.clone(),
    }
}

/// The values atom of range `ty`, compared with `consts`, is tried at.
fn values(m: &Model, ty: &Ty, consts: &[Const]) -> Vec<Val> {
    match ty {
        Ty::Bool => vec![Val::C(Const::Bool(false)), Val::C(Const::Bool(true))],
        Ty::Int { lo, hi } => {
            let mut out: Vec<i64> = vec![*lo, *hi];
            for c in consts {
                if let Const::Int(c) = c {
                    out.extend([c - 1, *c, c + 1]);
                }
            }
            out.retain(|x| lo <= x && x <= hi);
            out.sort_unstable();
            out.dedup();
            out.into_iter().map(|x| Val::C(Const::Int(x))).collect()
        }
        Ty::Obj(set) => {
            let mut ids: Vec<u32> = consts
                .iter()
                .filter_map(|c| match c {
                    Const::Obj(id) if m.obj_in(*id, set) => Some(*id),
                    _ => None,
                })
                .collect();
            ids.sort_unstable();
            ids.dedup();
            let members: u64 = set
                .types
                .iter()
                .map(|t| u64::from(m.types[*t].count))
                .sum::<u64>()
                + set.syms.len() as u64
                + u64::from(set.nil);
            let mut out: Vec<Val> = ids.iter().map(|id| Val::C(Const::Obj(*id))).collect();
            if members > ids.len() as u64 {
                out.push(Val::Other);
            }
            out
        }
    }
}

/// The atoms of `e` by their text: each with the constants it is compared with.
fn collect<'e>(e: &'e TExpr, atoms: &mut BTreeMap<String, (&'e TExpr, Vec<Const>)>) {
    let mut all = BTreeMap::new();
    collect_inner(None, e, &mut all);
    atoms.extend(all.into_iter().map(|(k, (x, c, _))| (k, (x, c))));
}

/// The atoms of `e`, each with the constants it is compared with and whether it is tried at
/// every member (an object value compared with another, both of few members, when `members`).
type Atoms<'e> = BTreeMap<String, (&'e TExpr, Vec<Const>, bool)>;

fn collect_with<'e>(m: &Model, e: &'e TExpr, atoms: &mut Atoms<'e>, members: bool) {
    collect_inner(members.then_some(m), e, atoms);
}

fn collect_inner<'e>(m: Option<&Model>, e: &'e TExpr, atoms: &mut Atoms<'e>) {
    match &e.kind {
        EKind::And(a, b) | EKind::Or(a, b) => {
            collect_inner(m, a, atoms);
            collect_inner(m, b, atoms);
        }
        EKind::Not(a) => collect_inner(m, a, atoms),
        EKind::Const(_) => {}
        EKind::Cmp { op, a, b } => match (&a.kind, &b.kind) {
            (EKind::Const(_), EKind::Const(_)) => {}
            (EKind::Const(c), _) => note(b, Some(*c), atoms),
            (_, EKind::Const(c)) => note(a, Some(*c), atoms),
            _ if matches!(op, CmpOp::Eq | CmpOp::Ne)
                && m.is_some_and(|m| few(m, &a.ty) && few(m, &b.ty)) =>
            {
                for x in [a, b] {
                    note(x, None, atoms);
                    if let Some(entry) = atoms.get_mut(&key(x)) {
                        entry.2 = true;
                    }
                }
            }
            _ => {
                atoms
                    .entry(opaque(e).unwrap_or_default().0)
                    .or_insert((e, Vec::new(), false));
            }
        },
        _ => note(e, None, atoms),
    }
}

fn note<'e>(x: &'e TExpr, c: Option<Const>, atoms: &mut Atoms<'e>) {
    let entry = atoms.entry(key(x)).or_insert((x, Vec::new(), false));
    entry.1.extend(c);
}

/// An atom's identity: its lowered form, which two reads of the same text share.
fn key(x: &TExpr) -> String {
    format!("{:?}", x.kind)
}

/// A comparison of two values that are not constants, as a test of its own, by its key and
/// whether it is the negation of the test keyed: `a != b` is `!(a == b)`, `a >= b` is
/// `!(a < b)`, `a > b` is `!(a <= b)`, so each pair is one atom.
fn opaque(e: &TExpr) -> Option<(String, bool)> {
    let EKind::Cmp { op, a, b } = &e.kind else {
        return None;
    };
    let (tag, negated) = match op {
        CmpOp::Eq => ("==", false),
        CmpOp::Ne => ("==", true),
        CmpOp::Lt => ("<", false),
        CmpOp::Ge => ("<", true),
        CmpOp::Le => ("<=", false),
        CmpOp::Gt => ("<=", true),
    };
    Some((format!("{tag} {:?} {:?}", a.kind, b.kind), negated))
}

/// `e`'s value where each atom has its value in `env`.
fn eval(e: &TExpr, env: &BTreeMap<&str, Val>) -> Option<bool> {
    let atom = |x: &TExpr| env.get(key(x).as_str()).copied();
    match &e.kind {
        EKind::Const(Const::Bool(b)) => Some(*b),
        EKind::Not(a) => eval(a, env).map(|v| !v),
        EKind::And(a, b) => Some(eval(a, env)? && eval(b, env)?),
        EKind::Or(a, b) => Some(eval(a, env)? || eval(b, env)?),
        EKind::Cmp { op, a, b } => {
            let (x, y) = match (&a.kind, &b.kind) {
                (EKind::Const(x), EKind::Const(y)) => (Val::C(*x), Val::C(*y)),
                (EKind::Const(x), _) => (Val::C(*x), atom(b)?),
                (_, EKind::Const(y)) => (atom(a)?, Val::C(*y)),
                _ => {
                    let (k, negated) = opaque(e)?;
                    if let Some(v) = env.get(k.as_str()) {
                        return bool_of(*v).map(|v| v != negated);
                    }
                    // Both tried at their members (see `collect`).
                    (atom(a)?, atom(b)?)
                }
            };
            compare(*op, x, y)
        }
        _ => bool_of(atom(e)?),
    }
}

fn bool_of(v: Val) -> Option<bool> {
    match v {
        Val::C(Const::Bool(b)) => Some(b),
        _ => None,
    }
}

/// `x op y`; a member equal to no constant (`Other`) is unequal to each, and never ordered.
fn compare(op: CmpOp, x: Val, y: Val) -> Option<bool> {
    let order = match (x, y) {
        (Val::C(Const::Int(x)), Val::C(Const::Int(y))) => x.cmp(&y),
        (Val::C(Const::Obj(x)), Val::C(Const::Obj(y))) => x.cmp(&y),
        (Val::C(Const::Bool(x)), Val::C(Const::Bool(y))) => x.cmp(&y),
        (Val::Other, Val::C(_)) | (Val::C(_), Val::Other) => {
            return match op {
                CmpOp::Eq => Some(false),
                CmpOp::Ne => Some(true),
                _ => None,
            }
        }
        _ => return None,
    };
    Some(match op {
        CmpOp::Eq => order.is_eq(),
        CmpOp::Ne => order.is_ne(),
        CmpOp::Lt => order.is_lt(),
        CmpOp::Le => order.is_le(),
        CmpOp::Gt => order.is_gt(),
        CmpOp::Ge => order.is_ge(),
    })
}

fn contains_narrow(e: &TExpr) -> bool {
    match &e.kind {
        EKind::Narrow { .. } => true,
        EKind::Const(_) | EKind::Param(_) | EKind::Local(_) | EKind::Bound(_) => false,
        EKind::Read { args, .. } | EKind::Rigid { args, .. } | EKind::Call { args, .. } => {
            args.iter().any(contains_narrow)
        }
        EKind::Cmp { a, b, .. } | EKind::Arith { a, b, .. } => {
            contains_narrow(a) || contains_narrow(b)
        }
        EKind::And(a, b) | EKind::Or(a, b) => contains_narrow(a) || contains_narrow(b),
        EKind::Not(a) => contains_narrow(a),
        EKind::Quant { body, .. } => contains_narrow(body),
    }
}

/// `e` as the author would write it, for a message: `params` and `locals` name what the
/// lowered form numbers.
pub(super) fn show(m: &Model, params: &[String], locals: &[String], e: &TExpr) -> String {
    let s = |x: &TExpr| show(m, params, locals, x);
    let call = |name: &dyn std::fmt::Display, args: &[TExpr]| {
        let args: Vec<String> = args.iter().map(s).collect();
        format!("{name}({})", args.join(", "))
    };
    match &e.kind {
        EKind::Const(Const::Obj(id)) => m.obj_name(*id),
        EKind::Const(Const::Bool(b)) => b.to_string(),
        EKind::Const(Const::Int(i)) => i.to_string(),
        EKind::Param(k) => params.get(*k).cloned().unwrap_or_else(|| "_".into()),
        EKind::Local(k) => locals.get(*k).cloned().unwrap_or_else(|| "_".into()),
        EKind::Bound(k) => format!("x{k}"),
        EKind::Read { var, args } => call(&m.vars[*var].name, args),
        EKind::Rigid { rel, args } => call(&m.rigids[*rel].name, args),
        EKind::Call { f, args, .. } => call(&m.functions[*f].name, args),
        EKind::Cmp { op, a, b } => {
            let op = match op {
                CmpOp::Eq => "==",
                CmpOp::Ne => "!=",
                CmpOp::Lt => "<",
                CmpOp::Le => "<=",
                CmpOp::Gt => ">",
                CmpOp::Ge => ">=",
            };
            format!("{} {op} {}", s(a), s(b))
        }
        EKind::And(a, b) | EKind::Or(a, b) => {
            let op = if matches!(e.kind, EKind::And(..)) {
                "&&"
            } else {
                "||"
            };
            let p = |x: &TExpr| {
                let inner = matches!(x.kind, EKind::And(..) | EKind::Or(..));
                let same = std::mem::discriminant(&x.kind) == std::mem::discriminant(&e.kind);
                if inner && !same {
                    format!("({})", s(x))
                } else {
                    s(x)
                }
            };
            format!("{} {op} {}", p(a), p(b))
        }
        EKind::Not(a) => match a.kind {
            EKind::And(..) | EKind::Or(..) | EKind::Cmp { .. } => format!("!({})", s(a)),
            _ => format!("!{}", s(a)),
        },
        EKind::Arith { op, a, b } => {
            let op = match op {
                ArithOp::Add => "+",
                ArithOp::Sub => "-",
            };
            format!("{} {op} {}", s(a), s(b))
        }
        EKind::Quant {
            exists, bound, ty, ..
        } => format!(
            "{}(|x{bound}: {}| ..)",
            if *exists { "exists" } else { "forall" },
            m.types[*ty].name
        ),
        EKind::Narrow { inner, .. } => s(inner),
    }
}

/// The warning for a fixed part of test `e` (the test as written, `what` it is: "`pre:` test",
/// "test", ...), or none.
pub(super) fn warning(
    m: &Model,
    params: &[String],
    locals: &[String],
    e: &TExpr,
    span: proc_macro2::Span,
    what: &str,
) -> Option<Warning> {
    let (part, v, atoms) = fixed_part(m, e)?;
    let shown: Vec<String> = atoms
        .iter()
        .map(|a| format!("`{}`", show(m, params, locals, a)))
        .collect();
    let whatever = match shown.as_slice() {
        [] => "whatever the state".to_string(),
        [one] => format!("whatever value {one} has"),
        [init @ .., last] => format!("whatever values {} and {last} have", init.join(", ")),
    };
    let part_text = show(m, params, locals, part);
    let whole = if std::ptr::eq(part, e) {
        format!("this {what}")
    } else {
        format!("in this {what}, `{part_text}`")
    };
    let consequence = match (what, v) {
        ("goal condition", true) => {
            "`achieve` finds it holding at once and no method of the goal runs"
        }
        ("goal condition", false) => "no method can make it hold, so `achieve` always fails",
        ("`wait_until` test", true) => "it never waits",
        ("`wait_until` test", false) => "it waits for ever",
        ("model's `pre:` test", true) => "the model applies in every state",
        ("model's `pre:` test", false) => "the model never applies, so no plan can use the command",
        ("`stop:` test", true) => "it stops the method at once",
        ("`stop:` test", false) => "it never stops the method",
        (_, true) => "what it guards always runs",
        (_, false) => "what it guards never runs",
    };
    Some(Warning {
        span,
        item: "test_whose_value_is_fixed",
        note: format!("{whole} is always {v}, {whatever}: {consequence}; test what was meant"),
    })
}

/// Warnings for commands' model preconditions whose value is fixed (a method's tests are
/// checked as they are lowered; a model's are lowered apart).
pub fn fixed_models(m: &Model, models: &[Option<LoweredModel>]) -> Vec<Warning> {
    m.commands
        .iter()
        .zip(models)
        .filter_map(|(cmd, model)| {
            let (pre, written) = (model.as_ref()?.pre.as_ref()?, cmd.pre.as_ref()?);
            if super::writers::Reads::of(m, pre).nothing() {
                return None;
            }
            let params: Vec<String> = cmd.params.iter().map(|p| p.name.to_string()).collect();
            warning(m, &params, &[], pre, written.span(), "model's `pre:` test")
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The notes of fixed tests in method `m`'s precondition `pre`.
    fn notes(pre: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Location = { l1, l2, l3 };
                loc(r: Robot) -> Location = l1;
                target(r: Robot) -> Location = l1;
                status(r: Robot) -> idle | busy | lost = idle;
                charge(r: Robot) -> u8 in 0..=100 = 0;
                ready(r: Robot) -> bool = false;
                rigid near(a: Location, b: Location) = { (l1, l2) };
            }
            task! { go(r: Robot); }
            method! { m(r: Robot) for go(r) pre: #pre { go(r) } }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let l = lower(&m, 0, &mut errors);
        assert!(errors.is_empty(), "{errors:?}");
        l.warnings.into_iter().map(|w| w.note).collect()
    }

    #[test]
    fn a_disjunction_every_value_passes_is_always_true() {
        for pre in [
            quote!(loc(r) != l1 || loc(r) != l2),
            quote!(loc(r) == l1 || loc(r) == l2 || loc(r) == l3),
            quote!(status(r) != busy || status(r) != lost),
            quote!(charge(r) < 5 || charge(r) >= 5),
            quote!(ready(r) || !ready(r)),
            quote!(loc(r) == target(r) || loc(r) != target(r)),
            quote!(charge(r) <= 100 && (ready(r) || !ready(r)) || near(l1, l1)),
        ] {
            let out = notes(pre.clone());
            assert_eq!(out.len(), 1, "{pre}: {out:?}");
            assert!(out[0].contains("is always true"), "{pre}: {}", out[0]);
        }
    }

    #[test]
    fn a_conjunction_no_value_passes_is_never_true() {
        for pre in [
            quote!(loc(r) != l1 && loc(r) != l2 && loc(r) != l3),
            quote!(charge(r) > 50 && charge(r) < 51),
            quote!(ready(r) && !ready(r) && near(l1, l2)),
            // Values compared with each other, tried at their members.
            quote!(loc(r) == target(r) && target(r) == l2 && loc(r) == l3),
        ] {
            let out = notes(pre.clone());
            assert_eq!(out.len(), 1, "{pre}: {out:?}");
            assert!(out[0].contains("is always false"), "{pre}: {}", out[0]);
        }
        let out = notes(quote!(loc(r) != l1 && loc(r) != l2 && loc(r) != l3));
        assert!(
            out[0].starts_with("this `pre:` test is always false, whatever value `loc(r)` has"),
            "{}",
            out[0]
        );
    }

    #[test]
    fn a_part_that_is_fixed_is_named() {
        let out = notes(quote!(ready(r) && (loc(r) == l1 || loc(r) != l1)));
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0]
                .starts_with("in this `pre:` test, `loc(r) == l1 || loc(r) != l1` is always true"),
            "{}",
            out[0]
        );
    }

    #[test]
    fn near_misses_are_not_reported() {
        for pre in [
            // l3 is left.
            quote!(loc(r) == l1 || loc(r) == l2),
            // 5 is left out.
            quote!(charge(r) < 5 || charge(r) > 5),
            // Two robots: two values.
            quote!(loc(r) == l1 || loc(r1) != l1),
            quote!(ready(r) || ready(r1)),
            quote!(loc(r) != target(r) || loc(r) != l1),
            quote!(status(r) == idle || status(r) == busy),
            quote!(exists(|x: Robot| loc(x) == l1) || loc(r) == l2),
        ] {
            let out = notes(pre.clone());
            assert!(out.is_empty(), "{pre}: {out:?}");
        }
    }

    #[test]
    fn a_conjunction_a_test_before_settled_is_reported_once() {
        let out = notes(quote!(loc(r) == l1 && loc(r) == l2));
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].starts_with("a test before this one"), "{}", out[0]);
    }
}
