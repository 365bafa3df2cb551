//! The robot's world model for `memory`: what it last saw at every position, when, and how far to trust it now (remembering and forgetting).
//!
//! Every image updates a [`Belief`] for every position it shows. A belief is answered
//! from memory while it is *fresh*; freshness falls linearly from 1 (just seen) to 0 at
//! the belief's lifetime, and the lifetime is the [`AgeingPolicy`]'s: long where nobody
//! works, short at and near places where a human was seen working. "Seen working" is a
//! hand in an image (perception answers `unknown` for an occluded position) or an
//! operation the robot assumes in progress by someone else; either marks the place with
//! an *activity* for a while. Activity after a belief was taken, close to its position,
//! also shortens its life: a hand next to a place may have changed it.
//!
//! The policy is a pure function of ages and distances so that it can be tested alone.

use crate::plan::Point;
use crate::port::Observation;
use crate::views::Fov;
use flexteam_model::Condition;
use rustc_hash::FxHashMap as HashMap;

/// How fast beliefs go stale.
#[derive(Debug, Clone, PartialEq)]
pub struct AgeingPolicy {
    /// Lifetime of a belief with no human activity around it, seconds.
    pub ttl_s: f64,
    /// Lifetime at or within [`AgeingPolicy::near_m`] of human activity: about the time a
    /// human needs for one step of an operation, so that the robot looks again soon after
    /// the step may have ended.
    pub ttl_near_s: f64,
    /// Distance within which activity counts as "near", metres (a hand and forearm).
    pub near_m: f64,
    /// Beyond `near_m` the lifetime grows linearly back to `ttl_s` over this distance.
    pub fade_m: f64,
    /// How long one sighting of activity marks its place as a human's work place, seconds.
    pub activity_s: f64,
}

impl Default for AgeingPolicy {
    fn default() -> Self {
        AgeingPolicy {
            ttl_s: 30.0,
            ttl_near_s: 2.0,
            near_m: 0.15,
            fade_m: 0.15,
            activity_s: 6.0,
        }
    }
}

impl AgeingPolicy {
    /// The lifetime of a belief whose position is `distance_m` from the nearest relevant
    /// human activity (`None`: none).
    pub fn ttl(&self, distance_m: Option<f64>) -> f64 {
        match distance_m {
            None => self.ttl_s,
            Some(d) if d <= self.near_m => self.ttl_near_s,
            Some(d) if self.fade_m > 0.0 && d < self.near_m + self.fade_m => {
                let k = (d - self.near_m) / self.fade_m;
                self.ttl_near_s + k * (self.ttl_s - self.ttl_near_s)
            }
            Some(_) => self.ttl_s,
        }
    }

    /// Freshness in [0, 1] of a belief `age_s` old with lifetime `ttl_s`: 1 just seen,
    /// falling linearly, 0 (stale) from the end of its life on.
    pub fn freshness(&self, age_s: f64, ttl_s: f64) -> f64 {
        if ttl_s <= 0.0 || !age_s.is_finite() {
            return 0.0;
        }
        (1.0 - age_s.max(0.0) / ttl_s).clamp(0.0, 1.0)
    }

    /// Whether an activity seen at `activity_t` still matters for a belief seen at
    /// `belief_t`, now: it is recent, or it happened after the belief was taken.
    pub fn activity_counts(&self, activity_t: f64, belief_t: f64, now: f64) -> bool {
        now - activity_t <= self.activity_s || activity_t >= belief_t
    }
}

/// How a belief came about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Perception classified the position in a camera image.
    Image,
    /// The robot's own operation put the world so (it placed or stamped it itself).
    Own,
    /// Another robot's image, shared: as good for choosing what to do, never enough to
    /// dispatch on.
    Shared,
}

/// What the robot believes lies at one position.
#[derive(Debug, Clone, PartialEq)]
pub struct Belief {
    /// Never [`Observation::is_unknown`]: an occluded position keeps its last belief, and the
    /// hand is recorded as activity instead.
    pub seen: Observation,
    pub t: f64,
    pub source: Source,
}

/// A three-valued answer: memory may not know.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tri {
    True,
    False,
    Unknown,
}

