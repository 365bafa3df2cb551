//! The JSON types of the studio's HTTP API: the one definition the OpenAPI description (utoipa) and the browser's TypeScript types (ts-rs, `web/src/api/gen/`) are generated from.
//!
//! Types the libraries already define (an edit, a goal stack, a trace event, a RUN report)
//! are mirrored here because those crates stay free of web dependencies. Each mirror is
//! converted from or to its library type by an exhaustive match or destructuring without
//! `..`, so a field or variant added upstream stops this crate from compiling until the
//! mirror follows; `tests/wire.rs` also checks that both serialise to the same JSON.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use ts_rs::TS;
use utoipa::ToSchema;

// ---- workspace and files --------------------------------------------------------------

/// What `GET /api/workspace` lists: the files of the workspace folder and what the editor
/// needs to offer (templates and strategies).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "Workspace.ts")]
pub struct Workspace {
    /// The workspace folder's name (not its full path: the browser never sees host paths).
    pub name: String,
    /// Models (`*.xml`) and scenarios (`*.toml`), by path, `/`-separated.
    pub files: Vec<FileEntry>,
    pub templates: Vec<TemplateInfo>,
    /// Strategy names for `SimRequest.strategy`.
    pub strategies: Vec<String>,
    /// What each strategy is, in a line, by name.
    pub strategy_about: BTreeMap<String, String>,
    /// False for the monitor-only server of `flexteam simulate --monitor`: no files.
    pub has_files: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "FileEntry.ts")]
pub struct FileEntry {
    /// Relative to the workspace, `/`-separated.
    pub path: String,
    pub kind: FileKind,
    /// Bytes.
    pub size: u64,
    /// Last modification, milliseconds since the Unix epoch.
    pub modified_ms: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "FileKind.ts")]
pub enum FileKind {
    /// A task model, `*.xml`.
    Model,
    /// A simulation scenario, `*.toml`.
    Scenario,
    /// A cell file for `flexteam run --cell` (docs/run.md): a `*.toml` with a cell's keys
    /// (`robots`, `[network]`, …). Listed, so that it is not taken for a scenario.
    Cell,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "TemplateInfo.ts")]
pub struct TemplateInfo {
    pub name: String,
    pub description: String,
    pub params: Vec<ParamInfo>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "ParamInfo.ts")]
pub struct ParamInfo {
    pub name: String,
    pub kind: ParamKind,
    pub help: String,
}

/// What a template parameter names: the editor offers a drop-down of these.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "ParamKind.ts")]
pub enum ParamKind {
    Object,
    Position,
}

/// `POST /api/files`: create a model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "NewFile.ts")]
pub struct NewFile {
    /// Relative to the workspace, ending in `.xml`.
    pub path: String,
    /// What to start from; `null` or absent is `empty`.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub from: Option<Starter>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "Starter.ts")]
pub enum Starter {
    /// A skeleton: one robot at (0, 0) with reach 0.85 and empty lists.
    Empty,
    /// A copy of the bundled palletizing example (`examples/palletizing.xml`).
    Palletizing,
}

/// `GET /api/versions/{path}`: the version of a file's text, without checking it (which a
/// large model makes slow): what the editor asks when it is looked at again.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "FileVersion.ts")]
pub struct FileVersion {
    pub path: String,
    pub version: String,
}

/// `PUT /api/files/{path}`: save a text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "SaveRequest.ts")]
pub struct SaveRequest {
    pub text: String,
    /// Save even if the model has errors (the user confirmed).
    #[serde(default)]
    #[ts(optional = nullable)]
    pub allow_invalid: Option<bool>,
    /// The `version` of the document this text was edited from: the save is refused with
    /// `changed_on_disk` when the file on disk is no longer that version (saved since by
    /// another tab or program), so neither overwrites the other unasked. Absent or `null`,
    /// the text replaces whatever is on disk.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub base_version: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "Saved.ts")]
pub struct Saved {
    pub path: String,
    /// The previous version, `<name>.bak`, when there was one.
    pub backup: Option<String>,
    pub document: Document,
}

// ---- documents ------------------------------------------------------------------------

/// A model as the editor shows it: its text (the source of truth), what `flexteam check`
/// says about it and the model read from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "Document.ts")]
pub struct Document {
    /// Relative to the workspace, when the text is (or is to be) a file there.
    pub path: Option<String>,
    /// A tag of the file's content on disk when it was opened or saved (absent for a text
    /// that was not read from a file): send it back as `base_version` when saving.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[ts(optional)]
    pub version: Option<String>,
    pub text: String,
    /// No errors (warnings allowed): what `flexteam check` exits 0 for.
    pub valid: bool,
    /// `null` when the text is not a task at all (not XML, or no `<task>`).
    pub model: Option<ModelView>,
    /// Every diagnostic, in reading order, as `flexteam check --format json` gives them.
    pub diagnostics: Vec<DiagnosticView>,
    /// Generated conditions per operation id, in words (empty when they cannot be generated).
    pub conditions: BTreeMap<String, OpConditions>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "OpConditions.ts")]
pub struct OpConditions {
    pub pre: Vec<String>,
    pub post: Vec<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "DiagnosticView.ts")]
