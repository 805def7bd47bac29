//! SeRPE, the Sequential Refinement Planning Engine of the slides, without allocation.
//!
//! It runs the *same* method coroutines as RAE, but where RAE triggers a command, SeRPE applies
//! the command's descriptive model (`pre:` / `eff`) to a simulated state `s` and appends the
//! command to the plan π. The slides' "nondeterministically choose m ∈ Candidates" is a
//! depth-first search with backtracking: every refinement of a task is a choice point, and a
//! failure (a body's `fail`, a command whose precondition does not hold, a task without a
//! candidate) resumes the most recent choice point with its next candidate.
//!
//! A choice point is a copy of what the search needs to go back: `s`, the frames of the
//! refinement stack, and the lengths of π and of the refinement tree. Its cost, written down:
//! `size_of::<D::State>() + DEPTH * size_of::<D::Method>()` bytes and a copy of that much per
//! expanded node; at most `LEN` choice points. So the planner's memory is fixed by `DEPTH` and
//! `LEN`, whatever the problem, and the time per node grows only with the size of the state.

use crate::domain::{Coroutine, Domain, InstanceId, Instances, Kind, ModelError, Step};
use crate::engine::{Choose, FirstApplicable};
use crate::platform::{CommandId, Input, Outcome, Platform, Status};
use heapless::Vec;

/// What a planning call found.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanOutcome<D: Domain> {
    /// A plan: read it with [`Serpe::plan`] and [`Serpe::tree`].
    Found,
    /// Every choice was tried: no plan exists (within the depth bound, if it was never hit).
    NoPlan,
    /// A bound stopped the search.
    Bound(Bound),
    /// A command without a descriptive model was met; the planner cannot predict it.
    NoModel(D::Command),
    /// A body with `concurrent!` branches was met: SeRPE plans sequential bodies only (the
    /// interleaving planner, IRT, is not implemented).
    Concurrent,
}

/// Which bound stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// More nodes than allowed were expanded.
    Nodes,
    /// The refinement stack reached `DEPTH` and no plan was found without going deeper.
    Depth,
    /// The plan or the refinement tree reached `LEN`.
    Length,
}

/// One refinement in the tree: its depth (0 is the task planned for) and the instance chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Refinement<D: Domain> {
    /// Depth in the refinement tree.
    pub depth: u8,
    /// The method instance, with the parameters it was chosen with.
    pub method: D::Method,
}

#[derive(Clone)]
struct Choice<D: Domain, const DEPTH: usize> {
    state: D::State,
    stack: Vec<D::Method, DEPTH, u8>,
    plan_len: u16,
    tree_len: u16,
    task: D::Task,
    next: u16,
}

/// The planner, with room for a refinement stack of `DEPTH` frames and a plan (and tree) of
/// `LEN` entries.
pub struct Serpe<D: Domain, const DEPTH: usize, const LEN: usize> {
    state: D::State,
    stack: Vec<D::Method, DEPTH, u8>,
    choices: Vec<Choice<D, DEPTH>, LEN, u16>,
    plan: Vec<D::Command, LEN, u16>,
    tree: Vec<Refinement<D>, LEN, u16>,
    nodes: u32,
    depth_hit: bool,
}

impl<D: Domain, const DEPTH: usize, const LEN: usize> Default for Serpe<D, DEPTH, LEN> {
    fn default() -> Self {
        Self::new()
    }
}

impl<D: Domain, const DEPTH: usize, const LEN: usize> Serpe<D, DEPTH, LEN> {
    /// An idle planner.
    pub fn new() -> Self {
        const {
            assert!(DEPTH >= 1 && DEPTH <= 255, "DEPTH must be in 1..=255");
            assert!(LEN >= 1 && LEN <= 65535, "LEN must be in 1..=65535");
        };
        Serpe {
            state: D::State::default(),
            stack: Vec::new(),
            choices: Vec::new(),
            plan: Vec::new(),
            tree: Vec::new(),
            nodes: 0,
            depth_hit: false,
        }
    }

