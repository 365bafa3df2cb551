//! One simulated run: a deterministic discrete-event loop over robots (driven by their coordination agents, or from outside by a virtual cell) and cooperative humans.
//!
//! Time is whole milliseconds; events at the same millisecond run in the order they were
//! scheduled, and every random draw comes from one seeded ChaCha stream in that order, so
//! a run is a pure function of (task, scenario, strategy, seed).

use crate::SimError;
use crate::cell::{Cell, EffectKind, NEAR_HUMAN_M};
use crate::report::{DoneBy, RobotTime, RunReport};
use crate::scenario::{HumanConfig, RobotConfig, Scenario};
use crate::trace::{Camera, Event, SeenAt, Trace, seconds};
use crate::virtual_cell::Answer;
use flexteam_engine::{
    Command, Coordinator, Feedback, How, Note, Observation, Outcome, Point, RobotSpec, SensorOp,
    Strategy,
};
use flexteam_model::world::{Holder, World};
use flexteam_perception as perception;
use flexteam_render::{self as render, RgbImage};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::LogNormal;
use std::cmp::Ordering;
use std::collections::{BTreeSet, BinaryHeap, VecDeque};

/// Default human durations (simulation.md), seconds, before pace and spread.
const HUMAN_REACH_S: f64 = 0.8;

/// Step `step`'s part of a hinted total, in proportion to the steps' nominal durations.
fn share(nominal: &[f64], step: usize, total_s: f64) -> f64 {
    let sum: f64 = nominal.iter().sum();
    match nominal.get(step) {
        Some(n) if sum > 0.0 => total_s * n / sum,
        _ => total_s / nominal.len().max(1) as f64,
    }
}
const HUMAN_PLACE_S: f64 = 2.0;
const HUMAN_STAMP_S: f64 = 2.0;
/// Relative spread (standard deviation) of the log-normal factor on human durations.
const HUMAN_SPREAD: f64 = 0.2;
/// Of a place's duration, the share at the end during which the hand is over the target
/// (before that the hand carries the object at no position).
const PLACE_HAND_SHARE: f64 = 0.4;
/// Commands a coordination agent may answer without simulated time passing (peeks)
/// before the run is declared broken instead of hanging.
const MAX_INSTANT_COMMANDS: usize = 1_000_000;

/// What to collect besides the metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Collect the JSON Lines trace.
    pub trace: bool,
    /// Keep every camera image (`--images`).
    pub images: bool,
    /// Sensor noise and lighting; each image gets its own noise seed from the run's seed.
    pub render: render::RenderOptions,
    /// Collect every coordinator's decisions ([`RunResult::notes`]): what a live monitor
    /// shows as each robot's I1 and I2. Off by default; it changes nothing else in a run.
    pub notes: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            trace: true,
            images: false,
            render: render::RenderOptions::default(),
            notes: false,
        }
    }
}

/// One camera image, as perception got it.
#[derive(Debug, Clone)]
pub struct Captured {
    /// 1-based, in capture order over the run.
    pub index: u64,
    pub agent: String,
    pub t: f64,
    pub camera: Point,
    pub image: RgbImage,
}

/// An operation a robot stopped trying after repeated failed dispatches (`memory`): left
/// to the humans, for the user to look at. Each failure is also a `fail` trace event.
#[derive(Debug, Clone, PartialEq)]
pub struct GaveUp {
    pub t: f64,
    pub agent: String,
    pub op: String,
    pub failures: u32,
    /// The last failure's reason.
    pub reason: String,
}

/// One decision of a robot's coordination agent ([`RunOptions::notes`]), placed in the trace.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentNote {
    /// The robot whose agent decided it.
    pub agent: String,
    /// The operation's id (`note`'s index is into the cell's plan).
    pub op: String,
    /// How many trace lines had been written when the agent decided it: the note comes
    /// right after line `trace_lines` (1-based), before the next one.
    pub trace_lines: usize,
    /// With its time, in simulated seconds.
    pub note: Note,
}

/// Who physically did an operation, when.
#[derive(Debug, Clone, PartialEq)]
pub struct Done {
    pub t: f64,
    pub op: String,
    pub agent: String,
}

#[derive(Debug, Clone)]
pub struct RunResult {
    pub report: RunReport,
    /// JSON Lines, one event each, without newlines (empty unless asked for).
    pub trace: Vec<String>,
    pub images: Vec<Captured>,
    /// Operations in the order they were physically done.
    pub done: Vec<Done>,
    /// Operations robots gave up on, in order.
    pub gave_up: Vec<GaveUp>,
    /// Every coordinator decision in order (empty unless [`RunOptions::notes`]).
    pub notes: Vec<AgentNote>,
}

/// Runs the task once.
pub fn simulate(
    cell: &Cell,
    scenario: &Scenario,
    strategy: Strategy,
    seed: u64,
    options: &RunOptions,
) -> Result<RunResult, SimError> {
    run_with(cell, scenario, strategy, seed, options, None).map(|(run, _)| run)
}

/// How long the coordination agents took to decide, over a run ([`simulate_timed`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DecisionTiming {
    /// Calls of a coordinator's `next`: one step each (a decision, or taking in feedback).
    pub decisions: u64,
    /// Their total duration by the clock given.
    pub total: std::time::Duration,
}

/// [`simulate`], also timing every coordinator step with `clock` (a monotonic clock the
/// caller owns: the simulator itself never reads the wall clock, so that runs stay
/// deterministic). The run is the same as without timing.
pub fn simulate_timed(
    cell: &Cell,
    scenario: &Scenario,
    strategy: Strategy,
    seed: u64,
    options: &RunOptions,
    clock: fn() -> std::time::Duration,
) -> Result<(RunResult, DecisionTiming), SimError> {
    run_with(cell, scenario, strategy, seed, options, Some(clock))
}

fn run_with(
    cell: &Cell,
    scenario: &Scenario,
    strategy: Strategy,
    seed: u64,
    options: &RunOptions,
    clock: Option<fn() -> std::time::Duration>,
) -> Result<(RunResult, DecisionTiming), SimError> {
    check(cell, scenario, options)?;
    let mut sim = Sim::new(cell, scenario, Some(strategy), seed, options);
    sim.clock = clock;
    sim.run()?;
    let timing = sim.timing;
    Ok((sim.finish(), timing))
}

/// What a run refuses before it starts, whoever drives its robots.
fn check(cell: &Cell, scenario: &Scenario, options: &RunOptions) -> Result<(), SimError> {
    cell.check_scenario(scenario)?;
    options
        .render
        .validate()
        .map_err(|e| SimError::Perception(e.to_string()))
}

pub(crate) fn ms(seconds: f64) -> u64 {
    if seconds.is_finite() && seconds > 0.0 {
        (seconds * 1000.0).round() as u64
    } else {
        0
    }
}

#[derive(Debug, Clone, Copy)]
enum Ev {
    RobotStart(usize),
    RobotDone { robot: usize, token: u64 },
    HumanJoin(usize),
    HumanLeave(usize),
    HumanBreak { human: usize, for_ms: u64 },
    HumanBreakEnd(usize),
    HumanStep { human: usize, token: u64 },
}

