//! `flexteam run` with the Python hardware agent (examples/agents/hardware_agent.py) in place of flexteam's own: the protocol as docs/agent-protocol.md describes it is enough to drive a robot.
//!
//! Skipped, with a message, where `python3` or its `zenoh` module (PyPI's
//! `eclipse-zenoh`) is missing, unless `FLEXTEAM_REQUIRE_PYTHON=1` (set by
//! scripts/test-all.sh, which installs it) makes that a failure.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Whether the Python agent can run here; `Err` says why not.
fn python_with_zenoh() -> Result<(), String> {
    match Command::new("python3")
        .args(["-c", "import zenoh"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
    {
        Err(e) => Err(format!("python3 cannot be started: {e}")),
        Ok(o) if !o.status.success() => Err(format!(
            "python3 has no zenoh module (pip install eclipse-zenoh): {}",
            String::from_utf8_lossy(&o.stderr)
                .lines()
                .rfind(|l| !l.trim().is_empty())
                .unwrap_or("")
                .trim()
        )),
        Ok(_) => Ok(()),
    }
}

/// A loopback port nobody listens on now: each test's cell gets its own, so that tests
/// running in parallel (this one, others starting cells) never meet on one port.
fn free_port() -> u16 {
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind a loopback port");
    l.local_addr().expect("local address").port()
}

/// The processes a test started, each the leader of its own process group: dropping the
/// guard kills the groups, so that neither the agent nor the agents `flexteam run` starts
/// outlive a failed assertion or a timeout.
struct Processes(Vec<Child>);

impl Processes {
    fn spawn(&mut self, cmd: &mut Command) -> usize {
        use std::os::unix::process::CommandExt;
        let child = cmd.process_group(0).spawn().expect("start a process");
        self.0.push(child);
        self.0.len() - 1
    }

    /// Waits for process `i` to exit by itself; `None` if it is still running at `deadline`.
    fn wait(&mut self, i: usize, deadline: Instant) -> Option<std::process::ExitStatus> {
        loop {
            if let Some(status) = self.0[i].try_wait().expect("poll a child") {
                return Some(status);
            }
            if Instant::now() > deadline {
                return None;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Processes {
    fn drop(&mut self) {
        for c in &mut self.0 {
            // The whole group, even when its leader has exited: a run that failed early
            // leaves the virtual cell and perception agent it started waiting for a Stop.
            let _ = Command::new("kill")
                .args(["-KILL", "--", &format!("-{}", c.id())])
                .stderr(Stdio::null())
                .status();
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn output_file(dir: &Path, name: &str) -> (PathBuf, File) {
    let path = dir.join(name);
    let file = File::create(&path).expect("create an output file");
    (path, file)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

/// Whether the test can run; `false` (having said why) when it is skipped.
fn python_ready() -> bool {
    let Err(why) = python_with_zenoh() else {
        return true;
    };
    if std::env::var("FLEXTEAM_REQUIRE_PYTHON").as_deref() == Ok("1") {
        panic!("FLEXTEAM_REQUIRE_PYTHON=1, but {why}");
    }
    // A skipped check must be loud.
    #[allow(clippy::print_stderr)]
    {
        eprintln!("skipped: {why} (FLEXTEAM_REQUIRE_PYTHON=1 makes this a failure)");
    }
    false
}

/// `flexteam run` of examples/palletizing.xml on a cell of its own whose only hardware
/// agent is the Python one, both started and writing their output to files.
struct PythonRun {
    // Fields drop in this order: the processes end before their folder goes.
    procs: Processes,
    dir: tempfile::TempDir,
    agent: usize,
    run: usize,
    _one_at_a_time: std::sync::MutexGuard<'static, ()>,
}

/// One run at a time: on a loaded two-core machine two cells starve each other's agents,
/// and the stop during an operation below depends on the robot's pace.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

impl PythonRun {
    fn start(port: u16, humans: u32, speed: f64) -> PythonRun {
        let guard = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
        let dir = tempfile::tempdir().expect("temporary folder");
        let endpoint = format!("tcp/127.0.0.1:{port}");
        let cell_name = "pyagent";
        std::fs::write(
            dir.path().join("cell.toml"),
            format!(
                "name = \"{cell_name}\"\nrobots = [\"r1\"]\n\n[network]\nlisten = [\"{endpoint}\"]\nconnect = [\"{endpoint}\"]\n\n[virtual]\nhumans = {humans}\nspeed = {speed}\nhardware = \"external\"\n"
            ),
        )
        .expect("write the cell file");
        let mut procs = Processes(Vec::new());
        let (_, agent_err_file) = output_file(dir.path(), "agent.stderr");
        // Started first: it keeps trying to reach the cell until the run listens.
        let agent = procs.spawn(
            Command::new("python3")
                .arg(root().join("examples/agents/hardware_agent.py"))
                .args([
                    "--cell-name",
                    cell_name,
                    "--robot",
                    "r1",
                    "--connect",
                    &endpoint,
                ])
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(agent_err_file),
        );
        let (_, run_out_file) = output_file(dir.path(), "run.stdout");
        let (_, run_err_file) = output_file(dir.path(), "run.stderr");
        let run = procs.spawn(
            Command::new(env!("CARGO_BIN_EXE_flexteam"))
                .current_dir(root())
                .args(["run", "examples/palletizing.xml", "--cell"])
                .arg(dir.path().join("cell.toml"))
                .arg("--journal")
                .arg(dir.path().join("runs.sqlite"))
                .arg("--trace")
                .arg(dir.path().join("trace.jsonl"))
                .stdin(Stdio::null())
                .stdout(run_out_file)
                .stderr(run_err_file),
        );
        PythonRun {
            dir,
            procs,
            agent,
            run,
            _one_at_a_time: guard,
        }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// What the run and the agent have said so far, for a failed assertion.
    fn context(&self) -> String {
        format!(
            "--- run stdout\n{}\n--- run stderr\n{}\n--- agent stderr\n{}",
            read(&self.path("run.stdout")),
            read(&self.path("run.stderr")),
            read(&self.path("agent.stderr"))
        )
    }

    /// Waits for the run to exit by itself: its status.
    fn run_exit(&mut self, within: Duration) -> std::process::ExitStatus {
        let status = self.procs.wait(self.run, Instant::now() + within);
        status.unwrap_or_else(|| panic!("the run did not end in {within:?}\n{}", self.context()))
    }

    /// Waits for the agent to exit by itself on the run's Stop, successfully.
    fn agent_exits_by_itself(&mut self) {
        let status = self
            .procs
            .wait(self.agent, Instant::now() + Duration::from_secs(15));
        assert!(
            status.is_some_and(|s| s.success()),
            "the Python agent did not exit on the run's Stop: {status:?}\n{}",
            self.context()
        );
    }
}

#[test]
fn the_python_hardware_agent_drives_a_robot_of_the_virtual_cell() {
    if !python_ready() {
        return;
    }
    let mut team = PythonRun::start(free_port(), 1, 5.0);
    // About 30 simulated seconds at speed 5 (at 20, on a loaded machine, the simulated
    // person had done everything before the robot's first image, and the robot did
    // nothing); the margin is for a loaded CI machine.
    let status = team.run_exit(Duration::from_secs(180));
    let context = team.context();
    assert!(status.success(), "the run failed: {status}\n{context}");
    assert!(
        read(&team.path("run.stderr")).contains("completed"),
        "the run did not complete\n{context}"
    );
    assert!(
        read(&team.path("run.stdout"))
            .lines()
            .any(|l| l.contains("r1") && l.contains("dispatched ")),
        "the robot dispatched no operation\n{context}"
    );

    // The run's Stop ends the agent by itself.
    team.agent_exits_by_itself();
    let agent_log = read(&team.path("agent.stderr"));
    let context = team.context();
    assert!(agent_log.contains("stopped by the operator"), "{context}");
    // It, not some other agent, carried the robot's commands and images.
    let passed_on = agent_log
        .lines()
        .find_map(|l| l.strip_prefix("hardware_agent.py: passed on "))
        .unwrap_or_else(|| panic!("no summary from the agent\n{context}"));
    let counts: Vec<u64> = passed_on
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert!(
        counts.len() == 3 && counts.iter().all(|&n| n > 0),
        "the agent passed on: {passed_on}\n{context}"
    );

    let replay = Command::new(env!("CARGO_BIN_EXE_flexteam"))
        .current_dir(root())
        .args(["replay", "examples/palletizing.xml"])
        .arg(team.path("trace.jsonl"))
        .output()
        .expect("run flexteam replay");
    let replay_out = String::from_utf8_lossy(&replay.stdout);
    assert!(
        replay.status.success() && replay_out.contains("trace ok"),
        "replay of the run's trace: {}\n{replay_out}{}",
        replay.status,
        String::from_utf8_lossy(&replay.stderr)
    );
}

/// Regression: on a stop the Python agent exited at once, so the robot's coordinator never
/// heard how the operation in progress ended and the stopped run's journal kept it
/// `executing`. docs/agent-protocol.md: the agent first lets the robot finish it and passes
/// its result on, as flexteam's own hardware agent does
/// (`a_stop_during_an_operation_lets_the_robot_finish_it` in run_real.rs). Once it waited,
/// most runs still kept it `executing`: the agent withdrew its token before closing its
/// session, and the withdrawal overtook the result.
#[test]
fn a_stop_during_an_operation_lets_the_python_agent_finish_it() {
    if !python_ready() {
        return;
    }
    // Speed 1 and nobody else at the table: a pick-and-place then takes the robot some
    // 3 s, which the stop below lands in.
    let mut team = PythonRun::start(free_port(), 0, 1.0);
    let until = Instant::now() + Duration::from_secs(120);
    let op = loop {
        let dispatched = read(&team.path("run.stdout"))
            .lines()
            .find(|l| l.contains("r1") && l.contains("dispatched "))
            .and_then(|l| l.split_whitespace().last().map(str::to_string));
        if let Some(op) = dispatched {
            break op;
        }
        assert!(
            Instant::now() < until,
            "the robot dispatched nothing in 120 s\n{}",
            team.context()
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    // Long enough for the command to reach the agent, well short of the motion's end.
    std::thread::sleep(Duration::from_millis(300));
    // SIGTERM: `flexteam run` stops the cell as `flexteam control stop` does, at once.
    let pid = team.procs.0[team.run].id().to_string();
    assert!(
        Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .is_ok_and(|s| s.success()),
        "kill -TERM {pid}"
    );
    let status = team.run_exit(Duration::from_secs(120));
    assert!(
        status.success(),
        "the run failed: {status}\n{}",
        team.context()
    );
    team.agent_exits_by_itself();

    let journal = flexteam_journal::Journal::open(&team.path("runs.sqlite")).expect("the journal");
    let runs = journal.runs().expect("the journal's runs");
    assert_eq!(runs.len(), 1, "{runs:?}");
    let state = journal
        .ops(runs[0].id)
        .expect("the run's operations")
        .into_iter()
        .find(|o| o.0 == op)
        .map(|o| o.1);
    assert_eq!(
        (runs[0].status, state),
        (
            flexteam_journal::RunStatus::Stopped,
            Some(flexteam_journal::OpState::Done)
        ),
        "operation {op} after a stop during it\n{}",
        team.context()
    );
    // The stop came while the robot was at it (not before the command, nor after the
    // result), and the agent waited for its end.
    let agent_log = read(&team.path("agent.stderr"));
    assert!(
        agent_log.contains(&format!("letting the robot finish operation {op} first"))
            && agent_log.contains(&format!("operation {op} ended and its result is passed on")),
        "{}",
        team.context()
    );
    assert!(
        read(&team.path("run.stdout")).contains(&format!("executed {op}")),
        "{}",
        team.context()
    );
}
