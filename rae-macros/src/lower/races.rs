//! Races between the branches of a `concurrent!`: a method that both branches can reach
//! (directly, or through subtasks and goals) and that chooses a parameter freely (the task does
//! not bind it, nor does its precondition fix it from others as `pos(c) == r`) and changes state keyed by it, by an assignment or a command whose model does,
//! or through the subtasks it passes it to, without `reserves:` for it. Both branches may choose the same object, and change its state
//! at once (two robots sent to one shelf). A warning at the parameter, naming the
//! `concurrent!` and the variables; `reserves:` makes the engine give each object to one
//! instance at a time.

use super::*;
use crate::analyse::Reserve;
use std::collections::BTreeSet;

const ITEM: &str = "race_between_concurrent_branches";

/// The warnings of every `concurrent!` of the domain.
pub fn races(m: &Model, lowered: &[Lowered], models: &[Option<LoweredModel>]) -> Vec<Warning> {
    let by_task = task_keyed(m, lowered, models);
    let keyed: Vec<Vec<(usize, BTreeSet<String>)>> = (0..m.methods.len())
        .map(|k| free_keyed(m, k, &lowered[k], models, &by_task))
        .collect();
    let mut out = Vec::new();
    let mut said = BTreeSet::new();
    for (owner, l) in lowered.iter().enumerate() {
        for (at, block) in l.blocks.iter().enumerate() {
            let Term::Concurrent { branches, .. } = &block.term else {
                continue;
            };
            let reach: Vec<BTreeSet<usize>> = branches
                .iter()
                .map(|&entry| {
                    let mut methods = BTreeSet::new();
                    for t in tasks_from(l, entry) {
                        reach_task(m, lowered, t, &mut methods);
                    }
                    methods
                })
                .collect();
            for (i, a) in reach.iter().enumerate() {
                for b in &reach[i + 1..] {
                    for &k in a.intersection(b) {
                        for (p, vars) in &keyed[k] {
                            if !said.insert((owner, at, k, *p)) {
                                continue;
                            }
                            out.push(warning(m, owner, l, at, k, *p, vars));
                        }
                    }
                }
            }
        }
    }
    out
}

fn warning(
    m: &Model,
    owner: usize,
    l: &Lowered,
    at: usize,
    k: usize,
    p: usize,
    vars: &BTreeSet<String>,
) -> Warning {
    let method = &m.methods[k];
    let param = &method.params[p].name;
    // The `concurrent!` by its line: the lowering kept each one's span in the order of their
    // blocks (they do not nest).
    let nth = l.blocks[..at]
        .iter()
        .filter(|b| matches!(b.term, Term::Concurrent { .. }))
        .count();
    let line = l
        .concurrents
        .get(nth)
        .and_then(|(_, s)| crate::suggest::line(*s))
        .map_or(String::new(), |n| format!(" (its last branch on line {n})"));
    let vars: Vec<String> = vars.iter().map(|v| format!("`{v}`")).collect();
    // Where the missing clause goes: `reserves:` comes right before the `pre:`.
    let (span, place) = match &method.pre {
        Some(pre) => (pre.span(), " (before its `pre:`)"),
        None => (param.span(), ""),
    };
    Warning {
        span,
        item: ITEM,
        note: format!(
            "method `{}` may run in two branches of the `concurrent!` of method `{}`{line} at once, each choosing `{param}` for itself: both may choose the same object and change {} of it side by side; add `reserves: {param}` to the method{place}, or silence this with `#[allow({ITEM})]` on it",
            method.name,
            m.methods[owner].name,
            vars.join(", ")
        ),
    }
}

/// Method `k`'s free parameters without `reserves:` and, for each, the variables it changes
/// keyed by it (see [`keyed_by`]).
fn free_keyed(
    m: &Model,
    k: usize,
    l: &Lowered,
    models: &[Option<LoweredModel>],
    by_task: &[Vec<BTreeSet<String>>],
) -> Vec<(usize, BTreeSet<String>)> {
    let method = &m.methods[k];
    // A parameter the precondition fixes from others (`pos(c) == r`) is what the state says
    // for them, not a choice.
    let fixed: BTreeSet<usize> = crate::scan::plan(m, method, l.pre.as_ref())
        .steps
        .iter()
        .filter_map(|s| match s {
            crate::scan::ScanStep::Bind { param, .. } => Some(*param),
            _ => None,
        })
        .collect();
    let mut out = Vec::new();
    for &p in &method.free {
        if method.reserves.contains(&Reserve::Param(p))
            || fixed.contains(&p)
            || !matches!(method.params[p].ty, crate::analyse::Ty::Obj(_))
        {
            continue;
        }
        let vars = keyed_by(m, l, models, by_task, p);
        if !vars.is_empty() {
            out.push((p, vars));
        }
    }
    out
}

