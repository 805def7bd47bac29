//! What a failed check returns.

/// An error was found and pushed into the stage's collector: the caller stops the construct
/// at hand and goes on with the next, so that every error is reported in one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reported;
