//! The independent trace checker: replays a run's physical events from the task's initial
//! state and reports every way the trace contradicts the model or the laws of the cell.
//!
//! It judges the simulator, so it never uses the simulator's code or world types: the
//! replay is [`World`], built from the task model alone, and conditions are evaluated on
//! the replayed true state. Every violation is located by the trace line of its event.

use crate::event::{Body, How, Line, Saw, parse_lenient};
use crate::world::{Problem, World};
use flexteam_model::Task;
use flexteam_model::graph::Precedence;
use flexteam_model::template::{Conditions, Effect, Registry};
use serde::Serialize;
use std::collections::{BTreeMap, HashMap, HashSet};

/// What kind of rule a violation breaks; `code()` is stable for tools and tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// A line is not a valid event.
    Parse,
    /// The task itself cannot be checked against (unknown template, cycle).
    Model,
    /// `start` missing, not first, repeated, or naming another task.
    Start,
    /// `end` missing or repeated, or events after it.
    End,
    /// `t` not finite, negative, or going back.
    Time,
    /// An operation, object or position the task does not have.
    UnknownRef,
    /// A pick that cannot happen: not on top there, or the hand is full.
    Pick,
    /// A pick of an object another agent holds.
    HeldTwice,
    /// A place of an object the agent does not hold.
    Place,
    /// A stamp with nothing there, or on an object already stamped.
    Stamp,
    /// A physical event that does not match the next effect of the operation it serves.
    Effect,
    /// An agent acts before it joined, after it left or on a break, or leaves holding an object.
    Absent,
    /// A dispatch while the operation's preconditions were false in the true world.
    InvalidDispatch,
    /// A dispatch while the robot still executes another operation.
    Busy,
    /// A robot's pick, place, stamp, executed `complete` or `fail` without a dispatch of that operation.
    /// (Humans do not dispatch; a human's `executed` completion is checked against its effects,
    /// and a human's `fail` is a race lost to a quicker agent.)
    Undispatched,
    /// An agent completes an operation twice, or two agents claim to have executed it.
    CompleteTwice,
    /// A `complete` before the operation's effects all happened, or `executed` by an agent that did not do them.
    CompleteEarly,
    /// `end.completed` but the world is not the goal state.
    Goal,
    /// `end.completed` but an operation has no `complete`.
    MissingComplete,
    /// `end.stalled` together with `end.completed`.
    StalledCompleted,
    /// The run's reported figures disagree with the trace.
    ReportMismatch,
}

impl Kind {
    pub fn code(self) -> &'static str {
        match self {
            Kind::Parse => "parse",
            Kind::Model => "model",
            Kind::Start => "start",
            Kind::End => "end",
            Kind::Time => "time",
            Kind::UnknownRef => "unknown-ref",
            Kind::Pick => "pick",
            Kind::HeldTwice => "held-twice",
            Kind::Place => "place",
            Kind::Stamp => "stamp",
            Kind::Effect => "effect",
            Kind::Absent => "absent",
            Kind::InvalidDispatch => "invalid-dispatch",
            Kind::Busy => "busy",
            Kind::Undispatched => "undispatched",
            Kind::CompleteTwice => "complete-twice",
            Kind::CompleteEarly => "complete-early",
            Kind::Goal => "goal",
            Kind::MissingComplete => "missing-complete",
            Kind::StalledCompleted => "stalled-completed",
            Kind::ReportMismatch => "report-mismatch",
        }
    }
}

/// One broken rule.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// 1-based trace line of the event; 0 for findings about the run as a whole.
    pub line: usize,
    pub kind: Kind,
    pub message: String,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            write!(f, "[{}] {}", self.kind.code(), self.message)
        } else {
            write!(
                f,
                "line {}: [{}] {}",
                self.line,
                self.kind.code(),
                self.message
            )
        }
    }
}