/// Beliefs about every task position, with the activity marks that age them.
#[derive(Debug, Clone)]
pub struct WorldModel {
    pub policy: AgeingPolicy,
    ids: Vec<String>,
    index: HashMap<String, usize>,
    points: Vec<Point>,
    beliefs: Vec<Option<Belief>>,
    /// Per position, the last time activity was marked there.
    activity: Vec<Option<f64>>,
    /// Positions with an activity mark.
    active: Vec<usize>,
    /// Every position by grid cell, for the positions an image shows.
    cells: Grid,
    /// The positions with an activity mark by grid cell, for nearest-activity queries:
    /// only activity within a hand's reach changes a lifetime, and scanning every mark for
    /// every condition made a decision grow with the team's pace (issue 7, 10,000 ops).
    active_cells: Grid,
}

/// Edge of a grid cell, metres: the reach of activity that shortens a lifetime
/// (`near_m + fade_m` by default), so that a query looks at 3 x 3 cells.
const CELL_M: f64 = 0.3;
/// Activity marks up to this many are scanned, not looked up in the grid.
const SCAN_MARKS: usize = 16;

/// Position indices bucketed by a square grid over the task's positions (a dense one: a
/// lookup is an index, no hashing). Cells grow when positions lie far apart, so that
/// there are never many more cells than positions.
#[derive(Debug, Clone, Default)]
struct Grid {
    min: Point,
    cell: f64,
    cols: usize,
    rows: usize,
    buckets: Vec<Vec<usize>>,
}

impl Grid {
    fn over(points: &[Point]) -> Grid {
        let finite = points.iter().filter(|p| p.x.is_finite() && p.y.is_finite());
        let (mut min, mut max) = (Point::new(0.0, 0.0), Point::new(0.0, 0.0));
        for (i, p) in finite.enumerate() {
            if i == 0 {
                (min, max) = (*p, *p);
            }
            min = Point::new(min.x.min(p.x), min.y.min(p.y));
            max = Point::new(max.x.max(p.x), max.y.max(p.y));
        }
        let limit = (4 * points.len()).max(1024) as f64;
        let mut cell = CELL_M;
        while ((max.x - min.x) / cell + 1.0) * ((max.y - min.y) / cell + 1.0) > limit {
            cell *= 2.0;
        }
        let cols = ((max.x - min.x) / cell) as usize + 1;
        let rows = ((max.y - min.y) / cell) as usize + 1;
        Grid {
            min,
            cell,
            cols,
            rows,
            buckets: vec![Vec::new(); cols * rows],
        }
    }

    /// The cell of a point, clamped to the grid.
    fn cell_of(&self, p: Point) -> (usize, usize) {
        let clamp = |v: f64, n: usize| {
            if v.is_nan() || v <= 0.0 {
                0
            } else {
                (v as usize).min(n.saturating_sub(1))
            }
        };
        (
            clamp((p.x - self.min.x) / self.cell, self.cols),
            clamp((p.y - self.min.y) / self.cell, self.rows),
        )
    }

    fn insert(&mut self, p: usize, at: Point) {
        let (cx, cy) = self.cell_of(at);
        if let Some(b) = self.buckets.get_mut(cy * self.cols + cx) {
            b.push(p);
        }
    }

    fn remove(&mut self, p: usize, at: Point) {
        let (cx, cy) = self.cell_of(at);
        if let Some(b) = self.buckets.get_mut(cy * self.cols + cx) {
            b.retain(|&q| q != p);
        }
    }

    /// Calls `f` with every index in the cells overlapping the rectangle (a superset of
    /// those inside it, in no particular order).
    fn near(&self, at: Point, half_x: f64, half_y: f64, mut f: impl FnMut(usize)) {
        let lo = self.cell_of(Point::new(at.x - half_x, at.y - half_y));
        let hi = self.cell_of(Point::new(at.x + half_x, at.y + half_y));
        for cy in lo.1..=hi.1 {
            for b in &self.buckets[cy * self.cols + lo.0..=cy * self.cols + hi.0] {
                b.iter().copied().for_each(&mut f);
            }
        }
    }
}

