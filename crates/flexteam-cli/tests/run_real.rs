//! `flexteam run` with real processes on loopback: faults (an agent killed and restarted, a coordinator crashed and resumed, a robot leaving, a frozen link, a journal locked by another process) and the operator's pause, resume, reload and stop.
//!
//! Each test runs the agents of a virtual cell as separate `flexteam` processes, injects
//! the fault, and then checks the virtual cell's physical trace (the truth of the table)
//! with the independent replay: the task completed, and no operation was physically
//! done twice.
#![allow(clippy::unwrap_used, clippy::print_stderr)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_flexteam");
const DEADLINE: Duration = Duration::from_secs(90);

/// One cell at a time: each is half a dozen processes, and on a loaded two-core machine
/// several at once starve each other past Zenoh's lease, which is a different fault.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// Kills what it holds when the test ends, however it ends.
struct Proc {
    name: String,
    child: Child,
    lines: Option<Receiver<String>>,
    /// Every line read from its output so far.
    said: Vec<String>,
}

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Sends each line `out` writes to `tx`, from a thread of its own.
fn forward_lines(out: impl std::io::Read + Send + 'static, tx: mpsc::Sender<String>) {
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
}

impl Proc {
    /// `capture`: its stdout and stderr are read, as one stream of lines.
    fn start(name: &str, args: &[&str], capture: bool) -> Proc {
        let mut cmd = Command::new(BIN);
        cmd.args(args).stdin(Stdio::null());
        if capture {
            cmd.stdout(Stdio::piped()).stderr(Stdio::piped());
        }
        let mut child = cmd.spawn().unwrap();
        // Both streams, as a terminal shows them: the run's warnings go to stderr.
        let lines = capture.then(|| {
            let (tx, rx) = mpsc::channel();
            forward_lines(child.stdout.take().unwrap(), tx.clone());
            forward_lines(child.stderr.take().unwrap(), tx);
            rx
        });
        Proc {
            name: name.to_string(),
            child,
            lines,
            said: Vec::new(),
        }
    }

    /// Waits for a line of output containing `needle`; returns it.
    fn wait_for(&mut self, needle: &str) -> String {
        let until = Instant::now() + DEADLINE;
        let rx = self.lines.as_ref().unwrap();
        while Instant::now() < until {
            if let Ok(line) = rx.recv_timeout(Duration::from_millis(100)) {
                self.said.push(line.clone());
                if line.contains(needle) {
                    return line;
                }
            }
        }
        panic!(
            "{}: no line with `{needle}` within {DEADLINE:?}; it said:\n{}",
            self.name,
            self.said.join("\n")
        );
    }

    fn kill9(&mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }

    fn signal(&self, sig: &str) {
        let ok = Command::new("kill")
            .args([sig, &self.child.id().to_string()])
            .status()
            .unwrap()
            .success();
        assert!(ok, "kill {sig} {}", self.name);
    }

