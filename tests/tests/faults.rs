//! The fault campaign in small: seeded free-running runs of every fetch and door scenario over
//! serial, the CAN loopback bus and SLCAN, with each fault at every probability, held to the
//! targets a real wire asks for (issue 10): no panic, nothing forged accepted, no hang, nothing
//! silently wrong, and at 1% byte loss at least 95% of runs ending as in-process.
//!
//! A hang is a run not over within [`HANG_LIMIT`] ticks, ten times the liveness bound: every
//! run ends before, as in-process or with a link failure reported, so a hang is a defect.
//! `cargo run --release -p lab -- faults` prints the whole table.

use rae_core::wire::slcan::Slcan;
use rae_host::faults::channel::{ByteEnd, Shared, Side};
use rae_host::faults::harness::{self, Medium, Verdict, GIVE_UP, HANG_LIMIT, SILENCE};
use rae_host::faults::{campaign, Cases, Fault, Plan, Tally, Wire, PROBABILITIES};

/// Runs per row: two per scenario, so every scenario meets every fault.
fn runs(cases: &Cases) -> u32 {
    2 * cases.len() as u32
}

/// Each row of `fault`, over every transport at every probability.
fn rows_of(fault: Fault, runs: u32) -> Vec<(String, Tally)> {
    let cases = lab::campaigns::cases();
    let plan = Plan {
        rows: Plan::rows(&Wire::ALL, &[fault], &PROBABILITIES),
        runs,
        seed: 10,
        budget: HANG_LIMIT,
        threads: 1,
    };
    let tallies = campaign(&cases, &plan);
    plan.rows
        .iter()
        .zip(tallies)
        .map(|(row, t)| (rae_host::faults::campaign::line(row, &t), t))
        .collect()
}

/// Asserts that no row of `fault` hangs, is silently wrong, loses or doubles a task or a
/// command (as the platform counts them), panics or accepts a forgery.
fn survives(fault: Fault) {
    let cases = lab::campaigns::cases();
    let rows = rows_of(fault, runs(&cases));
    for (line, _) in &rows {
        println!("{line}");
    }
    for (line, t) in rows {
        assert_eq!(t.runs, runs(&cases));
        assert_eq!(
            (
                t.hangs,
                t.silent_wrong,
                t.lost,
                t.doubled,
                t.panics,
                t.forged
            ),
            (0, 0, 0, 0, 0, 0),
            "{line}"
        );
    }
}

#[test]
fn over_a_clean_wire_every_run_is_the_in_process_run_tick_for_tick() {
    let cases = lab::campaigns::cases();
    assert!(cases.len() >= 12, "the fetch scenarios and the doors");
    for wire in Wire::ALL {
        for fault in Fault::ALL {
            for k in 0..cases.len() {
                let run = cases.run(k, wire, fault, 0.0, 1, HANG_LIMIT);
                assert_eq!(run.verdict, Verdict::Same, "{wire:?} {fault:?} case {k}");
                assert_eq!(run.ticks, cases.ticks(k), "{wire:?} {fault:?} case {k}");
                assert_eq!(run.forged, 0);
            }
        }
    }
}

#[test]
fn a_wire_that_carries_nothing_ends_every_run_reported_when_the_host_gives_up() {
    // The session can never be opened: the host gives each run up, reporting the link lost
    // and its tasks still open, once the platform's end has had no session for `GIVE_UP`
    // ticks, never waiting for ever.
    let cases = lab::campaigns::cases();
    for wire in Wire::ALL {
        for k in 0..cases.len() {
            let run = cases.run(k, wire, Fault::Drop, 1.0, k as u64, HANG_LIMIT);
            assert_eq!(run.verdict, Verdict::Reported, "{wire:?} case {k}");
            assert!(
                run.ticks <= GIVE_UP + 1,
                "{wire:?} case {k}: {} ticks",
                run.ticks
            );
        }
    }
}

#[test]
fn no_fault_makes_a_run_panic_or_accept_a_forged_message() {
    let cases = lab::campaigns::cases();
    for fault in Fault::ALL {
        for (line, t) in rows_of(fault, runs(&cases)) {
            assert_eq!((t.panics, t.forged), (0, 0), "{line}");
        }
    }
}

#[test]
fn the_campaign_is_seeded_and_sees_faults() {
    let a = rows_of(Fault::Drop, 15);
    assert_eq!(a, rows_of(Fault::Drop, 15), "the same seed, the same table");
    let worst = a.last().map(|(_, t)| *t).unwrap_or_default();
    assert!(worst.same < worst.runs, "20% byte loss changes some runs");
}

