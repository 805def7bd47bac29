//! Rendering a run: a [`Recorder`] is a [`Trace`] that keeps one line per event and builds the
//! refinement tree of every stack as the events arrive.

use rae_core::acting::platform::no_names;
use rae_core::acting::reserve::Names;
use rae_core::{CodeNames, Domain, Event, Failure, Outcome, StackId, Status, Trace};
use std::collections::BTreeMap;
use std::fmt::Write as _;

mod view;
pub use view::{NodeKind, TreeNode};

/// One line of the log, in the slides' words.
pub fn describe<D: Domain>(event: &Event<'_, D>) -> String {
    describe_named(event, no_names)
}

/// [`describe`], printing the platform's failure codes with `names`.
pub fn describe_named<D: Domain>(event: &Event<'_, D>, names: CodeNames) -> String {
    match event {
        Event::Read { task } => format!("read {task}"),
        Event::Push {
            stack,
            depth,
            task,
            method,
            retry,
        } => {
            let how = if *retry { "Retry chose" } else { "chose" };
            format!("{stack} {how} {method} for {task}; push at depth {depth}")
        }
        Event::Assign { stack, fact } => format!("{stack} assign {fact}"),
        Event::Trigger { stack, id, command } => format!("{stack} trigger {command} {id}"),
        Event::Status { stack, id, status } => {
            format!("{stack} status {id} {}", status.named(names))
        }
        Event::TriggerFailed {
            stack,
            command,
            error,
        } => {
            format!("{stack} trigger {command} failed: {error}")
        }
        Event::Fail {
            stack,
            method,
            failure,
        } => format!("{stack} {method} failed: {failure}"),
        Event::NoCandidate { stack, task } => format!("{stack} no candidate for {task}"),
        Event::Retry {
            stack,
            task,
            failed,
            tried,
        } => {
            format!("{stack} Retry: pop {failed} of {task}, tried {tried}")
        }
        Event::Pop { stack, method } => format!("{stack} pop {method}: body done"),
        Event::GoalReached { stack, task } => format!("{stack} goal {task} holds: accomplished"),
        Event::Cancel { stack, id } => format!("{stack} cancel {id}"),
        Event::Split {
            stack,
            first,
            count,
        } => {
            let subs: Vec<String> = (0..*count as u16)
                .map(|k| StackId(first.0 + k).to_string())
                .collect();
            format!("{stack} split into {}", subs.join(", "))
        }
        Event::Joined { stack } => format!("{stack} branch done"),
        Event::Suspended {
            stack,
            suspended: true,
        } => format!("{stack} suspended"),
        Event::Suspended {
            stack,
            suspended: false,
        } => format!("{stack} resumed"),
        Event::Outcome {
            stack,
            task,
            outcome,
        } => match stack {
            Some(s) => format!("{s} {outcome} {task}"),
            None => format!("{outcome} {task}"),
        },
        Event::Capacity { stack, capacity } => match stack {
            Some(s) => format!("{s} capacity: {capacity}"),
            None => format!("capacity: {capacity}"),
        },
        _ => describe_platform(event),
    }
}

/// The lines of the events about the platform's facts and statuses, and the claims.
fn describe_platform<D: Domain>(event: &Event<'_, D>) -> String {
    match event {
        Event::Fact { fact, result } => match result {
            Ok(()) => format!("fact {fact}"),
            Err(e) => format!("fact {fact} rejected: {e}"),
        },
        Event::UnknownStatus { id } => format!("status for unknown command {id} dropped"),
        Event::Claim {
            stack,
            method,
            objects,
        } => format!("{stack} claim {} for {method}", Names::<D>::new(*objects)),
        Event::Release {
            stack,
            method,
            objects,
        } => format!("{stack} release {} of {method}", Names::<D>::new(*objects)),
        _ => "(event not rendered)".to_string(),
    }
}

#[derive(Debug)]
enum Node {
    Task {
        label: String,
        outcome: Option<Outcome>,
        children: Vec<usize>,
    },
    Method {
        label: String,
        end: Option<String>,
        children: Vec<usize>,
    },
    Leaf {
        label: String,
        status: Option<String>,
    },
}

