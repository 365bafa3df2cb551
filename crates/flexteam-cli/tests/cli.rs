//! The `flexteam` binary end to end: conditions (stdout, -o, --in-place), export, new, and rendering regressions.
//!
//! Files are written into a fresh temporary folder per test, so that "no temporary file
//! is left behind" can be checked by listing the folder.

use flexteam_model::{Registry, check_source};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the binary in `dir`; returns exit status, stdout and stderr.
fn run_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexteam"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("run flexteam");
    (
        out.status.code().expect("exit status"),
        String::from_utf8(out.stdout).expect("UTF-8 stdout"),
        String::from_utf8(out.stderr).expect("UTF-8 stderr"),
    )
}

fn flexteam(args: &[&str]) -> (i32, String, String) {
    run_in(&root(), args)
}

fn example(name: &str) -> String {
    std::fs::read_to_string(root().join("examples").join(name)).expect("example")
}

/// The names in a folder, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn snapshot(name: &str, text: &str) {
    insta::with_settings!({
        snapshot_path => "snapshots/cli",
        prepend_module_to_snapshot => false,
    }, {
        insta::assert_snapshot!(name, text);
    });
}

const INVALID: &str = r##"<task name="broken" format="1">
  <workcell><position id="a" x="0.3" y="0.0"/></workcell>
  <object-types><object-type id="box" color="#ff0000" size="0.05"/></object-types>
  <objects><object id="o" type="box" at="a"/></objects>
  <operations>
    <operation id="move" template="pick-and-place" object="o" from="a" to="b"/>
  </operations>
</task>
"##;

// ---- conditions ----

#[test]
fn conditions_prints_each_examples_twin() {
    for name in ["assembly", "palletizing", "stamping"] {
        let (code, stdout, stderr) = flexteam(&["conditions", &format!("examples/{name}.xml")]);
        assert_eq!(code, 0, "{stderr}");
        assert!(
            stdout == example(&format!("{name}.conditions.xml")),
            "{name}"
        );
        assert_eq!(stderr, "");
    }
}

#[test]
fn in_place_rewrites_atomically_and_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("model.xml");
    std::fs::write(&file, example("palletizing.xml")).expect("write");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&file, std::fs::Permissions::from_mode(0o640)).expect("chmod");
    }
    let (code, stdout, stderr) = run_in(dir.path(), &["conditions", "model.xml", "--in-place"]);
    assert_eq!((code, stdout.as_str(), stderr.as_str()), (0, "", ""));
    assert!(std::fs::read_to_string(&file).expect("read") == example("palletizing.conditions.xml"));
    assert_eq!(listing(dir.path()), ["model.xml"]);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&file).expect("meta").permissions().mode();
        assert_eq!(mode & 0o777, 0o640, "the file's permissions were not kept");
    }
    // A second run has nothing to change.
    let (code, _, _) = run_in(dir.path(), &["conditions", "model.xml", "--in-place"]);
    assert_eq!(code, 0);
    assert!(std::fs::read_to_string(&file).expect("read") == example("palletizing.conditions.xml"));
    assert_eq!(listing(dir.path()), ["model.xml"]);
}

#[test]
fn in_place_writes_nothing_for_an_invalid_model() {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("broken.xml");
    std::fs::write(&file, INVALID).expect("write");
    let (code, stdout, stderr) = run_in(dir.path(), &["conditions", "broken.xml", "--in-place"]);
    assert_eq!(code, 1);
    assert_eq!(stdout, "");
    assert!(stderr.contains("[E105]"), "{stderr}");
    assert!(stderr.contains("no file written"), "{stderr}");
    assert_eq!(std::fs::read(&file).expect("read"), INVALID.as_bytes());
    assert_eq!(listing(dir.path()), ["broken.xml"]);
}

#[test]
fn output_refuses_to_replace_an_existing_file_without_force() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("model.xml"), example("stamping.xml")).expect("write");
    std::fs::write(dir.path().join("out.xml"), "keep me").expect("write");
    let (code, _, stderr) = run_in(dir.path(), &["conditions", "model.xml", "-o", "out.xml"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("out.xml already exists"), "{stderr}");
    assert!(stderr.contains("--force"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out.xml")).expect("read"),
        "keep me"
    );
    assert_eq!(listing(dir.path()), ["model.xml", "out.xml"]);

    let (code, _, stderr) = run_in(
        dir.path(),
        &["conditions", "model.xml", "-o", "out.xml", "--force"],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        std::fs::read_to_string(dir.path().join("out.xml")).expect("read")
            == example("stamping.conditions.xml")
    );
    assert_eq!(listing(dir.path()), ["model.xml", "out.xml"]);
}

#[test]
fn output_to_a_new_file_works_and_the_input_is_untouched() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("model.xml"), example("assembly.xml")).expect("write");
    let (code, stdout, _) = run_in(dir.path(), &["conditions", "model.xml", "-o", "new.xml"]);
    assert_eq!((code, stdout.as_str()), (0, ""));
    assert!(
        std::fs::read_to_string(dir.path().join("new.xml")).expect("read")
            == example("assembly.conditions.xml")
    );
    assert!(
        std::fs::read_to_string(dir.path().join("model.xml")).expect("read")
            == example("assembly.xml")
    );
    assert_eq!(listing(dir.path()), ["model.xml", "new.xml"]);
}

