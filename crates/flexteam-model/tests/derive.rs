//! Deriving operations from a goal state: the moves and edges proposed, and that the model they make checks clean.

use flexteam_model::derive::{GoalStack, drops, final_stacks, from_goal, initial_stacks};
use flexteam_model::edit::{Edit, apply};
use flexteam_model::{Error, Registry, Task, check_source, read};
use proptest::prelude::*;

fn registry() -> Registry {
    Registry::default()
}

fn task_of(src: &str) -> Task {
    read::read(src, &registry()).task.expect("a task")
}

fn example(name: &str) -> String {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).expect("the example")
}

fn goal(stacks: &[(&str, &[&str])]) -> Vec<GoalStack> {
    stacks
        .iter()
        .map(|(p, s)| GoalStack {
            position: p.to_string(),
            stack: s.iter().map(|o| o.to_string()).collect(),
        })
        .collect()
}

/// The text with every operation removed (and with them, every edge).
fn without_operations(src: &str) -> String {
    let edits: Vec<Edit> = task_of(src)
        .operations
        .iter()
        .map(|o| Edit::RemoveOperation { id: o.id.clone() })
        .collect();
    apply(src, &edits, &registry()).expect("removing every operation")
}

fn derived(src: &str, goal: &[GoalStack]) -> (Vec<Edit>, String) {
    let edits = from_goal(&task_of(src), goal, &registry()).expect("a reachable goal");
    let out = apply(src, &edits, &registry()).expect("the proposals apply");
    (edits, out)
}

/// One edit a line, as the studio receives them.
fn lines(edits: &[Edit]) -> String {
    let lines: Vec<String> = edits
        .iter()
        .map(|e| serde_json::to_string(e).unwrap_or_default())
        .collect();
    lines.join("\n")
}

fn refusal(src: &str, goal: &[GoalStack]) -> String {
    match from_goal(&task_of(src), goal, &registry()) {
        Err(Error::Edit { message }) => message,
        other => panic!("not refused: {other:?}"),
    }
}

/// Moves as (object, from, to) and edges as pairs of objects moved: ids aside, what a model does.
type Moves = Vec<(String, String, String)>;
type ObjectEdges = Vec<(String, String)>;

fn moves_and_edges(task: &Task) -> (Moves, ObjectEdges) {
    let mut moves: Vec<_> = task
        .operations
        .iter()
        .map(|o| {
            let p = |n| o.param(n).unwrap_or_default().to_string();
            (p("object"), p("from"), p("to"))
        })
        .collect();
    moves.sort();
    let object_of = |id: &str| {
        task.operation(id)
            .and_then(|o| o.param("object"))
            .unwrap_or_default()
            .to_string()
    };
    let mut edges: Vec<_> = task
        .edges
        .iter()
        .map(|e| (object_of(&e.from), object_of(&e.to)))
        .collect();
    edges.sort();
    (moves, edges)
}

#[test]
fn palletizing_is_derived_from_its_own_final_world() {
    let src = example("palletizing.xml");
    let original = task_of(&src);
    let goal = final_stacks(&original, &registry()).expect("the example plays");
    let stripped = without_operations(&src);
    let (edits, out) = derived(&stripped, &goal);
    insta::assert_snapshot!(lines(&edits));
    let report = check_source(&out, &registry());
    assert!(report.is_valid(), "{out}\n{:#?}", report.diagnostics);
    let task = report.task.expect("a task");
    assert_eq!(moves_and_edges(&task), moves_and_edges(&original));
    assert_eq!(final_stacks(&task, &registry()).ok(), Some(goal));
}

#[test]
fn a_model_already_at_its_goal_needs_nothing() {
    for name in ["palletizing.xml", "assembly.xml", "stamping.xml"] {
        let task = task_of(&example(name));
        let goal = final_stacks(&task, &registry()).expect("the example plays");
        assert_eq!(
            from_goal(&task, &goal, &registry()).ok(),
            Some(vec![]),
            "{name}"
        );
    }
    let task = task_of(&without_operations(&example("assembly.xml")));
    assert_eq!(
        from_goal(&task, &initial_stacks(&task), &registry()).ok(),
        Some(vec![])
    );
    assert_eq!(
        from_goal(&task, &[], &registry()).ok(),
        Some(vec![]),
        "unnamed objects stay"
    );
}

