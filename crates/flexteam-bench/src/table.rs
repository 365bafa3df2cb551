//! One table per task and team size: a row per strategy with the statistics of every figure over the seeds and its ratios to `paper` and `oracle` on the same seeds.

use crate::stats::{Stats, paired_ratio, ratio, stats};
use flexteam_sim::RunReport;
use std::collections::BTreeMap;

/// The baseline every figure is compared with.
pub const PAPER: &str = "paper";
/// The omniscient lower bound the makespan is also compared with.
pub const ORACLE: &str = "oracle";

/// A figure of a run that the tables show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Metric {
    /// Simulated seconds until the end; for a run that did not complete, until it stopped.
    Makespan,
    SensorOps,
    /// Robot time spent sensing (summed over the robots).
    Sensing,
    FailedDispatches,
    InvalidDispatches,
    /// Robot time within 0.15 m of a position where a human works (issue 5); shown only
    /// when the simulator reports it as `near_human_s`.
    NearHuman,
}

impl Metric {
    pub const ALL: [Metric; 6] = [
        Metric::Makespan,
        Metric::SensorOps,
        Metric::Sensing,
        Metric::FailedDispatches,
        Metric::InvalidDispatches,
        Metric::NearHuman,
    ];

    /// The key in the JSON output.
    pub fn key(self) -> &'static str {
        match self {
            Metric::Makespan => "makespan_s",
            Metric::SensorOps => "sensor_ops",
            Metric::Sensing => "sensing_s",
            Metric::FailedDispatches => "failed_dispatches",
            Metric::InvalidDispatches => "invalid_dispatches",
            Metric::NearHuman => "near_human_s",
        }
    }

    /// The column heading.
    pub fn label(self) -> &'static str {
        match self {
            Metric::Makespan => "makespan s",
            Metric::SensorOps => "sensor ops",
            Metric::Sensing => "sensing s",
            Metric::FailedDispatches => "failed disp.",
            Metric::InvalidDispatches => "invalid disp.",
            Metric::NearHuman => "near human s",
        }
    }

    /// Seconds, as opposed to counts (which print without decimals unless a median is half).
    pub fn is_seconds(self) -> bool {
        matches!(self, Metric::Makespan | Metric::Sensing | Metric::NearHuman)
    }

    /// Whether a run may lack the figure (the column then appears only when runs have it).
    pub fn is_optional(self) -> bool {
        matches!(self, Metric::NearHuman)
    }

    /// The run's figure; `None` only for an optional one the simulator does not report.
    pub fn value(self, r: &RunReport) -> Option<f64> {
        match self {
            Metric::Makespan => Some(r.makespan_s),
            Metric::SensorOps => Some(r.sensor_ops as f64),
            Metric::Sensing => Some(r.robot_time_s.sensing),
            Metric::FailedDispatches => Some(r.failed_dispatches as f64),
            Metric::InvalidDispatches => Some(r.invalid_dispatches as f64),
            Metric::NearHuman => near_human(r),
        }
    }
}

/// The robot's time near people's hands, as the simulator reports it.
fn near_human(r: &RunReport) -> Option<f64> {
    Some(r.near_human_s)
}

/// Whether a run ended as completed while fewer operations were physically done than the
/// task has: a robot took an operation for done that was not (yet), and the run's
/// makespan is too short. A correct run never does this; the bench counts it so that such
/// a figure is not mistaken for a fast team.
pub fn ended_early(r: &RunReport) -> bool {
    let done: u64 = r.done_by.0.iter().map(|(_, n)| n).sum();
    r.completed && done < r.operations as u64
}

/// One figure of one strategy.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub metric: Metric,
    /// `None` when no run of the row reports the figure.
    pub stats: Option<Stats>,
    /// Median over the seeds of this / `paper` (see [`crate::stats`]); `None` without `paper`.
    pub vs_paper: Option<f64>,
    /// The same against `oracle`, for the makespan only.
    pub vs_oracle: Option<f64>,
}

/// One strategy's runs on a task and team size.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub strategy: String,
    pub runs: usize,
    pub completed: usize,
    pub stalled: usize,
    /// Runs that completed before every operation was physically done (see [`ended_early`]).
    pub ended_early: usize,
    /// Stalled runs as a ratio to `paper`'s stalled runs ([`ratio`] of the counts).
    pub stalled_vs_paper: Option<f64>,
    /// In the order of [`Table::metrics`].
    pub figures: Vec<Figure>,
}

