//! Live runs, streamed as `LiveMessage`s over a WebSocket: a finished deterministic simulation replayed in wall-clock time, or a real run's events pushed as they happen ([`Feed`]).
//!
//! What a simulated live run is, honestly: the simulation is computed first, in full,
//! exactly as `/api/simulate` computes it (same library call, same seed, same trace); only
//! the delivery of its events is paced, each event sent when `t / speed` wall-clock seconds
//! have passed since the run started. Nothing reacts to the wall clock, so a live run is
//! as deterministic as any other. A real run (`flexteam run --monitor`) pushes each
//! coordinator's `RunEvent` into a [`Feed`] the moment it happens; its operation states come
//! from the same [`Tracker`]. A real run's feed may carry [`Controls`]: the operator's
//! pause, resume, stop and reload go to the run's process as [`ControlRequest`]s, which it
//! publishes on the cell's bus (this crate knows nothing of the bus).
//!
//! Every message of a run is kept; a client that connects late (or reconnects) first gets
//! everything sent so far, so its picture is the same as that of a client that was there
//! from the start.

use crate::api::{
    AgentKind, AgentView, LiveMessage, LiveRunInfo, LiveRunState, RunStatus, TraceEvent,
};
use crate::opstate::Tracker;
use crate::simulate::{self, Ran};
use flexteam_engine::Plan;
use flexteam_protocol::{EventKind, RunEvent};
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use tokio::sync::watch;
use tokio::time::{Duration, Instant};

/// Runs kept for listing and late clients; the oldest finished ones go first. No more
/// simulated runs than this start while this many are still playing.
pub const MAX_RUNS: usize = 32;
/// Accepted `speed`s: from ten times slower than real time to ten thousand times faster.
pub const MIN_SPEED: f64 = 0.1;
pub const MAX_SPEED: f64 = 10_000.0;

/// A message and the simulated time it belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct Timed {
    pub t: f64,
    pub message: LiveMessage,
}

/// The whole message stream of a run: `hello` with every operation's state, one `event`
/// per trace line with the operations it (and the notes right after it) changed, `end`.
pub fn messages(ran: &Ran) -> Vec<Timed> {
    messages_with(ran, simulate::agents(&ran.prepared.scenario))
}

/// [`messages`] with the run's agents already worked out.
fn messages_with(ran: &Ran, agents: Vec<AgentView>) -> Vec<Timed> {
    let robots: Vec<String> = ran
        .prepared
        .scenario
        .robots
        .iter()
        .map(|r| r.id.clone())
        .collect();
    let mut tracker = Tracker::new(&ran.prepared.cell.plan, &robots);
    let mut out = Vec::with_capacity(ran.events.len() + 2);
    out.push(Timed {
        t: 0.0,
        message: LiveMessage::Hello {
            task: ran.result.report.task.clone(),
            agents,
            ops: tracker.states(),
        },
    });
    let mut notes = ran.result.notes.iter().peekable();
    for (i, event) in ran.events.iter().enumerate() {
        tracker.apply_event(event);
        while let Some(n) = notes.next_if(|n| n.trace_lines <= i + 1) {
            tracker.apply_note(&n.agent, &n.note);
        }
        out.push(Timed {
            t: event.t,
            message: LiveMessage::Event {
                event: TraceEvent::from(event.clone()),
                ops: tracker.changed(),
            },
        });
    }
    out.push(Timed {
        t: ran.events.last().map_or(0.0, |e| e.t),
        message: LiveMessage::End {
            report: (&ran.result.report).into(),
        },
    });
    out
}

/// An operator's command to a real run, for the run's process to hand to its team.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ControlRequest {
    Pause,
    Resume,
    Stop,
    /// Continue with this model (checked valid): `name` as `flexteam control reload` gives it.
    Reload {
        name: String,
        xml: String,
    },
}

/// Where a real run's commands go, and the task file a `reload` without a file reads again.
#[derive(Debug)]
pub struct Controls {
    pub sender: Sender<ControlRequest>,
    pub task_file: Option<PathBuf>,
}

