#[rae_macros::domain]
mod d {
    state! {
        /// The robot.
        type Robot = { r1 };
        /// Up to eight places.
        type Place = ..=8;
        /// Where `r` is.
        at(r: Robot) -> Option<Place> = nil;
        /// The roads of each problem's map.
        rigid road(a: Place, b: Place);
    }
    action! {
        /// `r` builds a road from where it is to `b`.
        build(r: Robot, a: Place, b: Place)
        pre: at(r) == a
        eff { road(a, b) = true; }
    }
}

fn main() {}
