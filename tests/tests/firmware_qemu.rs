//! End to end: the firmware boots under QEMU (Cortex-M4, mps2-an386) and runs free on SysTick,
//! the host plays each fetch scenario for it over UART0 in real time, and what crosses the wire
//! must be what the in-process run does, timing aside (the same commands in the same order and
//! the same outcomes: [`remote::same_commands_and_outcomes`]); QEMU's exit code (the firmware's
//! semihosting exit) must be 0. The lockstep runs, tick for tick, are over sockets, the CAN
//! loopback and SLCAN (tests/wire.rs, tests/can.rs).
//!
//! Without QEMU the test says so and passes, unless `RAE_REQUIRE_QEMU` is set (CI sets it).

use domains::fetch::sim::SCENARIOS;
use lab::qemu;
use rae_host::{remote, run};

#[test]
fn the_firmware_acts_every_scenario_as_the_host_does() {
    if !rae_tests::qemu_here() {
        return;
    }
    let image = qemu::build_firmware().expect("the firmware builds");
    for s in SCENARIOS {
        let (report, code) =
            qemu::run(&image, s).unwrap_or_else(|e| panic!("scenario {}: {e}", s.name));
        assert_eq!(code, 0, "scenario {}: QEMU exit code", s.name);
        let local = remote::wire_lines(run::fetch(s, 200).recorder.stamped());
        assert!(
            remote::same_commands_and_outcomes(&report.lines, &local, s),
            "scenario {}: {:?} against {local:?}",
            s.name,
            report.lines
        );
        assert!(!report.lines.is_empty());
    }
}

/// The stack's high-water mark the firmware prints when the run ends comes from the painted
/// RAM (`rae_board::stack`): a real figure of a few KiB, as scripts/measure reports it, not the whole 4 MiB of RAM (which is what a painting overwritten
/// from below, as by the watchdog's marker, would read as).
#[test]
fn the_firmware_reports_its_stack_high_water_mark() {
    use lab::board::{self, Acting, Board};
    if !rae_tests::qemu_here() {
        return;
    }
    let b = Board::Mps2An386;
    b.build().expect("the firmware builds");
    let s = &SCENARIOS[0];
    let r = board::run_fetch(b, &b.image(Acting::Fetch), s).expect("the scenario runs");
    assert_eq!(r.code, 0, "QEMU exit code; said {}", r.said);
    let stack = r.stack_high_water().expect("the stack is reported");
    // The engine and the link live on the stack: more than a KiB, far less than the RAM.
    assert!(
        (1024..16 * 1024).contains(&stack),
        "stack high-water {stack} B; said {}",
        r.said
    );
}
