//! `flexteam run`: execute a task with the cell's team for real, journal every event, and resume a run whose coordinator crashed.
//!
//! The run's process is the cell's hub: it listens on the cell's endpoints, runs the
//! coordination agent of each of its robots (one thread and one Zenoh session each, as if
//! they were separate programs), writes the journal, and prints what happens. For a
//! virtual cell it also starts the virtual cell, a hardware agent per robot and a
//! perception agent as child processes of its own binary, unless they are running
//! already (a resumed run finds them alive).

use crate::agent::{CellArg, load_task, session_id};
use crate::trace_feed::{Take, TraceFeed, line_number};
use crate::{stderr, stdout, studio};
use anyhow::{Context, Result, bail};
use flexteam_journal::{Journal, NewRun, OpState, RunId, RunStatus};
use flexteam_protocol::{EventKind, Message, RunEvent, keys::Keys};
use flexteam_zenoh::bus::{Bus, Inbound};
use flexteam_zenoh::coordinator::{self, CoordinatorSpec, Ending};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::{Duration, Instant};

#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The task model (XML).
    task: PathBuf,
    #[command(flatten)]
    cell: CellArg,
    /// Continue the cell's latest unfinished run (its coordinator crashed or was killed): nothing done is redone, it is seen done.
    #[arg(long)]
    resume: bool,
    /// The run journal (SQLite); default: the cell file's, else $XDG_DATA_HOME/flexteam/runs.sqlite.
    #[arg(long, value_name = "FILE")]
    journal: Option<PathBuf>,
    /// With a virtual cell that this run starts: write its physical trace here (JSON Lines, checkable with `flexteam replay`).
    #[arg(long, value_name = "FILE.jsonl")]
    trace: Option<PathBuf>,
    /// Replace an existing trace file.
    #[arg(long)]
    force: bool,
    /// Print each event as a JSON line (the protocol's RunEvent) instead of text.
    #[arg(long)]
    json: bool,
    /// Run only these robots' coordinators here (repeatable; default: every robot of the cell).
    #[arg(long = "robot", value_name = "ID")]
    robots: Vec<String>,
    /// Serve the studio's live monitor of this run on this address (127.0.0.1:0 picks a free port); it stops with the run.
    #[arg(long, value_name = "ADDR")]
    monitor: Option<String>,
    /// With --monitor: every request must carry this token (required for a non-loopback address).
    #[arg(long, requires = "monitor")]
    token: Option<String>,
}

fn unix_ms() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_millis() as i64)
        .unwrap_or(0)
}

/// One line per event, for a terminal or (`json`) for scripts.
pub fn print_event(e: &RunEvent, json: bool) {
    if json {
        let _ = stdout(&format!("{}\n", String::from_utf8_lossy(&e.encode())));
        return;
    }
    let what = match &e.event {
        EventKind::Started { task, strategy } => format!("started {task} ({strategy})"),
        EventKind::Sensed { seen, .. } => format!("looked at {} positions", seen.len()),
        EventKind::Dispatched { op } => format!("dispatched {op}"),
        EventKind::Yielded { op, to } => format!("left {op} to {to}, who claimed it first"),
        EventKind::Executed { op } => format!("executed {op}"),
        EventKind::Failed { op, reason } if op.is_empty() => reason.clone(),
        EventKind::Failed { op, reason } => format!("{op} failed: {reason}"),
        EventKind::Completed { op, how } => format!("{op} completed ({how})"),
        EventKind::Deferred { op } => format!("{op} seems in progress by someone else: waiting"),
        EventKind::Retried { op } => format!("{op} back to the candidates"),
        EventKind::GaveUp {
            op,
            failures,
            reason,
        } => format!("gave up {op} after {failures} failures: {reason}"),
        EventKind::Lost { op } => {
            format!("lost the hardware agent during {op}; waiting for it to return")
        }
        EventKind::Paused => "paused".into(),
        EventKind::Resumed => "resumed".into(),
        EventKind::Reloaded { task } => format!("continues with the new model {task}"),
        EventKind::Finished => "finished: every operation is done".into(),
        EventKind::Stopped => "stopped by the operator".into(),
    };
    if matches!(e.event, EventKind::Sensed { .. }) {
        return;
    }
    let _ = stdout(&format!("{:>9.1} s  {:<6} {what}\n", e.t, e.robot));
}

