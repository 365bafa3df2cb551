//! The task model's types: workcell, object types, objects, operations and precedence edges.

use crate::span::Span;

/// The only file format this version reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// Where an element and its attributes were written; metadata that never takes part in equality.
#[derive(Clone, Debug, Default)]
pub struct Loc {
    /// The element's start tag (that is what a diagnostic underlines).
    pub span: Span,
    /// The whole element, from its start tag to its end tag.
    pub full: Span,
    /// Each attribute's value, by attribute name.
    pub attrs: Vec<(String, Span)>,
}

impl PartialEq for Loc {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl Loc {
    /// The span of an attribute's value, or of the element when the attribute is absent.
    pub fn attr(&self, name: &str) -> Span {
        self.attrs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| *s)
            .unwrap_or(self.span)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Task {
    pub name: String,
    pub format: u32,
    pub description: Option<String>,
    pub robots: Vec<Robot>,
    pub positions: Vec<Position>,
    pub object_types: Vec<ObjectType>,
    pub objects: Vec<Object>,
    pub operations: Vec<Operation>,
    pub edges: Vec<Edge>,
    pub loc: Loc,
    /// Where `<operations>` was written: `conditions` indents new blocks to match it.
    pub operations_loc: Loc,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub id: String,
    pub x: f64,
    pub y: f64,
    /// Metres from the base; `None` means reach is not limited.
    pub reach: Option<f64>,
    pub loc: Loc,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Position {
    pub id: String,
    pub x: f64,
    pub y: f64,
    /// Height of the surface the position lies on; the table when absent.
    pub z: Option<f64>,
    pub loc: Loc,
}

/// An sRGB colour as written `#rrggbb`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub [u8; 3]);

impl Rgb {
    pub fn parse(s: &str) -> Option<Rgb> {
        let hex = s.strip_prefix('#')?;
        if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return None;
        }
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
        Some(Rgb([byte(0)?, byte(2)?, byte(4)?]))
    }

    pub fn to_hex(self) -> String {
        let [r, g, b] = self.0;
        format!("#{r:02x}{g:02x}{b:02x}")
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct ObjectType {
    pub id: String,
    pub color: Rgb,
    /// Edge of the object's top face, metres.
    pub size: f64,
    pub loc: Loc,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub id: String,
    pub object_type: String,
    /// Initial position. Objects sharing a position form a stack, the first written at the bottom.
    pub at: String,
    pub loc: Loc,
}

/// A template parameter of an operation, e.g. `from="lid-in-1"`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub value: String,
}

/// The longest an operation's duration hint may be, seconds (about 11 days): the longest a
/// simulated run may last.
pub const MAX_DURATION_S: f64 = 1e6;

#[derive(Clone, Debug, PartialEq)]
pub struct Operation {
    pub id: String,
    pub template: String,
    /// In the order written, so that writing the model back keeps attribute order.
    pub params: Vec<Param>,
    /// `robot-duration-s`: how long a robot takes to execute it (seconds), e.g. a task time
    /// from an assembly-line-balancing data set. Replaces the distance-based timing.
    pub robot_duration_s: Option<f64>,
    /// `human-duration-s`: the same for a human (before pace and spread).
    pub human_duration_s: Option<f64>,
    /// `capability`: the paper's capability index, how much the robot should prefer this
    /// operation over leaving it to the humans. `None` is neutral.
    pub capability: Option<Capability>,
    pub pre: Option<ConditionBlock>,
    pub post: Option<ConditionBlock>,
    pub loc: Loc,
}

impl Operation {
    pub fn param(&self, name: &str) -> Option<&str> {
        self.params
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.value.as_str())
    }
}

/// The capability hint of an operation, as written.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Capability {
    /// `robot-preferred`: a task for the robot (high automation potential).
    RobotPreferred,
    /// `human-preferred`: leave it to the people when they are there.
    HumanPreferred,
    /// A weight from 0 to 10: 1 is neutral, above prefers the robot, below the humans,
    /// 0 means the robot never executes it (it still watches it being done).
    Weight(f64),
}

impl Capability {
    pub const MAX_WEIGHT: f64 = 10.0;

