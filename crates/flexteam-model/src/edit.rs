//! Structured edits applied to a model's XML text: how the studio changes a model without re-serialising it.
//!
//! The text is the source of truth. An [`Edit`] names what to change (add a position, set
//! an operation's parameter, remove an edge); [`apply`] splices exactly that into the text
//! using the spans the reader recorded, so comments, attribute order, indentation, line
//! endings and every other byte stay as the author wrote them. It works on any text that
//! reads as a task, even one with validation errors: the studio edits broken models.
//!
//! Where things go:
//! - A new element is written on a line of its own after the last sibling of the same
//!   kind, with that sibling's indentation (a trailing comment on the sibling's line stays
//!   with the sibling). A robot with no robot before it goes before the first position, a
//!   position with no position before it after the last robot.
//! - A missing section (`<workcell>`, `<object-types>`, `<objects>`, `<operations>`,
//!   `<precedence>`, `<description>`) is created after the section that comes before it in
//!   the format's order, indented like the other sections; an empty `<objects/>` is opened.
//! - New attributes go at the end of the start tag; changed values are replaced where they
//!   stand, escaped; a removed attribute takes the space before it along. Numbers are
//!   written as the shortest text that reads back as the same value (`0.35`, `1.0`).
//! - `SetRobot` sets the whole robot: a `reach` of `None` removes the limit. A blank
//!   description removes `<description>`; a new one goes first in `<task>`.
//! - Removing an element removes its whole line(s), with a comment that follows it on its
//!   last line; when other elements share the line, only the element goes. Removing an
//!   operation also removes every edge that names it; removing a position, object type or
//!   object leaves the references to it, which the checker then reports.
//! - Renaming an element changes its `id` and every reference to it where it stands: an
//!   object's `type` and `at`, an operation's object and position parameters (of a known
//!   template), the `position` and `type` of every condition (`override="true"` too), and
//!   the ends of every edge. When two elements of the kind share the id (the checker
//!   reports that), only the first is renamed and the references are left to the other:
//!   that is how a duplicate is mended.
//! - Changing an object's `at` to a position where objects written after it lie moves its
//!   line to the end of `<objects>`, so that it lands on top of that stack, as a drag does.
//!
//! Refused, with a message for the user and nothing applied: an element that does not
//! exist (also as a reference: an object's type or position, an operation's object or
//! positions, an edge's ends), an id already used by its kind, an unknown template or
//! parameter, a value the format cannot hold (a colour, a negative size, a duration that is
//! not a number), a duplicate edge or an edge from an operation to itself.
//!
//! Generated conditions: when the edited model still allows generating conditions, every
//! `<pre>`/`<post>` block that is not `override="true"` and no longer matches what is
//! generated is regenerated in place (as `flexteam conditions` would); blocks are never
//! added to operations that have none. When the model is too broken to generate them (a
//! cycle, an unknown reference) the blocks are left as they are, and the first later edit
//! after which the model allows it brings them up to date.

use crate::conditions::{Splice, apply_splices, indent_before, newline_of, refresh};
use crate::error::Error;
use crate::model::{Capability, Condition, Loc, Rgb, Task};
use crate::span::Span;
use crate::template::{ParamKind, Registry};
use crate::write::{escape, number};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// One change to a model, as the studio sends it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Edit {
    /// `None` leaves a field as it is; a blank description removes it.
    SetTask {
        name: Option<String>,
        description: Option<String>,
    },
    /// Sets the robot's base and reach (`None`: not limited); adds the robot if absent.
    SetRobot {
        id: String,
        x: f64,
        y: f64,
        reach: Option<f64>,
    },
    AddPosition {
        id: String,
        x: f64,
        y: f64,
        z: Option<f64>,
    },
    MovePosition {
        id: String,
        x: f64,
        y: f64,
    },
    RemovePosition {
        id: String,
    },
    /// `color` as `#rrggbb`.
    AddObjectType {
        id: String,
        color: String,
        size: f64,
    },
    SetObjectType {
        id: String,
        color: Option<String>,
        size: Option<f64>,
    },
    RemoveObjectType {
        id: String,
    },
    AddObject {
        id: String,
        #[serde(rename = "type")]
        object_type: String,
        at: String,
    },
    SetObject {
        id: String,
        #[serde(rename = "type")]
        object_type: Option<String>,
        at: Option<String>,
    },
    RemoveObject {
        id: String,
    },
    /// Parameters as `(name, value)`; an empty value is left out.
    AddOperation {
        id: String,
        template: String,
        #[serde(default)]
        params: Vec<(String, String)>,
    },
    /// Parameters as `(name, value)`, a value of `""` removes the attribute. Durations and
    /// capability: `None` leaves them, `Some("")` removes them.
    SetOperation {
        id: String,
        #[serde(default)]
        params: Vec<(String, String)>,
        robot_duration_s: Option<String>,
        human_duration_s: Option<String>,
        capability: Option<String>,
    },
    /// Also removes every edge that names the operation.
    RemoveOperation {
        id: String,
    },
    AddEdge {
        from: String,
        to: String,
    },
    /// Removes every copy of the edge.
    RemoveEdge {
        from: String,
        to: String,
    },
    /// Gives an element a new id, and every reference to it in the model the new id too.
    Rename {
        what: IdKind,
        id: String,
        to: String,
    },
}

