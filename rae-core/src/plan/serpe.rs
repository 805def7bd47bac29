//! SeRPE, the Sequential Refinement Planning Engine of the slides, without allocation.
//!
//! It runs the *same* method coroutines as RAE, but where RAE triggers a command, SeRPE applies
//! the command's descriptive model (`pre:` / `eff`) to a simulated state `s` and appends the
//! command to the plan π. The slides' "nondeterministically choose m ∈ Candidates" is a
//! depth-first search with backtracking: every refinement of a task is a choice point, and a
//! failure (a body's `fail`, a command whose precondition does not hold, a task without a
//! candidate) resumes the most recent choice point with its next candidate.
//!
//! The state `s` is never copied: every change to it (an assignment, a command's effects) is
//! applied in place with [`Domain::swap`], which hands back the fact that undoes it, and that
//! fact goes on an undo trail. A choice point holds the frames of the refinement stack (a copy:
//! they are small, and each resume changes them), the lengths of π, of the refinement tree and
//! of the trail, and what it chooses among; going back to it undoes the trail down to its
//! length, newest first. Its cost, written down: `THREADS * DEPTH * size_of::<D::Method>()`
//! bytes and a few more, whatever the size of the state; at most `LEN` choice points. A task
//! with a single candidate is no choice and is not saved, and while no choice point is open
//! nothing is recorded (there is nowhere to go back to), so the trail holds the changes made
//! since the oldest open choice, at most `TRAIL` of them ([`Bound::Trail`] past that). The
//! planner's memory is one state, `LEN` choice points, plan steps and refinements, and `TRAIL`
//! facts.

use super::irt::{Lines, Thread};
use crate::acting::domain::{
    Coroutine, Domain, Failure, InstanceId, Instances, Kind, ModelError, Step,
};
use crate::acting::model;
use crate::acting::reserve;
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
    /// A body with `concurrent!` branches was met by [`Serpe::run`], which plans sequential
    /// bodies only; [`Serpe::run_interleaved`] (IRT) plans them.
    Concurrent,
}

/// Which bound stopped a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// More nodes than allowed were expanded.
    Nodes,
    /// The refinement stack reached `DEPTH` and no plan was found without going deeper.
    Depth,
    /// The plan, the refinement tree or the choice points reached `LEN`.
    Length,
    /// A `concurrent!` opened more branches than `THREADS` lines of refinement hold. The body's
    /// own line counts as one and waits while its branches run, so a `concurrent!` of `n`
    /// branches needs `THREADS >= n + 1`, and one nested in a branch `m` more.
    Threads,
    /// The undo trail reached `TRAIL`: more changes since the oldest open choice point than it
    /// holds.
    Trail,
    /// A branch of a `concurrent!` reserved more objects, in methods that ended before the
    /// join, than a branch keeps ([`super::irt::KEPT`]).
    Claims,
}

/// One refinement in the tree: its depth (0 is the task planned for) and the instance chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Refinement<D: Domain> {
    /// Depth in the refinement tree.
    pub depth: u8,
    /// The method instance, with the parameters it was chosen with.
    pub method: D::Method,
}

/// Why a line of refinement failed in the search.
#[derive(Clone, Debug, PartialEq)]
pub enum Why<D: Domain> {
    /// The body failed on its own: `fail`, a value out of range, a goal not reached, a `stop:`
    /// condition that holds.
    Body(Failure),
    /// An assignment of the body was out of its variable's range.
    Assign(D::Fact),
    /// A command's model does not apply: its precondition does not hold, or an effect is out of
    /// range.
    Command(D::Command, ModelError),
    /// A subtask had no applicable method instance left.
    NoCandidate(D::Task),
    /// A subtask would have gone deeper than `DEPTH`.
    Depth(D::Task),
    /// `wait_until` whose test does not hold: nothing else changes a simulated state.
    Wait,
}

/// The deepest failure of a search: where a [`PlanOutcome::NoPlan`] came closest. Read it with
/// [`Serpe::dead_end`].
#[derive(Clone, Debug, PartialEq)]
pub struct DeadEnd<D: Domain> {
    /// The method instance whose step failed (its frame as it was then), or `None` when the
    /// task planned for itself had no candidate.
    pub method: Option<D::Method>,
    /// How many frames were on the refinement stack, the failing one included.
    pub depth: u8,
    /// The failing step.
    pub why: Why<D>,
}

