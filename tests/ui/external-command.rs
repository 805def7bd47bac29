#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
    }
    action! {
        /// Wait.
        #[external]
        wait(r: Robot);
    }
    task! {
        /// Wait once.
        idle(r: Robot);
    }
    method! {
        /// Wait.
        m_idle(r: Robot) for idle(r) {
            wait(r);
        }
    }
}

fn main() {}