/// Keeps a run's log and refinement trees.
#[derive(Debug, Default)]
pub struct Recorder {
    /// The tick stamped on the lines recorded next.
    pub tick: u32,
    lines: Vec<(u32, String)>,
    nodes: Vec<Node>,
    roots: Vec<(StackId, usize)>,
    /// Per stack: the (task node, method node) of each entry, bottom first.
    paths: BTreeMap<StackId, Vec<(usize, usize)>>,
    commands: BTreeMap<(StackId, u16), usize>,
    /// Per stack: the task node of the entry `Retry` popped last.
    retried: BTreeMap<StackId, usize>,
    /// Per sub-stack: how many path elements stand for its branch, below its entries.
    bases: BTreeMap<StackId, usize>,
    /// Whether `fact` lines are kept in the log.
    pub facts_in_log: bool,
    /// The run's figures so far.
    pub metrics: Metrics,
    /// The platform's names for its failure codes, if it gave any.
    names: Option<CodeNames>,
    /// The declared cost of each command in flight, for [`Metrics::cost`].
    costs: BTreeMap<(StackId, u16), u16>,
    /// The scenario's own facts not yet seen, as printed: kept in the log even when the
    /// platform's reports are left out, since a `wait_until` is often ended by one of them.
    scripted: Vec<String>,
}

/// The figures of a run: the authors' (Patra et al.) success ratio, retry ratio and efficiency,
/// and the project's earlier counts beside them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Metrics {
    /// External tasks and events read.
    pub tasks: u32,
    /// Of those, accomplished.
    pub accomplished: u32,
    /// `Retry` pops, every pop of a failure cascading up a stack counted (the earlier count).
    pub retries: u32,
    /// Retries as the authors count them: a failed method replaced by another candidate.
    pub retried: u32,
    /// Commands triggered (each costing 1: the earlier efficiency's cost).
    pub commands: u32,
    /// The commands' declared costs, a failed command and a body's `fail` costing
    /// [`crate::upom::FAILED_COMMAND_COST`].
    pub cost: u32,
}

impl Metrics {
    /// Accomplished / external tasks.
    pub fn success_ratio(&self) -> f64 {
        ratio(self.accomplished, self.tasks)
    }

    /// Retry calls per external task.
    pub fn retry_ratio(&self) -> f64 {
        ratio(self.retries, self.tasks)
    }

    /// 1 / total command cost (0 when nothing was done).
    pub fn efficiency(&self) -> f64 {
        ratio(1, self.commands)
    }

    /// The authors' retries per external task: only retries with another candidate.
    pub fn authors_retry_ratio(&self) -> f64 {
        ratio(self.retried, self.tasks)
    }

    /// The authors' efficiency: 1 / the declared cost for an accomplished task, 0 for a failed
    /// one. Over several tasks, whose costs the run does not split, it is the accomplished share
    /// times 1 / the run's cost, which is their mean when there is one task.
    pub fn authors_efficiency(&self) -> f64 {
        self.success_ratio() * ratio(1, self.cost)
    }
}

fn ratio(a: u32, b: u32) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

impl std::fmt::Display for Metrics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "success ratio {:.2} ({}/{}), retry ratio {:.2} ({} retries; {} pops), efficiency {:.3} (cost {}; 1/{} commands)",
            self.success_ratio(),
            self.accomplished,
            self.tasks,
            self.authors_retry_ratio(),
            self.retried,
            self.retries,
            self.authors_efficiency(),
            self.cost,
            self.commands
        )
    }
}

impl Recorder {
    /// A recorder that leaves platform facts out of the log.
    pub fn new() -> Self {
        Recorder::default()
    }

    /// This recorder, printing the platform's failure codes with `names` (a domain simulator's
    /// `reason::name`).
    pub fn with_code_names(mut self, names: CodeNames) -> Self {
        self.names = Some(names);
        self
    }

