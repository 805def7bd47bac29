//! Recursive derived functions: each one a loop, called where the function is called (the
//! others are inlined where they are lowered and generate nothing).

use super::*;
use crate::lower::{EKind, TExpr};

impl Gen<'_> {
    /// `__rae_fn_<name>(state, args) -> Option<value>` for each recursive derived function:
    /// its body evaluated in a loop whose tail calls set the parameters and go round again,
    /// at most [`crate::lower::rounds`] times. `None` where the body cannot be evaluated (a
    /// read outside its range, an overflow) or the rounds run out (the calls cycle).
    pub(super) fn function_items(&self) -> Vec<TokenStream> {
        let mut out = Vec::new();
        for (k, f) in self.m.functions.iter().enumerate() {
            let (true, Some(body)) = (f.recursive, &f.lowered) else {
                continue;
            };
            let name = loop_name(&f.name);
            let names: Vec<Ident> = f.params.iter().map(|p| p.name.clone()).collect();
            let stores: Vec<TokenStream> =
                f.params.iter().map(|p| self.storage(&p.storage)).collect();
            let value = self.value_type(&f.ty);
            let ctx = Ctx {
                mode: Mode::Function,
                params: &names,
                locals: &[],
                in_self: false,
                loops: false,
            };
            let round = self.tail(k, body, ctx);
            let rounds = crate::lower::rounds(self.m, k) as u32;
            let what = format!(
                " Derived function `{}` as a loop of at most {rounds} rounds: a call that repeats its arguments would never end.",
                f.name
            );
            out.push(quote! {
                #[doc = #what]
                #[allow(unused_mut, unused_parens, non_snake_case, clippy::all)]
                fn #name(__rae_s: &State, #(mut #names: #stores),*) -> ::core::option::Option<#value> {
                    let mut __rae_rounds: u32 = #rounds;
                    loop {
                        if __rae_rounds == 0 {
                            return ::core::option::Option::None;
                        }
                        __rae_rounds -= 1;
                        #round
                    }
                }
            });
        }
        out
    }

    /// One round of the loop of function `k` evaluating `e` in tail position: returns the
    /// value, or sets the parameters and goes round again.
    fn tail(&self, k: usize, e: &TExpr, ctx: Ctx) -> TokenStream {
        match &e.kind {
            EKind::And(a, b) => {
                let (a, b) = (self.expr(a, ctx), self.tail(k, b, ctx));
                quote! { if !#a { return ::core::option::Option::Some(false); } #b }
            }
            EKind::Or(a, b) => {
                let (a, b) = (self.expr(a, ctx), self.tail(k, b, ctx));
                quote! { if #a { return ::core::option::Option::Some(true); } #b }
            }
            EKind::Call {
                f,
                args,
                again: true,
            } if *f == k => {
                let params = &self.m.functions[k].params;
                let next: Vec<Ident> = (0..args.len())
                    .map(|j| format_ident!("__rae_n{}", j))
                    .collect();
                let values: Vec<TokenStream> = args
                    .iter()
                    .zip(params)
                    .map(|(a, p)| self.stored(a, &p.storage, ctx))
                    .collect();
                // Every argument is computed before any parameter changes.
                let names = ctx.params;
                quote! {
                    #(let #next = #values;)*
                    #(#names = #next;)*
                    continue;
                }
            }
            _ => {
                let v = self.expr(e, ctx);
                quote! { return ::core::option::Option::Some(#v); }
            }
        }
    }

    /// A call of recursive function `f`'s loop with `args`; where it has no value, the call
    /// fails the way a read outside its range does.
    pub(super) fn call_loop(&self, f: usize, args: &[TExpr], ctx: Ctx) -> TokenStream {
        let func = &self.m.functions[f];
        let name = loop_name(&func.name);
        let values: Vec<TokenStream> = args
            .iter()
            .zip(&func.params)
            .map(|(a, p)| self.stored(a, &p.storage, ctx))
            .collect();
        let fail = self.fail_range(ctx, &func.name.to_string(), quote!(-1));
        // Outside the function's own loops, a kept function is read where it is current.
        if ctx.mode != Mode::Function && !ctx.loops && self.is_kept(f) {
            let get = format_ident!("__rae_kept_{}", func.name);
            return quote!({
                let __rae_a = #(#values),*;
                match __rae_s.#get(__rae_a).unwrap_or_else(|| #name(__rae_s, __rae_a)) {
                    ::core::option::Option::Some(__rae_v) => __rae_v,
                    ::core::option::Option::None => { #fail }
                }
            });
        }
        quote!(match #name(__rae_s, #(#values),*) { ::core::option::Option::Some(__rae_v) => __rae_v, ::core::option::Option::None => { #fail } })
    }

    /// The Rust type an expression of range `ty` evaluates to.
    fn value_type(&self, ty: &Ty) -> TokenStream {
        match ty {
            Ty::Obj(_) => quote!(Obj),
            Ty::Bool => quote!(bool),
            Ty::Int { .. } => quote!(i32),
        }
    }
}

/// The name of recursive function `name`'s loop.
fn loop_name(name: &Ident) -> Ident {
    format_ident!("__rae_fn_{}", name)
}