/// Figures the checker counted while replaying, whatever the verdict.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    pub events: usize,
    pub dispatches: u64,
    /// Dispatches whose preconditions were false in the replayed true world.
    pub invalid_dispatches: u64,
    /// Robots' `fail` events (a person's failed attempt is no dispatch).
    pub failed_dispatches: u64,
    pub completes: u64,
    /// `sense` events.
    pub images: u64,
    /// Positions perception classified (one per `seen` entry).
    pub positions_seen: u64,
    /// Of those, answered `unknown` (occlusion or doubt; not an error).
    pub seen_unknown: u64,
    /// Of those, answered with a type, `empty` or stamp that the true world contradicts.
    pub seen_wrong: u64,
    /// Per agent, the operations whose effects it carried out, in the order finished.
    pub done_by: BTreeMap<String, Vec<String>>,
    /// The task the first `start` names, when there is one.
    pub task: Option<String>,
    /// From `end`, when there is one.
    pub completed: Option<bool>,
    pub stalled: Option<bool>,
    pub end_t: Option<f64>,
}

/// The verdict on a trace.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Report {
    /// In trace order; run-wide findings (line 0) last.
    pub violations: Vec<Violation>,
    pub stats: Stats,
}

impl Report {
    pub fn is_ok(&self) -> bool {
        self.violations.is_empty()
    }

    /// Whether some violation is of this kind.
    pub fn has(&self, kind: Kind) -> bool {
        self.violations.iter().any(|v| v.kind == kind)
    }
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.violations.is_empty() {
            return writeln!(f, "trace ok ({} events)", self.stats.events);
        }
        writeln!(
            f,
            "{} violation{} in {} events:",
            self.violations.len(),
            if self.violations.len() == 1 { "" } else { "s" },
            self.stats.events
        )?;
        for v in &self.violations {
            writeln!(f, "  {v}")?;
        }
        Ok(())
    }
}

/// Figures a run reported about itself (its RUN JSON), to compare with the replay.
/// `None` fields are not compared.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reported {
    pub invalid_dispatches: Option<u64>,
    pub failed_dispatches: Option<u64>,
    pub completed: Option<bool>,
    pub stalled: Option<bool>,
    /// Operations done per agent; agents missing here count as 0.
    pub done_by: Option<BTreeMap<String, u64>>,
}

impl Reported {
    /// Picks the comparable figures out of one RUN object of `simulate --json`;
    /// fields that are absent or of another type are left out of the comparison.
    pub fn from_run(run: &serde_json::Value) -> Self {
        let done_by = run.get("done_by").and_then(|d| d.as_object()).map(|m| {
            m.iter()
                .filter_map(|(k, v)| v.as_u64().map(|n| (k.clone(), n)))
                .collect()
        });
        Reported {
            invalid_dispatches: run.get("invalid_dispatches").and_then(|v| v.as_u64()),
            failed_dispatches: run.get("failed_dispatches").and_then(|v| v.as_u64()),
            completed: run.get("completed").and_then(|v| v.as_bool()),
            stalled: run.get("stalled").and_then(|v| v.as_bool()),
            done_by,
        }
    }
}

/// How to check: the templates (for custom ones) and the run's own figures.
#[derive(Clone, Debug, Default)]
pub struct Options<'r> {
    /// `None`: the built-in templates.
    pub registry: Option<&'r Registry>,
    pub reported: Reported,
}

/// Checks a trace against the task and its effective conditions (per operation, file
/// order, as `flexteam_model::load` gives them), with the built-in templates.
pub fn check(task: &Task, conditions: &[Conditions], trace: &str) -> Report {
    check_with(task, conditions, trace, &Options::default())
}

