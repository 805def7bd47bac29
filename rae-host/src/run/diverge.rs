//! Where the engine's beliefs and a simulated world's truth part, said in the run's log at the
//! tick it happens: at the start (a Rust scenario that did not tell the engine what it knows),
//! after a command ends (its model said a variable becomes a value, and the platform's report
//! left it otherwise: a simulator that does not report what the model says), and after a fact
//! is told (the world kept another value: a world that ignores told facts).
//!
//! A variable a command `senses:` is the platform's to tell: the engine may not know it until
//! it is sensed, so at the start its difference is expected and not noted. Worlds that keep no
//! `D::State` ([`World::truth`] is `None`) are compared only with the commands' models.

use crate::render::Recorder;
use rae_core::acting::sim::World;
use rae_core::{Domain, Event, Status, Trace};
use std::collections::BTreeMap;

/// A command and, once taken after the step that triggered it, what its model said it makes
/// hold (`None`: no model, or its precondition did not hold).
type Said<D> = (<D as Domain>::Command, Option<Vec<<D as Domain>::Fact>>);

/// Collects, during one engine step, what to compare after it.
pub struct Watch<D: Domain> {
    /// Commands in flight by id.
    flight: BTreeMap<u16, Said<D>>,
    /// Commands triggered in this step, their predictions still to take.
    triggered: Vec<u16>,
    /// Commands that ended in this step.
    ended: Vec<Said<D>>,
    /// Facts the platform told in this step.
    told: Vec<D::Fact>,
    /// How many notes were written.
    pub notes: u32,
}

impl<D: Domain> Default for Watch<D> {
    fn default() -> Self {
        Watch {
            flight: BTreeMap::new(),
            triggered: Vec::new(),
            ended: Vec::new(),
            told: Vec::new(),
            notes: 0,
        }
    }
}

impl<D: Domain> Trace<D> for Watch<D> {
    fn record(&mut self, event: &Event<'_, D>) {
        match event {
            Event::Trigger { id, command, .. } => {
                self.flight.insert(id.0, ((*command).clone(), None));
                self.triggered.push(id.0);
            }
            Event::Status { id, status, .. } if !matches!(status, Status::Running) => {
                if let Some(c) = self.flight.remove(&id.0) {
                    if matches!(status, Status::Done) {
                        self.ended.push(c);
                    }
                }
            }
            Event::Fact {
                fact,
                result: Ok(()),
            } => self.told.push((*fact).clone()),
            _ => {}
        }
    }
}

/// Each cell (sensed variables aside) where `belief` and the world's truth differ: what the
/// engine believes there, and what the world has. None for a world that keeps no truth.
pub fn parted_at_start<D: Domain, W: World<D>>(
    belief: &D::State,
    world: &W,
) -> Vec<(D::Fact, D::Fact)> {
    let Some(truth) = world.truth() else {
        return Vec::new();
    };
    let mut believed = Vec::new();
    D::each_fact(belief, &mut |f, sensed| believed.push((f.clone(), sensed)));
    let mut true_facts = Vec::new();
    D::each_fact(truth, &mut |f, _| true_facts.push(f.clone()));
    believed
        .into_iter()
        .zip(true_facts)
        .filter(|((b, sensed), t)| b != t && !sensed)
        .map(|((b, _), t)| (b, t))
        .collect()
}

/// The value `state` holds at `fact`'s cell, as a fact of that cell.
fn held<D: Domain>(state: &D::State, fact: &D::Fact) -> Option<D::Fact> {
    let mut copy = state.clone();
    D::swap(&mut copy, fact).ok()
}

impl<D: Domain> Watch<D> {
    /// At the start: a note per cell (sensed variables aside) where `belief` and the world's
    /// truth differ.
    pub fn start<W: World<D>>(&mut self, belief: &D::State, world: &W, log: &mut Recorder) {
        for (b, t) in parted_at_start(belief, world) {
            self.note(log, format!("note: at the start the engine believed {b}, the world has {t} (did the scenario forget to tell the engine what it knows?)"));
        }
    }

    /// After a step: takes the predictions of the commands triggered in it, and notes what
    /// the commands that ended and the facts told in it left apart.
    pub fn after_step<W: World<D>>(&mut self, belief: &D::State, world: &W, log: &mut Recorder) {
        for id in std::mem::take(&mut self.triggered) {
            if let Some((command, said)) = self.flight.get_mut(&id) {
                *said = rae_core::acting::model::effects::<D>(command, belief)
                    .ok()
                    .map(|e| e.iter().cloned().collect());
            }
        }
        let truth = world.truth();
        for (command, said) in std::mem::take(&mut self.ended) {
            for f in said.iter().flatten() {
                let Some(b) = held::<D>(belief, f) else {
                    continue;
                };
                if b != *f {
                    let world_has = truth
                        .and_then(|t| held::<D>(t, f))
                        .map_or(String::new(), |t| format!(", the world has {t}"));
                    self.note(log, format!("note: {command} ended and its model said {f}; the platform reported otherwise: believed {b}{world_has} (does the simulator report what the model says?)"));
                }
            }
        }
        for f in std::mem::take(&mut self.told) {
            let Some(t) = truth.and_then(|t| held::<D>(t, &f)) else {
                continue;
            };
            if t != f {
                self.note(log, format!("note: the fact {f} was told and believed, the world has {t} (does the world take the facts a scenario tells?)"));
            }
        }
    }

    /// The facts told in this step so far.
    pub fn told(&self) -> impl Iterator<Item = &D::Fact> {
        self.told.iter()
    }

    fn note(&mut self, log: &mut Recorder, line: String) {
        self.notes += 1;
        log.note(line);
    }
}
