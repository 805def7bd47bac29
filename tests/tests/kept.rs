//! Kept derived functions (`rae-macros/src/codegen/kept.rs`): the blocks world's recursive
//! `done(b)`, kept in the state as a value per block, agrees with its loop after every fact:
//! the facts of a plan, arbitrary ones (goals that cycle, blocks on themselves), a fact and the
//! one that undoes it, and in a capacity type with only some blocks active. Ten blocks keep
//! nothing (a word of objects or fewer).

use domains::blocks::{b100, upto400, Xorshift};
use rae_core::Domain;

/// Applies `steps` random facts to `s` (any block, any value of its range, so towers that
/// cycle too), through `apply` or `swap` and its undo, checking the kept values after each.
macro_rules! walk {
    ($m:ident, $s:expr, $blocks:expr, $rng:expr, $steps:expr) => {{
        let s: &mut $m::State = $s;
        let rng: &mut Xorshift = $rng;
        assert!(s.__rae_kept_current(), "a problem's state keeps its values");
        let at = |i: usize| $m::Block::nth(i).expect("in the type");
        for step in 0..$steps {
            let b = at(rng.below($blocks));
            let place = match rng.below($blocks + 2) {
                k if k < $blocks => at(k),
                k if k == $blocks => $m::TABLE,
                _ => $m::HAND,
            };
            let fact = match rng.below(4) {
                0 => $m::Fact::Pos { b, value: place },
                1 => $m::Fact::Clear {
                    b,
                    value: rng.below(2) == 0,
                },
                2 if place != $m::HAND => $m::Fact::Goal { b, value: place },
                _ => $m::Fact::Pos { b, value: place },
            };
            if rng.below(3) == 0 {
                let before = s.clone();
                let undo = <$m::Domain as Domain>::swap(s, &fact).expect("in range");
                assert!(s.__rae_kept_agree(), "step {step}: after {fact}");
                <$m::Domain as Domain>::apply(s, &undo).expect("in range");
                assert_eq!(*s, before, "step {step}: undone");
            } else {
                let _ = s.apply(&fact);
            }
            assert!(s.__rae_kept_current(), "step {step}: after {fact}");
            assert!(s.__rae_kept_agree(), "step {step}: after {fact}");
        }
    }};
}

#[test]
fn kept_values_follow_every_fact() {
    let mut rng = Xorshift::new(11);
    for seed in 1..=10 {
        let mut s = b100::problem(seed);
        walk!(b100, &mut s, 100, &mut rng, 400);
    }
}

#[test]
fn kept_values_follow_every_fact_in_a_capacity_type() {
    let mut rng = Xorshift::new(12);
    for seed in 1..=5 {
        let mut s = upto400::problem::<100>(seed).expect("100 blocks fit in 400");
        walk!(upto400, &mut s, 100, &mut rng, 400);
    }
}

#[test]
fn a_problem_of_a_word_of_blocks_or_fewer_keeps_nothing() {
    // 25 of the 400: the loops and scans are short, so the state keeps nothing, and stays so.
    let mut s = upto400::problem::<25>(1).expect("25 blocks fit in 400");
    assert!(!s.__rae_kept_current());
    let b = upto400::Block::nth(3).expect("a block");
    s.apply(&upto400::Fact::Pos {
        b,
        value: upto400::TABLE,
    })
    .expect("in range");
    assert!(!s.__rae_kept_current());
    assert!(upto400::problem::<65>(1)
        .expect("65 blocks fit in 400")
        .__rae_kept_current());
}

#[test]
fn a_state_no_fact_touched_reads_the_loops() {
    // `State::INITIAL` keeps nothing yet: the loops answer until a fact recomputes them all.
    let mut s = b100::State::INITIAL;
    assert!(!s.__rae_kept_current());
    let b = b100::Block::nth(0).expect("a block");
    s.apply(&b100::Fact::Clear { b, value: true })
        .expect("in range");
    assert!(s.__rae_kept_current());
    assert!(s.__rae_kept_agree());
}
