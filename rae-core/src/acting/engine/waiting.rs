//! What a stack on the agenda waits for: a read-only query for a host that looks at an
//! engine from outside (a campaign telling a domain that waits on purpose from a hang, a run
//! that reached its tick limit saying why). `Progress` never calls it.

use super::{Rae, StackId};
use crate::acting::domain::{Coroutine, Domain, Step};
use crate::acting::platform::{CommandId, Status};

/// What stack's next `Progress` waits for, as [`Rae::waiting`] tells it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Waiting {
    /// The command its top entry (or its branch) triggered, still running as far as the
    /// engine has heard.
    Command(CommandId),
    /// A `wait_until` whose test does not hold in ξ: only a fact can end the wait.
    Condition,
    /// The branches of its top entry's `concurrent!` (each a stack of its own).
    Branches,
    /// Suspended, by the platform or by its own `suspend`.
    Suspended,
    /// Nothing: its next `Progress` takes a step, monitors a goal that now holds, or goes on
    /// with a `Retry`.
    Nothing,
}

impl<
        D: Domain,
        const STACKS: usize,
        const DEPTH: usize,
        const TRIED: usize,
        const COMMANDS: usize,
    > Rae<D, STACKS, DEPTH, TRIED, COMMANDS>
{
    /// What stack `id` waits for, or `None` if there is no such live stack. A `wait_until` is
    /// told apart from any other step by resuming a copy of the top entry's frame (or of the
    /// branch it runs) against ξ: `Condition` when the copy answers [`Step::Wait`]. The
    /// engine itself is not changed; the cost is one resume of that frame.
    pub fn waiting(&self, id: StackId) -> Option<Waiting> {
        let stack = self.agenda.iter().find(|s| s.is(id))?;
        if stack.suspended {
            return Some(Waiting::Suspended);
        }
        // A goal or stop condition that holds ends the wait at the next `Progress`.
        let monitored = stack.entries.iter().any(|e| {
            (e.goal && D::holds(&e.method.task(), &self.state))
                || (e.stop && e.method.stopped(&self.state))
        });
        if monitored {
            return Some(Waiting::Nothing);
        }
        let running = |id: CommandId| {
            let status = self.in_flight.iter().find(|c| c.id == id).map(|c| c.status);
            match status {
                Some(Status::Running) => Waiting::Command(id),
                _ => Waiting::Nothing,
            }
        };
        let step = match stack.entries.last() {
            Some(top) if top.branches > 0 => return Some(Waiting::Branches),
            Some(top) if top.failed => return Some(Waiting::Nothing),
            Some(top) => match top.waiting {
                Some(command) => return Some(running(command)),
                None => top.method.clone().resume(&self.state),
            },
            None => {
                if let Some(command) = stack.branch_waiting {
                    return Some(running(command));
                }
                let (parent, k) = stack.branch?;
                let frame = self
                    .agenda
                    .iter()
                    .find(|s| s.is(parent))
                    .and_then(|s| s.entries.last())?;
                frame.method.clone().resume_branch(k, &self.state)
            }
        };
        Some(match step {
            Step::Wait => Waiting::Condition,
            _ => Waiting::Nothing,
        })
    }
}
