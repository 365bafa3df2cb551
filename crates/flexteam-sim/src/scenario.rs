//! The scenario: who is in the cell, how fast, and when they come and go; read from simulation.md's TOML or built from `--humans N --robots N`.
//!
//! Unknown keys are refused with the key and its line: a typo (`spede = 0.4`) must not
//! silently run a different experiment.

use crate::SimError;
use serde::Deserialize;

/// Defaults from simulation.md.
pub const DEFAULT_STALL_AFTER_S: f64 = 120.0;
pub const DEFAULT_MAX_TIME_S: f64 = 3600.0;
/// The most simulated time a scenario file's `stall_after_s` and `max_time_s` may give a
/// run, about 11 days. With both out of reach, `paper` cycling on a chain (the stall
/// execution.md names), or any robot that keeps looking or waiting, made the simulator
/// run on for ever; at this limit such a run ends within half a minute.
pub const MAX_RUN_S: f64 = 1e6;
/// The largest team a user's count may ask [`Scenario::team`] for (`simulate --humans`,
/// `--robots`, a cell file's `[virtual] humans`), or a scenario file may list: a billion
/// people was an allocation of 104 GB and an abort, not a message.
pub const MAX_TEAM_HUMANS: usize = 10_000;
pub const MAX_TEAM_ROBOTS: usize = 1_000;
pub const DEFAULT_SEED: u64 = 1;
/// The oldest a verification image may be allowed to be ([`RobotConfig::verify_max_age_s`]):
/// execution.md asks for a small age, and people change a table within seconds.
pub const MAX_VERIFY_AGE_S: f64 = 10.0;

#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The seed used when the command line gives none.
    pub seed: u64,
    pub stall_after_s: f64,
    pub max_time_s: f64,
    pub robots: Vec<RobotConfig>,
    pub humans: Vec<HumanConfig>,
}

/// A robot's timings (simulation.md's defaults). Base and reach come from the workcell.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotConfig {
    pub id: String,
    /// Arm speed, m/s, straight line between points.
    pub speed: f64,
    pub grasp_s: f64,
    pub release_s: f64,
    pub stamp_s: f64,
    /// Settle and capture after the camera arrived.
    pub capture_s: f64,
    /// The fraction of grasps that fail because the object slips from the gripper (a worn
    /// gripper), from 0 (never, the default) to below 1.
    pub grasp_failure_rate: f64,
    /// `memory` only: the oldest the image of an operation's grasp position may be when it
    /// is dispatched, seconds (execution.md: 0, the default, is an image taken for the
    /// dispatch). More saves pictures, at the risk of acting on what a person just changed.
    pub verify_max_age_s: f64,
}

