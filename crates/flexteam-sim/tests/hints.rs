//! Duration hints on operations replace the simulator's distance-based timing, for robots and for humans.

use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};

fn model(hints: &str) -> String {
    format!(
        r##"<task name="one" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="A" x="0.4" y="-0.3"/><position id="B" x="0.4" y="0.3"/>
  </workcell>
  <object-types><object-type id="part" color="#3264c8" size="0.05"/></object-types>
  <objects><object id="p" type="part" at="A"/></objects>
  <operations>
    <operation id="move" template="pick-and-place" object="p" from="A" to="B"{hints}/>
  </operations>
</task>"##
    )
}

fn executing_s(xml: &str, scenario: &Scenario) -> (f64, f64) {
    let registry = Registry::default();
    let model = flexteam_model::load(xml, &registry).expect("valid");
    let cell = Cell::new(&model, &registry).expect("cell");
    let run = simulate(&cell, scenario, Strategy::Paper, 1, &RunOptions::default()).expect("run");
    assert!(run.report.completed);
    (run.report.robot_time_s.executing, run.report.makespan_s)
}

#[test]
fn a_robot_duration_hint_is_the_robots_execution_time() {
    let robot_only = Scenario::team(0, 1);
    let (plain, _) = executing_s(&model(""), &robot_only);
    let (hinted, _) = executing_s(&model(r#" robot-duration-s="12.5""#), &robot_only);
    // Without the hint: travel at 0.5 m/s plus 1 s grasp and 1 s release, a few seconds.
    assert!(plain > 2.0 && plain < 6.0, "{plain}");
    assert!((hinted - 12.5).abs() < 0.01, "{hinted}");
}

#[test]
fn a_human_duration_hint_sets_the_humans_time() {
    let human_only = Scenario::team(1, 0);
    let (_, plain) = executing_s(&model(""), &human_only);
    let (_, hinted) = executing_s(&model(r#" human-duration-s="30""#), &human_only);
    // The nominal 2.8 s (reach and place) against 30 s, each with a 20 % log-normal spread.
    assert!(plain < 10.0, "{plain}");
    assert!(hinted > 15.0 && hinted < 60.0, "{hinted}");
}

/// Regression: hints of 1e20 s saturated the clock, and the run was reported as
/// "completed in 18446744073709552.0 s"; a hint longer than any run may last is refused.
/// Since `check` took such a model for valid (and `schedule` added two up to infinity),
/// the reader refuses it, by name.
#[test]
fn a_hint_longer_than_any_run_is_refused_by_name() {
    let registry = Registry::default();
    for (hints, name) in [
        (r#" robot-duration-s="1e20""#, "robot-duration-s"),
        (r#" human-duration-s="2e6""#, "human-duration-s"),
    ] {
        assert!(flexteam_model::load(&model(hints), &registry).is_err());
        let err: Vec<String> = flexteam_model::check_source(&model(hints), &registry)
            .diagnostics
            .into_iter()
            .map(|d| d.message)
            .collect();
        let err = err.join("\n");
        assert!(
            err.contains(&format!("`{name}` is"))
                && err.contains("longer than the 1e6 (about 11 days) a run may last"),
            "{err}"
        );
    }
    let model =
        flexteam_model::load(&model(r#" robot-duration-s="1e6""#), &registry).expect("valid");
    assert!(Cell::new(&model, &registry).is_ok(), "1e6 s is the limit");
}

/// Regression: `capability="0"` was only a factor on the critical-path priority, and the
/// robot did the operations it was to leave to the people, although the format docs say
/// it never executes them. Now `memory` and `oracle` only watch them being done; `paper`,
/// the paper's algorithm, knows no capability index.
#[test]
fn an_operation_of_capability_0_is_never_the_robots() {
    let registry = Registry::default();
    let xml = include_str!("../../../examples/palletizing.xml").replace(
        r#"template="pick-and-place" object="lid-"#,
        r#"capability="0" template="pick-and-place" object="lid-"#,
    );
    assert_eq!(xml.matches(r#"capability="0""#).count(), 4, "the four lids");
    let model = flexteam_model::load(&xml, &registry).expect("valid");
    let cell = Cell::new(&model, &registry).expect("cell");
    let robot_did = |run: &flexteam_sim::RunResult, kind: &str| {
        run.done
            .iter()
            .filter(|d| d.agent.starts_with("robot") && d.op.starts_with(kind))
            .count()
    };
    let (mut paper_lids, mut bottles) = (0, 0);
    for seed in 1..=10 {
        for strategy in [Strategy::Memory, Strategy::Oracle] {
            let run = simulate(
                &cell,
                &Scenario::team(1, 1),
                strategy,
                seed,
                &RunOptions::default(),
            )
            .expect("run");
            assert!(run.report.completed, "{strategy:?} seed {seed}");
            assert_eq!(robot_did(&run, "lid"), 0, "{strategy:?} seed {seed}");
            bottles += robot_did(&run, "bottle");
        }
        let paper = simulate(
            &cell,
            &Scenario::team(1, 1),
            Strategy::Paper,
            seed,
            &RunOptions::default(),
        )
        .expect("run");
        paper_lids += robot_did(&paper, "lid");
    }
    assert!(bottles > 0, "the robot still does the rest");
    assert!(paper_lids > 0, "paper ignores the hint");
    // Alone, the robot cannot finish: it does what it may and waits for the people.
    let alone = simulate(
        &cell,
        &Scenario::team(0, 1),
        Strategy::Memory,
        1,
        &RunOptions::default(),
    )
    .expect("run");
    assert!(!alone.report.completed && alone.report.stalled);
    assert_eq!(robot_did(&alone, "bottle"), 4);
    assert_eq!(robot_did(&alone, "lid"), 0);
}

/// Regression: a position's height (`z`) was left out of the reach: `check` had no warning
/// for a place 1 km above the robot, and the robot carried the part up there.
#[test]
fn a_place_above_the_robots_reach_is_out_of_reach() {
    let registry = Registry::default();
    let xml = model("").replace(
        r#"<position id="B" x="0.4" y="0.3"/>"#,
        r#"<position id="B" x="0.4" y="0.3" z="1000"/>"#,
    );
    assert!(xml.contains(r#"z="1000""#));
    let report = flexteam_model::check_source(&xml, &registry);
    assert!(
        report
            .diagnostics
            .iter()
            .any(|d| d.code.as_str() == "W301" && d.message.contains("position `B`")),
        "{:?}",
        report.diagnostics
    );
    let model = flexteam_model::load(&xml, &registry).expect("valid, with a warning");
    let cell = Cell::new(&model, &registry).expect("cell");
    for strategy in [Strategy::Paper, Strategy::Memory, Strategy::Oracle] {
        let run = simulate(
            &cell,
            &Scenario::team(1, 1),
            strategy,
            1,
            &RunOptions::default(),
        )
        .expect("run");
        assert!(run.report.completed, "{strategy:?}: the person does it");
        assert!(
            run.done.iter().all(|d| d.agent == "human-1"),
            "{strategy:?}: {:?}",
            run.done
        );
    }
}
