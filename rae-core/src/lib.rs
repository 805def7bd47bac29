//! The refinement acting engine of *Automated Planning and Acting*, chapter 3.
//!
//! This crate is the part that runs on the controller: `#![no_std]`, no `alloc`, every capacity a
//! const generic and every overflow a reported failure. Domains are written with the `rae-macros`
//! DSL, which implements [`Domain`] for them; this crate only knows that trait.
//!
//! Three folders, seen apart:
//!
//! - [`acting`]: the vocabulary shared by generated code and the engine ([`Domain`],
//!   [`Coroutine`], [`Step`], [`InstanceId`], [`Instances`]), the engine [`Rae`] (the agenda of
//!   refinement stacks with `Progress` and `Retry` as in the slides, goals, stop conditions,
//!   concurrent sub-stacks, priorities and the platform's controls), the [`Platform`] it acts
//!   through, the [`Trace`] it reports to, and a scripted simulated platform (`acting::sim`,
//!   feature `harness`).
//! - [`plan`]: SeRPE and IRT, planning with the same methods against the commands' descriptive
//!   models, and acting with lookahead.
//! - [`wire`]: the messages between engine and platform and their validated encoding, serial
//!   framing, the transports (serial, classic CAN, SLCAN) and the link, a [`Platform`] over them.
#![cfg_attr(not(test), no_std)]
#![deny(missing_docs)]
#![warn(clippy::too_many_lines)]

pub mod acting;
pub mod plan;
pub mod wire;

pub use acting::bits::Bits;
pub use acting::domain::{
    AnyStacks, Coroutine, Domain, Failure, InstanceId, Instances, Kind, ModelError, RangeError,
    StacksFit, Step,
};
pub use acting::engine::{
    Choose, Counters, Engine, FirstApplicable, Frames, Parents, Rae, StackId, Waiting, RETRY_POPS,
};
pub use acting::platform::{
    CodeNames, CommandId, ErrorKind, Input, Named, Outcome, Platform, PlatformError, Reason, Status,
};
pub use acting::reserve::{Held, Reserved};
pub use acting::trace::{Capacity, Event, Trace};

/// Re-exported so generated code can name heapless without the domain crate depending on it.
#[doc(hidden)]
pub use heapless;
