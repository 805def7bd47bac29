//! `lab upom --authors`: the UPOM authors' chargeable-robot problems as they are
//! ([`domains::cr`]), acted on by plain RAE (first applicable, their RAE without a planner)
//! and by our UPOM with their semantics ([`Semantics::AUTHORS`]) and their utility
//! (efficiency), at 5, 25 and 100 rollouts, with our semantics at 100 beside; their metrics
//! ([`Metrics`]) over a number of seeds per problem. The world's timing is ours by default
//! (one refinement step per stack and tick, a command a tick); [`Timing`] takes parts of
//! theirs, which runs each command in a thread of its own, so none of its parts is a fixed
//! number of ticks there (the README's table says what each does to the six problems).

use domains::cr::{self, problems::Problem};
use rae_core::acting::sim::{Script, Sim};
use rae_core::plan::{Semantics, Upom, Utility};
use rae_core::{
    Choose, Coroutine as _, Engine, InstanceId, Instances, Parents, Platform, Rae, Trace,
};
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

/// When the simulated world lets things happen: ours, theirs, or a part of theirs. Their RAE
/// runs each command in a thread of its own while the stacks go on, one turn each a round,
/// and a stack hands over only in `do_command`; their commands take locks on the robot's
/// state variables while they run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Timing {
    /// Within a tick a stack refines on until it triggers a command (else: one refinement step
    /// per stack and tick, as `Rae::step` runs on a controller).
    pub refine: bool,
    /// A command lasts as many ticks as it costs (their `DURATION.COUNTER`; else one tick).
    pub durations: bool,
    /// A robot's command waits while another of that robot's runs ([`Locked`]).
    pub locks: bool,
}

impl Timing {
    /// Our engine's and simulator's: every part off.
    pub const OURS: Timing = Timing {
        refine: false,
        durations: false,
        locks: false,
    };
    /// Theirs as far as a simulation with ticks can have it: every part on.
    pub const THEIRS: Timing = Timing {
        refine: true,
        durations: true,
        locks: true,
    };

    /// The parts that are on, for the table's title.
    fn name(&self) -> String {
        let parts: Vec<&str> = [
            (self.refine, "refining to a command within a tick"),
            (self.durations, "commands lasting their costs"),
            (self.locks, "a robot's commands one at a time"),
        ]
        .iter()
        .filter(|p| p.0)
        .map(|p| p.1)
        .collect();
        if parts.is_empty() {
            "our timing".to_string()
        } else {
            parts.join(", ")
        }
    }
}

/// The most steps [`Timing::refine`] gives a stack in one tick: more than any of their
/// methods takes between two commands, so a stack stops only at a command, a wait or its end.
const STEPS_PER_TICK: u32 = 64;

/// An engine stepped 64 times a tick: each stack refines to its next command
/// (a stack waiting for its command's end does nothing in the extra steps; the world ends
/// a command a tick later at the soonest).
pub struct Refining<'a, E>(pub &'a mut E);

impl<E: Engine<cr::Domain>> Engine<cr::Domain> for Refining<'_, E> {
    fn step<P: Platform<cr::Domain>, T: Trace<cr::Domain>>(
        &mut self,
        platform: &mut P,
        trace: &mut T,
    ) {
        for _ in 0..STEPS_PER_TICK {
            self.0.step(platform, trace);
        }
    }

    fn step_with<P: Platform<cr::Domain>, T: Trace<cr::Domain>, C: Choose<cr::Domain>>(
        &mut self,
        platform: &mut P,
        trace: &mut T,
        chooser: &mut C,
    ) {
        for _ in 0..STEPS_PER_TICK {
            self.0.step_with(platform, trace, chooser);
        }
    }

    fn is_idle(&self) -> bool {
        self.0.is_idle()
    }
}

/// Their commands' locks on the platform `P`: a command of a robot triggered while another
/// of that robot's runs waits until it ends, then starts (their commands take the locks of the
/// robot's state variables for as long as they run); `perceive` and `wait` take none of a
/// robot's.
pub struct Locked<'p, P> {
    /// The platform the commands run on.
    pub inner: &'p mut P,
    /// Whether the locks are off: every command starts when triggered.
    pub off: bool,
    busy: Vec<(cr::Obj, rae_core::CommandId)>,
    queued: std::collections::VecDeque<(rae_core::CommandId, cr::Command, cr::Obj)>,
}

