//! Serial framing: a message, its CRC-16 (big-endian), COBS-encoded, ended by a `0x00`.
//! The same check guards SLCAN lines ([`crate::wire::slcan`]).
//!
//! [`Accumulator`] is fed the bytes of a stream one at a time and hands back each whole, checked
//! payload; a corrupt, truncated or oversize frame is reported and dropped, and the accumulator
//! resynchronises at the next `0x00`. It undoes COBS and runs the CRC as the bytes arrive, so a
//! frame is never read twice: the CRC of a payload followed by its own CRC is a fixed residue.
//! Nothing here
//! panics on any input.

use crate::wire::codec::Full;
use crate::wire::message::{Message, WireDomain};

/// The frame check: CRC-16/GENIBUS (polynomial 0x1021, initial 0xFFFF, final XOR 0xFFFF, no
/// reflection), one table lookup a byte. The final XOR is what makes a dropped or repeated
/// trailing zero byte visible; a CRC that checks to zero cannot see one. Written here rather
/// than taken from the `crc` crate: the accumulator feeds it one byte at a time, and through the
/// crate's slice API the fetch firmware measured 352 bytes more flash (15,868 against 15,516).
pub(crate) mod check {
    const POLY: u16 = 0x1021;
    const INIT: u16 = 0xFFFF;
    const XOROUT: u16 = 0xFFFF;

    /// The bytes of a check.
    pub const SIZE: usize = core::mem::size_of::<u16>();

    /// The register after `bits` shifts of `c` through the polynomial, one bit at a time.
    const fn shifted(mut c: u16, bits: u32) -> u16 {
        let mut k = 0;
        while k < bits {
            c = if c & 0x8000 != 0 {
                (c << 1) ^ POLY
            } else {
                c << 1
            };
            k += 1;
        }
        c
    }

    /// The register after shifting byte `n` through it, for each `n`.
    #[cfg_attr(all(feature = "small-crc", not(test)), allow(dead_code))]
    const fn table() -> [u16; 256] {
        let mut t = [0u16; 256];
        let mut i = 0;
        while i < 256 {
            t[i] = shifted((i as u16) << 8, 8);
            i += 1;
        }
        t
    }

    /// The check of every byte value, a lookup per byte (512 bytes of flash).
    #[cfg(not(feature = "small-crc"))]
    static TABLE: [u16; 256] = table();

    /// The check of every nibble, two lookups per byte (32 bytes of flash), with the feature
    /// `small-crc`: the same check, for chips whose flash is tighter than their time.
    #[cfg(feature = "small-crc")]
    static NIBBLES: [u16; 16] = nibbles();

    /// The register after shifting nibble `n` through it, for each `n`.
    #[cfg_attr(not(any(test, feature = "small-crc")), allow(dead_code))]
    const fn nibbles() -> [u16; 16] {
        let mut t = [0u16; 16];
        let mut i = 0;
        while i < 16 {
            t[i] = shifted((i as u16) << 12, 4);
            i += 1;
        }
        t
    }

    /// The register after one more byte, by the byte table.
    #[cfg_attr(any(feature = "small-crc", not(test)), allow(dead_code))]
    #[inline(always)]
    fn by_byte(c: u16, byte: u8, table: &[u16; 256]) -> u16 {
        (c << 8) ^ table[((c >> 8) as u8 ^ byte) as usize]
    }

    /// The register after one more byte, by the nibble table: the high nibble, then the low.
    #[cfg_attr(not(any(test, feature = "small-crc")), allow(dead_code))]
    #[inline(always)]
    fn by_nibble(c: u16, byte: u8, nibbles: &[u16; 16]) -> u16 {
        let c = c ^ (u16::from(byte) << 8);
        let c = (c << 4) ^ nibbles[usize::from(c >> 12)];
        (c << 4) ^ nibbles[usize::from(c >> 12)]
    }

    /// A check being computed: the register, before the final XOR.
    #[derive(Clone, Copy)]
    pub struct Running(u16);

    impl Running {
        /// Before any byte.
        pub const fn new() -> Self {
            Running(INIT)
        }

        /// After one more byte.
        #[inline(always)]
        pub fn update(&mut self, byte: u8) {
            #[cfg(not(feature = "small-crc"))]
            {
                self.0 = by_byte(self.0, byte, &TABLE);
            }
            #[cfg(feature = "small-crc")]
            {
                self.0 = by_nibble(self.0, byte, &NIBBLES);
            }
        }

