//! The simulated cell prepared once per task and shared by every run: the plan, the effects, the palette and spatial indices.

use crate::{Scenario, SimError};
use flexteam_engine::{Plan, Point};
use flexteam_model::template::{Effect, Mark};
use flexteam_model::{Registry, Task, ValidModel};
use flexteam_perception as perception;
use std::collections::HashMap;
use std::sync::Arc;

/// Distance within which a working hand shows in images of other positions (simulation.md).
pub const HAND_OCCLUDES_M: f64 = 0.08;
/// Distance from a working hand within which the robot's time counts as near a person
/// (`near_human_s`).
pub const NEAR_HUMAN_M: f64 = 0.15;
/// Grid cell of the position index: about the image's half-width, so a view touches few cells.
const GRID_M: f64 = 0.1;
/// The most robots times operations a run may have: every robot's coordinator keeps its
/// own view of every operation, some 1.5 KB each, and 1,000 robots on 10,000 operations
/// grew past 12 GB before anything was said (100 on 10,000 took 1.7 GB).
pub const MAX_ROBOT_OPERATIONS: usize = 2_000_000;

/// An owned [`Effect`], so that the cell needs no borrow of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct OwnedEffect {
    pub kind: EffectKind,
    pub object: String,
    pub position: String,
    /// Index of `position` in the task's positions.
    pub at: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EffectKind {
    Take,
    Put,
    Process(Option<Mark>),
}

impl OwnedEffect {
    pub fn effect(&self) -> Effect<'_> {
        match self.kind {
            EffectKind::Take => Effect::Take {
                object: &self.object,
                from: &self.position,
            },
            EffectKind::Put => Effect::Put {
                object: &self.object,
                to: &self.position,
            },
            EffectKind::Process(mark) => Effect::Process {
                object: &self.object,
                at: &self.position,
                mark,
            },
        }
    }
}

/// Everything about a task that does not change during a run.
#[derive(Debug)]
pub struct Cell {
    pub task: Task,
    pub plan: Arc<Plan>,
    pub effects: Vec<Vec<OwnedEffect>>,
    pub palette: perception::Palette,
    pub calibration: perception::Calibration,
    pub camera: flexteam_render::CameraModel,
    /// Per position (file order): its point.
    pub points: Vec<Point>,
    /// Per position: the other positions within [`HAND_OCCLUDES_M`].
    pub neighbours: Vec<Vec<usize>>,
    /// Per position: the operations whose conditions mention it.
    pub ops_at: Vec<Vec<usize>>,
    /// Per object type id: colour and face size.
    pub looks: HashMap<String, ([u8; 3], f64)>,
    grid: HashMap<(i64, i64), Vec<usize>>,
}

fn cell_of(p: Point) -> (i64, i64) {
    ((p.x / GRID_M).floor() as i64, (p.y / GRID_M).floor() as i64)
}

impl Cell {
    /// The object-type colours the simulated camera may take for another colour (a type,
    /// the table, skin or a stamp), worded for the person who chose them, from the palette
    /// the runs use. The run would then stall with nothing to say why: a lid as red as the
    /// bottles, or as grey as the table, is never seen where it is. Empty when every colour
    /// is clear of the others.
    pub fn colour_warnings(&self) -> Vec<String> {
        self.palette
            .confusions(&perception::Appearance::default())
            .into_iter()
            .map(|c| {
                let other = match c.a.as_str() {
                    "table" => "the grey table".to_string(),
                    "skin" => "a person's hand".to_string(),
                    "stamp" => "a stamp's ink".to_string(),
                    t => format!("object type `{t}`"),
                };
                format!(
                    "the camera may take object type `{}` for {other}: their colours differ by {:.0} (CIELAB ΔE), and perception needs {:.0}; give `{}` a clearly different colour in <object-types>",
                    c.b,
                    c.delta_e,
                    perception::MATCH_THRESHOLD,
                    c.b
                )
            })
            .collect()
    }

