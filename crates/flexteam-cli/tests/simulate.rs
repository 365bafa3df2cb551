//! `flexteam simulate` and `flexteam replay` end to end (outputs, determinism, refusals, exit statuses), and a `conditions --in-place` regression.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn flexteam(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexteam"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run flexteam");
    (
        out.status.code().expect("exit status"),
        String::from_utf8(out.stdout).expect("UTF-8 stdout"),
        String::from_utf8(out.stderr).expect("UTF-8 stderr"),
    )
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn json_report_has_the_spec_fields_in_the_spec_order() {
    let (code, out, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--strategy",
        "paper",
        "--json",
        "--runs",
        "3",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let runs = doc["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 3);
    let keys: Vec<&str> = runs[0]
        .as_object()
        .expect("run")
        .keys()
        .map(String::as_str)
        .collect();
    let spec = [
        "task",
        "strategy",
        "seed",
        "robots",
        "humans",
        "completed",
        "stalled",
        "makespan_s",
        "operations",
        "done_by",
        "sensor_ops",
        "images",
        "robot_time_s",
        "camera_travel_m",
        "failed_dispatches",
        "invalid_dispatches",
    ];
    assert_eq!(&keys[..spec.len()], &spec, "RUN fields and their order");
    let seeds: Vec<u64> = runs
        .iter()
        .map(|r| r["seed"].as_u64().expect("seed"))
        .collect();
    assert_eq!(seeds, [1, 2, 3]);
    assert!(doc["summary"].is_object());
    // No humans and the faithful strategy: one image per condition (the fidelity figure).
    assert_eq!(runs[0]["sensor_ops"], 24);
    assert_eq!(runs[0]["completed"], true);
}

#[test]
fn the_same_seed_writes_the_same_trace_byte_for_byte() {
    let dir = tmp();
    let (a, b) = (dir.path().join("a.jsonl"), dir.path().join("b.jsonl"));
    for path in [&a, &b] {
        let (code, _, err) = flexteam(&[
            "simulate",
            "examples/stamping.xml",
            "--humans",
            "2",
            "--seed",
            "7",
            "--trace",
            &s(path),
        ]);
        assert_eq!(code, 0, "{err}");
    }
    let (ta, tb) = (std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
    assert!(!ta.is_empty());
    assert_eq!(ta, tb);
    // And the independent replay accepts it.
    let (code, out, err) = flexteam(&["replay", "examples/stamping.xml", &s(&a)]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("trace ok"), "{out}");
}

#[test]
fn replay_reports_a_tampered_trace_with_its_line() {
    let dir = tmp();
    let trace = dir.path().join("t.jsonl");
    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--trace",
        &s(&trace),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&trace).expect("trace");
    // Make the robot pick a lid from a bottle feeder: physically impossible.
    let tampered: String = text
        .lines()
        .map(|l| {
            if l.contains("\"kind\":\"pick\"") {
                l.replace("\"position\":\"bottle-in-1\"", "\"position\":\"lid-in-2\"")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(tampered, text, "the trace has a pick at bottle-in-1");
    std::fs::write(&trace, tampered).expect("write");
    let (code, out, _) = flexteam(&["replay", "examples/palletizing.xml", &s(&trace)]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("line "), "the violation names its line: {out}");
}

/// Regression: a folder or a binary file given as the trace got only the system's words
/// ("Is a directory (os error 21)", "stream did not contain valid UTF-8").
#[test]
fn replay_of_a_folder_or_a_binary_file_says_what_to_give() {
    let dir = tmp();
    let binary = dir.path().join("t.jsonl");
    std::fs::write(&binary, b"{\"t\":0.0,\xff}").expect("write");
    for (trace, says) in [
        (
            dir.path().to_path_buf(),
            "is a folder; give the path of a trace file",
        ),
        (
            binary,
            "not UTF-8 text (invalid byte at offset 9); save it as UTF-8",
        ),
    ] {
        let (code, out, err) = flexteam(&["replay", "examples/palletizing.xml", &s(&trace)]);
        assert_eq!(code, 2, "{out}{err}");
        assert!(err.contains(says), "{err}");
    }
}

#[test]
fn report_images_and_trace_are_written_and_never_clobbered() {
    let dir = tmp();
    let (report, trace, images) = (
        dir.path().join("r.html"),
        dir.path().join("t.jsonl"),
        dir.path().join("img"),
    );
    let args = |force: bool| {
        let mut v = vec![
            "simulate".to_string(),
            "examples/palletizing.xml".into(),
            "--humans".into(),
            "1".into(),
            "--report".into(),
            s(&report),
            "--trace".into(),
            s(&trace),
            "--images".into(),
            s(&images),
        ];
        if force {
            v.push("--force".into());
        }
        v
    };
    let run = |v: Vec<String>| {
        let refs: Vec<&str> = v.iter().map(String::as_str).collect();
        flexteam(&refs)
    };
    let (code, out, err) = run(args(false));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("report written to"), "{out}");
    let html = std::fs::read_to_string(&report).expect("report");
    assert!(html.contains("<svg") && html.contains("palletizing"));
    // Self-contained: nothing is fetched (the SVG namespace is a name, not a request).
    let fetched = html.replace("http://www.w3.org/2000/svg", "");
    assert!(!fetched.contains("http://") && !fetched.contains("https://"));
    let pngs = std::fs::read_dir(&images).expect("images").count();
    assert!(pngs > 0);
    let before = std::fs::read(&report).expect("report");

    // A second run without --force refuses and leaves the files alone.
    let (code, _, err) = run(args(false));
    assert_eq!(code, 2);
    assert!(err.contains("--force"), "{err}");
    assert_eq!(std::fs::read(&report).expect("report"), before);

    // With --force, the images of the earlier run are replaced, other files are kept.
    std::fs::write(images.join("notes.txt"), "mine").expect("notes");
    let (code, _, err) = run(args(true));
    assert_eq!(code, 0, "{err}");
    let names: Vec<String> = std::fs::read_dir(&images)
        .expect("images")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.contains(&"notes.txt".to_string()));
    assert_eq!(
        names.len(),
        pngs + 1,
        "same seed, same images, none left over"
    );
}

#[test]
fn bad_inputs_exit_non_zero_with_a_message() {
    let dir = tmp();
    let scenario = dir.path().join("s.toml");
    std::fs::write(&scenario, "seed = 1\n[[human]]\nid = \"h\"\nspede = 2\n").expect("write");
    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--scenario",
        &s(&scenario),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("spede"), "names the unknown key: {err}");

    // Regression: a cell file given as a scenario got only "unknown field `name`".
    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--scenario",
        "examples/cells/virtual.toml",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("this is a cell file for `flexteam run --cell`"),
        "{err}"
    );

    // Regression: a preference for what the task lacks was told under the seed of the run
    // that refused it, not the file, and without what to give instead.
    let prefers = dir.path().join("prefers.toml");
    std::fs::write(
        &prefers,
        "seed = 3\n[[human]]\nid = \"ann\"\nprefers = [\"lidz\"]\n",
    )
    .expect("write");
    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--scenario",
        &s(&prefers),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains(&format!(
            "{}: bad scenario: [[human]] `ann` prefers `lidz`",
            s(&prefers)
        )) && err
            .contains("give an object type (`bottle`, `lid`) or a template (`pick-and-place`)")
            && !err.contains("seed 3"),
        "{err}"
    );

    let (code, _, err) = flexteam(&["simulate", "no-such-file.xml"]);
    assert_eq!(code, 2);
    assert!(err.contains("no-such-file.xml"), "{err}");

    let (code, _, err) = flexteam(&["simulate", "tests/bad-models/cycle.xml"]);
    assert_eq!(code, 1, "an invalid model is not simulated");
    assert!(err.contains("E201"), "{err}");

    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--runs",
        "2",
        "--trace",
        &s(&dir.path().join("t.jsonl")),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("single run"), "{err}");

    // A scenario is a few hundred bytes: a huge one is refused before it is read (a sparse
    // file here), and a folder is named as one.
    let huge = dir.path().join("huge.toml");
    std::fs::File::create(&huge)
        .and_then(|f| f.set_len(17 * 1024 * 1024))
        .expect("sparse file");
    for (path, says) in [
        (&huge, "larger than the 16 MiB"),
        (&dir.path().to_path_buf(), "is a folder"),
    ] {
        let (code, _, err) = flexteam(&[
            "simulate",
            "examples/palletizing.xml",
            "--scenario",
            &s(path),
        ]);
        assert_eq!(code, 2);
        assert!(err.contains(says), "{err}");
    }

    // A billion people was an allocation of 104 GB and an abort.
    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--humans",
        "1000000000",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("not in 0..=10000"), "{err}");

    let (code, _, err) = flexteam(&["simulate", "examples/palletizing.xml", "--robots", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("--robots 0 with no --humans"), "{err}");
}

