//! A wait right after the method's own step set another value: `close_door` leaves the door
//! `closing`, and the only step that makes it `open` is this method's own `open_it`, after the
//! wait, so only another stack running this method past its wait could end it.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// The values of a `phase`.
        type Phase = { idle, closing, open };
        /// Doors.
        type Door = { d1 };
        /// What door `d` is doing.
        phase(d: Door) -> Phase = idle;
    }
    action! {
        /// Start closing `d`.
        close_door(d: Door)
        eff { phase(d) = closing; }
        /// `d` comes to rest.
        settle(d: Door)
        eff { phase(d) = idle; }
        /// Open `d`.
        open_it(d: Door)
        eff { phase(d) = open; }
    }
    task! {
        /// Close and reopen `d`.
        cycle(d: Door);
        /// Let `d` rest.
        rest(d: Door);
    }
    method! {
        /// Close, wait for it to be open, open it.
        m_cycle(d: Door) for cycle(d) {
            close_door(d);
            wait_until(phase(d) == open);
            open_it(d);
        }
        /// Let it rest.
        m_rest(d: Door) for rest(d) { settle(d) }
    }
}

fn main() {}
