//! The MPS2 boards' watchdog (an Arm CMSDK APB watchdog at 0x4000_8000, clocked at 25 MHz),
//! and how a stall is told to the next boot.
//!
//! The watchdog counts down from `LOAD`; fed, it starts again. Run out once, it raises the NMI:
//! the handler writes a marker into RAM that no startup code clears (`.uninit`), then waits.
//! Run out a second time, it resets the board (QEMU resets the whole machine and reloads the
//! image; RAM outside the image keeps its contents). The next boot finds the marker and says
//! so ([`boot_report`]). If the reset never comes, the handler says it over semihosting and
//! exits QEMU with [`NOT_RESET`].
// Memory-mapped registers and RAM kept across a reset can only be reached through volatile
// raw-pointer accesses.
#![allow(unsafe_code)]

use core::mem::MaybeUninit;
use core::ptr::{addr_of_mut, read_volatile, write_volatile};
pub use rae_board::host::{decimal, exit, say};

const BASE: usize = 0x4000_8000;
const LOAD: *mut u32 = BASE as *mut u32;
const VALUE: *mut u32 = (BASE + 0x04) as *mut u32;
const CTRL: *mut u32 = (BASE + 0x08) as *mut u32;
const INTCLR: *mut u32 = (BASE + 0x0C) as *mut u32;
const LOCK: *mut u32 = (BASE + 0xC00) as *mut u32;

const UNLOCK: u32 = 0x1ACC_E551;
const INTEN: u32 = 1 << 0;
const RESEN: u32 = 1 << 1;

/// The watchdog's clock on the MPS2 boards (QEMU's mps2 `SYSCLK`).
pub const CLOCK_HZ: u32 = 25_000_000;

/// The QEMU exit status of a stall that the watchdog caught but whose reset never came.
pub const NOT_RESET: u32 = 3;

/// Register reads the NMI handler waits for the reset: many periods at QEMU's speed.
const WAIT_SPINS: u32 = 100_000_000;

/// The marker's first word when the NMI handler wrote it.
const STALLED: u32 = 0x5741_5444;

/// Kept across a reset: the magic word and the count of feeds before the stall.
#[link_section = ".uninit.rae_watchdog"]
static mut MARK: MaybeUninit<[u32; 2]> = MaybeUninit::uninit();

/// Feeds before the stall, for the marker.
static mut FEEDS: u32 = 0;

fn mark() -> *mut [u32; 2] {
    // Only the address is taken here.
    addr_of_mut!(MARK).cast()
}

fn unlocked(f: impl FnOnce()) {
    // SAFETY: BASE is the watchdog's register block on this board; LOCK guards the others.
    unsafe {
        write_volatile(LOCK, UNLOCK);
        f();
        write_volatile(LOCK, 0);
    }
}

/// Starts the watchdog: the NMI after `ticks` of its clock without a feed, the reset after
/// twice that.
pub fn start(ticks: u32) {
    unlocked(|| unsafe {
        // SAFETY: writes to the watchdog's registers, unlocked.
        write_volatile(LOAD, ticks);
        write_volatile(CTRL, INTEN | RESEN);
    });
}

/// Feeds the watchdog: its count starts again from `LOAD`.
#[inline]
pub fn feed() {
    unlocked(|| unsafe {
        // SAFETY: a write to INTCLR clears the interrupt and reloads the counter.
        write_volatile(INTCLR, 1);
        // SAFETY: FEEDS is written here and read by the NMI handler only, on one core.
        let feeds = addr_of_mut!(FEEDS);
        write_volatile(feeds, read_volatile(feeds).wrapping_add(1));
    });
}

/// Whether the last reset was the watchdog's after a stall, and the feeds before it; clears
/// the marker, so a later reset of another cause is not taken for one.
pub fn stalled_before() -> Option<u32> {
    let mark = mark();
    // SAFETY: MARK is plain words in RAM; any bit pattern is a valid [u32; 2].
    let [magic, feeds] = unsafe { read_volatile(mark) };
    unsafe { write_volatile(mark, [0, 0]) };
    (magic == STALLED).then_some(feeds)
}

/// Says over semihosting whether the watchdog reset the board: call it first thing at boot.
pub fn boot_report() -> Option<u32> {
    let feeds = stalled_before()?;
    let mut digits = [0u8; 10];
    say(&[
        b"firmware: reset by the watchdog after a stall (",
        decimal(feeds, &mut digits),
        b" feeds before it)\n",
    ]);
    Some(feeds)
}

/// The watchdog ran out: mark the stall for the next boot, then wait for the reset.
#[cortex_m_rt::exception]
unsafe fn NonMaskableInt() {
    // SAFETY: the marker and the feed count are plain words; the stalled code never resumes.
    unsafe {
        write_volatile(mark(), [STALLED, read_volatile(addr_of_mut!(FEEDS))]);
    }
    // The second expiry resets the board; past a generous wait, the reset did not come.
    for _ in 0..WAIT_SPINS {
        // SAFETY: reading VALUE has no side effect; the read keeps the loop from being elided.
        unsafe { read_volatile(VALUE) };
    }
    say(&[b"firmware: the watchdog caught a stall; no reset came\n"]);
    exit(NOT_RESET)
}
