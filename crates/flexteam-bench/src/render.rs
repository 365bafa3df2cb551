//! The tables as aligned text for a terminal and as Markdown (`docs/benchmarks.md`), from one column layout so the two always agree.

use crate::imported::{GraphRow, Imported};
use crate::stats::Stats;
use crate::table::{Metric, Table};
use crate::{Bench, HOW_TO_READ, Settings};
use std::fmt::Write;

/// `write!` into a `String`, which cannot fail.
macro_rules! w {
    ($out:expr, $($arg:tt)*) => {
        let _ = write!($out, $($arg)*);
    };
}

/// A table's cells before they are laid out: the first `left` columns are text (left
/// aligned), the rest numbers (right aligned).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    pub left: usize,
}

impl Grid {
    /// Columns padded to their widest cell, two spaces apart.
    pub fn text(&self) -> String {
        let cols = self.header.len();
        let mut width = vec![0usize; cols];
        for row in std::iter::once(&self.header).chain(&self.rows) {
            for (i, c) in row.iter().enumerate().take(cols) {
                width[i] = width[i].max(c.chars().count());
            }
        }
        let mut out = String::new();
        for row in std::iter::once(&self.header).chain(&self.rows) {
            let mut line = String::new();
            for (i, c) in row.iter().enumerate().take(cols) {
                if i > 0 {
                    line.push_str("  ");
                }
                let pad = width[i].saturating_sub(c.chars().count());
                if i < self.left {
                    line.push_str(c);
                    line.push_str(&" ".repeat(pad));
                } else {
                    line.push_str(&" ".repeat(pad));
                    line.push_str(c);
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }

    /// Rows turned into columns, for a terminal: a strategy per column instead of some twenty
    /// figures per row. A ratio's row (`×paper`) is indented under the figure it is of.
    pub fn transposed(&self) -> Grid {
        let cols = self.header.len();
        let header = std::iter::once(self.header.first().cloned().unwrap_or_default())
            .chain(
                self.rows
                    .iter()
                    .map(|r| r.first().cloned().unwrap_or_default()),
            )
            .collect();
        let rows = (1..cols)
            .map(|i| {
                let label = &self.header[i];
                let label = if label.starts_with('×') {
                    format!("  {label}")
                } else {
                    label.clone()
                };
                std::iter::once(label)
                    .chain(
                        self.rows
                            .iter()
                            .map(|r| r.get(i).cloned().unwrap_or_default()),
                    )
                    .collect()
            })
            .collect();
        Grid {
            header,
            rows,
            left: 1,
        }
    }

    /// The given columns, in this order; the first `left` of them are text. A column that
    /// is not there is left out.
    pub fn columns(&self, picked: &[usize], left: usize) -> Grid {
        let pick = |row: &Vec<String>| picked.iter().filter_map(|&i| row.get(i).cloned()).collect();
        Grid {
            header: pick(&self.header),
            rows: self.rows.iter().map(pick).collect(),
            left,
        }
    }

    /// A GitHub-flavoured Markdown table, numbers right aligned.
    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let line = |cells: &[String]| {
            let cells: Vec<String> = cells.iter().map(|c| md_cell(c)).collect();
            format!("| {} |\n", cells.join(" | "))
        };
        out.push_str(&line(&self.header));
        let rule: Vec<String> = (0..self.header.len())
            .map(|i| if i < self.left { "---" } else { "---:" }.to_string())
            .collect();
        out.push_str(&format!("|{}|\n", rule.join("|")));
        for row in &self.rows {
            out.push_str(&line(row));
        }
        out
    }
}

/// A cell's text made safe inside a Markdown table row.
fn md_cell(s: &str) -> String {
    s.replace('\\', "\\\\").replace('|', "\\|")
}

/// Seconds, one decimal.
pub fn secs(v: f64) -> String {
    format!("{:.1}", v + 0.0)
}

/// A count: whole, or one decimal when a median falls between two counts.
pub fn count(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// A ratio, two decimals; `∞` and `–` (no reference) spelled out.
pub fn ratio(r: Option<f64>) -> String {
    match r {
        None => "–".to_string(),
        Some(v) if v.is_infinite() => "∞".to_string(),
        Some(v) if v.is_nan() => "–".to_string(),
        Some(v) => format!("{:.2}", v + 0.0),
    }
}

/// `median (min–max)`, or the one value when they are all the same.
pub fn cell(stats: Option<Stats>, metric: Metric) -> String {
    let f = |v: f64| {
        if metric.is_seconds() {
            secs(v)
        } else {
            count(v)
        }
    };
    match stats {
        None => "–".to_string(),
        Some(s) if s.min == s.max => f(s.median),
        Some(s) => format!("{} ({}–{})", f(s.median), f(s.min), f(s.max)),
    }
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

/// `seeds 1..100`, or the list when it is not a range.
fn seeds(seeds: &[u64]) -> String {
    match (seeds.first(), seeds.last()) {
        (Some(a), Some(b)) if (b - a) as usize + 1 == seeds.len() && a != b => {
            format!("seeds {a}..{b}")
        }
        (Some(a), Some(b)) if a == b => format!("seed {a}"),
        _ => format!(
            "seeds {}",
            seeds
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The title of a table: `palletizing: 1 robot, 2 humans, seeds 1..100`.
pub fn title(t: &Table) -> String {
    format!(
        "{}: {}, {}, {}",
        t.task,
        plural(t.robots, "robot"),
        plural(t.humans, "human"),
        seeds(&t.seeds)
    )
}

/// A strategy-by-figure table's cells.
pub fn grid(t: &Table) -> Grid {
    let mut header: Vec<String> = [
        "strategy",
        "runs",
        "completed",
        "ended early",
        "stalled",
        "×paper",
    ]
    .map(String::from)
    .to_vec();
    for &m in &t.metrics {
        header.push(m.label().to_string());
        header.push("×paper".into());
        if m == Metric::Makespan {
            header.push("×oracle".into());
        }
    }
    let rows = t
        .rows
        .iter()
        .map(|r| {
            let mut row = vec![
                r.strategy.clone(),
                r.runs.to_string(),
                r.completed.to_string(),
                r.ended_early.to_string(),
                r.stalled.to_string(),
                ratio(r.stalled_vs_paper),
            ];
            for &m in &t.metrics {
                let f = r.figure(m);
                row.push(cell(f.and_then(|f| f.stats), m));
                row.push(ratio(f.and_then(|f| f.vs_paper)));
                if m == Metric::Makespan {
                    row.push(ratio(f.and_then(|f| f.vs_oracle)));
                }
            }
            row
        })
        .collect();
    Grid {
        header,
        rows,
        left: 1,
    }
}

/// How many of [`imported_grid`]'s columns, before the strategies' four each, describe the
/// graph and its yardsticks.
const IMPORTED_YARDSTICKS: usize = 9;

/// The imported graphs' cells: one row per graph and team size.
pub fn imported_grid(imp: &Imported) -> Grid {
    let mut header: Vec<String> = [
        "graph",
        "ops",
        "edges",
        "humans",
        "K",
        "critical path s",
        "work / K s",
        "lower bound s",
        "list schedule s",
    ]
    .map(String::from)
    .to_vec();
    for s in &imp.strategies {
        header.push(format!("{s} s"));
        header.push("×bound".into());
        header.push("×list".into());
        header.push("completed".into());
    }
    let rows = imp.rows.iter().map(|r| imported_row(r, imp)).collect();
    Grid {
        header,
        rows,
        left: 1,
    }
}

fn imported_row(r: &GraphRow, imp: &Imported) -> Vec<String> {
    let y = &r.yardsticks;
    let mut row = vec![
        r.file.clone(),
        y.operations.to_string(),
        y.edges.to_string(),
        r.humans.to_string(),
        y.agents.to_string(),
        secs(y.critical_path_s),
        secs(y.total_work_s / y.agents.max(1) as f64),
        secs(y.lower_bound_s),
        secs(y.list_schedule_s),
    ];
    for s in &imp.strategies {
        match r.results.iter().find(|m| &m.strategy == s) {
            Some(m) => {
                row.push(cell(m.makespan, Metric::Makespan));
                row.push(ratio(m.vs_lower_bound));
                row.push(ratio(m.vs_list_schedule));
                row.push(if m.ended_early > 0 {
                    format!("{}/{} ({} early)", m.completed, m.runs, m.ended_early)
                } else {
                    format!("{}/{}", m.completed, m.runs)
                });
            }
            None => row.extend(["–", "–", "–", "–"].map(String::from)),
        }
    }
    row
}

/// `0, 1, 2 humans`, `1 human`.
fn humans_list(humans: &[usize]) -> String {
    let list: Vec<String> = humans.iter().map(usize::to_string).collect();
    let word = if humans == [1] { "human" } else { "humans" };
    format!("{} {word}", list.join(", "))
}

/// What the imported section measures, in sentences.
pub fn imported_notes(imp: &Imported) -> Vec<String> {
    vec![
        format!(
            "Every graph in `{}`, imported with its task times as duration hints (1 time unit = 1 s), run with 1 robot and {}, seeds 1..{}.",
            imp.dir,
            humans_list(&imp.humans),
            imp.seeds
        ),
        "K = 1 + humans agents. Lower bound = max(critical path, total work / K); list schedule = a centralized, omniscient list schedule of K agents with critical-path priority (`flexteam schedule`).".to_string(),
        imp.timing.describe(),
        "Each makespan cell is the median (min–max) over the seeds; ×bound and ×list are the median makespan over the lower bound and over the list schedule; completed counts the runs that completed, and how many of them ended early.".to_string(),
        "Published task times are abstract units, here seconds, often hundreds or thousands of them, so each graph's runs stall only after 120 s plus 3 times its longest operation without a completion, and stop at 3600 s plus 3 times its total work.".to_string(),
    ]
}

/// The text `flexteam bench` prints: every table, the imported section, how to read them.
pub fn text(b: &Bench) -> String {
    let mut out = String::new();
    for t in &b.tables {
        w!(out, "{}\n", title(t));
        out.push_str(&grid(t).transposed().text());
        out.push('\n');
    }
    if let Some(imp) = &b.imported {
        w!(
            out,
            "imported graphs: 1 robot, {}, {}\n",
            humans_list(&imp.humans),
            seeds(&(1..=imp.seeds).collect::<Vec<_>>())
        );
        // One table of some twenty-five columns would be too wide for a terminal: the
        // yardsticks, then a table per strategy.
        let grid = imported_grid(imp);
        out.push_str(
            &grid
                .columns(&(0..IMPORTED_YARDSTICKS).collect::<Vec<_>>(), 1)
                .text(),
        );
        for k in 0..imp.strategies.len() {
            let first = IMPORTED_YARDSTICKS + 4 * k;
            out.push('\n');
            out.push_str(
                &grid
                    .columns(&[0, 3, first, first + 1, first + 2, first + 3], 1)
                    .text(),
            );
        }
        for n in imported_notes(imp) {
            w!(out, "  {}\n", n.replace('`', ""));
        }
        out.push('\n');
    }
    for n in HOW_TO_READ {
        w!(out, "{}\n", n.replace('`', ""));
    }
    out
}

/// The settings as a Markdown list (and the HTML page's list): machine-independent.
pub fn settings_lines(s: &Settings) -> Vec<String> {
    let tasks: Vec<String> = s
        .tasks
        .iter()
        .map(|t| format!("`{}` ({})", t.file, t.task))
        .collect();
    vec![
        format!(
            "Tasks: {}.",
            if tasks.is_empty() {
                "none".to_string()
            } else {
                tasks.join(", ")
            }
        ),
        format!("Strategies: {}.", s.strategies.join(", ")),
        format!(
            "Team: {} with the simulator's default timing, and {} (pace 1, present throughout, no preferences).",
            plural(s.robots, "robot"),
            humans_list(&s.humans)
        ),
        format!(
            "Seeds: 1..{}, the same for every strategy and team size.",
            s.seeds
        ),
        format!(
            "A run stalls after {} s without a completed operation and stops at {} s.",
            count(s.stall_after_s),
            count(s.max_time_s)
        ),
    ]
}

/// `docs/benchmarks.md`: a header with the command, the settings, every table.
pub fn markdown(b: &Bench) -> String {
    let s = &b.settings;
    let mut out = String::new();
    out.push_str("# Benchmarks\n\n");
    out.push_str("<!-- Generated by `flexteam bench --markdown`: do not edit by hand; regenerate it with the command below. -->\n\n");
    w!(out, "Generated by `{}`.\n\n", s.command);
    w!(
        out,
        "regenerate with: `{}` (in the workspace root; without an installed `flexteam`, write `cargo run --release -p flexteam-cli --` for `flexteam`)\n\n",
        s.regenerate
    );
    out.push_str("## Settings\n\n");
    for l in settings_lines(s) {
        w!(out, "- {l}\n");
    }
    out.push_str("\n## How to read the tables\n\n");
    for n in HOW_TO_READ {
        w!(out, "- {n}\n");
    }
    let mut task: Option<&str> = None;
    for t in &b.tables {
        if task != Some(t.task.as_str()) {
            w!(out, "\n## {}\n", t.task);
            task = Some(&t.task);
        }
        w!(out, "\n### {}\n\n", title(t));
        out.push_str(&grid(t).markdown());
    }
    if let Some(imp) = &b.imported {
        out.push_str("\n## Imported graphs\n\n");
        for n in imported_notes(imp) {
            w!(out, "- {n}\n");
        }
        out.push('\n');
        out.push_str(&imported_grid(imp).markdown());
    }
    out
}
