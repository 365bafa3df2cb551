//! The shipped examples: each is clean, and its committed `<name>.conditions.xml` twin is exactly what `supplement` writes.
//!
//! The twins are generated with `flexteam conditions examples/NAME.xml -o
//! examples/NAME.conditions.xml --force`; after changing an example or the generator,
//! regenerate them and review the diff.

use flexteam_model::{Registry, check_source, conditions::supplement};
use std::path::{Path, PathBuf};

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// The hand-written examples (not the generated twins), by name, sorted.
fn sources() -> Vec<(String, PathBuf)> {
    let mut v: Vec<(String, PathBuf)> = std::fs::read_dir(examples_dir())
        .expect("examples/")
        .map(|e| e.expect("entry").path())
        .filter_map(|p| {
            let name = p.file_name()?.to_str()?.to_string();
            let stem = name.strip_suffix(".xml")?;
            (!stem.ends_with(".conditions")).then(|| (stem.to_string(), p.clone()))
        })
        .collect();
    v.sort();
    v
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn diagnostics(src: &str) -> Vec<String> {
    check_source(src, &Registry::default())
        .diagnostics
        .iter()
        .map(|d| format!("{} {}:{} {}", d.code, d.line, d.column, d.message))
        .collect()
}

#[test]
fn the_three_examples_are_there() {
    let names: Vec<String> = sources().into_iter().map(|(n, _)| n).collect();
    for want in ["assembly", "palletizing", "stamping"] {
        assert!(names.iter().any(|n| n == want), "{want} missing: {names:?}");
    }
}

#[test]
fn every_example_checks_without_errors_or_warnings() {
    for (name, path) in sources() {
        let d = diagnostics(&read(&path));
        assert!(d.is_empty(), "{name}: {d:#?}");
    }
}

#[test]
fn every_example_has_its_generated_twin_byte_for_byte() {
    for (name, path) in sources() {
        let src = read(&path);
        let twin_path = examples_dir().join(format!("{name}.conditions.xml"));
        let twin = read(&twin_path);
        let generated =
            supplement(&src, &Registry::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            generated == twin,
            "{name}: examples/{name}.conditions.xml is out of date; regenerate it with \
             `flexteam conditions examples/{name}.xml -o examples/{name}.conditions.xml --force`"
        );
        insta::with_settings!({
            snapshot_path => "snapshots/examples",
            prepend_module_to_snapshot => false,
        }, {
            insta::assert_snapshot!(format!("{name}.conditions"), generated);
        });
    }
}

#[test]
fn every_twin_is_clean_and_a_fixed_point() {
    for (name, _) in sources() {
        let twin = read(&examples_dir().join(format!("{name}.conditions.xml")));
        let d = diagnostics(&twin);
        assert!(d.is_empty(), "{name}.conditions.xml: {d:#?}");
        let again = supplement(&twin, &Registry::default()).expect("supplement");
        assert!(again == twin, "{name}: supplementing the twin changed it");
        // Every operation of the twin has both blocks (on their own lines: the examples'
        // comments mention <pre> too).
        let ops = twin.matches("\n    <operation ").count();
        assert!(ops > 0);
        assert_eq!(twin.matches("\n      <pre>\n").count(), ops, "{name}");
        assert_eq!(twin.matches("\n      <post>\n").count(), ops, "{name}");
    }
}

#[test]
fn no_twin_without_its_example() {
    let names: Vec<String> = sources().into_iter().map(|(n, _)| n).collect();
    for e in std::fs::read_dir(examples_dir()).expect("examples/") {
        let file = e.expect("entry").file_name().to_string_lossy().into_owned();
        if let Some(stem) = file.strip_suffix(".conditions.xml") {
            assert!(names.iter().any(|n| n == stem), "{file} has no example");
        }
    }
}

/// Supplementing changes only the operations: everything before `<operations>` and after
/// `</operations>` is the example's own text.
#[test]
fn twins_differ_from_their_examples_only_inside_operations() {
    for (name, path) in sources() {
        let src = read(&path);
        let twin = read(&examples_dir().join(format!("{name}.conditions.xml")));
        let (a, b) = (
            src.find("<operations>").expect("operations"),
            twin.find("<operations>").expect("operations"),
        );
        assert_eq!(src[..a], twin[..b], "{name}");
        let (a, b) = (
            src.rfind("</operations>").expect("end"),
            twin.rfind("</operations>").expect("end"),
        );
        assert_eq!(src[a..], twin[b..], "{name}");
    }
}
