//! The tables as one self-contained HTML page (`flexteam bench --report`), with a box plot per figure: one box per strategy.
//!
//! Inline CSS and SVG only, no script, no font, no link, in the style of the run report of
//! `flexteam-report`: the file can be mailed or opened offline. Text from users' files
//! (task and strategy names, paths) goes through [`escape`].

use crate::render::{Grid, grid, imported_grid, imported_notes, secs, settings_lines, title};
use crate::stats::Stats;
use crate::table::{Metric, Table};
use crate::{Bench, HOW_TO_READ};
use std::fmt::Write;

macro_rules! w {
    ($out:expr, $($arg:tt)*) => {
        let _ = write!($out, $($arg)*);
    };
}

/// The run report's escaping, so that both pages treat users' text alike.
pub use flexteam_report::escape;

/// Markdown's inline code in the shared sentences, as HTML.
fn code_spans(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in escape(s).split('`').enumerate() {
        if i % 2 == 1 {
            w!(out, "<code>{part}</code>");
        } else {
            out.push_str(part);
        }
    }
    out
}

/// The palette of `flexteam-report`, and a colour per strategy.
const CSS: &str = r#"
:root { --ink:#1f2933; --muted:#616e7c; --line:#d9dee4; --exec:#2d6cdf; --human:#e8871e; --sense:#8e5fc9; --ok:#2e7d32; --fail:#c62828; }
* { box-sizing: border-box; }
body { margin: 24px 32px; font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif; color: var(--ink); background: #fff; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 19px; margin: 32px 0 6px; }
h3 { font-size: 15px; margin: 22px 0 8px; }
.sub { color: var(--muted); margin: 0 0 18px; }
.note { color: var(--muted); font-size: 12.5px; }
ul.notes { margin: 4px 0 0; padding-left: 20px; } ul.notes li { margin: 2px 0; }
code { font: 12.5px ui-monospace, SFMono-Regular, Menlo, Consolas, monospace; background: #f3f5f7; padding: 0 3px; border-radius: 3px; }
table.bench { border-collapse: collapse; font-variant-numeric: tabular-nums; margin: 4px 0 10px; }
.bench th, .bench td { padding: 3px 10px; border-bottom: 1px solid #eef1f4; text-align: right; white-space: nowrap; }
.bench th { color: var(--muted); font-weight: 500; }
.bench th:first-child, .bench td:first-child { text-align: left; padding-left: 0; font-weight: 600; }
.bench th.ratio, .bench td.ratio { color: var(--muted); }
.bench td.bad { color: var(--fail); font-weight: 700; }
.scroll { overflow-x: auto; max-width: 100%; }
.plots { display: flex; flex-wrap: wrap; gap: 10px 26px; }
.plots figure { margin: 0; }
.plots figcaption { font-size: 12.5px; color: var(--muted); margin-bottom: 2px; }
svg text { font: 11px system-ui, -apple-system, "Segoe UI", Roboto, Arial, sans-serif; fill: var(--ink); }
svg .tick { fill: var(--muted); font-size: 10.5px; }
svg .axis { stroke: var(--line); }
svg .whisker { stroke: var(--ink); stroke-width: 1.2; }
svg .median { stroke: var(--ink); stroke-width: 2.2; }
"#;

/// The strategies' colours: the report's sensing purple for the baseline, its execution
/// blue for `memory`, its green for the omniscient bound; others take the rest in turn.
fn colour(strategy: &str, index: usize) -> &'static str {
    const OTHERS: [&str; 4] = ["#e8871e", "#00838f", "#ad1457", "#6d4c41"];
    match strategy {
        "paper" => "#8e5fc9",
        "memory" => "#2d6cdf",
        "oracle" => "#2e7d32",
        _ => OTHERS[index % OTHERS.len()],
    }
}

/// The page.
pub fn document(b: &Bench) -> String {
    let mut out = String::with_capacity(32 * 1024 + b.tables.len() * 8 * 1024);
    out.push_str(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>flexteam bench</title>\n",
    );
    w!(out, "<style>{CSS}</style>\n</head>\n<body>\n");
    out.push_str("<h1>flexteam bench</h1>\n");
    w!(
        out,
        "<p class=\"sub\"><code>{}</code></p>\n",
        escape(&b.settings.command)
    );
    out.push_str("<ul class=\"notes\">\n");
    for l in settings_lines(&b.settings) {
        w!(out, "<li>{}</li>\n", code_spans(&l));
    }
    out.push_str("</ul>\n<h3>How to read the tables</h3>\n<ul class=\"notes\">\n");
    for n in HOW_TO_READ {
        w!(out, "<li>{}</li>\n", code_spans(n));
    }
    out.push_str("<li>Box plots: the box spans the quartiles, the bar is the median, the whiskers reach the minimum and the maximum.</li>\n</ul>\n");
    let mut task: Option<&str> = None;
    for t in &b.tables {
        if task != Some(t.task.as_str()) {
            w!(out, "<h2>{}</h2>\n", escape(&t.task));
            task = Some(&t.task);
        }
        w!(out, "<h3>{}</h3>\n", escape(&title(t)));
        html_table(&mut out, &grid(t));
        plots(&mut out, t);
    }
    if let Some(imp) = &b.imported {
        out.push_str("<h2>Imported graphs</h2>\n<ul class=\"notes\">\n");
        for n in imported_notes(imp) {
            w!(out, "<li>{}</li>\n", code_spans(&n));
        }
        out.push_str("</ul>\n");
        html_table(&mut out, &imported_grid(imp));
    }
    out.push_str("</body>\n</html>\n");
    out
}

fn html_table(out: &mut String, g: &Grid) {
    let class = |h: &str| {
        if h.starts_with('×') {
            " class=\"ratio\""
        } else {
            ""
        }
    };
    out.push_str("<div class=\"scroll\"><table class=\"bench\">\n<tr>");
    for h in &g.header {
        w!(out, "<th{}>{}</th>", class(h), escape(h));
    }
    out.push_str("</tr>\n");
    for row in &g.rows {
        out.push_str("<tr>");
        for (c, h) in row.iter().zip(&g.header) {
            // The figures that must be 0 stand out when they are not.
            let must_be_zero = h == "ended early" || h == Metric::InvalidDispatches.label();
            if (must_be_zero && c != "0") || c.contains("early") {
                w!(out, "<td class=\"bad\">{}</td>", escape(c));
            } else {
                w!(out, "<td{}>{}</td>", class(h), escape(c));
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table></div>\n");
}

/// The figures worth a box plot (dispatch counts are mostly 0: the table says enough).
const PLOTTED: [Metric; 4] = [
    Metric::Makespan,
    Metric::SensorOps,
    Metric::Sensing,
    Metric::NearHuman,
];

fn plots(out: &mut String, t: &Table) {
    out.push_str("<div class=\"plots\">\n");
    for m in PLOTTED.into_iter().filter(|m| t.metrics.contains(m)) {
        let boxes: Vec<(&str, usize, Option<Stats>)> = t
            .rows
            .iter()
            .enumerate()
            .map(|(i, r)| (r.strategy.as_str(), i, r.figure(m).and_then(|f| f.stats)))
            .collect();
        w!(
            out,
            "<figure><figcaption>{}</figcaption>\n",
            escape(m.label())
        );
        box_plot(out, &boxes, m);
        out.push_str("</figure>\n");
    }
    out.push_str("</div>\n");
}

/// A round axis maximum and tick step at or above `max`: 1, 2 or 5 times a power of ten.
pub fn axis(max: f64) -> (f64, f64) {
    if !(max.is_finite() && max > 0.0) {
        return (1.0, 0.25);
    }
    let raw = max / 4.0;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p);
    ((max / step).ceil() * step, step)
}

/// Horizontal boxes, one row per strategy, on a common axis from 0.
fn box_plot(out: &mut String, boxes: &[(&str, usize, Option<Stats>)], metric: Metric) {
    const LABEL: f64 = 62.0;
    const PLOT: f64 = 250.0;
    const ROW: f64 = 24.0;
    const TOP: f64 = 6.0;
    let max = boxes
        .iter()
        .filter_map(|b| b.2.map(|s| s.max))
        .fold(0.0f64, f64::max);
    let (top, step) = axis(max);
    let x = |v: f64| LABEL + (v / top).clamp(0.0, 1.0) * PLOT;
    let h = TOP + ROW * boxes.len() as f64 + 22.0;
    let width = LABEL + PLOT + 14.0;
    w!(
        out,
        "<svg width=\"{width}\" height=\"{h}\" viewBox=\"0 0 {width} {h}\" role=\"img\">\n"
    );
    let base = TOP + ROW * boxes.len() as f64;
    w!(
        out,
        "<line class=\"axis\" x1=\"{LABEL}\" y1=\"{base}\" x2=\"{}\" y2=\"{base}\"/>\n",
        LABEL + PLOT
    );
    let ticks = (top / step).round() as usize;
    for i in 0..=ticks {
        let v = step * i as f64;
        let tx = x(v);
        w!(
            out,
            "<line class=\"axis\" x1=\"{tx:.1}\" y1=\"{TOP}\" x2=\"{tx:.1}\" y2=\"{}\" stroke-dasharray=\"2 3\"/>\
             <text class=\"tick\" x=\"{tx:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
            base + 3.0,
            base + 15.0,
            tick(v)
        );
    }
    for (row, &(name, index, stats)) in boxes.iter().enumerate() {
        let cy = TOP + ROW * row as f64 + ROW / 2.0;
        w!(
            out,
            "<text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\n",
            LABEL - 8.0,
            cy + 4.0,
            escape(name)
        );
        let Some(s) = stats else {
            continue;
        };
        let fmt = |v: f64| {
            if metric.is_seconds() {
                secs(v)
            } else {
                crate::render::count(v)
            }
        };
        let colour = colour(name, index);
        w!(
            out,
            "<g><title>{}: median {}, quartiles {}–{}, min {}, max {}</title>\
             <line class=\"whisker\" x1=\"{:.1}\" y1=\"{cy:.1}\" x2=\"{:.1}\" y2=\"{cy:.1}\"/>\
             <line class=\"whisker\" x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/>\
             <line class=\"whisker\" x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/>\
             <rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{colour}\" fill-opacity=\".75\" stroke=\"{colour}\"/>\
             <line class=\"median\" x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\"/></g>\n",
            escape(name),
            fmt(s.median),
            fmt(s.q1),
            fmt(s.q3),
            fmt(s.min),
            fmt(s.max),
            x(s.min),
            x(s.max),
            x(s.min),
            cy - 5.0,
            x(s.min),
            cy + 5.0,
            x(s.max),
            cy - 5.0,
            x(s.max),
            cy + 5.0,
            x(s.q1),
            cy - 8.0,
            (x(s.q3) - x(s.q1)).max(1.5),
            16.0,
            x(s.median),
            cy - 8.0,
            x(s.median),
            cy + 8.0,
        );
    }
    out.push_str("</svg>\n");
}

/// A tick label: whole numbers plain, others with the decimals they need.
fn tick(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_is_round_and_covers_the_maximum() {
        assert_eq!(axis(147.3), (150.0, 50.0));
        assert_eq!(axis(24.0), (30.0, 10.0));
        assert_eq!(axis(1.0), (1.0, 0.5));
        assert_eq!(axis(0.0), (1.0, 0.25));
    }

    #[test]
    fn escapes_what_users_wrote() {
        assert_eq!(escape("<a & 'b'>"), "&lt;a &amp; &#39;b&#39;&gt;");
        assert_eq!(code_spans("run `a<b` now"), "run <code>a&lt;b</code> now");
    }
}
