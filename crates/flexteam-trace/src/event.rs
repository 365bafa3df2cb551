//! The trace's events, one JSON object a line, exactly as `simulation.md` ("Trace") writes them.
//!
//! Every line is `{"t": seconds, "kind": "...", ...fields}`. [`Event`] keeps `t` first and
//! flattens the kind-tagged [`Body`] after it, so that serialising an event gives the field
//! order of the spec's example and a trace written through these types is byte-stable.
//!
//! Leniency, on purpose and only this far: fields a line carries beyond the ones named here
//! are ignored, so the simulator may add information without breaking readers. An unknown
//! `kind` is an error: a checker that silently skipped an event it does not understand could
//! pass a run it never checked. Breaks are known kinds (`break_start`, `break_end`).

use crate::error::Error;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One line of a trace.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Simulated seconds since the start of the run.
    pub t: f64,
    #[serde(flatten)]
    pub body: Body,
}

/// What happened, by `kind`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Body {
    /// The run begins.
    Start {
        task: String,
        strategy: String,
        seed: u64,
    },
    /// An agent (typically a human) enters the cell and starts working.
    Join { agent: String },
    /// An agent leaves the cell; it has finished the operation it had in hand.
    Leave { agent: String },
    /// An agent stops working for a break (after the operation in hand).
    BreakStart { agent: String },
    /// An agent comes back from a break.
    BreakEnd { agent: String },
    /// A sensor operation: the camera over a point took an image and perception classified it.
    Sense {
        agent: String,
        camera: Point,
        seen: Vec<Seen>,
    },
    /// A robot hands an operation to its hardware agent.
    Dispatch { agent: String, op: String },
    /// An agent takes `object` off the top of the stack at `position`.
    Pick {
        agent: String,
        op: String,
        object: String,
        position: String,
    },
    /// An agent puts the object it holds on top of the stack at `position`.
    Place {
        agent: String,
        op: String,
        object: String,
        position: String,
    },
    /// An agent stamps the object on top at `position`.
    Stamp {
        agent: String,
        op: String,
        position: String,
    },
    /// A robot knows the operation is done.
    Complete { agent: String, op: String, how: How },
    /// A dispatched operation failed (for example the grasp found nothing).
    Fail {
        agent: String,
        op: String,
        reason: String,
    },
    /// The run ends.
    End { completed: bool, stalled: bool },
}

/// A point on the table, metres in the robot base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

/// What perception made of one position in an image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Seen {
    pub position: String,
    pub saw: Saw,
    /// Meaningless when nothing was seen; readers default it to `false` when absent.
    #[serde(default)]
    pub stamped: bool,
}

/// `saw`: an object type id, `empty` or `unknown`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Saw {
    Empty,
    Unknown,
    Object(String),
}

impl Saw {
    pub fn as_str(&self) -> &str {
        match self {
            Saw::Empty => "empty",
            Saw::Unknown => "unknown",
            Saw::Object(t) => t,
        }
    }
}

impl From<&str> for Saw {
    fn from(s: &str) -> Self {
        match s {
            "empty" => Saw::Empty,
            "unknown" => Saw::Unknown,
            other => Saw::Object(other.to_string()),
        }
    }
}

impl Serialize for Saw {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Saw {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        Ok(Saw::from(s.as_str()))
    }
}

/// How a robot came to know an operation is done.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum How {
    /// This robot executed it.
    Executed,
    /// It was seen done (someone else did it).
    Observed,
}

/// The `kind` names, in the order of [`Body`]; for messages and documentation.
pub const KINDS: &[&str] = &[
    "start",
    "join",
    "leave",
    "break_start",
    "break_end",
    "sense",
    "dispatch",
    "pick",
    "place",
    "stamp",
    "complete",
    "fail",
    "end",
];

