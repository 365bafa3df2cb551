//! The endpoints: each a few lines over `document`, `workspace`, `simulate`, `live` and `runs`, with the file work and the computing moved off the async threads.

use crate::api::{
    AnalyzeRequest, DeriveRequest, DeriveResponse, Document, DropView, DropsRequest, DropsResponse,
    EditRequest, EditView, ErrorBody, FileVersion, GoalStackView, LiveCommand, LiveControlRequest,
    LiveControlSent, LiveRequest, LiveRunInfo, LiveStarted, NewFile, ParamInfo, ParamKind,
    RunDetail, RunInfo, SaveRequest, Saved, SimRequest, SimResult, Starter, TemplateInfo,
    Workspace,
};
use crate::{ApiError, AppState, assets, document, live, openapi, runs, simulate};
use axum::Json;
use axum::Router;
use axum::extract::rejection::{JsonRejection, PathRejection};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Path, State};
use axum::response::{IntoResponse, Response};
use axum::routing::{any, get, post};
use flexteam_model::edit::Edit;
use flexteam_model::template::ParamKind as ModelParamKind;

pub fn router() -> Router<AppState> {
    Router::new()
        .route("/api/workspace", get(workspace))
        .route("/api/files", post(create_file))
        .route("/api/files/{*path}", get(read_file).put(save_file))
        .route("/api/versions/{*path}", get(file_version))
        .route("/api/analyze", post(analyze))
        .route("/api/edit", post(edit))
        .route("/api/derive", post(derive))
        .route("/api/derive/drops", post(derive_drops))
        .route("/api/simulate", post(simulate_run))
        .route("/api/live", post(live_start).get(live_list))
        .route("/api/live/{id}/ws", get(live_ws))
        .route("/api/live/{id}/control", post(live_control))
        .route("/api/runs", get(runs_list))
        .route("/api/runs/{id}", get(run_detail))
        .route("/api/openapi.json", get(openapi_json))
        .route("/api", any(no_such_endpoint))
        .route("/api/{*rest}", any(no_such_endpoint))
        .method_not_allowed_fallback(wrong_method)
        .fallback(assets::serve)
}

/// A known endpoint asked with another method: 405, in the one error shape.
async fn wrong_method(method: axum::http::Method, uri: axum::http::Uri) -> Response {
    let e = ApiError::bad_request(format!(
        "{method} is not an operation of {}; /api/openapi.json lists what is",
        uri.path()
    ));
    let mut r = e.into_response();
    *r.status_mut() = axum::http::StatusCode::METHOD_NOT_ALLOWED;
    r
}

/// Runs file work and computation on the blocking pool, so a large model or a long
/// simulation never stalls the server's other requests.
async fn blocking<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(|e| ApiError::internal(format!("the request's work failed: {e}")))?
}

async fn no_such_endpoint() -> ApiError {
    ApiError::not_found("no such API endpoint; the endpoints are listed at /api/openapi.json")
}

async fn openapi_json() -> Response {
    Json(openapi::document()).into_response()
}

#[utoipa::path(get, path = "/api/workspace", tag = "files",
    responses((status = 200, body = Workspace), (status = 401, body = ErrorBody)))]
pub async fn workspace(State(state): State<AppState>) -> Result<Json<Workspace>, ApiError> {
    let templates: Vec<TemplateInfo> = state
        .registry()
        .iter()
        .map(|t| TemplateInfo {
            name: t.name().to_string(),
            description: t.description().to_string(),
            params: t
                .params()
                .iter()
                .map(|p| ParamInfo {
                    name: p.name.to_string(),
                    kind: match p.kind {
                        ModelParamKind::Object => ParamKind::Object,
                        ModelParamKind::Position => ParamKind::Position,
                    },
                    help: p.help.to_string(),
                })
                .collect(),
        })
        .collect();
    let strategies = flexteam_sim::Strategy::ALL
        .iter()
        .map(|s| s.name().to_string())
        .collect();
    let strategy_about = flexteam_sim::Strategy::ALL
        .iter()
        .map(|s| (s.name().to_string(), s.about().to_string()))
        .collect();
    let (name, files, has_files) = match state.workspace().cloned() {
        Some(ws) => {
            let name = ws.name();
            (name, blocking(move || ws.list()).await?, true)
        }
        None => ("live monitor".to_string(), Vec::new(), false),
    };
    Ok(Json(Workspace {
        name,
        files,
        templates,
        strategies,
        strategy_about,
        has_files,
    }))
}

