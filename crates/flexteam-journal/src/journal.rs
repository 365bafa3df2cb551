//! The journal itself: one SQLite connection, and a method per thing a run records or reads.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use rusqlite::types::FromSql;
use rusqlite::{
    Connection, OpenFlags, OptionalExtension, Params, Row, Transaction, TransactionBehavior, params,
};
use serde_json::json;

use crate::error::{JournalError, Sql};
use crate::{NewRun, OpRecord, OpState, RunId, RunStatus, RunSummary, StoredEvent, digest, schema};

/// A run journal: an open SQLite database holding every run recorded in it.
///
/// Every write method is one committed transaction, taken with the write lock up front
/// (`BEGIN IMMEDIATE`), so several processes may share a journal: a writer waits up to 5 s
/// for another one, and readers never wait.
///
/// Only resuming, reloading and finishing need a `Running` run; events, operation states and
/// trace lines are still accepted after a run ended, so that a coordinator's last words are
/// kept rather than lost.
#[derive(Debug)]
pub struct Journal {
    conn: Connection,
    path: Option<PathBuf>,
    /// How messages name this journal: its path, or `:memory:`.
    name: String,
}

/// The columns of a [`RunSummary`] but its robots, in the order [`summary_from_row`] reads.
const SUMMARY_SELECT: &str = "
SELECT r.id, r.task_name, r.task_digest, r.cell, r.strategy, r.status,
       r.started_unix_ms, r.ended_unix_ms, r.resumes,
       (SELECT count(*) FROM events e WHERE e.run = r.id),
       (SELECT count(*) FROM ops o WHERE o.run = r.id AND o.state = 'done'),
       (SELECT count(*) FROM ops o WHERE o.run = r.id),
       (SELECT json_extract(e.json, '$.by_run') FROM events e
            WHERE e.run = r.id AND e.kind = 'abandoned' LIMIT 1)
FROM runs r";

impl Journal {
    /// Opens the journal at `path`, creating the file and its schema if the file is missing
    /// or empty.
    ///
    /// A file that is not a SQLite database, the database of another program, a damaged
    /// journal or one of a newer schema is refused with an error saying so, and left
    /// byte-for-byte as it was. Several processes may open the same file.
    pub fn open(path: &Path) -> Result<Journal, JournalError> {
        // No SQLITE_OPEN_URI: a path is a path, even one starting with `file:`.
        let flags = OpenFlags::SQLITE_OPEN_READ_WRITE
            | OpenFlags::SQLITE_OPEN_CREATE
            | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        Journal::prepared(Connection::open_with_flags(path, flags), Some(path))
    }

    /// A journal that lives in memory only, for tests.
    pub fn open_in_memory() -> Result<Journal, JournalError> {
        Journal::prepared(Connection::open_in_memory(), None)
    }

    /// The journal on a freshly opened connection, once its file is checked or initialised.
    fn prepared(
        opened: rusqlite::Result<Connection>,
        path: Option<&Path>,
    ) -> Result<Journal, JournalError> {
        let name = path.map_or_else(|| ":memory:".to_string(), |p| p.display().to_string());
        let ready = opened
            .sql()
            .and_then(|mut conn| schema::prepare(&mut conn, path.is_some()).map(|()| conn));
        match ready {
            Ok(conn) => Ok(Journal {
                conn,
                path: path.map(Path::to_path_buf),
                name,
            }),
            Err(e) => Err(e.located(&name, "open it")),
        }
    }

