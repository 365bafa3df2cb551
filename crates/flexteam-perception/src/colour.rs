//! Colour arithmetic: `#rrggbb` parsing, sRGB to CIELAB, and the colour difference perception decides by.

use std::sync::OnceLock;

use crate::PerceptionError;

/// A CIELAB colour (D65 white point), `[L*, a*, b*]`.
pub type Lab = [f32; 3];

/// Weight of the lightness difference in [`delta_e`]. Lighting changes move lightness far
/// more than hue, and our lighting estimate is never perfect, so a lightness error counts
/// half as much as a chroma error (the 2:1 lightness-to-chroma ratio CMC l:c uses for
/// acceptability).
pub const LIGHTNESS_WEIGHT: f32 = 0.5;

/// Parses `#rrggbb` (the task model's colour syntax; the `#` is optional, case is free).
pub fn parse_hex_colour(text: &str) -> Result<[u8; 3], PerceptionError> {
    let bad = || PerceptionError::InvalidColour(text.to_owned());
    let hex = text.trim();
    let hex = hex.strip_prefix('#').unwrap_or(hex);
    if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return Err(bad());
    }
    let channel = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
    Ok([channel(0)?, channel(2)?, channel(4)?])
}

fn lab_f_exact(t: f32) -> f32 {
    const EPS: f32 = 216.0 / 24_389.0;
    const KAPPA: f32 = 24_389.0 / 27.0;
    if t > EPS {
        t.cbrt()
    } else {
        (KAPPA * t + 16.0) / 116.0
    }
}

/// Intervals of the table of the Lab function over `[0, 1]`.
const F_STEPS: usize = 4096;

/// Lookup tables that make a Lab conversion a handful of multiplications, built once.
#[derive(Debug)]
pub(crate) struct Tables {
    /// sRGB-encoded byte to linear light: the transfer function costs a `powf`.
    linear: [f32; 256],
    /// The Lab function `f(t)` at `t = i / F_STEPS`: a cube root per channel per sampled
    /// pixel was most of the classification time. The function is linear below its knee
    /// and smooth above, so linear interpolation over 4096 steps moves L*, a*, b* by under
    /// 0.005 (a test checks).
    f: [f32; F_STEPS + 2],
}

/// The lookup tables; callers converting many colours fetch them once.
pub(crate) fn tables() -> &'static Tables {
    static TABLES: OnceLock<Box<Tables>> = OnceLock::new();
    TABLES.get_or_init(|| {
        let mut t = Box::new(Tables {
            linear: [0.0; 256],
            f: [0.0; F_STEPS + 2],
        });
        for (i, v) in t.linear.iter_mut().enumerate() {
            let c = i as f64 / 255.0;
            *v = if c <= 0.040_45 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            } as f32;
        }
        for (i, v) in t.f.iter_mut().enumerate() {
            *v = lab_f_exact(i as f32 / F_STEPS as f32);
        }
        t
    })
}

impl Tables {
    fn f(&self, t: f32) -> f32 {
        if !(0.0..1.0).contains(&t) {
            // Only at or a hair above the white point (linear light is never negative).
            return lab_f_exact(t);
        }
        let x = t * F_STEPS as f32;
        // i + 1 <= F_STEPS is in bounds, which lets the compiler drop the checks.
        let i = (x as usize).min(F_STEPS - 1);
        let (a, b) = (self.f[i], self.f[i + 1]);
        a + (b - a) * (x - i as f32)
    }

    /// CIELAB of an sRGB colour (within 0.005 of the exact formula).
    pub(crate) fn lab(&self, rgb: [u8; 3]) -> Lab {
        let (x, y, z) = self.xyz(rgb);
        lab_from_f(self.f(x), self.f(y), self.f(z))
    }

