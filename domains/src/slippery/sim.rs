//! The slippery docks' true world, sampling the same slips as the model (seeded), and a
//! generator of seeded random problems.

use super::model::*;
use rae_core::acting::sim::World;
use rae_core::plan::Rng;
use rae_core::{Domain as _, Reason};

/// The true world: the state, and the generator its slips are drawn from.
#[derive(Clone, Debug)]
pub struct SlipperyWorld {
    /// The true state.
    pub truth: State,
    rng: Rng,
}

/// The failure code of a slip.
pub const SLIPPED: u8 = 1;

impl SlipperyWorld {
    /// A world in `truth` whose slips are drawn from `seed`.
    pub fn new(truth: State, seed: u64) -> Self {
        SlipperyWorld {
            truth,
            rng: Rng::new(seed),
        }
    }
}

impl World<Domain> for SlipperyWorld {
    fn code_name(code: u8) -> Option<&'static str> {
        (code == SLIPPED).then_some("slipped")
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let effects = rae_core::acting::model::effects::<Domain>(command, &self.truth)
            .map_err(|_| Reason::Precondition)?;
        if self.rng.next_u16() < Domain::failure(command) {
            // A slip loses what the robot carries.
            if let Command::MoveTo { r, .. } = *command {
                if let Some(c) = self.truth.cargo(r).filter(|c| *c != Obj::NIL) {
                    for f in [
                        Fact::Pos { c, value: Obj::NIL },
                        Fact::Cargo { r, value: Obj::NIL },
                    ] {
                        if self.truth.apply(&f).is_ok() {
                            observe(f);
                        }
                    }
                }
            }
            return Err(Reason::Platform(SLIPPED));
        }
        for f in effects {
            if self.truth.apply(&f).is_ok() {
                observe(f);
            }
        }
        Ok(())
    }
}

/// A seeded random problem: the robot and the containers at random docks, and one task, to
/// bring a random container to another dock. The state is the truth and what the actor knows.
pub fn generate(seed: u64) -> (State, Task) {
    let mut rng = Rng::new(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1));
    let docks = Dock::COUNT as u32;
    let dock = |rng: &mut Rng| Dock::nth(rng.below(docks) as usize).unwrap_or(D1);
    let mut s = State::default();
    let _ = s.apply(&Fact::Loc {
        r: R1,
        value: dock(&mut rng),
    });
    for c in Container::iter() {
        let _ = s.apply(&Fact::Pos {
            c,
            value: dock(&mut rng),
        });
    }
    let c = Container::nth(rng.below(Container::COUNT as u32) as usize).unwrap_or(C1);
    let from = s.pos(c).unwrap_or(D1);
    let mut to = dock(&mut rng);
    while to == from {
        to = dock(&mut rng);
    }
    (s, Task::Deliver { c, d: to })
}
