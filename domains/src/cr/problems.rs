//! The authors' chargeable-robot problems as they are, and their world.
//!
//! `domains/data/cr.txt` holds their 123 problems (`domains/fetch/problems/auto` in
//! `patras91/rae_release`), written by `scripts/cr/convert.py` from their files, one block per
//! problem (the script's comment says the format); [`all`] reads it. A problem builds the
//! actor's state ([`Problem::state`]: the map's distances and the durations given, the robots,
//! the charger and what is known of the object), the true world ([`Problem::world`]: what
//! `perceive` finds where, failures drawn from a seed with their chances) and the tasks with the
//! ticks they arrive at ([`Problem::tasks`]).

use super::model::*;
use rae_core::acting::sim::World;
use rae_core::plan::Rng;
use rae_core::{Domain as _, Reason};

/// The converted problems, as shipped.
pub const DATA: &str = include_str!("../../data/cr.txt");

/// Where an item starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// At a location (0-based: their location `k` is index `k - 1`).
    At(usize),
    /// Held by a robot.
    On(Obj),
    /// Not known to the actor.
    Unknown,
}

/// One robot as a problem places it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RobotAt {
    /// The robot.
    pub robot: Obj,
    /// Its location (0-based).
    pub at: usize,
    /// Its charge.
    pub battery: u8,
}

/// One of their problems.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Its number in their files (`problemN_fetch.py`).
    pub number: u32,
    /// How many locations.
    pub locations: usize,
    /// The map's edges (0-based), each once.
    pub edges: Vec<(usize, usize)>,
    /// The robots.
    pub robots: Vec<RobotAt>,
    /// Where the charger starts.
    pub charger: Place,
    /// What the actor knows of where the object is.
    pub object: Place,
    /// Where the objects really are (what `perceive` finds): location, object.
    pub containers: Vec<(usize, Obj)>,
    /// Each command kind's duration, its cost.
    pub durations: Vec<(Obj, u8)>,
    /// The tasks and events, with the ticks they arrive at.
    pub tasks: Vec<(u32, Task)>,
}

/// Why a problem's text did not read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The line (1-based).
    pub line: usize,
    /// What was wrong.
    pub what: String,
}

impl core::fmt::Display for ParseError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "line {}: {}", self.line, self.what)
    }
}

/// Every problem of [`DATA`], in the order of their numbers.
pub fn all() -> Vec<Problem> {
    parse(DATA).expect("domains/data/cr.txt is written by scripts/cr/convert.py")
}

/// Their problem `number`, if it is one of [`DATA`].
pub fn get(number: u32) -> Option<Problem> {
    all().into_iter().find(|p| p.number == number)
}

/// Reads problems in the format `scripts/cr/convert.py` writes.
pub fn parse(text: &str) -> Result<Vec<Problem>, ParseError> {
    let mut out = Vec::new();
    let mut current: Option<Problem> = None;
    for (k, line) in text.lines().enumerate() {
        let err = |what: &str| ParseError {
            line: k + 1,
            what: format!("{what}: `{line}`"),
        };
        let words: Vec<&str> = line.split_whitespace().collect();
        match words[..] {
            [] => {}
            [w, ..] if w.starts_with('#') => {}
            ["problem", ..] => {
                let number = words.get(1).and_then(|w| w.parse().ok());
                current = Some(Problem {
                    number: number.ok_or_else(|| err("a problem's number"))?,
                    locations: 0,
                    edges: Vec::new(),
                    robots: Vec::new(),
                    charger: Place::Unknown,
                    object: Place::Unknown,
                    containers: Vec::new(),
                    durations: Vec::new(),
                    tasks: Vec::new(),
                });
            }
            ["end"] => out.push(current.take().ok_or_else(|| err("outside a problem"))?),
            _ => {
                let p = current.as_mut().ok_or_else(|| err("outside a problem"))?;
                read_line(p, &words).map_err(err)?;
            }
        }
    }
    out.sort_by_key(|p| p.number);
    Ok(out)
}

/// Their location `w` (1-based) of a problem with `n` locations, as an index of ours.
fn location(n: usize, w: &str) -> Option<usize> {
    let k: usize = w.parse().ok()?;
    (1..=n).contains(&k).then(|| k - 1)
}

fn robot(w: &str) -> Option<Obj> {
    match w {
        "r1" => Some(R1),
        "r2" => Some(R2),
        _ => None,
    }
}

/// Where an item is: `at` a location, `on` a robot, or `unknown`.
fn place(n: usize, how: &str, w: &str) -> Option<Place> {
    match (how, w) {
        (_, "unknown") => Some(Place::Unknown),
        ("at", w) => location(n, w).map(Place::At),
        ("on", w) => robot(w).map(Place::On),
        _ => None,
    }
}

