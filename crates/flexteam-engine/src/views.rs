//! View planning for `memory`: camera poses that cover the positions to look at with few images and little travel.
//!
//! One image covers a rectangle of the table ([`Fov`]), so several positions can be
//! judged from one pose. The planner is the classic pair the issue allows:
//!
//! 1. **Candidates.** Every pose whose usable window has a target on its left edge and a
//!    target on its bottom edge (any better window can be slid until that holds, so no
//!    coverage is lost), each then moved to the centre of what it covers, so the covered
//!    positions sit as far from the image border as possible; a pose the arm cannot reach
//!    is replaced by the nearest one it can, and its coverage recomputed.
//! 2. **Greedy set cover.** Repeatedly take the candidate covering the most targets not
//!    covered yet (ties: the one nearest the camera's current point), until all are
//!    covered or nothing covers what is left (a position no reachable pose shows).
//! 3. **Nearest-neighbour order** from where the camera is.
//!
//! Greedy set cover is within a factor ln(n) of the fewest images; with the handful of
//! targets a decision has (at most [`MAX_TARGETS`]) it is exact on the bundled tasks.

use crate::plan::{Point, RobotSpec};

/// Targets considered per plan: bounds the cubic candidate search (a 10,000-operation
/// model has thousands of positions, a decision needs a few of them).
pub const MAX_TARGETS: usize = 40;

/// The part of a camera image in which a position can be classified: half the image's
/// extent on the table minus a margin for the object's face and the perception patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fov {
    /// Half-width along the table's x, metres.
    pub half_x: f64,
    /// Half-height along the table's y, metres.
    pub half_y: f64,
}

impl Default for Fov {
    /// The simulated camera (simulation.md): 0.32 m x 0.24 m, image x along table x,
    /// less 0.04 m on every side, more than half the largest face the bundled palettes use.
    fn default() -> Self {
        Fov {
            half_x: 0.16 - 0.04,
            half_y: 0.12 - 0.04,
        }
    }
}

impl Fov {
    /// Whether a position at `p` can be judged in an image taken from `pose`.
    pub fn covers(&self, pose: Point, p: Point) -> bool {
        (p.x - pose.x).abs() <= self.half_x + 1e-9 && (p.y - pose.y).abs() <= self.half_y + 1e-9
    }

    /// Whether one image can show both `a` and `b`, within a rounding error: the bundled
    /// fixtures are exactly one window apart.
    pub fn fit_together(&self, a: Point, b: Point) -> bool {
        (a.x - b.x).abs() <= 2.0 * self.half_x + 1e-9
            && (a.y - b.y).abs() <= 2.0 * self.half_y + 1e-9
    }
}

/// One planned image: where the camera goes and which targets it judges.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    pub pose: Point,
    /// Indices into the targets given to [`plan`].
    pub covers: Vec<usize>,
}

fn coverage(fov: &Fov, pose: Point, targets: &[Point]) -> Vec<usize> {
    (0..targets.len())
        .filter(|&i| fov.covers(pose, targets[i]))
        .collect()
}

