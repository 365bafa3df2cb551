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
#[test]
fn a_hint_longer_than_any_run_is_refused_by_name() {
    let registry = Registry::default();
    for hints in [r#" robot-duration-s="1e20""#, r#" human-duration-s="2e6""#] {
        let model = flexteam_model::load(&model(hints), &registry).expect("valid");
        let err = Cell::new(&model, &registry)
            .map(|_| ())
            .expect_err("refused")
            .to_string();
        assert!(
            err.contains("operation `move`") && err.contains("about 11 days"),
            "{err}"
        );
    }
    let model =
        flexteam_model::load(&model(r#" robot-duration-s="1e6""#), &registry).expect("valid");
    assert!(Cell::new(&model, &registry).is_ok(), "1e6 s is the limit");
}
