//! Fuzz target: reading and checking arbitrary text never panics, and every diagnostic points inside it.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else { return };
    let registry = flexteam_model::Registry::default();
    let report = flexteam_model::check_source(src, &registry);
    for d in &report.diagnostics {
        assert!(d.span.end <= src.len(), "span past the end: {d:?}");
        assert!(d.line >= 1 && d.column >= 1, "unlocated diagnostic: {d:?}");
    }
    if report.is_valid() {
        // A valid model written back canonically must read back as the same model.
        if let Some(task) = &report.task {
            let xml = flexteam_model::write::to_xml(task);
            let again = flexteam_model::read::read(&xml, &registry);
            assert_eq!(again.task.as_ref(), Some(task), "round trip changed the model:\n{xml}");
        }
    }
});
