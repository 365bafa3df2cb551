//! The virtual cell as a program: the simulator in wall-clock time (scaled by a speed), with its simulated people, behind the robot-controller protocol that the hardware agents talk to.
//!
//! It plays the part of the table, the people, the robot controllers and the cameras. The
//! simulator's clock follows the wall clock × speed; a command starts at the simulated
//! instant it arrives, and its answer is published when the simulated clock reaches its
//! end. A command for a robot still busy (a restarted hardware agent, a restarted
//! coordinator) waits until that robot's motion ends: the controller finishes what it
//! started, as a real one does. Its trace is the simulator's, the physical truth that
//! `flexteam replay` checks.

use crate::ZenohError;
use crate::bus::{Bus, Inbound};
use crate::cell_file::Network;
use crate::coordinator::STOP_MOTION_PATIENCE;
use crate::task::LoadedTask;
use flexteam_engine::{Outcome, Point, SensorOp};
use flexteam_protocol::{
    Action, Control, ControlCommand, HardwareCommand, HardwareResult, ImageHeader, Message,
    Outcome as WireOutcome, PositionRef, VERSION, XY, keys::Keys,
};
use flexteam_sim::virtual_cell::{Answer, RobotAction, VirtualCell};
use flexteam_sim::{RunOptions, RunResult, Scenario};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};

/// How the virtual cell runs.
#[derive(Debug, Clone)]
pub struct VirtualOptions {
    pub seed: u64,
    /// Simulated seconds per wall-clock second.
    pub speed: f64,
    /// Listen on the cell's hub endpoints.
    pub hub: bool,
    /// The strategy of the cell's coordinators, named in the trace's `start` line.
    pub coordinators: Option<flexteam_engine::Strategy>,
}

#[derive(Debug)]
struct Current {
    session: String,
    seq: u64,
    positions: Vec<PositionRef>,
    /// An operation (not a look or a wait): what a stop lets finish.
    executes: bool,
}

