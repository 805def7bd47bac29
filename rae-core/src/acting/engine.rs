//! RAE: the agenda of refinement stacks, `Progress` and `Retry`, as in the slides.
//!
//! One [`Rae::step`] is one iteration of the slides' outer loop: read the whole input stream
//! (external tasks and events, command statuses, facts, and the platform's controls), then call
//! `Progress` once on every stack of the agenda and drop the stacks that are done. The agenda is
//! ordered by the tasks' declared priority, then events before tasks, then age.
//!
//! `concurrent!` splits a stack: the entry whose body reached it waits, and one sub-stack per
//! branch joins the agenda, progressed like any other stack. A sub-stack's bottom is the branch
//! of its parent's frame; the subtasks the branch refines are its entries. When every branch has
//! ended, the body goes on; when one fails, its siblings are dropped (their running commands
//! cancelled) and the method fails, so `Retry` follows in the parent stack.
//!
//! An entry of a stack is the slides' `(τ, m, i, tried)`: `m` is the method instance's coroutine
//! frame, whose program counter is `i`; `τ` is rebuilt from `m`'s parameters when `Retry` needs
//! it, so it is not stored. Every capacity is a const generic; running out of one is reported
//! through the trace and handled the way the slides handle a missing candidate, by `Retry`.

use crate::acting::domain::{Coroutine, Domain, Failure, InstanceId, Instances, Kind, Step};
use crate::acting::platform::{CommandId, Input, Outcome, Platform, PlatformError, Reason, Status};
use crate::acting::trace::{Capacity, Event, Trace};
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
    /// Branches of its `concurrent!` still running; the entry waits while there are any.
    branches: u8,
    /// Whether the method has a `stop:` condition, which `Progress` monitors.
    stop: bool,
}

/// A refinement stack: the bottom entry serves the external task or event; a sub-stack's bottom
/// is a branch of its parent's top entry.
#[derive(Clone, Debug)]
struct Stack<D: Domain, const DEPTH: usize, const TRIED: usize> {
    id: StackId,
    /// The external task or event.
    root: D::Task,
    /// Where it stands on the agenda: higher first.
    rank: (u8, u8),
    suspended: bool,
    deadline: Option<u32>,
    /// Done with: swept from the agenda at the end of the step.
    dead: bool,
    /// For a sub-stack: the stack that split, and the branch (from 1) this one runs.
    branch: Option<(StackId, u8)>,
    /// For a sub-stack: the command its branch itself waits for.
    branch_waiting: Option<CommandId>,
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
/// - `STACKS`: refinement stacks on the agenda (external tasks and events at once, and the
///   sub-stacks of concurrent branches).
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

    /// How many stacks are on the agenda, sub-stacks included.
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
                    if let Some(s) = self.root_of(&task) {
                        self.agenda[s].deadline = Some(at);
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
        // Splits insert sub-stacks right after their parent; they progress in this step too.
        while i < self.agenda.len() {
            let stack = &self.agenda[i];
            if !stack.dead && !stack.suspended {
                match (stack.deadline, now) {
                    (Some(at), Some(now)) if now >= at => {
                        let root = stack.root.clone();
                        self.stop(&root, Outcome::DeadlineMissed, platform, trace);
                    }
                    _ => self.progress(i, platform, trace, chooser),
                }
            }
            i += 1;
        }
        self.agenda.retain(|s| !s.dead);
    }

    /// The position of the live stack of external task `root`.
    fn root_of(&self, root: &D::Task) -> Option<usize> {
        self.agenda
            .iter()
            .position(|s| !s.dead && s.branch.is_none() && s.root == *root)
    }

    /// Drops the stack of external task `root`, with its sub-stacks, cancelling their running
    /// commands.
    fn stop<P: Platform<D>, T: Trace<D>>(
        &mut self,
        root: &D::Task,
        outcome: Outcome,
        p: &mut P,
        t: &mut T,
    ) {
        if let Some(k) = self.root_of(root) {
            let id = self.agenda[k].id;
            self.kill(k, p, t);
            Self::output(Some(id), root, outcome, p, t);
        }
    }

