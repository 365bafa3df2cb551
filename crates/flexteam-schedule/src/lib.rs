//! Yardsticks for a team's makespan on a precedence graph: the critical path, the lower
//! bound max(critical path, total work / K) for K equal agents, and a centralized,
//! omniscient list schedule with critical-path priority.
//!
//! Pure: operations are indices `0..n` with durations in seconds, edges are index pairs.
//! No IO and no dependencies; the CLI maps a task model onto this.
//!
//! ```
//! use flexteam_schedule::Problem;
//! // a -> b, a -> c; durations 1, 2, 3.
//! let p = Problem::new(vec![1.0, 2.0, 3.0], &[(0, 1), (0, 2)])?;
//! assert_eq!(p.critical_path().length_s, 4.0);
//! assert_eq!(p.lower_bound(1), 6.0);
//! assert_eq!(p.list_schedule(2)?.makespan_s, 4.0);
//! # Ok::<(), flexteam_schedule::ScheduleError>(())
//! ```

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;
use std::fmt;

/// Why a problem cannot be scheduled.
#[derive(Debug, Clone, PartialEq)]
pub enum ScheduleError {
    /// A duration that is negative, NaN or infinite.
    BadDuration { op: usize, value: f64 },
    /// An edge naming an operation that does not exist.
    UnknownOperation { op: usize, len: usize },
    /// The graph has a cycle (a self-loop included); `ops` is one, in edge order.
    Cycle { ops: Vec<usize> },
    /// Zero agents can do nothing.
    NoAgents,
}

impl fmt::Display for ScheduleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScheduleError::BadDuration { op, value } => write!(
                f,
                "operation {op} has duration {value}; durations are seconds, finite and 0 or more"
            ),
            ScheduleError::UnknownOperation { op, len } => {
                write!(f, "an edge names operation {op}, but there are {len}")
            }
            ScheduleError::Cycle { ops } => {
                let ops: Vec<String> = ops.iter().map(usize::to_string).collect();
                write!(f, "the precedence graph has a cycle: {}", ops.join(" -> "))
            }
            ScheduleError::NoAgents => f.write_str("at least one agent is needed"),
        }
    }
}

impl std::error::Error for ScheduleError {}

/// An acyclic precedence graph with durations, ready to measure.
#[derive(Debug, Clone)]
pub struct Problem {
    durations: Vec<f64>,
    succ: Vec<Vec<usize>>,
    pred: Vec<Vec<usize>>,
    /// A topological order.
    order: Vec<usize>,
    /// Per operation: its duration plus the longest path after it (its "bottom level").
    tail: Vec<f64>,
}

/// The longest chain of operations through the graph.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalPath {
    pub length_s: f64,
    /// The operations on it, first to last (one of the longest, ties to the lower index).
    pub ops: Vec<usize>,
}

/// One operation done by one agent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    pub op: usize,
    pub start_s: f64,
    pub end_s: f64,
}

/// A schedule: its makespan and, per agent, its operations in time order.
///
/// `agents` has one entry per agent, but never more than there are operations (at least
/// one): agents beyond that would stay idle, and a huge K must not allocate.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    pub makespan_s: f64,
    pub agents: Vec<Vec<Slot>>,
}

/// `f64` with a total order, for the heaps (durations are finite, so this is the usual order).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Time(f64);

impl Eq for Time {}

impl PartialOrd for Time {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Time {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

impl Problem {
    /// Checks durations and edges; repeated edges are harmless and kept once.
    pub fn new(durations: Vec<f64>, edges: &[(usize, usize)]) -> Result<Problem, ScheduleError> {
        let n = durations.len();
        if let Some((op, &value)) = durations
            .iter()
            .enumerate()
            .find(|(_, d)| !(d.is_finite() && **d >= 0.0))
        {
            return Err(ScheduleError::BadDuration { op, value });
        }
        let mut succ = vec![Vec::new(); n];
        let mut pred = vec![Vec::new(); n];
        for &(a, b) in edges {
            for op in [a, b] {
                if op >= n {
                    return Err(ScheduleError::UnknownOperation { op, len: n });
                }
            }
            succ[a].push(b);
            pred[b].push(a);
        }
        for list in succ.iter_mut().chain(pred.iter_mut()) {
            list.sort_unstable();
            list.dedup();
        }
        let order = topo_order(&succ, &pred).ok_or_else(|| ScheduleError::Cycle {
            ops: find_cycle(&succ),
        })?;
        let mut tail = vec![0.0; n];
        for &v in order.iter().rev() {
            let after = succ[v].iter().map(|&s| tail[s]).fold(0.0, f64::max);
            tail[v] = durations[v] + after;
        }
        Ok(Problem {
            durations,
            succ,
            pred,
            order,
            tail,
        })
    }

    pub fn len(&self) -> usize {
        self.durations.len()
    }

    pub fn is_empty(&self) -> bool {
        self.durations.is_empty()
    }