/// One live run: its messages so far and a signal for each new one.
#[derive(Debug)]
pub struct LiveRun {
    pub id: String,
    pub task: String,
    pub speed: f64,
    /// Who takes part, and a simulation's strategy: for the list, before `hello` is out.
    team: Team,
    /// How many messages a simulated run sends in all; `None` for a real run's feed.
    planned: Option<usize>,
    /// A real run's way to its process; `None` for a simulation or a run without controls.
    controls: Option<Controls>,
    sent: Mutex<Sent>,
    count: watch::Sender<usize>,
}

#[derive(Debug, Default)]
struct Sent {
    messages: Vec<LiveMessage>,
    /// The last message is out: `end` or `run_end`.
    ended: bool,
}

impl LiveRun {
    fn sent(&self) -> std::sync::MutexGuard<'_, Sent> {
        self.sent.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub fn info(&self) -> LiveRunInfo {
        let (n, ended) = {
            let sent = self.sent();
            (sent.messages.len(), sent.ended)
        };
        // Hello and end are messages, not events.
        let events = match self.planned {
            Some(total) => total.saturating_sub(2),
            None => n.saturating_sub(1 + usize::from(ended)),
        };
        LiveRunInfo {
            id: self.id.clone(),
            task: self.task.clone(),
            speed: self.speed,
            state: if ended {
                LiveRunState::Finished
            } else {
                LiveRunState::Running
            },
            sent: n.saturating_sub(1).min(events),
            events,
            real: self.planned.is_none(),
            controls: self.controls.is_some() && !ended,
            agents: self.team.agents.clone(),
            strategy: self.team.strategy.clone(),
        }
    }

    /// Refuses (409) a run that takes no commands: a simulation, or one that is over.
    pub fn check_controllable(&self) -> Result<(), crate::ApiError> {
        if self.controls.is_none() {
            return Err(crate::ApiError::conflict(format!(
                "`{}` is a simulated live run (or a real one without controls): there is nothing to pause, resume, stop or reload",
                self.id
            )));
        }
        if self.is_finished() {
            return Err(crate::ApiError::conflict(format!(
                "`{}` is finished: its robots take no more commands",
                self.id
            )));
        }
        Ok(())
    }

    /// The task file the run was started with, if its process gave one.
    pub fn task_file(&self) -> Option<PathBuf> {
        self.controls.as_ref()?.task_file.clone()
    }

    /// Hands a command to the run's process; 409 when the run takes none (any more).
    pub fn control(&self, request: ControlRequest) -> Result<(), crate::ApiError> {
        self.check_controllable()?;
        let Some(controls) = &self.controls else {
            return Ok(());
        };
        controls.sender.send(request).map_err(|_| {
            crate::ApiError::conflict(format!(
                "`{}`: the run's process no longer takes commands",
                self.id
            ))
        })
    }

    pub fn is_finished(&self) -> bool {
        self.sent().ended
    }

    /// Everything from the first message on, then each new one as it is sent.
    pub fn follow(self: &Arc<Self>) -> Follower {
        Follower {
            run: Arc::clone(self),
            next: 0,
            rx: self.count.subscribe(),
        }
    }

    /// Sends a message to every follower; `last` ends the run. Nothing follows the last.
    fn publish(&self, message: LiveMessage, last: bool) {
        let n = {
            let mut sent = self.sent();
            if sent.ended {
                return;
            }
            sent.messages.push(message);
            sent.ended = last;
            sent.messages.len()
        };
        self.count.send_replace(n);
    }
}

/// A reader of one run's messages, from the first.
#[derive(Debug)]
pub struct Follower {
    run: Arc<LiveRun>,
    next: usize,
    rx: watch::Receiver<usize>,
}

impl Follower {
    /// The next message, waiting for it if the run has not got there; `None` after the last.
    pub async fn next(&mut self) -> Option<LiveMessage> {
        loop {
            let (available, ended) = {
                let sent = self.run.sent();
                (sent.messages.get(self.next).cloned(), sent.ended)
            };
            if let Some(m) = available {
                self.next += 1;
                return Some(m);
            }
            if ended || self.rx.changed().await.is_err() {
                return None;
            }
        }
    }
}

