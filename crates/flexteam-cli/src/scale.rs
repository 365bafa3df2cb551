//! `flexteam bench --scale`: `memory` on generated tasks of growing size, for time, peak memory and the coordination agent's time per step.
//!
//! Each size runs in a child process of its own (`--scale-child`, hidden), one after
//! the other, so that its peak resident memory is its own and the timings are not shared
//! with another run. The child generates the palletizing task (`flexteam new palletizing`)
//! with half as many bottles as operations, writes it as XML and reads it back as a user's
//! file would be, simulates it with `memory` and reports what it measured as one JSON line.
//!
//! The table of a generated task grows with the square root of its bottles; the robot's
//! speed grows with it, so that crossing the table takes as long as on the 8-operation
//! example and every size asks the same of the world model's ageing (beliefs live 30 s).

use crate::{files, stdout};
use anyhow::{Context, Result, bail};
use flexteam_model::{Registry, generate, write};
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate_timed};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Bottles of the bundled palletizing example, whose table the robot speed is scaled to.
const EXAMPLE_BOTTLES: f64 = 4.0;
/// The simulator's default robot speed, m/s.
const BASE_SPEED: f64 = 0.5;
/// Team sizes measured: the robot alone, and with two humans.
pub const TEAMS: [usize; 2] = [0, 2];
/// The largest size accepted: a bigger one is a typo (a million operations need gigabytes).
pub const MAX_OPS: usize = 1_000_000;

/// What one child measured.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Measured {
    pub operations: usize,
    pub humans: usize,
    /// Generating the task and writing it as XML.
    pub generate_s: f64,
    /// Reading, checking and preparing the XML (what `flexteam check` does, and the cell).
    pub load_s: f64,
    /// The whole simulation, rendering and perception included: wall time, and the
    /// process's CPU time (steadier on a loaded machine).
    pub simulate_s: f64,
    pub simulate_cpu_s: f64,
    /// Coordinator steps (calls of `next`) and their total time.
    pub decisions: u64,
    pub decision_s: f64,
    /// VmHWM of the child process at its end, KiB.
    pub peak_rss_kib: u64,
    pub completed: bool,
    pub makespan_s: f64,
    pub sensor_ops: u64,
    pub robot_ops: u64,
}

impl Measured {
    fn decision_us(&self) -> f64 {
        if self.decisions == 0 {
            0.0
        } else {
            self.decision_s * 1e6 / self.decisions as f64
        }
    }
}

/// The CPU time of the thread that runs the simulation: what a decision costs, whatever
/// else the machine is doing (2 cores shared with builds give wall times 2-3 times longer).
fn clock() -> Duration {
    cpu_time::ThreadTime::try_now().map_or(Duration::ZERO, |t| t.as_duration())
}

/// This process's CPU time so far.
fn process_cpu() -> Duration {
    cpu_time::ProcessTime::try_now().map_or(Duration::ZERO, |t| t.as_duration())
}

/// `--scale`'s sizes (a newtype: clap would take a bare `Vec` for a repeated option).
#[derive(Debug, Clone, PartialEq)]
pub struct Sizes(pub Vec<usize>);

/// Parses `--scale 1000,10000`: even operation counts from 2 to [`MAX_OPS`].
pub fn parse_sizes(list: &str) -> Result<Sizes, String> {
    let mut out = Vec::new();
    for item in list.split(',').map(str::trim) {
        let n: usize = item.parse().map_err(|_| {
            format!("`{item}` is not a number of operations (example: --scale 1000,10000,100000)")
        })?;
        if n < 2 || !n.is_multiple_of(2) || n > MAX_OPS {
            return Err(format!(
                "{n}: the generated task has two operations a bottle, so give an even number from 2 to {MAX_OPS}"
            ));
        }
        if !out.contains(&n) {
            out.push(n);
        }
    }
    Ok(Sizes(out))
}

