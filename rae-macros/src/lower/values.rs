//! Values nothing writes: for every state variable, the values that the steps which write it
//! can give it (a constant, or any value of a written expression's range: an argument, a read).
//! A `wait_until` or a goal that needs a variable at a value none of its writers gives holds only
//! where the state began with it: once false, the wait never ends and the goal is never reached.
//! A wait for `nil` where a body takes a hold by hand (`owner(d) = r`) and nothing writes `nil`
//! back is the hold never given back.
//!
//! Writers are the effects of commands' models and the assignments of bodies (an event's
//! methods among them); a variable a command senses (`senses:`) may take any value. A variable
//! nothing in the domain writes is the platform's to report and is left alone, as are tests in a
//! `pre:` or a condition (a problem's initial state may hold what nothing writes: an object's
//! place `unknown` until it is seen).

use super::*;
use crate::analyse::Const;

/// What one step can give a variable: a constant, or any value of a range.
struct Gives {
    value: Option<Const>,
    ty: Ty,
    /// Who writes it, for the note: "command `put`", "method `m_take` (`owner(d) = r`)".
    who: String,
    /// An assignment in a body of a value not a constant: a hold taken by hand.
    by_hand: bool,
    /// Where it is written: (method, block) of the assignment, or of each step triggering
    /// the command.
    sites: Vec<(usize, usize)>,
}

/// By variable: what its writers give; `None` for a variable that may take any value.
fn writers(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
) -> Vec<Option<Vec<Gives>>> {
    let mut out: Vec<Option<Vec<Gives>>> = (0..m.vars.len()).map(|_| Some(Vec::new())).collect();
    let mut sites: Vec<Vec<(usize, usize)>> = vec![Vec::new(); m.commands.len()];
    for (k, l) in lowered.iter().enumerate() {
        for (b, block) in l.blocks.iter().enumerate() {
            if let Term::Command { cmd, .. } = block.term {
                sites[cmd].push((k, b));
            }
        }
    }
    let mut give =
        |var: usize, value: &TExpr, who: String, by_hand: bool, at: Vec<(usize, usize)>| {
            if let Some(Some(list)) = out.get_mut(var) {
                let c = match value.kind {
                    EKind::Const(c) => Some(c),
                    _ => None,
                };
                list.push(Gives {
                    value: c,
                    ty: value.ty.clone(),
                    who,
                    by_hand: by_hand && c.is_none(),
                    sites: at,
                });
            }
        };
    for (k, md) in models.iter().enumerate() {
        let Some(md) = md else { continue };
        for (var, _, value) in &md.effects {
            give(
                *var,
                value,
                format!("command `{}`", m.commands[k].name),
                false,
                sites[k].clone(),
            );
        }
    }
    for (k, (mi, l)) in m.methods.iter().zip(lowered).enumerate() {
        let params: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        for (b, block) in l.blocks.iter().enumerate() {
            if let Term::Assign {
                var, args, value, ..
            } = &block.term
            {
                let shown: Vec<String> = args
                    .iter()
                    .map(|a| truth::show(m, &params, &locals, a))
                    .collect();
                let who = format!(
                    "method `{}` (`{}({}) = {}`)",
                    mi.name,
                    m.vars[*var].name,
                    shown.join(", "),
                    truth::show(m, &params, &locals, value)
                );
                give(*var, value, who, true, vec![(k, b)]);
            }
        }
    }
    for md in models.iter().flatten() {
        for v in &md.senses {
            out[*v] = None;
        }
    }
    out
}

/// Whether range `ty` holds constant `c`.
fn holds(m: &Model, ty: &Ty, c: Const) -> bool {
    match (ty, c) {
        (Ty::Obj(set), Const::Obj(id)) => m.obj_in(id, set),
        (Ty::Int { lo, hi }, Const::Int(x)) => *lo <= x && x <= *hi,
        (Ty::Bool, Const::Bool(_)) => true,
        _ => false,
    }
}

/// The top-level conjuncts of `e` that need a state variable at a constant: (the read, the
/// constant). A boolean read alone needs `true`, negated `false`.
fn needs(e: &TExpr, out: &mut Vec<(TExpr, Const)>) {
    match &e.kind {
        EKind::And(a, b) => {
            needs(a, out);
            needs(b, out);
        }
        EKind::Cmp {
            op: CmpOp::Eq,
            a,
            b,
        } => match (&a.kind, &b.kind) {
            (EKind::Read { .. }, EKind::Const(c)) => out.push(((**a).clone(), *c)),
            (EKind::Const(c), EKind::Read { .. }) => out.push(((**b).clone(), *c)),
            _ => {}
        },
        EKind::Read { .. } => out.push((e.clone(), Const::Bool(true))),
        EKind::Not(x) if matches!(x.kind, EKind::Read { .. }) => {
            out.push(((**x).clone(), Const::Bool(false)))
        }
        _ => {}
    }
}

