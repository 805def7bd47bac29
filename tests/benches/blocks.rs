//! SeRPE on random blocks-world problems of 10, 100 and 400 blocks (seed 1 each). Throughput is
//! per expanded node, so criterion's "elem/s" is nodes per second; the time is per plan.
//! Medians are what to report; nothing here asserts a time.

use criterion::{BenchmarkId, Criterion, Throughput};
use domains::blocks::{b10, b100, b400};
use rae_core::plan::{PlanOutcome, Serpe};
use std::hint::black_box;

macro_rules! bench {
    ($g:expr, $m:ident, $n:literal, $len:literal) => {{
        let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
        let task = $m::Task::MoveBlocks {};
        let s = $m::problem(1);
        assert_eq!(planner.run(&task, &s, &[], 1_000_000), PlanOutcome::Found);
        let nodes = planner.nodes() as u64;
        eprintln!(
            "{} blocks: {nodes} nodes, plan of {} commands, planner {} bytes",
            $n,
            planner.plan().len(),
            std::mem::size_of_val(&*planner)
        );
        $g.throughput(Throughput::Elements(nodes));
        $g.bench_with_input(BenchmarkId::from_parameter($n), &s, |b, s| {
            b.iter(|| planner.run(black_box(&task), black_box(s), &[], 1_000_000))
        });
    }};
}

/// `BLOCKS_PLANS=k BLOCKS_N=400`: plans that problem `k` times and nothing else, for an
/// instruction count that the machine's load does not move (run under
/// `valgrind --tool=cachegrind --cache-sim=no` with two values of `k`; the difference over the
/// difference of `k` is one plan).
macro_rules! count {
    ($which:expr, $plans:expr, $m:ident, $n:literal, $len:literal) => {{
        if $which == stringify!($n) {
            let mut planner: Box<Serpe<$m::Domain, 4, $len>> = Box::default();
            let task = $m::Task::MoveBlocks {};
            let s = $m::problem(1);
            for _ in 0..$plans {
                assert_eq!(
                    planner.run(black_box(&task), black_box(&s), &[], 1_000_000),
                    PlanOutcome::Found
                );
            }
        }
    }};
}

fn blocks(c: &mut Criterion) {
    let mut g = c.benchmark_group("blocks");
    bench!(g, b10, 10, 256);
    bench!(g, b100, 100, 1024);
    bench!(g, b400, 400, 4096);
    g.finish();
}

fn main() {
    // A planner of 4096 steps is some 400 KB: build it on a roomy stack.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(|| {
            if let Ok(plans) = std::env::var("BLOCKS_PLANS") {
                let plans: u32 = plans.parse().expect("BLOCKS_PLANS is a number");
                let n = std::env::var("BLOCKS_N").unwrap_or_default();
                count!(n, plans, b10, 10, 256);
                count!(n, plans, b100, 100, 1024);
                count!(n, plans, b400, 400, 4096);
                return;
            }
            let mut c = Criterion::default().configure_from_args();
            blocks(&mut c);
            c.final_summary();
        })
        .expect("a thread")
        .join()
        .expect("the benchmarks ran");
}
