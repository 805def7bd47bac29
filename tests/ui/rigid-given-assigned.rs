#[rae_macros::domain]
mod d {
    state! {
        /// The robot.
        type Robot = { r1 };
        /// Up to eight places.
        type Place = ..=8;
        /// Where `r` is.
        at(r: Robot) -> Option<Place> = nil;
        /// The length of a road, given with each problem's map.
        rigid dist(a: Place, b: Place) -> u8 in 0..=9 = 0;
    }
    task! {
        /// Shorten a road.
        shorten(a: Place, b: Place);
    }
    method! {
        /// By assigning it.
        m_shorten(a: Place, b: Place) for shorten(a, b) {
            dist(a, b) = 1;
        }
    }
}

fn main() {}
