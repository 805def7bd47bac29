//! Rigid relations given as data that look half-edited: an object that no tuple names while
//! every other object of its type is named (a tuple forgotten, or an object added to the type
//! and not to the data), and a two-column relation that is a lookup from one column (one entry
//! per key) but for one key with two entries and one with none (a key written twice where
//! another was meant). Both are notes at the declaration, silenced there with
//! `#[allow(rigid_data_that_looks_half_edited)]`.
//!
//! A relation of one column is a classification (which doors rotate), which may leave any
//! object out; a type of fewer than three objects gives too little evidence (the door domain's
//! `toward_side(l, d)` names the hall twice and the room never, on purpose), and is left alone.

use crate::analyse::Model;
use crate::lower::Warning;

const ITEM: &str = "rigid_data_that_looks_half_edited";

/// The notes for every rigid relation of `m`.
pub fn rigid_data(m: &Model) -> Vec<Warning> {
    let mut out = Vec::new();
    for r in &m.rigids {
        let Some(dims): Option<Vec<usize>> =
            r.params.iter().map(|p| m.single_type(&p.ty)).collect()
        else {
            continue;
        };
        let counts: Vec<usize> = dims.iter().map(|&t| m.types[t].count as usize).collect();
        if dims.len() < 2 || r.table.len() != counts.iter().product::<usize>() {
            continue;
        }
        // The tuples, as indexes into each column's type.
        let tuples: Vec<Vec<usize>> = (0..r.table.len())
            .filter(|&i| r.table[i])
            .map(|mut i| {
                let mut t = vec![0; counts.len()];
                for k in (0..counts.len()).rev() {
                    t[k] = i % counts[k];
                    i /= counts[k];
                }
                t
            })
            .collect();
        if tuples.is_empty() {
            continue;
        }
        let rel = Rel {
            r,
            dims: &dims,
            counts: &counts,
            tuples: &tuples,
        };
        let told = lookups(m, &rel, &mut out);
        uncovered(m, &rel, &told, &mut out);
    }
    out
}

/// A relation's data, read off its table.
struct Rel<'a> {
    r: &'a crate::analyse::Rigid,
    /// Each column's type.
    dims: &'a [usize],
    /// How many objects each column's type has.
    counts: &'a [usize],
    /// The tuples, as indexes into each column's type.
    tuples: &'a [Vec<usize>],
}

/// The name of object `k` of type `t`.
fn name(m: &Model, t: usize, k: usize) -> String {
    m.objects[(m.types[t].first + k as u32) as usize - 1]
        .name
        .clone()
}

/// The lookup notes; the (type, object) of each key they say has no entry.
fn lookups(m: &Model, rel: &Rel<'_>, out: &mut Vec<Warning>) -> Vec<(usize, usize)> {
    let Rel {
        r,
        dims,
        counts,
        tuples,
    } = *rel;
    // A lookup from column `key`: one entry per key, but for one with two and one with none.
    // A relation between objects of one type is a graph (roads, neighbours), whose hubs
    // have many entries: no lookup.
    let mut told = Vec::new();
    for key in 0..2 {
        if dims.len() != 2 || dims[0] == dims[1] {
            break;
        }
        let t = dims[key];
        if m.types[t].count < 3 {
            continue;
        }
        let mut per = vec![0usize; counts[key]];
        tuples.iter().for_each(|tu| per[tu[key]] += 1);
        let twice: Vec<usize> = (0..per.len()).filter(|&k| per[k] == 2).collect();
        let none: Vec<usize> = (0..per.len()).filter(|&k| per[k] == 0).collect();
        let ones = per.iter().filter(|&&n| n == 1).count();
        if let ([two], [zero]) = (&twice[..], &none[..]) {
            if ones + 2 == per.len() {
                told.push((t, *zero));
                let param = &r.params[key].name;
                out.push(Warning {
            span: r.name.span(),
            item: ITEM,
            note: format!(
                "relation `{}` gives one entry for each `{param}` but `{}`, which has two, and `{}`, which has none: is `{}` written in a tuple where `{}` was meant? Silence this with `#[allow({ITEM})]` on the relation",
                r.name, name(m, t, *two), name(m, t, *zero), name(m, t, *two), name(m, t, *zero)
            ),
            });
            }
        }
    }
    told
}

/// The note of an object no tuple names, unless `told` says it already.
fn uncovered(m: &Model, rel: &Rel<'_>, told: &[(usize, usize)], out: &mut Vec<Warning>) {
    let Rel {
        r, dims, tuples, ..
    } = *rel;
    // Each type the columns range over: the objects no column of that type names.
    let mut seen_types = Vec::new();
    for &t in dims {
        if seen_types.contains(&t) || m.types[t].count < 3 {
            continue;
        }
        seen_types.push(t);
        let named: std::collections::BTreeSet<usize> = tuples
            .iter()
            .flat_map(|tu| {
                tu.iter()
                    .zip(dims)
                    .filter(|(_, d)| **d == t)
                    .map(|(k, _)| *k)
            })
            .collect();
        let missing: Vec<usize> = (0..m.types[t].count as usize)
            .filter(|k| !named.contains(k))
            .collect();
        if let [k] = missing[..] {
            // Said already, and better, as the lookup's key without an entry.
            if told.contains(&(t, k)) {
                continue;
            }
            out.push(Warning {
            span: r.name.span(),
            item: ITEM,
            note: format!(
            "`{}` is the one {} that no tuple of relation `{}` names, while every other {} is named: is a tuple with `{}` missing? Silence this with `#[allow({ITEM})]` on the relation",
            name(m, t, k), m.types[t].name, r.name, m.types[t].name, name(m, t, k)
            ),
        });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The notes `rigid_data` gives for the relation `rel` over docks d1..d4 and robots r1..r3.
    fn notes(rel: proc_macro2::TokenStream) -> Vec<String> {
        let tokens = quote! { mod d {
            state! {
                type Dock = { d1, d2, d3, d4 };
                type Robot = { r1, r2, r3 };
                #rel
            }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        assert!(errors.is_empty());
        rigid_data(&m).into_iter().map(|w| w.note).collect()
    }

    #[test]
    fn an_object_left_out_and_a_key_given_twice_are_noted_and_a_chain_is_not() {
        let out =
            notes(quote! { rigid road(a: Dock, b: Dock) = { (d1, d2), (d2, d3), (d3, d1) }; });
        assert_eq!(out.len(), 1, "{out:?}");
        assert!(out[0].starts_with("`d4` is the one Dock"), "{out:?}");
        let out =
            notes(quote! { rigid home(r: Robot, d: Dock) = { (r1, d1), (r2, d2), (r2, d3) }; });
        assert!(
            out.iter()
                .any(|n| n.contains("but `r2`, which has two, and `r3`, which has none")),
            "{out:?}"
        );
        let out =
            notes(quote! { rigid next(a: Dock, b: Dock) = { (d1, d2), (d2, d3), (d3, d4) }; });
        assert!(out.is_empty(), "{out:?}");
    }
}
