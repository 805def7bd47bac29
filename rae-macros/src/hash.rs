//! `Domain::HASH`: a fingerprint of the domain, so a host and a controller built from
//! different domains, or from different versions of one, refuse each other at `Hello`.
//!
//! The hash is FNV-1a over a canonical byte encoding of the declarations (names, ranges,
//! storage, arities, declaration order), never over messages or `Debug` text: rewording an
//! error leaves it as it is, while any change to a type, a variable or a signature changes it.
//! A command's declared cost and the weight of its failing outcome are part of it too: the
//! planners on the two ends (UPOM's rollouts, the metrics' efficiency) must agree on them.
//! [`VERSION`] is part of the encoding; raise it whenever the encoding itself changes.
//!
//! What the declarations' encoding leaves out, methods, models, functions and rigid relations,
//! still changes what the two ends do: the host's in-process run it compares with, its planner,
//! the method numbers of the live trace. So [`with_behaviour`] folds in the whole module's
//! tokens, with doc comments left out: a stale firmware image is refused as another domain
//! rather than compared with a run of the new one.

use crate::analyse::{IntKind, Model, ParamInfo, SigKind, Storage, Ty};

/// Version of the encoding below.
const VERSION: u8 = 2;

/// The canonical encoding, written into a byte vector.
#[derive(Default)]
struct Encoder(Vec<u8>);

impl Encoder {
    fn byte(&mut self, b: u8) {
        self.0.push(b);
    }

    fn u32(&mut self, n: u32) {
        self.0.extend_from_slice(&n.to_le_bytes());
    }

    fn i64(&mut self, n: i64) {
        self.0.extend_from_slice(&n.to_le_bytes());
    }

    fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    fn name(&mut self, text: &str) {
        self.len(text.len());
        self.0.extend_from_slice(text.as_bytes());
    }

    fn ty(&mut self, ty: &Ty) {
        match ty {
            Ty::Bool => self.byte(1),
            Ty::Int { lo, hi } => {
                self.byte(2);
                self.i64(*lo);
                self.i64(*hi);
            }
            Ty::Obj(set) => {
                self.byte(3);
                self.len(set.types.len());
                for t in &set.types {
                    self.len(*t);
                }
                self.len(set.syms.len());
                for s in &set.syms {
                    self.u32(*s);
                }
                self.byte(u8::from(set.nil));
            }
        }
    }

    fn storage(&mut self, storage: &Storage) {
        self.byte(match storage {
            Storage::Obj => 1,
            Storage::Bool => 2,
            Storage::Int(IntKind::U8) => 3,
            Storage::Int(IntKind::I8) => 4,
            Storage::Int(IntKind::U16) => 5,
            Storage::Int(IntKind::I16) => 6,
            Storage::Int(IntKind::I32) => 7,
        });
    }

    fn params(&mut self, params: &[ParamInfo]) {
        self.len(params.len());
        for p in params {
            self.name(&p.name.to_string());
            self.ty(&p.ty);
            self.storage(&p.storage);
        }
    }
}

/// The canonical encoding of `m`'s wire-visible declarations.
fn encode(m: &Model) -> Vec<u8> {
    let mut e = Encoder::default();
    e.byte(VERSION);
    e.len(m.types.len());
    for t in &m.types {
        e.name(&t.name.to_string());
        e.u32(t.first);
        e.u32(t.count);
        e.byte(u8::from(t.named));
    }
    e.len(m.objects.len());
    for o in &m.objects {
        e.name(&o.name);
    }
    e.len(m.vars.len());
    for v in &m.vars {
        e.name(&v.name.to_string());
        e.params(&v.params);
        e.ty(&v.ty);
        e.storage(&v.storage);
    }
    e.len(m.commands.len() + m.tasks.len());
    for s in m.commands.iter().chain(&m.tasks) {
        e.byte(match s.kind {
            SigKind::Command => 1,
            SigKind::Task => 2,
            SigKind::Event => 3,
            SigKind::Goal => 4,
        });
        e.name(&s.name.to_string());
        e.params(&s.params);
        if s.kind == SigKind::Command {
            e.u32(u32::from(s.cost));
            e.u32(u32::from(s.failure));
        }
    }
    capacities_and_given(m, &mut e);
    e.0
}

