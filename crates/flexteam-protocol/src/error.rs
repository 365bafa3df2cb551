//! The protocol crate's one error type.

use std::fmt;

/// Why a message could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ProtocolError {
    /// Not JSON, or JSON of the wrong shape: where and why.
    Malformed { kind: &'static str, message: String },
    /// A message of a protocol version this build does not speak.
    Version { kind: &'static str, found: u32 },
    /// A name that cannot be part of a key expression.
    BadName { what: &'static str, name: String },
    /// A name longer than [`crate::keys::MAX_NAME_BYTES`].
    LongName { what: &'static str, bytes: usize },
}

impl fmt::Display for ProtocolError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProtocolError::Malformed { kind, message } => {
                write!(f, "malformed {kind} message: {message}")
            }
            ProtocolError::Version { kind, found } => write!(
                f,
                "{kind} message of protocol version {found}, but this agent speaks version {}; \
                 run agents of the same flexteam release",
                crate::VERSION
            ),
            ProtocolError::LongName { what, bytes } => write!(
                f,
                "{what} is {bytes} bytes long; a name may have at most {}",
                crate::keys::MAX_NAME_BYTES
            ),
            ProtocolError::BadName { what, name } => write!(
                f,
                "{what} `{}` cannot be used in a key expression: use letters, digits, `-`, `_` and `.` only",
                // A control character would act on the terminal instead of being shown.
                name.escape_debug()
            ),
        }
    }
}

impl std::error::Error for ProtocolError {}
