//! Checking a plan: Simulate(s, π) against the descriptive models.

use crate::acting::domain::{Domain, ModelError};
use crate::acting::model;

/// Replays `plan` from `state` against the descriptive models: the state it leads to, or the
/// position of the first command that cannot be applied and why. How a plan is checked.
pub fn replay<D: Domain>(
    state: &D::State,
    plan: &[D::Command],
) -> Result<D::State, (usize, ModelError)> {
    let mut s = state.clone();
    for (k, command) in plan.iter().enumerate() {
        model::apply::<D>(command, &mut s).map_err(|e| (k, e))?;
    }
    Ok(s)
}
