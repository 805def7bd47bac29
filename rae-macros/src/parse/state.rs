//! `state!`: object types, ranges, state variables and rigid relations.

use super::*;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{braced, parenthesized, token, Attribute, Ident, LitInt, Token};

pub(super) fn state_items(input: ParseStream) -> syn::Result<StateItems> {
    let (mut types, mut vars, mut rigids) = (Vec::new(), Vec::new(), Vec::new());
    while !input.is_empty() {
        let docs = input.call(Attribute::parse_outer)?;
        if input.peek(Token![type]) {
            types.push(type_decl(input, docs)?);
        } else if input.peek(Ident)
            && input.peek2(Ident)
            && input.fork().parse::<Ident>()? == "rigid"
        {
            match rigid_decl(input, docs)? {
                Rigid::Fixed(r) => rigids.push(r),
                Rigid::Given(v) => vars.push(*v),
            }
        } else if input.peek(Ident) {
            vars.push(var_decl(input, docs, None)?);
        } else {
            return Err(input.error(
                "expected `type Name = ...;`, `rigid name(...) = {...};` or a state variable `name(...) -> range;`",
            ));
        }
    }
    Ok((types, vars, rigids))
}

/// `type Name = { a, b };` or `type Name = 100;`, after its docs.
fn type_decl(input: ParseStream, docs: Vec<Attribute>) -> syn::Result<TypeDecl> {
    input.parse::<Token![type]>()?;
    let name: Ident = input.parse()?;
    input.parse::<Token![=]>()?;
    let objects = if input.peek(token::Brace) {
        let inner;
        braced!(inner in input);
        let names = Punctuated::<Ident, Token![,]>::parse_terminated(&inner)?;
        Objects::Named(names.into_iter().collect())
    } else if input.peek(LitInt) {
        Objects::Counted(input.parse()?)
    } else if input.peek(Token![..=]) {
        input.parse::<Token![..=]>()?;
        let lit: LitInt = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "a capacity is written `..=64`: the most objects a problem may have",
            )
        })?;
        Objects::Capacity(lit)
    } else if input.peek(Token![..]) {
        return Err(input.error(
            "a capacity is written `..=64`, with `..=`: the most objects a problem may have",
        ));
    } else {
        return Err(input.error(
            "expected the type's objects: `{ a, b, c }`, a count such as `100`, or a capacity such as `..=100`",
        ));
    };
    input.parse::<Token![;]>()?;
    Ok(TypeDecl {
        docs,
        name,
        objects,
    })
}

/// A rigid declaration: fixed for the domain, or given when the state is built.
enum Rigid {
    Fixed(RigidDecl),
    Given(Box<VarDecl>),
}

/// After its docs: `rigid name(params) = { (a, b), ... };` (fixed for the domain),
/// `rigid name(params);` (a relation given per problem) or `rigid name(params) -> range [= d];`
/// (a function given per problem).
fn rigid_decl(input: ParseStream, docs: Vec<Attribute>) -> syn::Result<Rigid> {
    let rigid: Ident = input.parse()?;
    if input.peek(Ident) && input.peek2(token::Paren) {
        let ahead = input.fork();
        ahead.parse::<Ident>()?;
        let _ = params(&ahead)?;
        if ahead.peek(Token![->]) {
            return var_decl(input, docs, Some((rigid, false))).map(|v| Rigid::Given(Box::new(v)));
        }
        if ahead.peek(Token![;]) {
            let name: Ident = input.parse()?;
            let params = params(input)?;
            input.parse::<Token![;]>()?;
            let range = TypeExpr {
                span: name.span(),
                alts: vec![Alt::Bool(name.span())],
            };
            let default = Some(syn::parse_quote!(false));
            return Ok(Rigid::Given(Box::new(VarDecl {
                docs,
                name,
                params,
                range,
                default,
                rigid: Some((rigid, true)),
            })));
        }
    }
    let name: Ident = input.parse()?;
    let params = params(input)?;
    input.parse::<Token![=]>().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected `= {{ ... }}` (the tuples, fixed for the domain), `;` (a relation given when the state is built) or `-> range` after rigid `{name}`"),
        )
    })?;
    let inner;
    braced!(inner in input);
    let mut tuples = Vec::new();
    while !inner.is_empty() {
        if inner.peek(token::Paren) {
            let t;
            parenthesized!(t in inner);
            tuples.push(Punctuated::parse_terminated(&t)?);
        } else {
            let mut one = Punctuated::new();
            one.push(inner.parse::<Ident>()?);
            tuples.push(one);
        }
        if inner.is_empty() {
            break;
        }
        inner.parse::<Token![,]>()?;
    }
    input.parse::<Token![;]>()?;
    Ok(Rigid::Fixed(RigidDecl {
        docs,
        name,
        params,
        tuples,
    }))
}

/// `name(params) -> range [= default];`, after its docs (and `rigid`, for a function given
/// when the state is built).
fn var_decl(
    input: ParseStream,
    docs: Vec<Attribute>,
    rigid: Option<(Ident, bool)>,
) -> syn::Result<VarDecl> {
    let name: Ident = input.parse()?;
    let params = params(input)?;
    input.parse::<Token![->]>().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected `->` and the range of state variable `{name}`"),
        )
    })?;
    let range = type_expr(input)?;
    let default = if input.peek(Token![=]) {
        input.parse::<Token![=]>()?;
        Some(input.parse()?)
    } else {
        None
    };
    input.parse::<Token![;]>()?;
    Ok(VarDecl {
        docs,
        name,
        params,
        range,
        default,
        rigid,
    })
}

/// `A | B | sym`, `Option<T>`, `bool`, `u8 in 0..=100`.
pub fn type_expr(input: ParseStream) -> syn::Result<TypeExpr> {
    let span = input.span();
    let mut alts = Vec::new();
    loop {
        alt(input, &mut alts)?;
        if input.peek(Token![|]) && !input.peek(Token![||]) {
            input.parse::<Token![|]>()?;
        } else {
            break;
        }
    }
    Ok(TypeExpr { span, alts })
}

pub(super) fn alt(input: ParseStream, alts: &mut Vec<Alt>) -> syn::Result<()> {
    let name: Ident = input.call(syn::ext::IdentExt::parse_any).map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected a type, `bool`, `nil` or `u8 in lo..=hi`",
        )
    })?;
    match name.to_string().as_str() {
        "bool" => alts.push(Alt::Bool(name.span())),
        "nil" => alts.push(Alt::Nil),
        "Option" => {
            input.parse::<Token![<]>()?;
            let inner = type_expr(input)?;
            input.parse::<Token![>]>()?;
            alts.extend(inner.alts);
            alts.push(Alt::Nil);
        }
        "u8" | "i8" | "u16" | "i16" | "i32" => {
            input.parse::<Token![in]>().map_err(|e| {
                syn::Error::new(
                    e.span(),
                    format!("an integer range is written `{name} in lo..=hi`"),
                )
            })?;
            let lo = signed(input)?;
            input.parse::<Token![..=]>()?;
            let hi = signed(input)?;
            alts.push(Alt::Int {
                span: name.span(),
                storage: name,
                lo,
                hi,
            });
        }
        _ => alts.push(Alt::Name(name)),
    }
    Ok(())
}

pub(super) fn signed(input: ParseStream) -> syn::Result<i64> {
    let negative = input.peek(Token![-]);
    if negative {
        input.parse::<Token![-]>()?;
    }
    let lit: LitInt = input.parse()?;
    let v: i64 = lit.base10_parse()?;
    Ok(if negative { -v } else { v })
}

impl Parse for TypeExpr {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        type_expr(input)
    }
}
