//! The precedence graph over operation indices: order, cycles and reachability.
//!
//! Hand-written rather than petgraph because the checker needs each cycle as the
//! ordered list of its operations, and every walk here is iterative so that a
//! 100,000-operation chain cannot overflow the stack.

use crate::model::Task;
use rustc_hash::FxHashMap as HashMap;

#[derive(Debug, Clone)]
pub struct Precedence {
    pub succ: Vec<Vec<usize>>,
    pub pred: Vec<Vec<usize>>,
}

impl Precedence {
    /// Builds the graph from the task's edges; edges naming unknown operations and
    /// repeated edges are left out (the checker reports them separately).
    pub fn new(task: &Task) -> Self {
        let index = op_index(task);
        let n = task.operations.len();
        let mut succ = vec![Vec::new(); n];
        let mut pred = vec![Vec::new(); n];
        for e in &task.edges {
            if let (Some(&a), Some(&b)) = (index.get(e.from.as_str()), index.get(e.to.as_str()))
                && !succ[a].contains(&b)
            {
                succ[a].push(b);
                pred[b].push(a);
            }
        }
        Precedence { succ, pred }
    }

    pub fn len(&self) -> usize {
        self.succ.len()
    }

    pub fn is_empty(&self) -> bool {
        self.succ.is_empty()
    }

    /// Kahn's algorithm, ties broken by file order so the result is stable.
    /// `None` when the graph has a cycle.
    pub fn topo_order(&self) -> Option<Vec<usize>> {
        let n = self.len();
        let mut indeg: Vec<usize> = self.pred.iter().map(Vec::len).collect();
        let mut ready: std::collections::BinaryHeap<std::cmp::Reverse<usize>> = (0..n)
            .filter(|&i| indeg[i] == 0)
            .map(std::cmp::Reverse)
            .collect();
        let mut order = Vec::with_capacity(n);
        while let Some(std::cmp::Reverse(v)) = ready.pop() {
            order.push(v);
            for &s in &self.succ[v] {
                indeg[s] -= 1;
                if indeg[s] == 0 {
                    ready.push(std::cmp::Reverse(s));
                }
            }
        }
        (order.len() == n).then_some(order)
    }

    /// Cycles, each as its operations in edge order, at most one per back edge the
    /// search meets and at most `limit` in all.
    pub fn cycles(&self, limit: usize) -> Vec<Vec<usize>> {
        #[derive(Clone, Copy, PartialEq)]
        enum Color {
            White,
            Grey,
            Black,
        }
        let n = self.len();
        let mut color = vec![Color::White; n];
        let mut cycles: Vec<Vec<usize>> = Vec::new();
        let mut stack: Vec<(usize, usize)> = Vec::new();
        let mut on_path: Vec<usize> = Vec::new();
        for root in 0..n {
            if color[root] != Color::White {
                continue;
            }
            stack.push((root, 0));
            color[root] = Color::Grey;
            on_path.push(root);
            while let Some(&mut (v, ref mut next)) = stack.last_mut() {
                if let Some(&s) = self.succ[v].get(*next) {
                    *next += 1;
                    match color[s] {
                        Color::White => {
                            color[s] = Color::Grey;
                            stack.push((s, 0));
                            on_path.push(s);
                        }
                        Color::Grey => {
                            if cycles.len() < limit {
                                let at = on_path.iter().rposition(|&x| x == s).unwrap_or(0);
                                cycles.push(on_path[at..].to_vec());
                            }
                        }
                        Color::Black => {}
                    }
                } else {
                    color[v] = Color::Black;
                    stack.pop();
                    on_path.pop();
                }
            }
        }
        cycles
    }
}

/// Operation id to index; the first of duplicate ids wins (duplicates are reported).
pub fn op_index(task: &Task) -> HashMap<&str, usize> {
    let mut index = HashMap::with_capacity_and_hasher(task.operations.len(), Default::default());
    for (i, op) in task.operations.iter().enumerate() {
        index.entry(op.id.as_str()).or_insert(i);
    }
    index
}

/// Answers "is there a path from u to v?" on an acyclic precedence graph.
///
/// Each query is a depth-first search pruned by topological rank: a node ranked
/// after v cannot lead to v. Queries are between operations at one position, which
/// are close in the order in real models, so searches stay short.
#[derive(Debug)]
pub struct Reach<'g> {
    graph: &'g Precedence,
    rank: Vec<usize>,
    seen: Vec<u32>,
    generation: u32,
    stack: Vec<usize>,
}

impl<'g> Reach<'g> {
    pub fn new(graph: &'g Precedence, order: &[usize]) -> Self {
        let mut rank = vec![0; graph.len()];
        for (r, &v) in order.iter().enumerate() {
            rank[v] = r;
        }
        Reach {
            graph,
            rank,
            seen: vec![0; graph.len()],
            generation: 0,
            stack: Vec::new(),
        }
    }

    pub fn rank(&self, v: usize) -> usize {
        self.rank[v]
    }

    /// A path of at least one edge from `u` to `v`.
    pub fn reaches(&mut self, u: usize, v: usize) -> bool {
        if u == v || self.rank[u] >= self.rank[v] {
            return false;
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.seen.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        let limit = self.rank[v];
        self.stack.clear();
        self.stack.push(u);
        self.seen[u] = self.generation;
        while let Some(x) = self.stack.pop() {
            for &s in &self.graph.succ[x] {
                if s == v {
                    return true;
                }
                if self.rank[s] < limit && self.seen[s] != self.generation {
                    self.seen[s] = self.generation;
                    self.stack.push(s);
                }
            }
        }
        false
    }

    /// Whether the two are ordered one way or the other.
    pub fn ordered(&mut self, a: usize, b: usize) -> bool {
        self.reaches(a, b) || self.reaches(b, a)
    }
}
