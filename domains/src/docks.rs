//! The docks domain of the slides (example 2.12 and chapter 3's put-in-pile): robots carry
//! containers between piles at loading docks.
//!
//! The declarations are written once, in `docks!`, and compiled twice: [`slides`] with the
//! slides' named objects, for the worked example; [`large`] with counted objects, for problems
//! generated at scale ([`sim::generate`]). Which pile is at which dock and which docks are
//! adjacent are state variables that no command changes (the slides' rigid relations), so a
//! problem can set them.
//!
//! The slides' `move` is spelled `move_to` (`move` is a Rust keyword); the slides' `p'`, `d'`
//! are `p`, `e` (source pile `from`, source dock `d`).

#[cfg(feature = "std")]
pub mod sim;

/// The docks domain over the object types given.
macro_rules! docks {
    ($(#[$attr:meta])* $name:ident { $($types:tt)* }) => {
        $(#[$attr])*
        #[rae_macros::domain]
        pub mod $name {
            state! {
                $($types)*

                /// Where robot `r` is; nil for a robot that is not in the problem.
                loc(r: Robot) -> Option<Dock> = nil;
                /// What robot `r` carries.
                cargo(r: Robot) -> Option<Container> = nil;
                /// Whether a robot is at dock `d`.
                occupied(d: Dock) -> bool = false;
                /// What container `c` sits on: another container, the robot holding it, or
                /// nil (the bottom of its pile).
                pos(c: Container) -> Container | Robot | nil = nil;
                /// The pile container `c` is in.
                pile(c: Container) -> Option<Pile> = nil;
                /// The container on top of pile `p`.
                top(p: Pile) -> Option<Container> = nil;
                /// The dock pile `p` is at (no command changes it).
                at(p: Pile) -> Option<Dock> = nil;
                /// Whether a robot can drive from dock `d` to dock `e` (no command changes it).
                adjacent(d: Dock, e: Dock) -> bool = false;
            }

            action! {
                /// `r` takes `c`, which sits on `below`, from the top of pile `p` at dock `d`.
                load(r: Robot, c: Container, below: Container | nil, p: Pile, d: Dock)
                pre: at(p) == d && cargo(r) == nil && loc(r) == d && pos(c) == below && top(p) == c
                eff { cargo(r) = c; pile(c) = nil; pos(c) = r; top(p) = below; }

                /// `r` puts `c` on `below`, the top of pile `p` at dock `d`.
                unload(r: Robot, c: Container, below: Container | nil, p: Pile, d: Dock)
                pre: at(p) == d && pos(c) == r && loc(r) == d && top(p) == below
                eff { cargo(r) = nil; pile(c) = p; pos(c) = below; top(p) = c; }

                /// `r` drives from dock `from` to the free dock `to`.
                move_to(r: Robot, from: Dock, to: Dock)
                pre: adjacent(from, to) && loc(r) == from && occupied(to) == false
                eff { loc(r) = to; occupied(from) = false; occupied(to) = true; }
            }

            task! {
                /// Put container `c` into pile `p`, if it is not there already.
                put_in_pile(c: Container, p: Pile);
                /// Make sure no container is on `c`.
                uncover(c: Container);
                /// Drive `r` along some route to dock `d`.
                navigate(r: Robot, d: Dock);
                /// Put `c` into `p` and `other` into `q`, at once (the slides' IRT example).
                both(c: Container, p: Pile, other: Container, q: Pile);
            }

            method! {
                /// `c` is in `p` already.
                m1_put_in_pile(c: Container, p: Pile) for put_in_pile(c, p)
                pre: pile(c) == p
                { }

                /// A robot with free hands fetches `c` from pile `from` at dock `d` and brings it
                /// to pile `p` at dock `e`.
                // Both branches of `m_both` may choose the same robot (or pile, or dock on the
                // way): the race the check names is real, and left as the slides write it; IRT
                // plans the branches' interleaving, and acting retries the one that loses.
                #[allow(race_between_concurrent_branches)]
                m2_put_in_pile(r: Robot, c: Container, from: Pile, d: Dock, p: Pile, e: Dock) for put_in_pile(c, p)
                pre: pile(c) == from && at(from) == d && at(p) == e && from != p && cargo(r) == nil
                {
                    if loc(r) != d { navigate(r, d) }
                    uncover(c);
                    load(r, c, pos(c), from, d);
                    if loc(r) != e { navigate(r, e) }
                    unload(r, c, top(p), p, e)
                }

                /// Not in the slides: a robot already holds `c` (as after a load, when a
                /// lookahead actor plans again from the observed state). Bring it to `p`.
                m3_put_in_pile(r: Robot, c: Container, p: Pile, e: Dock) for put_in_pile(c, p)
                pre: pos(c) == r && at(p) == e
                {
                    if loc(r) != e { navigate(r, e) }
                    unload(r, c, top(p), p, e)
                }

                /// Nothing is on `c`.
                m1_uncover(c: Container) for uncover(c)
                pre: pile(c) != nil && top(pile(c)) == c
                { }

                /// Move what is on `c` to another pile at the same dock.
                // Both branches of `m_both` may choose the same robot (or pile, or dock on the
                // way): the race the check names is real, and left as the slides write it; IRT
                // plans the branches' interleaving, and acting retries the one that loses.
                #[allow(race_between_concurrent_branches)]
                m2_uncover(r: Robot, c: Container, p: Pile, other: Pile, d: Dock) for uncover(c)
                pre: pile(c) == p && top(p) != c && at(p) == d && at(other) == d && other != p
                    && loc(r) == d && cargo(r) == nil
                {
                    while top(p) != c {
                        let above = top(p);
                        if above == nil { fail }
                        load(r, above, pos(above), p, d);
                        unload(r, above, top(other), other, d)
                    }
                }

                /// Both at once, as concurrent branches.
                m_both(c: Container, p: Pile, other: Container, q: Pile) for both(c, p, other, q) {
                    concurrent! {
                        { put_in_pile(c, p) }
                        { put_in_pile(other, q) }
                    }
                }

                /// `r` is at `d`.
                m1_navigate(r: Robot, d: Dock) for navigate(r, d)
                pre: loc(r) == d
                { }

                /// `d` is next to where `r` is.
                m2_navigate(r: Robot, d: Dock) for navigate(r, d)
                pre: loc(r) != d && loc(r) != nil && adjacent(loc(r), d)
                {
                    move_to(r, loc(r), d)
                }

                /// Go through `via`, then on.
                // Both branches of `m_both` may choose the same robot (or pile, or dock on the
                // way): the race the check names is real, and left as the slides write it; IRT
                // plans the branches' interleaving, and acting retries the one that loses.
                #[allow(race_between_concurrent_branches)]
                m3_navigate(r: Robot, via: Dock, d: Dock) for navigate(r, d)
                pre: loc(r) != d && via != d && loc(r) != nil && adjacent(loc(r), via)
                {
                    move_to(r, loc(r), via);
                    navigate(r, d)
                }
            }
        }
    };
}

docks! {
    /// The slides' objects: robots r1 (and r2, for the IRT example), containers c1–c3, piles
    /// p1–p3, docks d1–d3.
    slides {
        /// Robots.
        type Robot = { r1, r2 };
        /// Containers.
        type Container = { c1, c2, c3 };
        /// Piles.
        type Pile = { p1, p2, p3 };
        /// Loading docks.
        type Dock = { d1, d2, d3 };
    }
}

docks! {
    /// Counted objects for generated problems: up to 3 robots, 48 containers, 12 piles and
    /// 6 docks.
    large {
        /// Robots.
        type Robot = 3;
        /// Containers.
        type Container = 48;
        /// Piles.
        type Pile = 12;
        /// Loading docks.
        type Dock = 6;
    }
}
