//! The fault campaign: the engine and its platform free-running on one simulated clock, a
//! channel between them that drops, flips, duplicates, delays or cuts what they send, or
//! restarts the platform's end; each run classified against the in-process run of the same
//! scenario.
//!
//! - [`channel`]: the faulty wire, seeded, over bytes (serial frames, SLCAN lines) or CAN frames.
//! - [`harness`]: one run; both ends' messages tapped, so a message accepted by one end that
//!   the other never sent is counted as forged.
//! - [`stream`]: a faulty byte stream before a real engine (`qemu --faults`).
//! - [`campaign`](mod@campaign): many runs per transport × fault × probability, on two threads, as a table.
//!
//! A run's verdict: *same* (the platform was told the in-process outcomes), *reported* (the
//! host gave the run up on a link lost under the liveness bound; or other outcomes, and the
//! engine was told of a link failure: a command failed by timeout or a lost link, or a trigger
//! found the link down; or the platform asked a task again after its restart), *silent-wrong*
//! (other outcomes, nothing reported), *hang* (not over within the tick budget, ten liveness
//! bounds: a defect), *panic*. Forged runs are counted beside these.

pub mod campaign;
pub mod channel;
pub mod harness;
pub mod stream;

pub use campaign::{campaign, Cases, Plan, Row, Tally, Wire, PROBABILITIES};
pub use channel::Fault;