impl WorldModel {
    /// A model of these positions (id, point), in the order given; nothing believed yet.
    pub fn new(positions: Vec<(String, Point)>, policy: AgeingPolicy) -> WorldModel {
        let index = positions
            .iter()
            .enumerate()
            .map(|(i, (id, _))| (id.clone(), i))
            .collect();
        let n = positions.len();
        let (ids, points): (Vec<String>, Vec<Point>) = positions.into_iter().unzip();
        let mut cells = Grid::over(&points);
        for (p, &at) in points.iter().enumerate() {
            cells.insert(p, at);
        }
        let active_cells = Grid::over(&points);
        WorldModel {
            policy,
            ids,
            index,
            points,
            beliefs: vec![None; n],
            activity: vec![None; n],
            active: Vec::new(),
            cells,
            active_cells,
        }
    }

    /// The positions an image taken from `at` shows ([`Fov::covers`]), by index.
    pub fn within(&self, at: Point, fov: &Fov) -> Vec<usize> {
        let mut out: Vec<usize> = Vec::new();
        if at.x.is_finite() && at.y.is_finite() {
            self.cells
                .near(at, fov.half_x + 1e-9, fov.half_y + 1e-9, |p| {
                    if fov.covers(at, self.points[p]) {
                        out.push(p);
                    }
                });
        }
        out.sort_unstable();
        out
    }

    pub fn len(&self) -> usize {
        self.ids.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    pub fn index(&self, id: &str) -> Option<usize> {
        self.index.get(id).copied()
    }

    pub fn id(&self, p: usize) -> &str {
        &self.ids[p]
    }

    pub fn point(&self, p: usize) -> Point {
        self.points[p]
    }

    pub fn points(&self) -> &[Point] {
        &self.points
    }

    pub fn belief(&self, p: usize) -> Option<&Belief> {
        self.beliefs.get(p).and_then(Option::as_ref)
    }

    /// Records what an image showed at a position at time `t`. `unknown` keeps the old
    /// belief (it may still be right) and marks activity: most likely a hand.
    pub fn observe(&mut self, p: usize, seen: Observation, t: f64) {
        if p >= self.len() {
            return;
        }
        if seen.is_unknown() {
            self.mark_activity(p, t);
        } else {
            self.beliefs[p] = Some(Belief {
                seen,
                t,
                source: Source::Image,
            });
        }
    }

    /// Another robot's sighting: kept unless this robot knows something newer.
    pub fn observe_shared(&mut self, p: usize, seen: Observation, t: f64) {
        if p >= self.len() {
            return;
        }
        if seen.is_unknown() {
            self.mark_activity(p, t);
        } else if self.beliefs[p].as_ref().is_none_or(|b| b.t <= t) {
            self.beliefs[p] = Some(Belief {
                seen,
                t,
                source: Source::Shared,
            });
        }
    }

    /// Sets a belief the robot knows without looking (its own operation's result).
    pub fn assume(&mut self, p: usize, seen: Observation, t: f64) {
        if p < self.len() && !seen.is_unknown() {
            self.beliefs[p] = Some(Belief {
                seen,
                t,
                source: Source::Own,
            });
        }
    }

    /// Forgets what was believed at a position (a grasp there just failed).
    pub fn forget(&mut self, p: usize) {
        if let Some(b) = self.beliefs.get_mut(p) {
            *b = None;
        }
    }

    /// Marks a position as a place a human works at, at time `t`.
    pub fn mark_activity(&mut self, p: usize, t: f64) {
        if p >= self.len() {
            return;
        }
        if self.activity[p].is_none() {
            self.active.push(p);
            self.active_cells.insert(p, self.points[p]);
        }
        self.activity[p] = Some(self.activity[p].map_or(t, |a: f64| a.max(t)));
    }

    /// The positions marked active at or after `since`.
    pub fn active_since(&self, since: f64) -> impl Iterator<Item = usize> + '_ {
        self.active
            .iter()
            .copied()
            .filter(move |&p| self.activity[p].is_some_and(|a| a >= since))
    }

    /// The last activity at a position.
    pub fn activity_at(&self, p: usize) -> Option<f64> {
        self.activity.get(p).copied().flatten()
    }

