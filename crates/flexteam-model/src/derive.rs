//! Proposing operations from a goal state: the pick-and-place moves and edges that take the cell there.
//!
//! The studio's goal-state mode lets a user drag objects to where they must end up; this
//! turns that picture into [`Edit`]s the user can accept. Each object is moved at most
//! once, straight from where it lies to its goal place:
//! - the world the moves start from is the one the model's operations leave (the initial
//!   state when there are none), so deriving again after accepting proposes nothing new;
//! - an object already at its goal position and height, on objects that stay too, gets
//!   no operation; an object the goal does not name stays where it is;
//! - the edges say what stacking needs: an object under another at the goal is placed
//!   first, an object lying on another is moved before the one under it, and a goal
//!   position is vacated by the objects that leave it before anything is put there;
//! - with existing operations, each move comes after the operations that last used its
//!   object or its two positions.
//!
//! A goal that would need an object set down somewhere in between (two objects trading
//! places, an object left at its place while the one under it goes) is refused with the
//! objects concerned, as are unknown or repeated ids and goals that leave an object the
//! goal does not name under one that moves. [`drops`] tells, for one object, which
//! positions it may be dropped on by these rules: the studio asks it while dragging.

use crate::edit::{Edit, IdKind, fresh_among};
use crate::error::Error;
use crate::graph::{Precedence, Reach};
use crate::model::Task;
use crate::template::Registry;
use crate::world::World;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeSet, HashMap, HashSet};

/// The objects that lie at one position, bottom first.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GoalStack {
    pub position: String,
    /// Object ids, bottom first.
    pub stack: Vec<String>,
}

/// The template every proposal uses.
const PLACE: &str = "pick-and-place";

/// The stacks where the task starts, for every position that holds something (file order).
pub fn initial_stacks(task: &Task) -> Vec<GoalStack> {
    stacks(task, &World::initial(task))
}

/// The stacks the model's operations leave, for every position that holds something:
/// the expected final world, a goal that [`from_goal`] turns into no edits.
pub fn final_stacks(task: &Task, registry: &Registry) -> Result<Vec<GoalStack>, Error> {
    Ok(stacks(task, &played(task, registry)?.0))
}

fn stacks(task: &Task, world: &World) -> Vec<GoalStack> {
    let mut seen = HashSet::new();
    task.positions
        .iter()
        .filter(|p| seen.insert(p.id.as_str()))
        .map(|p| GoalStack {
            position: p.id.clone(),
            stack: world.stack(&p.id).map(str::to_string).collect(),
        })
        .filter(|g| !g.stack.is_empty())
        .collect()
}

fn refuse(message: String) -> Error {
    Error::Edit { message }
}

/// The world after every operation, and the order it was played in.
fn played(task: &Task, registry: &Registry) -> Result<(World, Vec<usize>), Error> {
    let order = Precedence::new(task).topo_order().ok_or_else(|| {
        refuse("the precedence edges form a cycle: fix that before deriving operations".into())
    })?;
    let world = World::goal(task, registry, &order).map_err(|r| {
        refuse(format!(
            "the model's operations cannot be played from its initial state ({r}): fix the model before deriving operations"
        ))
    })?;
    Ok((world, order))
}

/// One proposed move.
struct Move<'g> {
    object: &'g str,
    from: String,
    to: &'g str,
    /// How high it lies where it is now (0: on the table).
    height: usize,
    /// The object's number in file order: ties in the proposals' order follow the file.
    rank: usize,
}

/// The operations and edges that take the cell from where the model leaves it to `goal`.
pub fn from_goal(task: &Task, goal: &[GoalStack], registry: &Registry) -> Result<Vec<Edit>, Error> {
    needs_place(registry)?;
    derive(task, goal, registry, &played(task, registry)?, false)
}

/// Where `object` may be put, on top, in `goal`: every position of the model (file order,
/// each once) with `None` when [`from_goal`] would still reach the goal, else its refusal.
///
/// This is what the studio asks while an object is dragged in its goal-state mode, so that
/// a drop the proposal would refuse is refused there and then, by the same rules.
pub fn drops(
    task: &Task,
    goal: &[GoalStack],
    object: &str,
    registry: &Registry,
) -> Result<Vec<(String, Option<String>)>, Error> {
    needs_place(registry)?;
    if task.object(object).is_none() {
        return Err(refuse(format!("there is no object `{object}`")));
    }
    let played = played(task, registry)?;
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for p in task.positions.iter().filter(|p| seen.insert(p.id.as_str())) {
        let moved = put_on_top(goal, object, &p.id);
        let refusal = match derive(task, &moved, registry, &played, true) {
            Ok(_) => None,
            Err(Error::Edit { message }) => Some(message),
            Err(e) => return Err(e),
        };
        out.push((p.id.clone(), refusal));
    }
    Ok(out)
}

