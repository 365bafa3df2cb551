//! Importers for published precedence graphs: Scholl's SALBP `.IN2`, Otto et al.'s `.alb`
//! and PSPLIB's `.sm`, each turned into a flexteam task model with task times as durations.
//!
//! The parsers take bytes (the files are not always UTF-8 after their end marks) and never
//! panic: a malformed file is an [`ImportError`] with its line. [`fuzz_all`] is the
//! fuzz-target body that checks this, and that every accepted file becomes a valid model.
//!
//! ```
//! use flexteam_import::{Format, ImportOptions, import};
//! let src = b"3\r\n4\r\n5\r\n6\r\n1,2\r\n1,3\r\n-1,-1\r\n\r\nfree text";
//! let (task, durations) = import(Format::Salbp, src, &ImportOptions::default())?;
//! assert_eq!(task.operations.len(), 3);
//! assert_eq!(task.edges.len(), 2);
//! assert_eq!(durations, vec![Some(4.0), Some(5.0), Some(6.0)]);
//! # Ok::<(), flexteam_import::ImportError>(())
//! ```

mod alb;
mod build;
pub mod error;
pub mod graph;
pub mod hints;
mod lines;
mod psplib;
mod salbp;

pub use build::{ImportOptions, to_task};
pub use error::{ErrorKind, Format, ImportError};
pub use graph::{Graph, MAX_TASKS};

use flexteam_model::Task;

/// Reads a Scholl SALBP `.IN2` file.
pub fn parse_salbp(data: &[u8]) -> Result<Graph, ImportError> {
    salbp::parse(data)
}

/// Reads an Otto et al. SALBP `.alb` file.
pub fn parse_alb(data: &[u8]) -> Result<Graph, ImportError> {
    alb::parse(data)
}

/// Reads a PSPLIB single-mode `.sm` file; the dummy source and sink are not tasks.
pub fn parse_psplib(data: &[u8]) -> Result<Graph, ImportError> {
    psplib::parse(data)
}

/// Reads a file of the given format.
pub fn parse(format: Format, data: &[u8]) -> Result<Graph, ImportError> {
    match format {
        Format::Salbp => parse_salbp(data),
        Format::Alb => parse_alb(data),
        Format::Psplib => parse_psplib(data),
    }
}

/// Reads a file and builds its task model; the durations are seconds per operation, in order.
pub fn import(
    format: Format,
    data: &[u8],
    options: &ImportOptions,
) -> Result<(Task, Vec<Option<f64>>), ImportError> {
    let graph = parse(format, data)?;
    Ok(to_task(&graph, options))
}

/// The body of a cargo-fuzz target (`fuzz_target!(|data: &[u8]| flexteam_import::fuzz_all(data))`):
/// feeds the input to every parser, and panics only when an invariant breaks:
///
/// - an error's line lies inside the input (or is its last line);
/// - an accepted graph is well-formed (times per task, edges in range, no loops, no repeats);
/// - its model passes `check` with no diagnostic at all, and with the duration hints set
///   it loads, without warnings, with each operation's durations.
pub fn fuzz_all(data: &[u8]) {
    let registry = flexteam_model::Registry::default();
    // An upper bound on the line numbers an error may carry.
    let max_line = data.iter().filter(|&&b| b == b'\n' || b == b'\r').count() + 1;
    for format in Format::ALL {
        match parse(format, data) {
            Err(e) => {
                assert!(e.line >= 1 && e.line <= max_line, "line out of range: {e}");
                assert!(!e.to_string().is_empty());
            }
            Ok(graph) => check_graph(&graph, &registry),
        }
    }
}

fn check_graph(graph: &Graph, registry: &flexteam_model::Registry) {
    let n = graph.len();
    assert!(n >= 1, "accepted a graph without tasks");
    assert_eq!(graph.times.len(), n);
    let mut seen = std::collections::HashSet::new();
    for &(a, b) in &graph.edges {
        assert!(a < n && b < n && a != b, "bad edge {a} -> {b}");
        assert!(seen.insert((a, b)), "repeated edge {a} -> {b}");
    }
    let options = ImportOptions::default();
    let (task, durations) = to_task(graph, &options);
    assert_eq!(task.operations.len(), n);
    assert_eq!(task.edges.len(), graph.edges.len());
    let plain = flexteam_model::write::to_xml(&task);
    let report = flexteam_model::check_source(&plain, registry);
    assert!(
        report.diagnostics.is_empty() && report.is_valid(),
        "imported model does not pass check: {:?}",
        report.diagnostics
    );
    let hinted = flexteam_model::write::to_xml(&hints::with_durations(task, &durations));
    let model = flexteam_model::load(&hinted, registry);
    assert!(
        model.is_ok(),
        "the model with hints does not load: {model:?}"
    );
    if let Ok(model) = model {
        assert!(model.warnings.is_empty(), "{:?}", model.warnings);
        for (op, d) in model.task.operations.iter().zip(&durations) {
            assert_eq!(op.robot_duration_s, *d);
            assert_eq!(op.human_duration_s, *d);
        }
    }
}