    pub fn durations(&self) -> &[f64] {
        &self.durations
    }

    /// Duration plus longest path after each operation: the list schedule's priority.
    pub fn tails(&self) -> &[f64] {
        &self.tail
    }

    /// The sum of all durations: what K agents share.
    pub fn total_work(&self) -> f64 {
        self.durations.iter().sum()
    }

    pub fn critical_path(&self) -> CriticalPath {
        // Start at the operation with the longest tail, then follow the successor that
        // carries the rest of it, the lowest index on ties (so the answer is stable).
        let mut ops = Vec::new();
        let starts = (0..self.len()).filter(|&v| self.pred[v].is_empty());
        let mut at = best(starts, &self.tail);
        let length_s = at.map_or(0.0, |v| self.tail[v]);
        while let Some(v) = at {
            ops.push(v);
            at = best(self.succ[v].iter().copied(), &self.tail);
        }
        CriticalPath { length_s, ops }
    }

    /// max(critical path, total work / K): no K equal agents can finish sooner.
    pub fn lower_bound(&self, agents: usize) -> f64 {
        let k = agents.max(1) as f64;
        self.critical_path().length_s.max(self.total_work() / k)
    }

    /// A centralized list schedule that knows everything: whenever an agent is free and an
    /// operation is ready, the ready operation with the longest remaining path (its tail)
    /// starts on the free agent with the lowest number; operations run to the end once
    /// started. Ties go to the lower operation index.
    ///
    /// Graham's bound holds for it: makespan <= total / K + (1 - 1/K) * critical path.
    pub fn list_schedule(&self, agents: usize) -> Result<Schedule, ScheduleError> {
        if agents == 0 {
            return Err(ScheduleError::NoAgents);
        }
        let n = self.len();
        // More agents than operations: the rest would stay idle anyway.
        let k = agents.min(n.max(1));
        let mut missing: Vec<usize> = self.pred.iter().map(Vec::len).collect();
        let mut ready: BinaryHeap<(Time, Reverse<usize>)> = (0..n)
            .filter(|&v| missing[v] == 0)
            .map(|v| (Time(self.tail[v]), Reverse(v)))
            .collect();
        let mut idle: BinaryHeap<Reverse<usize>> = (0..k).map(Reverse).collect();
        let mut running: BinaryHeap<Reverse<(Time, usize, usize)>> = BinaryHeap::new();
        let mut slots = vec![Vec::new(); k];
        let mut now = 0.0f64;
        let mut makespan = 0.0f64;
        loop {
            while !idle.is_empty() && !ready.is_empty() {
                let (Some(Reverse(agent)), Some((_, Reverse(op)))) = (idle.pop(), ready.pop())
                else {
                    break;
                };
                let end = now + self.durations[op];
                slots[agent].push(Slot {
                    op,
                    start_s: now,
                    end_s: end,
                });
                running.push(Reverse((Time(end), op, agent)));
            }
            let Some(Reverse((Time(t), _, _))) = running.peek().copied() else {
                break;
            };
            // Everything finishing at `t` frees its agent and successors before anyone picks.
            now = t;
            makespan = makespan.max(t);
            while let Some(&Reverse((Time(e), op, agent))) = running.peek() {
                if e > now {
                    break;
                }
                running.pop();
                idle.push(Reverse(agent));
                for &s in &self.succ[op] {
                    missing[s] -= 1;
                    if missing[s] == 0 {
                        ready.push((Time(self.tail[s]), Reverse(s)));
                    }
                }
            }
        }
        Ok(Schedule {
            makespan_s: makespan,
            agents: slots,
        })
    }

    /// A topological order (ties to the lower index).
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    pub fn successors(&self, op: usize) -> &[usize] {
        &self.succ[op]
    }

