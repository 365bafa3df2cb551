//! Checks a simulator trace against its task model and prints the verdict:
//! `cargo run -p flexteam-trace --example check -- TASK.xml TRACE.jsonl [RUN.json]`
//! (RUN.json: the output of `simulate --json`; its first run's figures are compared).
//! Exit status 1 when the trace has violations.

use flexteam_model::{Registry, load};
use flexteam_trace::{Options, Reported, check_with};
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(task), Some(trace)) = (args.first(), args.get(1)) else {
        return Err("usage: check TASK.xml TRACE.jsonl [RUN.json]".into());
    };
    let model = load(&std::fs::read_to_string(task)?, &Registry::default())?;
    let reported = match args.get(2) {
        Some(path) => {
            let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path)?)?;
            let run = json.get("runs").and_then(|r| r.get(0)).unwrap_or(&json);
            Reported::from_run(run)
        }
        None => Reported::default(),
    };
    let options = Options {
        registry: None,
        reported,
    };
    let report = check_with(
        &model.task,
        &model.conditions,
        &std::fs::read_to_string(trace)?,
        &options,
    );
    let mut out = std::io::stdout();
    write!(out, "{report}")?;
    writeln!(
        out,
        "dispatches {}, invalid {}, failed {}, images {}, positions seen {} (unknown {}, wrong {})",
        report.stats.dispatches,
        report.stats.invalid_dispatches,
        report.stats.failed_dispatches,
        report.stats.images,
        report.stats.positions_seen,
        report.stats.seen_unknown,
        report.stats.seen_wrong
    )?;
    if !report.is_ok() {
        std::process::exit(1);
    }
    Ok(())
}
