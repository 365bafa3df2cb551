//! flexteam-bench: the aggregation and rendering behind `flexteam bench`: strategies compared on the same seeds, per task and team size, and imported graphs against scheduling bounds.
//!
//! Pure: run reports in, tables and text out. The CLI runs the simulations (in parallel)
//! and writes the files; this crate never does IO, reads no clock and draws no random
//! number, so the same runs always give the same bytes.
//!
//! ```text
//! let tables = table::tables(&reports, &strategies);          // per task and team size
//! let bench = Bench { settings, tables, imported: None };
//! let text = render::text(&bench);                            // or markdown, json, html
//! ```
//!
//! - [`stats`]: median, quartiles, extremes, and ratios paired by seed;
//! - [`table`]: one table per task and team size, a row per strategy;
//! - [`imported`]: durations, lower bound and list schedule of an imported graph;
//! - [`render`] (text, Markdown), [`json`], [`html`]: the outputs.

pub mod html;
pub mod imported;
pub mod json;
pub mod render;
pub mod stats;
pub mod table;

pub use imported::{GraphRow, Imported, Measured, Timing, Yardsticks};
pub use stats::Stats;
pub use table::{Figure, Metric, ORACLE, PAPER, Row, Table, tables};

/// A task model the tables are about.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSource {
    /// The file, as the output names it (relative, so the text does not depend on the machine).
    pub file: String,
    /// The task's name (the tables' title).
    pub task: String,
}

/// What was run: everything the figures depend on, nothing that depends on the machine.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The command that produced the output, every list spelled out.
    pub command: String,
    /// The command that writes the same file again (the Markdown header's "regenerate with").
    pub regenerate: String,
    pub tasks: Vec<TaskSource>,
    pub strategies: Vec<String>,
    pub humans: Vec<usize>,
    pub robots: usize,
    /// Seeds 1..=seeds.
    pub seeds: u64,
    pub stall_after_s: f64,
    pub max_time_s: f64,
}

/// Everything a bench prints.
#[derive(Debug, Clone, PartialEq)]
pub struct Bench {
    pub settings: Settings,
    pub tables: Vec<Table>,
    pub imported: Option<Imported>,
}

/// How to read the cells and ratios: the same words in every output.
pub const HOW_TO_READ: &[&str] = &[
    "Each cell is the median (min–max) over the seeds; a single number when every seed gave the same.",
    "×paper is the median over the seeds of the ratio to `paper` on the same seed (not the ratio of the medians: each pair shares the humans' random durations); a seed where both are 0 counts as 1, one where only `paper` is 0 as ∞. ×oracle is the same against `oracle`, for the makespan.",
    "For stalls, ×paper is the ratio of the counts of stalled runs.",
    "`verified-oracle` is `oracle` made to take, before each dispatch, the images that show the operation's positions (the grasp last): its ×oracle is what verifying alone costs a robot that otherwise knows everything.",
    "ended early counts the completed runs in which fewer operations were physically done than the task has: a robot took an operation for done that was not (yet), and the makespan of such a run is too short. It must be 0.",
    "A run that did not complete (stalled, or stopped at the time limit) counts with the time it stopped: a lower bound of its makespan.",
    "Simulated time only: no figure depends on the machine, and the same command gives the same tables.",
];