#[derive(Debug)]
struct Scheduled {
    t: u64,
    seq: u64,
    ev: Ev,
}

impl PartialEq for Scheduled {
    fn eq(&self, other: &Self) -> bool {
        (self.t, self.seq) == (other.t, other.seq)
    }
}
impl Eq for Scheduled {}
impl PartialOrd for Scheduled {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Scheduled {
    /// Reversed: the heap's top is the earliest, first scheduled event.
    fn cmp(&self, other: &Self) -> Ordering {
        (other.t, other.seq).cmp(&(self.t, self.seq))
    }
}

#[derive(Debug)]
enum Activity {
    Idle,
    Sensing(SensorOp),
    Executing {
        op: usize,
        step: usize,
        /// Where the held object came from, to put it back if a later step fails.
        taken_from: Option<usize>,
    },
    Waiting,
}

/// A straight arm motion at constant speed, from `from` at `start` to the arm's point at
/// `end` (ms); the arm stays there after.
#[derive(Debug, Clone, Copy, Default)]
struct Motion {
    from: Point,
    start: u64,
    end: u64,
}

impl Motion {
    /// How long, of `[t0, t1]` (ms), the arm, moving to `to`, is within `r` of a hand.
    fn near_ms(&self, to: Point, t0: u64, t1: u64, hands: &[Point], r: f64) -> f64 {
        let (t0, t1) = (t0 as f64, t1 as f64);
        let (start, end) = (self.start as f64, self.end as f64);
        let mut spans: Vec<(f64, f64)> = Vec::new();
        // The motion part: the arm at from + (to - from) * u, u = (t - start) / (end - start).
        let (m0, m1) = (t0.max(start), t1.min(end));
        if m1 > m0 && end > start {
            let (bx, by) = (to.x - self.from.x, to.y - self.from.y);
            let a = bx * bx + by * by;
            for h in hands {
                let (cx, cy) = (self.from.x - h.x, self.from.y - h.y);
                let b = 2.0 * (bx * cx + by * cy);
                let c = cx * cx + cy * cy - r * r;
                let disc = b * b - 4.0 * a * c;
                if a <= 0.0 || disc < 0.0 {
                    if c <= 0.0 {
                        spans.push((m0, m1));
                    }
                    continue;
                }
                let q = disc.sqrt();
                let (u0, u1) = ((-b - q) / (2.0 * a), (-b + q) / (2.0 * a));
                let (s0, s1) = (start + u0 * (end - start), start + u1 * (end - start));
                let (s0, s1) = (s0.max(m0), s1.min(m1));
                if s1 > s0 {
                    spans.push((s0, s1));
                }
            }
        }
        // At rest at `to`.
        let (r0, r1) = (t0.max(end), t1);
        if r1 > r0 && hands.iter().any(|h| to.distance(*h) <= r) {
            spans.push((r0, r1));
        }
        spans.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut total = 0.0;
        let mut reach = f64::NEG_INFINITY;
        for (a, b) in spans {
            let a = a.max(reach);
            if b > a {
                total += b - a;
                reach = b;
            }
        }
        total
    }
}

#[derive(Debug)]
struct Robot {
    cfg: RobotConfig,
    /// `None`: controlled from outside ([`crate::VirtualCell`]), one command at a time;
    /// what the agent would be fed goes to [`Sim::outbox`] instead.
    agent: Option<Box<dyn Coordinator>>,
    arm: Point,
    /// The arm's last straight motion, which ends at `arm`.
    motion: Motion,
    token: u64,
    activity: Activity,
    since: u64,
    finished: bool,
    executing_ms: u64,
    sensing_ms: u64,
    /// Time the arm spent within NEAR_HUMAN_M of a working hand, ms (fractions kept: the
    /// arm enters and leaves that circle between events).
    near_ms: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Status {
    Absent,
    Idle,
    Busy {
        op: usize,
        step: usize,
        taken_from: Option<usize>,
    },
    OnBreak,
    Gone,
}

#[derive(Debug)]
struct Human {
    cfg: HumanConfig,
    status: Status,
    token: u64,
    /// The position the hand is over, from when (a hand on its way is not there yet).
    hand: Option<(usize, u64)>,
    leave_pending: bool,
    breaks_pending: VecDeque<u64>,
}

pub(crate) struct Sim<'c> {
    cell: &'c Cell,
    scenario: &'c Scenario,
    /// The strategy's name, or `external` for a virtual cell.
    strategy_name: &'static str,
    seed: u64,
    options: RunOptions,
    world: World,
    now: u64,
    queue: BinaryHeap<Scheduled>,
    seq: u64,
    robots: Vec<Robot>,
    humans: Vec<Human>,
    /// Per operation: done, and by which agent (None: seen done by a robot, doer unknown).
    done: Vec<Option<Option<usize>>>,
    n_done: usize,
    preds_left: Vec<usize>,
    /// Operations active in the true state whose predecessors are all done: what humans choose from.
    candidates: BTreeSet<usize>,
    /// Per operation, the agent doing it now.
    claims: Vec<Option<usize>>,
    /// The candidates nobody claimed, for a human's uniform choice without a scan of every
    /// candidate (which made runs of 100,000 operations quadratic).
    free: Free,
    last_progress: u64,
    dirty: bool,
    rng: ChaCha8Rng,
    /// `None` only if the constants were invalid; durations are then exactly nominal.
    spread: Option<LogNormal<f64>>,
    trace: Trace,
    images: Vec<Captured>,
    buffer: RgbImage,
    done_log: Vec<Done>,
    gave_up: Vec<GaveUp>,
    notes: Vec<AgentNote>,
    sensor_ops: u64,
    image_count: u64,
    camera_travel: f64,
    failed: u64,
    invalid: u64,
    done_by: Vec<u64>,
    end: Option<(bool, bool)>,
    /// Set by [`simulate_timed`] only.
    clock: Option<fn() -> std::time::Duration>,
    timing: DecisionTiming,
    /// Answers to external robots, in the order their actions ended.
    outbox: Vec<Answer>,
}

impl<'c> Sim<'c> {
    /// `strategy: None` leaves every robot to be controlled from outside.
    fn new(
        cell: &'c Cell,
        scenario: &'c Scenario,
        strategy: Option<Strategy>,
        seed: u64,
        options: &RunOptions,
    ) -> Sim<'c> {
        let robots: Vec<Robot> = scenario
            .robots
            .iter()
            .map(|cfg| {
                let spec = RobotSpec::from_task(&cell.task, &cfg.id);
                Robot {
                    agent: strategy.map(|s| {
                        s.coordinator_verifying(
                            cell.plan.clone(),
                            spec.clone(),
                            cfg.verify_max_age_s,
                        )
                    }),
                    arm: spec.base,
                    motion: Motion::default(),
                    cfg: cfg.clone(),
                    token: 0,
                    activity: Activity::Idle,
                    since: 0,
                    finished: false,
                    executing_ms: 0,
                    sensing_ms: 0,
                    near_ms: 0.0,
                }
            })
            .collect();
        let humans: Vec<Human> = scenario
            .humans
            .iter()
            .map(|cfg| Human {
                cfg: cfg.clone(),
                status: Status::Absent,
                token: 0,
                hand: None,
                leave_pending: false,
                breaks_pending: VecDeque::new(),
            })
            .collect();
        let n = cell.plan.len();
        // sigma of ln(factor) for a 20 % standard deviation of the factor, mu for a mean of 1.
        let sigma = (1.0 + HUMAN_SPREAD * HUMAN_SPREAD).ln().sqrt();
        let spread = LogNormal::new(-sigma * sigma / 2.0, sigma).ok();
        let agents = robots.len() + humans.len();
        let mut sim = Sim {
            cell,
            scenario,
            strategy_name: strategy.map_or("external", Strategy::name),
            seed,
            options: *options,
            world: World::initial(&cell.task),
            now: 0,
            queue: BinaryHeap::new(),
            seq: 0,
            robots,
            humans,
            done: vec![None; n],
            n_done: 0,
            preds_left: cell.plan.ops.iter().map(|o| o.pred.len()).collect(),
            candidates: BTreeSet::new(),
            claims: vec![None; n],
            free: Free::new(n),
            last_progress: 0,
            dirty: false,
            rng: ChaCha8Rng::seed_from_u64(seed),
            spread,
            trace: Trace::new(options.trace),
            images: Vec::new(),
            buffer: RgbImage::new(cell.camera.width(), cell.camera.height()),
            done_log: Vec::new(),
            gave_up: Vec::new(),
            notes: Vec::new(),
            sensor_ops: 0,
            image_count: 0,
            camera_travel: 0.0,
            failed: 0,
            invalid: 0,
            done_by: vec![0; agents],
            end: None,
            clock: None,
            timing: DecisionTiming::default(),
            outbox: Vec::new(),
        };
        for op in 0..n {
            sim.refresh(op);
        }
        sim
    }

