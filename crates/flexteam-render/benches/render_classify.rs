//! Criterion bench of one simulated sensor operation: render an image, classify the positions in it.
//!
//! The budget: 1,000 simulated runs of ~30 images each in under 3 s of CPU, so render plus
//! classify must stay well under 50 us an image.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use flexteam_perception as perception;
use flexteam_render::{
    CameraModel, CameraPose, Hand, RenderOptions, RgbImage, Scene, TopFace, render, render_into,
};

/// The paper's palletizing cell seen from above the pallet: two bottles (one with a lid,
/// stamped), an empty input position, a hand reaching in at the edge.
fn scene() -> (Scene, CameraPose, Vec<perception::Query>) {
    let bottle = [200, 50, 50];
    let lid = [240, 240, 240];
    let scene = Scene {
        items: vec![
            TopFace {
                x: 0.60,
                y: -0.05,
                size: 0.06,
                rgb: bottle,
                stamped: false,
            },
            TopFace {
                x: 0.60,
                y: 0.05,
                size: 0.06,
                rgb: bottle,
                stamped: false,
            },
            TopFace {
                x: 0.60,
                y: 0.05,
                size: 0.05,
                rgb: lid,
                stamped: true,
            },
        ],
        hands: vec![Hand { x: 0.72, y: 0.10 }],
    };
    let queries = vec![
        perception::Query::new("pallet-1", 0.60, -0.05),
        perception::Query::new("pallet-2", 0.60, 0.05),
        perception::Query::new("spare", 0.50, 0.0),
    ];
    (scene, CameraPose::new(0.58, 0.0), queries)
}

fn bench(c: &mut Criterion) {
    let (scene, pose, queries) = scene();
    let camera = CameraModel::simulated();
    let calibration = perception::Calibration::simulated();
    let palette = perception::Palette::new([
        perception::ObjectType::new("bottle", [200, 50, 50], 0.06),
        perception::ObjectType::new("lid", [240, 240, 240], 0.05),
    ])
    .expect("valid palette");
    let ppose = perception::CameraPose::new(pose.x, pose.y);
    let options = RenderOptions::default();

    // Check once that the bench measures real work with the right answers.
    let image = render(&scene, pose, &camera, &options).expect("renders");
    let seen = perception::classify(&image, ppose, &calibration, &palette, &queries);
    assert_eq!(
        seen,
        vec![
            perception::Seen::Object {
                type_id: "bottle".into(),
                stamped: false
            },
            perception::Seen::Object {
                type_id: "lid".into(),
                stamped: true
            },
            perception::Seen::Empty,
        ]
    );

    let mut seed = 0u64;
    c.bench_function("render (new image)", |b| {
        b.iter(|| {
            seed += 1;
            render(black_box(&scene), pose, &camera, &options.with_seed(seed))
        });
    });
    let mut buffer = RgbImage::new(camera.width(), camera.height());
    c.bench_function("render_into (reused buffer)", |b| {
        b.iter(|| {
            seed += 1;
            render_into(
                black_box(&scene),
                pose,
                &camera,
                &options.with_seed(seed),
                &mut buffer,
            )
        });
    });
    let lit = RenderOptions {
        brightness: 0.8,
        gradient: [1.0, 0.0],
        ..options
    };
    c.bench_function("render with lighting variation", |b| {
        b.iter(|| {
            seed += 1;
            render(black_box(&scene), pose, &camera, &lit.with_seed(seed))
        });
    });
    c.bench_function("classify 3 positions", |b| {
        b.iter(|| perception::classify(black_box(&image), ppose, &calibration, &palette, &queries));
    });
    c.bench_function("classify 1 position", |b| {
        b.iter(|| {
            perception::classify(
                black_box(&image),
                ppose,
                &calibration,
                &palette,
                &queries[..1],
            )
        });
    });
    c.bench_function("render + classify 3 positions", |b| {
        b.iter(|| {
            seed += 1;
            let image = render(black_box(&scene), pose, &camera, &options.with_seed(seed))
                .expect("renders");
            perception::classify(&image, ppose, &calibration, &palette, &queries)
        });
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
