//! The stack's high-water mark: paint the free RAM below the stack with a pattern at start,
//! find the lowest byte the program overwrote at the end.
// Reading and writing RAM that no Rust object owns needs raw pointers.
#![allow(unsafe_code)]

use core::ptr::{addr_of, read_volatile, write_volatile};

extern "C" {
    // From cortex-m-rt's link.x: the start of the free RAM (past .bss and .uninit, whose words
    // a board may write after the painting, as mps2's watchdog marker) and the initial stack
    // pointer.
    static __sheap: u32;
    static _stack_start: u32;
}

const PATTERN: u32 = 0xA5A5_A5A5;

fn bounds() -> (usize, usize) {
    // Only the symbols' addresses are taken.
    (addr_of!(__sheap) as usize, addr_of!(_stack_start) as usize)
}

/// Paints the free RAM, from the end of the statics to a little below the current stack pointer.
#[inline(never)]
pub fn paint() {
    let here = 0u32;
    let sp = addr_of!(here) as usize;
    let (bottom, _) = bounds();
    let mut p = (bottom + 3) & !3;
    while p + 256 < sp {
        // SAFETY: the words between the end of the statics and the live stack belong to no object.
        unsafe { write_volatile(p as *mut u32, PATTERN) };
        p += 4;
    }
}

/// The most stack used since [`paint`], in bytes.
pub fn high_water() -> usize {
    let (bottom, top) = bounds();
    let mut p = (bottom + 3) & !3;
    // SAFETY: reads of words in RAM between the end of the statics and the stack's top.
    while p < top && unsafe { read_volatile(p as *const u32) } == PATTERN {
        p += 4;
    }
    top - p
}
