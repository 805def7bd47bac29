//! Where the engine's beliefs and a simulated world part (`rae_host::run::diverge`): a note at
//! the start for what the scenario did not tell the engine, after a command whose report left
//! a variable other than its model says, and after a told fact the world did not take; none
//! where the two agree, for a variable a command senses, or on the sensing domains' problems.

use rae_core::acting::sim::{ModelWorld, Script, World};
use rae_core::{FirstApplicable, Reason};

#[rae_macros::domain]
mod yard {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Places.
        type Place = { l1, l2 };
        /// Where robot `r` is.
        loc(r: Robot) -> Place = l1;
        /// Whether something lies at `l`: the camera's to tell.
        seen(l: Place) -> bool = false;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Place) pre: true eff { loc(r) = l; }
        /// Look at `l`.
        look(l: Place) senses: seen;
    }
    task! {
        /// Bring `r` to `l`.
        go(r: Robot, l: Place);
    }
    method! {
        /// Move there.
        m_go(r: Robot, l: Place) for go(r, l) { move_to(r, l) }
    }
}

use yard::*;

/// A world whose commands change nothing and report nothing, and which ignores told facts.
#[derive(Clone)]
struct Deaf(State);

impl World<Domain> for Deaf {
    fn finish(&mut self, _: &Command, _: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        Ok(())
    }

    fn truth(&self) -> Option<&State> {
        Some(&self.0)
    }
}

const GO: &[(u32, Task)] = &[(0, Task::Go { r: R1, l: L2 })];
const TOLD: &[(u32, Fact)] = &[(1, Fact::Loc { r: R1, value: L2 })];

fn notes<W: World<Domain> + Clone>(
    xi: State,
    world: W,
    script: Script<'_, Domain>,
) -> (u32, Vec<String>) {
    let report = rae_host::run::act(xi, world, script, &mut FirstApplicable, 50);
    let lines = report
        .recorder
        .lines()
        .iter()
        .filter(|l| l.starts_with("note:"))
        .map(|l| l.to_string())
        .collect();
    (report.divergences, lines)
}

#[test]
fn a_world_that_agrees_gives_no_note() {
    let (n, lines) = notes(
        State::default(),
        ModelWorld::new(State::default()),
        Script::tasks(GO),
    );
    assert_eq!((n, lines.len()), (0, 0), "{lines:?}");
}

#[test]
fn what_the_scenario_did_not_tell_is_noted_at_the_start_and_a_sensed_variable_is_not() {
    let mut truth = State::default();
    truth.apply(&Fact::Loc { r: R1, value: L2 }).unwrap();
    truth.apply(&Fact::Seen { l: L2, value: true }).unwrap();
    let (n, lines) = notes(State::default(), ModelWorld::new(truth), Script::tasks(&[]));
    assert_eq!(n, 1, "{lines:?}");
    assert!(
        lines[0].starts_with(
            "note: at the start the engine believed loc(r1) = l1, the world has loc(r1) = l2"
        ),
        "{lines:?}"
    );
}

#[test]
fn a_command_whose_report_leaves_its_model_unmet_is_noted() {
    let (n, lines) = notes(State::default(), Deaf(State::default()), Script::tasks(GO));
    assert_eq!(n, 1, "{lines:?}");
    assert!(
        lines[0].starts_with("note: move_to(r1, l2) ended and its model said loc(r1) = l2; the platform reported otherwise: believed loc(r1) = l1, the world has loc(r1) = l1"),
        "{lines:?}"
    );
}

#[test]
fn a_told_fact_the_world_ignores_is_noted() {
    let script = Script {
        facts: TOLD,
        ..Script::tasks(&[])
    };
    let (n, lines) = notes(State::default(), Deaf(State::default()), script);
    assert_eq!(n, 1, "{lines:?}");
    assert!(
        lines[0].starts_with(
            "note: the fact loc(r1) = l2 was told and believed, the world has loc(r1) = l1"
        ),
        "{lines:?}"
    );
    // The world that takes it (ModelWorld's `exogenous`) is quiet.
    let script = Script {
        facts: TOLD,
        ..Script::tasks(&[])
    };
    let (n, lines) = notes(State::default(), ModelWorld::new(State::default()), script);
    assert_eq!(n, 0, "{lines:?}");
}

