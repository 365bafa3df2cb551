//! Shared by the simulator's integration tests: an example model prepared as a cell.

use flexteam_model::Registry;
use flexteam_sim::Cell;

/// `examples/<name>`, loaded (it must be valid) and prepared.
pub fn cell(name: &str) -> Cell {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    let xml = std::fs::read_to_string(path).expect("example");
    let registry = Registry::default();
    let model = flexteam_model::load(&xml, &registry).expect("valid");
    Cell::new(&model, &registry).expect("cell")
}
