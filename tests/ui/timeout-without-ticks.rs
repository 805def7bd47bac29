#[rae_macros::domain]
mod d {
    state! {
        /// Locations.
        type Location = { loc1 };
    }
    action! {
        /// Go to `l`; gives up after 20 ticks.
        move_to(l: Location) timeout;
        /// Sound the siren: no limit.
        siren();
        /// A model after the limit.
        halt() timeout 3 pre: true;
    }
}

fn main() {}
