//! The safety property over random valid models and random teams: `memory` and `oracle` never dispatch invalidly, their traces replay cleanly, and `memory` never stalls; `paper` keeps its robot-side promise.
//!
//! Models come from `flexteam_model::generate::random` (up to 30 operations, stacks,
//! moves onto other objects, chains on one object, stamps); scenarios have 0 to 3 humans
//! with random paces (0.5 to 2), joins, leaves and breaks. Every trace is checked by the
//! independent checker (`flexteam_trace::check_with`) against the run's own figures.

use flexteam_model::generate::{RandomOptions, random};
use flexteam_model::{Condition, Registry, ValidModel};
use flexteam_sim::{Break, Cell, HumanConfig, RunOptions, RunResult, Scenario, Strategy, simulate};
use flexteam_trace::{Options, Reported};
use proptest::prelude::*;
use proptest::strategy::Strategy as _;
use serde_json::Value;
use std::collections::BTreeMap;

/// Simulated time a run may take before it counts as hung (neither completed nor stalled).
const MAX_TIME_S: f64 = 1200.0;

#[derive(Debug, Clone)]
struct Human {
    pace: f64,
    join_s: f64,
    leave_s: Option<f64>,
    breaks: Vec<(f64, f64)>,
}

fn human() -> impl proptest::strategy::Strategy<Value = Human> {
    (
        0.5f64..=2.0,
        prop_oneof![3 => Just(0.0), 1 => 0.0f64..30.0],
        prop::option::weighted(0.3, 5.0f64..90.0),
        prop::collection::vec((0.0f64..60.0, 1.0f64..25.0), 0..=2),
    )
        .prop_map(|(pace, join_s, leave, breaks)| Human {
            pace,
            join_s,
            leave_s: leave.map(|l| join_s + l),
            breaks,
        })
}

fn scenario(humans: &[Human]) -> Scenario {
    let mut s = Scenario::team(0, 1);
    s.max_time_s = MAX_TIME_S;
    for (i, h) in humans.iter().enumerate() {
        let mut c = HumanConfig::new(format!("human-{}", i + 1));
        c.pace = h.pace;
        c.join_s = h.join_s;
        c.leave_s = h.leave_s;
        c.breaks = h
            .breaks
            .iter()
            .map(|&(at_s, for_s)| Break { at_s, for_s })
            .collect();
        s.humans.push(c);
    }
    s
}

fn model(seed: u64) -> (ValidModel, Registry) {
    let registry = Registry::default();
    let task = random(seed, &RandomOptions::default());
    let xml = flexteam_model::write::to_xml(&task);
    match flexteam_model::load(&xml, &registry) {
        Ok(m) => (m, registry),
        Err(e) => panic!("random model {seed} is invalid: {e}"),
    }
}

fn run(cell: &Cell, s: &Scenario, strategy: Strategy, seed: u64) -> RunResult {
    match simulate(cell, s, strategy, seed, &RunOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("{strategy} seed {seed}: {e}"),
    }
}

/// The trace checker's verdict, with the run's own figures compared.
///
/// One known disagreement between the simulator and the checker is set aside: when a
/// robot takes an object a human was reaching for, the simulator writes the human's
/// give-up as a `fail` event, which the checker only expects from robots (it then takes
/// the human for a robot and finds all its work undispatched). A human's give-up changes
/// nothing in the world (its grasp found nothing), so those lines are left out here.
fn check(m: &ValidModel, r: &RunResult) -> Result<(), String> {
    let done_by: BTreeMap<String, u64> = r.report.done_by.0.iter().cloned().collect();
    let options = Options {
        registry: None,
        reported: Reported {
            invalid_dispatches: Some(r.report.invalid_dispatches),
            failed_dispatches: Some(r.report.failed_dispatches),
            completed: Some(r.report.completed),
            stalled: Some(r.report.stalled),
            done_by: Some(done_by),
        },
    };
    let mut text = String::new();
    for line in &r.trace {
        if !line.contains(r#""kind":"fail","agent":"human-"#) {
            text.push_str(line);
            text.push('\n');
        }
    }
    let report = flexteam_trace::check_with(&m.task, &m.conditions, &text, &options);
    if report.is_ok() {
        Ok(())
    } else {
        Err(report.to_string())
    }
}

