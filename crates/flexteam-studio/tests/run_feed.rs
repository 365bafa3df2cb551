//! A real run's live feed (`flexteam run --monitor`): `RunEvent`s pushed one by one become the monitor's operation states and event log, streamed over the WebSocket to clients that connect early or late.

mod common;

use common::{example, run_event as event};
use flexteam_protocol::EventKind;
use flexteam_studio::api::{LiveMessage, OpState, OpStateKind, RunStatus};
use flexteam_studio::live::Feed;
use futures_util::StreamExt;
use std::collections::HashMap;
use tokio_tungstenite::tungstenite;

fn op(kind: fn(String) -> EventKind, id: &str) -> EventKind {
    kind(id.to_string())
}

fn dispatched(id: String) -> EventKind {
    EventKind::Dispatched { op: id }
}

fn executed(id: String) -> EventKind {
    EventKind::Executed { op: id }
}

fn deferred(id: String) -> EventKind {
    EventKind::Deferred { op: id }
}

fn retried(id: String) -> EventKind {
    EventKind::Retried { op: id }
}

fn completed(robot_did_it: bool, id: &str) -> EventKind {
    EventKind::Completed {
        op: id.into(),
        how: if robot_did_it { "executed" } else { "observed" }.into(),
    }
}

/// A feed of the palletizing task for two robots, on `state`'s live runs.
fn palletizing_feed(state: &flexteam_studio::AppState) -> Feed {
    let registry = flexteam_model::Registry::default();
    let model = flexteam_model::load(&example("palletizing.xml"), &registry).expect("valid");
    let cell = flexteam_sim::Cell::new(&model, &registry).expect("a cell");
    state.live().feed(
        "palletizing",
        &cell.plan,
        &["robot-1".to_string(), "robot-2".to_string()],
    )
}

/// Each operation's (state, by, I1, I2) after every message.
fn states(messages: &[LiveMessage]) -> Vec<HashMap<String, OpState>> {
    let mut now = HashMap::new();
    let mut out = Vec::new();
    for m in messages {
        let ops = match m {
            LiveMessage::Hello { ops, .. } | LiveMessage::RunEvent { ops, .. } => ops.clone(),
            _ => Vec::new(),
        };
        for o in ops {
            now.insert(o.op.clone(), o);
        }
        out.push(now.clone());
    }
    out
}

async fn drain(feed: &Feed) -> Vec<LiveMessage> {
    let mut follower = feed.run().follow();
    let mut out = Vec::new();
    // Everything sent so far; the feed is not over, so stop at the first wait.
    while let Ok(Some(m)) =
        tokio::time::timeout(std::time::Duration::from_millis(50), follower.next()).await
    {
        out.push(m);
    }
    out
}

