//! Regression tests, each named after what broke: the checker's spans, messages and cascades of follow-up errors.
//!
//! A "cascade" is a diagnostic that only restates another mistake: a domain expert who
//! fixes the first one sees the rest vanish, after having hunted for problems that were
//! never there. Each test here pins one mistake to the diagnostics it really causes.

use flexteam_model::{Code, Diagnostic, Registry, check_source};

const MODEL: &str = r##"<task name="r" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="in-1" x="0.30" y="-0.40"/>
    <position id="in-2" x="0.40" y="-0.40"/>
    <position id="in-3" x="0.50" y="-0.40"/>
    <position id="station-1" x="0.55" y="-0.06"/>
    <position id="station-2" x="0.55" y="0.06"/>
    <position id="out-1" x="0.30" y="0.40"/>
    <position id="out-2" x="0.40" y="0.40"/>
    <position id="out-3" x="0.50" y="0.40"/>
  </workcell>
  <object-types>
    <object-type id="part" color="#e0a040" size="0.06"/>
  </object-types>
  <objects>
    <object id="part-1" type="part" at="in-1"/>
    <object id="part-2" type="part" at="in-2"/>
    <object id="part-3" type="part" at="in-3"/>
  </objects>
  <operations>
    <operation id="load-1" template="pick-and-place" object="part-1" from="in-1" to="station-1"/>
    <operation id="stamp-1" template="stamp" object="part-1" at="station-1"/>
    <operation id="unload-1" template="pick-and-place" object="part-1" from="station-1" to="out-1"/>
    <operation id="load-2" template="pick-and-place" object="part-2" from="in-2" to="station-2"/>
    <operation id="stamp-2" template="stamp" object="part-2" at="station-2"/>
    <operation id="unload-2" template="pick-and-place" object="part-2" from="station-2" to="out-2"/>
    <operation id="load-3" template="pick-and-place" object="part-3" from="in-3" to="station-1"/>
    <operation id="stamp-3" template="stamp" object="part-3" at="station-1"/>
    <operation id="unload-3" template="pick-and-place" object="part-3" from="station-1" to="out-3"/>
  </operations>
  <precedence>
    <edge from="load-1" to="stamp-1"/>
    <edge from="stamp-1" to="unload-1"/>
    <edge from="load-2" to="stamp-2"/>
    <edge from="stamp-2" to="unload-2"/>
    <edge from="load-3" to="stamp-3"/>
    <edge from="stamp-3" to="unload-3"/>
    <edge from="unload-1" to="load-3"/>
  </precedence>
</task>
"##;

/// MODEL with `from` replaced by `to`; panics when `from` is not in it.
fn edit(from: &str, to: &str) -> String {
    assert!(MODEL.contains(from), "`{from}` is not in the model");
    MODEL.replacen(from, to, 1)
}

fn check(src: &str) -> Vec<Diagnostic> {
    check_source(src, &Registry::default()).diagnostics
}

fn codes(src: &str) -> Vec<&'static str> {
    let mut c: Vec<&str> = check(src).iter().map(|d| d.code.as_str()).collect();
    c.sort_unstable();
    c
}

fn spans_are_sound(src: &str) {
    for d in check(src) {
        let s = d.span;
        assert!(
            s.start <= s.end && s.end <= src.len(),
            "{s:?}: {}",
            d.message
        );
        assert!(
            src.is_char_boundary(s.start) && src.is_char_boundary(s.end),
            "{s:?}: {}",
            d.message
        );
    }
}

#[test]
fn base_model_is_clean() {
    assert_eq!(codes(MODEL), Vec::<&str>::new());
}

// ---- spans ----

#[test]
fn unexpected_text_with_entities_is_underlined_as_written() {
    let src = edit("  <workcell>\n", "  <workcell>ab&lt;ééé\n");
    let d = check(&src);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].code, Code::UnexpectedText);
    assert_eq!(&src[d[0].span.range()], "ab&lt;ééé");
    assert!(d[0].message.contains("`ab<ééé`"));
}

#[test]
fn unexpected_text_merged_with_cdata_has_a_sound_span() {
    // Found by the mutation proptest: the text node's range was blank, the span reversed.
    let src = edit("  <precedence>\n", "  <precedence>\n    <![CDATA[x]]>");
    assert_eq!(codes(&src), ["E010"]);
    spans_are_sound(&src);
}

