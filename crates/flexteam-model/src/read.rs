//! Reading a task model from XML text, with a span for every element and attribute value.
//!
//! The reader is strict (unknown elements and attributes are errors: a typo must not
//! change what the robot does) but forgiving in what it goes on with: it skips what it
//! cannot understand and keeps reading, so one run reports every problem at once.

use crate::diag::{Code, Diagnostic};
use crate::model::{
    Capability, Condition, ConditionBlock, Edge, FORMAT_VERSION, Loc, Object, ObjectType,
    Operation, Param, Position, Rgb, Robot, Task, path,
};
use crate::span::Span;
use crate::template::Registry;
use roxmltree::{Node, NodeType};

/// A model as far as it could be read, and what was wrong with it.
#[derive(Debug)]
pub struct ReadOutcome {
    /// `None` when the text is not a task model at all (not XML, wrong root, later format).
    pub task: Option<Task>,
    pub diagnostics: Vec<Diagnostic>,
}

/// Reads a model. Diagnostics carry spans but no lines yet: see [`crate::diag::locate`].
pub fn read(src: &str, registry: &Registry) -> ReadOutcome {
    let options = roxmltree::ParsingOptions {
        // Entities are not part of the format, and refusing DTDs rules out entity bombs.
        allow_dtd: false,
        ..roxmltree::ParsingOptions::default()
    };
    let doc = match roxmltree::Document::parse_with_options(src, options) {
        Ok(doc) => doc,
        Err(e) => {
            let offset = match e {
                // These carry no position (roxmltree reports 1:1); the problem is at the end.
                roxmltree::Error::UnclosedRootNode | roxmltree::Error::UnexpectedEndOfStream => {
                    let text = src.trim_end();
                    text.char_indices().last().map_or(0, |(i, _)| i)
                }
                roxmltree::Error::DtdDetected => src.find("<!DOCTYPE").unwrap_or(0),
                _ => offset_of(src, e.pos()),
            };
            // One character, not one byte: a span ending inside a character breaks rendering.
            let width = src[offset..].chars().next().map_or(0, char::len_utf8);
            let d = Diagnostic::new(
                Code::XmlSyntax,
                Span::new(offset, offset + width),
                "/",
                format!(
                    "the file is not well-formed XML: {}",
                    xml_error_text(&e, src[offset..].chars().next())
                ),
            )
            .with_help(match e {
                roxmltree::Error::UnclosedRootNode | roxmltree::Error::UnexpectedEndOfStream => {
                    "the end of the file is missing: copy it again from where it came from"
                }
                roxmltree::Error::DtdDetected => {
                    "delete the <!DOCTYPE ...> declaration: a task model needs none, and entities are not part of the format"
                }
                _ => "fix the XML at this place; every element must be closed and every attribute value quoted",
            });
            return ReadOutcome {
                task: None,
                diagnostics: vec![d],
            };
        }
    };
    let mut r = Reader {
        registry,
        diagnostics: Vec::new(),
    };
    let task = r.task(doc.root_element());
    ReadOutcome {
        task,
        diagnostics: r.diagnostics,
    }
}

