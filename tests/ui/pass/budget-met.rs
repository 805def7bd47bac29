//! Work and memory figures, and a budget that they meet exactly.

#[rae_macros::domain(max_resume_ops = 8, max_instances = 4, max_state_bytes = 2)]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Locations.
        type Location = { l1, l2, l3 };
        /// Where robot `r` is.
        loc(r: Robot) -> Location = l1;
    }
    action! {
        /// Move `r` to `l`.
        move_to(r: Robot, l: Location);
    }
    task! {
        /// Get `r` going.
        go(r: Robot);
    }
    method! {
        /// Anywhere else: three instances (`l` is free), three operations (a command, `r`, `l`).
        m_go(r: Robot, l: Location) for go(r)
        pre: loc(r) != l
        {
            move_to(r, l)
        }
        /// One instance; the test and the longer branch make 8 operations.
        m_stay(r: Robot) for go(r) {
            if loc(r) == l1 {
                move_to(r, l2)
            }
        }
    }
}

use rae_core::Domain as _;

fn main() {
    assert_eq!(d::Domain::MAX_RESUME_OPS, 8);
    assert_eq!(d::Domain::MAX_INSTANCES, 4);
    assert_eq!(d::Domain::STATE_BYTES, ::core::mem::size_of::<d::State>());
    assert_eq!(d::Domain::STATE_BYTES, 2);
}