    /// The journal's file; `None` for an in-memory journal.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Records a new run, `Running`, with the task model and its [`digest`]. Every operation of
    /// `op_ids` starts `Waiting` at time 0, in this order.
    pub fn begin(&mut self, run: &NewRun, op_ids: &[String]) -> Result<RunId, JournalError> {
        self.write("begin a run", |tx| {
            unique(op_ids)?;
            tx.execute(
                "INSERT INTO runs (task_name, task_xml, task_digest, cell, strategy, status,
                                   started_unix_ms)
                 VALUES (?1, ?2, ?3, ?4, ?5, 'running', ?6)",
                params![
                    run.task_name,
                    run.task_xml,
                    digest(&run.task_xml),
                    run.cell,
                    run.strategy,
                    run.started_unix_ms
                ],
            )
            .sql()?;
            let id = RunId(tx.last_insert_rowid());
            let mut robot = tx
                .prepare_cached("INSERT INTO robots (run, pos, name) VALUES (?1, ?2, ?3)")
                .sql()?;
            for (pos, name) in (0_i64..).zip(&run.robots) {
                robot.execute(params![id.0, pos, name]).sql()?;
            }
            for (pos, op) in (0_i64..).zip(op_ids) {
                insert_op(tx, id, op, pos, 0.0)?;
            }
            Ok(id)
        })
    }

    /// The newest (most recently begun) run of `cell` that is still `Running`: the run that
    /// `--resume` continues. Runs of other cells are never returned.
    pub fn latest_unfinished(&self, cell: &str) -> Result<Option<RunSummary>, JournalError> {
        self.read("find the run to resume", |conn| {
            let id: Option<i64> = value(
                conn,
                "SELECT id FROM runs WHERE cell = ?1 AND status = 'running'
                     ORDER BY id DESC LIMIT 1",
                params![cell],
            )?;
            id.map(|id| summary(conn, RunId(id))).transpose()
        })
    }

    /// Counts one more resume of a `Running` run and records a `resumed` event. The event's
    /// time is that of the run's last event (the journal has no clock); its JSON holds the
    /// wall time `{"at_unix_ms": .., "resumes": ..}`.
    pub fn resumed(&mut self, run: RunId, at_unix_ms: i64) -> Result<(), JournalError> {
        self.write("record a resume", |tx| {
            ensure_running(tx, run)?;
            let resumes: Option<i64> = value(
                tx,
                "UPDATE runs SET resumes = resumes + 1 WHERE id = ?1 RETURNING resumes",
                params![run.0],
            )?;
            let body = json!({"at_unix_ms": at_unix_ms, "resumes": resumes});
            append_event(
                tx,
                run,
                last_t(tx, run)?,
                None,
                "resumed",
                &body.to_string(),
            )?;
            Ok(())
        })
    }

    /// Ends a `Running` run that nobody will continue, because run `by` of its cell began
    /// afresh instead of resuming it: it becomes `Failed` at the given wall time, with an
    /// `abandoned` event (at the time of its last event) whose JSON is
    /// `{"at_unix_ms": .., "by_run": ..}`. It can no longer be resumed.
    pub fn abandon(&mut self, run: RunId, by: RunId, at_unix_ms: i64) -> Result<(), JournalError> {
        self.write("abandon a run", |tx| {
            ensure_running(tx, run)?;
            let body = json!({"at_unix_ms": at_unix_ms, "by_run": by.0});
            append_event(
                tx,
                run,
                last_t(tx, run)?,
                None,
                "abandoned",
                &body.to_string(),
            )?;
            tx.execute(
                "UPDATE runs SET status = ?2, ended_unix_ms = ?3 WHERE id = ?1",
                params![run.0, RunStatus::Failed.as_str(), at_unix_ms],
            )
            .sql()?;
            Ok(())
        })
    }

    /// The task model's XML that the run was begun with, or last reloaded with.
    pub fn task_xml(&self, run: RunId) -> Result<String, JournalError> {
        self.read("read a run's task", |conn| {
            value(
                conn,
                "SELECT task_xml FROM runs WHERE id = ?1",
                params![run.0],
            )?
            .ok_or_else(|| unknown_run(run))
        })
    }

    /// Puts a new task model in force mid-run: its name, XML and digest are stored; its
    /// operations are `op_ids`, in this order. Operations kept from the previous model keep
    /// their state, new ones start `Waiting`, dropped ones are removed. Recorded as a
    /// `reloaded` event (at the time of the run's last event) whose JSON names the task, both
    /// digests, and the added and removed operations.
    pub fn reload(
        &mut self,
        run: RunId,
        task_name: &str,
        task_xml: &str,
        op_ids: &[String],
    ) -> Result<(), JournalError> {
        self.write("reload a run's task", |tx| {
            unique(op_ids)?;
            ensure_running(tx, run)?;
            let previous: Option<String> = value(
                tx,
                "SELECT task_digest FROM runs WHERE id = ?1",
                params![run.0],
            )?;
            let old_ops: Vec<String> = rows(
                tx,
                "SELECT op FROM ops WHERE run = ?1 ORDER BY pos",
                params![run.0],
                |r| r.get(0),
            )?;
            let new: HashSet<&str> = op_ids.iter().map(String::as_str).collect();
            let old: HashSet<&str> = old_ops.iter().map(String::as_str).collect();
            let removed: Vec<&str> = old_ops
                .iter()
                .map(String::as_str)
                .filter(|op| !new.contains(op))
                .collect();
            for op in &removed {
                tx.execute(
                    "DELETE FROM ops WHERE run = ?1 AND op = ?2",
                    params![run.0, op],
                )
                .sql()?;
            }
            let t = last_t(tx, run)?;
            let mut added = Vec::new();
            for (pos, op) in (0_i64..).zip(op_ids) {
                if old.contains(op.as_str()) {
                    tx.execute(
                        "UPDATE ops SET pos = ?3 WHERE run = ?1 AND op = ?2",
                        params![run.0, op, pos],
                    )
                    .sql()?;
                } else {
                    insert_op(tx, run, op, pos, t)?;
                    added.push(op.as_str());
                }
            }
            let now = digest(task_xml);
            tx.execute(
                "UPDATE runs SET task_name = ?2, task_xml = ?3, task_digest = ?4 WHERE id = ?1",
                params![run.0, task_name, task_xml, now],
            )
            .sql()?;
            let body = json!({
                "task": task_name,
                "digest": now,
                "previous_digest": previous,
                "added": added,
                "removed": removed,
            });
            append_event(tx, run, t, None, "reloaded", &body.to_string())?;
            Ok(())
        })
    }

    /// Appends an event to the run and returns its sequence number: 1, 2, 3, .. per run,
    /// continuing across resumes and counting the journal's own events. `json` is stored
    /// verbatim, whatever its size.
    pub fn record(
        &mut self,
        run: RunId,
        t: f64,
        robot: Option<&str>,
        kind: &str,
        json: &str,
    ) -> Result<u64, JournalError> {
        self.write("record an event", |tx| {
            finite(t)?;
            status_of(tx, run)?;
            append_event(tx, run, t, robot, kind, json)
        })
    }

    /// Records an operation's new state, who it is with and when. `Done` is final: any later
    /// call for a done operation, `Done` again included, is ignored, so that a resumed
    /// coordinator that has not yet re-seen an operation finish cannot un-finish it, and the
    /// first finisher and time are kept.
    pub fn set_op(
        &mut self,
        run: RunId,
        op: &str,
        state: OpState,
        by: Option<&str>,
        t: f64,
    ) -> Result<(), JournalError> {
        self.write("record an operation's state", |tx| {
            finite(t)?;
            let current: Option<String> = value(
                tx,
                "SELECT state FROM ops WHERE run = ?1 AND op = ?2",
                params![run.0, op],
            )?;
            match current.map(stored::<OpState>).transpose()? {
                None => {
                    status_of(tx, run)?;
                    Err(JournalError::UnknownOp {
                        journal: String::new(),
                        run,
                        op: op.to_string(),
                    })
                }
                Some(OpState::Done) => Ok(()),
                Some(_) => {
                    tx.execute(
                        "UPDATE ops SET state = ?3, by = ?4, t = ?5 WHERE run = ?1 AND op = ?2",
                        params![run.0, op, state.as_str(), by, t],
                    )
                    .sql()?;
                    Ok(())
                }
            }
        })
    }

    /// The run's operations `(id, state, by, t)`, in the order `begin`/`reload` listed them.
    pub fn ops(&self, run: RunId) -> Result<Vec<OpRecord>, JournalError> {
        self.read("read a run's operations", |conn| {
            status_of(conn, run)?;
            let raw: Vec<(String, String, Option<String>, f64)> = rows(
                conn,
                "SELECT op, state, by, t FROM ops WHERE run = ?1 ORDER BY pos",
                params![run.0],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)),
            )?;
            raw.into_iter()
                .map(|(op, state, by, t)| Ok((op, stored(state)?, by, t)))
                .collect()
        })
    }

    /// Appends one physical trace line (a JSON Lines line of the simulator's trace format)
    /// from a virtual cell, for replay. A line must not contain a line break.
    pub fn append_trace(&mut self, run: RunId, line: &str) -> Result<(), JournalError> {
        self.write("record a trace line", |tx| {
            if line.contains(['\n', '\r']) {
                return Err(JournalError::BadValue {
                    journal: String::new(),
                    message: "a trace line contains a line break; append each line on its own"
                        .to_string(),
                });
            }
            status_of(tx, run)?;
            tx.execute(
                "INSERT INTO trace (run, line_no, line)
                 SELECT ?1, coalesce(max(line_no), 0) + 1, ?2 FROM trace WHERE run = ?1",
                params![run.0, line],
            )
            .sql()?;
            Ok(())
        })
    }

    /// The run's physical trace lines, in the order they were appended.
    pub fn trace(&self, run: RunId) -> Result<Vec<String>, JournalError> {
        self.read("read a run's trace", |conn| {
            status_of(conn, run)?;
            rows(
                conn,
                "SELECT line FROM trace WHERE run = ?1 ORDER BY line_no",
                params![run.0],
                |r| r.get(0),
            )
        })
    }

    /// Ends a `Running` run with `status` (not `Running`) at the given wall time.
    pub fn finish(
        &mut self,
        run: RunId,
        status: RunStatus,
        at_unix_ms: i64,
    ) -> Result<(), JournalError> {
        self.write("finish a run", |tx| {
            if status == RunStatus::Running {
                return Err(JournalError::BadValue {
                    journal: String::new(),
                    message: format!(
                        "run {run} cannot finish as \"running\"; finish it as completed, \
                         stopped or failed"
                    ),
                });
            }
            ensure_running(tx, run)?;
            tx.execute(
                "UPDATE runs SET status = ?2, ended_unix_ms = ?3 WHERE id = ?1",
                params![run.0, status.as_str(), at_unix_ms],
            )
            .sql()?;
            Ok(())
        })
    }

    /// Every run in the journal, newest (most recently begun) first.
    pub fn runs(&self) -> Result<Vec<RunSummary>, JournalError> {
        self.read("list the runs", |conn| {
            let found = rows(
                conn,
                &format!("{SUMMARY_SELECT} ORDER BY r.id DESC"),
                [],
                summary_from_row,
            )?;
            found
                .into_iter()
                .map(|run| with_robots(conn, run?))
                .collect()
        })
    }

    /// One run; an id that is not in the journal is [`JournalError::UnknownRun`].
    pub fn run(&self, id: RunId) -> Result<RunSummary, JournalError> {
        self.read("read a run", |conn| summary(conn, id))
    }

    /// How far the run has got in run time: the latest time of its events (0 with none), from
    /// which a resumed run's coordinators go on.
    pub fn reached(&self, run: RunId) -> Result<f64, JournalError> {
        self.read("read a run's time", |conn| {
            status_of(conn, run)?;
            last_t(conn, run)
        })
    }

    /// The run's events with a sequence number greater than `after_seq` (0 for all), in order.
    pub fn events(&self, run: RunId, after_seq: u64) -> Result<Vec<StoredEvent>, JournalError> {
        self.read("read a run's events", |conn| {
            status_of(conn, run)?;
            let after = i64::try_from(after_seq).unwrap_or(i64::MAX);
            rows(
                conn,
                "SELECT seq, t, robot, kind, json FROM events
                 WHERE run = ?1 AND seq > ?2 ORDER BY seq",
                params![run.0, after],
                |r| {
                    Ok(StoredEvent {
                        seq: count(r.get(0)?),
                        t: r.get(1)?,
                        robot: r.get(2)?,
                        kind: r.get(3)?,
                        json: r.get(4)?,
                    })
                },
            )
        })
    }

    /// Runs `f` as one committed transaction holding the write lock from its start, so that
    /// what it reads (the next sequence number, an op's state) is still true when it writes.
    fn write<T>(
        &mut self,
        doing: &'static str,
        f: impl FnOnce(&Transaction<'_>) -> Result<T, JournalError>,
    ) -> Result<T, JournalError> {
        let result: Result<T, JournalError> = (|| {
            let tx = self
                .conn
                .transaction_with_behavior(TransactionBehavior::Immediate)
                .sql()?;
            let value = f(&tx)?;
            tx.commit().sql()?;
            Ok(value)
        })();
        result.map_err(|e| e.located(&self.name, doing))
    }

    /// Runs `f` in one read transaction, so that a summary's counts and robots come from the
    /// same moment even while another process writes.
    fn read<T>(
        &self,
        doing: &'static str,
        f: impl FnOnce(&Connection) -> Result<T, JournalError>,
    ) -> Result<T, JournalError> {
        let result: Result<T, JournalError> = (|| {
            let tx = self.conn.unchecked_transaction().sql()?;
            let value = f(&tx)?;
            tx.commit().sql()?;
            Ok(value)
        })();
        result.map_err(|e| e.located(&self.name, doing))
    }
}

