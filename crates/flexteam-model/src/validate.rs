//! The checker: every rule of the format, reported all at once, and the expected world
//! from which the conditions are generated.

use crate::diag::{Code, Diagnostic};
use crate::graph::{Precedence, Reach, op_index};
use crate::model::{Condition, ConditionBlock, Task, path};
use crate::read::edit_distance;
use crate::span::Span;
use crate::template::{Conditions, Effect, Expected, ExpectedWorld, ParamKind, Registry};
use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};
use std::cell::RefCell;

/// The result of checking a model.
#[derive(Debug, Clone, Default)]
pub struct Checked {
    pub diagnostics: Vec<Diagnostic>,
    /// The generated conditions of every operation, in file order; `None` when the model
    /// is too broken to say (a cycle, an unknown template or reference).
    pub generated: Option<Vec<Conditions>>,
    /// A topological order of the operations (ties by file order), when acyclic.
    pub order: Option<Vec<usize>>,
}

impl Checked {
    pub fn is_valid(&self) -> bool {
        !crate::diag::has_errors(&self.diagnostics)
    }
}

/// The conditions an operation is run with: the file's where overridden, else the generated ones.
pub fn effective_conditions(task: &Task, generated: &[Conditions]) -> Vec<Conditions> {
    task.operations
        .iter()
        .zip(generated)
        .map(|(op, g)| {
            let pick = |block: &Option<ConditionBlock>, generated: &Vec<Condition>| match block {
                Some(b) if b.overridden => b.conditions.clone(),
                _ => generated.clone(),
            };
            Conditions {
                pre: pick(&op.pre, &g.pre),
                post: pick(&op.post, &g.post),
            }
        })
        .collect()
}

/// Checks a model against every rule of the format.
pub fn check(task: &Task, registry: &Registry) -> Checked {
    let mut c = Checker {
        task,
        registry,
        diagnostics: Vec::new(),
        explained: HashSet::default(),
        misplaced: HashSet::default(),
    };
    c.duplicate_ids();
    let refs_ok = c.references();
    c.reach();
    c.spacing();
    let graph = Precedence::new(task);
    c.edges();
    let order = graph.topo_order();
    let Some(order) = order else {
        c.cycles(&graph);
        return Checked {
            diagnostics: c.diagnostics,
            generated: None,
            order: None,
        };
    };
    let world = World::new(task, registry, &graph, &order, &refs_ok);
    let uncertain = uncertain_names(task, &refs_ok);
    c.object_flow(&world, &refs_ok, &uncertain);
    c.covered_picks_and_stamps(&world, &refs_ok, &uncertain);
    // Last, so that it can leave out what the two before already explain.
    c.ambiguous_positions(&world, &refs_ok);
    let generated = if refs_ok.iter().all(|ok| *ok) {
        let generated = world.generate();
        c.conditions_match(&generated);
        Some(generated)
    } else {
        None
    };
    Checked {
        diagnostics: c.diagnostics,
        generated,
        order: Some(order),
    }
}

/// The objects and positions named by operations whose template or references do not
/// resolve. Such an operation is left out of the expected world, so what the world says
/// about these names is a guess: flow, covered-pick and stamp diagnostics about them would
/// blame a correct operation for another one's typo, and are not reported.
fn uncertain_names<'a>(task: &'a Task, refs_ok: &[bool]) -> HashSet<&'a str> {
    task.operations
        .iter()
        .zip(refs_ok)
        .filter(|(_, ok)| !**ok)
        .flat_map(|(op, _)| op.params.iter().map(|p| p.value.as_str()))
        .collect()
}

struct Checker<'a> {
    task: &'a Task,
    registry: &'a Registry,
    diagnostics: Vec<Diagnostic>,
    /// Pairs of operations (lower index first) already reported as unordered moves of
    /// one object (E202): an E203 for the same pair would ask for the same edge again.
    explained: HashSet<(usize, usize)>,
    /// An operation and a position it should not use, already reported (E202 picks
    /// where the object is not, E205 works where the object is not): the E203s this
    /// causes there would send the user to add edges instead of fixing the position.
    misplaced: HashSet<(usize, &'a str)>,
}

