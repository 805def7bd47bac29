//! The state: `State` with one array per variable, its getters, `Fact` and `apply` (a swap that
//! hands back the fact it replaced, for the planners' undo trail); the state budget.

use super::*;
use crate::analyse::{Model, Storage, Ty};
use crate::bounds::Budget;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};

/// What [`Gen::apply_arm`] writes for a variable.
#[derive(Clone, Copy)]
enum Write {
    /// `__rae_apply`'s arm.
    Apply,
    /// `__rae_swap`'s arm.
    Swap,
    /// The variable's own setter, `__rae_set_<v>`.
    Set,
}

impl Gen<'_> {
    pub(super) fn state_items(&self) -> Vec<syn::Item> {
        let mut fields = Vec::new();
        let mut defaults = Vec::new();
        let mut getters = Vec::new();
        let mut fact_variants = Vec::new();
        let mut fact_fmt = Vec::new();
        let mut apply = Vec::new();
        for (var, v) in self.m.vars.iter().enumerate() {
            let name = &v.name;
            let store = self.storage(&v.storage);
            let (field, default, read) = self.var_field(v);
            fields.push(field);
            defaults.push(default);
            let index = format_ident!("{}_index", name);
            let index_fn = self.index_fn(&index, &v.params);
            let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
            let docs = &v.docs;
            getters.push(quote_spanned! {name.span()=>
                #(#docs)*
                pub fn #name(&self, #(#pnames: Obj),*) -> ::core::option::Option<#store> {
                    Self::#index(#(#pnames),*).and_then(|i| #read)
                }
                #index_fn
            });
            if v.rigid.is_some() {
                // Given when the state is built: read like a variable, never a fact.
                continue;
            }
            let (variant, fmt) = self.fact_variant(v);
            fact_variants.push(variant);
            fact_fmt.push(fmt);
            apply.push(self.apply_arm(var, &index, Write::Apply));
        }
        let rigids = self.rigid_items();
        let fact_codec = self.fact_codec();
        let build = self.build_items();
        let (active_field, active_default) = self.active_field();
        fields.push(active_field);
        defaults.push(active_default);
        let kept_items = self.kept_items();
        (fields, defaults) = self.with_kept_field(fields, defaults);
        let (derive_clone, clone_impl) = self.clone_items();
        let apply_body = match_arms(quote!(*__rae_fact), quote!(*__rae_fact), &apply);
        let swap_items = self.swap_items();
        let fact_fmt_body = match_arms(quote!(self), quote!(*self), &fact_fmt);
        items(quote! {
            /// The state ξ: the value of every state variable.
            #derive_clone
            #[derive(Debug, PartialEq)]
            pub struct State { #(#fields,)* }
            impl ::core::default::Default for State {
                /// Every variable at its declared default, every object of a capacity type
                /// active, every relation given per problem empty: [`State::INITIAL`].
                fn default() -> Self {
                    Self::INITIAL
                }
            }
            #build
            #clone_impl
            impl State {
                /// Every variable at its declared default, as a constant: an engine built from
                /// it, `Rae::new(State::INITIAL)`, can be a `static`'s initial value, placed in
                /// the image's data rather than built on the stack.
                pub const INITIAL: State = State { #(#defaults,)* };
                #(#getters)*
                /// Applies `fact` if its value is in range (see [`__rae_core::Domain::apply`]).
                pub fn apply(&mut self, fact: &Fact) -> ::core::result::Result<(), __rae_core::RangeError> {
                    <Domain as __rae_core::Domain>::apply(self, fact)
                }
            }
            /// One ground assignment `x(args) = value`: a step of a body, or an observation of the
            /// platform.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub enum Fact { #(#fact_variants,)* }
            impl ::core::fmt::Display for Fact {
                fn fmt(&self, __rae_f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #fact_fmt_body
                }
            }
            #fact_codec
            fn __rae_apply(__rae_s: &mut State, __rae_fact: &Fact) -> ::core::result::Result<(), __rae_core::RangeError> {
                #apply_body
            }
            #swap_items
            #(#rigids)*
            #kept_items
        })
    }

    /// `__rae_swap`, and each variable's setter `__rae_set_<v>`: the writes of the planners.
    fn swap_items(&self) -> TokenStream {
        let mut swap = Vec::new();
        let mut setters = Vec::new();
        for (var, v) in self.m.vars.iter().enumerate() {
            if v.rigid.is_some() {
                continue;
            }
            let index = format_ident!("{}_index", v.name);
            swap.push(self.apply_arm(var, &index, Write::Swap));
            setters.push(self.apply_arm(var, &index, Write::Set));
        }
        let swap_body = match_arms(quote!(*__rae_fact), quote!(*__rae_fact), &swap);
        quote! {
            // Apart from `__rae_apply`, which acting calls at every fact: that one reads no old
            // value, and an image that never plans links no `__rae_swap`.
            /// Applies a fact and returns the one that undoes it: the same slot, its old value.
            fn __rae_swap(__rae_s: &mut State, __rae_fact: &Fact) -> ::core::result::Result<Fact, __rae_core::RangeError> {
                #swap_body
            }
            #(#setters)*
        }
    }

    /// `Domain::each_fact`'s body: a loop over each variable's cells (every object of each
    /// parameter's types), calling `__rae_each` with the fact of the cell's value and whether a
    /// command's `senses:` names the variable.
    pub(super) fn each_fact_body(&self) -> TokenStream {
        let sensed: std::collections::BTreeSet<String> = self
            .m
            .commands
            .iter()
            .flat_map(|c| c.senses.iter().flat_map(|(_, names)| names.iter()))
            .map(ToString::to_string)
            .collect();
        let mut loops = Vec::new();
        for v in self.m.vars.iter().filter(|v| v.rigid.is_none()) {
            let name = &v.name;
            let variant = camel(name);
            let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
            let is_sensed = sensed.contains(&name.to_string());
            let value = match &v.storage {
                Storage::Int(_) => quote!(__rae_v as i32),
                _ => quote!(__rae_v),
            };
            let mut body = quote! {
                if let ::core::option::Option::Some(__rae_v) = __rae_s.#name(#(#pnames),*) {
                    __rae_each(&Fact::#variant { #(#pnames,)* value: #value }, #is_sensed);
                }
            };
            for p in v.params.iter().rev() {
                let pname = &p.name;
                let Ty::Obj(set) = &p.ty else { continue };
                let types = set.types.iter().map(|&t| &self.m.types[t].name);
                body = quote! {
                    for #pname in ::core::iter::empty() #(.chain(#types::iter()))* { #body }
                };
            }
            loops.push(body);
        }
        quote!(#(#loops)*)
    }

    /// Variable `v`'s field of the state, its initial value, and its getter's read of cell `i`:
    /// an array of its values, or [`rae_core::Bits`] for a large `bool` relation.
    fn var_field(&self, v: &crate::analyse::Var) -> (TokenStream, TokenStream, TokenStream) {
        let name = &v.name;
        let store = self.storage(&v.storage);
        let nl = Literal::usize_unsuffixed(self.size(&v.params));
        let d = self.const_stored(v.default, &v.storage);
        match packed_bytes(self.m, v) {
            Some(bytes) => {
                let bl = Literal::u64_unsuffixed(bytes);
                (
                    quote!(#name: __rae_core::Bits<#bl>),
                    quote!(#name: __rae_core::Bits::filled(#d)),
                    quote!(self.#name.get(i)),
                )
            }
            None => (
                quote!(#name: [#store; #nl]),
                quote!(#name: [#d; #nl]),
                quote!(self.#name.get(i).copied()),
            ),
        }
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
        let fmt_arm = quote!(Fact::#variant { #(#pnames,)* value } => { #call?; __rae_f.write_str(" = ")?; ::core::fmt::Display::fmt(value, __rae_f) });
        (variant_item, fmt_arm)
    }

    /// Each rigid relation: its truth table as a constant, and a test function.
    fn rigid_items(&self) -> Vec<TokenStream> {
        let mut rigids = Vec::new();
        for r in &self.m.rigids {
            let name = &r.name;
            let table_name = format_ident!("__RAE_RIGID_{}", name.to_string().to_uppercase());
            let n = Literal::usize_unsuffixed(r.table.len());
            let cells = &r.table;
            let index = format_ident!("__rae_{}_index", name);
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
            .filter(|v| v.rigid.is_none())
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

    /// `__rae_apply`'s arm for variable `v`: the slot found, the value checked, then stored.
    /// With [`Write::Swap`], `__rae_swap`'s: the fact with the slot's old value is returned too
    /// (a value once stored is in range, so applying it cannot fail). With [`Write::Set`],
    /// `__rae_set_<v>`: the same checks and store for the variable alone, its arguments and
    /// value as parameters and its old value returned, for the models applied in place (a
    /// model's constant values are then tested where the compiler folds them, and no `Fact` is
    /// matched).
    fn apply_arm(&self, var: usize, index: &Ident, write: Write) -> TokenStream {
        let v = &self.m.vars[var];
        let name = &v.name;
        let variant = camel(name);
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let checks = self.write_checks(v, index);
        let store = self.write_store(v, write);
        // The kept functions that read the variable follow the change.
        let kept = match pnames.as_slice() {
            [k] => self.kept_around(var, k, store),
            _ => store,
        };
        if matches!(write, Write::Set) {
            let set = format_ident!("__rae_set_{}", name);
            let wide = self.wide(&v.ty);
            return quote! {
                #[allow(dead_code, unused_variables)]
                #[inline(always)]
                fn #set(__rae_s: &mut State, #(#pnames: Obj,)* value: #wide) -> ::core::result::Result<#wide, __rae_core::RangeError> {
                    #checks
                    #kept
                }
            };
        }
        quote! {
            Fact::#variant { #(#pnames,)* value } => {
                #checks
                #kept
            }
        }
    }

    /// A write's checks of variable `v` at `(pnames) = value`: the slot found as `__rae_i`,
    /// the arguments active, the value in range and active.
    fn write_checks(&self, v: &crate::analyse::Var, index: &Ident) -> TokenStream {
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let what = v.name.to_string();
        let test = self.member(&v.ty, &quote!(value));
        let value_i32 = self.as_i32(&v.ty, quote!(value));
        let first_arg = pnames
            .first()
            .map(|p| quote!(#p.0 as i32))
            .unwrap_or(quote!(-1));
        // An object past its type's active count is no object of this problem.
        let live_params: Vec<&Ident> = v
            .params
            .iter()
            .filter(|p| self.has_capacity(&p.ty))
            .map(|p| &p.name)
            .collect();
        let live_value = if self.has_capacity(&v.ty) {
            quote!(&&__rae_s.__rae_live(value))
        } else {
            quote!()
        };
        quote! {
            let ::core::option::Option::Some(__rae_i) = State::#index(#(#pnames),*) else {
                return ::core::result::Result::Err(__rae_core::RangeError { what: #what, value: #first_arg });
            };
            #(if !__rae_s.__rae_live(#live_params) {
                return ::core::result::Result::Err(__rae_core::RangeError { what: #what, value: #live_params.0 as i32 });
            })*
            if !(#test #live_value) {
                return ::core::result::Result::Err(__rae_core::RangeError { what: #what, value: #value_i32 });
            }
        }
    }

    /// A write's store of `value` at slot `__rae_i` of variable `v`, and what it returns:
    /// nothing ([`Write::Apply`]), the fact that undoes it ([`Write::Swap`]) or the old value
    /// ([`Write::Set`]).
    fn write_store(&self, v: &crate::analyse::Var, write: Write) -> TokenStream {
        let name = &v.name;
        let variant = camel(name);
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let (store_value, old_value) = match &v.storage {
            Storage::Int(i) => (quote!(value as #i), quote!(__rae_old as i32)),
            _ => (quote!(value), quote!(__rae_old)),
        };
        let bits = packed_bytes(self.m, v).is_some();
        if bits && matches!(write, Write::Set) {
            // Not in the bits (the index is in range): the value stays, as if it were old.
            quote!(::core::result::Result::Ok(__rae_s.#name.replace(__rae_i, value).unwrap_or(value)))
        } else if matches!(write, Write::Set) {
            quote! {
                match __rae_s.#name.get_mut(__rae_i) {
                    ::core::option::Option::Some(__rae_slot) => {
                        let __rae_old = ::core::mem::replace(__rae_slot, #store_value);
                        ::core::result::Result::Ok(#old_value)
                    }
                    ::core::option::Option::None => ::core::result::Result::Ok(value),
                }
            }
        } else if bits && matches!(write, Write::Swap) {
            quote! {
                match __rae_s.#name.replace(__rae_i, value) {
                    ::core::option::Option::Some(__rae_old) => {
                        ::core::result::Result::Ok(Fact::#variant { #(#pnames,)* value: __rae_old })
                    }
                    ::core::option::Option::None => ::core::result::Result::Ok(*__rae_fact),
                }
            }
        } else if bits {
            quote! {
                __rae_s.#name.replace(__rae_i, value);
                ::core::result::Result::Ok(())
            }
        } else if matches!(write, Write::Swap) {
            quote! {
                match __rae_s.#name.get_mut(__rae_i) {
                    ::core::option::Option::Some(__rae_slot) => {
                        let __rae_old = ::core::mem::replace(__rae_slot, #store_value);
                        ::core::result::Result::Ok(Fact::#variant { #(#pnames,)* value: #old_value })
                    }
                    // Not reached (the index is in the array); applying the fact again changes
                    // nothing either.
                    ::core::option::Option::None => ::core::result::Result::Ok(*__rae_fact),
                }
            }
        } else {
            quote! {
                if let ::core::option::Option::Some(__rae_slot) = __rae_s.#name.get_mut(__rae_i) {
                    *__rae_slot = #store_value;
                }
                ::core::result::Result::Ok(())
            }
        }
    }

    /// The state's field of active counts, one per capacity type, and its default: every
    /// object of the capacity.
    fn active_field(&self) -> (TokenStream, TokenStream) {
        let caps: Vec<Literal> = self
            .m
            .capacity_types()
            .map(|(_, t)| Literal::u16_unsuffixed(t.count as u16))
            .collect();
        let nk = Literal::usize_unsuffixed(caps.len());
        (
            quote!(/// The active count of each capacity type, in declaration order.
                __rae_active: [u16; #nk]),
            quote!(__rae_active: [#(#caps),*]),
        )
    }

    /// `Clone` for the state: derived without capacity types; with them, `clone_from` copies
    /// only the slots of active objects (of either state), so copying a problem's state into a
    /// planner costs the active count. Slots past a state's active count always hold their defaults (no fact
    /// or entry reaches them), so the copy equals the whole one.
    fn clone_items(&self) -> (TokenStream, TokenStream) {
        if self.m.capacity_types().next().is_none() {
            return (quote!(#[derive(Clone)]), quote!());
        }
        let names: Vec<&Ident> = self.m.vars.iter().map(|v| &v.name).collect();
        let copies: Vec<TokenStream> = self.m.vars.iter().map(|v| self.copy_active(v)).collect();
        let (kept, kept_copy) = match self.kept_field() {
            Some(_) => (
                quote!(__rae_kept: self.__rae_kept,),
                quote!(self.__rae_kept = source.__rae_kept;),
            ),
            None => (quote!(), quote!()),
        };
        let clone_impl = quote! {
            impl ::core::clone::Clone for State {
                fn clone(&self) -> Self {
                    State { #(#names: self.#names,)* __rae_active: self.__rae_active, #kept }
                }
                /// Copies the slots of objects active in `source` or in `self`: the cost of
                /// the active count, not of the capacity.
                fn clone_from(&mut self, source: &Self) {
                    #(#copies)*
                    self.__rae_active = source.__rae_active;
                    #kept_copy
                }
            }
        };
        (quote!(), clone_impl)
    }

    /// `clone_from`'s copy of variable `v`: the active prefix with one capacity parameter (or a
    /// first one before fixed types), the active rows with two, the whole array otherwise.
    fn copy_active(&self, v: &crate::analyse::Var) -> TokenStream {
        let name = &v.name;
        let dims: Vec<&crate::analyse::ObjType> = v
            .params
            .iter()
            .filter_map(|p| self.m.single_type(&p.ty).map(|t| &self.m.types[t]))
            .collect();
        let extent = |t: &crate::analyse::ObjType| {
            let tn = &t.name;
            if t.capacity {
                quote!(#tn::count(self).max(#tn::count(source)))
            } else {
                quote!(#tn::COUNT)
            }
        };
        let copy = |len: TokenStream, at: TokenStream| {
            quote! {
                let (__rae_at, __rae_len) = (#at, #len);
                for (d, s) in self.#name.iter_mut().skip(__rae_at).zip(source.#name.iter().skip(__rae_at)).take(__rae_len) {
                    *d = *s;
                }
            }
        };
        let whole = quote!(self.#name = source.#name;);
        // A relation stored as bits copies its cells by range.
        let copy = |len: TokenStream, at: TokenStream| {
            if packed_bytes(self.m, v).is_some() {
                quote!(self.#name.copy_range(&source.#name, #at, #len);)
            } else {
                copy(len, at)
            }
        };
        match dims.as_slice() {
            [first, rest @ ..] if first.capacity && rest.iter().all(|t| !t.capacity) => {
                let n = extent(first);
                let inner: usize = rest.iter().map(|t| t.count as usize).product();
                let inner = Literal::usize_unsuffixed(inner);
                copy(quote!(#n * #inner), quote!(0))
            }
            [a, b] if b.capacity => {
                let (na, nb) = (extent(a), extent(b));
                let cb = Literal::usize_unsuffixed(b.count as usize);
                let row = copy(quote!(__rae_nb), quote!(__rae_i * #cb));
                quote! {
                    let (__rae_na, __rae_nb) = (#na, #nb);
                    for __rae_i in 0..__rae_na { #row }
                }
            }
            _ => whole,
        }
    }

    /// Whether a range holds objects of a capacity type, whose activity is checked at run time.
    pub(super) fn has_capacity(&self, ty: &Ty) -> bool {
        matches!(ty, Ty::Obj(set) if set.types.iter().any(|t| self.m.types[*t].capacity))
    }

    /// `Counts`, `Given`, `BuildError` and `State::build`: how a problem sets the active
    /// counts and the rigid declarations given per problem, checked.
    fn build_items(&self) -> TokenStream {
        let mut count_fields = Vec::new();
        let mut count_checks = Vec::new();
        let mut lives = Vec::new();
        for (k, t) in self.m.capacity_types() {
            let tn = &t.name;
            let field = Ident::new(&snake(&tn.to_string()), tn.span());
            let cap = Literal::usize_unsuffixed(t.count as usize);
            let what = tn.to_string();
            let k = Literal::usize_unsuffixed(k);
            let d = doc(&format!(
                "How many objects of `{tn}` the problem has: `{tn}::nth(0)` to `nth(n - 1)`, at most {}.",
                t.count
            ));
            count_fields.push(quote!(#d pub #field: usize));
            count_checks.push(quote! {
                if counts.#field > #cap {
                    return ::core::result::Result::Err(BuildError::Count { ty: #what, count: counts.#field, capacity: #cap });
                }
                __rae_s.__rae_active[#k] = counts.#field as u16;
            });
            lives.push(quote!(if #tn::contains(o) { return #tn::live(self, o); }));
        }
        let mut variants = Vec::new();
        let mut arms = Vec::new();
        let mut complete = Vec::new();
        for v in self.m.vars.iter().filter(|v| v.rigid.is_some()) {
            let (variant, arm) = self.given_variant(v);
            variants.push(variant);
            arms.push(arm);
            if v.rigid.is_some_and(|r| r.complete) {
                complete.push(self.given_complete(v));
            }
        }
        let build_error = build_error();
        let given_body = if arms.is_empty() {
            quote!(match *g {})
        } else {
            quote!(match *g { #(#arms)* })
        };
        quote! {
            /// How many objects of each capacity type a problem has (see [`State::build`]).
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct Counts { #(#count_fields,)* }

            /// One entry of a rigid declaration given when the state is built: a tuple of a
            /// relation, or an argument tuple of a function with its value.
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub enum Given { #(#variants,)* }

            #build_error

            impl State {
                /// The state of a problem: `counts` objects of each capacity type active, the
                /// rigid declarations given per problem set from `given`, every variable at its
                /// default. Refused, with the first mistake, if a count is past its capacity,
                /// an entry names an object that is not active or a value out of range, an
                /// entry is given twice, or a function declared without a default misses an
                /// argument tuple. No fact changes what is given here.
                #[allow(unused_mut, unused_variables, clippy::absurd_extreme_comparisons)]
                pub fn build(counts: Counts, given: &[Given]) -> ::core::result::Result<State, BuildError> {
                    let mut __rae_s = State::default();
                    #(#count_checks)*
                    // Under a name of its own: a parameter of the domain's may be named `given`.
                    let __rae_given = given;
                    for (__rae_k, g) in __rae_given.iter().enumerate() {
                        #given_body
                    }
                    #(#complete)*
                    ::core::result::Result::Ok(__rae_s)
                }

                /// Whether `o` is `nil`, a symbol, or an active object (see [`State::build`]).
                #[allow(unused_variables)]
                #[inline]
                fn __rae_live(&self, o: Obj) -> bool {
                    #(#lives)*
                    true
                }
            }
        }
    }

    /// `Given`'s variant for rigid `v`, and `build`'s arm that checks and stores an entry.
    fn given_variant(&self, v: &crate::analyse::Var) -> (TokenStream, TokenStream) {
        let name = &v.name;
        let what = name.to_string();
        let variant = camel(name);
        let relation = v.rigid.is_some_and(|r| r.relation);
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let pdocs: Vec<TokenStream> = pnames
            .iter()
            .map(|p| doc(&format!("Parameter `{p}`.")))
            .collect();
        let ptypes: Vec<&Ident> = v
            .params
            .iter()
            .map(|p| &self.m.types[self.m.single_type(&p.ty).unwrap_or(0)].name)
            .collect();
        let index = format_ident!("{}_index", name);
        let wide = self.wide(&v.ty);
        let vdoc = if relation {
            doc(&format!("`{name}({})` holds.", join(&pnames)))
        } else {
            doc(&format!("`{name}({})` is `value`.", join(&pnames)))
        };
        let value_field = if relation {
            quote!()
        } else {
            quote!(/// The value.
                value: #wide,)
        };
        let variant_item = quote!(#vdoc #variant { #(#pdocs #pnames: Obj,)* #value_field });
        let (bind, value) = if relation {
            (quote!(), quote!(true))
        } else {
            (quote!(value), quote!(value))
        };
        let test = self.member(&v.ty, &value);
        let live = if self.has_capacity(&v.ty) {
            quote!(&& __rae_s.__rae_live(#value))
        } else {
            quote!()
        };
        let as_int = self.as_i32(&v.ty, value.clone());
        let stored = match &v.storage {
            Storage::Int(i) => quote!(#value as #i),
            _ => value.clone(),
        };
        // An entry given before with the same arguments.
        let hnames: Vec<Ident> = pnames
            .iter()
            .map(|p| format_ident!("__rae_h_{}", p))
            .collect();
        let earlier = quote! {
            if let ::core::option::Option::Some(__rae_first) = __rae_given[..__rae_k].iter().position(|__rae_h| ::core::matches!(*__rae_h, Given::#variant { #(#pnames: #hnames,)* .. } if true #(&& #hnames == #pnames)*)) {
                return ::core::result::Result::Err(BuildError::Twice { rigid: #what, first: __rae_first, again: __rae_k });
            }
        };
        let (before, store) = self.given_store(v, &index, &stored, earlier, relation);
        let arm = quote! {
            Given::#variant { #(#pnames,)* #bind } => {
                #before
                #(if !(#ptypes::live(&__rae_s, #pnames)) {
                    return ::core::result::Result::Err(BuildError::Object { rigid: #what, object: #pnames });
                })*
                if !(#test #live) {
                    return ::core::result::Result::Err(BuildError::Value { rigid: #what, value: #as_int });
                }
                #store
            }
        };
        (variant_item, arm)
    }

    /// `build`'s store of an entry of `v` whose value is `stored`, after the test `earlier` for
    /// an entry given before (for a relation, only looked for when the tuple already holds, so
    /// a list without repeats is read once): (what goes before the checks, the store).
    fn given_store(
        &self,
        v: &crate::analyse::Var,
        index: &Ident,
        stored: &TokenStream,
        earlier: TokenStream,
        relation: bool,
    ) -> (TokenStream, TokenStream) {
        let name = &v.name;
        let pnames: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let bits = packed_bytes(self.m, v).is_some();
        let held = if bits {
            quote!(__rae_s.#name.get(__rae_i) == ::core::option::Option::Some(true))
        } else {
            quote!(*slot)
        };
        let (before, taken) = if relation {
            (quote!(), quote!(if #held { #earlier }))
        } else {
            (earlier, quote!())
        };
        let store = if bits {
            quote! {
                if let ::core::option::Option::Some(__rae_i) = State::#index(#(#pnames),*) {
                    #taken
                    __rae_s.#name.replace(__rae_i, #stored);
                }
            }
        } else {
            quote! {
                if let ::core::option::Option::Some(slot) = State::#index(#(#pnames),*).and_then(|i| __rae_s.#name.get_mut(i)) {
                    #taken
                    *slot = #stored;
                }
            }
        };
        (before, store)
    }
}

impl Gen<'_> {
    /// `build`'s check that a rigid function without a default is given for every active
    /// argument tuple: the first one missing is named.
    fn given_complete(&self, v: &crate::analyse::Var) -> TokenStream {
        let what = v.name.to_string();
        let variant = camel(&v.name);
        // Generated names: a parameter could be named like `s` or `given`.
        let pnames: Vec<Ident> = v
            .params
            .iter()
            .map(|p| format_ident!("__rae_x_{}", p.name))
            .collect();
        let fields: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
        let hnames: Vec<Ident> = fields
            .iter()
            .map(|p| format_ident!("__rae_h_{}", p))
            .collect();
        let ptypes: Vec<&Ident> = v
            .params
            .iter()
            .map(|p| &self.m.types[self.m.single_type(&p.ty).unwrap_or(0)].name)
            .collect();
        let shown: Vec<TokenStream> = (0..4)
            .map(|k| match pnames.get(k) {
                Some(p) => quote!(#p),
                None => quote!(Obj::NIL),
            })
            .collect();
        let mut check = quote! {
            if true #(&& #ptypes::live(&__rae_s, #pnames))* && !__rae_given.iter().any(|__rae_h| ::core::matches!(*__rae_h, Given::#variant { #(#fields: #hnames,)* .. } if true #(&& #hnames == #pnames)*)) {
                return ::core::result::Result::Err(BuildError::Missing { rigid: #what, args: [#(#shown),*] });
            }
        };
        for (p, t) in pnames.iter().zip(&ptypes).rev() {
            check = quote!(for #p in #t::iter() { #check });
        }
        check
    }
}

/// `BuildError` and its `Display`: why `State::build` refused a problem.
fn build_error() -> TokenStream {
    quote! {
            /// Why [`State::build`] refused a problem.
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            #[non_exhaustive]
            pub enum BuildError {
                /// A count past the type's capacity.
                Count {
                    /// The object type.
                    ty: &'static str,
                    /// The count asked for.
                    count: usize,
                    /// The type's capacity.
                    capacity: usize,
                },
                /// An entry names an object that is not an active object of its parameter's type.
                Object {
                    /// The rigid declaration.
                    rigid: &'static str,
                    /// The object.
                    object: Obj,
                },
                /// An entry is given twice (for a function, with the same arguments).
                Twice {
                    /// The rigid declaration.
                    rigid: &'static str,
                    /// Where the first entry is in `given`.
                    first: usize,
                    /// Where it is given again.
                    again: usize,
                },
                /// A function declared without a default is not given for these arguments.
                Missing {
                    /// The rigid declaration.
                    rigid: &'static str,
                    /// The first arguments missing, `Obj::NIL` past the declaration's arity
                    /// (and past the fourth).
                    args: [Obj; 4],
                },
                /// An entry's value is outside the declared range, or an object not active.
                Value {
                    /// The rigid declaration.
                    rigid: &'static str,
                    /// The value, as an integer (an object by its number).
                    value: i32,
                },
            }

            impl ::core::fmt::Display for BuildError {
                fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    match *self {
                        BuildError::Count { ty, count, capacity } => ::core::write!(f, "{} objects of `{}`, past its capacity of {}", count, ty, capacity),
                        BuildError::Object { rigid, object } => ::core::write!(f, "`{}` is given for `{}`, which is no active object of its parameter's type", rigid, object),
                        BuildError::Value { rigid, value } => ::core::write!(f, "`{}` is given the value {}, outside its range", rigid, value),
                        BuildError::Twice { rigid, first, again } => ::core::write!(f, "`{}` is given the same entry twice: entries {} and {}", rigid, first, again),
                        BuildError::Missing { rigid, args } => {
                            ::core::write!(f, "`{}` has no default and is not given for (", rigid)?;
                            let mut sep = "";
                            for a in args.iter().filter(|a| **a != Obj::NIL) {
                                ::core::write!(f, "{}{}", sep, a)?;
                                sep = ", ";
                            }
                            ::core::write!(f, ")")
                        }
                    }
                }
            }
    }
}

/// `Location` → `location`, `DockArea` → `dock_area`: a field named after a type.
fn snake(name: &str) -> String {
    let mut out = String::new();
    for (k, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if k > 0 {
                out.push('_');
            }
            out.push(c.to_ascii_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

/// `a, b, c`.
fn join(names: &[&Ident]) -> String {
    names
        .iter()
        .map(|p| p.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
/// With `max_state_bytes = N`: a compile-time check of the state's size, at the state variable
/// that takes the most room (counted as the macro lays it out), where shrinking helps most.
pub(super) fn state_budget(m: &Model, budget: &Budget) -> Option<syn::ItemConst> {
    let limit = budget.state_bytes?;
    let span = m
        .vars
        .iter()
        .max_by_key(|v| var_bytes(m, v))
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

/// A state above this many bytes is a cost the author should see: a test thread's stack is
/// 2 MiB, the main thread's 8 MiB, and an engine built at run time (`Rae::new(State::default())`)
/// may pass its state through the stack more than once; a microcontroller has far less RAM.
const LARGE_STATE: u64 = 256 * 1024;

/// A note at the state variable that takes the most room, when the state is large: its size in
/// bytes, which nothing else shows before the program dies of a stack overflow.
pub fn size_warnings(m: &Model) -> Vec<crate::error::Warning> {
    let sizes: Vec<(u64, u64)> = m
        .vars
        .iter()
        .map(|v| (cells(m, v), var_bytes(m, v)))
        .collect();
    let total: u64 = sizes
        .iter()
        .map(|(_, b)| b)
        .fold(0, |a, b| a.saturating_add(*b));
    let widest = sizes.iter().enumerate().max_by_key(|(_, (_, b))| *b);
    let Some((k, (cells, bytes))) = widest.filter(|_| total > LARGE_STATE) else {
        return Vec::new();
    };
    let v = &m.vars[k];
    let each = if packed_bytes(m, v).is_some() {
        "1 bit".to_string()
    } else {
        format!("{} byte(s)", storage_bytes(m, &v.storage))
    };
    let shape: Vec<String> = v
        .params
        .iter()
        .map(|p| param_size(m, &p.ty).to_string())
        .collect();
    vec![crate::error::Warning {
        span: v.name.span(),
        item: "state_that_is_large",
        note: format!(
            "the state takes about {total} bytes, `{}` alone {bytes} ({} = {cells} cells of {each}): an engine or planner built at run time holds it on the stack (a test thread has 2 MiB, the main thread 8 MiB) and a microcontroller cannot hold it; build the engine in a `static` (`Rae::new` is `const`), shrink the parameters' types, or set `max_state_bytes` in the attribute to make the size a checked budget",
            v.name,
            shape.join(" × "),
        ),
    }]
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

/// A `bool` variable of more cells than this is stored as bits ([`rae_core::Bits`]): below it,
/// a byte per cell saves code (a read is one load, which a controller's flash pays for at every
/// read) where bits would save at most 56 bytes.
const PACKED_ABOVE: u64 = 64;

/// How many cells variable `v` has: the product of its parameters' sizes.
fn cells(m: &Model, v: &crate::analyse::Var) -> u64 {
    v.params
        .iter()
        .map(|p| param_size(m, &p.ty))
        .fold(1, u64::saturating_mul)
}

/// The bytes of `v`'s [`rae_core::Bits`] when it is stored as bits: a `bool` of more than
/// [`PACKED_ABOVE`] cells.
pub(super) fn packed_bytes(m: &Model, v: &crate::analyse::Var) -> Option<u64> {
    let n = cells(m, v);
    (matches!(v.storage, Storage::Bool) && n > PACKED_ABOVE).then(|| n.div_ceil(8))
}

/// The bytes variable `v` takes in the state, as laid out.
fn var_bytes(m: &Model, v: &crate::analyse::Var) -> u64 {
    packed_bytes(m, v).unwrap_or_else(|| cells(m, v).saturating_mul(storage_bytes(m, &v.storage)))
}

/// The bytes one stored value takes.
pub(super) fn storage_bytes(m: &Model, s: &Storage) -> u64 {
    match s {
        Storage::Bool => 1,
        Storage::Int(i) => i.bytes() as u64,
        Storage::Obj if m.max_object() < 255 => 1,
        Storage::Obj => 2,
    }
}

/// `match x { arms }`, or `match empty {}` when a domain has no arms (no variable to assign):
/// the uninhabited `Fact`, dereferenced, needs no arm.
fn match_arms(x: TokenStream, empty: TokenStream, arms: &[TokenStream]) -> TokenStream {
    if arms.is_empty() {
        quote!(match #empty {})
    } else {
        quote!(match #x { #(#arms)* })
    }
}

#[cfg(test)]
mod tests {
    use quote::{quote, ToTokens};

    /// The generated module of `tokens`, as text.
    fn generated(tokens: proc_macro2::TokenStream) -> String {
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered: Vec<_> = (0..m.methods.len())
            .map(|k| crate::lower::lower(&m, k, &mut errors))
            .collect();
        let models: Vec<_> = (0..m.commands.len())
            .map(|k| crate::lower::lower_model(&m, k, &mut errors))
            .collect();
        let costs: Vec<_> = (0..m.commands.len())
            .map(|k| crate::lower::lower_cost(&m, k, &mut errors))
            .collect();
        let goals: Vec<_> = (0..m.tasks.len())
            .map(|k| crate::lower::lower_goal(&m, k, &mut errors))
            .collect();
        assert!(errors.is_empty());
        let figures = crate::bounds::bounds(&m, &lowered);
        let budget = crate::bounds::Budget::default();
        super::super::generate(
            &d,
            &m,
            &lowered,
            super::super::Commands {
                models: &models,
                costs: &costs,
            },
            &goals,
            &figures,
            &budget,
        )
        .into_token_stream()
        .to_string()
    }

    #[test]
    fn a_capacity_bounds_the_scan_and_the_copy_and_a_given_function_has_no_fact() {
        let text = generated(quote! { mod d {
            state! {
                type Robot = { r1 };
                type Place = ..=8;
                at(r: Robot) -> Option<Place> = nil;
                rigid dist(a: Place, b: Place) -> u8 in 0..=9;
            }
            action! { go(r: Robot, p: Place) eff { at(r) = p; } }
            task! { visit(r: Robot); }
            method! { m(r: Robot, p: Place) for visit(r) pre: dist(p, p) == 0 { go(r, p) } }
        } });
        // The scan of `m` loops over the active places only.
        assert!(
            text.contains(".. Place :: count (__rae_s) as u32"),
            "{text}"
        );
        // A custom `Clone` whose `clone_from` copies the active rows of `dist`.
        assert!(
            text.contains("fn clone_from (& mut self , source : & Self)"),
            "{text}"
        );
        assert!(text.contains("Place :: count (self) . max (Place :: count (source))"));
        // `dist` is given, not a fact: `Given::Dist` exists, `Fact::Dist` does not.
        assert!(text.contains("Dist { # [doc = \"Parameter `a`.\"] a : Obj"));
        assert!(!text.contains("Fact :: Dist"));
        assert!(text.contains("pub fn build (counts : Counts , given : & [Given])"));
    }

    #[test]
    fn without_capacity_types_the_state_keeps_the_derived_clone() {
        let text = generated(quote! { mod d {
            state! { type Robot = { r1 }; on(r: Robot) -> bool = false; }
        } });
        assert!(text.contains("# [derive (Clone)]"), "{text}");
        assert!(!text.contains("fn clone_from"));
    }
}
