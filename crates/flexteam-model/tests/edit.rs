//! Structured edits on XML text: what each edit writes where, what it refuses, and what it leaves alone.
//!
//! The snapshots show each edit as a line diff of the text (`-` removed, `+` added, two
//! lines of context), so that a change to any byte outside the edit shows up in review.

use flexteam_model::edit::{Edit, IdKind, apply, fresh_id};
use flexteam_model::{Code, Error, Registry, Task, check_source, read};

const MODEL: &str = r##"<?xml version="1.0" encoding="UTF-8"?>
<!-- A comment before the task. -->
<task name="edits" format="1">
  <description>Move a box and stamp it.</description>
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <!-- The input place. -->
    <position id="a" x="0.30" y="0.00"/>
    <position id="b" x="0.50" y="0.00"/>   <!-- the station -->
  </workcell>
  <object-types>
    <object-type id="box" color="#ff0000" size="0.05"/>
  </object-types>
  <objects>
    <object id="o" type="box" at="a"/>
    <object id="q" type="box" at="b"/>
  </objects>
  <operations>
    <!-- Attribute order is the author's: template before id. -->
    <operation template="pick-and-place" id="move" to="b" object="o" from="a"/>
    <operation id="stamp" template="stamp" object="o" at="b" robot-duration-s="2"/>
  </operations>
  <precedence>
    <edge from="move" to="stamp"/>
  </precedence>
</task>
<!-- A comment after the task. -->
"##;

fn registry() -> Registry {
    Registry::default()
}

fn applied(src: &str, edits: &[Edit]) -> String {
    match apply(src, edits, &registry()) {
        Ok(out) => out,
        Err(e) => panic!("refused: {e}"),
    }
}

fn refused(src: &str, edits: &[Edit]) -> String {
    match apply(src, edits, &registry()) {
        Ok(out) => panic!("applied, but should have been refused:\n{out}"),
        Err(Error::Edit { message }) => message,
        Err(e) => panic!("refused with the wrong error: {e}"),
    }
}

/// A line diff with two lines of context around each change (longest common subsequence).
fn diff(before: &str, after: &str) -> String {
    let a: Vec<&str> = before.split_inclusive('\n').collect();
    let b: Vec<&str> = after.split_inclusive('\n').collect();
    let mut lcs = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for i in (0..a.len()).rev() {
        for j in (0..b.len()).rev() {
            lcs[i][j] = if a[i] == b[j] {
                lcs[i + 1][j + 1] + 1
            } else {
                lcs[i + 1][j].max(lcs[i][j + 1])
            };
        }
    }
    let mut lines: Vec<(char, &str)> = Vec::new();
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if i < a.len() && j < b.len() && a[i] == b[j] {
            lines.push((' ', a[i]));
            i += 1;
            j += 1;
        } else if i < a.len() && (j == b.len() || lcs[i + 1][j] >= lcs[i][j + 1]) {
            lines.push(('-', a[i]));
            i += 1;
        } else {
            lines.push(('+', b[j]));
            j += 1;
        }
    }
    let near = |k: usize| {
        lines[k.saturating_sub(2)..(k + 3).min(lines.len())]
            .iter()
            .any(|(c, _)| *c != ' ')
    };
    let mut out = String::new();
    let mut gap = false;
    for (k, (c, line)) in lines.iter().enumerate() {
        if near(k) {
            if gap {
                out.push_str("...\n");
                gap = false;
            }
            // Line endings are part of what must survive: show a `\r` rather than lose it.
            let shown = line.trim_end_matches('\n').replace('\r', "\\r");
            out.push_str(&format!("{c} {shown}\n"));
        } else {
            gap = true;
        }
    }
    out
}

/// The edits as the studio sends them, then what they did to the text.
fn case(src: &str, edits: &[Edit]) -> String {
    let out = applied(src, edits);
    let json = serde_json::to_string(edits).unwrap_or_default();
    format!("{json}\n\n{}", diff(src, &out))
}

fn id(s: &str) -> String {
    s.to_string()
}

