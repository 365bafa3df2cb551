//! `flexteam run --monitor ADDR`: serves the studio's live monitor (the studio without files) for a real run and pushes each of the run's events into its live feed.
//!
//! The server runs on its own small tokio runtime beside the run's threads; the run loop
//! only calls [`Monitor::event`], which never blocks on the network (a follower that is slow
//! or gone costs the run nothing). The feed ends when every robot of the run has finished
//! or stopped, or when the monitor is dropped with the run; the server goes with it.
//! The monitor's Pause, Resume, Stop and Reload arrive on a channel the run loop drains
//! ([`Monitor::command`]) and publishes on the cell's bus, as `flexteam control` would.

use crate::{stderr, studio};
use anyhow::Result;
use flexteam_protocol::{ControlCommand, RunEvent};
use flexteam_studio::live::{ControlRequest, Controls, Feed};
use flexteam_zenoh::LoadedTask;
use std::path::Path;
use std::sync::Mutex;
use std::sync::mpsc::{self, Receiver};

/// The live monitor of one run; without `--monitor` it does nothing.
pub struct Monitor {
    /// Bound, and waiting for [`Monitor::open`] to give it the run.
    serving: Option<Serving>,
    /// Dropped before the runtime, so that the feed's end is sent while the server runs.
    feed: Option<Mutex<Feed>>,
    commands: Option<Receiver<ControlRequest>>,
    runtime: Option<tokio::runtime::Runtime>,
}

struct Serving {
    state: flexteam_studio::AppState,
    addr: std::net::SocketAddr,
    token: Option<String>,
}

impl Monitor {
    /// With an address, binds the monitor there (a non-loopback address needs `token`), so
    /// that a bad address is said before the run begins.
    pub fn start(addr: Option<&str>, token: Option<&str>) -> Result<Monitor> {
        let mut monitor = Monitor {
            serving: None,
            feed: None,
            commands: None,
            runtime: None,
        };
        let Some(text) = addr else {
            return Ok(monitor);
        };
        let addr = studio::parse_bind("--monitor", text)?;
        let token = token.filter(|t| !t.is_empty()).map(str::to_string);
        studio::check_bind(
            addr,
            token.as_deref(),
            "--monitor",
            "watch the run, and pause, stop or reload its robots",
        )?;
        let runtime = studio::runtime()?;
        let state = flexteam_studio::AppState::new(None, token.clone());
        let server = runtime.block_on(studio::Server::bind(addr, state.clone(), "--monitor"))?;
        monitor.serving = Some(Serving {
            state,
            addr: server.addr,
            token,
        });
        // The server task keeps running on the runtime's threads until the runtime goes.
        drop(server);
        monitor.runtime = Some(runtime);
        Ok(monitor)
    }

    /// Opens the feed of the journal's run `number` of `task` by `robots`, named `run-N` as
    /// the journal names it, and prints its URL on standard error; a reload without a file
    /// reads `task_file` again.
    pub fn open(&mut self, number: u64, task: &LoadedTask, task_file: &Path, robots: &[String]) {
        let Some(serving) = self.serving.take() else {
            return;
        };
        let (sender, commands) = mpsc::channel();
        let controls = Controls {
            sender,
            task_file: Some(task_file.to_path_buf()),
        };
        let feed = serving.state.live().feed_with_control(
            &task.name,
            &task.cell.plan,
            robots,
            controls,
            Some(number),
        );
        let url = studio::page_url(
            serving.addr,
            serving.token.as_deref(),
            None,
            Some(feed.id()),
        );
        stderr(&format!("flexteam monitor: {url}\n"));
        studio::warn_if_placeholder();
        self.feed = Some(Mutex::new(feed));
        self.commands = Some(commands);
    }

