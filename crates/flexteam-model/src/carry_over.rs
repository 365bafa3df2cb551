//! Whether an edited model describes the table a run has reached: the check of a reload mid-run.
//!
//! A model's conditions are generated from its `<objects>` and its own operations, as the
//! start of the task. A reload keeps what is done done, but a model that drops a done
//! operation (or moves objects) may expect a place to hold other than what that operation
//! left there: without `bottle-1`, `lid-1` expects `pallet-1` empty, not holding a bottle,
//! and no robot will ever find it active. Pure: no IO.

use crate::graph::Precedence;
use crate::model::Task;
use crate::template::{ParamKind, Registry};
use crate::world::World;
use std::collections::{BTreeMap, BTreeSet};

/// A place where the reloaded model, with its done operations carried out, expects other
/// than what the run's table holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mismatch {
    pub position: String,
    /// What lies there by the run's model and its done operations: object types, top first,
    /// `stamped` marked.
    pub now: Vec<String>,
    /// What the reloaded model expects there.
    pub expected: Vec<String>,
    /// The reloaded model's operations, not yet done, that use the place.
    pub ops: Vec<String>,
}

/// The places that the operations still to do in `new` use, where `new` (its `<objects>`
/// and its operations in `done`) expects other than `old` with its operations in `done`
/// carried out. Empty when either model has a cycle or names an unknown template: a
/// reloaded model has been checked, and a check that cannot run finds nothing.
pub fn mismatches(
    old: &Task,
    new: &Task,
    registry: &Registry,
    done: &BTreeSet<String>,
) -> Vec<Mismatch> {
    let (Some(now), Some(expected)) = (after(old, registry, done), after(new, registry, done))
    else {
        return Vec::new();
    };
    // Position to the operations still to do that use it, in the order of the file.
    let mut used: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    for op in new.operations.iter().filter(|o| !done.contains(&o.id)) {
        let Some(template) = registry.get(&op.template) else {
            continue;
        };
        for spec in template.params() {
            if spec.kind == ParamKind::Position
                && let Some(p) = op.param(spec.name)
            {
                let ops = used.entry(p).or_default();
                if !ops.contains(&op.id) {
                    ops.push(op.id.clone());
                }
            }
        }
    }
    let mut out = Vec::new();
    for (position, ops) in used {
        // A place the run's model does not have: nothing is known of it but the new model.
        let Some(was) = now.position_index(position) else {
            continue;
        };
        let Some(will) = expected.position_index(position) else {
            continue;
        };
        let (now_there, expected_there) = (stack(&now, was), stack(&expected, will));
        if now_there != expected_there {
            out.push(Mismatch {
                position: position.to_string(),
                now: now_there,
                expected: expected_there,
                ops,
            });
        }
    }
    out
}

/// The task's table once its operations in `done` are carried out, in precedence order.
fn after(task: &Task, registry: &Registry, done: &BTreeSet<String>) -> Option<World> {
    let order = Precedence::new(task).topo_order()?;
    let mut world = World::initial(task);
    for i in order {
        let op = &task.operations[i];
        if !done.contains(&op.id) {
            continue;
        }
        let template = registry.get(&op.template)?;
        for effect in template.effects(op) {
            // An effect that cannot happen leaves the state as it was; the rest still tells
            // what the table holds.
            let _ = world.apply(&effect, 0);
        }
    }
    Some(world)
}

/// A place's objects as types, top first: object ids may differ between two models of one
/// table, what the camera tells apart may not.
fn stack(world: &World, position: usize) -> Vec<String> {
    let mut types: Vec<String> = world
        .stack_at(position)
        .map(|(_, t, stamped)| {
            if stamped {
                format!("stamped {t}")
            } else {
                t.to_string()
            }
        })
        .collect();
    types.reverse();
    types
}

#[cfg(test)]
mod tests {
    use super::*;

    const PALLETIZING: &str = include_str!("../../../examples/palletizing.xml");

    fn task(xml: &str) -> Task {
        crate::load(xml, &Registry::default())
            .expect("the example, and it with an operation less, are valid")
            .task
    }

    fn done(ids: &[&str]) -> BTreeSet<String> {
        ids.iter().map(|s| s.to_string()).collect()
    }

    /// The model without an operation: its line and the edges that name it (its object,
    /// of the same id, stays).
    fn without(op: &str) -> String {
        PALLETIZING
            .lines()
            .filter(|l| !l.contains(&format!("\"{op}\"")) || l.trim_start().starts_with("<object "))
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn the_same_model_describes_the_table_it_reached() {
        let t = task(PALLETIZING);
        let r = Registry::default();
        assert_eq!(mismatches(&t, &t, &r, &done(&[])), []);
        assert_eq!(mismatches(&t, &t, &r, &done(&["bottle-1", "lid-2"])), []);
    }

    /// What the helper saw after such a reload: lid-1 expected pallet-1 empty, the robot
    /// found a bottle there and left lid-1 to the people for good.
    #[test]
    fn dropping_a_done_operation_leaves_its_object_where_the_new_model_expects_none() {
        let (old, new) = (task(PALLETIZING), task(&without("bottle-1")));
        let m = mismatches(&old, &new, &Registry::default(), &done(&["bottle-1"]));
        assert_eq!(
            m,
            [Mismatch {
                position: "pallet-1".into(),
                now: vec!["bottle".into()],
                expected: vec![],
                ops: vec!["lid-1".into()],
            }]
        );
        // bottle-in-1 is empty by both: the bottle left it, and no operation still to do
        // names it anyway.
    }

    #[test]
    fn dropping_an_operation_not_yet_done_changes_nothing_on_the_table() {
        let (old, new) = (task(PALLETIZING), task(&without("bottle-1")));
        assert_eq!(
            mismatches(&old, &new, &Registry::default(), &done(&["bottle-2"])),
            []
        );
    }

    #[test]
    fn a_dropped_done_operation_whose_object_is_moved_in_objects_is_described() {
        let old = task(PALLETIZING);
        let moved = without("bottle-1").replace(
            "<object id=\"bottle-1\" type=\"bottle\" at=\"bottle-in-1\"/>",
            "<object id=\"bottle-1\" type=\"bottle\" at=\"pallet-1\"/>",
        );
        let new = task(&moved);
        assert_eq!(
            mismatches(&old, &new, &Registry::default(), &done(&["bottle-1"])),
            []
        );
    }

    #[test]
    fn a_done_operation_whose_place_nothing_else_uses_is_no_mismatch() {
        let (old, new) = (task(PALLETIZING), task(&without("lid-3")));
        assert_eq!(
            mismatches(
                &old,
                &new,
                &Registry::default(),
                &done(&["bottle-3", "lid-3"])
            ),
            []
        );
    }
}
