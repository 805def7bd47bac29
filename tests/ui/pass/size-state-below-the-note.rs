//! A state of 64 KiB, a quarter of the size that is noted, compiles without a word.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Up to 256 places a problem has.
        type Place = ..=256;
        /// Whether a road links `a` to `b`: 256 × 256 bytes, 64 KiB: below the note.
        link(a: Place, b: Place) -> bool = false;
    }
    action! {
        /// Open a road.
        open(a: Place, b: Place);
    }
    task! {
        /// Link `a` and `b`.
        join(a: Place, b: Place);
    }
    method! {
        /// Open it unless it is open.
        m_join(a: Place, b: Place) for join(a, b) {
            if !link(a, b) { open(a, b) }
        }
    }
}

fn main() {}
