//! Classification of task positions in one image: empty, which object type (stamped or not), or unknown.
//!
//! For each queried position:
//!
//! 1. **Lighting.** The table is sampled on two rings just outside the largest face. The
//!    per-channel median picks the table pixels (rejecting a neighbour's face or a hand),
//!    their mean brightness against the calibrated table colour's gives the gain.
//!    If the ring is mostly hidden, the same estimate over a sparse grid of the whole
//!    image is used instead, and failing that nominal lighting. Every reference colour
//!    (table, skin, stamp, types) is scaled by the gain and clipped the way a camera clips,
//!    so a white part stays white under a brightness change that saturates it.
//! 2. **Votes.** About 36 samples inside the smallest face but outside the largest stamp,
//!    and 16 inside the smallest stamp, each the median of 3 x 3 pixels, are converted to
//!    CIELAB and each is given to the nearest reference by [`crate::delta_e`] (lightness
//!    counting half), or to no one if even the nearest is further than 45 (for skin: 20,
//!    and at most 0.71 times the distance to the next colour).
//! 3. **Decision.** Skin in the patch (over 10 % of its samples) makes the position
//!    `Unknown`: a hand may hide what matters. Otherwise the face colour must win at least
//!    60 % of the colour votes, and the mean colour of its votes must be within
//!    [`MATCH_THRESHOLD`] of it; the table winning then means `Empty`, a type that type.
//!    The stamp patch says stamped (75 % ink) or not (75 % face colour; for `Empty`, 75 %
//!    table). Anything short of that is `Unknown`: perception would rather look again
//!    than mislead the robot.
//!
//! Only these few hundred pixels per position are read, never the whole image.

use image::RgbImage;

use crate::calibration::Around;
use crate::colour::{Lab, delta_e, delta_e_sq, srgb_to_lab};
use crate::palette::Palette;
use crate::{Calibration, CameraPose};

/// Largest colour difference ([`crate::delta_e`]) between the mean colour of the votes for
/// a colour and that colour (a type's or the table's): 20.
///
/// Telling types apart is the nearest-colour vote's job; this only asks "is the face really
/// that colour?". In the simulator it is 0 on clean images, and at noise sigma 30 with
/// 30 % lighting changes 1.8 at the median and 12.7 at worst (the votes are medians and
/// averaged, the lighting is measured). 20 leaves room for a real camera's colour response, and is below the distance
/// at which a colour is another colour: an orange part is 31 from the paper's red bottle, so
/// among red and white types it is `Unknown`, not a bottle.
pub const MATCH_THRESHOLD: f32 = 20.0;
/// A sample further than this from every reference votes for none: noise at sigma 30
/// moves a 3 x 3 median by up to about 20, a foreign colour is further.
const PIXEL_REJECT: f32 = 45.0;
/// A sample votes for skin only this close to a skin colour. A sample straddling the edge
/// of a stamp averages ink and face colour, and such a dark red lies between everything,
/// skin included (about 30 from it); real skin comes within about 15 even at noise
/// sigma 30.
const SKIN_ACCEPT: f32 = 20.0;
/// More skin than this (a fraction of the patch's samples) means a hand is over the
/// position. A hand is large: one that covers less than a tenth of the patch leaves the
/// rest, the stamp patch included, in view.
const MAX_SKIN_FRACTION: f32 = 0.1;
/// Fewest colour votes (ink aside) a decision is made on.
const MIN_CONSIDERED: u32 = 8;
/// The winning colour needs this share of the colour votes.
const MIN_WINNER_FRACTION: f32 = 0.6;
/// Ink share of the stamp patch that means stamped, and face share that means not. A
/// real stamp covers the whole patch, so anything between is a smudge, a partly hidden
/// stamp or something else, and is not guessed at.
const STAMP_DECISION_FRACTION: f32 = 0.75;
/// Fewest table pixels a lighting estimate is made from.
const MIN_TABLE_SAMPLES: usize = 12;
/// Sparse grid for the whole-image lighting estimate (columns x rows).
const GLOBAL_GRID: (u32, u32) = (24, 18);

