//! The past runs of `flexteam run`: `GET /api/runs` and `GET /api/runs/{id}` over a journal written by the journal crate in a temporary folder (a virtual cell's run with a trace, a real cell's without), unknown runs, and a journal that is missing or is not one.

mod common;

use axum::http::StatusCode;
use common::{Fixture, assert_error, example, run_event as event};
use flexteam_journal::{Journal, NewRun, OpState, RunId, RunStatus};
use flexteam_protocol::{EventKind, Message, RunEvent};
use flexteam_studio::api::SimRequest;
use serde_json::Value;
use std::path::Path;

fn record(j: &mut Journal, run: RunId, e: &RunEvent, kind: &str) {
    let json = String::from_utf8(e.encode()).expect("UTF-8");
    j.record(run, e.t, Some(&e.robot), kind, &json)
        .expect("recorded");
}

/// The physical trace of a simulated palletizing run with one person, as a virtual cell writes it.
fn trace_lines() -> Vec<String> {
    let req = SimRequest {
        text: example("palletizing.xml"),
        humans: Some(1),
        robots: Some(1),
        strategy: Some("memory".into()),
        seed: Some(2),
        scenario: None,
    };
    let registry = flexteam_model::Registry::default();
    let prepared = flexteam_studio::simulate::prepare(&req, &registry).expect("prepared");
    flexteam_studio::simulate::run(prepared, false)
        .expect("ran")
        .result
        .trace
}

fn op_ids(xml: &str) -> Vec<String> {
    let model = flexteam_model::load(xml, &flexteam_model::Registry::default()).expect("valid");
    model.task.operations.iter().map(|o| o.id.clone()).collect()
}

fn new_run(cell: &str, robots: &[&str], at: i64) -> NewRun {
    NewRun {
        task_name: "palletizing".into(),
        task_xml: example("palletizing.xml"),
        cell: cell.into(),
        robots: robots.iter().map(|r| r.to_string()).collect(),
        strategy: "memory".into(),
        started_unix_ms: at,
    }
}

/// Run 1: a finished run of a virtual cell, resumed once, with its trace. Run 2: a real
/// cell's run still going, without a trace. The journal stays open, as `flexteam run` keeps it.
fn journal_with_two_runs(path: &Path) -> (Journal, usize) {
    let mut j = Journal::open(path).expect("a new journal");
    let ops = op_ids(&example("palletizing.xml"));
    let one = j
        .begin(&new_run("bench", &["robot-1"], 1_000), &ops)
        .expect("begun");
    for (e, kind) in [
        (
            event(
                "robot-1",
                0.0,
                EventKind::Started {
                    task: "palletizing".into(),
                    strategy: "memory".into(),
                },
            ),
            "started",
        ),
        (
            event(
                "robot-1",
                1.5,
                EventKind::Dispatched {
                    op: "bottle-1".into(),
                },
            ),
            "dispatched",
        ),
        (
            event(
                "robot-1",
                9.0,
                EventKind::Executed {
                    op: "bottle-1".into(),
                },
            ),
            "executed",
        ),
        (
            event(
                "robot-1",
                9.0,
                EventKind::Completed {
                    op: "bottle-1".into(),
                    how: "executed".into(),
                },
            ),
            "completed",
        ),
        (
            event(
                "robot-1",
                20.0,
                EventKind::GaveUp {
                    op: "lid-3".into(),
                    failures: 3,
                    reason: "nothing to grasp".into(),
                },
            ),
            "gave_up",
        ),
    ] {
        record(&mut j, one, &e, kind);
    }
    j.set_op(one, "bottle-1", OpState::Done, Some("robot-1"), 9.0)
        .expect("op");
    j.set_op(one, "lid-1", OpState::Candidate, None, 9.0)
        .expect("op");
    j.resumed(one, 5_000).expect("resumed");
    let lines = trace_lines();
    for line in &lines {
        j.append_trace(one, line).expect("trace");
    }
    j.finish(one, RunStatus::Completed, 90_000)
        .expect("finished");

    let two = j
        .begin(&new_run("line-2", &["robot-1", "robot-2"], 100_000), &ops)
        .expect("begun");
    record(
        &mut j,
        two,
        &event(
            "robot-2",
            3.0,
            EventKind::Dispatched {
                op: "bottle-2".into(),
            },
        ),
        "dispatched",
    );
    j.set_op(two, "bottle-2", OpState::Executing, Some("robot-2"), 3.0)
        .expect("op");
    (j, lines.len())
}

/// The two runs' journal in a temporary folder (kept open by its writer) and a studio on it.
struct TwoRuns {
    _dir: tempfile::TempDir,
    _writer: Journal,
    trace_lines: usize,
    studio: Fixture,
}

fn two_runs() -> TwoRuns {
    let dir = tempfile::tempdir().expect("a folder");
    let path = dir.path().join("runs.sqlite");
    let (writer, trace_lines) = journal_with_two_runs(&path);
    TwoRuns {
        studio: Fixture::with_journal(&path),
        _dir: dir,
        _writer: writer,
        trace_lines,
    }
}

