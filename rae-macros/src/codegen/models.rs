//! Descriptive models of commands, for the planners.

use super::*;
use crate::lower::{LoweredModel, TExpr};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

impl Gen<'_> {
    /// The bodies of `__rae_cost` and `__rae_failure`: each command's declared cost (its
    /// expression evaluated in the state, between 1 and 65535; 1 without one) and the chance,
    /// in 65536ths, that its weighted model fails.
    fn odds(&self, exprs: &[Option<TExpr>]) -> (TokenStream, TokenStream) {
        let mut costs = Vec::new();
        let mut failures = Vec::new();
        for (sig, e) in self.m.commands.iter().zip(exprs) {
            let variant = camel(&sig.name);
            let (c, f) = (sig.cost, sig.failure);
            match e {
                Some(e) => {
                    let names: Vec<Ident> = sig.params.iter().map(|p| p.name.clone()).collect();
                    let ctx = Ctx {
                        mode: Mode::Cost,
                        params: &names,
                        locals: &[],
                        in_self: false,
                        loops: false,
                    };
                    let v = self.expr(e, ctx);
                    // Without a state to read the rigid functions in, the least cost.
                    costs.push(quote!(Command::#variant { #(#names),* } => {
                        let ::core::option::Option::Some(__rae_s) = __rae_s else { return 1 };
                        let __rae_c: i32 = #v;
                        __rae_c.clamp(1, 65535) as u16
                    }));
                }
                None => costs.push(quote!(Command::#variant { .. } => #c)),
            }
            failures.push(quote!(Command::#variant { .. } => #f));
        }
        if costs.is_empty() {
            return (quote!(match *command {}), quote!(match *command {}));
        }
        (
            quote!(match *command { #(#costs,)* }),
            quote!(match *command { #(#failures,)* }),
        )
    }

    /// Each command's arm of `__rae_model`, of `__rae_model_apply` and of `__rae_model_swap`.
    fn model_arms(&self, models: &[Option<LoweredModel>]) -> [Vec<TokenStream>; 3] {
        let mut arms = Vec::new();
        let mut apply_arms = Vec::new();
        let mut swap_arms = Vec::new();
        for (c, (sig, model)) in self.m.commands.iter().zip(models).enumerate() {
            let _ = c;
            let variant = camel(&sig.name);
            let names: Vec<Ident> = sig.params.iter().map(|p| p.name.clone()).collect();
            // A model of `senses:` alone says nothing a planner could simulate.
            let model = model
                .as_ref()
                .filter(|md| md.pre.is_some() || sig.eff.is_some());
            let Some(model) = model else {
                arms.push(quote!(Command::#variant { .. } => ::core::result::Result::Err(__rae_core::ModelError::NoModel)));
                apply_arms.push(quote!(Command::#variant { .. } => ::core::result::Result::Err(__rae_core::ModelError::NoModel)));
                swap_arms.push(quote!(Command::#variant { .. } => ::core::result::Result::Err(__rae_core::ModelError::NoModel)));
                continue;
            };
            let pre_ctx = Ctx {
                mode: Mode::ModelPre,
                params: &names,
                locals: &[],
                in_self: false,
                loops: false,
            };
            let eff_ctx = Ctx {
                mode: Mode::ModelEff,
                ..pre_ctx
            };
            let pre = match &model.pre {
                Some(e) => {
                    let t = self.expr(e, pre_ctx);
                    quote!(if !#t { return ::core::result::Result::Err(__rae_core::ModelError::Precondition); })
                }
                None => quote!(),
            };
            let mut lets = Vec::new();
            let mut emits = Vec::new();
            let mut puts = Vec::new();
            let mut es = Vec::new();
            let mut parts = Vec::new();
            let mut sets = Vec::new();
            for (k, (var, args, value)) in model.effects.iter().enumerate() {
                let v = &self.m.vars[*var];
                let fv = camel(&v.name);
                let pn: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
                let av: Vec<TokenStream> = args.iter().map(|a| self.expr(a, eff_ctx)).collect();
                let val = self.expr(value, eff_ctx);
                let e = format_ident!("__rae_e{}", k);
                lets.push(quote!(let #e = Fact::#fv { #(#pn: #av,)* value: #val };));
                emits.push(quote!(__rae_emit(#e);));
                puts.push(quote!(__rae_put(__rae_m, &#e).map_err(__rae_core::ModelError::Range)?;));
                let (part, set) = self.swap_effect(&e, *var, &av, &val);
                parts.push(part);
                sets.push(set);
                es.push(e);
            }
            arms.push(quote!(Command::#variant { #(#names),* } => { #pre #(#lets)* #(#emits)* ::core::result::Result::Ok(()) }));
            // Every effect is evaluated in the state before the command, then applied.
            apply_arms.push(quote!(Command::#variant { #(#names),* } => {
                let (#(#es,)*) = {
                    let __rae_s: &State = &*__rae_m;
                    #pre
                    #(#lets)*
                    (#(#es,)*)
                };
                #(#puts)*
                ::core::result::Result::Ok(())
            }));
            swap_arms.push(quote!(Command::#variant { #(#names),* } => {
                let (#(#es,)*) = {
                    let __rae_s: &State = &*__rae_m;
                    #pre
                    #(#parts)*
                    (#(#es,)*)
                };
                #(#sets)*
                ::core::result::Result::Ok(())
            }));
        }
        [arms, apply_arms, swap_arms]
    }

    /// `__rae_model_swap`'s effect `e` on variable `var`: its arguments and value computed
    /// in the state before the command, then set through the variable's own setter and the
    /// fact with the old value recorded.
    fn swap_effect(
        &self,
        e: &Ident,
        var: usize,
        args: &[TokenStream],
        value: &TokenStream,
    ) -> (TokenStream, TokenStream) {
        let v = &self.m.vars[var];
        let fv = camel(&v.name);
        let pn: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let an: Vec<Ident> = (0..pn.len())
            .map(|j| format_ident!("__rae_a{}", j))
            .collect();
        let set = format_ident!("__rae_set_{}", v.name);
        let part = quote!(let #e = (#(#args,)* #value););
        let put = quote! {{
            let (#(#an,)* __rae_v) = #e;
            let __rae_old = #set(__rae_m, #(#an,)* __rae_v).map_err(__rae_core::ModelError::Range)?;
            __rae_record(Fact::#fv { #(#pn: #an,)* value: __rae_old });
        }};
        (part, put)
    }

    /// `__rae_model(command, s, emit)`: the descriptive models of the commands, and
    /// `__rae_model_apply`, the same applied to the state in place.
    pub(super) fn models(
        &self,
        models: &[Option<LoweredModel>],
        costs: &[Option<TExpr>],
    ) -> Vec<syn::Item> {
        let [body, apply_body, swap_body] = self.model_arms(models).map(|arms| {
            if arms.is_empty() {
                quote!(match *command {})
            } else {
                quote!(match *command { #(#arms,)* })
            }
        });
        let (costs, failures) = self.odds(costs);
        items(quote! {
            #[allow(unused_variables, unreachable_code, clippy::all)]
            fn __rae_cost(command: &Command, __rae_s: ::core::option::Option<&State>) -> u16 { #costs }
            #[allow(unreachable_code, clippy::all)]
            fn __rae_failure(command: &Command) -> u16 { #failures }
            #[allow(unused_variables, unreachable_code, clippy::all)]
            fn __rae_model(command: &Command, __rae_s: &State, __rae_emit: &mut dyn FnMut(Fact)) -> ::core::result::Result<(), __rae_core::ModelError> {
                #body
            }
            /// `__rae_model` with its effects applied to the state through `put`.
            #[allow(unused_variables, unused_mut, unreachable_code, clippy::all)]
            #[inline]
            fn __rae_model_apply<F>(command: &Command, __rae_m: &mut State, mut __rae_put: F) -> ::core::result::Result<(), __rae_core::ModelError>
            where
                F: FnMut(&mut State, &Fact) -> ::core::result::Result<(), __rae_core::RangeError>,
            {
                #apply_body
            }
            /// `__rae_model` applied in place, each effect through its variable's setter and
            /// the fact that undoes it handed to `record`.
            #[allow(unused_variables, unused_mut, unreachable_code, clippy::all)]
            #[inline]
            fn __rae_model_swap<R>(command: &Command, __rae_m: &mut State, mut __rae_record: R) -> ::core::result::Result<(), __rae_core::ModelError>
            where
                R: FnMut(Fact),
            {
                #swap_body
            }
        })
    }
}
