//! Traces made by "playing" random valid models in a random topological order pass the
//! checker; mutations of them (two events swapped, a pick dropped, an object changed, the
//! file cut short) fail.

use flexteam_model::Task;
use flexteam_model::generate::{RandomOptions, random};
use flexteam_model::graph::Precedence;
use flexteam_model::template::{Conditions, Effect, Registry};
use flexteam_model::validate::{check as validate, effective_conditions};
use flexteam_trace::{Body, Event, How, Point, Saw, Seen, World, check, to_jsonl};
use proptest::prelude::*;

/// A tiny deterministic generator, so that the test needs no RNG crate.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

fn model(seed: u64) -> (Task, Vec<Conditions>) {
    let task = random(seed, &RandomOptions::default());
    let checked = validate(&task, &Registry::default());
    assert!(
        checked.is_valid(),
        "random model {seed} is invalid: {:?}",
        checked.diagnostics
    );
    let generated = checked.generated.unwrap_or_default();
    let conditions = effective_conditions(&task, &generated);
    (task, conditions)
}

/// A random topological order (Kahn's algorithm with a random pick among the ready).
fn random_order(task: &Task, rng: &mut SplitMix) -> Vec<usize> {
    let g = Precedence::new(task);
    let mut indeg: Vec<usize> = g.pred.iter().map(Vec::len).collect();
    let mut ready: Vec<usize> = (0..g.len()).filter(|&i| indeg[i] == 0).collect();
    let mut order = Vec::new();
    while !ready.is_empty() {
        let v = ready.swap_remove(rng.below(ready.len()));
        order.push(v);
        for &s in &g.succ[v] {
            indeg[s] -= 1;
            if indeg[s] == 0 {
                ready.push(s);
            }
        }
    }
    order
}

/// Plays the task: each operation by the robot (sense, dispatch, effects, complete) or by
/// the human (effects, then the robot senses and observes it), one after another.
fn play(task: &Task, conditions: &[Conditions], rng: &mut SplitMix) -> Vec<Event> {
    let registry = Registry::default();
    let mut world = World::initial(task);
    let mut t = 0.0;
    let mut events = Vec::new();
    let mut push = |t: &mut f64, body: Body| {
        events.push(Event::new(*t, body));
        *t += 0.5;
    };
    let robot = "robot-1".to_string();
    let human = "human-1".to_string();
    push(
        &mut t,
        Body::Start {
            task: task.name.clone(),
            strategy: "paper".into(),
            seed: 1,
        },
    );
    push(
        &mut t,
        Body::Join {
            agent: human.clone(),
        },
    );
    for i in random_order(task, rng) {
        let op = &task.operations[i];
        let by_robot = rng.below(3) > 0;
        let agent = if by_robot { &robot } else { &human };
        let sense = |world: &World<'_>, positions: Vec<&str>| Body::Sense {
            agent: robot.clone(),
            camera: Point { x: 0.4, y: 0.0 },
            seen: positions
                .into_iter()
                .map(|p| {
                    let (saw, stamped) = world.truth(p).unwrap_or(("unknown", false));
                    Seen {
                        position: p.to_string(),
                        saw: Saw::from(saw),
                        stamped,
                    }
                })
                .collect(),
        };
        if by_robot {
            let pre = conditions[i].pre.iter().map(|c| c.position()).collect();
            push(&mut t, sense(&world, pre));
            push(
                &mut t,
                Body::Dispatch {
                    agent: robot.clone(),
                    op: op.id.clone(),
                },
            );
        }
        let effects = registry
            .get(&op.template)
            .map(|tpl| tpl.effects(op))
            .unwrap_or_default();
        for e in effects {
            let body = match e {
                Effect::Take { object, from } => {
                    assert!(world.take(agent, object, from).is_ok());
                    Body::Pick {
                        agent: agent.clone(),
                        op: op.id.clone(),
                        object: object.into(),
                        position: from.into(),
                    }
                }
                Effect::Put { object, to } => {
                    assert!(world.put(agent, object, to).is_ok());
                    Body::Place {
                        agent: agent.clone(),
                        op: op.id.clone(),
                        object: object.into(),
                        position: to.into(),
                    }
                }
                Effect::Process { at, mark, .. } => {
                    assert!(world.process(at, mark).is_ok());
                    Body::Stamp {
                        agent: agent.clone(),
                        op: op.id.clone(),
                        position: at.into(),
                    }
                }
            };
            push(&mut t, body);
        }
        if !by_robot {
            let post = conditions[i].post.iter().map(|c| c.position()).collect();
            push(&mut t, sense(&world, post));
        }
        push(
            &mut t,
            Body::Complete {
                agent: robot.clone(),
                op: op.id.clone(),
                how: if by_robot {
                    How::Executed
                } else {
                    How::Observed
                },
            },
        );
    }
    push(
        &mut t,
        Body::Leave {
            agent: human.clone(),
        },
    );
    push(
        &mut t,
        Body::End {
            completed: true,
            stalled: false,
        },
    );
    events
}

