//! Model generators: the paper's scalable palletizing task, and random valid models for tests.

use crate::model::{Edge, Loc, Object, ObjectType, Operation, Param, Position, Rgb, Robot, Task};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A generator `flexteam new` offers.
#[derive(Debug, Clone, Copy)]
pub struct GeneratorInfo {
    pub name: &'static str,
    pub summary: &'static str,
    pub usage: &'static str,
}

pub const GENERATORS: &[GeneratorInfo] = &[GeneratorInfo {
    name: "palletizing",
    summary: "the paper's Task 2: N bottles from a feeder onto a pallet, each sealed with a lid, optionally stamped",
    usage: "flexteam new palletizing --bottles N [--stamp]",
}];

/// The paper's reference robot: base at the origin, 0.85 m reach.
const REACH: f64 = 0.85;
const SPACING: f64 = 0.10;

fn position(id: String, x: f64, y: f64) -> Position {
    Position {
        id,
        x: round(x),
        y: round(y),
        z: None,
        loc: Loc::default(),
    }
}

fn round(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn op(id: String, template: &str, params: &[(&str, String)]) -> Operation {
    Operation {
        id,
        template: template.to_string(),
        params: params
            .iter()
            .map(|(n, v)| Param {
                name: n.to_string(),
                value: v.clone(),
            })
            .collect(),
        robot_duration_s: None,
        human_duration_s: None,
        capability: None,
        pre: None,
        post: None,
        loc: Loc::default(),
    }
}

fn edge(from: &str, to: &str) -> Edge {
    Edge {
        from: from.to_string(),
        to: to.to_string(),
        loc: Loc::default(),
    }
}

/// Points of a grid of `n` cells, `cols` wide, centred at `(cx, cy)`.
fn grid(n: usize, cols: usize, cx: f64, cy: f64) -> Vec<(f64, f64)> {
    let rows = n.div_ceil(cols);
    (0..n)
        .map(|i| {
            let (r, c) = (i / cols, i % cols);
            (
                cx + (c as f64 - (cols as f64 - 1.0) / 2.0) * SPACING,
                cy + (r as f64 - (rows as f64 - 1.0) / 2.0) * SPACING,
            )
        })
        .collect()
}

/// The paper's Task 2: `bottles` bottles from feeder places onto pallet places, each sealed
/// with a lid after its bottle, and with `stamp` each lid stamped after it is placed.
///
/// Bottles come from the robot's right (y < 0), lids from its left, the pallet lies in front.
/// Up to 9 bottles the cell fits the paper's 0.85 m arm; beyond that the generated
/// robot's reach grows to cover the layout, as for a gantry.
pub fn palletizing(bottles: usize, stamp: bool) -> Task {
    let mut task = Task::new(if stamp {
        "palletizing-stamped"
    } else {
        "palletizing"
    });
    task.description = Some(format!(
        "Put {bottles} bottle{} on the pallet and seal each with a lid{}.",
        if bottles == 1 { "" } else { "s" },
        if stamp { ", then stamp the lid" } else { "" }
    ));
    let cols = (bottles as f64).sqrt().ceil().max(1.0) as usize;
    let rows = bottles.div_ceil(cols).max(1) as f64;
    let depth = rows * SPACING;
    let pallet = grid(bottles, cols, 0.45 + (cols as f64) * SPACING / 2.0, 0.0);
    let side = 0.12 + depth / 2.0 + rows * SPACING / 2.0;
    let bottle_in = grid(bottles, cols, 0.30, -side);
    let lid_in = grid(bottles, cols, 0.30, side);
    let far = pallet
        .iter()
        .chain(&bottle_in)
        .chain(&lid_in)
        .map(|(x, y)| (x * x + y * y).sqrt())
        .fold(0.0, f64::max);
    let reach = if far + 0.05 <= REACH {
        REACH
    } else {
        round(far + 0.05)
    };
    task.robots.push(Robot {
        id: "robot-1".into(),
        x: 0.0,
        y: 0.0,
        reach: Some(reach),
        loc: Loc::default(),
    });
    for i in 1..=bottles {
        let (x, y) = bottle_in[i - 1];
        task.positions
            .push(position(format!("bottle-in-{i}"), x, y));
    }
    for i in 1..=bottles {
        let (x, y) = lid_in[i - 1];
        task.positions.push(position(format!("lid-in-{i}"), x, y));
    }
    for i in 1..=bottles {
        let (x, y) = pallet[i - 1];
        task.positions.push(position(format!("pallet-{i}"), x, y));
    }
    task.object_types.push(ObjectType {
        id: "bottle".into(),
        color: Rgb([0xc8, 0x32, 0x32]),
        size: 0.06,
        loc: Loc::default(),
    });
    task.object_types.push(ObjectType {
        id: "lid".into(),
        color: Rgb([0xf0, 0xf0, 0xf0]),
        size: 0.05,
        loc: Loc::default(),
    });
    for i in 1..=bottles {
        task.objects.push(Object {
            id: format!("bottle-{i}"),
            object_type: "bottle".into(),
            at: format!("bottle-in-{i}"),
            loc: Loc::default(),
        });
    }
    for i in 1..=bottles {
        task.objects.push(Object {
            id: format!("lid-{i}"),
            object_type: "lid".into(),
            at: format!("lid-in-{i}"),
            loc: Loc::default(),
        });
    }
    for i in 1..=bottles {
        task.operations.push(op(
            format!("bottle-{i}"),
            "pick-and-place",
            &[
                ("object", format!("bottle-{i}")),
                ("from", format!("bottle-in-{i}")),
                ("to", format!("pallet-{i}")),
            ],
        ));
    }
    for i in 1..=bottles {
        task.operations.push(op(
            format!("lid-{i}"),
            "pick-and-place",
            &[
                ("object", format!("lid-{i}")),
                ("from", format!("lid-in-{i}")),
                ("to", format!("pallet-{i}")),
            ],
        ));
    }
    if stamp {
        for i in 1..=bottles {
            task.operations.push(op(
                format!("stamp-{i}"),
                "stamp",
                &[
                    ("object", format!("lid-{i}")),
                    ("at", format!("pallet-{i}")),
                ],
            ));
        }
    }
    for i in 1..=bottles {
        task.edges
            .push(edge(&format!("bottle-{i}"), &format!("lid-{i}")));
        if stamp {
            task.edges
                .push(edge(&format!("lid-{i}"), &format!("stamp-{i}")));
        }
    }
    task
}

/// Knobs of [`random`].
#[derive(Debug, Clone, Copy)]
pub struct RandomOptions {
    pub max_operations: usize,
    pub max_positions: usize,
    pub max_objects: usize,
    /// Chance that an operation is a stamp (when something unstamped is on top somewhere).
    pub stamp_chance: f64,
    /// Chance of an extra precedence edge between two operations, beyond those the flow needs.
    pub extra_edge_chance: f64,
}

impl Default for RandomOptions {
    fn default() -> Self {
        RandomOptions {
            max_operations: 30,
            max_positions: 12,
            max_objects: 8,
            stamp_chance: 0.2,
            extra_edge_chance: 0.05,
        }
    }
}

const PALETTE: &[(&str, [u8; 3], f64)] = &[
    ("bottle", [0xc8, 0x32, 0x32], 0.06),
    ("lid", [0xf0, 0xf0, 0xf0], 0.05),
    ("block", [0x32, 0x50, 0xc8], 0.05),
    ("gear", [0x32, 0xa0, 0x46], 0.04),
    ("plate", [0xe6, 0xc8, 0x28], 0.07),
];

/// A random valid model: stacks, moves onto other objects, chains on one object and stamps,
/// with precedence edges that order every two operations at one position or on one object.
///
/// Built by playing a random sequence of operations on a random initial world, so the
/// sequence is a valid execution; the file order of operations is shuffled.
pub fn random(seed: u64, options: &RandomOptions) -> Task {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut task = Task::new(format!("random-{seed}"));
    task.robots.push(Robot {
        id: "robot-1".into(),
        x: 0.0,
        y: 0.0,
        reach: Some(REACH),
        loc: Loc::default(),
    });
    let n_positions = rng.random_range(2..=options.max_positions.max(2));
    // A 5 x 5 grid of candidate places in front of the robot, well within reach.
    let mut places: Vec<(f64, f64)> = (0..25)
        .map(|i| (0.30 + (i % 5) as f64 * 0.10, -0.20 + (i / 5) as f64 * 0.10))
        .collect();
    shuffle(&mut places, &mut rng);
    for (i, (x, y)) in places.iter().take(n_positions).enumerate() {
        task.positions.push(position(format!("p{i}"), *x, *y));
    }
    let n_types = rng.random_range(1..=3usize);
    for (id, rgb, size) in PALETTE.iter().take(n_types) {
        task.object_types.push(ObjectType {
            id: id.to_string(),
            color: Rgb(*rgb),
            size: *size,
            loc: Loc::default(),
        });
    }
    let n_objects = rng.random_range(1..=options.max_objects.max(1));
    let mut stacks: Vec<Vec<usize>> = vec![Vec::new(); n_positions];
    let mut stamped = vec![false; n_objects];
    for i in 0..n_objects {
        let at = rng.random_range(0..n_positions);
        let ty = rng.random_range(0..n_types);
        task.objects.push(Object {
            id: format!("o{i}"),
            object_type: PALETTE[ty].0.to_string(),
            at: format!("p{at}"),
            loc: Loc::default(),
        });
        stacks[at].push(i);
    }
    let n_ops = rng.random_range(1..=options.max_operations.max(1));
    let mut ops: Vec<Operation> = Vec::new();
    let mut edges: Vec<(usize, usize)> = Vec::new();
    let mut last_at: Vec<Option<usize>> = vec![None; n_positions];
    let mut last_on: Vec<Option<usize>> = vec![None; n_objects];
    // The steps that became operations (a step with nowhere to go is skipped).
    let mut made: Vec<usize> = Vec::new();
    for k in 0..n_ops {
        let occupied: Vec<usize> = (0..n_positions)
            .filter(|&p| !stacks[p].is_empty())
            .collect();
        if occupied.is_empty() {
            break;
        }
        let from = occupied[rng.random_range(0..occupied.len())];
        let object = *stacks[from].last().unwrap_or(&0);
        let id = format!("op{k}");
        let touched: Vec<usize>;
        if !stamped[object] && rng.random_bool(options.stamp_chance) {
            ops.push(op(
                id,
                "stamp",
                &[("object", format!("o{object}")), ("at", format!("p{from}"))],
            ));
            stamped[object] = true;
            touched = vec![from];
        } else {
            // Never onto an object of the same type: the postcondition would hold before
            // the move, and nobody could tell by looking whether it was done.
            let ty = |o: usize| task.objects[o].object_type.as_str();
            let targets: Vec<usize> = (0..n_positions)
                .filter(|&p| p != from && stacks[p].last().is_none_or(|&top| ty(top) != ty(object)))
                .collect();
            if targets.is_empty() {
                continue;
            }
            let to = targets[rng.random_range(0..targets.len())];
            stacks[from].pop();
            stacks[to].push(object);
            ops.push(op(
                id,
                "pick-and-place",
                &[
                    ("object", format!("o{object}")),
                    ("from", format!("p{from}")),
                    ("to", format!("p{to}")),
                ],
            ));
            touched = vec![from, to];
        }
        let mut preds: Vec<usize> = touched.iter().filter_map(|&p| last_at[p]).collect();
        preds.extend(last_on[object]);
        for &earlier in &made {
            if rng.random_bool(options.extra_edge_chance) {
                preds.push(earlier);
            }
        }
        made.push(k);
        preds.sort_unstable();
        preds.dedup();
        edges.extend(preds.into_iter().map(|p| (p, k)));
        for p in touched {
            last_at[p] = Some(k);
        }
        last_on[object] = Some(k);
    }
    shuffle(&mut edges, &mut rng);
    task.edges = edges
        .into_iter()
        .map(|(a, b)| edge(&format!("op{a}"), &format!("op{b}")))
        .collect();
    shuffle(&mut ops, &mut rng);
    task.operations = ops;
    task
}

fn shuffle<T>(items: &mut [T], rng: &mut ChaCha8Rng) {
    for i in (1..items.len()).rev() {
        let j = rng.random_range(0..=i);
        items.swap(i, j);
    }
}
