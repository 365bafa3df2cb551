//! Unit tests of `memory` against a tiny fake world: perfect perception of the asked positions, instant operations.

use super::*;
use crate::tests::perfect_sight;
use flexteam_model::world::World;
use flexteam_model::{Registry, ValidModel};

fn load(xml: &str) -> (ValidModel, Registry) {
    let registry = Registry::default();
    let model = flexteam_model::load(xml, &registry).expect("test model is valid");
    (model, registry)
}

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

/// `memory` with `cfg` for robot-1 of the model in `xml`.
fn agent(xml: &str, cfg: MemoryConfig) -> Memory {
    let (model, registry) = load(xml);
    let plan = Arc::new(Plan::new(&model, &registry).expect("plan"));
    let robot = RobotSpec::from_task(&model.task, "robot-1");
    Memory::with_config(plan, robot, cfg)
}

#[derive(Debug, Default)]
struct Run {
    finished: bool,
    images: usize,
    dispatches: usize,
    /// Every dispatch came right after an image.
    dispatched_after_image: bool,
    completed: Vec<(String, How)>,
    gave_up: Vec<String>,
}

/// Where the task's position `p` is.
fn point(agent: &Memory, p: &str) -> Point {
    agent.world.point(agent.world.index(p).expect("position"))
}

/// Drives `memory`; `fail` says whether a dispatch of an operation fails (and changes nothing).
fn drive(
    model: &ValidModel,
    registry: &Registry,
    mut world: World,
    fail: impl Fn(&str) -> bool,
) -> Run {
    let plan = Arc::new(Plan::new(model, registry).expect("plan"));
    let robot = RobotSpec::from_task(&model.task, "robot-1");
    let mut agent = Memory::new(plan.clone(), robot);
    let mut run = Run {
        dispatched_after_image: true,
        ..Run::default()
    };
    let mut feedback = None;
    let mut last_was_image = false;
    for step in 0..5000 {
        let t = step as f64;
        let cmd = agent.next(feedback.take()).expect("protocol kept");
        for note in agent.take_notes() {
            match note {
                Note::Completed { op, how, .. } => {
                    run.completed.push((plan.ops[op].id.clone(), how))
                }
                Note::GaveUp { op, .. } => run.gave_up.push(plan.ops[op].id.clone()),
                _ => {}
            }
        }
        feedback = Some(match cmd {
            Command::Finished => {
                run.finished = true;
                return run;
            }
            Command::Sense(s) => {
                run.images += 1;
                last_was_image = true;
                let seen = perfect_sight(&world, model, &s.positions);
                Feedback::Seen { t, seen }
            }
            Command::Execute { op } => {
                run.dispatches += 1;
                run.dispatched_after_image &= last_was_image;
                last_was_image = false;
                let o = &model.task.operations[op];
                let outcome = if fail(&o.id) {
                    Outcome::Failed("nothing to grasp".into())
                } else {
                    for e in registry.get(&o.template).expect("template").effects(o) {
                        world.apply(&e, 1).expect("valid dispatch");
                    }
                    Outcome::Done
                };
                Feedback::Executed { t, op, outcome }
            }
            Command::Wait { .. } => {
                last_was_image = false;
                Feedback::Woke { t }
            }
            Command::Peek { .. } => panic!("memory never peeks"),
        });
    }
    run
}

#[test]
fn alone_it_verifies_every_dispatch_with_fresh_images_and_still_needs_fewer_than_paper() {
    let (m, r) = load(&flexteam_model::write::to_xml(
        &flexteam_model::generate::palletizing(4, true),
    ));
    let run = drive(&m, &r, World::initial(&m.task), |_| false);
    assert!(run.finished);
    assert_eq!(run.dispatches, 12);
    assert!(run.dispatched_after_image);
    let plan = Plan::new(&m, &r).expect("plan");
    // The paper needs one image per condition (36 here). Memory verifies every dispatch
    // with images taken for it: one where the target fits in the grasp image, two where
    // it does not (the feeders are 0.4 m from the pallet), plus a few surveys.
    assert!(
        run.images <= 2 * run.dispatches + 3,
        "{} images",
        run.images
    );
    assert!(run.images < plan.condition_count(), "{} images", run.images);
}

