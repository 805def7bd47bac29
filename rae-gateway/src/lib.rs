//! The gateway: controllers' links bridged to Eclipse Zenoh, so that tools on other machines
//! (a fleet manager, a dashboard, a ROS 2 node on `rmw_zenoh`, a Python script) send tasks and
//! watch outcomes, commands, statuses, facts and trace without our wire or codec.
//!
//! - [`fleet`]: the controllers, each an engine over a link of its own, turned by a few threads;
//! - [`remote`]: controllers reached over a serial line, TCP or a CAN bus, each link served on
//!   its own thread at a board's tick;
//! - [`served`]: the platform each engine acts through (a simulated world, tasks given at run
//!   time);
//! - [`bridge`]: the Zenoh session, its key expressions `rae/<robot>/...`;
//! - [`json`]: the encoding, derived from the domain's own names;
//! - [`ledger`]: the tasks taken and not ended, in a journal that outlives a restart;
//! - [`live`]: a controller's trees drawn from its Zenoh trace;
//! - [`platform`]: the platform's side served over Zenoh, from another machine;
//! - [`cli`]: `serve`, `bench`, `live` and `platform`, generic over the domain ([`main`]).
//!
//! A crate of its own so that the core CLI (`rae-host`) does not build Zenoh. The key
//! expressions, the encoding and the figures are in `docs/gateway.md`.

// No function over 80 lines (clippy.toml's threshold): a long one is split along its parts.
#![warn(clippy::too_many_lines)]

pub mod bench;
pub mod bridge;
pub mod cli;
pub mod fleet;
pub mod json;
pub mod ledger;
pub mod live;
pub mod platform;
pub mod remote;
pub mod served;

pub use cli::main;
