//! Stage 4: the model and the lowered bodies into Rust items.
//!
//! Everything generated names its dependencies by full path (`::rae_core::...`, `::core::...`).
//! Items the author declared carry the author's doc comments and are spanned on the author's
//! names, so `missing_docs` and type errors point at the declaration.

use crate::analyse::{Const, Model, ParamInfo, SigKind, Storage, Ty};
use crate::lower::{ArithOp, CmpOp, EKind, Lowered, LoweredModel, TExpr, Term};
use crate::parse::Domain;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};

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

fn doc(text: &str) -> TokenStream {
    quote!(#[doc = #text])
}

struct Gen<'m> {
    m: &'m Model,
    repr: Ident,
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
}

/// Where an expression is generated: its mode and the names of its parameters and locals
/// (fields of `self` in a frame, plain bindings in a command model).
#[derive(Clone, Copy)]
struct Ctx<'a> {
    mode: Mode,
    params: &'a [Ident],
    locals: &'a [Ident],
    in_self: bool,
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
            Mode::ModelPre => {
                quote!(return ::core::result::Result::Err(::rae_core::ModelError::Precondition))
            }
            Mode::ModelEff => quote! {
                return ::core::result::Result::Err(::rae_core::ModelError::Range(::rae_core::RangeError {
                    what: #what,
                    value: #value,
                }))
            },
            Mode::Body => quote! {
                return ::rae_core::Step::Fail(::rae_core::Failure::Range(::rae_core::RangeError {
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

    fn expr(&self, e: &TExpr, ctx: Ctx) -> TokenStream {
        match &e.kind {
            EKind::Const(c) => self.constant(*c),
            EKind::Param(j) => {
                let name = &ctx.params[*j];
                let v = if ctx.in_self {
                    quote!(self.#name)
                } else {
                    quote!(#name)
                };
                match &e.ty {
                    Ty::Int { .. } => quote!((#v as i32)),
                    _ => v,
                }
            }
            EKind::Local(k) => {
                let name = &ctx.locals[*k];
                quote!(self.#name)
            }
            EKind::Bound(q) => {
                let name = format_ident!("__q{}", q);
                quote!(#name)
            }
            EKind::Read { var, args } => {
                let v = &self.m.vars[*var];
                let getter = &v.name;
                let what = v.name.to_string();
                let args: Vec<_> = args.iter().map(|a| self.expr(a, ctx)).collect();
                let fail = self.fail_range(ctx, &what, quote!(-1));
                let got = match v.ty {
                    Ty::Int { .. } => quote!(__v as i32),
                    _ => quote!(__v),
                };
                quote!(match s.#getter(#(#args),*) { ::core::option::Option::Some(__v) => #got, ::core::option::Option::None => { #fail } })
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
            EKind::Arith { op, a, b } => {
                let (a, b) = (self.expr(a, ctx), self.expr(b, ctx));
                let f = match op {
                    ArithOp::Add => quote!(checked_add),
                    ArithOp::Sub => quote!(checked_sub),
                };
                let overflow = match ctx.mode {
                    Mode::Pre => quote!(return false),
                    Mode::ModelPre => quote!(
                        return ::core::result::Result::Err(::rae_core::ModelError::Precondition)
                    ),
                    Mode::ModelEff => {
                        quote!(return ::core::result::Result::Err(::rae_core::ModelError::Overflow))
                    }
                    Mode::Body => {
                        quote!(return ::rae_core::Step::Fail(::rae_core::Failure::Overflow))
                    }
                };
                quote!(match i32::#f(#a, #b) { ::core::option::Option::Some(__v) => __v, ::core::option::Option::None => { #overflow } })
            }
            EKind::Quant {
                exists,
                bound,
                ty,
                body,
            } => {
                let q = format_ident!("__q{}", bound);
                let t = &self.m.types[*ty].name;
                let body = self.expr(body, ctx);
                if *exists {
                    quote!({ let mut __r = false; for #q in #t::iter() { if #body { __r = true; break; } } __r })
                } else {
                    quote!({ let mut __r = true; for #q in #t::iter() { if !#body { __r = false; break; } } __r })
                }
            }
            EKind::Narrow { inner, to, what } => {
                let v = self.expr(inner, ctx);
                let test = self.member(to, &quote!(__v));
                let fail = self.fail_range(ctx, what, self.as_i32(to, quote!(__v)));
                quote!({ let __v = #v; if !#test { #fail } __v })
            }
        }
    }

    /// `Enum::Variant { param: arg, ... }` for a call of `sig` with `args`.
    fn build(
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
    fn stored(&self, e: &TExpr, storage: &Storage, ctx: Ctx) -> TokenStream {
        let v = self.expr(e, ctx);
        match storage {
            Storage::Int(i) => quote!((#v) as #i),
            _ => v,
        }
    }

    fn type_items(&self) -> TokenStream {
        let repr = &self.repr;
        let mut out = TokenStream::new();
        let mut name_arms = Vec::new();
        for t in &self.m.types {
            let name = &t.name;
            let docs = &t.docs;
            let first = Literal::u32_unsuffixed(t.first);
            let count = Literal::usize_unsuffixed(t.count as usize);
            let last = Literal::u32_unsuffixed(t.first + t.count - 1);
            out.extend(quote_spanned! {name.span()=>
                #(#docs)*
                #[derive(Clone, Copy, Debug, PartialEq, Eq)]
                pub struct #name;
                #[allow(dead_code)]
                impl #name {
                    /// How many objects the type has.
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
                    /// The type's objects, in declaration order.
                    pub fn iter() -> impl ::core::iter::Iterator<Item = Obj> {
                        (0..Self::COUNT).map(|i| Obj(Self::FIRST + i as #repr))
                    }
                }
            });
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
        quote! {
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
        let mut parts = vec![quote!(f.write_str(#name)?; f.write_str("(")?;)];
        for (k, field) in fields.iter().enumerate() {
            if k > 0 {
                parts.push(quote!(f.write_str(", ")?;));
            }
            parts.push(quote!(::core::fmt::Display::fmt(#field, f)?;));
        }
        parts.push(quote!(f.write_str(")")));
        quote!(#(#parts)*)
    }

    /// How one field is written and read on the wire: (encode, decode into `name`, bytes).
    /// Decoding checks the value's range, so a wrong object or integer is refused.
    fn field_codec(
        &self,
        name: &Ident,
        storage: &Storage,
        ty: &Ty,
        wide: bool,
    ) -> (TokenStream, TokenStream, usize) {
        let repr = &self.repr;
        let repr_size = if repr == "u8" { 1 } else { 2 };
        match storage {
            Storage::Obj => {
                let test = self.member(ty, &quote!(#name));
                let check = if wide {
                    quote!()
                } else {
                    quote!(if !#test { return ::core::option::Option::None; })
                };
                (
                    quote!(__w.put(&#name.0.to_le_bytes())?;),
                    quote! {
                        let #name = Obj(#repr::from_le_bytes(__r.take(#repr_size)?.try_into().ok()?));
                        #check
                    },
                    repr_size,
                )
            }
            Storage::Bool => (
                quote!(__w.u8(*#name as u8)?;),
                quote!(let #name = match __r.u8()? { 0 => false, 1 => true, _ => return ::core::option::Option::None };),
                1,
            ),
            Storage::Int(i) if wide => {
                let _ = i;
                (
                    quote!(__w.put(&#name.to_le_bytes())?;),
                    quote!(let #name = i32::from_le_bytes(__r.take(4)?.try_into().ok()?);),
                    4,
                )
            }
            Storage::Int(i) => {
                let size = match i.to_string().as_str() {
                    "u8" | "i8" => 1,
                    "u16" | "i16" => 2,
                    _ => 4,
                };
                let test = self.member(ty, &quote!((#name as i32)));
                (
                    quote!(__w.put(&#name.to_le_bytes())?;),
                    quote! {
                        let #name = #i::from_le_bytes(__r.take(#size)?.try_into().ok()?);
                        if !#test { return ::core::option::Option::None; }
                    },
                    size,
                )
            }
        }
    }

    /// `Codec` for an enum whose variant `k` has the given fields.
    fn codec_impl(&self, ename: &Ident, variants: &[WireVariant]) -> TokenStream {
        let mut enc = Vec::new();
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
            enc.push(quote!(#ename::#v { #(#names),* } => { __w.u8(#tag)?; #(#e)* }));
            dec.push(quote!(#tag => { #(#d)* #ename::#v { #(#names),* } }));
        }
        let max = Literal::usize_unsuffixed(max);
        let enc_body = if enc.is_empty() {
            quote!(match *self {})
        } else {
            quote!(match self { #(#enc)* })
        };
        quote! {
            impl ::rae_core::wire::Codec for #ename {
                const MAX_SIZE: usize = #max;
                #[allow(unused_variables, unreachable_code)]
                fn encode(&self, __w: &mut ::rae_core::wire::Writer<'_>) -> ::core::result::Result<(), ::rae_core::wire::Full> {
                    #enc_body
                    ::core::result::Result::Ok(())
                }
                #[allow(unused_variables, unreachable_code)]
                fn decode(__r: &mut ::rae_core::wire::Reader<'_>) -> ::core::option::Option<Self> {
                    ::core::option::Option::Some(match __r.u8()? {
                        #(#dec)*
                        _ => return ::core::option::Option::None,
                    })
                }
            }
        }
    }

    fn state_items(&self) -> TokenStream {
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
            fact_variants.push(quote! {
                #vdoc
                #variant { #(#pdocs #pnames: Obj,)* /// The value assigned.
                    value: #wide }
            });
            let shown: Vec<TokenStream> = pnames.iter().map(|p| quote!(#p)).collect();
            let call = self.fmt_call(&name.to_string(), &shown);
            fact_fmt.push(quote!(Fact::#variant { #(#pnames,)* value } => { #call?; f.write_str(" = ")?; ::core::fmt::Display::fmt(value, f) }));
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
            apply.push(quote! {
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
            });
        }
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
        let fact_variants_codec: Vec<WireVariant> = self
            .m
            .vars
            .iter()
            .map(|v| {
                let mut fields: Vec<(Ident, Storage, Ty, bool)> = v
                    .params
                    .iter()
                    .map(|p| (p.name.clone(), p.storage.clone(), p.ty.clone(), false))
                    .collect();
                fields.push((
                    Ident::new("value", Span::call_site()),
                    v.storage.clone(),
                    v.ty.clone(),
                    true,
                ));
                (camel(&v.name), fields)
            })
            .collect();
        let fact_codec =
            self.codec_impl(&Ident::new("Fact", Span::call_site()), &fact_variants_codec);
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
        quote! {
            /// The state ξ: the value of every state variable.
            #[derive(Clone, Debug, PartialEq)]
            pub struct State { #(#fields,)* }
            impl ::core::default::Default for State {
                /// Every variable at its declared default.
                fn default() -> Self {
                    State { #(#defaults,)* }
                }
            }
            impl State {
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
        }
    }

    /// The enum of commands, or of tasks and events.
    fn sig_enum(
        &self,
        ename: &Ident,
        sigs: &[&crate::analyse::Signature],
        what: &str,
    ) -> TokenStream {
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
                        .map(|p| (p.name.clone(), p.storage.clone(), p.ty.clone(), false))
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
        quote! {
            #d
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub enum #ename { #(#variants,)* }
            impl ::core::fmt::Display for #ename {
                fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #body
                }
            }
            #codec
        }
    }

    fn method_items(&self, index: usize, l: &Lowered) -> (TokenStream, TokenStream) {
        let mi = &self.m.methods[index];
        let frame = camel(&mi.name);
        let repr = &self.repr;
        let docs = &mi.docs;
        let pfields: Vec<Ident> = mi.params.iter().map(|p| p.name.clone()).collect();
        let pstore: Vec<TokenStream> = mi.params.iter().map(|p| self.storage(&p.storage)).collect();
        let pdocs: Vec<TokenStream> = mi
            .params
            .iter()
            .map(|p| doc(&format!("Parameter `{}`.", p.name)))
            .collect();
        let lfields: Vec<Ident> = l
            .locals
            .iter()
            .enumerate()
            .map(|(k, x)| format_ident!("{}_l{}", x.name, k))
            .collect();
        let lstore: Vec<TokenStream> = l.locals.iter().map(|x| self.storage(&x.storage)).collect();
        let linit: Vec<TokenStream> = l
            .locals
            .iter()
            .map(|x| match x.storage {
                Storage::Obj => quote!(Obj::NIL),
                Storage::Bool => quote!(false),
                Storage::Int(_) => quote!(0),
            })
            .collect();
        let pc_ty = if l.blocks.len() <= 256 {
            quote!(u8)
        } else {
            quote!(u16)
        };

        // Instances: bound parameters come from the task, free ones from the instance number.
        let task = &self.m.tasks[mi.target];
        let targs: Vec<Ident> = (0..task.params.len())
            .map(|k| format_ident!("t{}", k))
            .collect();
        let tstore: Vec<TokenStream> = task
            .params
            .iter()
            .map(|p| self.storage(&p.storage))
            .collect();
        let mut inits = Vec::new();
        let mut id_terms = Vec::new();
        let sizes: Vec<u32> = mi
            .free
            .iter()
            .map(|j| match self.m.single_type(&mi.params[*j].ty) {
                Some(t) => self.m.types[t].count,
                None => 2,
            })
            .collect();
        for (j, p) in mi.params.iter().enumerate() {
            let f = &pfields[j];
            if let Some(k) = mi.bound.iter().position(|b| *b == j) {
                let t = &targs[k];
                let v = match &p.storage {
                    Storage::Int(i) => quote!(#t as #i),
                    _ => quote!(#t),
                };
                inits.push(quote!(#f: #v));
            } else {
                let pos = mi.free.iter().position(|x| *x == j).unwrap_or(0);
                let stride: u32 = sizes[pos + 1..].iter().product();
                let size = Literal::u16_unsuffixed(sizes[pos] as u16);
                let stride = Literal::u16_unsuffixed(stride as u16);
                match self.m.single_type(&p.ty) {
                    Some(t) => {
                        let tn = &self.m.types[t].name;
                        inits.push(quote!(#f: Obj(#tn::FIRST + ((k / #stride) % #size) as #repr)));
                        id_terms
                            .push(quote!(+ (#tn::index(self.#f).unwrap_or(0) as u16) * #stride));
                    }
                    None => {
                        inits.push(quote!(#f: (k / #stride) % #size == 1));
                        id_terms.push(quote!(+ (self.#f as u16) * #stride));
                    }
                }
            }
        }
        let offset = Literal::u16_unsuffixed(mi.offset as u16);
        let count = Literal::u16_unsuffixed(mi.count as u16);
        let body_ctx = Ctx {
            mode: Mode::Body,
            params: &pfields,
            locals: &lfields,
            in_self: true,
        };
        let pre_ctx = Ctx {
            mode: Mode::Pre,
            ..body_ctx
        };
        let pre = match &l.pre {
            Some(e) => self.expr(e, pre_ctx),
            None => quote!(true),
        };
        let has_stop = l.stop.is_some();
        let stop = match &l.stop {
            // A stop condition that cannot be evaluated does not stop the method.
            Some(e) => self.expr(e, pre_ctx),
            None => quote!(false),
        };

        // The coroutine: one match arm per block, each ending in its terminator. Concurrent
        // branches keep their own program counters, `branch_pcs`; `done_pc` is past every block.
        let branch_count = l
            .blocks
            .iter()
            .filter_map(|b| match &b.term {
                Term::Concurrent { branches, .. } => Some(branches.len()),
                _ => None,
            })
            .max()
            .unwrap_or(0);
        let done_pc = l.blocks.len();
        let done_lit = Literal::usize_unsuffixed(done_pc);
        let mut arms = Vec::new();
        for (b, block) in l.blocks.iter().enumerate() {
            let pc = Literal::usize_unsuffixed(b);
            let ops: Vec<TokenStream> = block
                .ops
                .iter()
                .map(|(k, e)| {
                    let f = &lfields[*k];
                    let v = self.expr(e, body_ctx);
                    quote!(self.#f = #v;)
                })
                .collect();
            let goto = |n: usize| {
                let n = Literal::usize_unsuffixed(n);
                quote!(self.pc = #n;)
            };
            let term = match &block.term {
                Term::Goto(n) => goto(*n),
                Term::If { cond, then, els } => {
                    let c = self.expr(cond, body_ctx);
                    let (t, e) = (
                        Literal::usize_unsuffixed(*then),
                        Literal::usize_unsuffixed(*els),
                    );
                    quote!(self.pc = if #c { #t } else { #e };)
                }
                Term::IfExists {
                    local,
                    ty,
                    cond,
                    then,
                    els,
                } => {
                    let f = &lfields[*local];
                    let tn = &self.m.types[*ty].name;
                    let c = self.expr(cond, body_ctx);
                    let (t, e) = (
                        Literal::usize_unsuffixed(*then),
                        Literal::usize_unsuffixed(*els),
                    );
                    quote! {
                        let mut __found = false;
                        for __o in #tn::iter() {
                            self.#f = __o;
                            if #c { __found = true; break; }
                        }
                        self.pc = if __found { #t } else { #e };
                    }
                }
                Term::Assign {
                    var,
                    args,
                    value,
                    next,
                } => {
                    let v = &self.m.vars[*var];
                    let variant = camel(&v.name);
                    let pn: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
                    let av: Vec<TokenStream> =
                        args.iter().map(|a| self.expr(a, body_ctx)).collect();
                    let val = self.expr(value, body_ctx);
                    let g = goto(*next);
                    quote! {
                        let __fact = Fact::#variant { #(#pn: #av,)* value: #val };
                        #g
                        return ::rae_core::Step::Assign(__fact);
                    }
                }
                Term::Command { cmd, args, next } => {
                    let built = self.build(quote!(Command), &self.m.commands[*cmd], args, body_ctx);
                    let g = goto(*next);
                    quote! {
                        let __command = #built;
                        #g
                        return ::rae_core::Step::Command(__command);
                    }
                }
                Term::Task { task, args, next } => {
                    let built = self.build(quote!(Task), &self.m.tasks[*task], args, body_ctx);
                    let g = goto(*next);
                    quote! {
                        let __task = #built;
                        #g
                        return ::rae_core::Step::Task(__task);
                    }
                }
                Term::Concurrent { branches, next } => {
                    let n = branches.len() as u8;
                    let starts = branches.iter().map(|b| Literal::usize_unsuffixed(*b));
                    let rest =
                        (branches.len()..branch_count).map(|_| Literal::usize_unsuffixed(done_pc));
                    let g = goto(*next);
                    quote! {
                        self.branch_pcs = [#(#starts,)* #(#rest,)*];
                        #g
                        return ::rae_core::Step::Concurrent(#n);
                    }
                }
                Term::Suspend { next } => {
                    let g = goto(*next);
                    quote!(#g return ::rae_core::Step::Suspend;)
                }
                Term::WaitUntil { cond, next } => {
                    let c = self.expr(cond, body_ctx);
                    let g = goto(*next);
                    quote!(if #c { #g } else { return ::rae_core::Step::Wait; })
                }
                Term::Fail => quote!(return ::rae_core::Step::Fail(::rae_core::Failure::Fail);),
                Term::Done => quote!(return ::rae_core::Step::Done;),
            };
            arms.push(quote!(#pc => { #(#ops)* #term }));
        }

        let task_variant = camel(&task.name);
        let task_fields: Vec<&Ident> = task.params.iter().map(|p| &p.name).collect();
        let task_values: Vec<TokenStream> = mi
            .bound
            .iter()
            .zip(&task.params)
            .map(|(j, tp)| {
                let f = &pfields[*j];
                match &tp.storage {
                    Storage::Int(i) => quote!(self.#f as #i),
                    _ => quote!(self.#f),
                }
            })
            .collect();
        let shown: Vec<TokenStream> = pfields.iter().map(|f| quote!(&self.#f)).collect();
        let fmt = self.fmt_call(&mi.name.to_string(), &shown);

        let header = quote_spanned! {mi.name.span()=>
            #(#docs)*
            #[derive(Clone, Debug, PartialEq)]
            pub struct
        };
        let item = quote! {
            #header #frame {
                #(#pdocs pub #pfields: #pstore,)*
                #(#lfields: #lstore,)*
                pc: #pc_ty,
                branch_pcs: [#pc_ty; #branch_count],
            }
            #[allow(unused_variables, unused_mut, unreachable_code, clippy::all)]
            impl #frame {
                const OFFSET: u16 = #offset;
                const COUNT: u16 = #count;

                fn pre(&self, s: &State) -> bool {
                    #pre
                }

                fn stopped(&self, s: &State) -> bool {
                    #stop
                }

                const HAS_STOP: bool = #has_stop;

                fn scan(s: &State, from: u16, #(#targs: #tstore),*) -> ::core::option::Option<(::rae_core::InstanceId, Method)> {
                    let mut k = from.saturating_sub(Self::OFFSET);
                    while k < Self::COUNT {
                        let frame = #frame { #(#inits,)* #(#lfields: #linit,)* pc: 0, branch_pcs: [#done_lit; #branch_count] };
                        if frame.pre(s) {
                            return ::core::option::Option::Some((::rae_core::InstanceId(Self::OFFSET + k), Method::#frame(frame)));
                        }
                        k += 1;
                    }
                    ::core::option::Option::None
                }

                fn instance(&self) -> ::rae_core::InstanceId {
                    ::rae_core::InstanceId(Self::OFFSET #(#id_terms)*)
                }

                fn task(&self) -> Task {
                    Task::#task_variant { #(#task_fields: #task_values,)* }
                }

                fn resume(&mut self, s: &State) -> ::rae_core::Step<Domain> {
                    loop {
                        match self.pc {
                            #(#arms)*
                            _ => return ::rae_core::Step::Done,
                        }
                    }
                }

                /// Runs branch `branch` (1-based) of the open `concurrent!`, or the body for 0.
                fn resume_branch(&mut self, branch: u8, s: &State) -> ::rae_core::Step<Domain> {
                    let Some(k) = (branch as usize).checked_sub(1) else {
                        return self.resume(s);
                    };
                    let ::core::option::Option::Some(&pc) = self.branch_pcs.get(k) else {
                        return ::rae_core::Step::Done;
                    };
                    let main = ::core::mem::replace(&mut self.pc, pc);
                    let step = self.resume(s);
                    if let ::core::option::Option::Some(slot) = self.branch_pcs.get_mut(k) {
                        *slot = self.pc;
                    }
                    self.pc = main;
                    step
                }
            }
            impl ::core::fmt::Display for #frame {
                fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                    #fmt
                }
            }
        };
        let variant = quote!(#(#docs)* #frame(#frame));
        (item, variant)
    }
}

impl Gen<'_> {
    /// `__model(command, s, emit)`: the descriptive models of the commands.
    fn models(&self, models: &[Option<LoweredModel>]) -> TokenStream {
        let mut arms = Vec::new();
        for (c, (sig, model)) in self.m.commands.iter().zip(models).enumerate() {
            let _ = c;
            let variant = camel(&sig.name);
            let names: Vec<Ident> = sig.params.iter().map(|p| p.name.clone()).collect();
            let Some(model) = model else {
                arms.push(quote!(Command::#variant { .. } => ::core::result::Result::Err(::rae_core::ModelError::NoModel)));
                continue;
            };
            let pre_ctx = Ctx {
                mode: Mode::ModelPre,
                params: &names,
                locals: &[],
                in_self: false,
            };
            let eff_ctx = Ctx {
                mode: Mode::ModelEff,
                ..pre_ctx
            };
            let pre = match &model.pre {
                Some(e) => {
                    let t = self.expr(e, pre_ctx);
                    quote!(if !#t { return ::core::result::Result::Err(::rae_core::ModelError::Precondition); })
                }
                None => quote!(),
            };
            let mut lets = Vec::new();
            let mut emits = Vec::new();
            for (k, (var, args, value)) in model.effects.iter().enumerate() {
                let v = &self.m.vars[*var];
                let fv = camel(&v.name);
                let pn: Vec<&Ident> = v.params.iter().map(|p| &p.name).collect();
                let av: Vec<TokenStream> = args.iter().map(|a| self.expr(a, eff_ctx)).collect();
                let val = self.expr(value, eff_ctx);
                let e = format_ident!("__e{}", k);
                lets.push(quote!(let #e = Fact::#fv { #(#pn: #av,)* value: #val };));
                emits.push(quote!(emit(#e);));
            }
            arms.push(quote!(Command::#variant { #(#names),* } => { #pre #(#lets)* #(#emits)* ::core::result::Result::Ok(()) }));
        }
        let body = if arms.is_empty() {
            quote!(match *command {})
        } else {
            quote!(match *command { #(#arms,)* })
        };
        quote! {
            #[allow(unused_variables, unreachable_code, clippy::all)]
            fn __model(command: &Command, s: &State, emit: &mut dyn FnMut(Fact)) -> ::core::result::Result<(), ::rae_core::ModelError> {
                #body
            }
        }
    }
}

/// Generates the module.
pub fn generate(
    d: &Domain,
    m: &Model,
    lowered: &[Lowered],
    models: &[Option<LoweredModel>],
    goals: &[Option<TExpr>],
    min_depth: usize,
) -> TokenStream {
    let repr = Ident::new(
        if m.max_object() < 255 { "u8" } else { "u16" },
        Span::call_site(),
    );
    let g = Gen { m, repr };
    let attrs = &d.attrs;
    let vis = &d.vis;
    let ident = &d.ident;
    let items = &d.items;
    let name = ident.to_string();
    let hash = m.hash;

    let types = g.type_items();
    let state = g.state_items();
    let commands: Vec<_> = m.commands.iter().collect();
    let tasks: Vec<_> = m.tasks.iter().collect();
    let model_fn = g.models(models);
    let max_effects = models
        .iter()
        .flatten()
        .map(|m| m.effects.len())
        .max()
        .unwrap_or(0);
    let command_enum = g.sig_enum(
        &Ident::new("Command", Span::call_site()),
        &commands,
        "A command to the execution platform.",
    );
    let task_enum = g.sig_enum(
        &Ident::new("Task", Span::call_site()),
        &tasks,
        "A task or an event.",
    );

    let mut frames = Vec::new();
    let mut variants = Vec::new();
    let mut names = Vec::new();
    for (k, l) in lowered.iter().enumerate() {
        let (item, variant) = g.method_items(k, l);
        frames.push(item);
        variants.push(variant);
        names.push(camel(&m.methods[k].name));
    }
    let method_match = |call: TokenStream| {
        if names.is_empty() {
            quote!(match *self {})
        } else {
            quote!(match self { #(Method::#names(f) => f.#call,)* })
        }
    };
    let resume = method_match(quote!(resume(s)));
    let resume_branch = method_match(quote!(resume_branch(branch, s)));
    let stopped = method_match(quote!(stopped(s)));
    let has_stop = if names.is_empty() {
        quote!(match *self {})
    } else {
        quote!(match self { #(Method::#names(_) => #names::HAS_STOP,)* })
    };
    let task_of = method_match(quote!(task()));
    let instance = method_match(quote!(instance()));
    let fmt = if names.is_empty() {
        quote!(match *self {})
    } else {
        quote!(match self { #(Method::#names(x) => ::core::fmt::Display::fmt(x, f),)* })
    };

    // Instances: per task, its methods in declaration order.
    let mut instance_arms = Vec::new();
    let mut kind_arms = Vec::new();
    let mut holds_arms = Vec::new();
    let mut priority_arms = Vec::new();
    let mut external_arms = Vec::new();
    for (t, sig) in m.tasks.iter().enumerate() {
        let variant = camel(&sig.name);
        let fields: Vec<&Ident> = sig.params.iter().map(|p| &p.name).collect();
        let scans: Vec<TokenStream> = m
            .methods
            .iter()
            .filter(|mi| mi.target == t)
            .map(|mi| {
                let frame = camel(&mi.name);
                quote! {
                    if let ::core::option::Option::Some(found) = #frame::scan(state, from, #(#fields),*) {
                        return ::core::option::Option::Some(found);
                    }
                }
            })
            .collect();
        instance_arms.push(
            quote!(Task::#variant { #(#fields),* } => { #(#scans)* ::core::option::Option::None }),
        );
        let kind = match sig.kind {
            SigKind::Event => quote!(Event),
            SigKind::Goal => quote!(Goal),
            _ => quote!(Task),
        };
        if let Some(cond) = &goals[t] {
            let names: Vec<Ident> = sig.params.iter().map(|p| p.name.clone()).collect();
            let ctx = Ctx {
                mode: Mode::Pre,
                params: &names,
                locals: &[],
                in_self: false,
            };
            let c = g.expr(cond, ctx);
            holds_arms.push(quote!(Task::#variant { #(#fields),* } => #c));
        }
        kind_arms.push(quote!(Task::#variant { .. } => ::rae_core::Kind::#kind));
        let priority = sig.priority;
        priority_arms.push(quote!(Task::#variant { .. } => #priority));
        let external = sig.external;
        external_arms.push(quote!(Task::#variant { .. } => #external));
    }
    // A domain that marks nothing external keeps the trait's answer: everything is accepted.
    let external_fn = m.tasks.iter().any(|t| t.external).then(|| {
        quote! {
            fn external(task: &Task) -> bool {
                match *task { #(#external_arms,)* }
            }
        }
    });
    let instance_body = if instance_arms.is_empty() {
        quote!(match *task {})
    } else {
        quote!(match *task { #(#instance_arms)* })
    };
    let kind_body = if kind_arms.is_empty() {
        quote!(match *task {})
    } else {
        quote!(match task { #(#kind_arms,)* })
    };

    quote! {
        #(#attrs)*
        #vis mod #ident {
            #(#items)*

            #types
            #state
            #command_enum
            #model_fn
            #task_enum
            #(#frames)*

            /// A method instance, with its coroutine frame.
            #[derive(Clone, Debug, PartialEq)]
            pub enum Method { #(#variants,)* }

            impl ::rae_core::Coroutine<Domain> for Method {
                fn resume(&mut self, s: &State) -> ::rae_core::Step<Domain> { #resume }
                fn resume_branch(&mut self, branch: u8, s: &State) -> ::rae_core::Step<Domain> { #resume_branch }
                fn stopped(&self, s: &State) -> bool { #stopped }
                fn has_stop(&self) -> bool { #has_stop }
                fn task(&self) -> Task { #task_of }
                fn instance(&self) -> ::rae_core::InstanceId { #instance }
            }

            impl ::core::fmt::Display for Method {
                fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result { #fmt }
            }

            /// The domain, as the engine sees it.
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct Domain;

            impl ::rae_core::Domain for Domain {
                const NAME: &'static str = #name;
                const HASH: u32 = #hash;
                const MIN_DEPTH: usize = #min_depth;
                const MAX_EFFECTS: usize = #max_effects;
                type State = State;
                type Task = Task;
                type Command = Command;
                type Fact = Fact;
                type Method = Method;

                fn kind(task: &Task) -> ::rae_core::Kind { #kind_body }

                #external_fn

                #[allow(unreachable_code)]
                fn priority(task: &Task) -> u8 {
                    match *task {
                        #(#priority_arms,)*
                    }
                }

                #[allow(unused_variables, unreachable_code, clippy::all)]
                fn holds(task: &Task, s: &State) -> bool {
                    match *task {
                        #(#holds_arms,)*
                        #[allow(unreachable_patterns)]
                        _ => false,
                    }
                }

                #[allow(unused_variables)]
                fn next_instance(task: &Task, state: &State, from: u16) -> ::core::option::Option<(::rae_core::InstanceId, Method)> {
                    #instance_body
                }

                fn model(command: &Command, state: &State, emit: &mut dyn FnMut(Fact)) -> ::core::result::Result<(), ::rae_core::ModelError> {
                    __model(command, state, emit)
                }

                fn apply(state: &mut State, fact: &Fact) -> ::core::result::Result<(), ::rae_core::RangeError> {
                    __apply(state, fact)
                }
            }
        }
    }
}
