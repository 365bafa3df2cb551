//! Each operation's state as the live monitor shows it, derived from the trace events and the coordinators' notes alone.
//!
//! Every robot's view is replayed the way `flexteam_engine::progress::Progress` keeps it:
//! I1 starts as the operations without predecessors; a `Completed` note completes an
//! operation and moves each successor whose predecessors the robot has all seen completed
//! into I1; `Deferred` (and `GaveUp`) move it to I2, `Retried` back to I1. What agents do
//! comes from the trace: a robot executes from `dispatch` to its `complete` or `fail`, a
//! human from its first `pick` or `stamp` to its `complete` or `fail`. The state shown is
//! the strongest that holds: executing, done, assumed in progress (some robot's I2),
//! candidate (some robot's I1), waiting.

use crate::api::{OpState, OpStateKind};
use flexteam_engine::{Note, Plan};
use flexteam_trace::{Body, Event, How};
use std::collections::HashMap;

/// One robot's progress, as its notes tell it.
#[derive(Debug, Clone)]
struct View {
    completed: Vec<bool>,
    waiting_for: Vec<usize>,
    i1: Vec<bool>,
    i2: Vec<bool>,
}

#[derive(Debug, Clone)]
pub struct Tracker {
    ids: Vec<String>,
    index: HashMap<String, usize>,
    succ: Vec<Vec<usize>>,
    robots: Vec<String>,
    robot_index: HashMap<String, usize>,
    views: Vec<View>,
    /// Done, and by whom (`None`: a robot only saw it done).
    done: Vec<Option<Option<String>>>,
    executing: Vec<Option<String>>,
    /// What [`Tracker::changed`] reported last, per operation.
    shown: Vec<OpState>,
}

impl Tracker {
    /// Nothing done; `robots` in scenario order.
    pub fn new(plan: &Plan, robots: &[String]) -> Tracker {
        let n = plan.ops.len();
        let preds: Vec<usize> = plan.ops.iter().map(|o| o.pred.len()).collect();
        let view = View {
            completed: vec![false; n],
            i1: preds.iter().map(|&p| p == 0).collect(),
            waiting_for: preds,
            i2: vec![false; n],
        };
        let mut t = Tracker {
            ids: plan.ops.iter().map(|o| o.id.clone()).collect(),
            index: plan
                .ops
                .iter()
                .enumerate()
                .map(|(i, o)| (o.id.clone(), i))
                .collect(),
            succ: plan.ops.iter().map(|o| o.succ.clone()).collect(),
            robot_index: robots
                .iter()
                .enumerate()
                .map(|(i, r)| (r.clone(), i))
                .collect(),
            robots: robots.to_vec(),
            views: vec![view; robots.len()],
            done: vec![None; n],
            executing: vec![None; n],
            shown: Vec::new(),
        };
        t.shown = t.states();
        t
    }

    /// Every operation's state, in file order.
    pub fn states(&self) -> Vec<OpState> {
        (0..self.ids.len()).map(|i| self.state(i)).collect()
    }

    fn state(&self, op: usize) -> OpState {
        let holding = |set: fn(&View) -> &Vec<bool>| -> Vec<String> {
            self.views
                .iter()
                .zip(&self.robots)
                .filter(|(v, _)| set(v)[op])
                .map(|(_, r)| r.clone())
                .collect()
        };
        let i1 = holding(|v| &v.i1);
        let i2 = holding(|v| &v.i2);
        let (state, by) = if let Some(agent) = &self.executing[op] {
            (OpStateKind::Executing, Some(agent.clone()))
        } else if let Some(by) = &self.done[op] {
            (OpStateKind::Done, by.clone())
        } else if let Some(r) = i2.first() {
            (OpStateKind::AssumedInProgress, Some(r.clone()))
        } else if let Some(r) = i1.first() {
            (OpStateKind::Candidate, Some(r.clone()))
        } else {
            (OpStateKind::Waiting, None)
        };
        OpState {
            op: self.ids[op].clone(),
            state,
            by,
            i1,
            i2,
        }
    }

    /// The operations whose state differs from the last call's (or from the start).
    pub fn changed(&mut self) -> Vec<OpState> {
        let mut out = Vec::new();
        for i in 0..self.ids.len() {
            let now = self.state(i);
            if now != self.shown[i] {
                self.shown[i] = now.clone();
                out.push(now);
            }
        }
        out
    }

    pub fn apply_event(&mut self, e: &Event) {
        let op_of = |op: &str| self.index.get(op).copied();
        match &e.body {
            Body::Dispatch { agent, op } => {
                if let Some(i) = op_of(op) {
                    self.executing[i] = Some(agent.clone());
                }
            }
            Body::Pick { agent, op, .. } | Body::Stamp { agent, op, .. } => {
                // A human starts with its first physical step (a robot already dispatched).
                if let Some(i) = op_of(op) {
                    if self.executing[i].is_none() {
                        self.executing[i] = Some(agent.clone());
                    }
                }
            }
            Body::Fail { agent, op, .. } => {
                if let Some(i) = op_of(op) {
                    if self.executing[i].as_ref() == Some(agent) {
                        self.executing[i] = None;
                    }
                }
            }
            Body::Complete { agent, op, how } => {
                let Some(i) = op_of(op) else { return };
                match how {
                    How::Executed => {
                        if self.executing[i].as_ref() == Some(agent) {
                            self.executing[i] = None;
                        }
                        self.done[i] = Some(Some(agent.clone()));
                    }
                    How::Observed => {
                        if self.done[i].is_none() {
                            self.done[i] = Some(None);
                        }
                    }
                }
            }
            _ => {}
        }
    }

    pub fn apply_note(&mut self, agent: &str, note: &Note) {
        let Some(&r) = self.robot_index.get(agent) else {
            return;
        };
        let n = self.ids.len();
        let view = &mut self.views[r];
        match *note {
            Note::Completed { op, .. } if op < n => {
                if view.completed[op] {
                    return;
                }
                view.completed[op] = true;
                view.i1[op] = false;
                view.i2[op] = false;
                for &s in &self.succ[op] {
                    view.waiting_for[s] = view.waiting_for[s].saturating_sub(1);
                    if view.waiting_for[s] == 0 && !view.completed[s] {
                        view.i1[s] = true;
                    }
                }
            }
            Note::Deferred { op, .. } | Note::GaveUp { op, .. } if op < n => {
                view.i1[op] = false;
                view.i2[op] = true;
            }
            Note::Retried { op, .. } if op < n => {
                view.i2[op] = false;
                view.i1[op] = true;
            }
            _ => {}
        }
    }
}
