//! One data-driven test per validation rule: each code's minimal failing model and its nearest valid twin.
//!
//! Every case is a whole model built from a small, valid palletizing cell by changing one
//! thing. The table says which codes `check_source` must report, exactly (a rule that starts
//! reporting more than it should fails as surely as one that stops reporting), and for the
//! key rules where the first diagnostic points (the start of a unique piece of the source)
//! and what its message says.

use flexteam_model::{Code, Diagnostic, Registry, Severity, check_source};

/// The sections of a model, each as the text between the section's tags.
#[derive(Clone)]
struct M {
    task_attrs: &'static str,
    workcell: String,
    types: String,
    objects: String,
    operations: String,
    precedence: String,
    /// Written after `<precedence>`, inside `<task>`.
    tail: String,
}

const ROBOT: &str = r#"<robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>"#;

/// Two bottles, two lids and a pallet; bottle-1 goes onto pallet-1, lid-1 onto it, then a stamp.
fn base() -> M {
    M {
        task_attrs: r#"name="rules" format="1""#,
        workcell: lines(&[
            ROBOT,
            r#"<position id="bottle-in-1" x="0.30" y="-0.40"/>"#,
            r#"<position id="bottle-in-2" x="0.40" y="-0.40"/>"#,
            r#"<position id="lid-in-1" x="0.30" y="0.40"/>"#,
            r#"<position id="lid-in-2" x="0.40" y="0.40"/>"#,
            r#"<position id="pallet-1" x="0.60" y="-0.05"/>"#,
            r#"<position id="pallet-2" x="0.60" y="0.05"/>"#,
        ]),
        types: lines(&[
            r##"<object-type id="bottle" color="#c83232" size="0.06"/>"##,
            r##"<object-type id="lid" color="#f0f0f0" size="0.05"/>"##,
        ]),
        objects: lines(&[
            r#"<object id="bottle-1" type="bottle" at="bottle-in-1"/>"#,
            r#"<object id="bottle-2" type="bottle" at="bottle-in-2"/>"#,
            r#"<object id="lid-1" type="lid" at="lid-in-1"/>"#,
            r#"<object id="lid-2" type="lid" at="lid-in-2"/>"#,
        ]),
        operations: lines(&[
            BOTTLE_1,
            LID_1,
            r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/>"#,
        ]),
        precedence: lines(&[
            r#"<edge from="bottle-1" to="lid-1"/>"#,
            r#"<edge from="lid-1" to="stamp-1"/>"#,
        ]),
        tail: String::new(),
    }
}

const BOTTLE_1: &str = r#"<operation id="bottle-1" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1"/>"#;
const BOTTLE_2: &str = r#"<operation id="bottle-2" template="pick-and-place" object="bottle-2" from="bottle-in-2" to="pallet-2"/>"#;
const LID_1: &str = r#"<operation id="lid-1" template="pick-and-place" object="lid-1" from="lid-in-1" to="pallet-1"/>"#;

/// `str::replace` that panics when there is nothing to replace, so that a case cannot
/// silently test the unchanged base model.
trait Sub {
    fn sub(&self, from: &str, to: &str) -> String;
}

impl Sub for str {
    fn sub(&self, from: &str, to: &str) -> String {
        assert!(self.contains(from), "`{from}` is not in the text");
        self.replace(from, to)
    }
}

fn lines(items: &[&str]) -> String {
    items.iter().map(|l| format!("    {l}\n")).collect()
}

impl M {
    fn xml(&self) -> String {
        let mut s = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<task {}>\n",
            self.task_attrs
        );
        for (tag, body) in [
            ("workcell", &self.workcell),
            ("object-types", &self.types),
            ("objects", &self.objects),
            ("operations", &self.operations),
            ("precedence", &self.precedence),
        ] {
            s.push_str(&format!("  <{tag}>\n{body}  </{tag}>\n"));
        }
        s.push_str(&self.tail);
        s.push_str("</task>\n");
        s
    }

    /// The model with one piece of text replaced; panics when the piece is not there,
    /// so that a case cannot silently test the unchanged base model.
    fn with(&self, from: &str, to: &str) -> M {
        let xml_parts = [
            &self.workcell,
            &self.types,
            &self.objects,
            &self.operations,
            &self.precedence,
        ];
        assert!(
            xml_parts.iter().any(|p| p.contains(from)),
            "`{from}` is not in the model"
        );
        let r = |s: &String| s.replace(from, to);
        M {
            task_attrs: self.task_attrs,
            workcell: r(&self.workcell),
            types: r(&self.types),
            objects: r(&self.objects),
            operations: r(&self.operations),
            precedence: r(&self.precedence),
            tail: self.tail.clone(),
        }
    }

    fn ops(&self, ops: &[&str], edges: &[&str]) -> M {
        M {
            operations: lines(ops),
            precedence: lines(edges),
            ..self.clone()
        }
    }
}

struct Case {
    name: &'static str,
    xml: String,
    /// Every code reported, sorted, with repetitions.
    codes: &'static [&'static str],
    /// A unique piece of the source where the first diagnostic must point.
    at: Option<&'static str>,
    /// Fragments the first diagnostic's message must contain.
    says: &'static [&'static str],
}

