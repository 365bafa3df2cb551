//! The coordination agent as a program of the cell: drives an engine coordinator with the hardware agent's results and perception's observations, claims operations so that two robots never do the same one, and obeys the operator.
//!
//! The engine's coordinator is sans-IO; this loop is its driver over Zenoh, as
//! `flexteam_sim` is its driver in simulation. Time comes from the cell: every result
//! and observation carries the cell's clock, so the ageing of beliefs is measured in the
//! cell's seconds, whatever the speed of a virtual cell.
//!
//! Claims: right before an operation goes to the hardware agent, the robot declares the
//! liveliness token `claim/<op>/<robot>` (so that the other robots see it at once) and
//! asks the hub's claim arbiter ([`crate::arbiter`]) for the operation. It goes ahead only
//! when the arbiter names it as the holder; otherwise, or when no answer comes within
//! `CLAIM_QUERY`, it withdraws and the engine hears [`Outcome::Yielded`]. It gives the
//! operation back when the result is in; a robot whose coordinator crashes loses its
//! holds with its session. An earlier version decided from the tokens alone (declare,
//! wait 50 ms, look for others): on a loaded machine two robots both went ahead
//! (regression test `robots_racing_for_one_operation_never_both_go_ahead`).

use crate::ZenohError;
use crate::arbiter::RELEASE;
use crate::bus::{Bus, Inbound};
use crate::cell_file::Network;
use crate::task::LoadedTask;
use flexteam_engine::{
    Command, Coordinator, Feedback, Note, Observation, Outcome, RobotSpec, Strategy,
};
use flexteam_protocol::{
    Action, Control, ControlCommand, EventKind, HardwareCommand, HardwareResult, Message,
    Perceived, RunEvent, SeenAt, VERSION, XY, keys::Keys,
};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

/// How long a claim waits for the arbiter's answer.
const CLAIM_QUERY: Duration = Duration::from_millis(1000);
/// Who holds a claim whose query went unanswered (see [`claim`]).
pub const UNANSWERED: &str = "(no answer from the hub's claim arbiter)";
/// How long after its capture an image's observation may take before the sensor
/// operation is repeated.
const PERCEPTION_PATIENCE: Duration = Duration::from_secs(5);
/// How long a command may go unanswered before it is published again (a robot's
/// operation takes longer; a repeat of the running command is ignored by the robot).
const REPUBLISH_AFTER: Duration = Duration::from_secs(2);
/// How often the loop wakes to check the run's state while nothing arrives.
const TICK: Duration = Duration::from_millis(100);
/// How long a hardware agent gone mid-operation is given before it counts as lost: a stop
/// of the cell may reach the agent before it reaches this coordinator.
const STOP_GRACE: Duration = Duration::from_millis(500);
/// How long, once the cell is stopped, the motion in progress is waited for (wall-clock):
/// the robot finishes its operation, and the coordinator hears how it ended, unless its
/// hardware agent says nothing for this long. The virtual cell and its hardware agents
/// keep going as long for the same motion.
pub const STOP_MOTION_PATIENCE: Duration = Duration::from_secs(60);

/// One coordination agent.
#[derive(Debug, Clone)]
pub struct CoordinatorSpec {
    pub robot: String,
    pub strategy: Strategy,
    pub network: Network,
    pub keys: Keys,
    /// Listen on the cell's hub endpoints (the first agent of a run does).
    pub hub: bool,
    /// Unique per start of this agent: results for other sessions are not ours.
    pub session: String,
    /// The cell time the run has reached already (0 for a new run; for a resumed one, its
    /// latest journaled event's): this agent's clock starts there and only goes forward, to
    /// the cell's time as the hardware tells it, so a resumed run's log does not begin
    /// again at 0.
    pub since: f64,
    /// `memory`'s oldest grasp image a dispatch may rest on (the cell file's
    /// `verify_max_age_s`; 0 by default).
    pub verify_max_age_s: f64,
}

/// How a coordinator's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ending {
    /// Its coordinator knows every operation completed.
    Completed,
    /// An operator stopped the run.
    Stopped,
}

