//! Live runs: a finished deterministic simulation replayed in wall-clock time, streamed as `LiveMessage`s over a WebSocket.
//!
//! What this is, honestly: the simulation is computed first, in full, exactly as
//! `/api/simulate` computes it (same library call, same seed, same trace); only the
//! delivery of its events is paced, each event sent when `t / speed` wall-clock seconds
//! have passed since the run started. Nothing reacts to the wall clock, so a live run is
//! as deterministic as any other. A real cell's driver (the distributed-execution issue)
//! will feed the same messages from real events instead.
//!
//! Every message of a run is kept; a client that connects late (or reconnects) first gets
//! everything sent so far, so its picture is the same as that of a client that was there
//! from the start.

use crate::api::{LiveMessage, LiveRunInfo, LiveRunState, TraceEvent};
use crate::opstate::Tracker;
use crate::simulate::{self, Ran};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use tokio::sync::watch;
use tokio::time::{Duration, Instant};

/// Runs kept for listing and late clients; the oldest finished ones go first.
const MAX_RUNS: usize = 32;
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
            agents: simulate::agents(&ran.prepared.scenario),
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

/// One live run: its messages so far and a signal for each new one.
#[derive(Debug)]
pub struct LiveRun {
    pub id: String,
    pub task: String,
    pub speed: f64,
    total: usize,
    sent: Mutex<Vec<LiveMessage>>,
    count: watch::Sender<usize>,
}

impl LiveRun {
    pub fn info(&self) -> LiveRunInfo {
        let sent = *self.count.borrow();
        LiveRunInfo {
            id: self.id.clone(),
            task: self.task.clone(),
            speed: self.speed,
            state: if sent >= self.total {
                LiveRunState::Finished
            } else {
                LiveRunState::Running
            },
            // Hello and end are messages, not events.
            sent: sent.saturating_sub(1).min(self.total.saturating_sub(2)),
            events: self.total.saturating_sub(2),
        }
    }

    pub fn is_finished(&self) -> bool {
        *self.count.borrow() >= self.total
    }

    /// Everything from the first message on, then each new one as it is sent.
    pub fn follow(self: &Arc<Self>) -> Follower {
        Follower {
            run: Arc::clone(self),
            next: 0,
            rx: self.count.subscribe(),
        }
    }

    fn publish(&self, message: LiveMessage) {
        let n = {
            let mut sent = self.sent.lock().unwrap_or_else(|p| p.into_inner());
            sent.push(message);
            sent.len()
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
    /// The next message, waiting for it if the run has not got there; `None` after `end`.
    pub async fn next(&mut self) -> Option<LiveMessage> {
        loop {
            if self.next >= self.run.total {
                return None;
            }
            let available = {
                let sent = self.run.sent.lock().unwrap_or_else(|p| p.into_inner());
                sent.get(self.next).cloned()
            };
            if let Some(m) = available {
                self.next += 1;
                return Some(m);
            }
            if self.rx.changed().await.is_err() {
                // The run's pacing task is gone (the server is shutting down).
                return None;
            }
        }
    }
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
        let timed = messages(ran);
        let n = self.next_id.fetch_add(1, Ordering::Relaxed) + 1;
        let (count, _) = watch::channel(0);
        let run = Arc::new(LiveRun {
            id: format!("run-{n}"),
            task: ran.result.report.task.clone(),
            speed,
            total: timed.len(),
            sent: Mutex::new(Vec::with_capacity(timed.len())),
            count,
        });
        {
            let mut runs = self.runs.lock().unwrap_or_else(|p| p.into_inner());
            runs.insert(n, Arc::clone(&run));
            while runs.len() > MAX_RUNS {
                let Some(oldest) = runs.iter().find(|(_, r)| r.is_finished()).map(|(k, _)| *k)
                else {
                    break;
                };
                runs.remove(&oldest);
            }
        }
        let pacer = Arc::clone(&run);
        tokio::spawn(async move {
            let start = Instant::now();
            for m in timed {
                let at = start + Duration::from_secs_f64((m.t / speed).max(0.0));
                tokio::time::sleep_until(at).await;
                pacer.publish(m.message);
            }
        });
        run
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