/// The sensing domains' problems: the engine does not know where the containers are (`pos`,
/// sensed), the world does; the commands' reports are the truth. No note on any.
#[test]
fn the_sensing_domains_problems_give_no_note() {
    let mut unknown = 0;
    for seed in 0..20 {
        use domains::{charger, sensing, slippery};
        let (known, truth, task) = sensing::sim::generate(seed);
        unknown += u32::from(known != truth);
        let tasks = [(0, task)];
        let r = rae_host::run::act(
            known,
            sensing::sim::SensingWorld::new(truth, seed),
            Script::tasks(&tasks),
            &mut FirstApplicable,
            200,
        );
        assert_eq!(r.divergences, 0, "sensing {seed}:\n{}", r.recorder.log());
        let (known, truth, tasks) = charger::sim::generate(seed);
        let r = rae_host::run::act(
            known,
            charger::sim::ChargerWorld::new(truth, seed),
            Script::tasks(&tasks),
            &mut FirstApplicable,
            200,
        );
        assert_eq!(r.divergences, 0, "charger {seed}:\n{}", r.recorder.log());
        let (s, task) = slippery::sim::generate(seed);
        let tasks = [(0, task)];
        let r = rae_host::run::act(
            s.clone(),
            slippery::sim::SlipperyWorld::new(s, seed),
            Script::tasks(&tasks),
            &mut FirstApplicable,
            200,
        );
        assert_eq!(r.divergences, 0, "slippery {seed}:\n{}", r.recorder.log());
    }
    // The beliefs did differ from the world: in the sensed variable only.
    assert_eq!(unknown, 20);
}

#[rae_macros::domain]
mod gate {
    state! {
        /// Gates.
        type Gate = { front };
        /// Whether gate `g` is open: only the platform says.
        open(g: Gate) -> bool = false;
        /// Whether the gate's light is on.
        lit(g: Gate) -> bool = false;
    }
    action! {
        /// Walk through `g`.
        pass(g: Gate);
        /// Switch the light of `g` on.
        light(g: Gate) pre: true eff { lit(g) = true; }
    }
    task! {
        /// Go through `g` once it opens.
        enter(g: Gate);
        /// Wait for the light.
        watch(g: Gate);
    }
    method! {
        /// Wait, then pass.
        m_enter(g: Gate) for enter(g) {
            wait_until(open(g));
            pass(g)
        }
        /// Wait for the light, which a command's model writes.
        m_watch(g: Gate) for watch(g) {
            wait_until(lit(g));
            pass(g)
        }
    }
}

/// A world in which every command succeeds and reports nothing.
#[derive(Clone)]
struct Quiet;

impl World<gate::Domain> for Quiet {
    fn finish(&mut self, _: &gate::Command, _: &mut dyn FnMut(gate::Fact)) -> Result<(), Reason> {
        Ok(())
    }
}

#[test]
fn a_wait_nothing_in_the_scenario_can_end_is_named_so() {
    let enter = [(0, gate::Task::Enter { g: gate::FRONT })];
    let report = rae_host::run::act(
        gate::State::default(),
        Quiet,
        Script::tasks(&enter),
        &mut FirstApplicable,
        20,
    );
    let text = report.limit_reached(20, "s");
    assert!(
        text.contains("nothing in scenario s can end this wait: `open` only a fact writes"),
        "{text}"
    );
    // A fact of `open` in the script, even past the limit, could end it.
    let later = [(
        40,
        gate::Fact::Open {
            g: gate::FRONT,
            value: true,
        },
    )];
    let script = Script {
        facts: &later,
        ..Script::tasks(&enter)
    };
    let report = rae_host::run::act(
        gate::State::default(),
        Quiet,
        script,
        &mut FirstApplicable,
        20,
    );
    let text = report.limit_reached(20, "s");
    assert!(text.contains("waits at a wait_until"), "{text}");
    assert!(!text.contains("nothing in scenario"), "{text}");
    // A command's model writes `lit`: the wait is not said to be without end.
    let watch = [(0, gate::Task::Watch { g: gate::FRONT })];
    let report = rae_host::run::act(
        gate::State::default(),
        Quiet,
        Script::tasks(&watch),
        &mut FirstApplicable,
        20,
    );
    let text = report.limit_reached(20, "s");
    assert!(text.contains("waits at a wait_until"), "{text}");
    assert!(!text.contains("nothing in scenario"), "{text}");
}