/// What the loop waits for after sending a command.
#[derive(Debug)]
enum Pending {
    Sense {
        seq: u64,
        captured: bool,
        /// When the command went out: an image that never reached perception is asked for again.
        since: Instant,
    },
    Execute {
        seq: u64,
        op: usize,
    },
    Wait {
        seq: u64,
    },
}

impl Pending {
    fn seq(&self) -> u64 {
        match *self {
            Pending::Sense { seq, .. } | Pending::Execute { seq, .. } | Pending::Wait { seq } => {
                seq
            }
        }
    }
}

struct Agent {
    spec: CoordinatorSpec,
    bus: Bus,
    rx: Receiver<Inbound>,
    task: Arc<LoadedTask>,
    coord: Box<dyn Coordinator>,
    seq: u64,
    /// The cell's time as last heard.
    t: f64,
    hardware_up: bool,
    perception_up: BTreeSet<String>,
    /// Other robots' claims, by operation id.
    claims: BTreeMap<String, BTreeSet<String>>,
    /// Claims changed since the engine last heard of them.
    claims_dirty: BTreeSet<String>,
    shared: Vec<(Vec<(String, Observation)>, f64)>,
    paused: bool,
    stop: bool,
    reload: Option<(String, String)>,
    events: Option<Sender<RunEvent>>,
    /// The last command as sent (to repeat it), and when it was last (re)published.
    last_message: Option<(HardwareCommand, Instant)>,
}

/// Runs a coordination agent until its task is complete or an operator stops it.
///
/// `events` receives every [`RunEvent`] this agent publishes (for the run's journal and
/// terminal); `None` only publishes them.
pub fn run(
    spec: CoordinatorSpec,
    task: Arc<LoadedTask>,
    events: Option<Sender<RunEvent>>,
) -> Result<Ending, ZenohError> {
    if spec.strategy.needs_truth() {
        return Err(ZenohError::Engine(format!(
            "strategy `{}` reads the simulator's true state, which a real cell does not have: use memory or paper",
            spec.strategy
        )));
    }
    let (tx, rx) = mpsc::channel();
    let mut bus = Bus::open(&spec.network, spec.hub, spec.keys.clone(), tx)?;
    let keys = spec.keys.clone();
    bus.subscribe(&keys.result(&spec.robot), "result")?;
    bus.subscribe(&keys.all_seen(), "seen")?;
    bus.subscribe(&keys.control(), "control")?;
    bus.watch(&keys.all_claims(), "claim")?;
    bus.watch(&keys.alive("hardware", &spec.robot), "hardware")?;
    bus.watch(&keys.alive_of("perception"), "perception")?;
    let _alive = bus.token(&keys.alive("coordinator", &spec.robot))?;
    let coord = new_coordinator(&spec, &task);
    let since = if spec.since.is_finite() {
        spec.since.max(0.0)
    } else {
        0.0
    };
    let mut agent = Agent {
        spec,
        bus,
        rx,
        task,
        coord,
        seq: 0,
        t: since,
        hardware_up: false,
        perception_up: BTreeSet::new(),
        claims: BTreeMap::new(),
        claims_dirty: BTreeSet::new(),
        shared: Vec::new(),
        paused: false,
        stop: false,
        reload: None,
        events,
        last_message: None,
    };
    let result = agent.run();
    let Agent { bus, .. } = agent;
    bus.close();
    result
}

fn new_coordinator(spec: &CoordinatorSpec, task: &LoadedTask) -> Box<dyn Coordinator> {
    let robot = RobotSpec::from_task(&task.cell.task, &spec.robot);
    spec.strategy
        .coordinator_verifying(task.cell.plan.clone(), robot, spec.verify_max_age_s)
}

fn from_protocol(seen: &[SeenAt]) -> Vec<(String, Observation)> {
    seen.iter()
        .map(|s| {
            let o = match &s.observation {
                flexteam_protocol::Observation::Empty => Observation::Empty,
                flexteam_protocol::Observation::Object {
                    object_type,
                    stamped,
                } => Observation::Object {
                    object_type: object_type.clone(),
                    stamped: *stamped,
                },
                flexteam_protocol::Observation::Unknown { hand: true } => Observation::Hand,
                flexteam_protocol::Observation::Unknown { hand: false } => Observation::Unknown,
            };
            (s.position.clone(), o)
        })
        .collect()
}