/// [`check`] with custom templates and the run's reported figures to compare.
pub fn check_with(
    task: &Task,
    conditions: &[Conditions],
    trace: &str,
    options: &Options<'_>,
) -> Report {
    let default_registry;
    let registry = match options.registry {
        Some(r) => r,
        None => {
            default_registry = Registry::default();
            &default_registry
        }
    };
    let (lines, errors) = parse_lenient(trace);
    let mut c = Checker::new(task, conditions, registry, &lines);
    for e in errors {
        c.violations.push(Violation {
            line: e.line,
            kind: Kind::Parse,
            message: e.message,
        });
    }
    for l in &lines {
        c.event(l);
    }
    c.finish(lines.last().map(|l| l.line).unwrap_or(0), &options.reported);
    c.violations
        .sort_by_key(|v| if v.line == 0 { usize::MAX } else { v.line });
    Report {
        violations: c.violations,
        stats: c.stats,
    }
}

/// The agents of a trace that act as robots: those that dispatch or sense, and those that
/// report a `fail` but never join, leave or take a break, as only people do.
///
/// A `fail` alone does not make a robot: a person who finds the object gone or already
/// stamped (someone was quicker) fails too, and taking that person for a robot made every
/// one of their steps an undispatched one. A `complete` says nothing either: the simulator
/// also completes a person's own operations (`executed`).
pub fn robots<'e>(bodies: impl IntoIterator<Item = &'e Body> + Clone) -> HashSet<&'e str> {
    let people: HashSet<&str> = bodies
        .clone()
        .into_iter()
        .filter(|b| {
            matches!(
                b,
                Body::Join { .. }
                    | Body::Leave { .. }
                    | Body::BreakStart { .. }
                    | Body::BreakEnd { .. }
            )
        })
        .filter_map(Body::agent)
        .collect();
    bodies
        .into_iter()
        .filter_map(|b| match b {
            Body::Dispatch { agent, .. } | Body::Sense { agent, .. } => Some(agent.as_str()),
            Body::Fail { agent, .. } if !people.contains(agent.as_str()) => Some(agent.as_str()),
            _ => None,
        })
        .collect()
}

/// A robot's dispatch that has not yet ended in `complete` or `fail`.
#[derive(Clone, Debug)]
struct Open {
    op: String,
    line: usize,
}

struct Checker<'t> {
    task: &'t Task,
    conditions: &'t [Conditions],
    world: World<'t>,
    ops: HashMap<&'t str, usize>,
    effects: Vec<Vec<Effect<'t>>>,
    /// Per operation: how many of its effects happened, and by whom.
    progress: Vec<usize>,
    performer: Vec<Option<String>>,
    /// Per operation: the agent that claimed `executed`, and whether anyone completed it.
    executed_by: Vec<Option<String>>,
    completed_any: Vec<bool>,
    completed_by: HashSet<(String, usize)>,
    /// Agents that act as robots ([`robots`]).
    robots: HashSet<String>,
    open: HashMap<String, Open>,
    /// Agents that left or are on a break, with the reason.
    away: HashMap<String, &'static str>,
    last_t: Option<f64>,
    seen_start: bool,
    end_line: Option<usize>,
    first: bool,
    violations: Vec<Violation>,
    stats: Stats,
}

