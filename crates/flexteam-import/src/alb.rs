//! Otto et al.'s SALBP `.alb` files: tagged blocks, from `<number of tasks>` to `<end>`.
//!
//! Blocks may come in any order and each at most once; blank lines are skipped; an unknown
//! tag is an error rather than skipped, so that a misspelt `<task times>` cannot silently
//! lose data. Everything after `<end>` is ignored.

use crate::error::{ErrorKind, Format, ImportError};
use crate::graph::{self, EdgeSet, Graph, MAX_TASKS};
use crate::lines::{self, Line};

const FORMAT: Format = Format::Alb;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Block {
    Tasks,
    CycleTime,
    OrderStrength,
    Times,
    Relations,
    End,
}

const BLOCKS: &[(&str, Block)] = &[
    ("number of tasks", Block::Tasks),
    ("cycle time", Block::CycleTime),
    ("order strength", Block::OrderStrength),
    ("task times", Block::Times),
    ("precedence relations", Block::Relations),
    ("end", Block::End),
];

fn tag<'a>(line: &Line<'a>) -> Option<&'a [u8]> {
    line.text.strip_prefix(b"<")?.strip_suffix(b">")
}

fn block_of(name: &[u8]) -> Option<Block> {
    BLOCKS
        .iter()
        .find(|(n, _)| n.as_bytes().eq_ignore_ascii_case(name.trim_ascii()))
        .map(|&(_, b)| b)
}

fn tag_list() -> String {
    let names: Vec<String> = BLOCKS.iter().map(|(n, _)| format!("<{n}>")).collect();
    names.join(", ")
}

