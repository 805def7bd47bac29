//! The slippery docks' true world, sampling the same slips as the model (seeded), and a
//! generator of seeded random problems.

use super::model::*;
use rae_core::acting::sim::World;
use rae_core::plan::Rng;
use rae_core::{Domain as _, Reason};

/// The true world: the state, and where its slips come from.
#[derive(Clone, Debug)]
pub struct SlipperyWorld {
    /// The true state.
    pub truth: State,
    draws: Draws,
}

/// Where a world's slips come from.
#[derive(Clone, Debug)]
enum Draws {
    /// Drawn from a seeded generator.
    Seeded(Rng),
    /// Given in order (`true`: it slips), for enumerating every sequence of slips; past the
    /// end, nothing slips. `asked` holds the chance of each draw asked for, in 65536ths.
    Given { slips: Vec<bool>, asked: Vec<u16> },
}

/// The failure code of a slip.
pub const SLIPPED: u8 = 1;

impl SlipperyWorld {
    /// A world in `truth` whose slips are drawn from `seed`.
    pub fn new(truth: State, seed: u64) -> Self {
        SlipperyWorld {
            truth,
            draws: Draws::Seeded(Rng::new(seed)),
        }
    }

    /// A world in `truth` whose commands that may slip slip as `slips` says, in order; past
    /// its end, none slips.
    pub fn given(truth: State, slips: Vec<bool>) -> Self {
        SlipperyWorld {
            truth,
            draws: Draws::Given {
                slips,
                asked: Vec::new(),
            },
        }
    }

    /// For a world made by [`SlipperyWorld::given`]: the chance (in 65536ths) of each slip
    /// that its commands asked for, given or not.
    pub fn asked(&self) -> &[u16] {
        match &self.draws {
            Draws::Given { asked, .. } => asked,
            Draws::Seeded(_) => &[],
        }
    }

    fn slips(&mut self, command: &Command) -> bool {
        let chance = Domain::failure(command);
        match &mut self.draws {
            Draws::Seeded(rng) => rng.next_u16() < chance,
            Draws::Given { .. } if chance == 0 => false,
            Draws::Given { slips, asked } => {
                asked.push(chance);
                slips.get(asked.len() - 1).copied().unwrap_or(false)
            }
        }
    }
}

impl World<Domain> for SlipperyWorld {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn code_name(code: u8) -> Option<&'static str> {
        (code == SLIPPED).then_some("slipped")
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let effects = rae_core::acting::model::effects::<Domain>(command, &self.truth)
            .map_err(|_| Reason::Precondition)?;
        if self.slips(command) {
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
