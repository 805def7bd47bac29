//! Chapter 3's domains, written in the DSL, each with its simulated world.
//!
//! - [`fetch`]: a robot fetching containers whose positions it may not know, and reacting to
//!   emergencies (the slides' running example of RAE).
//! - [`door`]: a robot opening doors of four kinds, with a process command that keeps the
//!   door's status up to date.
//! - [`blocks`]: the blocks world, planned hierarchically in the manner of Gupta and Nau, with
//!   a seeded generator of random problems (10, 100 and 400 blocks).
//! - [`docks`]: robots moving containers between piles at docks (the slides' SeRPE example),
//!   with descriptive models of its commands.
//! - [`charger`]: a chargeable robot (battery, charger), after the UPOM authors' benchmark.
//! - [`cr`]: the chargeable robot as the UPOM authors wrote it, with their 123 problems.
//! - [`slippery`]: docks with a fast lane that slips, for UPOM: weighted models and costs.
//! - [`sensing`]: fetch with unreliable sensing (a camera that fails, a sure laser), for UPOM.
//!
//! The domains are `no_std` like the engine; their simulated worlds and scripted scenarios are
//! behind the `std` feature because only the host runs them.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(missing_docs)]

pub mod blocks;
pub mod charger;
pub mod cr;
pub mod docks;
pub mod door;
pub mod fetch;
pub mod sensing;
pub mod slippery;
