//! Sample inputs: a small hand-built timeline, a plausible trace of a stamped palletizing
//! run, and a large many-agent timeline.

#![allow(dead_code)]

use flexteam_report::{
    Activity, ActivityKind, AgentKind, AgentRow, Marker, MarkerKind, RobotTime, RunMetrics,
    Timeline,
};
use flexteam_trace::{Body, Event, How, Point, Saw, Seen};

fn act(agent: &str, start: f64, end: f64, kind: ActivityKind, label: &str) -> Activity {
    Activity {
        agent: agent.into(),
        start,
        end,
        kind,
        label: label.into(),
        failed: false,
    }
}

/// A robot and a human on a three-operation task, one failed attempt, one observation.
pub fn small() -> (Timeline, RunMetrics) {
    use ActivityKind::*;
    let timeline = Timeline {
        agents: vec![
            AgentRow {
                id: "robot-1".into(),
                kind: AgentKind::Robot,
            },
            AgentRow {
                id: "human-1".into(),
                kind: AgentKind::Human,
            },
        ],
        activities: vec![
            act("robot-1", 0.0, 2.0, Sensing, "a, b"),
            act("robot-1", 2.0, 5.0, Executing, "move"),
            act("robot-1", 5.0, 6.0, Idle, ""),
            Activity {
                failed: true,
                ..act("robot-1", 6.0, 7.0, Executing, "lid")
            },
            act("robot-1", 7.0, 9.0, Sensing, "b"),
            act("robot-1", 9.0, 12.0, Executing, "lid"),
            act("human-1", 0.0, 6.0, Absent, ""),
            act("human-1", 6.0, 8.0, HumanTask, "stamp"),
            act("human-1", 8.0, 10.0, Break, ""),
            act("human-1", 10.0, 12.0, Idle, ""),
        ],
        markers: vec![
            Marker {
                t: 7.0,
                agent: "robot-1".into(),
                kind: MarkerKind::Fail,
                label: "lid: nothing to grasp".into(),
            },
            Marker {
                t: 9.0,
                agent: "robot-1".into(),
                kind: MarkerKind::Observed,
                label: "stamp".into(),
            },
        ],
    };
    let metrics = RunMetrics {
        task: "t".into(),
        strategy: "paper".into(),
        seed: 1,
        robots: Some(1),
        humans: Some(1),
        completed: true,
        stalled: false,
        makespan_s: 12.0,
        operations: Some(3),
        done_by: [("robot-1".to_string(), 2), ("human-1".to_string(), 1)]
            .into_iter()
            .collect(),
        sensor_ops: Some(3),
        images: Some(3),
        robot_time_s: Some(RobotTime {
            executing: 7.0,
            sensing: 4.0,
            idle: 1.0,
        }),
        camera_travel_m: Some(1.25),
        failed_dispatches: Some(1),
        invalid_dispatches: Some(0),
        near_human_s: Some(0.5),
        gave_up: vec![flexteam_report::GaveUp {
            t: 8.5,
            agent: "robot-1".into(),
            op: "b<1>".into(),
            failures: 3,
            reason: "nothing to grasp".into(),
        }],
    };
    (timeline, metrics)
}

/// Builds a trace in time order from (t, body) steps written in any order.
struct Script(Vec<Event>);

impl Script {
    fn at(&mut self, t: f64, body: Body) {
        self.0.push(Event::new(t, body));
    }
    fn sense(&mut self, t: f64, position: &str, saw: &str, stamped: bool) {
        self.at(
            t,
            Body::Sense {
                agent: "robot-1".into(),
                camera: Point { x: 0.5, y: 0.0 },
                seen: vec![Seen {
                    position: position.into(),
                    saw: Saw::from(saw),
                    stamped,
                }],
            },
        );
    }
    fn robot_move(&mut self, t: f64, op: &str, object: &str, from: &str, to: &str) -> f64 {
        let r = "robot-1".to_string();
        self.at(
            t,
            Body::Dispatch {
                agent: r.clone(),
                op: op.into(),
            },
        );
        self.at(
            t + 1.3,
            Body::Pick {
                agent: r.clone(),
                op: op.into(),
                object: object.into(),
                position: from.into(),
            },
        );
        self.at(
            t + 3.5,
            Body::Place {
                agent: r.clone(),
                op: op.into(),
                object: object.into(),
                position: to.into(),
            },
        );
        self.at(
            t + 3.5,
            Body::Complete {
                agent: r,
                op: op.into(),
                how: How::Executed,
            },
        );
        t + 3.5
    }
    fn human_move(&mut self, t: f64, op: &str, object: &str, from: &str, to: &str) {
        let h = "human-1".to_string();
        self.at(
            t,
            Body::Pick {
                agent: h.clone(),
                op: op.into(),
                object: object.into(),
                position: from.into(),
            },
        );
        self.at(
            t + 2.1,
            Body::Place {
                agent: h,
                op: op.into(),
                object: object.into(),
                position: to.into(),
            },
        );
    }
    fn observed(&mut self, t: f64, op: &str) {
        self.at(
            t,
            Body::Complete {
                agent: "robot-1".into(),
                op: op.into(),
                how: How::Observed,
            },
        );
    }
}