    /// XYZ relative to the D65 white.
    fn xyz(&self, rgb: [u8; 3]) -> (f32, f32, f32) {
        let [r, g, b] = rgb.map(|c| self.linear[usize::from(c)]);
        // sRGB primaries to XYZ, already divided by the D65 white (0.95047, 1, 1.08883).
        (
            (0.412_456_4 * r + 0.357_576_1 * g + 0.180_437_5 * b) / 0.950_47,
            0.212_672_9 * r + 0.715_152_2 * g + 0.072_175 * b,
            (0.019_333_9 * r + 0.119_192 * g + 0.950_304_1 * b) / 1.088_83,
        )
    }
}

fn lab_from_f(fx: f32, fy: f32, fz: f32) -> Lab {
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIELAB of an sRGB colour with the exact Lab function, to check the table against.
#[cfg(test)]
fn srgb_to_lab_exact(rgb: [u8; 3]) -> Lab {
    let (x, y, z) = tables().xyz(rgb);
    lab_from_f(lab_f_exact(x), lab_f_exact(y), lab_f_exact(z))
}

/// CIELAB of an sRGB colour (within 0.005 of the exact formula).
pub fn srgb_to_lab(rgb: [u8; 3]) -> Lab {
    tables().lab(rgb)
}

/// Squared colour difference with lightness weighted by [`LIGHTNESS_WEIGHT`].
pub fn delta_e_sq(a: Lab, b: Lab) -> f32 {
    let dl = (a[0] - b[0]) * LIGHTNESS_WEIGHT;
    let da = a[1] - b[1];
    let db = a[2] - b[2];
    dl * dl + da * da + db * db
}

/// The colour difference perception decides by: CIE76 Delta E with lightness weighted by
/// [`LIGHTNESS_WEIGHT`].
pub fn delta_e(a: Lab, b: Lab) -> f32 {
    delta_e_sq(a, b).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_task_models_colours() {
        assert_eq!(parse_hex_colour("#c83232"), Ok([200, 50, 50]));
        assert_eq!(parse_hex_colour("F0f0F0"), Ok([240, 240, 240]));
        for bad in [
            "", "#", "#12345", "#1234567", "#gg0000", "#+12345", "#é1234",
        ] {
            assert!(parse_hex_colour(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn lab_matches_reference_values() {
        // Reference values from the CIE formulas (D65), to 0.1.
        let close = |a: Lab, b: Lab| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 0.1);
        assert!(close(srgb_to_lab([255, 255, 255]), [100.0, 0.0, 0.0]));
        assert!(close(srgb_to_lab([0, 0, 0]), [0.0, 0.0, 0.0]));
        assert!(
            close(srgb_to_lab([255, 0, 0]), [53.24, 80.09, 67.20]),
            "{:?}",
            srgb_to_lab([255, 0, 0])
        );
        assert!(close(srgb_to_lab([0, 0, 255]), [32.30, 79.19, -107.86]));
        let grey = srgb_to_lab([128, 128, 128]);
        assert!((grey[0] - 53.59).abs() < 0.1 && grey[1].abs() < 0.05 && grey[2].abs() < 0.05);
    }

    #[test]
    fn the_tabulated_lab_function_is_within_0_005_of_the_exact_one() {
        let mut worst = 0.0f32;
        for r in (0..=255u8).step_by(5).chain([255]) {
            for g in (0..=255u8).step_by(5).chain([255]) {
                for b in (0..=255u8).step_by(5).chain([255]) {
                    let (fast, exact) = (srgb_to_lab([r, g, b]), srgb_to_lab_exact([r, g, b]));
                    for k in 0..3 {
                        worst = worst.max((fast[k] - exact[k]).abs());
                    }
                }
            }
        }
        assert!(worst < 0.005, "worst difference {worst}");
    }

    #[test]
    fn lightness_counts_half() {
        let a = [50.0, 0.0, 0.0];
        assert!((delta_e(a, [60.0, 0.0, 0.0]) - 5.0).abs() < 1e-6);
        assert!((delta_e(a, [50.0, 10.0, 0.0]) - 10.0).abs() < 1e-6);
    }
}