impl Agent {
    fn emit(&self, event: EventKind) {
        let e = RunEvent {
            v: VERSION,
            robot: self.spec.robot.clone(),
            session: self.spec.session.clone(),
            t: self.t,
            event,
        };
        // A monitor that is not listening must not stop the robot.
        let _ = self
            .bus
            .publish(&self.spec.keys.event(&self.spec.robot), &e);
        if let Some(tx) = &self.events {
            let _ = tx.send(e);
        }
    }

    fn run(&mut self) -> Result<Ending, ZenohError> {
        self.emit(EventKind::Started {
            task: self.task.name.clone(),
            strategy: self.spec.strategy.name().to_string(),
        });
        self.wait_for_agents()?;
        if self.stop {
            self.emit(EventKind::Stopped);
            return Ok(Ending::Stopped);
        }
        let mut cmd = self.next(None)?;
        loop {
            let feedback = match cmd {
                Command::Finished => {
                    self.emit(EventKind::Finished);
                    return Ok(Ending::Completed);
                }
                Command::Peek { .. } => {
                    return Err(ZenohError::Engine(
                        "the coordinator asked for the true state, which a real cell cannot give"
                            .into(),
                    ));
                }
                Command::Sense(op) => {
                    let positions = op
                        .positions
                        .iter()
                        .filter_map(|p| self.task.position_ref(p))
                        .collect();
                    let action = Action::Sense {
                        camera: XY {
                            x: op.camera.x,
                            y: op.camera.y,
                        },
                        positions,
                    };
                    let seq = self.send(action)?;
                    self.await_answer(Pending::Sense {
                        seq,
                        captured: false,
                        since: Instant::now(),
                    })?
                }
                Command::Execute { op } => match self.claim(op)? {
                    Err(other) => {
                        self.emit(EventKind::Yielded {
                            op: self.task.op_id(op).to_string(),
                            to: other.clone(),
                        });
                        Feedback::Executed {
                            t: self.t,
                            op,
                            outcome: Outcome::Yielded(other),
                        }
                    }
                    Ok(token) => {
                        let id = self.task.op_id(op).to_string();
                        self.emit(EventKind::Dispatched { op: id.clone() });
                        let action = Action::Execute {
                            op: id,
                            steps: self.task.steps(op),
                        };
                        let seq = self.send(action)?;
                        let fb = self.await_answer(Pending::Execute { seq, op });
                        // Held until the result: the operation is ours while it runs.
                        release(&self.bus, &self.spec.keys, token)?;
                        fb?
                    }
                },
                Command::Wait { max_s } => {
                    let seq = self.send(Action::Wait { max_s })?;
                    self.await_answer(Pending::Wait { seq })?
                }
            };
            let reloaded_in_pause = self.hold_while_paused()?;
            if self.stop {
                self.emit(EventKind::Stopped);
                return Ok(Ending::Stopped);
            }
            // The fresh coordinator did not ask for the command whose answer this is.
            if self.apply_reload() || reloaded_in_pause {
                cmd = self.next(None)?;
                continue;
            }
            cmd = self.next(Some(feedback))?;
        }
    }

    /// Takes up a model the operator reloaded, if any: `true` when it is now the one in force.
    fn apply_reload(&mut self) -> bool {
        let Some((name, xml)) = self.reload.take() else {
            return false;
        };
        match LoadedTask::from_xml(&name, &xml) {
            Ok(task) => {
                // A fresh coordinator: what is done is seen done again, so nothing
                // is redone and nothing of the old model's bookkeeping lingers.
                self.task = Arc::new(task);
                self.coord = new_coordinator(&self.spec, &self.task);
                self.claims_dirty = self.claims.keys().cloned().collect();
                self.emit(EventKind::Reloaded { task: name });
                true
            }
            Err(e) => {
                // The running model stays: a broken edit must not stop the cell.
                self.emit(EventKind::Failed {
                    op: String::new(),
                    reason: format!("reload refused: {e}"),
                });
                false
            }
        }
    }