/// The pose centred on the bounding box of `covered`, if it still covers them all.
fn centred(fov: &Fov, pose: Point, covered: &[usize], targets: &[Point]) -> Point {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &i in covered {
        let p = targets[i];
        x0 = x0.min(p.x);
        x1 = x1.max(p.x);
        y0 = y0.min(p.y);
        y1 = y1.max(p.y);
    }
    if covered.is_empty() {
        return pose;
    }
    let c = Point::new((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    if covered.iter().all(|&i| fov.covers(c, targets[i])) {
        c
    } else {
        pose
    }
}

/// Candidate views for the targets, reachable by the robot, each with what it covers.
pub fn candidates(targets: &[Point], fov: &Fov, robot: &RobotSpec) -> Vec<View> {
    let mut out: Vec<View> = Vec::new();
    let n = targets.len();
    for a in 0..n {
        for b in 0..n {
            // `a` on the window's left edge, `b` on its bottom edge.
            let window = Point::new(targets[a].x + fov.half_x, targets[b].y + fov.half_y);
            let covered = coverage(fov, window, targets);
            if !covered.contains(&a) {
                continue;
            }
            let pose = robot.camera_over(centred(fov, window, &covered, targets));
            let covers = coverage(fov, pose, targets);
            if covers.is_empty() || out.iter().any(|v| v.covers == covers) {
                continue;
            }
            out.push(View { pose, covers });
        }
        // A window centred on the target itself: the best pose when it is alone.
        let pose = robot.camera_over(targets[a]);
        let covers = coverage(fov, pose, targets);
        if !covers.is_empty() && !out.iter().any(|v| v.covers == covers && v.pose == pose) {
            out.push(View { pose, covers });
        }
    }
    out
}

/// Views covering the targets (all that any reachable pose can show), in the order the
/// camera should visit them from `from`.
pub fn plan(targets: &[Point], from: Point, fov: &Fov, robot: &RobotSpec) -> Vec<View> {
    let targets = &targets[..targets.len().min(MAX_TARGETS)];
    let pool = candidates(targets, fov, robot);
    let mut covered = vec![false; targets.len()];
    let mut chosen: Vec<View> = Vec::new();
    loop {
        let best = pool
            .iter()
            .map(|v| {
                let gain = v.covers.iter().filter(|&&i| !covered[i]).count();
                (v, gain)
            })
            .filter(|(_, gain)| *gain > 0)
            .min_by(|(va, ga), (vb, gb)| {
                gb.cmp(ga)
                    .then(va.pose.distance(from).total_cmp(&vb.pose.distance(from)))
            });
        let Some((view, _)) = best else { break };
        for &i in &view.covers {
            covered[i] = true;
        }
        chosen.push(view.clone());
    }
    nearest_neighbour(chosen, from)
}

/// `pose` slid, keeping every point of `keep` in view, to where it is farthest from the
/// nearest point of `avoid` that is not one of `keep` (it has to be shown, however near),
/// up to `clear` (farther does not matter); `pose` itself when
/// nothing is within `clear` of it, no other pose does better, or the best one lies more
/// than `max_slide` away. Ties go to the pose nearest the original, so that travel grows
/// no more than needed.
///
/// Beyond `max_slide` the pose stays put rather than going part of the way: a slide cut
/// short leaves the camera near the hand anyway, and still costs the travel and what the
/// image no longer shows (palletizing with 1 human, 1,000 seeds, 0.1 m: 1.181 x oracle and
/// 0.91 x `paper` near people cut short, 1.162 and 0.90 left put).
pub fn shy(
    pose: Point,
    keep: &[Point],
    avoid: &[Point],
    clear: f64,
    max_slide: f64,
    fov: &Fov,
    robot: &RobotSpec,
) -> Point {
    // Squared distances: this runs for every image near people, and `hypot` was a tenth
    // of a decision's time (10,000 operations, 2 humans, callgrind).
    let d2 = |a: Point, b: Point| (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
    let reach = clear + fov.half_x.hypot(fov.half_y);
    let near: Vec<Point> = avoid
        .iter()
        .copied()
        .filter(|&a| d2(a, pose) < reach * reach && !keep.contains(&a))
        .collect();
    let clear2 = clear * clear;
    let margin = |p: Point| near.iter().map(|&a| d2(a, p)).fold(clear2, f64::min);
    let here = margin(pose);
    if near.is_empty() || here >= clear2 || keep.is_empty() {
        return pose;
    }
    let Some(w) = Window::showing(keep, fov) else {
        return pose;
    };
    let mut best = (pose, here, 0.0);
    for p in w.grid(keep, fov, robot) {
        let m = margin(p);
        let d = d2(p, pose);
        if m > best.1 + 1e-9 || (m > best.1 - 1e-9 && d < best.2) {
            best = (p, m, d);
        }
    }
    if best.2 > max_slide * max_slide {
        return pose;
    }
    best.0
}

/// The camera points from which every point of some set is in view: a rectangle, or
/// none when they do not fit in one image.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Window {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Window {
    fn showing(keep: &[Point], fov: &Fov) -> Option<Window> {
        if keep.is_empty() {
            return None;
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MIN, f64::MAX, f64::MIN, f64::MAX);
        for k in keep {
            x0 = x0.max(k.x - fov.half_x);
            x1 = x1.min(k.x + fov.half_x);
            y0 = y0.max(k.y - fov.half_y);
            y1 = y1.min(k.y + fov.half_y);
        }
        // Within the tolerance of `Fov::covers`, a window exactly as wide as the
        // positions' spread (the assembly fixtures) is a line, not empty.
        if x0 > x1 + 1e-9 || y0 > y1 + 1e-9 {
            return None;
        }
        let mid = |a: f64, b: f64| {
            if a > b {
                ((a + b) / 2.0, (a + b) / 2.0)
            } else {
                (a, b)
            }
        };
        let (x0, x1) = mid(x0, x1);
        let (y0, y1) = mid(y0, y1);
        Some(Window { x0, x1, y0, y1 })
    }

    /// A 9 x 9 grid of poses over the window (to the millimetre where that still shows
    /// `keep`, see [`to_the_mm`]), those the arm reaches, row by row from `(x0, y0)`: the
    /// candidates of a slide within it.
    fn grid<'a>(
        &self,
        keep: &'a [Point],
        fov: &'a Fov,
        robot: &'a RobotSpec,
    ) -> impl Iterator<Item = Point> + 'a {
        const STEPS: usize = 8;
        let w = *self;
        (0..=STEPS)
            .flat_map(|i| (0..=STEPS).map(move |j| (i, j)))
            .map(move |(i, j)| {
                let exact = Point::new(
                    w.x0 + (w.x1 - w.x0) * i as f64 / STEPS as f64,
                    w.y0 + (w.y1 - w.y0) * j as f64 / STEPS as f64,
                );
                to_the_mm(exact, keep, fov)
            })
            .filter(|&p| robot.reaches(p))
    }

    /// The part `[t0, t1]` of the segment `a + t (b - a)`, `t` in `[0, 1]`, inside the
    /// window (Liang-Barsky clipping); `None` when it misses it.
    fn clip(&self, a: Point, b: Point) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let d = (b.x - a.x, b.y - a.y);
        let sides = [
            (-d.0, a.x - self.x0),
            (d.0, self.x1 - a.x),
            (-d.1, a.y - self.y0),
            (d.1, self.y1 - a.y),
        ];
        for (p, q) in sides {
            if p.abs() < 1e-12 {
                if q < -1e-9 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        (t0 <= t1 + 1e-12).then_some((t0, t1.max(t0)))
    }

    /// The point of the window's border nearest to lie on a way from `a` to `b`: on each
    /// edge the length of the way is convex, so its minimum on the edge's line (where the
    /// straight way, or the way to `b` mirrored in that line, crosses it) clamped to the
    /// edge is the edge's best.
    fn best_on_border(&self, a: Point, b: Point) -> Point {
        // (the edge is x = c, else y = c; c; the range of the other coordinate).
        let mut best: Option<(Point, f64)> = None;
        for (vertical, c, lo, hi) in [
            (true, self.x0, self.y0, self.y1),
            (true, self.x1, self.y0, self.y1),
            (false, self.y0, self.x0, self.x1),
            (false, self.y1, self.x0, self.x1),
        ] {
            // In the edge's frame: u across the line, v along it.
            let (au, av, bu, bv) = if vertical {
                (a.x - c, a.y, b.x - c, b.y)
            } else {
                (a.y - c, a.x, b.y - c, b.x)
            };
            let bu = if au * bu > 0.0 { -bu } else { bu };
            let v = if (au - bu).abs() < 1e-12 {
                (av + bv) / 2.0
            } else {
                av + (bv - av) * au / (au - bu)
            };
            let v = v.clamp(lo, hi);
            let p = if vertical {
                Point::new(c, v)
            } else {
                Point::new(v, c)
            };
            let w = way(a, p, b);
            if best.is_none_or(|(_, bw)| w < bw - 1e-12) {
                best = Some((p, w));
            }
        }
        best.map_or(a, |(p, _)| p)
    }
}

/// Where people work, for [`clear_way`]: the camera's way should keep `clear` metres from
/// each of `hands`, each metre of it closer counting `weight` metres more.
#[derive(Debug, Clone, Copy)]
pub struct Hands<'a> {
    pub at: &'a [Point],
    pub clear: f64,
    pub weight: f64,
}

