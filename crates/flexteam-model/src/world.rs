//! The true state of the cell: stacks per position, stamps, objects in hands; for the simulator, the oracle and trace checking.
//!
//! Pure data, no IO. Everything is addressed by id at the surface and by index inside,
//! so that a 10,000-operation model updates in constant time per effect. Effects are
//! applied generically ([`Effect`]), never by template name, so a new template needs no
//! change here.

use crate::model::{Condition, Task};
use crate::template::{Effect, Mark, Registry};
use std::collections::HashMap;
use std::sync::Arc;

/// Who holds an object: the caller's own agent number (the simulator numbers robots and
/// humans; the goal computation uses 0).
pub type Holder = usize;

/// Why an effect cannot happen in the current state. These are outcomes a simulated
/// agent meets (a human was quicker), not programming errors, hence not an error type.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// Nothing lies at the position.
    NothingThere { position: String },
    /// The object on top is not of the type the effect needs.
    WrongObject { position: String, found: String },
    /// The holder already holds something.
    HandFull,
    /// A put by a holder that holds nothing.
    NothingHeld,
    /// The object already carries the mark the effect would leave.
    AlreadyMarked { position: String },
    /// The effect names a position or object the task does not have.
    Unknown(String),
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Refusal::NothingThere { .. } => write!(f, "nothing to grasp"),
            Refusal::WrongObject { found, .. } => write!(f, "wrong object ({found}) on top"),
            Refusal::HandFull => write!(f, "hand already full"),
            Refusal::NothingHeld => write!(f, "nothing in hand to put down"),
            Refusal::AlreadyMarked { .. } => write!(f, "already stamped"),
            Refusal::Unknown(id) => write!(f, "unknown position or object `{id}`"),
        }
    }
}

/// What an applied effect did, for the trace.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Applied {
    /// The object actually handled (for a take: the one on top, of the right type).
    pub object: String,
    pub position: String,
}

#[derive(Debug)]
struct Index {
    positions: Vec<String>,
    position: HashMap<String, usize>,
    objects: Vec<String>,
    object: HashMap<String, usize>,
    /// Type id per object.
    types: Vec<String>,
}

/// The true world: what lies where, what is stamped, who holds what.
#[derive(Debug, Clone)]
pub struct World {
    index: Arc<Index>,
    /// Per position, object indices bottom first.
    stacks: Vec<Vec<usize>>,
    stamped: Vec<bool>,
    held: Vec<Option<Holder>>,
    /// The same as `held` by holder: few agents, so a short list beats a map.
    hands: Vec<(Holder, usize)>,
}

impl PartialEq for World {
    /// Equal states of the same task (the index is derived from the task).
    fn eq(&self, other: &Self) -> bool {
        self.index.positions == other.index.positions
            && self.index.objects == other.index.objects
            && self.stacks == other.stacks
            && self.stamped == other.stamped
            && self.held == other.held
    }
}

impl World {
    /// The task's initial state: every object at its `at`, stacked in file order, none stamped.
    pub fn initial(task: &Task) -> World {
        let positions: Vec<String> = task.positions.iter().map(|p| p.id.clone()).collect();
        let objects: Vec<String> = task.objects.iter().map(|o| o.id.clone()).collect();
        let mut position = HashMap::with_capacity(positions.len());
        for (i, p) in positions.iter().enumerate() {
            position.entry(p.clone()).or_insert(i);
        }
        let mut object = HashMap::with_capacity(objects.len());
        for (i, o) in objects.iter().enumerate() {
            object.entry(o.clone()).or_insert(i);
        }
        let mut stacks = vec![Vec::new(); positions.len()];
        for (i, o) in task.objects.iter().enumerate() {
            if let Some(&p) = position.get(&o.at) {
                stacks[p].push(i);
            }
        }
        World {
            stamped: vec![false; objects.len()],
            held: vec![None; objects.len()],
            hands: Vec::new(),
            index: Arc::new(Index {
                types: task.objects.iter().map(|o| o.object_type.clone()).collect(),
                positions,
                position,
                objects,
                object,
            }),
            stacks,
        }
    }

    /// The state every correct execution ends in: all operations applied in `order`
    /// (a topological order, e.g. [`crate::ValidModel::order`]).
    pub fn goal(task: &Task, registry: &Registry, order: &[usize]) -> Result<World, Refusal> {
        let mut world = World::initial(task);
        for &i in order {
            let Some(op) = task.operations.get(i) else {
                continue;
            };
            let Some(template) = registry.get(&op.template) else {
                return Err(Refusal::Unknown(op.template.clone()));
            };
            for effect in template.effects(op) {
                world.apply(&effect, 0)?;
            }
        }
        Ok(world)
    }