impl Row {
    pub fn figure(&self, metric: Metric) -> Option<&Figure> {
        self.figures.iter().find(|f| f.metric == metric)
    }
}

/// A task with a team size: the strategies side by side, on the same seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub task: String,
    pub robots: usize,
    pub humans: usize,
    /// The seeds, ascending (the union over the strategies).
    pub seeds: Vec<u64>,
    /// The columns: every non-optional metric, and the optional ones some run reports.
    pub metrics: Vec<Metric>,
    pub rows: Vec<Row>,
}

impl Table {
    pub fn row(&self, strategy: &str) -> Option<&Row> {
        self.rows.iter().find(|r| r.strategy == strategy)
    }
}

/// The tables of a set of runs: one per (task, robots, humans) in the order they first
/// appear, rows in the order of `strategies` (strategies not listed come after, in the
/// order they appear). Runs are paired across strategies by seed.
pub fn tables(runs: &[RunReport], strategies: &[String]) -> Vec<Table> {
    let mut keys: Vec<(&str, usize, usize)> = Vec::new();
    let mut groups: Vec<Vec<&RunReport>> = Vec::new();
    for r in runs {
        let key = (r.task.as_str(), r.robots, r.humans);
        match keys.iter().position(|k| *k == key) {
            Some(i) => groups[i].push(r),
            None => {
                keys.push(key);
                groups.push(vec![r]);
            }
        }
    }
    keys.iter()
        .zip(&groups)
        .map(|(&(task, robots, humans), group)| table(task, robots, humans, group, strategies))
        .collect()
}

/// A strategy's figure per seed.
type BySeed = BTreeMap<u64, f64>;

fn by_seed(runs: &[&RunReport], metric: Metric) -> BySeed {
    runs.iter()
        .filter_map(|r| metric.value(r).map(|v| (r.seed, v)))
        .collect()
}

