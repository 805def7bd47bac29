//! A domain crate that denies missing docs: the author's doc comments become the generated
//! items' docs, so an undocumented declaration is reported at its own name.
#![deny(missing_docs)]

/// The domain.
#[rae_macros::domain]
pub mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
}

fn main() {}
