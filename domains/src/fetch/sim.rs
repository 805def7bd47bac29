//! The fetch domain's simulated world and its scripted scenarios.
//!
//! The world keeps the *true* state apart from the actor's ξ: the actor starts not knowing where
//! containers are, and learns it only from what `perceive` reports.

use super::model::*;
use rae_core::acting::sim::{Fault, Script, World};
use rae_core::Reason;

/// Command results the world can give: why a command failed.
pub mod reason {
    use rae_core::Reason;
    /// The object was not where the command expected it.
    pub const NOT_THERE: Reason = Reason::Platform(1);
    /// The robot's hand was not in the state the command needs.
    pub const HAND: Reason = Reason::Platform(2);
    /// A scripted fault: a sensor that fails (the slides' `perceive(loc1)`).
    pub const FAULT: Reason = Reason::Platform(9);

    /// The name of the world's failure code `code`, for logs and trees.
    pub fn name(code: u8) -> Option<&'static str> {
        match Reason::Platform(code) {
            NOT_THERE => Some("object not there"),
            HAND => Some("hand not ready"),
            FAULT => Some("sensor fault"),
            _ => None,
        }
    }
}

/// The true world of the fetch domain.
#[derive(Clone, Debug, PartialEq)]
pub struct FetchWorld {
    /// The true value of every state variable.
    pub truth: State,
}

impl FetchWorld {
    /// A world where robots start at their default location and each container of `at` is at
    /// its location.
    pub fn new(at: &[(Obj, Obj)]) -> Self {
        let mut truth = State::default();
        for (c, l) in at {
            let _ = truth.apply(&Fact::Pos { c: *c, value: *l });
        }
        FetchWorld { truth }
    }

    fn set(&mut self, fact: Fact, observe: &mut dyn FnMut(Fact)) {
        if self.truth.apply(&fact).is_ok() {
            observe(fact);
        }
    }
}

impl World<Domain> for FetchWorld {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn code_name(code: u8) -> Option<&'static str> {
        reason::name(code)
    }

    fn duration(&self, command: &Command) -> u32 {
        match command {
            Command::MoveTo { .. } | Command::AddressEmergency { .. } => 2,
            _ => 1,
        }
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        let t = &self.truth;
        match *command {
            Command::MoveTo { r, l } => self.set(Fact::Loc { r, value: l }, observe),
            Command::Perceive { l } => {
                self.set(Fact::View { l, value: true }, observe);
                for c in Container::iter() {
                    if self.truth.pos(c) == Some(l) {
                        observe(Fact::Pos { c, value: l });
                    }
                }
            }
            Command::Take { r, o, l } => {
                if t.loc(r) != Some(l) || t.pos(o) != Some(l) {
                    return Err(reason::NOT_THERE);
                }
                if t.load(r) != Some(Obj::NIL) {
                    return Err(reason::HAND);
                }
                self.set(Fact::Pos { c: o, value: r }, observe);
                self.set(Fact::Load { r, value: o }, observe);
            }
            Command::Put { r, o, l } => {
                if t.load(r) != Some(o) || t.loc(r) != Some(l) {
                    return Err(reason::HAND);
                }
                self.set(Fact::Pos { c: o, value: l }, observe);
                self.set(Fact::Load { r, value: Obj::NIL }, observe);
            }
            Command::AddressEmergency { .. } => {}
        }
        Ok(())
    }
}

/// A scripted run: the true world, what the actor knows at the start, and what happens when.
pub struct Scenario {
    /// A short name, for the command line.
    pub name: &'static str,
    /// What the scenario shows.
    pub about: &'static str,
    /// Where containers really are.
    pub truth: &'static [(Obj, Obj)],
    /// What the actor knows at the start, on top of the declared defaults.
    pub known: &'static [Fact],
    /// External tasks and events, with their arrival tick.
    pub tasks: &'static [(u32, Task)],
    /// Command failures.
    pub faults: &'static [Fault<Domain>],
    /// Exogenous facts the actor is told, with their tick.
    pub told: &'static [(u32, Fact)],
    /// The platform's controls (cancel, suspend, resume, deadlines), with their tick.
    pub controls: &'static [(u32, rae_core::Input<Domain>)],
}

impl Scenario {
    /// The actor's ξ at the start.
    pub fn initial_state(&self) -> State {
        let mut xi = State::default();
        for f in self.known {
            let _ = xi.apply(f);
        }
        xi
    }

    /// The true world at the start.
    pub fn world(&self) -> FetchWorld {
        FetchWorld::new(self.truth)
    }

    /// The script the simulator plays.
    pub fn script(&self) -> Script<'static, Domain> {
        Script {
            tasks: self.tasks,
            faults: self.faults,
            facts: self.told,
            controls: self.controls,
        }
    }
}

