//! Several controllers behind one host (issue 23, item 1): four engines free-running at once,
//! each with its own world and the host's own endpoint for it, on one CAN loopback bus (the
//! host's four ends over one shared adapter: `rae_host::connect::bus`), behind one SLCAN line
//! (both of its ends shared) and over four serial links. Each ends with its in-process outcomes, no link takes another's frame, and a restart
//! of one controller mid-task ends each of its tasks once (an outcome, or `Restarted`) while
//! the others go on as if alone. A small seeded campaign with faults on the shared bus prints
//! its last line in the fault campaign's format.

use domains::fetch::sim::{FetchWorld, SCENARIOS};
use domains::fetch::{Domain as Fetch, Task};
use rae_core::acting::sim::Sim;
use rae_core::wire::can::CanBus;
use rae_core::wire::endpoint::Endpoint;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::{Seen, Transport, Watch, Watched};
use rae_core::{CommandId, ErrorKind, Input, Outcome, Platform, Rae, Reason, Status};
use rae_host::connect::bus::{
    controller_end, host_end, AnyCan, BusNode, Faults, Filter, Port, Shared, VirtualBus,
};
use rae_host::faults::harness::{Case, COMMAND_TIMEOUT, HANG_LIMIT, SILENCE};
use std::collections::{HashSet, VecDeque};
use std::sync::{Arc, Mutex};

/// The world a host serves one controller, with what the checks need: the outcomes it was
/// told (and why), and triggers of a command it was still running.
struct Served {
    sim: Sim<'static, Fetch, FetchWorld>,
    told: Vec<(Task, Outcome, Option<Reason>)>,
    running: Vec<CommandId>,
    doubled: u32,
}

impl Platform<Fetch> for Served {
    type Error = ErrorKind;

    fn trigger(
        &mut self,
        id: CommandId,
        command: &domains::fetch::Command,
    ) -> Result<(), ErrorKind> {
        if self.running.contains(&id) {
            self.doubled += 1;
        }
        self.running.push(id);
        self.sim.trigger(id, command)
    }

    fn poll(&mut self) -> Option<Input<Fetch>> {
        let input = self.sim.poll();
        if let Some(Input::Status(id, status)) = &input {
            if *status != Status::Running {
                self.running.retain(|i| i != id);
            }
        }
        input
    }

    fn now(&self) -> Option<u32> {
        Some(self.sim.now())
    }

    fn cancel(&mut self, id: CommandId) {
        self.running.retain(|i| *i != id);
        self.sim.cancel(id);
    }

    fn report(&mut self, task: &Task, outcome: Outcome) {
        self.report_why(task, outcome, None);
    }

    fn report_why(&mut self, task: &Task, outcome: Outcome, why: Option<Reason>) {
        self.told.push((*task, outcome, why));
        self.sim.report(task, outcome);
    }
}

/// One controller and the host's end of its link.
struct Node<E: Transport, H: Transport> {
    case: Case<Fetch, FetchWorld>,
    rae: Rae<Fetch, 4, 16>,
    link: Link<Fetch, E, 32>,
    end: Endpoint<Fetch, H, Served>,
    boots: u16,
}

/// The engine booted under session number `number` over `transport`, saying hello.
fn engine<E: Transport>(
    case: &Case<Fetch, FetchWorld>,
    transport: E,
    number: u16,
) -> (Rae<Fetch, 4, 16>, Link<Fetch, E, 32>) {
    let rae = Rae::with_default_timeout(case.initial.clone(), COMMAND_TIMEOUT);
    let mut link = Link::new(transport)
        .with_session(number)
        .with_retransmit(1)
        .with_silence(SILENCE);
    let _ = link.hello();
    (rae, link)
}

