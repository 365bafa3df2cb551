//! A model's text as the editor needs it: `flexteam_model::check_source` (the same call as `flexteam check`), the model view, the generated conditions in words and each diagnostic's target element.

use crate::api::{
    DiagnosticView, Document, EdgeView, GoalStackView, ModelView, ObjectTypeView, ObjectView,
    OpConditions, OperationView, PositionView, RelatedView, RobotView, Severity, Target,
    TargetKind,
};
use flexteam_model::model::Capability;
use flexteam_model::{Diagnostic, Registry, Task};
use std::collections::BTreeMap;

/// Checks a text and describes it; never fails (a text that is no task has `model: null`).
pub fn analyze(path: Option<String>, text: String, registry: &Registry) -> Document {
    let report = flexteam_model::check_source(&text, registry);
    let valid = report.is_valid();
    let goal = match &report.task {
        Some(task) if valid => goal_stacks(task, registry),
        _ => Vec::new(),
    };
    let mut conditions = BTreeMap::new();
    if let (Some(task), Some(generated)) = (&report.task, &report.generated) {
        for (op, c) in task.operations.iter().zip(generated) {
            conditions.insert(
                op.id.clone(),
                OpConditions {
                    pre: c.pre.iter().map(ToString::to_string).collect(),
                    post: c.post.iter().map(ToString::to_string).collect(),
                },
            );
        }
    }
    Document {
        model: report.task.as_ref().map(|t| model_view(t, &text, goal)),
        diagnostics: report.diagnostics.iter().map(diagnostic_view).collect(),
        conditions,
        valid,
        path,
        version: None,
        text,
    }
}

/// A scenario file as `flexteam simulate --scenario` reads it: valid, or one diagnostic.
pub fn scenario(path: Option<String>, text: String) -> Document {
    let diagnostics = match flexteam_sim::Scenario::from_toml(&text) {
        Ok(_) => Vec::new(),
        Err(e) => {
            let message = e.to_string();
            // toml's messages start "TOML parse error at line L, column C".
            let number_after = |word: &str| -> usize {
                message
                    .split(word)
                    .nth(1)
                    .map(|rest| {
                        rest.chars()
                            .take_while(char::is_ascii_digit)
                            .collect::<String>()
                    })
                    .and_then(|n| n.parse().ok())
                    .unwrap_or(0)
            };
            vec![DiagnosticView {
                severity: Severity::Error,
                code: "scenario".into(),
                help: Some("docs/simulation.md lists the scenario keys".into()),
                line: number_after("line "),
                column: number_after("column "),
                path: String::new(),
                target: None,
                related: Vec::new(),
                message,
            }]
        }
    };
    Document {
        path,
        version: None,
        valid: diagnostics.is_empty(),
        model: None,
        diagnostics,
        conditions: BTreeMap::new(),
        text,
    }
}

/// The expected final world of a valid model (`flexteam_model::derive::final_stacks`).
pub fn goal_stacks(task: &Task, registry: &Registry) -> Vec<GoalStackView> {
    flexteam_model::derive::final_stacks(task, registry)
        .map(|g| g.into_iter().map(GoalStackView::from).collect())
        .unwrap_or_default()
}

pub fn initial_stacks(task: &Task) -> Vec<GoalStackView> {
    flexteam_model::derive::initial_stacks(task)
        .into_iter()
        .map(GoalStackView::from)
        .collect()
}

pub fn robots(task: &Task) -> Vec<RobotView> {
    task.robots
        .iter()
        .map(|r| RobotView {
            id: r.id.clone(),
            x: r.x,
            y: r.y,
            reach: r.reach,
        })
        .collect()
}

pub fn positions(task: &Task) -> Vec<PositionView> {
    task.positions
        .iter()
        .map(|p| PositionView {
            id: p.id.clone(),
            x: p.x,
            y: p.y,
            z: p.z,
        })
        .collect()
}

pub fn object_types(task: &Task) -> Vec<ObjectTypeView> {
    task.object_types
        .iter()
        .map(|t| ObjectTypeView {
            id: t.id.clone(),
            color: t.color.to_hex(),
            size: t.size,
        })
        .collect()
}

pub fn objects(task: &Task) -> Vec<ObjectView> {
    task.objects
        .iter()
        .map(|o| ObjectView {
            id: o.id.clone(),
            object_type: o.object_type.clone(),
            at: o.at.clone(),
        })
        .collect()
}

fn model_view(task: &Task, src: &str, goal: Vec<GoalStackView>) -> ModelView {
    let lines = flexteam_model::span::LineIndex::new(src);
    let line_of = |offset: usize| lines.line_col(src, offset).0;
    ModelView {
        name: task.name.clone(),
        description: task.description.clone(),
        robots: robots(task),
        positions: positions(task),
        object_types: object_types(task),
        objects: objects(task),
        operations: task
            .operations
            .iter()
            .map(|op| OperationView {
                id: op.id.clone(),
                template: op.template.clone(),
                params: op
                    .params
                    .iter()
                    .map(|p| (p.name.clone(), p.value.clone()))
                    .collect(),
                robot_duration_s: op.robot_duration_s,
                human_duration_s: op.human_duration_s,
                capability: match op.capability {
                    Some(Capability::RobotPreferred) => Some("robot-preferred".into()),
                    Some(Capability::HumanPreferred) => Some("human-preferred".into()),
                    Some(Capability::Weight(w)) => Some(flexteam_model::write::number(w)),
                    // Unreadable as written: show what was written, next to its diagnostic.
                    None => written_attr(src, &op.loc, "capability"),
                },
                line: line_of(op.loc.full.start),
                end_line: line_of(op.loc.full.end.saturating_sub(1).max(op.loc.full.start)),
            })
            .collect(),
        edges: task
            .edges
            .iter()
            .map(|e| EdgeView {
                from: e.from.clone(),
                to: e.to.clone(),
            })
            .collect(),
        goal,
    }
}

