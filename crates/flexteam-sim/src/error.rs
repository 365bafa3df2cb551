//! The simulator's one error type.

use std::fmt;

/// Why a run could not be set up or carried out.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    /// The scenario file is malformed or inconsistent with the task; the message names the
    /// key (and, for syntax and unknown keys, the line).
    Scenario(String),
    /// The task model cannot be simulated.
    Model(String),
    /// The camera or perception could not be set up (e.g. an object type perception cannot use).
    Perception(String),
    /// The coordination agent broke its protocol: a bug, reported instead of a panic.
    Engine(String),
    /// A virtual cell refused a call from its controller (an unknown robot, a robot still
    /// busy, an operation not in the plan, a time that is not a number); nothing changed.
    Command(String),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Scenario(why) => write!(f, "bad scenario: {why}"),
            SimError::Model(why) => write!(f, "cannot simulate this task: {why}"),
            SimError::Perception(why) => write!(f, "cannot set up the camera: {why}"),
            SimError::Engine(why) => write!(f, "coordination agent failed: {why}"),
            SimError::Command(why) => write!(f, "command refused: {why}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<flexteam_engine::EngineError> for SimError {
    fn from(e: flexteam_engine::EngineError) -> Self {
        match e {
            flexteam_engine::EngineError::Model(m) => SimError::Model(m),
            other => SimError::Engine(other.to_string()),
        }
    }
}