impl<E: Transport, H: Transport> Node<E, H> {
    fn new(case: Case<Fetch, FetchWorld>, n: u8, engine_end: E, host_end: H) -> Self {
        let sim = Sim::new(case.world.clone(), copy(&case)).expect("few faults");
        let served = Served {
            sim,
            told: Vec::new(),
            running: Vec::new(),
            doubled: 0,
        };
        let mut end = Endpoint::new(host_end, served)
            .with_session(1000 + n as u16)
            .with_silence(SILENCE);
        let _ = end.hello();
        let (rae, link) = engine(&case, engine_end, 10 * n as u16);
        Node {
            case,
            rae,
            link,
            end,
            boots: 0,
        }
    }

    /// The controller restarts: a new engine and link, under its next session number.
    fn restart(&mut self, engine_end: E) {
        self.boots += 1;
        let number = self.link.session().number() + self.boots;
        (self.rae, self.link) = engine(&self.case, engine_end, number);
    }

    fn read(&mut self) {
        while self.end.receive().is_some() {}
    }

    /// Whether its run is over: the engine idle, the world done, every task's outcome told.
    fn over(&mut self) -> bool {
        let tasks = self.case.script.tasks.len();
        let idle = self.rae.is_idle() && self.end.open_tasks().next().is_none();
        let p = self.end.platform();
        idle && p.sim.is_finished() && p.told.len() >= tasks
    }

    /// The host's end reads and speaks, before the engines step.
    fn host_says(&mut self) {
        self.read();
        let _ = self.end.forward();
        let _ = self.end.tick(1);
    }

    /// The engine steps and its link ticks.
    fn engine_steps(&mut self) {
        self.rae.step(&mut self.link, &mut ());
        self.link.tick();
    }
}

/// The case's script again.
fn copy(case: &Case<Fetch, FetchWorld>) -> rae_core::acting::sim::Script<'static, Fetch> {
    rae_core::acting::sim::Script {
        tasks: case.script.tasks,
        faults: case.script.faults,
        facts: case.script.facts,
        controls: case.script.controls,
    }
}

/// What one end of a link has sent, shared with the transport of its peer's end.
type Sent = Arc<Mutex<HashSet<Vec<u8>>>>;

/// A transport that records what its end sends and counts what it takes that its peer (any
/// incarnation of it) never sent: a frame of another link, or one forged.
type Tap<T> = Watched<T, Tapping>;

/// The watch of a [`Tap`]: what its end sent, what its peer sent, and the foreign count.
struct Tapping {
    mine: Sent,
    peers: Sent,
    foreign: Arc<Mutex<u32>>,
}

impl Watch for Tapping {
    fn see(&mut self, seen: Seen<'_>) {
        match seen {
            Seen::Sent { bytes, .. } => {
                self.mine.lock().unwrap().insert(bytes.to_vec());
            }
            Seen::Received(Ok(bytes)) => {
                if !self.peers.lock().unwrap().contains(bytes) {
                    *self.foreign.lock().unwrap() += 1;
                }
            }
            Seen::Received(Err(_)) => {}
        }
    }
}

/// The taps of one link: what each end sent, and what either took that its peer never sent.
#[derive(Clone, Default)]
struct Taps {
    engine: Sent,
    host: Sent,
    foreign: Arc<Mutex<u32>>,
}

impl Taps {
    fn engine<T>(&self, inner: T) -> Tap<T> {
        Watched::new(
            inner,
            Tapping {
                mine: Arc::clone(&self.engine),
                peers: Arc::clone(&self.host),
                foreign: Arc::clone(&self.foreign),
            },
        )
    }

    fn host<T>(&self, inner: T) -> Tap<T> {
        Watched::new(
            inner,
            Tapping {
                mine: Arc::clone(&self.host),
                peers: Arc::clone(&self.engine),
                foreign: Arc::clone(&self.foreign),
            },
        )
    }

    fn foreign(&self) -> u32 {
        *self.foreign.lock().unwrap()
    }
}

