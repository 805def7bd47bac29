//! What a failed check returns.

/// An error was found and pushed into the stage's collector: the caller stops the construct
/// at hand and goes on with the next, so that every error is reported in one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Reported;

/// A warning the generated code makes rustc give at `span`: what may be meant, unlike an
/// error, which is certain to be wrong.
#[derive(Clone)]
pub struct Warning {
    pub span: proc_macro2::Span,
    /// The name of the deprecated item that carries it: what the warning is about.
    pub item: &'static str,
    pub note: String,
}
