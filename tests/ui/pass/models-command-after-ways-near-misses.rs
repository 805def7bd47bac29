//! Near-misses of the check of a command on each way into it: a drive to the place the command
//! needs on one way and the test that it is there already on the other; a branch that changes
//! nothing the command reads.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Places.
        type Place = { depot, dock, row };
        /// Where robot `r` is.
        at(r: Robot) -> Place = depot;
        /// Kilograms in `r`'s bin.
        load(r: Robot) -> u8 in 0..=20 = 0;
        /// Whether `r`'s lamp is on.
        lamp(r: Robot) -> bool = false;
    }
    action! {
        /// Drive `r` to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// Empty the bin at the depot.
        unload(r: Robot)
        pre: at(r) == depot && load(r) >= 1
        eff { load(r) = 0; }
        /// Turn the lamp on.
        light(r: Robot)
        eff { lamp(r) = true; }
    }
    task! {
        /// Empty `r`'s bin.
        empty(r: Robot);
        /// Empty `r`'s bin with the lamp on.
        empty_lit(r: Robot);
    }
    method! {
        /// Drive to the depot if elsewhere, and empty the bin.
        m_empty(r: Robot) for empty(r)
        pre: load(r) >= 1
        {
            if at(r) != depot {
                drive(r, depot)
            }
            unload(r)
        }
        /// At the depot, light the lamp if it is off, and empty the bin.
        m_empty_lit(r: Robot) for empty_lit(r)
        pre: load(r) >= 1 && at(r) == depot
        {
            if !lamp(r) {
                light(r)
            }
            unload(r)
        }
    }
}

fn main() {}