/// Four fetch scenarios, each with its in-process run.
fn cases() -> Vec<Case<Fetch, FetchWorld>> {
    SCENARIOS
        .iter()
        .take(4)
        .map(|s| {
            let s = rae_host::scenario::fetch(s);
            Case::new(s.name, s.initial_state(), s.world.clone(), s.script())
        })
        .collect()
}

/// What a fleet's play calls at the start of each tick, with the tick and the nodes.
type Each<'a, E, H> = dyn FnMut(u32, &mut [Node<E, H>]) + 'a;

/// Plays every node's run at once, one tick at a time, until all are over or `budget` ticks
/// pass; `each` is called at the start of every tick (to restart a controller). The tick the
/// last run ended, if they all did.
fn play<E: Transport, H: Transport>(
    nodes: &mut [Node<E, H>],
    budget: u32,
    each: &mut Each<'_, E, H>,
) -> Option<u32> {
    for tick in 0..budget {
        each(tick, nodes);
        nodes.iter_mut().for_each(Node::host_says);
        nodes.iter_mut().for_each(Node::engine_steps);
        nodes.iter_mut().for_each(Node::read);
        if nodes.iter_mut().all(|n| n.over()) {
            return Some(tick);
        }
        for n in nodes.iter_mut() {
            n.end.platform().sim.tick();
        }
    }
    None
}

/// How one node's run ended against its in-process run.
#[derive(Debug, Default, PartialEq, Eq)]
struct Verdict {
    /// The in-process outcomes, in some order.
    same: bool,
    /// Tasks of the script without an outcome.
    lost: u32,
    /// Outcomes past one a task, and triggers of a command still running.
    doubled: u32,
    /// Outcomes given up as `Restarted`.
    restarted: u32,
}

fn verdict<E: Transport, H: Transport>(node: &mut Node<E, H>) -> Verdict {
    let reference: Vec<(Task, Outcome)> = node.case.reference.clone();
    let tasks: Vec<Task> = node.case.script.tasks.iter().map(|t| t.1).collect();
    let served = node.end.platform();
    let told: Vec<(Task, Outcome)> = served.told.iter().map(|t| (t.0, t.1)).collect();
    let mut v = Verdict {
        same: told.len() == reference.len()
            && reference.iter().all(|r| {
                told.iter().filter(|t| *t == r).count()
                    == reference.iter().filter(|x| *x == r).count()
            }),
        doubled: served.doubled,
        restarted: served
            .told
            .iter()
            .filter(|t| t.2 == Some(Reason::Restarted))
            .count() as u32,
        ..Verdict::default()
    };
    for (k, t) in tasks.iter().enumerate() {
        if tasks[..k].contains(t) {
            continue;
        }
        let asked = tasks.iter().filter(|x| *x == t).count();
        let got = told.iter().filter(|x| x.0 == *t).count();
        v.lost += asked.saturating_sub(got) as u32;
        v.doubled += got.saturating_sub(asked) as u32;
    }
    v
}

/// What the engine's link refused as of another session (stale) or no message of its domain
/// (unknown).
fn refused<E: Transport, H: Transport>(node: &Node<E, H>) -> (u32, u32) {
    let c = node.link.counters();
    (c.stale, c.unknown)
}

/// A controller on the virtual bus and the host's end of its link over the shared adapter.
type CanNode = Node<Tap<CanBus<BusNode>>, Tap<CanBus<Port<BusNode>>>>;

/// A fleet of four controllers on one virtual CAN bus, the host's ends over one shared adapter,
/// each link tapped; `faults` on the bus.
struct CanFleet {
    bus: VirtualBus,
    adapter: Shared<BusNode>,
    taps: Vec<Taps>,
    nodes: Vec<CanNode>,
}

impl CanFleet {
    fn new(bus: VirtualBus) -> Self {
        let adapter = Shared::new(bus.attach_all());
        let mut taps = Vec::new();
        let mut nodes = Vec::new();
        for (k, case) in cases().into_iter().enumerate() {
            let n = k as u8 + 1;
            let t = Taps::default();
            let engine = t.engine(controller_end(&bus, n));
            let host = t.host(host_end(&adapter, n));
            nodes.push(Node::new(case, n, engine, host));
            taps.push(t);
        }
        CanFleet {
            bus,
            adapter,
            taps,
            nodes,
        }
    }