/// Capacity types and rigid declarations given per problem, as a section of their own that a
/// domain without them leaves out (its hash is what it was before they existed). The section
/// changes the hash whenever a type becomes a capacity or a variable becomes rigid: both
/// change the wire (a `Fact` variant fewer, objects refused past an active count).
fn capacities_and_given(m: &Model, e: &mut Encoder) {
    let capacities: Vec<usize> = (0..m.types.len())
        .filter(|t| m.types[*t].capacity)
        .collect();
    let given: Vec<(usize, bool)> = (0..m.vars.len())
        .filter_map(|v| m.vars[v].rigid.map(|r| (v, r.relation)))
        .collect();
    if capacities.is_empty() && given.is_empty() {
        return;
    }
    e.byte(0xC0);
    e.len(capacities.len());
    for t in capacities {
        e.len(t);
    }
    e.len(given.len());
    for (v, relation) in given {
        e.len(v);
        e.byte(u8::from(relation));
    }
}

/// FNV-1a (32 bits) of `bytes`, from `h`.
fn fnv(h: u32, bytes: &[u8]) -> u32 {
    bytes
        .iter()
        .fold(h, |h, b| (h ^ u32::from(*b)).wrapping_mul(0x0100_0193))
}

/// FNV-1a (32 bits) of the canonical encoding.
pub fn domain_hash(m: &Model) -> u32 {
    fnv(0x811c_9dc5, &encode(m))
}

/// `hash` with the module's tokens folded in: every token but doc comments (`#[doc = ..]`,
/// which `///` becomes) and `#[allow(..)]`, by kind and text, so spacing and spans do not
/// count.
pub fn with_behaviour(hash: u32, module: &proc_macro2::TokenStream) -> u32 {
    let mut e = Encoder(hash.to_le_bytes().to_vec());
    tokens(&mut e, module.clone());
    fnv(0x811c_9dc5, &e.0)
}

