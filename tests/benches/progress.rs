//! Benchmarks of the acting engine on the fetch domain. Medians are what to report; nothing
//! here asserts a time.
//!
//! - `progress/waiting`: one `Rae::step` whose only Progress finds its command still running.
//! - `progress/trigger`: one `Rae::step` whose Progress resumes a frame to its next command.
//! - `scenario/found-later`: a whole run (17 steps, 7 commands); throughput is per step.
//! - `instances/m_search`: Instances(M, search(r1, c2), ξ), first candidate.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use domains::fetch::sim::{FetchWorld, FOUND_LATER};
use domains::fetch::{Command, Domain as Fetch, State, Task, C2, R1};
use rae_core::acting::sim::Sim;
use rae_core::{CommandId, Input, Instances, Platform, Rae};
use std::convert::Infallible;
use std::hint::black_box;

/// A platform that takes commands and never answers, with an optional task to hand over.
struct Silent(Option<Task>);

impl Platform<Fetch> for Silent {
    type Error = Infallible;
    fn trigger(&mut self, _: CommandId, _: &Command) -> Result<(), Infallible> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.0.take().map(Input::Task)
    }
}

fn fetching() -> Rae<Fetch, 4, 16> {
    let mut rae = Rae::new(State::default());
    // Read fetch(r1, c2) and push m-search; the next step triggers move-to.
    rae.step(&mut Silent(Some(Task::Fetch { r: R1, c: C2 })), &mut ());
    rae
}

fn progress(c: &mut Criterion) {
    let mut g = c.benchmark_group("progress");
    let mut waiting = fetching();
    waiting.step(&mut Silent(None), &mut ());
    g.bench_function("waiting", |b| {
        b.iter(|| waiting.step(black_box(&mut Silent(None)), &mut ()))
    });
    let ready = fetching();
    g.bench_function("trigger", |b| {
        b.iter_batched_ref(
            || ready.clone(),
            |rae| rae.step(black_box(&mut Silent(None)), &mut ()),
            BatchSize::SmallInput,
        )
    });
    g.finish();

    let mut g = c.benchmark_group("scenario");
    let steps = {
        let mut rae: Rae<Fetch, 4, 16> = Rae::new(FOUND_LATER.initial_state());
        let mut sim: Sim<'_, Fetch, FetchWorld> =
            Sim::new(FOUND_LATER.world(), FOUND_LATER.script()).unwrap();
        sim.run(&mut rae, &mut (), 200) + 1
    };
    g.throughput(Throughput::Elements(steps as u64));
    g.bench_function("found-later", |b| {
        b.iter(|| {
            let mut rae: Rae<Fetch, 4, 16> = Rae::new(FOUND_LATER.initial_state());
            let mut sim: Sim<'_, Fetch, FetchWorld> =
                Sim::new(FOUND_LATER.world(), FOUND_LATER.script()).unwrap();
            sim.run(&mut rae, &mut (), 200)
        })
    });
    g.finish();

    let state = State::default();
    let task = Task::Search { r: R1, c: C2 };
    c.bench_function("instances/m_search", |b| {
        b.iter(|| Instances::<Fetch>::new(black_box(&task), black_box(&state)).next())
    });
}

criterion_group!(benches, progress);
criterion_main!(benches);