impl<'a> Checker<'a> {
    fn push(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    fn duplicate_ids(&mut self) {
        let t = self.task;
        // Paths are built only for the duplicates: this runs over every element.
        type Ids<'t> = Vec<(&'t str, Span)>;
        type Kind<'t> = (&'static str, fn(&str) -> String, Ids<'t>);
        let ids = |it: &mut dyn Iterator<Item = (&'a str, Span)>| -> Ids<'a> { it.collect() };
        let kinds: [Kind; 5] = [
            (
                "robot",
                path::robot,
                ids(&mut t.robots.iter().map(|r| (r.id.as_str(), r.loc.attr("id")))),
            ),
            (
                "position",
                path::position,
                ids(&mut t
                    .positions
                    .iter()
                    .map(|r| (r.id.as_str(), r.loc.attr("id")))),
            ),
            (
                "object type",
                path::object_type,
                ids(&mut t
                    .object_types
                    .iter()
                    .map(|r| (r.id.as_str(), r.loc.attr("id")))),
            ),
            (
                "object",
                path::object,
                ids(&mut t.objects.iter().map(|r| (r.id.as_str(), r.loc.attr("id")))),
            ),
            (
                "operation",
                path::operation,
                ids(&mut t
                    .operations
                    .iter()
                    .map(|r| (r.id.as_str(), r.loc.attr("id")))),
            ),
        ];
        for (kind, path_of, items) in kinds {
            let mut first: HashMap<&str, Span> =
                HashMap::with_capacity_and_hasher(items.len(), Default::default());
            for (id, span) in items {
                if let Some(&earlier) = first.get(id) {
                    self.push(
                        Diagnostic::new(
                            Code::DuplicateId,
                            span,
                            path::attr(&path_of(id), "id"),
                            format!("there are two {kind}s with the id `{id}`"),
                        )
                        .with_related(earlier, "the first one is here")
                        .with_help(format!("give each {kind} its own id")),
                    );
                } else {
                    first.insert(id, span);
                }
            }
        }
    }

    /// Reports unknown references; returns, per operation, whether its template and
    /// parameters all resolve (only those take part in the flow analysis).
    fn references(&mut self) -> Vec<bool> {
        let t = self.task;
        let positions: HashSet<&str> = t.positions.iter().map(|p| p.id.as_str()).collect();
        let types: HashSet<&str> = t.object_types.iter().map(|p| p.id.as_str()).collect();
        let objects: HashSet<&str> = t.objects.iter().map(|p| p.id.as_str()).collect();
        for o in &t.objects {
            if !types.contains(o.object_type.as_str()) {
                self.unknown(
                    Code::UnknownObjectType,
                    "object type",
                    &o.object_type,
                    o.loc.attr("type"),
                    path::attr(&path::object(&o.id), "type"),
                    &types,
                );
            }
            if !positions.contains(o.at.as_str()) {
                self.unknown(
                    Code::UnknownPosition,
                    "position",
                    &o.at,
                    o.loc.attr("at"),
                    path::attr(&path::object(&o.id), "at"),
                    &positions,
                );
            }
        }
        let mut ok = Vec::with_capacity(t.operations.len());
        for op in &t.operations {
            let Some(template) = self.registry.get(&op.template) else {
                ok.push(false);
                continue;
            };
            let mut good = true;
            for spec in template.params() {
                let Some(value) = op.param(spec.name) else {
                    good = false;
                    continue;
                };
                let known = match spec.kind {
                    ParamKind::Object => objects.contains(value),
                    ParamKind::Position => positions.contains(value),
                };
                if !known {
                    let p = path::attr(&path::operation(&op.id), spec.name);
                    let span = op.loc.attr(spec.name);
                    good = false;
                    match spec.kind {
                        ParamKind::Object => {
                            self.unknown(Code::UnknownObject, "object", value, span, p, &objects)
                        }
                        ParamKind::Position => {
                            // Not a position the operation already names in another
                            // parameter: with `from="pos-1"`, suggesting `pos-1` for a `to`
                            // whose position was deleted would make it go nowhere.
                            let others: HashSet<&str> = template
                                .params()
                                .iter()
                                .filter(|o| o.kind == ParamKind::Position && o.name != spec.name)
                                .filter_map(|o| op.param(o.name))
                                .collect();
                            let candidates: HashSet<&str> =
                                positions.difference(&others).copied().collect();
                            self.unknown(
                                Code::UnknownPosition,
                                "position",
                                value,
                                span,
                                p,
                                &candidates,
                            )
                        }
                    }
                }
            }
            for (block, name) in [(&op.pre, "pre"), (&op.post, "post")] {
                let Some(block) = block else { continue };
                for (cond, cloc) in block.conditions.iter().zip(&block.condition_locs) {
                    let span = cloc.span;
                    let p = || format!("{}/{name}/{}", path::operation(&op.id), cond.element());
                    if !positions.contains(cond.position()) {
                        self.unknown(
                            Code::UnknownPosition,
                            "position",
                            cond.position(),
                            span,
                            path::attr(&p(), "position"),
                            &positions,
                        );
                    }
                    if let Condition::ObjectAt { object_type, .. } = cond
                        && !types.contains(object_type.as_str())
                    {
                        self.unknown(
                            Code::UnknownObjectType,
                            "object type",
                            object_type,
                            span,
                            path::attr(&p(), "type"),
                            &types,
                        );
                    }
                }
            }
            ok.push(good);
        }
        ok
    }

    fn unknown(
        &mut self,
        code: Code,
        kind: &str,
        name: &str,
        span: Span,
        p: String,
        known: &HashSet<&str>,
    ) {
        let mut d = Diagnostic::new(
            code,
            span,
            p,
            format!("there is no {kind} `{}`", crate::read::ellipsize(name, 60)),
        );
        let mut close: Vec<&&str> = known.iter().filter(|k| near(k, name)).collect();
        // The closest first; ties alphabetically, for stable output.
        close.sort_by_key(|k| (edit_distance(&k.to_lowercase(), &name.to_lowercase()), **k));
        d = match close.first() {
            Some(k) => d.with_help(format!("did you mean `{k}`?")),
            None => d.with_help(format!(
                "define the {kind} first, or use one of the existing ones"
            )),
        };
        self.push(d);
    }

    fn edges(&mut self) {
        let index = op_index(self.task);
        let mut seen: HashSet<(&str, &str)> =
            HashSet::with_capacity_and_hasher(self.task.edges.len(), Default::default());
        let mut names: Option<HashSet<&str>> = None;
        for e in &self.task.edges {
            for (end, name) in [("from", &e.from), ("to", &e.to)] {
                if !index.contains_key(name.as_str()) {
                    let names = names.get_or_insert_with(|| index.keys().copied().collect());
                    let p = path::edge(&e.from, &e.to);
                    self.unknown(
                        Code::UnknownOperation,
                        "operation",
                        name,
                        e.loc.attr(end),
                        path::attr(&p, end),
                        names,
                    );
                }
            }
            if !seen.insert((e.from.as_str(), e.to.as_str())) {
                self.push(
                    Diagnostic::new(
                        Code::DuplicateEdge,
                        e.loc.span,
                        path::edge(&e.from, &e.to),
                        format!("the edge from `{}` to `{}` is written twice", e.from, e.to),
                    )
                    .with_help("delete one of them"),
                );
            }
        }
    }

    fn cycles(&mut self, graph: &Precedence) {
        let t = self.task;
        let mut reported: HashSet<Vec<usize>> = HashSet::default();
        for cycle in graph.cycles(50) {
            let mut key = cycle.clone();
            key.sort_unstable();
            if !reported.insert(key) {
                continue;
            }
            let names: Vec<String> = cycle
                .iter()
                .map(|&i| format!("`{}`", t.operations[i].id))
                .collect();
            let first = &t.operations[cycle[0]];
            let message = if cycle.len() == 1 {
                format!("operation `{}` is its own predecessor", first.id)
            } else {
                format!(
                    "the precedence graph has a cycle: {} -> {}",
                    names.join(" -> "),
                    names[0]
                )
            };
            // Underline the edge that closes the cycle, so the fix is one click away.
            let last = &t.operations[cycle[cycle.len() - 1]].id;
            let closing = t.edges.iter().find(|e| &e.from == last && e.to == first.id);
            let (span, p) = match closing {
                Some(e) => (e.loc.span, path::edge(&e.from, &e.to)),
                None => (first.loc.span, path::operation(&first.id)),
            };
            self.push(Diagnostic::new(Code::Cycle, span, p, message).with_help(
                "an operation cannot wait for itself: remove one of the edges on the cycle",
            ));
        }
    }

    fn reach(&mut self) {
        let t = self.task;
        if t.robots.is_empty() {
            return;
        }
        for p in &t.positions {
            // Unreadable coordinates are already reported (E006); no distance to judge.
            if !(p.x.is_finite() && p.y.is_finite()) {
                continue;
            }
            // The height counts: the robot's base stands at z = 0 of its frame.
            let z = p.z.filter(|z| z.is_finite()).unwrap_or(0.0);
            let distance = |r: &crate::model::Robot| (p.x - r.x).hypot(p.y - r.y).hypot(z);
            let reachable = t.robots.iter().any(|r| match r.reach {
                None => true,
                Some(reach) => distance(r) <= reach,
            });
            if !reachable {
                let (d, r) = t.robots.iter().map(|r| (distance(r), r)).fold(
                    (f64::INFINITY, &t.robots[0]),
                    |a, b| if b.0 < a.0 { b } else { a },
                );
                let who = if t.robots.len() == 1 {
                    "the robot".to_string()
                } else {
                    "any robot".to_string()
                };
                self.push(
                    Diagnostic::new(
                        Code::OutOfReach,
                        p.loc.span,
                        path::position(&p.id),
                        format!(
                            "position `{}` is out of reach of {who}: it is {d:.2} m from `{}`, which reaches {:.2} m",
                            p.id,
                            r.id,
                            r.reach.unwrap_or_default()
                        ),
                    )
                    .with_help("a human can still do operations there; move the position closer if the robot should help"),
                );
            }
        }
    }

    fn spacing(&mut self) {
        let t = self.task;
        let type_size: HashMap<&str, f64> = t
            .object_types
            .iter()
            .map(|x| (x.id.as_str(), x.size))
            .collect();
        let object_size: HashMap<&str, f64> = t
            .objects
            .iter()
            .filter_map(|o| {
                type_size
                    .get(o.object_type.as_str())
                    .map(|s| (o.id.as_str(), *s))
            })
            .collect();
        let mut size_at: HashMap<&str, f64> = HashMap::default();
        let mut note = |pos: &'a str, object: &str| {
            if let Some(&s) = object_size.get(object) {
                let e = size_at.entry(pos).or_insert(0.0);
                *e = e.max(s);
            }
        };
        for o in &t.objects {
            note(o.at.as_str(), &o.id);
        }
        for op in &t.operations {
            if let Some(template) = self.registry.get(&op.template)
                && template.params().iter().all(|p| op.param(p.name).is_some())
            {
                for e in template.effects(op) {
                    note(e.position(), e.object());
                }
            }
        }
        let max = size_at.values().copied().fold(0.0, f64::max);
        if max <= 0.0 {
            return;
        }
        // A grid of cells as large as the largest object: only neighbouring cells can clash.
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::default();
        let cell = |x: f64| (x / max).floor() as i64;
        let mut first_of: HashMap<&str, usize> = HashMap::default();
        for (i, p) in t.positions.iter().enumerate() {
            first_of.entry(p.id.as_str()).or_insert(i);
        }
        for (i, p) in t.positions.iter().enumerate() {
            if first_of.get(p.id.as_str()) == Some(&i) && size_at.contains_key(p.id.as_str()) {
                grid.entry((cell(p.x), cell(p.y))).or_default().push(i);
            }
        }
        let mut found = Vec::new();
        for (i, p) in t.positions.iter().enumerate() {
            let Some(&sp) = size_at.get(p.id.as_str()) else {
                continue;
            };
            if first_of.get(p.id.as_str()) != Some(&i) {
                continue;
            }
            let (cx, cy) = (cell(p.x), cell(p.y));
            for dx in -1..=1 {
                for dy in -1..=1 {
                    // A coordinate of 1e308 saturates its cell at i64::MAX: no neighbour
                    // beyond it (an overflow was a panic in debug builds).
                    let (Some(nx), Some(ny)) = (cx.checked_add(dx), cy.checked_add(dy)) else {
                        continue;
                    };
                    for &j in grid.get(&(nx, ny)).map(Vec::as_slice).unwrap_or_default() {
                        if j <= i {
                            continue;
                        }
                        let q = &t.positions[j];
                        let sq = size_at.get(q.id.as_str()).copied().unwrap_or(0.0);
                        let need = sp.max(sq);
                        let d = ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt();
                        if d < need {
                            found.push((i, j, d, need));
                        }
                    }
                }
            }
        }
        found.sort_by_key(|&(i, j, _, _)| (j, i));
        for (i, j, d, need) in found {
            let (p, q) = (&t.positions[i], &t.positions[j]);
            self.push(
                Diagnostic::new(
                    Code::PositionsTooClose,
                    q.loc.span,
                    path::position(&q.id),
                    format!("positions `{}` and `{}` are only {:.3} m apart, but objects {:.3} m wide lie there", p.id, q.id, d, need),
                )
                .with_related(p.loc.span, format!("`{}` is here", p.id))
                .with_help("objects there would touch; move the positions apart"),
            );
        }
    }

