//! The Gantt chart as inline SVG: one row per agent, a time axis in seconds, bars coloured
//! by activity kind with hover titles, and markers for failures, observations and stalls.
//!
//! The page must stay small for 10,000-activity runs, so spans narrower than
//! [`MIN_PX`] are merged with their neighbours into one bar (coloured by the kind that
//! takes most of its time, its title saying what it merges), and markers closer than
//! [`MARKER_PX`] on one row become one marker: no row ever has more elements than it
//! has pixels to show them.

use crate::html::{escape, num, secs, w};
use crate::timeline::{Activity, ActivityKind, AgentKind, Marker, MarkerKind, Timeline};
use std::collections::HashMap;
use std::fmt::Write;

/// Narrower spans are merged; wide enough to see and to hover.
pub const MIN_PX: f64 = 2.0;
/// Markers on one row closer than this become one marker.
pub const MARKER_PX: f64 = 5.0;
const LABEL_W: f64 = 160.0;
const ROW_H: f64 = 34.0;
const BAR_H: f64 = 22.0;
const AXIS_H: f64 = 26.0;
/// Room left of t = 0 for the first tick's label, and right of the end for the last
/// tick's label and a stall's caption.
const PAD_L: f64 = 16.0;
const PAD_R: f64 = 48.0;
/// Pixels per simulated second before clamping the width, enough to label a 3 s operation.
const PX_PER_S: f64 = 16.0;
const MIN_W: f64 = 1000.0;
const MAX_W: f64 = 6000.0;

/// The time-to-pixel mapping of one chart.
#[derive(Clone, Copy, Debug)]
struct Scale {
    t0: f64,
    span: f64,
    width: f64,
}

impl Scale {
    fn x(&self, t: f64) -> f64 {
        (t - self.t0) / self.span * self.width
    }
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) of at least `min`.
fn nice_step(min: f64) -> f64 {
    if !(min.is_finite() && min > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(min.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|f| f * p)
        .find(|&s| s >= min)
        .unwrap_or(10.0 * p)
}

/// The chart's rows: the timeline's agents, then any agent only its spans or markers name.
fn rows(timeline: &Timeline) -> Vec<(String, Option<AgentKind>)> {
    let mut rows: Vec<(String, Option<AgentKind>)> = Vec::new();
    let mut seen: HashMap<&str, ()> = HashMap::new();
    for a in &timeline.agents {
        if seen.insert(a.id.as_str(), ()).is_none() {
            rows.push((a.id.clone(), Some(a.kind)));
        }
    }
    let extra = timeline
        .activities
        .iter()
        .map(|a| a.agent.as_str())
        .chain(timeline.markers.iter().map(|m| m.agent.as_str()))
        .filter(|a| !a.is_empty());
    for a in extra {
        if seen.insert(a, ()).is_none() {
            rows.push((a.to_string(), None));
        }
    }
    rows
}

fn class(kind: ActivityKind) -> &'static str {
    match kind {
        ActivityKind::Executing => "k-executing",
        ActivityKind::HumanTask => "k-human_task",
        ActivityKind::Sensing => "k-sensing",
        ActivityKind::Idle => "k-idle",
        ActivityKind::Break => "k-break",
        ActivityKind::Absent => "k-absent",
    }
}

/// A bar as drawn: one activity or several merged ones.
struct Bar {
    x0: f64,
    x1: f64,
    kind: ActivityKind,
    title: String,
    /// Text inside the bar, when it fits.
    text: Option<String>,
    failed: bool,
    merged: bool,
}

fn single(a: &Activity, s: &Scale) -> Bar {
    let what = match a.kind {
        ActivityKind::Executing | ActivityKind::HumanTask => {
            format!("{}: {} by {}", a.label, a.kind.name(), a.agent)
        }
        ActivityKind::Sensing if !a.label.is_empty() => {
            format!("{} by {}: sensed {}", a.kind.name(), a.agent, a.label)
        }
        _ if !a.label.is_empty() => format!("{}: {} ({})", a.agent, a.kind.name(), a.label),
        _ => format!("{}: {}", a.agent, a.kind.name()),
    };
    let failed = if a.failed { " (failed)" } else { "" };
    let x0 = s.x(a.start);
    Bar {
        x0,
        x1: s.x(a.end).max(x0 + 1.0),
        kind: a.kind,
        title: format!(
            "{what}{failed}\n{} → {} ({})",
            secs(a.start),
            secs(a.end),
            secs(a.end - a.start)
        ),
        text: a.kind.is_task().then(|| a.label.clone()),
        failed: a.failed,
        merged: false,
    }
}

