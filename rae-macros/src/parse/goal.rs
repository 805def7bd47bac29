//! `goal!`: a goal's signature and its condition.

use super::*;
use syn::parse::ParseStream;
use syn::{Attribute, Expr, Ident, Token};

/// `name(params) = condition;`: a goal, kept in `pre`.
pub(super) fn goal(input: ParseStream) -> syn::Result<Sig> {
    let (docs, external) = external(input.call(Attribute::parse_outer)?)?;
    let name: Ident = input.parse()?;
    let params = params(input)?;
    input.parse::<Token![=]>().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("a goal is written `{name}(...) = condition;`"),
        )
    })?;
    let cond: Expr = input.parse()?;
    input.parse::<Token![;]>()?;
    Ok(Sig {
        docs,
        name,
        params,
        pre: Some(cond),
        senses: None,
        eff: None,
        priority: None,
        timeout: None,
        external,
        cost: None,
        odds: None,
    })
}