    /// Plays the fleet, controller `restart` (an index) restarting once, at the first tick
    /// after `after` at which its world runs a command.
    fn play(&mut self, restart: Option<(usize, u32)>, budget: u32) -> Option<u32> {
        let (bus, taps) = (self.bus.clone(), self.taps.clone());
        let mut done = false;
        let mut each = |tick: u32, nodes: &mut [Node<_, _>]| {
            let Some((k, after)) = restart else { return };
            let node: &mut Node<_, _> = &mut nodes[k];
            if done || tick < after || node.end.platform().running.is_empty() {
                return;
            }
            done = true;
            node.restart(taps[k].engine(controller_end(&bus, k as u8 + 1)));
        };
        play(&mut self.nodes, budget, &mut each)
    }
}

#[test]
fn four_engines_share_one_can_bus_and_each_acts_as_alone_and_a_restart_touches_only_its_own() {
    for restart in [None, Some((1, 3))] {
        let mut fleet = CanFleet::new(VirtualBus::new());
        let ended = fleet.play(restart, HANG_LIMIT);
        assert!(ended.is_some(), "every run ends ({restart:?})");
        assert_eq!(fleet.adapter.unclaimed(), 0, "every frame is some link's");
        for (k, node) in fleet.nodes.iter_mut().enumerate() {
            let name = node.case.name;
            let v = verdict(node);
            assert_eq!(
                fleet.taps[k].foreign(),
                0,
                "{name}: a frame of another link taken"
            );
            assert_eq!(node.link.transport().inner.strangers(), 0, "{name}");
            assert_eq!(node.end.transport().inner.strangers(), 0, "{name}");
            assert_eq!((v.lost, v.doubled), (0, 0), "{name}: {v:?}");
            if restart.map(|r| r.0) == Some(k) {
                assert!(
                    node.boots == 1 && node.end.restarts() >= 1,
                    "{name} restarted"
                );
                println!(
                    "{name} restarted: {v:?}, engine's counters {:?}",
                    node.link.counters()
                );
            } else {
                assert!(v.same, "{name}: in-process outcomes ({restart:?}), {v:?}");
                assert_eq!(node.end.restarts(), 0, "{name}");
                assert_eq!(node.end.losses(), 0, "{name}");
                assert_eq!(refused(node), (0, 0), "{name}: nothing stale or unknown");
            }
        }
        println!(
            "{restart:?}: ended at tick {ended:?}, bus {:?}",
            fleet.bus.stats()
        );
    }
}

/// One end of an in-memory serial line: what one end writes the other reads.
struct Line {
    rx: Arc<Mutex<VecDeque<u8>>>,
    tx: Arc<Mutex<VecDeque<u8>>>,
}

/// The two ends of a fresh line.
fn line() -> (Line, Line) {
    let a: Arc<Mutex<VecDeque<u8>>> = Arc::default();
    let b: Arc<Mutex<VecDeque<u8>>> = Arc::default();
    (
        Line {
            rx: Arc::clone(&a),
            tx: Arc::clone(&b),
        },
        Line { rx: b, tx: a },
    )
}

impl Line {
    /// Another end over the same line (a restarted board's UART).
    fn again(&self) -> Line {
        Line {
            rx: Arc::clone(&self.rx),
            tx: Arc::clone(&self.tx),
        }
    }
}

impl embedded_io::ErrorType for Line {
    type Error = core::convert::Infallible;
}

impl embedded_io::Read for Line {
    fn read(&mut self, buf: &mut [u8]) -> Result<usize, Self::Error> {
        let mut rx = self.rx.lock().unwrap();
        let n = buf.len().min(rx.len());
        for b in buf.iter_mut().take(n) {
            *b = rx.pop_front().unwrap_or(0);
        }
        Ok(n)
    }
}