#[test]
fn assembly_towers_are_stacked_bottom_up() {
    let src = without_operations(&example("assembly.xml"));
    let g = goal(&[
        ("fixture-1", &["plate-1", "spacer-1", "cap-1"]),
        ("fixture-2", &["plate-2", "spacer-2", "cap-2"]),
    ]);
    let (_, out) = derived(&src, &g);
    let report = check_source(&out, &registry());
    assert!(report.is_valid(), "{:#?}", report.diagnostics);
    let task = report.task.expect("a task");
    let original = task_of(&example("assembly.xml"));
    assert_eq!(moves_and_edges(&task), moves_and_edges(&original));
}

const TABLE: &str = r##"<task name="table" format="1">
  <workcell>
    <robot id="robot-1" x="0.0" y="0.0" reach="0.85"/>
    <position id="p" x="0.30" y="-0.20"/>
    <position id="q" x="0.30" y="0.00"/>
    <position id="r" x="0.30" y="0.20"/>
    <position id="s" x="0.50" y="0.00"/>
  </workcell>
  <object-types>
    <object-type id="box" color="#c83232" size="0.06"/>
    <object-type id="lid" color="#f0f0f0" size="0.05"/>
  </object-types>
  <objects>
    <object id="x" type="box" at="p"/>
    <object id="y" type="lid" at="p"/>
    <object id="z" type="box" at="q"/>
  </objects>
  <operations>
  </operations>
</task>
"##;

#[test]
fn stacking_unstacking_and_vacating() {
    // y lies on x, so y moves before x; z leaves q before x is put there; y goes onto z.
    let (edits, out) = derived(TABLE, &goal(&[("q", &["x"]), ("s", &["z", "y"])]));
    insta::assert_snapshot!(lines(&edits));
    let report = check_source(&out, &registry());
    assert!(report.is_valid(), "{out}\n{:#?}", report.diagnostics);
    let task = report.task.expect("a task");
    assert_eq!(
        final_stacks(&task, &registry()).ok(),
        Some(goal(&[("q", &["x"]), ("s", &["z", "y"])]))
    );
}

#[test]
fn derived_ids_are_fresh() {
    let with_place = TABLE.replace(
        "  <operations>\n",
        "  <operations>\n    <operation id=\"place-z\" template=\"pick-and-place\" object=\"z\" from=\"q\" to=\"r\"/>\n",
    );
    let (edits, out) = derived(&with_place, &goal(&[("s", &["z"])]));
    assert_eq!(
        edits,
        vec![
            Edit::AddOperation {
                id: "place-z-1".into(),
                template: "pick-and-place".into(),
                params: vec![
                    ("object".into(), "z".into()),
                    ("from".into(), "r".into()),
                    ("to".into(), "s".into()),
                ],
            },
            Edit::AddEdge {
                from: "place-z".into(),
                to: "place-z-1".into()
            },
        ]
    );
    let report = check_source(&out, &registry());
    assert!(report.is_valid(), "{:#?}", report.diagnostics);
}

#[test]
fn proposals_follow_the_models_own_operations() {
    // Only the bottles are placed; the lids' moves come after the bottles they go onto.
    let src = example("palletizing.xml");
    let lids: Vec<Edit> = (1..=4)
        .map(|i| Edit::RemoveOperation {
            id: format!("lid-{i}"),
        })
        .collect();
    let bottles_only = apply(&src, &lids, &registry()).expect("removing the lids");
    let goal = final_stacks(&task_of(&src), &registry()).expect("the example plays");
    let (edits, out) = derived(&bottles_only, &goal);
    let edges: Vec<(String, String)> = edits
        .iter()
        .filter_map(|e| match e {
            Edit::AddEdge { from, to } => Some((from.clone(), to.clone())),
            _ => None,
        })
        .collect();
    let expected: Vec<(String, String)> = (1..=4)
        .map(|i| (format!("bottle-{i}"), format!("place-lid-{i}")))
        .collect();
    assert_eq!(edges, expected);
    let report = check_source(&out, &registry());
    assert!(report.is_valid(), "{:#?}", report.diagnostics);
    assert_eq!(
        moves_and_edges(&report.task.expect("a task")),
        moves_and_edges(&task_of(&src))
    );
}

