//! UPOM: choosing method instances by Monte-Carlo rollouts through the methods themselves
//! (Patra, Ghallab, Nau, Traverso), without allocation.
//!
//! A rollout runs the chosen instance's body forward on a copy of the state, as SeRPE does, but
//! where SeRPE applies a command's deterministic model, a rollout *samples* the command's
//! weighted model ([`Domain::failure`]): the `fail` outcome ends the rollout with utility 0,
//! the other applies [`Domain::model`]'s effects and adds [`Domain::cost`]. Every subtask is a
//! choice point; its instances are picked by UCB, `Q(m) + C·sqrt(ln N / N(m))`, untried first,
//! with statistics kept in a fixed pool of `NODES` nodes that grows one node per rollout. Out of
//! the tree, or with the pool full, the rollout goes on with a uniform random choice and adds no
//! node. After the budget of rollouts, the root instance with the best `Q` is taken.
//!
//! A rollout goes on up the refinement stack: the engine hands the frames below the task asked
//! about ([`Choose::choose_within`]), copies of which resume once the task is done, so a choice
//! is valued by its effect on the whole external task, and efficiency counts what those frames
//! have spent already, as the authors' rollouts (replaying the task from its root) do.
//!
//! A decision copies the state once and its rollouts change that copy in place; each is then
//! put back, by default with a copy of the decision's state (`TRAIL` = 0). With `TRAIL` > 0 it
//! is undone as SeRPE undoes a branch: every change (an assignment, a command's effects, what
//! [`Upom::sense`] imagines, all facts) is applied with [`Domain::swap`] and the fact that
//! undoes it goes on a trail of `TRAIL` facts on the stack, undone newest first, so putting
//! the state back costs the rollout's changes, not the state's size; a rollout that changes
//! more than `TRAIL` facts is put back by the copy, so `TRAIL` bounds the memory, not what a
//! rollout may do. Which pays depends on the state and on how much a rollout changes: on the
//! domains measured (the chargeable robot's 130 bytes, 10 blocks in a 2 KB capacity state; the
//! README's UPOM figures) the copy does, so it is the default. UPOM keeps no state in its nodes
//! either way, so its memory is `NODES` nodes, and on the stack one state, `DEPTH` frames and
//! the trail.
//!
//! What a command senses (where an unseen object is) is in no model; [`Upom::sense`] lets a
//! domain say what a rollout imagines it shows. A rollout that reaches a `wait_until` whose test
//! does not hold ends with utility 0: the other stacks that would make it hold are not
//! simulated.
//!
//! ## Against the authors' UPOM
//!
//! [`Upom::semantics`] chooses between ours ([`Semantics::OURS`], the default) and theirs
//! ([`Semantics::AUTHORS`]: `planners/UPOM/UPOM.py` and `actors/RAE/RAE1Stack.py` of
//! `patras91/rae_release` at 0e5faff) where the two differ for no reason of ours: the
//! exploration constant (√2 / 2), planning a choice with one candidate (yes / no), which
//! untried instance a node takes (the first / a random one), which instance a UCB tie takes
//! (the first / the last), and how the tree grows (one node per rollout / the rollout's whole
//! path). What still differs, and why:
//! - **The tree.** Theirs keys a node by the state a command's outcome leads to as well (a
//!   command node's children are states); ours by the choices alone, so a choice's statistics
//!   mix the outcomes before it. Keeping states in nodes would cost a state per node in a
//!   fixed pool.
//! - **The cut-off.** Both stop a rollout 50 tasks and commands past the choice under
//!   their semantics ([`Semantics::depth`]; ours runs [`Upom::max_steps`] steps, 512, or
//!   `DEPTH` frames), and value it with a heuristic ([`Upom::heuristic`], 0 unless a domain
//!   gives one). Their `fetch` domain declares one only under `--heuristic domainSpecific`
//!   (none under their default `h2`), which `domains::cr::heuristic` says in our words.
//! - **Waiting.** Their `wait` command ends the emergency in a rollout (their simulator's
//!   `Sense('wait')`); here a domain says so in the waiting command's model (as
//!   `domains::cr`'s `wait` does), and a `wait_until` that does not hold still ends the rollout.
//! - **One stack.** Both simulate only the stack being refined; an emergency that will arrive
//!   on another stack is in neither's rollouts.
//! - **The generator.** Theirs is numpy's and Python's; ours is [`Rng`], so seeds do not carry
//!   over.
//! - **Acting's timing** (not UPOM's, but it moves the comparison): their RAE refines a stack
//!   down to its next command at once and a command lasts its duration, holding the robot's
//!   locks; the simulated platform here takes a tick per step and per command. On their
//!   problem 110 that decides whether the fetch or the emergency gets the robot (the README's
//!   comparison with their code says how).

