//! The slides' RAE examples on the fetch domain, replayed step by step.

use domains::fetch::sim::{
    FetchWorld, EMERGENCY, FOUND_LATER, KNOWN_POSITION, SENSOR_FAILURE, UNADDRESSED,
};
use domains::fetch::{Domain as Fetch, *};
use rae_core::acting::sim::Sim;
use rae_core::{Rae, StackId};
use rae_host::render::Recorder;

/// One stack as the slides write it: `(τ, m, waiting?, |tried|)`, top first.
fn stack(rae: &Rae<Fetch, 4, 16>, id: u16) -> Vec<String> {
    rae.entries(StackId(id))
        .map(|e| {
            let task = rae_core::Coroutine::<Fetch>::task(e.method);
            let waiting = if e.waiting.is_some() { "command" } else { "-" };
            format!("({task}, {}, {waiting}, {})", e.method, e.tried.len())
        })
        .collect()
}

#[test]
fn sensor_failure_reproduces_the_slides_step_by_step() {
    let s = &SENSOR_FAILURE;
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(s.initial_state());
    let mut sim: Sim<'_, Fetch, FetchWorld> = Sim::new(s.world(), s.script()).unwrap();
    let mut rec = Recorder::new().with_code_names(domains::fetch::sim::reason::name);

    // RAE reads fetch(r1,c2), Candidates = {m-fetch(r1,c2)}; Progress¹: i1 = search(r1,c2),
    // Candidates = {m-search(r1,c2)}, pushed.
    rae.step(&mut sim, &mut rec);
    assert_eq!(
        stack(&rae, 0),
        [
            "(search(r1, c2), m_search(r1, c2), -, 0)",
            "(fetch(r1, c2), m_fetch(r1, c2), -, 0)"
        ]
    );
    assert_eq!(
        rec.lines(),
        [
            "read fetch(r1, c2)",
            "s0 chose m_fetch(r1, c2) for fetch(r1, c2); push at depth 0",
            "s0 chose m_search(r1, c2) for search(r1, c2); push at depth 1",
        ]
    );

    // Progress²: ∃ l view(l) = F binds l = loc1; trigger move-to(r1, loc1).
    sim.tick();
    rae.step(&mut sim, &mut rec);
    assert_eq!(
        stack(&rae, 0)[0],
        "(search(r1, c2), m_search(r1, c2), command, 0)"
    );
    assert_eq!(
        rec.lines().last().copied(),
        Some("s0 trigger move_to(r1, loc1) #0")
    );

    // Progress³: status(m[i2]) = running; return.
    sim.tick();
    rae.step(&mut sim, &mut rec);
    assert_eq!(rec.lines().last().copied(), Some("s0 status #0 running"));

    // Progress⁴: status done; i3: trigger perceive(loc1).
    sim.tick();
    rae.step(&mut sim, &mut rec);
    assert_eq!(
        rae.state().loc(R1),
        Some(LOC1),
        "the platform reported where r1 is"
    );
    let n = rec.lines().len();
    assert_eq!(
        rec.lines()[n - 2..],
        ["s0 status #0 done", "s0 trigger perceive(loc1) #1"]
    );

    // Progress⁵: status failure (sensor failure); Retry: tried = {m-search}, no candidate left;
    // Retry: tried = {m-fetch}, none left; "failed to accomplish fetch(r1,c2)"; agenda empty.
    sim.tick();
    rae.step(&mut sim, &mut rec);
    let n = rec.lines().len();
    assert_eq!(
        rec.lines()[n - 4..],
        [
            "s0 status #1 failure (sensor fault)",
            "s0 Retry: pop m_search(r1, c2) of search(r1, c2), tried 1",
            "s0 Retry: pop m_fetch(r1, c2) of fetch(r1, c2), tried 1",
            "s0 failed to accomplish fetch(r1, c2)",
        ]
    );
    assert!(rae.is_idle());
    assert_eq!(sim.outcomes(), (0, 1));
    assert_eq!(rae.commands_in_flight(), 0);
}