#[tokio::test]
async fn run_events_become_the_monitors_operation_states() {
    let state = flexteam_studio::AppState::new(None, None);
    let mut feed = palletizing_feed(&state);
    let pushed = [
        event(
            "robot-1",
            0.0,
            EventKind::Started {
                task: "palletizing".into(),
                strategy: "memory".into(),
            },
        ),
        event("robot-1", 1.0, op(dispatched, "bottle-1")),
        event("robot-2", 1.2, op(deferred, "bottle-1")),
        event("robot-1", 8.0, op(executed, "bottle-1")),
        event("robot-1", 8.0, completed(true, "bottle-1")),
        event("robot-2", 9.0, op(retried, "bottle-1")),
        event("robot-2", 9.5, completed(false, "bottle-1")),
        event("robot-2", 10.0, op(dispatched, "bottle-2")),
        event(
            "robot-2",
            12.0,
            EventKind::Failed {
                op: "bottle-2".into(),
                reason: "nothing to grasp".into(),
            },
        ),
    ];
    for e in &pushed {
        feed.event(e);
    }
    let messages = drain(&feed).await;
    assert_eq!(
        messages.len(),
        pushed.len() + 1,
        "hello, then one per event"
    );
    let LiveMessage::Hello { task, agents, ops } = &messages[0] else {
        panic!("hello first: {:?}", messages[0]);
    };
    assert_eq!(task, "palletizing");
    assert_eq!(agents.len(), 2);
    assert_eq!(ops.len(), 8);
    let at = states(&messages);
    let s = |i: usize, id: &str| at[i][id].clone();

    assert_eq!(s(0, "bottle-1").state, OpStateKind::Candidate);
    assert_eq!(s(0, "bottle-1").i1, ["robot-1", "robot-2"]);
    assert_eq!(s(0, "lid-1").state, OpStateKind::Waiting);
    // Dispatched: robot-1 executes it.
    assert_eq!(s(2, "bottle-1").state, OpStateKind::Executing);
    assert_eq!(s(2, "bottle-1").by.as_deref(), Some("robot-1"));
    // robot-2 assumes someone does it: its I2.
    assert_eq!(s(3, "bottle-1").i2, ["robot-2"]);
    // Executed and completed: done by robot-1; in robot-1's view its successor is a candidate.
    assert_eq!(s(5, "bottle-1").state, OpStateKind::Done);
    assert_eq!(s(5, "bottle-1").by.as_deref(), Some("robot-1"));
    assert_eq!(s(5, "lid-1").state, OpStateKind::Candidate);
    assert_eq!(s(5, "lid-1").i1, ["robot-1"]);
    // robot-2 sees it done too: lid-1 is in both robots' I1.
    assert_eq!(s(7, "lid-1").i1, ["robot-1", "robot-2"]);
    assert_eq!(s(7, "bottle-1").by.as_deref(), Some("robot-1"));
    // A failed dispatch is no longer executing: a candidate again.
    assert_eq!(s(8, "bottle-2").state, OpStateKind::Executing);
    assert_eq!(s(9, "bottle-2").state, OpStateKind::Candidate);

    // The log: one `run_event` per event, numbered, in words.
    let LiveMessage::RunEvent { event, .. } = &messages[2] else {
        panic!("{:?}", messages[2]);
    };
    assert_eq!(event.seq, 2);
    assert_eq!(event.kind, "dispatched");
    assert_eq!(event.op.as_deref(), Some("bottle-1"));
    assert_eq!(event.robot.as_deref(), Some("robot-1"));
    assert_eq!(event.text, "dispatched bottle-1");
    let LiveMessage::RunEvent { event, .. } = &messages[9] else {
        panic!("{:?}", messages[9]);
    };
    assert_eq!(event.text, "bottle-2 failed: nothing to grasp");

    let info = &state.live().list()[0];
    assert!(info.real);
    assert_eq!(info.sent, pushed.len());
    assert_eq!(info.events, pushed.len());
    assert_eq!(info.state, flexteam_studio::api::LiveRunState::Running);
    // A real run knows its robots, not its people, and has no one strategy to show.
    let team: Vec<&str> = info.agents.iter().map(|a| a.id.as_str()).collect();
    assert_eq!(team, ["robot-1", "robot-2"]);
    assert_eq!(info.strategy, None);
}

#[tokio::test]
async fn the_feed_ends_when_every_robot_is_done_and_ignores_what_comes_after() {
    let state = flexteam_studio::AppState::new(None, None);
    let mut feed = palletizing_feed(&state);
    feed.event(&event("robot-1", 50.0, EventKind::Finished));
    assert!(!feed.run().is_finished(), "robot-2 is still at work");
    feed.event(&event("robot-2", 51.0, EventKind::Stopped));
    assert!(feed.run().is_finished());
    feed.event(&event("robot-2", 52.0, op(dispatched, "bottle-1")));
    let mut follower = feed.run().follow();
    let mut all = Vec::new();
    while let Some(m) = follower.next().await {
        all.push(m);
    }
    assert_eq!(all.len(), 4, "hello, two events, run_end: {all:?}");
    assert_eq!(
        all[3],
        LiveMessage::RunEnd {
            status: Some(RunStatus::Stopped),
            message: "the run was stopped before completion".into(),
        }
    );

    // Every robot finished: completed.
    let mut feed = palletizing_feed(&state);
    feed.event(&event("robot-1", 1.0, EventKind::Finished));
    feed.event(&event("robot-2", 1.0, EventKind::Finished));
    let mut follower = feed.run().follow();
    let mut last = None;
    while let Some(m) = follower.next().await {
        last = Some(m);
    }
    assert!(
        matches!(
            last,
            Some(LiveMessage::RunEnd {
                status: Some(RunStatus::Completed),
                ..
            })
        ),
        "{last:?}"
    );
}

