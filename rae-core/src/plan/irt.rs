//! IRT: SeRPE that follows `concurrent!` branches. Each branch is a thread of its own; a choice
//! point may pick which runnable thread takes the next step, so the branches' steps interleave.

use super::serpe::{Choice, Next, Pick, PlanOutcome, Serpe};
use crate::acting::domain::Domain;
use crate::acting::reserve::{Held, RESERVE_MAX};
use heapless::Vec;

/// The most objects a branch thread keeps claimed, after the methods that reserved them have
/// ended, until its `concurrent!` joins ([`super::Bound::Claims`] past that).
pub const KEPT: usize = 2 * RESERVE_MAX;

/// A line of refinement: the main one, or a branch of a `concurrent!`. A branch thread whose
/// frames are done runs its branch of the parent thread's top frame.
pub(super) struct Thread<D: Domain, const DEPTH: usize> {
    pub(super) frames: Vec<D::Method, DEPTH, u8>,
    /// For a branch: the parent thread and the branch number (from 1).
    pub(super) branch: Option<(u8, u8)>,
    /// Branches of the top frame's `concurrent!` still running.
    pub(super) open: u8,
    pub(super) done: bool,
    /// For a branch: the objects its ended methods reserved, held until the join, since the
    /// plan cannot know that the sibling branches start after they ended.
    pub(super) kept: Vec<u16, KEPT, u8>,
}

// By hand: a derive would ask `D: Clone` of the domain marker itself.
impl<D: Domain, const DEPTH: usize> Clone for Thread<D, DEPTH> {
    fn clone(&self) -> Self {
        Thread {
            frames: self.frames.clone(),
            branch: self.branch,
            open: self.open,
            done: self.done,
            kept: self.kept.clone(),
        }
    }
}

impl<D: Domain, const DEPTH: usize> Thread<D, DEPTH> {
    /// The body's own thread.
    pub(super) fn main() -> Self {
        Self::new(None)
    }

    fn new(branch: Option<(u8, u8)>) -> Self {
        Thread {
            frames: Vec::new(),
            branch,
            open: 0,
            done: false,
            kept: Vec::new(),
        }
    }

    /// Whether the thread can take a step: not ended, not waiting for branches of its own, and
    /// with a frame to resume or a branch to run.
    pub(super) fn runnable(&self) -> bool {
        !self.done && self.open == 0 && (!self.frames.is_empty() || self.branch.is_some())
    }
}

impl<D: Domain, const DEPTH: usize, const LEN: usize, const THREADS: usize, const TRAIL: usize>
    Serpe<D, DEPTH, LEN, THREADS, TRAIL>
{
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

    /// The thread to take the next step. Interleaving, with several runnable threads, this is a
    /// choice point: the active thread first, the others on backtracking.
    pub(super) fn pick_thread(&mut self) -> Option<usize> {
        // SeRPE's one thread: no choice to make.
        if let [only] = self.threads.as_slice() {
            return only.runnable().then_some(0);
        }
        let runnable: Vec<usize, THREADS, u8> = (0..self.threads.len())
            .filter(|t| self.threads[*t].runnable())
            .collect();
        let first = if runnable.contains(&(self.active as usize)) {
            self.active as usize
        } else {
            *runnable.first()?
        };
        if self.interleave == Some(true) && runnable.len() > 1 {
            self.nodes += 1;
            let choice = Choice {
                threads: self.threads.clone(),
                plan_len: self.plan.len() as u16,
                tree_len: self.tree.len() as u16,
                trail_len: self.trail.len() as u16,
                pick: Pick::Thread { tried: 1 << first },
            };
            if self.choices.push(choice).is_err() {
                return None;
            }
        }
        self.active = first as u8;
        Some(first)
    }

    /// The next runnable thread of a thread choice point not tried yet, marked as tried.
    pub(super) fn next_thread(threads: &[Thread<D, DEPTH>], tried: &mut u8) -> Option<u8> {
        let t = (0..threads.len()).find(|t| *tried & (1 << t) == 0 && threads[*t].runnable())?;
        *tried |= 1 << t;
        Some(t as u8)
    }

    /// `concurrent!` with `n` branches in thread `t`: one thread per branch.
    pub(super) fn open_branches(
        &mut self,
        t: usize,
        n: u8,
        virtual_level: bool,
    ) -> Result<Next, PlanOutcome<D>> {
        if self.interleave.is_none() || virtual_level {
            return Err(PlanOutcome::Concurrent);
        }
        if self.threads.len() + n as usize > THREADS {
            return Err(PlanOutcome::Bound(super::Bound::Threads));
        }
        self.threads[t].open = n;
        for k in 1..=n {
            let _ = self.threads.push(Thread::new(Some((t as u8, k))));
        }
        // Branches run in order unless the search interleaves them.
        self.active = (self.threads.len() - n as usize) as u8;
        Ok(Next::Go)
    }

    /// Branch thread `t` ended: its parent waits for one branch fewer, and goes on when none is
    /// left.
    pub(super) fn branch_done(&mut self, t: usize) -> Next {
        self.threads[t].done = true;
        if let Some((parent, _)) = self.threads[t].branch {
            let p = &mut self.threads[parent as usize];
            p.open = p.open.saturating_sub(1);
            if p.open == 0 {
                self.threads
                    .retain(|th| !(th.done && th.branch.is_some_and(|(of, _)| of == parent)));
                self.active = parent;
            }
        }
        Next::Go
    }
}

/// What the threads of a search other than one line of refinement hold: the thread that
/// chooses and the threads it is a branch of do not count; every other thread's frames and
/// kept claims do.
pub(super) struct Lines<'a, D: Domain, const DEPTH: usize> {
    pub(super) threads: &'a [Thread<D, DEPTH>],
    pub(super) own: usize,
}

impl<D: Domain, const DEPTH: usize> Lines<'_, D, DEPTH> {
    fn in_line(&self, u: usize) -> bool {
        let mut at = Some(self.own);
        // Each branch's parent comes before it: the chain is at most THREADS long.
        for _ in 0..=self.threads.len() {
            match at {
                Some(t) if t == u => return true,
                Some(t) => {
                    at = self
                        .threads
                        .get(t)
                        .and_then(|th| th.branch)
                        .map(|b| b.0 as usize)
                }
                None => return false,
            }
        }
        false
    }
}

impl<D: Domain, const DEPTH: usize> Held for Lines<'_, D, DEPTH> {
    fn held(&self, object: u16) -> bool {
        D::RESERVES
            && self.threads.iter().enumerate().any(|(u, th)| {
                !self.in_line(u)
                    && (th.kept.contains(&object)
                        || th.frames.iter().any(|m| D::reserved(m).contains(object)))
            })
    }
}
