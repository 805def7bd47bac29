//! Ranges: object types, unions with symbols, Option (nil), bool and integers; defaults; the
//! range check when a fact is applied.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Containers.
        type Container = { c1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// One object type.
        loc(r: Robot) -> Location = loc2;
        /// Option is the type or nil.
        load(r: Robot) -> Option<Container> = nil;
        /// A union with a symbol.
        pos(c: Container) -> Location | Robot | unknown = unknown;
        /// bool.
        busy(r: Robot) -> bool = true;
        /// An integer range, signed.
        temperature(r: Robot) -> i16 in -40..=125 = 20;
        /// No default: the range's first value.
        home(r: Robot) -> Location;
    }
}

use d::*;

fn main() {
    let mut s = State::default();
    assert_eq!(s.loc(R1), Some(LOC2));
    assert_eq!(s.load(R1), Some(Obj::NIL));
    assert_eq!(s.pos(C1), Some(UNKNOWN));
    assert_eq!(s.busy(R1), Some(true));
    assert_eq!(s.temperature(R1), Some(20));
    assert_eq!(s.home(R1), Some(LOC1));
    assert!(s.apply(&Fact::Pos { c: C1, value: R1 }).is_ok());
    assert_eq!(s.pos(C1), Some(R1));
    let e = s.apply(&Fact::Loc { r: R1, value: C1 }).unwrap_err();
    assert_eq!(e.what, "loc");
    assert!(s.apply(&Fact::Temperature { r: R1, value: 126 }).is_err());
    assert!(s.apply(&Fact::Temperature { r: R1, value: -40 }).is_ok());
    assert_eq!(s.temperature(R1), Some(-40));
    assert_eq!(Fact::Pos { c: C1, value: LOC1 }.to_string(), "pos(c1) = loc1");
}
