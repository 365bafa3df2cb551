//! The engine's view of a valid model: per operation its conditions, neighbours in the precedence graph and the places it works at.

use crate::EngineError;
pub use crate::evidence::Evidence;
use flexteam_model::graph::Precedence;
use flexteam_model::{Condition, Registry, ValidModel};
use std::collections::HashMap;

/// A point on the table, metres in the robot base frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }

    pub fn distance(self, other: Point) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// One operation as the coordination agent sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct OpInfo {
    pub id: String,
    pub template: String,
    /// The type of the object the operation works on, if it names one (for `prefers`).
    pub object_type: Option<String>,
    /// Effective conditions, in the order P evaluates them.
    pub pre: Vec<Condition>,
    pub post: Vec<Condition>,
    /// Successors and predecessors by operation index, ascending (file order).
    pub succ: Vec<usize>,
    pub pred: Vec<usize>,
    /// The positions the operation's effects touch, in effect order.
    pub places: Vec<String>,
    /// The paper's capability index hook: how much the robot should prefer this operation
    /// (1.0 neutral, higher: leave it to the robot, lower: leave it to the humans, 0: only
    /// the humans do it, [`OpInfo::for_people_only`]). Read by `memory`'s selection; from
    /// the operation's `capability` hint, else 1.0.
    pub capability: f64,
    /// How long a partner is expected to take (the model's duration hints, the larger of
    /// the two), seconds; `None` without hints.
    pub expected_s: Option<f64>,
    /// What seeing the postconditions fulfilled proves (see [`crate::evidence`]).
    pub evidence: Evidence,
}

impl OpInfo {
    /// Whether the model leaves this operation to the people (capability 0): a robot only
    /// watches it being done.
    pub fn for_people_only(&self) -> bool {
        self.capability <= 0.0
    }
}

/// An executable model: operations in file order, indices as operation ids.
#[derive(Debug, Clone)]
pub struct Plan {
    pub task: String,
    pub ops: Vec<OpInfo>,
    /// The states every position goes through in a correct execution (see
    /// [`crate::evidence::Expected`]).
    pub expected: crate::evidence::Expected,
    positions: HashMap<String, Point>,
    /// The height (`z`) of the positions that give one: a place 1 m above the table is out
    /// of an arm's reach that its plan view alone would put it in.
    heights: HashMap<String, f64>,
}

impl Plan {
    pub fn new(model: &ValidModel, registry: &Registry) -> Result<Plan, EngineError> {
        let task = &model.task;
        let graph = Precedence::new(task);
        if graph.topo_order().is_none() {
            return Err(EngineError::Model(
                "the precedence graph has a cycle".into(),
            ));
        }
        let types: HashMap<&str, &str> = task
            .objects
            .iter()
            .map(|o| (o.id.as_str(), o.object_type.as_str()))
            .collect();
        let mut ops = Vec::with_capacity(task.operations.len());
        for (i, op) in task.operations.iter().enumerate() {
            let template = registry.get(&op.template).ok_or_else(|| {
                EngineError::Model(format!(
                    "operation `{}` uses the unknown template `{}`",
                    op.id, op.template
                ))
            })?;
            let conditions = model.conditions.get(i).cloned().unwrap_or_default();
            let effects = template.effects(op);
            let mut places: Vec<String> = Vec::new();
            for e in &effects {
                if !places.iter().any(|p| p == e.position()) {
                    places.push(e.position().to_string());
                }
            }
            let object_type = effects
                .first()
                .and_then(|e| types.get(e.object()))
                .map(|t| t.to_string());
            let mut succ = graph.succ[i].clone();
            let mut pred = graph.pred[i].clone();
            succ.sort_unstable();
            pred.sort_unstable();
            ops.push(OpInfo {
                id: op.id.clone(),
                template: op.template.clone(),
                object_type,
                pre: conditions.pre,
                post: conditions.post,
                succ,
                pred,
                places,
                capability: op.capability.map_or(1.0, |c| c.weight()),
                expected_s: match (op.human_duration_s, op.robot_duration_s) {
                    (Some(h), Some(r)) => Some(h.max(r)),
                    (h, r) => h.or(r),
                },
                evidence: Evidence::default(),
            });
        }
        let (evidence, expected) = crate::evidence::analyse(model, registry);
        for (op, e) in ops.iter_mut().zip(evidence) {
            op.evidence = e;
        }
        Ok(Plan {
            expected,
            task: task.name.clone(),
            ops,
            positions: task
                .positions
                .iter()
                .map(|p| (p.id.clone(), Point::new(p.x, p.y)))
                .collect(),
            heights: task
                .positions
                .iter()
                .filter_map(|p| Some((p.id.clone(), p.z.filter(|z| *z != 0.0)?)))
                .collect(),
        })
    }