    /// Hands the engine what arrived between commands, then the answer.
    fn next(&mut self, feedback: Option<Feedback>) -> Result<Command, ZenohError> {
        for (seen, t) in std::mem::take(&mut self.shared) {
            self.coord.share(seen, t);
        }
        for id in std::mem::take(&mut self.claims_dirty) {
            if let Some(op) = self.task.op_index(&id) {
                let claimed = self.claims.get(&id).is_some_and(|s| !s.is_empty());
                self.coord.claimed_by_other(op, claimed, self.t);
            }
        }
        let cmd = self
            .coord
            .next(feedback)
            .map_err(|e| ZenohError::Engine(e.to_string()))?;
        for note in self.coord.take_notes() {
            let id = |op: usize| self.task.op_id(op).to_string();
            let event = match note {
                Note::Completed { op, how, .. } => EventKind::Completed {
                    op: id(op),
                    how: how.as_str().to_string(),
                },
                Note::Deferred { op, .. } => EventKind::Deferred { op: id(op) },
                Note::Retried { op, .. } => EventKind::Retried { op: id(op) },
                Note::GaveUp {
                    op,
                    failures,
                    reason,
                    ..
                } => EventKind::GaveUp {
                    op: id(op),
                    failures,
                    reason,
                },
            };
            self.emit(event);
        }
        Ok(cmd)
    }

    fn send(&mut self, action: Action) -> Result<u64, ZenohError> {
        // Seen alive is not yet reachable: its subscription may still be on its way.
        let key = self.spec.keys.command(&self.spec.robot);
        while !self.bus.has_subscribers(&key)? {
            self.pump(None)?;
        }
        self.seq += 1;
        let msg = HardwareCommand {
            v: VERSION,
            session: self.spec.session.clone(),
            seq: self.seq,
            action,
        };
        self.bus
            .publish(&self.spec.keys.command(&self.spec.robot), &msg)?;
        self.last_message = Some((msg, Instant::now()));
        Ok(self.seq)
    }

    /// Publishes the unanswered command again, same session and sequence number: a
    /// command or its result may be lost while a peer (re)joins, and the robot carries a
    /// command out once however often it arrives (it answers a repeat of the one it is
    /// doing with nothing, and a repeat of the last one it finished with that answer).
    fn republish_if_due(&mut self) -> Result<(), ZenohError> {
        let key = self.spec.keys.command(&self.spec.robot);
        if let Some((msg, at)) = &mut self.last_message
            && at.elapsed() >= REPUBLISH_AFTER
        {
            *at = Instant::now();
            self.bus.publish(&key, &*msg)?;
        }
        Ok(())
    }

    /// Declares the claim on `op` and keeps it only if no other robot holds one.
    fn claim(&mut self, op: usize) -> Result<Result<Held, String>, ZenohError> {
        let id = self.task.op_id(op).to_string();
        if let Some(other) = self.claims.get(&id).and_then(|s| s.iter().next()) {
            return Ok(Err(other.clone()));
        }
        match claim(&self.bus, &self.spec.keys, &id, &self.spec.robot)? {
            // Nobody to remember: the engine tries again later.
            Err(other) if other == UNANSWERED => Ok(Err(other)),
            Err(other) => {
                self.claims
                    .entry(id.clone())
                    .or_default()
                    .insert(other.clone());
                self.claims_dirty.insert(id);
                Ok(Err(other))
            }
            ok => Ok(ok),
        }
    }

    /// Waits until this robot's hardware agent and a perception agent are up.
    fn wait_for_agents(&mut self) -> Result<(), ZenohError> {
        let start = Instant::now();
        let mut said = false;
        while (!self.hardware_up || self.perception_up.is_empty()) && !self.stop {
            if !said && start.elapsed() > Duration::from_secs(3) {
                said = true;
                self.emit(EventKind::Failed {
                    op: String::new(),
                    reason: format!(
                        "waiting for {}: start `flexteam agent hardware --robot {} --virtual-cell` (a virtual cell's; a real robot's is your own program) and `flexteam agent perception TASK` on this cell",
                        if self.hardware_up { "a perception agent" } else { "the hardware agent" },
                        self.spec.robot
                    ),
                });
            }
            self.pump(None)?;
        }
        Ok(())
    }

