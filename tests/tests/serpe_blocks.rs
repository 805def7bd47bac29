//! SeRPE on random blocks-world problems: every plan found replays, against the commands'
//! models alone, to a state where each block is in its goal place.

use domains::blocks::{b10, b100, b400};
use rae_core::plan::{replay, PlanOutcome, Serpe};

/// Plans for `move_blocks` on the problems of `seeds` and checks each plan by replaying it.
macro_rules! check {
    ($m:ident, $len:literal, $seeds:expr) => {{
        let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
        for seed in $seeds {
            let s0 = $m::problem(seed);
            let outcome = planner.run(&$m::Task::MoveBlocks {}, &s0, &[], 1_000_000);
            assert_eq!(outcome, PlanOutcome::Found, "seed {seed}");
            let end = replay::<$m::Domain>(&s0, planner.plan()).expect("the plan replays");
            assert!(
                $m::solved(&end),
                "seed {seed}: the plan leaves a block out of place"
            );
            // Every move is two commands; a block moves at most twice (to the table, then to
            // its place), as in the algorithm.
            assert!(
                planner.plan().len() <= 4 * $m::Block::iter().count(),
                "seed {seed}"
            );
        }
    }};
}

fn big_stack(f: impl FnOnce() + Send + 'static) {
    // A planner of 4096 steps is some 400 KB: keep it off a test thread's stack.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(f)
        .expect("a thread")
        .join()
        .expect("the check passes");
}

#[test]
fn ten_blocks() {
    big_stack(|| check!(b10, 256, 1..=20));
}

#[test]
fn a_hundred_blocks() {
    big_stack(|| check!(b100, 1024, 1..=5));
}

#[test]
fn four_hundred_blocks() {
    big_stack(|| check!(b400, 4096, 1..=3));
}

#[test]
fn problems_are_random_and_seeded() {
    assert_eq!(b100::problem(7), b100::problem(7));
    assert_ne!(b100::problem(7), b100::problem(8));
    // Some blocks start out of place, so there is something to plan.
    assert!(!b10::solved(&b10::problem(1)));
}