    fn object_flow(&mut self, world: &World<'a>, refs_ok: &[bool], uncertain: &HashSet<&str>) {
        let t = self.task;
        let mut moves: HashMap<&str, Vec<usize>> = HashMap::default();
        for (i, effects) in world.effects.iter().enumerate() {
            if !refs_ok[i] {
                continue;
            }
            for e in effects {
                if let Effect::Take { object, from } = e {
                    moves.entry(object).or_default().push(i);
                    let to = effects.iter().find_map(|e| match e {
                        Effect::Put { object: o, to } if o == object => Some(*to),
                        _ => None,
                    });
                    if to == Some(*from) {
                        let op = &t.operations[i];
                        self.push(
                            Diagnostic::new(Code::ObjectFlow, op.loc.attr("to"), path::attr(&path::operation(&op.id), "to"), format!("operation `{}` picks `{object}` at `{from}` and puts it back at the same position", op.id))
                                .with_help("give the operation a different target position"),
                        );
                    }
                }
            }
        }
        let mut reach = world.reach.borrow_mut();
        let mut seen: HashSet<&str> = HashSet::default();
        for obj in &t.objects {
            // A second object with the same id is reported as E101; judging the moves
            // against where it lies too would blame the operations for the duplicate.
            if !seen.insert(obj.id.as_str()) || uncertain.contains(obj.id.as_str()) {
                continue;
            }
            let Some(ops) = moves.get_mut(obj.id.as_str()) else {
                continue;
            };
            ops.sort_by_key(|&i| reach.rank(i));
            let mut at = obj.at.as_str();
            let mut at_from: Option<usize> = None;
            for (k, &i) in ops.iter().enumerate() {
                let op = &t.operations[i];
                if k > 0 {
                    let prev = ops[k - 1];
                    if !reach.reaches(prev, i) {
                        self.explained.insert((prev.min(i), prev.max(i)));
                        let other = &t.operations[prev];
                        self.push(
                            Diagnostic::new(
                                Code::ObjectFlow,
                                op.loc.span,
                                path::operation(&op.id),
                                format!("operations `{}` and `{}` both move `{}`, but neither is ordered before the other", other.id, op.id, obj.id),
                            )
                            .with_related(other.loc.span, format!("`{}` is here", other.id))
                            .with_help(format!("add a precedence edge between `{}` and `{}` in the order they must happen", other.id, op.id)),
                        );
                    }
                }
                let from = world.effects[i].iter().find_map(|e| match e {
                    Effect::Take { object, from } if *object == obj.id => Some(*from),
                    _ => None,
                });
                if let Some(from) = from
                    && from != at
                {
                    self.misplaced.insert((i, from));
                    let why = match at_from {
                        None => format!("`{}` initially lies at `{at}`", obj.id),
                        Some(p) => format!("`{}` put it at `{at}`", t.operations[p].id),
                    };
                    self.push(
                        Diagnostic::new(
                            Code::ObjectFlow,
                            op.loc.attr("from"),
                            path::attr(&path::operation(&op.id), "from"),
                            format!(
                                "operation `{}` picks `{}` at `{from}`, but {why}",
                                op.id, obj.id
                            ),
                        )
                        .with_help(format!(
                            "pick it at `{at}`, or fix the operation that moves it there"
                        )),
                    );
                }
                if let Some(to) = world.effects[i].iter().find_map(|e| match e {
                    Effect::Put { object, to } if *object == obj.id => Some(*to),
                    _ => None,
                }) {
                    at = to;
                    at_from = Some(i);
                }
            }
        }
    }

