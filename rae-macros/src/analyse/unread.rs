//! Parameters that nothing reads, beyond a method's (see `methods::unread_params`): a goal's
//! that its condition does not read, a derived function's that its expression does not read,
//! and a task's that none of its methods reads. Each is a value the caller gives for nothing:
//! most often another variable was written where this one was meant.

use super::*;
use crate::parse::{self, Param};
use std::collections::BTreeSet;

impl Analyser {
    pub(super) fn unread_elsewhere(&mut self, d: &parse::Decls) {
        for g in &d.goals {
            let read = read_in(g.pre.iter().map(quote::ToTokens::to_token_stream));
            self.unread(
                &g.params,
                &read,
                &format!("goal `{}`", g.name),
                "not read by its condition",
                "the goal holds or not whatever it is",
                "goal",
            );
        }
        for f in &d.functions {
            let read = read_in([quote::ToTokens::to_token_stream(&f.body)]);
            self.unread(
                &f.params,
                &read,
                &format!("derived function `{}`", f.name),
                "not read by its expression",
                "every call gives the same value whatever it is",
                "derived function",
            );
        }
        for t in &d.tasks {
            let methods: Vec<&parse::MethodDecl> =
                d.methods.iter().filter(|m| m.target == t.name).collect();
            if methods.is_empty() {
                continue;
            }
            // Task parameter `i` is read by a method when the method's parameter bound at `i`
            // is read by one of its clauses or steps; one no method binds is read by none.
            let mut read = BTreeSet::new();
            for (i, p) in t.params.iter().enumerate() {
                let by_some = methods.iter().any(|m| {
                    m.target_args
                        .get(i)
                        .is_some_and(|arg| method_reads(m).contains(&arg.to_string()))
                });
                // Where every method was warned at its own parameter (one of its type is read
                // in its place), that warning says it already.
                let warned = methods.iter().all(|m| method_warned(m, i));
                if by_some || warned {
                    read.insert(p.name.to_string());
                }
            }
            self.unread(
                &t.params,
                &read,
                &format!("task `{}`", t.name),
                "read by none of its methods",
                "every method does the same whatever it is",
                "task",
            );
        }
    }

    /// Warns at each of `params` that is not in `read`, naming a read parameter of the same
    /// type as what may have been written in its place.
    #[allow(clippy::too_many_arguments)]
    fn unread(
        &mut self,
        params: &[Param],
        read: &BTreeSet<String>,
        what: &str,
        reader: &str,
        why: &str,
        site: &str,
    ) {
        let is_read = |p: &Param| read.contains(&p.name.to_string());
        for p in params.iter().filter(|p| !is_read(p)) {
            let twin = match params
                .iter()
                .find(|q| is_read(q) && q.ty.text() == p.ty.text())
            {
                Some(q) => format!(" (is `{}` written where `{}` was meant?)", q.name, p.name),
                None => " (is another variable written where it was meant?)".to_string(),
            };
            self.m.warnings.push(crate::error::Warning {
                span: p.name.span(),
                item: "parameter_that_nothing_reads",
                note: format!("parameter `{}` of {what} is {reader}: {why}{twin}; use it, remove it, or silence this with `#[allow(parameter_that_nothing_reads)]` on the {site}", p.name),
            });
        }
    }
}

/// Whether `methods::unread_params` warns at the parameter method `md` binds to its task's
/// parameter `i`: unread, while another of its type is read.
fn method_warned(md: &parse::MethodDecl, i: usize) -> bool {
    let read = method_reads(md);
    let Some(arg) = md.target_args.get(i) else {
        return false;
    };
    let Some(p) = md.params.iter().find(|p| p.name == *arg) else {
        return false;
    };
    !read.contains(&arg.to_string())
        && md
            .params
            .iter()
            .any(|q| read.contains(&q.name.to_string()) && q.ty.text() == p.ty.text())
}

/// The identifiers a method's clauses and steps name.
pub(super) fn method_reads(md: &parse::MethodDecl) -> BTreeSet<String> {
    use quote::ToTokens;
    let mut tokens = proc_macro2::TokenStream::new();
    md.reserves.iter().for_each(|r| r.to_tokens(&mut tokens));
    for e in [&md.pre, &md.stop].into_iter().flatten() {
        e.to_tokens(&mut tokens);
    }
    md.body.iter().for_each(|s| s.to_tokens(&mut tokens));
    read_in([tokens])
}

/// Every identifier in `streams`, nested groups included.
fn read_in(streams: impl IntoIterator<Item = proc_macro2::TokenStream>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    streams.into_iter().for_each(|s| idents(s, &mut out));
    out
}

fn idents(tokens: proc_macro2::TokenStream, out: &mut BTreeSet<String>) {
    for t in tokens {
        match t {
            proc_macro2::TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            proc_macro2::TokenTree::Group(g) => idents(g.stream(), out),
            _ => {}
        }
    }
}
