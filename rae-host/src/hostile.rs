//! The hostile-platform campaign: the engine driven by a platform that sends it anything.
//!
//! The wire has its own campaign ([`crate::faults`]); this one leaves the wire out and drives
//! [`Rae`] in process through a [`Platform`] led by a seeded generator. Each run has two
//! phases:
//!
//! - **hostile**: every step the platform hands the engine a random number of inputs (up to
//!   [`Config::inputs`]): new external tasks (any ground task of the domain), statuses for the
//!   commands it was triggered (done, failed for a random reason, running), statuses for ids it
//!   never got, a final status sent again, facts (in range, and out of range where the fact's
//!   type lets a value be out of range), and cancels, suspends, resumes and deadlines for tasks
//!   it sent or never sent. Its `trigger` sometimes refuses, and its clock jumps forward by
//!   random amounts, across the wrap of `u32` in some runs (less than 2^30 ticks in all: the
//!   engine compares ticks less than 2^31 apart, as [`Platform::now`] says).
//! - **quiet**: the platform resumes what it suspended and becomes a well-behaved one: each
//!   command triggered is carried out on the next poll by the domain's simulated world, set to
//!   what the engine believes at the start of the phase (its facts, then done or the world's
//!   failure); it sends nothing else, and its clock moves on a few ticks a step. The world,
//!   not a bare "done", answers: the domains' loops (`while reachable(r, h) == false`, `while
//!   top(p) != c`) end only on the facts a command reports, so a platform that reports none
//!   keeps them acting for ever, which is the domain's right and not a hang.
//!
//! Any domain plays it ([`Case`], [`tally`]); the project's table plays fetch, the slides'
//! docks, the door, the slippery docks and fetch with unreliable sensing (the lab's
//! `campaigns::DOMAINS`). Each on two engines ([`Shape`]): a small one and a tight one whose
//! capacities run out all the time. Each run is checked for these violations,
//! counted per domain and engine (the runs that had each):
//!
//! - **panic**: the engine panicked (caught per run);
//! - **doubled**: a command id was triggered while a command with that id still ran, as the
//!   platform sees it (triggered, and neither answered with a final status nor cancelled);
//! - **capacity**: after a step, more than `STACKS` stacks on the agenda, more than
//!   `COMMANDS` commands in flight, or more than `COMMANDS` running as the platform sees them;
//! - **twice**: an external task got a second outcome, an outcome named a task that was
//!   never read, or the platform was told of more or fewer outcomes than the trace;
//! - **after**: a command was triggered for a stack (or one of its branches) after the
//!   stack's outcome, or anything else was done for it (a push, a retry, a status looked at,
//!   a command cancelled...);
//! - **crossed**: a stack looked at the status of a command triggered for another stack (as
//!   an entry still waiting for an id the engine has since given to another command would),
//!   or of a command the engine had no record of (the engine's "untracked", which the
//!   platform never sent for it);
//! - **hang**: the agenda was not empty at the end of the quiet phase ([`Config::quiet`]
//!   steps) and the engine had not acted (pushed, popped, retried, triggered, output) in its
//!   last [`STUCK`] steps, with a default command timeout ([`Config::timeout`]) so that a
//!   command the platform lied about still ends. An engine still acting then is counted as
//!   *busy*, not as a violation: the facts of the hostile phase can leave ξ such that a
//!   domain's method loops for ever (docks' `while top(p) != c` with a container said to sit
//!   on itself), or a refinement that cannot succeed is explored to the end. One whose every
//!   open stack waits at a `wait_until` whose test does not hold in ξ (or for the branches of
//!   its `concurrent!`, themselves so waiting), as [`Rae::waiting`] tells by resuming a copy
//!   of the top frame, is counted as *waiting*, not as a violation: a wait that only a fact
//!   of the platform can end (a door to open) is the domain's right;
//! - **lost**: the agenda emptied and a task read never got an outcome;
//! - **leaked**: the agenda emptied and commands were still in flight (their slots would
//!   never be given back).
//!
//! What a hostile platform may legitimately get is not counted: tasks failed to address or to
//! accomplish, stacks that do not progress while suspended, a deep failure unwound over several
//! steps ([`rae_core::RETRY_POPS`]), statuses and facts dropped, capacities that run out.

use rae_core::acting::sim::World;
use rae_core::plan::Rng;
use rae_core::wire::{Reader, WireDomain};
use rae_core::{
    CommandId, Domain, ErrorKind, Event, Input, Outcome, Platform, Rae, Reason, StackId, Status,
    Trace, Waiting,
};
use std::cell::Cell;
use std::collections::{BTreeMap, HashMap, HashSet, VecDeque};
use std::fmt;

/// Stacks on the campaign's engine's agenda: few, so that the agenda fills up.
pub const STACKS: usize = 4;
/// Entries on one of its stacks: above every campaign domain's `MIN_DEPTH`, low enough that
/// a recursion which cannot succeed (docks' `navigate` back and forth) is cut off soon.
pub const DEPTH: usize = 8;
/// Instances remembered in one entry's `tried`.
pub const TRIED: usize = 4;
/// Commands in flight at once: few, so that the table fills up.
pub const COMMANDS: usize = 3;

/// The engine the campaign drives.
pub type Engine<D> = Rae<D, STACKS, DEPTH, TRIED, COMMANDS>;

/// The tight engine the campaign drives too: two stacks (a `concurrent!` of two branches
/// never fits), one tried instance, one command in flight.
pub type Tight<D> = Rae<D, 2, DEPTH, 1, 1>;

