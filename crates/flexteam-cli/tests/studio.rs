//! `flexteam studio` and `flexteam simulate --realtime [--monitor]` end to end: the printed URL with the real port, the workspace choices, the refused non-loopback bind, and paced event lines.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn flexteam() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_flexteam"));
    c.current_dir(root()).env("NO_COLOR", "1");
    c
}

/// A server process, killed when the test ends however it ends.
struct Running(Child);

impl Drop for Running {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// Starts a server and returns it with the first line it printed on `stdout` (or `stderr`).
fn start(cmd: &mut Command, from_stderr: bool) -> (Running, String) {
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start flexteam");
    let line = {
        let mut reader: Box<dyn BufRead> = if from_stderr {
            Box::new(BufReader::new(child.stderr.take().expect("stderr")))
        } else {
            Box::new(BufReader::new(child.stdout.take().expect("stdout")))
        };
        let mut line = String::new();
        reader.read_line(&mut line).expect("a line");
        line
    };
    (Running(child), line)
}

/// The `host:port` in a printed URL.
fn authority(line: &str) -> String {
    let rest = line.split("http://").nth(1).expect("a URL");
    rest.split('/').next().expect("host:port").to_string()
}

fn http_get(authority: &str, path: &str) -> String {
    let mut s = TcpStream::connect(authority).expect("connect");
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: {authority}\r\nConnection: close\r\n\r\n"
    )
    .expect("send");
    let mut out = String::new();
    s.read_to_string(&mut out).expect("read");
    out
}

#[test]
fn a_non_loopback_bind_without_a_token_is_refused() {
    for args in [
        vec!["studio", "examples", "--bind", "0.0.0.0:0"],
        vec![
            "simulate",
            "examples/stamping.xml",
            "--realtime",
            "--monitor",
            "0.0.0.0:0",
        ],
    ] {
        let out = flexteam().args(&args).output().expect("run");
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--token") && err.contains("0.0.0.0"), "{err}");
        assert!(out.stdout.is_empty(), "no URL printed");
    }
    let bad = flexteam()
        .args(["studio", "--bind", "7878"])
        .output()
        .expect("run");
    assert_eq!(bad.status.code(), Some(2));
    // Regression: a one-letter token was enough to serve every machine.
    let short = flexteam()
        .args(["studio", "examples", "--bind", "0.0.0.0:0", "--token", "a"])
        .output()
        .expect("run");
    assert_eq!(short.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&short.stderr).contains("at least 16 characters"));
}

/// Regression: a `--journal` that is not a journal was taken, and every look at the past
/// runs was then a server error; it is refused at the start, and left unchanged.
#[test]
fn a_journal_that_is_not_one_is_refused_at_the_start() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("notes.sqlite");
    std::fs::write(&file, "my notes").expect("write");
    let out = flexteam()
        .args([
            "studio",
            "examples",
            "--bind",
            "127.0.0.1:0",
            "--journal",
            file.to_str().expect("utf-8"),
        ])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("not a run journal to show"), "{err}");
    assert_eq!(std::fs::read_to_string(&file).expect("kept"), "my notes");
}

#[test]
fn a_folder_is_served_on_the_printed_port() {
    let dir = tempfile::tempdir().expect("tmp");
    std::fs::copy(
        root().join("examples/stamping.xml"),
        dir.path().join("stamping.xml"),
    )
    .expect("copy");
    let (_server, line) = start(
        flexteam().args([
            "studio",
            dir.path().to_str().expect("utf-8"),
            "--bind",
            "127.0.0.1:0",
        ]),
        false,
    );
    assert!(
        line.starts_with("flexteam studio: http://127.0.0.1:"),
        "{line}"
    );
    assert!(line.trim_end().ends_with('/'), "no file given: {line}");
    let port = authority(&line);
    assert_ne!(port, "127.0.0.1:0", "the real port is printed");
    let response = http_get(&port, "/api/workspace");
    assert!(response.starts_with("HTTP/1.1 200"), "{response}");
    assert!(response.contains("\"path\":\"stamping.xml\""), "{response}");
}

