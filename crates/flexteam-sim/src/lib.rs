//! flexteam-sim: the simulated workcell, a deterministic discrete-event simulation of robots and humans that drives the real coordination and perception agents.
//!
//! The robots are driven by `flexteam-engine` coordinators (the same code as on a real
//! cell); every sensor operation renders an image with `flexteam-render` and has it
//! classified by `flexteam-perception`, which is given only the image and the camera
//! pose. Humans are cooperative equal partners who act on the true state. The library
//! does no file IO: it returns the report, the trace lines and the images. A
//! [`VirtualCell`] is the same world with the robots controlled from outside, one command
//! at a time.
//!
//! ```text
//! let cell = Cell::new(&model, &registry)?;            // once per task
//! let run = simulate(&cell, &scenario, Strategy::Paper, seed, &RunOptions::default())?;
//! ```

pub mod cell;
mod error;
pub mod report;
mod run;
pub mod scenario;
pub mod trace;
pub mod virtual_cell;

pub use cell::{Cell, NEAR_HUMAN_M};
pub use error::SimError;
pub use flexteam_engine::Strategy;
pub use report::{RunReport, summary};
pub use run::{
    AgentNote, Captured, DecisionTiming, Done, GaveUp, RunOptions, RunResult, simulate,
    simulate_timed,
};
pub use scenario::{
    Break, HumanConfig, MAX_TEAM_HUMANS, MAX_TEAM_ROBOTS, MAX_VERIFY_AGE_S, RobotConfig, Scenario,
};
pub use virtual_cell::{Answer, RobotAction, VirtualCell};
