//! Holds written by hand: a state variable used as a lock, `wait_until(holder() == nil);
//! holder() = a; ...; holder() = nil;`. A cell is such a lock where some `wait_until` waits for
//! it to equal a constant (the free value) and some body assigns it another value (the take).
//! Three mistakes follow from the steps alone:
//!
//! - a take after which some way to the method's end gives nothing back, where another way
//!   does (or nothing in the domain ever does): every stack waiting for the free value then
//!   waits for ever, and the warning is at the take, not at the waits lines away;
//! - a take with no wait for the free value before it, in a method that may run on two stacks
//!   at once (its task is `#[external]`, an event's, or called in a `concurrent!` branch, or
//!   below one of those) while another method waits on the same variable: two stacks take it;
//! - a wait for the cell to equal an object the method reserves, where the only step that gives
//!   it that value is the method's own, after the wait: nothing else can (a stack writes an
//!   object's value only while it holds it, and this method holds it), so it waits for ever.
//!
//! A wait and the assignment right after it are one step for the other stacks (a wait that holds
//! goes on in the same resume), so the wait is the guard; a `pre:` is not.

use super::symbolic::fixed_point;
use super::writers::successors;
use super::*;
use crate::analyse::{Const, Reserve, SigKind};
use std::collections::BTreeSet;

fn key(e: &TExpr) -> String {
    format!("{:?}", e.kind)
}

fn args_key(args: &[TExpr]) -> String {
    args.iter().map(key).collect::<Vec<_>>().join(",")
}

/// The conjuncts `var(args) == value` of `e`.
fn equalities(e: &TExpr, out: &mut Vec<(usize, Vec<TExpr>, TExpr)>) {
    match &e.kind {
        EKind::And(a, b) => {
            equalities(a, out);
            equalities(b, out);
        }
        EKind::Cmp {
            op: CmpOp::Eq,
            a,
            b,
        } => {
            for (x, v) in [(a, b), (b, a)] {
                if let EKind::Read { var, args } = &x.kind {
                    out.push((*var, args.clone(), (**v).clone()));
                }
            }
        }
        _ => {}
    }
}

/// A lock: a variable and the constant some `wait_until` waits for it to equal.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Lock {
    var: usize,
    free: u32,
}

/// Every wait for a lock to be free: (lock, method, block, the cell's arguments' key).
fn free_waits(m: &Model, lowered: &[Lowered]) -> Vec<(Lock, usize, usize, String)> {
    let mut out = Vec::new();
    for (k, l) in lowered.iter().enumerate() {
        for (b, block) in l.blocks.iter().enumerate() {
            let Term::WaitUntil { cond, .. } = &block.term else {
                continue;
            };
            let mut eqs = Vec::new();
            equalities(cond, &mut eqs);
            for (var, args, v) in eqs {
                if let (EKind::Const(Const::Obj(free)), None) = (&v.kind, &m.vars[var].rigid) {
                    out.push((Lock { var, free: *free }, k, b, args_key(&args)));
                }
            }
        }
    }
    out
}

/// Whether the steps of `t` may give `lock` its free value (for a cell with arguments `args`
/// where it is an assignment), subtasks read with `tasks` (which may, by task).
fn gives_back(
    models: &[Option<LoweredModel>],
    tasks: &[bool],
    lock: Lock,
    t: &Term,
    args: Option<&str>,
) -> bool {
    let free = |v: &TExpr| matches!(v.kind, EKind::Const(Const::Obj(c)) if c == lock.free);
    match t {
        Term::Assign {
            var,
            args: a,
            value,
            ..
        } => *var == lock.var && free(value) && args.is_none_or(|k| k == args_key(a)),
        Term::Command { cmd, .. } => models.get(*cmd).and_then(|x| x.as_ref()).is_some_and(|md| {
            md.effects
                .iter()
                .any(|(v, _, val)| *v == lock.var && free(val))
                || md.senses.contains(&lock.var)
        }),
        Term::Task { task, .. } => tasks[*task],
        _ => false,
    }
}