/// Who takes part in a run, as the list of live runs shows it.
#[derive(Debug)]
struct Team {
    agents: Vec<AgentView>,
    strategy: Option<String>,
}

/// The server's live runs, by id.
#[derive(Debug, Default)]
pub struct LiveRuns {
    runs: Mutex<BTreeMap<u64, Arc<LiveRun>>>,
    next_id: AtomicU64,
}

impl LiveRuns {
    /// Starts pacing a run's messages on the current tokio runtime.
    pub fn start(&self, ran: &Ran, speed: f64) -> Arc<LiveRun> {
        let agents = simulate::agents(&ran.prepared.scenario);
        let timed = messages_with(ran, agents.clone());
        let run = self.add(
            &ran.result.report.task,
            speed,
            Team {
                agents,
                strategy: Some(ran.prepared.strategy.name().to_string()),
            },
            Some(timed.len()),
            None,
            None,
        );
        let pacer = Arc::clone(&run);
        tokio::spawn(async move {
            let start = Instant::now();
            let total = timed.len();
            for (i, m) in timed.into_iter().enumerate() {
                let at = start + Duration::from_secs_f64((m.t / speed).max(0.0));
                tokio::time::sleep_until(at).await;
                pacer.publish(m.message, i + 1 == total);
            }
        });
        run
    }

    /// Opens the live feed of a real run of `task` (its plan) by `robots`: `hello` is sent at
    /// once, each [`Feed::event`] after. Needs no runtime: a run's own thread may push.
    pub fn feed(&self, task: &str, plan: &Plan, robots: &[String]) -> Feed {
        self.open_feed(task, plan, robots, None, None)
    }

    /// As [`LiveRuns::feed`], and the monitor's Pause, Resume, Stop and Reload reach
    /// `controls.sender` (`POST /api/live/{id}/control`). With the journal's `number` of the
    /// run, the feed is `run-N` as the journal and `flexteam run` say, unless that id is
    /// taken already.
    pub fn feed_with_control(
        &self,
        task: &str,
        plan: &Plan,
        robots: &[String],
        controls: Controls,
        number: Option<u64>,
    ) -> Feed {
        self.open_feed(task, plan, robots, Some(controls), number)
    }

    fn open_feed(
        &self,
        task: &str,
        plan: &Plan,
        robots: &[String],
        controls: Option<Controls>,
        number: Option<u64>,
    ) -> Feed {
        let agents: Vec<AgentView> = robots
            .iter()
            .map(|r| AgentView {
                id: r.clone(),
                kind: AgentKind::Robot,
            })
            .collect();
        let team = Team {
            agents: agents.clone(),
            strategy: None,
        };
        let run = self.add(task, 1.0, team, None, controls, number);
        let tracker = Tracker::new(plan, robots);
        run.publish(
            LiveMessage::Hello {
                task: task.to_string(),
                agents,
                ops: tracker.states(),
            },
            false,
        );
        Feed {
            run,
            tracker,
            robots: robots.iter().cloned().collect(),
            over: BTreeMap::new(),
            seq: 0,
        }
    }

    fn add(
        &self,
        task: &str,
        speed: f64,
        team: Team,
        planned: Option<usize>,
        controls: Option<Controls>,
        number: Option<u64>,
    ) -> Arc<LiveRun> {
        let mut runs = self.runs.lock().unwrap_or_else(|p| p.into_inner());
        let n = match number {
            Some(n) if !runs.contains_key(&n) => {
                // The runs numbered after it come after it.
                self.next_id.fetch_max(n, Ordering::Relaxed);
                n
            }
            _ => loop {
                let n = self.next_id.fetch_add(1, Ordering::Relaxed) + 1;
                if !runs.contains_key(&n) {
                    break n;
                }
            },
        };
        let (count, _) = watch::channel(0);
        let run = Arc::new(LiveRun {
            id: format!("run-{n}"),
            task: task.to_string(),
            speed,
            team,
            planned,
            controls,
            sent: Mutex::new(Sent::default()),
            count,
        });
        runs.insert(n, Arc::clone(&run));
        while runs.len() > MAX_RUNS {
            let Some(oldest) = runs.iter().find(|(_, r)| r.is_finished()).map(|(k, _)| *k) else {
                break;
            };
            runs.remove(&oldest);
        }
        run
    }

