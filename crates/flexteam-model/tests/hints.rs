//! Operation hints (durations `robot-duration-s`/`human-duration-s`, `capability`): read, checked, written back, kept by `conditions`.

use flexteam_model::model::Capability;
use flexteam_model::{
    Code, Registry, check_source, conditions::supplement, read::read, write::to_xml,
};

fn model(attrs: &str) -> String {
    format!(
        r##"<?xml version="1.0" encoding="UTF-8"?>
<task name="t" format="1">
  <workcell>
    <position id="a" x="0.3" y="0.0"/>
    <position id="b" x="0.5" y="0.0"/>
  </workcell>
  <object-types>
    <object-type id="part" color="#c83232" size="0.05"/>
  </object-types>
  <objects>
    <object id="p" type="part" at="a"/>
  </objects>
  <operations>
    <operation id="move" template="pick-and-place" object="p" from="a" to="b"{attrs}/>
  </operations>
</task>
"##
    )
}

fn codes(src: &str) -> Vec<Code> {
    check_source(src, &Registry::default())
        .diagnostics
        .iter()
        .map(|d| d.code)
        .collect()
}

#[test]
fn hints_are_read_and_survive_writing_and_conditions() {
    let src = model(r#" robot-duration-s="4.5" human-duration-s="0""#);
    assert_eq!(codes(&src), vec![]);
    let task = read(&src, &Registry::default()).task.expect("task");
    let op = &task.operations[0];
    assert_eq!(op.robot_duration_s, Some(4.5));
    assert_eq!(op.human_duration_s, Some(0.0));
    assert!(
        op.params.iter().all(|p| !p.name.ends_with("-s")),
        "hints are no template parameters"
    );
    let again = read(&to_xml(&task), &Registry::default())
        .task
        .expect("task");
    assert_eq!(again, task);
    let supplemented = supplement(&src, &Registry::default()).expect("valid");
    assert!(supplemented.contains(r#"robot-duration-s="4.5" human-duration-s="0">"#));
}

#[test]
fn a_negative_or_unreadable_duration_is_a_bad_number() {
    for bad in [
        r#" robot-duration-s="-1""#,
        r#" human-duration-s="fast""#,
        r#" robot-duration-s="NaN""#,
    ] {
        let src = model(bad);
        assert_eq!(codes(&src), vec![Code::BadNumber], "{bad}");
        let d = &check_source(&src, &Registry::default()).diagnostics[0];
        assert!(d.message.contains("seconds"), "{}", d.message);
        assert!(d.path.ends_with("-duration-s"), "{}", d.path);
    }
}

#[test]
fn a_misspelt_hint_is_an_unknown_attribute() {
    assert_eq!(
        codes(&model(r#" robot-duration="4""#)),
        vec![Code::UnknownAttribute]
    );
}

#[test]
fn capability_hints_are_read_and_written_back() {
    for (attr, want) in [
        ("robot-preferred", Capability::RobotPreferred),
        ("human-preferred", Capability::HumanPreferred),
        ("0", Capability::Weight(0.0)),
        ("2.5", Capability::Weight(2.5)),
    ] {
        let src = model(&format!(" capability=\"{attr}\""));
        assert_eq!(codes(&src), vec![], "{attr}");
        let task = read(&src, &Registry::default()).task.expect("task");
        assert_eq!(task.operations[0].capability, Some(want));
        let again = read(&to_xml(&task), &Registry::default())
            .task
            .expect("task");
        assert_eq!(again, task, "{attr}");
    }
    assert_eq!(Capability::RobotPreferred.weight(), 2.0);
    assert_eq!(Capability::HumanPreferred.weight(), 0.5);
}

#[test]
fn a_capability_out_of_range_or_misspelt_is_a_bad_value() {
    for bad in ["11", "-1", "robot", "NaN", ""] {
        let src = model(&format!(" capability=\"{bad}\""));
        assert_eq!(codes(&src), vec![Code::BadValue], "{bad:?}");
    }
}
