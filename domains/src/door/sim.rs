//! The door domain's simulated world: doors that crack when unlatched the right way, open when
//! thrown, and may fail to crack, stick, or be opened by someone else. The robot learns a
//! door's status only while it monitors that door.

use super::model::*;
use rae_core::acting::sim::{Script, World};
use rae_core::Reason;

/// Command failures the world gives: why a command failed.
pub mod reason {
    use rae_core::Reason;
    /// The door would not move.
    pub const STUCK: Reason = Reason::Platform(1);

    /// The name of the world's failure code `code`, for logs and trees.
    pub fn name(code: u8) -> Option<&'static str> {
        match Reason::Platform(code) {
            STUCK => Some("door stuck"),
            _ => None,
        }
    }
}

/// What can go wrong with a door.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Quirks {
    /// Its latch never releases: it never cracks.
    pub no_crack: bool,
    /// It cracks, then sticks: throwing it wide fails.
    pub sticks: bool,
}

/// The true world of the door domain.
#[derive(Clone, Debug, PartialEq)]
pub struct DoorWorld {
    /// The true state (door statuses are closed, cracked or open).
    pub truth: State,
    latched: [bool; 4],
    monitoring: Option<Obj>,
    engaged: Option<Obj>,
    quirks: [Quirks; 4],
}

impl DoorWorld {
    /// Closed, latched doors (sliding doors have no latch), with `quirks` for door `quirks.0`.
    pub fn new(quirks: Option<(Obj, Quirks)>) -> Self {
        let mut truth = State::default();
        for d in Door::iter() {
            let _ = truth.apply(&Fact::DoorStatus { d, value: CLOSED });
        }
        let mut q = [Quirks::default(); 4];
        if let Some((d, x)) = quirks {
            if let Some(i) = Door::index(d) {
                q[i] = x;
            }
        }
        DoorWorld {
            truth,
            latched: Door::iter()
                .map(|d| !slides(d))
                .collect::<Vec<_>>()
                .try_into()
                .unwrap_or([true; 4]),
            monitoring: None,
            engaged: None,
            quirks: q,
        }
    }

    fn door_of(o: Obj) -> Option<Obj> {
        Door::iter().find(|d| handle(*d, o))
    }

    fn set_status(&mut self, d: Obj, value: Obj, observe: &mut dyn FnMut(Fact)) {
        let fact = Fact::DoorStatus { d, value };
        let _ = self.truth.apply(&fact);
        if self.monitoring == Some(d) {
            observe(fact);
        }
    }
}

impl World<Domain> for DoorWorld {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn code_name(code: u8) -> Option<&'static str> {
        reason::name(code)
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let engaged = self.engaged;
        let status = |w: &Self, d: Obj| w.truth.door_status(d).unwrap_or(UNKNOWN);
        let quirks = |d: Obj| Door::index(d).map(|i| self.quirks[i]).unwrap_or_default();
        match *command {
            Command::MoveClose { r, o } => {
                let f = Fact::Reachable { r, o, value: true };
                let _ = self.truth.apply(&f);
                observe(f);
            }
            Command::Grasp { o, .. } => self.engaged = Self::door_of(o),
            Command::Ungrasp { .. } => self.engaged = None,
            Command::Turn { o, alpha, .. } => {
                if let Some(d) = Self::door_of(o) {
                    let right_way = (alpha < 0) == turns_left(d);
                    if right_way && !quirks(d).no_crack {
                        if let Some(i) = Door::index(d) {
                            self.latched[i] = false;
                        }
                    }
                }
            }
            Command::Pull { dist, .. } | Command::Push { dist, .. } => {
                let pulling = matches!(command, Command::Pull { .. });
                if let Some(d) = engaged {
                    let free = Door::index(d).is_some_and(|i| !self.latched[i]);
                    // A hinged door moves the way it opens; a sliding one when pulled aside.
                    let moves = if slides(d) {
                        pulling
                    } else {
                        pulling == toward_side(HALL, d)
                    };
                    if free && moves {
                        let s = status(self, d);
                        if s == CLOSED {
                            self.set_status(d, CRACKED, observe);
                        } else if s == CRACKED && slides(d) && dist >= 50 {
                            self.set_status(d, OPEN, observe);
                        }
                    }
                }
            }
            Command::MoveBy { .. } => {
                if let Some(d) = engaged {
                    if status(self, d) == CRACKED {
                        if quirks(d).sticks {
                            return Err(reason::STUCK);
                        }
                        self.set_status(d, OPEN, observe);
                    }
                }
            }
            Command::MonitorStatus { d, .. } => {
                self.monitoring = Some(d);
                observe(Fact::DoorStatus {
                    d,
                    value: status(self, d),
                });
            }
            Command::EndMonitorStatus { .. } => self.monitoring = None,
        }
        Ok(())
    }

    fn exogenous(&mut self, fact: &Fact) {
        let _ = self.truth.apply(fact);
        if let Fact::DoorStatus { d, .. } = *fact {
            if let Some(i) = Door::index(d) {
                self.latched[i] = false;
            }
        }
    }
}

