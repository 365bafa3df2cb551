//! Property tests: generated valid models survive writing, reading and supplementing; mangled text never panics the checker.
//!
//! `generate::random` builds a model by playing a random valid execution, so every model
//! it makes must check clean; anything else is a bug in the checker or in the generator.

use flexteam_model::generate::{RandomOptions, palletizing, random};
use flexteam_model::model::ConditionBlock;
use flexteam_model::{Registry, Task, check_source, conditions::supplement, read, write};
use proptest::prelude::*;

fn options() -> impl Strategy<Value = RandomOptions> {
    (1usize..40, 2usize..12, 1usize..8, 0.0f64..0.6, 0.0f64..0.3).prop_map(
        |(max_operations, max_positions, max_objects, stamp_chance, extra_edge_chance)| {
            RandomOptions {
                max_operations,
                max_positions,
                max_objects,
                stamp_chance,
                extra_edge_chance,
            }
        },
    )
}

/// A random model, or the paper's palletizing task.
fn any_model() -> impl Strategy<Value = Task> {
    prop_oneof![
        4 => (any::<u64>(), options()).prop_map(|(seed, o)| random(seed, &o)),
        1 => (1usize..30, any::<bool>()).prop_map(|(n, stamp)| palletizing(n, stamp)),
    ]
}

fn listed(src: &str) -> Vec<String> {
    check_source(src, &Registry::default())
        .diagnostics
        .iter()
        .map(|d| format!("{} {}:{} {}", d.code, d.line, d.column, d.message))
        .collect()
}

/// The model with its generated conditions written in, some of them marked as overridden.
fn with_conditions(task: &Task, overrides: &[bool]) -> Task {
    let report = check_source(&write::to_xml(task), &Registry::default());
    let generated = report.generated.expect("generated conditions");
    let mut task = task.clone();
    let mut flags = overrides.iter().copied().cycle();
    for (op, g) in task.operations.iter_mut().zip(generated) {
        for (slot, conditions) in [(&mut op.pre, g.pre), (&mut op.post, g.post)] {
            *slot = Some(ConditionBlock {
                condition_locs: vec![Default::default(); conditions.len()],
                conditions,
                overridden: flags.next().unwrap_or(false),
                loc: Default::default(),
            });
        }
    }
    task
}

proptest! {
    // No failure files: a failure found here becomes a named regression test instead.
    #![proptest_config(ProptestConfig { cases: 128, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn generated_models_check_clean(task in any_model()) {
        let xml = write::to_xml(&task);
        let d = listed(&xml);
        prop_assert!(d.is_empty(), "{}\n{:#?}", xml, d);
    }

    #[test]
    fn writing_and_reading_gives_the_same_model(task in any_model()) {
        let xml = write::to_xml(&task);
        let back = read::read(&xml, &Registry::default());
        prop_assert!(back.diagnostics.is_empty(), "{:#?}", back.diagnostics);
        prop_assert_eq!(back.task.as_ref(), Some(&task));
        // And writing the read model gives the same text.
        prop_assert_eq!(write::to_xml(&back.task.expect("task")), xml);
    }

    #[test]
    fn supplement_is_idempotent_and_clean(task in any_model()) {
        let xml = write::to_xml(&task);
        let once = supplement(&xml, &Registry::default()).expect("supplement");
        let twice = supplement(&once, &Registry::default()).expect("supplement again");
        prop_assert_eq!(&once, &twice);
        let d = listed(&once);
        prop_assert!(d.is_empty(), "{:#?}", d);
        // Every operation now has both blocks.
        let ops = task.operations.len();
        prop_assert_eq!(once.matches("<pre>").count(), ops);
        prop_assert_eq!(once.matches("<post>").count(), ops);
    }

    #[test]
    fn model_with_conditions_round_trips(
        task in any_model(),
        overrides in proptest::collection::vec(any::<bool>(), 1..8),
    ) {
        let task = with_conditions(&task, &overrides);
        let xml = write::to_xml(&task);
        let back = read::read(&xml, &Registry::default());
        prop_assert!(back.diagnostics.is_empty(), "{:#?}", back.diagnostics);
        prop_assert_eq!(back.task.as_ref(), Some(&task));
        // The written conditions are the generated ones: clean, and nothing to supplement.
        let d = listed(&xml);
        prop_assert!(d.is_empty(), "{:#?}", d);
        prop_assert_eq!(supplement(&xml, &Registry::default()).expect("supplement"), xml);
    }

    #[test]
    fn supplement_matches_to_xml_of_the_model_with_conditions(task in any_model()) {
        // Splicing into the canonical layout gives the canonical layout.
        let xml = write::to_xml(&task);
        let spliced = supplement(&xml, &Registry::default()).expect("supplement");
        prop_assert_eq!(spliced, write::to_xml(&with_conditions(&task, &[false])));
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, bytes: Vec<u8> },
    Truncate { at: usize },
}

