//! TEMPORARY: duration hints (`robot-duration-s`, `human-duration-s` on `<operation>`)
//! written and read outside the model crate.
//!
//! The model crate does not know these attributes yet (`flexteam check` reports them as
//! E003), and it is being changed by others, so until the lead moves hint parsing into
//! `flexteam-model` this module post-processes the canonical writer's text and reads the
//! attributes back with roxmltree. Once the model has them, `with_durations` becomes a
//! field on `Operation`, `read` and `strip` disappear, and callers use the model's values.

use flexteam_model::Task;
use flexteam_model::write;
use std::fmt;

/// Seconds the robot needs for the operation, travel and handling included.
pub const ROBOT_DURATION: &str = "robot-duration-s";
/// Seconds a human needs for the operation.
pub const HUMAN_DURATION: &str = "human-duration-s";

/// The hints of one operation as read from the file.
#[derive(Debug, Clone, PartialEq)]
pub struct OperationHints {
    pub id: String,
    pub robot_s: Option<f64>,
    pub human_s: Option<f64>,
}

/// A hint that is not a duration, or text that is not the writer's layout.
#[derive(Debug, Clone, PartialEq)]
pub struct HintError {
    /// 1-based line and column of the attribute value; 0 when not from a file position.
    pub line: u32,
    pub column: u32,
    pub message: String,
}

impl fmt::Display for HintError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "line {}, column {}: ", self.line, self.column)?;
        }
        f.write_str(&self.message)
    }
}

impl std::error::Error for HintError {}

/// The canonical XML of `task` with each operation's duration (when `Some`) written as both
/// hints, robot and human: the published task times do not say who does the task.
///
/// Post-processing of `write::to_xml`: the k-th `<operation ` start tag inside `<operations>`
/// belongs to `task.operations[k]`; its id is checked, so a change in the writer's layout is
/// an error and never a hint on the wrong operation.
pub fn with_durations(task: &Task, durations: &[Option<f64>]) -> Result<String, HintError> {
    let xml = write::to_xml(task);
    let layout = |message: String| HintError {
        line: 0,
        column: 0,
        message,
    };
    if durations.len() != task.operations.len() {
        return Err(layout(format!(
            "{} durations for {} operations",
            durations.len(),
            task.operations.len()
        )));
    }
    let mut out = String::with_capacity(xml.len() + durations.len() * 64);
    let mut in_operations = false;
    let mut k = 0usize;
    for line in xml.split_inclusive('\n') {
        let trimmed = line.trim_start();
        if trimmed.starts_with("<operations>") {
            in_operations = true;
        } else if trimmed.starts_with("</operations>") {
            in_operations = false;
        } else if in_operations && trimmed.starts_with("<operation ") {
            let op = task
                .operations
                .get(k)
                .ok_or_else(|| layout("more <operation> tags than operations".into()))?;
            let head = format!("<operation id=\"{}\" ", write::escape(&op.id));
            if !trimmed.starts_with(&head) {
                return Err(layout(format!(
                    "operation {k} is not `{}` in the written XML",
                    op.id
                )));
            }
            let body = line.trim_end_matches(['\n', '\r']);
            let cut = body
                .strip_suffix("/>")
                .or_else(|| body.strip_suffix('>'))
                .ok_or_else(|| {
                    layout(format!("the start tag of `{}` is not on one line", op.id))
                })?;
            out.push_str(cut);
            if let Some(d) = durations[k] {
                let v = write::number(d);
                out.push_str(&format!(
                    " {ROBOT_DURATION}=\"{v}\" {HUMAN_DURATION}=\"{v}\""
                ));
            }
            out.push_str(&body[cut.len()..]);
            out.push_str(&line[body.len()..]);
            k += 1;
            continue;
        }
        out.push_str(line);
    }
    if k != task.operations.len() {
        return Err(layout(format!(
            "{k} <operation> tags written for {} operations",
            task.operations.len()
        )));
    }
    Ok(out)
}

fn parse_doc(src: &str) -> Result<roxmltree::Document<'_>, HintError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        ..roxmltree::ParsingOptions::default()
    };
    roxmltree::Document::parse_with_options(src, options).map_err(|e| HintError {
        line: e.pos().row,
        column: e.pos().col,
        message: format!("not well-formed XML: {e}"),
    })
}

fn operations<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    doc.root_element()
        .children()
        .filter(|n| n.has_tag_name("operations"))
        .flat_map(|ops| ops.children().filter(|n| n.has_tag_name("operation")))
}

/// The hints of every `<operation>` in file order (the order the model reader keeps).
///
/// Rules (the proposal for the model crate): each attribute optional; a decimal number
/// with a point, finite and `>= 0`; seconds.
pub fn read(src: &str) -> Result<Vec<OperationHints>, HintError> {
    let doc = parse_doc(src)?;
    let mut hints = Vec::new();
    for op in operations(&doc) {
        let value = |name: &str| -> Result<Option<f64>, HintError> {
            let Some(attr) = op.attribute_node(name) else {
                return Ok(None);
            };
            let text = attr.value();
            match text.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= 0.0 => Ok(Some(v)),
                _ => {
                    let pos = doc.text_pos_at(attr.range_value().start);
                    Err(HintError {
                        line: pos.row,
                        column: pos.col,
                        message: format!(
                            "`{name}` of operation `{}` must be a number of seconds, 0 or more, written with a point (such as `12.5`); found `{text}`",
                            op.attribute("id").unwrap_or("?")
                        ),
                    })
                }
            }
        };
        let robot_s = value(ROBOT_DURATION)?;
        let human_s = value(HUMAN_DURATION)?;
        hints.push(OperationHints {
            id: op.attribute("id").unwrap_or_default().to_string(),
            robot_s,
            human_s,
        });
    }
    Ok(hints)
}

/// The text without the hint attributes, for the model reader that does not know them yet.
/// Text that is not well-formed XML is returned unchanged: the model reader reports it.
pub fn strip(src: &str) -> String {
    let Ok(doc) = parse_doc(src) else {
        return src.to_string();
    };
    let mut cuts: Vec<std::ops::Range<usize>> = Vec::new();
    for op in operations(&doc) {
        for attr in op.attributes() {
            if attr.namespace().is_none()
                && (attr.name() == ROBOT_DURATION || attr.name() == HUMAN_DURATION)
            {
                let r = attr.range();
                // Take the blanks before the attribute too, so the tag stays tidy; never a
                // line break, so the model reader's line numbers stay those of the file.
                let start = src[..r.start].trim_end_matches([' ', '\t']).len();
                cuts.push(start..r.end);
            }
        }
    }
    let mut out = String::with_capacity(src.len());
    let mut at = 0;
    for c in cuts {
        out.push_str(&src[at..c.start]);
        at = c.end;
    }
    out.push_str(&src[at..]);
    out
}
