//! The report's input: a plain timeline of who did what when, independent of the simulator.
//!
//! Anything that can say "this agent did this from then to then" can be reported: the
//! simulator, [`crate::timeline_from_trace`] from a trace file, or a real cell's log.

use serde::{Deserialize, Serialize};

/// Everything the Gantt chart shows.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// The chart's rows, top to bottom. Agents named only in activities or markers get
    /// a row after these.
    pub agents: Vec<AgentRow>,
    pub activities: Vec<Activity>,
    pub markers: Vec<Marker>,
}

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct AgentRow {
    pub id: String,
    pub kind: AgentKind,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AgentKind {
    Robot,
    Human,
}

/// One span of an agent's time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Activity {
    pub agent: String,
    /// Simulated seconds.
    pub start: f64,
    pub end: f64,
    pub kind: ActivityKind,
    /// The operation id for task operations; the sensed positions for sensing; free text otherwise.
    pub label: String,
    /// A task operation attempt that did not succeed (a failed dispatch); it does not
    /// count as the agent having done the operation.
    #[serde(default)]
    pub failed: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActivityKind {
    /// A robot executing a task operation (from dispatch to complete or fail).
    Executing,
    /// A human performing a task operation.
    HumanTask,
    /// A robot's sensor operation: camera travel, settling and capture.
    Sensing,
    /// Present, doing nothing.
    Idle,
    /// On a break.
    Break,
    /// Not in the cell (not yet joined, or left).
    Absent,
}

impl ActivityKind {
    pub const ALL: [ActivityKind; 6] = [
        ActivityKind::Executing,
        ActivityKind::HumanTask,
        ActivityKind::Sensing,
        ActivityKind::Idle,
        ActivityKind::Break,
        ActivityKind::Absent,
    ];

    /// Words for a domain expert, used in the legend and hover titles.
    pub fn name(self) -> &'static str {
        match self {
            ActivityKind::Executing => "robot task operation",
            ActivityKind::HumanTask => "human task operation",
            ActivityKind::Sensing => "sensor operation (camera)",
            ActivityKind::Idle => "idle",
            ActivityKind::Break => "break",
            ActivityKind::Absent => "not in the cell",
        }
    }

    /// Task operations: what the "who did which operation" table is made of.
    pub fn is_task(self) -> bool {
        matches!(self, ActivityKind::Executing | ActivityKind::HumanTask)
    }
}

/// An instant worth pointing at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    pub t: f64,
    /// The agent's row; empty for the whole team (a stall).
    pub agent: String,
    pub kind: MarkerKind,
    /// For `observed`, the operation id; otherwise free text.
    pub label: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkerKind {
    /// A dispatch failed (the label says which operation and why).
    Fail,
    /// The run stalled: no operation completed for the configured time.
    Stall,
    /// A robot saw that an operation (the label) was done by someone else.
    Observed,
    /// Anything a checker flags, such as an invalid dispatch.
    Violation,
}

impl MarkerKind {
    pub const ALL: [MarkerKind; 4] = [
        MarkerKind::Fail,
        MarkerKind::Stall,
        MarkerKind::Observed,
        MarkerKind::Violation,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MarkerKind::Fail => "failed dispatch",
            MarkerKind::Stall => "stall",
            MarkerKind::Observed => "seen done by the robot",
            MarkerKind::Violation => "violation",
        }
    }
}
