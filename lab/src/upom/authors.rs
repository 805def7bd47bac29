//! `lab upom --authors`: the UPOM authors' chargeable-robot problems as they are
//! ([`domains::cr`]), acted on by plain RAE (first applicable, their RAE without a planner)
//! and by our UPOM with their semantics ([`Semantics::AUTHORS`]) and their utility
//! (efficiency), at 5, 25 and 100 rollouts, with our semantics at 100 beside; their metrics
//! ([`Metrics`]) over a number of seeds per problem.

use domains::cr::{self, problems::Problem};
use rae_core::acting::sim::{Script, Sim};
use rae_core::plan::{Semantics, Upom, Utility};
use rae_core::{Choose, Coroutine as _, InstanceId, Instances, Parents, Rae};
use rae_host::upom::{Metrics, Row, Timed};
use std::time::Duration;

/// The problems the issue compared first: the default of `--authors`.
pub const PROBLEMS: [u32; 6] = [3, 35, 50, 100, 110, 120];

/// The choosers of a row, by name.
pub const CHOOSERS: [&str; 5] = [
    "plain RAE",
    "UPOM 5",
    "UPOM 25",
    "UPOM 100",
    "UPOM 100, ours",
];

/// The most ticks a run may take: their longest problems end within 150.
const TICKS: u32 = 1000;

/// Chooser `k` of [`CHOOSERS`], drawing from `seed`.
fn chooser(k: usize, seed: u64) -> Box<dyn Choose<cr::Domain>> {
    let upom = |n: u32, semantics: Semantics| {
        let mut u = Box::new(Upom::<cr::Domain, 32, 4096>::new(
            n,
            Utility::Efficiency,
            seed,
        ));
        u.sense = cr::sense;
        u.semantics = semantics;
        // Their heuristic where their semantics cut a rollout off (50 past the choice).
        if semantics.depth.is_some() {
            u.heuristic = cr::heuristic;
        }
        u
    };
    match k {
        0 => Box::new(rae_core::FirstApplicable),
        1..=3 => upom([5, 25, 100][k - 1], Semantics::AUTHORS),
        _ => upom(100, Semantics::OURS),
    }
}

/// One run of `problem` with `chooser`, the world's draws from `seed`: its metrics, and how
/// many tasks it had.
pub fn run<C: Choose<cr::Domain>>(
    problem: &Problem,
    chooser: &mut C,
    seed: u64,
) -> Metrics<cr::Domain> {
    let xi = problem.state();
    let tasks = problem.tasks();
    let mut metrics = Metrics::starting_in(xi.clone());
    let mut rae = Rae::<cr::Domain, 2, 32>::new(xi);
    let mut sim: Sim<'_, cr::Domain, _> =
        Sim::new(problem.world(seed), Script::tasks(&tasks)).expect("no faults");
    sim.run_with(&mut rae, &mut metrics, chooser, TICKS);
    metrics
}

/// A chooser that times the decisions between two candidates or more, which their RAE plans
/// (a single candidate it takes without planning, as [`Semantics::AUTHORS`] does).
struct Planned(Timed<cr::Domain>);

impl Choose<cr::Domain> for Planned {
    fn choose(
        &mut self,
        task: &cr::Task,
        state: &cr::State,
        tried: &[InstanceId],
    ) -> Option<cr::Method> {
        self.choose_within(task, state, tried, Parents::none())
    }

    fn choose_within(
        &mut self,
        task: &cr::Task,
        state: &cr::State,
        tried: &[InstanceId],
        parents: Parents<'_, cr::Domain>,
    ) -> Option<cr::Method> {
        let candidates = Instances::<cr::Domain>::new(task, state)
            .filter(|m| !tried.contains(&m.instance()))
            .count();
        if candidates < 2 {
            return self.0.inner.choose_within(task, state, tried, parents);
        }
        self.0.choose_within(task, state, tried, parents)
    }
}

/// Chooser `k` on `problem` over `seeds` seeds from `seed`: the world's draws are the same for
/// every chooser on a seed. Its median time is that of the decisions between two candidates
/// or more.
pub fn row(problem: &Problem, k: usize, seeds: u32, seed: u64) -> Row {
    let mut timed = Planned(Timed {
        inner: chooser(k, seed ^ u64::from(problem.number) << 32),
        times: Vec::new(),
    });
    let mut row = Row {
        name: CHOOSERS[k].to_string(),
        tasks: 0,
        accomplished: 0,
        retries: 0,
        pops: 0,
        efficiency_sum: 0.0,
        median: Duration::ZERO,
    };
    for s in 0..u64::from(seeds) {
        let world =
            seed.wrapping_add(s).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ u64::from(problem.number);
        let m = run(problem, &mut timed, world);
        let (accomplished, efficiency) = m.accomplished();
        // A task the run left without an outcome counts as failed.
        row.tasks += problem.tasks.len() as u32;
        row.accomplished += accomplished;
        row.retries += m.retries;
        row.pops += m.pops;
        row.efficiency_sum += efficiency;
    }
    let times = &mut timed.0.times;
    times.sort();
    row.median = times.get(times.len() / 2).copied().unwrap_or_default();
    row
}

/// The table `lab upom --authors` prints: a row per problem and chooser.
pub fn table(problems: &[u32], seeds: u32, seed: u64) -> String {
    let mut out = format!(
        "the UPOM authors' chargeable-robot problems, {seeds} seeds each, seed {seed}\n{:<8} {:<16} {:>8} {:>8} {:>10} {:>12}\n",
        "problem", "chooser", "success", "retry", "efficiency", "median µs"
    );
    for &n in problems {
        let Some(problem) = cr::problems::get(n) else {
            out += &format!("{n:<8} not one of their problems\n");
            continue;
        };
        for k in 0..CHOOSERS.len() {
            let r = row(&problem, k, seeds, seed);
            out += &format!(
                "{:<8} {:<16} {:>8.3} {:>8.3} {:>10.4} {:>12.1}\n",
                n,
                r.name,
                r.success_ratio(),
                r.retry_ratio(),
                r.efficiency(),
                r.median.as_secs_f64() * 1e6
            );
        }
    }
    out
}