/// What a choice point chooses among.
pub(super) enum Pick<D: Domain> {
    /// The instances of `task`, from instance number `next`, for thread `thread`.
    Method {
        task: D::Task,
        next: u16,
        thread: u8,
    },
    /// Which runnable thread takes the next step (IRT): those not yet tried, as a bit set.
    Thread { tried: u8 },
}

/// What the search needs to go back to a choice point.
pub(super) struct Choice<D: Domain, const DEPTH: usize, const THREADS: usize> {
    pub(super) threads: Vec<Thread<D, DEPTH>, THREADS, u8>,
    pub(super) plan_len: u16,
    pub(super) tree_len: u16,
    pub(super) trail_len: u16,
    pub(super) pick: Pick<D>,
}

/// The planner, with room for refinement stacks of `DEPTH` frames, a plan (and tree, and
/// choice points) of `LEN` entries, `THREADS` lines of refinement at once (the body and the
/// branches of its `concurrent!`; 1 for SeRPE alone; [`Bound::Threads`] past that) and an undo
/// trail of `TRAIL` changes (`LEN` unless given). [`Serpe::run`] is SeRPE: a `concurrent!` met
/// there is refused; [`Serpe::run_interleaved`] is IRT, which may interleave the branches' steps.
pub struct Serpe<
    D: Domain,
    const DEPTH: usize,
    const LEN: usize,
    const THREADS: usize = 1,
    const TRAIL: usize = LEN,
> {
    pub(super) state: D::State,
    /// For each change to `state` since the oldest open choice point, the fact that undoes it.
    pub(super) trail: Vec<D::Fact, TRAIL, u16>,
    pub(super) threads: Vec<Thread<D, DEPTH>, THREADS, u8>,
    pub(super) active: u8,
    /// `None` for SeRPE; for IRT, whether the branches' steps interleave.
    pub(super) interleave: Option<bool>,
    pub(super) choices: Vec<Choice<D, DEPTH, THREADS>, LEN, u16>,
    pub(super) plan: Vec<D::Command, LEN, u16>,
    pub(super) tree: Vec<Refinement<D>, LEN, u16>,
    pub(super) nodes: u32,
    depth_hit: bool,
    dead_end: Option<DeadEnd<D>>,
}

impl<D: Domain, const DEPTH: usize, const LEN: usize, const THREADS: usize, const TRAIL: usize>
    Default for Serpe<D, DEPTH, LEN, THREADS, TRAIL>
{
    fn default() -> Self {
        Self::new()
    }
}

/// How planning goes on after a step.
pub(super) enum Next {
    Go,
    Fail,
}