/// The robot whose locks `command` takes.
fn robot(command: &cr::Command) -> Option<cr::Obj> {
    use cr::Command as C;
    match *command {
        C::Put { r, .. }
        | C::Take { r, .. }
        | C::Charge { r, .. }
        | C::MoveOn { r, .. }
        | C::Haul { r, .. }
        | C::Stay { r, .. }
        | C::MoveToEmergency { r, .. }
        | C::StayForEmergency { r, .. }
        | C::AddressEmergency { r, .. } => Some(r),
        C::Perceive { .. } | C::Wait { .. } => None,
    }
}

impl<'p, P: Platform<cr::Domain>> Locked<'p, P> {
    /// No lock held.
    pub fn new(inner: &'p mut P) -> Self {
        Locked {
            inner,
            off: false,
            busy: Vec::new(),
            queued: Default::default(),
        }
    }

    /// Whether a command waits for a lock.
    pub fn waiting(&self) -> bool {
        !self.queued.is_empty()
    }

    /// The command `id` ended: its robot's lock passes to the first command waiting for it.
    fn release(&mut self, id: rae_core::CommandId) {
        let Some(k) = self.busy.iter().position(|b| b.1 == id) else {
            return;
        };
        let (r, _) = self.busy.remove(k);
        if let Some(q) = self.queued.iter().position(|q| q.2 == r) {
            if let Some((next, command, r)) = self.queued.remove(q) {
                self.busy.push((r, next));
                // Refused by the platform: the engine hears of it as it would have at once.
                if self.inner.trigger(next, &command).is_err() {
                    self.release(next);
                }
            }
        }
    }
}

impl<P: Platform<cr::Domain>> Platform<cr::Domain> for Locked<'_, P> {
    type Error = P::Error;

    fn trigger(&mut self, id: rae_core::CommandId, command: &cr::Command) -> Result<(), P::Error> {
        let Some(r) = robot(command).filter(|_| !self.off) else {
            return self.inner.trigger(id, command);
        };
        if self.busy.iter().any(|b| b.0 == r) {
            self.queued.push_back((id, *command, r));
            return Ok(());
        }
        self.inner.trigger(id, command)?;
        self.busy.push((r, id));
        Ok(())
    }

    fn poll(&mut self) -> Option<rae_core::Input<cr::Domain>> {
        let input = self.inner.poll()?;
        if let rae_core::Input::Status(id, rae_core::Status::Done | rae_core::Status::Failed(_)) =
            input
        {
            self.release(id);
        }
        Some(input)
    }

    fn now(&self) -> Option<u32> {
        self.inner.now()
    }

    fn cancel(&mut self, id: rae_core::CommandId) {
        self.queued.retain(|q| q.0 != id);
        self.inner.cancel(id);
        self.release(id);
    }

    fn report(&mut self, task: &cr::Task, outcome: rae_core::Outcome) {
        self.inner.report(task, outcome);
    }
}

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
    timing: Timing,
) -> Metrics<cr::Domain> {
    let xi = problem.state();
    let tasks = problem.tasks();
    let mut metrics = Metrics::starting_in(xi.clone());
    let mut rae = Rae::<cr::Domain, 2, 32>::new(xi);
    let mut world = problem.world(seed);
    world.durations = timing.durations;
    let mut sim: Sim<'_, cr::Domain, _> =
        Sim::new(world, Script::tasks(&tasks)).expect("no faults");
    let mut locked = Locked::new(&mut sim);
    locked.off = !timing.locks;
    // `Sim::run_with`'s loop, on the locks.
    for _ in 0..TICKS {
        metrics.tick(locked.inner.now());
        if timing.refine {
            Refining(&mut rae).step_with(&mut locked, &mut metrics, chooser);
        } else {
            rae.step_with(&mut locked, &mut metrics, chooser);
        }
        if rae.is_idle() && locked.inner.is_finished() && !locked.waiting() {
            break;
        }
        locked.inner.tick();
    }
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
pub fn row(problem: &Problem, k: usize, seeds: u32, seed: u64, timing: Timing) -> Row {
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
        let m = run(problem, &mut timed, world, timing);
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
pub fn table(problems: &[u32], seeds: u32, seed: u64, timing: Timing) -> String {
    let when = timing.name();
    let mut out = format!(
        "the UPOM authors' chargeable-robot problems, {seeds} seeds each, seed {seed}, {when}\n{:<8} {:<16} {:>8} {:>8} {:>10} {:>12}\n",
        "problem", "chooser", "success", "retry", "efficiency", "median µs"
    );
    for &n in problems {
        let Some(problem) = cr::problems::get(n) else {
            out += &format!("{n:<8} not one of their problems\n");
            continue;
        };
        for k in 0..CHOOSERS.len() {
            let r = row(&problem, k, seeds, seed, timing);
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
