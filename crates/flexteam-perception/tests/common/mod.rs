//! Test fixture shared by the accuracy tests and the error-rate report: random scenes rendered by flexteam-render, with their ground truth.
//!
//! Perception never sees the scenes, only the images; the truth here is what the
//! simulator knows and the tests judge against.

#![allow(dead_code)] // each test binary uses a different part

use flexteam_perception::{Calibration, CameraPose, ObjectType, Palette, Query, Seen};
use flexteam_render as render;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Realistic part colours: the paper's red bottles and white lids, and the blue, green,
/// yellow, orange and purple of typical plastic parts.
pub const COLOURS: [(&str, &str); 7] = [
    ("bottle", "#c83232"),
    ("lid", "#f0f0f0"),
    ("blue", "#2a5db0"),
    ("green", "#2e8b3e"),
    ("yellow", "#e8c020"),
    ("orange", "#e07020"),
    ("purple", "#7a3ea0"),
];

/// Lighting of a capture, in render's terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    pub brightness: f32,
    pub gradient: [f32; 2],
}

impl Lighting {
    pub const NOMINAL: Self = Self {
        brightness: 1.0,
        gradient: [0.0, 0.0],
    };
}

/// How the lighting of each scene of a batch is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightingSpec {
    Fixed(Lighting),
    /// Brightness uniform in the range, gradient of uniform direction and magnitude up to
    /// the given relative change per metre.
    Random {
        brightness: (f32, f32),
        max_gradient: f32,
    },
}

impl LightingSpec {
    fn draw(&self, rng: &mut ChaCha8Rng) -> Lighting {
        match *self {
            Self::Fixed(l) => l,
            Self::Random {
                brightness,
                max_gradient,
            } => {
                let b = if brightness.0 < brightness.1 {
                    rng.random_range(brightness.0..brightness.1)
                } else {
                    brightness.0
                };
                let angle = rng.random_range(0.0..std::f32::consts::TAU);
                let g = if max_gradient > 0.0 {
                    rng.random_range(0.0..max_gradient)
                } else {
                    0.0
                };
                Lighting {
                    brightness: b,
                    gradient: [g * angle.cos(), g * angle.sin()],
                }
            }
        }
    }
}

/// What the simulator knows about one queried position.
#[derive(Debug, Clone, PartialEq)]
pub struct Truth {
    /// The right answer.
    pub seen: Seen,
    /// Distance to the nearest hand centre, metres (infinite without hands).
    pub hand_distance: f64,
    /// The hand disc reaches what classification looks at: `Unknown` is acceptable.
    pub may_be_occluded: bool,
    /// The query lies outside the image: only `Unknown` is right.
    pub outside: bool,
}

#[derive(Debug, Clone)]
pub struct Case {
    pub palette: Palette,
    pub scene: render::Scene,
    pub pose: (f64, f64),
    pub lighting: Lighting,
    pub queries: Vec<Query>,
    pub truth: Vec<Truth>,
}

/// Knobs of the scene generator.
#[derive(Debug, Clone, Copy)]
pub struct SceneSpec {
    /// Chance that a scene has hands (one or two).
    pub hand_chance: f64,
    /// Chance that a hand is put on or within 0.08 m of a position rather than anywhere.
    pub hand_on_position: f64,
    /// Largest placement error of an object relative to its position, metres.
    pub jitter: f64,
    /// Chance of an extra query outside the image.
    pub outside_query: f64,
}

impl Default for SceneSpec {
    fn default() -> Self {
        Self {
            hand_chance: 0.4,
            hand_on_position: 0.7,
            jitter: 0.002,
            outside_query: 0.3,
        }
    }
}

pub fn random_palette(rng: &mut ChaCha8Rng) -> Palette {
    let n = rng.random_range(2..=5usize);
    let mut picked: Vec<usize> = Vec::new();
    while picked.len() < n {
        let i = rng.random_range(0..COLOURS.len());
        if !picked.contains(&i) {
            picked.push(i);
        }
    }
    Palette::new(picked.into_iter().map(|i| {
        let (id, hex) = COLOURS[i];
        ObjectType::from_hex(id, hex, (rng.random_range(40..=70u32) as f64) / 1000.0)
            .expect("valid colour")
    }))
    .expect("valid palette")
}

