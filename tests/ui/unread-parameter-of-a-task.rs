//! A task's parameter none of its methods read: both methods of `deliver` bind `to` and then
//! carry to a place written in the body, so the destination the caller gives is dropped.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Parcels.
        type Parcel = { p1 };
        /// Places.
        type Place = { home, dock };
        /// Whether the van is free.
        van_free() -> bool = true;
    }
    action! {
        /// Carry `c` to `p` by van.
        by_van(c: Parcel, p: Place);
        /// Carry `c` to `p` by hand.
        by_hand(c: Parcel, p: Place);
    }
    task! {
        /// Bring `c` to `to`.
        deliver(c: Parcel, to: Place);
    }
    method! {
        /// By van, when it is free.
        m_van(c: Parcel, dest: Place) for deliver(c, dest) pre: van_free() { by_van(c, dock) }
        /// By hand.
        m_hand(c: Parcel, p: Place) for deliver(c, p) { by_hand(c, home) }
    }
}

fn main() {}
