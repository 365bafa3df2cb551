//! Camera calibration: where a table point appears in the image, and what the table, hands and stamps look like.

use crate::PerceptionError;

/// The point on the table (metres, table frame) the robot put the camera over: for the
/// eye-in-hand camera this is all perception knows about where the image was taken.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CameraPose {
    pub x: f64,
    pub y: f64,
}

impl CameraPose {
    pub fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
}

/// Reference colours under nominal lighting, as this camera records them. Perception
/// measures the actual table colour around every position and scales these (and the
/// object types' colours) by the ratio, which is how it copes with lighting changes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Appearance {
    /// The empty table.
    pub table: [u8; 3],
    /// The skin (and glove) colours of the cell's workers: any of these over a position
    /// means a hand occludes it. A hand of a colour not listed here is taken for whatever
    /// it resembles, so a real cell lists every worker's; more entries cost nothing but
    /// the chance that a part of a similar colour is taken for a hand (`Unknown`).
    pub skin: Vec<[u8; 3]>,
    /// A stamp's ink.
    pub stamp: [u8; 3],
}

impl Default for Appearance {
    /// The simulated camera's colours (flexteam-render's `TABLE_RGB`, `SKIN_RGB`, `STAMP_RGB`;
    /// a test there keeps them equal).
    fn default() -> Self {
        Self {
            table: [120, 122, 125],
            skin: vec![[214, 164, 132]],
            stamp: [38, 34, 40],
        }
    }
}

/// How table-plane points map to pixels, plus the reference colours.
///
/// The geometry is a 3x3 homography `H` from table-plane metres *relative to the camera
/// pose* `(x - pose.x, y - pose.y, 1)` to homogeneous continuous image coordinates
/// `(u, v, w)`; pixel `(c, r)` covers `[c, c+1) x [r, r+1)`. This is exact for a pinhole
/// camera at a fixed height and orientation above a flat table, which is what an
/// eye-in-hand camera moved by translation is: a real camera is calibrated once (e.g.
/// from four or more marked table points) and the same code runs unchanged.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    width: u32,
    height: u32,
    homography: [[f64; 3]; 3],
    appearance: Appearance,
}

impl Calibration {
    /// Largest accepted image side.
    pub const MAX_SIDE: u32 = 8192;

    /// The simulated camera: 320 x 240 pixels, 1 mm a pixel, image x = table +x,
    /// image y (rows down) = table -y, the pose at the image centre.
    pub fn simulated() -> Self {
        Self {
            width: 320,
            height: 240,
            homography: top_down_homography(320, 240, 0.001),
            appearance: Appearance::default(),
        }
    }

    /// A camera looking straight down, `metres_per_pixel` on the table, with the
    /// simulator's axis convention (see [`Calibration::simulated`]).
    pub fn top_down(
        width: u32,
        height: u32,
        metres_per_pixel: f64,
    ) -> Result<Self, PerceptionError> {
        if !(metres_per_pixel.is_finite() && metres_per_pixel > 0.0) {
            return Err(PerceptionError::InvalidCalibration(format!(
                "metres per pixel {metres_per_pixel} is not a positive number"
            )));
        }
        Self::from_homography(
            width,
            height,
            top_down_homography(width, height, metres_per_pixel),
        )
    }

    /// A general calibration. `homography` maps `(x - pose.x, y - pose.y, 1)` (metres) to
    /// homogeneous pixel coordinates; its overall scale and sign do not matter.
    pub fn from_homography(
        width: u32,
        height: u32,
        homography: [[f64; 3]; 3],
    ) -> Result<Self, PerceptionError> {
        let invalid = |why: String| Err(PerceptionError::InvalidCalibration(why));
        if width == 0 || height == 0 || width > Self::MAX_SIDE || height > Self::MAX_SIDE {
            return invalid(format!(
                "image size {width} x {height} is not within 1..={} pixels a side",
                Self::MAX_SIDE
            ));
        }
        if !homography.iter().flatten().all(|v| v.is_finite()) {
            return invalid("the homography has a non-finite entry".into());
        }
        let h = homography;
        let det = h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1])
            - h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0])
            + h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
        let scale = h.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale == 0.0 || (det / scale.powi(3)).abs() < 1e-12 {
            return invalid("the homography is singular".into());
        }
        // The pose point itself must be in front of the camera (w > 0 after normalising the
        // sign), otherwise "is this point in the image" is meaningless.
        if h[2][2] == 0.0 {
            return invalid("the point under the camera maps to infinity".into());
        }
        let sign = h[2][2].signum() / scale;
        let homography = h.map(|row| row.map(|v| v * sign));
        Ok(Self {
            width,
            height,
            homography,
            appearance: Appearance::default(),
        })
    }

    /// The same geometry with other reference colours.
    pub fn with_appearance(self, appearance: Appearance) -> Self {
        Self { appearance, ..self }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn homography(&self) -> [[f64; 3]; 3] {
        self.homography
    }

    pub fn appearance(&self) -> &Appearance {
        &self.appearance
    }

    /// Continuous image coordinates of table point `(x, y)` seen from `pose`, or `None`
    /// when it is outside the image (or behind the camera, or not a number).
    pub fn project(&self, pose: CameraPose, x: f64, y: f64) -> Option<(f32, f32)> {
        let (u, v) = self.around(pose, x, y).uv(0.0, 0.0)?;
        // Rounding to f32 must not push a point just inside the far edge onto it.
        let below = |n: u32| f32::from_bits((n as f32).to_bits() - 1);
        Some((
            (u as f32).min(below(self.width)),
            (v as f32).min(below(self.height)),
        ))
    }

    /// A projector for points near `(x, y)`: classification projects a few hundred
    /// offsets around each position, and this does the shared part of the work once.
    pub(crate) fn around(&self, pose: CameraPose, x: f64, y: f64) -> Around {
        let (bx, by) = (x - pose.x, y - pose.y);
        let h = &self.homography;
        Around {
            h: *h,
            base: [0, 1, 2].map(|i| h[i][0] * bx + h[i][1] * by + h[i][2]),
            width: f64::from(self.width),
            height: f64::from(self.height),
        }
    }
}

