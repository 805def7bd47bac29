//! Scenarios as a file a user writes without Rust: TOML, one `[[scenario]]` table each.
//!
//! ```toml
//! [[scenario]]
//! name = "evening"
//! about = "the beans; the first fill fails"
//! truth = ["can(rover) = 0"]        # the true world's facts, on top of the declared defaults
//! known = []                        # what the actor knows at the start, the same way
//! tasks = [{ at = 0, task = "water(rover, beans)" }]
//! facts = [{ at = 30, fact = "watered(roses) = true" }]   # told at a tick
//! failures = [{ command = "fill(rover, north_tap)", occurrence = 1, code = 1 }]
//! ```
//!
//! Tasks, facts and commands are written as the log writes them (`water(rover, beans)`,
//! `at(rover) = shed`; spaces do not matter) and found among the values the domain's own wire
//! codec decodes (as the hostile campaign's pool draws them: every object, small integers and a
//! byte's edges). A failure makes the `occurrence`-th trigger of the command fail with the
//! world's code `code` (`Reason::Platform`). The true world is made from the truth by the
//! function the CLI is given for the hostile campaign (`believed`). An error names the file,
//! the line and the column.

use super::{Lines, Scenario};
use crate::hostile::enumerate;
use rae_core::acting::sim::{Fault, Script, World};
use rae_core::wire::{Codec, WireDomain};
use rae_core::{Domain, Reason};
use serde::Deserialize;
use std::collections::HashMap;
use std::fmt;
use toml::Spanned;

/// A scenario file that could not be read: where, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// The file, as it was named.
    pub path: String,
    /// The line, from 1 (0 when the file could not be read at all).
    pub line: usize,
    /// The column, from 1.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.path, self.line, self.column, self.message
        )
    }
}

impl std::error::Error for Error {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entries {
    scenario: Vec<Entry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    name: Spanned<String>,
    #[serde(default)]
    about: String,
    #[serde(default)]
    truth: Vec<Spanned<String>>,
    #[serde(default)]
    known: Vec<Spanned<String>>,
    #[serde(default)]
    tasks: Vec<TaskAt>,
    #[serde(default)]
    facts: Vec<FactAt>,
    #[serde(default)]
    failures: Vec<Failure>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskAt {
    at: u32,
    task: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FactAt {
    at: u32,
    fact: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Failure {
    command: Spanned<String>,
    #[serde(default = "first")]
    occurrence: u16,
    code: u8,
}

fn first() -> u16 {
    1
}

/// Reads the scenario file at `path` ([`parse`]).
pub fn read<D: WireDomain, W: World<D> + Clone>(
    path: &str,
    domain: &str,
    believed: fn(&D::State) -> W,
) -> Result<Vec<Scenario<D, W>>, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error {
        path: path.to_string(),
        line: 0,
        column: 0,
        message: e.to_string(),
    })?;
    parse(&text, path, domain, believed)
}

/// The scenarios of `text`, the file `path` (named in errors), of the domain the CLI calls
/// `domain` (named in errors too), each world made from its truth by `believed`. The lists
/// live as long as the program (a scenario's script borrows them for `'static`): read a file
/// once.
pub fn parse<D: WireDomain, W: World<D> + Clone>(
    text: &str,
    path: &str,
    domain: &str,
    believed: fn(&D::State) -> W,
) -> Result<Vec<Scenario<D, W>>, Error> {
    let at = located(text, path);
    let entries: Entries = toml::from_str(text)
        .map_err(|e| at(e.span().unwrap_or(0..0), e.message().trim_end().to_string()))?;
    let words = Words::<D>::new();
    let mut scenarios = Vec::new();
    for e in entries.scenario {
        let find = |kind: &str, s: &Spanned<String>| {
            words
                .find(domain, kind, s.get_ref())
                .map_err(|m| at(s.span(), m))
        };
        let facts = |list: &[Spanned<String>]| -> Result<Vec<D::Fact>, Error> {
            list.iter()
                .map(|s| find("fact", s).and_then(|w| w.fact(s, &at)))
                .collect()
        };
        let mut truth = D::State::default();
        let mut truth_lines = Vec::new();
        for (f, s) in facts(&e.truth)?.iter().zip(&e.truth) {
            D::apply(&mut truth, f).map_err(|r| at(s.span(), format!("{r:?}")))?;
            let text: &'static str = Box::leak(f.to_string().into_boxed_str());
            truth_lines.push((text, at(s.span(), String::new()).line));
        }
        let known = facts(&e.known)?;
        let line = |s: &Spanned<String>| at(s.span(), String::new()).line;
        let tasks = e.tasks.iter().map(|t| {
            let task = find("task", &t.task)?.task(&t.task, &at)?;
            Ok((t.at, task, line(&t.task)))
        });
        let (tasks, task_lines) = in_tick_order(tasks)?;
        let told = e.facts.iter().map(|f| {
            let fact = find("fact", &f.fact)?.fact(&f.fact, &at)?;
            Ok((f.at, fact, line(&f.fact)))
        });
        let (told, fact_lines) = in_tick_order(told)?;
        let lines = Lines {
            file: Box::leak(path.to_string().into_boxed_str()),
            start: e.known.first().map_or_else(|| line(&e.name), line),
            known: leak(e.known.iter().map(line).collect()),
            truth: leak(truth_lines),
            tasks: task_lines,
            facts: fact_lines,
        };
        let limit = rae_core::acting::sim::MAX_FAULTS;
        if let Some(f) = e.failures.get(limit) {
            return Err(at(
                f.command.span(),
                format!(
                    "scenario `{}` scripts {} failures, more than the {limit} a scenario may hold: this one and those after it would never be played",
                    e.name.get_ref(),
                    e.failures.len()
                ),
            ));
        }
        let mut faults = Vec::new();
        for f in &e.failures {
            faults.push(Fault {
                command: find("command", &f.command)?.command(&f.command, &at)?,
                occurrence: f.occurrence,
                reason: Reason::Platform(f.code),
            });
        }
        let name: &'static str = Box::leak(e.name.into_inner().into_boxed_str());
        let about: &'static str = Box::leak(e.about.into_boxed_str());
        scenarios.push(Scenario {
            name,
            about,
            known: leak(known),
            world: believed(&truth),
            script: Script {
                tasks,
                faults: leak(faults),
                facts: told,
                controls: &[],
            },
            lines,
        });
    }
    Ok(scenarios)
}

/// The error `message` at `span` of `text`, the file `path`: its line and column.
fn located<'t>(
    text: &'t str,
    path: &'t str,
) -> impl Fn(std::ops::Range<usize>, String) -> Error + 't {
    move |span, message| {
        let before = &text[..span.start.min(text.len())];
        Error {
            path: path.to_string(),
            line: before.matches('\n').count() + 1,
            column: before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            message,
        }
    }
}

