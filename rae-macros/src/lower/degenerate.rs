//! Degenerate declarations: what is written as if it could vary or matter, and cannot. A range
//! with one value, a method that does nothing before others, a test of constants, a priority
//! of a task that never heads a stack, a timeout of a command nothing triggers. Each may be
//! meant (a placeholder, a domain still growing), so each is a warning at the declaration.

use super::*;
use crate::analyse::{Const, Signature};

impl Lower<'_> {
    /// A test (`what`: "`pre:` test", "test", ...) checked as `bool_expr` does; one that reads
    /// no state, local or parameter has a value fixed when the domain is compiled.
    pub(super) fn test(&mut self, e: &Expr, what: &str) -> R<TExpr> {
        let before = self.warnings.len();
        let t = self.bool_expr(e)?;
        // A part that a test before it settled is reported there already.
        if self.warnings.len() == before && !writers::Reads::of(self.m, &t).nothing() {
            let params: Vec<String> = self.params.iter().map(|p| p.name.to_string()).collect();
            let locals: Vec<String> = self.locals.iter().map(|x| x.name.to_string()).collect();
            let fixed = truth::warning(self.m, &params, &locals, &t, e.span(), what);
            self.warnings.extend(fixed);
        }
        if writers::Reads::of(self.m, &t).nothing() {
            let text = spin::text(quote::quote!(#e));
            let fixed = value(&t);
            let shown = match fixed {
                Some(v) => format!("always {v}"),
                None => "fixed".to_string(),
            };
            let advice = match (what, fixed) {
                ("test", Some(true)) if matches!(e, Expr::Lit(_)) => {
                    "; for a loop that runs until a `break`, write `loop`"
                }
                ("`wait_until` test", Some(false)) => {
                    ": it waits for ever; to stop until the platform resumes the stack, write `suspend`"
                }
                _ => ": remove it, or test what was meant",
            };
            self.warnings.push(Warning {
                span: e.span(),
                item: "test_whose_value_is_fixed",
                note: format!(
                    "this {what} `{text}` reads no state variable, relation, local or parameter, so its value is {shown}{advice}"
                ),
            });
        }
        Ok(t)
    }
}

/// The value of a test of constants, where it can be worked out without a state.
fn value(e: &TExpr) -> Option<bool> {
    match &e.kind {
        EKind::Const(Const::Bool(b)) => Some(*b),
        EKind::Not(a) => value(a).map(|v| !v),
        EKind::And(a, b) => match (value(a), value(b)) {
            (Some(false), _) | (_, Some(false)) => Some(false),
            (Some(true), Some(true)) => Some(true),
            _ => None,
        },
        EKind::Or(a, b) => match (value(a), value(b)) {
            (Some(true), _) | (_, Some(true)) => Some(true),
            (Some(false), Some(false)) => Some(false),
            _ => None,
        },
        EKind::Cmp { op, a, b } => {
            let (EKind::Const(x), EKind::Const(y)) = (&a.kind, &b.kind) else {
                return None;
            };
            let order = match (x, y) {
                (Const::Int(x), Const::Int(y)) => x.cmp(y),
                (Const::Obj(x), Const::Obj(y)) => x.cmp(y),
                (Const::Bool(x), Const::Bool(y)) => x.cmp(y),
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
        _ => None,
    }
}

/// How many values a range has (a capacity type counted at its most).
fn values(m: &Model, ty: &Ty) -> u64 {
    match ty {
        Ty::Bool => 2,
        Ty::Int { lo, hi } => u64::try_from(hi - lo + 1).unwrap_or(0),
        Ty::Obj(set) => {
            let objects: u64 = set.types.iter().map(|t| u64::from(m.types[*t].count)).sum();
            objects + set.syms.len() as u64 + u64::from(set.nil)
        }
    }
}

/// The warnings about degenerate declarations (tests of constants are found while lowering).
pub fn degenerate(m: &Model, lowered: &[Lowered]) -> Vec<Warning> {
    let mut out = Vec::new();
    one_value(m, &mut out);
    for l in lowered {
        out.extend(l.warnings.iter().cloned());
    }
    doing_nothing(m, &mut out);
    hiding(m, lowered, &mut out);
    full_relations(m, &mut out);
    priorities(m, &mut out);
    timeouts(m, lowered, &mut out);
    out
}

/// A relation fixed for the domain that holds for every tuple of its parameters' objects:
/// every test of it is always true, so it chooses nothing (the tuples that should not hold
/// left in: `serves` listing every robot with every shelf). A parameter of a type with one
/// object is the usual "one robot for now", and such a relation is not reported.
fn full_relations(m: &Model, out: &mut Vec<Warning>) {
    for r in &m.rigids {
        let one = r.params.iter().any(|p| values(m, &p.ty) <= 1);
        if one || r.table.len() < 2 || !r.table.iter().all(|t| *t) {
            continue;
        }
        let types: Vec<String> = r.params.iter().map(|p| m.describe(&p.ty)).collect();
        out.push(Warning {
            span: r.name.span(),
            item: "relation_that_always_holds",
            note: format!(
                "relation `{}` holds for every ({}), all {} tuples, so every test of it is always true and chooses nothing; leave out the tuples that do not hold, or drop the relation and its tests",
                r.name,
                types.join(", "),
                r.table.len()
            ),
        });
    }
}

/// A state variable whose range has one value never changes; an integer parameter with one
/// value is a constant. (A parameter of an object type with one object is the usual "one
/// robot for now", and not reported.)
fn one_value(m: &Model, out: &mut Vec<Warning>) {
    for v in &m.vars {
        if v.rigid.is_none() && values(m, &v.ty) == 1 {
            out.push(Warning {
                span: v.name.span(),
                item: "range_with_one_value",
                note: format!(
                    "state variable `{}` ranges over {} alone, so it always holds its default and no assignment, effect or fact can change it; widen its range, or test the value it stands for directly",
                    v.name,
                    m.describe(&v.ty)
                ),
            });
        }
    }
    let params = m
        .vars
        .iter()
        .flat_map(|v| &v.params)
        .chain(m.commands.iter().chain(&m.tasks).flat_map(|s| &s.params))
        .chain(m.methods.iter().flat_map(|mi| &mi.params));
    for p in params {
        if matches!(p.ty, Ty::Int { lo, hi } if lo == hi) {
            out.push(Warning {
                span: p.name.span(),
                item: "range_with_one_value",
                note: format!(
                    "parameter `{}` takes {} alone, so it is a constant; remove it, or widen its range",
                    p.name,
                    m.describe(&p.ty)
                ),
            });
        }
    }
}

/// A method of a task or event with no tests and an empty body accomplishes it at once; the
/// methods after it are never taken by RAE, which tries them in declaration order. The last of
/// several is the usual "give up quietly" fallback, and not reported.
fn doing_nothing(m: &Model, out: &mut Vec<Warning>) {
    for (k, mi) in m.methods.iter().enumerate() {
        let target = &m.tasks[mi.target];
        if target.kind == SigKind::Goal
            || !mi.body.is_empty()
            || mi.pre.is_some()
            || mi.stop.is_some()
        {
            continue;
        }
        let after: Vec<String> = m.methods[k + 1..]
            .iter()
            .filter(|o| o.target == mi.target)
            .map(|o| format!("`{}`", o.name))
            .collect();
        let before = m.methods[..k].iter().any(|o| o.target == mi.target);
        let why = if !after.is_empty() {
            format!(
                ", so {} after it {} never taken by RAE (it tries methods in declaration order); give it a `pre:`, or move it last",
                after.join(", "),
                if after.len() == 1 { "is" } else { "are" }
            )
        } else if !before {
            format!(": `{}` does nothing; give the method steps, or a `pre:` for when there is nothing to do", target.name)
        } else {
            continue;
        };
        out.push(Warning {
            span: mi.name.span(),
            item: "method_that_does_nothing",
            note: format!(
                "method `{}` has no `pre:` and an empty body: it accomplishes `{}` at once, in every state{why}",
                mi.name, target.name
            ),
        });
    }
}

/// A method with an empty body and a `pre:` (the "already done" case) before another of the
/// same task whose `pre:` implies its own: wherever the later one applies the empty one does
/// too, and RAE, trying methods in declaration order, takes it and is done (an empty body cannot
/// fail, so `Retry` never reaches the later one). The usual cause is the empty method's test
/// written the wrong way round (`battery(r) < 40` for `>= 40`). Tests are compared in the
/// task's arguments; an empty method whose `pre:` reads a parameter the task does not bind,
/// or that reserves, is left alone.
fn hiding(m: &Model, lowered: &[Lowered], out: &mut Vec<Warning>) {
    // Method `k`'s `pre:` read in its task's arguments (its other parameters after them).
    let in_task = |k: usize| -> Option<(TExpr, bool)> {
        let mi = &m.methods[k];
        let pre = lowered.get(k)?.pre.as_ref()?;
        let arity = mi.bound.len();
        let mut free = false;
        let to: Vec<usize> = (0..mi.params.len())
            .map(|p| match mi.bound.iter().position(|&b| b == p) {
                Some(j) => j,
                None => {
                    free = true;
                    arity + k * 64 + p
                }
            })
            .collect();
        let reads_free = free && {
            let unbound = std::cell::Cell::new(false);
            truth::rewrite(pre, &|x| {
                if let EKind::Param(p) = x.kind {
                    unbound.set(unbound.get() || !mi.bound.contains(&p));
                }
                None
            });
            unbound.get()
        };
        Some((truth::rename_params(pre, &to), reads_free))
    };
    for (k, mi) in m.methods.iter().enumerate() {
        if m.tasks[mi.target].kind == SigKind::Goal
            || !mi.body.is_empty()
            || mi.stop.is_some()
            || !mi.reserves.is_empty()
        {
            continue;
        }
        let Some((mine, false)) = in_task(k) else {
            continue;
        };
        for (j, later) in m.methods.iter().enumerate().skip(k + 1) {
            if later.target != mi.target {
                continue;
            }
            let Some((theirs, _)) = in_task(j) else {
                continue;
            };
            if !truth::implies(m, &theirs, &mine) {
                continue;
            }
            let span = mi.pre.as_ref().map_or(mi.name.span(), |p| p.span());
            out.push(Warning {
                span,
                item: "method_that_hides_a_later_one",
                note: format!(
                    "method `{}` does nothing, and its `pre:` holds wherever that of `{}` (after it, for `{}`) does: RAE tries methods in declaration order and an empty body cannot fail, so `{}` is never taken; is this test the wrong way round?",
                    mi.name, later.name, m.tasks[mi.target].name, later.name
                ),
            });
            break;
        }
    }
}

/// A priority ranks a stack by the task or event at its root: a task that cannot start a
/// stack (the domain marks others `#[external]`, not it) is only ever a subtask, whose
/// priority is never read; and one priority given to every root changes no order.
fn priorities(m: &Model, out: &mut Vec<Warning>) {
    let marks = m.tasks.iter().any(|t| t.external);
    let roots: Vec<&Signature> = m
        .tasks
        .iter()
        .filter(|t| t.kind == SigKind::Event || !marks || t.external)
        .collect();
    for t in &m.tasks {
        if t.priority == 0 {
            continue;
        }
        let note = if t.kind != SigKind::Event && marks && !t.external {
            format!(
                "`{}` is not `#[external]` while others are, so it is only ever a subtask, and a subtask's stack is ranked by its root: `priority {}` cannot matter; mark it `#[external]`, or remove the priority",
                t.name, t.priority
            )
        } else if roots.len() > 1 && roots.iter().all(|r| r.priority == t.priority) {
            if !std::ptr::eq(roots[0], t) {
                continue;
            }
            format!(
                "every task and event that can start a stack has `priority {}`, so the priorities order nothing; remove them, or give the urgent ones a higher one",
                t.priority
            )
        } else {
            continue;
        };
        out.push(Warning {
            span: t.name.span(),
            item: "priority_that_cannot_matter",
            note,
        });
    }
}

/// A timeout is read when a body triggers the command; a command no body triggers never has
/// one running.
fn timeouts(m: &Model, lowered: &[Lowered], out: &mut Vec<Warning>) {
    let triggered: std::collections::BTreeSet<usize> = lowered
        .iter()
        .flat_map(|l| &l.blocks)
        .filter_map(|b| match b.term {
            Term::Command { cmd, .. } => Some(cmd),
            _ => None,
        })
        .collect();
    for (k, c) in m.commands.iter().enumerate() {
        if let (Some(ticks), false) = (c.timeout, triggered.contains(&k)) {
            out.push(Warning {
                span: c.name.span(),
                item: "timeout_that_cannot_matter",
                note: format!(
                    "no method triggers command `{}`, so its `timeout {ticks}` is never counted; call it from a method, or remove the timeout",
                    c.name
                ),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The items of the warnings `degenerate` gives for a domain of `decls` (and the errors).
    fn report(decls: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Location = { l1, l2 };
                loc(r: Robot) -> Location = l1;
            }
            action! { move_to(r: Robot, l: Location); }
            #decls
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered: Vec<_> = (0..m.methods.len())
            .map(|k| lower(&m, k, &mut errors))
            .collect();
        let mut out: Vec<String> = errors.iter().map(ToString::to_string).collect();
        out.extend(degenerate(&m, &lowered).iter().map(|w| w.item.to_string()));
        out
    }

    #[test]
    fn an_empty_method_whose_test_holds_wherever_a_later_ones_does_hides_it() {
        let with = |first: proc_macro2::TokenStream| {
            report(quote! {
                state! { battery(r: Robot) -> u8 in 0..=100 = 100; }
                action! { plug(r: Robot); }
                task! { recharge(r: Robot); }
                method! {
                    m_charged(r: Robot) for recharge(r) pre: #first { }
                    m_recharge(x: Robot) for recharge(x) pre: battery(x) < 40 { plug(x) }
                }
            })
        };
        // Inverted: the empty method takes every case the working one is for.
        assert_eq!(
            with(quote!(battery(r) < 40)),
            ["method_that_hides_a_later_one"]
        );
        assert_eq!(
            with(quote!(battery(r) < 50)),
            ["method_that_hides_a_later_one"]
        );
        // As meant, or overlapping only in part: the later one runs where the first does not.
        assert!(with(quote!(battery(r) >= 40)).is_empty());
        assert!(with(quote!(battery(r) < 30)).is_empty());
        assert!(with(quote!(loc(r) == l1)).is_empty());
    }

    #[test]
    fn tests_of_constants_are_reported_with_their_value() {
        let out = report(quote! {
            task! { go(r: Robot); }
            method! { m(r: Robot) for go(r) pre: !(true && false) {
                if 1 < 2 && loc(r) == l1 { move_to(r, l2) }
            } }
        });
        // `pre:` reads nothing; the `if` reads `loc`, and its value depends on it.
        assert_eq!(out, ["test_whose_value_is_fixed"]);
        let e = |tokens| {
            let tokens: proc_macro2::TokenStream = tokens;
            let tokens = quote! { mod d { state! { type R = { r1 }; } task! { go(); }
            method! { m() for go() pre: #tokens {} } } };
            let mut errors = Vec::new();
            let d = crate::parse::domain(tokens, &mut errors).unwrap();
            let m = crate::analyse::analyse(&d.decls, &mut errors);
            value(&lower(&m, 0, &mut errors).pre.unwrap())
        };
        assert_eq!(e(quote!(!(true && false))), Some(true));
        assert_eq!(e(quote!(false || !true)), Some(false));
        assert_eq!(e(quote!(r1 != r1)), Some(false));
        assert_eq!(
            e(quote!(forall(|x: R| x == r1))),
            None,
            "a quantifier is not worked out"
        );
    }

    #[test]
    fn an_empty_method_is_reported_before_others_and_alone_not_last() {
        let first = report(quote! {
            task! { go(r: Robot); }
            method! { m0(r: Robot) for go(r) {} m1(r: Robot) for go(r) { move_to(r, l2) } }
        });
        assert_eq!(first, ["method_that_does_nothing"]);
        let last = report(quote! {
            task! { go(r: Robot); }
            method! { m1(r: Robot) for go(r) { move_to(r, l2) } m0(r: Robot) for go(r) {} }
        });
        assert!(last.is_empty(), "{last:?}");
        let guarded = report(quote! {
            task! { go(r: Robot); }
            method! { m0(r: Robot) for go(r) pre: loc(r) == l2 {} m1(r: Robot) for go(r) { move_to(r, l2) } }
        });
        assert!(guarded.is_empty(), "{guarded:?}");
    }

    #[test]
    fn priorities_that_cannot_matter() {
        let subtask = report(quote! {
            task! { #[external] go(r: Robot); back(r: Robot) priority 2; }
            method! { m(r: Robot) for go(r) { back(r) } b(r: Robot) for back(r) { move_to(r, l1) } }
        });
        assert_eq!(subtask, ["priority_that_cannot_matter"]);
        let same = report(quote! {
            task! { go(r: Robot) priority 2; back(r: Robot) priority 2; }
            method! { m(r: Robot) for go(r) { move_to(r, l2) } b(r: Robot) for back(r) { move_to(r, l1) } }
        });
        assert_eq!(same, ["priority_that_cannot_matter"], "reported once");
        let differ = report(quote! {
            task! { go(r: Robot) priority 2; back(r: Robot); }
            method! { m(r: Robot) for go(r) { move_to(r, l2) } b(r: Robot) for back(r) { move_to(r, l1) } }
        });
        assert!(differ.is_empty(), "{differ:?}");
    }
}