fn event_kind(e: &EventKind) -> &'static str {
    match e {
        EventKind::Started { .. } => "started",
        EventKind::Sensed { .. } => "sensed",
        EventKind::Dispatched { .. } => "dispatched",
        EventKind::Yielded { .. } => "yielded",
        EventKind::Executed { .. } => "executed",
        EventKind::Failed { .. } => "failed",
        EventKind::Completed { .. } => "completed",
        EventKind::Deferred { .. } => "deferred",
        EventKind::Retried { .. } => "retried",
        EventKind::GaveUp { .. } => "gave_up",
        EventKind::Lost { .. } => "lost",
        EventKind::Paused => "paused",
        EventKind::Resumed => "resumed",
        EventKind::Reloaded { .. } => "reloaded",
        EventKind::Finished => "finished",
        EventKind::Stopped => "stopped",
    }
}

/// What an event says about an operation's state, for the journal.
fn op_state(e: &RunEvent) -> Option<(&str, OpState, Option<&str>)> {
    let robot = Some(e.robot.as_str());
    match &e.event {
        EventKind::Dispatched { op } => Some((op, OpState::Executing, robot)),
        EventKind::Executed { op } => Some((op, OpState::Done, robot)),
        EventKind::Completed { op, how } => Some((
            op,
            OpState::Done,
            (how == "executed").then_some(e.robot.as_str()),
        )),
        EventKind::Deferred { op } => Some((op, OpState::InProgress, None)),
        EventKind::Yielded { op, to } => Some((op, OpState::InProgress, Some(to.as_str()))),
        EventKind::Retried { op } => Some((op, OpState::Candidate, None)),
        EventKind::Failed { op, .. } if !op.is_empty() => Some((op, OpState::Candidate, None)),
        _ => None,
    }
}

fn journal_path(args: &RunArgs, cell: &flexteam_zenoh::CellFile) -> Result<PathBuf> {
    if let Some(p) = &args.journal {
        return Ok(p.clone());
    }
    if let Some(p) = &cell.journal {
        return Ok(p.clone());
    }
    let dir = studio::data_dir()?;
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    Ok(dir.join("runs.sqlite"))
}

