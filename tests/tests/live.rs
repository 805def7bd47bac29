//! The live view: the engine's trace events sent over a serial wire (the in-memory `Pipe`) by a
//! `LiveTrace`, and the host's `LiveView` rebuilding the refinement trees from them as they
//! arrive.

use domains::fetch::sim::{FetchWorld, SCENARIOS};
use domains::fetch::Domain as Fetch;
use rae_core::acting::sim::{ModelWorld, Script, Sim, World};
use rae_core::wire::live::{Budget, Flushed, Live, LiveTrace};
use rae_core::wire::serial::Serial;
use rae_core::wire::{Message, Transport, WireDomain};
use rae_core::{Choose, ErrorKind, FirstApplicable, Trace};
use rae_host::history::Recording;
use rae_host::live::LiveView;
use rae_host::render::Recorder;
use rae_host::run::{FetchRae, HostRae};
use rae_tests::Pipe;

const MAX_TICKS: u32 = 200;

/// What one run with a live trace left: the engine's own records, the host's view, the trace.
struct LiveRun<D: WireDomain, const RING: usize> {
    own: Recorder,
    view: LiveView<D>,
    live: LiveTrace<D, RING>,
    outcomes: (u32, u32),
    state: D::State,
    /// Every flush, and whether the wire was untouched by the step before it.
    flushes: Vec<(Flushed, bool)>,
    /// Every trace event the host decoded, with its encoded size.
    seen: Vec<(Live<D>, usize)>,
}

/// Moves what the engine wrote to the host's end, and hands the host every message there.
fn deliver<D: WireDomain>(
    engine: &mut Serial<Pipe>,
    host: &mut Serial<Pipe>,
    seen: &mut Vec<(Live<D>, usize)>,
    view: &mut LiveView<D>,
) {
    let bytes: Vec<u8> = engine.io().tx.drain(..).collect();
    host.io().rx.extend(bytes);
    while let Some(frame) = host.receive() {
        match frame.map(|b| (b.len(), Message::<D>::decode(b))) {
            Ok((n, Ok(m))) => {
                if let Message::Trace(live) = &m {
                    seen.push((live.clone(), n));
                }
                view.message(&m);
            }
            _ => view.damaged(),
        }
    }
}

/// Runs `script` in `world` from `xi`, in process, with a live trace of `budget` over a pipe,
/// the host's view fed as the bytes arrive; after the run, the ring is flushed tick by tick
/// until empty.
fn run_in<D: WireDomain, W: World<D>, C: Choose<D>, const RING: usize>(
    xi: D::State,
    world: W,
    script: Script<'_, D>,
    chooser: &mut C,
    budget: Budget,
) -> LiveRun<D, RING> {
    let mut rae = HostRae::<D>::new(xi.clone());
    let mut sim: Sim<'_, D, W> = Sim::new(world, script).unwrap();
    let mut own = Recording::with(Recorder::new().with_code_names(W::code_name));
    let mut live = LiveTrace::<D, RING>::new(budget);
    let mut view = LiveView::with(Recorder::new().with_code_names(W::code_name), xi);
    let (mut engine, mut host) = (Serial::new(Pipe::default()), Serial::new(Pipe::default()));
    let (mut flushes, mut seen) = (Vec::new(), Vec::new());
    let start = sim.now();
    loop {
        let mut both = (&mut own, &mut live);
        both.tick(sim.now());
        rae.step_with(&mut sim, &mut both, chooser);
        let untouched = engine.io().tx.is_empty();
        flushes.push((live.flush(&mut engine), untouched));
        deliver(&mut engine, &mut host, &mut seen, &mut view);
        if (rae.is_idle() && sim.is_finished()) || sim.now() - start >= MAX_TICKS {
            break;
        }
        sim.tick();
    }
    let mut now = sim.now();
    while live.waiting() > 0 {
        now += 1;
        Trace::<D>::tick(&mut live, now);
        flushes.push((live.flush(&mut engine), true));
        deliver(&mut engine, &mut host, &mut seen, &mut view);
    }
    let (own, _) = own.finish();
    LiveRun {
        own,
        view,
        live,
        outcomes: sim.outcomes(),
        state: rae.state().clone(),
        flushes,
        seen,
    }
}

/// [`run_in`] for the fetch scenario `name`.
fn run_live<const RING: usize>(name: &str, budget: Budget) -> LiveRun<Fetch, RING> {
    let s = SCENARIOS.iter().find(|s| s.name == name).unwrap();
    run_in(
        s.initial_state(),
        s.world(),
        s.script(),
        &mut FirstApplicable,
        budget,
    )
}

