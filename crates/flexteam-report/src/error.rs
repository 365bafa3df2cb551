//! The report crate's one error type: inputs that cannot be read.

#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The trace has a bad line.
    Trace(flexteam_trace::Error),
    /// The run metrics JSON does not have the RUN shape.
    Metrics(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Trace(e) => write!(f, "cannot read the trace: {e}"),
            Error::Metrics(m) => write!(f, "cannot read the run metrics: {m}"),
        }
    }
}

// No `source()`: the message already ends with the trace's error, which the binary's
// chain (`{:#}`) would print twice.
impl std::error::Error for Error {}

impl From<flexteam_trace::Error> for Error {
    fn from(e: flexteam_trace::Error) -> Self {
        Error::Trace(e)
    }
}
