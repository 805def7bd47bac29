//! The engine's worst case, in basic operations: what one `Progress` of one stack and one
//! [`Rae::step`] can cost, computed at compile time from the domain's figures
//! ([`Domain::MAX_RESUME_OPS`], [`Domain::MAX_SCAN_OPS`], [`Domain::MAX_UNTRIED_RESTART_OPS`],
//! [`Domain::MAX_TEST_OPS`]) and the engine's capacities.
//!
//! The unit is the macro's: one read, test, constant or arithmetic node of a method's code, one
//! step handed back. The engine's own work is counted in the same unit: one per element a scan
//! visits (an entry, a stack, a command in flight, a `tried` number), one per push, pop or call.
//! The platform's and the trace's work is theirs and is not counted, and so is a chooser's
//! other than [`super::FirstApplicable`] (a planner choosing with lookahead costs its own). Every sum saturates: a
//! figure that does not fit is `u32::MAX`, which reads as "no bound".
//!
//! The paths of one `Progress` exclude one another (a stack either waits, resumes or fails),
//! and the bound adds them all, so it holds for every path, and exceeds the worst path by
//! the cheaper ones.

use super::{Rae, RETRY_POPS};
use crate::acting::domain::Domain;
use crate::acting::reserve::RESERVE_MAX;

/// The figures and capacities the worst case is computed from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Figures {
    /// [`Domain::MAX_RESUME_OPS`].
    pub resume_ops: u32,
    /// [`Domain::MAX_INSTANCES`].
    pub instances: u32,
    /// [`Domain::MAX_SCAN_OPS`].
    pub scan_ops: u32,
    /// [`Domain::MAX_UNTRIED_RESTART_OPS`]: what the choice runs to get back past each tried
    /// instance (0 for a generated domain, which checks `tried` at the instance itself).
    pub restart_ops: u32,
    /// [`Domain::MAX_TEST_OPS`].
    pub test_ops: u32,
    /// What the choice runs, per instance it is handed, to see whether another line of
    /// refinement holds an object the instance reserves and to start again past it
    /// ([`crate::acting::reserve::first_free`]): every reserved object looked for in every
    /// entry of the agenda, and a walk back to the instance. 0 for a domain without
    /// reservations.
    pub held_ops: u32,
    /// The engine's `STACKS`.
    pub stacks: u32,
    /// The engine's `DEPTH`.
    pub depth: u32,
    /// The engine's `TRIED`.
    pub tried: u32,
    /// The engine's `COMMANDS`.
    pub commands: u32,
}

const fn add(a: u32, b: u32) -> u32 {
    a.saturating_add(b)
}

const fn mul(a: u32, b: u32) -> u32 {
    a.saturating_mul(b)
}

impl Figures {
    /// One test (a precondition, a `stop:` or a goal's condition): its operations and the call.
    pub const fn test(&self) -> u32 {
        add(self.test_ops, 1)
    }

    /// One `Instances(M, τ, ξ) \ tried` scan to the first untried candidate, as
    /// [`super::FirstApplicable`] runs it with [`Domain::first_untried`]: one walk over the
    /// task's instances, the applicable ones (at most `TRIED + 1` and at most the instances
    /// tested) each looked up in `tried`; each one found there costs `restart_ops` to get
    /// back past it (0 for a generated domain; a call started past it by default).
    ///
    /// With reservations, every instance may be handed and found held: each costs `held_ops`.
    pub const fn scan(&self) -> u32 {
        let handed = min(add(self.tried, 1), self.instances);
        let lookups = mul(handed, self.tried);
        let restarts = mul(min(self.tried, self.instances), self.restart_ops);
        let held = mul(self.instances, self.held_ops);
        add(add(add(self.scan_ops, restarts), add(lookups, 1)), held)
    }

    /// Forgetting (and cancelling) one command: finding it and retaining the others.
    pub const fn cancel(&self) -> u32 {
        add(mul(2, self.commands), 1)
    }

    /// A fresh command id: at most `COMMANDS + 1` candidates, each checked against the table.
    pub const fn fresh_command(&self) -> u32 {
        mul(add(self.commands, 1), add(self.commands, 1))
    }

