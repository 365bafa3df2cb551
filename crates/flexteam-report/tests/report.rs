//! The HTML report: a snapshot of a small one, its content, escaping, self-containment,
//! size limits, and timelines derived from traces.

mod common;

use flexteam_report::{
    ActivityKind, AgentKind, AgentRow, Error, MarkerKind, RunMetrics, Timeline, metrics_from_trace,
    render, render_trace, timeline_from_trace,
};
use flexteam_trace::Event;

fn events(trace: &str) -> Vec<Event> {
    flexteam_trace::parse(trace)
        .expect("valid trace")
        .into_iter()
        .map(|l| l.event)
        .collect()
}

/// Nothing in the page may reach outside it.
fn assert_self_contained(html: &str) {
    let lower = html.to_ascii_lowercase();
    for needle in [
        "http", "<script", "src=", "href=", "<link", "@import", "<iframe", "<img",
    ] {
        assert!(!lower.contains(needle), "the report contains `{needle}`");
    }
}

#[test]
fn snapshot_of_a_small_report() {
    let (timeline, metrics) = common::small();
    insta::assert_snapshot!("small", render(&timeline, &metrics));
}

#[test]
fn the_small_report_has_everything() {
    let (timeline, metrics) = common::small();
    let html = render(&timeline, &metrics);
    assert_self_contained(&html);
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<title>flexteam simulation: t (paper, seed 1)</title>"));
    for op in ["move", "lid", "stamp"] {
        assert!(
            html.contains(&format!("<td>{op}</td>")),
            "{op} missing from the table"
        );
        assert!(
            html.contains(&format!("<title>{op}: ")),
            "{op} missing from the chart's titles"
        );
    }
    for section in ["Metrics", "Who did what, when", "Who did which operation"] {
        assert!(html.contains(&format!("<h2>{section}</h2>")));
    }
    for kind in ActivityKind::ALL {
        assert!(html.contains(kind.name()), "legend lacks {}", kind.name());
    }
    assert!(html.contains("failed dispatch: robot-1\nlid: nothing to grasp at 7 s"));
    assert!(html.contains("Invalid dispatches"));
    // Regression: the page left out two figures of the RUN it draws.
    assert!(html.contains("<th>Time near people</th><td class=\"n\">0.5 s</td>"));
    assert!(html.contains("b&lt;1&gt; by robot-1 at 8.5 s after 3 failures"));
    // The failed attempt at lid does not count as robot-1 having done lid, the later one does.
    assert!(
        html.contains(
            "<td>lid</td><td>robot-1</td><td>9 s</td><td>12 s</td><td>3 s</td><td>1</td>"
        )
    );
}

#[test]
fn user_text_is_escaped() {
    let evil = "<script>alert('x')</script>";
    let (mut timeline, mut metrics) = common::small();
    metrics.task = evil.into();
    metrics.strategy = "\"><b>".into();
    metrics.done_by.insert(evil.into(), 1);
    timeline.agents.push(AgentRow {
        id: evil.into(),
        kind: AgentKind::Human,
    });
    for a in timeline.activities.iter_mut().filter(|a| a.label == "move") {
        a.label = format!("{evil}&\"");
    }
    for m in &mut timeline.markers {
        m.label = evil.into();
    }
    let html = render(&timeline, &metrics);
    assert_self_contained(&html);
    assert!(!html.contains("\"><b>"));
    assert!(html.contains("&quot;&gt;&lt;b&gt;"));
    assert!(html.contains("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;&amp;&quot;"));
}

#[test]
fn no_activity_no_agent() {
    let metrics = RunMetrics::default();
    let html = render(&Timeline::default(), &metrics);
    assert_self_contained(&html);
    assert!(html.contains("No agent took part in this run."));
    assert!(html.contains("No task operation was carried out."));
    let timeline = Timeline {
        agents: vec![AgentRow {
            id: "robot-1".into(),
            kind: AgentKind::Robot,
        }],
        ..Timeline::default()
    };
    let html = render(&timeline, &metrics);
    assert!(html.contains("No activity was recorded."));
    assert!(html.contains(">robot-1</text>"));
}