#[utoipa::path(get, path = "/api/files/{path}", tag = "files",
    params(("path" = String, Path, description = "Relative to the workspace, `/`-separated")),
    responses((status = 200, body = Document), (status = 403, body = ErrorBody),
        (status = 404, body = ErrorBody), (status = 413, body = ErrorBody)))]
pub async fn read_file(
    State(state): State<AppState>,
    path: Result<Path<String>, PathRejection>,
) -> Result<Json<Document>, ApiError> {
    let Path(path) = path?;
    let ws = state.files()?.clone();
    let registry = state.registry().clone();
    blocking(move || {
        let file = ws.resolve(&path)?;
        let text = ws.read(&file)?;
        Ok(Json(on_disk(describe(&file, text, &registry))))
    })
    .await
}

#[utoipa::path(get, path = "/api/versions/{path}", tag = "files",
    params(("path" = String, Path, description = "Relative to the workspace, `/`-separated")),
    responses((status = 200, body = FileVersion), (status = 403, body = ErrorBody),
        (status = 404, body = ErrorBody), (status = 413, body = ErrorBody)))]
pub async fn file_version(
    State(state): State<AppState>,
    path: Result<Path<String>, PathRejection>,
) -> Result<Json<FileVersion>, ApiError> {
    let Path(path) = path?;
    let ws = state.files()?.clone();
    blocking(move || {
        let file = ws.resolve(&path)?;
        let text = ws.read(&file)?;
        Ok(Json(FileVersion {
            version: crate::workspace::version(&text),
            path: file.rel,
        }))
    })
    .await
}

/// A document whose text is what the file now holds: with that text's version, for the
/// editor to send back when it saves.
fn on_disk(doc: Document) -> Document {
    Document {
        version: Some(crate::workspace::version(&doc.text)),
        ..doc
    }
}

/// A model is checked; a scenario is read as `flexteam simulate --scenario` reads it.
fn describe(
    file: &crate::workspace::Resolved,
    text: String,
    registry: &flexteam_model::Registry,
) -> Document {
    match file.kind {
        crate::api::FileKind::Model => document::analyze(Some(file.rel.clone()), text, registry),
        // A cell file is read as a scenario too: the error then says what it is.
        crate::api::FileKind::Scenario | crate::api::FileKind::Cell => {
            document::scenario(Some(file.rel.clone()), text)
        }
    }
}

#[utoipa::path(post, path = "/api/files", tag = "files", request_body = NewFile,
    responses((status = 200, body = Document), (status = 403, body = ErrorBody),
        (status = 409, body = ErrorBody)))]
pub async fn create_file(
    State(state): State<AppState>,
    body: Result<Json<NewFile>, JsonRejection>,
) -> Result<Json<Document>, ApiError> {
    let Json(req) = body?;
    let ws = state.files()?.clone();
    let registry = state.registry().clone();
    blocking(move || {
        let file = ws.resolve(&req.path)?;
        if file.kind != crate::api::FileKind::Model {
            return Err(ApiError::bad_request(format!(
                "`{}`: new files are task models, named `*.xml`",
                file.rel
            )));
        }
        let text = match req.from.unwrap_or(Starter::Empty) {
            Starter::Empty => empty_model(&file.rel),
            Starter::Palletizing => PALLETIZING.to_string(),
        };
        ws.create(&file, &text)?;
        Ok(Json(on_disk(document::analyze(
            Some(file.rel),
            text,
            &registry,
        ))))
    })
    .await
}

const PALLETIZING: &str = include_str!("../../../examples/palletizing.xml");

/// The skeleton of a new model: readable as a task, every section present to edit into.
fn empty_model(rel: &str) -> String {
    let stem = rel
        .rsplit('/')
        .next()
        .unwrap_or(rel)
        .trim_end_matches(".xml");
    let name: String = stem
        .chars()
        .map(|c| match c {
            '&' | '<' | '>' | '"' | '\'' => '-',
            c => c,
        })
        .collect();
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<task name="{name}" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
  </workcell>
  <object-types>
  </object-types>
  <objects>
  </objects>
  <operations>
  </operations>
  <precedence>
  </precedence>
</task>
"#
    )
}

#[utoipa::path(put, path = "/api/files/{path}", tag = "files", request_body = SaveRequest,
    params(("path" = String, Path, description = "Relative to the workspace, `/`-separated")),
    responses((status = 200, body = Saved), (status = 403, body = ErrorBody),
        (status = 409, body = ErrorBody), (status = 413, body = ErrorBody),
        (status = 422, body = ErrorBody)))]