fn fulfils(c: &Condition, saw: &str, stamped: bool) -> bool {
    match c {
        Condition::ObjectAt { object_type, .. } => saw == object_type,
        Condition::Empty { .. } => saw == "empty",
        Condition::Stamped { .. } => saw != "empty" && saw != "unknown" && stamped,
        Condition::NotStamped { .. } => saw != "empty" && saw != "unknown" && !stamped,
    }
}

/// What robot-1 did, from the trace, as the two checks below read it.
enum Step {
    /// An image: each position it showed, what was seen there and whether stamped.
    Sense(Vec<(String, String, bool)>),
    /// A dispatch of the operation at this index, with its trace line.
    Dispatch(usize, String),
    /// An action of the robot's own (a completion it executed, a failure): it changes
    /// what it saw. A completion it merely observed (in the same image) does not.
    Acted,
}

fn robot_steps(m: &ValidModel, r: &RunResult) -> Result<Vec<Step>, String> {
    let mut steps = Vec::new();
    for line in &r.trace {
        let e: Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
        if e["agent"].as_str() != Some("robot-1") {
            continue;
        }
        match e["kind"].as_str() {
            Some("sense") => {
                let seen = e["seen"].as_array().into_iter().flatten();
                steps.push(Step::Sense(
                    seen.map(|s| {
                        (
                            s["position"].as_str().unwrap_or_default().to_string(),
                            s["saw"].as_str().unwrap_or_default().to_string(),
                            s["stamped"].as_bool().unwrap_or(false),
                        )
                    })
                    .collect(),
                ));
            }
            Some("dispatch") => {
                let id = e["op"].as_str().unwrap_or_default();
                let i = m
                    .task
                    .operations
                    .iter()
                    .position(|o| o.id == id)
                    .ok_or_else(|| format!("unknown operation in {line}"))?;
                steps.push(Step::Dispatch(i, line.clone()));
            }
            Some("complete") if e["how"].as_str() == Some("observed") => {}
            Some("complete") | Some("fail") => steps.push(Step::Acted),
            _ => {}
        }
    }
    Ok(steps)
}

/// The robot-side invariant of `memory` and `verified-oracle`, from the trace: every
/// dispatch follows sightings, by the robot itself and since its previous dispatch or
/// action, that show every precondition of the operation fulfilled (the latest sighting
/// of each position).
fn robot_saw_every_precondition(m: &ValidModel, r: &RunResult) -> Result<(), String> {
    let mut since: BTreeMap<String, (String, bool)> = BTreeMap::new();
    for step in robot_steps(m, r)? {
        match step {
            Step::Sense(seen) => {
                for (position, saw, stamped) in seen {
                    since.insert(position, (saw, stamped));
                }
            }
            Step::Dispatch(i, line) => {
                for c in &m.conditions[i].pre {
                    let ok = since
                        .get(c.position())
                        .is_some_and(|(saw, stamped)| fulfils(c, saw, *stamped));
                    if !ok {
                        return Err(format!(
                            "{line}: the robot had not just seen `{c}` fulfilled (saw {:?})",
                            since.get(c.position())
                        ));
                    }
                }
                since.clear();
            }
            Step::Acted => since.clear(),
        }
    }
    Ok(())
}

/// `paper`'s own promise, from the trace (execution.md): right before each dispatch, one
/// image per precondition, in the order the model lists them, each showing its condition
/// fulfilled. Not the latest image of each position: `paper` does not look back at a
/// condition it found true, so a later image of the same place, taken for the next
/// condition, may show it changed since (see
/// `paper_dispatched_on_a_condition_a_later_image_of_its_place_no_longer_showed`).
fn paper_saw_each_precondition_in_its_own_image(
    m: &ValidModel,
    r: &RunResult,
) -> Result<(), String> {
    let mut images: Vec<(String, String, bool)> = Vec::new();
    for step in robot_steps(m, r)? {
        match step {
            Step::Sense(seen) => {
                let Ok([one]) = <[_; 1]>::try_from(seen) else {
                    return Err("an image of `paper` showed other than one position".into());
                };
                images.push(one);
            }
            Step::Dispatch(i, line) => {
                let pre = &m.conditions[i].pre;
                let Some(first) = images.len().checked_sub(pre.len()) else {
                    return Err(format!("{line}: fewer images than preconditions before it"));
                };
                for (c, (position, saw, stamped)) in pre.iter().zip(&images[first..]) {
                    if position != c.position() || !fulfils(c, saw, *stamped) {
                        return Err(format!(
                            "{line}: the image for `{c}` showed {saw:?} at {position}"
                        ));
                    }
                }
                images.clear();
            }
            Step::Acted => images.clear(),
        }
    }
    Ok(())
}