#[test]
fn one_and_ten_agents() {
    for n in [1, 10] {
        let (timeline, metrics) = common::large(n, 20);
        let html = render(&timeline, &metrics);
        assert_self_contained(&html);
        for a in 0..n {
            assert!(
                html.contains(&format!(">agent-{a}</text>")),
                "row of agent-{a}"
            );
        }
        // Every task operation (odd k: executing or human task) is drawn on its own.
        for k in (1..20).step_by(2) {
            assert!(html.contains(&format!("<title>op-0-{k}: ")), "op-0-{k}");
        }
    }
}

#[test]
fn ten_thousand_activities_stay_small() {
    let (timeline, metrics) = common::large(10, 1000);
    assert_eq!(timeline.activities.len(), 10_000);
    let html = render(&timeline, &metrics);
    assert_self_contained(&html);
    let rects = html.matches("<rect").count();
    // At most one bar per MIN_PX of width per row (6,000 px wide at most), plus stripes.
    assert!(rects <= 10 * 3000 + 100, "{rects} rects");
    let svg = &html[html.find("<svg").unwrap_or(0)..html.rfind("</svg>").unwrap_or(html.len())];
    assert!(svg.len() < 4_000_000, "svg of {} bytes", svg.len());
    // 10,000 operations in the table: folded, so the chart stays the first thing in view.
    assert!(html.contains("<details><summary>5000 operations"));

    // One agent, 10,000 sub-pixel activities: merged into a few hundred bars.
    let (timeline, metrics) = common::large(1, 10_000);
    let html = render(&timeline, &metrics);
    let rects = html.matches("<rect").count();
    assert!(rects < 3500, "{rects} rects for one row");
    assert!(html.contains("short activities of agent-0, merged at this zoom"));
}

#[test]
fn timeline_of_the_palletizing_trace() {
    let ev = events(&common::palletizing_trace());
    let t = timeline_from_trace(&ev);
    let ids: Vec<(&str, AgentKind)> = t.agents.iter().map(|a| (a.id.as_str(), a.kind)).collect();
    assert_eq!(
        ids,
        vec![("robot-1", AgentKind::Robot), ("human-1", AgentKind::Human)]
    );
    // Every agent's spans tile the run from 0 to the end without gap or overlap.
    for agent in ["robot-1", "human-1"] {
        let mut spans: Vec<_> = t.activities.iter().filter(|a| a.agent == agent).collect();
        spans.sort_by(|a, b| a.start.total_cmp(&b.start));
        let mut at = 0.0;
        for s in &spans {
            assert!(
                (s.start - at).abs() < 1e-9,
                "{agent}: gap or overlap at {at}: {s:?}"
            );
            at = s.end;
        }
        assert!((at - 50.0).abs() < 1e-9, "{agent} ends at {at}");
    }
    let find = |agent: &str, kind: ActivityKind, label: &str| {
        t.activities
            .iter()
            .find(|a| a.agent == agent && a.kind == kind && a.label == label)
            .map(|a| (a.start, a.end, a.failed))
    };
    assert_eq!(
        find("robot-1", ActivityKind::Sensing, "pallet-1"),
        Some((0.0, 0.8, false))
    );
    assert_eq!(
        find("robot-1", ActivityKind::Executing, "bottle-1"),
        Some((2.3, 5.8, false))
    );
    assert_eq!(
        find("robot-1", ActivityKind::Executing, "lid-1").map(|x| x.2),
        Some(true)
    );
    assert_eq!(
        find("human-1", ActivityKind::HumanTask, "lid-1"),
        Some((8.4, 10.5)).map(|(a, b)| (a, b, false))
    );
    assert_eq!(
        find("human-1", ActivityKind::Break, ""),
        Some((16.0, 30.0, false))
    );
    assert_eq!(
        find("human-1", ActivityKind::Absent, ""),
        Some((40.0, 50.0, false))
    );
    let kinds: Vec<MarkerKind> = t.markers.iter().map(|m| m.kind).collect();
    assert_eq!(
        kinds,
        vec![MarkerKind::Fail, MarkerKind::Observed, MarkerKind::Stall]
    );

    let m = metrics_from_trace(&ev, &t);
    assert_eq!(
        (m.task.as_str(), m.strategy.as_str(), m.seed),
        ("palletizing-stamped", "paper", 7)
    );
    assert!(m.stalled && !m.completed);
    assert_eq!(m.makespan_s, 50.0);
    assert_eq!(m.done_by["robot-1"], 2);
    assert_eq!(m.done_by["human-1"], 3);
    assert_eq!(m.failed_dispatches, Some(1));
    assert_eq!((m.robots, m.humans), (Some(1), Some(1)));
    let rt = m.robot_time_s.unwrap_or_default();
    assert!((rt.executing + rt.sensing + rt.idle - 50.0).abs() < 1e-9);
    assert_eq!(m.camera_travel_m, None);
}