/// The view rebuilt the engine's own trees and log, and missed nothing.
fn assert_same<D: WireDomain, const RING: usize>(run: &LiveRun<D, RING>, what: &str) {
    assert_eq!(run.live.dropped(), 0, "{what}");
    assert_eq!(run.view.counts().lost, 0, "{what}");
    assert_eq!(run.view.counts().unplaced, 0, "{what}");
    assert!(!run.own.tree().is_empty(), "{what}");
    assert_eq!(run.view.recorder().tree(), run.own.tree(), "{what}");
    assert_eq!(run.view.recorder().log(), run.own.log(), "{what}");
    assert!(run.view.history().gaps.is_empty(), "{what}");
}

#[test]
fn the_trees_rebuilt_from_live_events_are_the_engines_own_for_every_fetch_scenario() {
    for s in SCENARIOS {
        assert_same(&run_live::<1024>(s.name, Budget::UNLIMITED), s.name);
    }
}

#[test]
fn the_trees_are_the_engines_own_for_the_door_and_the_docks_with_lookahead() {
    for s in domains::door::sim::SCENARIOS {
        let run: LiveRun<_, 1024> = run_in(
            Default::default(),
            s.world(),
            s.script(),
            &mut FirstApplicable,
            Budget::UNLIMITED,
        );
        assert_same(&run, s.name);
    }
    // A planner chooses the instances: the view still rebuilds each from its number.
    use domains::docks::large;
    use rae_core::plan::Lookahead;
    let (xi, task) = domains::docks::sim::blocked_dock();
    let tasks = [(0, task)];
    let mut planner: Lookahead<large::Domain, 16, 64> = Lookahead::new(20_000);
    let run: LiveRun<_, 1024> = run_in(
        xi.clone(),
        ModelWorld::new(xi),
        Script::tasks(&tasks),
        &mut planner,
        Budget::UNLIMITED,
    );
    assert_same(&run, "blocked dock with lookahead");
}

#[test]
fn every_trace_event_round_trips_and_fits_a_classic_can_frame() {
    let mut kinds = std::collections::BTreeSet::new();
    for s in SCENARIOS {
        for (live, n) in run_live::<1024>(s.name, Budget::UNLIMITED).seen {
            let m = Message::<Fetch>::Trace(live);
            let mut buf = [0u8; 64];
            let len = m.encode(&mut buf).unwrap();
            assert_eq!(len, n);
            assert_eq!(Message::<Fetch>::decode(&buf[..len]), Ok(m.clone()));
            // The kind byte, then at most a CAN frame's 8 data bytes.
            assert!(
                len <= 1 + rae_core::wire::can::DATA_SIZE,
                "{m:?}: {len} bytes"
            );
            kinds.insert(buf[1] & 0x1f);
        }
    }
    // The slides' scenarios push, retry, trigger, see statuses, fail, pop and report outcomes.
    assert!(kinds.len() >= 10, "{kinds:?}");
}