#[test]
fn a_chain_done_behind_its_back_is_caught_up_from_its_end() {
    let (m, r) = load(CHAIN);
    let mut world = World::initial(&m.task);
    for id in ["a", "s", "b"] {
        let o = m.task.operation(id).expect("op");
        for e in r.get(&o.template).expect("t").effects(o) {
            world.apply(&e, 9).expect("scripted");
        }
    }
    let run = drive(&m, &r, world, |_| false);
    assert!(run.finished, "memory must not stall where paper does");
    assert_eq!(run.dispatches, 0);
    let ids: Vec<&str> = run.completed.iter().map(|(id, _)| id.as_str()).collect();
    assert_eq!(ids, ["a", "s", "b"], "ancestors first");
    assert!(run.completed.iter().all(|(_, how)| *how == How::Observed));
}

#[test]
fn a_failing_operation_is_looked_at_again_then_left_to_the_humans_after_three_failures() {
    let (m, r) = load(CHAIN);
    let run = drive(&m, &r, World::initial(&m.task), |id| id == "a");
    assert!(!run.finished, "nobody else can do it");
    // Rounds of three attempts, each round reported; between rounds the operation is left
    // to the people for a while (the stall detector of the cell ends a hopeless run).
    assert!(run.dispatches >= 3);
    assert!(run.dispatched_after_image, "each retry re-evaluated first");
    assert_eq!(run.gave_up.len(), run.dispatches / 3);
    assert!(run.gave_up.iter().all(|g| g == "a"));
}

#[test]
fn postconditions_that_held_before_prove_nothing() {
    // Moving a block onto a block: "a block on top" holds before and after.
    let xml = r##"<task name="t" format="1">
      <workcell><position id="A" x="0.3" y="0"/><position id="B" x="0.6" y="0"/></workcell>
      <object-types><object-type id="block" color="#3264c8" size="0.05"/></object-types>
      <objects><object id="x" type="block" at="A"/><object id="y" type="block" at="B"/></objects>
      <operations><operation id="m" template="pick-and-place" object="x" from="A" to="B"/></operations>
    </task>"##;
    let (m, r) = load(xml);
    let plan = Plan::new(&m, &r).expect("plan");
    assert!(!plan.ops[0].evidence.when_ready && !plan.ops[0].evidence.always);
    let run = drive(&m, &r, World::initial(&m.task), |_| false);
    assert!(run.finished);
    assert_eq!(run.completed, [("m".to_string(), How::Executed)]);
}

/// Another robot's image showing `a`'s preconditions must not make this robot dispatch
/// `a` without its own image: a shared sighting helps choose, never verifies (issue 6).
#[test]
fn a_shared_observation_never_verifies_a_dispatch() {
    let mut agent = agent(CHAIN, MemoryConfig::default());
    let seen = vec![
        (
            "A".to_string(),
            Observation::Object {
                object_type: "part".into(),
                stamped: false,
            },
        ),
        ("B".to_string(), Observation::Empty),
        ("C".to_string(), Observation::Empty),
    ];
    agent.share(seen, 0.0);
    let first = agent.next(None).expect("protocol kept");
    assert!(
        matches!(first, Command::Sense(_)),
        "dispatched on another robot's sighting: {first:?}"
    );
}

/// The answer of a still world to a sense or a wait; `None` for a dispatch.
fn still(cmd: &Command, t: f64, world: &[(String, Observation)]) -> Option<Feedback> {
    match cmd {
        Command::Sense(op) => Some(Feedback::Seen {
            t,
            seen: op
                .positions
                .iter()
                .map(|p| {
                    let o = world.iter().find(|(q, _)| q == p).map(|(_, o)| o.clone());
                    (p.clone(), o.unwrap_or(Observation::Unknown))
                })
                .collect(),
        }),
        Command::Wait { .. } => Some(Feedback::Woke { t }),
        _ => None,
    }
}

