//! Static obstacles (circles and polygons) and their clearance.
//!
//! # Units
//! Coordinates and distances are nautical miles in the local plane (x east, y north).
//! Clearance is the distance from a point or segment to the obstacle's boundary, 0 on or
//! inside it: the paper's ρ, measured to the edge of an obstacle with extent.

use crate::geometry::{Vec2, closest_on_segment, point_segment_distance, segment_segment_distance};

/// A circular obstacle (an islet, a buoy with a keep-off radius).
#[derive(Clone, Debug, PartialEq)]
pub struct Circle {
    /// Centre, Nm.
    pub center: Vec2,
    /// Radius, Nm, `>= 0` (0 is a point obstacle).
    pub radius_nm: f64,
}

/// A simple polygon obstacle (a shoal, a coastline), stored as an open, counter-clockwise ring.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vec2>,
}

impl Polygon {
    /// A polygon from its ring, given open or closed (first vertex repeated) and in either
    /// winding; it is stored open and counter-clockwise. Validity (at least 3 vertices, not
    /// self-intersecting, finite) is checked by [`crate::Scenario::validate`], not here.
    pub fn new(mut vertices: Vec<Vec2>) -> Self {
        if vertices.len() > 1 && vertices.first() == vertices.last() {
            vertices.pop();
        }
        if signed_area(&vertices) < 0.0 {
            vertices.reverse();
        }
        Polygon { vertices }
    }
    /// The vertices, counter-clockwise, open ring.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }
    /// The edges as `(start, end)` pairs, the closing edge included.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| (self.vertices[i], self.vertices[(i + 1) % n]))
    }
    /// Area in Nm² (positive: the ring is counter-clockwise).
    pub fn area_nm2(&self) -> f64 {
        signed_area(&self.vertices)
    }
    /// True when `p` is strictly inside the polygon (even-odd rule).
    pub fn contains(&self, p: Vec2) -> bool {
        let mut inside = false;
        for (a, b) in self.edges() {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }
    /// Finds two non-adjacent edges that cross, as indices of their first vertices.
    pub fn self_intersection(&self) -> Option<(usize, usize)> {
        let v = &self.vertices;
        let n = v.len();
        if n < 4 {
            return None;
        }
        // Edges sorted by their lowest x: a sweep that only compares edges whose x-ranges
        // overlap, so long coastlines stay near O(n log n).
        let mut order: Vec<usize> = (0..n).collect();
        let lo = |i: usize| v[i].x.min(v[(i + 1) % n].x);
        let hi = |i: usize| v[i].x.max(v[(i + 1) % n].x);
        order.sort_by(|&a, &b| lo(a).total_cmp(&lo(b)));
        let mut active: Vec<usize> = Vec::new();
        for &i in &order {
            active.retain(|&j| hi(j) >= lo(i));
            for &j in &active {
                let adjacent = (i + 1) % n == j || (j + 1) % n == i;
                if adjacent {
                    continue;
                }
                if crate::geometry::segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) {
                    return Some((i.min(j), i.max(j)));
                }
            }
            active.push(i);
        }
        None
    }
}

fn signed_area(v: &[Vec2]) -> f64 {
    let n = v.len();
    if n < 3 {
        return 0.0;
    }
    (0..n).map(|i| v[i].cross(v[(i + 1) % n])).sum::<f64>() / 2.0
}

/// A static obstacle.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// A circle: clearance is the distance to the centre minus the radius.
    Circle(Circle),
    /// A polygon: clearance is the distance to the polygon, 0 inside.
    Polygon(Polygon),
}

/// The nearest point of an obstacle to a query point, and the distance to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Clearance in Nm: distance from the query to the obstacle's boundary, 0 inside.
    pub clearance_nm: f64,
    /// The obstacle's point nearest the query (the query itself when inside).
    pub point: Vec2,
}

