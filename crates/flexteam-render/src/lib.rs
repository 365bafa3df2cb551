//! flexteam-render: the simulated eye-in-hand camera, rendering what a camera looking straight down at the table sees.
//!
//! The simulator describes what lies under the camera as a plain [`Scene`] (square top
//! faces, stamps, hands) and gets back an [`RgbImage`], the only thing the perception
//! agent is shown. This crate knows nothing about task models or the world state.
//!
//! # Camera convention (the one place it is defined)
//!
//! [`CameraPose`] is the point on the table (metres, table frame) under the image centre.
//! The image x axis (columns, left to right) is table +x, the image y axis (rows, top to
//! bottom) is table -y; one pixel is [`CameraModel::metres_per_pixel`] on a side. Pixel
//! `(c, r)` covers continuous image coordinates `[c, c+1) x [r, r+1)`, so the table point
//! `(x, y)` lies at
//!
//! ```text
//! u = (x - pose.x) / metres_per_pixel + width / 2
//! v = (pose.y - y) / metres_per_pixel + height / 2
//! ```
//!
//! and a shape covers the pixels whose centres `(c + 0.5, r + 0.5)` it contains.
//! The defaults ([`CameraModel::simulated`]) are the spec's: 320 x 240 pixels over
//! 0.32 m x 0.24 m. flexteam-perception's `Calibration::top_down` is the same mapping.
//!
//! # Image model
//!
//! `pixel = clamp(gain(x, y) * clamp(albedo + noise))`, where the albedo is the table grey
//! ([`TABLE_RGB`]), a face's colour, a stamp ([`STAMP_RGB`]) or a hand ([`SKIN_RGB`]);
//! the noise is Gaussian with [`RenderOptions::noise_sigma`] grey levels, independent per
//! pixel and channel; and `gain = brightness * (1 + gx * (x - pose.x) + gy * (y - pose.y))`
//! models an exposure change and uneven lighting. The gain scales the noise too, as a
//! camera's gain does.
//!
//! # Speed
//!
//! The simulator renders one image per sensor operation, tens of thousands per benchmark,
//! so no RNG runs per pixel: the noise comes from a precomputed field (see `noise.rs`)
//! and shapes are drawn only over their own rows and spans.

mod error;
mod noise;

pub use error::RenderError;
pub use image::RgbImage;

use image::ImageEncoder;

/// The empty table's colour under nominal lighting: a neutral mid grey, dark enough that
/// white parts stand out and light enough that a dark stamp does.
pub const TABLE_RGB: [u8; 3] = [120, 122, 125];
/// A hand's colour: a light skin tone.
pub const SKIN_RGB: [u8; 3] = [214, 164, 132];
/// A stamp's colour: nearly black ink.
pub const STAMP_RGB: [u8; 3] = [38, 34, 40];
/// Radius of the disc a hand is drawn as, metres.
pub const HAND_RADIUS_M: f64 = 0.05;
/// A stamp's diameter as a fraction of the edge of the face it is on.
pub const STAMP_DIAMETER_RATIO: f64 = 0.4;

/// The point on the table (metres, table frame) under the image centre.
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

/// The simulated camera's intrinsics: image size and scale on the table plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraModel {
    width: u32,
    height: u32,
    metres_per_pixel: f64,
}

impl CameraModel {
    /// Largest accepted image side; a guard against allocating gigabytes by mistake.
    pub const MAX_SIDE: u32 = 8192;

    pub fn new(width: u32, height: u32, metres_per_pixel: f64) -> Result<Self, RenderError> {
        if width == 0 || height == 0 || width > Self::MAX_SIDE || height > Self::MAX_SIDE {
            return Err(RenderError::InvalidCamera(format!(
                "image size {width} x {height} is not within 1..={} pixels a side",
                Self::MAX_SIDE
            )));
        }
        if !(metres_per_pixel.is_finite() && metres_per_pixel > 0.0) {
            return Err(RenderError::InvalidCamera(format!(
                "metres per pixel {metres_per_pixel} is not a positive number"
            )));
        }
        Ok(Self {
            width,
            height,
            metres_per_pixel,
        })
    }