    /// `ev` in `d` ms. Saturating: a duration a scenario makes astronomically long (a
    /// break of 1e17 s, a robot at 1e-300 m/s) is an event that never comes, where a
    /// wrapping sum made it come at once (`a_break_too_long_to_count_never_ends`).
    fn schedule_in(&mut self, d: u64, ev: Ev) {
        self.schedule(self.now.saturating_add(d), ev);
    }

    fn schedule(&mut self, t: u64, ev: Ev) {
        self.seq += 1;
        self.queue.push(Scheduled {
            t,
            seq: self.seq,
            ev,
        });
    }

    fn robot_holder(r: usize) -> Holder {
        r
    }

    fn human_holder(&self, h: usize) -> Holder {
        self.robots.len() + h
    }

    fn agent_name(&self, agent: usize) -> &'c str {
        if agent < self.robots.len() {
            &self.scenario.robots[agent].id
        } else {
            &self.scenario.humans[agent - self.robots.len()].id
        }
    }

    fn op_id(&self, op: usize) -> &'c str {
        &self.cell.plan.ops[op].id
    }

    // ---- the true state, as the humans see it ----------------------------------------

    fn holds_all(&self, conditions: &[flexteam_model::Condition]) -> bool {
        conditions.iter().all(|c| self.world.holds(c))
    }

    /// Re-derives whether a human could start `op` now.
    fn refresh(&mut self, op: usize) {
        let info = &self.cell.plan.ops[op];
        let active = self.done[op].is_none()
            && self.preds_left[op] == 0
            && self.holds_all(&info.pre)
            && (info.post.is_empty() || !self.holds_all(&info.post));
        if active {
            self.candidates.insert(op);
        } else {
            self.candidates.remove(&op);
        }
        self.sync_free(op);
    }

    fn sync_free(&mut self, op: usize) {
        let free = self.claims[op].is_none() && self.candidates.contains(&op);
        self.free.set(op, free);
    }

    fn claim(&mut self, op: usize, agent: Option<usize>) {
        self.claims[op] = agent;
        self.sync_free(op);
    }

    fn world_changed_at(&mut self, position: usize) {
        let cell = self.cell;
        for &op in &cell.ops_at[position] {
            self.refresh(op);
        }
        self.dirty = true;
    }

    fn mark_done(&mut self, op: usize, by: Option<usize>) {
        if self.done[op].is_some() {
            return;
        }
        self.done[op] = Some(by);
        self.n_done += 1;
        if let Some(agent) = by {
            self.done_by[agent] += 1;
            self.done_log.push(Done {
                t: seconds(self.now),
                op: self.op_id(op).to_string(),
                agent: self.agent_name(agent).to_string(),
            });
        }
        self.refresh(op);
        let cell = self.cell;
        for &s in &cell.plan.ops[op].succ {
            self.preds_left[s] -= 1;
            self.refresh(s);
        }
        self.last_progress = self.now;
        self.dirty = true;
    }

    // ---- the loop -------------------------------------------------------------------

    fn run(&mut self) -> Result<(), SimError> {
        self.begin();
        let scenario = self.scenario;
        let stall = ms(scenario.stall_after_s);
        let max = ms(scenario.max_time_s);
        loop {
            if self.is_complete() {
                self.end = Some((true, false));
                break;
            }
            let stall_at = self.last_progress.saturating_add(stall);
            let limit = stall_at.min(max);
            match self.queue.peek() {
                Some(next) if next.t <= limit => {}
                _ => {
                    // Nothing more happens before the limit (or ever).
                    self.now = self.now.max(limit);
                    self.end = Some((false, stall_at <= max));
                    break;
                }
            }
            let Some(next) = self.queue.pop() else {
                continue;
            };
            self.count_near_human(next.t);
            self.now = next.t;
            self.handle(next.ev)?;
            self.settle();
        }
        let (completed, stalled) = self.end.unwrap_or((false, false));
        self.trace.push(self.now, Event::End { completed, stalled });
        Ok(())
    }

    /// Writes `start` and queues the scenario's comings and goings and the start of every
    /// robot that has a coordinator.
    fn begin(&mut self) {
        let cell = self.cell;
        let scenario = self.scenario;
        self.trace.push(
            0,
            Event::Start {
                task: &cell.plan.task,
                strategy: self.strategy_name,
                seed: self.seed,
            },
        );
        for (h, cfg) in scenario.humans.iter().enumerate() {
            self.schedule(ms(cfg.join_s), Ev::HumanJoin(h));
            for b in &cfg.breaks {
                self.schedule(
                    ms(b.at_s),
                    Ev::HumanBreak {
                        human: h,
                        for_ms: ms(b.for_s),
                    },
                );
            }
            if let Some(l) = cfg.leave_s {
                self.schedule(ms(l), Ev::HumanLeave(h));
            }
        }
        for r in 0..self.robots.len() {
            if self.robots[r].agent.is_some() {
                self.schedule(0, Ev::RobotStart(r));
            }
        }
    }

    /// Adds to every robot the time until `until` its arm is within [`NEAR_HUMAN_M`] of a
    /// working hand. Hands are where they work, sampled between events, which is where
    /// they change; the arm is where its straight motion has brought it at each instant.
    /// Taking the arm to be where it was heading counted the whole way to a place as
    /// time near the hand there, and none of the way past a hand.
    fn count_near_human(&mut self, until: u64) {
        if until <= self.now {
            return;
        }
        let now = self.now;
        let hands: Vec<Point> = self
            .humans
            .iter()
            .filter_map(|h| h.hand)
            .filter(|&(_, from)| from <= now)
            .map(|(at, _)| self.cell.points[at])
            .collect();
        if hands.is_empty() {
            return;
        }
        for r in &mut self.robots {
            r.near_ms += r.motion.near_ms(r.arm, now, until, &hands, NEAR_HUMAN_M);
        }
    }

    /// Every operation done, nobody mid-operation and every coordinator finished (an
    /// external robot never says so, and is not waited for).
    pub(crate) fn is_complete(&self) -> bool {
        self.n_done == self.done.len()
            && self.robots.iter().all(|r| r.finished || r.agent.is_none())
            && !self
                .humans
                .iter()
                .any(|h| matches!(h.status, Status::Busy { .. }))
    }

    /// After an event: idle humans look for work and waiting robots look again, until
    /// nobody reacts any more at this instant.
    fn settle(&mut self) {
        while self.dirty {
            self.dirty = false;
            for h in 0..self.humans.len() {
                if self.humans[h].status == Status::Idle {
                    self.human_choose(h);
                }
            }
            for r in 0..self.robots.len() {
                if matches!(self.robots[r].activity, Activity::Waiting) {
                    self.robots[r].token += 1;
                    let token = self.robots[r].token;
                    self.schedule(self.now, Ev::RobotDone { robot: r, token });
                }
            }
        }
    }

    fn handle(&mut self, ev: Ev) -> Result<(), SimError> {
        match ev {
            Ev::RobotStart(r) => self.robot_feedback(r, None),
            Ev::RobotDone { robot, token } => {
                if self.robots[robot].token == token {
                    self.robot_done(robot)?;
                }
                Ok(())
            }
            Ev::HumanJoin(h) => {
                if self.humans[h].status == Status::Absent {
                    self.humans[h].status = Status::Idle;
                    let agent = &self.scenario.humans[h].id;
                    self.trace.push(self.now, Event::Join { agent });
                    self.human_choose(h);
                }
                Ok(())
            }
            Ev::HumanLeave(h) => {
                match self.humans[h].status {
                    Status::Busy { .. } => self.humans[h].leave_pending = true,
                    Status::Gone => {}
                    _ => self.human_leave(h),
                }
                Ok(())
            }
            Ev::HumanBreak { human, for_ms } => {
                match self.humans[human].status {
                    Status::Idle => self.human_break(human, for_ms),
                    Status::Busy { .. } | Status::OnBreak | Status::Absent => {
                        self.humans[human].breaks_pending.push_back(for_ms)
                    }
                    Status::Gone => {}
                }
                Ok(())
            }
            Ev::HumanBreakEnd(h) => {
                if self.humans[h].status == Status::OnBreak {
                    self.humans[h].status = Status::Idle;
                    let agent = &self.scenario.humans[h].id;
                    self.trace.push(self.now, Event::BreakEnd { agent });
                    self.human_choose(h);
                }
                Ok(())
            }
            Ev::HumanStep { human, token } => {
                if self.humans[human].token == token {
                    self.human_step(human);
                }
                Ok(())
            }
        }
    }

    // ---- robots ----------------------------------------------------------------------

    /// Gives a robot's agent its feedback and carries out commands until one takes time.
    /// An external robot's feedback goes to the outbox instead, to wait for its command.
    fn robot_feedback(&mut self, r: usize, mut feedback: Option<Feedback>) -> Result<(), SimError> {
        for _ in 0..MAX_INSTANT_COMMANDS {
            let Some(agent) = self.robots[r].agent.as_mut() else {
                if let Some(answer) = feedback.and_then(|f| self.answer(r, f)) {
                    self.outbox.push(answer);
                }
                return Ok(());
            };
            let cmd = match self.clock {
                None => agent.next(feedback.take())?,
                Some(clock) => {
                    let start = clock();
                    let cmd = agent.next(feedback.take());
                    self.timing.total += clock().saturating_sub(start);
                    self.timing.decisions += 1;
                    cmd?
                }
            };
            self.robot_notes(r);
            match cmd {
                Command::Peek { conditions } => {
                    feedback = Some(Feedback::Truth {
                        t: seconds(self.now),
                        holds: conditions.iter().map(|c| self.world.holds(c)).collect(),
                    });
                }
                other => {
                    self.robot_command(r, other);
                    return Ok(());
                }
            }
        }
        Err(SimError::Engine(format!(
            "robot `{}` issued {MAX_INSTANT_COMMANDS} commands without time passing",
            self.robots[r].cfg.id
        )))
    }

    fn robot_notes(&mut self, r: usize) {
        let agent = self.agent_name(r);
        let Some(coordinator) = self.robots[r].agent.as_mut() else {
            return;
        };
        for note in coordinator.take_notes() {
            if let Note::GaveUp {
                t,
                op,
                failures,
                reason,
            } = &note
            {
                self.gave_up.push(GaveUp {
                    t: *t,
                    agent: agent.to_string(),
                    op: self.op_id(*op).to_string(),
                    failures: *failures,
                    reason: reason.clone(),
                });
            }
            if let Note::Completed { op, how, .. } = &note {
                let (op, how) = (*op, *how);
                self.trace.push(
                    self.now,
                    Event::Complete {
                        agent,
                        op: self.op_id(op),
                        how: how.as_str(),
                    },
                );
                // Seen done: nobody needs to do it any more, whoever did it. But only if
                // the table agrees: a robot that takes a person's work in hand for
                // finished (its postconditions do not hold yet) must not end the run
                // early; the person finishes it and that counts.
                if how == How::Observed && self.holds_all(&self.cell.plan.ops[op].post) {
                    self.mark_done(op, None);
                }
                self.last_progress = self.now;
            }
            if self.options.notes {
                let op = match &note {
                    Note::Completed { op, .. }
                    | Note::Deferred { op, .. }
                    | Note::Retried { op, .. }
                    | Note::GaveUp { op, .. } => *op,
                };
                self.notes.push(AgentNote {
                    agent: agent.to_string(),
                    op: self.op_id(op).to_string(),
                    trace_lines: self.trace.len(),
                    note,
                });
            }
        }
    }

    fn move_arm(&mut self, r: usize, to: Point) -> u64 {
        let robot = &mut self.robots[r];
        let d = robot.arm.distance(to);
        let travel = ms(d / robot.cfg.speed);
        robot.motion = Motion {
            from: robot.arm,
            start: self.now,
            end: self.now.saturating_add(travel),
        };
        robot.arm = to;
        self.camera_travel += d;
        travel
    }

    fn robot_command(&mut self, r: usize, cmd: Command) {
        self.robots[r].token += 1;
        let token = self.robots[r].token;
        self.robots[r].since = self.now;
        match cmd {
            Command::Sense(op) => {
                let travel = self.move_arm(r, op.camera);
                // At least 1 ms, as a wait: with `capture_s = 0` a robot that looked again
                // where it stood took picture after picture while no time passed, and the
                // people it waited for never moved (found by the `scenario` fuzz target).
                let d = travel
                    .saturating_add(ms(self.robots[r].cfg.capture_s))
                    .max(1);
                self.robots[r].activity = Activity::Sensing(op);
                self.schedule_in(d, Ev::RobotDone { robot: r, token });
            }
            Command::Execute { op } => {
                let agent = self.agent_name(r);
                self.trace.push(
                    self.now,
                    Event::Dispatch {
                        agent,
                        op: self.op_id(op),
                    },
                );
                if !self.holds_all(&self.cell.plan.ops[op].pre) {
                    self.invalid += 1;
                }
                self.claim(op, Some(r));
                self.dirty = true;
                self.robots[r].activity = Activity::Executing {
                    op,
                    step: 0,
                    taken_from: None,
                };
                self.robot_next_step(r, op, 0);
            }
            Command::Wait { max_s } => {
                self.robots[r].activity = Activity::Waiting;
                self.schedule_in(ms(max_s).max(1), Ev::RobotDone { robot: r, token });
            }
            Command::Finished => {
                self.robots[r].activity = Activity::Idle;
                self.robots[r].finished = true;
            }
            Command::Peek { .. } => {}
        }
    }

    fn robot_next_step(&mut self, r: usize, op: usize, step: usize) {
        let cell = self.cell;
        let Some(e) = cell.effects[op].get(step) else {
            return;
        };
        let travel = self.move_arm(r, cell.points[e.at]);
        let cfg = &self.robots[r].cfg;
        let act_of = |k: EffectKind| match k {
            EffectKind::Take => cfg.grasp_s,
            EffectKind::Put => cfg.release_s,
            EffectKind::Process(_) => cfg.stamp_s,
        };
        let nominal: Vec<f64> = cell.effects[op].iter().map(|e| act_of(e.kind)).collect();
        let d = match cell.task.operations[op].robot_duration_s {
            // A duration hint replaces the distance-based timing: the arm still moves (and
            // its travel is counted), but the operation takes the hinted time in all.
            Some(hint) => ms(share(&nominal, step, hint)),
            None => travel.saturating_add(ms(act_of(e.kind))),
        };
        let token = self.robots[r].token;
        self.schedule_in(d, Ev::RobotDone { robot: r, token });
    }

    fn robot_done(&mut self, r: usize) -> Result<(), SimError> {
        let activity = std::mem::replace(&mut self.robots[r].activity, Activity::Idle);
        let span = self.now - self.robots[r].since;
        match activity {
            Activity::Sensing(op) => {
                self.robots[r].sensing_ms += span;
                let seen = self.sense(r, &op);
                self.robot_feedback(
                    r,
                    Some(Feedback::Seen {
                        t: seconds(self.now),
                        seen,
                    }),
                )
            }
            Activity::Executing {
                op,
                step,
                taken_from,
            } => {
                let holder = Self::robot_holder(r);
                // A worn gripper: the object slips (drawn only when configured, so that
                // runs without it keep their random stream and traces).
                let p = self.robots[r].cfg.grasp_failure_rate;
                let is_take = self.cell.effects[op]
                    .get(step)
                    .is_some_and(|e| e.kind == EffectKind::Take);
                let slipped = is_take && p > 0.0 && self.rng.random_bool(p);
                let result = if slipped {
                    Err("the object slipped from the gripper".to_string())
                } else {
                    self.act(r, holder, op, step)
                };
                match result {
                    Ok(took) => {
                        let taken_from = took.or(taken_from);
                        if step + 1 < self.cell.effects[op].len() {
                            self.robots[r].activity = Activity::Executing {
                                op,
                                step: step + 1,
                                taken_from,
                            };
                            self.robot_next_step(r, op, step + 1);
                            return Ok(());
                        }
                        self.robots[r].executing_ms += span;
                        self.claim(op, None);
                        self.mark_done(op, Some(r));
                        if self.robots[r].agent.is_none() {
                            // Where a coordinator notes it done (the trace checker wants
                            // every executed operation completed); an external robot
                            // cannot tell, but the simulator saw it.
                            self.trace.push(
                                self.now,
                                Event::Complete {
                                    agent: self.agent_name(r),
                                    op: self.op_id(op),
                                    how: How::Executed.as_str(),
                                },
                            );
                        }
                        self.robot_feedback(
                            r,
                            Some(Feedback::Executed {
                                t: seconds(self.now),
                                op,
                                outcome: Outcome::Done,
                            }),
                        )
                    }
                    Err(reason) => {
                        self.robots[r].executing_ms += span;
                        self.failed += 1;
                        self.give_up(r, holder, op, taken_from, &reason);
                        self.robot_feedback(
                            r,
                            Some(Feedback::Executed {
                                t: seconds(self.now),
                                op,
                                outcome: Outcome::Failed(reason),
                            }),
                        )
                    }
                }
            }
            Activity::Waiting => self.robot_feedback(
                r,
                Some(Feedback::Woke {
                    t: seconds(self.now),
                }),
            ),
            Activity::Idle => Ok(()),
        }
    }

    /// Carries out one effect for an agent; on success returns the position taken from, if a take.
    fn act(
        &mut self,
        agent: usize,
        holder: Holder,
        op: usize,
        step: usize,
    ) -> Result<Option<usize>, String> {
        let cell = self.cell;
        let Some(e) = cell.effects[op].get(step) else {
            return Ok(None);
        };
        let applied = self
            .world
            .apply(&e.effect(), holder)
            .map_err(|why| why.to_string())?;
        let name = self.agent_name(agent);
        let op_id = self.op_id(op);
        let event = match e.kind {
            EffectKind::Take => Event::Pick {
                agent: name,
                op: op_id,
                object: &applied.object,
                position: &e.position,
            },
            EffectKind::Put => Event::Place {
                agent: name,
                op: op_id,
                object: &applied.object,
                position: &e.position,
            },
            EffectKind::Process(_) => Event::Stamp {
                agent: name,
                op: op_id,
                position: &e.position,
            },
        };
        self.trace.push(self.now, event);
        self.world_changed_at(e.at);
        Ok(matches!(e.kind, EffectKind::Take).then_some(e.at))
    }

    /// An agent's operation failed: say so, and put back what it holds where it came from.
    fn give_up(
        &mut self,
        agent: usize,
        holder: Holder,
        op: usize,
        taken_from: Option<usize>,
        reason: &str,
    ) {
        let name = self.agent_name(agent);
        let op_id = self.op_id(op);
        self.trace.push(
            self.now,
            Event::Fail {
                agent: name,
                op: op_id,
                reason,
            },
        );
        if let Some(p) = taken_from {
            let position = &self.cell.task.positions[p].id;
            if let Ok(applied) = self.world.put_back(holder, position) {
                self.trace.push(
                    self.now,
                    Event::Place {
                        agent: name,
                        op: op_id,
                        object: &applied.object,
                        position,
                    },
                );
                self.world_changed_at(p);
            }
        }
        if self.claims[op] == Some(agent) {
            self.claim(op, None);
        }
        self.dirty = true;
    }

    /// One sensor operation: render what the camera sees now, classify the asked positions.
    fn sense(&mut self, r: usize, op: &SensorOp) -> Vec<(String, Observation)> {
        let cell = self.cell;
        self.sensor_ops += 1;
        self.image_count += 1;
        let pose = op.camera;
        let scene = self.scene(pose);
        let options = self
            .options
            .render
            .with_seed(splitmix(self.seed ^ splitmix(self.image_count)));
        let rpose = render::CameraPose::new(pose.x, pose.y);
        // Validated options and a finite pose cannot fail; a blank image would read as unknown.
        let _ = render::render_into(&scene, rpose, &cell.camera, &options, &mut self.buffer);
        let queries: Vec<perception::Query> = op
            .positions
            .iter()
            .map(|p| {
                let at = cell
                    .plan
                    .position(p)
                    .unwrap_or(Point::new(f64::NAN, f64::NAN));
                perception::Query::new(p.clone(), at.x, at.y)
            })
            .collect();
        let seen = perception::classify_detailed(
            &self.buffer,
            perception::CameraPose::new(pose.x, pose.y),
            &cell.calibration,
            &cell.palette,
            &queries,
        );
        let agent = self.agent_name(r);
        let out: Vec<(String, Observation)> = op
            .positions
            .iter()
            .zip(seen)
            .map(|(p, s)| {
                let hand = s.hand();
                let obs = match s.seen {
                    perception::Seen::Empty => Observation::Empty,
                    perception::Seen::Object { type_id, stamped } => Observation::Object {
                        object_type: type_id,
                        stamped,
                    },
                    perception::Seen::Unknown if hand => Observation::Hand,
                    perception::Seen::Unknown => Observation::Unknown,
                };
                (p.clone(), obs)
            })
            .collect();
        if self.trace.enabled() {
            let seen: Vec<SeenAt<'_>> = out
                .iter()
                .map(|(p, o)| {
                    let (saw, stamped) = match o {
                        Observation::Empty => ("empty", false),
                        Observation::Hand | Observation::Unknown => ("unknown", false),
                        Observation::Object {
                            object_type,
                            stamped,
                        } => (object_type.as_str(), *stamped),
                    };
                    SeenAt {
                        position: p,
                        saw,
                        stamped,
                    }
                })
                .collect();
            self.trace.push(
                self.now,
                Event::Sense {
                    agent,
                    camera: Camera {
                        x: pose.x,
                        y: pose.y,
                    },
                    seen,
                },
            );
        }
        if self.options.images {
            self.images.push(Captured {
                index: self.image_count,
                agent: agent.to_string(),
                t: seconds(self.now),
                camera: pose,
                image: self.buffer.clone(),
            });
        }
        out
    }

    /// What lies under the camera now: stacks bottom first, then every working hand.
    fn scene(&self, pose: Point) -> render::Scene {
        let cell = self.cell;
        let margin = cell.palette.max_size().max(render::HAND_RADIUS_M);
        let half_w = cell.camera.width() as f64 * cell.camera.metres_per_pixel() / 2.0 + margin;
        let half_h = cell.camera.height() as f64 * cell.camera.metres_per_pixel() / 2.0 + margin;
        let mut scene = render::Scene::default();
        for p in cell.within(pose, half_w, half_h) {
            let at = cell.points[p];
            for (_, ty, stamped) in self.world.stack_at(p) {
                if let Some(&(rgb, size)) = cell.looks.get(ty) {
                    scene.items.push(render::TopFace {
                        x: at.x,
                        y: at.y,
                        size,
                        rgb,
                        stamped,
                    });
                }
            }
        }
        for h in &self.humans {
            let Some((p, since)) = h.hand else { continue };
            if since > self.now {
                continue;
            }
            // The hand covers its position and, as a hand and forearm do, whatever lies
            // within HAND_OCCLUDES_M of it.
            for q in std::iter::once(p).chain(cell.neighbours[p].iter().copied()) {
                let at = cell.points[q];
                if (at.x - pose.x).abs() <= half_w && (at.y - pose.y).abs() <= half_h {
                    scene.hands.push(render::Hand { x: at.x, y: at.y });
                }
            }
        }
        scene
    }

    // ---- robots controlled from outside (the virtual cell) ---------------------------

    /// A run whose robots all wait for commands from outside, begun: `start` is written
    /// and the humans' comings and goings are queued.
    /// `coordinators`: the strategy of the coordinators that drive the robots, if known, for
    /// the trace's `start` line (else `external`).
    pub(crate) fn external(
        cell: &'c Cell,
        scenario: &'c Scenario,
        coordinators: Option<Strategy>,
        seed: u64,
        options: &RunOptions,
    ) -> Result<Sim<'c>, SimError> {
        check(cell, scenario, options)?;
        let mut sim = Sim::new(cell, scenario, None, seed, options);
        if let Some(s) = coordinators {
            sim.strategy_name = s.name();
        }
        sim.begin();
        sim.drop_stale();
        Ok(sim)
    }

    /// What an external robot is told instead of its coordinator being fed `feedback`.
    fn answer(&self, r: usize, feedback: Feedback) -> Option<Answer> {
        Some(match feedback {
            Feedback::Seen { t, seen } => Answer::Seen {
                robot: r,
                t,
                // The arm went to the camera pose for this capture, and nothing rendered
                // into the buffer since.
                camera: self.robots[r].arm,
                image: self.buffer.clone(),
                seen,
            },
            Feedback::Executed { t, op, outcome } => Answer::Executed {
                robot: r,
                t,
                op,
                outcome,
            },
            Feedback::Woke { t } => Answer::Woke { robot: r, t },
            // Only a coordinator's `Peek` is answered with the truth: an external robot
            // has no way to ask.
            Feedback::Truth { .. } => return None,
        })
    }

    /// Handles the earliest scheduled event if it is due by `until`, and says whether
    /// there was one. After an event that ended an external robot's action the instant's
    /// settling waits (in `dirty`) for the robot's next command or the next step: in
    /// [`Sim::run`] a coordinator's next command also comes before it.
    pub(crate) fn step_external(&mut self, until: u64) -> Result<bool, SimError> {
        self.settle();
        self.drop_stale();
        match self.queue.peek() {
            Some(next) if next.t <= until => {}
            _ => return Ok(false),
        }
        let Some(next) = self.queue.pop() else {
            return Ok(false);
        };
        self.count_near_human(next.t);
        self.now = next.t;
        let answered = self.outbox.len();
        self.handle(next.ev)?;
        if self.outbox.len() == answered {
            self.settle();
        }
        self.drop_stale();
        Ok(true)
    }

    /// Every event due by `until`, settling after each; then the clock stands at `until`.
    pub(crate) fn advance_external(&mut self, until: u64) -> Result<(), SimError> {
        while self.step_external(until)? {}
        self.settle();
        self.drop_stale();
        self.count_near_human(until);
        self.now = self.now.max(until);
        Ok(())
    }

    /// Starts an external robot's command now (checked by the caller: the robot is idle,
    /// the command is valid), then settles as after a coordinator's command.
    pub(crate) fn command_external(&mut self, r: usize, cmd: Command) {
        self.robot_command(r, cmd);
        self.settle();
        self.drop_stale();
    }

    /// Drops the events at the head of the queue that nothing reacts to any more (a woken
    /// robot's old deadline, a left human's step), so that the next event is a real one.
    /// Handling them would only move the clock: the near-human time they split adds up the
    /// same.
    fn drop_stale(&mut self) {
        while let Some(next) = self.queue.peek() {
            let stale = match next.ev {
                Ev::RobotDone { robot, token } => self.robots[robot].token != token,
                Ev::HumanStep { human, token } => self.humans[human].token != token,
                _ => false,
            };
            if !stale {
                break;
            }
            self.queue.pop();
        }
    }

    pub(crate) fn now_ms(&self) -> u64 {
        self.now
    }

    pub(crate) fn next_event_ms(&self) -> Option<u64> {
        self.queue.peek().map(|next| next.t)
    }

    pub(crate) fn robot_busy(&self, r: usize) -> bool {
        self.robots
            .get(r)
            .is_some_and(|robot| !matches!(robot.activity, Activity::Idle))
    }

    /// Operations done in the simulator's truth, of all.
    pub(crate) fn progress(&self) -> (usize, usize) {
        (self.n_done, self.done.len())
    }

    pub(crate) fn take_answers(&mut self) -> Vec<Answer> {
        std::mem::take(&mut self.outbox)
    }

    pub(crate) fn trace_lines(&self) -> &[String] {
        self.trace.lines()
    }

    /// Ends an external run now: settles the instant, writes `end` (stalled: no progress
    /// for the scenario's `stall_after_s`) and makes the report.
    pub(crate) fn finish_external(mut self) -> RunResult {
        self.settle();
        let completed = self.is_complete();
        let stall_at = self
            .last_progress
            .saturating_add(ms(self.scenario.stall_after_s));
        let stalled = !completed && self.now >= stall_at;
        self.end = Some((completed, stalled));
        self.trace.push(self.now, Event::End { completed, stalled });
        self.finish()
    }

    // ---- humans ----------------------------------------------------------------------

    fn duration(&mut self, h: usize, base_s: f64) -> u64 {
        let factor: f64 = match self.spread {
            Some(d) => self.rng.sample(d),
            None => 1.0,
        };
        ms(base_s * self.humans[h].cfg.pace * factor).max(1)
    }

    fn human_leave(&mut self, h: usize) {
        self.humans[h].status = Status::Gone;
        self.humans[h].hand = None;
        self.humans[h].token += 1;
        let agent = &self.scenario.humans[h].id;
        self.trace.push(self.now, Event::Leave { agent });
    }

    fn human_break(&mut self, h: usize, for_ms: u64) {
        self.humans[h].status = Status::OnBreak;
        self.humans[h].hand = None;
        let agent = &self.scenario.humans[h].id;
        self.trace.push(self.now, Event::BreakStart { agent });
        self.schedule_in(for_ms, Ev::HumanBreakEnd(h));
    }

    /// An idle human: leave or take a break if due, else start an active operation nobody
    /// else is doing, preferring the ones of its `prefers`.
    fn human_choose(&mut self, h: usize) {
        if self.humans[h].status != Status::Idle {
            return;
        }
        if self.humans[h].leave_pending {
            self.human_leave(h);
            return;
        }
        if let Some(for_ms) = self.humans[h].breaks_pending.pop_front() {
            self.human_break(h, for_ms);
            return;
        }
        let plan = &self.cell.plan;
        let prefers = &self.scenario.humans[h].prefers;
        if prefers.is_empty() {
            // The same draw as from the list below, found in O(log n).
            let total = self.free.total();
            if total == 0 {
                return;
            }
            let k = self.rng.random_range(0..total);
            let op = self.free.select(k);
            self.human_start(h, op);
            return;
        }
        let mut preferred = Vec::new();
        let mut others = Vec::new();
        for &op in &self.candidates {
            if self.claims[op].is_some() {
                continue;
            }
            let info = &plan.ops[op];
            let liked = prefers
                .iter()
                .any(|p| *p == info.template || info.object_type.as_deref() == Some(p.as_str()));
            if liked {
                preferred.push(op);
            } else {
                others.push(op);
            }
        }
        let pool = if preferred.is_empty() {
            others
        } else {
            preferred
        };
        if pool.is_empty() {
            return;
        }
        let op = pool[self.rng.random_range(0..pool.len())];
        self.human_start(h, op);
    }

    fn human_start(&mut self, h: usize, op: usize) {
        let agent = self.human_holder(h);
        self.claim(op, Some(agent));
        self.dirty = true;
        self.humans[h].status = Status::Busy {
            op,
            step: 0,
            taken_from: None,
        };
        self.human_next_step(h, op, 0);
    }

    fn human_next_step(&mut self, h: usize, op: usize, step: usize) {
        let cell = self.cell;
        let Some(e) = cell.effects[op].get(step) else {
            return;
        };
        let base_of = |k: EffectKind| match k {
            EffectKind::Take => HUMAN_REACH_S,
            EffectKind::Put => HUMAN_PLACE_S,
            EffectKind::Process(_) => HUMAN_STAMP_S,
        };
        // A duration hint replaces the nominal durations, split between the effects as
        // they are; pace and the spread still apply.
        let base = match cell.task.operations[op].human_duration_s {
            Some(hint) => {
                let nominal: Vec<f64> = cell.effects[op].iter().map(|e| base_of(e.kind)).collect();
                share(&nominal, step, hint)
            }
            None => base_of(e.kind),
        };
        let d = self.duration(h, base);
        let hand_from = match e.kind {
            EffectKind::Put => self
                .now
                .saturating_add(((1.0 - PLACE_HAND_SHARE) * d as f64).round() as u64),
            _ => self.now,
        };
        self.humans[h].hand = Some((e.at, hand_from));
        self.humans[h].token += 1;
        let token = self.humans[h].token;
        self.schedule_in(d, Ev::HumanStep { human: h, token });
    }

    fn human_step(&mut self, h: usize) {
        let Status::Busy {
            op,
            step,
            taken_from,
        } = self.humans[h].status
        else {
            return;
        };
        let agent = self.human_holder(h);
        self.humans[h].hand = None;
        match self.act(agent, agent, op, step) {
            Ok(took) => {
                let taken_from = took.or(taken_from);
                if step + 1 < self.cell.effects[op].len() {
                    self.humans[h].status = Status::Busy {
                        op,
                        step: step + 1,
                        taken_from,
                    };
                    self.human_next_step(h, op, step + 1);
                    return;
                }
                self.claim(op, None);
                self.mark_done(op, Some(agent));
                let name = self.agent_name(agent);
                self.trace.push(
                    self.now,
                    Event::Complete {
                        agent: name,
                        op: self.op_id(op),
                        how: How::Executed.as_str(),
                    },
                );
            }
            Err(reason) => self.give_up(agent, agent, op, taken_from, &reason),
        }
        self.humans[h].status = Status::Idle;
        self.human_choose(h);
    }

    // ---- the report ------------------------------------------------------------------

    fn finish(mut self) -> RunResult {
        let (completed, stalled) = self.end.unwrap_or((false, false));
        let makespan = self.now;
        let mut time = RobotTime::default();
        let mut busy_total = 0u64;
        for r in &mut self.robots {
            // An activity cut off by the end of the run counts up to the end.
            let open = makespan.saturating_sub(r.since);
            match r.activity {
                Activity::Sensing(_) => r.sensing_ms += open,
                Activity::Executing { .. } => r.executing_ms += open,
                _ => {}
            }
            time.executing += seconds(r.executing_ms);
            time.sensing += seconds(r.sensing_ms);
            busy_total += r.executing_ms + r.sensing_ms;
        }
        let idle = (makespan * self.robots.len() as u64).saturating_sub(busy_total);
        time.idle = seconds(idle);
        time.executing = round3(time.executing);
        time.sensing = round3(time.sensing);
        let mut done_by = Vec::new();
        for (i, n) in self.done_by.iter().enumerate() {
            done_by.push((self.agent_name(i).to_string(), *n));
        }
        let report = RunReport {
            task: self.cell.plan.task.clone(),
            strategy: self.strategy_name.to_string(),
            seed: self.seed,
            robots: self.robots.len(),
            humans: self.humans.len(),
            completed,
            stalled,
            makespan_s: seconds(makespan),
            operations: self.cell.plan.len(),
            done_by: DoneBy(done_by),
            sensor_ops: self.sensor_ops,
            images: self.image_count,
            robot_time_s: time,
            camera_travel_m: round3(self.camera_travel),
            failed_dispatches: self.failed,
            invalid_dispatches: self.invalid,
            near_human_s: seconds(self.robots.iter().map(|r| r.near_ms).sum::<f64>().round() as u64),
        };
        RunResult {
            report,
            trace: std::mem::take(&mut self.trace).into_lines(),
            images: std::mem::take(&mut self.images),
            done: std::mem::take(&mut self.done_log),
            gave_up: std::mem::take(&mut self.gave_up),
            notes: std::mem::take(&mut self.notes),
        }
    }
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// SplitMix64, to give every image its own well-mixed noise seed.
fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A set of operation indices with its size and its k-th smallest member in O(log n): a
/// Fenwick tree of 0/1 counts.
#[derive(Debug, Clone)]
struct Free {
    tree: Vec<usize>,
    member: Vec<bool>,
    total: usize,
}

