//! The precedence graph, with its start and goal nodes, as DOT, GraphML and Mermaid.
//!
//! Written by hand: each is a few lines of text, and no crate gives the control we need
//! over node ids (the operation ids, so networkx users can look them up) and labels.

use flexteam_model::Task;
use std::fmt::Write as _;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Dot,
    Graphml,
    Mermaid,
}

struct Graph<'t> {
    task: &'t Task,
    start: String,
    goal: String,
    /// Edges between operation indices, duplicates and unknown ends dropped.
    edges: Vec<(usize, usize)>,
    sources: Vec<usize>,
    sinks: Vec<usize>,
}

impl<'t> Graph<'t> {
    fn new(task: &'t Task) -> Self {
        let g = flexteam_model::graph::Precedence::new(task);
        let edges = (0..g.len())
            .flat_map(|a| g.succ[a].iter().map(move |&b| (a, b)))
            .collect();
        let sources = (0..g.len()).filter(|&i| g.pred[i].is_empty()).collect();
        let sinks = (0..g.len()).filter(|&i| g.succ[i].is_empty()).collect();
        let free = |base: &str| {
            let mut id = base.to_string();
            while task.operations.iter().any(|o| o.id == id) {
                id.push('_');
            }
            id
        };
        Graph {
            task,
            start: free("start"),
            goal: free("goal"),
            edges,
            sources,
            sinks,
        }
    }

    fn label(&self, i: usize) -> String {
        let op = &self.task.operations[i];
        let params: Vec<String> = op
            .params
            .iter()
            .map(|p| format!("{}={}", p.name, p.value))
            .collect();
        format!("{}\n{} {}", op.id, op.template, params.join(" "))
    }

    /// Every edge including those from start and to goal, as node names.
    fn all_edges(&self) -> Vec<(&str, &str)> {
        let ops = &self.task.operations;
        let mut out: Vec<(&str, &str)> = self
            .sources
            .iter()
            .map(|&i| (self.start.as_str(), ops[i].id.as_str()))
            .collect();
        out.extend(
            self.edges
                .iter()
                .map(|&(a, b)| (ops[a].id.as_str(), ops[b].id.as_str())),
        );
        out.extend(
            self.sinks
                .iter()
                .map(|&i| (ops[i].id.as_str(), self.goal.as_str())),
        );
        if ops.is_empty() {
            out.push((self.start.as_str(), self.goal.as_str()));
        }
        out
    }
}

pub fn export(task: &Task, format: Format) -> String {
    let g = Graph::new(task);
    match format {
        Format::Dot => dot(&g),
        Format::Graphml => graphml(&g),
        Format::Mermaid => mermaid(&g),
    }
}

fn dot_quote(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn dot(g: &Graph) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "digraph {} {{", dot_quote(&g.task.name));
    let _ = writeln!(s, "  rankdir=LR;");
    let _ = writeln!(
        s,
        "  node [shape=box, style=rounded, fontname=\"Helvetica\"];"
    );
    let _ = writeln!(
        s,
        "  {} [label=\"start\", shape=circle];",
        dot_quote(&g.start)
    );
    let _ = writeln!(
        s,
        "  {} [label=\"goal\", shape=doublecircle];",
        dot_quote(&g.goal)
    );
    for (i, op) in g.task.operations.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {} [label={}];",
            dot_quote(&op.id),
            dot_quote(&g.label(i))
        );
    }
    for (a, b) in g.all_edges() {
        let _ = writeln!(s, "  {} -> {};", dot_quote(a), dot_quote(b));
    }
    let _ = writeln!(s, "}}");
    s
}

fn graphml(g: &Graph) -> String {
    let esc = flexteam_model::write::escape;
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>");
    let _ = writeln!(
        s,
        "<graphml xmlns=\"http://graphml.graphdrawing.org/xmlns\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:schemaLocation=\"http://graphml.graphdrawing.org/xmlns http://graphml.graphdrawing.org/xmlns/1.0/graphml.xsd\">"
    );
    for key in ["kind", "label", "template", "object"] {
        let _ = writeln!(
            s,
            "  <key id=\"{key}\" for=\"node\" attr.name=\"{key}\" attr.type=\"string\"/>"
        );
    }
    let _ = writeln!(
        s,
        "  <graph id=\"{}\" edgedefault=\"directed\">",
        esc(&g.task.name)
    );
    let node = |s: &mut String, id: &str, kind: &str, label: &str, template: &str, object: &str| {
        let _ = writeln!(s, "    <node id=\"{}\">", esc(id));
        let _ = writeln!(s, "      <data key=\"kind\">{kind}</data>");
        let _ = writeln!(s, "      <data key=\"label\">{}</data>", esc(label));
        if !template.is_empty() {
            let _ = writeln!(s, "      <data key=\"template\">{}</data>", esc(template));
        }
        if !object.is_empty() {
            let _ = writeln!(s, "      <data key=\"object\">{}</data>", esc(object));
        }
        let _ = writeln!(s, "    </node>");
    };
    node(&mut s, &g.start, "start", "start", "", "");
    node(&mut s, &g.goal, "goal", "goal", "", "");
    for (i, op) in g.task.operations.iter().enumerate() {
        node(
            &mut s,
            &op.id,
            "operation",
            &g.label(i),
            &op.template,
            op.param("object").unwrap_or_default(),
        );
    }
    for (k, (a, b)) in g.all_edges().into_iter().enumerate() {
        let _ = writeln!(
            s,
            "    <edge id=\"e{k}\" source=\"{}\" target=\"{}\"/>",
            esc(a),
            esc(b)
        );
    }
    let _ = writeln!(s, "  </graph>");
    let _ = writeln!(s, "</graphml>");
    s
}

fn mermaid(g: &Graph) -> String {
    // Mermaid ids must be plain words, so nodes get index ids and the operation id as label.
    let text = |t: &str| t.replace('"', "#quot;").replace('\n', "<br/>");
    let mut s = String::from("flowchart LR\n");
    let _ = writeln!(s, "  start((start))");
    let _ = writeln!(s, "  goal(((goal)))");
    let mut id_of = std::collections::HashMap::new();
    id_of.insert(g.start.as_str(), "start".to_string());
    id_of.insert(g.goal.as_str(), "goal".to_string());
    for (i, op) in g.task.operations.iter().enumerate() {
        id_of
            .entry(op.id.as_str())
            .or_insert_with(|| format!("op{i}"));
        let _ = writeln!(s, "  op{i}[\"{}\"]", text(&g.label(i)));
    }
    for (a, b) in g.all_edges() {
        let _ = writeln!(s, "  {} --> {}", id_of[a], id_of[b]);
    }
    s
}
