//! The bounded exhaustive search: every placement of up to K faults on a scenario's run of the
//! real code (the engine, its [`Link`](rae_core::wire::link::Link), the platform's
//! [`Endpoint`](rae_core::wire::endpoint::Endpoint), their sessions and a transport), each
//! schedule played by the fault campaign's own [`harness`](super::harness) over a
//! [scripted](Channel::scripted) channel.
//!
//! A run meets *points* where a fault can go, numbered in the order it meets them: the start of
//! each tick (either end restarts, the engine under its next session number or its same one; once a restart has made an earlier session, a frame of it
//! reaches either end, the first or the last that went that way) and each unit sent that the
//! wire carries (lost, duplicated, or delayed [`SCRIPTED_DELAY`](super::channel::SCRIPTED_DELAY) ticks so that the frames sent
//! after it overtake it). The runs are deterministic, so a schedule's run is its prefix's run
//! up to its last fault: the search plays the fault-free run, then, for each schedule of fewer
//! than K faults, every schedule that adds one fault at a point its own run met after its last
//! fault. Every schedule of up to K faults that changes anything is thus played once, and no
//! point is left out: the points are those the faulty run itself meets, past the end of the
//! fault-free run too.
//!
//! Each run must end with exactly one outcome per task the platform asked (none lost, none
//! twice), no command carried out while it was still running, no hang (over within
//! [`HANG_LIMIT`]), no panic, no message accepted that was never sent, nothing silently wrong
//! (other outcomes than in-process with no failure reported) and no run given up by the host.
//!
//! *States* are the distinct fingerprints of the state at the end of a tick over all runs of a
//! scenario, summed over scenarios: the tick, the bytes in flight, each end's session
//! numbers, sequence numbers and window, the engine's agenda and commands in flight, the
//! platform's open tasks, running commands and outcomes told (see `harness::fingerprint`).
//! Fingerprints do not hold all of the state, so nothing is pruned by them: every schedule is
//! played to its end.

use super::campaign::{quiet_runs, Cases, Wire, QUIET};
use super::channel::{Channel, Placed, Point, Shared};
use super::harness::HANG_LIMIT;
use super::harness::{run_over, Case, Medium, Rig, Run, Verdict};
use rae_core::acting::sim::World;
use rae_core::wire::WireDomain;
use std::cell::{Cell, RefCell};
use std::collections::HashSet;
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// What to explore.
#[derive(Clone, Debug)]
pub struct Options {
    /// The most faults in a schedule.
    pub k: usize,
    /// The transport.
    pub wire: Wire,
    /// The scenarios by number in [`Cases`] (all when empty).
    pub scenarios: Vec<usize>,
    /// Whether the platform's end keeps its ledger across its restart (false only to show a
    /// broken platform is caught).
    pub ledger: bool,
    /// Worker threads (scenarios are shared out).
    pub threads: usize,
}

/// A fault of a schedule, where it went: its point's number, tick and kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placement {
    /// The point's number in the run.
    pub point: u32,
    /// Its tick.
    pub tick: u32,
    /// What the point was.
    pub at: Point,
    /// The fault.
    pub fault: Placed,
}

impl std::fmt::Display for Placement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let at = match self.at {
            Point::Tick { .. } => "start".to_string(),
            Point::Send(s) => format!("{s:?} sends").to_lowercase(),
        };
        write!(
            f,
            "point {} (tick {}, {at}): {}",
            self.point,
            self.tick,
            self.fault.name()
        )
    }
}

/// A schedule whose run broke a guarantee.
#[derive(Clone, Debug)]
pub struct Violation {
    /// The scenario.
    pub scenario: &'static str,
    /// The faults, in order.
    pub schedule: Vec<Placement>,
    /// The run.
    pub run: Run,
    /// Which guarantee it broke.
    pub why: &'static str,
}

/// One scenario's search.
#[derive(Clone, Debug, Default)]
pub struct Searched {
    /// The scenario.
    pub scenario: &'static str,
    /// Schedules played (the fault-free one included).
    pub schedules: u64,
    /// Distinct state fingerprints met.
    pub states: u64,
    /// Schedules that broke a guarantee.
    pub violations: u64,
    /// The first few of them.
    pub first: Vec<Violation>,
    /// The longest run, in ticks.
    pub longest: u32,
}

/// Violations kept, per scenario, to print.
const KEPT: usize = 3;

/// The guarantee `run` broke, if any.
pub fn broken(run: &Run) -> Option<&'static str> {
    Some(match run.verdict {
        Verdict::Panic => "panic",
        Verdict::Hang => "hang",
        _ if run.lost > 0 => "lost",
        _ if run.doubled > 0 => "doubled",
        _ if run.forged > 0 => "forged",
        _ if run.gave_up => "gave up",
        Verdict::SilentWrong => "silent-wrong",
        Verdict::Same | Verdict::Reported | Verdict::Retimed => return None,
    })
}

