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
    }
    task! {
        /// Empty `r`'s bin.
        empty(r: Robot);
    }
    method! {
        /// Drive to the depot if elsewhere, and empty the bin: the drive goes to the dock.
        m_empty(r: Robot) for empty(r)
        pre: load(r) >= 1
        {
            if at(r) != depot {
                drive(r, dock)
            }
            unload(r)
        }
    }
}

fn main() {}