/// A timed list as the simulator plays it, in tick order (a stable sort: the file's order at a
/// tick), and the line of each entry; or the first entry's error.
type Timed<T> = (&'static [(u32, T)], &'static [usize]);

fn in_tick_order<T>(
    entries: impl Iterator<Item = Result<(u32, T, usize), Error>>,
) -> Result<Timed<T>, Error> {
    let mut list = entries.collect::<Result<Vec<_>, _>>()?;
    list.sort_by_key(|(t, ..)| *t);
    let lines = list.iter().map(|(.., l)| *l).collect();
    let list = list.into_iter().map(|(t, x, _)| (t, x)).collect();
    Ok((leak(list), leak(lines)))
}

/// A list that lives as long as the program, as a scenario's script borrows its lists.
fn leak<T>(list: Vec<T>) -> &'static [T] {
    Box::leak(list.into_boxed_slice())
}

/// One value found by its text.
enum Word<D: Domain> {
    Task(D::Task),
    Fact(D::Fact),
    Command(D::Command),
}

type At<'a> = dyn Fn(std::ops::Range<usize>, String) -> Error + 'a;

impl<D: Domain> Word<D> {
    /// `task`, `fact` or `command`, as the errors name them.
    fn kind(&self) -> &'static str {
        match self {
            Word::Task(_) => "task",
            Word::Fact(_) => "fact",
            Word::Command(_) => "command",
        }
    }

    fn task(&self, s: &Spanned<String>, at: &At<'_>) -> Result<D::Task, Error> {
        match self {
            Word::Task(t) => Ok(t.clone()),
            _ => Err(at(s.span(), format!("`{}` is not a task", s.get_ref()))),
        }
    }

    fn fact(&self, s: &Spanned<String>, at: &At<'_>) -> Result<D::Fact, Error> {
        match self {
            Word::Fact(f) => Ok(f.clone()),
            _ => Err(at(s.span(), format!("`{}` is not a fact", s.get_ref()))),
        }
    }

    fn command(&self, s: &Spanned<String>, at: &At<'_>) -> Result<D::Command, Error> {
        match self {
            Word::Command(c) => Ok(c.clone()),
            _ => Err(at(s.span(), format!("`{}` is not a command", s.get_ref()))),
        }
    }
}

