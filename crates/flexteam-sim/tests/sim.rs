//! End-to-end runs of the simulated cell: fidelity to the paper, determinism, the known stall, humans alone, robots alone, and a replay of every trace.

use flexteam_model::world::World;
use flexteam_model::{Registry, ValidModel};
use flexteam_sim::{Cell, HumanConfig, RunOptions, RunResult, Scenario, Strategy, simulate};
use serde_json::Value;
use std::path::PathBuf;

fn examples() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("examples folder")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).expect("readable example"),
            )
        })
        .collect();
    out.sort();
    assert!(out.len() >= 3, "the examples are missing");
    out
}

fn load(xml: &str) -> (ValidModel, Registry) {
    let registry = Registry::default();
    let model = flexteam_model::load(xml, &registry).expect("valid model");
    (model, registry)
}

fn palletizing(n: usize, stamp: bool) -> String {
    flexteam_model::write::to_xml(&flexteam_model::generate::palletizing(n, stamp))
}

fn run(xml: &str, scenario: &Scenario, strategy: Strategy, seed: u64) -> RunResult {
    let (model, registry) = load(xml);
    let cell = Cell::new(&model, &registry).expect("cell");
    simulate(&cell, scenario, strategy, seed, &RunOptions::default()).expect("run")
}

/// A chain on one object: a (A to B), stamp at B, b (B to C). Positions far apart, so that
/// the robot's camera is slow to get around.
const CHAIN: &str = r##"<task name="chain" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="A" x="0.3" y="-0.4"/><position id="B" x="0.6" y="0"/><position id="C" x="0.3" y="0.4"/>
  </workcell>
  <object-types><object-type id="part" color="#e0a040" size="0.06"/></object-types>
  <objects><object id="p" type="part" at="A"/></objects>
  <operations>
    <operation id="a" template="pick-and-place" object="p" from="A" to="B"/>
    <operation id="s" template="stamp" object="p" at="B"/>
    <operation id="b" template="pick-and-place" object="p" from="B" to="C"/>
  </operations>
  <precedence><edge from="a" to="s"/><edge from="s" to="b"/></precedence>
</task>"##;

/// Replays the physical events of a trace from the initial state: each must be possible,
/// and a completed run must end in the goal state. Returns the number of completions seen.
fn replay(xml: &str, r: &RunResult) -> usize {
    let (model, registry) = load(xml);
    let mut world = World::initial(&model.task);
    let agents: Vec<String> = r.report.done_by.0.iter().map(|(a, _)| a.clone()).collect();
    let holder = |a: &str| agents.iter().position(|x| x == a).expect("known agent");
    let mut last_t = 0.0;
    let mut completes = 0;
    for line in &r.trace {
        let e: Value = serde_json::from_str(line).expect("a JSON line");
        let t = e["t"].as_f64().expect("t");
        assert!(t >= last_t, "events out of time order: {line}");
        last_t = t;
        let s = |k: &str| e[k].as_str().unwrap_or_default().to_string();
        match e["kind"].as_str().expect("kind") {
            "pick" => {
                let top = world.top(&s("position")).map(str::to_string);
                assert_eq!(top.as_deref(), Some(s("object").as_str()), "{line}");
                let ty = &model.task.object(&s("object")).expect("object").object_type;
                // Take by the object's own type: the replay checks what lay on top.
                let any = model
                    .task
                    .objects
                    .iter()
                    .find(|o| &o.object_type == ty)
                    .expect("object of type");
                world
                    .apply(
                        &flexteam_model::template::Effect::Take {
                            object: &any.id,
                            from: &s("position"),
                        },
                        holder(&s("agent")),
                    )
                    .unwrap_or_else(|why| panic!("{line}: {why}"));
            }
            "place" => {
                assert_eq!(
                    world.holding(holder(&s("agent"))),
                    Some(s("object").as_str()),
                    "{line}"
                );
                world
                    .put_back(holder(&s("agent")), &s("position"))
                    .unwrap_or_else(|why| panic!("{line}: {why}"));
            }
            "stamp" => {
                let top = world
                    .top(&s("position"))
                    .expect("something to stamp")
                    .to_string();
                assert!(!world.is_stamped(&top), "{line}");
                world
                    .apply(
                        &flexteam_model::template::Effect::Process {
                            object: &top,
                            at: &s("position"),
                            mark: Some(flexteam_model::template::Mark::Stamped),
                        },
                        0,
                    )
                    .unwrap_or_else(|why| panic!("{line}: {why}"));
            }
            "complete" => completes += 1,
            _ => {}
        }
    }
    let end: Value = serde_json::from_str(r.trace.last().expect("lines")).expect("json");
    assert_eq!(end["kind"], "end");
    assert_eq!(end["completed"], r.report.completed);
    assert_eq!(end["stalled"], r.report.stalled);
    if r.report.completed {
        let goal = World::goal(&model.task, &registry, &model.order).expect("goal");
        assert_eq!(world, goal, "a completed run must end in the goal state");
    }
    completes
}