/// Sub-pixel spans waiting to become one bar.
struct Cluster<'a> {
    items: Vec<&'a Activity>,
    x0: f64,
    x1: f64,
}

fn merged(c: &Cluster<'_>, s: &Scale) -> Bar {
    if let [one] = c.items.as_slice() {
        return single(one, s);
    }
    let mut by_kind: Vec<(ActivityKind, f64)> =
        ActivityKind::ALL.iter().map(|&k| (k, 0.0)).collect();
    for a in &c.items {
        if let Some(e) = by_kind.iter_mut().find(|(k, _)| *k == a.kind) {
            e.1 += a.end - a.start;
        }
    }
    let kind = by_kind
        .iter()
        .fold((ActivityKind::Idle, -1.0), |best, &(k, d)| {
            if d > best.1 { (k, d) } else { best }
        })
        .0;
    let split: Vec<String> = by_kind
        .iter()
        .filter(|(_, d)| *d > 0.0)
        .map(|(k, d)| format!("{} {}", k.name(), secs(*d)))
        .collect();
    let ops: Vec<&str> = c
        .items
        .iter()
        .filter(|a| a.kind.is_task())
        .map(|a| a.label.as_str())
        .collect();
    let ops = match ops.len() {
        0 => String::new(),
        n if n <= 4 => format!("\noperations: {}", ops.join(", ")),
        n => format!("\noperations: {}, … ({n} in all)", ops[..4].join(", ")),
    };
    let start = c
        .items
        .iter()
        .map(|a| a.start)
        .fold(f64::INFINITY, f64::min);
    let end = c
        .items
        .iter()
        .map(|a| a.end)
        .fold(f64::NEG_INFINITY, f64::max);
    Bar {
        x0: c.x0,
        x1: c.x1.max(c.x0 + 1.0),
        kind,
        title: format!(
            "{} short activities of {}, merged at this zoom\n{} → {}: {}{ops}",
            c.items.len(),
            c.items[0].agent,
            secs(start),
            secs(end),
            split.join(", ")
        ),
        text: None,
        failed: false,
        merged: true,
    }
}

/// Bars of one row, merging sub-pixel spans (see the module documentation).
fn layout(mut acts: Vec<&Activity>, s: &Scale) -> Vec<Bar> {
    acts.sort_by(|a, b| a.start.total_cmp(&b.start));
    let mut bars = Vec::new();
    let mut cluster: Option<Cluster<'_>> = None;
    for a in acts {
        let (x0, x1) = (s.x(a.start), s.x(a.end));
        if x1 - x0 >= MIN_PX {
            if let Some(c) = cluster.take() {
                bars.push(merged(&c, s));
            }
            bars.push(single(a, s));
            continue;
        }
        if let Some(c) = &cluster
            && x0 - c.x1 > MIN_PX
            && let Some(c) = cluster.take()
        {
            bars.push(merged(&c, s));
        }
        let c = cluster.get_or_insert_with(|| Cluster {
            items: Vec::new(),
            x0,
            x1: x0,
        });
        c.items.push(a);
        c.x1 = c.x1.max(x1);
        if c.x1 - c.x0 >= MIN_PX
            && let Some(c) = cluster.take()
        {
            bars.push(merged(&c, s));
        }
    }
    if let Some(c) = cluster.take() {
        bars.push(merged(&c, s));
    }
    bars
}

/// The SVG of a marker centred at (x, y).
pub(crate) fn marker_shape(kind: MarkerKind, x: f64, y: f64) -> String {
    let (x, y) = (num(x, 1), num(y, 1));
    match kind {
        MarkerKind::Fail => format!(
            "<path transform=\"translate({x} {y})\" d=\"M-4-4L4 4M-4 4L4-4\" stroke=\"#c62828\" stroke-width=\"2.4\" stroke-linecap=\"round\"/>"
        ),
        MarkerKind::Observed => format!(
            "<circle cx=\"{x}\" cy=\"{y}\" r=\"4\" fill=\"#fff\" stroke=\"#2e7d32\" stroke-width=\"2\"/>"
        ),
        MarkerKind::Violation => format!(
            "<path transform=\"translate({x} {y})\" d=\"M0-5L5 0L0 5L-5 0Z\" fill=\"#d81b60\"/>"
        ),
        MarkerKind::Stall => format!(
            "<path transform=\"translate({x} {y})\" d=\"M0-6V6\" stroke=\"#b71c1c\" stroke-width=\"2\" stroke-dasharray=\"3 2\"/>"
        ),
    }
}