        /// The check, final XOR applied.
        pub fn finish(self) -> u16 {
            self.0 ^ XOROUT
        }
    }

    /// What the check of a payload followed by its own check (big-endian) finishes to: the
    /// register after the bytes of `XOROUT` from zero (CRCs are linear), final XOR applied.
    pub const GOOD: u16 = {
        let (mut c, mut k) = (0u16, 0);
        while k < 16 {
            c = if (c ^ (XOROUT << k)) & 0x8000 != 0 {
                (c << 1) ^ POLY
            } else {
                c << 1
            };
            k += 1;
        }
        c ^ XOROUT
    };

    /// What the check of a payload followed by its own check XORed with `key` finishes to:
    /// [`GOOD`] XORed with the register after the bits of `key` from zero (CRCs are linear).
    /// A frame bound to a session ([`super::encode_bound`]) checks to this, not to [`GOOD`],
    /// so a frame bound to another key fails the check: the key costs no byte on the wire.
    pub const fn residue(key: u16) -> u16 {
        let (mut c, mut k) = (0u16, 0);
        while k < 16 {
            c = if (c ^ (key << k)) & 0x8000 != 0 {
                (c << 1) ^ POLY
            } else {
                c << 1
            };
            k += 1;
        }
        GOOD ^ c
    }

    /// The check of `bytes`.
    pub fn checksum(bytes: &[u8]) -> u16 {
        let mut c = Running::new();
        for b in bytes {
            c.update(*b);
        }
        c.finish()
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        /// Every key has its own residue (exhaustively): a frame bound to one key never checks
        /// under another, whatever the payload.
        #[test]
        fn every_key_checks_to_its_own_residue() {
            let mut seen = std::vec![false; 1 << 16];
            for key in 0..=u16::MAX {
                let r = residue(key) as usize;
                assert!(!seen[r], "key {key:#x} shares its residue");
                seen[r] = true;
            }
            assert_eq!(residue(0), GOOD);
        }

        /// The nibble table (feature `small-crc`) computes the byte table's check: every byte
        /// from a spread of registers.
        #[test]
        fn nibbles_and_bytes_give_the_same_check() {
            let (bytes, nibs) = (table(), nibbles());
            let mut c: u16 = INIT;
            for round in 0..64u16 {
                for b in 0..=255u8 {
                    assert_eq!(
                        by_byte(c, b, &bytes),
                        by_nibble(c, b, &nibs),
                        "{c:#x} {b:#x}"
                    );
                }
                c = c.wrapping_mul(40503).wrapping_add(round);
            }
        }
    }
}

/// The bytes of the frame check.
pub const CHECK_SIZE: usize = check::SIZE;

/// The bytes of the delimiter that ends a frame.
pub const DELIMITER_SIZE: usize = 1;

/// The most bytes a frame of `payload` bytes takes on the wire, delimiter included.
pub const fn frame_size(payload: usize) -> usize {
    cobs::max_encoding_length(payload + CHECK_SIZE) + DELIMITER_SIZE
}

/// The longest payload whose frame fits `frame` bytes.
pub const fn payload_room(frame: usize) -> usize {
    let mut p = frame;
    while p > 0 && frame_size(p) > frame {
        p -= 1;
    }
    p
}

/// The most bytes a frame of a message of domain `D` takes.
pub const fn max_frame<D: WireDomain>() -> usize {
    frame_size(Message::<D>::MAX_SIZE)
}

/// Encodes `payload` (an encoded message) as a frame into `out`; returns the frame's length.
///
/// The COBS encoding is written here, byte for byte the `cobs` crate's (a block of 254 bytes
/// that ends the frame has no empty block after it): its encoder, with its states and its
/// deferred skip, took 140 bytes more of the micro:bit's flash (door 15,136 B against 14,996).
pub fn encode(payload: &[u8], out: &mut [u8]) -> Result<usize, Full> {
    encode_with(payload, 0, out)
}

fn encode_with(payload: &[u8], key: u16, out: &mut [u8]) -> Result<usize, Full> {
    let crc = (check::checksum(payload) ^ key).to_be_bytes();
    // The current block's code byte goes at `code_at`, once the block ends; `n` is where the
    // next byte goes; `code` is one more than the block's bytes so far.
    let (mut code_at, mut n, mut code) = (0, 1, 1u8);
    // Whether the last block ended full (254 bytes), with no byte after it yet.
    let mut full = false;
    for &b in payload.iter().chain(&crc) {
        full = false;
        if b != 0 {
            *out.get_mut(n).ok_or(Full)? = b;
            n += 1;
            code += 1;
            if code != 0xFF {
                continue;
            }
            full = true;
        }
        *out.get_mut(code_at).ok_or(Full)? = code;
        code_at = n;
        n += 1;
        code = 1;
    }
    // A full last block needs no code byte after it: its place takes the delimiter.
    let len = if full {
        code_at
    } else {
        *out.get_mut(code_at).ok_or(Full)? = code;
        n
    };
    *out.get_mut(len).ok_or(Full)? = 0;
    Ok(len + DELIMITER_SIZE)
}

