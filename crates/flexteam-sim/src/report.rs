//! The metrics of a run exactly as simulation.md's RUN object, and the summary over runs.

use serde::Serialize;
use serde::ser::SerializeMap;
use serde_json::{Map, Value};

/// One run's metrics; serialises to the spec's RUN object, field for field and in order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    pub task: String,
    pub strategy: String,
    pub seed: u64,
    pub robots: usize,
    pub humans: usize,
    pub completed: bool,
    pub stalled: bool,
    pub makespan_s: f64,
    pub operations: usize,
    /// Operations each agent physically did, robots first, in scenario order, zeros included.
    pub done_by: DoneBy,
    pub sensor_ops: u64,
    pub images: u64,
    pub robot_time_s: RobotTime,
    pub camera_travel_m: f64,
    pub failed_dispatches: u64,
    pub invalid_dispatches: u64,
    /// Robot time spent within [`crate::NEAR_HUMAN_M`] of a position where a person's hand
    /// was working, seconds, summed over the robots (issue 5's ergonomics and safety figure).
    pub near_human_s: f64,
}

/// Summed over robots.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RobotTime {
    pub executing: f64,
    pub sensing: f64,
    pub idle: f64,
}

/// Agent id to count, in a fixed order (a map would sort robots among humans).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DoneBy(pub Vec<(String, u64)>);

impl Serialize for DoneBy {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

/// The spec's `summary`: median, minimum and maximum of every number over the runs (by
/// its path in RUN, nested the same way), and the counts of completed and stalled runs.
/// The seed is left out: its median means nothing.
pub fn summary(runs: &[RunReport]) -> Value {
    let values: Vec<Value> = runs
        .iter()
        .filter_map(|r| serde_json::to_value(r).ok())
        .collect();
    let mut out = Map::new();
    out.insert("runs".into(), Value::from(runs.len()));
    out.insert(
        "completed".into(),
        Value::from(runs.iter().filter(|r| r.completed).count()),
    );
    out.insert(
        "stalled".into(),
        Value::from(runs.iter().filter(|r| r.stalled).count()),
    );
    if let Some(Value::Object(first)) = values.first() {
        for (key, v) in first {
            if let Some(s) = summarise(key, v, &values, &[]) {
                out.insert(key.clone(), s);
            }
        }
    }
    Value::Object(out)
}

fn summarise(key: &str, sample: &Value, all: &[Value], path: &[&str]) -> Option<Value> {
    let mut path = path.to_vec();
    path.push(key);
    match sample {
        Value::Number(_) => {
            let mut xs: Vec<f64> = all
                .iter()
                .filter_map(|v| lookup(v, &path).and_then(Value::as_f64))
                .collect();
            xs.sort_by(f64::total_cmp);
            let median = if xs.is_empty() {
                return None;
            } else if xs.len() % 2 == 1 {
                xs[xs.len() / 2]
            } else {
                (xs[xs.len() / 2 - 1] + xs[xs.len() / 2]) / 2.0
            };
            let mut m = Map::new();
            m.insert("median".into(), number(median));
            m.insert("min".into(), number(xs[0]));
            m.insert("max".into(), number(xs[xs.len() - 1]));
            Some(Value::Object(m))
        }
        Value::Object(fields) => {
            let mut m = Map::new();
            for (k, v) in fields {
                if let Some(s) = summarise(k, v, all, &path) {
                    m.insert(k.clone(), s);
                }
            }
            Some(Value::Object(m))
        }
        _ => None,
    }
}

fn lookup<'v>(v: &'v Value, path: &[&str]) -> Option<&'v Value> {
    path.iter().try_fold(v, |v, k| v.get(*k))
}

/// Whole numbers stay integers in the JSON; others are rounded to the millisecond or millimetre.
fn number(x: f64) -> Value {
    if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::from(x as i64)
    } else {
        Value::from((x * 1000.0).round() / 1000.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(seed: u64, makespan: f64, completed: bool) -> RunReport {
        RunReport {
            task: "t".into(),
            strategy: "paper".into(),
            seed,
            robots: 1,
            humans: 1,
            completed,
            stalled: !completed,
            makespan_s: makespan,
            operations: 5,
            done_by: DoneBy(vec![("robot-1".into(), 3), ("human-1".into(), 2)]),
            sensor_ops: 10 + seed,
            images: 10 + seed,
            robot_time_s: RobotTime::default(),
            camera_travel_m: 1.5,
            failed_dispatches: 0,
            invalid_dispatches: 0,
            near_human_s: 0.0,
        }
    }

    #[test]
    fn run_json_has_the_spec_fields_in_order() {
        let s = serde_json::to_string(&run(1, 61.2, true)).expect("serialises");
        let keys = [
            "task",
            "strategy",
            "seed",
            "robots",
            "humans",
            "completed",
            "stalled",
            "makespan_s",
            "operations",
            "done_by",
            "sensor_ops",
            "images",
            "robot_time_s",
            "camera_travel_m",
            "failed_dispatches",
            "invalid_dispatches",
        ];
        let mut at = 0;
        for k in keys {
            let i = s[at..].find(&format!("\"{k}\"")).map(|i| i + at);
            assert!(i.is_some(), "{k} missing or out of order in {s}");
            at = i.unwrap_or(at);
        }
        assert!(s.contains(r#""done_by":{"robot-1":3,"human-1":2}"#), "{s}");
    }

    #[test]
    fn summary_has_median_min_max_and_counts() {
        let s = summary(&[run(1, 10.0, true), run(2, 30.0, false), run(3, 20.0, true)]);
        assert_eq!(s["completed"], 2);
        assert_eq!(s["stalled"], 1);
        assert_eq!(s["makespan_s"]["median"], 20);
        assert_eq!(s["makespan_s"]["min"], 10);
        assert_eq!(s["sensor_ops"]["max"], 13);
        assert_eq!(s["done_by"]["human-1"]["median"], 2);
        assert_eq!(s["robot_time_s"]["idle"]["max"], 0);
        // Regression: `seed` was left out, and the spec asks for every number.
        assert_eq!(s["seed"]["min"], 1);
        assert_eq!(s["seed"]["max"], 3);
    }
}
