//! A live view of the engine: its trace events sent over the link as they happen, compactly,
//! unreliably and within a budget, so a host can draw the refinement trees as they grow.
//!
//! [`LiveTrace`] is a [`Trace`](crate::Trace) that encodes each event as a
//! [`Message::Trace`](crate::wire::Message::Trace) into a small
//! fixed ring of bytes; [`LiveTrace::flush`], called once a tick after the step, sends what the
//! ring holds, up to a [`Budget`] of events and bytes a tick. Nothing here waits or retries:
//! a trace message is not sequenced, so it is never acknowledged nor sent again, and an event
//! that finds the ring full is dropped and counted. The next event that finds room is preceded
//! by [`LiveEvent::Lost`] with the count, so the host knows where it missed some and how many.
//! The trace never changes what the engine does: it reads the events, and nothing reads it.
//!
//! An event is a code byte (the event's kind in the low [`KIND_BITS`], the ticks since the
//! previous event in the top bits), then its fields: a stack's number (its low byte), a method
//! instance's [`InstanceId`](crate::acting::domain::InstanceId), a command's id, and the
//! domain's own encoding of the task, command or fact it names. Method instances are not
//! encoded: the host rebuilds one from its task and number
//! ([`Domain::next_instance`](crate::Domain::next_instance) in its copy of ξ, which the
//! `Assign` and `Fact` events keep). Every kind fits the budget of the messages that already cross a classic CAN
//! frame: a push takes what a deadline takes (a task and four bytes), a trigger what a trigger
//! takes.
//!
//! The trace and its encoder are built with the feature `live`, the decoder with `live-read`
//! (the host's): an engine built without `live-read` refuses a trace message as not one of the
//! domain and pays no flash for reading one; without `live` a trace event cannot even be built
//! ([`Live`] is empty), so the message kind costs nothing.
//!
//! - [`event`]: the events as they cross the wire ([`Live`], [`LiveEvent`]) and their
//!   translation from the engine's [`Event`](crate::acting::trace::Event)s.
//! - `encoding`: their bytes, the [`Codec`](crate::wire::Codec) of a [`Live`] event.
//! - `trace` (feature `live`): the ring, the budget and the [`Trace`](crate::Trace) that fills
//!   them ([`LiveTrace`], [`Budget`], [`Flushed`]).
//! - `run` (feature `live`): the engine's step with a live trace (`Link::step_live`).

// The trace's items are built with `live` only: without it, the links above name nothing.
#![cfg_attr(not(feature = "live"), allow(rustdoc::broken_intra_doc_links))]

mod encoding;
pub mod event;
#[cfg(feature = "live")]
mod run;
#[cfg(feature = "live")]
mod trace;

pub use event::{live_event, Live, LiveEvent, LiveEventOf, Why, KIND_BITS, MAX_AFTER, UNNAMED};
#[cfg(feature = "live")]
pub use trace::{Budget, Flushed, LiveTrace};