#[test]
fn conditions_in_place_keeps_a_byte_order_mark() {
    let dir = tmp();
    let file = dir.path().join("m.xml");
    let src = std::fs::read(root().join("examples/palletizing.xml")).expect("example");
    let mut with_bom = b"\xef\xbb\xbf".to_vec();
    with_bom.extend_from_slice(&src);
    std::fs::write(&file, &with_bom).expect("write");
    let (code, _, err) = flexteam(&["conditions", "--in-place", &s(&file)]);
    assert_eq!(code, 0, "{err}");
    let out = std::fs::read(&file).expect("read");
    assert!(out.starts_with(b"\xef\xbb\xbf<?xml"), "the BOM is kept");
    let twin = std::fs::read(root().join("examples/palletizing.conditions.xml")).expect("twin");
    assert_eq!(&out[3..], &twin[..]);
}

/// Regression: lids as red as the bottles ran into a stall after 120 s without a word.
#[test]
fn colours_the_camera_cannot_tell_apart_are_warned_of_before_the_run() {
    let dir = tmp();
    let task = dir.path().join("red-lids.xml");
    let xml = std::fs::read_to_string(root().join("examples/palletizing.xml")).expect("example");
    std::fs::write(&task, xml.replace("color=\"#f0f0f0\"", "color=\"#c83232\"")).expect("write");
    let (_, _, err) = flexteam(&["simulate", &s(&task), "--seed", "1"]);
    assert!(
        err.contains("warning: ")
            && err.contains("the camera may take object type `lid` for object type `bottle`"),
        "{err}"
    );
    let (code, _, err) = flexteam(&["simulate", "examples/palletizing.xml"]);
    assert_eq!(code, 0);
    assert!(!err.contains("camera may take"), "{err}");
}