    /// Drops activity marks that can no longer matter (older than every lifetime).
    pub fn prune(&mut self, now: f64) {
        let horizon = self.policy.ttl_s.max(self.policy.activity_s);
        let activity = &mut self.activity;
        let cells = &mut self.active_cells;
        let points = &self.points;
        self.active.retain(|&p| match activity[p] {
            Some(a) if now - a <= horizon => true,
            _ => {
                activity[p] = None;
                cells.remove(p, points[p]);
                false
            }
        });
    }

    /// The distance from `at` to the nearest marked position within `range` that passes
    /// `counts`; `None` when there is none that near.
    fn nearest_within(&self, at: Point, range: f64, counts: impl Fn(f64) -> bool) -> Option<f64> {
        let marks = |q: &usize| self.activity[*q].is_some_and(&counts);
        let d2 = |q: usize| {
            let (dx, dy) = (self.points[q].x - at.x, self.points[q].y - at.y);
            dx * dx + dy * dy
        };
        // A few marks are quicker to scan than to look up in the grid.
        let best = if self.active.len() <= SCAN_MARKS || !(range.is_finite() && range >= 0.0) {
            self.active
                .iter()
                .filter(|q| marks(q))
                .map(|&q| d2(q))
                .reduce(f64::min)
        } else {
            let mut best: Option<f64> = None;
            self.active_cells.near(at, range, range, |q| {
                if marks(&q) {
                    let d = d2(q);
                    best = Some(best.map_or(d, |b| b.min(d)));
                }
            });
            best
        };
        best.map(f64::sqrt).filter(|&d| d <= range)
    }

    /// Distance from `p` to the nearest activity that matters for a belief seen at
    /// `belief_t` (see [`AgeingPolicy::activity_counts`]).
    /// Only activity within `near_m + fade_m` is looked for: farther away it changes no
    /// lifetime ([`AgeingPolicy::ttl`] is `ttl_s` there, as for none).
    pub fn nearest_activity(&self, p: usize, belief_t: f64, now: f64) -> Option<f64> {
        let range = self.policy.near_m + self.policy.fade_m.max(0.0);
        self.nearest_within(self.points[p], range, |a| {
            self.policy.activity_counts(a, belief_t, now)
        })
    }

    /// Distance from a point to the nearest recent activity within `range` (for
    /// selection: stay away); `None` if there is none that near.
    pub fn nearest_recent_activity(&self, at: Point, range: f64, now: f64) -> Option<f64> {
        self.nearest_within(at, range, |a| now - a <= self.policy.activity_s)
    }

    /// The lifetime of the belief at `p` as things stand now.
    pub fn ttl(&self, p: usize, now: f64) -> f64 {
        let Some(b) = self.belief(p) else { return 0.0 };
        self.policy.ttl(self.nearest_activity(p, b.t, now))
    }

    /// Freshness in [0, 1] of the belief at `p` now; 0 without a belief, and 0 when a hand
    /// was seen right at the position since.
    pub fn freshness(&self, p: usize, now: f64) -> f64 {
        let Some(b) = self.belief(p) else { return 0.0 };
        if self.activity_at(p).is_some_and(|a| a > b.t) {
            return 0.0;
        }
        // Stale whatever the activity (no lifetime is longer), or no activity to look for:
        // the answer without the nearest-activity query, the one costly part.
        let age = now - b.t;
        if age >= self.policy.ttl_s.max(self.policy.ttl_near_s) {
            return 0.0;
        }
        if self.active.is_empty() {
            return self.policy.freshness(age, self.policy.ttl(None));
        }
        self.policy.freshness(age, self.ttl(p, now))
    }

    pub fn is_fresh(&self, p: usize, now: f64) -> bool {
        self.freshness(p, now) > 0.0
    }

    /// When the belief at `p` goes stale (now or earlier if it already is).
    pub fn stale_at(&self, p: usize, now: f64) -> f64 {
        match self.belief(p) {
            Some(b) if self.is_fresh(p, now) => b.t + self.ttl(p, now),
            _ => now,
        }
    }

