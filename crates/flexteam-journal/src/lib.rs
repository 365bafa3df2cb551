//! flexteam-journal: the run journal of `flexteam run`, an embedded SQLite file.
//!
//! Every real run of a task by a team is recorded here as it happens: the task model it was
//! started with (and every model reloaded mid-run), the state of every operation, every
//! event, and for a virtual cell the physical trace lines. A coordinator that crashed
//! continues the same run from the journal (`flexteam run --resume`, see
//! [`Journal::latest_unfinished`]); the studio lists past runs ([`Journal::runs`]) and
//! replays them ([`Journal::events`], [`Journal::trace`]).
//!
//! The journal must survive a `kill -9` at any moment: it is in WAL mode with
//! `synchronous=FULL`, and every write is its own committed transaction, so a crash loses at
//! most the write in flight and never leaves half of one. The journal has no clock: every
//! time is passed in by the caller.

mod error;
mod journal;
mod schema;

use std::fmt;
use std::str::FromStr;

pub use error::JournalError;
pub use journal::Journal;

/// The id of a run in its journal; ids are never reused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RunId(pub i64);

impl fmt::Display for RunId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// What a run is begun with ([`Journal::begin`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NewRun {
    /// The task's name, as the model names it.
    pub task_name: String,
    /// The task model's XML, verbatim: a resumed run continues with exactly this model.
    pub task_xml: String,
    /// The cell the run executes in; `--resume` continues the latest unfinished run of a cell.
    pub cell: String,
    /// The robots of the team, in the order the run was started with.
    pub robots: Vec<String>,
    /// The dispatch strategy's name.
    pub strategy: String,
    /// Wall-clock start, milliseconds since the Unix epoch.
    pub started_unix_ms: i64,
}

/// Defines a closed set of names stored as text: `as_str`, `FromStr`, `Display` and the list
/// of all values, so the enum and its stored spelling cannot drift apart.
macro_rules! named {
    ($(#[$doc:meta])* $name:ident, $what:literal, { $($(#[$vdoc:meta])* $variant:ident = $text:literal),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vdoc])* $variant),+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The name stored in the journal and shown to users.
            pub fn as_str(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }

        impl FromStr for $name {
            type Err = JournalError;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($text => Ok($name::$variant),)+
                    _ => Err(JournalError::UnknownName {
                        what: $what,
                        found: s.to_string(),
                        expected: $name::ALL.iter().map(|v| v.as_str()).collect::<Vec<_>>().join(", "),
                    }),
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

named!(
    /// Where a run stands. Only a `Running` run can be resumed, reloaded or finished.
    RunStatus, "a run status", {
        /// Begun and not finished: either executing now or its coordinator crashed.
        Running = "running",
        /// Every operation done.
        Completed = "completed",
        /// Stopped on purpose before completion.
        Stopped = "stopped",
        /// Ended by a failure that the team could not recover from.
        Failed = "failed",
    }
);

named!(
    /// The state of one operation in a run, as the coordinator last recorded it.
    OpState, "an operation state", {
        /// Its predecessors are not all done.
        Waiting = "waiting",
        /// Ready to be dispatched.
        Candidate = "candidate",
        /// Dispatched to an agent that has not started executing it.
        InProgress = "in_progress",
        /// Being executed.
        Executing = "executing",
        /// Done. Final: the journal never moves an operation out of `Done`.
        Done = "done",
    }
);

/// One operation of a run as [`Journal::ops`] returns it: its id, its state, the agent it is
/// with (if any) and the run time of its last change.
pub type OpRecord = (String, OpState, Option<String>, f64);

/// One run as listed by [`Journal::runs`] and [`Journal::run`].
#[derive(Clone, Debug, PartialEq)]
pub struct RunSummary {
    pub id: RunId,
    /// The name of the task model in force (the last reloaded one, if any).
    pub task_name: String,
    /// [`digest`] of the task model in force: the task version.
    pub task_digest: String,
    pub cell: String,
    pub robots: Vec<String>,
    pub strategy: String,
    pub status: RunStatus,
    pub started_unix_ms: i64,
    /// Set by [`Journal::finish`].
    pub ended_unix_ms: Option<i64>,
    /// Number of events recorded, those of the journal itself included.
    pub events: u64,
    /// Operations of the model in force that are done.
    pub ops_done: u64,
    /// Operations of the model in force.
    pub ops_total: u64,
    /// How many times a coordinator resumed the run.
    pub resumes: u32,
    /// The run of its cell that began afresh instead of resuming this one, which
    /// [`Journal::abandon`] then ended.
    pub abandoned_by: Option<RunId>,
}

/// One recorded event of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct StoredEvent {
    /// 1, 2, 3, .. within its run, without gaps, continuing across resumes.
    pub seq: u64,
    /// Run time as the caller recorded it.
    pub t: f64,
    /// The robot (or human) the event is about, if any.
    pub robot: Option<String>,
    pub kind: String,
    /// The event's JSON, verbatim as recorded.
    pub json: String,
}

/// The version of a task model: the 64-bit FNV-1a hash of its XML's bytes as 16 lowercase hex
/// digits. Stable across platforms and releases, so a digest stored today identifies the same
/// text tomorrow; it detects edits, it is no protection against forgery.
pub fn digest(xml: &str) -> String {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let hash = xml
        .bytes()
        .fold(OFFSET, |h, b| (h ^ u64::from(b)).wrapping_mul(PRIME));
    format!("{hash:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digest_matches_the_published_fnv1a_vectors() {
        assert_eq!(digest(""), "cbf29ce484222325");
        assert_eq!(digest("a"), "af63dc4c8601ec8c");
        assert_eq!(digest("foobar"), "85944171f73967e8");
    }

    #[test]
    fn digest_tells_apart_texts_that_differ_in_one_byte() {
        let xml = "<task name=\"palletizing\"/>";
        assert_ne!(digest(xml), digest("<task name=\"palletizinG\"/>"));
        assert_eq!(digest(xml).len(), 16);
    }

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for s in RunStatus::ALL {
            assert_eq!(s.as_str().parse::<RunStatus>().expect("own name"), *s);
        }
        for s in OpState::ALL {
            assert_eq!(s.as_str().parse::<OpState>().expect("own name"), *s);
        }
        assert_eq!(OpState::InProgress.as_str(), "in_progress");
        let err = "Done".parse::<OpState>().expect_err("names are lowercase");
        assert_eq!(
            err.to_string(),
            "\"Done\" is not an operation state; expected one of waiting, candidate, in_progress, executing, done"
        );
    }
}
