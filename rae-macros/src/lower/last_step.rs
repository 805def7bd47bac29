//! A goal's method whose last step is a command whose model changes nothing the goal reads.
//!
//! RAE monitors a goal: its method ends as soon as the goal holds. So when the method's last
//! step runs, the goal is false (or the method would have ended before it), and when that
//! step is a command whose model neither writes nor senses anything the goal reads, the goal
//! is still false after it: in the models the method ends without its goal on that way,
//! whatever the steps before it did or other stacks do in between. Unlike the symbolic
//! follow of the body (`symbolic::goal_warning`), this needs no state: it holds after
//! subtasks that wait and let others run, where the state is unknown. The usual cause is an
//! effect missing from the command's model (`unload`'s `eff` forgets `pos(i) = p`), so the
//! finding is at the model's effects, once per command whatever the number of methods that end
//! with it.

use super::dead::Warning;
use super::{EKind, Lowered, LoweredModel, TExpr, Term};
use crate::analyse::{Model, SigKind};
use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};

/// The findings, and the methods they are about (whose other goal findings would repeat them).
pub fn last_steps(
    m: &Model,
    lowered: &[Lowered],
    goals: &[Option<TExpr>],
    models: &[Option<LoweredModel>],
) -> (Vec<Warning>, BTreeSet<usize>) {
    // By command: the methods (and their goals) that end with it on some way.
    let mut by_cmd: BTreeMap<usize, Vec<(usize, BTreeSet<usize>)>> = BTreeMap::new();
    for (k, mi) in m.methods.iter().enumerate() {
        let Some(l) = lowered.get(k) else { continue };
        if m.tasks[mi.target].kind != SigKind::Goal {
            continue;
        }
        let Some(Some(cond)) = goals.get(mi.target) else {
            continue;
        };
        let Some(vars) = goal_reads(m, cond) else {
            continue;
        };
        let cond = super::truth::rename_params(cond, &mi.bound);
        let (preds, ends) = preds(l);
        for b in steps_before(l, &preds, &ends) {
            let Term::Command { cmd, .. } = l.blocks[b].term else {
                continue;
            };
            let Some(Some(model)) = models.get(cmd) else {
                continue;
            };
            // A step right after a command that makes the goal hold never runs: that is
            // `step_after_its_goal_holds`, not this.
            let skipped = steps_before(l, &preds, &[b]).into_iter().any(|p| {
                matches!(&l.blocks[p].term, Term::Command { cmd, args, .. }
                if models.get(*cmd).and_then(Option::as_ref).is_some_and(|md| {
                    super::writers::makes_goal_hold(m, &cond, md, args)
                }))
            });
            if skipped {
                continue;
            }
            let touches = model.effects.iter().any(|e| vars.contains(&e.0))
                || model.senses.iter().any(|v| vars.contains(v));
            if !touches {
                by_cmd.entry(cmd).or_default().push((k, vars.clone()));
            }
        }
    }
    let methods = by_cmd
        .values()
        .flat_map(|ends| ends.iter().map(|e| e.0))
        .collect();
    let out = by_cmd
        .into_iter()
        .map(|(cmd, ends)| finding(m, models, cmd, &ends))
        .collect();
    (out, methods)
}