impl Hands<'_> {
    /// How much of the straight way from `a` to `b` passes within `clear` of a hand,
    /// metres; where two hands' stretches overlap, once.
    fn near_length(&self, a: Point, b: Point) -> f64 {
        let d = (b.x - a.x, b.y - a.y);
        let len2 = d.0 * d.0 + d.1 * d.1;
        if len2 < 1e-18 {
            return 0.0;
        }
        let r2 = self.clear * self.clear;
        let mut spans: Vec<(f64, f64)> = Vec::new();
        for h in self.at {
            // |a - h + t d| = clear, solved for t and clipped to the segment.
            let f = (a.x - h.x, a.y - h.y);
            let half_b = f.0 * d.0 + f.1 * d.1;
            let disc = half_b * half_b - len2 * (f.0 * f.0 + f.1 * f.1 - r2);
            if disc <= 0.0 {
                continue;
            }
            let root = disc.sqrt();
            let t0 = ((-half_b - root) / len2).max(0.0);
            let t1 = ((-half_b + root) / len2).min(1.0);
            if t1 > t0 {
                spans.push((t0, t1));
            }
        }
        spans.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (mut covered, mut end) = (0.0, 0.0f64);
        for (t0, t1) in spans {
            let t0 = t0.max(end);
            if t1 > t0 {
                covered += t1 - t0;
                end = t1;
            }
        }
        covered * len2.sqrt()
    }

    /// How much of the camera's way from `from` through `p` (and on to `to`, if given)
    /// passes near a hand, metres.
    pub fn near_way(&self, from: Point, p: Point, to: Option<Point>) -> f64 {
        self.near_length(from, p) + to.map_or(0.0, |t| self.near_length(p, t))
    }

    /// The camera's way from `from` through `p` (and on to `to`, if given), with what
    /// passes near a hand weighted.
    fn cost(&self, from: Point, p: Point, to: Option<Point>) -> f64 {
        let leg = |a: Point, b: Point| a.distance(b) + self.weight * self.near_length(a, b);
        leg(from, p) + to.map_or(0.0, |t| leg(p, t))
    }
}