impl<'t> Checker<'t> {
    fn new(
        task: &'t Task,
        conditions: &'t [Conditions],
        registry: &Registry,
        lines: &[Line],
    ) -> Self {
        let mut violations = Vec::new();
        let effects: Vec<Vec<Effect<'t>>> = task
            .operations
            .iter()
            .map(|op| match registry.get(&op.template) {
                Some(t) => t.effects(op),
                None => {
                    violations.push(Violation {
                        line: 0,
                        kind: Kind::Model,
                        message: format!(
                            "operation {} uses the unknown template `{}`; its effects are not checked",
                            op.id, op.template
                        ),
                    });
                    Vec::new()
                }
            })
            .collect();
        if conditions.len() != task.operations.len() {
            violations.push(Violation {
                line: 0,
                kind: Kind::Model,
                message: format!(
                    "{} condition sets for {} operations; dispatches of the others are not checked",
                    conditions.len(),
                    task.operations.len()
                ),
            });
        }
        let robots = robots(lines.iter().map(|l| &l.event.body))
            .into_iter()
            .map(str::to_string)
            .collect();
        // An agent whose first `join` or `leave` is a `join` is not in the cell before it
        // (one whose first is a `leave` was there from the start).
        let mut away = HashMap::new();
        let mut decided = HashSet::new();
        for l in lines {
            if let Body::Join { agent } | Body::Leave { agent } = &l.event.body
                && decided.insert(agent.as_str())
                && matches!(l.event.body, Body::Join { .. })
            {
                away.insert(agent.to_string(), "has not joined yet");
            }
        }
        let n = task.operations.len();
        Checker {
            task,
            conditions,
            world: World::initial(task),
            ops: op_index(task),
            effects,
            progress: vec![0; n],
            performer: vec![None; n],
            executed_by: vec![None; n],
            completed_any: vec![false; n],
            completed_by: HashSet::new(),
            robots,
            open: HashMap::new(),
            away,
            last_t: None,
            seen_start: false,
            end_line: None,
            first: true,
            violations,
            stats: Stats::default(),
        }
    }

    fn report(&mut self, line: usize, kind: Kind, message: impl Into<String>) {
        self.violations.push(Violation {
            line,
            kind,
            message: message.into(),
        });
    }

    fn op(&mut self, line: usize, op: &str) -> Option<usize> {
        let i = self.ops.get(op).copied();
        if i.is_none() {
            self.report(
                line,
                Kind::UnknownRef,
                format!("the task has no operation `{op}`"),
            );
        }
        i
    }

    fn is_done(&self, i: usize) -> bool {
        self.progress[i] >= self.effects[i].len()
    }

    fn event(&mut self, l: &Line) {
        let (line, t, body) = (l.line, l.event.t, &l.event.body);
        self.stats.events += 1;
        self.time(line, t);
        let first = std::mem::replace(&mut self.first, false);
        if let Some(end) = self.end_line {
            self.report(
                line,
                Kind::End,
                format!("`{}` after the run ended (line {end})", body.kind()),
            );
        }
        match body {
            Body::Start { .. } => {}
            _ if first => self.report(
                line,
                Kind::Start,
                format!("the trace begins with `{}`, not `start`", body.kind()),
            ),
            _ => {}
        }
        if let Some(agent) = body.agent()
            && (body.is_physical() || matches!(body, Body::Dispatch { .. }))
            && let Some(why) = self.away.get(agent)
        {
            let msg = format!("{agent} does `{}` while it {why}", body.kind());
            self.report(line, Kind::Absent, msg);
        }
        match body {
            Body::Start { task, .. } => {
                if self.seen_start {
                    self.report(line, Kind::Start, "a second `start`");
                } else if !first {
                    self.report(line, Kind::Start, "`start` is not the first event");
                }
                if !self.seen_start {
                    self.stats.task = Some(task.clone());
                }
                self.seen_start = true;
                if *task != self.task.name {
                    let msg = format!(
                        "the trace is of task `{task}`, the model is `{}`",
                        self.task.name
                    );
                    self.report(line, Kind::Start, msg);
                }
            }
            Body::Join { agent } | Body::BreakEnd { agent } => {
                self.away.remove(agent);
            }
            Body::Leave { agent } => self.go_away(line, agent, "leaves", "has left"),
            Body::BreakStart { agent } => {
                self.go_away(line, agent, "goes on a break", "is on a break")
            }
            Body::Sense { seen, .. } => {
                self.stats.images += 1;
                for s in seen {
                    self.stats.positions_seen += 1;
                    match self.world.truth(&s.position) {
                        None => {
                            let msg = format!("sensed the unknown position `{}`", s.position);
                            self.report(line, Kind::UnknownRef, msg);
                        }
                        Some(_) if s.saw == Saw::Unknown => self.stats.seen_unknown += 1,
                        Some((ty, stamped)) => {
                            let right =
                                s.saw.as_str() == ty && (ty == "empty" || s.stamped == stamped);
                            if !right {
                                self.stats.seen_wrong += 1;
                            }
                        }
                    }
                }
            }
            Body::Dispatch { agent, op } => self.dispatch(line, agent, op),
            Body::Pick {
                agent,
                op,
                object,
                position,
            } => self.pick(line, agent, op, object, position),
            Body::Place {
                agent,
                op,
                object,
                position,
            } => self.place(line, agent, op, object, position),
            Body::Stamp {
                agent,
                op,
                position,
            } => self.stamp(line, agent, op, position),
            Body::Complete { agent, op, how } => self.complete(line, agent, op, *how),
            Body::Fail { agent, op, .. } if !self.robots.contains(agent.as_str()) => {
                // A person's failed attempt (someone was quicker) dispatched nothing, so
                // it is neither a failed dispatch nor a finding, as the run counts it.
                self.op(line, op);
            }
            Body::Fail { agent, op, .. } => {
                self.stats.failed_dispatches += 1;
                self.op(line, op);
                match self.open.get(agent.as_str()) {
                    Some(o) if o.op == *op => {
                        self.open.remove(agent.as_str());
                    }
                    other => {
                        let msg = match other {
                            Some(o) => format!(
                                "{agent} reports `{op}` failed while it executes `{}` (dispatched line {})",
                                o.op, o.line
                            ),
                            None => {
                                format!("{agent} reports `{op}` failed but never dispatched it")
                            }
                        };
                        self.report(line, Kind::Undispatched, msg);
                    }
                }
            }
            Body::End { completed, stalled } => self.end(line, t, *completed, *stalled),
        }
    }

