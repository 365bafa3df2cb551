//! Splicing generated conditions into a model's source: everything but the new blocks stays as written.
//!
//! The models here are written with two-space indentation and `\n`; [`styled`] turns them
//! (and the expected outputs) into other indentations and line endings, so that every
//! layout test compares whole files byte for byte.

use flexteam_model::{Code, Error, Registry, check_source, conditions::supplement};

const MODEL: &str = r##"<?xml version="1.0" encoding="UTF-8"?>
<!-- A comment before the task. -->
<task name="splice" format="1">
  <workcell>
    <position id="a" x="0.30" y="0.00"/>
    <position id="b" x="0.50" y="0.00"/>
    <position id="c" x="0.50" y="0.20"/>
  </workcell>
  <object-types>
    <object-type id="box" color="#ff0000" size="0.05"/>
  </object-types>
  <objects>
    <object id="o" type="box" at="a"/>
  </objects>
  <operations>
    <!-- Attribute order is the author's: template before id. -->
    <operation template="pick-and-place" id="move" to="b" object="o" from="a"/>
    <operation id="stamp" template="stamp" object="o" at="b"></operation>
    <operation id="away" template="pick-and-place" object="o" from="b" to="c" />
  </operations>
  <precedence>
    <edge from="move" to="stamp"/>
    <edge from="stamp" to="away"/>
  </precedence>
</task>
<!-- A comment after the task. -->
"##;

const SUPPLEMENTED: &str = r##"<?xml version="1.0" encoding="UTF-8"?>
<!-- A comment before the task. -->
<task name="splice" format="1">
  <workcell>
    <position id="a" x="0.30" y="0.00"/>
    <position id="b" x="0.50" y="0.00"/>
    <position id="c" x="0.50" y="0.20"/>
  </workcell>
  <object-types>
    <object-type id="box" color="#ff0000" size="0.05"/>
  </object-types>
  <objects>
    <object id="o" type="box" at="a"/>
  </objects>
  <operations>
    <!-- Attribute order is the author's: template before id. -->
    <operation template="pick-and-place" id="move" to="b" object="o" from="a">
      <pre>
        <object-at position="a" type="box"/>
        <empty position="b"/>
      </pre>
      <post>
        <object-at position="b" type="box"/>
      </post>
    </operation>
    <operation id="stamp" template="stamp" object="o" at="b">
      <pre>
        <object-at position="b" type="box"/>
        <not-stamped position="b"/>
      </pre>
      <post>
        <stamped position="b"/>
      </post>
    </operation>
    <operation id="away" template="pick-and-place" object="o" from="b" to="c">
      <pre>
        <object-at position="b" type="box"/>
        <empty position="c"/>
      </pre>
      <post>
        <object-at position="c" type="box"/>
      </post>
    </operation>
  </operations>
  <precedence>
    <edge from="move" to="stamp"/>
    <edge from="stamp" to="away"/>
  </precedence>
</task>
<!-- A comment after the task. -->
"##;

/// `text` with each two leading spaces as `unit` and each `\n` as `newline`.
fn styled(text: &str, unit: &str, newline: &str) -> String {
    text.split_inclusive('\n')
        .map(|line| {
            let body = line.trim_start_matches(' ');
            let depth = (line.len() - body.len()) / 2;
            let body = body
                .strip_suffix('\n')
                .map_or(body.to_string(), |b| format!("{b}{newline}"));
            format!("{}{body}", unit.repeat(depth))
        })
        .collect()
}

fn supplemented(src: &str) -> String {
    match supplement(src, &Registry::default()) {
        Ok(out) => out,
        Err(Error::Invalid(d)) => panic!("refused: {d:#?}"),
        Err(e) => panic!("refused: {e}"),
    }
}

fn assert_clean(src: &str) {
    let report = check_source(src, &Registry::default());
    assert!(
        report.diagnostics.is_empty(),
        "{:#?}",
        report
            .diagnostics
            .iter()
            .map(|d| format!("{} {}:{} {}", d.code, d.line, d.column, d.message))
            .collect::<Vec<_>>()
    );
}

