//! The virtual cell: driven by in-process coordinators it is `simulate`'s run; bad commands are refused; waits wake on the world; humans alone finish; coarse ticks stay valid.

mod common;

use flexteam_engine::{Command, Coordinator, RobotSpec, SensorOp};
use flexteam_model::{Registry, ValidModel};
use flexteam_sim::{
    Answer, Cell, HumanConfig, RobotAction, RunOptions, RunResult, Scenario, SimError, Strategy,
    VirtualCell, simulate,
};
use serde_json::Value;

fn generated_palletizing(bottles: usize, stamp: bool) -> ValidModel {
    let xml = flexteam_model::write::to_xml(&flexteam_model::generate::palletizing(bottles, stamp));
    flexteam_model::load(&xml, &Registry::default()).expect("valid")
}

fn coordinators(
    cell: &Cell,
    vc: &VirtualCell<'_>,
    strategy: Strategy,
) -> Vec<Box<dyn Coordinator>> {
    vc.robots()
        .iter()
        .map(|id| strategy.coordinator(cell.plan.clone(), RobotSpec::from_task(&cell.task, id)))
        .collect()
}

/// Sends a coordinator's command; `Finished` ends that robot's commands.
fn send(vc: &mut VirtualCell<'_>, robot: usize, command: Command, finished: &mut [bool]) {
    assert!(
        !matches!(command, Command::Peek { .. }),
        "memory and paper never peek"
    );
    match RobotAction::from_command(command) {
        Some(action) => vc.command(robot, action).expect("a coordinator's command"),
        None => finished[robot] = true,
    }
}

/// How the driver moves the clock.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Clock {
    /// `step`: one event at a time, each answer's command before the instant settles, as
    /// `simulate` feeds its coordinators.
    Lockstep,
    /// `advance_to(next_event_s)`: the instant settles before the commands come.
    NextEvent,
}

/// A run of `strategy`'s coordinators through a virtual cell, each answer fed back at the
/// instant it comes, until it is complete or `until_s` (where `simulate` gave up). Also
/// returns every image answered and whether every operation was done.
fn drive(
    cell: &Cell,
    scenario: &Scenario,
    strategy: Strategy,
    seed: u64,
    options: &RunOptions,
    until_s: f64,
    clock: Clock,
) -> (RunResult, Vec<Answer>, bool) {
    let mut vc = VirtualCell::new(cell, scenario, None, seed, options).expect("virtual cell");
    let mut agents = coordinators(cell, &vc, strategy);
    let mut finished = vec![false; agents.len()];
    let mut seen = Vec::new();
    assert!(vc.advance_to(0.0).expect("the start").is_empty());
    for (r, agent) in agents.iter_mut().enumerate() {
        let command = agent.next(None).expect("first command");
        send(&mut vc, r, command, &mut finished);
    }
    while !(vc.is_complete() && finished.iter().all(|f| *f)) {
        let t = match vc.next_event_s() {
            Some(t) if t <= until_s => t,
            _ => {
                vc.advance_to(until_s).expect("to the end");
                break;
            }
        };
        let answers = match clock {
            Clock::Lockstep => vc.step(),
            Clock::NextEvent => vc.advance_to(t),
        };
        for answer in answers.expect("the clock moves") {
            let r = answer.robot();
            if matches!(answer, Answer::Seen { .. }) {
                seen.push(answer.clone());
            }
            let command = agents[r]
                .next(Some(answer.into_feedback()))
                .expect("next command");
            send(&mut vc, r, command, &mut finished);
        }
    }
    let (done, of) = vc.progress();
    (vc.finish(), seen, done == of)
}

/// The trace without the `start` line, whose strategy differs, and what only a
/// coordinator can write: a robot's `complete` of an operation it saw done.
fn comparable(run: &RunResult, robots: &[String]) -> Vec<String> {
    run.trace
        .iter()
        .filter(|line| {
            let e: Value = serde_json::from_str(line).expect("a JSON line");
            let robot = e["agent"]
                .as_str()
                .is_some_and(|a| robots.iter().any(|r| r == a));
            match e["kind"].as_str() {
                Some("start") => false,
                Some("complete") => !robot || e["how"] != "observed",
                _ => true,
            }
        })
        .cloned()
        .collect()
}