/// Which engine a run drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Shape {
    /// [`Engine`]: `STACKS` 4, `DEPTH` 8, `TRIED` 4, `COMMANDS` 3.
    Small,
    /// [`Tight`]: 2, 8, 1, 1.
    Tight,
}

impl Shape {
    /// Both, in the order the table prints them.
    pub const ALL: [Shape; 2] = [Shape::Small, Shape::Tight];

    /// Its name on the command line and in the table.
    pub fn name(self) -> &'static str {
        match self {
            Shape::Small => "small",
            Shape::Tight => "tight",
        }
    }
}

/// How a run is played.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Config {
    /// The most steps of the hostile phase (each run draws its own number, at least 1).
    pub hostile: u32,
    /// The most inputs the platform sends in one step of the hostile phase.
    pub inputs: u32,
    /// The most steps of the quiet phase: an agenda not empty by then is a hang if the engine
    /// did nothing in the last [`STUCK`] of them, else it is busy.
    pub quiet: u32,
    /// The engine's default command timeout, in ticks.
    pub timeout: u32,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            hostile: 60,
            inputs: 6,
            // A task of the campaign's domains takes a few dozen steps under a well-behaved
            // platform; a failure explored to the end (docks' `navigate` to a dock it cannot
            // reach, DEPTH 8) a few thousand.
            quiet: 5000,
            timeout: 32,
        }
    }
}

/// Steps without the engine acting (no push, pop, retry, trigger or outcome) after which a
/// non-empty agenda is stuck: every command in the quiet phase ends within [`Config::timeout`]
/// ticks, at least one a step.
pub const STUCK: u32 = 100;

/// The most ticks the quiet phase's clock moves in one step: with [`Config::timeout`] 32, a
/// command the platform lied about times out within 32 steps.
const QUIET_TICKS: u32 = 4;

/// The ground tasks and facts of a domain a platform draws from: the values the domain's own
/// codec decodes, which checks each field's range, so the tasks are ground tasks of the
/// domain; the facts are split into those the state accepts and those out of range (a fact's
/// value is not checked on the wire where its variable's type is wide).
pub struct Pool<D: Domain> {
    /// Ground tasks, events and goals, a list per variant.
    pub tasks: Vec<Vec<D::Task>>,
    /// Facts whose value is in its variable's range, a list per state variable.
    pub facts: Vec<Vec<D::Fact>>,
    /// Facts the state refuses (a value out of range), a list per state variable.
    pub wild: Vec<Vec<D::Fact>>,
}

/// The byte values a pool's values are built from: small numbers (tags, object numbers,
/// small integers) and the edges of a byte's range, so a field's range edges come up.
pub const BYTES: [u8; 44] = {
    let mut b = [0u8; 44];
    let mut k = 0;
    while k < 40 {
        b[k] = k as u8;
        k += 1;
    }
    b[40] = 0x7F;
    b[41] = 0x80;
    b[42] = 0xFE;
    b[43] = 0xFF;
    b
};

/// The longest encoding a pool's values are decoded from (a tag and a few fields).
const WIDTH: usize = 12;

/// Every value the codec `decode` reads from byte strings over [`BYTES`], grouped by variant
/// (its tag), up to `cap` of each: a first value found by counting up the field the decoder
/// refused (it stops right after a field out of range, so the bytes it read say which one),
/// then every value one byte away from one found, breadth first. A variant's values are a
/// product of its fields' ranges, so one byte at a time reaches them all.
pub(crate) fn enumerate<T>(cap: usize, decode: fn(&mut Reader<'_>) -> Option<T>) -> Vec<Vec<T>> {
    let read = |bytes: &[u8; WIDTH]| {
        let mut r = Reader::new(bytes);
        let got = decode(&mut r);
        (got, WIDTH - r.remaining())
    };
    let mut groups = Vec::new();
    for tag in 0..=u8::MAX {
        let mut bytes = [0u8; WIDTH];
        bytes[0] = tag;
        let mut first = None;
        for _ in 0..1 << 16 {
            match read(&bytes) {
                (Some(_), _) => {
                    first = Some(bytes);
                    break;
                }
                // The tag itself is refused: no such variant.
                (None, used) if used <= 1 => break,
                (None, used) => {
                    // Count up the refused field, its last byte first (a little-endian
                    // field's low byte then carries), then the bytes before it.
                    let mut at = used - 1;
                    while at > 0 {
                        bytes[at] = bytes[at].wrapping_add(1);
                        if bytes[at] != 0 {
                            break;
                        }
                        at -= 1;
                    }
                    if at == 0 {
                        break;
                    }
                }
            }
        }
        let Some(first) = first else {
            continue;
        };
        let mut seen = HashSet::new();
        let mut queue = VecDeque::from([first]);
        let mut group = Vec::new();
        while let Some(bytes) = queue.pop_front() {
            let (Some(value), used) = read(&bytes) else {
                continue;
            };
            if !seen.insert(bytes[..used].to_vec()) {
                continue;
            }
            group.push(value);
            if group.len() >= cap {
                break;
            }
            for at in 1..used {
                for b in BYTES {
                    let mut next = bytes;
                    next[at] = b;
                    queue.push_back(next);
                }
            }
        }
        groups.push(group);
    }
    groups
}

impl<D: WireDomain> Pool<D> {
    /// The domain's pool: its tasks and facts over [`BYTES`], in a fixed order.
    pub fn new() -> Self {
        use rae_core::wire::Codec;
        let tasks = enumerate(1024, <D::Task as Codec>::decode);
        let (mut facts, mut wild) = (Vec::new(), Vec::new());
        for group in enumerate(1024, <D::Fact as Codec>::decode) {
            let (ok, out): (Vec<_>, Vec<_>) = group.into_iter().partition(|f| {
                let mut scratch = D::State::default();
                D::apply(&mut scratch, f).is_ok()
            });
            facts.extend((!ok.is_empty()).then_some(ok));
            wild.extend((!out.is_empty()).then_some(out));
        }
        Pool { tasks, facts, wild }
    }
}

impl<D: Domain> Pool<D> {
    /// A task drawn with `rng`: a variant, then one of its values, so that a variant with many
    /// values (an event with an integer) does not crowd out the others.
    fn task(&self, rng: &mut Rng) -> Option<&D::Task> {
        pick2(rng, &self.tasks)
    }
}

impl<D: WireDomain> Default for Pool<D> {
    fn default() -> Self {
        Self::new()
    }
}

fn pick<'a, T>(rng: &mut Rng, from: &'a [T]) -> Option<&'a T> {
    if from.is_empty() {
        return None;
    }
    from.get(rng.below(from.len() as u32) as usize)
}

