//! `flexteam schedule`: the yardsticks for a team on a task model: critical path, total work, the lower bound for K equal agents and a centralized list schedule.
//!
//! Durations: an operation's `robot-duration-s` hint, else its `human-duration-s` hint
//! (the K agents are equal, so one number each), else an estimate from the robot's timing
//! in the simulator's defaults: pick-and-place = 2 x 1.0 s grasp/release + the distance
//! from `from` to `to` at 0.5 m/s; stamp (and any other template) = 2.0 s.

use crate::{INVALID, files, render, stderr, stdout};
use anyhow::Result;
use flexteam_model::{Diagnostic, Registry, Task};
use flexteam_schedule::{CriticalPath, Problem, Schedule};
use std::collections::HashMap;
use std::io::IsTerminal;
use std::path::PathBuf;

/// Grasp and release, each (the simulator's robot default `grasp_s`).
const HANDLING_S: f64 = 1.0;
/// Arm speed, m/s (the simulator's robot default `speed`).
const SPEED_M_S: f64 = 0.5;
/// A stamp, or an operation of a template without a better estimate.
const STAMP_S: f64 = 2.0;
/// Above this many operations the human output gives per-agent totals, not every slot.
const LIST_LIMIT: usize = 40;

#[derive(clap::Args, Debug)]
pub struct ScheduleArgs {
    /// The task model (XML), with or without duration hints.
    task: PathBuf,
    /// How many equal agents (humans and robots alike).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    agents: u64,
    /// Print one JSON object (with every agent's operations) instead of the text.
    #[arg(long)]
    json: bool,
}

/// Where an operation's duration came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Source {
    RobotHint,
    HumanHint,
    Estimate,
}

#[derive(Debug)]
pub(crate) struct Analysis {
    pub task: Task,
    pub durations: Vec<f64>,
    pub sources: Vec<Source>,
    pub agents: usize,
    pub critical: CriticalPath,
    pub total_s: f64,
    pub lower_bound_s: f64,
    pub schedule: Schedule,
}

#[derive(Debug)]
pub(crate) enum Failure {
    /// The model itself is invalid.
    Invalid(Vec<Diagnostic>),
    /// Something the model reader refused other than an invalid model, or a scheduling
    /// error that a valid model cannot cause: reported, not trusted.
    Internal(String),
}

/// Reads the model (hints included), and measures it for `agents` equal agents.
pub(crate) fn analyse(src: &str, registry: &Registry, agents: usize) -> Result<Analysis, Failure> {
    let model = flexteam_model::load(src, registry).map_err(|e| match e {
        flexteam_model::Error::Invalid(d) => Failure::Invalid(d),
        other => Failure::Internal(other.to_string()),
    })?;
    let task = model.task;
    // Looked up once: `Task::position` searches the list, which made a schedule of
    // 20,000 operations take 10 s.
    let positions: HashMap<&str, &flexteam_model::model::Position> =
        task.positions.iter().map(|p| (p.id.as_str(), p)).collect();
    let (durations, sources): (Vec<f64>, Vec<Source>) = task
        .operations
        .iter()
        .map(|op| match (op.robot_duration_s, op.human_duration_s) {
            (Some(r), _) => (r, Source::RobotHint),
            (None, Some(h)) => (h, Source::HumanHint),
            (None, None) => (estimate(&positions, op), Source::Estimate),
        })
        .unzip();
    let index = flexteam_model::graph::op_index(&task);
    let edges: Vec<(usize, usize)> = task
        .edges
        .iter()
        .filter_map(|e| Some((*index.get(e.from.as_str())?, *index.get(e.to.as_str())?)))
        .collect();
    // A valid model is acyclic with finite durations; these errors cannot happen after
    // `load`, but are reported rather than trusted.
    let internal = |e: flexteam_schedule::ScheduleError| match e {
        // The one that a valid model can cause: an estimate from positions so far apart
        // (a coordinate of 1e308 passes with a reach warning) that the time overflows.
        flexteam_schedule::ScheduleError::BadDuration { op, value } => {
            let id = task.operations.get(op).map_or("?", |o| o.id.as_str());
            Failure::Internal(format!(
                "operation `{id}` would take {value} s: its positions are too far apart to reach in any time; check their coordinates"
            ))
        }
        other => Failure::Internal(other.to_string()),
    };
    let problem = Problem::new(durations.clone(), &edges).map_err(internal)?;
    let schedule = problem.list_schedule(agents).map_err(internal)?;
    Ok(Analysis {
        critical: problem.critical_path(),
        total_s: problem.total_work(),
        lower_bound_s: problem.lower_bound(agents),
        schedule,
        task,
        durations,
        sources,
        agents,
    })
}