/// `goal` with `object` taken from its stack (those above it close the gap) and put on top
/// at `position`, as a drop in the studio does.
fn put_on_top(goal: &[GoalStack], object: &str, position: &str) -> Vec<GoalStack> {
    let mut out: Vec<GoalStack> = goal
        .iter()
        .map(|g| GoalStack {
            position: g.position.clone(),
            stack: g.stack.iter().filter(|o| *o != object).cloned().collect(),
        })
        .collect();
    match out.iter_mut().find(|g| g.position == position) {
        Some(g) => g.stack.push(object.to_string()),
        None => out.push(GoalStack {
            position: position.to_string(),
            stack: vec![object.to_string()],
        }),
    }
    out.retain(|g| !g.stack.is_empty());
    out
}

fn needs_place(registry: &Registry) -> Result<(), Error> {
    match registry.get(PLACE) {
        Some(_) => Ok(()),
        None => Err(refuse(format!(
            "deriving operations needs the `{PLACE}` template"
        ))),
    }
}

/// [`from_goal`] on the world the model's operations leave; `check_only` stops once the
/// goal is known to be reachable, with no edits.
fn derive(
    task: &Task,
    goal: &[GoalStack],
    registry: &Registry,
    (world, order): &(World, Vec<usize>),
    check_only: bool,
) -> Result<Vec<Edit>, Error> {
    // Where each named object must end: position and height.
    let mut target: HashMap<&str, (&str, usize)> = HashMap::new();
    let mut named_positions: HashMap<&str, &GoalStack> = HashMap::new();
    // Sets, not `Task::position`'s search: a goal names every position, and a large
    // model's goal was quadratic.
    let positions: HashSet<&str> = task.positions.iter().map(|p| p.id.as_str()).collect();
    let objects: HashSet<&str> = task.objects.iter().map(|o| o.id.as_str()).collect();
    for g in goal {
        if !positions.contains(g.position.as_str()) {
            return Err(refuse(format!(
                "the goal names a position `{}` the model does not have",
                g.position
            )));
        }
        if named_positions.insert(&g.position, g).is_some() {
            return Err(refuse(format!(
                "the goal names the position `{}` twice",
                g.position
            )));
        }
        for (h, o) in g.stack.iter().enumerate() {
            if !objects.contains(o.as_str()) {
                return Err(refuse(format!(
                    "the goal names an object `{o}` the model does not have"
                )));
            }
            if let Some((p, _)) = target.insert(o, (&g.position, h)) {
                return Err(refuse(format!(
                    "the goal puts the object `{o}` in two places (`{p}` and `{}`)",
                    g.position
                )));
            }
        }
    }

    // Where each object lies now, and which objects keep their place.
    let mut now: HashMap<&str, (String, usize)> = HashMap::new();
    let mut current: HashMap<&str, Vec<&str>> = HashMap::new();
    let mut staying: HashSet<&str> = HashSet::new();
    let mut kept: HashMap<&str, usize> = HashMap::new();
    for p in &task.positions {
        if current.contains_key(p.id.as_str()) {
            continue;
        }
        let stack: Vec<&str> = world.stack(&p.id).collect();
        for (h, o) in stack.iter().enumerate() {
            now.insert(o, (p.id.clone(), h));
        }
        let keep = match named_positions.get(p.id.as_str()) {
            Some(g) => stack
                .iter()
                .zip(&g.stack)
                .take_while(|(a, b)| **a == b.as_str())
                .count(),
            // Objects the goal does not name stay, so they must all lie under the named ones.
            None => stack
                .iter()
                .take_while(|o| !target.contains_key(**o))
                .count(),
        };
        for &o in &stack[keep..] {
            if !target.contains_key(o) {
                let why = if named_positions.contains_key(p.id.as_str()) {
                    format!(
                        "the object `{o}` lies at `{}`, and the goal's stack there does not hold it: add it to the goal where it should end up",
                        p.id
                    )
                } else {
                    format!(
                        "the object `{o}` lies at `{}` on an object that moves: add `{o}` to the goal where it should end up",
                        p.id
                    )
                };
                return Err(refuse(why));
            }
        }
        staying.extend(&stack[..keep]);
        kept.insert(&p.id, keep);
        current.insert(&p.id, stack);
    }

    // The moves, numbered in object file order.
    let mut moves: Vec<Move> = Vec::new();
    let mut move_of: HashMap<&str, usize> = HashMap::new();
    for (rank, o) in task.objects.iter().enumerate() {
        let id = o.id.as_str();
        let Some(&(to, _)) = target.get(id) else {
            continue;
        };
        if staying.contains(id) || move_of.contains_key(id) {
            continue;
        }
        let Some((from, height)) = now.get(id) else {
            return Err(refuse(format!(
                "the object `{id}` does not lie at any position of the model, so it cannot be moved"
            )));
        };
        move_of.insert(id, moves.len());
        moves.push(Move {
            object: id,
            from: from.clone(),
            to,
            height: *height,
            rank,
        });
    }

    // What stacking needs, as edges between moves.
    let mut edges: BTreeSet<(usize, usize)> = BTreeSet::new();
    for (i, m) in moves.iter().enumerate() {
        let (from, h) = &now[m.object];
        if let Some(above) = current[from.as_str()].get(h + 1) {
            edges.insert((move_of[above], i));
        }
        let (to, goal_h) = target[m.object];
        if goal_h > 0
            && let Some(&below) = move_of.get(named_positions[to].stack[goal_h - 1].as_str())
        {
            edges.insert((below, i));
        }
    }
    for (p, g) in &named_positions {
        let (stack, keep) = (&current[p], kept[p]);
        if let (Some(leaver), Some(first)) = (stack.get(keep), g.stack.get(keep)) {
            edges.insert((move_of[leaver], move_of[first.as_str()]));
        }
    }
    let sequence = sequence(&moves, &edges)?;
    if check_only {
        return Ok(Vec::new());
    }
    let edges = reduced(moves.len(), &edges);

    // Ids, readable and fresh among the model's operations and the other proposals.
    let mut taken: HashSet<String> = task.operations.iter().map(|o| o.id.clone()).collect();
    let mut ids = vec![String::new(); moves.len()];
    for &i in &sequence {
        let wanted = format!("place-{}", moves[i].object);
        let id = if taken.contains(&wanted) {
            fresh_among(|id| taken.contains(id), IdKind::Operation, &wanted)
        } else {
            wanted
        };
        taken.insert(id.clone());
        ids[i] = id;
    }

    let mut out: Vec<Edit> = sequence
        .iter()
        .map(|&i| Edit::AddOperation {
            id: ids[i].clone(),
            template: PLACE.to_string(),
            params: vec![
                ("object".to_string(), moves[i].object.to_string()),
                ("from".to_string(), moves[i].from.clone()),
                ("to".to_string(), moves[i].to.to_string()),
            ],
        })
        .collect();
    let position_in: HashMap<usize, usize> =
        sequence.iter().enumerate().map(|(k, &i)| (i, k)).collect();
    let mut ordered: Vec<(usize, usize)> = edges.iter().copied().collect();
    ordered.sort_by_key(|&(a, b)| (position_in[&b], position_in[&a]));
    out.extend(ordered.iter().map(|&(a, b)| Edit::AddEdge {
        from: ids[a].clone(),
        to: ids[b].clone(),
    }));
    out.extend(after_existing(
        task, registry, order, &moves, &edges, &sequence, &ids,
    ));
    Ok(out)
}