/// One of one of the lists of `from`: a list first, then a value in it.
fn pick2<'a, T>(rng: &mut Rng, from: &'a [Vec<T>]) -> Option<&'a T> {
    let list = pick(rng, from)?;
    pick(rng, list)
}

/// Any reason a command can fail with.
fn reason(rng: &mut Rng) -> Reason {
    match rng.below(8) {
        0 => Reason::Platform(rng.below(256) as u8),
        1 => Reason::Precondition,
        2 => Reason::NoModel,
        3 => Reason::Timeout,
        4 => Reason::LinkLost,
        5 => Reason::Cancelled,
        6 => Reason::Untracked,
        _ => Reason::Refused,
    }
}

/// The platform of a run: hostile first, then quiet with world `W`.
pub struct Hostile<'a, D: Domain, W> {
    rng: Rng,
    pool: &'a Pool<D>,
    inputs: u32,
    now: u32,
    /// Inputs left to send in this step of the hostile phase.
    budget: u32,
    /// Whether the clock's one long jump is still to come.
    leap: bool,
    /// How far the clock has moved in the hostile phase.
    moved: u32,
    /// The quiet phase's world, once it has begun.
    world: Option<W>,
    /// The commands running as the platform sees them: triggered, neither answered with a
    /// final status nor cancelled. Ordered, so a run replays the same from its seed.
    running: BTreeMap<CommandId, D::Command>,
    /// Every id it was triggered, for statuses sent late.
    triggered: Vec<CommandId>,
    /// The tasks it sent.
    sent: Vec<D::Task>,
    /// The tasks it suspended.
    suspended: Vec<D::Task>,
    /// The latest final status it sent, to send again.
    last_final: Option<(CommandId, Status)>,
    outbox: VecDeque<Input<D>>,
    /// Triggers of an id still running: doubled actions.
    pub doubled: u32,
    /// The ids it said were untracked ([`Reason::Untracked`]).
    pub untracked: HashSet<CommandId>,
    /// Inputs sent.
    pub sent_inputs: u32,
    /// Outcomes the engine reported.
    pub reported: u32,
}

impl<'a, D: Domain, W: World<D>> Hostile<'a, D, W> {
    /// A hostile platform drawing from `pool` with `seed`, sending up to `inputs` a step, its
    /// clock at `now`.
    pub fn new(pool: &'a Pool<D>, seed: u64, inputs: u32, now: u32) -> Self {
        Hostile {
            rng: Rng::new(seed),
            pool,
            inputs,
            now,
            budget: 0,
            leap: true,
            moved: 0,
            world: None,
            running: BTreeMap::new(),
            triggered: Vec::new(),
            sent: Vec::new(),
            suspended: Vec::new(),
            last_final: None,
            outbox: VecDeque::new(),
            doubled: 0,
            untracked: HashSet::new(),
            sent_inputs: 0,
            reported: 0,
        }
    }

    /// How many commands run as the platform sees them.
    pub fn running(&self) -> usize {
        self.running.len()
    }

    /// Before a step: the hostile phase draws how many inputs to send and moves its clock on;
    /// the quiet phase carries out the commands triggered so far.
    pub fn next_step(&mut self) {
        let Some(world) = self.world.as_mut() else {
            self.budget = self.rng.below(self.inputs + 1);
            // The engine compares ticks less than 2^31 apart (a command may not run, nor a
            // deadline lie ahead, for longer): the hostile phase's clock moves less than
            // 2^30 in all (the quiet phase's a few ticks a step), by jumps of up to 2^24
            // ticks and one long one.
            let jump = match self.rng.below(10) {
                0..=2 => 0,
                3..=6 => 1 + self.rng.below(4),
                7 => self.rng.below(1000),
                8 => self.rng.below(1 << 24),
                _ if self.leap => {
                    self.leap = false;
                    self.rng.below(1 << 29)
                }
                _ => 0,
            }
            .min(((1 << 30) - 1) - self.moved);
            self.moved += jump;
            self.now = self.now.wrapping_add(jump);
            return;
        };
        self.now = self.now.wrapping_add(1 + self.rng.below(QUIET_TICKS));
        for (id, command) in std::mem::take(&mut self.running) {
            let outbox = &mut self.outbox;
            let status = match world.finish(&command, &mut |f| outbox.push_back(Input::Fact(f))) {
                Ok(()) => Status::Done,
                Err(reason) => Status::Failed(reason),
            };
            self.outbox.push_back(Input::Status(id, status));
        }
    }