#[test]
fn fidelity_paper_alone_senses_each_condition_once() {
    let mut models: Vec<(String, String)> = examples();
    for n in 1..=4 {
        for stamp in [false, true] {
            models.push((format!("palletizing({n}, {stamp})"), palletizing(n, stamp)));
        }
    }
    for (name, xml) in &models {
        let (model, registry) = load(xml);
        let expected: usize = model
            .conditions
            .iter()
            .map(|c| c.pre.len() + c.post.len())
            .sum();
        let cell = Cell::new(&model, &registry).expect("cell");
        let r = simulate(
            &cell,
            &Scenario::team(0, 1),
            Strategy::Paper,
            1,
            &RunOptions::default(),
        )
        .expect("run");
        assert!(r.report.completed, "{name}: {:?}", r.report);
        assert_eq!(r.report.sensor_ops as usize, expected, "{name}");
        assert_eq!(r.report.images as usize, expected, "{name}");
        assert_eq!(r.report.invalid_dispatches, 0, "{name}");
        assert_eq!(r.report.failed_dispatches, 0, "{name}");
        assert_eq!(
            r.report.done_by.0[0].1 as usize,
            model.task.operations.len(),
            "{name}"
        );
        replay(xml, &r);
    }
}

#[test]
fn robots_alone_complete_every_example_safely_with_either_strategy() {
    for (name, xml) in examples() {
        // Two `paper` robots are to each other what a human is, and stall on stacks like
        // one with a human would (a known limitation); two oracles must not.
        for (strategy, robots) in [
            (Strategy::Paper, 1),
            (Strategy::Oracle, 1),
            (Strategy::Oracle, 2),
        ] {
            {
                let r = run(&xml, &Scenario::team(0, robots), strategy, 3);
                assert!(
                    r.report.completed,
                    "{name} {strategy} {robots}: {:?}",
                    r.report
                );
                assert!(!r.report.stalled);
                assert_eq!(r.report.invalid_dispatches, 0, "{name} {strategy}");
                let done: u64 = r.report.done_by.0.iter().map(|(_, n)| n).sum();
                assert_eq!(done as usize, r.report.operations, "{name}");
                if strategy == Strategy::Oracle {
                    assert_eq!(r.report.sensor_ops, 0);
                }
                replay(&xml, &r);
            }
        }
    }
}

#[test]
fn humans_alone_complete_every_example() {
    for (name, xml) in examples() {
        for humans in [1, 2] {
            let r = run(&xml, &Scenario::team(humans, 0), Strategy::Paper, 5);
            assert!(r.report.completed, "{name}: {:?}", r.report);
            assert_eq!(r.report.sensor_ops, 0);
            let completes = replay(&xml, &r);
            assert_eq!(
                completes, r.report.operations,
                "{name}: one complete per operation"
            );
        }
    }
}

#[test]
fn same_seed_same_trace_other_seed_other_trace() {
    let xml = palletizing(3, true);
    let s = Scenario::team(1, 1);
    let a = run(&xml, &s, Strategy::Paper, 11);
    let b = run(&xml, &s, Strategy::Paper, 11);
    assert_eq!(a.trace, b.trace);
    assert_eq!(a.report, b.report);
    let c = run(&xml, &s, Strategy::Paper, 12);
    assert_ne!(
        a.trace, c.trace,
        "a human's choices and pace depend on the seed"
    );
    for r in [&a, &c] {
        replay(&xml, r);
    }
}

