//! A scenario of any domain: what the actor knows at the start, the true world, and what
//! happens when (tasks at their ticks, command failures, facts told, controls). The generic
//! tools ([`crate::tools`]) take a list of them per domain; the fetch scenarios of
//! `domains::fetch::sim` become ones with `fetch` (rae-host's feature `domains`).
//!
//! A scenario is a Rust value (a `Script` of `'static` lists), or read from a TOML file a
//! user writes without Rust ([`file`]).

pub mod file;

use rae_core::acting::sim::{Script, World};
use rae_core::{Choose, Domain, Kind};

/// One scenario of domain `D` in world `W`.
pub struct Scenario<D: Domain, W> {
    /// A short name, for the command line.
    pub name: &'static str,
    /// What it shows, one line.
    pub about: &'static str,
    /// What the actor knows at the start, on top of the declared defaults; a remote engine is
    /// told them after the handshake.
    pub known: &'static [D::Fact],
    /// The true world at the start.
    pub world: W,
    /// What happens when.
    pub script: Script<'static, D>,
    /// Where its entries were written, for the messages that name one (empty for a scenario
    /// written in Rust: they name the scenario).
    pub lines: Lines,
}

/// Where a scenario's entries were written: the file, and the line of each task and told fact
/// in the script's order (tick order).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lines {
    /// The file, as it was named; empty for a scenario written in Rust.
    pub file: &'static str,
    /// The line where what the engine knows at the start is written: its first `known` fact,
    /// or the scenario's name when it has none.
    pub start: usize,
    /// The line of each fact known at the start, from 1.
    pub known: &'static [usize],
    /// Each fact of the true world's start as written (in the log's words) and its line.
    pub truth: &'static [(&'static str, usize)],
    /// The line of each of the script's tasks.
    pub tasks: &'static [usize],
    /// The line of each of the script's told facts.
    pub facts: &'static [usize],
}

/// An entry of a script, for [`Scenario::at`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entry {
    /// What the engine knows at the start, as a whole.
    Start,
    /// The fact known at the start of this number.
    Known(usize),
    /// The script's task of this number (in tick order).
    Task(usize),
    /// The script's told fact of this number.
    Fact(usize),
}

impl<D: Domain, W: World<D> + Clone> Scenario<D, W> {
    /// A scenario of `script`'s tasks and faults in `world`, the actor knowing the defaults.
    pub fn new(
        name: &'static str,
        about: &'static str,
        world: W,
        script: Script<'static, D>,
    ) -> Self {
        Scenario {
            name,
            about,
            known: &[],
            world,
            script,
            lines: Lines::default(),
        }
    }

    /// Where `entry` was written, to begin a message: `FILE:LINE: scenario `NAME``, or
    /// `scenario `NAME`` for a scenario written in Rust.
    pub fn at(&self, entry: Entry) -> String {
        let line = match entry {
            Entry::Start => Some(&self.lines.start).filter(|l| **l > 0),
            Entry::Known(i) => self.lines.known.get(i),
            Entry::Task(i) => self.lines.tasks.get(i),
            Entry::Fact(i) => self.lines.facts.get(i),
        };
        match line {
            Some(l) if !self.lines.file.is_empty() => {
                format!("{}:{l}: scenario `{}`", self.lines.file, self.name)
            }
            _ => format!("scenario `{}`", self.name),
        }
    }

    /// Where the engine would start believing other than its world has, on a variable no
    /// command senses (so it is not the platform's to tell): one line each, naming where the
    /// world's value is written (its `truth` line), else where what the engine knows is. For a
    /// world that keeps its truth ([`World::truth`]).
    pub fn untold(&self) -> Vec<String> {
        let parted = crate::run::diverge::parted_at_start(&self.initial_state(), &self.world);
        parted
            .into_iter()
            .map(|(b, t)| {
                let text = t.to_string();
                let written = self.lines.truth.iter().rev().find(|(f, _)| *f == text);
                let place = match written {
                    Some((_, line)) => format!("{}:{line}: scenario `{}`", self.lines.file, self.name),
                    None => self.at(Entry::Start),
                };
                format!(
                    "{place}: the world starts with {t}, the engine would believe {b}, and no command senses it: did the scenario forget to tell the engine (`known`)?"
                )
            })
            .collect()
    }

    /// What the script times at or after tick `ticks`, where a run of at most `ticks` ticks
    /// stops: a task given then cannot end within the run, a fact is never told. One line
    /// each, naming where it was written.
    pub fn too_late(&self, ticks: u32) -> Vec<String> {
        let tasks = self.script.tasks.iter().enumerate();
        let late_tasks = tasks.filter(|(_, (t, _))| *t >= ticks).map(|(i, (t, task))| {
            format!(
                "{}: the task `{task}` at tick {t} comes when a run of {ticks} ticks stops: it could not end within the run (raise `--ticks`, or were seconds written for ticks?)",
                self.at(Entry::Task(i))
            )
        });
        let facts = self.script.facts.iter().enumerate();
        let late_facts = facts.filter(|(_, (t, _))| *t >= ticks).map(|(i, (t, fact))| {
            format!(
                "{}: the fact `{fact}` at tick {t} comes when a run of {ticks} ticks stops: it would never be told (raise `--ticks`, or were seconds written for ticks?)",
                self.at(Entry::Fact(i))
            )
        });
        late_tasks.chain(late_facts).collect()
    }

