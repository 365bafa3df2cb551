//! The outputs of a tiny fixed bench: text and Markdown as snapshots, the JSON's shape, and the HTML page's self-containment.

use flexteam_bench::imported::{GraphRow, Imported, Timing, Yardsticks, graph_row};
use flexteam_bench::{Bench, Settings, TaskSource, html, json, render, tables};
use flexteam_sim::RunReport;
use flexteam_sim::report::{DoneBy, RobotTime};

fn run(strategy: &str, humans: usize, seed: u64, makespan: f64, sensor_ops: u64) -> RunReport {
    RunReport {
        task: "tiny".into(),
        strategy: strategy.into(),
        seed,
        robots: 1,
        humans,
        completed: true,
        stalled: false,
        makespan_s: makespan,
        operations: 2,
        done_by: DoneBy(vec![("robot-1".into(), 2)]),
        sensor_ops,
        images: sensor_ops,
        robot_time_s: RobotTime {
            executing: 6.0,
            sensing: sensor_ops as f64 * 0.75,
            idle: 0.0,
        },
        camera_travel_m: 0.5,
        failed_dispatches: 0,
        invalid_dispatches: 0,
        near_human_s: 0.0,
    }
}

fn runs() -> Vec<RunReport> {
    let mut v = Vec::new();
    for seed in 1..=3u64 {
        let s = seed as f64;
        v.push(run("paper", 0, seed, 20.0 + s, 12));
        v.push(run("memory", 0, seed, 12.0 + s, 4));
        v.push(run("oracle", 0, seed, 10.0 + s, 0));
        // With a human, paper stalls on seed 2 and memory's grasp fails once on seed 3.
        v.push(RunReport {
            stalled: seed == 2,
            completed: seed != 2,
            done_by: if seed == 2 {
                DoneBy(vec![("robot-1".into(), 0), ("human-1".into(), 1)])
            } else {
                DoneBy(vec![("robot-1".into(), 1), ("human-1".into(), 1)])
            },
            ..run(
                "paper",
                1,
                seed,
                if seed == 2 { 130.0 } else { 15.0 + s },
                30,
            )
        });
        v.push(RunReport {
            failed_dispatches: u64::from(seed == 3),
            done_by: DoneBy(vec![("robot-1".into(), 1), ("human-1".into(), 1)]),
            ..run("memory", 1, seed, 9.0 + s, 3)
        });
        v.push(RunReport {
            done_by: DoneBy(vec![("robot-1".into(), 1), ("human-1".into(), 1)]),
            ..run("oracle", 1, seed, 8.0 + s, 0)
        });
    }
    v
}

fn strategies() -> Vec<String> {
    ["paper", "memory", "oracle"].map(String::from).to_vec()
}

fn imported_row() -> GraphRow {
    let y = Yardsticks {
        operations: 2,
        edges: 1,
        agents: 2,
        critical_path_s: 7.0,
        total_work_s: 7.0,
        lower_bound_s: 7.0,
        list_schedule_s: 7.0,
    };
    let mut graph_runs = Vec::new();
    for seed in 1..=3u64 {
        graph_runs.push(RunReport {
            task: "TWO".into(),
            ..run("paper", 1, seed, 10.0 + seed as f64, 9)
        });
        graph_runs.push(RunReport {
            task: "TWO".into(),
            ..run("memory", 1, seed, 8.0 + seed as f64, 3)
        });
    }
    graph_row(
        "salbp/TWO.IN2",
        (1, 1),
        y,
        (132.0, 3621.0),
        &graph_runs,
        &strategies(),
    )
}

fn bench(imported: bool) -> Bench {
    Bench {
        settings: Settings {
            command: "flexteam bench tiny.xml --strategies paper,memory,oracle --humans 0,1 --seeds 3".into(),
            regenerate: "flexteam bench tiny.xml --strategies paper,memory,oracle --humans 0,1 --seeds 3 --markdown b.md --force".into(),
            tasks: vec![TaskSource {
                file: "tiny.xml".into(),
                task: "tiny".into(),
            }],
            strategies: strategies(),
            humans: vec![0, 1],
            robots: 1,
            seeds: 3,
            stall_after_s: 120.0,
            max_time_s: 3600.0,
        },
        tables: tables(&runs(), &strategies()),
        imported: imported.then(|| Imported {
            dir: "../shared/benchmarks".into(),
            timing: Timing {
                robot_hints: true,
                human_hints: true,
            },
            humans: vec![1],
            seeds: 3,
            strategies: strategies(),
            rows: vec![imported_row()],
        }),
    }
}

