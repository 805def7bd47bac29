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

/// `n` in decimal, in `buf`: `core::fmt` would cost more flash than the engine's Progress.
pub fn decimal(mut n: u32, buf: &mut [u8; 10]) -> &[u8] {
    let mut k = buf.len();
    for slot in buf.iter_mut().rev() {
        *slot = b'0' + (n % 10) as u8;
        n /= 10;
        k -= 1;
        if n == 0 {
            break;
        }
    }
    buf.get(k..).unwrap_or(&[])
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
