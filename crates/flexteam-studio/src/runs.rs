//! The runs of `flexteam run`, read from its journal: the list (`GET /api/runs`), one run with what the replay viewer needs of a virtual cell's trace (`GET /api/runs/{id}`), and a real run's events in words.
//!
//! The studio only reads the journal: a missing (or empty) file is a journal without runs,
//! and it is never created here. Messages name the journal by its file name, never by its
//! host path, as the workspace is named to the browser.

use crate::api::{
    AgentKind, AgentView, Fault, FaultKind, RunDetail, RunEventView, RunInfo, RunOp, TraceEvent,
};
use crate::{ApiError, simulate};
use flexteam_journal::{Journal, JournalError, RunId, StoredEvent};
use flexteam_model::Registry;
use flexteam_protocol::{EventKind, Message, RunEvent};
use std::path::Path;

/// Every run, newest first; none when there is no journal yet.
pub fn list(journal: Option<&Path>) -> Result<Vec<RunInfo>, ApiError> {
    let Some((path, j)) = open(journal)? else {
        return Ok(Vec::new());
    };
    let runs = j.runs().map_err(|e| journal_error(path, &e))?;
    Ok(runs.iter().map(RunInfo::from).collect())
}

/// One run: its summary, task, operation states, events and, for a virtual cell, its trace
/// with the workcell to draw it in. `id` is the path segment, checked here.
pub fn detail(
    journal: Option<&Path>,
    id: &str,
    registry: &Registry,
) -> Result<RunDetail, ApiError> {
    let n: i64 = id.parse().map_err(|_| {
        ApiError::bad_request(format!(
            "`{id}` is not a run id: run ids are whole numbers, as GET /api/runs lists them"
        ))
    })?;
    let Some((path, j)) = open(journal)? else {
        return Err(ApiError::not_found(format!(
            "there is no run {n}: there is no run journal yet (`flexteam run` starts one)"
        )));
    };
    let run = RunId(n);
    let failed = |e: JournalError| journal_error(path, &e);
    let summary = j.run(run).map_err(failed)?;
    let task_xml = j.task_xml(run).map_err(failed)?;
    let ops = j.ops(run).map_err(failed)?;
    let stored = j.events(run, 0).map_err(failed)?;
    let lines = j.trace(run).map_err(failed)?;

    let mut problems = Vec::new();
    let mut trace = Vec::with_capacity(lines.len());
    for (i, line) in lines.iter().enumerate() {
        match flexteam_trace::parse_line(i + 1, line) {
            Ok(e) => trace.push(e),
            Err(e) => problems.push(format!("trace line {} was skipped: {e}", i + 1)),
        }
    }
    let decoded: Vec<(&StoredEvent, Option<RunEvent>)> = stored
        .iter()
        .map(|e| (e, RunEvent::decode(e.json.as_bytes()).ok()))
        .collect();

    let cell = if trace.is_empty() {
        None
    } else {
        match drawable(&task_xml, registry) {
            Ok(cell) => Some(cell),
            Err(why) => {
                problems.push(format!(
                    "the trace cannot be drawn: the run's task model {why}"
                ));
                None
            }
        }
    };
    let mut faults: Vec<Fault> = simulate::failed_dispatches(&trace).collect();
    faults.extend(decoded.iter().filter_map(|(_, e)| match e {
        Some(RunEvent {
            robot,
            t,
            event:
                EventKind::GaveUp {
                    op,
                    failures,
                    reason,
                },
            ..
        }) => Some(Fault {
            op: Some(op.clone()),
            kind: FaultKind::GaveUp,
            t_s: *t,
            message: format!(
                "{robot} gave up `{op}` after {failures} failed dispatches ({reason}) and left it to the people"
            ),
        }),
        _ => None,
    }));
    faults.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));

    Ok(RunDetail {
        agents: agents(&summary.robots, &trace),
        gantt: simulate::gantt(&trace),
        run: RunInfo::from(&summary),
        task_xml,
        ops: ops
            .into_iter()
            .map(|(op, state, by, t)| RunOp {
                op,
                state: state.into(),
                by,
                t_s: t,
            })
            .collect(),
        events: decoded
            .iter()
            .map(|(stored, decoded)| event_view(stored, decoded.as_ref()))
            .collect(),
        trace: trace.into_iter().map(TraceEvent::from).collect(),
        cell,
        faults,
        problems,
    })
}