    fn time(&mut self, line: usize, t: f64) {
        if !t.is_finite() || t < 0.0 {
            self.report(
                line,
                Kind::Time,
                format!("t = {t} is not a time of the run"),
            );
            return;
        }
        if let Some(last) = self.last_t
            && t < last
        {
            self.report(
                line,
                Kind::Time,
                format!("t = {t} s goes back from {last} s"),
            );
        }
        self.last_t = Some(self.last_t.map_or(t, |last| last.max(t)));
    }

    /// `going` names the event ("leaves"), `away` the state for later messages ("has left").
    fn go_away(&mut self, line: usize, agent: &str, going: &str, away: &'static str) {
        if let Some(o) = self.world.held_by(agent) {
            let msg = format!("{agent} {going} holding {o}");
            self.report(line, Kind::Absent, msg);
        }
        self.away.insert(agent.to_string(), away);
    }

    fn dispatch(&mut self, line: usize, agent: &str, op: &str) {
        self.stats.dispatches += 1;
        if let Some(o) = self.open.get(agent) {
            let msg = format!(
                "{agent} dispatches `{op}` while it still executes `{}` (dispatched line {})",
                o.op, o.line
            );
            self.report(line, Kind::Busy, msg);
        }
        self.open.insert(
            agent.to_string(),
            Open {
                op: op.to_string(),
                line,
            },
        );
        let Some(i) = self.op(line, op) else { return };
        let Some(conds) = self.conditions.get(i) else {
            return;
        };
        let false_ones: Vec<String> = conds
            .pre
            .iter()
            .filter(|c| !self.world.holds(c))
            .map(|c| format!("{c} (found {})", self.world.describe_top(c.position())))
            .collect();
        if !false_ones.is_empty() {
            self.stats.invalid_dispatches += 1;
            let msg = format!(
                "{agent} dispatches `{op}` while its precondition{} false in the true world: {}",
                if false_ones.len() == 1 {
                    " is"
                } else {
                    "s are"
                },
                false_ones.join("; ")
            );
            self.report(line, Kind::InvalidDispatch, msg);
        }
    }