/// One random scene, rendered later by [`render_case`].
pub fn random_case(rng: &mut ChaCha8Rng, spec: &SceneSpec, lighting: &LightingSpec) -> Case {
    let palette = random_palette(rng);
    let types: Vec<ObjectType> = palette.types().cloned().collect();
    let max = palette.max_size();
    let pose = (rng.random_range(0.0..1.0), rng.random_range(-0.5..0.5));
    // Positions well inside the image (the whole face and its surroundings visible), at
    // least a face and 3 cm apart: closer than the paper's cell, which has 4 cm gaps.
    let (hx, hy) = (0.16 - max / 2.0 - 0.012, 0.12 - max / 2.0 - 0.012);
    let mut positions: Vec<(f64, f64)> = Vec::new();
    let wanted = rng.random_range(1..=6usize);
    for _ in 0..200 {
        if positions.len() == wanted {
            break;
        }
        let p = (
            pose.0 + rng.random_range(-hx..hx),
            pose.1 + rng.random_range(-hy..hy),
        );
        if positions
            .iter()
            .all(|q| (p.0 - q.0).hypot(p.1 - q.1) >= max + 0.03)
        {
            positions.push(p);
        }
    }

    let mut scene = render::Scene::default();
    let mut seen = Vec::new();
    for &(x, y) in &positions {
        let roll = rng.random_range(0.0..1.0);
        let layers = if roll < 0.25 {
            0
        } else if roll < 0.7 {
            1
        } else {
            2
        };
        let mut top = Seen::Empty;
        for _ in 0..layers {
            let ty = &types[rng.random_range(0..types.len())];
            let stamped = rng.random_bool(0.4);
            let j = spec.jitter;
            let (jx, jy) = if j > 0.0 {
                (rng.random_range(-j..j), rng.random_range(-j..j))
            } else {
                (0.0, 0.0)
            };
            scene.items.push(render::TopFace {
                x: x + jx,
                y: y + jy,
                size: ty.size,
                rgb: ty.rgb,
                stamped,
            });
            top = Seen::Object {
                type_id: ty.id.clone(),
                stamped,
            };
        }
        seen.push(top);
    }

    if rng.random_bool(spec.hand_chance) {
        for _ in 0..rng.random_range(1..=2usize) {
            let hand = if rng.random_bool(spec.hand_on_position) {
                let (x, y) = positions[rng.random_range(0..positions.len())];
                let (d, a) = (
                    rng.random_range(0.0..0.08),
                    rng.random_range(0.0..std::f64::consts::TAU),
                );
                render::Hand {
                    x: x + d * a.cos(),
                    y: y + d * a.sin(),
                }
            } else {
                render::Hand {
                    x: pose.0 + rng.random_range(-0.2..0.2),
                    y: pose.1 + rng.random_range(-0.15..0.15),
                }
            };
            scene.hands.push(hand);
        }
    }

    let reach = render::HAND_RADIUS_M + palette.footprint_radius() + spec.jitter + 0.002;
    let mut queries = Vec::new();
    let mut truth = Vec::new();
    for (i, (&(x, y), seen)) in positions.iter().zip(seen).enumerate() {
        let hand_distance = scene
            .hands
            .iter()
            .map(|h| (h.x - x).hypot(h.y - y))
            .fold(f64::INFINITY, f64::min);
        queries.push(Query::new(format!("p{i}"), x, y));
        truth.push(Truth {
            seen,
            hand_distance,
            may_be_occluded: hand_distance < reach,
            outside: false,
        });
    }
    if rng.random_bool(spec.outside_query) {
        // Just beyond an edge (the centre itself outside the image), or far away.
        let (x, y) = match rng.random_range(0..3u32) {
            0 => (pose.0 + 0.1605, pose.1),
            1 => (pose.0, pose.1 - 0.1205),
            _ => (pose.0 + rng.random_range(1.0..5.0), pose.1 - 2.0),
        };
        queries.push(Query::new("outside", x, y));
        truth.push(Truth {
            seen: Seen::Unknown,
            hand_distance: f64::INFINITY,
            may_be_occluded: false,
            outside: true,
        });
    }
    Case {
        palette,
        scene,
        pose,
        lighting: lighting.draw(rng),
        queries,
        truth,
    }
}

