//! A command whose model is a `pre:` alone is a test: it changes nothing in the models. Here
//! `page_nurse`, reached from `goto` through `enter` and its paging method (and `goto` calling
//! itself), no longer makes `goto` forget the whole state, so the missing pick-up is caught:
//! `give` needs the robot to carry the medicine, and `m_deliver`'s `pre:` asks it carries none.
//! The robot is reserved, so what it carries is kept across the wait inside `goto`.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Wards, and the pharmacy.
        type Ward = { pharmacy, w1, w2 };
        /// Medicines.
        type Med = { m1 };
        /// Where robot `r` is.
        at(r: Robot) -> Ward = pharmacy;
        /// What robot `r` carries.
        carrying(r: Robot) -> Med | nil = nil;
        /// Whether the door of ward `w` is open: the platform reports it.
        door_open(w: Ward) -> bool = false;
    }
    action! {
        /// `r` drives to `w`'s door.
        drive(r: Robot, w: Ward)
        pre: at(r) != w
        eff { at(r) = w; }
        /// Ask the nurse of `w` to open its door.
        page_nurse(w: Ward)
        pre: !door_open(w)
        senses: door_open;
        /// `r` passes the open door of `w`.
        pass(r: Robot, w: Ward)
        pre: door_open(w)
        eff { at(r) = w; }
        /// `r` picks medicine `m` at the pharmacy.
        pick(r: Robot, m: Med)
        pre: at(r) == pharmacy && carrying(r) == nil
        eff { carrying(r) = m; }
        /// `r` gives `m` in ward `w`.
        give(r: Robot, m: Med, w: Ward)
        pre: at(r) == w && carrying(r) == m
        eff { carrying(r) = nil; }
        /// Ask for the lift.
        call_lift(r: Robot)
        pre: at(r) != pharmacy;
    }
    task! {
        /// `r` goes to `w`.
        goto(r: Robot, w: Ward);
        /// `r` enters `w`.
        enter(r: Robot, w: Ward);
        /// Bring `m` to `w`.
        deliver(m: Med, w: Ward);
    }
    method! {
        /// Already there.
        m_there(r: Robot, w: Ward) for goto(r, w) pre: at(r) == w { }
        /// From the pharmacy, through the door.
        m_go(r: Robot, w: Ward) for goto(r, w) pre: at(r) == pharmacy && w != pharmacy { enter(r, w) }
        /// From another ward: back to the pharmacy first.
        m_back(r: Robot, w: Ward) for goto(r, w) pre: at(r) != pharmacy && at(r) != w {
            call_lift(r);
            drive(r, pharmacy);
            goto(r, w)
        }
        /// The door is open.
        m_open(r: Robot, w: Ward) for enter(r, w) pre: door_open(w) { pass(r, w) }
        /// Page the nurse, wait for the door.
        m_page(r: Robot, w: Ward) for enter(r, w) pre: !door_open(w) {
            page_nurse(w);
            wait_until(door_open(w));
            pass(r, w)
        }
        /// Go and give it (the pick-up at the pharmacy is forgotten).
        m_deliver(m: Med, w: Ward, r: Robot) for deliver(m, w) reserves: r pre: carrying(r) == nil {
            goto(r, w);
            give(r, m, w)
        }
    }
}

fn main() {}