#[tokio::test]
async fn the_runs_are_listed_newest_first_with_their_figures() {
    let t = two_runs();
    let f = &t.studio;
    let (status, list) = f.get("/api/runs").await;
    assert_eq!(status, StatusCode::OK, "{list}");
    let runs = list.as_array().expect("a list");
    let ids: Vec<i64> = runs.iter().map(|r| r["id"].as_i64().expect("id")).collect();
    assert_eq!(ids, [2, 1]);
    let (two, one) = (&runs[0], &runs[1]);
    assert_eq!(two["status"], "running");
    assert_eq!(two["cell"], "line-2");
    assert_eq!(two["robots"], serde_json::json!(["robot-1", "robot-2"]));
    assert_eq!(two["ended_unix_ms"], Value::Null);
    assert_eq!(two["ops_done"], 0);
    assert_eq!(one["status"], "completed");
    assert_eq!(one["task"], "palletizing");
    assert_eq!(one["started_unix_ms"], 1_000);
    assert_eq!(one["ended_unix_ms"], 90_000);
    assert_eq!(one["ops_done"], 1);
    assert_eq!(one["ops_total"], 8);
    assert_eq!(one["resumes"], 1);
    // Five coordinator events and the journal's own resume.
    assert_eq!(one["events"], 6);
    assert_eq!(
        one["task_digest"],
        flexteam_journal::digest(&example("palletizing.xml"))
    );
}

#[tokio::test]
async fn a_virtual_cells_run_comes_with_its_trace_and_the_cell_to_replay_it_in() {
    let t = two_runs();
    let (f, lines) = (&t.studio, t.trace_lines);
    let (status, run) = f.get("/api/runs/1").await;
    assert_eq!(status, StatusCode::OK, "{run}");
    assert_eq!(run["run"]["id"], 1);
    assert_eq!(run["task_xml"], example("palletizing.xml"));

    let ops = run["ops"].as_array().expect("ops");
    assert_eq!(ops.len(), 8);
    assert_eq!(ops[0]["op"], "bottle-1");
    assert_eq!(ops[0]["state"], "done");
    assert_eq!(ops[0]["by"], "robot-1");
    let lid1 = ops.iter().find(|o| o["op"] == "lid-1").expect("lid-1");
    assert_eq!(lid1["state"], "candidate");
    assert_eq!(lid1["by"], Value::Null);

    let events = run["events"].as_array().expect("events");
    let kinds: Vec<&str> = events
        .iter()
        .map(|e| e["kind"].as_str().expect("kind"))
        .collect();
    assert_eq!(
        kinds,
        [
            "started",
            "dispatched",
            "executed",
            "completed",
            "gave_up",
            "resumed"
        ]
    );
    let seqs: Vec<u64> = events
        .iter()
        .map(|e| e["seq"].as_u64().expect("seq"))
        .collect();
    assert_eq!(seqs, [1, 2, 3, 4, 5, 6]);
    assert_eq!(events[1]["op"], "bottle-1");
    assert_eq!(events[1]["robot"], "robot-1");
    assert_eq!(events[1]["text"], "dispatched bottle-1");
    assert_eq!(events[3]["text"], "knows bottle-1 is done: it did it");
    // The journal's own event: no robot, told in words.
    assert_eq!(events[5]["robot"], Value::Null);
    assert_eq!(
        events[5]["text"],
        "a coordinator resumed the run (resume 1)"
    );

    let trace = run["trace"].as_array().expect("trace");
    assert_eq!(trace.len(), lines);
    assert_eq!(trace[0]["kind"], "start");
    assert_eq!(trace.last().expect("a last line")["kind"], "end");
    assert_eq!(
        run["cell"]["positions"].as_array().map(Vec::len),
        Some(12),
        "{}",
        run["cell"]
    );
    assert!(run["cell"]["camera"]["width_m"].as_f64().expect("width") > 0.0);
    let agents: Vec<(&str, &str)> = run["agents"]
        .as_array()
        .expect("agents")
        .iter()
        .map(|a| {
            (
                a["id"].as_str().expect("id"),
                a["kind"].as_str().expect("kind"),
            )
        })
        .collect();
    assert_eq!(agents, [("robot-1", "robot"), ("human-1", "human")]);
    assert!(!run["gantt"].as_array().expect("gantt").is_empty());
    let gave_up: Vec<&Value> = run["faults"]
        .as_array()
        .expect("faults")
        .iter()
        .filter(|f| f["kind"] == "gave_up")
        .collect();
    assert_eq!(gave_up.len(), 1);
    assert_eq!(gave_up[0]["op"], "lid-3");
    assert_eq!(gave_up[0]["t_s"], 20.0);
    assert_eq!(run["problems"], serde_json::json!([]));
}

