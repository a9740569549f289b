//! Geometry for drawing: boxes, rings in Nm, polygon offsets, clipping to the view and
//! marching-squares contours.
//!
//! # Units
//! Everything here is in Nm (x east, y north) unless a name says `px`.

use seafield::{Polygon, Vec2};
use std::collections::HashMap;

/// An axis-aligned box, Nm. An empty box has `min > max`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BBox {
    pub min: Vec2,
    pub max: Vec2,
}

impl BBox {
    pub const EMPTY: BBox = BBox {
        min: Vec2::new(f64::INFINITY, f64::INFINITY),
        max: Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    };

    pub fn from_corners(lo: Vec2, hi: Vec2) -> BBox {
        BBox { min: lo, max: hi }
    }
    pub fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x && self.min.y <= self.max.y)
    }
    /// Adds a point; non-finite points are ignored.
    pub fn add(&mut self, p: Vec2) {
        if p.is_finite() {
            self.min = Vec2::new(self.min.x.min(p.x), self.min.y.min(p.y));
            self.max = Vec2::new(self.max.x.max(p.x), self.max.y.max(p.y));
        }
    }
    pub fn add_box(&mut self, b: BBox) {
        if !b.is_empty() {
            self.add(b.min);
            self.add(b.max);
        }
    }
    pub fn expand(&self, d: f64) -> BBox {
        BBox {
            min: self.min - Vec2::new(d, d),
            max: self.max + Vec2::new(d, d),
        }
    }
    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }
    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }
    pub fn center(&self) -> Vec2 {
        (self.min + self.max) * 0.5
    }
    pub fn intersects(&self, o: &BBox) -> bool {
        !self.is_empty()
            && !o.is_empty()
            && self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }
    pub fn intersection(&self, o: &BBox) -> BBox {
        BBox {
            min: Vec2::new(self.min.x.max(o.min.x), self.min.y.max(o.min.y)),
            max: Vec2::new(self.max.x.min(o.max.x), self.max.y.min(o.max.y)),
        }
    }
    pub fn contains(&self, p: Vec2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

/// Number of vertices for a circle of `radius_px` pixels: chords of about 3 px.
pub(crate) fn circle_segments(radius_px: f64) -> usize {
    let n = (std::f64::consts::TAU * radius_px.max(0.0) / 3.0).ceil();
    if n.is_finite() {
        (n as usize).clamp(12, 240)
    } else {
        12
    }
}

/// A circle as a closed ring (first vertex not repeated), counter-clockwise.
pub(crate) fn circle_ring(center: Vec2, radius: f64, segments: usize) -> Vec<Vec2> {
    (0..segments)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / segments as f64;
            center + Vec2::new(a.cos(), a.sin()) * radius
        })
        .collect()
}

/// The outline of a counter-clockwise polygon grown by `d` (its Minkowski sum with a disc):
/// every edge shifted outwards, convex corners rounded with arcs of at most `max_step_rad`
/// per chord, reflex corners mitred. `None` when that outline crosses itself (a bay or a
/// channel narrower than 2·d), where only a sampled contour is right.
pub(crate) fn offset_polygon(vertices: &[Vec2], d: f64, max_step_rad: f64) -> Option<Vec<Vec2>> {
    let n = vertices.len();
    if n < 3 || d <= 0.0 {
        return None;
    }
    let normal = |i: usize| -> Option<Vec2> {
        let e = vertices[(i + 1) % n] - vertices[i];
        e.normalized().map(|u| Vec2::new(u.y, -u.x))
    };
    let normals: Vec<Vec2> = (0..n).map(normal).collect::<Option<Vec<_>>>()?;
    let mut out = Vec::with_capacity(n * 4);
    for i in 0..n {
        // Corner at vertex i between edge i-1 (incoming) and edge i (outgoing).
        let v = vertices[i];
        let n1 = normals[(i + n - 1) % n];
        let n2 = normals[i];
        let turn = n1.cross(n2);
        let dot = n1.dot(n2).clamp(-1.0, 1.0);
        if turn > 1e-12 {
            // Convex: arc from n1 to n2 counter-clockwise.
            let a0 = n1.y.atan2(n1.x);
            let delta = turn.atan2(dot);
            let steps = (delta / max_step_rad).ceil().max(1.0) as usize;
            for k in 0..=steps {
                let a = a0 + delta * k as f64 / steps as f64;
                out.push(v + Vec2::new(a.cos(), a.sin()) * d);
            }
        } else if turn < -1e-12 {
            // Reflex: the shifted edges meet at the mitre point.
            let m = (n1 + n2) * (d / (1.0 + dot).max(1e-6));
            out.push(v + m);
        } else {
            out.push(v + n2 * d);
        }
    }
    let ring = Polygon::new(out.clone());
    if ring.self_intersection().is_some() {
        return None;
    }
    Some(out)
}