/// By task: whether its methods may give `lock` back (through every task they refine).
fn tasks_giving_back(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
    lock: Lock,
) -> Vec<bool> {
    let mut out = vec![false; m.tasks.len()];
    fixed_point(
        &mut out,
        usize::MAX,
        |a, b| a == b,
        |out| {
            for (mi, l) in m.methods.iter().zip(lowered) {
                let gives = l
                    .blocks
                    .iter()
                    .any(|b| gives_back(models, out, lock, &b.term, None));
                out[mi.target] |= gives;
            }
        },
    );
    out
}

/// The blocks of each `concurrent!`'s branches, and the `concurrent!`'s block, by block.
fn branch_of(l: &Lowered) -> Vec<Option<usize>> {
    let mut out = vec![None; l.blocks.len()];
    for (c, block) in l.blocks.iter().enumerate() {
        if let Term::Concurrent { branches, next } = &block.term {
            let mut stack = branches.clone();
            while let Some(x) = stack.pop() {
                if x >= out.len() || x == *next || out[x].is_some() {
                    continue;
                }
                out[x] = Some(c);
                stack.extend(successors(&l.blocks[x].term));
            }
        }
    }
    out
}

/// The blocks after block `b` of `l` (a branch's end goes on after its `concurrent!`, which is
/// taken whole), stopping at blocks where `stop` holds; whether a method's end is reached.
fn ways(l: &Lowered, b: usize, stop: &dyn Fn(usize) -> bool) -> (BTreeSet<usize>, bool) {
    let branch = branch_of(l);
    let mut seen = BTreeSet::new();
    let mut end = false;
    let next = |x: usize| -> Vec<usize> {
        match &l.blocks[x].term {
            Term::Done => branch[x].map_or(Vec::new(), |c| match &l.blocks[c].term {
                Term::Concurrent { next, .. } => vec![*next],
                _ => Vec::new(),
            }),
            Term::Concurrent { next, .. } => vec![*next],
            t => successors(t),
        }
    };
    let mut stack = next(b);
    while let Some(x) = stack.pop() {
        if x >= l.blocks.len() || !seen.insert(x) || stop(x) {
            continue;
        }
        if matches!(l.blocks[x].term, Term::Done) && branch[x].is_none() {
            end = true;
        }
        stack.extend(next(x));
    }
    (seen, end)
}

/// Tasks that may run on two stacks at once: `#[external]` ones and events' (what arrives from
/// outside), those called in a `concurrent!` branch, and every task below one of them.
fn concurrent_tasks(m: &Model, lowered: &[Lowered]) -> Vec<bool> {
    let mut out: Vec<bool> = m
        .tasks
        .iter()
        .map(|t| t.external || t.kind == SigKind::Event)
        .collect();
    for l in lowered {
        for (x, c) in branch_of(l).iter().enumerate() {
            if let (Some(_), Term::Task { task, .. }) = (c, &l.blocks[x].term) {
                out[*task] = true;
            }
        }
    }
    fixed_point(
        &mut out,
        usize::MAX,
        |a, b| a == b,
        |out| {
            for (mi, l) in m.methods.iter().zip(lowered) {
                if !out[mi.target] {
                    continue;
                }
                for b in &l.blocks {
                    if let Term::Task { task, .. } = b.term {
                        out[task] = true;
                    }
                }
            }
        },
    );
    out
}

