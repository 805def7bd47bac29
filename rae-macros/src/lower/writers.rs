//! What can change what: a test whose value nothing can change where it is evaluated is a
//! wait that never ends, a stop that never fires, a goal no method can make hold.
//!
//! A state variable declared without `rigid` has writers: the platform's facts (every such
//! variable has a `Fact` variant), the effects of commands' models and the assignments of
//! bodies. A rigid relation or function has none: it is fixed for the domain or given when the
//! state is built. A method's parameters are fixed once its instance is chosen; constants and
//! quantified variables do not change either. Locals are taken as changing (a concurrent branch
//! may assign one), so a test that reads one is never reported.

use super::*;
use crate::analyse::Callable;
use std::collections::BTreeSet;

/// What a test reads, sorted by whether anything can write it.
#[derive(Default)]
pub(super) struct Reads {
    /// A state variable with writers, or a local.
    changing: bool,
    /// The rigid declarations read, by name: nothing writes them.
    fixed: BTreeSet<String>,
    /// Whether the test reads a parameter.
    params: bool,
}

impl Reads {
    pub(super) fn of(m: &Model, e: &TExpr) -> Self {
        let mut r = Reads::default();
        r.walk(m, e);
        r
    }

    fn walk(&mut self, m: &Model, e: &TExpr) {
        match &e.kind {
            EKind::Const(_) | EKind::Bound(_) => {}
            EKind::Param(_) => self.params = true,
            EKind::Local(_) => self.changing = true,
            EKind::Read { var, args } => {
                let v = &m.vars[*var];
                if v.rigid.is_some() {
                    self.fixed.insert(v.name.to_string());
                } else {
                    self.changing = true;
                }
                args.iter().for_each(|a| self.walk(m, a));
            }
            EKind::Rigid { rel, args } => {
                self.fixed.insert(m.rigids[*rel].name.to_string());
                args.iter().for_each(|a| self.walk(m, a));
            }
            EKind::Cmp { a, b, .. } | EKind::Arith { a, b, .. } => {
                self.walk(m, a);
                self.walk(m, b);
            }
            EKind::And(a, b) | EKind::Or(a, b) => {
                self.walk(m, a);
                self.walk(m, b);
            }
            EKind::Not(a) => self.walk(m, a),
            // The loop reads the state, whatever its body reads.
            EKind::Call { args, .. } => {
                self.changing = true;
                args.iter().for_each(|a| self.walk(m, a));
            }
            EKind::Quant { body, .. } => self.walk(m, body),
            EKind::Narrow { inner, .. } => self.walk(m, inner),
        }
    }

    /// Whether nothing the test reads can change, and it reads something declared (a test of
    /// constants alone is left to the checks of fixed outcomes).
    pub(super) fn fixed_only(&self) -> bool {
        !self.changing && (!self.fixed.is_empty() || self.params)
    }

    /// Whether the test reads nothing declared: no state variable, relation, local or
    /// parameter (only constants and quantified variables).
    pub(super) fn nothing(&self) -> bool {
        !self.changing && self.fixed.is_empty() && !self.params
    }

    /// What the test reads and why nothing writes it, for the message.
    pub(super) fn describe(&self, m: &Model, params: &str) -> String {
        let mut parts: Vec<String> = self
            .fixed
            .iter()
            .map(|name| {
                let why = match m.callables.get(name) {
                    Some(Callable::Var(_)) => "given when the state is built",
                    _ => "fixed for the domain",
                };
                format!("`{name}` (rigid, {why}: no command, fact or assignment writes it)")
            })
            .collect();
        if self.params {
            parts.push(params.to_string());
        }
        parts.join(" and ")
    }
}

