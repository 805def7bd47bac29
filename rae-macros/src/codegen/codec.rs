//! The wire encoding of commands, tasks and facts: encode, decode and size per variant.

use super::*;
use crate::analyse::{Storage, Ty};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

impl Gen<'_> {
    /// How one field is written and read on the wire: (encode, decode into `name`, bytes).
    /// Decoding checks the value's range, so a wrong object or integer is refused.
    pub(super) fn field_codec(
        &self,
        name: &Ident,
        storage: &Storage,
        ty: &Ty,
        wide: bool,
    ) -> (TokenStream, TokenStream, usize) {
        let repr = &self.repr;
        let repr_size = repr.bytes();
        match storage {
            Storage::Obj => {
                let test = self.member(ty, &quote!(#name));
                let check = if wide {
                    quote!()
                } else {
                    quote!(if !#test { return ::core::option::Option::None; })
                };
                (
                    quote!(__rae_w.put(&#name.0.to_le_bytes())?;),
                    quote! {
                        let #name = Obj(#repr::from_le_bytes(__rae_r.take(#repr_size)?.try_into().ok()?));
                        #check
                    },
                    repr_size,
                )
            }
            Storage::Bool => (
                quote!(__rae_w.u8(*#name as u8)?;),
                quote!(let #name = match __rae_r.u8()? { 0 => false, 1 => true, _ => return ::core::option::Option::None };),
                1,
            ),
            Storage::Int(_) if wide => (
                quote!(__rae_w.put(&#name.to_le_bytes())?;),
                quote!(let #name = i32::from_le_bytes(__rae_r.take(4)?.try_into().ok()?);),
                4,
            ),
            Storage::Int(i) => {
                let size = i.bytes();
                let test = self.member(ty, &quote!((#name as i32)));
                (
                    quote!(__rae_w.put(&#name.to_le_bytes())?;),
                    quote! {
                        let #name = #i::from_le_bytes(__rae_r.take(#size)?.try_into().ok()?);
                        if !#test { return ::core::option::Option::None; }
                    },
                    size,
                )
            }
        }
    }

    /// `Codec` for an enum whose variant `k` has the given fields.
    pub(super) fn codec_impl(&self, ename: &Ident, variants: &[WireVariant]) -> TokenStream {
        let mut enc = Vec::new();
        let mut tags = Vec::new();
        let mut dec = Vec::new();
        let mut max = 1usize;
        for (k, (v, fields)) in variants.iter().enumerate() {
            let tag = Literal::u8_unsuffixed(k as u8);
            let names: Vec<&Ident> = fields.iter().map(|f| &f.0).collect();
            let mut e = Vec::new();
            let mut d = Vec::new();
            let mut size = 1;
            for (name, storage, ty, wide) in fields {
                let (fe, fd, n) = self.field_codec(name, storage, ty, *wide);
                e.push(fe);
                d.push(fd);
                size += n;
            }
            max = max.max(size);
            tags.push(quote!(#ename::#v { .. } => #tag,));
            enc.push(quote!(#ename::#v { #(#names),* } => { #(#e)* }));
            dec.push(quote!(#tag => { #(#d)* #ename::#v { #(#names),* } }));
        }
        let max = Literal::usize_unsuffixed(max);
        // The tag written once, then the fields: written in each arm, it took a test of the
        // writer's room per variant. The tag's match is out of line, or the compiler splits the
        // write into the arms again.
        let enc_body = if enc.is_empty() {
            quote!(match *self {})
        } else {
            quote! {
                #[inline(never)]
                fn __rae_tag(v: &#ename) -> u8 {
                    match v { #(#tags)* }
                }
                __rae_w.u8(__rae_tag(self))?;
                match self { #(#enc)* }
            }
        };
        quote! {
            impl __rae_core::wire::Codec for #ename {
                const MAX_SIZE: usize = #max;
                #[allow(unused_variables, unreachable_code)]
                fn encode(&self, __rae_w: &mut __rae_core::wire::Writer<'_>) -> ::core::result::Result<(), __rae_core::wire::Full> {
                    #enc_body
                    ::core::result::Result::Ok(())
                }
                #[allow(unused_variables, unreachable_code)]
                fn decode(__rae_r: &mut __rae_core::wire::Reader<'_>) -> ::core::option::Option<Self> {
                    ::core::option::Option::Some(match __rae_r.u8()? {
                        #(#dec)*
                        _ => return ::core::option::Option::None,
                    })
                }
            }
        }
    }
}
