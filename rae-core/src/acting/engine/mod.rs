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
//!
//! The engine is read in the slides' parts:
//!
//! - this file: `Rae` itself, the agenda and the outer loop (read τ, address it, `Progress`
//!   every stack);
//! - `progress`: `Progress(stack)`, with the monitoring of goals and stop conditions;
//! - `step`: `case type(m[i])`, one function per kind of step;
//! - `retry`: `Retry(stack)` and every path by which a step or a method fails;
//! - `control`: what the platform asks from outside (cancel, suspend, resume, deadlines) and
//!   the cancelling of commands;
//! - `choose`: "arbitrarily choose m ∈ Candidates";
//! - `drive`: the [`Engine`] trait, `Rae` of any capacities as the run loops see it.
//!
//! What `Progress` needs from outside the engine (the platform, the trace and the chooser)
//! travels as one `Context` value.

pub mod bounds;
mod choose;
mod claims;
mod control;
mod drive;
mod progress;
mod retry;
mod step;
mod waiting;

pub use choose::{Choose, FirstApplicable, Frames, Parents};
pub use drive::Engine;
pub use waiting::Waiting;

/// The most entries `Retry` pops in one `Progress` of a stack. A failure that unwinds deeper
/// goes on at the stack's next `Progress`, in the state then current (as the slides' `Retry`
/// chooses in the current ξ), so one `Progress` costs at most this many scans for a candidate
/// whatever the stack's `DEPTH`, and the controller answers on time.
pub const RETRY_POPS: usize = 4;

use crate::acting::domain::{Coroutine, Domain, InstanceId, Kind};
use crate::acting::platform::{CommandId, Input, Outcome, Platform, Reason, Status};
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
    /// The declared cost of the commands this entry's body triggered and of its subtasks
    /// accomplished: what a chooser sees as spent on the current refinement ([`Parents`]);
    /// a retry, which replaces the entry, discards it.
    cost: u32,
    /// Its subtask failed after `Retry` had popped its share ([`RETRY_POPS`]) in one
    /// `Progress`: the next `Progress` goes on with `Retry`, from this entry.
    failed: bool,
}

impl<D: Domain, const TRIED: usize> Entry<D, TRIED> {
    /// `(τ, m, nil, tried)`: a method instance not started yet.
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
            cost: 0,
            failed: false,
        }
    }
}

/// A refinement stack: the bottom entry serves the external task or event; a sub-stack's bottom
/// is a branch of its parent's top entry.
///
/// Laid out in this order (`repr(C)`): the fields every scan of the agenda reads come first,
/// then the entries, whose length byte lands within the first 32 bytes, and the root task,
/// whose size is the domain's, last. The Cortex-M0 loads and stores a byte only at an offset
/// below 32 from a register (a half-word below 64, a word below 128) in one instruction;
/// where the compiler ordered them, every field but the deadline lay past the 448 bytes of
/// entries, each access an instruction more.
#[derive(Clone, Debug)]
#[repr(C)]
struct Stack<D: Domain, const DEPTH: usize, const TRIED: usize> {
    deadline: Option<u32>,
    id: StackId,
    /// Where it stands on the agenda: higher first.
    rank: (u8, u8),
    suspended: bool,
    /// Done with: swept from the agenda at the end of the step.
    dead: bool,
    /// Some entry may have a goal or a `stop:` condition for `Progress` to monitor: set when
    /// such an entry is pushed, cleared when monitoring finds none, so a stack without one
    /// pays a test, not a walk of its entries, at each `Progress`.
    watch: bool,
    /// Why the latest command of this stack or its branches failed or was refused: what its
    /// failure is reported with ([`Platform::report_why`]).
    failure: Option<Reason>,
    /// For a sub-stack: the stack that split, and the branch (from 1) this one runs.
    branch: Option<(StackId, u8)>,
    /// For a sub-stack: the command its branch itself waits for.
    branch_waiting: Option<CommandId>,
    entries: Vec<Entry<D, TRIED>, DEPTH, u8>,
    /// The external task or event.
    root: D::Task,
}

impl<D: Domain, const DEPTH: usize, const TRIED: usize> Stack<D, DEPTH, TRIED> {
    /// Whether this is the live stack of the external task or event `root` (not a sub-stack).
    fn serves(&self, root: &D::Task) -> bool {
        !self.dead && self.branch.is_none() && self.root == *root
    }

