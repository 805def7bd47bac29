//! The execution platform: what the engine acts through.
//!
//! The in-process simulator (`acting::sim`, feature `harness`), a serial link and a CAN link
//! are all implementations of [`Platform`]. The engine triggers commands with an id and learns, through
//! [`Platform::poll`], their status, the facts that keep ξ up to date, and the input stream of
//! external tasks and events.

use crate::acting::domain::Domain;
use core::convert::Infallible;
use core::fmt;

/// A triggered command's number, unique among the commands in flight.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CommandId(pub u16);

impl fmt::Display for CommandId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// A command's status, the slides' `status(m[i])`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Still being carried out.
    Running,
    /// Finished successfully.
    Done,
    /// Finished with a failure, and why.
    Failed(Reason),
}

/// Why a command failed: the platform's own code, or a cause the engine, the link or a
/// simulated world names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Reason {
    /// The platform's own failure code; what it means is the domain's platform's to say.
    Platform(u8),
    /// The command's precondition did not hold in the world's model.
    Precondition,
    /// The world has no model for the command, or its effects fall out of range.
    NoModel,
    /// No final status came within the command's timeout.
    Timeout,
    /// The link to the platform was lost while the command was in flight.
    LinkLost,
    /// The command was cancelled before it finished.
    Cancelled,
    /// The engine holds no record of the command (a status it cannot place).
    Untracked,
    /// The platform refused to trigger it.
    Refused,
    /// The engine restarted (or the link was lost) with the task open more times than the
    /// platform's end asks a task again: it gave the task up
    /// ([`crate::wire::endpoint::Endpoint::with_asks`]).
    Restarted,
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::Platform(code) => write!(f, "platform code {code}"),
            Reason::Precondition => f.write_str("precondition false"),
            Reason::NoModel => f.write_str("no model"),
            Reason::Timeout => f.write_str("timeout"),
            Reason::LinkLost => f.write_str("link lost"),
            Reason::Cancelled => f.write_str("cancelled"),
            Reason::Untracked => f.write_str("untracked command"),
            Reason::Refused => f.write_str("trigger refused"),
            Reason::Restarted => f.write_str("engine restarted"),
        }
    }
}

/// A platform's names for its own failure codes ([`Reason::Platform`]): the name of `code`, if
/// it has one. The platform defines its codes, so it names them (a domain's simulator does, in
/// its `reason` module); whoever prints a reason uses the names with [`Reason::named`].
pub type CodeNames = fn(code: u8) -> Option<&'static str>;

/// The [`CodeNames`] of a platform that names none of its codes.
pub fn no_names(code: u8) -> Option<&'static str> {
    let _ = code;
    None
}

/// A reason or a status printed with a platform's names for its codes: a named code prints its
/// name, any other as [`Display`](fmt::Display) prints it.
#[derive(Clone, Copy, Debug)]
pub struct Named<T> {
    value: T,
    names: CodeNames,
}

impl Reason {
    /// This reason, printed with `names` for the platform's codes.
    pub fn named(self, names: CodeNames) -> Named<Reason> {
        Named { value: self, names }
    }
}

impl Status {
    /// This status, printed with `names` for the platform's failure codes.
    pub fn named(self, names: CodeNames) -> Named<Status> {
        Named { value: self, names }
    }
}

impl fmt::Display for Named<Reason> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value {
            Reason::Platform(code) => match (self.names)(code) {
                Some(name) => f.write_str(name),
                None => fmt::Display::fmt(&self.value, f),
            },
            other => fmt::Display::fmt(&other, f),
        }
    }
}

impl fmt::Display for Named<Status> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value {
            Status::Failed(reason) => write!(f, "failure ({})", reason.named(self.names)),
            other => fmt::Display::fmt(&other, f),
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Running => f.write_str("running"),
            Status::Done => f.write_str("done"),
            Status::Failed(reason) => write!(f, "failure ({reason})"),
        }
    }
}

/// One item the platform delivers to the engine.
#[derive(Debug, PartialEq)]
pub enum Input<D: Domain> {
    /// An external task or an event for the input stream.
    Task(D::Task),
    /// A new status of a command in flight.
    Status(CommandId, Status),
    /// A state update observed by the platform.
    Fact(D::Fact),
    /// Stop the external task or event: its stack is dropped and its running commands are
    /// cancelled; its outcome is [`Outcome::Cancelled`].
    Cancel(D::Task),
    /// Stop progressing the stack of this external task or event until it is resumed.
    Suspend(D::Task),
    /// Progress the stack of this external task or event again.
    Resume(D::Task),
    /// This external task or event must be accomplished before the platform's clock
    /// ([`Platform::now`]) reaches the tick; past it, it is dropped as [`Outcome::DeadlineMissed`].
    Deadline(D::Task, u32),
}