impl Edit {
    /// The edit's `kind` as in JSON, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Edit::SetTask { .. } => "set_task",
            Edit::SetRobot { .. } => "set_robot",
            Edit::AddPosition { .. } => "add_position",
            Edit::MovePosition { .. } => "move_position",
            Edit::RemovePosition { .. } => "remove_position",
            Edit::AddObjectType { .. } => "add_object_type",
            Edit::SetObjectType { .. } => "set_object_type",
            Edit::RemoveObjectType { .. } => "remove_object_type",
            Edit::AddObject { .. } => "add_object",
            Edit::SetObject { .. } => "set_object",
            Edit::RemoveObject { .. } => "remove_object",
            Edit::AddOperation { .. } => "add_operation",
            Edit::SetOperation { .. } => "set_operation",
            Edit::RemoveOperation { .. } => "remove_operation",
            Edit::AddEdge { .. } => "add_edge",
            Edit::RemoveEdge { .. } => "remove_edge",
            Edit::Rename { .. } => "rename",
        }
    }
}

/// The kinds of element that have ids; ids are unique within a kind only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IdKind {
    Robot,
    Position,
    ObjectType,
    Object,
    Operation,
}

impl IdKind {
    /// The kind in a sentence: "there is no object type `x`".
    pub fn label(self) -> &'static str {
        match self {
            IdKind::Robot => "robot",
            IdKind::Position => "position",
            IdKind::ObjectType => "object type",
            IdKind::Object => "object",
            IdKind::Operation => "operation",
        }
    }

    /// The kind with its article: "an object type".
    fn a(self) -> &'static str {
        match self {
            IdKind::Robot => "a robot",
            IdKind::Position => "a position",
            IdKind::ObjectType => "an object type",
            IdKind::Object => "an object",
            IdKind::Operation => "an operation",
        }
    }

    /// The ids of this kind in the task, in file order.
    pub fn ids(self, task: &Task) -> Vec<&str> {
        match self {
            IdKind::Robot => task.robots.iter().map(|r| r.id.as_str()).collect(),
            IdKind::Position => task.positions.iter().map(|p| p.id.as_str()).collect(),
            IdKind::ObjectType => task.object_types.iter().map(|t| t.id.as_str()).collect(),
            IdKind::Object => task.objects.iter().map(|o| o.id.as_str()).collect(),
            IdKind::Operation => task.operations.iter().map(|o| o.id.as_str()).collect(),
        }
    }
}

/// A fresh id with this prefix that no element of `kind` uses: "pos-1", "op-3", ...
///
/// The number is the smallest from 1 that is free; a trailing `-` of the prefix is not
/// doubled, and an empty prefix is the kind's name.
pub fn fresh_id(task: &Task, kind: IdKind, prefix: &str) -> String {
    let used: HashSet<&str> = kind.ids(task).into_iter().collect();
    fresh_among(|id| used.contains(id), kind, prefix)
}

/// [`fresh_id`] against any set of taken ids, so that callers proposing several can add theirs.
pub(crate) fn fresh_among(taken: impl Fn(&str) -> bool, kind: IdKind, prefix: &str) -> String {
    let base = match prefix.trim_end_matches('-') {
        "" => kind.label().replace(' ', "-"),
        p => p.to_string(),
    };
    (1u64..)
        .map(|n| format!("{base}-{n}"))
        .find(|id| !taken(id))
        .unwrap_or(base)
}

/// The text with every edit applied in order, each on the text the previous one left.
///
/// Refuses (an [`Error::Edit`] saying which edit and why) text that is not a task model,
/// an edit naming an element that does not exist, a duplicate id, or a value the format
/// cannot hold; nothing is applied then. `[]` gives the text back unchanged.
pub fn apply(src: &str, edits: &[Edit], registry: &Registry) -> Result<String, Error> {
    let mut text = src.to_string();
    if edits.is_empty() {
        read_task(&text, registry)?;
        return Ok(text);
    }
    let refused = |i: usize, message: String| Error::Edit {
        message: if edits.len() == 1 {
            message
        } else {
            format!(
                "edit {} of {} ({}): {message}",
                i + 1,
                edits.len(),
                edits[i].kind()
            )
        },
    };
    let mut i = 0;
    while i < edits.len() {
        let task = read_task(&text, registry)?;
        let doc = Layout::scan(&text).map_err(|m| refused(i, m))?;
        let mut known = Known::new(&task);
        let mut splices = Vec::new();
        // A run of additions shares one read (a derived goal is hundreds of them): each is
        // checked against the model and the run so far, and goes after the same last
        // sibling, in order, which is where applying them one by one would put them.
        let mut j = i;
        while j < edits.len() && (j == i || joins_run(&task, &edits[j])) {
            splices.extend(
                apply_one(&doc, &mut known, &edits[j], registry).map_err(|m| refused(j, m))?,
            );
            j += 1;
            if !joins_run(&task, &edits[j - 1]) {
                break;
            }
        }
        text = apply_splices(&text, splices);
        i = j;
    }
    finish(text, registry)
}