    /// A fresh stack id, and a stack put in its place on the agenda (found and rotated in).
    pub const fn new_stack(&self) -> u32 {
        add(
            mul(add(self.stacks, 1), add(self.stacks, 1)),
            mul(2, self.stacks),
        )
    }

    /// Dropping every stack on the agenda: each entry's command cancelled, each stack scanned
    /// once for its children.
    pub const fn kill_all(&self) -> u32 {
        let per_stack = add(mul(add(self.depth, 1), self.cancel()), add(self.stacks, 1));
        mul(self.stacks, per_stack)
    }

    /// `Retry` of one stack in one `Progress`: at most [`RETRY_POPS`] entries (and at most
    /// `DEPTH`) popped, each with one scan for a candidate and a push.
    pub const fn retry(&self) -> u32 {
        let pops = min(self.depth, RETRY_POPS as u32);
        add(mul(pops, add(self.scan(), 3)), 1)
    }

    /// The monitoring of goals and `stop:` conditions: both tests on each of `DEPTH` entries.
    pub const fn monitor(&self) -> u32 {
        mul(self.depth, add(mul(2, self.test()), 1))
    }

    /// The most one step a body reached can cost to carry out, apart from a failure's
    /// `Retry`: a command triggered, a subtask refined (its goal tested, a scan, a push), an
    /// assignment, a split into at most `STACKS` sub-stacks, a body's end (its goal tested).
    pub const fn handle(&self) -> u32 {
        let trigger = add(self.fresh_command(), 3);
        let refine = add(add(self.test(), self.scan()), 2);
        let split = mul(self.stacks, self.new_stack());
        let done = add(self.test(), 2);
        add(add(trigger, refine), add(split, add(done, 1)))
    }

    /// One `Progress` of one stack, the worst path bounded by the sum of them all: monitoring;
    /// the entries above a goal reached or a stop cut, their commands cancelled, their
    /// sub-stacks dropped; the status of the command waited for; one `resume`; its step carried
    /// out; and a failure, which may climb from a branch to the stack that split, at most
    /// `STACKS` stacks, each retried and its siblings dropped.
    pub const fn progress(&self) -> u32 {
        let cut = add(mul(self.depth, self.cancel()), self.kill_all());
        let status = add(self.cancel(), 1);
        let resume = add(self.resume_ops, 1);
        let failure = mul(self.stacks, add(self.retry(), self.kill_all()));
        let body = add(add(status, resume), add(self.handle(), failure));
        add(add(self.monitor(), cut), body)
    }

    /// One input read: a new task addressed (its goal tested, a scan, a stack put in place), a
    /// status recorded, a cancel (a stack and its sub-stacks dropped), a suspend, resume or
    /// deadline (the agenda scanned), a fact applied. The costliest of them.
    pub const fn read(&self) -> u32 {
        let task = add(add(self.test(), self.scan()), add(self.new_stack(), 3));
        let status = add(self.commands, 1);
        let cancel = add(add(self.stacks, 1), self.kill_all());
        let control = add(self.stacks, 1);
        max(max(task, status), max(cancel, control))
    }

    /// One [`Rae::step`] that drains `inputs` inputs: each read, then `Progress` (or a missed
    /// deadline's drop) on each of at most `STACKS` stacks, then the dead ones swept.
    pub const fn step(&self, inputs: u32) -> u32 {
        let reads = mul(inputs, self.read());
        let visit = add(max(self.progress(), self.read()), 2);
        add(
            add(reads, mul(self.stacks, visit)),
            add(mul(2, self.stacks), 1),
        )
    }
}

const fn min(a: u32, b: u32) -> u32 {
    if a < b {
        a
    } else {
        b
    }
}