/// `pose` slid, keeping every point of `keep` in view, to where the camera's way from
/// `from` through it (and on to `to`, if given) is shortest, the metres of it near
/// people's hands weighted (see [`Hands`]); `pose` itself when its way passes near none.
/// An image's pose decides the straight way the arm takes to it and on: across the
/// stamping example's table it ran past the stations people stamp at. A way that cannot
/// avoid a hand is at least made short.
pub fn clear_way(
    pose: Point,
    keep: &[Point],
    from: Point,
    to: Option<Point>,
    hands: &Hands,
    fov: &Fov,
    robot: &RobotSpec,
) -> Point {
    if hands.near_way(from, pose, to) <= 1e-12 {
        return pose;
    }
    let here = hands.cost(from, pose, to);
    let Some(w) = Window::showing(keep, fov) else {
        return pose;
    };
    let mut best = (pose, here);
    for p in w.grid(keep, fov, robot) {
        let c = hands.cost(from, p, to);
        if c < best.1 - 1e-9 {
            best = (p, c);
        }
    }
    best.0
}

/// The length of the camera's way from `a` to `b` through `p`.
fn way(a: Point, p: Point, b: Point) -> f64 {
    a.distance(p) + p.distance(b)
}

/// `exact` to the millimetre where that still shows all of `keep`, as the model gives
/// positions: the trace then reads 0.55, not 0.5499999999999999. Not always: the bundled
/// fixtures are exactly one window apart, and only the exact pose between them shows both.
fn to_the_mm(exact: Point, keep: &[Point], fov: &Fov) -> Point {
    let mm = |v: f64| (v * 1000.0).round() / 1000.0;
    let rounded = Point::new(mm(exact.x), mm(exact.y));
    if keep.iter().all(|&k| fov.covers(rounded, k)) {
        rounded
    } else {
        exact
    }
}

/// `pose` slid, keeping every point of `keep` in view, to where the camera's way from
/// `from` to `to` through it is shortest: an image on the way to the next one need not
/// be centred on what it shows (palletizing: the image of the next pallet place is
/// taken from where the last place left the arm, inside its window). On the straight way
/// when that crosses the window, at the point of it nearest `pose` (what it shows stays as
/// central as that allows); `pose` itself when no pose shows `keep` or the best one is out
/// of reach.
pub fn on_the_way(
    pose: Point,
    keep: &[Point],
    from: Point,
    to: Point,
    fov: &Fov,
    robot: &RobotSpec,
) -> Point {
    let Some(w) = Window::showing(keep, fov) else {
        return pose;
    };
    let exact = match w.clip(from, to) {
        Some((t0, t1)) => {
            let d = (to.x - from.x, to.y - from.y);
            let len2 = d.0 * d.0 + d.1 * d.1;
            let t = if len2 < 1e-18 {
                t0
            } else {
                (((pose.x - from.x) * d.0 + (pose.y - from.y) * d.1) / len2).clamp(t0, t1)
            };
            Point::new(from.x + t * d.0, from.y + t * d.1)
        }
        None => w.best_on_border(from, to),
    };
    let p = to_the_mm(exact, keep, fov);
    if !robot.reaches(p) || way(from, p, to) >= way(from, pose, to) - 1e-9 {
        return pose;
    }
    p
}

