//! What a request can go wrong with, and the answer each gives.

use std::time::Duration;

use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde_json::json;

/// A request that could not be answered as asked. Answers `{"error": "one line",
/// "field": "ship.speed" | null}` with the status of [`ServeError::status`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ServeError {
    /// The request is not a scenario the planner can use, or breaks a limit: 400. The
    /// message is `seafield plan`'s, without the file name.
    #[error("{message}")]
    Invalid {
        /// One line: the field path, the bad value and what is wrong.
        message: String,
        /// The path of the offending value (`ship.speed`, `obstacles[2].radius`), when
        /// the error is about one.
        field: Option<String>,
    },
    /// No plan could start within the time limit (every slot busy): 503.
    #[error("busy: no plan could start within {} s; try again", .0.as_secs_f64())]
    Busy(Duration),
    /// The plan did not finish within the time limit: 504. Its thread finishes its
    /// (bounded) work all the same.
    #[error("the plan took longer than the server's limit of {} s", .0.as_secs_f64())]
    TimedOut(Duration),
    /// A bug (a plan that panicked): 500.
    #[error("internal error: {0} (this is a bug; please report it)")]
    Internal(String),
}

impl ServeError {
    /// A 400 about the value at `field`.
    pub(crate) fn at(field: &str, message: String) -> ServeError {
        ServeError::Invalid {
            message,
            field: Some(field.to_owned()),
        }
    }

    /// The HTTP status it answers.
    pub fn status(&self) -> StatusCode {
        match self {
            ServeError::Invalid { .. } => StatusCode::BAD_REQUEST,
            ServeError::Busy(_) => StatusCode::SERVICE_UNAVAILABLE,
            ServeError::TimedOut(_) => StatusCode::GATEWAY_TIMEOUT,
            ServeError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }
}

impl From<seafield_io::ScenarioError> for ServeError {
    fn from(e: seafield_io::ScenarioError) -> Self {
        ServeError::Invalid {
            message: e.to_string(),
            field: e.field().map(str::to_owned),
        }
    }
}

impl From<seafield::ValidationError> for ServeError {
    fn from(e: seafield::ValidationError) -> Self {
        ServeError::from(seafield_io::ScenarioError::new(
            seafield_io::ScenarioErrorKind::Invalid(e),
        ))
    }
}

impl IntoResponse for ServeError {
    fn into_response(self) -> Response {
        let field = match &self {
            ServeError::Invalid { field, .. } => field.clone(),
            _ => None,
        };
        let body = json!({"error": self.to_string(), "field": field});
        (self.status(), Json(body)).into_response()
    }
}
