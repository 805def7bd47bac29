//! `Retry(stack)`, and the paths by which a failure reaches it.
//!
//! ```text
//! Retry(stack)
//!   (τ, m, i, tried) ← pop(stack)
//!   tried ← tried ∪ {m}
//!   Candidates ← Instances(M, τ, ξ) \ tried
//!   if Candidates ≠ ∅ then do
//!     arbitrarily choose m' ∈ Candidates
//!     stack ← push((τ, m', nil, tried), stack)
//!   else do
//!     if stack ≠ ∅ then Retry(stack)
//!     else do
//!       output("failed to accomplish" τ)
//!       Agenda ← Agenda \ stack
//! ```
//!
//! The recursion `Retry(stack)` is a loop, cut after [`RETRY_POPS`] pops: a deeper failure
//! goes on at the stack's next `Progress` (the entry left on top marked `failed`), so one
//! `Progress` scans for candidates a bounded number of times whatever `DEPTH` is; meanwhile the
//! other stacks progress and inputs are read, and each pop chooses in the state then current.
//!
//! A failure enters here by one of three doors:
//! - [`Rae::method_failed`]: a body failed (`fail`, a value out of range, a goal not reached,
//!   a stop condition, a failed branch): traced with its cause, then as a failed step;
//! - [`Rae::step_failed`]: a step could not be carried out (no candidate, no room, a command
//!   refused or failed): `Retry` for a stack's own entry, the branch's failure for a branch;
//! - [`Rae::branch_failed`]: a branch failed: its siblings are dropped and the method that
//!   split fails in the parent stack.

use super::choose::Stacked;
use super::claims::{self, Others};
use super::{Choose, Context, Counters, Entry, Origin, Parents, Rae, Stack, RETRY_POPS};
use crate::acting::domain::{Coroutine, Domain, Failure};
use crate::acting::platform::{Outcome, Platform};
use crate::acting::reserve::Held;
use crate::acting::trace::{Capacity, Event, Trace};

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    /// The method whose step stack `i` ran (`from` its top entry or its branch) failed with
    /// `failure`: traced, then handled as a failed step.
    pub(super) fn method_failed<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        from: Origin,
        failure: Failure,
        cx: &mut Context<'_, P, T, C>,
    ) {
        if let (Some(stack), Some(method)) = (self.id_at(i), self.method_of(i, from)) {
            cx.trace.record(&Event::Fail {
                stack,
                method,
                failure,
            });
        }
        self.step_failed(i, from, cx);
    }

    /// A step of stack `i` failed: `Retry(stack)` if it was the top entry's, else the branch
    /// the sub-stack runs fails.
    pub(super) fn step_failed<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        from: Origin,
        cx: &mut Context<'_, P, T, C>,
    ) {
        match from {
            Origin::Top => self.retry(i, cx),
            Origin::Branch => self.branch_failed(i, cx),
        }
    }

    /// `Retry(stack)` for stack `i`, [`RETRY_POPS`] entries at most in this `Progress`. With
    /// nothing left to retry, an external task's stack outputs "failed to accomplish" and
    /// leaves the agenda; a sub-stack fails its branch.
    pub(super) fn retry<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        cx: &mut Context<'_, P, T, C>,
    ) {
        // The stack retried apart from the others, whose claims its choice must leave.
        let Some((stack, others)) = Others::apart(&mut self.agenda, i) else {
            return;
        };
        let Some(task) = stack.retry(&self.state, &mut self.counters, &others, cx) else {
            return;
        };
        if stack.branch.is_some() {
            self.branch_failed(i, cx);
        } else {
            stack.dead = true;
            let (id, why) = (stack.id, stack.failure);
            Self::output_why(Some(id), &task, Outcome::FailedToAccomplish, why, cx);
        }
    }

    /// The branch sub-stack `i` runs failed: drop it and its siblings, and fail the method
    /// that split.
    pub(super) fn branch_failed<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(((parent, _), why)) = self
            .agenda
            .get(i)
            .and_then(|s| Some((s.branch?, s.failure)))
        else {
            return;
        };
        self.kill(i, cx);
        self.kill_children(parent, cx);
        let Some(pi) = self.position_of(parent) else {
            return;
        };
        if let Some(stack) = self.agenda.get_mut(pi) {
            stack.failure = why.or(stack.failure);
            if let Some(top) = stack.entries.last_mut() {
                top.branches = 0;
            }
        }
        self.method_failed(pi, Origin::Top, Failure::Branch, cx);
    }

    /// The method whose step stack `i` runs: its top entry's, or for a branch its parent's.
    fn method_of(&self, i: usize, from: Origin) -> Option<&D::Method> {
        let stack = self.agenda.get(i)?;
        let stack = match from {
            Origin::Top => stack,
            Origin::Branch => {
                let (parent, _) = stack.branch?;
                self.agenda.iter().find(|s| s.is(parent))?
            }
        };
        stack.entries.last().map(|e| &e.method)
    }
}