/// See [`Calibration::around`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Around {
    h: [[f64; 3]; 3],
    base: [f64; 3],
    width: f64,
    height: f64,
}

impl Around {
    /// Continuous image coordinates of the point offset by `(dx, dy)` metres, if it is in
    /// the image.
    pub(crate) fn uv(&self, dx: f64, dy: f64) -> Option<(f64, f64)> {
        let h = &self.h;
        let w = self.base[2] + h[2][0] * dx + h[2][1] * dy;
        // Behind the camera, at infinity, or not a number.
        if w.is_nan() || w <= 1e-12 {
            return None;
        }
        let u = (self.base[0] + h[0][0] * dx + h[0][1] * dy) / w;
        let v = (self.base[1] + h[1][0] * dx + h[1][1] * dy) / w;
        let inside = |t: f64, n: f64| (0.0..n).contains(&t);
        (inside(u, self.width) && inside(v, self.height)).then_some((u, v))
    }

    /// The pixel `(column, row)` containing the point offset by `(dx, dy)` metres, if any.
    pub(crate) fn pixel(&self, dx: f64, dy: f64) -> Option<(usize, usize)> {
        let (u, v) = self.uv(dx, dy)?;
        // In range, so the casts cannot saturate; min() guards rounding at the far edge.
        Some((
            (u as usize).min(self.width as usize - 1),
            (v as usize).min(self.height as usize - 1),
        ))
    }
}

impl Default for Calibration {
    fn default() -> Self {
        Self::simulated()
    }
}

fn top_down_homography(width: u32, height: u32, mpp: f64) -> [[f64; 3]; 3] {
    [
        [1.0 / mpp, 0.0, f64::from(width) / 2.0],
        [0.0, -1.0 / mpp, f64::from(height) / 2.0],
        [0.0, 0.0, 1.0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simulated_camera_convention() {
        let cal = Calibration::simulated();
        let pose = CameraPose::new(0.5, -0.1);
        let (u, v) = cal.project(pose, 0.5, -0.1).expect("centre is visible");
        assert_eq!((u, v), (160.0, 120.0));
        let (u, v) = cal.project(pose, 0.55, -0.08).expect("visible");
        assert!((u - 210.0).abs() < 1e-3 && (v - 100.0).abs() < 1e-3);
        assert_eq!(cal.project(pose, 0.5 + 0.161, -0.1), None);
        assert_eq!(cal.project(pose, 0.5, -0.1 + 0.121), None);
        assert_eq!(cal.project(pose, f64::NAN, 0.0), None);
    }

    #[test]
    fn top_down_matches_simulated_and_scale_sign_do_not_matter() {
        let a = Calibration::simulated();
        let b = Calibration::top_down(320, 240, 0.001).expect("valid");
        let mut h = top_down_homography(320, 240, 0.001);
        for row in &mut h {
            for v in row {
                *v *= -3.0;
            }
        }
        let c = Calibration::from_homography(320, 240, h).expect("valid");
        let pose = CameraPose::new(1.0, 2.0);
        for (x, y) in [(1.0, 2.0), (1.1, 1.95), (0.85, 2.1)] {
            let pa = a.project(pose, x, y);
            assert_eq!(pa, b.project(pose, x, y));
            let (pa, pc) = (
                pa.expect("visible"),
                c.project(pose, x, y).expect("visible"),
            );
            assert!((pa.0 - pc.0).abs() < 1e-3 && (pa.1 - pc.1).abs() < 1e-3);
        }
    }

    #[test]
    fn rejects_unusable_calibrations() {
        assert!(Calibration::top_down(0, 240, 0.001).is_err());
        assert!(Calibration::top_down(320, 240, 0.0).is_err());
        assert!(Calibration::top_down(320, 240, f64::NAN).is_err());
        assert!(Calibration::from_homography(320, 240, [[0.0; 3]; 3]).is_err());
        assert!(
            Calibration::from_homography(
                320,
                240,
                [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]
            )
            .is_err()
        );
        assert!(
            Calibration::from_homography(
                320,
                240,
                [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
            )
            .is_err()
        );
    }
}
