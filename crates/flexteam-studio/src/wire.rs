//! Conversions between the libraries' types and their API mirrors (`api.rs`), each an exhaustive match or a destructuring without `..`, so the compiler catches a mirror that fell behind.

use crate::api::{
    EditView, GoalStackView, HowView, IdKindView, RobotTimeView, RunInfo, RunOpState,
    RunReportView, RunStatus, SeenView, TablePoint, TraceBody, TraceEvent,
};
use flexteam_journal::{OpState, RunSummary};
use flexteam_model::derive::GoalStack;
use flexteam_model::edit::{Edit, IdKind};
use flexteam_sim::RunReport;
use flexteam_trace::{Body, Event, How};

impl From<&RunReport> for RunReportView {
    fn from(r: &RunReport) -> Self {
        let RunReport {
            task,
            strategy,
            seed,
            robots,
            humans,
            completed,
            stalled,
            makespan_s,
            operations,
            done_by,
            sensor_ops,
            images,
            robot_time_s,
            camera_travel_m,
            failed_dispatches,
            invalid_dispatches,
            near_human_s,
        } = r;
        let flexteam_sim::report::RobotTime {
            executing,
            sensing,
            idle,
        } = *robot_time_s;
        RunReportView {
            task: task.clone(),
            strategy: strategy.clone(),
            seed: *seed,
            robots: *robots,
            humans: *humans,
            completed: *completed,
            stalled: *stalled,
            makespan_s: *makespan_s,
            operations: *operations,
            done_by: done_by
                .0
                .iter()
                .map(|(agent, n)| (agent.clone(), serde_json::Value::from(*n)))
                .collect(),
            sensor_ops: *sensor_ops,
            images: *images,
            robot_time_s: RobotTimeView {
                executing,
                sensing,
                idle,
            },
            camera_travel_m: *camera_travel_m,
            failed_dispatches: *failed_dispatches,
            invalid_dispatches: *invalid_dispatches,
            near_human_s: *near_human_s,
        }
    }
}

impl From<Event> for TraceEvent {
    fn from(e: Event) -> Self {
        let Event { t, body } = e;
        let body = match body {
            Body::Start {
                task,
                strategy,
                seed,
            } => TraceBody::Start {
                task,
                strategy,
                seed,
            },
            Body::Join { agent } => TraceBody::Join { agent },
            Body::Leave { agent } => TraceBody::Leave { agent },
            Body::BreakStart { agent } => TraceBody::BreakStart { agent },
            Body::BreakEnd { agent } => TraceBody::BreakEnd { agent },
            Body::Sense {
                agent,
                camera,
                seen,
            } => TraceBody::Sense {
                agent,
                camera: TablePoint {
                    x: camera.x,
                    y: camera.y,
                },
                seen: seen
                    .into_iter()
                    .map(|s| {
                        let flexteam_trace::Seen {
                            position,
                            saw,
                            stamped,
                        } = s;
                        SeenView {
                            position,
                            saw: saw.as_str().to_string(),
                            stamped,
                        }
                    })
                    .collect(),
            },
            Body::Dispatch { agent, op } => TraceBody::Dispatch { agent, op },
            Body::Pick {
                agent,
                op,
                object,
                position,
            } => TraceBody::Pick {
                agent,
                op,
                object,
                position,
            },
            Body::Place {
                agent,
                op,
                object,
                position,
            } => TraceBody::Place {
                agent,
                op,
                object,
                position,
            },
            Body::Stamp {
                agent,
                op,
                position,
            } => TraceBody::Stamp {
                agent,
                op,
                position,
            },
            Body::Complete { agent, op, how } => TraceBody::Complete {
                agent,
                op,
                how: match how {
                    How::Executed => HowView::Executed,
                    How::Observed => HowView::Observed,
                },
            },
            Body::Fail { agent, op, reason } => TraceBody::Fail { agent, op, reason },
            Body::End { completed, stalled } => TraceBody::End { completed, stalled },
        };
        TraceEvent { t, body }
    }
}