    /// The spec's camera: 320 x 240 pixels, 1 mm a pixel.
    pub const fn simulated() -> Self {
        Self {
            width: 320,
            height: 240,
            metres_per_pixel: 0.001,
        }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    pub fn metres_per_pixel(&self) -> f64 {
        self.metres_per_pixel
    }

    /// Continuous image coordinates `(u, v)` of table point `(x, y)`; see the crate docs.
    pub fn to_pixel(&self, pose: CameraPose, x: f64, y: f64) -> (f64, f64) {
        (
            (x - pose.x) / self.metres_per_pixel + f64::from(self.width) / 2.0,
            (pose.y - y) / self.metres_per_pixel + f64::from(self.height) / 2.0,
        )
    }

    /// The table point at continuous image coordinates `(u, v)`: the inverse of [`Self::to_pixel`].
    pub fn to_table(&self, pose: CameraPose, u: f64, v: f64) -> (f64, f64) {
        (
            pose.x + (u - f64::from(self.width) / 2.0) * self.metres_per_pixel,
            pose.y - (v - f64::from(self.height) / 2.0) * self.metres_per_pixel,
        )
    }
}

impl Default for CameraModel {
    fn default() -> Self {
        Self::simulated()
    }
}

/// The top face of an object (the top one of a stack), as the camera sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopFace {
    /// Centre, metres, table frame.
    pub x: f64,
    pub y: f64,
    /// Edge of the axis-aligned square face, metres.
    pub size: f64,
    pub rgb: [u8; 3],
    /// Draws a [`STAMP_RGB`] disc of [`STAMP_DIAMETER_RATIO`] times the edge in the middle.
    pub stamped: bool,
}

/// A human hand over the table, drawn as a [`SKIN_RGB`] disc of [`HAND_RADIUS_M`] that hides
/// everything under it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hand {
    pub x: f64,
    pub y: f64,
}

/// What lies under the camera. Faces are drawn in order (a later face covers an earlier
/// one, as a lid on a bottle does), then the hands over everything. Faces and hands with
/// non-finite coordinates or sizes are not drawn: they cannot be anywhere.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    pub items: Vec<TopFace>,
    pub hands: Vec<Hand>,
}

/// Noise and lighting of one capture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Standard deviation of the per-pixel, per-channel noise, grey levels, `0..=100`.
    pub noise_sigma: f32,
    /// Global gain (exposure), `0..=10`; 1 is nominal.
    pub brightness: f32,
    /// Relative gain change per metre along table +x and +y from the image centre,
    /// each within `-100..=100`; e.g. `[1.0, 0.0]` is +-16 % across the 0.32 m image.
    pub gradient: [f32; 2],
    /// Chooses the noise pattern. Give every capture of a run its own seed.
    pub seed: u64,
}

impl Default for RenderOptions {
    /// A little sensor noise (sigma 3), nominal lighting, seed 0.
    fn default() -> Self {
        Self {
            noise_sigma: 3.0,
            brightness: 1.0,
            gradient: [0.0, 0.0],
            seed: 0,
        }
    }
}

impl RenderOptions {
    /// No noise, nominal lighting: every pixel is exactly its albedo.
    pub fn clean() -> Self {
        Self {
            noise_sigma: 0.0,
            ..Self::default()
        }
    }

    pub fn with_seed(self, seed: u64) -> Self {
        Self { seed, ..self }
    }

