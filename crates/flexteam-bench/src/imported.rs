//! Imported graphs against scheduling yardsticks: the team's makespan as a ratio to the lower bound max(critical path, total work / K) and to a centralized list schedule, with K = robots + humans.
//!
//! The yardsticks must use the durations the simulator uses, or the ratios compare two
//! different tasks. Which those are is a fact about the simulator that the caller finds
//! out (the CLI probes it with a one-operation model) and passes as [`Timing`]:
//!
//! - where the simulator honours an operation's duration hint, the hint;
//! - otherwise its nominal timing: for a robot, the handling times of the operation's
//!   effects (grasp, release, stamp) plus the arm's travel between the positions they
//!   touch (travel to the first one is left out: it depends on where the arm was, and
//!   leaving it out keeps the bound a bound); for a human, simulation.md's reach 0.8 s,
//!   place 2.0 s and stamp 2.0 s at pace 1 (their mean: the spread is mean-preserving).
//!
//! The team is not K equal agents, so each operation counts with the time of the faster
//! kind of agent on the team: the lower bound stays a lower bound (at nominal human
//! times), and the list schedule is that of K agents each as quick as the quickest.

use crate::stats::{Stats, paired_ratio, stats};
use crate::table::{Metric, ended_early};
use flexteam_schedule::{Problem, ScheduleError};
use flexteam_sim::cell::EffectKind;
use flexteam_sim::{Cell, RobotConfig, RunReport};
use std::collections::BTreeMap;

/// simulation.md's human durations at pace 1, seconds (the simulator's are private).
pub const HUMAN_REACH_S: f64 = 0.8;
pub const HUMAN_PLACE_S: f64 = 2.0;
pub const HUMAN_STAMP_S: f64 = 2.0;

/// Which durations the simulator uses, per kind of agent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Timing {
    /// The simulator takes a robot's time from `robot-duration-s` where given.
    pub robot_hints: bool,
    /// The simulator takes a human's time from `human-duration-s` where given.
    pub human_hints: bool,
}

impl Timing {
    /// One sentence for the output: which durations the yardsticks use.
    pub fn describe(self) -> String {
        let nominal_robot = "the simulator's nominal robot timing (grasp 1 s, release 1 s, stamp 2 s, travel between an operation's positions at 0.5 m/s)";
        let nominal_human =
            "simulation.md's nominal human timing (reach 0.8 s + place 2.0 s, stamp 2.0 s)";
        let robot = if self.robot_hints {
            "robot-duration-s hints (the simulator uses them)".to_string()
        } else {
            format!(
                "{nominal_robot}, not the robot-duration-s hints (the simulator does not use them)"
            )
        };
        let human = if self.human_hints {
            "human-duration-s hints (the simulator uses them)".to_string()
        } else {
            format!(
                "{nominal_human}, not the human-duration-s hints (the simulator does not use them)"
            )
        };
        format!(
            "Yardstick durations: each operation counts with the faster of the robot's and a human's time, the same the simulator uses: for robots, {robot}; for humans, {human}."
        )
    }
}

/// Per operation (file order), the time the yardsticks give it with the team's agents.
pub fn durations(cell: &Cell, robot: &RobotConfig, timing: Timing, humans: bool) -> Vec<f64> {
    cell.task
        .operations
        .iter()
        .enumerate()
        .map(|(i, op)| {
            let effects = cell.effects.get(i).map_or(&[][..], Vec::as_slice);
            let robot_s = match op.robot_duration_s {
                Some(d) if timing.robot_hints => d,
                _ => robot_nominal(cell, robot, effects),
            };
            if !humans {
                return robot_s;
            }
            let human_s = match op.human_duration_s {
                Some(d) if timing.human_hints => d,
                _ => human_nominal(effects),
            };
            robot_s.min(human_s)
        })
        .collect()
}

fn robot_nominal(
    cell: &Cell,
    robot: &RobotConfig,
    effects: &[flexteam_sim::cell::OwnedEffect],
) -> f64 {
    let handling: f64 = effects
        .iter()
        .map(|e| match e.kind {
            EffectKind::Take => robot.grasp_s,
            EffectKind::Put => robot.release_s,
            EffectKind::Process(_) => robot.stamp_s,
        })
        .sum();
    let travel: f64 = effects
        .windows(2)
        .filter_map(|w| {
            Some(
                cell.points
                    .get(w[0].at)?
                    .distance(*cell.points.get(w[1].at)?),
            )
        })
        .sum();
    handling + travel / robot.speed
}

fn human_nominal(effects: &[flexteam_sim::cell::OwnedEffect]) -> f64 {
    effects
        .iter()
        .map(|e| match e.kind {
            EffectKind::Take => HUMAN_REACH_S,
            EffectKind::Put => HUMAN_PLACE_S,
            EffectKind::Process(_) => HUMAN_STAMP_S,
        })
        .sum()
}

pub use flexteam_sim::scenario::limits;

