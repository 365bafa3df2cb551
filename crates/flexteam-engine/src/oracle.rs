//! Strategy `oracle`: the robot reads the true world state at no cost; the lower bound every sensing strategy is measured against.
//!
//! It keeps I1 as `paper` does (operations whose predecessors are completed), reads the
//! truth of their conditions with [`Command::Peek`], completes whatever is done, and
//! executes an active operation chosen with the same branch bias. When a human has run a
//! chain ahead of it (the first operation is neither done nor ready), the postconditions
//! of a few levels of descendants tell it that the chain was done: an oracle must not
//! stall where `paper` does.
//!
//! `verified-oracle` is the same robot bound by `memory`'s safety rule: before each
//! dispatch it takes the images that show the operation's places (the grasp image last)
//! and reads the truth again, and dispatches only if the operation is still the one to
//! do. What it still knows for free is everything else: what people did, when the last
//! operation is done, which operation is free. Its distance from `oracle` is what the
//! safety rule costs the oracle's choices. It is not a bound on strategies that verify:
//! it chooses as `paper` does and starts its images afresh when a person takes the
//! operation meanwhile, and `memory`, which keeps a second choice in view, is faster with
//! people in four of the six bundled cells (docs/benchmarks.md).

use crate::EngineError;
use crate::plan::{Plan, Point, RobotSpec};
use crate::port::{Command, Feedback, How, Note, Observation, Outcome, SensorOp};
use crate::progress::Progress;
use crate::strategy::{Coordinator, Strategy};
use crate::views::{self, Fov};
use flexteam_model::Condition;
use std::sync::Arc;

/// How deep below a stuck operation the oracle looks for evidence that it was done.
const PROBE_DEPTH: usize = 3;
/// How long to wait when nothing is active; a simulator wakes the robot earlier on change.
const WAIT_S: f64 = 1.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Post(usize),
    Pre(usize),
    /// A descendant's postconditions, evidence for the stuck operation `of`.
    Probe {
        of: usize,
        descendant: usize,
    },
}

#[derive(Debug)]
enum State {
    Ready,
    Peeking {
        roles: Vec<(Role, usize)>,
    },
    Executing {
        op: usize,
    },
    /// Taking the images that verify `op`: the poses still to take (the next last), and
    /// what the images so far showed.
    Verifying {
        op: usize,
        poses: Vec<SensorOp>,
        shown: Vec<(String, Observation)>,
    },
    Waiting,
    Finished,
}

#[derive(Debug)]
pub struct Oracle {
    plan: Arc<Plan>,
    robot: RobotSpec,
    progress: Progress,
    state: State,
    t: f64,
    /// Takes the verification images (`verified-oracle`).
    verify: bool,
    /// The operation whose verification images were just taken.
    verified: Option<usize>,
    /// Where the arm is: the last image's pose, or the last place of the last operation.
    arm: Point,
}

impl Oracle {
    pub fn new(plan: Arc<Plan>, robot: RobotSpec) -> Oracle {
        Oracle {
            progress: Progress::new(&plan),
            arm: robot.base,
            plan,
            robot,
            state: State::Ready,
            t: 0.0,
            verify: false,
            verified: None,
        }
    }

    /// `verified-oracle`: the oracle that verifies every dispatch with images.
    pub fn verifying(plan: Arc<Plan>, robot: RobotSpec) -> Oracle {
        Oracle {
            verify: true,
            ..Oracle::new(plan, robot)
        }
    }

    /// The images showing every place and precondition of `op`, in the order they are
    /// taken: fewest, the nearest first, the one showing the first place (the grasp or
    /// the stamp) last, as `memory` must.
    fn verification(&self, op: usize) -> Vec<SensorOp> {
        let info = &self.plan.ops[op];
        let mut ids: Vec<&str> = Vec::new();
        let mut points: Vec<Point> = Vec::new();
        let places = info.places.iter().map(String::as_str);
        for p in places.chain(info.pre.iter().map(|c| c.position())) {
            if let Some(at) = self.plan.position(p).filter(|_| !ids.contains(&p)) {
                ids.push(p);
                points.push(at);
            }
        }
        let mut plan = views::plan(&points, self.arm, &Fov::default(), &self.robot);
        views::end_with(&mut plan, 0);
        plan.into_iter()
            .map(|v| SensorOp {
                camera: v.pose,
                positions: v.covers.iter().map(|&i| ids[i].to_string()).collect(),
            })
            .collect()
    }