    pub fn validate(&self) -> Result<(), RenderError> {
        let in_range = |v: f32, lo: f32, hi: f32| v.is_finite() && (lo..=hi).contains(&v);
        if !in_range(self.noise_sigma, 0.0, 100.0) {
            return Err(RenderError::InvalidOptions(format!(
                "noise_sigma {} is not within 0..=100",
                self.noise_sigma
            )));
        }
        if !in_range(self.brightness, 0.0, 10.0) {
            return Err(RenderError::InvalidOptions(format!(
                "brightness {} is not within 0..=10",
                self.brightness
            )));
        }
        if !self.gradient.iter().all(|&g| in_range(g, -100.0, 100.0)) {
            return Err(RenderError::InvalidOptions(format!(
                "gradient {:?} is not within -100..=100 per metre",
                self.gradient
            )));
        }
        Ok(())
    }

    fn lighting_is_nominal(&self) -> bool {
        self.brightness == 1.0 && self.gradient == [0.0, 0.0]
    }
}

/// Renders the image the camera at `pose` takes of `scene`.
pub fn render(
    scene: &Scene,
    pose: CameraPose,
    camera: &CameraModel,
    options: &RenderOptions,
) -> Result<RgbImage, RenderError> {
    validate(pose, options)?;
    let field = noise::field(options.noise_sigma);
    let offset = noise::window(options.seed);
    let (w, h) = (camera.width as usize, camera.height as usize);
    // Built by appending the noisy table row by row: a zeroed buffer would cost as much
    // again as the copy itself.
    let mut buf = Vec::with_capacity(w * h * 3);
    for r in 0..h {
        noise::segments(offset, r, 0, w, |_, idx, len| {
            buf.extend_from_slice(&field.table[idx * 3..(idx + len) * 3]);
        });
    }
    let mut image = RgbImage::from_raw(camera.width, camera.height, buf).ok_or_else(|| {
        RenderError::InvalidCamera("image buffer does not match the camera size".into())
    })?;
    draw(scene, pose, camera, options, &field, offset, &mut image);
    Ok(image)
}

/// [`render`] into an existing buffer (resized if its size differs), saving the allocation
/// when the caller renders many images in a row.
pub fn render_into(
    scene: &Scene,
    pose: CameraPose,
    camera: &CameraModel,
    options: &RenderOptions,
    image: &mut RgbImage,
) -> Result<(), RenderError> {
    validate(pose, options)?;
    if image.dimensions() != (camera.width, camera.height) {
        *image = RgbImage::new(camera.width, camera.height);
    }
    let field = noise::field(options.noise_sigma);
    let offset = noise::window(options.seed);
    let (w, h) = (camera.width as usize, camera.height as usize);
    let raw: &mut [u8] = image;
    for (r, row) in raw.chunks_exact_mut(w * 3).take(h).enumerate() {
        noise::segments(offset, r, 0, w, |c, idx, len| {
            row[c * 3..(c + len) * 3].copy_from_slice(&field.table[idx * 3..(idx + len) * 3]);
        });
    }
    draw(scene, pose, camera, options, &field, offset, image);
    Ok(())
}

fn validate(pose: CameraPose, options: &RenderOptions) -> Result<(), RenderError> {
    options.validate()?;
    if !(pose.x.is_finite() && pose.y.is_finite()) {
        return Err(RenderError::InvalidPose {
            x: pose.x,
            y: pose.y,
        });
    }
    Ok(())
}

/// Draws the faces, stamps and hands over the noisy table already in `image`, then the
/// lighting.
fn draw(
    scene: &Scene,
    pose: CameraPose,
    camera: &CameraModel,
    options: &RenderOptions,
    field: &noise::Field,
    offset: (usize, usize),
    image: &mut RgbImage,
) {
    let mut canvas = Canvas {
        buf: image,
        width: camera.width as usize,
        height: camera.height as usize,
        field,
        offset,
    };
    let mpp = camera.metres_per_pixel;
    for face in &scene.items {
        if !(face.x.is_finite() && face.y.is_finite() && face.size.is_finite()) {
            continue;
        }
        let half = face.size / 2.0;
        let (u0, v0) = camera.to_pixel(pose, face.x - half, face.y + half);
        let (u1, v1) = camera.to_pixel(pose, face.x + half, face.y - half);
        canvas.square(u0, v0, u1, v1, face.rgb);
        if face.stamped {
            let (u, v) = camera.to_pixel(pose, face.x, face.y);
            canvas.disc(
                u,
                v,
                face.size * STAMP_DIAMETER_RATIO / 2.0 / mpp,
                STAMP_RGB,
            );
        }
    }
    for hand in &scene.hands {
        if !(hand.x.is_finite() && hand.y.is_finite()) {
            continue;
        }
        let (u, v) = camera.to_pixel(pose, hand.x, hand.y);
        canvas.disc(u, v, HAND_RADIUS_M / mpp, SKIN_RGB);
    }
    if !options.lighting_is_nominal() {
        canvas.lighting(options, mpp);
    }
}

