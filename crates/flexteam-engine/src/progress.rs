//! What a robot knows about the task's progress: completed operations, I1 with the branch-bias order, I2.
//!
//! Shared by every strategy, so that they differ only in how they sense and decide, and
//! all in O(log n) per step: a 10,000-operation model must not make a step scan the task.

use crate::plan::Plan;
use crate::port::{How, Note};
use std::cmp::Reverse;
use std::collections::{BTreeSet, VecDeque};

#[derive(Debug, Clone)]
pub struct Progress {
    completed: Vec<bool>,
    n_completed: usize,
    /// Predecessors not completed yet, per operation.
    waiting_for: Vec<usize>,
    /// I1 ordered by (most recently added first, then file order).
    i1: BTreeSet<(Reverse<u64>, usize)>,
    /// The generation an operation was added to I1 with, while it is there.
    i1_gen: Vec<Option<u64>>,
    generation: u64,
    i2: VecDeque<usize>,
    in_i2: Vec<bool>,
    last_completed: Option<usize>,
    notes: Vec<Note>,
}

impl Progress {
    /// Nothing completed; I1 holds the successors of the start node, all added at once.
    pub fn new(plan: &Plan) -> Progress {
        let n = plan.len();
        let mut p = Progress {
            completed: vec![false; n],
            n_completed: 0,
            waiting_for: plan.ops.iter().map(|o| o.pred.len()).collect(),
            i1: BTreeSet::new(),
            i1_gen: vec![None; n],
            generation: 0,
            i2: VecDeque::new(),
            in_i2: vec![false; n],
            last_completed: None,
            notes: Vec::new(),
        };
        for i in 0..n {
            if p.waiting_for[i] == 0 {
                p.insert_i1(i);
            }
        }
        p
    }

    pub fn is_completed(&self, op: usize) -> bool {
        self.completed.get(op).copied().unwrap_or(false)
    }

    pub fn all_completed(&self) -> bool {
        self.n_completed == self.completed.len()
    }

    /// How many operations are not completed yet.
    pub fn remaining(&self) -> usize {
        self.completed.len() - self.n_completed
    }

    pub fn i1_is_empty(&self) -> bool {
        self.i1.is_empty()
    }

    pub fn i2_is_empty(&self) -> bool {
        self.i2.is_empty()
    }

    pub fn in_i1(&self, op: usize) -> bool {
        self.i1_gen.get(op).is_some_and(Option::is_some)
    }

    pub fn i1(&self) -> impl Iterator<Item = usize> + '_ {
        self.i1.iter().map(|&(_, i)| i)
    }

    pub fn in_i2(&self, op: usize) -> bool {
        self.in_i2.get(op).copied().unwrap_or(false)
    }

    /// I2 in order, first first.
    pub fn i2(&self) -> impl Iterator<Item = usize> + '_ {
        self.i2.iter().copied()
    }

    pub fn i2_first(&self) -> Option<usize> {
        self.i2.front().copied()
    }

    /// The branch bias: an operation that succeeds the one completed last, else the one
    /// added to I1 most recently (depth first); ties by file order.
    pub fn select(&self, plan: &Plan) -> Option<usize> {
        self.select_among(plan, |_| true)
    }

    /// [`Self::select`] restricted to the I1 operations `allowed` accepts.
    pub fn select_among(&self, plan: &Plan, allowed: impl Fn(usize) -> bool) -> Option<usize> {
        if let Some(last) = self.last_completed {
            // `succ` is ascending, so the first hit is the lowest file index.
            if let Some(&s) = plan.ops[last]
                .succ
                .iter()
                .find(|&&s| self.in_i1(s) && allowed(s))
            {
                return Some(s);
            }
        }
        self.i1.iter().map(|&(_, i)| i).find(|&i| allowed(i))
    }

    /// complete(o): mark it completed, remove it from I1/I2, and add every successor whose
    /// predecessors are all completed to I1. Returns those successors, in file order.
    pub fn complete(&mut self, plan: &Plan, op: usize, how: How, t: f64) -> Vec<usize> {
        if self.completed[op] {
            return Vec::new();
        }
        self.completed[op] = true;
        self.n_completed += 1;
        self.remove_from_i1(op);
        self.remove_from_i2(op);
        self.last_completed = Some(op);
        self.notes.push(Note::Completed { t, op, how });
        self.generation += 1;
        let mut added = Vec::new();
        for &s in &plan.ops[op].succ {
            self.waiting_for[s] -= 1;
            if self.waiting_for[s] == 0 && !self.completed[s] {
                self.insert_i1(s);
                added.push(s);
            }
        }
        added
    }

    /// Moves an operation from I1 (where it may be) to the end of I2.
    pub fn defer(&mut self, op: usize, t: f64) {
        self.remove_from_i1(op);
        if self.in_i2[op] {
            self.remove_from_i2(op);
        }
        self.in_i2[op] = true;
        self.i2.push_back(op);
        self.notes.push(Note::Deferred { t, op });
    }

    /// Moves an operation from I2 back to I1, as the most recently added.
    pub fn retry(&mut self, op: usize, t: f64) {
        self.remove_from_i2(op);
        self.add_to_i1(op);
        self.notes.push(Note::Retried { t, op });
    }

    pub fn take_notes(&mut self) -> Vec<Note> {
        std::mem::take(&mut self.notes)
    }

    fn add_to_i1(&mut self, op: usize) {
        self.generation += 1;
        self.insert_i1(op);
    }

    fn insert_i1(&mut self, op: usize) {
        self.remove_from_i1(op);
        self.i1_gen[op] = Some(self.generation);
        self.i1.insert((Reverse(self.generation), op));
    }

    fn remove_from_i1(&mut self, op: usize) {
        if let Some(g) = self.i1_gen[op].take() {
            self.i1.remove(&(Reverse(g), op));
        }
    }

    fn remove_from_i2(&mut self, op: usize) {
        if !self.in_i2[op] {
            return;
        }
        self.in_i2[op] = false;
        // In the monitoring phase the operation is the first; elsewhere this is rare.
        if self.i2.front() == Some(&op) {
            self.i2.pop_front();
        } else if let Some(at) = self.i2.iter().position(|&x| x == op) {
            self.i2.remove(at);
        }
    }
}