/// One line of a problem's block, read into `p`; what it failed to read.
fn read_line(p: &mut Problem, words: &[&str]) -> Result<(), &'static str> {
    let n = p.locations;
    let location = |w: &str| location(n, w);
    match words[..] {
        ["locations", ref ls @ ..] => {
            // Their locations are 1 to n, listed in order: `exists` takes them so.
            let ok = ls
                .iter()
                .enumerate()
                .all(|(i, w)| *w == (i + 1).to_string());
            if !ok || ls.len() > Location::COUNT {
                return Err("locations 1 to n, n at most 10");
            }
            p.locations = ls.len();
        }
        ["edge", a, b] => p.edges.push(location(a).zip(location(b)).ok_or("an edge")?),
        ["robot", r, "at", l, "charge", c, "load", "nil"] => {
            p.robots.push(RobotAt {
                robot: robot(r).ok_or("a robot")?,
                at: location(l).ok_or("a robot's location")?,
                battery: c.parse().ok().filter(|c| *c <= 4).ok_or("a charge")?,
            });
        }
        ["charger", how, w] => p.charger = place(n, how, w).ok_or("a place")?,
        ["object", "o1", how, w] => p.object = place(n, how, w).ok_or("a place")?,
        ["container", l, "o1"] => p.containers.push((location(l).ok_or("a container")?, O1)),
        ["cost", c, v] => {
            if let Some(duration) = duration(c, v)? {
                p.durations.push(duration);
            }
        }
        ["task", t, "fetch", r, "o1"] => {
            let r = robot(r).ok_or("a robot")?;
            let t = t.parse().map_err(|_| "a tick")?;
            p.tasks.push((t, Task::Fetch { r, o: O1 }));
        }
        ["task", t, "emergency", r, l, i] => {
            let r = robot(r).ok_or("a robot")?;
            let l = location(l).and_then(Location::nth).ok_or("a location")?;
            let i: u8 = i.parse().ok().filter(|i| *i <= 9).ok_or("an id")?;
            let t = t.parse().map_err(|_| "a tick")?;
            p.tasks.push((t, Task::Emergency { r, l, i }));
        }
        _ => return Err("not a line of the format"),
    }
    Ok(())
}

/// A `cost` line: command `c`'s kind and its duration `v`, or none for their command that
/// none of ours is.
fn duration(c: &str, v: &str) -> Result<Option<(Obj, u8)>, &'static str> {
    let kind = match c {
        "put" => K_PUT,
        "take" => K_TAKE,
        "perceive" => K_PERCEIVE,
        "charge" => K_CHARGE,
        "move" => K_MOVE,
        "moveToEmergency" => K_MOVE_TO_EMERGENCY,
        "addressEmergency" => K_ADDRESS_EMERGENCY,
        "wait" => K_WAIT,
        // No command of theirs takes this duration.
        "moveCharger" => return Ok(None),
        _ => return Err("a command's duration"),
    };
    let v: u8 = v
        .parse()
        .ok()
        .filter(|v| (1..=20).contains(v))
        .ok_or("a duration")?;
    Ok(Some((kind, v)))
}

impl Problem {
    /// The fewest edges between every two locations (their `GETDISTANCE`): breadth first from
    /// each; a location out of reach is 9 away, past every path of ten locations.
    pub fn distances(&self) -> Vec<Vec<u8>> {
        let n = self.locations;
        let mut d = vec![vec![9u8; n]; n];
        for (from, row) in d.iter_mut().enumerate() {
            row[from] = 0;
            let mut queue = std::collections::VecDeque::from([from]);
            while let Some(a) = queue.pop_front() {
                for &(x, y) in &self.edges {
                    for (p, q) in [(x, y), (y, x)] {
                        if p == a && row[q] == 9 && q != from {
                            row[q] = row[a] + 1;
                            queue.push_back(q);
                        }
                    }
                }
            }
        }
        d
    }

