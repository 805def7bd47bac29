//! A detour tried first: RAE tries a task's methods in the order they are declared and takes
//! the first that applies, so a method declared before another, that applies only where the
//! other applies and does the other's steps with more steps among them, is taken whenever it
//! applies; the other, cheaper one runs only after it failed (`m_via_dock { drive(r, dock);
//! drive(r, p) }` before `m_drive { drive(r, p) }`: a retry declared before what it retries).
//!
//! A special case first is how a body says "only here, do more first": `m_charge { charge(r);
//! drive(r, p) }` under `pre: battery(r) == 0` before `m_drive`. What tells it apart is that
//! where the earlier applies, the later cannot: one of its commands' model preconditions is
//! false under the earlier's `pre:` (`drive` needs `battery(r) >= 1`). Such a pair is not
//! warned. Only straight-line bodies (commands and subtasks, nothing else) of methods whose
//! parameters the task binds are compared.

use super::*;
use std::collections::BTreeSet;

/// One step of a body: whether it is a command (else a subtask), its number, its arguments in
/// the task's parameters.
type Step = (bool, usize, Vec<TExpr>);

/// A method's steps in order, when its body is only steps.
fn steps(l: &Lowered, to: &[usize]) -> Option<Vec<Step>> {
    let mut out = Vec::new();
    let mut b = 0;
    loop {
        let block = l.blocks.get(b)?;
        if !block.ops.is_empty() {
            return None;
        }
        let args =
            |a: &[TExpr]| -> Vec<TExpr> { a.iter().map(|x| truth::rename_params(x, to)).collect() };
        let next = match &block.term {
            Term::Goto(n) => *n,
            Term::Command { cmd, args: a, next } => {
                out.push((true, *cmd, args(a)));
                *next
            }
            Term::Task {
                task,
                args: a,
                next,
            } => {
                out.push((false, *task, args(a)));
                *next
            }
            Term::Done => return Some(out),
            _ => return None,
        };
        if next <= b {
            return None;
        }
        b = next;
    }
}

fn step_key(s: &Step) -> String {
    format!(
        "{} {} {:?}",
        s.0,
        s.1,
        s.2.iter().map(|a| &a.kind).collect::<Vec<_>>()
    )
}

/// The positions in `long` at which `short` is matched as a subsequence, if it is one.
fn subsequence(short: &[String], long: &[String]) -> Option<Vec<usize>> {
    let mut at = Vec::new();
    let mut i = 0;
    for s in short {
        while long.get(i)? != s {
            i += 1;
        }
        at.push(i);
        i += 1;
    }
    Some(at)
}

/// Whether the later method's steps can apply where the earlier's `pre:` holds, as far as its
/// commands' models tell before anything it does could change what they read.
fn later_can_apply(
    m: &Model,
    models: &[Option<LoweredModel>],
    pre: &TExpr,
    later: &[Step],
) -> bool {
    let mut written = BTreeSet::new();
    for (is_cmd, k, args) in later {
        if !is_cmd {
            // A subtask may change anything: what follows is not judged.
            return true;
        }
        let Some(model) = &models[*k] else {
            return true;
        };
        if let Some(need) = &model.pre {
            let need = truth::rewrite(need, &|x| match x.kind {
                EKind::Param(i) => args.get(i).cloned(),
                _ => None,
            });
            let mut conj = Vec::new();
            conjuncts(&need, &mut conj);
            for c in conj {
                let read = std::cell::RefCell::new(BTreeSet::new());
                truth::rewrite(c, &|x| {
                    if let EKind::Read { var, .. } = &x.kind {
                        read.borrow_mut().insert(*var);
                    }
                    None
                });
                if !read.borrow().is_disjoint(&written) {
                    continue;
                }
                let both = TExpr {
                    kind: EKind::And(Box::new(pre.clone()), Box::new(c.clone())),
                    ty: Ty::Bool,
                };
                if truth::value_of(m, &both) == Some(false) {
                    return false;
                }
            }
        }
        written.extend(model.effects.iter().map(|(v, _, _)| *v));
    }
    true
}

fn conjuncts<'e>(e: &'e TExpr, out: &mut Vec<&'e TExpr>) {
    match &e.kind {
        EKind::And(a, b) => {
            conjuncts(a, out);
            conjuncts(b, out);
        }
        _ => out.push(e),
    }
}