    fn ambiguous_positions(&mut self, world: &World, refs_ok: &[bool]) {
        let t = self.task;
        let mut reach = world.reach.borrow_mut();
        let mut reported: HashSet<(usize, usize)> = HashSet::default();
        for (pos, users) in &world.at_position {
            let mut candidates: Vec<Pair> = Vec::new();
            for (x, &(a, ka)) in users.iter().enumerate() {
                for &(b, kb) in &users[x + 1..] {
                    if a == b || !refs_ok[a] || !refs_ok[b] || !conflicting(ka, kb) {
                        continue;
                    }
                    let (a, ka, b, kb) = if a < b {
                        (a, ka, b, kb)
                    } else {
                        (b, kb, a, ka)
                    };
                    if self.explained.contains(&(a, b))
                        || self.misplaced.contains(&(a, *pos))
                        || self.misplaced.contains(&(b, *pos))
                        || reach.ordered(a, b)
                    {
                        continue;
                    }
                    candidates.push((a, ka, b, kb));
                }
            }
            // Two objects that both pass through the position (load, stamp and unload
            // each) make up to nine unordered pairs, all fixed by one edge. Report one
            // pair per two objects: the last operation of the object that comes first
            // with the first operation of the other, which is where the edge goes.
            let object = |i: usize| {
                world.effects[i]
                    .iter()
                    .find(|e| e.position() == *pos)
                    .map_or("", |e| e.object())
            };
            let mut groups: Vec<((&str, &str), Vec<Pair>)> = Vec::new();
            for c in candidates {
                let (oa, ob) = (object(c.0), object(c.2));
                let key = if oa <= ob { (oa, ob) } else { (ob, oa) };
                match groups.iter_mut().find(|(k, _)| *k == key) {
                    Some((_, g)) => g.push(c),
                    None => groups.push((key, vec![c])),
                }
            }
            for ((o1, o2), group) in groups {
                let ops_of = |o: &str| -> Vec<usize> {
                    let mut v: Vec<usize> = group
                        .iter()
                        .flat_map(|c| [c.0, c.2])
                        .filter(|&i| object(i) == o)
                        .collect();
                    v.sort_by_key(|&i| reach.rank(i));
                    v
                };
                let (first, second) = (ops_of(o1), ops_of(o2));
                let (earlier, later) = match (first.first(), second.first()) {
                    (Some(&f), Some(&s)) if reach.rank(s) < reach.rank(f) => (second, first),
                    _ => (first, second),
                };
                let best = earlier.last().zip(later.first()).and_then(|(&x, &y)| {
                    group
                        .iter()
                        .find(|c| (c.0, c.2) == (x.min(y), x.max(y)))
                        .copied()
                });
                let Some((a, ka, b, kb)) = best.or(group.first().copied()) else {
                    continue;
                };
                if !reported.insert((a, b)) {
                    continue;
                }
                let (oa, ob) = (&t.operations[a], &t.operations[b]);
                self.push(
                    Diagnostic::new(
                        Code::AmbiguousPosition,
                        ob.loc.span,
                        path::operation(&ob.id),
                        format!(
                            "`{}` {} `{pos}` and `{}` {} it, but neither is ordered before the other",
                            ob.id,
                            kb.verb(),
                            oa.id,
                            ka.verb()
                        ),
                    )
                    .with_related(oa.loc.span, format!("`{}` is here", oa.id))
                    .with_help(format!("add a precedence edge between `{}` and `{}` so everyone knows which comes first", oa.id, ob.id)),
                );
            }
        }
    }

