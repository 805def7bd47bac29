//! A method's `scan`: its instance enumeration as nested loops, from the plan of
//! [`crate::scan`].
//!
//! The scan keeps `__rae_k`, the number of the instance its parameters make so far (the free
//! parameters set, each times its stride), and skips every value whose largest number is
//! still under `__rae_start`, where the search begins: a loop starts at the first value past it. Parameters are plain locals
//! `__rae_p_<name>`, so a parameter named `s` or `from` cannot shadow the scan's own names; the
//! frame is built only for the instance handed out.

use super::*;
use crate::analyse::{MethodInfo, Storage};
use crate::scan::{Plan, ScanStep};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// The local holding parameter `name` in a scan.
pub(super) fn param_local(name: &Ident) -> Ident {
    format_ident!("__rae_p_{}", name)
}

/// How a scan writes expressions: a precondition's, over the parameters' locals.
fn scan_ctx(locals: &[Ident]) -> Ctx<'_> {
    Ctx {
        mode: Mode::Pre,
        params: locals,
        locals: &[],
        in_self: false,
        loops: false,
    }
}

/// What the steps of a scan are written with.
struct Writer<'a> {
    mi: &'a MethodInfo,
    ctx: Ctx<'a>,
    locals: &'a [Ident],
    /// Per free parameter: `(param, size, stride)`.
    digits: Vec<(usize, u32, u32)>,
    /// The frame's type and how the frame is built from the locals.
    frame: &'a Ident,
    build: &'a TokenStream,
}