    /// Whether this is the live stack numbered `id`.
    fn is(&self, id: StackId) -> bool {
        !self.dead && self.id == id
    }

    /// Pushes `entry` on top, noting whether it is one to monitor. The caller checked room.
    fn push(&mut self, entry: Entry<D, TRIED>) {
        self.watch |= entry.goal || entry.stop;
        let _ = self.entries.push(entry);
    }

    /// The step that triggered command `id` came `from` here: the waiting is its.
    fn wait_for(&mut self, id: CommandId, from: Origin) {
        match self.entries.last_mut() {
            Some(top) if from == Origin::Top => top.waiting = Some(id),
            _ => self.branch_waiting = Some(id),
        }
    }
}

/// Where the step being carried out for a stack came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Origin {
    /// The body of the stack's own top entry.
    Top,
    /// The branch a sub-stack runs of its parent's top entry (the sub-stack has no entry of
    /// its own left to run).
    Branch,
}

/// What `Progress` needs from outside the engine: the platform it acts through, the trace it
/// reports to, and how it chooses method instances.
struct Context<'a, P, T, C> {
    platform: &'a mut P,
    trace: &'a mut T,
    chooser: &'a mut C,
    /// The platform's clock at this step, read once its inputs are drained.
    now: Option<u32>,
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

/// A command in flight: the status last heard for it, and the tick by which it must end.
#[derive(Clone, Copy, Debug)]
struct Flight {
    id: CommandId,
    status: Status,
    /// Past this tick of the platform's clock, a command still running times out.
    due: Option<u32>,
}

/// The commands in flight.
type InFlight<const COMMANDS: usize> = Vec<Flight, COMMANDS, u8>;

