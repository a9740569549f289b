//! Plane geometry in the local frame: vectors, segments, distances.
//!
//! # Units
//! Coordinates are nautical miles, x east and y north.

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A point or displacement in the local plane, in Nm (x east, y north).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vec2 {
    /// East component, Nm.
    pub x: f64,
    /// North component, Nm.
    pub y: f64,
}

impl Vec2 {
    /// The origin.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    /// A vector from its east and north components.
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    /// Dot product.
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z component of the cross product: positive when `o` is counter-clockwise of `self`.
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Squared length (`_2` means squared, as in rstar).
    pub fn norm_2(self) -> f64 {
        self.dot(self)
    }
    /// Length. (A plain square root: `hypot`'s overflow care costs several times more,
    /// and validated scenarios keep coordinates far from overflow.)
    pub fn norm(self) -> f64 {
        self.norm_2().sqrt()
    }
    /// Distance to another point.
    pub fn distance(self, o: Vec2) -> f64 {
        (self - o).norm()
    }
    /// Squared distance to another point.
    pub fn distance_2(self, o: Vec2) -> f64 {
        (self - o).norm_2()
    }
    /// This vector scaled to length 1, or `None` for a (near) zero vector.
    pub fn normalized(self) -> Option<Vec2> {
        let n = self.norm();
        (n > 1e-300 && n.is_finite()).then(|| self * (1.0 / n))
    }
    /// The vector turned 90° counter-clockwise.
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }
    /// True when both components are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl AddAssign for Vec2 {
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl From<[f64; 2]> for Vec2 {
    fn from(a: [f64; 2]) -> Self {
        Vec2::new(a[0], a[1])
    }
}
impl From<Vec2> for [f64; 2] {
    fn from(v: Vec2) -> Self {
        [v.x, v.y]
    }
}

/// The point of segment `a`–`b` closest to `p`.
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let ab = b - a;
    let l2 = ab.norm_2();
    if l2 <= 0.0 {
        return a;
    }
    let t = ((p - a).dot(ab) / l2).clamp(0.0, 1.0);
    a + ab * t
}

/// Distance from point `p` to segment `a`–`b`.
pub fn point_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    p.distance(closest_on_segment(p, a, b))
}

/// The exact orientation of `p`, `q`, `r` (counter-clockwise: `r` left of `p`→`q`), by
/// `geo`'s robust predicate: the sign is right even when the rounded cross product is 0 or
/// has the wrong sign, which a zero safety distance would otherwise rest on.
pub fn orientation(p: Vec2, q: Vec2, r: Vec2) -> geo::kernels::Orientation {
    use geo::kernels::{Kernel, RobustKernel};
    let c = |v: Vec2| geo::Coord { x: v.x, y: v.y };
    RobustKernel::orient2d(c(p), c(q), c(r))
}

/// True when segments `a`–`b` and `c`–`d` share at least one point (touching counts),
/// decided with exact orientations ([`orientation`]).
pub fn segments_intersect(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    use geo::kernels::Orientation::{Clockwise, Collinear, CounterClockwise};
    let (d1, d2) = (orientation(a, b, c), orientation(a, b, d));
    let (d3, d4) = (orientation(c, d, a), orientation(c, d, b));
    let opposite = |x, y| {
        matches!(
            (x, y),
            (Clockwise, CounterClockwise) | (CounterClockwise, Clockwise)
        )
    };
    if opposite(d1, d2) && opposite(d3, d4) {
        return true;
    }
    let on = |p: Vec2, q: Vec2, r: Vec2, o| {
        o == Collinear
            && r.x >= p.x.min(q.x)
            && r.x <= p.x.max(q.x)
            && r.y >= p.y.min(q.y)
            && r.y <= p.y.max(q.y)
    };
    on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4)
}

/// True when segment `a`–`b` meets the box `lo`–`hi` (Liang–Barsky clipping).
pub(crate) fn segment_meets_box(a: Vec2, b: Vec2, lo: Vec2, hi: Vec2) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, dp, l, h) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
        if dp == 0.0 {
            if p < l || p > h {
                return false;
            }
        } else {
            let (mut ta, mut tb) = ((l - p) / dp, (h - p) / dp);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
            }
            t0 = t0.max(ta);
            t1 = t1.min(tb);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Length of the polyline through `points`, Nm (0 for fewer than two).
