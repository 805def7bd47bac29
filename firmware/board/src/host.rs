//! Talking to the host over semihosting, as QEMU offers it: lines on its standard output and the
//! exit status. Only for images run under an emulator or a debugger: on a board without one
//! attached, a semihosting call stops the core.

use cortex_m_semihosting::hio;

/// Writes `parts` to the host's standard output, if there is one.
pub fn say(parts: &[&[u8]]) {
    if let Ok(mut out) = hio::hstdout() {
        for p in parts {
            let _ = out.write_all(p);
        }
    }
}

/// `n` in decimal, in `buf`, by subtracting powers of ten: `core::fmt` would cost more flash
/// than the engine's Progress, and a division is a library call on a Cortex-M0 (no divide
/// instruction), 400 bytes of it.
pub fn decimal(mut n: u32, buf: &mut [u8; 10]) -> &[u8] {
    const POWERS: [u32; 10] = [
        1_000_000_000,
        100_000_000,
        10_000_000,
        1_000_000,
        100_000,
        10_000,
        1_000,
        100,
        10,
        1,
    ];
    let mut len = 0;
    for (k, &p) in POWERS.iter().enumerate() {
        let mut digit = b'0';
        while n >= p {
            n -= p;
            digit += 1;
        }
        // Leading zeros are skipped, but not the last digit.
        if len > 0 || digit != b'0' || k == POWERS.len() - 1 {
            if let Some(slot) = buf.get_mut(len) {
                *slot = digit;
            }
            len += 1;
        }
    }
    buf.get(..len).unwrap_or(&[])
}

/// Exits QEMU with status `code` (semihosting's SYS_EXIT_EXTENDED, an application exit).
pub fn exit(code: u32) -> ! {
    const SYS_EXIT_EXTENDED: usize = 0x20;
    const APPLICATION_EXIT: usize = 0x2_0026;
    // A semihosting call with a parameter block of two words; QEMU ends here.
    #[allow(unsafe_code)]
    // SAFETY: the parameter block lives across the call, which does not return under QEMU.
    unsafe {
        cortex_m_semihosting::syscall(SYS_EXIT_EXTENDED, &[APPLICATION_EXIT, code as usize])
    };
    #[allow(clippy::empty_loop)]
    loop {}
}