/// Whether the journal at `path` can be shown: a missing or empty file can (no runs yet),
/// anything else must open as a journal. `flexteam studio --journal` asks at the start.
pub fn check_journal(path: &Path) -> Result<(), ApiError> {
    open(Some(path)).map(drop)
}

/// The journal at `path`, unless there is none to read (no path, or no file, or an empty one).
fn open(path: Option<&Path>) -> Result<Option<(&Path, Journal)>, ApiError> {
    let Some(path) = path else {
        return Ok(None);
    };
    match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(ApiError::internal(format!(
                "the run journal {} cannot be read: {e}",
                name(path)
            )));
        }
        // `Journal::open` would write a fresh schema into an empty file.
        Ok(m) if m.is_file() && m.len() == 0 => return Ok(None),
        Ok(_) => {}
    }
    Journal::open(path)
        .map(|j| Some((path, j)))
        .map_err(|e| journal_error(path, &e))
}

fn name(path: &Path) -> String {
    let file = path
        .file_name()
        .map_or_else(|| "?".into(), |n| n.to_string_lossy().into_owned());
    format!("`{file}`")
}

fn journal_error(path: &Path, e: &JournalError) -> ApiError {
    match e {
        JournalError::UnknownRun { run, .. } => ApiError::not_found(format!(
            "the run journal has no run {run}; GET /api/runs lists its runs"
        )),
        _ => ApiError::internal(
            e.to_string()
                .replace(&path.display().to_string(), &name(path)),
        ),
    }
}

/// The model checked and its cell built, as the run's coordinators built them.
fn drawable(xml: &str, registry: &Registry) -> Result<crate::api::CellView, String> {
    let model = flexteam_model::load(xml, registry)
        .map_err(|e| format!("no longer loads ({})", crate::error::model_error(&e)))?;
    let cell = flexteam_sim::Cell::new(&model, registry)
        .map_err(|e| format!("cannot be set up as a cell ({e})"))?;
    Ok(simulate::cell_view(&model, &cell, registry))
}

/// The run's robots, then every other agent of the trace (robots first, then people).
fn agents(robots: &[String], trace: &[flexteam_trace::Event]) -> Vec<AgentView> {
    let mut out: Vec<AgentView> = robots
        .iter()
        .map(|r| AgentView {
            id: r.clone(),
            kind: AgentKind::Robot,
        })
        .collect();
    for row in flexteam_report::timeline_from_trace(trace).agents {
        if out.iter().any(|a| a.id == row.id) {
            continue;
        }
        out.push(AgentView {
            id: row.id,
            kind: match row.kind {
                flexteam_report::AgentKind::Robot => AgentKind::Robot,
                flexteam_report::AgentKind::Human => AgentKind::Human,
            },
        });
    }
    out
}

/// A stored event in words: a coordinator's `RunEvent`, or one of the journal's own.
fn event_view(e: &StoredEvent, decoded: Option<&RunEvent>) -> RunEventView {
    let (kind, op, text) = match decoded {
        Some(d) => {
            let (kind, op, text) = describe(&d.event);
            (kind.to_string(), op.map(str::to_string), text)
        }
        None => (e.kind.clone(), None, journal_event_text(&e.kind, &e.json)),
    };
    RunEventView {
        seq: e.seq,
        t: e.t,
        robot: e.robot.clone(),
        kind,
        op,
        text,
    }
}

