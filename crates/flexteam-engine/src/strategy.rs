//! The strategies a robot can coordinate by, behind one trait, so that a new one (issue 5's `memory`) is one more variant and one more implementation (as `memory` was).

use crate::EngineError;
use crate::memory::Memory;
use crate::oracle::Oracle;
use crate::paper::Paper;
use crate::plan::{Plan, RobotSpec};
use crate::port::{Command, Feedback, Note, Observation};
use std::sync::Arc;

/// A coordination agent for one robot: a sans-IO state machine.
///
/// The driver calls [`Coordinator::next`] with `None` first, then always with the feedback
/// to the command it got, until [`Command::Finished`].
pub trait Coordinator: std::fmt::Debug + Send {
    fn strategy(&self) -> Strategy;
    /// The next command, given the answer to the previous one.
    fn next(&mut self, feedback: Option<Feedback>) -> Result<Command, EngineError>;
    /// What the agent decided since the last call (completions, deferrals), in order.
    fn take_notes(&mut self) -> Vec<Note>;
    fn is_finished(&self) -> bool;
    /// What another robot of the team saw, at cell time `t` (its images, shared). A
    /// strategy with a world model learns from it; a shared sighting never verifies a
    /// dispatch, which needs this robot's own image. The driver calls it between
    /// commands, right before [`Coordinator::next`]. The default ignores it, as the
    /// memoryless paper does.
    fn share(&mut self, _seen: Vec<(String, Observation)>, _t: f64) {}
    /// Another robot has claimed `op` (`claimed`), or released its claim. The driver
    /// calls it between commands. The default ignores it: the claim protocol still keeps
    /// the robots apart, by answering a dispatch of a claimed operation with
    /// [`crate::Outcome::Yielded`].
    fn claimed_by_other(&mut self, _op: usize, _claimed: bool, _t: f64) {}
}

/// The strategies by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Strategy {
    /// The paper's algorithm, faithfully: the baseline.
    Paper,
    /// The paper's algorithm with a world model that remembers and forgets, view planning,
    /// verified dispatches, chain inference and failure handling: the default.
    Memory,
    /// Reads the true world state at no cost: the lower bound. Simulator only.
    Oracle,
    /// `oracle` bound by `memory`'s safety rule: it takes the images that verify each
    /// dispatch first. What verifying costs the oracle's choices, not a bound on
    /// strategies that verify (see [`crate::oracle`]). Simulator only.
    VerifiedOracle,
}

impl Strategy {
    pub const ALL: &'static [Strategy] = &[
        Strategy::Paper,
        Strategy::Memory,
        Strategy::Oracle,
        Strategy::VerifiedOracle,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Strategy::Paper => "paper",
            Strategy::Memory => "memory",
            Strategy::Oracle => "oracle",
            Strategy::VerifiedOracle => "verified-oracle",
        }
    }

    /// What the strategy is, in a line for the people who choose one (the studio's
    /// simulation form).
    pub fn about(self) -> &'static str {
        match self {
            Strategy::Paper => {
                "the paper's algorithm, faithfully: one image per condition, nothing remembered; the baseline"
            }
            Strategy::Memory => {
                "remembers what it saw and forgets as the scene ages, one image for many conditions, verifies before every dispatch; the default"
            }
            Strategy::Oracle => {
                "reads the true state of the cell without looking: a yardstick for the others, in simulation only"
            }
            Strategy::VerifiedOracle => {
                "the oracle's choices, with the images that verify each dispatch: what verifying costs, in simulation only"
            }
        }
    }

    /// Whether the strategy needs [`Command::Peek`], which only a simulator answers.
    pub fn needs_truth(self) -> bool {
        matches!(self, Strategy::Oracle | Strategy::VerifiedOracle)
    }

    /// A coordination agent of this strategy for one robot.
    pub fn coordinator(self, plan: Arc<Plan>, robot: RobotSpec) -> Box<dyn Coordinator> {
        self.coordinator_verifying(plan, robot, 0.0)
    }

    /// As [`Strategy::coordinator`], with `memory` dispatching on a grasp image up to
    /// `verify_max_age_s` old (execution.md's configurable age; 0, the default, is the
    /// image taken for the dispatch). The other strategies have no such age.
    pub fn coordinator_verifying(
        self,
        plan: Arc<Plan>,
        robot: RobotSpec,
        verify_max_age_s: f64,
    ) -> Box<dyn Coordinator> {
        match self {
            Strategy::Paper => Box::new(Paper::new(plan, robot)),
            Strategy::Memory => Box::new(Memory::with_config(
                plan,
                robot,
                crate::memory::MemoryConfig {
                    verify_max_age_s,
                    ..crate::memory::MemoryConfig::default()
                },
            )),
            Strategy::Oracle => Box::new(Oracle::new(plan, robot)),
            Strategy::VerifiedOracle => Box::new(Oracle::verifying(plan, robot)),
        }
    }
}

impl std::fmt::Display for Strategy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Strategy {
    type Err = EngineError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Strategy::ALL
            .iter()
            .copied()
            .find(|x| x.name() == s)
            .ok_or_else(|| {
                EngineError::Model(format!(
                    "unknown strategy `{s}`; the strategies are {}",
                    Strategy::ALL
                        .iter()
                        .map(|x| x.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }
}