pub fn run(args: RunArgs) -> Result<u8> {
    let cell = args.cell.read()?;
    let keys = Keys::new(&cell.name)?;
    let task = Arc::new(load_task(&args.task)?);
    let strategy = crate::agent::cell_strategy(&cell)?;
    let robots: Vec<String> = if args.robots.is_empty() {
        cell.robots.clone()
    } else {
        for r in &args.robots {
            crate::agent::in_cell(&cell, r)?;
        }
        args.robots.clone()
    };
    // Everything the agents this run starts would refuse, refused here, before the journal
    // records a run: a refusal in an agent left the run waiting for it.
    let spawns = cell.virtual_cell.as_ref().is_some_and(|v| v.spawn_agents);
    if spawns {
        let (scenario, its_robots) = crate::agent::scenario_and_its_robots(&cell)?;
        task.cell
            .check_scenario(&scenario)
            .with_context(|| format!("the virtual cell of cell file {}", cell.source))?;
        // A virtual cell runs until stopped: without people, what only people may do would
        // keep it waiting for ever, where a simulation would have stalled.
        let left_to_people: Vec<&str> = task
            .cell
            .plan
            .ops
            .iter()
            .filter(|o| o.for_people_only())
            .map(|o| o.id.as_str())
            .collect();
        // Only a robot the scenario file has: the cell's robots made up without one have the
        // default, which the note called the scenario's (a cell with no scenario at all and
        // verify_max_age_s = 3 was told its scenario gave 0).
        if let Some(r) = its_robots
            .iter()
            .find(|r| r.verify_max_age_s != cell.verify_max_age_s)
        {
            stderr(&format!(
                "flexteam run: note: the virtual cell's scenario gives its robot `{}` verify_max_age_s = {}, which a run does not use: its coordinators use the cell file's verify_max_age_s ({})\n",
                r.id, r.verify_max_age_s, cell.verify_max_age_s
            ));
        }
        if scenario.humans.is_empty() && !left_to_people.is_empty() {
            bail!(
                "{} leaves {} to the people (capability 0), and the virtual cell of cell file {} has none: the run could never finish; give [virtual] humans = 1 or more, or a scenario with a [[human]]",
                args.task.display(),
                left_to_people.join(", "),
                cell.source
            );
        }
    }
    let interrupted = interrupts()?;
    let jpath = journal_path(&args, &cell)?;
    if let Some(t) = &args.trace {
        if !spawns {
            bail!("--trace records a virtual cell this run starts; this cell starts none");
        }
        let inputs: Vec<&Path> = std::iter::once(args.task.as_path())
            .chain(args.cell.cell.as_deref())
            .collect();
        // The journal too: a trace written over it destroyed every run it held.
        let journal = format!("the run journal {}", jpath.display());
        crate::files::distinct_outputs(&inputs, &[(&journal, &jpath), ("--trace", t)])?;
        crate::files::check_new(t, args.force)?;
    }
    // The cell's network before the journal: a run that cannot open the hub (another run
    // of the cell holds its port) must not be journaled as one that never finished. The
    // configuration first, so that only a failure to open the session gets the guess below.
    let config = flexteam_zenoh::bus::config(&cell.network, true)?;
    let (hub_tx, hub_rx) = mpsc::channel();
    let mut hub = Bus::open_with(config, true, keys.clone(), hub_tx).map_err(|e| {
        let why = e.to_string();
        let listen = cell.network.listen.join(", ");
        // Only a port in use points at another run; anything else is the address itself.
        if why.contains("in use") {
            anyhow::anyhow!(
                "cannot open the cell's hub on {listen}: is another `flexteam run` using cell `{}`? Stop it, or change [network] listen in the cell file ({why})",
                cell.name
            )
        } else {
            anyhow::anyhow!(
                "cannot open the cell's hub on {listen} ({why}): give [network] listen in the cell file endpoints this machine can listen on, such as \"tcp/127.0.0.1:7447\""
            )
        }
    })?;
    // After the hub: a run that cannot open it printed a monitor address that led nowhere.
    let mut monitor =
        crate::run_monitor::Monitor::start(args.monitor.as_deref(), args.token.as_deref())?;
    hub.subscribe(&keys.all_events(), "event")?;
    hub.subscribe(&keys.virtual_trace(), "trace")?;
    hub.subscribe(&keys.control(), "control")?;
    if interrupted.load(Ordering::SeqCst) {
        bail!("interrupted before the run began: nothing was journaled, and no agent started");
    }
    let mut journal = Journal::open(&jpath)?;
    let mut feed = TraceFeed::new(0);
    let mut since = 0.0;
    let run_id = if args.resume {
        let Some(prev) = journal.latest_unfinished(&cell.name)? else {
            bail!(
                "the journal {} has no unfinished run of cell `{}` to resume; start one without --resume",
                jpath.display(),
                cell.name
            );
        };
        let xml = journal.task_xml(prev.id)?;
        if flexteam_journal::digest(&xml) != flexteam_journal::digest(&task.xml) {
            bail!(
                "run {} was started with another version of the task than {}; resume it with the same file, or start a new run without --resume",
                prev.id,
                args.task.display()
            );
        }
        // A virtual cell's table (what the robots and people did) lives in the virtual cell:
        // a fresh one would start again from the model's table and redo all of it.
        if spawns && !wait_alive(&hub, &keys.alive("cell", "virtual"), REJOIN_PATIENCE)? {
            bail!(
                "run {} of cell `{}` cannot be resumed: its virtual cell is no longer running, and the table it simulated (what the robots and the people had done) went with it; a resumed run would start again from the model's table and do everything again. Start a new run without --resume (it marks run {} abandoned)",
                prev.id,
                cell.name,
                prev.id
            );
        }
        since = journal.reached(prev.id)?;
        journal.resumed(prev.id, unix_ms())?;
        // What the virtual cell wrote while no hub recorded it comes first.
        feed = TraceFeed::new(journal.trace(prev.id)?.len() as u64);
        ask_for_trace_from(&hub, &keys, feed.next());
        stderr(&format!(
            "flexteam run: resuming run {} of cell `{}` (journal {})\n",
            prev.id,
            cell.name,
            jpath.display()
        ));
        prev.id
    } else {
        let earlier: Vec<RunId> = journal
            .runs()?
            .into_iter()
            .filter(|r| r.cell == cell.name && r.status == RunStatus::Running)
            .map(|r| r.id)
            .collect();
        // A run that never finished may have left the agents it started running, its
        // virtual cell holding that run's table: a new run begins with the model's table.
        if spawns && !earlier.is_empty() {
            stop_left_agents(&hub, &keys)?;
            // The left virtual cell's last lines: not this run's.
            std::thread::sleep(Duration::from_millis(200));
            while hub_rx.try_recv().is_ok() {}
        }
        let id = journal.begin(
            &NewRun {
                task_name: task.cell.task.name.clone(),
                task_xml: task.xml.clone(),
                cell: cell.name.clone(),
                robots: robots.clone(),
                strategy: strategy.name().to_string(),
                started_unix_ms: unix_ms(),
            },
            &task.op_ids(),
        )?;
        for prev in &earlier {
            journal.abandon(*prev, id, unix_ms())?;
            stderr(&format!(
                "flexteam run: note: run {prev} of this cell never finished and is now abandoned (`flexteam run --resume` would have continued it)\n"
            ));
        }
        stderr(&format!(
            "flexteam run: run {id} of cell `{}` (journal {})\n",
            cell.name,
            jpath.display()
        ));
        id
    };

    monitor.open(run_id.0.max(0) as u64, &task, &args.task, &cell.robots);
    let mut children = Vec::new();
    // Everything from here on runs with the run journaled and agents started: a run that
    // failed here used to exit with its agents left running and the run `running`.
    let driven = drive(Drive {
        args: &args,
        cell: &cell,
        hub: &hub,
        hub_rx: &hub_rx,
        keys: &keys,
        robots: &robots,
        task: &task,
        strategy,
        since,
        run_id,
        feed,
        interrupted: &interrupted,
        journal: &mut journal,
        monitor: &monitor,
        children: &mut children,
    });
    let (status, failed, agent_failed) = match driven {
        Ok(ended) => ended,
        Err(e) => {
            // A journal error used to end `flexteam run` here with its agents left as
            // orphans and the run `running` (then a reload that dropped the operation in
            // progress, now refused before it is sent). Test: a journal locked by another
            // process, `a_journal_locked_mid_run_fails_the_run_and_stops_its_agents`.
            stderr(&format!(
                "flexteam run: stopping the cell and recording run {run_id} as failed, after: {e:#}\n"
            ));
            publish_stop(&hub, &keys);
            match journal.finish(run_id, RunStatus::Failed, unix_ms()) {
                Ok(()) | Err(flexteam_journal::JournalError::RunEnded { .. }) => {}
                Err(j) => stderr(&format!(
                    "flexteam run: run {run_id} could not be recorded as failed: {j}\n"
                )),
            }
            wait_for_children(&mut children);
            hub.close();
            return Err(e);
        }
    };
    hub.close();
    if let Some(e) = failed {
        return Err(e.into());
    }
    if let Some(why) = agent_failed {
        bail!("run {run_id} failed: {why}");
    }
    stderr(&format!(
        "flexteam run: run {run_id} {}\n",
        match status {
            RunStatus::Completed => "completed",
            RunStatus::Stopped => "stopped",
            _ => "failed",
        }
    ));
    Ok(0)
}

