//! The chargeable robot's true world, sampling the same failures as the model (seeded), and
//! seeded random problems.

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
}

impl World<Domain> for ChargerWorld {
    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let effects = rae_core::acting::model::effects::<Domain>(command, &self.truth)
            .map_err(|_| Reason::Precondition)?;
        if self.rng.next_u16() < Domain::failure(command) {
            return Err(Reason::Platform(1));
        }
        for f in effects {
            if self.truth.apply(&f).is_ok() {
                observe(f);
            }
        }
        Ok(())
    }
}

/// A seeded random problem: five locations on a line, its map (a move uses its distance, at
/// most 4),
/// the robot, the object, the charger and the destination at random places, the battery at a
/// random charge from 1 to 4.
pub fn generate(seed: u64) -> (State, Task) {
    let mut rng = Rng::new(seed.wrapping_mul(0xD134_2543_DE82_EF95).wrapping_add(7));
    let n = Location::COUNT;
    let at = |k: usize| Location::nth(k).unwrap_or(L1);
    // The problem's map: the locations on a line, a move costing the steps along it.
    let line = [(0, 1), (1, 2), (2, 3), (3, 4)];
    let mut s = State::build(Counts {}, &super::map(&line))
        .expect("the line map gives distances between the five locations, within 0..=4");
    let place = |rng: &mut Rng| at(rng.below(n as u32) as usize);
    let _ = s.apply(&Fact::Loc {
        r: R1,
        value: place(&mut rng),
    });
    let _ = s.apply(&Fact::Pos {
        i: O1,
        value: place(&mut rng),
    });
    let _ = s.apply(&Fact::Pos {
        i: CHARGER,
        value: place(&mut rng),
    });
    let _ = s.apply(&Fact::Battery {
        r: R1,
        value: 1 + rng.below(4) as i32,
    });
    let to = place(&mut rng);
    (
        s,
        Task::Fetch {
            r: R1,
            o: O1,
            l: to,
        },
    )
}