#[test]
fn output_writes_nothing_for_an_invalid_model() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("broken.xml"), INVALID).expect("write");
    std::fs::write(dir.path().join("old.xml"), "old").expect("write");
    for out in ["new.xml", "old.xml"] {
        let (code, _, stderr) = run_in(
            dir.path(),
            &["conditions", "broken.xml", "-o", out, "--force"],
        );
        assert_eq!(code, 1, "{stderr}");
    }
    assert_eq!(listing(dir.path()), ["broken.xml", "old.xml"]);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("old.xml")).expect("read"),
        "old"
    );
}

#[test]
fn conditions_options_that_contradict_are_refused() {
    for args in [
        &[
            "conditions",
            "examples/palletizing.xml",
            "--in-place",
            "-o",
            "x.xml",
        ][..],
        &["conditions", "examples/palletizing.xml", "--force"],
        &["conditions", "examples/no-such-file.xml"],
    ] {
        let (code, stdout, _) = flexteam(args);
        assert_eq!(code, 2, "{args:?}");
        assert_eq!(stdout, "");
    }
}

// ---- export ----

#[test]
fn export_snapshots() {
    for to in ["dot", "graphml", "mermaid"] {
        let (code, stdout, stderr) = flexteam(&["export", "--to", to, "examples/palletizing.xml"]);
        assert_eq!((code, stderr.as_str()), (0, ""), "{to}");
        snapshot(&format!("export-palletizing.{to}"), &stdout);
    }
}

#[test]
fn export_graphml_has_operations_plus_start_and_goal() {
    for name in ["assembly", "palletizing", "stamping"] {
        let src = example(&format!("{name}.xml"));
        let task = check_source(&src, &Registry::default())
            .task
            .expect("example reads");
        let ops = task.operations.len();
        let has_pred = |id: &str| task.edges.iter().any(|e| e.to == id);
        let has_succ = |id: &str| task.edges.iter().any(|e| e.from == id);
        let sources = task.operations.iter().filter(|o| !has_pred(&o.id)).count();
        let sinks = task.operations.iter().filter(|o| !has_succ(&o.id)).count();

        let (code, xml, _) =
            flexteam(&["export", "--to", "graphml", &format!("examples/{name}.xml")]);
        assert_eq!(code, 0);
        let doc = roxmltree::Document::parse(&xml).expect("GraphML is XML");
        let ns = "http://graphml.graphdrawing.org/xmlns";
        let nodes: Vec<roxmltree::Node> = doc
            .descendants()
            .filter(|n| n.has_tag_name((ns, "node")))
            .collect();
        let edges: Vec<roxmltree::Node> = doc
            .descendants()
            .filter(|n| n.has_tag_name((ns, "edge")))
            .collect();
        assert_eq!(nodes.len(), ops + 2, "{name}");
        assert_eq!(edges.len(), task.edges.len() + sources + sinks, "{name}");
        // Every edge joins declared nodes; start only leaves, goal is only reached.
        let ids: Vec<&str> = nodes.iter().filter_map(|n| n.attribute("id")).collect();
        for e in &edges {
            let (s, t) = (
                e.attribute("source").expect("source"),
                e.attribute("target").expect("target"),
            );
            assert!(ids.contains(&s) && ids.contains(&t), "{name}: {s} -> {t}");
            assert_ne!(t, "start");
            assert_ne!(s, "goal");
        }
        assert_eq!(
            edges
                .iter()
                .filter(|e| e.attribute("source") == Some("start"))
                .count(),
            sources
        );
        assert_eq!(
            edges
                .iter()
                .filter(|e| e.attribute("target") == Some("goal"))
                .count(),
            sinks
        );
        for op in &task.operations {
            assert!(ids.contains(&op.id.as_str()), "{name}: {} missing", op.id);
        }
    }
}

#[test]
fn export_dot_and_mermaid_have_every_edge() {
    let (_, dot, _) = flexteam(&["export", "--to", "dot", "examples/palletizing.xml"]);
    // 4 precedence edges, 4 from start, 4 to goal.
    assert_eq!(dot.matches(" -> ").count(), 12);
    let (_, mermaid, _) = flexteam(&["export", "--to", "mermaid", "examples/palletizing.xml"]);
    assert_eq!(mermaid.matches(" --> ").count(), 12);
    assert!(mermaid.starts_with("flowchart LR\n"));
}