pub async fn save_file(
    State(state): State<AppState>,
    path: Result<Path<String>, PathRejection>,
    body: Result<Json<SaveRequest>, JsonRejection>,
) -> Result<Json<Saved>, ApiError> {
    let Path(path) = path?;
    let Json(req) = body?;
    let ws = state.files()?.clone();
    let registry = state.registry().clone();
    blocking(move || {
        let file = ws.resolve(&path)?;
        let doc = describe(&file, req.text.clone(), &registry);
        if !doc.valid && !req.allow_invalid.unwrap_or(false) {
            let errors = doc
                .diagnostics
                .iter()
                .filter(|d| d.severity == crate::api::Severity::Error)
                .count();
            let first = doc
                .diagnostics
                .first()
                .map(|d| format!(" The first, line {}: {}", d.line, d.message))
                .unwrap_or_default();
            return Err(ApiError::invalid_model(format!(
                "`{}` has {errors} error{}; nothing was saved. Fix them, or save with allow_invalid.{first}",
                file.rel,
                if errors == 1 { "" } else { "s" }
            )));
        }
        let backup = ws.save(&file, &req.text, req.base_version.as_deref())?;
        Ok(Json(Saved {
            path: file.rel,
            backup,
            document: on_disk(doc),
        }))
    })
    .await
}

#[utoipa::path(post, path = "/api/analyze", tag = "models", request_body = AnalyzeRequest,
    responses((status = 200, body = Document), (status = 413, body = ErrorBody)))]
pub async fn analyze(
    State(state): State<AppState>,
    body: Result<Json<AnalyzeRequest>, JsonRejection>,
) -> Result<Json<Document>, ApiError> {
    let Json(req) = body?;
    let registry = state.registry().clone();
    blocking(move || Ok(Json(document::analyze(None, req.text, &registry)))).await
}

#[utoipa::path(post, path = "/api/edit", tag = "models", request_body = EditRequest,
    responses((status = 200, body = Document), (status = 400, body = ErrorBody)))]
pub async fn edit(
    State(state): State<AppState>,
    body: Result<Json<EditRequest>, JsonRejection>,
) -> Result<Json<Document>, ApiError> {
    let Json(req) = body?;
    let registry = state.registry().clone();
    blocking(move || {
        let edits: Vec<Edit> = req.edits.into_iter().map(Edit::from).collect();
        let text = flexteam_model::edit::apply(&req.text, &edits, &registry)
            .map_err(|e| ApiError::bad_request(crate::error::model_error(&e)))?;
        Ok(Json(document::analyze(None, text, &registry)))
    })
    .await
}

/// The model a goal-state request is about, and its goal in the library's terms.
fn goal_of(
    text: &str,
    goal: Vec<GoalStackView>,
    registry: &flexteam_model::Registry,
) -> Result<(flexteam_model::Task, Vec<flexteam_model::derive::GoalStack>), ApiError> {
    let task = flexteam_model::read::read(text, registry)
        .task
        .ok_or_else(|| {
            ApiError::bad_request("the text is not a task model; fix it before deriving operations")
        })?;
    Ok((task, goal.into_iter().map(Into::into).collect()))
}

#[utoipa::path(post, path = "/api/derive", tag = "models", request_body = DeriveRequest,
    responses((status = 200, body = DeriveResponse), (status = 400, body = ErrorBody)))]
pub async fn derive(
    State(state): State<AppState>,
    body: Result<Json<DeriveRequest>, JsonRejection>,
) -> Result<Json<DeriveResponse>, ApiError> {
    let Json(req) = body?;
    let registry = state.registry().clone();
    blocking(move || {
        let (task, goal) = goal_of(&req.text, req.goal, &registry)?;
        let edits = flexteam_model::derive::from_goal(&task, &goal, &registry)
            .map_err(|e| ApiError::bad_request(crate::error::model_error(&e)))?;
        Ok(Json(DeriveResponse {
            edits: edits.into_iter().map(EditView::from).collect(),
        }))
    })
    .await
}

#[utoipa::path(post, path = "/api/derive/drops", tag = "models", request_body = DropsRequest,
    responses((status = 200, body = DropsResponse), (status = 400, body = ErrorBody)))]