    /// Waits for the process to exit on its own; its status.
    fn exit(&mut self) -> i32 {
        let until = Instant::now() + DEADLINE;
        loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                return s.code().unwrap_or(-1);
            }
            assert!(
                Instant::now() < until,
                "{} did not finish in time",
                self.name
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

/// A cell of its own (port, name) with agents started by the test.
struct Cell {
    dir: tempfile::TempDir,
    robots: Vec<&'static str>,
    _guard: std::sync::MutexGuard<'static, ()>,
}

impl Cell {
    fn new(port: u16, robots: &[&'static str], humans: u32, speed: f64) -> Cell {
        let guard = serial();
        let dir = tempfile::tempdir().unwrap();
        let list: Vec<String> = robots.iter().map(|r| format!("\"{r}\"")).collect();
        let text = format!(
            "name = \"faults{port}\"\nrobots = [{}]\n[network]\nlisten = [\"tcp/127.0.0.1:{port}\"]\nconnect = [\"tcp/127.0.0.1:{port}\"]\n[virtual]\nhumans = {humans}\nspeed = {speed}\nagents = \"external\"\n",
            list.join(", ")
        );
        std::fs::write(dir.path().join("cell.toml"), text).unwrap();
        Cell {
            dir,
            robots: robots.to_vec(),
            _guard: guard,
        }
    }

    fn file(&self, name: &str) -> String {
        self.dir.path().join(name).display().to_string()
    }

    fn task(&self) -> String {
        examples().join("palletizing.xml").display().to_string()
    }

    fn virtual_cell(&self) -> Proc {
        let (task, cell, trace) = (
            self.task(),
            self.file("cell.toml"),
            self.file("trace.jsonl"),
        );
        Proc::start(
            "virtual cell",
            &[
                "agent",
                "virtual-cell",
                &task,
                "--cell",
                &cell,
                "--trace",
                &trace,
            ],
            false,
        )
    }

    fn perception(&self) -> Proc {
        let (task, cell) = (self.task(), self.file("cell.toml"));
        Proc::start(
            "perception",
            &["agent", "perception", &task, "--cell", &cell],
            false,
        )
    }

    fn hardware(&self, robot: &str) -> Proc {
        let cell = self.file("cell.toml");
        Proc::start(
            "hardware",
            &[
                "agent",
                "hardware",
                "--virtual-cell",
                "--robot",
                robot,
                "--cell",
                &cell,
            ],
            false,
        )
    }

    /// One robot's coordinator as a process of its own (`flexteam agent coordinator`), as a
    /// robot joining from another machine runs it.
    fn coordinator(&self, robot: &str) -> Proc {
        let (task, cell) = (self.task(), self.file("cell.toml"));
        Proc::start(
            robot,
            &[
                "agent",
                "coordinator",
                &task,
                "--robot",
                robot,
                "--cell",
                &cell,
            ],
            true,
        )
    }

    /// `flexteam run`, its stderr read with its stdout.
    fn run(&self, extra: &[&str]) -> Proc {
        let (task, cell, journal) = (
            self.task(),
            self.file("cell.toml"),
            self.file("runs.sqlite"),
        );
        let mut args = vec![
            "run",
            task.as_str(),
            "--cell",
            cell.as_str(),
            "--journal",
            journal.as_str(),
        ];
        args.extend_from_slice(extra);
        Proc::start("run", &args, true)
    }

    /// A run killed with `kill -9` once its robot has dispatched an operation.
    fn killed_run(&self, extra: &[&str]) {
        let mut run = self.run(extra);
        run.wait_for("dispatched");
        run.kill9();
    }

    /// `flexteam run` to its end: its exit status and what it said on stderr.
    fn run_to_end(&self, extra: &[&str]) -> (Option<i32>, String) {
        let out = Command::new(BIN)
            .args(["run", &self.task(), "--cell", &self.file("cell.toml")])
            .args(["--journal", &self.file("runs.sqlite")])
            .args(extra)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    }

    /// The cell's run journal, as the runs left it.
    fn journal(&self) -> flexteam_journal::Journal {
        flexteam_journal::Journal::open(Path::new(&self.file("runs.sqlite"))).unwrap()
    }

    /// Makes `flexteam run` start the cell's agents itself, as the bundled cell does.
    fn spawning(&self) {
        let text = std::fs::read_to_string(self.file("cell.toml")).unwrap();
        std::fs::write(
            self.file("cell.toml"),
            text.replace("agents = \"external\"", "agents = \"spawn\""),
        )
        .unwrap();
    }

    /// Every agent of the cell but the coordinators.
    fn agents(&self) -> Vec<Proc> {
        let mut v = vec![self.virtual_cell(), self.perception()];
        for r in &self.robots {
            v.push(self.hardware(r));
        }
        v
    }

    /// Stops the virtual cell (so that it writes its trace's end) and checks the trace.
    fn check_trace(&self, agents: &mut [Proc]) -> String {
        let cell = self.file("cell.toml");
        let status = Command::new(BIN)
            .args(["control", "stop", "--cell", &cell])
            .status();
        // With no coordinator left, `control` cannot see the cell: stop the cell's agents by hand.
        if !status.is_ok_and(|s| s.success()) {
            for a in agents.iter() {
                a.signal("-TERM");
            }
        }
        for a in agents.iter_mut() {
            a.exit();
        }
        let trace = std::fs::read_to_string(self.file("trace.jsonl")).unwrap();
        let out = Command::new(BIN)
            .args(["replay", &self.task(), &self.file("trace.jsonl")])
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&out.stdout).to_string()
            + &String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "replay: {said}\n{trace}");
        assert_done_once(&trace);
        trace
    }
}

/// Every operation's last step happened exactly once: nothing physically done twice, nothing left.
fn assert_done_once(trace: &str) {
    let mut picked_from: std::collections::HashMap<String, String> = Default::default();
    let mut finished: std::collections::BTreeMap<String, u32> = Default::default();
    for line in trace.lines() {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let kind = v["kind"].as_str().unwrap_or("");
        let op = v["op"].as_str().unwrap_or("").to_string();
        let at = v["position"].as_str().unwrap_or("").to_string();
        match kind {
            "pick" => {
                picked_from.insert(op, at);
            }
            // A place back where it was picked is a failed attempt's put-back.
            "place" if picked_from.get(&op) != Some(&at) => *finished.entry(op).or_default() += 1,
            "stamp" => *finished.entry(op).or_default() += 1,
            _ => {}
        }
    }
    assert_eq!(
        finished.len(),
        8,
        "every operation of palletizing finished: {finished:?}"
    );
    for (op, n) in &finished {
        assert_eq!(*n, 1, "{op} was physically done {n} times");
    }
}

#[test]
fn a_hardware_agent_killed_during_an_operation_and_restarted_loses_nothing() {
    let cell = Cell::new(17611, &["r1"], 0, 10.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&[]);
    run.wait_for("dispatched");
    // The bridge dies mid-operation; the robot (the virtual cell) finishes its motion.
    agents[2].kill9();
    run.wait_for("lost the hardware agent");
    std::thread::sleep(Duration::from_millis(500));
    agents[2] = cell.hardware("r1");
    run.wait_for("finished: every operation is done");
    assert_eq!(run.exit(), 0);
    cell.check_trace(&mut agents);
}

#[test]
fn a_coordinator_killed_mid_run_is_resumed_without_redoing_anything() {
    let cell = Cell::new(17612, &["r1"], 1, 10.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&[]);
    // Killed with an operation in flight: the robot finishes it, the resumed coordinator
    // sees it done.
    run.wait_for("dispatched");
    run.kill9();
    std::thread::sleep(Duration::from_millis(300));
    let mut resumed = cell.run(&["--resume"]);
    resumed.wait_for("finished: every operation is done");
    assert_eq!(resumed.exit(), 0);
    cell.check_trace(&mut agents);
    // The journal has one run, resumed once, completed.
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert_eq!(runs[0].resumes, 1);
    assert_eq!(runs[0].status, flexteam_journal::RunStatus::Completed);
    // Regression: the resumed coordinator's events began again at 0 s, before the cell's
    // time reached it, and the journal's times went back.
    let events = j.events(runs[0].id, 0).unwrap();
    let resumed_at = events.iter().position(|e| e.kind == "resumed").unwrap();
    assert!(events[resumed_at + 1].t > 0.0, "{events:?}");
    for w in events.windows(2) {
        assert!(w[1].t >= w[0].t, "time went back: {w:?}");
    }
}

#[test]
fn two_robots_one_leaving_halfway_the_other_finishes_and_nothing_is_done_twice() {
    let cell = Cell::new(17613, &["r1", "r2"], 0, 10.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&["--robot", "r1"]);
    let mut r2 = cell.coordinator("r2");
    r2.wait_for("dispatched");
    r2.wait_for("dispatched");
    // r2 leaves with an operation in flight: its robot finishes the motion, its claim goes
    // with its session, and r1 sees the operation done.
    r2.kill9();
    run.wait_for("finished: every operation is done");
    assert_eq!(run.exit(), 0);
    let trace = cell.check_trace(&mut agents);
    assert!(
        trace.contains("\"agent\":\"r2\""),
        "r2 did some of the work"
    );
}

/// Regression: `flexteam run --robot r1` on a cell of r1 and r2 started the hardware agent
/// of r1 only, and r2's coordinator, started beside it as docs/run.md says, waited forever
/// for its robot. The run starts every robot's hardware agent now.
#[test]
fn a_robot_coordinated_from_another_process_gets_its_hardware_agent_from_the_run() {
    let cell = Cell::new(17625, &["r1", "r2"], 0, 10.0);
    cell.spawning();
    let trace = cell.file("trace.jsonl");
    let mut run = cell.run(&["--robot", "r1", "--trace", &trace]);
    let mut r2 = cell.coordinator("r2");
    r2.wait_for("dispatched");
    run.wait_for("finished: every operation is done");
    assert_eq!(run.exit(), 0);
    assert_eq!(r2.exit(), 0);
    let written = ended_trace(&trace);
    assert_done_once(&written);
    assert!(
        written.contains("\"agent\":\"r2\""),
        "r2 did some of the work"
    );
}

/// Two hardware agents of one robot would each pass on every command: the second is refused
/// (after the lease, so that an agent killed and restarted at once is not).
#[test]
fn a_second_hardware_agent_of_a_robot_is_refused() {
    let cell = Cell::new(17626, &["r1"], 0, 1.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&[]);
    run.wait_for("dispatched");
    let mut second = Command::new(BIN)
        .args(["agent", "hardware", "--virtual-cell", "--robot", "r1"])
        .args(["--cell", &cell.file("cell.toml")])
        .stdin(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let until = Instant::now() + Duration::from_secs(30);
    let status = loop {
        if let Some(s) = second.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > until {
            let _ = second.kill();
            panic!("a second hardware agent of r1 kept running beside the first");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let mut said = String::new();
    std::io::Read::read_to_string(&mut second.stderr.take().unwrap(), &mut said).unwrap();
    assert_eq!(status.code(), Some(2), "{said}");
    assert!(
        said.contains("robot r1 of this cell already has a hardware agent"),
        "{said}"
    );
    // The first one carries on.
    control(&cell, &["stop"]);
    run.wait_for("stopped by the operator");
    assert_eq!(run.exit(), 0);
    for a in agents.iter_mut() {
        a.exit();
    }
}

#[test]
fn a_frozen_link_is_noticed_and_the_run_carries_on_when_it_comes_back() {
    let cell = Cell::new(17614, &["r1"], 1, 10.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&[]);
    run.wait_for("dispatched");
    // SIGSTOP: the hardware agent's process answers nothing, its link goes silent; after
    // the lease (3 s) its peers drop it. SIGCONT: it reconnects and declares itself again.
    agents[2].signal("-STOP");
    run.wait_for("lost the hardware agent");
    agents[2].signal("-CONT");
    run.wait_for("finished: every operation is done");
    assert_eq!(run.exit(), 0);
    cell.check_trace(&mut agents);
}

fn control(cell: &Cell, what: &[&str]) {
    let cfile = cell.file("cell.toml");
    let mut args = vec!["control"];
    args.extend_from_slice(what);
    args.extend_from_slice(&["--cell", &cfile]);
    let out = Command::new(BIN).args(&args).output().unwrap();
    assert!(
        out.status.success(),
        "flexteam {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn pause_holds_the_robot_resume_and_a_reload_continue_and_nothing_is_lost() {
    let cell = Cell::new(17615, &["r1"], 0, 10.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&[]);
    run.wait_for("dispatched");
    control(&cell, &["pause"]);
    let paused = run.wait_for("paused");
    // Paused: nothing more is dispatched, however long it lasts.
    let rx = run.lines.as_ref().unwrap();
    let until = Instant::now() + Duration::from_secs(2);
    while let Some(left) = until.checked_duration_since(Instant::now()) {
        if let Ok(line) = rx.recv_timeout(left) {
            assert!(
                !line.contains("dispatched"),
                "dispatched while paused: {line}"
            );
        }
    }
    // The same model, handed over as if edited: done stays done, the rest goes on.
    // Regression: a reload in a pause said nothing until the resume. It is taken up at once.
    let task = cell.task();
    control(&cell, &["reload", &task]);
    run.wait_for("continues with the new model");
    assert!(
        !run.said.iter().any(|l| l.contains("resumed")),
        "{}",
        run.said.join("\n")
    );
    control(&cell, &["resume"]);
    let resumed = run.wait_for("resumed");
    // Regression: `resumed` was told at the time the pause began. The pause lasted over
    // 2 s, 20 s of cell time at speed 10.
    let t = |line: &str| -> f64 { line.split_whitespace().next().unwrap().parse().unwrap() };
    assert!(t(&resumed) - t(&paused) >= 15.0, "{paused}\n{resumed}");
    run.wait_for("finished: every operation is done");
    assert_eq!(run.exit(), 0);
    cell.check_trace(&mut agents);
}

#[test]
fn stop_ends_the_run_and_the_journal_records_it() {
    let cell = Cell::new(17616, &["r1"], 0, 10.0);
    let mut agents = cell.agents();
    let mut run = cell.run(&[]);
    run.wait_for("dispatched");
    // A second run of the busy cell is refused, and (a regression) no longer journaled as
    // a run that never finished, which the next run offered to resume.
    let mut second = cell.run(&[]);
    assert_eq!(second.exit(), 2);
    control(&cell, &["stop"]);
    run.wait_for("stopped by the operator");
    assert_eq!(run.exit(), 0);
    // Regression: the stop reached the hardware agent first, and the robot was reported to
    // have lost it in the middle of its operation.
    assert!(
        !run.said
            .iter()
            .any(|l| l.contains("lost the hardware agent")),
        "{}",
        run.said.join("\n")
    );
    for a in agents.iter_mut() {
        a.exit();
    }
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert_eq!(
        runs[0].status,
        flexteam_journal::RunStatus::Stopped,
        "{runs:?}"
    );
}

/// Regression: a run killed with `kill -9` leaves the agents it started running; resumed,
/// it looked for them for half a second only, while they were still reconnecting, and
/// started a second set, whose virtual cell wrote a second simulation into the journal.
#[test]
fn a_run_killed_and_resumed_finds_the_agents_it_had_started() {
    let cell = Cell::new(17617, &["r1"], 1, 10.0);
    cell.spawning();
    let trace = cell.file("trace.jsonl");
    cell.killed_run(&["--trace", &trace]);
    // Long enough for the agents' reconnection attempts to back off (Zenoh's own reach 4 s).
    std::thread::sleep(Duration::from_secs(5));
    let mut resumed = cell.run(&["--resume"]);
    resumed.wait_for("finished: every operation is done");
    assert_eq!(resumed.exit(), 0);
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!((runs.len(), runs[0].resumes), (1, 1), "{runs:?}");
    let journaled = j.trace(runs[0].id).unwrap();
    let starts = journaled
        .iter()
        .filter(|l| l.contains("\"kind\":\"start\""))
        .count();
    assert_eq!(starts, 1, "{}", journaled.join("\n"));
    // The run's end stops the agents; the first virtual cell then ends its trace, which
    // holds the whole run, each operation done once.
    let written = ended_trace(&trace);
    assert_done_once(&written);
    // Regression: the journal lacked what the virtual cell wrote while no hub recorded it
    // (between the kill and the resume) and the trace's end, so that the studio replayed
    // the run physically wrong. Now it holds the virtual cell's whole trace.
    assert_eq!(
        journaled.join("\n"),
        written.trim_end(),
        "the journal's trace is the virtual cell's"
    );
}

/// Regression: Ctrl-C killed `flexteam run` and, in its process group, the agents it had
/// started, and the run stayed `running` with nothing left to resume it with. Now it stops
/// the run as `flexteam control stop` does.
#[test]
fn ctrl_c_stops_the_run_and_its_agents_in_order() {
    stopped_by_signal(17620, "-INT");
}

/// Regression: SIGTERM (`kill`, `timeout`) ended `flexteam run` at once and left the three
/// agents it had started running, re-parented to init. Now it stops the run as Ctrl-C does.
#[test]
fn sigterm_stops_the_run_and_its_agents_as_ctrl_c_does() {
    stopped_by_signal(17621, "-TERM");
}

fn stopped_by_signal(port: u16, signal: &str) {
    let cell = Cell::new(port, &["r1"], 1, 10.0);
    cell.spawning();
    let trace = cell.file("trace.jsonl");
    let mut run = cell.run(&["--trace", &trace]);
    run.wait_for("dispatched");
    run.signal(signal);
    run.wait_for("stopped by the operator");
    assert_eq!(run.exit(), 0);
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert_eq!(
        runs[0].status,
        flexteam_journal::RunStatus::Stopped,
        "{runs:?}"
    );
    // The virtual cell heard the stop and ended its trace, and the journal has all of it.
    let written = ended_trace(&trace);
    let journaled = j.trace(runs[0].id).unwrap();
    assert_eq!(journaled.join("\n"), written.trim_end());
}

/// Waits until the trace file's last line is the simulation's `end`; the whole trace.
fn ended_trace(path: &str) -> String {
    let until = Instant::now() + DEADLINE;
    loop {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        if text
            .lines()
            .last()
            .is_some_and(|l| l.contains("\"kind\":\"end\""))
        {
            return text;
        }
        assert!(Instant::now() < until, "the trace never ended:\n{text}");
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Regression: after a `kill -9`, a new run (without `--resume`) took over the virtual cell
/// the killed run had left running, with that run's table half done, and left the killed run
/// `running`; a later `--resume` of it then started a fresh virtual cell and did everything
/// again. Now the new run stops the left agents, starts from the model's table, and marks
/// the killed run abandoned.
#[test]
fn a_new_run_after_a_killed_one_starts_afresh_and_abandons_it() {
    let cell = Cell::new(17618, &["r1"], 0, 10.0);
    cell.spawning();
    let first_trace = cell.file("first.jsonl");
    cell.killed_run(&["--trace", &first_trace]);
    std::thread::sleep(Duration::from_secs(2));
    let (status, said) = cell.run_to_end(&["--monitor", "127.0.0.1:0"]);
    assert_eq!(status, Some(0), "{said}");
    // Regression: the monitor called the journal's run 2 `run-1`.
    assert!(said.contains("run 2 of cell"), "{said}");
    assert!(said.contains("#/live?run=run-2\n"), "{said}");
    // The left virtual cell was stopped (its trace ended) before it did the task.
    let first = ended_trace(&first_trace);
    assert!(
        first
            .lines()
            .last()
            .unwrap()
            .contains("\"completed\":false"),
        "{first}"
    );
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!(runs.len(), 2, "{runs:?}");
    let (new, old) = (&runs[0], &runs[1]);
    // Regression: the journal named the task by the file's path, not the model's name.
    assert_eq!(new.task_name, "palletizing", "{runs:?}");
    assert_eq!(old.status, flexteam_journal::RunStatus::Failed, "{runs:?}");
    let events = j.events(old.id, 0).unwrap();
    assert_eq!(events.last().unwrap().kind, "abandoned", "{events:?}");
    assert_eq!(
        new.status,
        flexteam_journal::RunStatus::Completed,
        "{runs:?}"
    );
    // The new run's virtual cell began with the model's table and did every operation once.
    let journaled = j.trace(new.id).unwrap().join("\n");
    let starts = journaled.matches("\"kind\":\"start\"").count();
    assert_eq!(starts, 1, "{journaled}");
    // Regression: the trace named its strategy `external`, not the coordinators' one.
    assert!(journaled.contains("\"strategy\":\"memory\""), "{journaled}");
    assert_done_once(&journaled);
    // Nothing is left to resume.
    let (status, said) = cell.run_to_end(&["--resume"]);
    assert_eq!(status, Some(2), "{said}");
    assert!(said.contains("no unfinished run"), "{said}");
}

/// A virtual cell's table lives in the virtual cell: with it gone, `--resume` would redo
/// what was done, so it is refused, and the journal is left as it was.
#[test]
fn a_resume_whose_virtual_cell_is_gone_is_refused() {
    let cell = Cell::new(17619, &["r1"], 0, 10.0);
    cell.spawning();
    cell.killed_run(&[]);
    // The agents it started, found by the cell file they were given.
    let ok = Command::new("pkill")
        .args(["-9", "-f", &format!("agent .*{}", cell.file("cell.toml"))])
        .status()
        .unwrap()
        .success();
    assert!(ok, "the killed run's agents were not found");
    let (status, said) = cell.run_to_end(&["--resume"]);
    assert_eq!(status, Some(2), "{said}");
    assert!(
        said.contains("cannot be resumed: its virtual cell is no longer running"),
        "{said}"
    );
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert_eq!(
        (runs[0].status, runs[0].resumes),
        (flexteam_journal::RunStatus::Running, 0),
        "{runs:?}"
    );
}

/// The operation named in a `dispatched OP` or `executed OP` line.
fn op_of(line: &str) -> String {
    line.split_whitespace().last().unwrap().to_string()
}

/// The run's one journaled run and the state of operation `op` in it.
fn journaled(cell: &Cell, op: &str) -> (flexteam_journal::RunStatus, flexteam_journal::OpState) {
    let j = cell.journal();
    let runs = j.runs().unwrap();
    assert_eq!(runs.len(), 1, "{runs:?}");
    let ops = j.ops(runs[0].id).unwrap();
    let state = ops.iter().find(|o| o.0 == op).unwrap().1;
    (runs[0].status, state)
}

/// Regression: a stop (SIGTERM or `flexteam control stop`) while the robot was looking (or
/// waiting) left its coordinator repeating the look for ever, as the agents that would
/// answer had gone: the virtual cell stopped, `flexteam run` never ended and the run stayed
/// `running`. Right after an operation, at speed 1, the robot is looking for about a second.
#[test]
fn a_stop_while_the_robot_looks_or_waits_ends_the_run() {
    let cell = Cell::new(17622, &["r1"], 1, 1.0);
    cell.spawning();
    let mut run = cell.run(&[]);
    run.wait_for("executed");
    std::thread::sleep(Duration::from_millis(200));
    run.signal("-TERM");
    let asked = Instant::now();
    run.wait_for("stopped by the operator");
    assert_eq!(run.exit(), 0);
    assert!(
        asked.elapsed() < Duration::from_secs(15),
        "{:?}",
        asked.elapsed()
    );
    let runs = cell.journal().runs().unwrap();
    assert_eq!(
        runs[0].status,
        flexteam_journal::RunStatus::Stopped,
        "{runs:?}"
    );
}

/// Regression: SIGTERM half a second into an operation said `stopped by the operator` at
/// once; the virtual cell stopped with the arm mid-motion and the journal kept the
/// operation `executing` in a stopped run. docs/run.md: the robot finishes its operation.
#[test]
fn a_stop_during_an_operation_lets_the_robot_finish_it() {
    let cell = Cell::new(17623, &["r1"], 0, 1.0);
    cell.spawning();
    let trace = cell.file("trace.jsonl");
    let mut run = cell.run(&["--trace", &trace]);
    let op = op_of(&run.wait_for("dispatched"));
    std::thread::sleep(Duration::from_millis(500));
    run.signal("-TERM");
    let executed = run.wait_for(&format!("executed {op}"));
    run.wait_for("stopped by the operator");
    assert_eq!(run.exit(), 0);
    assert!(
        run.said.iter().position(|l| *l == executed)
            < run.said.iter().position(|l| l.contains("stopped by")),
        "{}",
        run.said.join("\n")
    );
    assert_eq!(
        journaled(&cell, &op),
        (
            flexteam_journal::RunStatus::Stopped,
            flexteam_journal::OpState::Done
        )
    );
    // The virtual cell carried the motion out to its end before it ended its trace.
    let written = ended_trace(&trace);
    let done = format!("\"kind\":\"complete\",\"agent\":\"r1\",\"op\":\"{op}\"");
    assert!(written.contains(&done), "{written}");
}

/// Regression: a reload whose model no longer had the operation the robot was executing was
/// sent; `flexteam run` then ended with an error on the robot's result (its journal had no
/// such operation any more), without stopping its agents, and the run stayed `running`.
/// Now the reload is refused until the operation is done, and then goes through.
#[test]
fn a_reload_that_drops_the_operation_in_progress_is_refused() {
    let cell = Cell::new(17624, &["r1"], 0, 1.0);
    cell.spawning();
    let mut run = cell.run(&[]);
    let op = op_of(&run.wait_for("dispatched"));
    // The model without it (and the precedence edges that name it).
    let model: String = std::fs::read_to_string(cell.task())
        .unwrap()
        .lines()
        .filter(|l| !l.contains(&format!("\"{op}\"")))
        .map(|l| format!("{l}\n"))
        .collect();
    let edited = cell.file("edited.xml");
    std::fs::write(&edited, model).unwrap();
    let out = Command::new(BIN)
        .args([
            "control",
            "reload",
            &edited,
            "--cell",
            &cell.file("cell.toml"),
        ])
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{said}");
    assert!(
        said.contains(&format!("reload refused: r1 is executing `{op}`")),
        "{said}"
    );
    // The run went on as if nothing was asked; once the operation is done, the same reload
    // goes through.
    run.wait_for(&format!("executed {op}"));
    control(&cell, &["reload", &edited]);
    run.wait_for("continues with the new model");
    // The edited model no longer knows what the done operation left on the table: said.
    // (The hub says it when the reload reaches it, maybe before the robot takes it up.)
    let k = op.trim_start_matches("bottle-");
    let warning = format!(
        "does not describe the table as this run left it: pallet-{k} holds bottle, where it expects nothing (for lid-{k})"
    );
    if !run.said.iter().any(|l| l.contains(&warning)) {
        run.wait_for(&warning);
    }
    control(&cell, &["stop"]);
    run.wait_for("stopped by the operator");
    assert_eq!(run.exit(), 0);
    let runs = cell.journal().runs().unwrap();
    assert_eq!(
        runs[0].status,
        flexteam_journal::RunStatus::Stopped,
        "{runs:?}"
    );
}

/// The processes whose command line names `arg`: the agents a run started with that cell
/// file, as `pid: command line`.
fn processes_naming(arg: &str) -> Vec<String> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir("/proc").unwrap().flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        // A process that ended meanwhile, or a zombie (an empty command line), is gone.
        let Ok(cmdline) = std::fs::read(entry.path().join("cmdline")) else {
            continue;
        };
        let args: Vec<String> = cmdline
            .split(|&b| b == 0)
            .map(|a| String::from_utf8_lossy(a).into_owned())
            .collect();
        if args.iter().any(|a| a == arg) {
            found.push(format!("{name}: {}", args.join(" ")));
        }
    }
    found
}

/// An error of `flexteam run` after the run began, here the journal kept locked by another
/// process past SQLite's 5 s wait: the run publishes the stop, waits for the agents it
/// started, records the run `failed` and exits with status 2. Before that was handled, such
/// an error exited at once, left the agents as orphans and the run `running`.
#[test]
fn a_journal_locked_mid_run_fails_the_run_and_stops_its_agents() {
    // Nobody else at the table and speed 2: the run is still going when the error comes,
    // and an operation the stop lands in ends well within the run's wait for its agents.
    let cell = Cell::new(17627, &["r1"], 0, 2.0);
    cell.spawning();
    let trace = cell.file("trace.jsonl");
    let mut run = cell.run(&["--trace", &trace]);
    run.wait_for("dispatched");
    // Another program writing to the journal (a backup, an `sqlite3` shell) holds its write
    // lock: the run's next write waits 5 s for it, then fails.
    let other = rusqlite::Connection::open(cell.file("runs.sqlite")).unwrap();
    other.busy_timeout(Duration::from_secs(5)).unwrap();
    other.execute_batch("BEGIN IMMEDIATE").unwrap();
    let failing = run.wait_for("stopping the cell and recording run 1 as failed");
    // Let go, so that the run can record its failure.
    other.execute_batch("ROLLBACK").unwrap();
    drop(other);
    assert!(
        failing.contains("failed to record") && failing.contains("locked"),
        "{failing}"
    );
    let said_error = run.wait_for("error: ");
    assert!(
        said_error.starts_with("error: ") && said_error.contains("locked"),
        "{said_error}"
    );
    assert_eq!(run.exit(), 2, "{}", run.said.join("\n"));
    let runs = cell.journal().runs().unwrap();
    assert_eq!(runs.len(), 1, "{runs:?}");
    assert_eq!(
        runs[0].status,
        flexteam_journal::RunStatus::Failed,
        "{runs:?}"
    );
    // The run waited for the agents it started.
    let left = processes_naming(&cell.file("cell.toml"));
    assert!(
        left.is_empty(),
        "agents the run started are left running: {left:?}"
    );
    // The agents heard the stop and ended by themselves (the virtual cell ended its
    // trace), rather than being killed at the end of the run's wait for them.
    let written = std::fs::read_to_string(&trace).unwrap();
    assert!(
        written
            .lines()
            .last()
            .is_some_and(|l| l.contains("\"kind\":\"end\"")),
        "the virtual cell, ended when the run did, had not ended its trace: it never heard the stop\n{}",
        written.lines().last().unwrap_or("")
    );
}
