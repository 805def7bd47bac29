//! The CLI a user's crate gets in one call ([`rae_host::Cli`]), here with the door domain as
//! the user's (and fetch beside it): every command parses, the scenarios act, the campaigns
//! run over the registered domain, and `platform` plays a door scenario for a door engine
//! over TCP, while a fetch engine's hello fails the run.

use domains::door::sim::DoorWorld;
use domains::door::Domain as Door;
use domains::fetch::Domain as Fetch;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::WireDomain;
use rae_host::connect::place::{Stream, Where};
use rae_host::connect::port::Options;
use rae_host::live::LiveView;
use rae_host::remote::{self, StdIo, WallClock};
use rae_host::scenario::{self, Scenario};
use rae_host::Cli;
use std::net::{TcpListener, TcpStream};

fn doors() -> Vec<Scenario<Door, DoorWorld>> {
    domains::door::sim::SCENARIOS
        .iter()
        .map(scenario::door)
        .collect()
}

fn believed(xi: &domains::door::State) -> DoorWorld {
    let mut world = DoorWorld::new(None);
    world.truth = xi.clone();
    world
}

/// A CLI of the door domain alone, as a user's would be.
fn cli() -> Cli {
    Cli::new("doors").domain("door", doors(), believed)
}

/// One with fetch too.
fn two() -> Cli {
    let fetch = domains::fetch::sim::SCENARIOS
        .iter()
        .map(|s| scenario::fetch(s))
        .collect();
    cli().domain("fetch", fetch, |xi| {
        let mut w = domains::fetch::sim::FetchWorld::new(&[]);
        w.truth = xi.clone();
        w
    })
}

#[test]
fn run_strict_exits_1_when_a_task_fails_or_stays_open_and_0_when_all_are_accomplished() {
    let run = |args: &[&str]| two().status_from(["doors", "run"].iter().chain(args));
    // The slides' trace: fetch fails after the sensor failure; known-position accomplishes.
    assert_eq!(
        run(&["sensor-failure"]),
        0,
        "without --strict, a run is a show"
    );
    assert_eq!(run(&["--strict", "sensor-failure"]), 1);
    assert_eq!(run(&["--strict", "known-position"]), 0);
    // Stopped before its end: the task has no outcome yet.
    assert_eq!(run(&["--strict", "--ticks", "1", "known-position"]), 1);
}

#[test]
fn the_command_line_is_consistent_and_lists_every_command() {
    let mut command = two().command();
    command.clone().debug_assert();
    let help = command.render_long_help().to_string();
    for c in [
        "run", "plan", "list", "bounds", "upom", "hostile", "faults", "platform", "monitor", "live",
    ] {
        assert!(help.contains(&format!("\n  {c} ")), "{c} missing:\n{help}");
    }
}

#[test]
fn a_typo_in_a_scenario_is_a_usage_error() {
    assert_eq!(cli().status_from(["doors", "run", "toward-lef"]), 2);
    assert_eq!(cli().status_from(["doors", "run", "toward-left"]), 0);
    assert_eq!(
        cli().status_from(["doors", "bounds", "--domain", "fetch"]),
        2
    );
}

#[test]
fn the_campaigns_run_over_the_users_domain() {
    let cli = two();
    assert_eq!(
        cli.status_from(["doors", "hostile", "--runs", "20", "--domain", "door"]),
        0
    );
    let faults = [
        "doors", "faults", "--runs", "8", "--p", "0.01", "--fault", "drop", "--domain", "door",
    ];
    assert_eq!(cli.status_from(faults), 0);
}

