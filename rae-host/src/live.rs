//! The live view: the controller's refinement trees rebuilt on the host from the trace events
//! its [`LiveTrace`](rae_core::wire::live::LiveTrace) sends over the link, as they arrive, and
//! drawn in the terminal or into the HTML page.
//!
//! [`LiveView`] turns each [`Live`] event back into the engine's [`Event`] and hands it to the
//! same [`Recording`] (log, trees and history) the host's own runs use, so the trees are the
//! ones the engine's own trace would have drawn. What the wire leaves out it rebuilds: the method
//! instance from its task and number in a copy of ξ that the `Assign` and `Fact` events keep,
//! the instance on top of a stack from its copy of the stacks, full stack and command ids from
//! their low bytes. Where events were dropped (the engine's count, or frames damaged on the way)
//! the history keeps a [`Gap`]; after one, what no longer fits what the view knows is skipped and
//! counted, never guessed.

use crate::connect::place::Where;
use crate::connect::port::{self, Carry, Closed, Options};
use crate::history::{History, Recording};
use crate::picture::{page, Run};
use crate::render::Recorder;
#[cfg(feature = "domains")]
use domains::fetch::Domain as Fetch;
use rae_core::wire::live::{Live, LiveEvent, LiveEventOf};
use rae_core::wire::{Message, Transport, WireDomain};
use rae_core::{CommandId, Coroutine, Domain, Event, InstanceId, StackId, Trace};
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;
use std::time::{Duration, Instant};

pub use crate::history::Gap;
pub use play::{platform_live_for, play, Draw, Tap};

pub mod play;

/// What the view counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Events taken.
    pub events: u32,
    /// Events the engine said it dropped.
    pub lost: u32,
    /// Trace frames damaged on the way.
    pub damaged: u32,
    /// Events skipped after a gap: they named a stack entry or method instance the view did not
    /// know.
    pub unplaced: u32,
}

/// A stack's entries, bottom first: the task and the instance chosen for it.
type Entries<D> = Vec<(<D as Domain>::Task, <D as Domain>::Method)>;

/// The controller's trees, rebuilt from its live trace events.
pub struct LiveView<D: WireDomain> {
    recording: Recording,
    /// The view's copy of ξ.
    xi: D::State,
    /// Each stack's entries, bottom first: the task and the instance chosen for it.
    stacks: BTreeMap<StackId, Entries<D>>,
    /// Each sub-stack's parent: the stack whose `concurrent!` it runs a branch of.
    parents: BTreeMap<StackId, StackId>,
    /// The stacks alive, by their low byte.
    ids: BTreeMap<u8, StackId>,
    next_stack: u16,
    next_command: u16,
    now: u32,
    /// Events dropped by the engine, and frames damaged, not yet placed in the history.
    pending: (u32, u32),
    counts: Counts,
}

impl<D: WireDomain> LiveView<D> {
    /// A view of an engine that started from the state `xi` (a board's is its default).
    pub fn new(xi: D::State) -> Self {
        Self::with(Recorder::new(), xi)
    }

    /// A view that logs with `recorder`, as it was set up (code names, facts in the log).
    pub fn with(recorder: Recorder, xi: D::State) -> Self {
        LiveView {
            recording: Recording::with(recorder),
            xi,
            stacks: BTreeMap::new(),
            parents: BTreeMap::new(),
            ids: BTreeMap::new(),
            next_stack: 0,
            next_command: 0,
            now: 0,
            pending: (0, 0),
            counts: Counts::default(),
        }
    }

    /// The log and trees so far.
    pub fn recorder(&self) -> &Recorder {
        &self.recording.recorder
    }

    /// The run tick by tick so far, with its gaps.
    pub fn history(&self) -> &History {
        &self.recording.history
    }

    /// What the view counted.
    pub fn counts(&self) -> Counts {
        self.counts
    }

    /// The tick of the latest event.
    pub fn now(&self) -> u32 {
        self.now
    }

    /// Takes one message off the link: a trace event is drawn, anything else ignored. Says
    /// whether it was a trace event.
    pub fn message(&mut self, message: &Message<D>) -> bool {
        match message {
            Message::Trace(live) => {
                self.take(live);
                true
            }
            _ => false,
        }
    }

    /// A frame was damaged on the way: it may have been a trace event.
    pub fn damaged(&mut self) {
        self.counts.damaged += 1;
        self.pending.1 += 1;
    }

    /// Ends the view and hands back its records.
    pub fn finish(self) -> (Recorder, History) {
        self.recording.finish()
    }

    /// The full id of the stack numbered `low` on the wire: the one alive, or the next new one.
    fn stack(&mut self, low: u8) -> StackId {
        if let Some(id) = self.ids.get(&low) {
            return *id;
        }
        let base = self.next_stack;
        let id = StackId(base.wrapping_add(u16::from(low.wrapping_sub(base as u8))));
        self.ids.insert(low, id);
        self.next_stack = id.0.wrapping_add(1);
        id
    }

