//! The authors' metrics for any domain: a chooser's [`Row`] over seeded problems a function
//! makes ([`row`]), first-applicable, SeRPE lookahead and UPOM among the [`CHOOSERS`]. The
//! project's own table of them (the slippery docks, the chargeable robot, fetch with
//! unreliable sensing, and the authors' problems) is the lab's (`cargo run -p lab -- upom`).
//!
//! The metrics, as Patra et al. define them in their code (`patras91/rae_release`, commit
//! 0e5faff), checked against it:
//! - success ratio: tasks accomplished / tasks (`actors/RAE/RAE.py`,
//!   `PrintResultSummaryVersion1`: `succ` over `succ + fail`);
//! - retry ratio: retries / tasks, a retry counted when a method failed and another candidate
//!   for its task remains (`actors/RAE/RAE1Stack.py`, `DoTask_Acting`: the loop breaks when
//!   `candidates == []`, else a `Failure` adds 1 to `RetryCount`): here a [`Event::Push`] by
//!   `Retry`. Every pop of a failure cascading up the stack is counted apart, as
//!   [`Metrics::pops`];
//! - efficiency: per task, 1 / the sum of the declared costs of its commands, failed attempts
//!   included (`DoCommand_Acting` composes `AddEfficiency(e1, e2) = e1·e2/(e1+e2)`, the
//!   reciprocal of summed costs, with `GetEfficiency` = 1 / `DURATION.COUNTER[cmd]`), a failed
//!   command costing [`FAILED_COMMAND_COST`] (`GetFailureEfficiency` returns 1/20, for a
//!   command that failed and for their `fail` command, which a body's `fail` is here), and 0
//!   for a task that failed (`RAE1Main`: `SetEfficiency(0)` on `Failure`); summed over tasks
//!   (`effTotal`) and divided by the tasks. Their methods may carry a cost of their own
//!   (`m.cost`); none of their benchmark methods does, and ours have none.

use rae_core::acting::sim::{Script, Sim};
use rae_core::plan::{Lookahead, Rng, Upom, Utility};
use rae_core::{
    Choose, CommandId, Domain, Event, Failure, InstanceId, Outcome, Parents, Rae, StackId, Status,
    Trace,
};
use std::collections::HashMap;
use std::time::{Duration, Instant};

/// What a failed command costs in the efficiency (the authors' constant).
pub const FAILED_COMMAND_COST: u32 = 20;

/// A trace that counts what the authors' metrics need, per stack (each external task or
/// event is one of the authors' stacks).
pub struct Metrics<D: Domain> {
    running: HashMap<CommandId, (StackId, u16)>,
    /// Retries: a failed method replaced by another candidate.
    pub retries: u32,
    /// Every `Retry` pop, cascades included (what the project counted before).
    pub pops: u32,
    /// The summed cost of the commands, failed ones at [`FAILED_COMMAND_COST`].
    pub cost: u32,
    /// The same, per stack.
    pub costs: HashMap<StackId, u32>,
    /// The outcome of each external task or event, with its stack.
    pub outcomes: Vec<(Option<StackId>, Outcome)>,
    /// The state a command's cost is read in ([`Domain::cost_in`]): a cost reads only rigid
    /// functions, so the state the problem starts in serves for every command. Without it,
    /// [`Domain::cost`].
    pub rigid: Option<D::State>,
}

impl<D: Domain> Default for Metrics<D> {
    fn default() -> Self {
        Metrics {
            running: HashMap::new(),
            retries: 0,
            pops: 0,
            cost: 0,
            costs: HashMap::new(),
            outcomes: Vec::new(),
            rigid: None,
        }
    }
}

impl<D: Domain> Metrics<D> {
    /// The metrics of a run that starts in `xi`, each command's cost read there.
    pub fn starting_in(xi: D::State) -> Self {
        Metrics {
            rigid: Some(xi),
            ..Metrics::default()
        }
    }

    fn add(&mut self, stack: StackId, cost: u32) {
        self.cost += cost;
        *self.costs.entry(stack).or_default() += cost;
    }

    /// Tasks accomplished, and the sum of their efficiencies: 1 / each one's summed cost.
    pub fn accomplished(&self) -> (u32, f64) {
        let mut n = 0;
        let mut efficiency = 0.0;
        for (stack, outcome) in &self.outcomes {
            if *outcome == Outcome::Accomplished {
                n += 1;
                let cost = stack.and_then(|s| self.costs.get(&s)).copied().unwrap_or(0);
                efficiency += 1.0 / f64::from(cost.max(1));
            }
        }
        (n, efficiency)
    }
}