#[test]
fn keeps_comments_attribute_order_indentation_and_line_endings() {
    for unit in ["  ", "    ", "\t"] {
        for newline in ["\n", "\r\n"] {
            let src = styled(MODEL, unit, newline);
            let out = supplemented(&src);
            assert_eq!(
                out,
                styled(SUPPLEMENTED, unit, newline),
                "indent {unit:?}, newline {newline:?}"
            );
            if newline == "\r\n" {
                assert!(
                    !out.replace("\r\n", "").contains('\n'),
                    "a bare \\n in CRLF output"
                );
            }
            assert_clean(&out);
        }
    }
}

#[test]
fn is_idempotent() {
    for unit in ["  ", "    ", "\t"] {
        for newline in ["\n", "\r\n"] {
            let once = supplemented(&styled(MODEL, unit, newline));
            assert_eq!(supplemented(&once), once, "{unit:?} {newline:?}");
        }
    }
}

#[test]
fn model_without_conditions_stays_valid_before_and_after() {
    assert_clean(MODEL);
    assert_clean(&supplemented(MODEL));
}

/// The `move` operation of [`SUPPLEMENTED`] with its blocks replaced by `blocks`.
fn with_move_blocks(blocks: &str) -> String {
    let head = r#"    <operation template="pick-and-place" id="move" to="b" object="o" from="a""#;
    let start = SUPPLEMENTED.find(head).expect("move");
    let end = start + SUPPLEMENTED[start..].find("</operation>\n").expect("end") + 13;
    format!(
        "{}{head}>\n{blocks}    </operation>\n{}",
        &SUPPLEMENTED[..start],
        &SUPPLEMENTED[end..]
    )
}

const MOVE_PRE: &str = "      <pre>\n        <object-at position=\"a\" type=\"box\"/>\n        <empty position=\"b\"/>\n      </pre>\n";
const MOVE_POST: &str =
    "      <post>\n        <object-at position=\"b\" type=\"box\"/>\n      </post>\n";

#[test]
fn stale_block_is_replaced_in_place_and_the_current_one_kept_as_written() {
    // Stale: written when something was expected at b. The post is current but written
    // on one line, which must survive: only what is wrong is rewritten.
    let stale = "      <!-- before pre -->\n      <pre>\n        <object-at position=\"a\" type=\"box\"/>\n        <object-at position=\"b\" type=\"box\"/>\n      </pre>\n      <!-- between -->\n      <post><object-at position=\"b\" type=\"box\"/></post>\n";
    let src = with_move_blocks(stale);
    let report = check_source(&src, &Registry::default());
    assert_eq!(
        report
            .diagnostics
            .iter()
            .map(|d| d.code)
            .collect::<Vec<_>>(),
        [Code::ConditionsDiffer]
    );
    let want = with_move_blocks(&format!(
        "      <!-- before pre -->\n{MOVE_PRE}      <!-- between -->\n      <post><object-at position=\"b\" type=\"box\"/></post>\n"
    ));
    assert_eq!(supplemented(&src), want);
    assert_clean(&want);
}

#[test]
fn stale_self_closing_block_is_replaced() {
    let src = with_move_blocks(&format!("      <pre/>\n{MOVE_POST}"));
    assert_eq!(
        supplemented(&src),
        with_move_blocks(&format!("{MOVE_PRE}{MOVE_POST}"))
    );
}

#[test]
fn overridden_blocks_are_kept_byte_for_byte() {
    // The author also wants the box stamped before it is moved away, and a one-line layout.
    let mine = "      <pre override=\"true\"><object-at position=\"a\" type=\"box\"/><not-stamped position=\"a\"/></pre>\n";
    let src = with_move_blocks(&format!("{mine}{MOVE_POST}"));
    assert_clean(&src);
    assert_eq!(supplemented(&src), src);
    // An overridden post, and no pre: the pre is generated, the post left alone.
    let mine = "      <post override=\"true\">\n        <object-at position=\"b\" type=\"box\"/>\n        <not-stamped position=\"b\"/>\n      </post>\n";
    let src = with_move_blocks(mine);
    assert_eq!(
        supplemented(&src),
        with_move_blocks(&format!("{MOVE_PRE}{mine}"))
    );
}