/// Whether an edit only adds an element after an existing sibling of its kind, so that
/// it can share a read with the additions before it.
fn joins_run(task: &Task, edit: &Edit) -> bool {
    match edit {
        Edit::AddPosition { .. } => !task.positions.is_empty() || !task.robots.is_empty(),
        Edit::AddObjectType { .. } => !task.object_types.is_empty(),
        Edit::AddObject { .. } => !task.objects.is_empty(),
        Edit::AddOperation { .. } => !task.operations.is_empty(),
        Edit::AddEdge { .. } => !task.edges.is_empty(),
        _ => false,
    }
}

fn read_task(text: &str, registry: &Registry) -> Result<Task, Error> {
    let read = crate::read::read(text, registry);
    read.task.ok_or_else(|| Error::Edit {
        message: match (unwritable(text), read.diagnostics.first()) {
            (Some(c), _) => not_in_xml(c),
            (None, Some(d)) => format!("the text is not a task model: {}", d.message),
            (None, None) => "the text is not a task model".to_string(),
        },
    })
}

/// The first character an XML 1.0 file cannot hold, escaped or not (a control character
/// other than tab and line breaks, U+FFFE, U+FFFF).
fn unwritable(text: &str) -> Option<char> {
    text.chars().find(|&c| {
        (c < ' ' && !matches!(c, '\t' | '\n' | '\r')) || matches!(c, '\u{fffe}' | '\u{ffff}')
    })
}

fn not_in_xml(c: char) -> String {
    format!(
        "a value contains the character U+{:04X}, which a task model file cannot hold; remove it (nothing was changed)",
        u32::from(c)
    )
}

/// Brings stale generated conditions up to date, after making sure the edits left a
/// task: a text that no longer reads is never handed back.
fn finish(text: String, registry: &Registry) -> Result<String, Error> {
    if read_task(&text, registry).is_err() {
        // Regression: a name with U+0000 came back as "please report this bug".
        return Err(Error::Edit {
            message: match unwritable(&text) {
                Some(c) => not_in_xml(c),
                None => "the edits would leave text that is not a task model; nothing was changed (please report this bug)".to_string(),
            },
        });
    }
    // Checking costs more than the edits; most models have no blocks to refresh.
    if !text.contains("<pre") && !text.contains("<post") {
        return Ok(text);
    }
    let report = crate::check_source(&text, registry);
    let (Some(task), Some(generated)) = (&report.task, &report.generated) else {
        return Ok(text);
    };
    let stale_possible = task.operations.iter().any(|op| {
        [&op.pre, &op.post]
            .iter()
            .any(|b| b.as_ref().is_some_and(|b| !b.overridden))
    });
    Ok(if stale_possible {
        refresh(&text, task, generated)
    } else {
        text
    })
}

/// The sections of `<task>`, in the order the format writes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Section {
    Description,
    Workcell,
    ObjectTypes,
    Objects,
    Operations,
    Precedence,
}

const SECTIONS: [Section; 6] = [
    Section::Description,
    Section::Workcell,
    Section::ObjectTypes,
    Section::Objects,
    Section::Operations,
    Section::Precedence,
];

impl Section {
    fn tag(self) -> &'static str {
        match self {
            Section::Description => "description",
            Section::Workcell => "workcell",
            Section::ObjectTypes => "object-types",
            Section::Objects => "objects",
            Section::Operations => "operations",
            Section::Precedence => "precedence",
        }
    }
}

/// An element that may hold others: where it is and where its end tag starts.
#[derive(Clone, Copy, Debug)]
struct Container {
    full: Span,
    /// `None` for a self-closing element.
    close: Option<usize>,
}

/// What the reader does not keep: where `<task>` and its sections are, and the file's style.
#[derive(Debug)]
struct Layout<'s> {
    text: &'s str,
    newline: &'static str,
    /// One step of indentation, as the author indents a section inside `<task>`.
    unit: String,
    root: Container,
    /// The first of each section, in `SECTIONS` order.
    sections: [Option<Container>; 6],
}

