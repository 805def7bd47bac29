//! What the platform's facts may change: a command's `senses: x, y` names the state variables
//! whose facts the platform sends when the command ends (a look, a scan, a page answered). The
//! analyses that follow the models take a command's model as all it changes: its effects, and
//! every cell of each variable it senses; a command with no model at all may change anything.

use super::*;

/// The state variables command `index`'s `senses:` names, checked: each a state variable that
/// can change (not a rigid relation), each named once.
pub(super) fn sensed(m: &Model, index: usize, errors: &mut Vec<syn::Error>) -> Vec<usize> {
    let cmd = &m.commands[index];
    let Some((_, names)) = &cmd.senses else {
        return Vec::new();
    };
    let mut out: Vec<usize> = Vec::new();
    let mut seen: Vec<&syn::Ident> = Vec::new();
    for name in names {
        if let Some(first) = seen.iter().find(|n| **n == name) {
            let msg = format!(
                "`{name}` is named twice in the `senses:` of `{}`; {}",
                cmd.name,
                crate::suggest::first_at(first.span())
            );
            errors.push(syn::Error::new(name.span(), msg));
            continue;
        }
        seen.push(name);
        let fixed = m.rigids.iter().any(|r| r.name == *name);
        match m.vars.iter().position(|v| v.name == *name) {
            _ if fixed => {
                let msg = format!("`{name}` is rigid: no fact changes it, so `{}` cannot sense it; `senses:` names the state variables whose facts the platform reports when the command ends", cmd.name);
                errors.push(syn::Error::new(name.span(), msg));
            }
            Some(v) if m.vars[v].rigid.is_some() => {
                let msg = format!("`{name}` is rigid: no fact changes it, so `{}` cannot sense it; `senses:` names the state variables whose facts the platform reports when the command ends", cmd.name);
                errors.push(syn::Error::new(name.span(), msg));
            }
            Some(v) => out.push(v),
            None => {
                let fluents = m
                    .vars
                    .iter()
                    .filter(|v| v.rigid.is_none())
                    .map(|v| v.name.to_string())
                    .collect::<Vec<_>>();
                let hint =
                    crate::suggest::hint(&name.to_string(), fluents.iter().map(|s| s.as_str()));
                let msg = format!(
                    "`senses:` of `{}` names `{name}`, which is not a state variable{hint}",
                    cmd.name
                );
                errors.push(syn::Error::new(name.span(), msg));
            }
        }
    }
    out
}

/// Whether command `cmd`'s model says it changes nothing the platform reports: it has a model
/// (a `pre:`) but neither effects nor `senses:`, so the analyses take its `pre:` as a test only.
pub(super) fn quiet(m: &Model, models: &[Option<LoweredModel>], cmd: usize) -> bool {
    let c = &m.commands[cmd];
    matches!(models.get(cmd), Some(Some(_))) && c.eff.is_none() && c.senses.is_none()
}

/// Whether nothing in the domain but the platform's facts can change `var`: no command's model
/// writes or senses it and no method assigns it.
fn platform_only(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
    var: usize,
) -> bool {
    let modelled = models
        .iter()
        .flatten()
        .any(|md| md.effects.iter().any(|e| e.0 == var) || md.senses.contains(&var));
    let assigned = lowered
        .iter()
        .flat_map(|l| &l.blocks)
        .any(|b| matches!(b.term, Term::Assign { var: v, .. } if v == var));
    m.vars[var].rigid.is_none() && !modelled && !assigned
}

/// What a finding adds where the value of `var` it rests on, which only the platform's facts
/// can change, was kept through commands whose model says they change nothing (`quiet`): the
/// clause that would say the platform reports it.
pub(super) fn advice(
    (m, lowered, models): (&Model, &[Lowered], &[Option<LoweredModel>]),
    var: usize,
    cmds: &[usize],
) -> String {
    if !platform_only(m, lowered, models, var) {
        return String::new();
    }
    let mut names: Vec<String> = Vec::new();
    for c in cmds {
        let n = format!("`{}`", m.commands[*c].name);
        if !names.contains(&n) {
            names.push(n);
        }
    }
    if names.is_empty() {
        return String::new();
    }
    let v = &m.vars[var].name;
    let which = if names.len() == 1 {
        "its model"
    } else {
        "its model (each)"
    };
    format!(
        " (no model writes `{v}`, and the models say {} changes nothing: if the platform reports `{v}` after {}, add `senses: {v}` to {which})",
        names.join(", "),
        names.join(" or "),
    )
}

/// By task: the commands whose model changes nothing (`quiet`) that its methods trigger,
/// through every task they refine (a fixed point over the call graph, recursion included).
pub(super) fn quiet_reached(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
) -> Vec<std::collections::BTreeSet<usize>> {
    let mut out = vec![std::collections::BTreeSet::new(); m.tasks.len()];
    loop {
        let mut changed = false;
        for (mi, l) in m.methods.iter().zip(lowered) {
            let mut mine = out[mi.target].clone();
            for b in &l.blocks {
                match &b.term {
                    Term::Command { cmd, .. } if quiet(m, models, *cmd) => {
                        mine.insert(*cmd);
                    }
                    Term::Task { task, .. } => mine.extend(out[*task].iter().copied()),
                    _ => {}
                }
            }
            if mine != out[mi.target] {
                out[mi.target] = mine;
                changed = true;
            }
        }
        if !changed {
            return out;
        }
    }
}
