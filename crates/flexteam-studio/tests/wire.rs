//! The API's mirrors of library types serialise exactly as the library types do: a trace event as its `.jsonl` line, a RUN report as `simulate --json`, an edit as `flexteam_model::edit::Edit`.

use flexteam_model::edit::Edit;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy};
use flexteam_studio::api::{EditView, RunReportView, TraceEvent};

fn run(humans: usize) -> flexteam_sim::RunResult {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/palletizing.xml"),
    )
    .expect("example");
    let registry = flexteam_model::Registry::default();
    let model = flexteam_model::load(&text, &registry).expect("valid");
    let cell = Cell::new(&model, &registry).expect("cell");
    let mut scenario = Scenario::team(humans, 1);
    if let Some(h) = scenario.humans.first_mut() {
        h.breaks.push(flexteam_sim::Break {
            at_s: 5.0,
            for_s: 5.0,
        });
        h.leave_s = Some(200.0);
    }
    scenario.robots[0].grasp_failure_rate = 0.2;
    flexteam_sim::simulate(
        &cell,
        &scenario,
        Strategy::Memory,
        3,
        &RunOptions::default(),
    )
    .expect("run")
}

#[test]
fn trace_events_serialise_byte_for_byte_as_the_trace_lines() {
    let r = run(1);
    let mut kinds = std::collections::BTreeSet::new();
    for (i, line) in r.trace.iter().enumerate() {
        let event = flexteam_trace::parse_line(i + 1, line).expect("a trace line");
        kinds.insert(event.body.kind());
        let mirrored = TraceEvent::from(event);
        assert_eq!(serde_json::to_string(&mirrored).expect("json"), *line);
        let back: TraceEvent = serde_json::from_str(line).expect("the mirror reads the line");
        assert_eq!(back, mirrored);
    }
    for k in [
        "start",
        "join",
        "sense",
        "dispatch",
        "pick",
        "place",
        "complete",
        "break_start",
        "break_end",
        "end",
    ] {
        assert!(kinds.contains(k), "{k} not covered: {kinds:?}");
    }
}

#[test]
fn the_run_report_serialises_as_simulate_json_prints_it() {
    let r = run(2);
    assert_eq!(
        serde_json::to_string(&RunReportView::from(&r.report)).expect("json"),
        serde_json::to_string(&r.report).expect("json")
    );
}

#[test]
fn edits_serialise_and_convert_as_the_model_crates_edits() {
    let samples = serde_json::json!([
        {"kind": "set_task", "name": "n", "description": ""},
        {"kind": "set_task", "name": null, "description": null},
        {"kind": "set_robot", "id": "r", "x": 1.0, "y": 2.0, "reach": 0.5},
        {"kind": "add_position", "id": "p", "x": 1.0, "y": 2.0, "z": 0.1},
        {"kind": "move_position", "id": "p", "x": 1.0, "y": 2.0},
        {"kind": "remove_position", "id": "p"},
        {"kind": "add_object_type", "id": "t", "color": "#112233", "size": 0.05},
        {"kind": "set_object_type", "id": "t", "color": null, "size": 0.04},
        {"kind": "remove_object_type", "id": "t"},
        {"kind": "add_object", "id": "o", "type": "t", "at": "p"},
        {"kind": "set_object", "id": "o", "type": "u", "at": null},
        {"kind": "remove_object", "id": "o"},
        {"kind": "add_operation", "id": "op", "template": "stamp", "params": [["object", "o"], ["at", "p"]]},
        {"kind": "set_operation", "id": "op", "params": [["at", ""]], "robot_duration_s": "3", "human_duration_s": null, "capability": ""},
        {"kind": "remove_operation", "id": "op"},
        {"kind": "add_edge", "from": "a", "to": "b"},
        {"kind": "remove_edge", "from": "a", "to": "b"},
    ]);
    for sample in samples.as_array().expect("samples") {
        let view: EditView = serde_json::from_value(sample.clone()).expect("the mirror reads it");
        let edit: Edit = serde_json::from_value(sample.clone()).expect("the model crate reads it");
        assert_eq!(Edit::from(view.clone()), edit, "{sample}");
        assert_eq!(EditView::from(edit.clone()), view);
        assert_eq!(
            serde_json::to_value(&view).expect("json"),
            serde_json::to_value(&edit).expect("json"),
            "{sample}"
        );
    }
    // Absent optional fields and params read the same way in both.
    let short = serde_json::json!({"kind": "add_operation", "id": "x", "template": "stamp"});
    let view: EditView = serde_json::from_value(short.clone()).expect("mirror");
    let edit: Edit = serde_json::from_value(short).expect("model");
    assert_eq!(Edit::from(view), edit);
}