/// [`encode`], the frame bound to the session key `key`: its check XORed with the key, so only
/// a receiver bound to the same key ([`Accumulator::bind`]) takes it as bound. Key 0 is no
/// binding.
pub fn encode_bound(payload: &[u8], key: u16, out: &mut [u8]) -> Result<usize, Full> {
    encode_with(payload, key, out)
}

/// Why a frame was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// More bytes than the accumulator holds before a delimiter.
    Oversize,
    /// Not valid COBS.
    Cobs,
    /// Too short to hold a CRC.
    Truncated,
    /// The CRC did not match.
    Crc,
}

/// What one fed byte completed.
#[derive(Debug, PartialEq, Eq)]
pub enum Feed<'a> {
    /// The byte was stored, or was a delimiter of an empty frame.
    Consumed,
    /// A whole frame, checked: its payload.
    Frame(&'a [u8]),
    /// A frame was dropped.
    Dropped(FrameError),
}

/// Collects a byte stream into frames, `N` payload bytes at most per frame.
pub struct Accumulator<const N: usize> {
    buf: [u8; N],
    /// Bytes stored; `N + 1` while a frame too long for `buf` is being skipped.
    len: usize,
    /// Where the current COBS block ends: the byte that comes when `len` is there is a code
    /// byte. One comparison with `len` tells a data byte, with nothing to count down.
    end: usize,
    /// Whether the current block, if another follows it, ends with a zero (its code byte was
    /// not `0xFF`); `false` before the first block.
    zero: bool,
    /// Check of the bytes stored so far.
    crc: check::Running,
    /// What a frame bound to this end's session key checks to ([`check::residue`]).
    bound: u16,
    /// Whether the last frame checked under the session key (and not only unbound).
    last_bound: bool,
}

impl<const N: usize> Default for Accumulator<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Accumulator<N> {
    /// An empty accumulator.
    pub const fn new() -> Self {
        Accumulator {
            buf: [0; N],
            len: 0,
            end: 0,
            zero: false,
            crc: check::Running::new(),
            bound: check::GOOD,
            last_bound: true,
        }
    }

    /// Checks frames against the session key `key` too (0: none): a frame then checks as
    /// unbound (a hello, a heartbeat) or bound to this key ([`Accumulator::bound`]); a frame
    /// bound to another key fails the check.
    pub fn bind(&mut self, key: u16) {
        self.bound = check::residue(key);
    }

    /// Whether the last frame handed back was bound to the session key (with no key, every
    /// frame is).
    pub fn bound(&self) -> bool {
        self.last_bound
    }

