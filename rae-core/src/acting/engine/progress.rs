//! `Progress(stack)`: one step of a refinement stack.
//!
//! ```text
//! Progress(stack)
//!   (τ, m, i, tried) ← top(stack)
//!   if i ≠ nil and m[i] is a command then
//!     case status(m[i])
//!       running: return
//!       failure: Retry(stack); return
//!       done: continue
//!   if i is the last step of m then pop(stack)
//!   else i ← nextstep(m, i); case type(m[i]) ...
//! ```
//!
//! Before that, goals and stop conditions are monitored; a sub-stack whose own entries are done
//! runs its branch of the parent's frame.

use super::{claims, reached, Choose, Context, InFlight, Origin, Rae, StackId};
use crate::acting::domain::{Coroutine, Domain, Failure};
use crate::acting::platform::{CommandId, Outcome, Platform, Reason, Status};
use crate::acting::trace::{Event, Trace};

/// What monitoring found on a stack: the lowest entry whose goal holds, or whose `stop:` does.
enum Monitored<Task> {
    /// Entry `at`'s goal `task` holds.
    Reached { at: usize, task: Task },
    /// Entry `at`'s stop condition holds.
    Stopped { at: usize },
}

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    /// `Progress(stack)` for the stack at position `i` of the agenda.
    pub(super) fn progress<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        cx: &mut Context<'_, P, T, C>,
    ) {
        // Tested here, not in `monitor`: a stack with nothing to monitor pays no call.
        if self.agenda.get(i).is_some_and(|s| s.watch) {
            if let Some(found) = self.monitor(i) {
                return self.monitored(i, found, cx);
            }
        }
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        let sid = stack.id;
        // (τ, m, i, tried) ← top(stack); a sub-stack whose entries are done runs its branch of
        // the parent's frame.
        let Some(top) = stack.entries.last_mut() else {
            if let Some((parent, k)) = stack.branch {
                self.progress_branch(i, parent, k, cx);
            }
            return;
        };
        // An entry that split waits for its branches.
        if top.branches > 0 {
            return;
        }
        // A Retry that popped its share goes on (unless monitoring cut this entry off).
        if top.failed {
            return self.retry(i, cx);
        }
        // if i ≠ nil and m[i] is a command: case status(m[i])
        if let Some(id) = top.waiting {
            match Self::status(&mut self.in_flight, sid, id, cx) {
                Status::Running => return,
                Status::Failed(reason) => {
                    self.note_failure(i, reason);
                    return self.retry(i, cx);
                }
                Status::Done => top.waiting = None,
            }
        }
        // i ← nextstep(m, i); case type(m[i])
        let step = top.method.resume(&self.state);
        self.handle(i, Origin::Top, step, cx);
    }

    /// Goals and stop conditions are monitored in one pass, from the bottom of stack `i`; a
    /// stack none of whose entries has either is not walked (and is marked so once found).
    fn monitor(&mut self, i: usize) -> Option<Monitored<D::Task>> {
        let state = &self.state;
        let stack = self.agenda.get_mut(i)?;
        let mut watched = false;
        let found = stack.entries.iter().enumerate().find_map(|(at, e)| {
            watched |= e.goal || e.stop;
            if e.goal {
                let task = e.method.task();
                if D::holds(&task, state) {
                    return Some(Monitored::Reached { at, task });
                }
            }
            if e.stop && e.method.stopped(state) {
                return Some(Monitored::Stopped { at });
            }
            None
        });
        stack.watch = watched;
        found
    }

    /// The lowest entry whose goal holds ends with all above it; the lowest whose `stop:`
    /// holds fails.
    fn monitored<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        found: Monitored<D::Task>,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let goal = match found {
            Monitored::Stopped { at } => {
                self.cut(i, at + 1, cx);
                return self.method_failed(i, Origin::Top, Failure::Stopped, cx);
            }
            Monitored::Reached { at, task } => {
                self.cut(i, at, cx);
                task
            }
        };
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        let sid = stack.id;
        cx.trace.record(&Event::GoalReached {
            stack: sid,
            task: &goal,
        });
        if stack.entries.is_empty() && stack.branch.is_none() {
            stack.dead = true;
            Self::output(Some(sid), &goal, Outcome::Accomplished, cx);
        }
    }

    /// Drops the entries of stack `i` from position `keep` up, and stops what the one left on
    /// top was doing: its command is cancelled and its branches dropped.
    fn cut<P: Platform<D>, T: Trace<D>, C>(
        &mut self,
        i: usize,
        keep: usize,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        let sid = stack.id;
        let mut split = false;
        while stack.entries.len() > keep {
            if let Some(e) = stack.entries.pop() {
                claims::released(sid, &e.method, cx.trace);
                split |= e.branches > 0;
                if let Some(id) = e.waiting {
                    Self::cancel(&mut self.in_flight, sid, id, cx);
                }
            }
        }
        if let Some(top) = stack.entries.last_mut() {
            split |= core::mem::take(&mut top.branches) > 0;
            if let Some(id) = top.waiting.take() {
                Self::cancel(&mut self.in_flight, sid, id, cx);
            }
        }
        if split {
            self.kill_children(sid, cx);
        }
    }

    /// One step of branch `k` of the top entry of stack `parent`, run by sub-stack `i`.
    fn progress_branch<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        parent: StackId,
        k: u8,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        if let Some(id) = stack.branch_waiting {
            match Self::status(&mut self.in_flight, stack.id, id, cx) {
                Status::Running => return,
                Status::Failed(reason) => {
                    self.note_failure(i, reason);
                    return self.branch_failed(i, cx);
                }
                Status::Done => stack.branch_waiting = None,
            }
        }
        let frame = self
            .agenda
            .iter_mut()
            .find(|s| s.is(parent))
            .and_then(|s| s.entries.last_mut());
        let Some(frame) = frame else {
            // The parent is gone: nothing is left for this branch to run.
            if let Some(stack) = self.agenda.get_mut(i) {
                stack.dead = true;
            }
            return;
        };
        let step = frame.method.resume_branch(k, &self.state);
        self.handle(i, Origin::Branch, step, cx);
    }

    /// The status of command `id` as `Progress` sees it (traced), forgotten once final. A
    /// command still running past its due tick is cancelled and fails with
    /// [`Reason::Timeout`].
    #[inline]
    fn status<P: Platform<D>, T: Trace<D>, C>(
        in_flight: &mut InFlight<COMMANDS>,
        stack: StackId,
        id: CommandId,
        cx: &mut Context<'_, P, T, C>,
    ) -> Status {
        let at = in_flight.iter().position(|c| c.id == id);
        // The usual answer, a command still running and not yet due, found without a call:
        // what a waiting stack costs at each `Progress`.
        if let Some(flight) = at.and_then(|at| in_flight.get(at)) {
            let late = matches!((flight.due, cx.now), (Some(due), Some(now)) if reached(now, due));
            if flight.status == Status::Running && !late {
                let status = Status::Running;
                cx.trace.record(&Event::Status { stack, id, status });
                return status;
            }
        }
        Self::status_changed(in_flight, at, stack, id, cx)
    }

    /// `status` of a command that is no longer running or is late (at position `at` of the
    /// commands in flight), or that is not in flight.
    fn status_changed<P: Platform<D>, T: Trace<D>, C>(
        in_flight: &mut InFlight<COMMANDS>,
        at: Option<usize>,
        stack: StackId,
        id: CommandId,
        cx: &mut Context<'_, P, T, C>,
    ) -> Status {
        let status = match at.and_then(|at| in_flight.get(at)) {
            Some(flight) => {
                let status = match flight.status {
                    // Still running here means late.
                    Status::Running => {
                        cx.platform.cancel(id);
                        cx.trace.record(&Event::Cancel { stack, id });
                        Status::Failed(Reason::Timeout)
                    }
                    status => status,
                };
                in_flight.retain(|c| c.id != id);
                status
            }
            // Unreachable while the engine alone removes commands from the table.
            None => Status::Failed(Reason::Untracked),
        };
        cx.trace.record(&Event::Status { stack, id, status });
        status
    }
}