    /// The quiet phase begins with `world`: what it suspended is resumed.
    pub fn quiet(&mut self, world: W) {
        self.world = Some(world);
        self.budget = 0;
        for task in std::mem::take(&mut self.suspended) {
            self.outbox.push_back(Input::Resume(task));
        }
    }

    /// A task it sent, or now and then any task of the domain.
    fn some_task(&mut self) -> Option<D::Task> {
        if self.rng.below(4) > 0 {
            if let Some(t) = pick(&mut self.rng, &self.sent) {
                return Some(t.clone());
            }
        }
        self.pool.task(&mut self.rng).cloned()
    }

    /// A status for a command: running, done or failed.
    fn status(&mut self) -> Status {
        match self.rng.below(8) {
            0..=2 => Status::Done,
            3..=5 => Status::Failed(reason(&mut self.rng)),
            _ => Status::Running,
        }
    }

    /// Sends `status` for `id`: a final one ends the command as the platform sees it.
    fn answer(&mut self, id: CommandId, status: Status) -> Input<D> {
        if status == Status::Failed(Reason::Untracked) {
            self.untracked.insert(id);
        }
        if status != Status::Running {
            self.running.remove(&id);
            self.last_final = Some((id, status));
        }
        Input::Status(id, status)
    }

    /// One hostile input, if the draw makes one.
    fn hostile(&mut self) -> Option<Input<D>> {
        let rng = &mut self.rng;
        Some(match rng.below(16) {
            0..=2 => {
                let task = self.pool.task(rng)?.clone();
                self.sent.push(task.clone());
                Input::Task(task)
            }
            // A status for a command it was triggered: running now, or one it already answered.
            3..=7 => {
                let id = if !self.running.is_empty() && rng.below(4) > 0 {
                    let k = rng.below(self.running.len() as u32) as usize;
                    *self.running.keys().nth(k)?
                } else {
                    *pick(rng, &self.triggered)?
                };
                let status = self.status();
                self.answer(id, status)
            }
            8 => {
                let id = CommandId(rng.below(1 << 16) as u16);
                let status = self.status();
                self.answer(id, status)
            }
            // The latest final status again: if its id has since been triggered again, this
            // ends that command too, as the platform sees it.
            9 => {
                let (id, status) = self.last_final?;
                self.answer(id, status)
            }
            10 | 11 => Input::Fact(pick2(rng, &self.pool.facts)?.clone()),
            12 => Input::Fact(pick2(rng, &self.pool.wild)?.clone()),
            _ => {
                let task = self.some_task()?;
                match self.rng.below(4) {
                    0 => Input::Cancel(task),
                    1 => {
                        self.suspended.push(task.clone());
                        Input::Suspend(task)
                    }
                    2 => Input::Resume(task),
                    _ => {
                        let at = match self.rng.below(4) {
                            0 => self.now.wrapping_sub(self.rng.below(64)),
                            1 | 2 => self.now.wrapping_add(self.rng.below(200)),
                            _ => self.rng.next_u64() as u32,
                        };
                        Input::Deadline(task, at)
                    }
                }
            }
        })
    }
}

impl<D: Domain, W: World<D>> Platform<D> for Hostile<'_, D, W> {
    type Error = ErrorKind;

    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), ErrorKind> {
        if self.running.contains_key(&id) {
            self.doubled += 1;
        }
        if self.world.is_none() && self.rng.below(8) == 0 {
            return Err(
                [ErrorKind::Busy, ErrorKind::Link, ErrorKind::Other][self.rng.below(3) as usize]
            );
        }
        self.running.insert(id, command.clone());
        self.triggered.push(id);
        Ok(())
    }

    fn poll(&mut self) -> Option<Input<D>> {
        if let Some(input) = self.outbox.pop_front() {
            self.sent_inputs += 1;
            return Some(input);
        }
        while self.world.is_none() && self.budget > 0 {
            self.budget -= 1;
            if let Some(input) = self.hostile() {
                self.sent_inputs += 1;
                return Some(input);
            }
        }
        None
    }

    fn now(&self) -> Option<u32> {
        Some(self.now)
    }

    fn cancel(&mut self, id: CommandId) {
        self.running.remove(&id);
    }

    fn report(&mut self, task: &D::Task, outcome: Outcome) {
        let _ = (task, outcome);
        self.reported += 1;
    }
}

/// The violations of one run, or of many: how many runs had each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Violations {
    /// The engine panicked.
    pub panic: u32,
    /// A command id triggered while one with that id still ran.
    pub doubled: u32,
    /// A capacity exceeded after a step.
    pub capacity: u32,
    /// A second outcome for a task, or an outcome for a task never read.
    pub twice: u32,
    /// Something done for a stack after its outcome.
    pub after: u32,
    /// A stack read the status of a command triggered for another.
    pub crossed: u32,
    /// The agenda not empty at the end of the quiet phase.
    pub hang: u32,
    /// A task read that never got an outcome, the agenda empty.
    pub lost: u32,
    /// Commands left in flight, the agenda empty.
    pub leaked: u32,
}