pub struct DiagnosticView {
    pub severity: Severity,
    /// Stable code, e.g. `E201` (docs/task-format.md has a section per code).
    pub code: String,
    pub message: String,
    pub help: Option<String>,
    /// 1-based.
    pub line: usize,
    pub column: usize,
    /// XPath-like place, e.g. `/task/operations/operation[@id='lid-1']/@from`.
    pub path: String,
    /// The model element (and attribute) the diagnostic is about, parsed from `path`.
    pub target: Option<Target>,
    /// Other places it points at (the other operation of an ambiguous pair, ...).
    pub related: Vec<RelatedView>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "Severity.ts")]
pub enum Severity {
    Error,
    Warning,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RelatedView.ts")]
pub struct RelatedView {
    pub message: String,
    pub line: usize,
    pub column: usize,
}

/// A model element a diagnostic is attached to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "Target.ts")]
pub struct Target {
    pub kind: TargetKind,
    /// The element's id; for an edge `from->to`; empty for the task itself.
    pub id: String,
    /// The attribute (`from`, `x`, ...) or child element (`pre`, `description`) concerned.
    pub field: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "TargetKind.ts")]
pub enum TargetKind {
    Task,
    Robot,
    Position,
    ObjectType,
    Object,
    Operation,
    Edge,
}

/// The model read from the text (also from a text with validation errors).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "ModelView.ts")]
pub struct ModelView {
    pub name: String,
    pub description: Option<String>,
    pub robots: Vec<RobotView>,
    pub positions: Vec<PositionView>,
    pub object_types: Vec<ObjectTypeView>,
    pub objects: Vec<ObjectView>,
    pub operations: Vec<OperationView>,
    pub edges: Vec<EdgeView>,
    /// The expected final world, non-empty positions in file order; empty unless valid.
    pub goal: Vec<GoalStackView>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RobotView.ts")]
pub struct RobotView {
    pub id: String,
    pub x: f64,
    pub y: f64,
    /// Metres from the base; `null`: unlimited.
    pub reach: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "PositionView.ts")]
pub struct PositionView {
    pub id: String,
    pub x: f64,
    pub y: f64,
    pub z: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "ObjectTypeView.ts")]
pub struct ObjectTypeView {
    pub id: String,
    /// `#rrggbb`.
    pub color: String,
    /// Edge of the top face, metres.
    pub size: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "ObjectView.ts")]
pub struct ObjectView {
    pub id: String,
    #[serde(rename = "type")]
    pub object_type: String,
    /// Initial position.
    pub at: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "OperationView.ts")]
