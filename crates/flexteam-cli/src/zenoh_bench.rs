//! `flexteam bench --zenoh`: the coordination round trip over Zenoh on loopback, and how many robots one cell handles before the coordination overhead exceeds 1 % of robot time.

use crate::{files, stdout};
use anyhow::{Result, bail};
use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};
use flexteam_zenoh::latency;
use std::fmt::Write;
use std::path::Path;

/// Dispatches per robot per team size.
const ACTIONS: usize = 50;
/// Robots in the benchmark move this many times faster than palletizing's: a heavier
/// load than a real cell's, so the figures are on the safe side.
const SPEEDUP: f64 = 10.0;

/// `--zenoh`, parsed.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotCounts(pub Vec<usize>);

pub fn parse_robots(list: &str) -> Result<RobotCounts, String> {
    let mut out = Vec::new();
    for item in list.split(',').map(str::trim) {
        let n: usize = item.parse().map_err(|_| {
            format!("`{item}` is not a number of robots (example: --zenoh 1,2,4,8)")
        })?;
        if !(1..=64).contains(&n) {
            return Err(format!("{n} robots: give 1 to 64"));
        }
        if !out.contains(&n) {
            out.push(n);
        }
    }
    Ok(RobotCounts(out))
}

/// The robot's own time per action (sensor or task operation), seconds, and the share of
/// actions that are task operations (which claim first): palletizing, one robot, no
/// people, `memory`; what the coordination overhead is compared with.
fn robot_seconds_per_action(registry: &Registry) -> Result<(f64, f64)> {
    let xml = flexteam_model::write::to_xml(&flexteam_model::generate::palletizing(4, false));
    let model = flexteam_model::load(&xml, registry)?;
    let cell = Cell::new(&model, registry)?;
    let run = simulate(
        &cell,
        &Scenario::team(0, 1),
        Strategy::Memory,
        1,
        &RunOptions::default(),
    )?;
    let r = &run.report;
    let busy = r.robot_time_s.executing + r.robot_time_s.sensing;
    let actions = r.sensor_ops as f64 + r.operations as f64;
    if actions == 0.0 {
        bail!("the reference run did nothing");
    }
    Ok((busy / actions, r.operations as f64 / actions))
}

pub fn run(
    robots: &[usize],
    markdown: Option<&Path>,
    force: bool,
    registry: &Registry,
) -> Result<u8> {
    let (per_action, executes) = robot_seconds_per_action(registry)?;
    let mut rows = Vec::new();
    for (i, &n) in robots.iter().enumerate() {
        let port = 17_900 + (std::process::id() % 50) as u16 * 2 + i as u16 * 100;
        let pace = std::time::Duration::from_secs_f64(per_action / SPEEDUP);
        let l = latency::measure(n, ACTIONS, pace, port)?;
        crate::stderr(&format!(
            "{n} robots: round trip median {:.0} µs, claim median {:.0} µs\n",
            l.round_trip.median_us, l.claim.median_us
        ));
        rows.push(l);
    }
    let mut md = String::new();
    let _ = writeln!(
        md,
        "| robots | round trip median (µs) | p90 | max | claim median (µs) | p90 | shared observations per action | overhead per action (% of robot time) |"
    );
    let _ = writeln!(md, "|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut limit = None;
    for l in &rows {
        // Every action is a round trip; a task operation also a claim.
        let overhead_s = (l.round_trip.median_us + executes * l.claim.median_us) / 1e6;
        let pct = 100.0 * overhead_s / per_action;
        if pct > 1.0 && limit.is_none() {
            limit = Some(l.robots);
        }
        let _ = writeln!(
            md,
            "| {} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.1} | {:.3} |",
            l.robots,
            l.round_trip.median_us,
            l.round_trip.p90_us,
            l.round_trip.max_us,
            l.claim.median_us,
            l.claim.p90_us,
            l.shared_per_action,
            pct
        );
    }
    let verdict = match limit {
        Some(n) => format!("The overhead first exceeds 1 % of robot time at {n} robots."),
        None => format!(
            "The overhead stays under 1 % of robot time up to {} robots, the most measured.",
            robots.iter().max().copied().unwrap_or(0)
        ),
    };
    let text = format!(
        "Each robot: its own coordinator session and echo hardware session on loopback, {ACTIONS} dispatches (claim, command, result) at the same time as the others, each started {SPEEDUP}× sooner after the last than a robot of palletizing would (its robot time per action: {per_action:.2} s, busy time / actions, one robot, `memory`); the hardware answers at once and shares an observation per command with every robot. The overhead is the median round trip plus, for the {:.0} % of actions that are task operations, the median claim (a token, a question to the hub's claim arbiter and, after the result, the release), as a share of the robot time per action.\n\n{md}\n{verdict}\n",
        100.0 * executes
    );
    stdout(&text)?;
    if let Some(p) = markdown {
        let doc = format!(
            "# Coordination over Zenoh\n\nGenerated by `flexteam bench --zenoh {} --markdown {}`; do not edit by hand.\n\n{text}",
            robots
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(","),
            p.display()
        );
        files::write_new(p, doc.as_bytes(), force)?;
    }
    Ok(0)
}