pub fn polyline_length_nm(points: &[Vec2]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Distance between segments `a`–`b` and `c`–`d` (0 when they cross).
pub fn segment_segment_distance(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// The Douglas–Peucker simplification of `points` (a polyline, or a ring when `closed`):
/// a subset of its vertices, in order, such that every vertex left out lies within
/// `tolerance_nm` of the simplified line between the kept ones on either side of it (so
/// each dropped stretch lies within the tolerance of its chord: the two lines are within
/// the tolerance of each other, both ways). The ends of a polyline are kept; a ring is
/// split at its first vertex and the vertex half way round, which are kept.
pub fn simplify(points: &[Vec2], tolerance_nm: f64, closed: bool) -> Vec<Vec2> {
    let n = points.len();
    if n <= 2 || tolerance_nm.is_nan() || tolerance_nm < 0.0 {
        return points.to_vec();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    if closed {
        // A ring is walked as two polylines, the second back to its first vertex. They are
        // independent: a large ring's run on two threads.
        keep[n / 2] = true;
        let (first, second) = keep.split_at_mut(n / 2);
        let mut a = move || douglas_peucker(points, 0, n / 2, tolerance_nm, first, 0);
        let mut b = move || douglas_peucker(points, n / 2, n, tolerance_nm, second, n / 2);
        if n >= SIMPLIFY_PARALLEL_POINTS {
            crate::parallel::join(a, b);
        } else {
            a();
            b();
        }
    } else {
        keep[n - 1] = true;
        douglas_peucker(points, 0, n - 1, tolerance_nm, &mut keep, 0);
    }
    points
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect()
}

/// Rings of at least this many points are simplified on two threads ([`simplify`]); a
/// 10⁶-vertex coast's coarse outline took about 80 ms on one.
pub const SIMPLIFY_PARALLEL_POINTS: usize = 1 << 17;

/// Marks in `keep` (whose entry 0 is point `offset`) the points of the stretch `i..=j` of
/// `points` (taken modulo its length, a ring's last stretch ending at its first point)
/// that the Douglas–Peucker simplification keeps, the ends excepted.
fn douglas_peucker(
    points: &[Vec2],
    i: usize,
    j: usize,
    tolerance_nm: f64,
    keep: &mut [bool],
    offset: usize,
) {
    let n = points.len();
    let at = |i: usize| points[i % n];
    let mut stack = vec![(i, j)];
    while let Some((i, j)) = stack.pop() {
        let (a, b) = (at(i), at(j));
        // The farthest point by its squared distance: the same order without a square
        // root per point.
        let mut far = (0.0, 0);
        for k in i + 1..j {
            let p = at(k);
            let d2 = (p - closest_on_segment(p, a, b)).norm_2();
            if d2 > far.0 {
                far = (d2, k);
            }
        }
        if far.0.sqrt() > tolerance_nm {
            keep[far.1 - offset] = true;
            stack.push((i, far.1));
            stack.push((far.1, j));
        }
    }
}

/// True when the closed boxes `lo..hi` and `lo2..hi2` share a point (as an R-tree's
/// envelope query meets them).
#[inline]
pub(crate) fn boxes_meet(lo: Vec2, hi: Vec2, lo2: Vec2, hi2: Vec2) -> bool {
    lo.x <= hi2.x && lo2.x <= hi.x && lo.y <= hi2.y && lo2.y <= hi.y
}

/// The runs of consecutive edges of `points` (a ring when `closed`, else an open
/// polyline) whose boxes meet the box `lo`–`hi` (as an R-tree's envelope query finds
/// them), each as its points, in the order of the edges; a ring whose every edge meets the
/// box comes back to its first point. A scan of the points: a coast of 10⁶ vertices costs
/// a few milliseconds, where joining the edges found by the tree took a hash map of them.
pub(crate) fn runs_near(points: &[Vec2], closed: bool, lo: Vec2, hi: Vec2) -> Vec<Vec<Vec2>> {
    let n = points.len();
    let edges = if closed { n } else { n.saturating_sub(1) };
    let edge = |k: usize| (points[k], points[if k + 1 == n { 0 } else { k + 1 }]);
    let meets = |k: usize| {
        let (a, b) = edge(k);
        boxes_meet(
            Vec2::new(a.x.min(b.x), a.y.min(b.y)),
            Vec2::new(a.x.max(b.x), a.y.max(b.y)),
            lo,
            hi,
        )
    };
    let inside: Vec<bool> = (0..edges).map(meets).collect();
    if closed && edges > 0 && inside.iter().all(|&m| m) {
        let mut ring = points.to_vec();
        ring.push(points[0]);
        return vec![ring];
    }
    // A ring is walked from an edge that does not meet the box, so that no run is cut
    // where the ring closes.
    let first = if closed {
        inside.iter().position(|&m| !m).unwrap_or(0)
    } else {
        0
    };
    let mut out = Vec::new();
    let mut run: Vec<Vec2> = Vec::new();
    for j in 0..edges {
        let k = (first + j) % edges;
        if inside[k] {
            let (a, b) = edge(k);
            if run.is_empty() {
                run.push(a);
            }
            run.push(b);
        } else if !run.is_empty() {
            out.push(std::mem::take(&mut run));
        }
    }
    if !run.is_empty() {
        out.push(run);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_to_segment() {
        let a = Vec2::new(0.0, 0.0);
        let b = Vec2::new(2.0, 0.0);
        assert_eq!(point_segment_distance(Vec2::new(1.0, 3.0), a, b), 3.0);
        assert_eq!(point_segment_distance(Vec2::new(5.0, 4.0), a, b), 5.0);
        assert_eq!(point_segment_distance(Vec2::new(1.0, 0.0), a, a), 1.0);
    }

    #[test]
    fn crossing_and_parallel_segments() {
        let o = Vec2::ZERO;
        assert!(segments_intersect(
            o,
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(2.0, 0.0)
        ));
        assert!(!segments_intersect(
            o,
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0)
        ));
        assert_eq!(
            segment_segment_distance(
                o,
                Vec2::new(1.0, 0.0),
                Vec2::new(0.0, 1.0),
                Vec2::new(1.0, 1.0)
            ),
            1.0
        );
        // Collinear and touching.
        assert!(segments_intersect(
            o,
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0)
        ));
    }

    #[test]
    fn touching_segments_are_found_where_rounding_would_miss_them() {
        // c lies exactly on a–b, though (b − a) × (c − a) rounds to a non-zero value.
        let a = Vec2::new(0.1, 0.1);
        let b = Vec2::new(0.7, 0.3);
        let c = Vec2::new(0.4, 0.2);
        let d = Vec2::new(0.4, 5.0);
        assert_eq!(
            orientation(a, b, c),
            geo::kernels::Orientation::Collinear,
            "0.4, 0.2 is on the line through 0.1, 0.1 and 0.7, 0.3 only if exact"
        );
        assert!(segments_intersect(a, b, c, d));
        assert_eq!(segment_segment_distance(a, b, c, d), 0.0);
    }

    /// Every vertex left out is within the tolerance of the simplified line, the ends
    /// (a ring's first and half-way vertex) are kept, and a wavy line loses most vertices.
    #[test]
    fn simplify_keeps_every_dropped_vertex_within_the_tolerance() {
        for closed in [false, true] {
            let pts: Vec<Vec2> = (0..2000)
                .map(|k| {
                    let t = k as f64 * 0.01;
                    Vec2::new(t, (7.0 * t).sin() * 0.3 + (131.0 * t).sin() * 0.004)
                })
                .collect();
            let tol = 0.01;
            let s = simplify(&pts, tol, closed);
            assert!(s.len() < 300 && s.len() > 10, "{}", s.len());
            assert_eq!(s[0], pts[0]);
            let end = if closed { pts[1000] } else { pts[1999] };
            assert!(s.contains(&end));
            let lines: Vec<(Vec2, Vec2)> = s
                .windows(2)
                .map(|w| (w[0], w[1]))
                .chain(closed.then(|| (s[s.len() - 1], s[0])))
                .collect();
            for p in &pts {
                let d = lines
                    .iter()
                    .map(|&(a, b)| point_segment_distance(*p, a, b))
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= tol, "{p:?} {d}");
            }
        }
        assert_eq!(
            simplify(&[Vec2::ZERO, Vec2::new(1.0, 0.0)], 0.1, false).len(),
            2
        );
    }

    proptest::proptest! {
        /// The runs cover exactly the edges whose boxes meet the box (an R-tree of the
        /// edges finds the same), each edge once, in runs of consecutive edges.
        #[test]
        fn runs_near_are_the_edges_an_envelope_query_finds(
            pts in proptest::collection::vec((-10.0..10.0f64, -10.0..10.0f64), 2..40),
            closed: bool,
            (cx, cy, r) in (-10.0..10.0f64, -10.0..10.0f64, 0.0..12.0f64),
        ) {
            use rstar::{AABB, RTree, RTreeObject};
            let points: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
            let n = points.len();
            let edges = if closed { n } else { n - 1 };
            let edge = |k: usize| (points[k], points[(k + 1) % n]);
            struct E(Vec2, Vec2);
            impl RTreeObject for E {
                type Envelope = AABB<[f64; 2]>;
                fn envelope(&self) -> Self::Envelope {
                    AABB::from_corners([self.0.x, self.0.y], [self.1.x, self.1.y])
                }
            }
            let tree = RTree::bulk_load((0..edges).map(|k| E(edge(k).0, edge(k).1)).collect());
            let env = AABB::from_corners([cx - r, cy - r], [cx + r, cy + r]);
            let mut want: Vec<(Vec2, Vec2)> =
                tree.locate_in_envelope_intersecting(&env).map(|e| (e.0, e.1)).collect();
            let (lo, hi) = (Vec2::new(cx - r, cy - r), Vec2::new(cx + r, cy + r));
            let runs = runs_near(&points, closed, lo, hi);
            let mut got: Vec<(Vec2, Vec2)> =
                runs.iter().flat_map(|run| run.windows(2).map(|w| (w[0], w[1]))).collect();
            let key = |e: &(Vec2, Vec2)| (e.0.x, e.0.y, e.1.x, e.1.y);
            want.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
            got.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
            proptest::prop_assert_eq!(&got, &want);
            // Runs are separated by an edge that does not meet the box: no two runs join.
            if runs.len() > 1 {
                for (i, a) in runs.iter().enumerate() {
                    for b in &runs[i + 1..] {
                        proptest::prop_assert!(a.last() != b.first() && a.first() != b.last());
                    }
                }
            }
        }
    }

    #[test]
    fn a_large_ring_simplified_on_two_threads_is_simplified_as_on_one() {
        // A wobbly circle of more than SIMPLIFY_PARALLEL_POINTS points.
        let n = SIMPLIFY_PARALLEL_POINTS + 11;
        let ring: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                let r = 40.0 + 0.3 * (37.0 * t).sin() + 0.05 * (911.0 * t).cos();
                Vec2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        let tolerance = 0.02;
        let got = simplify(&ring, tolerance, true);
        // The one-thread walk of both halves, the oracle.
        let mut keep = vec![false; n];
        keep[0] = true;
        keep[n / 2] = true;
        douglas_peucker(&ring, 0, n / 2, tolerance, &mut keep, 0);
        douglas_peucker(&ring, n / 2, n, tolerance, &mut keep, 0);
        let want: Vec<Vec2> = ring
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(p, _)| *p)
            .collect();
        assert_eq!(got, want);
        assert!(got.len() > 100 && got.len() < n / 10, "{}", got.len());
        // Every point left out is within the tolerance of the chord that replaced it.
        let kept: Vec<usize> = (0..n).filter(|&k| keep[k]).chain([n]).collect();
        for w in kept.windows(2) {
            let (a, b) = (ring[w[0]], ring[w[1] % n]);
            for p in &ring[w[0] + 1..w[1]] {
                assert!(point_segment_distance(*p, a, b) <= tolerance);
            }
        }
    }
}
