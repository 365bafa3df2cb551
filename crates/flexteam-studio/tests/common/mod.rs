//! Shared helpers of the API tests: a workspace in a temporary folder and requests through `oneshot`.

#![allow(dead_code)]

use axum::Router;
use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use http_body_util::BodyExt;
use serde_json::Value;
use std::path::{Path, PathBuf};
use tower::ServiceExt;

/// A coordinator's event of a real run, as `flexteam run` gets it.
pub fn run_event(
    robot: &str,
    t: f64,
    event: flexteam_protocol::EventKind,
) -> flexteam_protocol::RunEvent {
    flexteam_protocol::RunEvent {
        v: flexteam_protocol::VERSION,
        robot: robot.into(),
        session: format!("{robot}-session"),
        t,
        event,
    }
}

pub fn example(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../examples")
            .join(name),
    )
    .expect("an example model")
}

/// A workspace folder with the palletizing example, a scenario and a model in a subfolder.
pub struct Fixture {
    pub dir: tempfile::TempDir,
    pub app: Router,
}

impl Fixture {
    pub fn new() -> Fixture {
        Fixture::with_token(None)
    }

    pub fn with_token(token: Option<&str>) -> Fixture {
        Fixture::build(token, None)
    }

    /// The workspace, and the runs of the journal at `journal` (which need not exist).
    pub fn with_journal(journal: &Path) -> Fixture {
        Fixture::build(None, Some(journal))
    }

    fn build(token: Option<&str>, journal: Option<&Path>) -> Fixture {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let root = dir.path().join("ws");
        std::fs::create_dir_all(root.join("sub")).expect("folders");
        std::fs::write(root.join("palletizing.xml"), example("palletizing.xml")).expect("write");
        std::fs::write(root.join("sub/stamping.xml"), example("stamping.xml")).expect("write");
        std::fs::write(
            root.join("team.toml"),
            "seed = 3\n[[robot]]\nid = \"robot-1\"\n[[human]]\nid = \"anna\"\n",
        )
        .expect("write");
        std::fs::write(root.join("notes.txt"), "not a model").expect("write");
        let ws = flexteam_studio::Workspace::open(&root).expect("workspace");
        let token = token.map(str::to_string);
        let state = match journal {
            Some(j) => flexteam_studio::AppState::with_journal(Some(ws), token, j.to_path_buf()),
            None => flexteam_studio::AppState::new(Some(ws), token),
        };
        Fixture {
            app: flexteam_studio::app(state),
            dir,
        }
    }

    pub fn root(&self) -> PathBuf {
        self.dir.path().join("ws")
    }

    pub async fn get(&self, uri: &str) -> (StatusCode, Value) {
        send(&self.app, request("GET", uri, None)).await
    }

    pub async fn post(&self, uri: &str, body: Value) -> (StatusCode, Value) {
        send(&self.app, request("POST", uri, Some(body))).await
    }

    pub async fn put(&self, uri: &str, body: Value) -> (StatusCode, Value) {
        send(&self.app, request("PUT", uri, Some(body))).await
    }
}

pub fn request(method: &str, uri: &str, body: Option<Value>) -> Request<Body> {
    let builder = Request::builder().method(method).uri(uri);
    match body {
        Some(v) => builder
            .header(header::CONTENT_TYPE, "application/json")
            .body(Body::from(v.to_string())),
        None => builder.body(Body::empty()),
    }
    .expect("a request")
}

/// The status and the JSON body (`Value::Null` for a body that is not JSON).
pub async fn send(app: &Router, req: Request<Body>) -> (StatusCode, Value) {
    let (status, bytes) = send_raw(app, req).await;
    (
        status,
        serde_json::from_slice(&bytes).unwrap_or(Value::Null),
    )
}

pub async fn send_raw(app: &Router, req: Request<Body>) -> (StatusCode, Vec<u8>) {
    let response = app.clone().oneshot(req).await.expect("the router answers");
    let status = response.status();
    let bytes = response
        .into_body()
        .collect()
        .await
        .expect("a body")
        .to_bytes()
        .to_vec();
    (status, bytes)
}

/// Asserts an error response's status and code.
pub fn assert_error(got: &(StatusCode, Value), status: StatusCode, code: &str) {
    assert_eq!(got.0, status, "{}", got.1);
    assert_eq!(got.1["error"]["code"], code, "{}", got.1);
    assert!(
        got.1["error"]["message"]
            .as_str()
            .is_some_and(|m| !m.is_empty()),
        "{}",
        got.1
    );
}
