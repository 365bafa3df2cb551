//! Turning a parsed precedence graph into a task model: one pick-and-place per task, a
//! generated workcell, and the task times as durations.
//!
//! Layout: the assembly fixture is a square grid of places in front of the robot, one place
//! per task; the feeders (one slot per part) lie left and right of it, behind an aisle two
//! cells wide, so a hand at a feeder does not hide the fixture from the camera. Cells are
//! `SPACING` apart, more than the largest part, so no two positions are closer than a part
//! (no W302). When the layout is farther than the 0.85 m arm reaches, the generated robot's
//! reach grows to cover it, as `generate::palletizing` does (a gantry), and the description
//! says so.

use crate::error::Format;
use crate::graph::Graph;
use flexteam_model::Task;
use flexteam_model::model::{
    Edge, Loc, Object, ObjectType, Operation, Param, Position, Rgb, Robot,
};

/// The paper's reference arm.
const ARM_REACH: f64 = 0.85;
/// Margin kept between the farthest position and the reach, as `generate::palletizing` does.
const REACH_MARGIN: f64 = 0.05;
/// The nearest row of the layout, metres in front of the robot base.
const X0: f64 = 0.30;
/// The part types: colours the camera tells apart, sizes in metres. Tasks take them in turn.
const PARTS: [(&str, [u8; 3], f64); 4] = [
    ("part-red", [0xc8, 0x32, 0x32], 0.05),
    ("part-blue", [0x32, 0x50, 0xc8], 0.05),
    ("part-green", [0x32, 0xa0, 0x46], 0.05),
    ("part-yellow", [0xe6, 0xc8, 0x28], 0.06),
];
/// At least 0.08 m, and 0.02 m more than the largest part.
const MIN_SPACING: f64 = 0.08;
const PART_CLEARANCE: f64 = 0.02;

/// How to name and describe the model, and how to scale task times.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportOptions {
    /// The task's name, e.g. the file stem `MERTENS`.
    pub name: String,
    /// Where the graph came from, for the description, e.g. the file name `MERTENS.IN2`.
    pub source: String,
    /// Seconds per time unit of the file. SALBP and PSPLIB times are abstract units; the
    /// default reads 1 unit as 1 s. Not a positive finite number: no durations.
    pub time_unit_s: f64,
    /// Whether the durations will be written as duration hints; only the description says so.
    pub durations: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            name: "imported".into(),
            source: "a published data set".into(),
            time_unit_s: 1.0,
            durations: true,
        }
    }
}

