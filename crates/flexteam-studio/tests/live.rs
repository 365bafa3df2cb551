//! Live runs: the message stream derived from a run (each robot's I1/I2 from its notes, what agents do from the trace) and the WebSocket end to end on a real listener.

mod common;

use axum::http::StatusCode;
use common::{Fixture, assert_error, example};
use flexteam_studio::api::{LiveMessage, OpStateKind, SimRequest};
use flexteam_studio::{live, simulate};
use futures_util::StreamExt;
use serde_json::json;
use std::collections::HashMap;
use tokio_tungstenite::tungstenite;

fn ran(humans: usize, strategy: &str, seed: u64) -> simulate::Ran {
    let req = SimRequest {
        text: example("palletizing.xml"),
        humans: Some(humans),
        robots: Some(1),
        strategy: Some(strategy.into()),
        seed: Some(seed),
        scenario: None,
    };
    let registry = flexteam_model::Registry::default();
    simulate::run(simulate::prepare(&req, &registry).expect("prepared"), true).expect("ran")
}

/// Every operation's state after each message.
fn replay(messages: &[live::Timed]) -> Vec<HashMap<String, (OpStateKind, Option<String>)>> {
    let mut now = HashMap::new();
    let mut out = Vec::new();
    for m in messages {
        let ops = match &m.message {
            LiveMessage::Hello { ops, .. } | LiveMessage::Event { ops, .. } => ops.clone(),
            _ => Vec::new(),
        };
        for o in ops {
            now.insert(o.op.clone(), (o.state, o.by.clone()));
        }
        out.push(now.clone());
    }
    out
}

#[test]
fn the_stream_is_hello_one_event_per_trace_line_then_end_and_ends_all_done() {
    let r = ran(1, "memory", 2);
    let messages = live::messages(&r);
    assert_eq!(messages.len(), r.events.len() + 2);
    let LiveMessage::Hello { task, agents, ops } = &messages[0].message else {
        panic!("hello first: {:?}", messages[0]);
    };
    assert_eq!(task, "palletizing");
    assert_eq!(agents.len(), 2);
    assert_eq!(ops.len(), r.prepared.model.task.operations.len());
    // At the start, exactly the operations without predecessors are candidates.
    for (o, info) in ops.iter().zip(&r.prepared.cell.plan.ops) {
        let expected = if info.pred.is_empty() {
            OpStateKind::Candidate
        } else {
            OpStateKind::Waiting
        };
        assert_eq!(o.state, expected, "{}", o.op);
    }
    assert!(matches!(
        messages.last().map(|m| &m.message),
        Some(LiveMessage::End { .. })
    ));
    let times: Vec<f64> = messages.iter().map(|m| m.t).collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "in time order");

    let last = replay(&messages).pop().expect("states");
    assert!(
        last.values().all(|(s, _)| *s == OpStateKind::Done),
        "{last:?}"
    );
    // Who did what agrees with the simulator's own record.
    for d in &r.result.done {
        assert_eq!(last[&d.op].1.as_deref(), Some(d.agent.as_str()), "{}", d.op);
    }
}

#[test]
fn executing_runs_from_dispatch_or_first_pick_to_complete() {
    let r = ran(1, "memory", 5);
    let messages = live::messages(&r);
    let states = replay(&messages);
    let mut saw_robot = false;
    let mut saw_human = false;
    for (m, after) in messages.iter().zip(&states) {
        let LiveMessage::Event { event, .. } = &m.message else {
            continue;
        };
        let json = serde_json::to_value(event).expect("json");
        let (kind, agent, op) = (&json["kind"], json["agent"].as_str(), json["op"].as_str());
        if kind == "dispatch" {
            let op = op.expect("an op");
            assert_eq!(
                after[op],
                (OpStateKind::Executing, agent.map(str::to_string))
            );
            saw_robot = true;
        }
        if kind == "pick" && agent.is_some_and(|a| a.starts_with("human")) {
            let op = op.expect("an op");
            assert_eq!(after[op].0, OpStateKind::Executing);
            saw_human = true;
        }
        if kind == "complete" && json["how"] == "executed" {
            let op = op.expect("an op");
            assert_eq!(after[op], (OpStateKind::Done, agent.map(str::to_string)));
        }
    }
    assert!(saw_robot && saw_human, "both kinds of agent worked");
}

