//! The encoding on the key expressions, derived from the domain: JSON whose names are the
//! DSL's own. A task, a command or a fact is written as the log writes it (`fetch(r1, c2)`,
//! `loc(r1) = loc2`) and split into its name and its arguments, each argument the object's
//! name or the number:
//!
//! ```json
//! {"task": "fetch", "args": ["r1", "c2"]}
//! {"command": "move_to", "args": ["r1", "loc1"], "id": 0}
//! {"fact": "loc", "args": ["r1"], "value": "loc1"}
//! ```
//!
//! A task is read back from that form, from the text as a JSON string (`"fetch(r1, c2)"`), or
//! from the bare text, and found among the domain's values by [`Lexicon`], so a misspelled name
//! is answered with the nearest. `docs/gateway.md` lists every message.

use rae_core::wire::WireDomain;
use rae_core::{Domain, Outcome, Reason, Status};
use rae_host::scenario::file::Lexicon;
use serde_json::{json, Map, Value};

/// `name(a, b)` split: the name, then each argument as a JSON string, or number where it is
/// one. Text without parentheses is a name alone.
fn call(text: &str) -> (String, Vec<Value>) {
    let Some((name, rest)) = text.split_once('(') else {
        return (text.trim().to_string(), Vec::new());
    };
    let inner = rest.rsplit_once(')').map_or(rest, |(i, _)| i);
    let args = inner
        .split(',')
        .map(str::trim)
        .filter(|a| !a.is_empty())
        .map(|a| match a.parse::<i64>() {
            Ok(n) => Value::from(n),
            Err(_) => Value::from(a),
        })
        .collect();
    (name.trim().to_string(), args)
}

/// `{"<kind>": name, "args": [...]}` of a value written `text`.
fn named(kind: &str, text: &str) -> Map<String, Value> {
    let (name, args) = call(text);
    let mut m = Map::new();
    m.insert(kind.into(), name.into());
    m.insert("args".into(), args.into());
    m
}

/// A task as JSON: `{"task": name, "args": [...]}`.
pub fn task<D: Domain>(task: &D::Task) -> Value {
    Value::Object(named("task", &task.to_string()))
}

/// A command the engine triggered, with its id: `{"command": name, "args": [...], "id": n}`.
pub fn command<D: Domain>(id: u16, command: &D::Command) -> Value {
    let mut m = named("command", &command.to_string());
    m.insert("id".into(), id.into());
    Value::Object(m)
}

/// A command's cancellation: `{"cancel": id}`.
pub fn cancel(id: u16) -> Value {
    json!({ "cancel": id })
}

/// A fact the platform told the engine: `{"fact": name, "args": [...], "value": v}`.
pub fn fact<D: Domain>(fact: &D::Fact) -> Value {
    let text = fact.to_string();
    let (lhs, value) = text.split_once('=').unwrap_or((&text, ""));
    let mut m = named("fact", lhs);
    let value = value.trim();
    m.insert(
        "value".into(),
        match value.parse::<i64>() {
            Ok(n) => n.into(),
            Err(_) => match value {
                "true" => true.into(),
                "false" => false.into(),
                v => v.into(),
            },
        },
    );
    Value::Object(m)
}

/// A command's status: `{"id": n, "status": "running" | "done" | "failed", "why": ...}`.
pub fn status(id: u16, status: Status) -> Value {
    let (word, why) = match status {
        Status::Running => ("running", None),
        Status::Done => ("done", None),
        Status::Failed(r) => ("failed", Some(reason(r))),
    };
    json!({ "id": id, "status": word, "why": why })
}

/// A failure's reason in words: the core's own (`timeout`, `link lost`, `platform code 2`).
pub fn reason(r: Reason) -> String {
    r.to_string()
}

/// An outcome's word: `accomplished`, `failed to address`, `failed to accomplish`,
/// `cancelled`, `deadline missed`.
pub fn outcome_word(o: Outcome) -> &'static str {
    match o {
        Outcome::Accomplished => "accomplished",
        Outcome::FailedToAddress => "failed to address",
        Outcome::FailedToAccomplish => "failed to accomplish",
        Outcome::Cancelled => "cancelled",
        Outcome::DeadlineMissed => "deadline missed",
    }
}

/// A task's outcome, as published on `outcomes` and as a query's reply: the robot, the task,
/// the outcome, why its latest command failed (or `null`), and the id the client gave with
/// the task (or `null`).
pub fn outcome<D: Domain>(
    robot: &str,
    t: &D::Task,
    o: Outcome,
    why: Option<Reason>,
    id: &Value,
) -> Value {
    json!({
        "robot": robot,
        "task": task::<D>(t),
        "outcome": outcome_word(o),
        "why": why.map(reason),
        "id": id,
    })
}

