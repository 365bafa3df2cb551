//! `flexteam bench` end to end: the JSON tables, determinism, the default task list, the imported section, output files that are never clobbered, and refused command lines.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn flexteam(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexteam"))
        .args(args)
        .current_dir(root())
        .env("NO_COLOR", "1")
        .output()
        .expect("run flexteam");
    (
        out.status.code().expect("exit status"),
        String::from_utf8(out.stdout).expect("UTF-8 stdout"),
        String::from_utf8(out.stderr).expect("UTF-8 stderr"),
    )
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).expect("JSON")
}

const PALLETIZING: [&str; 10] = [
    "bench",
    "examples/palletizing.xml",
    "--strategies",
    "paper,oracle",
    "--humans",
    "0,1",
    "--seeds",
    "3",
    "--json",
    "--force",
];

#[test]
fn json_tables_per_team_size_and_oracle_never_senses() {
    let (code, out, err) = flexteam(&PALLETIZING[..9]);
    assert_eq!(code, 0, "{err}");
    let doc = json(&out);
    let settings = &doc["settings"];
    assert_eq!(settings["seeds"], 3);
    assert_eq!(settings["humans"], serde_json::json!([0, 1]));
    assert_eq!(
        settings["strategies"],
        serde_json::json!(["paper", "oracle"])
    );
    assert_eq!(
        settings["command"],
        "flexteam bench examples/palletizing.xml --strategies paper,oracle --humans 0,1 --seeds 3 --json"
    );
    let tables = doc["tables"].as_array().expect("tables");
    let keys: Vec<(&str, u64)> = tables
        .iter()
        .map(|t| {
            (
                t["task"].as_str().expect("task"),
                t["humans"].as_u64().expect("humans"),
            )
        })
        .collect();
    assert_eq!(keys, [("palletizing", 0), ("palletizing", 1)]);
    for t in tables {
        assert_eq!(t["robots"], 1);
        assert_eq!(t["seeds"], 3);
        let rows = t["rows"].as_array().expect("rows");
        let names: Vec<&str> = rows
            .iter()
            .map(|r| r["strategy"].as_str().expect("strategy"))
            .collect();
        assert_eq!(names, ["paper", "oracle"]);
        for r in rows {
            assert_eq!(r["runs"], 3);
            for key in [
                "makespan_s",
                "sensor_ops",
                "sensing_s",
                "failed_dispatches",
                "invalid_dispatches",
            ] {
                let f = &r[key];
                for stat in ["median", "min", "max", "vs_paper"] {
                    assert!(f.get(stat).is_some(), "{key}.{stat} in {f}");
                }
            }
            assert!(r["makespan_s"]["vs_oracle"].is_number());
            assert_eq!(r["invalid_dispatches"]["max"], 0, "{r}");
        }
        let paper = &rows[0];
        let oracle = &rows[1];
        for stat in ["median", "min", "max"] {
            assert_eq!(oracle["sensor_ops"][stat], 0, "{oracle}");
            assert_eq!(oracle["sensing_s"][stat], 0, "{oracle}");
        }
        assert_eq!(oracle["sensor_ops"]["vs_paper"], 0);
        assert_eq!(oracle["makespan_s"]["vs_oracle"], 1);
        assert_eq!(paper["makespan_s"]["vs_paper"], 1);
        assert!(paper["sensor_ops"]["min"].as_u64().expect("count") > 0);
        assert_eq!(oracle["completed"], 3);
    }
    // The same command, the same bytes.
    let (_, again, _) = flexteam(&PALLETIZING[..9]);
    assert_eq!(again, out);
}

