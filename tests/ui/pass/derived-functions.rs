//! Derived functions (`function!`): pure functions of the state, inlined in preconditions,
//! bodies, goals and command models; one may call another.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Blocks.
        type Block = { b1, b2 };
        /// What `b` sits on.
        pos(b: Block) -> Block | table = table;
        /// Where `b` should sit.
        goal_pos(b: Block) -> Block | table = table;
        /// Battery of `r`.
        battery(r: Robot) -> u8 in 0..=100 = 100;
    }
    function! {
        /// Nothing sits on `b`.
        clear(b: Block) -> bool = forall(|x: Block| pos(x) != b);
        /// `b` sits where it should.
        placed(b: Block) -> bool = pos(b) == goal_pos(b);
        /// `b` can go to its goal place now.
        ready(b: Block) -> bool = clear(b)
            && (goal_pos(b) == table || (goal_pos(b) != table && clear(goal_pos(b))));
        /// Charge above a reserve.
        spare(r: Robot) -> i16 in -10..=100 = battery(r) - 10;
    }
    action! {
        /// Move `b` onto `dest`.
        move_block(r: Robot, b: Block, dest: Block | table)
        pre: clear(b) && spare(r) > 0
        eff { pos(b) = dest; }
    }
    task! {
        /// Put `b` in place.
        place(r: Robot, b: Block);
    }
    goal! {
        /// Every block placed.
        all_placed() = forall(|b: Block| placed(b));
    }
    method! {
        /// Already placed.
        m_placed(r: Robot, b: Block) for place(r, b)
        pre: placed(b)
        { }
        /// Move it when it is ready.
        m_move(r: Robot, b: Block) for place(r, b)
        pre: !placed(b) && ready(b)
        {
            if spare(r) > 5 {
                move_block(r, b, goal_pos(b));
            } else {
                fail
            }
        }
        /// Place each block.
        m_all(r: Robot) for all_placed() {
            while exists(|b: Block| !placed(b) && ready(b)) { place(r, b) }
        }
    }
}

use d::*;
use rae_core::{Coroutine, Domain as _, Instances, Step};

fn main() {
    let mut s = State::default();
    s.apply(&Fact::GoalPos { b: B1, value: B2 }).unwrap();
    assert!(!Domain::holds(&Task::AllPlaced {}, &s));
    let mut m = Instances::<Domain>::new(&Task::Place { r: R1, b: B1 }, &s).next().unwrap();
    assert_eq!(m.to_string(), "m_move(r1, b1)");
    assert_eq!(m.resume(&s), Step::Command(Command::MoveBlock { r: R1, b: B1, dest: B2 }));
    s.apply(&Fact::Pos { b: B1, value: B2 }).unwrap();
    assert_eq!(m.resume(&s), Step::Done);
    assert!(Domain::holds(&Task::AllPlaced {}, &s));
    // b2 is under b1 now: not clear, so the model's precondition fails.
    let mut facts = Vec::new();
    let out = Domain::model(&Command::MoveBlock { r: R1, b: B2, dest: TABLE }, &s, &mut |f| facts.push(f));
    assert!(out.is_err(), "{out:?}");
}