    /// Feeds one byte of the stream.
    #[inline]
    pub fn feed(&mut self, byte: u8) -> Feed<'_> {
        if byte == 0 {
            return self.delimiter();
        }
        let len = self.len;
        let value = if len < self.end {
            // The common case: a data byte inside a block.
            byte
        } else {
            // A code byte: the block before it ended with a zero unless it was a full block.
            let zero = core::mem::replace(&mut self.zero, byte != 0xFF);
            self.end = len + usize::from(zero) + usize::from(byte - 1);
            if !zero {
                return Feed::Consumed;
            }
            0
        };
        // One test covers both a full buffer and the index.
        let Some(slot) = self.buf.get_mut(len) else {
            // Past the buffer: the frame is skipped up to its delimiter, and said once.
            self.len = N + 1;
            return if len == N {
                Feed::Dropped(FrameError::Oversize)
            } else {
                Feed::Consumed
            };
        };
        *slot = value;
        self.len = len + 1;
        self.crc.update(value);
        Feed::Consumed
    }

    /// The delimiter: the frame so far, checked, and the accumulator emptied for the next.
    #[inline]
    fn delimiter(&mut self) -> Feed<'_> {
        let crc = core::mem::replace(&mut self.crc, check::Running::new()).finish();
        let (n, end) = (
            core::mem::take(&mut self.len),
            core::mem::take(&mut self.end),
        );
        self.zero = false;
        if n > N || (n == 0 && end == 0) {
            Feed::Consumed
        } else if n < end {
            Feed::Dropped(FrameError::Cobs)
        } else if n <= CHECK_SIZE {
            Feed::Dropped(FrameError::Truncated)
        } else if crc != check::GOOD && crc != self.bound {
            Feed::Dropped(FrameError::Crc)
        } else {
            self.last_bound = crc == self.bound;
            // `n` is at most `N` (a longer frame is skipped): the minimum only tells the
            // compiler so, which keeps a panic path out of the firmware.
            let (payload, _) = self.buf.split_at(n.min(N) - CHECK_SIZE);
            Feed::Frame(payload)
        }
    }

    /// The first `len` bytes of the last frame, for a caller that kept only its length.
    pub fn payload(&self, len: usize) -> &[u8] {
        self.buf.get(..len).unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    /// The frame's COBS is the `cobs` crate's, byte for byte: payloads of every length up to
    /// 600 bytes, dense (no zero, so blocks of 254 end inside and at the end of the frame),
    /// sparse and all zeros, into buffers just large enough and one byte short.
    #[test]
    fn a_bound_frame_checks_only_under_its_key() {
        let payload = [5u8, 0xA1, 3, 0, 9];
        for (sent, bound) in [(0u16, 0u16), (0x1234, 0x1234), (0x1234, 0x1235), (7, 0)] {
            let mut out = [0u8; 16];
            let n = super::encode_bound(&payload, sent, &mut out).unwrap();
            let mut acc: super::Accumulator<16> = super::Accumulator::new();
            acc.bind(bound);
            let mut got = None;
            for &b in &out[..n] {
                if let super::Feed::Frame(p) = acc.feed(b) {
                    got = Some(p.to_vec());
                }
            }
            match (sent, bound) {
                // Unbound frames check under any key, as unbound.
                (0, _) => {
                    assert_eq!(got.as_deref(), Some(&payload[..]));
                    assert_eq!(acc.bound(), bound == 0);
                }
                (s, b) if s == b => {
                    assert_eq!(got.as_deref(), Some(&payload[..]));
                    assert!(acc.bound());
                }
                _ => assert_eq!(got, None, "a frame bound to {sent:#x} under {bound:#x}"),
            }
        }
    }

    #[test]
    fn frames_are_the_cobs_crates_encoding() {
        let mut seed: u32 = 0x9E37_79B9;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed
        };
        for len in 0..600usize {
            for kind in 0..3 {
                let payload: std::vec::Vec<u8> = (0..len)
                    .map(|_| match kind {
                        0 => next() as u8 | 1,
                        1 if next() % 3 == 0 => 0,
                        1 => next() as u8,
                        _ => 0,
                    })
                    .collect();
                let mut with_crc = payload.clone();
                with_crc.extend_from_slice(&super::check::checksum(&payload).to_be_bytes());
                let mut expected = std::vec![0u8; cobs::max_encoding_length(with_crc.len())];
                let n = cobs::encode(&with_crc, &mut expected);
                expected.truncate(n);
                expected.push(0);
                let mut out = std::vec![0xAAu8; expected.len()];
                assert_eq!(super::encode(&payload, &mut out), Ok(expected.len()));
                assert_eq!(out, expected, "{len} bytes, kind {kind}");
                let mut short = std::vec![0u8; expected.len() - 1];
                assert!(super::encode(&payload, &mut short).is_err());
            }
        }
    }

    #[test]
    fn crc_matches_the_catalogue_check_value() {
        assert_eq!(super::check::checksum(b"123456789"), 0xD64E);
    }

    #[test]
    fn a_payload_and_its_check_finish_to_the_catalogue_residue() {
        // CRC-16/GENIBUS's residue is 0x1D0F, before the final XOR.
        assert_eq!(super::check::GOOD, 0x1D0F ^ 0xFFFF);
        let mut c = super::check::Running::new();
        for b in b"123456789".iter().chain(&0xD64Eu16.to_be_bytes()) {
            c.update(*b);
        }
        assert_eq!(c.finish(), super::check::GOOD);
    }

    /// The accumulator as it was before it compared its length with the block's end (a
    /// countdown of the block's bytes, stored at each one): the model the test below holds the
    /// accumulator to.
    struct Reference<const N: usize> {
        buf: [u8; N],
        /// Bytes stored; [`OVERFULL`] while a frame too long for `buf` is being skipped.
        len: usize,
        /// Bytes left in the current COBS block; 0 means the next byte is a code byte.
        left: u8,
        /// The current block's code byte (0 before the first).
        code: u8,
        /// Check of the bytes stored so far.
        crc: super::check::Running,
    }

    /// `len` of an accumulator skipping an oversize frame up to its delimiter.
    const OVERFULL: usize = usize::MAX;

    impl<const N: usize> Reference<N> {
        /// An empty accumulator.
        const fn new() -> Self {
            Reference {
                buf: [0; N],
                len: 0,
                left: 0,
                code: 0,
                crc: super::check::Running::new(),
            }
        }

        /// Feeds one byte of the stream.
        #[inline]
        fn feed(&mut self, byte: u8) -> super::Feed<'_> {
            if byte != 0 {
                let value = if self.left != 0 {
                    // The common case: a data byte inside a block.
                    self.left -= 1;
                    byte
                } else {
                    // A code byte: the block before it ended with a zero unless it was a full block.
                    let zero = self.code != 0 && self.code != 0xFF;
                    self.code = byte;
                    self.left = byte - 1;
                    if !zero {
                        return super::Feed::Consumed;
                    }
                    0
                };
                // One test covers both a full buffer and a frame already being skipped.
                if self.len >= N {
                    let first = self.len != OVERFULL;
                    self.len = OVERFULL;
                    return if first {
                        super::Feed::Dropped(super::FrameError::Oversize)
                    } else {
                        super::Feed::Consumed
                    };
                }
                if let Some(slot) = self.buf.get_mut(self.len) {
                    *slot = value;
                }
                self.len += 1;
                self.crc.update(value);
                return super::Feed::Consumed;
            }
            let crc = core::mem::replace(&mut self.crc, super::check::Running::new()).finish();
            let (n, left) = (core::mem::take(&mut self.len), self.left);
            self.left = 0;
            self.code = 0;
            if n == OVERFULL || (n == 0 && left == 0) {
                super::Feed::Consumed
            } else if left != 0 {
                super::Feed::Dropped(super::FrameError::Cobs)
            } else if n <= super::CHECK_SIZE {
                super::Feed::Dropped(super::FrameError::Truncated)
            } else if crc != super::check::GOOD {
                super::Feed::Dropped(super::FrameError::Crc)
            } else {
                // `n` is at most `N` (a longer frame is `OVERFULL`): the minimum only tells the
                // compiler so, which keeps a panic path out of the firmware.
                let (payload, _) = self.buf.split_at(n.min(N) - super::CHECK_SIZE);
                super::Feed::Frame(payload)
            }
        }
    }

    /// The accumulator reports what the countdown model reports, byte for byte, on streams of
    /// valid frames edited at random (bytes dropped, flipped, zeroed, repeated, runs of full
    /// blocks, frames longer than the buffer).
    #[test]
    fn the_accumulator_reports_what_the_countdown_model_does() {
        let mut seed: u32 = 0x2545_F491;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed
        };
        let (mut acc, mut model) = (super::Accumulator::<16>::new(), Reference::<16>::new());
        let mut out = [0u8; 600];
        let mut frames = 0;
        for _ in 0..20_000 {
            // A payload of 0 to 300 bytes, most within the buffer, often zeros, often long runs
            // without one.
            let len = if next() % 4 == 0 {
                next() % 301
            } else {
                next() % 16
            } as usize;
            let mut payload = [0u8; 300];
            let dense = next() % 2 == 0;
            for b in payload.iter_mut().take(len) {
                let r = next();
                *b = if dense {
                    r as u8 | 1
                } else if r % 4 == 0 {
                    0
                } else {
                    r as u8
                };
            }
            let Ok(n) = super::encode(&payload[..len], &mut out) else {
                continue;
            };
            let mut stream = out[..n].to_vec();
            match next() % 6 {
                0 => {
                    let i = next() as usize % n;
                    stream.remove(i);
                }
                1 => {
                    let i = next() as usize % n;
                    stream[i] ^= 1 << (next() % 8);
                }
                2 => {
                    let i = next() as usize % n;
                    stream[i] = 0;
                }
                3 => {
                    let i = next() as usize % n;
                    let b = stream[i];
                    stream.insert(i, b);
                }
                _ => {}
            }
            for b in stream {
                let (a, m) = (acc.feed(b), model.feed(b));
                assert_eq!(a, m, "byte {b:#x}");
                frames += usize::from(matches!(a, super::Feed::Frame(_)));
            }
        }
        assert!(frames > 1_000, "{frames} frames");
    }
}
