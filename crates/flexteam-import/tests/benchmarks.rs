//! Every published file in `shared/benchmarks/` imports into a model that `check` accepts,
//! with exactly the file's tasks and (deduplicated) precedence relations.
//!
//! The expected counts and edges are read here by a deliberately different, naive method
//! (whitespace tokens, not the importers' line grammar), so a parser bug cannot hide
//! behind the same bug in the test.

// A skipped check must be loud, and the timing is the point of one test.
#![allow(clippy::print_stderr)]

use flexteam_import::{Format, ImportOptions, hints, import};
use flexteam_model::Registry;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// `shared/` sits beside the repository checkout, locally and in CI.
fn bench_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "\n\n!!!!!! SKIPPED: {} is missing: the benchmark files were not checked !!!!!!\n",
            dir.display()
        );
        None
    }
}

/// Every data file, with its format, sorted by path.
fn files(dir: &Path) -> Vec<(PathBuf, Format)> {
    let mut out = Vec::new();
    for sub in ["salbp-scholl1993", "salbp-otto2013", "psplib-j30"] {
        let Ok(entries) = std::fs::read_dir(dir.join(sub)) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            let format = match p.extension().and_then(|x| x.to_str()) {
                Some("IN2") => Format::Salbp,
                Some("alb") => Format::Alb,
                Some("sm") => Format::Psplib,
                _ => continue,
            };
            out.push((p, format));
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The file's tasks (as their numbers) and its set of edges, counted naively.
struct Expected {
    tasks: BTreeSet<u64>,
    edges: BTreeSet<(u64, u64)>,
    times: Vec<u64>,
}

fn text(path: &Path) -> String {
    String::from_utf8_lossy(&std::fs::read(path).expect("read benchmark file")).into_owned()
}

fn expected_in2(src: &str) -> Expected {
    let tokens: Vec<&str> = src.split_whitespace().collect();
    let n: u64 = tokens[0].parse().expect("task count");
    let times = tokens[1..=n as usize]
        .iter()
        .map(|t| t.parse().expect("time"))
        .collect();
    let mut edges = BTreeSet::new();
    for t in &tokens[n as usize + 1..] {
        if *t == "-1,-1" {
            break;
        }
        let (a, b) = t.split_once(',').expect("pair");
        edges.insert((a.parse().expect("i"), b.parse().expect("j")));
    }
    Expected {
        tasks: (1..=n).collect(),
        edges,
        times,
    }
}

fn expected_alb(src: &str) -> Expected {
    let after = |tag: &str| src.split_once(tag).expect("tag").1;
    let n: u64 = after("<number of tasks>")
        .split_whitespace()
        .next()
        .expect("n")
        .parse()
        .expect("n");
    let times_block = after("<task times>").split('<').next().expect("times");
    let nums: Vec<u64> = times_block
        .split_whitespace()
        .map(|t| t.parse().expect("number"))
        .collect();
    let times = nums.chunks(2).map(|c| c[1]).collect();
    let rel = after("<precedence relations>")
        .split("<end>")
        .next()
        .expect("end");
    let edges = rel
        .split_whitespace()
        .map(|t| {
            let (a, b) = t.split_once(',').expect("pair");
            (a.parse().expect("i"), b.parse().expect("j"))
        })
        .collect();
    Expected {
        tasks: (1..=n).collect(),
        edges,
        times,
    }
}

fn expected_sm(src: &str) -> Expected {
    let section = |name: &str| {
        let body = src.split_once(name).expect("section").1;
        // Skip the rest of the heading's line, then the `jobnr.` column header.
        let body = body.splitn(3, '\n').nth(2).expect("header");
        body.split("****").next().expect("end").to_string()
    };
    let rows: Vec<Vec<u64>> = section("PRECEDENCE RELATIONS:")
        .lines()
        .map(|l| {
            l.split_whitespace()
                .map(|t| t.parse().expect("n"))
                .collect()
        })
        .filter(|r: &Vec<u64>| !r.is_empty())
        .collect();
    let n = rows.len() as u64;
    let mut edges = BTreeSet::new();
    for r in &rows {
        for &s in &r[3..] {
            if r[0] != 1 && s != n {
                edges.insert((r[0], s));
            }
        }
    }
    let times = section("REQUESTS/DURATIONS:")
        .lines()
        .filter(|l| !l.starts_with('-'))
        .filter_map(|l| {
            let t: Vec<u64> = l
                .split_whitespace()
                .map(|t| t.parse().expect("n"))
                .collect();
            (t.len() >= 3 && t[0] != 1 && t[0] != n).then(|| t[2])
        })
        .collect();
    Expected {
        tasks: (2..n).collect(),
        edges,
        times,
    }
}

fn expected(path: &Path, format: Format) -> Expected {
    let src = text(path);
    match format {
        Format::Salbp => expected_in2(&src),
        Format::Alb => expected_alb(&src),
        Format::Psplib => expected_sm(&src),
    }
}

fn number(id: &str) -> u64 {
    id.rsplit('-').next().expect("id").parse().expect("number")
}

fn options(path: &Path, durations: bool) -> ImportOptions {
    ImportOptions {
        name: path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        source: path
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        time_unit_s: 1.0,
        durations,
    }
}

#[test]
fn every_benchmark_file_imports_into_a_valid_model_with_the_files_counts() {
    let Some(dir) = bench_dir() else { return };
    let files = files(&dir);
    assert_eq!(files.len(), 10 + 3 + 5, "benchmark files: {files:?}");
    let registry = Registry::default();
    for (path, format) in &files {
        let name = path.display();
        let data = std::fs::read(path).expect("read");
        let (task, durations) =
            import(*format, &data, &options(path, false)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let xml = flexteam_model::write::to_xml(&task);
        let report = flexteam_model::check_source(&xml, &registry);
        assert!(report.is_valid(), "{name}: {:?}", report.diagnostics);
        assert!(
            report.diagnostics.is_empty(),
            "{name}: not even a warning expected: {:?}",
            report.diagnostics
        );

        let want = expected(path, *format);
        let ops: BTreeSet<u64> = task.operations.iter().map(|o| number(&o.id)).collect();
        assert_eq!(
            task.operations.len(),
            want.tasks.len(),
            "{name}: operations"
        );
        assert_eq!(ops, want.tasks, "{name}: operation numbers");
        let edges: BTreeSet<(u64, u64)> = task
            .edges
            .iter()
            .map(|e| (number(&e.from), number(&e.to)))
            .collect();
        assert_eq!(task.edges.len(), want.edges.len(), "{name}: edge count");
        assert_eq!(edges, want.edges, "{name}: edges");
        // And the same counts in the written file, as `check` reads it.
        assert_eq!(
            xml.matches("<operation ").count(),
            want.tasks.len(),
            "{name}"
        );
        assert_eq!(xml.matches("<edge ").count(), want.edges.len(), "{name}");
        let seconds: Vec<Option<f64>> = want.times.iter().map(|&t| Some(t as f64)).collect();
        assert_eq!(durations, seconds, "{name}: durations at 1 unit = 1 s");
    }
}

#[test]
fn scholl_has_297_tasks_and_imports_and_checks() {
    let Some(dir) = bench_dir() else { return };
    let path = dir.join("salbp-scholl1993/SCHOLL.IN2");
    let data = std::fs::read(&path).expect("read");
    let started = std::time::Instant::now();
    let (task, _) = import(Format::Salbp, &data, &options(&path, false)).expect("import");
    let xml = flexteam_model::write::to_xml(&task);
    let imported = started.elapsed();
    let report = flexteam_model::check_source(&xml, &Registry::default());
    let total = started.elapsed();
    assert_eq!(task.operations.len(), 297);
    assert!(report.is_valid() && report.diagnostics.is_empty());
    eprintln!("SCHOLL.IN2: import {imported:?}, import + check {total:?}");
}

/// The hints written into the XML read back, through the model reader, as the file's times.
#[test]
fn duration_hints_round_trip_on_every_file() {
    let Some(dir) = bench_dir() else { return };
    let registry = Registry::default();
    for (path, format) in files(&dir) {
        let data = std::fs::read(&path).expect("read");
        let (task, durations) = import(format, &data, &options(&path, true)).expect("import");
        let with = flexteam_model::write::to_xml(&hints::with_durations(task, &durations));
        let read = flexteam_model::load(&with, &registry).expect("loads");
        let want = expected(&path, format).times;
        assert_eq!(read.task.operations.len(), want.len());
        for (op, t) in read.task.operations.iter().zip(&want) {
            assert_eq!(op.robot_duration_s, Some(*t as f64), "{}", path.display());
            assert_eq!(op.human_duration_s, Some(*t as f64), "{}", path.display());
        }
    }
}

#[test]
fn models_with_duration_hints_pass_check() {
    let Some(dir) = bench_dir() else { return };
    let registry = Registry::default();
    for (path, format) in files(&dir) {
        let data = std::fs::read(&path).expect("read");
        let (task, durations) = import(format, &data, &options(&path, true)).expect("import");
        let with = flexteam_model::write::to_xml(&hints::with_durations(task, &durations));
        let report = flexteam_model::check_source(&with, &registry);
        assert!(
            report.is_valid() && report.diagnostics.is_empty(),
            "{}: {:?}",
            path.display(),
            report.diagnostics
        );
    }
}