    /// A condition as the belief at its position answers it, whatever its age: the
    /// value and the time it was seen.
    pub fn last_seen(&self, c: &Condition) -> Option<(bool, &Belief)> {
        let p = self.index(c.position())?;
        let b = self.belief(p)?;
        Some((b.seen.fulfils(c), b))
    }

    /// A condition as memory answers it now: from a fresh belief, else unknown.
    pub fn condition(&self, c: &Condition, now: f64) -> Tri {
        match self.index(c.position()) {
            Some(p) => self.condition_at(p, c, now),
            None => Tri::Unknown,
        }
    }

    /// [`WorldModel::condition`] for a condition known to be at position `p`.
    pub fn condition_at(&self, p: usize, c: &Condition, now: f64) -> Tri {
        match self.belief(p) {
            Some(b) if self.is_fresh(p, now) => {
                if b.seen.fulfils(c) {
                    Tri::True
                } else {
                    Tri::False
                }
            }
            _ => Tri::Unknown,
        }
    }

    /// A set of conditions: false if one is believed false, true if all are believed
    /// true, else unknown.
    pub fn all(&self, conditions: &[Condition], now: f64) -> Tri {
        let mut out = Tri::True;
        for c in conditions {
            match self.condition(c, now) {
                Tri::False => return Tri::False,
                Tri::Unknown => out = Tri::Unknown,
                Tri::True => {}
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn policy() -> AgeingPolicy {
        AgeingPolicy {
            ttl_s: 20.0,
            ttl_near_s: 2.0,
            near_m: 0.15,
            fade_m: 0.15,
            activity_s: 5.0,
        }
    }

    fn part() -> Observation {
        Observation::Object {
            object_type: "part".into(),
            stamped: false,
        }
    }

    fn model() -> WorldModel {
        WorldModel::new(
            vec![
                ("a".into(), Point::new(0.0, 0.0)),
                ("b".into(), Point::new(0.1, 0.0)),
                ("c".into(), Point::new(0.25, 0.0)),
                ("far".into(), Point::new(1.0, 0.0)),
            ],
            policy(),
        )
    }

    #[test]
    fn lifetime_is_short_near_activity_and_grows_back_with_distance() {
        let p = policy();
        assert_eq!(p.ttl(None), 20.0);
        assert_eq!(p.ttl(Some(0.0)), 2.0);
        assert_eq!(p.ttl(Some(0.15)), 2.0);
        let mid = p.ttl(Some(0.225));
        assert!((mid - 11.0).abs() < 1e-9, "{mid}");
        assert_eq!(p.ttl(Some(0.30)), 20.0);
        assert_eq!(p.ttl(Some(5.0)), 20.0);
        // Monotone in distance.
        let mut last = 0.0;
        for i in 0..40 {
            let t = p.ttl(Some(i as f64 * 0.01));
            assert!(t >= last);
            last = t;
        }
    }

    #[test]
    fn freshness_falls_linearly_to_zero() {
        let p = policy();
        assert_eq!(p.freshness(0.0, 10.0), 1.0);
        assert!((p.freshness(5.0, 10.0) - 0.5).abs() < 1e-12);
        assert_eq!(p.freshness(10.0, 10.0), 0.0);
        assert_eq!(p.freshness(30.0, 10.0), 0.0);
        assert_eq!(p.freshness(1.0, 0.0), 0.0);
        assert_eq!(p.freshness(f64::NAN, 10.0), 0.0);
    }

    #[test]
    fn activity_counts_while_recent_or_when_after_the_belief() {
        let p = policy();
        assert!(p.activity_counts(9.0, 0.0, 10.0));
        assert!(p.activity_counts(3.0, 1.0, 100.0), "after the belief");
        assert!(!p.activity_counts(1.0, 3.0, 10.0), "old, before the belief");
    }

    #[test]
    fn beliefs_near_a_hand_age_faster_than_far_ones() {
        let mut w = model();
        for p in 0..w.len() {
            w.observe(p, part(), 0.0);
        }
        assert!(w.is_fresh(0, 1.9) && w.is_fresh(3, 1.9));
        // A hand is seen at `a` at t = 1 (the image answers unknown there).
        w.observe(0, Observation::Hand, 1.0);
        assert_eq!(w.freshness(0, 1.0), 0.0, "a hand right there: stale");
        assert!(w.freshness(1, 1.5) > 0.0, "b, 0.1 m away: still fresh");
        assert!(!w.is_fresh(1, 2.5), "b ages at the near rate");
        assert!(w.is_fresh(2, 2.5), "c, 0.25 m away, ages slower");
        assert!(!w.is_fresh(2, 15.0));
        assert!(w.is_fresh(3, 19.0), "far away: the long lifetime");
        assert!(!w.is_fresh(3, 20.0));
        // Seen again after the hand left: fresh, but still short-lived near the recent hand.
        w.observe(0, part(), 3.0);
        assert!(w.is_fresh(0, 4.0));
        assert!(!w.is_fresh(0, 5.5));
        // Once the activity is old and before the belief, the long lifetime is back.
        w.observe(1, part(), 10.0);
        assert!(w.is_fresh(1, 25.0));
    }

    #[test]
    fn answers_are_three_valued_and_unknown_when_stale() {
        let mut w = model();
        let at_a = Condition::ObjectAt {
            position: "a".into(),
            object_type: "part".into(),
        };
        let empty_b = Condition::Empty {
            position: "b".into(),
        };
        assert_eq!(w.condition(&at_a, 0.0), Tri::Unknown);
        w.observe(0, part(), 0.0);
        w.observe(1, Observation::Empty, 0.0);
        assert_eq!(w.all(&[at_a.clone(), empty_b.clone()], 1.0), Tri::True);
        w.observe(1, part(), 2.0);
        assert_eq!(w.all(&[at_a.clone(), empty_b.clone()], 3.0), Tri::False);
        assert_eq!(w.condition(&at_a, 25.0), Tri::Unknown);
        // The last sighting stays available, with its time, for completions.
        let (holds, b) = w.last_seen(&at_a).expect("seen once");
        assert!(holds);
        assert_eq!(b.t, 0.0);
        w.forget(0);
        assert!(w.last_seen(&at_a).is_none());
    }

    #[test]
    fn pruning_keeps_activity_that_can_still_matter() {
        let mut w = model();
        w.mark_activity(0, 0.0);
        w.mark_activity(3, 15.0);
        w.prune(21.0);
        assert_eq!(w.activity_at(0), None);
        assert_eq!(w.activity_at(3), Some(15.0));
        assert_eq!(
            w.nearest_recent_activity(Point::new(1.0, 0.1), 0.3, 16.0),
            Some(0.1)
        );
        assert_eq!(
            w.nearest_recent_activity(Point::new(1.0, 0.1), 0.3, 30.0),
            None
        );
        // Beyond the range asked for, activity does not count.
        assert_eq!(
            w.nearest_recent_activity(Point::new(1.0, 0.1), 0.05, 16.0),
            None
        );
    }

    #[test]
    fn within_finds_what_a_scan_finds() {
        // A grid of positions spanning many cells, some exactly on a cell's edge.
        let positions: Vec<(String, Point)> = (0..400)
            .map(|i| {
                let (x, y) = (
                    f64::from(i % 20) * 0.05 - 0.5,
                    f64::from(i / 20) * 0.125 - 1.0,
                );
                (format!("p{i}"), Point::new(x, y))
            })
            .collect();
        let w = WorldModel::new(positions.clone(), AgeingPolicy::default());
        for (cx, cy, hx, hy) in [
            (0.0, 0.0, 0.12, 0.08),
            (-0.5, -1.0, 0.12, 0.08),
            (0.25, 0.5, 0.3, 0.3),
            (3.0, 3.0, 0.1, 0.1),
            (0.0, 0.0, 100.0, 100.0),
        ] {
            let at = Point::new(cx, cy);
            let scan: Vec<usize> = (0..positions.len())
                .filter(|&p| {
                    let q = positions[p].1;
                    (q.x - at.x).abs() <= hx + 1e-9 && (q.y - at.y).abs() <= hy + 1e-9
                })
                .collect();
            let fov = Fov {
                half_x: hx,
                half_y: hy,
            };
            assert_eq!(
                w.within(at, &fov),
                scan,
                "around ({cx}, {cy}) ±({hx}, {hy})"
            );
        }
    }
}
