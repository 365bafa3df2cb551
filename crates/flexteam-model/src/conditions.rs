//! Supplementing a model's source with its generated conditions, leaving the rest as written.
//!
//! The model is not re-serialised: the new `<pre>`/`<post>` blocks are spliced into the
//! original text, so comments, element and attribute order, indentation and line
//! endings survive, and a second run finds nothing to change.

use crate::diag::{Code, Diagnostic};
use crate::error::Error;
use crate::model::{Condition, ConditionBlock, Operation, Task};
use crate::template::{Conditions, Registry};
use crate::write::condition_block;

/// The model's source with every operation's generated conditions written in.
///
/// Refuses (with every diagnostic) when the model is invalid. Stale generated
/// conditions (`E401`) are not a reason to refuse: replacing them is the point.
pub fn supplement(src: &str, registry: &Registry) -> Result<String, Error> {
    let report = crate::check_source(src, registry);
    let blocking: Vec<Diagnostic> = report
        .diagnostics
        .iter()
        .filter(|d| d.is_error() && d.code != Code::ConditionsDiffer)
        .cloned()
        .collect();
    let (Some(task), Some(generated)) = (report.task, report.generated) else {
        return Err(Error::Invalid(report.diagnostics));
    };
    if !blocking.is_empty() {
        return Err(Error::Invalid(report.diagnostics));
    }
    Ok(splice(src, &task, &generated))
}

/// One replacement in a source text: the bytes `start..end` become `text`.
#[derive(Debug)]
pub(crate) struct Splice {
    pub start: usize,
    pub end: usize,
    pub text: String,
}

/// The text with every splice made; a splice overlapping an earlier one is skipped.
pub(crate) fn apply_splices(src: &str, mut splices: Vec<Splice>) -> String {
    splices.sort_by_key(|e| (e.start, e.end));
    let mut out =
        String::with_capacity(src.len() + splices.iter().map(|e| e.text.len()).sum::<usize>());
    let mut at = 0;
    for e in splices {
        if e.start < at {
            continue;
        }
        out.push_str(&src[at..e.start]);
        out.push_str(&e.text);
        at = e.end;
    }
    out.push_str(&src[at..]);
    out
}

/// The file's line ending: new lines are written the way the author's are.
pub(crate) fn newline_of(src: &str) -> &'static str {
    if src.contains("\r\n") { "\r\n" } else { "\n" }
}

/// An operation's own indentation and the file's indentation step, as the author wrote them.
fn op_layout<'s>(src: &'s str, task: &Task, start: usize) -> (&'s str, &'s str) {
    let ops_indent = indent_before(src, task.operations_loc.span.start);
    let indent = indent_before(src, start).unwrap_or_default();
    let unit = match (&ops_indent, indent.strip_prefix(ops_indent.unwrap_or(""))) {
        (Some(_), Some(u)) if !u.is_empty() => u,
        _ => "  ",
    };
    (indent, unit)
}

/// Whether the file's block says what is generated, or is the author's on purpose.
fn keeps(block: Option<&ConditionBlock>, generated: &[Condition]) -> bool {
    block.is_some_and(|b| b.overridden || b.conditions == generated)
}

/// Splices that replace the operation's stale `<pre>`/`<post>` in place, at their own indentation.
fn replace_stale(
    src: &str,
    op: &Operation,
    g: &Conditions,
    layout: (&str, &str),
    newline: &str,
    out: &mut Vec<Splice>,
) {
    let (indent, unit) = layout;
    let child = format!("{indent}{unit}");
    for (block, conds, name) in [(&op.pre, &g.pre, "pre"), (&op.post, &g.post, "post")] {
        let Some(b) = block else { continue };
        if keeps(Some(b), conds) {
            continue;
        }
        let n = b.loc.full;
        let own = indent_before(src, n.start).unwrap_or(&child);
        let text = condition_block(name, conds, false, own, unit, newline);
        out.push(Splice {
            start: n.start,
            end: n.end,
            text: text[own.len()..].to_string(),
        });
    }
}

/// The source with every stale generated block brought up to date; operations without
/// blocks get none (that is what [`supplement`] is for).
pub(crate) fn refresh(src: &str, task: &Task, generated: &[Conditions]) -> String {
    let newline = newline_of(src);
    let mut splices = Vec::new();
    for (op, g) in task.operations.iter().zip(generated) {
        if op.pre.is_some() || op.post.is_some() {
            let layout = op_layout(src, task, op.loc.full.start);
            replace_stale(src, op, g, layout, newline, &mut splices);
        }
    }
    apply_splices(src, splices)
}

fn splice(src: &str, task: &Task, generated: &[Conditions]) -> String {
    // The spans come from the read that produced `task`, so the text is not parsed again.
    let newline = newline_of(src);
    let mut edits = Vec::new();
    for (op, g) in task.operations.iter().zip(generated) {
        let range = op.loc.full.range();
        let Some(element) = src.get(range.clone()) else {
            continue;
        };
        let (indent, unit) = op_layout(src, task, range.start);
        let child = format!("{indent}{unit}");
        let block = |name: &str, conditions: &[Condition], indent: &str| {
            condition_block(name, conditions, false, indent, unit, newline)
        };
        let (pre_node, post_node) = (
            op.pre.as_ref().map(|b| b.loc.full),
            op.post.as_ref().map(|b| b.loc.full),
        );
        if let Some(head) = element.strip_suffix("/>") {
            let head = head.trim_end();
            edits.push(Splice {
                start: range.start,
                end: range.end,
                text: format!(
                    "{head}>{newline}{}{newline}{}{newline}{indent}</operation>",
                    block("pre", &g.pre, &child),
                    block("post", &g.post, &child)
                ),
            });
            continue;
        }
        replace_stale(src, op, g, (indent, unit), newline, &mut edits);
        match (pre_node, post_node) {
            (Some(_), Some(_)) => {}
            (None, Some(post)) => {
                let at = post.start;
                let own = indent_before(src, at);
                let i = own.unwrap_or(&child);
                let text = block("pre", &g.pre, i);
                let (start, text) = match own {
                    Some(own) => (at - own.len(), format!("{text}{newline}")),
                    None => (at, format!("{}{newline}{i}", &text[i.len()..])),
                };
                edits.push(Splice {
                    start,
                    end: start,
                    text,
                });
            }
            (Some(pre), None) => {
                let own = indent_before(src, pre.start).unwrap_or(&child);
                edits.push(Splice {
                    start: pre.end,
                    end: pre.end,
                    text: format!("{newline}{}", block("post", &g.post, own)),
                });
            }
            (None, None) => {
                let close = range.start + element.rfind("</").unwrap_or(element.len());
                let blocks = format!(
                    "{}{newline}{}",
                    block("pre", &g.pre, &child),
                    block("post", &g.post, &child)
                );
                let (start, text) = match indent_before(src, close) {
                    Some(own) => (close - own.len(), format!("{blocks}{newline}")),
                    None => (close, format!("{newline}{blocks}{newline}{indent}")),
                };
                edits.push(Splice {
                    start,
                    end: start,
                    text,
                });
            }
        }
    }
    apply_splices(src, edits)
}

/// The whitespace between the start of the line and `at`, when only whitespace precedes `at` on its line.
pub(crate) fn indent_before(src: &str, at: usize) -> Option<&str> {
    let head = src.get(..at)?;
    let line_start = head.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let lead = &head[line_start..];
    lead.bytes()
        .all(|c| c == b' ' || c == b'\t')
        .then_some(lead)
}
