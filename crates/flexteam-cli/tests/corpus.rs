//! The bad-model corpus: `flexteam check` on each file of `tests/bad-models`, both output formats snapshotted.
//!
//! Each corpus file holds one realistic mistake (a few hold several) and says which in
//! its first comment. The snapshots are what a domain expert reads: review them as such
//! when they change. The binary runs in the workspace root with a relative path, so the
//! snapshots hold no machine's absolute paths; stdout is a pipe, so there are no colours.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every corpus file and the exit status `check` must give it: 0 valid (warnings
/// allowed), 1 invalid, 2 unreadable.
const CORPUS: &[(&str, i32)] = &[
    ("crlf-line-endings", 1),
    ("cycle", 1),
    ("decimal-comma", 1),
    ("duplicate-position", 1),
    ("edge-to-renamed-operation", 1),
    ("format-2", 1),
    ("huge-attribute-value", 1),
    ("latin1", 2),
    ("missing-objects-section", 1),
    ("misspelt-element", 1),
    ("misspelt-template", 1),
    ("namespaced-task", 1),
    ("not-a-task-model", 1),
    ("note-as-text", 1),
    ("pick-from-under-stack", 1),
    ("several-mistakes", 1),
    ("stale-conditions", 1),
    ("stamp-at-empty-station", 1),
    ("stamp-with-from", 1),
    ("station-reused-without-edge", 1),
    ("transposed-position-name", 1),
    ("truncated", 1),
    ("unload-from-wrong-station", 1),
    ("unquoted-attribute", 1),
    ("utf8-bom", 1),
    ("warnings-only", 0),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the binary in the workspace root; returns exit status, stdout and stderr.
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

fn transcript(args: &[&str]) -> (i32, String) {
    let (code, stdout, stderr) = flexteam(args);
    (
        code,
        format!(
            "$ flexteam {}\nexit status: {code}\n--- stdout ---\n{stdout}--- stderr ---\n{stderr}",
            args.join(" ")
        ),
    )
}

fn snapshot(name: &str, text: &str) {
    insta::with_settings!({
        snapshot_path => "snapshots/bad-models",
        prepend_module_to_snapshot => false,
    }, {
        insta::assert_snapshot!(name, text);
    });
}

#[test]
fn corpus_table_lists_every_file() {
    let mut on_disk: Vec<String> = std::fs::read_dir(root().join("tests/bad-models"))
        .expect("tests/bad-models")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter_map(|n| n.strip_suffix(".xml").map(str::to_string))
        .collect();
    on_disk.sort();
    let listed: Vec<&str> = CORPUS.iter().map(|(n, _)| *n).collect();
    assert_eq!(on_disk, listed, "tests/bad-models and CORPUS differ");
    assert!((15..=30).contains(&listed.len()));
}

#[test]
fn check_every_corpus_file() {
    for &(name, want) in CORPUS {
        let path = format!("tests/bad-models/{name}.xml");
        let (code, human) = transcript(&["check", &path]);
        assert_eq!(code, want, "{human}");
        snapshot(&format!("{name}-check"), &human);

        let (code, json) = transcript(&["check", "--format", "json", &path]);
        assert_eq!(code, want, "{json}");
        snapshot(&format!("{name}-json"), &json);
    }
}

/// The JSON output is an array of objects with the documented fields, one per
/// diagnostic of the human output, in the same order.
#[test]
fn json_matches_the_human_output() {
    for &(name, want) in CORPUS {
        if want == 2 {
            continue;
        }
        let path = format!("tests/bad-models/{name}.xml");
        let (_, stdout, _) = flexteam(&["check", "--format", "json", &path]);
        let items: Vec<serde_json::Value> = serde_json::from_str(&stdout).expect("JSON array");
        let (_, human, _) = flexteam(&["check", &path]);
        let headers: Vec<&str> = human
            .lines()
            .filter(|l| l.starts_with('[') && l.contains("] "))
            .collect();
        assert_eq!(items.len(), headers.len(), "{name}");
        for (item, header) in items.iter().zip(headers) {
            for field in [
                "severity", "code", "message", "line", "column", "path", "file",
            ] {
                assert!(item.get(field).is_some(), "{name}: no `{field}` in {item}");
            }
            let place = format!(
                "{path}:{}:{}: {}",
                item["line"],
                item["column"],
                item["message"].as_str().expect("message")
            );
            assert!(header.ends_with(&place), "{header}\n{place}");
            assert!(header.starts_with(&format!("[{}]", item["code"].as_str().expect("code"))));
        }
        if want == 1 {
            assert!(items.iter().any(|i| i["severity"] == "error"), "{name}");
        } else {
            assert!(items.iter().all(|i| i["severity"] == "warning"), "{name}");
        }
    }
}

#[test]
fn missing_file_is_unreadable() {
    let (code, text) = transcript(&["check", "tests/bad-models/no-such-model.xml"]);
    assert_eq!(code, 2);
    snapshot("missing-file", &text);
}

#[test]
fn directory_is_unreadable() {
    let (code, text) = transcript(&["check", "tests/bad-models"]);
    assert_eq!(code, 2);
    snapshot("directory", &text);
}

#[test]
fn worst_status_of_several_files_wins() {
    let valid = "examples/palletizing.xml";
    let warned = "tests/bad-models/warnings-only.xml";
    let invalid = "tests/bad-models/cycle.xml";
    let unreadable = "tests/bad-models/latin1.xml";
    assert_eq!(flexteam(&["check", valid, warned]).0, 0);
    assert_eq!(flexteam(&["check", valid, invalid]).0, 1);
    assert_eq!(flexteam(&["check", invalid, unreadable]).0, 2);
    assert_eq!(flexteam(&["check", unreadable, invalid]).0, 2);
    // Every readable file is still checked and reported.
    let (_, stdout, stderr) = flexteam(&["check", unreadable, invalid, valid]);
    assert!(stdout.contains("tests/bad-models/cycle.xml: invalid: 1 error"));
    assert!(stdout.contains("examples/palletizing.xml: valid"));
    assert!(stderr.contains("latin1.xml is not UTF-8"));
}

#[test]
fn bad_command_lines_exit_2() {
    for args in [
        &["check"][..],
        &["check", "--format", "yaml", "examples/palletizing.xml"],
        &["frobnicate"],
        &["new", "palletizing"],
        &["new", "palletizing", "--bottles", "0"],
    ] {
        let (code, _, stderr) = flexteam(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(!stderr.is_empty(), "{args:?}");
    }
}