    fn suspend<T: Trace<D>>(&mut self, root: &D::Task, suspended: bool, t: &mut T) {
        // The stack and its sub-stacks share the root task.
        for s in self
            .agenda
            .iter_mut()
            .filter(|s| !s.dead && s.root == *root)
        {
            s.suspended = suspended;
            if s.branch.is_none() {
                t.record(&Event::Suspended {
                    stack: s.id,
                    suspended,
                });
            }
        }
    }

    /// Marks stack `k` and its sub-stacks done, cancelling every command they run.
    fn kill<P: Platform<D>, T: Trace<D>>(&mut self, k: usize, p: &mut P, t: &mut T) {
        let stack = &mut self.agenda[k];
        stack.dead = true;
        let id = stack.id;
        let waiting = stack.branch_waiting.take().into_iter();
        let mut ids: Vec<CommandId, DEPTH, u8> = Vec::new();
        for w in waiting.chain(stack.entries.iter().filter_map(|e| e.waiting)) {
            let _ = ids.push(w);
        }
        for w in ids {
            Self::cancel(&mut self.in_flight, id, w, p, t);
        }
        self.kill_children(id, p, t);
    }

    /// Drops the sub-stacks of stack `parent`.
    fn kill_children<P: Platform<D>, T: Trace<D>>(
        &mut self,
        parent: StackId,
        p: &mut P,
        t: &mut T,
    ) {
        let mut j = 0;
        while j < self.agenda.len() {
            let s = &self.agenda[j];
            if !s.dead && s.branch.is_some_and(|(of, _)| of == parent) {
                self.kill(j, p, t);
            }
            j += 1;
        }
    }

    /// Forgets command `id`; cancels it on the platform if it still runs.
    fn cancel<P: Platform<D>, T: Trace<D>>(
        in_flight: &mut Vec<(CommandId, Status), COMMANDS, u8>,
        stack: StackId,
        id: CommandId,
        p: &mut P,
        t: &mut T,
    ) {
        if let Some(i) = in_flight.iter().position(|(c, _)| *c == id) {
            if in_flight.swap_remove(i).1 == Status::Running {
                p.cancel(id);
                t.record(&Event::Cancel { stack, id });
            }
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
        let id = self.fresh_stack_id();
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
            dead: false,
            branch: None,
            branch_waiting: None,
            entries,
        };
        let pushed = pushed && self.agenda.insert(at, stack).is_ok();
        debug_assert!(pushed);
    }

    fn fresh_stack_id(&mut self) -> StackId {
        loop {
            let id = StackId(self.next_stack);
            self.next_stack = self.next_stack.wrapping_add(1);
            if !self.agenda.iter().any(|s| s.id == id) {
                return id;
            }
        }
    }

    /// `Progress(stack)` for the stack at position `i` of the agenda.
    fn progress<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        let sid = self.agenda[i].id;

        // Goals and stop conditions are monitored, in one pass: the lowest entry whose goal
        // holds ends with all above it; the lowest whose `stop:` holds fails.
        let state = &self.state;
        let monitored = self.agenda[i]
            .entries
            .iter()
            .enumerate()
            .find_map(|(k, e)| {
                if e.goal && D::holds(&e.method.task(), state) {
                    Some((k, true))
                } else if e.stop && e.method.stopped(state) {
                    Some((k, false))
                } else {
                    None
                }
            });
        if let Some((k, reached)) = monitored {
            if !reached {
                self.cut(i, k + 1, p, t);
                return self.failed(i, false, Failure::Stopped, p, t, chooser);
            }
            let goal = self.agenda[i].entries[k].method.task();
            self.cut(i, k, p, t);
            t.record(&Event::GoalReached {
                stack: sid,
                task: &goal,
            });
            if self.agenda[i].entries.is_empty() && self.agenda[i].branch.is_none() {
                self.agenda[i].dead = true;
                Self::output(Some(sid), &goal, Outcome::Accomplished, p, t);
            }
            return;
        }