/// How long after a stop `flexteam run` waits for its coordinators to end before it gives
/// up on them: the robots' motions in progress, and then some.
const COORDINATORS_PATIENCE: Duration =
    Duration::from_secs(coordinator::STOP_MOTION_PATIENCE.as_secs() + 15);

/// What [`drive`] works with: the run as journaled and the cell's hub.
struct Drive<'a> {
    args: &'a RunArgs,
    cell: &'a flexteam_zenoh::CellFile,
    hub: &'a Bus,
    hub_rx: &'a mpsc::Receiver<Inbound>,
    keys: &'a Keys,
    robots: &'a [String],
    task: &'a Arc<flexteam_zenoh::LoadedTask>,
    strategy: flexteam_sim::Strategy,
    since: f64,
    run_id: RunId,
    feed: TraceFeed,
    interrupted: &'a AtomicBool,
    journal: &'a mut Journal,
    monitor: &'a crate::run_monitor::Monitor,
    children: &'a mut Vec<(String, Child)>,
}

/// Starts the agents and coordinators of a journaled run, records it until its
/// coordinators end, stops the cell and records the ending. An error returned here has
/// not stopped the cell nor ended the run: the caller does both.
fn drive(
    d: Drive<'_>,
) -> Result<(
    RunStatus,
    Option<flexteam_zenoh::ZenohError>,
    Option<String>,
)> {
    let Drive {
        args,
        cell,
        hub,
        hub_rx,
        keys,
        robots,
        task,
        strategy,
        since,
        run_id,
        feed,
        interrupted,
        journal,
        monitor,
        children,
    } = d;
    let mut trace = JournalTrace {
        feed,
        run: run_id,
        hub,
        keys,
    };
    spawn_agents(args, cell, hub, keys, children)?;
    let mut stopping = false;

    let (ev_tx, ev_rx) = mpsc::channel::<RunEvent>();
    let mut threads = Vec::new();
    for robot in robots {
        let spec = CoordinatorSpec {
            session: session_id(robot),
            robot: robot.clone(),
            strategy,
            network: cell.network.clone(),
            keys: keys.clone(),
            hub: false,
            since,
            verify_max_age_s: cell.verify_max_age_s,
        };
        let task = task.clone();
        let tx = ev_tx.clone();
        threads.push(std::thread::spawn(move || {
            coordinator::run(spec, task, Some(tx))
        }));
    }
    drop(ev_tx);

    let record = |journal: &mut Journal, e: &RunEvent| -> Result<()> {
        journal.record(
            run_id,
            e.t,
            Some(&e.robot),
            event_kind(&e.event),
            &String::from_utf8_lossy(&e.encode()),
        )?;
        if let Some((op, state, by)) = op_state(e) {
            match journal.set_op(run_id, op, state, by, e.t) {
                // An operation the run's model no longer has: a robot that took a reload
                // after finishing what it was doing (a reload is taken between commands),
                // or a coordinator elsewhere on another model. Its event is journaled; the
                // model's operations are what the journal keeps states of.
                Ok(()) | Err(flexteam_journal::JournalError::UnknownOp { .. }) => {}
                Err(e) => return Err(e.into()),
            }
        }
        print_event(e, args.json);
        monitor.event(e);
        Ok(())
    };
    let mut local_done = false;
    let mut agent_failed: Option<String> = None;
    // When the cell was told to stop, by whoever: its coordinators then end soon.
    let mut stop_asked: Option<Instant> = None;
    while !local_done {
        match ev_rx.recv_timeout(Duration::from_millis(20)) {
            Ok(e) => record(journal, &e)?,
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => local_done = true,
        }
        // An agent this run started that ends by itself with an error (its message is on
        // the terminal above) can never answer: the run stops instead of waiting for it.
        if agent_failed.is_none()
            && let Some(why) = failed_child(children)
        {
            stderr(&format!("flexteam run: {why}; stopping the run\n"));
            publish_stop(hub, keys);
            agent_failed = Some(why);
            stop_asked.get_or_insert_with(Instant::now);
        }
        if !stopping && interrupted.load(Ordering::SeqCst) {
            stopping = true;
            stderr(
                "flexteam run: Ctrl-C (or SIGTERM): stopping the run; a robot in the middle of an operation finishes it first (Ctrl-C again quits at once)\n",
            );
            publish_stop(hub, keys);
            stop_asked.get_or_insert_with(Instant::now);
        }
        // A coordinator that does not end after a stop (one that cannot hear the cell)
        // must not keep the run, and the agents it started, going for ever.
        if !local_done && stop_asked.is_some_and(|t| t.elapsed() > COORDINATORS_PATIENCE) {
            bail!(
                "the run's coordinators did not end within {} s of the stop",
                COORDINATORS_PATIENCE.as_secs()
            );
        }
        // The monitor's buttons, published as `flexteam control` publishes them.
        while let Some(command) = monitor.command() {
            if let Err(e) = hub.publish(&keys.control(), &flexteam_protocol::Control::new(command))
            {
                stderr(&format!(
                    "flexteam run: the monitor's command was not sent: {e}
"
                ));
            }
        }
        while let Ok(msg) = hub_rx.try_recv() {
            if let Inbound::Sample {
                tag,
                payload,
                attachment,
                ..
            } = msg
            {
                match tag {
                    "trace" => {
                        trace.take(journal, &payload, attachment.as_deref())?;
                    }
                    "control" => {
                        match flexteam_protocol::Control::decode(&payload).map(|c| c.command) {
                            // A new model mid-run: the journal keeps what the run continues with.
                            Ok(flexteam_protocol::ControlCommand::Reload { name, xml }) => {
                                if let Ok(t) = flexteam_zenoh::LoadedTask::from_xml(&name, &xml) {
                                    warn_of_a_table_the_model_does_not_describe(
                                        journal, run_id, &t,
                                    )?;
                                    journal.reload(run_id, &t.cell.task.name, &xml, &t.op_ids())?;
                                }
                            }
                            Ok(flexteam_protocol::ControlCommand::Stop) => {
                                stop_asked.get_or_insert_with(Instant::now);
                            }
                            _ => {}
                        }
                    }
                    "event" => {
                        if let Ok(e) = RunEvent::decode(&payload)
                            && !robots.contains(&e.robot)
                        {
                            record(journal, &e)?;
                        }
                    }
                    _ => {}
                }
            }
        }
    }
    let mut endings = Vec::new();
    for t in threads {
        match t.join() {
            Ok(r) => endings.push(r),
            Err(_) => bail!("a coordinator thread panicked"),
        }
    }
    let mut failed = None;
    let mut stopped = false;
    for e in endings {
        match e {
            Ok(Ending::Completed) => {}
            Ok(Ending::Stopped) => stopped = true,
            Err(e) => failed = Some(e),
        }
    }
    let status = if failed.is_some() || agent_failed.is_some() {
        RunStatus::Failed
    } else if stopped {
        RunStatus::Stopped
    } else {
        RunStatus::Completed
    };
    // A virtual cell writes its trace's end when it hears the stop: the journal waits for
    // it (a while), so that it holds the whole trace.
    publish_stop(hub, keys);
    let wait = if cell.virtual_cell.is_some() {
        5000
    } else {
        300
    };
    let until = Instant::now() + Duration::from_millis(wait);
    while Instant::now() < until && !trace.feed.ended() {
        if let Ok(Inbound::Sample {
            tag: "trace",
            payload,
            attachment,
            ..
        }) = hub_rx.recv_timeout(Duration::from_millis(50))
        {
            trace.take(journal, &payload, attachment.as_deref())?;
        }
    }
    if !trace.feed.ended() {
        // Perhaps not heard: an agent that was reconnecting just then is told again.
        publish_stop(hub, keys);
    }
    journal.finish(run_id, status, unix_ms())?;
    wait_for_children(children);
    Ok((status, failed, agent_failed))
}