/// Regression: an invalid model's export said "exporting the graph as written" and quietly
/// drew `start -> lid-1` for an edge to a misspelt `lid1`.
#[test]
fn export_of_an_invalid_model_names_the_edges_it_leaves_out() {
    let dir = tempfile::tempdir().expect("tempdir");
    let xml = example("palletizing.xml").replace(
        r#"<edge from="bottle-1" to="lid-1"/>"#,
        r#"<edge from="bottle-1" to="lid1"/>"#,
    );
    std::fs::write(dir.path().join("typo.xml"), xml).expect("write");
    let (code, dot, err) = run_in(dir.path(), &["export", "--to", "dot", "typo.xml"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("exporting the graph as written"), "{err}");
    assert!(
        err.contains(
            "note: the edge from `bottle-1` to `lid1` is left out: there is no operation `lid1`"
        ),
        "{err}"
    );
    // The 3 edges left, and, bottle-1 and lid-1 now unjoined, 5 from start and 5 to goal.
    assert_eq!(dot.matches(" -> ").count(), 13, "{dot}");
    assert!(!dot.contains("lid1"), "{dot}");
}

// ---- new ----

#[test]
fn new_palletizing_models_check_clean() {
    for n in [1usize, 4, 30, 200] {
        for stamp in [false, true] {
            let bottles = n.to_string();
            let mut args = vec!["new", "palletizing", "--bottles", &bottles];
            if stamp {
                args.push("--stamp");
            }
            let (code, xml, stderr) = flexteam(&args);
            assert_eq!(code, 0, "{stderr}");
            let report = check_source(&xml, &Registry::default());
            // No warnings either: the generator lays the cell out 0.10 m apart and, past
            // the paper's 0.85 m arm (from 10 bottles on), gives the robot the reach the
            // layout needs, so W301 and W302 never fire.
            let d: Vec<String> = report
                .diagnostics
                .iter()
                .map(|d| format!("{} {}", d.code, d.message))
                .collect();
            assert!(d.is_empty(), "n={n} stamp={stamp}: {d:#?}");
            let task = report.task.expect("task");
            assert_eq!(task.operations.len(), if stamp { 3 * n } else { 2 * n });
            assert_eq!(task.objects.len(), 2 * n);
            let reach = task.robots[0].reach.expect("reach");
            if n <= 9 {
                assert_eq!(reach, 0.85, "n={n}: the paper's arm fits");
            } else {
                assert!(reach > 0.85, "n={n}");
            }
            // And its conditions can be generated.
            flexteam_model::conditions::supplement(&xml, &Registry::default()).expect("supplement");
        }
    }
}

#[test]
fn new_output_file_refuses_to_replace_without_force() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("p.xml"), "mine").expect("write");
    let (code, _, stderr) = run_in(
        dir.path(),
        &["new", "palletizing", "--bottles", "2", "-o", "p.xml"],
    );
    assert_eq!(code, 2, "{stderr}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("p.xml")).expect("read"),
        "mine"
    );
    let (code, _, _) = run_in(
        dir.path(),
        &[
            "new",
            "palletizing",
            "--bottles",
            "2",
            "-o",
            "p.xml",
            "--force",
        ],
    );
    assert_eq!(code, 0);
    let (code, stdout, _) = run_in(dir.path(), &["check", "p.xml"]);
    assert_eq!((code, stdout.as_str()), (0, "p.xml: valid\n"));
    assert_eq!(listing(dir.path()), ["p.xml"]);
}