/// Encodes an image as PNG (for `--images DIR`; writing the file is the caller's business).
pub fn encode_png(image: &RgbImage) -> Result<Vec<u8>, RenderError> {
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgb8,
        )
        .map_err(|e| RenderError::Png(e.to_string()))?;
    Ok(out)
}

/// Bytes of a pre-repeated colour run: long enough that the loop overhead vanishes (a
/// span is cut into runs), short enough to build cheaply for every shape; a multiple of 3
/// so that every run starts on a red byte.
const SHADE_LEN: usize = 3 * 64;

/// A colour's difference from the table, repeated pixel after pixel: the source of the
/// vectorised span fill (see `noise::Field`).
struct Shade {
    delta: [i16; SHADE_LEN],
}

impl Shade {
    fn new(rgb: [u8; 3]) -> Self {
        let pixel = [0, 1, 2].map(|k| i16::from(rgb[k]) - i16::from(TABLE_RGB[k]));
        let mut delta = [0i16; SHADE_LEN];
        for d in delta.chunks_exact_mut(3) {
            d.copy_from_slice(&pixel);
        }
        Self { delta }
    }
}

struct Canvas<'a> {
    buf: &'a mut [u8],
    width: usize,
    height: usize,
    field: &'a noise::Field,
    offset: (usize, usize),
}

/// Pixels whose centres lie in `[a, b)` along an axis of `n` pixels, as a clamped range.
fn centres_in(a: f64, b: f64, n: usize) -> (usize, usize) {
    // f64::max/min swallow NaN and `as` saturates, so no input can index out of bounds.
    let lo = (a - 0.5).ceil().max(0.0).min(n as f64) as usize;
    let hi = (b - 0.5).ceil().max(0.0).min(n as f64) as usize;
    (lo, hi.max(lo))
}

