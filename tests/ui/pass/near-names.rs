//! Under `#![deny(warnings)]`: names that are near each other but all meant compile without a
//! word: symbols far from every object, near symbols listed side by side in one range
//! (`ripe | unripe`), a command named like a clause right after a model
//! without `;`, the numbered clauses in any order, two methods of one task that differ, and
//! a macro of the author's own beside the declarations.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// Locations.
        type Location = { loc1, loc2 };
        /// Where `r` is: somewhere, lost, or not known yet.
        loc(r: Robot) -> Location | lost | unknown = unknown;
        /// Whether `l` was seen.
        view(l: Location) -> bool = false;
        /// What is known of the fruit at `l`: both near names meant, side by side.
        fruit(l: Location) -> ripe | unripe | unknown = unknown;
    }
    action! {
        /// Look at `l`.
        look(r: Robot, l: Location) cost 2 timeout 5 pre: loc(r) == l eff { view(l) = true; }
        /// Wait a tick: a command named like the clause.
        timeout(r: Robot);
    }
    task! {
        /// Look at `l`.
        survey(r: Robot, l: Location) priority 2;
    }
    method! {
        /// Look where it is.
        m_here(r: Robot, l: Location) for survey(r, l) pre: loc(r) == l { look(r, l) }
        /// Wait, then look.
        m_wait(r: Robot, l: Location) for survey(r, l) pre: loc(r) == l { timeout(r); look(r, l) }
    }
    macro_rules! seen_first {
        () => {
            1
        };
    }
    /// The author's own constant, made by the author's own macro.
    pub const FIRST: u8 = seen_first!();
}

fn main() {
    assert_eq!(d::FIRST, 1);
}
