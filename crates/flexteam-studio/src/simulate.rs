//! `POST /api/simulate` and the live runs' simulation: `flexteam_model::load`, `flexteam_sim::simulate` and `flexteam_report`'s timeline, exactly as `flexteam simulate` uses them, turned into what the replay draws.

use crate::api::{
    AgentKind, AgentView, CameraView, CellView, Fault, FaultKind, GanttBar, SimRequest, SimResult,
    TraceEvent,
};
use crate::{ApiError, document};
use flexteam_model::{Code, Registry, ValidModel};
use flexteam_sim::{Cell, RunOptions, RunResult, Scenario, Strategy};
use std::collections::{HashMap, HashSet};

/// More agents than this is a typing mistake, not a workcell; refused before running.
pub const MAX_HUMANS: usize = 100;
pub const MAX_ROBOTS: usize = 20;

/// A run, ready to go: the model checked, the cell built, the scenario read.
#[derive(Debug)]
pub struct Prepared {
    pub model: ValidModel,
    pub cell: Cell,
    pub scenario: Scenario,
    pub strategy: Strategy,
    pub seed: u64,
}

/// A finished run with its trace parsed.
#[derive(Debug)]
pub struct Ran {
    pub prepared: Prepared,
    pub result: RunResult,
    pub events: Vec<flexteam_trace::Event>,
}

pub fn prepare(req: &SimRequest, registry: &Registry) -> Result<Prepared, ApiError> {
    let model = flexteam_model::load(&req.text, registry).map_err(|e| {
        ApiError::invalid_model(format!(
            "{}; fix the model before simulating",
            crate::error::model_error(&e)
        ))
    })?;
    let scenario = match &req.scenario {
        Some(text) => {
            Scenario::from_toml(text).map_err(|e| ApiError::bad_request(e.to_string()))?
        }
        None => {
            let humans = req.humans.unwrap_or(0);
            let robots = req.robots.unwrap_or(1);
            if humans > MAX_HUMANS || robots == 0 || robots > MAX_ROBOTS {
                return Err(ApiError::bad_request(format!(
                    "a run has 0 to {MAX_HUMANS} humans and 1 to {MAX_ROBOTS} robots (asked: {humans} humans, {robots} robots)"
                )));
            }
            // Long duration hints (an imported graph) widen the limits, as in
            // `flexteam simulate`: the same run either way.
            let mut s = Scenario::team(humans, robots);
            s.fit_to_hints(&model.task);
            s
        }
    };
    let strategy: Strategy = req
        .strategy
        .as_deref()
        .unwrap_or("memory")
        .parse()
        .map_err(|e: flexteam_engine::EngineError| ApiError::bad_request(e.to_string()))?;
    let cell = Cell::new(&model, registry).map_err(sim_error)?;
    Ok(Prepared {
        seed: req.seed.unwrap_or(scenario.seed),
        model,
        cell,
        scenario,
        strategy,
    })
}

fn sim_error(e: flexteam_sim::SimError) -> ApiError {
    match e {
        flexteam_sim::SimError::Engine(_) => ApiError::internal(e.to_string()),
        _ => ApiError::bad_request(e.to_string()),
    }
}

/// Runs it with its trace (and, for a live run, the coordinators' notes).
pub fn run(prepared: Prepared, notes: bool) -> Result<Ran, ApiError> {
    let options = RunOptions {
        trace: true,
        notes,
        ..RunOptions::default()
    };
    let result = flexteam_sim::simulate(
        &prepared.cell,
        &prepared.scenario,
        prepared.strategy,
        prepared.seed,
        &options,
    )
    .map_err(sim_error)?;
    let events = result
        .trace
        .iter()
        .enumerate()
        .map(|(i, line)| flexteam_trace::parse_line(i + 1, line))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| ApiError::internal(format!("the simulator wrote a bad trace line: {e}")))?;
    Ok(Ran {
        prepared,
        result,
        events,
    })
}

pub fn agents(scenario: &Scenario) -> Vec<AgentView> {
    scenario
        .robots
        .iter()
        .map(|r| AgentView {
            id: r.id.clone(),
            kind: AgentKind::Robot,
        })
        .chain(scenario.humans.iter().map(|h| AgentView {
            id: h.id.clone(),
            kind: AgentKind::Human,
        }))
        .collect()
}