/// Findings of the holds written by hand (see the module's docs).
pub fn hand_holds(m: &Model, lowered: &[Lowered], models: &[Option<LoweredModel>]) -> Vec<Warning> {
    if lowered.len() != m.methods.len() {
        return Vec::new();
    }
    let waits = free_waits(m, lowered);
    let locks: BTreeSet<Lock> = waits.iter().map(|w| w.0).collect();
    let two = concurrent_tasks(m, lowered);
    let mut out = Vec::new();
    for lock in locks {
        let tasks = tasks_giving_back(m, lowered, models, lock);
        let anywhere = lowered.iter().any(|l| {
            l.blocks
                .iter()
                .any(|b| gives_back(models, &tasks, lock, &b.term, None))
        });
        let cx = Cx {
            m,
            models,
            lock,
            tasks,
            anywhere,
            waits: &waits,
            two: &two,
        };
        for (k, l) in lowered.iter().enumerate() {
            for (b, block) in l.blocks.iter().enumerate() {
                if let Term::Assign {
                    var, args, value, ..
                } = &block.term
                {
                    let taken = *var == lock.var
                        && !matches!(value.kind, EKind::Const(Const::Obj(c)) if c == lock.free);
                    if taken {
                        out.extend(cx.take(k, l, b, args));
                    }
                }
            }
        }
    }
    out.extend(own_waits(m, lowered, models));
    out
}

/// What the findings at the takes of one lock read.
struct Cx<'a> {
    m: &'a Model,
    models: &'a [Option<LoweredModel>],
    lock: Lock,
    /// By task: whether its methods may give the lock back.
    tasks: Vec<bool>,
    /// Whether any step of the domain gives it back.
    anywhere: bool,
    waits: &'a [(Lock, usize, usize, String)],
    /// By task: whether two stacks may run it at once.
    two: &'a [bool],
}

impl Cx<'_> {
    /// The findings at the take in block `b` of method `k` (body `l`), of the cell `args`.
    fn take(&self, k: usize, l: &Lowered, b: usize, args: &[TExpr]) -> Vec<Warning> {
        let (m, lock) = (self.m, self.lock);
        let Some(span) = l.steps.get(&b).copied() else {
            return Vec::new();
        };
        let mi = &m.methods[k];
        let params: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(m, &params, &locals, e);
        let free = show(&TExpr {
            kind: EKind::Const(Const::Obj(lock.free)),
            ty: m.vars[lock.var].ty.clone(),
        });
        let ak = args_key(args);
        let cell = format!(
            "{}({})",
            var_name(m, lock.var),
            args.iter().map(show).collect::<Vec<_>>().join(", ")
        );
        let gives =
            |y: usize| gives_back(self.models, &self.tasks, lock, &l.blocks[y].term, Some(&ak));
        let releases = |x: usize| {
            gives(x)
                || matches!(&l.blocks[x].term, Term::Concurrent { branches, .. }
                    if branches.iter().any(|e| gives(*e) || ways(l, *e, &|_| false).0.into_iter().any(gives)))
        };
        let mut out = Vec::new();
        let meant = ways(l, b, &|_| false).0.into_iter().any(releases);
        let (_, leaks) = ways(l, b, &releases);
        if leaks && (meant || !self.anywhere) {
            let why = if meant {
                "some way gives it back, but another reaches the method's end without"
            } else {
                "nothing in the domain gives it back"
            };
            out.push(Warning {
                span,
                item: "hold_taken_and_not_given_back",
                note: format!("this step takes `{cell}` as a hold (a `wait_until` waits for `{cell} == {free}`), and {why}: once method `{}` ends so, every stack waiting for `{cell} == {free}` waits for ever; write `{cell} = {free}` on every way to the end (or `reserves:` the object, which is given back by every way out)", mi.name),
            });
        }
        // A take with no wait before it, where two stacks may run the method.
        let others_wait = self.waits.iter().any(|w| w.0 == lock && w.1 != k);
        if !self.two[mi.target] || !others_wait {
            return out;
        }
        let guard = |x: usize| {
            self.waits
                .iter()
                .any(|w| w.0 == lock && w.1 == k && w.2 == x && w.3 == ak)
        };
        let mut stack = vec![0usize];
        let mut seen = BTreeSet::new();
        while let Some(x) = stack.pop() {
            if x >= l.blocks.len() || !seen.insert(x) || guard(x) {
                continue;
            }
            if x == b {
                out.push(Warning {
                    span,
                    item: "hold_taken_without_waiting",
                    note: format!("this step takes `{cell}` as a hold without waiting for `{cell} == {free}` first, while other methods wait for it, and method `{}` may run on two stacks at once (its task `{}` comes from outside or from a `concurrent!` branch): both stacks may take it, and the first's hold is lost; write `wait_until({cell} == {free});` right before it (a wait and the step after it are one step for the other stacks)", mi.name, m.tasks[mi.target].name),
                });
                break;
            }
            stack.extend(successors(&l.blocks[x].term));
        }
        out
    }
}