/// An operation another robot claims is not dispatched, and is considered again once the
/// claim is released.
#[test]
fn an_operation_claimed_by_another_robot_is_left_to_it() {
    let mut agent = agent(CHAIN, MemoryConfig::default());
    let a = 0;
    agent.claimed_by_other(a, true, 0.0);
    let world = [
        (
            "A".to_string(),
            Observation::Object {
                object_type: "part".into(),
                stamped: false,
            },
        ),
        ("B".to_string(), Observation::Empty),
        ("C".to_string(), Observation::Empty),
    ];
    let mut cmd = agent.next(None).expect("protocol kept");
    for step in 1..100 {
        let t = step as f64;
        if step == 50 {
            agent.claimed_by_other(a, false, t);
        }
        let Some(fb) = still(&cmd, t, &world) else {
            assert!(step > 50, "dispatched {cmd:?} while robot-2 holds it");
            assert_eq!(
                cmd,
                Command::Execute { op: a },
                "the released operation is the one to do"
            );
            return;
        };
        cmd = agent.next(Some(fb)).expect("protocol kept");
    }
    panic!("the released operation was never dispatched");
}

/// People work next to both places of an operation all the time, so beliefs there live
/// 2 s, and its two pictures are taken 3 s apart: the operation must still be believed
/// ready and dispatched (it was not: KILBRID with 2 humans left one free for 78 s).
#[test]
fn an_operation_whose_places_age_fast_near_people_is_still_dispatched() {
    const FAR: &str = r##"<task name="far" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="A" x="0.3" y="-0.4"/><position id="B" x="0.3" y="0.4"/>
    <position id="near-A" x="0.38" y="-0.4"/><position id="near-B" x="0.38" y="0.4"/>
  </workcell>
  <object-types><object-type id="part" color="#e0a040" size="0.06"/></object-types>
  <objects><object id="p" type="part" at="A"/><object id="q" type="part" at="near-A"/></objects>
  <operations>
    <operation id="a" template="pick-and-place" object="p" from="A" to="B"/>
    <operation id="c" template="pick-and-place" object="q" from="near-A" to="near-B"/>
  </operations>
  <precedence><edge from="a" to="c"/></precedence>
</task>"##;
    let mut agent = agent(FAR, MemoryConfig::default());
    let part = Observation::Object {
        object_type: "part".into(),
        stamped: false,
    };
    let world = [
        ("A".to_string(), part.clone()),
        ("B".to_string(), Observation::Empty),
        ("near-A".to_string(), part),
        ("near-B".to_string(), Observation::Empty),
    ];
    let busy: Vec<usize> = ["near-A", "near-B"]
        .iter()
        .map(|id| agent.world.index(id).expect("position"))
        .collect();
    let mut cmd = agent.next(None).expect("protocol kept");
    for step in 1..200 {
        let t = 3.0 * step as f64;
        for &p in &busy {
            agent.world.mark_activity(p, t);
        }
        let Some(fb) = still(&cmd, t, &world) else {
            assert_eq!(cmd, Command::Execute { op: 0 });
            return;
        };
        cmd = agent.next(Some(fb)).expect("protocol kept");
    }
    panic!("never dispatched: beliefs near people expired before the other picture");
}