/// Runs until an operator stops the cell; returns the simulator's result (report, trace).
///
/// `on_trace` gets every trace line as it is written (they are also published on the
/// cell's `virtual/trace` key).
pub fn run(
    network: &Network,
    keys: Keys,
    task: &LoadedTask,
    scenario: &Scenario,
    opts: &VirtualOptions,
    on_trace: &mut dyn FnMut(&str),
    log: &mut dyn FnMut(&str),
) -> Result<RunResult, ZenohError> {
    let options = RunOptions {
        trace: true,
        ..RunOptions::default()
    };
    let mut vc = VirtualCell::new(&task.cell, scenario, opts.coordinators, opts.seed, &options)
        .map_err(|e| ZenohError::Engine(e.to_string()))?;
    let (tx, rx) = mpsc::channel();
    let mut bus = Bus::open(network, opts.hub, keys.clone(), tx)?;
    bus.subscribe(&keys.virtual_do_any(), "do")?;
    bus.subscribe(&keys.control(), "control")?;
    bus.subscribe(&keys.virtual_trace_resend(), "resend")?;
    let _alive = bus.token(&keys.alive("cell", "virtual"))?;
    // Every line published so far, to publish again to a journal that missed some.
    let mut published: Vec<String> = Vec::new();
    let publish_line = |bus: &Bus, n: usize, line: &str| {
        // The journal's copy; the cell's own trace file does not depend on it.
        let _ = bus.publish_raw_with(
            &keys.virtual_trace(),
            line.as_bytes().to_vec(),
            n.to_string().into_bytes(),
        );
    };
    let robots: Vec<String> = vc.robots().iter().map(|s| s.to_string()).collect();
    let mut current: Vec<Option<Current>> = robots.iter().map(|_| None).collect();
    let mut queued: Vec<Option<HardwareCommand>> = robots.iter().map(|_| None).collect();
    // Per robot, the last answer published: a repeated command gets it again.
    let mut answered: Vec<Option<Answered>> = robots.iter().map(|_| None).collect();
    let mut emitted = 0;
    let start = Instant::now();
    let clock = |speed: f64| start.elapsed().as_secs_f64() * speed;
    // When the stop came. A stop lets the robots finish the operations they are carrying
    // out (up to `STOP_MOTION_PATIENCE`), starting nothing new: a virtual cell that ended
    // at once cut a motion off in the middle, which a robot controller does not do.
    let mut stopping: Option<Instant> = None;
    loop {
        if let Some(since) = stopping
            && (!current.iter().flatten().any(|c| c.executes)
                || since.elapsed() > STOP_MOTION_PATIENCE)
        {
            break;
        }
        let now = clock(opts.speed).max(vc.now_s());
        let answers = vc
            .advance_to(now)
            .map_err(|e| ZenohError::Engine(e.to_string()))?;
        for a in answers {
            let r = a.robot();
            let Some(cur) = current[r].take() else {
                continue;
            };
            answered[r] = Some(publish_answer(&bus, &keys, &robots[r], cur, a)?);
        }
        for (r, q) in queued.iter_mut().enumerate() {
            if stopping.is_none()
                && current[r].is_none()
                && !vc.is_busy(r)
                && let Some(cmd) = q.take()
            {
                current[r] = start_command(&mut vc, &bus, &keys, task, r, &robots[r], cmd)?;
            }
        }
        for line in vc.take_trace() {
            emitted += 1;
            on_trace(&line);
            publish_line(&bus, published.len(), &line);
            published.push(line);
        }
        let wait = match vc.next_event_s() {
            Some(next) => ((next - clock(opts.speed)) / opts.speed).clamp(0.0, 0.05),
            None => 0.05,
        };
        match rx.recv_timeout(Duration::from_secs_f64(wait)) {
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
            Ok(Inbound::Sample {
                tag, key, payload, ..
            }) => match tag {
                "control" => {
                    if let Ok(ControlCommand::Stop) = Control::decode(&payload).map(|c| c.command) {
                        stopping.get_or_insert_with(Instant::now);
                    }
                }
                "resend" => {
                    let from = std::str::from_utf8(&payload)
                        .ok()
                        .and_then(|s| s.trim().parse::<usize>().ok());
                    for (n, line) in published
                        .iter()
                        .enumerate()
                        .skip(from.unwrap_or(usize::MAX))
                    {
                        publish_line(&bus, n, line);
                    }
                }
                "do" => {
                    let Some(robot) = keys.parse_virtual_do(&key) else {
                        continue;
                    };
                    let Some(r) = robots.iter().position(|x| *x == robot) else {
                        log(&format!(
                            "a command for robot `{robot}`, which this virtual cell does not have (its robots: {})",
                            robots.join(", ")
                        ));
                        continue;
                    };
                    let cmd = match HardwareCommand::decode(&payload) {
                        Ok(c) => c,
                        Err(e) => {
                            log(&format!("refused a command for `{robot}`: {e}"));
                            continue;
                        }
                    };
                    // Bring the world to the instant the command arrived.
                    let now = clock(opts.speed).max(vc.now_s());
                    for a in vc
                        .advance_to(now)
                        .map_err(|e| ZenohError::Engine(e.to_string()))?
                    {
                        let ar = a.robot();
                        if let Some(cur) = current[ar].take() {
                            answered[ar] = Some(publish_answer(&bus, &keys, &robots[ar], cur, a)?);
                        }
                    }
                    let same = |s: &str, q: u64| s == cmd.session && q == cmd.seq;
                    if current[r].as_ref().is_some_and(|c| same(&c.session, c.seq))
                        || queued[r].as_ref().is_some_and(|c| same(&c.session, c.seq))
                    {
                        // A repeat of what the robot is doing, or will do next.
                        continue;
                    }
                    if let Some(a) = answered[r]
                        .as_ref()
                        .filter(|a| same(&a.result.session, a.result.seq))
                    {
                        a.publish(&bus, &keys, &robot)?;
                        continue;
                    }
                    if stopping.is_some() {
                        // Stopped: nothing new is started.
                        continue;
                    }
                    if current[r].is_some() || vc.is_busy(r) {
                        // The newest command wins: an older one was a dead session's.
                        queued[r] = Some(cmd);
                    } else {
                        current[r] = start_command(&mut vc, &bus, &keys, task, r, &robot, cmd)?;
                    }
                }
                _ => {}
            },
            Ok(Inbound::Liveliness { .. }) => {}
        }
    }
    let result = vc.finish();
    // What came after the last lines handed out: the rest of the trace and its `end`.
    for line in result.trace.iter().skip(emitted) {
        on_trace(line);
        publish_line(&bus, published.len(), line);
        published.push(line.clone());
    }
    bus.close();
    Ok(result)
}