    pub fn predecessors(&self, op: usize) -> &[usize] {
        &self.pred[op]
    }
}

/// The candidate with the largest value, the lowest index on ties.
fn best(candidates: impl Iterator<Item = usize>, value: &[f64]) -> Option<usize> {
    candidates.fold(None, |acc: Option<usize>, v| match acc {
        Some(a) if value[a] > value[v] || (value[a] == value[v] && a < v) => Some(a),
        _ => Some(v),
    })
}

/// Kahn's algorithm; `None` on a cycle.
fn topo_order(succ: &[Vec<usize>], pred: &[Vec<usize>]) -> Option<Vec<usize>> {
    let mut missing: Vec<usize> = pred.iter().map(Vec::len).collect();
    let mut ready: BinaryHeap<Reverse<usize>> = (0..succ.len())
        .filter(|&v| missing[v] == 0)
        .map(Reverse)
        .collect();
    let mut order = Vec::with_capacity(succ.len());
    while let Some(Reverse(v)) = ready.pop() {
        order.push(v);
        for &s in &succ[v] {
            missing[s] -= 1;
            if missing[s] == 0 {
                ready.push(Reverse(s));
            }
        }
    }
    (order.len() == succ.len()).then_some(order)
}

/// One cycle of a graph known to have one: walk back through predecessors that are left
/// after removing everything Kahn's algorithm could order, until a node repeats.
fn find_cycle(succ: &[Vec<usize>]) -> Vec<usize> {
    let n = succ.len();
    // Nodes on or before a cycle keep an incoming edge from another such node; peel the rest.
    let mut out: Vec<usize> = succ.iter().map(Vec::len).collect();
    let mut pred: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (a, list) in succ.iter().enumerate() {
        for &b in list {
            pred[b].push(a);
        }
    }
    let mut alive = vec![true; n];
    let mut stack: Vec<usize> = (0..n).filter(|&v| out[v] == 0).collect();
    while let Some(v) = stack.pop() {
        alive[v] = false;
        for &p in &pred[v] {
            out[p] -= 1;
            if out[p] == 0 {
                stack.push(p);
            }
        }
    }
    // Every live node has a live successor: follow them until one repeats.
    let Some(start) = (0..n).find(|&v| alive[v]) else {
        return Vec::new();
    };
    let mut seen = vec![usize::MAX; n];
    let mut path = Vec::new();
    let mut v = start;
    while seen[v] == usize::MAX {
        seen[v] = path.len();
        path.push(v);
        match succ[v].iter().find(|&&s| alive[s]) {
            Some(&s) => v = s,
            None => return path,
        }
    }
    path.split_off(seen[v])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_problem() {
        let p = Problem::new(Vec::new(), &[]).expect("valid");
        assert_eq!(
            p.critical_path(),
            CriticalPath {
                length_s: 0.0,
                ops: vec![]
            }
        );
        assert_eq!(p.lower_bound(3), 0.0);
        let s = p.list_schedule(3).expect("agents");
        assert_eq!(s.makespan_s, 0.0);
        assert_eq!(s.agents.len(), 1);
    }

    #[test]
    fn errors() {
        assert_eq!(
            Problem::new(vec![1.0, -1.0], &[]).err(),
            Some(ScheduleError::BadDuration { op: 1, value: -1.0 })
        );
        assert!(matches!(
            Problem::new(vec![f64::NAN], &[]).err(),
            Some(ScheduleError::BadDuration { op: 0, .. })
        ));
        assert_eq!(
            Problem::new(vec![1.0], &[(0, 1)]).err(),
            Some(ScheduleError::UnknownOperation { op: 1, len: 1 })
        );
        assert_eq!(
            Problem::new(vec![1.0; 4], &[(0, 1), (1, 2), (2, 3), (3, 1)]).err(),
            Some(ScheduleError::Cycle { ops: vec![1, 2, 3] })
        );
        assert_eq!(
            Problem::new(vec![1.0], &[(0, 0)]).err(),
            Some(ScheduleError::Cycle { ops: vec![0] })
        );
        let p = Problem::new(vec![1.0], &[]).expect("valid");
        assert_eq!(p.list_schedule(0).err(), Some(ScheduleError::NoAgents));
    }

    /// The classic example where list scheduling by critical path is optimal: two chains.
    #[test]
    fn two_chains_and_a_fan() {
        // 0 -> 1 -> 2 (3 s each), 3, 4, 5 independent (2 s each).
        let p = Problem::new(
            vec![3.0, 3.0, 3.0, 2.0, 2.0, 2.0],
            &[(0, 1), (1, 2), (0, 1)],
        )
        .expect("valid");
        let cp = p.critical_path();
        assert_eq!(
            cp,
            CriticalPath {
                length_s: 9.0,
                ops: vec![0, 1, 2]
            }
        );
        assert_eq!(p.total_work(), 15.0);
        assert_eq!(p.lower_bound(1), 15.0);
        assert_eq!(p.lower_bound(2), 9.0);
        let s = p.list_schedule(2).expect("agents");
        assert_eq!(s.makespan_s, 9.0);
        // The chain goes first (longest tail), on agent 0, without a gap.
        let chain: Vec<usize> = s.agents[0].iter().map(|s| s.op).collect();
        assert_eq!(chain, vec![0, 1, 2]);
        assert_eq!(s.list_schedule_ops(), 6);
        assert_eq!(p.list_schedule(1).expect("agents").makespan_s, 15.0);
        assert_eq!(p.list_schedule(100).expect("agents").makespan_s, 9.0);
    }

    impl Schedule {
        fn list_schedule_ops(&self) -> usize {
            self.agents.iter().map(Vec::len).sum()
        }
    }

    #[test]
    fn zero_durations_and_simultaneous_ends() {
        let p = Problem::new(vec![0.0, 1.0, 1.0, 0.0], &[(0, 1), (0, 2), (1, 3), (2, 3)])
            .expect("valid");
        assert_eq!(p.critical_path().length_s, 1.0);
        assert_eq!(p.list_schedule(2).expect("agents").makespan_s, 1.0);
    }
}
