//! Expressions: typed expressions to Rust, with range checks where a value narrows.

use super::*;
use crate::analyse::{Storage, Ty};
use crate::lower::{ArithOp, CmpOp, EKind, TExpr};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

impl Gen<'_> {
    pub(super) fn expr(&self, e: &TExpr, ctx: Ctx) -> TokenStream {
        match &e.kind {
            EKind::Const(c) => self.constant(*c),
            EKind::Param(j) => self.param(*j, &e.ty, ctx),
            EKind::Local(k) => {
                let name = &ctx.locals[*k];
                quote!(self.#name)
            }
            EKind::Bound(q) => {
                let name = format_ident!("__rae_q{}", q);
                quote!(#name)
            }
            EKind::Read { var, args } => {
                let v = &self.m.vars[*var];
                let getter = &v.name;
                let what = v.name.to_string();
                let args: Vec<_> = args.iter().map(|a| self.expr(a, ctx)).collect();
                let fail = self.fail_range(ctx, &what, quote!(-1));
                let got = match v.ty {
                    Ty::Int { .. } => quote!(__rae_v as i32),
                    _ => quote!(__rae_v),
                };
                quote!(match __rae_s.#getter(#(#args),*) { ::core::option::Option::Some(__rae_v) => #got, ::core::option::Option::None => { #fail } })
            }
            EKind::Rigid { rel, args } => {
                let name = &self.m.rigids[*rel].name;
                let args: Vec<_> = args.iter().map(|a| self.expr(a, ctx)).collect();
                quote!(#name(#(#args),*))
            }
            EKind::Cmp { op, a, b } => {
                let (a, b) = (self.expr(a, ctx), self.expr(b, ctx));
                let op = match op {
                    CmpOp::Eq => quote!(==),
                    CmpOp::Ne => quote!(!=),
                    CmpOp::Lt => quote!(<),
                    CmpOp::Le => quote!(<=),
                    CmpOp::Gt => quote!(>),
                    CmpOp::Ge => quote!(>=),
                };
                quote!((#a #op #b))
            }
            EKind::And(a, b) => {
                let (a, b) = (self.expr(a, ctx), self.expr(b, ctx));
                quote!((#a && #b))
            }
            EKind::Or(a, b) => {
                let (a, b) = (self.expr(a, ctx), self.expr(b, ctx));
                quote!((#a || #b))
            }
            EKind::Not(a) => {
                let a = self.expr(a, ctx);
                quote!((!#a))
            }
            EKind::Arith { op, a, b } => self.arith(*op, a, b, ctx),
            EKind::Quant {
                exists,
                bound,
                ty,
                body,
            } => {
                let q = format_ident!("__rae_q{}", bound);
                let t = &self.m.types[*ty].name;
                let body = self.expr(body, ctx);
                if *exists {
                    quote!({ let mut __rae_r = false; for #q in #t::active(__rae_s) { if #body { __rae_r = true; break; } } __rae_r })
                } else {
                    quote!({ let mut __rae_r = true; for #q in #t::active(__rae_s) { if !#body { __rae_r = false; break; } } __rae_r })
                }
            }
            EKind::Narrow { inner, to, what } => self.narrow(inner, to, what, ctx),
            EKind::Call { f, args, .. } => self.call_loop(*f, args, ctx),
        }
    }

    /// A parameter: a field of the frame in a body, an argument elsewhere.
    fn param(&self, j: usize, ty: &Ty, ctx: Ctx) -> TokenStream {
        let name = &ctx.params[j];
        let v = if ctx.in_self {
            quote!(self.#name)
        } else {
            quote!(#name)
        };
        match ty {
            Ty::Int { .. } => quote!((#v as i32)),
            _ => v,
        }
    }

    /// Checked `+` or `-`: overflow leaves the way the context says.
    fn arith(&self, op: ArithOp, a: &TExpr, b: &TExpr, ctx: Ctx) -> TokenStream {
        let (a, b) = (self.expr(a, ctx), self.expr(b, ctx));
        let f = match op {
            ArithOp::Add => quote!(checked_add),
            ArithOp::Sub => quote!(checked_sub),
        };
        let overflow = match ctx.mode {
            Mode::Pre => quote!(return false),
            Mode::Cost => quote!(return 1),
            Mode::Function => quote!(return ::core::option::Option::None),
            Mode::ModelPre => {
                quote!(return ::core::result::Result::Err(__rae_core::ModelError::Precondition))
            }
            Mode::ModelEff => {
                quote!(return ::core::result::Result::Err(__rae_core::ModelError::Overflow))
            }
            Mode::Body => {
                quote!(return __rae_core::Step::Fail(__rae_core::Failure::Overflow))
            }
        };
        quote!(match i32::#f(#a, #b) { ::core::option::Option::Some(__rae_v) => __rae_v, ::core::option::Option::None => { #overflow } })
    }

    /// A value checked against the receiver's range at run time.
    fn narrow(&self, inner: &TExpr, to: &Ty, what: &str, ctx: Ctx) -> TokenStream {
        let v = self.expr(inner, ctx);
        let test = self.member(to, &quote!(__rae_v));
        let fail = self.fail_range(ctx, what, self.as_i32(to, quote!(__rae_v)));
        quote!({ let __rae_v = #v; if !#test { #fail } __rae_v })
    }

    /// `Enum::Variant { param: arg, ... }` for a call of `sig` with `args`.
    pub(super) fn build(
        &self,
        ename: TokenStream,
        sig: &crate::analyse::Signature,
        args: &[TExpr],
        ctx: Ctx,
    ) -> TokenStream {
        let variant = camel(&sig.name);
        let pn: Vec<&Ident> = sig.params.iter().map(|p| &p.name).collect();
        let av: Vec<TokenStream> = args
            .iter()
            .zip(&sig.params)
            .map(|(a, p)| self.stored(a, &p.storage, ctx))
            .collect();
        quote!(#ename::#variant { #(#pn: #av,)* })
    }

    /// An expression converted to how `storage` holds it.
    pub(super) fn stored(&self, e: &TExpr, storage: &Storage, ctx: Ctx) -> TokenStream {
        let v = self.expr(e, ctx);
        match storage {
            Storage::Int(i) => quote!((#v) as #i),
            _ => v,
        }
    }
}
