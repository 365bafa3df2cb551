//! `/api/simulate`: the simulator's own run (same seed, same report) with what the replay, the Gantt chart and the fault markers need.

mod common;

use axum::http::StatusCode;
use common::{Fixture, assert_error, example};
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy};
use serde_json::json;

#[tokio::test]
async fn a_run_is_the_simulators_run_with_cell_gantt_and_agents() {
    let f = Fixture::new();
    let text = example("palletizing.xml");
    let (status, run) = f
        .post(
            "/api/simulate",
            json!({"text": text, "humans": 1, "strategy": "memory", "seed": 4}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");

    // The same figures as calling the library directly (what `flexteam simulate --json` prints).
    let registry = flexteam_model::Registry::default();
    let model = flexteam_model::load(&text, &registry).expect("valid");
    let cell = Cell::new(&model, &registry).expect("cell");
    let direct = flexteam_sim::simulate(
        &cell,
        &Scenario::team(1, 1),
        Strategy::Memory,
        4,
        &RunOptions::default(),
    )
    .expect("run");
    assert_eq!(
        run["report"],
        serde_json::to_value(&direct.report).expect("json")
    );
    let lines: Vec<serde_json::Value> = direct
        .trace
        .iter()
        .map(|l| serde_json::from_str(l).expect("a trace line"))
        .collect();
    assert_eq!(run["trace"], json!(lines), "the trace, event for event");

    assert_eq!(run["report"]["completed"], true);
    assert_eq!(
        run["agents"],
        json!([{"id": "robot-1", "kind": "robot"}, {"id": "human-1", "kind": "human"}])
    );
    let gantt = run["gantt"].as_array().expect("gantt");
    let ops = model.task.operations.len();
    let done_bars = gantt.iter().filter(|b| b["failed"] == false).count();
    assert_eq!(done_bars, ops, "one bar per operation done: {gantt:?}");
    assert!(
        gantt
            .iter()
            .all(|b| b["end_s"].as_f64() > b["start_s"].as_f64())
    );
    let cell_view = &run["cell"];
    assert_eq!(
        cell_view["positions"].as_array().map(Vec::len),
        Some(model.task.positions.len())
    );
    assert!(
        cell_view["camera"]["width_m"]
            .as_f64()
            .is_some_and(|w| w > 0.1 && w < 1.0)
    );
    let (_, doc) = f.get("/api/files/palletizing.xml").await;
    assert_eq!(cell_view["goal"], doc["model"]["goal"]);
    assert_ne!(cell_view["initial"], cell_view["goal"]);
}

#[tokio::test]
async fn defaults_are_one_robot_no_human_memory_and_seed_one() {
    let f = Fixture::new();
    let (status, run) = f
        .post("/api/simulate", json!({"text": example("stamping.xml")}))
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");
    let r = &run["report"];
    assert_eq!(
        (r["robots"].clone(), r["humans"].clone()),
        (json!(1), json!(0))
    );
    assert_eq!(
        (r["strategy"].clone(), r["seed"].clone()),
        (json!("memory"), json!(1))
    );
}

#[tokio::test]
async fn a_scenario_text_gives_the_team() {
    let f = Fixture::new();
    let scenario = "seed = 9\n[[robot]]\nid = \"robot-1\"\n[[human]]\nid = \"anna\"\npace = 1.2\n";
    let (status, run) = f
        .post(
            "/api/simulate",
            json!({"text": example("palletizing.xml"), "scenario": scenario}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");
    assert_eq!(run["report"]["seed"], 9);
    assert_eq!(run["agents"][1], json!({"id": "anna", "kind": "human"}));
    let bad = f
        .post(
            "/api/simulate",
            json!({"text": example("palletizing.xml"), "scenario": "bogus = 1"}),
        )
        .await;
    assert_error(&bad, StatusCode::BAD_REQUEST, "bad_request");
}

#[tokio::test]
async fn bad_requests_and_invalid_models_are_refused_before_running() {
    let f = Fixture::new();
    let text = example("palletizing.xml");
    assert_error(
        &f.post("/api/simulate", json!({"text": text, "strategy": "guess"}))
            .await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.post("/api/simulate", json!({"text": text, "humans": 100000}))
            .await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    assert_error(
        &f.post("/api/simulate", json!({"text": text, "robots": 0}))
            .await,
        StatusCode::BAD_REQUEST,
        "bad_request",
    );
    let broken = text.replacen("template=\"pick-and-place\"", "template=\"nope\"", 1);
    let refused = f.post("/api/simulate", json!({"text": broken})).await;
    assert_error(&refused, StatusCode::UNPROCESSABLE_ENTITY, "invalid_model");
    assert!(
        refused.1["error"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("nope")),
        "{}",
        refused.1
    );
}

#[tokio::test]
async fn faults_are_attached_to_their_operations() {
    let f = Fixture::new();
    // A position out of the robot's reach (W301): the operations using it are marked.
    let text = example("palletizing.xml").replace("reach=\"0.85\"", "reach=\"0.45\"");
    let (status, run) = f
        .post("/api/simulate", json!({"text": text, "humans": 1}))
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");
    let faults = run["faults"].as_array().expect("faults");
    let reach: Vec<&serde_json::Value> = faults
        .iter()
        .filter(|x| x["kind"] == "out_of_reach")
        .collect();
    assert!(!reach.is_empty(), "{faults:?}");
    assert!(reach.iter().all(|x| x["op"].is_string()), "{reach:?}");

    // The robot may do nothing (capability 0) and nobody else is there: the run stalls,
    // and the operations that were ready are marked.
    let idle = example("palletizing.xml").replace(
        "template=\"pick-and-place\"",
        "capability=\"0\" template=\"pick-and-place\"",
    );
    let stalling = "stall_after_s = 5\nmax_time_s = 60\n[[robot]]\nid = \"robot-1\"\n";
    let (status, stalled) = f
        .post("/api/simulate", json!({"text": idle, "scenario": stalling}))
        .await;
    assert_eq!(status, StatusCode::OK, "{stalled}");
    assert_eq!(stalled["report"]["stalled"], true, "{}", stalled["report"]);
    let stall: Vec<&serde_json::Value> = stalled["faults"]
        .as_array()
        .expect("faults")
        .iter()
        .filter(|x| x["kind"] == "stall")
        .collect();
    assert!(
        !stall.is_empty() && stall.iter().all(|x| x["op"].is_string()),
        "{stall:?}"
    );
}

/// Regression: a stall on an operation the robot cannot reach, alone in the cell, said only
/// that it "was ready but nobody did it".
#[tokio::test]
async fn a_stall_on_an_operation_out_of_reach_says_so() {
    let f = Fixture::new();
    let text = example("palletizing.xml").replace("reach=\"0.85\"", "reach=\"0.45\"");
    let stalling = "stall_after_s = 5\nmax_time_s = 60\n[[robot]]\nid = \"robot-1\"\n";
    let (status, run) = f
        .post("/api/simulate", json!({"text": text, "scenario": stalling}))
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");
    assert_eq!(run["report"]["stalled"], true, "{}", run["report"]);
    let stall: Vec<&str> = run["faults"]
        .as_array()
        .expect("faults")
        .iter()
        .filter(|x| x["kind"] == "stall")
        .filter_map(|x| x["message"].as_str())
        .collect();
    assert!(
        stall
            .iter()
            .any(|m| m
                .contains("is out of the robot's reach, and no person was in the cell to do it")),
        "{stall:?}"
    );
}

/// Regression: lids as red as the bottles stalled the run with no fault that said why.
#[tokio::test]
async fn colours_the_camera_may_confuse_are_a_fault() {
    let f = Fixture::new();
    let text = example("palletizing.xml").replace("color=\"#f0f0f0\"", "color=\"#c83232\"");
    let stalling = "stall_after_s = 5\nmax_time_s = 60\n[[robot]]\nid = \"robot-1\"\n";
    let (status, run) = f
        .post("/api/simulate", json!({"text": text, "scenario": stalling}))
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");
    let colour: Vec<&serde_json::Value> = run["faults"]
        .as_array()
        .expect("faults")
        .iter()
        .filter(|x| x["kind"] == "colour_confusion")
        .collect();
    assert!(
        colour.len() == 1
            && colour[0]["message"]
                .as_str()
                .is_some_and(|m| m.contains("`lid` for object type `bottle`")),
        "{colour:?}"
    );
    let (_, fine) = f
        .post(
            "/api/simulate",
            json!({"text": example("palletizing.xml"), "scenario": stalling}),
        )
        .await;
    assert!(
        fine["faults"]
            .as_array()
            .expect("faults")
            .iter()
            .all(|x| x["kind"] != "colour_confusion"),
        "{fine}"
    );
}

/// Regression: a run that stalled with every operation done showed no fault at all, only
/// "stalled" and a replay ending with every object at its goal (`paper`, a person doing a
/// bottle and its lid while the robot looked elsewhere).
#[tokio::test]
async fn a_stall_with_everything_done_names_what_the_robot_never_saw_done() {
    let f = Fixture::new();
    let (status, run) = f
        .post(
            "/api/simulate",
            json!({"text": example("palletizing.xml"), "humans": 2, "strategy": "paper", "seed": 7}),
        )
        .await;
    assert_eq!(status, StatusCode::OK, "{run}");
    assert_eq!(run["report"]["stalled"], true, "{}", run["report"]);
    let stall: Vec<&serde_json::Value> = run["faults"]
        .as_array()
        .expect("faults")
        .iter()
        .filter(|x| x["kind"] == "stall")
        .collect();
    assert!(!stall.is_empty(), "{}", run["faults"]);
    for x in &stall {
        let message = x["message"].as_str().expect("message");
        assert!(
            x["op"].is_string() && message.contains("robot-1 never saw it done"),
            "{x}"
        );
    }
}
