//! A `concurrent!` of four branches needs five stacks; the engine has four. The error is at the
//! `concurrent!`'s last branch, where the domain's check of an engine's stacks is written.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Whether robot `r` is home.
        home(r: Robot) -> bool = false;
    }
    action! {
        /// `r` goes home.
        go_home(r: Robot);
    }
    task! {
        /// Everyone home.
        all_home();
        /// `r` home.
        send(r: Robot);
    }
    method! {
        /// Four at once.
        m_all() for all_home() {
            concurrent! {
                { send(r1) }
                { send(r2) }
                { go_home(r1) }
                { go_home(r2) }
            }
        }
        /// Send it.
        m_send(r: Robot) for send(r) { go_home(r) }
    }
}

fn main() {
    let _ = rae_core::Rae::<d::Domain, 4, 8>::new(d::State::default());
}