/// A person takes the object of the robot's first choice while the robot is verifying it.
/// The images of that sweep also showed the next choice's places, so the next choice is
/// dispatched right after the image that showed the first one gone, with no image more
/// (assembly with 1 human: the robot lost the race for each plate, then started over).
#[test]
fn an_operation_lost_to_a_person_leaves_its_sweep_to_the_next_choice() {
    const TWO: &str = r##"<task name="two" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="in-1" x="0.3" y="0.35"/><position id="in-2" x="0.3" y="0.45"/>
    <position id="fixture-1" x="0.55" y="-0.08"/><position id="fixture-2" x="0.55" y="0.08"/>
  </workcell>
  <object-types><object-type id="plate" color="#3060c0" size="0.06"/></object-types>
  <objects><object id="p1" type="plate" at="in-1"/><object id="p2" type="plate" at="in-2"/></objects>
  <operations>
    <operation id="plate-1" template="pick-and-place" object="p1" from="in-1" to="fixture-1"/>
    <operation id="plate-2" template="pick-and-place" object="p2" from="in-2" to="fixture-2"/>
  </operations>
</task>"##;
    let mut agent = agent(TWO, MemoryConfig::default());
    let plan = agent.plan.clone();
    let plate = Observation::Object {
        object_type: "plate".into(),
        stamped: false,
    };
    let mut world = vec![
        ("in-1".to_string(), plate.clone()),
        ("in-2".to_string(), plate),
        ("fixture-1".to_string(), Observation::Empty),
        ("fixture-2".to_string(), Observation::Empty),
    ];
    let mut cmd = agent.next(None).expect("protocol kept");
    let mut lost = None;
    let mut images = 0;
    for step in 1..20 {
        if let Command::Execute { op } = cmd {
            assert_ne!(Some(op), lost, "dispatched the operation the person took");
            assert_eq!(
                images, 2,
                "the lost operation's images did not serve the next"
            );
            return;
        }
        if images == 0 {
            // The person takes the plate the robot set out to verify.
            let v = agent.verifying.expect("verifying its first choice");
            let from = if plan.ops[v].id == "plate-1" {
                "in-1"
            } else {
                "in-2"
            };
            world.iter_mut().find(|(p, _)| p == from).expect("place").1 = Observation::Empty;
            lost = Some(v);
        }
        images += usize::from(matches!(cmd, Command::Sense(_)));
        let fb = still(&cmd, step as f64, &world).expect("an image or a wait");
        cmd = agent.next(Some(fb)).expect("protocol kept");
    }
    panic!("the next choice was never dispatched");
}

#[test]
fn wanted_positions_keep_their_best_value_and_are_forgotten_when_cleared() {
    let mut look = Wanted::default();
    look.want(7, 1.0);
    look.want(2, 0.5);
    look.want(7, 3.0);
    look.want(7, 2.0);
    assert_eq!(look.list, vec![(7, 3.0), (2, 0.5)]);
    look.clear();
    assert!(look.list.is_empty());
    // A slot left set would make this an update of a list entry that no longer exists.
    look.want(2, 4.0);
    look.want(9, 1.0);
    assert_eq!(look.list, vec![(2, 4.0), (9, 1.0)]);
}

/// One plate to put into a fixture.
const ONE_PLATE: &str = r##"<task name="one" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="in-1" x="0.3" y="0.35"/><position id="fixture-1" x="0.55" y="-0.08"/>
  </workcell>
  <object-types><object-type id="plate" color="#3060c0" size="0.06"/></object-types>
  <objects><object id="p1" type="plate" at="in-1"/></objects>
  <operations>
    <operation id="plate-1" template="pick-and-place" object="p1" from="in-1" to="fixture-1"/>
  </operations>
</task>"##;

/// Drives a robot that finds its only operation begun by a person, whose hand is at the
/// target until `placed_at`; returns when it knew the operation done and how many images
/// it took.
fn notice_a_persons_place(cfg: MemoryConfig, placed_at: f64) -> (f64, usize) {
    let mut agent = agent(ONE_PLATE, cfg);
    let plate = Observation::Object {
        object_type: "plate".into(),
        stamped: false,
    };
    let mut t = 0.0;
    let mut images = 0;
    let mut cmd = agent.next(None).expect("protocol kept");
    while t < 60.0 {
        let fixture = if t < placed_at {
            Observation::Hand
        } else {
            plate.clone()
        };
        let world = [
            ("in-1".to_string(), Observation::Empty),
            ("fixture-1".to_string(), fixture),
        ];
        let fb = match &cmd {
            Command::Finished => return (t, images),
            Command::Sense(_) => {
                images += 1;
                t += 0.5;
                still(&cmd, t, &world)
            }
            Command::Wait { max_s } => {
                t += max_s;
                still(&cmd, t, &world)
            }
            other => panic!("nothing to do but watch, yet: {other:?}"),
        };
        cmd = agent.next(fb).expect("protocol kept");
    }
    panic!("never noticed the place");
}