/// Says where a reloaded model expects the table to hold other than what the run's model
/// and its done operations left there (`flexteam_model::carry_over`). The coordinators
/// have taken the model up already; the operator can hand them a mended one.
fn warn_of_a_table_the_model_does_not_describe(
    journal: &Journal,
    run: RunId,
    new: &flexteam_zenoh::LoadedTask,
) -> Result<()> {
    let Ok(old) = flexteam_zenoh::LoadedTask::from_xml("", &journal.task_xml(run)?) else {
        return Ok(());
    };
    let done = journal
        .ops(run)?
        .into_iter()
        .filter(|(_, state, ..)| *state == OpState::Done)
        .map(|(id, ..)| id)
        .collect();
    let registry = flexteam_model::Registry::default();
    let found =
        flexteam_model::carry_over::mismatches(&old.cell.task, &new.cell.task, &registry, &done);
    let holds = |types: &[String]| {
        if types.is_empty() {
            "nothing".to_string()
        } else {
            types.join(" on ")
        }
    };
    for m in &found {
        stderr(&format!(
            "flexteam run: warning: {} does not describe the table as this run left it: {} holds {}, where it expects {} (for {}). Such an operation never becomes active, and the robots leave it to the people. Reload a model that keeps the done operations, or that puts their objects in <objects> where they are now\n",
            new.name,
            m.position,
            holds(&m.now),
            holds(&m.expected),
            m.ops.join(", ")
        ));
    }
    Ok(())
}

