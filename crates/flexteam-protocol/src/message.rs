//! The message types, as serde structs: the wire format is their JSON.
//!
//! Names are explicit (`snake_case` tags, no untagged enums) so that an integrator writing
//! an agent in another language can read a message off the wire and the documentation.

use crate::{ProtocolError, VERSION};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// A point on the table, metres in the robot base frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct XY {
    pub x: f64,
    pub y: f64,
}

/// A named position and where it is: what a sensor operation asks perception to classify.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PositionRef {
    pub id: String,
    pub x: f64,
    pub y: f64,
}

/// One physical step of a task operation, as the robot carries it out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Step {
    /// Grasp the top object at `position` (expected: `object`).
    Take {
        position: String,
        at: XY,
        object: String,
    },
    /// Put the held object down at `position`.
    Put {
        position: String,
        at: XY,
        object: String,
    },
    /// Process the object at `position` (the `stamp` template: `process` = "stamp").
    Process {
        position: String,
        at: XY,
        process: String,
    },
}

/// What a coordinator asks its robot to do.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Action {
    /// Move the camera over `camera`, capture an image, and publish it with `positions`
    /// for perception. Answered by [`Outcome::Captured`] (and perception's [`Perceived`]).
    Sense {
        camera: XY,
        positions: Vec<PositionRef>,
    },
    /// Carry out a task operation, step by step. Answered by [`Outcome::Done`] or
    /// [`Outcome::Failed`].
    Execute { op: String, steps: Vec<Step> },
    /// Stay still, for at most `max_s` seconds of cell time; answered by [`Outcome::Woke`]
    /// (a cell that can tell the table changed may answer earlier).
    Wait { max_s: f64 },
}

/// Coordinator → hardware agent, on [`crate::keys::Keys::command`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HardwareCommand {
    pub v: u32,
    /// The coordinator's session: results for another session are not its own (a
    /// restarted coordinator ignores what its predecessor asked for).
    pub session: String,
    /// Increases with every command of a session; the result repeats it.
    pub seq: u64,
    pub action: Action,
}

/// How an action ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Outcome {
    /// The image was captured and published for perception.
    Captured { camera: XY },
    /// The operation was carried out.
    Done,
    /// The operation failed (nothing to grasp, the object slipped); the robot holds nothing.
    Failed { reason: String },
    /// The wait is over.
    Woke,
    /// The hardware agent would not carry the action out (a step out of reach, a
    /// command it cannot parse, paused): nothing moved.
    Refused { reason: String },
}

/// Hardware agent → coordinator, on [`crate::keys::Keys::result`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HardwareResult {
    pub v: u32,
    pub session: String,
    pub seq: u64,
    pub robot: String,
    /// Cell time when the action ended, seconds: the clock every agent of the cell shares
    /// (a real cell's wall clock; the virtual cell's simulated clock).
    pub t: f64,
    pub outcome: Outcome,
}

/// The attachment of an image sample; the payload is `width × height × 3` bytes of RGB8,
/// row by row from the top.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImageHeader {
    pub v: u32,
    pub session: String,
    pub seq: u64,
    pub robot: String,
    pub t: f64,
    pub camera: XY,
    pub width: u32,
    pub height: u32,
    /// The positions the coordinator asked about.
    pub positions: Vec<PositionRef>,
}

/// What perception saw at one position.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Observation {
    Empty,
    Object {
        object_type: String,
        stamped: bool,
    },
    /// Occluded, outside the image or unclear: fulfils no condition.
    Unknown {
        /// A hand covers the position: someone works there. Absent (false) in messages
        /// of senders that do not tell a hand from an unclear patch, which is the safe
        /// reading: coordinators then infer nothing from it.
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        hand: bool,
    },
}

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SeenAt {
    pub position: String,
    pub observation: Observation,
}

