//! Docks with a fast lane that slips: a robot delivers containers between docks, either along
//! the fast lane (`move_to`, cost 1, fails one time in three) or by crawling (`crawl`, cost 3,
//! sure). A slip with a container aboard loses the container, so the task fails with no method
//! left; a slip with empty hands only costs a retry. The methods try the fast lane first, as
//! SeRPE's deterministic model (the success outcome) would too; UPOM samples the slips.

#[cfg(feature = "std")]
pub mod sim;

/// The domain.
#[rae_macros::domain]
pub mod model {
    state! {
        /// The robots.
        type Robot = { r1 };
        /// The containers.
        type Container = { c1, c2, c3 };
        /// The docks.
        type Dock = { d1, d2, d3, d4 };
        /// Where robot `r` is.
        loc(r: Robot) -> Option<Dock> = nil;
        /// What robot `r` carries.
        cargo(r: Robot) -> Option<Container> = nil;
        /// Where container `c` is: at a dock, on a robot, or lost (nil).
        pos(c: Container) -> Dock | Robot | nil = nil;
    }

    action! {
        /// `r` takes `c` at dock `d`.
        load(r: Robot, c: Container, d: Dock)
        pre: loc(r) == d && pos(c) == d && cargo(r) == nil
        eff { pos(c) = r; cargo(r) = c; }

        /// `r` puts `c` down at dock `d`.
        unload(r: Robot, c: Container, d: Dock)
        pre: loc(r) == d && pos(c) == r
        eff { pos(c) = d; cargo(r) = nil; }

        /// `r` takes the fast lane from `from` to `to`; it slips one time in three.
        move_to(r: Robot, from: Dock, to: Dock)
        pre: loc(r) == from
        eff 0.66 { loc(r) = to; } | 0.34 fail

        /// `r` crawls from `from` to `to`: slow and sure.
        crawl(r: Robot, from: Dock, to: Dock) cost 3
        pre: loc(r) == from
        eff { loc(r) = to; }
    }

    task! {
        /// Bring container `c` to dock `d`.
        deliver(c: Container, d: Dock);
        /// Take robot `r` to dock `d`.
        navigate(r: Robot, d: Dock);
    }

    method! {
        /// Fetch `c` from dock `e` and bring it to `d`.
        m_deliver(r: Robot, c: Container, d: Dock, e: Dock) for deliver(c, d)
        pre: pos(c) == e && cargo(r) == nil
        {
            navigate(r, e);
            load(r, c, e);
            navigate(r, d);
            unload(r, c, d)
        }

        /// `r` holds `c` already: bring it to `d`.
        m_deliver_held(r: Robot, c: Container, d: Dock) for deliver(c, d)
        pre: pos(c) == r
        {
            navigate(r, d);
            unload(r, c, d)
        }

        /// `r` is there.
        m_here(r: Robot, d: Dock) for navigate(r, d)
        pre: loc(r) == d
        { }

        /// The fast lane.
        m_fast(r: Robot, d: Dock) for navigate(r, d)
        pre: loc(r) != d
        {
            move_to(r, loc(r), d)
        }

        /// Crawl.
        m_slow(r: Robot, d: Dock) for navigate(r, d)
        pre: loc(r) != d
        {
            crawl(r, loc(r), d)
        }
    }
}

pub use model::*;
