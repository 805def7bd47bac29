//! The plan of a method's instance enumeration: which free parameters a scan loops over, which
//! it reads from the state, and where each conjunct of the precondition is tested.
//!
//! A ground instance is numbered by its free parameters in mixed radix (the first free
//! parameter the most significant digit), and `Instances` hands out the applicable ones in
//! ascending number. The plan keeps that order while testing far fewer instances:
//!
//! - A conjunct `f == e` (or `e == f`) whose other side `e` reads only parameters already set
//!   fixes the object parameter `f`: the scan sets `f` to `e`'s value instead of looping over
//!   `f`'s type (no object of the type, no instance). Bound so, `f` has one value for each
//!   choice of the parameters it depends on; as long as those (through other bound ones) come
//!   before `f` in the numbering, ascending loops over the remaining parameters still meet the
//!   instances in ascending number.
//! - The other free parameters are looped over in their declared order, so the order stays.
//! - Each conjunct is tested as soon as its parameters are set, the cheaper first at each
//!   point: a conjunct that fails above a loop skips the whole loop.
//!
//! `codegen::scan` writes the plan as nested loops; `bounds` counts its work.

use crate::analyse::{MethodInfo, Model};
use crate::lower::{CmpOp, EKind, TExpr};

/// One step of a scan, in the order the scan runs them; a `Loop` runs every later step once
/// per value.
#[derive(Clone, Debug)]
pub enum ScanStep {
    /// Free parameter `param` (an index into the method's parameters) takes each value of its
    /// type, or `false` then `true`.
    Loop { param: usize },
    /// Free parameter `param` is set to the object `value` evaluates to: the conjunct
    /// `param == value` of the precondition holds for it and for no other value.
    Bind { param: usize, value: TExpr },
    /// A conjunct of the precondition, all of whose free parameters are set.
    Test(TExpr),
}

/// The steps of one method's scan.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    pub steps: Vec<ScanStep>,
}

/// The method's free parameters with their number of values and their stride in the instance
/// number: `(param, size, stride)`, in declared order.
pub fn digits(m: &Model, mi: &MethodInfo) -> Vec<(usize, u32, u32)> {
    let sizes: Vec<u32> = mi.free.iter().map(|j| param_values(m, mi, *j)).collect();
    mi.free
        .iter()
        .enumerate()
        .map(|(pos, j)| {
            let stride = sizes[pos + 1..]
                .iter()
                .fold(1u32, |a, b| a.saturating_mul(*b));
            (*j, sizes[pos], stride)
        })
        .collect()
}

/// How many values free parameter `j` takes: its type's objects, or 2 for `bool`.
pub fn param_values(m: &Model, mi: &MethodInfo, j: usize) -> u32 {
    match m.single_type(&mi.params[j].ty) {
        Some(t) => m.types[t].count,
        None => 2,
    }
}

/// The plan of method `mi`'s scan, from its lowered precondition.
pub fn plan(m: &Model, mi: &MethodInfo, pre: Option<&TExpr>) -> Plan {
    let mut conjuncts = Vec::new();
    if let Some(e) = pre {
        flatten(e, &mut conjuncts);
    }
    let free = |j: usize| mi.free.contains(&j);
    // Per conjunct: the free parameters it reads.
    let mut pending: Vec<(TExpr, Vec<usize>)> = conjuncts
        .into_iter()
        .map(|c| {
            let mut ps = Vec::new();
            params(&c, &mut ps);
            ps.retain(|j| free(*j));
            (c, ps)
        })
        .collect();
    // Per parameter once set: the looped parameters its value depends on.
    let mut set: Vec<Option<Vec<usize>>> = vec![None; mi.params.len()];
    let mut steps = Vec::new();
    loop {
        // The conjuncts whose parameters are all set, the cheapest first.
        let mut ready = Vec::new();
        pending.retain(|(c, ps)| {
            let now = ps.iter().all(|j| set[*j].is_some());
            if now {
                ready.push(c.clone());
            }
            !now
        });
        ready.sort_by_key(|c| crate::bounds::expr(m, c));
        steps.extend(ready.into_iter().map(ScanStep::Test));
        // One parameter fixed by an equality, if any; then test again.
        if let Some(k) = pending
            .iter()
            .position(|(c, _)| binding(m, mi, c, &set).is_some())
        {
            let (c, _) = pending.remove(k);
            if let Some((param, value, on)) = binding(m, mi, &c, &set) {
                set[param] = Some(on);
                steps.push(ScanStep::Bind { param, value });
            }
            continue;
        }
        // Else loop over the first free parameter not set yet, in declared order.
        match mi.free.iter().find(|j| set[**j].is_none()) {
            Some(&param) => {
                set[param] = Some(vec![param]);
                steps.push(ScanStep::Loop { param });
            }
            None => break,
        }
    }
    // Every conjunct reads only parameters, which are all set by now.
    steps.extend(pending.into_iter().map(|(c, _)| ScanStep::Test(c)));
    Plan { steps }
}

