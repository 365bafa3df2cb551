//! The trace format: the spec's example reads, writes back in the spec's field order, and
//! bad lines are reported with their line numbers.

use flexteam_trace::{Body, Event, How, Saw, parse, parse_line, to_jsonl};

/// The example of simulation.md's "Trace" section, verbatim.
const SPEC_EXAMPLE: &str = r#"{"t":0.0,"kind":"start","task":"palletizing","strategy":"paper","seed":1}
{"t":0.0,"kind":"join","agent":"human-1"}
{"t":1.3,"kind":"sense","agent":"robot-1","camera":{"x":0.35,"y":-0.40},"seen":[{"position":"bottle-in-1","saw":"bottle","stamped":false}]}
{"t":3.0,"kind":"dispatch","agent":"robot-1","op":"bottle-1"}
{"t":4.1,"kind":"pick","agent":"robot-1","op":"bottle-1","object":"bottle-1","position":"bottle-in-1"}
{"t":6.0,"kind":"place","agent":"robot-1","op":"bottle-1","object":"bottle-1","position":"pallet-1"}
{"t":6.0,"kind":"complete","agent":"robot-1","op":"bottle-1","how":"executed"}
{"t":7.0,"kind":"fail","agent":"robot-1","op":"lid-1","reason":"nothing to grasp"}
{"t":8.2,"kind":"stamp","agent":"human-1","op":"stamp-1","position":"pallet-1"}
{"t":9.0,"kind":"complete","agent":"robot-1","op":"stamp-1","how":"observed"}
{"t":20.0,"kind":"leave","agent":"human-1"}
{"t":61.2,"kind":"end","completed":true,"stalled":false}
"#;

#[test]
fn the_spec_example_reads() {
    let lines = parse(SPEC_EXAMPLE).expect("the spec's example is a valid trace");
    assert_eq!(lines.len(), 12);
    assert_eq!(lines[2].line, 3);
    match &lines[2].event.body {
        Body::Sense { camera, seen, .. } => {
            assert_eq!((camera.x, camera.y), (0.35, -0.40));
            assert_eq!(seen[0].saw, Saw::Object("bottle".into()));
        }
        other => panic!("expected sense, got {other:?}"),
    }
    assert!(matches!(
        lines[9].event.body,
        Body::Complete {
            how: How::Observed,
            ..
        }
    ));
}

#[test]
fn writing_keeps_the_spec_field_order() {
    // Every example line but the sense (whose -0.40 prints as -0.4) comes back byte for byte.
    for raw in SPEC_EXAMPLE.lines().filter(|l| !l.contains("\"sense\"")) {
        let event = parse_line(1, raw).expect("valid line");
        assert_eq!(event.to_json_line().expect("writes"), raw);
    }
}

#[test]
fn round_trip() {
    let events: Vec<Event> = parse(SPEC_EXAMPLE)
        .expect("valid")
        .into_iter()
        .map(|l| l.event)
        .collect();
    let text = to_jsonl(&events).expect("writes");
    let again: Vec<Event> = parse(&text)
        .expect("valid")
        .into_iter()
        .map(|l| l.event)
        .collect();
    assert_eq!(events, again);
}

#[test]
fn breaks_are_known_kinds() {
    let e = parse_line(1, r#"{"t":30.0,"kind":"break_start","agent":"human-1"}"#).expect("valid");
    assert_eq!(e.body.kind(), "break_start");
    let e = parse_line(1, r#"{"t":50.0,"kind":"break_end","agent":"human-1"}"#).expect("valid");
    assert_eq!(
        e.to_json_line().expect("writes"),
        r#"{"t":50.0,"kind":"break_end","agent":"human-1"}"#
    );
}

#[test]
fn saw_empty_and_unknown() {
    let e = parse_line(
        1,
        r#"{"t":1,"kind":"sense","agent":"r","camera":{"x":0,"y":0},"seen":[{"position":"p","saw":"empty"},{"position":"q","saw":"unknown","stamped":false}]}"#,
    )
    .expect("valid; an integer t and a missing stamped are accepted");
    let Body::Sense { seen, .. } = e.body else {
        panic!("sense")
    };
    assert_eq!(seen[0].saw, Saw::Empty);
    assert!(!seen[0].stamped);
    assert_eq!(seen[1].saw, Saw::Unknown);
}

#[test]
fn errors_have_line_numbers() {
    let text = "{\"t\":0.0,\"kind\":\"start\",\"task\":\"t\",\"strategy\":\"paper\",\"seed\":1}\n\n{\"t\":1.0,\"kind\":\"warp\",\"agent\":\"r\"}\n";
    let err = parse(text).expect_err("unknown kind");
    assert_eq!(err.line, 3);
    assert!(
        err.to_string()
            .starts_with("line 3: unknown event kind `warp`"),
        "{err}"
    );
    for (line, want) in [
        ("[1,2]", "no `kind`"),
        (
            r#"{"kind":"end","completed":true,"stalled":false}"#,
            "no numeric `t`",
        ),
        (
            r#"{"t":1,"kind":"pick","agent":"r"}"#,
            "bad `pick` event: missing field `op`",
        ),
        (r#"{"t":1,"kind":5}"#, "`kind` must be a string"),
        ("nope", "not a JSON object"),
    ] {
        let err = parse_line(7, line).expect_err(line);
        assert_eq!(err.line, 7);
        assert!(err.message.contains(want), "{line}: {err}");
    }
}

/// Regression: a trace with `"t":1e307` replayed "ok", and `replay --report` then drew a
/// time axis that grew without end (1.6 GB in 15 s). A time no run reaches is refused.
#[test]
fn a_time_no_run_reaches_is_refused() {
    for t in ["1e307", "-1e307", "1e10", "1.7e308"] {
        let line = format!(r#"{{"t":{t},"kind":"end","completed":true,"stalled":false}}"#);
        let err = parse_line(4, &line).expect_err(t);
        assert_eq!(err.line, 4);
        assert!(err.message.contains("at most 1000000000"), "{t}: {err}");
    }
    let longest = r#"{"t":1e9,"kind":"end","completed":true,"stalled":false}"#;
    assert!(parse_line(1, longest).is_ok());
}
