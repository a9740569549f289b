//! Static obstacles (circles, polygons with holes, open polylines) and their clearance.
//!
//! # Units
//! Coordinates and distances are nautical miles in the local plane (x east, y north).
//! Clearance is the distance from a point or segment to the obstacle's boundary, 0 on or
//! inside it: the paper's ρ, measured to the edge of an obstacle with extent. A polygon's
//! boundary is its outer ring and every hole's ring; its inside (the solid part) is inside
//! the outer ring and outside every hole, so a point in a hole is water. A polyline has no
//! inside: its clearance is the distance to its segments.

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
    /// The holes, each stored as a hole-less polygon (open, counter-clockwise ring).
    holes: Vec<Polygon>,
    /// For each stored edge `vertices[k] -> vertices[k + 1]`, the index of the edge of the
    /// ring as written (edge `j` joins written vertices `j` and `j + 1`, the last one the
    /// last and the first) that it is.
    written_edges: Vec<usize>,
    written_len: usize,
    /// [`Polygon::self_intersection`] and [`Polygon::rings_crossing`], each computed once:
    /// the rings never change after construction, and a scenario is validated more than
    /// once on its way to the planner (as read, in its frame, by [`crate::Planner::new`]).
    crossings: Memo<Crossings>,
}

/// What the crossing searches of one polygon found.
#[derive(Clone, Debug, Default)]
struct Crossings {
    outer: std::sync::OnceLock<Option<(usize, usize)>>,
    rings: std::sync::OnceLock<Option<RingsCrossing>>,
}

/// Two edges of different rings of a polygon, or of one ring, that share a point, as
/// `(ring, edge)` pairs: ring 0 the outer ring, ring `h + 1` hole `h` (see
/// [`Polygon::rings_crossing`]).
pub type RingsCrossing = ((usize, usize), (usize, usize));

/// A value derived from the rest of a struct, cached: never part of its equality, nor of
/// its debug form.
#[derive(Clone, Default)]
struct Memo<T>(T);

impl<T> std::fmt::Debug for Memo<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("..")
    }
}