#[test]
fn new_without_a_generator_lists_them() {
    let (code, stdout, _) = flexteam(&["new"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("palletizing"), "{stdout}");
    assert!(stdout.contains("flexteam new palletizing --bottles N [--stamp]"));
}

// ---- rendering regressions ----

/// Regression: the E010 span was measured on the text with its entities replaced, so
/// it could end inside a multi-byte character, and ariadne panicked (exit 101).
#[test]
fn text_with_entities_and_accents_is_reported_not_a_crash() {
    let dir = tempfile::tempdir().expect("tempdir");
    let src = "<task name=\"t\" format=\"1\"><workcell>ab&lt;ééé</workcell><object-types/><objects/><operations/></task>";
    std::fs::write(dir.path().join("t.xml"), src).expect("write");
    let (code, stdout, stderr) = run_in(dir.path(), &["check", "t.xml"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(
        stdout.contains("unexpected text `ab<ééé` inside <workcell>"),
        "{stdout}"
    );
    // The underline covers the text as written: 14 characters, `ab&lt;ééé`.
    assert!(
        stdout.contains(&format!("│{}{}", " ".repeat(37), "─".repeat(4))),
        "{stdout}"
    );
}

/// Regression: an XML error at a multi-byte character got a one-byte span (a crash in
/// rendering), and its message showed the byte as Latin-1 (`Ã` for `é`).
#[test]
fn xml_error_at_an_accented_character_is_reported_not_a_crash() {
    let dir = tempfile::tempdir().expect("tempdir");
    let src = "<task name=\"t\" format=\"1\"><workcell><position id=\"a\" x=é/></workcell></task>";
    std::fs::write(dir.path().join("t.xml"), src).expect("write");
    let (code, stdout, stderr) = run_in(dir.path(), &["check", "t.xml"]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stdout.contains("not start with 'é'"), "{stdout}");
    assert!(!stdout.contains('Ã'), "{stdout}");
}

/// Regression: the human renderer indexed the whole source once per diagnostic, so a
/// large model with many errors took minutes (2,000 errors in a 1 MB file: 5.5 min).
#[test]
fn thousands_of_errors_render_quickly() {
    let (_, xml, _) = flexteam(&["new", "palletizing", "--bottles", "2000"]);
    // Without its edges every lid is unordered with its bottle: one E203 per pallet place.
    let xml: String = xml
        .lines()
        .filter(|l| !l.contains("<edge "))
        .map(|l| format!("{l}\n"))
        .collect();
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("big.xml"), xml).expect("write");
    let start = std::time::Instant::now();
    let (code, stdout, _) = run_in(dir.path(), &["check", "big.xml"]);
    let took = start.elapsed();
    assert_eq!(code, 1);
    assert!(stdout.ends_with("big.xml: invalid: 2000 errors, 0 warnings\n"));
    assert!(took.as_secs() < 60, "took {took:?}");
}

/// Regression: a 20,000-character line was quoted in full, with two underline rows as
/// long; a line that long is now named, not shown.
#[test]
fn huge_lines_are_not_quoted() {
    let (_, stdout, _) = flexteam(&["check", "tests/bad-models/huge-attribute-value.xml"]);
    assert!(stdout.len() < 2_000, "{} bytes", stdout.len());
    assert!(stdout.contains("too long to show"));
}

/// Regression: `--format json` left a file it could not read out of the array, so that a
/// script saw fewer files than it gave, and the reason only on stderr.
#[test]
fn an_unreadable_file_is_in_the_json_with_code_e000() {
    let (code, stdout, _) = flexteam(&[
        "check",
        "--format",
        "json",
        "no-such-model.xml",
        "examples/palletizing.xml",
        "tests/bad-models/cycle.xml",
    ]);
    assert_eq!(code, 2, "the worst status: a file could not be read");
    let items: Vec<serde_json::Value> = serde_json::from_str(&stdout).expect("json");
    let first = &items[0];
    assert_eq!(
        (
            first["file"].as_str(),
            first["severity"].as_str(),
            first["code"].as_str(),
            first["line"].as_u64(),
            first["column"].as_u64(),
            first["path"].as_str()
        ),
        (
            Some("no-such-model.xml"),
            Some("error"),
            Some("E000"),
            Some(1),
            Some(1),
            Some("/")
        )
    );
    assert!(
        first["message"]
            .as_str()
            .is_some_and(|m| m.contains("cannot read no-such-model.xml")),
        "{first}"
    );
    assert!(
        items
            .iter()
            .any(|d| d["file"] == "tests/bad-models/cycle.xml" && d["code"] == "E201"),
        "the other files are still checked: {stdout}"
    );
}

#[test]
fn byte_order_mark_does_not_shift_columns() {
    let (_, stdout, _) = flexteam(&["check", "--format", "json", "tests/bad-models/utf8-bom.xml"]);
    let items: Vec<serde_json::Value> = serde_json::from_str(&stdout).expect("json");
    assert_eq!(
        (items[0]["line"].as_u64(), items[0]["column"].as_u64()),
        (Some(16), Some(3))
    );
}

#[test]
fn crlf_does_not_shift_columns() {
    let (_, stdout, _) = flexteam(&[
        "check",
        "--format",
        "json",
        "tests/bad-models/crlf-line-endings.xml",
    ]);
    let items: Vec<serde_json::Value> = serde_json::from_str(&stdout).expect("json");
    let src = std::fs::read_to_string(root().join("tests/bad-models/crlf-line-endings.xml"))
        .expect("read");
    let line = src.lines().nth(31).expect("line 32");
    let col = line.find("lid-in-3").expect("lid-in-3") + 1;
    assert_eq!(items[1]["code"], "E105");
    assert_eq!(
        (items[1]["line"].as_u64(), items[1]["column"].as_u64()),
        (Some(32), Some(col as u64))
    );
}

/// Regression: the errors of the journal and of the cell file ended with their cause, and
/// the binary prints the chain of causes, so the cause came twice ("Is a directory (os
/// error 21): Is a directory (os error 21)", SQLite's reason after the advice).
#[test]
fn an_unusable_journal_or_cell_file_gives_its_reason_once() {
    let dir = tempfile::tempdir().expect("tempdir");
    let folder = dir.path().to_str().expect("UTF-8 path");
    let missing = dir.path().join("missing.toml");
    let missing = missing.to_str().expect("UTF-8 path");
    let task = root().join("examples/palletizing.xml");
    let task = task.to_str().expect("UTF-8 path");
    let binary = dir.path().join("binary.toml");
    std::fs::write(&binary, b"name = \"a\"\n\xff\xfe").expect("write");
    let binary = binary.to_str().expect("UTF-8 path");
    // Sparse: no disk is used for its 17 MiB.
    let huge = dir.path().join("huge.toml");
    std::fs::File::create(&huge)
        .and_then(|f| f.set_len(17 * 1024 * 1024))
        .expect("sparse file");
    let huge = huge.to_str().expect("UTF-8 path");
    for (args, reason, advice) in [
        (
            vec!["run", task, "--journal", folder],
            "unable to open database file",
            "check that its folder exists",
        ),
        (
            vec!["agent", "virtual-cell", "--cell", folder, task],
            "is a folder",
            "give the path of a cell file",
        ),
        (
            vec!["agent", "virtual-cell", "--cell", missing, task],
            "No such file or directory",
            "missing.toml",
        ),
        (
            vec!["agent", "virtual-cell", "--cell", binary, task],
            "invalid byte at offset 11",
            "save it as UTF-8",
        ),
        (
            vec!["agent", "virtual-cell", "--cell", huge, task],
            "larger than the 16 MiB a cell file may have",
            "is it the right file?",
        ),
    ] {
        let (code, _, err) = flexteam(&args);
        assert_ne!(code, 0, "{args:?}: {err}");
        assert_eq!(err.matches(reason).count(), 1, "{args:?}: {err}");
        assert!(err.contains(advice), "{args:?}: {err}");
    }
}

/// Regression: with `--force`, `simulate task.xml --trace task.xml` replaced the model by
/// its trace and `replay --report TRACE` the trace by its report; `--trace F --report F`
/// wrote the trace, then failed on the report, leaving a file behind a failed command.
#[test]
fn an_output_that_would_replace_an_input_or_another_output_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("task.xml"), example("palletizing.xml")).expect("write");
    let (code, _, err) = run_in(dir.path(), &["simulate", "task.xml", "--trace", "t.jsonl"]);
    assert_eq!(code, 0, "{err}");
    for (args, says) in [
        (
            vec!["simulate", "task.xml", "--trace", "task.xml", "--force"],
            "--trace task.xml would replace task.xml",
        ),
        (
            vec![
                "simulate", "task.xml", "--trace", "./o.out", "--report", "o.out",
            ],
            "--trace and --report name the same file",
        ),
        (
            vec![
                "replay", "task.xml", "t.jsonl", "--report", "t.jsonl", "--force",
            ],
            "--report t.jsonl would replace t.jsonl",
        ),
    ] {
        let (code, _, err) = run_in(dir.path(), &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("task.xml")).expect("kept"),
        example("palletizing.xml")
    );
    assert!(!dir.path().join("o.out").exists());
    assert!(
        std::fs::read_to_string(dir.path().join("t.jsonl"))
            .expect("kept")
            .starts_with("{\"t\":0")
    );
}