    /// The next verification image of `op`, the last of `poses` (taken in reverse).
    fn image(
        &mut self,
        op: usize,
        mut poses: Vec<SensorOp>,
        shown: Vec<(String, Observation)>,
    ) -> Option<Command> {
        let sense = poses.pop()?;
        self.arm = sense.camera;
        self.state = State::Verifying { op, poses, shown };
        Some(Command::Sense(sense))
    }

    /// Whether the images showed every precondition of `op` fulfilled, as `memory` must
    /// see them: the truth read right after may say more, but no camera saw it.
    fn shows_ready(&self, op: usize, shown: &[(String, Observation)]) -> bool {
        self.plan.ops[op].pre.iter().all(|c| {
            shown
                .iter()
                .rev()
                .find(|(p, _)| p == c.position())
                .is_some_and(|(_, o)| o.fulfils(c))
        })
    }

    /// Whether this robot may execute `op`: in its reach, and not left to the people by a
    /// capability weight of 0.
    fn mine(&self, op: usize) -> bool {
        self.plan.robot_may_do(&self.robot, op)
    }

    fn peek(&mut self) -> Command {
        let mut roles = Vec::new();
        let mut conditions: Vec<Condition> = Vec::new();
        let frontier: Vec<usize> = self.progress.i1().collect();
        for &o in &frontier {
            let op = &self.plan.ops[o];
            roles.push((Role::Post(o), op.post.len()));
            conditions.extend(op.post.iter().cloned());
            roles.push((Role::Pre(o), op.pre.len()));
            conditions.extend(op.pre.iter().cloned());
            let mut level = op.succ.clone();
            let mut seen: Vec<usize> = Vec::new();
            for _ in 0..PROBE_DEPTH {
                let mut next = Vec::new();
                for d in level {
                    if seen.contains(&d) || self.progress.is_completed(d) {
                        continue;
                    }
                    seen.push(d);
                    let post = &self.plan.ops[d].post;
                    roles.push((
                        Role::Probe {
                            of: o,
                            descendant: d,
                        },
                        post.len(),
                    ));
                    conditions.extend(post.iter().cloned());
                    next.extend(self.plan.ops[d].succ.iter().copied());
                }
                level = next;
            }
        }
        self.state = State::Peeking { roles };
        Command::Peek { conditions }
    }

