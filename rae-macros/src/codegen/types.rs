//! Object types: `Obj`, one type per object type with its constants and iterator.

use super::*;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{quote, quote_spanned};

impl Gen<'_> {
    pub(super) fn type_items(&self) -> Vec<syn::Item> {
        let repr = &self.repr;
        let mut out = TokenStream::new();
        let mut name_arms = Vec::new();
        for t in &self.m.types {
            let first = Literal::u32_unsuffixed(t.first);
            let last = Literal::u32_unsuffixed(t.first + t.count - 1);
            out.extend(self.object_type(t));
            if t.named {
                let names: Vec<String> = (t.first..t.first + t.count)
                    .map(|id| self.m.obj_name(id))
                    .collect();
                name_arms.push(
                    quote!(n @ #first..=#last => f.write_str([#(#names),*][(n - #first) as usize])),
                );
            } else {
                let lower = t.name.to_string().to_lowercase();
                name_arms.push(
                    quote!(n @ #first..=#last => ::core::write!(f, "{}{}", #lower, n - #first)),
                );
            }
        }
        for (k, o) in self.m.objects.iter().enumerate() {
            let id = k as u32 + 1;
            let Some(ident) = &o.ident else { continue };
            let cname = Ident::new(&ident.to_string().to_uppercase(), ident.span());
            let value = self.obj(id);
            let text = match o.ty {
                Some(t) => format!("Object `{}` of type `{}`.", o.name, self.m.types[t].name),
                None => {
                    let lit = Literal::u32_unsuffixed(id);
                    let name = &o.name;
                    name_arms.push(quote!(#lit => f.write_str(#name)));
                    format!("The symbol `{}`.", o.name)
                }
            };
            let d = doc(&text);
            out.extend(quote!(#d pub const #cname: Obj = #value;));
        }
        items(quote! {
            /// An object of the domain, a symbol, or `nil` (number 0), by its global number.
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
            pub struct Obj(pub #repr);
            impl Obj {
                /// `nil`: no object.
                pub const NIL: Obj = Obj(0);
            }
            impl ::core::fmt::Display for Obj {
                fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #[allow(clippy::match_overlapping_arm, unreachable_patterns)]
                    match self.0 {
                        0 => f.write_str("nil"),
                        #(#name_arms,)*
                        n => ::core::write!(f, "?{}", n),
                    }
                }
            }
            #out
        })
    }

    /// An object type: a unit struct with its count, first number, `nth`, `index`,
    /// `contains`, `iter`, and the state-aware `count`, `active` and `live`; spanned on the
    /// declared name. A capacity type's `COUNT` is its capacity: a problem activates a prefix.
    fn object_type(&self, t: &crate::analyse::ObjType) -> TokenStream {
        let repr = &self.repr;
        let name = &t.name;
        let docs = &t.docs;
        let first = Literal::u32_unsuffixed(t.first);
        let count = Literal::usize_unsuffixed(t.count as usize);
        let slot = self
            .m
            .capacity_types()
            .find(|(_, c)| c.name == t.name)
            .map(|(k, _)| Literal::usize_unsuffixed(k));
        let (count_doc, active_count) = match &slot {
            Some(k) => (
                "The most objects the type may have: its capacity. A problem activates the first `count(s)` of them.",
                // Never above the capacity (`State::build` refuses more); the `min` tells the
                // compiler so, which drops a bound test per object from the scans.
                quote!((s.__rae_active[#k] as usize).min(Self::COUNT)),
            ),
            None => ("How many objects the type has.", quote!(Self::COUNT)),
        };
        quote_spanned! {name.span()=>
            #(#docs)*
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub struct #name;
            #[allow(dead_code)]
            impl #name {
                #[doc = #count_doc]
                pub const COUNT: usize = #count;
                const FIRST: #repr = #first;
                /// The `i`-th object of the type, counting from 0.
                pub const fn nth(i: usize) -> ::core::option::Option<Obj> {
                    if i < Self::COUNT { ::core::option::Option::Some(Obj(Self::FIRST + i as #repr)) } else { ::core::option::Option::None }
                }
                /// Where `o` stands among the type's objects, if it is one of them.
                pub const fn index(o: Obj) -> ::core::option::Option<usize> {
                    if o.0 >= Self::FIRST && ((o.0 - Self::FIRST) as usize) < Self::COUNT {
                        ::core::option::Option::Some((o.0 - Self::FIRST) as usize)
                    } else {
                        ::core::option::Option::None
                    }
                }
                /// Whether `o` is an object of the type.
                pub const fn contains(o: Obj) -> bool {
                    Self::index(o).is_some()
                }
                /// All `COUNT` objects of the type, in declaration order, active or not.
                pub fn iter() -> impl ::core::iter::Iterator<Item = Obj> {
                    (0..Self::COUNT).map(|i| Obj(Self::FIRST + i as #repr))
                }
                /// How many of the type's objects are active in `s` (set by [`State::build`]).
                #[inline]
                #[allow(unused_variables)]
                pub fn count(s: &State) -> usize {
                    #active_count
                }
                /// The objects active in `s`, in declaration order: what quantifiers and
                /// instances range over.
                #[inline]
                pub fn active(s: &State) -> impl ::core::iter::Iterator<Item = Obj> {
                    (0..Self::count(s)).map(|i| Obj(Self::FIRST + i as #repr))
                }
                /// Whether `o` is an active object of the type in `s`.
                #[inline]
                pub fn live(s: &State, o: Obj) -> bool {
                    matches!(Self::index(o), ::core::option::Option::Some(i) if i < Self::count(s))
                }
            }
        }
    }
}