// By hand: a derive would ask `D: Clone` of the domain marker itself.
impl<D: Domain> Clone for Input<D> {
    fn clone(&self) -> Self {
        match self {
            Input::Task(t) => Input::Task(t.clone()),
            Input::Status(id, s) => Input::Status(*id, *s),
            Input::Fact(f) => Input::Fact(f.clone()),
            Input::Cancel(t) => Input::Cancel(t.clone()),
            Input::Suspend(t) => Input::Suspend(t.clone()),
            Input::Resume(t) => Input::Resume(t.clone()),
            Input::Deadline(t, at) => Input::Deadline(t.clone(), *at),
        }
    }
}

/// What became of an external task or event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Its refinement stack ran to the end.
    Accomplished,
    /// No method instance was applicable when it was read ("failed to address").
    FailedToAddress,
    /// Every applicable instance was tried and failed ("failed to accomplish").
    FailedToAccomplish,
    /// The platform cancelled it.
    Cancelled,
    /// Its deadline passed.
    DeadlineMissed,
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Outcome::Accomplished => "accomplished",
            Outcome::FailedToAddress => "failed to address",
            Outcome::FailedToAccomplish => "failed to accomplish",
            Outcome::Cancelled => "cancelled",
            Outcome::DeadlineMissed => "deadline missed for",
        })
    }
}

/// The kinds of error a platform can report when asked to trigger a command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The platform cannot take another command now.
    Busy,
    /// The link to the platform is down.
    Link,
    /// Anything else.
    Other,
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ErrorKind::Busy => "platform busy",
            ErrorKind::Link => "link down",
            ErrorKind::Other => "platform error",
        })
    }
}

/// A platform's error, seen by the engine through its kind.
pub trait PlatformError: fmt::Debug {
    /// What kind of error this is.
    fn kind(&self) -> ErrorKind;
}

impl PlatformError for ErrorKind {
    fn kind(&self) -> ErrorKind {
        *self
    }
}

impl PlatformError for Infallible {
    fn kind(&self) -> ErrorKind {
        match *self {}
    }
}

/// The execution platform the engine acts through.
pub trait Platform<D: Domain> {
    /// What [`Platform::trigger`] can fail with. A failed trigger fails the command.
    type Error: PlatformError;

    /// Starts `command`; its status will arrive through [`Platform::poll`] under `id`.
    fn trigger(&mut self, id: CommandId, command: &D::Command) -> Result<(), Self::Error>;

    /// The next input, if any is waiting. The engine drains it at the start of every step.
    fn poll(&mut self) -> Option<Input<D>>;

    /// The platform's clock, in ticks, if it has one: deadlines and command timeouts are read
    /// against it. It may wrap; the engine compares ticks less than 2^31 apart.
    fn now(&self) -> Option<u32> {
        None
    }

    /// Stops command `id`, whose result is no longer wanted (its goal was reached, its task
    /// cancelled). No status is expected for it afterwards. Ignored unless the platform cares.
    fn cancel(&mut self, id: CommandId) {
        let _ = id;
    }

    /// The outcome of an external task or event. Ignored unless the platform cares.
    fn report(&mut self, task: &D::Task, outcome: Outcome) {
        let _ = (task, outcome);
    }

    /// The outcome of an external task or event and, for one that failed after a command of
    /// its own failed or was refused, why the latest such command did (a timeout, a lost link,
    /// the platform's code). The engine reports through this; by default it is
    /// [`Platform::report`], and a platform that passes outcomes on (a link) says why too.
    fn report_why(&mut self, task: &D::Task, outcome: Outcome, why: Option<Reason>) {
        let _ = why;
        self.report(task, outcome);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(code: u8) -> Option<&'static str> {
        (code == 9).then_some("sensor fault")
    }

    #[test]
    fn a_named_code_prints_its_name_and_others_print_as_before() {
        let failed = |r| Status::Failed(r).named(names).to_string();
        assert_eq!(failed(Reason::Platform(9)), "failure (sensor fault)");
        assert_eq!(failed(Reason::Platform(3)), "failure (platform code 3)");
        assert_eq!(failed(Reason::Timeout), "failure (timeout)");
        assert_eq!(Status::Done.named(names).to_string(), "done");
        assert_eq!(
            Reason::Platform(9).named(no_names).to_string(),
            "platform code 9"
        );
    }
}