impl<T> PartialEq for Memo<T> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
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
            holes: Vec::new(),
            written_edges,
            written_len,
            crossings: Memo::default(),
        }
    }
    /// A polygon with holes: `outer` is the outer ring and each of `holes` a ring inside
    /// it (water inside the island, a lagoon). Every ring is normalised as by
    /// [`Polygon::new`] (open, counter-clockwise, repeats dropped). The solid part is inside
    /// the outer ring and outside every hole. Validity (each hole a simple ring inside the
    /// outer one, no two rings crossing or touching) is checked by
    /// [`crate::Scenario::validate`].
    pub fn with_holes(outer: Vec<Vec2>, holes: Vec<Vec<Vec2>>) -> Self {
        let mut p = Polygon::new(outer);
        p.holes = holes.into_iter().map(Polygon::new).collect();
        p
    }
    /// The holes, each as a hole-less polygon of its ring (open, counter-clockwise; its
    /// [`Polygon::written_edge`] counts the hole's ring as written).
    pub fn holes(&self) -> &[Polygon] {
        &self.holes
    }
    /// Number of boundary edges: the outer ring's and every hole's.
    pub fn edge_count(&self) -> usize {
        self.vertices.len() + self.holes.iter().map(|h| h.vertices.len()).sum::<usize>()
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
    /// The outer ring's vertices, counter-clockwise, open ring.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }
    /// The outer ring's edges as `(start, end)` pairs, the closing edge included: edge `k`
    /// starts at `vertices()[k]`.
    pub fn outer_edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        ring_edges(&self.vertices)
    }
    /// Every boundary edge as `(start, end)` pairs: the outer ring's
    /// ([`Polygon::outer_edges`], in order) then each hole's, closing edges included.
    /// Clearance is the distance to these.
    pub fn edges(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        self.outer_edges()
            .chain(self.holes.iter().flat_map(|h| ring_edges(&h.vertices)))
    }
    /// Area of the solid part in Nm²: the outer ring's (positive, as it is stored
    /// counter-clockwise) less the holes'.
    pub fn area_nm2(&self) -> f64 {
        signed_area(&self.vertices)
            - self
                .holes
                .iter()
                .map(|h| signed_area(&h.vertices))
                .sum::<f64>()
    }
    /// Area inside the outer ring alone, Nm² (positive).
    pub fn outer_area_nm2(&self) -> f64 {
        signed_area(&self.vertices)
    }
    /// True when `p` is strictly inside the solid part: inside the outer ring and outside
    /// every hole (even-odd rule over all the rings).
    pub fn contains(&self, p: Vec2) -> bool {
        let mut inside = ring_contains(&self.vertices, p);
        if inside {
            for h in &self.holes {
                if ring_contains(&h.vertices, p) {
                    inside = !inside;
                }
            }
        }
        inside
    }
    /// True when `p` is strictly inside the outer ring (holes ignored).
    pub fn outer_contains(&self, p: Vec2) -> bool {
        ring_contains(&self.vertices, p)
    }
    /// Finds two non-adjacent edges of the outer ring that cross (or touch), as indices
    /// of their first vertices: the crossing with the lowest first edge, and the lowest
    /// second edge for it. `O(n log n)` for rings whose edges are short beside the ring
    /// (an R-tree of the edges' boxes).
    /// Computed once per polygon (as are [`Polygon::rings_crossing`]'s).
    pub fn self_intersection(&self) -> Option<(usize, usize)> {
        *self.crossings.0.outer.get_or_init(|| {
            first_crossing(&[&self.vertices], &[true]).map(|((_, a), (_, b))| (a, b))
        })
    }
    /// Finds two edges, of the outer ring and the holes taken together, that cross or
    /// touch (edges next to each other in one ring excepted), as `(ring, edge)` pairs, ring
    /// 0 the outer ring and ring `h + 1` hole `h`, edge `k` starting at the ring's vertex
    /// `k`: the crossing with the lowest first edge (in the order of the rings, then the
    /// edges), and the lowest second edge for it. `None` without holes.
    pub fn rings_crossing(&self) -> Option<RingsCrossing> {
        *self.crossings.0.rings.get_or_init(|| {
            if self.holes.is_empty() {
                return None;
            }
            let mut rings: Vec<&[Vec2]> = vec![&self.vertices];
            rings.extend(self.holes.iter().map(|h| h.vertices.as_slice()));
            first_crossing(&rings, &vec![true; rings.len()])
        })
    }
}

/// Consecutive edges of one part grouped into a chain for the crossing search
/// ([`first_crossing`]): the tree holds chains, not edges, so it is this many times smaller.
/// Any count finds the same crossing; 8 is a little faster than 4 or 16 on coasts of 10⁵
/// and 10⁶ vertices.
pub const CROSSING_CHAIN_EDGES: usize = 8;

/// With at least this many chains (about 130 000 edges), the crossing search runs on two
/// threads; below it a thread's start costs more than it saves.
pub const CROSSING_PARALLEL_CHAINS: usize = 16_384;

/// A chain of consecutive edges `start..start + len` of part `part`, with the box of them
/// all, for the crossing search.
#[derive(Clone, Copy, Debug)]
struct Chain {
    part: u32,
    start: u32,
    len: u32,
    /// Index among the chains, in the order of the parts and then the edges.
    id: u32,
    lo: Vec2,
    hi: Vec2,
}

impl rstar::RTreeObject for Chain {
    type Envelope = rstar::AABB<[f64; 2]>;
    // In line in rstar's bulk load, which calls it at every comparison: without it the
    // load of a 10⁶-vertex coast's 125 000 chains took 140–165 ms instead of 28–38 (the
    // instance of the load and this method fell in different code-generation units).
    #[inline]
    fn envelope(&self) -> Self::Envelope {
        rstar::AABB::from_corners([self.lo.x, self.lo.y], [self.hi.x, self.hi.y])
    }
}

