#[rae_macros::domain]
mod d {
    state! {
        /// Places.
        type Place = { p1, p2 };
        /// Roads, with the tuples but no `=`.
        rigid road(a: Place, b: Place) { (p1, p2) };
    }
}

fn main() {}