/// If conjunct `c` is `f == e` or `e == f` for an object parameter `f` not set yet, and `e`
/// reads only set parameters which depend on loops over parameters before `f`: `f`, `e`, and
/// the loops `f` then depends on.
fn binding(
    m: &Model,
    mi: &MethodInfo,
    c: &TExpr,
    set: &[Option<Vec<usize>>],
) -> Option<(usize, TExpr, Vec<usize>)> {
    let EKind::Cmp {
        op: CmpOp::Eq,
        a,
        b,
    } = &c.kind
    else {
        return None;
    };
    let sides = [(a, b), (b, a)];
    sides.into_iter().find_map(|(p, e)| {
        let EKind::Param(f) = p.kind else {
            return None;
        };
        if !mi.free.contains(&f) || set[f].is_some() {
            return None;
        }
        m.single_type(&mi.params[f].ty)?;
        let mut reads = Vec::new();
        params(e, &mut reads);
        reads.retain(|j| mi.free.contains(j));
        let mut on = Vec::new();
        for j in reads {
            on.extend(set[j].as_ref()?.iter().copied());
        }
        on.sort_unstable();
        on.dedup();
        // Free parameters are in declared order, so a smaller index comes first.
        on.iter().all(|l| *l < f).then(|| (f, (**e).clone(), on))
    })
}

/// The conjuncts of `e`: the operands of its top-level `&&`s, left to right.
fn flatten(e: &TExpr, out: &mut Vec<TExpr>) {
    match &e.kind {
        EKind::And(a, b) => {
            flatten(a, out);
            flatten(b, out);
        }
        _ => out.push(e.clone()),
    }
}

/// The parameters `e` reads, each once.
fn params(e: &TExpr, out: &mut Vec<usize>) {
    let add = |j: usize, out: &mut Vec<usize>| {
        if !out.contains(&j) {
            out.push(j);
        }
    };
    match &e.kind {
        EKind::Param(j) => add(*j, out),
        EKind::Const(_) | EKind::Local(_) | EKind::Bound(_) => {}
        EKind::Read { args, .. } | EKind::Rigid { args, .. } | EKind::Call { args, .. } => {
            args.iter().for_each(|a| params(a, out))
        }
        EKind::Cmp { a, b, .. }
        | EKind::Arith { a, b, .. }
        | EKind::And(a, b)
        | EKind::Or(a, b) => {
            params(a, out);
            params(b, out);
        }
        EKind::Not(a) | EKind::Narrow { inner: a, .. } => params(a, out),
        EKind::Quant { body, .. } => params(body, out),
    }
}

/// What one scan of a method costs, in the unit of [`crate::bounds`]: `(full, restart,
/// leaves)`. `full`: every step at every value, as if every test passed but none of the
/// instances; `restart`: a scan started past a number, down to it again (each loop's first
/// value computed, each step on the way run once); `leaves`: the ground instances
/// reached, the product of the looped parameters' values.
pub fn cost(m: &Model, mi: &MethodInfo, plan: &Plan) -> (u64, u64, u64) {
    let values = |j: usize| u64::from(param_values(m, mi, j));
    // From the innermost step out: a step's own work, then what follows it.
    let (mut full, mut restart, mut leaves) = (1u64, 1u64, 1u64);
    for step in plan.steps.iter().rev() {
        match step {
            // The test and its branch.
            ScanStep::Test(e) => {
                let own = 1 + crate::bounds::expr(m, e);
                full = full.saturating_add(own);
                restart = restart.saturating_add(own);
            }
            // The value, its membership and the check against the start.
            ScanStep::Bind { value, .. } => {
                let own = 2 + crate::bounds::expr(m, value);
                full = full.saturating_add(own);
                restart = restart.saturating_add(own);
            }
            // Per value: the element visited (the first one from the start, no check).
            ScanStep::Loop { param } => {
                let n = values(*param);
                full = n.saturating_mul(full.saturating_add(1));
                restart = restart.saturating_add(1);
                leaves = leaves.saturating_mul(n);
            }
        }
    }
    // The scan's entry: the start past the method's instances, checked.
    (full.saturating_add(1), restart.saturating_add(1), leaves)
}

/// The conjuncts a method's scan tests before it sets any free parameter and whose value
/// nothing a run does can change: they read only the task's arguments, constants, rigid
/// relations and variables given per problem (`rigid`). When one is false for a task's
/// arguments in a problem's initial state, the method can take that task in no state the run
/// reaches (`Domain::admits`).
pub fn fixed_tests<'p>(m: &Model, plan: &'p Plan) -> Vec<&'p TExpr> {
    plan.steps
        .iter()
        .take_while(|s| matches!(s, ScanStep::Test(_)))
        .filter_map(|s| match s {
            ScanStep::Test(e) if !changes(m, e) => Some(e),
            _ => None,
        })
        .collect()
}