impl Gen<'_> {
    /// `scan(s, from, tried, t0, t1, ...)`: the first applicable instance numbered `from` or
    /// more and not in `tried`.
    pub(super) fn scan_fn(
        &self,
        mi: &MethodInfo,
        plan: &Plan,
        targs: &[Ident],
        tstore: &[TokenStream],
        frame: &Ident,
        build: &TokenStream,
    ) -> TokenStream {
        let locals: Vec<Ident> = mi.params.iter().map(|p| param_local(&p.name)).collect();
        let ctx = scan_ctx(&locals);
        let (head, bound_live) = self.scan_head(mi, targs, &locals);
        let w = Writer {
            mi,
            ctx,
            locals: &locals,
            digits: crate::scan::digits(self.m, mi),
            frame,
            build,
        };
        let body = self.steps(&w, &plan.steps, &mut Vec::new(), 0);
        quote! {
            fn scan(__rae_s: &State, __rae_from: u16, __rae_tried: &[__rae_core::InstanceId], #(#targs: #tstore),*) -> ::core::option::Option<(__rae_core::InstanceId, Method)> {
                let __rae_start = __rae_from.saturating_sub(Self::OFFSET) as u32;
                if __rae_start >= Self::COUNT as u32 {
                    return ::core::option::Option::None;
                }
                let __rae_k0: u32 = 0;
                #(#head)*
                #(if !__rae_s.__rae_live(#bound_live) { return ::core::option::Option::None; })*
                #body
                ::core::option::Option::None
            }
        }
    }

    /// `admits(s, t0, t1, ...)`: whether the method could take the task whose arguments are
    /// `t0, t1, ...` in some state of a problem whose initial state is `s`: its arguments name
    /// active objects, and the tests of its precondition that nothing a run does can change
    /// ([`crate::scan::fixed_tests`]) hold. For a scenario's check before it runs.
    pub(super) fn admits_fn(
        &self,
        mi: &MethodInfo,
        plan: &Plan,
        targs: &[Ident],
        tstore: &[TokenStream],
    ) -> TokenStream {
        let locals: Vec<Ident> = mi.params.iter().map(|p| param_local(&p.name)).collect();
        let ctx = scan_ctx(&locals);
        let (head, bound_live) = self.scan_head(mi, targs, &locals);
        let tests = crate::scan::fixed_tests(self.m, plan)
            .into_iter()
            .map(|e| self.expr(e, ctx));
        quote! {
            fn admits(__rae_s: &State, #(#targs: #tstore),*) -> bool {
                #(#head)*
                #(if !__rae_s.__rae_live(#bound_live) { return false; })*
                #(if !(|| -> bool { #tests })() { return false; })*
                true
            }
        }
    }

    /// The start of a scan: the parameters the task binds, from its arguments, and those of
    /// them whose type has a capacity (an argument past its type's active count has no
    /// instance).
    fn scan_head<'l>(
        &self,
        mi: &MethodInfo,
        targs: &[Ident],
        locals: &'l [Ident],
    ) -> (Vec<TokenStream>, Vec<&'l Ident>) {
        let head = mi
            .bound
            .iter()
            .zip(targs)
            .map(|(j, t)| {
                let f = &locals[*j];
                let store = self.storage(&mi.params[*j].storage);
                match &mi.params[*j].storage {
                    Storage::Int(i) => quote!(let #f: #store = #t as #i;),
                    _ => quote!(let #f: #store = #t;),
                }
            })
            .collect();
        let bound_live = mi
            .bound
            .iter()
            .filter(|j| self.has_capacity(&mi.params[**j].ty))
            .map(|j| &locals[*j])
            .collect();
        (head, bound_live)
    }

    /// The steps from `steps` on, with the free parameters in `set` already set inside `depth`
    /// loops; the number so far is `__rae_k{set.len()}`.
    fn steps(
        &self,
        w: &Writer<'_>,
        steps: &[ScanStep],
        set: &mut Vec<usize>,
        depth: usize,
    ) -> TokenStream {
        let acc = format_ident!("__rae_k{}", set.len());
        // A failed test ends this value of the innermost loop, or the scan outside every loop.
        let fail = if depth == 0 {
            quote!(return ::core::option::Option::None;)
        } else {
            quote!(continue;)
        };
        let Some((step, rest)) = steps.split_first() else {
            let (frame, build) = (w.frame, w.build);
            // An instance in `tried` is passed over where it is found, before its frame is built.
            return quote! {
                let __rae_id = __rae_core::InstanceId(Self::OFFSET + #acc as u16);
                if __rae_tried.contains(&__rae_id) { #fail }
                return ::core::option::Option::Some((__rae_id, Method::#frame(#build)));
            };
        };
        match step {
            ScanStep::Test(e) => {
                let c = self.expr(e, w.ctx);
                let rest = self.steps(w, rest, set, depth);
                quote! {
                    if !(|| -> bool { #c })() { #fail }
                    #rest
                }
            }
            ScanStep::Bind { param, value } => {
                let (stride, rem, next) = self.digit(w, set, *param);
                let f = &w.locals[*param];
                let v = self.expr(value, w.ctx);
                let tn = self.param_type(w.mi, *param);
                let rest = self.steps(w, rest, set, depth);
                quote! {
                    let mut __rae_b = Obj::NIL;
                    if !(|| -> bool { __rae_b = #v; true })() { #fail }
                    let ::core::option::Option::Some(__rae_i) = #tn::index(__rae_b) else { #fail };
                    if !__rae_s.__rae_live(__rae_b) { #fail }
                    let #f: Obj = __rae_b;
                    let #next: u32 = #acc + __rae_i as u32 * #stride;
                    if #next + #rem < __rae_start { #fail }
                    #rest
                }
            }
            ScanStep::Loop { param } => {
                let (stride, rem, next) = self.digit(w, set, *param);
                let f = &w.locals[*param];
                let repr = &self.repr;
                // A capacity type's loop stops at the objects active in `s`; its numbers stay
                // those of the capacity, so instance numbers do not depend on the problem.
                let (size, value) = match self.m.single_type(&w.mi.params[*param].ty) {
                    Some(t) if self.m.types[t].capacity => {
                        let tn = &self.m.types[t].name;
                        (
                            quote!(#tn::count(__rae_s) as u32),
                            quote!(Obj(#tn::FIRST + __rae_i as #repr)),
                        )
                    }
                    Some(t) => {
                        let tn = &self.m.types[t].name;
                        let n = Literal::u32_unsuffixed(self.m.types[t].count);
                        (quote!(#n), quote!(Obj(#tn::FIRST + __rae_i as #repr)))
                    }
                    None => (quote!(2), quote!(__rae_i == 1)),
                };
                let rest = self.steps(w, rest, set, depth + 1);
                // The first value whose instances can reach the start.
                quote! {
                    for __rae_i in __rae_start.saturating_sub(#acc + #rem).div_ceil(#stride)..#size {
                        let #f = #value;
                        let #next: u32 = #acc + __rae_i * #stride;
                        #rest
                    }
                }
            }
        }
    }

    /// Sets free parameter `param`: its stride, the largest number the parameters still unset
    /// can add, and the name of the number with it.
    fn digit(
        &self,
        w: &Writer<'_>,
        set: &mut Vec<usize>,
        param: usize,
    ) -> (Literal, Literal, Ident) {
        set.push(param);
        // At least 1, so no scan divides by zero.
        let stride = w
            .digits
            .iter()
            .find(|(j, ..)| *j == param)
            .map_or(1, |(_, _, stride)| (*stride).max(1));
        let rem: u32 = w
            .digits
            .iter()
            .filter(|(j, ..)| !set.contains(j))
            .map(|(_, size, stride)| size.saturating_sub(1).saturating_mul(*stride))
            .fold(0, u32::saturating_add);
        (
            Literal::u32_unsuffixed(stride),
            Literal::u32_unsuffixed(rem),
            format_ident!("__rae_k{}", set.len()),
        )
    }

    /// The object type of parameter `j`, which a bound parameter always has.
    fn param_type(&self, mi: &MethodInfo, j: usize) -> TokenStream {
        match self.m.single_type(&mi.params[j].ty) {
            Some(t) => {
                let tn = &self.m.types[t].name;
                quote!(#tn)
            }
            None => quote!(::core::compile_error!(
                "a bound parameter has an object type"
            )),
        }
    }
}
