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
}

/// By variable: what its writers give; `None` for a variable that may take any value.
fn writers(
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
) -> Vec<Option<Vec<Gives>>> {
    let mut out: Vec<Option<Vec<Gives>>> = (0..m.vars.len()).map(|_| Some(Vec::new())).collect();
    let mut give = |var: usize, value: &TExpr, who: String, by_hand: bool| {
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
            );
        }
    }
    for (mi, l) in m.methods.iter().zip(lowered) {
        let params: Vec<String> = mi.params.iter().map(|p| p.name.to_string()).collect();
        let locals: Vec<String> = l.locals.iter().map(|x| x.name.to_string()).collect();
        for b in &l.blocks {
            if let Term::Assign {
                var, args, value, ..
            } = &b.term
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
                give(*var, value, who, true);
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
    for (mi, l) in m.methods.iter().zip(lowered) {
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
            }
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
