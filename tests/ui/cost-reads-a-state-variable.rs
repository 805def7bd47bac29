#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Charge left.
        battery(r: Robot) -> u8 in 0..=4 = 4;
    }
    action! {
        /// Charge `r`: dearer the emptier it is.
        charge(r: Robot) cost 5 - battery(r);
    }
    task! {
        /// Charge.
        recharge(r: Robot);
    }
    method! {
        /// Charge.
        m(r: Robot) for recharge(r) { charge(r) }
    }
}

fn main() {}
