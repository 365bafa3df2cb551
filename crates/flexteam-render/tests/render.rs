//! Tests of the simulated camera: geometry convention, colours, noise, lighting, determinism, PNG, and agreement with perception's calibration.

use flexteam_render::{
    CameraModel, CameraPose, HAND_RADIUS_M, Hand, RenderError, RenderOptions, RgbImage, SKIN_RGB,
    STAMP_RGB, Scene, TABLE_RGB, TopFace, encode_png, render,
};
use proptest::prelude::*;

fn px(image: &RgbImage, c: u32, r: u32) -> [u8; 3] {
    image.get_pixel(c, r).0
}

fn clean(scene: &Scene, pose: CameraPose) -> RgbImage {
    render(
        scene,
        pose,
        &CameraModel::simulated(),
        &RenderOptions::clean(),
    )
    .expect("renders")
}

fn face(x: f64, y: f64, size: f64, rgb: [u8; 3], stamped: bool) -> TopFace {
    TopFace {
        x,
        y,
        size,
        rgb,
        stamped,
    }
}

#[test]
fn an_empty_clean_scene_is_uniform_table() {
    let image = clean(&Scene::default(), CameraPose::new(0.3, 0.2));
    assert_eq!(image.dimensions(), (320, 240));
    assert!(image.pixels().all(|p| p.0 == TABLE_RGB));
}

#[test]
fn image_x_is_table_x_and_image_rows_run_along_minus_y() {
    let pose = CameraPose::new(0.5, -0.1);
    // A 10 mm face 100 mm right of and 50 mm above (table +y) the image centre.
    let image = clean(
        &Scene {
            items: vec![face(0.6, -0.05, 0.01, [200, 50, 50], false)],
            hands: vec![],
        },
        pose,
    );
    let red: Vec<(u32, u32)> = image
        .enumerate_pixels()
        .filter(|(_, _, p)| p.0 == [200, 50, 50])
        .map(|(c, r, _)| (c, r))
        .collect();
    assert_eq!(
        red.len(),
        100,
        "a 10 mm face at 1 mm a pixel covers 10 x 10 pixels"
    );
    let (cmin, cmax) = (red.iter().map(|p| p.0).min(), red.iter().map(|p| p.0).max());
    let (rmin, rmax) = (red.iter().map(|p| p.1).min(), red.iter().map(|p| p.1).max());
    // Centre at u = 160 + 100 = 260, v = 120 - 50 = 70.
    assert_eq!((cmin, cmax), (Some(255), Some(264)));
    assert_eq!((rmin, rmax), (Some(65), Some(74)));
}

#[test]
fn stamps_are_dark_discs_and_later_faces_cover_earlier_ones() {
    let pose = CameraPose::new(0.0, 0.0);
    let scene = Scene {
        items: vec![
            face(0.0, 0.0, 0.06, [200, 50, 50], true),
            face(0.05, 0.0, 0.06, [200, 50, 50], false),
        ],
        hands: vec![],
    };
    let image = clean(&scene, pose);
    assert_eq!(px(&image, 160, 120), STAMP_RGB);
    // The stamp's diameter is 40 % of 60 mm: 24 mm, so 11 mm out is ink and 13 mm is face.
    assert_eq!(px(&image, 160 + 11, 120), STAMP_RGB);
    assert_eq!(px(&image, 160 + 13, 120), [200, 50, 50]);
    // A lid on a bottle: the lid's colour inside, the bottle's rim around it.
    let lid = Scene {
        items: vec![
            face(0.0, 0.0, 0.06, [200, 50, 50], false),
            face(0.0, 0.0, 0.05, [240, 240, 240], false),
        ],
        hands: vec![],
    };
    let image = clean(&lid, pose);
    assert_eq!(px(&image, 160, 120), [240, 240, 240]);
    assert_eq!(px(&image, 160 + 27, 120), [200, 50, 50]);
    assert_eq!(px(&image, 160 + 31, 120), TABLE_RGB);
}

#[test]
fn hands_occlude_what_lies_under_them() {
    let pose = CameraPose::new(0.0, 0.0);
    let scene = Scene {
        items: vec![face(0.0, 0.0, 0.06, [240, 240, 240], true)],
        hands: vec![Hand { x: 0.01, y: 0.0 }],
    };
    let image = clean(&scene, pose);
    assert_eq!(px(&image, 160, 120), SKIN_RGB);
    let skin = image.pixels().filter(|p| p.0 == SKIN_RGB).count() as f64;
    let disc = std::f64::consts::PI * (HAND_RADIUS_M * 1000.0).powi(2);
    assert!(
        (skin - disc).abs() < 0.01 * disc,
        "{skin} skin pixels for a disc of {disc}"
    );
    // Beyond the hand, the face is still there.
    assert_eq!(px(&image, 160 - 45, 120), TABLE_RGB);
}

