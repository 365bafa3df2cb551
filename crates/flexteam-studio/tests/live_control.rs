//! `POST /api/live/{id}/control`: a real run's Pause, Resume, Stop and Reload reach its process's channel; an invalid model, a simulated run, a finished run or a missing token send nothing.

mod common;

use axum::Router;
use axum::http::StatusCode;
use common::{assert_error, example, request, run_event, send};
use flexteam_protocol::EventKind;
use flexteam_studio::AppState;
use flexteam_studio::live::{ControlRequest, Controls, Feed};
use serde_json::{Value, json};
use std::sync::mpsc::{self, Receiver, TryRecvError};

/// A studio whose workspace holds the palletizing model and a broken one.
struct Studio {
    _dir: tempfile::TempDir,
    state: AppState,
    app: Router,
}

fn studio(token: Option<&str>) -> Studio {
    let dir = tempfile::tempdir().expect("a temporary folder");
    std::fs::write(
        dir.path().join("palletizing.xml"),
        example("palletizing.xml"),
    )
    .expect("write");
    let broken = example("palletizing.xml").replace("<precedence>", "<precedence><after/>");
    std::fs::write(dir.path().join("broken.xml"), broken).expect("write");
    std::fs::write(dir.path().join("team.toml"), "seed = 1\n").expect("write");
    let ws = flexteam_studio::Workspace::open(dir.path()).expect("workspace");
    let state = AppState::new(Some(ws), token.map(str::to_string));
    Studio {
        app: flexteam_studio::app(state.clone()),
        state,
        _dir: dir,
    }
}

/// A real run's feed of the palletizing task by one robot, with its controls' receiver.
fn controlled_feed(
    state: &AppState,
    task_file: Option<std::path::PathBuf>,
) -> (Feed, Receiver<ControlRequest>) {
    numbered_feed(state, task_file, None)
}

fn numbered_feed(
    state: &AppState,
    task_file: Option<std::path::PathBuf>,
    number: Option<u64>,
) -> (Feed, Receiver<ControlRequest>) {
    let registry = flexteam_model::Registry::default();
    let model = flexteam_model::load(&example("palletizing.xml"), &registry).expect("valid");
    let cell = flexteam_sim::Cell::new(&model, &registry).expect("a cell");
    let (sender, rx) = mpsc::channel();
    let feed = state.live().feed_with_control(
        "examples/palletizing.xml",
        &cell.plan,
        &["robot-1".to_string()],
        Controls { sender, task_file },
        number,
    );
    (feed, rx)
}

async fn control(app: &Router, id: &str, body: Value) -> (StatusCode, Value) {
    send(
        app,
        request("POST", &format!("/api/live/{id}/control"), Some(body)),
    )
    .await
}

#[tokio::test]
async fn each_command_reaches_the_runs_channel() {
    let s = studio(None);
    let (feed, rx) = controlled_feed(&s.state, None);
    let info = s.state.live().list();
    assert!(info[0].real && info[0].controls, "{info:?}");
    for (command, expected) in [
        ("pause", ControlRequest::Pause),
        ("resume", ControlRequest::Resume),
        ("stop", ControlRequest::Stop),
    ] {
        let got = control(&s.app, feed.id(), json!({ "command": command })).await;
        assert_eq!(got.0, StatusCode::OK, "{}", got.1);
        assert_eq!(got.1, json!({ "command": command, "task": null }));
        assert_eq!(rx.try_recv(), Ok(expected));
    }
    let got = control(
        &s.app,
        feed.id(),
        json!({ "command": "reload", "file": "palletizing.xml" }),
    )
    .await;
    assert_eq!(got.0, StatusCode::OK, "{}", got.1);
    assert_eq!(got.1["task"], "palletizing.xml");
    assert_eq!(
        rx.try_recv(),
        Ok(ControlRequest::Reload {
            name: "palletizing.xml".into(),
            xml: example("palletizing.xml"),
        })
    );
    assert_eq!(rx.try_recv(), Err(TryRecvError::Empty), "one each");
}

#[tokio::test]
async fn an_invalid_model_is_refused_with_its_errors_and_nothing_is_sent() {
    let s = studio(None);
    let (feed, rx) = controlled_feed(&s.state, None);
    let got = control(
        &s.app,
        feed.id(),
        json!({ "command": "reload", "file": "broken.xml" }),
    )
    .await;
    assert_error(&got, StatusCode::UNPROCESSABLE_ENTITY, "invalid_model");
    let message = got.1["error"]["message"].as_str().unwrap_or_default();
    assert!(
        message.contains("broken.xml") && message.contains("line "),
        "{message}"
    );
    // Nor a scenario, a file that is not there, or one outside the workspace.
    for (file, status, code) in [
        ("team.toml", StatusCode::BAD_REQUEST, "bad_request"),
        ("missing.xml", StatusCode::NOT_FOUND, "not_found"),
        (
            "../palletizing.xml",
            StatusCode::FORBIDDEN,
            "outside_workspace",
        ),
    ] {
        let got = control(
            &s.app,
            feed.id(),
            json!({ "command": "reload", "file": file }),
        )
        .await;
        assert_error(&got, status, code);
    }
    // A server that has no task file of the run needs a file named.
    let got = control(&s.app, feed.id(), json!({ "command": "reload" })).await;
    assert_error(&got, StatusCode::BAD_REQUEST, "bad_request");
    let got = control(&s.app, feed.id(), json!({ "command": "jump" })).await;
    assert_error(&got, StatusCode::BAD_REQUEST, "bad_request");
    assert_eq!(rx.try_recv(), Err(TryRecvError::Empty));
}

