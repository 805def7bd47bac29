//! End to end, live: the firmware built with its `live` feature boots under QEMU (Cortex-M4,
//! mps2-an386) and sends the engine's events as trace messages, within its budget of 4 events
//! and 40 bytes a tick, beside the link's own messages; the host plays fetch scenarios for it in
//! real time and feeds every trace message it receives to a `LiveView`. The trees rebuilt from
//! the firmware's events must be the in-process run's own (as tests/live.rs checks for an
//! engine in process), with no event dropped on the way, and the commands and outcomes must
//! still be the in-process run's (`remote::same_commands_and_outcomes`).
//!
//! Without QEMU the test says so and passes, unless `RAE_REQUIRE_QEMU` is set (CI sets it).

use domains::fetch::sim::{FetchWorld, SCENARIOS};
use domains::fetch::State;
use lab::qemu;
use rae_core::acting::sim::World;
use rae_host::live::LiveView;
use rae_host::render::Recorder;
use rae_host::{remote, run};
use std::time::Duration;

/// Scenarios whose commands and trees do not hang on when the host's inputs reach the engine:
/// a task told at the start, its commands answered in order.
const LIVE_SCENARIOS: [&str; 2] = ["sensor-failure", "known-position"];

#[test]
fn the_trees_rebuilt_from_the_firmwares_live_events_are_the_in_process_runs() {
    if !rae_tests::qemu_here() {
        return;
    }
    let image = qemu::build_live_firmware().expect("the live firmware builds");
    for name in LIVE_SCENARIOS {
        let s = SCENARIOS.iter().find(|s| s.name == name).unwrap();
        // The firmware's engine starts from the default state and is told the known facts.
        let mut view = LiveView::with(
            Recorder::new().with_code_names(<FetchWorld as World<_>>::code_name),
            State::default(),
        );
        let mut draws = 0u32;
        let (report, code) =
            qemu::run_live(&image, s, &mut view, Duration::from_millis(50), &mut |_| {
                draws += 1
            })
            .unwrap_or_else(|e| panic!("scenario {name}: {e}"));
        assert_eq!(code, 0, "scenario {name}: QEMU exit code");
        let local = run::fetch(s, 200);
        let lines = remote::wire_lines(local.recorder.stamped());
        assert!(
            remote::same_commands_and_outcomes(&report.lines, &lines, s),
            "scenario {name}: {:?} against {lines:?}",
            report.lines
        );
        let c = view.counts();
        assert!(c.events > 0, "scenario {name}: no trace event came");
        assert_eq!(
            (c.lost, c.damaged, c.unplaced),
            (0, 0, 0),
            "scenario {name}"
        );
        assert!(view.history().gaps.is_empty(), "scenario {name}");
        assert!(!local.recorder.tree().is_empty());
        assert_eq!(
            view.recorder().tree(),
            local.recorder.tree(),
            "scenario {name}: the trees from the firmware's events"
        );
        // Drawn while the events came, and once at the end.
        assert!(draws >= 1, "scenario {name}");
    }
}