#[test]
fn impossible_goals_are_refused() {
    let cases: Vec<(Vec<GoalStack>, &str)> = vec![
        (
            goal(&[("nowhere", &["x"])]),
            "the goal names a position `nowhere` the model does not have",
        ),
        (
            goal(&[("q", &["w"])]),
            "the goal names an object `w` the model does not have",
        ),
        (
            goal(&[("q", &["x"]), ("r", &["x"])]),
            "the goal puts the object `x` in two places (`q` and `r`)",
        ),
        (
            goal(&[("q", &["x"]), ("q", &[])]),
            "the goal names the position `q` twice",
        ),
        (
            goal(&[("q", &["x"])]),
            "the object `y` lies at `p` on an object that moves",
        ),
        (
            goal(&[("q", &[])]),
            "the object `z` lies at `q`, and the goal's stack there does not hold it",
        ),
        // x and z trade places: one would have to be set down somewhere first.
        (
            goal(&[("p", &["z"]), ("q", &["x"]), ("r", &["y"])]),
            "`x`, `z` wait for each other",
        ),
        // Turning the stack at p upside down needs a free place in between as well.
        (
            goal(&[("p", &["y", "x"])]),
            "`y` ends at `p`, where it already lies, but at another height: it would have to be lifted off and put back",
        ),
    ];
    for (g, expected) in cases {
        let message = refusal(TABLE, &g);
        assert!(message.contains(expected), "{g:?}: {message}");
    }
    let cyclic = example("palletizing.xml").replace(
        "<edge from=\"bottle-4\" to=\"lid-4\"/>",
        "<edge from=\"bottle-4\" to=\"lid-4\"/><edge from=\"lid-4\" to=\"bottle-4\"/>",
    );
    assert!(refusal(&cyclic, &[]).contains("cycle"));
}

#[test]
fn drops_tell_where_an_object_may_go_by_the_proposals_own_rules() {
    let src = example("palletizing.xml");
    let task = task_of(&src);
    let reg = registry();
    let done = final_stacks(&task, &reg).expect("the final world");
    let positions: Vec<&str> = task.positions.iter().map(|p| p.id.as_str()).collect();
    let by = |object: &str| drops(&task, &done, object, &reg).expect("drops");

    // The bottle under lid-1 cannot go anywhere else while lid-1 stays at pallet-1 (back
    // onto its own place is no drop: the studio does not ask).
    let bottle = by("bottle-1");
    assert_eq!(
        bottle.iter().map(|(p, _)| p.as_str()).collect::<Vec<_>>(),
        positions
    );
    for (p, refusal) in bottle.iter().filter(|(p, _)| p != "pallet-1") {
        let why = refusal
            .as_deref()
            .unwrap_or_else(|| panic!("bottle-1 onto {p} was taken"));
        assert!(
            why.contains("`lid-1` ends at `pallet-1`, where it already lies"),
            "{p}: {why}"
        );
    }
    // The lid on top may go to any free feeder place, and every answer is the proposal's own.
    for (p, refusal) in by("lid-1") {
        let mut moved: Vec<GoalStack> = done
            .iter()
            .map(|g| GoalStack {
                position: g.position.clone(),
                stack: g.stack.iter().filter(|o| *o != "lid-1").cloned().collect(),
            })
            .filter(|g| !g.stack.is_empty())
            .collect();
        match moved.iter_mut().find(|g| g.position == p) {
            Some(g) => g.stack.push("lid-1".into()),
            None => moved.push(GoalStack {
                position: p.clone(),
                stack: vec!["lid-1".into()],
            }),
        }
        let proposal = from_goal(&task, &moved, &reg);
        assert_eq!(refusal.is_none(), proposal.is_ok(), "{p}: {refusal:?}");
        if p.starts_with("lid-in") {
            assert_eq!(refusal, None, "lid-1 onto the free {p}");
        }
    }
    // Under a tower that stays, the refusal names its top, the part a user can take first.
    let assembly = task_of(&example("assembly.xml"));
    let tower = final_stacks(&assembly, &reg).expect("the final world");
    let plate = drops(&assembly, &tower, "plate-1", &reg).expect("drops");
    let (_, why) = &plate[plate.len() - 1];
    let why = why.as_deref().unwrap_or_default();
    assert!(why.starts_with("`cap-1` ends at"), "{why}");
    assert!(
        drops(&task, &done, "no-such", &reg)
            .is_err_and(|e| e.to_string().contains("there is no object `no-such`"))
    );
}

#[test]
fn goals_travel_as_json() {
    let g = goal(&[("pallet-1", &["bottle-1", "lid-1"])]);
    let json = serde_json::to_string(&g).unwrap_or_default();
    assert_eq!(
        json,
        r#"[{"position":"pallet-1","stack":["bottle-1","lid-1"]}]"#
    );
    let back: Vec<GoalStack> = serde_json::from_str(&json).unwrap_or_default();
    assert_eq!(back, g);
}