fn case() -> impl proptest::strategy::Strategy<Value = (u64, Vec<Human>, u64)> {
    (
        any::<u64>(),
        prop::collection::vec(human(), 0..=3),
        any::<u64>(),
    )
}

/// 48 cases keep CI short; `PROPTEST_CASES` asks for more (a fixed `cases` field would
/// override it, and a soak run would silently test 48).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    /// `memory` and `oracle`: no invalid dispatch, a trace the checker accepts, completed
    /// or reported stalled, and `memory` never stalls with cooperative humans.
    #[test]
    fn memory_and_oracle_never_dispatch_invalidly_and_memory_never_stalls(
        (model_seed, humans, seed) in case()
    ) {
        // Taking the top one of two objects of one type, or an object coming back to a
        // place it left, looks from above like nothing happened: with humans around, no
        // observing robot can tell that a human began such an operation, and may do it a
        // second time (the oracle too: it sees the state, not the hands). So with humans
        // the model is the first from `model_seed` on in which every operation's start
        // is visible (`Evidence::start_visible`); without humans, any model.
        let (model_seed, (m, registry)) = (model_seed..model_seed.saturating_add(200))
            .map(|k| (k, model(k)))
            .find(|(_, (m, r))| {
                humans.is_empty()
                    || Cell::new(m, r)
                        .is_ok_and(|c| c.plan.ops.iter().all(|o| o.evidence.start_visible))
            })
            .unwrap_or_else(|| (model_seed, model(model_seed)));
        let cell = Cell::new(&m, &registry).expect("cell");
        let s = scenario(&humans);
        for strategy in [Strategy::Memory, Strategy::Oracle, Strategy::VerifiedOracle] {
            let r = run(&cell, &s, strategy, seed);
            let what = format!("{strategy}, model {model_seed}, seed {seed}, {humans:?}");
            prop_assert!(r.report.completed || r.report.stalled, "{} hung", what);
            prop_assert_eq!(r.report.invalid_dispatches, 0, "{}", what);
            if let Err(why) = check(&m, &r) {
                prop_assert!(false, "{}: {}", what, why);
            }
            prop_assert!(r.report.completed || r.report.stalled, "{} hung", what);
            if strategy == Strategy::Memory {
                prop_assert!(!r.report.stalled, "{} stalled: {:?}", what, r.gave_up);
            }
        }
    }

    /// On every model, also those where an operation's start cannot be seen from above
    /// (which the test above leaves out): `oracle` never dispatches while a precondition
    /// is false; `memory` dispatches only right after its own images showed every
    /// precondition fulfilled, and every run ends, completed or reported stalled. A
    /// person can still act between two images of one verification (a target position
    /// that does not fit in the grasp image), so `memory`'s ground-truth invalid
    /// dispatches on such models are recorded, not asserted.
    #[test]
    fn on_any_model_oracle_is_safe_and_memory_dispatches_only_after_seeing_its_preconditions(
        (model_seed, humans, seed) in case()
    ) {
        let (m, registry) = model(model_seed);
        let cell = Cell::new(&m, &registry).expect("cell");
        let s = scenario(&humans);
        let what = format!("model {model_seed}, seed {seed}, {humans:?}");
        for oracle in [Strategy::Oracle, Strategy::VerifiedOracle] {
            let r = run(&cell, &s, oracle, seed);
            prop_assert_eq!(r.report.invalid_dispatches, 0, "{}, {}", oracle, what);
            prop_assert!(r.report.completed || r.report.stalled, "{} hung, {}", oracle, what);
        }
        let r = run(&cell, &s, Strategy::VerifiedOracle, seed);
        if let Err(why) = robot_saw_every_precondition(&m, &r) {
            prop_assert!(false, "verified-oracle, {}: {}", what, why);
        }
        let r = run(&cell, &s, Strategy::Memory, seed);
        if let Err(why) = robot_saw_every_precondition(&m, &r) {
            prop_assert!(false, "memory, {}: {}", what, why);
        }
        prop_assert!(r.report.completed || r.report.stalled, "memory hung, {}", what);
        #[allow(clippy::print_stderr)]
        if r.report.invalid_dispatches > 0 {
            eprintln!(
                "memory, {what}: {} invalid dispatches (ground truth)",
                r.report.invalid_dispatches
            );
        }
    }

    /// `paper` promises less: each dispatch comes right after one image per precondition,
    /// each showing its condition fulfilled (not necessarily the latest image of its
    /// place: see `paper_saw_each_precondition_in_its_own_image`). A human can still act
    /// between two of its images, so its ground-truth invalid dispatches are counted, not
    /// asserted (they are why `memory` exists).
    #[test]
    fn paper_dispatches_only_right_after_seeing_its_preconditions_invalid_ones_recorded_not_asserted(
        (model_seed, humans, seed) in case()
    ) {
        let (m, r) = run_case(model_seed, &humans, Strategy::Paper, seed);
        if let Err(why) = paper_saw_each_precondition_in_its_own_image(&m, &r) {
            prop_assert!(false, "model {}, seed {}: {}", model_seed, seed, why);
        }
        prop_assert!(r.report.completed || r.report.stalled);
        #[allow(clippy::print_stderr)]
        if r.report.invalid_dispatches > 0 {
            eprintln!(
                "paper, model {model_seed}, seed {seed}, {} humans: {} invalid dispatches (ground truth)",
                humans.len(),
                r.report.invalid_dispatches
            );
        }
    }
}

