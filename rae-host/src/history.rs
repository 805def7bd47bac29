//! A run tick by tick, for pictures: when each tree node appeared and how its status changed,
//! what each stack held at the end of each tick, how long each method instance stayed on its
//! stack. Built from the same trace events as the text log, by watching a [`Recorder`] grow.

use crate::render::{NodeKind, Recorder};
use rae_core::{Domain, Event, Outcome, StackId, Status, Trace};
use std::collections::{BTreeMap, BTreeSet};

/// What kind of thing a log line says, for its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A task or event read from the input stream.
    Read,
    /// A method instance chosen and pushed.
    Choose,
    /// `Retry`, or an instance it chose.
    Retry,
    /// A command triggered.
    Command,
    /// A command's status seen, not a failure.
    Status,
    /// Something failed: a command, a body, a missing candidate, a capacity, an outcome.
    Failure,
    /// A body done, a branch joined, a task accomplished.
    Success,
    /// A goal holds.
    Goal,
    /// Anything else: facts, splits, cancels, suspensions.
    Other,
    /// Events that did not reach a live view: dropped by the engine or damaged on the way.
    Gap,
}

impl Kind {
    fn of<D: Domain>(event: &Event<'_, D>) -> Kind {
        match event {
            Event::Read { .. } => Kind::Read,
            Event::Push { retry: false, .. } => Kind::Choose,
            Event::Push { retry: true, .. } | Event::Retry { .. } => Kind::Retry,
            Event::Trigger { .. } => Kind::Command,
            Event::Status {
                status: Status::Failed(_),
                ..
            }
            | Event::TriggerFailed { .. }
            | Event::Fail { .. }
            | Event::NoCandidate { .. }
            | Event::Capacity { .. } => Kind::Failure,
            Event::Status { .. } => Kind::Status,
            Event::Outcome {
                outcome: Outcome::Accomplished,
                ..
            } => Kind::Success,
            Event::Outcome { .. } => Kind::Failure,
            Event::Pop { .. } | Event::Joined { .. } => Kind::Success,
            Event::GoalReached { .. } => Kind::Goal,
            _ => Kind::Other,
        }
    }

    /// The CSS class pictures give it.
    pub fn class(self) -> &'static str {
        match self {
            Kind::Read => "read",
            Kind::Choose => "choose",
            Kind::Retry => "retry",
            Kind::Command => "command",
            Kind::Status => "status",
            Kind::Failure => "failed",
            Kind::Success => "ok",
            Kind::Goal => "goal",
            Kind::Other => "other",
            Kind::Gap => "gap",
        }
    }
}

/// How a tree node stands, for its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tone {
    /// Nothing known yet: a task under way, a method whose body runs, a command just triggered.
    Open,
    /// A command still running.
    Running,
    /// Done, accomplished.
    Ok,
    /// Failed, in any way.
    Failed,
    /// A goal reached, or holding already.
    Goal,
    /// An assignment.
    Note,
    /// Cancelled, suspended.
    Muted,
}

impl Tone {
    /// The tone of a node whose tag (the text tree's bracketed tail) is `tag`.
    pub fn of(tag: Option<&str>) -> Tone {
        let Some(tag) = tag else {
            return Tone::Open;
        };
        if tag == "running" {
            Tone::Running
        } else if tag == "done" || tag == "accomplished" {
            Tone::Ok
        } else if tag == "goal reached" || tag == "holds already" {
            Tone::Goal
        } else if tag == "assigned" {
            Tone::Note
        } else if tag.starts_with("cancelled") {
            Tone::Muted
        } else {
            // Every other tail says why something did not happen: failures, no candidate,
            // deadlines, the platform's errors.
            Tone::Failed
        }
    }

    /// The CSS class pictures give it.
    pub fn class(self) -> &'static str {
        match self {
            Tone::Open => "open",
            Tone::Running => "running",
            Tone::Ok => "ok",
            Tone::Failed => "failed",
            Tone::Goal => "goal",
            Tone::Note => "note",
            Tone::Muted => "muted",
        }
    }
}

/// One log line.
#[derive(Clone, Debug)]
pub struct Logged {
    /// The tick it happened at.
    pub tick: u32,
    /// What kind of thing it says.
    pub kind: Kind,
    /// The line, as the text log writes it.
    pub text: String,
}

/// One tree node over the run.
#[derive(Clone, Debug)]
pub struct Seen {
    /// What it stands for.
    pub kind: NodeKind,
    /// Its name.
    pub label: String,
    /// Its children.
    pub children: Vec<usize>,
    /// The log line at which it appeared.
    pub born: usize,
    /// Each change of its tag: the log line, the tag, its tone; the last one holds at the end.
    pub changes: Vec<(usize, String, Tone)>,
}

impl Seen {
    /// Its tag and tone at the end of the run.
    pub fn last(&self) -> (&str, Tone) {
        self.changes
            .last()
            .map(|(_, t, tone)| (t.as_str(), *tone))
            .unwrap_or(("", Tone::Open))
    }
}

