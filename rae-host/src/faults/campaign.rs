//! The campaign: many seeded runs per transport × fault × probability, each classified against
//! the in-process run of its scenario, counted in a table.

use super::channel::{Fault, Rng};
use super::harness::{self, CanWire, Case, Run, SerialWire, SlcanWire, Stuck, Verdict};
use std::cell::Cell;
use std::fmt;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What carries the messages in a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wire {
    /// COBS + CRC frames over a byte stream.
    Serial,
    /// Classic CAN frames on the in-process loopback bus.
    Can,
    /// Checked SLCAN lines over a byte stream.
    Slcan,
}

impl Wire {
    /// Every transport, in the order the campaign prints them.
    pub const ALL: [Wire; 3] = [Wire::Serial, Wire::Can, Wire::Slcan];

    /// Its name on the command line and in the table.
    pub fn name(self) -> &'static str {
        match self {
            Wire::Serial => "serial",
            Wire::Can => "can",
            Wire::Slcan => "slcan",
        }
    }
}

/// The probabilities the campaign tries.
pub const PROBABILITIES: [f64; 4] = [0.001, 0.01, 0.05, 0.2];

/// One scenario as the campaign plays it, its domain and world hidden: a [`Case`] of any
/// domain is one.
pub trait Play: Sync {
    /// Its name.
    fn name(&self) -> &'static str;
    /// The ticks of its in-process run.
    fn ticks(&self) -> u32;
    /// Plays it once over `wire`.
    fn play(&self, wire: Wire, fault: Fault, p: f64, seed: u64, budget: u32) -> Run;
    /// Every placement of faults `options` asks for, over its transport
    /// ([`super::explore`]).
    fn explore(&self, options: &super::explore::Options) -> super::explore::Searched;
}

impl<D, W> Play for Case<D, W>
where
    D: rae_core::wire::WireDomain,
    W: rae_core::acting::sim::World<D> + Clone,
    Case<D, W>: Sync,
{
    fn name(&self) -> &'static str {
        self.name
    }

    fn ticks(&self) -> u32 {
        self.ticks
    }

    fn play(&self, wire: Wire, fault: Fault, p: f64, seed: u64, budget: u32) -> Run {
        match wire {
            Wire::Serial => harness::run::<D, W, Secure<SerialWire>>(self, fault, p, seed, budget),
            Wire::Can => harness::run::<D, W, Secure<CanWire>>(self, fault, p, seed, budget),
            Wire::Slcan => harness::run::<D, W, Secure<SlcanWire>>(self, fault, p, seed, budget),
        }
    }

    fn explore(&self, options: &super::explore::Options) -> super::explore::Searched {
        use super::explore::search;
        match options.wire {
            Wire::Serial => search::<D, W, SerialWire>(self, options),
            Wire::Can => search::<D, W, CanWire>(self, options),
            Wire::Slcan => search::<D, W, SlcanWire>(self, options),
        }
    }
}

/// The scenarios played, of one domain or several, in the order they were added; run `k`
/// plays scenario `k` modulo their number.
#[derive(Default)]
pub struct Cases {
    cases: Vec<Box<dyn Play>>,
}

impl Cases {
    /// No scenarios yet.
    pub fn new() -> Self {
        Cases::default()
    }

    /// Adds `case`, of any domain.
    pub fn push(&mut self, case: impl Play + 'static) {
        self.cases.push(Box::new(case));
    }

    /// Adds a scenario of any domain, its in-process run taken as the reference.
    pub fn add<D, W>(&mut self, s: &crate::scenario::Scenario<D, W>)
    where
        D: rae_core::wire::WireDomain + 'static,
        W: rae_core::acting::sim::World<D> + Clone + 'static,
        Case<D, W>: Sync,
    {
        self.push(Case::new(
            s.name,
            s.initial_state(),
            s.world.clone(),
            s.script(),
        ));
    }

    /// How many scenarios there are.
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// Scenario `k` (modulo their number).
    pub fn get(&self, k: usize) -> &dyn Play {
        &*self.cases[k % self.len()]
    }

    /// The name of scenario `k` (modulo their number).
    pub fn name(&self, k: usize) -> &'static str {
        self.get(k).name()
    }

    /// The ticks of scenario `k`'s in-process run.
    pub fn ticks(&self, k: usize) -> u32 {
        self.get(k).ticks()
    }

    /// Plays scenario `k` (modulo their number) over `wire`.
    pub fn run(&self, k: usize, wire: Wire, fault: Fault, p: f64, seed: u64, budget: u32) -> Run {
        self.get(k).play(wire, fault, p, seed, budget)
    }
}