fn case(name: &'static str, m: M, codes: &'static [&'static str]) -> Case {
    Case {
        name,
        xml: m.xml(),
        codes,
        at: None,
        says: &[],
    }
}

fn raw(name: &'static str, xml: &str, codes: &'static [&'static str]) -> Case {
    Case {
        name,
        xml: xml.to_string(),
        codes,
        at: None,
        says: &[],
    }
}

impl Case {
    fn at(mut self, at: &'static str) -> Self {
        self.at = Some(at);
        self
    }
    fn says(mut self, says: &'static [&'static str]) -> Self {
        self.says = says;
        self
    }
}

/// Generated conditions of `lid-1` in the base model, to write into the file.
const LID_1_PRE: &str = r#"<pre><object-at position="lid-in-1" type="lid"/><object-at position="pallet-1" type="bottle"/></pre>"#;
const LID_1_POST: &str = r#"<post><object-at position="pallet-1" type="lid"/></post>"#;
/// What `lid-1`'s pre said before the bottle was ordered before it: stale now.
const LID_1_STALE_PRE: &str =
    r#"<pre><object-at position="lid-in-1" type="lid"/><empty position="pallet-1"/></pre>"#;

fn with_lid_blocks(blocks: &str) -> M {
    base().with(
        LID_1,
        &LID_1.replace("/>", &format!(">{blocks}</operation>")),
    )
}

fn cases() -> Vec<Case> {
    let b = base();
    let pallet_2 = r#"<position id="pallet-2" x="0.60" y="0.05"/>"#;
    let lid_type = r##"<object-type id="lid" color="#f0f0f0" size="0.05"/>"##;
    let extra_type = |t: &str| b.with(lid_type, &format!("{lid_type}\n    {t}"));
    vec![
        case("base model is valid", b.clone(), &[]),
        // E001 xml-syntax
        case(
            "E001 attribute value without quotes",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60" y=0.05>"#),
            &["E001"],
        )
        .at("0.05>")
        .says(&["not well-formed XML"]),
        case(
            "E001 element not closed",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60" y="0.05">"#),
            &["E001"],
        )
        .says(&["not well-formed XML"]),
        raw(
            "E001 DOCTYPE is refused",
            &b.xml().sub(
                "<task ",
                "<!DOCTYPE task [<!ENTITY a \"aaaaaaaaaa\">]>\n<task ",
            ),
            &["E001"],
        ),
        raw(
            "E001 truncated file",
            &b.xml()[..b.xml().find("<objects>").expect("objects")],
            &["E001"],
        ),
        raw("E001 empty file", "", &["E001"]),
        // Regression: roxmltree's words, "attribute 'id'" and "unknown token".
        case(
            "E001 an attribute written twice",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60" y="0.05" x="0.70"/>"#),
            &["E001"],
        )
        .says(&["the attribute `x` is written twice in one element"]),
        raw(
            "E001 text after </task>",
            &format!("{}oops\n", b.xml()),
            &["E001"],
        )
        .says(&["after </task> only comments may follow"]),
        case(
            "E001 twin: single quotes are quotes too",
            b.with(pallet_2, "<position id='pallet-2' x='0.60' y='0.05'/>"),
            &[],
        ),
        // E002 unknown-element
        case(
            "E002 misspelt element",
            b.with(pallet_2, r#"<postion id="pallet-2" x="0.60" y="0.05"/>"#),
            &["E002"],
        )
        .at("<postion")
        .says(&["unknown element <postion> inside <workcell>"]),
        case(
            "E002 element in the wrong section",
            b.with(
                r#"<edge from="lid-1" to="stamp-1"/>"#,
                r#"<edge from="lid-1" to="stamp-1"/><position id="p" x="0.9" y="0.9"/>"#,
            ),
            &["E002"],
        )
        .at("<position id=\"p\"")
        .says(&["unknown element <position> inside <precedence>"]),
        raw(
            "E002 root element is not <task>",
            &b.xml().sub("<task ", "<tasks ").sub("</task>", "</tasks>"),
            &["E002"],
        )
        .says(&["root element is <tasks>, not <task>"]),
        case(
            "E002 twin: comments and processing instructions are not elements",
            b.with(pallet_2, &format!("<!-- spare -->\n    <?studio x=\"1\"?>\n    {pallet_2}")),
            &[],
        ),
        raw(
            "E002 namespaced task is not a task",
            &b.xml().sub("<task ", "<task xmlns=\"urn:x\" "),
            &["E002"],
        ),
        // E003 unknown-attribute
        case(
            "E003 stamp written with from instead of at",
            b.with(r#"lid-1" at="pallet-1""#, r#"lid-1" from="pallet-1""#),
            &["E003", "E107"],
        )
        .at("from=\"pallet-1\"/>")
        .says(&["unknown attribute `from` on <operation>"]),
        case(
            "E003 unknown attribute on a position",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60" y="0.05" h="0.1"/>"#),
            &["E003"],
        )
        .at("h=\"0.1\"")
        .says(&["unknown attribute `h` on <position>"]),
        case(
            "E003 twin: z is an attribute of positions",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60" y="0.05" z="0.10"/>"#),
            &[],
        ),
        raw(
            "E003 attribute on <workcell>",
            &b.xml().sub("<workcell>", "<workcell unit=\"mm\">"),
            &["E003"],
        )
        .says(&["<workcell>"]),
        // E004 missing-attribute
        case(
            "E004 position without y",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60"/>"#),
            &["E004"],
        )
        .at("<position id=\"pallet-2\"")
        .says(&["<position> is missing the attribute `y`"]),
        case(
            "E004 edge without to",
            b.with(r#"<edge from="lid-1" to="stamp-1"/>"#, r#"<edge from="lid-1"/>"#),
            // Without the edge the stamp may come before the lid; that is E205, and the
            // E203s at pallet-1 it implies are left out (see `misplaced` in validate.rs).
            &["E004", "E205"],
        )
        .says(&["<edge> is missing the attribute `to`"]),
        case(
            "E004 twin: reach is optional",
            b.with(ROBOT, r#"<robot id="robot-1" x="0.0" y="0.0"/>"#),
            &[],
        ),
        raw(
            "E004 task without format",
            &b.xml().sub(r#" format="1""#, ""),
            &["E004"],
        )
        .says(&["`format`"]),
        // E005 missing-element
        case(
            "E005 twin: an empty <objects> section is fine",
            M {
                objects: String::new(),
                ..b.ops(&[], &[])
            },
            &[],
        ),
        raw(
            "E005 no <objects> section",
            &M {
                objects: String::new(),
                ..b.ops(&[], &[])
            }
            .xml()
            .sub("  <objects>\n  </objects>\n", ""),
            &["E005"],
        )
        .says(&["the task has no <objects> section"]),
        // E006 bad-number
        case(
            "E006 decimal comma",
            b.with(pallet_2, r#"<position id="pallet-2" x="0,60" y="0.05"/>"#),
            &["E006"],
        )
        .at("0,60")
        .says(&["`x` must be a number (metres), not `0,60`"]),
        case(
            "E006 size with a unit",
            extra_type(r##"<object-type id="cap" color="#202020" size="5 cm"/>"##),
            &["E006"],
        )
        .at("5 cm")
        .says(&["`size` must be a positive number"]),
        case(
            "E006 zero size",
            extra_type(r##"<object-type id="cap" color="#202020" size="0"/>"##),
            &["E006"],
        ),
        case(
            "E006 negative reach",
            b.with(ROBOT, r#"<robot id="robot-1" x="0.0" y="0.0" reach="-0.85"/>"#),
            &["E006"],
        ),
        case(
            "E006 NaN coordinate",
            b.with(pallet_2, r#"<position id="pallet-2" x="NaN" y="0.05"/>"#),
            &["E006"],
        ),
        case(
            "E006 infinite coordinate",
            b.with(pallet_2, r#"<position id="pallet-2" x="inf" y="0.05"/>"#),
            &["E006"],
        ),
        case(
            "E006 negative coordinate is fine",
            b.with(pallet_2, r#"<position id="pallet-2" x="-0.60" y="0.05"/>"#),
            &[],
        ),
        // E007 bad-value
        case(
            "E007 colour name",
            extra_type(r#"<object-type id="cap" color="red" size="0.05"/>"#),
            &["E007"],
        )
        .at("red\"")
        .says(&["`color` must be a colour like #c83232, not `red`"]),
        case(
            "E007 override is not a boolean",
            with_lid_blocks(&LID_1_PRE.sub("<pre>", "<pre override=\"yes\">")),
            &["E007"],
        )
        .at("yes")
        .says(&["`override` must be true or false, not `yes`"]),
        case(
            "E007 empty id",
            b.with(pallet_2, r#"<position id="" x="0.60" y="0.05"/>"#),
            &["E007"],
        )
        .says(&["`id` on <position> is empty"]),
        case(
            "E007 upper-case hex colour is fine",
            extra_type(r##"<object-type id="cap" color="#A0B0C0" size="0.05"/>"##),
            &[],
        ),
        // E008 unsupported-format
        raw(
            "E008 later format",
            &b.xml().sub(r#"format="1""#, r#"format="2""#),
            &["E008"],
        )
        .at("2\">")
        .says(&["format `2`", "reads format 1"]),
        raw(
            "E008 twin: spaces around the format are fine",
            &b.xml().sub(r#"format="1""#, r#"format=" 1 ""#),
            &[],
        ),
        raw(
            "E008 format with a typo is not silently taken for 1",
            &b.xml().sub(r#"format="1""#, r#"format="1.1""#),
            &["E008"],
        )
        .says(&["format `1.1`", "reads format 1"]),
        // E009 duplicate-element
        M {
            tail: "  <precedence>\n  </precedence>\n".into(),
            ..b.clone()
        }
        .pipe(|m| case("E009 two precedence sections", m, &["E009"]))
        .says(&["<precedence> appears more than once"]),
        case(
            "E009 twin: one pre and one post",
            with_lid_blocks(&format!("{LID_1_PRE}{LID_1_POST}")),
            &[],
        ),
        case(
            "E009 two pre blocks in one operation",
            with_lid_blocks(&format!("{LID_1_PRE}{LID_1_PRE}")),
            &["E009"],
        )
        .says(&["operation `lid-1` has more than one <pre>"]),
        // E010 unexpected-text
        case(
            "E010 a note written as text",
            b.with(ROBOT, &format!("robot stands at the corner\n    {ROBOT}")),
            &["E010"],
        )
        .at("robot stands")
        .says(&["unexpected text `robot stands at the corner` inside <workcell>"]),
        case(
            "E010 the same note as a comment is fine",
            b.with(ROBOT, &format!("<!-- robot stands at the corner -->\n    {ROBOT}")),
            &[],
        ),
        // E101 duplicate-id
        case(
            "E101 two positions with one id",
            b.with(
                pallet_2,
                &format!("{pallet_2}\n    <position id=\"pallet-2\" x=\"0.70\" y=\"0.05\"/>"),
            ),
            &["E101"],
        )
        .at("pallet-2\" x=\"0.70\"")
        .says(&["there are two positions with the id `pallet-2`"]),
        case(
            "E101 an operation may share its id with an object",
            b.clone(),
            &[],
        ),
        case(
            "E101 two objects with one id",
            b.with(
                r#"<object id="lid-2" type="lid" at="lid-in-2"/>"#,
                r#"<object id="lid-1" type="lid" at="lid-in-2"/>"#,
            ),
            &["E101"],
        ),
        // E102 unknown-template
        case(
            "E102 misspelt template",
            b.ops(
                &[BOTTLE_1, &BOTTLE_2.sub("pick-and-place", "pick-place")],
                &[],
            ),
            &["E102"],
        )
        .at("pick-place")
        .says(&["unknown operation template `pick-place`"]),
        case("E102 twin", b.ops(&[BOTTLE_1, BOTTLE_2], &[]), &[]),
        // E103 unknown-object
        case(
            "E103 misspelt object",
            b.ops(&[&BOTTLE_1.sub("object=\"bottle-1\"", "object=\"botle-1\"")], &[]),
            &["E103"],
        )
        .at("botle-1")
        .says(&["there is no object `botle-1`"]),
        case("E103 twin", b.ops(&[BOTTLE_1], &[]), &[]),
        // E104 unknown-object-type
        case(
            "E104 misspelt object type",
            b.with(r#"type="bottle" at="bottle-in-2""#, r#"type="bottel" at="bottle-in-2""#),
            &["E104"],
        )
        .at("bottel")
        .says(&["there is no object type `bottel`"]),
        case(
            "E104 in an object-at condition",
            with_lid_blocks(&format!(
                "{}{LID_1_POST}",
                LID_1_PRE.sub(r#"type="lid""#, r#"type="lids""#)
            )),
            // The condition also differs from the generated one.
            &["E104", "E401"],
        ),
        case(
            "E104 twin: an overridden condition naming a known type",
            with_lid_blocks(&format!(
                "{}{LID_1_POST}",
                LID_1_PRE
                    .sub("<pre>", "<pre override=\"true\">")
                    .sub(r#"type="bottle""#, r#"type="lid""#)
            )),
            &[],
        ),
        // E105 unknown-position
        case(
            "E105 misspelt from",
            b.with(r#"from="lid-in-1""#, r#"from="lid-1-in""#),
            // Not E205 for stamp-1 too: see typo_in_one_operation_does_not_blame_another.
            &["E105"],
        )
        .at("lid-1-in")
        .says(&["there is no position `lid-1-in`"]),
        case(
            "E105 object lies at an unknown position",
            b.with(r#"at="lid-in-2""#, r#"at="lid-in-3""#),
            &["E105"],
        ),
        case(
            "E105 twin: a condition at another known position, overridden",
            with_lid_blocks(&format!(
                "{}{LID_1_POST}",
                LID_1_PRE
                    .sub("<pre>", "<pre override=\"true\">")
                    .sub(r#"position="lid-in-1""#, r#"position="lid-in-2""#)
            )),
            &[],
        ),
        // E106 unknown-operation
        case(
            "E106 edge to a misspelt operation",
            b.with(r#"<edge from="bottle-1" to="lid-1"/>"#, r#"<edge from="bottle-1" to="lid1"/>"#),
            // Without the edge, lid-1 (and so stamp-1) is unordered with bottle-1 at
            // pallet-1: one E203, for the pair where the missing edge goes.
            &["E106", "E203"],
        )
        .at("lid1")
        .says(&["there is no operation `lid1`"]),
        raw(
            "E106 twin: edges may come before the operations",
            &M {
                operations: String::new(),
                precedence: String::new(),
                tail: format!(
                    "  <operations>\n{}  </operations>\n",
                    b.operations
                ),
                ..b.clone()
            }
            .xml()
            .sub("  <operations>\n  </operations>\n", &format!("  <precedence>\n{}  </precedence>\n", b.precedence))
            .sub("  <precedence>\n  </precedence>\n", ""),
            &[],
        ),
        // E107 missing-parameter
        case(
            "E107 pick-and-place without to",
            b.ops(&[&BOTTLE_1.sub(r#" to="pallet-1""#, "")], &[]),
            &["E107"],
        )
        .at("<operation id")
        .says(&["operation `bottle-1` (pick-and-place) needs the parameter `to`"]),
        case(
            "E107 twin: parameters in any order",
            b.ops(
                &[r#"<operation to="pallet-1" from="bottle-in-1" object="bottle-1" template="pick-and-place" id="bottle-1"/>"#],
                &[],
            ),
            &[],
        ),
        // E201 cycle
        case(
            "E201 three operations in a circle",
            b.ops(
                &[
                    r#"<operation id="a" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1"/>"#,
                    r#"<operation id="b" template="pick-and-place" object="bottle-2" from="bottle-in-2" to="pallet-2"/>"#,
                    r#"<operation id="c" template="pick-and-place" object="lid-2" from="lid-in-2" to="lid-in-1"/>"#,
                ],
                &[
                    r#"<edge from="a" to="b"/>"#,
                    r#"<edge from="b" to="c"/>"#,
                    r#"<edge from="c" to="a"/>"#,
                ],
            ),
            &["E201"],
        )
        .at(r#"<edge from="c" to="a"/>"#)
        .says(&["the precedence graph has a cycle: `a` -> `b` -> `c` -> `a`"]),
        case(
            "E201 cycle named in edge order whatever the file order",
            b.ops(
                &[
                    r#"<operation id="c" template="pick-and-place" object="lid-2" from="lid-in-2" to="lid-in-1"/>"#,
                    r#"<operation id="a" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1"/>"#,
                    r#"<operation id="b" template="pick-and-place" object="bottle-2" from="bottle-in-2" to="pallet-2"/>"#,
                ],
                &[
                    r#"<edge from="a" to="b"/>"#,
                    r#"<edge from="b" to="c"/>"#,
                    r#"<edge from="c" to="a"/>"#,
                ],
            ),
            &["E201"],
        )
        .at(r#"<edge from="b" to="c"/>"#)
        .says(&["`c` -> `a` -> `b` -> `c`"]),
        case(
            "E201 self loop",
            b.with(r#"<edge from="lid-1" to="stamp-1"/>"#, r#"<edge from="lid-1" to="stamp-1"/><edge from="stamp-1" to="stamp-1"/>"#),
            &["E201"],
        )
        .says(&["operation `stamp-1` is its own predecessor"]),
        case(
            "E201 twin: a chain is fine",
            b.ops(
                &[
                    r#"<operation id="a" template="pick-and-place" object="bottle-1" from="bottle-in-1" to="pallet-1"/>"#,
                    r#"<operation id="b" template="pick-and-place" object="bottle-2" from="bottle-in-2" to="pallet-2"/>"#,
                    r#"<operation id="c" template="pick-and-place" object="lid-2" from="lid-in-2" to="lid-in-1"/>"#,
                ],
                &[r#"<edge from="a" to="b"/>"#, r#"<edge from="b" to="c"/>"#],
            ),
            &[],
        ),
        // E202 object-flow
        case(
            "E202 first move does not start where the object lies",
            b.ops(&[&BOTTLE_1.sub(r#"from="bottle-in-1""#, r#"from="lid-in-2""#)], &[]),
            &["E202"],
        )
        .at(r#"lid-in-2" to"#)
        .says(&["operation `bottle-1` picks `bottle-1` at `lid-in-2`, but `bottle-1` initially lies at `bottle-in-1`"]),
        case(
            "E202 second move does not start where the first put it",
            b.ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="again" template="pick-and-place" object="bottle-1" from="pallet-2" to="lid-in-1"/>"#,
                ],
                &[r#"<edge from="bottle-1" to="again"/>"#],
            ),
            &["E202"],
        )
        .says(&["`bottle-1` put it at `pallet-1`"]),
        case(
            "E202 two moves of one object, unordered",
            b.ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="again" template="pick-and-place" object="bottle-1" from="pallet-1" to="pallet-2"/>"#,
                ],
                &[],
            ),
            // Not also E203 at pallet-1: the same missing edge.
            &["E202"],
        )
        .says(&["both move `bottle-1`, but neither is ordered before the other"]),
        case(
            "E202 twin: the moves form a chain",
            b.ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="again" template="pick-and-place" object="bottle-1" from="pallet-1" to="pallet-2"/>"#,
                ],
                &[r#"<edge from="bottle-1" to="again"/>"#],
            ),
            &[],
        ),
        case(
            "E202 put back where it was picked",
            b.ops(&[&BOTTLE_1.sub(r#"to="pallet-1""#, r#"to="bottle-in-1""#)], &[]),
            &["E202"],
        )
        .says(&["puts it back at the same position"]),
        // E203 ambiguous-position
        case(
            "E203 two bottles onto one place, unordered",
            b.ops(&[BOTTLE_1, &BOTTLE_2.sub("pallet-2", "pallet-1")], &[]),
            &["E203"],
        )
        .at(r#"<operation id="bottle-2""#)
        .says(&["`bottle-2` puts onto `pallet-1` and `bottle-1` puts onto it, but neither is ordered before the other"]),
        case(
            "E203 twin: ordered, the second bottle lands on the first",
            b.ops(
                &[BOTTLE_1, &BOTTLE_2.sub("pallet-2", "pallet-1")],
                &[r#"<edge from="bottle-1" to="bottle-2"/>"#],
            ),
            &[],
        ),
        case(
            "E203 a stamp unordered with a place at its position",
            b.ops(
                &[
                    BOTTLE_1,
                    LID_1,
                    r#"<operation id="stamp-bottle" template="stamp" object="bottle-1" at="pallet-1"/>"#,
                ],
                &[
                    r#"<edge from="bottle-1" to="lid-1"/>"#,
                    r#"<edge from="bottle-1" to="stamp-bottle"/>"#,
                ],
            ),
            &["E203"],
        )
        .says(&["`stamp-bottle` works at `pallet-1` and `lid-1` puts onto it"]),
        case(
            "E203 twin: the stamp comes before the lid",
            b.ops(
                &[
                    BOTTLE_1,
                    LID_1,
                    r#"<operation id="stamp-bottle" template="stamp" object="bottle-1" at="pallet-1"/>"#,
                ],
                &[
                    r#"<edge from="bottle-1" to="stamp-bottle"/>"#,
                    r#"<edge from="stamp-bottle" to="lid-1"/>"#,
                ],
            ),
            &[],
        ),
        case(
            "E203 a pick unordered with a place at its position",
            b.ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="lid-1" template="pick-and-place" object="lid-1" from="lid-in-1" to="bottle-in-1"/>"#,
                ],
                &[],
            ),
            &["E203"],
        )
        .says(&["picks from", "puts onto"]),
        case(
            "E203 two stamps at one place need no order",
            b.ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="s1" template="stamp" object="bottle-1" at="pallet-1"/>"#,
                    r#"<operation id="s2" template="stamp" object="bottle-1" at="pallet-1"/>"#,
                ],
                &[r#"<edge from="bottle-1" to="s1"/>"#, r#"<edge from="bottle-1" to="s2"/>"#],
            ),
            // No E203: the two need no order for the place's sake. But an object is
            // stamped once, and the second could never begin.
            &["E205"],
        ),
        // E204 covered-pick
        case(
            "E204 object buried in an initial stack",
            b.with(r#"at="lid-in-1""#, r#"at="bottle-in-1""#)
                .ops(&[BOTTLE_1], &[]),
            &["E204"],
        )
        .at(r#"bottle-1" from"#)
        .says(&["operation `bottle-1` picks `bottle-1` at `bottle-in-1`, but `lid-1` will lie on top of it then"]),
        case(
            "E204 twin: the top of the initial stack is taken away first",
            b.with(r#"at="lid-in-1""#, r#"at="bottle-in-1""#).ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="unstack" template="pick-and-place" object="lid-1" from="bottle-in-1" to="lid-in-1"/>"#,
                ],
                &[r#"<edge from="unstack" to="bottle-1"/>"#],
            ),
            &[],
        ),
        case(
            "E204 object covered by an earlier operation",
            b.ops(
                &[
                    BOTTLE_1,
                    LID_1,
                    r#"<operation id="move" template="pick-and-place" object="bottle-1" from="pallet-1" to="pallet-2"/>"#,
                ],
                &[r#"<edge from="bottle-1" to="lid-1"/>"#, r#"<edge from="lid-1" to="move"/>"#],
            ),
            &["E204"],
        )
        .says(&["but `lid-1` will lie on top of it then"]),
        // E205 stamp-target
        case(
            "E205 stamp where nothing lies",
            b.with(r#"lid-1" at="pallet-1""#, r#"lid-1" at="pallet-2""#),
            &["E205"],
        )
        .at(r#"pallet-2"/>"#)
        .says(&["`stamp-1` works on `lid-1` at `pallet-2`, but `lid-1` is expected at `pallet-1` then"]),
        case(
            "E205 stamp of an object that is covered",
            b.with(r#"object="lid-1" at="pallet-1""#, r#"object="bottle-1" at="pallet-1""#),
            &["E205"],
        )
        .says(&["`stamp-1` works on `bottle-1`, but `lid-1` is expected on top at `pallet-1` then"]),
        case(
            "E205 stamp where the object was, after it left",
            b.ops(
                &[
                    BOTTLE_1,
                    r#"<operation id="move" template="pick-and-place" object="bottle-1" from="pallet-1" to="pallet-2"/>"#,
                    r#"<operation id="stamp" template="stamp" object="bottle-1" at="pallet-1"/>"#,
                ],
                &[r#"<edge from="bottle-1" to="move"/>"#, r#"<edge from="move" to="stamp"/>"#],
            ),
            &["E205"],
        )
        .says(&["`stamp` works on `bottle-1` at `pallet-1`, but `bottle-1` is expected at `pallet-2` then"]),
        // Regression: `check` called this valid, and even `oracle` stalled on it.
        case(
            "E205 an object stamped twice, in order",
            b.with(
                r#"<edge from="lid-1" to="stamp-1"/>"#,
                r#"<edge from="lid-1" to="stamp-1"/><edge from="stamp-1" to="stamp-2"/>"#,
            )
            .with(
                r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/>"#,
                r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/><operation id="stamp-2" template="stamp" object="lid-1" at="pallet-1"/>"#,
            ),
            &["E205"],
        )
        .says(&["`stamp-2` stamps `lid-1`, which `stamp-1` stamps already: an object is stamped once, so `stamp-2` could never begin"]),
        case(
            "E205 an object stamped twice, unordered",
            b.with(
                r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/>"#,
                r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/><operation id="stamp-2" template="stamp" object="lid-1" at="pallet-1"/>"#,
            )
            .with(
                r#"<edge from="lid-1" to="stamp-1"/>"#,
                r#"<edge from="lid-1" to="stamp-1"/><edge from="lid-1" to="stamp-2"/>"#,
            ),
            &["E205"],
        )
        .says(&["`stamp-2` stamps `lid-1`, which `stamp-1` stamps already"]),
        case(
            "E205 twin: two objects stamped once each",
            b.with(
                r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/>"#,
                r#"<operation id="stamp-1" template="stamp" object="lid-1" at="pallet-1"/><operation id="stamp-2" template="stamp" object="bottle-2" at="bottle-in-2"/>"#,
            ),
            &[],
        ),
        case(
            "E205 twin: the stamp after its lid",
            b.clone(),
            &[],
        ),
        // W206 duplicate-edge
        case(
            "W206 edge written twice",
            b.with(
                r#"<edge from="lid-1" to="stamp-1"/>"#,
                // The same edge, whatever the attribute order.
                r#"<edge from="lid-1" to="stamp-1"/><edge to="stamp-1" from="lid-1"/>"#,
            ),
            &["W206"],
        )
        .at(r#"<edge to="stamp-1""#)
        .says(&["the edge from `lid-1` to `stamp-1` is written twice"]),
        case(
            "W206 twin: two edges from one operation",
            b.with(
                r#"<edge from="lid-1" to="stamp-1"/>"#,
                r#"<edge from="lid-1" to="stamp-1"/><edge from="bottle-1" to="stamp-1"/>"#,
            ),
            &[],
        ),
        // W301 out-of-reach
        case(
            "W301 position beyond the robot's reach",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.80" y="0.40"/>"#),
            &["W301"],
        )
        .at(r#"<position id="pallet-2""#)
        .says(&["position `pallet-2` is out of reach of the robot: it is 0.89 m from `robot-1`, which reaches 0.85 m"]),
        case(
            "W301 no robot, no reach check",
            b.with(ROBOT, "")
                .with(pallet_2, r#"<position id="pallet-2" x="0.80" y="0.40"/>"#),
            &[],
        ),
        case(
            "W301 a robot without reach reaches everywhere",
            b.with(ROBOT, r#"<robot id="robot-1" x="0.0" y="0.0"/>"#)
                .with(pallet_2, r#"<position id="pallet-2" x="0.80" y="0.40"/>"#),
            &[],
        ),
        case(
            "W301 a second robot that reaches it",
            b.with(
                ROBOT,
                &format!("{ROBOT}<robot id=\"robot-2\" x=\"0.8\" y=\"0.8\" reach=\"0.85\"/>"),
            )
            .with(pallet_2, r#"<position id="pallet-2" x="0.80" y="0.40"/>"#),
            &[],
        ),
        // W302 positions-too-close
        case(
            "W302 feeder places closer than a bottle",
            b.with(
                r#"<position id="bottle-in-2" x="0.40" y="-0.40"/>"#,
                r#"<position id="bottle-in-2" x="0.33" y="-0.40"/>"#,
            ),
            &["W302"],
        )
        .at(r#"<position id="bottle-in-2""#)
        .says(&["`bottle-in-1` and `bottle-in-2` are only 0.030 m apart, but objects 0.060 m wide lie there"]),
        case(
            "W302 close places where nothing ever lies are fine",
            b.with(pallet_2, r#"<position id="pallet-2" x="0.60" y="-0.04"/>"#),
            &[],
        ),
        // E401 conditions-differ
        case(
            "E401 stale precondition",
            with_lid_blocks(&format!("{LID_1_STALE_PRE}{LID_1_POST}")),
            &["E401"],
        )
        .at("<pre>")
        .says(&["the <pre> of `lid-1` differs from the generated one: the file says a lid on top at lid-in-1, nothing at pallet-1; the model implies a lid on top at lid-in-1, a bottle on top at pallet-1"]),
        case(
            "E401 the same precondition overridden",
            with_lid_blocks(&format!(
                "{}{LID_1_POST}",
                LID_1_STALE_PRE.sub("<pre>", "<pre override=\"true\">")
            )),
            &[],
        ),
        case(
            "E401 override=\"false\" is checked",
            with_lid_blocks(&format!(
                "{}{LID_1_POST}",
                LID_1_STALE_PRE.sub("<pre>", "<pre override=\"false\">")
            )),
            &["E401"],
        ),
        case(
            "E401 an overridden pre does not cover a stale post",
            with_lid_blocks(&format!(
                "{}{}",
                LID_1_STALE_PRE.sub("<pre>", "<pre override=\"true\">"),
                LID_1_POST.sub("type=\"lid\"", "type=\"bottle\"")
            )),
            &["E401"],
        )
        .says(&["the <post> of `lid-1`"]),
        case(
            "E401 generated conditions are accepted",
            with_lid_blocks(&format!("{LID_1_PRE}{LID_1_POST}")),
            &[],
        ),
        case(
            "E401 an empty pre differs",
            with_lid_blocks(&format!("<pre/>{LID_1_POST}")),
            &["E401"],
        )
        .says(&["the file says none; the model implies a lid on top at lid-in-1, a bottle on top at pallet-1"]),
        case(
            "E401 only a post is fine",
            with_lid_blocks(LID_1_POST),
            &[],
        ),
    ]
}

trait Pipe: Sized {
    fn pipe<T>(self, f: impl FnOnce(Self) -> T) -> T {
        f(self)
    }
}
impl Pipe for M {}

fn codes(d: &[Diagnostic]) -> Vec<&'static str> {
    let mut c: Vec<&str> = d.iter().map(|d| d.code.as_str()).collect();
    c.sort_unstable();
    c
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, col)
}

/// Checks every case whose name starts with `prefix` (all cases for ""); returns what
/// went wrong, one entry per failing case, so that one run shows every failure.
fn run_cases(prefix: &str) -> Vec<String> {
    let registry = Registry::default();
    let mut failures = Vec::new();
    for c in cases().into_iter().filter(|c| c.name.starts_with(prefix)) {
        let report = check_source(&c.xml, &registry);
        let got = codes(&report.diagnostics);
        if got != c.codes {
            failures.push(format!(
                "{}: expected {:?}, got {:?}\n{:#?}",
                c.name,
                c.codes,
                got,
                report
                    .diagnostics
                    .iter()
                    .map(|d| format!("{} {}:{} {}", d.code, d.line, d.column, d.message))
                    .collect::<Vec<_>>()
            ));
            continue;
        }
        let valid = !c.codes.iter().any(|c| c.starts_with('E'));
        if report.is_valid() != valid {
            failures.push(format!("{}: is_valid() is {}", c.name, report.is_valid()));
        }
        // The case's own code is what `at` and `says` are about; others may come first.
        let own = c.name.get(..4).unwrap_or_default();
        let Some(first) = report
            .diagnostics
            .iter()
            .find(|d| d.code.as_str() == own)
            .or(report.diagnostics.first())
        else {
            continue;
        };
        if let Some(at) = c.at {
            let offsets: Vec<usize> = c.xml.match_indices(at).map(|(i, _)| i).collect();
            if offsets.len() != 1 {
                failures.push(format!("{}: `{at}` must occur once", c.name));
                continue;
            }
            let want = line_col(&c.xml, offsets[0]);
            if (first.line, first.column) != want {
                failures.push(format!(
                    "{}: points at {}:{}, expected {}:{} (`{at}`)",
                    c.name, first.line, first.column, want.0, want.1
                ));
            }
        }
        for s in c.says {
            if !first.message.contains(s) {
                failures.push(format!(
                    "{}: message `{}` lacks `{s}`",
                    c.name, first.message
                ));
            }
        }
    }
    failures
}

/// One test per code: its cases must hold, and there must be both a failing case (one
/// that reports the code) and a passing twin (a case named after the code that doesn't).
fn rule(code: Code) {
    let prefix = code.as_str();
    let all = cases();
    let named: Vec<&Case> = all.iter().filter(|c| c.name.starts_with(prefix)).collect();
    assert!(
        named.iter().any(|c| c.codes.contains(&prefix)),
        "{prefix}: no case triggers it"
    );
    assert!(
        named.iter().any(|c| !c.codes.contains(&prefix)),
        "{prefix}: no passing twin"
    );
    let failures = run_cases(prefix);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

macro_rules! rules {
    ($($name:ident => $code:ident,)*) => {
        $( #[test] fn $name() { rule(Code::$code); } )*

        /// The macro's list is complete: a new code without a test fails here.
        #[test]
        fn every_code_has_its_rule_test() {
            let tested = [$(Code::$code),*];
            for c in Code::ALL {
                assert!(tested.contains(c), "{c} has no rule test");
            }
        }
    };
}

rules! {
    e001_xml_syntax => XmlSyntax,
    e002_unknown_element => UnknownElement,
    e003_unknown_attribute => UnknownAttribute,
    e004_missing_attribute => MissingAttribute,
    e005_missing_element => MissingElement,
    e006_bad_number => BadNumber,
    e007_bad_value => BadValue,
    e008_unsupported_format => UnsupportedFormat,
    e009_duplicate_element => DuplicateElement,
    e010_unexpected_text => UnexpectedText,
    e101_duplicate_id => DuplicateId,
    e102_unknown_template => UnknownTemplate,
    e103_unknown_object => UnknownObject,
    e104_unknown_object_type => UnknownObjectType,
    e105_unknown_position => UnknownPosition,
    e106_unknown_operation => UnknownOperation,
    e107_missing_parameter => MissingParameter,
    e201_cycle => Cycle,
    e202_object_flow => ObjectFlow,
    e203_ambiguous_position => AmbiguousPosition,
    e204_covered_pick => CoveredPick,
    e205_stamp_target => StampTarget,
    w206_duplicate_edge => DuplicateEdge,
    w301_out_of_reach => OutOfReach,
    w302_positions_too_close => PositionsTooClose,
    e401_conditions_differ => ConditionsDiffer,
}

/// The cases not named after a code (the base model) hold too.
#[test]
fn other_cases() {
    let failures: Vec<String> = run_cases("")
        .into_iter()
        .filter(|f| !f.starts_with(['E', 'W']))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn severity_follows_the_code_letter() {
    for c in Code::ALL {
        let want = if c.as_str().starts_with('W') {
            Severity::Warning
        } else {
            Severity::Error
        };
        assert_eq!(c.severity(), want, "{c}");
    }
}

#[test]
fn reports_every_problem_at_once() {
    let m = base()
        // E002: misspelt element.
        .with(
            r#"<position id="pallet-2" x="0.60" y="0.05"/>"#,
            r#"<postion id="pallet-3" x="0.70" y="0.05"/>"#,
        )
        // E006: decimal comma; W301: a place beyond reach.
        .with(
            r#"<position id="lid-in-2" x="0.40" y="0.40"/>"#,
            r#"<position id="lid-in-2" x="0,40" y="0.40"/><position id="far" x="0.9" y="0.4"/>"#,
        )
        // E007: colour name.
        .with(r##"color="#f0f0f0""##, r#"color="white""#)
        // E101: two objects bottle-2; E104: misspelt type.
        .with(
            r#"<object id="lid-2" type="lid" at="lid-in-2"/>"#,
            r#"<object id="bottle-2" type="bottel" at="far"/>"#,
        )
        // E105: misspelt position.
        .with(r#"from="lid-in-1""#, r#"from="lid-1-in""#)
        // E106: edge to a misspelt operation; W206: an edge written twice.
        .with(
            r#"<edge from="lid-1" to="stamp-1"/>"#,
            r#"<edge from="lid-1" to="stamp1"/><edge from="lid-1" to="stamp-1"/><edge from="lid-1" to="stamp-1"/>"#,
        )
        // E003: stray attribute.
        .with(
            r#"<operation id="stamp-1""#,
            r#"<operation id="stamp-1" robot="robot-1""#,
        );
    let report = check_source(&m.xml(), &Registry::default());
    assert_eq!(
        codes(&report.diagnostics),
        [
            "E002", "E003", "E006", "E007", "E101", "E104", "E105", "E106", "W206", "W301"
        ]
    );
    // Reading order, so that the studio and the terminal list them top to bottom.
    let places: Vec<(usize, usize)> = report
        .diagnostics
        .iter()
        .map(|d| (d.line, d.column))
        .collect();
    let mut sorted = places.clone();
    sorted.sort_unstable();
    assert_eq!(places, sorted);
}

#[test]
fn json_paths_name_the_offending_attribute() {
    let m = base().with(r#"from="lid-in-1""#, r#"from="lid-1-in""#);
    let report = check_source(&m.xml(), &Registry::default());
    assert_eq!(
        report.diagnostics[0].path,
        "/task/operations/operation[@id='lid-1']/@from"
    );
    assert_eq!(
        report.diagnostics[0].help.as_deref(),
        Some("did you mean `lid-in-1`?")
    );
}

#[test]
fn related_places_are_located() {
    let m = base().ops(&[BOTTLE_1, &BOTTLE_2.replace("pallet-2", "pallet-1")], &[]);
    let xml = m.xml();
    let report = check_source(&xml, &Registry::default());
    let d = &report.diagnostics[0];
    assert_eq!(d.code, Code::AmbiguousPosition);
    assert_eq!(d.related.len(), 1);
    let at = xml.find(r#"<operation id="bottle-1""#).expect("bottle-1");
    assert_eq!((d.related[0].line, d.related[0].column), line_col(&xml, at));
}