    fn covered_picks_and_stamps(
        &mut self,
        world: &World<'a>,
        refs_ok: &[bool],
        uncertain: &HashSet<&str>,
    ) {
        let t = self.task;
        for (i, effects) in world.effects.iter().enumerate() {
            if !refs_ok[i] {
                continue;
            }
            let op = &t.operations[i];
            for e in effects {
                if uncertain.contains(e.position()) || uncertain.contains(e.object()) {
                    continue;
                }
                match e {
                    Effect::Take { object, from } => {
                        let stack = world.stack_before(i, from);
                        if let Some(k) = stack.iter().position(|o| o == object)
                            && k + 1 != stack.len()
                        {
                            let top = stack[stack.len() - 1];
                            self.push(
                                    Diagnostic::new(
                                        Code::CoveredPick,
                                        op.loc.attr("object"),
                                        path::attr(&path::operation(&op.id), "object"),
                                        format!("operation `{}` picks `{object}` at `{from}`, but `{top}` will lie on top of it then", op.id),
                                    )
                                    .with_help(format!("first move `{top}` away, and order that operation before `{}`", op.id)),
                                );
                        }
                    }
                    Effect::Process { object, at, mark } => {
                        // A mark cannot be made twice: the later operation's precondition
                        // (`not-stamped`) could never hold, and even `oracle` stalled.
                        let first = mark.and_then(|m| {
                            (0..i).find(|&x| {
                                refs_ok[x]
                                    && world.effects[x].iter().any(|e| {
                                        matches!(e, Effect::Process { object: o, mark: Some(k), .. } if o == object && *k == m)
                                    })
                            })
                        });
                        if let Some(x) = first {
                            let other = &t.operations[x].id;
                            self.push(
                                Diagnostic::new(
                                    Code::StampTarget,
                                    op.loc.attr("object"),
                                    path::attr(&path::operation(&op.id), "object"),
                                    format!("`{}` stamps `{object}`, which `{other}` stamps already: an object is stamped once, so `{}` could never begin", op.id, op.id),
                                )
                                .with_help(format!("remove `{}` or `{other}`, or give one of them another object", op.id)),
                            );
                            continue;
                        }
                        let stack = world.stack_before(i, at);
                        if stack.last() == Some(object) {
                            continue;
                        }
                        // Where the object is then tells a wrong position from a missing edge.
                        let place = world.place_before(i, object);
                        // An operation that brings the object here but is not ordered
                        // before this one: then the edge is what is missing.
                        let brings = (0..world.effects.len()).find(|&x| {
                            x != i
                                && world.effects[x].iter().any(|e| {
                                    matches!(e, Effect::Put { object: o, to } if o == object && to == at)
                                })
                                && !world.reach.borrow_mut().reaches(x, i)
                        });
                        let message = match (stack.last(), place, brings) {
                            (_, Some(place), Some(x)) if place != *at => format!(
                                "`{}` works on `{object}` at `{at}`, but `{}`, which brings it there, is not ordered before it",
                                op.id, t.operations[x].id
                            ),
                            (_, Some(place), None) if place != *at => format!(
                                "`{}` works on `{object}` at `{at}`, but `{object}` is expected at `{place}` then",
                                op.id
                            ),
                            (None, _, _) => {
                                format!("no object is expected at `{at}` when `{}` runs", op.id)
                            }
                            (Some(top), _, _) => format!(
                                "`{}` works on `{object}`, but `{top}` is expected on top at `{at}` then",
                                op.id
                            ),
                        };
                        let help = match (place, brings) {
                            (Some(place), Some(x)) if place != *at => format!(
                                "add a precedence edge from `{}` to `{}`",
                                t.operations[x].id, op.id
                            ),
                            (Some(place), None) if place != *at => {
                                format!("write at=\"{place}\", where `{object}` lies then")
                            }
                            _ => format!(
                                "order `{}` after the operation that puts `{object}` at `{at}`",
                                op.id
                            ),
                        };
                        self.misplaced.insert((i, at));
                        self.push(
                            Diagnostic::new(
                                Code::StampTarget,
                                op.loc.attr("at"),
                                path::attr(&path::operation(&op.id), "at"),
                                message,
                            )
                            .with_help(help),
                        );
                    }
                    Effect::Put { .. } => {}
                }
            }
        }
    }

