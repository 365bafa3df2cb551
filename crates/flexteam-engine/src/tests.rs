//! Unit tests of the strategies against a tiny fake world: perfect perception, instant operations, scripted humans.

use super::*;
use flexteam_model::world::World;
use flexteam_model::{Registry, ValidModel};
use std::sync::Arc;

fn model(xml: &str) -> (ValidModel, Registry) {
    let registry = Registry::default();
    let model = flexteam_model::load(xml, &registry).expect("test model is valid");
    (model, registry)
}

fn palletizing(n: usize, stamp: bool) -> (ValidModel, Registry) {
    model(&flexteam_model::write::to_xml(
        &flexteam_model::generate::palletizing(n, stamp),
    ))
}

/// A chain on one object: a (A to B), stamp at B, b (B to C).
const CHAIN: &str = r##"<task name="chain" format="1">
  <workcell>
    <position id="A" x="0.3" y="-0.3"/><position id="B" x="0.5" y="0"/><position id="C" x="0.3" y="0.3"/>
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

/// What a camera with perfect perception sees at `positions` in `world`.
pub(crate) fn perfect_sight(
    world: &World,
    model: &ValidModel,
    positions: &[String],
) -> Vec<(String, Observation)> {
    positions
        .iter()
        .map(|p| {
            let obs = match world.top(p) {
                None => Observation::Empty,
                Some(o) => Observation::Object {
                    object_type: model
                        .task
                        .object(o)
                        .map(|x| x.object_type.clone())
                        .unwrap_or_default(),
                    stamped: world.is_stamped(o),
                },
            };
            (p.clone(), obs)
        })
        .collect()
}

