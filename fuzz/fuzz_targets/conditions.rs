//! Fuzz target: supplementing conditions never panics, its output is valid, and a second run changes nothing.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else { return };
    let registry = flexteam_model::Registry::default();
    if let Ok(once) = flexteam_model::conditions::supplement(src, &registry) {
        let report = flexteam_model::check_source(&once, &registry);
        assert!(report.is_valid(), "supplemented model is invalid: {:?}\n{once}", report.diagnostics);
        let twice = flexteam_model::conditions::supplement(&once, &registry).expect("still valid");
        assert_eq!(once, twice, "not idempotent");
    }
});
