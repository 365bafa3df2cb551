//! PSPLIB single-mode RCPSP files (`.sm`): jobs, their successors and durations.
//!
//! Read: the job count from the header, `PRECEDENCE RELATIONS:` (one row per job: number,
//! modes, successor count, successors), `REQUESTS/DURATIONS:` (number, mode, duration,
//! requests) and `RESOURCEAVAILABILITIES:` (its header and one row of values), which ends
//! the data; anything after it is ignored. Resources are checked as numbers but not kept:
//! flexteam's agents are the only resource.
//!
//! Job 1 is the dummy source and job n the dummy sink, both of duration 0: they are not
//! operations. Their edges are dropped, not bridged: a successor of the source simply has
//! no predecessor in the model, a predecessor of the sink no successor.

use crate::error::{ErrorKind, Format, ImportError};
use crate::graph::{self, EdgeSet, Graph, MAX_TASKS};
use crate::lines::{self, Line};

const FORMAT: Format = Format::Psplib;

/// The header line that gives the job count, up to its colon.
const JOBS_KEY: &[u8] = b"jobs (incl. supersource/sink )";

struct Cursor<'a> {
    lines: Vec<Line<'a>>,
    at: usize,
    last: usize,
}

impl<'a> Cursor<'a> {
    /// The next non-blank line, or an error naming what the file ends without.
    fn next(&mut self, what: &str) -> Result<Line<'a>, ImportError> {
        let line = self.lines.get(self.at).copied().ok_or_else(|| {
            ImportError::new(
                FORMAT,
                self.last,
                ErrorKind::Missing {
                    what: what.to_string(),
                },
            )
        })?;
        self.at += 1;
        Ok(line)
    }

    /// The next line that is not a row of stars (the files separate sections with them).
    fn next_after_stars(&mut self, what: &str) -> Result<Line<'a>, ImportError> {
        loop {
            let line = self.next(what)?;
            if !is_stars(&line) {
                return Ok(line);
            }
        }
    }
}

fn is_stars(line: &Line) -> bool {
    line.text.len() >= 3 && line.text.iter().all(|&b| b == b'*')
}

fn is_dashes(line: &Line) -> bool {
    line.text.len() >= 3 && line.text.iter().all(|&b| b == b'-')
}

fn heading(line: &Line, name: &str) -> bool {
    line.text.eq_ignore_ascii_case(name.as_bytes())
}

/// All tokens of a row as whole numbers.
fn numbers(line: &Line, what: &str) -> Result<Vec<u64>, ImportError> {
    line.tokens()
        .map(|t| {
            lines::uint(t).map_err(|e| {
                ImportError::expected(
                    FORMAT,
                    line.no,
                    format!("{what} (whole numbers only)"),
                    lines::number_found(t, e),
                )
            })
        })
        .collect()
}