/// `found` is the character at the error's place, which roxmltree gives as a byte only.
fn xml_error_text(e: &roxmltree::Error, found: Option<char>) -> String {
    // roxmltree's words for the mistakes people make most, in words they use.
    match e {
        roxmltree::Error::UnclosedRootNode => {
            return "the file ends before </task>; it may have been cut short".to_string();
        }
        roxmltree::Error::UnexpectedEndOfStream => {
            return "the file ends in the middle of an element; it may have been cut short"
                .to_string();
        }
        roxmltree::Error::NoRootNode => {
            return "the file has no <task> element (is it empty?)".to_string();
        }
        roxmltree::Error::DtdDetected => {
            return "the file has a <!DOCTYPE>, which task models do not use".to_string();
        }
        // roxmltree's own words ("attribute 'id'", "unknown token", "too many attributes
        // were parsed") said neither what was wrong nor what to do.
        roxmltree::Error::DuplicatedAttribute(name, _) => {
            return format!("the attribute `{name}` is written twice in one element; keep one");
        }
        roxmltree::Error::UnknownToken(_) => {
            return "this is not XML markup: after </task> only comments may follow, and between elements only whitespace, comments and elements".to_string();
        }
        roxmltree::Error::AttributesLimitReached => {
            return "an element of the file has more than 65,535 attributes, more than any XML reader takes: this is not a task model".to_string();
        }
        roxmltree::Error::NodesLimitReached => {
            return "the file has more elements than any XML reader takes: this is not a task model".to_string();
        }
        // roxmltree shows the byte as a Latin-1 character, garbling anything beyond ASCII.
        roxmltree::Error::InvalidChar(expected, _, _) => {
            if let Some(c) = found {
                return format!("expected '{}' not '{c}'", *expected as char);
            }
        }
        roxmltree::Error::InvalidChar2(expected, _, _) => {
            if let Some(c) = found {
                if *expected == "a quote" {
                    return format!(
                        "an attribute value must be in quotes (\"), not start with '{c}'"
                    );
                }
                return format!("expected {expected} not '{c}'");
            }
        }
        _ => {}
    }
    let text = e.to_string();
    // roxmltree appends " at line:col"; the diagnostic shows the place itself.
    match text.rfind(" at ") {
        Some(i) => text[..i].to_string(),
        None => text,
    }
}

fn offset_of(src: &str, pos: roxmltree::TextPos) -> usize {
    let mut line = 1u32;
    let mut offset = 0usize;
    for (i, b) in src.bytes().enumerate() {
        if line == pos.row {
            offset = i;
            break;
        }
        if b == b'\n' {
            line += 1;
            offset = i + 1;
        }
    }
    if line < pos.row {
        return src.len();
    }
    for (col, (i, ch)) in (1u32..).zip(src[offset..].char_indices()) {
        if col == pos.col || ch == '\n' {
            return offset + i;
        }
    }
    src.len()
}

struct Reader<'r> {
    registry: &'r Registry,
    diagnostics: Vec<Diagnostic>,
}

/// The start tag of an element: what diagnostics about the element underline.
fn start_tag(node: Node) -> Span {
    let range = node.range();
    let src = node.document().input_text();
    let end = src
        .get(range.clone())
        .and_then(|s| s.find('>'))
        .map(|i| range.start + i + 1)
        .unwrap_or(range.end);
    Span::new(range.start, end)
}

fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|c| c.is_element())
}

/// Attributes of one element, looked up by name, with unknown ones reported.
struct Attrs<'a, 'i> {
    node: Node<'a, 'i>,
    path: String,
}