/// Every task, fact and command of the domain the wire codec decodes, by its text without
/// spaces.
struct Words<D: Domain> {
    by_text: HashMap<String, Word<D>>,
}

/// Values of one variant enumerated at most: enough for every object of a few parameters.
const CAP: usize = 1 << 14;

fn key(text: &str) -> String {
    text.chars().filter(|c| !c.is_whitespace()).collect()
}

impl<D: WireDomain> Words<D> {
    fn new() -> Self {
        let mut by_text = HashMap::new();
        for t in enumerate(CAP, <D::Task as Codec>::decode)
            .into_iter()
            .flatten()
        {
            by_text.insert(key(&t.to_string()), Word::Task(t));
        }
        for f in enumerate(CAP, <D::Fact as Codec>::decode)
            .into_iter()
            .flatten()
        {
            by_text.insert(key(&f.to_string()), Word::Fact(f));
        }
        for c in enumerate(CAP, <D::Command as Codec>::decode)
            .into_iter()
            .flatten()
        {
            by_text.insert(key(&c.to_string()), Word::Command(c));
        }
        Words { by_text }
    }

    /// The value written `text`, or why not, in the words of domain `domain` (its name as
    /// the CLI calls it): the values of the kind asked nearest to it, by the edit distance of
    /// their names first (a misspelled name), then of their whole text (a wrong argument).
    fn find(&self, domain: &str, kind: &str, text: &str) -> Result<&Word<D>, String> {
        let k = key(text);
        if let Some(w) = self.by_text.get(&k) {
            return Ok(w);
        }
        let name_of = |t: &str| t.split(['(', '=']).next().unwrap_or("").to_string();
        let name = name_of(&k);
        let mut like: Vec<&String> = self
            .by_text
            .iter()
            .filter(|(_, w)| w.kind() == kind)
            .map(|(t, _)| t)
            .collect();
        like.sort_by_key(|t| (distance(&name_of(t), &name), distance(t, &k), t.as_str()));
        let quoted = |list: &[&String]| {
            list.iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let hint = match like.first() {
            Some(near) if name_of(near) == name => {
                let same: Vec<&String> = like
                    .iter()
                    .copied()
                    .filter(|t| name_of(t) == name)
                    .collect();
                format!(
                    "no such {kind} of the {domain} domain; {} like it, such as {}",
                    same.len(),
                    quoted(&same[..same.len().min(3)])
                )
            }
            // A name a few letters away: a misspelling.
            Some(near) if distance(&name_of(near), &name) <= (name.len() / 3).max(2) => format!(
                "the {domain} domain has no {kind} named `{name}`; did you mean `{}` (such as \
                 `{near}`)?",
                name_of(near)
            ),
            _ => {
                let mut names: Vec<String> = like.iter().map(|t| name_of(t)).collect();
                names.sort();
                names.dedup();
                let names: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
                format!(
                    "the {domain} domain has no {kind} named `{name}`; its {kind}s: {}",
                    if names.is_empty() {
                        "none".to_string()
                    } else {
                        names.join(", ")
                    }
                )
            }
        };
        Err(format!("`{text}`: {hint}"))
    }
}

/// Every task, fact and command of domain `D` found by its text, as a scenario file writes
/// them (`fetch(r1, c2)`; spaces do not matter): for a tool that reads values at run time (the
/// gateway's tasks), with the same nearest-name hints as a scenario file's errors.
pub struct Lexicon<D: Domain>(Words<D>);

impl<D: WireDomain> Lexicon<D> {
    /// Every value the domain's wire codec decodes, by its text.
    pub fn new() -> Self {
        Lexicon(Words::new())
    }

    /// The task written `text`, or why not, in the words of the domain the CLI calls `domain`.
    pub fn task(&self, domain: &str, text: &str) -> Result<D::Task, String> {
        match self.0.find(domain, "task", text)? {
            Word::Task(t) => Ok(t.clone()),
            w => Err(format!("`{text}` is a {}, not a task", w.kind())),
        }
    }

    /// The command written `text` (`move_to(r1, loc2)`), or why not.
    pub fn command(&self, domain: &str, text: &str) -> Result<D::Command, String> {
        match self.0.find(domain, "command", text)? {
            Word::Command(c) => Ok(c.clone()),
            w => Err(format!("`{text}` is a {}, not a command", w.kind())),
        }
    }