impl<D: Domain, const DEPTH: usize, const TRIED: usize> Stack<D, DEPTH, TRIED> {
    /// The popping and choosing of `Retry`: pop the failed entry, add its instance to `tried`,
    /// and push an untried instance of the same task chosen in the *current* state `xi`; with
    /// none left, retry the entry below, up to [`RETRY_POPS`] entries in one call (then the
    /// top entry left is marked `failed`, and the stack's next `Progress` calls again).
    /// Returns the task of the last entry popped when the stack ran out of entries.
    fn retry<P, T: Trace<D>, C: Choose<D>>(
        &mut self,
        xi: &D::State,
        counters: &mut Counters,
        others: &dyn Held,
        cx: &mut Context<'_, P, T, C>,
    ) -> Option<D::Task> {
        // (τ, m, i, tried) ← pop(stack). The failed entry is worked on in place and replaced
        // by its successor, or dropped: moving entries out costs a copy each.
        let mut pops = RETRY_POPS;
        loop {
            let depth = self.entries.len().saturating_sub(1);
            let (failed, below) = self.entries.split_last_mut()?;
            let task = failed.method.task();
            // tried ← tried ∪ {m}
            let room = failed.tried.push(failed.method.instance()).is_ok();
            cx.trace.record(&Event::Retry {
                stack: self.id,
                task: &task,
                failed: &failed.method,
                tried: failed.tried.len(),
            });
            claims::released(self.id, &failed.method, cx.trace);
            // Candidates ← Instances(M, τ, ξ) \ tried
            let next = if room {
                let parents = Stacked(below);
                let parents = Parents::holding(&parents, others);
                claims::choose_free(cx.chooser, &task, xi, &failed.tried, parents)
            } else {
                counters.capacity += 1;
                cx.trace.record(&Event::Capacity {
                    stack: Some(self.id),
                    capacity: Capacity::Tried,
                });
                None
            };
            // if Candidates ≠ ∅ then stack ← push((τ, m', nil, tried), stack)
            if let Some(method) = next {
                cx.trace.record(&Event::Push {
                    stack: self.id,
                    depth,
                    task: &task,
                    method: &method,
                    retry: true,
                });
                claims::claimed(self.id, &method, cx.trace);
                let tried = core::mem::take(&mut failed.tried);
                *failed = Entry::fresh(method, tried);
                self.watch |= failed.goal || failed.stop;
                return None;
            }
            // else if stack ≠ ∅ then Retry(stack): the entry below is popped next, in this
            // Progress while it has popped fewer than RETRY_POPS, else at the stack's next one
            // (marked `failed` until then).
            pops -= 1;
            let paused = below.last_mut().map(|next| {
                next.failed = pops == 0;
                next.failed
            });
            self.entries.truncate(depth);
            match paused {
                None => return Some(task),
                Some(true) => return None,
                Some(false) => {}
            }
        }
    }
}
