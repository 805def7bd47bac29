//! Stage 4: the model and the lowered bodies into Rust items.
//!
//! Everything generated names its dependencies by full path: `::core::...`, and the engine's
//! core through `__rae_core::...`, one alias at the top of the module for the path the user's
//! crate knows the core by ([`core_path`]): `::rae_core` where it depends on `rae-core`, `::rae`
//! where it depends on the facade alone.
//! Items the author declared carry the author's doc comments and are spanned on the author's
//! names, so `missing_docs` and type errors point at the declaration.

use crate::analyse::{Const, IntKind, Model, ParamInfo, Storage, Ty};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

mod codec;
mod domain;
mod expr;
mod functions;
mod kept;
mod methods;
mod models;
mod reserves;
mod scan;
mod signatures;
mod state;
mod types;
mod warnings;

pub use domain::{generate, Commands};
pub use methods::frame_warnings;
pub use state::size_warnings;
pub use warnings::warnings;

/// The path to the engine's core from the crate being compiled, read from its Cargo.toml:
/// `rae-core` itself where it is a dependency (the project's own domains), else the `rae`
/// facade, which re-exports the core at its root; each under the name the crate gave it.
/// Where neither is found (no manifest to read), `::rae_core`, so rustc's error names the crate
/// that is missing.
pub fn core_path() -> TokenStream {
    use proc_macro_crate::{crate_name, FoundCrate};
    let found = crate_name("rae-core").or_else(|_| crate_name("rae"));
    match found {
        Ok(FoundCrate::Name(name)) => {
            let name = Ident::new(&name, proc_macro2::Span::call_site());
            quote!(::#name)
        }
        // Only the core and the facade name themselves, and neither declares a domain.
        Ok(FoundCrate::Itself) => quote!(crate),
        Err(_) => quote!(::rae_core),
    }
}

/// `move_to` → `MoveTo`.
fn camel(name: &Ident) -> Ident {
    let mut out = String::new();
    for part in name.to_string().split('_') {
        let mut chars = part.chars();
        if let Some(c) = chars.next() {
            out.extend(c.to_uppercase());
            out.push_str(chars.as_str());
        }
    }
    Ident::new(&out, name.span())
}

/// A variant on the wire: its name and its fields `(name, storage, range, wide)`; a wide field
/// (a fact's value) is sent as is and checked when applied, not when decoded.
type WireVariant = (Ident, Vec<(Ident, Storage, Ty, bool)>);

/// Generated items in syn's types: each family hands back the items it made, not loose tokens.
/// The tokens are our own, so they always parse; should one not, the error is the macro's.
fn items(tokens: TokenStream) -> Vec<syn::Item> {
    let file: syn::File = syn::parse_quote!(#tokens);
    file.items
}

fn doc(text: &str) -> TokenStream {
    quote!(#[doc = #text])
}

struct Gen<'m> {
    m: &'m Model,
    /// How an object number is stored.
    repr: IntKind,
    /// The quantifiers of the bodies whose witnesses are kept in the state.
    conds: Vec<kept::KeptCond>,
}

/// How an expression reacts to a value it cannot use: in a body the method fails, in a
/// precondition the instance is not applicable.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// A method body: the method fails.
    Body,
    /// A method's precondition: the instance is not applicable.
    Pre,
    /// A command model's precondition: it does not hold.
    ModelPre,
    /// A command model's effects: the model fails with the range error.
    ModelEff,
    /// A command's cost expression: the least cost, 1.
    Cost,
    /// A recursive derived function's loop: the call has no value.
    Function,
}

/// Where an expression is generated: its mode and the names of its parameters and locals
/// (fields of `self` in a frame, plain bindings in a command model).
#[derive(Clone, Copy)]
struct Ctx<'a> {
    mode: Mode,
    params: &'a [Ident],
    locals: &'a [Ident],
    in_self: bool,
    /// Kept functions are called by their loops, not read from the state: in the scan an
    /// `if exists` runs where its witnesses are not kept current (or the first has no value),
    /// where a kept value would be stale or cost a test per object for nothing.
    loops: bool,
}

