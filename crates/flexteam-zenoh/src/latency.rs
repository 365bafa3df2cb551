//! The coordination overhead over Zenoh, measured: the round trip from a dispatch to the hardware agent until its result is back, the claim, and how both grow with the robots of a cell.
//!
//! `flexteam bench --zenoh` runs it. Each robot is a coordinator session and an echo
//! hardware session of its own (as separate programs would be), on loopback; the hardware
//! answers at once and publishes an observation for every command, so every robot also
//! receives the others' shared observations, as in a real team. What is measured is
//! therefore the protocol's cost alone: a real robot's motion is added on top of it.

use crate::ZenohError;
use crate::bus::{Bus, Inbound};
use crate::cell_file::Network;
use flexteam_protocol::{
    Action, HardwareCommand, HardwareResult, Message, Outcome, Perceived, SeenAt, Step, VERSION,
    XY, keys::Keys,
};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Medians and spread of one measure, microseconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub median_us: f64,
    pub p90_us: f64,
    pub max_us: f64,
}

impl Spread {
    fn of(mut v: Vec<f64>) -> Spread {
        v.sort_by(f64::total_cmp);
        let at = |q: f64| {
            v.get(((v.len() as f64 - 1.0) * q).round() as usize)
                .copied()
                .unwrap_or(f64::NAN)
        };
        Spread {
            median_us: at(0.5),
            p90_us: at(0.9),
            max_us: v.last().copied().unwrap_or(f64::NAN),
        }
    }
}

/// One team size.
#[derive(Debug, Clone, PartialEq)]
pub struct Latency {
    pub robots: usize,
    pub actions_per_robot: usize,
    /// Command published → result received.
    pub round_trip: Spread,
    /// Token declared → the arbiter's answer, plus giving the operation back afterwards.
    pub claim: Spread,
    /// Shared observations each coordinator received per own action.
    pub shared_per_action: f64,
}

fn network(port: u16) -> Network {
    Network::loopback(port)
}

/// Measures `robots` robots doing `actions` dispatches each (claim, command, result) at
/// once, each robot starting its next action `pace` after the last one's result (the
/// robot's motion; zero: back to back, a load no cell produces).
pub fn measure(
    robots: usize,
    actions: usize,
    pace: Duration,
    port: u16,
) -> Result<Latency, ZenohError> {
    let net = network(port);
    let keys = Keys::new(&format!("bench{port}"))?;
    let (hub_tx, _hub_rx) = mpsc::channel();
    let hub = Bus::open(&net, true, keys.clone(), hub_tx)?;
    let names: Vec<String> = (1..=robots).map(|i| format!("r{i}")).collect();
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let mut echoes = Vec::new();
    for r in &names {
        let (net, keys, r, stop) = (net.clone(), keys.clone(), r.clone(), stop.clone());
        echoes.push(std::thread::spawn(move || echo(&net, keys, &r, &stop)));
    }
    let mut coords = Vec::new();
    for r in &names {
        let (net, keys, r) = (net.clone(), keys.clone(), r.clone());
        let all = names.clone();
        coords.push(std::thread::spawn(move || {
            dispatch(&net, keys, &r, &all, actions, pace)
        }));
    }
    let mut rt = Vec::new();
    let mut claim = Vec::new();
    let mut shared = 0usize;
    for c in coords {
        let (a, b, s) = c
            .join()
            .map_err(|_| ZenohError::Engine("a benchmark thread panicked".into()))??;
        rt.extend(a);
        claim.extend(b);
        shared += s;
    }
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    for e in echoes {
        let _ = e.join();
    }
    hub.close();
    Ok(Latency {
        robots,
        actions_per_robot: actions,
        round_trip: Spread::of(rt),
        claim: Spread::of(claim),
        shared_per_action: shared as f64 / (robots * actions) as f64,
    })
}

