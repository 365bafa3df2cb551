//! Writes a sample report to stdout, to look at in a browser:
//! `cargo run -p flexteam-report --example sample -- palletizing > /tmp/r.html`
//! (`small`, `palletizing` from a trace, or `large`: 10 agents, 10,000 activities), or
//! `cargo run -p flexteam-report --example sample -- trace FILE.jsonl` for a real trace, or
//! `... -- checked TASK.xml FILE.jsonl` for a real trace checked against its model.

#[path = "../tests/common/mod.rs"]
mod common;

use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let which = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "palletizing".to_string());
    let html = match which.as_str() {
        "small" => {
            let (t, m) = common::small();
            flexteam_report::render(&t, &m)
        }
        "large" => {
            let (t, m) = common::large(10, 1000);
            flexteam_report::render(&t, &m)
        }
        "trace" => {
            let path = std::env::args()
                .nth(2)
                .ok_or("usage: sample trace FILE.jsonl")?;
            flexteam_report::render_trace(&std::fs::read_to_string(path)?)?
        }
        "checked" => {
            let (Some(task), Some(trace)) = (std::env::args().nth(2), std::env::args().nth(3))
            else {
                return Err("usage: sample checked TASK.xml FILE.jsonl".into());
            };
            let registry = flexteam_model::Registry::default();
            let model = flexteam_model::load(&std::fs::read_to_string(task)?, &registry)?;
            let trace = std::fs::read_to_string(trace)?;
            flexteam_report::render_checked_trace(&model.task, &model.conditions, &trace)?
        }
        _ => flexteam_report::render_trace(&common::palletizing_trace())?,
    };
    std::io::stdout().write_all(html.as_bytes())?;
    Ok(())
}