/// The first two edges, among the rings (`closed[r]`) or open polylines (`!closed[r]`) of
/// `parts`, that share a point, as `(part, edge)` pairs (edge `k` starts at point `k`),
/// the lower one first; edges next to each other in one part (sharing a point) are not
/// compared. The pair with the lowest first edge (in the order of the parts, then the
/// edges), and for it the lowest second edge.
///
/// Consecutive edges are grouped into chains of [`CROSSING_CHAIN_EDGES`], and the chains'
/// boxes bulk-loaded into an R-tree: each chain is compared with the chains whose boxes
/// meet its own, edge by edge where the edges' boxes meet (two segments that share a point
/// have boxes that share it). `O(n log n)` for parts whose edges are short beside them (a
/// coastline); a chain's crossings are all found before the next chain's, so the search
/// stops at the first chain that has one.
pub(crate) fn first_crossing(parts: &[&[Vec2]], closed: &[bool]) -> Option<RingsCrossing> {
    let edge_count = |r: usize| {
        let n = parts[r].len();
        match (closed[r], n) {
            (true, 0 | 1) => 0,
            (true, _) => n,
            (false, _) => n.saturating_sub(1),
        }
    };
    let edge = |r: usize, k: usize| {
        let v = parts[r];
        let next = if k + 1 == v.len() { 0 } else { k + 1 };
        (v[k], v[next])
    };
    let mut chains = Vec::new();
    for (r, v) in parts.iter().enumerate() {
        let count = edge_count(r);
        for start in (0..count).step_by(CROSSING_CHAIN_EDGES) {
            let len = CROSSING_CHAIN_EDGES.min(count - start);
            let (mut lo, mut hi) = (v[start], v[start]);
            for k in start..start + len {
                let b = edge(r, k).1;
                lo = Vec2::new(lo.x.min(b.x), lo.y.min(b.y));
                hi = Vec2::new(hi.x.max(b.x), hi.y.max(b.y));
            }
            chains.push(Chain {
                part: r as u32,
                start: start as u32,
                len: len as u32,
                id: chains.len() as u32,
                lo,
                hi,
            });
        }
    }
    let adjacent = |r: usize, i: usize, j: usize| {
        let n = parts[r].len();
        if closed[r] {
            (i + 1) % n == j || (j + 1) % n == i
        } else {
            i + 1 == j || j + 1 == i
        }
    };
    let tree = rstar::RTree::bulk_load(chains.clone());
    let edge_box = |a: Vec2, b: Vec2| {
        (
            Vec2::new(a.x.min(b.x), a.y.min(b.y)),
            Vec2::new(a.x.max(b.x), a.y.max(b.y)),
        )
    };
    // The first crossing whose lower edge is in chain `c`: every pair with an edge of `c`
    // and one of the same or a later chain is compared. `theirs` holds the edges of the
    // chain met that meet `c`'s box, with their boxes (computed once per pair of chains).
    let chain_crossing = |c: &Chain, theirs: &mut Vec<(usize, Vec2, Vec2, Vec2, Vec2)>| {
        let mut best: Option<RingsCrossing> = None;
        let r = c.part as usize;
        for d in tree.locate_in_envelope_intersecting(&rstar::RTreeObject::envelope(c)) {
            if d.id < c.id {
                continue;
            }
            let s = d.part as usize;
            theirs.clear();
            theirs.extend((d.start..d.start + d.len).filter_map(|l| {
                let (a, b) = edge(s, l as usize);
                let (lo, hi) = edge_box(a, b);
                crate::geometry::boxes_meet(lo, hi, c.lo, c.hi)
                    .then_some((l as usize, a, b, lo, hi))
            }));
            for k in c.start as usize..(c.start + c.len) as usize {
                let (a, b) = edge(r, k);
                let (lo, hi) = edge_box(a, b);
                if !crate::geometry::boxes_meet(lo, hi, d.lo, d.hi) {
                    continue;
                }
                for &(l, fa, fb, flo, fhi) in theirs.iter() {
                    // Each pair once, the lower edge first; in one chain, later edges only.
                    let pair = ((r, k), (s, l));
                    if (s == r && (l <= k || adjacent(r, k, l)))
                        || !crate::geometry::boxes_meet(lo, hi, flo, fhi)
                        || best.is_some_and(|b| b <= pair)
                    {
                        continue;
                    }
                    if crate::geometry::segments_intersect(a, b, fa, fb) {
                        best = Some(pair);
                    }
                }
            }
        }
        best
    };
    // The first crossing whose lower edge is in one of `chains`: a chain's crossings come
    // before any whose lower edge is in a later chain, so the first chain with one ends it.
    let scan = |chains: &[Chain]| {
        let mut theirs = Vec::with_capacity(CROSSING_CHAIN_EDGES);
        chains.iter().find_map(|c| chain_crossing(c, &mut theirs))
    };
    // A large ring's chains in two halves on two threads (the tree is shared, read only):
    // the first half's crossing, if any, comes before every one of the second's. A
    // 10⁶-vertex coast's check took 0.10–0.15 s on one thread.
    if chains.len() < CROSSING_PARALLEL_CHAINS {
        return scan(&chains);
    }
    let (first, second) = chains.split_at(chains.len() / 2);
    let (found, later) = crate::parallel::join(|| scan(first), || scan(second));
    found.or(later)
}