    pub fn parse(s: &str) -> Option<Capability> {
        match s.trim() {
            "robot-preferred" => Some(Capability::RobotPreferred),
            "human-preferred" => Some(Capability::HumanPreferred),
            t => t
                .parse::<f64>()
                .ok()
                .filter(|w| w.is_finite() && (0.0..=Self::MAX_WEIGHT).contains(w))
                .map(Capability::Weight),
        }
    }

    /// The weight the strategies use: robot-preferred is 2, human-preferred 0.5.
    pub fn weight(self) -> f64 {
        match self {
            Capability::RobotPreferred => 2.0,
            Capability::HumanPreferred => 0.5,
            Capability::Weight(w) => w,
        }
    }
}

/// The `<pre>` or `<post>` of an operation as written in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct ConditionBlock {
    pub conditions: Vec<Condition>,
    /// `override="true"`: the author's conditions replace the generated ones.
    pub overridden: bool,
    pub loc: Loc,
    /// One per condition, where its element and attributes were written.
    pub condition_locs: Vec<Loc>,
}

/// What a camera looking down at a position can tell: the top of the stack there.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Condition {
    /// The topmost object at the position is of this type.
    ObjectAt {
        position: String,
        object_type: String,
    },
    /// Nothing lies at the position.
    Empty { position: String },
    /// The topmost object at the position carries a stamp.
    Stamped { position: String },
    /// The topmost object at the position carries no stamp.
    NotStamped { position: String },
}

impl Condition {
    pub fn position(&self) -> &str {
        match self {
            Condition::ObjectAt { position, .. }
            | Condition::Empty { position }
            | Condition::Stamped { position }
            | Condition::NotStamped { position } => position,
        }
    }

    /// The element name used in the file.
    pub fn element(&self) -> &'static str {
        match self {
            Condition::ObjectAt { .. } => "object-at",
            Condition::Empty { .. } => "empty",
            Condition::Stamped { .. } => "stamped",
            Condition::NotStamped { .. } => "not-stamped",
        }
    }
}

impl std::fmt::Display for Condition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Condition::ObjectAt {
                position,
                object_type,
            } => write!(f, "a {object_type} on top at {position}"),
            Condition::Empty { position } => write!(f, "nothing at {position}"),
            Condition::Stamped { position } => write!(f, "a stamped object at {position}"),
            Condition::NotStamped { position } => write!(f, "an unstamped object at {position}"),
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Edge {
    pub from: String,
    pub to: String,
    pub loc: Loc,
}

impl Task {
    pub fn new(name: impl Into<String>) -> Self {
        Task {
            name: name.into(),
            format: FORMAT_VERSION,
            description: None,
            robots: Vec::new(),
            positions: Vec::new(),
            object_types: Vec::new(),
            objects: Vec::new(),
            operations: Vec::new(),
            edges: Vec::new(),
            loc: Loc::default(),
            operations_loc: Loc::default(),
        }
    }

    pub fn position(&self, id: &str) -> Option<&Position> {
        self.positions.iter().find(|p| p.id == id)
    }

    pub fn object(&self, id: &str) -> Option<&Object> {
        self.objects.iter().find(|o| o.id == id)
    }

    pub fn object_type(&self, id: &str) -> Option<&ObjectType> {
        self.object_types.iter().find(|t| t.id == id)
    }

    pub fn operation(&self, id: &str) -> Option<&Operation> {
        self.operations.iter().find(|o| o.id == id)
    }
}

/// XPaths that name model elements in diagnostics, so the studio can find the node or field.
pub mod path {
    pub fn task() -> String {
        "/task".to_string()
    }
    pub fn robot(id: &str) -> String {
        format!("/task/workcell/robot[@id='{id}']")
    }
    pub fn position(id: &str) -> String {
        format!("/task/workcell/position[@id='{id}']")
    }
    pub fn object_type(id: &str) -> String {
        format!("/task/object-types/object-type[@id='{id}']")
    }
    pub fn object(id: &str) -> String {
        format!("/task/objects/object[@id='{id}']")
    }
    pub fn operation(id: &str) -> String {
        format!("/task/operations/operation[@id='{id}']")
    }
    pub fn edge(from: &str, to: &str) -> String {
        format!("/task/precedence/edge[@from='{from}'][@to='{to}']")
    }
    pub fn attr(element: &str, attr: &str) -> String {
        format!("{element}/@{attr}")
    }
}
