//! Running a domain's scenario against its simulator, with a [`Recorder`] and a [`History`]
//! watching: one engine step a tick, until the agenda is empty and the script played out, or
//! time is up.

use crate::history::{History, Recording};
use crate::render::Recorder;
#[cfg(feature = "domains")]
use domains::fetch::sim::{FetchWorld, Scenario};
#[cfg(feature = "domains")]
use domains::fetch::Domain as Fetch;
use rae_core::acting::sim::{Script, Sim, World};
#[cfg(feature = "domains")]
use rae_core::FirstApplicable;
use rae_core::{Choose, Domain, Rae, Trace};
use std::collections::BTreeSet;

pub mod diverge;

/// The engine the host runs domains with: 4 stacks of depth 16.
pub type HostRae<D> = Rae<D, 4, 16>;

#[cfg(feature = "domains")]
/// The engine the host runs the fetch domain with.
pub type FetchRae = HostRae<Fetch>;

/// What a run left behind.
pub struct Report<D: Domain, W> {
    /// Everything the engine did.
    pub recorder: Recorder,
    /// The same, tick by tick, for pictures.
    pub history: History,
    /// The engine after the run.
    pub rae: HostRae<D>,
    /// Ticks used.
    pub ticks: u32,
    /// External tasks accomplished, and failed, as the platform was told.
    pub outcomes: (u32, u32),
    /// The simulator's true world at the end.
    pub world: W,
    /// Notes of where the engine's beliefs and the world parted ([`diverge`]).
    pub divergences: u32,
    /// The state variables some fact named in the run: told by the script or reported by the
    /// platform (by the name a fact is written with).
    pub facts_of: BTreeSet<String>,
    /// What the script held that never came to pass, each said in a line: failures that never
    /// happened, tasks and facts timed after the run stopped.
    pub unfired: Vec<String>,
}

impl<D: Domain, W> Report<D, W> {
    /// The run as a reader sees it: `== title`, the log in the slides' words, the refinement
    /// trees, and the ticks with the metrics.
    pub fn text(&self, title: &str) -> String {
        let parted = match self.divergences {
            0 => String::new(),
            n => format!(
                "; {n} note{} of beliefs and the world parting",
                if n == 1 { "" } else { "s" }
            ),
        };
        format!(
            "== {title}\n{}-- refinement trees\n{}-- {} ticks; {}{parted}\n",
            self.recorder.log(),
            self.recorder.tree(),
            self.ticks,
            self.recorder.metrics
        )
    }

    /// When the run stopped at `limit` ticks with stacks still open: a line saying so
    /// (and how to give it more), then one per open stack with what it waits for
    /// ([`open_stacks`]), and, for a wait that nothing in scenario `scenario` can end
    /// ([`Report::nothing_ends`]), that it is so; else nothing.
    pub fn limit_reached(&self, limit: u32, scenario: &str) -> String {
        if self.rae.is_idle() || self.ticks < limit {
            return String::new();
        }
        let open = self.rae.agenda_len();
        let mut out = format!(
            "-- the tick limit ({limit}) was reached with {open} stack{} open (`run --ticks N` \
             gives more):\n",
            if open == 1 { "" } else { "s" }
        );
        let ends = self.nothing_ends();
        for (line, nothing) in open_stacks(&self.rae).into_iter().zip(ends) {
            out.push_str(&format!("   {line}\n"));
            if let Some(names) = nothing {
                out.push_str(&format!(
                    "     nothing in scenario {scenario} can end this wait: {names} only a fact \
                     writes, and no fact of the script names, nor did the platform report one\n"
                ));
            }
        }
        out
    }