/// Bytes that matter to XML and to the reader, a multi-byte character, a byte order mark
/// and invalid UTF-8 (made lossy below), so that mutations reach deep into the reader.
fn insertion() -> impl Strategy<Value = Vec<u8>> {
    let pieces: Vec<&'static [u8]> = vec![
        b"<",
        b">",
        b"/",
        b"\"",
        b"'",
        b"=",
        b"&",
        b"&amp;",
        b"&#233;",
        b"-",
        b" ",
        b"\n",
        b"\r\n",
        b"\t",
        b"<!--",
        b"-->",
        b"<![CDATA[x]]>",
        b"x",
        b"0",
        b",",
        b"NaN",
        "é".as_bytes(),
        "\u{feff}".as_bytes(),
        b"\xff",
        b"\xc3",
        b"<pre>",
        b"</post>",
        b"<edge from=\"a\" to=\"a\"/>",
        b"override=\"true\"",
        b"format=\"2\"",
    ];
    proptest::sample::select(pieces).prop_map(<[u8]>::to_vec)
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), insertion()).prop_map(|(at, bytes)| Mutation::Insert { at, bytes }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
    ]
}

fn mutate(src: &str, mutations: &[Mutation]) -> String {
    let mut bytes = src.as_bytes().to_vec();
    for m in mutations {
        let n = bytes.len().max(1);
        match m {
            Mutation::Delete { at, len } => {
                let at = at % n;
                let end = (at + len).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            Mutation::Insert { at, bytes: b } => {
                let at = at % (bytes.len() + 1);
                bytes.splice(at..at, b.iter().copied());
            }
            Mutation::Truncate { at } => bytes.truncate(at % n),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// A valid model with conditions, so that mutations also hit `<pre>`/`<post>`.
fn seed_text() -> impl Strategy<Value = String> {
    (any::<u64>(), 0usize..3).prop_map(|(seed, kind)| match kind {
        0 => write::to_xml(&random(seed, &RandomOptions::default())),
        1 => {
            let xml = write::to_xml(&palletizing(2, true));
            supplement(&xml, &Registry::default()).expect("supplement")
        }
        _ => include_str!("../../../examples/stamping.xml").to_string(),
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn check_source_never_panics_on_mangled_text(
        src in seed_text(),
        mutations in proptest::collection::vec(mutation(), 1..6),
    ) {
        let text = mutate(&src, &mutations);
        let report = check_source(&text, &Registry::default());
        for d in &report.diagnostics {
            // Spans are what the terminal and the studio underline: inside the text and
            // on character boundaries, or rendering them panics.
            for span in std::iter::once(d.span).chain(d.related.iter().map(|r| r.span)) {
                prop_assert!(span.start <= span.end && span.end <= text.len(), "{:?} in {} bytes: {}", span, text.len(), d.message);
                prop_assert!(text.is_char_boundary(span.start) && text.is_char_boundary(span.end), "{:?}: {}", span, d.message);
            }
            prop_assert!(d.line >= 1 && d.column >= 1);
            prop_assert!(!d.message.is_empty());
        }
        // A model that is reported valid is one that supplementing accepts.
        let supplemented = supplement(&text, &Registry::default());
        if report.is_valid() {
            let out = supplemented.expect("a valid model supplements");
            prop_assert!(check_source(&out, &Registry::default()).is_valid());
        }
    }
}