/// Asserts that `simulate` and a virtual cell driven by the same coordinators make the
/// same run; returns how many dispatches it had and whether it completed.
fn assert_same_run(
    cell: &Cell,
    scenario: &Scenario,
    strategy: Strategy,
    seed: u64,
    clock: Clock,
    what: &str,
) -> (usize, bool) {
    let options = RunOptions {
        images: seed == 1,
        ..RunOptions::default()
    };
    let sim = simulate(cell, scenario, strategy, seed, &options).expect("simulate");
    let (virt, seen, all_done) = drive(
        cell,
        scenario,
        strategy,
        seed,
        &options,
        sim.report.makespan_s,
        clock,
    );
    // A run whose operations are all done but whose coordinator never knew (the paper's
    // known stall) is complete without it: external robots are not waited for.
    let mut expected = sim.report.clone();
    if all_done && !expected.completed {
        (expected.completed, expected.stalled) = (true, false);
    }
    let robots: Vec<String> = scenario.robots.iter().map(|r| r.id.clone()).collect();
    let (mut a, b) = (comparable(&sim, &robots), comparable(&virt, &robots));
    if let Some(end) = a.last_mut() {
        *end = end.replace(
            &format!(
                "\"completed\":{},\"stalled\":{}",
                sim.report.completed, sim.report.stalled
            ),
            &format!(
                "\"completed\":{},\"stalled\":{}",
                expected.completed, expected.stalled
            ),
        );
    }
    assert!(
        a.iter().any(|l| l.contains("\"kind\":\"sense\"")),
        "{what}: the robots took part"
    );
    if let Some(i) = (0..a.len().max(b.len())).find(|&i| a.get(i) != b.get(i)) {
        panic!(
            "{what}: traces differ at physical line {i}:\n simulate: {:?}\n virtual:  {:?}",
            a.get(i),
            b.get(i)
        );
    }
    let mut report = virt.report.clone();
    assert_eq!(report.strategy, "external");
    report.strategy = sim.report.strategy.clone();
    assert_eq!(report, expected, "{what}: reports differ");
    assert_eq!(virt.done, sim.done, "{what}");
    assert_eq!(virt.images.len(), sim.images.len(), "{what}");
    for (v, s) in virt.images.iter().zip(&sim.images) {
        assert!(
            (v.index, &v.agent, v.t, v.camera, &v.image)
                == (s.index, &s.agent, s.t, s.camera, &s.image),
            "{what}: image {} differs",
            s.index
        );
    }
    if options.images {
        // Each answered image is the one captured at that sensor operation.
        assert_eq!(seen.len(), sim.images.len(), "{what}");
        for (answer, captured) in seen.iter().zip(&sim.images) {
            let Answer::Seen {
                t, camera, image, ..
            } = answer
            else {
                continue;
            };
            assert!(
                (*t, *camera, image) == (captured.t, captured.camera, &captured.image),
                "{what}: the answered image {} is not the captured one",
                captured.index
            );
        }
    }
    let dispatches = a
        .iter()
        .filter(|l| l.contains("\"kind\":\"dispatch\""))
        .count();
    (dispatches, sim.report.completed)
}

