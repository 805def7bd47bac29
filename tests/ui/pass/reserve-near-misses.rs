//! What `reserves:` takes: a free parameter, a bound one, a named object, several at once,
//! and a subtask reserving what its parent reserved.

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1, r2 };
        /// Places.
        type Place = { dock, yard };
        /// The one charger.
        type Charger = { charger };
        /// Where robot `r` is.
        loc(r: Robot) -> Place | unknown = unknown;
    }
    action! {
        /// `r` goes to `l`.
        go(r: Robot, l: Place);
        /// `r` charges.
        plug(r: Robot);
    }
    task! {
        /// Get some robot to `l`.
        send(l: Place);
        /// Charge `r`.
        charge(r: Robot);
    }
    method! {
        /// A free robot, and the place, go; then it charges.
        m_send(r: Robot, l: Place) for send(l) reserves: r, l pre: loc(r) != l {
            go(r, l);
            charge(r)
        }
        /// The charger and the robot (its parent's) are held while it charges.
        m_charge(r: Robot) for charge(r) reserves: charger, r {
            plug(r)
        }
    }
}

fn main() {
    use rae_core::Domain as _;
    assert!(d::Domain::RESERVES);
    let m = rae_core::Instances::<d::Domain>::new(
        &d::Task::Send { l: d::YARD },
        &d::State::default(),
    )
    .next()
    .unwrap();
    let held: Vec<u16> = d::Domain::reserved(&m).iter().collect();
    assert_eq!(held, [u16::from(d::R1.0), u16::from(d::YARD.0)]);
}
