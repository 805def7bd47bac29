//! What the models must not report once sensing commands say what the platform reports: a
//! door `page_nurse` senses open before `pass` needs it, a goal a `look` senses, a helper whose
//! command has no model at all (it may change anything), a `goto` that calls itself, a wait for
//! what a command before it senses, and a command of `senses:` alone, which stays without a
//! model for the planners.
#![deny(warnings)]

use rae_core::{Domain as _, ModelError};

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
        /// Whether medicine `m` has been seen on the shelf.
        seen(m: Med) -> bool = false;
        /// Whether the lift is here.
        lift_here() -> bool = false;
    }
    action! {
        /// `r` drives to `w`'s door.
        drive(r: Robot, w: Ward)
        pre: at(r) != w
        eff { at(r) = w; }
        /// Ask the nurse of `w` to open its door: the platform reports the door.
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
        /// `r` looks at the shelf for `m`.
        look(r: Robot, m: Med)
        pre: at(r) == pharmacy
        senses: seen;
        /// A lift, all of whose doing the platform tells.
        ride(r: Robot);
        /// Call the lift: the platform reports it.
        call_lift() senses: lift_here;
    }
    task! {
        /// `r` goes to `w`.
        goto(r: Robot, w: Ward);
        /// `r` enters `w`.
        enter(r: Robot, w: Ward);
        /// Bring `m` to `w`.
        deliver(m: Med, w: Ward);
        /// Wait for the lift.
        lift();
    }
    goal! {
        /// Medicine `m` has been seen.
        found(m: Med) = seen(m);
    }
    method! {
        /// Already there.
        m_there(r: Robot, w: Ward) for goto(r, w) pre: at(r) == w { }
        /// From the pharmacy, through the door.
        m_go(r: Robot, w: Ward) for goto(r, w) pre: at(r) == pharmacy && w != pharmacy { enter(r, w) }
        /// From another ward: back to the pharmacy first.
        m_back(r: Robot, w: Ward) for goto(r, w) pre: at(r) != pharmacy && at(r) != w {
            drive(r, pharmacy);
            goto(r, w)
        }
        /// The door is open.
        m_open(r: Robot, w: Ward) for enter(r, w) pre: door_open(w) { pass(r, w) }
        /// Page the nurse, who opens the door.
        m_page(r: Robot, w: Ward) for enter(r, w) pre: !door_open(w) {
            page_nurse(w);
            pass(r, w)
        }
        /// Pick it, go and give it.
        m_deliver(m: Med, w: Ward, r: Robot) for deliver(m, w) pre: carrying(r) == nil && at(r) == pharmacy {
            pick(r, m);
            goto(r, w);
            give(r, m, w)
        }
        /// By the lift, which may do anything.
        m_deliver_lift(m: Med, w: Ward, r: Robot) for deliver(m, w) pre: carrying(r) == nil && at(r) != pharmacy {
            ride(r);
            give(r, m, w)
        }
        /// Look for it.
        m_find(m: Med, r: Robot) for found(m) pre: at(r) == pharmacy { look(r, m) }
        /// Call the lift and wait for it.
        m_lift() for lift() {
            lift_here() = false;
            call_lift();
            wait_until(lift_here())
        }
    }
}

fn main() {
    let s = d::State::default();
    // `senses:` alone gives the planners nothing to simulate; with a `pre:`, the test only.
    let lift = d::Domain::model(&d::Command::CallLift {}, &s, &mut |_| {});
    assert!(matches!(lift, Err(ModelError::NoModel)), "{lift:?}");
    let page = d::Command::PageNurse { w: d::W1 };
    let mut facts = 0;
    assert_eq!(d::Domain::model(&page, &s, &mut |_| facts += 1), Ok(()));
    assert_eq!(facts, 0);
}