impl<'r> Reader<'r> {
    fn push(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// Reports text and unknown attributes, and returns the element's location.
    fn open<'a, 'i>(
        &mut self,
        node: Node<'a, 'i>,
        path: String,
        allowed: &[&str],
    ) -> (Attrs<'a, 'i>, Loc) {
        let mut loc = Loc {
            span: start_tag(node),
            full: Span::new(node.range().start, node.range().end),
            attrs: Vec::new(),
        };
        for a in node.attributes() {
            let span = Span::new(a.range_value().start, a.range_value().end);
            if a.namespace().is_some() || !allowed.contains(&a.name()) {
                let name = a.name();
                let expected = if allowed.is_empty() {
                    format!("<{}> takes no attributes", node.tag_name().name())
                } else {
                    format!("<{}> takes {}", node.tag_name().name(), list(allowed))
                };
                let guess = near_miss(allowed, name)
                    .filter(|&i| a.namespace().is_none() && !node.has_attribute(allowed[i]))
                    .map(|i| format!("did you mean `{}`? ", allowed[i]))
                    .unwrap_or_default();
                self.push(
                    Diagnostic::new(
                        Code::UnknownAttribute,
                        Span::new(a.range().start, a.range().end),
                        path::attr(&path, name),
                        format!("unknown attribute `{name}` on <{}>", node.tag_name().name()),
                    )
                    .with_help(format!("{guess}{expected}; check the spelling")),
                );
            } else {
                loc.attrs.push((a.name().to_string(), span));
            }
        }
        self.no_text(node, &path);
        (Attrs { node, path }, loc)
    }

    fn no_text(&mut self, node: Node, path: &str) {
        for c in node.children() {
            if c.node_type() == NodeType::Text {
                let text = c.text().unwrap_or_default();
                if !text.trim().is_empty() && node.tag_name().name() != "description" {
                    // The span comes from the text as written: `text` has its entities
                    // replaced, so its lengths are not those of the source.
                    let r = c.range();
                    let written = &node.document().input_text()[r.clone()];
                    let lead = written.len() - written.trim_start().len();
                    // roxmltree merges a CDATA section into the text before it but keeps
                    // that text's range, which may then be blank: underline all of it.
                    let span = if written.trim().is_empty() {
                        Span::new(r.start, r.end)
                    } else {
                        Span::new(r.start + lead, r.start + written.trim_end().len())
                    };
                    self.push(
                        Diagnostic::new(
                            Code::UnexpectedText,
                            span,
                            path,
                            format!(
                                "unexpected text `{}` inside <{}>",
                                ellipsize(text.trim(), 40),
                                node.tag_name().name()
                            ),
                        )
                        .with_help(
                            "remove the text, or put it in an XML comment <!-- like this -->",
                        ),
                    );
                }
            }
        }
    }

    fn required(&mut self, a: &Attrs, name: &str) -> Option<String> {
        match a.node.attribute(name) {
            Some(v) => {
                if v.trim().is_empty() {
                    self.push(
                        Diagnostic::new(
                            Code::BadValue,
                            value_span(a.node, name),
                            path::attr(&a.path, name),
                            format!("`{name}` on <{}> is empty", a.node.tag_name().name()),
                        )
                        .with_help(format!("give `{name}` a value")),
                    );
                    return None;
                }
                Some(v.to_string())
            }
            None => {
                self.push(
                    Diagnostic::new(
                        Code::MissingAttribute,
                        start_tag(a.node),
                        a.path.clone(),
                        format!(
                            "<{}> is missing the attribute `{name}`",
                            a.node.tag_name().name()
                        ),
                    )
                    .with_help(format!("add {name}=\"...\" to the element")),
                );
                None
            }
        }
    }

    fn number(&mut self, a: &Attrs, name: &str, rule: NumberRule) -> Option<f64> {
        let text = a.node.attribute(name)?;
        let parsed = text.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let what = match rule {
            NumberRule::Any => "a number",
            NumberRule::Positive => "a positive number",
            NumberRule::NonNegative => "zero or a positive number",
        };
        let (unit, example) = if name.ends_with("-s") {
            ("seconds", "4.5")
        } else {
            ("metres", "0.35")
        };
        // A duration beyond what a run may last was accepted here, and then `simulate`
        // refused the model and `schedule` added two of them up to infinity.
        let ok = |v: f64| match rule {
            NumberRule::Any => true,
            NumberRule::Positive => v > 0.0,
            NumberRule::NonNegative => (0.0..=crate::model::MAX_DURATION_S).contains(&v),
        };
        match parsed {
            Some(v) if ok(v) => Some(v),
            _ => {
                let (message, help) = match parsed {
                    Some(v) if v > crate::model::MAX_DURATION_S => (
                        format!(
                            "`{name}` is {v:e} {unit}, longer than the 1e6 (about 11 days) a run may last"
                        ),
                        "give a shorter time, or leave the hint out".to_string(),
                    ),
                    _ => (
                        format!(
                            "`{name}` must be {what} ({unit}), not `{}`",
                            ellipsize(text, 30)
                        ),
                        format!(
                            "write a plain number of {unit} with a decimal point, like {example}"
                        ),
                    ),
                };
                self.push(
                    Diagnostic::new(
                        Code::BadNumber,
                        value_span(a.node, name),
                        path::attr(&a.path, name),
                        message,
                    )
                    .with_help(help),
                );
                None
            }
        }
    }

    fn required_number(&mut self, a: &Attrs, name: &str, rule: NumberRule) -> Option<f64> {
        self.required(a, name)?;
        self.number(a, name, rule)
    }

    /// Reports an element that does not belong here; returns the index in `allowed` of a
    /// near miss (`<postion>` for `<position>`). Callers read a near miss as the element it
    /// was meant to be: it is reported, so the model stays invalid, and reading it spares
    /// the user a second error about its contents being missing (E005, E104, E105...).
    fn unknown_element(
        &mut self,
        node: Node,
        parent_path: &str,
        allowed: &[&str],
    ) -> Option<usize> {
        let name = if node.tag_name().namespace().is_some() {
            format!(
                "{{{}}}{}",
                node.tag_name().namespace().unwrap_or_default(),
                node.tag_name().name()
            )
        } else {
            node.tag_name().name().to_string()
        };
        let parent = node
            .parent_element()
            .map(|p| p.tag_name().name())
            .unwrap_or("the document");
        let near = near_miss(allowed, &name);
        let suggestion = near
            .map(|i| format!("did you mean <{}>? ", allowed[i]))
            .unwrap_or_default();
        self.push(
            Diagnostic::new(
                Code::UnknownElement,
                start_tag(node),
                format!("{parent_path}/{name}"),
                format!("unknown element <{name}> inside <{parent}>"),
            )
            .with_help(format!(
                "{suggestion}<{parent}> may contain {}",
                list_elements(allowed)
            )),
        );
        near
    }

    fn task(&mut self, root: Node) -> Option<Task> {
        if root.tag_name().name() != "task" || root.tag_name().namespace().is_some() {
            self.push(
                Diagnostic::new(
                    Code::UnknownElement,
                    start_tag(root),
                    format!("/{}", root.tag_name().name()),
                    match root.tag_name().namespace() {
                        // `<task xmlns="...">` is <task> to the eye: say what differs.
                        Some(ns) if root.tag_name().name() == "task" => format!(
                            "the file's root element <task> is in the XML namespace `{ns}`; a task model's elements are in none: remove the xmlns attribute"
                        ),
                        _ => format!(
                            "the file's root element is <{}>, not <task>",
                            root.tag_name().name()
                        ),
                    },
                )
                .with_help("a flexteam task model starts with <task name=\"...\" format=\"1\">"),
            );
            return None;
        }
        let (a, loc) = self.open(root, path::task(), &["name", "format"]);
        match root.attribute("format") {
            None => {
                self.required(&a, "format");
            }
            Some(f) if f.trim() != FORMAT_VERSION.to_string() => {
                self.push(
                    Diagnostic::new(
                        Code::UnsupportedFormat,
                        value_span(root, "format"),
                        path::attr("/task", "format"),
                        format!(
                            "this file has format `{}`, but this flexteam reads format {FORMAT_VERSION}",
                            ellipsize(f, 20)
                        ),
                    )
                    .with_help("open it with the flexteam version that wrote it, or convert it to format 1"),
                );
                return None;
            }
            Some(_) => {}
        }
        let name = self.required(&a, "name").unwrap_or_default();
        let mut task = Task::new(name);
        task.loc = loc;

        const CHILDREN: &[&str] = &[
            "description",
            "workcell",
            "object-types",
            "objects",
            "operations",
            "precedence",
        ];
        let mut seen: Vec<&str> = Vec::new();
        for child in elements(root) {
            let tag = child.tag_name().name();
            let known = match CHILDREN
                .iter()
                .find(|c| **c == tag)
                .filter(|_| child.tag_name().namespace().is_none())
            {
                Some(&known) => known,
                None => match self.unknown_element(child, "/task", CHILDREN) {
                    Some(i) => CHILDREN[i],
                    None => continue,
                },
            };
            if seen.contains(&known) {
                self.push(
                    Diagnostic::new(
                        Code::DuplicateElement,
                        start_tag(child),
                        format!("/task/{known}"),
                        format!("<{known}> appears more than once"),
                    )
                    .with_help(format!("merge the contents into the first <{known}>")),
                );
                // A second section's contents are still read: merging them is the likely
                // fix, and leaving them out would report every reference to them.
                if known == "description" {
                    continue;
                }
            } else {
                seen.push(known);
            }
            match known {
                "description" => {
                    let (_, _) = self.open(child, "/task/description".into(), &[]);
                    for c in elements(child) {
                        self.unknown_element(c, "/task/description", &[]);
                    }
                    let text: String = child
                        .children()
                        .filter(|c| c.is_text())
                        .filter_map(|c| c.text())
                        .collect();
                    task.description = Some(text.trim().to_string());
                }
                "workcell" => self.workcell(child, &mut task),
                "object-types" => self.object_types(child, &mut task),
                "objects" => self.objects(child, &mut task),
                "operations" => self.operations(child, &mut task),
                "precedence" => self.precedence(child, &mut task),
                _ => {}
            }
        }
        for required in ["workcell", "object-types", "objects", "operations"] {
            if !seen.contains(&required) {
                self.push(
                    Diagnostic::new(
                        Code::MissingElement,
                        start_tag(root),
                        format!("/task/{required}"),
                        format!("the task has no <{required}> section"),
                    )
                    .with_help(format!(
                        "add <{required}>...</{required}> inside <task>, even if it is empty"
                    )),
                );
            }
        }
        Some(task)
    }

    fn workcell(&mut self, node: Node, task: &mut Task) {
        self.open(node, "/task/workcell".into(), &[]);
        for c in elements(node) {
            let tag = match c.tag_name().name() {
                t @ ("robot" | "position") if c.tag_name().namespace().is_none() => t,
                _ => match self.unknown_element(c, "/task/workcell", &["robot", "position"]) {
                    Some(0) => "robot",
                    Some(_) => "position",
                    None => continue,
                },
            };
            match tag {
                "robot" => {
                    let (a, loc) = self.open(
                        c,
                        path::robot(c.attribute("id").unwrap_or_default()),
                        &["id", "x", "y", "reach"],
                    );
                    let id = self.required(&a, "id");
                    let x = self.required_number(&a, "x", NumberRule::Any);
                    let y = self.required_number(&a, "y", NumberRule::Any);
                    let reach = if c.has_attribute("reach") {
                        match self.number(&a, "reach", NumberRule::Positive) {
                            Some(r) => Some(r),
                            None => continue,
                        }
                    } else {
                        None
                    };
                    if let (Some(id), Some(x), Some(y)) = (id, x, y) {
                        task.robots.push(Robot {
                            id,
                            x,
                            y,
                            reach,
                            loc,
                        });
                    }
                }
                _ => {
                    let (a, loc) = self.open(
                        c,
                        path::position(c.attribute("id").unwrap_or_default()),
                        &["id", "x", "y", "z"],
                    );
                    let id = self.required(&a, "id");
                    let x = self.required_number(&a, "x", NumberRule::Any);
                    let y = self.required_number(&a, "y", NumberRule::Any);
                    let z = c
                        .has_attribute("z")
                        .then(|| self.number(&a, "z", NumberRule::Any).unwrap_or(f64::NAN));
                    // A bad or missing number is reported above; the position is kept (NaN
                    // where unreadable) so that the operations naming it are not also told
                    // that it does not exist. The model is invalid anyway.
                    if let Some(id) = id {
                        task.positions.push(Position {
                            id,
                            x: x.unwrap_or(f64::NAN),
                            y: y.unwrap_or(f64::NAN),
                            z,
                            loc,
                        });
                    }
                }
            }
        }
    }

    fn object_types(&mut self, node: Node, task: &mut Task) {
        self.open(node, "/task/object-types".into(), &[]);
        for c in elements(node) {
            if (c.tag_name().name() != "object-type" || c.tag_name().namespace().is_some())
                && self
                    .unknown_element(c, "/task/object-types", &["object-type"])
                    .is_none()
            {
                continue;
            }
            let (a, loc) = self.open(
                c,
                path::object_type(c.attribute("id").unwrap_or_default()),
                &["id", "color", "size"],
            );
            let id = self.required(&a, "id");
            let color = self
                .required(&a, "color")
                .and_then(|text| match Rgb::parse(text.trim()) {
                    Some(rgb) => Some(rgb),
                    None => {
                        self.push(
                            Diagnostic::new(
                                Code::BadValue,
                                value_span(c, "color"),
                                path::attr(&a.path, "color"),
                                format!(
                                    "`color` must be a colour like #c83232, not `{}`",
                                    ellipsize(&text, 30)
                                ),
                            )
                            .with_help("write # and six hexadecimal digits: red, green and blue"),
                        );
                        None
                    }
                });
            let size = self.required_number(&a, "size", NumberRule::Positive);
            // Kept despite a bad colour or size (reported above), like positions, so that
            // the objects of this type are not also reported as of an unknown type.
            if let Some(id) = id {
                task.object_types.push(ObjectType {
                    id,
                    color: color.unwrap_or(Rgb([0, 0, 0])),
                    size: size.unwrap_or(f64::NAN),
                    loc,
                });
            }
        }
    }

    fn objects(&mut self, node: Node, task: &mut Task) {
        self.open(node, "/task/objects".into(), &[]);
        for c in elements(node) {
            if (c.tag_name().name() != "object" || c.tag_name().namespace().is_some())
                && self
                    .unknown_element(c, "/task/objects", &["object"])
                    .is_none()
            {
                continue;
            }
            let (a, loc) = self.open(
                c,
                path::object(c.attribute("id").unwrap_or_default()),
                &["id", "type", "at"],
            );
            let id = self.required(&a, "id");
            let ty = self.required(&a, "type");
            let at = self.required(&a, "at");
            if let (Some(id), Some(object_type), Some(at)) = (id, ty, at) {
                task.objects.push(Object {
                    id,
                    object_type,
                    at,
                    loc,
                });
            }
        }
    }

    fn operations(&mut self, node: Node, task: &mut Task) {
        let (_, loc) = self.open(node, "/task/operations".into(), &[]);
        task.operations_loc = loc;
        for c in elements(node) {
            if (c.tag_name().name() != "operation" || c.tag_name().namespace().is_some())
                && self
                    .unknown_element(c, "/task/operations", &["operation"])
                    .is_none()
            {
                continue;
            }
            if let Some(op) = self.operation(c) {
                task.operations.push(op);
            }
        }
    }

    fn operation(&mut self, node: Node) -> Option<Operation> {
        let template_name = node.attribute("template");
        let template = template_name.and_then(|t| self.registry.get(t));
        let id_for_path = node.attribute("id").unwrap_or_default();
        let op_path = path::operation(id_for_path);
        let mut allowed: Vec<&str> = vec!["id", "template"];
        match template {
            Some(t) => allowed.extend(t.params().iter().map(|p| p.name)),
            // An unknown template's parameters can't be judged; don't pile up errors on them.
            None => allowed.extend(node.attributes().map(|a| a.name())),
        }
        // After the parameters, so that the help for a typo lists what matters first.
        allowed.extend([ROBOT_DURATION, HUMAN_DURATION, CAPABILITY]);
        let (a, loc) = self.open(node, op_path.clone(), &allowed);
        let id = self.required(&a, "id");
        let template_text = self.required(&a, "template");
        if let (Some(t), None) = (&template_text, template) {
            let known: Vec<&str> = self.registry.names().collect();
            self.push(
                Diagnostic::new(
                    Code::UnknownTemplate,
                    value_span(node, "template"),
                    path::attr(&op_path, "template"),
                    format!("unknown operation template `{}`", ellipsize(t, 40)),
                )
                .with_help(format!("the templates are {}", list(&known))),
            );
        }
        let robot_duration_s = self.number(&a, ROBOT_DURATION, NumberRule::NonNegative);
        let human_duration_s = self.number(&a, HUMAN_DURATION, NumberRule::NonNegative);
        let capability = node.attribute(CAPABILITY).and_then(|text| {
            let c = Capability::parse(text);
            if c.is_none() {
                self.push(
                    Diagnostic::new(
                        Code::BadValue,
                        value_span(node, CAPABILITY),
                        path::attr(&op_path, CAPABILITY),
                        format!(
                            "`capability` must be robot-preferred, human-preferred or a weight from 0 to 10, not `{}`",
                            ellipsize(text, 30)
                        ),
                    )
                    .with_help("1 is neutral; above 1 the robot prefers the operation, below 1 it leaves it to the people, 0 never does it"),
                );
            }
            c
        });
        let mut params = Vec::new();
        for a in node.attributes() {
            if a.name() != "id"
                && a.name() != "template"
                && a.name() != ROBOT_DURATION
                && a.name() != HUMAN_DURATION
                && a.name() != CAPABILITY
                && allowed.contains(&a.name())
                && a.namespace().is_none()
            {
                params.push(Param {
                    name: a.name().to_string(),
                    value: a.value().to_string(),
                });
            }
        }
        if let Some(t) = template {
            for p in t.params() {
                if node.attribute(p.name).is_none() {
                    // `form="lid-in-1"` is reported above as an unknown attribute with
                    // "did you mean `from`?"; read it as `from` rather than report that
                    // `from` is missing too.
                    let misspelt = node.attributes().find(|a| {
                        a.namespace().is_none()
                            && !allowed.contains(&a.name())
                            && near_miss(&[p.name], a.name()).is_some()
                    });
                    if let Some(a) = misspelt {
                        params.push(Param {
                            name: p.name.to_string(),
                            value: a.value().to_string(),
                        });
                        continue;
                    }
                    self.push(
                        Diagnostic::new(
                            Code::MissingParameter,
                            start_tag(node),
                            path::attr(&op_path, p.name),
                            format!(
                                "operation `{id_for_path}` ({}) needs the parameter `{}`: {}",
                                t.name(),
                                p.name,
                                p.help
                            ),
                        )
                        .with_help(format!("add {}=\"...\" to the operation", p.name)),
                    );
                }
            }
        }
        let mut pre = None;
        let mut post = None;
        for c in elements(node) {
            let tag = c.tag_name().name();
            let slot = match tag {
                "pre" if c.tag_name().namespace().is_none() => &mut pre,
                "post" if c.tag_name().namespace().is_none() => &mut post,
                _ => match self.unknown_element(c, &op_path, &["pre", "post"]) {
                    Some(0) => &mut pre,
                    Some(_) => &mut post,
                    None => continue,
                },
            };
            if slot.is_some() {
                self.push(
                    Diagnostic::new(
                        Code::DuplicateElement,
                        start_tag(c),
                        format!("{op_path}/{tag}"),
                        format!("operation `{id_for_path}` has more than one <{tag}>"),
                    )
                    .with_help(format!("keep one <{tag}> per operation")),
                );
                continue;
            }
            let block = self.condition_block(c, format!("{op_path}/{tag}"));
            *slot = Some(block);
        }
        Some(Operation {
            id: id?,
            // Kept without a template (E004 above) so that its edges still resolve; an
            // empty template name is unknown to every registry, so it takes no part in
            // the flow analysis.
            template: template_text.unwrap_or_default(),
            params,
            robot_duration_s,
            human_duration_s,
            capability,
            pre: pre.flatten(),
            post: post.flatten(),
            loc,
        })
    }

    fn condition_block(&mut self, node: Node, block_path: String) -> Option<ConditionBlock> {
        let (a, loc) = self.open(node, block_path.clone(), &["override"]);
        let overridden = match node.attribute("override").map(str::trim) {
            None | Some("false") => false,
            Some("true") => true,
            Some(other) => {
                self.push(
                    Diagnostic::new(
                        Code::BadValue,
                        value_span(node, "override"),
                        path::attr(&a.path, "override"),
                        format!(
                            "`override` must be true or false, not `{}`",
                            ellipsize(other, 20)
                        ),
                    )
                    .with_help("write override=\"true\" to keep your own conditions"),
                );
                false
            }
        };
        let mut conditions = Vec::new();
        let mut condition_locs = Vec::new();
        let mut ok = true;
        const KINDS: &[&str] = &["object-at", "empty", "stamped", "not-stamped"];
        for c in elements(node) {
            let mut tag = c.tag_name().name();
            if !KINDS.contains(&tag) || c.tag_name().namespace().is_some() {
                match self.unknown_element(c, &block_path, KINDS) {
                    Some(i) => tag = KINDS[i],
                    None => {
                        ok = false;
                        continue;
                    }
                }
            }
            let cpath = format!("{block_path}/{tag}");
            let allowed: &[&str] = if tag == "object-at" {
                &["position", "type"]
            } else {
                &["position"]
            };
            let (a, cloc) = self.open(c, cpath, allowed);
            for inner in elements(c) {
                self.unknown_element(inner, &a.path.clone(), &[]);
            }
            let position = self.required(&a, "position");
            let condition = match tag {
                "object-at" => {
                    let ty = self.required(&a, "type");
                    position
                        .zip(ty)
                        .map(|(position, object_type)| Condition::ObjectAt {
                            position,
                            object_type,
                        })
                }
                "empty" => position.map(|position| Condition::Empty { position }),
                "stamped" => position.map(|position| Condition::Stamped { position }),
                _ => position.map(|position| Condition::NotStamped { position }),
            };
            match condition {
                Some(cond) => {
                    conditions.push(cond);
                    condition_locs.push(cloc);
                }
                None => ok = false,
            }
        }
        ok.then_some(ConditionBlock {
            conditions,
            overridden,
            loc,
            condition_locs,
        })
    }

    fn precedence(&mut self, node: Node, task: &mut Task) {
        self.open(node, "/task/precedence".into(), &[]);
        for c in elements(node) {
            if (c.tag_name().name() != "edge" || c.tag_name().namespace().is_some())
                && self
                    .unknown_element(c, "/task/precedence", &["edge"])
                    .is_none()
            {
                continue;
            }
            let (a, loc) = self.open(
                c,
                path::edge(
                    c.attribute("from").unwrap_or_default(),
                    c.attribute("to").unwrap_or_default(),
                ),
                &["from", "to"],
            );
            for inner in elements(c) {
                self.unknown_element(inner, "/task/precedence/edge", &[]);
            }
            let from = self.required(&a, "from");
            let to = self.required(&a, "to");
            if let (Some(from), Some(to)) = (from, to) {
                task.edges.push(Edge { from, to, loc });
            }
        }
    }
}

/// Optional duration hints of any operation, whatever its template.
const ROBOT_DURATION: &str = "robot-duration-s";
const HUMAN_DURATION: &str = "human-duration-s";
/// The optional capability hint of any operation.
const CAPABILITY: &str = "capability";

#[derive(Clone, Copy, PartialEq, Eq)]
enum NumberRule {
    Any,
    Positive,
    /// Durations: zero means instantaneous.
    NonNegative,
}

fn value_span(node: Node, name: &str) -> Span {
    node.attributes()
        .find(|a| a.name() == name)
        .map(|a| Span::new(a.range_value().start, a.range_value().end))
        .unwrap_or_else(|| start_tag(node))
}

fn list(items: &[&str]) -> String {
    let quoted: Vec<String> = items.iter().map(|i| format!("`{i}`")).collect();
    join_or(&quoted)
}

fn list_elements(items: &[&str]) -> String {
    if items.is_empty() {
        return "no elements".to_string();
    }
    let quoted: Vec<String> = items.iter().map(|i| format!("<{i}>")).collect();
    join_or(&quoted)
}

fn join_or(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

pub(crate) fn ellipsize(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let cut: String = s.chars().take(max).collect();
        format!("{cut}...")
    }
}

/// The index of the name in `allowed` that `name` is most likely a misspelling of.
fn near_miss(allowed: &[&str], name: &str) -> Option<usize> {
    (0..allowed.len())
        .min_by_key(|&i| edit_distance(allowed[i], name))
        .filter(|&i| {
            // Two-letter names are all near each other (`to`, `at`): no guess there.
            name.chars().count() >= 3
                && allowed[i].len() >= 3
                && edit_distance(allowed[i], name) <= 2
        })
}

/// Levenshtein distance in characters: how near a misspelt name is to a known one.
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
