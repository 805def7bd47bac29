//! A command's model whose effect sets a cell to the value its own `pre:` requires the cell to
//! have already: wherever the command applies, that effect changes nothing. The usual cause is
//! a `pre:` copied from another command (`place`'s `pre: holding(a) == nil` copied from
//! `grasp`, with `eff { holding(a) = nil; }`), or a requirement written as the goal of the
//! command (`charge`'s `pre: battery(r) == 100` with `eff { battery(r) = 100; }`): the command
//! then applies only where it is not needed, and a planner finds no plan that needs it.

use super::dead::Warning;
use super::{truth, EKind, LoweredModel, TExpr};
use crate::analyse::{Const, Model, Ty};
use syn::spanned::Spanned;

/// The findings, one per command, at its `pre:`.
pub fn void_effects(m: &Model, models: &[Option<LoweredModel>]) -> Vec<Warning> {
    let key = |e: &TExpr| format!("{:?}", e.kind);
    let mut out = Vec::new();
    for (c, model) in m.commands.iter().zip(models) {
        let (Some(model), Some(written)) = (model, c.pre.as_ref()) else {
            continue;
        };
        let Some(pre) = &model.pre else { continue };
        let mut required = Vec::new();
        conjuncts(pre, &mut required);
        let params: Vec<String> = c.params.iter().map(|p| p.name.to_string()).collect();
        let show = |e: &TExpr| truth::show(m, &params, &[], e);
        let void: Vec<String> = model
            .effects
            .iter()
            .filter_map(|(var, args, value)| {
                let target = TExpr {
                    kind: EKind::Read {
                        var: *var,
                        args: args.clone(),
                    },
                    ty: value.ty.clone(),
                };
                required
                    .iter()
                    .any(|(x, v)| key(x) == key(&target) && key(v) == key(value))
                    .then(|| format!("`{} = {}`", show(&target), show(value)))
            })
            .collect();
        if void.is_empty() {
            continue;
        }
        out.push(Warning {
            span: written.span(),
            item: "effect_that_its_pre_makes_void",
            note: format!(
                "the model of `{}` requires in its `pre:` the value its effect {} gives, so wherever the command applies that effect changes nothing, and the command applies only where it is not needed (a planner finds no plan that needs it); was the `pre:` copied from another command, or does it state what the command achieves?",
                c.name,
                void.join(", ")
            ),
        });
    }
    out
}

/// The conjuncts of `e` that fix a cell: `x == v` (either way round), `x` (true), `!x` (false).
fn conjuncts(e: &TExpr, out: &mut Vec<(TExpr, TExpr)>) {
    let truth = |b: bool| TExpr {
        kind: EKind::Const(Const::Bool(b)),
        ty: Ty::Bool,
    };
    match &e.kind {
        EKind::And(a, b) => {
            conjuncts(a, out);
            conjuncts(b, out);
        }
        EKind::Cmp {
            op: super::CmpOp::Eq,
            a,
            b,
        } => {
            for (x, v) in [(a, b), (b, a)] {
                if matches!(x.kind, EKind::Read { .. })
                    && matches!(v.kind, EKind::Const(_) | EKind::Param(_))
                {
                    out.push(((**x).clone(), (**v).clone()));
                }
            }
        }
        EKind::Read { .. } => out.push((e.clone(), truth(true))),
        EKind::Not(x) if matches!(x.kind, EKind::Read { .. }) => {
            out.push(((**x).clone(), truth(false)));
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use quote::quote;

    /// The findings for the commands `models` in a small domain.
    fn findings(models: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Place = { home, dock };
                at(r: Robot) -> Place = home;
                open() -> bool = false;
                battery(r: Robot) -> u8 in 0..=100 = 100;
            }
            action! { #models }
        } };
        let b = crate::lower::built::build(tokens).clean();
        super::void_effects(&b.m, &b.models)
            .into_iter()
            .map(|w| w.note)
            .collect()
    }

    #[test]
    fn an_effect_its_pre_requires_already_is_reported() {
        for model in [
            quote!(charge(r: Robot) pre: battery(r) == 100 eff { battery(r) = 100; }),
            quote!(go(r: Robot, p: Place) pre: p == at(r) eff { at(r) = p; }),
            quote!(shut() pre: !open() eff { open() = false; }),
            quote!(push(r: Robot) pre: open() && at(r) == dock eff { open() = true; at(r) = home; }),
        ] {
            let out = findings(model.clone());
            assert_eq!(out.len(), 1, "{model}: {out:?}");
            assert!(
                out[0].contains("that effect changes nothing"),
                "{model}: {}",
                out[0]
            );
        }
        // Near misses: the other value, another cell, `!=`.
        for model in [
            quote!(charge(r: Robot) pre: battery(r) < 100 eff { battery(r) = 100; }),
            quote!(go(r: Robot, p: Place) pre: at(r) != p eff { at(r) = p; }),
            quote!(shut() pre: open() eff { open() = false; }),
            quote!(push(r: Robot) pre: at(r) == dock eff { open() = true; }),
        ] {
            let out = findings(model.clone());
            assert!(out.is_empty(), "{model}: {out:?}");
        }
    }
}