/// With nothing to do but notice a person's work, the robot keeps looking instead of
/// waiting for its belief to go stale (and for a hand backoff): the last operation of a
/// task was noticed a second or more after it was done. `idle_look_after_s` spaces the
/// images when a cell wants fewer.
#[test]
fn with_nothing_to_do_it_keeps_looking_at_a_persons_work() {
    let placed_at = 3.2;
    let (noticed, _) = notice_a_persons_place(MemoryConfig::default(), placed_at);
    // The world is read as an image starts, and the image takes 0.5 s: the one under way
    // at the place misses it, the next one sees it.
    assert!(
        noticed - placed_at <= 1.0 + 1e-9,
        "noticed at {noticed} s a place done at {placed_at} s: not the next image"
    );
    let waiting = MemoryConfig {
        idle_look_after_s: f64::INFINITY,
        ..MemoryConfig::default()
    };
    let (noticed_waiting, _) = notice_a_persons_place(waiting, placed_at);
    assert!(
        noticed < noticed_waiting,
        "looking ({noticed} s) was no sooner than waiting ({noticed_waiting} s)"
    );
    let spaced = MemoryConfig {
        idle_look_after_s: 1.0,
        ..MemoryConfig::default()
    };
    let (noticed_spaced, images) = notice_a_persons_place(spaced, placed_at);
    // An image takes 0.5 s here and the next follows 1 s after it; the first two verify.
    assert!(
        images as f64 <= noticed_spaced / 1.5 + 2.0,
        "{images} images in {noticed_spaced} s"
    );
}

/// Once all that is left is to see a person finish the last operation, the image of
/// where it ends is taken from the nearest pose that shows it, not from above it: the
/// camera goes nowhere after it.
#[test]
fn waiting_for_a_persons_last_operation_the_camera_stops_where_it_first_sees_its_end() {
    let mut agent = agent(ONE_PLATE, MemoryConfig::default());
    let fov = agent.config().fov;
    // Someone has the plate in hand, on its way to the fixture.
    let world = [
        ("in-1".to_string(), Observation::Empty),
        ("fixture-1".to_string(), Observation::Empty),
    ];
    let fixture = agent
        .world
        .point(agent.world.index("fixture-1").expect("position"));
    let mut from = agent.arm;
    let mut cmd = agent.next(None).expect("protocol kept");
    let mut t = 0.0;
    for _ in 0..20 {
        if let Command::Sense(op) = &cmd {
            let begun = agent.started[agent.plan.op_index("plate-1").expect("op")];
            if begun && op.positions.iter().any(|p| p == "fixture-1") {
                let nearest = Point::new(
                    from.x.clamp(fixture.x - fov.half_x, fixture.x + fov.half_x),
                    from.y.clamp(fixture.y - fov.half_y, fixture.y + fov.half_y),
                );
                assert!(
                    op.camera.distance(nearest) < 2e-3,
                    "from {from:?} the fixture at {fixture:?} was imaged from {:?}, not {nearest:?}",
                    op.camera
                );
                assert!(op.camera.distance(fixture) > 0.05, "imaged from above it");
                return;
            }
            from = op.camera;
        }
        t += 0.5;
        cmd = agent.next(still(&cmd, t, &world)).expect("protocol kept");
    }
    panic!("never looked for the plate in the fixture");
}

/// Two parts pass one after the other through station S, far from every other place;
/// `extra` adds to the workcell and the operations.
fn through_one_station(extra_positions: &str, extra_ops: &str) -> String {
    format!(
        r##"<task name="station" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="in-1" x="0.3" y="-0.4"/><position id="in-2" x="0.4" y="-0.4"/>
    <position id="S" x="0.55" y="0"/>
    <position id="out-1" x="0.3" y="0.4"/><position id="out-2" x="0.4" y="0.4"/>
    {extra_positions}
  </workcell>
  <object-types><object-type id="part" color="#e0a040" size="0.06"/></object-types>
  <objects>
    <object id="p1" type="part" at="in-1"/><object id="p2" type="part" at="in-2"/>
  </objects>
  <operations>
    <operation id="load-1" template="pick-and-place" object="p1" from="in-1" to="S"/>
    <operation id="unload-1" template="pick-and-place" object="p1" from="S" to="out-1"/>
    <operation id="load-2" template="pick-and-place" object="p2" from="in-2" to="S"/>
    <operation id="unload-2" template="pick-and-place" object="p2" from="S" to="out-2"/>
    {extra_ops}
  </operations>
  <precedence>
    <edge from="load-1" to="unload-1"/><edge from="unload-1" to="load-2"/>
    <edge from="load-2" to="unload-2"/>
  </precedence>
</task>"##
    )
}

