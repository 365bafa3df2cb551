//! The virtual cell: the simulated world with its robots controlled from outside, one command at a time, for a server that runs it in wall-clock time.
//!
//! Humans, physics, rendering, perception, grasp failures and the trace are the
//! simulator's own ([`crate::simulate`]); only the robots' coordinators are missing. The
//! caller moves the clock ([`VirtualCell::advance_to`] or [`VirtualCell::step`]) and
//! gives each idle robot its next [`RobotAction`]; every action that ends is answered
//! with an [`Answer`], which is what a coordinator would have been fed.
//!
//! ```text
//! let mut vc = VirtualCell::new(&cell, &scenario, None, seed, &RunOptions::default())?;
//! vc.advance_to(0.0)?;                         // the humans that join at 0 s start
//! vc.command(0, RobotAction::Wait { max_s: 5.0 })?;
//! for answer in vc.advance_to(wall_clock_s)? { /* send it to the robot's controller */ }
//! let run = vc.finish();
//! ```

use crate::run::{RunOptions, RunResult, Sim, ms};
use crate::trace::seconds;
use crate::{Cell, Scenario, SimError};
use flexteam_engine::{Command, Feedback, Observation, Outcome, Point, SensorOp, Strategy};
use flexteam_render::RgbImage;
use std::fmt;

/// The latest time the clock can be advanced to and the longest wait, seconds (about 30
/// years): far beyond any run, and far from overflowing the millisecond clock. A trace
/// reader refuses a later time (`flexteam_trace::event::MAX_T_S`, the same).
pub const MAX_TIME_S: f64 = 1e9;
/// How far from the table's origin a camera pose can be, metres: a workcell is a few
/// metres wide, and motions stay far from overflowing the clock.
pub const MAX_CAMERA_M: f64 = 1e3;

/// What an external controller can have a robot do: [`Command`] without the simulator's
/// `Peek` (the true world is not for robots) and `Finished` (an external robot simply
/// stops being commanded).
#[derive(Debug, Clone, PartialEq)]
pub enum RobotAction {
    /// Move the camera to `camera`, capture, and classify the named positions: answered
    /// by [`Answer::Seen`].
    Sense(SensorOp),
    /// Carry out the task operation with this index into the cell's plan: answered by
    /// [`Answer::Executed`].
    Execute { op: usize },
    /// Do nothing until the world changes, or `max_s` seconds at most: answered by
    /// [`Answer::Woke`].
    Wait { max_s: f64 },
}

impl RobotAction {
    /// The action for a coordinator's command; `None` for `Peek` and `Finished`, which
    /// have none.
    pub fn from_command(command: Command) -> Option<RobotAction> {
        match command {
            Command::Sense(op) => Some(RobotAction::Sense(op)),
            Command::Execute { op } => Some(RobotAction::Execute { op }),
            Command::Wait { max_s } => Some(RobotAction::Wait { max_s }),
            Command::Peek { .. } | Command::Finished => None,
        }
    }
}

/// How a robot's action ended, at simulated time `t` (seconds since the run began).
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// A sensor operation: the rendered image, the camera pose it was taken from, and the
    /// simulator's own perception of the asked positions, in the order asked.
    Seen {
        robot: usize,
        t: f64,
        camera: Point,
        image: RgbImage,
        seen: Vec<(String, Observation)>,
    },
    /// A task operation, done or failed (the object was gone, or slipped from the gripper).
    Executed {
        robot: usize,
        t: f64,
        op: usize,
        outcome: Outcome,
    },
    /// A wait, ended by a change in the world or by its deadline.
    Woke { robot: usize, t: f64 },
}

impl Answer {
    /// The robot (its index in the scenario) whose action ended.
    pub fn robot(&self) -> usize {
        match *self {
            Answer::Seen { robot, .. }
            | Answer::Executed { robot, .. }
            | Answer::Woke { robot, .. } => robot,
        }
    }

    /// When it ended, in simulated seconds.
    pub fn t(&self) -> f64 {
        match *self {
            Answer::Seen { t, .. } | Answer::Executed { t, .. } | Answer::Woke { t, .. } => t,
        }
    }