    /// Holds the robot while the cell is paused: `true` when a model reloaded during the
    /// pause is now in force.
    fn hold_while_paused(&mut self) -> Result<bool, ZenohError> {
        if !self.paused {
            return Ok(false);
        }
        self.emit(EventKind::Paused);
        let mut reloaded = false;
        while self.paused && !self.stop {
            self.pump(None)?;
            // Taken up at once, so that the operator sees it is (or why it is not): it
            // used to wait for the resume, and a reload in a pause said nothing.
            reloaded |= self.apply_reload();
        }
        if !self.stop {
            // The cell's clock went on during the pause, and this coordinator knows the
            // time only from the robot's answers: a wait of nothing asks it, so that
            // `resumed` is told when it happened, not when the pause began.
            let seq = self.send(Action::Wait { max_s: 0.0 })?;
            let woke = self.await_answer(Pending::Wait { seq })?;
            self.t = self.t.max(woke.t());
        }
        if !self.stop {
            self.emit(EventKind::Resumed);
        }
        Ok(reloaded)
    }

    /// Waits for the answer to the command just sent.
    ///
    /// Once the cell is stopped, a look or a wait ends at once (what it would have told is
    /// never handed to the engine: the run ends), while an operation in progress is waited
    /// for, up to [`STOP_MOTION_PATIENCE`], as the robot finishes it. A look used to be
    /// repeated for ever after a stop, as the agents that would answer it had gone, and
    /// `flexteam run` never ended (regression test
    /// `a_stop_while_the_robot_looks_or_waits_ends_the_run`).
    fn await_answer(&mut self, mut pending: Pending) -> Result<Feedback, ZenohError> {
        let mut stopped_at: Option<Instant> = None;
        // When the hardware agent was last seen going while the cell stops.
        let mut gone_at: Option<Instant> = None;
        loop {
            if let Some(fb) = self.pump(Some(&mut pending))? {
                return Ok(fb);
            }
            if self.stop {
                match pending {
                    Pending::Sense { .. } => {
                        let seen = self
                            .last_positions()
                            .into_iter()
                            .map(|p| (p, Observation::Unknown))
                            .collect();
                        return Ok(Feedback::Seen { t: self.t, seen });
                    }
                    Pending::Wait { .. } => return Ok(Feedback::Woke { t: self.t }),
                    Pending::Execute { op, .. } => {
                        let since = *stopped_at.get_or_insert_with(Instant::now);
                        // An agent that ends on the stop sends its last result and then
                        // leaves; the news of its leaving can overtake the result (Zenoh
                        // sends a token's withdrawal first), which is then waited for a
                        // moment rather than taken for unknown.
                        let gone_for = if self.hardware_up {
                            gone_at = None;
                            Duration::ZERO
                        } else {
                            gone_at.get_or_insert_with(Instant::now).elapsed()
                        };
                        if gone_for > STOP_GRACE || since.elapsed() > STOP_MOTION_PATIENCE {
                            return Ok(Feedback::Executed {
                                t: self.t,
                                op,
                                outcome: Outcome::Failed(
                                    "the cell was stopped before the robot told how the operation ended; its outcome is unknown"
                                        .into(),
                                ),
                            });
                        }
                    }
                }
            }
            self.republish_if_due()?;
            if !self.hardware_up {
                // A stop reaches the hardware agent and this coordinator at about the same
                // time: an agent that went because the cell was stopped is not lost.
                let grace = Instant::now() + STOP_GRACE;
                while !self.hardware_up && !self.stop && Instant::now() < grace {
                    self.pump(None)?;
                }
                // The hardware agent went away with our command: wait for it to return.
                if let Pending::Execute { op, .. } = pending
                    && !self.stop
                {
                    self.emit(EventKind::Lost {
                        op: self.task.op_id(op).to_string(),
                    });
                }
                while !self.hardware_up && !self.stop {
                    self.pump(None)?;
                }
                if self.stop {
                    // Ended above, whatever was pending: nothing is sent again.
                    continue;
                }
                match pending {
                    // Whether it moved is unknown: the engine treats it as failed, so it
                    // looks before anything else (and sees it done if the robot finished).
                    Pending::Execute { op, .. } => {
                        return Ok(Feedback::Executed {
                            t: self.t,
                            op,
                            outcome: Outcome::Failed(
                                "the hardware agent was lost during the operation; its outcome is unknown"
                                    .into(),
                            ),
                        });
                    }
                    Pending::Wait { .. } => return Ok(Feedback::Woke { t: self.t }),
                    Pending::Sense { .. } => pending = self.resend_sense()?,
                }
            }
            if let Pending::Sense {
                captured: true,
                since,
                ..
            } = pending
                && (self.perception_up.is_empty() || since.elapsed() > PERCEPTION_PATIENCE)
            {
                // Perception went away, or its answer (or the image) was lost on the way:
                // a sensor operation is safe to repeat.
                while self.perception_up.is_empty() && !self.stop {
                    self.pump(None)?;
                }
                if self.stop {
                    continue;
                }
                pending = self.resend_sense()?;
            }
        }
    }