/// The distance-based estimate for an operation without hints (see the module comment).
fn estimate(
    positions: &HashMap<&str, &flexteam_model::model::Position>,
    op: &flexteam_model::model::Operation,
) -> f64 {
    if op.template == "pick-and-place" {
        let at = |name: &str| op.param(name).and_then(|id| positions.get(id).copied());
        if let (Some(a), Some(b)) = (at("from"), at("to")) {
            let dz = a.z.unwrap_or(0.0) - b.z.unwrap_or(0.0);
            let d = ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + dz.powi(2)).sqrt();
            return 2.0 * HANDLING_S + d / SPEED_M_S;
        }
    }
    STAMP_S
}

pub fn run(args: ScheduleArgs, registry: &Registry) -> Result<u8> {
    let src = files::read_model(&args.task)?;
    let name = args.task.display().to_string();
    let agents = usize::try_from(args.agents).unwrap_or(usize::MAX);
    let a = match analyse(&src, registry, agents) {
        Ok(a) => a,
        Err(Failure::Invalid(d)) => {
            stderr(&render::human(
                &name,
                &src,
                &d,
                std::io::stderr().is_terminal(),
            ));
            stderr(&format!(
                "{}\nnothing scheduled: fix the model first (`flexteam check {name}`)\n",
                render::summary(&name, &d)
            ));
            return Ok(INVALID);
        }
        Err(Failure::Internal(e)) => {
            stderr(&format!("error: {name}: {e}\n"));
            return Ok(INVALID);
        }
    };
    if args.json {
        stdout(&format!("{}\n", serde_json::to_string_pretty(&json(&a))?))?;
    } else {
        stdout(&text(&a))?;
    }
    Ok(0)
}