/// The outcome word of a task refused because its robot has as many tasks open and waiting
/// as the gateway lets wait: it reached no controller, and may be sent again later.
pub const BUSY: &str = "busy";

/// A task refused because its robot is busy, in an outcome's shape (published on `outcomes`
/// and as a query's reply): `"outcome": "busy"`, `why` saying how many tasks the robot has.
pub fn busy<D: Domain>(robot: &str, t: &D::Task, waiting: usize, id: &Value) -> Value {
    json!({
        "robot": robot,
        "task": task::<D>(t),
        "outcome": BUSY,
        "why": format!("{robot} has {waiting} tasks open and waiting, its bound"),
        "id": id,
    })
}

/// What a client sent as a task, read: the task, and the id it gave (`null` if none).
#[derive(Debug)]
pub struct Asked<T> {
    /// The task.
    pub task: T,
    /// The client's id for it, echoed in the outcome.
    pub id: Value,
}

/// Reads a task sent as `{"task": name, "args": [...], "id": ...}`, as a JSON string of its
/// text, or as its bare text; `domain` names the domain in the error.
pub fn read_task<D: WireDomain>(
    lexicon: &Lexicon<D>,
    domain: &str,
    bytes: &[u8],
) -> Result<Asked<D::Task>, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "a task is UTF-8 text".to_string())?;
    let (written, id) = match serde_json::from_str::<Value>(text) {
        Ok(Value::Object(m)) => (
            written_of(&m, "task")?,
            m.get("id").cloned().unwrap_or(Value::Null),
        ),
        Ok(Value::String(s)) => (s, Value::Null),
        Ok(_) => return Err("a task is an object {\"task\": name, \"args\": [...]}".into()),
        Err(_) => (text.to_string(), Value::Null),
    };
    let task = lexicon.task(domain, &written)?;
    Ok(Asked { task, id })
}

/// Reads a command the engine triggered, `{"command": name, "args": [...], "id": n}`, as a
/// platform on another machine takes it from `commands`: its id and the command; `None` for a
/// cancellation (`{"cancel": n}`), given as the id alone.
pub fn read_command<D: WireDomain>(
    lexicon: &Lexicon<D>,
    domain: &str,
    v: &Value,
) -> Result<(u16, Option<D::Command>), String> {
    let id = |k: &str| {
        v.get(k)
            .and_then(Value::as_u64)
            .and_then(|n| u16::try_from(n).ok())
            .ok_or_else(|| format!("`{k}` is a command's id: {v}"))
    };
    if v.get("cancel").is_some() {
        return Ok((id("cancel")?, None));
    }
    let m = v.as_object().ok_or("a command is an object")?;
    let text = written_of(m, "command")?;
    Ok((id("id")?, Some(lexicon.command(domain, &text)?)))
}

/// Reads a status a platform on another machine puts on `statuses`: `{"id": n, "status":
/// "running" | "done" | "failed", "code": c}` (a failure's code, the platform's own; 0 unless
/// given).
pub fn read_status(v: &Value) -> Result<(u16, Status), String> {
    let id = v
        .get("id")
        .and_then(Value::as_u64)
        .and_then(|n| u16::try_from(n).ok())
        .ok_or_else(|| format!("a status names its command's `id`: {v}"))?;
    let code = v.get("code").and_then(Value::as_u64).unwrap_or(0);
    let status = match v.get("status").and_then(Value::as_str) {
        Some("running") => Status::Running,
        Some("done") => Status::Done,
        Some("failed") => Status::Failed(Reason::Platform(u8::try_from(code).unwrap_or(u8::MAX))),
        _ => return Err(format!("a status is running, done or failed: {v}")),
    };
    Ok((id, status))
}

/// A command's status as a platform puts it on `statuses`: [`status`], a failure with its code.
pub fn platform_status(id: u16, s: Status) -> Value {
    let mut v = status(id, s);
    if let Status::Failed(Reason::Platform(code)) = s {
        v["code"] = code.into();
    }
    v
}

