#[rae_macros::domain]
mod d {
    state! {
        /// Up to eight places.
        type Place = ..=8;
        /// The length of a road, given with each problem's map.
        rigid dist(a: Place, b: Place) -> u8 in 0..=9 = 0;
    }
}

fn main() {
    // A rigid declaration given per problem has no fact: the platform cannot change it.
    let a = d::Place::nth(0).unwrap();
    let _ = d::Fact::Dist { a, b: a, value: 1 };
}