    fn decide(
        &mut self,
        roles: Vec<(Role, usize)>,
        holds: &[bool],
    ) -> Result<Option<Command>, EngineError> {
        if holds.len() != roles.iter().map(|r| r.1).sum::<usize>() {
            return Err(EngineError::Protocol(
                "the truth does not answer every condition peeked".into(),
            ));
        }
        let n = self.plan.len();
        let (mut s, mut r) = (vec![None; n], vec![None; n]);
        let mut probes: Vec<(usize, bool)> = Vec::new();
        let mut at = 0;
        for (role, len) in roles {
            let all = holds[at..at + len].iter().all(|&h| h);
            at += len;
            match role {
                // Postconditions that may hold before the operation ran prove nothing
                // (see crate::evidence): the operation is then judged not done.
                Role::Post(o) => s[o] = Some(all && self.plan.ops[o].evidence.when_ready),
                Role::Pre(o) => r[o] = Some(all),
                // A descendant with no postconditions proves nothing.
                Role::Probe { of, descendant } => probes.push((
                    of,
                    all && len > 0 && self.plan.ops[descendant].evidence.always,
                )),
            }
        }
        let t = self.t;
        let frontier: Vec<usize> = self.progress.i1().collect();
        let mut done: Vec<usize> = frontier
            .iter()
            .copied()
            .filter(|&o| s[o] == Some(true))
            .collect();
        done.sort_unstable();
        if !done.is_empty() {
            for o in done {
                self.progress.complete(&self.plan, o, How::Observed, t);
            }
            return Ok(None);
        }
        let active = |o: usize| r[o] == Some(true) && s[o] == Some(false);
        if let Some(o) = self
            .progress
            .select_among(&self.plan, |o| active(o) && self.mine(o))
        {
            if self.verify && self.verified != Some(o) {
                let mut poses = self.verification(o);
                poses.reverse();
                if let Some(cmd) = self.image(o, poses, Vec::new()) {
                    return Ok(Some(cmd));
                }
            }
            self.verified = None;
            if let Some(p) = self.plan.ops[o].places.last() {
                self.arm = self.plan.position(p).unwrap_or(self.arm);
            }
            self.state = State::Executing { op: o };
            return Ok(Some(Command::Execute { op: o }));
        }
        let mut stuck: Vec<usize> = probes
            .iter()
            .filter(|&&(of, evidence)| evidence && r[of] == Some(false))
            .map(|&(of, _)| of)
            .collect();
        stuck.sort_unstable();
        stuck.dedup();
        if !stuck.is_empty() {
            for o in stuck {
                self.progress.complete(&self.plan, o, How::Observed, t);
            }
            return Ok(None);
        }
        self.verified = None;
        self.state = State::Waiting;
        Ok(Some(Command::Wait { max_s: WAIT_S }))
    }
}

impl Coordinator for Oracle {
    fn strategy(&self) -> Strategy {
        if self.verify {
            Strategy::VerifiedOracle
        } else {
            Strategy::Oracle
        }
    }

    fn next(&mut self, feedback: Option<Feedback>) -> Result<Command, EngineError> {
        if let Some(fb) = feedback {
            self.t = fb.t();
            let state = std::mem::replace(&mut self.state, State::Ready);
            match (state, fb) {
                (State::Peeking { roles }, Feedback::Truth { holds, .. }) => {
                    if let Some(cmd) = self.decide(roles, &holds)? {
                        return Ok(cmd);
                    }
                }
                (
                    State::Executing { op },
                    Feedback::Executed {
                        op: done,
                        outcome,
                        t,
                    },
                ) => {
                    if done != op {
                        return Err(EngineError::Protocol(format!(
                            "feedback for operation {done} while {op} is executing"
                        )));
                    }
                    if outcome == Outcome::Done {
                        self.progress.complete(&self.plan, op, How::Executed, t);
                    }
                }
                (State::Waiting, Feedback::Woke { .. }) => {}
                (
                    State::Verifying {
                        op,
                        poses,
                        mut shown,
                    },
                    Feedback::Seen { seen, .. },
                ) => {
                    // A hand over a place hides it: not verified, as for `memory`; the
                    // truth is read again and the choice made afresh.
                    if seen.iter().all(|(_, o)| !o.is_unknown()) {
                        shown.extend(seen);
                        if !poses.is_empty() {
                            if let Some(cmd) = self.image(op, poses, shown) {
                                return Ok(cmd);
                            }
                        } else if self.shows_ready(op, &shown) {
                            // The truth is read again right after, at the same instant.
                            self.verified = Some(op);
                        }
                    }
                }
                (State::Finished, _) => self.state = State::Finished,
                (state, fb) => {
                    return Err(EngineError::Protocol(format!(
                        "unexpected feedback {fb:?} in state {state:?}"
                    )));
                }
            }
        } else if !matches!(self.state, State::Ready | State::Finished) {
            return Err(EngineError::Protocol(
                "the last command was not answered".into(),
            ));
        }
        if matches!(self.state, State::Finished) || self.progress.all_completed() {
            self.state = State::Finished;
            return Ok(Command::Finished);
        }
        Ok(self.peek())
    }

    fn take_notes(&mut self) -> Vec<Note> {
        self.progress.take_notes()
    }

    fn is_finished(&self) -> bool {
        matches!(self.state, State::Finished)
    }
}