impl<D: Domain, const DEPTH: usize, const LEN: usize, const THREADS: usize, const TRAIL: usize>
    Serpe<D, DEPTH, LEN, THREADS, TRAIL>
{
    /// An idle planner.
    pub fn new() -> Self {
        const {
            assert!(DEPTH >= 1 && DEPTH <= 255, "DEPTH must be in 1..=255");
            assert!(LEN >= 1 && LEN <= 65535, "LEN must be in 1..=65535");
            assert!(THREADS >= 1 && THREADS <= 8, "THREADS must be in 1..=8");
            assert!(TRAIL <= 65535, "TRAIL must be in 0..=65535");
            if DEPTH < D::MIN_DEPTH {
                panic!("{}", D::DEPTH_TOO_SMALL);
            }
            assert!(
                D::MAX_EFFECTS <= model::EFFECTS,
                "a command's model has more effects than acting::model::EFFECTS"
            );
        };
        Serpe {
            state: D::State::default(),
            trail: Vec::new(),
            threads: Vec::new(),
            active: 0,
            interleave: None,
            choices: Vec::new(),
            plan: Vec::new(),
            tree: Vec::new(),
            nodes: 0,
            depth_hit: false,
            dead_end: None,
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

    /// Why the last call found no plan: its deepest failure (the first met at that depth).
    /// Also kept when a plan was found after failures; `None` when nothing failed.
    pub fn dead_end(&self) -> Option<&DeadEnd<D>> {
        self.dead_end.as_ref()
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

    /// The search loop shared by SeRPE and IRT.
    pub(super) fn search(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        max_nodes: u32,
    ) -> PlanOutcome<D> {
        self.reset(state);
        // A goal that holds already needs no plan.
        if D::holds(task, state) {
            return PlanOutcome::Found;
        }
        match self.branch(0, task, tried) {
            Ok(true) => {}
            Ok(false) => {
                self.note(0, Why::NoCandidate(task.clone()));
                return PlanOutcome::NoPlan;
            }
            Err(b) => return PlanOutcome::Bound(b),
        }
        if self.interleave.is_none() && !D::MONITORS {
            return self.search_line(tried, max_nodes);
        }
        loop {
            if self.nodes > max_nodes {
                return PlanOutcome::Bound(Bound::Nodes);
            }
            let stopped = match self.monitor() {
                Ok(stopped) => stopped,
                Err(b) => return PlanOutcome::Bound(b),
            };
            let next = if stopped {
                Next::Fail
            } else if self
                .threads
                .first()
                .is_none_or(|t| t.frames.is_empty() && t.open == 0)
            {
                return PlanOutcome::Found;
            } else if let Some(t) = self.pick_thread() {
                match self.step(t) {
                    Ok(n) => n,
                    Err(outcome) => return outcome,
                }
            } else {
                // Nothing can move: a thread waits for branches that cannot run.
                Next::Fail
            };
            if matches!(next, Next::Fail) && !self.backtrack(tried) {
                return self.exhausted();
            }
        }
    }

    /// The search loop of SeRPE where nothing watches the frames between steps (no goal, no
    /// `stop:`): one line of refinement, its top frame resumed step after step, without the
    /// monitor and the choice of a thread.
    fn search_line(&mut self, tried: &[InstanceId], max_nodes: u32) -> PlanOutcome<D> {
        loop {
            if self.nodes > max_nodes {
                return PlanOutcome::Bound(Bound::Nodes);
            }
            let Some(top) = self.threads.first_mut().and_then(|t| t.frames.last_mut()) else {
                return PlanOutcome::Found;
            };
            let step = top.resume(&self.state);
            let next = match self.after(0, step, false) {
                Ok(n) => n,
                Err(outcome) => return outcome,
            };
            if matches!(next, Next::Fail) && !self.backtrack(tried) {
                return self.exhausted();
            }
        }
    }

    fn reset(&mut self, state: &D::State) {
        self.state.clone_from(state);
        self.trail.clear();
        self.threads.clear();
        let _ = self.threads.push(Thread::main());
        self.active = 0;
        self.choices.clear();
        self.plan.clear();
        self.tree.clear();
        self.nodes = 0;
        self.depth_hit = false;
        self.dead_end = None;
    }

    /// Keeps `why` as the failure of thread `t`'s top frame if it is deeper than any so far.
    fn note(&mut self, t: usize, why: Why<D>) {
        let frames = &self.threads[t].frames;
        let depth = frames.len() as u8;
        if self.dead_end.as_ref().is_none_or(|d| depth > d.depth) {
            self.note_at(depth, frames.last().cloned(), why);
        }
    }

    /// Keeps `why` as the failure of `method` at `depth` if it is deeper than any so far.
    fn note_at(&mut self, depth: u8, method: Option<D::Method>, why: Why<D>) {
        if self.dead_end.as_ref().is_none_or(|d| depth > d.depth) {
            self.dead_end = Some(DeadEnd { method, depth, why });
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
    /// condition holds, which fails it; `Err` when a branch cannot keep the claims of the frames
    /// that end.
    fn monitor(&mut self) -> Result<bool, Bound> {
        let state = &self.state;
        let stopped = self.threads.iter().find_map(|th| {
            let k = th
                .frames
                .iter()
                .position(|m| m.has_stop() && m.stopped(state))?;
            Some((k, th.frames[k].clone()))
        });
        if let Some((k, method)) = stopped {
            self.note_at(k as u8 + 1, Some(method), Why::Body(Failure::Stopped));
            return Ok(true);
        }
        for t in 0..self.threads.len() {
            let th = &self.threads[t];
            let reached = th.frames.iter().position(|m| {
                let t = m.task();
                D::kind(&t) == Kind::Goal && D::holds(&t, &self.state)
            });
            if let Some(k) = reached {
                while self.threads[t].frames.len() > k {
                    if let Some(ended) = self.threads[t].frames.pop() {
                        self.keep(t, &ended)?;
                    }
                }
                self.threads[t].open = 0;
            }
        }
        Ok(false)
    }

    /// One step of thread `t`: its top frame, or for a branch thread its branch of the parent.
    fn step(&mut self, t: usize) -> Result<Next, PlanOutcome<D>> {
        let Some(thread) = self.threads.get_mut(t) else {
            return Ok(Next::Fail);
        };
        // A branch thread without frames of its own runs at its parent's level (a resume
        // changes a frame, not how many there are).
        let virtual_level = thread.frames.is_empty();
        let step = if let Some(top) = thread.frames.last_mut() {
            top.resume(&self.state)
        } else {
            let Some((parent, k)) = thread.branch else {
                return Ok(Next::Fail);
            };
            match self.threads[parent as usize].frames.last_mut() {
                Some(frame) => frame.resume_branch(k, &self.state),
                None => return Ok(Next::Fail),
            }
        };
        self.after(t, step, virtual_level)
    }

    /// What thread `t`'s step `step` does to the search (`virtual_level`: a branch thread
    /// without frames of its own ran it).
    #[inline(always)]
    fn after(
        &mut self,
        t: usize,
        step: Step<D>,
        virtual_level: bool,
    ) -> Result<Next, PlanOutcome<D>> {
        match step {
            Step::Assign(fact) => match self.change(&fact) {
                Ok(Ok(())) => Ok(Next::Go),
                Ok(Err(_)) => {
                    self.note(t, Why::Assign(fact));
                    Ok(Next::Fail)
                }
                Err(b) => Err(PlanOutcome::Bound(b)),
            },
            Step::Command(command) => self.command(t, command),
            Step::Task(sub) => self.subtask(t, &sub),
            Step::Concurrent(n) => self.open_branches(t, n, virtual_level),
            // Nothing else changes a simulated state: a wait that does not hold now never will.
            Step::Wait => {
                self.note(t, Why::Wait);
                Ok(Next::Fail)
            }
            Step::Fail(f) => {
                self.note(t, Why::Body(f));
                Ok(Next::Fail)
            }
            // A plan does not wait for the platform to resume it.
            Step::Suspend => Ok(Next::Go),
            Step::Done if virtual_level => Ok(self.branch_done(t)),
            Step::Done => {
                // A goal's body that ends without the goal fails.
                // Without goals (`Domain::MONITORS`) no body ends one.
                let done = self.threads[t].frames.last().filter(|_| D::MONITORS);
                let missed = done
                    .map(|m| m.task())
                    .is_some_and(|t| D::kind(&t) == Kind::Goal && !D::holds(&t, &self.state));
                if missed {
                    self.note(t, Why::Body(Failure::GoalNotReached));
                }
                if let Some(ended) = self.threads[t].frames.pop() {
                    self.keep(t, &ended).map_err(PlanOutcome::Bound)?;
                }
                Ok(if missed { Next::Fail } else { Next::Go })
            }
        }
    }

    /// Applies `fact` to the simulated state, recording what undoes it while a choice point is
    /// open; `Err` when the trail is full.
    fn change(&mut self, fact: &D::Fact) -> Result<Result<(), crate::RangeError>, Bound> {
        if self.choices.is_empty() {
            return Ok(D::apply(&mut self.state, fact));
        }
        match D::swap(&mut self.state, fact) {
            Ok(undo) => match self.trail.push(undo) {
                Ok(()) => Ok(Ok(())),
                Err(_) => Err(Bound::Trail),
            },
            Err(e) => Ok(Err(e)),
        }
    }

    /// Undoes the changes recorded after the first `len`, newest first.
    fn undo_to(&mut self, len: u16) {
        while self.trail.len() > len as usize {
            if let Some(fact) = self.trail.pop() {
                // The old value was in range: restoring it cannot fail.
                let _ = D::apply(&mut self.state, &fact);
            }
        }
    }

    /// γ(s, a) applied to the simulated state, and the command appended to π.
    fn command(&mut self, t: usize, command: D::Command) -> Result<Next, PlanOutcome<D>> {
        // On a failure the search undoes the trail, so the model may apply in place; effects
        // applied before a failing one are recorded too.
        let trail = &mut self.trail;
        let mut full = false;
        let applied = if self.choices.is_empty() {
            D::model_swap(&command, &mut self.state, |_| {})
        } else {
            D::model_swap(&command, &mut self.state, |undo| {
                full |= trail.push(undo).is_err();
            })
        };
        if full {
            return Err(PlanOutcome::Bound(Bound::Trail));
        }
        match applied {
            Ok(()) => {
                if self.plan.push(command).is_err() {
                    return Err(PlanOutcome::Bound(Bound::Length));
                }
                Ok(Next::Go)
            }
            Err(ModelError::NoModel) => Err(PlanOutcome::NoModel(command)),
            Err(e) => {
                self.note(t, Why::Command(command, e));
                Ok(Next::Fail)
            }
        }
    }

    /// A subtask of thread `t`: nothing if it is a goal that holds, else a choice point.
    fn subtask(&mut self, t: usize, sub: &D::Task) -> Result<Next, PlanOutcome<D>> {
        if D::holds(sub, &self.state) {
            return Ok(Next::Go);
        }
        self.nodes += 1;
        if self.threads[t].frames.is_full() {
            self.depth_hit = true;
            self.note(t, Why::Depth(sub.clone()));
            return Ok(Next::Fail);
        }
        match self.branch(t, sub, &[]) {
            Ok(true) => Ok(Next::Go),
            Ok(false) => {
                self.note(t, Why::NoCandidate(sub.clone()));
                Ok(Next::Fail)
            }
            Err(b) => Err(PlanOutcome::Bound(b)),
        }
    }

    /// A method of branch thread `t` ended: the objects it reserved stay held until the join.
    fn keep(&mut self, t: usize, ended: &D::Method) -> Result<(), Bound> {
        let thread = &mut self.threads[t];
        if !D::RESERVES || thread.branch.is_none() {
            return Ok(());
        }
        for o in D::reserved(ended).iter() {
            if !thread.kept.contains(&o) && thread.kept.push(o).is_err() {
                return Err(Bound::Claims);
            }
        }
        Ok(())
    }

    /// Whether `method`, for thread `t`, reserves nothing another thread holds.
    fn free_for(threads: &[Thread<D, DEPTH>], t: usize, method: &D::Method) -> bool {
        reserve::free::<D>(method, &Lines { threads, own: t })
    }

    /// A choice point for `task` in thread `t`: its first candidate not in `exclude` is pushed.
    /// The point is saved only if a second candidate exists: one without an alternative would
    /// be popped untouched by [`Self::backtrack`], and while it stood every change would be
    /// recorded on the trail for nothing.
    fn branch(&mut self, t: usize, task: &D::Task, exclude: &[InstanceId]) -> Result<bool, Bound> {
        // The domain's scan passes over `exclude` where it finds it, and over the instances
        // another thread holds; no iterator or filter around it.
        let held = Lines {
            threads: &self.threads,
            own: t,
        };
        let first = |from| reserve::first_free::<D>(task, &self.state, from, exclude, &held);
        let Some((id, method)) = first(0) else {
            return Ok(false);
        };
        let second =
            id.0.checked_add(1)
                .filter(|&from| u32::from(from) < D::instances_end(task))
                .and_then(first)
                .map(|(second, _)| second.0);
        if let Some(next) = second {
            let choice = Choice {
                threads: self.threads.clone(),
                plan_len: self.plan.len() as u16,
                tree_len: self.tree.len() as u16,
                trail_len: self.trail.len() as u16,
                pick: Pick::Method {
                    task: task.clone(),
                    next,
                    thread: t as u8,
                },
            };
            if self.choices.push(choice).is_err() {
                return Err(Bound::Length);
            }
        }
        self.enter(t, method)
    }

    #[inline]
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
        while let Some(mark) = self.choices.last().map(|c| c.trail_len) {
            // The state as it was at the choice point: its candidates are read there.
            self.undo_to(mark);
            let Some(c) = self.choices.last_mut() else {
                return false;
            };
            let alternative = match &mut c.pick {
                Pick::Method { task, next, thread } => {
                    let root =
                        *thread == 0 && c.threads.first().is_some_and(|t| t.frames.is_empty());
                    let exclude = if root { tried } else { &[] };
                    let (threads, t) = (&c.threads, *thread as usize);
                    Instances::<D>::starting_at(task, &self.state, *next)
                        .find(|m| !exclude.contains(&m.instance()) && Self::free_for(threads, t, m))
                        .map(|m| {
                            *next = m.instance().0.saturating_add(1);
                            (Some(m), *thread)
                        })
                }
                Pick::Thread { tried: mask } => {
                    Self::next_thread(&c.threads, mask).map(|t| (None, t))
                }
            };
            if let Some((method, thread)) = alternative {
                self.threads.clone_from(&c.threads);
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