/// The finding at command `cmd`'s model, which methods `ends` (with what their goals read) end
/// with.
fn finding(
    m: &Model,
    models: &[Option<LoweredModel>],
    cmd: usize,
    ends: &[(usize, BTreeSet<usize>)],
) -> Warning {
    let c = &m.commands[cmd];
    let span = c
        .eff
        .as_ref()
        .and_then(|e| e.first())
        .map_or(c.name.span(), syn::spanned::Spanned::span);
    let mut read = BTreeSet::new();
    let mut names = Vec::new();
    for (k, vars) in ends {
        read.extend(vars.iter().copied());
        let mi = &m.methods[*k];
        names.push(format!(
            "`{}` for goal `{}`",
            mi.name, m.tasks[mi.target].name
        ));
    }
    // What no model writes may come from the platform alone: its model should say so.
    let unwritten: Vec<String> = read
        .iter()
        .filter(|v| {
            models
                .iter()
                .flatten()
                .all(|md| md.effects.iter().all(|e| e.0 != **v) && !md.senses.contains(*v))
        })
        .map(|v| m.vars[*v].name.to_string())
        .collect();
    let platform = if unwritten.is_empty() {
        String::new()
    } else {
        format!(
            " (no model writes `{}`: if the platform reports it after `{}`, add `senses: {}` to its model)",
            unwritten.join("`, `"),
            c.name,
            unwritten.join(", ")
        )
    };
    let read: Vec<String> = read
        .iter()
        .map(|v| format!("`{}`", m.vars[*v].name))
        .collect();
    let what = if c.eff.is_some() {
        "whose effects write"
    } else {
        "whose model has no effects and writes"
    };
    Warning {
        span,
        item: "goal_method_that_cannot_end_with_its_goal",
        note: format!(
            "{} with `{}`, {what} nothing the goal reads ({}): the goal is false when that last step runs (a goal's method ends as soon as its goal holds), so it is still false after it, and in the models the method fails with `GoalNotReached` there (a planner finds no plan through it); do `{}`'s effects miss an assignment{platform}, or does the method miss its last step?",
            if names.len() == 1 {
                format!("method {} ends", names[0])
            } else {
                format!("methods {} end", names.join(" and "))
            },
            c.name,
            read.join(", "),
            c.name
        ),
    }
}

/// The state variables goal `cond` reads, through the derived functions it calls; `None`
/// where a function's body is not known.
fn goal_reads(m: &Model, cond: &TExpr) -> Option<BTreeSet<usize>> {
    let vars = RefCell::new(BTreeSet::new());
    let mut seen = BTreeSet::new();
    let mut todo = vec![cond.clone()];
    while let Some(e) = todo.pop() {
        let calls = RefCell::new(Vec::new());
        super::truth::rewrite(&e, &|x| {
            match &x.kind {
                EKind::Read { var, .. } => {
                    vars.borrow_mut().insert(*var);
                }
                EKind::Call { f, .. } => calls.borrow_mut().push(*f),
                _ => {}
            }
            None
        });
        for f in calls.into_inner() {
            if seen.insert(f) {
                todo.push(m.functions.get(f)?.lowered.clone()?);
            }
        }
    }
    Some(vars.into_inner())
}

/// By block: the blocks that go on to it in the main flow from the start (a `concurrent!`'s
/// branches end the branch, not the method), and the blocks that end the method.
fn preds(l: &Lowered) -> (Vec<Vec<usize>>, Vec<usize>) {
    let n = l.blocks.len();
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut seen = vec![false; n];
    let mut todo = vec![0];
    let mut ends = Vec::new();
    while let Some(b) = todo.pop() {
        if b >= n || std::mem::replace(&mut seen[b], true) {
            continue;
        }
        let next = match &l.blocks[b].term {
            Term::Goto(x) => vec![*x],
            Term::If { then, els, .. } | Term::IfExists { then, els, .. } => vec![*then, *els],
            Term::Assign { next, .. }
            | Term::Command { next, .. }
            | Term::Task { next, .. }
            | Term::Suspend { next }
            | Term::WaitUntil { next, .. }
            | Term::Concurrent { next, .. } => vec![*next],
            Term::Done => {
                ends.push(b);
                Vec::new()
            }
            Term::Fail => Vec::new(),
        };
        for x in next {
            if x < n {
                preds[x].push(b);
                todo.push(x);
            }
        }
    }
    (preds, ends)
}

/// The steps right before the blocks `at`, back through the blocks that are no step (a jump,
/// a test).
fn steps_before(l: &Lowered, preds: &[Vec<usize>], at: &[usize]) -> BTreeSet<usize> {
    let mut out = BTreeSet::new();
    let mut back = vec![false; l.blocks.len()];
    let mut todo = at.to_vec();
    while let Some(b) = todo.pop() {
        for &p in &preds[b] {
            match &l.blocks[p].term {
                Term::Goto(_) | Term::If { .. } | Term::IfExists { .. } => {
                    if !std::mem::replace(&mut back[p], true) {
                        todo.push(p);
                    }
                }
                _ => {
                    out.insert(p);
                }
            }
        }
    }
    out
}