use crate::acting::domain::RangeError;
use crate::acting::domain::{Coroutine, Domain, InstanceId, Instances, Kind, Step};
use crate::acting::engine::{Choose, FirstApplicable, Parents};
use crate::acting::reserve::{self, Held};
use heapless::vec::VecView;
use heapless::Vec;

/// What a rollout scores.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Utility {
    /// 1 / the sum of the commands' declared costs of a successful rollout; 0 for a failure.
    /// Composing `u1·u2/(u1+u2)` step by step, as the authors do, is the same reciprocal of the
    /// summed costs, so the sum is kept instead.
    Efficiency,
    /// 1 for a successful rollout, 0 for a failure.
    Success,
}

/// How UPOM runs where the authors' code and ours may differ: [`Semantics::OURS`] is the
/// default, [`Semantics::AUTHORS`] their `planners/UPOM/UPOM.py` and `actors/RAE/RAE1Stack.py`
/// (`rae_release` at 0e5faff), for comparing with their figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Semantics {
    /// The exploration constant `C` of UCB: √2 (ours), 2 (theirs, `self._C = 2`).
    pub exploration: f32,
    /// Plan a choice with one candidate too (ours), or take it without rollouts (theirs:
    /// `choose_candidate` plans only when `len(candidates) > 1`).
    pub plan_single: bool,
    /// Among the instances not tried yet at a node, take a random one (theirs,
    /// `random.choice(untried)`) rather than the first (ours).
    pub random_untried: bool,
    /// On a tie of UCB scores, take the last instance (theirs: `v >= vmax`) rather than the
    /// first (ours).
    pub last_on_tie: bool,
    /// Grow a node at every choice a rollout makes in the tree (theirs: each rollout adds its
    /// whole path of task and method nodes) rather than one node per rollout (ours).
    pub grow_path: bool,
    /// Cut a rollout off at a task this many tasks and commands past the choice, valued by
    /// [`Upom::heuristic`] (theirs: `--depth 50`, at a task only); `None` runs it to its end,
    /// [`Upom::max_steps`] or `DEPTH` frames (ours).
    pub depth: Option<u32>,
}

impl Semantics {
    /// Ours.
    pub const OURS: Semantics = Semantics {
        exploration: core::f32::consts::SQRT_2,
        plan_single: true,
        random_untried: false,
        last_on_tie: false,
        grow_path: false,
        depth: None,
    };
    /// The authors'.
    pub const AUTHORS: Semantics = Semantics {
        exploration: 2.0,
        plan_single: false,
        random_untried: true,
        last_on_tie: true,
        grow_path: true,
        depth: Some(50),
    };
}

impl Default for Semantics {
    fn default() -> Self {
        Semantics::OURS
    }
}

/// The small seeded generator of the rollouts: xorshift64* (Vigna). A dozen lines of our own
/// rather than a `rand_core` dependency: the planner needs one uniform draw at a time and no
/// other generator's API.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed` (0 is replaced by a fixed odd constant: xorshift cannot leave 0).
    pub fn new(seed: u64) -> Self {
        Rng(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A uniform draw in `0..65536`, as [`Domain::failure`] is counted.
    pub fn next_u16(&mut self) -> u16 {
        (self.next_u64() >> 48) as u16
    }

    /// A uniform draw in `0..n` (`n` > 0).
    pub fn below(&mut self, n: u32) -> u32 {
        (((self.next_u64() >> 32) * u64::from(n)) >> 32) as u32
    }
}

/// No node: the parent of the root's children, and "out of the tree".
const NONE: u16 = u16::MAX;

/// Statistics of one choice of one instance, after the choice its parent node stands for.
#[derive(Clone, Copy, Debug)]
struct Node {
    instance: InstanceId,
    first_child: u16,
    next_sibling: u16,
    visits: u32,
    /// The mean utility of the rollouts through this choice.
    q: f32,
}

/// The most choices one rollout records for backing up its utility: choices deeper than this
/// are made out of the tree.
pub const PATH: usize = 32;

/// What a rollout carries from choice to choice: its path of nodes, whether it has grown the
/// tree yet, and what other stacks hold.
type Run<'a> = (&'a mut Vec<u16, PATH, u8>, &'a mut bool, &'a dyn Held);