impl Free {
    fn new(n: usize) -> Free {
        Free {
            tree: vec![0; n + 1],
            member: vec![false; n],
            total: 0,
        }
    }

    fn set(&mut self, i: usize, on: bool) {
        if self.member[i] == on {
            return;
        }
        self.member[i] = on;
        if on {
            self.total += 1;
        } else {
            self.total -= 1;
        }
        let mut j = i + 1;
        while j < self.tree.len() {
            if on {
                self.tree[j] += 1;
            } else {
                self.tree[j] -= 1;
            }
            j += j & j.wrapping_neg();
        }
    }

    fn total(&self) -> usize {
        self.total
    }

    /// The member with exactly `k` smaller members (`k < total`).
    fn select(&self, mut k: usize) -> usize {
        let n = self.tree.len() - 1;
        let mut pos = 0;
        let mut step = n.next_power_of_two();
        while step > 0 {
            let next = pos + step;
            if next <= n && self.tree[next] <= k {
                pos = next;
                k -= self.tree[next];
            }
            step >>= 1;
        }
        pos
    }
}

#[cfg(test)]
mod motion_tests {
    use super::{Motion, Point};

    const R: f64 = 0.15;

    #[test]
    fn a_motion_past_a_hand_is_near_only_while_it_passes() {
        // From x = -1 to x = 1 in 2000 ms, 1 mm/ms, past a hand at the origin: near from
        // x = -0.15 to 0.15, 300 ms, then far at rest.
        let m = Motion {
            from: Point::new(-1.0, 0.0),
            start: 0,
            end: 2000,
        };
        let to = Point::new(1.0, 0.0);
        let hand = [Point::new(0.0, 0.0)];
        assert!((m.near_ms(to, 0, 5000, &hand, R) - 300.0).abs() < 1e-6);
        // Only the part of the window that overlaps the passage counts.
        assert!((m.near_ms(to, 1000, 5000, &hand, R) - 150.0).abs() < 1e-6);
        assert_eq!(m.near_ms(to, 1200, 5000, &hand, R), 0.0);
    }