/// The yardsticks of a graph for K agents.
#[derive(Debug, Clone, PartialEq)]
pub struct Yardsticks {
    pub operations: usize,
    pub edges: usize,
    pub agents: usize,
    pub critical_path_s: f64,
    pub total_work_s: f64,
    /// max(critical path, total work / K).
    pub lower_bound_s: f64,
    /// The centralized, omniscient list schedule (critical-path priority).
    pub list_schedule_s: f64,
}

/// Measures the cell's precedence graph with the given per-operation durations.
pub fn yardsticks(
    cell: &Cell,
    durations: &[f64],
    agents: usize,
) -> Result<Yardsticks, ScheduleError> {
    let index = flexteam_model::graph::op_index(&cell.task);
    let edges: Vec<(usize, usize)> = cell
        .task
        .edges
        .iter()
        .filter_map(|e| Some((*index.get(e.from.as_str())?, *index.get(e.to.as_str())?)))
        .collect();
    let problem = Problem::new(durations.to_vec(), &edges)?;
    let schedule = problem.list_schedule(agents)?;
    Ok(Yardsticks {
        operations: problem.len(),
        edges: cell.task.edges.len(),
        agents,
        critical_path_s: problem.critical_path().length_s,
        total_work_s: problem.total_work(),
        lower_bound_s: problem.lower_bound(agents),
        list_schedule_s: schedule.makespan_s,
    })
}

/// One strategy on one graph and team size.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub strategy: String,
    pub runs: usize,
    pub completed: usize,
    pub stalled: usize,
    /// Runs that completed before every operation was physically done ([`ended_early`]).
    pub ended_early: usize,
    pub makespan: Option<Stats>,
    /// Median over the seeds of makespan / lower bound (a constant: the median makespan
    /// over the bound). `None` when the bound is 0.
    pub vs_lower_bound: Option<f64>,
    pub vs_list_schedule: Option<f64>,
}

/// A graph with a team size: its yardsticks and each strategy's makespan against them.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphRow {
    /// The data file, as the output names it (e.g. `salbp-scholl1993/SCHOLL.IN2`).
    pub file: String,
    pub robots: usize,
    pub humans: usize,
    pub yardsticks: Yardsticks,
    /// The scenario's limits the runs had (see [`limits`]).
    pub stall_after_s: f64,
    pub max_time_s: f64,
    pub results: Vec<Measured>,
}

/// The row of `runs` (all of one graph and team size), strategies in the given order.
pub fn graph_row(
    file: &str,
    (robots, humans): (usize, usize),
    yardsticks: Yardsticks,
    (stall_after_s, max_time_s): (f64, f64),
    runs: &[RunReport],
    strategies: &[String],
) -> GraphRow {
    let against = |values: &BTreeMap<u64, f64>, bound: f64| {
        (bound > 0.0).then(|| {
            let constant: BTreeMap<u64, f64> = values.keys().map(|&s| (s, bound)).collect();
            paired_ratio(values, &constant)
        })?
    };
    let results = strategies
        .iter()
        .map(|s| {
            let mine: Vec<&RunReport> = runs.iter().filter(|r| &r.strategy == s).collect();
            let values: BTreeMap<u64, f64> = mine
                .iter()
                .filter_map(|r| Metric::Makespan.value(r).map(|v| (r.seed, v)))
                .collect();
            let list: Vec<f64> = values.values().copied().collect();
            Measured {
                strategy: s.clone(),
                runs: mine.len(),
                completed: mine.iter().filter(|r| r.completed).count(),
                stalled: mine.iter().filter(|r| r.stalled).count(),
                ended_early: mine.iter().filter(|r| ended_early(r)).count(),
                makespan: stats(&list),
                vs_lower_bound: against(&values, yardsticks.lower_bound_s),
                vs_list_schedule: against(&values, yardsticks.list_schedule_s),
            }
        })
        .collect();
    GraphRow {
        file: file.to_string(),
        robots,
        humans,
        yardsticks,
        stall_after_s,
        max_time_s,
        results,
    }
}