#[test]
fn driven_by_coordinators_a_virtual_cell_runs_exactly_as_simulate() {
    let example = common::cell("palletizing.xml");
    let generated = Cell::new(&generated_palletizing(4, true), &Registry::default()).expect("cell");
    let (mut runs, mut dispatches, mut completed) = (0, 0, 0);
    for (name, cell) in [
        ("palletizing.xml", &example),
        ("palletizing(4, stamped)", &generated),
    ] {
        for strategy in [Strategy::Memory, Strategy::Paper] {
            for humans in 0..=2 {
                for slip in [0.0, 0.25] {
                    let mut scenario = Scenario::team(humans, 1);
                    scenario.robots[0].grasp_failure_rate = slip;
                    for seed in 1..=3 {
                        let what = format!(
                            "{name}, {strategy:?}, {humans} humans, slip {slip}, seed {seed}"
                        );
                        let (d, c) = assert_same_run(
                            cell,
                            &scenario,
                            strategy,
                            seed,
                            Clock::Lockstep,
                            &what,
                        );
                        dispatches += d;
                        completed += usize::from(c);
                        runs += 1;
                        // With one robot, no human happens to react at the very instant
                        // the robot's action ends here, so moving the clock event by event
                        // gives the same runs too. A difference here alone means such a
                        // tie, where only the lockstep is exact.
                        assert_same_run(cell, &scenario, strategy, seed, Clock::NextEvent, &what);
                    }
                }
            }
        }
    }
    assert_eq!(runs, 72);
    // The paper's algorithm stalls in some of them (its known stall with people), at the
    // same instant in both.
    assert!(
        dispatches > 0 && (36..72).contains(&completed),
        "{completed} completed"
    );
}

#[test]
fn two_robots_and_a_slipping_gripper_run_exactly_as_simulate() {
    let cell = common::cell("palletizing.xml");
    let mut scenario = Scenario::team(1, 2);
    scenario.robots[1].grasp_failure_rate = 0.3;
    let mut failed = 0;
    for seed in 1..=4 {
        let what = format!("seed {seed}");
        let (_, completed) = assert_same_run(
            &cell,
            &scenario,
            Strategy::Memory,
            seed,
            Clock::Lockstep,
            &what,
        );
        assert!(completed, "{what}");
        failed += simulate(
            &cell,
            &scenario,
            Strategy::Memory,
            seed,
            &RunOptions::default(),
        )
        .expect("run")
        .report
        .failed_dispatches;
    }
    assert!(failed > 0, "the slipping gripper failed somewhere");
}

fn command_error(vc: &mut VirtualCell<'_>, robot: usize, action: RobotAction) -> String {
    match vc.command(robot, action) {
        Err(e @ SimError::Command(_)) => e.to_string(),
        other => panic!("expected a refused command, got {other:?}"),
    }
}

/// A virtual cell whose humans that join at 0 s have started.
fn started<'c>(cell: &'c Cell, scenario: &'c Scenario, seed: u64) -> VirtualCell<'c> {
    let mut vc =
        VirtualCell::new(cell, scenario, None, seed, &RunOptions::default()).expect("cell");
    assert!(vc.advance_to(0.0).expect("the start").is_empty());
    vc
}

#[test]
fn bad_commands_are_refused_with_a_reason_and_change_nothing() {
    let cell = common::cell("palletizing.xml");
    let scenario = Scenario::team(1, 1);
    let mut vc = started(&cell, &scenario, 1);
    let before = vc.take_trace();
    let e = command_error(&mut vc, 1, RobotAction::Wait { max_s: 1.0 });
    assert!(e.contains("no robot 1"), "{e}");
    let ops = cell.plan.len();
    let e = command_error(&mut vc, 0, RobotAction::Execute { op: ops });
    assert!(e.contains(&format!("no operation {ops}")), "{e}");
    let e = command_error(
        &mut vc,
        0,
        RobotAction::Sense(SensorOp {
            camera: cell.points[0],
            positions: vec!["nowhere".to_string()],
        }),
    );
    assert!(e.contains("no position `nowhere`"), "{e}");
    let mut far = cell.points[0];
    far.x = f64::NAN;
    let e = command_error(
        &mut vc,
        0,
        RobotAction::Sense(SensorOp {
            camera: far,
            positions: Vec::new(),
        }),
    );
    assert!(e.contains("camera pose"), "{e}");
    for max_s in [f64::NAN, -1.0, f64::INFINITY] {
        let e = command_error(&mut vc, 0, RobotAction::Wait { max_s });
        assert!(e.contains("cannot wait"), "{e}");
    }
    for t in [f64::NAN, f64::INFINITY] {
        let e = vc.advance_to(t).expect_err("not a time").to_string();
        assert!(e.contains("cannot advance"), "{e}");
    }
    assert!(!vc.is_busy(0), "refused commands started nothing");
    assert!(vc.take_trace().is_empty(), "refused commands wrote nothing");
    assert!(before.iter().any(|l| l.contains("\"kind\":\"start\"")));

    vc.command(0, RobotAction::Wait { max_s: 30.0 })
        .expect("an idle robot");
    assert!(vc.is_busy(0));
    let e = command_error(&mut vc, 0, RobotAction::Execute { op: 0 });
    assert!(e.contains("still busy"), "{e}");
    assert!(
        vc.take_trace().is_empty(),
        "the refused dispatch was not traced"
    );
    assert_eq!(vc.robots(), vec!["robot-1"]);
    assert_eq!(vc.robot_index("robot-1"), Some(0));
    assert_eq!(vc.robot_index("robot-2"), None);
    assert!(!vc.is_busy(7));
}

