//! The perception agent's engine side: the paper's P, mapping condition instances to sensor operations.
//!
//! Pixel classification is not done here (that is flexteam-perception, run by the driver):
//! this decides which images to take and judges the conditions from the observations.

use crate::EngineError;
use crate::plan::{Plan, RobotSpec};
use crate::port::{Observation, SensorOp};
use flexteam_model::Condition;

/// What P needs next.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Take this image first.
    Ask(SensorOp),
    /// P's value for the whole set.
    Done(bool),
}

/// Memoryless P: one sensor operation per condition instance, in the order listed, the
/// camera over the condition's position; false at the first condition not seen fulfilled.
#[derive(Debug, Default, Clone)]
pub struct Memoryless {
    conditions: Vec<Condition>,
    /// The next condition to sense.
    next: usize,
    /// A sensor operation is outstanding for `conditions[next]`.
    asked: bool,
    /// A condition was seen not fulfilled.
    failed: bool,
}

impl Memoryless {
    /// Starts evaluating P over a condition set.
    pub fn start(&mut self, conditions: Vec<Condition>) {
        *self = Memoryless {
            conditions,
            ..Memoryless::default()
        };
    }

    pub fn asked(&self) -> bool {
        self.asked
    }

    /// The next sensor operation, or the result. P(∅) is true.
    pub fn next(&mut self, plan: &Plan, robot: &RobotSpec) -> Verdict {
        if self.failed {
            return Verdict::Done(false);
        }
        let Some(c) = self.conditions.get(self.next) else {
            return Verdict::Done(true);
        };
        let position = c.position().to_string();
        let Some(at) = plan.position(&position) else {
            // A valid model has no such condition; judging it false is the safe side.
            return Verdict::Done(false);
        };
        self.asked = true;
        Verdict::Ask(SensorOp {
            camera: robot.camera_over(at),
            positions: vec![position],
        })
    }

    /// The observations of the outstanding sensor operation.
    pub fn answer(&mut self, seen: &[(String, Observation)]) -> Result<(), EngineError> {
        let Some(c) = self.conditions.get(self.next).filter(|_| self.asked) else {
            return Err(EngineError::Protocol(
                "observations arrived but no sensor operation was asked for".into(),
            ));
        };
        let obs = seen
            .iter()
            .find(|(p, _)| p == c.position())
            .map(|(_, o)| o)
            .unwrap_or(&Observation::Unknown);
        self.asked = false;
        if obs.fulfils(c) {
            self.next += 1;
        } else {
            self.failed = true;
        }
        Ok(())
    }
}