/// Regression: `export`, `import`, `conditions` and `bench` with `-o INPUT --force` replaced
/// their input by their output (the task model by its DOT graph, the data set by the model),
/// also through another path, a symbolic link or a hard link; and `run --trace J --journal
/// J --force` wrote the trace over the run journal, losing every run it held.
#[test]
fn no_command_writes_over_the_file_it_reads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path();
    std::fs::write(p.join("task.xml"), example("palletizing.xml")).expect("write");
    std::fs::hard_link(p.join("task.xml"), p.join("hard.xml")).expect("hard link");
    std::os::unix::fs::symlink(p.join("task.xml"), p.join("soft.xml")).expect("symlink");
    let in2 = "3\n1\n2\n3\n1,2\n2,3\n-1,-1\n";
    std::fs::write(p.join("g.IN2"), in2).expect("write");
    std::fs::create_dir(p.join("sub")).expect("mkdir");
    for args in [
        vec![
            "export", "--to", "dot", "task.xml", "-o", "task.xml", "--force",
        ],
        vec![
            "export",
            "--to",
            "graphml",
            "task.xml",
            "-o",
            "./sub/../task.xml",
            "--force",
        ],
        vec![
            "export", "--to", "mermaid", "task.xml", "-o", "soft.xml", "--force",
        ],
        vec![
            "export", "--to", "dot", "task.xml", "-o", "hard.xml", "--force",
        ],
        vec!["conditions", "task.xml", "-o", "task.xml", "--force"],
        vec!["import", "salbp", "g.IN2", "-o", "g.IN2", "--force"],
        vec![
            "bench",
            "task.xml",
            "--seeds",
            "1",
            "--markdown",
            "task.xml",
            "--force",
        ],
    ] {
        let (code, _, err) = run_in(p, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("which this command reads"), "{args:?}: {err}");
    }
    let (_, _, err) = run_in(p, &["conditions", "task.xml", "-o", "task.xml", "--force"]);
    assert!(err.contains("or give --in-place"), "{err}");
    assert_eq!(
        std::fs::read_to_string(p.join("task.xml")).expect("kept"),
        example("palletizing.xml")
    );
    assert_eq!(std::fs::read_to_string(p.join("g.IN2")).expect("kept"), in2);
    let (code, _, err) = run_in(
        p,
        &[
            "run",
            "task.xml",
            "--journal",
            "j.sqlite",
            "--trace",
            "j.sqlite",
            "--force",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("the run journal j.sqlite and --trace name the same file"),
        "{err}"
    );
    assert!(!p.join("j.sqlite").exists(), "nothing was journaled");
}