/// Regression: a stalled run's summary said "STALLED" and nothing of what was left.
#[test]
fn a_run_that_did_not_complete_names_what_was_left_undone() {
    let dir = tmp();
    let task = dir.path().join("short-reach.xml");
    let xml = std::fs::read_to_string(root().join("examples/palletizing.xml")).expect("example");
    std::fs::write(&task, xml.replace("reach=\"0.85\"", "reach=\"0.6\"")).expect("write");
    let (_, out, _) = flexteam(&["simulate", &s(&task), "--seed", "1"]);
    assert!(out.contains("STALLED"), "{out}");
    assert!(
        out.contains("\nnot done: bottle-3, bottle-4, lid-3, lid-4\n"),
        "{out}"
    );
    let (_, out, _) = flexteam(&["simulate", "examples/palletizing.xml"]);
    assert!(!out.contains("not done"), "{out}");
}

/// Regression: 40,000 operations left undone made one line of 450 KB. Past 20 names, the
/// rest are counted.
#[test]
fn a_long_list_of_undone_operations_is_cut_short() {
    let dir = tmp();
    let (task, scenario) = (dir.path().join("big.xml"), dir.path().join("short.toml"));
    let (code, _, err) = flexteam(&["new", "palletizing", "--bottles", "15", "-o", &s(&task)]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(&scenario, "max_time_s = 1\n[[robot]]\nid = \"robot-1\"\n").expect("write");
    let (_, out, _) = flexteam(&["simulate", &s(&task), "--scenario", &s(&scenario)]);
    let line = out
        .lines()
        .find(|l| l.starts_with("not done: "))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(line.ends_with(" and 10 more"), "{line}");
    assert_eq!(line.matches(", ").count(), 19, "{line}");
}

/// Regression: the wrong model, or the model given as the trace, gave dozens of findings
/// that all said the same, with exit status 1.
#[test]
fn a_replay_of_the_wrong_files_says_so_in_one_line() {
    let dir = tmp();
    let trace = dir.path().join("run.jsonl");
    let (code, _, _) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--trace",
        &s(&trace),
    ]);
    assert_eq!(code, 0);
    let (code, out, err) = flexteam(&["replay", "examples/stamping.xml", &s(&trace)]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("the trace is of task `palletizing`, the model is `stamping`: give the model the trace was recorded with"), "{err}");
    assert!(!out.contains("unknown-ref"), "{out}");
    let (code, _, err) = flexteam(&[
        "replay",
        "examples/palletizing.xml",
        "examples/palletizing.xml",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("not a trace: no line of it is a JSON event"),
        "{err}"
    );
    let (code, out, _) = flexteam(&["replay", "examples/palletizing.xml", &s(&trace)]);
    assert_eq!(code, 0, "{out}");
}