impl Violations {
    /// Each violation's name and count.
    pub fn named(&self) -> [(&'static str, u32); 9] {
        [
            ("panic", self.panic),
            ("doubled", self.doubled),
            ("capacity", self.capacity),
            ("twice", self.twice),
            ("after", self.after),
            ("crossed", self.crossed),
            ("hang", self.hang),
            ("lost", self.lost),
            ("leaked", self.leaked),
        ]
    }

    /// All of them.
    pub fn total(&self) -> u32 {
        self.named().iter().map(|(_, n)| n).sum()
    }

    /// Adds another count's.
    pub fn merge(&mut self, other: &Violations) {
        self.panic += other.panic;
        self.doubled += other.doubled;
        self.capacity += other.capacity;
        self.twice += other.twice;
        self.after += other.after;
        self.crossed += other.crossed;
        self.hang += other.hang;
        self.lost += other.lost;
        self.leaked += other.leaked;
    }

    /// Counts the runs: 1 for each violation `run` had.
    pub fn add_run(&mut self, run: &Violations) {
        let one = |n: u32| u32::from(n > 0);
        self.panic += one(run.panic);
        self.doubled += one(run.doubled);
        self.capacity += one(run.capacity);
        self.twice += one(run.twice);
        self.after += one(run.after);
        self.crossed += one(run.crossed);
        self.hang += one(run.hang);
        self.lost += one(run.lost);
        self.leaked += one(run.leaked);
    }
}

impl fmt::Display for Violations {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let named: Vec<String> = self
            .named()
            .iter()
            .filter(|(_, n)| *n > 0)
            .map(|(name, n)| format!("{name} {n}"))
            .collect();
        if named.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&named.join(", "))
        }
    }
}

/// What a run's events are checked for: each external task read gets at most one outcome,
/// nothing is done for a stack after its outcome, and a stack reads the statuses of its own
/// commands alone.
#[derive(Debug, Default)]
pub struct Watch {
    /// A task was read and neither put on the agenda nor given an outcome yet.
    reading: bool,
    /// The external tasks' stacks, with the outcomes each got.
    roots: HashMap<StackId, u32>,
    /// The stack each sub-stack branched from.
    parent: HashMap<StackId, StackId>,
    /// The stack each command id was last triggered for.
    owner: HashMap<CommandId, StackId>,
    /// Tasks read.
    pub reads: u32,
    /// Outcomes output.
    pub outcomes: u32,
    /// Outcomes of tasks put on the agenda: "accomplished" among them.
    pub accomplished: u32,
    /// Commands triggered.
    pub triggers: u32,
    /// Events where the engine acted: pushes, pops, retries, triggers, outcomes and the like.
    pub acts: u32,
    /// A second outcome, or one for no task read.
    pub twice: u32,
    /// Events where the engine acted on a stack (pushed, triggered, retried, looked at a
    /// status, cancelled...) after the stack's outcome.
    pub after: u32,
    /// Statuses a stack looked at of a command triggered for another stack.
    pub crossed: u32,
    /// The ids whose status a stack saw as "untracked": the engine's word for a command it
    /// holds no record of, unless the platform said so itself.
    pub untracked: Vec<CommandId>,
    /// Tasks read without an outcome when the reading ended (a defect only once the agenda is
    /// empty).
    pub lost: u32,
}

impl Watch {
    /// The external task's stack that `stack` is, or branched from.
    fn root(&self, mut stack: StackId) -> StackId {
        // A sub-stack's parent was on the agenda when it split, so the chain ends; the bound
        // only guards against a cycle of reused ids.
        for _ in 0..=STACKS.max(64) {
            match self.parent.get(&stack) {
                Some(&p) => stack = p,
                None => break,
            }
        }
        stack
    }

    /// The tasks read that have no outcome: with an empty agenda, each is lost.
    pub fn unanswered(&self) -> u32 {
        u32::from(self.reading) + self.roots.values().filter(|n| **n == 0).count() as u32
    }

    /// One event of the engine.
    pub fn see<D: Domain>(&mut self, event: &Event<'_, D>) {
        // The engine does nothing more for a stack once it has output the stack's outcome:
        // no push, trigger, retry, status, cancel... (a new external task's first push names
        // a fresh stack).
        let new_root = self.reading && matches!(event, Event::Push { depth: 0, .. });
        if let Some(stack) = acting(event).filter(|_| !new_root) {
            let root = self.root(stack);
            if self.roots.get(&root).is_some_and(|n| *n > 0) {
                self.after += 1;
            }
        }
        match *event {
            Event::Read { .. } => {
                // A read always ends in the same call: an outcome or a stack.
                if self.reading {
                    self.lost += 1;
                }
                self.reading = true;
                self.reads += 1;
            }
            Event::Push {
                stack,
                depth: 0,
                retry: false,
                ..
            } if self.reading => {
                self.reading = false;
                // A reused id starts a new stack.
                self.roots.insert(stack, 0);
                self.parent.remove(&stack);
            }
            Event::Split {
                stack,
                first,
                count,
                ..
            } => self.split(stack, first, count),
            Event::Outcome { stack, outcome, .. } => self.outcome(stack, outcome),
            Event::Trigger { stack, id, .. } => {
                self.triggers += 1;
                self.owner.insert(id, stack);
            }
            // A stack waits for the commands it triggered: a status it looks at is of one of
            // them (an entry left waiting for an id since given to another stack would not).
            Event::Status { stack, id, status } => {
                if self.owner.get(&id).is_some_and(|s| *s != stack) {
                    self.crossed += 1;
                }
                if status == Status::Failed(Reason::Untracked) {
                    self.untracked.push(id);
                }
                return;
            }
            Event::Push { .. }
            | Event::Pop { .. }
            | Event::Retry { .. }
            | Event::TriggerFailed { .. }
            | Event::GoalReached { .. }
            | Event::Joined { .. }
            | Event::Fail { .. }
            | Event::NoCandidate { .. } => {}
            _ => return,
        }
        self.acts += 1;
    }