const fn max(a: u32, b: u32) -> u32 {
    if a > b {
        a
    } else {
        b
    }
}

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    /// The figures of this engine's worst case: its domain's and its capacities.
    pub const FIGURES: Figures = Figures {
        resume_ops: D::MAX_RESUME_OPS,
        instances: D::MAX_INSTANCES,
        scan_ops: D::MAX_SCAN_OPS,
        restart_ops: D::MAX_UNTRIED_RESTART_OPS,
        test_ops: D::MAX_TEST_OPS,
        held_ops: if D::RESERVES {
            // Each reserved object against each entry's, and the stack's line of parents.
            let entries = mul(mul(STACKS as u32, DEPTH as u32), RESERVE_MAX as u32);
            let looks = mul(
                RESERVE_MAX as u32,
                add(entries, mul(STACKS as u32, STACKS as u32)),
            );
            add(looks, D::MAX_RESTART_OPS)
        } else {
            0
        },
        // The capacities are at most 255, checked when an engine is built.
        stacks: STACKS as u32,
        depth: DEPTH as u32,
        tried: TRIED as u32,
        commands: COMMANDS as u32,
    };

    /// The most basic operations one `Progress` of one stack can run ([`Figures::progress`]).
    pub const PROGRESS_OPS: u32 = Self::FIGURES.progress();

    /// The most basic operations one [`Rae::step`] can run when the platform hands it at most
    /// `inputs` inputs ([`Figures::step`]).
    pub const fn step_ops(inputs: u32) -> u32 {
        Self::FIGURES.step(inputs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figures() -> Figures {
        Figures {
            resume_ops: 10,
            instances: 3,
            scan_ops: 20,
            restart_ops: 6,
            test_ops: 4,
            held_ops: 0,
            stacks: 2,
            depth: 3,
            tried: 2,
            commands: 2,
        }
    }

    #[test]
    fn a_scan_walks_the_instances_once_and_restarts_past_each_tried_one() {
        // The walk 20; 2 tried instances, each a restart 6; 3 instances handed back, each
        // looked up among 2 tried; the call.
        assert_eq!(figures().scan(), 20 + 2 * 6 + 3 * 2 + 1);
        // One instance: handed back once, restarted past once.
        let one = Figures {
            instances: 1,
            ..figures()
        };
        assert_eq!(one.scan(), 20 + 6 + 2 + 1);
    }

    #[test]
    fn with_reservations_every_instance_may_be_found_held() {
        let held = Figures {
            held_ops: 50,
            ..figures()
        };
        assert_eq!(held.scan(), figures().scan() + 3 * 50);
    }

    #[test]
    fn progress_grows_with_every_figure() {
        let base = figures().progress();
        let grown = [
            Figures {
                resume_ops: 11,
                ..figures()
            },
            Figures {
                tried: 3,
                ..figures()
            },
            Figures {
                scan_ops: 21,
                ..figures()
            },
            Figures {
                restart_ops: 7,
                ..figures()
            },
            Figures {
                test_ops: 5,
                ..figures()
            },
            Figures {
                held_ops: 1,
                ..figures()
            },
            Figures {
                depth: 4,
                ..figures()
            },
            Figures {
                stacks: 3,
                ..figures()
            },
        ];
        for g in grown {
            assert!(g.progress() > base, "{g:?}");
        }
        assert_eq!(
            Figures {
                resume_ops: 11,
                ..figures()
            }
            .progress(),
            base + 1
        );
    }

    #[test]
    fn a_retry_pops_at_most_retry_pops_entries_whatever_the_depth() {
        let at = |depth| Figures { depth, ..figures() };
        let pops = RETRY_POPS as u32;
        assert_eq!(at(pops).retry(), pops * (figures().scan() + 3) + 1);
        assert_eq!(at(pops + 1).retry(), at(pops).retry());
        assert_eq!(at(255).retry(), at(pops).retry());
        assert!(at(pops - 1).retry() < at(pops).retry());
    }

    #[test]
    fn an_unknown_figure_gives_no_bound() {
        let f = Figures {
            test_ops: u32::MAX,
            ..figures()
        };
        assert_eq!(f.progress(), u32::MAX);
        assert_eq!(f.step(1), u32::MAX);
    }

    #[test]
    fn a_step_counts_each_input_read() {
        let f = figures();
        assert_eq!(f.step(3) - f.step(2), f.read());
    }
}