#[test]
fn paper_stalls_on_a_chain_a_fast_human_runs_and_is_not_hung() {
    let mut s = Scenario::team(0, 1);
    let mut h = HumanConfig::new("human-1");
    h.pace = 0.5;
    s.humans.push(h);
    for seed in 1..=5 {
        let r = run(CHAIN, &s, Strategy::Paper, seed);
        assert!(r.report.stalled, "seed {seed}: {:?}", r.report);
        assert!(!r.report.completed);
        // Stopped by the stall rule, not by the time limit.
        assert!(r.report.makespan_s < 200.0, "{}", r.report.makespan_s);
        assert_eq!(r.report.done_by.0[1].1, 3, "the human did the whole chain");
        replay(CHAIN, &r);
        // The oracle, which reads the true state, sees the chain done.
        let o = run(CHAIN, &s, Strategy::Oracle, seed);
        assert!(o.report.completed, "oracle, seed {seed}: {:?}", o.report);
    }
}

#[test]
fn joins_leaves_and_breaks_follow_the_scenario() {
    let src = r#"
seed = 4
[[robot]]
id = "robot-1"
[[human]]
id = "human-1"
join_s = 2.0
leave_s = 9.0
[[human.break]]
at_s = 4.0
for_s = 3.0
[[human]]
id = "human-2"
pace = 2.0
prefers = ["lid"]
"#;
    let s = Scenario::from_toml(src).expect("scenario");
    let xml = palletizing(4, false);
    let r = run(&xml, &s, Strategy::Paper, s.seed);
    let kinds = |agent: &str, kind: &str| -> Vec<f64> {
        r.trace
            .iter()
            .filter_map(|l| serde_json::from_str::<Value>(l).ok())
            .filter(|e| e["agent"] == agent && e["kind"] == kind)
            .filter_map(|e| e["t"].as_f64())
            .collect()
    };
    assert_eq!(kinds("human-1", "join"), vec![2.0]);
    let leave = kinds("human-1", "leave");
    assert_eq!(leave.len(), 1);
    assert!(
        leave[0] >= 9.0 && leave[0] < 20.0,
        "leaves once its operation is done"
    );
    let brk = kinds("human-1", "break_start");
    assert_eq!(brk.len(), 1);
    assert!(brk[0] >= 4.0);
    // Nothing of human-1 after it left.
    assert!(kinds("human-1", "pick").iter().all(|&t| t < leave[0]));
    assert!(
        kinds("human-1", "pick")
            .iter()
            .all(|&t| t < brk[0] || t >= brk[0] + 3.0)
    );
    // human-2 prefers lids: its first operation is a lid whenever one is active, and at
    // the start none is (every lid waits for its bottle), so it starts with a bottle.
    assert_eq!(kinds("human-2", "join"), vec![0.0]);
    replay(&xml, &r);
}

#[test]
fn images_are_kept_when_asked_one_per_sensor_operation() {
    let (model, registry) = load(&palletizing(1, true));
    let cell = Cell::new(&model, &registry).expect("cell");
    let options = RunOptions {
        images: true,
        ..RunOptions::default()
    };
    let r = simulate(&cell, &Scenario::team(0, 1), Strategy::Paper, 1, &options).expect("run");
    assert_eq!(r.images.len() as u64, r.report.sensor_ops);
    assert_eq!(r.images[0].image.dimensions(), (320, 240));
}

#[test]
fn a_preference_for_something_the_task_lacks_is_refused() {
    let mut s = Scenario::team(1, 1);
    s.humans[0].prefers = vec!["lids".into()];
    let (model, registry) = load(&palletizing(1, false));
    let cell = Cell::new(&model, &registry).expect("cell");
    let e = simulate(&cell, &s, Strategy::Paper, 1, &RunOptions::default())
        .expect_err("typo in prefers");
    assert!(e.to_string().contains("lids"), "{e}");
}
