//! Pass 1: object types and their objects, numbered in declaration order from 1.

use super::*;
use crate::parse::{self, Objects};

/// Names of the items generated beside the author's: a declaration may not take them.
pub(super) const GENERATED: [&str; 10] = [
    "Obj",
    "State",
    "Fact",
    "Command",
    "Task",
    "Method",
    "Domain",
    "Counts",
    "Given",
    "BuildError",
];

impl Analyser {
    pub(super) fn objects(&mut self, d: &parse::Decls) {
        let a = self;
        for t in &d.types {
            if !is_upper(&t.name) {
                a.err(
                    t.name.span(),
                    format!(
                        "object type `{}` must start with an upper-case letter",
                        t.name
                    ),
                );
            }
            if GENERATED.contains(&t.name.to_string().as_str()) {
                a.err(
                    t.name.span(),
                    format!(
                        "`{}` is the name of an item the domain generates; rename the object type",
                        t.name
                    ),
                );
            }
            let index = a.m.types.len();
            if let Some(prev) = a.m.type_names.insert(t.name.to_string(), index) {
                let first = crate::suggest::first_at(a.m.types[prev].name.span());
                a.err(
                    t.name.span(),
                    format!("object type `{}` is declared twice; {first}", t.name),
                );
            }
            let first = a.m.objects.len() as u32 + 1;
            let (count, named, capacity) = match &t.objects {
                Objects::Named(names) => {
                    if names.is_empty() {
                        a.err(
                            t.name.span(),
                            format!("object type `{}` has no objects", t.name),
                        );
                    }
                    for n in names {
                        if is_upper(n) {
                            a.err(
                                n.span(),
                                format!("object `{n}` must start with a lower-case letter"),
                            );
                        }
                        a.declare_object(Some(n.clone()), n.to_string(), Some(index));
                    }
                    (names.len() as u32, true, false)
                }
                Objects::Counted(lit) | Objects::Capacity(lit) => {
                    let capacity = matches!(t.objects, Objects::Capacity(_));
                    (a.counted(&t.name, lit, capacity, index), false, capacity)
                }
            };
            if a.m.objects.len() >= u16::MAX as usize && first <= u32::from(u16::MAX) {
                a.err(
                    t.name.span(),
                    format!(
                        "object type `{}` brings the domain past 65534 objects; declare fewer objects",
                        t.name
                    ),
                );
            }
            a.m.types.push(ObjType {
                docs: t.docs.clone(),
                name: t.name.clone(),
                first,
                count,
                named,
                capacity,
            });
        }
    }

    /// A counted or capacity type's objects (`block0`, `block1`, ...): declared, and their
    /// number checked.
    fn counted(&mut self, name: &Ident, lit: &syn::LitInt, capacity: bool, index: usize) -> u32 {
        let n: u32 = lit.base10_parse().unwrap_or(0);
        if n == 0 || n > 4096 {
            let what = if capacity {
                "a capacity is 1 to 4096 objects: write `..=N` with N in 1..=4096"
            } else {
                "a counted object type holds 1 to 4096 objects"
            };
            self.err(lit.span(), what);
        }
        let lower = name.to_string().to_lowercase();
        for k in 0..n {
            self.declare_object(None, format!("{lower}{k}"), Some(index));
        }
        n
    }
}
