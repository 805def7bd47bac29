//! The one crate a domain depends on.
//!
//! Everything of the engine's core ([`rae_core`], `#![no_std]`, no allocation) is re-exported
//! at this crate's root, so `rae::Rae`, `rae::acting::sim` and `rae::plan::serpe` are the
//! core's; [`domain`] is the DSL's attribute (see `docs/dsl.md`), whose generated code finds the
//! core through this crate when the user's crate depends on `rae` alone; and with the `host`
//! feature, [`host`] is the host library (std): running a domain in process with its log and
//! refinement trees, pictures, and a platform over the wire.
//!
//! ```toml
//! [dependencies]
//! rae = { path = "../rae" }                    # the domain, no_std: builds for any target
//!
//! [target.'cfg(not(target_os = "none"))'.dependencies]
//! rae = { path = "../rae", features = ["host"] } # the host tools, on the PC only
//! ```
//!
//! `docs/guide.md` goes from `cargo new` to a domain acting, planned and on the wire;
//! `templates/robot/` is a crate written that way.
#![no_std]

pub use rae_core::*;
pub use rae_macros::domain;

/// The host tools (std): the engine run in process against a simulated world, its log in the
/// slides' words and its refinement trees, pictures, and a platform over serial, TCP or CAN.
#[cfg(feature = "host")]
pub use rae_host as host;