/// `pose` moved, keeping every point of `keep` in view, to where it also shows as many
/// points of `also` as one image can (ties to the pose nearest `pose`), with every point
/// it then shows; `pose` and `keep` themselves when no pose shows more.
pub fn widen(
    pose: Point,
    keep: &[Point],
    also: &[Point],
    fov: &Fov,
    robot: &RobotSpec,
) -> (Point, Vec<Point>) {
    // Only what fits in one window with all of `keep`: the rest would only make the
    // candidate search (cubic in its points) slower.
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for k in keep {
        (x0, x1, y0, y1) = (x0.min(k.x), x1.max(k.x), y0.min(k.y), y1.max(k.y));
    }
    let fits = |a: &Point| {
        a.x.max(x1) - a.x.min(x0) <= 2.0 * fov.half_x + 1e-9
            && a.y.max(y1) - a.y.min(y0) <= 2.0 * fov.half_y + 1e-9
    };
    let mut all: Vec<Point> = keep.to_vec();
    all.extend(also.iter().filter(|a| !keep.contains(a) && fits(a)));
    let n = keep.len();
    if all.len() == n || n == 0 {
        return (pose, keep.to_vec());
    }
    let all = &all[..all.len().min(MAX_TARGETS)];
    let mut best: Option<(&View, f64)> = None;
    let pool = candidates(all, fov, robot);
    for v in &pool {
        // `covers` is ascending: it keeps all of `keep` when it starts with 0..n.
        if v.covers.len() <= n || v.covers[..n].iter().copied().ne(0..n) {
            continue;
        }
        let d = v.pose.distance(pose);
        let better = best.is_none_or(|(b, bd)| {
            v.covers.len() > b.covers.len() || (v.covers.len() == b.covers.len() && d < bd)
        });
        if better {
            best = Some((v, d));
        }
    }
    match best {
        Some((v, _)) => (v.pose, v.covers.iter().map(|&i| all[i]).collect()),
        None => (pose, keep.to_vec()),
    }
}

/// Moves the view of `plan` that shows target `last` to the end: the image right before a
/// dispatch must show where the operation starts (its grasp, or its stamp).
pub fn end_with(plan: &mut Vec<View>, last: usize) {
    if let Some(i) = plan.iter().position(|v| v.covers.contains(&last)) {
        let v = plan.remove(i);
        plan.push(v);
    }
}

