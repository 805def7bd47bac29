//! The DSL's compile-time checks: every `tests/ui/*.rs` must fail to compile with the message in
//! its `.stderr`; every `tests/ui/pass/*.rs` must compile and run.
//!
//! The `.stderr` files are tied to the toolchain pinned in `rust-toolchain.toml`; regenerate
//! them with `TRYBUILD=overwrite cargo test -p rae-tests --test ui` after a toolchain change,
//! and read the diff.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
}
