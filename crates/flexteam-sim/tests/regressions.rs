//! Regression tests of whole runs, each named after what broke, checked by the independent trace checker.

mod common;

use flexteam_model::Registry;
use flexteam_sim::{Cell, RunOptions, Scenario, Strategy, simulate};

/// Runs an example and returns the trace checker's findings, one line each.
fn violations(example: &str, humans: usize, strategy: Strategy, seed: u64) -> Vec<String> {
    let model = common::model(example);
    let cell = Cell::new(&model, &Registry::default()).expect("cell");
    let run = simulate(
        &cell,
        &Scenario::team(humans, 1),
        strategy,
        seed,
        &RunOptions::default(),
    )
    .expect("run");
    assert!(
        run.report.completed,
        "{example} seed {seed} did not complete"
    );
    let trace = run.trace.join("\n");
    let report = flexteam_trace::check(&model.task, &model.conditions, &trace);
    report
        .violations
        .iter()
        .map(|v| format!("line {}: {:?} {}", v.line, v.kind, v.message))
        .collect()
}

/// Stamping, seed 70, one human: station-1 shows "a part, not stamped" twice in a correct
/// run (part-1, then part-3). The robot, not knowing part-1 was stamped and taken away,
/// took part-3 for part-1 and stamped it as `stamp-1`, done by the human long before; and
/// `stamp-3` was then never done under its name.
#[test]
fn a_repeated_state_is_not_taken_for_an_earlier_one() {
    assert_eq!(
        violations("stamping.xml", 1, Strategy::Memory, 70),
        Vec::<String>::new()
    );
}

/// Stamping, seed 27, `oracle`, two people: human-1 went to stamp part-3 as the robot
/// stamped it, and wrote `fail ... already stamped`. The checker took every agent with a
/// `fail` for a robot, so each of human-1's events was an undispatched one (12 findings).
#[test]
fn a_person_who_loses_a_race_is_still_a_person() {
    assert_eq!(
        violations("stamping.xml", 2, Strategy::Oracle, 27),
        Vec::<String>::new()
    );
}

/// Every seed of the bench's stamping runs with people: the repeated station states are
/// where an operation could be done twice.
#[test]
fn stamping_with_people_never_does_an_operation_twice() {
    for humans in [1, 2] {
        for seed in 1..=100 {
            let found = violations("stamping.xml", humans, Strategy::Memory, seed);
            assert!(found.is_empty(), "{humans} humans, seed {seed}: {found:#?}");
        }
    }
}

/// Stamping with one person: when the person carried a part on from the station (unload
/// after stamp), the robot began to look for the chain's end only after the stamp had looked
/// stuck for 3 s, and saw the last unload a median 3.4 s after it was done (seeds 1..20).
/// Starting after 1 s made it 1.8 s; watching with nothing to do, 1.1 s. It still went back
/// to the station after the part had left, since an empty station looks the same before
/// the part comes: a hand seen working there in between now tells the two apart, 0.67 s.
/// Twenty seeds were too few to hold that: sliding images onto the camera's way, which
/// leaves this inference alone, made seeds 1..20 take 1.03 s, while seeds 1..100 take
/// 0.75 s (0.70 before), and 1.59 s without the hand.
#[test]
fn the_end_of_a_chain_done_by_hand_is_seen_soon_after_it_is_done() {
    let model = common::model("stamping.xml");
    let cell = Cell::new(&model, &Registry::default()).expect("cell");
    let mut tails: Vec<f64> = (1..=100)
        .map(|seed| {
            let run = simulate(
                &cell,
                &Scenario::team(1, 1),
                Strategy::Memory,
                seed,
                &RunOptions::default(),
            )
            .expect("run");
            assert!(run.report.completed, "seed {seed} did not complete");
            let done = run
                .trace
                .iter()
                .map(|line| serde_json::from_str::<serde_json::Value>(line).expect("trace line"))
                .filter(|e| e["kind"] == "complete" && e["how"] == "executed")
                .map(|e| e["t"].as_f64().expect("event time"))
                .fold(0.0, f64::max);
            run.report.makespan_s - done
        })
        .collect();
    tails.sort_by(f64::total_cmp);
    let median = (tails[49] + tails[50]) / 2.0;
    assert!(
        median <= 0.9,
        "the run's end was seen a median {median:.2} s after the last operation was done: {tails:?}"
    );
}

/// Two robots on the stamping example, robot-1 taking `release_s` seconds to put an object
/// down: whether the run completed, and the trace checker's findings.
fn slow_release(release_s: f64, seed: u64) -> (bool, Vec<String>) {
    let model = common::model("stamping.xml");
    let cell = Cell::new(&model, &Registry::default()).expect("cell");
    let scenario = Scenario::from_toml(&format!(
        "[[robot]]\nid = \"robot-1\"\nrelease_s = {release_s}\n[[robot]]\nid = \"robot-2\"\n"
    ))
    .expect("scenario");
    let run = simulate(
        &cell,
        &scenario,
        Strategy::Memory,
        seed,
        &RunOptions::default(),
    )
    .expect("run");
    let report = flexteam_trace::check(&model.task, &model.conditions, &run.trace.join("\n"));
    let found = report
        .violations
        .iter()
        .map(|v| format!("line {}: {:?} {}", v.line, v.kind, v.message))
        .collect();
    (run.report.completed, found)
}