fn pairs(p: &[(&str, &str)]) -> Vec<(String, String)> {
    p.iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

fn set_op(op: &str, params: &[(&str, &str)]) -> Edit {
    Edit::SetOperation {
        id: id(op),
        params: pairs(params),
        robot_duration_s: None,
        human_duration_s: None,
        capability: None,
    }
}

fn examples() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .expect("examples/")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("example is UTF-8");
            (
                p.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned(),
                text,
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn workcell_edits_go_after_their_siblings() {
    insta::assert_snapshot!(case(
        MODEL,
        &[
            Edit::AddPosition {
                id: id("c"),
                x: 0.5,
                y: 0.2,
                z: Some(0.1)
            },
            Edit::MovePosition {
                id: id("a"),
                x: 0.25,
                y: -0.125
            },
            Edit::SetRobot {
                id: id("robot-1"),
                x: 0.0,
                y: 0.5,
                reach: None
            },
            Edit::SetRobot {
                id: id("robot-2"),
                x: 1.0,
                y: 0.0,
                reach: Some(0.7)
            },
        ]
    ));
}

#[test]
fn removing_takes_whole_lines_and_trailing_comments() {
    insta::assert_snapshot!(case(
        MODEL,
        &[
            Edit::RemovePosition { id: id("b") },
            Edit::RemoveObject { id: id("q") },
            Edit::RemoveOperation { id: id("stamp") },
        ]
    ));
}

#[test]
fn task_name_and_description() {
    insta::assert_snapshot!(case(
        MODEL,
        &[Edit::SetTask {
            name: Some(id("boxes & <stamps>")),
            description: Some(id("New \"text\""))
        }]
    ));
    let removed = applied(
        MODEL,
        &[Edit::SetTask {
            name: None,
            description: Some(String::new()),
        }],
    );
    assert!(!removed.contains("<description>"));
    let back = applied(
        &removed,
        &[Edit::SetTask {
            name: None,
            description: Some(id("Again.")),
        }],
    );
    insta::assert_snapshot!(diff(MODEL, &back));
}

#[test]
fn types_and_objects() {
    insta::assert_snapshot!(case(
        MODEL,
        &[
            Edit::AddObjectType {
                id: id("lid"),
                color: id("#F0F0F0"),
                size: 0.04
            },
            Edit::SetObjectType {
                id: id("box"),
                color: Some(id("#00ff00")),
                size: None
            },
            Edit::AddObject {
                id: id("l"),
                object_type: id("lid"),
                at: id("b")
            },
            Edit::SetObject {
                id: id("q"),
                object_type: Some(id("lid")),
                at: None
            },
            Edit::RemoveObjectType { id: id("lid") },
        ]
    ));
}

#[test]
fn an_object_moved_onto_a_stack_lands_on_top() {
    // `o` is written before `q`; moved to `b`, it would lie under `q` if its line stayed.
    let out = applied(
        MODEL,
        &[Edit::SetObject {
            id: id("o"),
            object_type: None,
            at: Some(id("b")),
        }],
    );
    insta::assert_snapshot!(diff(MODEL, &out));
    let task = read::read(&out, &registry()).task.expect("a task");
    let at_b: Vec<&str> = task
        .objects
        .iter()
        .filter(|o| o.at == "b")
        .map(|o| o.id.as_str())
        .collect();
    assert_eq!(at_b, ["q", "o"]);
    // Moving `q` to `a`, where only `o` (written earlier) lies, keeps its line.
    let out = applied(
        MODEL,
        &[Edit::SetObject {
            id: id("q"),
            object_type: None,
            at: Some(id("a")),
        }],
    );
    assert_eq!(
        out,
        MODEL.replace(r#"id="q" type="box" at="b""#, r#"id="q" type="box" at="a""#)
    );
}

#[test]
fn operations_and_their_attributes() {
    insta::assert_snapshot!(case(
        MODEL,
        &[
            Edit::AddOperation {
                id: id("back"),
                template: id("pick-and-place"),
                params: pairs(&[("object", "o"), ("from", "b"), ("to", ""),]),
            },
            Edit::SetOperation {
                id: id("stamp"),
                params: pairs(&[("at", "a")]),
                robot_duration_s: Some(String::new()),
                human_duration_s: Some(id("4.5")),
                capability: Some(id("robot-preferred")),
            },
            set_op("back", &[("to", "a")]),
            set_op("move", &[("from", "")]),
            Edit::AddEdge {
                from: id("stamp"),
                to: id("back")
            },
            Edit::RemoveEdge {
                from: id("move"),
                to: id("stamp")
            },
        ]
    ));
}

#[test]
fn removing_an_operation_removes_its_edges() {
    let out = applied(MODEL, &[Edit::RemoveOperation { id: id("move") }]);
    let task = read::read(&out, &registry()).task.expect("a task");
    assert!(task.edges.is_empty());
    assert!(out.contains("<precedence>\n  </precedence>"));
}

const SPARSE: &str = "<task name=\"sparse\" format=\"1\">\r\n\t<workcell>\r\n\t</workcell>\r\n\t<objects/>\r\n\t<operations>\r\n\t</operations>\r\n</task>\r\n";

#[test]
fn missing_sections_are_created_in_the_files_style() {
    // Tabs and CRLF; no <object-types>, an empty <objects/>, no <precedence>.
    let out = case(
        SPARSE,
        &[
            Edit::AddPosition {
                id: id("p"),
                x: 0.3,
                y: 0.0,
                z: None,
            },
            Edit::SetRobot {
                id: id("r"),
                x: 0.0,
                y: 0.0,
                reach: Some(0.85),
            },
            Edit::AddObjectType {
                id: id("t"),
                color: id("#123456"),
                size: 0.05,
            },
            Edit::AddObject {
                id: id("o"),
                object_type: id("t"),
                at: id("p"),
            },
            Edit::AddOperation {
                id: id("x"),
                template: id("stamp"),
                params: pairs(&[("object", "o"), ("at", "p")]),
            },
            Edit::AddOperation {
                id: id("y"),
                template: id("stamp"),
                params: vec![],
            },
            Edit::AddEdge {
                from: id("x"),
                to: id("y"),
            },
            Edit::SetTask {
                name: None,
                description: Some(id("Sparse.")),
            },
        ],
    );
    insta::assert_snapshot!(out);
}

#[test]
fn a_robot_goes_before_the_positions_and_a_position_after_the_robots() {
    let src = "<task name=\"w\" format=\"1\">\n  <workcell>\n    <position id=\"p\" x=\"0.3\" y=\"0.0\"/>\n  </workcell>\n  <object-types/>\n  <objects/>\n  <operations/>\n</task>\n";
    let out = applied(
        src,
        &[Edit::SetRobot {
            id: id("r"),
            x: 0.0,
            y: 0.0,
            reach: None,
        }],
    );
    assert!(
        out.contains(
            "  <workcell>\n    <robot id=\"r\" x=\"0.0\" y=\"0.0\"/>\n    <position id=\"p\""
        ),
        "{out}"
    );
    let src = src.replace(
        "    <position id=\"p\" x=\"0.3\" y=\"0.0\"/>\n",
        "    <robot id=\"r\" x=\"0.0\" y=\"0.0\"/>\n",
    );
    let out = applied(
        &src,
        &[Edit::AddPosition {
            id: id("p"),
            x: 0.3,
            y: 0.0,
            z: None,
        }],
    );
    assert!(out.contains("<robot id=\"r\" x=\"0.0\" y=\"0.0\"/>\n    <position id=\"p\" x=\"0.3\" y=\"0.0\"/>\n  </workcell>"), "{out}");
}

#[test]
fn a_self_closing_task_and_elements_sharing_a_line() {
    // Every section missing (the reader reports that) and everything on one line.
    let src = r#"<task name="t" format="1"><workcell><position id="a" x="0.1" y="0.0"/><position id="b" x="0.2" y="0.0"/></workcell></task>"#;
    let out = applied(src, &[Edit::RemovePosition { id: id("a") }]);
    assert_eq!(
        out,
        r#"<task name="t" format="1"><workcell><position id="b" x="0.2" y="0.0"/></workcell></task>"#
    );
    let out = applied(
        src,
        &[Edit::AddObjectType {
            id: id("t"),
            color: id("#000000"),
            size: 0.1,
        }],
    );
    insta::assert_snapshot!(out);
    assert!(
        read::read(&out, &registry())
            .task
            .is_some_and(|t| t.object_types.len() == 1)
    );
    let out = applied(
        r#"<task name="t" format="1"/>"#,
        &[Edit::AddPosition {
            id: id("a"),
            x: 0.0,
            y: 0.0,
            z: None,
        }],
    );
    assert_eq!(
        out,
        "<task name=\"t\" format=\"1\">\n  <workcell>\n    <position id=\"a\" x=\"0.0\" y=\"0.0\"/>\n  </workcell>\n</task>"
    );
}

#[test]
fn stale_conditions_are_regenerated_and_overrides_kept() {
    let src = examples()
        .into_iter()
        .find(|(n, _)| n == "stamping.conditions.xml")
        .map(|(_, t)| t)
        .expect("the example");
    // Station 1 is taken by part 3 now; its conditions, and those of part 1's moves, change.
    let out = applied(
        &src,
        &[
            set_op("load-3", &[("to", "station-2")]),
            set_op("stamp-3", &[("at", "station-2")]),
            set_op("unload-3", &[("from", "station-2")]),
            Edit::RemoveEdge {
                from: id("unload-1"),
                to: id("load-3"),
            },
            Edit::AddEdge {
                from: id("unload-2"),
                to: id("load-3"),
            },
        ],
    );
    insta::assert_snapshot!(diff(&src, &out));
    let report = check_source(&out, &registry());
    assert!(report.is_valid(), "{:#?}", report.diagnostics);
    // An overridden block is the author's: edits never rewrite it.
    let overridden = src.replacen("      <pre>\n", "      <pre override=\"true\">\n", 1);
    let out = applied(&overridden, &[set_op("load-1", &[("to", "station-2")])]);
    assert!(out.contains("<pre override=\"true\">\n        <object-at position=\"in-1\" type=\"part\"/>\n        <empty position=\"station-1\"/>"), "{out}");
}

#[test]
fn blocks_of_a_model_too_broken_to_generate_are_left_alone() {
    let src = examples()
        .into_iter()
        .find(|(n, _)| n == "palletizing.conditions.xml")
        .map(|(_, t)| t)
        .expect("the example");
    let cyclic = applied(
        &src,
        &[Edit::AddEdge {
            from: id("lid-1"),
            to: id("bottle-1"),
        }],
    );
    assert_eq!(
        cyclic,
        src.replace(
            "<edge from=\"bottle-4\" to=\"lid-4\"/>",
            "<edge from=\"bottle-4\" to=\"lid-4\"/>\n    <edge from=\"lid-1\" to=\"bottle-1\"/>"
        )
    );
    let moved = applied(&cyclic, &[set_op("lid-1", &[("to", "pallet-2")])]);
    assert_eq!(
        moved,
        cyclic.replacen(
            "from=\"lid-in-1\" to=\"pallet-1\"",
            "from=\"lid-in-1\" to=\"pallet-2\"",
            1
        )
    );
    // Once the cycle is gone, the next edit brings the stale blocks up to date.
    let fixed = applied(
        &moved,
        &[Edit::RemoveEdge {
            from: id("lid-1"),
            to: id("bottle-1"),
        }],
    );
    let report = check_source(&fixed, &registry());
    assert!(
        !report
            .diagnostics
            .iter()
            .any(|d| d.code == Code::ConditionsDiffer),
        "{:#?}",
        report.diagnostics
    );
}

#[test]
fn no_edits_give_the_text_back() {
    for (name, text) in examples() {
        assert_eq!(applied(&text, &[]), text, "{name}");
    }
    assert_eq!(applied(SPARSE, &[]), SPARSE);
}

#[test]
fn refusals_say_what_is_wrong() {
    let cases: Vec<(Edit, &str)> = vec![
        (
            Edit::RemovePosition { id: id("z") },
            "there is no position `z`",
        ),
        (
            Edit::MovePosition {
                id: id("z"),
                x: 0.0,
                y: 0.0,
            },
            "there is no position `z`",
        ),
        (
            Edit::AddPosition {
                id: id("a"),
                x: 0.0,
                y: 0.0,
                z: None,
            },
            "there is already a position `a`",
        ),
        (
            Edit::AddPosition {
                id: id(" c"),
                x: 0.0,
                y: 0.0,
                z: None,
            },
            "ids are not blank",
        ),
        (
            Edit::AddPosition {
                id: id("c"),
                x: f64::NAN,
                y: 0.0,
                z: None,
            },
            "`x` must be a finite number",
        ),
        (
            Edit::SetRobot {
                id: id("robot-1"),
                x: 0.0,
                y: 0.0,
                reach: Some(0.0),
            },
            "`reach` must be a positive number",
        ),
        (
            Edit::AddObjectType {
                id: id("t"),
                color: id("red"),
                size: 0.05,
            },
            "`color` must be a colour like #c83232, not `red`",
        ),
        (
            Edit::AddObjectType {
                id: id("box"),
                color: id("#000000"),
                size: 0.05,
            },
            "there is already an object type `box`",
        ),
        (
            Edit::SetObjectType {
                id: id("t"),
                color: None,
                size: None,
            },
            "there is no object type `t`",
        ),
        (
            Edit::SetObjectType {
                id: id("box"),
                color: None,
                size: Some(-1.0),
            },
            "`size` must be a positive number",
        ),
        (
            Edit::AddObject {
                id: id("n"),
                object_type: id("bx"),
                at: id("a"),
            },
            "there is no object type `bx`",
        ),
        (
            Edit::AddObject {
                id: id("n"),
                object_type: id("box"),
                at: id("zz"),
            },
            "there is no position `zz`",
        ),
        (
            Edit::AddObject {
                id: id("o"),
                object_type: id("box"),
                at: id("a"),
            },
            "there is already an object `o`",
        ),
        (
            Edit::SetObject {
                id: id("n"),
                object_type: None,
                at: None,
            },
            "there is no object `n`",
        ),
        (Edit::RemoveObject { id: id("n") }, "there is no object `n`"),
        (
            Edit::AddOperation {
                id: id("x"),
                template: id("screw"),
                params: vec![],
            },
            "there is no template `screw`; the templates are `pick-and-place`, `stamp`",
        ),
        (
            Edit::AddOperation {
                id: id("move"),
                template: id("stamp"),
                params: vec![],
            },
            "there is already an operation `move`",
        ),
        (
            Edit::AddOperation {
                id: id("x"),
                template: id("stamp"),
                params: pairs(&[("form", "a")]),
            },
            "stamp has no parameter `form`; its parameters are `object`, `at`",
        ),
        (
            Edit::AddOperation {
                id: id("x"),
                template: id("stamp"),
                params: pairs(&[("object", "nope")]),
            },
            "there is no object `nope`",
        ),
        (
            Edit::AddOperation {
                id: id("x"),
                template: id("stamp"),
                params: pairs(&[("at", "a"), ("at", "b")]),
            },
            "the parameter `at` is given twice",
        ),
        (set_op("nope", &[]), "there is no operation `nope`"),
        (
            set_op("move", &[("to", "nowhere")]),
            "there is no position `nowhere`",
        ),
        (
            Edit::SetOperation {
                id: id("move"),
                params: vec![],
                robot_duration_s: Some(id("soon")),
                human_duration_s: None,
                capability: None,
            },
            "`robot-duration-s` must be zero or a positive number of seconds, not `soon`",
        ),
        (
            Edit::SetOperation {
                id: id("move"),
                params: vec![],
                robot_duration_s: None,
                human_duration_s: None,
                capability: Some(id("11")),
            },
            "`capability` must be robot-preferred",
        ),
        (
            Edit::RemoveOperation { id: id("nope") },
            "there is no operation `nope`",
        ),
        (
            Edit::AddEdge {
                from: id("move"),
                to: id("nope"),
            },
            "there is no operation `nope`",
        ),
        (
            Edit::AddEdge {
                from: id("move"),
                to: id("move"),
            },
            "`move` cannot come before itself",
        ),
        (
            Edit::AddEdge {
                from: id("move"),
                to: id("stamp"),
            },
            "there is already an edge from `move` to `stamp`",
        ),
        (
            Edit::RemoveEdge {
                from: id("stamp"),
                to: id("move"),
            },
            "there is no edge from `stamp` to `move`",
        ),
        (
            Edit::SetTask {
                name: Some(id("  ")),
                description: None,
            },
            "a task needs a name",
        ),
    ];
    for (edit, expected) in cases {
        let message = refused(MODEL, std::slice::from_ref(&edit));
        assert!(message.contains(expected), "{edit:?}: {message}");
    }
    // In a sequence, the message says which edit; nothing is applied.
    let message = refused(
        MODEL,
        &[
            Edit::RemoveObject { id: id("q") },
            Edit::RemoveObject { id: id("q") },
        ],
    );
    assert_eq!(
        message,
        "edit 2 of 2 (remove_object): there is no object `q`"
    );
    assert_eq!(
        refused("<notatask/>", &[]),
        "the text is not a task model: the file's root element is <notatask>, not <task>"
    );
    assert!(
        refused("<task", &[])
            .starts_with("the text is not a task model: the file is not well-formed XML")
    );
}

#[test]
fn broken_models_can_be_edited() {
    // An unknown template and a reference to a missing object: the studio must still edit it.
    let broken = MODEL
        .replace("template=\"stamp\"", "template=\"stomp\"")
        .replace("object=\"o\" from", "object=\"gone\" from");
    assert!(!check_source(&broken, &registry()).is_valid());
    let out = applied(
        &broken,
        &[
            set_op("stamp", &[("force", "high")]),
            set_op("move", &[("object", "o")]),
        ],
    );
    assert!(
        out.contains(
            "template=\"stomp\" object=\"o\" at=\"b\" robot-duration-s=\"2\" force=\"high\"/>"
        ),
        "{out}"
    );
    assert!(out.contains("to=\"b\" object=\"o\" from=\"a\"/>"), "{out}");
    let message = refused(&broken, &[set_op("stamp", &[("id", "x")])]);
    assert_eq!(message, "`id` cannot be the name of a parameter");
}

#[test]
fn values_are_escaped_and_read_back() {
    let out = applied(
        MODEL,
        &[Edit::AddPosition {
            id: id("a\"<&>'\tb"),
            x: 1e-7,
            y: -0.0,
            z: None,
        }],
    );
    let task = read::read(&out, &registry()).task.expect("a task");
    let p = task
        .position("a\"<&>'\tb")
        .expect("the position reads back");
    assert_eq!((p.x, p.y), (1e-7, -0.0));
}

#[test]
fn edits_travel_as_json() {
    let edits = vec![
        Edit::AddObject {
            id: id("o2"),
            object_type: id("box"),
            at: id("a"),
        },
        Edit::SetOperation {
            id: id("move"),
            params: pairs(&[("to", "a")]),
            robot_duration_s: None,
            human_duration_s: Some(String::new()),
            capability: None,
        },
        Edit::SetTask {
            name: None,
            description: None,
        },
    ];
    let json = serde_json::to_string(&edits).unwrap_or_default();
    assert_eq!(
        json,
        r#"[{"kind":"add_object","id":"o2","type":"box","at":"a"},{"kind":"set_operation","id":"move","params":[["to","a"]],"robot_duration_s":null,"human_duration_s":"","capability":null},{"kind":"set_task","name":null,"description":null}]"#
    );
    let back: Vec<Edit> = serde_json::from_str(&json).unwrap_or_default();
    assert_eq!(back, edits);
    // What a browser leaves out: missing options are `None`, missing parameters none.
    let short: Edit = serde_json::from_str(r#"{"kind":"set_operation","id":"move"}"#).unwrap_or(
        Edit::RemoveEdge {
            from: id("-"),
            to: id("-"),
        },
    );
    assert_eq!(short, set_op("move", &[]));
    assert_eq!(
        serde_json::to_string(&IdKind::ObjectType).unwrap_or_default(),
        r#""object_type""#
    );
}

#[test]
fn fresh_ids_take_the_smallest_free_number() {
    let task = read::read(MODEL, &registry()).task.expect("a task");
    assert_eq!(fresh_id(&task, IdKind::Position, "pos"), "pos-1");
    let out = applied(
        MODEL,
        &[
            Edit::AddPosition {
                id: id("pos-1"),
                x: 0.0,
                y: 0.0,
                z: None,
            },
            Edit::AddPosition {
                id: id("pos-3"),
                x: 0.0,
                y: 1.0,
                z: None,
            },
        ],
    );
    let task = read::read(&out, &registry()).task.expect("a task");
    assert_eq!(fresh_id(&task, IdKind::Position, "pos-"), "pos-2");
    assert_eq!(
        fresh_id(&task, IdKind::Operation, "pos"),
        "pos-1",
        "ids are unique per kind"
    );
    assert_eq!(fresh_id(&task, IdKind::Robot, "robot"), "robot-2");
    assert_eq!(fresh_id(&task, IdKind::ObjectType, ""), "object-type-1");
}

mod random {
    //! Random edit sequences on the examples, against a model-level oracle: each edit either
    //! is refused by both, or gives text that reads back as exactly the model the oracle
    //! predicts, with no reading problem and no stale generated condition.

    use super::*;
    use flexteam_model::model::{
        Capability, ConditionBlock, Edge, Object, ObjectType, Operation, Param, Position, Rgb,
        Robot,
    };
    use flexteam_model::template::ParamKind;
    use proptest::prelude::*;

    /// One edit drawn as numbers; [`Pools`] turns it into ids and values of the model at hand.
    type Raw = (u8, usize, usize, usize, usize, usize, bool, usize);

    struct Pools {
        robots: Vec<String>,
        positions: Vec<String>,
        types: Vec<String>,
        objects: Vec<String>,
        ops: Vec<String>,
        /// The template of each of `ops`.
        templates: Vec<String>,
        edges: Vec<(String, String)>,
    }

    const NUMBERS: [f64; 5] = [-0.5, 0.0, 0.35, 0.125, 1.25];
    const COLORS: [&str; 3] = ["#aabbcc", "#ABCDEF", "red"];
    const SIZES: [f64; 3] = [0.05, -1.0, 0.1];
    const REACHES: [f64; 3] = [0.85, 0.0, 1.5];
    const NAMES: [&str; 3] = ["renamed", " ", "a & b"];
    const DURATIONS: [Option<&str>; 4] = [None, Some(""), Some("2.5"), Some("soon")];
    const CAPABILITIES: [Option<&str>; 5] = [
        None,
        Some(""),
        Some("human-preferred"),
        Some("3"),
        Some("12"),
    ];

    impl Pools {
        fn of(task: &Task) -> Pools {
            let with = |mut v: Vec<String>, extra: &str| {
                v.push(extra.to_string());
                v
            };
            Pools {
                robots: with(
                    task.robots.iter().map(|r| r.id.clone()).collect(),
                    "robot-9",
                ),
                positions: with(
                    task.positions.iter().map(|p| p.id.clone()).collect(),
                    "new-pos",
                ),
                types: with(
                    task.object_types.iter().map(|t| t.id.clone()).collect(),
                    "new-type",
                ),
                objects: with(
                    task.objects.iter().map(|o| o.id.clone()).collect(),
                    "new-obj",
                ),
                ops: with(
                    task.operations.iter().map(|o| o.id.clone()).collect(),
                    "new-op",
                ),
                templates: with(
                    task.operations.iter().map(|o| o.template.clone()).collect(),
                    "stamp",
                ),
                edges: task
                    .edges
                    .iter()
                    .map(|e| (e.from.clone(), e.to.clone()))
                    .collect(),
            }
        }

        /// Parameters of the template named by the bits of `mask` (and an unknown one when
        /// bit 3 is set), mostly with values of the right kind.
        fn params(&self, template: &str, mask: usize, pick: usize) -> Vec<(String, String)> {
            let mut names: Vec<&str> = registry()
                .get(template)
                .map(|t| t.params().iter().map(|p| p.name).collect())
                .unwrap_or_default();
            names.truncate(3);
            names.resize(3, "object");
            names.push("bogus");
            names
                .iter()
                .enumerate()
                .filter(|(i, _)| mask >> i & 1 == 1)
                .map(|(i, n)| {
                    let pool = if *n == "object" {
                        &self.objects
                    } else {
                        &self.positions
                    };
                    let value = match (pick + i) % 6 {
                        0 => String::new(),
                        1 => "nowhere".to_string(),
                        v => pool[(pick * 3 + v) % pool.len()].clone(),
                    };
                    (n.to_string(), value)
                })
                .collect()
        }

        /// A new id half of the time, else one the model has.
        fn new_id(pool: &[String], n: usize) -> String {
            match n % 2 {
                0 => pool[pool.len() - 1].clone(),
                _ => pool[n / 2 % pool.len()].clone(),
            }
        }

        fn edit(&self, (kind, i, j, k, x, y, flag, s): Raw) -> Edit {
            let pick = |pool: &[String], n: usize| pool[n % pool.len()].clone();
            let (x, y) = (NUMBERS[x % 5], NUMBERS[y % 5]);
            let opt = |on: bool, v: String| on.then_some(v);
            match kind % 17 {
                16 => {
                    let what = [
                        IdKind::Robot,
                        IdKind::Position,
                        IdKind::ObjectType,
                        IdKind::Object,
                        IdKind::Operation,
                    ][j % 5];
                    let pool = match what {
                        IdKind::Robot => &self.robots,
                        IdKind::Position => &self.positions,
                        IdKind::ObjectType => &self.types,
                        IdKind::Object => &self.objects,
                        IdKind::Operation => &self.ops,
                    };
                    Edit::Rename {
                        what,
                        id: pick(pool, i),
                        to: [Self::new_id(pool, k), " x".to_string()]
                            [usize::from(flag && s % 8 == 0)]
                        .clone(),
                    }
                }
                0 => Edit::SetTask {
                    name: opt(flag, NAMES[s % 3].to_string()),
                    description: [None, Some(""), Some(" "), Some(" A new description. ")][k % 4]
                        .map(str::to_string),
                },
                1 => Edit::SetRobot {
                    id: pick(&self.robots, i),
                    x,
                    y,
                    reach: flag.then_some(REACHES[k % 3]),
                },
                2 => Edit::AddPosition {
                    id: Self::new_id(&self.positions, i),
                    x,
                    y,
                    z: flag.then_some(x),
                },
                3 => Edit::MovePosition {
                    id: pick(&self.positions, i),
                    x,
                    y,
                },
                4 => Edit::RemovePosition {
                    id: pick(&self.positions, i),
                },
                5 => Edit::AddObjectType {
                    id: Self::new_id(&self.types, i),
                    color: COLORS[k % 3].to_string(),
                    size: SIZES[s % 3],
                },
                6 => Edit::SetObjectType {
                    id: pick(&self.types, i),
                    color: opt(flag, COLORS[k % 3].to_string()),
                    size: (s % 2 == 0).then_some(SIZES[s / 2 % 3]),
                },
                7 => Edit::RemoveObjectType {
                    id: pick(&self.types, i),
                },
                8 => Edit::AddObject {
                    id: Self::new_id(&self.objects, i),
                    object_type: pick(&self.types, j),
                    at: pick(&self.positions, k),
                },
                9 => Edit::SetObject {
                    id: pick(&self.objects, i),
                    object_type: opt(flag, pick(&self.types, j)),
                    at: (k % 2 == 0).then(|| pick(&self.positions, k / 2)),
                },
                10 => Edit::RemoveObject {
                    id: pick(&self.objects, i),
                },
                11 => {
                    let template = ["pick-and-place", "stamp"][j % 2];
                    Edit::AddOperation {
                        id: Self::new_id(&self.ops, i),
                        template: template.to_string(),
                        params: self.params(template, s % 10, k),
                    }
                }
                12 => Edit::SetOperation {
                    id: pick(&self.ops, i),
                    params: self.params(&pick(&self.templates, i), s % 10, k),
                    robot_duration_s: DURATIONS[j % 4].map(str::to_string),
                    human_duration_s: DURATIONS[x.to_bits() as usize % 4].map(str::to_string),
                    capability: CAPABILITIES[s / 32 % 5].map(str::to_string),
                },
                13 => Edit::RemoveOperation {
                    id: pick(&self.ops, i),
                },
                14 => Edit::AddEdge {
                    from: pick(&self.ops, i),
                    to: pick(&self.ops, j),
                },
                _ => match (flag, self.edges.is_empty()) {
                    (true, false) => {
                        let (from, to) = self.edges[i % self.edges.len()].clone();
                        Edit::RemoveEdge { from, to }
                    }
                    _ => Edit::RemoveEdge {
                        from: pick(&self.ops, i),
                        to: pick(&self.ops, j),
                    },
                },
            }
        }
    }

    fn plain_id(id: &str) -> Option<()> {
        (!id.trim().is_empty() && id.trim() == id).then_some(())
    }

    fn finite(v: f64) -> Option<f64> {
        v.is_finite().then_some(v)
    }

    fn positive(v: f64) -> Option<f64> {
        (v.is_finite() && v > 0.0).then_some(v)
    }

    fn param_ok(
        task: &Task,
        registry: &Registry,
        template: &str,
        name: &str,
        value: &str,
    ) -> Option<()> {
        let spec = registry
            .get(template)?
            .params()
            .iter()
            .find(|p| p.name == name)?;
        let known = match spec.kind {
            ParamKind::Object => task.object(value).is_some(),
            ParamKind::Position => task.position(value).is_some(),
        };
        (value.is_empty() || known).then_some(())
    }

    fn distinct(params: &[(String, String)]) -> Option<()> {
        let mut names: Vec<&str> = params.iter().map(|(n, _)| n.as_str()).collect();
        names.sort();
        names.dedup();
        (names.len() == params.len()).then_some(())
    }

    /// What the edit means for the model; `None` when it must be refused.
    fn oracle(task: &Task, edit: &Edit, registry: &Registry) -> Option<Task> {
        let mut t = task.clone();
        match edit {
            Edit::SetTask { name, description } => {
                if let Some(n) = name {
                    (!n.trim().is_empty()).then_some(())?;
                    t.name = n.clone();
                }
                match description.as_deref() {
                    None => {}
                    Some(d) if d.trim().is_empty() => t.description = None,
                    Some(d) => t.description = Some(d.trim().to_string()),
                }
            }
            Edit::SetRobot { id, x, y, reach } => {
                let (x, y) = (finite(*x)?, finite(*y)?);
                let reach = match reach {
                    Some(r) => Some(positive(*r)?),
                    None => None,
                };
                match t.robots.iter_mut().find(|r| &r.id == id) {
                    Some(r) => (r.x, r.y, r.reach) = (x, y, reach),
                    None => {
                        plain_id(id)?;
                        t.robots.push(Robot {
                            id: id.clone(),
                            x,
                            y,
                            reach,
                            loc: Default::default(),
                        });
                    }
                }
            }
            Edit::AddPosition { id, x, y, z } => {
                plain_id(id)?;
                task.position(id).is_none().then_some(())?;
                let z = match z {
                    Some(z) => Some(finite(*z)?),
                    None => None,
                };
                t.positions.push(Position {
                    id: id.clone(),
                    x: finite(*x)?,
                    y: finite(*y)?,
                    z,
                    loc: Default::default(),
                });
            }
            Edit::MovePosition { id, x, y } => {
                let p = t.positions.iter_mut().find(|p| &p.id == id)?;
                (p.x, p.y) = (finite(*x)?, finite(*y)?);
            }
            Edit::RemovePosition { id } => {
                let i = t.positions.iter().position(|p| &p.id == id)?;
                t.positions.remove(i);
            }
            Edit::AddObjectType { id, color, size } => {
                plain_id(id)?;
                task.object_type(id).is_none().then_some(())?;
                t.object_types.push(ObjectType {
                    id: id.clone(),
                    color: Rgb::parse(color)?,
                    size: positive(*size)?,
                    loc: Default::default(),
                });
            }
            Edit::SetObjectType { id, color, size } => {
                let ty = t.object_types.iter_mut().find(|ty| &ty.id == id)?;
                if let Some(c) = color {
                    ty.color = Rgb::parse(c)?;
                }
                if let Some(s) = size {
                    ty.size = positive(*s)?;
                }
            }
            Edit::RemoveObjectType { id } => {
                let i = t.object_types.iter().position(|ty| &ty.id == id)?;
                t.object_types.remove(i);
            }
            Edit::AddObject {
                id,
                object_type,
                at,
            } => {
                plain_id(id)?;
                (task.object(id).is_none()
                    && task.object_type(object_type).is_some()
                    && task.position(at).is_some())
                .then_some(())?;
                t.objects.push(Object {
                    id: id.clone(),
                    object_type: object_type.clone(),
                    at: at.clone(),
                    loc: Default::default(),
                });
            }
            Edit::SetObject {
                id,
                object_type,
                at,
            } => {
                let i = t.objects.iter().position(|o| &o.id == id)?;
                if let Some(ty) = object_type {
                    task.object_type(ty)?;
                    t.objects[i].object_type = ty.clone();
                }
                if let Some(at) = at {
                    task.position(at)?;
                    let moved = &task.objects[i].at != at
                        && task.objects[i + 1..].iter().any(|o| &o.at == at);
                    t.objects[i].at = at.clone();
                    if moved {
                        let o = t.objects.remove(i);
                        t.objects.push(o);
                    }
                }
            }
            Edit::RemoveObject { id } => {
                let i = t.objects.iter().position(|o| &o.id == id)?;
                t.objects.remove(i);
            }
            Edit::AddOperation {
                id,
                template,
                params,
            } => {
                plain_id(id)?;
                task.operation(id).is_none().then_some(())?;
                distinct(params)?;
                for (n, v) in params {
                    param_ok(task, registry, template, n, v)?;
                }
                t.operations.push(Operation {
                    id: id.clone(),
                    template: template.clone(),
                    params: params
                        .iter()
                        .filter(|(_, v)| !v.is_empty())
                        .map(|(n, v)| Param {
                            name: n.clone(),
                            value: v.clone(),
                        })
                        .collect(),
                    robot_duration_s: None,
                    human_duration_s: None,
                    capability: None,
                    pre: None,
                    post: None,
                    loc: Default::default(),
                });
            }
            Edit::SetOperation {
                id,
                params,
                robot_duration_s,
                human_duration_s,
                capability,
            } => {
                let op = t.operations.iter_mut().find(|o| &o.id == id)?;
                distinct(params)?;
                for (n, v) in params {
                    param_ok(task, registry, &op.template, n, v)?;
                    match (op.params.iter().position(|p| &p.name == n), v.is_empty()) {
                        (Some(i), true) => {
                            op.params.remove(i);
                        }
                        (Some(i), false) => op.params[i].value = v.clone(),
                        (None, true) => {}
                        (None, false) => op.params.push(Param {
                            name: n.clone(),
                            value: v.clone(),
                        }),
                    }
                }
                for (slot, value) in [
                    (&mut op.robot_duration_s, robot_duration_s),
                    (&mut op.human_duration_s, human_duration_s),
                ] {
                    match value.as_deref() {
                        None => {}
                        Some("") => *slot = None,
                        Some(v) => {
                            *slot = Some(
                                v.parse::<f64>()
                                    .ok()
                                    .filter(|d| d.is_finite() && *d >= 0.0)?,
                            )
                        }
                    }
                }
                match capability.as_deref() {
                    None => {}
                    Some("") => op.capability = None,
                    Some(c) => op.capability = Some(Capability::parse(c)?),
                }
            }
            Edit::RemoveOperation { id } => {
                let i = t.operations.iter().position(|o| &o.id == id)?;
                t.operations.remove(i);
                t.edges.retain(|e| &e.from != id && &e.to != id);
            }
            Edit::AddEdge { from, to } => {
                (task.operation(from).is_some() && task.operation(to).is_some() && from != to)
                    .then_some(())?;
                (!task.edges.iter().any(|e| &e.from == from && &e.to == to)).then_some(())?;
                t.edges.push(Edge {
                    from: from.clone(),
                    to: to.clone(),
                    loc: Default::default(),
                });
            }
            Edit::RemoveEdge { from, to } => {
                task.edges
                    .iter()
                    .any(|e| &e.from == from && &e.to == to)
                    .then_some(())?;
                t.edges.retain(|e| !(&e.from == from && &e.to == to));
            }
            Edit::Rename { what, id, to } => {
                let ids = what.ids(task);
                let first = ids.iter().position(|i| i == id)?;
                if id == to {
                    return Some(t);
                }
                plain_id(to)?;
                (!ids.contains(&to.as_str())).then_some(())?;
                let unique = ids.iter().filter(|i| *i == id).count() == 1;
                let renamed = |v: &mut String| {
                    if unique && v == id {
                        *v = to.clone();
                    }
                };
                match what {
                    IdKind::Robot => t.robots[first].id = to.clone(),
                    IdKind::Position => {
                        t.positions[first].id = to.clone();
                        t.objects.iter_mut().for_each(|o| renamed(&mut o.at));
                    }
                    IdKind::ObjectType => {
                        t.object_types[first].id = to.clone();
                        t.objects
                            .iter_mut()
                            .for_each(|o| renamed(&mut o.object_type));
                    }
                    IdKind::Object => t.objects[first].id = to.clone(),
                    IdKind::Operation => {
                        t.operations[first].id = to.clone();
                        for e in &mut t.edges {
                            renamed(&mut e.from);
                            renamed(&mut e.to);
                        }
                    }
                }
                let wanted = match what {
                    IdKind::Position => ParamKind::Position,
                    IdKind::Object => ParamKind::Object,
                    _ => return Some(t),
                };
                for op in &mut t.operations {
                    let Some(template) = registry.get(&op.template) else {
                        continue;
                    };
                    for p in &mut op.params {
                        let kind = template
                            .params()
                            .iter()
                            .find(|s| s.name == p.name)
                            .map(|s| s.kind);
                        if kind == Some(wanted) {
                            renamed(&mut p.value);
                        }
                    }
                }
            }
        }
        Some(t)
    }

    /// The model with each condition block reduced to whether it is there and overridden:
    /// what blocks say is checked against the generated conditions instead.
    fn shape(mut task: Task) -> Task {
        for op in &mut task.operations {
            for b in [&mut op.pre, &mut op.post] {
                *b = b.as_ref().map(|b| ConditionBlock {
                    conditions: Vec::new(),
                    overridden: b.overridden,
                    loc: Default::default(),
                    condition_locs: Vec::new(),
                });
            }
        }
        task
    }

    fn sources() -> Vec<String> {
        let mut s: Vec<String> = examples().into_iter().map(|(_, t)| t).collect();
        s.push(MODEL.to_string());
        s.push(SPARSE.to_string());
        s
    }

    fn raw() -> impl Strategy<Value = Raw> {
        (
            0u8..17,
            0usize..64,
            0usize..64,
            0usize..64,
            0usize..8,
            0usize..8,
            any::<bool>(),
            0usize..160,
        )
    }

    proptest! {
        // No failure files: a failure found here becomes a named regression test instead.
        #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

        #[test]
        fn random_edits_do_what_they_say(which in 0usize..8, raws in proptest::collection::vec(raw(), 1..12)) {
            let registry = registry();
            let sources = sources();
            let src = &sources[which % sources.len()];
            let clean = read::read(src, &registry).diagnostics.iter().all(|d| d.code == Code::MissingParameter);
            let mut text = src.clone();
            let mut accepted = Vec::new();
            for raw in raws {
                let task = read::read(&text, &registry).task.expect("every step reads as a task");
                let edit = Pools::of(&task).edit(raw);
                let expected = oracle(&task, &edit, &registry);
                match (apply(&text, std::slice::from_ref(&edit), &registry), expected) {
                    (Ok(out), Some(expected)) => {
                        let back = read::read(&out, &registry);
                        // A missing parameter is the one reading problem an edit may make on purpose.
                        let problems: Vec<_> = back.diagnostics.iter().filter(|d| d.code != Code::MissingParameter).collect();
                        prop_assert!(!clean || problems.is_empty(), "{:?}\n{}\n{:#?}", edit, out, problems);
                        let got = back.task.expect("edited text reads as a task");
                        prop_assert_eq!(shape(got), shape(expected), "{:?}\n{}", edit, out);
                        let report = check_source(&out, &registry);
                        if report.generated.is_some() {
                            prop_assert!(!report.diagnostics.iter().any(|d| d.code == Code::ConditionsDiffer), "{:?}\n{}", edit, out);
                        }
                        accepted.push(edit);
                        text = out;
                    }
                    (Err(Error::Edit { .. }), None) => {}
                    (got, expected) => prop_assert!(false, "{:?}: applied {:?}, oracle {:?}", edit, got.map(|_| ()), expected.map(|_| ())),
                }
            }
            // One call with every accepted edit says the same as the edits one by one.
            let batch = apply(src, &accepted, &registry).expect("the accepted edits apply together");
            let model = |t: &str| read::read(t, &registry).task.map(shape);
            prop_assert_eq!(model(&batch), model(&text));
            if !src.contains("<pre") && !src.contains("<post") {
                prop_assert_eq!(batch, text);
            }
        }
    }
}

#[test]
fn awkward_but_well_formed_xml_is_edited_in_place() {
    // Single quotes, space around `=`, a `>` inside a value, a start tag over three lines,
    // CRLF line ends and no newline at the end of the file.
    let src = "<task name='a > b' format=\"1\">\r\n  <workcell>\r\n    <position id = 'p' x = \"0.1\" y='0.0'/>\r\n    <position id=\"q\" x=\"0.3\" y=\"0.0\"/>\r\n  </workcell>\r\n  <object-types/>\r\n  <objects/>\r\n  <operations>\r\n    <operation id=\"s\"\r\n               template=\"stamp\"\r\n               object=\"o\" at=\"p\"/>\r\n  </operations>\r\n</task>";
    let out = applied(
        src,
        &[
            Edit::MovePosition {
                id: id("p"),
                x: 0.2,
                y: 0.5,
            },
            Edit::SetOperation {
                id: id("s"),
                params: pairs(&[("at", "q")]),
                robot_duration_s: None,
                human_duration_s: None,
                capability: Some(id("2")),
            },
            Edit::SetTask {
                name: Some(id("it's")),
                description: None,
            },
        ],
    );
    assert_eq!(
        out,
        src.replace("x = \"0.1\" y='0.0'", "x = \"0.2\" y='0.5'")
            .replace(
                "object=\"o\" at=\"p\"/>",
                "object=\"o\" at=\"q\" capability=\"2\"/>"
            )
            .replace("name='a > b'", "name='it&apos;s'")
    );
    let out = applied(
        src,
        &[
            Edit::RemovePosition { id: id("p") },
            set_op("s", &[("at", "")]),
        ],
    );
    assert_eq!(
        out,
        src.replace("    <position id = 'p' x = \"0.1\" y='0.0'/>\r\n", "")
            .replace(" at=\"p\"/>", "/>")
    );
}

/// Regression: a task name with a control character (which no XML file can hold, even
/// escaped) was refused as "please report this bug"; the message now names it.
#[test]
fn a_value_an_xml_file_cannot_hold_is_refused_by_name() {
    for c in ['\u{0}', '\u{1}', '\u{fffe}'] {
        let message = refused(
            MODEL,
            &[Edit::SetTask {
                name: Some(format!("bad{c}name")),
                description: None,
            }],
        );
        assert!(
            message.contains(&format!("U+{:04X}", u32::from(c))) && message.contains("remove it"),
            "{message}"
        );
    }
}

/// [`MODEL`] with conditions: the move's written by hand (`override`), the stamp's generated.
const WITH_CONDITIONS: &str = r##"<task name="renames" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0"/>
    <position id="a" x="0.30" y="0.00"/>
    <position id="b" x="0.50" y="0.00"/>
  </workcell>
  <object-types>
    <object-type id="box" color="#ff0000" size="0.05"/>
  </object-types>
  <objects>
    <object id="o" type="box" at="a"/>
  </objects>
  <operations>
    <operation id="move" template="pick-and-place" object="o" from="a" to="b">
      <pre override="true"><object-at position="a" type="box"/><empty position = 'b'/></pre>
    </operation>
    <operation id="stamp" template="stamp" object="o" at="b">
      <pre><object-at position="b" type="box"/><not-stamped position="b"/></pre>
      <post><stamped position="b"/></post>
    </operation>
  </operations>
  <precedence>
    <edge from="move" to="stamp"/>
  </precedence>
</task>
"##;

fn rename(what: IdKind, from: &str, to: &str) -> Edit {
    Edit::Rename {
        what,
        id: id(from),
        to: id(to),
    }
}

#[test]
fn renaming_a_position_renames_it_in_objects_parameters_and_every_condition() {
    insta::assert_snapshot!(case(
        WITH_CONDITIONS,
        &[rename(IdKind::Position, "b", "station")]
    ));
}

#[test]
fn renaming_a_type_an_object_and_an_operation_renames_their_references() {
    insta::assert_snapshot!(case(
        WITH_CONDITIONS,
        &[
            rename(IdKind::ObjectType, "box", "crate"),
            rename(IdKind::Object, "o", "crate-1"),
            rename(IdKind::Operation, "move", "bring"),
            rename(IdKind::Robot, "robot-1", "ur5"),
        ]
    ));
}

#[test]
fn renaming_every_element_of_the_examples_keeps_them_as_valid_and_back_gives_the_same_bytes() {
    let registry = registry();
    for (name, text) in examples() {
        let task = read::read(&text, &registry).task.expect("an example reads");
        let before = check_source(&text, &registry).diagnostics.len();
        for what in [
            IdKind::Robot,
            IdKind::Position,
            IdKind::ObjectType,
            IdKind::Object,
            IdKind::Operation,
        ] {
            for old in what.ids(&task) {
                let new = format!("{old}-renamed");
                let there = applied(&text, &[rename(what, old, &new)]);
                let report = check_source(&there, &registry);
                assert_eq!(
                    report.diagnostics.len(),
                    before,
                    "{name}: renaming {what:?} `{old}` changed the diagnostics: {:#?}",
                    report.diagnostics
                );
                let renamed = read::read(&there, &registry).task.expect("renamed reads");
                assert!(
                    !what.ids(&renamed).contains(&old),
                    "{name}: there is still {what:?} `{old}` after renaming it:\n{there}"
                );
                let back = applied(&there, &[rename(what, &new, old)]);
                assert_eq!(back, text, "{name}: renaming {what:?} `{old}` and back");
            }
        }
    }
}

#[test]
fn renaming_one_of_two_elements_that_share_an_id_mends_the_duplicate_and_leaves_the_references() {
    let twice = WITH_CONDITIONS.replace(
        r#"<position id="b" x="0.50" y="0.00"/>"#,
        r#"<position id="a" x="0.40" y="0.00"/>
    <position id="b" x="0.50" y="0.00"/>"#,
    );
    assert!(!check_source(&twice, &registry()).is_valid());
    let out = applied(&twice, &[rename(IdKind::Position, "a", "a-2")]);
    assert!(out.contains(r#"<position id="a-2" x="0.30""#), "{out}");
    assert!(out.contains(r#"<position id="a" x="0.40""#), "{out}");
    assert!(
        out.contains(r#"<object id="o" type="box" at="a"/>"#),
        "{out}"
    );
    assert!(check_source(&out, &registry()).is_valid(), "{out}");
}

#[test]
fn renaming_refuses_a_taken_or_blank_id_and_an_element_that_is_not_there() {
    let cases = [
        (
            rename(IdKind::Position, "a", "b"),
            "there is already a position `b`",
        ),
        (
            rename(IdKind::Operation, "move", " move "),
            "` move ` cannot be the id of an operation: ids are not blank and have no spaces around them",
        ),
        (
            rename(IdKind::Object, "o", ""),
            "`` cannot be the id of an object: ids are not blank and have no spaces around them",
        ),
        (
            rename(IdKind::ObjectType, "bottle", "b"),
            "there is no object type `bottle`",
        ),
    ];
    for (edit, message) in cases {
        assert_eq!(refused(WITH_CONDITIONS, &[edit]), message);
    }
    // A position and an object type may share an id: ids are unique within a kind only.
    let out = applied(WITH_CONDITIONS, &[rename(IdKind::Position, "a", "box")]);
    assert!(check_source(&out, &registry()).is_valid(), "{out}");
    assert_eq!(
        applied(WITH_CONDITIONS, &[rename(IdKind::Position, "a", "a")]),
        WITH_CONDITIONS
    );
}