pub fn sim_result(ran: &Ran, registry: &Registry) -> SimResult {
    SimResult {
        report: (&ran.result.report).into(),
        trace: ran.events.iter().cloned().map(TraceEvent::from).collect(),
        cell: cell_view(&ran.prepared.model, &ran.prepared.cell, registry),
        agents: agents(&ran.prepared.scenario),
        gantt: gantt(&ran.events),
        faults: faults(ran),
    }
}

/// The workcell of a model as the replay draws it.
pub fn cell_view(model: &ValidModel, cell: &Cell, registry: &Registry) -> CellView {
    let task = &model.task;
    let camera = &cell.camera;
    CellView {
        positions: document::positions(task),
        robots: document::robots(task),
        object_types: document::object_types(task),
        objects: document::objects(task),
        initial: document::initial_stacks(task),
        goal: document::goal_stacks(task, registry),
        camera: CameraView {
            width_m: f64::from(camera.width()) * camera.metres_per_pixel(),
            height_m: f64::from(camera.height()) * camera.metres_per_pixel(),
        },
    }
}

/// The task operations of a trace per agent, as `flexteam_report` times them.
pub fn gantt(events: &[flexteam_trace::Event]) -> Vec<GanttBar> {
    flexteam_report::timeline_from_trace(events)
        .activities
        .iter()
        .filter(|a| a.kind.is_task())
        .map(|a| GanttBar {
            agent: a.agent.clone(),
            op: a.label.clone(),
            start_s: a.start,
            end_s: a.end,
            failed: a.failed,
        })
        .collect()
}

/// Each `fail` of a trace as a fault of its operation.
pub fn failed_dispatches(events: &[flexteam_trace::Event]) -> impl Iterator<Item = Fault> + '_ {
    events.iter().filter_map(|e| match &e.body {
        flexteam_trace::Body::Fail { agent, op, reason } => Some(Fault {
            op: Some(op.clone()),
            kind: FaultKind::FailedDispatch,
            t_s: e.t,
            message: format!("{agent}'s dispatch of `{op}` failed: {reason}"),
        }),
        _ => None,
    })
}

