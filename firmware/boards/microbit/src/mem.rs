//! The Cortex-M0's copy and clear routines, small: the `__aeabi_mem*` calls that LLVM emits for
//! moves, copies and zeroing, a word at a time where both ends are word-aligned (the engine's
//! frames and messages are) and a byte at a time otherwise. compiler-builtins' versions, which
//! these replace (its are weak symbols, as the run-time ABI intends), are unrolled and shift
//! misaligned words into place: 2,400 bytes of the 16 KiB budget, against 150 here, which took
//! both images under it (fetch 17,668 B to 15,428 B, door 18,620 B to 16,380 B). The price is
//! speed on long copies: a clone of the fetch engine takes 8,758 instructions against 5,967;
//! a `Progress` step, which copies little, counts the same (scripts/measure microbit).
//!
//! Volatile accesses keep LLVM from recognising the loops as copies and calling these routines
//! from themselves.
// The run-time ABI's routines, replaced: unmangled symbols and raw pointers.
#![allow(unsafe_code)]

use core::ptr::{read_volatile, write_volatile};

/// Whether `a` and `b` are both word-aligned.
fn aligned(a: usize, b: usize) -> bool {
    (a | b) & 3 == 0
}

/// Copies `n` bytes from `s` to `d`, front to back: a word at a time while both are aligned.
///
/// # Safety
/// `s` is valid for reads and `d` for writes of `n` bytes; if they overlap, `d` is below `s`.
unsafe fn forward(d: usize, s: usize, n: usize) {
    let mut k = 0;
    if aligned(d, s) {
        while k + 4 <= n {
            // SAFETY: both aligned, k + 4 <= n.
            unsafe { write_volatile((d + k) as *mut u32, read_volatile((s + k) as *const u32)) };
            k += 4;
        }
    }
    while k < n {
        // SAFETY: k < n.
        unsafe { write_volatile((d + k) as *mut u8, read_volatile((s + k) as *const u8)) };
        k += 1;
    }
}

/// Copies `n` bytes from `s` to `d`, back to front: for `d` above an overlapping `s`; a word at
/// a time while both are aligned.
///
/// # Safety
/// `s` is valid for reads and `d` for writes of `n` bytes.
unsafe fn backward(d: usize, s: usize, n: usize) {
    let mut k = n;
    let words = aligned(d, s);
    while k > 0 && (!words || k & 3 != 0) {
        k -= 1;
        // SAFETY: k < n.
        unsafe { write_volatile((d + k) as *mut u8, read_volatile((s + k) as *const u8)) };
    }
    while k > 0 {
        k -= 4;
        // SAFETY: both aligned, k + 4 <= n.
        unsafe { write_volatile((d + k) as *mut u32, read_volatile((s + k) as *const u32)) };
    }
}

/// Zeroes `n` bytes at `d`: a word at a time while aligned.
///
/// # Safety
/// `d` is valid for writes of `n` bytes.
unsafe fn zero(d: usize, n: usize) {
    let mut k = 0;
    if aligned(d, 0) {
        while k + 4 <= n {
            // SAFETY: aligned, k + 4 <= n.
            unsafe { write_volatile((d + k) as *mut u32, 0) };
            k += 4;
        }
    }
    while k < n {
        // SAFETY: k < n.
        unsafe { write_volatile((d + k) as *mut u8, 0) };
        k += 1;
    }
}

/// `memcpy`, any alignment (ARM run-time ABI).
///
/// # Safety
/// As C's `memcpy`.
#[no_mangle]
pub unsafe extern "C" fn __aeabi_memcpy(dest: *mut u8, src: *const u8, n: usize) {
    // SAFETY: the caller's contract.
    unsafe { forward(dest as usize, src as usize, n) }
}

/// `memcpy` with both pointers word-aligned (ARM run-time ABI).
///
/// # Safety
/// As C's `memcpy`, both pointers aligned to 4.
#[no_mangle]
pub unsafe extern "C" fn __aeabi_memcpy4(dest: *mut u8, src: *const u8, n: usize) {
    // SAFETY: the caller's contract.
    unsafe { forward(dest as usize, src as usize, n) }
}

/// `memmove`, any alignment (ARM run-time ABI).
///
/// # Safety
/// As C's `memmove`.
#[no_mangle]
pub unsafe extern "C" fn __aeabi_memmove(dest: *mut u8, src: *const u8, n: usize) {
    // SAFETY: the caller's contract.
    unsafe { moving(dest as usize, src as usize, n) }
}

/// `memmove` with both pointers word-aligned (ARM run-time ABI).
///
/// # Safety
/// As C's `memmove`, both pointers aligned to 4.
#[no_mangle]
pub unsafe extern "C" fn __aeabi_memmove4(dest: *mut u8, src: *const u8, n: usize) {
    // SAFETY: the caller's contract.
    unsafe { moving(dest as usize, src as usize, n) }
}

/// Copies `n` bytes from `s` to `d`, which may overlap: front to back when `d` is below `s`,
/// back to front otherwise.
///
/// # Safety
/// As C's `memmove`.
unsafe fn moving(d: usize, s: usize, n: usize) {
    // SAFETY: the caller's contract; each direction is right for its side of the overlap.
    unsafe {
        if d <= s {
            forward(d, s, n)
        } else {
            backward(d, s, n)
        }
    }
}

/// Zeroes `n` bytes, any alignment (ARM run-time ABI).
///
/// # Safety
/// `dest` is valid for writes of `n` bytes.
#[no_mangle]
pub unsafe extern "C" fn __aeabi_memclr(dest: *mut u8, n: usize) {
    // SAFETY: the caller's contract.
    unsafe { zero(dest as usize, n) }
}

/// Zeroes `n` bytes at a word-aligned pointer (ARM run-time ABI).
///
/// # Safety
/// `dest` is valid for writes of `n` bytes and aligned to 4.
#[no_mangle]
pub unsafe extern "C" fn __aeabi_memclr4(dest: *mut u8, n: usize) {
    // SAFETY: the caller's contract.
    unsafe { zero(dest as usize, n) }
}
