//! The journal file: created when missing or empty, reopened with its runs, and refused
//! (and left byte-for-byte unchanged) when it is not a flexteam journal of a known schema.

mod common;

use std::fs;
use std::path::Path;

use common::{new_run, ops};
use flexteam_journal::{Journal, JournalError, OpState, RunStatus};

/// Opens a file that must be refused, and checks that it was left as it was.
fn refused(path: &Path) -> JournalError {
    let before = fs::read(path).expect("read the file");
    let err = Journal::open(path).expect_err("refused");
    assert_eq!(
        fs::read(path).expect("read the file again"),
        before,
        "{err}"
    );
    err
}

/// A journal file with one run and a few events, closed (its WAL folded into the file).
fn written_journal(path: &Path) {
    let mut journal = Journal::open(path).expect("create");
    let run = journal
        .begin(&new_run("cell-1", 10), &ops(&["a", "b"]))
        .expect("begin");
    for i in 0..200 {
        journal
            .record(run, f64::from(i), None, "tick", &"y".repeat(500))
            .expect("record");
    }
}

#[test]
fn a_missing_file_is_created_and_reopened_with_its_runs() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("runs.journal");
    {
        let mut journal = Journal::open(&path).expect("create");
        assert_eq!(journal.path(), Some(path.as_path()));
        let run = journal
            .begin(&new_run("cell-1", 10), &ops(&["a"]))
            .expect("begin");
        journal
            .set_op(run, "a", OpState::Done, Some("robot-1"), 1.0)
            .expect("done");
        journal
            .record(run, 1.0, None, "complete", "{}")
            .expect("record");
    }
    let mut journal = Journal::open(&path).expect("reopen");
    let run = journal
        .latest_unfinished("cell-1")
        .expect("query")
        .expect("the run");
    assert_eq!((run.events, run.ops_done, run.ops_total), (1, 1, 1));
    journal
        .finish(run.id, RunStatus::Completed, 20)
        .expect("finish");
    assert_eq!(Journal::open_in_memory().expect("memory").path(), None);
}

#[test]
fn an_empty_file_is_initialised() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("empty.journal");
    fs::write(&path, b"").expect("write");
    let mut journal = Journal::open(&path).expect("an empty file is a new journal");
    journal.begin(&new_run("cell-1", 0), &[]).expect("begin");
    assert_eq!(journal.runs().expect("runs").len(), 1);
}

#[test]
fn a_text_file_is_refused_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("notes.txt");
    fs::write(&path, "these are my notes, not a journal\n".repeat(40)).expect("write");
    let err = refused(&path);
    assert!(matches!(err, JournalError::NotAJournal { .. }), "{err}");
    assert_eq!(
        err.to_string(),
        format!(
            "{} is not a flexteam run journal (it is not a SQLite database); it was left \
             unchanged: choose another journal file, or move this one away",
            path.display()
        )
    );
}

#[test]
fn garbage_and_truncated_files_are_refused_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let garbage = dir.path().join("garbage.journal");
    let bytes: Vec<u8> = (0..8192_u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    fs::write(&garbage, bytes).expect("write");
    let err = refused(&garbage);
    assert!(matches!(err, JournalError::NotAJournal { .. }), "{err}");

    let whole = dir.path().join("whole.journal");
    written_journal(&whole);
    let content = fs::read(&whole).expect("read");
    assert!(content.len() > 16 * 4096, "the journal spans many pages");
    for (name, keep) in [
        ("header", 60),
        ("first-page", 4096 + 100),
        ("half", content.len() / 2),
    ] {
        let path = dir.path().join(format!("truncated-{name}.journal"));
        fs::write(&path, &content[..keep]).expect("write");
        let err = refused(&path);
        assert!(
            matches!(
                err,
                JournalError::NotAJournal { .. } | JournalError::Damaged { .. }
            ),
            "{name}: {err}"
        );
    }
}

#[test]
fn a_journal_with_a_damaged_page_is_refused_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("damaged.journal");
    written_journal(&path);
    let mut content = fs::read(&path).expect("read");
    // A page in the middle of the events overwritten by zeros, as a bad sector would: the
    // first page is intact, so only the integrity check at open can find it.
    let page = content.len() / 4096 / 2;
    content[page * 4096..(page + 1) * 4096].fill(0);
    fs::write(&path, &content).expect("write");
    let err = refused(&path);
    assert!(matches!(err, JournalError::Damaged { .. }), "{err}");
    assert!(err.to_string().contains("integrity check: "), "{err}");
}

#[test]
fn another_programs_database_is_refused_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("other.db");
    {
        let conn = rusqlite::Connection::open(&path).expect("sqlite");
        conn.execute_batch("CREATE TABLE mine (x INTEGER); INSERT INTO mine VALUES (1);")
            .expect("other program's schema");
    }
    let err = refused(&path);
    assert!(matches!(err, JournalError::NotAJournal { .. }), "{err}");
    assert!(err.to_string().contains("another program"), "{err}");
}

#[test]
fn a_newer_schema_is_refused_untouched() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("future.journal");
    written_journal(&path);
    {
        let conn = rusqlite::Connection::open(&path).expect("sqlite");
        conn.pragma_update(None, "user_version", 2)
            .expect("a future version");
    }
    let err = refused(&path);
    assert!(
        matches!(err, JournalError::NewerSchema { found: 2, .. }),
        "{err}"
    );
    assert!(
        err.to_string().contains("open it with a newer flexteam"),
        "{err}"
    );
}

#[test]
fn two_connections_share_one_journal() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("shared.journal");
    let mut first = Journal::open(&path).expect("first");
    let mut second = Journal::open(&path).expect("second");
    let run = first
        .begin(&new_run("cell-1", 0), &ops(&["a"]))
        .expect("begin");
    assert_eq!(
        first
            .record(run, 0.0, None, "x", "{}")
            .expect("first writes"),
        1
    );
    assert_eq!(
        second
            .record(run, 1.0, None, "x", "{}")
            .expect("second writes"),
        2
    );
    assert_eq!(first.events(run, 0).expect("events").len(), 2);
    second
        .set_op(run, "a", OpState::Done, None, 1.0)
        .expect("done");
    assert_eq!(first.run(run).expect("summary").ops_done, 1);
}

#[test]
fn a_missing_folder_says_what_to_do() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("no-such-folder").join("runs.journal");
    let err = Journal::open(&path).expect_err("no folder");
    let message = err.to_string();
    assert!(message.contains(&path.display().to_string()), "{message}");
    assert!(
        message.contains("check that its folder exists"),
        "{message}"
    );
    assert!(!path.exists());
}