/// Warnings for `stop:` tests and goal conditions that read only what nothing writes, and for
/// goals no method serves.
pub fn fixed_tests(m: &Model, lowered: &[Lowered], goals: &[Option<TExpr>]) -> Vec<Warning> {
    let mut out = Vec::new();
    for (mi, l) in m.methods.iter().zip(lowered) {
        let (Some(stop), Some(expr)) = (&l.stop, &mi.stop) else {
            continue;
        };
        let reads = Reads::of(m, stop);
        if reads.fixed_only() {
            out.push(Warning {
                span: expr.span(),
                item: "stop_that_nothing_can_change",
                note: format!(
                    "the `stop:` test of `{}` reads only {}, so it never changes while the method runs: it fails the method at once or never; test it in `pre:` instead",
                    mi.name,
                    reads.describe(m, "the method's parameters")
                ),
            });
        }
    }
    for (t, (task, cond)) in m.tasks.iter().zip(goals).enumerate() {
        let Some(cond) = cond else { continue };
        if task.kind != SigKind::Goal {
            continue;
        }
        let reads = Reads::of(m, cond);
        if let (Some(written), false) = (&task.pre, reads.nothing()) {
            let params: Vec<String> = task.params.iter().map(|p| p.name.to_string()).collect();
            let span = written.span();
            out.extend(super::truth::warning(
                m,
                &params,
                &[],
                cond,
                span,
                "goal condition",
            ));
        }
        if reads.fixed_only() {
            out.push(Warning {
                span: task.name.span(),
                item: "goal_that_nothing_can_make_hold",
                note: format!(
                    "goal `{}` reads only {}, so no method can make it hold: `achieve` succeeds at once or fails; test it with `if` instead",
                    task.name,
                    reads.describe(m, "the goal's parameters")
                ),
            });
            continue;
        }
        out.extend(methods_that_need_their_goal(m, lowered, t, cond));
        if !m.methods.iter().any(|mi| mi.target == t) {
            out.push(Warning {
                span: task.name.span(),
                item: "goal_that_nothing_can_make_hold",
                note: format!(
                    "goal `{}` has no method, so nothing can make it hold: `achieve` succeeds when it holds already and fails otherwise; write a method `... for {}(...)`, or test it with `if`",
                    task.name, task.name
                ),
            });
        }
    }
    out
}

/// Warnings for the methods of goal `t` (condition `cond`) whose `pre:` implies the goal: RAE
/// and SeRPE refine a goal only when it does not hold, so such a method is never chosen.
fn methods_that_need_their_goal(
    m: &Model,
    lowered: &[Lowered],
    t: usize,
    cond: &TExpr,
) -> Vec<Warning> {
    let goal = &m.tasks[t];
    let serving: Vec<usize> = (0..m.methods.len().min(lowered.len()))
        .filter(|k| m.methods[*k].target == t)
        .collect();
    let needing: Vec<usize> = serving
        .iter()
        .copied()
        .filter(|k| {
            let mi = &m.methods[*k];
            let as_method = super::truth::rename_params(cond, &mi.bound);
            lowered[*k]
                .pre
                .as_ref()
                .is_some_and(|pre| super::truth::implies(m, pre, &as_method))
        })
        .collect();
    let all = needing.len() == serving.len();
    needing
        .iter()
        .filter_map(|k| {
            let mi = &m.methods[*k];
            let pre = mi.pre.as_ref()?;
            let tail = if all {
                format!(", and no method of `{}` can make it hold", goal.name)
            } else {
                String::new()
            };
            Some(Warning {
                span: pre.span(),
                item: "method_that_needs_its_goal",
                note: format!(
                    "method `{}` serves goal `{}`, but its `pre:` holds only where the goal already holds; `achieve` refines a goal only while it does not hold, so the method is never chosen{tail}; test in `pre:` what the method needs to start, not the goal it reaches",
                    mi.name, goal.name
                ),
            })
        })
        .collect()
}

/// Steps a goal's monitoring never lets run: in a method for a goal, the statement right after
/// a command whose model's effects make the goal hold (whatever the state before). RAE ends the
/// method as soon as its goal holds, so what follows is skipped whenever the command does what
/// its model says.
pub fn after_goal(
    m: &Model,
    lowered: &[Lowered],
    goals: &[Option<TExpr>],
    models: &[Option<LoweredModel>],
) -> Vec<Warning> {
    let mut out = Vec::new();
    for (mi, l) in m.methods.iter().zip(lowered) {
        let goal = &m.tasks[mi.target];
        let Some(Some(cond)) = goals.get(mi.target) else {
            continue;
        };
        if goal.kind != SigKind::Goal {
            continue;
        }
        let cond = super::truth::rename_params(cond, &mi.bound);
        for (cmd, args, span) in &l.after_command {
            let Some(Some(model)) = models.get(*cmd) else {
                continue;
            };
            if makes_goal_hold(m, &cond, model, args) {
                let command = &m.commands[*cmd].name;
                out.push(Warning {
                    span: *span,
                    item: "step_after_its_goal_holds",
                    note: format!("this step never runs: the model of `{command}` makes goal `{}` hold, and the goal's monitoring ends method `{}` as soon as it holds; put the step before `{command}`, or in `{command}`'s effects", goal.name, mi.name),
                });
            }
        }
    }
    out
}