/// Regression: the operations a robot gave up on after repeated failures were reported only
/// in the terminal's summary; `--json` had nothing of them.
#[test]
fn an_operation_given_up_is_in_the_json_report_with_its_operation() {
    let dir = tmp();
    let scenario = dir.path().join("slipping.toml");
    std::fs::write(
        &scenario,
        "seed = 1\n[[robot]]\nid = \"robot-1\"\ngrasp_failure_rate = 0.9\n",
    )
    .expect("write");
    let args = [
        "simulate",
        "examples/palletizing.xml",
        "--scenario",
        &s(&scenario),
    ];
    let (code, text, err) = flexteam(&args);
    assert_eq!(code, 0, "{err}");
    let said = text.lines().filter(|l| l.contains(" gave up `")).count();
    assert!(said > 0, "{text}");
    let (code, out, err) = flexteam(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let gave_up = doc["runs"][0]["gave_up"].as_array().expect("gave_up");
    assert_eq!(gave_up.len(), said, "{gave_up:?}");
    for g in gave_up {
        assert_eq!(g["agent"], "robot-1");
        assert!(
            g["op"]
                .as_str()
                .is_some_and(|o| text.contains(&format!("`{o}`")))
        );
        assert!(g["failures"].as_u64().is_some_and(|n| n >= 1), "{g}");
        assert!(g["reason"].as_str().is_some_and(|r| !r.is_empty()), "{g}");
    }
    // Every number of RUN is in the summary, the seed too (the spec says every number).
    assert_eq!(doc["summary"]["seed"]["median"], 1);
}

/// Regression: 1,000 robots on a task of 10,000 operations grew past 12 GB of memory before
/// anything was said; the run is refused at once, with the largest team that fits.
#[test]
fn too_many_robots_for_the_tasks_size_are_refused_before_the_run() {
    let dir = tmp();
    let task = dir.path().join("big.xml");
    let (code, _, err) = flexteam(&["new", "palletizing", "--bottles", "5000", "-o", &s(&task)]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = flexteam(&["simulate", &s(&task), "--robots", "1000"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("1000 robots on a task of 10000 operations is too large")
            && err.contains("use at most 200 robots"),
        "{err}"
    );
}

/// Regression: an empty trace was reported as a run that broke off ("the trace has no end",
/// exit status 1), not as the wrong file.
#[test]
fn an_empty_trace_is_said_to_be_empty() {
    let dir = tmp();
    let empty = dir.path().join("empty.jsonl");
    std::fs::write(&empty, "").expect("write");
    let (code, _, err) = flexteam(&["replay", "examples/palletizing.xml", &s(&empty)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("the trace is empty"), "{err}");
}
