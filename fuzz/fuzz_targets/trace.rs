//! Fuzz target: any text given to `flexteam replay` as the trace of a palletizing run is checked and drawn without panicking, every violation at a line of the text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn model() -> &'static flexteam_model::ValidModel {
    static MODEL: OnceLock<flexteam_model::ValidModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let registry = flexteam_model::Registry::default();
        let xml = include_str!("../../examples/palletizing.xml");
        flexteam_model::load(xml, &registry).expect("the example is valid")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(trace) = std::str::from_utf8(data) else {
        return;
    };
    let model = model();
    let report = flexteam_trace::check(&model.task, &model.conditions, trace);
    // Line 0 is the run as a whole; any other must be one the user can open.
    let lines = trace.lines().count().max(1);
    for v in &report.violations {
        assert!(v.line <= lines, "line {} of {lines}: {v}", v.line);
    }
    // The report draws the same text: a trace it cannot draw is an error, never a panic.
    let _ = flexteam_report::render_checked_trace(&model.task, &model.conditions, trace);
});
