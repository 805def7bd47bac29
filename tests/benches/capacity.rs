//! A capacity domain against exactly-sized ones: SeRPE on the same random blocks-world problem
//! (seed 1) of 10 and 100 blocks, planned in `blocks::b10` / `b100` (the type holds exactly that
//! many blocks) and in `blocks::upto400` (`type Block = ..=400;`, the problem activating the
//! first 10 or 100; and 25, 50 and all 400 blocks, for the per-node cost and the ratio to
//! GTPyhop at every size, `scripts/blocks/gtpyhop_bench.py`). The plans are the same; what
//! differs is the price of the capacity: wider objects (`Obj(u16)` past 254), a state laid out
//! for 400 blocks, scans bounded at run time.
//! Medians are what to report (the ratio of the two at each size); nothing here asserts a time.

use criterion::{BenchmarkId, Criterion, Throughput};
use domains::blocks::{b10, b100, upto400};
use rae_core::plan::{PlanOutcome, Serpe};
use std::hint::black_box;

/// The cases: the domain, a label, the blocks, the plan bound and the problem.
macro_rules! cases {
    ($each:ident, $($arg:expr),*) => {
        $each!($($arg,)* b10, "exact", 10, 256, b10::problem(1));
        $each!($($arg,)* upto400, "upto400", 10, 256, upto400::problem::<10>(1).expect("10 blocks fit in 400"));
        $each!($($arg,)* b100, "exact", 100, 1024, b100::problem(1));
        $each!($($arg,)* upto400, "upto400", 100, 1024, upto400::problem::<100>(1).expect("100 blocks fit in 400"));
        $each!($($arg,)* upto400, "upto400", 25, 256, upto400::problem::<25>(1).expect("25 blocks fit in 400"));
        $each!($($arg,)* upto400, "upto400", 50, 512, upto400::problem::<50>(1).expect("50 blocks fit in 400"));
        $each!($($arg,)* upto400, "upto400", 400, 4096, upto400::problem::<400>(1).expect("400 blocks fit in 400"));
    };
}

macro_rules! bench {
    ($g:expr, $m:ident, $label:literal, $n:literal, $len:literal, $state:expr) => {{
        let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
        let task = $m::Task::MoveBlocks {};
        let s = $state;
        assert_eq!(planner.run(&task, &s, &[], 1_000_000), PlanOutcome::Found);
        let nodes = planner.nodes() as u64;
        eprintln!(
            "{} at {} blocks: {nodes} nodes, plan of {} commands, state {} bytes, planner {} bytes",
            $label,
            $n,
            planner.plan().len(),
            std::mem::size_of::<$m::State>(),
            std::mem::size_of_val(&*planner)
        );
        $g.throughput(Throughput::Elements(nodes));
        $g.bench_with_input(BenchmarkId::new($label, $n), &s, |b, s| {
            b.iter(|| planner.run(black_box(&task), black_box(s), &[], 1_000_000))
        });
    }};
}

/// `CAPACITY_PLANS=k CAPACITY_CASE=upto400/10`: plans that case `k` times and nothing else,
/// for an instruction count that the machine's load does not move (run under
/// `valgrind --tool=cachegrind --cache-sim=no` with two values of `k`; the difference over
/// the difference of `k` is one plan).
macro_rules! count {
    ($case:expr, $plans:expr, $m:ident, $label:literal, $n:literal, $len:literal, $state:expr) => {{
        if $case == concat!($label, "/", $n) {
            let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
            let task = $m::Task::MoveBlocks {};
            let s = $state;
            for _ in 0..$plans {
                assert_eq!(
                    planner.run(black_box(&task), black_box(&s), &[], 1_000_000),
                    PlanOutcome::Found
                );
            }
        }
    }};
}

fn capacity(c: &mut Criterion) {
    let mut g = c.benchmark_group("capacity");
    cases!(bench, g);
    g.finish();
}

fn main() {
    // A planner of 4096 steps is some 400 KB: build it on a roomy stack.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(|| {
            if let Ok(plans) = std::env::var("CAPACITY_PLANS") {
                let plans: u32 = plans.parse().expect("CAPACITY_PLANS is a number");
                let case = std::env::var("CAPACITY_CASE").unwrap_or_default();
                cases!(count, case, plans);
                return;
            }
            let mut c = Criterion::default().configure_from_args();
            capacity(&mut c);
            c.final_summary();
        })
        .expect("a thread")
        .join()
        .expect("the benchmarks ran");
}
