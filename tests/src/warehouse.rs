//! A warehouse, as an outside user wrote one (issue 20): two robots carry three shelves
//! between four places. Its task has three object parameters and its lift command four
//! parameters, so an outcome, a deadline and a lift's trigger are longer than one classic CAN
//! frame: over CAN they go as segments ([`rae_core::wire::can`]). The world carries commands
//! out by their models.

use rae_core::acting::sim::{Fault, ModelWorld, Script};
use rae_core::{Input, Reason};
use rae_host::faults::harness::Case;
use rae_host::scenario::Scenario;

pub use warehouse::*;

/// The domain.
#[rae_macros::domain]
pub mod warehouse {
    state! {
        /// The robots.
        type Robot = { r1, r2 };
        /// The shelves.
        type Shelf = { s1, s2, s3 };
        /// Where a robot or a shelf can be.
        type Place = { dock, aisle1, aisle2, packing };

        /// Where robot `r` is.
        at(r: Robot) -> Place = dock;
        /// Where shelf `sh` stands.
        stands(sh: Shelf) -> Place = aisle1;
        /// Whether robot `r` carries a shelf.
        loaded(r: Robot) -> bool = false;
    }

    action! {
        /// `r` drives from `a` to `b`.
        drive(r: Robot, a: Place, b: Place)
        pre: at(r) == a
        eff { at(r) = b; }
        /// `r` lifts shelf `sh` at `p` by `mm` millimetres.
        lift(r: Robot, sh: Shelf, p: Place, mm: i16 in 0..=300)
        pre: at(r) == p && stands(sh) == p && !loaded(r)
        eff { loaded(r) = true; }
        /// `r` sets shelf `sh` down at `p`.
        set_down(r: Robot, sh: Shelf, p: Place)
        pre: at(r) == p && loaded(r)
        eff { loaded(r) = false; stands(sh) = p; }
    }

    task! {
        /// Bring shelf `sh` to `p` with robot `r`.
        deliver(r: Robot, sh: Shelf, p: Place);
    }

    method! {
        /// Drive to the shelf, lift it, drive it to `p`, set it down.
        m_deliver(r: Robot, sh: Shelf, p: Place) for deliver(r, sh, p)
        pre: !loaded(r)
        {
            if at(r) != stands(sh) {
                drive(r, at(r), stands(sh))
            }
            lift(r, sh, stands(sh), 120);
            if at(r) != p {
                drive(r, at(r), p)
            }
            set_down(r, sh, p)
        }
    }
}

/// The world: the true state, commands carried out by their models.
pub type World = ModelWorld<Domain>;

/// Two robots, two deliveries at once.
pub const TWO: [(u32, Task); 2] = [
    (
        0,
        Task::Deliver {
            r: R1,
            sh: S1,
            p: PACKING,
        },
    ),
    (
        2,
        Task::Deliver {
            r: R2,
            sh: S2,
            p: DOCK,
        },
    ),
];

/// One delivery whose first lift jams, so its outcome carries the world's reason.
pub const JAMMED: [(u32, Task); 1] = [(
    0,
    Task::Deliver {
        r: R1,
        sh: S3,
        p: AISLE2,
    },
)];

/// The jam: the first lift of shelf 3 fails with the world's code 1.
pub const JAM: [Fault<Domain>; 1] = [Fault {
    command: Command::Lift {
        r: R1,
        sh: S3,
        p: AISLE1,
        mm: 120,
    },
    occurrence: 1,
    reason: Reason::Platform(1),
}];

/// A delivery that misses its deadline: the deadline message is itself longer than a frame.
pub const LATE: [(u32, Input<Domain>); 1] = [(
    1,
    Input::Deadline(
        Task::Deliver {
            r: R2,
            sh: S3,
            p: PACKING,
        },
        3,
    ),
)];

/// The task of [`LATE`].
pub const LATE_TASK: [(u32, Task); 1] = [(
    0,
    Task::Deliver {
        r: R2,
        sh: S3,
        p: PACKING,
    },
)];

/// The world the engine believes: where the hostile campaign hands it over.
pub fn believing(xi: &State) -> World {
    ModelWorld::new(xi.clone())
}

/// The scenarios.
pub fn scenarios() -> Vec<Scenario<Domain, World>> {
    let world = ModelWorld::new(State::default());
    vec![
        Scenario::new(
            "two-deliveries",
            "both robots deliver a shelf",
            world.clone(),
            Script::tasks(&TWO),
        ),
        Scenario::new(
            "jammed-lift",
            "the lift jams, the delivery fails with the world's reason",
            world.clone(),
            Script {
                faults: &JAM,
                ..Script::tasks(&JAMMED)
            },
        ),
        Scenario::new(
            "late",
            "a deadline at tick 3 drops the delivery",
            world,
            Script {
                controls: &LATE,
                ..Script::tasks(&LATE_TASK)
            },
        ),
    ]
}

/// The scenarios as the fault campaign plays them.
pub fn cases() -> Vec<Case<Domain, World>> {
    scenarios()
        .iter()
        .map(|s| Case::new(s.name, s.initial_state(), s.world.clone(), s.script()))
        .collect()
}
