//! Strategy `paper`: the paper's algorithm exactly as execution.md writes it, with memoryless perception.
//!
//! ```text
//! loop until I1 and I2 are empty:
//!   execution phase, while I1 is not empty:
//!     o = select(I1)
//!     if S(o):   complete(o)
//!     elif R(o): dispatch(o); on success complete(o), on failure move o to the end of I2
//!     else:      move o from I1 to the end of I2
//!   monitoring phase, while I1 is empty and I2 is not empty:
//!     o = I2.first()
//!     if S(o):   complete(o); catch_up(o)
//!     elif R(o): move o back to I1
//!     else:      move o to the end of I2
//! ```
//!
//! P issues one sensor operation per condition instance, in the order listed, camera over
//! the condition's position, and stops at the first false one. Each suspension point of
//! the loop above is a state of [`Paper`], resumed by the feedback to its command.

use crate::EngineError;
use crate::perception::{Memoryless, Verdict};
use crate::plan::{Plan, RobotSpec};
use crate::port::{Command, Feedback, How, Note, Outcome};
use crate::progress::Progress;
use crate::strategy::{Coordinator, Strategy};
use std::sync::Arc;

/// Which evaluation of the loop is in progress, i.e. where to continue with its result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Purpose {
    /// Execution phase, S(o).
    ExecS,
    /// Execution phase, R(o).
    ExecR,
    /// Monitoring phase, S(o) of I2's first.
    MonS,
    /// Monitoring phase, R(o).
    MonR,
    /// catch_up: S(s) of a successor just added to I1.
    CatchUp,
}

#[derive(Debug)]
enum State {
    /// Deciding what to do next.
    Ready,
    /// Evaluating P over a condition set; a sensor operation may be outstanding.
    Evaluating {
        purpose: Purpose,
        op: usize,
    },
    /// A task operation is dispatched and not answered yet.
    Executing {
        op: usize,
    },
    Finished,
}

/// The paper's coordination agent for one robot.
#[derive(Debug)]
pub struct Paper {
    plan: Arc<Plan>,
    robot: RobotSpec,
    progress: Progress,
    state: State,
    p: Memoryless,
    /// catch_up's pending successors, depth first (next on top).
    catch_up: Vec<usize>,
    t: f64,
}

impl Paper {
    pub fn new(plan: Arc<Plan>, robot: RobotSpec) -> Paper {
        Paper {
            progress: Progress::new(&plan),
            p: Memoryless::default(),
            plan,
            robot,
            state: State::Ready,
            catch_up: Vec::new(),
            t: 0.0,
        }
    }

    pub fn progress(&self) -> &Progress {
        &self.progress
    }

    fn start_eval(&mut self, purpose: Purpose, op: usize) {
        let conditions = match purpose {
            Purpose::ExecR | Purpose::MonR => self.plan.ops[op].pre.clone(),
            _ => self.plan.ops[op].post.clone(),
        };
        self.p.start(conditions);
        self.state = State::Evaluating { purpose, op };
    }

    /// Pushes catch-up candidates so that the lowest file index is checked first.
    fn push_catch_up(&mut self, added: Vec<usize>) {
        self.catch_up.extend(added.into_iter().rev());
    }

