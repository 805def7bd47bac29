//! Named and counted object types, symbols and nil.

#[rae_macros::domain]
mod d {
    state! {
        /// Named robots.
        type Robot = { r1, r2 };
        /// A hundred blocks, counted.
        type Block = 100;
        /// What is on block `b`: another block, a robot's hand, nothing, or not known.
        on(b: Block) -> Block | Robot | nil | unknown = unknown;
    }
}

use d::*;

fn main() {
    assert_eq!(Robot::COUNT, 2);
    assert_eq!(Block::COUNT, 100);
    let b7 = Block::nth(7).unwrap();
    assert_eq!(b7.to_string(), "block7");
    assert_eq!(Block::nth(100), None);
    assert_eq!(Block::index(b7), Some(7));
    assert!(!Block::contains(R2));
    assert_eq!(Robot::iter().collect::<Vec<_>>(), [R1, R2]);
    assert_eq!(R2.to_string(), "r2");
    assert_eq!(UNKNOWN.to_string(), "unknown");
    assert_eq!(Obj::NIL.to_string(), "nil");
    let s = State::default();
    assert_eq!(s.on(b7), Some(UNKNOWN));
    assert_eq!(s.on(R1), None, "a robot is not a block");
}