/// Both directions of one variant-for-variant mapping; written once as a macro so the two
/// cannot drift apart.
macro_rules! edits {
    ($( $variant:ident { $($field:ident),* } ),* $(,)?) => {
        impl From<EditView> for Edit {
            fn from(e: EditView) -> Self {
                match e {
                    $( EditView::$variant { $($field),* } => Edit::$variant { $($field),* }, )*
                    EditView::Rename { what, id, to } => Edit::Rename { what: what.into(), id, to },
                }
            }
        }
        impl From<Edit> for EditView {
            fn from(e: Edit) -> Self {
                match e {
                    $( Edit::$variant { $($field),* } => EditView::$variant { $($field),* }, )*
                    Edit::Rename { what, id, to } => EditView::Rename { what: what.into(), id, to },
                }
            }
        }
    };
}

edits! {
    SetTask { name, description },
    SetRobot { id, x, y, reach },
    AddPosition { id, x, y, z },
    MovePosition { id, x, y },
    RemovePosition { id },
    AddObjectType { id, color, size },
    SetObjectType { id, color, size },
    RemoveObjectType { id },
    AddObject { id, object_type, at },
    SetObject { id, object_type, at },
    RemoveObject { id },
    AddOperation { id, template, params },
    SetOperation { id, params, robot_duration_s, human_duration_s, capability },
    RemoveOperation { id },
    AddEdge { from, to },
    RemoveEdge { from, to },
}

impl From<IdKindView> for IdKind {
    fn from(k: IdKindView) -> Self {
        match k {
            IdKindView::Robot => IdKind::Robot,
            IdKindView::Position => IdKind::Position,
            IdKindView::ObjectType => IdKind::ObjectType,
            IdKindView::Object => IdKind::Object,
            IdKindView::Operation => IdKind::Operation,
        }
    }
}

impl From<IdKind> for IdKindView {
    fn from(k: IdKind) -> Self {
        match k {
            IdKind::Robot => IdKindView::Robot,
            IdKind::Position => IdKindView::Position,
            IdKind::ObjectType => IdKindView::ObjectType,
            IdKind::Object => IdKindView::Object,
            IdKind::Operation => IdKindView::Operation,
        }
    }
}

impl From<GoalStackView> for GoalStack {
    fn from(g: GoalStackView) -> Self {
        let GoalStackView { position, stack } = g;
        GoalStack { position, stack }
    }
}

impl From<GoalStack> for GoalStackView {
    fn from(g: GoalStack) -> Self {
        let GoalStack { position, stack } = g;
        GoalStackView { position, stack }
    }
}

impl From<&RunSummary> for RunInfo {
    fn from(s: &RunSummary) -> Self {
        let RunSummary {
            id,
            task_name,
            task_digest,
            cell,
            robots,
            strategy,
            status,
            started_unix_ms,
            ended_unix_ms,
            events,
            ops_done,
            ops_total,
            resumes,
            abandoned_by,
        } = s;
        RunInfo {
            id: id.0,
            task: task_name.clone(),
            task_digest: task_digest.clone(),
            cell: cell.clone(),
            robots: robots.clone(),
            strategy: strategy.clone(),
            status: (*status).into(),
            started_unix_ms: *started_unix_ms,
            ended_unix_ms: *ended_unix_ms,
            events: *events,
            ops_done: *ops_done,
            ops_total: *ops_total,
            resumes: *resumes,
            abandoned_by: abandoned_by.map(|r| r.0),
        }
    }
}

impl From<flexteam_journal::RunStatus> for RunStatus {
    fn from(s: flexteam_journal::RunStatus) -> Self {
        match s {
            flexteam_journal::RunStatus::Running => RunStatus::Running,
            flexteam_journal::RunStatus::Completed => RunStatus::Completed,
            flexteam_journal::RunStatus::Stopped => RunStatus::Stopped,
            flexteam_journal::RunStatus::Failed => RunStatus::Failed,
        }
    }
}

impl From<OpState> for RunOpState {
    fn from(s: OpState) -> Self {
        match s {
            OpState::Waiting => RunOpState::Waiting,
            OpState::Candidate => RunOpState::Candidate,
            OpState::InProgress => RunOpState::InProgress,
            OpState::Executing => RunOpState::Executing,
            OpState::Done => RunOpState::Done,
        }
    }
}