    /// This recorder, keeping in the log the facts `scripted` (a scenario's exogenous facts, as
    /// printed), each the first time the engine reads it, marked `(from the scenario)`.
    pub fn showing(mut self, scripted: impl IntoIterator<Item = String>) -> Self {
        self.scripted = scripted.into_iter().collect();
        self
    }

    fn names(&self) -> CodeNames {
        self.names.unwrap_or(no_names)
    }

    /// Adds `line` to the log at the current tick: what a watcher beside the engine saw
    /// (see `run::diverge`).
    pub fn note(&mut self, line: String) {
        self.lines.push((self.tick, line));
    }

    /// The log lines, without ticks.
    pub fn lines(&self) -> Vec<&str> {
        self.lines.iter().map(|(_, l)| l.as_str()).collect()
    }

    /// The log lines with their ticks.
    pub fn stamped(&self) -> &[(u32, String)] {
        &self.lines
    }

    /// The log, one line per event, each stamped with its tick.
    pub fn log(&self) -> String {
        let mut out = String::new();
        for (t, l) in &self.lines {
            let _ = writeln!(out, "[t={t:>2}] {l}");
        }
        out
    }

    /// The refinement tree of every stack, in the order the stacks were created.
    pub fn tree(&self) -> String {
        let mut out = String::new();
        for (_, root) in &self.roots {
            self.draw(*root, "", "", &mut out);
        }
        out
    }

    fn draw(&self, n: usize, first: &str, rest: &str, out: &mut String) {
        let (label, children) = match &self.nodes[n] {
            Node::Task {
                label,
                outcome,
                children,
            } => {
                let tail = outcome.map(|o| format!("  [{o}]")).unwrap_or_default();
                (format!("{label}{tail}"), children.as_slice())
            }
            Node::Method {
                label,
                end,
                children,
            } => {
                let tail = end.as_ref().map(|e| format!("  [{e}]")).unwrap_or_default();
                (format!("{label}{tail}"), children.as_slice())
            }
            Node::Leaf { label, status } => {
                let tail = status
                    .as_ref()
                    .map(|s| format!("  [{s}]"))
                    .unwrap_or_default();
                (format!("{label}{tail}"), &[][..])
            }
        };
        let _ = writeln!(out, "{first}{label}");
        for (k, c) in children.iter().enumerate() {
            let last = k + 1 == children.len();
            let (f, r) = if last {
                ("└─ ", "   ")
            } else {
                ("├─ ", "│  ")
            };
            self.draw(*c, &format!("{rest}{f}"), &format!("{rest}{r}"), out);
        }
    }

    fn add(&mut self, node: Node) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    fn child(&mut self, parent: usize, node: usize) {
        match &mut self.nodes[parent] {
            Node::Task { children, .. } | Node::Method { children, .. } => children.push(node),
            Node::Leaf { .. } => {}
        }
    }

    fn top_method(&self, stack: StackId) -> Option<usize> {
        self.paths
            .get(&stack)
            .and_then(|p| p.last())
            .map(|(_, m)| *m)
    }

    fn end_top(&mut self, stack: StackId, end: String) {
        if let Some(m) = self.top_method(stack) {
            if let Node::Method { end: e, .. } = &mut self.nodes[m] {
                if e.is_none() {
                    *e = Some(end);
                }
            }
        }
    }

    /// A leaf `label` (with `status`) under the method on top of `stack`, if it has one.
    fn leaf(&mut self, stack: StackId, label: String, status: Option<String>) -> usize {
        let leaf = self.add(Node::Leaf { label, status });
        if let Some(m) = self.top_method(stack) {
            self.child(m, leaf);
        }
        leaf
    }

    /// The status of command `id` of `stack`, written on its leaf.
    fn command_status(&mut self, stack: StackId, id: u16, status: String) {
        if let Some(&leaf) = self.commands.get(&(stack, id)) {
            if let Node::Leaf { status: s, .. } = &mut self.nodes[leaf] {
                *s = Some(status);
            }
        }
    }

