//! "Arbitrarily choose m ∈ Instances(M, τ, ξ) \ tried": how the engine picks a method instance.

use crate::acting::domain::{Coroutine, Domain, InstanceId, Instances};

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
        Instances::<D>::new(task, state).find(|m| !tried.contains(&m.instance()))
    }
}
