//! Operation templates, the format's extension point: parameters, effects on the world and conditions.
//!
//! Validation, condition generation, the simulator and the engine only see a template
//! through [`Template`]: its parameters, the [`Effect`]s an instance has on the stacks
//! at positions, and the conditions it generates. A new template (screw, inspect) is a
//! new implementation registered in a [`Registry`]; nothing else changes.

use crate::model::{Condition, Operation};
use std::collections::BTreeMap;
use std::sync::Arc;

/// What a template parameter refers to, so that references can be checked generically.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    Object,
    Position,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamSpec {
    pub name: &'static str,
    pub kind: ParamKind,
    pub help: &'static str,
}

/// A mark an operation leaves on the object it works on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mark {
    Stamped,
}

/// How an operation changes the stacks at positions, in the order it does it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Effect<'a> {
    /// Take `object` off the top of the stack at `from`.
    Take { object: &'a str, from: &'a str },
    /// Put `object` (held) on top of the stack at `to`.
    Put { object: &'a str, to: &'a str },
    /// Work on `object`, which must be on top at `at`, leaving it there (with a mark, if any).
    Process {
        object: &'a str,
        at: &'a str,
        mark: Option<Mark>,
    },
}

impl<'a> Effect<'a> {
    pub fn position(&self) -> &'a str {
        match *self {
            Effect::Take { from, .. } => from,
            Effect::Put { to, .. } => to,
            Effect::Process { at, .. } => at,
        }
    }

    pub fn object(&self) -> &'a str {
        match *self {
            Effect::Take { object, .. }
            | Effect::Put { object, .. }
            | Effect::Process { object, .. } => object,
        }
    }
}

/// What the model expects to lie on top of a position at the moment an operation runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expected<'a> {
    Empty,
    /// The object on top, by id and type.
    Object {
        id: &'a str,
        object_type: &'a str,
    },
}

/// The world as the model expects it right before one operation, as seen by a template.
pub trait ExpectedWorld {
    /// The top of the stack at a position.
    fn top(&self, position: &str) -> Expected<'_>;
    /// The type of an object, if the object exists.
    fn type_of(&self, object: &str) -> Option<&str>;
}

/// Generated pre- and postconditions of one operation instance.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Conditions {
    pub pre: Vec<Condition>,
    pub post: Vec<Condition>,
}

pub trait Template: Send + Sync + std::fmt::Debug {
    /// The name used in `template="..."`.
    fn name(&self) -> &'static str;
    /// A sentence for the studio's palette and the docs.
    fn description(&self) -> &'static str;
    /// All parameters are required.
    fn params(&self) -> &'static [ParamSpec];
    /// The effects of an instance. Called only on operations whose parameters are all present.
    fn effects<'a>(&self, op: &'a Operation) -> Vec<Effect<'a>>;
    /// The conditions of an instance given what the model expects before it runs.
    fn conditions(&self, op: &Operation, world: &dyn ExpectedWorld) -> Conditions;
}

/// `pick-and-place(object, from, to)`: move an object, possibly onto another one.
#[derive(Debug)]
pub struct PickAndPlace;

impl Template for PickAndPlace {
    fn name(&self) -> &'static str {
        "pick-and-place"
    }
    fn description(&self) -> &'static str {
        "Move an object from one position to another; it may land on top of another object."
    }
    fn params(&self) -> &'static [ParamSpec] {
        const P: &[ParamSpec] = &[
            ParamSpec {
                name: "object",
                kind: ParamKind::Object,
                help: "the object to move",
            },
            ParamSpec {
                name: "from",
                kind: ParamKind::Position,
                help: "where the object is picked",
            },
            ParamSpec {
                name: "to",
                kind: ParamKind::Position,
                help: "where the object is placed",
            },
        ];
        P
    }
    fn effects<'a>(&self, op: &'a Operation) -> Vec<Effect<'a>> {
        let object = op.param("object").unwrap_or_default();
        vec![
            Effect::Take {
                object,
                from: op.param("from").unwrap_or_default(),
            },
            Effect::Put {
                object,
                to: op.param("to").unwrap_or_default(),
            },
        ]
    }
    fn conditions(&self, op: &Operation, world: &dyn ExpectedWorld) -> Conditions {
        let from = op.param("from").unwrap_or_default().to_string();
        let to = op.param("to").unwrap_or_default().to_string();
        let ty = world
            .type_of(op.param("object").unwrap_or_default())
            .unwrap_or_default()
            .to_string();
        let at_target = match world.top(&to) {
            Expected::Empty => Condition::Empty {
                position: to.clone(),
            },
            Expected::Object { object_type, .. } => Condition::ObjectAt {
                position: to.clone(),
                object_type: object_type.to_string(),
            },
        };
        Conditions {
            pre: vec![
                Condition::ObjectAt {
                    position: from,
                    object_type: ty.clone(),
                },
                at_target,
            ],
            post: vec![Condition::ObjectAt {
                position: to,
                object_type: ty,
            }],
        }
    }
}

/// `stamp(object, at)`: stamp the top face of the object lying at a position.
#[derive(Debug)]
pub struct Stamp;

impl Template for Stamp {
    fn name(&self) -> &'static str {
        "stamp"
    }
    fn description(&self) -> &'static str {
        "Apply a stamp to the top face of the object lying at a position."
    }
    fn params(&self) -> &'static [ParamSpec] {
        const P: &[ParamSpec] = &[
            ParamSpec {
                name: "object",
                kind: ParamKind::Object,
                help: "the object to stamp",
            },
            ParamSpec {
                name: "at",
                kind: ParamKind::Position,
                help: "where the object lies, on top",
            },
        ];
        P
    }
    fn effects<'a>(&self, op: &'a Operation) -> Vec<Effect<'a>> {
        vec![Effect::Process {
            object: op.param("object").unwrap_or_default(),
            at: op.param("at").unwrap_or_default(),
            mark: Some(Mark::Stamped),
        }]
    }
    fn conditions(&self, op: &Operation, world: &dyn ExpectedWorld) -> Conditions {
        let at = op.param("at").unwrap_or_default().to_string();
        let ty = world
            .type_of(op.param("object").unwrap_or_default())
            .unwrap_or_default()
            .to_string();
        Conditions {
            pre: vec![
                Condition::ObjectAt {
                    position: at.clone(),
                    object_type: ty,
                },
                Condition::NotStamped {
                    position: at.clone(),
                },
            ],
            post: vec![Condition::Stamped { position: at }],
        }
    }
}

/// The templates a model may use, by name.
#[derive(Clone, Debug)]
pub struct Registry {
    templates: BTreeMap<&'static str, Arc<dyn Template>>,
}

impl Default for Registry {
    /// The built-in templates: `pick-and-place` and `stamp`.
    fn default() -> Self {
        let mut r = Registry::empty();
        r.register(Arc::new(PickAndPlace));
        r.register(Arc::new(Stamp));
        r
    }
}

impl Registry {
    pub fn empty() -> Self {
        Registry {
            templates: BTreeMap::new(),
        }
    }

    /// Adds a template, replacing one of the same name.
    pub fn register(&mut self, template: Arc<dyn Template>) {
        self.templates.insert(template.name(), template);
    }

    pub fn get(&self, name: &str) -> Option<&dyn Template> {
        self.templates.get(name).map(|t| t.as_ref())
    }

    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.templates.keys().copied()
    }

    pub fn iter(&self) -> impl Iterator<Item = &dyn Template> + '_ {
        self.templates.values().map(|t| t.as_ref())
    }
}