    fn resend_sense(&mut self) -> Result<Pending, ZenohError> {
        let action = self
            .last_message
            .as_ref()
            .map(|(m, _)| m.action.clone())
            .ok_or_else(|| ZenohError::Engine("no sensor operation to repeat".into()))?;
        let seq = self.send(action)?;
        Ok(Pending::Sense {
            seq,
            captured: false,
            since: Instant::now(),
        })
    }

    /// Handles what arrives within one tick; the answer to `pending`, if it came.
    fn pump(&mut self, pending: Option<&mut Pending>) -> Result<Option<Feedback>, ZenohError> {
        let msg = match self.rx.recv_timeout(TICK) {
            Ok(m) => m,
            Err(RecvTimeoutError::Timeout) => return Ok(None),
            Err(RecvTimeoutError::Disconnected) => {
                return Err(ZenohError::Zenoh(
                    "the session's subscriptions ended".into(),
                ));
            }
        };
        match msg {
            Inbound::Liveliness { tag, key, alive } => {
                match tag {
                    "hardware" => self.hardware_up = alive,
                    "perception" => {
                        if alive {
                            self.perception_up.insert(key);
                        } else {
                            self.perception_up.remove(&key);
                        }
                    }
                    "claim" => {
                        if let Some((op, robot)) = self.spec.keys.parse_claim(&key)
                            && robot != self.spec.robot
                        {
                            let set = self.claims.entry(op.clone()).or_default();
                            if alive {
                                set.insert(robot);
                            } else {
                                set.remove(&robot);
                            }
                            self.claims_dirty.insert(op);
                        }
                    }
                    _ => {}
                }
                Ok(None)
            }
            Inbound::Sample { tag, payload, .. } => match tag {
                "control" => {
                    match Control::decode(&payload) {
                        Ok(c) => match c.command {
                            ControlCommand::Pause => self.paused = true,
                            ControlCommand::Resume => self.paused = false,
                            ControlCommand::Stop => self.stop = true,
                            ControlCommand::Reload { name, xml } => {
                                self.reload = Some((name, xml));
                            }
                        },
                        Err(e) => self.emit(EventKind::Failed {
                            op: String::new(),
                            reason: format!("ignored a control message: {e}"),
                        }),
                    }
                    // A stop while only waiting ends the wait at once.
                    if self.stop
                        && let Some(Pending::Wait { .. }) = pending
                    {
                        return Ok(Some(Feedback::Woke { t: self.t }));
                    }
                    Ok(None)
                }
                "seen" => {
                    let p = Perceived::decode(&payload)?;
                    let mine = p.robot == self.spec.robot;
                    if mine && p.session == self.spec.session {
                        if let Some(Pending::Sense { seq, .. }) = pending
                            && *seq == p.seq
                        {
                            self.t = self.t.max(p.t);
                            let seen = from_protocol(&p.seen);
                            self.emit(EventKind::Sensed {
                                camera: p.camera,
                                seen: p.seen,
                            });
                            return Ok(Some(Feedback::Seen { t: p.t, seen }));
                        }
                    } else if !mine {
                        self.shared.push((from_protocol(&p.seen), p.t));
                    }
                    Ok(None)
                }
                "result" => {
                    let r = HardwareResult::decode(&payload)?;
                    let Some(pending) = pending else {
                        return Ok(None);
                    };
                    if r.session != self.spec.session || r.seq != pending.seq() {
                        return Ok(None);
                    }
                    self.t = self.t.max(r.t);
                    let t = r.t;
                    use flexteam_protocol::Outcome as O;
                    let fb = match (&mut *pending, r.outcome) {
                        (Pending::Sense { captured, .. }, O::Captured { .. }) => {
                            *captured = true;
                            None
                        }
                        (Pending::Sense { .. }, O::Refused { reason }) => {
                            self.emit(EventKind::Failed {
                                op: String::new(),
                                reason: format!("sensor operation refused: {reason}"),
                            });
                            let seen = self
                                .last_positions()
                                .into_iter()
                                .map(|p| (p, Observation::Unknown))
                                .collect();
                            Some(Feedback::Seen { t, seen })
                        }
                        (Pending::Execute { op, .. }, O::Done) => {
                            let op = *op;
                            self.emit(EventKind::Executed {
                                op: self.task.op_id(op).to_string(),
                            });
                            Some(Feedback::Executed {
                                t,
                                op,
                                outcome: Outcome::Done,
                            })
                        }
                        (
                            Pending::Execute { op, .. },
                            O::Failed { reason } | O::Refused { reason },
                        ) => {
                            let op = *op;
                            self.emit(EventKind::Failed {
                                op: self.task.op_id(op).to_string(),
                                reason: reason.clone(),
                            });
                            Some(Feedback::Executed {
                                t,
                                op,
                                outcome: Outcome::Failed(reason),
                            })
                        }
                        (Pending::Wait { .. }, _) => Some(Feedback::Woke { t }),
                        (_, other) => {
                            return Err(ZenohError::Protocol(
                                flexteam_protocol::ProtocolError::Malformed {
                                    kind: "hardware result",
                                    message: format!(
                                        "answer {other:?} does not fit the command sent"
                                    ),
                                },
                            ));
                        }
                    };
                    Ok(fb)
                }
                _ => Ok(None),
            },
        }
    }