pub struct OperationView {
    pub id: String,
    pub template: String,
    /// `[name, value]` in the order written.
    #[schema(value_type = Vec<Vec<String>>)]
    pub params: Vec<(String, String)>,
    pub robot_duration_s: Option<f64>,
    pub human_duration_s: Option<f64>,
    /// As written: `robot-preferred`, `human-preferred` or a weight 0..10.
    pub capability: Option<String>,
    /// The lines of the `<operation>` element, first and last (1-based): two operations
    /// that share an id (E101) are told apart by them, and so are their diagnostics.
    pub line: usize,
    pub end_line: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "EdgeView.ts")]
pub struct EdgeView {
    pub from: String,
    pub to: String,
}

/// The objects at one position, bottom first (`flexteam_model::derive::GoalStack`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "GoalStack.ts", rename = "GoalStack")]
#[schema(as = GoalStack)]
pub struct GoalStackView {
    pub position: String,
    /// Object ids, bottom first.
    pub stack: Vec<String>,
}

// ---- analysis and edits ---------------------------------------------------------------

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "AnalyzeRequest.ts")]
pub struct AnalyzeRequest {
    pub text: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "EditRequest.ts")]
pub struct EditRequest {
    pub text: String,
    pub edits: Vec<EditView>,
}

/// One structured edit of a model's text (`flexteam_model::edit::Edit`): the browser never
/// writes XML. Absent optional fields leave a value unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[ts(export_to = "Edit.ts", rename = "Edit")]
#[schema(as = Edit)]
pub enum EditView {
    /// `description: ""` removes the description.
    SetTask {
        #[ts(optional = nullable)]
        name: Option<String>,
        #[ts(optional = nullable)]
        description: Option<String>,
    },
    /// Adds the robot if absent.
    SetRobot {
        id: String,
        x: f64,
        y: f64,
        #[ts(optional = nullable)]
        reach: Option<f64>,
    },
    AddPosition {
        id: String,
        x: f64,
        y: f64,
        #[ts(optional = nullable)]
        z: Option<f64>,
    },
    MovePosition {
        id: String,
        x: f64,
        y: f64,
    },
    RemovePosition {
        id: String,
    },
    /// `color` is `#rrggbb`.
    AddObjectType {
        id: String,
        color: String,
        size: f64,
    },
    SetObjectType {
        id: String,
        #[ts(optional = nullable)]
        color: Option<String>,
        #[ts(optional = nullable)]
        size: Option<f64>,
    },
    RemoveObjectType {
        id: String,
    },
    AddObject {
        id: String,
        #[serde(rename = "type")]
        object_type: String,
        at: String,
    },
    SetObject {
        id: String,
        #[serde(rename = "type")]
        #[ts(optional = nullable)]
        object_type: Option<String>,
        #[ts(optional = nullable)]
        at: Option<String>,
    },
    RemoveObject {
        id: String,
    },
    AddOperation {
        id: String,
        template: String,
        #[serde(default)]
        #[schema(value_type = Vec<Vec<String>>)]
        params: Vec<(String, String)>,
    },
    /// A param value `""` removes the attribute; for the durations and the capability,
    /// absent leaves them unchanged and `""` removes them.
    SetOperation {
        id: String,
        #[serde(default)]
        #[schema(value_type = Vec<Vec<String>>)]
        params: Vec<(String, String)>,
        #[ts(optional = nullable)]
        robot_duration_s: Option<String>,
        #[ts(optional = nullable)]
        human_duration_s: Option<String>,
        #[ts(optional = nullable)]
        capability: Option<String>,
    },
    /// Also removes every edge that names it.
    RemoveOperation {
        id: String,
    },
    AddEdge {
        from: String,
        to: String,
    },
    RemoveEdge {
        from: String,
        to: String,
    },
    /// Gives an element a new id, and every reference to it in the model the new id too.
    Rename {
        what: IdKindView,
        id: String,
        to: String,
    },
}

/// The kinds of element that have ids (unique within a kind).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "IdKind.ts", rename = "IdKind")]
#[schema(as = IdKind)]
pub enum IdKindView {
    Robot,
    Position,
    ObjectType,
    Object,
    Operation,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "DeriveRequest.ts")]
pub struct DeriveRequest {
    pub text: String,
    /// Where objects must end up; objects not named stay where they are.
    pub goal: Vec<GoalStackView>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "DeriveResponse.ts")]
