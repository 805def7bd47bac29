//! Declared but dead: a task no method refines, a goal method that does nothing, a task whose
//! every method refines it again on every way to its end. What is certain to be wrong is an
//! error; what may be meant (a task kept for later) is a warning at the declaration.

use super::*;
use crate::analyse::SigKind;

pub use crate::error::Warning;

/// Finds dead declarations: errors into `errors`, warnings returned.
pub fn dead(m: &Model, lowered: &[Lowered], errors: &mut Vec<syn::Error>) -> Vec<Warning> {
    let mut warnings = Vec::new();
    for (t, task) in m.tasks.iter().enumerate() {
        let what = match task.kind {
            SigKind::Task => "task",
            SigKind::Event => "event",
            SigKind::Goal | SigKind::Command => continue,
        };
        if !m.methods.iter().any(|mi| mi.target == t) {
            warnings.push(Warning {
                span: task.name.span(),
                item: "no_method_refines_this",
                note: format!("{what} `{}` has no method, so every attempt fails to address it; write a method `... for {}(...)` in `method!`, or remove the {what}", task.name, task.name),
            });
        }
    }
    for mi in &m.methods {
        let target = &m.tasks[mi.target];
        if target.kind == SigKind::Goal && mi.body.is_empty() {
            errors.push(syn::Error::new(
                mi.name.span(),
                format!("method `{}` does nothing, so it can never reach goal `{}` (a goal that already holds is not refined at all); give it steps that make the goal hold", mi.name, target.name),
            ));
        }
    }
    warnings.extend(endless_recursion(m, lowered));
    warnings
}

/// Tasks that have a way to their end only through refining themselves again: each method's
/// body can end, but every way to its end refines a task that cannot end.
fn endless_recursion(m: &Model, lowered: &[Lowered]) -> Vec<Warning> {
    let n = m.tasks.len();
    let has_method = |t: usize| m.methods.iter().any(|mi| mi.target == t);
    // A goal may hold already, and a task without methods is warned about on its own.
    let mut can_end: Vec<bool> = (0..n)
        .map(|t| m.tasks[t].kind == SigKind::Goal || !has_method(t))
        .collect();
    loop {
        let mut changed = false;
        for (mi, l) in m.methods.iter().zip(lowered) {
            if !can_end[mi.target] && reaches_done(l, &|u| can_end[u]) {
                can_end[mi.target] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let mut out = Vec::new();
    for t in (0..n).filter(|&t| !can_end[t]) {
        let ends_otherwise = m
            .methods
            .iter()
            .zip(lowered)
            .any(|(mi, l)| mi.target == t && reaches_done(l, &|_| true));
        if ends_otherwise {
            let name = &m.tasks[t].name;
            out.push(Warning {
                span: name.span(),
                item: "recursion_without_a_way_out",
                note: format!("every method of `{name}` refines `{name}` again (or a task that does) on every way to its end, so it can never be accomplished; give one method a way to end without it"),
            });
        }
    }
    out
}

/// Whether the body can reach its end passing only subtasks `ok` accepts.
fn reaches_done(l: &Lowered, ok: &dyn Fn(usize) -> bool) -> bool {
    let mut seen = vec![false; l.blocks.len()];
    let mut todo = vec![0usize];
    while let Some(b) = todo.pop() {
        if b >= l.blocks.len() || std::mem::replace(&mut seen[b], true) {
            continue;
        }
        match &l.blocks[b].term {
            Term::Done => return true,
            Term::Fail => {}
            Term::Task { task, next, .. } => {
                if ok(*task) {
                    todo.push(*next);
                }
            }
            Term::Goto(n) => todo.push(*n),
            Term::If { then, els, .. } | Term::IfExists { then, els, .. } => {
                todo.extend([*then, *els]);
            }
            Term::Assign { next, .. }
            | Term::Command { next, .. }
            | Term::Suspend { next, .. }
            | Term::WaitUntil { next, .. }
            | Term::Concurrent { next, .. } => todo.push(*next),
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn warnings_of(methods: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! { type Robot = { r1 }; }
            action! { beep(r: Robot); }
            task! { go(r: Robot); stay(r: Robot); }
            method! { #methods }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered: Vec<_> = (0..m.methods.len())
            .map(|k| lower(&m, k, &mut errors))
            .collect();
        let w = dead(&m, &lowered, &mut errors);
        assert!(errors.is_empty());
        w.into_iter().map(|w| w.item.to_string()).collect()
    }

    #[test]
    fn a_task_without_method_and_recursion_without_way_out_are_warned() {
        let w = warnings_of(quote! { m_go(r: Robot) for go(r) { beep(r); go(r) } });
        assert_eq!(w, ["no_method_refines_this", "recursion_without_a_way_out"]);
    }

    #[test]
    fn recursion_with_a_way_out_is_not() {
        let w = warnings_of(quote! {
            m_go(r: Robot) for go(r) { beep(r); stay(r) }
            m_stay(r: Robot) for stay(r) { if true { beep(r) } else { go(r) } }
        });
        assert!(w.is_empty(), "{w:?}");
    }
}
