#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Places.
        type Place = { dock, yard };
        /// Where robot `r` is.
        loc(r: Robot) -> Place | unknown = unknown;
    }
    action! {
        /// `r` goes to `l`.
        go(r: Robot, l: Place);
    }
    task! {
        /// Get some robot to `l`.
        send(l: Place);
        /// Count to `n`.
        count(n: u8 in 0..=3);
    }
    method! {
        /// Everything at once.
        m_send(r: Robot, l: Place) for send(l) reserves: r, l, r1, r2, dock {
            go(r, l)
        }
    }
}

fn main() {}