/// Whether the effects of `model`, triggered with `args`, make goal condition `cond` (in the
/// method's terms) hold whatever the state before: they are put in place of the reads they
/// assign, and the condition is then tried as a test.
pub(super) fn makes_goal_hold(
    m: &Model,
    cond: &TExpr,
    model: &LoweredModel,
    args: &[TExpr],
) -> bool {
    use super::truth::{always, rewrite};
    let key = |e: &TExpr| format!("{:?}", e.kind);
    // The effects with the command's parameters read as this call's arguments.
    let call = |e: &TExpr| {
        rewrite(e, &|x| match x.kind {
            EKind::Param(k) => args.get(k).cloned(),
            _ => None,
        })
    };
    let effects: Vec<(String, TExpr)> = model
        .effects
        .iter()
        .map(|(var, eargs, value)| {
            let target = TExpr {
                kind: EKind::Read {
                    var: *var,
                    args: eargs.iter().map(call).collect(),
                },
                ty: value.ty.clone(),
            };
            (key(&target), call(value))
        })
        .collect();
    let after = rewrite(cond, &|x| match x.kind {
        EKind::Read { .. } => {
            let k = key(x);
            effects
                .iter()
                .find(|(t, _)| *t == k)
                .map(|(_, v)| v.clone())
        }
        _ => None,
    });
    key(&after) != key(cond) && always(m, &after)
}

/// The blocks each block goes on to.
pub(super) fn successors(t: &Term) -> Vec<usize> {
    match t {
        Term::Goto(n) => vec![*n],
        Term::If { then, els, .. } | Term::IfExists { then, els, .. } => vec![*then, *els],
        Term::Assign { next, .. }
        | Term::Command { next, .. }
        | Term::Task { next, .. }
        | Term::Suspend { next }
        | Term::WaitUntil { next, .. } => vec![*next],
        Term::Concurrent { branches, next } => {
            let mut v = branches.clone();
            v.push(*next);
            v
        }
        Term::Fail | Term::Done => Vec::new(),
    }
}

/// Waits that only the waiting method could end: a `wait_until` whose test cannot hold while a
/// state variable keeps the constant this method assigned it before the wait (on every way
/// there), where no other method assigns that variable and every command whose model does is
/// triggered only by this method, after the wait. Facts from the platform could still change
/// it, so this is a warning.
pub fn self_deadlock(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
) -> Vec<Warning> {
    let key = |e: &TExpr| format!("{:?}", e.kind);
    let mut out = Vec::new();
    for (k, (mi, l)) in m.methods.iter().zip(lowered).enumerate() {
        if l.blocks
            .iter()
            .any(|b| matches!(b.term, Term::Concurrent { .. }))
        {
            continue;
        }
        let preds = predecessors(l);
        for (wait, span) in &l.waits {
            let Term::WaitUntil { cond, next } = &l.blocks[*wait].term else {
                continue;
            };
            let after = reach(l, *next);
            if after[*wait] {
                continue; // in a loop: the steps after it come before it again
            }
            let Some((var, target, read, value)) = assigned_before(l, &preds, *wait, cond) else {
                let at = (k, *wait, *span);
                out.extend(waits_for_its_own_step(m, lowered, at, cond, &after, models));
                continue;
            };
            let held = super::truth::rewrite(cond, &|x| (key(x) == target).then(|| value.clone()));
            if super::truth::value_of(m, &held) != Some(false) {
                continue;
            }
            // Who else writes it: another method's assignment, or a command triggered elsewhere.
            let writes = |c: usize| {
                models.get(c).and_then(|x| x.as_ref()).is_some_and(|md| {
                    md.effects.iter().any(|(v, _, _)| *v == var) || md.senses.contains(&var)
                })
            };
            let elsewhere = m
                .methods
                .iter()
                .zip(lowered)
                .enumerate()
                .any(|(j, (_, lj))| {
                    lj.blocks
                        .iter()
                        .enumerate()
                        .any(|(b, block)| match &block.term {
                            Term::Assign { var: v, .. } => *v == var && j != k,
                            Term::Command { cmd, .. } => writes(*cmd) && (j != k || !after[b]),
                            _ => false,
                        })
                });
            if elsewhere {
                continue;
            }
            let shown = super::truth::show(
                m,
                &mi.params
                    .iter()
                    .map(|p| p.name.to_string())
                    .collect::<Vec<_>>(),
                &l.locals
                    .iter()
                    .map(|x| x.name.to_string())
                    .collect::<Vec<_>>(),
                &read,
            );
            out.push(Warning {
                span: *span,
                item: "wait_for_what_only_this_method_changes",
                note: format!("this `wait_until` waits for ever: it cannot hold while `{shown}` keeps the value method `{}` gave it before the wait, and only this method's own steps after the wait change it (no other method, and no command triggered elsewhere); unless the platform reports `{shown}` changed (a command whose completion reports it says so with `senses: {}` in its model), move the wait, or test what another stack changes", mi.name, m.vars[var].name),
            });
        }
    }
    out
}