#[tokio::test]
async fn a_feed_dropped_before_its_robots_finished_ends_with_an_unknown_status() {
    let state = flexteam_studio::AppState::new(None, None);
    let mut feed = palletizing_feed(&state);
    feed.event(&event("robot-1", 1.0, op(dispatched, "bottle-1")));
    let run = feed.run().clone();
    drop(feed);
    assert!(run.is_finished());
    let mut follower = run.follow();
    let mut last = None;
    while let Some(m) = follower.next().await {
        last = Some(m);
    }
    let Some(LiveMessage::RunEnd { status, message }) = last else {
        panic!("{last:?}");
    };
    assert_eq!(status, None);
    assert!(
        message.contains("stopped before every robot finished"),
        "{message}"
    );
    assert_eq!(
        state.live().list()[0].state,
        flexteam_studio::api::LiveRunState::Finished
    );
}

async fn collect(url: &str) -> Vec<LiveMessage> {
    let (mut ws, _) = tokio_tungstenite::connect_async(url)
        .await
        .expect("the handshake");
    let mut out = Vec::new();
    while let Some(m) = ws.next().await {
        match m.expect("a frame") {
            tungstenite::Message::Text(t) => {
                out.push(serde_json::from_str(t.as_str()).expect("a LiveMessage"))
            }
            tungstenite::Message::Close(_) => break,
            _ => {}
        }
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn events_pushed_from_the_runs_thread_reach_the_websocket_as_they_happen() {
    let state = flexteam_studio::AppState::new(None, Some("tok".into()));
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let addr = listener.local_addr().expect("address");
    let app = flexteam_studio::app(state.clone());
    tokio::spawn(async move {
        let _ = axum::serve(listener, app).await;
    });

    let mut feed = palletizing_feed(&state);
    let url = format!("ws://{addr}/api/live/{}/ws?token=tok", feed.id());
    feed.event(&event("robot-1", 1.0, op(dispatched, "bottle-1")));
    // A client that is there while the run goes on.
    let early = tokio::spawn({
        let url = url.clone();
        async move { collect(&url).await }
    });
    // The run's own thread pushes, as `flexteam run`'s event loop does.
    let (go, wait) = std::sync::mpsc::channel::<()>();
    let pusher = std::thread::spawn(move || {
        let _ = wait.recv();
        for (i, id) in ["bottle-2", "bottle-3"].iter().enumerate() {
            std::thread::sleep(std::time::Duration::from_millis(20));
            feed.event(&event("robot-2", 2.0 + i as f64, op(dispatched, id)));
        }
        feed.event(&event("robot-1", 9.0, op(executed, "bottle-1")));
        feed.event(&event("robot-1", 10.0, EventKind::Finished));
        feed.event(&event("robot-2", 10.0, EventKind::Finished));
    });
    tokio::time::sleep(std::time::Duration::from_millis(100)).await;
    go.send(()).expect("the pusher waits");
    let seen = tokio::time::timeout(std::time::Duration::from_secs(10), early)
        .await
        .expect("the stream ends with the run")
        .expect("the client task");
    pusher.join().expect("the pusher");

    let kinds: Vec<String> = seen
        .iter()
        .map(|m| match m {
            LiveMessage::Hello { .. } => "hello".to_string(),
            LiveMessage::RunEvent { event, .. } => event.kind.clone(),
            LiveMessage::RunEnd { .. } => "run_end".to_string(),
            other => panic!("not a real run's message: {other:?}"),
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "hello",
            "dispatched",
            "dispatched",
            "dispatched",
            "executed",
            "finished",
            "finished",
            "run_end"
        ]
    );
    let last_states = states(&seen).pop().expect("states");
    assert_eq!(last_states["bottle-1"].state, OpStateKind::Done);
    assert_eq!(last_states["bottle-3"].by.as_deref(), Some("robot-2"));

    // A client that comes after the end gets the same messages.
    assert_eq!(collect(&url).await, seen);
    let info = state.live().list();
    assert!(info[0].real);
    assert_eq!(info[0].events, 6);
}