    fn gone(&mut self, id: StackId) {
        self.stacks.remove(&id);
        self.parents.remove(&id);
        self.ids.retain(|_, s| *s != id);
    }

    /// The instance of `task` numbered `instance`, rebuilt in the view's ξ.
    fn instance(&self, task: &D::Task, instance: InstanceId) -> Option<D::Method> {
        match D::next_instance(task, &self.xi, instance.0) {
            Some((id, m)) if id == instance => Some(m),
            _ => None,
        }
    }

    /// The instance whose step a `Fail` on `stack` names: its top entry's, or, on a sub-stack
    /// with none, its parent's (whose branch it runs).
    fn failing(&self, stack: StackId) -> Option<&D::Method> {
        match self.stacks.get(&stack).and_then(|s| s.last()) {
            Some((_, m)) => Some(m),
            None => {
                let parent = self.parents.get(&stack)?;
                self.stacks.get(parent)?.last().map(|(_, m)| m)
            }
        }
    }

    fn record(&mut self, event: &Event<'_, D>) {
        Trace::<D>::record(&mut self.recording, event);
    }

    /// Takes one trace event.
    pub fn take(&mut self, live: &Live<D>) {
        let before = self.now;
        self.now = match live.event {
            LiveEvent::Tick { now } => now,
            _ => self.now.wrapping_add(u32::from(live.after)),
        };
        Trace::<D>::tick(&mut self.recording, self.now);
        self.counts.events += 1;
        if let LiveEvent::Lost { count } = live.event {
            self.counts.lost += u32::from(count);
            self.pending.0 += u32::from(count);
        }
        if self.pending != (0, 0) {
            let (events, frames) = std::mem::take(&mut self.pending);
            self.recording.history.gap(Gap {
                from: before,
                to: self.now,
                events,
                frames,
            });
        }
        if !self.replay(&live.event) {
            self.counts.unplaced += 1;
        }
    }

    /// Hands the engine's event that `event` stands for to the recording; `false` if it names
    /// what the view does not know. The events that change the view's stacks here, the others
    /// in [`Self::replay_on`].
    fn replay(&mut self, event: &LiveEventOf<D>) -> bool {
        use LiveEvent as L;
        match event {
            L::Push {
                stack,
                depth,
                instance,
                task,
                retry,
            } => return self.push(*stack, *depth, *instance, task, *retry),
            L::Retry { stack, tried } => return self.retry(*stack, *tried),
            L::Pop { stack } => return self.pop(*stack),
            L::Fail { stack, why, value } => {
                let stack = self.stack(*stack);
                let Some(method) = self.failing(stack).cloned() else {
                    return false;
                };
                self.record(&Event::Fail {
                    stack,
                    method: &method,
                    failure: why.failure(*value),
                });
            }
            L::GoalReached { stack, task } => self.goal_reached(*stack, task),
            L::Split {
                stack,
                first,
                count,
            } => self.split(*stack, *first, *count),
            L::Joined { stack } => {
                let stack = self.stack(*stack);
                self.record(&Event::Joined { stack });
                self.gone(stack);
            }
            L::Outcome {
                stack,
                outcome,
                task,
            } => {
                let stack = stack.map(|s| self.stack(s));
                self.record(&Event::Outcome {
                    stack,
                    task,
                    outcome: *outcome,
                });
                if let Some(s) = stack {
                    self.gone(s);
                }
            }
            other => return self.replay_on(other),
        }
        true
    }

    /// [`Self::replay`] of an event that leaves the view's stacks as they are: its stack's id
    /// (and a command's) widened back, the view's ξ kept; `false` for one it does not know.
    fn replay_on(&mut self, event: &LiveEventOf<D>) -> bool {
        use LiveEvent as L;
        match event {
            L::Tick { .. } | L::Lost { .. } => {}
            L::Read { task } => self.record(&Event::Read { task }),
            L::Assign { stack, fact } => {
                let stack = self.stack(*stack);
                // The engine traces an assignment once it is applied.
                let _ = D::apply(&mut self.xi, fact);
                self.record(&Event::Assign { stack, fact });
            }
            L::Trigger { stack, id, command } => {
                let stack = self.stack(*stack);
                let base = self.next_command;
                let id = CommandId(base.wrapping_add(u16::from(id.wrapping_sub(base as u8))));
                self.next_command = id.0.wrapping_add(1);
                self.record(&Event::Trigger { stack, id, command });
            }
            L::Status { stack, id, status } => {
                let (stack, id, status) = (self.stack(*stack), *id, *status);
                self.record(&Event::Status { stack, id, status });
            }
            L::TriggerFailed {
                stack,
                command,
                error,
            } => {
                let (stack, error) = (self.stack(*stack), *error);
                self.record(&Event::TriggerFailed {
                    stack,
                    command,
                    error,
                });
            }
            L::NoCandidate { stack, task } => {
                let stack = self.stack(*stack);
                self.record(&Event::NoCandidate { stack, task });
            }
            L::Cancel { stack, id } => {
                let stack = self.stack(*stack);
                self.record(&Event::Cancel { stack, id: *id });
            }
            L::Suspended { stack, suspended } => {
                let (stack, suspended) = (self.stack(*stack), *suspended);
                self.record(&Event::Suspended { stack, suspended });
            }
            L::Capacity { stack, capacity } => {
                let (stack, capacity) = (stack.map(|s| self.stack(s)), *capacity);
                self.record(&Event::Capacity { stack, capacity });
            }
            L::Fact { fact, .. } => {
                // Applied to the view's ξ, which says again whether it fits.
                let result = D::apply(&mut self.xi, fact);
                self.record(&Event::Fact { fact, result });
            }
            L::UnknownStatus { id } => self.record(&Event::UnknownStatus { id: *id }),
            _ => return false,
        }
        true
    }

