//! The object types perception can tell apart, with their colours converted to CIELAB once, and the sampling pattern their sizes imply.

use crate::colour::{Lab, delta_e, parse_hex_colour, srgb_to_lab};
use crate::{Appearance, PerceptionError};

/// An object type as the task model defines it: id, top-face colour, top-face edge.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectType {
    pub id: String,
    pub rgb: [u8; 3],
    /// Edge of the square top face, metres.
    pub size: f64,
}

impl ObjectType {
    pub fn new(id: impl Into<String>, rgb: [u8; 3], size: f64) -> Self {
        Self {
            id: id.into(),
            rgb,
            size,
        }
    }

    /// From the task model's `color="#rrggbb"`.
    pub fn from_hex(
        id: impl Into<String>,
        colour: &str,
        size: f64,
    ) -> Result<Self, PerceptionError> {
        Ok(Self::new(id, parse_hex_colour(colour)?, size))
    }
}

#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub(crate) ty: ObjectType,
    pub(crate) lab: Lab,
}

/// Offsets (metres, relative to the position) of the pixels perception samples.
#[derive(Debug, Clone)]
pub(crate) struct Pattern {
    /// Where the face colour is read: inside the smallest face, outside the largest stamp.
    pub(crate) colour: Vec<(f64, f64)>,
    /// Whether `colour` avoids every possible stamp; if not, dark votes there are ignored.
    pub(crate) colour_avoids_stamp: bool,
    /// Where a stamp is looked for: inside the smallest possible stamp disc.
    pub(crate) stamp: Vec<(f64, f64)>,
    /// Where the table is measured for the lighting estimate: rings just outside the
    /// largest face, even if it were rotated.
    pub(crate) ring: Vec<(f64, f64)>,
}

/// Face edge assumed for an empty palette, metres (a typical small part).
const DEFAULT_SIZE: f64 = 0.05;
/// Half-width of the colour patch as a fraction of the smallest edge: 0.38 leaves 12 % of
/// the edge (6 mm on a 5 cm face) on each side for placement error and blurred edges.
const COLOUR_HALF: f64 = 0.38;
/// Stamp discs are 0.2 edges in radius; the colour patch keeps 10 % further out.
const STAMP_EXCLUSION_RADIUS: f64 = 0.22;
/// The stamp patch's half-width as a fraction of the smallest edge: its corners (0.113
/// edges out) stay inside the smallest possible stamp (0.2 edges).
const STAMP_HALF: f64 = 0.08;
/// Fewest colour samples that still give a robust vote; with fewer outside the stamp
/// exclusion (very different sizes in one palette), the whole patch is sampled.
const MIN_COLOUR_SAMPLES: usize = 24;
/// Colour grid side: 7 x 7 = 49 samples, 36 of them outside the stamp exclusion for
/// the paper's sizes. Each sample is a 3 x 3 pixel median, so this is plenty for a clear
/// vote at noise sigma 30, and few enough to keep a position's classification at a few
/// microseconds.
const COLOUR_GRID: usize = 7;
/// Stamp grid side: 4 x 4 samples, each a 3 x 3 pixel median, cover the stamp patch;
/// 16 votes let the 75 % rule tolerate a few noisy ones.
const STAMP_GRID: usize = 4;

/// Samples on each of the two table rings: 48 in all give a lighting estimate within
/// about 4 % at noise sigma 30, and cost little (no colour conversion).
const RING_SAMPLES: usize = 24;

fn grid(half: f64, n: usize) -> impl Iterator<Item = (f64, f64)> {
    let step = 2.0 * half / (n - 1) as f64;
    (0..n)
        .flat_map(move |j| (0..n).map(move |i| (-half + i as f64 * step, -half + j as f64 * step)))
}

impl Pattern {
    fn new(min: f64, max: f64) -> Self {
        let colour_half = COLOUR_HALF * min;
        let exclusion = STAMP_EXCLUSION_RADIUS * max;
        let all: Vec<_> = grid(colour_half, COLOUR_GRID).collect();
        let outside: Vec<_> = all
            .iter()
            .copied()
            .filter(|(x, y)| x.hypot(*y) > exclusion)
            .collect();
        let (colour, colour_avoids_stamp) = if outside.len() >= MIN_COLOUR_SAMPLES {
            (outside, true)
        } else {
            (all, false)
        };
        let stamp = grid(STAMP_HALF * min, STAMP_GRID).collect();
        // 0.72 edges clears the corners of a face rotated by any angle (0.707 edges), plus
        // a margin of 5 mm; a second ring 6 mm further out doubles the sample count.
        let mut ring = Vec::with_capacity(2 * RING_SAMPLES);
        for k in 0..2 {
            let radius = 0.72 * max + 0.005 + 0.006 * f64::from(k);
            for i in 0..RING_SAMPLES {
                let a =
                    (i as f64 + 0.5 * f64::from(k)) * std::f64::consts::TAU / RING_SAMPLES as f64;
                ring.push((radius * a.cos(), radius * a.sin()));
            }
        }
        Self {
            colour,
            colour_avoids_stamp,
            stamp,
            ring,
        }
    }
}

/// The object types of a task, ready for classification.
#[derive(Debug, Clone)]
pub struct Palette {
    pub(crate) entries: Vec<Entry>,
    pub(crate) pattern: Pattern,
    min_size: f64,
    max_size: f64,
}

/// Two references perception may confuse, from [`Palette::confusions`].
#[derive(Debug, Clone, PartialEq)]
pub struct Confusion {
    /// A type id, or `"table"`, `"skin"`, `"stamp"`.
    pub a: String,
    pub b: String,
    /// Their colour difference ([`crate::delta_e`]).
    pub delta_e: f32,
}