    /// Continues the loop with the result of an evaluation.
    fn finish(&mut self, purpose: Purpose, op: usize, result: bool) -> Option<Command> {
        self.state = State::Ready;
        let t = self.t;
        match (purpose, result) {
            (Purpose::ExecS, true) => {
                self.progress.complete(&self.plan, op, How::Observed, t);
            }
            (Purpose::ExecS, false) => self.start_eval(Purpose::ExecR, op),
            (Purpose::ExecR, true) => {
                let reachable = self.plan.reaches_all(&self.robot, op);
                if reachable {
                    self.state = State::Executing { op };
                    return Some(Command::Execute { op });
                }
                // Out of this robot's reach: someone else has to do it, as if in progress.
                self.progress.defer(op, t);
            }
            (Purpose::ExecR, false) => self.progress.defer(op, t),
            (Purpose::MonS, true) => {
                let added = self.progress.complete(&self.plan, op, How::Observed, t);
                self.push_catch_up(added);
            }
            (Purpose::MonS, false) => self.start_eval(Purpose::MonR, op),
            (Purpose::MonR, true) => self.progress.retry(op, t),
            (Purpose::MonR, false) => self.progress.defer(op, t),
            (Purpose::CatchUp, true) => {
                let added = self.progress.complete(&self.plan, op, How::Observed, t);
                self.push_catch_up(added);
            }
            (Purpose::CatchUp, false) => {}
        }
        None
    }

    fn advance(&mut self) -> Result<Command, EngineError> {
        // Every pass either returns or strictly advances an evaluation or the task's progress,
        // so the loop ends; the bound guards against a bug turning it into a hang.
        for _ in 0..(16 * self.plan.len() + 1024) {
            match self.state {
                State::Finished => return Ok(Command::Finished),
                State::Executing { op } => {
                    return Err(EngineError::Protocol(format!(
                        "operation {} is still executing",
                        self.plan.ops[op].id
                    )));
                }
                State::Evaluating { purpose, op } => match self.p.next(&self.plan, &self.robot) {
                    Verdict::Ask(sense) => return Ok(Command::Sense(sense)),
                    Verdict::Done(result) => {
                        if let Some(cmd) = self.finish(purpose, op, result) {
                            return Ok(cmd);
                        }
                    }
                },
                State::Ready => {
                    if let Some(s) = self.catch_up.pop() {
                        if self.progress.in_i1(s) {
                            self.start_eval(Purpose::CatchUp, s);
                        }
                    } else if let Some(o) = self.progress.select(&self.plan) {
                        self.start_eval(Purpose::ExecS, o);
                    } else if let Some(o) = self.progress.i2_first() {
                        self.start_eval(Purpose::MonS, o);
                    } else {
                        self.state = State::Finished;
                    }
                }
            }
        }
        Err(EngineError::Protocol(
            "the coordination loop made no progress".into(),
        ))
    }
}

impl Coordinator for Paper {
    fn strategy(&self) -> Strategy {
        Strategy::Paper
    }

    fn next(&mut self, feedback: Option<Feedback>) -> Result<Command, EngineError> {
        if let Some(fb) = feedback {
            self.t = fb.t();
            match (&self.state, fb) {
                (State::Evaluating { .. }, Feedback::Seen { seen, .. }) => self.p.answer(&seen)?,
                (
                    State::Executing { op },
                    Feedback::Executed {
                        op: done,
                        outcome,
                        t,
                    },
                ) => {
                    let op = *op;
                    if done != op {
                        return Err(EngineError::Protocol(format!(
                            "feedback for operation {done} while {op} is executing"
                        )));
                    }
                    self.state = State::Ready;
                    match outcome {
                        Outcome::Done => {
                            self.progress.complete(&self.plan, op, How::Executed, t);
                        }
                        // Another agent is on it (it was quicker, or claimed it): in progress.
                        Outcome::Failed(_) | Outcome::Yielded(_) => self.progress.defer(op, t),
                    }
                }
                (State::Finished, _) => {}
                (state, fb) => {
                    return Err(EngineError::Protocol(format!(
                        "unexpected feedback {fb:?} in state {state:?}"
                    )));
                }
            }
        } else if !matches!(self.state, State::Ready | State::Finished) || self.p.asked() {
            return Err(EngineError::Protocol(
                "the last command was not answered".into(),
            ));
        }
        self.advance()
    }

    fn take_notes(&mut self) -> Vec<Note> {
        self.progress.take_notes()
    }

    fn is_finished(&self) -> bool {
        matches!(self.state, State::Finished)
    }
}
