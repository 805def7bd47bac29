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

use crate::acting::domain::{Coroutine, Domain, InstanceId, Instances, Kind, ModelError, Step};
use crate::acting::engine::{Choose, FirstApplicable};
use crate::acting::platform::{CommandId, Input, Outcome, Platform, Reason, Status};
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

/// A line of refinement: the main one, or a branch of a `concurrent!`. A branch thread whose
/// frames are done runs its branch of the parent thread's top frame.
struct Thread<D: Domain, const DEPTH: usize> {
    frames: Vec<D::Method, DEPTH, u8>,
    /// For a branch: the parent thread and the branch number (from 1).
    branch: Option<(u8, u8)>,
    /// Branches of the top frame's `concurrent!` still running.
    open: u8,
    done: bool,
}

// By hand: a derive would ask `D: Clone` of the domain marker itself.
impl<D: Domain, const DEPTH: usize> Clone for Thread<D, DEPTH> {
    fn clone(&self) -> Self {
        Thread {
            frames: self.frames.clone(),
            branch: self.branch,
            open: self.open,
            done: self.done,
        }
    }
}

impl<D: Domain, const DEPTH: usize> Thread<D, DEPTH> {
    fn main() -> Self {
        Thread {
            frames: Vec::new(),
            branch: None,
            open: 0,
            done: false,
        }
    }
}

/// What a choice point chooses among.
enum Pick<D: Domain> {
    /// The instances of `task`, from instance number `next`, for thread `thread`.
    Method {
        task: D::Task,
        next: u16,
        thread: u8,
    },
    /// Which runnable thread takes the next step (IRT): those not yet tried, as a bit set.
    Thread { tried: u8 },
}

struct Choice<D: Domain, const DEPTH: usize, const THREADS: usize> {
    state: D::State,
    threads: Vec<Thread<D, DEPTH>, THREADS, u8>,
    plan_len: u16,
    tree_len: u16,
    pick: Pick<D>,
}

/// The planner, with room for refinement stacks of `DEPTH` frames, a plan (and tree, and
/// choice points) of `LEN` entries, and `THREADS` lines of refinement at once: the body and the
/// branches of its `concurrent!` (1 for SeRPE alone). [`Serpe::run`] is SeRPE: a `concurrent!`
/// met there is refused; [`Serpe::run_interleaved`] is IRT, which may interleave the branches'
/// steps.
pub struct Serpe<D: Domain, const DEPTH: usize, const LEN: usize, const THREADS: usize = 1> {
    state: D::State,
    threads: Vec<Thread<D, DEPTH>, THREADS, u8>,
    active: u8,
    interleave: Option<bool>,
    choices: Vec<Choice<D, DEPTH, THREADS>, LEN, u16>,
    plan: Vec<D::Command, LEN, u16>,
    tree: Vec<Refinement<D>, LEN, u16>,
    nodes: u32,
    depth_hit: bool,
}

impl<D: Domain, const DEPTH: usize, const LEN: usize, const THREADS: usize> Default
    for Serpe<D, DEPTH, LEN, THREADS>
{
    fn default() -> Self {
        Self::new()
    }
}

/// How planning goes on after a step.
enum Next {
    Go,
    Fail,
}