/// Each transport as the campaign runs it: authenticated with feature `secoc`.
#[cfg(feature = "secoc")]
type Secure<M> = harness::Secured<M>;
/// Each transport as the campaign runs it: authenticated with feature `secoc`.
#[cfg(not(feature = "secoc"))]
type Secure<M> = M;

/// The counts of one row, or of the whole campaign.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Runs.
    pub runs: u32,
    /// Runs with the in-process outcomes.
    pub same: u32,
    /// Runs with other outcomes and a link failure reported.
    pub reported: u32,
    /// Runs with other outcomes, nothing reported, and everything carried exactly once and in
    /// order, only later: the scenario's outcomes depend on timing ([`Verdict::Retimed`]).
    pub retimed: u32,
    /// Runs with other outcomes, nothing reported, and the wire not carrying exactly what each
    /// end gave.
    pub silent_wrong: u32,
    /// Runs not over within the budget.
    pub hangs: u32,
    /// Runs that panicked.
    pub panics: u32,
    /// Runs in which a task the platform asked never got an outcome (counted at the
    /// platform, beside the verdicts).
    pub lost: u32,
    /// Runs in which a task got more than one outcome, or a command was carried out twice
    /// (counted at the platform, beside the verdicts).
    pub doubled: u32,
    /// Runs in which an end accepted a message the other never sent (counted beside the
    /// verdicts above, which share the runs out).
    pub forged: u32,
    /// The hangs by where they were stuck: no peer, engine busy, outcome untold.
    pub stuck: [u32; 3],
}

impl Tally {
    /// Counts one run.
    pub fn add(&mut self, run: Run) {
        self.runs += 1;
        match run.verdict {
            Verdict::Same => self.same += 1,
            Verdict::Reported => self.reported += 1,
            Verdict::Retimed => self.retimed += 1,
            Verdict::SilentWrong => self.silent_wrong += 1,
            Verdict::Hang => self.hangs += 1,
            Verdict::Panic => self.panics += 1,
        }
        self.forged += (run.forged > 0) as u32;
        self.lost += (run.lost > 0) as u32;
        self.doubled += (run.doubled > 0) as u32;
        match run.stuck {
            Some(Stuck::Peerless) => self.stuck[0] += 1,
            Some(Stuck::Busy) => self.stuck[1] += 1,
            Some(Stuck::Untold) => self.stuck[2] += 1,
            None => {}
        }
    }

    /// Adds another tally's counts.
    pub fn merge(&mut self, other: &Tally) {
        self.runs += other.runs;
        self.same += other.same;
        self.reported += other.reported;
        self.retimed += other.retimed;
        self.silent_wrong += other.silent_wrong;
        self.hangs += other.hangs;
        self.panics += other.panics;
        self.forged += other.forged;
        self.lost += other.lost;
        self.doubled += other.doubled;
        for (s, o) in self.stuck.iter_mut().zip(other.stuck) {
            *s += o;
        }
    }
}

impl Tally {
    /// The line printed before the last: the runs the verdict counts as retimed, which the
    /// last line (`faults: runs N, same S, reported R, silent-wrong W, ...`, the issue's
    /// format) leaves out, so that `runs = same + reported + retimed + silent-wrong`.
    pub fn retimed_line(&self) -> String {
        format!(
            "retimed {} (carried faithfully both ways, each message once and in order, but later: \
             outcomes that depend on when tasks arrive; not a fault of the wire)",
            self.retimed
        )
    }
}

/// The campaign's last line, in the words; the retimed runs are on
/// [`Tally::retimed_line`].
impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "runs {}, same {}, reported {}, silent-wrong {}, lost {}, doubled {}, hangs {}, \
             panics {}, forged {}",
            self.runs,
            self.same,
            self.reported,
            self.silent_wrong,
            self.lost,
            self.doubled,
            self.hangs,
            self.panics,
            self.forged
        )
    }
}

/// One row of the campaign: a transport, a fault and its probability.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// The transport.
    pub wire: Wire,
    /// The fault.
    pub fault: Fault,
    /// Its probability.
    pub p: f64,
}

