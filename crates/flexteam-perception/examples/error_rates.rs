//! Measures perception's error rates over noise levels and lighting changes and prints the Markdown table in README.md.
//!
//! Run: `cargo run --release -p flexteam-perception --example error_rates [SCENES]`

// This is a report generator: printing the table is its whole job.
#![allow(clippy::print_stdout)]

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Lighting, LightingSpec, SceneSpec, Tally, measure};

fn main() {
    let scenes: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let lightings = [
        ("nominal", LightingSpec::Fixed(Lighting::NOMINAL)),
        (
            "brightness 0.7",
            LightingSpec::Fixed(Lighting {
                brightness: 0.7,
                gradient: [0.0, 0.0],
            }),
        ),
        (
            "brightness 1.3",
            LightingSpec::Fixed(Lighting {
                brightness: 1.3,
                gradient: [0.0, 0.0],
            }),
        ),
        (
            "gradient up to 1/m",
            LightingSpec::Random {
                brightness: (1.0, 1.0),
                max_gradient: 1.0,
            },
        ),
        (
            "brightness 0.8..1.2, gradient up to 0.5/m",
            LightingSpec::Random {
                brightness: (0.8, 1.2),
                max_gradient: 0.5,
            },
        ),
        (
            "brightness 0.7..1.3, gradient up to 1/m",
            LightingSpec::Random {
                brightness: (0.7, 1.3),
                max_gradient: 1.0,
            },
        ),
    ];
    let spec = SceneSpec::default();
    println!(
        "| noise sigma | lighting | wrong | unknown in view | unknown near a hand | positions | outside-image queries wrong |"
    );
    println!("|---:|---|---:|---:|---:|---:|---:|");
    let mut seed = 1000;
    for sigma in [0.0f32, 5.0, 10.0, 20.0, 30.0] {
        for (name, lighting) in &lightings {
            seed += 1;
            let (t, _) = measure(seed, scenes, sigma, &spec, lighting);
            row(&sigma.to_string(), name, &t);
        }
    }
    // Beyond what the simulator produces: where perception starts to give up.
    let sloppy = SceneSpec {
        jitter: 0.006,
        ..spec
    };
    let stress = [
        (
            "40",
            40.0,
            "brightness 0.7..1.3, gradient up to 1/m",
            spec,
            lightings[5].1,
        ),
        ("60", 60.0, "nominal", spec, lightings[0].1),
        (
            "5",
            5.0,
            "brightness 0.5",
            spec,
            LightingSpec::Fixed(Lighting {
                brightness: 0.5,
                gradient: [0.0, 0.0],
            }),
        ),
        (
            "5",
            5.0,
            "brightness 1.6",
            spec,
            LightingSpec::Fixed(Lighting {
                brightness: 1.6,
                gradient: [0.0, 0.0],
            }),
        ),
        (
            "5",
            5.0,
            "gradient up to 3/m",
            spec,
            LightingSpec::Random {
                brightness: (1.0, 1.0),
                max_gradient: 3.0,
            },
        ),
        (
            "10, placement error 6 mm",
            10.0,
            "brightness 0.8..1.2, gradient up to 0.5/m",
            sloppy,
            lightings[4].1,
        ),
    ];
    for (label, sigma, name, spec, lighting) in stress {
        seed += 1;
        let (t, _) = measure(seed, scenes, sigma, &spec, &lighting);
        row(label, name, &t);
    }
}

fn row(sigma: &str, lighting: &str, t: &Tally) {
    let pct = |n: usize| 100.0 * n as f64 / t.positions.max(1) as f64;
    println!(
        "| {sigma} | {lighting} | {:.2} % ({}) | {:.2} % ({}) | {:.2} % ({}) | {} | {} of {} |",
        pct(t.wrong),
        t.wrong,
        pct(t.unknown_in_view),
        t.unknown_in_view,
        pct(t.unknown_near_hand),
        t.unknown_near_hand,
        t.positions,
        t.outside_wrong,
        t.outside
    );
}
