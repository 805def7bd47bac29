//! A scripted, allocation-free simulated execution platform.
//!
//! [`Sim`] keeps the *true* world (a [`World`], written per domain) apart from the actor's ξ:
//! the engine only learns what the world's sensors report, as facts. A [`Script`] says when each
//! external task or event arrives, which command fails on which occurrence, and which exogenous
//! facts happen when. Time is counted in ticks: [`Sim::run`] takes one engine step a tick.

use crate::acting::domain::Domain;
use crate::acting::engine::{Choose, Engine, FirstApplicable};
use crate::acting::platform::{CommandId, ErrorKind, Input, Outcome, Platform, Reason, Status};
use crate::acting::trace::Trace;
use heapless::{Deque, Vec};

/// The true world of a simulated platform.
pub trait World<D: Domain> {
    /// How many ticks `command` takes from its trigger to its end (at least 1).
    fn duration(&self, command: &D::Command) -> u32 {
        let _ = command;
        1
    }

    /// Carries `command` out in the true world at its end, calling `observe` with each fact the
    /// platform's sensors report. `Err(reason)` makes the command fail.
    fn finish(
        &mut self,
        command: &D::Command,
        observe: &mut dyn FnMut(D::Fact),
    ) -> Result<(), Reason>;

    /// The names of the world's own failure codes ([`Reason::Platform`]), for printing. By
    /// default it names none.
    fn code_name(code: u8) -> Option<&'static str>
    where
        Self: Sized,
    {
        let _ = code;
        None
    }

    /// A scripted exogenous change happens in the true world (it is observed by the engine
    /// too). By default the world does not model it.
    fn exogenous(&mut self, fact: &D::Fact) {
        let _ = fact;
    }

    /// The true state, where the world keeps one as a `D::State`: the host compares it with
    /// the engine's beliefs to say where they part. By default the world shows none.
    fn truth(&self) -> Option<&D::State> {
        None
    }
}

/// A scripted command failure: the `occurrence`-th trigger (1-based) of exactly `command` fails
/// with `reason`, and the world is left as it was.
#[derive(Clone, Debug)]
pub struct Fault<D: Domain> {
    /// The command, arguments included.
    pub command: D::Command,
    /// Which trigger of it fails, counting from 1.
    pub occurrence: u16,
    /// Why it fails.
    pub reason: Reason,
}

/// What happens when, in a simulated run. Each list is in tick order.
#[derive(Clone, Debug)]
pub struct Script<'a, D: Domain> {
    /// External tasks and events, with the tick they arrive at.
    pub tasks: &'a [(u32, D::Task)],
    /// Command failures.
    pub faults: &'a [Fault<D>],
    /// Exogenous facts, with the tick they are observed at.
    pub facts: &'a [(u32, D::Fact)],
    /// Other inputs of the platform (cancelling, suspending, resuming, deadlines), with their
    /// tick.
    pub controls: &'a [(u32, Input<D>)],
}

impl<'a, D: Domain> Script<'a, D> {
    /// A script of tasks alone.
    pub const fn tasks(tasks: &'a [(u32, D::Task)]) -> Self {
        Script {
            tasks,
            faults: &[],
            facts: &[],
            controls: &[],
        }
    }
}

/// The most faults a script may hold.
pub const MAX_FAULTS: usize = 8;

/// A script the simulator cannot play.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScriptError {
    /// More than [`MAX_FAULTS`] faults.
    TooManyFaults,
}

/// A simulated platform: `INBOX` inputs may wait for the engine, `RUNNING` commands may run at
/// once. An input that finds the inbox full is dropped and counted in [`Sim::dropped`].
pub struct Sim<'a, D: Domain, W, const INBOX: usize = 32, const RUNNING: usize = 8> {
    world: W,
    script: Script<'a, D>,
    now: u32,
    next_task: usize,
    next_fact: usize,
    next_control: usize,
    hits: Vec<u16, MAX_FAULTS, u8>,
    running: Vec<(CommandId, D::Command, u32, Option<Reason>), RUNNING, u8>,
    inbox: Deque<Input<D>, INBOX>,
    dropped: u32,
    accomplished: u32,
    failed: u32,
}