/// One schedule played on `case` over `M`: the run, and the points it met (each with its
/// tick), to replay a violation or check what a schedule hit.
pub fn play<D: WireDomain, W: World<D> + Clone, M: Medium>(
    case: &Case<D, W>,
    placed: &[(u32, Placed)],
) -> (Run, Vec<(u32, Point)>) {
    let channel: Shared<M::Unit> = Rc::new(RefCell::new(Channel::scripted(placed)));
    let run = run_over::<D, W, M>(case, &channel, HANG_LIMIT, &mut Rig::default());
    let points = channel.borrow().points().to_vec();
    (run, points)
}

/// Every schedule of up to `options.k` faults on `case` over `M`.
pub fn search<D: WireDomain, W: World<D> + Clone, M: Medium>(
    case: &Case<D, W>,
    options: &Options,
) -> Searched {
    quiet_runs();
    let mut done = Searched {
        scenario: case.name,
        ..Searched::default()
    };
    let mut states: HashSet<u64> = HashSet::new();
    let mut todo: Vec<Vec<Placement>> = vec![Vec::new()];
    while let Some(schedule) = todo.pop() {
        let placed: Vec<(u32, Placed)> = schedule.iter().map(|p| (p.point, p.fault)).collect();
        let channel: Shared<M::Unit> = Rc::new(RefCell::new(Channel::scripted(&placed)));
        let panicked = Cell::new(false);
        QUIET.with(|q| q.set(true));
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let mut seen = |f| {
                states.insert(f);
            };
            let mut rig = Rig {
                states: Some(&mut seen),
                ledger: options.ledger,
            };
            run_over::<D, W, M>(case, &channel, HANG_LIMIT, &mut rig)
        }))
        .unwrap_or_else(|_| {
            panicked.set(true);
            Run {
                verdict: Verdict::Panic,
                stuck: None,
                forged: 0,
                ticks: 0,
                lost: 0,
                doubled: 0,
                gave_up: false,
            }
        });
        QUIET.with(|q| q.set(false));
        done.schedules += 1;
        done.longest = done.longest.max(run.ticks);
        if let Some(why) = broken(&run) {
            done.violations += 1;
            if done.first.len() < KEPT {
                done.first.push(Violation {
                    scenario: case.name,
                    schedule: schedule.clone(),
                    run,
                    why,
                });
            }
        }
        if schedule.len() >= options.k || panicked.get() {
            continue;
        }
        let Ok(channel) = channel.try_borrow() else {
            continue;
        };
        let from = schedule.last().map_or(0, |p| p.point as usize + 1);
        for (n, &(tick, at)) in channel.points().iter().enumerate().skip(from) {
            for fault in at.choices() {
                let mut next = schedule.clone();
                next.push(Placement {
                    point: n as u32,
                    tick,
                    at,
                    fault,
                });
                todo.push(next);
            }
        }
    }
    done.states = states.len() as u64;
    done
}

/// Every chosen scenario searched, on `options.threads` threads, in the scenarios' order.
pub fn explore(cases: &Cases, options: &Options) -> Vec<Searched> {
    let chosen: Vec<usize> = if options.scenarios.is_empty() {
        (0..cases.len()).collect()
    } else {
        options.scenarios.clone()
    };
    let next = AtomicUsize::new(0);
    let found = Mutex::new(vec![Searched::default(); chosen.len()]);
    std::thread::scope(|scope| {
        for _ in 0..options.threads.max(1) {
            scope.spawn(|| loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                let Some(&k) = chosen.get(j) else { break };
                let s = cases.get(k).explore(options);
                found.lock().expect("no worker panics holding it")[j] = s;
            });
        }
    });
    found.into_inner().expect("the workers are done")
}

/// The last line: `explored: scenarios N, faults up to K, states S, violations V`.
pub fn summary(k: usize, searched: &[Searched]) -> String {
    format!(
        "explored: scenarios {}, faults up to {k}, states {}, violations {}",
        searched.len(),
        searched.iter().map(|s| s.states).sum::<u64>(),
        searched.iter().map(|s| s.violations).sum::<u64>()
    )
}

/// One scenario's line.
pub fn line(s: &Searched) -> String {
    format!(
        "{:<18} schedules {:>9} states {:>10} longest {:>4} ticks violations {}",
        s.scenario, s.schedules, s.states, s.longest, s.violations
    )
}

/// How a violation is printed: its scenario, its schedule, the run's verdict.
pub fn describe(v: &Violation) -> String {
    let schedule: Vec<String> = v.schedule.iter().map(|p| p.to_string()).collect();
    format!(
        "violation ({}) in {}: [{}] -> {:?}, {} ticks, lost {}, doubled {}",
        v.why,
        v.scenario,
        schedule.join("; "),
        v.run.verdict,
        v.run.ticks,
        v.run.lost,
        v.run.doubled
    )
}
