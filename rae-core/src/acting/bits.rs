//! [`Bits`]: a `bool` array stored a bit per value, for the generated state's large relations.
//!
//! The macros store a `bool` state variable of many cells (see the DSL reference) in one of
//! these rather than in `[bool; N]`: a 2,048 × 2,048 relation takes 512 KiB instead of 4 MiB.
//! Reads and writes go through the state's getters and facts as before; a value is found by its
//! cell's index, the bits of one byte lowest first.

/// `BYTES * 8` values of `bool`, each a bit. A cell past the array is no cell: [`Bits::get`]
/// and [`Bits::replace`] answer `None`, never panic.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Bits<const BYTES: usize>([u8; BYTES]);

impl<const BYTES: usize> Bits<BYTES> {
    /// Every cell `value`: a state's default, in a const context.
    pub const fn filled(value: bool) -> Self {
        Bits([if value { u8::MAX } else { 0 }; BYTES])
    }

    /// Cell `i`'s value.
    #[inline]
    pub fn get(&self, i: usize) -> Option<bool> {
        self.0.get(i / 8).map(|b| b >> (i % 8) & 1 == 1)
    }

    /// Sets cell `i` to `value` and returns its old value (the planners' undo trail keeps it).
    #[inline]
    pub fn replace(&mut self, i: usize, value: bool) -> Option<bool> {
        let b = self.0.get_mut(i / 8)?;
        let mask = 1 << (i % 8);
        let old = *b & mask != 0;
        if value {
            *b |= mask;
        } else {
            *b &= !mask;
        }
        Some(old)
    }

    /// Copies cells `at..at + len` from `source` (whole bytes at once where they are aligned):
    /// a state's `clone_from` copies only the active objects' cells.
    pub fn copy_range(&mut self, source: &Self, at: usize, len: usize) {
        let end = at.saturating_add(len).min(BYTES * 8);
        let mut i = at;
        while i < end {
            if i.is_multiple_of(8) && end - i >= 8 {
                let (from, to) = (i / 8, end / 8);
                if let (Some(d), Some(s)) = (self.0.get_mut(from..to), source.0.get(from..to)) {
                    d.copy_from_slice(s);
                }
                i = to * 8;
            } else {
                if let Some(v) = source.get(i) {
                    self.replace(i, v);
                }
                i += 1;
            }
        }
    }
}

impl<const BYTES: usize> core::fmt::Debug for Bits<BYTES> {
    /// The set cells' indices: `{3, 17}`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_set()
            .entries((0..BYTES * 8).filter(|&i| self.get(i) == Some(true)))
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::Bits;

    #[test]
    fn a_cell_reads_what_was_written_and_replace_returns_the_old_value() {
        let mut b = Bits::<3>::filled(false);
        assert_eq!(b.replace(9, true), Some(false));
        assert_eq!(b.replace(9, true), Some(true));
        assert_eq!(b.get(9), Some(true));
        assert_eq!(b.get(8), Some(false));
        assert_eq!(b.get(10), Some(false));
        assert_eq!(b.replace(9, false), Some(true));
        assert_eq!(b, Bits::filled(false));
        assert_eq!(Bits::<3>::filled(true).get(23), Some(true));
        // Past the array: no cell, no panic.
        assert_eq!(b.get(24), None);
        assert_eq!(b.replace(24, true), None);
    }

    #[test]
    fn copy_range_copies_those_cells_and_no_other() {
        let source = Bits::<4>::filled(true);
        for (at, len) in [(0, 32), (3, 2), (5, 19), (8, 8), (30, 9)] {
            let mut d = Bits::<4>::filled(false);
            d.copy_range(&source, at, len);
            for i in 0..32 {
                assert_eq!(d.get(i), Some(i >= at && i < at + len), "{at} {len} {i}");
            }
        }
    }
}