    /// Applies one effect for `holder`, or says why it cannot happen (leaving the state as it was).
    ///
    /// A take picks whatever lies on top if it has the named object's type: the camera and
    /// the gripper can tell types apart, not two bottles. A put puts down what the holder
    /// holds, which is the object its take found.
    pub fn apply(&mut self, effect: &Effect<'_>, holder: Holder) -> Result<Applied, Refusal> {
        match *effect {
            Effect::Take { object, from } => {
                let p = self.pos(from)?;
                let want = self.obj(object)?;
                if self.holding_index(holder).is_some() {
                    return Err(Refusal::HandFull);
                }
                let top = self.top_of(p, from)?;
                if self.index.types[top] != self.index.types[want] {
                    return Err(Refusal::WrongObject {
                        position: from.to_string(),
                        found: self.index.types[top].clone(),
                    });
                }
                self.stacks[p].pop();
                self.held[top] = Some(holder);
                self.hands.push((holder, top));
                Ok(Applied {
                    object: self.index.objects[top].clone(),
                    position: from.to_string(),
                })
            }
            Effect::Put { object, to } => {
                let p = self.pos(to)?;
                self.obj(object)?;
                let Some(held) = self.holding_index(holder) else {
                    return Err(Refusal::NothingHeld);
                };
                self.release(holder, held);
                self.stacks[p].push(held);
                Ok(Applied {
                    object: self.index.objects[held].clone(),
                    position: to.to_string(),
                })
            }
            Effect::Process { object, at, mark } => {
                let p = self.pos(at)?;
                let want = self.obj(object)?;
                let top = self.top_of(p, at)?;
                if self.index.types[top] != self.index.types[want] {
                    return Err(Refusal::WrongObject {
                        position: at.to_string(),
                        found: self.index.types[top].clone(),
                    });
                }
                if let Some(Mark::Stamped) = mark {
                    if self.stamped[top] {
                        return Err(Refusal::AlreadyMarked {
                            position: at.to_string(),
                        });
                    }
                    self.stamped[top] = true;
                }
                Ok(Applied {
                    object: self.index.objects[top].clone(),
                    position: at.to_string(),
                })
            }
        }
    }

    /// Puts whatever `holder` holds back on top at `position` (an agent giving up an operation).
    pub fn put_back(&mut self, holder: Holder, position: &str) -> Result<Applied, Refusal> {
        let p = self.pos(position)?;
        let Some(held) = self.holding_index(holder) else {
            return Err(Refusal::NothingHeld);
        };
        self.release(holder, held);
        self.stacks[p].push(held);
        Ok(Applied {
            object: self.index.objects[held].clone(),
            position: position.to_string(),
        })
    }

    /// Whether a condition holds now: what a perfect camera would say.
    pub fn holds(&self, condition: &Condition) -> bool {
        let Some(&p) = self.index.position.get(condition.position()) else {
            return false;
        };
        let top = self.stacks[p].last().copied();
        match condition {
            Condition::ObjectAt { object_type, .. } => {
                top.is_some_and(|o| &self.index.types[o] == object_type)
            }
            Condition::Empty { .. } => top.is_none(),
            Condition::Stamped { .. } => top.is_some_and(|o| self.stamped[o]),
            Condition::NotStamped { .. } => top.is_some_and(|o| !self.stamped[o]),
        }
    }

