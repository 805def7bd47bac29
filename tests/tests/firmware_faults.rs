//! The firmware under faults, a seeded slice of `lab qemu faults --p 0.01`: every fetch
//! scenario once for the free-running firmware under QEMU (mps2-an386), through a wire that
//! drops and flips 1% of the bytes each way. No run may hang or end silently wrong: each ends
//! with the in-process outcomes, or with failures the firmware put down to the wire
//! ([`qemu::verdict`]).
//!
//! Without QEMU the test says so and passes, unless `RAE_REQUIRE_QEMU` is set (CI sets it).

use domains::fetch::sim::SCENARIOS;
use lab::qemu::{self, Tally, Verdict};

/// The byte loss and flip rate, as in the command's measured line.
const P: f64 = 0.01;

/// One seed per scenario: the seeds of the command's first run.
const SEED: u64 = 1;

#[test]
fn no_firmware_run_hangs_or_ends_silently_wrong_at_one_percent_byte_faults() {
    if !rae_tests::qemu_here() {
        return;
    }
    let image = qemu::build_firmware().expect("the firmware builds");
    let mut tally = Tally::default();
    for s in SCENARIOS {
        let verdict = qemu::fault_run(&image, s, P, SEED);
        eprintln!("{} seed {SEED}: {verdict}", s.name);
        assert!(
            matches!(verdict, Verdict::Same | Verdict::Reported(_)),
            "scenario {}: {verdict}",
            s.name
        );
        tally.add(&verdict);
    }
    eprintln!("{tally}");
    assert_eq!(tally.runs as usize, SCENARIOS.len());
}
