//! A state just below the size that is noted (256 KiB) compiles without a word: a relation of
//! 1,448 × 1,448 cells, stored as bits.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Up to 1,448 places a problem has.
        type Place = ..=1448;
        /// Whether a road links `a` to `b`: 1,448 × 1,448 bits, 262,088 bytes: below the note.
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

fn main() {
    assert_eq!(std::mem::size_of::<d::State>(), 1448 * 1448 / 8 + 2);
}
