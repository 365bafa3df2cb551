//! Data-driven accuracy tests: perception on many rendered scenes, clean and with noise and lighting changes.

mod common;

use common::{Lighting, LightingSpec, SceneSpec, measure};

fn no_hands() -> SceneSpec {
    SceneSpec {
        hand_chance: 0.0,
        ..SceneSpec::default()
    }
}

#[test]
fn clean_images_are_classified_perfectly() {
    let (tally, failures) = measure(
        1,
        400,
        0.0,
        &SceneSpec::default(),
        &LightingSpec::Fixed(Lighting::NOMINAL),
    );
    assert!(tally.positions > 1000, "{tally:?}");
    assert!(tally.outside > 50, "{tally:?}");
    assert_eq!(tally.wrong, 0, "{tally:?} {failures:#?}");
    assert_eq!(tally.unknown_in_view, 0, "{tally:?} {failures:#?}");
    assert_eq!(tally.outside_wrong, 0, "{tally:?} {failures:#?}");
}

#[test]
fn clean_images_without_placement_error_are_classified_perfectly() {
    let spec = SceneSpec {
        jitter: 0.0,
        ..SceneSpec::default()
    };
    let (tally, failures) = measure(2, 200, 0.0, &spec, &LightingSpec::Fixed(Lighting::NOMINAL));
    assert_eq!(
        (tally.wrong, tally.unknown_in_view, tally.outside_wrong),
        (0, 0, 0),
        "{tally:?} {failures:#?}"
    );
}

/// The moderate conditions the simulator and a decent real cell are in: noise up to sigma
/// 10, exposure within +-20 %, lighting falling off by up to 5 % per 10 cm.
#[test]
fn moderate_noise_and_lighting_stay_within_bounds() {
    let lighting = LightingSpec::Random {
        brightness: (0.8, 1.2),
        max_gradient: 0.5,
    };
    for (seed, sigma) in [(10, 5.0), (11, 10.0)] {
        let (tally, failures) = measure(seed, 250, sigma, &SceneSpec::default(), &lighting);
        assert!(tally.positions > 600, "{tally:?}");
        // Measured: no wrong answer and no needless Unknown in 3,000 positions (README).
        assert!(
            tally.wrong_rate() <= 0.001,
            "sigma {sigma}: {tally:?} {failures:#?}"
        );
        assert!(
            tally.unknown_rate() <= 0.005,
            "sigma {sigma}: {tally:?} {failures:#?}"
        );
        assert_eq!(tally.outside_wrong, 0, "{failures:#?}");
    }
}

/// Strong exposure changes alone (no noise to speak of) must not confuse white with the
/// table, even when the white saturates.
#[test]
fn strong_exposure_changes_are_absorbed() {
    for (seed, brightness) in [(20, 0.7), (21, 1.3)] {
        let lighting = LightingSpec::Fixed(Lighting {
            brightness,
            gradient: [0.0, 0.0],
        });
        let (tally, failures) = measure(seed, 150, 3.0, &no_hands(), &lighting);
        assert_eq!(
            tally.wrong, 0,
            "brightness {brightness}: {tally:?} {failures:#?}"
        );
        assert!(
            tally.unknown_rate() <= 0.01,
            "brightness {brightness}: {tally:?} {failures:#?}"
        );
    }
}

/// Heavy noise and lighting changes together may cost answers (`Unknown`), but perception
/// must stay honest: next to no definite wrong answer.
#[test]
fn heavy_noise_degrades_to_unknown_rather_than_wrong() {
    let lighting = LightingSpec::Random {
        brightness: (0.7, 1.3),
        max_gradient: 1.0,
    };
    for (seed, sigma) in [(30, 20.0), (31, 30.0)] {
        let (tally, failures) = measure(seed, 200, sigma, &SceneSpec::default(), &lighting);
        assert!(
            tally.wrong_rate() <= 0.002,
            "sigma {sigma}: {tally:?} {failures:#?}"
        );
        assert!(
            tally.unknown_rate() <= 0.02,
            "sigma {sigma}: {tally:?} {failures:#?}"
        );
    }
}