pub struct DeriveResponse {
    /// Proposed edits; apply them with `POST /api/edit`.
    pub edits: Vec<EditView>,
}

/// `POST /api/derive/drops`: where `object` may be dropped in `goal` (put on top there).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "DropsRequest.ts")]
pub struct DropsRequest {
    pub text: String,
    pub goal: Vec<GoalStackView>,
    pub object: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "DropsResponse.ts")]
pub struct DropsResponse {
    /// Every position of the model, in file order.
    pub drops: Vec<DropView>,
}

/// One position an object could be dropped on, and why `POST /api/derive` would then refuse the goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "DropView.ts")]
pub struct DropView {
    pub position: String,
    /// `null`: the goal stays reachable.
    #[ts(optional = nullable)]
    pub refusal: Option<String>,
}

// ---- simulation -----------------------------------------------------------------------

/// `POST /api/simulate`: one run of the model's text in the simulated cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "SimRequest.ts")]
pub struct SimRequest {
    pub text: String,
    /// Simulated humans (`human-1`, ...), present the whole run; default 0; ignored with `scenario`.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub humans: Option<usize>,
    /// Robots (`robot-1`, ...); default 1; ignored with `scenario`.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub robots: Option<usize>,
    /// `memory` (default), `paper`, `oracle` or `verified-oracle`.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub strategy: Option<String>,
    /// Default 1.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub seed: Option<u64>,
    /// A scenario file's TOML text (robots, humans, joins, breaks, limits).
    #[serde(default)]
    #[ts(optional = nullable)]
    pub scenario: Option<String>,
}

/// Everything the replay, the Gantt chart and the metrics need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "SimResult.ts")]
pub struct SimResult {
    /// The RUN object of `flexteam simulate --json`.
    pub report: RunReportView,
    /// Every event, as in the `.jsonl` trace.
    pub trace: Vec<TraceEvent>,
    pub cell: CellView,
    pub agents: Vec<AgentView>,
    /// Task operations per agent (failed dispatch attempts have `failed`).
    pub gantt: Vec<GanttBar>,
    pub faults: Vec<Fault>,
}

/// The workcell as the replay draws it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "CellView.ts")]
pub struct CellView {
    pub positions: Vec<PositionView>,
    pub robots: Vec<RobotView>,
    pub object_types: Vec<ObjectTypeView>,
    pub objects: Vec<ObjectView>,
    /// Non-empty positions at the start, bottom first.
    pub initial: Vec<GoalStackView>,
    /// Non-empty positions when every operation is done.
    pub goal: Vec<GoalStackView>,
    /// The camera's footprint on the table, centred on a `sense` event's camera point.
    pub camera: CameraView,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "CameraView.ts")]
pub struct CameraView {
    pub width_m: f64,
    pub height_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "AgentView.ts")]
pub struct AgentView {
    pub id: String,
    pub kind: AgentKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "AgentKind.ts")]
pub enum AgentKind {
    Robot,
    Human,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "GanttBar.ts")]
pub struct GanttBar {
    pub agent: String,
    pub op: String,
    pub start_s: f64,
    pub end_s: f64,
    /// A dispatch that failed: the agent did not do the operation then.
    pub failed: bool,
}

/// Something that went wrong in a run, attached to the operation it concerns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "Fault.ts")]
pub struct Fault {
    pub op: Option<String>,
    pub kind: FaultKind,
    pub t_s: f64,
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "FaultKind.ts")]
pub enum FaultKind {
    /// No operation completed for the scenario's `stall_after_s`; one per operation that
    /// was ready (its predecessors done) but never done, or, when every operation was
    /// done, one per operation a robot waited for because it never saw it done.
    Stall,
    FailedDispatch,
    /// `memory` stopped trying after repeated failures and left it to the humans.
    GaveUp,
    /// A position the operation uses lies beyond the robot's reach (W301).
    OutOfReach,
    /// A dispatch whose preconditions were false in the true world (the trace checker's finding).
    InvalidDispatch,
    /// An object type's colour the camera may take for another's, the table's, skin or a
    /// stamp (`flexteam_sim::Cell::colour_warnings`): a likely reason for a stall.
    ColourConfusion,
}