    fn conditions_match(&mut self, generated: &[Conditions]) {
        for (op, g) in self.task.operations.iter().zip(generated) {
            for (block, expected, name) in [(&op.pre, &g.pre, "pre"), (&op.post, &g.post, "post")] {
                let Some(block) = block else { continue };
                if block.overridden || &block.conditions == expected {
                    continue;
                }
                let show = |c: &[Condition]| {
                    if c.is_empty() {
                        "none".to_string()
                    } else {
                        c.iter()
                            .map(|c| c.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    }
                };
                self.push(
                    Diagnostic::new(
                        Code::ConditionsDiffer,
                        block.loc.span,
                        format!("{}/{name}", path::operation(&op.id)),
                        format!(
                            "the <{name}> of `{}` differs from the generated one: the file says {}; the model implies {}",
                            op.id,
                            show(&block.conditions),
                            show(expected)
                        ),
                    )
                    .with_help(format!("run `flexteam conditions` to regenerate it, or write <{name} override=\"true\"> to keep yours")),
                );
            }
        }
    }
}

/// Two operations (lower index first) and how each uses a position.
type Pair = (usize, Use, usize, Use);

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Use {
    Take,
    Put,
    Process,
}

impl Use {
    fn verb(self) -> &'static str {
        match self {
            Use::Take => "picks from",
            Use::Put => "puts onto",
            Use::Process => "works at",
        }
    }
}

