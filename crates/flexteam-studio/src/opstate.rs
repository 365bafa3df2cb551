//! Each operation's state as the live monitor shows it, derived from the trace events and the coordinators' notes alone (or, for a real run, from its `RunEvent`s).
//!
//! Every robot's view is replayed the way `flexteam_engine::progress::Progress` keeps it:
//! I1 starts as the operations without predecessors; a `Completed` note completes an
//! operation and moves each successor whose predecessors the robot has all seen completed
//! into I1; `Deferred` (and `GaveUp`) move it to I2, `Retried` back to I1. What agents do
//! comes from the trace: a robot executes from `dispatch` to its `complete` or `fail`, a
//! human from its first `pick` or `stamp` to its `complete` or `fail`. The state shown is
//! the strongest that holds: executing, done, assumed in progress (some robot's I2),
//! candidate (some robot's I1), waiting.
//!
//! A real run's events say both: `dispatched`, `executed`, `failed` and `yielded` are what
//! the robot does, `completed`, `deferred`, `gave_up` and `retried` its coordinator's
//! notes, so a real run and a simulated one show alike.

use crate::api::{OpState, OpStateKind};
use flexteam_engine::{Note, Plan};
use flexteam_protocol::{EventKind, RunEvent};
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

    /// A trace event: what an agent physically does.
    pub fn apply_event(&mut self, e: &Event) {
        match &e.body {
            Body::Dispatch { agent, op } => self.start(agent, op),
            // A human starts with its first physical step (a robot already dispatched).
            Body::Pick { agent, op, .. } | Body::Stamp { agent, op, .. } => {
                self.step(agent, op);
            }
            Body::Fail { agent, op, .. } => self.stop(agent, op),
            Body::Complete { agent, op, how } => match how {
                How::Executed => self.executed(agent, op),
                How::Observed => self.observed(op),
            },
            _ => {}
        }
    }

    /// A coordinator's note about its own robot's view (I1, I2, completions).
    pub fn apply_note(&mut self, agent: &str, note: &Note) {
        let id = |op: usize| self.ids.get(op).cloned();
        let (change, op) = match note {
            Note::Completed { op, .. } => (ViewChange::Complete, id(*op)),
            Note::Deferred { op, .. } | Note::GaveUp { op, .. } => (ViewChange::Defer, id(*op)),
            Note::Retried { op, .. } => (ViewChange::Retry, id(*op)),
        };
        if let Some(op) = op {
            self.view(agent, &op, change);
        }
    }

    /// An event of a real run (`flexteam run`), which carries both what the robot does and
    /// what its coordinator decided: one robot's words for both the trace and the notes.
    pub fn apply_run_event(&mut self, e: &RunEvent) {
        let robot = e.robot.as_str();
        match &e.event {
            EventKind::Dispatched { op } => self.start(robot, op),
            EventKind::Executed { op } => self.executed(robot, op),
            EventKind::Failed { op, .. } => self.stop(robot, op),
            EventKind::Completed { op, how } => {
                if how == "executed" {
                    self.executed(robot, op);
                } else {
                    self.observed(op);
                }
                self.view(robot, op, ViewChange::Complete);
            }
            EventKind::Deferred { op } | EventKind::GaveUp { op, .. } => {
                self.view(robot, op, ViewChange::Defer);
            }
            EventKind::Retried { op } => self.view(robot, op, ViewChange::Retry),
            // Another robot claimed it first; that robot's own `dispatched` says so, and
            // this one's coordinator notes the deferral.
            EventKind::Yielded { op, .. } => self.stop(robot, op),
            // A lost hardware agent still has the operation in flight: it stays executing.
            EventKind::Started { .. }
            | EventKind::Sensed { .. }
            | EventKind::Lost { .. }
            | EventKind::Paused
            | EventKind::Resumed
            | EventKind::Reloaded { .. }
            | EventKind::Finished
            | EventKind::Stopped => {}
        }
    }

    fn index_of(&self, op: &str) -> Option<usize> {
        self.index.get(op).copied()
    }

    /// `agent` begins executing `op` (a robot's dispatch).
    fn start(&mut self, agent: &str, op: &str) {
        if let Some(i) = self.index_of(op) {
            self.executing[i] = Some(agent.to_string());
        }
    }

    /// A physical step of `op` by `agent`: it executes `op` unless someone already does.
    fn step(&mut self, agent: &str, op: &str) {
        if let Some(i) = self.index_of(op)
            && self.executing[i].is_none()
        {
            self.executing[i] = Some(agent.to_string());
        }
    }

    /// `agent` no longer executes `op` (it failed, or left it to another).
    fn stop(&mut self, agent: &str, op: &str) {
        if let Some(i) = self.index_of(op)
            && self.executing[i].as_deref() == Some(agent)
        {
            self.executing[i] = None;
        }
    }

    /// `agent` carried `op` out.
    fn executed(&mut self, agent: &str, op: &str) {
        if let Some(i) = self.index_of(op) {
            if self.executing[i].as_deref() == Some(agent) {
                self.executing[i] = None;
            }
            self.done[i] = Some(Some(agent.to_string()));
        }
    }

    /// A robot saw `op` done; who did it stays as known.
    fn observed(&mut self, op: &str) {
        if let Some(i) = self.index_of(op)
            && self.done[i].is_none()
        {
            self.done[i] = Some(None);
        }
    }

    /// Changes robot `agent`'s view of `op` as `engine::progress::Progress` does.
    fn view(&mut self, agent: &str, op: &str, change: ViewChange) {
        let (Some(&r), Some(op)) = (self.robot_index.get(agent), self.index_of(op)) else {
            return;
        };
        let view = &mut self.views[r];
        match change {
            ViewChange::Complete => {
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
            ViewChange::Defer => {
                view.i1[op] = false;
                view.i2[op] = true;
            }
            ViewChange::Retry => {
                view.i2[op] = false;
                view.i1[op] = true;
            }
        }
    }
}

/// What a note does to one robot's view.
#[derive(Debug, Clone, Copy)]
enum ViewChange {
    /// Done: out of I1 and I2, and each successor whose predecessors are all done into I1.
    Complete,
    /// Into I2: assumed in progress by another agent.
    Defer,
    /// Out of I2, back into I1.
    Retry,
}
