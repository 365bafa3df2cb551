//! A slipping gripper (`grasp_failure_rate`) and the robot's time near people (`near_human_s`).

mod common;

use common::cell;
use flexteam_sim::{RunOptions, Scenario, Strategy, simulate};

fn traced() -> RunOptions {
    RunOptions {
        trace: true,
        ..RunOptions::default()
    }
}

#[test]
fn with_a_slipping_gripper_tasks_still_complete_and_each_failure_names_its_operation() {
    let cell = cell("palletizing.xml");
    for humans in [0, 1] {
        let mut s = Scenario::team(humans, 1);
        s.robots[0].grasp_failure_rate = 0.3;
        let mut failures = 0;
        for seed in 1..=10 {
            let r = simulate(&cell, &s, Strategy::Memory, seed, &traced()).expect("run");
            assert!(
                r.report.completed,
                "{humans} humans, seed {seed}: {:?}",
                r.report
            );
            assert_eq!(r.report.invalid_dispatches, 0);
            let fails: Vec<&String> = r
                .trace
                .iter()
                .filter(|l| l.contains("\"kind\":\"fail\""))
                .collect();
            assert_eq!(
                fails.len() as u64,
                r.report.failed_dispatches,
                "every failure is in the trace once"
            );
            for f in &fails {
                assert!(
                    f.contains("\"op\":\""),
                    "a failure names its operation: {f}"
                );
            }
            failures += r.report.failed_dispatches;
        }
        assert!(failures > 0, "a 30 % slip rate makes grasps fail");
    }
}

#[test]
fn a_grasp_failure_rate_of_one_or_more_is_refused() {
    let src = "[[robot]]\nid = \"robot-1\"\ngrasp_failure_rate = 1.0\n";
    let e = Scenario::from_toml(src)
        .expect_err("never grasps")
        .to_string();
    assert!(e.contains("grasp_failure_rate"), "{e}");
}

#[test]
fn near_human_time_is_measured_only_with_people_present() {
    let cell = cell("palletizing.xml");
    let near = |humans: usize, strategy| -> f64 {
        (1..=10)
            .map(|seed| {
                simulate(
                    &cell,
                    &Scenario::team(humans, 1),
                    strategy,
                    seed,
                    &RunOptions::default(),
                )
                .expect("run")
                .report
                .near_human_s
            })
            .sum()
    };
    assert_eq!(
        near(0, Strategy::Memory),
        0.0,
        "no people, no time near them"
    );
    for strategy in [Strategy::Paper, Strategy::Memory] {
        let t = near(2, strategy);
        assert!(
            t > 0.0,
            "{strategy}: the robot works near two people at times"
        );
    }
}
