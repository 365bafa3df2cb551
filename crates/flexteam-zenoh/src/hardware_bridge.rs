//! The hardware agent for the virtual cell: the bridge between a coordinator's commands and the virtual robot controller, as a robot integrator's agent is the bridge to a real controller.
//!
//! It owns nothing that a crash could lose: the robot (here the virtual cell's) keeps
//! its state, finishing a motion in progress, and a restarted bridge carries on. That is
//! what makes `kill -9` of a hardware agent survivable; see `docs/agent-protocol.md`.

use crate::ZenohError;
use crate::bus::{Bus, Inbound};
use crate::cell_file::Network;
use crate::coordinator::STOP_MOTION_PATIENCE;
use flexteam_protocol::{
    Action, Control, ControlCommand, HardwareCommand, HardwareResult, ImageHeader, Message,
    keys::Keys,
};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// The session lease set in [`crate::bus::config`].
const LEASE: Duration = Duration::from_secs(3);
/// How long the bridge may be cut off from the cell's hub before it starts afresh.
const CUT_OFF: Duration = Duration::from_secs(2);

/// Runs until an operator stops the cell.
///
/// A link that was cut (a frozen process, a cable) and comes back is not taken up again
/// by the old session: it stays linked to the agents it meshed with, but not to the hub,
/// and so is invisible to the coordinator. When the bridge has not been linked to the hub
/// for `CUT_OFF` it closes its session and opens a new one, which joins afresh.
pub fn run(
    network: &Network,
    keys: Keys,
    robot: &str,
    log: &mut dyn FnMut(&str),
) -> Result<(), ZenohError> {
    let mut first = true;
    loop {
        let (tx, rx) = mpsc::channel();
        let bus = Bus::open(network, false, keys.clone(), tx)?;
        let stopped = serve(bus, &rx, &keys, robot, std::mem::take(&mut first), log)?;
        if stopped {
            return Ok(());
        }
        log("cut off from the cell's network: starting a new session");
    }
}

