//! `State::build` names an entry given twice (a relation's tuple, a function's arguments even
//! with another value) and the first argument tuple a function without a default misses;
//! a function with a default may be given in part.

#[rae_macros::domain]
mod d {
    state! {
        /// Up to four places.
        type Place = ..=4;
        /// The roads.
        rigid road(a: Place, b: Place);
        /// The length of a road, 0 where not given.
        rigid dist(a: Place, b: Place) -> u8 in 0..=9 = 0;
        /// How high a place is: no default, so every active place must be given.
        rigid height(a: Place) -> u8 in 0..=9;
    }
}

use d::*;

fn main() {
    let p = |k| Place::nth(k).unwrap();
    let heights = [
        Given::Height { a: p(0), value: 1 },
        Given::Height { a: p(1), value: 2 },
    ];
    let mut map = heights.to_vec();
    map.push(Given::Road { a: p(0), b: p(1) });
    map.push(Given::Dist { a: p(0), b: p(1), value: 3 });
    let s = State::build(Counts { place: 2 }, &map).unwrap();
    assert_eq!(s.height(p(1)), Some(2));
    assert_eq!(s.dist(p(1), p(0)), Some(0), "a function with a default is given in part");

    let mut again = map.clone();
    again.push(Given::Road { a: p(0), b: p(1) });
    assert_eq!(
        State::build(Counts { place: 2 }, &again),
        Err(BuildError::Twice { rigid: "road", first: 2, again: 4 })
    );
    let mut other = map.clone();
    other.push(Given::Dist { a: p(0), b: p(1), value: 4 });
    let e = State::build(Counts { place: 2 }, &other).unwrap_err();
    assert_eq!(e, BuildError::Twice { rigid: "dist", first: 3, again: 4 });
    assert_eq!(e.to_string(), "`dist` is given the same entry twice: entries 3 and 4");

    // A third place is active, and its height is not given.
    let e = State::build(Counts { place: 3 }, &map).unwrap_err();
    assert_eq!(
        e,
        BuildError::Missing { rigid: "height", args: [p(2), Obj::NIL, Obj::NIL, Obj::NIL] }
    );
    assert_eq!(e.to_string(), "`height` has no default and is not given for (place2)");
}
