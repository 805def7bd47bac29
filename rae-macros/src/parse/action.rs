//! `action!`, `task!` and `event!`: signatures, with a command's model, cost and timeout or a
//! task's priority.

use super::*;
use syn::parse::ParseStream;
use syn::{braced, token, Attribute, Expr, Ident, LitFloat, LitInt, Token};

/// `name(params) [priority N] [timeout N] [cost N | cost expr] [pre: test] [eff [w] { assignments } [| w fail]];`
pub(super) fn sig(input: ParseStream) -> syn::Result<Sig> {
    let (docs, external) = external(input.call(Attribute::parse_outer)?);
    let name: Ident = input.parse()?;
    let params = params(input)?;
    let mut priority = None;
    let mut timeout = None;
    let mut cost = None;
    // `priority N`, `timeout N` and `cost N`, in any order, each at most once.
    loop {
        // A cost is a number or an expression over the parameters and rigid functions.
        if peek_word(input, "cost") && cost.is_none() {
            input.parse::<Ident>()?;
            cost = Some(Expr::parse_without_eager_brace(input).map_err(|e| {
                syn::Error::new(e.span(), "a cost is written `cost N`, N a whole number")
            })?);
            continue;
        }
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
    let (eff, odds) = effects(input)?;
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
        cost,
        odds,
    })
}

/// `| 0.2 fail`: the weight of the failing outcome after a weighted `eff`.
fn failure(input: ParseStream) -> syn::Result<LitFloat> {
    let hint = "a weighted `eff 0.8 { .. }` is followed by its failure, `| 0.2 fail`";
    input
        .parse::<Token![|]>()
        .map_err(|e| syn::Error::new(e.span(), hint))?;
    let w = input
        .parse::<LitFloat>()
        .map_err(|e| syn::Error::new(e.span(), hint))?;
    if !peek_word(input, "fail") {
        return Err(input.error(hint));
    }
    input.parse::<Ident>()?;
    Ok(w)
}

/// The weights of a command's outcomes: success's and the failure's.
type Odds = Option<(LitFloat, LitFloat)>;

/// `eff [w] { assignments } [| w fail]`, if there.
#[allow(clippy::type_complexity)]
fn effects(input: ParseStream) -> syn::Result<(Option<(Ident, Vec<syn::Stmt>)>, Odds)> {
    let mut eff = None;
    let mut odds = None;
    if peek_word(input, "eff") {
        let kw: Ident = input.parse()?;
        // `eff 0.8 { .. } | 0.2 fail`: the weights of success and of failure.
        let success = if input.peek(LitFloat) {
            Some(input.parse::<LitFloat>()?)
        } else {
            None
        };
        if !input.peek(token::Brace) {
            return Err(input.error("effects are written `eff { x(args) = value; ... }`"));
        }
        let inner;
        braced!(inner in input);
        eff = Some((kw, inner.call(syn::Block::parse_within)?));
        if let Some(success) = success {
            let fail = failure(input).map_err(|e| {
                if input.is_empty() {
                    syn::Error::new(success.span(), e)
                } else {
                    e
                }
            })?;
            odds = Some((success, fail));
        } else if input.peek(Token![|]) {
            return Err(input.error(
                "weighted outcomes are written `eff 0.8 { x(args) = value; ... } | 0.2 fail`",
            ));
        }
    }
    Ok((eff, odds))
}
