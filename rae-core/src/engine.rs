//! RAE: the agenda of refinement stacks, `Progress` and `Retry`, as in the slides.
//!
//! One [`Rae::step`] is one iteration of the slides' outer loop: read the whole input stream
//! (external tasks and events, command statuses, facts), then call `Progress` once on every
//! stack of the agenda, in the order the stacks were created, and drop the stacks that emptied.
//!
//! An entry of a stack is the slides' `(τ, m, i, tried)`: `m` is the method instance's coroutine
//! frame, whose program counter is `i`; `τ` is rebuilt from `m`'s parameters when `Retry` needs
//! it, so it is not stored. Every capacity is a const generic; running out of one is reported
//! through the trace and handled the way the slides handle a missing candidate, by `Retry`.

use crate::domain::{Coroutine, Domain, Failure, InstanceId, Instances, Kind, Step};
use crate::platform::{CommandId, Input, Outcome, Platform, PlatformError, Status};
use crate::trace::{Capacity, Event, Trace};
use heapless::Vec;

/// The number of a refinement stack, given when its external task or event is read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StackId(pub u16);

impl core::fmt::Display for StackId {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "s{}", self.0)
    }
}

/// Counts of inputs the engine dropped or capacities it ran out of, for health monitoring.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Facts from the platform whose value was outside the variable's range.
    pub rejected_facts: u32,
    /// Statuses for commands that were not in flight.
    pub unknown_statuses: u32,
    /// Times a capacity ran out.
    pub capacity: u32,
}

/// One entry `(τ, m, i, tried)` of a refinement stack.
#[derive(Clone, Debug)]
struct Entry<D: Domain, const TRIED: usize> {
    method: D::Method,
    tried: Vec<InstanceId, TRIED, u8>,
    /// The command `m[i]` this entry waits for, if `m[i]` is a command.
    waiting: Option<CommandId>,
    /// Whether the entry's task is a goal, which `Progress` monitors.
    goal: bool,
}

/// A refinement stack: the bottom entry serves the external task or event.
#[derive(Clone, Debug)]
struct Stack<D: Domain, const DEPTH: usize, const TRIED: usize> {
    id: StackId,
    /// The external task or event.
    root: D::Task,
    /// Where it stands on the agenda: higher first.
    rank: (u8, u8),
    suspended: bool,
    deadline: Option<u32>,
    entries: Vec<Entry<D, TRIED>, DEPTH, u8>,
}

/// A read-only view of one entry of a stack, top first when listed by [`Rae::entries`].
#[derive(Debug)]
pub struct EntryView<'a, D: Domain> {
    /// The method instance `m`, with its frame.
    pub method: &'a D::Method,
    /// The instances already tried for this entry's task.
    pub tried: &'a [InstanceId],
    /// The command this entry waits for.
    pub waiting: Option<CommandId>,
}

/// The refinement acting engine.
///
/// - `STACKS`: refinement stacks on the agenda (external tasks and events at once).
/// - `DEPTH`: entries on one stack.
/// - `TRIED`: method instances remembered in one entry's `tried`.
/// - `COMMANDS`: commands in flight at once.
///
/// Each is at least 1 and at most 255, and `DEPTH` at least [`Domain::MIN_DEPTH`], checked at
/// compile time.
#[derive(Clone)]
pub struct Rae<
    D: Domain,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize = 4,
    const COMMANDS: usize = 4,
