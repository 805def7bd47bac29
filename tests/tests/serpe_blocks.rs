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

/// GTPyhop's blocks-world methods (`m_moveblocks` with `status` and `is_done`), run directly
/// on arrays: the plan its depth-first search returns, since each of its methods returns one
/// decomposition. Entry `i` of `pos`/`goal` is what block `i` sits on, `None` the table.
fn gtpyhop_plan(
    mut pos: Vec<Option<usize>>,
    goal: &[Option<usize>],
) -> Vec<(bool, usize, Option<usize>)> {
    // is_done: on its goal place, and so is everything under it, down the tower.
    fn is_done(pos: &[Option<usize>], goal: &[Option<usize>], mut b: usize) -> bool {
        loop {
            if pos[b] != goal[b] {
                return false;
            }
            match pos[b] {
                None => return true,
                Some(under) => b = under,
            }
        }
    }
    let clear = |pos: &[Option<usize>], b: usize| !pos.contains(&Some(b));
    // Each move: (taken from a block, block, where it goes), as get/put will expand it.
    let mut plan = Vec::new();
    loop {
        let n = pos.len();
        let status_ready = |b: usize, pos: &[Option<usize>]| {
            !is_done(pos, goal, b)
                && clear(pos, b)
                && match goal[b] {
                    None => true,
                    Some(g) => is_done(pos, goal, g) && clear(pos, g),
                }
        };
        let next = (0..n)
            .find(|&b| status_ready(b, &pos))
            .map(|b| (b, goal[b]))
            .or_else(|| {
                (0..n)
                    .find(|&b| !is_done(&pos, goal, b) && clear(&pos, b) && pos[b].is_some())
                    .map(|b| (b, None))
            });
        let Some((b, dest)) = next else {
            return plan;
        };
        plan.push((pos[b].is_some(), b, dest));
        pos[b] = dest;
    }
}

/// SeRPE's plans for `move_blocks` are GTPyhop's, command for command, on ten problems of
/// each size.
macro_rules! same_as_gtpyhop {
    ($m:ident, $len:literal, $seeds:expr) => {{
        use $m::{Block, Command};
        let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
        let mut same = 0;
        for seed in $seeds {
            let s0 = $m::problem(seed);
            let at = |o: Option<_>| o.and_then(Block::index);
            let pos: Vec<_> = Block::iter().map(|b| at(s0.pos(b))).collect();
            let goal: Vec<_> = Block::iter().map(|b| at(s0.goal(b))).collect();
            let block = |i: usize| Block::nth(i).unwrap();
            let mut want = Vec::new();
            let mut now = pos.clone();
            for (from_block, b, dest) in gtpyhop_plan(pos, &goal) {
                want.push(match (from_block, now[b]) {
                    (true, Some(c)) => Command::Unstack {
                        b: block(b),
                        c: block(c),
                    },
                    _ => Command::Pickup { b: block(b) },
                });
                want.push(match dest {
                    None => Command::Putdown { b: block(b) },
                    Some(c) => Command::Stack {
                        b: block(b),
                        c: block(c),
                    },
                });
                now[b] = dest;
            }
            let outcome = planner.run(&$m::Task::MoveBlocks {}, &s0, &[], 1_000_000);
            assert_eq!(outcome, PlanOutcome::Found, "seed {seed}");
            assert_eq!(planner.plan(), &want[..], "seed {seed}");
            same += 1;
        }
        same
    }};
}

#[test]
fn plans_are_gtpyhops() {
    big_stack(|| {
        let same = same_as_gtpyhop!(b10, 256, 1..=10)
            + same_as_gtpyhop!(b100, 1024, 1..=10)
            + same_as_gtpyhop!(b400, 4096, 1..=10);
        assert_eq!(same, 30);
    });
}