/// The RUN object (`flexteam_sim::RunReport`), field for field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RunReport.ts", rename = "RunReport")]
#[schema(as = RunReport)]
pub struct RunReportView {
    pub task: String,
    pub strategy: String,
    pub seed: u64,
    pub robots: usize,
    pub humans: usize,
    pub completed: bool,
    pub stalled: bool,
    pub makespan_s: f64,
    pub operations: usize,
    /// Operations each agent physically did, robots first, zeros included, in that order.
    #[ts(type = "Record<string, number>")]
    #[schema(value_type = Object)]
    pub done_by: serde_json::Map<String, serde_json::Value>,
    pub sensor_ops: u64,
    pub images: u64,
    pub robot_time_s: RobotTimeView,
    pub camera_travel_m: f64,
    pub failed_dispatches: u64,
    pub invalid_dispatches: u64,
    pub near_human_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RobotTime.ts", rename = "RobotTime")]
#[schema(as = RobotTime)]
pub struct RobotTimeView {
    pub executing: f64,
    pub sensing: f64,
    pub idle: f64,
}

/// One line of the trace (`flexteam_trace::Event`): `t` in simulated seconds, then the kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "TraceEvent.ts")]
pub struct TraceEvent {
    pub t: f64,
    #[serde(flatten)]
    pub body: TraceBody,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[ts(export_to = "TraceBody.ts")]
pub enum TraceBody {
    Start {
        task: String,
        strategy: String,
        seed: u64,
    },
    Join {
        agent: String,
    },
    Leave {
        agent: String,
    },
    BreakStart {
        agent: String,
    },
    BreakEnd {
        agent: String,
    },
    /// The camera over `camera` took an image; perception classified `seen`.
    Sense {
        agent: String,
        camera: TablePoint,
        seen: Vec<SeenView>,
    },
    Dispatch {
        agent: String,
        op: String,
    },
    Pick {
        agent: String,
        op: String,
        object: String,
        position: String,
    },
    Place {
        agent: String,
        op: String,
        object: String,
        position: String,
    },
    Stamp {
        agent: String,
        op: String,
        position: String,
    },
    /// A robot knows the operation is done (`how`: it executed it, or saw it done).
    Complete {
        agent: String,
        op: String,
        how: HowView,
    },
    Fail {
        agent: String,
        op: String,
        reason: String,
    },
    End {
        completed: bool,
        stalled: bool,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "TablePoint.ts")]
pub struct TablePoint {
    pub x: f64,
    pub y: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "SeenView.ts")]
pub struct SeenView {
    pub position: String,
    /// An object type id, `empty` or `unknown`.
    pub saw: String,
    pub stamped: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "How.ts", rename = "How")]
#[schema(as = How)]
pub enum HowView {
    Executed,
    Observed,
}

// ---- live runs ------------------------------------------------------------------------

/// `POST /api/live`: a simulation paced by the wall clock.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "LiveRequest.ts")]
pub struct LiveRequest {
    #[serde(flatten)]
    pub sim: SimRequest,
    /// Simulated seconds per wall-clock second: 1 (default) is real time, 10 ten times faster.
    #[serde(default)]
    #[ts(optional = nullable)]
    pub speed: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "LiveStarted.ts")]
pub struct LiveStarted {
    /// For `GET /api/live/{id}/ws`.
    pub id: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "LiveRunInfo.ts")]
pub struct LiveRunInfo {
    pub id: String,
    pub task: String,
    pub speed: f64,
    pub state: LiveRunState,
    /// Events streamed so far, and in all (for a real run: so far).
    pub sent: usize,
    pub events: usize,
    /// A real run fed event by event (`flexteam run --monitor`), not a paced simulation.
    pub real: bool,
    /// The run takes `POST /api/live/{id}/control` (a real run whose process listens, until
    /// it is finished).
    pub controls: bool,
    /// The team: a simulation's robots and people, a real run's robots (its people are not
    /// known to it).
    pub agents: Vec<AgentView>,
    /// A simulation's strategy; `None` for a real run, whose robots each run their own.
    #[ts(optional = nullable)]
    pub strategy: Option<String>,
}