    /// For each open stack, in [`open_stacks`]'s order: when its top entry waits at a
    /// `wait_until` whose variables only facts write
    /// ([`Coroutine::waits_on_facts`](rae_core::Coroutine::waits_on_facts)) and no fact of any
    /// of them was told by the script or reported by the platform in the run, their names;
    /// `None` when something could end the wait.
    pub fn nothing_ends(&self) -> Vec<Option<String>> {
        use rae_core::{Coroutine, Waiting};
        self.rae
            .stacks()
            .map(|id| {
                let top = self.rae.entries(id).next()?;
                if !matches!(self.rae.waiting(id), Some(Waiting::Condition)) {
                    return None;
                }
                // The copy `waiting` resumed stands at the wait, as in `open_stacks`.
                let mut at = top.method.clone();
                let _ = at.resume(self.rae.state());
                let vars = at.waits_on_facts(0)?;
                if vars.iter().any(|v| self.facts_of.contains(*v)) {
                    return None;
                }
                let names: Vec<String> = vars.iter().map(|v| format!("`{v}`")).collect();
                Some(names.join(", "))
            })
            .collect()
    }

    /// A line for each scripted failure the run never reached (its command was triggered fewer
    /// times than the failure's occurrence): a script that names a command or an argument the
    /// methods never use tests nothing; else nothing.
    pub fn unfired(&self) -> String {
        self.unfired
            .iter()
            .map(|line| format!("-- {line}\n"))
            .collect()
    }

    /// The run kept for a picture ([`crate::picture`]), titled `title`.
    pub fn picture(self, title: String) -> crate::picture::Run {
        crate::picture::Run {
            title,
            metrics: format!("{} ticks; {}", self.ticks, self.recorder.metrics),
            history: self.history,
        }
    }
}

/// The state variable a fact assigns, by its written form `name(args) = value`.
fn var_of<D: Domain>(fact: &D::Fact) -> String {
    let text = fact.to_string();
    let end = text.find(['(', ' ']).unwrap_or(text.len());
    text[..end].to_string()
}