/// The section on imported graphs.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The folder the files came from, as the output names it.
    pub dir: String,
    pub timing: Timing,
    pub humans: Vec<usize>,
    /// Seeds 1..=seeds.
    pub seeds: u64,
    pub strategies: Vec<String>,
    pub rows: Vec<GraphRow>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::tests::run;

    fn yard() -> Yardsticks {
        Yardsticks {
            operations: 3,
            edges: 1,
            agents: 2,
            critical_path_s: 8.0,
            total_work_s: 12.0,
            lower_bound_s: 8.0,
            list_schedule_s: 10.0,
        }
    }

    #[test]
    fn makespans_against_the_bounds() {
        let runs = vec![
            run("memory", 1, 1, 12.0, 3),
            run("memory", 1, 2, 16.0, 3),
            run("memory", 1, 3, 20.0, 3),
            run("paper", 1, 1, 40.0, 30),
        ];
        let row = graph_row(
            "x/A.IN2",
            (1, 1),
            yard(),
            (120.0, 3600.0),
            &runs,
            &["memory".into(), "paper".into(), "oracle".into()],
        );
        let m = &row.results[0];
        assert_eq!((m.runs, m.completed, m.stalled), (3, 3, 0));
        assert_eq!(m.makespan.map(|s| s.median), Some(16.0));
        assert_eq!(m.vs_lower_bound, Some(2.0));
        assert_eq!(m.vs_list_schedule, Some(1.6));
        assert_eq!(row.results[1].vs_lower_bound, Some(5.0));
        // A strategy without runs has no figures rather than made-up ones.
        let o = &row.results[2];
        assert_eq!((o.runs, o.makespan, o.vs_lower_bound), (0, None, None));
    }

    #[test]
    fn a_zero_bound_gives_no_ratio() {
        let y = Yardsticks {
            lower_bound_s: 0.0,
            list_schedule_s: 0.0,
            ..yard()
        };
        let row = graph_row(
            "f",
            (1, 1),
            y,
            (120.0, 3600.0),
            &[run("paper", 1, 1, 3.0, 1)],
            &["paper".into()],
        );
        assert_eq!(row.results[0].vs_lower_bound, None);
        assert_eq!(row.results[0].vs_list_schedule, None);
    }

    #[test]
    fn timing_says_which_durations() {
        let t = Timing::default().describe();
        assert!(t.contains("does not use them"), "{t}");
        let t = Timing {
            robot_hints: true,
            human_hints: true,
        }
        .describe();
        assert!(
            t.contains("robot-duration-s hints (the simulator uses them)"),
            "{t}"
        );
        assert!(!t.contains("does not"), "{t}");
    }
}

#[cfg(test)]
mod duration_tests {
    use super::*;

    /// Two pick-and-places 0.16 m long, hinted 3 s and 4 s, one after the other.
    const MODEL: &str = r##"<task name="two" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="feeder-1" x="0.3" y="-0.2"/>
    <position id="feeder-2" x="0.3" y="0.2"/>
    <position id="fixture-1" x="0.3" y="-0.04"/>
    <position id="fixture-2" x="0.3" y="0.04"/>
  </workcell>
  <object-types>
    <object-type id="part-red" color="#c83232" size="0.05"/>
    <object-type id="part-blue" color="#3250c8" size="0.05"/>
  </object-types>
  <objects>
    <object id="part-1" type="part-red" at="feeder-1"/>
    <object id="part-2" type="part-blue" at="feeder-2"/>
  </objects>
  <operations>
    <operation id="task-1" template="pick-and-place" object="part-1" from="feeder-1" to="fixture-1" robot-duration-s="3.0" human-duration-s="3.0"/>
    <operation id="task-2" template="pick-and-place" object="part-2" from="feeder-2" to="fixture-2" robot-duration-s="4.0" human-duration-s="4.0"/>
  </operations>
  <precedence>
    <edge from="task-1" to="task-2"/>
  </precedence>
</task>
"##;

    fn cell() -> Cell {
        let registry = flexteam_model::Registry::default();
        let model = flexteam_model::load(MODEL, &registry).expect("valid model");
        Cell::new(&model, &registry).expect("cell")
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
    }

    #[test]
    fn nominal_and_hinted_durations() {
        let cell = cell();
        let robot = RobotConfig::new("robot-1");
        // Robot: grasp 1 + release 1 + 0.16 m at 0.5 m/s = 2.32 s; a human: 2.8 s.
        let d = durations(&cell, &robot, Timing::default(), false);
        assert!(close(&d, &[2.32, 2.32]), "{d:?}");
        let d = durations(&cell, &robot, Timing::default(), true);
        assert!(close(&d, &[2.32, 2.32]), "{d:?}");
        // The hints once the simulator honours them; the faster kind of agent counts.
        let both = Timing {
            robot_hints: true,
            human_hints: true,
        };
        assert!(close(&durations(&cell, &robot, both, true), &[3.0, 4.0]));
        let robot_only = Timing {
            robot_hints: true,
            human_hints: false,
        };
        assert!(close(
            &durations(&cell, &robot, robot_only, true),
            &[2.8, 2.8]
        ));
        assert!(close(
            &durations(&cell, &robot, robot_only, false),
            &[3.0, 4.0]
        ));
    }

    #[test]
    fn yardsticks_of_a_chain() {
        let cell = cell();
        let y = yardsticks(&cell, &[3.0, 4.0], 2).expect("acyclic");
        assert_eq!((y.operations, y.edges, y.agents), (2, 1, 2));
        assert_eq!(y.critical_path_s, 7.0);
        assert_eq!(y.total_work_s, 7.0);
        assert_eq!(y.lower_bound_s, 7.0);
        assert_eq!(y.list_schedule_s, 7.0);
    }
}