/// Pairs of uses of one position whose order changes the outcome.
fn conflicting(a: Use, b: Use) -> bool {
    matches!(
        (a, b),
        (Use::Put, _) | (_, Use::Put) | (Use::Take, Use::Process) | (Use::Process, Use::Take)
    )
}

fn near(a: &str, b: &str) -> bool {
    let (a, b) = (a.to_lowercase(), b.to_lowercase());
    if a == b {
        return true;
    }
    let len = a.chars().count().max(b.chars().count());
    len > 2 && (edit_distance(&a, &b) <= (len / 4).max(1) || same_parts(&a, &b))
}

/// The same hyphen-separated parts in another order: `lid-1-in` for `lid-in-1`.
fn same_parts(a: &str, b: &str) -> bool {
    fn parts(s: &str) -> Vec<&str> {
        let mut p: Vec<&str> = s.split('-').collect();
        p.sort_unstable();
        p
    }
    a.contains('-') && parts(a) == parts(b)
}

/// The stacks the model expects, per operation, from the initial state and the
/// operations ordered before it.
struct World<'a> {
    task: &'a Task,
    registry: &'a Registry,
    effects: Vec<Vec<Effect<'a>>>,
    /// Per position, the operations using it, in topological order.
    at_position: Vec<(&'a str, Vec<(usize, Use)>)>,
    position_index: HashMap<&'a str, usize>,
    initial: HashMap<&'a str, Vec<&'a str>>,
    reach: RefCell<Reach<'a>>,
    types: HashMap<&'a str, &'a str>,
}

