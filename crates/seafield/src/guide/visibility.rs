//! Which edges can be seen: the exact segment test's R-tree selection, wedges of
//! directions (the tangent rule), and the shadows of nearer obstacles.

use std::f64::consts::{PI, TAU};

use rstar::{AABB, RTreeObject, SelectionFunction};

use super::*;
use crate::geometry::{Vec2, closest_on_segment, segment_meets_box, segments_intersect};
use crate::index::{Primitive, Shape};

/// Selects the primitives closer than `clearance` to segment `a`–`b` (of the obstacles
/// kept, when the tree is shared with others).
pub(super) struct SegmentNear<'k> {
    pub(super) a: Vec2,
    pub(super) b: Vec2,
    pub(super) clearance: f64,
    pub(super) slack: f64,
    pub(super) keep: Option<&'k [bool]>,
}

impl SegmentNear<'_> {
    pub(super) fn near_box(&self, env: &AABB<[f64; 2]>) -> bool {
        let grow = self.clearance + self.slack;
        let (lo, hi) = (env.lower(), env.upper());
        segment_meets_box(
            self.a,
            self.b,
            Vec2::new(lo[0] - grow, lo[1] - grow),
            Vec2::new(hi[0] + grow, hi[1] + grow),
        )
    }
}

impl SelectionFunction<Primitive> for SegmentNear<'_> {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        self.near_box(envelope)
    }
    fn should_unpack_leaf(&self, leaf: &Primitive) -> bool {
        if self.keep.is_some_and(|k| !k[leaf.obstacle]) || !self.near_box(&leaf.envelope()) {
            return false;
        }
        // Squared distances decide clear cases; the band around the threshold is left to
        // the primitive's own clearance, which is the reference.
        let (d2, limit) = match leaf.shape {
            Shape::Circle { center, radius_nm } => {
                let q = closest_on_segment(center, self.a, self.b) - center;
                (q.norm_2(), radius_nm + self.clearance)
            }
            Shape::Edge { a, b } => {
                if segments_intersect(self.a, self.b, a, b) {
                    return true;
                }
                let d2 = [
                    closest_on_segment(self.a, a, b) - self.a,
                    closest_on_segment(self.b, a, b) - self.b,
                    closest_on_segment(a, self.a, self.b) - a,
                    closest_on_segment(b, self.a, self.b) - b,
                ]
                .iter()
                .map(|v| v.norm_2())
                .fold(f64::INFINITY, f64::min);
                (d2, self.clearance)
            }
        };
        let l2 = limit * limit;
        if d2 > l2 * (1.0 + 1e-9) + 1e-300 {
            false
        } else if d2 < l2 * (1.0 - 1e-9) {
            true
        } else {
            leaf.segment_clearance_nm(self.a, self.b) < self.clearance
        }
    }
}

/// Selects the vertex groups whose box meets the wedge at `apex` between `lo` and `hi`
/// and whose nearest point to `apex` is in the band `(r_min, r_max]`.
pub(super) struct WedgeNear {
    pub(super) apex: Vec2,
    pub(super) lo: Vec2,
    pub(super) hi: Vec2,
    pub(super) r_min: f64,
    pub(super) r_max: f64,
    /// `(goal, budget)`: only boxes whose nearest distances to the apex and to the goal
    /// add up to at most the budget, Nm (a search for a path within a known length).
    pub(super) ellipse: Option<(Vec2, f64)>,
}

impl WedgeNear {
    /// Squared distances from the apex to the nearest and farthest points of a box.
    pub(super) fn box_distances(&self, l: Vec2, h: Vec2) -> (f64, f64) {
        let near = |lo: f64, hi: f64| {
            if lo > 0.0 {
                lo
            } else if hi < 0.0 {
                -hi
            } else {
                0.0
            }
        };
        let far = |lo: f64, hi: f64| lo.abs().max(hi.abs());
        let (nx, ny) = (near(l.x, h.x), near(l.y, h.y));
        let (fx, fy) = (far(l.x, h.x), far(l.y, h.y));
        (nx * nx + ny * ny, fx * fx + fy * fy)
    }