/// Two robots, robot-1 slow to put down (`release_s = 25`): robot-2 saw it take part-1 from
/// the input tray, and 20 s later took `load-1` for done although it had just seen the
/// station still empty; that made the empty station read as part-1 taken away again, so it
/// took `stamp-1` and `unload-1` for done too and loaded part-3 onto station-1 while robot-1
/// was still carrying part-1 to the output tray. With `release_s = 60` robot-1 then put
/// part-1 down on the station part-3 had left, and the run stalled.
#[test]
fn a_slow_robot_s_operation_is_not_taken_for_done_before_its_part_is_put_down() {
    for release_s in [25.0, 60.0] {
        let (completed, found) = slow_release(release_s, 1);
        assert!(found.is_empty(), "release_s {release_s}: {found:#?}");
        assert!(completed, "release_s {release_s}: did not complete");
    }
}

/// A run of `scenario` (TOML) on the palletizing example with `memory`.
fn run_toml(scenario: &str) -> flexteam_sim::RunReport {
    let cell = Cell::new(&common::model("palletizing.xml"), &Registry::default()).expect("cell");
    let scenario = Scenario::from_toml(scenario).expect("scenario");
    simulate(
        &cell,
        &scenario,
        Strategy::Memory,
        1,
        &RunOptions::default(),
    )
    .expect("run")
    .report
}

/// Regression: execution.md's configurable verification age could not be set: the key was
/// refused. Alone at the table, an older image is as good, and saves pictures; the default
/// is the image taken for the dispatch.
#[test]
fn the_verification_age_is_set_per_robot_and_saves_images_when_allowed() {
    let fresh = run_toml("[[robot]]\nid = \"robot-1\"\n");
    let aged = run_toml("[[robot]]\nid = \"robot-1\"\nverify_max_age_s = 5.0\n");
    assert!(fresh.completed && aged.completed);
    assert_eq!(aged.invalid_dispatches, 0, "nobody else changes the table");
    assert!(
        aged.sensor_ops < fresh.sensor_ops,
        "{} images with a 5 s age against {} with none",
        aged.sensor_ops,
        fresh.sensor_ops
    );
    for bad in ["-1.0", "11.0", "nan"] {
        let e = Scenario::from_toml(&format!(
            "[[robot]]\nid = \"robot-1\"\nverify_max_age_s = {bad}\n"
        ))
        .expect_err("refused")
        .to_string();
        assert!(
            e.contains("`verify_max_age_s` must be from 0 to 10 s"),
            "{e}"
        );
    }
}

/// A break of 1e17 s ended at once: its length in ms saturated to `u64::MAX`, and the
/// sum with the current time wrapped round (in a debug build, it panicked). The only
/// person now never comes back, and nobody else works: the run stalls.
#[test]
fn a_break_too_long_to_count_never_ends() {
    let report = run_toml("[[human]]\nid = \"h\"\n[[human.break]]\nat_s = 1.0\nfor_s = 1e17\n");
    assert!(!report.completed && report.stalled, "{report:?}");
}

/// A robot at 1e-300 m/s finished palletizing in 24 s: its travel times wrapped round as
/// the break did. It now never gets anywhere.
#[test]
fn a_robot_too_slow_to_count_never_arrives() {
    let report = run_toml("[[robot]]\nid = \"robot-1\"\nspeed = 1e-300\n");
    assert!(!report.completed && report.stalled, "{report:?}");
}

/// With `capture_s = 0` and one person, a robot that looked again where its camera stood
/// took picture after picture while no simulated time passed, so the person never moved
/// and the run never ended (the `scenario` fuzz target found it). A picture now takes at
/// least 1 ms.
#[test]
fn an_instant_camera_still_lets_time_pass() {
    let report = run_toml("[[robot]]\nid = \"robot-1\"\ncapture_s = 0.0\n[[human]]\nid = \"a\"\n");
    assert!(report.completed, "{report:?}");
}

/// Regression: lids as red as the bottles (or as grey as the table) passed `check`, and the
/// run then stalled after 120 s with nothing to say why.
#[test]
fn colours_the_camera_cannot_tell_apart_are_named_before_a_run() {
    let src = common::example("palletizing.xml");
    let warnings = |xml: &str| {
        Cell::new(&common::model_of(xml), &Registry::default())
            .expect("cell")
            .colour_warnings()
    };
    assert_eq!(warnings(&src), Vec::<String>::new());
    let red = warnings(&src.replace("color=\"#f0f0f0\"", "color=\"#c83232\""));
    assert_eq!(red.len(), 1, "{red:?}");
    assert!(
        red[0].starts_with("the camera may take object type `lid` for object type `bottle`"),
        "{red:?}"
    );
    let grey = warnings(&src.replace("color=\"#f0f0f0\"", "color=\"#787a7d\""));
    assert!(
        grey.iter().any(|w| w.contains("`lid` for the grey table")),
        "{grey:?}"
    );
}
