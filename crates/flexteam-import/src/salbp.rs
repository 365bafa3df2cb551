//! Scholl's SALBP `.IN2` files: the task count, one time per task, then `i,j` pairs up to `-1,-1`.
//!
//! Blank lines before the end mark are skipped (some copies have them); everything after
//! the end mark is free text (the data set's source, in German or English) and ignored.

use crate::error::{ErrorKind, Format, ImportError};
use crate::graph::{self, EdgeSet, Graph, MAX_TASKS};
use crate::lines::{self, Line};

const FORMAT: Format = Format::Salbp;

pub fn parse(data: &[u8]) -> Result<Graph, ImportError> {
    let file = lines::split(data);
    let mut it = file.lines.iter().filter(|l| !l.is_blank());
    let eof = |expected: &str| {
        ImportError::new(
            FORMAT,
            file.last,
            ErrorKind::Missing {
                what: expected.to_string(),
            },
        )
    };

    let first = it
        .next()
        .ok_or_else(|| eof("the task count on its first line"))?;
    let n = task_count(first)?;

    let mut times = Vec::new();
    for k in 1..=n {
        let what = || format!("the time of task {k} of {n}");
        let line = it.next().ok_or_else(|| eof(&what()))?;
        times.push(lines::uint(line.text).map_err(|e| {
            ImportError::expected(
                FORMAT,
                line.no,
                format!("{} (a whole number on a line of its own)", what()),
                lines::number_found(line.text, e),
            )
        })?);
    }

    let mut edges = EdgeSet::new(FORMAT, n as usize);
    loop {
        let line = it
            .next()
            .ok_or_else(|| eof("the end mark `-1,-1` after the precedence relations"))?;
        let Some((a, b)) = lines::pair(line.text) else {
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                "a precedence relation `i,j` or the end mark `-1,-1`",
                line.found(),
            ));
        };
        if (a, b) == (-1, -1) {
            break;
        }
        let a = task(a, n, line)?;
        let b = task(b, n, line)?;
        if a == b {
            return Err(ImportError::new(
                FORMAT,
                line.no,
                ErrorKind::SelfLoop { task: a },
            ));
        }
        edges.add(a as usize - 1, b as usize - 1, line.no);
    }
    Ok(Graph {
        format: FORMAT,
        numbers: (1..=n).collect(),
        times,
        edges: edges.finish(|i| i as u64 + 1)?,
        cycle_time: None,
    })
}

fn task_count(line: &Line) -> Result<u64, ImportError> {
    let n = graph::count(
        FORMAT,
        line,
        line.text,
        "the number of tasks (a whole number on the first line)",
        "tasks",
    )?;
    if n == 0 {
        return Err(ImportError::expected(
            FORMAT,
            line.no,
            "at least one task",
            "a task count of 0",
        ));
    }
    if n > MAX_TASKS {
        return Err(ImportError::new(
            FORMAT,
            line.no,
            ErrorKind::TooManyTasks {
                found: format!("{n} tasks"),
                max: MAX_TASKS,
            },
        ));
    }
    Ok(n)
}

fn task(v: i64, n: u64, line: &Line) -> Result<u64, ImportError> {
    match u64::try_from(v) {
        Ok(t) if (1..=n).contains(&t) => Ok(t),
        _ if v < 0 => Err(ImportError::expected(
            FORMAT,
            line.no,
            format!("task numbers from 1 to {n} (only the end mark is `-1,-1`)"),
            line.found(),
        )),
        _ => Err(ImportError::new(
            FORMAT,
            line.no,
            ErrorKind::UnknownTask { task: v, tasks: n },
        )),
    }
}