/// The slides' example: fetch(r1, c2) with c2's position unknown, and perceive(loc1) failing.
pub const SENSOR_FAILURE: Scenario = Scenario {
    name: "sensor-failure",
    about: "the slides' trace: perceive(loc1) fails, Retry finds no other method, fetch fails",
    truth: &[(C1, LOC1), (C2, LOC3), (C3, LOC4)],
    known: &[],
    tasks: &[(0, Task::Fetch { r: R1, c: C2 })],
    faults: &[Fault {
        command: Command::Perceive { l: LOC1 },
        occurrence: 1,
        reason: reason::FAULT,
    }],
    told: &[],
    controls: &[],
};

/// c2 is found at the third location searched and taken.
pub const FOUND_LATER: Scenario = Scenario {
    name: "found-later",
    about: "m-search recurses over loc1, loc2, loc3, finds c2 at loc3 and takes it",
    truth: &[(C1, LOC4), (C2, LOC3), (C3, LOC4)],
    known: &[],
    tasks: &[(0, Task::Fetch { r: R1, c: C2 })],
    faults: &[],
    told: &[],
    controls: &[],
};

/// The position is known: move there and take.
pub const KNOWN_POSITION: Scenario = Scenario {
    name: "known-position",
    about: "pos(c1) is known, so m-fetch moves to it and takes c1 without searching",
    truth: &[(C1, LOC2), (C2, LOC3), (C3, LOC4)],
    known: &[Fact::Pos { c: C1, value: LOC2 }],
    tasks: &[(0, Task::Fetch { r: R1, c: C1 })],
    faults: &[],
    told: &[],
    controls: &[],
};

/// An emergency arrives while the robot searches: two stacks progress on the agenda.
pub const EMERGENCY: Scenario = Scenario {
    name: "emergency",
    about: "emergency(loc4, 7) arrives at tick 3 during the search; both stacks progress",
    truth: &[(C1, LOC4), (C2, LOC2), (C3, LOC4)],
    known: &[],
    tasks: &[
        (0, Task::Fetch { r: R1, c: C2 }),
        (3, Task::Emergency { l: LOC4, i: 7 }),
    ],
    faults: &[],
    told: &[],
    controls: &[],
};

/// A task no method instance applies to.
pub const UNADDRESSED: Scenario = Scenario {
    name: "unaddressed",
    about: "search(r1, c1) when pos(c1) is already known: no instance applies, failed to address",
    truth: &[(C1, LOC2), (C2, LOC3), (C3, LOC4)],
    known: &[Fact::Pos { c: C1, value: LOC2 }],
    tasks: &[(0, Task::Search { r: R1, c: C1 })],
    faults: &[],
    told: &[],
    controls: &[],
};

/// The goal version: achieve(known(c2)) searches until perceive(loc2) reveals c2, which ends
/// the search at once; loc3 and loc4 are never visited.
pub const GOAL_SEARCH: Scenario = Scenario {
    name: "goal-search",
    about: "achieve(known(c2)): the search stops as soon as perceive(loc2) shows c2",
    truth: &[(C1, LOC4), (C2, LOC2), (C3, LOC4)],
    known: &[],
    tasks: &[(0, Task::FetchByGoal { r: R1, c: C2 })],
    faults: &[],
    told: &[],
    controls: &[],
};

/// The goal version, told: while the robot drives to loc1, someone reports c2 at loc4. The goal
/// holds, m-find-where stops with its move cancelled, and the robot goes to loc4.
pub const GOAL_TOLD: Scenario = Scenario {
    name: "goal-told",
    about: "an exogenous fact pos(c2) = loc4 at tick 2 ends the search early, cancelling its move",
    truth: &[(C1, LOC3), (C2, LOC4), (C3, LOC3)],
    known: &[],
    tasks: &[(0, Task::FetchByGoal { r: R1, c: C2 })],
    faults: &[],
    told: &[(2, Fact::Pos { c: C2, value: LOC4 })],
    controls: &[],
};

/// The goal version where c2 is nowhere: m-find-where ends without the goal, which fails it.
pub const GOAL_UNREACHED: Scenario = Scenario {
    name: "goal-unreached",
    about: "c2 is at no location: the search ends without the goal, Retry finds nothing, it fails",
    truth: &[(C1, LOC1), (C3, LOC2)],
    known: &[],
    tasks: &[(0, Task::FetchByGoal { r: R1, c: C2 })],
    faults: &[],
    told: &[],
    controls: &[],
};

/// Every scenario, in the order the host runs them.
pub const SCENARIOS: &[&Scenario] = &[
    &SENSOR_FAILURE,
    &FOUND_LATER,
    &KNOWN_POSITION,
    &EMERGENCY,
    &UNADDRESSED,
    &GOAL_SEARCH,
    &GOAL_TOLD,
    &GOAL_UNREACHED,
];
