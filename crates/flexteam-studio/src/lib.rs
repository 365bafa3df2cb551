//! flexteam-studio: the studio's HTTP server, `app(state) -> axum::Router`: a JSON API over the same library calls as the `flexteam` CLI, the live-run WebSocket and the embedded web app.
//!
//! ```text
//! let state = AppState::with_journal(Some(Workspace::open(dir)?), token, runs_sqlite);
//! axum::serve(listener, flexteam_studio::app(state)).await?;
//! ```
//!
//! Invariants: the API never re-implements a check or a simulation (it calls
//! `flexteam_model::check_source`, `edit::apply`, `derive::from_goal` and `drops`, `load`,
//! `flexteam_sim::simulate` and `flexteam_report::timeline_from_trace`); every failure is
//! an [`ApiError`]; no request reads or writes outside the workspace folder (but for
//! reading the run journal it was given, never creating it); a save never loses the previous
//! version; with a token, no request is answered without it.

pub mod api;
mod assets;
mod auth;
pub mod document;
mod error;
pub mod live;
pub mod openapi;
pub mod opstate;
mod routes;
pub mod runs;
pub mod simulate;
mod wire;
pub mod workspace;

pub use assets::web_app_built;
pub use auth::is_loopback;
pub use error::ApiError;
pub use workspace::Workspace;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use flexteam_model::Registry;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The largest request body (and file) the studio accepts: far above any task model a
/// person edits, far below what would hurt the machine.
pub const MAX_BODY_BYTES: usize = 8 * 1024 * 1024;

/// What every handler shares: the workspace (none for a monitor-only server), the token,
/// the templates, the live runs and the run journal to list past runs from.
#[derive(Debug, Clone)]
pub struct AppState {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    workspace: Option<Workspace>,
    token: Option<String>,
    registry: Registry,
    live: live::LiveRuns,
    journal: Option<PathBuf>,
}

impl AppState {
    /// `workspace: None` serves only the live monitor (`flexteam simulate --monitor`);
    /// `token: Some` makes every request carry it.
    pub fn new(workspace: Option<Workspace>, token: Option<String>) -> AppState {
        AppState::build(workspace, token, None)
    }

    /// As [`AppState::new`], and lists and replays the runs of the journal at `journal`
    /// (`flexteam run`'s SQLite file). The file is only read; while it does not exist there
    /// are no runs.
    pub fn with_journal(
        workspace: Option<Workspace>,
        token: Option<String>,
        journal: PathBuf,
    ) -> AppState {
        AppState::build(workspace, token, Some(journal))
    }

    fn build(
        workspace: Option<Workspace>,
        token: Option<String>,
        journal: Option<PathBuf>,
    ) -> AppState {
        AppState {
            inner: Arc::new(Inner {
                workspace,
                token: token.filter(|t| !t.is_empty()),
                registry: Registry::default(),
                live: live::LiveRuns::default(),
                journal,
            }),
        }
    }

    /// The run journal's path, when one was given.
    pub fn journal(&self) -> Option<&Path> {
        self.inner.journal.as_deref()
    }

    pub fn workspace(&self) -> Option<&Workspace> {
        self.inner.workspace.as_ref()
    }

    pub fn token(&self) -> Option<&str> {
        self.inner.token.as_deref()
    }

    pub fn registry(&self) -> &Registry {
        &self.inner.registry
    }

    /// The live runs, e.g. to start one from `flexteam simulate --realtime --monitor`.
    pub fn live(&self) -> &live::LiveRuns {
        &self.inner.live
    }

    fn files(&self) -> Result<&Workspace, ApiError> {
        self.workspace().ok_or_else(|| {
            ApiError::not_found(
                "this server only shows a live run (flexteam simulate --monitor); start `flexteam studio` to edit files",
            )
        })
    }
}

/// The whole studio: API, WebSocket and web app, behind the token check and size limit.
pub fn app(state: AppState) -> Router {
    routes::router()
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            auth::check,
        ))
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .with_state(state)
}