    /// `count` sub-stacks of `stack` made, from `first` on.
    fn split(&mut self, stack: StackId, first: StackId, count: u8) {
        // Sub-stack ids are the next fresh ones: consecutive while fewer than 65536 stacks
        // have been made, as in any run of the campaign.
        for k in 0..u16::from(count) {
            let sub = StackId(first.0.wrapping_add(k));
            self.parent.insert(sub, stack);
            self.roots.remove(&sub);
        }
    }

    /// An outcome output, of `stack` (a task read and answered at once when none).
    fn outcome(&mut self, stack: Option<StackId>, outcome: Outcome) {
        self.outcomes += 1;
        let Some(s) = stack else {
            match self.reading {
                true => self.reading = false,
                false => self.twice += 1,
            }
            return;
        };
        if outcome == Outcome::Accomplished {
            self.accomplished += 1;
        }
        match self.roots.get_mut(&s) {
            Some(n) => {
                *n += 1;
                if *n > 1 {
                    self.twice += 1;
                }
            }
            None => self.twice += 1,
        }
    }
}

/// The stack an event says the engine acted on, if it names one.
fn acting<D: Domain>(event: &Event<'_, D>) -> Option<StackId> {
    Some(match *event {
        Event::Push { stack, .. }
        | Event::Assign { stack, .. }
        | Event::Trigger { stack, .. }
        | Event::Status { stack, .. }
        | Event::TriggerFailed { stack, .. }
        | Event::Fail { stack, .. }
        | Event::NoCandidate { stack, .. }
        | Event::Retry { stack, .. }
        | Event::GoalReached { stack, .. }
        | Event::Cancel { stack, .. }
        | Event::Split { stack, .. }
        | Event::Joined { stack }
        | Event::Suspended { stack, .. }
        | Event::Pop { stack, .. } => stack,
        _ => return None,
    })
}

impl<D: Domain> Trace<D> for Watch {
    fn record(&mut self, event: &Event<'_, D>) {
        self.see(event);
    }
}

/// A domain as the campaign plays it.
pub struct Case<D: Domain, W> {
    /// Its name on the command line and in the table.
    pub name: &'static str,
    /// The engine's state at the start of a run.
    pub xi: D::State,
    /// The world of the quiet phase, in the state the engine believes.
    pub world: fn(&D::State) -> W,
    /// What the platform draws from.
    pub pool: Pool<D>,
}

/// How a run ended: what its engine still held, and for how many steps it had not acted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct End {
    /// Stacks on the agenda.
    pub agenda: usize,
    /// Commands in flight.
    pub in_flight: usize,
    /// Steps since the engine last acted ([`Watch::acts`]).
    pub still: u32,
    /// Every open stack waits at a `wait_until` whose test does not hold, or for its
    /// branches, and one at least at a `wait_until` ([`waits_on_purpose`]).
    pub waiting: bool,
}

/// Whether stacks that wait so (`waits`, from [`Rae::waiting`]) wait on purpose: each at a
/// `wait_until` whose test does not hold or for its branches, one at least at a `wait_until`
/// (a split whose branches are all gone is not waiting on anything).
pub fn waits_on_purpose(waits: &[(StackId, Waiting)]) -> bool {
    waits.iter().any(|(_, w)| *w == Waiting::Condition)
        && waits
            .iter()
            .all(|(_, w)| matches!(w, Waiting::Condition | Waiting::Branches))
}

impl End {
    /// Whether the engine was still acting: not a violation.
    pub fn busy(&self) -> bool {
        self.agenda > 0 && self.still < STUCK
    }

    /// Whether the engine had stopped acting with stacks open that wait on purpose: not a
    /// violation either.
    pub fn waits(&self) -> bool {
        self.agenda > 0 && !self.busy() && self.waiting
    }

    /// The violations of a run that ended so, whose events `watch` saw: a hang, or with the
    /// agenda empty, tasks without an outcome and commands left in flight; and what the
    /// events themselves broke.
    pub fn check(&self, watch: &Watch) -> Violations {
        let idle = self.agenda == 0;
        Violations {
            hang: u32::from(!idle && !self.busy() && !self.waiting),
            lost: watch.lost + if idle { watch.unanswered() } else { 0 },
            leaked: u32::from(idle && self.in_flight > 0),
            twice: watch.twice,
            after: watch.after,
            crossed: watch.crossed,
            ..Violations::default()
        }
    }
}

/// What one run did, and its violations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Run {
    /// Steps taken, both phases.
    pub steps: u32,
    /// Inputs the platform sent.
    pub inputs: u32,
    /// Tasks the engine read.
    pub reads: u32,
    /// Outcomes it output.
    pub outcomes: u32,
    /// Of these, tasks accomplished.
    pub accomplished: u32,
    /// Commands it triggered.
    pub triggers: u32,
    /// The agenda was not empty at the end and the engine still acted.
    pub busy: bool,
    /// The agenda was not empty at the end, the engine had stopped acting, and every open
    /// stack waited on purpose ([`End::waits`]).
    pub waiting: bool,
    /// What went wrong.
    pub violations: Violations,
}

/// One run of `case` with `seed`, on the engine of shape `shape`.
pub fn run<D: WireDomain, W: World<D>>(
    case: &Case<D, W>,
    config: &Config,
    shape: Shape,
    seed: u64,
) -> Run {
    match shape {
        Shape::Small => case.run_traced::<Engine<D>, ()>(config, seed, &mut ()).0,
        Shape::Tight => case.run_traced::<Tight<D>, ()>(config, seed, &mut ()).0,
    }
}