#[test]
fn a_file_opens_its_folder_and_the_url_names_it() {
    let dir = tempfile::tempdir().expect("tmp");
    let file = dir.path().join("mine.xml");
    std::fs::copy(root().join("examples/palletizing.xml"), &file).expect("copy");
    let (_server, line) = start(
        flexteam().args([
            "studio",
            file.to_str().expect("utf-8"),
            "--bind",
            "127.0.0.1:0",
            "--token",
            "tok",
        ]),
        false,
    );
    assert!(line.contains("/?file=mine.xml&token=tok"), "{line}");
    let port = authority(&line);
    assert!(
        http_get(&port, "/api/files/mine.xml").starts_with("HTTP/1.1 401"),
        "the token is required"
    );
    let ok = http_get(&port, "/api/files/mine.xml?token=tok");
    assert!(
        ok.starts_with("HTTP/1.1 200") && ok.contains("\"valid\":true"),
        "{ok}"
    );
}

#[test]
fn without_an_argument_the_bundled_examples_are_served_and_edits_kept() {
    let data = tempfile::tempdir().expect("tmp");
    let ws = data.path().join("flexteam/workspace");
    std::fs::create_dir_all(&ws).expect("mkdir");
    let edited = "<!-- my own version -->\n";
    std::fs::write(ws.join("stamping.xml"), edited).expect("write");
    let (_server, line) = start(
        flexteam()
            .args(["studio", "--bind", "127.0.0.1:0"])
            .env("XDG_DATA_HOME", data.path()),
        false,
    );
    assert!(line.contains("/?file=palletizing.xml"), "{line}");
    assert_eq!(
        std::fs::read_to_string(ws.join("palletizing.xml")).expect("copied"),
        std::fs::read_to_string(root().join("examples/palletizing.xml")).expect("example")
    );
    assert_eq!(
        std::fs::read_to_string(ws.join("stamping.xml")).expect("kept"),
        edited,
        "never overwritten"
    );
    let response = http_get(&authority(&line), "/api/workspace");
    assert!(response.contains("\"path\":\"assembly.xml\""), "{response}");
}

#[test]
fn realtime_prints_the_runs_trace_lines_as_they_happen() {
    let dir = tempfile::tempdir().expect("tmp");
    let trace = dir.path().join("run.jsonl");
    let started = std::time::Instant::now();
    let out = flexteam()
        .args([
            "simulate",
            "examples/stamping.xml",
            "--realtime",
            "--speed",
            "1000",
            "--seed",
            "2",
        ])
        .args(["--trace", trace.to_str().expect("utf-8")])
        .output()
        .expect("run");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    let recorded = std::fs::read_to_string(&trace).expect("trace written");
    let events: Vec<&str> = stdout
        .lines()
        .filter(|l| l.starts_with("{\"t\":"))
        .collect();
    assert_eq!(
        events,
        recorded.lines().collect::<Vec<_>>(),
        "the same lines as --trace"
    );
    assert!(
        stdout.contains("completed in"),
        "the summary follows: {stdout}"
    );
    // Paced: the last event's time, divided by the speed, has passed.
    let last: serde_json::Value =
        serde_json::from_str(events.last().expect("events")).expect("json");
    let makespan = last["t"].as_f64().expect("t");
    assert!(started.elapsed().as_secs_f64() >= makespan / 1000.0);

    let bad = flexteam()
        .args([
            "simulate",
            "examples/stamping.xml",
            "--realtime",
            "--speed",
            "0",
        ])
        .output()
        .expect("run");
    assert_eq!(bad.status.code(), Some(2));
    let no_realtime = flexteam()
        .args(["simulate", "examples/stamping.xml", "--speed", "2"])
        .output()
        .expect("run");
    assert_eq!(
        no_realtime.status.code(),
        Some(2),
        "--speed needs --realtime"
    );
}

#[test]
fn realtime_with_a_monitor_serves_the_live_run() {
    let (_server, line) = start(
        flexteam().args([
            "simulate",
            "examples/palletizing.xml",
            "--humans",
            "1",
            "--realtime",
            "--speed",
            "20",
            "--monitor",
            "127.0.0.1:0",
        ]),
        true,
    );
    assert!(
        line.starts_with("flexteam monitor: http://127.0.0.1:"),
        "{line}"
    );
    assert!(line.trim_end().ends_with("#/live?run=run-1"), "{line}");
    let port = authority(&line);
    let runs = http_get(&port, "/api/live");
    assert!(
        runs.contains("\"id\":\"run-1\"") && runs.contains("\"task\":\"palletizing\""),
        "{runs}"
    );
    let ws = http_get(&port, "/api/workspace");
    assert!(ws.contains("\"has_files\":false"), "monitor only: {ws}");
}