    /// What a run of this cell refuses in a scenario before it starts: too many robots for
    /// the task's size ([`MAX_ROBOT_OPERATIONS`]), the scenario's own
    /// rules, and a person who prefers what the task does not have.
    pub fn check_scenario(&self, scenario: &Scenario) -> Result<(), SimError> {
        scenario.validate()?;
        let ops = self.plan.ops.len();
        if ops > MAX_ROBOT_OPERATIONS && !scenario.robots.is_empty() {
            return Err(SimError::Scenario(format!(
                "a task of {ops} operations is too large for a robot: a run may have at most {MAX_ROBOT_OPERATIONS} robots times operations; split the task"
            )));
        }
        if scenario.robots.len().saturating_mul(ops) > MAX_ROBOT_OPERATIONS {
            return Err(SimError::Scenario(format!(
                "{} robots on a task of {ops} operations is too large a run: each robot's coordinator keeps its own view of every operation, and a run may have at most {MAX_ROBOT_OPERATIONS} robots times operations (about 3 GB); use at most {} robots for this task",
                scenario.robots.len(),
                MAX_ROBOT_OPERATIONS / ops.max(1)
            )));
        }
        let types: Vec<&str> = self
            .task
            .object_types
            .iter()
            .map(|t| t.id.as_str())
            .collect();
        let mut templates: Vec<&str> = self.plan.ops.iter().map(|o| o.template.as_str()).collect();
        templates.sort_unstable();
        templates.dedup();
        let quoted = |v: &[&str]| {
            v.iter()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        for h in &scenario.humans {
            if let Some(p) = h
                .prefers
                .iter()
                .find(|p| !types.contains(&p.as_str()) && !templates.contains(&p.as_str()))
            {
                return Err(SimError::Scenario(format!(
                    "[[human]] `{}` prefers `{p}`, which is neither an object type nor a template of task `{}`; give an object type ({}) or a template ({})",
                    h.id,
                    self.task.name,
                    quoted(&types),
                    quoted(&templates)
                )));
            }
        }
        Ok(())
    }

    pub fn new(model: &ValidModel, registry: &Registry) -> Result<Cell, SimError> {
        let plan = Arc::new(Plan::new(model, registry)?);
        let task = model.task.clone();
        let index: HashMap<&str, usize> = model
            .task
            .positions
            .iter()
            .enumerate()
            .map(|(i, p)| (p.id.as_str(), i))
            .collect();
        let mut effects = Vec::with_capacity(task.operations.len());
        for op in &model.task.operations {
            // Longer than any run may last: the clock would saturate (`completed in
            // 18446744073709552.0 s` for hints of 1e20 s) or the run crawl for minutes.
            for (name, hint) in [
                ("robot-duration-s", op.robot_duration_s),
                ("human-duration-s", op.human_duration_s),
            ] {
                if let Some(d) = hint.filter(|&d| d > crate::scenario::MAX_RUN_S) {
                    return Err(SimError::Model(format!(
                        "operation `{}` has {name} = {d:e} s, longer than the {:e} s (about 11 days) a simulated run may last; give it a shorter time (with `flexteam import`, a smaller --time-unit-s)",
                        op.id,
                        crate::scenario::MAX_RUN_S
                    )));
                }
            }
            let template = registry
                .get(&op.template)
                .ok_or_else(|| SimError::Model(format!("unknown template `{}`", op.template)))?;
            let mut list = Vec::new();
            for e in template.effects(op) {
                let at = *index.get(e.position()).ok_or_else(|| {
                    SimError::Model(format!("unknown position `{}`", e.position()))
                })?;
                let kind = match e {
                    Effect::Take { .. } => EffectKind::Take,
                    Effect::Put { .. } => EffectKind::Put,
                    Effect::Process { mark, .. } => EffectKind::Process(mark),
                };
                list.push(OwnedEffect {
                    kind,
                    object: e.object().to_string(),
                    position: e.position().to_string(),
                    at,
                });
            }
            effects.push(list);
        }
        let palette = perception::Palette::new(
            task.object_types
                .iter()
                .map(|t| perception::ObjectType::new(t.id.clone(), t.color.0, t.size)),
        )
        .map_err(|e| SimError::Perception(e.to_string()))?;
        let points: Vec<Point> = task
            .positions
            .iter()
            .map(|p| Point::new(p.x, p.y))
            .collect();
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            grid.entry(cell_of(*p)).or_default().push(i);
        }
        let mut cell = Cell {
            neighbours: vec![Vec::new(); points.len()],
            ops_at: vec![Vec::new(); points.len()],
            looks: task
                .object_types
                .iter()
                .map(|t| (t.id.clone(), (t.color.0, t.size)))
                .collect(),
            task,
            plan,
            effects,
            palette,
            calibration: perception::Calibration::simulated(),
            camera: flexteam_render::CameraModel::simulated(),
            points,
            grid,
        };
        for i in 0..cell.points.len() {
            let p = cell.points[i];
            let near: Vec<usize> = cell
                .within(p, HAND_OCCLUDES_M, HAND_OCCLUDES_M)
                .filter(|&j| j != i && cell.points[j].distance(p) <= HAND_OCCLUDES_M)
                .collect();
            cell.neighbours[i] = near;
        }
        for (o, op) in cell.plan.ops.iter().enumerate() {
            for c in op.pre.iter().chain(&op.post) {
                if let Some(&p) = index.get(c.position())
                    && !cell.ops_at[p].contains(&o)
                {
                    cell.ops_at[p].push(o);
                }
            }
        }
        Ok(cell)
    }

    /// Positions whose point lies within `dx`, `dy` of `p` (a rectangle), in file order.
    pub fn within(&self, p: Point, dx: f64, dy: f64) -> impl Iterator<Item = usize> + '_ {
        let (x0, y0) = cell_of(Point::new(p.x - dx, p.y - dy));
        let (x1, y1) = cell_of(Point::new(p.x + dx, p.y + dy));
        let mut found: Vec<usize> = Vec::new();
        for gx in x0..=x1 {
            for gy in y0..=y1 {
                if let Some(list) = self.grid.get(&(gx, gy)) {
                    found.extend(list.iter().copied().filter(|&i| {
                        let q = self.points[i];
                        (q.x - p.x).abs() <= dx && (q.y - p.y).abs() <= dy
                    }));
                }
            }
        }
        found.sort_unstable();
        found.into_iter()
    }
}