> {
    state: D::State,
    agenda: Vec<Stack<D, DEPTH, TRIED>, STACKS, u8>,
    in_flight: Vec<(CommandId, Status), COMMANDS, u8>,
    next_command: u16,
    next_stack: u16,
    counters: Counters,
}

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    const CAPACITIES_OK: () = {
        assert!(STACKS >= 1 && STACKS <= 255, "STACKS must be in 1..=255");
        assert!(DEPTH >= 1 && DEPTH <= 255, "DEPTH must be in 1..=255");
        assert!(TRIED >= 1 && TRIED <= 255, "TRIED must be in 1..=255");
        assert!(
            COMMANDS >= 1 && COMMANDS <= 255,
            "COMMANDS must be in 1..=255"
        );
        assert!(
            DEPTH >= D::MIN_DEPTH,
            "DEPTH is below the domain's task hierarchy (Domain::MIN_DEPTH)"
        );
    };

    /// An engine with an empty agenda, acting from the state `xi`.
    pub const fn new(xi: D::State) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::CAPACITIES_OK;
        Rae {
            state: xi,
            agenda: Vec::new(),
            in_flight: Vec::new(),
            next_command: 0,
            next_stack: 0,
            counters: Counters {
                rejected_facts: 0,
                unknown_statuses: 0,
                capacity: 0,
            },
        }
    }

    /// The actor's current state ξ.
    pub fn state(&self) -> &D::State {
        &self.state
    }

    /// Whether the agenda is empty.
    pub fn is_idle(&self) -> bool {
        self.agenda.is_empty()
    }

    /// How many stacks are on the agenda.
    pub fn agenda_len(&self) -> usize {
        self.agenda.len()
    }

    /// How many commands are in flight.
    pub fn commands_in_flight(&self) -> usize {
        self.in_flight.len()
    }

    /// What the engine has dropped or run out of so far.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The ids of the stacks on the agenda, in the order `Progress` visits them.
    pub fn stacks(&self) -> impl Iterator<Item = StackId> + '_ {
        self.agenda.iter().map(|s| s.id)
    }

    /// The entries of stack `id`, top first as the slides write them; empty if there is no such
    /// stack.
    pub fn entries(&self, id: StackId) -> impl Iterator<Item = EntryView<'_, D>> + '_ {
        self.agenda
            .iter()
            .filter(move |s| s.id == id)
            .flat_map(|s| s.entries.iter().rev())
            .map(|e| EntryView {
                method: &e.method,
                tried: &e.tried,
                waiting: e.waiting,
            })
    }

    /// One iteration of the outer loop of `Rae`: drain the platform's inputs, reading external
    /// tasks and events into new stacks, then `Progress` every stack once. Method instances are
    /// chosen as the slides' "arbitrarily": the first applicable one in the domain's order.
    pub fn step<P: Platform<D>, T: Trace<D>>(&mut self, platform: &mut P, trace: &mut T) {
        self.step_with(platform, trace, &mut FirstApplicable);
    }

    /// [`Rae::step`], choosing method instances with `chooser` (for instance a planner: acting
    /// with lookahead).
    pub fn step_with<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        platform: &mut P,
        trace: &mut T,
        chooser: &mut C,
    ) {
        while let Some(input) = platform.poll() {
            match input {
                Input::Task(task) => self.address(task, platform, trace, chooser),
                Input::Status(id, status) => {
                    match self.in_flight.iter_mut().find(|(i, _)| *i == id) {
                        Some(entry) => entry.1 = status,
                        None => {
                            self.counters.unknown_statuses += 1;
                            trace.record(&Event::UnknownStatus { id });
                        }
                    }
                }
                Input::Cancel(task) => self.stop(&task, Outcome::Cancelled, platform, trace),
                Input::Suspend(task) => self.suspend(&task, true, trace),
                Input::Resume(task) => self.suspend(&task, false, trace),
                Input::Deadline(task, at) => {
                    if let Some(s) = self.agenda.iter_mut().find(|s| s.root == task) {
                        s.deadline = Some(at);
                    }
                }
                Input::Fact(fact) => {
                    let result = D::apply(&mut self.state, &fact);
                    if result.is_err() {
                        self.counters.rejected_facts += 1;
                    }
                    trace.record(&Event::Fact {
                        fact: &fact,
                        result,
                    });
                }
            }
        }
        let now = platform.now();
        let mut i = 0;
        while i < self.agenda.len() {
            let stack = &self.agenda[i];
            if let (Some(at), Some(now)) = (stack.deadline, now) {
                if now >= at {
                    let root = stack.root.clone();
                    self.stop(&root, Outcome::DeadlineMissed, platform, trace);
                    continue;
                }
            }
            if !stack.suspended {
                self.progress(i, platform, trace, chooser);
            }
            if self.agenda.get(i).is_some_and(|s| s.entries.is_empty()) {
                self.agenda.remove(i);
            } else {
                i += 1;
            }
        }
    }

    /// Drops the stack of external task `root`, cancelling its running commands.
    fn stop<P: Platform<D>, T: Trace<D>>(
        &mut self,
        root: &D::Task,
        outcome: Outcome,
        p: &mut P,
        t: &mut T,
    ) {
        let Some(k) = self.agenda.iter().position(|s| s.root == *root) else {
            return;
        };
        let stack = self.agenda.remove(k);
        for e in stack.entries.iter().rev() {
            if let Some(id) = e.waiting {
                if let Some(i) = self.in_flight.iter().position(|(c, _)| *c == id) {
                    if self.in_flight.swap_remove(i).1 == Status::Running {
                        p.cancel(id);
                        t.record(&Event::Cancel {
                            stack: stack.id,
                            id,
                        });
                    }
                }
            }
        }
        Self::output(Some(stack.id), root, outcome, p, t);
    }

    fn suspend<T: Trace<D>>(&mut self, root: &D::Task, suspended: bool, t: &mut T) {
        if let Some(s) = self.agenda.iter_mut().find(|s| s.root == *root) {
            s.suspended = suspended;
            t.record(&Event::Suspended {
                stack: s.id,
                suspended,
            });
        }
    }

    /// Reads one external task or event: choose an instance and put a new stack on the agenda.
    fn address<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        task: D::Task,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        t.record(&Event::Read { task: &task });
        if D::holds(&task, &self.state) {
            Self::output(None, &task, Outcome::Accomplished, p, t);
            return;
        }
        let Some(method) = chooser.choose(&task, &self.state, &[]) else {
            Self::output(None, &task, Outcome::FailedToAddress, p, t);
            return;
        };
        if self.agenda.is_full() {
            self.counters.capacity += 1;
            t.record(&Event::Capacity {
                stack: None,
                capacity: Capacity::Stacks,
            });
            Self::output(None, &task, Outcome::FailedToAddress, p, t);
            return;
        }
        let id = StackId(self.next_stack);
        self.next_stack = self.next_stack.wrapping_add(1);
        t.record(&Event::Push {
            stack: id,
            depth: 0,
            task: &task,
            method: &method,
            retry: false,
        });
        let mut entries = Vec::new();
        // DEPTH >= 1 and the agenda has room, both checked above.
        let pushed = entries.push(Entry::fresh(method, Vec::new())).is_ok();
        // The agenda is ordered by priority, then events before tasks, then age.
        let rank = (D::priority(&task), u8::from(D::kind(&task) == Kind::Event));
        let at = self
            .agenda
            .iter()
            .position(|s| s.rank < rank)
            .unwrap_or(self.agenda.len());
        let stack = Stack {
            id,
            root: task,
            rank,
            suspended: false,
            deadline: None,
            entries,
        };
        let pushed = pushed && self.agenda.insert(at, stack).is_ok();
        debug_assert!(pushed);
    }

    /// `Progress(stack)` for the stack at position `index` of the agenda.
    fn progress<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        index: usize,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        let Rae {
            state,
            agenda,
            in_flight,
            next_command,
            counters,
            ..
        } = self;
        let Some(stack) = agenda.get_mut(index) else {
            return;
        };
        let sid = stack.id;

        // Goals are monitored: the lowest goal entry that holds ends, with all above it.
        if let Some(k) = stack
            .entries
            .iter()
            .position(|e| e.goal && D::holds(&e.method.task(), state))
        {
            let goal = stack.entries[k].method.task();
            while stack.entries.len() > k {
                if let Some(id) = stack.entries.pop().and_then(|e| e.waiting) {
                    // A command still running is cancelled; a finished one is forgotten.
                    if let Some(i) = in_flight.iter().position(|(c, _)| *c == id) {
                        if in_flight.swap_remove(i).1 == Status::Running {
                            p.cancel(id);
                            t.record(&Event::Cancel { stack: sid, id });
                        }
                    }
                }
            }
            t.record(&Event::GoalReached {
                stack: sid,
                task: &goal,
            });
            if stack.entries.is_empty() {
                Self::output(Some(sid), &goal, Outcome::Accomplished, p, t);
            }
            return;
        }

        let Some(top) = stack.entries.last_mut() else {
            return;
        };

        // if i ≠ nil and m[i] is a command: case status(m[i])
        if let Some(id) = top.waiting {
            let status = match in_flight.iter().position(|(i, _)| *i == id) {
                Some(k) => {
                    let status = in_flight[k].1;
                    if status != Status::Running {
                        in_flight.swap_remove(k);
                    }
                    status
                }
                // Unreachable while the engine alone removes commands from the table.
                None => Status::Failed(u8::MAX),
            };
            t.record(&Event::Status {
                stack: sid,
                id,
                status,
            });
            match status {
                Status::Running => return,
                Status::Failed(_) => {
                    Self::retry(stack, state, counters, p, t, chooser);
                    return;
                }
                Status::Done => top.waiting = None,
            }
        }

        // i ← nextstep(m, i); case type(m[i])
        match top.method.resume(state) {
            Step::Assign(fact) => match D::apply(state, &fact) {
                Ok(()) => t.record(&Event::Assign {
                    stack: sid,
                    fact: &fact,
                }),
                Err(e) => {
                    t.record(&Event::Fail {
                        stack: sid,
                        method: &top.method,
                        failure: Failure::Range(e),
                    });
                    Self::retry(stack, state, counters, p, t, chooser);
                }
            },
            Step::Command(command) => {
                let id = Self::fresh_command_id(next_command, in_flight);
                if in_flight.push((id, Status::Running)).is_err() {
                    counters.capacity += 1;
                    t.record(&Event::Capacity {
                        stack: Some(sid),
                        capacity: Capacity::Commands,
                    });
                    Self::retry(stack, state, counters, p, t, chooser);
                    return;
                }
                match p.trigger(id, &command) {
                    Ok(()) => {
                        top.waiting = Some(id);
                        t.record(&Event::Trigger {
                            stack: sid,
                            id,
                            command: &command,
                        });
                    }
                    Err(e) => {
                        in_flight.pop();
                        t.record(&Event::TriggerFailed {
                            stack: sid,
                            command: &command,
                            error: e.kind(),
                        });
                        Self::retry(stack, state, counters, p, t, chooser);
                    }
                }
            }
            Step::Task(sub) if D::holds(&sub, state) => t.record(&Event::GoalReached {
                stack: sid,
                task: &sub,
            }),
            Step::Task(sub) => match chooser.choose(&sub, state, &[]) {
                None => {
                    t.record(&Event::NoCandidate {
                        stack: sid,
                        task: &sub,
                    });
                    Self::retry(stack, state, counters, p, t, chooser);
                }
                Some(method) => {
                    if stack.entries.is_full() {
                        counters.capacity += 1;
                        t.record(&Event::Capacity {
                            stack: Some(sid),
                            capacity: Capacity::Depth,
                        });
                        Self::retry(stack, state, counters, p, t, chooser);
                        return;
                    }
                    t.record(&Event::Push {
                        stack: sid,
                        depth: stack.entries.len(),
                        task: &sub,
                        method: &method,
                        retry: false,
                    });
                    let _ = stack.entries.push(Entry::fresh(method, Vec::new()));
                }
            },
            Step::Fail(failure) => {
                t.record(&Event::Fail {
                    stack: sid,
                    method: &top.method,
                    failure,
                });
                Self::retry(stack, state, counters, p, t, chooser);
            }
            Step::Done if top.goal && !D::holds(&top.method.task(), state) => {
                t.record(&Event::Fail {
                    stack: sid,
                    method: &top.method,
                    failure: Failure::GoalNotReached,
                });
                Self::retry(stack, state, counters, p, t, chooser);
            }
            Step::Done => {
                if let Some(done) = stack.entries.pop() {
                    t.record(&Event::Pop {
                        stack: sid,
                        method: &done.method,
                    });
                    if stack.entries.is_empty() {
                        Self::output(Some(sid), &done.method.task(), Outcome::Accomplished, p, t);
                    }
                }
            }
        }
    }

    /// `Retry(stack)`: pop the failed entry, add its instance to `tried`, and push an untried
    /// instance of the same task chosen in the *current* state; with none left, fail the entry
    /// below, down to "failed to accomplish" the external task.
    fn retry<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        stack: &mut Stack<D, DEPTH, TRIED>,
        state: &D::State,
        counters: &mut Counters,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        while let Some(failed) = stack.entries.pop() {
            let task = failed.method.task();
            let mut tried = failed.tried;
            let room = tried.push(failed.method.instance()).is_ok();
            t.record(&Event::Retry {
                stack: stack.id,
                task: &task,
                failed: &failed.method,
                tried: tried.len(),
            });
            let next = if room {
                chooser.choose(&task, state, &tried)
            } else {
                counters.capacity += 1;
                t.record(&Event::Capacity {
                    stack: Some(stack.id),
                    capacity: Capacity::Tried,
                });
                None
            };
            if let Some(method) = next {
                t.record(&Event::Push {
                    stack: stack.id,
                    depth: stack.entries.len(),
                    task: &task,
                    method: &method,
                    retry: true,
                });
                // Room is certain: an entry was just popped.
                let _ = stack.entries.push(Entry::fresh(method, tried));
                return;
            }
            if stack.entries.is_empty() {
                Self::output(Some(stack.id), &task, Outcome::FailedToAccomplish, p, t);
            }
        }
    }

    fn output<P: Platform<D>, T: Trace<D>>(
        stack: Option<StackId>,
        task: &D::Task,
        outcome: Outcome,
        p: &mut P,
        t: &mut T,
    ) {
        t.record(&Event::Outcome {
            stack,
            task,
            outcome,
        });
        p.report(task, outcome);
    }

    /// A command id not in flight (ids wrap after 65536 commands).
    fn fresh_command_id(next: &mut u16, in_flight: &[(CommandId, Status)]) -> CommandId {
        loop {
            let id = CommandId(*next);
            *next = next.wrapping_add(1);
            if !in_flight.iter().any(|(i, _)| *i == id) {
                return id;
            }
        }
    }
}

/// How the engine picks a method instance for a task: the slides' "arbitrarily choose
/// m ∈ Instances(M, τ, ξ) \ tried".
pub trait Choose<D: Domain> {
    /// An applicable instance for `task` in `state` that is not in `tried`, or `None`.
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method>;
}

/// The default choice: the first applicable, untried instance in the domain's order.
#[derive(Clone, Copy, Debug, Default)]
pub struct FirstApplicable;

impl<D: Domain> Choose<D> for FirstApplicable {
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method> {
        Instances::<D>::new(task, state).find(|m| !tried.contains(&m.instance()))
    }
}

impl<D: Domain, const TRIED: usize> Entry<D, TRIED> {
    fn fresh(method: D::Method, tried: Vec<InstanceId, TRIED, u8>) -> Self {
        let goal = D::kind(&method.task()) == Kind::Goal;
        Entry {
            method,
            tried,
            waiting: None,
            goal,
        }
    }
}