/// Starts the virtual cell's agents that are not running yet.
fn spawn_agents(
    args: &RunArgs,
    cell: &flexteam_zenoh::CellFile,
    hub: &Bus,
    keys: &Keys,
    children: &mut Vec<(String, Child)>,
) -> Result<()> {
    let Some(v) = &cell.virtual_cell else {
        return Ok(());
    };
    if !v.spawn_agents {
        return Ok(());
    }
    let exe = std::env::current_exe().context("cannot find this program to start the agents")?;
    let mut cell_arg = Vec::new();
    if let Some(p) = &args.cell.cell {
        cell_arg = vec!["--cell".to_string(), p.display().to_string()];
    }
    // A resumed run's agents may still be reconnecting; a new run's were stopped or are
    // new, and it looks only briefly.
    let patience = if args.resume {
        REJOIN_PATIENCE
    } else {
        Duration::from_millis(500)
    };
    let alive = |key: &str| wait_alive(hub, key, patience);
    let task = args.task.display().to_string();
    // Into the caller's list as each starts: those started before a failure are stopped too.
    let mut spawn = |what: &str, argv: Vec<String>| -> Result<()> {
        // A group of their own: a Ctrl-C at the terminal reaches this run, which stops
        // them in order, and not them, which died at once and lost the run's end.
        let child = Command::new(&exe)
            .args(&argv)
            .process_group(0)
            .spawn()
            .with_context(|| format!("cannot start the {what}"))?;
        children.push((what.to_string(), child));
        Ok(())
    };
    if !alive(&keys.alive("cell", "virtual"))? {
        let mut argv = vec!["agent".into(), "virtual-cell".into(), task.clone()];
        argv.extend(cell_arg.clone());
        if let Some(t) = &args.trace {
            argv.extend(["--trace".to_string(), t.display().to_string()]);
            if args.force {
                argv.push("--force".into());
            }
        }
        spawn("virtual cell", argv)?;
    }
    if !alive(&keys.alive_of("perception"))? {
        let mut argv = vec!["agent".into(), "perception".into(), task.clone()];
        argv.extend(cell_arg.clone());
        spawn("perception agent", argv)?;
    }
    // `hardware = "external"`: each robot's hardware agent is the user's own program.
    // Every robot of the cell gets one, not only those coordinated here: the virtual cell
    // runs on this machine, and a robot whose coordinator joins from elsewhere
    // (`flexteam agent coordinator`) waited forever for its hardware agent.
    let hardware: &[String] = if v.spawn_hardware { &cell.robots } else { &[] };
    for r in hardware {
        if !alive(&keys.alive("hardware", r))? {
            let mut argv = vec![
                "agent".into(),
                "hardware".into(),
                "--virtual-cell".into(),
                "--robot".into(),
                r.clone(),
            ];
            argv.extend(cell_arg.clone());
            spawn("hardware agent", argv)?;
        }
    }
    Ok(())
}