/// A position to classify: its id (handed back untouched) and where it is on the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    pub position: String,
    /// Metres, table frame.
    pub x: f64,
    pub y: f64,
}

impl Query {
    pub fn new(position: impl Into<String>, x: f64, y: f64) -> Self {
        Self {
            position: position.into(),
            x,
            y,
        }
    }
}

/// What perception saw at a position.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Seen {
    /// The table.
    Empty,
    /// The top face of an object of this type.
    Object { type_id: String, stamped: bool },
    /// Occluded, outside the image, or unclear: look again.
    Unknown,
}

/// Why a position is [`Seen::Unknown`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum UnknownReason {
    /// The image does not have the calibration's size.
    WrongImageSize,
    /// The position (or part of its patch) is not in the image.
    OutOfImage,
    /// A hand covers part of the patch.
    Occluded,
    /// No colour won clearly, or the stamp patch is mixed.
    Unclear,
    /// The winning colour is further than [`MATCH_THRESHOLD`] from its type.
    NoMatch,
}

/// [`Seen`] with the evidence behind it, for logs and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    pub seen: Seen,
    /// Set exactly when `seen` is `Unknown`.
    pub unknown: Option<UnknownReason>,
    /// For the colour that won the vote (a type or the table): the distance of its votes'
    /// mean colour to it.
    pub delta_e: Option<f32>,
    /// The lighting gain used (measured brightness over calibrated), if the position was
    /// in the image.
    pub gain: Option<f32>,
}

impl Observation {
    /// Whether a hand covers the position ([`UnknownReason::Occluded`]): someone works
    /// there, which an unclear patch does not tell.
    pub fn hand(&self) -> bool {
        self.unknown == Some(UnknownReason::Occluded)
    }

    fn unknown(reason: UnknownReason, gain: Option<f32>) -> Self {
        Self {
            seen: Seen::Unknown,
            unknown: Some(reason),
            delta_e: None,
            gain,
        }
    }
}

/// Classifies every queried position in `image`, taken with the camera at `pose`. The
/// answers are in the order of `queries`. Never fails and never panics: what cannot be
/// judged is [`Seen::Unknown`].
pub fn classify(
    image: &RgbImage,
    pose: CameraPose,
    calibration: &Calibration,
    palette: &Palette,
    queries: &[Query],
) -> Vec<Seen> {
    classify_detailed(image, pose, calibration, palette, queries)
        .into_iter()
        .map(|o| o.seen)
        .collect()
}

/// [`classify`] with the evidence.
pub fn classify_detailed(
    image: &RgbImage,
    pose: CameraPose,
    calibration: &Calibration,
    palette: &Palette,
    queries: &[Query],
) -> Vec<Observation> {
    if image.dimensions() != (calibration.width(), calibration.height()) {
        return queries
            .iter()
            .map(|_| Observation::unknown(UnknownReason::WrongImageSize, None))
            .collect();
    }
    let mut ctx = Context {
        image,
        pose,
        calibration,
        palette,
        global_gain: None,
        buffers: Buffers::default(),
    };
    queries.iter().map(|q| ctx.position(q.x, q.y)).collect()
}

/// Whether a position at `(x, y)` is far enough inside the image seen from `pose` to be
/// classified: what a camera-pose planner needs to know.
pub fn can_classify(
    pose: CameraPose,
    calibration: &Calibration,
    palette: &Palette,
    x: f64,
    y: f64,
) -> bool {
    let p = &palette.pattern;
    let at = calibration.around(pose, x, y);
    p.colour
        .iter()
        .chain(&p.stamp)
        .all(|&(dx, dy)| at.pixel(dx, dy).is_some())
}

struct Context<'a> {
    image: &'a RgbImage,
    pose: CameraPose,
    calibration: &'a Calibration,
    palette: &'a Palette,
    /// Computed on first need: `Some(None)` means tried and failed.
    global_gain: Option<Option<f32>>,
    buffers: Buffers,
}

/// Scratch space reused from one position to the next.
#[derive(Default)]
struct Buffers {
    colour: Vec<[u8; 3]>,
    stamp: Vec<[u8; 3]>,
    ring: Vec<[u8; 3]>,
    refs: Refs,
}