/// Writes the chart: a fixed label column and a scrollable SVG of the rows over time.
pub(crate) fn chart(out: &mut String, timeline: &Timeline, makespan_s: f64) {
    let rows = rows(timeline);
    if rows.is_empty() {
        out.push_str("<p class=\"note\">No agent took part in this run.</p>\n");
        return;
    }
    let t0 = timeline
        .activities
        .iter()
        .map(|a| a.start)
        .chain(timeline.markers.iter().map(|m| m.t))
        .filter(|t| t.is_finite())
        .fold(0.0, f64::min);
    let t1 = timeline
        .activities
        .iter()
        .map(|a| a.end)
        .chain(timeline.markers.iter().map(|m| m.t))
        .chain(std::iter::once(makespan_s))
        .filter(|t| t.is_finite())
        .fold(t0, f64::max);
    let span = if t1 - t0 > 0.0 { t1 - t0 } else { 1.0 };
    let width = (span * PX_PER_S).clamp(MIN_W, MAX_W).round();
    let s = Scale { t0, span, width };
    let height = AXIS_H + rows.len() as f64 * ROW_H + 4.0;
    let row_of: HashMap<&str, usize> = rows
        .iter()
        .enumerate()
        .map(|(i, (id, _))| (id.as_str(), i))
        .collect();
    let row_y = |i: usize| AXIS_H + i as f64 * ROW_H;

    out.push_str("<div class=\"chart\">\n");
    // The label column stays put while a long run scrolls sideways.
    w!(
        out,
        "<svg width=\"{LABEL_W}\" height=\"{}\" role=\"presentation\">\n<text class=\"tick\" x=\"12\" y=\"16\">agent</text>\n",
        num(height, 0)
    );
    for (i, (id, kind)) in rows.iter().enumerate() {
        let y = row_y(i);
        let shown: String = if id.chars().count() > 20 {
            format!("{}…", id.chars().take(19).collect::<String>())
        } else {
            id.clone()
        };
        let caption = match kind {
            Some(AgentKind::Robot) => "robot",
            Some(AgentKind::Human) => "human",
            None => "",
        };
        w!(
            out,
            "<g><title>{}</title><text class=\"agent\" x=\"12\" y=\"{}\">{}</text><text class=\"caption\" x=\"12\" y=\"{}\">{caption}</text></g>\n",
            escape(id),
            num(y + 15.0, 1),
            escape(&shown),
            num(y + 28.0, 1)
        );
    }
    out.push_str("</svg>\n<div class=\"scroll\">\n");
    w!(
        out,
        "<svg width=\"{}\" height=\"{}\" viewBox=\"-{PAD_L} 0 {} {}\" role=\"img\" aria-label=\"Gantt chart of the run\">\n",
        num(width + PAD_L + PAD_R, 0),
        num(height, 0),
        num(width + PAD_L + PAD_R, 0),
        num(height, 0)
    );
    out.push_str(
        "<defs><pattern id=\"absent\" width=\"6\" height=\"6\" patternUnits=\"userSpaceOnUse\" patternTransform=\"rotate(45)\">\
         <rect width=\"6\" height=\"6\" fill=\"#fff\"/><rect width=\"3\" height=\"6\" fill=\"#e4e7eb\"/></pattern></defs>\n",
    );
    // Row stripes, then the grid and axis, then bars and markers on top.
    for i in 0..rows.len() {
        let fill = if i % 2 == 0 { "#f7f9fb" } else { "#ffffff" };
        w!(
            out,
            "<rect x=\"-{PAD_L}\" y=\"{}\" width=\"{}\" height=\"{ROW_H}\" fill=\"{fill}\"/>\n",
            num(row_y(i), 1),
            num(width + PAD_L + PAD_R, 0)
        );
    }
    let step = nice_step(70.0 * span / width);
    let first = (t0 / step).ceil() as i64;
    let last = (t1 / step).floor() as i64;
    for k in first..=last {
        let t = k as f64 * step;
        let x = num(s.x(t), 1);
        w!(
            out,
            "<line x1=\"{x}\" x2=\"{x}\" y1=\"{}\" y2=\"{}\" stroke=\"#e3e7ec\"/><text class=\"tick\" x=\"{x}\" y=\"16\" text-anchor=\"middle\">{}</text>\n",
            num(AXIS_H - 4.0, 0),
            num(height, 0),
            secs(t)
        );
    }
    w!(
        out,
        "<line x1=\"0\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"#9aa5b1\"/>\n",
        num(width, 0),
        num(AXIS_H - 4.0, 0),
        num(AXIS_H - 4.0, 0)
    );

    let mut per_row: Vec<Vec<&Activity>> = vec![Vec::new(); rows.len()];
    for a in &timeline.activities {
        if let Some(&i) = row_of.get(a.agent.as_str())
            && a.start.is_finite()
            && a.end.is_finite()
            && a.end >= a.start
        {
            per_row[i].push(a);
        }
    }
    if timeline.activities.is_empty() {
        w!(
            out,
            "<text class=\"tick\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">No activity was recorded.</text>\n",
            num(width / 2.0, 0),
            num(AXIS_H + 20.0, 0)
        );
    }
    for (i, acts) in per_row.into_iter().enumerate() {
        let y = row_y(i) + (ROW_H - BAR_H) / 2.0;
        for b in layout(acts, &s) {
            let mut classes = class(b.kind).to_string();
            if b.failed {
                classes.push_str(" failed");
            }
            if b.merged {
                classes.push_str(" merged");
            }
            let w = b.x1 - b.x0;
            w!(
                out,
                "<rect class=\"{classes}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{BAR_H}\" rx=\"2\"><title>{}</title></rect>\n",
                num(b.x0, 1),
                num(y, 1),
                num(w, 1),
                escape(&b.title)
            );
            // An id inside its bar only when it fits: about 6.2 px a character at 10.5 px.
            if let Some(text) = b.text
                && w >= text.chars().count() as f64 * 6.2 + 8.0
            {
                let dark = if b.failed { " dark" } else { "" };
                w!(
                    out,
                    "<text class=\"inbar{dark}\" x=\"{}\" y=\"{}\">{}</text>\n",
                    num(b.x0 + 4.0, 1),
                    num(y + BAR_H / 2.0 + 4.0, 1),
                    escape(&text)
                );
            }
        }
    }
    markers(out, &timeline.markers, &row_of, &s, height, row_y);
    out.push_str("</svg>\n</div>\n</div>\n");
}