fn table(
    task: &str,
    robots: usize,
    humans: usize,
    group: &[&RunReport],
    strategies: &[String],
) -> Table {
    let mut order: Vec<&str> = strategies
        .iter()
        .map(String::as_str)
        .filter(|s| group.iter().any(|r| r.strategy == *s))
        .collect();
    for r in group {
        if !order.contains(&r.strategy.as_str()) {
            order.push(&r.strategy);
        }
    }
    let of = |s: &str| -> Vec<&RunReport> {
        group.iter().copied().filter(|r| r.strategy == s).collect()
    };
    let metrics: Vec<Metric> = Metric::ALL
        .into_iter()
        .filter(|m| !m.is_optional() || group.iter().any(|r| m.value(r).is_some()))
        .collect();
    let paper = order.contains(&PAPER).then(|| of(PAPER));
    let oracle = order.contains(&ORACLE).then(|| of(ORACLE));
    let stalled = |runs: &[&RunReport]| runs.iter().filter(|r| r.stalled).count();
    let rows = order
        .iter()
        .map(|&s| {
            let runs = of(s);
            let figures = metrics
                .iter()
                .map(|&m| {
                    let values = by_seed(&runs, m);
                    let list: Vec<f64> = runs.iter().filter_map(|r| m.value(r)).collect();
                    Figure {
                        metric: m,
                        stats: stats(&list),
                        vs_paper: paper
                            .as_ref()
                            .and_then(|p| paired_ratio(&values, &by_seed(p, m))),
                        vs_oracle: (m == Metric::Makespan)
                            .then(|| {
                                oracle
                                    .as_ref()
                                    .and_then(|o| paired_ratio(&values, &by_seed(o, m)))
                            })
                            .flatten(),
                    }
                })
                .collect();
            Row {
                strategy: s.to_string(),
                runs: runs.len(),
                completed: runs.iter().filter(|r| r.completed).count(),
                stalled: stalled(&runs),
                ended_early: runs.iter().filter(|r| ended_early(r)).count(),
                stalled_vs_paper: paper
                    .as_ref()
                    .map(|p| ratio(stalled(&runs) as f64, stalled(p) as f64)),
                figures,
            }
        })
        .collect();
    let mut seeds: Vec<u64> = group.iter().map(|r| r.seed).collect();
    seeds.sort_unstable();
    seeds.dedup();
    Table {
        task: task.to_string(),
        robots,
        humans,
        seeds,
        metrics,
        rows,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use flexteam_sim::report::{DoneBy, RobotTime};

    /// A hand-made run: the figures that matter here, the rest neutral.
    pub(crate) fn run(
        strategy: &str,
        humans: usize,
        seed: u64,
        makespan: f64,
        sensor_ops: u64,
    ) -> RunReport {
        RunReport {
            task: "t".into(),
            strategy: strategy.into(),
            seed,
            robots: 1,
            humans,
            completed: true,
            stalled: false,
            makespan_s: makespan,
            operations: 4,
            done_by: DoneBy(vec![("robot-1".into(), 4)]),
            sensor_ops,
            images: sensor_ops,
            robot_time_s: RobotTime {
                executing: 10.0,
                sensing: sensor_ops as f64 * 0.5,
                idle: 0.0,
            },
            camera_travel_m: 1.0,
            failed_dispatches: 0,
            invalid_dispatches: 0,
            near_human_s: 0.0,
        }
    }

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn one_table_per_task_and_team_size_rows_in_the_given_order() {
        let runs = vec![
            run("oracle", 0, 1, 10.0, 0),
            run("paper", 0, 1, 20.0, 10),
            run("paper", 1, 1, 15.0, 8),
            RunReport {
                task: "u".into(),
                ..run("paper", 0, 1, 5.0, 2)
            },
        ];
        let t = tables(&runs, &names(&["paper", "oracle"]));
        let keys: Vec<(&str, usize)> = t.iter().map(|t| (t.task.as_str(), t.humans)).collect();
        assert_eq!(keys, [("t", 0), ("t", 1), ("u", 0)]);
        let rows: Vec<&str> = t[0].rows.iter().map(|r| r.strategy.as_str()).collect();
        assert_eq!(rows, ["paper", "oracle"]);
        // A strategy without runs in a table has no row there.
        assert_eq!(t[1].rows.len(), 1);
        // The simulator reports near_human_s: a column of its own.
        assert!(t[0].metrics.contains(&Metric::NearHuman));
        assert_eq!(t[0].metrics.len(), 6);
    }

    #[test]
    fn statistics_and_ratios_on_the_same_seeds() {
        let mut runs = Vec::new();
        // paper: makespans 20, 30, 40; memory: 10, 30, 20 -> per seed 0.5, 1, 0.5.
        for (seed, (p, m, o)) in [(20.0, 10.0, 10.0), (30.0, 30.0, 15.0), (40.0, 20.0, 20.0)]
            .into_iter()
            .enumerate()
        {
            let seed = seed as u64 + 1;
            runs.push(run("paper", 1, seed, p, 10 * seed));
            runs.push(run("memory", 1, seed, m, 2 * seed));
            runs.push(run("oracle", 1, seed, o, 0));
        }
        let t = &tables(&runs, &names(&["paper", "memory", "oracle"]))[0];
        assert_eq!(t.seeds, [1, 2, 3]);
        let memory = t.row("memory").expect("memory row");
        let mk = memory.figure(Metric::Makespan).expect("makespan");
        let s = mk.stats.expect("stats");
        assert_eq!((s.median, s.min, s.max), (20.0, 10.0, 30.0));
        assert_eq!(mk.vs_paper, Some(0.5));
        // 10/10, 30/15, 20/20 -> 1, 2, 1.
        assert_eq!(mk.vs_oracle, Some(1.0));
        let so = memory.figure(Metric::SensorOps).expect("sensor ops");
        assert_eq!(so.vs_paper, Some(0.2));
        assert_eq!(
            so.vs_oracle, None,
            "only the makespan is compared with oracle"
        );
        let sensing = memory.figure(Metric::Sensing).expect("sensing");
        assert_eq!(sensing.stats.map(|s| s.median), Some(2.0));
        // paper against itself: 1 everywhere, zeros included.
        let paper = t.row("paper").expect("paper row");
        for f in &paper.figures {
            assert_eq!(f.vs_paper, Some(1.0), "{:?}", f.metric);
        }
        // oracle's sensor ops are 0 against paper's positive ones: ratio 0.
        let oracle = t.row("oracle").expect("oracle row");
        assert_eq!(
            oracle.figure(Metric::SensorOps).and_then(|f| f.vs_paper),
            Some(0.0)
        );
        assert_eq!(
            oracle.figure(Metric::Makespan).and_then(|f| f.vs_oracle),
            Some(1.0)
        );
    }

    #[test]
    fn without_paper_or_oracle_there_are_no_ratios() {
        let runs = vec![run("memory", 0, 1, 10.0, 3), run("memory", 0, 2, 12.0, 3)];
        let t = &tables(&runs, &names(&["memory"]))[0];
        let r = &t.rows[0];
        assert_eq!(r.stalled_vs_paper, None);
        assert!(
            r.figures
                .iter()
                .all(|f| f.vs_paper.is_none() && f.vs_oracle.is_none())
        );
        assert_eq!(
            r.figure(Metric::Makespan)
                .and_then(|f| f.stats)
                .map(|s| s.median),
            Some(11.0)
        );
    }

    #[test]
    fn stalls_completions_and_dispatch_counts() {
        let stalled = |strategy: &str, seed: u64| RunReport {
            completed: false,
            stalled: true,
            failed_dispatches: 2,
            invalid_dispatches: 1,
            near_human_s: 0.0,
            ..run(strategy, 2, seed, 140.0, 90)
        };
        let runs = vec![
            stalled("paper", 1),
            stalled("paper", 2),
            run("paper", 2, 3, 30.0, 20),
            stalled("memory", 1),
            run("memory", 2, 2, 20.0, 5),
            run("memory", 2, 3, 25.0, 5),
        ];
        let t = &tables(&runs, &names(&["paper", "memory"]))[0];
        let paper = t.row("paper").expect("paper");
        assert_eq!((paper.runs, paper.completed, paper.stalled), (3, 1, 2));
        let memory = t.row("memory").expect("memory");
        assert_eq!((memory.runs, memory.completed, memory.stalled), (3, 2, 1));
        assert_eq!(memory.stalled_vs_paper, Some(0.5));
        let failed = memory.figure(Metric::FailedDispatches).expect("failed");
        let s = failed.stats.expect("stats");
        assert_eq!((s.median, s.min, s.max), (0.0, 0.0, 2.0));
        // Per seed: 2/2 = 1, 0/2 = 0, 0/0 = 1 -> median 1.
        assert_eq!(failed.vs_paper, Some(1.0));
        // The makespan of a stalled run is the time it stopped.
        let mk = paper
            .figure(Metric::Makespan)
            .and_then(|f| f.stats)
            .expect("stats");
        assert_eq!((mk.median, mk.max), (140.0, 140.0));
    }

    #[test]
    fn runs_that_completed_with_operations_not_done_are_counted() {
        let early = RunReport {
            done_by: DoneBy(vec![("robot-1".into(), 1), ("human-1".into(), 2)]),
            ..run("memory", 1, 1, 9.0, 3)
        };
        assert!(ended_early(&early), "3 of 4 operations done");
        let fine = RunReport {
            done_by: DoneBy(vec![("robot-1".into(), 1), ("human-1".into(), 3)]),
            ..run("memory", 1, 2, 9.0, 3)
        };
        assert!(!ended_early(&fine));
        // A stalled run has operations left by definition: not "early".
        let stalled = RunReport {
            completed: false,
            stalled: true,
            done_by: DoneBy(vec![("robot-1".into(), 1)]),
            ..run("memory", 1, 3, 9.0, 3)
        };
        assert!(!ended_early(&stalled));
        let t = &tables(&[early, fine, stalled], &names(&["memory"]))[0];
        assert_eq!(t.rows[0].ended_early, 1);
    }

    #[test]
    fn no_stalls_in_paper_and_some_elsewhere_is_an_infinite_ratio() {
        let runs = vec![
            run("paper", 0, 1, 10.0, 3),
            RunReport {
                stalled: true,
                completed: false,
                ..run("memory", 0, 1, 10.0, 3)
            },
        ];
        let t = &tables(&runs, &names(&["paper", "memory"]))[0];
        assert_eq!(t.row("paper").and_then(|r| r.stalled_vs_paper), Some(1.0));
        assert_eq!(
            t.row("memory").and_then(|r| r.stalled_vs_paper),
            Some(f64::INFINITY)
        );
    }
}