/// The first column of the first row of a query; `None` when there is no row.
fn value<T: FromSql>(
    conn: &Connection,
    sql: &str,
    params: impl Params,
) -> Result<Option<T>, JournalError> {
    conn.prepare_cached(sql)
        .sql()?
        .query_row(params, |r| r.get(0))
        .optional()
        .sql()
}

/// Every row of a query, each mapped by `f`.
fn rows<T>(
    conn: &Connection,
    sql: &str,
    params: impl Params,
    f: impl FnMut(&Row<'_>) -> rusqlite::Result<T>,
) -> Result<Vec<T>, JournalError> {
    let mut stmt = conn.prepare_cached(sql).sql()?;
    stmt.query_map(params, f)
        .sql()?
        .collect::<rusqlite::Result<_>>()
        .sql()
}

fn unknown_run(run: RunId) -> JournalError {
    JournalError::UnknownRun {
        journal: String::new(),
        run,
    }
}

/// The run's status; [`JournalError::UnknownRun`] if there is no such run.
fn status_of(conn: &Connection, run: RunId) -> Result<RunStatus, JournalError> {
    let status: Option<String> = value(
        conn,
        "SELECT status FROM runs WHERE id = ?1",
        params![run.0],
    )?;
    stored(status.ok_or_else(|| unknown_run(run))?)
}

fn ensure_running(conn: &Connection, run: RunId) -> Result<(), JournalError> {
    match status_of(conn, run)? {
        RunStatus::Running => Ok(()),
        status => Err(JournalError::RunEnded {
            journal: String::new(),
            run,
            status,
        }),
    }
}

/// Parses a name read back from the journal: one we cannot parse means a damaged file.
fn stored<T: FromStr<Err = JournalError>>(text: String) -> Result<T, JournalError> {
    text.parse()
        .map_err(|e: JournalError| JournalError::Damaged {
            journal: String::new(),
            detail: format!("a stored value: {e}"),
        })
}

/// SQLite stores NaN as NULL, which would lose the time; refuse it at the call instead.
fn finite(t: f64) -> Result<(), JournalError> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(JournalError::BadValue {
            journal: String::new(),
            message: format!("the time {t} is not a finite number of seconds"),
        })
    }
}

