//! The host side: runs domains against their simulated platforms and renders what the engine
//! did, as a log in the slides' words ([`render::Recorder::log`]) and as refinement trees
//! ([`render::Recorder::tree`]), and as pictures: SVG and one HTML page with a timeline
//! ([`picture`], from a run's [`history`]); plays a scenario for an engine at the other end of a wire
//! ([`remote`]), such as an engine reached over a serial device, TCP or CAN ([`connect`]); and draws a controller's trees
//! live from the trace events it sends ([`live`]). Two campaigns test the promises: faults on the
//! wire ([`faults`]) and a hostile platform driving the engine in process ([`hostile`]). Any
//! domain's work and memory figures: [`bounds`].
//!
//! Generic over the domain, for a user's crate too (through `rae::host`): [`run::act`] and its
//! [`run::Report`] (log, trees, metrics: [`run::Report::text`]), [`picture`], [`bounds`], and
//! the platform's end of the wire for any simulated world ([`remote::open`],
//! [`remote::play_free`], [`connect::platform_for`]), the monitors ([`connect::monitor`],
//! [`live::monitor_for`]), both campaigns, and all of them as one command line for a user's
//! domains and [`scenario::Scenario`]s: [`main`] and [`Cli`] ([`tools`]).

// No function over 80 lines (clippy.toml's threshold): a long one is split along its parts.
#![warn(clippy::too_many_lines)]

pub mod bounds;
pub mod connect;
pub mod faults;
pub mod history;
pub mod hostile;
pub mod live;
pub mod picture;
pub mod remote;
pub mod render;
pub mod run;
pub mod scenario;
pub mod tools;

pub mod upom;

pub use tools::{main, Cli};

// The project's own measurements (QEMU drivers of its firmware, figure tables, its campaign
// tables) are in the `lab` crate, beside this one.
