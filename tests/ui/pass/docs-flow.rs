//! Every declaration documented: the generated items carry those docs, so this passes
//! `deny(missing_docs)`.
#![deny(missing_docs)]

/// The domain.
#[rae_macros::domain]
pub mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
        /// Pairs of robots that can swap batteries.
        rigid partners(a: Robot, b: Robot) = { (r1, r1) };
    }
    action! {
        /// Charge `r`.
        charge(r: Robot);
    }
    task! {
        /// Keep `r` charged.
        keep_charged(r: Robot);
    }
    event! {
        /// `r` is low.
        low(r: Robot);
    }
    method! {
        /// Charge when below 20.
        m_keep(r: Robot) for keep_charged(r) pre: battery(r) < 20 { charge(r) }
        /// React to a low battery.
        m_low(r: Robot) for low(r) { keep_charged(r) }
    }
}

fn main() {
    assert!(d::partners(d::R1, d::R1));
}