fn unique(op_ids: &[String]) -> Result<(), JournalError> {
    let mut seen = HashSet::new();
    match op_ids.iter().find(|op| !seen.insert(op.as_str())) {
        Some(op) => Err(JournalError::DuplicateOp {
            journal: String::new(),
            op: op.clone(),
        }),
        None => Ok(()),
    }
}

/// Counts and sequence numbers are stored as SQLite integers (i64) and are never negative.
fn count(n: i64) -> u64 {
    u64::try_from(n).unwrap_or(0)
}

fn insert_op(
    conn: &Connection,
    run: RunId,
    op: &str,
    pos: i64,
    t: f64,
) -> Result<(), JournalError> {
    conn.prepare_cached(
        "INSERT INTO ops (run, op, pos, state, by, t) VALUES (?1, ?2, ?3, 'waiting', NULL, ?4)",
    )
    .sql()?
    .execute(params![run.0, op, pos, t])
    .sql()?;
    Ok(())
}

/// The latest time of the run's events, 0 before the first: the time of the journal's own
/// events. The latest, not the last recorded, as two robots' events may come in slightly
/// out of time order.
fn last_t(conn: &Connection, run: RunId) -> Result<f64, JournalError> {
    let t: Option<Option<f64>> = value(
        conn,
        "SELECT max(t) FROM events WHERE run = ?1",
        params![run.0],
    )?;
    Ok(t.flatten().unwrap_or(0.0))
}