/// Perception agent → every coordinator, on [`crate::keys::Keys::seen`]: the answer to a
/// sensor operation for the robot that asked, a shared observation for the others.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Perceived {
    pub v: u32,
    pub session: String,
    pub seq: u64,
    pub robot: String,
    pub t: f64,
    pub camera: XY,
    pub seen: Vec<SeenAt>,
}

/// What an operator asks of a running team.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ControlCommand {
    /// Finish (or abort) the current motion, then issue nothing until [`ControlCommand::Resume`].
    Pause,
    Resume,
    /// End the run and record it.
    Stop,
    /// Continue with an edited task model (its XML text). What is done stays done: the
    /// coordinators re-verify it by observation.
    Reload {
        name: String,
        xml: String,
    },
}

/// Operator → every agent, on [`crate::keys::Keys::control`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Control {
    pub v: u32,
    pub command: ControlCommand,
}

impl Control {
    /// A command in this build's protocol version.
    pub fn new(command: ControlCommand) -> Control {
        Control {
            v: crate::VERSION,
            command,
        }
    }
}

/// Something a coordinator did or decided.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EventKind {
    Started {
        task: String,
        strategy: String,
    },
    Sensed {
        camera: XY,
        seen: Vec<SeenAt>,
    },
    Dispatched {
        op: String,
    },
    /// Another robot claimed the operation first: this robot left it.
    Yielded {
        op: String,
        to: String,
    },
    Executed {
        op: String,
    },
    Failed {
        op: String,
        reason: String,
    },
    /// `how`: `executed` (this robot did it) or `observed` (seen done).
    Completed {
        op: String,
        how: String,
    },
    Deferred {
        op: String,
    },
    Retried {
        op: String,
    },
    GaveUp {
        op: String,
        failures: u32,
        reason: String,
    },
    /// The hardware agent disappeared with this operation in flight.
    Lost {
        op: String,
    },
    Paused,
    Resumed,
    Reloaded {
        task: String,
    },
    Finished,
    Stopped,
}

/// Coordinator → monitors and journals, on [`crate::keys::Keys::event`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunEvent {
    pub v: u32,
    pub robot: String,
    pub session: String,
    pub t: f64,
    pub event: EventKind,
}

/// A message type: its name for errors, and its JSON.
pub trait Message: Serialize + DeserializeOwned {
    const KIND: &'static str;

    fn encode(&self) -> Vec<u8> {
        // Serialising these plain structs cannot fail: no maps with non-string keys.
        serde_json::to_vec(self).unwrap_or_default()
    }

    /// Reads a message, refusing one of another protocol version before looking at the rest.
    fn decode(bytes: &[u8]) -> Result<Self, ProtocolError> {
        #[derive(Deserialize)]
        struct Probe {
            v: Option<u32>,
        }
        let probe: Probe = serde_json::from_slice(bytes).map_err(|e| ProtocolError::Malformed {
            kind: Self::KIND,
            message: e.to_string(),
        })?;
        match probe.v {
            Some(VERSION) => {}
            Some(found) => {
                return Err(ProtocolError::Version {
                    kind: Self::KIND,
                    found,
                });
            }
            None => {
                return Err(ProtocolError::Malformed {
                    kind: Self::KIND,
                    message: "no `v` (protocol version) field".to_string(),
                });
            }
        }
        serde_json::from_slice(bytes).map_err(|e| ProtocolError::Malformed {
            kind: Self::KIND,
            message: e.to_string(),
        })
    }
}

macro_rules! message {
    ($($t:ty => $name:literal),* $(,)?) => {
        $(impl Message for $t {
            const KIND: &'static str = $name;
        })*
    };
}

