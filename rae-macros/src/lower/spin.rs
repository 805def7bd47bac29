//! Every resume ends: each round of a loop must pass a step, or the method's `resume` would
//! never return and the whole engine would hang with it.
//!
//! A step is a terminator that hands control back to the engine (an assignment, a command, a
//! task or goal, `suspend`, a `concurrent!` split) or waits (`wait_until` whose test is false).
//! Tests, `let` and jumps are not steps; neither is a `wait_until` whose test already holds,
//! since it goes straight on.

use super::{Block, Term};
use proc_macro2::{Delimiter, TokenStream, TokenTree};
use std::collections::BTreeMap;

/// A way from `head` back to `head` that passes no step, as the outcomes of the tests it takes
/// (empty when the body has no test at all), or `None` if every round passes a step.
///
/// Blocks not ended yet (the loop's exit) lead out of the loop, so they end the search.
pub fn round_without_step(
    blocks: &[Option<Block>],
    tests: &BTreeMap<usize, String>,
    head: usize,
) -> Option<Vec<String>> {
    let mut seen = vec![false; blocks.len()];
    let mut path = Vec::new();
    search(blocks, tests, head, head, &mut seen, &mut path).then_some(path)
}

/// Depth-first from `at`: whether `head` is reached again through jumps and tests only;
/// `path` then holds the tests' outcomes on the way.
fn search(
    blocks: &[Option<Block>],
    tests: &BTreeMap<usize, String>,
    head: usize,
    at: usize,
    seen: &mut [bool],
    path: &mut Vec<String>,
) -> bool {
    let Some(Some(block)) = blocks.get(at) else {
        return false;
    };
    let test = tests.get(&at).map(String::as_str).unwrap_or("the test");
    let edges: Vec<(usize, Option<String>)> = match &block.term {
        Term::Goto(next) => vec![(*next, None)],
        Term::If { then, els, .. } | Term::IfExists { then, els, .. } => vec![
            (*then, Some(format!("`{test}` holds"))),
            (*els, Some(format!("`{test}` is false"))),
        ],
        Term::WaitUntil { next, .. } => {
            vec![(
                *next,
                Some(format!("`{test}` already holds at `wait_until`")),
            )]
        }
        _ => Vec::new(),
    };
    for (next, label) in edges {
        let pushed = label.map(|l| path.push(l)).is_some();
        if next == head {
            return true;
        }
        if !seen.get(next).copied().unwrap_or(true) {
            if let Some(s) = seen.get_mut(next) {
                *s = true;
            }
            if search(blocks, tests, head, next, seen, path) {
                return true;
            }
        }
        if pushed {
            path.pop();
        }
    }
    false
}

/// The error for a loop that can spin, naming the way round.
pub fn message(path: &[String]) -> String {
    let how = if path.is_empty() {
        "this loop has no step".to_string()
    } else {
        format!(
            "this loop can go round without a step when {}",
            path.join(", then ")
        )
    };
    format!(
        "{how}, and the engine would spin in it for ever; every round must pass an \
         assignment, a command, a task, `achieve`, `suspend` or a `wait_until` that waits; \
         to wait for a test, write `wait_until(test)` instead of the loop"
    )
}

/// Source-like text of a test, for messages: `battery(r) > 50` rather than the token
/// printer's `battery (r) > 50`.
pub fn text(tokens: TokenStream) -> String {
    let mut out = String::new();
    write(tokens, &mut out);
    out
}

fn write(tokens: TokenStream, out: &mut String) {
    let mut prev_joint = false;
    for (k, tt) in tokens.into_iter().enumerate() {
        let glued = match &tt {
            TokenTree::Group(g) => {
                g.delimiter() == Delimiter::Parenthesis
                    && out.ends_with(|c: char| c.is_alphanumeric() || c == '_')
            }
            TokenTree::Punct(p) => prev_joint || matches!(p.as_char(), ',' | '.' | ':' | ';'),
            _ => out.ends_with('.') || out.ends_with('('),
        };
        if k > 0 && !glued && !out.ends_with('(') && !out.ends_with('.') {
            out.push(' ');
        }
        prev_joint = false;
        match tt {
            TokenTree::Group(g) => {
                let (open, close) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::Brace => ("{ ", " }"),
                    Delimiter::None => ("", ""),
                };
                out.push_str(open);
                write(g.stream(), out);
                out.push_str(close);
            }
            TokenTree::Punct(p) => {
                out.push(p.as_char());
                prev_joint = p.spacing() == proc_macro2::Spacing::Joint;
            }
            other => out.push_str(&other.to_string()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    #[test]
    fn tests_read_as_written() {
        assert_eq!(text(quote!(battery(r) > 50)), "battery(r) > 50");
        assert_eq!(text(quote!(view(l) == false)), "view(l) == false");
        assert_eq!(text(quote!(a && (b || c(x, y)))), "a && (b || c(x, y))");
    }
}