#[test]
fn without_tasks_every_example_once_and_the_text_tables() {
    let (code, out, err) = flexteam(&[
        "bench",
        "--strategies",
        "oracle",
        "--humans",
        "0",
        "--seeds",
        "1",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc = json(&out);
    let files: Vec<&str> = doc["settings"]["tasks"]
        .as_array()
        .expect("tasks")
        .iter()
        .map(|t| t["file"].as_str().expect("file"))
        .collect();
    // The *.conditions.xml twins are the same tasks: benched once.
    assert_eq!(
        files,
        [
            "examples/assembly.xml",
            "examples/palletizing.xml",
            "examples/stamping.xml"
        ]
    );
    assert_eq!(doc["tables"].as_array().map(Vec::len), Some(3));

    let (code, out, err) = flexteam(&[
        "bench",
        "examples/stamping.xml",
        "--strategies",
        "paper,oracle",
        "--humans",
        "1",
        "--seeds",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("stamping: 1 robot, 1 human, seeds 1..2\n"),
        "{out}"
    );
    // A strategy per column, a figure per row, a ratio under its figure.
    let header = out.lines().nth(1).unwrap_or_default();
    assert!(
        header.starts_with("strategy ") && header.ends_with("oracle"),
        "{out}"
    );
    assert!(out.contains("\nmakespan s "), "{out}");
    assert!(out.contains("\n  ×oracle "), "{out}");
    // Regression: the table was some 280 characters wide. Only the explanations below it,
    // prose that a terminal wraps, are wider than a terminal.
    for line in out.lines().filter(|l| l.contains("  ")) {
        assert!(
            line.chars().count() <= 100,
            "too wide for a terminal: {line}"
        );
    }
}

#[test]
fn imported_graphs_against_the_bounds() {
    let dir = tempfile::tempdir().expect("temp dir");
    // Three tasks: 1 -> 3, 2 -> 3, times 4, 5 and 6 (a SALBP .IN2 as published: CRLF).
    std::fs::write(
        dir.path().join("TINY.IN2"),
        b"3\r\n4\r\n5\r\n6\r\n1,3\r\n2,3\r\n-1,-1\r\n",
    )
    .expect("write");
    std::fs::write(dir.path().join("README.md"), b"not a graph").expect("write");
    let bench_dir = dir.path().display().to_string();
    let (code, out, err) = flexteam(&[
        "bench",
        "examples/palletizing.xml",
        "--strategies",
        "paper,oracle",
        "--humans",
        "0",
        "--seeds",
        "1",
        "--benchmarks",
        &bench_dir,
        "--imported-seeds",
        "2",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc = json(&out);
    let imp = &doc["imported"];
    assert_eq!(imp["humans"], serde_json::json!([1, 2, 3]));
    assert_eq!(imp["seeds"], 2);
    let durations = imp["durations"].as_str().expect("durations");
    assert!(durations.contains("hints"), "{durations}");
    let rows = imp["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 3, "one row per team size");
    for (r, humans) in rows.iter().zip(1u64..) {
        assert_eq!(r["file"], "TINY.IN2");
        assert_eq!(r["operations"], 3);
        assert_eq!(r["edges"], 2);
        assert_eq!(r["humans"], humans);
        assert_eq!(r["agents"], humans + 1);
        let lb = r["lower_bound_s"].as_f64().expect("bound");
        let list = r["list_schedule_s"].as_f64().expect("list");
        assert!(lb > 0.0 && list >= lb, "{r}");
        for s in ["paper", "oracle"] {
            let m = &r["strategies"][s];
            assert_eq!(m["runs"], 2, "{m}");
            assert!(m["vs_lower_bound"].is_number(), "{m}");
            assert!(m["vs_list_schedule"].is_number(), "{m}");
        }
    }
    // With hints that the simulator honours, the bounds are those of the task times.
    if imp["simulator_uses_robot_hints"] == true && imp["simulator_uses_human_hints"] == true {
        assert_eq!(rows[0]["critical_path_s"], 11);
        assert_eq!(rows[0]["lower_bound_s"], 11);
    }
}

#[test]
fn markdown_and_report_are_written_and_never_clobbered() {
    let dir = tempfile::tempdir().expect("temp dir");
    let md = dir.path().join("bench.md");
    let html = dir.path().join("bench.html");
    let (md_s, html_s) = (md.display().to_string(), html.display().to_string());
    let args = [
        "bench",
        "examples/assembly.xml",
        "--strategies",
        "oracle",
        "--humans",
        "0",
        "--seeds",
        "1",
        "--markdown",
        &md_s,
        "--report",
        &html_s,
    ];
    let (code, _, err) = flexteam(&args);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&md).expect("markdown");
    assert!(text.starts_with("# Benchmarks\n"), "{text}");
    let command = format!(
        "flexteam bench examples/assembly.xml --strategies oracle --humans 0 --seeds 1 --report {html_s} --markdown {md_s}"
    );
    assert!(
        text.contains(&format!("Generated by `{command}`.")),
        "{text}"
    );
    assert!(
        text.contains(&format!("regenerate with: `{command} --force`")),
        "{text}"
    );
    assert!(text.contains("| strategy |"), "{text}");
    let page = std::fs::read_to_string(&html).expect("report");
    assert!(page.contains("<svg") && !page.contains("<script"));

    // A second run refuses to replace either file, before running anything.
    std::fs::write(&md, "mine").expect("write");
    let (code, _, err) = flexteam(&args);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("already exists") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read_to_string(&md).expect("kept"), "mine");
    let mut forced = args.to_vec();
    forced.push("--force");
    let (code, _, err) = flexteam(&forced);
    assert_eq!(code, 0, "{err}");
    assert_ne!(std::fs::read_to_string(&md).expect("replaced"), "mine");
}

#[test]
fn bad_command_lines_exit_2_with_a_clear_message() {
    let cases: [(&[&str], &str); 7] = [
        (&["--strategies", "paper,bogus"], "unknown strategy `bogus`"),
        (&["--strategies", "paper,paper"], "listed twice"),
        (&["--strategies", "paper,"], "empty item"),
        (&["--humans", "0,x"], "not a number of humans"),
        (&["--humans", "1,1"], "listed twice"),
        (&["--seeds", "0"], "--seeds"),
        (&["examples/no-such-task.xml"], "cannot read"),
    ];
    for (extra, message) in cases {
        let mut args = vec!["bench"];
        if !extra[0].ends_with(".xml") {
            args.push("examples/palletizing.xml");
        }
        args.extend_from_slice(extra);
        let (code, out, err) = flexteam(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains(message), "{args:?}: {err}");
    }
    let (_, _, err) = flexteam(&["bench", "--strategies", "bogus"]);
    assert!(
        err.contains("paper") && err.contains("oracle"),
        "names the strategies: {err}"
    );
}

#[test]
fn an_invalid_model_exits_1_and_runs_nothing() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.xml");
    std::fs::write(&bad, "<task name=\"x\" format=\"1\"></task>").expect("write");
    let (code, out, err) = flexteam(&["bench", &bad.display().to_string(), "--seeds", "1"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.is_empty(), "{out}");
}