/// Seconds as people write them: `18`, `2.32`, `9.667`.
fn secs(v: f64) -> String {
    // `+ 0.0` turns -0 into 0.
    let s = format!("{:.3}", v + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} s")
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

/// Time an agent spends working (from 0, not `Sum`'s -0, so it never prints as `-0`).
fn busy(slots: &[flexteam_schedule::Slot]) -> f64 {
    slots.iter().fold(0.0, |t, x| t + (x.end_s - x.start_s))
}

fn op_id(a: &Analysis, i: usize) -> &str {
    a.task.operations.get(i).map_or("?", |o| o.id.as_str())
}

fn ratio(a: &Analysis) -> f64 {
    if a.lower_bound_s > 0.0 {
        a.schedule.makespan_s / a.lower_bound_s
    } else {
        1.0
    }
}

fn counts(a: &Analysis) -> [usize; 3] {
    let count = |s: Source| a.sources.iter().filter(|&&x| x == s).count();
    [
        count(Source::RobotHint),
        count(Source::HumanHint),
        count(Source::Estimate),
    ]
}

fn text(a: &Analysis) -> String {
    let n = a.task.operations.len();
    let mut s = format!(
        "{}: {n} operations, {} precedence edges, {} equal agents\n",
        a.task.name,
        a.task.edges.len(),
        a.agents
    );
    let [robot, human, estimated] = counts(a);
    let mut from = Vec::new();
    if robot > 0 {
        from.push(format!("{robot} from robot-duration-s"));
    }
    if human > 0 {
        from.push(format!("{human} from human-duration-s"));
    }
    if estimated > 0 {
        from.push(format!(
            "{estimated} estimated (pick-and-place 2 x {HANDLING_S} s + distance at {SPEED_M_S} m/s, stamp {STAMP_S} s)"
        ));
    }
    if !from.is_empty() {
        s.push_str(&format!("durations: {}\n", from.join(", ")));
    }
    let path: Vec<&str> = a.critical.ops.iter().map(|&i| op_id(a, i)).collect();
    s.push_str(&format!(
        "critical path: {} over {} operations: {}\n",
        secs(a.critical.length_s),
        path.len(),
        path.join(" -> ")
    ));
    s.push_str(&format!("total work: {}\n", secs(a.total_s)));
    s.push_str(&format!(
        "lower bound: {} = max(critical path {}, total work / {} = {})\n",
        secs(a.lower_bound_s),
        secs(a.critical.length_s),
        a.agents,
        secs(a.total_s / a.agents as f64)
    ));
    s.push_str(&format!(
        "list schedule (centralized, longest remaining path first): makespan {}, {:.3} x the lower bound\n",
        secs(a.schedule.makespan_s),
        ratio(a)
    ));
    let mut idle = a.agents;
    for (k, slots) in a.schedule.agents.iter().enumerate() {
        if slots.is_empty() {
            continue;
        }
        idle -= 1;
        s.push_str(&format!(
            "  agent-{}: {}, busy {}",
            k + 1,
            plural(slots.len(), "operation"),
            secs(busy(slots))
        ));
        if n <= LIST_LIMIT {
            let ops: Vec<String> = slots
                .iter()
                .map(|x| {
                    let start = secs(x.start_s);
                    let start = start.trim_end_matches(" s");
                    format!("{} {start}..{}", op_id(a, x.op), secs(x.end_s))
                })
                .collect();
            s.push_str(&format!(": {}", ops.join(", ")));
        }
        s.push('\n');
    }
    if idle > 0 {
        s.push_str(&format!(
            "  ({} with nothing to do)\n",
            plural(idle, "other agent")
        ));
    }
    if n > LIST_LIMIT {
        s.push_str("  (--json lists every agent's operations)\n");
    }
    s
}

fn json(a: &Analysis) -> serde_json::Value {
    let [robot, human, estimated] = counts(a);
    let agents: Vec<serde_json::Value> = a
        .schedule
        .agents
        .iter()
        .enumerate()
        .map(|(k, slots)| {
            serde_json::json!({
                "agent": format!("agent-{}", k + 1),
                "busy_s": busy(slots),
                "operations": slots.iter().map(|x| serde_json::json!({
                    "op": op_id(a, x.op),
                    "start_s": x.start_s,
                    "end_s": x.end_s,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    serde_json::json!({
        "task": a.task.name,
        "operations": a.task.operations.len(),
        "edges": a.task.edges.len(),
        "agents": a.agents,
        "durations": {
            "robot_hint": robot,
            "human_hint": human,
            "estimated": estimated,
            "per_operation_s": a.durations,
        },
        "critical_path": {
            "length_s": a.critical.length_s,
            "operations": a.critical.ops.iter().map(|&i| op_id(a, i)).collect::<Vec<_>>(),
        },
        "total_work_s": a.total_s,
        "lower_bound_s": a.lower_bound_s,
        "list_schedule": {
            "makespan_s": a.schedule.makespan_s,
            "ratio_to_lower_bound": ratio(a),
            "agents": agents,
        },
    })
}

#[cfg(test)]
// A skipped check must be loud; the j30 figures are printed for the report.
#[allow(clippy::print_stderr)]
mod tests {
    use super::*;
    use flexteam_import::hints;
    use flexteam_import::{Format, ImportOptions, import};
    use std::collections::HashMap;
    use std::path::Path;

    fn bench(rel: &str) -> Option<std::path::PathBuf> {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../../shared/benchmarks")
            .join(rel);
        if p.exists() {
            Some(p)
        } else {
            eprintln!(
                "\n\n!!!!!! SKIPPED: {} is missing: not checked !!!!!!\n",
                p.display()
            );
            None
        }
    }

    /// What `flexteam import` writes for a file, with or without hints.
    fn imported(path: &Path, format: Format, durations: bool) -> String {
        let data = std::fs::read(path).expect("read");
        let options = ImportOptions {
            name: "t".into(),
            source: "t".into(),
            time_unit_s: 1.0,
            durations,
        };
        let (task, d) = import(format, &data, &options).expect("import");
        if durations {
            flexteam_model::write::to_xml(&hints::with_durations(task, &d))
        } else {
            flexteam_model::write::to_xml(&task)
        }
    }

    fn analysis(src: &str, agents: usize) -> Analysis {
        match analyse(src, &Registry::default(), agents) {
            Ok(a) => a,
            Err(e) => panic!("not analysed: {e:?}"),
        }
    }

    /// Longest path through every job of a `.sm` file, dummies included, read naively from
    /// the text: earliest finish by repeated relaxation. Shares no code with the importer
    /// or the scheduler.
    fn sm_critical_path(src: &str) -> f64 {
        let rows = |heading: &str| -> Vec<Vec<u64>> {
            let body = src.split_once(heading).expect("section").1;
            body.lines()
                .skip(2)
                .take_while(|l| !l.starts_with('*'))
                .map(|l| {
                    l.split_whitespace()
                        .filter_map(|t| t.parse().ok())
                        .collect()
                })
                .filter(|r: &Vec<u64>| r.len() >= 3)
                .collect()
        };
        let prec = rows("PRECEDENCE RELATIONS:");
        let dur: HashMap<u64, f64> = rows("REQUESTS/DURATIONS:")
            .iter()
            .map(|r| (r[0], r[2] as f64))
            .collect();
        let mut finish: HashMap<u64, f64> = dur.clone();
        for _ in 0..prec.len() {
            for r in &prec {
                for s in &r[3..] {
                    let f = finish[&r[0]] + dur[s];
                    if f > finish[s] {
                        finish.insert(*s, f);
                    }
                }
            }
        }
        finish.values().copied().fold(0.0, f64::max)
    }

    /// Issue target: on the j30 files, with durations and no resource limits, the critical
    /// path never exceeds the known optimal makespan (which respects resources, so it can
    /// only be longer), and it is the longest path an independent computation finds.
    #[test]
    fn j30_critical_path_is_the_longest_path_and_at_most_the_optimum() {
        let Some(csv) = bench("psplib-j30/j30_optimum.csv") else {
            return;
        };
        let csv = std::fs::read_to_string(csv).expect("csv");
        let mut checked = 0;
        for line in csv.lines().skip(1).filter(|l| !l.trim().is_empty()) {
            let (file, optimum) = line.split_once(',').expect("problem,optimum");
            let optimum: f64 = optimum.trim().parse().expect("optimum");
            let path = bench(&format!("psplib-j30/{file}")).expect("listed file exists");
            let src = imported(&path, Format::Psplib, true);
            let sm = std::fs::read_to_string(&path).expect("sm");
            let want = sm_critical_path(&sm);
            // PSPLIB publishes the critical path too, as the project's MPM-Time.
            let mpm: f64 = sm
                .split_once("MPM-Time")
                .and_then(|(_, rest)| rest.lines().nth(1))
                .and_then(|row| row.split_whitespace().last())
                .and_then(|v| v.parse().ok())
                .expect("MPM-Time");
            assert_eq!(
                want, mpm,
                "{file}: the independent longest path is PSPLIB's MPM-Time"
            );
            let n = src.matches("<operation ").count();
            for agents in [1, 2, 3, 4, n] {
                let a = analysis(&src, agents);
                assert!(
                    a.sources.iter().all(|&s| s == Source::RobotHint),
                    "{file}: hints used"
                );
                assert_eq!(a.critical.length_s, want, "{file}: critical path");
                assert!(
                    a.critical.length_s <= optimum,
                    "{file}: {} > optimum {optimum}",
                    a.critical.length_s
                );
                assert!(
                    a.schedule.makespan_s >= a.lower_bound_s,
                    "{file}, {agents} agents"
                );
                if agents == n {
                    assert_eq!(a.schedule.makespan_s, a.critical.length_s, "{file}: K = n");
                }
            }
            eprintln!(
                "{file}: critical path {want}, optimum {optimum}, list schedule with 4 agents {}",
                analysis(&src, 4).schedule.makespan_s
            );
            checked += 1;
        }
        assert_eq!(checked, 5);
    }

    #[test]
    fn without_hints_durations_are_estimated_from_distances() {
        let Some(path) = bench("salbp-scholl1993/MERTENS.IN2") else {
            return;
        };
        let src = imported(&path, Format::Salbp, false);
        let a = analysis(&src, 2);
        assert!(a.sources.iter().all(|&s| s == Source::Estimate));
        // task-1: feeder-1 (0.30, -0.24) to fixture-1 (0.30, -0.08): 0.16 m at 0.5 m/s + 2 s.
        assert!((a.durations[0] - 2.32).abs() < 1e-9, "{}", a.durations[0]);
        assert!(a.schedule.makespan_s >= a.lower_bound_s);
        assert!(text(&a).contains("7 estimated"));
    }

    #[test]
    fn hints_are_read_and_bad_ones_refused_with_their_line() {
        let Some(path) = bench("salbp-scholl1993/MERTENS.IN2") else {
            return;
        };
        let src = imported(&path, Format::Salbp, true);
        let a = analysis(&src, 3);
        assert_eq!(a.durations, vec![1.0, 5.0, 4.0, 3.0, 5.0, 6.0, 5.0]);
        // MERTENS: 1 -> 2 -> 5 -> 6 is 1 + 5 + 5 + 6 = 17.
        assert_eq!(a.critical.length_s, 17.0);
        assert_eq!(a.total_s, 29.0);
        assert_eq!(a.lower_bound_s, 17.0);
        let t = text(&a);
        assert!(
            t.contains(
                "critical path: 17 s over 4 operations: task-1 -> task-2 -> task-5 -> task-6"
            ),
            "{t}"
        );
        let j = json(&a);
        assert_eq!(j["critical_path"]["length_s"], 17.0);
        assert_eq!(
            j["list_schedule"]["agents"].as_array().map(Vec::len),
            Some(3)
        );

        // Only the robot hint given: it is used; only the human hint: that one.
        let human_only = src.replacen("robot-duration-s=\"1.0\" ", "", 1);
        assert_eq!(analysis(&human_only, 1).sources[0], Source::HumanHint);

        // A bad hint is the model's own diagnostic, at its line.
        let bad = src.replacen("robot-duration-s=\"5.0\"", "robot-duration-s=\"-5\"", 1);
        match analyse(&bad, &Registry::default(), 1) {
            Err(Failure::Invalid(d)) => {
                let line = src
                    .lines()
                    .position(|l| l.contains("robot-duration-s=\"5.0\""))
                    .expect("line")
                    + 1;
                assert!(
                    d.iter()
                        .any(|d| d.line == line && d.message.contains("robot-duration-s")),
                    "{d:#?}"
                );
            }
            other => panic!("not refused: {other:?}"),
        }
        // An invalid model is refused with the model's own diagnostics, hints or not.
        let broken = src.replacen("to=\"fixture-2\"", "to=\"fixture-99\"", 1);
        assert!(matches!(
            analyse(&broken, &Registry::default(), 1),
            Err(Failure::Invalid(_))
        ));
    }

    #[test]
    fn seconds_are_written_briefly() {
        assert_eq!(secs(18.0), "18 s");
        assert_eq!(secs(2.32), "2.32 s");
        assert_eq!(secs(29.0 / 3.0), "9.667 s");
        assert_eq!(secs(0.0), "0 s");
        assert_eq!(secs(-0.0), "0 s");
        assert_eq!(busy(&[]).to_string(), "0");
    }
}