impl Obstacle {
    /// Clearance from `p` and the obstacle's point nearest to it.
    pub fn nearest(&self, p: Vec2) -> Nearest {
        match self {
            Obstacle::Circle(c) => {
                let d = p - c.center;
                let dist = d.norm();
                if dist <= c.radius_nm {
                    return Nearest {
                        clearance_nm: 0.0,
                        point: p,
                    };
                }
                Nearest {
                    clearance_nm: dist - c.radius_nm,
                    point: c.center + d * (c.radius_nm / dist),
                }
            }
            Obstacle::Polygon(poly) => {
                if poly.contains(p) {
                    return Nearest {
                        clearance_nm: 0.0,
                        point: p,
                    };
                }
                let mut best = Nearest {
                    clearance_nm: f64::INFINITY,
                    point: p,
                };
                for (a, b) in poly.edges() {
                    let q = closest_on_segment(p, a, b);
                    let d = p.distance(q);
                    if d < best.clearance_nm {
                        best = Nearest {
                            clearance_nm: d,
                            point: q,
                        };
                    }
                }
                best
            }
        }
    }

    /// Clearance from point `p` in Nm (0 inside).
    pub fn clearance_nm(&self, p: Vec2) -> f64 {
        self.nearest(p).clearance_nm
    }

    /// Smallest clearance in Nm of any point of segment `a`–`b` (0 when it touches or enters).
    pub fn segment_clearance_nm(&self, a: Vec2, b: Vec2) -> f64 {
        match self {
            Obstacle::Circle(c) => (point_segment_distance(c.center, a, b) - c.radius_nm).max(0.0),
            Obstacle::Polygon(poly) => {
                if poly.contains(a) || poly.contains(b) {
                    return 0.0;
                }
                poly.edges()
                    .map(|(p, q)| segment_segment_distance(a, b, p, q))
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }

    /// Axis-aligned bounds `(min, max)` in Nm.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        match self {
            Obstacle::Circle(c) => {
                let r = Vec2::new(c.radius_nm, c.radius_nm);
                (c.center - r, c.center + r)
            }
            Obstacle::Polygon(p) => {
                let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
                let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
                for v in p.vertices() {
                    lo = Vec2::new(lo.x.min(v.x), lo.y.min(v.y));
                    hi = Vec2::new(hi.x.max(v.x), hi.y.max(v.y));
                }
                (lo, hi)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Obstacle {
        Obstacle::Polygon(Polygon::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 2.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(0.0, 0.0),
        ]))
    }

    #[test]
    fn polygon_is_stored_open_and_counter_clockwise() {
        let Obstacle::Polygon(p) = square() else {
            unreachable!()
        };
        assert_eq!(p.vertices().len(), 4);
        assert!((p.area_nm2() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn circle_clearance_is_distance_to_centre_minus_radius() {
        let c = Obstacle::Circle(Circle {
            center: Vec2::new(1.0, 1.0),
            radius_nm: 0.5,
        });
        let n = c.nearest(Vec2::new(4.0, 5.0));
        assert!((n.clearance_nm - 4.5).abs() < 1e-12);
        assert!((n.point.x - 1.3).abs() < 1e-12 && (n.point.y - 1.4).abs() < 1e-12);
        assert_eq!(c.clearance_nm(Vec2::new(1.2, 1.0)), 0.0);
        assert!(
            (c.segment_clearance_nm(Vec2::new(-3.0, 3.0), Vec2::new(5.0, 3.0)) - 1.5).abs() < 1e-12
        );
    }

    #[test]
    fn polygon_clearance_outside_inside_and_along_a_segment() {
        let s = square();
        assert_eq!(s.clearance_nm(Vec2::new(1.0, 1.0)), 0.0);
        assert!((s.clearance_nm(Vec2::new(5.0, 6.0)) - 5.0).abs() < 1e-12);
        assert!((s.clearance_nm(Vec2::new(1.0, -0.5)) - 0.5).abs() < 1e-12);
        // A segment passing over the square touches it.
        assert_eq!(
            s.segment_clearance_nm(Vec2::new(-1.0, 1.0), Vec2::new(3.0, 1.0)),
            0.0
        );
        assert!(
            (s.segment_clearance_nm(Vec2::new(-1.0, 3.0), Vec2::new(3.0, 3.0)) - 1.0).abs() < 1e-12
        );
    }

    #[test]
    fn bow_tie_is_self_intersecting() {
        let p = Polygon::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 1.0),
        ]);
        assert!(p.self_intersection().is_some());
        let Obstacle::Polygon(sq) = square() else {
            unreachable!()
        };
        assert_eq!(sq.self_intersection(), None);
    }
}
