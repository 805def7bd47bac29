//! Under `#![deny(warnings)]`: recursion with a way out, a method with an empty body that
//! stands for "nothing to do", a monitor that never ends, and a goal with a method that acts
//! are not dead.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Whether location `l` was seen.
        view(l: Location) -> bool = false;
    }
    action! {
        /// Look at `l`.
        look(r: Robot, l: Location);
    }
    task! {
        /// Look everywhere.
        survey(r: Robot);
        /// Watch for ever.
        watch(r: Robot);
    }
    goal! {
        /// `l` was seen.
        seen(l: Location) = view(l);
    }
    method! {
        /// Everything seen: nothing to do.
        m_done(r: Robot) for survey(r)
        pre: forall(|l: Location| view(l))
        { }
        /// Look at one more, then survey on.
        m_survey(r: Robot, l: Location) for survey(r)
        pre: view(l) == false
        {
            achieve(seen(l));
            survey(r)
        }
        /// Look.
        m_seen(r: Robot, l: Location) for seen(l) { look(r, l); view(l) = true; }
        /// A monitor: loops until cancelled.
        m_watch(r: Robot) for watch(r) {
            loop { look(r, loc1) }
        }
    }
}

fn main() {
    let _ = d::Task::Survey { r: d::R1 };
}