/// A stamped palletizing run with two bottles: the robot and a human share the work, the
/// human wins a race for a lid (the robot's grasp fails), moves bottle 2 and puts its lid
/// on while the robot is busy, so `paper` stalls; the human takes a break and leaves.
pub fn palletizing_trace() -> String {
    let mut s = Script(Vec::new());
    let h = || "human-1".to_string();
    s.at(
        0.0,
        Body::Start {
            task: "palletizing-stamped".into(),
            strategy: "paper".into(),
            seed: 7,
        },
    );
    s.at(0.0, Body::Join { agent: h() });
    // Robot: bottle-1.
    s.sense(0.8, "pallet-1", "empty", false);
    s.sense(1.6, "bottle-in-1", "bottle", false);
    s.sense(2.3, "pallet-1", "empty", false);
    let t = s.robot_move(2.3, "bottle-1", "bottle-1", "bottle-in-1", "pallet-1");
    // Robot: lid-1. It checks and dispatches, but the human grasps the lid first.
    s.sense(t + 0.8, "pallet-1", "bottle", false);
    s.sense(t + 1.6, "lid-in-1", "lid", false);
    s.sense(t + 2.4, "pallet-1", "bottle", false);
    s.at(
        t + 2.4,
        Body::Dispatch {
            agent: "robot-1".into(),
            op: "lid-1".into(),
        },
    );
    s.human_move(8.4, "lid-1", "lid-1", "lid-in-1", "pallet-1");
    s.at(
        t + 3.6,
        Body::Fail {
            agent: "robot-1".into(),
            op: "lid-1".into(),
            reason: "nothing to grasp".into(),
        },
    );
    s.sense(t + 5.0, "pallet-1", "lid", false);
    s.observed(t + 5.0, "lid-1");
    // Robot: stamp-1, while the human moves bottle-2 and puts lid-2 on it unseen.
    s.sense(t + 5.8, "pallet-1", "lid", false);
    s.sense(t + 6.6, "pallet-1", "lid", false);
    s.at(
        t + 6.6,
        Body::Dispatch {
            agent: "robot-1".into(),
            op: "stamp-1".into(),
        },
    );
    s.human_move(11.0, "bottle-2", "bottle-2", "bottle-in-2", "pallet-2");
    s.human_move(13.5, "lid-2", "lid-2", "lid-in-2", "pallet-2");
    s.at(
        t + 9.4,
        Body::Stamp {
            agent: "robot-1".into(),
            op: "stamp-1".into(),
            position: "pallet-1".into(),
        },
    );
    s.at(
        t + 9.4,
        Body::Complete {
            agent: "robot-1".into(),
            op: "stamp-1".into(),
            how: How::Executed,
        },
    );
    s.at(16.0, Body::BreakStart { agent: h() });
    s.at(30.0, Body::BreakEnd { agent: h() });
    s.at(40.0, Body::Leave { agent: h() });
    // Robot: bottle-2's postcondition (a bottle on top at pallet-2) and precondition
    // (a bottle at bottle-in-2) are both false for ever: the paper's chain stall.
    let mut t = t + 10.2;
    while t < 48.0 {
        s.sense(t, "pallet-2", "lid", false);
        t += 0.9;
        s.sense(t, "bottle-in-2", "empty", false);
        t += 0.9;
    }
    s.at(
        50.0,
        Body::End {
            completed: false,
            stalled: true,
        },
    );
    s.0.sort_by(|a, b| a.t.total_cmp(&b.t));
    flexteam_trace::to_jsonl(&s.0).expect("events serialise")
}

/// `agents` agents (half robots), `per_agent` back-to-back activities each, cycling kinds.
pub fn large(agents: usize, per_agent: usize) -> (Timeline, RunMetrics) {
    let kinds = [
        ActivityKind::Sensing,
        ActivityKind::Executing,
        ActivityKind::Idle,
        ActivityKind::HumanTask,
    ];
    let mut timeline = Timeline::default();
    for a in 0..agents {
        let id = format!("agent-{a}");
        timeline.agents.push(AgentRow {
            id: id.clone(),
            kind: if a % 2 == 0 {
                AgentKind::Robot
            } else {
                AgentKind::Human
            },
        });
        let mut t = 0.0;
        for k in 0..per_agent {
            let d = 0.2 + ((k * 7 + a) % 13) as f64 * 0.1;
            timeline.activities.push(act(
                &id,
                t,
                t + d,
                kinds[k % kinds.len()],
                &format!("op-{a}-{k}"),
            ));
            if k % 97 == 0 {
                timeline.markers.push(Marker {
                    t: t + d,
                    agent: id.clone(),
                    kind: MarkerKind::Fail,
                    label: format!("op-{a}-{k}: dropped"),
                });
            }
            t += d;
        }
    }
    let end = timeline
        .activities
        .iter()
        .map(|a| a.end)
        .fold(0.0, f64::max);
    let metrics = RunMetrics {
        task: "big".into(),
        strategy: "memory".into(),
        seed: 3,
        makespan_s: end,
        ..RunMetrics::default()
    };
    (timeline, metrics)
}
