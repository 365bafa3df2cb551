//! A run's life in the journal: begin, events, operation states, reload, resume, finish and
//! listing, against an in-memory journal.

mod common;

use common::{TASK_XML, journal_with_run, new_run, ops};
use flexteam_journal::{Journal, JournalError, OpState, RunId, RunStatus, digest};

#[test]
fn a_run_round_trips_with_its_events_and_operation_states() {
    let (mut journal, run) = journal_with_run();
    assert_eq!(
        journal
            .record(run, 0.5, Some("robot-1"), "dispatch", r#"{"op":"a"}"#)
            .expect("record"),
        1
    );
    assert_eq!(
        journal
            .record(run, 1.25, None, "note", "{}")
            .expect("record"),
        2
    );
    journal
        .set_op(run, "a", OpState::Executing, Some("robot-1"), 0.5)
        .expect("set a");
    journal
        .set_op(run, "a", OpState::Done, Some("robot-1"), 1.25)
        .expect("set a");
    journal
        .set_op(run, "b", OpState::Candidate, None, 1.25)
        .expect("set b");
    journal
        .append_trace(run, r#"{"t":0.0,"kind":"start"}"#)
        .expect("trace");
    journal
        .append_trace(run, r#"{"t":1.3,"kind":"end"}"#)
        .expect("trace");

    let events = journal.events(run, 0).expect("events");
    assert_eq!(events.len(), 2);
    assert_eq!(events[0].seq, 1);
    assert_eq!(events[0].t, 0.5);
    assert_eq!(events[0].robot.as_deref(), Some("robot-1"));
    assert_eq!(events[0].kind, "dispatch");
    assert_eq!(events[0].json, r#"{"op":"a"}"#);
    assert_eq!(events[1].robot, None);
    assert_eq!(journal.events(run, 1).expect("events after 1").len(), 1);
    assert_eq!(
        journal.events(run, u64::MAX).expect("none after max").len(),
        0
    );

    assert_eq!(
        journal.ops(run).expect("ops"),
        vec![
            (
                "a".to_string(),
                OpState::Done,
                Some("robot-1".to_string()),
                1.25
            ),
            ("b".to_string(), OpState::Candidate, None, 1.25),
            ("c".to_string(), OpState::Waiting, None, 0.0),
        ]
    );
    assert_eq!(
        journal.trace(run).expect("trace"),
        vec![r#"{"t":0.0,"kind":"start"}"#, r#"{"t":1.3,"kind":"end"}"#]
    );
    assert_eq!(journal.task_xml(run).expect("xml"), TASK_XML);

    journal
        .finish(run, RunStatus::Completed, 9_000)
        .expect("finish");
    let summary = journal.run(run).expect("summary");
    assert_eq!(summary.id, run);
    assert_eq!(summary.task_name, "palletizing");
    assert_eq!(summary.task_digest, digest(TASK_XML));
    assert_eq!(summary.cell, "cell-1");
    assert_eq!(summary.robots, vec!["robot-1", "robot-2"]);
    assert_eq!(summary.strategy, "paper");
    assert_eq!(summary.status, RunStatus::Completed);
    assert_eq!(summary.started_unix_ms, 1_000);
    assert_eq!(summary.ended_unix_ms, Some(9_000));
    assert_eq!(
        (summary.events, summary.ops_done, summary.ops_total),
        (2, 1, 3)
    );
    assert_eq!(summary.resumes, 0);
}

#[test]
fn a_done_operation_stays_done() {
    let (mut journal, run) = journal_with_run();
    journal
        .set_op(run, "a", OpState::Done, Some("robot-1"), 2.0)
        .expect("done");
    journal
        .set_op(run, "a", OpState::Waiting, None, 3.0)
        .expect("ignored");
    journal
        .set_op(run, "a", OpState::Executing, Some("robot-2"), 4.0)
        .expect("ignored");
    journal
        .set_op(run, "a", OpState::Done, Some("robot-2"), 5.0)
        .expect("ignored");
    let a = &journal.ops(run).expect("ops")[0];
    assert_eq!(
        a,
        &(
            "a".to_string(),
            OpState::Done,
            Some("robot-1".to_string()),
            2.0
        )
    );
}

#[test]
fn a_resume_counts_and_continues_the_sequence_numbers() {
    let (mut journal, run) = journal_with_run();
    assert_eq!(journal.reached(run).expect("time"), 0.0, "no event yet");
    for i in 1..=3_u64 {
        assert_eq!(
            journal
                .record(run, i as f64, None, "tick", "{}")
                .expect("record"),
            i
        );
    }
    journal.resumed(run, 61_000).expect("resume");
    assert_eq!(
        journal
            .record(run, 4.0, None, "tick", "{}")
            .expect("record"),
        5
    );
    journal.resumed(run, 62_000).expect("resume again");

    let events = journal.events(run, 0).expect("events");
    let seqs: Vec<u64> = events.iter().map(|e| e.seq).collect();
    assert_eq!(seqs, vec![1, 2, 3, 4, 5, 6]);
    assert_eq!(events[3].kind, "resumed");
    assert_eq!(events[3].t, 3.0, "the time of the event before it");
    assert_eq!(events[3].json, r#"{"at_unix_ms":61000,"resumes":1}"#);
    assert_eq!(events[5].json, r#"{"at_unix_ms":62000,"resumes":2}"#);
    assert_eq!(journal.run(run).expect("summary").resumes, 2);
    assert_eq!(
        journal.reached(run).expect("time"),
        4.0,
        "the latest event's"
    );
}

#[test]
fn a_reload_keeps_the_states_of_kept_operations() {
    let (mut journal, run) = journal_with_run();
    journal
        .record(run, 7.5, None, "tick", "{}")
        .expect("record");
    journal
        .set_op(run, "a", OpState::Done, Some("robot-1"), 3.0)
        .expect("a");
    journal
        .set_op(run, "c", OpState::Executing, Some("robot-2"), 7.0)
        .expect("c");
    let new_xml = r#"<task name="palletizing-2" format="1"/>"#;
    journal
        .reload(run, "palletizing-2", new_xml, &ops(&["d", "c", "a"]))
        .expect("reload");

    assert_eq!(
        journal.ops(run).expect("ops"),
        vec![
            ("d".to_string(), OpState::Waiting, None, 7.5),
            (
                "c".to_string(),
                OpState::Executing,
                Some("robot-2".to_string()),
                7.0
            ),
            (
                "a".to_string(),
                OpState::Done,
                Some("robot-1".to_string()),
                3.0
            ),
        ]
    );
    assert_eq!(journal.task_xml(run).expect("xml"), new_xml);
    let summary = journal.run(run).expect("summary");
    assert_eq!(summary.task_name, "palletizing-2");
    assert_eq!(summary.task_digest, digest(new_xml));
    assert_eq!((summary.ops_done, summary.ops_total), (1, 3));
    let last = journal.events(run, 1).expect("events");
    assert_eq!(last.len(), 1);
    assert_eq!(last[0].kind, "reloaded");
    assert_eq!(
        last[0].json,
        format!(
            r#"{{"task":"palletizing-2","digest":"{}","previous_digest":"{}","added":["d"],"removed":["b"]}}"#,
            digest(new_xml),
            digest(TASK_XML)
        )
    );
    let err = journal
        .set_op(run, "b", OpState::Done, None, 8.0)
        .expect_err("b was dropped");
    assert!(
        matches!(err, JournalError::UnknownOp { ref op, .. } if op == "b"),
        "{err}"
    );
}

#[test]
fn latest_unfinished_is_the_newest_running_run_of_that_cell_only() {
    let mut journal = Journal::open_in_memory().expect("journal");
    let no_ops = ops(&[]);
    let old = journal
        .begin(&new_run("cell-1", 100), &no_ops)
        .expect("old");
    let newest = journal
        .begin(&new_run("cell-1", 200), &no_ops)
        .expect("newest");
    let finished = journal
        .begin(&new_run("cell-1", 300), &no_ops)
        .expect("finished");
    journal
        .finish(finished, RunStatus::Failed, 400)
        .expect("finish");
    let other = journal
        .begin(&new_run("cell-2", 500), &no_ops)
        .expect("other cell");

    let found = journal
        .latest_unfinished("cell-1")
        .expect("query")
        .expect("a run");
    assert_eq!(found.id, newest);
    journal
        .finish(newest, RunStatus::Stopped, 600)
        .expect("finish");
    assert_eq!(
        journal
            .latest_unfinished("cell-1")
            .expect("query")
            .map(|r| r.id),
        Some(old)
    );
    assert_eq!(
        journal
            .latest_unfinished("cell-2")
            .expect("query")
            .map(|r| r.id),
        Some(other)
    );
    assert_eq!(journal.latest_unfinished("cell-3").expect("query"), None);
    assert_eq!(
        journal
            .latest_unfinished("cell-%")
            .expect("no LIKE pattern"),
        None
    );

    let listed: Vec<RunId> = journal.runs().expect("runs").iter().map(|r| r.id).collect();
    assert_eq!(listed, vec![other, finished, newest, old], "newest first");
}

#[test]
fn unknown_runs_and_ended_runs_are_refused_with_clear_errors() {
    let (mut journal, run) = journal_with_run();
    let missing = RunId(run.0 + 41);
    for err in [
        journal.run(missing).expect_err("unknown"),
        journal.events(missing, 0).expect_err("unknown"),
        journal.ops(missing).expect_err("unknown"),
        journal.trace(missing).expect_err("unknown"),
        journal.task_xml(missing).expect_err("unknown"),
        journal
            .record(missing, 0.0, None, "x", "{}")
            .expect_err("unknown"),
        journal
            .set_op(missing, "a", OpState::Done, None, 0.0)
            .expect_err("unknown"),
    ] {
        assert!(
            matches!(err, JournalError::UnknownRun { run, .. } if run == missing),
            "{err}"
        );
        assert_eq!(
            err.to_string(),
            format!(
                "the run journal :memory: has no run {missing}; list its runs to find the right id"
            )
        );
    }

    let err = journal
        .finish(run, RunStatus::Running, 1)
        .expect_err("not an end");
    assert!(matches!(err, JournalError::BadValue { .. }), "{err}");
    journal.finish(run, RunStatus::Stopped, 2).expect("finish");
    for err in [
        journal
            .finish(run, RunStatus::Completed, 3)
            .expect_err("ended"),
        journal.resumed(run, 3).expect_err("ended"),
        journal
            .reload(run, "t", "<task/>", &ops(&["a"]))
            .expect_err("ended"),
    ] {
        assert!(
            matches!(
                err,
                JournalError::RunEnded {
                    status: RunStatus::Stopped,
                    ..
                }
            ),
            "{err}"
        );
    }
    assert_eq!(
        journal.run(run).expect("summary").ended_unix_ms,
        Some(2),
        "unchanged"
    );
}

#[test]
fn bad_values_are_refused_and_nothing_is_half_written() {
    let mut journal = Journal::open_in_memory().expect("journal");
    let err = journal
        .begin(&new_run("cell-1", 0), &ops(&["a", "b", "a"]))
        .expect_err("duplicate");
    assert!(
        matches!(err, JournalError::DuplicateOp { ref op, .. } if op == "a"),
        "{err}"
    );
    assert!(
        journal.runs().expect("runs").is_empty(),
        "the failed begin left no run"
    );

    let run = journal
        .begin(&new_run("cell-1", 0), &ops(&["a"]))
        .expect("begin");
    let err = journal
        .record(run, f64::NAN, None, "x", "{}")
        .expect_err("NaN");
    assert!(matches!(err, JournalError::BadValue { .. }), "{err}");
    let err = journal.append_trace(run, "{}\n{}").expect_err("two lines");
    assert!(matches!(err, JournalError::BadValue { .. }), "{err}");
    let err = journal
        .reload(run, "t", "<task/>", &ops(&["b", "b"]))
        .expect_err("dup");
    assert!(matches!(err, JournalError::DuplicateOp { .. }), "{err}");
    assert_eq!(journal.events(run, 0).expect("events").len(), 0);
    assert_eq!(
        journal.ops(run).expect("ops")[0].0,
        "a",
        "the failed reload changed nothing"
    );
}

#[test]
fn hostile_text_is_stored_verbatim() {
    let mut journal = Journal::open_in_memory().expect("journal");
    let evil = "robot'); DROP TABLE runs; -- \"x\" \u{0} é 🤖";
    let mut run_spec = new_run(evil, 0);
    run_spec.task_name = evil.to_string();
    run_spec.strategy = evil.to_string();
    run_spec.robots = vec![evil.to_string(), "%".to_string()];
    let op_ids = ops(&[evil, "' OR 1=1 --"]);
    let run = journal.begin(&run_spec, &op_ids).expect("begin");

    let huge = format!("{{\"blob\":\"{}\"}}", "x".repeat(1 << 20));
    let seq = journal
        .record(run, 1.0, Some(evil), evil, &huge)
        .expect("1 MiB event");
    assert_eq!(seq, 1);
    journal
        .set_op(run, evil, OpState::Done, Some(evil), 1.0)
        .expect("evil op");
    journal.append_trace(run, evil).expect("trace");

    let events = journal.events(run, 0).expect("events");
    assert_eq!(events[0].json, huge);
    assert_eq!(events[0].kind, evil);
    assert_eq!(events[0].robot.as_deref(), Some(evil));
    let summary = journal.run(run).expect("summary");
    assert_eq!(summary.task_name, evil);
    assert_eq!(summary.strategy, evil);
    assert_eq!(summary.robots, vec![evil, "%"]);
    assert_eq!(
        journal
            .latest_unfinished(evil)
            .expect("query")
            .map(|r| r.id),
        Some(run)
    );
    let stored = journal.ops(run).expect("ops");
    assert_eq!(
        stored[0],
        (evil.to_string(), OpState::Done, Some(evil.to_string()), 1.0)
    );
    assert_eq!(stored[1].0, "' OR 1=1 --");
    assert_eq!(journal.trace(run).expect("trace"), vec![evil]);
}

#[test]
fn an_abandoned_run_fails_with_an_event_naming_the_run_that_began_instead() {
    let (mut journal, old) = journal_with_run();
    journal
        .record(old, 2.5, None, "tick", "{}")
        .expect("record");
    let new = journal
        .begin(&new_run("cell-1", 60_000), &ops(&["a"]))
        .expect("begin");
    journal.abandon(old, new, 70_000).expect("abandon");

    let summary = journal.run(old).expect("summary");
    assert_eq!(summary.status, RunStatus::Failed);
    assert_eq!(summary.ended_unix_ms, Some(70_000));
    assert_eq!(summary.abandoned_by, Some(new));
    assert_eq!(journal.run(new).expect("summary").abandoned_by, None);
    let events = journal.events(old, 0).expect("events");
    let last = events.last().expect("an event");
    assert_eq!((last.kind.as_str(), last.t), ("abandoned", 2.5));
    assert_eq!(
        last.json,
        format!(r#"{{"at_unix_ms":70000,"by_run":{}}}"#, new.0)
    );
    // Only the new run is left to resume, and the abandoned one cannot be continued.
    assert_eq!(
        journal
            .latest_unfinished("cell-1")
            .expect("find")
            .map(|r| r.id),
        Some(new)
    );
    assert!(matches!(
        journal.resumed(old, 71_000),
        Err(JournalError::RunEnded { .. })
    ));
}