    /// The objects at a position, bottom first (empty for an unknown position).
    pub fn stack(&self, position: &str) -> impl Iterator<Item = &str> + '_ {
        let stack = self
            .index
            .position
            .get(position)
            .map(|&p| self.stacks[p].as_slice())
            .unwrap_or(&[]);
        stack.iter().map(|&o| self.index.objects[o].as_str())
    }

    /// The stack at position number `p` (the task's file order), bottom first, as
    /// `(object id, type id, stamped)`: what the renderer draws.
    pub fn stack_at(&self, p: usize) -> impl Iterator<Item = (&str, &str, bool)> + '_ {
        self.stacks
            .get(p)
            .map(Vec::as_slice)
            .unwrap_or(&[])
            .iter()
            .map(|&o| {
                (
                    self.index.objects[o].as_str(),
                    self.index.types[o].as_str(),
                    self.stamped[o],
                )
            })
    }

    /// The id of the object on top at a position.
    pub fn top(&self, position: &str) -> Option<&str> {
        let p = *self.index.position.get(position)?;
        self.stacks[p]
            .last()
            .map(|&o| self.index.objects[o].as_str())
    }

    pub fn is_stamped(&self, object: &str) -> bool {
        self.index
            .object
            .get(object)
            .is_some_and(|&o| self.stamped[o])
    }

    /// Who holds an object, if anyone.
    pub fn held_by(&self, object: &str) -> Option<Holder> {
        self.index.object.get(object).and_then(|&o| self.held[o])
    }

    /// What a holder holds, if anything.
    pub fn holding(&self, holder: Holder) -> Option<&str> {
        self.holding_index(holder)
            .map(|o| self.index.objects[o].as_str())
    }

    /// The position number (file order) of a position id.
    pub fn position_index(&self, position: &str) -> Option<usize> {
        self.index.position.get(position).copied()
    }

    fn holding_index(&self, holder: Holder) -> Option<usize> {
        self.hands
            .iter()
            .find(|(h, _)| *h == holder)
            .map(|&(_, o)| o)
    }

    fn release(&mut self, holder: Holder, object: usize) {
        self.held[object] = None;
        self.hands.retain(|&(h, _)| h != holder);
    }

    fn pos(&self, id: &str) -> Result<usize, Refusal> {
        self.index
            .position
            .get(id)
            .copied()
            .ok_or_else(|| Refusal::Unknown(id.to_string()))
    }

    fn obj(&self, id: &str) -> Result<usize, Refusal> {
        self.index
            .object
            .get(id)
            .copied()
            .ok_or_else(|| Refusal::Unknown(id.to_string()))
    }

    fn top_of(&self, p: usize, id: &str) -> Result<usize, Refusal> {
        self.stacks[p]
            .last()
            .copied()
            .ok_or_else(|| Refusal::NothingThere {
                position: id.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn palletizing() -> (crate::ValidModel, Registry) {
        let registry = Registry::default();
        let xml = crate::write::to_xml(&crate::generate::palletizing(2, true));
        let model = crate::load(&xml, &registry).expect("generated model is valid");
        (model, registry)
    }

    fn cond(c: &str, p: &str, t: &str) -> Condition {
        match c {
            "at" => Condition::ObjectAt {
                position: p.into(),
                object_type: t.into(),
            },
            "empty" => Condition::Empty { position: p.into() },
            "stamped" => Condition::Stamped { position: p.into() },
            _ => Condition::NotStamped { position: p.into() },
        }
    }

    #[test]
    fn initial_state_and_conditions() {
        let (model, _) = palletizing();
        let w = World::initial(&model.task);
        assert_eq!(w.top("bottle-in-1"), Some("bottle-1"));
        assert!(w.holds(&cond("at", "bottle-in-1", "bottle")));
        assert!(!w.holds(&cond("at", "bottle-in-1", "lid")));
        assert!(w.holds(&cond("empty", "pallet-1", "")));
        assert!(w.holds(&cond("not", "bottle-in-1", "")));
        assert!(!w.holds(&cond("stamped", "bottle-in-1", "")));
        assert!(!w.holds(&cond("not", "pallet-1", "")));
        assert!(!w.holds(&cond("empty", "nowhere", "")));
    }

    #[test]
    fn goal_satisfies_every_postcondition_at_the_end() {
        let (model, registry) = palletizing();
        let g = World::goal(&model.task, &registry, &model.order).expect("valid model plays");
        assert_eq!(
            g.stack("pallet-1").collect::<Vec<_>>(),
            vec!["bottle-1", "lid-1"]
        );
        assert!(g.is_stamped("lid-1"));
        assert!(g.holds(&cond("stamped", "pallet-2", "")));
        assert!(g.holds(&cond("empty", "lid-in-2", "")));
    }

    #[test]
    fn races_are_refused_and_leave_the_state_alone() {
        let (model, _) = palletizing();
        let mut w = World::initial(&model.task);
        let take = Effect::Take {
            object: "bottle-1",
            from: "bottle-in-1",
        };
        let got = w.apply(&take, 7).expect("bottle is there");
        assert_eq!(got.object, "bottle-1");
        assert_eq!(w.held_by("bottle-1"), Some(7));
        let before = w.clone();
        assert_eq!(
            w.apply(&take, 8),
            Err(Refusal::NothingThere {
                position: "bottle-in-1".into()
            })
        );
        let lid = Effect::Take {
            object: "bottle-2",
            from: "lid-in-1",
        };
        assert!(matches!(w.apply(&lid, 8), Err(Refusal::WrongObject { .. })));
        assert!(matches!(
            w.apply(
                &Effect::Take {
                    object: "bottle-2",
                    from: "bottle-in-2"
                },
                7
            ),
            Err(Refusal::HandFull)
        ));
        assert_eq!(w, before);
        let put = Effect::Put {
            object: "bottle-1",
            to: "pallet-1",
        };
        assert_eq!(w.apply(&put, 8), Err(Refusal::NothingHeld));
        w.apply(&put, 7).expect("holder 7 holds it");
        assert_eq!(w.top("pallet-1"), Some("bottle-1"));
        let stamp = Effect::Process {
            object: "bottle-1",
            at: "pallet-1",
            mark: Some(Mark::Stamped),
        };
        w.apply(&stamp, 1).expect("stamps");
        assert!(w.holds(&cond("stamped", "pallet-1", "")));
        assert!(matches!(
            w.apply(&stamp, 1),
            Err(Refusal::AlreadyMarked { .. })
        ));
    }
}