pub fn parse(data: &[u8]) -> Result<Graph, ImportError> {
    let file = lines::split(data);
    let mut c = Cursor {
        lines: file.lines.into_iter().filter(|l| !l.is_blank()).collect(),
        at: 0,
        last: file.last,
    };

    // Header: only the job count matters; the rest (file names, horizon, project data) is free.
    let mut jobs: Option<(u64, usize)> = None;
    loop {
        let line = c.next("the section `PRECEDENCE RELATIONS:`")?;
        if heading(&line, "PRECEDENCE RELATIONS:") {
            break;
        }
        if line.text.len() > JOBS_KEY.len()
            && line.text[..JOBS_KEY.len()].eq_ignore_ascii_case(JOBS_KEY)
        {
            let value = line.text[JOBS_KEY.len()..].trim_ascii();
            let value = value.strip_prefix(b":").unwrap_or(value).trim_ascii();
            let n = graph::count(
                FORMAT,
                &line,
                value,
                "the number of jobs after `jobs (incl. supersource/sink ):`",
                "jobs",
            )?;
            jobs = Some((n, line.no));
        }
    }
    let Some((n, jobs_line)) = jobs else {
        return Err(ImportError::new(
            FORMAT,
            c.lines.get(c.at.saturating_sub(1)).map_or(c.last, |l| l.no),
            ErrorKind::Missing {
                what:
                    "the line `jobs (incl. supersource/sink ):  N` before `PRECEDENCE RELATIONS:`"
                        .into(),
            },
        ));
    };
    if n < 3 {
        return Err(ImportError::expected(
            FORMAT,
            jobs_line,
            "at least 3 jobs (the dummy source, one real job and the dummy sink)",
            format!("{n} jobs"),
        ));
    }
    if n - 2 > MAX_TASKS {
        return Err(ImportError::new(
            FORMAT,
            jobs_line,
            ErrorKind::TooManyTasks {
                found: format!("{} tasks", n - 2),
                max: MAX_TASKS,
            },
        ));
    }
    let real = |job: u64| job as usize - 2;

    column_header(&mut c, "the precedence table")?;
    let mut edges = EdgeSet::new(FORMAT, (n - 2) as usize);
    for job in 1..=n {
        let line = c.next(&format!("the precedence row of job {job} of {n}"))?;
        let row = numbers(&line, &format!("the precedence row of job {job}"))?;
        let [nr, modes, count, successors @ ..] = row.as_slice() else {
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                format!(
                    "the precedence row of job {job}: job number, modes, successor count, successors"
                ),
                line.found(),
            ));
        };
        row_number(&line, *nr, job)?;
        single_mode(&line, *modes != 1, &format!("job {job} has {modes} modes"))?;
        if *count != successors.len() as u64 {
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                format!(
                    "{count} successor{} of job {job}, as its successor count says",
                    if *count == 1 { "" } else { "s" }
                ),
                format!("{}", successors.len()),
            ));
        }
        if job == n && !successors.is_empty() {
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                format!("no successors of job {n}, the dummy sink"),
                format!("{}", successors.len()),
            ));
        }
        for &s in successors {
            if s == 0 || s > n {
                return Err(ImportError::new(
                    FORMAT,
                    line.no,
                    ErrorKind::UnknownTask {
                        task: s as i64,
                        tasks: n,
                    },
                ));
            }
            if s == job {
                return Err(ImportError::new(
                    FORMAT,
                    line.no,
                    ErrorKind::SelfLoop { task: s },
                ));
            }
            if s == 1 {
                return Err(ImportError::expected(
                    FORMAT,
                    line.no,
                    "successors other than job 1, the dummy source that precedes all jobs",
                    "job 1",
                ));
            }
            // The dummies' edges only say "first" and "last"; the model's start and goal say that.
            if job != 1 && s != n {
                edges.add(real(job), real(s), line.no);
            }
        }
    }

    let line = c.next_after_stars("the section `REQUESTS/DURATIONS:`")?;
    if !heading(&line, "REQUESTS/DURATIONS:") {
        return Err(ImportError::expected(
            FORMAT,
            line.no,
            "the section `REQUESTS/DURATIONS:` after the precedence table",
            line.found(),
        ));
    }
    column_header(&mut c, "the duration table")?;
    let mut times = Vec::new();
    for job in 1..=n {
        let mut line = c.next(&format!("the duration row of job {job} of {n}"))?;
        if job == 1 && is_dashes(&line) {
            line = c.next(&format!("the duration row of job {job} of {n}"))?;
        }
        let row = numbers(&line, &format!("the duration row of job {job}"))?;
        let [nr, mode, duration, _requests @ ..] = row.as_slice() else {
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                format!("the duration row of job {job}: job number, mode, duration, requests"),
                line.found(),
            ));
        };
        row_number(&line, *nr, job)?;
        single_mode(
            &line,
            *mode != 1,
            &format!("job {job} is given in mode {mode}"),
        )?;
        if (job == 1 || job == n) && *duration != 0 {
            let which = if job == 1 { "source" } else { "sink" };
            return Err(ImportError::expected(
                FORMAT,
                line.no,
                format!("duration 0 for job {job}, the dummy {which}"),
                format!("duration {duration}"),
            ));
        }
        if job != 1 && job != n {
            times.push(*duration);
        }
    }

    let line = c.next_after_stars("the section `RESOURCEAVAILABILITIES:`")?;
    if !heading(&line, "RESOURCEAVAILABILITIES:") {
        return Err(ImportError::expected(
            FORMAT,
            line.no,
            "the section `RESOURCEAVAILABILITIES:` after the duration table",
            line.found(),
        ));
    }
    // The header names the resources (`R 1  R 2 ...`); the row after it, their capacities,
    // is the last of the data.
    c.next("the resource names after `RESOURCEAVAILABILITIES:`")?;
    let line = c.next("the resource availabilities")?;
    let values = numbers(&line, "the resource availabilities")?;
    if values.is_empty() {
        return Err(ImportError::expected(
            FORMAT,
            line.no,
            "the resource availabilities",
            line.found(),
        ));
    }

    Ok(Graph {
        format: FORMAT,
        numbers: (2..n).collect(),
        times,
        edges: edges.finish(|i| i as u64 + 2)?,
        cycle_time: None,
    })
}

/// The table's column header (`jobnr. ...`), so that a missing one is not read as a row.
fn column_header(c: &mut Cursor, table: &str) -> Result<(), ImportError> {
    let line = c.next(&format!("the column header of {table}"))?;
    if line.text.len() < 5 || !line.text[..5].eq_ignore_ascii_case(b"jobnr") {
        return Err(ImportError::expected(
            FORMAT,
            line.no,
            format!("the column header of {table}, starting `jobnr.`"),
            line.found(),
        ));
    }
    Ok(())
}

fn row_number(line: &Line, nr: u64, job: u64) -> Result<(), ImportError> {
    if nr != job {
        return Err(ImportError::expected(
            FORMAT,
            line.no,
            format!("the row of job {job} (rows are in job order)"),
            format!("the row of job {nr}"),
        ));
    }
    Ok(())
}

/// Multi-mode instances (`.mm`) choose a duration per job; flexteam has no such choice.
fn single_mode(line: &Line, multi: bool, what: &str) -> Result<(), ImportError> {
    if multi {
        return Err(ImportError::new(
            FORMAT,
            line.no,
            ErrorKind::Unsupported {
                what: format!(
                    "{what}; only single-mode instances (`.sm`, every job in mode 1) can be imported"
                ),
            },
        ));
    }
    Ok(())
}
