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
        /// Branches inside a branch are refused.
        m_greet() for greet() {
            concurrent! {
                { concurrent! { { wave(left) } { wave(right) } } }
                { wave(right) }
            }
        }
    }
}

fn main() {}