#[test]
fn a_human_stamp_span_is_estimated_from_its_moves() {
    let trace = r#"{"t":0.0,"kind":"start","task":"t","strategy":"paper","seed":1}
{"t":1.0,"kind":"pick","agent":"human-1","op":"move","object":"o1","position":"a"}
{"t":3.5,"kind":"place","agent":"human-1","op":"move","object":"o1","position":"b"}
{"t":10.0,"kind":"stamp","agent":"human-1","op":"stamp","position":"b"}
{"t":12.0,"kind":"end","completed":true,"stalled":false}
"#;
    let t = timeline_from_trace(&events(trace));
    let stamp = t
        .activities
        .iter()
        .find(|a| a.label == "stamp")
        .map(|a| (a.start, a.end));
    assert_eq!(stamp, Some((7.5, 10.0)));
    let idle: Vec<(f64, f64)> = t
        .activities
        .iter()
        .filter(|a| a.kind == ActivityKind::Idle)
        .map(|a| (a.start, a.end))
        .collect();
    assert_eq!(idle, vec![(0.0, 1.0), (3.5, 7.5), (10.0, 12.0)]);
}

/// A person who finds the part stamped already writes a `fail` too (human-1 in stamping,
/// `oracle`, two people, seed 27). That made the person a robot's row, with their work
/// drawn as no human task, and one failed dispatch more than the run had.
#[test]
fn a_person_who_loses_a_race_is_still_a_persons_row() {
    let trace = r#"{"t":0.0,"kind":"start","task":"t","strategy":"oracle","seed":27}
{"t":0.0,"kind":"join","agent":"human-1"}
{"t":0.5,"kind":"dispatch","agent":"robot-1","op":"stamp"}
{"t":1.0,"kind":"pick","agent":"human-1","op":"move","object":"o1","position":"a"}
{"t":2.0,"kind":"fail","agent":"robot-1","op":"stamp","reason":"nothing to grasp"}
{"t":3.5,"kind":"place","agent":"human-1","op":"move","object":"o1","position":"b"}
{"t":4.0,"kind":"dispatch","agent":"robot-1","op":"stamp"}
{"t":6.0,"kind":"stamp","agent":"robot-1","op":"stamp","position":"b"}
{"t":6.0,"kind":"complete","agent":"robot-1","op":"stamp","how":"executed"}
{"t":6.1,"kind":"fail","agent":"human-1","op":"stamp","reason":"already stamped"}
{"t":7.0,"kind":"end","completed":true,"stalled":false}
"#;
    let ev = events(trace);
    let t = timeline_from_trace(&ev);
    let ids: Vec<(&str, AgentKind)> = t.agents.iter().map(|a| (a.id.as_str(), a.kind)).collect();
    assert_eq!(
        ids,
        vec![("robot-1", AgentKind::Robot), ("human-1", AgentKind::Human)]
    );
    assert!(
        t.activities.iter().any(|a| a.agent == "human-1"
            && a.kind == ActivityKind::HumanTask
            && a.label == "move"),
        "{:?}",
        t.activities
    );
    let m = metrics_from_trace(&ev, &t);
    assert_eq!(m.failed_dispatches, Some(1));
    assert_eq!((m.robots, m.humans), (Some(1), Some(1)));
}

#[test]
fn the_palletizing_report_from_its_trace() {
    let html = render_trace(&common::palletizing_trace()).expect("valid trace");
    assert_self_contained(&html);
    for op in ["bottle-1", "lid-1", "stamp-1", "bottle-2", "lid-2"] {
        assert!(html.contains(&format!("<td>{op}</td>")), "{op}");
    }
    assert!(html.contains("stalled at 50 s"));
    // Figures a trace cannot give are shown as unknown, not as zero.
    assert!(html.contains("<tr><th>Camera travel</th><td class=\"n\">–</td>"));
}

