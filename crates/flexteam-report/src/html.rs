//! The HTML page: title, metrics, the Gantt chart and the "who did which operation" table.
//!
//! One self-contained string: inline CSS, inline SVG, no script, no font, no link, so the
//! file can be mailed or opened offline and shows the same everywhere. Every piece of text
//! that comes from a user's file (task, agent, operation and position ids) goes through
//! [`escape`].

use crate::gantt;
use crate::metrics::RunMetrics;
use crate::timeline::{ActivityKind, MarkerKind, Timeline};
use std::collections::HashMap;
use std::fmt::Write;

/// `write!` into a `String`, which cannot fail.
macro_rules! w {
    ($out:expr, $($arg:tt)*) => {
        let _ = write!($out, $($arg)*);
    };
}
pub(crate) use w;

/// Escapes text for HTML and SVG content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A number for people: at most `decimals` decimals, trailing zeros dropped.
pub(crate) fn num(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".to_string() } else { s }
}

pub(crate) fn secs(v: f64) -> String {
    format!("{} s", num(v, 2))
}

const CSS: &str = r#"
:root { --ink:#1f2933; --muted:#616e7c; --line:#d9dee4; --exec:#2d6cdf; --human:#e8871e; --sense:#8e5fc9; --idle:#d5dae0; --break:#f2c94c; --fail:#c62828; --ok:#2e7d32; }
* { box-sizing: border-box; }
body { margin: 24px 32px; font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; color: var(--ink); background: #fff; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 17px; margin: 28px 0 10px; }
.sub { color: var(--muted); margin: 0 0 18px; }
.badge { display: inline-block; padding: 1px 9px; border-radius: 10px; font-weight: 600; font-size: 13px; color: #fff; }
.badge.ok { background: var(--ok); } .badge.stall { background: var(--fail); } .badge.open { background: #8a6d00; }
table { border-collapse: collapse; }
.metrics td, .metrics th { padding: 4px 14px 4px 0; text-align: left; vertical-align: top; border-bottom: 1px solid #eef1f4; }
.metrics th { font-weight: 500; color: var(--muted); white-space: nowrap; }
.metrics td.n { font-variant-numeric: tabular-nums; }
.bad { color: var(--fail); font-weight: 700; } .good { color: var(--ok); font-weight: 600; }
.note { color: var(--muted); font-size: 12.5px; }
.split { display: inline-flex; width: 220px; height: 10px; border-radius: 3px; overflow: hidden; vertical-align: middle; margin-left: 10px; background: #eee; }
.split span { display: block; height: 100%; }
.chart { display: flex; align-items: flex-start; border: 1px solid var(--line); border-radius: 6px; padding: 6px 0; max-width: 100%; }
.chart .scroll { overflow-x: auto; flex: 1; }
.chart svg { display: block; }
svg text { font: 11px system-ui, -apple-system, "Segoe UI", Roboto, Arial, sans-serif; fill: var(--ink); }
svg .agent { font-size: 12.5px; font-weight: 600; }
svg .caption { fill: var(--muted); font-size: 10.5px; }
svg .tick { fill: var(--muted); font-size: 10.5px; }
svg .inbar { fill: #fff; font-size: 10.5px; pointer-events: none; }
svg .inbar.dark { fill: var(--ink); }
.k-executing { fill: var(--exec); } .k-human_task { fill: var(--human); } .k-sensing { fill: var(--sense); }
.k-idle { fill: var(--idle); } .k-break { fill: var(--break); } .k-absent { fill: url(#absent); }
rect.failed { fill-opacity: .45; stroke: var(--fail); stroke-width: 1.5; }
rect.merged { fill-opacity: .8; }
.legend { display: flex; flex-wrap: wrap; gap: 6px 18px; margin: 10px 0 0; font-size: 13px; }
.legend span { display: inline-flex; align-items: center; gap: 6px; }
.sw { display: inline-block; width: 22px; height: 12px; border-radius: 2px; }
.ops th, .ops td { padding: 3px 14px 3px 0; text-align: left; border-bottom: 1px solid #eef1f4; font-variant-numeric: tabular-nums; }
.ops th { color: var(--muted); font-weight: 500; }
.ops tr.notdone td { color: var(--fail); }
details summary { cursor: pointer; color: var(--muted); margin-bottom: 6px; }
.problems { margin: 0; padding-left: 20px; } .problems li { margin: 2px 0; }
"#;

/// The report page for one run.
pub fn render(timeline: &Timeline, metrics: &RunMetrics) -> String {
    let mut out = String::with_capacity(16 * 1024 + timeline.activities.len() * 120);
    let task = escape(&metrics.task);
    let strategy = escape(&metrics.strategy);
    w!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>flexteam simulation: {task} ({strategy}, seed {})</title>\n<style>{CSS}</style>\n</head>\n<body>\n",
        metrics.seed
    );
    header(&mut out, timeline, metrics);
    metrics_table(&mut out, metrics);
    out.push_str("<h2>Who did what, when</h2>\n");
    gantt::chart(&mut out, timeline, metrics.makespan_s);
    legend(&mut out);
    problems(&mut out, timeline);
    operations_table(&mut out, timeline);
    out.push_str("</body>\n</html>\n");
    out
}

fn header(out: &mut String, timeline: &Timeline, m: &RunMetrics) {
    w!(out, "<h1>Simulation of “{}”</h1>\n", escape(&m.task));
    let count = |n: Option<u64>, kind: crate::timeline::AgentKind, word: &str| {
        let n =
            n.unwrap_or_else(|| timeline.agents.iter().filter(|a| a.kind == kind).count() as u64);
        format!("{n} {word}{}", if n == 1 { "" } else { "s" })
    };
    let (class, status) = status(m);
    w!(
        out,
        "<p class=\"sub\">strategy <b>{}</b> · seed <b>{}</b> · {}, {} · <span class=\"badge {class}\">{status}</span></p>\n",
        escape(&m.strategy),
        m.seed,
        count(m.robots, crate::timeline::AgentKind::Robot, "robot"),
        count(m.humans, crate::timeline::AgentKind::Human, "human"),
    );
}

fn status(m: &RunMetrics) -> (&'static str, String) {
    if m.completed {
        ("ok", format!("completed in {}", secs(m.makespan_s)))
    } else if m.stalled {
        ("stall", format!("stalled at {}", secs(m.makespan_s)))
    } else {
        ("open", format!("not completed at {}", secs(m.makespan_s)))
    }
}

fn opt(v: Option<u64>) -> String {
    v.map_or_else(|| "–".to_string(), |n| n.to_string())
}

fn metrics_table(out: &mut String, m: &RunMetrics) {
    out.push_str("<h2>Metrics</h2>\n<table class=\"metrics\">\n");
    let mut row = |name: &str, value: String, note: &str| {
        w!(
            out,
            "<tr><th>{name}</th><td class=\"n\">{value}</td><td class=\"note\">{note}</td></tr>\n"
        );
    };
    let (_, status) = status(m);
    row("Outcome", escape(&status), "");
    row(
        "Makespan",
        secs(m.makespan_s),
        "simulated time from start to end",
    );
    row(
        "Operations",
        opt(m.operations),
        "task operations in the model",
    );
    let done: Vec<String> = m
        .done_by
        .iter()
        .map(|(a, n)| format!("{} {n}", escape(a)))
        .collect();
    row(
        "Done by",
        if done.is_empty() {
            "–".to_string()
        } else {
            done.join(" · ")
        },
        "operations each agent carried out",
    );
    row(
        "Sensor operations",
        opt(m.sensor_ops),
        "camera moves and captures",
    );
    row("Images", opt(m.images), "images perception classified");
    match m.robot_time_s {
        Some(rt) => {
            let total = rt.executing + rt.sensing + rt.idle;
            let pct = |v: f64| if total > 0.0 { v / total * 100.0 } else { 0.0 };
            let value = format!(
                "executing {} ({} %) · sensing {} ({} %) · idle {} ({} %)\
                 <span class=\"split\" title=\"executing / sensing / idle\">\
                 <span style=\"width:{}%;background:var(--exec)\"></span>\
                 <span style=\"width:{}%;background:var(--sense)\"></span>\
                 <span style=\"width:{}%;background:var(--idle)\"></span></span>",
                secs(rt.executing),
                num(pct(rt.executing), 0),
                secs(rt.sensing),
                num(pct(rt.sensing), 0),
                secs(rt.idle),
                num(pct(rt.idle), 0),
                num(pct(rt.executing), 2),
                num(pct(rt.sensing), 2),
                num(pct(rt.idle), 2),
            );
            row("Robot time", value, "summed over the robots");
        }
        None => row("Robot time", "–".to_string(), ""),
    }
    row(
        "Camera travel",
        m.camera_travel_m
            .map_or_else(|| "–".to_string(), |v| format!("{} m", num(v, 2))),
        "",
    );
    row(
        "Failed dispatches",
        opt(m.failed_dispatches),
        "a grasp found the object gone, e.g. a human was quicker",
    );
    let invalid = match m.invalid_dispatches {
        Some(0) => "<span class=\"good\">0</span>".to_string(),
        Some(n) => format!("<span class=\"bad\">{n}</span>"),
        None => "–".to_string(),
    };
    row(
        "Invalid dispatches",
        invalid,
        "dispatches made while the preconditions were false in the true world (safety)",
    );
    row(
        "Time near people",
        m.near_human_s
            .map_or_else(|| "–".to_string(), |v| format!("{} s", num(v, 1))),
        "robot time with the arm within 0.15 m of where a person's hand was working",
    );
    for g in &m.gave_up {
        row(
            "Gave up",
            format!(
                "{} by {} at {} s after {} failures",
                escape(&g.op),
                escape(&g.agent),
                num(g.t, 1),
                g.failures
            ),
            &format!(
                "left to the people; the last failure: {}",
                escape(&g.reason)
            ),
        );
    }
    out.push_str("</table>\n");
}

fn legend(out: &mut String) {
    out.push_str("<div class=\"legend\">");
    for k in ActivityKind::ALL {
        let style = match k {
            ActivityKind::Executing => "background:var(--exec)",
            ActivityKind::HumanTask => "background:var(--human)",
            ActivityKind::Sensing => "background:var(--sense)",
            ActivityKind::Idle => "background:var(--idle)",
            ActivityKind::Break => "background:var(--break)",
            ActivityKind::Absent => {
                "background:repeating-linear-gradient(45deg,#e4e7eb 0 3px,#fff 3px 6px);border:1px solid #d0d5db"
            }
        };
        w!(
            out,
            "<span><i class=\"sw\" style=\"{style}\"></i>{}</span>",
            k.name()
        );
    }
    out.push_str(
        "<span><i class=\"sw\" style=\"background:var(--exec);opacity:.45;outline:1.5px solid var(--fail)\"></i>failed attempt</span>",
    );
    for k in MarkerKind::ALL {
        w!(
            out,
            "<span><svg width=\"14\" height=\"14\" viewBox=\"-7 -7 14 14\">{}</svg>{}</span>",
            gantt::marker_shape(k, 0.0, 0.0),
            k.name()
        );
    }
    out.push_str(
        "</div>\n<p class=\"note\">Hover over a bar or a marker for the operation and its times. \
        A robot's sensing span runs from the end of its previous activity to the image.</p>\n",
    );
}

/// Violations a checker marked, listed in time order; the section exists only when there are some.
fn problems(out: &mut String, timeline: &Timeline) {
    const SHOWN: usize = 200;
    let mut list: Vec<_> = timeline
        .markers
        .iter()
        .filter(|m| m.kind == MarkerKind::Violation)
        .collect();
    if list.is_empty() {
        return;
    }
    list.sort_by(|a, b| a.t.total_cmp(&b.t));
    w!(
        out,
        "<h2 class=\"bad\">Problems found ({})</h2>\n<ul class=\"problems\">\n",
        list.len()
    );
    for m in list.iter().take(SHOWN) {
        let who = if m.agent.is_empty() {
            String::new()
        } else {
            format!(" · {}", escape(&m.agent))
        };
        w!(
            out,
            "<li><b>{}</b>{who}: {}</li>\n",
            secs(m.t),
            escape(&m.label)
        );
    }
    if list.len() > SHOWN {
        w!(out, "<li>… and {} more</li>\n", list.len() - SHOWN);
    }
    out.push_str("</ul>\n");
}

/// One operation in the table.
struct OpRow<'a> {
    op: &'a str,
    done: Option<(&'a str, f64, f64)>,
    failed: usize,
    observed: Vec<(&'a str, f64)>,
    first: f64,
}

fn operations_table(out: &mut String, timeline: &Timeline) {
    let mut rows: Vec<OpRow<'_>> = Vec::new();
    let mut index: HashMap<&str, usize> = HashMap::new();
    for a in timeline.activities.iter().filter(|a| a.kind.is_task()) {
        let i = *index.entry(a.label.as_str()).or_insert_with(|| {
            rows.push(OpRow {
                op: a.label.as_str(),
                done: None,
                failed: 0,
                observed: Vec::new(),
                first: a.start,
            });
            rows.len() - 1
        });
        let r = &mut rows[i];
        r.first = r.first.min(a.start);
        if a.failed {
            r.failed += 1;
        } else {
            r.done = Some((a.agent.as_str(), a.start, a.end));
        }
    }
    for m in timeline
        .markers
        .iter()
        .filter(|m| m.kind == MarkerKind::Observed)
    {
        let i = *index.entry(m.label.as_str()).or_insert_with(|| {
            rows.push(OpRow {
                op: m.label.as_str(),
                done: None,
                failed: 0,
                observed: Vec::new(),
                first: m.t,
            });
            rows.len() - 1
        });
        rows[i].observed.push((m.agent.as_str(), m.t));
    }
    // Done operations in the order they were done, then the rest in order of appearance.
    rows.sort_by(|a, b| {
        let key = |r: &OpRow<'_>| (r.done.is_none(), r.done.map_or(r.first, |d| d.2));
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    });
    out.push_str("<h2>Who did which operation</h2>\n");
    if rows.is_empty() {
        out.push_str("<p class=\"note\">No task operation was carried out.</p>\n");
        return;
    }
    // Long tables stay folded so the chart remains the first thing a reader sees.
    let folded = rows.len() > 200;
    if folded {
        w!(
            out,
            "<details><summary>{} operations (click to show)</summary>\n",
            rows.len()
        );
    }
    out.push_str(
        "<table class=\"ops\">\n<tr><th>#</th><th>Operation</th><th>Done by</th><th>From</th><th>To</th>\
         <th>Duration</th><th>Failed attempts</th><th>Seen done by</th></tr>\n",
    );
    for (n, r) in rows.iter().enumerate() {
        let seen: Vec<String> = r
            .observed
            .iter()
            .map(|(a, t)| format!("{} at {}", escape(a), secs(*t)))
            .collect();
        let seen = if seen.is_empty() {
            "–".to_string()
        } else {
            seen.join(", ")
        };
        match r.done {
            Some((agent, start, end)) => {
                w!(
                    out,
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{seen}</td></tr>\n",
                    n + 1,
                    escape(r.op),
                    escape(agent),
                    secs(start),
                    secs(end),
                    secs(end - start),
                    r.failed
                );
            }
            None => {
                w!(
                    out,
                    "<tr class=\"notdone\"><td>{}</td><td>{}</td><td>not done</td><td>–</td><td>–</td><td>–</td><td>{}</td><td>{seen}</td></tr>\n",
                    n + 1,
                    escape(r.op),
                    r.failed
                );
            }
        }
    }
    out.push_str("</table>\n");
    if folded {
        out.push_str("</details>\n");
    }
}