    /// A robot's physical event must serve the operation it has dispatched.
    fn dispatched(&mut self, line: usize, agent: &str, op: &str, kind: &str) {
        if !self.robots.contains(agent) {
            return;
        }
        match self.open.get(agent) {
            Some(o) if o.op == op => {}
            Some(o) => {
                let msg = format!(
                    "{agent} does `{kind}` for `{op}` while it executes `{}` (dispatched line {})",
                    o.op, o.line
                );
                self.report(line, Kind::Undispatched, msg);
            }
            None => {
                let msg = format!("{agent} does `{kind}` for `{op}` without dispatching it");
                self.report(line, Kind::Undispatched, msg);
            }
        }
    }

    /// `what` names the event with its object and place (`pick bottle-1 at bottle-in-1`):
    /// "cannot pick: the task has no such object" did not say which.
    fn physical_problem(&mut self, line: usize, agent: &str, what: &str, on: &str, p: Problem) {
        let kind = match (&p, what) {
            (Problem::UnknownObject | Problem::UnknownPosition, _) => Kind::UnknownRef,
            (Problem::HeldByOther(_), _) => Kind::HeldTwice,
            (_, "pick") => Kind::Pick,
            (_, "place") => Kind::Place,
            _ => Kind::Stamp,
        };
        let msg = format!("{agent} cannot {what} {on}: {}", p.describe());
        self.report(line, kind, msg);
    }

    /// Matches a physical event against the next effect of the operation it serves and
    /// advances the operation when it fits.
    fn advance(&mut self, line: usize, agent: &str, op: &str, happened: Effect<'_>) {
        let Some(i) = self.op(line, op) else { return };
        let expected = self.effects[i].get(self.progress[i]).cloned();
        let Some(expected) = expected else {
            let msg = format!(
                "{agent}: {} for `{op}`, whose effects are all done already",
                describe_effect(&happened)
            );
            self.report(line, Kind::Effect, msg);
            return;
        };
        if !same_effect(&expected, &happened) {
            let msg = format!(
                "{agent}: {} for `{op}`, which next {}",
                describe_effect(&happened),
                describe_effect(&expected)
            );
            self.report(line, Kind::Effect, msg);
            return;
        }
        if let Some(p) = &self.performer[i]
            && p != agent
        {
            let msg = format!("{agent} continues `{op}`, which {p} began");
            self.report(line, Kind::Effect, msg);
            return;
        }
        self.performer[i] = Some(agent.to_string());
        self.progress[i] += 1;
        if self.is_done(i) {
            self.stats
                .done_by
                .entry(agent.to_string())
                .or_default()
                .push(op.to_string());
        }
    }

    fn pick(&mut self, line: usize, agent: &str, op: &str, object: &str, position: &str) {
        self.dispatched(line, agent, op, "pick");
        match self.world.take(agent, object, position) {
            Ok(()) => self.advance(
                line,
                agent,
                op,
                Effect::Take {
                    object,
                    from: position,
                },
            ),
            Err(p) => {
                let on = format!("{object} at {position}");
                self.physical_problem(line, agent, "pick", &on, p);
            }
        }
    }

    fn place(&mut self, line: usize, agent: &str, op: &str, object: &str, position: &str) {
        self.dispatched(line, agent, op, "place");
        match self.world.put(agent, object, position) {
            Ok(()) => self.advance(
                line,
                agent,
                op,
                Effect::Put {
                    object,
                    to: position,
                },
            ),
            Err(p) => {
                let on = format!("{object} at {position}");
                self.physical_problem(line, agent, "place", &on, p);
            }
        }
    }

