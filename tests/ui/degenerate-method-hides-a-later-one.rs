#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Battery of `r`, in percent.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    action! {
        /// Charge `r` to full.
        plug(r: Robot)
        eff { battery(r) = 100; }
    }
    task! {
        /// Give `r` charge enough for a round.
        recharge(r: Robot);
    }
    method! {
        /// Charged enough already: the test written the wrong way round.
        m_charged(r: Robot) for recharge(r)
        pre: battery(r) < 40
        { }
        /// Low: charge.
        m_recharge(r: Robot) for recharge(r)
        pre: battery(r) < 40
        { plug(r) }
    }
}

fn main() {}