/// Regression: every output was renamed over whatever its name was: a link became a plain
/// file (the file it named kept its old text), a device node a regular file, and a
/// read-only model was rewritten by `--in-place`.
#[cfg(unix)]
#[test]
fn links_are_written_through_and_read_only_files_and_devices_are_refused() {
    use std::os::unix::fs::{PermissionsExt, symlink};
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path();
    std::fs::write(p.join("real.xml"), "old").expect("write");
    symlink("real.xml", p.join("link.xml")).expect("link");
    let (code, _, err) = run_in(
        p,
        &[
            "new",
            "palletizing",
            "--bottles",
            "1",
            "-o",
            "link.xml",
            "--force",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(p.join("link.xml"))
            .expect("link")
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(p.join("real.xml"))
            .expect("real")
            .contains("<task")
    );

    symlink("nowhere.xml", p.join("dangling.xml")).expect("link");
    std::fs::write(p.join("ro.xml"), example("palletizing.xml")).expect("write");
    std::fs::set_permissions(p.join("ro.xml"), std::fs::Permissions::from_mode(0o444))
        .expect("chmod");
    for (args, says) in [
        (
            vec!["new", "palletizing", "--bottles", "1", "-o", "dangling.xml"],
            "is a link to nowhere.xml, which does not exist",
        ),
        (
            vec![
                "new",
                "palletizing",
                "--bottles",
                "1",
                "-o",
                "/dev/null",
                "--force",
            ],
            "is a device or a pipe, not a file",
        ),
        (
            vec!["conditions", "--in-place", "ro.xml"],
            "ro.xml is read-only",
        ),
    ] {
        let (code, _, err) = run_in(p, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(p.join("ro.xml")).expect("kept"),
        example("palletizing.xml")
    );
    assert!(!p.join("nowhere.xml").exists());
}

/// Regression: `simulate --trace nodir/x.jsonl` ran the whole task (4.8 s on 20,000
/// bottles) and only then said "No such file or directory"; the run was lost. An output in
/// a folder that does not exist is refused before anything runs, with the folder named.
#[test]
fn an_output_in_a_missing_folder_is_refused_before_the_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path();
    std::fs::write(p.join("palletizing.xml"), example("palletizing.xml")).expect("write");
    std::fs::write(p.join("file"), "").expect("write");
    for (args, says) in [
        (
            vec!["simulate", "palletizing.xml", "--trace", "nodir/x.jsonl"],
            "cannot write nodir/x.jsonl: the folder nodir does not exist; create it first",
        ),
        (
            vec!["simulate", "palletizing.xml", "--report", "a/b/r.html"],
            "the folder a/b does not exist",
        ),
        (
            vec!["new", "palletizing", "--bottles", "1", "-o", "file/m.xml"],
            "cannot write file/m.xml: file is not a folder",
        ),
    ] {
        let (code, out, err) = run_in(p, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!out.contains("completed"), "{args:?} ran: {out}");
    }
    assert_eq!(listing(p), ["file", "palletizing.xml"]);
}

/// Regression: the size limits held for regular files only; `check /dev/zero` read until
/// memory ran out (7 GB in 10 s).
#[cfg(unix)]
#[test]
fn an_endless_input_is_refused_at_its_limit() {
    let (code, _, err) = flexteam(&[
        "simulate",
        "examples/palletizing.xml",
        "--scenario",
        "/dev/zero",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("/dev/zero goes on past the 16 MiB a scenario file may have"),
        "{err}"
    );
}

/// Regression: a named pipe that nobody writes to was waited for forever (`mkfifo p;
/// flexteam check p`); one that a program writes to is read as any input.
#[cfg(unix)]
#[test]
fn a_named_pipe_nobody_writes_to_is_refused_not_waited_for_forever() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pipe = dir.path().join("pipe.xml");
    let made = std::process::Command::new("mkfifo").arg(&pipe).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
    let shown = pipe.display().to_string();
    let (code, _, err) = flexteam(&["check", &shown]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("cannot read {shown}")) && err.contains("no program wrote to"),
        "{err}"
    );
    let writer = {
        let pipe = pipe.clone();
        std::thread::spawn(move || std::fs::write(pipe, example("palletizing.xml")))
    };
    let (code, out, err) = flexteam(&["check", &shown]);
    writer.join().expect("writer").expect("written");
    assert_eq!(
        (code, out.trim()),
        (0, format!("{shown}: valid").as_str()),
        "{err}"
    );
}

