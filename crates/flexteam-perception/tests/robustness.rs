//! Property tests: classification never panics and always answers every query, whatever the image, pose, calibration or queries.

use flexteam_perception::{
    Calibration, CameraPose, ObjectType, Palette, Query, RgbImage, Seen, can_classify, classify,
    classify_detailed,
};
use proptest::prelude::*;

fn any_coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        -2.0..2.0f64,
        any::<f64>(),
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
    ]
}

fn any_image() -> impl Strategy<Value = RgbImage> {
    (0u32..48, 0u32..40, any::<u64>()).prop_map(|(w, h, seed)| {
        // Cheap arbitrary bytes: a xorshift stream from the seed.
        let mut s = seed | 1;
        let bytes = (0..w * h * 3)
            .map(|_| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                s as u8
            })
            .collect();
        RgbImage::from_raw(w, h, bytes).unwrap_or_default()
    })
}

fn any_calibration() -> impl Strategy<Value = Calibration> {
    prop_oneof![
        Just(Calibration::simulated()),
        (1u32..48, 1u32..40, 1e-5..0.01f64)
            .prop_map(|(w, h, mpp)| Calibration::top_down(w, h, mpp).unwrap_or_default()),
        (
            1u32..48,
            1u32..40,
            prop::array::uniform3(prop::array::uniform3(-1e3..1e3f64))
        )
            .prop_map(|(w, h, m)| Calibration::from_homography(w, h, m).unwrap_or_default()),
    ]
}

fn any_palette() -> impl Strategy<Value = Palette> {
    prop::collection::vec((any::<[u8; 3]>(), 0.001..0.5f64), 0..5).prop_map(|types| {
        Palette::new(
            types
                .into_iter()
                .enumerate()
                .map(|(i, (rgb, size))| ObjectType::new(format!("t{i}"), rgb, size)),
        )
        .expect("distinct ids and valid sizes")
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn classify_never_panics_and_answers_every_query(
        image in any_image(),
        calibration in any_calibration(),
        palette in any_palette(),
        pose in (any_coordinate(), any_coordinate()),
        queries in prop::collection::vec((any_coordinate(), any_coordinate()), 0..6),
    ) {
        let pose = CameraPose::new(pose.0, pose.1);
        let queries: Vec<Query> = queries.into_iter().map(|(x, y)| Query::new("q", x, y)).collect();
        let seen = classify(&image, pose, &calibration, &palette, &queries);
        prop_assert_eq!(seen.len(), queries.len());
        let detailed = classify_detailed(&image, pose, &calibration, &palette, &queries);
        for (s, d) in seen.iter().zip(&detailed) {
            prop_assert_eq!(s, &d.seen);
            prop_assert_eq!(d.unknown.is_some(), d.seen == Seen::Unknown);
        }
        for q in &queries {
            let _ = can_classify(pose, &calibration, &palette, q.x, q.y);
            let _ = calibration.project(pose, q.x, q.y);
        }
    }

    /// Arbitrary bytes in an image of the right size, looked at where positions would be.
    #[test]
    fn classify_survives_arbitrary_pixels_of_the_right_size(
        seed in any::<u64>(),
        palette in any_palette(),
        queries in prop::collection::vec((-0.2..0.2f64, -0.15..0.15f64), 1..6),
    ) {
        let mut s = seed | 1;
        let bytes = (0..320 * 240 * 3).map(|_| { s ^= s << 13; s ^= s >> 7; s ^= s << 17; s as u8 }).collect();
        let image = RgbImage::from_raw(320, 240, bytes).unwrap_or_default();
        let queries: Vec<Query> = queries.into_iter().map(|(x, y)| Query::new("q", x, y)).collect();
        let seen = classify(&image, CameraPose::default(), &Calibration::simulated(), &palette, &queries);
        prop_assert_eq!(seen.len(), queries.len());
    }
}

#[test]
fn an_image_of_the_wrong_size_is_unknown_everywhere() {
    let palette = Palette::new([ObjectType::new("red", [200, 50, 50], 0.05)]).expect("palette");
    let image = RgbImage::from_pixel(100, 100, image_pixel([120, 122, 125]));
    let seen = classify(
        &image,
        CameraPose::default(),
        &Calibration::simulated(),
        &palette,
        &[Query::new("a", 0.0, 0.0)],
    );
    assert_eq!(seen, vec![Seen::Unknown]);
}

#[test]
fn a_uniform_table_image_is_empty_where_it_can_be_judged() {
    let palette = Palette::new([ObjectType::new("red", [200, 50, 50], 0.05)]).expect("palette");
    let image = RgbImage::from_pixel(320, 240, image_pixel([120, 122, 125]));
    let queries = [
        Query::new("centre", 0.0, 0.0),
        Query::new("edge", 0.159, 0.0),
        Query::new("off", 1.0, 1.0),
    ];
    let seen = classify(
        &image,
        CameraPose::default(),
        &Calibration::simulated(),
        &palette,
        &queries,
    );
    assert_eq!(seen, vec![Seen::Empty, Seen::Unknown, Seen::Unknown]);
}

fn image_pixel(rgb: [u8; 3]) -> image::Rgb<u8> {
    image::Rgb(rgb)
}