/// What to run.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The rows.
    pub rows: Vec<Row>,
    /// Runs per row; run `k` plays scenario `k` modulo their number.
    pub runs: u32,
    /// The campaign's seed; each run's is drawn from it, its row and its number.
    pub seed: u64,
    /// Ticks a run may take before it counts as a hang.
    pub budget: u32,
    /// Worker threads.
    pub threads: usize,
}

impl Plan {
    /// Every transport × fault × probability, or those named.
    pub fn rows(wires: &[Wire], faults: &[Fault], ps: &[f64]) -> Vec<Row> {
        let mut rows = Vec::new();
        for &wire in wires {
            for &fault in faults {
                for &p in ps {
                    rows.push(Row { wire, fault, p });
                }
            }
        }
        rows
    }
}

/// The seed of run `k` of `row`: drawn from the row itself, not its place in the plan, so a
/// slice of the campaign replays the same runs as the whole.
pub fn run_seed(seed: u64, row: &Row, k: u32) -> u64 {
    let mut r = Rng::new(seed);
    for part in [row.wire as u64, row.fault as u64, row.p.to_bits(), k as u64] {
        r = Rng::new(r.next_u64() ^ part);
    }
    r.next_u64()
}

thread_local! {
    /// Set while a run is under way on this thread: its panics are counted, not printed.
    pub(crate) static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// Installs, once, a panic hook that keeps quiet about the panics of runs and passes the
/// others on.
pub(crate) fn quiet_runs() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info);
            }
        }));
    });
}

/// One run, a panic caught and counted as its verdict.
pub fn guarded(cases: &Cases, row: Row, k: u32, seed: u64, budget: u32) -> Run {
    quiet_runs();
    QUIET.with(|q| q.set(true));
    let got = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        cases.run(k as usize, row.wire, row.fault, row.p, seed, budget)
    }));
    QUIET.with(|q| q.set(false));
    got.unwrap_or(Run {
        verdict: Verdict::Panic,
        stuck: None,
        forged: 0,
        ticks: 0,
        lost: 0,
        doubled: 0,
        gave_up: false,
    })
}

/// Runs in a job: rows are cut into chunks so the threads share the slow rows out.
const CHUNK: u32 = 50;

/// Runs the plan; returns each row's tally, in the plan's order.
pub fn campaign(cases: &Cases, plan: &Plan) -> Vec<Tally> {
    let chunks = plan.runs.div_ceil(CHUNK).max(1);
    let jobs = plan.rows.len() * chunks as usize;
    let next = AtomicUsize::new(0);
    let tallies = Mutex::new(vec![Tally::default(); plan.rows.len()]);
    std::thread::scope(|scope| {
        for _ in 0..plan.threads.max(1) {
            scope.spawn(|| loop {
                let job = next.fetch_add(1, Ordering::Relaxed);
                if job >= jobs {
                    break;
                }
                let (r, c) = (job / chunks as usize, job as u32 % chunks);
                let mut t = Tally::default();
                for k in c * CHUNK..((c + 1) * CHUNK).min(plan.runs) {
                    let seed = run_seed(plan.seed, &plan.rows[r], k);
                    t.add(guarded(cases, plan.rows[r], k, seed, plan.budget));
                }
                tallies.lock().expect("no worker panics holding it")[r].merge(&t);
            });
        }
    });
    tallies.into_inner().expect("the workers are done")
}

/// The table's heading.
pub fn heading() -> String {
    format!(
        "{:<7} {:<19} {:>6} {:>6} {:>6} {:>9} {:>7} {:>12} {:>5} {:>7} {:>6} {:>7} {:>7}",
        "wire",
        "fault",
        "p",
        "runs",
        "same",
        "reported",
        "retimed",
        "silent-wrong",
        "lost",
        "doubled",
        "hangs",
        "panics",
        "forged"
    )
}

/// One row of the table.
pub fn line(row: &Row, t: &Tally) -> String {
    format!(
        "{:<7} {:<19} {:>5}% {:>6} {:>6} {:>9} {:>7} {:>12} {:>5} {:>7} {:>6} {:>7} {:>7}",
        row.wire.name(),
        row.fault.name(),
        row.p * 100.0,
        t.runs,
        t.same,
        t.reported,
        t.retimed,
        t.silent_wrong,
        t.lost,
        t.doubled,
        t.hangs,
        t.panics,
        t.forged
    )
}