#[test]
fn text_tables() {
    insta::assert_snapshot!("text", render::text(&bench(true)));
}

#[test]
fn markdown_document() {
    insta::assert_snapshot!("markdown", render::markdown(&bench(true)));
}

#[test]
fn json_has_one_table_per_task_and_team_size() {
    let doc = json::document(&bench(true));
    let tables = doc["tables"].as_array().expect("tables");
    assert_eq!(tables.len(), 2);
    assert_eq!(tables[1]["humans"], 1);
    assert_eq!(tables[1]["seeds"], 3);
    let rows = tables[1]["rows"].as_array().expect("rows");
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["strategy"].as_str().expect("name"))
        .collect();
    assert_eq!(names, ["paper", "memory", "oracle"]);
    let paper = &rows[0];
    assert_eq!(paper["stalled"], 1);
    assert_eq!(paper["completed"], 2);
    // The stalled run had 1 of 2 operations done, but it did not complete: not early.
    assert_eq!(paper["ended_early"], 0);
    assert_eq!(paper["makespan_s"]["max"], 130);
    let memory = &rows[1];
    // memory 10, 11, 12 against paper 16, 130, 18: 0.625, 0.085, 0.667 -> 0.625.
    assert_eq!(memory["makespan_s"]["vs_paper"], 0.625);
    // 10/9, 11/10, 12/11 -> 1.1.
    assert_eq!(memory["makespan_s"]["vs_oracle"], 1.1);
    assert_eq!(memory["sensor_ops"]["vs_paper"], 0.1);
    assert_eq!(memory["stalled_vs_paper"], 0);
    assert!(memory["sensor_ops"].get("vs_oracle").is_none());
    // oracle failed no dispatch where memory's failed once: 1/0 is no finite ratio.
    assert_eq!(rows[1]["failed_dispatches"]["max"], 1);
    assert_eq!(rows[2]["sensor_ops"]["median"], 0);
    assert!(doc["settings"]["command"].as_str().is_some());
    let imp = &doc["imported"]["rows"][0];
    assert_eq!(imp["lower_bound_s"], 7);
    assert_eq!(imp["strategies"]["memory"]["vs_lower_bound"], 1.429);
    assert_eq!(imp["strategies"]["oracle"]["runs"], 0);
    assert!(imp["strategies"]["oracle"]["vs_lower_bound"].is_null());
    assert!(json::document(&bench(false)).get("imported").is_none());
}

#[test]
fn html_is_self_contained_and_has_a_box_plot_per_figure() {
    let page = html::document(&bench(true));
    assert!(page.starts_with("<!DOCTYPE html>"));
    for forbidden in [
        "<script", "http://", "https://", "<link", "@import", "url(http",
    ] {
        assert!(!page.contains(forbidden), "{forbidden}");
    }
    // Two tables, each with box plots of makespan, sensor ops, sensing time and the time
    // near people.
    assert_eq!(page.matches("<svg").count(), 8);
    assert_eq!(page.matches("<table").count(), 3);
    assert!(page.contains("memory: median 11.0"), "a box's tooltip");
    // The same bench gives the same page.
    assert_eq!(page, html::document(&bench(true)));
}

#[test]
fn user_text_is_escaped_in_html_and_markdown() {
    let mut b = bench(false);
    for t in &mut b.tables {
        t.task = "a<b>|c".into();
    }
    let page = html::document(&b);
    assert!(page.contains("a&lt;b&gt;|c") && !page.contains("a<b>"));
    let md = render::markdown(&b);
    assert!(md.contains("a<b>|c: 1 robot"), "headings keep the name");
}
