//! The door domain: four kinds of door, a process command that keeps the door's status up to
//! date, and doors that fail to crack, stick, or are opened by someone else.

use domains::door::sim::SCENARIOS;
use domains::door::*;

fn scenario(name: &str) -> &'static domains::door::sim::Scenario {
    SCENARIOS.iter().find(|s| s.name == name).unwrap()
}

#[test]
fn every_kind_of_door_opens_with_its_own_methods() {
    for (name, unlatch, throw) in [
        ("toward-left", "m1_unlatch", "m1_throw_wide"),
        ("toward-right", "m2_unlatch", "m1_throw_wide"),
        ("away", "m3_unlatch", "m2_throw_wide"),
        ("sliding", "m4_unlatch", "m3_throw_wide"),
    ] {
        let s = scenario(name);
        let report = rae_host::run::door(s);
        let lines = report.recorder.lines();
        assert!(
            lines
                .iter()
                .any(|l| l.contains(&format!("chose {unlatch}("))),
            "{name}"
        );
        assert!(
            lines.iter().any(|l| l.contains(&format!("chose {throw}("))),
            "{name}"
        );
        assert_eq!(report.outcomes, (1, 0), "{name}");
        assert_eq!(
            report.world.truth.door_status(s.door),
            Some(OPEN),
            "{name}: the door is really open"
        );
        assert_eq!(
            report.rae.state().door_status(s.door),
            Some(OPEN),
            "{name}: and the robot saw it"
        );
        assert_eq!(report.recorder.metrics.retries, 0, "{name}");
    }
}

#[test]
fn the_status_is_known_only_while_monitoring() {
    let report = rae_host::run::door(scenario("toward-left"));
    let lines = report.recorder.lines();
    let monitor = lines
        .iter()
        .position(|l| l.contains("trigger monitor_status"))
        .unwrap();
    let unlatch = lines
        .iter()
        .position(|l| l.contains("chose m1_unlatch"))
        .unwrap();
    assert!(
        monitor < unlatch,
        "the robot learns the door is closed before unlatching it"
    );
    assert!(lines.last().unwrap().contains("accomplished"));
    // The slides' m-opendoor ends the monitoring process.
    assert!(lines
        .iter()
        .any(|l| l.contains("trigger end_monitor_status(r1, toward_left)")));
}

#[test]
fn a_door_that_does_not_crack_fails_the_task() {
    let report = rae_host::run::door(scenario("no-crack"));
    let lines = report.recorder.lines();
    assert!(lines.contains(&"s0 m1_unlatch(r1, toward_left, hall, h1) failed: fail"));
    assert_eq!(
        lines.last().copied(),
        Some("s0 failed to accomplish opendoor(r1, toward_left)")
    );
    assert_eq!(report.world.truth.door_status(TOWARD_LEFT), Some(CLOSED));
}

#[test]
fn a_door_that_sticks_fails_when_thrown_wide() {
    let report = rae_host::run::door(scenario("sticks"));
    let lines = report.recorder.lines();
    assert!(
        lines
            .iter()
            .any(|l| l.contains("status #8 failure (door stuck)")),
        "{lines:?}"
    );
    assert_eq!(
        lines.last().copied(),
        Some("s0 failed to accomplish opendoor(r1, toward_right)")
    );
    assert_eq!(report.world.truth.door_status(TOWARD_RIGHT), Some(CRACKED));
}

#[test]
fn a_door_someone_else_opened_is_found_open_by_retry() {
    let report = rae_host::run::door(scenario("opened-by-someone"));
    let lines = report.recorder.lines();
    assert!(lines.contains(&"s0 Retry chose m0_opendoor(r1, toward_left) for opendoor(r1, toward_left); push at depth 0"));
    assert_eq!(
        lines.last().copied(),
        Some("s0 accomplished opendoor(r1, toward_left)")
    );
}