/// The finding for test `e` (a wait's or a goal's) read with `params` and `locals`, if it needs
/// a value nothing writes: the needed part as written, and why.
fn unwritten(
    m: &Model,
    gives: &[Option<Vec<Gives>>],
    e: &TExpr,
    params: &[String],
    locals: &[String],
) -> Option<(String, String, String)> {
    let mut found = Vec::new();
    needs(e, &mut found);
    found.into_iter().find_map(|(read, c)| {
        let EKind::Read { var, .. } = read.kind else {
            return None;
        };
        if m.vars[var].rigid.is_some() {
            return None;
        }
        let list = gives.get(var)?.as_ref()?;
        if list.is_empty() || list.iter().any(|g| match g.value {
            Some(v) => v == c,
            None => holds(m, &g.ty, c),
        }) {
            return None;
        }
        let cv = TExpr {
            kind: EKind::Const(c),
            ty: read.ty.clone(),
        };
        let (x, v) = (
            truth::show(m, params, locals, &read),
            truth::show(m, params, locals, &cv),
        );
        let mut who: Vec<&str> = list.iter().map(|g| g.who.as_str()).collect();
        who.dedup();
        let hold = list.iter().find(|g| g.by_hand).map_or(String::new(), |g| {
            format!(
                "; {} takes a hold by hand that nothing gives back: write `{} = {v}` where the holder is done with it (or `reserves:` it, which is given back by every way out)",
                g.who,
                x
            )
        });
        Some((
            format!("{x} == {v}"),
            format!(
                "nothing in the domain gives `{x}` the value `{v}` (it is written only by {}, and no command senses `{}`)",
                who.join(", "),
                m.vars[var].name
            ),
            hold,
        ))
    })
}