fn append_event(
    conn: &Connection,
    run: RunId,
    t: f64,
    robot: Option<&str>,
    kind: &str,
    json: &str,
) -> Result<u64, JournalError> {
    let seq: i64 = conn
        .prepare_cached(
            "INSERT INTO events (run, seq, t, robot, kind, json)
             SELECT ?1, coalesce(max(seq), 0) + 1, ?2, ?3, ?4, ?5 FROM events WHERE run = ?1
             RETURNING seq",
        )
        .sql()?
        .query_row(params![run.0, t, robot, kind, json], |r| r.get(0))
        .sql()?;
    Ok(count(seq))
}

/// One row of [`SUMMARY_SELECT`], robots still empty; a bad stored status is the inner error.
fn summary_from_row(r: &Row<'_>) -> rusqlite::Result<Result<RunSummary, JournalError>> {
    let status: String = r.get(5)?;
    let resumes: i64 = r.get(8)?;
    let fields = RunSummary {
        id: RunId(r.get(0)?),
        task_name: r.get(1)?,
        task_digest: r.get(2)?,
        cell: r.get(3)?,
        robots: Vec::new(),
        strategy: r.get(4)?,
        status: RunStatus::Running,
        started_unix_ms: r.get(6)?,
        ended_unix_ms: r.get(7)?,
        events: count(r.get(9)?),
        ops_done: count(r.get(10)?),
        ops_total: count(r.get(11)?),
        resumes: u32::try_from(resumes).unwrap_or(u32::MAX),
        abandoned_by: r.get::<_, Option<i64>>(12)?.map(RunId),
    };
    Ok(stored(status).map(|status| RunSummary { status, ..fields }))
}

fn with_robots(conn: &Connection, mut run: RunSummary) -> Result<RunSummary, JournalError> {
    run.robots = rows(
        conn,
        "SELECT name FROM robots WHERE run = ?1 ORDER BY pos",
        params![run.id.0],
        |r| r.get(0),
    )?;
    Ok(run)
}

fn summary(conn: &Connection, run: RunId) -> Result<RunSummary, JournalError> {
    let found = conn
        .prepare_cached(&format!("{SUMMARY_SELECT} WHERE r.id = ?1"))
        .sql()?
        .query_row(params![run.0], summary_from_row)
        .optional()
        .sql()?;
    with_robots(conn, found.ok_or_else(|| unknown_run(run))??)
}