    fn stamp(&mut self, line: usize, agent: &str, op: &str, position: &str) {
        self.dispatched(line, agent, op, "stamp");
        if let Some(top) = self.world.top(position)
            && self.world.is_stamped(top)
        {
            let msg = format!("{agent} stamps {top} at {position}, which is stamped already");
            self.report(line, Kind::Stamp, msg);
        }
        match self
            .world
            .process(position, Some(flexteam_model::template::Mark::Stamped))
        {
            Ok(object) => self.advance(
                line,
                agent,
                op,
                Effect::Process {
                    object,
                    at: position,
                    mark: Some(flexteam_model::template::Mark::Stamped),
                },
            ),
            Err(p) => {
                let on = format!("at {position}");
                self.physical_problem(line, agent, "stamp", &on, p);
            }
        }
    }

    fn complete(&mut self, line: usize, agent: &str, op: &str, how: How) {
        self.stats.completes += 1;
        if how == How::Executed && self.robots.contains(agent) {
            match self.open.get(agent) {
                Some(o) if o.op == op => {
                    self.open.remove(agent);
                }
                _ => {
                    let msg =
                        format!("{agent} claims to have executed `{op}` without a dispatch of it");
                    self.report(line, Kind::Undispatched, msg);
                }
            }
        }
        let Some(i) = self.op(line, op) else { return };
        if !self.completed_by.insert((agent.to_string(), i)) {
            let msg = format!("{agent} completes `{op}` a second time");
            self.report(line, Kind::CompleteTwice, msg);
        }
        self.completed_any[i] = true;
        if !self.is_done(i) {
            let msg = format!(
                "{agent} completes `{op}` ({}) when {} of its {} effects happened",
                how_str(how),
                self.progress[i],
                self.effects[i].len()
            );
            self.report(line, Kind::CompleteEarly, msg);
        } else if how == How::Executed && self.performer[i].as_deref() != Some(agent) {
            let msg = format!(
                "{agent} claims to have executed `{op}`, which {} did",
                self.performer[i].as_deref().unwrap_or("nobody")
            );
            self.report(line, Kind::CompleteEarly, msg);
        }
        if how == How::Executed {
            match &self.executed_by[i] {
                Some(other) if other != agent => {
                    let msg = format!(
                        "{agent} claims to have executed `{op}`, which {other} claimed before"
                    );
                    self.report(line, Kind::CompleteTwice, msg);
                }
                _ => self.executed_by[i] = Some(agent.to_string()),
            }
        }
    }

    fn end(&mut self, line: usize, t: f64, completed: bool, stalled: bool) {
        if self.end_line.is_some() {
            return;
        }
        self.end_line = Some(line);
        self.stats.completed = Some(completed);
        self.stats.stalled = Some(stalled);
        self.stats.end_t = Some(t);
        if stalled && completed {
            self.report(
                line,
                Kind::StalledCompleted,
                "the run ends both completed and stalled",
            );
        }
        if !completed {
            return;
        }
        let missing: Vec<&str> = self
            .task
            .operations
            .iter()
            .zip(&self.completed_any)
            .filter(|(_, done)| !**done)
            .map(|(o, _)| o.id.as_str())
            .collect();
        if !missing.is_empty() {
            let msg = format!(
                "the run ends completed but {} operation{} never completed: {}",
                missing.len(),
                if missing.len() == 1 { "" } else { "s" },
                abbreviate(&missing, 10)
            );
            self.report(line, Kind::MissingComplete, msg);
        }
        let Some(order) = Precedence::new(self.task).topo_order() else {
            self.report(
                line,
                Kind::Model,
                "the precedence graph has a cycle, so there is no goal state to compare",
            );
            return;
        };
        match World::goal(self.task, &self.effects, &order) {
            Err(e) => self.report(line, Kind::Model, e.message),
            Ok(goal) => {
                let diffs = self.world.differences(&goal);
                if !diffs.is_empty() {
                    let shown: Vec<&str> = diffs.iter().map(String::as_str).collect();
                    let msg = format!(
                        "the run ends completed but the world is not the goal state: {}",
                        abbreviate(&shown, 5)
                    );
                    self.report(line, Kind::Goal, msg);
                }
            }
        }
    }

