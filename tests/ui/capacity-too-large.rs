#[rae_macros::domain]
mod d {
    state! {
        /// Containers: past the limit of a type.
        type Container = ..=5000;
    }
}

fn main() {}