/// A wait of method `k` (block `wait`, test `cond`) for a value of a variable that starts at its
/// declared value, where the test cannot hold: the only writes of the variable in the domain
/// are this method's own steps after the wait (no other method, no command's model), and one of
/// them gives a value the test needs. Every stack of the method waits there before any gives it:
/// `wait_until(dock_user() != nil); dock_user() = r` for `== nil`. Facts from the platform and
/// a problem's initial state could still change it, so this is a warning.
fn waits_for_its_own_step(
    m: &Model,
    lowered: &[Lowered],
    (k, wait, span): (usize, usize, proc_macro2::Span),
    cond: &TExpr,
    after: &[bool],
    models: &[Option<LoweredModel>],
) -> Option<Warning> {
    let (mi, l) = (&m.methods[k], &lowered[k]);
    // A test of a parameter the method reserves is `wait_that_only_its_own_later_steps_end`'s.
    let reserved = std::cell::Cell::new(false);
    super::truth::rewrite(cond, &|x| {
        if let EKind::Param(p) = x.kind {
            let held = mi.reserves.contains(&crate::analyse::Reserve::Param(p));
            reserved.set(reserved.get() || held);
        }
        None
    });
    if reserved.get() {
        return None;
    }
    let with = |var: usize, by: &TExpr| {
        super::truth::rewrite(cond, &|x| match &x.kind {
            EKind::Read { var: v, .. } if *v == var => Some(by.clone()),
            _ => None,
        })
    };
    let vars = std::cell::RefCell::new(std::collections::BTreeSet::new());
    super::truth::rewrite(cond, &|x| {
        if let EKind::Read { var, .. } = x.kind {
            vars.borrow_mut().insert(var);
        }
        None
    });
    for var in vars.into_inner() {
        let v = &m.vars[var];
        let by_model = models
            .iter()
            .flatten()
            .any(|md| md.effects.iter().any(|(x, _, _)| *x == var) || md.senses.contains(&var));
        let mut own = Vec::new();
        let mut elsewhere = by_model || v.rigid.is_some();
        for (j, lj) in lowered.iter().enumerate() {
            for (b, block) in lj.blocks.iter().enumerate() {
                if let Term::Assign { var: x, value, .. } = &block.term {
                    if *x == var {
                        if j == k && after[b] && b != wait {
                            own.push(value.clone());
                        } else {
                            elsewhere = true;
                        }
                    }
                }
            }
        }
        if elsewhere || own.is_empty() {
            continue;
        }
        let start = TExpr {
            kind: EKind::Const(v.default),
            ty: v.ty.clone(),
        };
        if super::truth::value_of(m, &with(var, &start)) != Some(false) {
            continue;
        }
        let Some(gives) = own
            .iter()
            .find(|value| super::truth::value_of(m, &with(var, value)) == Some(true))
        else {
            continue;
        };
        let names: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let test = super::truth::show(m, &names, &locals, cond);
        let given = super::truth::show(m, &names, &locals, gives);
        let first = super::truth::show(m, &names, &locals, &start);
        return Some(Warning {
            span,
            item: "wait_for_what_only_this_method_changes",
            note: format!("this `wait_until({test})` waits for ever: `{}` starts at `{first}`, and the only step of the domain that gives it a value the test needs is method `{}`'s own after the wait (`{} = {given}`), so every stack of the method waits here before any gives it; was the opposite test meant? (unless the platform reports `{}` changed)", v.name, mi.name, v.name, v.name),
        });
    }
    None
}