#[test]
fn shapes_partly_or_wholly_outside_the_image_are_clipped() {
    let pose = CameraPose::new(0.0, 0.0);
    let scene = Scene {
        items: vec![
            face(0.16, 0.12, 0.06, [0, 0, 200], true),
            face(5.0, 5.0, 0.06, [0, 200, 0], false),
        ],
        hands: vec![
            Hand { x: -0.16, y: -0.12 },
            Hand {
                x: f64::NAN,
                y: 0.0,
            },
        ],
    };
    let image = clean(&scene, pose);
    assert_eq!(px(&image, 319, 0), STAMP_RGB);
    assert_eq!(
        image.pixels().filter(|p| p.0 == [0, 0, 200]).count(),
        30 * 30 - image.pixels().filter(|p| p.0 == STAMP_RGB).count()
    );
    assert_eq!(px(&image, 0, 239), SKIN_RGB);
    assert!(image.pixels().all(|p| p.0 != [0, 200, 0]));
}

#[test]
fn rendering_is_deterministic_and_the_seed_chooses_the_noise() {
    let scene = Scene {
        items: vec![face(0.02, 0.01, 0.05, [200, 50, 50], true)],
        hands: vec![Hand { x: 0.1, y: 0.05 }],
    };
    let pose = CameraPose::new(0.0, 0.0);
    let cam = CameraModel::simulated();
    let opts = RenderOptions {
        noise_sigma: 8.0,
        brightness: 0.9,
        gradient: [0.5, -0.3],
        seed: 42,
    };
    let a = render(&scene, pose, &cam, &opts).expect("renders");
    let b = render(&scene, pose, &cam, &opts).expect("renders");
    assert_eq!(a.as_raw(), b.as_raw());
    let c = render(&scene, pose, &cam, &opts.with_seed(43)).expect("renders");
    assert_ne!(a.as_raw(), c.as_raw());
    // Without noise the seed does not matter.
    let clean = RenderOptions {
        noise_sigma: 0.0,
        ..opts
    };
    let d = render(&scene, pose, &cam, &clean).expect("renders");
    let e = render(&scene, pose, &cam, &clean.with_seed(7)).expect("renders");
    assert_eq!(d.as_raw(), e.as_raw());
    // render_into a buffer of the wrong size resizes it and gives the same bytes.
    let mut buffer = RgbImage::new(3, 3);
    flexteam_render::render_into(&scene, pose, &cam, &opts, &mut buffer).expect("renders");
    assert_eq!(buffer.as_raw(), a.as_raw());
}

#[test]
fn noise_has_the_requested_sigma_and_no_bias() {
    for sigma in [3.0f32, 10.0, 30.0] {
        let image = render(
            &Scene::default(),
            CameraPose::default(),
            &CameraModel::simulated(),
            &RenderOptions {
                noise_sigma: sigma,
                seed: 5,
                ..RenderOptions::default()
            },
        )
        .expect("renders");
        for (k, &table) in TABLE_RGB.iter().enumerate() {
            let values: Vec<f64> = image.pixels().map(|p| f64::from(p.0[k])).collect();
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / values.len() as f64;
            let sd = var.sqrt();
            assert!(
                (mean - f64::from(table)).abs() < 0.5,
                "sigma {sigma}: mean {mean}"
            );
            assert!(
                (sd - f64::from(sigma)).abs() < 0.05 * f64::from(sigma) + 0.3,
                "sigma {sigma}: sd {sd}"
            );
        }
    }
}

#[test]
fn lighting_scales_brightness_and_follows_the_gradient() {
    let cam = CameraModel::simulated();
    let render_with = |brightness, gradient| {
        render(
            &Scene::default(),
            CameraPose::default(),
            &cam,
            &RenderOptions {
                brightness,
                gradient,
                ..RenderOptions::clean()
            },
        )
        .expect("renders")
    };
    let dark = render_with(0.5, [0.0, 0.0]);
    assert_eq!(
        px(&dark, 10, 10),
        TABLE_RGB.map(|v| (f64::from(v) * 0.5).round() as u8)
    );
    let bright = render_with(3.0, [0.0, 0.0]);
    assert_eq!(px(&bright, 10, 10), [255, 255, 255]);
    // +1 per metre along +x: 0.16 m right of centre is 16 % brighter, left 16 % darker.
    let gx = render_with(1.0, [1.0, 0.0]);
    let right = f64::from(px(&gx, 319, 100)[1]);
    let left = f64::from(px(&gx, 0, 100)[1]);
    assert!((right / 122.0 - 1.1595).abs() < 0.01, "{right}");
    assert!((left / 122.0 - 0.8405).abs() < 0.01, "{left}");
    // +1 per metre along +y: the top rows (table +y) are brighter.
    let gy = render_with(1.0, [0.0, 1.0]);
    assert!(px(&gy, 100, 0)[1] > px(&gy, 100, 239)[1]);
}

