//! The project's own campaign tables: the fault campaign over the fetch and door scenarios
//! ([`cases`]) and the hostile-platform campaign over the project's domains ([`DOMAINS`],
//! [`campaign`]), as `lab faults`, `lab explore` and `lab hostile` print them. The campaigns
//! themselves, for any domain, are `rae-host`'s ([`rae_host::faults`], [`rae_host::hostile`]).

use domains::door::sim::DoorWorld;
use domains::fetch::sim::FetchWorld;
use domains::sensing::sim::SensingWorld;
use domains::slippery::sim::SlipperyWorld;
use rae_core::acting::sim::{ModelWorld, World};
use rae_core::wire::WireDomain;
use rae_host::faults::harness::Case as FaultCase;
use rae_host::faults::Cases;
use rae_host::hostile::{tally, Case, Config, Pool, Shape, Tally};

/// The fault campaign's scenarios: every fetch scenario, then every door, each with its
/// in-process run.
pub fn cases() -> Cases {
    let mut cases = Cases::new();
    for s in domains::fetch::sim::SCENARIOS {
        cases.push(FaultCase::new(
            s.name,
            s.initial_state(),
            s.world(),
            s.script(),
        ));
    }
    for s in domains::door::sim::SCENARIOS {
        cases.push(FaultCase::new(
            s.name,
            Default::default(),
            s.world(),
            s.script(),
        ));
    }
    cases
}

/// The domains the campaign plays. Not the chargeable robot: its `wait_until` waits for a
/// fact only another stack (or the platform) makes true, so a hostile fact can leave it
/// waiting for ever without the engine at fault; nor the blocks, whose objects are counted
/// per problem.
pub const DOMAINS: [&str; 5] = ["fetch", "docks", "door", "slippery", "sensing"];

/// The fetch domain, from its default state (no container's position known).
pub fn fetch() -> Case<domains::fetch::Domain, FetchWorld> {
    Case {
        name: "fetch",
        xi: Default::default(),
        world: |xi| FetchWorld { truth: xi.clone() },
        pool: Pool::new(),
    }
}

/// The slides' docks, from the slides' s0, its commands carried out by their models.
pub fn docks() -> Case<domains::docks::slides::Domain, ModelWorld<domains::docks::slides::Domain>> {
    Case {
        name: "docks",
        xi: domains::docks::sim::slides_s0(),
        world: |xi| ModelWorld::new(xi.clone()),
        pool: Pool::new(),
    }
}

/// The door domain, from its default state (no door's status known).
pub fn door() -> Case<domains::door::Domain, DoorWorld> {
    Case {
        name: "door",
        xi: Default::default(),
        world: |xi| {
            let mut world = DoorWorld::new(None);
            world.truth = xi.clone();
            world
        },
        pool: Pool::new(),
    }
}

/// The slippery docks, from one of its generated problems, its commands slipping as its world
/// draws.
pub fn slippery() -> Case<domains::slippery::Domain, SlipperyWorld> {
    Case {
        name: "slippery",
        xi: domains::slippery::sim::generate(1).0,
        world: |xi| SlipperyWorld::new(xi.clone(), 1),
        pool: Pool::new(),
    }
}

/// Fetch with unreliable sensing, from one of its generated problems (the actor not knowing
/// where the container is), its looks failing as its world draws.
pub fn sensing() -> Case<domains::sensing::Domain, SensingWorld> {
    Case {
        name: "sensing",
        xi: domains::sensing::sim::generate(1).0,
        world: |xi| SensingWorld::new(xi.clone(), 1),
        pool: Pool::new(),
    }
}

/// Runs `runs` of domain `name` (one of [`DOMAINS`]) on each engine of `shapes`: a tally per
/// shape; `None` for another name.
pub fn campaign(
    name: &str,
    config: &Config,
    shapes: &[Shape],
    seed: u64,
    runs: u32,
) -> Option<Vec<Tally>> {
    fn each<D: WireDomain, W: World<D>>(
        case: &Case<D, W>,
        config: &Config,
        shapes: &[Shape],
        seed: u64,
        runs: u32,
    ) -> Vec<Tally> {
        shapes
            .iter()
            .map(|&shape| tally(case, config, shape, seed, runs))
            .collect()
    }
    Some(match name {
        "fetch" => each(&fetch(), config, shapes, seed, runs),
        "docks" => each(&docks(), config, shapes, seed, runs),
        "door" => each(&door(), config, shapes, seed, runs),
        "slippery" => each(&slippery(), config, shapes, seed, runs),
        "sensing" => each(&sensing(), config, shapes, seed, runs),
        _ => return None,
    })
}