/// One entry of a stack at a moment: (task node, method node, instances tried before).
pub type Entry = (usize, usize, usize);

/// One stack at the end of a tick.
#[derive(Clone, Debug, PartialEq)]
pub struct StackNow {
    /// The stack.
    pub id: StackId,
    /// Its entries, bottom first.
    pub entries: Vec<Entry>,
    /// The command its top entry waits for, and that command's status.
    pub waiting: Option<String>,
    /// Whether the platform suspended it.
    pub suspended: bool,
}

/// The agenda at the end of a tick that had events.
#[derive(Clone, Debug)]
pub struct Moment {
    /// The tick.
    pub tick: u32,
    /// How many log lines had been written by then.
    pub lines: usize,
    /// The stacks with entries.
    pub stacks: Vec<StackNow>,
}

/// A method instance's stay on its stack.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Span {
    /// The stack.
    pub stack: StackId,
    /// Its entry's position from the bottom.
    pub depth: usize,
    /// The method node.
    pub method: usize,
    /// The tick it was pushed at.
    pub from: u32,
    /// The tick it was popped at (or the run ended).
    pub to: u32,
}

/// Where a live view missed events: between the ticks of the events either side of the hole.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Gap {
    /// The tick of the last event before it.
    pub from: u32,
    /// The tick of the first event after it.
    pub to: u32,
    /// Events the engine said it dropped.
    pub events: u32,
    /// Frames damaged on the way (each may have been an event).
    pub frames: u32,
}

impl Gap {
    /// The gap in words, as its log line says it.
    pub fn describe(&self) -> String {
        let events = |n: u32| format!("{n} trace event{} dropped by the engine", plural(n));
        let frames = |n: u32| format!("{n} trace frame{} damaged on the way", plural(n));
        match (self.events, self.frames) {
            (e, 0) => events(e),
            (0, f) => frames(f),
            (e, f) => format!("{}, {}", events(e), frames(f)),
        }
    }
}

fn plural(n: u32) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// What a run left for pictures.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// The log lines.
    pub events: Vec<Logged>,
    /// The tree nodes, numbered as the [`Recorder`] numbers them.
    pub nodes: Vec<Seen>,
    /// Each stack's root node.
    pub roots: Vec<(StackId, usize)>,
    /// The agenda at the end of every tick that had events.
    pub moments: Vec<Moment>,
    /// Every method instance's stay on its stack.
    pub spans: Vec<Span>,
    /// The last tick seen.
    pub last_tick: u32,
    /// Where a live view missed events; none for a run the host saw whole.
    pub gaps: Vec<Gap>,
    tick: u32,
    tags: Vec<Option<String>>,
    open: BTreeMap<usize, usize>,
    waiting: BTreeMap<StackId, (u16, String, String)>,
    suspended: BTreeSet<StackId>,
}

impl History {
    /// Notes what `event` did to `recorder`, which has just recorded it; `lines_before` is how
    /// many log lines it had before.
    pub fn observe<D: Domain>(
        &mut self,
        recorder: &Recorder,
        event: &Event<'_, D>,
        lines_before: usize,
    ) {
        let kind = Kind::of(event);
        for (tick, text) in &recorder.stamped()[lines_before..] {
            self.events.push(Logged {
                tick: *tick,
                kind,
                text: text.clone(),
            });
        }
        let at = self.events.len().saturating_sub(1);
        for n in self.nodes.len()..recorder.node_count() {
            let node = recorder.node(n);
            self.nodes.push(Seen {
                kind: node.kind,
                label: node.label.to_string(),
                children: Vec::new(),
                born: at,
                changes: Vec::new(),
            });
            self.tags.push(None);
        }
        for (n, seen) in self.nodes.iter_mut().enumerate() {
            let node = recorder.node(n);
            if seen.children.len() != node.children.len() {
                seen.children = node.children.to_vec();
            }
            if node.tag != self.tags[n] {
                let tone = Tone::of(node.tag.as_deref());
                seen.changes
                    .push((at, node.tag.clone().unwrap_or_default(), tone));
                self.tags[n] = node.tag;
            }
        }
        if let Event::GoalReached { stack, task } = event {
            self.goal_reached(*stack, &task.to_string(), at);
        }
        self.follow(event);
        self.snapshot(recorder);
    }

    /// Colours a goal that holds: the recorder ends the methods under it, the goal's own node
    /// is found on its stack as it stood before.
    fn goal_reached(&mut self, stack: StackId, goal: &str, at: usize) {
        let Some(before) = self.moments.last() else {
            return;
        };
        let Some(s) = before.stacks.iter().find(|s| s.id == stack) else {
            return;
        };
        if let Some(&(task, _, _)) = s
            .entries
            .iter()
            .rev()
            .find(|(t, _, _)| self.nodes[*t].label == goal)
        {
            self.nodes[task]
                .changes
                .push((at, "goal reached".into(), Tone::Goal));
        }
    }