/// The child: one size, one team; prints one JSON line.
pub fn child(operations: usize, humans: usize, registry: &Registry) -> Result<u8> {
    let bottles = operations / 2;
    let t = Instant::now();
    let task = generate::palletizing(bottles, false);
    let xml = write::to_xml(&task);
    let generate_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let model = flexteam_model::load(&xml, registry)
        .map_err(|e| anyhow::anyhow!("the generated task is invalid: {e}"))?;
    let cell = Cell::new(&model, registry).context("preparing the simulated cell")?;
    let load_s = t.elapsed().as_secs_f64();

    let mut scenario = Scenario::team(humans, 1);
    scenario.max_time_s = f64::MAX;
    scenario.stall_after_s = f64::MAX;
    let speed = BASE_SPEED * (bottles as f64 / EXAMPLE_BOTTLES).sqrt().max(1.0);
    for r in &mut scenario.robots {
        r.speed = speed;
    }
    let options = RunOptions {
        trace: false,
        images: false,
        ..RunOptions::default()
    };
    let t = Instant::now();
    let cpu = process_cpu();
    let (run, timing) = simulate_timed(&cell, &scenario, Strategy::Memory, 1, &options, clock)
        .context("simulating the generated task")?;
    let simulate_s = t.elapsed().as_secs_f64();
    let simulate_cpu_s = process_cpu().saturating_sub(cpu).as_secs_f64();
    let robot_ops = run
        .report
        .done_by
        .0
        .iter()
        .filter(|(agent, _)| agent.starts_with("robot"))
        .map(|(_, n)| n)
        .sum();
    let measured = Measured {
        operations: task.operations.len(),
        humans,
        generate_s,
        load_s,
        simulate_s,
        simulate_cpu_s,
        decisions: timing.decisions,
        decision_s: timing.total.as_secs_f64(),
        peak_rss_kib: peak_rss_kib().unwrap_or(0),
        completed: run.report.completed,
        makespan_s: run.report.makespan_s,
        sensor_ops: run.report.sensor_ops,
        robot_ops,
    };
    stdout(&format!("{}\n", serde_json::to_string(&measured)?))?;
    Ok(0)
}

/// The peak resident set size of this process (Linux's VmHWM); `None` elsewhere.
fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The parent: every size and team in a child of its own; prints (and writes) the table.
/// Output files were checked by the caller before anything runs.
pub fn run(sizes: &[usize], json: bool, markdown: Option<&Path>, force: bool) -> Result<u8> {
    let exe = std::env::current_exe().context("finding the flexteam binary to run each size")?;
    let mut rows: Vec<Measured> = Vec::new();
    for &n in sizes {
        for humans in TEAMS {
            crate::stderr(&format!("scale: {n} operations, {humans} humans ...\n"));
            let out = Command::new(&exe)
                .args(["bench", "--scale-child", &n.to_string()])
                .args(["--scale-humans", &humans.to_string()])
                .output()
                .with_context(|| format!("running {}", exe.display()))?;
            if !out.status.success() {
                bail!(
                    "the run of {n} operations with {humans} humans failed ({}): {}",
                    out.status,
                    String::from_utf8_lossy(&out.stderr).trim()
                );
            }
            let line = String::from_utf8_lossy(&out.stdout);
            let m: Measured = serde_json::from_str(line.trim())
                .with_context(|| format!("reading what the run of {n} operations measured"))?;
            rows.push(m);
        }
    }
    if json {
        stdout(&format!("{}\n", serde_json::to_string_pretty(&rows)?))?;
    } else {
        stdout(&table(&rows, false))?;
    }
    if let Some(path) = markdown {
        let mut doc = String::from("# Scaling\n\n");
        doc.push_str(
            "<!-- Generated by `flexteam bench --scale`: do not edit by hand; regenerate it with the command below. -->\n\n",
        );
        let list: Vec<String> = sizes.iter().map(|n| n.to_string()).collect();
        let _ = writeln!(
            doc,
            "Generated by `flexteam bench --scale {} --markdown {} --force` on this machine: \
             wall-clock figures depend on it; compare the ratios, which are within one run.\n",
            list.join(","),
            path.display()
        );
        doc.push_str(&table(&rows, true));
        files::write_new(path, doc.as_bytes(), force)?;
    }
    Ok(0)
}