    /// [`LiveEvent::Push`]: the instance rebuilt and put on its stack at `depth`; `false` if
    /// the task has no such instance.
    fn push(
        &mut self,
        stack: u8,
        depth: u8,
        instance: InstanceId,
        task: &D::Task,
        retry: bool,
    ) -> bool {
        let stack = self.stack(stack);
        let Some(method) = self.instance(task, instance) else {
            return false;
        };
        let depth = usize::from(depth);
        let entries = self.stacks.entry(stack).or_default();
        entries.truncate(depth);
        entries.push((task.clone(), method.clone()));
        self.record(&Event::Push {
            stack,
            depth,
            task,
            method: &method,
            retry,
        });
        true
    }

    /// [`LiveEvent::Retry`]: the failed instance off its stack; `false` if it had none.
    fn retry(&mut self, stack: u8, tried: u8) -> bool {
        let stack = self.stack(stack);
        let Some((_, failed)) = self.stacks.get_mut(&stack).and_then(|s| s.pop()) else {
            return false;
        };
        self.record(&Event::Retry {
            stack,
            task: &failed.task(),
            failed: &failed,
            tried: usize::from(tried),
        });
        true
    }

    /// [`LiveEvent::Pop`]: the instance done off its stack; `false` if it had none.
    fn pop(&mut self, stack: u8) -> bool {
        let stack = self.stack(stack);
        let Some((_, method)) = self.stacks.get_mut(&stack).and_then(|s| s.pop()) else {
            return false;
        };
        self.record(&Event::Pop {
            stack,
            method: &method,
        });
        true
    }

    /// [`LiveEvent::GoalReached`]: the goal's entry and those above it popped, as the recorder
    /// ends them.
    fn goal_reached(&mut self, stack: u8, task: &D::Task) {
        let stack = self.stack(stack);
        if let Some(entries) = self.stacks.get_mut(&stack) {
            if let Some(k) = entries.iter().position(|(t, _)| t == task) {
                entries.truncate(k);
            }
        }
        self.record(&Event::GoalReached { stack, task });
    }

    /// [`LiveEvent::Split`]: `count` sub-stacks of `stack`, from `first` on.
    fn split(&mut self, stack: u8, first: u8, count: u8) {
        let stack = self.stack(stack);
        let first_id = self.stack(first);
        for k in 0..u16::from(count) {
            let sub = StackId(first_id.0.wrapping_add(k));
            self.ids.insert(sub.0 as u8, sub);
            self.parents.insert(sub, stack);
            self.stacks.insert(sub, Vec::new());
            self.next_stack = self.next_stack.max(sub.0.wrapping_add(1));
        }
        self.record(&Event::Split {
            stack,
            first: first_id,
            count,
        });
    }

    /// The terminal's picture: the screen cleared, the trees, the latest log lines, the counts.
    pub fn screen(&self, heading: &str, lines: usize) -> String {
        let mut out = String::from("\x1b[H\x1b[2J");
        out.push_str(&self.text(heading, lines));
        out
    }

    /// The view as text: a heading, the trees, the latest `lines` log lines, the counts.
    pub fn text(&self, heading: &str, lines: usize) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let c = self.counts;
        let _ = writeln!(out, "== {heading} · t={}", self.now);
        out.push_str(&self.recorder().tree());
        let events = &self.history().events;
        let _ = writeln!(out, "--");
        for e in &events[events.len().saturating_sub(lines)..] {
            let _ = writeln!(out, "[t={:>3}] {}", e.tick, e.text);
        }
        let _ = writeln!(
            out,
            "-- {} events; dropped: {} by the engine, {} frames damaged; {} skipped after a gap",
            c.events, c.lost, c.damaged, c.unplaced
        );
        out
    }
}