impl<'a, D: Domain, W: World<D>, const INBOX: usize, const RUNNING: usize>
    Sim<'a, D, W, INBOX, RUNNING>
{
    /// A simulator of `world` playing `script` from tick 0; more than [`MAX_FAULTS`] faults
    /// are an error.
    pub fn new(world: W, script: Script<'a, D>) -> Result<Self, ScriptError> {
        match Self::fitting(world, script) {
            (sim, []) => Ok(sim),
            _ => Err(ScriptError::TooManyFaults),
        }
    }

    /// A simulator of `world` playing `script` from tick 0 with its first [`MAX_FAULTS`]
    /// faults, and the faults past them, which it does not play.
    pub fn fitting(world: W, script: Script<'a, D>) -> (Self, &'a [Fault<D>]) {
        let (played, past) = script.faults.split_at(script.faults.len().min(MAX_FAULTS));
        let mut hits = Vec::new();
        for _ in played {
            // Cannot fail: `played` holds at most `MAX_FAULTS`.
            let _ = hits.push(0);
        }
        let sim = Sim {
            world,
            script: Script {
                faults: played,
                ..script
            },
            now: 0,
            next_task: 0,
            next_fact: 0,
            next_control: 0,
            hits,
            running: Vec::new(),
            inbox: Deque::new(),
            dropped: 0,
            accomplished: 0,
            failed: 0,
        };
        (sim, past)
    }

    /// The current tick.
    pub fn now(&self) -> u32 {
        self.now
    }

    /// Moves time on by one tick.
    pub fn tick(&mut self) {
        self.now = self.now.saturating_add(1);
    }

    /// The true world.
    pub fn world(&self) -> &W {
        &self.world
    }

    /// Inputs dropped because the inbox was full.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// The scripted faults that have not happened (yet): each with how many times its command
    /// was triggered, fewer than its `occurrence`. At a run's end, a fault the script meant and
    /// the run never reached (a command name or argument the methods never trigger).
    pub fn unfired(&self) -> impl Iterator<Item = (&Fault<D>, u16)> + '_ {
        self.script
            .faults
            .iter()
            .zip(self.hits.iter())
            .filter(|(f, hits)| **hits < f.occurrence)
            .map(|(f, hits)| (f, *hits))
    }

    /// The part of the script not delivered (yet): its tasks, facts and controls, each at its
    /// tick (no faults). At a run's end, what the script timed after the run stopped.
    pub fn undelivered(&self) -> Script<'a, D> {
        Script {
            tasks: self.script.tasks.get(self.next_task..).unwrap_or(&[]),
            faults: &[],
            facts: self.script.facts.get(self.next_fact..).unwrap_or(&[]),
            controls: self.script.controls.get(self.next_control..).unwrap_or(&[]),
        }
    }

    /// External tasks reported accomplished, and reported failed (to address or accomplish).
    pub fn outcomes(&self) -> (u32, u32) {
        (self.accomplished, self.failed)
    }

    /// Whether the script has nothing more to deliver and no command runs.
    pub fn is_finished(&self) -> bool {
        self.next_task == self.script.tasks.len()
            && self.next_fact == self.script.facts.len()
            && self.next_control == self.script.controls.len()
            && self.running.is_empty()
            && self.inbox.is_empty()
    }

    fn send(&mut self, input: Input<D>) {
        if self.inbox.push_back(input).is_err() {
            self.dropped += 1;
        }
    }

    /// Delivers what is due at the current tick: scripted tasks and facts, then the ends of
    /// commands (their facts first, then their status).
    fn deliver_due(&mut self) {
        while let Some((at, task)) = self.script.tasks.get(self.next_task) {
            if *at > self.now {
                break;
            }
            self.next_task += 1;
            self.send(Input::Task(task.clone()));
        }
        while let Some((at, fact)) = self.script.facts.get(self.next_fact) {
            if *at > self.now {
                break;
            }
            self.next_fact += 1;
            self.world.exogenous(fact);
            self.send(Input::Fact(fact.clone()));
        }
        while let Some((at, input)) = self.script.controls.get(self.next_control) {
            if *at > self.now {
                break;
            }
            self.next_control += 1;
            self.send(input.clone());
        }
        // The commands whose end is due, in trigger order.
        while let Some(k) = self.running.iter().position(|r| r.2 <= self.now) {
            let Some((id, command, _, fault)) = remove(&mut self.running, k) else {
                break;
            };
            let status = match fault {
                Some(reason) => Status::Failed(reason),
                None => {
                    let Sim {
                        world,
                        inbox,
                        dropped,
                        ..
                    } = self;
                    let result = world.finish(&command, &mut |fact| {
                        if inbox.push_back(Input::Fact(fact)).is_err() {
                            *dropped += 1;
                        }
                    });
                    match result {
                        Ok(()) => Status::Done,
                        Err(reason) => Status::Failed(reason),
                    }
                }
            };
            self.send(Input::Status(id, status));
        }
    }
}

