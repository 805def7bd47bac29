//! The board reset for real, a seeded slice of `lab qemu resets`: a few fetch scenarios
//! for the free-running firmware under QEMU on both boards (mps2-an386 and micro:bit), each board
//! reset through QEMU's monitor (`system_reset`) at a seeded tick mid-run. No task may be lost,
//! no outcome or command doubled, no run hang or end silently wrong; and the boot counter the
//! firmware keeps in RAM survives the reset: the hello after it names the next session number.
//!
//! Without QEMU the test says so and passes, unless `RAE_REQUIRE_QEMU` is set (CI sets it).

use domains::fetch::sim::{EMERGENCY, FOUND_LATER, UNADDRESSED};
use lab::board::{Acting, Board};
use lab::qemu::Verdict;
use lab::resets::{self, Tally};

/// The seed of each run: its reset tick ([`resets::reset_tick`]).
const SEEDS: [u64; 2] = [1, 2];

#[test]
fn a_board_reset_mid_run_loses_no_task_and_doubles_nothing_on_either_board() {
    if !rae_tests::qemu_here() {
        return;
    }
    for board in Board::ALL {
        board.build().expect("the firmware builds");
        let image = board.image(Acting::Fetch);
        let mut tally = Tally::default();
        let mut reset = 0;
        for s in [&FOUND_LATER, &EMERGENCY, &UNADDRESSED] {
            for seed in SEEDS {
                let run = resets::reset_run(board, &image, s, seed);
                eprintln!("{} {} seed {seed}: {run}", board.name(), s.name);
                let what = format!("{} {} seed {seed}: {run}", board.name(), s.name);
                assert!(
                    matches!(run.verdict, Verdict::Same | Verdict::Reported(_)),
                    "{what}"
                );
                assert_eq!((run.lost, run.doubled), (0, 0), "{what}");
                // Each hello after the first names the number after the one before: the
                // counter kept in RAM, not the power-on fallback (which a reset would give
                // if the counter were lost: a number from the host's timing).
                assert!(!run.sessions.is_empty(), "{what}");
                for pair in run.sessions.windows(2) {
                    assert_eq!(pair[1], pair[0].wrapping_add(1).max(1), "{what}");
                }
                if run.reset {
                    reset += 1;
                    assert!(run.sessions.len() >= 2, "a reset, no new hello: {what}");
                }
                tally.add(&run);
            }
        }
        eprintln!("{}: {tally}", board.name());
        assert!(tally.clean(), "{}: {tally}", board.name());
        // The reset falls at the run's start at the latest for most seeds: runs that ended
        // before their reset tick are few.
        assert!(reset >= 4, "{}: {reset} runs reset", board.name());
    }
}
