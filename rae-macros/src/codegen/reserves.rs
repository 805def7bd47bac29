//! `Domain::reserved` and `Domain::write_object`: the objects each method instance holds while
//! it runs (`reserves:`), read from its frame, and an object's name for the trace's lines.

use super::*;
use crate::analyse::Reserve;
use proc_macro2::TokenStream;
use quote::quote;

impl Gen<'_> {
    /// The `reserves:` items of `impl Domain`: nothing but `write_object` for a domain whose
    /// methods reserve nothing, so it keeps the trait's `RESERVES = false`.
    pub(super) fn reserves_items(&self) -> TokenStream {
        let repr = &self.repr;
        let write_object = quote! {
            fn write_object(object: u16, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                #[allow(clippy::all, irrefutable_let_patterns)]
                match <#repr as ::core::convert::TryFrom<u16>>::try_from(object) {
                    ::core::result::Result::Ok(n) => ::core::fmt::Display::fmt(&Obj(n), f),
                    ::core::result::Result::Err(_) => ::core::write!(f, "?{}", object),
                }
            }
        };
        if self.m.methods.iter().all(|mi| mi.reserves.is_empty()) {
            return write_object;
        }
        let arms = self
            .m
            .methods
            .iter()
            .filter(|mi| !mi.reserves.is_empty())
            .map(|mi| {
                let variant = camel(&mi.name);
                let slots = (0..crate::analyse::RESERVE_MAX).map(|k| match mi.reserves.get(k) {
                    Some(Reserve::Param(p)) => {
                        let field = &mi.params[*p].name;
                        quote!(::core::convert::From::from(__rae_f.#field.0))
                    }
                    Some(Reserve::Object(n)) => {
                        let n = *n as u16;
                        quote!(#n)
                    }
                    None => quote!(0u16),
                });
                quote!(Method::#variant(__rae_f) => __rae_core::Reserved([#(#slots),*]))
            });
        quote! {
            const RESERVES: bool = true;

            #[allow(unreachable_patterns)]
            fn reserved(method: &Method) -> __rae_core::Reserved {
                match method {
                    #(#arms,)*
                    _ => __rae_core::Reserved::NONE,
                }
            }

            #write_object
        }
    }
}