/// What one fake run did.
#[derive(Debug, Default)]
struct Run {
    finished: bool,
    senses: usize,
    /// (op id, "executed" | "observed" | "failed").
    log: Vec<(String, &'static str)>,
    sensed: Vec<String>,
    /// The robot's commands in order, but for peeks: the positions of each image, or the
    /// operation of each dispatch (`None` for a wait).
    trail: Vec<Trail>,
}

#[derive(Debug, Clone, PartialEq)]
enum Trail {
    Image(Vec<String>),
    Dispatch(usize),
    Wait,
}

/// Drives a coordinator against `world`; before every command is carried out, `human`
/// may change the world (it is told how many commands were carried out so far).
fn drive(
    strategy: Strategy,
    model: &ValidModel,
    registry: &Registry,
    mut world: World,
    max_steps: usize,
    mut human: impl FnMut(usize, &mut World),
) -> Run {
    let plan = Arc::new(Plan::new(model, registry).expect("plan"));
    let robot = RobotSpec::from_task(&model.task, "robot-1");
    let mut agent = strategy.coordinator(plan.clone(), robot);
    let mut run = Run::default();
    let mut feedback = None;
    for step in 0..max_steps {
        let t = step as f64;
        let cmd = agent.next(feedback.take()).expect("protocol kept");
        for note in agent.take_notes() {
            if let Note::Completed { op, how, .. } = note {
                run.log.push((plan.ops[op].id.clone(), how.as_str()));
            }
        }
        human(step, &mut world);
        feedback = Some(match cmd {
            Command::Finished => {
                run.finished = true;
                return run;
            }
            Command::Sense(s) => {
                run.senses += 1;
                run.sensed.extend(s.positions.iter().cloned());
                run.trail.push(Trail::Image(s.positions.clone()));
                let seen = perfect_sight(&world, model, &s.positions);
                Feedback::Seen { t, seen }
            }
            Command::Execute { op } => {
                run.trail.push(Trail::Dispatch(op));
                let o = &model.task.operations[op];
                let template = registry.get(&o.template).expect("template");
                let mut outcome = Outcome::Done;
                for e in template.effects(o) {
                    if let Err(why) = world.apply(&e, 1) {
                        outcome = Outcome::Failed(why.to_string());
                        run.log.push((o.id.clone(), "failed"));
                        break;
                    }
                }
                Feedback::Executed { t, op, outcome }
            }
            Command::Peek { conditions } => Feedback::Truth {
                t,
                holds: conditions.iter().map(|c| world.holds(c)).collect(),
            },
            Command::Wait { .. } => {
                run.trail.push(Trail::Wait);
                Feedback::Woke { t }
            }
        });
    }
    run
}

/// Drives a coordinator with nobody else in the cell.
fn alone(strategy: Strategy, model: &ValidModel, registry: &Registry) -> Run {
    let world = World::initial(&model.task);
    drive(strategy, model, registry, world, 10_000, |_, _| {})
}

fn apply_op(model: &ValidModel, registry: &Registry, world: &mut World, id: &str, holder: usize) {
    let o = model.task.operation(id).expect("op");
    for e in registry.get(&o.template).expect("template").effects(o) {
        world.apply(&e, holder).expect("scripted op applies");
    }
}

#[test]
fn paper_alone_senses_every_condition_once_and_goes_depth_first() {
    let (m, r) = palletizing(3, true);
    let run = alone(Strategy::Paper, &m, &r);
    assert!(run.finished);
    let plan = Plan::new(&m, &r).expect("plan");
    assert_eq!(run.senses, plan.condition_count());
    let order: Vec<&str> = run.log.iter().map(|(id, _)| id.as_str()).collect();
    assert_eq!(
        order,
        [
            "bottle-1", "lid-1", "stamp-1", "bottle-2", "lid-2", "stamp-2", "bottle-3", "lid-3",
            "stamp-3"
        ]
    );
    assert!(run.log.iter().all(|(_, how)| *how == "executed"));
    // P senses post first, then pre in the order listed.
    assert_eq!(
        &run.sensed[..3],
        ["pallet-1", "bottle-in-1", "pallet-1"].map(String::from)
    );
}

#[test]
fn paper_observes_what_a_human_did_and_catches_up() {
    let (m, r) = palletizing(1, false);
    // The human holds the bottle while the robot checks it (execution phase, then one
    // monitoring round), puts it down, and puts the lid on right after the robot saw the
    // bottle: catch-up then sees the lid without an execution phase in between.
    let run = drive(
        Strategy::Paper,
        &m,
        &r,
        World::initial(&m.task),
        1000,
        |step, w| {
            let o = m.task.operation("bottle-1").expect("op");
            let effects = r.get(&o.template).expect("t").effects(o);
            match step {
                0 => {
                    w.apply(&effects[0], 9).expect("take");
                }
                3 => {
                    w.apply(&effects[1], 9).expect("put");
                }
                5 => apply_op(&m, &r, w, "lid-1", 9),
                _ => {}
            }
        },
    );
    assert!(run.finished);
    assert_eq!(
        run.log,
        vec![
            ("bottle-1".to_string(), "observed"),
            ("lid-1".to_string(), "observed")
        ]
    );
}

#[test]
fn a_failed_dispatch_goes_to_the_end_of_i2_and_is_retried() {
    let (m, r) = palletizing(1, false);
    // Between the robot's check and its grasp (step 3 is the dispatch) the human takes the bottle,
    // and puts it back a little later.
    let run = drive(
        Strategy::Paper,
        &m,
        &r,
        World::initial(&m.task),
        1000,
        |step, w| {
            let o = m.task.operation("bottle-1").expect("op");
            let take = r.get(&o.template).expect("t").effects(o)[0].clone();
            if step == 3 {
                w.apply(&take, 9).expect("take");
            }
            if step == 6 {
                w.put_back(9, "bottle-in-1").expect("put back");
            }
        },
    );
    assert!(run.finished);
    assert_eq!(run.log[0], ("bottle-1".to_string(), "failed"));
    assert_eq!(run.log[1], ("bottle-1".to_string(), "executed"));
}

#[test]
fn paper_stalls_on_a_chain_done_behind_its_back_and_the_oracle_does_not() {
    let (m, r) = model(CHAIN);
    let mut world = World::initial(&m.task);
    for id in ["a", "s", "b"] {
        apply_op(&m, &r, &mut world, id, 9);
    }
    let run = drive(Strategy::Paper, &m, &r, world.clone(), 2000, |_, _| {});
    assert!(!run.finished, "paper cannot see a chain it missed");
    assert!(run.log.is_empty());
    let oracle = drive(Strategy::Oracle, &m, &r, world, 2000, |_, _| {});
    assert!(oracle.finished);
    assert_eq!(oracle.log.len(), 3);
    assert!(oracle.log.iter().all(|(_, how)| *how == "observed"));
}

#[test]
fn oracle_alone_executes_everything_without_sensing() {
    let (m, r) = palletizing(2, true);
    let run = alone(Strategy::Oracle, &m, &r);
    assert!(run.finished);
    assert_eq!(run.senses, 0);
    assert_eq!(run.log.len(), 6);
    assert!(run.log.iter().all(|(_, how)| *how == "executed"));
}

/// `verified-oracle` dispatches only right after images that show every place of the
/// operation, the one it starts at (the grasp, or the stamp) in the last of them; alone,
/// it still does everything itself.
#[test]
fn verified_oracle_images_every_place_of_an_operation_right_before_dispatching_it() {
    let (m, r) = palletizing(2, true);
    let plan = Plan::new(&m, &r).expect("plan");
    let run = alone(Strategy::VerifiedOracle, &m, &r);
    assert!(run.finished);
    assert_eq!(run.log.len(), 6);
    assert!(run.log.iter().all(|(_, how)| *how == "executed"));
    let mut dispatches = 0;
    for (i, step) in run.trail.iter().enumerate() {
        let Trail::Dispatch(op) = *step else {
            continue;
        };
        dispatches += 1;
        let images: Vec<&Vec<String>> = run.trail[..i]
            .iter()
            .rev()
            .map_while(|s| match s {
                Trail::Image(shown) => Some(shown),
                _ => None,
            })
            .collect();
        let places = &plan.ops[op].places;
        let id = &plan.ops[op].id;
        assert!(
            images.first().is_some_and(|last| last.contains(&places[0])),
            "{id} dispatched without an image of {} last",
            places[0]
        );
        for p in places {
            assert!(
                images.iter().any(|shown| shown.contains(p)),
                "{id} dispatched without an image of {p}"
            );
        }
    }
    assert_eq!(dispatches, 6);
}

#[test]
fn unknown_fulfils_nothing() {
    use flexteam_model::Condition;
    let p = || "p".to_string();
    for c in [
        Condition::Empty { position: p() },
        Condition::NotStamped { position: p() },
        Condition::Stamped { position: p() },
        Condition::ObjectAt {
            position: p(),
            object_type: "lid".into(),
        },
    ] {
        assert!(!Observation::Unknown.fulfils(&c), "{c:?}");
        assert!(!Observation::Hand.fulfils(&c), "{c:?}");
    }
    let lid = Observation::Object {
        object_type: "lid".into(),
        stamped: false,
    };
    assert!(lid.fulfils(&Condition::NotStamped { position: p() }));
    assert!(!lid.fulfils(&Condition::Empty { position: p() }));
}

#[test]
fn feedback_out_of_turn_is_a_protocol_error() {
    let (m, r) = palletizing(1, false);
    let plan = Arc::new(Plan::new(&m, &r).expect("plan"));
    let mut agent = Strategy::Paper.coordinator(plan, RobotSpec::from_task(&m.task, "robot-1"));
    assert!(matches!(agent.next(None), Ok(Command::Sense(_))));
    assert!(agent.next(None).is_err());
    let bogus = Feedback::Executed {
        t: 1.0,
        op: 0,
        outcome: Outcome::Done,
    };
    assert!(agent.next(Some(bogus)).is_err());
}

#[test]
fn strategies_parse_by_name() {
    assert_eq!("paper".parse::<Strategy>(), Ok(Strategy::Paper));
    assert_eq!("oracle".parse::<Strategy>(), Ok(Strategy::Oracle));
    assert_eq!(
        "verified-oracle".parse::<Strategy>(),
        Ok(Strategy::VerifiedOracle)
    );
    assert_eq!("memory".parse::<Strategy>(), Ok(Strategy::Memory));
    assert!("bogus".parse::<Strategy>().is_err());
}
