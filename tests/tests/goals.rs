//! Goals: `achieve(condition)` with the monitoring semantics of the slides, in RAE and SeRPE.

use domains::fetch::sim::{GOAL_SEARCH, GOAL_TOLD, GOAL_UNREACHED, KNOWN_POSITION};
use rae_core::plan::{PlanOutcome, Serpe};
use rae_core::Domain as _;

#[test]
fn the_search_for_a_goal_stops_as_soon_as_the_goal_holds() {
    let report = rae_host::run::fetch(&GOAL_SEARCH, 100);
    let lines = report.recorder.lines();
    let reached = lines
        .iter()
        .position(|l| *l == "s0 goal known(c2) holds: accomplished")
        .expect("the goal is reached");
    assert!(
        !lines
            .iter()
            .any(|l| l.contains("loc3") || l.contains("loc4")),
        "no location after loc2 is visited"
    );
    assert_eq!(lines[reached + 1], "s0 trigger take(r1, c2, loc2) #4");
    assert_eq!(
        lines.last().copied(),
        Some("s0 accomplished fetch_by_goal(r1, c2)")
    );
}

#[test]
fn the_command_that_reached_a_goal_shows_its_end() {
    // perceive(loc2)'s end comes with the fact that makes the goal hold: the engine reads both
    // in one step, and the command's end is traced before the goal's (not dropped with it).
    let report = rae_host::run::fetch(&GOAL_SEARCH, 100);
    let lines = report.recorder.lines();
    let reached = lines
        .iter()
        .position(|l| *l == "s0 goal known(c2) holds: accomplished")
        .expect("the goal is reached");
    assert_eq!(lines[reached - 1], "s0 status #3 done");
    assert!(report.recorder.tree().contains("perceive(loc2)  [done]"));
}

#[test]
fn every_command_triggered_ends_in_the_trace() {
    for scenario in domains::fetch::sim::SCENARIOS {
        let report = rae_host::run::fetch(scenario, 200);
        let lines = report.recorder.lines();
        for line in &lines {
            // A trigger that the platform refused ("trigger c failed: ...") has no id.
            let id = line
                .split_once(" trigger ")
                .and_then(|(_, c)| c.rsplit_once(' '))
                .map(|(_, id)| id)
                .filter(|id| id.starts_with('#'));
            let Some(id) = id else {
                continue;
            };
            let status = format!(" status {id} ");
            let ended = lines.iter().any(|l| {
                l.ends_with(&format!(" cancel {id}"))
                    || (l.contains(&status) && !l.ends_with(" running"))
            });
            assert!(ended, "{}: {id} has no end in {lines:#?}", scenario.name);
        }
    }
}

#[test]
fn an_exogenous_fact_ends_the_search_and_cancels_its_move() {
    let report = rae_host::run::fetch(&GOAL_TOLD, 100);
    let lines = report.recorder.lines();
    assert_eq!(
        &lines[3..8],
        [
            "s0 trigger move_to(r1, loc1) #0",
            // The scenario's own fact is in the log (a sensor's reports are not), so a reader
            // sees what ended the search.
            "fact pos(c2) = loc4 (from the scenario)",
            "s0 cancel #0",
            "s0 goal known(c2) holds: accomplished",
            "s0 trigger move_to(r1, loc4) #1",
        ]
    );
    assert!(!lines.iter().any(|l| l.contains("perceive")));
    // A command still running when its goal holds is stopped, and the tree says so.
    assert!(report
        .recorder
        .tree()
        .contains("move_to(r1, loc1)  [cancelled]"));
    assert_eq!(
        lines.last().copied(),
        Some("s0 accomplished fetch_by_goal(r1, c2)")
    );
    assert_eq!(
        report.rae.counters().unknown_statuses,
        0,
        "the cancelled command sent no status"
    );
}

#[test]
fn a_method_that_ends_without_its_goal_fails_and_retry_follows() {
    let report = rae_host::run::fetch(&GOAL_UNREACHED, 100);
    let lines = report.recorder.lines();
    let n = lines.len();
    assert_eq!(
        lines[n - 4..],
        [
            "s0 m_find_where(r1, c2) failed: the body ended and the goal does not hold",
            "s0 Retry: pop m_find_where(r1, c2) of known(c2), tried 1",
            "s0 Retry: pop m_fetch_by_goal(r1, c2) of fetch_by_goal(r1, c2), tried 1",
            "s0 failed to accomplish fetch_by_goal(r1, c2)",
        ]
    );
}

