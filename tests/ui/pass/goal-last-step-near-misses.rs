//! What the check of a goal's last step must not report: a last command whose model writes
//! what the goal reads, one whose model senses it (the platform reports it), a last step that
//! is a subtask or a wait, and a goal read through a derived function its last command writes.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Shelves.
        type Shelf = { s1 };
        /// Places.
        type Place = { home, packing };
        /// Where robot `r` is.
        at(r: Robot) -> Place = home;
        /// Where shelf `s` is: at a place, or on a robot.
        shelf(s: Shelf) -> Place | Robot = home;
        /// Whether shelf `s` has been seen.
        seen(s: Shelf) -> bool = false;
        /// Whether the door to `p` is open (the platform reports it).
        open(p: Place) -> bool = false;
    }
    function! {
        /// Shelf `s` stands at `p`.
        stands(s: Shelf, p: Place) -> bool = shelf(s) == p;
    }
    action! {
        /// `r` drives to `p`.
        drive(r: Robot, p: Place)
        pre: at(r) != p
        eff { at(r) = p; }
        /// `r` carries `s` to `p`.
        carry(r: Robot, s: Shelf, p: Place)
        pre: at(r) == p
        eff { shelf(s) = p; }
        /// `r` looks for `s`: the platform reports whether it saw it.
        look(r: Robot, s: Shelf)
        pre: at(r) == packing
        senses: seen;
        /// `r` asks for the door to `p` to be opened.
        ring(r: Robot, p: Place)
        pre: at(r) != p;
    }
    task! {
        /// `r` goes to `p`.
        goto(r: Robot, p: Place);
    }
    goal! {
        /// Shelf `s` is at `p`.
        placed(s: Shelf, p: Place) = shelf(s) == p;
        /// Shelf `s` has been seen.
        found(s: Shelf) = seen(s);
        /// The door to `p` is open.
        opened(p: Place) = open(p);
        /// Shelf `s` stands at `p`, by a function.
        standing(s: Shelf, p: Place) = stands(s, p);
        /// Robot `r` is at `p`.
        there(r: Robot, p: Place) = at(r) == p;
    }
    method! {
        /// Go, carry: `carry` writes what the goal reads.
        m_place(s: Shelf, p: Place, r: Robot) for placed(s, p) {
            goto(r, p);
            carry(r, s, p)
        }
        /// Look: its model senses what the goal reads.
        m_find(s: Shelf, r: Robot) for found(s) pre: at(r) == packing {
            look(r, s)
        }
        /// Ring and wait: the last step is a wait.
        m_open(p: Place, r: Robot) for opened(p) pre: at(r) != p {
            ring(r, p);
            wait_until(open(p))
        }
        /// Through a function the last command writes.
        m_stand(s: Shelf, p: Place, r: Robot) for standing(s, p) pre: at(r) == p {
            carry(r, s, p)
        }
        /// The last step is a subtask.
        m_there(r: Robot, p: Place) for there(r, p) {
            goto(r, p)
        }
        /// There already.
        m_here(r: Robot, p: Place) for goto(r, p) pre: at(r) == p { }
        /// Drive there.
        m_drive(r: Robot, p: Place) for goto(r, p) pre: at(r) != p {
            drive(r, p)
        }
    }
}

fn main() {}
