//! `function!`: derived functions, pure functions of the state written as one expression.

use super::*;
use syn::parse::ParseStream;
use syn::{Attribute, Expr, Ident, Token};

/// `name(params) -> range = expression;`
pub(super) fn function(input: ParseStream) -> syn::Result<FunctionDecl> {
    // Doc comments are for the reader: a derived function generates no item; an `allow` of
    // this macro's warnings is taken out by `allow`.
    let docs = input.call(Attribute::parse_outer)?;
    let name: Ident = input.parse()?;
    let params = params(input)?;
    input.parse::<Token![->]>().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("a derived function is written `{name}(...) -> range = expression;`"),
        )
    })?;
    let range = state::type_expr(input)?;
    input.parse::<Token![=]>()?;
    let body: Expr = input.parse()?;
    input.parse::<Token![;]>()?;
    Ok(FunctionDecl {
        docs,
        name,
        params,
        range,
        body,
    })
}
