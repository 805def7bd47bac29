//! γ(s, a): a command's descriptive model applied to a state, written once for the planners
//! ([`crate::plan`]) and the model world (`acting::sim::ModelWorld`, feature `harness`). It is
//! part of the vocabulary, so the planners use it without the acting side knowing the planners.
//!
//! The model's effects are all evaluated in the state before the command, so they are collected
//! first and applied after: the state is changed in place and never copied.

use crate::acting::domain::{Domain, ModelError};
use heapless::Vec;

/// Room for one command's effects. Every domain's [`Domain::MAX_EFFECTS`] is checked against it
/// when a planner or the model world is built for that domain.
pub const EFFECTS: usize = 32;

/// The effects of one command, in the order its model emits them.
pub type Effects<D> = Vec<<D as Domain>::Fact, EFFECTS, u8>;

/// The effects of `command` in `state`, or why its model does not apply there.
pub fn effects<D: Domain>(
    command: &D::Command,
    state: &D::State,
) -> Result<Effects<D>, ModelError> {
    let mut out = Effects::<D>::new();
    collect::<D>(command, state, &mut out)?;
    Ok(out)
}

/// Applies `command`'s model to `state` in place. On a range error the effects before the
/// failing one stay applied: callers that keep the state afterwards apply to a copy (the model
/// world) or undo what they recorded (the planners).
pub fn apply<D: Domain>(command: &D::Command, state: &mut D::State) -> Result<(), ModelError> {
    apply_with::<D>(command, state, |s, fact| D::apply(s, fact))
}

/// Applies `command`'s model to `state` in place, each effect through `put` (which applies it,
/// and may record what it replaced, as the planners' undo trail does); the first error of
/// `put` stops there, as in [`apply`].
#[inline]
pub fn apply_with<D: Domain>(
    command: &D::Command,
    state: &mut D::State,
    put: impl FnMut(&mut D::State, &D::Fact) -> Result<(), crate::acting::domain::RangeError>,
) -> Result<(), ModelError> {
    D::model_apply(command, state, put)
}

/// [`apply_with`] through [`Domain::model`]: the effects collected in a buffer, then applied
/// (the default of [`Domain::model_apply`]).
pub(crate) fn apply_collected<D: Domain>(
    command: &D::Command,
    state: &mut D::State,
    mut put: impl FnMut(&mut D::State, &D::Fact) -> Result<(), crate::acting::domain::RangeError>,
) -> Result<(), ModelError> {
    // Filled here rather than returned: the buffer is not moved for every command planned.
    let mut effects = Effects::<D>::new();
    collect::<D>(command, state, &mut effects)?;
    for fact in &effects {
        put(state, fact).map_err(ModelError::Range)?;
    }
    Ok(())
}

fn collect<D: Domain>(
    command: &D::Command,
    state: &D::State,
    out: &mut Effects<D>,
) -> Result<(), ModelError> {
    const {
        assert!(
            D::MAX_EFFECTS <= EFFECTS,
            "a command's model has more effects than plan::model::EFFECTS"
        );
    };
    let mut room = true;
    D::model(command, state, &mut |fact| room &= out.push(fact).is_ok())?;
    // MAX_EFFECTS bounds every model, so the buffer has room; a model that emitted more than
    // it declares could not be predicted.
    if room {
        Ok(())
    } else {
        Err(ModelError::NoModel)
    }
}