/// `POST /api/live/{id}/control`: an operator's command to a real run, as `flexteam control`
/// gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "LiveControlRequest.ts")]
pub struct LiveControlRequest {
    pub command: LiveCommand,
    /// For `reload`: the workspace's model (`*.xml`) to continue with. Without it, the run's
    /// own task file is read again from disk (the monitor of `flexteam run --monitor`).
    #[serde(default)]
    #[ts(optional = nullable)]
    pub file: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "LiveCommand.ts")]
pub enum LiveCommand {
    /// Finish the current motion, then wait.
    Pause,
    Resume,
    /// End the run; the journal records it as stopped.
    Stop,
    /// Continue with an edited model: what is done stays done.
    Reload,
}

/// The command was handed to the run's process; the run's events say when the robots obey.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "LiveControlSent.ts")]
pub struct LiveControlSent {
    pub command: LiveCommand,
    /// For `reload`: the name the run continues under; `null` otherwise.
    pub task: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "LiveRunState.ts")]
pub enum LiveRunState {
    Running,
    Finished,
}

/// One WebSocket message of a live run: `hello` first (every operation's state), then one
/// `event` per trace event (with the operations whose state it changed), then `end`. A
/// real run (`flexteam run --monitor`) sends `run_event`s instead of `event`s, and
/// `run_end` instead of `end`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
#[ts(export_to = "LiveMessage.ts")]
pub enum LiveMessage {
    Hello {
        task: String,
        agents: Vec<AgentView>,
        ops: Vec<OpState>,
    },
    Event {
        event: TraceEvent,
        ops: Vec<OpState>,
    },
    End {
        report: RunReportView,
    },
    RunEvent {
        event: RunEventView,
        ops: Vec<OpState>,
    },
    /// Every robot finished or stopped, or the run's process ended first.
    RunEnd {
        /// `null`: the process stopped feeding before its robots said they were done.
        status: Option<RunStatus>,
        message: String,
    },
}

/// An operation as the team sees it at one moment.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "OpState.ts")]
pub struct OpState {
    pub op: String,
    pub state: OpStateKind,
    /// Who executes or did it; for `candidate` and `assumed_in_progress`, the first robot
    /// (scenario order) whose view holds it. `null` for `waiting`, and for `done` when a
    /// robot only saw it done.
    pub by: Option<String>,
    /// The robots that have it in I1 (candidates), in scenario order.
    pub i1: Vec<String>,
    /// The robots that have it in I2 (assumed in progress by another agent).
    pub i2: Vec<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "OpStateKind.ts")]
pub enum OpStateKind {
    /// Some predecessor is not done yet.
    Waiting,
    /// In a robot's I1: its predecessors are done and it may be dispatched.
    Candidate,
    /// In a robot's I2: the robot assumes another agent is doing it.
    AssumedInProgress,
    /// An agent is doing it now.
    Executing,
    Done,
}

// ---- past runs: the journal of `flexteam run` -------------------------------------------

/// One run of `flexteam run`, as `GET /api/runs` lists it (`flexteam_journal::RunSummary`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RunInfo.ts")]
pub struct RunInfo {
    /// The run's id in its journal, for `GET /api/runs/{id}`; never reused.
    pub id: i64,
    /// The name of the task model in force (the last one reloaded, if any).
    pub task: String,
    /// The task version: a hash of its XML text.
    pub task_digest: String,
    pub cell: String,
    /// The robots of the team, in the order the run was started with.
    pub robots: Vec<String>,
    pub strategy: String,
    pub status: RunStatus,
    /// Wall-clock start and end, milliseconds since the Unix epoch; no end while running
    /// (or when its coordinator crashed and the run was never resumed).
    pub started_unix_ms: i64,
    pub ended_unix_ms: Option<i64>,
    /// Events recorded, the journal's own included.
    pub events: u64,
    pub ops_done: u64,
    pub ops_total: u64,
    /// How many times a coordinator continued it (`flexteam run --resume`).
    pub resumes: u32,
    /// For a run that never finished and was then given up (status `failed`): the id of the
    /// run of its cell that began afresh instead of resuming it.
    pub abandoned_by: Option<i64>,
}