/// An engine of any capacities, as the campaign drives it: [`Rae`] of every shape, so that a
/// run names its engine's type once ([`Case::run_traced`]), not its four capacities.
pub trait Driven<D: Domain>: Sized {
    /// The most stacks on its agenda.
    const STACKS: usize;
    /// The most commands in flight.
    const COMMANDS: usize;
    /// The engine in state `xi`, a command that says nothing failing after `timeout` ticks.
    fn boot(xi: D::State, timeout: u32) -> Self;
    /// [`Rae::step`].
    fn step<P: Platform<D>, T: Trace<D>>(&mut self, platform: &mut P, trace: &mut T);
    /// [`Rae::state`].
    fn state(&self) -> &D::State;
    /// [`Rae::is_idle`].
    fn is_idle(&self) -> bool;
    /// [`Rae::agenda_len`].
    fn agenda_len(&self) -> usize;
    /// [`Rae::commands_in_flight`].
    fn commands_in_flight(&self) -> usize;
    /// Each stack on the agenda with what it waits for ([`Rae::waiting`]).
    fn waits(&self) -> Vec<(StackId, Waiting)>;
    /// A line per open stack ([`crate::run::open_stacks`]).
    fn open_stacks(&self) -> Vec<String>;
}

impl<D: Domain, const S: usize, const DP: usize, const TR: usize, const C: usize> Driven<D>
    for Rae<D, S, DP, TR, C>
{
    const STACKS: usize = S;
    const COMMANDS: usize = C;
    fn boot(xi: D::State, timeout: u32) -> Self {
        // The tight shape is too small on purpose, for the domain's `concurrent!` too.
        let mut rae = Rae::new_narrow(xi);
        rae.set_default_timeout(Some(timeout));
        rae
    }
    fn step<P: Platform<D>, T: Trace<D>>(&mut self, platform: &mut P, trace: &mut T) {
        Rae::step(self, platform, trace);
    }
    fn state(&self) -> &D::State {
        Rae::state(self)
    }
    fn is_idle(&self) -> bool {
        Rae::is_idle(self)
    }
    fn agenda_len(&self) -> usize {
        Rae::agenda_len(self)
    }
    fn commands_in_flight(&self) -> usize {
        Rae::commands_in_flight(self)
    }
    fn waits(&self) -> Vec<(StackId, Waiting)> {
        self.stacks()
            .filter_map(|s| Some((s, self.waiting(s)?)))
            .collect()
    }
    fn open_stacks(&self) -> Vec<String> {
        crate::run::open_stacks(self)
    }
}

/// Run `seed` of `case` on the engine of shape `shape` told in words: its log, then how it
/// ended (steps, outcomes, busy, waiting, violations) and a line per stack still open, with
/// what it waits for; what `hostile --run K` prints.
pub fn replay<D: WireDomain, W: World<D>>(
    case: &Case<D, W>,
    config: &Config,
    shape: Shape,
    seed: u64,
) -> String {
    fn told<D: WireDomain, W: World<D>, E: Driven<D>>(
        case: &Case<D, W>,
        config: &Config,
        seed: u64,
    ) -> String {
        let mut recorder = crate::render::Recorder::new();
        let (run, rae) = case.run_traced::<E, _>(config, seed, &mut recorder);
        let mut out = recorder.log();
        out.push_str(&format!(
            "-- {} steps, {} inputs, {} tasks read, {} outcomes ({} accomplished), {} commands; \
             {}; violations: {}\n",
            run.steps,
            run.inputs,
            run.reads,
            run.outcomes,
            run.accomplished,
            run.triggers,
            match (run.busy, run.waiting, rae.agenda_len()) {
                (_, _, 0) => "the agenda emptied",
                (true, _, _) => "busy: the engine still acted at the end",
                (_, true, _) => "waiting: every open stack waits on purpose",
                _ => "stuck: the engine had stopped acting",
            },
            run.violations
        ));
        for line in rae.open_stacks() {
            out.push_str(&format!("   {line}\n"));
        }
        out
    }
    match shape {
        Shape::Small => told::<D, W, Engine<D>>(case, config, seed),
        Shape::Tight => told::<D, W, Tight<D>>(case, config, seed),
    }
}