#[test]
fn a_goal_that_holds_before_its_body_starts_succeeds_at_once() {
    use domains::fetch::*;
    // With pos(c1) known, achieve(known(c1)) pushes nothing.
    let mut s = KNOWN_POSITION;
    s.tasks = &[(0, Task::FetchByGoal { r: R1, c: C1 })];
    let report = rae_host::run::fetch(&s, 100);
    let lines = report.recorder.lines();
    assert_eq!(lines[2], "s0 goal known(c1) holds: accomplished");
    assert!(!lines.iter().any(|l| l.contains("m_find_where")));
    assert_eq!(
        lines.last().copied(),
        Some("s0 accomplished fetch_by_goal(r1, c1)")
    );
    // An external goal that holds is accomplished when it is read.
    let mut g = KNOWN_POSITION;
    g.tasks = &[(0, Task::Known { c: C1 })];
    assert_eq!(
        rae_host::run::fetch(&g, 10).recorder.lines(),
        ["read known(c1)", "accomplished known(c1)"]
    );
    assert!(Domain::holds(
        &Task::Known { c: C1 },
        &KNOWN_POSITION.initial_state()
    ));
    assert!(!Domain::holds(
        &Task::Known { c: C2 },
        &KNOWN_POSITION.initial_state()
    ));
}

#[rae_macros::domain]
mod lamp {
    state! {
        /// Lamps.
        type Lamp = { l1 };
        /// Brightness of `l`.
        level(l: Lamp) -> u8 in 0..=3 = 0;
    }
    action! {
        /// One step brighter.
        brighter(l: Lamp) pre: level(l) < 3 eff { level(l) = level(l) + 1; }
    }
    goal! {
        /// `l` is at least at level 2.
        bright(l: Lamp) = level(l) >= 2;
        /// `l` is at level 4, which no lamp reaches.
        blinding(l: Lamp) = level(l) > 3;
    }
    method! {
        /// Brighten three times; the goal's monitoring stops it after two.
        m_bright(l: Lamp) for bright(l) { brighter(l); brighter(l); brighter(l) }
        /// Brighten three times, in vain.
        m_blinding(l: Lamp) for blinding(l) { brighter(l); brighter(l); brighter(l) }
    }
}

#[test]
fn serpe_returns_early_when_the_goal_holds_and_fails_when_the_body_ends_without_it() {
    use lamp::*;
    let mut serpe: Serpe<lamp::Domain, 4, 8> = Serpe::new();
    assert_eq!(
        serpe.run(&Task::Bright { l: L1 }, &State::default(), &[], 100),
        PlanOutcome::Found
    );
    let plan: Vec<String> = serpe.plan().iter().map(|c| c.to_string()).collect();
    assert_eq!(
        plan,
        ["brighter(l1)", "brighter(l1)"],
        "the third step is never planned"
    );
    assert_eq!(
        serpe.run(&Task::Blinding { l: L1 }, &State::default(), &[], 100),
        PlanOutcome::NoPlan
    );
    let mut lit = State::default();
    lit.apply(&Fact::Level { l: L1, value: 2 }).unwrap();
    assert_eq!(
        serpe.run(&Task::Bright { l: L1 }, &lit, &[], 100),
        PlanOutcome::Found
    );
    assert!(serpe.plan().is_empty());
}

#[test]
fn rae_monitors_an_external_goal_while_its_body_runs() {
    use lamp::*;
    use rae_core::acting::sim::{ModelWorld, Script, Sim};
    // bright(l1) is read as a stack of its own: its bottom entry is a goal, watched from the
    // first step, so the body's third brighter(l1) is never triggered.
    let tasks = [(0, Task::Bright { l: L1 })];
    let mut world: Sim<'_, lamp::Domain, ModelWorld<lamp::Domain>> =
        Sim::new(ModelWorld::new(State::default()), Script::tasks(&tasks)).unwrap();
    let mut rae: rae_core::Rae<lamp::Domain, 2, 4> = rae_core::Rae::new(State::default());
    world.run(&mut rae, &mut (), 50);
    assert_eq!(world.outcomes(), (1, 0));
    assert_eq!(world.world().truth.level(L1), Some(2));
    assert_eq!(rae.state().level(L1), Some(2));
}
