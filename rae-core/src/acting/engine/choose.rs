//! "Arbitrarily choose m ∈ Instances(M, τ, ξ) \ tried": how the engine picks a method instance.

use crate::acting::domain::{Domain, InstanceId};

/// How the engine picks a method instance for a task: the slides' "arbitrarily choose
/// m ∈ Instances(M, τ, ξ) \ tried".
pub trait Choose<D: Domain> {
    /// An applicable instance for `task` in `state` that is not in `tried`, or `None`.
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method>;
}

/// The default choice: the first applicable, untried instance in the domain's order.
#[derive(Clone, Copy, Debug, Default)]
pub struct FirstApplicable;

impl<D: Domain> Choose<D> for FirstApplicable {
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method> {
        // Instances(M, τ, ξ) by hand: next_instance hands each instance's number with it,
        // which `tried` is checked against without recomputing it from the frame.
        let mut from = 0;
        while let Some((id, method)) = D::next_instance(task, state, from) {
            if !tried.contains(&id) {
                return Some(method);
            }
            from = id.0.checked_add(1)?;
        }
        None
    }
}