fn var_name(m: &Model, var: usize) -> String {
    m.vars[var].name.to_string()
}

/// What a write gives the variable a wait compares with parameter `p` of method `k`, which
/// `k` reserves: `Some(true)` where it is that parameter, written by `k` itself after the wait
/// (`after`); `Some(false)` where it cannot be that object (a constant not an object, `nil`, a
/// parameter another method reserves: that method writes it only while it holds it); `None`
/// where it may be.
fn gives_the_object(
    m: &Model,
    (k, p): (usize, usize),
    (at, after): (usize, bool),
    value: &TExpr,
) -> Option<bool> {
    match value.kind {
        EKind::Const(Const::Obj(0))
        | EKind::Const(Const::Bool(_))
        | EKind::Const(Const::Int(_)) => Some(false),
        EKind::Param(q) if at == k => (q == p && after).then_some(true),
        EKind::Param(q) => m.methods[at]
            .reserves
            .contains(&Reserve::Param(q))
            .then_some(false),
        _ => None,
    }
}

/// Waits for a cell to equal an object the waiting method reserves, where the only steps that
/// give it that object are the method's own after the wait (see the module's docs).
fn own_waits(m: &Model, lowered: &[Lowered], models: &[Option<LoweredModel>]) -> Vec<Warning> {
    let sensed: BTreeSet<usize> = models
        .iter()
        .flatten()
        .flat_map(|md| md.senses.iter().copied())
        .collect();
    let mut out = Vec::new();
    for (k, (mi, l)) in m.methods.iter().zip(lowered).enumerate() {
        for &(w, span) in &l.waits {
            let Some(Term::WaitUntil { cond, .. }) = l.blocks.get(w).map(|x| &x.term) else {
                continue;
            };
            let mut eqs = Vec::new();
            equalities(cond, &mut eqs);
            let (after, _) = ways(l, w, &|_| false);
            for (var, args, v) in eqs {
                let EKind::Param(p) = v.kind else { continue };
                if !mi.reserves.contains(&Reserve::Param(p))
                    || sensed.contains(&var)
                    || m.vars[var].rigid.is_some()
                {
                    continue;
                }
                let (own, may) = givers(m, (lowered, models), (k, p), var, &after);
                if may || own.is_empty() {
                    continue;
                }
                let params: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
                let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
                let show = |e: &TExpr| truth::show(m, &params, &locals, e);
                let cell = format!(
                    "{}({})",
                    var_name(m, var),
                    args.iter().map(&show).collect::<Vec<_>>().join(", ")
                );
                let line = l
                    .steps
                    .get(&own[0])
                    .and_then(|s| crate::suggest::line(*s))
                    .map_or(String::new(), |n| format!(" on line {n}"));
                out.push(Warning {
                    span,
                    item: "wait_that_only_its_own_later_steps_end",
                    note: format!("this `wait_until` waits for ever: it needs `{cell} == {}`, and the only step that gives `{cell}` that value is method `{}`'s own{line}, after the wait; `{}` is reserved by this method, so no other stack gives it (the other writers give `nil`, constants, or objects their methods hold); move that step before the wait, or wait for what another stack changes", params[p], mi.name, params[p]),
                });
                break;
            }
        }
    }
    out
}