/// Sutherland–Hodgman clipping of a closed ring against a box; the result may be empty.
pub(crate) fn clip_ring(ring: &[Vec2], b: &BBox) -> Vec<Vec2> {
    let mut pts: Vec<Vec2> = ring.to_vec();
    // Each edge of the box: (inside test, intersection of a segment with the line).
    for side in 0..4 {
        if pts.is_empty() {
            break;
        }
        let inside = |p: Vec2| match side {
            0 => p.x >= b.min.x,
            1 => p.x <= b.max.x,
            2 => p.y >= b.min.y,
            _ => p.y <= b.max.y,
        };
        let cut = |p: Vec2, q: Vec2| -> Vec2 {
            let t = match side {
                0 => (b.min.x - p.x) / (q.x - p.x),
                1 => (b.max.x - p.x) / (q.x - p.x),
                2 => (b.min.y - p.y) / (q.y - p.y),
                _ => (b.max.y - p.y) / (q.y - p.y),
            };
            p + (q - p) * t
        };
        let input = std::mem::take(&mut pts);
        let n = input.len();
        for i in 0..n {
            let cur = input[i];
            let prev = input[(i + n - 1) % n];
            match (inside(prev), inside(cur)) {
                (true, true) => pts.push(cur),
                (true, false) => pts.push(cut(prev, cur)),
                (false, true) => {
                    pts.push(cut(prev, cur));
                    pts.push(cur);
                }
                (false, false) => {}
            }
        }
    }
    pts
}

/// Liang–Barsky: the part of segment `a`–`b` inside the box, as parameters `(t0, t1)`.
fn clip_segment(a: Vec2, b: Vec2, bx: &BBox) -> Option<(f64, f64)> {
    let d = b - a;
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-d.x, a.x - bx.min.x),
        (d.x, bx.max.x - a.x),
        (-d.y, a.y - bx.min.y),
        (d.y, bx.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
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
        if t0 > t1 {
            return None;
        }
    }
    Some((t0, t1))
}

