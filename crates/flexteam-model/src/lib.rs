//! flexteam's task model: types, XML reading and writing with spans, validation and conditions.
//!
//! This crate does no IO: it takes and returns strings. The binary reads the files.

pub mod carry_over;
pub mod conditions;
pub mod derive;
pub mod diag;
pub mod edit;
pub mod error;
pub mod generate;
pub mod graph;
pub mod model;
pub mod read;
pub mod span;
pub mod template;
pub mod validate;
pub mod world;
pub mod write;

pub use diag::{Code, Diagnostic, Severity};
pub use error::Error;
pub use model::{Condition, Task};
pub use template::{Conditions, Registry};

/// Everything `check` learns from one source text.
#[derive(Debug)]
pub struct SourceReport {
    /// The model as far as it could be read.
    pub task: Option<Task>,
    /// Read and validation diagnostics, located and in reading order.
    pub diagnostics: Vec<Diagnostic>,
    /// Generated conditions per operation, when the model allows generating them.
    pub generated: Option<Vec<Conditions>>,
    /// A topological order of the operations, when acyclic.
    pub order: Option<Vec<usize>>,
}

impl SourceReport {
    pub fn is_valid(&self) -> bool {
        self.task.is_some() && !diag::has_errors(&self.diagnostics)
    }
}

/// Reads and checks a model in one go.
pub fn check_source(src: &str, registry: &Registry) -> SourceReport {
    let read = read::read(src, registry);
    let mut diagnostics = read.diagnostics;
    let (generated, order) = match &read.task {
        Some(task) => {
            let checked = validate::check(task, registry);
            diagnostics.extend(checked.diagnostics);
            (checked.generated, checked.order)
        }
        None => (None, None),
    };
    diag::locate(&mut diagnostics, src);
    SourceReport {
        task: read.task,
        diagnostics,
        generated,
        order,
    }
}

/// A valid model, ready to run: the task, its effective conditions and an order.
#[derive(Debug, Clone)]
pub struct ValidModel {
    pub task: Task,
    /// Per operation (file order): the file's conditions where overridden, else the generated ones.
    pub conditions: Vec<Conditions>,
    pub order: Vec<usize>,
    /// Warnings that did not stop the model.
    pub warnings: Vec<Diagnostic>,
}

/// Reads, checks and prepares a model for execution; every diagnostic on failure.
pub fn load(src: &str, registry: &Registry) -> Result<ValidModel, Error> {
    let report = check_source(src, registry);
    if !report.is_valid() {
        return Err(Error::Invalid(report.diagnostics));
    }
    match (report.task, report.generated, report.order) {
        (Some(task), Some(generated), Some(order)) => Ok(ValidModel {
            conditions: validate::effective_conditions(&task, &generated),
            task,
            order,
            warnings: report.diagnostics,
        }),
        _ => Err(Error::Invalid(report.diagnostics)),
    }
}
