//! Precomputed sensor-noise fields, so that rendering never calls an RNG per pixel.
//!
//! A field is a fixed pseudo-random pattern much larger than an image; an image copies a
//! window of it whose offset comes from the seed (wrapping around the edges, so any image
//! size works). Fields are built once per noise level and cached: the simulator uses one
//! or two levels, tests a handful.

use std::cell::RefCell;
use std::sync::{Arc, Mutex};

use crate::TABLE_RGB;

/// Field size in pixels: larger than the default 320 x 240 image, so that its noise never
/// repeats within an image, and small enough (370 KiB a level) to stay in a core's L2
/// cache, which roughly halves the time to copy an image out of it.
pub(crate) const FIELD_W: usize = 416;
pub(crate) const FIELD_H: usize = 304;

/// How many noise levels are kept; an evicted level is rebuilt (a few ms) when asked again.
const CACHE_LEVELS: usize = 8;

/// One noise level: the noisy empty table. The table pass is a plain copy of it; a shape
/// of colour `c` is drawn as `field + (c - TABLE_RGB)`, which is `c + noise` wherever the
/// noisy table did not clip (beyond 4 sigma at sigma 30), and one array half the size of
/// a separate noise array keeps the field in cache.
#[derive(Debug)]
pub(crate) struct Field {
    sigma_bits: u32,
    /// `TABLE_RGB + noise`, rounded and clamped to a byte.
    pub(crate) table: Vec<u8>,
}

/// SplitMix64: tiny, well mixed, and integer-only, so the field is the same on every
/// platform (a float Box-Muller would depend on the platform's libm).
pub(crate) fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// An approximately standard normal value for sample `i`: the Irwin-Hall sum of twelve
/// uniform 16-bit values has variance exactly 1 in units of 65536 and is close to Gaussian
/// within 3 sigma, which is all a camera-noise model needs.
fn unit_normal(i: u64) -> f32 {
    let mut sum: i64 = 0;
    for k in 0..3u64 {
        let word = splitmix64(i.wrapping_mul(3).wrapping_add(k) ^ 0x5EED_F1E1_D000_0000);
        for part in 0..4 {
            sum += i64::from((word >> (16 * part)) as u16);
        }
    }
    (sum - 12 * 32_768) as f32 / 65_536.0
}

impl Field {
    fn build(sigma: f32) -> Self {
        let n = FIELD_W * FIELD_H * 3;
        let mut table = Vec::with_capacity(n);
        for i in 0..n {
            let d = if sigma == 0.0 {
                0.0
            } else {
                (unit_normal(i as u64) * sigma).round()
            };
            let base = f32::from(TABLE_RGB[i % 3]);
            table.push((base + d).clamp(0.0, 255.0) as u8);
        }
        Self {
            sigma_bits: sigma.to_bits(),
            table,
        }
    }
}

static CACHE: Mutex<Vec<Arc<Field>>> = Mutex::new(Vec::new());

thread_local! {
    // The last level this thread used: the common case takes no lock at all, which matters
    // when the simulator renders on every core at once.
    static LAST: RefCell<Option<Arc<Field>>> = const { RefCell::new(None) };
}

/// The field for noise level `sigma` (grey levels, already validated as finite and >= 0).
pub(crate) fn field(sigma: f32) -> Arc<Field> {
    let bits = sigma.to_bits();
    if let Some(hit) = LAST.with(|last| {
        last.borrow()
            .as_ref()
            .filter(|f| f.sigma_bits == bits)
            .cloned()
    }) {
        return hit;
    }
    let found = {
        // A poisoned lock only means another thread panicked while holding it; the cache is
        // a list of immutable Arcs and cannot be left half-updated, so keep using it.
        let cache = CACHE
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        cache.iter().find(|f| f.sigma_bits == bits).cloned()
    };
    let field = found.unwrap_or_else(|| {
        // Built outside the lock: two threads may build the same level once, which is
        // cheaper than making every other level wait for it.
        let built = Arc::new(Field::build(sigma));
        let mut cache = CACHE
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(existing) = cache.iter().find(|f| f.sigma_bits == bits) {
            return existing.clone();
        }
        if cache.len() >= CACHE_LEVELS {
            cache.remove(0);
        }
        cache.push(built.clone());
        built
    });
    LAST.with(|last| *last.borrow_mut() = Some(field.clone()));
    field
}

/// The window offset (column, row) for a seed.
pub(crate) fn window(seed: u64) -> (usize, usize) {
    let h = splitmix64(seed ^ 0xC0FF_EE00_0000_0001);
    (
        (h % FIELD_W as u64) as usize,
        ((h >> 32) % FIELD_H as u64) as usize,
    )
}

/// Calls `f(image_column, field_index_px, len_px)` for the pieces of image columns
/// `c0..c1` of image row `r`, split where the window wraps around the field's edge.
pub(crate) fn segments(
    offset: (usize, usize),
    r: usize,
    c0: usize,
    c1: usize,
    mut f: impl FnMut(usize, usize, usize),
) {
    let row_base = ((offset.1 + r) % FIELD_H) * FIELD_W;
    let mut c = c0;
    while c < c1 {
        let fc = (offset.0 + c) % FIELD_W;
        let len = (c1 - c).min(FIELD_W - fc);
        f(c, row_base + fc, len);
        c += len;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_normal_has_unit_variance_and_zero_mean() {
        let n = 200_000u64;
        let (mut s, mut s2) = (0.0f64, 0.0f64);
        for i in 0..n {
            let v = f64::from(unit_normal(i));
            s += v;
            s2 += v * v;
        }
        let mean = s / n as f64;
        let var = s2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "variance {var}");
    }

    #[test]
    fn segments_cover_the_span_exactly_once_even_when_wrapping() {
        let mut covered = Vec::new();
        segments((FIELD_W - 5, FIELD_H - 1), 3, 0, 20, |c, idx, len| {
            covered.push((c, idx, len));
        });
        let total: usize = covered.iter().map(|s| s.2).sum();
        assert_eq!(total, 20);
        assert_eq!(covered[0].0, 0);
        assert_eq!(covered[0].2, 5);
        assert_eq!(covered[1].0, 5);
        // Row FIELD_H - 1 + 3 wraps to row 2; the second piece starts at field column 0.
        assert_eq!(covered[1].1, 2 * FIELD_W);
    }

    #[test]
    fn the_cache_returns_the_same_field_for_the_same_level() {
        let a = field(7.5);
        let b = field(7.5);
        assert!(Arc::ptr_eq(&a, &b));
        let c = field(0.0);
        assert!(c.table.chunks_exact(3).all(|p| p == TABLE_RGB));
    }
}
