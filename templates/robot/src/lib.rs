//! A garden-watering robot: the domain (what the robot knows and can do, and how it waters a
//! bed), its simulated world (taps that may jam), and a scenario. `#![no_std]`: the same code
//! builds for a microcontroller (`cargo build --lib --target thumbv6m-none-eabi`).
#![no_std]

pub mod world;

pub use garden::*;

/// The garden, compiled by `#[rae::domain]`.
#[rae::domain]
pub mod garden {
    state! {
        /// The robots.
        type Robot = { rover };
        /// Where a robot can stand: its shed, two taps and three beds.
        type Place = { shed, north_tap, south_tap, roses, herbs, beans };

        /// Where robot `r` is.
        at(r: Robot) -> Place = shed;
        /// Litres of water in `r`'s can.
        can(r: Robot) -> u8 in 0..=10 = 0;
        /// Whether bed `b` has been watered.
        watered(b: Place) -> bool = false;

        /// `p` is a tap.
        rigid tap(p: Place) = { north_tap, south_tap };
        /// `p` is a bed.
        rigid bed(p: Place) = { roses, herbs, beans };
    }

    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` fills its can at tap `t`.
        fill(r: Robot, t: Place)
        pre: at(r) == t && tap(t)
        eff { can(r) = 10; }
        /// `r` pours 5 litres on bed `b`.
        pour(r: Robot, b: Place)
        pre: at(r) == b && bed(b) && can(r) >= 5
        eff { can(r) = can(r) - 5; watered(b) = true; }
    }

    task! {
        /// Water bed `b`.
        water(r: Robot, b: Place);
        /// Fill `r`'s can at some tap.
        refill(r: Robot);
    }

    method! {
        /// The bed is watered already: nothing to do.
        m_watered(r: Robot, b: Place) for water(r, b)
        pre: watered(b)
        { }

        /// Fill the can if it holds too little, drive to the bed, pour.
        m_water(r: Robot, b: Place) for water(r, b)
        pre: bed(b) && !watered(b)
        {
            if can(r) < 5 {
                refill(r)
            }
            if at(r) != b {
                drive(r, b)
            }
            pour(r, b)
        }

        /// Drive to tap `t` and fill there; another tap is tried if this one fails. A tap
        /// fills one can at a time: reserved, it is not chosen by another robot meanwhile.
        m_refill(r: Robot, t: Place) for refill(r)
        reserves: t
        pre: tap(t)
        {
            if at(r) != t {
                drive(r, t)
            }
            fill(r, t)
        }
    }
}