/// The blocks that go on to each block.
fn predecessors(l: &Lowered) -> Vec<Vec<usize>> {
    let n = l.blocks.len();
    let mut preds = vec![Vec::new(); n];
    for (b, block) in l.blocks.iter().enumerate() {
        for s in successors(&block.term).into_iter().filter(|s| *s < n) {
            preds[s].push(b);
        }
    }
    preds
}

/// The blocks reachable from `from`, itself included.
fn reach(l: &Lowered, from: usize) -> Vec<bool> {
    let n = l.blocks.len();
    let mut seen = vec![false; n];
    let mut todo = vec![from];
    while let Some(b) = todo.pop() {
        if b < n && !std::mem::replace(&mut seen[b], true) {
            todo.extend(successors(&l.blocks[b].term));
        }
    }
    seen
}

/// Backwards from block `wait`, the first assignment of a constant to what `cond` reads, the
/// same on every way there: its variable, the read's key, the read and the constant.
fn assigned_before(
    l: &Lowered,
    preds: &[Vec<usize>],
    wait: usize,
    cond: &TExpr,
) -> Option<(usize, String, TExpr, TExpr)> {
    let key = |e: &TExpr| format!("{:?}", e.kind);
    let n = l.blocks.len();
    let mut found: Option<(usize, String, TExpr, TExpr)> = None;
    let mut seen = vec![false; n];
    let mut todo = preds[wait].clone();
    if todo.is_empty() {
        return None;
    }
    while let Some(b) = todo.pop() {
        if std::mem::replace(&mut seen[b], true) {
            continue;
        }
        if let Term::Assign {
            var, args, value, ..
        } = &l.blocks[b].term
        {
            if matches!(value.kind, EKind::Const(_)) {
                let target = TExpr {
                    kind: EKind::Read {
                        var: *var,
                        args: args.clone(),
                    },
                    ty: value.ty.clone(),
                };
                let same = found
                    .as_ref()
                    .is_none_or(|(_, t, _, v)| *t == key(&target) && key(v) == key(value));
                if cond_reads(cond, &key(&target)) && same {
                    found = Some((*var, key(&target), target, value.clone()));
                    continue;
                }
            }
        }
        if b == 0 {
            return None;
        }
        todo.extend(preds[b].iter().copied());
    }
    found
}

