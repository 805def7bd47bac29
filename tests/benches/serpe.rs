//! SeRPE on generated docks problems of growing size: put container0, at the bottom of pile0,
//! into pile1. Throughput is per expanded node, so criterion's "elem/s" is nodes per second.
//! Medians are what to report; nothing here asserts a time.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use domains::docks::large::{Container, Domain as Docks, Pile, Task};
use domains::docks::sim::{generate, Size};
use rae_core::plan::{PlanOutcome, Serpe};
use std::hint::black_box;

type Planner = Serpe<Docks, 16, 256>;

fn serpe(c: &mut Criterion) {
    let mut g = c.benchmark_group("serpe");
    eprintln!(
        "planner memory: {} bytes (DEPTH 16, LEN 256)",
        std::mem::size_of::<Planner>()
    );
    let task = Task::PutInPile {
        c: Container::nth(0).unwrap(),
        p: Pile::nth(1).unwrap(),
    };
    let mut planner: Box<Planner> = Box::default();
    for (containers, piles, docks, robots) in
        [(6, 4, 2, 1), (12, 6, 3, 2), (24, 8, 4, 3), (48, 12, 6, 3)]
    {
        let s = generate(Size {
            containers,
            piles,
            docks,
            robots,
        })
        .unwrap();
        assert_eq!(planner.run(&task, &s, &[], 1_000_000), PlanOutcome::Found);
        let nodes = planner.nodes() as u64;
        eprintln!(
            "{containers} containers: {nodes} nodes, plan of {} commands",
            planner.plan().len()
        );
        g.throughput(Throughput::Elements(nodes));
        g.bench_with_input(BenchmarkId::from_parameter(containers), &s, |b, s| {
            b.iter(|| planner.run(black_box(&task), black_box(s), &[], 1_000_000))
        });
    }
    g.finish();
}

criterion_group!(benches, serpe);
criterion_main!(benches);