    /// The fact written `text` (`loc(r1) = loc2`), or why not.
    pub fn fact(&self, domain: &str, text: &str) -> Result<D::Fact, String> {
        match self.0.find(domain, "fact", text)? {
            Word::Fact(f) => Ok(f.clone()),
            w => Err(format!("`{text}` is a {}, not a fact", w.kind())),
        }
    }
}

impl<D: WireDomain> Default for Lexicon<D> {
    fn default() -> Self {
        Self::new()
    }
}

/// The edit distance between `a` and `b`: the fewest characters inserted, deleted, replaced
/// or swapped with a neighbour to make one the other (`pakcing` is 1 from `packing`).
fn distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    // Three rows of the table: two back, for a swap.
    let mut before: Vec<usize> = vec![0; b.len() + 1];
    let mut last: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut row = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            row[j] = (last[j] + 1).min(row[j - 1] + 1).min(last[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                row[j] = row[j].min(before[j - 2] + 1);
            }
        }
        before = std::mem::replace(&mut last, row);
    }
    last[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use domains::fetch::sim::FetchWorld;
    use domains::fetch::{Domain as Fetch, State};

    fn believed(xi: &State) -> FetchWorld {
        let mut w = FetchWorld::new(&[]);
        w.truth = xi.clone();
        w
    }

    fn parsed(text: &str) -> Result<Vec<Scenario<Fetch, FetchWorld>>, Error> {
        parse(text, "s.toml", "fetching", believed)
    }

    /// The error reading `text` gives.
    fn error(text: &str) -> Error {
        match parsed(text) {
            Ok(_) => panic!("read without an error:\n{text}"),
            Err(e) => e,
        }
    }

    #[test]
    fn a_file_is_the_scenario_it_says() {
        let text = r#"
[[scenario]]
name = "found"
about = "c2 at loc3"
truth = ["pos(c2) = loc3"]
tasks = [{ at = 0, task = "fetch(r1,c2)" }]
failures = [{ command = "perceive(loc1)", code = 9 }]
"#;
        let s = &parsed(text).unwrap()[0];
        assert_eq!((s.name, s.about), ("found", "c2 at loc3"));
        let fetch = domains::fetch::Task::Fetch {
            r: domains::fetch::R1,
            c: domains::fetch::C2,
        };
        assert_eq!(s.script.tasks, &[(0, fetch)]);
        assert_eq!(s.script.faults.len(), 1);
        assert_eq!(s.script.faults[0].occurrence, 1);
        assert_eq!(s.script.faults[0].reason, Reason::Platform(9));
        assert_eq!(
            format!("{:?}", s.world.truth.pos(domains::fetch::C2)),
            format!("{:?}", Some(domains::fetch::LOC3))
        );
        // And it acts: the scripted failure of perceive(loc1) fails the fetch, as the slides'.
        let report = s.act(&mut rae_core::FirstApplicable, 200);
        assert_eq!(report.outcomes, (0, 1), "{}", report.recorder.log());
        assert!(report.recorder.log().contains("failure"));
    }

    #[test]
    fn a_late_entry_and_a_bad_fact_name_their_lines_in_tick_order() {
        // Tasks are played in tick order, and each keeps its own line through the sort.
        let text = "[[scenario]]\nname = \"x\"\ntasks = [\n  { at = 300, task = \"fetch(r1, c2)\" },\n  { at = 0, task = \"fetch(r1, c1)\" },\n]\nfacts = [\n  { at = 5, fact = \"loc(r1) = c2\" },\n]\n";
        let s = &parsed(text).unwrap()[0];
        let late = s.too_late(200);
        assert_eq!(late.len(), 1, "{late:?}");
        assert!(
            late[0].starts_with("s.toml:4: scenario `x`: the task `fetch(r1, c2)` at tick 300"),
            "{}",
            late[0]
        );
        let misfits = s.misfits();
        assert_eq!(misfits.len(), 1, "{misfits:?}");
        assert!(
            misfits[0].starts_with("s.toml:8: scenario `x`: the fact at tick 5"),
            "{}",
            misfits[0]
        );
    }

    #[test]
    fn what_the_engine_is_not_told_is_named_where_it_would_be() {
        let text = "[[scenario]]\nname = \"x\"\ntruth = [\"loc(r1) = loc2\"]\n";
        let s = &parsed(text).unwrap()[0];
        let untold = s.untold();
        assert_eq!(untold.len(), 1, "{untold:?}");
        assert!(
            untold[0].starts_with("s.toml:3: scenario `x`: the world starts with loc(r1) = loc2"),
            "{}",
            untold[0]
        );
        // Named at the truth's line that gives the value.
        let text = "[[scenario]]\nname = \"x\"\ntruth = [\n  \"pos(c1) = loc1\",\n  \"loc(r1) = loc2\",\n]\n";
        let untold = parsed(text).unwrap()[0].untold();
        assert_eq!(untold.len(), 1, "{untold:?}");
        assert!(untold[0].starts_with("s.toml:5: "), "{untold:?}");
    }

    #[test]
    fn an_unknown_task_is_an_error_at_its_line_and_column() {
        let text =
            "[[scenario]]\nname = \"x\"\ntasks = [\n  { at = 0, task = \"fetch(r1, c9)\" },\n]\n";
        let e = error(text);
        assert_eq!((e.line, e.column), (4, 20), "{e}");
        assert!(
            e.to_string().starts_with("s.toml:4:20: `fetch(r1, c9)`"),
            "{e}"
        );
        assert!(e.message.contains("such as `fetch(r1,c1)`"), "{e}");
        let e =
            error("[[scenario]]\nname = \"x\"\ntasks = [{ at = 0, task = \"fetc(r1, c1)\" }]\n");
        assert!(e.message.contains("no task named `fetc`"), "{e}");
        assert_eq!(e.line, 3, "{e}");
    }

    #[test]
    fn a_misspelled_name_is_answered_with_the_nearest_name_and_the_clis_domain_name() {
        // Two letters swapped: the name it was meant to be, not a value of another task.
        let e =
            error("[[scenario]]\nname = \"x\"\ntasks = [{ at = 0, task = \"fecth(r1, c2)\" }]\n");
        assert!(
            e.message.ends_with(
                "the fetching domain has no task named `fecth`; did you mean `fetch` (such as \
                 `fetch(r1,c2)`)?"
            ),
            "{e}"
        );
        // A wrong argument: the values of that name nearest to it first.
        let e =
            error("[[scenario]]\nname = \"x\"\ntasks = [{ at = 0, task = \"fetch(r1, c8)\" }]\n");
        assert!(
            e.message.contains("no such task of the fetching domain"),
            "{e}"
        );
        // A name far from any: the task names listed.
        let e =
            error("[[scenario]]\nname = \"x\"\ntasks = [{ at = 0, task = \"zzzzzzzz(r1)\" }]\n");
        assert!(e.message.contains("its tasks: `"), "{e}");
        assert!(e.message.contains("`fetch`"), "{e}");
        assert!(!e.message.contains("`pos`"), "facts are not tasks: {e}");
        assert_eq!(distance("pakcing", "packing"), 1);
        assert_eq!(distance("bring", "packing"), 4);
        assert_eq!(distance("", "abc"), 3);
    }

    #[test]
    fn more_failures_than_the_simulator_plays_is_an_error_at_the_first_too_many() {
        let limit = rae_core::acting::sim::MAX_FAULTS;
        let list = |n: usize| -> String {
            (1..=n)
                .map(|k| {
                    format!("  {{ command = \"perceive(loc1)\", occurrence = {k}, code = 9 }},\n")
                })
                .collect()
        };
        let text = |n| {
            format!(
                "[[scenario]]\nname = \"many\"\nfailures = [\n{}]\n",
                list(n)
            )
        };
        assert_eq!(parsed(&text(limit)).unwrap()[0].script.faults.len(), limit);
        let e = error(&text(limit + 1));
        // The failures start on line 4: the first one too many is on line 4 + limit.
        assert_eq!(e.line, 4 + limit, "{e}");
        assert!(
            e.message.starts_with(&format!(
                "scenario `many` scripts {} failures, more than the {limit} a scenario may hold",
                limit + 1
            )),
            "{e}"
        );
    }

    #[test]
    fn a_fact_where_a_task_is_asked_is_an_error() {
        let e =
            error("[[scenario]]\nname = \"x\"\ntasks = [{ at = 0, task = \"pos(c2) = loc3\" }]\n");
        assert!(e.message.contains("is not a task"), "{e}");
    }

    #[test]
    fn a_syntax_error_or_an_unknown_key_names_the_line() {
        let e = error("[[scenario]]\nname = \"x\"\ntasks = [{ at = 0, task = }]\n");
        assert_eq!(e.line, 3, "{e}");
        let e = error("[[scenario]]\nname = \"x\"\nwhen = 3\n");
        assert_eq!(e.line, 3, "{e}");
        assert!(e.message.contains("unknown field `when`"), "{e}");
    }
}
