//! A task model loaded for the agents: the simulator's prepared cell (plan, effects, palette, camera), built once from the XML text.

use crate::ZenohError;
use flexteam_model::Registry;
use flexteam_protocol::{PositionRef, Step, XY};
use flexteam_sim::Cell;
use flexteam_sim::cell::EffectKind;

/// The longest key chunk of an operation id ([`flexteam_protocol::keys::encode_op`]) that
/// a run takes.
pub const MAX_OP_KEY_BYTES: usize = 4096;

/// A task as every agent of the cell needs it. The text is kept: it is what the journal
/// records and what a reload sends.
#[derive(Debug)]
pub struct LoadedTask {
    pub name: String,
    pub xml: String,
    pub cell: Cell,
}

impl LoadedTask {
    /// Reads and checks a model; an invalid one is refused with its first diagnostics, and
    /// so is one with an operation id whose key chunk is longer than [`MAX_OP_KEY_BYTES`].
    pub fn from_xml(name: &str, xml: &str) -> Result<LoadedTask, ZenohError> {
        let registry = Registry::default();
        let model = flexteam_model::load(xml, &registry).map_err(|e| {
            ZenohError::Model(format!(
                "{name}: {e}; run `flexteam check {name}` to see every problem"
            ))
        })?;
        // An operation's id runs through its claim's key, and Zenoh aborts the process on a
        // key longer than its 64 KiB batch: a real model's ids are far shorter.
        if let Some((op, bytes)) = model.task.operations.iter().find_map(|o| {
            let bytes = flexteam_protocol::keys::encode_op(&o.id).len();
            (bytes > MAX_OP_KEY_BYTES).then_some((o, bytes))
        }) {
            let start: String = op.id.chars().take(40).collect();
            return Err(ZenohError::Model(format!(
                "{name}: the operation `{start}...` has an id of {bytes} key bytes; a run over the network takes ids of at most {MAX_OP_KEY_BYTES} (each byte outside letters, digits, `-`, `_` and `.` counts 3): give it a shorter id"
            )));
        }
        let cell = Cell::new(&model, &registry).map_err(|e| ZenohError::Model(e.to_string()))?;
        Ok(LoadedTask {
            name: name.to_string(),
            xml: xml.to_string(),
            cell,
        })
    }

    pub fn op_index(&self, id: &str) -> Option<usize> {
        self.cell.task.operations.iter().position(|o| o.id == id)
    }

    pub fn op_id(&self, op: usize) -> &str {
        self.cell
            .task
            .operations
            .get(op)
            .map_or("", |o| o.id.as_str())
    }

    pub fn op_ids(&self) -> Vec<String> {
        self.cell
            .task
            .operations
            .iter()
            .map(|o| o.id.clone())
            .collect()
    }

    /// Where a position is, for a sensor operation's request.
    pub fn position_ref(&self, id: &str) -> Option<PositionRef> {
        let p = self.cell.plan.position(id)?;
        Some(PositionRef {
            id: id.to_string(),
            x: p.x,
            y: p.y,
        })
    }

    /// The physical steps of an operation, for the hardware agent.
    pub fn steps(&self, op: usize) -> Vec<Step> {
        let Some(effects) = self.cell.effects.get(op) else {
            return Vec::new();
        };
        let template = self.cell.task.operations[op].template.clone();
        effects
            .iter()
            .map(|e| {
                let p = self.cell.points[e.at];
                let at = XY { x: p.x, y: p.y };
                match e.kind {
                    EffectKind::Take => Step::Take {
                        position: e.position.clone(),
                        at,
                        object: e.object.clone(),
                    },
                    EffectKind::Put => Step::Put {
                        position: e.position.clone(),
                        at,
                        object: e.object.clone(),
                    },
                    EffectKind::Process(_) => Step::Process {
                        position: e.position.clone(),
                        at,
                        process: template.clone(),
                    },
                }
            })
            .collect()
    }
}