/// A table of `n` positions with objects stacked on some, and no operations.
fn table(stacks: &[Vec<usize>], positions: usize) -> String {
    let mut s = String::from(
        "<task name=\"t\" format=\"1\">\n  <workcell>\n    <robot id=\"robot-1\" x=\"0.0\" y=\"0.0\"/>\n",
    );
    for p in 0..positions {
        s.push_str(&format!(
            "    <position id=\"p{p}\" x=\"{}\" y=\"0.0\"/>\n",
            0.2 + 0.1 * p as f64
        ));
    }
    s.push_str("  </workcell>\n  <object-types>\n    <object-type id=\"box\" color=\"#c83232\" size=\"0.05\"/>\n  </object-types>\n  <objects>\n");
    for (p, stack) in stacks.iter().enumerate() {
        for o in stack {
            s.push_str(&format!(
                "    <object id=\"o{o}\" type=\"box\" at=\"p{p}\"/>\n"
            ));
        }
    }
    s.push_str("  </objects>\n  <operations>\n  </operations>\n</task>\n");
    s
}

/// Objects 0..n dealt onto `positions` stacks, by a list of position choices.
fn deal(choices: &[usize], positions: usize) -> Vec<Vec<usize>> {
    let mut stacks = vec![Vec::new(); positions];
    for (o, &c) in choices.iter().enumerate() {
        stacks[c % positions].push(o);
    }
    stacks
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Any arrangement is either reached (and the model checks clean) or refused as
    /// needing a place in between; never an invalid model.
    #[test]
    fn every_goal_is_reached_or_refused(
        start in proptest::collection::vec(0usize..4, 1..7),
        end in proptest::collection::vec(0usize..4, 7),
    ) {
        let positions = 4;
        let src = table(&deal(&start, positions), positions);
        let end = deal(&end[..start.len()], positions);
        let g: Vec<GoalStack> = end
            .iter()
            .enumerate()
            .map(|(p, s)| GoalStack {
                position: format!("p{p}"),
                stack: s.iter().map(|o| format!("o{o}")).collect(),
            })
            .collect();
        match from_goal(&task_of(&src), &g, &registry()) {
            Ok(edits) => {
                let out = apply(&src, &edits, &registry()).expect("the proposals apply");
                let report = check_source(&out, &registry());
                prop_assert!(report.is_valid(), "{}\n{:#?}", out, report.diagnostics);
                let task = report.task.expect("a task");
                let reached = final_stacks(&task, &registry()).expect("plays");
                let wanted: Vec<GoalStack> = g.into_iter().filter(|s| !s.stack.is_empty()).collect();
                prop_assert_eq!(reached, wanted);
                // Only the objects not on an unchanged bottom part of their stack move.
                let start = deal(&start, positions);
                let staying: usize = start
                    .iter()
                    .zip(&end)
                    .map(|(a, b)| a.iter().zip(b).take_while(|(x, y)| x == y).count())
                    .sum();
                let added = edits.iter().filter(|e| matches!(e, Edit::AddOperation { .. })).count();
                prop_assert_eq!(added, task.objects.len() - staying);
            }
            Err(Error::Edit { message }) => {
                // Either refusal of a goal that needs an object moved twice.
                prop_assert!(
                    message.contains("wait for each other") || message.contains("the proposal moves each object once"),
                    "{}",
                    message
                );
            }
            Err(e) => prop_assert!(false, "{}", e),
        }
    }
}

#[test]
fn proposals_applied_together_or_one_by_one_give_the_same_text() {
    // Additions share one read when applied together; the text must not show it. TABLE has
    // no <precedence> (created by the first edge) and an empty <operations>.
    let palletizing = without_operations(&example("palletizing.xml"));
    let pallet_goal = final_stacks(&task_of(&example("palletizing.xml")), &registry());
    let table_goal = goal(&[("q", &["x"]), ("s", &["z", "y"])]);
    for (src, g) in [
        (
            palletizing.as_str(),
            pallet_goal.expect("the example plays"),
        ),
        (TABLE, table_goal),
    ] {
        let (edits, together) = derived(src, &g);
        let mut one_by_one = src.to_string();
        for e in &edits {
            one_by_one = apply(&one_by_one, std::slice::from_ref(e), &registry()).expect("applies");
        }
        assert_eq!(together, one_by_one);
    }
    // A duplicate inside one run of additions is still a duplicate.
    let twice = vec![
        Edit::AddEdge {
            from: "bottle-1".into(),
            to: "lid-2".into(),
        },
        Edit::AddEdge {
            from: "bottle-1".into(),
            to: "lid-2".into(),
        },
    ];
    let message = match apply(&example("palletizing.xml"), &twice, &registry()) {
        Err(Error::Edit { message }) => message,
        other => panic!("not refused: {other:?}"),
    };
    assert_eq!(
        message,
        "edit 2 of 2 (add_edge): there is already an edge from `bottle-1` to `lid-2`"
    );
}
