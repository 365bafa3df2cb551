//! A hand on or near a position makes it Unknown or leaves it correct, never a wrong answer.

mod common;

use common::{Lighting, LightingSpec, SceneSpec, classify_case, random_case, render_case};
use flexteam_perception::{Calibration, CameraPose, ObjectType, Palette, Query, Seen};
use flexteam_render as render;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Every scene has one or two hands, almost all of them on or within 0.08 m of a position.
#[test]
fn hands_never_cause_a_wrong_answer() {
    let spec = SceneSpec {
        hand_chance: 1.0,
        hand_on_position: 0.95,
        ..SceneSpec::default()
    };
    let conditions = [
        (0.0, LightingSpec::Fixed(Lighting::NOMINAL)),
        (
            5.0,
            LightingSpec::Random {
                brightness: (0.8, 1.2),
                max_gradient: 0.5,
            },
        ),
        (
            10.0,
            LightingSpec::Random {
                brightness: (0.8, 1.2),
                max_gradient: 0.5,
            },
        ),
    ];
    let mut near = 0;
    let mut near_unknown = 0;
    for (k, (sigma, lighting)) in conditions.iter().enumerate() {
        let mut rng = ChaCha8Rng::seed_from_u64(100 + k as u64);
        for n in 0..300u64 {
            let case = random_case(&mut rng, &spec, lighting);
            let image = render_case(&case, *sigma, n);
            let seen = classify_case(&case, &image);
            for ((truth, seen), q) in case.truth.iter().zip(&seen).zip(&case.queries) {
                if truth.hand_distance <= 0.08 {
                    near += 1;
                    near_unknown += usize::from(*seen == Seen::Unknown);
                }
                assert!(
                    *seen == Seen::Unknown || *seen == truth.seen,
                    "sigma {sigma}, scene {n}, {}: saw {seen:?}, truth {:?}, hand at {:.3} m",
                    q.position,
                    truth.seen,
                    truth.hand_distance
                );
            }
        }
    }
    // The test must actually have put hands over positions, and those must mostly be
    // Unknown (a hand right on a position hides it).
    assert!(near > 500, "{near}");
    assert!(near_unknown * 2 > near, "{near_unknown} of {near}");
}

/// The sweep: a hand moved from right on a position outwards, in every direction, over a
/// stamped red bottle, a white lid and an empty position.
#[test]
fn a_hand_sweeping_across_a_position_is_unknown_or_correct() {
    let palette = Palette::new([
        ObjectType::from_hex("bottle", "#c83232", 0.06).expect("colour"),
        ObjectType::from_hex("lid", "#f0f0f0", 0.05).expect("colour"),
    ])
    .expect("palette");
    let pose = (0.5, 0.0);
    let contents = [
        (
            Some(([200, 50, 50], 0.06, true)),
            Seen::Object {
                type_id: "bottle".into(),
                stamped: true,
            },
        ),
        (
            Some(([240, 240, 240], 0.05, false)),
            Seen::Object {
                type_id: "lid".into(),
                stamped: false,
            },
        ),
        (None, Seen::Empty),
    ];
    for (content, truth) in contents {
        let mut unknown_at_zero = false;
        for step in 0..=12u32 {
            let d = 0.01 * f64::from(step);
            for k in 0..8u32 {
                let a = f64::from(k) * std::f64::consts::FRAC_PI_4;
                let mut scene = render::Scene::default();
                if let Some((rgb, size, stamped)) = content {
                    scene.items.push(render::TopFace {
                        x: 0.5,
                        y: 0.0,
                        size,
                        rgb,
                        stamped,
                    });
                }
                scene.hands.push(render::Hand {
                    x: 0.5 + d * a.cos(),
                    y: d * a.sin(),
                });
                let image = render::render(
                    &scene,
                    render::CameraPose::new(pose.0, pose.1),
                    &render::CameraModel::simulated(),
                    &render::RenderOptions::default().with_seed(u64::from(step) * 8 + u64::from(k)),
                )
                .expect("renders");
                let seen = flexteam_perception::classify(
                    &image,
                    CameraPose::new(pose.0, pose.1),
                    &Calibration::simulated(),
                    &palette,
                    &[Query::new("p", 0.5, 0.0)],
                );
                assert!(
                    seen[0] == Seen::Unknown || seen[0] == truth,
                    "hand {d:.2} m away at {a:.2} rad: saw {:?}, truth {truth:?}",
                    seen[0]
                );
                if step == 0 {
                    unknown_at_zero |= seen[0] == Seen::Unknown;
                }
                if d >= 0.09 {
                    // The hand's edge is now clear of the face and of the colour patch.
                    assert_eq!(seen[0], truth, "hand {d:.2} m away at {a:.2} rad");
                }
            }
        }
        assert!(unknown_at_zero, "a hand right on {truth:?} must hide it");
    }
}
