//! `RunOptions::notes`: the coordinators' decisions, collected for a live monitor, placed in the trace and changing nothing about the run.

mod common;

use common::cell;
use flexteam_engine::Note;
use flexteam_sim::{RunOptions, Scenario, Strategy, simulate};

fn options(notes: bool) -> RunOptions {
    RunOptions {
        trace: true,
        notes,
        ..RunOptions::default()
    }
}

#[test]
fn collecting_notes_leaves_the_run_byte_for_byte_the_same() {
    let cell = cell("palletizing.xml");
    for strategy in [Strategy::Paper, Strategy::Memory] {
        for humans in [0, 2] {
            let scenario = Scenario::team(humans, 1);
            let plain = simulate(&cell, &scenario, strategy, 3, &options(false)).expect("run");
            let noted = simulate(&cell, &scenario, strategy, 3, &options(true)).expect("run");
            assert_eq!(plain.trace, noted.trace, "{strategy}, {humans} humans");
            assert_eq!(plain.report, noted.report);
            assert!(plain.notes.is_empty(), "notes are opt-in");
            assert!(!noted.notes.is_empty(), "{strategy}, {humans} humans");
        }
    }
}

#[test]
fn every_complete_event_has_its_note_right_before_the_next_line() {
    let cell = cell("palletizing.xml");
    let run = simulate(
        &cell,
        &Scenario::team(1, 1),
        Strategy::Memory,
        7,
        &options(true),
    )
    .expect("run");
    let mut last = 0;
    for n in &run.notes {
        assert!(n.trace_lines >= last, "notes come in trace order");
        assert!(n.trace_lines <= run.trace.len());
        last = n.trace_lines;
        assert_eq!(n.agent, "robot-1");
        if let Note::Completed { op, .. } = n.note {
            assert_eq!(cell.plan.ops[op].id, n.op);
            // The simulator writes the `complete` line for the note just before recording it.
            let line = &run.trace[n.trace_lines - 1];
            assert!(
                line.contains("\"kind\":\"complete\"")
                    && line.contains(&format!("\"op\":\"{}\"", n.op)),
                "{line}"
            );
        }
    }
    // Humans' `complete` lines have no note: only robots have coordination agents.
    let completes = run
        .trace
        .iter()
        .filter(|l| l.contains("\"kind\":\"complete\"") && l.contains("\"agent\":\"robot-1\""))
        .count();
    let completed = run
        .notes
        .iter()
        .filter(|n| matches!(n.note, Note::Completed { .. }))
        .count();
    assert_eq!(completes, completed);
}

#[test]
fn with_a_human_the_robot_defers_operations_it_sees_someone_else_doing() {
    // The paper's strategy moves an operation to I2 when its preconditions are seen false
    // while a human works: at least one seed of a one-human run shows a deferral.
    let cell = cell("palletizing.xml");
    let deferred = (1..=10).any(|seed| {
        simulate(
            &cell,
            &Scenario::team(1, 1),
            Strategy::Paper,
            seed,
            &options(true),
        )
        .expect("run")
        .notes
        .iter()
        .any(|n| matches!(n.note, Note::Deferred { .. }))
    });
    assert!(deferred);
}
