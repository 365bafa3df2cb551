//! flexteam-trace: the simulation trace format (JSON Lines) and an independent checker.
//!
//! [`event`] types every line of a trace exactly as `simulation.md` ("Trace") specifies,
//! for the simulator to write and for any tool to read. [`check()`] replays the physical
//! events (`pick`, `place`, `stamp`) from the task's initial state with its own
//! [`World`], never the simulator's, and reports every violation located by trace line:
//! impossible picks and places, dispatches whose preconditions were false in the true
//! world, events that do not match their operation's effects, a "completed" run that did
//! not reach the goal state, and more (see [`Kind`]).
//!
//! No IO: strings in, values and strings out.

pub mod check;
mod error;
pub mod event;
pub mod world;

pub use check::{Kind, Options, Report, Reported, Stats, Violation, check, check_with, robots};
pub use error::Error;
pub use event::{
    Body, Event, How, KINDS, Line, Point, Saw, Seen, parse, parse_lenient, parse_line, to_jsonl,
};
pub use world::World;