/// The journal's own events: a coordinator resumed the run, a new model was put in force, or
/// a new run of the cell began instead of resuming this one.
fn journal_event_text(kind: &str, json: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(json).unwrap_or_default();
    let count = |k: &str| v[k].as_array().map_or(0, Vec::len);
    match kind {
        "resumed" => match v["resumes"].as_u64() {
            Some(n) => format!("a coordinator resumed the run (resume {n})"),
            None => "a coordinator resumed the run".to_string(),
        },
        "reloaded" => format!(
            "the run continues with the model `{}` ({} operations added, {} removed)",
            v["task"].as_str().unwrap_or("?"),
            count("added"),
            count("removed")
        ),
        "abandoned" => match v["by_run"].as_i64() {
            Some(n) => {
                format!("abandoned: run {n} of the cell began afresh instead of resuming this one")
            }
            None => {
                "abandoned: a new run of the cell began instead of resuming this one".to_string()
            }
        },
        _ => format!("{kind}: {json}"),
    }
}

/// A coordinator's event: its kind's name, the operation it concerns and what happened, in
/// words without the robot's name (the monitor and the runs page show it beside).
pub fn describe(e: &EventKind) -> (&'static str, Option<&str>, String) {
    match e {
        EventKind::Started { task, strategy } => (
            "started",
            None,
            format!("started `{task}` with the {strategy} strategy"),
        ),
        EventKind::Sensed { seen, .. } => (
            "sensed",
            None,
            format!(
                "looked at {} position{}",
                seen.len(),
                if seen.len() == 1 { "" } else { "s" }
            ),
        ),
        EventKind::Dispatched { op } => ("dispatched", Some(op), format!("dispatched {op}")),
        EventKind::Yielded { op, to } => (
            "yielded",
            Some(op),
            format!("left {op} to {to}, who claimed it first"),
        ),
        EventKind::Executed { op } => ("executed", Some(op), format!("carried out {op}")),
        EventKind::Failed { op, reason } if op.is_empty() => ("failed", None, reason.clone()),
        EventKind::Failed { op, reason } => ("failed", Some(op), format!("{op} failed: {reason}")),
        EventKind::Completed { op, how } if how == "executed" => (
            "completed",
            Some(op),
            format!("knows {op} is done: it did it"),
        ),
        EventKind::Completed { op, .. } => ("completed", Some(op), format!("saw {op} done")),
        EventKind::Deferred { op } => (
            "deferred",
            Some(op),
            format!("assumes someone else is doing {op} (I2)"),
        ),
        EventKind::Retried { op } => (
            "retried",
            Some(op),
            format!("{op} is a candidate again (I1)"),
        ),
        EventKind::GaveUp {
            op,
            failures,
            reason,
        } => (
            "gave_up",
            Some(op),
            format!(
                "gave up {op} after {failures} failed dispatches ({reason}); left to the people"
            ),
        ),
        EventKind::Lost { op } => (
            "lost",
            Some(op),
            format!("lost its hardware agent during {op}; waits for it to return"),
        ),
        EventKind::Paused => ("paused", None, "paused by the operator".to_string()),
        EventKind::Resumed => ("resumed", None, "resumed after the pause".to_string()),
        EventKind::Reloaded { task } => (
            "reloaded",
            None,
            format!("continues with the reloaded model `{task}`"),
        ),
        EventKind::Finished => (
            "finished",
            None,
            "finished: every operation is done".to_string(),
        ),
        EventKind::Stopped => ("stopped", None, "stopped by the operator".to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::journal_event_text;

    #[test]
    fn the_journals_own_events_are_told_in_words() {
        for (kind, json, text) in [
            (
                "resumed",
                r#"{"at_unix_ms":1,"resumes":2}"#,
                "a coordinator resumed the run (resume 2)",
            ),
            (
                "abandoned",
                r#"{"at_unix_ms":1,"by_run":7}"#,
                "abandoned: run 7 of the cell began afresh instead of resuming this one",
            ),
            ("unheard-of", "{}", "unheard-of: {}"),
        ] {
            assert_eq!(journal_event_text(kind, json), text);
        }
    }
}