    /// What a coordination agent is fed for it (the image is dropped: perception's
    /// classification is in `seen`).
    pub fn into_feedback(self) -> Feedback {
        match self {
            Answer::Seen { t, seen, .. } => Feedback::Seen { t, seen },
            Answer::Executed { t, op, outcome, .. } => Feedback::Executed { t, op, outcome },
            Answer::Woke { t, .. } => Feedback::Woke { t },
        }
    }
}

/// A simulated run whose robots are driven from outside. The clock moves only when asked;
/// it never reads the wall clock, so that the same calls give the same run.
///
/// Its trace is `simulate`'s but for what only a coordinator knows: the simulator writes a
/// robot's `complete … executed` where a coordinator would note it, and there are no
/// `complete … observed` lines, no notes and no operations given up ([`RunResult::notes`],
/// [`RunResult::gave_up`] stay empty). An operation counts as done only when an agent
/// did it.
pub struct VirtualCell<'c> {
    sim: Sim<'c>,
    cell: &'c Cell,
    scenario: &'c Scenario,
    /// Trace lines already handed out by [`VirtualCell::take_trace`].
    traced: usize,
}

impl fmt::Debug for VirtualCell<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("VirtualCell")
            .field("task", &self.cell.plan.task)
            .field("robots", &self.robots())
            .field("now_s", &self.now_s())
            .field("progress", &self.progress())
            .finish_non_exhaustive()
    }
}

impl<'c> VirtualCell<'c> {
    /// Sets up the run with the checks of [`crate::simulate`] and writes its `start` line,
    /// which names `coordinators`, the strategy of the coordinators that will drive the
    /// robots (`external` when it is not known). Nothing has happened yet: the humans that
    /// join at 0 s do so on the first [`VirtualCell::advance_to`] or [`VirtualCell::step`],
    /// so a command given before that comes before them.
    pub fn new(
        cell: &'c Cell,
        scenario: &'c Scenario,
        coordinators: Option<Strategy>,
        seed: u64,
        options: &RunOptions,
    ) -> Result<Self, SimError> {
        Ok(VirtualCell {
            sim: Sim::external(cell, scenario, coordinators, seed, options)?,
            cell,
            scenario,
            traced: 0,
        })
    }

    /// The robots' ids; a robot's index here is the one every call takes.
    pub fn robots(&self) -> Vec<&str> {
        self.scenario.robots.iter().map(|r| r.id.as_str()).collect()
    }

    pub fn robot_index(&self, id: &str) -> Option<usize> {
        self.scenario.robots.iter().position(|r| r.id == id)
    }

    /// Simulated seconds since the run began.
    pub fn now_s(&self) -> f64 {
        seconds(self.sim.now_ms())
    }

    /// When the earliest scheduled event happens (a human's step, a robot's motion or
    /// wait ending), if anything is scheduled. With every robot idle and every human
    /// done, nothing is.
    pub fn next_event_s(&self) -> Option<f64> {
        self.sim.next_event_ms().map(seconds)
    }

    /// Handles every event up to `t_s` (in simulated seconds) in order, settling after
    /// each as [`crate::simulate`] does (idle humans look for work, waiting robots wake),
    /// and then stands the clock at `t_s` if it was earlier. Returns the answers of the
    /// robot actions that ended, in the order they ended. A robot answered here was idle
    /// while the rest of its instant settled: commands given now come after it (see
    /// [`VirtualCell::step`] for a coordinator's exact timing).
    pub fn advance_to(&mut self, t_s: f64) -> Result<Vec<Answer>, SimError> {
        if t_s.is_nan() || t_s > MAX_TIME_S {
            return Err(SimError::Command(format!(
                "cannot advance the clock to {t_s} s: give a time of at most {MAX_TIME_S} s"
            )));
        }
        self.sim.advance_external(ms(t_s))?;
        Ok(self.sim.take_answers())
    }

