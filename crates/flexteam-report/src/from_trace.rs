//! Deriving the timeline and the figures from a trace alone, so a report can be made from
//! a trace file without the simulator.
//!
//! The trace records instants, not spans, so spans are reconstructed:
//! - a robot's sensing span ends at its `sense` event and starts where its previous
//!   activity ended (camera travel and settling happen in between);
//! - a robot executes from `dispatch` to `complete` (executed) or `fail`;
//! - a human's task operation runs from `pick` to `place`; a `stamp` has a single event, so
//!   its span is an estimate: as long as the human's last pick-to-place (the spec gives both
//!   the same base duration and pace), else at most 2 s, never before its previous activity;
//! - `join`/`leave` and `break_start`/`break_end` bound absence and breaks;
//! - every other gap while present is idle.

use crate::metrics::{RobotTime, RunMetrics};
use crate::timeline::{Activity, ActivityKind, AgentKind, AgentRow, Marker, MarkerKind, Timeline};
use flexteam_trace::{Body, Event, How, Line};
use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};

/// The fallback length of a human's stamp span when it has not placed anything yet.
const STAMP_ESTIMATE_S: f64 = 2.0;

#[derive(Default)]
struct AgentState {
    /// Where the agent's previous activity ended.
    cursor: f64,
    /// Since when, and why, the agent is away.
    away: Option<(f64, ActivityKind)>,
    /// A robot's open dispatch.
    dispatched: Option<(f64, String)>,
    /// A human's pick: when, for which operation.
    holding: Option<(f64, String)>,
    last_task_s: Option<f64>,
}

struct Builder {
    activities: Vec<Activity>,
    markers: Vec<Marker>,
}

impl Builder {
    fn span(
        &mut self,
        agent: &str,
        start: f64,
        end: f64,
        kind: ActivityKind,
        label: &str,
        failed: bool,
    ) {
        if end > start {
            self.activities.push(Activity {
                agent: agent.to_string(),
                start,
                end,
                kind,
                label: label.to_string(),
                failed,
            });
        }
    }

    /// Idle from the agent's cursor up to `t`, unless it is away.
    fn idle_until(&mut self, agent: &str, s: &mut AgentState, t: f64) {
        if s.away.is_none() {
            self.span(agent, s.cursor, t, ActivityKind::Idle, "", false);
        }
        s.cursor = s.cursor.max(t);
    }

    fn marker(&mut self, t: f64, agent: &str, kind: MarkerKind, label: String) {
        self.markers.push(Marker {
            t,
            agent: agent.to_string(),
            kind,
            label,
        });
    }
}

/// The agents of a trace: robots (as the checker tells them, [`flexteam_trace::robots`])
/// first, then humans, each group in order of first appearance.
fn agents(events: &[Event]) -> Vec<AgentRow> {
    let robots = flexteam_trace::robots(events.iter().map(|e| &e.body));
    let mut seen = HashSet::new();
    let mut order: Vec<&str> = Vec::new();
    for a in events.iter().filter_map(|e| e.body.agent()) {
        if seen.insert(a) {
            order.push(a);
        }
    }
    let row = |id: &str, kind| AgentRow {
        id: id.to_string(),
        kind,
    };
    let mut rows: Vec<AgentRow> = order
        .iter()
        .filter(|a| robots.contains(*a))
        .map(|a| row(a, AgentKind::Robot))
        .collect();
    rows.extend(
        order
            .iter()
            .filter(|a| !robots.contains(*a))
            .map(|a| row(a, AgentKind::Human)),
    );
    rows
}

