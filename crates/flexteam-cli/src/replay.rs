//! `flexteam replay`: check a recorded run independently, by replaying its trace from the task's initial state.
//!
//! The trace says what every agent physically did; the replay (flexteam-trace's own world,
//! not the simulator's) confirms that it was possible, that every robot dispatch happened
//! while its preconditions held, and that a run reported complete reached the goal.

use crate::{INVALID, files, load_model, stdout};
use anyhow::Result;
use flexteam_model::Registry;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct ReplayArgs {
    /// The task model the run executed (XML).
    task: PathBuf,
    /// The run's trace (JSON Lines, from `flexteam simulate --trace`).
    trace: PathBuf,
    /// Also write the run's HTML report (Gantt chart, with every problem marked).
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
    /// Replace an existing report file.
    #[arg(long, requires = "report")]
    force: bool,
}

pub fn run(args: ReplayArgs, registry: &Registry) -> Result<u8> {
    let Some((_, _, model)) = load_model(&args.task, registry)? else {
        return Ok(INVALID);
    };
    if let Some(report) = &args.report {
        files::distinct_outputs(&[&args.task, &args.trace], &[("--report", report)])?;
        files::check_new(report, args.force)?;
    }
    let trace = files::read_trace(&args.trace)?;
    // An empty file is a run that wrote nothing (or the wrong file), not a run that broke
    // off: "the trace has no end" said the latter.
    if trace.trim().is_empty() {
        anyhow::bail!(
            "{}: the trace is empty; give the trace of a run (JSON Lines, from `flexteam simulate --trace` or `flexteam run --trace`)",
            args.trace.display()
        );
    }
    let options = flexteam_trace::Options {
        registry: Some(registry),
        reported: flexteam_trace::Reported::default(),
    };
    let report = flexteam_trace::check_with(&model.task, &model.conditions, &trace, &options);
    let s = &report.stats;
    // Two mix-ups give a flood of findings that all say the same: one line says it instead.
    // (No event read also means no `end`: that finding follows from the rest.)
    if s.events == 0
        && report
            .violations
            .iter()
            .any(|v| v.kind == flexteam_trace::Kind::Parse)
        && report.violations.iter().all(|v| {
            matches!(
                v.kind,
                flexteam_trace::Kind::Parse | flexteam_trace::Kind::End
            )
        })
    {
        anyhow::bail!(
            "{}: not a trace: no line of it is a JSON event; give the task model first and the trace (JSON Lines, from `flexteam simulate --trace` or `flexteam run --trace`) second",
            args.trace.display()
        );
    }
    if let Some(task) = s.task.as_ref().filter(|t| **t != model.task.name) {
        anyhow::bail!(
            "{}: the trace is of task `{task}`, the model is `{}`: give the model the trace was recorded with",
            args.trace.display(),
            model.task.name
        );
    }
    let mut text = format!(
        "{}: {} events, {} dispatches ({} invalid), {} failed, {} images\n",
        args.trace.display(),
        s.events,
        s.dispatches,
        s.invalid_dispatches,
        s.failed_dispatches,
        s.images
    );
    text.push_str(&report.to_string());
    stdout(&text)?;
    if let Some(path) = &args.report {
        let html = flexteam_report::render_checked_trace(&model.task, &model.conditions, &trace)
            .map_err(|e| anyhow::anyhow!("cannot draw the report: {e}"))?;
        files::write_new(path, html.as_bytes(), args.force)?;
    }
    Ok(if report.is_ok() { 0 } else { INVALID })
}