/// Station S seen as `first` and then empty: what the robot then knows of the first part
/// (`load-1` done, `unload-1` begun by someone).
fn after_station(xml: &str, first: Observation) -> (bool, bool) {
    let mut agent = agent(xml, MemoryConfig::default());
    agent.observe(vec![("S".to_string(), first)], 1.0);
    agent.observe(vec![("S".to_string(), Observation::Empty)], 4.0);
    let op = |id: &str| agent.plan.op_index(id).expect("op");
    (
        agent.progress.is_completed(op("load-1")),
        agent.started[op("unload-1")],
    )
}

/// Empty at first and empty again is what S shows before the first part comes and after
/// it has left: only a hand seen working there in between tells the two apart. Without
/// it the robot watched the station while the last part of the stamping example was put
/// away, the person's chain long done (stamping with 1 human, 1,000 seeds: 1.16 -> 1.13 x
/// oracle).
#[test]
fn a_hand_at_a_place_then_the_place_clear_again_proves_the_work_there_moved_on() {
    let xml = through_one_station("", "");
    assert_eq!(after_station(&xml, Observation::Hand), (true, true));
    assert_eq!(
        after_station(&xml, Observation::Empty),
        (false, false),
        "no hand, no progress"
    );
    assert_eq!(
        after_station(&xml, Observation::Unknown),
        (false, false),
        "an unclear image shows nobody at work"
    );
    // A place 5 cm from S: the hand may have been working there instead.
    let crowded = through_one_station(
        r#"<position id="T" x="0.55" y="0.05"/><position id="in-3" x="0.5" y="-0.4"/>"#,
        r#"<operation id="other" template="pick-and-place" object="p3" from="in-3" to="T"/>"#,
    )
    .replace(
        r#"<object id="p2" type="part" at="in-2"/>"#,
        r#"<object id="p2" type="part" at="in-2"/><object id="p3" type="part" at="in-3"/>"#,
    );
    assert_eq!(after_station(&crowded, Observation::Hand), (false, false));
}

/// A hand at the place an object lies, where the model has that object taken next, is a
/// person taking it: the operation is under way, so the robot neither reaches for it nor
/// looks again for its object, and looks where it goes instead. Without it the robot went
/// back to the palletizing example's lid feeder, where it had seen the hand, while the
/// person was putting the last lid on the pallet (palletizing with 2 humans, 1,000 seeds:
/// 1.235 -> 1.197 x oracle). A hand over a place things are put on proves no taking, and
/// is left to the next clear image (see the test above): taken as the put under way, it
/// kept the camera over people's work while they did it (stamping with 2 humans: near
/// people 1.01 -> 1.16 x paper).
#[test]
fn a_hand_where_an_object_is_taken_next_shows_its_operation_begun() {
    let begun_after = |xml: &str, at: &str, obs: Observation| {
        let mut agent = agent(xml, MemoryConfig::default());
        agent.observe(vec![(at.to_string(), obs)], 1.0);
        let load = agent.plan.op_index("load-1").expect("op");
        (agent.started[load], agent.dispatchable(load))
    };
    let xml = through_one_station("", "");
    assert_eq!(begun_after(&xml, "in-1", Observation::Hand), (true, false));
    assert_eq!(
        begun_after(&xml, "in-1", Observation::Unknown),
        (false, true),
        "an unclear image shows nobody at work"
    );
    assert_eq!(
        begun_after(&xml, "S", Observation::Hand),
        (false, true),
        "a hand where the part is put proves no taking"
    );
    // A place 5 cm from in-1: the hand may be taking from there instead.
    let crowded = through_one_station(
        r#"<position id="T" x="0.3" y="-0.35"/><position id="U" x="0.2" y="0.5"/>"#,
        r#"<operation id="other" template="pick-and-place" object="p3" from="T" to="U"/>"#,
    )
    .replace(
        r#"<object id="p2" type="part" at="in-2"/>"#,
        r#"<object id="p2" type="part" at="in-2"/><object id="p3" type="part" at="T"/>"#,
    );
    assert_eq!(
        begun_after(&crowded, "in-1", Observation::Hand),
        (false, true)
    );
    // The hand left the part where it was: it took nothing, and the part is free again.
    let mut robot = agent(&xml, MemoryConfig::default());
    robot.observe(vec![("in-1".to_string(), Observation::Hand)], 1.0);
    let part = Observation::Object {
        object_type: "part".into(),
        stamped: false,
    };
    robot.observe(vec![("in-1".to_string(), part)], 2.0);
    let load = robot.plan.op_index("load-1").expect("op");
    assert!(!robot.started[load] && robot.dispatchable(load));
    assert!(!robot.begun.contains(&load));
    // Nor is a hand where an object lies that is not to be taken yet a taking: what must
    // come first is not known done.
    let mut robot = agent(&xml, MemoryConfig::default());
    robot.observe(vec![("in-2".to_string(), Observation::Hand)], 1.0);
    let load_2 = robot.plan.op_index("load-2").expect("op");
    assert!(!robot.started[load_2]);
    assert!(
        !robot
            .progress
            .is_completed(robot.plan.op_index("load-1").expect("op"))
    );
}