/// Whether `e` reads something a run may change: a state variable not given per problem, or a
/// derived function (which may read one).
fn changes(m: &Model, e: &TExpr) -> bool {
    match &e.kind {
        EKind::Const(_) | EKind::Param(_) | EKind::Bound(_) => false,
        EKind::Local(_) | EKind::Call { .. } => true,
        EKind::Read { var, args } => {
            m.vars[*var].rigid.is_none() || args.iter().any(|a| changes(m, a))
        }
        EKind::Rigid { args, .. } => args.iter().any(|a| changes(m, a)),
        EKind::Cmp { a, b, .. }
        | EKind::Arith { a, b, .. }
        | EKind::And(a, b)
        | EKind::Or(a, b) => changes(m, a) || changes(m, b),
        EKind::Not(a) | EKind::Narrow { inner: a, .. } => changes(m, a),
        EKind::Quant { body, .. } => changes(m, body),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The plan of each method of the docks-like domain, written as text: `loop x`, `bind x`,
    /// `test`.
    fn plans(methods: proc_macro2::TokenStream) -> Vec<Vec<String>> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Container = { c1, c2 };
                type Pile = { p1, p2, p3 };
                type Dock = { d1, d2 };
                loc(r: Robot) -> Option<Dock> = nil;
                cargo(r: Robot) -> Option<Container> = nil;
                pile(c: Container) -> Option<Pile> = nil;
                at(p: Pile) -> Option<Dock> = nil;
            }
            action! { take(r: Robot, c: Container); }
            task! { put(c: Container, p: Pile); }
            method! { #methods }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered: Vec<_> = (0..m.methods.len())
            .map(|k| crate::lower::lower(&m, k, &mut errors))
            .collect();
        assert!(errors.is_empty(), "{:?}", errors);
        m.methods
            .iter()
            .zip(&lowered)
            .map(|(mi, l)| {
                let name = |j: &usize| mi.params[*j].name.to_string();
                plan(&m, mi, l.pre.as_ref())
                    .steps
                    .iter()
                    .map(|s| match s {
                        ScanStep::Loop { param } => format!("loop {}", name(param)),
                        ScanStep::Bind { param, .. } => format!("bind {}", name(param)),
                        ScanStep::Test(_) => "test".into(),
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn an_equality_binds_a_parameter_instead_of_a_loop() {
        let got = plans(quote! {
            m(r: Robot, c: Container, from: Pile, d: Dock, p: Pile) for put(c, p)
            pre: pile(c) == from && at(from) == d && from != p && cargo(r) == nil
            { take(r, c) }
        });
        // `from` from the state, then `d` from `from`; `from != p` as soon as `from` is set;
        // only `r` is looped over.
        assert_eq!(got, [["bind from", "test", "bind d", "loop r", "test"]]);
    }

    #[test]
    fn a_parameter_is_not_bound_from_a_later_loop() {
        // `d` comes before `r` in the numbering: fixing `d` by `loc(r)` would hand out the
        // instances out of order, so `d` is looped over and the equality tested.
        let got = plans(quote! {
            m(d: Dock, r: Robot, c: Container, p: Pile) for put(c, p)
            pre: loc(r) == d
            { take(r, c) }
        });
        assert_eq!(got, [["loop d", "loop r", "test"]]);
        // The other way round, `d` after `r`, it is read.
        let got = plans(quote! {
            m(r: Robot, d: Dock, c: Container, p: Pile) for put(c, p)
            pre: loc(r) == d
            { take(r, c) }
        });
        assert_eq!(got, [["loop r", "bind d"]]);
    }

    #[test]
    fn a_test_of_no_free_parameter_comes_before_every_loop() {
        let got = plans(quote! {
            m(r: Robot, c: Container, p: Pile) for put(c, p)
            pre: cargo(r) == nil && pile(c) != nil
            { take(r, c) }
        });
        assert_eq!(got, [["test", "loop r", "test"]]);
    }

    #[test]
    fn a_bound_parameter_costs_one_value_and_a_loop_all_of_them() {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Dock = { d1, d2, d3 };
                loc(r: Robot) -> Option<Dock> = nil;
            }
            action! { go(r: Robot, d: Dock); }
            task! { t(r: Robot); }
            method! {
                m(r: Robot, d: Dock) for t(r) pre: loc(r) == d { go(r, d) }
                n(r: Robot, d: Dock) for t(r) pre: loc(r) != d { go(r, d) }
            }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let costs: Vec<_> = (0..2)
            .map(|k| {
                let l = crate::lower::lower(&m, k, &mut errors);
                cost(&m, &m.methods[k], &plan(&m, &m.methods[k], l.pre.as_ref()))
            })
            .collect();
        assert!(errors.is_empty());
        // `loc(r)`: 2 operations (the read, `r`); the bind 2 more, the leaf 1, the entry 1.
        assert_eq!(costs[0], (2 + 2 + 1 + 1, 2 + 2 + 1 + 1, 1));
        // `loc(r) != d`: 4 and its branch 1, the leaf 1, per value 1 more, for 3 docks;
        // restarted, the loop's first value 1, then one value's way down.
        assert_eq!(costs[1], (3 * (5 + 1 + 1) + 1, 5 + 1 + 1 + 1, 3));
    }
}