/// The virtual cell's trace on its way into this run's journal (`TraceFeed`).
struct JournalTrace<'a> {
    feed: TraceFeed,
    run: RunId,
    hub: &'a Bus,
    keys: &'a Keys,
}

impl JournalTrace<'_> {
    /// A trace line from the virtual cell: appended in order and once, or the lines after a
    /// gap asked for again.
    fn take(
        &mut self,
        journal: &mut Journal,
        payload: &[u8],
        attachment: Option<&[u8]>,
    ) -> Result<()> {
        let line = String::from_utf8_lossy(payload);
        match self
            .feed
            .take(line_number(attachment), &line, Instant::now())
        {
            Take::Append => journal.append_trace(self.run, &line)?,
            Take::Skip => {}
            Take::Ask(from) => ask_for_trace_from(self.hub, self.keys, from),
        }
        Ok(())
    }
}

/// Asks the virtual cell to publish its trace again from line `from`; best effort, as a
/// line that comes later than the next one expected asks again.
fn ask_for_trace_from(hub: &Bus, keys: &Keys, from: u64) {
    let _ = hub.publish_raw_with(
        &keys.virtual_trace_resend(),
        from.to_string().into_bytes(),
        Vec::new(),
    );
}

/// Whether Ctrl-C (SIGINT) was pressed, or SIGTERM came. The first stops the run as
/// `flexteam control stop` does; the second ends this program at once, and the run stays
/// unfinished, for `--resume`.
fn interrupts() -> Result<Arc<AtomicBool>> {
    use tokio::signal::unix::{SignalKind, signal};
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .context("cannot watch for Ctrl-C")?;
    // Installed here, before this returns: installed by the thread below, a signal that
    // came meanwhile still ended this program and left the agents it started running.
    let (mut int, mut term) = {
        let _in = rt.enter();
        (
            signal(SignalKind::interrupt()).context("cannot watch for Ctrl-C")?,
            signal(SignalKind::terminate()).context("cannot watch for SIGTERM")?,
        )
    };
    let pressed = Arc::new(AtomicBool::new(false));
    let flag = pressed.clone();
    std::thread::spawn(move || {
        rt.block_on(async {
            tokio::select! {
                _ = int.recv() => {}
                _ = term.recv() => {}
            }
            flag.store(true, Ordering::SeqCst);
            // The shell's convention: 128 plus the signal's number.
            let code = tokio::select! {
                _ = int.recv() => 130,
                _ = term.recv() => 143,
            };
            stderr(
                "flexteam run: quit at once; the run stays unfinished: `flexteam run --resume` continues it\n",
            );
            std::process::exit(code);
        });
    });
    Ok(pressed)
}