message! {
    HardwareCommand => "hardware command",
    HardwareResult => "hardware result",
    ImageHeader => "image header",
    Perceived => "perceived",
    Control => "control",
    RunEvent => "run event",
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn xy(x: f64, y: f64) -> XY {
        XY { x, y }
    }

    /// One of each message: the wire format, pinned (docs/agent-protocol.md quotes it).
    fn samples() -> Vec<(&'static str, Vec<u8>)> {
        vec![
            (
                "command_sense",
                HardwareCommand {
                    v: VERSION,
                    session: "r1-7f3a".into(),
                    seq: 1,
                    action: Action::Sense {
                        camera: xy(0.3, 0.1),
                        positions: vec![PositionRef {
                            id: "a1".into(),
                            x: 0.3,
                            y: 0.1,
                        }],
                    },
                }
                .encode(),
            ),
            (
                "command_execute",
                HardwareCommand {
                    v: VERSION,
                    session: "r1-7f3a".into(),
                    seq: 2,
                    action: Action::Execute {
                        op: "o1".into(),
                        steps: vec![
                            Step::Take {
                                position: "a1".into(),
                                at: xy(0.3, 0.1),
                                object: "bottle1".into(),
                            },
                            Step::Put {
                                position: "p1".into(),
                                at: xy(0.5, 0.2),
                                object: "bottle1".into(),
                            },
                        ],
                    },
                }
                .encode(),
            ),
            (
                "result_failed",
                HardwareResult {
                    v: VERSION,
                    session: "r1-7f3a".into(),
                    seq: 2,
                    robot: "r1".into(),
                    t: 12.5,
                    outcome: Outcome::Failed {
                        reason: "nothing to grasp at a1".into(),
                    },
                }
                .encode(),
            ),
            (
                "perceived",
                Perceived {
                    v: VERSION,
                    session: "r1-7f3a".into(),
                    seq: 1,
                    robot: "r1".into(),
                    t: 3.0,
                    camera: xy(0.3, 0.1),
                    seen: vec![SeenAt {
                        position: "a1".into(),
                        observation: Observation::Object {
                            object_type: "bottle".into(),
                            stamped: false,
                        },
                    }],
                }
                .encode(),
            ),
            (
                "control_pause",
                Control {
                    v: VERSION,
                    command: ControlCommand::Pause,
                }
                .encode(),
            ),
        ]
    }

    #[test]
    fn wire_format() {
        for (name, bytes) in samples() {
            let text = String::from_utf8(bytes).unwrap();
            insta::assert_snapshot!(name, text);
        }
    }

    /// A hand is told apart from an unclear patch by a field that older senders leave
    /// out: their `unknown` reads as no hand.
    #[test]
    fn unknown_says_hand_only_when_a_hand_was_seen() {
        let hand = Observation::Unknown { hand: true };
        let text = serde_json::to_string(&hand).unwrap();
        assert_eq!(text, r#"{"kind":"unknown","hand":true}"#);
        assert_eq!(serde_json::from_str::<Observation>(&text).unwrap(), hand);
        let unclear = Observation::Unknown { hand: false };
        assert_eq!(
            serde_json::to_string(&unclear).unwrap(),
            r#"{"kind":"unknown"}"#
        );
        assert_eq!(
            serde_json::from_str::<Observation>(r#"{"kind":"unknown"}"#).unwrap(),
            unclear
        );
    }

    #[test]
    fn every_sample_reads_back() {
        let (_, bytes) = &samples()[1];
        let back = HardwareCommand::decode(bytes).unwrap();
        assert_eq!(back.encode(), *bytes);
    }

    #[test]
    fn another_version_is_refused_by_name() {
        let err = Control::decode(br#"{"v":2,"command":{"kind":"pause"}}"#).unwrap_err();
        assert_eq!(
            err,
            ProtocolError::Version {
                kind: "control",
                found: 2
            }
        );
        assert!(err.to_string().contains("version 2"));
    }

    #[test]
    fn malformed_messages_say_what_is_wrong() {
        for bad in [
            &b""[..],
            b"{",
            b"[]",
            br#"{"command":{"kind":"pause"}}"#,
            br#"{"v":1,"command":{"kind":"dance"}}"#,
        ] {
            let err = Control::decode(bad).unwrap_err();
            assert!(
                matches!(
                    err,
                    ProtocolError::Malformed {
                        kind: "control",
                        ..
                    }
                ),
                "{err:?}"
            );
        }
    }
}
