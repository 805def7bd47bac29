#[rae_macros::domain]
mod d {
    state! {
        /// A type named like the generated struct of active counts.
        type Counts = ..=8;
    }
}

fn main() {}
