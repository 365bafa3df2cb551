//! Individual decisions: stacks, stamps, foreign colours, image edges, other skin colours and other camera geometries.

use flexteam_perception::{
    Appearance, Calibration, CameraPose, ObjectType, Palette, Query, Seen, UnknownReason,
    can_classify, classify, classify_detailed,
};
use flexteam_render as render;

const RED: [u8; 3] = [200, 50, 50];
const WHITE: [u8; 3] = [240, 240, 240];

fn paper() -> Palette {
    Palette::new([
        ObjectType::from_hex("bottle", "#c83232", 0.06).expect("colour"),
        ObjectType::from_hex("lid", "#f0f0f0", 0.05).expect("colour"),
    ])
    .expect("palette")
}

fn face(x: f64, y: f64, size: f64, rgb: [u8; 3], stamped: bool) -> render::TopFace {
    render::TopFace {
        x,
        y,
        size,
        rgb,
        stamped,
    }
}

fn shoot(scene: &render::Scene, sigma: f32) -> render::RgbImage {
    render::render(
        scene,
        render::CameraPose::new(0.0, 0.0),
        &render::CameraModel::simulated(),
        &render::RenderOptions {
            noise_sigma: sigma,
            ..render::RenderOptions::default()
        },
    )
    .expect("renders")
}

fn look(image: &render::RgbImage, palette: &Palette, at: &[(f64, f64)]) -> Vec<Seen> {
    let queries: Vec<Query> = at.iter().map(|&(x, y)| Query::new("p", x, y)).collect();
    classify(
        image,
        CameraPose::new(0.0, 0.0),
        &Calibration::simulated(),
        palette,
        &queries,
    )
}

fn object(id: &str, stamped: bool) -> Seen {
    Seen::Object {
        type_id: id.into(),
        stamped,
    }
}

#[test]
fn the_papers_pallet_bottles_lids_and_stamps() {
    let scene = render::Scene {
        items: vec![
            face(-0.1, 0.0, 0.06, RED, false),
            face(0.0, 0.0, 0.06, RED, true),
            face(0.0, 0.0, 0.05, WHITE, false),
            face(0.1, 0.0, 0.06, RED, false),
            face(0.1, 0.0, 0.05, WHITE, true),
        ],
        hands: vec![],
    };
    let image = shoot(&scene, 3.0);
    let seen = look(
        &image,
        &paper(),
        &[(-0.1, 0.0), (0.0, 0.0), (0.1, 0.0), (0.0, 0.08)],
    );
    // The stamp on the bottle under the lid is hidden, as on the real pallet.
    assert_eq!(
        seen,
        vec![
            object("bottle", false),
            object("lid", false),
            object("lid", true),
            Seen::Empty
        ]
    );
}

#[test]
fn a_colour_of_no_type_is_unknown_not_its_nearest_type() {
    // Orange is nearer to red than to anything else, but no bottle.
    let scene = render::Scene {
        items: vec![
            face(-0.05, 0.0, 0.05, [224, 112, 32], false),
            face(0.05, 0.0, 0.05, [60, 170, 200], false),
        ],
        hands: vec![],
    };
    let image = shoot(&scene, 3.0);
    let detailed = classify_detailed(
        &image,
        CameraPose::new(0.0, 0.0),
        &Calibration::simulated(),
        &paper(),
        &[
            Query::new("orange", -0.05, 0.0),
            Query::new("cyan", 0.05, 0.0),
        ],
    );
    for d in &detailed {
        assert_eq!(d.seen, Seen::Unknown, "{d:?}");
        assert!(
            matches!(
                d.unknown,
                Some(UnknownReason::NoMatch | UnknownReason::Unclear)
            ),
            "{d:?}"
        );
    }
}

#[test]
fn positions_at_or_beyond_the_image_edge_are_unknown() {
    let scene = render::Scene {
        items: vec![face(0.15, 0.0, 0.06, RED, false)],
        hands: vec![],
    };
    let image = shoot(&scene, 3.0);
    let palette = paper();
    let cal = Calibration::simulated();
    let pose = CameraPose::new(0.0, 0.0);
    // The face is cut by the right edge at 0.16: its patch (19 mm around) does not fit.
    assert!(!can_classify(pose, &cal, &palette, 0.15, 0.0));
    assert!(can_classify(pose, &cal, &palette, 0.13, 0.0));
    assert_eq!(
        look(&image, &palette, &[(0.15, 0.0), (0.5, 0.0), (0.0, -0.3)]),
        vec![Seen::Unknown; 3]
    );
    let d = classify_detailed(
        &image,
        pose,
        &cal,
        &palette,
        &[Query::new("edge", 0.15, 0.0)],
    );
    assert_eq!(d[0].unknown, Some(UnknownReason::OutOfImage));
}

#[test]
fn a_partly_covered_stamp_is_not_guessed() {
    // A dark disc smaller than a stamp and off centre: neither clearly stamped nor clearly not.
    let mut image = shoot(
        &render::Scene {
            items: vec![face(0.0, 0.0, 0.06, RED, false)],
            hands: vec![],
        },
        0.0,
    );
    for r in 112..128u32 {
        for c in 160..168u32 {
            image.put_pixel(c, r, image::Rgb([38, 34, 40]));
        }
    }
    assert_eq!(look(&image, &paper(), &[(0.0, 0.0)]), vec![Seen::Unknown]);
}

