//! A faulty byte stream between `rae-host` and a real engine (the firmware under QEMU, a
//! board): each byte either way is dropped with probability `p` and, if kept, has one bit
//! flipped with probability `p`, seeded, with [`Rng`] as the in-process channel uses it.

use super::channel::Rng;
use std::io::{self, Read, Write};

/// `stream` with bytes dropped and flipped both ways.
pub struct FaultyStream<S> {
    stream: S,
    p: f64,
    rng: Rng,
    /// Bytes dropped and bytes flipped so far.
    pub injected: (u64, u64),
}

impl<S> FaultyStream<S> {
    /// Wraps `stream`: each byte dropped with probability `p`, else flipped with `p`.
    pub fn new(stream: S, p: f64, seed: u64) -> Self {
        FaultyStream {
            stream,
            p,
            rng: Rng::new(seed),
            injected: (0, 0),
        }
    }

    /// The bytes of `buf` that survive, damaged as they come.
    fn damage(&mut self, buf: &[u8]) -> Vec<u8> {
        let mut out = Vec::with_capacity(buf.len());
        for &b in buf {
            if self.rng.chance(self.p) {
                self.injected.0 += 1;
            } else if self.rng.chance(self.p) {
                self.injected.1 += 1;
                out.push(b ^ (1 << self.rng.below(8)));
            } else {
                out.push(b);
            }
        }
        out
    }
}

impl<S: Read> Read for FaultyStream<S> {
    /// Reads until a byte survives; a read whose bytes were all dropped is not taken as the
    /// end of the stream.
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        loop {
            let n = self.stream.read(buf)?;
            if n == 0 {
                return Ok(0);
            }
            let kept = self.damage(&buf[..n]);
            if !kept.is_empty() {
                buf[..kept.len()].copy_from_slice(&kept);
                return Ok(kept.len());
            }
        }
    }
}

impl<S: Write> Write for FaultyStream<S> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let kept = self.damage(buf);
        self.stream.write_all(&kept)?;
        Ok(buf.len())
    }

    fn flush(&mut self) -> io::Result<()> {
        self.stream.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn about_p_of_the_bytes_are_dropped_and_p_flipped_and_none_at_zero() {
        let data = vec![0x55u8; 100_000];
        let mut clean = FaultyStream::new(&data[..], 0.0, 1);
        let mut got = Vec::new();
        clean.read_to_end(&mut got).unwrap();
        assert_eq!(got, data);
        let mut faulty = FaultyStream::new(&data[..], 0.01, 1);
        let mut got = Vec::new();
        faulty.read_to_end(&mut got).unwrap();
        let (dropped, flipped) = faulty.injected;
        assert!((800..1200).contains(&dropped), "{dropped}");
        assert!((800..1200).contains(&flipped), "{flipped}");
        assert_eq!(got.len() as u64, 100_000 - dropped);
        assert_eq!(got.iter().filter(|b| **b != 0x55).count() as u64, flipped);
    }
}
