//! The engine's one error type.

use std::fmt;

/// Why the coordination agent cannot go on.
#[derive(Debug, Clone, PartialEq)]
pub enum EngineError {
    /// The model cannot be executed (an operation with an unknown template, a cycle).
    Model(String),
    /// The driver broke the protocol: feedback that does not answer the last command.
    Protocol(String),
}

impl fmt::Display for EngineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineError::Model(why) => write!(f, "the task model cannot be executed: {why}"),
            EngineError::Protocol(why) => write!(f, "coordination protocol violated: {why}"),
        }
    }
}

impl std::error::Error for EngineError {}