/// Classes a sample can vote for; object types follow from `FIRST_TYPE` in palette
/// order, then "none". Every skin colour votes for `SKIN`.
const TABLE: usize = 0;
const SKIN: usize = 1;
const INK: usize = 2;
const FIRST_TYPE: usize = 3;

/// The reference colours of one position under its lighting, and the class of each.
#[derive(Default)]
struct Refs {
    labs: Vec<Lab>,
    class: Vec<usize>,
    /// Number of classes, "none" included.
    classes: usize,
}

/// Votes of one patch: a count per class plus one for "none", and the Lab sum of each
/// class's voters.
struct Votes {
    counts: Vec<u32>,
    lab_sums: Vec<[f32; 3]>,
    total: u32,
}

impl Votes {
    fn none(&self) -> usize {
        self.counts.len() - 1
    }
}

impl Context<'_> {
    /// Every sample of a patch into `out`, each the mean of the 3 x 3 pixels around it;
    /// false if any sample falls outside the image.
    fn patch(&self, at: &Around, offsets: &[(f64, f64)], out: &mut Vec<[u8; 3]>) -> bool {
        out.clear();
        for &(dx, dy) in offsets {
            match at.pixel(dx, dy).and_then(|p| self.block(p)) {
                Some(rgb) => out.push(rgb),
                None => return false,
            }
        }
        true
    }

    fn rgb(&self, (c, r): (usize, usize)) -> Option<[u8; 3]> {
        let i = (r * self.image.width() as usize + c) * 3;
        match self.image.as_raw().get(i..i + 3) {
            Some(&[a, b, c]) => Some([a, b, c]),
            _ => None,
        }
    }

    /// The per-channel median of the pixels in the 3 x 3 block around `(c, r)` that are in
    /// the image. It divides the sensor noise by 2.4 before any sample votes (at sigma 30,
    /// single pixels of a grey table turn skin-coloured often enough to fake a hand), and
    /// unlike a mean it never blends the two sides of an edge: a block across the rim of a
    /// stamp is ink or face, not a dark orange that looks like skin. A block is 3 mm at
    /// the simulator's scale, far smaller than a patch.
    fn block(&self, (c, r): (usize, usize)) -> Option<[u8; 3]> {
        let (w, h) = (self.image.width() as usize, self.image.height() as usize);
        let raw = self.image.as_raw();
        let mut channels = [[0u8; 9]; 3];
        if (1..w.saturating_sub(1)).contains(&c) && (1..h.saturating_sub(1)).contains(&r) {
            // Inside: three rows of nine bytes, no clipping.
            for (j, row) in (r - 1..=r + 1).enumerate() {
                let start = (row * w + c - 1) * 3;
                let bytes: &[u8; 9] = raw.get(start..start + 9)?.try_into().ok()?;
                for (k, channel) in channels.iter_mut().enumerate() {
                    for i in 0..3 {
                        channel[j * 3 + i] = bytes[i * 3 + k];
                    }
                }
            }
            return Some(channels.map(median9));
        }
        if c >= w || r >= h {
            return None;
        }
        // At the image border: the median of the pixels that exist.
        let (c0, c1) = (c.saturating_sub(1), (c + 2).min(w));
        let mut n = 0;
        for row in r.saturating_sub(1)..(r + 2).min(h) {
            let start = (row * w + c0) * 3;
            let Some(pixels) = raw.get(start..start + (c1 - c0) * 3) else {
                continue;
            };
            for p in pixels.chunks_exact(3) {
                for (channel, &v) in channels.iter_mut().zip(p) {
                    channel[n] = v;
                }
                n += 1;
            }
        }
        (n > 0).then(|| {
            channels.map(|mut channel| {
                let values = &mut channel[..n];
                values.sort_unstable();
                values[n / 2]
            })
        })
    }

    fn global_gain(&mut self) -> Option<f32> {
        if let Some(g) = self.global_gain {
            return g;
        }
        let (w, h) = self.image.dimensions();
        let (gw, gh) = GLOBAL_GRID;
        let mut samples = Vec::with_capacity((gw * gh) as usize);
        for j in 0..gh {
            for i in 0..gw {
                // Cell centres; u64 arithmetic cannot overflow for any image size.
                let c = ((2 * u64::from(i) + 1) * u64::from(w) / (2 * u64::from(gw))) as u32;
                let r = ((2 * u64::from(j) + 1) * u64::from(h) / (2 * u64::from(gh))) as u32;
                if let Some(p) = self.image.get_pixel_checked(c, r) {
                    samples.push(p.0);
                }
            }
        }
        let g = table_gain(&samples, self.calibration.appearance().table);
        self.global_gain = Some(g);
        g
    }

    fn position(&mut self, x: f64, y: f64) -> Observation {
        let pattern = &self.palette.pattern;
        let at = self.calibration.around(self.pose, x, y);
        let mut buffers = std::mem::take(&mut self.buffers);
        let inside = self.patch(&at, &pattern.colour, &mut buffers.colour)
            && self.patch(&at, &pattern.stamp, &mut buffers.stamp);
        let observation = if inside {
            buffers.ring.clear();
            buffers.ring.extend(
                pattern
                    .ring
                    .iter()
                    .filter_map(|&(dx, dy)| at.pixel(dx, dy).and_then(|p| self.rgb(p))),
            );
            let appearance = self.calibration.appearance();
            let gain = table_gain(&buffers.ring, appearance.table)
                .or_else(|| self.global_gain())
                .unwrap_or(1.0);
            let appearance = self.calibration.appearance();
            let refs = &mut buffers.refs;
            refs.labs.clear();
            refs.class.clear();
            let fixed = [(appearance.table, TABLE), (appearance.stamp, INK)];
            let skins = appearance.skin.iter().map(|&s| (s, SKIN));
            let types =
                (self.palette.entries.iter().enumerate()).map(|(i, e)| (e.ty.rgb, FIRST_TYPE + i));
            for (rgb, class) in fixed.into_iter().chain(skins).chain(types) {
                refs.labs.push(srgb_to_lab(lit(rgb, gain)));
                refs.class.push(class);
            }
            refs.classes = FIRST_TYPE + self.palette.len() + 1;
            let colour_votes = vote(&buffers.colour, refs);
            let stamp_votes = vote(&buffers.stamp, refs);
            decide(
                self.palette,
                &buffers.refs,
                &colour_votes,
                &stamp_votes,
                pattern.colour_avoids_stamp,
                gain,
            )
        } else {
            Observation::unknown(UnknownReason::OutOfImage, None)
        };
        self.buffers = buffers;
        observation
    }
}