#[test]
fn a_slice_of_the_campaign_replays_the_same_runs_as_the_whole() {
    let cases = lab::campaigns::cases();
    let plan = |rows| Plan {
        rows,
        runs: 30,
        seed: 5,
        budget: HANG_LIMIT,
        threads: 2,
    };
    let whole = plan(Plan::rows(&Wire::ALL, &[Fault::Flip], &[0.01, 0.05]));
    let slice = plan(Plan::rows(&[Wire::Slcan], &[Fault::Flip], &[0.05]));
    let all = campaign(&cases, &whole);
    assert_eq!(all.len(), 6);
    assert_eq!(campaign(&cases, &slice), [all[5]]);
}

/// Bare SLCAN lines, without their check: a flipped hex digit can read as another frame.
struct BareSlcan;

impl Medium for BareSlcan {
    type Unit = Vec<u8>;
    type Transport = rae_core::wire::can::CanBus<Slcan<ByteEnd>>;
    fn end(channel: &Shared<Vec<u8>>, side: Side) -> Self::Transport {
        let node = if side == Side::Engine { 1 } else { 2 };
        rae_core::wire::can::CanBus::new(Slcan::plain(ByteEnd::new(channel, side)), node)
    }
}

#[test]
fn a_message_damaged_past_the_check_is_counted_as_forged() {
    // The tap must see what an unchecked line lets through, or its zero above means nothing.
    let cases: Vec<_> = domains::fetch::sim::SCENARIOS
        .iter()
        .map(|s| harness::Case::new(s.name, s.initial_state(), s.world(), s.script()))
        .collect();
    let forged: u32 = (0..60)
        .map(|k| {
            let case = &cases[k % 8];
            harness::run::<_, _, BareSlcan>(case, Fault::Flip, 0.01, k as u64, HANG_LIMIT).forged
        })
        .sum();
    assert!(forged > 0, "flipped bare SLCAN lines were all refused");
}

#[test]
fn the_link_survives_byte_drops() {
    // At 20% few frames survive (an SLCAN line of a hello about 1%): most runs end with the
    // link lost and reported, none hangs.
    survives(Fault::Drop);
}

#[test]
fn the_link_survives_bit_flips() {
    survives(Fault::Flip);
}

#[test]
fn the_link_survives_duplicated_frames() {
    survives(Fault::Duplicate);
}

#[test]
fn the_link_survives_delays_and_reordering() {
    survives(Fault::Delay);
}

#[test]
fn the_link_survives_link_cuts() {
    survives(Fault::Cut);
}

#[test]
fn the_link_survives_platform_restarts() {
    survives(Fault::Restart);
}

#[test]
fn no_task_is_lost_or_doubled_across_engine_restarts() {
    survives(Fault::EngineRestart);
}

#[test]
fn an_engine_restart_under_its_old_number_is_noticed_and_loses_nothing() {
    survives(Fault::EngineRestartSame);
}

#[test]
fn the_link_survives_partitions_past_the_liveness_bound() {
    survives(Fault::Partition);
}

#[test]
fn frames_of_an_earlier_session_change_nothing() {
    survives(Fault::Stale);
}

#[test]
fn strangers_hellos_and_floods_neither_cut_nor_stall_the_link() {
    survives(Fault::ForeignHello);
    survives(Fault::Flood);
}

#[test]
fn a_partition_shorter_than_the_liveness_bound_changes_no_outcome() {
    // Each run has about one partition at 1% a tick; its commands' timeouts stand still
    // while the wire is silent, so none times out behind the cut.
    let cases = lab::campaigns::cases();
    let plan = Plan {
        rows: Plan::rows(&Wire::ALL, &[Fault::ShortPartition], &[0.01]),
        runs: 4 * runs(&cases),
        seed: 5,
        budget: HANG_LIMIT,
        threads: 1,
    };
    for (row, t) in plan.rows.iter().zip(campaign(&cases, &plan)) {
        let line = rae_host::faults::campaign::line(row, &t);
        assert_eq!(t.same, t.runs, "{line}");
    }
}

#[test]
fn at_one_percent_byte_loss_at_least_95_percent_of_runs_end_as_in_process() {
    let cases = lab::campaigns::cases();
    let plan = Plan {
        rows: Plan::rows(&Wire::ALL, &[Fault::Drop], &[0.01]),
        runs: 4 * runs(&cases),
        seed: 11,
        budget: HANG_LIMIT,
        threads: 1,
    };
    for (row, t) in plan.rows.iter().zip(campaign(&cases, &plan)) {
        let line = rae_host::faults::campaign::line(row, &t);
        assert!(t.same * 100 >= t.runs * 95, "{line}");
    }
}

