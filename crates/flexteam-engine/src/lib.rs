//! flexteam-engine: the execution module's coordination agent, as a sans-IO state machine the simulator and a real cell drive alike.
//!
//! No IO, no clock, no threads, no randomness: a [`Coordinator`] returns a [`Command`]
//! (sense, execute, ...) and is given the [`Feedback`] to it, with the time, on the next
//! call. The same code therefore runs in the simulator, in tests, and against real
//! hardware over a network; several robots are several coordinators.
//!
//! - [`plan`]: the model as the agent needs it ([`Plan`], [`RobotSpec`]);
//! - [`port`]: the messages to and from the hardware and perception agents;
//! - [`perception`]: the paper's P, mapping condition instances to sensor operations;
//! - [`progress`]: I1, I2, completion and the branch bias, shared by all strategies;
//! - [`world_model`]: `memory`'s beliefs with time and freshness, and the ageing policy;
//! - [`views`]: camera poses covering many positions per image;
//! - [`evidence`]: what seeing an operation's postconditions proves;
//! - [`paper`], [`memory`], [`oracle`]: the strategies; [`Strategy`] names them.

mod error;
pub mod evidence;
pub mod memory;
pub mod oracle;
pub mod paper;
pub mod perception;
pub mod plan;
pub mod port;
pub mod progress;
pub mod strategy;
pub mod views;
pub mod world_model;

pub use error::EngineError;
pub use memory::{Memory, MemoryConfig};
pub use plan::{Evidence, OpInfo, Plan, Point, RobotSpec};
pub use port::{Command, Feedback, How, Note, Observation, Outcome, SensorOp};
pub use strategy::{Coordinator, Strategy};

#[cfg(test)]
mod tests;