#[test]
fn every_calibrated_skin_colour_counts_as_a_hand() {
    // A gloved hand (blue nitrile) over a lid, drawn by hand since the renderer has one skin.
    let mut image = shoot(
        &render::Scene {
            items: vec![face(0.0, 0.0, 0.05, WHITE, false)],
            hands: vec![],
        },
        3.0,
    );
    let glove = [70, 110, 190];
    for r in 90..150u32 {
        for c in 150..215u32 {
            image.put_pixel(c, r, image::Rgb(glove));
        }
    }
    let palette = paper();
    let mut appearance = Appearance::default();
    appearance.skin.push(glove);
    let gloves = Calibration::simulated().with_appearance(appearance);
    let seen = classify_detailed(
        &image,
        CameraPose::new(0.0, 0.0),
        &gloves,
        &palette,
        &[Query::new("lid", 0.0, 0.0), Query::new("far", 1.0, 1.0)],
    );
    assert_eq!(seen[0].seen, Seen::Unknown);
    assert_eq!(seen[0].unknown, Some(UnknownReason::Occluded));
    assert!(seen[0].hand(), "what the coordinators are told: a hand");
    // Outside the image: unknown too, but no hand, so nobody is taken to work there.
    assert_eq!(seen[1].seen, Seen::Unknown);
    assert!(!seen[1].hand());
}

#[test]
fn a_coarser_camera_with_its_own_calibration_sees_the_same() {
    // 2 mm a pixel, 200 x 150: another camera, same code, its own calibration.
    let cam = render::CameraModel::new(200, 150, 0.002).expect("camera");
    let cal = Calibration::top_down(200, 150, 0.002).expect("calibration");
    let scene = render::Scene {
        items: vec![
            face(-0.1, 0.05, 0.06, RED, true),
            face(0.1, -0.05, 0.05, WHITE, false),
        ],
        hands: vec![render::Hand { x: 0.1, y: 0.1 }],
    };
    let pose = (0.5, 0.5);
    let shifted = render::Scene {
        items: scene
            .items
            .iter()
            .map(|f| face(f.x + pose.0, f.y + pose.1, f.size, f.rgb, f.stamped))
            .collect(),
        hands: scene
            .hands
            .iter()
            .map(|h| render::Hand {
                x: h.x + pose.0,
                y: h.y + pose.1,
            })
            .collect(),
    };
    let image = render::render(
        &shifted,
        render::CameraPose::new(pose.0, pose.1),
        &cam,
        &render::RenderOptions {
            noise_sigma: 5.0,
            ..render::RenderOptions::default()
        },
    )
    .expect("renders");
    let queries = [
        Query::new("bottle", pose.0 - 0.1, pose.1 + 0.05),
        Query::new("lid", pose.0 + 0.1, pose.1 - 0.05),
        Query::new("empty", pose.0 - 0.1, pose.1 - 0.08),
        Query::new("hand", pose.0 + 0.1, pose.1 + 0.1),
    ];
    let seen = classify(
        &image,
        CameraPose::new(pose.0, pose.1),
        &cal,
        &paper(),
        &queries,
    );
    assert_eq!(
        seen,
        vec![
            object("bottle", true),
            object("lid", false),
            Seen::Empty,
            Seen::Unknown
        ]
    );
    // The simulated calibration on this image is refused outright (wrong size).
    let wrong = classify(
        &image,
        CameraPose::new(pose.0, pose.1),
        &Calibration::simulated(),
        &paper(),
        &queries,
    );
    assert_eq!(wrong, vec![Seen::Unknown; 4]);
}

#[test]
fn a_general_homography_equal_to_the_simulated_camera_agrees_with_it() {
    // The simulated camera's mapping written as a homography of another scale and sign.
    let h = [
        [-2000.0, 0.0, -320.0],
        [0.0, 2000.0, -240.0],
        [0.0, 0.0, -2.0],
    ];
    let cal = Calibration::from_homography(320, 240, h).expect("calibration");
    let scene = render::Scene {
        items: vec![face(0.05, 0.03, 0.06, RED, true)],
        hands: vec![],
    };
    let image = shoot(&scene, 5.0);
    let queries = [Query::new("a", 0.05, 0.03), Query::new("b", -0.05, -0.03)];
    let seen = classify(&image, CameraPose::new(0.0, 0.0), &cal, &paper(), &queries);
    assert_eq!(seen, vec![object("bottle", true), Seen::Empty]);
}

#[test]
fn hands_are_seen_under_every_lighting() {
    let scene = render::Scene {
        items: vec![face(0.0, 0.0, 0.06, RED, false)],
        hands: vec![render::Hand { x: 0.0, y: 0.01 }],
    };
    for brightness in [0.6f32, 1.0, 1.4] {
        let image = render::render(
            &scene,
            render::CameraPose::new(0.0, 0.0),
            &render::CameraModel::simulated(),
            &render::RenderOptions {
                noise_sigma: 10.0,
                brightness,
                gradient: [0.8, 0.0],
                seed: 3,
            },
        )
        .expect("renders");
        assert_eq!(
            look(&image, &paper(), &[(0.0, 0.0)]),
            vec![Seen::Unknown],
            "brightness {brightness}"
        );
    }
}
