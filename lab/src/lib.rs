//! The lab: what only measures or tests this project, apart from the product crates a user
//! depends on. The project's firmware under QEMU ([`qemu`], each board: [`board`], the board
//! reset mid-run: [`resets`]), the figure tables of its domains ([`tables`], [`figures`]; written to `docs/figures.md` and
//! checked against the README by [`figures_file`]) and
//! its own evaluation of the choosers ([`upom`]). The `lab` binary runs them:
//! `cargo run -p lab -- --help`.
//!
//! The tools a user runs on a domain of their own (the fault and hostile campaigns, bounds,
//! UPOM's metrics, the platform over a wire, the monitors) are `rae-host`'s, generic over the
//! domain; the lab calls them with the project's domains.

// No function over 80 lines (clippy.toml's threshold): a long one is split along its parts.
#![warn(clippy::too_many_lines)]

pub mod board;
pub mod campaigns;
pub mod figures;
pub mod figures_file;
pub mod qemu;
pub mod resets;
pub mod screenshot;
pub mod stale;
pub mod tables;
pub mod upom;
