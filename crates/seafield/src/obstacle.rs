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

/// Two vertices of a polygon ring closer than this fraction of the polygon's extent (the
/// larger side of its bounding box) are the same vertex: the ring keeps one of them.
pub const VERTEX_TOLERANCE_RELATIVE: f64 = 1e-12;

/// A simple polygon obstacle (a shoal, a coastline), stored as an open, counter-clockwise ring.
///
/// It remembers how its ring was written ([`Polygon::written_len`],
/// [`Polygon::written_edge`]) so that errors can speak of the vertices as the user gave them.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vec2>,
    /// For each stored edge `vertices[k] -> vertices[k + 1]`, the index of the edge of the
    /// ring as written (edge `j` joins written vertices `j` and `j + 1`, the last one the
    /// last and the first) that it is.
    written_edges: Vec<usize>,
    written_len: usize,
}

impl Polygon {
    /// A polygon from its ring, given open or closed (first vertex repeated) and in either
    /// winding; it is stored open and counter-clockwise.
    ///
    /// The ring is normalised first: a vertex equal to the one before it (exactly, or within
    /// [`VERTEX_TOLERANCE_RELATIVE`] times the polygon's extent), and vertices at the end
    /// equal to the first (a closed ring), are dropped, so that a repeated vertex is the
    /// same polygon. Collinear vertices are kept. Validity (at least 3 vertices, not
    /// self-intersecting, finite) is checked by [`crate::Scenario::validate`], not here.
    pub fn new(written: Vec<Vec2>) -> Self {
        let written_len = written.len();
        let tolerance = VERTEX_TOLERANCE_RELATIVE * extent(&written);
        let same = |a: Vec2, b: Vec2| a == b || a.distance(b) <= tolerance;
        // Each kept vertex with the last written index of its run of repeats: the edge
        // leaving that index is the one that reaches the next kept vertex.
        let mut kept: Vec<(Vec2, usize)> = Vec::with_capacity(written.len());
        for (j, &v) in written.iter().enumerate() {
            match kept.last_mut() {
                Some((last, end)) if same(*last, v) => *end = j,
                _ => kept.push((v, j)),
            }
        }
        while kept.len() > 1 && same(kept[0].0, kept[kept.len() - 1].0) {
            kept.pop();
        }
        let mut vertices: Vec<Vec2> = kept.iter().map(|(v, _)| *v).collect();
        let mut written_edges: Vec<usize> = kept.iter().map(|(_, end)| *end).collect();
        if signed_area(&vertices) < 0.0 {
            // Reversed, stored edge k joins forward vertices n-1-k and n-2-k: forward edge
            // n-2-k (mod n).
            let n = vertices.len();
            vertices.reverse();
            written_edges = (0..n).map(|k| written_edges[(2 * n - 2 - k) % n]).collect();
        }
        Polygon {
            vertices,
            written_edges,
            written_len,
        }
    }
    /// How many vertices the ring had as written, repeats and a closing vertex included.
    pub fn written_len(&self) -> usize {
        self.written_len
    }
    /// The index of stored edge `k` (from `vertices()[k]` to the next) in the ring as
    /// written, where edge `j` joins written vertices `j` and `j + 1` (the last edge, the
    /// last vertex and the first).
    ///
    /// # Panics
    /// When `k` is not the index of a vertex.
    pub fn written_edge(&self, k: usize) -> usize {
        self.written_edges[k]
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

/// The larger side of the bounding box of the finite points (0 for none).
fn extent(v: &[Vec2]) -> f64 {
    let finite = || v.iter().filter(|p| p.is_finite());
    let lo = finite().fold(Vec2::new(f64::INFINITY, f64::INFINITY), |a, p| {
        Vec2::new(a.x.min(p.x), a.y.min(p.y))
    });
    let hi = finite().fold(Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY), |a, p| {
        Vec2::new(a.x.max(p.x), a.y.max(p.y))
    });
    let e = (hi.x - lo.x).max(hi.y - lo.y);
    if e.is_finite() { e } else { 0.0 }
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

    fn v(points: &[(f64, f64)]) -> Vec<Vec2> {
        points.iter().map(|&(x, y)| Vec2::new(x, y)).collect()
    }

    #[test]
    fn repeated_vertices_are_dropped_before_anything_else() {
        let rect = v(&[(0.0, 0.0), (4.0, 0.0), (4.0, 2.0), (0.0, 2.0)]);
        // Repeated exactly, within the tolerance, several times, and closed: one rectangle.
        for ring in [
            v(&[(0.0, 0.0), (4.0, 0.0), (4.0, 0.0), (4.0, 2.0), (0.0, 2.0)]),
            v(&[(0.0, 0.0), (4.0, 0.0), (4.0, 1e-12), (4.0, 2.0), (0.0, 2.0)]),
            v(&[
                (0.0, 0.0),
                (0.0, 0.0),
                (4.0, 0.0),
                (4.0, 2.0),
                (4.0, 2.0),
                (4.0, 2.0),
                (0.0, 2.0),
            ]),
            v(&[
                (0.0, 0.0),
                (4.0, 0.0),
                (4.0, 2.0),
                (0.0, 2.0),
                (0.0, 0.0),
                (0.0, 0.0),
            ]),
            v(&[
                (0.0, 0.0),
                (4.0, 0.0),
                (4.0, 2.0),
                (0.0, 2.0),
                (0.0, 2.0),
                (1e-12, 0.0),
            ]),
        ] {
            let p = Polygon::new(ring.clone());
            assert_eq!(p.vertices(), &rect[..], "{ring:?}");
            assert_eq!(p.written_len(), ring.len());
            assert_eq!(p.self_intersection(), None, "{ring:?}");
            assert_eq!(p.area_nm2(), 8.0);
        }
        // 1e-9 of the extent is not a repeat: the vertex stays.
        let p = Polygon::new(v(&[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 4e-9),
            (4.0, 2.0),
            (0.0, 2.0),
        ]));
        assert_eq!(p.vertices().len(), 5);
        // The tolerance is relative: a tiny polygon keeps its distinct vertices.
        let p = Polygon::new(v(&[(0.0, 0.0), (1e-13, 0.0), (1e-13, 1e-13)]));
        assert_eq!(p.vertices().len(), 3);
        // Collapsing rings keep what is distinct.
        assert_eq!(Polygon::new(v(&[(1.0, 1.0); 4])).vertices().len(), 1);
        let p = Polygon::new(v(&[(1.0, 1.0), (2.0, 2.0), (2.0, 2.0), (1.0, 1.0)]));
        assert_eq!((p.vertices().len(), p.written_len()), (2, 4));
    }

