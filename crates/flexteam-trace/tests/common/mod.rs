//! Shared fixtures: a small task with a move, a stamp and a lid, and a valid trace of it.

use flexteam_model::{Registry, ValidModel, load};

/// Part `o1` goes from `a` to `b`, is stamped there, and gets `lid-1` from `c` on top.
pub const TASK: &str = r##"<task name="t" format="1">
  <workcell>
    <robot id="robot-1" x="0" y="0" reach="0.85"/>
    <position id="a" x="0.30" y="-0.30"/>
    <position id="b" x="0.45" y="0.00"/>
    <position id="c" x="0.30" y="0.30"/>
    <position id="d" x="0.60" y="0.30"/>
  </workcell>
  <object-types>
    <object-type id="part" color="#e0a040" size="0.06"/>
    <object-type id="lid" color="#f0f0f0" size="0.05"/>
  </object-types>
  <objects>
    <object id="o1" type="part" at="a"/>
    <object id="lid-1" type="lid" at="c"/>
  </objects>
  <operations>
    <operation id="move" template="pick-and-place" object="o1" from="a" to="b"/>
    <operation id="stamp" template="stamp" object="o1" at="b"/>
    <operation id="lid" template="pick-and-place" object="lid-1" from="c" to="b"/>
  </operations>
  <precedence>
    <edge from="move" to="stamp"/>
    <edge from="stamp" to="lid"/>
  </precedence>
</task>"##;

pub fn model() -> ValidModel {
    match load(TASK, &Registry::default()) {
        Ok(m) => m,
        Err(e) => panic!("fixture task is invalid: {e}: {:?}", e),
    }
}

/// The robot moves the part, a human stamps it, the robot sees that and puts the lid on.
pub const VALID: &[&str] = &[
    r#"{"t":0.0,"kind":"start","task":"t","strategy":"paper","seed":1}"#,
    r#"{"t":0.0,"kind":"join","agent":"human-1"}"#,
    r#"{"t":1.0,"kind":"sense","agent":"robot-1","camera":{"x":0.3,"y":-0.3},"seen":[{"position":"a","saw":"part","stamped":false}]}"#,
    r#"{"t":2.0,"kind":"sense","agent":"robot-1","camera":{"x":0.45,"y":0.0},"seen":[{"position":"b","saw":"empty","stamped":false}]}"#,
    r#"{"t":2.0,"kind":"dispatch","agent":"robot-1","op":"move"}"#,
    r#"{"t":3.0,"kind":"pick","agent":"robot-1","op":"move","object":"o1","position":"a"}"#,
    r#"{"t":5.0,"kind":"place","agent":"robot-1","op":"move","object":"o1","position":"b"}"#,
    r#"{"t":5.0,"kind":"complete","agent":"robot-1","op":"move","how":"executed"}"#,
    r#"{"t":8.0,"kind":"stamp","agent":"human-1","op":"stamp","position":"b"}"#,
    r#"{"t":9.0,"kind":"sense","agent":"robot-1","camera":{"x":0.45,"y":0.0},"seen":[{"position":"b","saw":"part","stamped":true}]}"#,
    r#"{"t":9.0,"kind":"complete","agent":"robot-1","op":"stamp","how":"observed"}"#,
    r#"{"t":10.0,"kind":"dispatch","agent":"robot-1","op":"lid"}"#,
    r#"{"t":11.0,"kind":"pick","agent":"robot-1","op":"lid","object":"lid-1","position":"c"}"#,
    r#"{"t":13.0,"kind":"place","agent":"robot-1","op":"lid","object":"lid-1","position":"b"}"#,
    r#"{"t":13.0,"kind":"complete","agent":"robot-1","op":"lid","how":"executed"}"#,
    r#"{"t":14.0,"kind":"leave","agent":"human-1"}"#,
    r#"{"t":14.0,"kind":"end","completed":true,"stalled":false}"#,
];

pub fn valid_text() -> String {
    let mut s = VALID.join("\n");
    s.push('\n');
    s
}