/// Whether `e` reads the state variable read keyed `target`.
fn cond_reads(e: &TExpr, target: &str) -> bool {
    let found = std::cell::Cell::new(false);
    super::truth::rewrite(e, &|x| {
        if format!("{:?}", x.kind) == target {
            found.set(true);
        }
        None
    });
    found.get()
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    use crate::lower::built::build;

    /// The errors and warnings of a domain whose method `m` has `stop` and `body`.
    fn report(stop: proc_macro2::TokenStream, body: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Location = { l1, l2 };
                loc(r: Robot) -> Location = l1;
                rigid near(a: Location, b: Location) = { (l1, l2) };
            }
            task! { go(r: Robot); }
            goal! { linked(a: Location) = near(a, l2); there(r: Robot) = loc(r) == l2; }
            method! {
                m(r: Robot) for go(r) stop: #stop #body
                ml(a: Location) for linked(a) { go(r1) }
                mt(r: Robot) for there(r) { go(r) }
            }
        } };
        let b = build(tokens);
        let mut out: Vec<String> = b.errors.iter().map(ToString::to_string).collect();
        out.extend(
            fixed_tests(&b.m, &b.lowered, &b.goals)
                .into_iter()
                .map(|w| w.item.to_string()),
        );
        out
    }

    #[test]
    fn tests_that_read_only_rigids_and_parameters_are_reported() {
        let out = report(
            quote!(near(l1, l1)),
            quote!({ wait_until(near(l1, l2) || r == r1) }),
        );
        assert_eq!(out.len(), 3, "{out:?}");
        assert!(
            out[0].starts_with("this `wait_until` reads only `near`"),
            "{out:?}"
        );
        assert!(out[0].contains("and the method's parameters"), "{out:?}");
        assert_eq!(
            out[1..],
            [
                "stop_that_nothing_can_change",
                "goal_that_nothing_can_make_hold"
            ]
        );
    }

    #[test]
    fn a_test_that_also_reads_a_variable_or_a_local_is_not() {
        let out = report(
            quote!(near(loc(r), l1)),
            quote!({
                let k: bool = true;
                wait_until(near(loc(r), l2));
                wait_until(k && near(l1, l2))
            }),
        );
        assert_eq!(
            out,
            ["goal_that_nothing_can_make_hold"],
            "only `linked` reads rigids alone"
        );
    }

    /// The warnings about goal `there` whose methods have the tests `pres`.
    fn needing(pres: &[proc_macro2::TokenStream]) -> Vec<String> {
        let methods = pres.iter().enumerate().map(|(k, pre)| {
            let name = quote::format_ident!("m{k}");
            quote!(#name(r: Robot, l: Location) for there(r, l) pre: #pre { go(r) })
        });
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Location = { l1, l2, l3 };
                loc(r: Robot) -> Location = l1;
                ready(r: Robot) -> bool = false;
            }
            task! { go(r: Robot); }
            goal! { there(r: Robot, l: Location) = loc(r) == l && ready(r); }
            method! { #(#methods)* }
        } };
        let b = build(tokens);
        assert!(b.errors.is_empty(), "{:?}", b.errors);
        fixed_tests(&b.m, &b.lowered, &b.goals)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn a_goal_method_whose_pre_implies_the_goal_is_reported() {
        let out = needing(&[quote!(ready(r) && loc(r) == l)]);
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].starts_with("method `m0` serves goal `there`, but its `pre:` holds only where"),
            "{}",
            out[0]
        );
        assert!(out[0].contains("no method of `there` can make it hold"));
        // One of two: the other can make it hold.
        let out = needing(&[quote!(loc(r) == l && ready(r)), quote!(!ready(r))]);
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(!out[0].contains("no method of"), "{}", out[0]);
        // Near misses: a part of the goal, its negation, another place.
        let out = needing(&[
            quote!(loc(r) == l),
            quote!(!(loc(r) == l && ready(r))),
            quote!(ready(r) && loc(r) == l1),
            quote!(ready(r) && loc(r) != l),
        ]);
        assert!(out.is_empty(), "{out:?}");
    }

    #[test]
    fn a_goal_without_a_method_is_reported() {
        let tokens = quote! { mod d {
            state! { type Robot = { r1 }; ready(r: Robot) -> bool = false; }
            goal! { set(r: Robot) = ready(r); }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let goals: Vec<_> = (0..m.tasks.len())
            .map(|k| lower_goal(&m, k, &mut errors))
            .collect();
        let out = fixed_tests(&m, &[], &goals);
        assert!(errors.is_empty());
        assert_eq!(out.len(), 1);
        assert!(
            out[0].note.starts_with("goal `set` has no method"),
            "{}",
            out[0].note
        );
    }

    /// The warnings `after_goal` gives for `methods` over a shelf domain.
    fn after(methods: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Shelf = { s1 };
                type Place = { home, packing };
                shelf(s: Shelf) -> Place = home;
                checked(s: Shelf) -> bool = false;
                busy(r: Robot) -> bool = false;
            }
            action! {
                put(r: Robot, s: Shelf, p: Place) eff { shelf(s) = p; }
                check(r: Robot, s: Shelf) eff { checked(s) = true; }
            }
            task! { stow(s: Shelf, p: Place); }
            goal! {
                placed(s: Shelf, p: Place) = shelf(s) == p;
                done(s: Shelf, p: Place) = shelf(s) == p && checked(s);
            }
            method! { #methods }
        } };
        let b = build(tokens);
        assert!(b.errors.is_empty(), "{:?}", b.errors);
        after_goal(&b.m, &b.lowered, &b.goals, &b.models)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn a_step_after_the_command_that_makes_the_goal_hold_is_reported() {
        let out = after(quote! {
            m(s: Shelf, p: Place, r: Robot) for placed(s, p) pre: !busy(r) {
                busy(r) = true; put(r, s, p); busy(r) = false;
            }
        });
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].contains("the model of `put` makes goal `placed` hold"),
            "{}",
            out[0]
        );
        // Near misses: part of the goal, another place, a task.
        let out = after(quote! {
            m1(s: Shelf, p: Place, r: Robot) for done(s, p) { put(r, s, p); check(r, s) }
            m2(s: Shelf, p: Place, r: Robot) for placed(s, p) { put(r, s, home); put(r, s, p) }
            m3(s: Shelf, p: Place, r: Robot) for stow(s, p) { put(r, s, p); busy(r) = false }
        });
        assert!(out.is_empty(), "{out:?}");
    }
}