    /// How many runs have not finished yet.
    pub fn going(&self) -> usize {
        let runs = self.runs.lock().unwrap_or_else(|p| p.into_inner());
        runs.values().filter(|r| !r.is_finished()).count()
    }

    pub fn get(&self, id: &str) -> Option<Arc<LiveRun>> {
        let runs = self.runs.lock().unwrap_or_else(|p| p.into_inner());
        runs.values().find(|r| r.id == id).cloned()
    }

    pub fn list(&self) -> Vec<LiveRunInfo> {
        let runs = self.runs.lock().unwrap_or_else(|p| p.into_inner());
        runs.values().map(|r| r.info()).collect()
    }
}

/// A real run's live feed: each `RunEvent` becomes a `run_event` message with the operations
/// it changed. When every robot has said `finished` or `stopped`, `run_end` follows; a feed
/// dropped before that ends with `run_end` of unknown status, so no follower waits forever.
#[derive(Debug)]
pub struct Feed {
    run: Arc<LiveRun>,
    tracker: Tracker,
    robots: BTreeSet<String>,
    /// The robots that are done, and whether each finished (else stopped).
    over: BTreeMap<String, bool>,
    seq: u64,
}

impl Feed {
    /// The run's id, for `/api/live/{id}/ws` and the monitor's address.
    pub fn id(&self) -> &str {
        &self.run.id
    }

    pub fn run(&self) -> &Arc<LiveRun> {
        &self.run
    }

    /// One event, as it happened; events after the end are ignored.
    pub fn event(&mut self, e: &RunEvent) {
        if self.run.is_finished() {
            return;
        }
        self.tracker.apply_run_event(e);
        self.seq += 1;
        let (kind, op, text) = crate::runs::describe(&e.event);
        self.run.publish(
            LiveMessage::RunEvent {
                event: crate::api::RunEventView {
                    seq: self.seq,
                    t: e.t,
                    robot: Some(e.robot.clone()),
                    kind: kind.to_string(),
                    op: op.map(str::to_string),
                    text,
                },
                ops: self.tracker.changed(),
            },
            false,
        );
        match e.event {
            EventKind::Finished => self.over.insert(e.robot.clone(), true),
            EventKind::Stopped => self.over.insert(e.robot.clone(), false),
            _ => None,
        };
        if !self.robots.is_empty() && self.robots.iter().all(|r| self.over.contains_key(r)) {
            let (status, message) = if self.over.values().all(|f| *f) {
                (
                    RunStatus::Completed,
                    "every robot finished: all operations are done",
                )
            } else {
                (RunStatus::Stopped, "the run was stopped before completion")
            };
            self.end(Some(status), message);
        }
    }

    /// Ends the feed (once): `status` as the journal records it, `None` if unknown.
    pub fn end(&mut self, status: Option<RunStatus>, message: &str) {
        self.run.publish(
            LiveMessage::RunEnd {
                status,
                message: message.to_string(),
            },
            true,
        );
    }
}

impl Drop for Feed {
    fn drop(&mut self) {
        self.end(
            None,
            "the run's process stopped before every robot finished; its terminal and the run journal say why",
        );
    }
}

/// Checks a requested speed.
pub fn check_speed(speed: Option<f64>) -> Result<f64, crate::ApiError> {
    let s = speed.unwrap_or(1.0);
    if s.is_finite() && (MIN_SPEED..=MAX_SPEED).contains(&s) {
        Ok(s)
    } else {
        Err(crate::ApiError::bad_request(format!(
            "speed {s} is not between {MIN_SPEED} and {MAX_SPEED} (1 is real time)"
        )))
    }
}