#[test]
fn bad_inputs_are_errors() {
    match render_trace(
        "{\"t\":0,\"kind\":\"start\",\"task\":\"t\",\"strategy\":\"s\",\"seed\":1}\nnope\n",
    ) {
        Err(Error::Trace(e)) => assert_eq!(e.line, 2),
        other => panic!("expected a trace error, got {other:?}"),
    }
    let err = RunMetrics::from_json(&serde_json::json!({"task": 3})).expect_err("not a RUN");
    assert!(
        err.to_string().starts_with("cannot read the run metrics"),
        "{err}"
    );
}

#[test]
fn metrics_from_the_spec_run_json() {
    let run = serde_json::json!({
      "task": "palletizing", "strategy": "paper", "seed": 1, "robots": 1, "humans": 1,
      "completed": true, "stalled": false, "makespan_s": 61.2,
      "operations": 5, "done_by": {"robot-1": 3, "human-1": 2},
      "sensor_ops": 17, "images": 17,
      "robot_time_s": {"executing": 20.1, "sensing": 18.0, "idle": 23.1},
      "camera_travel_m": 4.2,
      "failed_dispatches": 0, "invalid_dispatches": 0,
      "a_future_figure": [1, 2]
    });
    let m = RunMetrics::from_json(&run).expect("the spec's RUN reads");
    assert_eq!(m.makespan_s, 61.2);
    assert_eq!(m.done_by["robot-1"], 3);
    assert_eq!(m.robot_time_s.map(|r| r.idle), Some(23.1));
    let html = render(&Timeline::default(), &m);
    assert!(html.contains("executing 20.1 s (33 %) · sensing 18 s (29 %) · idle 23.1 s (38 %)"));
    assert!(html.contains("<span class=\"good\">0</span>"));
}

fn palletizing_model() -> (flexteam_model::Task, Vec<flexteam_model::Conditions>) {
    use flexteam_model::validate::{check, effective_conditions};
    let task = flexteam_model::generate::palletizing(2, true);
    let checked = check(&task, &flexteam_model::Registry::default());
    assert!(checked.is_valid(), "{:?}", checked.diagnostics);
    let conditions = effective_conditions(&task, &checked.generated.unwrap_or_default());
    (task, conditions)
}

#[test]
fn a_checked_trace_fills_in_the_model_figures() {
    let (task, conditions) = palletizing_model();
    let trace = common::palletizing_trace();
    assert!(flexteam_trace::check(&task, &conditions, &trace).is_ok());
    let html = flexteam_report::render_checked_trace(&task, &conditions, &trace).expect("valid");
    assert_self_contained(&html);
    assert!(html.contains("<tr><th>Operations</th><td class=\"n\">6</td>"));
    assert!(
        html.contains(
            "<tr><th>Invalid dispatches</th><td class=\"n\"><span class=\"good\">0</span>"
        )
    );
    assert!(!html.contains("Problems found"));
}

#[test]
fn a_checked_trace_shows_its_problems() {
    let (task, conditions) = palletizing_model();
    let mut trace = common::palletizing_trace();
    // The robot dispatches stamp-2 at the start, when pallet-2 is still empty.
    let at = trace.find('\n').map_or(0, |i| i + 1);
    trace.insert_str(
        at,
        "{\"t\":0.0,\"kind\":\"dispatch\",\"agent\":\"robot-1\",\"op\":\"stamp-2\"}\n\
         {\"t\":0.0,\"kind\":\"fail\",\"agent\":\"robot-1\",\"op\":\"stamp-2\",\"reason\":\"nothing there\"}\n",
    );
    let html = flexteam_report::render_checked_trace(&task, &conditions, &trace).expect("valid");
    assert!(
        html.contains("<h2 class=\"bad\">Problems found (1)</h2>"),
        "{html}"
    );
    assert!(html.contains("trace line 2: [invalid-dispatch] robot-1 dispatches `stamp-2`"));
    assert!(html.contains("<span class=\"bad\">1</span>"));
}
