//! Fetch with unreliable sensing: the slides' fetch, where a robot searches the locations for a
//! container it has not seen, with two ways of looking. The camera (`look`, cost 1) gives no
//! answer one time in four; the laser (`scan`, cost 3) always does. A look that fails fails its
//! method, and `Retry` scans; as the authors count efficiency, that failure costs 20. SeRPE's
//! deterministic model and first-applicable take the camera; UPOM samples its failures.
//!
//! What a look shows is not in any model: the actor does not know where the container is.
//! [`sense`] is what a rollout imagines it shows, drawn as the authors' simulator draws it when
//! it plans: a container not yet seen is at each location not yet looked at alike.

#[cfg(feature = "std")]
pub mod sim;

/// The domain.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots.
        type Robot = { r1 };
        /// The containers.
        type Container = { c1 };
        /// The locations.
        type Location = { l1, l2, l3, l4 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
        /// What robot `r` holds.
        load(r: Robot) -> Option<Container> = nil;
        /// Where container `c` is: at a location, on a robot, or not known.
        pos(c: Container) -> Location | Robot | unknown = unknown;
        /// Whether location `l` has been looked at.
        view(l: Location) -> bool = false;
    }

    action! {
        /// `r` moves from `from` to `to`.
        move_to(r: Robot, from: Location, to: Location) cost 2
        pre: loc(r) == from
        eff { loc(r) = to; }

        /// The camera looks at `l`; one time in four it gives no answer.
        look(l: Location)
        senses: pos
        eff 0.75 { view(l) = true; } | 0.25 fail

        /// The laser scans `l`: slow and sure.
        scan(l: Location) cost 3
        senses: pos
        eff { view(l) = true; }

        /// `r` takes `c` at `l`.
        take(r: Robot, c: Container, l: Location)
        pre: loc(r) == l && pos(c) == l && load(r) == nil
        eff { pos(c) = r; load(r) = c; }
    }

    task! {
        /// Fetch container `c`.
        fetch(r: Robot, c: Container);
        /// Find container `c` and take it.
        search(r: Robot, c: Container);
        /// Find out what is at `l`.
        sense(l: Location);
    }

    method! {
        /// Where `c` is known: go there and take it.
        m_fetch(r: Robot, c: Container, l: Location) for fetch(r, c)
        pre: pos(c) == l && load(r) == nil
        {
            if loc(r) != l { move_to(r, loc(r), l) }
            take(r, c, l)
        }

        /// Where `c` is not known: search.
        m_fetch_search(r: Robot, c: Container) for fetch(r, c)
        pre: pos(c) == unknown
        {
            search(r, c)
        }

        /// Go to `l`, not looked at yet, and look; take `c` there, or search on.
        m_search(r: Robot, c: Container, l: Location) for search(r, c)
        pre: pos(c) == unknown && view(l) == false
        {
            if loc(r) != l { move_to(r, loc(r), l) }
            sense(l);
            if pos(c) == l {
                take(r, c, l)
            } else {
                search(r, c)
            }
        }

        /// With the camera.
        m_look(l: Location) for sense(l) {
            look(l)
        }

        /// With the laser.
        m_scan(l: Location) for sense(l) {
            scan(l)
        }
    }
}

pub use model::*;

/// What a rollout imagines a successful look or scan of `l` shows: each container not seen
/// yet is at `l` with one chance in the number of locations not looked at before it (the
/// authors' `SenseObjects`, which spreads an unseen object evenly over the unseen locations).
pub fn sense(
    command: &Command,
    imagined: &mut rae_core::plan::Imagined<'_, Domain>,
    rng: &mut rae_core::plan::Rng,
) {
    let (Command::Look { l } | Command::Scan { l }) = *command else {
        return;
    };
    let s = imagined.state();
    // The model has set view(l) already: l counts among the unseen it was drawn from.
    let unseen = 1 + Location::iter()
        .filter(|&k| s.view(k) == Some(false))
        .count() as u32;
    for c in Container::iter() {
        if imagined.state().pos(c) == Some(UNKNOWN) && rng.below(unseen) == 0 {
            let _ = imagined.apply(&Fact::Pos { c, value: l });
        }
    }
}
