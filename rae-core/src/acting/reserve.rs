//! Reservations: objects a method instance claims while it runs (`reserves: r` in `method!`).
//!
//! A method declared with `reserves: r` claims the object `r` for as long as its instance is on
//! a refinement stack: from the moment it is chosen to the moment its entry leaves the stack,
//! whether it succeeds, fails, is replaced by `Retry`, cut by a goal or a stop condition, or
//! cancelled with its stack. The claim is not a record of its own: it *is* the entry, read
//! from the frame's parameters ([`crate::Domain::reserved`]), so no path out of the stack can
//! leak it and the table of claims has the agenda's fixed capacity (`STACKS × DEPTH` entries,
//! [`RESERVE_MAX`] objects each).
//!
//! An instance is applicable only if none of the objects it reserves is held by another line
//! of refinement: another stack of the agenda, or a sibling branch of a `concurrent!`. Its own
//! line (its stack, the stacks its stack is a branch of) does not count, so a subtask's method
//! may reserve the robot its parent reserved. So choosing among `reserves: r` instances is
//! choosing a free object, and with none free the task has no candidate (as with a false
//! precondition), and `Retry` follows.

use crate::acting::domain::{Domain, InstanceId};
use core::fmt;

/// The most objects one method instance reserves; the macro refuses a `reserves:` clause that
/// names more.
pub const RESERVE_MAX: usize = 4;

/// The objects one method instance reserves, by their global numbers (0, `nil`, marks an empty
/// slot: `nil` cannot be reserved).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Reserved(pub [u16; RESERVE_MAX]);

impl Reserved {
    /// Nothing reserved.
    pub const NONE: Reserved = Reserved([0; RESERVE_MAX]);

    /// The objects reserved, in the clause's order.
    pub fn iter(&self) -> impl Iterator<Item = u16> + '_ {
        self.0.iter().copied().filter(|&o| o != 0)
    }

    /// Whether nothing is reserved.
    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|&o| o == 0)
    }

    /// Whether `object` is one of them.
    pub fn contains(&self, object: u16) -> bool {
        object != 0 && self.0.contains(&object)
    }
}

/// What other lines of refinement hold, as a choice sees it.
pub trait Held {
    /// Whether `object` is held by a line of refinement other than the one choosing.
    fn held(&self, object: u16) -> bool;
}

/// Nothing is held elsewhere: a planner's single line, or a domain without reservations.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoneHeld;

impl Held for NoneHeld {
    fn held(&self, _: u16) -> bool {
        false
    }
}

/// Whether `method` reserves nothing that `held` says another line holds.
pub fn free<D: Domain>(method: &D::Method, held: &dyn Held) -> bool {
    !D::RESERVES || D::reserved(method).iter().all(|o| !held.held(o))
}

/// The first applicable instance for `task` in `state` numbered `from` or more, not in `tried`
/// and [`free`] of what `held` holds: [`Domain::first_untried`], started again past each
/// instance whose objects are held. A domain without reservations scans once.
pub fn first_free<D: Domain>(
    task: &D::Task,
    state: &D::State,
    from: u16,
    tried: &[InstanceId],
    held: &dyn Held,
) -> Option<(InstanceId, D::Method)> {
    let mut from = from;
    loop {
        let (id, method) = D::first_untried(task, state, from, tried)?;
        if free::<D>(&method, held) {
            return Some((id, method));
        }
        from = id.0.checked_add(1)?;
    }
}

/// The objects a method instance reserves, written by their names (`r1, charger`).
pub struct Names<D: Domain> {
    reserved: Reserved,
    domain: core::marker::PhantomData<D>,
}

impl<D: Domain> Names<D> {
    /// The names of `reserved`.
    pub fn new(reserved: Reserved) -> Self {
        Names {
            reserved,
            domain: core::marker::PhantomData,
        }
    }
}

impl<D: Domain> fmt::Display for Names<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, o) in self.reserved.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            D::write_object(o, f)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_slots_are_nil_and_hold_nothing() {
        let r = Reserved([3, 0, 7, 0]);
        assert_eq!(r.iter().collect::<heapless::Vec<u16, 4>>(), [3, 7]);
        assert!(r.contains(7) && !r.contains(0) && !r.contains(4));
        assert!(!r.is_empty() && Reserved::NONE.is_empty());
        assert!(!NoneHeld.held(3));
    }
}