/// A rollout's state as [`Upom::sense`] sees it: read it with [`Imagined::state`], change it
/// with [`Imagined::apply`], which records what undoes each change.
pub struct Imagined<'a, D: Domain> {
    state: &'a mut D::State,
    trail: &'a mut VecView<D::Fact, u16>,
    /// A change went unrecorded (the trail was full): the rollout is undone by a copy.
    lost: bool,
}

impl<'a, D: Domain> Imagined<'a, D> {
    /// `state` as a rollout sees it, each change recorded on `trail` (a sensing function
    /// tried on its own; UPOM makes its own).
    pub fn new(state: &'a mut D::State, trail: &'a mut VecView<D::Fact, u16>) -> Self {
        Imagined {
            state,
            trail,
            lost: false,
        }
    }

    /// The rollout's state as it is now.
    pub fn state(&self) -> &D::State {
        self.state
    }

    /// Applies `fact` as [`Domain::apply`] does, recording the fact that undoes it.
    pub fn apply(&mut self, fact: &D::Fact) -> Result<(), RangeError> {
        if self.trail.capacity() == 0 {
            // No trail: the rollout is undone by a copy.
            self.lost = true;
            return D::apply(self.state, fact);
        }
        let undo = D::swap(self.state, fact)?;
        self.lost |= self.trail.push(undo).is_err();
        Ok(())
    }

    /// The success outcome of `command`: its model's effects, each recorded; none without a
    /// model (the rollout cannot predict what it senses); `false` where its precondition does
    /// not hold or an effect is out of range (the effects before it stay, to be undone).
    fn sample(&mut self, command: &D::Command) -> bool {
        let (trail, lost) = (&mut *self.trail, &mut self.lost);
        let applied = if trail.capacity() == 0 {
            *lost = true;
            D::model_swap(command, self.state, |_| {})
        } else {
            D::model_swap(command, self.state, |undo| {
                *lost |= trail.push(undo).is_err();
            })
        };
        matches!(
            applied,
            Ok(()) | Err(crate::acting::domain::ModelError::NoModel)
        )
    }

    /// Puts the state back as it was at `from` when the rollout began: the trail undone,
    /// newest first, or a copy of `from` where a change went unrecorded.
    fn undo(&mut self, from: &D::State) {
        if self.lost {
            // A whole copy: for the small states where no trail pays, one `memcpy` is cheaper
            // than `clone_from`'s copy of the active objects, variable by variable.
            *self.state = from.clone();
            self.trail.clear();
            self.lost = false;
            return;
        }
        while let Some(fact) = self.trail.pop() {
            // The old value was in range: restoring it cannot fail.
            let _ = D::apply(self.state, &fact);
        }
    }
}

/// UPOM as a [`Choose`]: `DEPTH` frames per rollout stack, `NODES` nodes of statistics, an
/// undo trail of `TRAIL` facts per rollout (none unless given: each rollout is put back by a
/// copy of the state, as is one that changes more than `TRAIL`).
pub struct Upom<D: Domain, const DEPTH: usize, const NODES: usize, const TRAIL: usize = 0> {
    nodes: Vec<Node, NODES, u16>,
    /// The first child of the root (the instances for the task asked about).
    roots: u16,
    rng: Rng,
    /// Rollouts per decision.
    pub rollouts: u32,
    /// Steps (assignments, commands, subtasks) a rollout may take before it ends with utility 0.
    pub max_steps: u32,
    /// What a rollout scores.
    pub utility: Utility,
    /// The exploration constant `C` of UCB and the other choices where UPOMs differ.
    pub semantics: Semantics,
    /// What a rollout imagines a successful command senses beyond its model's effects
    /// ([`no_sensing`] by default). A domain whose commands reveal what the actor does not
    /// know (where an object is) gives its own, drawing from the rollout's generator, as the
    /// authors' simulator samples what `perceive` shows when it plans (`SenseObjects`).
    pub sense: fn(&D::Command, &mut Imagined<'_, D>, &mut Rng),
    /// What the rest of a rollout cut off before its end is worth, for the task asked about in
    /// the state the rollout reached, in the authors' units: an efficiency (the reciprocal of
    /// the cost still to pay), 0 for a rest that fails, infinity for a free one. A cut-off
    /// rollout scores `1 / (cost so far + 1 / h)` by efficiency, 1 by success where `h > 0`.
    /// [`no_heuristic`] (0: a cut-off rollout scores 0) by default.
    pub heuristic: fn(&D::Task, &D::State) -> f32,
    /// Decisions made so far.
    pub decisions: u32,
    /// Rollouts run so far, over all decisions.
    pub total_rollouts: u32,
    _domain: core::marker::PhantomData<D>,
}

impl<D: Domain, const DEPTH: usize, const NODES: usize, const TRAIL: usize>
    Upom<D, DEPTH, NODES, TRAIL>
{
    /// UPOM with `rollouts` per decision, scoring `utility`, drawing from `seed`.
    pub fn new(rollouts: u32, utility: Utility, seed: u64) -> Self {
        const {
            assert!(
                DEPTH >= 1 && NODES >= 1 && NODES < 65535,
                "DEPTH, NODES out of range"
            );
        };
        Upom {
            nodes: Vec::new(),
            roots: NONE,
            rng: Rng::new(seed),
            rollouts,
            max_steps: 512,
            utility,
            semantics: Semantics::OURS,
            sense: no_sensing::<D>,
            heuristic: no_heuristic::<D>,
            decisions: 0,
            total_rollouts: 0,
            _domain: core::marker::PhantomData,
        }
    }

    /// The nodes the last decision grew.
    pub fn nodes_used(&self) -> usize {
        self.nodes.len()
    }

    /// The root's statistics after the last decision: each tried instance, its visits and `Q`.
    pub fn root_stats(&self) -> impl Iterator<Item = (InstanceId, u32, f32)> + '_ {
        self.children(NONE)
            .filter_map(|k| self.node(k))
            .map(|n| (n.instance, n.visits, n.q))
    }