/// How long agents left running by an earlier run of the cell may take to reconnect to a new
/// hub: a second or so (`bus::config`'s retry), and Zenoh's own back-off after a long outage.
const REJOIN_PATIENCE: Duration = Duration::from_millis(3000);

/// Whether an agent holds `key`'s liveliness token, waiting up to `patience` for one.
fn wait_alive(hub: &Bus, key: &str, patience: Duration) -> Result<bool> {
    let until = Instant::now() + patience;
    loop {
        if !hub.alive(key, Duration::from_millis(300))?.is_empty() {
            return Ok(true);
        }
        if Instant::now() >= until {
            return Ok(false);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Stops the agents of the cell that an earlier, unfinished run left running, and waits
/// until they are gone. The virtual cell is the one that matters, as it holds that run's
/// table; the others go with it so that the new run starts a consistent set.
fn stop_left_agents(hub: &Bus, keys: &Keys) -> Result<()> {
    stderr("flexteam run: looking for agents an unfinished run of this cell left running\n");
    if !wait_alive(hub, &keys.alive("cell", "virtual"), REJOIN_PATIENCE)? {
        return Ok(());
    }
    stderr("flexteam run: stopping the agents the unfinished run left running\n");
    let until = Instant::now() + Duration::from_secs(10);
    loop {
        // Again and again: an agent that reconnected after a Stop has not heard it.
        publish_stop(hub, keys);
        let left = hub.alive(&keys.alive_of("*"), Duration::from_millis(300))?;
        if left.is_empty() {
            return Ok(());
        }
        if Instant::now() >= until {
            bail!(
                "the agents an unfinished run of this cell left running did not stop within 10 s ({}); end them (they are `flexteam agent` processes), then start the run again",
                left.join(", ")
            );
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// The first agent this run started that has ended with an error, said as a reason.
fn failed_child(children: &mut [(String, Child)]) -> Option<String> {
    children
        .iter_mut()
        .find_map(|(what, c)| match c.try_wait() {
            Ok(Some(status)) if !status.success() => Some(format!(
                "the {what} it started ended by itself ({status}); any message of its own is above"
            )),
            _ => None,
        })
}

/// Tells every agent of the cell to stop; best effort, as the run ends either way.
fn publish_stop(hub: &Bus, keys: &Keys) {
    let stop = flexteam_protocol::Control::new(flexteam_protocol::ControlCommand::Stop);
    let _ = hub.publish(&keys.control(), &stop);
}

/// Waits for the agents this run started, which have been told to stop, and ends those
/// that have not after 5 s.
fn wait_for_children(children: &mut [(String, Child)]) {
    let until = Instant::now() + Duration::from_secs(5);
    for (_, c) in children.iter_mut() {
        loop {
            match c.try_wait() {
                Ok(Some(_)) => break,
                Ok(None) if Instant::now() < until => {
                    std::thread::sleep(Duration::from_millis(50));
                }
                _ => {
                    let _ = c.kill();
                    let _ = c.wait();
                    break;
                }
            }
        }
    }
}
