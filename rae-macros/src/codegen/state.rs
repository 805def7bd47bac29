//! The state: `State` with one array per variable, its getters, `Fact` and `apply`; the state budget.

use super::*;
use crate::analyse::{Model, Storage, Ty};
use crate::bounds::Budget;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};

impl Gen<'_> {
    pub(super) fn state_items(&self) -> Vec<syn::Item> {
        let mut fields = Vec::new();
        let mut defaults = Vec::new();
        let mut getters = Vec::new();
        let mut fact_variants = Vec::new();
        let mut fact_fmt = Vec::new();
        let mut apply = Vec::new();
        for v in &self.m.vars {
            let name = &v.name;
            let store = self.storage(&v.storage);
            let n = self.size(&v.params);
            let nl = Literal::usize_unsuffixed(n);
            fields.push(quote!(#name: [#store; #nl]));
            let d = self.const_stored(v.default, &v.storage);
            defaults.push(quote!(#name: [#d; #nl]));
            let index = format_ident!("{}_index", name);
            let index_fn = self.index_fn(&index, &v.params);
            let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
            let docs = &v.docs;
            getters.push(quote_spanned! {name.span()=>
                #(#docs)*
                pub fn #name(&self, #(#pnames: Obj),*) -> ::core::option::Option<#store> {
                    Self::#index(#(#pnames),*).and_then(|i| self.#name.get(i).copied())
                }
                #index_fn
            });
            let (variant, fmt) = self.fact_variant(v);
            fact_variants.push(variant);
            fact_fmt.push(fmt);
            apply.push(self.apply_arm(v, &index));
        }
        let rigids = self.rigid_items();
        let fact_codec = self.fact_codec();
        let apply_body = if apply.is_empty() {
            quote!(match *f {})
        } else {
            quote!(match *f { #(#apply)* })
        };
        let fact_fmt_body = if fact_fmt.is_empty() {
            quote!(match *self {})
        } else {
            quote!(match self { #(#fact_fmt)* })
        };
        items(quote! {
            /// The state ξ: the value of every state variable.
            #[derive(Clone, Debug, PartialEq)]
            pub struct State { #(#fields,)* }
            impl ::core::default::Default for State {
                /// Every variable at its declared default: [`State::INITIAL`].
                fn default() -> Self {
                    Self::INITIAL
                }
            }
            impl State {
                /// Every variable at its declared default, as a constant: an engine built from
                /// it, `Rae::new(State::INITIAL)`, can be a `static`'s initial value, placed in
                /// the image's data rather than built on the stack.
                pub const INITIAL: State = State { #(#defaults,)* };
                #(#getters)*
                /// Applies `fact` if its value is in range (see [`::rae_core::Domain::apply`]).
                pub fn apply(&mut self, fact: &Fact) -> ::core::result::Result<(), ::rae_core::RangeError> {
                    <Domain as ::rae_core::Domain>::apply(self, fact)
                }
            }
            /// One ground assignment `x(args) = value`: a step of a body, or an observation of the
            /// platform.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub enum Fact { #(#fact_variants,)* }
            impl ::core::fmt::Display for Fact {
                fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #fact_fmt_body
                }
            }
            #fact_codec
            fn __apply(s: &mut State, f: &Fact) -> ::core::result::Result<(), ::rae_core::RangeError> {
                #apply_body
            }
            #(#rigids)*
        })
    }

    /// `Fact`'s variant for variable `v` (documented), and its `Display` arm.
    fn fact_variant(&self, v: &crate::analyse::Var) -> (TokenStream, TokenStream) {
        let name = &v.name;
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let variant = camel(name);
        let wide = self.wide(&v.ty);
        let vdoc = doc(&format!(
            "`{}({}) = value`.",
            name,
            pnames
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
        let pdocs: Vec<TokenStream> = pnames
            .iter()
            .map(|p| doc(&format!("Parameter `{p}`.")))
            .collect();
        let variant_item = quote! {
            #vdoc
            #variant { #(#pdocs #pnames: Obj,)* /// The value assigned.
                value: #wide }
        };
        let shown: Vec<TokenStream> = pnames.iter().map(|p| quote!(#p)).collect();
        let call = self.fmt_call(&name.to_string(), &shown);
        let fmt_arm = quote!(Fact::#variant { #(#pnames,)* value } => { #call?; f.write_str(" = ")?; ::core::fmt::Display::fmt(value, f) });
        (variant_item, fmt_arm)
    }

    /// Each rigid relation: its truth table as a constant, and a test function.
    fn rigid_items(&self) -> Vec<TokenStream> {
        let mut rigids = Vec::new();
        for r in &self.m.rigids {
            let name = &r.name;
            let table_name = format_ident!("__RIGID_{}", name.to_string().to_uppercase());
            let n = Literal::usize_unsuffixed(r.table.len());
            let cells = &r.table;
            let index = format_ident!("__{}_index", name);
            let index_fn = self.index_fn(&index, &r.params);
            let pnames: Vec<&Ident> = r.params.iter().map(|p| &p.name).collect();
            let docs = &r.docs;
            rigids.push(quote_spanned! {name.span()=>
                const #table_name: [bool; #n] = [#(#cells),*];
                #index_fn
                #(#docs)*
                pub fn #name(#(#pnames: Obj),*) -> bool {
                    match #index(#(#pnames),*) {
                        ::core::option::Option::Some(i) => #table_name.get(i).copied().unwrap_or(false),
                        ::core::option::Option::None => false,
                    }
                }
            });
        }
        rigids
    }

    /// The wire encoding of `Fact`: the parameters, then the value (sent as is, checked when
    /// applied).
    fn fact_codec(&self) -> TokenStream {
        let fact_variants_codec: Vec<WireVariant> = self
            .m
            .vars
            .iter()
            .map(|v| {
                let mut fields: Vec<(Ident, Storage, Ty, bool)> = v
                    .params
                    .iter()
                    .map(|p| (p.name.clone(), p.storage, p.ty.clone(), false))
                    .collect();
                fields.push((
                    Ident::new("value", Span::call_site()),
                    v.storage,
                    v.ty.clone(),
                    true,
                ));
                (camel(&v.name), fields)
            })
            .collect();
        self.codec_impl(&Ident::new("Fact", Span::call_site()), &fact_variants_codec)
    }

    /// `__apply`'s arm for variable `v`: the slot found, the value checked, then stored.
    fn apply_arm(&self, v: &crate::analyse::Var, index: &Ident) -> TokenStream {
        let name = &v.name;
        let variant = camel(name);
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let what = name.to_string();
        let test = self.member(&v.ty, &quote!(value));
        let value_i32 = self.as_i32(&v.ty, quote!(value));
        let first_arg = pnames
            .first()
            .map(|p| quote!(#p.0 as i32))
            .unwrap_or(quote!(-1));
        let store_value = match &v.storage {
            Storage::Int(i) => quote!(value as #i),
            _ => quote!(value),
        };
        quote! {
            Fact::#variant { #(#pnames,)* value } => {
                let ::core::option::Option::Some(i) = State::#index(#(#pnames),*) else {
                    return ::core::result::Result::Err(::rae_core::RangeError { what: #what, value: #first_arg });
                };
                if !#test {
                    return ::core::result::Result::Err(::rae_core::RangeError { what: #what, value: #value_i32 });
                }
                if let ::core::option::Option::Some(slot) = s.#name.get_mut(i) {
                    *slot = #store_value;
                }
                ::core::result::Result::Ok(())
            }
        }
    }
}
/// With `max_state_bytes = N`: a compile-time check of the state's size, at the state variable
/// that takes the most room (counted as the macro lays it out), where shrinking helps most.
pub(super) fn state_budget(m: &Model, budget: &Budget) -> Option<syn::ItemConst> {
    let limit = budget.state_bytes?;
    let span = m
        .vars
        .iter()
        .max_by_key(|v| {
            let cells: u64 = v.params.iter().map(|p| param_size(m, &p.ty)).product();
            cells * storage_bytes(m, &v.storage)
        })
        .map_or(limit.span, |v| v.name.span());
    let n = Literal::u64_unsuffixed(limit.value);
    let text = format!(
        "the state is larger than `max_state_bytes = {}`: shrink the widest state variable (fewer objects in its parameters' types, a narrower range) or raise the budget",
        limit.value
    );
    Some(syn::parse_quote_spanned! {span=>
        const _: () = ::core::assert!(::core::mem::size_of::<State>() as u64 <= #n, #text);
    })
}

/// How many values a parameter of range `ty` indexes (as the state's arrays are laid out).
fn param_size(m: &Model, ty: &Ty) -> u64 {
    match ty {
        Ty::Bool => 2,
        Ty::Int { lo, hi } => u64::try_from(hi - lo + 1).unwrap_or(0),
        Ty::Obj(set) => {
            let objects: u64 = set.types.iter().map(|t| u64::from(m.types[*t].count)).sum();
            objects + set.syms.len() as u64 + u64::from(set.nil)
        }
    }
}

fn storage_bytes(m: &Model, s: &Storage) -> u64 {
    match s {
        Storage::Bool => 1,
        Storage::Int(i) => i.bytes() as u64,
        Storage::Obj if m.max_object() < 255 => 1,
        Storage::Obj => 2,
    }
}