fn round_mm(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// The model, and for each of its operations (in order) the task's time in seconds.
pub fn to_task(graph: &Graph, options: &ImportOptions) -> (Task, Vec<Option<f64>>) {
    let n = graph.len();
    let mut task = Task::new(options.name.clone());
    let prefix = match graph.format {
        Format::Psplib => "job",
        Format::Salbp | Format::Alb => "task",
    };

    let spacing = PARTS
        .iter()
        .map(|p| p.2 + PART_CLEARANCE)
        .fold(MIN_SPACING, f64::max);
    let cols = ((n as f64).sqrt().ceil() as usize).max(1);
    let rows = n.div_ceil(cols).max(1);
    let half_width = (cols as f64 - 1.0) / 2.0 * spacing;
    let fixture = |i: usize| {
        (
            X0 + (i / cols) as f64 * spacing,
            ((i % cols) as f64) * spacing - half_width,
        )
    };
    // Feeders: the first half of the parts on the robot's right (y < 0), the rest on its
    // left, each block as deep as the fixture and filled front to back.
    let right = n.div_ceil(2);
    let aisle = 2.0 * spacing;
    let feeder = |i: usize| {
        let (j, side) = if i < right {
            (i, -1.0)
        } else {
            (i - right, 1.0)
        };
        (
            X0 + (j % rows) as f64 * spacing,
            side * (half_width + aisle + (j / rows) as f64 * spacing),
        )
    };

    let mut far: f64 = 0.0;
    for i in 0..n {
        for (x, y) in [feeder(i), fixture(i)] {
            far = far.max(round_mm(x).hypot(round_mm(y)));
        }
    }
    let grown = far + REACH_MARGIN > ARM_REACH;
    let reach = if grown {
        round_mm(far + REACH_MARGIN)
    } else {
        ARM_REACH
    };
    task.robots.push(Robot {
        id: "robot-1".into(),
        x: 0.0,
        y: 0.0,
        reach: Some(reach),
        loc: Loc::default(),
    });

    for (i, &k) in graph.numbers.iter().enumerate() {
        let (x, y) = feeder(i);
        task.positions.push(position(format!("feeder-{k}"), x, y));
    }
    for (i, &k) in graph.numbers.iter().enumerate() {
        let (x, y) = fixture(i);
        task.positions.push(position(format!("fixture-{k}"), x, y));
    }
    for (id, rgb, size) in PARTS.iter().take(n.min(PARTS.len())) {
        task.object_types.push(ObjectType {
            id: (*id).to_string(),
            color: Rgb(*rgb),
            size: *size,
            loc: Loc::default(),
        });
    }
    for (i, &k) in graph.numbers.iter().enumerate() {
        task.objects.push(Object {
            id: format!("part-{k}"),
            object_type: PARTS[i % PARTS.len()].0.to_string(),
            at: format!("feeder-{k}"),
            loc: Loc::default(),
        });
    }
    for &k in &graph.numbers {
        let param = |name: &str, value: String| Param {
            name: name.to_string(),
            value,
        };
        task.operations.push(Operation {
            id: format!("{prefix}-{k}"),
            template: "pick-and-place".into(),
            params: vec![
                param("object", format!("part-{k}")),
                param("from", format!("feeder-{k}")),
                param("to", format!("fixture-{k}")),
            ],
            // Set from the returned durations by `hints::with_durations`.
            robot_duration_s: None,
            human_duration_s: None,
            capability: None,
            pre: None,
            post: None,
            loc: Loc::default(),
        });
    }
    for &(a, b) in &graph.edges {
        task.edges.push(Edge {
            from: format!("{prefix}-{}", graph.numbers[a]),
            to: format!("{prefix}-{}", graph.numbers[b]),
            loc: Loc::default(),
        });
    }

    let unit = options.time_unit_s;
    let durations: Vec<Option<f64>> = if unit.is_finite() && unit > 0.0 {
        graph.times.iter().map(|&t| Some(t as f64 * unit)).collect()
    } else {
        vec![None; n]
    };
    task.description = Some(description(graph, options, far, grown.then_some(reach)));
    (task, durations)
}

fn position(id: String, x: f64, y: f64) -> Position {
    Position {
        id,
        x: round_mm(x),
        y: round_mm(y),
        z: None,
        loc: Loc::default(),
    }
}

fn description(graph: &Graph, options: &ImportOptions, far: f64, grown: Option<f64>) -> String {
    let (what, task) = match graph.format {
        Format::Salbp => ("the SALBP data sets of Scholl (1993)", "task"),
        Format::Alb => (
            "the SALBP instances of Otto, Otto and Scholl (2013)",
            "task",
        ),
        Format::Psplib => ("PSPLIB (Kolisch and Sprecher 1996)", "job"),
    };
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    let mut s = format!(
        "Imported from {} of {what}: {} and {}",
        options.source,
        plural(graph.len(), task),
        plural(graph.edges.len(), "precedence relation"),
    );
    if let Some(c) = graph.cycle_time {
        s.push_str(&format!(" (cycle time {c}, not used)"));
    }
    s.push_str(". Each task is a pick-and-place of its part from its feeder to its place on the assembly fixture.");
    if graph.format == Format::Psplib {
        s.push_str(" The dummy source and sink jobs are not operations; resource requests are not modelled.");
    }
    if options.durations {
        s.push_str(&format!(
            " Task times are the robot-duration-s and human-duration-s hints, at 1 time unit = {} s.",
            options.time_unit_s
        ));
    } else {
        s.push_str(" Task times were left out (imported with --no-durations).");
    }
    if let Some(reach) = grown {
        s.push_str(&format!(
            " The layout reaches {far:.2} m from the robot base, beyond the {ARM_REACH} m arm of the paper: the reach of the generated robot was grown to {reach} m to cover it, as for a gantry."
        ));
    }
    s
}