        // A sub-stack whose entries are done runs its branch of the parent's frame.
        let Some(top) = self.agenda[i].entries.last_mut() else {
            if let Some((parent, k)) = self.agenda[i].branch {
                self.progress_branch(i, parent, k, p, t, chooser);
            }
            return;
        };
        // An entry that split waits for its branches.
        if top.branches > 0 {
            return;
        }

        // if i ≠ nil and m[i] is a command: case status(m[i])
        if let Some(id) = top.waiting {
            match Self::status(&mut self.in_flight, sid, id, t) {
                Status::Running => return,
                Status::Failed(_) => return self.fail(i, p, t, chooser),
                Status::Done => top.waiting = None,
            }
        }

        // i ← nextstep(m, i); case type(m[i])
        let step = top.method.resume(&self.state);
        self.handle(i, false, step, p, t, chooser);
    }

    /// Drops the entries of stack `i` from position `keep` up, and stops what the one left on
    /// top was doing: its command is cancelled and its branches dropped.
    fn cut<P: Platform<D>, T: Trace<D>>(&mut self, i: usize, keep: usize, p: &mut P, t: &mut T) {
        let sid = self.agenda[i].id;
        let mut split = false;
        while self.agenda[i].entries.len() > keep {
            if let Some(e) = self.agenda[i].entries.pop() {
                split |= e.branches > 0;
                if let Some(id) = e.waiting {
                    Self::cancel(&mut self.in_flight, sid, id, p, t);
                }
            }
        }
        if let Some(top) = self.agenda[i].entries.last_mut() {
            split |= core::mem::take(&mut top.branches) > 0;
            if let Some(id) = top.waiting.take() {
                Self::cancel(&mut self.in_flight, sid, id, p, t);
            }
        }
        if split {
            self.kill_children(sid, p, t);
        }
    }

    /// One step of branch `k` of the top entry of stack `parent`, run by sub-stack `i`.
    #[allow(clippy::too_many_arguments)]
    fn progress_branch<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        parent: StackId,
        k: u8,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        let sid = self.agenda[i].id;
        if let Some(id) = self.agenda[i].branch_waiting {
            match Self::status(&mut self.in_flight, sid, id, t) {
                Status::Running => return,
                Status::Failed(_) => return self.branch_failed(i, p, t, chooser),
                Status::Done => self.agenda[i].branch_waiting = None,
            }
        }
        let Some(pi) = self.agenda.iter().position(|s| !s.dead && s.id == parent) else {
            self.agenda[i].dead = true;
            return;
        };
        let Some(frame) = self.agenda[pi].entries.last_mut() else {
            self.agenda[i].dead = true;
            return;
        };
        let step = frame.method.resume_branch(k, &self.state);
        self.handle(i, true, step, p, t, chooser);
    }

    /// The status of command `id` as `Progress` sees it (traced), forgotten once final.
    fn status<T: Trace<D>>(
        in_flight: &mut Vec<(CommandId, Status), COMMANDS, u8>,
        stack: StackId,
        id: CommandId,
        t: &mut T,
    ) -> Status {
        let status = match in_flight.iter().position(|(i, _)| *i == id) {
            Some(k) => {
                let status = in_flight[k].1;
                if status != Status::Running {
                    in_flight.swap_remove(k);
                }
                status
            }
            // Unreachable while the engine alone removes commands from the table.
            None => Status::Failed(Reason::Untracked),
        };
        t.record(&Event::Status { stack, id, status });
        status
    }

    /// The method whose step stack `i` runs: its top entry's, or for a branch its parent's.
    fn method_of(&self, i: usize, branch: bool) -> Option<&D::Method> {
        if !branch {
            return self.agenda[i].entries.last().map(|e| &e.method);
        }
        let (parent, _) = self.agenda[i].branch?;
        let pi = self.agenda.iter().position(|s| !s.dead && s.id == parent)?;
        self.agenda[pi].entries.last().map(|e| &e.method)
    }

    /// Carries out the step a body (or, with `branch`, a branch) of stack `i` reached.
    #[allow(clippy::too_many_arguments)]
    fn handle<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        branch: bool,
        step: Step<D>,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        let sid = self.agenda[i].id;
        match step {
            Step::Assign(fact) => match D::apply(&mut self.state, &fact) {
                Ok(()) => t.record(&Event::Assign {
                    stack: sid,
                    fact: &fact,
                }),
                Err(e) => self.failed(i, branch, Failure::Range(e), p, t, chooser),
            },
            Step::Command(command) => {
                let id = Self::fresh_command_id(&mut self.next_command, &self.in_flight);
                if self.in_flight.push((id, Status::Running)).is_err() {
                    self.counters.capacity += 1;
                    t.record(&Event::Capacity {
                        stack: Some(sid),
                        capacity: Capacity::Commands,
                    });
                    return self.fail_at(i, branch, p, t, chooser);
                }
                match p.trigger(id, &command) {
                    Ok(()) => {
                        let stack = &mut self.agenda[i];
                        match stack.entries.last_mut() {
                            Some(top) if !branch => top.waiting = Some(id),
                            _ => stack.branch_waiting = Some(id),
                        }
                        t.record(&Event::Trigger {
                            stack: sid,
                            id,
                            command: &command,
                        });
                    }
                    Err(e) => {
                        self.in_flight.pop();
                        t.record(&Event::TriggerFailed {
                            stack: sid,
                            command: &command,
                            error: e.kind(),
                        });
                        self.fail_at(i, branch, p, t, chooser);
                    }
                }
            }
            Step::Task(sub) if D::holds(&sub, &self.state) => t.record(&Event::GoalReached {
                stack: sid,
                task: &sub,
            }),
            Step::Task(sub) => match chooser.choose(&sub, &self.state, &[]) {
                None => {
                    t.record(&Event::NoCandidate {
                        stack: sid,
                        task: &sub,
                    });
                    self.fail_at(i, branch, p, t, chooser);
                }
                Some(method) => {
                    let stack = &mut self.agenda[i];
                    if stack.entries.is_full() {
                        self.counters.capacity += 1;
                        t.record(&Event::Capacity {
                            stack: Some(sid),
                            capacity: Capacity::Depth,
                        });
                        return self.fail_at(i, branch, p, t, chooser);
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
            Step::Concurrent(_) if branch => {
                // Refused at compile time; a frame that still asks fails.
                self.failed(i, branch, Failure::Fail, p, t, chooser)
            }
            Step::Concurrent(n) => self.split(i, n, p, t, chooser),
            // wait_until: nothing this Progress; the frame tests again at the next one.
            Step::Wait => {}
            Step::Suspend => {
                let root = self.agenda[i].root.clone();
                self.suspend(&root, true, t);
            }
            Step::Fail(failure) => self.failed(i, branch, failure, p, t, chooser),
            Step::Done if branch => {
                self.agenda[i].dead = true;
                t.record(&Event::Joined { stack: sid });
                if let Some((parent, _)) = self.agenda[i].branch {
                    if let Some(top) = self
                        .agenda
                        .iter_mut()
                        .find(|s| !s.dead && s.id == parent)
                        .and_then(|s| s.entries.last_mut())
                    {
                        top.branches = top.branches.saturating_sub(1);
                    }
                }
            }
            Step::Done => {
                let stack = &mut self.agenda[i];
                let Some(top) = stack.entries.last() else {
                    return;
                };
                if top.goal && !D::holds(&top.method.task(), &self.state) {
                    return self.failed(i, false, Failure::GoalNotReached, p, t, chooser);
                }
                if let Some(done) = stack.entries.pop() {
                    t.record(&Event::Pop {
                        stack: sid,
                        method: &done.method,
                    });
                    if stack.entries.is_empty() && stack.branch.is_none() {
                        stack.dead = true;
                        Self::output(Some(sid), &done.method.task(), Outcome::Accomplished, p, t);
                    }
                }
            }
        }
    }

    /// The top entry of stack `i` splits into `n` sub-stacks, one per branch.
    fn split<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        n: u8,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        if self.agenda.capacity() - self.agenda.len() < n as usize {
            self.counters.capacity += 1;
            t.record(&Event::Capacity {
                stack: Some(self.agenda[i].id),
                capacity: Capacity::Stacks,
            });
            return self.fail_at(i, false, p, t, chooser);
        }
        let (sid, root, rank, suspended) = {
            let s = &self.agenda[i];
            (s.id, s.root.clone(), s.rank, s.suspended)
        };
        if let Some(top) = self.agenda[i].entries.last_mut() {
            top.branches = n;
        }
        let mut first = None;
        for k in 1..=n {
            let id = self.fresh_stack_id();
            first.get_or_insert(id);
            let sub = Stack {
                id,
                root: root.clone(),
                rank,
                suspended,
                deadline: None,
                dead: false,
                branch: Some((sid, k)),
                branch_waiting: None,
                entries: Vec::new(),
            };
            // Room was checked above.
            let _ = self.agenda.insert(i + k as usize, sub);
        }
        t.record(&Event::Split {
            stack: sid,
            first: first.unwrap_or(sid),
            count: n,
        });
    }

    /// The method stack `i` runs failed with `failure`.
    #[allow(clippy::too_many_arguments)]
    fn failed<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        branch: bool,
        failure: Failure,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        if let Some(method) = self.method_of(i, branch) {
            t.record(&Event::Fail {
                stack: self.agenda[i].id,
                method,
                failure,
            });
        }
        self.fail_at(i, branch, p, t, chooser);
    }

    fn fail_at<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        branch: bool,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        if branch {
            self.branch_failed(i, p, t, chooser)
        } else {
            self.fail(i, p, t, chooser)
        }
    }

    /// `Retry(stack)` for stack `i`; a sub-stack with nothing left to retry fails its branch.
    fn fail<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        let exhausted = Self::retry(
            &mut self.agenda[i],
            &self.state,
            &mut self.counters,
            t,
            chooser,
        );
        if let Some(task) = exhausted {
            if self.agenda[i].branch.is_some() {
                self.branch_failed(i, p, t, chooser);
            } else {
                self.agenda[i].dead = true;
                Self::output(
                    Some(self.agenda[i].id),
                    &task,
                    Outcome::FailedToAccomplish,
                    p,
                    t,
                );
            }
        }
    }

    /// Branch of sub-stack `i` failed: drop it and its siblings, and fail the method that split.
    fn branch_failed<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        p: &mut P,
        t: &mut T,
        chooser: &mut C,
    ) {
        let Some((parent, _)) = self.agenda[i].branch else {
            return;
        };
        self.kill(i, p, t);
        self.kill_children(parent, p, t);
        let Some(pi) = self.agenda.iter().position(|s| !s.dead && s.id == parent) else {
            return;
        };
        if let Some(top) = self.agenda[pi].entries.last_mut() {
            top.branches = 0;
        }
        self.failed(pi, false, Failure::Branch, p, t, chooser);
    }

    /// `Retry(stack)`: pop the failed entry, add its instance to `tried`, and push an untried
    /// instance of the same task chosen in the *current* state; with none left, fail the entry
    /// below. Returns the task of the last entry popped when the stack ran out of entries.
    fn retry<T: Trace<D>, C: Choose<D>>(
        stack: &mut Stack<D, DEPTH, TRIED>,
        state: &D::State,
        counters: &mut Counters,
        t: &mut T,
        chooser: &mut C,
    ) -> Option<D::Task> {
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
                return None;
            }
            if stack.entries.is_empty() {
                return Some(task);
            }
        }
        None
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
        let stop = method.has_stop();
        Entry {
            method,
            tried,
            waiting: None,
            goal,
            branches: 0,
            stop,
        }
    }
}