pub fn render_case(case: &Case, noise_sigma: f32, seed: u64) -> render::RgbImage {
    let options = render::RenderOptions {
        noise_sigma,
        brightness: case.lighting.brightness,
        gradient: case.lighting.gradient,
        seed,
    };
    render::render(
        &case.scene,
        render::CameraPose::new(case.pose.0, case.pose.1),
        &render::CameraModel::simulated(),
        &options,
    )
    .expect("valid render options")
}

pub fn classify_case(case: &Case, image: &render::RgbImage) -> Vec<Seen> {
    flexteam_perception::classify(
        image,
        CameraPose::new(case.pose.0, case.pose.1),
        &Calibration::simulated(),
        &case.palette,
        &case.queries,
    )
}

/// Tally of answers against the truth.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tally {
    /// Positions judged (queries inside the image).
    pub positions: usize,
    /// A definite answer that is not the truth (wrong type, stamp flag, empty vs object).
    pub wrong: usize,
    /// `Unknown` where the position was in plain view.
    pub unknown_in_view: usize,
    /// `Unknown` where a hand was close enough to excuse it.
    pub unknown_near_hand: usize,
    /// Queries outside the image answered with anything but `Unknown`.
    pub outside_wrong: usize,
    pub outside: usize,
}

impl Tally {
    pub fn add(&mut self, truth: &Truth, seen: &Seen) {
        if truth.outside {
            self.outside += 1;
            if *seen != Seen::Unknown {
                self.outside_wrong += 1;
            }
            return;
        }
        self.positions += 1;
        if *seen == Seen::Unknown {
            if truth.may_be_occluded {
                self.unknown_near_hand += 1;
            } else {
                self.unknown_in_view += 1;
            }
        } else if *seen != truth.seen {
            self.wrong += 1;
        }
    }

    pub fn merge(&mut self, other: &Tally) {
        self.positions += other.positions;
        self.wrong += other.wrong;
        self.unknown_in_view += other.unknown_in_view;
        self.unknown_near_hand += other.unknown_near_hand;
        self.outside_wrong += other.outside_wrong;
        self.outside += other.outside;
    }

    pub fn in_view(&self) -> usize {
        self.positions
    }

    pub fn wrong_rate(&self) -> f64 {
        self.wrong as f64 / self.positions.max(1) as f64
    }

    pub fn unknown_rate(&self) -> f64 {
        self.unknown_in_view as f64 / self.positions.max(1) as f64
    }
}

/// Runs `scenes` random scenes from `seed` at one noise level and lighting; returns the
/// tally and the first few failures (for assertion messages).
pub fn measure(
    seed: u64,
    scenes: usize,
    noise_sigma: f32,
    spec: &SceneSpec,
    lighting: &LightingSpec,
) -> (Tally, Vec<String>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tally = Tally::default();
    let mut failures = Vec::new();
    for n in 0..scenes {
        let case = random_case(&mut rng, spec, lighting);
        let image = render_case(
            &case,
            noise_sigma,
            seed.wrapping_mul(1_000_003).wrapping_add(n as u64),
        );
        let seen = classify_case(&case, &image);
        for ((truth, seen), q) in case.truth.iter().zip(&seen).zip(&case.queries) {
            let before = tally;
            tally.add(truth, seen);
            let bad = tally.wrong > before.wrong
                || tally.outside_wrong > before.outside_wrong
                || tally.unknown_in_view > before.unknown_in_view;
            if bad && failures.len() < 8 {
                failures.push(format!(
                    "scene {n} {}: saw {seen:?}, truth {:?} (hand at {:.3} m, lighting {:?})",
                    q.position, truth.seen, truth.hand_distance, case.lighting
                ));
            }
        }
    }
    (tally, failures)
}
