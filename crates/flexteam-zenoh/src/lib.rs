//! flexteam-zenoh: the agents of a cell as programs that talk over Zenoh, and the adapter that drives the engine's ports with them.
//!
//! The engine and the model know nothing of Zenoh; this crate is where the network is.
//! Each agent is one function that runs until an operator stops it, and each is what a
//! `flexteam agent ...` subcommand calls:
//!
//! - [`coordinator::run`]: a robot's coordination agent (the engine's driver);
//! - [`perception_agent::run`]: classifies every robot's images for every coordinator;
//! - [`hardware_bridge::run`]: the hardware agent of a robot of the virtual cell;
//! - [`virtual_cell::run`]: the simulator in wall-clock time behind the robot protocol.
//!
//! [`bus`] opens a session from the cell's [`cell_file`] and turns subscriptions into one
//! inbox per agent, so that every agent is a plain loop without an async runtime.

pub mod arbiter;
pub mod bus;
pub mod cell_file;
pub mod coordinator;
mod error;
pub mod hardware_bridge;
pub mod latency;
pub mod perception_agent;
pub mod task;
pub mod virtual_cell;

pub use cell_file::CellFile;
pub use error::ZenohError;
pub use task::LoadedTask;
