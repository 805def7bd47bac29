//! A relation read as a lookup (the charger of each robot) that gives `r2` two chargers and
//! `r3` none: `r2` was written in the tuple meant for `r3`.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2, r3 };
        /// Chargers.
        type Charger = { c1, c2, c3 };
        /// Whether robot `r` is charged.
        charged(r: Robot) -> bool = false;
        /// The charger of each robot.
        rigid charger_of(r: Robot, c: Charger) = { (r1, c1), (r2, c2), (r2, c3) };
    }
    action! {
        /// Plug `r` into `c`.
        plug(r: Robot, c: Charger);
    }
    task! {
        /// Charge `r`.
        charge(r: Robot);
    }
    method! {
        /// At its own charger.
        m_charge(r: Robot) for charge(r) {
            if exists(|c: Charger| charger_of(r, c)) {
                plug(r, c)
            }
        }
    }
}

fn main() {}
