//! The model crate's one error type.

use crate::diag::Diagnostic;

#[derive(Debug)]
pub enum Error {
    /// The model has errors; all of them, located, in reading order.
    Invalid(Vec<Diagnostic>),
    /// A structured edit or a goal that cannot be applied to the model, said in the user's words.
    Edit { message: String },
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
            Error::Edit { message } => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {}