impl<'s> Layout<'s> {
    fn scan(text: &'s str) -> Result<Layout<'s>, String> {
        let options = roxmltree::ParsingOptions {
            allow_dtd: false,
            ..roxmltree::ParsingOptions::default()
        };
        let doc = roxmltree::Document::parse_with_options(text, options)
            .map_err(|e| format!("the text is not well-formed XML: {e}"))?;
        let container = |node: roxmltree::Node| {
            let full = Span::new(node.range().start, node.range().end);
            let written = &text[full.range()];
            let close = (!written.ends_with("/>"))
                .then(|| written.rfind("</").map(|i| full.start + i))
                .flatten();
            Container { full, close }
        };
        let root = doc.root_element();
        let mut sections = [None; 6];
        for child in root.children().filter(|c| c.is_element()) {
            if let Some(i) = SECTIONS
                .iter()
                .position(|s| s.tag() == child.tag_name().name())
            {
                sections[i].get_or_insert_with(|| container(child));
            }
        }
        let root_indent = indent_before(text, root.range().start).unwrap_or("");
        let unit = sections
            .iter()
            .flatten()
            .find_map(|s| {
                indent_before(text, s.full.start)?
                    .strip_prefix(root_indent)
                    .filter(|u| !u.is_empty())
            })
            .unwrap_or("  ")
            .to_string();
        Ok(Layout {
            text,
            newline: newline_of(text),
            unit,
            root: container(root),
            sections,
        })
    }

    fn section(&self, s: Section) -> Option<Container> {
        self.sections[s as usize]
    }

    /// The indentation of an element at `start`, or `fallback` when it shares its line.
    fn indent_at(&self, start: usize, fallback: &str) -> String {
        indent_before(self.text, start)
            .map(str::to_string)
            .unwrap_or_else(|| fallback.to_string())
    }

    fn section_indent(&self) -> String {
        let root = indent_before(self.text, self.root.full.start).unwrap_or("");
        self.sections
            .iter()
            .flatten()
            .find_map(|s| indent_before(self.text, s.full.start))
            .map(str::to_string)
            .unwrap_or_else(|| format!("{root}{}", self.unit))
    }

    /// Indentation for the children of a section that has none to copy.
    fn child_indent(&self, s: Section) -> String {
        let own = match self.section(s) {
            Some(c) => self.indent_at(c.full.start, &self.section_indent()),
            None => self.section_indent(),
        };
        format!("{own}{}", self.unit)
    }

    /// A new one-line element in section `s`: after `after`, else before `before`, else
    /// inside the section, which is created when missing.
    fn insert(&self, s: Section, after: Option<Span>, before: Option<Span>, line: &str) -> Splice {
        let nl = self.newline;
        if let Some(sib) = after {
            let indent = self.indent_at(sib.start, &self.child_indent(s));
            return self.after(sib, format!("{nl}{indent}{line}"));
        }
        if let Some(sib) = before {
            return self.before(sib, line);
        }
        match self.section(s) {
            Some(c) => self.inside(c, &self.child_indent(s), line),
            None => self.create(s, |si, unit| {
                format!("<{0}>{nl}{si}{unit}{line}{nl}{si}</{0}>", s.tag())
            }),
        }
    }

    /// A new section, built by `body(section indent, unit)`, where the format puts it.
    fn create(&self, s: Section, body: impl Fn(&str, &str) -> String) -> Splice {
        let si = self.section_indent();
        let text = body(&si, &self.unit);
        let pos = s as usize;
        if let Some(prev) = self.sections[..pos].iter().flatten().last() {
            return self.after(prev.full, format!("{}{si}{text}", self.newline));
        }
        if let Some(next) = self.sections[pos + 1..].iter().flatten().next() {
            return self.before(next.full, &text);
        }
        self.inside(self.root, &si, &text)
    }

    /// Inserts `insertion` after the element `sib`, past a comment that ends its line.
    fn after(&self, sib: Span, insertion: String) -> Splice {
        let rest = &self.text[sib.end..];
        let line = rest[..rest.find('\n').unwrap_or(rest.len())].trim_end();
        let at = if is_trivia(line) {
            sib.end + line.len()
        } else {
            sib.end
        };
        Splice {
            start: at,
            end: at,
            text: insertion,
        }
    }

    /// Inserts a line before the element `sib`, at its indentation.
    fn before(&self, sib: Span, line: &str) -> Splice {
        match indent_before(self.text, sib.start) {
            Some(own) => Splice {
                start: sib.start - own.len(),
                end: sib.start - own.len(),
                text: format!("{own}{line}{}", self.newline),
            },
            None => Splice {
                start: sib.start,
                end: sib.start,
                text: format!("{line} "),
            },
        }
    }

    /// Inserts a line as the last child of `c`, opening it if it is self-closing.
    fn inside(&self, c: Container, child_indent: &str, line: &str) -> Splice {
        let nl = self.newline;
        let own = indent_before(self.text, c.full.start).unwrap_or("");
        match c.close {
            None => {
                let written = &self.text[c.full.range()];
                let head = written.trim_end_matches("/>").trim_end();
                let tag = head
                    .trim_start_matches('<')
                    .split(|ch: char| ch.is_whitespace())
                    .next()
                    .unwrap_or_default();
                Splice {
                    start: c.full.start,
                    end: c.full.end,
                    text: format!("{head}>{nl}{child_indent}{line}{nl}{own}</{tag}>"),
                }
            }
            Some(close) => match indent_before(self.text, close) {
                Some(close_indent) => Splice {
                    start: close - close_indent.len(),
                    end: close - close_indent.len(),
                    text: format!("{child_indent}{line}{nl}"),
                },
                None => Splice {
                    start: close,
                    end: close,
                    text: format!("{nl}{child_indent}{line}{nl}{own}"),
                },
            },
        }
    }

    /// Removes an element: its whole lines when it has them to itself.
    fn remove(&self, full: Span) -> Splice {
        let text = self.text;
        let rest = &text[full.end..];
        let line_end = rest.find('\n').map(|i| full.end + i + 1);
        let tail = &text[full.end..line_end.unwrap_or(text.len())];
        match (indent_before(text, full.start), line_end) {
            // `</task>` follows every element, so an element's line always ends in a newline.
            (Some(own), Some(end)) if is_trivia(tail.trim_end()) => Splice {
                start: full.start - own.len(),
                end,
                text: String::new(),
            },
            _ => {
                let lead = text[..full.start].len()
                    - text[..full.start].trim_end_matches([' ', '\t']).len();
                Splice {
                    start: full.start - lead,
                    end: full.end,
                    text: String::new(),
                }
            }
        }
    }

    /// Sets an attribute: its value replaced where it stands, or appended to the start tag.
    fn set_attr(&self, loc: &Loc, name: &str, value: &str) -> Splice {
        match loc.attrs.iter().find(|(n, _)| n == name) {
            Some((_, span)) => Splice {
                start: span.start,
                end: span.end,
                text: escape(value),
            },
            None => {
                let end = start_tag_end(self.text, loc.full.start);
                let head = &self.text[loc.full.start..end];
                let head = head.strip_suffix('/').unwrap_or(head).trim_end();
                let at = loc.full.start + head.len();
                Splice {
                    start: at,
                    end: at,
                    text: format!(" {name}=\"{}\"", escape(value)),
                }
            }
        }
    }

    /// Removes an attribute with the space before it; `None` when it is not there.
    fn remove_attr(&self, loc: &Loc, name: &str) -> Option<Splice> {
        let (_, value) = loc.attrs.iter().find(|(n, _)| n == name)?;
        let text = self.text;
        // name, optional space, `=`, optional space, the opening quote, the value.
        let before_quote = text[..value.start.saturating_sub(1)].trim_end();
        let before_name = before_quote
            .strip_suffix('=')?
            .trim_end()
            .strip_suffix(name)?;
        let start = before_name.trim_end().len();
        Some(Splice {
            start,
            end: value.end + 1,
            text: String::new(),
        })
    }

    /// Sets the attribute to `value`, or removes it when `value` is `None`.
    fn put_attr(&self, loc: &Loc, name: &str, value: Option<&str>, out: &mut Vec<Splice>) {
        match value {
            Some(v) => out.push(self.set_attr(loc, name, v)),
            None => out.extend(self.remove_attr(loc, name)),
        }
    }
}

/// Blank, or one comment: what may follow an element on its line and still go with it.
fn is_trivia(line: &str) -> bool {
    let line = line.trim();
    line.is_empty()
        || (line.len() >= 7
            && line.starts_with("<!--")
            && line.ends_with("-->")
            && !line[4..line.len() - 3].contains("--"))
}

/// The offset just before the `>` that ends the start tag opening at `start`, quotes respected.
fn start_tag_end(text: &str, start: usize) -> usize {
    let mut quote = None;
    for (i, b) in text.bytes().enumerate().skip(start) {
        match (quote, b) {
            (None, b'"' | b'\'') => quote = Some(b),
            (Some(q), _) if q == b => quote = None,
            (None, b'>') => return i,
            _ => {}
        }
    }
    text.len()
}

/// A number as the format writes it, refusing what no number attribute can hold.
fn num(name: &str, v: f64) -> Result<String, String> {
    if v.is_finite() {
        Ok(number(v))
    } else {
        Err(format!("`{name}` must be a finite number, not {v}"))
    }
}

fn positive(name: &str, v: f64) -> Result<String, String> {
    if v.is_finite() && v > 0.0 {
        Ok(number(v))
    } else {
        Err(format!(
            "`{name}` must be a positive number of metres, not {v}"
        ))
    }
}

fn color(c: &str) -> Result<String, String> {
    Rgb::parse(c.trim())
        .map(|_| c.trim().to_string())
        .ok_or_else(|| format!("`color` must be a colour like #c83232, not `{c}`"))
}

/// The model as read, and what the additions applied on the same read have added to it.
#[derive(Debug)]
struct Known<'t> {
    task: &'t Task,
    added: Vec<(IdKind, String)>,
    edges: Vec<(String, String)>,
}

