//! The checker's own replay of the physical world: stacks at positions, stamps, hands.
//!
//! Written from the task model alone (objects stacked in file order at their `at`
//! position, the first written at the bottom) so that it shares no code with the
//! simulator it judges. Objects and positions are indexed once, so a replay of a
//! 10,000-operation trace costs a few hash look-ups per event.

use crate::Error;
use flexteam_model::Task;
use flexteam_model::model::Condition;
use flexteam_model::template::{Effect, Mark};
use std::collections::HashMap;

/// The true world state at one moment of a replay.
#[derive(Clone, Debug)]
pub struct World<'t> {
    task: &'t Task,
    positions: HashMap<&'t str, usize>,
    objects: HashMap<&'t str, usize>,
    /// Per position, bottom first.
    stacks: Vec<Vec<usize>>,
    stamped: Vec<bool>,
    /// Per object, the agent holding it.
    holder: Vec<Option<String>>,
    /// Per agent, the object in its hand (agents hold at most one object).
    held: HashMap<String, usize>,
}

/// Why a world change was impossible; the message says what the world held instead.
/// These are what a recorded run can show (a violation to report, at its line), not
/// failures of the checker, hence not an error type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Problem {
    UnknownObject,
    UnknownPosition,
    /// The agent already holds an object (named).
    HandFull(String),
    /// Another agent (named) holds the object.
    HeldByOther(String),
    /// The object is not on top there; what is there instead.
    NotOnTop(String),
    /// The agent does not hold the object; what it holds, if anything.
    NotHeld(Option<String>),
    /// Nothing lies at the position.
    NothingThere,
}

