//! The run's figures, mirroring one RUN object of `flexteam simulate --json` (simulation.md).
//!
//! Figures a source cannot know (a report made from a trace alone has no camera travel)
//! are `None` and shown as a dash, rather than as a made-up zero.

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    pub task: String,
    pub strategy: String,
    pub seed: u64,
    pub robots: Option<u64>,
    pub humans: Option<u64>,
    pub completed: bool,
    pub stalled: bool,
    pub makespan_s: f64,
    pub operations: Option<u64>,
    /// Operations done per agent.
    #[serde(default)]
    pub done_by: BTreeMap<String, u64>,
    pub sensor_ops: Option<u64>,
    pub images: Option<u64>,
    pub robot_time_s: Option<RobotTime>,
    pub camera_travel_m: Option<f64>,
    pub failed_dispatches: Option<u64>,
    pub invalid_dispatches: Option<u64>,
    /// Robot time near where a person's hand was working, seconds.
    #[serde(default)]
    pub near_human_s: Option<f64>,
    /// The operations a robot gave up on after repeated failures, in order.
    #[serde(default)]
    pub gave_up: Vec<GaveUp>,
}

/// An operation a robot stopped trying (`gave_up` of a RUN).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GaveUp {
    pub t: f64,
    pub agent: String,
    pub op: String,
    pub failures: u32,
    pub reason: String,
}

/// Robot time split, seconds, summed over the robots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotTime {
    pub executing: f64,
    pub sensing: f64,
    pub idle: f64,
}

impl RunMetrics {
    /// Reads one RUN object; unknown fields are ignored so the simulator may add figures.
    pub fn from_json(run: &serde_json::Value) -> Result<Self, Error> {
        RunMetrics::deserialize(run).map_err(|e| Error::Metrics(e.to_string()))
    }
}
