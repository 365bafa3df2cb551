//! Fuzz target: any scenario text is refused with a message, or runs the palletizing example to its end, never panicking or wrapping the clock.
#![no_main]

use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn cell() -> &'static Cell {
    static CELL: OnceLock<Cell> = OnceLock::new();
    CELL.get_or_init(|| {
        let registry = flexteam_model::Registry::default();
        let xml = include_str!("../../examples/palletizing.xml");
        let model = flexteam_model::load(xml, &registry).expect("the example is valid");
        Cell::new(&model, &registry).expect("the example makes a cell")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut scenario) = Scenario::from_toml(src) else {
        return;
    };
    // How long a run may be is the scenario's to say; the fuzzer's budget per input is 10 s
    // of simulated time, which still reaches every duration's arithmetic (a camera of
    // 1 ms takes 10,000 pictures in it).
    scenario.max_time_s = scenario.max_time_s.min(10.0);
    scenario.stall_after_s = scenario.stall_after_s.min(10.0);
    // A scenario can still be wrong for this task (a person preferring a type it lacks):
    // that is an error with a message, not a run.
    let Ok(run) = simulate(
        cell(),
        &scenario,
        Strategy::Memory,
        1,
        &RunOptions::default(),
    ) else {
        return;
    };
    assert!(
        run.report.makespan_s <= 10.0 + 1e-9,
        "ran past its limit: {:?}",
        run.report
    );
});