fn refuse(
    bus: &Bus,
    keys: &Keys,
    robot: &str,
    cmd: &HardwareCommand,
    t: f64,
    reason: String,
) -> Result<Option<Current>, ZenohError> {
    let r = HardwareResult {
        v: VERSION,
        session: cmd.session.clone(),
        seq: cmd.seq,
        robot: robot.to_string(),
        t,
        outcome: WireOutcome::Refused { reason },
    };
    bus.publish(&keys.virtual_done(robot), &r)?;
    Ok(None)
}

fn start_command(
    vc: &mut VirtualCell<'_>,
    bus: &Bus,
    keys: &Keys,
    task: &LoadedTask,
    r: usize,
    robot: &str,
    cmd: HardwareCommand,
) -> Result<Option<Current>, ZenohError> {
    let t = vc.now_s();
    let (action, positions) = match &cmd.action {
        Action::Sense { camera, positions } => {
            if !(camera.x.is_finite() && camera.y.is_finite()) {
                return refuse(
                    bus,
                    keys,
                    robot,
                    &cmd,
                    t,
                    "camera pose is not finite".into(),
                );
            }
            let op = SensorOp {
                camera: Point::new(camera.x, camera.y),
                positions: positions.iter().map(|p| p.id.clone()).collect(),
            };
            (RobotAction::Sense(op), positions.clone())
        }
        Action::Execute { op, .. } => match task.op_index(op) {
            Some(i) => (RobotAction::Execute { op: i }, Vec::new()),
            None => {
                return refuse(
                    bus,
                    keys,
                    robot,
                    &cmd,
                    t,
                    format!(
                        "operation `{op}` is not in the model this virtual cell runs ({}); restart the virtual cell with the new model",
                        task.name
                    ),
                );
            }
        },
        Action::Wait { max_s } => {
            if !(max_s.is_finite() && *max_s >= 0.0) {
                return refuse(bus, keys, robot, &cmd, t, format!("wait of {max_s} s"));
            }
            (RobotAction::Wait { max_s: *max_s }, Vec::new())
        }
    };
    let executes = matches!(action, RobotAction::Execute { .. });
    match vc.command(r, action) {
        Ok(()) => Ok(Some(Current {
            session: cmd.session,
            seq: cmd.seq,
            positions,
            executes,
        })),
        Err(e) => refuse(bus, keys, robot, &cmd, t, e.to_string()),
    }
}

/// An answer as published, kept to publish again.
struct Answered {
    image: Option<(Vec<u8>, ImageHeader)>,
    result: HardwareResult,
}

impl Answered {
    fn publish(&self, bus: &Bus, keys: &Keys, robot: &str) -> Result<(), ZenohError> {
        if let Some((pixels, header)) = &self.image {
            bus.publish_with(&keys.virtual_image(robot), pixels.clone(), header)?;
        }
        bus.publish(&keys.virtual_done(robot), &self.result)
    }
}

fn publish_answer(
    bus: &Bus,
    keys: &Keys,
    robot: &str,
    cur: Current,
    answer: Answer,
) -> Result<Answered, ZenohError> {
    let t = answer.t();
    let mut image_out = None;
    let outcome = match answer {
        Answer::Seen { camera, image, .. } => {
            let camera = XY {
                x: camera.x,
                y: camera.y,
            };
            let header = ImageHeader {
                v: VERSION,
                session: cur.session.clone(),
                seq: cur.seq,
                robot: robot.to_string(),
                t,
                camera,
                width: image.width(),
                height: image.height(),
                positions: cur.positions,
            };
            image_out = Some((image.into_raw(), header));
            WireOutcome::Captured { camera }
        }
        Answer::Executed { outcome, .. } => match outcome {
            Outcome::Done => WireOutcome::Done,
            Outcome::Failed(reason) | Outcome::Yielded(reason) => WireOutcome::Failed { reason },
        },
        Answer::Woke { .. } => WireOutcome::Woke,
    };
    let r = HardwareResult {
        v: VERSION,
        session: cur.session,
        seq: cur.seq,
        robot: robot.to_string(),
        t,
        outcome,
    };
    let answered = Answered {
        image: image_out,
        result: r,
    };
    answered.publish(bus, keys, robot)?;
    Ok(answered)
}