impl Canvas<'_> {
    fn row(&mut self, r: usize) -> &mut [u8] {
        let stride = self.width * 3;
        &mut self.buf[r * stride..(r + 1) * stride]
    }

    /// Fills columns `c0..c1` of row `r` with the shade's colour plus the row's noise.
    fn span(&mut self, r: usize, c0: usize, c1: usize, shade: &Shade) {
        let (field, offset) = (self.field, self.offset);
        let row = self.row(r);
        noise::segments(offset, r, c0, c1, |c, idx, len| {
            let dst = &mut row[c * 3..(c + len) * 3];
            let src = &field.table[idx * 3..(idx + len) * 3];
            // Flat byte loops against a pre-repeated colour vectorise; a per-pixel,
            // per-channel loop does not, and shapes cover a third of a typical image.
            for (d, t) in dst.chunks_mut(SHADE_LEN).zip(src.chunks(SHADE_LEN)) {
                // Equal lengths up front let the compiler drop the bounds checks.
                let n = d.len().min(t.len());
                let (d, t, delta) = (&mut d[..n], &t[..n], &shade.delta[..n]);
                for i in 0..n {
                    d[i] = (i16::from(t[i]) + delta[i]).clamp(0, 255) as u8;
                }
            }
        });
    }

    /// The axis-aligned rectangle from `(u0, v0)` (top left) to `(u1, v1)`.
    fn square(&mut self, u0: f64, v0: f64, u1: f64, v1: f64, rgb: [u8; 3]) {
        let (c0, c1) = centres_in(u0, u1, self.width);
        let (r0, r1) = centres_in(v0, v1, self.height);
        if c0 == c1 || r0 == r1 {
            return;
        }
        let shade = Shade::new(rgb);
        for r in r0..r1 {
            self.span(r, c0, c1, &shade);
        }
    }

    /// The disc of `radius` pixels around `(u, v)`, row by row so that no pixel outside
    /// it is even looked at.
    fn disc(&mut self, u: f64, v: f64, radius: f64, rgb: [u8; 3]) {
        if !(radius.is_finite() && radius > 0.0) {
            return;
        }
        let (r0, r1) = centres_in(v - radius, v + radius, self.height);
        if r0 == r1 {
            return;
        }
        let shade = Shade::new(rgb);
        for r in r0..r1 {
            let dy = r as f64 + 0.5 - v;
            let half = (radius * radius - dy * dy).max(0.0).sqrt();
            let (c0, c1) = centres_in(u - half, u + half, self.width);
            if c0 < c1 {
                self.span(r, c0, c1, &shade);
            }
        }
    }

    fn lighting(&mut self, options: &RenderOptions, mpp: f64) {
        let (w, h) = (self.width, self.height);
        let b = f64::from(options.brightness);
        let [gx, gy] = options.gradient.map(f64::from);
        // gain = row term + column term, in integer 1/256 steps so that no float-to-int
        // conversion (which does not vectorise) runs per byte; the column term is stored
        // once per byte of a row (the channels of a pixel share it) to keep loops flat.
        // Bounded so that a row term plus a column term cannot overflow an i32.
        let fixed = |g: f64| (g * 256.0).round().clamp(-1e9, 1e9) as i32;
        let mut column = Vec::with_capacity(w * 3);
        for c in 0..w {
            let dx = (c as f64 + 0.5 - w as f64 / 2.0) * mpp;
            column.extend([fixed(b * gx * dx); 3]);
        }
        let mut gains = vec![0u16; w * 3];
        let mut gains_row = None;
        for r in 0..h {
            let dy = (h as f64 / 2.0 - r as f64 - 0.5) * mpp;
            let row_term = fixed(b * (1.0 + gy * dy));
            // Without a gradient along y every row has the same gains: compute them once.
            if gy != 0.0 || gains_row.is_none() {
                for (g, &col) in gains.iter_mut().zip(&column) {
                    *g = (row_term + col).clamp(0, 65_535) as u16;
                }
                gains_row = Some(r);
            }
            let row = self.row(r);
            for (v, &g) in row.iter_mut().zip(&gains) {
                *v = ((u32::from(*v) * u32::from(g) + 128) >> 8).min(255) as u8;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centres_in_takes_pixels_whose_centre_is_inside() {
        assert_eq!(centres_in(10.0, 12.0, 100), (10, 12));
        assert_eq!(centres_in(10.6, 12.4, 100), (11, 12));
        assert_eq!(centres_in(-5.0, 3.0, 100), (0, 3));
        assert_eq!(centres_in(95.0, 300.0, 100), (95, 100));
        assert_eq!(centres_in(f64::NAN, f64::INFINITY, 100), (0, 100));
        assert_eq!(centres_in(50.0, 10.0, 100), (50, 50));
    }

    #[test]
    fn to_table_inverts_to_pixel() {
        let cam = CameraModel::simulated();
        let pose = CameraPose::new(0.3, -0.2);
        let (u, v) = cam.to_pixel(pose, 0.35, -0.17);
        let (x, y) = cam.to_table(pose, u, v);
        assert!((x - 0.35).abs() < 1e-12 && (y + 0.17).abs() < 1e-12);
        // +x is to the right, +y is up (smaller rows).
        assert!(u > 160.0 && v < 120.0);
    }
}
