//! The journal crate's one error type: what went wrong, with which journal file, and what to do.

use std::fmt;

use rusqlite::ErrorCode;

use crate::{RunId, RunStatus};

/// Everything that can go wrong with a run journal.
///
/// `journal` is the file's path as given to [`crate::Journal::open`] (`:memory:` for an
/// in-memory journal), so that every message names the file it is about.
#[derive(Debug)]
pub enum JournalError {
    /// The file exists but is not a flexteam run journal (not SQLite at all, or the database
    /// of another program). It was not modified.
    NotAJournal { journal: String, reason: String },
    /// The journal was written by a newer flexteam with a schema this one does not know. It
    /// was not modified.
    NewerSchema { journal: String, found: i64 },
    /// The journal is a flexteam journal but its content is damaged (a truncated file, an
    /// unreadable stored value). Refused at open, it was not modified.
    Damaged { journal: String, detail: String },
    /// No run with this id in the journal.
    UnknownRun { journal: String, run: RunId },
    /// The run has no operation with this id.
    UnknownOp {
        journal: String,
        run: RunId,
        op: String,
    },
    /// An operation id listed twice to [`crate::Journal::begin`] or [`crate::Journal::reload`].
    DuplicateOp { journal: String, op: String },
    /// The run has already ended, so it can no longer be resumed, reloaded or finished.
    RunEnded {
        journal: String,
        run: RunId,
        status: RunStatus,
    },
    /// A value passed in that the journal cannot store faithfully (a time that is not a
    /// finite number, a trace line with a line break, `finish` with status `running`).
    BadValue { journal: String, message: String },
    /// A name that is not one of a [`RunStatus`]'s or an [`crate::OpState`]'s.
    UnknownName {
        what: &'static str,
        found: String,
        expected: String,
    },
    /// SQLite failed while doing something (opening the file, writing an event, ...).
    Sqlite {
        journal: String,
        doing: &'static str,
        source: rusqlite::Error,
    },
}

impl JournalError {
    /// Fills in the journal's name, and what was being done for a SQLite failure, into an
    /// error made deep inside a query where neither is known.
    pub(crate) fn located(mut self, name: &str, what: &'static str) -> Self {
        match &mut self {
            JournalError::NotAJournal { journal, .. }
            | JournalError::NewerSchema { journal, .. }
            | JournalError::Damaged { journal, .. }
            | JournalError::UnknownRun { journal, .. }
            | JournalError::UnknownOp { journal, .. }
            | JournalError::DuplicateOp { journal, .. }
            | JournalError::RunEnded { journal, .. }
            | JournalError::BadValue { journal, .. } => {
                if journal.is_empty() {
                    *journal = name.to_string();
                }
            }
            JournalError::Sqlite { journal, doing, .. } => {
                if journal.is_empty() {
                    *journal = name.to_string();
                }
                if doing.is_empty() {
                    *doing = what;
                }
            }
            JournalError::UnknownName { .. } => {}
        }
        self
    }
}

/// What to do about a SQLite failure, by its primary code.
fn advice(source: &rusqlite::Error) -> &'static str {
    match source.sqlite_error_code() {
        Some(ErrorCode::DatabaseBusy | ErrorCode::DatabaseLocked) => {
            "another process kept it locked for more than 5 s; wait for it to finish and retry"
        }
        Some(ErrorCode::DiskFull) => "the disk is full; free some space and retry",
        Some(ErrorCode::ReadOnly | ErrorCode::PermissionDenied) => {
            "check the permissions of the file and of its folder (SQLite writes -wal and -shm files beside it)"
        }
        Some(ErrorCode::CannotOpen) => {
            "check that its folder exists and is writable, and that the path is not a folder"
        }
        Some(ErrorCode::DatabaseCorrupt | ErrorCode::NotADatabase) => {
            "the file is damaged; move it away to start a new journal"
        }
        _ => "retry; if it persists, move the journal away and start a new one",
    }
}

impl fmt::Display for JournalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            JournalError::NotAJournal { journal, reason } => write!(
                f,
                "{journal} is not a flexteam run journal ({reason}); it was left unchanged: \
                 choose another journal file, or move this one away"
            ),
            JournalError::NewerSchema { journal, found } => write!(
                f,
                "the run journal {journal} has schema version {found}, newer than version {} \
                 that this flexteam knows; it was left unchanged: open it with a newer flexteam",
                crate::schema::VERSION
            ),
            JournalError::Damaged { journal, detail } => write!(
                f,
                "the run journal {journal} is damaged ({detail}); its runs cannot be resumed: \
                 move it away to start a new journal"
            ),
            JournalError::UnknownRun { journal, run } => write!(
                f,
                "the run journal {journal} has no run {run}; list its runs to find the right id"
            ),
            JournalError::UnknownOp { journal, run, op } => write!(
                f,
                "run {run} in the run journal {journal} has no operation {op:?}; its operations \
                 are those of the task it was begun or last reloaded with"
            ),
            JournalError::DuplicateOp { journal, op } => write!(
                f,
                "operation id {op:?} is listed twice for a run in the run journal {journal}; \
                 operation ids must be unique: validate the task first"
            ),
            JournalError::RunEnded {
                journal,
                run,
                status,
            } => write!(
                f,
                "run {run} in the run journal {journal} has already ended ({status}); \
                 start a new run instead"
            ),
            JournalError::BadValue { journal, message } => {
                write!(f, "the run journal {journal} refused a value: {message}")
            }
            JournalError::UnknownName {
                what,
                found,
                expected,
            } => write!(f, "{found:?} is not {what}; expected one of {expected}"),
            JournalError::Sqlite {
                journal,
                doing,
                source,
            } => write!(
                f,
                "the run journal {journal} failed to {doing}: {source}; {}",
                advice(source)
            ),
        }
    }
}

// No `source()`: the message already gives SQLite's reason with advice, and the binary
// prints the chain (`{:#}`), which then repeated the reason after the advice.
impl std::error::Error for JournalError {}

/// `?` on a rusqlite result inside the journal: the error's journal and action are filled
/// in by [`JournalError::located`] where the public method knows them.
pub(crate) trait Sql<T> {
    fn sql(self) -> Result<T, JournalError>;
}

impl<T> Sql<T> for rusqlite::Result<T> {
    fn sql(self) -> Result<T, JournalError> {
        self.map_err(|source| JournalError::Sqlite {
            journal: String::new(),
            doing: "",
            source,
        })
    }
}