    /// Whether `robot` may execute operation `op`: it is not left to the people, and every
    /// place of it is in reach (what `memory` and `oracle` dispatch; `paper` asks only
    /// [`Plan::reaches_all`]).
    pub fn robot_may_do(&self, robot: &RobotSpec, op: usize) -> bool {
        !self.ops[op].for_people_only() && self.reaches_all(robot, op)
    }

    /// Whether `robot` can act at every place of operation `op` the plan knows, its height
    /// included (the camera, looking down, only needs the plan view: [`RobotSpec::reaches`]).
    pub fn reaches_all(&self, robot: &RobotSpec, op: usize) -> bool {
        self.ops[op].places.iter().all(|id| {
            let Some(p) = self.position(id) else {
                return true;
            };
            let Some(r) = robot.reach else {
                return true;
            };
            let z = self.heights.get(id).copied().unwrap_or(0.0);
            robot.base.distance(p).hypot(z) <= r + 1e-9
        })
    }

    pub fn len(&self) -> usize {
        self.ops.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Where a position lies.
    pub fn position(&self, id: &str) -> Option<Point> {
        self.positions.get(id).copied()
    }

    /// The operation index of an id.
    pub fn op_index(&self, id: &str) -> Option<usize> {
        self.ops.iter().position(|o| o.id == id)
    }

    /// Σ over operations of |pre| + |post|: the sensor operations `paper` needs without humans.
    pub fn condition_count(&self) -> usize {
        self.ops.iter().map(|o| o.pre.len() + o.post.len()).sum()
    }
}

/// A robot as the coordination agent needs to know it: where its base is and how far it reaches.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    pub id: String,
    pub base: Point,
    /// Metres from the base; `None` is unlimited.
    pub reach: Option<f64>,
}

impl RobotSpec {
    /// The robot of this id in the workcell, else its first robot, else one at the origin
    /// with unlimited reach (the spec's rule).
    pub fn from_task(task: &flexteam_model::Task, id: &str) -> RobotSpec {
        let robot = task
            .robots
            .iter()
            .find(|r| r.id == id)
            .or_else(|| task.robots.first());
        RobotSpec {
            id: id.to_string(),
            base: robot.map(|r| Point::new(r.x, r.y)).unwrap_or_default(),
            reach: robot.and_then(|r| r.reach),
        }
    }

    pub fn reaches(&self, p: Point) -> bool {
        self.reach.is_none_or(|r| self.base.distance(p) <= r + 1e-9)
    }

    /// The point the arm can bring the camera to that is closest to `p`: `p` itself within
    /// reach, else the point at full reach on the way to it (the image may still show `p`).
    pub fn camera_over(&self, p: Point) -> Point {
        match self.reach {
            Some(r) if !self.reaches(p) => {
                let d = self.base.distance(p);
                Point::new(
                    self.base.x + (p.x - self.base.x) * r / d,
                    self.base.y + (p.y - self.base.y) * r / d,
                )
            }
            _ => p,
        }
    }
}