#[test]
fn a_virtual_cell_refuses_what_simulate_refuses() {
    let cell = common::cell("palletizing.xml");
    let mut scenario = Scenario::team(1, 1);
    scenario.humans[0].prefers = vec!["no-such-type".to_string()];
    let options = RunOptions::default();
    let sim = simulate(&cell, &scenario, Strategy::Memory, 1, &options).expect_err("refused");
    let virt = VirtualCell::new(&cell, &scenario, None, 1, &options).expect_err("refused");
    assert_eq!(virt, sim);
}

/// Advances event by event until some answer comes.
fn next_answers(vc: &mut VirtualCell<'_>) -> Vec<Answer> {
    loop {
        let t = vc.next_event_s().expect("something is scheduled");
        let answers = vc.advance_to(t).expect("advance");
        if !answers.is_empty() {
            return answers;
        }
    }
}

#[test]
fn a_wait_ends_when_a_human_changes_the_table_or_at_its_deadline() {
    let cell = common::cell("palletizing.xml");
    let scenario = Scenario::team(1, 1);
    let mut vc = started(&cell, &scenario, 3);
    vc.command(0, RobotAction::Wait { max_s: 60.0 })
        .expect("wait");
    let answers = next_answers(&mut vc);
    let [Answer::Woke { robot: 0, t }] = answers[..] else {
        panic!("expected robot 0 to wake: {answers:?}");
    };
    let pick = vc
        .take_trace()
        .iter()
        .map(|l| serde_json::from_str::<Value>(l).expect("JSON"))
        .find(|e| e["kind"] == "pick")
        .expect("the human picked something");
    assert!(t > 0.0 && t < 60.0, "woke at {t}");
    assert_eq!(Some(t), pick["t"].as_f64(), "woke when the human picked");
    assert_eq!(vc.now_s(), t);
    assert!(!vc.is_busy(0));

    // Alone, nothing changes the table: the wait runs to its deadline.
    let alone = Scenario::team(0, 1);
    let mut vc = VirtualCell::new(&cell, &alone, None, 3, &RunOptions::default()).expect("cell");
    vc.advance_to(1.5).expect("advance");
    vc.command(0, RobotAction::Wait { max_s: 2.0 })
        .expect("wait");
    assert_eq!(vc.next_event_s(), Some(3.5));
    assert!(vc.advance_to(3.499).expect("advance").is_empty());
    assert_eq!(
        vc.advance_to(10.0).expect("advance"),
        vec![Answer::Woke { robot: 0, t: 3.5 }]
    );
    assert_eq!(vc.now_s(), 10.0);
    assert_eq!(vc.next_event_s(), None);
}

