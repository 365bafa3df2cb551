//! The model crate's one error type.

use crate::diag::Diagnostic;

#[derive(Debug)]
pub enum Error {
    /// The model has errors; all of them, located, in reading order.
    Invalid(Vec<Diagnostic>),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Invalid(d) => {
                let n = d.iter().filter(|d| d.is_error()).count();
                write!(
                    f,
                    "the task model is invalid ({n} error{})",
                    if n == 1 { "" } else { "s" }
                )
            }
        }
    }
}

impl std::error::Error for Error {}