    /// The plan π of the last successful call.
    pub fn plan(&self) -> &[D::Command] {
        &self.plan
    }

    /// The refinement tree of the last successful call, in the order the refinements were
    /// made: the method instance chosen for each task.
    pub fn tree(&self) -> &[Refinement<D>] {
        &self.tree
    }

    /// The state the plan leads to.
    pub fn final_state(&self) -> &D::State {
        &self.state
    }

    /// Nodes (refinements) expanded by the last call.
    pub fn nodes(&self) -> u32 {
        self.nodes
    }

    /// SeRPE(M, A, s, τ): plans for `task` from `state`, never choosing an instance of `tried`
    /// for `task` itself, expanding at most `max_nodes` refinements.
    pub fn run(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        max_nodes: u32,
    ) -> PlanOutcome<D> {
        self.state = state.clone();
        self.stack.clear();
        self.choices.clear();
        self.plan.clear();
        self.tree.clear();
        self.nodes = 0;
        self.depth_hit = false;
        // A goal that holds already needs no plan.
        if D::holds(task, state) {
            return PlanOutcome::Found;
        }
        match self.branch(task, tried) {
            Ok(true) => {}
            Ok(false) => return PlanOutcome::NoPlan,
            Err(b) => return PlanOutcome::Bound(b),
        }
        loop {
            if self.nodes > max_nodes {
                return PlanOutcome::Bound(Bound::Nodes);
            }
            // Progress-to-finish of a goal returns as soon as s ⊨ τ: the lowest goal that holds
            // ends, with every refinement above it.
            let reached = self.stack.iter().position(|m| {
                let t = m.task();
                D::kind(&t) == Kind::Goal && D::holds(&t, &self.state)
            });
            if let Some(k) = reached {
                self.stack.truncate(k);
                continue;
            }
            let Some(top) = self.stack.last_mut() else {
                return PlanOutcome::Found;
            };
            // Progress-to-finish, one step.
            let ok = match top.resume(&self.state) {
                Step::Assign(fact) => D::apply(&mut self.state, &fact).is_ok(),
                Step::Command(command) => match self.predict(&command) {
                    Ok(()) => {
                        if self.plan.push(command).is_err() {
                            return PlanOutcome::Bound(Bound::Length);
                        }
                        true
                    }
                    Err(ModelError::NoModel) => return PlanOutcome::NoModel(command),
                    Err(_) => false,
                },
                Step::Task(sub) if D::holds(&sub, &self.state) => true,
                Step::Task(sub) => {
                    self.nodes += 1;
                    if self.stack.is_full() {
                        self.depth_hit = true;
                        false
                    } else {
                        match self.branch(&sub, &[]) {
                            Ok(found) => found,
                            Err(b) => return PlanOutcome::Bound(b),
                        }
                    }
                }
                Step::Concurrent(_) => return PlanOutcome::Concurrent,
                Step::Fail(_) => false,
                Step::Done => {
                    // A goal's body that ends without the goal fails.
                    let done = self.stack.pop().map(|m| m.task());
                    !done.is_some_and(|t| D::kind(&t) == Kind::Goal && !D::holds(&t, &self.state))
                }
            };
            if !ok && !self.backtrack(tried) {
                return if self.depth_hit {
                    PlanOutcome::Bound(Bound::Depth)
                } else {
                    PlanOutcome::NoPlan
                };
            }
        }
    }

    /// γ(s, a): the command's model applied to the simulated state, all effects evaluated in the
    /// state before it.
    fn predict(&mut self, command: &D::Command) -> Result<(), ModelError> {
        let mut next = self.state.clone();
        let mut range = Ok(());
        D::model(command, &self.state, &mut |fact| {
            if let Err(e) = D::apply(&mut next, &fact) {
                range = Err(ModelError::Range(e));
            }
        })?;
        range?;
        self.state = next;
        Ok(())
    }

