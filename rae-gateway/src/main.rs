//! `rae-gateway` for the project's fetch domain: `serve` its controllers on Zenoh, `bench`
//! many of them. A user's crate calls [`rae_gateway::main`] with its own domain the same way.

use domains::fetch::sim::SCENARIOS;
use std::process::ExitCode;

fn main() -> ExitCode {
    let scenarios = SCENARIOS
        .iter()
        .map(|s| rae_host::scenario::fetch(s))
        .collect();
    rae_gateway::main("fetch", scenarios)
}