    pub(super) fn hits(&self, env: &AABB<[f64; 2]>, leaf: bool) -> bool {
        let (l, h) = (env.lower(), env.upper());
        let (bl, bh) = (
            Vec2::new(l[0], l[1]) - self.apex,
            Vec2::new(h[0], h[1]) - self.apex,
        );
        let (near2, far2) = self.box_distances(bl, bh);
        let r_max2 = self.r_max * self.r_max;
        let r_min2 = if self.r_min > 0.0 {
            self.r_min * self.r_min
        } else {
            -1.0
        };
        if near2 > r_max2
            || (if leaf {
                near2 <= r_min2
            } else {
                far2 <= r_min2
            })
        {
            return false;
        }
        if let Some((goal, budget)) = self.ellipse {
            let (gl, gh) = (Vec2::new(l[0], l[1]) - goal, Vec2::new(h[0], h[1]) - goal);
            if near2.sqrt() + self.box_distances(gl, gh).0.sqrt() > budget {
                return false;
            }
        }
        let corners = [bl, Vec2::new(bh.x, bl.y), bh, Vec2::new(bl.x, bh.y)];
        let far = bl.x.abs().max(bh.x.abs()) + bl.y.abs().max(bh.y.abs());
        let slack = 1e-7 * (1.0 + far);
        let mid = self.lo + self.hi;
        let (mut m1, mut m2, mut m3) = (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        for c in corners {
            m1 = m1.max(self.lo.cross(c));
            m2 = m2.max(c.cross(self.hi));
            m3 = m3.max(c.dot(mid));
        }
        if m1 < -slack || m2 < -slack || m3 < -slack {
            return false;
        }
        // The wedge's extent along the axes.
        let axis = |bmin: f64, bmax: f64, a: f64, b: f64| {
            let low = if a < 0.0 || b < 0.0 {
                f64::NEG_INFINITY
            } else {
                0.0
            };
            let high = if a > 0.0 || b > 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            bmax >= low - slack && bmin <= high + slack
        };
        axis(bl.x, bh.x, self.lo.x, self.hi.x) && axis(bl.y, bh.y, self.lo.y, self.hi.y)
    }
}

impl SelectionFunction<BoxEntry> for WedgeNear {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        self.hits(envelope, false)
    }
    fn should_unpack_leaf(&self, leaf: &BoxEntry) -> bool {
        self.hits(&leaf.envelope, true)
    }
}

/// Unit vector at angle `a`.
pub(super) fn dir(a: f64) -> Vec2 {
    let (s, c) = a.sin_cos();
    Vec2::new(c, s)
}

/// Direction of travel, counter-clockwise, along a boundary whose outward normal is at `a`.
pub(super) fn tangent(a: f64) -> Vec2 {
    let (s, c) = a.sin_cos();
    Vec2::new(-s, c)
}

pub(super) fn rotate(v: Vec2, a: f64) -> Vec2 {
    let (s, c) = a.sin_cos();
    Vec2::new(v.x * c - v.y * s, v.x * s + v.y * c)
}

/// True when direction `u` lies in the wedge turning counter-clockwise from `lo` to `hi`
/// (an angle below π), with a small tolerance.
pub(super) fn in_wedge(u: Vec2, lo: Vec2, hi: Vec2, len: f64, eps: f64) -> bool {
    let tol = ANGLE_TOL * len + eps;
    lo.cross(u) >= -tol && u.cross(hi) >= -tol && u.dot(lo + hi) > 0.0
}

/// [`in_wedge`] with the wedge opened by `theta` on both sides.
pub(super) fn in_wedge_widened(
    u: Vec2,
    lo: Vec2,
    hi: Vec2,
    len: f64,
    theta: f64,
    eps: f64,
) -> bool {
    if theta <= 0.0 {
        return in_wedge(u, lo, hi, len, eps);
    }
    let span = lo.cross(hi).atan2(lo.dot(hi));
    if span + 2.0 * theta >= 0.99 * PI {
        return true;
    }
    in_wedge(u, rotate(lo, -theta), rotate(hi, theta), len, eps)
}

/// How much wider the tangent tests are for a start or goal that the approximation may
/// swallow: `depth` bounds how far inside an approximated outline the point can be.
pub(super) fn widening(len: f64, depth: f64) -> f64 {
    if depth <= 0.0 {
        0.0
    } else {
        (depth / len.max(1e-300)).min(1.0).asin()
    }
}

/// Length without `hypot` (which is slow); the magnitudes here never overflow.
pub(super) fn norm(v: Vec2) -> f64 {
    v.norm_2().sqrt()
}

pub(super) fn edge_cost(a: Vec2, b: Vec2) -> u64 {
    (norm(a - b) * MICRO).ceil() as u64
}