pub fn parse(data: &[u8]) -> Result<Graph, ImportError> {
    let file = lines::split(data);
    let mut n: Option<(u64, usize)> = None;
    let mut cycle_time: Option<u64> = None;
    let mut times: Vec<(u64, u64, usize)> = Vec::new();
    let mut pairs: Vec<(i64, i64, usize)> = Vec::new();
    // Where each block's tag was, to name the first one when it is repeated.
    let mut seen: Vec<(Block, usize)> = Vec::new();
    let mut current: Option<(Block, usize)> = None;
    // Lines of the current single-value block so far.
    let mut values = 0usize;
    let mut ended = false;

    for line in file.lines.iter().filter(|l| !l.is_blank()) {
        if let Some(name) = tag(line) {
            let Some(block) = block_of(name) else {
                return Err(ImportError::expected(
                    FORMAT,
                    line.no,
                    format!("one of the tags {}", tag_list()),
                    line.found(),
                ));
            };
            finish_single(current, values, line)?;
            if let Some(&(_, first_line)) = seen.iter().find(|(b, _)| *b == block) {
                return Err(ImportError::new(
                    FORMAT,
                    line.no,
                    ErrorKind::Duplicate {
                        what: line.found(),
                        first_line,
                    },
                ));
            }
            seen.push((block, line.no));
            if block == Block::End {
                ended = true;
                break;
            }
            current = Some((block, line.no));
            values = 0;
            continue;
        }
        let Some((block, _)) = current else {
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                "the first tag, `<number of tasks>`",
                line.found(),
            ));
        };
        match block {
            Block::Tasks | Block::CycleTime | Block::OrderStrength if values > 0 => {
                return Err(ImportError::expected(
                    FORMAT,
                    line.no,
                    "the next tag (this block holds a single value)",
                    line.found(),
                ));
            }
            Block::Tasks => {
                let v = graph::count(
                    FORMAT,
                    line,
                    line.text,
                    "the number of tasks (a whole number)",
                    "tasks",
                )?;
                if v == 0 {
                    return Err(ImportError::expected(
                        FORMAT,
                        line.no,
                        "at least one task",
                        "a task count of 0",
                    ));
                }
                if v > MAX_TASKS {
                    return Err(ImportError::new(
                        FORMAT,
                        line.no,
                        ErrorKind::TooManyTasks {
                            found: format!("{v} tasks"),
                            max: MAX_TASKS,
                        },
                    ));
                }
                n = Some((v, line.no));
            }
            Block::CycleTime => cycle_time = Some(number(line, "the cycle time (a whole number)")?),
            Block::OrderStrength => {
                // Published with a decimal comma (`0,268`); only checked, flexteam has no use for it.
                let text = String::from_utf8_lossy(line.text).replace(',', ".");
                if !text.parse::<f64>().is_ok_and(|v| v.is_finite() && v >= 0.0) {
                    return Err(ImportError::expected(
                        FORMAT,
                        line.no,
                        "the order strength (a decimal number such as `0,268`)",
                        line.found(),
                    ));
                }
            }
            Block::Times => {
                let mut tokens = line.tokens();
                let (Some(id), Some(time), None) = (tokens.next(), tokens.next(), tokens.next())
                else {
                    return Err(ImportError::expected(
                        FORMAT,
                        line.no,
                        "a task number and its time, such as `1 142`",
                        line.found(),
                    ));
                };
                let id = lines::uint(id).map_err(|e| {
                    ImportError::expected(
                        FORMAT,
                        line.no,
                        "a task number (a whole number from 1)",
                        lines::number_found(id, e),
                    )
                })?;
                let time = lines::uint(time).map_err(|e| {
                    ImportError::expected(
                        FORMAT,
                        line.no,
                        "a task time (a whole number)",
                        lines::number_found(time, e),
                    )
                })?;
                times.push((id, time, line.no));
            }
            Block::Relations => {
                let Some((a, b)) = lines::pair(line.text) else {
                    return Err(ImportError::expected(
                        FORMAT,
                        line.no,
                        "a precedence relation `i,j` or the next tag",
                        line.found(),
                    ));
                };
                pairs.push((a, b, line.no));
            }
            Block::End => {}
        }
        values += 1;
    }

    let eof = |what: &str| {
        ImportError::new(
            FORMAT,
            file.last,
            ErrorKind::Missing {
                what: what.to_string(),
            },
        )
    };
    if !ended {
        // The last block may be a single-value block left empty.
        if let Some(line) = file.lines.iter().rev().find(|l| !l.is_blank()) {
            finish_single(current, values, line)?;
        }
        return Err(eof("the end tag `<end>`"));
    }
    let Some((n, _)) = n else {
        return Err(eof("the block `<number of tasks>`"));
    };
    let Some(&(_, times_line)) = seen.iter().find(|(b, _)| *b == Block::Times) else {
        return Err(eof("the block `<task times>`"));
    };
    if !seen.iter().any(|(b, _)| *b == Block::Relations) {
        return Err(eof("the block `<precedence relations>`"));
    }

    // Every task exactly once. Checked by sorting what the file gives, so that nothing is
    // allocated in proportion to a claimed task count.
    if let Some(&(id, _, line)) = times.iter().find(|t| t.0 == 0 || t.0 > n) {
        return Err(ImportError::new(
            FORMAT,
            line,
            ErrorKind::UnknownTask {
                task: id as i64,
                tasks: n,
            },
        ));
    }
    let mut order: Vec<usize> = (0..times.len()).collect();
    order.sort_by_key(|&i| (times[i].0, times[i].2));
    if let Some(w) = order.windows(2).find(|w| times[w[0]].0 == times[w[1]].0) {
        let (first, again) = (times[w[0]], times[w[1]]);
        return Err(ImportError::new(
            FORMAT,
            again.2,
            ErrorKind::Duplicate {
                what: format!("the time of task {}", again.0),
                first_line: first.2,
            },
        ));
    }
    let by_task: Vec<u64> = order.iter().map(|&i| times[i].1).collect();
    if by_task.len() as u64 != n {
        // Sorted and without repeats, so the first number out of step is the first missing.
        let missing = order
            .iter()
            .zip(1u64..)
            .find(|&(&i, k)| times[i].0 != k)
            .map_or(by_task.len() as u64 + 1, |(_, k)| k);
        return Err(ImportError::expected(
            FORMAT,
            times_line,
            format!("a time for every task from 1 to {n} in this block"),
            format!("no time for task {missing}"),
        ));
    }

    let mut edges = EdgeSet::new(FORMAT, by_task.len());
    for &(a, b, line) in &pairs {
        let a = task(a, n, line)?;
        let b = task(b, n, line)?;
        if a == b {
            return Err(ImportError::new(
                FORMAT,
                line,
                ErrorKind::SelfLoop { task: a },
            ));
        }
        edges.add(a as usize - 1, b as usize - 1, line);
    }
    Ok(Graph {
        format: FORMAT,
        numbers: (1..=n).collect(),
        times: by_task,
        edges: edges.finish(|i| i as u64 + 1)?,
        cycle_time,
    })
}

/// A single-value block must have had its value by the time the next tag comes.
fn finish_single(
    current: Option<(Block, usize)>,
    values: usize,
    next: &Line,
) -> Result<(), ImportError> {
    match current {
        Some((block @ (Block::Tasks | Block::CycleTime | Block::OrderStrength), tag_line))
            if values == 0 =>
        {
            let what = BLOCKS
                .iter()
                .find(|(_, b)| *b == block)
                .map_or("", |(n, _)| n);
            Err(ImportError::expected(
                FORMAT,
                next.no,
                format!("the value of `<{what}>` (tag on line {tag_line})"),
                next.found(),
            ))
        }
        _ => Ok(()),
    }
}

fn number(line: &Line, what: &str) -> Result<u64, ImportError> {
    lines::uint(line.text).map_err(|e| {
        ImportError::expected(FORMAT, line.no, what, lines::number_found(line.text, e))
    })
}

fn task(v: i64, n: u64, line: usize) -> Result<u64, ImportError> {
    match u64::try_from(v) {
        Ok(t) if (1..=n).contains(&t) => Ok(t),
        _ => Err(ImportError::new(
            FORMAT,
            line,
            ErrorKind::UnknownTask { task: v, tasks: n },
        )),
    }
}