impl embedded_io::ReadReady for Line {
    fn read_ready(&mut self) -> Result<bool, Self::Error> {
        Ok(!self.rx.lock().unwrap().is_empty())
    }
}

impl embedded_io::Write for Line {
    fn write(&mut self, buf: &[u8]) -> Result<usize, Self::Error> {
        self.tx.lock().unwrap().extend(buf);
        Ok(buf.len())
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

#[test]
fn four_engines_over_four_serial_links_each_act_as_alone_and_a_restart_touches_only_its_own() {
    let mut taps = Vec::new();
    let mut lines = Vec::new();
    let mut nodes = Vec::new();
    for (k, case) in cases().into_iter().enumerate() {
        let (engine, host) = line();
        let t = Taps::default();
        let e = t.engine(Serial::<_, 32>::new(engine.again()));
        let h = t.host(Serial::<_, 32>::new(host));
        nodes.push(Node::new(case, k as u8 + 1, e, h));
        taps.push(t);
        lines.push(engine);
    }
    let mut done = false;
    let ended = play(&mut nodes, HANG_LIMIT, &mut |tick, nodes| {
        let node = &mut nodes[2];
        if !done && tick >= 3 && !node.end.platform().running.is_empty() {
            done = true;
            node.restart(taps[2].engine(Serial::new(lines[2].again())));
        }
    });
    assert!(ended.is_some() && done);
    for (k, node) in nodes.iter_mut().enumerate() {
        let name = node.case.name;
        let v = verdict(node);
        assert_eq!(taps[k].foreign(), 0, "{name}");
        assert_eq!((v.lost, v.doubled), (0, 0), "{name}: {v:?}");
        if k == 2 {
            assert!(node.end.restarts() >= 1, "{name} restarted");
            println!("{name} restarted: {v:?}");
        } else {
            assert!(v.same, "{name}: {v:?}");
            assert_eq!((node.end.restarts(), node.end.losses()), (0, 0), "{name}");
        }
    }
}

/// The fault campaign's tally (rae-host's own, so its line is the campaign's), counted per
/// controller's run, and how hard the runs were tried.
#[derive(Debug, Default)]
struct Tally {
    counts: rae_host::faults::Tally,
    /// Controllers restarted, and frames the bus lost or doubled at a receiver (not in the
    /// line).
    restarted: u32,
    bus_lost: u64,
    bus_doubled: u64,
}

impl Tally {
    /// Its line, in the fault campaign's words.
    fn line(&self) -> String {
        format!("faults: {}", self.counts)
    }

    /// One fleet run on a bus with `faults`, controller `restart` restarting once after the
    /// given tick, each of its four controllers' runs tallied.
    fn fleet(&mut self, faults: Faults, restart: Option<(usize, u32)>) {
        let played = std::panic::catch_unwind(|| {
            let mut fleet = CanFleet::new(VirtualBus::with_faults(faults));
            let ended = fleet.play(restart, HANG_LIMIT);
            let stats = fleet.bus.stats();
            let mut rows = Vec::new();
            for (k, node) in fleet.nodes.iter_mut().enumerate() {
                let v = verdict(node);
                let over = ended.is_some() || node.over();
                let reported = node.end.losses() > 0
                    || node.end.restarts() > 0
                    || node.link.counters().silences > 0
                    || node.end.platform().told.iter().any(|t| {
                        matches!(
                            t.2,
                            Some(Reason::LinkLost | Reason::Timeout | Reason::Restarted)
                        )
                    });
                rows.push((v, over, reported, fleet.taps[k].foreign(), node.boots));
            }
            (rows, stats)
        });
        let Ok((rows, stats)) = played else {
            self.counts.runs += 4;
            self.counts.panics += 4;
            return;
        };
        self.bus_lost += stats.lost;
        self.bus_doubled += stats.doubled;
        for (v, over, reported, foreign, boots) in rows {
            self.counts.runs += 1;
            self.restarted += boots as u32;
            match (over, v.same, reported) {
                (false, _, _) => self.counts.hangs += 1,
                (true, true, _) => self.counts.same += 1,
                (true, false, true) => self.counts.reported += 1,
                (true, false, false) => self.counts.silent_wrong += 1,
            }
            self.counts.lost += (v.lost > 0) as u32;
            self.counts.doubled += (v.doubled > 0) as u32;
            self.counts.forged += (foreign > 0) as u32;
        }
    }
}

#[test]
fn a_seeded_campaign_of_faults_on_the_shared_bus_loses_and_doubles_nothing() {
    // Fleet runs per probability: RAE_FLEET_RUNS for a longer campaign.
    let runs: u64 = std::env::var("RAE_FLEET_RUNS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(50);
    let mut all = Tally::default();
    for p in [0.001, 0.01, 0.05, 0.2] {
        let mut row = Tally::default();
        for seed in 0..runs {
            let faults = Faults {
                lose: p,
                twice: p / 4.0,
                seed: 0xF1EE7 ^ seed.wrapping_mul(0x9E37_79B9_7F4A_7C15),
            };
            // Every other run, one controller restarts at a tick of 1 to 12.
            let restart =
                (seed % 2 == 1).then(|| ((seed / 2 % 4) as usize, 1 + (seed % 12) as u32));
            row.fleet(faults, restart);
        }
        println!(
            "p {p}: restarts {}, frames lost {}, doubled {}; {}",
            row.restarted,
            row.bus_lost,
            row.bus_doubled,
            row.line()
        );
        all.counts.merge(&row.counts);
    }
    println!("{}", all.line());
    let c = &all.counts;
    let bad = (
        c.silent_wrong,
        c.lost,
        c.doubled,
        c.hangs,
        c.panics,
        c.forged,
    );
    assert_eq!(bad, (0, 0, 0, 0, 0, 0), "{}", all.line());
}

#[test]
fn four_engines_behind_one_slcan_line_each_act_as_alone() {
    use rae_core::wire::can::host_node;
    use rae_core::wire::slcan::Slcan;
    use rae_host::remote::StdIo;
    use std::os::unix::net::UnixStream;
    // The host's adapter at one end of the line, the bus of four controllers at the other
    // (an SLCAN adapter's far side), each side shared by its four links.
    let (near, far) = UnixStream::pair().unwrap();
    near.set_nonblocking(true).unwrap();
    far.set_nonblocking(true).unwrap();
    let adapter = Shared::new(AnyCan::new(Slcan::new(StdIo::new(near))));
    let bus = Shared::new(AnyCan::new(Slcan::new(StdIo::new(far))));
    let mut taps = Vec::new();
    let mut nodes = Vec::new();
    for (k, case) in cases().into_iter().enumerate() {
        let n = k as u8 + 1;
        let t = Taps::default();
        let controller = bus.port(Filter::From(host_node(n)));
        let e = t.engine(CanBus::new(controller, n).only_from(&[host_node(n)]));
        nodes.push(Node::new(case, n, e, t.host(host_end(&adapter, n))));
        taps.push(t);
    }
    assert!(play(&mut nodes, HANG_LIMIT, &mut |_, _| {}).is_some());
    for (k, node) in nodes.iter_mut().enumerate() {
        let name = node.case.name;
        let v = verdict(node);
        assert_eq!(taps[k].foreign(), 0, "{name}");
        assert!(v.same && v.lost == 0 && v.doubled == 0, "{name}: {v:?}");
        assert_eq!(node.end.transport().inner.strangers(), 0, "{name}");
        assert_eq!(node.link.transport().inner.strangers(), 0, "{name}");
    }
    assert_eq!((adapter.unclaimed(), bus.unclaimed()), (0, 0));
}
