//! Order statistics over seeds, and ratios between two strategies paired by seed.
//!
//! Ratios are the median over seeds of the per-seed ratio, not the ratio of the medians:
//! the seed fixes the humans' random durations, so the pair (strategy, paper) on one seed
//! compares two strategies in the same circumstances, and the median of those pairs says
//! how a strategy does against the reference in a typical situation. The ratio of medians
//! can compare a lucky seed of one with an unlucky seed of the other.

use std::collections::BTreeMap;

/// Median, quartiles and extremes of one figure over the seeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub median: f64,
    pub min: f64,
    pub max: f64,
    /// First and third quartiles (for the box plots).
    pub q1: f64,
    pub q3: f64,
}

/// The statistics of the finite values; `None` when there are none.
pub fn stats(values: &[f64]) -> Option<Stats> {
    let mut xs: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    xs.sort_by(f64::total_cmp);
    let (&min, &max) = (xs.first()?, xs.last()?);
    Some(Stats {
        median: quantile(&xs, 0.5),
        min,
        max,
        q1: quantile(&xs, 0.25),
        q3: quantile(&xs, 0.75),
    })
}

/// The `p`-quantile of sorted values, interpolated between the two closest ranks (so the
/// median of an even count is the mean of the middle two). Infinite values are allowed: a
/// quantile that falls on one, or between one and a finite value, is infinite.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let Some(&last) = sorted.last() else {
        return f64::NAN;
    };
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    let (a, b) = (sorted[lo], sorted.get(hi).copied().unwrap_or(last));
    let frac = h - lo as f64;
    // `a == b` also covers two infinities, whose difference would be NaN.
    if frac == 0.0 || a == b {
        a
    } else {
        a + frac * (b - a)
    }
}

/// `value / reference` for one seed. Both zero is a ratio of 1 (the same figure); a zero
/// reference under a positive value is infinite (worse than any finite ratio).
pub fn ratio(value: f64, reference: f64) -> f64 {
    if reference > 0.0 {
        value / reference
    } else if value == 0.0 {
        1.0
    } else {
        f64::INFINITY
    }
}

/// The median over the seeds both have of `value / reference` (see [`ratio`]); `None`
/// when they share no seed. May be infinite.
pub fn paired_ratio(values: &BTreeMap<u64, f64>, reference: &BTreeMap<u64, f64>) -> Option<f64> {
    let mut rs: Vec<f64> = values
        .iter()
        .filter_map(|(seed, &v)| reference.get(seed).map(|&r| ratio(v, r)))
        .filter(|r| !r.is_nan())
        .collect();
    if rs.is_empty() {
        return None;
    }
    rs.sort_by(f64::total_cmp);
    Some(quantile(&rs, 0.5))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn by_seed(v: &[f64]) -> BTreeMap<u64, f64> {
        v.iter()
            .enumerate()
            .map(|(i, &x)| (i as u64 + 1, x))
            .collect()
    }

    #[test]
    fn median_min_max_and_quartiles() {
        let s = stats(&[5.0, 1.0, 3.0]).expect("values");
        assert_eq!((s.median, s.min, s.max), (3.0, 1.0, 5.0));
        assert_eq!((s.q1, s.q3), (2.0, 4.0));
        let s = stats(&[4.0, 1.0, 3.0, 2.0]).expect("values");
        assert_eq!(s.median, 2.5);
        assert_eq!(s.q1, 1.75);
        let s = stats(&[7.0]).expect("one value");
        assert_eq!(
            (s.median, s.min, s.max, s.q1, s.q3),
            (7.0, 7.0, 7.0, 7.0, 7.0)
        );
        assert_eq!(stats(&[]), None);
        assert_eq!(stats(&[f64::NAN]), None);
    }

    #[test]
    fn ratios_pair_by_seed_and_take_the_median() {
        // Per seed: 2/4, 3/3, 12/4 -> 0.5, 1, 3; the median is 1 although the ratio of
        // the medians would be 3/4.
        let v = by_seed(&[2.0, 3.0, 12.0]);
        let r = by_seed(&[4.0, 3.0, 4.0]);
        assert_eq!(paired_ratio(&v, &r), Some(1.0));
        // Only shared seeds count.
        let r1: BTreeMap<u64, f64> = [(3, 6.0)].into_iter().collect();
        assert_eq!(paired_ratio(&v, &r1), Some(2.0));
        let none: BTreeMap<u64, f64> = [(9, 6.0)].into_iter().collect();
        assert_eq!(paired_ratio(&v, &none), None);
    }

    #[test]
    fn zeros_in_the_reference() {
        assert_eq!(ratio(0.0, 0.0), 1.0);
        assert_eq!(ratio(2.0, 0.0), f64::INFINITY);
        assert_eq!(ratio(0.0, 5.0), 0.0);
        // Two of three seeds infinite: the median is infinite, never NaN.
        let v = by_seed(&[1.0, 1.0, 0.0]);
        let r = by_seed(&[0.0, 0.0, 0.0]);
        assert_eq!(paired_ratio(&v, &r), Some(f64::INFINITY));
        // Between a finite ratio and an infinite one (even count): infinite.
        let v = by_seed(&[1.0, 1.0]);
        let r = by_seed(&[1.0, 0.0]);
        assert_eq!(paired_ratio(&v, &r), Some(f64::INFINITY));
    }
}