impl<'a> World<'a> {
    fn new(
        task: &'a Task,
        registry: &'a Registry,
        graph: &'a Precedence,
        order: &[usize],
        refs_ok: &[bool],
    ) -> Self {
        let reach = Reach::new(graph, order);
        let effects: Vec<Vec<Effect<'a>>> = task
            .operations
            .iter()
            .zip(refs_ok)
            .map(|(op, ok)| match (ok, registry.get(&op.template)) {
                (true, Some(t)) => t.effects(op),
                _ => Vec::new(),
            })
            .collect();
        let mut position_index: HashMap<&str, usize> = HashMap::default();
        let mut at_position: Vec<(&str, Vec<(usize, Use)>)> = Vec::new();
        for &i in order {
            for e in &effects[i] {
                let pos = e.position();
                let k = *position_index.entry(pos).or_insert_with(|| {
                    at_position.push((pos, Vec::new()));
                    at_position.len() - 1
                });
                let u = match e {
                    Effect::Take { .. } => Use::Take,
                    Effect::Put { .. } => Use::Put,
                    Effect::Process { .. } => Use::Process,
                };
                at_position[k].1.push((i, u));
            }
        }
        let mut initial: HashMap<&str, Vec<&str>> = HashMap::default();
        for o in &task.objects {
            initial
                .entry(o.at.as_str())
                .or_default()
                .push(o.id.as_str());
        }
        let types = task
            .objects
            .iter()
            .map(|o| (o.id.as_str(), o.object_type.as_str()))
            .collect();
        World {
            task,
            registry,
            effects,
            at_position,
            position_index,
            initial,
            reach: RefCell::new(reach),
            types,
        }
    }

    /// Where `object` lies right before operation `op` runs: where the last move ordered
    /// before `op` put it, else where it lies initially. Only called to explain an error.
    fn place_before(&self, op: usize, object: &str) -> Option<&'a str> {
        let mut reach = self.reach.borrow_mut();
        let mut place = self
            .task
            .objects
            .iter()
            .find(|o| o.id == object)
            .map(|o| o.at.as_str());
        let mut last: Option<usize> = None;
        for (x, effects) in self.effects.iter().enumerate() {
            for e in effects {
                if let Effect::Put { object: o, to } = e
                    && *o == object
                    && reach.reaches(x, op)
                    && last.is_none_or(|l| reach.rank(l) < reach.rank(x))
                {
                    last = Some(x);
                    place = Some(*to);
                }
            }
        }
        place
    }

    /// The stack at a position right before operation `op` runs, bottom first.
    fn stack_before(&self, op: usize, position: &str) -> Vec<&'a str> {
        let mut stack: Vec<&str> = self.initial.get(position).cloned().unwrap_or_default();
        let Some(&k) = self.position_index.get(position) else {
            return stack;
        };
        let mut reach = self.reach.borrow_mut();
        for &(x, _) in &self.at_position[k].1 {
            if x == op || !reach.reaches(x, op) {
                continue;
            }
            for e in &self.effects[x] {
                match e {
                    Effect::Take { object, from } if *from == position => {
                        if let Some(i) = stack.iter().rposition(|o| o == object) {
                            stack.remove(i);
                        }
                    }
                    Effect::Put { object, to } if *to == position => stack.push(object),
                    _ => {}
                }
            }
        }
        stack
    }

    fn generate(&self) -> Vec<Conditions> {
        self.task
            .operations
            .iter()
            .enumerate()
            .map(|(i, op)| match self.registry.get(&op.template) {
                Some(t) => t.conditions(op, &OpWorld { world: self, op: i }),
                None => Conditions::default(),
            })
            .collect()
    }
}

struct OpWorld<'w, 'a> {
    world: &'w World<'a>,
    op: usize,
}

impl ExpectedWorld for OpWorld<'_, '_> {
    fn top(&self, position: &str) -> Expected<'_> {
        match self.world.stack_before(self.op, position).last() {
            None => Expected::Empty,
            Some(id) => Expected::Object {
                id,
                object_type: self.world.types.get(id).copied().unwrap_or_default(),
            },
        }
    }

    fn type_of(&self, object: &str) -> Option<&str> {
        self.world.types.get(object).copied()
    }
}
