//! `case type(m[i])`: what `Progress` does with the step a body reached, one function per kind.
//!
//! ```text
//! assignment: update ξ according to m[i]; return
//! command: trigger command m[i]; return
//! task or goal: τ' ← m[i]; Candidates ← Instances(M, τ', ξ)
//!   if Candidates = ∅ then Retry(stack)
//!   else arbitrarily choose m' ∈ Candidates; stack ← push((τ', m', nil, ∅), stack)
//! ```
//!
//! Beside the slides' kinds: `concurrent!` splits the stack and its branches join it;
//! `wait_until` and `suspend` wait; `fail` fails the method; the body's end pops its entry.

use super::choose::Stacked;
use super::claims;
use super::{insert, Choose, Context, Entry, Flight, Origin, Parents, Rae, Stack};
use crate::acting::domain::{Coroutine, Domain, Failure, Step};
use crate::acting::platform::{ErrorKind, Outcome, Platform, PlatformError, Reason, Status};
use crate::acting::trace::{Capacity, Event, Trace};
use heapless::Vec;

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    /// Carries out the step that the body of stack `i`'s top entry, or the branch the
    /// sub-stack `i` runs, reached (`from` says which).
    pub(super) fn handle<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        from: Origin,
        step: Step<D>,
        cx: &mut Context<'_, P, T, C>,
    ) {
        match step {
            Step::Assign(fact) => self.assign(i, from, &fact, cx),
            Step::Command(command) => self.trigger(i, from, &command, cx),
            Step::Task(sub) => self.refine(i, from, &sub, cx),
            // Refused at compile time; a branch that still asks fails.
            Step::Concurrent(_) if from == Origin::Branch => {
                self.method_failed(i, from, Failure::Fail, cx)
            }
            Step::Concurrent(n) => self.split(i, n, cx),
            // wait_until: nothing this Progress; the frame tests again at the next one.
            Step::Wait => {}
            Step::Suspend => {
                if let Some(root) = self.agenda.get(i).map(|s| s.root.clone()) {
                    self.suspend(&root, true, cx);
                }
            }
            Step::Fail(failure) => self.method_failed(i, from, failure, cx),
            Step::Done => match from {
                Origin::Top => self.done(i, cx),
                Origin::Branch => self.join(i, cx),
            },
        }
    }

    /// assignment: update ξ according to m[i].
    fn assign<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        from: Origin,
        fact: &D::Fact,
        cx: &mut Context<'_, P, T, C>,
    ) {
        match D::apply(&mut self.state, fact) {
            Ok(()) => {
                if let Some(stack) = self.id_at(i) {
                    cx.trace.record(&Event::Assign { stack, fact });
                }
            }
            Err(e) => self.method_failed(i, from, Failure::Range(e), cx),
        }
    }

    /// command: trigger command m[i]. A command that finds no room, or that the platform
    /// refuses, fails its step.
    fn trigger<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        from: Origin,
        command: &D::Command,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(sid) = self.id_at(i) else {
            return;
        };
        let id = Self::fresh_command_id(&mut self.next_command, &self.in_flight);
        let ticks = D::timeout(command).or(self.default_timeout);
        let due = cx
            .now
            .zip(ticks)
            .map(|(now, ticks)| now.wrapping_add(ticks));
        let flight = Flight {
            id,
            status: Status::Running,
            due,
        };
        if self.in_flight.push(flight).is_err() {
            self.out_of(Some(sid), Capacity::Commands, cx);
            return self.step_failed(i, from, cx);
        }
        match cx.platform.trigger(id, command) {
            Ok(()) => {
                if let Some(stack) = self.agenda.get_mut(i) {
                    stack.wait_for(id, from);
                    // A failed command fails its entry, whose retry discards this.
                    if let Some(top) = stack.entries.last_mut().filter(|_| from == Origin::Top) {
                        top.cost = top
                            .cost
                            .saturating_add(u32::from(D::cost_in(command, &self.state)));
                    }
                }
                cx.trace.record(&Event::Trigger {
                    stack: sid,
                    id,
                    command,
                });
            }
            Err(e) => {
                self.in_flight.pop();
                cx.trace.record(&Event::TriggerFailed {
                    stack: sid,
                    command,
                    error: e.kind(),
                });
                let why = match e.kind() {
                    ErrorKind::Link => Reason::LinkLost,
                    _ => Reason::Refused,
                };
                self.note_failure(i, why);
                self.step_failed(i, from, cx);
            }
        }
    }

    /// task or goal: refine `sub` with a candidate pushed on stack `i`; a goal that already
    /// holds needs nothing.
    fn refine<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        from: Origin,
        sub: &D::Task,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(sid) = self.id_at(i) else {
            return;
        };
        if D::holds(sub, &self.state) {
            return cx.trace.record(&Event::GoalReached {
                stack: sid,
                task: sub,
            });
        }
        // Candidates ← Instances(M, τ', ξ); if Candidates = ∅ then Retry(stack)
        let own = self.agenda.get(i);
        let entries = own.map_or(&[][..], |s| &s.entries[..]);
        let parents = Stacked(entries);
        let others = claims::Others::of(&self.agenda, own);
        let parents = Parents::holding(&parents, &others);
        let chosen = claims::choose_free(cx.chooser, sub, &self.state, &[], parents);
        let Some(method) = chosen else {
            cx.trace.record(&Event::NoCandidate {
                stack: sid,
                task: sub,
            });
            return self.step_failed(i, from, cx);
        };
        if self.agenda.get(i).is_some_and(|s| s.entries.is_full()) {
            self.out_of(Some(sid), Capacity::Depth, cx);
            return self.step_failed(i, from, cx);
        }
        // stack ← push((τ', m', nil, ∅), stack)
        if let Some(stack) = self.agenda.get_mut(i) {
            cx.trace.record(&Event::Push {
                stack: sid,
                depth: stack.entries.len(),
                task: sub,
                method: &method,
                retry: false,
            });
            claims::claimed(sid, &method, cx.trace);
            stack.push(Entry::fresh(method, Vec::new()));
        }
    }

    /// `concurrent!`: the top entry of stack `i` splits into `n` sub-stacks, one per branch,
    /// placed right after it on the agenda.
    fn split<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        n: u8,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        let (sid, root, rank, suspended) =
            (stack.id, stack.root.clone(), stack.rank, stack.suspended);
        if self.agenda.capacity() - self.agenda.len() < n as usize {
            self.out_of(Some(sid), Capacity::Stacks, cx);
            return self.retry(i, cx);
        }
        if let Some(top) = self.agenda.get_mut(i).and_then(|s| s.entries.last_mut()) {
            top.branches = n;
        }
        let mut first = None;
        for k in 1..=n {
            let id = self.fresh_stack_id();
            first.get_or_insert(id);
            let sub = Stack {
                id,
                root: root.clone(),
                rank,
                suspended,
                deadline: None,
                dead: false,
                watch: false,
                branch: Some((sid, k)),
                branch_waiting: None,
                entries: Vec::new(),
                failure: None,
            };
            // Room was checked above.
            let _ = insert(&mut self.agenda, i + k as usize, sub);
        }
        cx.trace.record(&Event::Split {
            stack: sid,
            first: first.unwrap_or(sid),
            count: n,
        });
    }

    /// A branch ended: sub-stack `i` leaves the agenda, and its parent waits for one branch
    /// fewer.
    fn join<P, T: Trace<D>, C>(&mut self, i: usize, cx: &mut Context<'_, P, T, C>) {
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        stack.dead = true;
        let parent = stack.branch;
        cx.trace.record(&Event::Joined { stack: stack.id });
        if let Some((parent, _)) = parent {
            if let Some(top) = self
                .agenda
                .iter_mut()
                .find(|s| s.is(parent))
                .and_then(|s| s.entries.last_mut())
            {
                top.branches = top.branches.saturating_sub(1);
            }
        }
    }

    /// if i is the last step of m then pop(stack); an external task whose stack empties is
    /// accomplished. A method for a goal that ends without it fails.
    fn done<P: Platform<D>, T: Trace<D>, C: Choose<D>>(
        &mut self,
        i: usize,
        cx: &mut Context<'_, P, T, C>,
    ) {
        let Some(stack) = self.agenda.get_mut(i) else {
            return;
        };
        let sid = stack.id;
        let Some(top) = stack.entries.last() else {
            return;
        };
        if top.goal && !D::holds(&top.method.task(), &self.state) {
            return self.method_failed(i, Origin::Top, Failure::GoalNotReached, cx);
        }
        if let Some(done) = stack.entries.pop() {
            if let Some(parent) = stack.entries.last_mut() {
                parent.cost = parent.cost.saturating_add(done.cost);
            }
            cx.trace.record(&Event::Pop {
                stack: sid,
                method: &done.method,
            });
            claims::released(sid, &done.method, cx.trace);
            if stack.entries.is_empty() && stack.branch.is_none() {
                stack.dead = true;
                Self::output(Some(sid), &done.method.task(), Outcome::Accomplished, cx);
            }
        }
    }
}