    /// The actor's ξ at the start: the declared defaults with [`Scenario::known`] applied.
    pub fn initial_state(&self) -> D::State {
        let mut xi = D::State::default();
        for f in self.known {
            // A known fact out of range is the scenario's mistake; the default stays.
            let _ = D::apply(&mut xi, f);
        }
        xi
    }

    /// The script, again (its lists are borrowed: a copy of four references).
    pub fn script(&self) -> Script<'static, D> {
        Script {
            tasks: self.script.tasks,
            faults: self.script.faults,
            facts: self.script.facts,
            controls: self.script.controls,
        }
    }

    /// Acts the scenario in process, choosing with `chooser`, for at most `max_ticks`.
    pub fn act<C: Choose<D>>(&self, chooser: &mut C, max_ticks: u32) -> crate::run::Report<D, W> {
        crate::run::act(
            self.initial_state(),
            self.world.clone(),
            self.script(),
            chooser,
            max_ticks,
        )
    }
}

impl<D: rae_core::wire::WireDomain, W: World<D> + Clone> Scenario<D, W> {
    /// What in the scenario the engine cannot take as written, one line each: a task whose
    /// argument is not of its parameter's type (`Task::Bring { s: PACKING, p: S1 }`, two
    /// objects swapped: both are `Obj`, so rustc cannot tell; the engine would find no method
    /// for it), or a fact whose value is outside its variable's range (`apply` refuses it).
    /// A task is tried as the wire would carry it: its decoding checks every argument's type.
    pub fn misfits(&self) -> Vec<String> {
        use rae_core::wire::{Codec, Reader, Writer};
        let mut out = Vec::new();
        let initial = self.initial_state();
        for (i, (tick, task)) in self.script.tasks.iter().enumerate() {
            let mut buf = vec![0u8; D::Task::MAX_SIZE];
            let mut w = Writer::new(&mut buf);
            let fits = task.encode(&mut w).is_ok() && {
                let n = w.len();
                D::Task::decode(&mut Reader::new(&buf[..n])).as_ref() == Some(task)
            };
            if !fits {
                out.push(format!(
                    "{}: the task at tick {tick}, `{task}`, has an argument that is not of its parameter's type (objects swapped or of another type?): no method could take it",
                    self.at(Entry::Task(i))
                ));
            } else if D::kind(task) != Kind::Goal && !D::admits(task, &initial) {
                // A goal may hold by the time it comes, and then needs no method.
                out.push(format!(
                    "{}: the task at tick {tick}, `{task}`: no method could take it in any state the run reaches: each method's precondition has a test that fails on these arguments alone (objects given twice, or swapped?)",
                    self.at(Entry::Task(i))
                ));
            }
        }
        let limit = rae_core::acting::sim::MAX_FAULTS;
        if self.script.faults.len() > limit {
            out.push(format!(
                "scenario `{}`: {} scripted failures, more than the {limit} a scenario may hold: the simulator would not play `{}` and those after it",
                self.name,
                self.script.faults.len(),
                self.script.faults[limit].command
            ));
        }
        // Each fact on the state the ones before it made, as the run applies them.
        let mut xi = D::State::default();
        let known = self
            .known
            .iter()
            .enumerate()
            .map(|(i, f)| (Entry::Known(i), None, f));
        let told = self.script.facts.iter().enumerate();
        let told = told.map(|(i, (t, f))| (Entry::Fact(i), Some(*t), f));
        for (entry, tick, fact) in known.chain(told) {
            if D::apply(&mut xi, fact).is_err() {
                let place = self.at(entry);
                let at = tick.map_or("known at the start".to_string(), |t| format!("at tick {t}"));
                out.push(format!(
                    "{place}: the fact {at}, `{fact}`, is outside its state variable's range: the engine refuses it"
                ));
            }
        }
        out
    }
}

#[cfg(feature = "domains")]
/// A fetch scenario of `domains::fetch::sim` as a generic one.
pub fn fetch(
    s: &domains::fetch::sim::Scenario,
) -> Scenario<domains::fetch::Domain, domains::fetch::sim::FetchWorld> {
    Scenario {
        name: s.name,
        about: s.about,
        known: s.known,
        world: s.world(),
        script: s.script(),
        lines: Lines::default(),
    }
}

#[cfg(feature = "domains")]
/// A door scenario of `domains::door::sim` as a generic one.
pub fn door(
    s: &domains::door::sim::Scenario,
) -> Scenario<domains::door::Domain, domains::door::sim::DoorWorld> {
    Scenario::new(s.name, s.about, s.world(), s.script())
}