impl<D: Domain, const DEPTH: usize, const LEN: usize, const THREADS: usize>
    Serpe<D, DEPTH, LEN, THREADS>
{
    /// An idle planner.
    pub fn new() -> Self {
        const {
            assert!(DEPTH >= 1 && DEPTH <= 255, "DEPTH must be in 1..=255");
            assert!(LEN >= 1 && LEN <= 65535, "LEN must be in 1..=65535");
            assert!(THREADS >= 1 && THREADS <= 8, "THREADS must be in 1..=8");
        };
        Serpe {
            state: D::State::default(),
            threads: Vec::new(),
            active: 0,
            interleave: None,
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

    /// Nodes (refinements and interleaving choices) expanded by the last call.
    pub fn nodes(&self) -> u32 {
        self.nodes
    }

    /// SeRPE(M, A, s, τ): plans for `task` from `state`, never choosing an instance of `tried`
    /// for `task` itself, expanding at most `max_nodes` nodes. A body with `concurrent!`
    /// branches is refused ([`PlanOutcome::Concurrent`]), as in the slides.
    pub fn run(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        max_nodes: u32,
    ) -> PlanOutcome<D> {
        self.interleave = None;
        self.search(task, state, tried, max_nodes)
    }

    /// IRT: SeRPE that follows `concurrent!` branches, each keeping its own order. With
    /// `interleave`, the search also chooses which branch takes each step; without, the branches
    /// run one after the other, as a sequential planner would.
    pub fn run_interleaved(
        &mut self,
        task: &D::Task,
        state: &D::State,
        interleave: bool,
        max_nodes: u32,
    ) -> PlanOutcome<D> {
        self.interleave = Some(interleave);
        self.search(task, state, &[], max_nodes)
    }

    fn search(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        max_nodes: u32,
    ) -> PlanOutcome<D> {
        self.state = state.clone();
        self.threads.clear();
        let _ = self.threads.push(Thread::main());
        self.active = 0;
        self.choices.clear();
        self.plan.clear();
        self.tree.clear();
        self.nodes = 0;
        self.depth_hit = false;
        // A goal that holds already needs no plan.
        if D::holds(task, state) {
            return PlanOutcome::Found;
        }
        match self.branch(0, task, tried) {
            Ok(true) => {}
            Ok(false) => return PlanOutcome::NoPlan,
            Err(b) => return PlanOutcome::Bound(b),
        }
        loop {
            if self.nodes > max_nodes {
                return PlanOutcome::Bound(Bound::Nodes);
            }
            if self.monitor() {
                if !self.backtrack(tried) {
                    return self.exhausted();
                }
                continue;
            }
            if self
                .threads
                .first()
                .is_none_or(|t| t.frames.is_empty() && t.open == 0)
            {
                return PlanOutcome::Found;
            }
            let Some(t) = self.pick_thread() else {
                // Nothing can move: a thread waits for branches that cannot run.
                if !self.backtrack(tried) {
                    return self.exhausted();
                }
                continue;
            };
            let next = match self.step(t) {
                Ok(n) => n,
                Err(outcome) => return outcome,
            };
            if matches!(next, Next::Fail) && !self.backtrack(tried) {
                return self.exhausted();
            }
        }
    }

    fn exhausted(&self) -> PlanOutcome<D> {
        if self.depth_hit {
            PlanOutcome::Bound(Bound::Depth)
        } else {
            PlanOutcome::NoPlan
        }
    }

    /// Progress-to-finish of a goal returns as soon as s ⊨ τ: in each thread, the lowest goal
    /// frame that holds ends, with every frame above it. Returns whether a method's `stop:`
    /// condition holds, which fails it.
    fn monitor(&mut self) -> bool {
        let state = &self.state;
        if self
            .threads
            .iter()
            .any(|th| th.frames.iter().any(|m| m.has_stop() && m.stopped(state)))
        {
            return true;
        }
        for th in self.threads.iter_mut() {
            let reached = th.frames.iter().position(|m| {
                let t = m.task();
                D::kind(&t) == Kind::Goal && D::holds(&t, state)
            });
            if let Some(k) = reached {
                th.frames.truncate(k);
                th.open = 0;
            }
        }
        false
    }

    fn runnable(&self, t: usize) -> bool {
        let th = &self.threads[t];
        !th.done && th.open == 0 && (!th.frames.is_empty() || th.branch.is_some())
    }

    /// The thread to take the next step. Interleaving, with several runnable threads, this is a
    /// choice point: the active thread first, the others on backtracking.
    fn pick_thread(&mut self) -> Option<usize> {
        let runnable: Vec<usize, THREADS, u8> = (0..self.threads.len())
            .filter(|t| self.runnable(*t))
            .collect();
        let first = if runnable.contains(&(self.active as usize)) {
            self.active as usize
        } else {
            *runnable.first()?
        };
        if self.interleave == Some(true) && runnable.len() > 1 {
            self.nodes += 1;
            let choice = Choice {
                state: self.state.clone(),
                threads: self.threads.clone(),
                plan_len: self.plan.len() as u16,
                tree_len: self.tree.len() as u16,
                pick: Pick::Thread { tried: 1 << first },
            };
            if self.choices.push(choice).is_err() {
                return None;
            }
        }
        self.active = first as u8;
        Some(first)
    }

    /// One step of thread `t`: its top frame, or for a branch thread its branch of the parent.
    #[allow(clippy::too_many_lines)] // 89 lines: the planners are split on their own
    fn step(&mut self, t: usize) -> Result<Next, PlanOutcome<D>> {
        let step = if let Some(top) = self.threads[t].frames.last_mut() {
            top.resume(&self.state)
        } else {
            let Some((parent, k)) = self.threads[t].branch else {
                return Ok(Next::Fail);
            };
            match self.threads[parent as usize].frames.last_mut() {
                Some(frame) => frame.resume_branch(k, &self.state),
                None => return Ok(Next::Fail),
            }
        };
        let virtual_level = self.threads[t].frames.is_empty();
        Ok(match step {
            Step::Assign(fact) => {
                if D::apply(&mut self.state, &fact).is_ok() {
                    Next::Go
                } else {
                    Next::Fail
                }
            }
            Step::Command(command) => match self.predict(&command) {
                Ok(()) => {
                    if self.plan.push(command).is_err() {
                        return Err(PlanOutcome::Bound(Bound::Length));
                    }
                    Next::Go
                }
                Err(ModelError::NoModel) => return Err(PlanOutcome::NoModel(command)),
                Err(_) => Next::Fail,
            },
            Step::Task(sub) if D::holds(&sub, &self.state) => Next::Go,
            Step::Task(sub) => {
                self.nodes += 1;
                if self.threads[t].frames.is_full() {
                    self.depth_hit = true;
                    Next::Fail
                } else {
                    match self.branch(t, &sub, &[]) {
                        Ok(true) => Next::Go,
                        Ok(false) => Next::Fail,
                        Err(b) => return Err(PlanOutcome::Bound(b)),
                    }
                }
            }
            Step::Concurrent(n) => {
                if self.interleave.is_none() || virtual_level {
                    return Err(PlanOutcome::Concurrent);
                }
                if self.threads.len() + n as usize > THREADS {
                    return Err(PlanOutcome::Bound(Bound::Length));
                }
                self.threads[t].open = n;
                for k in 1..=n {
                    let _ = self.threads.push(Thread {
                        frames: Vec::new(),
                        branch: Some((t as u8, k)),
                        open: 0,
                        done: false,
                    });
                }
                // Branches run in order unless the search interleaves them.
                self.active = (self.threads.len() - n as usize) as u8;
                Next::Go
            }
            // Nothing else changes a simulated state: a wait that does not hold now never will.
            Step::Wait => Next::Fail,
            // A plan does not wait for the platform to resume it.
            Step::Suspend => Next::Go,
            Step::Fail(_) => Next::Fail,
            Step::Done if virtual_level => {
                // A branch ended: its parent waits for one branch fewer.
                self.threads[t].done = true;
                if let Some((parent, _)) = self.threads[t].branch {
                    let p = &mut self.threads[parent as usize];
                    p.open = p.open.saturating_sub(1);
                    if p.open == 0 {
                        self.threads.retain(|th| {
                            !(th.done && th.branch.is_some_and(|(of, _)| of == parent))
                        });
                        self.active = parent;
                    }
                }
                Next::Go
            }
            Step::Done => {
                // A goal's body that ends without the goal fails.
                let done = self.threads[t].frames.pop().map(|m| m.task());
                if done.is_some_and(|t| D::kind(&t) == Kind::Goal && !D::holds(&t, &self.state)) {
                    Next::Fail
                } else {
                    Next::Go
                }
            }
        })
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

    /// A choice point for `task` in thread `t`: its first candidate not in `exclude` is pushed.
    fn branch(&mut self, t: usize, task: &D::Task, exclude: &[InstanceId]) -> Result<bool, Bound> {
        let first =
            Instances::<D>::new(task, &self.state).find(|m| !exclude.contains(&m.instance()));
        let Some(method) = first else {
            return Ok(false);
        };
        let choice = Choice {
            state: self.state.clone(),
            threads: self.threads.clone(),
            plan_len: self.plan.len() as u16,
            tree_len: self.tree.len() as u16,
            pick: Pick::Method {
                task: task.clone(),
                next: method.instance().0.saturating_add(1),
                thread: t as u8,
            },
        };
        if self.choices.push(choice).is_err() {
            return Err(Bound::Length);
        }
        self.enter(t, method)
    }

    fn enter(&mut self, t: usize, method: D::Method) -> Result<bool, Bound> {
        let depth = self.threads[t].frames.len() as u8;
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
        self.active = t as u8;
        // The caller checked that the stack has room.
        Ok(self.threads[t].frames.push(method).is_ok())
    }

    /// Resumes the most recent choice point that has an alternative left; `false` if none has.
    fn backtrack(&mut self, tried: &[InstanceId]) -> bool {
        while let Some(c) = self.choices.last_mut() {
            let alternative = match &mut c.pick {
                Pick::Method { task, next, thread } => {
                    let root =
                        *thread == 0 && c.threads.first().is_some_and(|t| t.frames.is_empty());
                    let exclude = if root { tried } else { &[] };
                    Instances::<D>::starting_at(task, &c.state, *next)
                        .find(|m| !exclude.contains(&m.instance()))
                        .map(|m| {
                            *next = m.instance().0.saturating_add(1);
                            (Some(m), *thread)
                        })
                }
                Pick::Thread { tried: mask } => {
                    let th = &c.threads;
                    let runnable = |t: usize| {
                        let x = &th[t];
                        !x.done && x.open == 0 && (!x.frames.is_empty() || x.branch.is_some())
                    };
                    let next = (0..th.len()).find(|t| *mask & (1 << t) == 0 && runnable(*t));
                    next.map(|t| {
                        *mask |= 1 << t;
                        (None, t as u8)
                    })
                }
            };
            if let Some((method, thread)) = alternative {
                self.state = c.state.clone();
                self.threads = c.threads.clone();
                self.plan.truncate(c.plan_len as usize);
                self.tree.truncate(c.tree_len as usize);
                self.nodes += 1;
                self.active = thread;
                return match method {
                    Some(m) => self.enter(thread as usize, m).unwrap_or(false),
                    None => true,
                };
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
            Err(_) => self.waiting = Some((id, Status::Failed(Reason::Refused))),
        }
    }

    fn finish<P: Platform<D>>(&mut self, p: &mut P, task: &D::Task, outcome: Outcome) {
        p.report(task, outcome);
        self.task = None;
        self.plan.clear();
        self.next = 0;
    }
}
