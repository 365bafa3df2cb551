//! Regression tests of whole runs, each named after what broke, checked by the independent trace checker.

mod common;

use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};

/// Runs an example and returns the trace checker's findings, one line each.
fn violations(example: &str, humans: usize, strategy: Strategy, seed: u64) -> Vec<String> {
    let model = common::model(example);
    let cell = Cell::new(&model, &Registry::default()).expect("cell");
    let run = simulate(
        &cell,
        &Scenario::team(humans, 1),
        strategy,
        seed,
        &RunOptions::default(),
    )
    .expect("run");
    assert!(
        run.report.completed,
        "{example} seed {seed} did not complete"
    );
    let trace = run.trace.join("\n");
    let report = flexteam_trace::check(&model.task, &model.conditions, &trace);
    report
        .violations
        .iter()
        .map(|v| format!("line {}: {:?} {}", v.line, v.kind, v.message))
        .collect()
}

/// Stamping, seed 70, one human: station-1 shows "a part, not stamped" twice in a correct
/// run (part-1, then part-3). The robot, not knowing part-1 was stamped and taken away,
/// took part-3 for part-1 and stamped it as `stamp-1`, done by the human long before; and
/// `stamp-3` was then never done under its name.
#[test]
fn a_repeated_state_is_not_taken_for_an_earlier_one() {
    assert_eq!(
        violations("stamping.xml", 1, Strategy::Memory, 70),
        Vec::<String>::new()
    );
}

/// Every seed of the bench's stamping runs with people: the repeated station states are
/// where an operation could be done twice.
#[test]
fn stamping_with_people_never_does_an_operation_twice() {
    for humans in [1, 2] {
        for seed in 1..=100 {
            let found = violations("stamping.xml", humans, Strategy::Memory, seed);
            assert!(found.is_empty(), "{humans} humans, seed {seed}: {found:#?}");
        }
    }
}
