//! Shared by the simulator's integration tests: an example model, loaded and prepared as a cell.

use flexteam_model::{Registry, ValidModel};
use flexteam_sim::Cell;

/// The text of `examples/<name>`.
#[allow(dead_code)] // not every test binary that includes this module uses all of them
pub fn example(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    std::fs::read_to_string(path).expect("example")
}

/// A model's text, loaded (it must be valid).
#[allow(dead_code)]
pub fn model_of(xml: &str) -> ValidModel {
    flexteam_model::load(xml, &Registry::default()).expect("valid")
}

/// `examples/<name>`, loaded (it must be valid).
#[allow(dead_code)]
pub fn model(name: &str) -> ValidModel {
    model_of(&example(name))
}

/// `examples/<name>`, loaded and prepared.
#[allow(dead_code)]
pub fn cell(name: &str) -> Cell {
    Cell::new(&model(name), &Registry::default()).expect("cell")
}
