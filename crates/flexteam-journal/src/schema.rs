//! The journal's schema, and the checks that decide whether an existing file may be used.
//!
//! An existing file is only read until it is known to be a flexteam journal of a schema this
//! version knows: anything else is refused before the first write, and with checkpoint on
//! close disabled, so that not even a leftover WAL is folded into a file we refuse.

use rusqlite::config::DbConfig;
use rusqlite::{Connection, ErrorCode, TransactionBehavior};

use crate::error::{JournalError, Sql};

/// `PRAGMA user_version` of the schema below. Bump it, with a migration from every older
/// version, whenever the schema changes.
pub(crate) const VERSION: i64 = 1;

/// `PRAGMA application_id` of a flexteam journal ("FTJL"): tells our file apart from any
/// other program's SQLite database, which we must not write to.
const APPLICATION_ID: i64 = 0x4654_4a4c;

/// Version 1. Runs keep their id forever (AUTOINCREMENT) because the studio links to them.
/// `pos` keeps the order in which `begin`/`reload` listed a run's robots and operations.
const SCHEMA: &str = "
CREATE TABLE runs (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    task_name TEXT NOT NULL,
    task_xml TEXT NOT NULL,
    task_digest TEXT NOT NULL,
    cell TEXT NOT NULL,
    strategy TEXT NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('running', 'completed', 'stopped', 'failed')),
    started_unix_ms INTEGER NOT NULL,
    ended_unix_ms INTEGER,
    resumes INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX runs_by_cell ON runs (cell, status);
CREATE TABLE robots (
    run INTEGER NOT NULL REFERENCES runs (id),
    pos INTEGER NOT NULL,
    name TEXT NOT NULL,
    PRIMARY KEY (run, pos)
);
CREATE TABLE ops (
    run INTEGER NOT NULL REFERENCES runs (id),
    op TEXT NOT NULL,
    pos INTEGER NOT NULL,
    state TEXT NOT NULL
        CHECK (state IN ('waiting', 'candidate', 'in_progress', 'executing', 'done')),
    by TEXT,
    t REAL NOT NULL,
    PRIMARY KEY (run, op)
);
CREATE TABLE events (
    run INTEGER NOT NULL REFERENCES runs (id),
    seq INTEGER NOT NULL,
    t REAL NOT NULL,
    robot TEXT,
    kind TEXT NOT NULL,
    json TEXT NOT NULL,
    PRIMARY KEY (run, seq)
);
CREATE TABLE trace (
    run INTEGER NOT NULL REFERENCES runs (id),
    line_no INTEGER NOT NULL,
    line TEXT NOT NULL,
    PRIMARY KEY (run, line_no)
);
";

/// What an existing database holds, read without writing.
enum Found {
    /// No tables and no flexteam marks: a new or empty file, ours to initialise.
    Empty,
    /// A flexteam journal of the current schema.
    Current,
}

/// Makes `conn` a usable journal: initialises an empty database, accepts a current journal
/// after an integrity check, refuses anything else untouched. `on_disk` is false for an
/// in-memory journal, which cannot be in WAL mode.
pub(crate) fn prepare(conn: &mut Connection, on_disk: bool) -> Result<(), JournalError> {
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, true)
        .sql()?;
    conn.busy_timeout(std::time::Duration::from_secs(5)).sql()?;
    if let Found::Empty = inspect(conn)? {
        if on_disk {
            // Before the first table, so the file is never in rollback mode with content.
            let mode: String = conn
                .pragma_update_and_check(None, "journal_mode", "WAL", |row| row.get(0))
                .sql()?;
            if !mode.eq_ignore_ascii_case("wal") {
                return Err(JournalError::BadValue {
                    journal: String::new(),
                    message: format!(
                        "SQLite could not switch it to WAL mode (it stays in {mode:?} mode), \
                         which crash safety needs; put the journal on a local disk"
                    ),
                });
            }
        }
        create(conn)?;
    }
    conn.pragma_update(None, "synchronous", "FULL").sql()?;
    conn.pragma_update(None, "foreign_keys", true).sql()?;
    conn.set_db_config(DbConfig::SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, false)
        .sql()?;
    Ok(())
}

/// Reads what the database is, refusing foreign, newer and damaged ones.
fn inspect(conn: &Connection) -> Result<Found, JournalError> {
    // The first read of the file: a text or garbage file fails here, before any write.
    let tables: i64 = match conn.query_row("SELECT count(*) FROM sqlite_master", [], |r| r.get(0)) {
        Ok(n) => n,
        Err(e) => return Err(refusal(e)),
    };
    let app_id: i64 = conn
        .pragma_query_value(None, "application_id", |r| r.get(0))
        .map_err(refusal)?;
    let version: i64 = conn
        .pragma_query_value(None, "user_version", |r| r.get(0))
        .map_err(refusal)?;
    if tables == 0 && app_id == 0 && version == 0 {
        return Ok(Found::Empty);
    }
    if app_id != APPLICATION_ID {
        return Err(JournalError::NotAJournal {
            journal: String::new(),
            reason: "it is a SQLite database of another program".to_string(),
        });
    }
    if version > VERSION {
        return Err(JournalError::NewerSchema {
            journal: String::new(),
            found: version,
        });
    }
    if version != VERSION {
        return Err(JournalError::Damaged {
            journal: String::new(),
            detail: format!("unknown schema version {version}"),
        });
    }
    // A truncated journal still has a readable first page; only a walk of every page finds
    // the missing ones, and finding them now beats failing in the middle of a run.
    let check: String = conn
        .query_row("PRAGMA quick_check(1)", [], |r| r.get(0))
        .map_err(refusal)?;
    if check != "ok" {
        let detail = check.trim_start_matches("*** in database main ***").trim();
        return Err(JournalError::Damaged {
            journal: String::new(),
            detail: format!("integrity check: {}", detail.replace('\n', "; ")),
        });
    }
    Ok(Found::Current)
}

/// The error for a file that SQLite cannot even read.
fn refusal(e: rusqlite::Error) -> JournalError {
    match e.sqlite_error_code() {
        Some(ErrorCode::NotADatabase) => JournalError::NotAJournal {
            journal: String::new(),
            reason: "it is not a SQLite database".to_string(),
        },
        Some(ErrorCode::DatabaseCorrupt) => JournalError::Damaged {
            journal: String::new(),
            detail: e.to_string(),
        },
        _ => JournalError::Sqlite {
            journal: String::new(),
            doing: "",
            source: e,
        },
    }
}

/// Creates the schema in one transaction; if another process created it first (both saw an
/// empty file), its journal is checked and used instead.
fn create(conn: &mut Connection) -> Result<(), JournalError> {
    let tx = conn
        .transaction_with_behavior(TransactionBehavior::Immediate)
        .sql()?;
    if let Found::Current = inspect(&tx)? {
        return tx.commit().sql();
    }
    tx.execute_batch(SCHEMA).sql()?;
    tx.pragma_update(None, "application_id", APPLICATION_ID)
        .sql()?;
    tx.pragma_update(None, "user_version", VERSION).sql()?;
    tx.commit().sql()
}