/// The variables body `l` changes keyed by its parameter `p`: assignments with the parameter
/// among their arguments, commands given it whose models change a variable keyed by that
/// argument, and subtasks given it that change what is keyed by theirs (`by_task`).
fn keyed_by(
    m: &Model,
    l: &Lowered,
    models: &[Option<LoweredModel>],
    by_task: &[Vec<BTreeSet<String>>],
    p: usize,
) -> BTreeSet<String> {
    let is_param = |e: &TExpr, p: usize| matches!(e.kind, EKind::Param(q) if q == p);
    let mut vars = BTreeSet::new();
    for b in &l.blocks {
        match &b.term {
            Term::Assign { var, args, .. } if args.iter().any(|a| is_param(a, p)) => {
                vars.insert(m.vars[*var].name.to_string());
            }
            Term::Command { cmd, args, .. } => {
                let Some(model) = &models[*cmd] else { continue };
                for (j, _) in args.iter().enumerate().filter(|(_, a)| is_param(a, p)) {
                    for (var, eargs, _) in &model.effects {
                        if eargs.iter().any(|e| is_param(e, j)) {
                            vars.insert(m.vars[*var].name.to_string());
                        }
                    }
                }
            }
            Term::Task { task, args, .. } => {
                for (j, _) in args.iter().enumerate().filter(|(_, a)| is_param(a, p)) {
                    if let Some(v) = by_task.get(*task).and_then(|t| t.get(j)) {
                        vars.extend(v.iter().cloned());
                    }
                }
            }
            _ => {}
        }
    }
    vars
}

/// By task and parameter: the variables its methods change keyed by the object passed there,
/// through the subtasks they pass it to (a parameter passed down keeps its key), except in a
/// method that reserves it. A least fixed point over the calls.
fn task_keyed(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
) -> Vec<Vec<BTreeSet<String>>> {
    let mut out: Vec<Vec<BTreeSet<String>>> = m
        .tasks
        .iter()
        .map(|t| vec![BTreeSet::new(); t.params.len()])
        .collect();
    loop {
        let mut changed = false;
        for (method, l) in m.methods.iter().zip(lowered) {
            for (i, &p) in method.bound.iter().enumerate() {
                if method.reserves.contains(&Reserve::Param(p)) {
                    continue;
                }
                let vars = keyed_by(m, l, models, &out, p);
                let have = &mut out[method.target][i];
                let before = have.len();
                have.extend(vars);
                changed |= have.len() != before;
            }
        }
        if !changed {
            return out;
        }
    }
}

/// The tasks (and goals) a branch from block `entry` calls.
fn tasks_from(l: &Lowered, entry: usize) -> BTreeSet<usize> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![entry];
    let mut tasks = BTreeSet::new();
    while let Some(b) = todo.pop() {
        if b >= l.blocks.len() || !seen.insert(b) {
            continue;
        }
        if let Term::Task { task, .. } = &l.blocks[b].term {
            tasks.insert(*task);
        }
        todo.extend(super::writers::successors(&l.blocks[b].term));
    }
    tasks
}

/// Adds to `methods` every method that refining task `t` may run, subtasks' included.
fn reach_task(m: &Model, lowered: &[Lowered], t: usize, methods: &mut BTreeSet<usize>) {
    for (k, method) in m.methods.iter().enumerate() {
        if method.target != t || !methods.insert(k) {
            continue;
        }
        let l = &lowered[k];
        for sub in tasks_from(l, 0) {
            reach_task(m, lowered, sub, methods);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The notes `races` gives for a domain whose methods are `methods`.
    fn warned(methods: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Shelf = { s1, s2 };
                holding(r: Robot) -> Shelf | nil = nil;
            }
            action! { pick(r: Robot, s: Shelf) pre: true eff { holding(r) = s; } }
            task! { fetch(s: Shelf); both(); }
            method! { #methods }
        } };
        let b = crate::lower::built::build(tokens).clean();
        races(&b.m, &b.lowered, &b.models)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn a_free_robot_changed_in_two_branches_is_a_race_and_a_reserved_one_is_not() {
        let both = quote! {
            m_both() for both() { concurrent! { { fetch(s1) } { fetch(s2) } } }
        };
        let free = warned(quote! { m_fetch(s: Shelf, r: Robot) for fetch(s) { pick(r, s) } #both });
        assert_eq!(free.len(), 1, "{free:?}");
        assert!(
            free[0].starts_with(
                "method `m_fetch` may run in two branches of the `concurrent!` of method `m_both`"
            ) && free[0].contains("each choosing `r` for itself")
                && free[0].contains("change `holding` of it"),
            "{free:?}"
        );
        let held = warned(
            quote! { m_fetch(s: Shelf, r: Robot) for fetch(s) reserves: r { pick(r, s) } #both },
        );
        assert!(held.is_empty(), "{held:?}");
        let one = warned(quote! {
            m_fetch(s: Shelf, r: Robot) for fetch(s) { pick(r, s) }
            m_both() for both() { concurrent! { { fetch(s1) } { pick(r1, s2) } } }
        });
        assert!(one.is_empty(), "{one:?}");
    }
}
