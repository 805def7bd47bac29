//! What the platform asks from outside the agenda (cancel, suspend, resume, deadlines), and the
//! dropping of stacks and cancelling of the commands they run.

use super::{claims, Context, InFlight, Rae, StackId};
use crate::acting::domain::Domain;
use crate::acting::platform::{CommandId, Outcome, Platform, Status};
use crate::acting::trace::{Event, Trace};

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    /// The position of the live stack of external task `root`.
    fn root_of(&self, root: &D::Task) -> Option<usize> {
        self.agenda.iter().position(|s| s.serves(root))
    }

    /// External task `root` must be accomplished before tick `at`.
    pub(super) fn set_deadline(&mut self, root: &D::Task, at: u32) {
        if let Some(stack) = self.agenda.iter_mut().find(|s| s.serves(root)) {
            stack.deadline = Some(at);
        }
    }

    /// Drops the stack of external task `root`, with its sub-stacks, cancelling their running
    /// commands, and outputs `outcome` for it.
    pub(super) fn stop<P: Platform<D>, T: Trace<D>, C>(
        &mut self,
        root: &D::Task,
        outcome: Outcome,
        cx: &mut Context<'_, P, T, C>,
    ) {
        if let Some(k) = self.root_of(root) {
            let id = self.id_at(k);
            self.kill(k, cx);
            Self::output(id, root, outcome, cx);
        }
    }

    /// Suspends (or resumes) the stack of external task `root` and its sub-stacks.
    pub(super) fn suspend<P, T: Trace<D>, C>(
        &mut self,
        root: &D::Task,
        suspended: bool,
        cx: &mut Context<'_, P, T, C>,
    ) {
        // The stack and its sub-stacks share the root task.
        for s in self
            .agenda
            .iter_mut()
            .filter(|s| !s.dead && s.root == *root)
        {
            s.suspended = suspended;
            if s.branch.is_none() {
                cx.trace.record(&Event::Suspended {
                    stack: s.id,
                    suspended,
                });
            }
        }
    }

    /// Marks stack `k` and its sub-stacks done, cancelling every command they run.
    pub(super) fn kill<P: Platform<D>, T: Trace<D>, C>(
        &mut self,
        k: usize,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(stack) = self.agenda.get_mut(k) else {
            return;
        };
        stack.dead = true;
        let id = stack.id;
        let waiting = stack.branch_waiting.take().into_iter();
        for w in waiting.chain(stack.entries.iter().filter_map(|e| e.waiting)) {
            Self::cancel(&mut self.in_flight, id, w, cx);
        }
        for e in stack.entries.iter().rev() {
            claims::released(id, &e.method, cx.trace);
        }
        self.kill_children(id, cx);
    }

    /// Drops the sub-stacks of stack `parent`.
    pub(super) fn kill_children<P: Platform<D>, T: Trace<D>, C>(
        &mut self,
        parent: StackId,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let mut j = 0;
        while let Some(s) = self.agenda.get(j) {
            if !s.dead && s.branch.is_some_and(|(of, _)| of == parent) {
                self.kill(j, cx);
            }
            j += 1;
        }
    }

    /// Forgets command `id`; cancels it on the platform if it still runs. One whose end was
    /// heard but not yet read by `Progress` (its status came with the facts that made a goal
    /// hold, or with a cancel of its task) has that end traced instead, so that every command
    /// triggered ends in the trace, done, failed or cancelled.
    pub(super) fn cancel<P: Platform<D>, T: Trace<D>, C>(
        in_flight: &mut InFlight<COMMANDS>,
        stack: StackId,
        id: CommandId,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(status) = in_flight.iter().find(|c| c.id == id).map(|c| c.status) else {
            return;
        };
        in_flight.retain(|c| c.id != id);
        if status == Status::Running {
            cx.platform.cancel(id);
            cx.trace.record(&Event::Cancel { stack, id });
        } else {
            cx.trace.record(&Event::Status { stack, id, status });
        }
    }
}
