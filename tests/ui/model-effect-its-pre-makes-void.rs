//! A model's `pre:` copied from another command: `place` requires the empty hand its effect
//! gives, so wherever it applies the effect changes nothing, and after `grasp` (which fills the
//! hand) it never applies.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Arms.
        type Arm = { left };
        /// Tubes.
        type Tube = { t1 };
        /// Spots.
        type Spot = { rack, bench };
        /// What arm `a` holds.
        holding(a: Arm) -> Tube | nil = nil;
        /// Where tube `t` is: at a spot, or in an arm.
        pos(t: Tube) -> Spot | Arm = rack;
    }
    action! {
        /// `a` grasps `t` at `p`.
        grasp(a: Arm, t: Tube, p: Spot)
        pre: holding(a) == nil && pos(t) == p
        eff { holding(a) = t; pos(t) = a; }
        /// `a` sets `t` down at `p`.
        place(a: Arm, t: Tube, p: Spot)
        pre: holding(a) == nil
        eff { holding(a) = nil; pos(t) = p; }
    }
    task! {
        /// Move `t` from `from` to `to`.
        carry(t: Tube, from: Spot, to: Spot);
    }
    method! {
        /// Grasp, place.
        #[allow(command_that_cannot_apply_here)]
        m_carry(t: Tube, from: Spot, to: Spot, a: Arm) for carry(t, from, to)
        pre: pos(t) == from
        {
            grasp(a, t, from);
            place(a, t, to)
        }
    }
}

fn main() {}
