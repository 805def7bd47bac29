#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Up to 2,048 places a problem has.
        type Place = ..=2048;
        /// Whether a road links `a` to `b`: 2,048 × 2,048 bits, 512 KiB.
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