impl<D: WireDomain, W: World<D>> Case<D, W> {
    /// [`run`] on an engine `E` of any capacities, its events told to `trace` too; the engine
    /// is handed back as the run left it, to look at a violation.
    pub fn run_traced<E: Driven<D>, T: Trace<D>>(
        &self,
        config: &Config,
        seed: u64,
        trace: &mut T,
    ) -> (Run, E) {
        let case = self;
        let mut rng = Rng::new(seed);
        // One run in four starts just before the clock wraps.
        let now = if rng.below(4) == 0 {
            u32::MAX - rng.below(2000)
        } else {
            rng.below(1 << 20)
        };
        let mut platform = Hostile::<D, W>::new(&case.pool, rng.next_u64(), config.inputs, now);
        let mut rae = E::boot(case.xi.clone(), config.timeout);
        let mut watch = Watch::default();
        let mut v = Violations::default();
        let (mut steps, mut still) = (0, 0);
        let mut step = |rae: &mut E, platform: &mut Hostile<'_, D, W>, v: &mut Violations| {
            platform.next_step();
            let before = watch.acts;
            trace.tick(platform.now);
            rae.step(platform, &mut (&mut watch, &mut *trace));
            steps += 1;
            still = if watch.acts == before { still + 1 } else { 0 };
            if rae.agenda_len() > E::STACKS
                || rae.commands_in_flight() > E::COMMANDS
                || platform.running() > E::COMMANDS
            {
                v.capacity += 1;
            }
        };
        for _ in 0..1 + rng.below(config.hostile.max(1)) {
            step(&mut rae, &mut platform, &mut v);
        }
        platform.quiet((case.world)(rae.state()));
        for _ in 0..config.quiet {
            if rae.is_idle() {
                break;
            }
            step(&mut rae, &mut platform, &mut v);
        }
        let end = End {
            agenda: rae.agenda_len(),
            in_flight: rae.commands_in_flight(),
            still,
            waiting: waits_on_purpose(&rae.waits()),
        };
        let busy = end.busy();
        let waiting = end.waits();
        v.merge(&end.check(&watch));
        v.doubled += platform.doubled;
        // A stack that saw a command untracked which the platform never said was waited for a
        // command the engine no longer had: it should have been told of its end.
        v.crossed += watch
            .untracked
            .iter()
            .filter(|id| !platform.untracked.contains(id))
            .count() as u32;
        // Each outcome is traced and reported to the platform: the two counts agree.
        v.twice += u32::from(platform.reported != watch.outcomes);
        let run = Run {
            steps,
            inputs: platform.sent_inputs,
            reads: watch.reads,
            outcomes: watch.outcomes,
            accomplished: watch.accomplished,
            triggers: watch.triggers,
            busy,
            waiting,
            violations: v,
        };
        (run, rae)
    }
}

thread_local! {
    /// Set while a run is under way on this thread: its panics are counted, not printed.
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// One run, a panic caught and counted.
pub fn guarded<D: WireDomain, W: World<D>>(
    case: &Case<D, W>,
    config: &Config,
    shape: Shape,
    seed: u64,
) -> Run {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info);
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let got = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run(case, config, shape, seed)
    }));
    QUIET.with(|q| q.set(false));
    got.unwrap_or(Run {
        violations: Violations {
            panic: 1,
            ..Violations::default()
        },
        ..Run::default()
    })
}

/// The counts of one domain's runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Runs.
    pub runs: u32,
    /// Steps, all runs.
    pub steps: u64,
    /// Inputs sent.
    pub inputs: u64,
    /// Tasks read.
    pub reads: u64,
    /// Outcomes.
    pub outcomes: u64,
    /// Tasks accomplished.
    pub accomplished: u64,
    /// Commands triggered.
    pub triggers: u64,
    /// Runs whose engine was still acting at the end of the quiet phase.
    pub busy: u32,
    /// Runs that ended with every open stack waiting on purpose ([`Run::waiting`]).
    pub waiting: u32,
    /// Runs with each violation.
    pub violations: Violations,
    /// The first run with a violation: its number and seed.
    pub first: Option<(u32, u64)>,
}

impl Tally {
    /// Counts run `k`, played with `seed`.
    pub fn add(&mut self, k: u32, seed: u64, run: &Run) {
        self.runs += 1;
        self.steps += u64::from(run.steps);
        self.inputs += u64::from(run.inputs);
        self.reads += u64::from(run.reads);
        self.outcomes += u64::from(run.outcomes);
        self.accomplished += u64::from(run.accomplished);
        self.triggers += u64::from(run.triggers);
        self.busy += u32::from(run.busy);
        self.waiting += u32::from(run.waiting);
        self.violations.add_run(&run.violations);
        if run.violations.total() > 0 && self.first.is_none() {
            self.first = Some((k, seed));
        }
    }
}

/// The seed of run `k` of domain `d`, drawn from the campaign's seed: a slice of the campaign
/// (one domain) replays the same runs as the whole.
pub fn run_seed(seed: u64, domain: &str, shape: Shape, k: u32) -> u64 {
    let name = domain.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    let mut r = Rng::new(seed ^ name);
    let mut r = Rng::new(r.next_u64() ^ shape as u64);
    let mut r = Rng::new(r.next_u64() ^ u64::from(k));
    r.next_u64()
}

/// Runs `0..runs` of `case`, with the campaign's `seed`.
pub fn tally<D: WireDomain, W: World<D>>(
    case: &Case<D, W>,
    config: &Config,
    shape: Shape,
    seed: u64,
    runs: u32,
) -> Tally {
    let mut t = Tally::default();
    for k in 0..runs {
        let s = run_seed(seed, case.name, shape, k);
        t.add(k, s, &guarded(case, config, shape, s));
    }
    t
}

/// The table's heading.
pub fn heading() -> String {
    let mut h = format!(
        "{:<8} {:<6} {:>6} {:>9} {:>9} {:>7} {:>7} {:>8} {:>5} |",
        "domain", "engine", "runs", "steps", "inputs", "read", "done", "trig", "busy"
    );
    for (name, _) in Violations::default().named() {
        h.push_str(&format!(" {name:>8}"));
    }
    h
}

/// One row of the table.
pub fn line(name: &str, shape: Shape, t: &Tally) -> String {
    let mut l = format!(
        "{:<8} {:<6} {:>6} {:>9} {:>9} {:>7} {:>7} {:>8} {:>5} |",
        name,
        shape.name(),
        t.runs,
        t.steps,
        t.inputs,
        t.reads,
        t.accomplished,
        t.triggers,
        t.busy
    );
    for (_, n) in t.violations.named() {
        l.push_str(&format!(" {n:>8}"));
    }
    l
}
