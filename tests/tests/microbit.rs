//! End to end on the Cortex-M0: the micro:bit firmware (nRF51822, `thumbv6m-none-eabi`) boots
//! under QEMU `-M microbit` and runs free on TIMER0, the host plays every fetch and every door
//! scenario for it over its UART in real time, and what crosses the wire must be what the
//! in-process run does, timing aside; QEMU's exit code (the firmware's semihosting exit) must be
//! 0, and the stack's high-water mark the firmware reports must leave room in its 16 KiB of RAM
//! for the 6 KiB budget (static RAM and stack together).
//!
//! Without QEMU the test says so and passes, unless `RAE_REQUIRE_QEMU` is set (CI sets it).

use lab::board::{self, Acting, Board};
use rae_host::{remote, run};
use std::process::Command;

/// The RAM budget of the micro:bit firmware with the link: static data and stack.
const RAM_BUDGET: u32 = 6 * 1024;
/// The flash target for the micro:bit images, the link included.
const FLASH_BUDGET: u32 = 16 * 1024;

/// `.data` plus `.bss` (and `.uninit`) of `image`, from arm-none-eabi-size's Berkeley line.
/// `arm-none-eabi-size`'s text, data and bss of `image`.
fn sections(image: &std::path::Path) -> Option<[u32; 3]> {
    let out = Command::new("arm-none-eabi-size")
        .arg(image)
        .output()
        .ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    let row: Vec<u32> = text
        .lines()
        .nth(1)?
        .split_whitespace()
        .take(3)
        .map(|n| n.parse().ok())
        .collect::<Option<_>>()?;
    Some([row[0], row[1], row[2]])
}

/// RAM the image takes before its stack: data and bss.
fn static_ram(image: &std::path::Path) -> Option<u32> {
    sections(image).map(|[_, data, bss]| data + bss)
}

/// Flash the image takes: text and data (its initial values).
fn flash(image: &std::path::Path) -> Option<u32> {
    sections(image).map(|[text, data, _]| text + data)
}

#[test]
fn the_microbit_acts_every_fetch_and_door_scenario_as_the_host_does() {
    if !rae_tests::qemu_here() {
        return;
    }
    let b = Board::Microbit;
    b.build().expect("the micro:bit firmware builds");
    let mut worst_stack = 0;

    let image = b.image(Acting::Fetch);
    for s in domains::fetch::sim::SCENARIOS {
        let r = board::run_fetch(b, &image, s).unwrap_or_else(|e| panic!("fetch {}: {e}", s.name));
        assert_eq!(
            r.code, 0,
            "fetch {}: QEMU exit code; said {}",
            s.name, r.said
        );
        let local = remote::wire_lines(run::fetch(s, 200).recorder.stamped());
        assert!(!r.report.lines.is_empty());
        assert!(
            remote::same_commands_and_outcomes(&r.report.lines, &local, s),
            "fetch {}: {:?} against {local:?}",
            s.name,
            r.report.lines
        );
        eprintln!(
            "{}: {} lines, {}",
            s.name,
            r.report.lines.len(),
            r.said.trim()
        );
        worst_stack = worst_stack.max(r.stack_high_water().expect("the stack is reported"));
    }
    let fetch_ram = static_ram(&image);
    let fetch_flash = flash(&image);

    let image = b.image(Acting::Door);
    for s in domains::door::sim::SCENARIOS {
        let r = board::run_door(b, &image, s).unwrap_or_else(|e| panic!("door {}: {e}", s.name));
        assert_eq!(
            r.code, 0,
            "door {}: QEMU exit code; said {}",
            s.name, r.said
        );
        let local = remote::wire_lines(run::door(s).recorder.stamped());
        assert!(!r.report.lines.is_empty());
        assert!(
            board::same_door_commands_and_outcomes(&r.report.lines, &local, s),
            "door {}: {:?} against {local:?}",
            s.name,
            r.report.lines
        );
        eprintln!(
            "{}: {} lines, {}",
            s.name,
            r.report.lines.len(),
            r.said.trim()
        );
        worst_stack = worst_stack.max(r.stack_high_water().expect("the stack is reported"));
    }

    // arm-none-eabi-size comes with QEMU in CI; without it only the stack is checked.
    for (name, bytes) in [("fetch", fetch_flash), ("door", flash(&image))] {
        let bytes = bytes.unwrap_or(0);
        assert!(
            bytes <= FLASH_BUDGET,
            "flash: the {name} image is {bytes} B, over {FLASH_BUDGET}"
        );
    }
    let statics = fetch_ram.max(static_ram(&image)).unwrap_or(0);
    assert!(
        statics + worst_stack <= RAM_BUDGET,
        "RAM: {statics} B static + {worst_stack} B stack over {RAM_BUDGET}"
    );
}