/// The repository's scenarios of fetch and door: beliefs and the world agree but for what a
/// command senses.
#[test]
fn the_fetch_and_door_scenarios_give_no_note() {
    for s in domains::fetch::sim::SCENARIOS {
        let r = rae_host::scenario::fetch(s).act(&mut FirstApplicable, 200);
        assert_eq!(
            r.divergences,
            0,
            "fetch / {}:\n{}",
            s.name,
            r.recorder.log()
        );
    }
    for s in domains::door::sim::SCENARIOS {
        let r = rae_host::run::door(s);
        assert_eq!(r.divergences, 0, "door / {}:\n{}", s.name, r.recorder.log());
    }
}

/// `run --strict` fails a run whose beliefs and world part, as it fails one whose task fails;
/// `--beliefs-may-part` lets a world misreport on purpose.
#[test]
fn run_strict_fails_a_run_whose_beliefs_and_world_part() {
    use rae_host::scenario::Scenario;
    use rae_host::tools::Cli;
    let cli = |world: fn(&State) -> Deaf| {
        let s = Scenario::new(
            "deaf",
            "a world that reports nothing",
            world(&State::default()),
            Script::tasks(GO),
        );
        Cli::new("t").domain("yard", vec![s], world)
    };
    let deaf = cli(|xi| Deaf(xi.clone()));
    assert_eq!(deaf.status_from(["t", "run"]), 0);
    assert_eq!(deaf.status_from(["t", "run", "--strict"]), 1);
    assert_eq!(
        deaf.status_from(["t", "run", "--strict", "--beliefs-may-part"]),
        0
    );
}

/// With `--strict`, a scenario whose engine would start believing other than its world, on a
/// variable no command senses, is refused before it runs (the note the run would give at its
/// start, as a usage error naming the scenario); a sensed variable is not.
#[test]
fn run_strict_refuses_a_scenario_that_did_not_tell_the_engine_what_it_knows() {
    use rae_host::scenario::Scenario;
    use rae_host::tools::Cli;
    fn world(xi: &State) -> ModelWorld<Domain> {
        ModelWorld::new(xi.clone())
    }
    let mut truth = State::default();
    truth.apply(&Fact::Loc { r: R1, value: L2 }).unwrap();
    let s = Scenario::new("moved", "r1 is at l2", world(&truth), Script::tasks(GO));
    let untold = s.untold();
    assert_eq!(untold.len(), 1, "{untold:?}");
    assert!(
        untold[0].starts_with("scenario `moved`: the world starts with loc(r1) = l2, the engine would believe loc(r1) = l1"),
        "{}",
        untold[0]
    );
    let cli = Cli::new("t").domain("yard", vec![s], world);
    assert_eq!(cli.status_from(["t", "run", "--strict"]), 2);
    assert_eq!(
        cli.status_from(["t", "run", "--strict", "--beliefs-may-part"]),
        0
    );
    assert_eq!(cli.status_from(["t", "run"]), 0);
    // Told, or on a sensed variable, nothing is refused.
    let mut seen = State::default();
    seen.apply(&Fact::Seen { l: L2, value: true }).unwrap();
    let s = Scenario::new(
        "seen",
        "l2 holds something",
        world(&seen),
        Script::tasks(GO),
    );
    assert!(s.untold().is_empty());
    let told = Scenario {
        known: &[Fact::Loc { r: R1, value: L2 }],
        ..Scenario::new(
            "told",
            "r1 is at l2, and knows",
            world(&truth),
            Script::tasks(GO),
        )
    };
    assert!(told.untold().is_empty());
}
