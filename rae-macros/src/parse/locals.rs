//! Locals annotated with a range written as in `state!` (`let r: Robot | nil = nil;`,
//! `let n: u8 in 0..=9 = 0;`): Rust's grammar has no such type, so the annotation is wrapped
//! as `range!(...)`, a type syn can hold, before the body is parsed; lowering reads it back.

use proc_macro2::{Delimiter, Group, Ident, Punct, Spacing, TokenStream, TokenTree};

/// The name of the wrapper the lowering recognises.
pub const RANGE_MACRO: &str = "range";

/// `tokens` with every range annotation of a `let`, at any depth of braces, wrapped.
pub fn wrap_range_annotations(tokens: TokenStream) -> TokenStream {
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    let mut out = Vec::with_capacity(trees.len());
    let mut i = 0;
    while i < trees.len() {
        let is_let = matches!(&trees[i], TokenTree::Ident(id) if id == "let");
        let named = matches!(trees.get(i + 1), Some(TokenTree::Ident(_)));
        let colon = matches!(trees.get(i + 2), Some(TokenTree::Punct(p)) if p.as_char() == ':');
        if is_let && named && colon {
            out.extend(trees[i..i + 3].iter().cloned());
            let end = annotation_end(&trees, i + 3);
            let annotation = &trees[i + 3..end];
            if is_range(annotation) {
                out.extend(wrapped(annotation));
            } else {
                out.extend(annotation.iter().cloned().map(recurse));
            }
            i = end;
            continue;
        }
        out.push(recurse(trees[i].clone()));
        i += 1;
    }
    out.into_iter().collect()
}

fn recurse(t: TokenTree) -> TokenTree {
    match t {
        TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => {
            let mut inner = Group::new(g.delimiter(), wrap_range_annotations(g.stream()));
            inner.set_span(g.span());
            TokenTree::Group(inner)
        }
        other => other,
    }
}

/// Where the annotation starting at `from` ends: at the `=` of the value or the `;` (the `=`
/// of `..=` belongs to the range).
fn annotation_end(trees: &[TokenTree], from: usize) -> usize {
    let mut k = from;
    while k < trees.len() {
        if let TokenTree::Punct(p) = &trees[k] {
            let after_dot = k > from
                && matches!(&trees[k - 1], TokenTree::Punct(q) if q.as_char() == '.' && q.spacing() == Spacing::Joint);
            if (p.as_char() == '=' && !after_dot && p.spacing() == Spacing::Alone)
                || p.as_char() == ';'
            {
                return k;
            }
        }
        k += 1;
    }
    k
}

/// A `|` between alternatives, or an integer range's `in`: not a Rust type.
fn is_range(annotation: &[TokenTree]) -> bool {
    annotation.iter().any(|t| match t {
        TokenTree::Punct(p) => p.as_char() == '|',
        TokenTree::Ident(i) => i == "in",
        _ => false,
    })
}

fn wrapped(annotation: &[TokenTree]) -> Vec<TokenTree> {
    let span = annotation
        .first()
        .map_or_else(proc_macro2::Span::call_site, TokenTree::span);
    let mut bang = Punct::new('!', Spacing::Alone);
    bang.set_span(span);
    let mut group = Group::new(Delimiter::Parenthesis, annotation.iter().cloned().collect());
    group.set_span(span);
    vec![
        TokenTree::Ident(Ident::new(RANGE_MACRO, span)),
        TokenTree::Punct(bang),
        TokenTree::Group(group),
    ]
}
