//! flexteam-report: the self-contained HTML report of a simulation run.
//!
//! [`render`] turns a plain [`Timeline`] (who did what when) and the run's [`RunMetrics`]
//! into one HTML page with inline CSS and SVG: the metrics, a Gantt chart with one row per
//! agent (task operations, sensor operations, idle time, breaks, failures, stalls) and a
//! table of who did which operation. The input types know nothing of the simulator, and
//! [`timeline_from_trace`] derives a timeline from a trace alone, so a report can be made
//! from any run that left a trace.
//!
//! No IO: values in, a string out.

mod error;
mod from_trace;
mod gantt;
mod html;
mod metrics;
mod timeline;

pub use error::Error;
pub use from_trace::{metrics_from_trace, timeline_from_trace, violation_markers};
pub use gantt::{MARKER_PX, MIN_PX};
pub use html::{escape, render};
pub use metrics::{GaveUp, RobotTime, RunMetrics};
pub use timeline::{Activity, ActivityKind, AgentKind, AgentRow, Marker, MarkerKind, Timeline};

/// The report of a run from its trace text alone (`flexteam simulate --report` on a trace
/// file); figures the trace cannot give are shown as a dash.
pub fn render_trace(trace: &str) -> Result<String, Error> {
    let events: Vec<flexteam_trace::Event> = flexteam_trace::parse(trace)?
        .into_iter()
        .map(|l| l.event)
        .collect();
    let timeline = timeline_from_trace(&events);
    let metrics = metrics_from_trace(&events, &timeline);
    Ok(render(&timeline, &metrics))
}

/// The report of a run from its trace, checked against its task model (per-operation
/// effective conditions, as `flexteam_model::load` gives them) by `flexteam_trace::check`:
/// the figures the model adds (`operations`, `invalid_dispatches`) are filled in, and every
/// violation is marked on the chart and listed under "Problems found".
pub fn render_checked_trace(
    task: &flexteam_model::Task,
    conditions: &[flexteam_model::Conditions],
    trace: &str,
) -> Result<String, Error> {
    let lines = flexteam_trace::parse(trace)?;
    let events: Vec<flexteam_trace::Event> = lines.iter().map(|l| l.event.clone()).collect();
    let report = flexteam_trace::check(task, conditions, trace);
    let mut timeline = timeline_from_trace(&events);
    timeline.markers.extend(violation_markers(&lines, &report));
    let mut metrics = metrics_from_trace(&events, &timeline);
    metrics.operations = Some(task.operations.len() as u64);
    metrics.invalid_dispatches = Some(report.stats.invalid_dispatches);
    Ok(render(&timeline, &metrics))
}

/// The report of a simulated run: its trace, checked against the task model, drawn as the
/// timeline, and the run's own figures (one RUN object of `flexteam simulate --json`),
/// compared by the checker with what the trace shows.
pub fn render_run(
    task: &flexteam_model::Task,
    conditions: &[flexteam_model::Conditions],
    trace: &str,
    run: &serde_json::Value,
) -> Result<String, Error> {
    let lines = flexteam_trace::parse(trace)?;
    let events: Vec<flexteam_trace::Event> = lines.iter().map(|l| l.event.clone()).collect();
    let options = flexteam_trace::Options {
        registry: None,
        reported: flexteam_trace::Reported::from_run(run),
    };
    let report = flexteam_trace::check_with(task, conditions, trace, &options);
    let mut timeline = timeline_from_trace(&events);
    timeline.markers.extend(violation_markers(&lines, &report));
    let metrics = RunMetrics::from_json(run)?;
    Ok(render(&timeline, &metrics))
}
