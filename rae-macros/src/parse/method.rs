//! `method!`: a method's header, reservations, precondition, stop condition and body.

use super::*;
use syn::parse::ParseStream;
use syn::punctuated::Punctuated;
use syn::{parenthesized, token, Attribute, Expr, Ident, Token};

/// `name(params) for task(args) [reserves: objects] [pre: test] [stop: test] { body }`
pub(super) fn method(input: ParseStream) -> syn::Result<MethodDecl> {
    let docs = input.call(Attribute::parse_outer)?;
    let name: Ident = input.parse()?;
    let params = params(input)?;
    if input.peek(Ident) && input.peek2(Token![:]) && !input.peek2(Token![::]) {
        let word: Ident = input.parse()?;
        return Err(syn::Error::new(
            word.span(),
            format!("`for` and the task go before `{word}:`; a method is written `{name}(params) for task(args) pre: test stop: test {{ body }}`"),
        ));
    }
    input.parse::<Token![for]>().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!(
                "expected `for` and the task method `{name}` serves: `{name}(...) for task(...)`"
            ),
        )
    })?;
    let target: Ident = input.parse()?;
    let args;
    parenthesized!(args in input);
    let target_args = Punctuated::<Ident, Token![,]>::parse_terminated(&args)?
        .into_iter()
        .collect();
    let reserves = reserves(input)?;
    let (pre, stop) = clauses(input)?;
    if !input.peek(token::Brace) {
        let msg = format!("expected the body of method `{name}`: `{{ ... }}`");
        if input.is_empty() {
            return Err(syn::Error::new(name.span(), msg));
        }
        return Err(input.error(msg));
    }
    let group: proc_macro2::Group = input.parse()?;
    let mut rewritten = proc_macro2::Group::new(
        group.delimiter(),
        super::locals::wrap_range_annotations(group.stream()),
    );
    rewritten.set_span(group.span());
    let body = syn::parse2::<syn::Block>(proc_macro2::TokenTree::Group(rewritten).into())?.stmts;
    clause_after_body(input, &name, &target)?;
    Ok(MethodDecl {
        docs,
        name,
        params,
        target,
        target_args,
        pre,
        stop,
        reserves,
        body,
    })
}

/// A clause written after the body would be read as the next method's name; say where it goes.
fn clause_after_body(input: ParseStream, name: &Ident, target: &Ident) -> syn::Result<()> {
    let fork = input.fork();
    let Ok(word) = fork.parse::<Ident>() else {
        return Ok(());
    };
    let clause = ["pre", "stop", "reserves"].contains(&word.to_string().as_str());
    if clause && fork.peek(Token![:]) && !fork.peek(Token![::]) {
        return Err(syn::Error::new(
            word.span(),
            format!("`{word}:` goes before the body: `{name}(..) for {target}(..) {word}: ... {{ ... }}`"),
        ));
    }
    Ok(())
}

/// `reserves: a, b`, the first clause if it is there: the names, checked by the analysis.
fn reserves(input: ParseStream) -> syn::Result<Vec<Ident>> {
    let fork = input.fork();
    let is_reserves = fork.parse::<Ident>().is_ok_and(|w| w == "reserves")
        && fork.peek(Token![:])
        && !fork.peek(Token![::]);
    if !is_reserves {
        return Ok(Vec::new());
    }
    let word: Ident = input.parse()?;
    input.parse::<Token![:]>()?;
    let mut names = Vec::new();
    loop {
        let name: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                format!("`{word}:` takes the objects the method holds while it runs: `reserves: r` or `reserves: r, charger`"),
            )
        })?;
        names.push(name);
        if !input.peek(Token![,]) {
            return Ok(names);
        }
        input.parse::<Token![,]>()?;
    }
}

/// `pre: test`, then `stop: test`, each at most once.
fn clauses(input: ParseStream) -> syn::Result<(Option<Expr>, Option<Expr>)> {
    let mut pre = None;
    let mut stop = None;
    while input.peek(Ident) && input.peek2(Token![:]) && !input.peek2(Token![::]) {
        let word: Ident = input.parse()?;
        let order = "a method's clauses come in the order `reserves: objects`, `pre: test`, `stop: test`, then its body";
        let slot = match word.to_string().as_str() {
            "reserves" => {
                let after = if stop.is_some() { "stop" } else { "pre" };
                return Err(syn::Error::new_spanned(
                    word,
                    format!("`reserves:` goes before `{after}:`; {order}"),
                ));
            }
            "pre" if pre.is_some() => {
                return Err(syn::Error::new_spanned(
                    word,
                    "a method has one `pre:`; join the tests with `&&`",
                ))
            }
            "pre" if stop.is_some() => {
                return Err(syn::Error::new_spanned(
                    word,
                    format!("`pre:` goes before `stop:`; {order}"),
                ))
            }
            "stop" if stop.is_some() => {
                return Err(syn::Error::new_spanned(
                    word,
                    "a method has one `stop:`; join the tests with `||`",
                ))
            }
            "pre" => &mut pre,
            "stop" => &mut stop,
            _ => {
                let order = format!("; {order}");
                let hint =
                    crate::suggest::hint_or(&word.to_string(), ["pre", "stop", "reserves"], &order);
                return Err(syn::Error::new(
                    word.span(),
                    format!("unknown clause `{word}:`{hint}"),
                ));
            }
        };
        input.parse::<Token![:]>()?;
        *slot = Some(Expr::parse_without_eager_brace(input)?);
    }
    Ok((pre, stop))
}
