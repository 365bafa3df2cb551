//! The importers' one error type: which file format, which line, and what was expected there.

use std::fmt;

/// The published formats this crate reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Scholl's SALBP data sets (`.IN2`).
    Salbp,
    /// Otto, Otto and Scholl's SALBP instances (`.alb`).
    Alb,
    /// PSPLIB single-mode RCPSP instances (`.sm`).
    Psplib,
}

impl Format {
    pub const ALL: [Format; 3] = [Format::Salbp, Format::Alb, Format::Psplib];

    /// How messages name the format, e.g. `SALBP .IN2`.
    pub fn label(self) -> &'static str {
        match self {
            Format::Salbp => "SALBP .IN2",
            Format::Alb => "SALBP .alb",
            Format::Psplib => "PSPLIB .sm",
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// A file the importer cannot turn into a precedence graph.
///
/// `line` is 1-based and counts every line terminator (`\n`, `\r\n` or a lone `\r`), so it
/// matches what an editor shows. Problems found only at the end of the file (a missing end
/// mark, a missing block) carry the last line that is not blank.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImportError {
    pub format: Format,
    pub line: usize,
    pub kind: ErrorKind,
}

/// What was wrong; every variant reads as a sentence after `line N:`.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The grammar wants `expected` here; `found` is already phrased (`` `abc` ``, "an empty line").
    Expected { expected: String, found: String },
    /// A task (or job) number outside `1..=tasks`.
    UnknownTask { task: i64, tasks: u64 },
    /// A precedence relation from a task to itself.
    SelfLoop { task: u64 },
    /// The precedence relations form a cycle; `tasks` in edge order, the first repeated at the end.
    Cycle { tasks: Vec<u64> },
    /// Something that may be given once was given again.
    Duplicate { what: String, first_line: usize },
    /// Something required never came.
    Missing { what: String },
    /// More tasks than the importer accepts (a guard against absurd counts); `found` is the
    /// count as the file gives it, with its unit (`2000000 tasks`, `99999999999 jobs`).
    TooManyTasks { found: String, max: u64 },
    /// Valid for the format, but outside what flexteam can import.
    Unsupported { what: String },
}

impl ImportError {
    pub(crate) fn new(format: Format, line: usize, kind: ErrorKind) -> Self {
        ImportError { format, line, kind }
    }

    pub(crate) fn expected(
        format: Format,
        line: usize,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Self {
        Self::new(
            format,
            line,
            ErrorKind::Expected {
                expected: expected.into(),
                found: found.into(),
            },
        )
    }
}

impl fmt::Display for ImportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} line {}: ", self.format, self.line)?;
        match &self.kind {
            ErrorKind::Expected { expected, found } => {
                write!(f, "expected {expected}, found {found}")
            }
            ErrorKind::UnknownTask { task, tasks } => write!(
                f,
                "task {task} does not exist: the file has tasks 1 to {tasks}"
            ),
            ErrorKind::SelfLoop { task } => write!(
                f,
                "task {task} is said to precede itself; a precedence relation needs two different tasks"
            ),
            ErrorKind::Cycle { tasks } => {
                let path: Vec<String> = tasks.iter().map(u64::to_string).collect();
                write!(
                    f,
                    "this precedence relation closes a cycle ({}): no task on it could ever start",
                    path.join(" -> ")
                )
            }
            ErrorKind::Duplicate { what, first_line } => {
                write!(f, "{what} is given again (first on line {first_line})")
            }
            ErrorKind::Missing { what } => write!(f, "the file ends without {what}"),
            ErrorKind::TooManyTasks { found, max } => write!(
                f,
                "{found} is more than the {max} tasks the importer accepts; is this the right file?"
            ),
            ErrorKind::Unsupported { what } => write!(f, "{what}"),
        }
    }
}

impl std::error::Error for ImportError {}