/// The timeline a trace describes; see the module documentation for how spans are made.
pub fn timeline_from_trace(events: &[Event]) -> Timeline {
    let rows = agents(events);
    let kind_of: HashMap<&str, AgentKind> = rows.iter().map(|r| (r.id.as_str(), r.kind)).collect();
    let t0 = events.first().map_or(0.0, |e| e.t);
    let t_end = events.iter().map(|e| e.t).fold(t0, f64::max);
    let mut state: HashMap<String, AgentState> = HashMap::new();
    // An agent whose first own event is `join` was not in the cell before it.
    for e in events {
        if let Some(a) = e.body.agent()
            && !state.contains_key(a)
        {
            let away = matches!(e.body, Body::Join { .. }).then_some((t0, ActivityKind::Absent));
            state.insert(
                a.to_string(),
                AgentState {
                    cursor: t0,
                    away,
                    ..AgentState::default()
                },
            );
        }
    }
    let mut b = Builder {
        activities: Vec::new(),
        markers: Vec::new(),
    };
    let mut stalled_at = None;
    for e in events {
        let t = e.t;
        if let Body::End { stalled, .. } = e.body {
            if stalled {
                stalled_at = Some(t);
            }
            continue;
        }
        let Some(agent) = e.body.agent() else {
            continue;
        };
        let Some(s) = state.get_mut(agent) else {
            continue;
        };
        let robot = kind_of.get(agent) == Some(&AgentKind::Robot);
        match &e.body {
            Body::Join { .. } | Body::BreakEnd { .. } => {
                if let Some((since, kind)) = s.away.take() {
                    b.span(agent, since, t, kind, "", false);
                }
                s.cursor = s.cursor.max(t);
            }
            Body::Leave { .. } | Body::BreakStart { .. } => {
                b.idle_until(agent, s, t);
                let kind = if matches!(e.body, Body::Leave { .. }) {
                    ActivityKind::Absent
                } else {
                    ActivityKind::Break
                };
                s.away = Some((t, kind));
            }
            Body::Sense { seen, .. } if robot && s.dispatched.is_none() => {
                let label: Vec<&str> = seen.iter().map(|x| x.position.as_str()).collect();
                b.span(
                    agent,
                    s.cursor,
                    t,
                    ActivityKind::Sensing,
                    &label.join(", "),
                    false,
                );
                s.cursor = s.cursor.max(t);
            }
            Body::Dispatch { op, .. } => {
                b.idle_until(agent, s, t);
                s.dispatched = Some((t, op.clone()));
            }
            Body::Complete { op, how, .. } => match how {
                How::Executed => {
                    if let Some((since, _)) = s.dispatched.take() {
                        b.span(agent, since, t, ActivityKind::Executing, op, false);
                        s.cursor = s.cursor.max(t);
                    }
                }
                How::Observed => b.marker(t, agent, MarkerKind::Observed, op.clone()),
            },
            Body::Fail { op, reason, .. } => {
                if let Some((since, _)) = s.dispatched.take() {
                    b.span(agent, since, t, ActivityKind::Executing, op, true);
                    s.cursor = s.cursor.max(t);
                }
                b.marker(t, agent, MarkerKind::Fail, format!("{op}: {reason}"));
            }
            Body::Pick { op, .. } if !robot => {
                b.idle_until(agent, s, t);
                s.holding = Some((t, op.clone()));
            }
            Body::Place { op, .. } if !robot => {
                if let Some((since, _)) = s.holding.take() {
                    b.span(agent, since, t, ActivityKind::HumanTask, op, false);
                    s.last_task_s = Some(t - since);
                    s.cursor = s.cursor.max(t);
                }
            }
            Body::Stamp { op, .. } if !robot => {
                let estimate = s.last_task_s.unwrap_or(STAMP_ESTIMATE_S);
                let start = (t - estimate).max(s.cursor);
                b.idle_until(agent, s, start);
                b.span(agent, start, t, ActivityKind::HumanTask, op, false);
                s.cursor = s.cursor.max(t);
            }
            _ => {}
        }
    }
    // Close what is still open when the trace ends, in a stable order.
    let mut names: Vec<String> = state.keys().cloned().collect();
    names.sort();
    for agent in names {
        let Some(mut s) = state.remove(&agent) else {
            continue;
        };
        if let Some((since, kind)) = s.away.take() {
            b.span(&agent, since, t_end, kind, "", false);
        } else if let Some((since, op)) = s.dispatched.take() {
            b.span(&agent, since, t_end, ActivityKind::Executing, &op, false);
        } else if let Some((since, op)) = s.holding.take() {
            b.span(&agent, since, t_end, ActivityKind::HumanTask, &op, false);
        } else {
            b.idle_until(&agent, &mut s, t_end);
        }
    }
    if let Some(t) = stalled_at {
        b.marker(
            t,
            "",
            MarkerKind::Stall,
            "stalled: no operation completed for too long".to_string(),
        );
    }
    b.activities.sort_by(|x, y| {
        x.start
            .total_cmp(&y.start)
            .then_with(|| x.agent.cmp(&y.agent))
    });
    Timeline {
        agents: rows,
        activities: b.activities,
        markers: b.markers,
    }
}