/// Warnings at each method that is a detour declared before the method it extends.
pub fn detours(m: &Model, lowered: &[Lowered], models: &[Option<LoweredModel>]) -> Vec<Warning> {
    let truth_const = TExpr {
        kind: EKind::Const(crate::analyse::Const::Bool(true)),
        ty: Ty::Bool,
    };
    // Each method in the task's parameters: its `pre:` and its steps.
    let shaped: Vec<Option<(TExpr, Vec<Step>)>> = m
        .methods
        .iter()
        .zip(lowered)
        .map(|(mi, l)| {
            if !mi.free.is_empty() {
                return None;
            }
            let mut to = vec![0; mi.params.len()];
            for (j, &p) in mi.bound.iter().enumerate().rev() {
                to[p] = j;
            }
            let pre = l
                .pre
                .as_ref()
                .map_or(truth_const.clone(), |p| truth::rename_params(p, &to));
            Some((pre, steps(l, &to)?))
        })
        .collect();
    let mut out = Vec::new();
    for (a, mi) in m.methods.iter().enumerate() {
        let Some((pre_a, steps_a)) = &shaped[a] else {
            continue;
        };
        let keys_a: Vec<String> = steps_a.iter().map(step_key).collect();
        let later = (a + 1..m.methods.len()).find_map(|b| {
            let mb = &m.methods[b];
            let (pre_b, steps_b) = shaped[b].as_ref()?;
            if mb.target != mi.target || steps_b.is_empty() || steps_b.len() >= steps_a.len() {
                return None;
            }
            let keys_b: Vec<String> = steps_b.iter().map(step_key).collect();
            let at = subsequence(&keys_b, &keys_a)?;
            (truth::implies(m, pre_a, pre_b) && later_can_apply(m, models, pre_a, steps_b))
                .then_some((b, at))
        });
        let Some((b, at)) = later else { continue };
        let names: Vec<String> = mi
            .bound
            .iter()
            .map(|&p| mi.params[p].name.to_string())
            .collect();
        let extra: Vec<String> = steps_a
            .iter()
            .enumerate()
            .filter(|(i, _)| !at.contains(i))
            .map(|(_, (is_cmd, k, args))| {
                let name = if *is_cmd {
                    &m.commands[*k].name
                } else {
                    &m.tasks[*k].name
                };
                let args: Vec<String> = args
                    .iter()
                    .map(|x| truth::show(m, &names, &[], x))
                    .collect();
                format!("`{name}({})`", args.join(", "))
            })
            .collect();
        let mb = &m.methods[b];
        out.push(Warning {
            span: mi.name.span(),
            item: "detour_tried_first",
            note: format!(
                "method `{}` is tried before `{}` ({}) and applies only where `{}` applies, doing its steps and more ({}): RAE takes the first method that applies, so it takes this one whenever it can and `{}` only after this one failed; if this is the retry, declare it after `{}`",
                mi.name,
                mb.name,
                crate::suggest::first_at(mb.name.span()).replace("the first is", "declared"),
                mb.name,
                extra.join(", "),
                mb.name,
                mb.name,
            ),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn detoured(methods: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1, r2 };
                type Place = { dock, a, b };
                at(r: Robot) -> Place = dock;
                charge(r: Robot) -> u8 in 0..=3 = 3;
            }
            action! {
                drive(r: Robot, p: Place) pre: at(r) != p && charge(r) >= 1 eff { at(r) = p; }
                fill(r: Robot) eff { charge(r) = 3; }
            }
            task! { goto(r: Robot, p: Place); }
            method! { #methods }
        } };
        let b = crate::lower::built::build(tokens).clean();
        detours(&b.m, &b.lowered, &b.models)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn a_retry_declared_first_is_a_detour() {
        let out = detoured(quote! {
            m_via(r: Robot, p: Place) for goto(r, p) pre: at(r) != p && p != dock {
                drive(r, dock); drive(r, p)
            }
            m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
        });
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].starts_with("method `m_via` is tried before `m_drive`")
                && out[0].contains("`drive(r, dock)`"),
            "{}",
            out[0]
        );
    }

    #[test]
    fn near_misses_are_not_detours() {
        // The retry declared after; a special case where the later cannot apply (no charge);
        // an earlier method that applies where the later does not.
        let out = detoured(quote! {
            m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
            m_via(r: Robot, p: Place) for goto(r, p) pre: at(r) != p && p != dock {
                drive(r, dock); drive(r, p)
            }
        });
        assert!(out.is_empty(), "{out:?}");
        let out = detoured(quote! {
            m_fill(r: Robot, p: Place) for goto(r, p) pre: at(r) != p && charge(r) == 0 {
                fill(r); drive(r, p)
            }
            m_other(r: Robot, p: Place) for goto(r, p) { fill(r); drive(r, dock); drive(r, p) }
            m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p { drive(r, p) }
        });
        assert!(out.is_empty(), "{out:?}");
    }
}
