//! Acting with lookahead (book section 3.4): RAE choosing its methods with SeRPE
//! ([`Lookahead`], REAP-style), and an actor that performs SeRPE's plans
//! ([`LookaheadActor`]: Refine-Lookahead and Refine-Lazy-Lookahead).

use super::replay::replay;
use super::serpe::{PlanOutcome, Serpe};
use crate::acting::domain::{Coroutine, Domain, InstanceId, Instances};
use crate::acting::engine::{Choose, FirstApplicable, Parents};
use crate::acting::platform::{CommandId, Input, Outcome, Platform, Reason, Status};
use heapless::Vec;

/// Acting with lookahead, REAP-style: RAE asks SeRPE, from the current ξ, which instance to
/// use for each task (excluding those already tried), and takes the root of the plan found.
/// Where the planner finds no plan or hits a bound, the default order decides.
pub struct Lookahead<D: Domain, const DEPTH: usize, const LEN: usize> {
    /// The planner and its memory.
    pub planner: Serpe<D, DEPTH, LEN>,
    /// The node bound of each planning call.
    pub max_nodes: u32,
    /// Choices made by a plan.
    pub planned: u32,
    /// Choices left to the default order.
    pub fallbacks: u32,
}

impl<D: Domain, const DEPTH: usize, const LEN: usize> Lookahead<D, DEPTH, LEN> {
    /// Lookahead with at most `max_nodes` expanded per choice.
    pub fn new(max_nodes: u32) -> Self {
        Lookahead {
            planner: Serpe::new(),
            max_nodes,
            planned: 0,
            fallbacks: 0,
        }
    }
}

impl<D: Domain, const DEPTH: usize, const LEN: usize> Choose<D> for Lookahead<D, DEPTH, LEN> {
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method> {
        if matches!(
            self.planner.run(task, state, tried, self.max_nodes),
            PlanOutcome::Found
        ) {
            if let Some(root) = self.planner.tree().first() {
                self.planned += 1;
                return Some(root.method.clone());
            }
        }
        self.fallbacks += 1;
        <FirstApplicable as Choose<D>>::choose(&mut FirstApplicable, task, state, tried)
    }

    /// The same, leaving out the instances whose objects other stacks hold: SeRPE plans
    /// without them, as if they were tried (past [`HELD_EXCLUDED`] of them, the default order
    /// decides).
    fn choose_within(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        parents: Parents<'_, D>,
    ) -> Option<D::Method> {
        if !D::RESERVES {
            return self.choose(task, state, tried);
        }
        let mut exclude: Vec<InstanceId, HELD_EXCLUDED, u8> = Vec::new();
        let held = Instances::<D>::new(task, state).filter(|m| !parents.free(m));
        let room = tried
            .iter()
            .copied()
            .chain(held.map(|m| m.instance()))
            .all(|id| exclude.push(id).is_ok());
        if room {
            if let Some(m) = self.choose(task, state, &exclude) {
                return Some(m);
            }
        }
        FirstApplicable.choose_within(task, state, tried, parents)
    }
}

/// The most instances [`Lookahead`] leaves out of one plan, tried and held together.
pub const HELD_EXCLUDED: usize = 32;

/// Which of the book's lookahead acting loops a [`LookaheadActor`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LookaheadMode {
    /// Refine-Lookahead: plan from the observed state before every command, perform the plan's
    /// first command.
    Eager,
    /// Refine-Lazy-Lookahead: plan once, perform the plan's commands while simulating the rest
    /// from the observed state says it still works; plan again when it does not.
    Lazy,
}

/// An actor that performs SeRPE's plans for one external task at a time (book section 3.4),
/// instead of refining with RAE. It acts through any [`Platform`], like [`crate::Rae`].
pub struct LookaheadActor<D: Domain, const DEPTH: usize, const LEN: usize> {
    planner: Serpe<D, DEPTH, LEN>,
    mode: LookaheadMode,
    max_nodes: u32,
    state: D::State,
    task: Option<D::Task>,
    plan: Vec<D::Command, LEN, u16>,
    next: usize,
    waiting: Option<(CommandId, Status)>,
    next_id: u16,
    /// Calls of the planner so far.
    pub plans: u32,
    /// Calls of the planner for the current task.
    task_plans: u32,
}

/// The most plans one task may take before it is given up: a command that keeps failing while
/// the models say it should work would otherwise be replanned forever.
pub const MAX_PLANS_PER_TASK: u32 = 32;