impl RobotConfig {
    pub fn new(id: impl Into<String>) -> Self {
        RobotConfig {
            id: id.into(),
            speed: 0.5,
            grasp_s: 1.0,
            release_s: 1.0,
            stamp_s: 2.0,
            capture_s: 0.5,
            grasp_failure_rate: 0.0,
            verify_max_age_s: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct HumanConfig {
    pub id: String,
    /// Multiplies every default human duration: 0.5 is twice as fast.
    pub pace: f64,
    pub join_s: f64,
    pub leave_s: Option<f64>,
    /// Object types or templates chosen first.
    pub prefers: Vec<String>,
    pub breaks: Vec<Break>,
}

impl HumanConfig {
    pub fn new(id: impl Into<String>) -> Self {
        HumanConfig {
            id: id.into(),
            pace: 1.0,
            join_s: 0.0,
            leave_s: None,
            prefers: Vec::new(),
            breaks: Vec::new(),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Break {
    pub at_s: f64,
    pub for_s: f64,
}

/// The top-level keys of a cell file (`flexteam run --cell`, docs/run.md) that a scenario
/// never has. Both are TOML and sit side by side in a project, so they are easily mixed up.
const CELL_FILE_KEYS: [&str; 8] = [
    "name",
    "robots",
    "strategy",
    // A robot's key in a scenario (`[[robot]] verify_max_age_s`), a cell's at the top.
    "verify_max_age_s",
    "network",
    "virtual",
    "journal",
    "perception",
];

/// The keys of `src` that only a cell file has (in a fixed order): empty for a scenario,
/// however broken, and for text that is not TOML.
pub fn cell_file_keys(src: &str) -> Vec<&'static str> {
    let Ok(table) = src.parse::<toml::Table>() else {
        return Vec::new();
    };
    CELL_FILE_KEYS
        .into_iter()
        .filter(|k| table.contains_key(*k))
        .collect()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    seed: Option<u64>,
    stall_after_s: Option<f64>,
    max_time_s: Option<f64>,
    #[serde(default)]
    robot: Vec<RawRobot>,
    #[serde(default)]
    human: Vec<RawHuman>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    id: String,
    speed: Option<f64>,
    grasp_s: Option<f64>,
    release_s: Option<f64>,
    stamp_s: Option<f64>,
    capture_s: Option<f64>,
    grasp_failure_rate: Option<f64>,
    verify_max_age_s: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHuman {
    id: String,
    pace: Option<f64>,
    join_s: Option<f64>,
    leave_s: Option<f64>,
    #[serde(default)]
    prefers: Vec<String>,
    #[serde(default, rename = "break")]
    breaks: Vec<RawBreak>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBreak {
    at_s: f64,
    for_s: f64,
}

impl Default for Scenario {
    /// One robot, no humans.
    fn default() -> Self {
        Scenario::team(0, 1)
    }
}

/// A scenario's stall and time limits (seconds) fitted to a task's time scale. The
/// defaults (no completion for 120 s is a stall, stop at 3600 s) suit operations of a few
/// seconds; published task times run to thousands of time units, read as seconds, and
/// under the defaults every run would "stall" inside its first operation. So a stall is
/// no completion for 120 s plus three times the longest operation (the humans' spread
/// and a busy team included), and the limit is 3600 s plus three times the total work (a
/// single agent doing everything, three times over).
pub fn limits(durations: &[f64], stall_after_s: f64, max_time_s: f64) -> (f64, f64) {
    let finite = || {
        durations
            .iter()
            .copied()
            .filter(|d| d.is_finite() && *d > 0.0)
    };
    let longest = finite().fold(0.0, f64::max);
    let total: f64 = finite().sum();
    (stall_after_s + 3.0 * longest, max_time_s + 3.0 * total)
}

impl Scenario {
    /// Fits the limits to the task's duration hints ([`limits`]), for a scenario made with
    /// [`Scenario::team`]: the command line and the studio run a task with hints alike.
    pub fn fit_to_hints(&mut self, task: &flexteam_model::Task) {
        let hints: Vec<f64> = task
            .operations
            .iter()
            .flat_map(|o| [o.robot_duration_s, o.human_duration_s])
            .flatten()
            .collect();
        if !hints.is_empty() {
            (self.stall_after_s, self.max_time_s) =
                limits(&hints, self.stall_after_s, self.max_time_s);
        }
    }

    /// The default scenario of `--humans N --robots N`: `human-1`..., `robot-1`..., pace 1,
    /// present the whole time.
    pub fn team(humans: usize, robots: usize) -> Scenario {
        Scenario {
            seed: DEFAULT_SEED,
            stall_after_s: DEFAULT_STALL_AFTER_S,
            max_time_s: DEFAULT_MAX_TIME_S,
            robots: (1..=robots)
                .map(|i| RobotConfig::new(format!("robot-{i}")))
                .collect(),
            humans: (1..=humans)
                .map(|i| HumanConfig::new(format!("human-{i}")))
                .collect(),
        }
    }

    /// Reads a scenario file's text and checks every value.
    pub fn from_toml(src: &str) -> Result<Scenario, SimError> {
        let raw: RawScenario = toml::from_str(src).map_err(|e| {
            let mut why = e.to_string().trim_end().to_string();
            let keys = cell_file_keys(src);
            if !keys.is_empty() {
                why.push_str(&format!(
                    "\nthis is a cell file for `flexteam run --cell` (it has {}), not a simulation scenario: give `--scenario` a file with `seed`, `stall_after_s`, `max_time_s`, `[[robot]]` and `[[human]]` (docs/simulation.md)",
                    keys.iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            SimError::Scenario(why)
        })?;
        let mut robots = Vec::new();
        for r in raw.robot {
            let d = RobotConfig::new(r.id);
            robots.push(RobotConfig {
                speed: r.speed.unwrap_or(d.speed),
                grasp_s: r.grasp_s.unwrap_or(d.grasp_s),
                release_s: r.release_s.unwrap_or(d.release_s),
                stamp_s: r.stamp_s.unwrap_or(d.stamp_s),
                capture_s: r.capture_s.unwrap_or(d.capture_s),
                grasp_failure_rate: r.grasp_failure_rate.unwrap_or(d.grasp_failure_rate),
                verify_max_age_s: r.verify_max_age_s.unwrap_or(d.verify_max_age_s),
                ..d
            });
        }
        let humans = raw
            .human
            .into_iter()
            .map(|h| HumanConfig {
                pace: h.pace.unwrap_or(1.0),
                join_s: h.join_s.unwrap_or(0.0),
                leave_s: h.leave_s,
                prefers: h.prefers,
                breaks: h
                    .breaks
                    .into_iter()
                    .map(|b| Break {
                        at_s: b.at_s,
                        for_s: b.for_s,
                    })
                    .collect(),
                id: h.id,
            })
            .collect();
        let s = Scenario {
            seed: raw.seed.unwrap_or(DEFAULT_SEED),
            stall_after_s: raw.stall_after_s.unwrap_or(DEFAULT_STALL_AFTER_S),
            max_time_s: raw.max_time_s.unwrap_or(DEFAULT_MAX_TIME_S),
            robots,
            humans,
        };
        s.validate()?;
        // Only a file's limits: a real-time cell sets them out of reach on purpose, since
        // the wall clock paces it and a person stops it.
        for (key, v) in s.limits() {
            if v > MAX_RUN_S {
                return Err(SimError::Scenario(format!(
                    "`{key}` is {v:e} s; a run can simulate at most {MAX_RUN_S:e} s (about 11 days): give a smaller limit"
                )));
            }
        }
        Ok(s)
    }

    /// The run's two time limits, by their keys.
    fn limits(&self) -> [(&'static str, f64); 2] {
        [
            ("stall_after_s", self.stall_after_s),
            ("max_time_s", self.max_time_s),
        ]
    }

    /// Checks the values a file or a caller gave: positive durations and speeds, unique ids.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::Scenario(m));
        // As on the command line: 100,000 `[[human]]` tables ran for minutes.
        if self.humans.len() > MAX_TEAM_HUMANS || self.robots.len() > MAX_TEAM_ROBOTS {
            return bad(format!(
                "{} [[robot]] and {} [[human]] tables; a scenario may have at most {MAX_TEAM_ROBOTS} robots and {MAX_TEAM_HUMANS} people",
                self.robots.len(),
                self.humans.len()
            ));
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        let non_negative = |v: f64| v.is_finite() && v >= 0.0;
        for (key, v) in self.limits() {
            if !positive(v) {
                return bad(format!(
                    "`{key}` must be a positive number of seconds, not {v}"
                ));
            }
        }
        if self.robots.is_empty() && self.humans.is_empty() {
            return bad(
                "the scenario has no [[robot]] and no [[human]]: nobody would work; add at least one"
                    .to_string(),
            );
        }
        let mut ids: Vec<&str> = Vec::new();
        for r in &self.robots {
            for (key, v) in [
                ("speed", r.speed),
                ("grasp_s", r.grasp_s),
                ("release_s", r.release_s),
                ("stamp_s", r.stamp_s),
                ("capture_s", r.capture_s),
            ] {
                let ok = if key == "speed" {
                    positive(v)
                } else {
                    non_negative(v)
                };
                if !ok {
                    let what = if key == "speed" {
                        "a positive number"
                    } else {
                        "zero or a positive number"
                    };
                    return bad(format!("robot `{}`: `{key}` must be {what}, not {v}", r.id));
                }
            }
            let p = r.grasp_failure_rate;
            if !(p.is_finite() && (0.0..1.0).contains(&p)) {
                return bad(format!(
                    "robot `{}`: `grasp_failure_rate` must be a fraction from 0 to below 1 (e.g. 0.1 for one grasp in ten), not {p}",
                    r.id
                ));
            }
            let a = r.verify_max_age_s;
            if !(a.is_finite() && (0.0..=MAX_VERIFY_AGE_S).contains(&a)) {
                return bad(format!(
                    "robot `{}`: `verify_max_age_s` must be from 0 to {MAX_VERIFY_AGE_S} s (0, the default, verifies each dispatch with an image taken for it), not {a}",
                    r.id
                ));
            }
            ids.push(&r.id);
        }
        for h in &self.humans {
            if !positive(h.pace) {
                return bad(format!(
                    "human `{}`: `pace` must be a positive number, not {}",
                    h.id, h.pace
                ));
            }
            if !non_negative(h.join_s) {
                return bad(format!(
                    "human `{}`: `join_s` must be a time of at least 0 s, not {}",
                    h.id, h.join_s
                ));
            }
            if let Some(l) = h.leave_s
                && (!non_negative(l) || l < h.join_s)
            {
                return bad(format!(
                    "human `{}`: `leave_s` ({l}) must not be before `join_s` ({})",
                    h.id, h.join_s
                ));
            }
            for b in &h.breaks {
                if !non_negative(b.at_s) || !non_negative(b.for_s) {
                    return bad(format!(
                        "human `{}`: a break needs `at_s` and `for_s` of at least 0 s, not {} and {}",
                        h.id, b.at_s, b.for_s
                    ));
                }
            }
            ids.push(&h.id);
        }
        for (i, id) in ids.iter().enumerate() {
            if id.is_empty() {
                return bad("an agent has an empty `id`".into());
            }
            // Ids name agents in reports and traces: `"robot-1 "` was a second robot
            // beside `"robot-1"`, told apart by an invisible space.
            if id.trim().len() != id.len() || id.chars().any(char::is_control) {
                return bad(format!(
                    "the id {id:?} has spaces at its ends or control characters; write it without them"
                ));
            }
            if ids[..i].contains(id) {
                return bad(format!("two agents have the id `{id}`; give each its own"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_grow_with_the_time_scale() {
        assert_eq!(limits(&[], 120.0, 3600.0), (120.0, 3600.0));
        assert_eq!(limits(&[2.0, 1000.0, 8.0], 120.0, 3600.0), (3120.0, 6630.0));
    }

    const SPEC: &str = r#"
seed = 1
stall_after_s = 120
max_time_s = 3600

[[robot]]
id = "robot-1"
speed = 0.5            # m/s

[[human]]
id = "human-1"
pace = 1.0             # multiplies the default human durations
join_s = 0.0
leave_s = 90.0         # optional
prefers = ["lid"]      # optional: object types or templates chosen first

[[human.break]]
at_s = 30.0
for_s = 20.0
"#;

    #[test]
    fn reads_the_spec_example() {
        let s = Scenario::from_toml(SPEC).expect("spec example");
        assert_eq!(s.robots, vec![RobotConfig::new("robot-1")]);
        assert_eq!(s.humans.len(), 1);
        let h = &s.humans[0];
        assert_eq!(h.leave_s, Some(90.0));
        assert_eq!(h.prefers, vec!["lid".to_string()]);
        assert_eq!(
            h.breaks,
            vec![Break {
                at_s: 30.0,
                for_s: 20.0
            }]
        );
    }

    #[test]
    fn an_unknown_key_is_named_with_its_line() {
        let src = SPEC.replace("speed = 0.5", "spede = 0.5");
        let e = Scenario::from_toml(&src).expect_err("typo").to_string();
        assert!(e.contains("spede"), "{e}");
        assert!(e.contains("line 8"), "{e}");
    }

    /// examples/cells/virtual.toml writes out every field a cell file has (docs/run.md).
    const FULL_CELL: &str = include_str!("../../../examples/cells/virtual.toml");

    #[test]
    fn a_cell_file_given_as_a_scenario_is_named_as_one() {
        let e = Scenario::from_toml(FULL_CELL)
            .expect_err("a cell file")
            .to_string();
        assert!(e.contains("line 10"), "the toml error's place stays: {e}");
        assert!(
            e.contains("this is a cell file for `flexteam run --cell` (it has `name`, `robots`"),
            "{e}"
        );
    }

    #[test]
    fn every_key_of_a_cell_file_is_known_as_one_and_no_key_of_a_scenario_is() {
        let table: toml::Table = FULL_CELL.parse().expect("toml");
        let mut keys: Vec<&str> = table.keys().map(String::as_str).collect();
        keys.sort_unstable();
        let mut known = cell_file_keys(FULL_CELL);
        known.sort_unstable();
        assert_eq!(known, keys);
        assert!(cell_file_keys(SPEC).is_empty());
        // A broken scenario is still a scenario, and so is what is not TOML at all.
        assert!(cell_file_keys(&SPEC.replace("speed = 0.5", "spede = 0.5")).is_empty());
        assert!(cell_file_keys("robots = [").is_empty());
    }

    #[test]
    fn bad_values_are_refused() {
        for (from, to) in [
            ("pace = 1.0", "pace = 0.0"),
            ("leave_s = 90.0", "leave_s = -1.0"),
            ("id = \"human-1\"", "id = \"robot-1\""),
            ("id = \"human-1\"", "id = \"human-1 \""),
            ("id = \"human-1\"", "id = \"hu\\tman\""),
            ("stall_after_s = 120", "stall_after_s = 0"),
            // Regression: with both limits this large, a robot that kept waiting made the
            // simulator run on for ever.
            ("stall_after_s = 120", "stall_after_s = 1e300"),
            ("max_time_s = 3600", "max_time_s = 1e8"),
        ] {
            assert!(
                Scenario::from_toml(&SPEC.replace(from, to)).is_err(),
                "{to}"
            );
        }
    }

    #[test]
    fn a_limit_too_large_is_named_with_the_largest_allowed() {
        let e = Scenario::from_toml(&SPEC.replace("max_time_s = 3600", "max_time_s = 1e300"))
            .expect_err("too large")
            .to_string();
        assert!(
            e.contains("`max_time_s` is 1e300 s") && e.contains("at most 1e6 s"),
            "{e}"
        );
    }

    /// Regression: the command line capped the team, a scenario file did not, and 100,000
    /// `[[human]]` tables ran for minutes.
    #[test]
    fn a_scenario_file_has_the_command_lines_team_limits() {
        let humans: String = (0..=MAX_TEAM_HUMANS)
            .map(|i| format!("[[human]]\nid = \"h{i}\"\n"))
            .collect();
        let e = Scenario::from_toml(&humans)
            .expect_err("too many")
            .to_string();
        assert!(
            e.contains("10001 [[human]]") && e.contains("at most 1000 robots and 10000 people"),
            "{e}"
        );
        let robots: String = (0..=MAX_TEAM_ROBOTS)
            .map(|i| format!("[[robot]]\nid = \"r{i}\"\n"))
            .collect();
        assert!(Scenario::from_toml(&robots).is_err());
        assert!(
            Scenario::team(MAX_TEAM_HUMANS, MAX_TEAM_ROBOTS)
                .validate()
                .is_ok()
        );
    }

    #[test]
    fn the_default_team() {
        let s = Scenario::team(2, 1);
        assert_eq!(s.humans[1].id, "human-2");
        assert_eq!(s.robots[0].id, "robot-1");
        assert!(s.validate().is_ok());
    }
}