#[test]
fn humans_alone_finish_the_task_while_the_robot_only_waits() {
    let cell = common::cell("palletizing.xml");
    let mut scenario = Scenario::team(2, 1);
    scenario.humans[1] = HumanConfig {
        pace: 0.7,
        ..HumanConfig::new("human-2")
    };
    let mut vc = VirtualCell::new(&cell, &scenario, None, 5, &RunOptions::default()).expect("cell");
    let total = cell.plan.len();
    assert_eq!(vc.progress(), (0, total));
    assert!(!vc.is_complete());
    let mut trace = vc.take_trace();
    vc.advance_to(0.0).expect("start");
    let mut last = 0;
    let mut wakes = 0;
    while !vc.is_complete() {
        if !vc.is_busy(0) {
            vc.command(0, RobotAction::Wait { max_s: 5.0 })
                .expect("wait");
        }
        let t = vc.next_event_s().expect("the humans are working");
        for answer in vc.advance_to(t).expect("advance") {
            assert!(
                matches!(answer, Answer::Woke { robot: 0, .. }),
                "{answer:?}"
            );
            wakes += 1;
        }
        let (done, of) = vc.progress();
        assert_eq!(of, total);
        assert!(done >= last, "progress never goes back");
        last = done;
        trace.extend(vc.take_trace());
        assert!(vc.now_s() < scenario.max_time_s, "the humans finish");
    }
    assert_eq!(vc.progress(), (total, total));
    assert!(wakes > 0, "the robot was woken by the humans' work");
    let run = vc.finish();
    assert!(
        run.report.completed && !run.report.stalled,
        "{:?}",
        run.report
    );
    assert_eq!(run.report.strategy, "external");
    let by: Vec<u64> = run.report.done_by.0.iter().map(|(_, n)| *n).collect();
    assert_eq!(by[0], 0, "the robot did nothing");
    assert_eq!(by.iter().sum::<u64>(), total as u64);
    assert!(run.report.robot_time_s.idle > 0.0);
    assert_eq!(run.report.sensor_ops, 0);
    // take_trace handed out every line but `end`, which finish writes.
    assert_eq!(trace[..], run.trace[..run.trace.len() - 1]);
    assert!(trace[0].contains("\"strategy\":\"external\""));
    let end = run.trace.last().expect("end");
    assert!(
        end.contains("\"kind\":\"end\"") && end.contains("\"completed\":true"),
        "{end}"
    );
}

/// As a server driving the cell in wall-clock time: the clock moves in fixed ticks, and
/// each answer's next command arrives on the next tick.
#[test]
fn a_coordinator_answering_a_tick_late_still_completes_a_valid_run() {
    let model = common::model("palletizing.xml");
    let cell = Cell::new(&model, &Registry::default()).expect("cell");
    for (humans, seed) in [(0, 1), (1, 2), (2, 3)] {
        let scenario = Scenario::team(humans, 1);
        let mut vc =
            VirtualCell::new(&cell, &scenario, None, seed, &RunOptions::default()).expect("cell");
        let mut agents = coordinators(&cell, &vc, Strategy::Memory);
        let mut finished = vec![false];
        let mut inbox: Vec<Answer> = Vec::new();
        let first = agents[0].next(None).expect("first");
        send(&mut vc, 0, first, &mut finished);
        let mut tick = 0.0;
        while !(vc.is_complete() && finished[0]) {
            for answer in inbox.drain(..) {
                let command = agents[0].next(Some(answer.into_feedback())).expect("next");
                send(&mut vc, 0, command, &mut finished);
            }
            tick += 0.25;
            assert!(
                tick < scenario.max_time_s,
                "{humans} humans: did not finish"
            );
            inbox = vc.advance_to(tick).expect("advance");
            assert_eq!(vc.now_s(), tick);
        }
        let run = vc.finish();
        assert!(run.report.completed, "{humans} humans: {:?}", run.report);
        let report = flexteam_trace::check(&model.task, &model.conditions, &run.trace.join("\n"));
        assert!(
            report.violations.is_empty(),
            "{humans} humans: {:?}",
            report.violations
        );
    }
}
