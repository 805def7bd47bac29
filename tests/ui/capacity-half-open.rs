#[rae_macros::domain]
mod d {
    state! {
        /// Containers, written as a half-open range.
        type Container = ..64;
    }
}

fn main() {}