/// An attribute's value exactly as written, when the element has it.
fn written_attr(src: &str, loc: &flexteam_model::model::Loc, name: &str) -> Option<String> {
    let (_, span) = loc.attrs.iter().find(|(n, _)| n == name)?;
    let raw = src.get(span.range())?;
    Some(raw.trim_matches(|c| c == '"' || c == '\'').to_string())
}

fn diagnostic_view(d: &Diagnostic) -> DiagnosticView {
    DiagnosticView {
        severity: match d.severity {
            flexteam_model::Severity::Error => Severity::Error,
            flexteam_model::Severity::Warning => Severity::Warning,
        },
        code: d.code.as_str().to_string(),
        message: d.message.clone(),
        help: d.help.clone(),
        line: d.line,
        column: d.column,
        path: d.path.clone(),
        target: target(&d.path),
        related: d
            .related
            .iter()
            .map(|r| RelatedView {
                message: r.message.clone(),
                line: r.line,
                column: r.column,
            })
            .collect(),
    }
}

/// The element a diagnostic path names, as `flexteam_model::model::path` writes them:
/// `/task/operations/operation[@id='lid-1']/@from` is operation `lid-1`, field `from`.
pub fn target(path: &str) -> Option<Target> {
    let rest = path.strip_prefix("/task")?;
    const KINDS: &[(&str, TargetKind)] = &[
        ("/workcell/robot[", TargetKind::Robot),
        ("/workcell/position[", TargetKind::Position),
        ("/object-types/object-type[", TargetKind::ObjectType),
        ("/objects/object[", TargetKind::Object),
        ("/operations/operation[", TargetKind::Operation),
        ("/precedence/edge[", TargetKind::Edge),
    ];
    for &(prefix, kind) in KINDS {
        let Some(preds) = rest.strip_prefix(&prefix[..prefix.len() - 1]) else {
            continue;
        };
        let (id, tail) = if kind == TargetKind::Edge {
            let (from, tail) = predicate(preds, "from")?;
            let (to, tail) = predicate(tail, "to")?;
            (format!("{from}->{to}"), tail)
        } else {
            predicate(preds, "id")?
        };
        return Some(Target {
            kind,
            id,
            field: field(tail),
        });
    }
    // The task itself, an attribute of it (`/@name`) or a child without an id.
    Some(Target {
        kind: TargetKind::Task,
        id: String::new(),
        field: field(rest),
    })
}

/// `[@name='value']` at the start of `s`: the value and what follows.
fn predicate<'a>(s: &'a str, name: &str) -> Option<(String, &'a str)> {
    let open = format!("[@{name}='");
    let body = s.strip_prefix(open.as_str())?;
    let end = body.find("']")?;
    Some((body[..end].to_string(), &body[end + 2..]))
}

/// The first step after an element: `/@from` is `from`, `/pre/object-at` is `pre`.
fn field(tail: &str) -> Option<String> {
    let step = tail.strip_prefix('/')?;
    let step = step.split('/').next().unwrap_or(step);
    let step = step.strip_prefix('@').unwrap_or(step);
    let step = step.split('[').next().unwrap_or(step);
    (!step.is_empty()).then(|| step.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use flexteam_model::model::path;

    #[test]
    fn targets_are_read_back_from_the_paths_the_checker_writes() {
        let t = |p: &str| target(p).expect("a target");
        let op = t(&path::attr(&path::operation("lid-1"), "from"));
        assert_eq!(op.kind, TargetKind::Operation);
        assert_eq!(op.id, "lid-1");
        assert_eq!(op.field.as_deref(), Some("from"));
        let pre = t(&format!("{}/pre/object-at", path::operation("a")));
        assert_eq!(pre.field.as_deref(), Some("pre"));
        let edge = t(&path::attr(&path::edge("a", "b"), "to"));
        assert_eq!((edge.kind, edge.id.as_str()), (TargetKind::Edge, "a->b"));
        assert_eq!(edge.field.as_deref(), Some("to"));
        let pos = t(&path::position("p 1"));
        assert_eq!(
            (pos.kind, pos.id.as_str(), pos.field),
            (TargetKind::Position, "p 1", None)
        );
        assert_eq!(t(&path::object_type("lid")).kind, TargetKind::ObjectType);
        assert_eq!(t(&path::object("l1")).kind, TargetKind::Object);
        assert_eq!(t(&path::robot("r")).kind, TargetKind::Robot);
        let task = t("/task/@format");
        assert_eq!(
            (task.kind, task.field.as_deref()),
            (TargetKind::Task, Some("format"))
        );
        assert_eq!(t("/task").field, None);
        assert_eq!(t("/task/description").field.as_deref(), Some("description"));
        assert!(target("/other").is_none());
    }
}