    #[test]
    fn a_motion_to_a_hand_is_near_from_when_it_gets_there() {
        // Towards a hand at x = 1: near from x = 0.85 (1850 ms) on, at rest there too.
        let m = Motion {
            from: Point::new(-1.0, 0.0),
            start: 0,
            end: 2000,
        };
        let to = Point::new(1.0, 0.0);
        let hand = [Point::new(1.0, 0.0)];
        assert!((m.near_ms(to, 0, 3000, &hand, R) - 1150.0).abs() < 1e-6);
        // Two hands whose circles overlap count once.
        let two = [Point::new(1.0, 0.0), Point::new(0.95, 0.0)];
        assert!((m.near_ms(to, 0, 3000, &two, R) - 1200.0).abs() < 1e-6);
    }

    #[test]
    fn an_arm_at_rest_is_near_or_not_for_the_whole_window() {
        let m = Motion::default();
        let at = Point::new(0.5, 0.5);
        assert_eq!(m.near_ms(at, 100, 400, &[Point::new(0.6, 0.5)], R), 300.0);
        assert_eq!(m.near_ms(at, 100, 400, &[Point::new(0.7, 0.5)], R), 0.0);
    }
}

#[cfg(test)]
mod free_tests {
    use super::Free;

    #[test]
    fn select_finds_the_kth_member_as_a_scan_does() {
        let mut f = Free::new(37);
        let mut model = std::collections::BTreeSet::new();
        for (i, on) in [
            (3, true),
            (0, true),
            (36, true),
            (17, true),
            (3, false),
            (20, true),
            (0, false),
            (35, true),
        ] {
            f.set(i, on);
            if on {
                model.insert(i);
            } else {
                model.remove(&i);
            }
            assert_eq!(f.total(), model.len());
            for (k, &m) in model.iter().enumerate() {
                assert_eq!(f.select(k), m, "k = {k}");
            }
        }
    }
}
