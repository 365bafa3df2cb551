//! The parsed precedence graph that every importer produces, and the checks all formats share.

use crate::error::{ErrorKind, Format, ImportError};
use crate::lines::{self, Line, NumberError};
use std::collections::HashSet;

/// The most tasks a file may have: well above the largest published graphs (SALBP's
/// largest has 1,000 tasks), and a guard against a stray huge count. At a million, an
/// import took 6 GB and wrote a model larger than `flexteam check` reads; a model of 100,000
/// operations is some 35 MB, and every command works on it.
pub const MAX_TASKS: u64 = 100_000;

/// A count of tasks (or of PSPLIB's jobs: `unit`) read from `token`, where `what` describes
/// it for a message. A count too large to be a number at all is too many tasks too: saying
/// it exceeds the importer's largest number would name a limit that is not the one hit.
pub(crate) fn count(
    format: Format,
    line: &Line,
    token: &[u8],
    what: &str,
    unit: &str,
) -> Result<u64, ImportError> {
    lines::uint(token).map_err(|e| match e {
        NumberError::TooLarge => ImportError::new(
            format,
            line.no,
            ErrorKind::TooManyTasks {
                found: format!("{} {unit}", String::from_utf8_lossy(token)),
                max: MAX_TASKS,
            },
        ),
        _ => ImportError::expected(format, line.no, what, lines::number_found(token, e)),
    })
}

/// A precedence graph as published: tasks with times, and direct precedence relations.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    pub format: Format,
    /// Each task's number in the file (1-based). For PSPLIB, jobs 2..n-1: the dummy
    /// source and sink are not tasks.
    pub numbers: Vec<u64>,
    /// Each task's time in the file's units, same order as `numbers`.
    pub times: Vec<u64>,
    /// Direct precedence relations as indices into `numbers`, duplicates dropped, in file order.
    pub edges: Vec<(usize, usize)>,
    /// The cycle time, where the file gives one (`.alb`); it plays no part in the model.
    pub cycle_time: Option<u64>,
}

impl Graph {
    pub fn len(&self) -> usize {
        self.numbers.len()
    }

    pub fn is_empty(&self) -> bool {
        self.numbers.is_empty()
    }

    /// The sum of all task times, in the file's units.
    pub fn total_time(&self) -> u64 {
        self.times.iter().sum()
    }
}

/// Collects edges between tasks `0..n` with the line each was written on; drops
/// duplicates; on `finish`, refuses a cycle with the line of the edge that closes it.
#[derive(Debug)]
pub(crate) struct EdgeSet {
    format: Format,
    n: usize,
    edges: Vec<(usize, usize, usize)>,
    seen: HashSet<(usize, usize)>,
}

impl EdgeSet {
    pub fn new(format: Format, n: usize) -> Self {
        EdgeSet {
            format,
            n,
            edges: Vec::new(),
            seen: HashSet::new(),
        }
    }

    /// Adds `a -> b` (0-based); a repeated edge is dropped, as the model would warn about it.
    pub fn add(&mut self, a: usize, b: usize, line: usize) {
        debug_assert!(a < self.n && b < self.n && a != b);
        if self.seen.insert((a, b)) {
            self.edges.push((a, b, line));
        }
    }

    /// The edges, or the first cycle found; `number` turns an index into the file's task number.
    pub fn finish(self, number: impl Fn(usize) -> u64) -> Result<Vec<(usize, usize)>, ImportError> {
        if let Some((cycle, line)) = find_cycle(self.n, &self.edges) {
            let mut tasks: Vec<u64> = cycle.iter().map(|&i| number(i)).collect();
            if let Some(&first) = tasks.first() {
                tasks.push(first);
            }
            return Err(ImportError::new(
                self.format,
                line,
                ErrorKind::Cycle { tasks },
            ));
        }
        Ok(self.edges.into_iter().map(|(a, b, _)| (a, b)).collect())
    }
}

/// One cycle as its nodes in edge order, and the largest line among its edges (the
/// relation written last is the one that "closes" it for the reader).
///
/// Iterative depth-first search, so that a chain of a million tasks cannot overflow the stack.
fn find_cycle(n: usize, edges: &[(usize, usize, usize)]) -> Option<(Vec<usize>, usize)> {
    let mut succ: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
    for &(a, b, line) in edges {
        succ[a].push((b, line));
    }
    #[derive(Clone, Copy, PartialEq)]
    enum Color {
        White,
        Grey,
        Black,
    }
    let mut color = vec![Color::White; n];
    // The current path: node, index of the next successor to visit, line of the edge into it.
    let mut path: Vec<(usize, usize, usize)> = Vec::new();
    for root in 0..n {
        if color[root] != Color::White {
            continue;
        }
        color[root] = Color::Grey;
        path.push((root, 0, 0));
        while let Some(top) = path.last_mut() {
            let (v, next) = (top.0, top.1);
            match succ[v].get(next) {
                Some(&(s, line)) => {
                    top.1 += 1;
                    match color[s] {
                        Color::White => {
                            color[s] = Color::Grey;
                            path.push((s, 0, line));
                        }
                        Color::Grey => {
                            let at = path.iter().rposition(|p| p.0 == s).unwrap_or(0);
                            let nodes = path[at..].iter().map(|p| p.0).collect();
                            // Lines of the path's edges after `s`, plus the closing edge.
                            let last = path[at + 1..]
                                .iter()
                                .map(|p| p.2)
                                .chain([line])
                                .max()
                                .unwrap_or(line);
                            return Some((nodes, last));
                        }
                        Color::Black => {}
                    }
                }
                None => {
                    color[v] = Color::Black;
                    path.pop();
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_dropped_in_file_order() {
        let mut e = EdgeSet::new(Format::Salbp, 3);
        e.add(0, 1, 2);
        e.add(1, 2, 3);
        e.add(0, 1, 4);
        assert_eq!(e.finish(|i| i as u64 + 1), Ok(vec![(0, 1), (1, 2)]));
    }

    #[test]
    fn cycle_reported_at_its_last_written_edge() {
        let mut e = EdgeSet::new(Format::Salbp, 4);
        e.add(1, 2, 10);
        e.add(2, 3, 11);
        e.add(3, 1, 5);
        e.add(0, 1, 12);
        let err = e.finish(|i| i as u64 + 1).err();
        assert_eq!(
            err,
            Some(ImportError::new(
                Format::Salbp,
                11,
                ErrorKind::Cycle {
                    tasks: vec![2, 3, 4, 2]
                }
            ))
        );
    }

    #[test]
    fn long_chain_does_not_overflow() {
        let n = 200_000;
        let mut e = EdgeSet::new(Format::Salbp, n);
        for i in 0..n - 1 {
            e.add(i, i + 1, i + 2);
        }
        assert_eq!(e.finish(|i| i as u64).map(|v| v.len()), Ok(n - 1));
    }
}