/// Median of nine values by a fixed network of 19 compare-exchanges (Paeth's), several
/// times faster than sorting. Written out so that the values stay in registers.
fn median9(mut p: [u8; 9]) -> u8 {
    macro_rules! op {
        ($($i:literal $j:literal),*) => {$(
            let (a, b) = (p[$i], p[$j]);
            p[$i] = a.min(b);
            p[$j] = a.max(b);
        )*};
    }
    op!(1 2, 4 5, 7 8, 0 1, 3 4, 6 7, 1 2, 4 5, 7 8, 0 3, 5 8, 4 7, 3 6, 1 4, 2 5, 4 7, 4 2, 6 4, 4 2);
    p[4]
}

/// A reference colour as the camera records it under `gain`, clipped like a camera.
fn lit(rgb: [u8; 3], gain: f32) -> [u8; 3] {
    rgb.map(|v| (f32::from(v) * gain).round().clamp(0.0, 255.0) as u8)
}

fn vote(samples: &[[u8; 3]], refs: &Refs) -> Votes {
    let tables = crate::colour::tables();
    let none = refs.classes - 1;
    let mut votes = Votes {
        counts: vec![0; refs.classes],
        lab_sums: vec![[0.0; 3]; refs.classes],
        total: 0,
    };
    let reject = PIXEL_REJECT * PIXEL_REJECT;
    for &rgb in samples {
        let lab = tables.lab(rgb);
        let mut best = (none, reject);
        let mut second = reject;
        for (r, &class) in refs.labs.iter().zip(&refs.class) {
            let d = delta_e_sq(lab, *r);
            if d < best.1 {
                if best.0 != class {
                    second = best.1;
                }
                best = (class, d);
            } else if d < second && class != best.0 {
                second = d;
            }
        }
        // Skin must be unambiguous: close, and clearly closer than anything else. A dim,
        // noisy table sample can drift halfway to skin, and a few such votes would hide
        // the position for nothing.
        let skin_is_clear = best.1 <= SKIN_ACCEPT * SKIN_ACCEPT && best.1 <= 0.5 * second;
        if best.0 == SKIN && !skin_is_clear {
            best.0 = none;
        }
        votes.counts[best.0] += 1;
        for (sum, v) in votes.lab_sums[best.0].iter_mut().zip(lab) {
            *sum += v;
        }
        votes.total += 1;
    }
    votes
}