/// The moves in an order the edges allow, ties by object file order; a cycle is refused.
fn sequence(moves: &[Move], edges: &BTreeSet<(usize, usize)>) -> Result<Vec<usize>, Error> {
    let mut indegree = vec![0usize; moves.len()];
    for &(_, b) in edges {
        indegree[b] += 1;
    }
    let mut ready: BTreeSet<(usize, usize)> = (0..moves.len())
        .filter(|&i| indegree[i] == 0)
        .map(|i| (moves[i].rank, i))
        .collect();
    let mut out = Vec::with_capacity(moves.len());
    while let Some((_, v)) = ready.pop_first() {
        out.push(v);
        for &(_, b) in edges.range((v, 0)..(v + 1, 0)) {
            indegree[b] -= 1;
            if indegree[b] == 0 {
                ready.insert((moves[b].rank, b));
            }
        }
    }
    if out.len() < moves.len() {
        let stuck: Vec<String> = (0..moves.len())
            .filter(|&i| indegree[i] > 0)
            .map(|i| format!("`{}`", moves[i].object))
            .collect();
        // An object that ends where it lies but at another height is the case users meet
        // most (a lid left on its place while the bottle under it is dragged away): say so,
        // naming the topmost such object, the one a user can take away first.
        if let Some(m) = (0..moves.len())
            .filter(|&i| indegree[i] > 0)
            .map(|i| &moves[i])
            .filter(|m| m.from == m.to)
            .max_by_key(|m| (m.height, std::cmp::Reverse(m.rank)))
        {
            // What to do first, in the user's words: the list of objects that "wait for
            // each other" read as jargon, and hid the one to act on.
            return Err(refuse(format!(
                "`{o}` ends at `{p}`, where it already lies, but at another height: it would have to be lifted off and put back, and the proposal moves each object once; give `{o}` another place in the goal, or leave what lies under it where it is",
                o = m.object,
                p = m.to,
            )));
        }
        return Err(refuse(format!(
            "the goal cannot be reached by moving each object once: {} wait for each other (one must leave a place the other goes to first); move one of them to a free position first",
            stuck.join(", ")
        )));
    }
    Ok(out)
}