/// Regression: what an agent of the run would refuse was found by the agent, after the
/// run had been journaled and had started its agents, and the run then waited for it
/// forever; an agent of a robot the cell does not have waited without a word.
#[test]
fn a_run_refuses_before_it_starts_what_its_agents_would_refuse() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path();
    std::fs::write(p.join("task.xml"), example("palletizing.xml")).expect("write");
    std::fs::write(p.join("keep.jsonl"), "mine").expect("write");
    std::fs::write(p.join("bad.toml"), "[virtual]\nscenario = \"gone.toml\"\n").expect("write");
    std::fs::write(p.join("magic.toml"), "strategy = \"magic\"\n").expect("write");
    // Regression: a cell name or robot id of 66,000 characters, or an operation id as long,
    // aborted the run inside Zenoh (its keys outgrew a 64 KiB batch).
    // Review: with nobody in the virtual cell, operations of capability 0 kept a run
    // waiting for ever (a virtual cell does not stall).
    std::fs::write(p.join("nobody.toml"), "[virtual]\nhumans = 0\n").expect("write");
    std::fs::write(
        p.join("cap0.xml"),
        example("palletizing.xml").replace(
            r#"<operation id="lid-1" "#,
            r#"<operation id="lid-1" capability="0" "#,
        ),
    )
    .expect("write");
    let long = "a".repeat(66_000);
    std::fs::write(p.join("long.toml"), format!("name = \"{long}\"\n")).expect("write");
    std::fs::write(p.join("longrobot.toml"), format!("robots = [\"{long}\"]\n")).expect("write");
    std::fs::write(
        p.join("longop.xml"),
        example("palletizing.xml").replace("\"lid-4\"", &format!("\"lid-4{long}\"")),
    )
    .expect("write");
    // Regression: an address that cannot be listened on was taken for a cell in use by
    // another run, and told with a path into Zenoh's source.
    std::fs::write(
        p.join("udp.toml"),
        "name = \"udp\"\n[network]\nlisten = [\"udp/127.0.0.1:17698\"]\n[virtual]\n",
    )
    .expect("write");
    for (args, says) in [
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--cell",
                "udp.toml",
            ],
            "cannot open the cell's hub on udp/127.0.0.1:17698 (zenoh: opening the Zenoh session: Unicast not supported for udp protocol): give [network] listen in the cell file endpoints this machine can listen on",
        ),
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--trace",
                "keep.jsonl",
            ],
            "keep.jsonl already exists",
        ),
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--cell",
                "bad.toml",
            ],
            "the scenario that cell file bad.toml names: cannot read",
        ),
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--monitor",
                "0.0.0.0:0",
            ],
            "without --token",
        ),
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--cell",
                "magic.toml",
            ],
            "cell file magic.toml: unknown strategy `magic`: a run uses `memory`",
        ),
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--cell",
                "long.toml",
            ],
            "cell name is 66000 bytes long; a name may have at most 255",
        ),
        (
            vec![
                "run",
                "task.xml",
                "--journal",
                "j.sqlite",
                "--cell",
                "longrobot.toml",
            ],
            "robot is 66000 bytes long",
        ),
        (
            vec![
                "run",
                "cap0.xml",
                "--journal",
                "j.sqlite",
                "--cell",
                "nobody.toml",
            ],
            "cap0.xml leaves lid-1 to the people (capability 0), and the virtual cell of cell file nobody.toml has none",
        ),
        (
            vec!["run", "longop.xml", "--journal", "j.sqlite"],
            "the operation `lid-4aaaa",
        ),
        (
            vec!["agent", "hardware", "--virtual-cell", "--robot", "r9"],
            "robot `r9` is not in the cell",
        ),
        (
            vec!["agent", "coordinator", "task.xml", "--robot", "r9"],
            "robot `r9` is not in the cell",
        ),
    ] {
        let (code, _, err) = run_in(p, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!err.contains(".rs:"), "{args:?}: {err}");
    }
    assert!(!p.join("j.sqlite").exists(), "no run was journaled");
    assert_eq!(
        std::fs::read_to_string(p.join("keep.jsonl")).expect("kept"),
        "mine"
    );
}