/// Occlusion inside a wedge of directions from a point: the wedge is cut into angular
/// bins, and `horizon[b]` is a distance beyond which every direction of bin `b` surely
/// passes through a (true, slightly shrunk) inflated obstacle, so no edge that long in
/// that bin can be safe.
#[derive(Default)]
pub(super) struct Shadow {
    pub(super) lo: Vec2,
    pub(super) span: f64,
    pub(super) width: f64,
    pub(super) horizon: Vec<f64>,
    /// Largest horizon: nothing farther is visible.
    pub(super) max: f64,
    /// Smallest horizon: nothing nearer is hidden.
    pub(super) min: f64,
}

impl Shadow {
    pub(super) fn reset(&mut self, lo: Vec2, span: f64, bins: usize) {
        self.lo = lo;
        self.span = span;
        self.width = span / bins as f64;
        self.horizon.clear();
        self.horizon.resize(bins, f64::INFINITY);
        self.max = f64::INFINITY;
        self.min = f64::INFINITY;
    }

    /// Angle of direction `u` from `lo`, counter-clockwise (in [0, 2π) for a full turn).
    pub(super) fn angle(&self, u: Vec2) -> f64 {
        let a = self.lo.cross(u).atan2(self.lo.dot(u));
        if self.span > PI { a.rem_euclid(TAU) } else { a }
    }

    /// Adds the disc (`center`, `radius`) as an occluder seen from `p`.
    pub(super) fn add(&mut self, p: Vec2, center: Vec2, radius: f64) {
        let v = center - p;
        let (d2, r2) = (v.norm_2(), radius * radius);
        if radius <= 0.0 || d2 <= r2 || self.width <= 0.0 {
            return;
        }
        let d = d2.sqrt();
        // Directions strictly inside the disc's angular interval enter it before the
        // tangent length `t`.
        let half = (radius / d).asin() - 1e-9;
        if half <= 0.0 {
            return;
        }
        let t = (d2 - r2).sqrt();
        let ac = self.angle(v);
        let bins = self.horizon.len() as f64;
        let shifts: &[f64] = if self.span > PI {
            &[-TAU, 0.0, TAU]
        } else {
            &[0.0]
        };
        for &shift in shifts {
            let b0 = ((ac - half + shift) / self.width).ceil().max(0.0);
            let b1 = ((ac + half + shift) / self.width).floor().min(bins);
            let mut b = b0;
            while b < b1 {
                let h = &mut self.horizon[b as usize];
                *h = h.min(t);
                b += 1.0;
            }
        }
    }

    pub(super) fn finish(&mut self) {
        self.max = self.horizon.iter().copied().fold(0.0, f64::max);
        self.min = self.horizon.iter().copied().fold(f64::INFINITY, f64::min);
    }

    /// [`Shadow::hidden`] for direction `u`: no angle (an `atan2`) is needed for a point
    /// nearer than every horizon, which most candidates in open water are.
    pub(super) fn hides(&self, u: Vec2, len: f64) -> bool {
        len > self.min && self.hidden(self.angle(u), len)
    }

    /// True when [`Shadow::hides`] is true of every point within `radius` of `center` as
    /// seen from `p` (a group's vertices, all at `rho` from its centre): one angle for the
    /// group, where its candidates cost a tangent computation and an angle each, and most
    /// groups seen down a long corridor are wholly behind nearer ones. Only for a wedge
    /// below π, and only when every bin the disc's directions (widened by far more than
    /// rounding) can fall in has a horizon nearer than the disc's nearest point.
    pub(super) fn hides_disc(&self, p: Vec2, center: Vec2, radius: f64) -> bool {
        if self.span > PI || self.width <= 0.0 || self.horizon.is_empty() {
            return false;
        }
        let v = center - p;
        let d = norm(v);
        let near = d - radius - 1e-9 * (d + radius);
        if near.is_nan() || near <= self.min || radius >= d {
            return false;
        }
        let half = (radius / d).asin() + 1e-9;
        let ac = self.angle(v);
        let (a0, a1) = (ac - half, ac + half);
        if !(a0 >= 0.0 && a1 < self.span) {
            return false;
        }
        let last = self.horizon.len() - 1;
        let b0 = ((a0 / self.width) as usize).min(last);
        let b1 = ((a1 / self.width) as usize).min(last);
        self.horizon[b0..=b1].iter().all(|&h| near > h)
    }

    /// True when a point at angle `a` and distance `len` is surely hidden.
    pub(super) fn hidden(&self, a: f64, len: f64) -> bool {
        if !(a >= 0.0 && a < self.span) {
            return false;
        }
        let b = ((a / self.width) as usize).min(self.horizon.len() - 1);
        len > self.horizon[b]
    }
}