    /// Node `k`: every number the pool hands out is one of its nodes, and a missing one reads
    /// as no node (never a panic).
    fn node(&self, k: u16) -> Option<&Node> {
        self.nodes.get(usize::from(k))
    }

    fn first_child(&self, parent: u16) -> u16 {
        if parent == NONE {
            self.roots
        } else {
            self.node(parent).map_or(NONE, |n| n.first_child)
        }
    }

    fn children(&self, parent: u16) -> impl Iterator<Item = u16> + '_ {
        let mut k = self.first_child(parent);
        core::iter::from_fn(move || {
            let here = k;
            (here != NONE).then(|| {
                k = self.node(here).map_or(NONE, |n| n.next_sibling);
                here
            })
        })
    }

    fn child(&self, parent: u16, instance: InstanceId) -> Option<u16> {
        self.children(parent)
            .find(|&k| self.node(k).is_some_and(|n| n.instance == instance))
    }

    /// A new child of `parent` for `instance`, or `None` with the pool full.
    fn grow(&mut self, parent: u16, instance: InstanceId) -> Option<u16> {
        let k = self.nodes.len() as u16;
        let node = Node {
            instance,
            first_child: NONE,
            next_sibling: self.first_child(parent),
            visits: 0,
            q: 0.0,
        };
        self.nodes.push(node).ok()?;
        if parent == NONE {
            self.roots = k;
        } else if let Some(p) = self.nodes.get_mut(usize::from(parent)) {
            p.first_child = k;
        }
        Some(k)
    }

    /// Picks an instance for `task` in `state` at the choice after node `at` (`in_tree`), not
    /// in `tried`: untried first, then UCB; out of the tree, uniformly. Returns it with its node
    /// (or `NONE`); `grown` says whether this rollout has added its node yet.
    fn pick(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        at: (u16, bool),
        grown: &mut bool,
        held: &dyn Held,
    ) -> Option<(D::Method, u16)> {
        let (parent, in_tree) = at;
        // What other stacks hold stays held through the rollout, whose one line is the task's.
        let candidates = || {
            Instances::<D>::new(task, state)
                .filter(|m| !tried.contains(&m.instance()) && reserve::free::<D>(m, held))
        };
        if !in_tree {
            let n = candidates().count() as u32;
            if n == 0 {
                return None;
            }
            let k = self.rng.below(n) as usize;
            return candidates().nth(k).map(|m| (m, NONE));
        }
        let n = candidates()
            .filter(|m| self.child(parent, m.instance()).is_none())
            .count() as u32;
        if n > 0 {
            let k = if self.semantics.random_untried {
                self.rng.below(n) as usize
            } else {
                0
            };
            let m = candidates()
                .filter(|m| self.child(parent, m.instance()).is_none())
                .nth(k)?;
            if *grown && !self.semantics.grow_path {
                return Some((m, NONE));
            }
            *grown = true;
            let node = self.grow(parent, m.instance()).unwrap_or(NONE);
            return Some((m, node));
        }
        // Every candidate has a node: UCB over them.
        let total = candidates()
            .filter_map(|m| self.child(parent, m.instance()))
            .filter_map(|k| self.node(k))
            .fold(0u32, |t, n| t.saturating_add(n.visits));
        let ln_n = libm::logf(total.max(1) as f32);
        // A bare C, as the authors' UCB: scaling it by the best Q (exploration in the units of
        // a small efficiency) changed no row of `rae-host upom --problems 10000` beyond its
        // noise.
        let c = self.semantics.exploration;
        let last = self.semantics.last_on_tie;
        let mut best: Option<(D::Method, u16, f32)> = None;
        for m in candidates() {
            let Some((k, n)) = self
                .child(parent, m.instance())
                .and_then(|k| Some((k, self.node(k)?)))
            else {
                continue;
            };
            let score = n.q + c * libm::sqrtf(ln_n / n.visits.max(1) as f32);
            if best
                .as_ref()
                .is_none_or(|b| score > b.2 || (last && score == b.2))
            {
                best = Some((m, k, score));
            }
        }
        best.map(|(m, k, _)| (m, k))
    }

    /// One rollout for `task` from the state `s` holds under `parents`: its utility, backed up
    /// along the nodes it chose. The rollout changes `s`; its caller undoes it.
    fn rollout(
        &mut self,
        task: &D::Task,
        s: &mut Imagined<'_, D>,
        tried: &[InstanceId],
        parents: Parents<'_, D>,
    ) {
        let mut stack: Vec<D::Method, DEPTH, u8> = Vec::new();
        // The rest of the task: the parents go on once the task asked about is done. Where
        // they would not leave half the stack to the rollout, the lowest are left out and the
        // rollout ends with the highest kept.
        let keep = parents.len().min(DEPTH / 2);
        for m in parents.iter().skip(parents.len() - keep) {
            let _ = stack.push(m.clone());
        }
        let mut path: Vec<u16, PATH, u8> = Vec::new();
        let mut grown = false;
        let held = parents.held();
        if !self.first(
            task,
            s.state(),
            tried,
            &mut stack,
            (&mut path, &mut grown, held),
        ) {
            return;
        }
        let run = (&mut path, &mut grown, held);
        let utility = self.simulate(task, s, &mut stack, run, parents.spent());
        for &k in &path {
            if let Some(n) = self.nodes.get_mut(usize::from(k)) {
                n.visits = n.visits.saturating_add(1);
                n.q += (utility - n.q) / n.visits as f32;
            }
        }
    }

    /// The rollout's choice for the task asked about, pushed on its stack.
    fn first(
        &mut self,
        task: &D::Task,
        s: &D::State,
        tried: &[InstanceId],
        stack: &mut Vec<D::Method, DEPTH, u8>,
        run: Run<'_>,
    ) -> bool {
        let (path, grown, held) = run;
        let Some((m, k)) = self.pick(task, s, tried, (NONE, true), grown, held) else {
            return false;
        };
        if k != NONE {
            let _ = path.push(k);
        }
        stack.push(m).is_ok()
    }

    /// Runs the rollout's stack to its end: the utility of success, or 0. `spent` is what the
    /// frames below have run already, which efficiency counts as the authors' rollouts do
    /// (they replay the task's refinement from its root).
    fn simulate(
        &mut self,
        task: &D::Task,
        s: &mut Imagined<'_, D>,
        stack: &mut Vec<D::Method, DEPTH, u8>,
        run: Run<'_>,
        spent: u32,
    ) -> f32 {
        let (path, grown, held) = run;
        let mut cost = spent;
        // A choice made without a node leaves the tree: the choices after it are not the
        // children of the last node.
        let mut in_tree = true;
        // Tasks and commands past the choice, for the authors' cut-off.
        let mut past = 0u32;
        for _ in 0..self.max_steps {
            let Some(top) = stack.last_mut() else {
                return match self.utility {
                    Utility::Efficiency => 1.0 / cost.max(1) as f32,
                    Utility::Success => 1.0,
                };
            };
            match top.resume(s.state()) {
                Step::Assign(fact) => {
                    if s.apply(&fact).is_err() {
                        return 0.0;
                    }
                }
                Step::Command(c) => {
                    past = past.saturating_add(1);
                    cost = cost.saturating_add(u32::from(D::cost_in(&c, s.state())));
                    if self.rng.next_u16() < D::failure(&c) || !s.sample(&c) {
                        return 0.0;
                    }
                    (self.sense)(&c, s, &mut self.rng);
                }
                // A goal that holds needs nothing, as in the engine.
                Step::Task(sub) if D::kind(&sub) == Kind::Goal && D::holds(&sub, s.state()) => {}
                Step::Task(sub) => {
                    past = past.saturating_add(1);
                    if self.semantics.depth.is_some_and(|d| past >= d) {
                        return self.cut_off(task, s.state(), cost);
                    }
                    let at = path.last().copied().unwrap_or(NONE);
                    in_tree = in_tree && at != NONE && path.len() < PATH;
                    let Some((m, k)) = self.pick(&sub, s.state(), &[], (at, in_tree), grown, held)
                    else {
                        return 0.0;
                    };
                    if k == NONE || path.push(k).is_err() {
                        in_tree = false;
                    }
                    // The depth bound cuts the rollout off.
                    if stack.push(m).is_err() {
                        return self.cut_off(task, s.state(), cost);
                    }
                }
                Step::Done => {
                    let done = stack.pop().map(|m| m.task());
                    if done.is_some_and(|t| D::kind(&t) == Kind::Goal && !D::holds(&t, s.state())) {
                        return 0.0;
                    }
                }
                Step::Suspend => {}
                // Nothing else changes a simulated state; branches are not simulated.
                _ => return 0.0,
            }
        }
        self.cut_off(task, s.state(), cost)
    }

    /// The utility of a rollout for `task` cut off in `s` having spent `cost`: what it has
    /// spent, and the rest as [`Upom::heuristic`] estimates it.
    fn cut_off(&self, task: &D::Task, s: &D::State, cost: u32) -> f32 {
        let h = (self.heuristic)(task, s);
        // Not above 0 (NaN included): the rest fails.
        if h.is_nan() || h <= 0.0 {
            return 0.0;
        }
        match self.utility {
            Utility::Efficiency => 1.0 / (cost.max(1) as f32 + 1.0 / h),
            Utility::Success => 1.0,
        }
    }
}

