//! Work and memory per step: what one `resume` and one `Instances` call can cost, checked
//! against the optional budget in the attribute (`#[domain(max_resume_ops = 200)]`).
//!
//! A `resume` runs from one program counter to the next step; the loop check in
//! [`crate::lower`] has made the graph of non-suspending edges acyclic, so the costliest run is
//! a longest path. Operations are counted as the nodes of the expressions evaluated (reads,
//! tests, arithmetic, constants), a quantifier as its body once per object of its type, and one
//! per terminator.

use crate::analyse::Model;
use crate::lower::{Block, EKind, Lowered, TExpr, Term};
use proc_macro2::{Span, TokenStream};
use syn::parse::Parser;
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;

/// A limit from the attribute, with where it was written.
#[derive(Clone, Copy, Debug)]
pub struct Limit {
    pub value: u64,
    pub span: Span,
}

/// The optional budget: `max_resume_ops`, `max_instances`, `max_state_bytes`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Budget {
    pub resume_ops: Option<Limit>,
    pub instances: Option<Limit>,
    pub state_bytes: Option<Limit>,
}

/// Reads the attribute's arguments: `name = integer`, separated by commas.
pub fn budget(attr: TokenStream, errors: &mut Vec<syn::Error>) -> Budget {
    let mut b = Budget::default();
    let parsed = Punctuated::<syn::MetaNameValue, syn::Token![,]>::parse_terminated.parse2(attr);
    let pairs = match parsed {
        Ok(p) => p,
        Err(e) => {
            errors.push(syn::Error::new(
                e.span(),
                "the attribute takes a budget: `#[domain(max_resume_ops = 200, max_instances = 64, max_state_bytes = 4096)]`",
            ));
            return b;
        }
    };
    const KEYS: [&str; 3] = ["max_resume_ops", "max_instances", "max_state_bytes"];
    let mut seen: Vec<(String, Span)> = Vec::new();
    for pair in pairs {
        let key = pair.path.get_ident().map(ToString::to_string);
        let slot = match key.as_deref() {
            Some("max_resume_ops") => &mut b.resume_ops,
            Some("max_instances") => &mut b.instances,
            Some("max_state_bytes") => &mut b.state_bytes,
            other => {
                let name = other.unwrap_or("");
                let hint = crate::suggest::hint_or(
                    name,
                    KEYS,
                    ": write `max_resume_ops`, `max_instances` or `max_state_bytes`",
                );
                let shown = if name.is_empty() {
                    String::new()
                } else {
                    format!(" `{name}`")
                };
                errors.push(syn::Error::new(
                    pair.path.span(),
                    format!("unknown budget{shown}{hint}"),
                ));
                continue;
            }
        };
        let key = key.unwrap_or_default();
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
            errors.push(syn::Error::new(
                pair.path.span(),
                format!(
                    "budget `{key}` is given twice; {}",
                    crate::suggest::first_at(*first)
                ),
            ));
            continue;
        }
        seen.push((key, pair.path.span()));
        let value = match &pair.value {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Int(i),
                ..
            }) => i.base10_parse::<u64>().ok(),
            _ => None,
        };
        match value {
            Some(value) => {
                *slot = Some(Limit {
                    value,
                    span: pair.value.span(),
                })
            }
            None => errors.push(syn::Error::new(
                pair.value.span(),
                "a budget is a whole number, e.g. `max_resume_ops = 200`",
            )),
        }
    }
    b
}

/// The figures the domain's constants report.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Bounds {
    /// Most operations one `resume`, per method.
    pub resume_ops: Vec<u64>,
    /// Most ground instances one `Instances` call tests, per task: the sum over its methods of
    /// the values of the parameters their scans loop over ([`crate::scan`]).
    pub instances: Vec<u64>,
    /// Most operations one scan of all of a task's methods runs, per task.
    pub scan_ops: Vec<u64>,
    /// Most operations a scan started past an instance number runs to get back to it, per
    /// task.
    pub restart_ops: Vec<u64>,
    /// Most ground instances one scan of the method tests, per method.
    pub method_instances: Vec<u64>,
    /// The longest chain of tasks the methods nest without repeating one.
    pub min_depth: usize,
    /// The most branches one `concurrent!` opens.
    pub max_branches: usize,
    /// Most operations one precondition or `stop:` test runs, over all methods.
    pub test_ops: u64,
}

impl Bounds {
    /// The most operations one `resume` of any method can run.
    pub fn max_resume_ops(&self) -> u64 {
        self.resume_ops.iter().copied().max().unwrap_or(0)
    }

    /// The most ground instances one `Instances` call can test, over all tasks.
    pub fn max_instances(&self) -> u64 {
        self.instances.iter().copied().max().unwrap_or(0)
    }

    /// The most operations one full scan of a task's methods can run, over all tasks.
    pub fn max_scan_ops(&self) -> u64 {
        self.scan_ops.iter().copied().max().unwrap_or(0)
    }

