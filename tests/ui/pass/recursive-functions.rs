//! A derived function that calls itself as its result (a tail call) is a loop bounded by its
//! arguments' values: down a tower, with the call right of `||` inside `&&`, in parentheses;
//! another function calls it anywhere. Where the calls cycle (a tower on itself), the rounds
//! run out and the call has no value: the test does not hold, the body fails.

#[rae_macros::domain]
mod d {
    state! {
        /// Blocks.
        type Block = { b1, b2, b3 };
        /// What `b` sits on.
        pos(b: Block) -> Block | table = table;
        /// Where `b` should sit.
        goal_pos(b: Block) -> Block | table = table;
    }
    function! {
        /// `b` and everything under it sit where they should.
        done(b: Block) -> bool =
            pos(b) == goal_pos(b) && (pos(b) == table || (pos(b) != table && done(pos(b))));
        /// Not done: called before another test, not as a result.
        undone(b: Block) -> bool = !done(b) && pos(b) != b;
    }
    action! {
        /// Move `b` onto `dest`.
        move_block(b: Block, dest: Block | table)
        pre: undone(b)
        eff { pos(b) = dest; }
    }
    task! {
        /// Put `b` in place.
        place(b: Block);
    }
    goal! {
        /// Every block done.
        all_done() = forall(|b: Block| done(b));
    }
    method! {
        /// Move it, unless it is done.
        m_place(b: Block) for place(b) {
            if done(b) == false { move_block(b, goal_pos(b)) }
        }
        /// Place each block.
        m_all() for all_done() {
            while exists(|b: Block| undone(b)) { place(b) }
        }
    }
}

use d::*;
use rae_core::{Coroutine, Domain as _, Failure, Instances, Step};

fn main() {
    // b1 on b2 on b3 on the table, as the goal wants: done all the way down.
    let mut s = State::default();
    for (b, on) in [(B1, B2), (B2, B3)] {
        s.apply(&Fact::Pos { b, value: on }).unwrap();
        s.apply(&Fact::GoalPos { b, value: on }).unwrap();
    }
    assert!(Domain::holds(&Task::AllDone {}, &s));
    // b3 wants to be on b1: b3 is not done, nor is anything above it.
    s.apply(&Fact::GoalPos { b: B3, value: B1 }).unwrap();
    assert!(!Domain::holds(&Task::AllDone {}, &s));
    let mut m = Instances::<Domain>::new(&Task::Place { b: B1 }, &s).next().unwrap();
    assert_eq!(m.resume(&s), Step::Command(Command::MoveBlock { b: B1, dest: B2 }));
    // A tower on itself: b3 on b1 on b2 on b3, each as its goal wants. The calls cycle, so
    // after three rounds the call has no value.
    s.apply(&Fact::Pos { b: B3, value: B1 }).unwrap();
    assert!(!Domain::holds(&Task::AllDone {}, &s));
    let mut m = Instances::<Domain>::new(&Task::Place { b: B1 }, &s).next().unwrap();
    assert!(
        matches!(m.resume(&s), Step::Fail(Failure::Range(e)) if e.what == "done"),
        "the body fails at the call"
    );
}
