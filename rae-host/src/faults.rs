//! The fault campaign: the engine and its platform free-running on one simulated clock, a
//! channel between them that drops, flips, duplicates, delays or cuts what they send, or
//! restarts the platform's end; each run classified against the in-process run of the same
//! scenario.
//!
//! - [`channel`]: the faulty wire, seeded, over bytes (serial frames, SLCAN lines) or CAN frames.
//! - [`harness`]: one run; both ends' messages tapped, so a message accepted by one end that
//!   the other never sent is counted as forged.
//! - [`stream`]: a faulty byte stream before a real engine (`lab qemu faults`).
//! - [`campaign`](mod@campaign): many runs per transport × fault × probability, on two threads, as a table.
//! - [`explore`](mod@explore): every placement of up to K faults on each scenario's run, over
//!   a scripted channel (`lab explore`).
//!
//! A run's verdict: *same* (the platform was told the in-process outcomes), *reported* (other
//! outcomes, and a failure was told: the engine had a command fail by timeout or a lost link,
//! or a trigger found the link down; an end lost the other under the liveness bound; the
//! platform's end noticed the engine restart), *retimed* (other outcomes, nothing reported,
//! and the wire carried every input and command exactly once and in order, only later: the
//! scenario's outcomes depend on when its tasks arrive), *silent-wrong* (other outcomes,
//! nothing reported, and what one end took is not what the other gave), *hang* (not over within the tick budget, ten liveness bounds and the ticks the
//! wire was partitioned: a defect), *panic*. Counted beside these, on the platform's side (the
//! world served, not the engine's counters): runs with a *lost* task (asked, never an
//! outcome), runs *doubled* (a task with two outcomes, a command carried out while it was
//! still running), and *forged* runs (a message accepted that the other end never sent).

pub mod campaign;
pub mod channel;
pub mod explore;
pub mod harness;
pub mod stream;

pub use campaign::{campaign, Cases, Plan, Play, Row, Tally, Wire, PROBABILITIES};
pub use channel::Fault;