/// A scripted run: open one door.
pub struct Scenario {
    /// A short name, for the command line.
    pub name: &'static str,
    /// What the scenario shows.
    pub about: &'static str,
    /// The door to open.
    pub door: Obj,
    /// What goes wrong with it.
    pub quirks: Quirks,
    /// Exogenous facts the actor is told, with their tick.
    pub told: &'static [(u32, Fact)],
}

/// The task each scenario gives, one per door.
const TASKS: [[(u32, Task); 1]; 4] = [
    [(
        0,
        Task::Opendoor {
            r: R1,
            d: TOWARD_LEFT,
        },
    )],
    [(
        0,
        Task::Opendoor {
            r: R1,
            d: TOWARD_RIGHT,
        },
    )],
    [(0, Task::Opendoor { r: R1, d: AWAY })],
    [(0, Task::Opendoor { r: R1, d: SLIDING })],
];

impl Scenario {
    /// The true world at the start.
    pub fn world(&self) -> DoorWorld {
        DoorWorld::new(Some((self.door, self.quirks)))
    }

    /// The script the simulator plays.
    pub fn script(&self) -> Script<'static, Domain> {
        let k = Door::index(self.door).unwrap_or(0);
        Script {
            facts: self.told,
            ..Script::tasks(&TASKS[k])
        }
    }
}

const fn plain(name: &'static str, about: &'static str, door: Obj) -> Scenario {
    Scenario {
        name,
        about,
        door,
        quirks: Quirks {
            no_crack: false,
            sticks: false,
        },
        told: &[],
    }
}

/// Every scenario, in the order the host runs them.
pub const SCENARIOS: &[Scenario] = &[
    plain(
        "toward-left",
        "the slides' door: hinged toward the robot, latch turning left",
        TOWARD_LEFT,
    ),
    plain(
        "toward-right",
        "hinged toward the robot, latch turning right",
        TOWARD_RIGHT,
    ),
    plain(
        "away",
        "hinged away from the robot: turn, push, follow it",
        AWAY,
    ),
    plain(
        "sliding",
        "a sliding door: no latch, slide it ajar, then all the way",
        SLIDING,
    ),
    Scenario {
        name: "no-crack",
        about: "the latch never releases: unlatch fails, and nothing else applies",
        door: TOWARD_LEFT,
        quirks: Quirks {
            no_crack: true,
            sticks: false,
        },
        told: &[],
    },
    Scenario {
        name: "sticks",
        about: "the door cracks, then sticks: throwing it wide fails",
        door: TOWARD_RIGHT,
        quirks: Quirks {
            no_crack: false,
            sticks: true,
        },
        told: &[],
    },
    Scenario {
        name: "opened-by-someone",
        about: "the latch never releases, but someone opens the door: Retry finds it open",
        door: TOWARD_LEFT,
        quirks: Quirks {
            no_crack: true,
            sticks: false,
        },
        told: &[(
            5,
            Fact::DoorStatus {
                d: TOWARD_LEFT,
                value: OPEN,
            },
        )],
    },
];