/// Whether tick `now` is at or past tick `at` on a clock that wraps: the two are taken to be
/// less than half the clock's range (2^31 ticks) apart.
fn reached(now: u32, at: u32) -> bool {
    now.wrapping_sub(at) < 1 << 31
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
///
/// # Where an engine lives
///
/// [`Rae::new`] (and [`Rae::with_default_timeout`]) is a `const fn`: given a state built in a
/// const context, an engine is a `static`'s initial value, evaluated at compile time and placed
/// in the image's data, so a large state never passes through the stack, and a state too large
/// for the memory fails at link time rather than at run time:
///
/// ```ignore
/// static ENGINE: Mutex<RefCell<Rae<MyDomain, 4, 16>>> =
///     Mutex::new(RefCell::new(Rae::new(MY_INITIAL_STATE)));
/// ```
///
/// Built at run time (`Rae::new(State::default())` in a function), the state is a value moved
/// into the engine, which the compiler may build on the stack first.
// In this order (`repr(C)`), for the Cortex-M0's short load and store offsets (see `Stack`):
// the state, whose address every body and scan is handed, at the engine's own; the commands in
// flight and the counters next; the agenda, 2 KB, last. Where the compiler ordered them, all
// but the timeout lay past the agenda, each reached by an offset loaded first.
#[derive(Clone)]
#[repr(C)]
pub struct Rae<
    D: Domain,
    const STACKS: usize,
    const DEPTH: usize,
    const TRIED: usize = 4,
    const COMMANDS: usize = 4,
> {
    state: D::State,
    in_flight: InFlight<COMMANDS>,
    next_command: u16,
    next_stack: u16,
    default_timeout: Option<u32>,
    counters: Counters,
    agenda: Vec<Stack<D, DEPTH, TRIED>, STACKS, u8>,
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
        if DEPTH < D::MIN_DEPTH {
            panic!("{}", D::DEPTH_TOO_SMALL);
        }
    };

    /// The agenda holds the domain's widest `concurrent!`: the body's stack and one per branch.
    /// The domain's own check comes first: it names the user's `concurrent!`.
    const BRANCHES_FIT: () = {
        #[allow(clippy::let_unit_value)]
        let () = <D::StacksFit<STACKS> as crate::StacksFit>::OK;
        Self::BRANCHES_FIT_ANY
    };

    /// The same for a domain written by hand, whose `StacksFit` checks nothing.
    const BRANCHES_FIT_ANY: () = assert!(
        D::MAX_BRANCHES == 0 || STACKS > D::MAX_BRANCHES,
        "STACKS is below the domain's widest concurrent! (Domain::MAX_BRANCHES + 1: the body's stack and one per branch); Rae::new_narrow builds it anyway"
    );

    /// An engine with an empty agenda, acting from the state `xi`. Fails to compile when
    /// `STACKS` cannot hold the domain's widest `concurrent!` ([`Domain::MAX_BRANCHES`]).
    pub const fn new(xi: D::State) -> Self {
        // Both checks here, not through `new_narrow`, so that a failing one names the line
        // that built the engine.
        #[allow(clippy::let_unit_value)]
        let () = Self::CAPACITIES_OK;
        #[allow(clippy::let_unit_value)]
        let () = Self::BRANCHES_FIT;
        Self::empty(xi)
    }

    /// An engine whose agenda may be too small for the domain's widest `concurrent!`: such a
    /// split is refused at run time (`capacity: agenda full (STACKS)`) and the method fails,
    /// as for any capacity. For engines small on purpose, as in the tests of that refusal.
    pub const fn new_narrow(xi: D::State) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::CAPACITIES_OK;
        Self::empty(xi)
    }

    /// The engine of `new` and `new_narrow`, checked by them.
    const fn empty(xi: D::State) -> Self {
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
            default_timeout: None,
        }
    }

    /// An engine acting from `xi` whose commands time out after `ticks` when their domain
    /// declares no timeout of their own ([`Domain::timeout`]): for platforms that may never
    /// answer. `const`, so an engine can be a `static`'s initial value.
    pub const fn with_default_timeout(xi: D::State, ticks: u32) -> Self {
        let mut rae = Self::new(xi);
        rae.default_timeout = Some(ticks);
        rae
    }

    /// Sets the engine-wide timeout of commands whose domain declares none (`None`: such a
    /// command may run for ever). It applies to the commands triggered from now on.
    pub fn set_default_timeout(&mut self, ticks: Option<u32>) {
        self.default_timeout = ticks;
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
        let cx = &mut Context {
            platform,
            trace,
            chooser,
            now: None,
        };
        // until the input stream of external tasks and events is empty do
        while let Some(input) = cx.platform.poll() {
            self.read(input, cx);
        }
        let now = cx.platform.now();
        cx.now = now;
        // for each stack ∈ Agenda do Progress(stack). Splits insert sub-stacks right after
        // their parent; they progress in this step too.
        let mut i = 0;
        while let Some(stack) = self.agenda.get(i) {
            if !stack.dead && !stack.suspended {
                match (stack.deadline, now) {
                    (Some(at), Some(now)) if reached(now, at) => {
                        let root = stack.root.clone();
                        self.stop(&root, Outcome::DeadlineMissed, cx);
                    }
                    _ => self.progress(i, cx),
                }
            }
            i += 1;
        }
        // if stack = ∅ then Agenda ← Agenda \ {stack}
        self.agenda.retain(|s| !s.dead);
    }

    /// One input from the platform.
    fn read<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        input: Input<D>,
        cx: &mut Context<'_, P, T, C>,
    ) {
        match input {
            Input::Task(task) => self.address(task, cx),
            Input::Status(id, status) => match self.in_flight.iter_mut().find(|c| c.id == id) {
                Some(flight) => flight.status = status,
                None => {
                    self.counters.unknown_statuses += 1;
                    cx.trace.record(&Event::UnknownStatus { id });
                }
            },
            Input::Cancel(task) => self.stop(&task, Outcome::Cancelled, cx),
            Input::Suspend(task) => self.suspend(&task, true, cx),
            Input::Resume(task) => self.suspend(&task, false, cx),
            Input::Deadline(task, at) => self.set_deadline(&task, at),
            Input::Fact(fact) => {
                let result = D::apply(&mut self.state, &fact);
                if result.is_err() {
                    self.counters.rejected_facts += 1;
                }
                cx.trace.record(&Event::Fact {
                    fact: &fact,
                    result,
                });
            }
        }
    }

    /// `read τ in the input stream`: choose an instance and put a new stack on the agenda.
    fn address<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        task: D::Task,
        cx: &mut Context<'_, P, T, C>,
    ) {
        cx.trace.record(&Event::Read { task: &task });
        if D::holds(&task, &self.state) {
            return Self::output(None, &task, Outcome::Accomplished, cx);
        }
        // Candidates ← Instances(M, τ, ξ); if Candidates = ∅ then output("failed to address" τ)
        let others = claims::Others::of(&self.agenda, None);
        let frames = choose::Stacked::<D, TRIED>(&[]);
        let parents = Parents::holding(&frames, &others);
        let chosen = claims::choose_free(cx.chooser, &task, &self.state, &[], parents);
        let Some(method) = chosen else {
            return Self::output(None, &task, Outcome::FailedToAddress, cx);
        };
        if self.agenda.is_full() {
            self.out_of(None, Capacity::Stacks, cx);
            return Self::output(None, &task, Outcome::FailedToAddress, cx);
        }
        let id = self.fresh_stack_id();
        cx.trace.record(&Event::Push {
            stack: id,
            depth: 0,
            task: &task,
            method: &method,
            retry: false,
        });
        claims::claimed(id, &method, cx.trace);
        // Agenda ← Agenda ∪ {⟨(τ, m, nil, ∅)⟩}. DEPTH >= 1 and the agenda has room, both
        // checked above.
        let mut entries = Vec::new();
        let entry = Entry::fresh(method, Vec::new());
        let watch = entry.goal || entry.stop;
        let pushed = entries.push(entry).is_ok();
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
            watch,
            branch: None,
            branch_waiting: None,
            entries,
            failure: None,
        };
        let pushed = pushed && insert(&mut self.agenda, at, stack).is_ok();
        debug_assert!(pushed);
    }

    /// `output(...)`: the outcome of an external task or event, traced and reported.
    fn output<P: Platform<D>, T: Trace<D>, C>(
        stack: Option<StackId>,
        task: &D::Task,
        outcome: Outcome,
        cx: &mut Context<'_, P, T, C>,
    ) {
        Self::output_why(stack, task, outcome, None, cx);
    }

    /// `output(...)`, reported with why the task's latest command failed, if one did.
    fn output_why<P: Platform<D>, T: Trace<D>, C>(
        stack: Option<StackId>,
        task: &D::Task,
        outcome: Outcome,
        why: Option<Reason>,
        cx: &mut Context<'_, P, T, C>,
    ) {
        cx.trace.record(&Event::Outcome {
            stack,
            task,
            outcome,
        });
        cx.platform.report_why(task, outcome, why);
    }

    /// Notes `reason` as why a command of stack `i` failed, for the report of its failure (a
    /// branch's passes to its parent when the branch fails).
    fn note_failure(&mut self, i: usize, reason: Reason) {
        if let Some(stack) = self.agenda.get_mut(i) {
            stack.failure = Some(reason);
        }
    }

    /// A capacity ran out: counted and traced; the caller fails what needed it.
    fn out_of<P, T: Trace<D>, C>(
        &mut self,
        stack: Option<StackId>,
        capacity: Capacity,
        cx: &mut Context<'_, P, T, C>,
    ) {
        self.counters.capacity += 1;
        cx.trace.record(&Event::Capacity { stack, capacity });
    }

    /// The id of the stack at position `i` of the agenda.
    fn id_at(&self, i: usize) -> Option<StackId> {
        self.agenda.get(i).map(|s| s.id)
    }

    /// The position of the live stack numbered `id`.
    fn position_of(&self, id: StackId) -> Option<usize> {
        self.agenda.iter().position(|s| s.is(id))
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

    /// A command id not in flight (ids wrap after 65536 commands).
    fn fresh_command_id(next: &mut u16, in_flight: &[Flight]) -> CommandId {
        loop {
            let id = CommandId(*next);
            *next = next.wrapping_add(1);
            if !in_flight.iter().any(|c| c.id == id) {
                return id;
            }
        }
    }
}

/// Inserts `value` at position `at` of `vec` (the end if `at` is past it), handing it back if
/// `vec` is full. Unlike `Vec::insert`, it cannot panic.
fn insert<T, const N: usize>(vec: &mut Vec<T, N, u8>, at: usize, value: T) -> Result<(), T> {
    vec.push(value)?;
    if let Some(tail) = vec.get_mut(at..) {
        // The pushed value bubbles from the end to `at` by swaps of neighbours: unlike
        // `rotate_right`, whose bound assertion the optimiser keeps in some builds, this has no
        // panic path whatever it proves about where the engine lives.
        let mut from_end = tail.iter_mut().rev();
        if let Some(mut moving) = from_end.next() {
            for slot in from_end {
                core::mem::swap(slot, moving);
                moving = slot;
            }
        }
    }
    Ok(())
}