/// The figures a trace alone can give; the rest (`operations`, `camera_travel_m`,
/// `invalid_dispatches`, which needs the task model) stay `None`.
pub fn metrics_from_trace(events: &[Event], timeline: &Timeline) -> RunMetrics {
    let mut m = RunMetrics::default();
    for e in events {
        match &e.body {
            Body::Start {
                task,
                strategy,
                seed,
            } => {
                m.task = task.clone();
                m.strategy = strategy.clone();
                m.seed = *seed;
            }
            Body::End { completed, stalled } => {
                m.completed = *completed;
                m.stalled = *stalled;
                m.makespan_s = e.t;
            }
            _ => {}
        }
    }
    if m.makespan_s == 0.0 {
        m.makespan_s = events.last().map_or(0.0, |e| e.t);
    }
    // The event that finishes an operation is its `place` or its `stamp`.
    let mut done: BTreeMap<String, BTreeSet<&str>> = BTreeMap::new();
    for e in events {
        if let Body::Place { agent, op, .. } | Body::Stamp { agent, op, .. } = &e.body {
            done.entry(agent.clone()).or_default().insert(op);
        }
    }
    m.done_by = done
        .into_iter()
        .map(|(a, ops)| (a, ops.len() as u64))
        .collect();
    let images = events
        .iter()
        .filter(|e| matches!(e.body, Body::Sense { .. }))
        .count() as u64;
    m.sensor_ops = Some(images);
    m.images = Some(images);
    let count = |k| timeline.agents.iter().filter(|a| a.kind == k).count() as u64;
    m.robots = Some(count(AgentKind::Robot));
    m.humans = Some(count(AgentKind::Human));
    let robots: HashSet<&str> = timeline
        .agents
        .iter()
        .filter(|a| a.kind == AgentKind::Robot)
        .map(|a| a.id.as_str())
        .collect();
    // A person's `fail` is a race lost, not a dispatch: the run does not count it either.
    m.failed_dispatches = Some(
        events
            .iter()
            .filter(
                |e| matches!(&e.body, Body::Fail { agent, .. } if robots.contains(agent.as_str())),
            )
            .count() as u64,
    );
    let mut time = RobotTime::default();
    for a in timeline
        .activities
        .iter()
        .filter(|a| robots.contains(a.agent.as_str()))
    {
        let d = a.end - a.start;
        match a.kind {
            ActivityKind::Executing => time.executing += d,
            ActivityKind::Sensing => time.sensing += d,
            ActivityKind::Idle => time.idle += d,
            _ => {}
        }
    }
    m.robot_time_s = Some(time);
    m
}

/// A marker for every violation a trace check found, at its event's time and on its
/// agent's row; run-wide findings (and events without an agent) go on the whole team at
/// the end of the trace.
pub fn violation_markers(lines: &[Line], report: &flexteam_trace::Report) -> Vec<Marker> {
    let by_line: HashMap<usize, &Event> = lines.iter().map(|l| (l.line, &l.event)).collect();
    let end = lines.iter().map(|l| l.event.t).fold(0.0, f64::max);
    report
        .violations
        .iter()
        .map(|v| {
            let event = by_line.get(&v.line);
            Marker {
                t: event.map_or(end, |e| e.t),
                agent: event
                    .and_then(|e| e.body.agent())
                    .unwrap_or_default()
                    .to_string(),
                kind: MarkerKind::Violation,
                label: if v.line == 0 {
                    format!("[{}] {}", v.kind.code(), v.message)
                } else {
                    format!("trace line {}: [{}] {}", v.line, v.kind.code(), v.message)
                },
            }
        })
        .collect()
}