#[tokio::test]
async fn without_a_file_reload_reads_the_runs_own_task_file_again() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("task.xml");
    let edited = example("palletizing.xml").replace("palletizing", "palletizing-edited");
    std::fs::write(&path, &edited).expect("write");
    // The monitor of `flexteam run --monitor`: no workspace.
    let state = AppState::new(None, None);
    let app = flexteam_studio::app(state.clone());
    let (feed, rx) = controlled_feed(&state, Some(path.clone()));
    let got = control(&app, feed.id(), json!({ "command": "reload" })).await;
    assert_eq!(got.0, StatusCode::OK, "{}", got.1);
    assert_eq!(
        rx.try_recv(),
        Ok(ControlRequest::Reload {
            name: "examples/palletizing.xml".into(),
            xml: edited,
        })
    );
    // A workspace file cannot be named where there is no workspace.
    let got = control(
        &app,
        feed.id(),
        json!({ "command": "reload", "file": "task.xml" }),
    )
    .await;
    assert_error(&got, StatusCode::NOT_FOUND, "not_found");
    // Broken on disk: refused, nothing sent.
    std::fs::write(&path, "<task").expect("write");
    let got = control(&app, feed.id(), json!({ "command": "reload" })).await;
    assert_error(&got, StatusCode::UNPROCESSABLE_ENTITY, "invalid_model");
    // Regression: the run's task file was read whole, whatever its size, and a Latin-1
    // one got the system's "stream did not contain valid UTF-8". It is read as a
    // workspace file is.
    std::fs::write(&path, b"<task name=\"caf\xe9\"/>").expect("write");
    let got = control(&app, feed.id(), json!({ "command": "reload" })).await;
    assert_error(&got, StatusCode::BAD_REQUEST, "bad_request");
    let message = got.1["error"]["message"].as_str().unwrap_or_default();
    assert!(message.contains("invalid byte at offset 15"), "{message}");
    std::fs::File::create(&path)
        .and_then(|f| f.set_len(flexteam_studio::workspace::MAX_FILE_BYTES + 1))
        .expect("a sparse file");
    let got = control(&app, feed.id(), json!({ "command": "reload" })).await;
    assert_eq!(got.0, StatusCode::PAYLOAD_TOO_LARGE, "{}", got.1);
    assert_eq!(rx.try_recv(), Err(TryRecvError::Empty));
}

#[tokio::test]
async fn a_simulated_run_a_finished_run_and_an_unknown_one_take_no_commands() {
    let s = studio(None);
    let started = send(
        &s.app,
        request(
            "POST",
            "/api/live",
            Some(json!({ "text": example("palletizing.xml"), "speed": 10000.0 })),
        ),
    )
    .await;
    assert_eq!(started.0, StatusCode::OK, "{}", started.1);
    let sim = started.1["id"].as_str().expect("an id").to_string();
    let got = control(&s.app, &sim, json!({ "command": "pause" })).await;
    assert_error(&got, StatusCode::CONFLICT, "conflict");
    assert!(!s.state.live().get(&sim).expect("listed").info().controls);

    let (mut feed, rx) = controlled_feed(&s.state, None);
    feed.event(&run_event("robot-1", 5.0, EventKind::Finished));
    assert!(
        !s.state
            .live()
            .get(feed.id())
            .expect("listed")
            .info()
            .controls
    );
    for body in [
        json!({ "command": "stop" }),
        json!({ "command": "reload", "file": "palletizing.xml" }),
    ] {
        let got = control(&s.app, feed.id(), body).await;
        assert_error(&got, StatusCode::CONFLICT, "conflict");
    }
    assert_eq!(rx.try_recv(), Err(TryRecvError::Empty));

    let got = control(&s.app, "run-999", json!({ "command": "pause" })).await;
    assert_error(&got, StatusCode::NOT_FOUND, "not_found");
}

#[tokio::test]
async fn the_process_gone_is_a_conflict_and_the_token_is_required() {
    let s = studio(Some("tok"));
    let (feed, rx) = controlled_feed(&s.state, None);
    let got = control(&s.app, feed.id(), json!({ "command": "pause" })).await;
    assert_error(&got, StatusCode::UNAUTHORIZED, "unauthorized");
    assert_eq!(rx.try_recv(), Err(TryRecvError::Empty));
    let authed = |command: &str| {
        let mut req = request(
            "POST",
            &format!("/api/live/{}/control", feed.id()),
            Some(json!({ "command": command })),
        );
        req.headers_mut().insert(
            axum::http::header::AUTHORIZATION,
            axum::http::HeaderValue::from_static("Bearer tok"),
        );
        req
    };
    assert_eq!(send(&s.app, authed("pause")).await.0, StatusCode::OK);
    assert_eq!(rx.try_recv(), Ok(ControlRequest::Pause));
    // The run's process is gone (its receiver dropped): nobody would obey.
    drop(rx);
    let got = send(&s.app, authed("resume")).await;
    assert_error(&got, StatusCode::CONFLICT, "conflict");
}

/// The monitor of `flexteam run` said `run-1` for what the journal and the terminal called run 9.
#[tokio::test]
async fn a_feed_numbered_by_the_journal_has_that_number_and_never_takes_a_used_one() {
    let s = studio(None);
    let (nine, _rx) = numbered_feed(&s.state, None, Some(9));
    assert_eq!(nine.id(), "run-9");
    let (again, _rx2) = numbered_feed(&s.state, None, Some(9));
    assert_ne!(again.id(), "run-9", "an id names one feed");
    let (unnumbered, _rx3) = controlled_feed(&s.state, None);
    let ids = [nine.id(), again.id(), unnumbered.id()];
    for (i, a) in ids.iter().enumerate() {
        for b in &ids[i + 1..] {
            assert_ne!(a, b, "{ids:?}");
        }
    }
    assert_eq!(s.state.live().list().len(), 3);
}