/// The parts of a polyline inside a box, each a polyline of at least two points.
pub(crate) fn clip_polyline(points: &[Vec2], b: &BBox) -> Vec<Vec<Vec2>> {
    let mut runs: Vec<Vec<Vec2>> = Vec::new();
    let mut cur: Vec<Vec2> = Vec::new();
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        if !p.is_finite() || !q.is_finite() {
            if cur.len() > 1 {
                runs.push(std::mem::take(&mut cur));
            }
            cur.clear();
            continue;
        }
        match clip_segment(p, q, b) {
            Some((t0, t1)) => {
                let s = p + (q - p) * t0;
                let e = p + (q - p) * t1;
                if cur.is_empty() || t0 > 0.0 {
                    if cur.len() > 1 {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(s);
                }
                cur.push(e);
                if t1 < 1.0 {
                    runs.push(std::mem::take(&mut cur));
                }
            }
            None => {
                if cur.len() > 1 {
                    runs.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        runs.push(cur);
    }
    runs.retain(|r| r.len() > 1);
    runs
}

/// A closed ring's outline clipped to a box, as open polylines.
pub(crate) fn clip_ring_outline(ring: &[Vec2], b: &BBox) -> Vec<Vec<Vec2>> {
    if ring.len() < 2 {
        return Vec::new();
    }
    let mut closed = ring.to_vec();
    closed.push(ring[0]);
    let mut runs = clip_polyline(&closed, b);
    // A ring cut by the box: the last run may continue into the first.
    if runs.len() > 1 {
        let first_start = runs[0][0];
        let last_end = *runs
            .last()
            .and_then(|r| r.last())
            .expect("runs are not empty");
        if first_start == last_end && first_start == closed[0] {
            let first = runs.remove(0);
            runs.last_mut()
                .expect("runs are not empty")
                .extend(first.into_iter().skip(1));
        }
    }
    runs
}

/// Values on a grid of nodes, for contouring. Node `(i, j)` is at `origin + (i·step, j·step)`.
pub(crate) struct NodeGrid {
    pub nx: usize,
    pub ny: usize,
    pub origin: Vec2,
    pub step: Vec2,
    pub values: Vec<f64>,
}

impl NodeGrid {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }
    fn pos(&self, i: usize, j: usize) -> Vec2 {
        self.origin + Vec2::new(i as f64 * self.step.x, j as f64 * self.step.y)
    }

    /// The iso-lines at `level` (marching squares, saddles resolved by the cell mean),
    /// chained into polylines.
    pub fn contours(&self, level: f64) -> Vec<Vec<Vec2>> {
        let (nx, ny) = (self.nx, self.ny);
        if nx < 2 || ny < 2 {
            return Vec::new();
        }
        let nh = (nx - 1) * ny;
        // Edge ids: horizontal edge (i,j)-(i+1,j) is j*(nx-1)+i; vertical edge
        // (i,j)-(i,j+1) is nh + j*nx + i.
        let h_id = |i: usize, j: usize| j * (nx - 1) + i;
        let v_id = |i: usize, j: usize| nh + j * nx + i;
        let mut points: HashMap<usize, Vec2> = HashMap::new();
        let mut segs: Vec<(usize, usize)> = Vec::new();
        let above = |v: f64| v > level;
        let interp = |p: Vec2, q: Vec2, a: f64, b: f64| -> Vec2 {
            let t = if (b - a).abs() > 1e-300 && a.is_finite() && b.is_finite() {
                ((level - a) / (b - a)).clamp(0.0, 1.0)
            } else if a.is_finite() {
                // b is infinite: the crossing is at the finite end's side.
                1.0
            } else {
                0.0
            };
            p + (q - p) * t
        };
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let (va, vb, vc, vd) = (
                    self.at(i, j),
                    self.at(i + 1, j),
                    self.at(i + 1, j + 1),
                    self.at(i, j + 1),
                );
                if va.is_nan() || vb.is_nan() || vc.is_nan() || vd.is_nan() {
                    continue;
                }
                let case = above(va) as u8
                    | (above(vb) as u8) << 1
                    | (above(vc) as u8) << 2
                    | (above(vd) as u8) << 3;
                if case == 0 || case == 15 {
                    continue;
                }
                let (pa, pb, pc, pd) = (
                    self.pos(i, j),
                    self.pos(i + 1, j),
                    self.pos(i + 1, j + 1),
                    self.pos(i, j + 1),
                );
                // Edges: 0 bottom (a-b), 1 right (b-c), 2 top (d-c), 3 left (a-d).
                let mut edge = |e: u8| -> usize {
                    let (id, p) = match e {
                        0 => (h_id(i, j), interp(pa, pb, va, vb)),
                        1 => (v_id(i + 1, j), interp(pb, pc, vb, vc)),
                        2 => (h_id(i, j + 1), interp(pd, pc, vd, vc)),
                        _ => (v_id(i, j), interp(pa, pd, va, vd)),
                    };
                    points.entry(id).or_insert(p);
                    id
                };
                let centre_above = above((va + vb + vc + vd) / 4.0);
                let pairs: &[(u8, u8)] = match case {
                    1 | 14 => &[(3, 0)],
                    2 | 13 => &[(0, 1)],
                    3 | 12 => &[(3, 1)],
                    4 | 11 => &[(1, 2)],
                    6 | 9 => &[(0, 2)],
                    7 | 8 => &[(3, 2)],
                    5 => {
                        if centre_above {
                            &[(0, 1), (3, 2)]
                        } else {
                            &[(3, 0), (1, 2)]
                        }
                    }
                    _ => {
                        // 10
                        if centre_above {
                            &[(3, 0), (1, 2)]
                        } else {
                            &[(0, 1), (3, 2)]
                        }
                    }
                };
                for &(e0, e1) in pairs {
                    let a = edge(e0);
                    let b = edge(e1);
                    if a != b {
                        segs.push((a, b));
                    }
                }
            }
        }
        chain(&segs, &points)
    }
}

