//! Issue 20's warehouse with every host tool, as a user's `main.rs` is: its messages are
//! longer than one classic CAN frame, so this builds only because CAN carries segments.
//! `cargo run --release -p rae-tests --example warehouse -- faults --transport can --runs 200`.

use rae_tests::warehouse;

fn main() -> std::process::ExitCode {
    rae_host::main("warehouse", warehouse::scenarios(), warehouse::believing)
}
