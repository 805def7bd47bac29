//! Reservations on the agenda: which objects the other lines of refinement hold, and the
//! claim and release lines of the trace ([`crate::acting::reserve`]).
//!
//! A claim is an entry whose method reserves objects, so the agenda is the table of claims and
//! nothing here is stored. Every function returns at once for a domain without reservations
//! (`Domain::RESERVES` is a constant), so it costs such a domain nothing.

use super::{Choose, FirstApplicable, Parents, Stack, StackId};
use crate::acting::domain::Domain;
use crate::acting::reserve::Held;
use crate::acting::trace::{Event, Trace};

/// The objects held on the agenda by every stack but one line of refinement: the stack that
/// chooses and the stacks it is a branch of. The stacks are read from up to two slices, so
/// the choosing stack itself may be borrowed apart (`Retry` changes it while it chooses).
pub(super) struct Others<'a, D: Domain, const DEPTH: usize, const TRIED: usize> {
    pub(super) stacks: [&'a [Stack<D, DEPTH, TRIED>]; 2],
    /// The stack that chooses, `None` for a new external task's.
    pub(super) own: Option<StackId>,
    /// The stack the choosing one is a branch of.
    pub(super) parent: Option<StackId>,
}

impl<'a, D: Domain, const DEPTH: usize, const TRIED: usize> Others<'a, D, DEPTH, TRIED> {
    /// No stacks: the view of a domain without reservations, which never reads it.
    fn none() -> Self {
        Others {
            stacks: [&[], &[]],
            own: None,
            parent: None,
        }
    }

    /// Everything on `agenda` but the line of stack `own` (with its `parent`).
    pub(super) fn of(
        agenda: &'a [Stack<D, DEPTH, TRIED>],
        own: Option<&Stack<D, DEPTH, TRIED>>,
    ) -> Self {
        if !D::RESERVES {
            return Self::none();
        }
        Others {
            stacks: [agenda, &[]],
            own: own.map(|s| s.id),
            parent: own.and_then(|s| s.branch).map(|(p, _)| p),
        }
    }

    /// Stack `i` of `agenda`, borrowed apart from the others, which are its view. A domain
    /// without reservations needs no view, and its stack is borrowed alone.
    pub(super) fn apart(
        agenda: &'a mut [Stack<D, DEPTH, TRIED>],
        i: usize,
    ) -> Option<(&'a mut Stack<D, DEPTH, TRIED>, Self)> {
        if !D::RESERVES {
            return agenda.get_mut(i).map(|s| (s, Self::none()));
        }
        let at = i.min(agenda.len());
        let (before, rest) = agenda.split_at_mut(at);
        let (stack, after) = rest.split_first_mut()?;
        let others = Others {
            stacks: [before, after],
            own: Some(stack.id),
            parent: stack.branch.map(|(p, _)| p),
        };
        Some((stack, others))
    }

    fn live(&self) -> impl Iterator<Item = &'a Stack<D, DEPTH, TRIED>> + '_ {
        self.stacks
            .iter()
            .flat_map(|s| s.iter())
            .filter(|s| !s.dead)
    }

    /// Whether stack `id` is the choosing stack or one it is a branch of (at any depth).
    fn in_line(&self, id: StackId) -> bool {
        if self.own == Some(id) {
            return true;
        }
        let mut next = self.parent;
        // A branch's parents form a chain on the agenda, which holds at most 255 stacks.
        for _ in 0..256 {
            let Some(p) = next else {
                return false;
            };
            if p == id {
                return true;
            }
            next = self
                .live()
                .find(|s| s.id == p)
                .and_then(|s| s.branch)
                .map(|b| b.0);
        }
        false
    }
}

impl<D: Domain, const DEPTH: usize, const TRIED: usize> Held for Others<'_, D, DEPTH, TRIED> {
    fn held(&self, object: u16) -> bool {
        D::RESERVES
            && self.live().any(|s| {
                !self.in_line(s.id)
                    && s.entries
                        .iter()
                        .any(|e| D::reserved(&e.method).contains(object))
            })
    }
}

/// The chooser's instance for `task`, kept if its reserved objects are free; else the first
/// free one in the domain's order, so a chooser that does not know of reservations (a user's)
/// still never takes a held object.
pub(super) fn choose_free<D: Domain, C: Choose<D>>(
    chooser: &mut C,
    task: &D::Task,
    state: &D::State,
    tried: &[crate::acting::domain::InstanceId],
    parents: Parents<'_, D>,
) -> Option<D::Method> {
    let chosen = chooser.choose_within(task, state, tried, parents)?;
    if !D::RESERVES || parents.free(&chosen) {
        return Some(chosen);
    }
    FirstApplicable.choose_within(task, state, tried, parents)
}

/// The trace's claim line for `method`, pushed on `stack`, if it reserves anything.
pub(super) fn claimed<D: Domain, T: Trace<D>>(stack: StackId, method: &D::Method, trace: &mut T) {
    if D::RESERVES {
        let objects = D::reserved(method);
        if !objects.is_empty() {
            trace.record(&Event::Claim {
                stack,
                method,
                objects,
            });
        }
    }
}

/// The trace's release line for `method`, whose entry left `stack`, if it reserved anything.
pub(super) fn released<D: Domain, T: Trace<D>>(stack: StackId, method: &D::Method, trace: &mut T) {
    if D::RESERVES {
        let objects = D::reserved(method);
        if !objects.is_empty() {
            trace.record(&Event::Release {
                stack,
                method,
                objects,
            });
        }
    }
}
