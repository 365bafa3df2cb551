//! `/api/analyze`, `/api/edit` and `/api/derive`: the same checks, edits and derivation as the model library, with diagnostics pointing at elements.

mod common;

use axum::http::StatusCode;
use common::{Fixture, assert_error, example};
use serde_json::{Value, json};

#[tokio::test]
async fn analysis_reports_what_flexteam_check_reports_with_targets() {
    let f = Fixture::new();
    let text = example("palletizing.xml").replacen("from=\"", "from=\"nowhere-", 1);
    let (status, doc) = f.post("/api/analyze", json!({"text": text})).await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(doc["valid"], false);
    assert_eq!(doc["path"], Value::Null);
    assert_eq!(
        doc["model"]["goal"],
        json!([]),
        "no goal for an invalid model"
    );
    // The same diagnostics as the library (the CLI's `check --format json` prints these).
    let report = flexteam_model::check_source(&text, &flexteam_model::Registry::default());
    let codes: Vec<&str> = report.diagnostics.iter().map(|d| d.code.as_str()).collect();
    let got: Vec<&str> = doc["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .filter_map(|d| d["code"].as_str())
        .collect();
    assert_eq!(got, codes);
    let unknown = doc["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .find(|d| d["code"] == "E105")
        .expect("an unknown position");
    assert_eq!(unknown["target"]["kind"], "operation");
    assert_eq!(unknown["target"]["field"], "from");
    assert!(unknown["line"].as_u64().is_some_and(|l| l > 1));
    assert!(
        unknown["path"]
            .as_str()
            .is_some_and(|p| p.ends_with("/@from"))
    );
}

#[tokio::test]
async fn text_that_is_no_task_has_no_model_but_its_diagnostics() {
    let f = Fixture::new();
    let (status, doc) = f.post("/api/analyze", json!({"text": "<not-closed"})).await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(doc["model"], Value::Null);
    assert_eq!(doc["diagnostics"][0]["code"], "E001");
    assert_eq!(doc["diagnostics"][0]["severity"], "error");
    assert_error(
        &f.post("/api/analyze", json!({"txt": 1})).await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
}

#[tokio::test]
async fn edits_are_applied_to_the_text_keeping_what_they_did_not_touch() {
    let f = Fixture::new();
    let text = example("palletizing.xml");
    let edits = json!([
        {"kind": "add_position", "id": "spare", "x": 0.3, "y": 0.0},
        {"kind": "set_task", "description": "edited in the studio"},
    ]);
    let (status, doc) = f
        .post("/api/edit", json!({"text": text, "edits": edits}))
        .await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    let positions = doc["model"]["positions"].as_array().expect("positions");
    assert!(
        positions.iter().any(|p| p["id"] == "spare"),
        "{positions:?}"
    );
    assert_eq!(doc["model"]["description"], "edited in the studio");
    let edited = doc["text"].as_str().expect("text");
    // The file's comment block survives the edit.
    assert!(edited.contains("Task 2 of the paper"), "{edited}");
    let direct = flexteam_model::edit::apply(
        &text,
        &[
            flexteam_model::edit::Edit::AddPosition {
                id: "spare".into(),
                x: 0.3,
                y: 0.0,
                z: None,
            },
            flexteam_model::edit::Edit::SetTask {
                name: None,
                description: Some("edited in the studio".into()),
            },
        ],
        &flexteam_model::Registry::default(),
    )
    .expect("the library applies them");
    assert_eq!(edited, direct, "the API is the library call");

    let (status, same) = f
        .post("/api/edit", json!({"text": text, "edits": []}))
        .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(same["text"], text);
}

#[tokio::test]
async fn an_edit_that_does_not_apply_is_a_bad_request_with_the_reason() {
    let f = Fixture::new();
    let text = example("palletizing.xml");
    let bad = f
        .post(
            "/api/edit",
            json!({"text": text, "edits": [{"kind": "remove_position", "id": "no-such"}]}),
        )
        .await;
    assert_error(&bad, StatusCode::BAD_REQUEST, "bad_request");
    assert!(
        bad.1["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("no-such")),
        "{}",
        bad.1
    );
    let unknown_kind = f
        .post(
            "/api/edit",
            json!({"text": text, "edits": [{"kind": "explode"}]}),
        )
        .await;
    assert_error(&unknown_kind, StatusCode::BAD_REQUEST, "bad_request");
}

#[tokio::test]
async fn a_rename_reaches_every_reference_and_the_model_stays_valid() {
    let f = Fixture::new();
    let text = example("palletizing.conditions.xml");
    let (status, doc) = f
        .post(
            "/api/edit",
            json!({"text": text, "edits": [
                {"kind": "rename", "what": "position", "id": "pallet-1", "to": "pallet-front-right"},
                {"kind": "rename", "what": "operation", "id": "bottle-1", "to": "first-bottle"},
            ]}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    let edited = doc["text"].as_str().expect("text");
    assert!(!edited.contains("\"pallet-1\""), "{edited}");
    assert!(edited.contains("<edge from=\"first-bottle\""), "{edited}");
    assert_eq!(doc["valid"], true, "{doc}");

    let taken = f
        .post(
            "/api/edit",
            json!({"text": text, "edits": [{"kind": "rename", "what": "position", "id": "pallet-1", "to": "pallet-2"}]}),
        )
        .await;
    assert_error(&taken, StatusCode::BAD_REQUEST, "bad_request");
    assert!(
        taken.1["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("there is already a position `pallet-2`")),
        "{}",
        taken.1
    );
}

#[tokio::test]
async fn drops_say_which_positions_the_proposal_would_refuse_an_object_on() {
    let f = Fixture::new();
    // Palletizing at its end: bottle-1 lies under lid-1 on pallet-1.
    let goal = json!([
        {"position": "pallet-1", "stack": ["bottle-1", "lid-1"]},
        {"position": "pallet-2", "stack": ["bottle-2", "lid-2"]},
        {"position": "pallet-3", "stack": ["bottle-3", "lid-3"]},
        {"position": "pallet-4", "stack": ["bottle-4", "lid-4"]},
    ]);
    let text = example("palletizing.xml");
    let (status, body) = f
        .post(
            "/api/derive/drops",
            json!({"text": text, "goal": goal, "object": "lid-1"}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{body}");
    let drops = body["drops"].as_array().expect("drops");
    assert_eq!(drops.len(), 12, "every position once");
    let refusal = |p: &str| {
        drops
            .iter()
            .find(|d| d["position"] == p)
            .map(|d| d["refusal"].clone())
    };
    assert_eq!(refusal("lid-in-4"), Some(serde_json::Value::Null));
    let (_, body) = f
        .post(
            "/api/derive/drops",
            json!({"text": text, "goal": goal, "object": "bottle-1"}),
        )
        .await;
    let why = body["drops"][0]["refusal"].as_str().unwrap_or_default();
    assert!(why.contains("`lid-1` ends at `pallet-1`"), "{body}");

    let unknown = f
        .post(
            "/api/derive/drops",
            json!({"text": text, "goal": goal, "object": "no-such"}),
        )
        .await;
    assert_error(&unknown, StatusCode::BAD_REQUEST, "bad_request");
}

/// Two objects and three positions, no operations: the derivation's whole job.
const STACKING: &str = r##"<?xml version="1.0" encoding="UTF-8"?>
<task name="stacking" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="a" x="0.4" y="0.2"/>
    <position id="b" x="0.4" y="-0.2"/>
    <position id="goal" x="0.5" y="0"/>
  </workcell>
  <object-types>
    <object-type id="base" color="#d03030" size="0.05"/>
    <object-type id="lid" color="#f0f0f0" size="0.04"/>
  </object-types>
  <objects>
    <object id="base-1" type="base" at="a"/>
    <object id="lid-1" type="lid" at="b"/>
  </objects>
  <operations>
  </operations>
  <precedence>
  </precedence>
</task>
"##;

#[tokio::test]
async fn a_goal_state_is_derived_into_operations_and_edges_that_check_clean() {
    let f = Fixture::new();
    let goal = json!([{"position": "goal", "stack": ["base-1", "lid-1"]}]);
    let (status, derived) = f
        .post("/api/derive", json!({"text": STACKING, "goal": goal}))
        .await;
    assert_eq!(status, StatusCode::OK, "{derived}");
    let edits = derived["edits"].as_array().expect("edits");
    let ops = edits
        .iter()
        .filter(|e| e["kind"] == "add_operation")
        .count();
    assert_eq!(ops, 2, "{edits:?}");
    assert!(
        edits.iter().any(|e| e["kind"] == "add_edge"),
        "the lid goes after the base: {edits:?}"
    );
    let (status, doc) = f
        .post("/api/edit", json!({"text": STACKING, "edits": edits}))
        .await;
    assert_eq!(status, StatusCode::OK, "{doc}");
    assert_eq!(doc["valid"], true, "{}", doc["diagnostics"]);
    assert_eq!(
        doc["model"]["goal"],
        json!([{"position": "goal", "stack": ["base-1", "lid-1"]}])
    );

    let (_, none) = f
        .post("/api/derive", json!({"text": example("palletizing.xml"), "goal": f.get("/api/files/palletizing.xml").await.1["model"]["goal"]}))
        .await;
    assert_eq!(
        none["edits"],
        json!([]),
        "a model's own final world needs no new operation"
    );
}

#[tokio::test]
async fn an_impossible_goal_is_a_bad_request() {
    let f = Fixture::new();
    for goal in [
        json!([{"position": "goal", "stack": ["ghost"]}]),
        json!([{"position": "nowhere", "stack": ["base-1"]}]),
        json!([{"position": "goal", "stack": ["base-1", "base-1"]}]),
    ] {
        let got = f
            .post("/api/derive", json!({"text": STACKING, "goal": goal}))
            .await;
        assert_error(&got, StatusCode::BAD_REQUEST, "bad_request");
    }
    let not_a_task = f
        .post("/api/derive", json!({"text": "<x/>", "goal": []}))
        .await;
    assert_error(&not_a_task, StatusCode::BAD_REQUEST, "bad_request");
}

#[tokio::test]
async fn a_model_is_built_from_the_empty_skeleton_by_edits_alone_and_saved_valid() {
    let f = Fixture::new();
    let (_, doc) = f
        .post("/api/files", json!({"path": "built.xml", "from": "empty"}))
        .await;
    let steps = [
        json!([{"kind": "add_position", "id": "in-1", "x": 0.3, "y": 0.3},
               {"kind": "add_position", "id": "in-2", "x": 0.3, "y": -0.3},
               {"kind": "add_position", "id": "out", "x": 0.5, "y": 0.0}]),
        json!([{"kind": "add_object_type", "id": "block", "color": "#c03030", "size": 0.05}]),
        json!([{"kind": "add_object", "id": "a", "type": "block", "at": "in-1"},
               {"kind": "add_object", "id": "b", "type": "block", "at": "in-2"}]),
        json!([{"kind": "add_operation", "id": "place-a", "template": "pick-and-place",
                "params": [["object", "a"], ["from", "in-1"], ["to", "out"]]},
               {"kind": "add_operation", "id": "place-b", "template": "pick-and-place",
                "params": [["object", "b"], ["from", "in-2"], ["to", "out"]]}]),
        json!([{"kind": "add_edge", "from": "place-a", "to": "place-b"}]),
    ];
    let mut text = doc["text"].as_str().expect("text").to_string();
    for edits in steps {
        let (status, next) = f
            .post("/api/edit", json!({"text": text, "edits": edits}))
            .await;
        assert_eq!(status, StatusCode::OK, "{next}");
        text = next["text"].as_str().expect("text").to_string();
    }
    let (status, saved) = f.put("/api/files/built.xml", json!({"text": text})).await;
    assert_eq!(status, StatusCode::OK, "{saved}");
    assert_eq!(
        saved["document"]["valid"], true,
        "{}",
        saved["document"]["diagnostics"]
    );
    assert_eq!(
        saved["document"]["model"]["goal"],
        json!([{"position": "out", "stack": ["a", "b"]}])
    );
    let on_disk = std::fs::read_to_string(f.root().join("built.xml")).expect("saved");
    assert!(
        flexteam_model::check_source(&on_disk, &flexteam_model::Registry::default()).is_valid()
    );
}
