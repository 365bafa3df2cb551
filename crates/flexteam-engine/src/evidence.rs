//! What seeing an operation's postconditions fulfilled proves, worked out once from the model's expected execution.
//!
//! A postcondition can hold before its operation ran: moving a block onto a block leaves
//! "a block on top" true before and after, and a place can show what a later operation
//! puts there long before that operation ran. Taking such a sighting for a completion
//! would skip work nobody did (the trace checker calls it completing early, and the goal
//! is never reached). So, for every operation, the model is played once in a topological
//! order and two facts are kept:
//!
//! - [`Evidence::when_ready`]: S(o) is false in the state right before `o`. Every
//!   operation touching one of `o`'s positions is ordered with `o` (the model checker
//!   refuses ambiguous positions), so once `o`'s predecessors are done that state is the
//!   only one `o`'s positions can be in until `o` runs: S(o) seen true after `o` became
//!   ready proves `o` done.
//! - [`Evidence::always`]: some postcondition of `o` holds in no state its position goes
//!   through before `o` finishes, so seeing it true proves `o` done whatever else is
//!   known: what `memory` needs to complete a chain a human ran behind its back from a
//!   descendant's postconditions.
//!
//! Both assume the world follows the model (cooperative partners): that is the paper's
//! assumption too.

use flexteam_model::world::World;
use flexteam_model::{Condition, Registry, ValidModel};
use std::collections::HashMap;

/// What S(o) seen true proves; see the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Evidence {
    /// Proves `o` done when seen after all of `o`'s predecessors were done.
    pub when_ready: bool,
    /// Proves `o` done whenever seen.
    pub always: bool,
    /// Seeing `o`'s preconditions at the position of its first effect proves that nobody
    /// has begun `o`: false when they hold again in a later state of that position (the
    /// take leaves another object of the type on top, or later operations bring the same
    /// kind of object back), which a camera looking down cannot tell from "not begun".
    pub start_visible: bool,
}

/// What lies on top at a position: its type and stamp, or nothing.
pub type Top = Option<(String, bool)>;

/// One state a position goes through in the model's expected execution.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The operation whose effect brought it (`None`: the initial state).
    pub op: Option<usize>,
    /// That effect is the operation's last: the operation is done in this state.
    pub finishes: bool,
    pub top: Top,
}

/// Per position (by id), the states it goes through in the expected execution, in order.
/// The model orders every two operations at one position, so every correct execution
/// takes each position through exactly this sequence: what `memory` tracks progress by.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Expected {
    pub chains: Vec<(String, Vec<Step>)>,
}

fn top_at(world: &World, p: usize) -> Top {
    world
        .stack_at(p)
        .last()
        .map(|(_, ty, stamped)| (ty.to_string(), stamped))
}

fn satisfies(top: &Top, c: &Condition) -> bool {
    match (c, top) {
        (Condition::ObjectAt { object_type, .. }, Some((ty, _))) => ty == object_type,
        (Condition::Empty { .. }, None) => true,
        (Condition::Stamped { .. }, Some((_, stamped))) => *stamped,
        (Condition::NotStamped { .. }, Some((_, stamped))) => !*stamped,
        _ => false,
    }
}

/// Per operation (file order), what its postconditions prove. An operation whose effects
/// cannot be played (impossible in a valid model) proves nothing: the safe side.
pub fn analyse(model: &ValidModel, registry: &Registry) -> (Vec<Evidence>, Expected) {
    let task = &model.task;
    let n = task.operations.len();
    let mut out = vec![Evidence::default(); n];
    let mut world = World::initial(task);
    let index: HashMap<&str, usize> = task
        .positions
        .iter()
        .enumerate()
        .map(|(i, p)| (p.id.as_str(), i))
        .collect();
    // Per position, every distinct top it showed so far (few: types x stamps + empty).
    let mut history: Vec<Vec<Top>> = (0..task.positions.len())
        .map(|p| vec![top_at(&world, p)])
        .collect();
    let mut chains: Vec<(String, Vec<Step>)> = task
        .positions
        .iter()
        .enumerate()
        .map(|(p, pos)| {
            let first = Step {
                op: None,
                finishes: true,
                top: top_at(&world, p),
            };
            (pos.id.clone(), vec![first])
        })
        .collect();
    for &i in &model.order {
        let (Some(op), Some(conditions)) = (task.operations.get(i), model.conditions.get(i)) else {
            continue;
        };
        let Some(template) = registry.get(&op.template) else {
            // The expected execution is lost from here on: prove nothing more.
            break;
        };
        let post = &conditions.post;
        let held_before = post.iter().all(|c| world.holds(c));
        // The states `o`'s positions go through while `o` runs (after each effect).
        let mut states: Vec<(usize, Top)> = Vec::new();
        let mut played = true;
        for e in template.effects(op) {
            if world.apply(&e, 0).is_err() {
                played = false;
                break;
            }
            if let Some(&p) = index.get(e.position()) {
                states.push((p, top_at(&world, p)));
            }
        }
        if !played {
            break;
        }
        let last = states.len();
        for (k, (p, t)) in states.iter().enumerate() {
            chains[*p].1.push(Step {
                op: Some(i),
                finishes: k + 1 == last,
                top: t.clone(),
            });
        }
        // The last state is `o` finished; the ones before it are `o` under way.
        let during = states.split_last().map_or(&[][..], |(_, d)| d);
        let could_hold_before = |c: &Condition| {
            index.get(c.position()).is_some_and(|&p| {
                history[p].iter().any(|t| satisfies(t, c))
                    || during.iter().any(|(q, t)| *q == p && satisfies(t, c))
            })
        };
        out[i] = Evidence {
            when_ready: !post.is_empty() && !held_before,
            always: post.iter().any(|c| !could_hold_before(c)),
            start_visible: false,
        };
        for (p, t) in states {
            if !history[p].contains(&t) {
                history[p].push(t);
            }
        }
    }
    // Whether the grasp position's preconditions come back after the first effect: needs
    // the whole chain, so it is judged once the play is over.
    for (i, o) in out.iter_mut().enumerate() {
        let (Some(op), Some(conditions)) = (task.operations.get(i), model.conditions.get(i)) else {
            continue;
        };
        let Some(first) = registry
            .get(&op.template)
            .and_then(|t| t.effects(op).first().map(|e| e.position().to_string()))
        else {
            continue;
        };
        let Some(&g) = index.get(first.as_str()) else {
            continue;
        };
        let at_g: Vec<&Condition> = conditions
            .pre
            .iter()
            .filter(|c| c.position() == first)
            .collect();
        let steps = &chains[g].1;
        let Some(start) = steps.iter().position(|s| s.op == Some(i)) else {
            continue;
        };
        o.start_visible = !steps[start..]
            .iter()
            .any(|s| at_g.iter().all(|c| satisfies(&s.top, c)));
    }
    (out, Expected { chains })
}
