//! The host side: runs domains against their simulated platforms and renders what the engine
//! did, as a log in the slides' words ([`render::Recorder::log`]) and as refinement trees
//! ([`render::Recorder::tree`]).

pub mod remote;
pub mod render;
pub mod run;