pub async fn derive_drops(
    State(state): State<AppState>,
    body: Result<Json<DropsRequest>, JsonRejection>,
) -> Result<Json<DropsResponse>, ApiError> {
    let Json(req) = body?;
    let registry = state.registry().clone();
    blocking(move || {
        let (task, goal) = goal_of(&req.text, req.goal, &registry)?;
        let drops = flexteam_model::derive::drops(&task, &goal, &req.object, &registry)
            .map_err(|e| ApiError::bad_request(crate::error::model_error(&e)))?;
        Ok(Json(DropsResponse {
            drops: drops
                .into_iter()
                .map(|(position, refusal)| DropView { position, refusal })
                .collect(),
        }))
    })
    .await
}

#[utoipa::path(post, path = "/api/simulate", tag = "simulation", request_body = SimRequest,
    responses((status = 200, body = SimResult), (status = 400, body = ErrorBody),
        (status = 422, body = ErrorBody)))]
pub async fn simulate_run(
    State(state): State<AppState>,
    body: Result<Json<SimRequest>, JsonRejection>,
) -> Result<Json<SimResult>, ApiError> {
    let Json(req) = body?;
    let registry = state.registry().clone();
    blocking(move || {
        let prepared = simulate::prepare(&req, &registry)?;
        let ran = simulate::run(prepared, false)?;
        Ok(Json(simulate::sim_result(&ran, &registry)))
    })
    .await
}

#[utoipa::path(post, path = "/api/live", tag = "live", request_body = LiveRequest,
    responses((status = 200, body = LiveStarted), (status = 400, body = ErrorBody),
        (status = 409, body = ErrorBody), (status = 422, body = ErrorBody)))]
pub async fn live_start(
    State(state): State<AppState>,
    body: Result<Json<LiveRequest>, JsonRejection>,
) -> Result<Json<LiveStarted>, ApiError> {
    let Json(req) = body?;
    let speed = live::check_speed(req.speed)?;
    // Each live run holds its whole simulation until it has played out, which at speed
    // 0.1 can take hours: 500 of them held 300 MB.
    if state.live().going() >= live::MAX_RUNS {
        return Err(ApiError::conflict(format!(
            "{} live runs are playing; wait for one to finish, or start this one faster",
            live::MAX_RUNS
        )));
    }
    let registry = state.registry().clone();
    let ran =
        blocking(move || simulate::run(simulate::prepare(&req.sim, &registry)?, true)).await?;
    let run = state.live().start(&ran, speed);
    Ok(Json(LiveStarted { id: run.id.clone() }))
}

#[utoipa::path(get, path = "/api/live", tag = "live",
    responses((status = 200, body = Vec<LiveRunInfo>)))]
pub async fn live_list(State(state): State<AppState>) -> Json<Vec<LiveRunInfo>> {
    Json(state.live().list())
}

#[utoipa::path(get, path = "/api/live/{id}/ws", tag = "live",
    params(("id" = String, Path, description = "From `POST /api/live`")),
    responses((status = 101, description = "A WebSocket of `LiveMessage` JSON texts: hello, events, end"),
        (status = 404, body = ErrorBody)))]
pub async fn live_ws(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
    ws: Result<WebSocketUpgrade, axum::extract::ws::rejection::WebSocketUpgradeRejection>,
) -> Result<Response, ApiError> {
    let Path(id) = id?;
    let run = live_run(&state, &id)?;
    let ws = ws.map_err(|e| {
        ApiError::bad_request(format!(
            "{}: connect with a WebSocket client",
            e.body_text()
        ))
    })?;
    Ok(ws.on_upgrade(move |socket| stream(socket, run)))
}

fn live_run(state: &AppState, id: &str) -> Result<std::sync::Arc<live::LiveRun>, ApiError> {
    state.live().get(id).ok_or_else(|| {
        ApiError::not_found(format!("no live run `{id}` (it may have ended long ago)"))
    })
}

#[utoipa::path(post, path = "/api/live/{id}/control", tag = "live", request_body = LiveControlRequest,
    params(("id" = String, Path, description = "A real run's, from `GET /api/live`")),
    responses((status = 200, body = LiveControlSent), (status = 400, body = ErrorBody),
        (status = 404, body = ErrorBody),
        (status = 409, body = ErrorBody, description = "A simulated run, or a finished one: no controls"),
        (status = 422, body = ErrorBody, description = "The model to reload is invalid; nothing was sent")))]