fn markers(
    out: &mut String,
    list: &[Marker],
    row_of: &HashMap<&str, usize>,
    s: &Scale,
    height: f64,
    row_y: impl Fn(usize) -> f64,
) {
    // Group markers of one kind on one row that fall within MARKER_PX of each other.
    let mut sorted: Vec<&Marker> = list.iter().filter(|m| m.t.is_finite()).collect();
    sorted.sort_by(|a, b| {
        (a.agent.as_str(), a.kind)
            .cmp(&(b.agent.as_str(), b.kind))
            .then(a.t.total_cmp(&b.t))
    });
    let mut groups: Vec<Vec<&Marker>> = Vec::new();
    for m in sorted {
        match groups.last_mut() {
            Some(g)
                if g[0].agent == m.agent
                    && g[0].kind == m.kind
                    && s.x(m.t) - s.x(g[0].t) < MARKER_PX =>
            {
                g.push(m)
            }
            _ => groups.push(vec![m]),
        }
    }
    for g in groups {
        let m = g[0];
        let x = s.x(m.t);
        let labels: Vec<String> = g
            .iter()
            .take(5)
            .map(|m| format!("{} at {}", m.label, secs(m.t)))
            .collect();
        let more = if g.len() > 5 {
            format!("\n… and {} more", g.len() - 5)
        } else {
            String::new()
        };
        let who = if m.agent.is_empty() {
            "the team".to_string()
        } else {
            m.agent.clone()
        };
        let title = escape(&format!(
            "{}: {who}\n{}{more}",
            m.kind.name(),
            labels.join("\n")
        ));
        if m.agent.is_empty() || !row_of.contains_key(m.agent.as_str()) {
            // A team-wide marker (a stall, a run-wide violation) spans every row.
            let colour = match m.kind {
                MarkerKind::Violation => "#d81b60",
                MarkerKind::Observed => "#2e7d32",
                MarkerKind::Fail | MarkerKind::Stall => "#b71c1c",
            };
            w!(
                out,
                "<g><title>{title}</title><line x1=\"{x}\" x2=\"{x}\" y1=\"{}\" y2=\"{}\" stroke=\"{colour}\" stroke-width=\"2\" stroke-dasharray=\"5 3\"/>\
                 <text x=\"{}\" y=\"{}\" style=\"fill:{colour};font-weight:600\">{}</text></g>\n",
                num(AXIS_H - 4.0, 0),
                num(height, 0),
                num(x + 4.0, 1),
                num(AXIS_H + 12.0, 0),
                escape(m.kind.name()),
                x = num(x, 1)
            );
            continue;
        }
        let i = row_of.get(m.agent.as_str()).copied().unwrap_or(0);
        let top = row_y(i);
        let y = match m.kind {
            MarkerKind::Observed => top + ROW_H - 5.0,
            _ => top + 5.0,
        };
        w!(
            out,
            "<g><title>{title}</title>{}</g>\n",
            marker_shape(m.kind, x, y)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(0.7), 1.0);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(12.0), 20.0);
        assert_eq!(nice_step(0.0), 1.0);
    }
}