#[test]
fn a_tiny_budget_drops_events_counts_and_marks_them_and_the_engine_acts_the_same() {
    let mut dropped = 0;
    for s in SCENARIOS {
        let plain = rae_host::run::fetch(s, MAX_TICKS);
        let budget = Budget {
            events: 1,
            bytes: 16,
        };
        let run = run_live::<24>(s.name, budget);
        // The trace never changes what the engine does. (The in-process run's log also
        // shows the scenario's own facts, which the host, not the engine, adds.)
        let engine_lines: String = plain
            .recorder
            .log()
            .lines()
            .filter(|l| !l.ends_with("(from the scenario)"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_eq!(run.own.log(), engine_lines, "{}", s.name);
        assert_eq!(run.outcomes, plain.outcomes, "{}", s.name);
        assert_eq!(&run.state, plain.rae.state(), "{}", s.name);
        // Each tick sends within the budget.
        for (f, _) in &run.flushes {
            assert!(
                f.events <= budget.events && f.bytes <= budget.bytes,
                "{f:?}"
            );
        }
        // The host learns how many were dropped, and where.
        dropped += run.live.dropped();
        assert_eq!(run.view.counts().lost, run.live.dropped(), "{}", s.name);
        let gaps = &run.view.history().gaps;
        assert_eq!(gaps.is_empty(), run.live.dropped() == 0, "{}", s.name);
        assert_eq!(
            gaps.iter().map(|g| g.events).sum::<u32>(),
            run.live.dropped(),
            "{}",
            s.name
        );
        let logged = run
            .view
            .history()
            .events
            .iter()
            .filter(|e| e.kind == rae_host::history::Kind::Gap)
            .count();
        assert_eq!(logged, gaps.len(), "{}", s.name);
    }
    assert!(dropped > 0);
}

/// A wire that refuses every send.
struct Refusing(u32);

impl Transport for Refusing {
    const MAX_MESSAGE: usize = 64;
    fn send(&mut self, _: &[u8]) -> Result<(), ErrorKind> {
        self.0 += 1;
        Err(ErrorKind::Busy)
    }
    fn receive(&mut self) -> Option<Result<&[u8], rae_core::wire::Dropped>> {
        None
    }
}

#[test]
fn the_engines_step_never_waits_for_the_wire() {
    // The step only writes the ring: the wire is written by the flush after it.
    let run = run_live::<24>(
        "sensor-failure",
        Budget {
            events: 1,
            bytes: 16,
        },
    );
    assert!(run.flushes.iter().all(|(_, untouched)| *untouched));
    // A wire that refuses everything: every event is dropped and counted, nothing waits.
    let s = &SCENARIOS[0];
    let plain = rae_host::run::fetch(s, MAX_TICKS);
    let mut rae = FetchRae::new(s.initial_state());
    let mut sim: Sim<'_, Fetch, FetchWorld> = Sim::new(s.world(), s.script()).unwrap();
    let mut own =
        Recording::with(Recorder::new().with_code_names(<FetchWorld as World<Fetch>>::code_name));
    let mut live = LiveTrace::<Fetch, 32>::new(Budget::UNLIMITED);
    let mut wire = Refusing(0);
    let start = sim.now();
    loop {
        let mut both = (&mut own, &mut live);
        both.tick(sim.now());
        rae.step(&mut sim, &mut both);
        let f = live.flush(&mut wire);
        // Nothing sent, nothing kept but the count of what was dropped, told next tick.
        assert_eq!(f.events, 0);
        assert!(f.waiting <= 1, "{f:?}");
        if (rae.is_idle() && sim.is_finished()) || sim.now() - start >= MAX_TICKS {
            break;
        }
        sim.tick();
    }
    assert_eq!(own.finish().0.log(), plain.recorder.log());
    // Every message put in the ring was offered to the wire once, and every one refused counted.
    assert_eq!(live.recorded(), wire.0 + u32::from(live.waiting()));
    assert!(live.dropped() >= wire.0);
    assert!(wire.0 > 0);
}

#[test]
fn the_html_page_of_a_live_view_marks_its_gaps() {
    let run = run_live::<24>(
        "sensor-failure",
        Budget {
            events: 1,
            bytes: 16,
        },
    );
    let gaps = run.view.history().gaps.len();
    let page = rae_host::live::page_of("live: sensor-failure", run.view);
    assert_eq!(page.matches(r#"<g class="gap">"#).count(), gaps);
    assert!(page.contains(r#"<li class="gap""#));
    // Kept for a look in a browser.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("pictures");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("live-gaps.html"), page).unwrap();
}

#[test]
fn the_live_monitor_draws_the_trees_an_engine_sends_over_tcp_and_writes_the_page() {
    use rae_host::connect::place::{Stream, Where};
    use std::io::Write as _;
    // The engine's end: the trace events of a run, framed as they left the engine, then a
    // hang-up.
    let s = SCENARIOS
        .iter()
        .find(|s| s.name == "sensor-failure")
        .unwrap();
    let mut rae = FetchRae::new(s.initial_state());
    let mut sim: Sim<'_, Fetch, FetchWorld> = Sim::new(s.world(), s.script()).unwrap();
    let mut own = Recording::with(Recorder::new());
    let mut live = LiveTrace::<Fetch, 512>::new(Budget::UNLIMITED);
    let mut engine: Serial<Pipe> = Serial::new(Pipe::default());
    loop {
        let mut both = (&mut own, &mut live);
        both.tick(sim.now());
        rae.step(&mut sim, &mut both);
        live.flush(&mut engine);
        if rae.is_idle() && sim.is_finished() {
            break;
        }
        sim.tick();
    }
    let bytes = std::mem::take(&mut engine.io().tx);
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let sender = std::thread::spawn(move || {
        let (mut socket, _) = listener.accept().unwrap();
        socket.write_all(&bytes).unwrap();
    });
    let page = std::env::temp_dir().join(format!("rae-live-{}.html", std::process::id()));
    let mut screen = Vec::new();
    let watched = rae_host::live::monitor(
        &Where::Frames(Stream::Tcp(addr)),
        std::time::Duration::from_secs(20),
        &Default::default(),
        &mut screen,
        true,
        Some(&page),
    )
    .unwrap();
    sender.join().unwrap();
    let own = own.finish().0;
    let screen = String::from_utf8(screen).unwrap();
    let html = std::fs::read_to_string(&page).unwrap();
    let _ = std::fs::remove_file(&page);
    assert_eq!(watched.counts.events, live.recorded());
    assert_eq!((watched.counts.lost, watched.counts.damaged), (0, 0));
    // The last redraw is the engine's own trees.
    let last = screen.rsplit("\x1b[H\x1b[2J").next().unwrap();
    assert!(last.contains(&own.tree()), "{last}");
    for line in own.tree().lines().take(3) {
        let label = line.trim_start_matches(['│', '├', '└', '─', ' ']);
        let label = label.split("  [").next().unwrap();
        assert!(html.contains(&rae_host::picture::escape(label)), "{label}");
    }
}

/// Two arms, one `concurrent!`: the branches on sub-stacks, one of them with a subtask.
#[rae_macros::domain]
mod cell {
    state! {
        type Arm = { left, right };
        type Part = { bolt, nut };
        holding(a: Arm) -> Option<Part> = nil;
    }
    action! {
        pick(a: Arm, p: Part);
        weld();
    }
    task! {
        assemble();
        get(a: Arm, p: Part);
    }
    method! {
        m_assemble() for assemble() {
            concurrent! {
                { get(left, bolt) }
                { pick(right, nut); holding(right) = nut }
            }
            weld()
        }
        m_get(a: Arm, p: Part) for get(a, p) {
            pick(a, p);
            holding(a) = p
        }
    }
}

/// The left arm picks in 3 ticks, the right one in 1.
struct Bench;

impl World<cell::Domain> for Bench {
    fn duration(&self, c: &cell::Command) -> u32 {
        match c {
            cell::Command::Pick { a, .. } if *a == cell::LEFT => 3,
            _ => 1,
        }
    }
    fn finish(
        &mut self,
        _: &cell::Command,
        _: &mut dyn FnMut(cell::Fact),
    ) -> Result<(), rae_core::Reason> {
        Ok(())
    }
}

#[test]
fn the_trees_of_concurrent_branches_are_the_engines_own_whether_they_succeed_or_fail() {
    use rae_core::acting::sim::Fault;
    let tasks = [(0, cell::Task::Assemble {})];
    let jam = [Fault {
        command: cell::Command::Pick {
            a: cell::RIGHT,
            p: cell::NUT,
        },
        occurrence: 1,
        reason: rae_core::Reason::Platform(4),
    }];
    for faults in [&[][..], &jam[..]] {
        let script = Script {
            faults,
            ..Script::tasks(&tasks)
        };
        let run: LiveRun<cell::Domain, 512> = run_in(
            Default::default(),
            Bench,
            script,
            &mut FirstApplicable,
            Budget::UNLIMITED,
        );
        assert!(run.own.log().contains("split into"));
        assert_same(&run, &format!("{} faults", faults.len()));
    }
}

#[test]
fn a_long_quiet_spell_is_crossed_by_a_tick_event_and_the_ticks_stay_the_engines() {
    use domains::fetch::{Task, C2, C3, R1};
    let s = SCENARIOS
        .iter()
        .find(|s| s.name == "known-position")
        .unwrap();
    // A second task long after the first is done: more ticks than the code byte says.
    let tasks = [
        (0, Task::Fetch { r: R1, c: C2 }),
        (90, Task::Fetch { r: R1, c: C3 }),
    ];
    let run: LiveRun<Fetch, 1024> = run_in(
        s.initial_state(),
        s.world(),
        Script::tasks(&tasks),
        &mut FirstApplicable,
        Budget::UNLIMITED,
    );
    let ticks: Vec<u32> = run
        .seen
        .iter()
        .filter_map(|(l, _)| match l.event {
            rae_core::wire::live::LiveEvent::Tick { now } => Some(now),
            _ => None,
        })
        .collect();
    assert!(ticks.contains(&90), "{ticks:?}");
    assert!(
        run.own.log().contains("[t=90] read fetch(r1, c3)"),
        "{}",
        run.own.log()
    );
    assert_same(&run, "two tasks 90 ticks apart");
}

#[test]
fn events_larger_than_a_ticks_byte_budget_are_dropped_and_the_rest_still_flows() {
    // 6 bytes a tick: a push (9 bytes) never fits, a status (6) does.
    let run = run_live::<256>(
        "sensor-failure",
        Budget {
            events: 8,
            bytes: 6,
        },
    );
    assert!(run.live.dropped() > 0);
    assert_eq!(run.view.counts().lost, run.live.dropped());
    assert!(run.seen.iter().all(|(_, n)| *n <= 6));
    assert!(run.seen.len() > 1);
}
