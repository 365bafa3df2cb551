//! Crash safety: a writer process killed with SIGKILL in the middle of writing leaves a
//! journal that opens, holds only complete events numbered 1..n without gaps, and lets the
//! next writer continue the same run.
//!
//! The writer is this test binary itself, re-run on its ignored test `crash_writer` with the
//! journal's path in an environment variable.

#![cfg(unix)]

mod common;

use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{new_run, ops};
use flexteam_journal::{Journal, OpState, RunId};

const PATH_VAR: &str = "FLEXTEAM_JOURNAL_CRASH_PATH";
const RUN_VAR: &str = "FLEXTEAM_JOURNAL_CRASH_RUN";
/// Events each writer must have committed before it is killed.
const PER_ROUND: u64 = 40;
const ROUNDS: u64 = 3;

/// The JSON of the event with this sequence number: long enough (16 to 80 KiB) that a kill
/// often lands while SQLite is writing it, and checkable to the last byte.
fn body(seq: u64) -> String {
    let pad = usize::try_from(16_384 + (seq * 7_919) % 65_536).expect("fits");
    let fill = char::from(b'a' + u8::try_from(seq % 26).expect("fits"));
    format!(
        "{{\"seq\":{seq},\"pad\":\"{}\"}}",
        fill.to_string().repeat(pad)
    )
}

/// Every event of the run is complete and they are numbered 1..n; returns n.
fn check_complete(path: &Path, run: RunId) -> u64 {
    let journal = Journal::open(path).expect("the journal opens after a crash");
    let events = journal.events(run, 0).expect("events");
    for (i, event) in (1_u64..).zip(&events) {
        assert_eq!(event.seq, i, "sequence numbers without gaps");
        if event.kind == "written" {
            assert_eq!(event.json, body(event.seq), "event {} complete", event.seq);
            assert_eq!(event.t, event.seq as f64);
        } else {
            assert_eq!(
                event.kind, "resumed",
                "only the writer's and the journal's events"
            );
        }
    }
    // Each written event is followed by its trace line in a transaction of its own, so the
    // line of a writer's last event may be missing, and only that one.
    let trace = journal.trace(run).expect("trace");
    let mut lines = trace.iter().peekable();
    for (i, event) in events.iter().enumerate() {
        if event.kind != "written" {
            continue;
        }
        let line = format!("{{\"seq\":{}}}", event.seq);
        if lines.peek() == Some(&&line) {
            lines.next();
        } else {
            let last_of_its_writer = events.get(i + 1).is_none_or(|e| e.kind == "resumed");
            assert!(last_of_its_writer, "trace line of event {} lost", event.seq);
        }
    }
    assert_eq!(lines.next(), None, "trace lines in event order");
    events.len() as u64
}

#[test]
fn a_writer_killed_mid_write_leaves_a_complete_journal() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("crash.journal");
    let run = Journal::open(&path)
        .expect("create")
        .begin(&new_run("cell-1", 0), &ops(&["a", "b"]))
        .expect("begin");
    let watcher = Journal::open(&path).expect("a second connection to watch the writer");

    let mut total = 0;
    for round in 0..ROUNDS {
        let exe = std::env::current_exe().expect("the test binary");
        let mut child = Command::new(exe)
            .args([
                "crash_writer",
                "--exact",
                "--ignored",
                "--test-threads=1",
                "-q",
            ])
            .env(PATH_VAR, &path)
            .env(RUN_VAR, run.0.to_string())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start the writer");
        let deadline = Instant::now() + Duration::from_secs(120);
        loop {
            let written = watcher.run(run).expect("summary").events;
            if written >= total + PER_ROUND {
                break;
            }
            if let Some(status) = child.try_wait().expect("writer status") {
                let output = child.wait_with_output().expect("writer output");
                panic!(
                    "the writer ended by itself ({status}): {}",
                    String::from_utf8_lossy(&output.stderr)
                );
            }
            assert!(Instant::now() < deadline, "the writer is too slow");
            std::thread::sleep(Duration::from_millis(5));
        }
        // A different moment in each round, so that the kill is not always between writes.
        std::thread::sleep(Duration::from_millis(3 * round + 1));
        child.kill().expect("SIGKILL");
        let output = child.wait_with_output().expect("reap the writer");
        assert_eq!(
            output.status.signal(),
            Some(9),
            "killed, not ended: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        total = check_complete(&path, run);
        assert!(
            total >= (round + 1) * PER_ROUND,
            "{total} events after round {round}"
        );
    }
    let journal = Journal::open(&path).expect("open");
    let summary = journal.run(run).expect("summary");
    assert_eq!(summary.resumes, u32::try_from(ROUNDS).expect("fits"));
    assert_eq!(journal.ops(run).expect("ops")[0].1, OpState::Done);
}

/// The writer process of the test above: resumes the run and writes events until killed.
#[test]
#[ignore = "run only as the child process of a_writer_killed_mid_write_leaves_a_complete_journal"]
fn crash_writer() {
    let path = std::env::var_os(PATH_VAR).expect("started by the crash test, with the path");
    let run = RunId(
        std::env::var(RUN_VAR)
            .expect("started by the crash test, with the run")
            .parse()
            .expect("a run id"),
    );
    let mut journal = Journal::open(Path::new(&path)).expect("open");
    journal.resumed(run, 1).expect("resume");
    journal
        .set_op(run, "a", OpState::Done, Some("robot-1"), 0.0)
        .expect("done");
    loop {
        let next = journal.run(run).expect("summary").events + 1;
        let seq = journal
            .record(run, next as f64, Some("robot-1"), "written", &body(next))
            .expect("record");
        assert_eq!(seq, next, "a single writer gets the next number");
        journal
            .append_trace(run, &format!("{{\"seq\":{seq}}}"))
            .expect("trace");
        // Not Done is ignored for a done op: each resumed writer tries to un-finish it.
        journal
            .set_op(run, "a", OpState::Executing, None, next as f64)
            .expect("set");
    }
}