    fn finish(&mut self, last_line: usize, reported: &Reported) {
        if !self.seen_start && self.stats.events > 0 {
            self.report(1, Kind::Start, "the trace has no `start`");
        }
        if self.end_line.is_none() {
            self.report(
                last_line.max(1),
                Kind::End,
                "the trace has no `end`: the run was cut short or the file is truncated",
            );
        }
        let s = &self.stats;
        let mut mismatches = Vec::new();
        let mut compare = |name: &str, got: String, said: Option<String>| {
            if let Some(said) = said
                && said != got
            {
                mismatches.push(format!(
                    "the run reports {name} = {said}, the trace shows {got}"
                ));
            }
        };
        compare(
            "invalid_dispatches",
            s.invalid_dispatches.to_string(),
            reported.invalid_dispatches.map(|n| n.to_string()),
        );
        compare(
            "failed_dispatches",
            s.failed_dispatches.to_string(),
            reported.failed_dispatches.map(|n| n.to_string()),
        );
        compare(
            "completed",
            format!("{:?}", s.completed),
            reported.completed.map(|b| format!("{:?}", Some(b))),
        );
        compare(
            "stalled",
            format!("{:?}", s.stalled),
            reported.stalled.map(|b| format!("{:?}", Some(b))),
        );
        if let Some(said) = &reported.done_by {
            let nonzero = |m: BTreeMap<String, u64>| -> BTreeMap<String, u64> {
                m.into_iter().filter(|(_, n)| *n > 0).collect()
            };
            let got = nonzero(
                s.done_by
                    .iter()
                    .map(|(a, ops)| (a.clone(), ops.len() as u64))
                    .collect(),
            );
            let said = nonzero(said.clone());
            if got != said {
                mismatches.push(format!(
                    "the run reports done_by = {said:?}, the trace shows {got:?}"
                ));
            }
        }
        for m in mismatches {
            self.report(0, Kind::ReportMismatch, m);
        }
    }
}

/// Operation id to index, the first of duplicate ids winning (as the model's checker does).
fn op_index(task: &Task) -> HashMap<&str, usize> {
    let mut index = HashMap::with_capacity(task.operations.len());
    for (i, op) in task.operations.iter().enumerate() {
        index.entry(op.id.as_str()).or_insert(i);
    }
    index
}

fn same_effect(a: &Effect<'_>, b: &Effect<'_>) -> bool {
    match (a, b) {
        (
            Effect::Take {
                object: o1,
                from: p1,
            },
            Effect::Take {
                object: o2,
                from: p2,
            },
        )
        | (Effect::Put { object: o1, to: p1 }, Effect::Put { object: o2, to: p2 }) => {
            o1 == o2 && p1 == p2
        }
        (
            Effect::Process {
                object: o1,
                at: p1,
                mark: m1,
            },
            Effect::Process {
                object: o2,
                at: p2,
                mark: m2,
            },
        ) => o1 == o2 && p1 == p2 && m1 == m2,
        _ => false,
    }
}

fn describe_effect(e: &Effect<'_>) -> String {
    match e {
        Effect::Take { object, from } => format!("takes {object} from {from}"),
        Effect::Put { object, to } => format!("puts {object} at {to}"),
        Effect::Process { object, at, mark } => match mark {
            Some(_) => format!("stamps {object} at {at}"),
            None => format!("works on {object} at {at}"),
        },
    }
}

fn how_str(how: How) -> &'static str {
    match how {
        How::Executed => "executed",
        How::Observed => "observed",
    }
}

/// The first `n` items, then how many more.
fn abbreviate(items: &[&str], n: usize) -> String {
    if items.len() <= n {
        items.join("; ")
    } else {
        format!("{}; and {} more", items[..n].join("; "), items.len() - n)
    }
}