/// Issue 10's hang after the outcome gained its reason: SLCAN, 20% bit flips, run 445 of the
/// campaign's seed 1 (door scenario `away`). The short frames (acknowledgements, hellos) got
/// through, the outcome's longer lines never did: the engine lost the platform for leaving
/// the outcome unacknowledged, took it back at its next tagged acknowledgement, and so on for
/// ever, while the platform, hearing the engine all along, never lost it. Now a peer lost for
/// not acknowledging is taken back only by its hello, the engine's hello naming no peer tells
/// the platform it was lost, and the run ends reported well within the budget.
#[test]
fn an_outcome_that_never_gets_through_ends_the_run_reported_not_hung() {
    let cases = lab::campaigns::cases();
    let row = campaign::Row {
        wire: Wire::Slcan,
        fault: Fault::Flip,
        p: 0.2,
    };
    let k = 445;
    assert_eq!(cases.name(k as usize), "away");
    let run = campaign::guarded(&cases, row, k, campaign::run_seed(1, &row, k), HANG_LIMIT);
    assert_eq!(run.verdict, Verdict::Reported, "{run:?}");
    assert!(
        run.ticks <= 5 * SILENCE,
        "ended within a few liveness bounds: {run:?}"
    );
}

/// A yard of one tap and two beds, the tap reserved by the bed it waters: the second bed's
/// task, asked when the first is done in process, fails when a slow wire makes the two
/// overlap (the tap is held, no other tap to choose). Its outcomes depend on when the tasks
/// arrive, as the template's garden's do.
#[rae_macros::domain]
mod yard {
    state! {
        /// The taps.
        type Tap = { tap };
        /// The beds.
        type Bed = { roses, herbs };
        /// Whether bed `b` has been watered.
        watered(b: Bed) -> bool = false;
    }
    action! {
        /// Waters `b` from `t`.
        pour(t: Tap, b: Bed)
        pre: !watered(b)
        eff { watered(b) = true; }
    }
    task! {
        /// Water bed `b`.
        water(b: Bed);
    }
    method! {
        /// Pour from a tap, which waters one bed at a time.
        m_water(t: Tap, b: Bed) for water(b)
        reserves: t
        pre: !watered(b)
        { pour(t, b) }
    }
}

/// The yard's world: a pour takes five ticks and waters its bed.
#[derive(Clone)]
struct Hose;

impl rae_core::acting::sim::World<yard::Domain> for Hose {
    fn duration(&self, _: &yard::Command) -> u32 {
        5
    }

    fn finish(
        &mut self,
        command: &yard::Command,
        observe: &mut dyn FnMut(yard::Fact),
    ) -> Result<(), rae_core::Reason> {
        let yard::Command::Pour { b, .. } = *command;
        observe(yard::Fact::Watered { b, value: true });
        Ok(())
    }
}

/// The roses at tick 0, the herbs at 10: four ticks after the roses are done in process.
const YARD: [(u32, yard::Task); 2] = [
    (0, yard::Task::Water { b: yard::ROSES }),
    (10, yard::Task::Water { b: yard::HERBS }),
];

#[test]
fn a_run_carried_faithfully_but_later_is_retimed_not_silently_wrong() {
    // What the template's garden showed: under a short partition or byte loss, a run whose
    // tasks overlap ends with other outcomes though the wire carried every message once and
    // in order. The engine did right by what it was told; the campaign counts it retimed.
    let mut cases = Cases::new();
    cases.push(harness::Case::new(
        "yard",
        yard::State::default(),
        Hose,
        rae_core::acting::sim::Script::tasks(&YARD),
    ));
    let plan = Plan {
        rows: Plan::rows(&Wire::ALL, &[Fault::Drop, Fault::ShortPartition], &[0.05]),
        runs: 40,
        seed: 19,
        budget: HANG_LIMIT,
        threads: 1,
    };
    let mut total = Tally::default();
    for (row, t) in plan.rows.iter().zip(campaign(&cases, &plan)) {
        let line = rae_host::faults::campaign::line(row, &t);
        assert_eq!(
            (
                t.silent_wrong,
                t.hangs,
                t.lost,
                t.doubled,
                t.panics,
                t.forged
            ),
            (0, 0, 0, 0, 0, 0),
            "{line}"
        );
        total.merge(&t);
    }
    assert!(total.same > 0, "{total}");
    assert!(
        total.retimed > 0,
        "the yard's outcomes depend on timing: {total}"
    );
}
