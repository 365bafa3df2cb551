//! The whole model imported from MERTENS.IN2 (7 tasks), as `flexteam import` writes it:
//! review a change of this snapshot as a user would read the file.

// A skipped check must be loud.
#![allow(clippy::print_stderr)]

use flexteam_import::{Format, ImportOptions, hints, import};
use std::path::Path;

#[test]
fn mertens_import() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/benchmarks/salbp-scholl1993/MERTENS.IN2");
    let Ok(data) = std::fs::read(&path) else {
        eprintln!(
            "\n\n!!!!!! SKIPPED: {} is missing: the snapshot was not checked !!!!!!\n",
            path.display()
        );
        return;
    };
    let options = ImportOptions {
        name: "MERTENS".into(),
        source: "MERTENS.IN2".into(),
        ..ImportOptions::default()
    };
    let (task, durations) = import(Format::Salbp, &data, &options).expect("import");
    let xml = flexteam_model::write::to_xml(&hints::with_durations(task, &durations));
    insta::assert_snapshot!(xml);
}