impl Body {
    /// The `kind` as written in the trace.
    pub fn kind(&self) -> &'static str {
        match self {
            Body::Start { .. } => "start",
            Body::Join { .. } => "join",
            Body::Leave { .. } => "leave",
            Body::BreakStart { .. } => "break_start",
            Body::BreakEnd { .. } => "break_end",
            Body::Sense { .. } => "sense",
            Body::Dispatch { .. } => "dispatch",
            Body::Pick { .. } => "pick",
            Body::Place { .. } => "place",
            Body::Stamp { .. } => "stamp",
            Body::Complete { .. } => "complete",
            Body::Fail { .. } => "fail",
            Body::End { .. } => "end",
        }
    }

    /// The agent the event is about; `None` for `start` and `end`.
    pub fn agent(&self) -> Option<&str> {
        match self {
            Body::Start { .. } | Body::End { .. } => None,
            Body::Join { agent }
            | Body::Leave { agent }
            | Body::BreakStart { agent }
            | Body::BreakEnd { agent }
            | Body::Sense { agent, .. }
            | Body::Dispatch { agent, .. }
            | Body::Pick { agent, .. }
            | Body::Place { agent, .. }
            | Body::Stamp { agent, .. }
            | Body::Complete { agent, .. }
            | Body::Fail { agent, .. } => Some(agent),
        }
    }

    /// The operation the event serves, if any.
    pub fn op(&self) -> Option<&str> {
        match self {
            Body::Dispatch { op, .. }
            | Body::Pick { op, .. }
            | Body::Place { op, .. }
            | Body::Stamp { op, .. }
            | Body::Complete { op, .. }
            | Body::Fail { op, .. } => Some(op),
            _ => None,
        }
    }

    /// `pick`, `place` and `stamp`: the events that change the world.
    pub fn is_physical(&self) -> bool {
        matches!(
            self,
            Body::Pick { .. } | Body::Place { .. } | Body::Stamp { .. }
        )
    }
}

impl Event {
    pub fn new(t: f64, body: Body) -> Self {
        Event { t, body }
    }

    /// The event as one JSON line, without the newline.
    pub fn to_json_line(&self) -> Result<String, Error> {
        serde_json::to_string(self).map_err(|e| Error::new(0, format!("cannot write event: {e}")))
    }
}

/// An event with the 1-based line it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub line: usize,
    pub event: Event,
}

/// The latest time a trace line may carry, seconds: the virtual cell's clock stops there
/// (`flexteam_sim::virtual_cell::MAX_TIME_S`), and a simulation at 1e6 s.
pub const MAX_T_S: f64 = 1e9;

/// Reads one line of a trace; `line` only locates errors.
pub fn parse_line(line: usize, text: &str) -> Result<Event, Error> {
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| Error::new(line, format!("not a JSON object: {e}")))?;
    // Check `kind` ourselves first: serde's message for an unknown tag inside a flattened
    // enum does not name the field, and a reader deserves the list of known kinds.
    match value.get("kind") {
        None => return Err(Error::new(line, "the event has no `kind`")),
        Some(serde_json::Value::String(k)) if !KINDS.contains(&k.as_str()) => {
            return Err(Error::new(
                line,
                format!("unknown event kind `{k}` (known: {})", KINDS.join(", ")),
            ));
        }
        Some(serde_json::Value::String(_)) => {}
        Some(_) => return Err(Error::new(line, "`kind` must be a string")),
    }
    let Some(t) = value.get("t").and_then(serde_json::Value::as_f64) else {
        return Err(Error::new(line, "the event has no numeric `t`"));
    };
    // A time no run reaches is a damaged trace: at 1e307 s the report's time axis went on
    // allocating for ever (regression test `a_time_no_run_reaches_is_refused`).
    if !(-MAX_T_S..=MAX_T_S).contains(&t) {
        return Err(Error::new(
            line,
            format!(
                "`t` is {t} s, and a trace's times are seconds from its run's start, at most {MAX_T_S} (about 30 years): this line was not written by flexteam; give the trace as it was recorded"
            ),
        ));
    }
    let kind = value
        .get("kind")
        .and_then(|k| k.as_str())
        .unwrap_or_default()
        .to_string();
    serde_json::from_value(value).map_err(|e| Error::new(line, format!("bad `{kind}` event: {e}")))
}

/// Reads a whole trace; blank lines are skipped. Stops at the first bad line.
pub fn parse(text: &str) -> Result<Vec<Line>, Error> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        if raw.trim().is_empty() {
            continue;
        }
        out.push(Line {
            line: i + 1,
            event: parse_line(i + 1, raw)?,
        });
    }
    Ok(out)
}

/// Reads a whole trace, keeping every good line and every error, so that one bad line
/// does not hide the rest of a run from the checker.
pub fn parse_lenient(text: &str) -> (Vec<Line>, Vec<Error>) {
    let mut lines = Vec::new();
    let mut errors = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        if raw.trim().is_empty() {
            continue;
        }
        match parse_line(i + 1, raw) {
            Ok(event) => lines.push(Line { line: i + 1, event }),
            Err(e) => errors.push(e),
        }
    }
    (lines, errors)
}

/// Writes events as JSON Lines, one per line, each line ending in a newline.
pub fn to_jsonl<'a>(events: impl IntoIterator<Item = &'a Event>) -> Result<String, Error> {
    let mut out = String::new();
    for e in events {
        out.push_str(&e.to_json_line()?);
        out.push('\n');
    }
    Ok(out)
}