impl<'t> Known<'t> {
    fn new(task: &'t Task) -> Self {
        Known {
            task,
            added: Vec::new(),
            edges: Vec::new(),
        }
    }

    fn has(&self, kind: IdKind, id: &str) -> bool {
        kind.ids(self.task).contains(&id) || self.added.iter().any(|(k, a)| *k == kind && a == id)
    }

    fn exists(&self, kind: IdKind, id: &str) -> Result<(), String> {
        if self.has(kind, id) {
            Ok(())
        } else {
            Err(format!("there is no {} `{id}`", kind.label()))
        }
    }

    /// Takes an id for a new element: not blank, no space around it, not yet used by its kind.
    fn claim(&mut self, kind: IdKind, id: &str) -> Result<(), String> {
        if id.trim().is_empty() || id.trim() != id {
            return Err(format!(
                "`{id}` cannot be the id of {}: ids are not blank and have no spaces around them",
                kind.a()
            ));
        }
        if self.has(kind, id) {
            return Err(format!("there is already {} `{id}`", kind.a()));
        }
        self.added.push((kind, id.to_string()));
        Ok(())
    }

    fn has_edge(&self, from: &str, to: &str) -> bool {
        self.task.edges.iter().any(|e| e.from == from && e.to == to)
            || self.edges.iter().any(|(f, t)| f == from && t == to)
    }
}

