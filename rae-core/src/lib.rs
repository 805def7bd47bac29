//! The refinement acting engine of *Automated Planning and Acting*, chapter 3.
//!
//! This crate is the part that runs on the controller: `#![no_std]`, no `alloc`, every capacity a
//! const generic and every overflow a reported failure. Domains are written with the `rae-macros`
//! DSL, which implements [`Domain`] for them; this crate only knows that trait.
//!
//! - [`domain`]: the vocabulary shared by generated code and the engine ([`Domain`],
//!   [`Coroutine`], [`Step`], [`InstanceId`], [`Instances`]).
//! - [`engine`]: [`Rae`], the agenda of refinement stacks with `Progress` and `Retry` as in the
//!   slides, goals, stop conditions, concurrent sub-stacks, priorities and the platform's
//!   controls.
//! - [`platform`]: the execution platform the engine acts through ([`Platform`], [`Input`]).
//! - [`trace`]: every push, pop, command, status, retry and outcome, reported through [`Trace`].
//! - [`plan`]: SeRPE and IRT, planning with the same methods against the commands' descriptive
//!   models, and acting with lookahead.
//! - [`sim`]: a scripted, allocation-free simulated platform for domains' simulators.
//! - [`wire`]: the messages between engine and platform and their validated encoding.
//! - [`frame`]: serial framing (COBS, CRC-16) with a fixed-size accumulator.
//! - [`link`]: the engine's [`Platform`] over a [`link::Transport`]: [`serial`] frames over a
//!   byte stream, [`can`] classic CAN frames, [`slcan`] CAN over a serial line.
#![cfg_attr(not(test), no_std)]
#![deny(missing_docs)]

pub mod can;
pub mod domain;
pub mod engine;
pub mod frame;
pub mod link;
pub mod plan;
pub mod platform;
pub mod serial;
pub mod sim;
pub mod slcan;
pub mod trace;
pub mod wire;

pub use domain::{
    Coroutine, Domain, Failure, InstanceId, Instances, Kind, ModelError, RangeError, Step,
};
pub use engine::{Choose, Counters, FirstApplicable, Rae, StackId};
pub use platform::{CommandId, ErrorKind, Input, Outcome, Platform, PlatformError, Status};
pub use trace::{Capacity, Event, Trace};

/// Re-exported so generated code can name heapless without the domain crate depending on it.
#[doc(hidden)]
pub use heapless;
