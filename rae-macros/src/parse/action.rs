//! `action!`, `task!` and `event!`: signatures, with a command's model and timeout or a task's priority.

use super::*;
use syn::parse::ParseStream;
use syn::{braced, token, Attribute, Expr, Ident, LitInt, Token};

/// `name(params) [pre: test] [eff { assignments }];`
pub(super) fn sig(input: ParseStream) -> syn::Result<Sig> {
    let (docs, external) = external(input.call(Attribute::parse_outer)?);
    let name: Ident = input.parse()?;
    let params = params(input)?;
    let mut priority = None;
    let mut timeout = None;
    // `priority N` and `timeout N`, in either order, each at most once.
    loop {
        let slot = if peek_word(input, "priority") && priority.is_none() {
            &mut priority
        } else if peek_word(input, "timeout") && timeout.is_none() {
            &mut timeout
        } else {
            break;
        };
        let word: Ident = input.parse()?;
        *slot = Some(input.parse::<LitInt>().map_err(|e| {
            if word == "timeout" {
                syn::Error::new(e.span(), "a timeout is written `timeout N`, N in ticks")
            } else {
                e
            }
        })?);
    }
    let mut pre = None;
    if peek_word(input, "pre") {
        input.parse::<Ident>()?;
        input.parse::<Token![:]>()?;
        pre = Some(Expr::parse_without_eager_brace(input)?);
    }
    let mut eff = None;
    if peek_word(input, "eff") {
        let kw: Ident = input.parse()?;
        if !input.peek(token::Brace) {
            return Err(input.error("effects are written `eff { x(args) = value; ... }`"));
        }
        let inner;
        braced!(inner in input);
        eff = Some((kw, inner.call(syn::Block::parse_within)?));
    }
    if input.peek(token::Brace) {
        return Err(
            input.error("a descriptive model is written `pre: test eff { x(args) = value; ... }`")
        );
    }
    if eff.is_none() || input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
    }
    Ok(Sig {
        docs,
        name,
        params,
        pre,
        eff,
        priority,
        timeout,
        external,
    })
}