/// Reads a fact a platform on another machine puts on `facts`: `{"fact": name, "args": [...],
/// "value": v}`, as [`fact`] writes it.
pub fn read_fact<D: WireDomain>(
    lexicon: &Lexicon<D>,
    domain: &str,
    v: &Value,
) -> Result<D::Fact, String> {
    let m = v.as_object().ok_or("a fact is an object")?;
    let lhs = written_of(m, "fact")?;
    let value = match m.get("value") {
        Some(Value::String(s)) => s.clone(),
        Some(Value::Number(n)) => n.to_string(),
        Some(Value::Bool(b)) => b.to_string(),
        _ => return Err(format!("a fact has a `value`: {v}")),
    };
    lexicon.fact(domain, &format!("{lhs} = {value}"))
}

/// The text of a task (or other `kind`) object: `name(arg, ...)`.
fn written_of(m: &Map<String, Value>, kind: &str) -> Result<String, String> {
    let name = m.get(kind).and_then(Value::as_str).ok_or_else(|| {
        format!("a {kind} object names its {kind}: {{\"{kind}\": name, \"args\": [...]}}")
    })?;
    let args = match m.get("args") {
        None => Vec::new(),
        Some(Value::Array(a)) => a
            .iter()
            .map(|v| match v {
                Value::String(s) => Ok(s.clone()),
                Value::Number(n) => Ok(n.to_string()),
                other => Err(format!("an argument is a name or a number, not {other}")),
            })
            .collect::<Result<_, _>>()?,
        Some(other) => return Err(format!("`args` is a list, not {other}")),
    };
    Ok(if args.is_empty() {
        name.to_string()
    } else {
        format!("{name}({})", args.join(", "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use domains::fetch::Domain as Fetch;

    #[test]
    fn a_task_reads_back_from_its_json_its_text_and_a_json_string() {
        let lexicon = Lexicon::<Fetch>::new();
        let read = |b: &str| read_task(&lexicon, "fetch", b.as_bytes()).unwrap();
        let t = read("fetch(r1,c2)").task;
        let j = task::<Fetch>(&t);
        assert_eq!(j, json!({"task": "fetch", "args": ["r1", "c2"]}));
        let mut with_id = j.as_object().unwrap().clone();
        with_id.insert("id".into(), json!(7));
        let a = read(&Value::Object(with_id).to_string());
        assert_eq!((a.task, a.id), (t, json!(7)));
        assert_eq!(read("\"fetch(r1, c2)\"").task, t);
        assert_ne!(read("fetch(r1, c3)").task, t);
        let err = read_task(
            &lexicon,
            "fetch",
            br#"{"task": "fecth", "args": ["r1", "c2"]}"#,
        )
        .unwrap_err();
        assert!(err.contains("did you mean `fetch`"), "{err}");
        assert!(read_task(&lexicon, "fetch", b"[1]").is_err());
        assert!(read_task(&lexicon, "fetch", br#"{"task": "fetch", "args": [[]]}"#).is_err());
    }

    #[test]
    fn a_platform_outside_reads_back_the_commands_and_the_gateway_its_statuses_and_facts() {
        let lexicon = Lexicon::<Fetch>::new();
        let c = lexicon.command("fetch", "move_to(r1, loc2)").unwrap();
        let (id, back) = read_command(&lexicon, "fetch", &command::<Fetch>(7, &c)).unwrap();
        assert_eq!((id, back), (7, Some(c)));
        assert_eq!(
            read_command(&lexicon, "fetch", &cancel(7)).unwrap(),
            (7, None)
        );
        let f = lexicon.fact("fetch", "loc(r1) = loc2").unwrap();
        assert_eq!(read_fact(&lexicon, "fetch", &fact::<Fetch>(&f)).unwrap(), f);
        for st in [
            Status::Running,
            Status::Done,
            Status::Failed(Reason::Platform(2)),
        ] {
            assert_eq!(read_status(&platform_status(3, st)).unwrap(), (3, st));
        }
        assert!(read_status(&json!({"id": 3, "status": "maybe"})).is_err());
        assert!(read_command(&lexicon, "fetch", &json!({"command": "move_to"})).is_err());
    }

    #[test]
    fn a_call_splits_into_its_name_and_arguments_names_and_numbers() {
        assert_eq!(call("x"), ("x".to_string(), vec![]));
        assert_eq!(
            call("emergency(loc4, 7)"),
            ("emergency".to_string(), vec![json!("loc4"), json!(7)])
        );
        assert_eq!(
            json!(status(2, Status::Done)),
            json!({"id": 2, "status": "done", "why": null})
        );
        assert_eq!(
            status(2, Status::Failed(Reason::Timeout)),
            json!({"id": 2, "status": "failed", "why": "timeout"})
        );
    }
}