impl<D: Domain> Trace<D> for Metrics<D> {
    fn record(&mut self, event: &Event<'_, D>) {
        match event {
            Event::Push { retry: true, .. } => self.retries += 1,
            Event::Retry { .. } => self.pops += 1,
            Event::Trigger { stack, id, command } => {
                let cost = match &self.rigid {
                    Some(s) => D::cost_in(command, s),
                    None => D::cost(command),
                };
                self.running.insert(*id, (*stack, cost));
            }
            Event::TriggerFailed { stack, .. } => self.add(*stack, FAILED_COMMAND_COST),
            // A body's `fail` is the authors' `fail` command, which costs as a failed one.
            Event::Fail {
                stack,
                failure: Failure::Fail,
                ..
            } => self.add(*stack, FAILED_COMMAND_COST),
            Event::Status { id, status, .. } => match status {
                Status::Done => {
                    if let Some((stack, cost)) = self.running.remove(id) {
                        self.add(stack, u32::from(cost));
                    }
                }
                Status::Failed(_) => {
                    if let Some((stack, _)) = self.running.remove(id) {
                        self.add(stack, FAILED_COMMAND_COST);
                    }
                }
                Status::Running => {}
            },
            Event::Outcome { stack, outcome, .. } => self.outcomes.push((*stack, *outcome)),
            _ => {}
        }
    }
}

/// A chooser that times every decision of the one it wraps.
pub struct Timed<D: Domain> {
    /// The chooser.
    pub inner: Box<dyn Choose<D>>,
    /// How long each decision took.
    pub times: Vec<Duration>,
}

impl<D: Domain> Choose<D> for Timed<D> {
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method> {
        self.choose_within(task, state, tried, Parents::none())
    }

    fn choose_within(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        parents: Parents<'_, D>,
    ) -> Option<D::Method> {
        let t = Instant::now();
        let m = self.inner.choose_within(task, state, tried, parents);
        self.times.push(t.elapsed());
        m
    }
}

/// One row of the table: the metrics of one chooser over the problems.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The chooser's name.
    pub name: String,
    /// Tasks acted on.
    pub tasks: u32,
    /// Tasks accomplished.
    pub accomplished: u32,
    /// Retries as the authors count them.
    pub retries: u32,
    /// Every `Retry` pop.
    pub pops: u32,
    /// The sum over tasks of each task's efficiency.
    pub efficiency_sum: f64,
    /// The median time of a decision.
    pub median: Duration,
}

impl Row {
    /// The heading of a table of rows, as [`Row::line`] writes them.
    pub fn heading() -> String {
        format!(
            "{:<18} {:>8} {:>8} {:>10} {:>8} {:>12}\n",
            "chooser", "success", "retry", "efficiency", "pops", "median µs"
        )
    }

    /// The row as a line of a table under [`Row::heading`].
    pub fn line(&self) -> String {
        format!(
            "{:<18} {:>8.3} {:>8.3} {:>10.4} {:>8} {:>12.1}\n",
            self.name,
            self.success_ratio(),
            self.retry_ratio(),
            self.efficiency(),
            self.pops,
            self.median.as_secs_f64() * 1e6
        )
    }

    /// Tasks accomplished / tasks.
    pub fn success_ratio(&self) -> f64 {
        f64::from(self.accomplished) / f64::from(self.tasks.max(1))
    }
    /// Retries / tasks.
    pub fn retry_ratio(&self) -> f64 {
        f64::from(self.retries) / f64::from(self.tasks.max(1))
    }
    /// Mean efficiency per task.
    pub fn efficiency(&self) -> f64 {
        self.efficiency_sum / f64::from(self.tasks.max(1))
    }
}

/// Acts on one problem, `tasks` (external tasks and events with their ticks) from `xi` in
/// `world`: the trace of its metrics.
pub fn act_one<D: Domain, W: rae_core::acting::sim::World<D>, C: Choose<D>>(
    xi: D::State,
    world: W,
    tasks: &[(u32, D::Task)],
    chooser: &mut C,
) -> Metrics<D> {
    let mut metrics = Metrics::starting_in(xi.clone());
    let mut rae = Rae::<D, 2, 16>::new(xi);
    let mut sim: Sim<'_, D, W> = Sim::new(world, Script::tasks(tasks)).expect("no faults");
    sim.run_with(&mut rae, &mut metrics, chooser, 400);
    metrics
}

/// The choosers of the table, by name.
pub const CHOOSERS: [&str; 8] = [
    "first-applicable",
    "SeRPE lookahead",
    "UPOM eff 5",
    "UPOM eff 25",
    "UPOM eff 100",
    "UPOM succ 5",
    "UPOM succ 25",
    "UPOM succ 100",
];