impl<D: Domain, W: World<D>, const INBOX: usize, const RUNNING: usize> Platform<D>
    for Sim<'_, D, W, INBOX, RUNNING>
{
    type Error = ErrorKind;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), ErrorKind> {
        let mut fault = None;
        for (hits, f) in self.hits.iter_mut().zip(self.script.faults) {
            if f.command == *command {
                *hits = hits.saturating_add(1);
                if *hits == f.occurrence {
                    fault = Some(f.reason);
                }
            }
        }
        let due = self.now.saturating_add(self.world.duration(command).max(1));
        self.running
            .push((id, command.clone(), due, fault))
            .map_err(|_| ErrorKind::Busy)
    }

    fn poll(&mut self) -> Option<Input<D>> {
        self.deliver_due();
        self.inbox.pop_front()
    }

    fn cancel(&mut self, id: CommandId) {
        self.running.retain(|(i, ..)| *i != id);
    }

    fn now(&self) -> Option<u32> {
        Some(self.now)
    }

    fn report(&mut self, _task: &D::Task, outcome: Outcome) {
        match outcome {
            Outcome::Accomplished => self.accomplished += 1,
            _ => self.failed += 1,
        }
    }
}

/// Removes the element at `k` of `vec`, keeping the order of the others; `None` past its end.
/// Unlike `Vec::remove`, it cannot panic.
fn remove<T, const N: usize>(vec: &mut Vec<T, N, u8>, k: usize) -> Option<T> {
    vec.get_mut(k..)
        .filter(|tail| !tail.is_empty())?
        .rotate_left(1);
    vec.pop()
}

impl<D: Domain, W: World<D>, const INBOX: usize, const RUNNING: usize>
    Sim<'_, D, W, INBOX, RUNNING>
{
    /// Runs `engine` against this simulator one step a tick until the agenda is empty and the
    /// script is played out, or `max_ticks` have passed. Returns the ticks used.
    pub fn run(
        &mut self,
        engine: &mut impl Engine<D>,
        trace: &mut impl Trace<D>,
        max_ticks: u32,
    ) -> u32 {
        self.run_with(engine, trace, &mut FirstApplicable, max_ticks)
    }

    /// [`Sim::run`], choosing method instances with `chooser`. The trace is told each tick.
    pub fn run_with(
        &mut self,
        engine: &mut impl Engine<D>,
        trace: &mut impl Trace<D>,
        chooser: &mut impl Choose<D>,
        max_ticks: u32,
    ) -> u32 {
        self.run_watching(engine, trace, chooser, max_ticks, |_, _, _| {})
    }

    /// [`Sim::run_with`], calling `between` after each step with the engine, this simulator
    /// and the trace: where a watcher compares the engine's beliefs with the true world.
    pub fn run_watching<E: Engine<D>, T: Trace<D>>(
        &mut self,
        engine: &mut E,
        trace: &mut T,
        chooser: &mut impl Choose<D>,
        max_ticks: u32,
        mut between: impl FnMut(&E, &Self, &mut T),
    ) -> u32 {
        let start = self.now();
        loop {
            trace.tick(self.now());
            engine.step_with(self, trace, chooser);
            between(engine, self, trace);
            if (engine.is_idle() && self.is_finished()) || self.now() - start >= max_ticks {
                return self.now() - start;
            }
            self.tick();
        }
    }
}

/// A true world that behaves as the commands' descriptive models say: a command whose
/// precondition does not hold fails ([`Reason::Precondition`]) and changes nothing;
/// otherwise its effects happen and are observed. For domains whose models are the truth, such
/// as the docks. A model with more than 16 effects makes its command fail here
/// ([`Reason::NoModel`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelWorld<D: Domain> {
    /// The true state.
    pub truth: D::State,
    /// Commands carried out.
    pub commands: u32,
}

impl<D: Domain> ModelWorld<D> {
    /// A world in `truth`.
    pub fn new(truth: D::State) -> Self {
        ModelWorld { truth, commands: 0 }
    }
}

impl<D: Domain> World<D> for ModelWorld<D> {
    fn truth(&self) -> Option<&D::State> {
        Some(&self.truth)
    }

    fn exogenous(&mut self, fact: &D::Fact) {
        let _ = D::apply(&mut self.truth, fact);
    }

    fn finish(
        &mut self,
        command: &D::Command,
        observe: &mut dyn FnMut(D::Fact),
    ) -> Result<(), Reason> {
        let effects =
            crate::acting::model::effects::<D>(command, &self.truth).map_err(|e| match e {
                crate::acting::domain::ModelError::Precondition => Reason::Precondition,
                _ => Reason::NoModel,
            })?;
        // The true world changes all at once or not at all.
        let mut next = self.truth.clone();
        if effects.iter().any(|f| D::apply(&mut next, f).is_err()) {
            return Err(Reason::NoModel);
        }
        self.truth = next;
        self.commands += 1;
        for f in effects {
            observe(f);
        }
        Ok(())
    }
}