#[test]
fn invalid_options_and_cameras_are_errors() {
    let scene = Scene::default();
    let cam = CameraModel::simulated();
    let pose = CameraPose::default();
    for bad in [
        RenderOptions {
            noise_sigma: -1.0,
            ..RenderOptions::default()
        },
        RenderOptions {
            noise_sigma: f32::NAN,
            ..RenderOptions::default()
        },
        RenderOptions {
            brightness: f32::INFINITY,
            ..RenderOptions::default()
        },
        RenderOptions {
            gradient: [0.0, 1e6],
            ..RenderOptions::default()
        },
    ] {
        assert!(
            matches!(
                render(&scene, pose, &cam, &bad),
                Err(RenderError::InvalidOptions(_))
            ),
            "{bad:?}"
        );
    }
    assert!(matches!(
        render(
            &scene,
            CameraPose::new(f64::NAN, 0.0),
            &cam,
            &RenderOptions::default()
        ),
        Err(RenderError::InvalidPose { .. })
    ));
    assert!(CameraModel::new(0, 240, 0.001).is_err());
    assert!(CameraModel::new(320, 240, 0.0).is_err());
    assert!(CameraModel::new(100_000, 240, 0.001).is_err());
    assert!(CameraModel::new(64, 48, 0.005).is_ok());
}

#[test]
fn png_round_trips() {
    let scene = Scene {
        items: vec![face(0.0, 0.0, 0.05, [200, 50, 50], true)],
        hands: vec![],
    };
    let image = render(
        &scene,
        CameraPose::default(),
        &CameraModel::simulated(),
        &RenderOptions::default(),
    )
    .expect("renders");
    let png = encode_png(&image).expect("encodes");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let decoded = image::load_from_memory(&png).expect("decodes").to_rgb8();
    assert_eq!(decoded.as_raw(), image.as_raw());
}

/// The renderer and perception must agree on the camera convention and the colours, or
/// the simulator would test perception against a different camera than it claims.
#[test]
fn perception_calibration_agrees_with_the_renderer() {
    use flexteam_perception as perception;
    let cam = CameraModel::simulated();
    let cal = perception::Calibration::simulated();
    let pose = CameraPose::new(0.37, -0.21);
    let ppose = perception::CameraPose::new(pose.x, pose.y);
    for i in 0..200 {
        let (x, y) = (
            pose.x + (f64::from(i % 20) - 9.7) * 0.0161,
            pose.y + (f64::from(i / 20) - 4.6) * 0.0253,
        );
        let (u, v) = cam.to_pixel(pose, x, y);
        let inside = u >= 0.0 && v >= 0.0 && u < 320.0 && v < 240.0;
        match cal.project(ppose, x, y) {
            Some((pu, pv)) => {
                assert!(inside);
                assert!((f64::from(pu) - u).abs() < 1e-3 && (f64::from(pv) - v).abs() < 1e-3);
            }
            None => assert!(!inside, "({x}, {y}) at ({u}, {v})"),
        }
    }
    let appearance = perception::Appearance::default();
    assert_eq!(appearance.table, TABLE_RGB);
    assert_eq!(appearance.skin, vec![SKIN_RGB]);
    assert_eq!(appearance.stamp, STAMP_RGB);
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1.0..1.0f64,
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1e300)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn render_never_panics(
        faces in prop::collection::vec((any_f64(), any_f64(), any_f64(), any::<[u8; 3]>(), any::<bool>()), 0..6),
        hands in prop::collection::vec((any_f64(), any_f64()), 0..3),
        pose in (any_f64(), any_f64()),
        size in (1u32..64, 1u32..48, prop_oneof![1e-6..0.1f64, Just(1e300)]),
        sigma in prop_oneof![0.0..120.0f32, Just(f32::NAN)],
        brightness in -1.0..12.0f32,
        gradient in (-200.0..200.0f32, -200.0..200.0f32),
        seed in any::<u64>(),
    ) {
        let scene = Scene {
            items: faces.into_iter().map(|(x, y, size, rgb, stamped)| TopFace { x, y, size, rgb, stamped }).collect(),
            hands: hands.into_iter().map(|(x, y)| Hand { x, y }).collect(),
        };
        let Ok(cam) = CameraModel::new(size.0, size.1, size.2) else { return Ok(()) };
        let options = RenderOptions { noise_sigma: sigma, brightness, gradient: [gradient.0, gradient.1], seed };
        if let Ok(image) = render(&scene, CameraPose::new(pose.0, pose.1), &cam, &options) {
            prop_assert_eq!(image.dimensions(), (size.0, size.1));
        }
    }
}
