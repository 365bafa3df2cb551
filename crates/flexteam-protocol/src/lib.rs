//! flexteam-protocol: the messages the agents of a cell exchange and the key expressions they travel on.
//!
//! Every message is a JSON object with a `"v"` field, the protocol version. A reader
//! refuses a message of another major version with [`ProtocolError::Version`] instead of
//! guessing, because a robot must never act on a command it half understood. The
//! documentation for integrators is `docs/agent-protocol.md`; this crate is its
//! executable form, and a snapshot test pins the wire format.
//!
//! - [`keys`]: the key expressions, per cell and robot;
//! - [`message`]: the message types.

mod error;
pub mod keys;
pub mod message;

pub use error::ProtocolError;
pub use message::*;

/// The protocol version every message carries in its `v` field.
pub const VERSION: u32 = 1;
