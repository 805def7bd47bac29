//! What the check of values nothing writes must not report: a hold given back, a wait for a
//! value a command's model writes, a variable a command senses, a variable only the platform
//! reports (nothing in the domain writes it), and a `pre:` that reads a value only the initial
//! state holds (what is not known yet).
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// What a camera sees.
        type Sight = { unknown, person, nobody };
        /// What a door does.
        type Phase = { idle, closing, opened };
        /// The values of a `lamp`.
        type Lamp = { green, red, off };
        /// Robots.
        type Robot = { r1, r2 };
        /// Doors.
        type Door = { d1 };
        /// Who holds door `d`.
        owner(d: Door) -> Robot | nil = nil;
        /// Whether robot `r` is through.
        through(r: Robot) -> bool = false;
        /// What door `d` shows.
        lamp(d: Door) -> Lamp = off;
        /// What the camera saw at door `d`.
        seen(d: Door) -> Sight = unknown;
        /// Whether door `d` is open: the platform reports it.
        open(d: Door) -> bool = false;
        /// What door `d` is doing.
        phase(d: Door) -> Phase = idle;
    }
    action! {
        /// `r` passes `d`, which it holds.
        pass_door(r: Robot, d: Door)
        pre: owner(d) == r
        eff { through(r) = true; lamp(d) = green; }
        /// The camera looks at `d`.
        look(d: Door)
        senses: seen;
        /// Start closing `d`.
        close_door(d: Door)
        eff { phase(d) = closing; }
        /// Open `d`.
        open_it(d: Door)
        eff { phase(d) = opened; }
    }
    task! {
        /// `r` goes through `d`.
        cross(r: Robot, d: Door);
        /// Look at `d` once.
        check(d: Door);
        /// Close and reopen `d`.
        cycle(d: Door);
        /// Open `d`.
        reopen(d: Door);
    }
    goal! {
        /// The lamp of `d` is green.
        lit(d: Door) = lamp(d) == green;
    }
    method! {
        /// Wait for the door, take it, pass, give it back.
        m_cross(r: Robot, d: Door) for cross(r, d) {
            wait_until(owner(d) == nil && open(d));
            owner(d) = r;
            pass_door(r, d);
            owner(d) = nil;
        }
        /// Look while nothing is known, then wait for nobody.
        m_check(d: Door) for check(d) pre: seen(d) == unknown {
            look(d);
            wait_until(seen(d) == nobody);
        }
        /// Close, wait for another stack to open it (`m_reopen` does), open it again.
        m_cycle(d: Door) for cycle(d) {
            close_door(d);
            wait_until(phase(d) == opened);
            open_it(d);
        }
        /// Another stack opens it.
        m_reopen(d: Door) for reopen(d) { open_it(d) }
        /// Pass to light it.
        m_lit(d: Door, r: Robot) for lit(d) pre: owner(d) == r { pass_door(r, d) }
    }
}

fn main() {}
