//! Writing a task model as XML in the canonical layout (two-space indent, one element a line).

use crate::model::{Capability, Condition, ConditionBlock, Task};
use std::fmt::Write as _;

/// Escapes text for an attribute value in double quotes (and for element text).
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Attribute-value normalisation would turn these into spaces on reading.
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

/// A number as written: the shortest text that reads back as the same `f64`.
pub fn number(v: f64) -> String {
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// One condition element, e.g. `<object-at position="p" type="t"/>`.
pub fn condition(c: &Condition) -> String {
    let mut s = String::new();
    push_condition(&mut s, c);
    s
}

/// Appends text, escaped for an attribute value; the common case has nothing to escape.
fn push_escaped(out: &mut String, s: &str) {
    if s.bytes()
        .any(|b| matches!(b, b'&' | b'<' | b'>' | b'"' | b'\'' | b'\n' | b'\r' | b'\t'))
    {
        out.push_str(&escape(s));
    } else {
        out.push_str(s);
    }
}

fn push_condition(out: &mut String, c: &Condition) {
    out.push('<');
    out.push_str(c.element());
    out.push_str(" position=\"");
    push_escaped(out, c.position());
    out.push('"');
    if let Condition::ObjectAt { object_type, .. } = c {
        out.push_str(" type=\"");
        push_escaped(out, object_type);
        out.push('"');
    }
    out.push_str("/>");
}

/// A `<pre>` or `<post>` block, indented by `indent`, children by `indent + unit`.
pub fn condition_block(
    name: &str,
    conditions: &[Condition],
    overridden: bool,
    indent: &str,
    unit: &str,
    newline: &str,
) -> String {
    let attr = if overridden { " override=\"true\"" } else { "" };
    let mut s = String::with_capacity(64 * (conditions.len() + 2));
    s.push_str(indent);
    s.push('<');
    s.push_str(name);
    s.push_str(attr);
    if conditions.is_empty() {
        s.push_str("/>");
        return s;
    }
    s.push('>');
    s.push_str(newline);
    for c in conditions {
        s.push_str(indent);
        s.push_str(unit);
        push_condition(&mut s, c);
        s.push_str(newline);
    }
    s.push_str(indent);
    s.push_str("</");
    s.push_str(name);
    s.push('>');
    s
}

/// The whole model in the canonical layout.
pub fn to_xml(task: &Task) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        s,
        "<task name=\"{}\" format=\"{}\">",
        escape(&task.name),
        task.format
    );
    if let Some(d) = &task.description {
        let _ = writeln!(s, "  <description>{}</description>", escape(d));
    }
    let _ = writeln!(s, "  <workcell>");
    for r in &task.robots {
        let reach = r
            .reach
            .map(|v| format!(" reach=\"{}\"", number(v)))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "    <robot id=\"{}\" x=\"{}\" y=\"{}\"{reach}/>",
            escape(&r.id),
            number(r.x),
            number(r.y)
        );
    }
    for p in &task.positions {
        let z =
            p.z.map(|v| format!(" z=\"{}\"", number(v)))
                .unwrap_or_default();
        let _ = writeln!(
            s,
            "    <position id=\"{}\" x=\"{}\" y=\"{}\"{z}/>",
            escape(&p.id),
            number(p.x),
            number(p.y)
        );
    }
    let _ = writeln!(s, "  </workcell>");
    let _ = writeln!(s, "  <object-types>");
    for t in &task.object_types {
        let _ = writeln!(
            s,
            "    <object-type id=\"{}\" color=\"{}\" size=\"{}\"/>",
            escape(&t.id),
            t.color.to_hex(),
            number(t.size)
        );
    }
    let _ = writeln!(s, "  </object-types>");
    let _ = writeln!(s, "  <objects>");
    for o in &task.objects {
        let _ = writeln!(
            s,
            "    <object id=\"{}\" type=\"{}\" at=\"{}\"/>",
            escape(&o.id),
            escape(&o.object_type),
            escape(&o.at)
        );
    }
    let _ = writeln!(s, "  </objects>");
    let _ = writeln!(s, "  <operations>");
    for op in &task.operations {
        let mut head = format!(
            "    <operation id=\"{}\" template=\"{}\"",
            escape(&op.id),
            escape(&op.template)
        );
        for p in &op.params {
            let _ = write!(head, " {}=\"{}\"", p.name, escape(&p.value));
        }
        if let Some(d) = op.robot_duration_s {
            let _ = write!(head, " robot-duration-s=\"{}\"", number(d));
        }
        if let Some(d) = op.human_duration_s {
            let _ = write!(head, " human-duration-s=\"{}\"", number(d));
        }
        match op.capability {
            None => {}
            Some(Capability::RobotPreferred) => head.push_str(" capability=\"robot-preferred\""),
            Some(Capability::HumanPreferred) => head.push_str(" capability=\"human-preferred\""),
            Some(Capability::Weight(w)) => {
                let _ = write!(head, " capability=\"{}\"", number(w));
            }
        }
        let blocks: Vec<(&str, &ConditionBlock)> = [("pre", &op.pre), ("post", &op.post)]
            .into_iter()
            .filter_map(|(n, b)| b.as_ref().map(|b| (n, b)))
            .collect();
        if blocks.is_empty() {
            let _ = writeln!(s, "{head}/>");
        } else {
            let _ = writeln!(s, "{head}>");
            for (name, b) in blocks {
                let _ = writeln!(
                    s,
                    "{}",
                    condition_block(name, &b.conditions, b.overridden, "      ", "  ", "\n")
                );
            }
            let _ = writeln!(s, "    </operation>");
        }
    }
    let _ = writeln!(s, "  </operations>");
    if !task.edges.is_empty() {
        let _ = writeln!(s, "  <precedence>");
        for e in &task.edges {
            let _ = writeln!(
                s,
                "    <edge from=\"{}\" to=\"{}\"/>",
                escape(&e.from),
                escape(&e.to)
            );
        }
        let _ = writeln!(s, "  </precedence>");
    }
    let _ = writeln!(s, "</task>");
    s
}