/// The edges of an open ring, the closing edge included.
fn ring_edges(v: &[Vec2]) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
    let n = v.len();
    (0..n).map(move |i| (v[i], v[(i + 1) % n]))
}

/// True when `p` is strictly inside the ring `v` (even-odd rule).
pub(crate) fn ring_contains(v: &[Vec2], p: Vec2) -> bool {
    let mut inside = false;
    for (a, b) in ring_edges(v) {
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// An open polyline obstacle (a breakwater, a cable, a coastline given as a line): no
/// inside, its clearance is the distance to its segments.
///
/// Stored with repeated points dropped (exactly, or within [`VERTEX_TOLERANCE_RELATIVE`]
/// times its extent); it remembers how many points were written. Validity (at least 2
/// distinct points, finite) is checked by [`crate::Scenario::validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    points: Vec<Vec2>,
    written_len: usize,
}

impl Polyline {
    /// A polyline through `written`, in order; a point equal to the one before it is
    /// dropped.
    pub fn new(written: Vec<Vec2>) -> Self {
        let written_len = written.len();
        let tolerance = VERTEX_TOLERANCE_RELATIVE * extent(&written);
        let mut points: Vec<Vec2> = Vec::with_capacity(written.len());
        for v in written {
            match points.last() {
                Some(&last) if last == v || last.distance(v) <= tolerance => {}
                _ => points.push(v),
            }
        }
        Polyline {
            points,
            written_len,
        }
    }
    /// The points, in order, repeats dropped.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }
    /// How many points were written, repeats included.
    pub fn written_len(&self) -> usize {
        self.written_len
    }
    /// The segments as `(start, end)` pairs.
    pub fn segments(&self) -> impl Iterator<Item = (Vec2, Vec2)> + '_ {
        self.points.windows(2).map(|w| (w[0], w[1]))
    }
    /// Length in Nm.
    pub fn length_nm(&self) -> f64 {
        self.segments().map(|(a, b)| a.distance(b)).sum()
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
    /// A polygon, possibly with holes: clearance is the distance to its boundary (the outer
    /// ring or a hole's), 0 inside the solid part; a point in a hole is outside.
    Polygon(Polygon),
    /// An open polyline: clearance is the distance to its segments; it has no inside.
    Line(Polyline),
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
                nearest_on_edges(p, poly.edges())
            }
            Obstacle::Line(line) => {
                let mut best = nearest_on_edges(p, line.segments());
                if let [only] = line.points() {
                    best = Nearest {
                        clearance_nm: p.distance(*only),
                        point: *only,
                    };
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
            Obstacle::Line(line) => match line.points() {
                [only] => point_segment_distance(*only, a, b),
                _ => line
                    .segments()
                    .map(|(p, q)| segment_segment_distance(a, b, p, q))
                    .fold(f64::INFINITY, f64::min),
            },
        }
    }

    /// The obstacle with every point moved by `f` (a circle's centre, a polygon's rings, a
    /// polyline's points), rebuilt through [`Polygon::with_holes`] / [`Polyline::new`];
    /// radii are kept.
    pub fn map_points(&self, f: impl Fn(Vec2) -> Vec2) -> Obstacle {
        match self {
            Obstacle::Circle(c) => Obstacle::Circle(Circle {
                center: f(c.center),
                radius_nm: c.radius_nm,
            }),
            Obstacle::Polygon(p) => {
                let outer = p.vertices().iter().map(|&v| f(v)).collect();
                if p.holes().is_empty() {
                    Obstacle::Polygon(Polygon::new(outer))
                } else {
                    Obstacle::Polygon(Polygon::with_holes(
                        outer,
                        p.holes()
                            .iter()
                            .map(|h| h.vertices().iter().map(|&v| f(v)).collect())
                            .collect(),
                    ))
                }
            }
            Obstacle::Line(l) => {
                Obstacle::Line(Polyline::new(l.points().iter().map(|&v| f(v)).collect()))
            }
        }
    }

    /// True when `p` is strictly inside the obstacle (a polygon's solid part, a circle's
    /// disc); a polyline has no inside.
    pub fn contains(&self, p: Vec2) -> bool {
        match self {
            Obstacle::Circle(c) => p.distance(c.center) < c.radius_nm,
            Obstacle::Polygon(poly) => poly.contains(p),
            Obstacle::Line(_) => false,
        }
    }

    /// The vertices of the obstacle's boundary: a polygon's outer ring and holes, a
    /// polyline's points; none for a circle.
    pub fn vertices(&self) -> Box<dyn Iterator<Item = Vec2> + '_> {
        match self {
            Obstacle::Circle(_) => Box::new(std::iter::empty()),
            Obstacle::Polygon(p) => Box::new(
                p.vertices()
                    .iter()
                    .chain(p.holes().iter().flat_map(|h| h.vertices()))
                    .copied(),
            ),
            Obstacle::Line(l) => Box::new(l.points().iter().copied()),
        }
    }

    /// Axis-aligned bounds `(min, max)` in Nm.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        match self {
            Obstacle::Circle(c) => {
                let r = Vec2::new(c.radius_nm, c.radius_nm);
                (c.center - r, c.center + r)
            }
            Obstacle::Polygon(_) | Obstacle::Line(_) => {
                let pts: &[Vec2] = match self {
                    Obstacle::Polygon(p) => p.vertices(),
                    Obstacle::Line(l) => l.points(),
                    Obstacle::Circle(_) => &[],
                };
                let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
                let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
                for v in pts {
                    lo = Vec2::new(lo.x.min(v.x), lo.y.min(v.y));
                    hi = Vec2::new(hi.x.max(v.x), hi.y.max(v.y));
                }
                (lo, hi)
            }
        }
    }
}