impl Palette {
    pub fn new(types: impl IntoIterator<Item = ObjectType>) -> Result<Self, PerceptionError> {
        let mut entries: Vec<Entry> = Vec::new();
        for ty in types {
            if !(ty.size.is_finite() && ty.size > 0.0 && ty.size <= 1.0) {
                return Err(PerceptionError::InvalidSize {
                    type_id: ty.id,
                    size: ty.size,
                });
            }
            if entries.iter().any(|e| e.ty.id == ty.id) {
                return Err(PerceptionError::DuplicateType(ty.id));
            }
            let lab = srgb_to_lab(ty.rgb);
            entries.push(Entry { ty, lab });
        }
        let sizes = entries.iter().map(|e| e.ty.size);
        let (min_size, max_size) = if entries.is_empty() {
            (DEFAULT_SIZE, DEFAULT_SIZE)
        } else {
            (
                sizes.clone().fold(f64::INFINITY, f64::min),
                sizes.fold(0.0, f64::max),
            )
        };
        Ok(Self {
            entries,
            pattern: Pattern::new(min_size, max_size),
            min_size,
            max_size,
        })
    }

    pub fn types(&self) -> impl ExactSizeIterator<Item = &ObjectType> {
        self.entries.iter().map(|e| &e.ty)
    }

    pub fn get(&self, id: &str) -> Option<&ObjectType> {
        self.types().find(|t| t.id == id)
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Smallest face edge, metres (0.05 for an empty palette).
    pub fn min_size(&self) -> f64 {
        self.min_size
    }

    /// Largest face edge, metres (0.05 for an empty palette).
    pub fn max_size(&self) -> f64 {
        self.max_size
    }

    /// Radius around a position (metres) that a classification looks at: what must be in
    /// the image, and what a hand must stay out of, for the position to be judged.
    pub fn footprint_radius(&self) -> f64 {
        self.pattern
            .ring
            .iter()
            .chain(&self.pattern.colour)
            .fold(0.0, |m, (x, y)| m.max(x.hypot(*y)))
    }

    /// Pairs of an object type and another colour (a type, the table, skin or a stamp)
    /// closer than [`crate::MATCH_THRESHOLD`]: a face of that type may be taken for the
    /// other, so a task model should avoid them. (Table, skin and ink are far enough apart
    /// by construction and are not compared with each other.)
    pub fn confusions(&self, appearance: &Appearance) -> Vec<Confusion> {
        let mut refs: Vec<(String, Lab)> = vec![
            ("table".into(), srgb_to_lab(appearance.table)),
            ("stamp".into(), srgb_to_lab(appearance.stamp)),
        ];
        refs.extend(
            appearance
                .skin
                .iter()
                .map(|&s| ("skin".into(), srgb_to_lab(s))),
        );
        let fixed = refs.len();
        refs.extend(self.entries.iter().map(|e| (e.ty.id.clone(), e.lab)));
        let mut out = Vec::new();
        for (i, (a, la)) in refs.iter().enumerate() {
            // Start at the first type so that two fixed references are never compared.
            for (b, lb) in &refs[(i + 1).max(fixed)..] {
                let d = delta_e(*la, *lb);
                if d < crate::MATCH_THRESHOLD {
                    out.push(Confusion {
                        a: a.clone(),
                        b: b.clone(),
                        delta_e: d,
                    });
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Palette {
        Palette::new([
            ObjectType::from_hex("bottle", "#c83232", 0.06).expect("colour"),
            ObjectType::from_hex("lid", "#f0f0f0", 0.05).expect("colour"),
        ])
        .expect("valid palette")
    }

    #[test]
    fn rejects_bad_types() {
        assert!(matches!(
            Palette::new([ObjectType::new("a", [0; 3], 0.0)]),
            Err(PerceptionError::InvalidSize { .. })
        ));
        assert!(Palette::new([ObjectType::new("a", [0; 3], f64::NAN)]).is_err());
        assert!(matches!(
            Palette::new([
                ObjectType::new("a", [0; 3], 0.05),
                ObjectType::new("a", [9; 3], 0.05)
            ]),
            Err(PerceptionError::DuplicateType(_))
        ));
    }

    #[test]
    fn pattern_stays_inside_the_smallest_face_and_outside_the_largest_stamp() {
        let p = paper();
        assert!(p.pattern.colour_avoids_stamp);
        assert!(p.pattern.colour.len() >= MIN_COLOUR_SAMPLES);
        for (x, y) in &p.pattern.colour {
            assert!(x.abs() < 0.025 && y.abs() < 0.025);
            assert!(x.hypot(*y) > 0.2 * 0.06);
        }
        for (x, y) in &p.pattern.stamp {
            assert!(x.hypot(*y) < 0.2 * 0.05);
        }
        for (x, y) in &p.pattern.ring {
            assert!(x.hypot(*y) > 0.06 / std::f64::consts::SQRT_2);
        }
    }

    #[test]
    fn very_different_sizes_fall_back_to_the_whole_patch() {
        let p = Palette::new([
            ObjectType::new("small", [200, 0, 0], 0.02),
            ObjectType::new("big", [0, 0, 200], 0.2),
        ])
        .expect("valid");
        assert!(!p.pattern.colour_avoids_stamp);
        assert_eq!(p.pattern.colour.len(), COLOUR_GRID * COLOUR_GRID);
    }

    #[test]
    fn the_papers_palette_has_no_confusions_but_grey_parts_do() {
        assert_eq!(paper().confusions(&Appearance::default()), vec![]);
        let grey = Palette::new([ObjectType::new("grey", [130, 130, 130], 0.05)]).expect("valid");
        let c = grey.confusions(&Appearance::default());
        assert!(c.iter().any(|c| c.a == "table" && c.b == "grey"), "{c:?}");
    }
}