/// Refuses to start beside another hardware agent of the same robot: both would forward
/// each command, and the robot would be told twice. A token that outlives the lease is a
/// live agent's; one that goes within it was left by an agent just killed, which this one
/// replaces (restarting a killed agent at once is how a crash is survived).
fn refuse_a_second_bridge(bus: &Bus, keys: &Keys, robot: &str) -> Result<(), ZenohError> {
    let key = keys.alive("hardware", robot);
    let until = std::time::Instant::now() + LEASE + Duration::from_secs(1);
    while !bus.alive(&key, Duration::from_millis(300))?.is_empty() {
        if std::time::Instant::now() >= until {
            return Err(ZenohError::AlreadyRunning(format!(
                "robot {robot} of this cell already has a hardware agent: two would each pass on every command to the robot. Stop the other one first (or, when `flexteam run` starts the hardware agents, as it does for a virtual cell unless the cell file says `hardware = \"external\"`, start none yourself)"
            )));
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    Ok(())
}

/// One session's life: `true` when an operator stopped the cell, `false` when cut off.
///
/// A stop that comes while the robot carries out an operation waits for its result (up to
/// [`STOP_MOTION_PATIENCE`]) and passes it on, forwarding no new command: the robot
/// finishes its motion, and the coordinator learns how it ended. The bridge used to leave
/// at once, and the run's journal kept the operation `executing` in a stopped run
/// (regression test `a_stop_during_an_operation_lets_the_robot_finish_it`).
fn serve(
    mut bus: Bus,
    rx: &mpsc::Receiver<Inbound>,
    keys: &Keys,
    robot: &str,
    first: bool,
    log: &mut dyn FnMut(&str),
) -> Result<bool, ZenohError> {
    bus.subscribe(&keys.command(robot), "command")?;
    bus.subscribe(&keys.virtual_done(robot), "done")?;
    bus.subscribe(&keys.virtual_image(robot), "image")?;
    bus.subscribe(&keys.control(), "control")?;
    // Declared alive only once the virtual cell is reachable, so that the coordinator's
    // first command is not forwarded into the void.
    while !bus.has_subscribers(&keys.virtual_do(robot))? {
        std::thread::sleep(Duration::from_millis(50));
    }
    // Asked once linked (the virtual cell is heard), so that the answer covers the cell.
    if first {
        refuse_a_second_bridge(&bus, keys, robot)?;
    }
    let _alive = bus.token(&keys.alive("hardware", robot))?;
    let mut alone_since: Option<std::time::Instant> = None;
    let mut last_tick = std::time::Instant::now();
    // The operation forwarded and not yet answered: (session, seq).
    let mut executing: Option<(String, u64)> = None;
    // When the stop came, while an operation was in progress.
    let mut stopping: Option<std::time::Instant> = None;
    let stopped = loop {
        if let Some(since) = stopping
            && (executing.is_none()
                || since.elapsed() > STOP_MOTION_PATIENCE
                || !bus.has_subscribers(&keys.virtual_do(robot))?)
        {
            break true;
        }
        // A pause in this loop of half the lease or more (the process was frozen, the
        // machine suspended) means the others may have dropped this session, whatever it
        // believes; starting afresh costs a fraction of a second.
        if last_tick.elapsed() > LEASE / 2 {
            break stopping.is_some();
        }
        last_tick = std::time::Instant::now();
        if bus.linked_to_hub() {
            alone_since = None;
        } else if alone_since
            .get_or_insert_with(std::time::Instant::now)
            .elapsed()
            > CUT_OFF
        {
            break stopping.is_some();
        }
        let msg = match rx.recv_timeout(Duration::from_millis(200)) {
            Ok(m) => m,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => break true,
        };
        let Inbound::Sample {
            tag,
            payload,
            attachment,
            ..
        } = msg
        else {
            continue;
        };
        // Each message is read before it is passed on: a garbled command must not reach
        // the robot, and a garbled answer must not reach the coordinator.
        match tag {
            // Stopped: nothing new for the robot.
            "command" if stopping.is_some() => {}
            "command" => match HardwareCommand::decode(&payload) {
                Ok(c) => {
                    executing = matches!(c.action, Action::Execute { .. })
                        .then(|| (c.session.clone(), c.seq));
                    // The virtual cell restarting: hold the command until it is back (the
                    // coordinator repeats it anyway).
                    let until = std::time::Instant::now() + CUT_OFF;
                    while !bus.has_subscribers(&keys.virtual_do(robot))?
                        && std::time::Instant::now() < until
                    {
                        std::thread::sleep(Duration::from_millis(50));
                    }
                    bus.publish(&keys.virtual_do(robot), &c)?
                }
                Err(e) => log(&format!("refused a command: {e}")),
            },
            "done" => match HardwareResult::decode(&payload) {
                Ok(r) => {
                    if executing
                        .as_ref()
                        .is_some_and(|(session, seq)| *session == r.session && *seq == r.seq)
                    {
                        executing = None;
                    }
                    bus.publish(&keys.result(robot), &r)?
                }
                Err(e) => log(&format!("dropped a result of the virtual cell: {e}")),
            },
            "image" => match attachment.as_deref().map(ImageHeader::decode) {
                Some(Ok(h)) => bus.publish_with(&keys.image(robot), payload, &h)?,
                Some(Err(e)) => log(&format!("dropped an image: {e}")),
                None => log("dropped an image without its header"),
            },
            "control" => {
                if let Ok(ControlCommand::Stop) = Control::decode(&payload).map(|c| c.command) {
                    if executing.is_none() {
                        break true;
                    }
                    stopping.get_or_insert_with(std::time::Instant::now);
                }
            }
            _ => {}
        }
    };
    bus.close();
    Ok(stopped)
}