impl<'t> World<'t> {
    /// The task's initial state: every object at its `at` position, nothing stamped or held.
    pub fn initial(task: &'t Task) -> Self {
        let positions: HashMap<&str, usize> = task
            .positions
            .iter()
            .enumerate()
            .map(|(i, p)| (p.id.as_str(), i))
            .collect();
        let objects: HashMap<&str, usize> = task
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| (o.id.as_str(), i))
            .collect();
        let mut stacks = vec![Vec::new(); task.positions.len()];
        for (i, o) in task.objects.iter().enumerate() {
            if let Some(&p) = positions.get(o.at.as_str()) {
                stacks[p].push(i);
            }
        }
        World {
            task,
            positions,
            objects,
            stacks,
            stamped: vec![false; task.objects.len()],
            holder: vec![None; task.objects.len()],
            held: HashMap::new(),
        }
    }

    /// The goal state: the initial state with every operation's effects applied in `order`
    /// (a topological order of the precedence graph). `effects` is per operation, file order.
    pub fn goal(
        task: &'t Task,
        effects: &[Vec<Effect<'_>>],
        order: &[usize],
    ) -> Result<Self, Error> {
        const MODEL: &str = "(model)";
        let mut w = World::initial(task);
        for &i in order {
            let op = task.operations.get(i).map(|o| o.id.as_str()).unwrap_or("?");
            for e in effects.get(i).map(Vec::as_slice).unwrap_or_default() {
                let done = match *e {
                    Effect::Take { object, from } => w.take(MODEL, object, from),
                    Effect::Put { object, to } => w.put(MODEL, object, to),
                    Effect::Process { at, mark, .. } => w.process(at, mark).map(|_| ()),
                };
                done.map_err(|p| {
                    Error::new(
                        0,
                        format!(
                            "the model's own goal cannot be computed: operation {op} on {}: {}",
                            e.object(),
                            p.describe()
                        ),
                    )
                })?;
            }
        }
        Ok(w)
    }

    pub fn position_index(&self, id: &str) -> Option<usize> {
        self.positions.get(id).copied()
    }

    pub fn object_index(&self, id: &str) -> Option<usize> {
        self.objects.get(id).copied()
    }

    /// The object on top at a position, by id.
    pub fn top(&self, position: &str) -> Option<&'t str> {
        let p = self.position_index(position)?;
        let o = *self.stacks[p].last()?;
        Some(self.task.objects[o].id.as_str())
    }

    /// The stack at a position, bottom first, by id.
    pub fn stack(&self, position: &str) -> Vec<&'t str> {
        self.position_index(position)
            .map(|p| {
                self.stacks[p]
                    .iter()
                    .map(|&o| self.task.objects[o].id.as_str())
                    .collect()
            })
            .unwrap_or_default()
    }

    pub fn is_stamped(&self, object: &str) -> bool {
        self.object_index(object).is_some_and(|o| self.stamped[o])
    }

    /// The object an agent holds.
    pub fn held_by(&self, agent: &str) -> Option<&'t str> {
        self.held
            .get(agent)
            .map(|&o| self.task.objects[o].id.as_str())
    }

    /// Whether a condition holds in this (true) state.
    pub fn holds(&self, c: &Condition) -> bool {
        let top = self
            .position_index(c.position())
            .and_then(|p| self.stacks[p].last().copied());
        match c {
            Condition::Empty { .. } => top.is_none(),
            Condition::ObjectAt { object_type, .. } => {
                top.is_some_and(|o| self.task.objects[o].object_type == *object_type)
            }
            Condition::Stamped { .. } => top.is_some_and(|o| self.stamped[o]),
            Condition::NotStamped { .. } => top.is_some_and(|o| !self.stamped[o]),
        }
    }

    /// What lies on top at a position, for messages: `empty`, or `o3 (lid, stamped)`.
    pub fn describe_top(&self, position: &str) -> String {
        match self
            .position_index(position)
            .and_then(|p| self.stacks[p].last().copied())
        {
            None => "empty".to_string(),
            Some(o) => {
                let obj = &self.task.objects[o];
                format!(
                    "{} ({}{})",
                    obj.id,
                    obj.object_type,
                    if self.stamped[o] { ", stamped" } else { "" }
                )
            }
        }
    }

    /// What perception should have answered for a position: a type id or `empty`, and the stamp.
    pub fn truth(&self, position: &str) -> Option<(&'t str, bool)> {
        let p = self.position_index(position)?;
        Some(match self.stacks[p].last() {
            None => ("empty", false),
            Some(&o) => (self.task.objects[o].object_type.as_str(), self.stamped[o]),
        })
    }

    /// `agent` takes `object` off the top at `position`.
    pub fn take(&mut self, agent: &str, object: &str, position: &str) -> Result<(), Problem> {
        let o = self.object_index(object).ok_or(Problem::UnknownObject)?;
        let p = self
            .position_index(position)
            .ok_or(Problem::UnknownPosition)?;
        if let Some(&h) = self.held.get(agent) {
            return Err(Problem::HandFull(self.task.objects[h].id.clone()));
        }
        if let Some(other) = &self.holder[o] {
            return Err(Problem::HeldByOther(other.clone()));
        }
        if self.stacks[p].last() != Some(&o) {
            return Err(Problem::NotOnTop(self.whereabouts(o, position)));
        }
        self.stacks[p].pop();
        self.holder[o] = Some(agent.to_string());
        self.held.insert(agent.to_string(), o);
        Ok(())
    }

    /// `agent` puts the `object` it holds on top at `position`.
    pub fn put(&mut self, agent: &str, object: &str, position: &str) -> Result<(), Problem> {
        let o = self.object_index(object).ok_or(Problem::UnknownObject)?;
        let p = self
            .position_index(position)
            .ok_or(Problem::UnknownPosition)?;
        match self.held.get(agent) {
            Some(&h) if h == o => {}
            other => {
                return Err(Problem::NotHeld(
                    other.map(|&h| self.task.objects[h].id.clone()),
                ));
            }
        }
        self.held.remove(agent);
        self.holder[o] = None;
        self.stacks[p].push(o);
        Ok(())
    }

    /// Works on the object on top at `position`, leaving `mark`; returns the object's id.
    pub fn process(&mut self, position: &str, mark: Option<Mark>) -> Result<&'t str, Problem> {
        let p = self
            .position_index(position)
            .ok_or(Problem::UnknownPosition)?;
        let o = *self.stacks[p].last().ok_or(Problem::NothingThere)?;
        if mark == Some(Mark::Stamped) {
            self.stamped[o] = true;
        }
        Ok(self.task.objects[o].id.as_str())
    }

    /// Where an object is, for a message about a pick that could not happen there.
    fn whereabouts(&self, o: usize, asked: &str) -> String {
        let top = self.describe_top(asked);
        for (p, stack) in self.stacks.iter().enumerate() {
            if let Some(depth) = stack.iter().rev().position(|&x| x == o) {
                let at = &self.task.positions[p].id;
                return if at == asked {
                    format!("it lies {depth} deep under the top ({top}) at {at}")
                } else if depth == 0 {
                    format!("it is on top at {at}; {asked} holds {top}")
                } else {
                    format!("it lies {depth} deep at {at}; {asked} holds {top}")
                };
            }
        }
        format!("it is at no position; {asked} holds {top}")
    }

    /// Differences from another state of the same task, as sentences; empty when equal.
    pub fn differences(&self, expected: &World<'_>) -> Vec<String> {
        let mut out = Vec::new();
        let show = |w: &World<'_>, stack: &[usize]| -> String {
            let items: Vec<String> = stack
                .iter()
                .map(|&o| {
                    let id = &w.task.objects[o].id;
                    if w.stamped[o] {
                        format!("{id} (stamped)")
                    } else {
                        id.clone()
                    }
                })
                .collect();
            if items.is_empty() {
                "nothing".to_string()
            } else {
                format!("[{}]", items.join(", "))
            }
        };
        for (p, pos) in self.task.positions.iter().enumerate() {
            let mine = &self.stacks[p];
            let theirs = expected
                .position_index(&pos.id)
                .map(|q| expected.stacks[q].as_slice())
                .unwrap_or_default();
            let same = mine.len() == theirs.len()
                && mine.iter().zip(theirs).all(|(&a, &b)| {
                    self.task.objects[a].id == expected.task.objects[b].id
                        && self.stamped[a] == expected.stamped[b]
                });
            if !same {
                out.push(format!(
                    "at {}: the goal has {} (bottom first), the run left {}",
                    pos.id,
                    show(expected, theirs),
                    show(self, mine)
                ));
            }
        }
        let mut hands: Vec<(&String, &usize)> = self.held.iter().collect();
        hands.sort();
        for (agent, &o) in hands {
            out.push(format!("{agent} still holds {}", self.task.objects[o].id));
        }
        out
    }
}

impl Problem {
    pub fn describe(&self) -> String {
        match self {
            Problem::UnknownObject => "the task has no such object".to_string(),
            Problem::UnknownPosition => "the task has no such position".to_string(),
            Problem::HandFull(o) => format!("the agent already holds {o}"),
            Problem::HeldByOther(a) => format!("{a} holds it"),
            Problem::NotOnTop(s) => format!("not on top there: {s}"),
            Problem::NotHeld(None) => "the agent holds nothing".to_string(),
            Problem::NotHeld(Some(o)) => format!("the agent holds {o} instead"),
            Problem::NothingThere => "nothing lies there".to_string(),
        }
    }
}
