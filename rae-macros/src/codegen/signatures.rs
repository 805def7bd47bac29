//! The `Command` and `Task` enums, with `Display` and their codec.

use super::*;
use proc_macro2::{Ident, TokenStream};
use quote::quote;

impl Gen<'_> {
    /// The enum of commands, or of tasks and events.
    pub(super) fn sig_enum(
        &self,
        ename: &Ident,
        sigs: &[&crate::analyse::Signature],
        what: &str,
    ) -> Vec<syn::Item> {
        let mut variants = Vec::new();
        let mut fmts = Vec::new();
        for s in sigs {
            let v = camel(&s.name);
            let docs = &s.docs;
            let pnames: Vec<&Ident> = s.params.iter().map(|p| &p.name).collect();
            let ptys: Vec<TokenStream> =
                s.params.iter().map(|p| self.storage(&p.storage)).collect();
            let pdocs: Vec<TokenStream> = pnames
                .iter()
                .map(|p| doc(&format!("Parameter `{p}`.")))
                .collect();
            variants.push(quote!(#(#docs)* #v { #(#pdocs #pnames: #ptys,)* }));
            let shown: Vec<TokenStream> = pnames.iter().map(|p| quote!(#p)).collect();
            let call = self.fmt_call(&s.name.to_string(), &shown);
            fmts.push(quote!(#ename::#v { #(#pnames),* } => { #call }));
        }
        let d = doc(what);
        let codec_variants: Vec<WireVariant> = sigs
            .iter()
            .map(|s| {
                (
                    camel(&s.name),
                    s.params
                        .iter()
                        .map(|p| (p.name.clone(), p.storage, p.ty.clone(), false))
                        .collect(),
                )
            })
            .collect();
        let codec = self.codec_impl(ename, &codec_variants);
        let body = if fmts.is_empty() {
            quote!(match *self {})
        } else {
            quote!(match self { #(#fmts)* })
        };
        items(quote! {
            #d
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub enum #ename { #(#variants,)* }
            impl ::core::fmt::Display for #ename {
                fn fmt(&self, __rae_f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #body
                }
            }
            #codec
        })
    }
}