pub async fn live_control(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
    body: Result<Json<LiveControlRequest>, JsonRejection>,
) -> Result<Json<LiveControlSent>, ApiError> {
    let Path(id) = id?;
    let Json(req) = body?;
    let run = live_run(&state, &id)?;
    // Before any file is read: a run without controls is refused as such.
    run.check_controllable()?;
    let request = match req.command {
        LiveCommand::Pause => live::ControlRequest::Pause,
        LiveCommand::Resume => live::ControlRequest::Resume,
        LiveCommand::Stop => live::ControlRequest::Stop,
        LiveCommand::Reload => {
            let state = state.clone();
            let run = run.clone();
            let (name, xml) = blocking(move || reload_source(&state, &run, req.file)).await?;
            live::ControlRequest::Reload { name, xml }
        }
    };
    let task = match &request {
        live::ControlRequest::Reload { name, .. } => Some(name.clone()),
        _ => None,
    };
    run.control(request)?;
    Ok(Json(LiveControlSent {
        command: req.command,
        task,
    }))
}

/// The model a `reload` continues with, checked: a workspace file, or the run's own task
/// file read again. An invalid one is refused with its errors and never reaches the run.
fn reload_source(
    state: &AppState,
    run: &live::LiveRun,
    file: Option<String>,
) -> Result<(String, String), ApiError> {
    let (name, text) = match file {
        Some(path) => {
            let ws = state.files()?;
            let file = ws.resolve(&path)?;
            if file.kind != crate::api::FileKind::Model {
                return Err(ApiError::bad_request(format!(
                    "`{}` is a scenario; a run continues with a task model (`*.xml`)",
                    file.rel
                )));
            }
            let text = ws.read(&file)?;
            (file.rel, text)
        }
        None => {
            let path = run.task_file().ok_or_else(|| {
                ApiError::bad_request(
                    "this run has no task file to read again: choose a model of the workspace (`file`)",
                )
            })?;
            let text = crate::workspace::read_text(&path, &run.task)?;
            // The name the run was started under, as `flexteam control reload` would give it.
            (run.task.clone(), text)
        }
    };
    let report = flexteam_model::check_source(&text, state.registry());
    if !report.is_valid() {
        let errors: Vec<String> = report
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| format!("line {}: {}", d.line, d.message))
            .collect();
        let said = if errors.is_empty() {
            "it cannot be read as a task model".to_string()
        } else {
            errors.join("; ")
        };
        return Err(ApiError::invalid_model(format!(
            "`{name}` is not a valid model, so the run keeps its own; nothing was sent. {said}"
        )));
    }
    Ok((name, text))
}

#[utoipa::path(get, path = "/api/runs", tag = "runs",
    responses((status = 200, body = Vec<RunInfo>, description = "Newest first; empty while there is no run journal"),
        (status = 500, body = ErrorBody)))]
pub async fn runs_list(State(state): State<AppState>) -> Result<Json<Vec<RunInfo>>, ApiError> {
    let journal = state.journal().map(std::path::Path::to_path_buf);
    blocking(move || runs::list(journal.as_deref()).map(Json)).await
}

#[utoipa::path(get, path = "/api/runs/{id}", tag = "runs",
    params(("id" = i64, Path, description = "From `GET /api/runs`")),
    responses((status = 200, body = RunDetail), (status = 400, body = ErrorBody),
        (status = 404, body = ErrorBody), (status = 500, body = ErrorBody)))]
pub async fn run_detail(
    State(state): State<AppState>,
    id: Result<Path<String>, PathRejection>,
) -> Result<Json<RunDetail>, ApiError> {
    let Path(id) = id?;
    let journal = state.journal().map(std::path::Path::to_path_buf);
    let registry = state.registry().clone();
    blocking(move || runs::detail(journal.as_deref(), &id, &registry).map(Json)).await
}

/// Sends the run's messages as they come, until `end` or the client leaves.
async fn stream(mut socket: WebSocket, run: std::sync::Arc<live::LiveRun>) {
    let mut follower = run.follow();
    loop {
        tokio::select! {
            next = follower.next() => {
                let Some(message) = next else { break };
                let Ok(text) = serde_json::to_string(&message) else { break };
                if socket.send(Message::Text(text.into())).await.is_err() {
                    return;
                }
            }
            incoming = socket.recv() => {
                // The monitor sends nothing; a close or an error ends the stream.
                match incoming {
                    Some(Ok(Message::Close(_))) | None | Some(Err(_)) => return,
                    Some(Ok(_)) => {}
                }
            }
        }
    }
    let _ = socket.send(Message::Close(None)).await;
}