/// What UPOM's rollouts imagine a command senses.
pub type Sense<D> = fn(&<D as Domain>::Command, &mut rae_core::plan::Imagined<'_, D>, &mut Rng);

/// Chooser `k` over `problems` problems of `problem(seed of the problem, seed of its world)`.
pub fn row<D: Domain, W: rae_core::acting::sim::World<D>>(
    k: usize,
    problems: u32,
    seed: u64,
    sense: Sense<D>,
    problem: impl Fn(u64, u64) -> (D::State, W, Vec<(u32, D::Task)>),
) -> Row {
    let chooser = chooser::<D>(k, seed, sense);
    let mut timed = Timed {
        inner: chooser,
        times: Vec::new(),
    };
    let mut row = Row {
        name: CHOOSERS[k].to_string(),
        tasks: 0,
        accomplished: 0,
        retries: 0,
        pops: 0,
        efficiency_sum: 0.0,
        median: Duration::ZERO,
    };
    for p in 0..u64::from(problems) {
        // The world's draws are the same for every chooser on a problem.
        let (s, world, tasks) = problem(seed.wrapping_add(p), seed ^ (p << 20) ^ 0x5EED);
        let m = act_one(s, world, &tasks, &mut timed);
        let (accomplished, efficiency) = m.accomplished();
        // A task the run left without an outcome counts as failed.
        row.tasks += tasks.len() as u32;
        row.accomplished += accomplished;
        row.retries += m.retries;
        row.pops += m.pops;
        row.efficiency_sum += efficiency;
    }
    timed.times.sort();
    row.median = timed
        .times
        .get(timed.times.len() / 2)
        .copied()
        .unwrap_or_default();
    row
}

/// Chooser `k` of [`CHOOSERS`], UPOM's drawing from `seed` and imagining with `sense`.
pub fn chooser<D: Domain>(k: usize, seed: u64, sense: Sense<D>) -> Box<dyn Choose<D>> {
    let upom = |n: u32, u: Utility| {
        let mut upom = Box::new(Upom::<D, 16, 512>::new(n, u, seed));
        upom.sense = sense;
        upom
    };
    match k {
        0 => Box::new(rae_core::FirstApplicable),
        1 => Box::new(Lookahead::<D, 16, 64>::new(20_000)),
        2..=4 => upom([5, 25, 100][k - 2], Utility::Efficiency),
        _ => upom([5, 25, 100][k - 5], Utility::Success),
    }
}

/// Chooser `k` of [`CHOOSERS`] over a user's `scenarios`, each acted `seeds` times (the chooser
/// drawing from seed 1 to `seeds`; the world as the scenario gives it, whose draws are the same
/// for every chooser): `upom` of a user's CLI ([`crate::tools::Cli`]). UPOM's rollouts use the
/// command models alone ([`rae_core::plan::no_sensing`]).
pub fn scenario_row<D: Domain, W: rae_core::acting::sim::World<D> + Clone>(
    k: usize,
    scenarios: &[crate::scenario::Scenario<D, W>],
    seeds: u32,
) -> Row {
    let mut row = Row {
        name: CHOOSERS[k].to_string(),
        tasks: 0,
        accomplished: 0,
        retries: 0,
        pops: 0,
        efficiency_sum: 0.0,
        median: Duration::ZERO,
    };
    let mut times = Vec::new();
    for seed in 1..=u64::from(seeds.max(1)) {
        let mut timed = Timed {
            inner: chooser::<D>(k, seed, rae_core::plan::no_sensing::<D>),
            times: Vec::new(),
        };
        for s in scenarios {
            let mut metrics = Metrics::starting_in(s.initial_state());
            // The engine `run` acts the scenarios with, so the two are compared like for like.
            let mut rae = crate::run::HostRae::<D>::new(s.initial_state());
            let Ok(mut sim) = Sim::<'_, D, W>::new(s.world.clone(), s.script()) else {
                continue;
            };
            sim.run_with(&mut rae, &mut metrics, &mut timed, 400);
            let (accomplished, efficiency) = metrics.accomplished();
            row.tasks += s.script.tasks.len() as u32;
            row.accomplished += accomplished;
            row.retries += metrics.retries;
            row.pops += metrics.pops;
            row.efficiency_sum += efficiency;
        }
        times.extend(timed.times);
    }
    times.sort();
    row.median = times.get(times.len() / 2).copied().unwrap_or_default();
    row
}

/// The rows of every chooser over `scenarios`, as `upom` of a user's CLI prints them.
pub fn scenario_table<D: Domain, W: rae_core::acting::sim::World<D> + Clone>(
    name: &str,
    scenarios: &[crate::scenario::Scenario<D, W>],
    seeds: u32,
) -> String {
    let mut out = format!("{name}, {} scenarios x {seeds} seeds\n", scenarios.len());
    out += &Row::heading();
    for k in 0..CHOOSERS.len() {
        out += &scenario_row(k, scenarios, seeds).line();
    }
    out
}

/// The expected metrics of one chooser over problems: each problem's, over every sequence of
/// the world's draws, weighted by its chance, then summed over the problems.
#[derive(Clone, Debug, PartialEq)]
pub struct Expected {
    /// The chooser's name.
    pub name: String,
    /// Tasks.
    pub tasks: u32,
    /// The expected number of tasks accomplished.
    pub accomplished: f64,
    /// The expected number of retries.
    pub retries: f64,
    /// The expected sum of the tasks' efficiencies.
    pub efficiency_sum: f64,
}

impl Expected {
    /// Expected success ratio.
    pub fn success_ratio(&self) -> f64 {
        self.accomplished / f64::from(self.tasks.max(1))
    }
    /// Expected retry ratio.
    pub fn retry_ratio(&self) -> f64 {
        self.retries / f64::from(self.tasks.max(1))
    }
    /// Expected efficiency.
    pub fn efficiency(&self) -> f64 {
        self.efficiency_sum / f64::from(self.tasks.max(1))
    }
}