/// Regressions: bad option values that were taken: a seed range past the largest seed
/// wrapped round to 0, `--time-unit-s 1e308` wrote `robot-duration-s="inf"` under "wrote",
/// and `bench --scale` ignored `--strategies`.
#[test]
fn option_values_that_cannot_work_are_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("inf.xml");
    std::fs::write(dir.path().join("g.IN2"), "3\n1\n2\n3\n1,2\n2,3\n-1,-1\n").expect("write");
    let graph = dir.path().join("g.IN2");
    for (args, says) in [
        (
            vec![
                "simulate",
                "examples/palletizing.xml",
                "--seed",
                "18446744073709551615",
                "--runs",
                "2",
            ],
            "would go past the largest seed",
        ),
        (
            vec![
                "import",
                "salbp",
                graph.to_str().expect("UTF-8"),
                "--time-unit-s",
                "1e308",
                "-o",
                out.to_str().expect("UTF-8"),
            ],
            "at --time-unit-s 1e308 its longest task takes inf s, longer than the 1e6 s (about 11 days) an operation may take",
        ),
        (
            vec!["bench", "--scale", "10", "--strategies", "paper"],
            "cannot be used with",
        ),
    ] {
        let (code, _, err) = flexteam(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!out.exists());
}

/// Regression: a position at x = 1e308 (valid, with a reach warning) overflowed the
/// checker's grid of neighbouring positions (a panic in debug builds), and `schedule`
/// then named the operation by its index ("operation 0 has duration inf").
#[test]
fn a_position_at_the_edge_of_the_numbers_is_checked_and_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let far = example("palletizing.xml").replace(
        r#"<position id="pallet-1" x="0.55" y="-0.05"/>"#,
        r#"<position id="pallet-1" x="1e308" y="-0.05"/>"#,
    );
    std::fs::write(dir.path().join("far.xml"), far).expect("write");
    let (code, out, err) = run_in(dir.path(), &["check", "far.xml"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("W301"), "{out}");
    let (code, _, err) = run_in(dir.path(), &["schedule", "far.xml", "--agents", "1"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("operation `bottle-1` would take inf s"),
        "{err}"
    );
}

/// Regression: a cell with no scenario and `verify_max_age_s = 3` was told that its
/// scenario gave robot `r1` verify_max_age_s = 0: the robots made up for a cell without a
/// scenario file were taken for the scenario's. Only a scenario file's own robots count.
#[test]
fn the_verification_age_note_names_only_what_a_scenario_file_says() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path();
    std::fs::write(p.join("task.xml"), example("palletizing.xml")).expect("write");
    // An existing trace file ends the run right after the note, before any network.
    std::fs::write(p.join("keep.jsonl"), "mine").expect("write");
    std::fs::write(
        p.join("plain.toml"),
        "verify_max_age_s = 3\n[virtual]\nhumans = 1\n",
    )
    .expect("write");
    std::fs::write(
        p.join("team.toml"),
        "[[robot]]\nid = \"arm\"\nverify_max_age_s = 1\n[[human]]\nid = \"h1\"\n",
    )
    .expect("write");
    std::fs::write(
        p.join("scenario.toml"),
        "verify_max_age_s = 3\n[virtual]\nscenario = \"team.toml\"\n",
    )
    .expect("write");
    let run = |cell: &str| {
        let (code, _, err) = run_in(
            p,
            &[
                "run",
                "task.xml",
                "--cell",
                cell,
                "--journal",
                "j.sqlite",
                "--trace",
                "keep.jsonl",
            ],
        );
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("keep.jsonl already exists"), "{err}");
        err
    };
    let err = run("plain.toml");
    assert!(!err.contains("note:"), "{err}");
    let err = run("scenario.toml");
    assert!(
        err.contains("note: the virtual cell's scenario gives its robot `arm` verify_max_age_s = 1, which a run does not use: its coordinators use the cell file's verify_max_age_s (3)"),
        "{err}"
    );
}

/// Regression: `[network] listen = []` and `connect = []` were taken; the agents never met
/// and the run waited for its hardware agent for ever, deaf to SIGTERM. A cell of 5000
/// robots started 5000 hardware agents.
#[test]
fn a_cell_file_with_no_endpoints_or_too_many_robots_is_refused_before_the_run() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path();
    std::fs::write(p.join("task.xml"), example("palletizing.xml")).expect("write");
    let many: Vec<String> = (0..5000).map(|i| format!("\"r{i}\"")).collect();
    for (text, says) in [
        (
            "[network]\nlisten = []\n[virtual]\n".to_string(),
            "cell file c.toml: [network] listen = []: give at least one endpoint",
        ),
        (
            "[network]\nconnect = []\n[virtual]\n".to_string(),
            "cell file c.toml: [network] connect = []: give at least one endpoint",
        ),
        (
            format!("robots = [{}]\n[virtual]\n", many.join(", ")),
            "`robots` names 5000 robots: a cell may have at most 1000",
        ),
    ] {
        std::fs::write(p.join("c.toml"), &text).expect("write");
        let (code, _, err) = run_in(
            p,
            &[
                "run",
                "task.xml",
                "--cell",
                "c.toml",
                "--journal",
                "j.sqlite",
            ],
        );
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(says), "{err}");
    }
    assert!(!p.join("j.sqlite").exists(), "no run was journaled");
}