/// The first element of a kind with this id (the checker reports later duplicates).
fn find<'t, T>(
    items: &'t [T],
    id_of: impl Fn(&T) -> &str,
    kind: IdKind,
    id: &str,
) -> Result<&'t T, String> {
    items
        .iter()
        .find(|t| id_of(t) == id)
        .ok_or_else(|| format!("there is no {} `{id}`", kind.label()))
}

/// The attributes an operation has whatever its template.
const ROBOT_DURATION: &str = "robot-duration-s";
const HUMAN_DURATION: &str = "human-duration-s";
const CAPABILITY: &str = "capability";
const RESERVED: &[&str] = &["id", "template", ROBOT_DURATION, HUMAN_DURATION, CAPABILITY];

/// Checks a parameter against the template (when known) and the model's ids.
fn param(
    known: &Known,
    registry: &Registry,
    template: &str,
    (name, value): (&str, &str),
) -> Result<(), String> {
    match registry.get(template) {
        Some(t) => {
            let Some(spec) = t.params().iter().find(|p| p.name == name) else {
                let names: Vec<String> =
                    t.params().iter().map(|p| format!("`{}`", p.name)).collect();
                return Err(format!(
                    "{template} has no parameter `{name}`; its parameters are {}",
                    names.join(", ")
                ));
            };
            if value.is_empty() {
                return Ok(());
            }
            let kind = match spec.kind {
                ParamKind::Object => IdKind::Object,
                ParamKind::Position => IdKind::Position,
            };
            known.exists(kind, value)
        }
        None => {
            let name_ok = name
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                && name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
            if !name_ok || RESERVED.contains(&name) {
                Err(format!("`{name}` cannot be the name of a parameter"))
            } else {
                Ok(())
            }
        }
    }
}

fn no_repeats(params: &[(String, String)]) -> Result<(), String> {
    let mut seen = HashSet::new();
    for (name, _) in params {
        if !seen.insert(name.as_str()) {
            return Err(format!("the parameter `{name}` is given twice"));
        }
    }
    Ok(())
}

/// A duration hint as written, refusing what the reader would refuse.
fn duration(name: &str, v: &str) -> Result<(), String> {
    match v.trim().parse::<f64>() {
        Ok(d) if d.is_finite() && d >= 0.0 => Ok(()),
        _ => Err(format!(
            "`{name}` must be zero or a positive number of seconds, not `{v}`"
        )),
    }
}