#[test]
fn overridden_stale_block_is_kept_and_a_stale_sibling_replaced() {
    let mine = "      <pre override=\"true\">\n        <empty position=\"b\"/>\n      </pre>\n";
    let stale_post =
        "      <post>\n        <object-at position=\"c\" type=\"box\"/>\n      </post>\n";
    let src = with_move_blocks(&format!("{mine}{stale_post}"));
    assert_eq!(
        supplemented(&src),
        with_move_blocks(&format!("{mine}{MOVE_POST}"))
    );
}

#[test]
fn only_pre_present_gets_its_post() {
    let src = with_move_blocks(MOVE_PRE);
    assert_eq!(
        supplemented(&src),
        with_move_blocks(&format!("{MOVE_PRE}{MOVE_POST}"))
    );
}

#[test]
fn only_post_present_gets_its_pre_before_it() {
    let src = with_move_blocks(MOVE_POST);
    assert_eq!(
        supplemented(&src),
        with_move_blocks(&format!("{MOVE_PRE}{MOVE_POST}"))
    );
}

#[test]
fn comment_inside_an_empty_operation_is_kept() {
    let src = with_move_blocks("      <!-- conditions go here -->\n");
    assert_eq!(
        supplemented(&src),
        with_move_blocks(&format!(
            "      <!-- conditions go here -->\n{MOVE_PRE}{MOVE_POST}"
        ))
    );
}

#[test]
fn model_on_one_line_is_supplemented_validly() {
    let one_line: String = MODEL
        .lines()
        .filter(|l| !l.trim_start().starts_with("<!--"))
        .map(str::trim)
        .collect();
    let out = supplemented(&one_line);
    assert_clean(&out);
    assert_eq!(supplemented(&out), out);
    // Nothing outside the operations moved.
    let ops = one_line.find("<operations>").expect("operations");
    assert_eq!(out[..ops], one_line[..ops]);
    assert!(out.ends_with(&one_line[one_line.find("</operations>").expect("end")..]));
}

#[test]
fn refuses_an_invalid_model_with_every_diagnostic() {
    let src = MODEL
        .replace(r#"from="a"/>"#, r#"from="aa"/>"#)
        .replace(
            r#"<edge from="stamp" to="away"/>"#,
            r#"<edge from="stamp" to="awy"/>"#,
        )
        .replace(r##"color="#ff0000""##, r#"color="red""#);
    let Err(Error::Invalid(d)) = supplement(&src, &Registry::default()) else {
        panic!("supplemented an invalid model");
    };
    let mut codes: Vec<&str> = d.iter().map(|d| d.code.as_str()).collect();
    codes.sort_unstable();
    // E203: without its edge, `away` is unordered with the stamp at b.
    assert_eq!(codes, ["E007", "E105", "E106", "E203"]);
    // Located, like `check` shows them.
    assert!(d.iter().all(|d| d.line > 0 && d.column > 0));
}

#[test]
fn refuses_a_cyclic_model() {
    let src = MODEL.replace(
        "    <edge from=\"stamp\" to=\"away\"/>\n",
        "    <edge from=\"stamp\" to=\"away\"/>\n    <edge from=\"away\" to=\"move\"/>\n",
    );
    assert!(src != MODEL);
    let Err(Error::Invalid(d)) = supplement(&src, &Registry::default()) else {
        panic!("supplemented a cyclic model");
    };
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].code, Code::Cycle);
}

#[test]
fn refuses_text_that_is_not_a_model() {
    for src in ["", "not xml", "<task", "<other/>"] {
        assert!(supplement(src, &Registry::default()).is_err(), "{src:?}");
    }
}

#[test]
fn warnings_do_not_stop_it() {
    // A robot whose reach ends before c: a person can still do `away`.
    let src = MODEL.replace(
        "  <workcell>\n",
        "  <workcell>\n    <robot id=\"r\" x=\"0.0\" y=\"0.0\" reach=\"0.5\"/>\n",
    );
    let report = check_source(&src, &Registry::default());
    assert_eq!(
        report
            .diagnostics
            .iter()
            .map(|d| d.code)
            .collect::<Vec<_>>(),
        [Code::OutOfReach]
    );
    let out = supplemented(&src);
    assert!(out.contains("<empty position=\"c\"/>"));
}
