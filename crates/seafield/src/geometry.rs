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
}