/// The micro:bit's copy and clear routines (`firmware/boards/microbit/src/mem.rs`), compiled for
/// the host: every length up to 40 bytes at every alignment, overlapping both ways for the move,
/// against the standard library's copies.
#[path = "../../firmware/boards/microbit/src/mem.rs"]
mod routines;

#[allow(unsafe_code)]
mod mem {
    use super::routines;

    /// A buffer of distinct bytes, aligned to a word.
    #[repr(align(4))]
    struct Buffer([u8; 96]);

    fn pattern() -> Buffer {
        let mut b = Buffer([0; 96]);
        for (i, x) in b.0.iter_mut().enumerate() {
            *x = i as u8 ^ 0xA5;
        }
        b
    }

    #[test]
    fn copies_and_clears_match_the_standard_library() {
        for n in 0..40 {
            for d in 0..4 {
                for s in 0..4 {
                    let src = pattern();
                    let mut got = Buffer([0; 96]);
                    let mut want = Buffer([0; 96]);
                    want.0[d..d + n].copy_from_slice(&src.0[48 + s..48 + s + n]);
                    // SAFETY: both ranges lie inside their buffers and do not overlap.
                    unsafe {
                        routines::__aeabi_memcpy(
                            got.0.as_mut_ptr().add(d),
                            src.0.as_ptr().add(48 + s),
                            n,
                        )
                    };
                    assert_eq!(got.0, want.0, "memcpy n {n} dest +{d} src +{s}");
                }
                let mut got = pattern();
                let mut want = pattern();
                want.0[d..d + n].fill(0);
                // SAFETY: the range lies inside the buffer.
                unsafe { routines::__aeabi_memclr(got.0.as_mut_ptr().add(d), n) };
                assert_eq!(got.0, want.0, "memclr n {n} at +{d}");
            }
            // Word-aligned moves, the destination below, equal to and above the source.
            for (d, s) in [(8, 12), (8, 16), (12, 8), (16, 8), (8, 8), (40, 0), (0, 40)] {
                let mut got = pattern();
                let mut want = pattern();
                want.0.copy_within(s..s + n, d);
                let p = got.0.as_mut_ptr();
                // SAFETY: both ranges lie inside the buffer, word-aligned.
                unsafe { routines::__aeabi_memmove4(p.add(d), p.add(s), n) };
                assert_eq!(got.0, want.0, "memmove4 n {n} dest {d} src {s}");
            }
            // Moves at any alignment, overlapping both ways.
            for (d, s) in [
                (9, 12),
                (8, 15),
                (13, 10),
                (17, 9),
                (11, 11),
                (41, 2),
                (3, 42),
            ] {
                let mut got = pattern();
                let mut want = pattern();
                want.0.copy_within(s..s + n, d);
                let p = got.0.as_mut_ptr();
                // SAFETY: both ranges lie inside the buffer.
                unsafe { routines::__aeabi_memmove(p.add(d), p.add(s), n) };
                assert_eq!(got.0, want.0, "memmove n {n} dest {d} src {s}");
            }
        }
    }
}
