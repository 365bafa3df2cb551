//! The studio's one error type: every failed request answers `{ "error": { "code", "message" } }` with the status its code implies.

use crate::api::{ErrorBody, ErrorCode, ErrorDetail};
use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};

/// A request the studio refuses or could not carry out, said for the user.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ApiError {
    pub code: ErrorCode,
    pub message: String,
}

impl ApiError {
    pub fn new(code: ErrorCode, message: impl Into<String>) -> ApiError {
        ApiError {
            code,
            message: message.into(),
        }
    }

    pub fn not_found(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::NotFound, message)
    }

    pub fn bad_request(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::BadRequest, message)
    }

    pub fn outside_workspace(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::OutsideWorkspace, message)
    }

    pub fn conflict(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::Conflict, message)
    }

    pub fn invalid_model(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::InvalidModel, message)
    }

    pub fn too_large(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::TooLarge, message)
    }

    pub fn unauthorized(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::Unauthorized, message)
    }

    pub fn internal(message: impl Into<String>) -> ApiError {
        ApiError::new(ErrorCode::Internal, message)
    }

    /// A file-system failure on `what` (a workspace path, never a host path).
    pub fn io(what: &str, e: &std::io::Error) -> ApiError {
        match e.kind() {
            std::io::ErrorKind::NotFound => ApiError::not_found(format!("`{what}` does not exist")),
            std::io::ErrorKind::PermissionDenied => {
                ApiError::internal(format!("`{what}`: permission denied"))
            }
            // A name the file system refuses is the request's fault, not the server's (a
            // 300-character name was a 500).
            std::io::ErrorKind::InvalidFilename => ApiError::bad_request(format!(
                "`{what}`: the file system refuses this name (too long, or a part of it is); choose a shorter one"
            )),
            std::io::ErrorKind::NotADirectory | std::io::ErrorKind::IsADirectory => {
                ApiError::bad_request(format!(
                    "`{what}`: a part of this path is a file, or the path is a folder"
                ))
            }
            _ => ApiError::internal(format!("`{what}`: {e}")),
        }
    }

    pub fn status(&self) -> StatusCode {
        match self.code {
            ErrorCode::NotFound => StatusCode::NOT_FOUND,
            ErrorCode::BadRequest => StatusCode::BAD_REQUEST,
            ErrorCode::OutsideWorkspace => StatusCode::FORBIDDEN,
            ErrorCode::Conflict | ErrorCode::ChangedOnDisk => StatusCode::CONFLICT,
            ErrorCode::InvalidModel => StatusCode::UNPROCESSABLE_ENTITY,
            ErrorCode::TooLarge => StatusCode::PAYLOAD_TOO_LARGE,
            ErrorCode::Unauthorized => StatusCode::UNAUTHORIZED,
            ErrorCode::Internal => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }
}

impl std::fmt::Display for ApiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ApiError {}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let status = self.status();
        let body = ErrorBody {
            error: ErrorDetail {
                code: self.code,
                message: self.message,
            },
        };
        let mut response = (status, Json(body)).into_response();
        if status == StatusCode::UNAUTHORIZED {
            response.headers_mut().insert(
                axum::http::header::WWW_AUTHENTICATE,
                axum::http::HeaderValue::from_static("Bearer"),
            );
        }
        response
    }
}

/// axum's own refusals (a malformed JSON body, a body over the limit, a bad path) in the
/// studio's error shape, so the browser has one kind of error to show.
pub fn from_rejection(status: StatusCode, text: String) -> ApiError {
    match status {
        StatusCode::PAYLOAD_TOO_LARGE => ApiError::too_large(format!(
            "the request is larger than the {} MiB the studio accepts",
            crate::MAX_BODY_BYTES / (1024 * 1024)
        )),
        StatusCode::NOT_FOUND => ApiError::not_found(text),
        _ => ApiError::bad_request(text),
    }
}

impl From<axum::extract::rejection::JsonRejection> for ApiError {
    fn from(r: axum::extract::rejection::JsonRejection) -> Self {
        from_rejection(r.status(), r.body_text())
    }
}

impl From<axum::extract::rejection::PathRejection> for ApiError {
    fn from(r: axum::extract::rejection::PathRejection) -> Self {
        from_rejection(r.status(), r.body_text())
    }
}

impl From<axum::extract::rejection::QueryRejection> for ApiError {
    fn from(r: axum::extract::rejection::QueryRejection) -> Self {
        from_rejection(r.status(), r.body_text())
    }
}

/// The model crate's refusal in words; for an invalid model, with its first error.
pub fn model_error(e: &flexteam_model::Error) -> String {
    match e {
        flexteam_model::Error::Invalid(d) => match d.iter().find(|d| d.is_error()) {
            Some(first) => format!("{e}; the first, line {}: {}", first.line, first.message),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}