/// Where a run stands (`flexteam_journal::RunStatus`); a `running` run whose coordinator
/// crashed is continued by `flexteam run --resume`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "RunStatus.ts")]
pub enum RunStatus {
    Running,
    Completed,
    Stopped,
    Failed,
}

/// `GET /api/runs/{id}`: a run with everything the studio shows of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RunDetail.ts")]
pub struct RunDetail {
    pub run: RunInfo,
    /// The task model's XML the run was begun (or last reloaded) with.
    pub task_xml: String,
    /// Every operation's last recorded state, in the model's order.
    pub ops: Vec<RunOp>,
    /// Every recorded event, in order.
    pub events: Vec<RunEventView>,
    /// A virtual cell's physical trace, in the simulator's trace format; empty for a real cell.
    pub trace: Vec<TraceEvent>,
    /// The workcell to draw the trace in; `null` without a trace, or when the task model no
    /// longer loads (`problems` says why).
    pub cell: Option<CellView>,
    /// The agents of the trace: the run's robots, then the people the trace names.
    pub agents: Vec<AgentView>,
    /// Task operations per agent, from the trace.
    pub gantt: Vec<GanttBar>,
    /// Failed dispatches (from the trace) and operations given up (from the events).
    pub faults: Vec<Fault>,
    /// Trace lines that could not be read, and why the trace cannot be drawn, in words.
    pub problems: Vec<String>,
}

/// An operation of a run as its coordinator last recorded it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RunOp.ts")]
pub struct RunOp {
    pub op: String,
    pub state: RunOpState,
    /// The agent it is with, if any.
    pub by: Option<String>,
    /// Run time of its last change, seconds.
    pub t_s: f64,
}

/// An operation's state as the journal records it (`flexteam_journal::OpState`):
/// `in_progress` is with another agent and not yet seen executing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "RunOpState.ts")]
pub enum RunOpState {
    Waiting,
    Candidate,
    InProgress,
    Executing,
    Done,
}

/// One event of a real run: recorded in the journal, or streamed by `flexteam run --monitor`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "RunEventView.ts")]
pub struct RunEventView {
    /// 1, 2, 3, .. within the run.
    pub seq: u64,
    /// Run time, seconds.
    pub t: f64,
    /// The robot it is about; `null` for the journal's own events (a resume, a reload).
    pub robot: Option<String>,
    /// `started`, `sensed`, `dispatched`, `yielded`, `executed`, `failed`, `completed`,
    /// `deferred`, `retried`, `gave_up`, `lost`, `paused`, `resumed`, `reloaded`,
    /// `finished` or `stopped`.
    pub kind: String,
    /// The operation it concerns, if any.
    pub op: Option<String>,
    /// What happened, in words (without the robot's name).
    pub text: String,
}

// ---- errors ---------------------------------------------------------------------------

/// The body of every error response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "ErrorBody.ts")]
pub struct ErrorBody {
    pub error: ErrorDetail,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, TS, ToSchema)]
#[ts(export_to = "ErrorDetail.ts")]
pub struct ErrorDetail {
    pub code: ErrorCode,
    /// For the user: what went wrong and what to do.
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, TS, ToSchema)]
#[serde(rename_all = "snake_case")]
#[ts(export_to = "ErrorCode.ts")]
pub enum ErrorCode {
    NotFound,
    BadRequest,
    OutsideWorkspace,
    Conflict,
    /// A save based on a version of the file that is no longer the one on disk: another
    /// tab or program saved it in between (409, like `conflict`).
    ChangedOnDisk,
    InvalidModel,
    TooLarge,
    Unauthorized,
    Internal,
}
