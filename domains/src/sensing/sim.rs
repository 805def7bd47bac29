//! Fetch with unreliable sensing: the true world (where the container really is, and the
//! camera's failures drawn from a seed) and seeded random problems.

use super::model::*;
use rae_core::acting::sim::World;
use rae_core::plan::Rng;
use rae_core::{Domain as _, Reason};

/// The true world: the state, and the generator the camera's failures are drawn from.
#[derive(Clone, Debug)]
pub struct SensingWorld {
    /// The true state: the container's position is known here.
    pub truth: State,
    rng: Rng,
}

/// The failure code of a look that gave no answer.
pub const NO_ANSWER: u8 = 1;

impl SensingWorld {
    /// A world in `truth` whose failures are drawn from `seed`.
    pub fn new(truth: State, seed: u64) -> Self {
        SensingWorld {
            truth,
            rng: Rng::new(seed),
        }
    }
}

impl World<Domain> for SensingWorld {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn code_name(code: u8) -> Option<&'static str> {
        (code == NO_ANSWER).then_some("no answer")
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let effects = rae_core::acting::model::effects::<Domain>(command, &self.truth)
            .map_err(|_| Reason::Precondition)?;
        if self.rng.next_u16() < Domain::failure(command) {
            return Err(Reason::Platform(NO_ANSWER));
        }
        for f in effects {
            if self.truth.apply(&f).is_ok() {
                observe(f);
            }
        }
        // Looking shows the containers that are there.
        if let Command::Look { l } | Command::Scan { l } = *command {
            for c in Container::iter().filter(|&c| self.truth.pos(c) == Some(l)) {
                observe(Fact::Pos { c, value: l });
            }
        }
        Ok(())
    }
}

/// A seeded random problem: the robot and the container at random locations, the container's
/// position unknown to the actor, and the task to fetch it. Returns the actor's state, the
/// true state and the task.
pub fn generate(seed: u64) -> (State, State, Task) {
    let mut rng = Rng::new(seed.wrapping_mul(0xA24B_AED4_963E_E407).wrapping_add(3));
    let n = Location::COUNT as u32;
    let place = |rng: &mut Rng| Location::nth(rng.below(n) as usize).unwrap_or(L1);
    let mut known = State::default();
    let _ = known.apply(&Fact::Loc {
        r: R1,
        value: place(&mut rng),
    });
    let mut truth = known.clone();
    let _ = truth.apply(&Fact::Pos {
        c: C1,
        value: place(&mut rng),
    });
    (known, truth, Task::Fetch { r: R1, c: C1 })
}
