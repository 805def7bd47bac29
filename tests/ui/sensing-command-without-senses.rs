//! A sensing command written as a `pre:` alone: its model says it changes nothing, so after
//! `page_nurse(w)` the door is still closed in the models and `pass(r, w)` cannot apply. Only
//! the platform changes `door_open` (no model writes it): the warning says to add
//! `senses: door_open` to `page_nurse`'s model.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Wards.
        type Ward = { w1, w2 };
        /// Where robot `r` is.
        at(r: Robot) -> Ward | nil = nil;
        /// Whether the door of ward `w` is open: the platform reports it.
        door_open(w: Ward) -> bool = false;
    }
    action! {
        /// Ask the nurse of `w` to open its door.
        page_nurse(w: Ward)
        pre: !door_open(w);
        /// `r` passes the open door of `w`.
        pass(r: Robot, w: Ward)
        pre: door_open(w)
        eff { at(r) = w; }
    }
    task! {
        /// `r` enters `w`.
        enter(r: Robot, w: Ward);
    }
    method! {
        /// The door is open.
        m_open(r: Robot, w: Ward) for enter(r, w) pre: door_open(w) { pass(r, w) }
        /// Page the nurse, then pass.
        m_page(r: Robot, w: Ward) for enter(r, w) pre: !door_open(w) {
            page_nurse(w);
            pass(r, w)
        }
    }
}

fn main() {}
