#[rae_macros::domain]
mod d {
    state! {
        /// Containers: up to none.
        type Container = ..=0;
    }
}

fn main() {}
