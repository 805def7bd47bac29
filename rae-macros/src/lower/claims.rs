//! Claims written by hand: a method that chooses an object by a free parameter in its `pre:`
//! (`!busy(r)`) and marks it taken in its body (`busy(r) = true`). Choosing and marking are two
//! steps, and another stack or a sibling `concurrent!` branch that chooses between them takes
//! the same object: what `reserves:` makes one step.

use super::*;
use crate::analyse::Reserve;

/// The top-level conjuncts of `e`.
fn conjuncts<'e>(e: &'e TExpr, out: &mut Vec<&'e TExpr>) {
    match &e.kind {
        EKind::And(a, b) => {
            conjuncts(a, out);
            conjuncts(b, out);
        }
        _ => out.push(e),
    }
}

/// The key of a read of `var` with `args`, as the lowered form spells it.
fn cell(var: usize, args: &[TExpr]) -> String {
    let args: Vec<String> = args.iter().map(|a| format!("{:?}", a.kind)).collect();
    format!("{var} {}", args.join(" "))
}

/// The cells of non-rigid state variables a test reads with a free parameter among their
/// arguments, each with the parameter.
fn chosen(m: &Model, e: &TExpr, free: &[usize], out: &mut Vec<(String, usize)>) {
    match &e.kind {
        EKind::Read { var, args } if m.vars[*var].rigid.is_none() => {
            if let Some(f) = args.iter().find_map(|a| match a.kind {
                EKind::Param(k) if free.contains(&k) => Some(k),
                _ => None,
            }) {
                out.push((cell(*var, args), f));
            }
        }
        EKind::And(a, b) | EKind::Cmp { a, b, .. } => {
            chosen(m, a, free, out);
            chosen(m, b, free, out);
        }
        EKind::Not(a) => chosen(m, a, free, out),
        _ => {}
    }
}

/// Warnings at the assignments that claim, a step after the choice, what a method's `pre:`
/// chose by a free parameter it does not reserve: the body's first step assigns the cell a
/// conjunct of `pre:` chose the parameter by, a value that makes the conjunct false.
pub fn hand_claims(m: &Model, lowered: &[Lowered]) -> Vec<Warning> {
    let mut out = Vec::new();
    for (mi, l) in m.methods.iter().zip(lowered) {
        let Some(pre) = &l.pre else { continue };
        let free: Vec<usize> = mi
            .free
            .iter()
            .copied()
            .filter(|f| !mi.reserves.contains(&Reserve::Param(*f)))
            .collect();
        if free.is_empty() {
            continue;
        }
        // The body's first step, past jumps and locals.
        let mut b = 0;
        while let Some(Block {
            term: Term::Goto(next),
            ..
        }) = l.blocks.get(b)
        {
            if *next <= b {
                break;
            }
            b = *next;
        }
        let Some(Block {
            term: Term::Assign {
                var, args, value, ..
            },
            ..
        }) = l.blocks.get(b)
        else {
            continue;
        };
        let mut conj = Vec::new();
        conjuncts(pre, &mut conj);
        let target = cell(*var, args);
        // A conjunct that chose a free parameter by this cell, and that the step makes false.
        let claim = conj.iter().find_map(|c| {
            let mut cells = Vec::new();
            chosen(m, c, &free, &mut cells);
            let (_, f) = cells.iter().find(|(k, _)| *k == target)?;
            let after = super::truth::rewrite(c, &|x| match &x.kind {
                EKind::Read { var: v, args: a } if cell(*v, a) == target => Some(value.clone()),
                _ => None,
            });
            (super::truth::value_of(m, &after) == Some(false)).then_some((b, *var, *f))
        });
        let Some((b, var, f)) = claim else { continue };
        let Some(span) = l.steps.get(&b).copied() else {
            continue;
        };
        let p = &mi.params[f].name;
        out.push(Warning {
            span,
            item: "claim_written_by_hand",
            note: format!(
                "method `{}` chooses `{p}` in its `pre:` by `{}` and marks it here, a step later: another stack, or a sibling `concurrent!` branch, that chooses in between takes the same `{p}`; write `reserves: {p}` (before `pre:`) to make choosing and holding one step",
                mi.name, m.vars[var].name
            ),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn claims(methods: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! { type Robot = { r1, r2 }; busy(r: Robot) -> bool = false; n(r: Robot) -> u8 in 0..=9 = 0; }
            action! { work(r: Robot); }
            task! { job(); with(r: Robot); }
            method! { #methods }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered: Vec<_> = (0..m.methods.len())
            .map(|k| lower(&m, k, &mut errors))
            .collect();
        assert!(errors.is_empty(), "{errors:?}");
        hand_claims(&m, &lowered)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn a_choice_marked_by_the_first_step_is_a_claim() {
        let out = claims(quote!(m(r: Robot) for job() pre: !busy(r) { busy(r) = true; work(r) }));
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(
            out[0].starts_with("method `m` chooses `r` in its `pre:` by `busy`"),
            "{}",
            out[0]
        );
        // Near misses: reserved, marked later, still chosen after the step, bound by the task.
        let out = claims(quote! {
            m1(r: Robot) for job() reserves: r pre: !busy(r) { busy(r) = true; work(r) }
            m2(r: Robot) for job() pre: !busy(r) { work(r); busy(r) = true }
            m3(r: Robot) for job() pre: n(r) < 5 { n(r) = 1; work(r) }
            m4(r: Robot) for with(r) pre: !busy(r) { busy(r) = true; work(r) }
        });
        assert!(out.is_empty(), "{out:?}");
    }
}