    /// The most operations a scan started past a number runs again, over all tasks.
    pub fn max_restart_ops(&self) -> u64 {
        self.restart_ops.iter().copied().max().unwrap_or(0)
    }
}

/// Computes the figures of every method and task.
pub fn bounds(m: &Model, lowered: &[Lowered]) -> Bounds {
    // Per method, what its scan costs: (full, restart, leaves).
    let costs: Vec<(u64, u64, u64)> = m
        .methods
        .iter()
        .zip(lowered)
        .map(|(mi, l)| crate::scan::cost(m, mi, &crate::scan::plan(m, mi, l.pre.as_ref())))
        .collect();
    let per_task = |t: usize| {
        m.methods
            .iter()
            .zip(&costs)
            .filter(move |(mi, _)| mi.target == t)
    };
    // `next_instance`: the call, then the task's methods in turn.
    let (mut scan_ops, mut restart_ops, mut instances) = (Vec::new(), Vec::new(), Vec::new());
    for t in 0..m.tasks.len() {
        let full: u64 = per_task(t).map(|(_, c)| c.0).fold(1, u64::saturating_add);
        // Restarted, every method's entry runs; only a start inside a method's numbers (one
        // of several) walks back down.
        let entries = per_task(t).count() as u64;
        let walk = per_task(t)
            .filter(|(mi, _)| mi.count > 1)
            .map(|(_, c)| c.1)
            .max()
            .unwrap_or(0);
        scan_ops.push(full);
        restart_ops.push(entries.saturating_add(walk).saturating_add(1));
        instances.push(per_task(t).map(|(_, c)| c.2).fold(0, u64::saturating_add));
    }
    Bounds {
        min_depth: crate::lower::min_depth(m, lowered),
        max_branches: lowered
            .iter()
            .flat_map(|l| &l.blocks)
            .filter_map(|b| match &b.term {
                crate::lower::Term::Concurrent { branches, .. } => Some(branches.len()),
                _ => None,
            })
            .max()
            .unwrap_or(0),
        test_ops: lowered
            .iter()
            .flat_map(|l| l.pre.iter().chain(&l.stop))
            .map(|e| expr(m, e))
            .max()
            .unwrap_or(0),
        resume_ops: lowered.iter().map(|l| resume_ops(m, l)).collect(),
        instances,
        scan_ops,
        restart_ops,
        method_instances: costs.iter().map(|c| c.2).collect(),
    }
}

/// Rejects every figure past its budget, at the method that causes it.
pub fn check(m: &Model, b: &Bounds, budget: &Budget, errors: &mut Vec<syn::Error>) {
    if let Some(limit) = budget.resume_ops {
        for (mi, ops) in m.methods.iter().zip(&b.resume_ops) {
            if *ops > limit.value {
                errors.push(syn::Error::new(
                    mi.name.span(),
                    format!(
                        "method `{}` can run {ops} operations in one resume, past `max_resume_ops = {}`; end the work with a step (an assignment or a command) sooner, test fewer objects in a quantifier, or raise the budget",
                        mi.name, limit.value
                    ),
                ));
            }
        }
    }
    if let Some(limit) = budget.instances {
        for (t, n) in b.instances.iter().enumerate() {
            if *n <= limit.value {
                continue;
            }
            // The method with the most instances to test is the one to change.
            let Some((worst, count)) = m
                .methods
                .iter()
                .zip(&b.method_instances)
                .filter(|(mi, _)| mi.target == t)
                .max_by_key(|(_, n)| **n)
            else {
                continue;
            };
            errors.push(syn::Error::new(
                worst.name.span(),
                format!(
                    "task `{}` has {n} ground instances for one `Instances` call to test, past `max_instances = {}`; method `{}` has {} of them: bind more of its parameters through the task, or raise the budget",
                    m.tasks[t].name, limit.value, worst.name, count
                ),
            ));
        }
    }
}

/// Most operations from any program counter to the next step (or the end).
fn resume_ops(m: &Model, l: &Lowered) -> u64 {
    let mut memo: Vec<Option<u64>> = vec![None; l.blocks.len()];
    (0..l.blocks.len())
        .map(|b| longest(m, &l.blocks, b, &mut memo))
        .max()
        .unwrap_or(0)
}