/// The model of `model_seed` and one run of `strategy` on it with `humans`: a case of the
/// properties above, or one they found, run again.
fn run_case(
    model_seed: u64,
    humans: &[Human],
    strategy: Strategy,
    seed: u64,
) -> (ValidModel, RunResult) {
    let (m, registry) = model(model_seed);
    let cell = Cell::new(&m, &registry).expect("cell");
    let r = run(&cell, &scenario(humans), strategy, seed);
    (m, r)
}

/// Found by the property test above: `verified-oracle` took its images, one of them showed
/// the target still occupied, a person cleared it during the next image, and the truth read
/// after them let it dispatch on a precondition no image had shown fulfilled.
#[test]
fn verified_oracle_dispatched_on_a_place_its_image_showed_occupied() {
    let humans = [
        Human {
            pace: 0.9805483434669959,
            join_s: 0.0,
            leave_s: None,
            breaks: vec![],
        },
        Human {
            pace: 0.5,
            join_s: 0.0,
            leave_s: None,
            breaks: vec![(0.0, 20.908646065590034)],
        },
    ];
    let (m, r) = run_case(
        12270231427846055359,
        &humans,
        Strategy::VerifiedOracle,
        15732876623907824194,
    );
    if let Err(why) = robot_saw_every_precondition(&m, &r) {
        panic!("{why}");
    }
    assert_eq!(r.report.invalid_dispatches, 0);
    assert!(r.report.completed || r.report.stalled);
}

/// Found by the property test above (20,000 cases): a person took the lid off a stamping
/// place between `paper`'s image for "a lid on top" and its image for "not stamped" there.
/// Each image showed its own condition fulfilled, so `paper`, as execution.md specifies
/// it, dispatched; the test had asked of it what only `memory` promises (the latest image
/// of the place showing every condition there), and failed a faithful run.
#[test]
fn paper_dispatched_on_a_condition_a_later_image_of_its_place_no_longer_showed() {
    let humans: Vec<Human> = [0.5258195029176131, 0.18130944667786045, 0.0]
        .into_iter()
        .map(|join_s| Human {
            pace: 0.5,
            join_s,
            leave_s: None,
            breaks: vec![],
        })
        .collect();
    let (m, r) = run_case(
        3492839972589054280,
        &humans,
        Strategy::Paper,
        12144653767578630917,
    );
    if let Err(why) = paper_saw_each_precondition_in_its_own_image(&m, &r) {
        panic!("{why}");
    }
    // The case itself: the latest image of the place showed the lid gone.
    assert!(robot_saw_every_precondition(&m, &r).is_err());
    assert!(r.report.invalid_dispatches > 0);
}
