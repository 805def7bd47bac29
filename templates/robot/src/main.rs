//! The garden on the PC: every host tool for it, in one call. `cargo run` acts every scenario
//! in process against the simulated garden and prints the log, the refinement trees and the
//! metrics; `cargo run -- --help` lists the rest: `run` (with `--html`/`--svg` pictures),
//! `plan` (SeRPE), `bounds`, `hostile`, `faults`, `platform` (`--live`: its trees drawn as it
//! acts) and `monitor` (an engine over `--serial`, `--tcp` or `--can`: the garden on a board).

use rae::host::scenario::{file, Scenario};
use robot::world::{self, Garden};
use robot::{Domain, NORTH_TAP};
use std::process::ExitCode;

/// A scenario written in Rust: the world it starts in (here one whose north tap is jammed
/// for good) and what happens when.
fn scenarios() -> Vec<Scenario<Domain, Garden>> {
    vec![Scenario::new(
        "morning",
        "the north tap is jammed",
        Garden::new(Some(NORTH_TAP)),
        world::morning(),
    )]
}

fn main() -> ExitCode {
    // The scenarios written as data; each world is made from the file's truth.
    let text = include_str!("../scenarios.toml");
    let written = match file::parse(text, "scenarios.toml", "garden", Garden::believing) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let all = scenarios().into_iter().chain(written).collect();
    // The hostile campaign hands the engine over to a garden in the state it believes.
    rae::host::main("garden", all, Garden::believing)
}
