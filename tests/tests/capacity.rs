//! Capacity types and rigid declarations given per problem, on the domains that use them: the
//! blocks world up to 400 blocks plans exactly as the exactly-sized domains do, and the
//! chargeable robot's map is given when its state is built.

use domains::blocks::{b10, b100, upto400};
use domains::charger;
use rae_core::plan::{replay, PlanOutcome, Serpe};
use rae_core::Instances;

fn big_stack(f: impl FnOnce() + Send + 'static) {
    // A planner of 4096 steps is some 400 KB: keep it off a test thread's stack.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(f)
        .expect("a thread")
        .join()
        .expect("the check passes");
}

/// The plan and node count of `move_blocks` from `s0`, replayed to a solved state.
macro_rules! plan {
    ($m:ident, $len:literal, $s0:expr) => {{
        let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
        let s0 = $s0;
        let outcome = planner.run(&$m::Task::MoveBlocks {}, &s0, &[], 1_000_000);
        assert_eq!(outcome, PlanOutcome::Found);
        let end = replay::<$m::Domain>(&s0, planner.plan()).expect("the plan replays");
        assert!($m::solved(&end));
        let plan: Vec<String> = planner.plan().iter().map(|c| c.to_string()).collect();
        (plan, planner.nodes())
    }};
}

#[test]
fn the_capacity_domain_plans_what_the_exactly_sized_one_plans() {
    big_stack(|| {
        for seed in 1..=10 {
            let exact = plan!(b10, 256, b10::problem(seed));
            let capacity = plan!(upto400, 256, upto400::problem::<10>(seed).unwrap());
            assert_eq!(exact, capacity, "seed {seed}: same plan, same nodes");
        }
        for seed in 1..=2 {
            let exact = plan!(b100, 1024, b100::problem(seed));
            let capacity = plan!(upto400, 1024, upto400::problem::<100>(seed).unwrap());
            assert_eq!(exact, capacity, "seed {seed}");
        }
    });
}

#[test]
fn blocks_past_the_active_count_are_no_blocks_of_the_problem() {
    use upto400::*;
    let s = problem::<10>(3).unwrap();
    assert_eq!(Block::count(&s), 10);
    let b9 = Block::nth(9).unwrap();
    let b10 = Block::nth(10).unwrap();
    // A fact naming block 10, or putting a block on it, is refused; the state is unchanged.
    let mut t = s.clone();
    assert!(t
        .apply(&Fact::Clear {
            b: b10,
            value: true
        })
        .is_err());
    assert!(t.apply(&Fact::Pos { b: b9, value: b10 }).is_err());
    assert_eq!(t, s);
    // Block 10 is clear and on the table by default: `get(b10)` would be applicable, were it
    // a block of the problem.
    assert_eq!(s.pos(b10), Some(TABLE));
    assert_eq!(
        Instances::<Domain>::new(&Task::Get { b: b10 }, &s).count(),
        0
    );
    let full = State::default();
    assert_eq!(
        Instances::<Domain>::new(&Task::Get { b: b10 }, &full).count(),
        1
    );
    // A capacity is a bound the problem is checked against.
    assert_eq!(
        problem::<401>(1).unwrap_err(),
        BuildError::Count {
            ty: "Block",
            count: 401,
            capacity: 400
        }
    );
}

#[test]
fn copying_a_state_into_another_copies_the_active_objects_of_either() {
    use upto400::*;
    let small = problem::<10>(1).unwrap();
    let large = problem::<100>(2).unwrap();
    let mut t = large.clone();
    t.clone_from(&small);
    assert_eq!(
        t, small,
        "the blocks 10..100 of `large` are back at their defaults"
    );
    let mut u = small.clone();
    u.clone_from(&large);
    assert_eq!(u, large);
    assert_eq!(Block::count(&u), 100);
}

#[test]
fn a_fact_past_the_active_count_is_decoded_and_then_refused() {
    use rae_core::wire::Codec;
    use upto400::*;
    let s = problem::<10>(3).unwrap();
    let fact = Fact::Clear {
        b: Block::nth(10).unwrap(),
        value: true,
    };
    let mut buf = [0u8; 16];
    let mut w = rae_core::wire::Writer::new(&mut buf);
    fact.encode(&mut w).unwrap();
    let n = w.len();
    let mut r = rae_core::wire::Reader::new(&buf[..n]);
    let decoded = Fact::decode(&mut r).expect("block 10 is within the capacity");
    let mut t = s.clone();
    assert!(<Domain as rae_core::Domain>::apply(&mut t, &decoded).is_err());
    assert_eq!(t, s);
}

#[test]
fn the_charger_map_is_given_when_the_state_is_built() {
    use charger::*;
    // A map with a shortcut from l1 to l5.
    let ring = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0)];
    let s = State::build(Counts {}, &map(&ring)).unwrap();
    assert_eq!(s.dist(L1, L5), Some(1));
    assert_eq!(s.dist(L1, L3), Some(2));
    assert_eq!(s.dist(L2, L2), Some(0));
    // The line map of the seeded problems.
    let (line, _, _) = sim::generate(1);
    assert_eq!(line.dist(L1, L5), Some(4));
    assert_eq!(line.dist(L4, L2), Some(2));
    // Unconnected places are 4 apart.
    let s = State::build(Counts {}, &map(&[(0, 1)])).unwrap();
    assert_eq!(s.dist(L1, L3), Some(4));
    assert_eq!(s.dist(L1, L2), Some(1));
}
