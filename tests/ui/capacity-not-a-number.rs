#[rae_macros::domain]
mod d {
    state! {
        /// Containers, with a name where the capacity goes.
        type Container = ..=many;
    }
}

fn main() {}
