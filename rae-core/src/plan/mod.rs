//! The planners: the same methods run offline against the commands' descriptive models.
//!
//! - [`serpe`]: SeRPE, the Sequential Refinement Planning Engine, a depth-first search over
//!   method instances.
//! - [`irt`]: IRT, SeRPE that follows `concurrent!` branches and may interleave their steps.
//! - [`replay`](mod@replay): checking a plan against the models.
//! - [`lookahead`]: acting with the planner: RAE choosing methods with SeRPE, and the
//!   Refine-Lookahead / Refine-Lazy-Lookahead actor.
//!
//! - [`upom`]: UPOM, choosing instances by Monte-Carlo rollouts through the same methods, with
//!   the commands' weighted models sampled.

pub mod irt;
pub mod lookahead;
pub mod replay;
pub mod serpe;
pub mod upom;

pub use lookahead::{Lookahead, LookaheadActor, LookaheadMode, MAX_PLANS_PER_TASK};
pub use replay::replay;
pub use serpe::{Bound, DeadEnd, PlanOutcome, Refinement, Serpe, Why};
pub use upom::{no_heuristic, no_sensing, Imagined, Rng, Semantics, Upom, Utility};
