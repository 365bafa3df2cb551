//! The adapter crate's one error type.

use std::fmt;

/// Why an agent could not start or had to stop.
#[derive(Debug)]
pub enum ZenohError {
    /// The cell file: which file, where, what to do.
    Cell { file: String, message: String },
    /// Zenoh refused a configuration, a session, a declaration or a publication.
    Zenoh(String),
    /// The task model could not be loaded or does not fit the cell.
    Model(String),
    /// A peer sent something this agent cannot act on.
    Protocol(flexteam_protocol::ProtocolError),
    /// The coordination agent or the virtual cell reported an error.
    Engine(String),
    /// Nobody answered in time (an agent that never appeared).
    Timeout(String),
}

impl fmt::Display for ZenohError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ZenohError::Cell { file, message } => write!(f, "cell file {file}: {message}"),
            ZenohError::Zenoh(m) => write!(f, "zenoh: {m}"),
            ZenohError::Model(m) => write!(f, "{m}"),
            ZenohError::Protocol(e) => write!(f, "{e}"),
            ZenohError::Engine(m) => write!(f, "{m}"),
            ZenohError::Timeout(m) => write!(f, "{m}"),
        }
    }
}

// No `source()`: every message already ends with its cause, and the binary prints the
// chain (`{:#}`), which then said it twice ("Is a directory (os error 21): Is a directory
// (os error 21)").
impl std::error::Error for ZenohError {}

impl From<flexteam_protocol::ProtocolError> for ZenohError {
    fn from(e: flexteam_protocol::ProtocolError) -> Self {
        ZenohError::Protocol(e)
    }
}

/// Zenoh's errors are boxed trait objects; their text is what a user can act on.
pub(crate) fn zerr(context: &str) -> impl Fn(zenoh::Error) -> ZenohError + '_ {
    move |e| ZenohError::Zenoh(format!("{context}: {e}"))
}
