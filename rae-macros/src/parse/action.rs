//! `action!`, `task!` and `event!`: signatures, with a command's model, cost and timeout or a
//! task's priority.

use super::*;
use proc_macro2::Span;
use syn::parse::ParseStream;
use syn::{braced, token, Attribute, Expr, Ident, LitFloat, LitInt, Token};

/// The clauses of a signature, in their order (the first three in any order among them).
const CLAUSES: [&str; 6] = ["priority", "timeout", "cost", "pre", "senses", "eff"];

/// The order, for messages.
const CLAUSE_ORDER: &str = "a declaration's clauses come in the order `priority N`, `timeout N`, `cost N` (these three in any order), `pre: test`, `senses: x, y`, `eff { .. }`, then `;`";

/// A clause's keyword as it is written: `pre:`, `senses:`, `eff`, `cost`.
fn shown(word: &str) -> String {
    if word == "pre" || word == "senses" {
        format!("{word}:")
    } else {
        word.into()
    }
}

/// The next clause's keyword, if the input holds one. After `eff { .. }` (where `;` is
/// optional) a word is a clause only when followed by what the clause takes: otherwise it is
/// the next declaration's name.
fn clause_word(input: ParseStream, after_eff: bool) -> Option<Ident> {
    let word: Ident = input.fork().parse().ok()?;
    let text = word.to_string();
    if !CLAUSES.contains(&text.as_str()) {
        return None;
    }
    let ahead = input.fork();
    ahead.parse::<Ident>().ok()?;
    let fits = match text.as_str() {
        "pre" | "senses" => ahead.peek(Token![:]),
        "eff" => ahead.peek(token::Brace) || ahead.peek(LitFloat),
        // A cost is a number or an expression over the parameters and rigid functions.
        "cost" => ahead.peek(LitInt) || ahead.peek(Ident) || ahead.peek(token::Paren),
        _ => ahead.peek(LitInt),
    };
    (fits || !after_eff).then_some(word)
}

/// A clause `word` after those `given`: an error if it was given already or goes before one
/// of them.
fn in_order(given: &[(String, Span)], word: &Ident, name: &Ident) -> syn::Result<()> {
    let text = word.to_string();
    if let Some((_, first)) = given.iter().find(|(w, _)| *w == text) {
        let first = crate::suggest::first_at(*first);
        let msg = format!("`{text}` is given twice to `{name}`; {first}");
        return Err(syn::Error::new(word.span(), msg));
    }
    // The three numbers share the first place.
    let rank = |w: &str| CLAUSES.iter().position(|c| *c == w).map(|k| k.max(2) - 2);
    if let Some((later, _)) = given.iter().find(|(w, _)| rank(w) > rank(&text)) {
        let msg = format!(
            "`{}` goes before `{}`; {CLAUSE_ORDER}",
            shown(&text),
            shown(later)
        );
        return Err(syn::Error::new(word.span(), msg));
    }
    Ok(())
}

/// The number of `priority N`, `timeout N` or `cost N`.
fn number(input: ParseStream, word: &Ident) -> syn::Result<LitInt> {
    input.parse::<LitInt>().map_err(|e| {
        if word == "timeout" {
            syn::Error::new(e.span(), "a timeout is written `timeout N`, N in ticks")
        } else {
            e
        }
    })
}

/// `name(params) [priority N] [timeout N] [cost N | cost expr] [pre: test] [senses: x, y] [eff [w] { assignments } [| w fail]];`
pub(super) fn sig(input: ParseStream) -> syn::Result<Sig> {
    let (docs, external) = external(input.call(Attribute::parse_outer)?)?;
    let name: Ident = input.parse()?;
    let params = params(input)?;
    let mut priority = None;
    let mut timeout = None;
    let mut cost = None;
    let mut pre = None;
    let mut senses = None;
    let (mut eff, mut odds) = (None, None);
    // Where each clause was given: `priority N`, `timeout N` and `cost N` in any order, then
    // `pre: test`, then `senses: x, y`, then `eff { .. }`, each at most once.
    let mut given: Vec<(String, Span)> = Vec::new();
    while let Some(word) = clause_word(input, eff.is_some()) {
        let text = word.to_string();
        in_order(&given, &word, &name)?;
        given.push((text.clone(), word.span()));
        match text.as_str() {
            "pre" => {
                input.parse::<Ident>()?;
                input.parse::<Token![:]>()?;
                pre = Some(Expr::parse_without_eager_brace(input)?);
            }
            "senses" => senses = Some(sensed(input)?),
            "eff" => (eff, odds) = effects(input)?,
            "cost" => {
                input.parse::<Ident>()?;
                cost = Some(Expr::parse_without_eager_brace(input).map_err(|e| {
                    syn::Error::new(e.span(), "a cost is written `cost N`, N a whole number")
                })?);
            }
            _ => {
                let slot = match text.as_str() {
                    "priority" => &mut priority,
                    _ => &mut timeout,
                };
                input.parse::<Ident>()?;
                *slot = Some(number(input, &word)?);
            }
        }
    }
    if input.peek(token::Brace) {
        return Err(
            input.error("a descriptive model is written `pre: test eff { x(args) = value; ... }`")
        );
    }
    if eff.is_none() && input.peek(Ident) {
        let word: Ident = input.fork().parse()?;
        let order = format!("; {CLAUSE_ORDER}");
        let hint = crate::suggest::hint_or(&word.to_string(), CLAUSES, &order);
        return Err(syn::Error::new(
            word.span(),
            format!("unknown clause `{word}` of `{name}`{hint}"),
        ));
    }
    if eff.is_none() || input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
    }
    Ok(Sig {
        docs,
        name,
        params,
        pre,
        senses,
        eff,
        priority,
        timeout,
        external,
        cost,
        odds,
    })
}

/// `senses: x, y`: the state variables whose facts the platform sends when the command ends.
fn sensed(input: ParseStream) -> syn::Result<(Ident, Vec<Ident>)> {
    let kw: Ident = input.parse()?;
    input.parse::<Token![:]>()?;
    let hint = "`senses:` names the state variables whose facts the platform reports when the command ends: `senses: pos, view`";
    let mut names = Vec::new();
    loop {
        let name: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), hint))?;
        if input.peek(token::Paren) {
            let msg = format!("`senses:` names whole state variables, not cells: write `senses: {name}` (any cell of `{name}` may change)");
            return Err(syn::Error::new(name.span(), msg));
        }
        names.push(name);
        if !input.peek(Token![,]) {
            return Ok((kw, names));
        }
        input.parse::<Token![,]>()?;
    }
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