    /// The tree grown by one event.
    fn grow<D: Domain>(&mut self, event: &Event<'_, D>) {
        match event {
            Event::Push {
                stack,
                depth,
                task,
                method,
                retry,
            } => self.push(*stack, *depth, task.to_string(), method.to_string(), *retry),
            Event::Trigger { stack, id, command } => {
                let leaf = self.leaf(*stack, command.to_string(), None);
                self.commands.insert((*stack, id.0), leaf);
            }
            Event::Status { stack, id, status } => {
                let names = self.names();
                let text = match status {
                    Status::Running => "running".to_string(),
                    other => other.named(names).to_string(),
                };
                self.command_status(*stack, id.0, text);
            }
            Event::Assign { stack, fact } => {
                self.leaf(*stack, format!("{fact}"), Some("assigned".into()));
            }
            Event::Fail { stack, failure, .. } => {
                self.end_top(*stack, format!("failed: {failure}"))
            }
            Event::NoCandidate { stack, task } => {
                self.leaf(*stack, task.to_string(), Some("no candidate".into()));
                self.end_top(*stack, "failed".into());
            }
            Event::TriggerFailed {
                stack,
                command,
                error,
            } => {
                self.leaf(*stack, command.to_string(), Some(error.to_string()));
            }
            Event::Retry { stack, .. } => {
                self.end_top(*stack, "failed".into());
                // The entry is popped; a Push by Retry that follows hangs under the same task.
                if let Some((task, _)) = self.paths.get_mut(stack).and_then(|p| p.pop()) {
                    self.retried.insert(*stack, task);
                }
            }
            Event::GoalReached { stack, task } => self.goal_reached(*stack, &task.to_string()),
            Event::Split {
                stack,
                first,
                count,
            } => self.split(*stack, *first, *count),
            Event::Joined { stack } => self.end_top(*stack, "done".into()),
            Event::Suspended { stack, suspended } => {
                let label = if *suspended {
                    "(suspended)"
                } else {
                    "(resumed)"
                };
                self.leaf(*stack, label.into(), None);
            }
            Event::Cancel { stack, id } => self.command_status(*stack, id.0, "cancelled".into()),
            Event::Pop { stack, .. } => {
                self.end_top(*stack, "done".into());
                if let Some(p) = self.paths.get_mut(stack) {
                    p.pop();
                }
            }
            Event::Outcome {
                stack,
                task,
                outcome,
            } => self.outcome(*stack, task.to_string(), *outcome),
            _ => {}
        }
    }

    /// A method instance pushed on `stack` at `depth`: under its task's node, a new one, or
    /// the one a `Retry` popped it from.
    fn push(&mut self, stack: StackId, depth: usize, task: String, method: String, retry: bool) {
        let method_node = self.add(Node::Method {
            label: method,
            end: None,
            children: Vec::new(),
        });
        let base = self.bases.get(&stack).copied().unwrap_or(0);
        self.paths.entry(stack).or_default().truncate(depth + base);
        let retried = if retry {
            self.retried.remove(&stack)
        } else {
            None
        };
        let task_node = match retried {
            Some(t) => t,
            None => {
                let t = self.add(Node::Task {
                    label: task,
                    outcome: None,
                    children: Vec::new(),
                });
                let path = self.paths.entry(stack).or_default();
                match path.last() {
                    Some(&(_, parent)) => self.child(parent, t),
                    None => self.roots.push((stack, t)),
                }
                t
            }
        };
        self.child(task_node, method_node);
        self.paths
            .entry(stack)
            .or_default()
            .push((task_node, method_node));
    }

