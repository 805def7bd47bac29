//! What a stack waiting at a `wait_until` waits for, in words, for the run's report: the test
//! as written and, for each state variable it reads, what can write it (commands' effects,
//! bodies' assignments, the platform's facts). A wait that only a fact can end is then named
//! as such when a run ends with the stack still waiting (a fact the script forgot).

use super::*;
use std::collections::BTreeSet;

/// The state variables `e` reads.
fn reads(e: &TExpr, out: &mut BTreeSet<usize>) {
    let found = std::cell::RefCell::new(BTreeSet::new());
    truth::rewrite(e, &|x| {
        if let EKind::Read { var, .. } = &x.kind {
            found.borrow_mut().insert(*var);
        }
        None
    });
    out.extend(found.into_inner());
}

/// Sets each method's `wait_texts`: for each `wait_until` block, its test and its writers.
pub fn explain_waits(m: &Model, lowered: &mut [Lowered], models: &[Option<LoweredModel>]) {
    // Who writes each variable: commands by their models' effects, methods by assignments.
    let mut by: Vec<Vec<String>> = vec![Vec::new(); m.vars.len()];
    for (k, model) in models.iter().enumerate() {
        let Some(model) = model else { continue };
        let vars: BTreeSet<usize> = model.effects.iter().map(|(v, _, _)| *v).collect();
        for v in vars {
            by[v].push(format!("command `{}`", m.commands[k].name));
        }
    }
    for (mi, l) in m.methods.iter().zip(lowered.iter()) {
        let vars: BTreeSet<usize> = l
            .blocks
            .iter()
            .filter_map(|b| match &b.term {
                Term::Assign { var, .. } => Some(*var),
                _ => None,
            })
            .collect();
        for v in vars {
            by[v].push(format!("method `{}`", mi.name));
        }
    }
    for (mi, l) in m.methods.iter().zip(lowered.iter_mut()) {
        let names: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        let mut texts = Vec::new();
        let mut only_facts = Vec::new();
        for (b, block) in l.blocks.iter().enumerate() {
            let Term::WaitUntil { cond, .. } = &block.term else {
                continue;
            };
            let mut vars = BTreeSet::new();
            reads(cond, &mut vars);
            let who: Vec<String> = vars
                .iter()
                .filter(|v| m.vars[**v].rigid.is_none())
                .map(|&v| {
                    let name = &m.vars[v].name;
                    if by[v].is_empty() {
                        format!("`{name}`: only a fact from the platform writes it")
                    } else {
                        format!("`{name}`: a fact, or {}", by[v].join(", "))
                    }
                })
                .collect();
            let changing: Vec<usize> = vars
                .iter()
                .copied()
                .filter(|v| m.vars[*v].rigid.is_none())
                .collect();
            if !changing.is_empty() && changing.iter().all(|v| by[*v].is_empty()) {
                let names = changing.iter().map(|v| m.vars[*v].name.to_string());
                only_facts.push((b, names.collect()));
            }
            let test = truth::show(m, &names, &locals, cond);
            let text = if who.is_empty() {
                format!("`{test}`, which reads nothing that changes")
            } else {
                format!("`{test}` ({})", who.join("; "))
            };
            texts.push((b, text));
        }
        l.wait_texts = texts;
        l.wait_facts = only_facts;
    }
}