    /// The next command an operator gave in the monitor, if any; never waits.
    pub fn command(&self) -> Option<ControlCommand> {
        let request = self.commands.as_ref()?.try_recv().ok()?;
        Some(match request {
            ControlRequest::Pause => ControlCommand::Pause,
            ControlRequest::Resume => ControlCommand::Resume,
            ControlRequest::Stop => ControlCommand::Stop,
            ControlRequest::Reload { name, xml } => ControlCommand::Reload { name, xml },
        })
    }

    /// One event of the run, as it happened.
    pub fn event(&self, e: &RunEvent) {
        if let Some(feed) = &self.feed {
            feed.lock().unwrap_or_else(|p| p.into_inner()).event(e);
        }
    }
}

impl Drop for Monitor {
    fn drop(&mut self) {
        // The feed's end first, then (if it is only being said now) a moment for the
        // followers to read it, then the server.
        if let Some(feed) = self.feed.take() {
            let ended_before = feed
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .run()
                .is_finished();
            drop(feed);
            if !ended_before {
                std::thread::sleep(std::time::Duration::from_millis(200));
            }
        }
        if let Some(rt) = self.runtime.take() {
            rt.shutdown_timeout(std::time::Duration::from_millis(500));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/palletizing.xml"
    );

    fn palletizing() -> LoadedTask {
        let xml = include_str!("../../../examples/palletizing.xml");
        LoadedTask::from_xml("palletizing", xml).expect("the example loads")
    }

    #[test]
    fn without_an_address_the_monitor_does_nothing() {
        let mut m = Monitor::start(None, None).expect("none");
        m.open(1, &palletizing(), FILE.as_ref(), &["robot-1".into()]);
        assert!(m.feed.is_none() && m.runtime.is_none());
        assert_eq!(m.command(), None);
        m.event(&RunEvent {
            v: flexteam_protocol::VERSION,
            robot: "robot-1".into(),
            session: "s".into(),
            t: 0.0,
            event: flexteam_protocol::EventKind::Finished,
        });
    }

    #[test]
    fn other_machines_are_refused_without_a_token_and_bad_addresses_are_said() {
        let refused = Monitor::start(Some("0.0.0.0:0"), None)
            .err()
            .expect("refused");
        assert!(refused.to_string().contains("--token"), "{refused}");
        let bad = Monitor::start(Some("7878"), None).err().expect("refused");
        assert!(format!("{bad:#}").contains("--monitor"), "{bad:#}");
    }

    #[test]
    fn the_monitor_serves_the_runs_feed() {
        let task = palletizing();
        let robots = ["robot-1".to_string()];
        let mut m = Monitor::start(Some("127.0.0.1:0"), None).expect("serving");
        assert!(m.feed.is_none(), "no feed before the run has its number");
        m.open(7, &task, FILE.as_ref(), &robots);
        let id = m
            .feed
            .as_ref()
            .map(|f| f.lock().expect("feed").id().to_string())
            .expect("a feed");
        assert_eq!(id, "run-7", "the journal's number");
        // The monitor's buttons: each command comes out as the protocol's, in order.
        let run = m
            .feed
            .as_ref()
            .expect("a feed")
            .lock()
            .expect("feed")
            .run()
            .clone();
        run.control(ControlRequest::Pause).expect("taken");
        run.control(ControlRequest::Reload {
            name: "palletizing".into(),
            xml: "<task/>".into(),
        })
        .expect("taken");
        assert_eq!(m.command(), Some(ControlCommand::Pause));
        assert!(matches!(
            m.command(),
            Some(ControlCommand::Reload { name, xml }) if name == "palletizing" && xml == "<task/>"
        ));
        assert_eq!(m.command(), None);
        assert_eq!(run.task_file().as_deref(), Some(Path::new(FILE)));
        m.event(&RunEvent {
            v: flexteam_protocol::VERSION,
            robot: "robot-1".into(),
            session: "s".into(),
            t: 1.0,
            event: flexteam_protocol::EventKind::Finished,
        });
        let feed = m.feed.as_ref().expect("a feed").lock().expect("feed");
        assert!(feed.run().is_finished(), "robot-1 was the whole team");
    }
}
