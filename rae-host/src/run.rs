//! Running a domain's scenario against its simulator, with a [`Recorder`] watching.

use crate::render::Recorder;
use domains::fetch::sim::{FetchWorld, Scenario};
use domains::fetch::Domain as Fetch;
use rae_core::sim::Sim;
use rae_core::Rae;

/// The engine the host runs the fetch domain with: 4 stacks of depth 16.
pub type FetchRae = Rae<Fetch, 4, 16>;

/// What a run left behind.
pub struct Report {
    /// Everything the engine did.
    pub recorder: Recorder,
    /// The engine after the run.
    pub rae: FetchRae,
    /// Ticks used.
    pub ticks: u32,
    /// External tasks accomplished, and failed, as the platform was told.
    pub outcomes: (u32, u32),
    /// The simulator's true world at the end.
    pub world: FetchWorld,
}

/// Runs a fetch scenario for at most `max_ticks`, one engine step a tick.
pub fn fetch(scenario: &Scenario, max_ticks: u32) -> Report {
    let mut rae = FetchRae::new(scenario.initial_state());
    let mut sim: Sim<'_, Fetch, FetchWorld> =
        Sim::new(scenario.world(), scenario.script()).expect("scenario scripts hold few faults");
    let mut recorder = Recorder::new();
    let start = sim.now();
    loop {
        recorder.tick = sim.now();
        rae.step(&mut sim, &mut recorder);
        if (rae.is_idle() && sim.is_finished()) || sim.now() - start >= max_ticks {
            break;
        }
        sim.tick();
    }
    Report {
        ticks: sim.now() - start,
        outcomes: sim.outcomes(),
        world: sim.world().clone(),
        recorder,
        rae,
    }
}

/// What a docks run left behind.
pub struct DocksReport {
    /// Everything the engine did.
    pub recorder: Recorder,
    /// Ticks used.
    pub ticks: u32,
}

/// Runs the blocked-dock scenario for at most `max_ticks`, with plain RAE or with lookahead.
pub fn blocked_dock(lookahead: bool, max_ticks: u32) -> DocksReport {
    use domains::docks::large;
    use rae_core::plan::Lookahead;
    use rae_core::sim::{ModelWorld, Script};
    let (s, task) = domains::docks::sim::blocked_dock();
    let tasks = [(0, task)];
    let mut rae: Rae<large::Domain, 2, 16> = Rae::new(s.clone());
    let script = Script::tasks(&tasks);
    let mut sim: Sim<'_, large::Domain, ModelWorld<large::Domain>> =
        Sim::new(ModelWorld::new(s), script).expect("no faults");
    let mut recorder = Recorder::new();
    let mut planner: Lookahead<large::Domain, 16, 64> = Lookahead::new(20_000);
    loop {
        recorder.tick = sim.now();
        if lookahead {
            rae.step_with(&mut sim, &mut recorder, &mut planner);
        } else {
            rae.step(&mut sim, &mut recorder);
        }
        if (rae.is_idle() && sim.is_finished()) || sim.now() >= max_ticks {
            break;
        }
        sim.tick();
    }
    DocksReport {
        recorder,
        ticks: sim.now(),
    }
}