/// The point of `edges` nearest to `p` and its distance (infinite with no edges).
fn nearest_on_edges(p: Vec2, edges: impl Iterator<Item = (Vec2, Vec2)>) -> Nearest {
    let mut best = Nearest {
        clearance_nm: f64::INFINITY,
        point: p,
    };
    for (a, b) in edges {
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

    /// The first crossing by comparing every pair of edges, in the order
    /// [`first_crossing`] promises: `O(n²)`, the oracle.
    fn brute_first_crossing(
        parts: &[&[Vec2]],
        closed: &[bool],
    ) -> Option<((usize, usize), (usize, usize))> {
        let edges: Vec<(usize, usize, Vec2, Vec2)> = parts
            .iter()
            .zip(closed)
            .enumerate()
            .flat_map(|(r, (v, &ring))| {
                let n = v.len();
                let count = match (ring, n) {
                    (true, 0 | 1) => 0,
                    (true, _) => n,
                    (false, _) => n.saturating_sub(1),
                };
                (0..count).map(move |k| (r, k, v[k], v[(k + 1) % n]))
            })
            .collect();
        for (i, &(r, k, a, b)) in edges.iter().enumerate() {
            for &(s, l, c, d) in &edges[i + 1..] {
                let n = parts[r].len();
                let adjacent = r == s
                    && if closed[r] {
                        (k + 1) % n == l || (l + 1) % n == k
                    } else {
                        k + 1 == l
                    };
                if !adjacent && crate::geometry::segments_intersect(a, b, c, d) {
                    return Some(((r, k), (s, l)));
                }
            }
        }
        None
    }

    #[test]
    fn first_crossing_matches_a_comparison_of_every_pair_of_edges() {
        // Random rings and polylines on a small integer grid (touching, collinear and
        // repeated points are common) and star-shaped rings (simple, the coast-like case,
        // with a vertex sometimes pushed across), with more edges than a chain holds.
        let mut seed = 0x5eed_u64;
        let mut rnd = |m: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % m
        };
        let (mut crossing, mut simple) = (0, 0);
        for case in 0..3000 {
            let part_count = 1 + rnd(3) as usize;
            let mut owned: Vec<Vec<Vec2>> = Vec::new();
            let mut closed = Vec::new();
            for _ in 0..part_count {
                let n = rnd(40) as usize;
                let v: Vec<Vec2> = if case % 2 == 0 {
                    let grid = 3 + rnd(30);
                    (0..n)
                        .map(|_| Vec2::new(rnd(grid) as f64, rnd(grid) as f64))
                        .collect()
                } else {
                    let (cx, cy) = (rnd(20) as f64, rnd(20) as f64);
                    let mut v: Vec<Vec2> = (0..n)
                        .map(|k| {
                            let t = std::f64::consts::TAU * k as f64 / n as f64;
                            let r = 5.0 + rnd(100) as f64 / 50.0;
                            Vec2::new(cx + r * t.cos(), cy + r * t.sin())
                        })
                        .collect();
                    if n > 3 && rnd(4) == 0 {
                        let k = rnd(n as u64) as usize;
                        v[k] = Vec2::new(cx, cy) - (v[k] - Vec2::new(cx, cy)) * 0.5;
                    }
                    v
                };
                owned.push(v);
                closed.push(rnd(4) != 0);
            }
            let parts: Vec<&[Vec2]> = owned.iter().map(|v| v.as_slice()).collect();
            let want = brute_first_crossing(&parts, &closed);
            assert_eq!(
                first_crossing(&parts, &closed),
                want,
                "case {case}: {owned:?}"
            );
            if want.is_some() {
                crossing += 1;
            } else {
                simple += 1;
            }
        }
        // Both answers are exercised, often.
        assert!(crossing > 1000 && simple > 500, "{crossing} {simple}");
    }

    #[test]
    fn the_crossing_searches_are_remembered_and_not_part_of_equality() {
        let ring = v(&[(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]);
        let hole = v(&[(1.0, 1.0), (5.0, 1.0), (2.0, 2.0)]);
        let searched = Polygon::with_holes(ring.clone(), vec![hole.clone()]);
        // The hole's edge (1,1)-(5,1) crosses the outer ring's edge from (4,0) to (4,4).
        assert_eq!(searched.rings_crossing(), Some(((0, 1), (1, 0))));
        assert_eq!(searched.rings_crossing(), Some(((0, 1), (1, 0))));
        assert_eq!(searched.self_intersection(), None);
        let fresh = Polygon::with_holes(ring, vec![hole]);
        assert_eq!(searched, fresh);
        assert_eq!(format!("{searched:?}"), format!("{fresh:?}"));
        assert_eq!(fresh.clone().rings_crossing(), searched.rings_crossing());
    }

    #[test]
    fn a_large_ring_searched_in_two_halves_gives_the_first_crossing() {
        // More chains than CROSSING_PARALLEL_CHAINS: the search runs on two threads.
        let n = CROSSING_PARALLEL_CHAINS * CROSSING_CHAIN_EDGES + 1000;
        let circle: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                Vec2::new(50.0 * t.cos(), 50.0 * t.sin())
            })
            .collect();
        assert_eq!(first_crossing(&[&circle], &[true]), None);
        // Two neighbours swapped make the edges before and after them cross.
        let swapped = |ks: &[usize]| {
            let mut r = circle.clone();
            for &k in ks {
                r.swap(k, k + 1);
            }
            r
        };
        let (early, late) = (100, n - 100);
        let both = swapped(&[early, late]);
        assert_eq!(
            first_crossing(&[&both], &[true]),
            Some(((0, early - 1), (0, early + 1)))
        );
        let second_half_only = swapped(&[late]);
        assert_eq!(
            first_crossing(&[&second_half_only], &[true]),
            Some(((0, late - 1), (0, late + 1)))
        );
    }
}
