//! The vocabulary and the acting engine: what runs on the controller while it acts.
//!
//! - [`domain`]: the vocabulary shared by generated code and the engine.
//! - [`bits`]: a `bool` array a bit per value, for the generated state's large relations.
//! - [`engine`]: [`Rae`](engine::Rae), the agenda of refinement stacks with `Progress` and `Retry`.
//! - [`model`]: γ(s, a), a command's descriptive model applied to a state.
//! - [`platform`]: the execution platform the engine acts through.
//! - [`trace`]: every push, pop, command, status, retry and outcome, reported as it happens.
//! - [`reserve`]: objects a method instance claims while it runs (`reserves:`).
//! - `sim` (feature `harness`): a scripted, allocation-free simulated platform for domains'
//!   simulators.

pub mod bits;
pub mod domain;
pub mod engine;
pub mod model;
pub mod platform;
pub mod reserve;
#[cfg(feature = "harness")]
pub mod sim;
pub mod trace;