/// What went wrong, on the operation it concerns, in time order.
fn faults(ran: &Ran) -> Vec<Fault> {
    let task = &ran.prepared.model.task;
    let mut out = Vec::new();
    for message in ran.prepared.cell.colour_warnings() {
        out.push(Fault {
            op: None,
            kind: FaultKind::ColourConfusion,
            t_s: 0.0,
            message,
        });
    }
    // The positions out of reach that each operation uses: the likely reason for a stall.
    let mut unreachable: HashMap<String, Vec<String>> = HashMap::new();
    for w in &ran.prepared.model.warnings {
        if w.code != Code::OutOfReach {
            continue;
        }
        let Some(position) = document::target(&w.path).map(|t| t.id) else {
            continue;
        };
        let users: Vec<&str> = task
            .operations
            .iter()
            .filter(|op| op.params.iter().any(|p| p.value == position))
            .map(|op| op.id.as_str())
            .collect();
        if users.is_empty() {
            out.push(Fault {
                op: None,
                kind: FaultKind::OutOfReach,
                t_s: 0.0,
                message: w.message.clone(),
            });
        }
        for op in users {
            unreachable
                .entry(op.to_string())
                .or_default()
                .push(position.clone());
            out.push(Fault {
                op: Some(op.to_string()),
                kind: FaultKind::OutOfReach,
                t_s: 0.0,
                message: w.message.clone(),
            });
        }
    }
    out.extend(failed_dispatches(&ran.events));
    let done: HashSet<&str> = ran
        .events
        .iter()
        .filter_map(|e| match &e.body {
            flexteam_trace::Body::Complete { op, .. } => Some(op.as_str()),
            _ => None,
        })
        .collect();
    for g in &ran.result.gave_up {
        out.push(Fault {
            op: Some(g.op.clone()),
            kind: FaultKind::GaveUp,
            t_s: g.t,
            message: format!(
                "{} gave up `{}` after {} failed dispatches ({}) and left it to the people",
                g.agent, g.op, g.failures, g.reason
            ),
        });
    }
    let report = &ran.result.report;
    if report.invalid_dispatches > 0 {
        let mut text = ran.result.trace.join("\n");
        text.push('\n');
        let checked = flexteam_trace::check(task, &ran.prepared.model.conditions, &text);
        for v in checked
            .violations
            .iter()
            .filter(|v| v.kind == flexteam_trace::Kind::InvalidDispatch)
        {
            let event = v.line.checked_sub(1).and_then(|i| ran.events.get(i));
            out.push(Fault {
                op: event.and_then(|e| e.body.op()).map(str::to_string),
                kind: FaultKind::InvalidDispatch,
                t_s: event.map_or(0.0, |e| e.t),
                message: v.message.clone(),
            });
        }
    }
    if report.stalled {
        let after = ran.prepared.scenario.stall_after_s;
        let before = out.len();
        let t = report.makespan_s;
        let people = ran
            .prepared
            .scenario
            .humans
            .iter()
            .filter(|h| h.join_s <= t && h.leave_s.is_none_or(|l| l > t))
            .count();
        for op in &task.operations {
            if next_after(task, op, &done) {
                // Said outright: "nobody did it" alone left a domain expert guessing that
                // the robot could not reach it and that nobody else was there.
                let why = match unreachable.get(&op.id) {
                    Some(places) => format!(
                        ": {} out of the robot's reach{}",
                        places
                            .iter()
                            .map(|p| format!("`{p}` is"))
                            .collect::<Vec<_>>()
                            .join(" and "),
                        if people == 0 {
                            ", and no person was in the cell to do it"
                        } else {
                            ""
                        }
                    ),
                    None => String::new(),
                };
                out.push(Fault {
                    op: Some(op.id.clone()),
                    kind: FaultKind::Stall,
                    t_s: t,
                    message: format!(
                        "the run stalled: no operation completed for {after} s, and `{}` was ready but nobody did it{why}",
                        op.id
                    ),
                });
            }
        }
        if out.len() == before {
            out.extend(unseen_done(
                task,
                &ran.events,
                &ran.prepared.scenario,
                after,
            ));
        }
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    out
}

/// Whether `op` is not in `done` and every operation before it is.
fn next_after(
    task: &flexteam_model::Task,
    op: &flexteam_model::model::Operation,
    done: &HashSet<&str>,
) -> bool {
    !done.contains(op.id.as_str())
        && task
            .edges
            .iter()
            .filter(|e| e.to == op.id)
            .all(|e| done.contains(e.from.as_str()))
}

/// A stall with every operation done: a robot never saw some of them done, and waited for
/// them (the paper's strategy, when a person did a chain of operations on one object behind
/// its back). One fault per operation a robot waited for: done by someone, not seen done by
/// the robot, though the robot knew everything before it done.
fn unseen_done(
    task: &flexteam_model::Task,
    events: &[flexteam_trace::Event],
    scenario: &flexteam_sim::Scenario,
    after: f64,
) -> Vec<Fault> {
    let mut by_whom: HashMap<&str, (&str, f64)> = HashMap::new();
    let mut known: HashMap<&str, HashSet<&str>> = HashMap::new();
    for e in events {
        if let flexteam_trace::Body::Complete { agent, op, how } = &e.body {
            if *how == flexteam_trace::How::Executed {
                by_whom.entry(op.as_str()).or_insert((agent.as_str(), e.t));
            }
            known.entry(agent.as_str()).or_default().insert(op.as_str());
        }
    }
    let mut out = Vec::new();
    for robot in &scenario.robots {
        let knows = known.remove(robot.id.as_str()).unwrap_or_default();
        for op in &task.operations {
            let id = op.id.as_str();
            let waited = next_after(task, op, &knows);
            let Some(&(who, t)) = by_whom.get(id).filter(|_| waited) else {
                continue;
            };
            out.push(Fault {
                op: Some(op.id.clone()),
                kind: FaultKind::Stall,
                t_s: t,
                message: format!(
                    "the run stalled: `{id}` was done by {who} at {t:.1} s, but {} never saw it done and \
                     waited for it until no operation had completed for {after} s",
                    robot.id
                ),
            });
        }
    }
    out
}