/// The splices that make one edit on the text `doc` describes (and `known.task` was read from).
fn apply_one(
    doc: &Layout,
    known: &mut Known,
    edit: &Edit,
    registry: &Registry,
) -> Result<Vec<Splice>, String> {
    let (text, task) = (doc.text, known.task);
    let mut out: Vec<Splice> = Vec::new();
    match edit {
        Edit::SetTask { name, description } => {
            if let Some(name) = name {
                if name.trim().is_empty() {
                    return Err("a task needs a name".to_string());
                }
                out.push(doc.set_attr(&task.loc, "name", name));
            }
            // The reader trims the text, so a blank description is none.
            let description = description.as_deref().map(str::trim);
            match (description, doc.section(Section::Description)) {
                (None, _) | (Some(""), None) => {}
                (Some(""), Some(c)) => out.push(doc.remove(c.full)),
                (Some(d), Some(c)) => out.push(Splice {
                    start: c.full.start,
                    end: c.full.end,
                    text: format!("<description>{}</description>", escape(d)),
                }),
                (Some(d), None) => out.push(doc.create(Section::Description, |_, _| {
                    format!("<description>{}</description>", escape(d))
                })),
            }
        }
        Edit::SetRobot { id, x, y, reach } => {
            let (x, y) = (num("x", *x)?, num("y", *y)?);
            let reach = reach.map(|r| positive("reach", r)).transpose()?;
            match task.robots.iter().find(|r| &r.id == id) {
                Some(r) => {
                    out.push(doc.set_attr(&r.loc, "x", &x));
                    out.push(doc.set_attr(&r.loc, "y", &y));
                    doc.put_attr(&r.loc, "reach", reach.as_deref(), &mut out);
                }
                None => {
                    known.claim(IdKind::Robot, id)?;
                    let reach = reach.map(|r| format!(" reach=\"{r}\"")).unwrap_or_default();
                    let line = format!("<robot id=\"{}\" x=\"{x}\" y=\"{y}\"{reach}/>", escape(id));
                    out.push(doc.insert(
                        Section::Workcell,
                        task.robots.last().map(|r| r.loc.full),
                        task.positions.first().map(|p| p.loc.full),
                        &line,
                    ));
                }
            }
        }
        Edit::AddPosition { id, x, y, z } => {
            known.claim(IdKind::Position, id)?;
            let (x, y) = (num("x", *x)?, num("y", *y)?);
            let z = match z {
                Some(z) => format!(" z=\"{}\"", num("z", *z)?),
                None => String::new(),
            };
            let line = format!("<position id=\"{}\" x=\"{x}\" y=\"{y}\"{z}/>", escape(id));
            let after = task
                .positions
                .last()
                .map(|p| p.loc.full)
                .or_else(|| task.robots.last().map(|r| r.loc.full));
            out.push(doc.insert(Section::Workcell, after, None, &line));
        }
        Edit::MovePosition { id, x, y } => {
            let p = find(&task.positions, |p| &p.id, IdKind::Position, id)?;
            out.push(doc.set_attr(&p.loc, "x", &num("x", *x)?));
            out.push(doc.set_attr(&p.loc, "y", &num("y", *y)?));
        }
        Edit::RemovePosition { id } => {
            let p = find(&task.positions, |p| &p.id, IdKind::Position, id)?;
            out.push(doc.remove(p.loc.full));
        }
        Edit::AddObjectType { id, color: c, size } => {
            known.claim(IdKind::ObjectType, id)?;
            let line = format!(
                "<object-type id=\"{}\" color=\"{}\" size=\"{}\"/>",
                escape(id),
                escape(&color(c)?),
                positive("size", *size)?
            );
            let after = task.object_types.last().map(|t| t.loc.full);
            out.push(doc.insert(Section::ObjectTypes, after, None, &line));
        }
        Edit::SetObjectType { id, color: c, size } => {
            let t = find(&task.object_types, |t| &t.id, IdKind::ObjectType, id)?;
            if let Some(c) = c {
                out.push(doc.set_attr(&t.loc, "color", &color(c)?));
            }
            if let Some(size) = size {
                out.push(doc.set_attr(&t.loc, "size", &positive("size", *size)?));
            }
        }
        Edit::RemoveObjectType { id } => {
            let t = find(&task.object_types, |t| &t.id, IdKind::ObjectType, id)?;
            out.push(doc.remove(t.loc.full));
        }
        Edit::AddObject {
            id,
            object_type,
            at,
        } => {
            known.claim(IdKind::Object, id)?;
            known.exists(IdKind::ObjectType, object_type)?;
            known.exists(IdKind::Position, at)?;
            let line = format!(
                "<object id=\"{}\" type=\"{}\" at=\"{}\"/>",
                escape(id),
                escape(object_type),
                escape(at)
            );
            let after = task.objects.last().map(|o| o.loc.full);
            out.push(doc.insert(Section::Objects, after, None, &line));
        }
        Edit::SetObject {
            id,
            object_type,
            at,
        } => {
            let i = task
                .objects
                .iter()
                .position(|o| &o.id == id)
                .ok_or_else(|| format!("there is no object `{id}`"))?;
            let o = &task.objects[i];
            if let Some(t) = object_type {
                known.exists(IdKind::ObjectType, t)?;
                out.push(doc.set_attr(&o.loc, "type", t));
            }
            if let Some(at) = at {
                known.exists(IdKind::Position, at)?;
                out.push(doc.set_attr(&o.loc, "at", at));
                let covered_later =
                    &o.at != at && task.objects[i + 1..].iter().any(|l| &l.at == at);
                if let (true, Some(last)) = (covered_later, task.objects.last()) {
                    // Objects at one position stack in file order: a moved object goes on top.
                    let full = o.loc.full;
                    let own: Vec<Splice> = out
                        .drain(..)
                        .map(|s| Splice {
                            start: s.start - full.start,
                            end: s.end - full.start,
                            text: s.text,
                        })
                        .collect();
                    let element = apply_splices(&text[full.range()], own);
                    let indent =
                        doc.indent_at(last.loc.full.start, &doc.child_indent(Section::Objects));
                    out.push(doc.remove(o.loc.full));
                    out.push(doc.after(last.loc.full, format!("{}{indent}{element}", doc.newline)));
                }
            }
        }
        Edit::RemoveObject { id } => {
            let o = find(&task.objects, |o| &o.id, IdKind::Object, id)?;
            out.push(doc.remove(o.loc.full));
        }
        Edit::AddOperation {
            id,
            template,
            params,
        } => {
            known.claim(IdKind::Operation, id)?;
            if registry.get(template).is_none() {
                let templates: Vec<String> = registry.names().map(|n| format!("`{n}`")).collect();
                return Err(format!(
                    "there is no template `{template}`; the templates are {}",
                    templates.join(", ")
                ));
            }
            no_repeats(params)?;
            let mut line = format!(
                "<operation id=\"{}\" template=\"{}\"",
                escape(id),
                escape(template)
            );
            for (name, value) in params {
                param(known, registry, template, (name, value))?;
                if !value.is_empty() {
                    line.push_str(&format!(" {name}=\"{}\"", escape(value)));
                }
            }
            line.push_str("/>");
            let after = task.operations.last().map(|o| o.loc.full);
            out.push(doc.insert(Section::Operations, after, None, &line));
        }
        Edit::SetOperation {
            id,
            params,
            robot_duration_s,
            human_duration_s,
            capability,
        } => {
            let op = find(&task.operations, |o| &o.id, IdKind::Operation, id)?;
            no_repeats(params)?;
            for (name, value) in params {
                param(known, registry, &op.template, (name, value))?;
                let value = Some(value.as_str()).filter(|v| !v.is_empty());
                doc.put_attr(&op.loc, name, value, &mut out);
            }
            for (name, value) in [
                (ROBOT_DURATION, robot_duration_s),
                (HUMAN_DURATION, human_duration_s),
                (CAPABILITY, capability),
            ] {
                let Some(value) = value.as_deref() else {
                    continue;
                };
                let value = value.trim();
                if !value.is_empty() {
                    if name == CAPABILITY {
                        Capability::parse(value).ok_or_else(|| {
                            format!("`capability` must be robot-preferred, human-preferred or a weight from 0 to 10, not `{value}`")
                        })?;
                    } else {
                        duration(name, value)?;
                    }
                }
                doc.put_attr(
                    &op.loc,
                    name,
                    Some(value).filter(|v| !v.is_empty()),
                    &mut out,
                );
            }
        }
        Edit::RemoveOperation { id } => {
            let op = find(&task.operations, |o| &o.id, IdKind::Operation, id)?;
            out.push(doc.remove(op.loc.full));
            for e in task.edges.iter().filter(|e| &e.from == id || &e.to == id) {
                out.push(doc.remove(e.loc.full));
            }
        }
        Edit::AddEdge { from, to } => {
            known.exists(IdKind::Operation, from)?;
            known.exists(IdKind::Operation, to)?;
            if from == to {
                return Err(format!("`{from}` cannot come before itself"));
            }
            if known.has_edge(from, to) {
                return Err(format!("there is already an edge from `{from}` to `{to}`"));
            }
            known.edges.push((from.clone(), to.clone()));
            let line = format!("<edge from=\"{}\" to=\"{}\"/>", escape(from), escape(to));
            let after = task.edges.last().map(|e| e.loc.full);
            out.push(doc.insert(Section::Precedence, after, None, &line));
        }
        Edit::RemoveEdge { from, to } => {
            let matching: Vec<Span> = task
                .edges
                .iter()
                .filter(|e| &e.from == from && &e.to == to)
                .map(|e| e.loc.full)
                .collect();
            if matching.is_empty() {
                return Err(format!("there is no edge from `{from}` to `{to}`"));
            }
            out.extend(matching.into_iter().map(|s| doc.remove(s)));
        }
        Edit::Rename { what, id, to } => {
            rename(doc, known, registry, *what, id, to, &mut out)?;
        }
    }
    Ok(out)
}