/// Acts from `xi` in `world` as `script` says, choosing methods with `chooser`, for at most
/// `max_ticks`.
pub fn act<D: Domain, W: World<D> + Clone, C: Choose<D>>(
    xi: D::State,
    world: W,
    script: Script<'_, D>,
    chooser: &mut C,
    max_ticks: u32,
) -> Report<D, W> {
    let mut facts_of: BTreeSet<String> = script.facts.iter().map(|(_, f)| var_of::<D>(f)).collect();
    let mut rae = HostRae::<D>::new(xi);
    let scripted: Vec<String> = script.facts.iter().map(|(_, f)| f.to_string()).collect();
    // The simulator plays at most `MAX_FAULTS` failures: the rest are named at the end (the
    // command-line tools refuse such a scenario before it runs, `Scenario::misfits`).
    let (mut sim, past): (Sim<'_, D, W>, _) = Sim::fitting(world, script);
    let recorder = Recorder::new()
        .with_code_names(W::code_name)
        .showing(scripted);
    let mut recording = Recording::with(recorder);
    let mut watch = diverge::Watch::<D>::default();
    Trace::<D>::tick(&mut recording, sim.now());
    watch.start(rae.state(), sim.world(), &mut recording.recorder);
    let ticks = sim.run_watching(
        &mut rae,
        &mut (&mut recording, &mut watch),
        chooser,
        max_ticks,
        |rae, sim, (recording, watch)| {
            facts_of.extend(watch.told().map(var_of::<D>));
            watch.after_step(rae.state(), sim.world(), &mut recording.recorder);
        },
    );
    let unfired = sim
        .unfired()
        .map(|(fault, hits)| {
            format!(
                "the scripted failure of `{}` (trigger {}) never happened: the run triggered it {hits} time{}",
                fault.command,
                fault.occurrence,
                if hits == 1 { "" } else { "s" }
            )
        })
        .chain({
            // What the script times after the run stopped never reached the engine.
            let Script { tasks, facts, .. } = sim.undelivered();
            let end = sim.now();
            let tasks = tasks.iter().map(move |(at, t)| format!("the scenario's task `{t}` at tick {at} was never given: the run ended at tick {end} (`run --ticks N` gives more)"));
            let facts = facts.iter().map(move |(at, f)| format!("the scenario's fact `{f}` at tick {at} was never told: the run ended at tick {end} (`run --ticks N` gives more)"));
            tasks.chain(facts)
        })
        .chain(past.iter().map(|fault| {
            format!(
                "the scripted failure of `{}` (trigger {}) was not played: a scenario holds at most {} failures",
                fault.command,
                fault.occurrence,
                rae_core::acting::sim::MAX_FAULTS
            )
        }))
        .collect();
    let (recorder, history) = recording.finish();
    Report {
        history,
        ticks,
        outcomes: sim.outcomes(),
        world: sim.world().clone(),
        recorder,
        rae,
        divergences: watch.notes,
        facts_of,
        unfired,
    }
}

#[cfg(feature = "domains")]
/// Runs a fetch scenario for at most `max_ticks`.
pub fn fetch(scenario: &Scenario, max_ticks: u32) -> Report<Fetch, FetchWorld> {
    act(
        scenario.initial_state(),
        scenario.world(),
        scenario.script(),
        &mut FirstApplicable,
        max_ticks,
    )
}

#[cfg(feature = "domains")]
/// Runs a door scenario for at most `max_ticks`.
pub fn door(
    scenario: &domains::door::sim::Scenario,
) -> Report<domains::door::Domain, domains::door::sim::DoorWorld> {
    act(
        Default::default(),
        scenario.world(),
        scenario.script(),
        &mut FirstApplicable,
        200,
    )
}

#[cfg(feature = "domains")]
/// Runs the blocked-dock scenario for at most `max_ticks`, with plain RAE or with lookahead.
pub fn blocked_dock(
    lookahead: bool,
    max_ticks: u32,
) -> Report<
    domains::docks::large::Domain,
    rae_core::acting::sim::ModelWorld<domains::docks::large::Domain>,
> {
    use domains::docks::large;
    use rae_core::acting::sim::ModelWorld;
    use rae_core::plan::Lookahead;
    let (s, task) = domains::docks::sim::blocked_dock();
    let tasks = [(0, task)];
    let world = ModelWorld::new(s.clone());
    if lookahead {
        let mut planner: Lookahead<large::Domain, 16, 64> = Lookahead::new(20_000);
        act(s, world, Script::tasks(&tasks), &mut planner, max_ticks)
    } else {
        act(
            s,
            world,
            Script::tasks(&tasks),
            &mut FirstApplicable,
            max_ticks,
        )
    }
}

/// One line per stack still on `rae`'s agenda: its number, the task it serves, its top
/// entry's method and what that waits for ([`rae_core::Rae::waiting`]): a command, a
/// `wait_until` whose test does not hold (the test and what can write what it reads), its
/// branches, a resume; and the goal it works
/// towards, if one of its entries serves a goal not reached.
pub fn open_stacks<D: Domain, const S: usize, const DP: usize, const TR: usize, const C: usize>(
    rae: &Rae<D, S, DP, TR, C>,
) -> Vec<String> {
    use rae_core::{Coroutine, Kind, Waiting};
    rae.stacks()
        .map(|id| {
            let entries: Vec<_> = rae.entries(id).collect();
            let Some(top) = entries.first() else {
                return format!("{id}: a branch of a concurrent!, between its subtasks");
            };
            let task = entries
                .last()
                .map_or(top.method.task(), |e| e.method.task());
            let what = match rae.waiting(id) {
                Some(Waiting::Command(c)) => format!("waits for its command #{}", c.0),
                Some(Waiting::Condition) => {
                    // The copy `waiting` resumed stands at the wait: what it waits for.
                    let mut at = top.method.clone();
                    let _ = at.resume(rae.state());
                    match at.waits_for(0) {
                        Some(why) => {
                            format!("waits at a wait_until whose test does not hold: {why}")
                        }
                        None => "waits at a wait_until whose test does not hold".into(),
                    }
                }
                Some(Waiting::Branches) => "waits for the branches of its concurrent!".into(),
                Some(Waiting::Suspended) => "is suspended, waiting for a resume".into(),
                _ => "waits for nothing: its next step is due".into(),
            };
            let goal = entries
                .iter()
                .map(|e| e.method.task())
                .find(|t| D::kind(t) == Kind::Goal && !D::holds(t, rae.state()))
                .map(|g| format!(", towards goal {g} (not reached)"))
                .unwrap_or_default();
            format!("{id} {task}: {} {what}{goal}", top.method)
        })
        .collect()
}