fn decide(
    palette: &Palette,
    refs: &Refs,
    colour: &Votes,
    stamp: &Votes,
    colour_avoids_stamp: bool,
    gain: f32,
) -> Observation {
    let unknown = |reason| Observation::unknown(reason, Some(gain));
    let all = (colour.total + stamp.total) as f32;
    if (colour.counts[SKIN] + stamp.counts[SKIN]) as f32 > MAX_SKIN_FRACTION * all {
        return unknown(UnknownReason::Occluded);
    }
    // Where the colour patch may overlap a stamp, ink is expected there and does not vote.
    let considered = if colour_avoids_stamp {
        colour.total
    } else {
        colour.total - colour.counts[INK]
    };
    // A large stamped face in a palette of very different sizes leaves only its corners
    // outside the ink: few votes, but enough for a clear majority.
    if considered < MIN_CONSIDERED.min(colour.total) || considered == 0 {
        return unknown(UnknownReason::Unclear);
    }
    let candidates = std::iter::once(TABLE)
        .chain(FIRST_TYPE..colour.none())
        .chain(std::iter::once(colour.none()));
    let winner = candidates.fold(TABLE, |best, i| {
        if colour.counts[i] > colour.counts[best] {
            i
        } else {
            best
        }
    });
    if winner == colour.none()
        || (colour.counts[winner] as f32) < MIN_WINNER_FRACTION * considered as f32
    {
        return unknown(UnknownReason::Unclear);
    }
    let stamp_share = |i: usize| stamp.counts[i] as f32 / stamp.total.max(1) as f32;
    // The mean colour of the winner's votes must match it closely: a colour of no type
    // may still be nearer to one reference than to the others (a cyan part is nearest
    // to the grey table), and must not be taken for it.
    let n = colour.counts[winner] as f32;
    let mean = colour.lab_sums[winner].map(|s| s / n);
    let Some(reference) =
        (refs.class.iter().position(|&c| c == winner)).and_then(|i| refs.labs.get(i).copied())
    else {
        return unknown(UnknownReason::Unclear);
    };
    let d = delta_e(mean, reference);
    if d > MATCH_THRESHOLD {
        return Observation {
            delta_e: Some(d),
            ..unknown(UnknownReason::NoMatch)
        };
    }
    if winner == TABLE {
        return if stamp_share(TABLE) >= STAMP_DECISION_FRACTION {
            Observation {
                seen: Seen::Empty,
                unknown: None,
                delta_e: Some(d),
                gain: Some(gain),
            }
        } else {
            unknown(UnknownReason::Unclear)
        };
    }
    let stamped = if stamp_share(INK) >= STAMP_DECISION_FRACTION {
        true
    } else if stamp_share(winner) >= STAMP_DECISION_FRACTION {
        false
    } else {
        return Observation {
            delta_e: Some(d),
            ..unknown(UnknownReason::Unclear)
        };
    };
    let Some(entry) = palette.entries.get(winner - FIRST_TYPE) else {
        return unknown(UnknownReason::Unclear);
    };
    Observation {
        seen: Seen::Object {
            type_id: entry.ty.id.clone(),
            stamped,
        },
        unknown: None,
        delta_e: Some(d),
        gain: Some(gain),
    }
}