    fn last_positions(&self) -> Vec<String> {
        match self.last_message.as_ref().map(|(m, _)| &m.action) {
            Some(Action::Sense { positions, .. }) => {
                positions.iter().map(|p| p.id.clone()).collect()
            }
            _ => Vec::new(),
        }
    }
}

/// A won claim: the operation is this robot's until [`release`].
#[derive(Debug)]
pub struct Held {
    op: String,
    robot: String,
    /// Tells the other robots (and the studio) at once, and vanishes with the session.
    _token: zenoh::liveliness::LivelinessToken,
}

/// The claim protocol: declares `robot`'s claim token on `op`, then asks the hub's arbiter
/// ([`crate::arbiter`]). Goes ahead only when the arbiter names `robot` as the holder;
/// otherwise withdraws and names the holder, or [`UNANSWERED`] when no answer came.
pub fn claim(
    bus: &Bus,
    keys: &Keys,
    op: &str,
    robot: &str,
) -> Result<Result<Held, String>, ZenohError> {
    let token = bus.token(&keys.claim(op, robot))?;
    match bus.ask_arbiter(&keys.arbiter(op, robot), "", CLAIM_QUERY)? {
        Some(holder) if holder == robot => Ok(Ok(Held {
            op: op.to_string(),
            robot: robot.to_string(),
            _token: token,
        })),
        Some(holder) => Ok(Err(holder)),
        None => {
            // The arbiter may have granted it with the answer lost: give it up again.
            drop(token);
            bus.ask_arbiter(&keys.arbiter(op, robot), RELEASE, CLAIM_QUERY)?;
            Ok(Err(UNANSWERED.to_string()))
        }
    }
}

/// Gives a won claim up, once the operation's result is in.
pub fn release(bus: &Bus, keys: &Keys, held: Held) -> Result<(), ZenohError> {
    let Held { op, robot, _token } = held;
    drop(_token);
    // Unanswered, the hold still ends with this coordinator's session.
    bus.ask_arbiter(&keys.arbiter(&op, &robot), RELEASE, CLAIM_QUERY)?;
    Ok(())
}
