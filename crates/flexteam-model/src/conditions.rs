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
    let Ok(doc) = roxmltree::Document::parse(src) else {
        return src.to_string();
    };
    let newline = if src.contains("\r\n") { "\r\n" } else { "\n" };
    let Some(operations) = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("operations"))
    else {
        return src.to_string();
    };
    let ops_indent = indent_before(src, operations.range().start);
    let mut edits = Vec::new();
    let nodes = operations
        .children()
        .filter(|n| n.has_tag_name("operation"));
    for ((node, op), g) in nodes.zip(&task.operations).zip(generated) {
        let indent = indent_before(src, node.range().start).unwrap_or_default();
        let unit = match (
            &ops_indent,
            indent.strip_prefix(ops_indent.as_deref().unwrap_or("")),
        ) {
            (Some(_), Some(u)) if !u.is_empty() => u.to_string(),
            _ => "  ".to_string(),
        };
        let child = format!("{indent}{unit}");
        let block = |name: &str, conditions: &[Condition], indent: &str| {
            condition_block(name, conditions, false, indent, &unit, newline)
        };
        let range = node.range();
        let element = &src[range.clone()];
        let find = |tag: &str| node.children().find(|c| c.has_tag_name(tag));
        let (pre_node, post_node) = (find("pre"), find("post"));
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
                let own = indent_before(src, n.range().start).unwrap_or_else(|| child.clone());
                let text = block(name, conds, &own);
                edits.push(Edit {
                    start: n.range().start,
                    end: n.range().end,
                    text: text[own.len()..].to_string(),
                });
            }
        }
        match (pre_node, post_node) {
            (Some(_), Some(_)) => {}
            (None, Some(post)) => {
                let at = post.range().start;
                let own = indent_before(src, at);
                let i = own.clone().unwrap_or_else(|| child.clone());
                let text = block("pre", &g.pre, &i);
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
                let own = indent_before(src, pre.range().start).unwrap_or_else(|| child.clone());
                edits.push(Edit {
                    start: pre.range().end,
                    end: pre.range().end,
                    text: format!("{newline}{}", block("post", &g.post, &own)),
                });
            }
            (None, None) => {
                let close =
                    range.end - element.len() + element.rfind("</").unwrap_or(element.len());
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
fn indent_before(src: &str, at: usize) -> Option<String> {
    let line_start = src[..at].rfind('\n').map(|i| i + 1).unwrap_or(0);
    let lead = &src[line_start..at];
    lead.chars()
        .all(|c| c == ' ' || c == '\t')
        .then(|| lead.to_string())
}