#[test]
fn a_robots_deferrals_show_as_assumed_in_progress() {
    // The paper's strategy defers (I2) operations it sees someone else working on; some
    // seed of a one-human run does (the simulator's own notes test shows the same).
    let found = (1..=10).any(|seed| {
        let messages = live::messages(&ran(1, "paper", seed));
        messages.iter().any(|m| match &m.message {
            LiveMessage::Event { ops, .. } => ops.iter().any(|o| {
                o.state == OpStateKind::AssumedInProgress
                    && o.by.as_deref() == Some("robot-1")
                    && o.i2 == ["robot-1"]
            }),
            _ => false,
        })
    });
    assert!(found);
}

#[tokio::test]
async fn live_runs_are_started_listed_and_refused_with_bad_input() {
    let f = Fixture::new();
    let (status, started) = f
        .post(
            "/api/live",
            json!({"text": example("stamping.xml"), "speed": 10000, "humans": 2, "strategy": "paper"}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{started}");
    let id = started["id"].as_str().expect("an id").to_string();
    let (status, list) = f.get("/api/live").await;
    assert_eq!(status, StatusCode::OK);
    let run = list
        .as_array()
        .expect("runs")
        .iter()
        .find(|r| r["id"] == id.as_str())
        .expect("the run is listed");
    assert_eq!(run["task"], "stamping");
    // The list says who takes part and how, so that runs started side by side differ.
    assert_eq!(run["strategy"], "paper");
    let team: Vec<(&str, &str)> = run["agents"]
        .as_array()
        .expect("agents")
        .iter()
        .map(|a| {
            (
                a["id"].as_str().unwrap_or(""),
                a["kind"].as_str().unwrap_or(""),
            )
        })
        .collect();
    assert_eq!(
        team.iter().filter(|(_, k)| *k == "human").count(),
        2,
        "{team:?}"
    );
    assert_eq!(
        team.iter().filter(|(_, k)| *k == "robot").count(),
        1,
        "{team:?}"
    );
    assert_error(
        &f.post(
            "/api/live",
            json!({"text": example("stamping.xml"), "speed": 0}),
        )
        .await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.post("/api/live", json!({"text": "<broken", "speed": 1}))
            .await,
        StatusCode::UNPROCESSABLE_ENTITY,
        "invalid_model",
    );
    assert_error(
        &f.get("/api/live/run-999/ws").await,
        StatusCode::NOT_FOUND,
        "not_found",
    );
    // Not a WebSocket handshake.
    assert_error(
        &f.get(&format!("/api/live/{id}/ws")).await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
}

/// Serves the app on 127.0.0.1 with an ephemeral port.
async fn serve(state: flexteam_studio::AppState) -> std::net::SocketAddr {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let addr = listener.local_addr().expect("address");
    tokio::spawn(async move {
        let _ = axum::serve(listener, flexteam_studio::app(state)).await;
    });
    addr
}

async fn start(addr: std::net::SocketAddr, token: Option<&str>, speed: f64) -> String {
    let body = json!({"text": example("palletizing.xml"), "humans": 1, "speed": speed}).to_string();
    let auth = token
        .map(|t| format!("Authorization: Bearer {t}\r\n"))
        .unwrap_or_default();
    let request = format!(
        "POST /api/live HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n{auth}Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    let response = raw_http(addr, &request).await;
    let json_start = response.find('{').expect("a JSON body");
    let v: serde_json::Value = serde_json::from_str(response[json_start..].trim()).expect("JSON");
    v["id"].as_str().expect("an id").to_string()
}

/// A plain HTTP/1.1 exchange (the server closes after it), on the blocking pool.
async fn raw_http(addr: std::net::SocketAddr, request: &str) -> String {
    let request = request.to_string();
    tokio::task::spawn_blocking(move || {
        use std::io::{Read, Write};
        let mut s = std::net::TcpStream::connect(addr).expect("connect");
        s.write_all(request.as_bytes()).expect("send");
        let mut out = String::new();
        s.read_to_string(&mut out).expect("read");
        out
    })
    .await
    .expect("the exchange")
}

async fn collect(url: &str) -> Result<Vec<LiveMessage>, tungstenite::Error> {
    let (mut ws, _) = tokio_tungstenite::connect_async(url).await?;
    let mut out = Vec::new();
    while let Some(m) = ws.next().await {
        match m? {
            tungstenite::Message::Text(t) => {
                out.push(serde_json::from_str(t.as_str()).expect("a LiveMessage"))
            }
            tungstenite::Message::Close(_) => break,
            _ => {}
        }
    }
    Ok(out)
}

#[tokio::test]
async fn the_websocket_streams_a_paced_run_from_hello_to_end() {
    let ws = flexteam_studio::Workspace::open(&std::env::temp_dir()).expect("a folder");
    let addr = serve(flexteam_studio::AppState::new(Some(ws), None)).await;
    let started = std::time::Instant::now();
    // Palletizing with a human takes a few simulated minutes; at 2000x that is ~0.1 s.
    let id = start(addr, None, 2000.0).await;
    let messages = collect(&format!("ws://{addr}/api/live/{id}/ws"))
        .await
        .expect("the stream");
    assert!(
        matches!(messages.first(), Some(LiveMessage::Hello { .. })),
        "{:?}",
        messages.first()
    );
    let Some(LiveMessage::End { report }) = messages.last() else {
        panic!("end last: {:?}", messages.last());
    };
    assert!(report.completed);
    let events = messages
        .iter()
        .filter(|m| matches!(m, LiveMessage::Event { .. }))
        .count();
    assert!(events > 10);
    // Paced: the stream took at least the simulated duration divided by the speed.
    let min = std::time::Duration::from_secs_f64(report.makespan_s / 2000.0);
    assert!(
        started.elapsed() >= min,
        "{:?} < {min:?}",
        started.elapsed()
    );

    // A client that connects after the end gets the same messages.
    let again = collect(&format!("ws://{addr}/api/live/{id}/ws"))
        .await
        .expect("the stream");
    assert_eq!(again, messages);
    let runs = raw_http(
        addr,
        "GET /api/live HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n",
    )
    .await;
    assert!(runs.contains("\"state\":\"finished\""), "{runs}");
}

#[tokio::test]
async fn with_a_token_the_websocket_needs_it_in_the_query() {
    let addr = serve(flexteam_studio::AppState::new(None, Some("s3cret".into()))).await;
    let id = start(addr, Some("s3cret"), 5000.0).await;
    let refused = collect(&format!("ws://{addr}/api/live/{id}/ws")).await;
    match refused {
        Err(tungstenite::Error::Http(r)) => assert_eq!(r.status(), 401),
        other => panic!("expected a 401 handshake, got {other:?}"),
    }
    let wrong = collect(&format!("ws://{addr}/api/live/{id}/ws?token=nope")).await;
    assert!(
        matches!(wrong, Err(tungstenite::Error::Http(ref r)) if r.status() == 401),
        "{wrong:?}"
    );
    let messages = collect(&format!("ws://{addr}/api/live/{id}/ws?token=s3cret"))
        .await
        .expect("accepted");
    assert!(matches!(messages.last(), Some(LiveMessage::End { .. })));
}

/// Regression: live runs had no cap; each holds its simulation until it has played, so
/// 500 slow ones held 300 MB. Beyond `MAX_RUNS` playing, a start is refused.
#[tokio::test]
async fn no_more_live_runs_start_than_the_studio_keeps() {
    let f = Fixture::new();
    let slow = json!({"text": example("stamping.xml"), "speed": 0.1});
    for _ in 0..flexteam_studio::live::MAX_RUNS {
        let (status, started) = f.post("/api/live", slow.clone()).await;
        assert_eq!(status, StatusCode::OK, "{started}");
    }
    let refused = f.post("/api/live", slow).await;
    assert_error(&refused, StatusCode::CONFLICT, "conflict");
    let (_, list) = f.get("/api/live").await;
    assert_eq!(
        list.as_array().map(Vec::len),
        Some(flexteam_studio::live::MAX_RUNS)
    );
}
