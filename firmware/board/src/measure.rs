//! Instruction counts of the engine's `Progress` and the link's frame decoding, the same on
//! every board: each operation runs [`RUNS`] times between two calls of [`rae_measure_mark`].
//! `scripts/measure` runs a board's measuring image under QEMU with one instruction per
//! translation block and counts the instructions executed between the marks. One routine, out
//! of line, for every board: the counts of two boards differ by their cores, not by how each
//! image inlined its harness (moving this routine out of the M4's measuring image moved its
//! counts by up to 40 instructions, a measure of how much inlining alone changes them).

use core::hint::black_box;
use domains::fetch::{Command, Domain as Fetch, State, Task, C2, R1};
use rae_core::wire::frame::{self, Accumulator, Feed};
use rae_core::wire::Message;
use rae_core::{CommandId, Input, Platform, Rae, Status};

/// How many times each measured operation runs.
pub const RUNS: u32 = 64;

/// A platform that takes every command and never answers, with a task to hand over first.
pub struct Silent(Option<Task>);

impl Platform<Fetch> for Silent {
    type Error = core::convert::Infallible;
    fn trigger(&mut self, _: CommandId, _: &Command) -> Result<(), Self::Error> {
        Ok(())
    }
    fn poll(&mut self) -> Option<Input<Fetch>> {
        self.0.take().map(Input::Task)
    }
}

/// The script finds the instructions between marks by this function's symbol.
#[inline(never)]
#[allow(unsafe_code)] // `no_mangle`: the script finds the function by its name.
#[no_mangle]
pub extern "C" fn rae_measure_mark(n: u32) {
    black_box(n);
}

/// Marks 0 to 9: the calibration (0, 1), a Progress step whose command is still running
/// (2, 3), a step that resumes a frame to its next command, clone included (4, 5), a status
/// frame decoded (6, 7), and the clone alone (8, 9).
pub fn progress_and_decode() {
    // Calibration: two marks back to back.
    rae_measure_mark(0);
    rae_measure_mark(1);

    // Progress on a stack whose command is still running.
    let mut rae: Rae<Fetch, 4, 16> = Rae::new(State::default());
    rae.step(&mut Silent(Some(Task::Fetch { r: R1, c: C2 })), &mut ());
    rae.step(&mut Silent(None), &mut ());
    rae_measure_mark(2);
    for _ in 0..RUNS {
        rae.step(black_box(&mut Silent(None)), &mut ());
    }
    rae_measure_mark(3);

    // Progress that resumes a frame to its next command (a fresh copy each time).
    let ready: Rae<Fetch, 4, 16> = {
        let mut r = Rae::new(State::default());
        r.step(&mut Silent(Some(Task::Fetch { r: R1, c: C2 })), &mut ());
        r
    };
    let mut copies = 0u32;
    rae_measure_mark(4);
    for _ in 0..RUNS {
        let mut r = black_box(&ready).clone();
        r.step(black_box(&mut Silent(None)), &mut ());
        copies += r.commands_in_flight() as u32;
    }
    rae_measure_mark(5);
    black_box(copies);

    // Decoding a status frame: every byte through the accumulator, then the message.
    decode_status();

    // The clone alone, to subtract from the second measure.
    rae_measure_mark(8);
    for _ in 0..RUNS {
        let r = black_box(&ready).clone();
        black_box(&r);
    }
    rae_measure_mark(9);
}

/// Marks 6 and 7: a status frame decoded, as the link decodes one. Out of line, so what is
/// counted is the decode alone: inlined into the caller's frame, beside the engines' 6 KB, every
/// access to the accumulator needed an extra instruction for its offset from the stack pointer
/// (above 4,095), some 40 instructions a frame that the link, whose accumulator is near, does
/// not spend.
#[inline(never)]
fn decode_status() {
    let (mut raw, mut out) = ([0u8; 32], [0u8; 32]);
    let status = Message::<Fetch>::Status {
        id: CommandId(3),
        status: Status::Done,
    };
    // As the link sends it: with a session tag and a sequence number.
    let header = rae_core::wire::Header { tag: 2, seq: 5 };
    let len = status.encode_with(header, &mut raw).unwrap_or(0);
    let n = frame::encode(raw.get(..len).unwrap_or(&[]), &mut out).unwrap_or(0);
    let mut acc: Accumulator<32> = Accumulator::new();
    let mut decoded = 0u32;
    rae_measure_mark(6);
    for _ in 0..RUNS {
        for &b in black_box(&out[..n]) {
            if let Feed::Frame(p) = acc.feed(b) {
                decoded += Message::<Fetch>::decode_with(p).is_ok() as u32;
            }
        }
    }
    rae_measure_mark(7);
    black_box(decoded);
}
