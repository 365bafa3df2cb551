//! Supplementing a model's source with its generated conditions, leaving the rest as written.
//!
//! The model is not re-serialised: the new `<pre>`/`<post>` blocks are spliced into the
//! original text, so comments, element and attribute order, indentation and line
//! endings survive, and a second run finds nothing to change.

use crate::diag::{Code, Diagnostic};
use crate::error::Error;
use crate::model::{Condition, Task};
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

struct Edit {
    start: usize,
    end: usize,
    text: String,
}

fn splice(src: &str, task: &Task, generated: &[Conditions]) -> String {
    // The spans come from the read that produced `task`, so the text is not parsed again.
    let newline = if src.contains("\r\n") { "\r\n" } else { "\n" };
    let ops_indent = indent_before(src, task.operations_loc.span.start);
    let mut edits = Vec::new();
    for (op, g) in task.operations.iter().zip(generated) {
        let range = op.loc.full.range();
        let Some(element) = src.get(range.clone()) else {
            continue;
        };
        let indent = indent_before(src, range.start).unwrap_or_default();
        let unit = match (&ops_indent, indent.strip_prefix(ops_indent.unwrap_or(""))) {
            (Some(_), Some(u)) if !u.is_empty() => u,
            _ => "  ",
        };
        let child = format!("{indent}{unit}");
        let block = |name: &str, conditions: &[Condition], indent: &str| {
            condition_block(name, conditions, false, indent, unit, newline)
        };
        let (pre_node, post_node) = (
            op.pre.as_ref().map(|b| b.loc.full),
            op.post.as_ref().map(|b| b.loc.full),
        );
        let pre_keep = op
            .pre
            .as_ref()
            .is_some_and(|b| b.overridden || b.conditions == g.pre);
        let post_keep = op
            .post
            .as_ref()
            .is_some_and(|b| b.overridden || b.conditions == g.post);
        if let Some(head) = element.strip_suffix("/>") {
            let head = head.trim_end();
            edits.push(Edit {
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
        // Replace stale blocks in place, at their own indentation.
        for (n, keep, conds, name) in [
            (pre_node, pre_keep, &g.pre, "pre"),
            (post_node, post_keep, &g.post, "post"),
        ] {
            if let (Some(n), false) = (n, keep) {
                let own = indent_before(src, n.start).unwrap_or(&child);
                let text = block(name, conds, own);
                edits.push(Edit {
                    start: n.start,
                    end: n.end,
                    text: text[own.len()..].to_string(),
                });
            }
        }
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
                edits.push(Edit {
                    start,
                    end: start,
                    text,
                });
            }
            (Some(pre), None) => {
                let own = indent_before(src, pre.start).unwrap_or(&child);
                edits.push(Edit {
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
                edits.push(Edit {
                    start,
                    end: start,
                    text,
                });
            }
        }
    }
    edits.sort_by_key(|e| (e.start, e.end));
    let mut out =
        String::with_capacity(src.len() + edits.iter().map(|e| e.text.len()).sum::<usize>());
    let mut at = 0;
    for e in edits {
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

/// The whitespace between the start of the line and `at`, when only whitespace precedes `at` on its line.
fn indent_before(src: &str, at: usize) -> Option<&str> {
    let head = src.get(..at)?;
    let line_start = head.rfind('\n').map(|i| i + 1).unwrap_or(0);
    let lead = &head[line_start..];
    lead.bytes()
        .all(|c| c == b' ' || c == b'\t')
        .then_some(lead)
}