    /// The actor's state at the start: the map and the durations given, the robots placed,
    /// the charger where it is, the object where it is known to be.
    pub fn state(&self) -> State {
        let at = |k: usize| Location::nth(k).unwrap_or(Obj::NIL);
        let mut given = Vec::new();
        for (a, row) in self.distances().iter().enumerate() {
            for (b, &v) in row.iter().enumerate() {
                given.push(Given::Dist {
                    a: at(a),
                    b: at(b),
                    value: i32::from(v),
                });
            }
        }
        for &(k, v) in &self.durations {
            given.push(Given::Duration {
                k,
                value: i32::from(v),
            });
        }
        let counts = Counts {
            location: self.locations,
        };
        let mut s = State::build(counts, &given).expect("a problem that read builds");
        let mut set = |f: Fact| {
            let _ = s.apply(&f);
        };
        // A robot the problem does not name stands at the first location, out of the way.
        for r in Robot::iter() {
            set(Fact::Loc { r, value: at(0) });
        }
        for r in &self.robots {
            set(Fact::Loc {
                r: r.robot,
                value: at(r.at),
            });
            set(Fact::Battery {
                r: r.robot,
                value: i32::from(r.battery),
            });
        }
        for (i, place) in [(C1, self.charger), (O1, self.object)] {
            match place {
                Place::At(l) => set(Fact::Pos { i, value: at(l) }),
                Place::On(r) => {
                    set(Fact::Pos { i, value: r });
                    set(Fact::Load { r, value: i });
                }
                Place::Unknown => {}
            }
        }
        s
    }

    /// The true world, its failures drawn from `seed`.
    pub fn world(&self, seed: u64) -> CrWorld {
        CrWorld {
            truth: self.state(),
            containers: self
                .containers
                .iter()
                .map(|&(l, o)| (Location::nth(l).unwrap_or(Obj::NIL), o))
                .collect(),
            rng: Rng::new(seed),
            durations: false,
        }
    }

    /// The tasks and events with their ticks.
    pub fn tasks(&self) -> Vec<(u32, Task)> {
        self.tasks.clone()
    }
}

/// The true world of a problem: their commands' semantics, with their chances.
#[derive(Clone, Debug)]
pub struct CrWorld {
    /// The true state.
    pub truth: State,
    /// Where the objects are, which `perceive` shows.
    pub containers: Vec<(Obj, Obj)>,
    rng: Rng,
    /// Whether a command lasts as many ticks as it costs (their `DURATION.COUNTER`), as their
    /// command threads run while the stacks go on; else each lasts one tick.
    pub durations: bool,
}

impl CrWorld {
    fn set(&mut self, fact: Fact, observe: &mut dyn FnMut(Fact)) {
        if self.truth.apply(&fact).is_ok() {
            observe(fact);
        }
    }

    /// What their commands do when they fail: a move short of charge empties the battery; a
    /// failed emergency move ends the emergency.
    fn failed(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) {
        let t = &self.truth;
        let short =
            |r: Obj, from: Obj, to: Obj| t.loc(r) == Some(from) && t.battery(r) < t.dist(from, to);
        let (empty, ends) = match *command {
            Command::MoveOn { r, from, to } if t.emergency_handling(r) == Some(false) => {
                (short(r, from, to).then_some(r), None)
            }
            Command::MoveToEmergency { r, from, to } => (short(r, from, to).then_some(r), Some(r)),
            Command::AddressEmergency { r, .. } => (None, Some(r)),
            _ => (None, None),
        };
        if let Some(r) = empty {
            self.set(Fact::Battery { r, value: 0 }, observe);
        }
        if let Some(r) = ends {
            self.set(Fact::EmergencyHandling { r, value: false }, observe);
        }
    }
}

impl World<Domain> for CrWorld {
    fn truth(&self) -> Option<&State> {
        Some(&self.truth)
    }

    fn duration(&self, command: &Command) -> u32 {
        if self.durations {
            u32::from(Domain::cost_in(command, &self.truth))
        } else {
            1
        }
    }

    fn finish(&mut self, command: &Command, observe: &mut dyn FnMut(Fact)) -> Result<(), Reason> {
        match *command {
            // Their `wait` returns once the emergency is over; the method's `wait_until`
            // waits for that here.
            Command::Wait { .. } => return Ok(()),
            // Looking (once) shows what is there.
            Command::Perceive { l } => {
                if self.truth.view(l) == Some(false) {
                    let found: Vec<Obj> = self
                        .containers
                        .iter()
                        .filter(|c| c.0 == l)
                        .map(|c| c.1)
                        .collect();
                    for i in found {
                        self.set(Fact::Pos { i, value: l }, observe);
                    }
                }
                self.set(Fact::View { l, value: true }, observe);
                return Ok(());
            }
            _ => {}
        }
        let result = match rae_core::acting::model::effects::<Domain>(command, &self.truth) {
            Err(_) => Err(Reason::Precondition),
            Ok(_) if self.rng.next_u16() < Domain::failure(command) => Err(Reason::Platform(1)),
            Ok(effects) => {
                for f in effects {
                    self.set(f, observe);
                }
                Ok(())
            }
        };
        if result.is_err() {
            self.failed(command, observe);
        }
        result
    }
}