impl Gen<'_> {
    fn obj(&self, id: u32) -> TokenStream {
        let lit = Literal::u32_unsuffixed(id);
        quote!(Obj(#lit))
    }

    fn storage(&self, s: &Storage) -> TokenStream {
        match s {
            Storage::Obj => quote!(Obj),
            Storage::Bool => quote!(bool),
            Storage::Int(i) => quote!(#i),
        }
    }

    /// The wide type an expression of `ty` evaluates to.
    fn wide(&self, ty: &Ty) -> TokenStream {
        match ty {
            Ty::Obj(_) => quote!(Obj),
            Ty::Bool => quote!(bool),
            Ty::Int { .. } => quote!(i32),
        }
    }

    fn constant(&self, c: Const) -> TokenStream {
        match c {
            Const::Obj(id) => self.obj(id),
            Const::Bool(b) => quote!(#b),
            Const::Int(v) => {
                let v = Literal::i32_unsuffixed(v as i32);
                quote!(#v)
            }
        }
    }

    fn const_stored(&self, c: Const, s: &Storage) -> TokenStream {
        match (c, s) {
            (Const::Int(v), Storage::Int(i)) => {
                let v = Literal::i64_unsuffixed(v);
                quote!(#v as #i)
            }
            _ => self.constant(c),
        }
    }

    /// A test that `v` (wide) lies in `ty`.
    fn member(&self, ty: &Ty, v: &TokenStream) -> TokenStream {
        match ty {
            Ty::Bool => quote!(true),
            Ty::Int { lo, hi } => {
                let lo = Literal::i64_unsuffixed((*lo).max(i32::MIN as i64));
                let hi = Literal::i64_unsuffixed((*hi).min(i32::MAX as i64));
                quote!((#lo..=#hi).contains(&#v))
            }
            Ty::Obj(set) => {
                let mut pats = Vec::new();
                if set.nil {
                    pats.push(quote!(0));
                }
                for t in &set.types {
                    let (first, end) = self.m.type_range(*t);
                    let (a, b) = (
                        Literal::u32_unsuffixed(first),
                        Literal::u32_unsuffixed(end - 1),
                    );
                    pats.push(quote!(#a..=#b));
                }
                for s in &set.syms {
                    let s = Literal::u32_unsuffixed(*s);
                    pats.push(quote!(#s));
                }
                if pats.is_empty() {
                    quote!(false)
                } else {
                    quote!(matches!(#v.0, #(#pats)|*))
                }
            }
        }
    }

    fn fail_range(&self, ctx: Ctx, what: &str, value: TokenStream) -> TokenStream {
        match ctx.mode {
            Mode::Pre => quote!(return false),
            Mode::Cost => quote!(return 1),
            Mode::Function => quote!(return ::core::option::Option::None),
            Mode::ModelPre => {
                quote!(return ::core::result::Result::Err(__rae_core::ModelError::Precondition))
            }
            Mode::ModelEff => quote! {
                return ::core::result::Result::Err(__rae_core::ModelError::Range(__rae_core::RangeError {
                    what: #what,
                    value: #value,
                }))
            },
            Mode::Body => quote! {
                return __rae_core::Step::Fail(__rae_core::Failure::Range(__rae_core::RangeError {
                    what: #what,
                    value: #value,
                }))
            },
        }
    }

    fn as_i32(&self, ty: &Ty, v: TokenStream) -> TokenStream {
        match ty {
            Ty::Obj(_) => quote!(#v.0 as i32),
            Ty::Bool => quote!(#v as i32),
            Ty::Int { .. } => v,
        }
    }

    /// `index(a, b)`: the position of a tuple of objects in row-major order.
    fn index_fn(&self, name: &Ident, params: &[ParamInfo]) -> TokenStream {
        let args: Vec<Ident> = (0..params.len()).map(|k| format_ident!("a{}", k)).collect();
        let mut steps = Vec::new();
        for (a, p) in args.iter().zip(params) {
            let t = &self.m.types[self.m.single_type(&p.ty).unwrap_or(0)].name;
            steps.push(quote!(i = i * #t::COUNT + #t::index(#a)?;));
        }
        quote! {
            #[allow(unused_mut, clippy::identity_op, clippy::erasing_op)]
            fn #name(#(#args: Obj),*) -> ::core::option::Option<usize> {
                let mut i = 0usize;
                #(#steps)*
                ::core::option::Option::Some(i)
            }
        }
    }

    fn size(&self, params: &[ParamInfo]) -> usize {
        params
            .iter()
            .map(|p| {
                self.m
                    .single_type(&p.ty)
                    .map(|t| self.m.types[t].count as usize)
                    .unwrap_or(0)
            })
            .product()
    }

    fn fmt_call(&self, name: &str, fields: &[TokenStream]) -> TokenStream {
        let mut parts = vec![quote!(__rae_f.write_str(#name)?; __rae_f.write_str("(")?;)];
        for (k, field) in fields.iter().enumerate() {
            if k > 0 {
                parts.push(quote!(__rae_f.write_str(", ")?;));
            }
            parts.push(quote!(::core::fmt::Display::fmt(#field, __rae_f)?;));
        }
        parts.push(quote!(__rae_f.write_str(")")));
        quote!(#(#parts)*)
    }
}

#[cfg(test)]
mod tests {
    use quote::{quote, ToTokens};

    /// The generated module of a small domain, parsed back.
    fn module() -> syn::ItemMod {
        let tokens = quote! { mod d {
            state! {
                type Robot = { r1 };
                type Location = { l1, l2 };
                loc(r: Robot) -> Location = l1;
            }
            action! { move_to(r: Robot, l: Location) timeout 7; }
            task! { go(r: Robot); }
            method! { m(r: Robot, l: Location) for go(r) { move_to(r, l) } }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        let lowered = vec![crate::lower::lower(&m, 0, &mut errors)];
        let models = vec![crate::lower::lower_model(&m, 0, &mut errors)];
        let costs = vec![crate::lower::lower_cost(&m, 0, &mut errors)];
        let goals = vec![crate::lower::lower_goal(&m, 0, &mut errors)];
        assert!(errors.is_empty());
        let figures = crate::bounds::bounds(&m, &lowered);
        let budget = crate::bounds::Budget::default();
        let out = super::generate(
            &d,
            &m,
            &lowered,
            super::Commands {
                models: &models,
                costs: &costs,
            },
            &goals,
            &figures,
            &budget,
        );
        syn::parse2(out).unwrap()
    }

    #[test]
    fn the_domain_impl_carries_the_figures_and_the_timeout() {
        let module = module();
        let items = module.content.map(|(_, items)| items).unwrap_or_default();
        let domain_impl = items
            .iter()
            .find_map(|item| match item {
                syn::Item::Impl(i) if i.trait_.is_some() => {
                    let text = i.to_token_stream().to_string();
                    text.contains("__rae_core :: Domain for Domain")
                        .then_some(text)
                }
                _ => None,
            })
            .unwrap();
        assert!(
            domain_impl.contains("const MAX_INSTANCES : u32 = 2u32"),
            "{domain_impl}"
        );
        assert!(domain_impl.contains("fn timeout"), "{domain_impl}");
        assert!(domain_impl.contains("Some (7u32)"), "{domain_impl}");
        // One frame per method, named after it.
        assert!(items
            .iter()
            .any(|item| matches!(item, syn::Item::Struct(s) if s.ident == "M")));
    }
}