    /// Handles only the earliest scheduled event (nothing if none is) and returns the
    /// answer of the robot action it ended, if it ended one. The rest of that instant
    /// (idle humans choosing, waiting robots waking) waits for the robot's next command,
    /// or for the next call: exactly where a coordinator's next command comes in
    /// [`crate::simulate`], so that a caller who answers each [`Answer`] at once drives
    /// the same run as `simulate` does.
    pub fn step(&mut self) -> Result<Vec<Answer>, SimError> {
        self.sim.step_external(u64::MAX)?;
        Ok(self.sim.take_answers())
    }

    /// Starts `action` for `robot` now. Refused (and nothing changes) for an unknown
    /// robot, a robot still busy with its last action, an operation not in the plan, a
    /// position the task does not have, a camera pose beyond [`MAX_CAMERA_M`] or a wait
    /// beyond [`MAX_TIME_S`] (or not a number).
    pub fn command(&mut self, robot: usize, action: RobotAction) -> Result<(), SimError> {
        let refuse = |why: String| Err(SimError::Command(why));
        let Some(id) = self.scenario.robots.get(robot).map(|r| r.id.as_str()) else {
            return refuse(format!(
                "there is no robot {robot}: the scenario has {} (0 to {})",
                self.scenario.robots.len(),
                self.scenario.robots.len().saturating_sub(1)
            ));
        };
        if self.sim.robot_busy(robot) {
            return refuse(format!(
                "robot `{id}` is still busy with its last action: wait for its answer"
            ));
        }
        let plan = &self.cell.plan;
        let command = match action {
            RobotAction::Sense(op) => {
                let within = |v: f64| v.abs() <= MAX_CAMERA_M;
                if !(within(op.camera.x) && within(op.camera.y)) {
                    return refuse(format!(
                        "robot `{id}`: the camera pose ({}, {}) is not a point within {MAX_CAMERA_M} m of the table's origin",
                        op.camera.x, op.camera.y
                    ));
                }
                if let Some(p) = op.positions.iter().find(|p| plan.position(p).is_none()) {
                    return refuse(format!(
                        "robot `{id}`: task `{}` has no position `{p}` to classify",
                        plan.task
                    ));
                }
                Command::Sense(op)
            }
            RobotAction::Execute { op } => {
                if op >= plan.len() {
                    return refuse(format!(
                        "robot `{id}`: there is no operation {op}: task `{}` has {} (0 to {})",
                        plan.task,
                        plan.len(),
                        plan.len().saturating_sub(1)
                    ));
                }
                Command::Execute { op }
            }
            RobotAction::Wait { max_s } => {
                if !(0.0..=MAX_TIME_S).contains(&max_s) {
                    return refuse(format!(
                        "robot `{id}`: cannot wait {max_s} s: give from 0 to {MAX_TIME_S} seconds"
                    ));
                }
                Command::Wait { max_s }
            }
        };
        self.sim.command_external(robot, command);
        Ok(())
    }

    /// Whether the robot is sensing, executing or waiting (false for an unknown robot).
    pub fn is_busy(&self, robot: usize) -> bool {
        self.sim.robot_busy(robot)
    }

    /// Every operation is done and no human is in the middle of one. Robots do not
    /// count: they are external, and say nothing when they think they are finished.
    pub fn is_complete(&self) -> bool {
        self.sim.is_complete()
    }

    /// (Operations done in the simulator's truth, operations in the task.)
    pub fn progress(&self) -> (usize, usize) {
        self.sim.progress()
    }

    /// The trace lines (JSON, the simulator's trace format) written since the last call,
    /// in order; none unless [`RunOptions::trace`]. [`VirtualCell::finish`]'s result
    /// still has the whole trace.
    pub fn take_trace(&mut self) -> Vec<String> {
        let lines = self.sim.trace_lines();
        let new = lines.get(self.traced..).unwrap_or_default().to_vec();
        self.traced = lines.len();
        new
    }

    /// Ends the run now: writes `end` (completed as [`VirtualCell::is_complete`]; stalled
    /// if nothing was done for the scenario's `stall_after_s`) and makes the report as
    /// [`crate::simulate`] does.
    pub fn finish(self) -> RunResult {
        self.sim.finish_external()
    }
}