fn tokens(e: &mut Encoder, stream: proc_macro2::TokenStream) {
    use proc_macro2::{Delimiter, TokenTree};
    let mut iter = stream.into_iter().peekable();
    while let Some(tree) = iter.next() {
        match tree {
            TokenTree::Punct(p) if p.as_char() == '#' => {
                // `#[doc ..]` or `#![doc ..]`: skipped whole.
                let bang = matches!(iter.peek(), Some(TokenTree::Punct(q)) if q.as_char() == '!');
                let mut ahead = iter.clone();
                if bang {
                    ahead.next();
                }
                if let Some(TokenTree::Group(g)) = ahead.peek() {
                    // An `allow` silences a warning: no behaviour either.
                    let doc = g.delimiter() == Delimiter::Bracket
                        && matches!(g.stream().into_iter().next(),
                            Some(TokenTree::Ident(i)) if i == "doc" || i == "allow");
                    if doc {
                        ahead.next();
                        iter = ahead;
                        continue;
                    }
                }
                e.byte(b'#');
            }
            TokenTree::Punct(p) => {
                e.byte(b'p');
                e.u32(u32::from(p.as_char()));
            }
            TokenTree::Ident(i) => {
                e.byte(b'i');
                e.name(&i.to_string());
            }
            TokenTree::Literal(l) => {
                e.byte(b'l');
                e.name(&l.to_string());
            }
            TokenTree::Group(g) => {
                e.byte(match g.delimiter() {
                    Delimiter::Parenthesis => b'(',
                    Delimiter::Brace => b'{',
                    Delimiter::Bracket => b'[',
                    Delimiter::None => b'_',
                });
                tokens(e, g.stream());
                e.byte(b'}');
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    fn hash_of(state: proc_macro2::TokenStream) -> u32 {
        hash_with(state, quote! { move_to(r: Robot, l: Location); })
    }

    fn hash_with(state: proc_macro2::TokenStream, actions: proc_macro2::TokenStream) -> u32 {
        let tokens = quote! { mod d {
            state! { #state }
            action! { #actions }
        } };
        let mut errors = Vec::new();
        let d = crate::parse::domain(tokens, &mut errors).unwrap();
        let m = crate::analyse::analyse(&d.decls, &mut errors);
        assert!(errors.is_empty());
        domain_hash(&m)
    }

    fn behaviour(module: proc_macro2::TokenStream) -> u32 {
        with_behaviour(7, &module)
    }

    #[test]
    fn a_method_or_an_effect_changes_the_behaviour_hash_but_docs_allows_and_spacing_do_not() {
        let base = behaviour(quote! {
            state! { at(r: Robot) -> Option<Location> = nil; }
            method! { m_go(r: Robot, l: Location) for go(r, l) { move_to(r, l); } }
        });
        let documented = behaviour(quote! {
            /// Where each robot is.
            state! { at(r: Robot) -> Option<Location> = nil; }
            #[doc = "Goes."]
            method! { #[allow(claim_written_by_hand)] m_go(r: Robot, l: Location) for go(r, l) {  move_to(r,l) ; } }
        });
        let another_method = behaviour(quote! {
            state! { at(r: Robot) -> Option<Location> = nil; }
            method! { m_go(r: Robot, l: Location) for go(r, l) { move_to(r, l); } }
            method! { m_stay(r: Robot, l: Location) for go(r, l) { } }
        });
        let another_step = behaviour(quote! {
            state! { at(r: Robot) -> Option<Location> = nil; }
            method! { m_go(r: Robot, l: Location) for go(r, l) { move_to(r, l); move_to(r, l); } }
        });
        assert_eq!(base, documented);
        assert_ne!(base, another_method);
        assert_ne!(base, another_step);
        assert_ne!(
            base,
            with_behaviour(
                8,
                &quote! {
                    state! { at(r: Robot) -> Option<Location> = nil; }
                    method! { m_go(r: Robot, l: Location) for go(r, l) { move_to(r, l); } }
                }
            )
        );
    }

    #[test]
    fn docs_do_not_change_the_hash_but_ranges_and_storage_do() {
        let base = hash_of(quote! {
            type Robot = { r1 };
            type Location = { l1, l2 };
            battery(r: Robot) -> u8 in 0..=100 = 100;
        });
        let documented = hash_of(quote! {
            /// Robots, reworded.
            type Robot = { r1 };
            /// Places.
            type Location = { l1, l2 };
            /// Charge.
            battery(r: Robot) -> u8 in 0..=100 = 100;
        });
        let narrower = hash_of(quote! {
            type Robot = { r1 };
            type Location = { l1, l2 };
            battery(r: Robot) -> u8 in 0..=99 = 99;
        });
        let wider_storage = hash_of(quote! {
            type Robot = { r1 };
            type Location = { l1, l2 };
            battery(r: Robot) -> u16 in 0..=100 = 100;
        });
        assert_eq!(base, documented);
        assert_ne!(base, narrower);
        assert_ne!(base, wider_storage);
    }

    #[test]
    fn a_capacity_and_a_rigid_given_per_problem_change_the_hash() {
        let counted = hash_of(quote! {
            type Robot = 4;
            type Location = { l1, l2 };
            dist(a: Location, b: Location) -> u8 in 0..=9;
        });
        let capacity = hash_of(quote! {
            type Robot = ..=4;
            type Location = { l1, l2 };
            dist(a: Location, b: Location) -> u8 in 0..=9;
        });
        let given = hash_of(quote! {
            type Robot = 4;
            type Location = { l1, l2 };
            rigid dist(a: Location, b: Location) -> u8 in 0..=9;
        });
        let relation = hash_of(quote! {
            type Robot = 4;
            type Location = { l1, l2 };
            rigid dist(a: Location, b: Location);
        });
        assert_ne!(counted, capacity);
        assert_ne!(counted, given);
        assert_ne!(given, relation);
        assert_ne!(capacity, given);
    }

    #[test]
    fn costs_and_outcome_weights_change_the_hash() {
        let state = quote! {
            type Robot = { r1 };
            type Location = { l1, l2 };
            loc(r: Robot) -> Option<Location> = nil;
        };
        let hash = |actions| hash_with(state.clone(), actions);
        let base = hash(quote! {
            move_to(r: Robot, l: Location) cost 2
            pre: loc(r) != l
            eff 0.9 { loc(r) = l; } | 0.1 fail
        });
        let same = hash(quote! {
            /// Documented.
            move_to(r: Robot, l: Location) cost 2
            pre: loc(r) != l
            eff 0.9 { loc(r) = l; } | 0.1 fail
        });
        let dearer = hash(quote! {
            move_to(r: Robot, l: Location) cost 3
            pre: loc(r) != l
            eff 0.9 { loc(r) = l; } | 0.1 fail
        });
        let surer = hash(quote! {
            move_to(r: Robot, l: Location) cost 2
            pre: loc(r) != l
            eff 0.95 { loc(r) = l; } | 0.05 fail
        });
        let deterministic = hash(quote! {
            move_to(r: Robot, l: Location) cost 2
            pre: loc(r) != l
            eff { loc(r) = l; }
        });
        assert_eq!(base, same);
        assert_ne!(base, dearer);
        assert_ne!(base, surer);
        assert_ne!(base, deterministic);
    }
}
