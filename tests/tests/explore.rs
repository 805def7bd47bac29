//! The exhaustive search in small (`cargo run --release -p lab -- explore` runs it whole): every
//! placement of one fault (a frame lost, duplicated or delayed, a restart of either end) on
//! every fetch and door scenario, and of two on the smallest, over the real link, endpoint and
//! sessions, keeps the guarantees (exactly one outcome per task, no command carried out twice,
//! no hang); and a platform that forgets its ledger of open tasks when it restarts is caught.

use rae_host::faults::channel::{Placed, Point, Side};
use rae_host::faults::explore::{broken, explore, play, summary, Options, Searched};
use rae_host::faults::harness::{CanWire, SerialWire};
use rae_host::faults::{Cases, Wire};

fn search(cases: &Cases, k: usize, names: &[&str], ledger: bool) -> Vec<Searched> {
    let scenarios = (0..cases.len())
        .filter(|j| names.is_empty() || names.contains(&cases.name(*j)))
        .collect();
    let options = Options {
        k,
        wire: Wire::Serial,
        scenarios,
        ledger,
        threads: 2,
    };
    explore(cases, &options)
}

#[test]
fn every_placement_of_one_fault_on_every_scenario_keeps_the_guarantees() {
    let cases = lab::campaigns::cases();
    let searched = search(&cases, 1, &[], true);
    println!("{}", summary(1, &searched));
    assert_eq!(searched.len(), cases.len());
    for s in &searched {
        assert!(
            s.schedules > 20,
            "{}: {} schedules",
            s.scenario,
            s.schedules
        );
        assert!(
            s.states >= s.schedules / 2,
            "{}: {} states",
            s.scenario,
            s.states
        );
        assert_eq!(s.violations, 0, "{}: {:?}", s.scenario, s.first);
    }
}

#[test]
fn every_placement_of_two_faults_on_the_smallest_scenario_keeps_the_guarantees() {
    let cases = lab::campaigns::cases();
    let one = search(&cases, 1, &["unaddressed"], true);
    let two = search(&cases, 2, &["unaddressed"], true);
    assert!(
        two[0].schedules > 10 * one[0].schedules,
        "{} {}",
        two[0].schedules,
        one[0].schedules
    );
    assert_eq!(two[0].violations, 0, "{:?}", two[0].first);
}

#[test]
fn a_platform_that_forgets_its_open_tasks_when_it_restarts_is_caught() {
    let cases = lab::campaigns::cases();
    let searched = search(&cases, 1, &["found-later"], false);
    let s = &searched[0];
    assert!(s.violations > 0, "the broken platform went unnoticed");
    let v = &s.first[0];
    assert_eq!(v.why, "lost");
    assert!(
        v.schedule
            .iter()
            .any(|p| p.fault.name() == "restart platform"),
        "{:?}",
        v.schedule
    );
}

#[test]
fn a_task_sent_by_a_restarted_platform_before_it_knows_the_engine_runs_once_over_can() {
    // What `explore --k 2 --transport can` found: the platform restarts at once (3 after 2),
    // its first hello is lost, and the task it sends next, before it knows the engine's
    // number, carried tag(3, 0), which is tag(1, 2), the engine's session with the platform
    // before; on CAN no frame check binds the session, so the engine took it, and again once
    // renumbered: run twice, its outcome other than in-process, nothing reported.
    let s = domains::fetch::sim::SCENARIOS
        .iter()
        .find(|s| s.name == "found-later")
        .unwrap();
    let case =
        rae_host::faults::harness::Case::new(s.name, s.initial_state(), s.world(), s.script());
    let schedule = [(2, Placed::Restart(Side::Platform)), (4, Placed::Lose)];
    let (run, points) = play::<_, _, CanWire>(&case, &schedule);
    assert!(
        matches!(points[2], (0, Point::Tick { .. })),
        "{:?}",
        points[2]
    );
    assert_eq!(
        points[4],
        (1, Point::Send(Side::Platform)),
        "the new platform's hello"
    );
    assert_eq!(broken(&run), None, "{run:?}");
}

#[test]
fn a_same_number_restart_then_an_old_hello_then_a_lost_hello_still_reopens_the_session() {
    // What `explore --k 3` found on known-position (sensor-failure and goal-told have the
    // like): the engine (1) restarts under its old number at tick 3; the platform's (2) first
    // hello of the old session, hello(2, none), reaches the new engine, which takes 2 as its
    // peer and answers hello(1, 2); its own hello(1, none), which would have told the platform
    // of the restart (`Greeting::lost`), is lost. A sequenced frame of the old session (its tag
    // is the same: the same two numbers) then confirms the new engine, which so stops saying
    // hello, and acknowledges `next 0` for ever while the platform's window starts further on:
    // the window never moves, and the platform loses the engine at the liveness bound (the host
    // gave the run up). Now the new engine's hellos name no peer until the platform's hello
    // names it, and no frame of the old session confirms it (`Session::until_named`): its
    // answer tells the platform it restarted. Where the numbering still disagrees, the ends
    // see it (`Session::astray`) and the engine opens a new session.
    let s = domains::fetch::sim::SCENARIOS
        .iter()
        .find(|s| s.name == "known-position")
        .unwrap();
    let case =
        rae_host::faults::harness::Case::new(s.name, s.initial_state(), s.world(), s.script());
    // The points are found by what they are (the handshake decides how many come before).
    let point = |placed: &[(u32, Placed)], hit: &dyn Fn(&(u32, Point)) -> bool| {
        let (_, points) = play::<_, _, SerialWire>(&case, placed);
        points.iter().position(hit).expect("no such point") as u32
    };
    let restart = point(&[], &|p| matches!(p, (3, Point::Tick { .. })));
    let mut schedule = vec![(restart, Placed::RestartSame)];
    let stale = point(
        &schedule,
        &|p| matches!(p, (4, Point::Tick { stale, .. }) if stale[0]),
    );
    let old_hello = Placed::Stale {
        to: Side::Engine,
        first: true,
    };
    schedule.push((stale, old_hello));
    let hello = point(&schedule, &|p| *p == (4, Point::Send(Side::Engine)));
    schedule.push((hello, Placed::Lose));
    let (run, points) = play::<_, _, SerialWire>(&case, &schedule);
    assert!(
        points.len() > hello as usize,
        "{schedule:?} met only {} points",
        points.len()
    );
    assert_eq!(broken(&run), None, "{run:?}");
}