/// The splices of [`Edit::Rename`]: the element's `id`, then every attribute that names it.
fn rename(
    doc: &Layout,
    known: &mut Known,
    registry: &Registry,
    what: IdKind,
    id: &str,
    to: &str,
    out: &mut Vec<Splice>,
) -> Result<(), String> {
    let task = known.task;
    let loc = match what {
        IdKind::Robot => &find(&task.robots, |r| &r.id, what, id)?.loc,
        IdKind::Position => &find(&task.positions, |p| &p.id, what, id)?.loc,
        IdKind::ObjectType => &find(&task.object_types, |t| &t.id, what, id)?.loc,
        IdKind::Object => &find(&task.objects, |o| &o.id, what, id)?.loc,
        IdKind::Operation => &find(&task.operations, |o| &o.id, what, id)?.loc,
    };
    if id == to {
        return Ok(());
    }
    known.claim(what, to)?;
    out.push(doc.set_attr(loc, "id", to));
    if what.ids(task).iter().filter(|i| **i == id).count() > 1 {
        return Ok(());
    }
    let mut set = |loc: &Loc, attr: &str| out.push(doc.set_attr(loc, attr, to));
    for o in &task.objects {
        match what {
            IdKind::ObjectType if o.object_type == id => set(&o.loc, "type"),
            IdKind::Position if o.at == id => set(&o.loc, "at"),
            _ => {}
        }
    }
    // Only object and position ids are ever a template's parameter.
    let wanted = match what {
        IdKind::Position => Some(ParamKind::Position),
        IdKind::Object => Some(ParamKind::Object),
        _ => None,
    };
    for op in &task.operations {
        if let (Some(wanted), Some(t)) = (wanted, registry.get(&op.template)) {
            for spec in t.params().iter().filter(|p| p.kind == wanted) {
                if op.param(spec.name) == Some(id) {
                    set(&op.loc, spec.name);
                }
            }
        }
        for block in [&op.pre, &op.post].into_iter().flatten() {
            for (c, cloc) in block.conditions.iter().zip(&block.condition_locs) {
                match (what, c) {
                    (IdKind::Position, c) if c.position() == id => set(cloc, "position"),
                    (IdKind::ObjectType, Condition::ObjectAt { object_type, .. })
                        if object_type == id =>
                    {
                        set(cloc, "type")
                    }
                    _ => {}
                }
            }
        }
    }
    if what == IdKind::Operation {
        for e in &task.edges {
            if e.from == id {
                set(&e.loc, "from");
            }
            if e.to == id {
                set(&e.loc, "to");
            }
        }
    }
    Ok(())
}