    /// Keeps what the recorder does not: the command each stack waits for, suspensions.
    fn follow<D: Domain>(&mut self, event: &Event<'_, D>) {
        match event {
            Event::Trigger { stack, id, command } => {
                self.waiting.insert(
                    *stack,
                    (id.0, format!("{command} {id}"), "triggered".into()),
                );
            }
            Event::Status { stack, id, status }
                if self.waiting.get(stack).is_some_and(|w| w.0 == id.0) =>
            {
                match (status, self.waiting.get_mut(stack)) {
                    (Status::Running, Some(w)) => w.2 = "running".into(),
                    _ => {
                        self.waiting.remove(stack);
                    }
                }
            }
            // A command whose result is no longer wanted is waited for no more.
            Event::Cancel { stack, .. }
            | Event::Retry { stack, .. }
            | Event::GoalReached { stack, .. } => {
                self.waiting.remove(stack);
            }
            Event::Suspended { stack, suspended } => {
                if *suspended {
                    self.suspended.insert(*stack);
                } else {
                    self.suspended.remove(stack);
                }
            }
            Event::Outcome { stack: Some(s), .. } | Event::Joined { stack: s } => {
                self.waiting.remove(s);
                self.suspended.remove(s);
            }
            _ => {}
        }
    }

    fn snapshot(&mut self, recorder: &Recorder) {
        let mut stacks = Vec::new();
        let mut on = BTreeSet::new();
        for (id, path) in recorder.stacks() {
            if path.is_empty() {
                continue;
            }
            let mut entries = Vec::new();
            for (depth, &(task, method)) in path.iter().enumerate() {
                on.insert(method);
                if !self.open.contains_key(&method) {
                    self.open.insert(method, self.spans.len());
                    self.spans.push(Span {
                        stack: id,
                        depth,
                        method,
                        from: self.tick,
                        to: self.tick,
                    });
                }
                // The instances tried before this one hang under the same task node.
                let tried = self.nodes[task]
                    .children
                    .iter()
                    .position(|c| *c == method)
                    .unwrap_or(0);
                entries.push((task, method, tried));
            }
            stacks.push(StackNow {
                id,
                entries,
                waiting: self.waiting.get(&id).map(|w| format!("{} {}", w.1, w.2)),
                suspended: self.suspended.contains(&id),
            });
        }
        let gone: Vec<usize> = self
            .open
            .keys()
            .filter(|m| !on.contains(m))
            .copied()
            .collect();
        for m in gone {
            if let Some(k) = self.open.remove(&m) {
                self.spans[k].to = self.tick;
            }
        }
        let moment = Moment {
            tick: self.tick,
            lines: self.events.len(),
            stacks,
        };
        match self.moments.last_mut() {
            Some(last) if last.tick == self.tick => *last = moment,
            _ => self.moments.push(moment),
        }
    }

    /// Ends the run: the instances still on their stacks stay until the last tick.
    pub fn finish(&mut self, recorder: &Recorder) {
        self.roots = recorder.roots().to_vec();
        for (_, k) in std::mem::take(&mut self.open) {
            self.spans[k].to = self.last_tick;
        }
        for (n, seen) in self.nodes.iter_mut().enumerate() {
            seen.children = recorder.node(n).children.to_vec();
        }
    }

    /// Notes that events were missed: a log line, and the gap for the pictures.
    pub fn gap(&mut self, gap: Gap) {
        self.events.push(Logged {
            tick: gap.to,
            kind: Kind::Gap,
            text: gap.describe(),
        });
        self.gaps.push(gap);
    }

    /// The tick the next events happen at.
    pub fn tick(&mut self, now: u32) {
        self.tick = now;
        self.last_tick = self.last_tick.max(now);
    }
}

/// A [`Trace`] that keeps both the text log and trees (a [`Recorder`]) and the [`History`].
#[derive(Debug, Default)]
pub struct Recording {
    /// The log and trees.
    pub recorder: Recorder,
    /// The run tick by tick.
    pub history: History,
}

impl Recording {
    /// An empty recording.
    pub fn new() -> Self {
        Recording::default()
    }

    /// A recording that logs with `recorder`, as it was set up.
    pub fn with(recorder: Recorder) -> Self {
        Recording {
            recorder,
            history: History::default(),
        }
    }

    /// Ends the run and hands back its two records.
    pub fn finish(mut self) -> (Recorder, History) {
        self.history.finish(&self.recorder);
        (self.recorder, self.history)
    }
}

impl<D: Domain> Trace<D> for Recording {
    fn tick(&mut self, now: u32) {
        Trace::<D>::tick(&mut self.recorder, now);
        self.history.tick(now);
    }

    fn record(&mut self, event: &Event<'_, D>) {
        let before = self.recorder.stamped().len();
        Trace::<D>::record(&mut self.recorder, event);
        self.history.observe(&self.recorder, event, before);
    }
}