/// Brightness gain of the table pixels among `samples` against the calibrated `table`
/// colour, or `None` if too few samples look like the table.
fn table_gain(samples: &[[u8; 3]], table: [u8; 3]) -> Option<f32> {
    if samples.len() < MIN_TABLE_SAMPLES {
        return None;
    }
    // Table pixels are the majority, so the per-channel medians are the table's colour;
    // pixels far from it in any channel (a neighbour's face, a hand, even a part as bright
    // as the table but of another hue) are dropped. The cut adapts to the noise: it is a
    // multiple of the median distance, which for table pixels is about one sigma.
    let mut channel: Vec<u8> = Vec::with_capacity(samples.len());
    let mut median = [0u8; 3];
    for (k, m) in median.iter_mut().enumerate() {
        channel.clear();
        channel.extend(samples.iter().map(|p| p[k]));
        let mid = channel.len() / 2;
        *m = *channel.select_nth_unstable(mid).1;
    }
    let distance = |p: &[u8; 3]| (0..3).map(|k| p[k].abs_diff(median[k])).max().unwrap_or(0);
    channel.clear();
    channel.extend(samples.iter().map(distance));
    let mid = channel.len() / 2;
    let spread = u32::from(*channel.select_nth_unstable(mid).1);
    let tolerance = (5 * spread / 2 + 6).min(255) as u8;
    let mut sum = [0u32; 3];
    let mut n = 0usize;
    for p in samples {
        if distance(p) <= tolerance {
            for k in 0..3 {
                sum[k] += u32::from(p[k]);
            }
            n += 1;
        }
    }
    if n < MIN_TABLE_SAMPLES.max(samples.len() * 2 / 5) {
        return None;
    }
    let mean = sum.map(|s| s as f32 / n as f32);
    // The estimate must still look like the table: a hand or a row of coloured parts can be
    // the majority of a ring, and would otherwise be taken for a strong colour cast.
    let chroma = |c: [f32; 3]| {
        let s = (c[0] + c[1] + c[2]).max(1.0);
        c.map(|v| v / s)
    };
    let (m, t) = (chroma(mean), chroma(table.map(f32::from)));
    if (0..3).any(|k| (m[k] - t[k]).abs() > 0.04) {
        return None;
    }
    // One gain for all channels: lighting changes brightness far more than colour, and
    // averaging the channels halves the estimate's noise. A camera's colour cast is
    // calibrated in `Appearance` instead.
    let reference = table.iter().map(|&v| f32::from(v)).sum::<f32>().max(1.0);
    Some(((mean[0] + mean[1] + mean[2]) / reference).clamp(0.2, 5.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_gain_measures_brightness_and_ignores_outliers() {
        let table = [120, 122, 125];
        let mut samples = vec![[96u8, 98, 100]; 40];
        samples.extend([[240u8, 240, 240]; 10]);
        samples.extend([[214u8, 164, 132]; 10]);
        let g = table_gain(&samples, table).expect("enough table");
        assert!((g - 0.8).abs() < 0.01, "{g}");
    }

    #[test]
    fn table_gain_refuses_a_ring_that_is_mostly_hand() {
        let mut samples = vec![[214u8, 164, 132]; 40];
        samples.extend([[120u8, 122, 125]; 10]);
        assert_eq!(table_gain(&samples, [120, 122, 125]), None);
        assert_eq!(table_gain(&[[120, 122, 125]; 5], [120, 122, 125]), None);
    }

    #[test]
    fn median9_is_the_median() {
        // Every arrangement of a few value patterns, plus a pseudo-random stream.
        let mut state = 0x1234_5678u32;
        for _ in 0..20_000 {
            let mut p = [0u8; 9];
            for v in &mut p {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                // Few distinct values make ties, where networks go wrong if they are wrong.
                *v = (state % 7) as u8 * 40;
            }
            let mut sorted = p;
            sorted.sort_unstable();
            assert_eq!(median9(p), sorted[4], "{p:?}");
        }
    }

    #[test]
    fn lit_clips_like_a_camera() {
        assert_eq!(lit([240, 240, 240], 1.3), [255, 255, 255]);
        assert_eq!(lit([200, 50, 50], 0.5), [100, 25, 25]);
    }
}