#[test]
fn container_found_at_a_later_location_is_taken() {
    let report = rae_host::run::fetch(&FOUND_LATER, 100);
    let lines = report.recorder.lines();
    let perceived: Vec<&str> = lines
        .iter()
        .copied()
        .filter(|l| l.contains("trigger perceive"))
        .collect();
    assert_eq!(
        perceived,
        [
            "s0 trigger perceive(loc1) #1",
            "s0 trigger perceive(loc2) #3",
            "s0 trigger perceive(loc3) #5"
        ]
    );
    assert!(lines.contains(&"s0 trigger take(r1, c2, loc3) #6"));
    assert_eq!(lines.last().copied(), Some("s0 accomplished fetch(r1, c2)"));
    assert_eq!(report.outcomes, (1, 0));
    assert_eq!(
        report.world.truth.pos(C2),
        Some(R1),
        "c2 is really on the robot"
    );
    assert_eq!(
        report.rae.state().load(R1),
        Some(C2),
        "and the actor knows it"
    );
}

#[test]
fn known_position_goes_straight_to_the_container() {
    let report = rae_host::run::fetch(&KNOWN_POSITION, 100);
    let triggered: Vec<&str> = report
        .recorder
        .lines()
        .into_iter()
        .filter(|l| l.contains("trigger"))
        .collect();
    assert_eq!(
        triggered,
        [
            "s0 trigger move_to(r1, loc2) #0",
            "s0 trigger take(r1, c1, loc2) #1"
        ]
    );
    assert_eq!(report.outcomes, (1, 0));
}

#[test]
fn emergency_and_fetch_progress_side_by_side_on_the_agenda() {
    let s = &EMERGENCY;
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(s.initial_state());
    let mut sim: Sim<'_, Fetch, FetchWorld> = Sim::new(s.world(), s.script()).unwrap();
    let mut rec = Recorder::new();
    let mut most = 0;
    for _ in 0..100 {
        rae.step(&mut sim, &mut rec);
        most = most.max(rae.agenda_len());
        if rae.is_idle() && sim.is_finished() {
            break;
        }
        sim.tick();
    }
    assert_eq!(most, 2, "the event got its own stack beside the task's");
    let lines = rec.lines();
    let read = lines
        .iter()
        .position(|l| *l == "read emergency(loc4, 7)")
        .unwrap();
    let s1_first = lines.iter().position(|l| l.starts_with("s1 ")).unwrap();
    let s0_after = lines
        .iter()
        .skip(s1_first)
        .position(|l| l.starts_with("s0 "))
        .unwrap();
    let s1_done = lines
        .iter()
        .position(|l| *l == "s1 accomplished emergency(loc4, 7)")
        .unwrap();
    let s0_done = lines
        .iter()
        .position(|l| *l == "s0 accomplished fetch(r1, c2)")
        .unwrap();
    assert!(
        read < s1_first && s0_after > 0,
        "s0 kept progressing after s1 started"
    );
    assert!(
        lines[s1_first..s1_done]
            .iter()
            .any(|l| l.starts_with("s0 ")),
        "the stacks interleave"
    );
    assert!(s1_done < s0_done);
    assert!(lines.contains(&"s1 assign emergency_handling(r1) = true"));
    assert_eq!(rae.state().emergency_handling(R1), Some(true));
    assert_eq!(sim.outcomes(), (2, 0));
}

#[test]
fn a_task_no_method_serves_fails_to_be_addressed() {
    let report = rae_host::run::fetch(&UNADDRESSED, 10);
    assert_eq!(
        report.recorder.lines(),
        ["read search(r1, c1)", "failed to address search(r1, c1)"]
    );
    assert_eq!(report.outcomes, (0, 1));
    assert!(report.rae.is_idle());
}

#[test]
fn the_refinement_tree_shows_the_failed_search() {
    let report = rae_host::run::fetch(&SENSOR_FAILURE, 100);
    assert_eq!(
        report.recorder.tree(),
        "fetch(r1, c2)  [failed to accomplish]\n\
         └─ m_fetch(r1, c2)  [failed]\n   \
            └─ search(r1, c2)\n      \
               └─ m_search(r1, c2)  [failed]\n         \
                  ├─ move_to(r1, loc1)  [done]\n         \
                  └─ perceive(loc1)  [failure (sensor fault)]\n"
    );
}