/// What a live watch saw.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Watched {
    /// Messages decoded (trace events and the rest).
    pub messages: u32,
    /// The view's counts.
    pub counts: Counts,
}

/// How often the terminal is redrawn at most.
const REDRAW: Duration = Duration::from_millis(100);

#[cfg(feature = "domains")]
/// Watches the fetch engine at `place` ([`monitor_for`]).
pub fn monitor(
    place: &Where,
    duration: Duration,
    options: &Options,
    out: &mut impl Write,
    redraw: bool,
    html: Option<&Path>,
) -> io::Result<Watched> {
    monitor_for::<Fetch>(place, duration, options, out, redraw, html)
}

/// Watches the engine of domain `D` at `place` for `duration` or until it closes the
/// connection, drawing its trees as they grow: redrawn on `out` (a terminal) when `redraw`,
/// else the final trees only; the HTML page written to `html` every second while new events
/// come, and when the watch ends. Sends nothing.
pub fn monitor_for<D: WireDomain>(
    place: &Where,
    duration: Duration,
    options: &Options,
    out: &mut impl Write,
    redraw: bool,
    html: Option<&Path>,
) -> io::Result<Watched> {
    let (opened, closed) = port::open(place, options)?;
    let heading = format!("live: {} engine at {place}", D::NAME);
    let (watched, view) = opened.carry(Watch::<_, D> {
        domain: core::marker::PhantomData,
        duration,
        closed,
        out: &mut *out,
        redraw,
        heading: &heading,
        html,
    })?;
    if !redraw {
        out.write_all(view.text(&heading, 0).as_bytes())?;
    }
    if let Some(path) = html {
        std::fs::write(path, view.page(&heading))?;
    }
    Ok(watched)
}

/// The HTML page of a view, with its gaps marked.
pub fn page_of<D: WireDomain>(heading: &str, view: LiveView<D>) -> String {
    view.page(heading)
}

impl<D: WireDomain> LiveView<D> {
    /// The HTML page of the view as it stands, with its gaps marked; the view goes on.
    pub fn page(&self, heading: &str) -> String {
        page::html(heading, &[self.run(heading)])
    }

    /// The view as it stands as one run of a page titled `title`, with its gaps marked (a
    /// page of several runs, such as `lab qemu live --html`'s, one per scenario).
    pub fn run(&self, title: &str) -> Run {
        let c = self.counts;
        let recorder = self.recorder();
        let mut history = self.history().clone();
        history.finish(recorder);
        Run {
            title: title.to_string(),
            metrics: format!(
                "{}; {} events, {} dropped by the engine, {} frames damaged",
                recorder.metrics, c.events, c.lost, c.damaged
            ),
            history,
        }
    }
}

struct Watch<'a, W, D> {
    domain: core::marker::PhantomData<D>,
    duration: Duration,
    closed: Closed,
    out: &'a mut W,
    redraw: bool,
    heading: &'a str,
    html: Option<&'a Path>,
}

/// How often the HTML page is written again while the watch goes on.
const REWRITE: Duration = Duration::from_secs(1);

impl<W: Write, D: WireDomain> Carry for Watch<'_, W, D> {
    type Output = io::Result<(Watched, LiveView<D>)>;

    fn carry<T: Transport>(self, mut transport: T) -> Self::Output {
        let start = Instant::now();
        let mut view = LiveView::<D>::new(D::State::default());
        let mut watched = Watched::default();
        let mut drawn = Instant::now() - REDRAW;
        let mut written = Instant::now();
        let (mut dirty, mut unwritten) = (false, false);
        while start.elapsed() < self.duration {
            match transport.receive() {
                // The port's reads wait a little for a byte, so this loop does not spin.
                None if self.closed.get() => break,
                None => {}
                Some(Ok(bytes)) => match Message::<D>::decode(bytes) {
                    Ok(m) => {
                        watched.messages += 1;
                        let traced = view.message(&m);
                        dirty |= traced;
                        unwritten |= traced;
                    }
                    Err(_) => view.damaged(),
                },
                Some(Err(_)) => view.damaged(),
            }
            if self.redraw && dirty && drawn.elapsed() >= REDRAW {
                self.out
                    .write_all(view.screen(self.heading, 8).as_bytes())?;
                self.out.flush()?;
                drawn = Instant::now();
                dirty = false;
            }
            if let Some(path) = self
                .html
                .filter(|_| unwritten && written.elapsed() >= REWRITE)
            {
                std::fs::write(path, view.page(self.heading))?;
                written = Instant::now();
                unwritten = false;
            }
        }
        if self.redraw {
            self.out
                .write_all(view.screen(self.heading, 8).as_bytes())?;
        }
        watched.counts = view.counts();
        Ok((watched, view))
    }
}