#[test]
fn xml_error_at_a_multibyte_character_spans_the_whole_character() {
    let src = edit(r#"x="0.30" y="-0.40"/>"#, r#"x="0.30" y=é/>"#);
    let d = check(&src);
    assert_eq!(d[0].code, Code::XmlSyntax);
    assert_eq!(&src[d[0].span.range()], "é");
    assert!(d[0].message.contains("'é'"), "{}", d[0].message);
}

#[test]
fn truncated_file_is_reported_at_its_end_not_at_the_start() {
    let cut = &MODEL[..MODEL.find("</operations>").expect("operations")];
    let d = check(cut);
    assert_eq!(d.len(), 1);
    assert!(d[0].message.contains("cut short"), "{}", d[0].message);
    assert_eq!(d[0].line, cut.trim_end().lines().count());
    let cut = &MODEL[..MODEL.find(r#"to="station-1"/>"#).expect("to")];
    let d = check(cut);
    assert!(d[0].message.contains("cut short"), "{}", d[0].message);
    assert!(d[0].line > 20, "{}", d[0].line);
}

#[test]
fn doctype_is_reported_where_it_is() {
    let src = format!("<?xml version=\"1.0\"?>\n<!DOCTYPE task>\n{MODEL}");
    let d = check(&src);
    assert_eq!((d[0].code, d[0].line, d[0].column), (Code::XmlSyntax, 2, 1));
    assert!(d[0].message.contains("<!DOCTYPE>"));
    // Regression: its help was the generic "every element must be closed".
    assert!(
        d[0].help
            .as_deref()
            .is_some_and(|h| h.starts_with("delete the <!DOCTYPE")),
        "{:?}",
        d[0].help
    );
}

#[test]
fn huge_unknown_name_is_shortened_in_the_message() {
    let huge = "in-1 ".repeat(5_000);
    let src = edit(r#"from="in-2""#, &format!(r#"from="{huge}""#));
    let d = check(&src);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].code, Code::UnknownPosition);
    assert!(d[0].message.len() < 200, "{} bytes", d[0].message.len());
}

// ---- suggestions ----

#[test]
fn transposed_id_parts_get_a_suggestion() {
    let d = check(&edit(r#"from="in-2""#, r#"from="2-in""#));
    assert_eq!(d[0].help.as_deref(), Some("did you mean `in-2`?"));
}

#[test]
fn the_closest_id_is_suggested() {
    // `station-22` is near both stations; alphabetical order alone picked station-1.
    let d = check(&edit(r#"to="station-2""#, r#"to="station-22""#));
    assert_eq!(d.len(), 1, "{d:#?}");
    assert_eq!(d[0].help.as_deref(), Some("did you mean `station-2`?"));
}

/// Regression: the suggestion for a `to` whose position is gone was the operation's own
/// `from`, which would make the move go nowhere.
#[test]
fn a_position_the_operation_already_names_is_not_suggested_for_another_parameter() {
    let d = check(&edit(
        r#"from="in-1" to="station-1""#,
        r#"from="in-1" to="in-""#,
    ));
    assert_eq!(d.len(), 1, "{d:#?}");
    assert_eq!(d[0].code, Code::UnknownPosition);
    assert_eq!(d[0].help.as_deref(), Some("did you mean `in-2`?"));
    // The same typo in an object's place may still be told its nearest position.
    let d = check(&edit(r#"from="in-2""#, r#"from="in-""#));
    assert_eq!(d[0].help.as_deref(), Some("did you mean `in-1`?"));
}

#[test]
fn misspelt_attribute_gets_a_suggestion() {
    let d = check(&edit(r#"from="in-2""#, r#"form="in-2""#));
    assert_eq!(d.len(), 1, "{d:#?}");
    assert_eq!(d[0].code, Code::UnknownAttribute);
    assert!(
        d[0].help
            .as_deref()
            .unwrap_or_default()
            .starts_with("did you mean `from`?")
    );
}

// ---- cascades ----

#[test]
fn bad_number_does_not_make_the_position_unknown() {
    let src = edit(
        r#"<position id="station-1" x="0.55""#,
        r#"<position id="station-1" x="0,55""#,
    );
    assert_eq!(codes(&src), ["E006"]);
}

#[test]
fn missing_coordinate_does_not_make_the_position_unknown_or_out_of_reach() {
    let src = edit(
        r#"<position id="station-1" x="0.55" y="-0.06"/>"#,
        r#"<position id="station-1" x="0.55"/>"#,
    );
    assert_eq!(codes(&src), ["E004"]);
}

#[test]
fn bad_colour_or_size_does_not_make_the_type_unknown() {
    let src = edit(
        r##"color="#e0a040" size="0.06""##,
        r#"color="orange" size="6cm""#,
    );
    assert_eq!(codes(&src), ["E006", "E007"]);
}

#[test]
fn operation_without_template_keeps_its_edges() {
    let src = edit(
        r#"<operation id="stamp-1" template="stamp""#,
        r#"<operation id="stamp-1""#,
    );
    assert_eq!(codes(&src), ["E004"]);
}

#[test]
fn typo_in_one_operation_does_not_blame_another() {
    // load-1 cannot be followed, so nothing is known to lie at station-1 for stamp-1.
    let src = edit(r#"from="in-1""#, r#"from="in1""#);
    assert_eq!(codes(&src), ["E105"]);
}

#[test]
fn duplicate_object_id_is_not_also_an_object_flow_error() {
    let src = edit(
        r#"<object id="part-3" type="part" at="in-3"/>"#,
        r#"<object id="part-3" type="part" at="in-3"/><object id="part-1" type="part" at="out-3"/>"#,
    );
    assert_eq!(codes(&src), ["E101"]);
}

#[test]
fn misspelt_element_is_read_as_the_element_it_was_meant_to_be() {
    // Before: E002, then E105 for every operation at station-1.
    let src = edit(r#"<position id="station-1""#, r#"<postion id="station-1""#);
    assert_eq!(codes(&src), ["E002"]);
    // A misspelt section: before, E005 too, and E104 for every object.
    let src =
        edit("<object-types>", "<object-typs>").replacen("</object-types>", "</object-typs>", 1);
    assert_eq!(codes(&src), ["E002"]);
    // Far from every known name: not guessed at, so its contents are missing.
    let src = edit(r#"<position id="station-1""#, r#"<place id="station-1""#);
    assert_eq!(
        codes(&src),
        ["E002", "E105", "E105", "E105", "E105", "E105", "E105"]
    );
}

#[test]
fn misspelt_parameter_is_not_also_missing() {
    assert_eq!(codes(&edit(r#"from="in-2""#, r#"form="in-2""#)), ["E003"]);
    // Not a near miss: `from` on a stamp is no misspelling of `at`.
    assert_eq!(
        codes(&edit(
            r#"object="part-1" at="station-1""#,
            r#"object="part-1" from="station-1""#
        )),
        ["E003", "E107"]
    );
}

#[test]
fn second_section_is_still_read() {
    let src = edit(
        "    <edge from=\"unload-1\" to=\"load-3\"/>\n  </precedence>\n",
        "  </precedence>\n  <precedence>\n    <edge from=\"unload-1\" to=\"load-3\"/>\n  </precedence>\n",
    );
    assert_eq!(codes(&src), ["E009"]);
}

#[test]
fn one_missing_edge_between_two_parts_is_one_ambiguity() {
    // Before: seven E203s, one per unordered pair of the two parts' operations.
    let src = edit("    <edge from=\"unload-1\" to=\"load-3\"/>\n", "");
    let d = check(&src);
    assert_eq!(d.len(), 1, "{d:#?}");
    assert_eq!(d[0].code, Code::AmbiguousPosition);
    // The pair is where the missing edge goes: part 1 leaves, then part 3 comes.
    assert!(
        d[0].help
            .as_deref()
            .unwrap_or_default()
            .contains("between `unload-1` and `load-3`")
    );
}

#[test]
fn picking_at_the_wrong_place_is_one_object_flow_error() {
    // Before: E202 and four E203s for unload-2 at station-1.
    let src = edit(
        r#"object="part-2" from="station-2""#,
        r#"object="part-2" from="station-1""#,
    );
    assert_eq!(codes(&src), ["E202"]);
}

#[test]
fn stamping_at_the_wrong_place_is_one_stamp_error_with_the_right_fix() {
    let src = edit(
        r#"object="part-1" at="station-1""#,
        r#"object="part-1" at="station-2""#,
    );
    let d = check(&src);
    assert_eq!(d.len(), 1, "{d:#?}");
    assert_eq!(d[0].code, Code::StampTarget);
    assert!(
        d[0].message
            .contains("`part-1` is expected at `station-1` then"),
        "{}",
        d[0].message
    );
    // Before: "order `stamp-1` after the operation that puts `part-1` at `station-2`",
    // which no operation does.
    assert_eq!(
        d[0].help.as_deref(),
        Some("write at=\"station-1\", where `part-1` lies then")
    );
}

#[test]
fn stamp_that_lost_its_edge_names_the_missing_edge() {
    let src = edit("    <edge from=\"load-2\" to=\"stamp-2\"/>\n", "");
    // Also E202: load-2 and unload-2 are no longer ordered either.
    assert_eq!(codes(&src), ["E202", "E205"]);
    let d = check(&src);
    let stamp = d
        .iter()
        .find(|d| d.code == Code::StampTarget)
        .expect("E205");
    assert_eq!(
        stamp.help.as_deref(),
        Some("add a precedence edge from `load-2` to `stamp-2`")
    );
}

#[test]
fn unordered_moves_of_one_object_are_one_object_flow_error() {
    // Before: E202 and E203 at station-1, both asking for the same edge.
    let src = edit(
        "    <edge from=\"stamp-1\" to=\"unload-1\"/>\n",
        "    <edge from=\"load-1\" to=\"stamp-1\"/>\n",
    )
    .replacen("    <edge from=\"load-1\" to=\"stamp-1\"/>\n", "", 1);
    let got = codes(&src);
    assert!(got.contains(&"E202"), "{got:?}");
    assert!(
        !check(&src).iter().any(|d| d.code == Code::AmbiguousPosition
            && d.message.contains("`unload-1`")
            && d.message.contains("`load-1`")),
        "{got:?}"
    );
}
