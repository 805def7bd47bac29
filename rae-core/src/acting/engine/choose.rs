//! "Arbitrarily choose m ∈ Instances(M, τ, ξ) \ tried": how the engine picks a method instance.

use super::Entry;
use crate::acting::domain::{Domain, InstanceId};
use crate::acting::reserve::{self, Held, NoneHeld};

/// How the engine picks a method instance for a task: the slides' "arbitrarily choose
/// m ∈ Instances(M, τ, ξ) \ tried".
pub trait Choose<D: Domain> {
    /// An applicable instance for `task` in `state` that is not in `tried`, or `None`.
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method>;

    /// The same choice, knowing where it is made: `parents` are the frames below `task` on its
    /// refinement stack, which go on once `task` is done. The engine calls this one; a chooser
    /// that looks only at `task` (first-applicable, SeRPE's lookahead) keeps this default,
    /// and one that values a choice by its effect on the whole task (UPOM) overrides it.
    fn choose_within(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        parents: Parents<'_, D>,
    ) -> Option<D::Method> {
        let _ = parents;
        self.choose(task, state, tried)
    }
}

/// The frames of a refinement stack below a choice, as a chooser reads them.
pub trait Frames<D: Domain> {
    /// How many frames there are.
    fn count(&self) -> usize;
    /// Frame `k`, from the bottom (the external task's method) up.
    fn frame(&self, k: usize) -> Option<&D::Method>;
    /// The declared cost ([`Domain::cost`]) of the commands these frames have run so far on
    /// their current refinement: what a retry discarded is not counted.
    fn spent(&self) -> u32;
}

/// Frames held as a slice of method instances (a test's or a host's own stack); they have
/// spent nothing.
impl<D: Domain> Frames<D> for &[D::Method] {
    fn count(&self) -> usize {
        self.len()
    }
    fn frame(&self, k: usize) -> Option<&D::Method> {
        self.get(k)
    }
    fn spent(&self) -> u32 {
        0
    }
}

/// No frames.
struct NoFrames;

impl<D: Domain> Frames<D> for NoFrames {
    fn count(&self) -> usize {
        0
    }
    fn frame(&self, _: usize) -> Option<&D::Method> {
        None
    }
    fn spent(&self) -> u32 {
        0
    }
}

/// The engine's entries below a choice, read as frames.
pub(super) struct Stacked<'a, D: Domain, const TRIED: usize>(pub(super) &'a [Entry<D, TRIED>]);

impl<D: Domain, const TRIED: usize> Frames<D> for Stacked<'_, D, TRIED> {
    fn count(&self) -> usize {
        self.0.len()
    }
    fn frame(&self, k: usize) -> Option<&D::Method> {
        self.0.get(k).map(|e| &e.method)
    }
    fn spent(&self) -> u32 {
        self.0.iter().fold(0, |sum, e| sum.saturating_add(e.cost))
    }
}

/// Where a choice is made: the frames below the task on its refinement stack, bottom first,
/// and what they have spent (empty for an external task: its stack is new), and the objects
/// other lines of refinement hold ([`crate::acting::reserve`]), which a choice must leave.
pub struct Parents<'a, D: Domain> {
    frames: &'a dyn Frames<D>,
    held: &'a dyn Held,
}

// By hand: a derive would ask `D: Copy`.
impl<D: Domain> Clone for Parents<'_, D> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<D: Domain> Copy for Parents<'_, D> {}

impl<'a, D: Domain> Parents<'a, D> {
    /// No frames: the choice for an external task.
    pub fn none() -> Self {
        Parents {
            frames: &NoFrames,
            held: &NoneHeld,
        }
    }

    /// The frames `frames`, bottom first; nothing held elsewhere.
    pub fn new(frames: &'a dyn Frames<D>) -> Self {
        Parents {
            frames,
            held: &NoneHeld,
        }
    }

    /// The frames `frames`, with `held` saying what other lines of refinement hold.
    pub fn holding(frames: &'a dyn Frames<D>, held: &'a dyn Held) -> Self {
        Parents { frames, held }
    }

    /// What other lines of refinement hold.
    pub fn held(&self) -> &'a dyn Held {
        self.held
    }

    /// Whether `method` reserves nothing another line holds.
    pub fn free(&self, method: &D::Method) -> bool {
        reserve::free::<D>(method, self.held)
    }

    /// How many frames there are.
    pub fn len(&self) -> usize {
        self.frames.count()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The frames, bottom first.
    pub fn iter(&self) -> impl Iterator<Item = &'a D::Method> + 'a {
        let frames = self.frames;
        (0..frames.count()).filter_map(move |k| frames.frame(k))
    }

    /// The declared cost of the commands the frames have run on their current refinement.
    pub fn spent(&self) -> u32 {
        self.frames.spent()
    }
}

/// The default choice: the first applicable, untried instance in the domain's order.
#[derive(Clone, Copy, Debug, Default)]
pub struct FirstApplicable;

impl<D: Domain> Choose<D> for FirstApplicable {
    fn choose(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
    ) -> Option<D::Method> {
        // Instances(M, τ, ξ) \ tried in one walk: the domain passes over a tried instance where
        // it finds it, without a call started again past it.
        D::first_untried(task, state, 0, tried).map(|(_, method)| method)
    }

    /// The first applicable, untried instance whose reserved objects no other line holds.
    fn choose_within(
        &mut self,
        task: &D::Task,
        state: &D::State,
        tried: &[InstanceId],
        parents: Parents<'_, D>,
    ) -> Option<D::Method> {
        if D::RESERVES {
            reserve::first_free::<D>(task, state, 0, tried, parents.held).map(|(_, m)| m)
        } else {
            D::first_untried(task, state, 0, tried).map(|(_, method)| method)
        }
    }
}