/// Where an operation a person began should have ended is shown by the next verification
/// image once they have most likely finished it, and not while their hand is on its way
/// there; an operation said to take longer is given its duration.
#[test]
fn a_persons_operation_begun_long_ago_is_looked_for_in_the_next_image() {
    let slow = CHAIN.replace(
        r#"<operation id="b" template="pick-and-place""#,
        r#"<operation id="b" human-duration-s="9" template="pick-and-place""#,
    );
    let mut agent = agent(&slow, MemoryConfig::default());
    let id = |name: &str| agent.plan.op_index(name).expect("operation");
    let (a, b) = (id("a"), id("b"));
    let shown = |agent: &Memory, now: f64| {
        let mut also = Vec::new();
        agent.likely_done(now, &mut also);
        also
    };
    let after = agent.config().begun_shown_after_s;
    agent.begin(a, 1.0);
    assert!(
        shown(&agent, 1.0 + after - 0.1).is_empty(),
        "looked while the hand was on its way"
    );
    assert_eq!(
        shown(&agent, 1.0 + after),
        vec![point(&agent, "B")],
        "not where `a` ends"
    );
    agent.begin(b, 1.0);
    let c = point(&agent, "C");
    assert!(
        !shown(&agent, 1.0 + after).contains(&c),
        "a 9 s operation looked for after {after} s"
    );
    assert!(shown(&agent, 10.0).contains(&c), "nor after its 9 s");
}

const FOUR: &str = r##"<task name="four" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="I1" x="0.3" y="-0.45"/><position id="I2" x="0.3" y="-0.3"/>
    <position id="I3" x="0.3" y="0.3"/><position id="I4" x="0.3" y="0.45"/>
    <position id="O1" x="0.5" y="0"/><position id="O2" x="0.5" y="0.14"/>
    <position id="O3" x="0.7" y="-0.3"/><position id="O4" x="0.7" y="0.3"/>
  </workcell>
  <object-types><object-type id="part" color="#e0a040" size="0.06"/></object-types>
  <objects>
    <object id="p1" type="part" at="I1"/><object id="p2" type="part" at="I2"/>
    <object id="p3" type="part" at="I3"/><object id="p4" type="part" at="I4"/>
  </objects>
  <operations>
    <operation id="x1" template="pick-and-place" object="p1" from="I1" to="O1"/>
    <operation id="x2" template="pick-and-place" object="p2" from="I2" to="O2"/>
    <operation id="x3" template="pick-and-place" object="p3" from="I3" to="O3"/>
    <operation id="x4" template="pick-and-place" object="p4" from="I4" to="O4"/>
  </operations>
</task>"##;