    /// A choice point for `task`: its first candidate not in `exclude` is pushed.
    fn branch(&mut self, task: &D::Task, exclude: &[InstanceId]) -> Result<bool, Bound> {
        let first =
            Instances::<D>::new(task, &self.state).find(|m| !exclude.contains(&m.instance()));
        let Some(method) = first else {
            return Ok(false);
        };
        let choice = Choice {
            state: self.state.clone(),
            stack: self.stack.clone(),
            plan_len: self.plan.len() as u16,
            tree_len: self.tree.len() as u16,
            task: task.clone(),
            next: method.instance().0.saturating_add(1),
        };
        if self.choices.push(choice).is_err() {
            return Err(Bound::Length);
        }
        self.enter(method)
    }

    fn enter(&mut self, method: D::Method) -> Result<bool, Bound> {
        let depth = self.stack.len() as u8;
        if self
            .tree
            .push(Refinement {
                depth,
                method: method.clone(),
            })
            .is_err()
        {
            return Err(Bound::Length);
        }
        // The caller checked that the stack has room.
        Ok(self.stack.push(method).is_ok())
    }

    /// Resumes the most recent choice point that has a candidate left; `false` if none has.
    fn backtrack(&mut self, tried: &[InstanceId]) -> bool {
        while let Some(c) = self.choices.last_mut() {
            let exclude = if c.stack.is_empty() { tried } else { &[] };
            let next = Instances::<D>::starting_at(&c.task, &c.state, c.next)
                .find(|m| !exclude.contains(&m.instance()));
            if let Some(method) = next {
                c.next = method.instance().0.saturating_add(1);
                self.state = c.state.clone();
                self.stack = c.stack.clone();
                self.plan.truncate(c.plan_len as usize);
                self.tree.truncate(c.tree_len as usize);
                self.nodes += 1;
                return self.enter(method).unwrap_or(false);
            }
            self.choices.pop();
        }
        false
    }
}

/// Replays `plan` from `state` against the descriptive models: the state it leads to, or the
/// position of the first command that cannot be applied and why. How a plan is checked.
pub fn replay<D: Domain>(
    state: &D::State,
    plan: &[D::Command],
) -> Result<D::State, (usize, ModelError)> {
    let mut s = state.clone();
    for (k, command) in plan.iter().enumerate() {
        let mut next = s.clone();
        let mut range = Ok(());
        D::model(command, &s, &mut |fact| {
            if let Err(e) = D::apply(&mut next, &fact) {
                range = Err(ModelError::Range(e));
            }
        })
        .and(range)
        .map_err(|e| (k, e))?;
        s = next;
    }
    Ok(s)
}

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
}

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
        if replan {
            self.plans += 1;
            self.task_plans += 1;
            if self.task_plans > MAX_PLANS_PER_TASK
                || !matches!(
                    self.planner.run(&task, &self.state, &[], self.max_nodes),
                    PlanOutcome::Found
                )
            {
                return self.finish(p, &task, Outcome::FailedToAccomplish);
            }
            self.plan.clear();
            self.plan.extend(self.planner.plan().iter().cloned());
            self.next = 0;
        }
        let Some(command) = self.plan.get(self.next).cloned() else {
            return self.finish(p, &task, Outcome::Accomplished);
        };
        let id = CommandId(self.next_id);
        self.next_id = self.next_id.wrapping_add(1);
        match p.trigger(id, &command) {
            Ok(()) => self.waiting = Some((id, Status::Running)),
            Err(_) => self.waiting = Some((id, Status::Failed(0))),
        }
    }

    fn finish<P: Platform<D>>(&mut self, p: &mut P, task: &D::Task, outcome: Outcome) {
        p.report(task, outcome);
        self.task = None;
        self.plan.clear();
        self.next = 0;
    }
}