/// The edges without those another path already implies: what the user has to read.
fn reduced(n: usize, edges: &BTreeSet<(usize, usize)>) -> BTreeSet<(usize, usize)> {
    let mut succ = vec![Vec::new(); n];
    for &(a, b) in edges {
        succ[a].push(b);
    }
    let implied = |a: usize, b: usize| {
        // A path from a to b that does not start with the edge itself.
        let mut seen = vec![false; n];
        let mut stack: Vec<usize> = succ[a].iter().copied().filter(|&s| s != b).collect();
        while let Some(v) = stack.pop() {
            if v == b {
                return true;
            }
            if !std::mem::replace(&mut seen[v], true) {
                stack.extend(&succ[v]);
            }
        }
        false
    };
    edges
        .iter()
        .copied()
        .filter(|&(a, b)| !implied(a, b))
        .collect()
}

/// Edges from the model's operations to the moves that must follow them: the last
/// operations that used the move's object or positions, leaving out those already
/// implied by another edge.
fn after_existing(
    task: &Task,
    registry: &Registry,
    order: &[usize],
    moves: &[Move],
    edges: &BTreeSet<(usize, usize)>,
    sequence: &[usize],
    ids: &[String],
) -> Vec<Edit> {
    if task.operations.is_empty() {
        return Vec::new();
    }
    let graph = Precedence::new(task);
    let mut reach = Reach::new(&graph, order);
    // What each operation touches: its object(s) and positions.
    let touches: Vec<Vec<&str>> = task
        .operations
        .iter()
        .map(|op| {
            registry
                .get(&op.template)
                .map(|t| {
                    t.effects(op)
                        .iter()
                        .flat_map(|e| [e.object(), e.position()])
                        .collect()
                })
                .unwrap_or_default()
        })
        .collect();
    // Existing operations known to come before each move, through its new predecessors.
    let mut before: Vec<HashSet<usize>> = vec![HashSet::new(); moves.len()];
    let mut out = Vec::new();
    for &i in sequence {
        let m = &moves[i];
        let inherited: HashSet<usize> = edges
            .iter()
            .filter(|&&(_, b)| b == i)
            .flat_map(|&(a, _)| before[a].iter().copied())
            .collect();
        let relevant: Vec<usize> = (0..task.operations.len())
            .filter(|&k| {
                touches[k]
                    .iter()
                    .any(|t| *t == m.object || *t == m.from || *t == m.to)
            })
            .collect();
        let latest: Vec<usize> = relevant
            .iter()
            .copied()
            .filter(|&k| !relevant.iter().any(|&l| reach.reaches(k, l)))
            .collect();
        for &k in &latest {
            let implied = inherited.iter().any(|&f| f == k || reach.reaches(k, f));
            if !implied {
                out.push(Edit::AddEdge {
                    from: task.operations[k].id.clone(),
                    to: ids[i].clone(),
                });
            }
        }
        before[i] = inherited.into_iter().chain(latest).collect();
    }
    out
}
