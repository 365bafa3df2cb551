//! The trace crate's one error type: a line that is not a valid trace event.

/// A trace line that could not be read, located by its 1-based line number.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    /// 1-based; 0 when the error is not about a line (writing an event).
    pub line: usize,
    pub message: String,
}

impl Error {
    pub fn new(line: usize, message: impl Into<String>) -> Self {
        Error {
            line,
            message: message.into(),
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.message)
        } else {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for Error {}