#[tokio::test]
async fn a_real_cells_run_has_no_trace_only_events_and_op_states() {
    let t = two_runs();
    let f = &t.studio;
    let (status, run) = f.get("/api/runs/2").await;
    assert_eq!(status, StatusCode::OK, "{run}");
    assert_eq!(run["trace"], serde_json::json!([]));
    assert_eq!(run["cell"], Value::Null);
    assert_eq!(run["gantt"], serde_json::json!([]));
    let bottle2 = run["ops"]
        .as_array()
        .expect("ops")
        .iter()
        .find(|o| o["op"] == "bottle-2")
        .cloned()
        .expect("bottle-2");
    assert_eq!(bottle2["state"], "executing");
    assert_eq!(bottle2["by"], "robot-2");
    assert_eq!(run["events"][0]["robot"], "robot-2");
    assert_eq!(run["events"][0]["text"], "dispatched bottle-2");
}

#[tokio::test]
async fn an_unknown_run_is_not_found_and_a_bad_id_a_bad_request() {
    let t = two_runs();
    let f = &t.studio;
    let missing = f.get("/api/runs/99").await;
    assert_error(&missing, StatusCode::NOT_FOUND, "not_found");
    assert!(
        missing.1["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("no run 99")),
        "{}",
        missing.1
    );
    assert_error(
        &f.get("/api/runs/abc").await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.get("/api/runs/1.5").await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
}

#[tokio::test]
async fn a_missing_journal_has_no_runs_and_is_not_created() {
    let dir = tempfile::tempdir().expect("a folder");
    let path = dir.path().join("runs.sqlite");
    let f = Fixture::with_journal(&path);
    let (status, list) = f.get("/api/runs").await;
    assert_eq!(status, StatusCode::OK, "{list}");
    assert_eq!(list, serde_json::json!([]));
    assert_error(
        &f.get("/api/runs/1").await,
        StatusCode::NOT_FOUND,
        "not_found",
    );
    assert!(!path.exists(), "the studio created the journal");
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("the folder")
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");

    // An empty file (a journal being created this instant) is no runs either, and stays empty.
    std::fs::write(&path, b"").expect("an empty file");
    assert_eq!(f.get("/api/runs").await.1, serde_json::json!([]));
    assert_eq!(std::fs::metadata(&path).expect("the file").len(), 0);

    // A studio without a journal configured lists nothing.
    assert_eq!(
        Fixture::new().get("/api/runs").await.1,
        serde_json::json!([])
    );
}

#[tokio::test]
async fn a_file_that_is_not_a_journal_is_an_error_that_names_no_host_path() {
    let dir = tempfile::tempdir().expect("a folder");
    let path = dir.path().join("notes.sqlite");
    std::fs::write(&path, "these are my notes, not a database\n".repeat(200)).expect("write");
    let before = std::fs::read(&path).expect("read");
    let f = Fixture::with_journal(&path);
    let got = f.get("/api/runs").await;
    assert_error(&got, StatusCode::INTERNAL_SERVER_ERROR, "internal");
    let message = got.1["error"]["message"].as_str().expect("a message");
    assert!(message.contains("`notes.sqlite`"), "{message}");
    assert!(
        !message.contains(&dir.path().display().to_string()),
        "{message}"
    );
    assert_eq!(
        std::fs::read(&path).expect("read"),
        before,
        "left unchanged"
    );
}

#[tokio::test]
async fn unreadable_trace_lines_are_skipped_and_said() {
    let dir = tempfile::tempdir().expect("a folder");
    let path = dir.path().join("runs.sqlite");
    let mut j = Journal::open(&path).expect("a journal");
    let run = j
        .begin(
            &new_run("bench", &["robot-1"], 1),
            &op_ids(&example("palletizing.xml")),
        )
        .expect("begun");
    let lines = trace_lines();
    j.append_trace(run, &lines[0]).expect("trace");
    j.append_trace(run, "{\"t\": 1, \"kind\": \"teleport\"}")
        .expect("trace");
    j.append_trace(run, &lines[1]).expect("trace");
    let f = Fixture::with_journal(&path);
    let (status, got) = f.get("/api/runs/1").await;
    assert_eq!(status, StatusCode::OK, "{got}");
    assert_eq!(got["trace"].as_array().map(Vec::len), Some(2));
    let problems = got["problems"].as_array().expect("problems");
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(
        problems[0]
            .as_str()
            .is_some_and(|p| p.starts_with("trace line 2 ")),
        "{problems:?}"
    );
    assert!(got["cell"].is_object());
}

#[tokio::test]
async fn the_runs_endpoints_are_in_the_openapi_description() {
    let (status, doc) = Fixture::new().get("/api/openapi.json").await;
    assert_eq!(status, StatusCode::OK);
    assert!(
        doc["paths"]["/api/runs"]["get"].is_object(),
        "{}",
        doc["paths"]
    );
    let detail = &doc["paths"]["/api/runs/{id}"]["get"];
    assert!(detail["responses"]["404"].is_object(), "{detail}");
    for schema in ["RunInfo", "RunDetail", "RunOp", "RunEventView", "RunStatus"] {
        assert!(
            doc["components"]["schemas"][schema].is_object(),
            "{schema} missing"
        );
    }
}