/// The blocks block `t` goes on to.
fn next(t: &Term) -> Vec<usize> {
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

/// The note for wait `w` of method `k` right after a step of the method set a variable the
/// wait needs at another value, where the writers that give the needed value are all this
/// method's own steps after the wait while some other writer of the variable is elsewhere (the
/// case where every writer is, `wait_for_what_only_this_method_changes` reports).
/// What step `t` sets to a constant: (target, value) as written.
fn set_by(models: &[Option<LoweredModel>], t: &Term) -> Vec<(TExpr, Const)> {
    let read = |var: usize, args: Vec<TExpr>, ty: &Ty| TExpr {
        kind: EKind::Read { var, args },
        ty: ty.clone(),
    };
    match t {
        Term::Assign {
            var, args, value, ..
        } => match value.kind {
            EKind::Const(c) => vec![(read(*var, args.clone(), &value.ty), c)],
            _ => Vec::new(),
        },
        Term::Command { cmd, args, .. } => {
            let Some(Some(md)) = models.get(*cmd) else {
                return Vec::new();
            };
            md.effects
                .iter()
                .filter_map(|(var, eargs, value)| {
                    let EKind::Const(c) = value.kind else {
                        return None;
                    };
                    let written = eargs
                        .iter()
                        .map(|a| {
                            truth::rewrite(a, &|x| match x.kind {
                                EKind::Param(j) => args.get(j).cloned(),
                                _ => None,
                            })
                        })
                        .collect();
                    Some((read(*var, written, &value.ty), c))
                })
                .collect()
        }
        _ => Vec::new(),
    }
}

/// The blocks of `l` after block `w`.
fn after(l: &Lowered, w: usize) -> Vec<bool> {
    let mut after = vec![false; l.blocks.len()];
    let mut todo = next(&l.blocks[w].term);
    while let Some(x) = todo.pop() {
        if x < after.len() && !std::mem::replace(&mut after[x], true) {
            todo.extend(next(&l.blocks[x].term));
        }
    }
    after
}

#[allow(clippy::too_many_arguments)]
fn after_own_step(
    m: &Model,
    models: &[Option<LoweredModel>],
    gives: &[Option<Vec<Gives>>],
    (k, l): (usize, &Lowered),
    w: usize,
    cond: &TExpr,
    params: &[String],
    locals: &[String],
) -> Option<String> {
    let key = |e: &TExpr| format!("{:?}", e.kind);
    // The step right before: the one predecessor, through jumps.
    let preds = |x: usize| -> Vec<usize> {
        (0..l.blocks.len())
            .filter(|&p| next(&l.blocks[p].term).contains(&x))
            .collect()
    };
    let mut at = w;
    let p = loop {
        let [p] = preds(at)[..] else { return None };
        if !matches!(l.blocks[p].term, Term::Goto(_)) || p == w {
            break p;
        }
        at = p;
    };
    let set = set_by(models, &l.blocks[p].term);
    let after = after(l, w);
    if after[w] {
        return None; // in a loop: its later steps come before it again
    }
    let mut found = Vec::new();
    needs(cond, &mut found);
    for (read, a) in found {
        let EKind::Read { var, .. } = read.kind else {
            continue;
        };
        let Some((target, b)) = set.iter().find(|(t, _)| key(t) == key(&read)) else {
            continue;
        };
        let list = gives.get(var)?.as_ref()?;
        if *b == a {
            continue;
        }
        let own =
            |g: &Gives| !g.sites.is_empty() && g.sites.iter().all(|(j, x)| *j == k && after[*x]);
        let giving: Vec<&Gives> = list
            .iter()
            .filter(|g| match g.value {
                Some(v) => v == a,
                None => holds(m, &g.ty, a),
            })
            .collect();
        // Where this method's own assignments and the commands it triggers after the wait
        // are the only writers, `wait_for_what_only_this_method_changes` reports it.
        let only_here = |g: &Gives| {
            g.sites
                .iter()
                .all(|(j, x)| *j == k && (after[*x] || g.who.starts_with("method")))
        };
        if giving.is_empty() || !giving.iter().all(|g| own(g)) || list.iter().all(only_here) {
            continue;
        }
        let x = truth::show(m, params, locals, target);
        let av = truth::show(
            m,
            params,
            locals,
            &TExpr {
                kind: EKind::Const(a),
                ty: read.ty.clone(),
            },
        );
        let bv = truth::show(
            m,
            params,
            locals,
            &TExpr {
                kind: EKind::Const(*b),
                ty: read.ty.clone(),
            },
        );
        let mut who: Vec<&str> = giving.iter().map(|g| g.who.as_str()).collect();
        who.dedup();
        return Some(format!(
            "this `wait_until` waits for ever unless another stack writes `{x} = {av}`: the step right before it set `{x}` to `{bv}`, and the only steps that give `{x}` the value `{av}` are this method's own after the wait ({}), so only another stack running this method past its wait could end it; move the wait after them, or wait for what another stack changes",
            who.join(", ")
        ));
    }
    None
}

/// The top-level conjuncts of `e` that need a state variable at the value of an expression
/// that reads no state (a parameter): (the read, that expression).
fn typed_needs(e: &TExpr, out: &mut Vec<(TExpr, TExpr)>) {
    let stateless = |x: &TExpr| {
        let mut r = Vec::new();
        super::symbolic::reads_of(x, &mut r);
        r.is_empty() && !matches!(x.kind, EKind::Const(_))
    };
    match &e.kind {
        EKind::And(a, b) => {
            typed_needs(a, out);
            typed_needs(b, out);
        }
        EKind::Cmp {
            op: CmpOp::Eq,
            a,
            b,
        } => match (&a.kind, &b.kind) {
            (EKind::Read { .. }, _) if stateless(b) => out.push(((**a).clone(), (**b).clone())),
            (_, EKind::Read { .. }) if stateless(a) => out.push(((**b).clone(), (**a).clone())),
            _ => {}
        },
        _ => {}
    }
}

/// The finding for command `c`'s `pre:`, if it needs a variable the domain writes at the value
/// of a parameter while no writer gives it a value of that parameter's range (a `grasp` whose
/// effect forgot `holding(a) = t`, so `place`'s `pre: holding(a) == t` never holds after a
/// step). A constant the `pre:` needs is left alone, as is a variable whose declared start is
/// of that range: a problem's initial state may hold it.
fn unwritten_pre(m: &Model, gives: &[Option<Vec<Gives>>], c: usize, pre: &TExpr) -> Option<String> {
    let params: Vec<String> = m.commands[c]
        .params
        .iter()
        .map(|p| p.name.to_string())
        .collect();
    let mut found = Vec::new();
    typed_needs(pre, &mut found);
    found.into_iter().find_map(|(read, want)| {
        let EKind::Read { var, .. } = read.kind else {
            return None;
        };
        // The declared start of a value of that range is the initial state's own knowledge
        // (`shelf(s) == p` of shelves that start at a place and are only ever lifted).
        if m.vars[var].rigid.is_some() || holds(m, &want.ty, m.vars[var].default) {
            return None;
        }
        let list = gives.get(var)?.as_ref()?;
        if list.is_empty()
            || list.iter().any(|g| match g.value {
                Some(v) => holds(m, &want.ty, v),
                None => m.overlap(&g.ty, &want.ty),
            })
        {
            return None;
        }
        let (x, v) = (
            truth::show(m, &params, &[], &read),
            truth::show(m, &params, &[], &want),
        );
        let mut who: Vec<&str> = list.iter().map(|g| g.who.as_str()).collect();
        who.dedup();
        Some(format!(
            "the model of `{}` needs `{x} == {v}`, but no step of the domain gives `{x}` a value `{v}` could be (it is written only by {}, and no command senses `{}`): it holds only where the state began so, and once a writer has run `{}` cannot apply; is an effect missing (`{x} = {v}` where it is taken)?",
            m.commands[c].name,
            who.join(", "),
            m.vars[var].name,
            m.commands[c].name
        ))
    })
}

/// Waits and goals that need a value nothing writes (see the module's docs).
pub fn unwritten_values(
    m: &Model,
    lowered: &[Lowered],
    goals: &[Option<TExpr>],
    models: &[Option<LoweredModel>],
) -> Vec<Warning> {
    if lowered.len() != m.methods.len() {
        return Vec::new();
    }
    let gives = writers(m, lowered, models);
    let mut out = Vec::new();
    for (k, (mi, l)) in m.methods.iter().zip(lowered).enumerate() {
        let params: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        for (b, span) in &l.waits {
            let Term::WaitUntil { cond, .. } = &l.blocks[*b].term else {
                continue;
            };
            if let Some((need, why, hold)) = unwritten(m, &gives, cond, &params, &locals) {
                out.push(Warning {
                    span: *span,
                    item: "value_that_nothing_writes",
                    note: format!("this `wait_until` needs `{need}`, but {why}: it holds only where the state began so, and once false the wait never ends{hold}"),
                });
            } else if let Some(note) =
                after_own_step(m, models, &gives, (k, l), *b, cond, &params, &locals)
            {
                out.push(Warning {
                    span: *span,
                    item: "value_that_nothing_writes",
                    note,
                });
            }
        }
    }
    for (c, md) in models.iter().enumerate() {
        let Some(pre) = md.as_ref().and_then(|md| md.pre.as_ref()) else {
            continue;
        };
        if let Some(note) = unwritten_pre(m, &gives, c, pre) {
            out.push(Warning {
                span: m.commands[c]
                    .pre
                    .as_ref()
                    .map_or(m.commands[c].name.span(), |p| p.span()),
                item: "value_that_nothing_writes",
                note,
            });
        }
    }
    for (t, goal) in m.tasks.iter().zip(goals) {
        let Some(cond) = goal else { continue };
        let params: Vec<String> = t.params.iter().map(|p| p.name.to_string()).collect();
        if let Some((need, why, _)) = unwritten(m, &gives, cond, &params, &[]) {
            out.push(Warning {
                span: t.pre.as_ref().map_or(t.name.span(), |p| p.span()),
                item: "value_that_nothing_writes",
                note: format!("goal `{}` needs `{need}`, but {why}: it holds only where the state began so, and a goal is refined only while it does not hold, so no method can reach it", t.name),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn findings(tokens: proc_macro2::TokenStream) -> Vec<String> {
        let b = crate::lower::built::build(tokens).clean();
        unwritten_values(&b.m, &b.lowered, &b.goals, &b.models)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn a_wait_right_after_the_method_set_another_value() {
        let domain = |other: proc_macro2::TokenStream| {
            quote! { mod d {
                state! {
                    type Door = { d1 };
                    type Phase = { idle, closing, open };
                    phase(d: Door) -> Phase = idle;
                }
                action! {
                    close_door(d: Door) eff { phase(d) = closing; }
                    settle(d: Door) eff { phase(d) = idle; }
                    open_it(d: Door) eff { phase(d) = open; }
                }
                task! { cycle(d: Door); rest(d: Door); }
                method! {
                    m_cycle(d: Door) for cycle(d) {
                        close_door(d);
                        wait_until(phase(d) == open);
                        open_it(d);
                    }
                    m_rest(d: Door) for rest(d) { settle(d) #other }
                }
            } }
        };
        let out = findings(domain(quote!()));
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].contains("the only steps that give `phase(d)` the value `open` are this method's own after the wait (command `open_it`)"), "{}", out[0]);
        // Another method opens the door too.
        let out = findings(domain(quote!(; open_it(d))));
        assert!(out.is_empty(), "{out:?}");
    }
}
