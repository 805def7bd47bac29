//! The chargeable robot's true world (where the object really is, failures drawn from a seed)
//! and seeded random problems, after the authors' problem generator: the robot somewhere with
//! some charge, the charger at a location or held by a second robot, the object's position
//! known or not, and in some problems an emergency soon after the task.

use super::model::*;
use rae_core::acting::sim::World;
use rae_core::plan::Rng;
use rae_core::{Domain as _, Reason};

/// The true world: the state, and the generator its failures are drawn from.
#[derive(Clone, Debug)]
pub struct ChargerWorld {
    /// The true state.
    pub truth: State,
    rng: Rng,
}

impl ChargerWorld {
    /// A world in `truth` whose failures are drawn from `seed`.
    pub fn new(truth: State, seed: u64) -> Self {
        ChargerWorld {
            truth,
            rng: Rng::new(seed),
        }
    }

    fn set(&mut self, fact: Fact, observe: &mut dyn FnMut(Fact)) {
        if self.truth.apply(&fact).is_ok() {
            observe(fact);
        }
    }
}

impl World<Domain> for ChargerWorld {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let failed = match rae_core::acting::model::effects::<Domain>(command, &self.truth) {
            Err(_) => Err(Reason::Precondition),
            Ok(_) if self.rng.next_u16() < Domain::failure(command) => Err(Reason::Platform(1)),
            Ok(effects) => {
                for f in effects {
                    self.set(f, observe);
                }
                Ok(())
            }
        };
        match *command {
            // A failed emergency move or address ends the emergency, as the authors'
            // commands do, so the robot's other moves need not wait for ever.
            Command::MoveToEmergency { r, .. } | Command::AddressEmergency { r, .. }
                if failed.is_err() =>
            {
                self.set(Fact::EmergencyHandling { r, value: false }, observe)
            }
            // Looking shows the objects that are there.
            Command::Perceive { l } => {
                for i in Item::iter().filter(|&i| self.truth.pos(i) == Some(l)) {
                    observe(Fact::Pos { i, value: l });
                }
            }
            _ => {}
        }
        failed
    }
}

/// A seeded random problem: five locations on a line (a move uses its distance, at most 4);
/// `r1` at a random place with 1 to 4 units of charge; the charger at a random place, or one
/// time in three held by `r2`; the object at a random place, known to the actor one time in
/// two; one time in three, an emergency for `r1` a few ticks after the task. Returns the
/// actor's state, the true state, and the task and event with their ticks.
pub fn generate(seed: u64) -> (State, State, Vec<(u32, Task)>) {
    let mut rng = Rng::new(seed.wrapping_mul(0xD134_2543_DE82_EF95).wrapping_add(7));
    let n = Location::COUNT;
    let at = |k: usize| Location::nth(k).unwrap_or(L1);
    // The problem's map: the locations on a line, a move costing the steps along it.
    let line = [(0, 1), (1, 2), (2, 3), (3, 4)];
    let mut s = State::build(Counts {}, &super::map(&line))
        .expect("the line map gives distances between the five locations, within 0..=4");
    let set = |s: &mut State, f: Fact| {
        let _ = s.apply(&f);
    };
    let place = |rng: &mut Rng| at(rng.below(n as u32) as usize);
    set(
        &mut s,
        Fact::Loc {
            r: R1,
            value: place(&mut rng),
        },
    );
    set(
        &mut s,
        Fact::Battery {
            r: R1,
            value: 1 + rng.below(4) as i32,
        },
    );
    if rng.below(3) == 0 {
        let l = place(&mut rng);
        set(&mut s, Fact::Loc { r: R2, value: l });
        set(
            &mut s,
            Fact::Pos {
                i: CHARGER,
                value: R2,
            },
        );
        set(
            &mut s,
            Fact::Load {
                r: R2,
                value: CHARGER,
            },
        );
    } else {
        set(
            &mut s,
            Fact::Pos {
                i: CHARGER,
                value: place(&mut rng),
            },
        );
    }
    let object = place(&mut rng);
    let mut truth = s.clone();
    set(
        &mut truth,
        Fact::Pos {
            i: O1,
            value: object,
        },
    );
    let known = if rng.below(2) == 0 { truth.clone() } else { s };
    let mut tasks = vec![(0, Task::Fetch { r: R1, o: O1 })];
    if rng.below(3) == 0 {
        let l = place(&mut rng);
        tasks.push((2 + rng.below(8), Task::Emergency { r: R1, l, i: 1 }));
    }
    (known, truth, tasks)
}