    /// The goal `task` reached on `stack`: its entry and those above it end; a goal that held
    /// before it was refined shows as a leaf.
    fn goal_reached(&mut self, stack: StackId, task: &str) {
        let path = self.paths.get(&stack).cloned().unwrap_or_default();
        let goal = path.iter().position(
            |(t, _)| matches!(&self.nodes[*t], Node::Task { label, .. } if label == task),
        );
        let Some(k) = goal else {
            self.leaf(stack, task.to_string(), Some("holds already".into()));
            return;
        };
        for (_, m) in &path[k..] {
            if let Node::Method { end, .. } = &mut self.nodes[*m] {
                end.get_or_insert_with(|| "goal reached".into());
            }
        }
        if let Some(p) = self.paths.get_mut(&stack) {
            p.truncate(k);
        }
    }

    /// `count` branches of `stack`, sub-stacks from `first` on, each under the method on top.
    fn split(&mut self, stack: StackId, first: StackId, count: u8) {
        let parent = self.top_method(stack);
        for k in 0..u16::from(count) {
            let sub = StackId(first.0 + k);
            let node = self.add(Node::Method {
                label: format!("branch {} ({sub})", k + 1),
                end: None,
                children: Vec::new(),
            });
            if let Some(m) = parent {
                self.child(m, node);
            }
            self.paths.insert(sub, vec![(node, node)]);
            self.bases.insert(sub, 1);
        }
    }

    /// A task's outcome: on its root, or a root of its own for a task answered at once.
    fn outcome(&mut self, stack: Option<StackId>, task: String, outcome: Outcome) {
        match stack {
            Some(s) => {
                if let Some((_, root)) = self.roots.iter().find(|(id, _)| *id == s) {
                    if let Node::Task { outcome: o, .. } = &mut self.nodes[*root] {
                        *o = Some(outcome);
                    }
                }
            }
            None => {
                let t = self.add(Node::Task {
                    label: task,
                    outcome: Some(outcome),
                    children: Vec::new(),
                });
                self.roots.push((StackId(u16::MAX), t));
            }
        }
    }
}

impl<D: Domain> Trace<D> for Recorder {
    fn tick(&mut self, now: u32) {
        self.tick = now;
    }

    fn record(&mut self, event: &Event<'_, D>) {
        self.grow(event);
        match event {
            Event::Read { .. } => self.metrics.tasks += 1,
            Event::Retry { .. } => self.metrics.retries += 1,
            Event::Push { retry: true, .. } => self.metrics.retried += 1,
            Event::Trigger {
                stack, id, command, ..
            } => {
                self.metrics.commands += 1;
                self.costs.insert((*stack, id.0), D::cost(command));
            }
            Event::TriggerFailed { .. } => self.metrics.cost += crate::upom::FAILED_COMMAND_COST,
            // A body's `fail` is the authors' `fail` command, which costs as a failed one (as in
            // `upom::Metrics`).
            Event::Fail {
                failure: Failure::Fail,
                ..
            } => self.metrics.cost += crate::upom::FAILED_COMMAND_COST,
            Event::Status {
                stack, id, status, ..
            } => self.metrics.cost += command_cost(&mut self.costs, (*stack, id.0), status),
            Event::Outcome {
                outcome: Outcome::Accomplished,
                ..
            } => self.metrics.accomplished += 1,
            _ => {}
        }
        if let Event::Fact {
            fact,
            result: Ok(()),
        } = event
        {
            if !self.facts_in_log {
                let text = fact.to_string();
                let Some(k) = self.scripted.iter().position(|s| *s == text) else {
                    return;
                };
                self.scripted.remove(k);
                self.lines
                    .push((self.tick, format!("fact {text} (from the scenario)")));
                return;
            }
        }
        self.lines
            .push((self.tick, describe_named(event, self.names())));
    }
}

/// What a command's status adds to the run's cost: its declared cost when done,
/// [`crate::upom::FAILED_COMMAND_COST`] when failed, nothing while it runs.
fn command_cost(
    costs: &mut BTreeMap<(StackId, u16), u16>,
    key: (StackId, u16),
    status: &Status,
) -> u32 {
    match status {
        Status::Running => 0,
        Status::Done => u32::from(costs.remove(&key).unwrap_or(1)),
        Status::Failed(_) => {
            costs.remove(&key);
            crate::upom::FAILED_COMMAND_COST
        }
    }
}