/// The blocks of method `k` after its wait (`after`) that give `var` its parameter `p`, and
/// whether any other write in the domain may give it that object (see [`gives_the_object`]).
fn givers(
    m: &Model,
    (lowered, models): (&[Lowered], &[Option<LoweredModel>]),
    (k, p): (usize, usize),
    var: usize,
    after: &BTreeSet<usize>,
) -> (Vec<usize>, bool) {
    let mut own: Vec<usize> = Vec::new();
    let mut may = false;
    for (k2, l2) in lowered.iter().enumerate() {
        for (b2, block) in l2.blocks.iter().enumerate() {
            let here = (k2, k2 == k && after.contains(&b2));
            let found = match &block.term {
                Term::Assign { var: v2, value, .. } if *v2 == var => {
                    vec![gives_the_object(m, (k, p), here, value)]
                }
                Term::Command { cmd, args, .. } => match &models[*cmd] {
                    Some(md) => md
                        .effects
                        .iter()
                        .filter(|e| e.0 == var)
                        .map(|(_, _, value)| {
                            let value = match value.kind {
                                EKind::Param(i) => args.get(i).cloned()?,
                                _ => value.clone(),
                            };
                            gives_the_object(m, (k, p), here, &value)
                        })
                        .collect(),
                    None => vec![None],
                },
                _ => Vec::new(),
            };
            for f in found {
                match f {
                    Some(true) => own.push(b2),
                    Some(false) => {}
                    None => may = true,
                }
            }
        }
    }
    (own, may)
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The items of the findings for `methods` over a lift kept by hand.
    fn findings(external: bool, methods: proc_macro2::TokenStream) -> Vec<&'static str> {
        let ext = if external {
            quote!(#[external])
        } else {
            quote!()
        };
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Floor = { f1, f2 };
                lift_user() -> Robot | nil = nil;
                at(r: Robot) -> Floor = f1;
            }
            action! { ride(r: Robot, f: Floor) eff { at(r) = f; } }
            task! { #ext go(r: Robot, f: Floor); #ext call(r: Robot); }
            method! { #methods }
        } };
        let b = crate::lower::built::build(tokens).clean();
        hand_holds(&b.m, &b.lowered, &b.models)
            .into_iter()
            .map(|w| w.item)
            .collect()
    }

    #[test]
    fn a_hold_kept_on_one_way_is_reported_and_one_given_back_on_every_way_is_not() {
        let kept = quote! {
            m(r: Robot, f: Floor) for go(r, f) reserves: r {
                wait_until(lift_user() == nil);
                lift_user() = r;
                if at(r) != f { ride(r, f); lift_user() = nil; }
            }
        };
        assert_eq!(findings(false, kept), ["hold_taken_and_not_given_back"]);
        let given = quote! {
            m(r: Robot, f: Floor) for go(r, f) reserves: r {
                wait_until(lift_user() == nil);
                lift_user() = r;
                if at(r) != f { ride(r, f); lift_user() = nil; } else { lift_user() = nil; }
            }
        };
        assert!(findings(false, given).is_empty());
    }

    #[test]
    fn a_take_without_a_wait_is_reported_only_where_two_stacks_may_run_it() {
        let methods = quote! {
            m(r: Robot, f: Floor) for go(r, f) reserves: r {
                wait_until(lift_user() == nil);
                lift_user() = r;
                ride(r, f);
                lift_user() = nil;
            }
            m_call(r: Robot) for call(r) reserves: r { lift_user() = r; ride(r, f1); lift_user() = nil; }
        };
        assert_eq!(
            findings(true, methods.clone()),
            ["hold_taken_without_waiting"]
        );
        assert!(findings(false, methods).is_empty());
    }

    #[test]
    fn a_wait_only_the_method_itself_can_end_is_reported() {
        let own = quote! {
            m(r: Robot, f: Floor) for go(r, f) reserves: r {
                wait_until(lift_user() == r);
                lift_user() = r;
                lift_user() = nil;
            }
        };
        assert_eq!(
            findings(false, own.clone()),
            ["wait_that_only_its_own_later_steps_end"]
        );
        // Another method, which does not hold the robot, may send the lift for it.
        let sent = quote! {
            #own
            m_call(r: Robot) for call(r) { lift_user() = r; }
        };
        assert!(findings(false, sent).is_empty());
    }
}
