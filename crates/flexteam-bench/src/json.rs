//! The tables as one JSON document (`flexteam bench --json`), for scripts.
//!
//! Shape: `{"settings": {...}, "how_to_read": [...], "tables": [TABLE, ...], "imported": {...}}`
//! where a TABLE is `{"task", "robots", "humans", "seeds", "rows": [ROW, ...]}` and a ROW is
//! `{"strategy", "runs", "completed", "ended_early", "stalled", "stalled_vs_paper", "makespan_s": FIGURE,
//! "sensor_ops": FIGURE, ...}` with FIGURE = `{"median", "min", "max", "q1", "q3",
//! "vs_paper"}` (and `"vs_oracle"` for the makespan). A ratio is a number, or `null` when
//! it has no finite value (no reference strategy in the run, or a reference of 0 under a
//! positive figure). Numbers are rounded to 1e-3; `imported` is there only with `--imported`.

use crate::imported::Imported;
use crate::stats::Stats;
use crate::table::{Metric, Table};
use crate::{Bench, HOW_TO_READ};
use serde_json::{Map, Value, json};

/// Rounded to 1e-3, whole numbers as integers; non-finite as `null`.
pub fn number(x: f64) -> Value {
    if !x.is_finite() {
        Value::Null
    } else if x.fract() == 0.0 && x.abs() < 9.0e15 {
        Value::from(x as i64)
    } else {
        Value::from((x * 1000.0).round() / 1000.0)
    }
}

fn ratio(r: Option<f64>) -> Value {
    r.map_or(Value::Null, number)
}

fn stats(s: Option<Stats>) -> Map<String, Value> {
    let mut m = Map::new();
    let get = |f: fn(&Stats) -> f64| s.as_ref().map_or(Value::Null, |s| number(f(s)));
    m.insert("median".into(), get(|s| s.median));
    m.insert("min".into(), get(|s| s.min));
    m.insert("max".into(), get(|s| s.max));
    m.insert("q1".into(), get(|s| s.q1));
    m.insert("q3".into(), get(|s| s.q3));
    m
}

fn table(t: &Table) -> Value {
    let rows: Vec<Value> = t
        .rows
        .iter()
        .map(|r| {
            let mut row = Map::new();
            row.insert("strategy".into(), Value::from(r.strategy.clone()));
            row.insert("runs".into(), Value::from(r.runs));
            row.insert("completed".into(), Value::from(r.completed));
            row.insert("ended_early".into(), Value::from(r.ended_early));
            row.insert("stalled".into(), Value::from(r.stalled));
            row.insert("stalled_vs_paper".into(), ratio(r.stalled_vs_paper));
            for f in &r.figures {
                let mut m = stats(f.stats);
                m.insert("vs_paper".into(), ratio(f.vs_paper));
                if f.metric == Metric::Makespan {
                    m.insert("vs_oracle".into(), ratio(f.vs_oracle));
                }
                row.insert(f.metric.key().into(), Value::Object(m));
            }
            Value::Object(row)
        })
        .collect();
    json!({
        "task": t.task,
        "robots": t.robots,
        "humans": t.humans,
        "seeds": t.seeds.len(),
        "rows": rows,
    })
}

fn imported(imp: &Imported) -> Value {
    let rows: Vec<Value> = imp
        .rows
        .iter()
        .map(|r| {
            let y = &r.yardsticks;
            let mut results = Map::new();
            for m in &r.results {
                let mut v = Map::new();
                v.insert("runs".into(), Value::from(m.runs));
                v.insert("completed".into(), Value::from(m.completed));
                v.insert("stalled".into(), Value::from(m.stalled));
                v.insert("ended_early".into(), Value::from(m.ended_early));
                v.insert("makespan_s".into(), Value::Object(stats(m.makespan)));
                v.insert("vs_lower_bound".into(), ratio(m.vs_lower_bound));
                v.insert("vs_list_schedule".into(), ratio(m.vs_list_schedule));
                results.insert(m.strategy.clone(), Value::Object(v));
            }
            json!({
                "file": r.file,
                "operations": y.operations,
                "edges": y.edges,
                "robots": r.robots,
                "humans": r.humans,
                "agents": y.agents,
                "critical_path_s": number(y.critical_path_s),
                "total_work_s": number(y.total_work_s),
                "lower_bound_s": number(y.lower_bound_s),
                "list_schedule_s": number(y.list_schedule_s),
                "stall_after_s": number(r.stall_after_s),
                "max_time_s": number(r.max_time_s),
                "strategies": results,
            })
        })
        .collect();
    json!({
        "dir": imp.dir,
        "durations": imp.timing.describe(),
        "simulator_uses_robot_hints": imp.timing.robot_hints,
        "simulator_uses_human_hints": imp.timing.human_hints,
        "humans": imp.humans,
        "seeds": imp.seeds,
        "strategies": imp.strategies,
        "rows": rows,
    })
}

/// The whole document.
pub fn document(b: &Bench) -> Value {
    let s = &b.settings;
    let tasks: Vec<Value> = s
        .tasks
        .iter()
        .map(|t| json!({"file": t.file, "task": t.task}))
        .collect();
    let mut doc = Map::new();
    doc.insert(
        "settings".into(),
        json!({
            "command": s.command,
            "tasks": tasks,
            "strategies": s.strategies,
            "humans": s.humans,
            "robots": s.robots,
            "seeds": s.seeds,
            "stall_after_s": number(s.stall_after_s),
            "max_time_s": number(s.max_time_s),
        }),
    );
    doc.insert("how_to_read".into(), json!(HOW_TO_READ));
    doc.insert(
        "tables".into(),
        Value::Array(b.tables.iter().map(table).collect()),
    );
    if let Some(imp) = &b.imported {
        doc.insert("imported".into(), imported(imp));
    }
    Value::Object(doc)
}
