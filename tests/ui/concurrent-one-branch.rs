#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { left, right };
    }
    action! {
        /// Wave `a`.
        wave(a: Arm);
    }
    task! {
        /// Wave both, twice over.
        greet();
    }
    method! {
        /// One branch is no concurrency.
        m_greet() for greet() {
            concurrent! {
                { wave(left) }
            }
        }
    }
}

fn main() {}