impl<D: Domain, const DEPTH: usize, const LEN: usize> LookaheadActor<D, DEPTH, LEN> {
    /// An idle actor in `mode`, from the state `xi`, expanding at most `max_nodes` per plan.
    pub fn new(mode: LookaheadMode, xi: D::State, max_nodes: u32) -> Self {
        LookaheadActor {
            planner: Serpe::new(),
            mode,
            max_nodes,
            state: xi,
            task: None,
            plan: Vec::new(),
            next: 0,
            waiting: None,
            next_id: 0,
            plans: 0,
            task_plans: 0,
        }
    }

    /// The actor's state ξ.
    pub fn state(&self) -> &D::State {
        &self.state
    }

    /// Whether it has no task.
    pub fn is_idle(&self) -> bool {
        self.task.is_none()
    }

    /// One step: read the platform's inputs; then, for the current task, wait for the command
    /// in flight, (re)plan as the mode says, and trigger the plan's next command, or report the
    /// task's outcome.
    pub fn step<P: Platform<D>>(&mut self, p: &mut P) {
        self.read(p);
        let Some(task) = self.task.clone() else {
            return;
        };
        let mut replan = self.plan.is_empty() && self.next == 0;
        if let Some((_, status)) = self.waiting {
            match status {
                Status::Running => return,
                Status::Failed(_) => replan = true,
                Status::Done => {
                    self.next += 1;
                    replan |= match self.mode {
                        LookaheadMode::Eager => true,
                        // Simulate(ξ, τ, π): does the rest of the plan still apply?
                        LookaheadMode::Lazy => {
                            replay::<D>(&self.state, &self.plan[self.next..]).is_err()
                        }
                    };
                }
            }
            self.waiting = None;
        }
        if replan && !self.replan(&task) {
            return self.finish(p, &task, Outcome::FailedToAccomplish);
        }
        let Some(command) = self.plan.get(self.next).cloned() else {
            return self.finish(p, &task, Outcome::Accomplished);
        };
        let id = CommandId(self.next_id);
        self.next_id = self.next_id.wrapping_add(1);
        match p.trigger(id, &command) {
            Ok(()) => self.waiting = Some((id, Status::Running)),
            Err(_) => self.waiting = Some((id, Status::Failed(Reason::Refused))),
        }
    }

    /// Takes in what the platform reports: a new task, the status of the command in flight,
    /// observed facts, a cancellation.
    fn read<P: Platform<D>>(&mut self, p: &mut P) {
        while let Some(input) = p.poll() {
            match input {
                Input::Task(t) if self.task.is_none() => {
                    self.task = Some(t);
                    self.task_plans = 0;
                    self.plan.clear();
                    self.next = 0;
                }
                // One task at a time: another one is refused.
                Input::Task(t) => p.report(&t, Outcome::FailedToAddress),
                Input::Status(id, status) => {
                    if let Some((w, s)) = &mut self.waiting {
                        if *w == id {
                            *s = status;
                        }
                    }
                }
                Input::Fact(f) => {
                    let _ = D::apply(&mut self.state, &f);
                }
                Input::Cancel(t) if self.task.as_ref() == Some(&t) => {
                    if let Some((id, Status::Running)) = self.waiting.take() {
                        p.cancel(id);
                    }
                    self.finish(p, &t, Outcome::Cancelled);
                }
                // Suspension and deadlines are the refinement engine's; this actor runs one
                // task straight through.
                Input::Cancel(_) | Input::Suspend(_) | Input::Resume(_) | Input::Deadline(..) => {}
            }
        }
    }

    /// Plans for `task` from ξ; `false` when no plan is found or the task has used up its plans.
    fn replan(&mut self, task: &D::Task) -> bool {
        self.plans += 1;
        self.task_plans += 1;
        if self.task_plans > MAX_PLANS_PER_TASK
            || !matches!(
                self.planner.run(task, &self.state, &[], self.max_nodes),
                PlanOutcome::Found
            )
        {
            return false;
        }
        self.plan.clear();
        self.plan.extend(self.planner.plan().iter().cloned());
        self.next = 0;
        true
    }

    fn finish<P: Platform<D>>(&mut self, p: &mut P, task: &D::Task, outcome: Outcome) {
        p.report(task, outcome);
        self.task = None;
        self.plan.clear();
        self.next = 0;
    }
}