    #[test]
    fn written_edges_count_the_ring_as_written() {
        // Clockwise with a repeat: stored reversed and without the repeat, yet every stored
        // edge knows its index in the file.
        let p = Polygon::new(v(&[
            (0.0, 0.0),
            (0.0, 2.0),
            (0.0, 2.0),
            (4.0, 2.0),
            (4.0, 0.0),
        ]));
        let written = v(&[(0.0, 0.0), (0.0, 2.0), (0.0, 2.0), (4.0, 2.0), (4.0, 0.0)]);
        assert_eq!(p.vertices().len(), 4);
        for (k, (a, b)) in p.edges().enumerate() {
            let j = p.written_edge(k);
            let (c, d) = (written[j], written[(j + 1) % written.len()]);
            assert!(
                (a, b) == (c, d) || (a, b) == (d, c),
                "edge {k} is written {j}"
            );
        }
        let written_edges: Vec<usize> = (0..4).map(|k| p.written_edge(k)).collect();
        let mut sorted = written_edges.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, [0, 2, 3, 4], "{written_edges:?}");
    }

    #[test]
    fn collinear_vertices_and_shared_vertices() {
        // A straight edge split in two (and in three) is a plain rectangle.
        let p = Polygon::new(v(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (4.0, 0.0),
            (4.0, 2.0),
            (3.0, 2.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]));
        assert_eq!(p.vertices().len(), 7);
        assert_eq!(p.self_intersection(), None);
        assert_eq!(p.area_nm2(), 8.0);
        // A figure eight through one point (two triangles meeting at a vertex) is refused,
        // and so is a plain crossing figure eight, with or without repeats.
        let touching = Polygon::new(v(&[
            (0.0, 0.0),
            (2.0, 1.0),
            (4.0, 0.0),
            (4.0, 2.0),
            (2.0, 1.0),
            (0.0, 2.0),
        ]));
        assert!(touching.self_intersection().is_some());
        let eight = v(&[
            (0.0, 0.0),
            (2.0, 2.0),
            (2.0, 2.0),
            (2.0, 0.0),
            (0.0, 2.0),
            (0.0, 2.0),
            (0.0, 0.0),
        ]);
        let p = Polygon::new(eight.clone());
        let (a, b) = p.self_intersection().expect("a figure eight");
        let mut crossing = [p.written_edge(a), p.written_edge(b)];
        crossing.sort_unstable();
        // Written edges 0 ((0,0)-(2,2)) and 3 ((2,0)-(0,2)) cross at (1, 1).
        assert_eq!(crossing, [0, 3]);
    }
}