/// The table, as text or Markdown, with ratios to the smallest size of the same team.
fn table(rows: &[Measured], markdown: bool) -> String {
    let mut out = String::new();
    if markdown {
        out.push_str(
            "- Task: `flexteam new palletizing` with half as many bottles as operations; 1 robot \
             (strategy `memory`, its speed scaled with the table so that crossing it takes as long \
             as on the bundled example) and 0 or 2 humans; seed 1; no time limit.\n\
             - load: reading, checking and preparing the XML; simulate: the whole run, images \
             rendered and classified (wall time); per op: the run's CPU time over its operations, \
             and ×: that over the smallest size's (1.00 is linear growth).\n\
             - decision: the mean CPU time of one step of the coordination agent (a call of `next`).\n\
             - peak RSS: the process's high-water mark (VmHWM), all of it: model, cell, run.\n\n",
        );
        out.push_str(
            "| operations | humans | completed | robot ops | sensor ops | load s | simulate s | per op ms | × | decision µs | steps | peak RSS MiB | KiB per op | × |\n",
        );
        out.push_str("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    } else {
        out.push_str(&format!(
            "{:>10} {:>6} {:>9} {:>9} {:>10} {:>8} {:>10} {:>9} {:>6} {:>11} {:>10} {:>9} {:>8} {:>6}\n",
            "operations",
            "humans",
            "completed",
            "robot ops",
            "sensor ops",
            "load s",
            "simulate s",
            "per op ms",
            "x",
            "decision us",
            "steps",
            "peak MiB",
            "KiB/op",
            "x"
        ));
    }
    for m in rows {
        let base = rows
            .iter()
            .filter(|b| b.humans == m.humans)
            .min_by_key(|b| b.operations)
            .unwrap_or(m);
        let per_op = |r: &Measured| r.simulate_cpu_s / r.operations.max(1) as f64;
        let kib_op = |r: &Measured| r.peak_rss_kib as f64 / r.operations.max(1) as f64;
        let time_ratio = per_op(m) / per_op(base).max(f64::MIN_POSITIVE);
        let mem_ratio = kib_op(m) / kib_op(base).max(f64::MIN_POSITIVE);
        let cells = [
            m.operations.to_string(),
            m.humans.to_string(),
            if m.completed { "yes" } else { "no" }.to_string(),
            m.robot_ops.to_string(),
            m.sensor_ops.to_string(),
            format!("{:.3}", m.load_s),
            format!("{:.3}", m.simulate_s),
            format!("{:.4}", per_op(m) * 1e3),
            format!("{time_ratio:.2}"),
            format!("{:.2}", m.decision_us()),
            m.decisions.to_string(),
            format!("{:.1}", m.peak_rss_kib as f64 / 1024.0),
            format!("{:.2}", kib_op(m)),
            format!("{mem_ratio:.2}"),
        ];
        if markdown {
            let _ = writeln!(out, "| {} |", cells.join(" | "));
        } else {
            let widths = [10, 6, 9, 9, 10, 8, 10, 9, 6, 11, 10, 9, 8, 6];
            let line: Vec<String> = cells
                .iter()
                .zip(widths)
                .map(|(c, w)| format!("{c:>w$}"))
                .collect();
            let _ = writeln!(out, "{}", line.join(" "));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_checked() {
        assert_eq!(
            parse_sizes("1000, 10000,1000"),
            Ok(Sizes(vec![1000, 10000]))
        );
        for bad in ["", "x", "3", "0", "2000000", "1000,-2"] {
            let e = parse_sizes(bad).expect_err(bad);
            assert!(e.contains("--scale") || e.contains("even"), "{bad}: {e}");
        }
    }

    #[test]
    fn ratios_are_to_the_smallest_size_of_the_same_team() {
        let m = |operations: usize, humans: usize, simulate_s: f64, rss: u64| Measured {
            operations,
            humans,
            generate_s: 0.0,
            load_s: 0.0,
            simulate_s,
            simulate_cpu_s: simulate_s,
            decisions: 10,
            decision_s: 1e-5,
            peak_rss_kib: rss,
            completed: true,
            makespan_s: 1.0,
            sensor_ops: 1,
            robot_ops: 1,
        };
        let rows = [
            m(1000, 0, 1.0, 1000),
            m(10000, 0, 20.0, 10000),
            m(1000, 2, 1.0, 1000),
        ];
        let text = table(&rows, true);
        let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("| 1")).collect();
        assert_eq!(lines.len(), 3, "{text}");
        // 10x the operations in 20x the time: 2.00 per op; memory linear: 1.00.
        assert!(lines[1].contains("| 2.00 |"), "{}", lines[1]);
        assert!(lines[1].ends_with("| 1.00 |"), "{}", lines[1]);
        assert!(lines[1].contains("| 1.00 |"), "{}", lines[1]);
    }
}