/// Near the end of a run, an image also shows where an operation someone began just now
/// ends, when it can: seeing it done there ends the run with no image more. Earlier in the
/// run, the image stays where its own places put it.
#[test]
fn near_the_end_an_image_also_shows_where_a_persons_operation_ends() {
    let mut agent = agent(FOUR, MemoryConfig::default());
    let (o1, o2) = (point(&agent, "O1"), point(&agent, "O2"));
    let pose = agent.robot.camera_over(o1);
    agent.begin(agent.plan.op_index("x2").expect("operation"), 1.0);
    // Three of four operations nobody has begun: not the end yet.
    assert_eq!(agent.widen_at_the_end(pose, vec![o1]), (pose, vec![o1]));
    agent.cfg.endgame_ops = 3;
    let (moved, shown) = agent.widen_at_the_end(pose, vec![o1]);
    assert_eq!(shown, vec![o1, o2], "O2, where x2 ends, is not shown");
    assert!(agent.cfg.fov.covers(moved, o1) && agent.cfg.fov.covers(moved, o2));
}

/// A verification image also shows where another candidate starts when that costs the
/// camera little more way, and not when it would take it a long way round.
#[test]
fn an_image_glances_at_another_candidates_place_only_at_little_more_travel() {
    let mut agent = agent(FOUR, MemoryConfig::default());
    let (o1, o2) = (point(&agent, "O1"), point(&agent, "O2"));
    let plain = agent.robot.camera_over(o1);
    agent.arm = o1;
    // O2 lies 0.14 m towards I3: an image showing both is on the way there.
    let towards = Some(point(&agent, "I3"));
    let (moved, shown) = agent.glance_too(plain, (plain, vec![o1]), &[o2], towards);
    assert_eq!(shown, vec![o1, o2], "O2 not shown on the way to I3");
    assert!(agent.cfg.fov.covers(moved, o1) && agent.cfg.fov.covers(moved, o2));
    // On the way to I1, on the other side, the same image is 0.1 m out of the way.
    let away = Some(point(&agent, "I1"));
    let kept = agent.glance_too(plain, (plain, vec![o1]), &[o2], away);
    assert_eq!(kept, (plain, vec![o1]), "widened a long way round");
    agent.cfg.glance_detour_m = 0.2;
    let (_, shown) = agent.glance_too(plain, (plain, vec![o1]), &[o2], away);
    assert_eq!(shown, vec![o1, o2], "not widened within 0.2 m more way");
}

/// Someone took part 1 from in-1 at 1 s: whether `load-1` is taken for done at 30 s, after
/// images at `looks` showed S still empty and out-1 too (so that S is not empty again
/// because `unload-1` took the part away).
fn load_1_done_at_30_s(looks: &[f64]) -> bool {
    let mut robot = agent(&through_one_station("", ""), MemoryConfig::default());
    robot.observe(vec![("in-1".to_string(), Observation::Empty)], 1.0);
    let load = robot.plan.op_index("load-1").expect("op");
    assert!(robot.started[load], "the part's leaving shows load-1 begun");
    for &t in looks {
        robot.observe(vec![("S".to_string(), Observation::Empty)], t);
        robot.observe(vec![("out-1".to_string(), Observation::Empty)], t + 0.5);
    }
    assert!(robot.config().begun_done_after_s < 29.0);
    robot.t = 30.0;
    robot.decide();
    robot.progress.is_completed(load)
}

/// Another robot, slow to put down (`release_s = 25`), was still carrying its part when
/// this one took the operation for done 20 s after it began, though it had seen the
/// station still empty since: it then read the empty station as the part taken away
/// again, and loaded the next part there while the first was still in the other's
/// gripper. The bound now counts from the last image that showed the part not there yet;
/// with none, from the start, so that an end out of sight cannot hold the robot for ever.
#[test]
fn an_operation_seen_unfinished_is_not_taken_for_done_however_long_it_takes() {
    assert!(!load_1_done_at_30_s(&[2.0, 15.0, 25.0]));
    assert!(load_1_done_at_30_s(&[]));
    assert!(load_1_done_at_30_s(&[2.0, 5.0]), "not looked at for 25 s");
}
