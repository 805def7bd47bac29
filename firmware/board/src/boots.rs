//! The board's incarnation: a number fresh at every boot, so the host tells a reset from a
//! wire gone quiet (`rae_core::wire::session::Incarnation`). Every board has RAM that keeps its
//! contents across a reset that is not a power cycle (the watchdog, a reset pin, a debugger's or
//! QEMU's `system_reset`): a boot counter lives there, in a `.uninit` section that the start-up
//! code neither loads nor zeroes, next to a check of itself. A power cycle leaves it garbage, the
//! check fails, and the counter starts from the fallback the caller gives (how long the host
//! took to say its first byte). A board with non-volatile memory or a hardware RNG can give
//! its own number instead ([`crate::Parts::incarnation`]).
//!
//! The numbers grow from boot to boot, as the session wants (a hello of a lower number than the
//! one the host knows is taken for a late one of an earlier session while the host still has
//! the old one; after a power cycle the fallback may come out lower, which costs at most the
//! host's liveness bound).
#![allow(unsafe_code)]

use core::ptr::{addr_of_mut, read_volatile, write_volatile};

/// The counter and its check, kept across resets.
#[link_section = ".uninit.rae_boots"]
static mut BOOTS: [u32; 2] = [0; 2];

/// What the check word of a counter `n` is: its complement mixed, so garbage seldom passes.
fn check(n: u32) -> u32 {
    !n ^ 0x5241_4542
}

/// This boot's incarnation: the counter kept across the last reset plus one, or `fallback`
/// after a power cycle; never 0.
pub fn next(fallback: u16) -> u16 {
    // SAFETY: read and written once, at boot, before anything else runs; a plain word pair.
    let (n, c) = unsafe {
        let p = addr_of_mut!(BOOTS) as *mut u32;
        (read_volatile(p), read_volatile(p.add(1)))
    };
    let n = if c == check(n) {
        n.wrapping_add(1)
    } else {
        u32::from(fallback)
    };
    let n = if n as u16 == 0 { n.wrapping_add(1) } else { n };
    // SAFETY: as above.
    unsafe {
        let p = addr_of_mut!(BOOTS) as *mut u32;
        write_volatile(p, n);
        write_volatile(p.add(1), check(n));
    }
    n as u16
}
