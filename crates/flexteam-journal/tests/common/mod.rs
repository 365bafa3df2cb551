//! Shared fixtures: a small palletizing task, a run of it, and operation ids.

#![allow(dead_code)]

use flexteam_journal::{Journal, NewRun, RunId};

pub const TASK_XML: &str = r#"<task name="palletizing" format="1"><operations/></task>"#;

/// Operation ids from names.
pub fn ops(names: &[&str]) -> Vec<String> {
    names.iter().map(|n| n.to_string()).collect()
}

pub fn new_run(cell: &str, started_unix_ms: i64) -> NewRun {
    NewRun {
        task_name: "palletizing".to_string(),
        task_xml: TASK_XML.to_string(),
        cell: cell.to_string(),
        robots: vec!["robot-1".to_string(), "robot-2".to_string()],
        strategy: "paper".to_string(),
        started_unix_ms,
    }
}

/// A fresh in-memory journal with one run of three operations `a`, `b`, `c` in `cell-1`.
pub fn journal_with_run() -> (Journal, RunId) {
    let mut journal = Journal::open_in_memory().expect("in-memory journal");
    let run = journal
        .begin(&new_run("cell-1", 1_000), &ops(&["a", "b", "c"]))
        .expect("begin");
    (journal, run)
}