/// Orders views by repeatedly going to the nearest one not visited yet.
pub fn nearest_neighbour(mut views: Vec<View>, from: Point) -> Vec<View> {
    let mut out = Vec::with_capacity(views.len());
    let mut at = from;
    while !views.is_empty() {
        let mut best = 0;
        for i in 1..views.len() {
            if views[i].pose.distance(at) < views[best].pose.distance(at) {
                best = i;
            }
        }
        let v = views.swap_remove(best);
        at = v.pose;
        out.push(v);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn free() -> RobotSpec {
        RobotSpec {
            id: "r".into(),
            base: Point::default(),
            reach: None,
        }
    }

    #[test]
    fn a_way_through_a_hand_is_near_it_for_twice_the_clearance_and_overlaps_count_once() {
        fn hands(at: &[Point]) -> Hands<'_> {
            Hands {
                at,
                clear: 0.1,
                weight: 1.0,
            }
        }
        let (a, b) = (Point::new(0.0, 0.0), Point::new(1.0, 0.0));
        let near = |at: &[Point]| hands(at).near_length(a, b);
        assert!((near(&[Point::new(0.5, 0.0)]) - 0.2).abs() < 1e-9);
        // Passing 0.06 m from it: the chord, 2 * sqrt(0.1^2 - 0.06^2).
        assert!((near(&[Point::new(0.5, 0.06)]) - 0.16).abs() < 1e-9);
        assert_eq!(near(&[Point::new(0.5, 0.2)]), 0.0);
        // Ending at a hand: only the part of the way that gets there.
        assert!((near(&[Point::new(1.0, 0.0)]) - 0.1).abs() < 1e-9);
        assert!((near(&[Point::new(0.5, 0.0), Point::new(0.55, 0.0)]) - 0.25).abs() < 1e-9);
    }

    #[test]
    fn clear_way_bends_a_way_past_a_hand_as_far_as_the_window_allows() {
        let fov = Fov::default();
        // From one side of the table to an image on the other, a hand half way.
        let target = Point::new(0.4, 0.4);
        let from = Point::new(0.4, -0.4);
        let hand = [Point::new(0.47, 0.0)];
        let hands = Hands {
            at: &hand,
            clear: 0.15,
            weight: 1.0,
        };
        let p = clear_way(target, &[target], from, None, &hands, &fov, &free());
        assert!(fov.covers(p, target));
        assert!(hands.near_length(from, p) < hands.near_length(from, target) - 0.05);
        assert!(hands.cost(from, p, None) < hands.cost(from, target, None));
        // Nobody near the way: the pose stays.
        let far = [Point::new(1.5, 0.0)];
        let nobody = Hands { at: &far, ..hands };
        assert_eq!(
            clear_way(target, &[target], from, None, &nobody, &fov, &free()),
            target
        );
        // A way that passes the hand whatever the pose: the shortest then, the nearest
        // edge of the window.
        let on_it = [from];
        let stuck = Hands {
            at: &on_it,
            ..hands
        };
        let p = clear_way(target, &[target], from, None, &stuck, &fov, &free());
        assert!(p.distance(Point::new(0.4, 0.4 - fov.half_y)) < 1e-9);
    }

    #[test]
    fn one_image_for_positions_that_fit_in_one() {
        let fov = Fov::default();
        // The bundled palletizing pallet: 2 x 2 places 0.10 m apart.
        let pallet = [
            Point::new(0.55, -0.05),
            Point::new(0.55, 0.05),
            Point::new(0.65, -0.05),
            Point::new(0.65, 0.05),
        ];
        let views = plan(&pallet, Point::default(), &fov, &free());
        assert_eq!(views.len(), 1);
        assert_eq!(views[0].covers.len(), 4);
        let c = views[0].pose;
        assert!((c.x - 0.60).abs() < 1e-9 && c.y.abs() < 1e-9, "{c:?}");
    }

    #[test]
    fn a_row_wider_than_the_image_takes_two_and_far_groups_are_visited_nearest_first() {
        let fov = Fov::default();
        let mut targets: Vec<Point> = (0..4)
            .map(|i| Point::new(0.30 + 0.1 * i as f64, -0.40))
            .collect();
        targets.push(Point::new(0.55, 0.40));
        let views = plan(&targets, Point::new(0.3, -0.3), &fov, &free());
        assert_eq!(views.len(), 3, "{views:?}");
        let all: usize = views.iter().map(|v| v.covers.len()).sum();
        assert!(all >= 5);
        // The lone far target comes last: the row is nearer the start.
        assert_eq!(views[2].covers, vec![4]);
        for v in &views {
            for &i in &v.covers {
                assert!(fov.covers(v.pose, targets[i]));
            }
        }
    }

    #[test]
    fn poses_stay_within_reach() {
        let fov = Fov::default();
        let robot = RobotSpec {
            id: "r".into(),
            base: Point::default(),
            reach: Some(0.5),
        };
        // Just beyond reach, but within the image from the nearest reachable pose.
        let targets = [Point::new(0.55, 0.0), Point::new(2.0, 0.0)];
        let views = plan(&targets, Point::default(), &fov, &robot);
        assert_eq!(views.len(), 1, "the far one cannot be shown at all");
        assert!(views[0].pose.distance(Point::default()) <= 0.5 + 1e-9);
        assert_eq!(views[0].covers, vec![0]);
    }

    #[test]
    fn nearest_neighbour_visits_in_a_short_order() {
        let v = |x: f64| View {
            pose: Point::new(x, 0.0),
            covers: vec![],
        };
        let order = nearest_neighbour(vec![v(3.0), v(1.0), v(2.0)], Point::default());
        let xs: Vec<f64> = order.iter().map(|v| v.pose.x).collect();
        assert_eq!(xs, [1.0, 2.0, 3.0]);
    }

    /// [`shy`] with the margin `memory` uses and no bound on the slide.
    fn shy_anywhere(pose: Point, keep: &[Point], avoid: &[Point]) -> Point {
        shy(
            pose,
            keep,
            avoid,
            0.17,
            f64::INFINITY,
            &Fov::default(),
            &free(),
        )
    }

    #[test]
    fn shy_slides_away_from_a_hand_and_keeps_what_it_must_show() {
        let fov = Fov::default();
        // The bundled stamping stations, 0.12 m apart: station-1 to show, a hand at
        // station-2.
        let keep = [Point::new(0.55, -0.06)];
        let hand = [Point::new(0.55, 0.06)];
        let pose = shy_anywhere(keep[0], &keep, &hand);
        assert!(fov.covers(pose, keep[0]), "{pose:?}");
        assert!(pose.distance(hand[0]) >= 0.17 - 1e-9, "{pose:?}");
        // Clear already, or nothing to avoid: unmoved.
        let far = [Point::new(2.0, 2.0)];
        assert_eq!(shy_anywhere(keep[0], &keep, &far), keep[0]);
        assert_eq!(shy_anywhere(keep[0], &keep, &[]), keep[0]);
    }

    #[test]
    fn shy_stays_put_when_getting_clear_takes_a_longer_slide_than_allowed() {
        let fov = Fov::default();
        // The bundled pallet: pallet-2 to show, hands may come to pallet-1 and pallet-4.
        let keep = [Point::new(0.55, 0.05)];
        let hands = [Point::new(0.55, -0.05), Point::new(0.65, 0.05)];
        let free_slide = shy_anywhere(keep[0], &keep, &hands);
        let slide = free_slide.distance(keep[0]);
        assert!(slide > 0.05, "{free_slide:?}");
        // Not even part of the way when the slide is longer than allowed.
        let short = shy(keep[0], &keep, &hands, 0.17, slide - 0.01, &fov, &free());
        assert_eq!(short, keep[0]);
        // All of it when it is not.
        let enough = shy(keep[0], &keep, &hands, 0.17, slide + 0.01, &fov, &free());
        assert_eq!(enough, free_slide);
    }

    #[test]
    fn shy_gets_as_far_as_the_view_allows_when_it_cannot_get_clear() {
        let fov = Fov::default();
        // Two positions to show, a hand between them: any pose showing both is near it.
        let keep = [Point::new(0.0, 0.0), Point::new(0.2, 0.0)];
        let hand = [Point::new(0.1, 0.0)];
        let pose = shy_anywhere(Point::new(0.1, 0.0), &keep, &hand);
        assert!(keep.iter().all(|&k| fov.covers(pose, k)), "{pose:?}");
        assert!(
            (pose.distance(hand[0]) - 0.02f64.hypot(fov.half_y)).abs() < 1e-9,
            "{pose:?}"
        );
    }

    #[test]
    fn shy_keeps_two_positions_exactly_one_window_apart_in_view() {
        // The bundled assembly fixtures, 0.16 m apart: only y = 0 shows both.
        let fov = Fov::default();
        let keep = [Point::new(0.55, -0.08), Point::new(0.55, 0.08)];
        let hand = [Point::new(0.45, 0.0)];
        let pose = shy_anywhere(Point::new(0.55, 0.0), &keep, &hand);
        assert!(keep.iter().all(|&k| fov.covers(pose, k)), "{pose:?}");
        assert!(pose.distance(hand[0]) >= 0.17 - 1e-9, "{pose:?}");
    }

    #[test]
    fn positions_exactly_one_window_apart_fit_together_and_no_further() {
        let fov = Fov::default();
        // Exactly the window's 0.24 m x 0.16 m apart as a model writes them, though
        // 0.34 - 0.1 and 0.11 + 0.05 come out a hair larger in floating point.
        let a = Point::new(0.1, -0.05);
        let b = Point::new(0.34, 0.11);
        assert!(fov.fit_together(a, b) && fov.fit_together(b, a));
        assert!(!fov.fit_together(a, Point::new(b.x + 0.001, 0.2)));
        assert!(!fov.fit_together(a, Point::new(0.1, b.y + 0.001)));
    }

    #[test]
    fn widen_also_shows_what_fits_and_keeps_what_it_must() {
        // The bundled assembly fixtures: fixture-1 must be shown, fixture-2 fits as well,
        // a tray place 0.5 m away does not.
        let fov = Fov::default();
        let keep = [Point::new(0.55, -0.08)];
        let also = [Point::new(0.55, 0.08), Point::new(0.3, 0.4)];
        let (pose, shown) = widen(Point::new(0.55, -0.08), &keep, &also, &fov, &free());
        assert!(
            fov.covers(pose, keep[0]) && fov.covers(pose, also[0]),
            "{pose:?}"
        );
        assert_eq!(shown, vec![keep[0], also[0]]);
    }

    #[test]
    fn widen_leaves_the_pose_alone_when_nothing_more_fits() {
        let fov = Fov::default();
        let keep = [Point::new(0.3, -0.4)];
        let also = [Point::new(0.3, 0.4)];
        let pose = Point::new(0.31, -0.4);
        assert_eq!(
            widen(pose, &keep, &also, &fov, &free()),
            (pose, keep.to_vec())
        );
    }

    #[test]
    fn the_next_pallet_place_is_imaged_from_where_the_last_place_left_the_arm() {
        // The bundled palletizing example: the arm has put a bottle on pallet-2, the next
        // bottle goes on pallet-4, and its grasp is at bottle-in-4.
        let fov = Fov::default();
        let (arm, pallet_4, grasp) = (
            Point::new(0.55, 0.05),
            Point::new(0.65, 0.05),
            Point::new(0.60, -0.40),
        );
        let pose = on_the_way(pallet_4, &[pallet_4], arm, grasp, &fov, &free());
        assert!(fov.covers(pose, pallet_4), "{pose:?}");
        // On the straight way: no detour at all, where the centred image cost 0.1 m.
        assert!(
            (way(arm, pose, grasp) - arm.distance(grasp)).abs() < 2e-3,
            "{pose:?}"
        );
        assert!(way(arm, pallet_4, grasp) - way(arm, pose, grasp) > 0.09);
    }

    #[test]
    fn off_the_straight_way_the_image_is_taken_from_the_nearest_edge_of_its_window() {
        // The assembly trays: a cap place to show, far from the way between two fixtures.
        let fov = Fov::default();
        let cap = Point::new(0.50, 0.45);
        let (from, to) = (Point::new(0.55, -0.08), Point::new(0.55, 0.08));
        let pose = on_the_way(cap, &[cap], from, to, &fov, &free());
        assert!(fov.covers(pose, cap), "{pose:?}");
        // The bottom edge of its window (y = 0.45 - half_y), on the line between them.
        assert!((pose.y - (0.45 - fov.half_y)).abs() < 1e-3, "{pose:?}");
        assert!((pose.x - 0.55).abs() < 1e-3, "{pose:?}");
    }

    #[test]
    fn an_image_that_cannot_show_its_places_or_be_reached_is_not_moved() {
        let fov = Fov::default();
        let pose = Point::new(0.3, 0.0);
        let apart = [Point::new(0.0, 0.0), Point::new(0.6, 0.0)];
        let (from, to) = (Point::new(0.3, -1.0), Point::new(0.3, 1.0));
        assert_eq!(on_the_way(pose, &apart, from, to, &fov, &free()), pose);
        assert_eq!(on_the_way(pose, &[], from, to, &fov, &free()), pose);
        // The best pose lies beyond the reach of an arm at the origin.
        let short = RobotSpec {
            id: "r".into(),
            base: Point::default(),
            reach: Some(0.5),
        };
        let keep = [Point::new(0.45, 0.0)];
        let (from, to) = (Point::new(0.45, 0.0), Point::new(2.0, 0.0));
        assert_eq!(on_the_way(keep[0], &keep, from, to, &fov, &short), keep[0]);
    }

    proptest::proptest! {
        /// Wherever the camera comes from and goes, the slid pose shows what it must, and
        /// its way is never longer than through the pose it was given, nor longer than
        /// the best of a fine grid over the window (less the rounding to the millimetre).
        #[test]
        fn on_the_way_shows_what_it_must_on_a_way_no_longer_than_any(
            kx in -1.0f64..1.0, ky in -1.0f64..1.0,
            spread in proptest::collection::vec((-0.1f64..0.1, -0.07f64..0.07), 0..3),
            fx in -1.0f64..1.0, fy in -1.0f64..1.0,
            tx in -1.0f64..1.0, ty in -1.0f64..1.0,
        ) {
            let fov = Fov::default();
            let mut keep = vec![Point::new(kx, ky)];
            keep.extend(spread.iter().map(|&(dx, dy)| Point::new(kx + dx, ky + dy)));
            let (from, to) = (Point::new(fx, fy), Point::new(tx, ty));
            let Some(w) = Window::showing(&keep, &fov) else {
                return Ok(());
            };
            let pose = Point::new((w.x0 + w.x1) / 2.0, (w.y0 + w.y1) / 2.0);
            let p = on_the_way(pose, &keep, from, to, &fov, &free());
            proptest::prop_assert!(keep.iter().all(|&k| fov.covers(p, k)), "{:?}", p);
            proptest::prop_assert!(way(from, p, to) <= way(from, pose, to) + 1e-9);
            let mut best = f64::INFINITY;
            for i in 0..=100 {
                for j in 0..=100 {
                    let q = Point::new(
                        w.x0 + (w.x1 - w.x0) * i as f64 / 100.0,
                        w.y0 + (w.y1 - w.y0) * j as f64 / 100.0,
                    );
                    best = best.min(way(from, q, to));
                }
            }
            proptest::prop_assert!(way(from, p, to) <= best + 2e-3, "{:?} {} {}", p, way(from, p, to), best);
        }
    }
}