#[test]
fn pictures_are_written_for_the_runs() {
    let dir = std::env::temp_dir().join(format!("rae-tools-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (html, svg) = (dir.join("d.html"), dir.join("d.svg"));
    let args = [
        "doors".into(),
        "run".into(),
        "toward-left".into(),
        "--html".into(),
        html.clone().into_os_string(),
        "--svg".into(),
        svg.clone().into_os_string(),
    ];
    assert_eq!(cli().status_from(args), 0);
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.contains("door / toward-left"), "the run's title");
    let trees = std::fs::read_to_string(&svg).unwrap();
    assert!(
        trees.contains("<svg") && trees.contains("toward_left"),
        "the run's trees"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An engine of domain `D` in lockstep on a thread, listening on a loopback port.
fn engine<D: WireDomain + Send + 'static>() -> (String, std::thread::JoinHandle<u32>)
where
    D::State: Default,
{
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let addr = listener.local_addr().unwrap().to_string();
    let thread = std::thread::spawn(move || {
        let (stream, _) = listener.accept().expect("the host connects");
        let mut rae: rae_core::Rae<D, 4, 16> =
            rae_core::Rae::with_default_timeout(Default::default(), 50);
        let mut link: Link<D, _, 32> = Link::new(serial(stream));
        link.run_lockstep(&mut rae, &mut ())
    });
    (addr, thread)
}

fn serial(stream: TcpStream) -> Serial<StdIo<TcpStream>, 64> {
    stream.set_nodelay(true).unwrap();
    stream.set_nonblocking(true).unwrap();
    Serial::new(StdIo::new(stream))
}

#[test]
fn platform_plays_a_door_scenario_for_a_door_engine_over_tcp() {
    let (addr, thread) = engine::<Door>();
    let status = two().status_from(["doors", "platform", "--tcp", &addr, "toward-left"]);
    assert_eq!(status, 0, "the wire was the in-process run's");
    assert!(thread.join().expect("the engine ends") > 0);
}

#[test]
fn platform_fails_for_an_engine_of_another_domain() {
    let (addr, _thread) = engine::<Fetch>();
    let status = cli().status_from(["doors", "platform", "--tcp", &addr, "toward-left"]);
    assert_eq!(status, 1, "a fetch engine's hello is refused");
}

/// An engine of domain `D` running free on the wall clock on a thread, listening on a loopback
/// port, its events sent as live trace messages beside the link's own (as a board built with
/// the `live` feature does); the engine's own trees come back when it ends.
fn live_engine<D: WireDomain + Send + 'static>() -> (String, std::thread::JoinHandle<String>)
where
    D::State: Default,
{
    use rae_core::wire::live::{Budget, LiveTrace};
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let addr = listener.local_addr().unwrap().to_string();
    let thread = std::thread::spawn(move || {
        let (stream, _) = listener.accept().expect("the host connects");
        let mut rae: rae_core::Rae<D, 4, 16> =
            rae_core::Rae::with_default_timeout(Default::default(), 50);
        let mut link: Link<D, _, 32> = Link::new(serial(stream))
            .with_retransmit(2)
            .with_silence(200);
        // A small ring and a board's budget a tick: what is left at the end goes out after it.
        let mut live = LiveTrace::<D, 256>::new(Budget {
            events: 8,
            bytes: 80,
        });
        let mut own = rae_host::history::Recording::new();
        link.run_live(&mut rae, &mut live, &mut own, &mut WallClock::new());
        assert_eq!(live.dropped(), 0, "the ring held every event");
        own.finish().0.tree()
    });
    (addr, thread)
}

#[test]
fn platform_live_plays_the_scenario_and_draws_the_trees_from_the_same_connection() {
    let s = &doors()[0];
    let (addr, engine) = live_engine::<Door>();
    let mut view = LiveView::<Door>::new(Default::default());
    let mut draws = 0;
    let place = Where::Frames(Stream::Tcp(addr));
    let every = std::time::Duration::from_millis(20);
    let report = rae_host::live::platform_live_for(
        &place,
        s,
        &Options::default(),
        true,
        &mut view,
        every,
        &mut |_| draws += 1,
    )
    .expect("the platform plays the scenario to its end");
    let engines_own = engine.join().expect("the engine ends");
    // The platform's outcomes and commands are the in-process run's...
    let local = s.act(&mut rae_core::FirstApplicable, rae_host::tools::MAX_TICKS);
    let wire = remote::wire_lines(local.recorder.stamped());
    assert!(
        remote::same_actions(&report.lines, &wire, &s.script),
        "{:?} against {wire:?}",
        report.lines
    );
    // ...and the view, fed by the same connection, has every event and the engine's trees,
    // which are the in-process run's.
    let c = view.counts();
    assert!(c.events > 0, "no trace event came");
    assert_eq!((c.lost, c.damaged, c.unplaced), (0, 0, 0));
    assert!(!engines_own.is_empty());
    assert_eq!(view.recorder().tree(), engines_own);
    assert_eq!(view.recorder().tree(), local.recorder.tree());
    assert!(draws >= 1, "drawn at least at the end");
}

#[test]
fn the_clis_platform_live_writes_the_trees_it_drew_as_a_page() {
    let (addr, engine) = live_engine::<Door>();
    let dir = std::env::temp_dir().join(format!("rae-platform-live-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let page = dir.join("live.html");
    let args = [
        "doors",
        "platform",
        "--free",
        "--live",
        "--html",
        page.to_str().unwrap(),
        "--tcp",
        &addr,
        "toward-left",
    ];
    assert_eq!(
        two().status_from(args),
        0,
        "the wire was the in-process run's"
    );
    let engines_own = engine.join().expect("the engine ends");
    let html = std::fs::read_to_string(&page).expect("the page was written");
    // The page holds the run rebuilt from the trace: the engine's method names are in it.
    let method = engines_own
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| w.starts_with("m_"))
        .expect("a method in the engine's trees");
    assert!(html.contains(method), "{method} not in the page");
    // `--html` without `--live` is a usage error.
    let alone = [
        "doors",
        "platform",
        "--html",
        "x.html",
        "--tcp",
        &addr,
        "toward-left",
    ];
    assert_eq!(cli().status_from(alone), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_cut_off_by_its_tick_limit_says_what_each_open_stack_waits_for() {
    let s = &doors()[0];
    let cut = s.act(&mut rae_core::FirstApplicable, 2);
    let told = cut.limit_reached(2, s.name);
    let open = cut.rae.agenda_len();
    assert!(open > 0, "still acting after 2 ticks");
    assert!(
        told.starts_with("-- the tick limit (2) was reached with ")
            && told
                .lines()
                .next()
                .unwrap()
                .contains(&format!(" {open} stack")),
        "{told}"
    );
    // A line per open stack, naming its number and what it waits for.
    let lines: Vec<&str> = told.lines().skip(1).collect();
    assert_eq!(lines.len(), open, "{told}");
    for (line, id) in lines.iter().zip(cut.rae.stacks()) {
        assert!(line.trim_start().starts_with(&format!("{id} ")), "{line}");
        assert!(
            line.contains(" waits ") || line.contains(" is suspended"),
            "{line}"
        );
    }
    // Given the ticks it needs, the same run says nothing of a limit.
    let whole = s.act(&mut rae_core::FirstApplicable, rae_host::tools::MAX_TICKS);
    assert!(whole.rae.is_idle());
    assert_eq!(whole.limit_reached(rae_host::tools::MAX_TICKS, s.name), "");
    assert_eq!(cli().status_from(["doors", "run", "--ticks", "2"]), 0);
}

#[test]
fn upom_compares_every_chooser_on_the_users_scenarios() {
    let table = rae_host::upom::scenario_table("door", &doors(), 1);
    let rows: Vec<&str> = table.lines().skip(2).collect();
    assert_eq!(rows.len(), rae_host::upom::CHOOSERS.len(), "{table}");
    for (row, name) in rows.iter().zip(rae_host::upom::CHOOSERS) {
        assert!(row.starts_with(name), "{table}");
        // The authors' success ratio: a share of the tasks.
        let success: f64 = row[18..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!((0.0..=1.0).contains(&success), "{row}");
    }
    assert_eq!(cli().status_from(["doors", "upom", "--seeds", "1"]), 0);
}

#[test]
fn run_strict_fails_no_more_runs_where_beliefs_and_the_world_agree() {
    // Some door and fetch scenarios fail on purpose (a door that sticks); none parts from its
    // world (what the engine does not know at the start is sensed: `door_status`, `pos`), so
    // letting beliefs part changes nothing. Without `--strict` that is a usage error.
    let strict = two().status_from(["doors", "run", "--strict"]);
    assert_eq!(
        two().status_from(["doors", "run", "--strict", "--beliefs-may-part"]),
        strict
    );
    assert_eq!(two().status_from(["doors", "run", "--beliefs-may-part"]), 2);
}