/// A command senses nothing beyond its model: the default of [`Upom::sense`].
pub fn no_sensing<D: Domain>(command: &D::Command, state: &mut Imagined<'_, D>, rng: &mut Rng) {
    let _ = (command, state, rng);
}

/// A cut-off rollout is worth nothing: the default of [`Upom::heuristic`].
pub fn no_heuristic<D: Domain>(task: &D::Task, state: &D::State) -> f32 {
    let _ = (task, state);
    0.0
}

impl<D: Domain, const DEPTH: usize, const NODES: usize, const TRAIL: usize> Choose<D>
    for Upom<D, DEPTH, NODES, TRAIL>
{
    /// The choice for `task` as if it were the whole task (no frames below it).
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method> {
        self.choose_within(task, state, tried, Parents::none())
    }

    /// Rollouts from `task` on through the rest of `parents`: each choice is valued by its
    /// effect on the whole task.
    fn choose_within(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        parents: Parents<'_, D>,
    ) -> Option<D::Method> {
        self.decisions += 1;
        self.nodes.clear();
        self.roots = NONE;
        if !self.semantics.plan_single {
            let mut candidates = Instances::<D>::new(task, state)
                .filter(|m| !tried.contains(&m.instance()) && parents.free(m));
            if let (Some(only), None) = (candidates.next(), candidates.next()) {
                return Some(only);
            }
        }
        // One copy per decision; each rollout is undone on it.
        let mut copy = state.clone();
        let mut trail: Vec<D::Fact, TRAIL, u16> = Vec::new();
        let mut s = Imagined::new(&mut copy, trail.as_mut_view());
        for _ in 0..self.rollouts {
            self.rollout(task, &mut s, tried, parents);
            s.undo(state);
        }
        self.total_rollouts = self.total_rollouts.saturating_add(self.rollouts);
        let mut best: Option<(InstanceId, f32)> = None;
        for (id, _, q) in self.root_stats() {
            // Siblings are pushed in front: `>=` keeps the earliest instance on a tie.
            if best.is_none_or(|b| q >= b.1) {
                best = Some((id, q));
            }
        }
        match best {
            Some((id, _)) => Instances::<D>::new(task, state).find(|m| m.instance() == id),
            None => FirstApplicable.choose_within(task, state, tried, parents),
        }
    }
}