/// A hardware agent that answers every command at once, and shares an observation.
fn echo(
    net: &Network,
    keys: Keys,
    robot: &str,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<(), ZenohError> {
    let (tx, rx) = mpsc::channel();
    let mut bus = Bus::open(net, false, keys.clone(), tx)?;
    bus.subscribe(&keys.command(robot), "command")?;
    let _alive = bus.token(&keys.alive("hardware", robot))?;
    while !stop.load(std::sync::atomic::Ordering::Relaxed) {
        let Ok(Inbound::Sample { payload, .. }) = rx.recv_timeout(Duration::from_millis(50)) else {
            continue;
        };
        let cmd = HardwareCommand::decode(&payload)?;
        let result = HardwareResult {
            v: VERSION,
            session: cmd.session.clone(),
            seq: cmd.seq,
            robot: robot.to_string(),
            t: 0.0,
            outcome: Outcome::Done,
        };
        bus.publish(&keys.result(robot), &result)?;
        let seen = Perceived {
            v: VERSION,
            session: cmd.session,
            seq: cmd.seq,
            robot: robot.to_string(),
            t: 0.0,
            camera: XY { x: 0.0, y: 0.0 },
            seen: vec![SeenAt {
                position: "p".into(),
                observation: flexteam_protocol::Observation::Empty,
            }],
        };
        bus.publish(&keys.seen(robot), &seen)?;
    }
    bus.close();
    Ok(())
}

type Samples = (Vec<f64>, Vec<f64>, usize);

/// A coordinator's part: claim, dispatch, wait, `actions` times.
fn dispatch(
    net: &Network,
    keys: Keys,
    robot: &str,
    all: &[String],
    actions: usize,
    pace: Duration,
) -> Result<Samples, ZenohError> {
    let (tx, rx) = mpsc::channel();
    let mut bus = Bus::open(net, false, keys.clone(), tx)?;
    bus.subscribe(&keys.result(robot), "result")?;
    bus.subscribe(&keys.all_seen(), "seen")?;
    bus.watch(&keys.alive_of("hardware"), "hardware")?;
    // Everyone's hardware visible: the mesh is complete before anything is timed.
    let mut up = std::collections::BTreeSet::new();
    let until = Instant::now() + Duration::from_secs(20);
    while up.len() < all.len() {
        if Instant::now() > until {
            return Err(ZenohError::Timeout(
                "the benchmark's agents never all appeared".into(),
            ));
        }
        if let Ok(Inbound::Liveliness {
            key, alive: true, ..
        }) = rx.recv_timeout(Duration::from_millis(100))
        {
            up.insert(key);
        }
    }
    let session = format!("{robot}-bench");
    let (mut rt, mut claim, mut shared) = (Vec::new(), Vec::new(), 0usize);
    for seq in 1..=actions as u64 {
        let op = format!("{robot}-op{seq}");
        let t0 = Instant::now();
        let token = match crate::coordinator::claim(&bus, &keys, &op, robot)? {
            Ok(token) => token,
            Err(other) => {
                return Err(ZenohError::Engine(format!(
                    "{op} claimed by {other}, nobody else should"
                )));
            }
        };
        claim.push(t0.elapsed().as_secs_f64() * 1e6);
        let cmd = HardwareCommand {
            v: VERSION,
            session: session.clone(),
            seq,
            action: Action::Execute {
                op: op.clone(),
                steps: vec![Step::Process {
                    position: "p".into(),
                    at: XY { x: 0.0, y: 0.0 },
                    process: "stamp".into(),
                }],
            },
        };
        let t1 = Instant::now();
        bus.publish(&keys.command(robot), &cmd)?;
        loop {
            match rx.recv_timeout(Duration::from_secs(5)) {
                Ok(Inbound::Sample {
                    tag: "result",
                    payload,
                    ..
                }) => {
                    let r = HardwareResult::decode(&payload)?;
                    if r.seq == seq && r.session == session {
                        break;
                    }
                }
                Ok(Inbound::Sample { tag: "seen", .. }) => shared += 1,
                Ok(_) => {}
                Err(_) => {
                    return Err(ZenohError::Timeout(format!(
                        "no result for {op} within 5 s"
                    )));
                }
            }
        }
        rt.push(t1.elapsed().as_secs_f64() * 1e6);
        // Giving the operation back is part of what a claim costs.
        let t2 = Instant::now();
        crate::coordinator::release(&bus, &keys, token)?;
        if let Some(last) = claim.last_mut() {
            *last += t2.elapsed().as_secs_f64() * 1e6;
        }
        // The robot moves; meanwhile the others' observations keep arriving.
        let until = Instant::now() + pace;
        while let Some(left) = until.checked_duration_since(Instant::now()) {
            match rx.recv_timeout(left) {
                Ok(Inbound::Sample { tag: "seen", .. }) => shared += 1,
                Ok(_) => {}
                Err(_) => break,
            }
        }
    }
    while let Ok(m) = rx.try_recv() {
        if let Inbound::Sample { tag: "seen", .. } = m {
            shared += 1;
        }
    }
    bus.close();
    Ok((rt, claim, shared.saturating_sub(actions)))
}
