//! Fuzz target: reading and checking arbitrary text never panics, and every diagnostic points inside it.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else { return };
    let registry = flexteam_model::Registry::default();
    let report = flexteam_model::check_source(src, &registry);
    for d in &report.diagnostics {
        assert!(d.span.start <= d.span.end && d.span.end <= src.len(), "span outside the text: {d:?}");
        // A span cutting a character in two crashes every renderer that slices the text.
        assert!(
            src.is_char_boundary(d.span.start) && src.is_char_boundary(d.span.end),
            "span inside a character: {d:?}"
        );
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
