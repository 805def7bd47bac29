//! The garden on the PC: every host tool for it, in one call. `cargo run` acts every scenario
//! in process against the simulated garden and prints the log, the refinement trees and the
//! metrics; `cargo run -- --help` lists the rest: `run` (with `--html`/`--svg` pictures),
//! `plan` (SeRPE), `bounds`, `hostile`, `faults`, `platform` and `monitor` (an engine over
//! `--serial`, `--tcp` or `--can`: the garden on a board).

use rae::host::scenario::Scenario;
use robot::world::{self, Garden};
use robot::{Domain, NORTH_TAP};
use std::process::ExitCode;

/// The scenarios: the world each starts in and what happens when. Rust values, for now.
fn scenarios() -> Vec<Scenario<Domain, Garden>> {
    vec![
        Scenario::new(
            "morning",
            "the north tap is jammed",
            Garden::new(Some(NORTH_TAP)),
            world::morning(),
        ),
        Scenario::new(
            "evening",
            "the beans, every tap working",
            Garden::new(None),
            world::evening(),
        ),
    ]
}

fn main() -> ExitCode {
    // The hostile campaign hands the engine over to a garden in the state it believes.
    rae::host::main("garden", scenarios(), Garden::believing)
}