/// Most operations from the start of block `b` to the next step. A cycle cannot occur (the
/// loop check rejected it); if one did, its back edge would count as 0 rather than recurse.
fn longest(m: &Model, blocks: &[Block], b: usize, memo: &mut Vec<Option<u64>>) -> u64 {
    if let Some(Some(done)) = memo.get(b) {
        return *done;
    }
    let Some(block) = blocks.get(b) else {
        return 0;
    };
    if let Some(slot) = memo.get_mut(b) {
        *slot = Some(0);
    }
    let ops: u64 = block.ops.iter().map(|(_, e)| 1 + expr(m, e)).sum();
    let args = |a: &[TExpr]| a.iter().map(|e| expr(m, e)).sum::<u64>();
    let mut go = |next: usize| longest(m, blocks, next, memo);
    let term = 1 + match &block.term {
        Term::Goto(next) => go(*next),
        Term::If { cond, then, els } => expr(m, cond) + go(*then).max(go(*els)),
        Term::IfExists {
            ty,
            cond,
            then,
            els,
            ..
        } => objects(m, *ty) * (1 + expr(m, cond)) + go(*then).max(go(*els)),
        Term::WaitUntil { cond, next } => expr(m, cond) + go(*next),
        Term::Assign { args: a, value, .. } => args(a) + expr(m, value),
        Term::Command { args: a, .. } | Term::Task { args: a, .. } => args(a),
        Term::Suspend { .. } | Term::Concurrent { .. } | Term::Fail | Term::Done => 0,
    };
    let total = ops + term;
    if let Some(slot) = memo.get_mut(b) {
        *slot = Some(total);
    }
    total
}

fn objects(m: &Model, ty: usize) -> u64 {
    m.types.get(ty).map_or(0, |t| u64::from(t.count))
}

/// Operations to evaluate `e`: one per node, a quantifier's body once per object.
pub fn expr(m: &Model, e: &TExpr) -> u64 {
    1 + match &e.kind {
        EKind::Const(_) | EKind::Param(_) | EKind::Local(_) | EKind::Bound(_) => 0,
        EKind::Read { args, .. } | EKind::Rigid { args, .. } => {
            args.iter().map(|a| expr(m, a)).sum()
        }
        EKind::Cmp { a, b, .. } | EKind::Arith { a, b, .. } => expr(m, a) + expr(m, b),
        EKind::And(a, b) | EKind::Or(a, b) => expr(m, a) + expr(m, b),
        EKind::Not(a) | EKind::Narrow { inner: a, .. } => expr(m, a),
        EKind::Quant { ty, body, .. } => objects(m, *ty) * (1 + expr(m, body)),
        // A call runs its loop at most its rounds, each the body once; going round again
        // costs its arguments, counted in the round.
        EKind::Call { f, args, again } => {
            let args: u64 = args.iter().map(|a| expr(m, a)).sum();
            match (&m.functions[*f].lowered, again) {
                (Some(body), false) => args
                    .saturating_add(crate::lower::rounds(m, *f).saturating_mul(1 + expr(m, body))),
                _ => args,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The figures of a domain, and the budget errors for `attr`.
    fn figures(attr: TokenStream, methods: TokenStream) -> (Bounds, Vec<String>) {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Location = { l1, l2, l3 };
                loc(r: Robot) -> Location = l1;
            }
            action! { move_to(r: Robot, l: Location); }
            task! { go(r: Robot); }
            method! { #methods }
        } };
        let mut errors = Vec::new();
        let budget = budget(attr, &mut errors);
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered: Vec<Lowered> = (0..m.methods.len())
            .map(|k| crate::lower::lower(&m, k, &mut errors))
            .collect();
        let b = bounds(&m, &lowered);
        check(&m, &b, &budget, &mut errors);
        (b, errors.into_iter().map(|e| e.to_string()).collect())
    }

    #[test]
    fn a_quantifier_counts_its_body_once_per_object() {
        // `exists` over 3 locations: 3 * (1 + `loc(r) == l`: 4) + the quantifier 1, the test's
        // terminator 1, then the longer branch: the command 1 + its arguments 2.
        let (b, errors) = figures(
            quote!(),
            quote! {
                m(r: Robot) for go(r) {
                    if exists(|l: Location| loc(r) == l) { move_to(r, l1) }
                }
            },
        );
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(b.resume_ops, [3 * (1 + 4) + 1 + 3]);
        assert_eq!(b.instances, [1]);
    }

    #[test]
    fn free_parameters_count_as_instances_and_a_budget_rejects_them() {
        let (b, errors) = figures(
            quote!(max_instances = 2),
            quote! {
                m(r: Robot, l: Location) for go(r) { move_to(r, l) }
            },
        );
        assert_eq!(b.instances, [3]);
        assert_eq!(errors.len(), 1, "{errors:?}");
        assert!(
            errors[0].starts_with("task `go` has 3 ground instances"),
            "{errors:?}"
        );
    }

    #[test]
    fn an_unknown_budget_is_an_error() {
        let (_, errors) = figures(quote!(max_steps = 3), quote!());
        assert_eq!(
            errors,
            ["unknown budget `max_steps`: write `max_resume_ops`, `max_instances` or `max_state_bytes`"]
        );
    }

    #[test]
    fn a_misspelled_or_repeated_budget_is_named() {
        let (_, errors) = figures(
            quote!(max_instance = 3, max_resume_ops = 9, max_resume_ops = 8),
            quote!(),
        );
        assert_eq!(errors.len(), 2, "{errors:?}");
        assert_eq!(
            errors[0],
            "unknown budget `max_instance`; did you mean `max_instances`?"
        );
        assert!(
            errors[1].starts_with("budget `max_resume_ops` is given twice"),
            "{errors:?}"
        );
    }
}
