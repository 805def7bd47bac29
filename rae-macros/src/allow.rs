//! Silencing a warning at its site: `#[allow(range_with_one_value)]` on the declaration it is
//! about (or on the method whose test it is about). A warning is a deprecated constant used at
//! the user's token, outside any item the user could put a lint attribute on, so the macro
//! itself drops the warnings that a declaration's `allow` names: those whose token lies from
//! that declaration's name to the next declaration's name, in source order.

use crate::error::{Warning, WARNINGS};
use crate::parse::Decls;
use syn::Attribute;

/// The declarations' names by line, each with the warnings its `allow` names.
#[derive(Default)]
pub struct Allows {
    /// (line of the declaration's name, warnings allowed there), sorted by line.
    decls: Vec<(usize, Vec<String>)>,
}

impl Allows {
    /// Takes out of every declaration's attributes an `#[allow(..)]` that names only warnings
    /// of this macro (rustc would not know them as lints); any other `allow` flows on.
    pub fn take(decls: &mut Decls) -> Self {
        let mut all = Vec::new();
        let mut note = |docs: &mut Vec<Attribute>, name: &syn::Ident| {
            let mut names = Vec::new();
            docs.retain(|a| match ours(a) {
                Some(n) => {
                    names.extend(n);
                    false
                }
                None => true,
            });
            if let Some(line) = crate::suggest::line(name.span()) {
                all.push((line, names));
            }
        };
        decls
            .types
            .iter_mut()
            .for_each(|d| note(&mut d.docs, &d.name));
        decls
            .vars
            .iter_mut()
            .for_each(|d| note(&mut d.docs, &d.name));
        decls
            .rigids
            .iter_mut()
            .for_each(|d| note(&mut d.docs, &d.name));
        for sigs in [
            &mut decls.commands,
            &mut decls.tasks,
            &mut decls.events,
            &mut decls.goals,
        ] {
            sigs.iter_mut().for_each(|d| note(&mut d.docs, &d.name));
        }
        decls
            .functions
            .iter_mut()
            .for_each(|d| note(&mut d.docs, &d.name));
        decls
            .methods
            .iter_mut()
            .for_each(|d| note(&mut d.docs, &d.name));
        all.sort_by_key(|(line, _)| *line);
        Allows { decls: all }
    }

    /// Whether `w` is still to be given: no declaration it lies in allows it.
    pub fn keep(&self, w: &Warning) -> bool {
        let Some(line) = crate::suggest::line(w.span) else {
            return true;
        };
        let at = self.decls.partition_point(|(l, _)| *l <= line);
        at == 0 || !self.decls[at - 1].1.iter().any(|n| n == w.item)
    }
}

/// The names of `#[allow(a, b)]` when every one is a warning of this macro.
fn ours(a: &Attribute) -> Option<Vec<String>> {
    if !a.path().is_ident("allow") {
        return None;
    }
    let names = a
        .parse_args_with(
            syn::punctuated::Punctuated::<syn::Ident, syn::Token![,]>::parse_terminated,
        )
        .ok()?;
    let names: Vec<String> = names.iter().map(ToString::to_string).collect();
    (!names.is_empty() && names.iter().all(|n| WARNINGS.contains(&n.as_str()))).then_some(names)
}
