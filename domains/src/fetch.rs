//! The fetch domain of the slides: fetch a container, searching for it if its position is
//! unknown, and handle emergencies.
//!
//! The methods follow the slides line for line; `move_to` and `perceive` take the arguments the
//! method bodies give them (`move_to(r, l)`, `perceive(l)`).

#[cfg(feature = "std")]
pub mod sim;

pub use model::*;

/// The declarations, compiled by `#[domain]`.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots.
        type Robot = { r1 };
        /// The containers.
        type Container = { c1, c2, c3 };
        /// The places a robot can go and a container can be.
        type Location = { loc1, loc2, loc3, loc4 };

        /// Where robot `r` is.
        loc(r: Robot) -> Location = loc1;
        /// What robot `r` carries.
        load(r: Robot) -> Option<Container> = nil;
        /// Where container `c` is: at a location, on a robot, or not known.
        pos(c: Container) -> Location | Robot | unknown = unknown;
        /// Whether the robot has looked at location `l`; once it has, every container at `l`
        /// has `pos(c) = l`.
        view(l: Location) -> bool = false;
        /// Whether robot `r` is handling an emergency.
        emergency_handling(r: Robot) -> bool = false;
    }

    action! {
        /// `r` takes object `o` at location `l`.
        take(r: Robot, o: Container, l: Location);
        /// `r` puts object `o` at location `l`.
        put(r: Robot, o: Container, l: Location);
        /// The robot perceives what objects are at location `l`: the platform reports where
        /// the containers there are, and that `l` has been looked at.
        perceive(l: Location) senses: pos, view;
        /// `r` moves to location `l`.
        move_to(r: Robot, l: Location);
        /// Do something about emergency `i` at `l`.
        address_emergency(l: Location, i: u8 in 0..=255);
    }

    task! {
        /// Fetch container `c`.
        fetch(r: Robot, c: Container);
        /// Find container `c`, then take it.
        search(r: Robot, c: Container);
    }

    task! {
        /// Fetch container `c`, through the goal of knowing where it is.
        fetch_by_goal(r: Robot, c: Container);
    }

    event! {
        /// Emergency number `i` at location `l`.
        emergency(l: Location, i: u8 in 0..=255);
    }

    goal! {
        /// Where container `c` is, is known.
        known(c: Container) = pos(c) != unknown;
    }

    method! {
        /// If you know c's location, go get it; else search.
        m_fetch(r: Robot, c: Container) for fetch(r, c) {
            if pos(c) == unknown {
                search(r, c)
            } else if loc(r) == pos(c) {
                take(r, c, pos(c))
            } else {
                move_to(r, pos(c));
                take(r, c, pos(c))
            }
        }

        /// Look at a location not seen yet; take c there, or search on.
        m_search(r: Robot, c: Container) for search(r, c)
        pre: pos(c) == unknown
        {
            if exists(|l: Location| view(l) == false) {
                move_to(r, l);
                perceive(l);
                if pos(c) == l {
                    take(r, c, l)
                } else {
                    search(r, c)
                }
            } else {
                fail
            }
        }

        /// The slides' goal version of m-fetch: achieve knowing where c is, go there, take it.
        m_fetch_by_goal(r: Robot, c: Container) for fetch_by_goal(r, c) {
            achieve(known(c));
            if loc(r) != pos(c) {
                move_to(r, pos(c))
            }
            take(r, c, pos(c))
        }

        /// Look at every location not seen yet; the goal's monitoring stops it early.
        m_find_where(r: Robot, c: Container) for known(c) {
            while exists(|l: Location| view(l) == false) {
                move_to(r, l);
                perceive(l)
            }
        }

        /// If not already handling an emergency: drop what you carry, go there, address it.
        // The slides' method, claiming `r` by hand: two emergencies chosen in one tick would
        // both take it (`reserves: r` would make the choice and the claim one step).
        #[allow(claim_written_by_hand)]
        m_emergency(r: Robot, l: Location, i: u8 in 0..=255) for emergency(l, i)
        pre: emergency_handling(r) == false
        {
            emergency_handling(r) = true;
            if load(r) != nil {
                put(r, load(r), loc(r))
            }
            move_to(r, l);
            address_emergency(l, i)
        }
    }
}