fn text(events: &[Event]) -> String {
    to_jsonl(events).expect("events serialise")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn played_models_pass(seed in any::<u64>(), order_seed in any::<u64>()) {
        let (task, conditions) = model(seed);
        let mut rng = SplitMix(order_seed);
        let events = play(&task, &conditions, &mut rng);
        let report = check(&task, &conditions, &text(&events));
        prop_assert!(report.is_ok(), "{report}");
        prop_assert_eq!(report.stats.invalid_dispatches, 0);
        prop_assert_eq!(report.stats.seen_wrong, 0);
        let done: usize = report.stats.done_by.values().map(Vec::len).sum();
        prop_assert_eq!(done, task.operations.len());
    }

    #[test]
    fn swapping_two_events_fails(seed in any::<u64>(), order_seed in any::<u64>(), a in any::<usize>(), b in any::<usize>()) {
        let (task, conditions) = model(seed);
        let mut events = play(&task, &conditions, &mut SplitMix(order_seed));
        // Events of independent agents commute (a robot's `complete` and a human's `leave`
        // may come in either order), so a swap of any two is not always wrong. A swap of two
        // events that order the work, dispatches and physical events, always is: every
        // operation's events are followed by its `complete`, so one of the two moves past
        // a completion, a dispatch, or the pick it depends on.
        let ordering: Vec<usize> = (0..events.len())
            .filter(|&i| matches!(events[i].body, Body::Dispatch { .. } | Body::Pick { .. } | Body::Place { .. } | Body::Stamp { .. }))
            .collect();
        prop_assume!(!ordering.is_empty());
        let (i, j) = (ordering[a % ordering.len()], ordering[b % ordering.len()]);
        prop_assume!(events[i].body != events[j].body);
        // Bodies swap, times stay: the trace stays in time order, so only meaning can fail it.
        let (bi, bj) = (events[i].body.clone(), events[j].body.clone());
        events[i].body = bj;
        events[j].body = bi;
        let report = check(&task, &conditions, &text(&events));
        prop_assert!(!report.is_ok(), "swapping lines {} and {} went unnoticed", i + 1, j + 1);
    }

    #[test]
    fn dropping_a_pick_fails(seed in any::<u64>(), order_seed in any::<u64>(), k in any::<usize>()) {
        let (task, conditions) = model(seed);
        let mut events = play(&task, &conditions, &mut SplitMix(order_seed));
        let picks: Vec<usize> = (0..events.len())
            .filter(|&i| matches!(events[i].body, Body::Pick { .. }))
            .collect();
        prop_assume!(!picks.is_empty());
        let i = picks[k % picks.len()];
        events.remove(i);
        let report = check(&task, &conditions, &text(&events));
        prop_assert!(!report.is_ok(), "dropping the pick of line {} went unnoticed", i + 1);
        prop_assert!(report.violations.iter().any(|v| v.line == i + 1), "{report}");
    }

    #[test]
    fn changing_an_object_fails(seed in any::<u64>(), order_seed in any::<u64>(), k in any::<usize>(), o in any::<usize>()) {
        let (task, conditions) = model(seed);
        let mut events = play(&task, &conditions, &mut SplitMix(order_seed));
        let moves: Vec<usize> = (0..events.len())
            .filter(|&i| matches!(events[i].body, Body::Pick { .. } | Body::Place { .. }))
            .collect();
        prop_assume!(!moves.is_empty());
        let i = moves[k % moves.len()];
        let (Body::Pick { object, .. } | Body::Place { object, .. }) = &mut events[i].body else {
            unreachable!("filtered above")
        };
        let others: Vec<&str> = task.objects.iter().map(|x| x.id.as_str()).filter(|x| x != object).collect();
        *object = if others.is_empty() { "ghost".to_string() } else { others[o % others.len()].to_string() };
        let report = check(&task, &conditions, &text(&events));
        prop_assert!(!report.is_ok(), "changing the object of line {} went unnoticed", i + 1);
        prop_assert!(report.violations.iter().any(|v| v.line == i + 1), "{report}");
    }

    #[test]
    fn a_trace_cut_short_fails_at_a_line_it_has(seed in any::<u64>(), order_seed in any::<u64>(), at in any::<usize>()) {
        let (task, conditions) = model(seed);
        let full = text(&play(&task, &conditions, &mut SplitMix(order_seed)));
        let end = full.trim_end().len();
        prop_assume!(end > 0);
        // Anywhere before the last character, on a character boundary: a copy broken off
        // mid-line or between lines.
        let mut cut = at % end;
        while !full.is_char_boundary(cut) {
            cut -= 1;
        }
        let short = &full[..cut];
        let report = check(&task, &conditions, short);
        prop_assert!(!report.is_ok(), "cut after byte {} of {} went unnoticed", cut, full.len());
        let lines = short.lines().count().max(1);
        for v in &report.violations {
            prop_assert!(v.line <= lines, "line {} of {}: {}", v.line, lines, v);
        }
    }
}

#[test]
fn a_large_played_model_passes() {
    // The paper's palletizing task with 2,000 bottles: 6,000 operations, about 25,000 events.
    let task = flexteam_model::generate::palletizing(2000, true);
    let checked = validate(&task, &Registry::default());
    assert!(checked.is_valid());
    let conditions = effective_conditions(&task, &checked.generated.unwrap_or_default());
    let events = play(&task, &conditions, &mut SplitMix(7));
    let report = check(&task, &conditions, &text(&events));
    assert!(report.is_ok(), "{report}");
    assert_eq!(
        report.stats.done_by["robot-1"].len() + report.stats.done_by["human-1"].len(),
        6000
    );
}
