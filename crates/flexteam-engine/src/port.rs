//! The ports: what the coordination agent asks of the hardware and perception agents, and what they answer.
//!
//! The agent never calls anyone. It returns a [`Command`]; whoever drives it (the
//! simulator now, a network bridge to a real cell later) carries the command out and
//! hands the result back as [`Feedback`] on the next call. Time only enters through the
//! feedback, so the same agent runs at simulated or wall-clock speed, and several agents
//! (one per robot) can be driven by one loop.

use crate::plan::Point;
use flexteam_model::Condition;

/// What the coordination agent wants done next.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// A sensor operation for the hardware agent (move the camera, capture), whose image
    /// the perception agent classifies at `positions`. Answered by [`Feedback::Seen`].
    Sense(SensorOp),
    /// A task operation (by index into [`crate::Plan::ops`]) for the hardware agent.
    /// Answered by [`Feedback::Executed`].
    Execute { op: usize },
    /// Oracle strategy only: the true state of these conditions, at no cost and no time.
    /// Only a simulator can answer it ([`Feedback::Truth`]); a real cell's driver refuses
    /// the oracle strategy up front.
    Peek { conditions: Vec<Condition> },
    /// Nothing useful to do: resume when the world may have changed, after at most
    /// `max_s` seconds. Answered by [`Feedback::Woke`].
    Wait { max_s: f64 },
    /// The agent knows every operation is completed. Further calls keep returning this.
    Finished,
}

/// One sensor operation: where to put the camera and which positions to classify in the image.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorOp {
    pub camera: Point,
    pub positions: Vec<String>,
}

/// What perception saw at one position.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Observation {
    Empty,
    Object {
        object_type: String,
        stamped: bool,
    },
    /// A hand covers the position: someone is working there (perception saw skin over
    /// it). Judges nothing, as [`Observation::Unknown`].
    Hand,
    /// Outside the image or unclear.
    Unknown,
}

impl Observation {
    /// Whether the image could not judge the position ([`Observation::Hand`] or
    /// [`Observation::Unknown`]).
    pub fn is_unknown(&self) -> bool {
        matches!(self, Observation::Hand | Observation::Unknown)
    }

    /// Whether this observation shows the condition fulfilled.
    ///
    /// `Hand` and `Unknown` never fulfil anything, not even `not-stamped`: an occluded position is
    /// most likely one a human is working at right now, so believing a precondition there
    /// could dispatch the robot into a hand or onto an object about to vanish, and
    /// believing a postcondition could skip an operation nobody finished. Answering
    /// "not fulfilled" only costs a later look, which is the safe side.
    pub fn fulfils(&self, condition: &Condition) -> bool {
        match (condition, self) {
            (
                Condition::ObjectAt { object_type, .. },
                Observation::Object { object_type: t, .. },
            ) => t == object_type,
            (Condition::Empty { .. }, Observation::Empty) => true,
            (Condition::Stamped { .. }, Observation::Object { stamped, .. }) => *stamped,
            (Condition::NotStamped { .. }, Observation::Object { stamped, .. }) => !*stamped,
            _ => false,
        }
    }
}

/// How a task operation ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    Done,
    /// E.g. "nothing to grasp": a human was quicker.
    Failed(String),
    /// Not started: another robot of the team had claimed the operation first (its id).
    /// Nothing moved, so it is no failure; the operation is that robot's now.
    Yielded(String),
}

/// The answer to the last command, with the time it arrived (seconds, any fixed origin).
#[derive(Debug, Clone, PartialEq)]
pub enum Feedback {
    /// Per requested position, in the order asked.
    Seen {
        t: f64,
        seen: Vec<(String, Observation)>,
    },
    Executed {
        t: f64,
        op: usize,
        outcome: Outcome,
    },
    /// Per peeked condition, in the order asked.
    Truth {
        t: f64,
        holds: Vec<bool>,
    },
    Woke {
        t: f64,
    },
}

impl Feedback {
    pub fn t(&self) -> f64 {
        match *self {
            Feedback::Seen { t, .. }
            | Feedback::Executed { t, .. }
            | Feedback::Truth { t, .. }
            | Feedback::Woke { t } => t,
        }
    }
}

/// How the agent learnt that an operation is completed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum How {
    /// This robot executed it.
    Executed,
    /// Its postconditions were seen fulfilled.
    Observed,
}

impl How {
    pub fn as_str(self) -> &'static str {
        match self {
            How::Executed => "executed",
            How::Observed => "observed",
        }
    }
}

/// Something the agent decided, for traces and user interfaces; collected with
/// [`crate::Coordinator::take_notes`].
#[derive(Debug, Clone, PartialEq)]
pub enum Note {
    Completed {
        t: f64,
        op: usize,
        how: How,
    },
    /// Moved to I2: assumed in progress by another agent.
    Deferred {
        t: f64,
        op: usize,
    },
    /// Moved from I2 back to I1 for a retry.
    Retried {
        t: f64,
        op: usize,
    },
    /// `memory` stopped dispatching an operation after `failures` failed dispatches: it is
    /// left to the humans (and still watched for its completion). For the user to see.
    GaveUp {
        t: f64,
        op: usize,
        failures: u32,
        reason: String,
    },
}
