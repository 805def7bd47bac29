//! The simulated world: the platform's side of the garden. It keeps the true state, carries
//! each command out when it ends, reports what the robot's sensors see, and fails a fill at a
//! jammed tap. And the scenarios' scripts: the tasks a run is given, at their ticks.

use crate::garden::*;
use rae::acting::sim::{Script, World};
use rae::Reason;

/// Why a command failed, in the world's own codes.
pub mod reason {
    use rae::Reason;
    /// The tap gave no water.
    pub const JAMMED: Reason = Reason::Platform(1);
    /// The can held too little to pour.
    pub const EMPTY: Reason = Reason::Platform(2);

    /// The name of failure code `code`, for the log and the trees.
    pub fn name(code: u8) -> Option<&'static str> {
        match Reason::Platform(code) {
            JAMMED => Some("tap jammed"),
            EMPTY => Some("can empty"),
            _ => None,
        }
    }
}

/// The true garden.
#[derive(Clone, Debug, PartialEq)]
pub struct Garden {
    /// The true value of every state variable.
    pub truth: State,
    /// A tap that gives no water, if any.
    pub jammed: Option<Obj>,
}

impl Garden {
    /// The garden at dawn: the robot in its shed, its can empty, no bed watered, and `jammed`
    /// giving no water.
    pub fn new(jammed: Option<Obj>) -> Self {
        Garden {
            truth: State::default(),
            jammed,
        }
    }

    /// A garden in the state the engine believes, no tap jammed: where the hostile campaign
    /// hands the engine over to the simulated garden.
    pub fn believing(xi: &State) -> Self {
        Garden {
            truth: xi.clone(),
            jammed: None,
        }
    }

    /// `fact` becomes true, and the robot's sensors see it. A fact the state cannot hold (a
    /// value out of its range) is a bug of this simulator: stop and say which, rather than let
    /// the run go on with a truth that silently stayed as it was. The panic names the line
    /// that asked for it (`track_caller`), not this one.
    #[track_caller]
    fn set(&mut self, fact: Fact, observe: &mut dyn FnMut(Fact)) {
        if let Err(e) = self.truth.apply(&fact) {
            panic!("the simulated world cannot hold {fact}: {e}");
        }
        observe(fact);
    }
}

impl World<Domain> for Garden {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn duration(&self, command: &Command) -> u32 {
        match command {
            Command::Drive { .. } => 3,
            _ => 1,
        }
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        match *command {
            Command::Drive { r, p } => self.set(Fact::At { r, value: p }, observe),
            Command::Fill { t, .. } if self.jammed == Some(t) => return Err(reason::JAMMED),
            Command::Fill { r, .. } => self.set(Fact::Can { r, value: 10 }, observe),
            Command::Pour { r, .. } if self.truth.can(r).unwrap_or(0) < 5 => {
                return Err(reason::EMPTY)
            }
            Command::Pour { r, b } => {
                let value = i32::from(self.truth.can(r).unwrap_or(0)) - 5;
                self.set(Fact::Can { r, value }, observe);
                self.set(Fact::Watered { b, value: true }, observe);
            }
        }
        Ok(())
    }

    fn code_name(code: u8) -> Option<&'static str> {
        reason::name(code)
    }

    fn exogenous(&mut self, fact: &Fact) {
        // Rain on the roses: the true garden changes too, not only what the robot is told.
        let _ = self.truth.apply(fact);
    }
}

/// The morning round: the roses at tick 0, the herbs at tick 20, when the can still holds
/// enough for them.
pub const MORNING: [(u32, Task); 2] = [
    (0, Task::Water { r: ROVER, b: ROSES }),
    (20, Task::Water { r: ROVER, b: HERBS }),
];

/// The script of the morning round.
pub fn morning() -> Script<'static, Domain> {
    Script::tasks(&MORNING)
}
