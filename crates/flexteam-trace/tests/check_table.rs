//! The checker against hand-written traces: the valid one, and one edit of it per kind of
//! violation, each with the exact violations (line and kind) it must report.

mod common;

use common::{VALID, model};
use flexteam_trace::{Kind, Options, Reported, check, check_with};

/// An edit of the valid trace; line numbers are those of the valid trace (1-based).
#[derive(Clone, Copy)]
enum Edit {
    Replace(usize, &'static str),
    Delete(usize),
    /// Insert before the line (one past the last line appends).
    Insert(usize, &'static str),
}

fn edited(edits: &[Edit]) -> String {
    let mut lines: Vec<Option<String>> = VALID.iter().map(|l| Some(l.to_string())).collect();
    let mut before: Vec<Vec<String>> = vec![Vec::new(); VALID.len() + 1];
    for e in edits {
        match *e {
            Edit::Replace(n, text) => lines[n - 1] = Some(text.to_string()),
            Edit::Delete(n) => lines[n - 1] = None,
            Edit::Insert(n, text) => before[n - 1].push(text.to_string()),
        }
    }
    let mut out = String::new();
    for (i, l) in lines.into_iter().enumerate() {
        for ins in &before[i] {
            out.push_str(ins);
            out.push('\n');
        }
        if let Some(l) = l {
            out.push_str(&l);
            out.push('\n');
        }
    }
    for ins in &before[VALID.len()] {
        out.push_str(ins);
        out.push('\n');
    }
    out
}

struct Case {
    name: &'static str,
    edits: Vec<Edit>,
    /// Exactly the violations expected, by line of the edited trace (0: run-wide) and kind.
    expect: &'static [(usize, Kind)],
    reported: Reported,
}

fn cases() -> Vec<Case> {
    use Edit::*;
    use Kind::*;
    fn case(name: &'static str, edits: &[Edit], expect: &'static [(usize, Kind)]) -> Case {
        Case {
            name,
            edits: edits.to_vec(),
            expect,
            reported: Reported::default(),
        }
    }
    vec![
        case("the valid trace", &[], &[]),
        case(
            "unknown extra fields are ignored",
            &[Replace(
                5,
                r#"{"t":2.0,"kind":"dispatch","agent":"robot-1","op":"move","belief_age_s":0.0,"note":{"any":[1,2]}}"#,
            )],
            &[],
        ),
        case(
            "a break while idle is fine",
            &[
                Insert(9, r#"{"t":6.0,"kind":"break_start","agent":"human-1"}"#),
                Insert(9, r#"{"t":7.0,"kind":"break_end","agent":"human-1"}"#),
            ],
            &[],
        ),
        case(
            "a stalled run that stops part way is consistent",
            &[
                Delete(12),
                Delete(13),
                Delete(14),
                Delete(15),
                Replace(
                    17,
                    r#"{"t":140.0,"kind":"end","completed":false,"stalled":true}"#,
                ),
            ],
            &[],
        ),
        case(
            "a line that is not JSON",
            &[Insert(3, "{not json")],
            &[(3, Parse)],
        ),
        case(
            "an unknown kind",
            &[Insert(
                3,
                r#"{"t":0.5,"kind":"teleport","agent":"robot-1"}"#,
            )],
            &[(3, Parse)],
        ),
        case(
            "a missing field",
            &[Insert(
                3,
                r#"{"t":0.5,"kind":"dispatch","agent":"robot-1"}"#,
            )],
            &[(3, Parse)],
        ),
        case(
            "a negative time",
            &[Replace(
                1,
                r#"{"t":-1.0,"kind":"start","task":"t","strategy":"paper","seed":1}"#,
            )],
            &[(1, Time)],
        ),
        case(
            "time goes back",
            &[Replace(
                7,
                r#"{"t":2.5,"kind":"place","agent":"robot-1","op":"move","object":"o1","position":"b"}"#,
            )],
            &[(7, Time)],
        ),
        case("no start", &[Delete(1)], &[(1, Start), (1, Start)]),
        case(
            "start is not first",
            &[Delete(1), Insert(3, VALID[0])],
            &[(1, Start), (2, Start)],
        ),
        case(
            "a trace of another task",
            &[Replace(
                1,
                r#"{"t":0.0,"kind":"start","task":"palletizing","strategy":"paper","seed":1}"#,
            )],
            &[(1, Start)],
        ),
        case("no end", &[Delete(17)], &[(16, End)]),
        case(
            "an event after the end",
            &[Insert(18, r#"{"t":15.0,"kind":"join","agent":"human-1"}"#)],
            &[(18, End)],
        ),
        case(
            "a pick while the hand is full",
            &[Insert(
                14,
                r#"{"t":12.0,"kind":"pick","agent":"robot-1","op":"lid","object":"lid-1","position":"c"}"#,
            )],
            &[(14, Pick)],
        ),
        case(
            "an object held by two agents",
            &[Insert(
                14,
                r#"{"t":12.0,"kind":"pick","agent":"human-1","op":"lid","object":"lid-1","position":"c"}"#,
            )],
            &[(14, HeldTwice)],
        ),
        case(
            "a place of an object the agent does not hold",
            &[Insert(
                16,
                r#"{"t":13.5,"kind":"place","agent":"human-1","op":"lid","object":"lid-1","position":"d"}"#,
            )],
            &[(16, Place)],
        ),
        case(
            "a stamp where nothing lies, and its consequences",
            &[Replace(
                9,
                r#"{"t":8.0,"kind":"stamp","agent":"human-1","op":"stamp","position":"d"}"#,
            )],
            // Nothing is stamped, so the robot's observation is premature and the goal is missed.
            &[(9, Stamp), (11, CompleteEarly), (17, Goal)],
        ),
        case(
            "a second stamp of a stamped object",
            &[Insert(
                10,
                r#"{"t":8.5,"kind":"stamp","agent":"human-1","op":"stamp","position":"b"}"#,
            )],
            &[(10, Stamp), (10, Effect)],
        ),
        case(
            "a physical event serving the wrong operation",
            &[Replace(
                9,
                r#"{"t":8.0,"kind":"stamp","agent":"human-1","op":"move","position":"b"}"#,
            )],
            &[(9, Effect), (11, CompleteEarly)],
        ),
        case(
            "a dispatch while the preconditions are false",
            &[
                Insert(
                    3,
                    r#"{"t":0.5,"kind":"dispatch","agent":"robot-1","op":"stamp"}"#,
                ),
                Insert(
                    3,
                    r#"{"t":0.9,"kind":"fail","agent":"robot-1","op":"stamp","reason":"nothing to stamp"}"#,
                ),
            ],
            &[(3, InvalidDispatch)],
        ),
        case(
            "a dispatch while executing another",
            &[Insert(
                13,
                r#"{"t":10.5,"kind":"dispatch","agent":"robot-1","op":"lid"}"#,
            )],
            &[(13, Busy)],
        ),
        case(
            "robot events without a dispatch",
            &[Delete(12)],
            &[(12, Undispatched), (13, Undispatched), (14, Undispatched)],
        ),
        Case {
            // The person reached for the lid as the robot took it: a lost race, which the
            // run does not count as a failed dispatch. Taking the person for a robot made
            // their own stamp and the `fail` undispatched.
            name: "a person who loses a race is still a person",
            edits: vec![Insert(
                14,
                r#"{"t":12.0,"kind":"fail","agent":"human-1","op":"lid","reason":"nothing to grasp"}"#,
            )],
            expect: &[],
            reported: Reported {
                failed_dispatches: Some(0),
                ..Reported::default()
            },
        },
        case(
            "a robot's fail without a dispatch",
            &[Insert(
                9,
                r#"{"t":6.0,"kind":"fail","agent":"robot-1","op":"stamp","reason":"nothing to grasp"}"#,
            )],
            &[(9, Undispatched)],
        ),
        case(
            "a fail by an agent that never joined is a robot's",
            &[Insert(
                9,
                r#"{"t":6.0,"kind":"fail","agent":"robot-2","op":"stamp","reason":"nothing to grasp"}"#,
            )],
            &[(9, Undispatched)],
        ),
        case(
            "a human acts after leaving",
            &[Insert(3, r#"{"t":0.5,"kind":"leave","agent":"human-1"}"#)],
            &[(10, Absent)],
        ),
        case(
            "a human acts before joining",
            &[
                Delete(2),
                Insert(10, r#"{"t":8.5,"kind":"join","agent":"human-1"}"#),
            ],
            &[(8, Absent)],
        ),
        case(
            "a human acts on a break",
            &[Insert(
                9,
                r#"{"t":7.0,"kind":"break_start","agent":"human-1"}"#,
            )],
            &[(10, Absent)],
        ),
        case(
            "an agent leaves holding an object",
            &[
                Insert(
                    16,
                    r#"{"t":13.5,"kind":"pick","agent":"human-1","op":"lid","object":"lid-1","position":"b"}"#,
                ),
                Insert(
                    17,
                    r#"{"t":14.0,"kind":"place","agent":"human-1","op":"lid","object":"lid-1","position":"b"}"#,
                ),
            ],
            // The pick serves `lid`, whose effects are done; and the place comes after the leave.
            &[(16, Effect), (17, Absent), (18, Absent), (18, Effect)],
        ),
        case(
            "an operation completed twice",
            &[Insert(12, VALID[10])],
            &[(12, CompleteTwice)],
        ),
        case(
            "a completion before the operation happened",
            &[
                Delete(11),
                Insert(
                    9,
                    r#"{"t":7.0,"kind":"complete","agent":"robot-1","op":"stamp","how":"observed"}"#,
                ),
            ],
            &[(9, CompleteEarly)],
        ),
        case(
            "a robot claims what a human did",
            &[Replace(
                11,
                r#"{"t":9.0,"kind":"complete","agent":"robot-1","op":"stamp","how":"executed"}"#,
            )],
            &[(11, Undispatched), (11, CompleteEarly)],
        ),
        case(
            "completed without the last operation",
            &[Delete(12), Delete(13), Delete(14), Delete(15)],
            &[(13, MissingComplete), (13, Goal)],
        ),
        case(
            "completed and stalled at once",
            &[Replace(
                17,
                r#"{"t":14.0,"kind":"end","completed":true,"stalled":true}"#,
            )],
            &[(17, StalledCompleted)],
        ),
        case(
            "unknown operation and position",
            &[
                Insert(
                    3,
                    r#"{"t":0.5,"kind":"dispatch","agent":"robot-1","op":"nope"}"#,
                ),
                Insert(
                    3,
                    r#"{"t":0.6,"kind":"fail","agent":"robot-1","op":"nope","reason":"?"}"#,
                ),
                Insert(
                    3,
                    r#"{"t":0.7,"kind":"sense","agent":"robot-1","camera":{"x":0,"y":0},"seen":[{"position":"zz","saw":"empty"}]}"#,
                ),
            ],
            &[(3, UnknownRef), (4, UnknownRef), (5, UnknownRef)],
        ),
        Case {
            name: "reported figures that disagree",
            edits: Vec::new(),
            expect: &[(0, ReportMismatch), (0, ReportMismatch)],
            reported: Reported {
                invalid_dispatches: Some(1),
                done_by: Some([("robot-1".to_string(), 3)].into_iter().collect()),
                ..Reported::default()
            },
        },
        Case {
            name: "reported figures that agree (from a RUN object)",
            edits: Vec::new(),
            expect: &[],
            reported: Reported::from_run(&serde_json::json!({
                "task": "t", "strategy": "paper", "seed": 1, "completed": true, "stalled": false,
                "done_by": {"robot-1": 2, "human-1": 1, "robot-2": 0},
                "failed_dispatches": 0, "invalid_dispatches": 0
            })),
        },
    ]
}

#[test]
fn table() {
    let m = model();
    let mut failures = Vec::new();
    for c in cases() {
        let text = edited(&c.edits);
        let options = Options {
            registry: None,
            reported: c.reported.clone(),
        };
        let report = check_with(&m.task, &m.conditions, &text, &options);
        let mut got: Vec<(usize, Kind)> =
            report.violations.iter().map(|v| (v.line, v.kind)).collect();
        let mut want: Vec<(usize, Kind)> = c.expect.to_vec();
        got.sort();
        want.sort();
        if got != want {
            failures.push(format!(
                "{}: expected {want:?}, got {got:?}\n{report}\n{text}",
                c.name
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn valid_trace_stats() {
    let m = model();
    let report = check(&m.task, &m.conditions, &common::valid_text());
    assert!(report.is_ok(), "{report}");
    let s = &report.stats;
    assert_eq!(s.dispatches, 2);
    assert_eq!(s.invalid_dispatches, 0);
    assert_eq!(s.images, 3);
    assert_eq!(s.seen_wrong, 0);
    assert_eq!(s.done_by["robot-1"], vec!["move", "lid"]);
    assert_eq!(s.done_by["human-1"], vec!["stamp"]);
    assert_eq!(s.completed, Some(true));
}

#[test]
fn wrong_perception_is_counted_not_a_violation() {
    let m = model();
    let text = edited(&[Edit::Replace(
        3,
        r#"{"t":1.0,"kind":"sense","agent":"robot-1","camera":{"x":0.3,"y":-0.3},"seen":[{"position":"a","saw":"lid","stamped":false},{"position":"c","saw":"unknown"}]}"#,
    )]);
    let report = check(&m.task, &m.conditions, &text);
    assert!(report.is_ok(), "{report}");
    assert_eq!(report.stats.seen_wrong, 1);
    assert_eq!(report.stats.seen_unknown, 1);
}

#[test]
fn messages_name_the_line_and_the_world() {
    let m = model();
    let text = edited(&[
        Edit::Insert(
            3,
            r#"{"t":0.5,"kind":"dispatch","agent":"robot-1","op":"stamp"}"#,
        ),
        Edit::Insert(
            3,
            r#"{"t":0.9,"kind":"fail","agent":"robot-1","op":"stamp","reason":"x"}"#,
        ),
    ]);
    let report = check(&m.task, &m.conditions, &text);
    let shown = report.to_string();
    assert!(shown.contains("line 3: [invalid-dispatch]"), "{shown}");
    assert!(
        shown.contains("a part on top at b (found empty)"),
        "{shown}"
    );
}

#[test]
fn an_empty_trace_has_no_end() {
    let m = model();
    let report = check(&m.task, &m.conditions, "");
    assert_eq!(
        report.violations.iter().map(|v| v.kind).collect::<Vec<_>>(),
        vec![Kind::End]
    );
}