/// Joins segments sharing end ids into polylines (open chains first, then loops).
fn chain(segs: &[(usize, usize)], points: &HashMap<usize, Vec2>) -> Vec<Vec<Vec2>> {
    let mut adj: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &(a, b)) in segs.iter().enumerate() {
        adj.entry(a).or_default().push(k);
        adj.entry(b).or_default().push(k);
    }
    let mut used = vec![false; segs.len()];
    let mut out = Vec::new();
    let walk = |start_seg: usize, start_id: usize, used: &mut Vec<bool>| -> Vec<Vec2> {
        let mut line = vec![points[&start_id]];
        let mut seg = start_seg;
        let mut at = start_id;
        loop {
            used[seg] = true;
            let (a, b) = segs[seg];
            let next = if a == at { b } else { a };
            line.push(points[&next]);
            at = next;
            match adj[&at].iter().find(|&&s| !used[s]) {
                Some(&s) => seg = s,
                None => break,
            }
        }
        line
    };
    // Open chains start at ids with one segment.
    let mut ends: Vec<usize> = adj
        .iter()
        .filter(|(_, v)| v.len() == 1)
        .map(|(&id, _)| id)
        .collect();
    ends.sort_unstable();
    for id in ends {
        let s = adj[&id][0];
        if !used[s] {
            out.push(walk(s, id, &mut used));
        }
    }
    for k in 0..segs.len() {
        if !used[k] {
            out.push(walk(k, segs[k].0, &mut used));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_clipping_keeps_the_inside() {
        let b = BBox::from_corners(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
        let ring = [
            Vec2::new(-1.0, 0.5),
            Vec2::new(0.5, -1.0),
            Vec2::new(2.0, 0.5),
            Vec2::new(0.5, 2.0),
        ];
        let c = clip_ring(&ring, &b);
        assert!(c.iter().all(|p| b.expand(1e-12).contains(*p)), "{c:?}");
        assert!(c.len() >= 4);
        let runs = clip_polyline(
            &[
                Vec2::new(-1.0, 0.5),
                Vec2::new(2.0, 0.5),
                Vec2::new(2.0, 0.7),
                Vec2::new(0.5, 0.7),
            ],
            &b,
        );
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![Vec2::new(0.0, 0.5), Vec2::new(1.0, 0.5)]);
        assert_eq!(runs[1], vec![Vec2::new(1.0, 0.7), Vec2::new(0.5, 0.7)]);
    }

    #[test]
    fn convex_offset_is_at_the_distance() {
        let sq = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        let ring = offset_polygon(&sq, 0.5, 0.1).expect("a square offsets cleanly");
        let poly = seafield::Obstacle::Polygon(Polygon::new(sq.to_vec()));
        for p in &ring {
            assert!((poly.clearance_nm(*p) - 0.5).abs() < 1e-9, "{p:?}");
        }
    }

    #[test]
    fn narrow_bay_is_refused() {
        // A U shape with a slot 0.2 wide: offsetting by 0.5 folds over.
        let u = Polygon::new(vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(3.0, 0.0),
            Vec2::new(3.0, 3.0),
            Vec2::new(1.6, 3.0),
            Vec2::new(1.6, 1.0),
            Vec2::new(1.4, 1.0),
            Vec2::new(1.4, 3.0),
            Vec2::new(0.0, 3.0),
        ]);
        assert!(offset_polygon(u.vertices(), 0.5, 0.1).is_none());
        assert!(offset_polygon(u.vertices(), 0.05, 0.1).is_some());
    }

    #[test]
    fn contour_of_a_cone_is_a_closed_circle() {
        let n = 41;
        let step = 0.1;
        let origin = Vec2::new(-2.0, -2.0);
        let mut values = Vec::new();
        for j in 0..n {
            for i in 0..n {
                values.push((origin + Vec2::new(i as f64 * step, j as f64 * step)).norm());
            }
        }
        let g = NodeGrid {
            nx: n,
            ny: n,
            origin,
            step: Vec2::new(step, step),
            values,
        };
        let c = g.contours(1.0);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].first(), c[0].last());
        assert!(c[0].iter().all(|p| (p.norm() - 1.0).abs() < 0.01));
    }
}
