//! A spatial index of obstacles, so that only those near the ship enter the force sum.
//!
//! Obstacles are split into primitives: a circle stays whole, a polygon becomes its edges
//! (the outer ring's and every hole's), a polyline its segments. A long coastline then costs
//! only the edges near the ship. Polygon interiors (holes excluded) are handled by
//! [`ObstacleIndex::containing`].
//!
//! # Units
//! Nm in the local plane.

use std::sync::Arc;

use rstar::{
    AABB, Envelope, ParentNode, PointDistance, RTree, RTreeNode, RTreeObject, SelectionFunction,
};

use crate::geometry::{
    Vec2, closest_on_segment, point_segment_distance, segment_meets_box, segment_segment_distance,
};
use crate::obstacle::{Nearest, Obstacle};

/// The shape of one primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A whole circular obstacle.
    Circle {
        /// Centre, Nm.
        center: Vec2,
        /// Radius, Nm.
        radius_nm: f64,
    },
    /// One edge of a polygon obstacle (of its outer ring or a hole), or one segment of a
    /// polyline.
    Edge {
        /// Start, Nm.
        a: Vec2,
        /// End, Nm.
        b: Vec2,
    },
}

/// A circle or a polygon edge, with the index of the obstacle it belongs to.
///
/// Its box is computed when asked ([`RTreeObject::envelope`], four additions or a min and
/// a max per axis), not stored: a bulk load moves every primitive once per level and axis,
/// and a stored box made them 80 bytes instead of 48 — a 10⁶-edge coast's load took 1.15 s
/// and `seafield plan` beside it peaked at 910 MB, against 0.65 s and 153 MB without.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Primitive {
    /// Index into the scenario's obstacles.
    pub obstacle: usize,
    /// The geometry.
    pub shape: Shape,
}

/// Appends the primitives of obstacle `obstacle`, `o`, to `out`: a circle whole, a
/// polygon's edges ring by ring (the outer ring's, then each hole's, as
/// [`crate::Polygon::edges`] gives them), a line's segments (a line of one point as a
/// circle of radius 0).
pub fn primitives_of(obstacle: usize, o: &Obstacle, out: &mut Vec<Primitive>) {
    let circle = |center: Vec2, radius_nm: f64| {
        Primitive::new(obstacle, Shape::Circle { center, radius_nm })
    };
    let edge = |a: Vec2, b: Vec2| Primitive::new(obstacle, Shape::Edge { a, b });
    match o {
        Obstacle::Circle(c) => out.push(circle(c.center, c.radius_nm)),
        Obstacle::Polygon(p) => out.extend(p.edges().map(|(a, b)| edge(a, b))),
        Obstacle::Line(l) => match l.points() {
            [only] => out.push(circle(*only, 0.0)),
            _ => out.extend(l.segments().map(|(a, b)| edge(a, b))),
        },
    }
}

impl Primitive {
    /// The primitive `shape` of obstacle `obstacle`.
    pub fn new(obstacle: usize, shape: Shape) -> Primitive {
        Primitive { obstacle, shape }
    }

    /// Distance in Nm from `p` to this primitive's boundary (0 inside a circle), and the
    /// nearest point. For an edge the interior of its polygon is not considered.
    pub fn nearest(&self, p: Vec2) -> Nearest {
        match self.shape {
            Shape::Circle { center, radius_nm } => {
                let d = p - center;
                let dist = d.norm();
                if dist <= radius_nm {
                    Nearest {
                        clearance_nm: 0.0,
                        point: p,
                    }
                } else {
                    Nearest {
                        clearance_nm: dist - radius_nm,
                        point: center + d * (radius_nm / dist),
                    }
                }
            }
            Shape::Edge { a, b } => {
                let q = closest_on_segment(p, a, b);
                Nearest {
                    clearance_nm: p.distance(q),
                    point: q,
                }
            }
        }
    }
    /// Smallest distance in Nm from segment `a`–`b` to this primitive.
    pub fn segment_clearance_nm(&self, a: Vec2, b: Vec2) -> f64 {
        match self.shape {
            Shape::Circle { center, radius_nm } => {
                (point_segment_distance(center, a, b) - radius_nm).max(0.0)
            }
            Shape::Edge { a: c, b: d } => segment_segment_distance(a, b, c, d),
        }
    }
}

impl Primitive {
    /// Distance in Nm from this primitive to the annulus `inner_nm <= |x − center| <=
    /// outer_nm` (0 when they meet).
    pub fn annulus_distance_nm(&self, center: Vec2, inner_nm: f64, outer_nm: f64) -> f64 {
        let (dmin, dmax, shrink) = match self.shape {
            Shape::Circle {
                center: c,
                radius_nm,
            } => {
                let d = c.distance(center);
                (d, d, radius_nm)
            }
            Shape::Edge { a, b } => {
                let dmin = point_segment_distance(center, a, b);
                (dmin, a.distance(center).max(b.distance(center)), 0.0)
            }
        };
        (annulus_gap(dmin, dmax, inner_nm, outer_nm) - shrink).max(0.0)
    }
}

/// The gap between distances `dmin..=dmax` from a centre and the annulus `inner..=outer`
/// about it.
fn annulus_gap(dmin: f64, dmax: f64, inner: f64, outer: f64) -> f64 {
    if dmax < inner {
        inner - dmax
    } else if dmin > outer {
        dmin - outer
    } else {
        0.0
    }
}

/// Selects the primitives nearer than `clearance` to segment `a`–`b`
/// ([`ObstacleIndex::segment_near`]).
struct SegmentNear {
    a: Vec2,
    b: Vec2,
    clearance: f64,
    /// The segment's box grown by the clearance and a margin above rounding.
    reach: AABB<[f64; 2]>,
}

impl SelectionFunction<Primitive> for SegmentNear {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        envelope.intersects(&self.reach)
    }
    fn should_unpack_leaf(&self, leaf: &Primitive) -> bool {
        leaf.envelope().intersects(&self.reach)
            && leaf.segment_clearance_nm(self.a, self.b) < self.clearance
    }
}

/// Selects the primitives nearer than `clearance` to segment `a`–`b` whose boxes meet
/// `reach` ([`ObstacleIndex::primitives_along`]). A branch is entered only when its box
/// comes that near the segment itself, not merely its box: the box of a long diagonal leg
/// may hold a whole coast that the leg passes far from.
struct Corridor {
    a: Vec2,
    b: Vec2,
    clearance: f64,
    /// The clearance with a margin above rounding: branches are only pruned by it.
    grow: f64,
    reach: AABB<[f64; 2]>,
}

impl SelectionFunction<Primitive> for Corridor {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        envelope.intersects(&self.reach)
            && segment_box_distance(self.a, self.b, envelope) <= self.grow
    }
    fn should_unpack_leaf(&self, leaf: &Primitive) -> bool {
        leaf.envelope().intersects(&self.reach)
            && leaf.segment_clearance_nm(self.a, self.b) < self.clearance
    }
}

/// The distance from segment `a`–`b` to a box, Nm (0 when they meet). Apart, two convex
/// polygons are nearest at a vertex of one of them: an end of the segment or a corner of
/// the box.
fn segment_box_distance(a: Vec2, b: Vec2, envelope: &AABB<[f64; 2]>) -> f64 {
    let (l, h) = (envelope.lower(), envelope.upper());
    let (lo, hi) = (Vec2::new(l[0], l[1]), Vec2::new(h[0], h[1]));
    if segment_meets_box(a, b, lo, hi) {
        return 0.0;
    }
    let ends = envelope
        .distance_2(&[a.x, a.y])
        .min(envelope.distance_2(&[b.x, b.y]))
        .sqrt();
    [lo, hi, Vec2::new(lo.x, hi.y), Vec2::new(hi.x, lo.y)]
        .into_iter()
        .map(|c| point_segment_distance(c, a, b))
        .fold(ends, f64::min)
}

/// How many primitives near an annulus [`ObstacleIndex::annulus_near_bound`] looks at for
/// its bound: more finds a nearer one (a longer skip) at the cost of a longer walk.
const ANNULUS_HITS: usize = 4;

/// Selects the primitives nearer than `clearance` to an annulus
/// ([`ObstacleIndex::annulus_near`]).
struct AnnulusNear {
    center: Vec2,
    inner: f64,
    outer: f64,
    clearance: f64,
}

impl SelectionFunction<Primitive> for AnnulusNear {
    fn should_unpack_parent(&self, envelope: &AABB<[f64; 2]>) -> bool {
        // Every point of the box is between its nearest and farthest corner distances.
        let c = [self.center.x, self.center.y];
        let (lo, hi) = (envelope.lower(), envelope.upper());
        let far = Vec2::new(
            (c[0] - lo[0]).abs().max((hi[0] - c[0]).abs()),
            (c[1] - lo[1]).abs().max((hi[1] - c[1]).abs()),
        );
        let gap = annulus_gap(
            envelope.distance_2(&c).sqrt(),
            far.norm(),
            self.inner,
            self.outer,
        );
        gap < self.clearance * (1.0 + 1e-9) + 1e-12 * (1.0 + far.norm())
    }
    fn should_unpack_leaf(&self, leaf: &Primitive) -> bool {
        leaf.annulus_distance_nm(self.center, self.inner, self.outer) < self.clearance
    }
}

impl RTreeObject for Primitive {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        match self.shape {
            Shape::Circle {
                center,
                radius_nm: r,
            } => AABB::from_corners([center.x - r, center.y - r], [center.x + r, center.y + r]),
            Shape::Edge { a, b } => AABB::from_corners([a.x, a.y], [b.x, b.y]),
        }
    }
}

impl PointDistance for Primitive {
    fn distance_2(&self, point: &[f64; 2]) -> f64 {
        let c = self.nearest(Vec2::new(point[0], point[1])).clearance_nm;
        c * c
    }
}

/// Polygons with more edges than this are tested for containment through the R-tree of
/// their edges rather than by a scan of their rings.
pub const SCAN_EDGES: usize = 64;

/// True when `p` is strictly inside the solid part of `poly` (obstacle `obstacle`, whose
/// edges are in `tree`, as [`Polygon::contains`](crate::Polygon::contains) says: the same
/// even-odd count with the same crossing formula), `max_x` the east side of its box. A
/// polygon of at most [`SCAN_EDGES`] edges is scanned; a larger one counts only the edges
/// whose boxes meet the ray from `p` to `max_x`: `O(log n + k)` for `k` such edges.
pub fn polygon_contains(
    tree: &RTree<Primitive>,
    obstacle: usize,
    poly: &crate::Polygon,
    max_x: f64,
    p: Vec2,
) -> bool {
    if poly.edge_count() <= SCAN_EDGES {
        return poly.contains(p);
    }
    let ray = AABB::from_corners([p.x, p.y], [max_x.max(p.x), p.y]);
    let mut inside = false;
    for prim in tree.locate_in_envelope_intersecting(&ray) {
        if prim.obstacle != obstacle {
            continue;
        }
        if let Shape::Edge { a, b } = prim.shape {
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
    }
    inside
}

/// The bounding box of one obstacle (of any kind).
#[derive(Clone, Debug)]
pub(crate) struct ObstacleBox {
    /// Index into the scenario's obstacles.
    pub(crate) obstacle: usize,
    pub(crate) envelope: AABB<[f64; 2]>,
}

impl ObstacleBox {
    /// The box of obstacle `obstacle`, `o`.
    pub(crate) fn of(obstacle: usize, o: &Obstacle) -> ObstacleBox {
        let (lo, hi) = o.bounds();
        ObstacleBox {
            obstacle,
            envelope: AABB::from_corners([lo.x, lo.y], [hi.x, hi.y]),
        }
    }
}

impl RTreeObject for ObstacleBox {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        self.envelope
    }
}

impl PointDistance for ObstacleBox {
    fn distance_2(&self, point: &[f64; 2]) -> f64 {
        self.envelope.distance_2(point)
    }
}

/// The obstacles of a scenario in R-trees: primitives, every obstacle's bounding box, and
/// the polygons' boxes alone.
///
/// The primitives' tree and the polygons' boxes are shared (reference-counted) with the
/// guides built over the same obstacles ([`crate::guide::GuideChart::from_index`]): a
/// chart's primitives are bulk-loaded once.
#[derive(Debug)]
pub struct ObstacleIndex<'a> {
    obstacles: &'a [Obstacle],
    primitives: Arc<RTree<Primitive>>,
    /// Every obstacle's box, to count the obstacles near a point ([`ObstacleIndex::
    /// nearest_each`]); `None` when every obstacle is a circle, one primitive each, and
    /// the primitives' tree counts them (a second tree of the same circles cost as much to
    /// build as the first).
    boxes: Option<RTree<ObstacleBox>>,
    /// The polygons' boxes alone, for containment: a field of circles then asks an empty
    /// tree, not one of every circle, whether a point is inside something.
    polygons: Arc<RTree<ObstacleBox>>,
}

/// The nearest obstacle to something and the clearance to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClearanceTo {
    /// Clearance, Nm (0 on or inside the obstacle).
    pub clearance_nm: f64,
    /// Index into the scenario's obstacles.
    pub obstacle: usize,
}

impl<'a> ObstacleIndex<'a> {
    /// Builds the index (bulk loading, O(n log n)).
    pub fn new(obstacles: &'a [Obstacle]) -> Self {
        let mut prims = Vec::new();
        let mut boxes = Vec::new();
        for (i, o) in obstacles.iter().enumerate() {
            boxes.push(ObstacleBox::of(i, o));
            primitives_of(i, o, &mut prims);
        }
        let polygons = boxes
            .iter()
            .filter(|b| matches!(obstacles[b.obstacle], Obstacle::Polygon(_)))
            .cloned()
            .collect();
        ObstacleIndex {
            obstacles,
            primitives: Arc::new(RTree::bulk_load(prims)),
            boxes: (!obstacles.iter().all(|o| matches!(o, Obstacle::Circle(_))))
                .then(|| RTree::bulk_load(boxes)),
            polygons: Arc::new(RTree::bulk_load(polygons)),
        }
    }

    /// The obstacles indexed.
    pub fn obstacles(&self) -> &'a [Obstacle] {
        self.obstacles
    }

    /// The primitives' tree and the polygons' boxes, shared.
    pub(crate) fn shared_trees(&self) -> (Arc<RTree<Primitive>>, Arc<RTree<ObstacleBox>>) {
        (Arc::clone(&self.primitives), Arc::clone(&self.polygons))
    }

    /// True when some primitive comes nearer than `clearance_nm` to segment `a`–`b`
    /// ([`Primitive::segment_clearance_nm`]; a polygon's interior is not considered, so
    /// for a segment from a point outside every polygon this is its clearance). Only the
    /// branches whose boxes come within the clearance of the segment's box are entered.
    pub fn segment_near(&self, a: Vec2, b: Vec2, clearance_nm: f64) -> bool {
        let grow = clearance_nm * (1.0 + 1e-9) + 1e-12 * (1.0 + a.norm().max(b.norm()));
        let reach = AABB::from_corners(
            [a.x.min(b.x) - grow, a.y.min(b.y) - grow],
            [a.x.max(b.x) + grow, a.y.max(b.y) + grow],
        );
        let sel = SegmentNear {
            a,
            b,
            clearance: clearance_nm,
            reach,
        };
        self.primitives
            .locate_with_selection_function(sel)
            .next()
            .is_some()
    }

    /// Every primitive nearer than `clearance_nm` to segment `a`–`b`
    /// ([`Primitive::segment_clearance_nm`]), in the order of the tree's iterators (so the
    /// order in which [`ObstacleIndex::primitives_near`] lists them, less the others).
    /// Only the branches whose boxes come within the clearance of the segment itself are
    /// entered: `O(log n + k)` for `k` primitives in the corridor, however long and
    /// slanted the segment.
    pub fn primitives_along(
        &self,
        a: Vec2,
        b: Vec2,
        clearance_nm: f64,
    ) -> impl Iterator<Item = &Primitive> + '_ {
        let inf = f64::INFINITY;
        self.primitives_along_in(
            a,
            b,
            clearance_nm,
            Vec2::new(-inf, -inf),
            Vec2::new(inf, inf),
        )
    }

    /// Those of [`ObstacleIndex::primitives_along`] whose boxes meet the box `lo`–`hi`,
    /// in the same order.
    pub fn primitives_along_in(
        &self,
        a: Vec2,
        b: Vec2,
        clearance_nm: f64,
        lo: Vec2,
        hi: Vec2,
    ) -> impl Iterator<Item = &Primitive> + '_ {
        let grow = clearance_nm * (1.0 + 1e-9) + 1e-12 * (1.0 + a.norm().max(b.norm()));
        let (l, h) = (
            [lo.x.max(a.x.min(b.x) - grow), lo.y.max(a.y.min(b.y) - grow)],
            [hi.x.min(a.x.max(b.x) + grow), hi.y.min(a.y.max(b.y) + grow)],
        );
        // Boxes apart: nothing (`from_corners` would order the corners into a box between).
        let reach = if l[0] <= h[0] && l[1] <= h[1] {
            AABB::from_corners(l, h)
        } else {
            AABB::new_empty()
        };
        self.primitives.locate_with_selection_function(Corridor {
            a,
            b,
            clearance: clearance_nm,
            grow,
            reach,
        })
    }

    /// True when some primitive comes nearer than `clearance_nm` to the annulus
    /// `inner_nm <= |x − center| <= outer_nm` ([`Primitive::annulus_distance_nm`]).
    pub fn annulus_near(
        &self,
        center: Vec2,
        inner_nm: f64,
        outer_nm: f64,
        clearance_nm: f64,
    ) -> bool {
        let sel = AnnulusNear {
            center,
            inner: inner_nm,
            outer: outer_nm,
            clearance: clearance_nm,
        };
        self.primitives
            .locate_with_selection_function(sel)
            .next()
            .is_some()
    }

    /// As [`ObstacleIndex::annulus_near`], with a bound on how near: `None` when no
    /// primitive comes nearer than `clearance_nm` to the annulus, else the least distance
    /// of the first few primitives that do ([`ANNULUS_HITS`] of them, or fewer once one
    /// meets the annulus). The annulus's true clearance is at most that; since a distance
    /// changes by at most the shift, the same annulus moved by `s` Nm comes within
    /// `bound + s` of that primitive, which lets a caller skip annuli that cannot be clear.
    pub fn annulus_near_bound(
        &self,
        center: Vec2,
        inner_nm: f64,
        outer_nm: f64,
        clearance_nm: f64,
    ) -> Option<f64> {
        let sel = AnnulusNear {
            center,
            inner: inner_nm,
            outer: outer_nm,
            clearance: clearance_nm,
        };
        let mut least: Option<f64> = None;
        for prim in self
            .primitives
            .locate_with_selection_function(sel)
            .take(ANNULUS_HITS)
        {
            let d = prim.annulus_distance_nm(center, inner_nm, outer_nm);
            least = Some(least.map_or(d, |l: f64| l.min(d)));
            if d <= 0.0 {
                break;
            }
        }
        least
    }

    /// Appends to `out` every primitive whose clearance from `p` is at most `range_nm`
    /// (its distance to `p`; a polygon's interior is not considered).
    pub fn primitives_within(&self, p: Vec2, range_nm: f64, out: &mut Vec<Primitive>) {
        out.extend(
            self.primitives
                .locate_within_distance([p.x, p.y], range_nm * range_nm)
                .copied(),
        );
    }

    /// True when some primitive's clearance from `p` is at most `range_nm` (its distance;
    /// a polygon's interior is not considered): the query stops at the first one found.
    pub fn any_within(&self, p: Vec2, range_nm: f64) -> bool {
        self.primitives
            .locate_within_distance([p.x, p.y], range_nm * range_nm)
            .next()
            .is_some()
    }

    /// A distance from `p` within which there is no primitive, Nm: at least `known_nm`
    /// (which the caller knows to be free), and at least half the nearest primitive's
    /// distance when that is beyond `first_nm`: `first_nm`, 2·`first_nm` … are probed with
    /// [`ObstacleIndex::any_within`] and the last free one is the answer (infinite without
    /// obstacles). Beside a coast of 10⁶ edges a nearest-neighbour search costs as much as
    /// a third of a step, and a bound within a factor of two is all a cache needs.
    pub fn clear_within_nm(&self, p: Vec2, known_nm: f64, first_nm: f64) -> f64 {
        if self.is_empty() {
            return f64::INFINITY;
        }
        let mut free = known_nm;
        let mut r = first_nm.max(known_nm);
        // Doubling from a positive radius passes any finite distance within 2 000 probes.
        for _ in 0..2_000 {
            if !(r > 0.0 && r.is_finite()) || self.any_within(p, r) {
                break;
            }
            free = r;
            r *= 2.0;
        }
        free
    }

    /// The distance from `p` to the nearest primitive, Nm (a polygon's interior is not
    /// considered: a point inside gets its distance to the boundary); infinite without
    /// obstacles.
    pub fn nearest_primitive_nm(&self, p: Vec2) -> f64 {
        self.primitives
            .nearest_neighbor(&[p.x, p.y])
            .map_or(f64::INFINITY, |q| q.nearest(p).clearance_nm)
    }

    /// Fills `out` with the nearest point of each obstacle whose boundary comes closer
    /// than `range_nm` to `p`, with the obstacle's index, in the order of the obstacles
    /// (a polygon's interior is not considered). Of primitives of one obstacle equally
    /// near, the one first in the tree's order (as its iterators give them) is taken.
    ///
    /// The same answer as the nearest primitive of each obstacle among all those within
    /// `range_nm`, at the cost of the primitives near the nearest points: the tree is
    /// walked depth first, and once every obstacle whose box comes within the range has
    /// its nearest primitive so far, a branch farther than all of them is not entered.
    /// Beside a coast of a million edges that is `O(log n)` edges, not the thousands
    /// within the range.
    pub fn nearest_each(&self, p: Vec2, range_nm: f64, out: &mut Vec<(usize, Nearest)>) {
        out.clear();
        let q = [p.x, p.y];
        // Widened a little, so that rounding cannot leave out an obstacle that is found.
        let wide = range_nm * (1.0 + 1e-9);
        // Circles alone are counted by their own distance, which is never less than their
        // boxes': the count of those within the range is no larger, and every one is met
        // by the walk all the same (the walk's bound only tightens once all are met).
        let candidates = match &self.boxes {
            Some(boxes) => boxes.locate_within_distance(q, wide * wide).count(),
            None => self
                .primitives
                .locate_within_distance(q, wide * wide)
                .count(),
        };
        if candidates == 0 {
            return;
        }
        let walk = NearestEach {
            p,
            q,
            range_nm,
            candidates,
        };
        walk.visit(self.primitives.root(), out);
        out.sort_unstable_by_key(|&(i, _)| i);
    }

    /// Appends to `out` every primitive whose bounding box comes within `range_nm` of `p`
    /// (a superset of those whose clearance is below `range_nm`).
    pub fn primitives_near(&self, p: Vec2, range_nm: f64, out: &mut Vec<Primitive>) {
        let env = AABB::from_corners(
            [p.x - range_nm, p.y - range_nm],
            [p.x + range_nm, p.y + range_nm],
        );
        out.extend(
            self.primitives
                .locate_in_envelope_intersecting(&env)
                .copied(),
        );
    }

    /// [`ObstacleIndex::primitives_near`] when at most `max` primitives are near `p`
    /// (true); else `out` is left as it was and false is returned, having looked at no
    /// more than `max + 1` of them.
    pub fn primitives_near_at_most(
        &self,
        p: Vec2,
        range_nm: f64,
        max: usize,
        out: &mut Vec<Primitive>,
    ) -> bool {
        let env = AABB::from_corners(
            [p.x - range_nm, p.y - range_nm],
            [p.x + range_nm, p.y + range_nm],
        );
        let start = out.len();
        for q in self.primitives.locate_in_envelope_intersecting(&env) {
            if out.len() - start == max {
                out.truncate(start);
                return false;
            }
            out.push(*q);
        }
        true
    }

    /// A polygon obstacle whose solid part strictly contains `p` (inside its outer ring,
    /// outside its holes), if any. A large polygon is not scanned: the edges that the ray
    /// from `p` to the east may cross come from the R-tree ([`polygon_contains`]).
    pub fn containing(&self, p: Vec2) -> Option<usize> {
        self.polygons
            .locate_in_envelope_intersecting(&AABB::from_point([p.x, p.y]))
            .find(|b| match &self.obstacles[b.obstacle] {
                Obstacle::Polygon(poly) => {
                    polygon_contains(&self.primitives, b.obstacle, poly, b.envelope.upper()[0], p)
                }
                _ => false,
            })
            .map(|b| b.obstacle)
    }

    /// The obstacle nearest to `p` and its clearance; `None` without obstacles.
    pub fn nearest(&self, p: Vec2) -> Option<ClearanceTo> {
        if let Some(i) = self.containing(p) {
            return Some(ClearanceTo {
                clearance_nm: 0.0,
                obstacle: i,
            });
        }
        self.primitives
            .nearest_neighbor(&[p.x, p.y])
            .map(|prim| ClearanceTo {
                clearance_nm: prim.nearest(p).clearance_nm,
                obstacle: prim.obstacle,
            })
    }

    /// The obstacle nearest to segment `a`–`b` and the clearance of the whole segment.
    pub fn segment_nearest(&self, a: Vec2, b: Vec2) -> Option<ClearanceTo> {
        let mut best = self.nearest(a)?;
        if let Some(nb) = self.nearest(b) {
            if nb.clearance_nm < best.clearance_nm {
                best = nb;
            }
        }
        if best.clearance_nm == 0.0 {
            return Some(best);
        }
        // No point of the segment can be farther than this from everything nearer.
        let r = best.clearance_nm;
        let env = AABB::from_corners(
            [a.x.min(b.x) - r, a.y.min(b.y) - r],
            [a.x.max(b.x) + r, a.y.max(b.y) + r],
        );
        for prim in self.primitives.locate_in_envelope_intersecting(&env) {
            let c = prim.segment_clearance_nm(a, b);
            if c < best.clearance_nm {
                best = ClearanceTo {
                    clearance_nm: c,
                    obstacle: prim.obstacle,
                };
            }
        }
        // A segment cannot enter a polygon without crossing an edge, and its ends are
        // outside, so edges are enough here.
        Some(best)
    }

    /// As [`ObstacleIndex::segment_nearest`], but only an obstacle nearer than `bound_nm`
    /// is looked for: a query as small as the bound, so scanning a long route for its
    /// closest approach costs little once a close one is known.
    pub fn segment_nearest_below(&self, a: Vec2, b: Vec2, bound_nm: f64) -> Option<ClearanceTo> {
        if !bound_nm.is_finite() {
            return self.segment_nearest(a, b);
        }
        if let Some(i) = self.containing(a).or_else(|| self.containing(b)) {
            return Some(ClearanceTo {
                clearance_nm: 0.0,
                obstacle: i,
            });
        }
        let r = bound_nm;
        let env = AABB::from_corners(
            [a.x.min(b.x) - r, a.y.min(b.y) - r],
            [a.x.max(b.x) + r, a.y.max(b.y) + r],
        );
        let mut best: Option<ClearanceTo> = None;
        for prim in self.primitives.locate_in_envelope_intersecting(&env) {
            let c = prim.segment_clearance_nm(a, b);
            if c < bound_nm && best.is_none_or(|x| c < x.clearance_nm) {
                best = Some(ClearanceTo {
                    clearance_nm: c,
                    obstacle: prim.obstacle,
                });
            }
        }
        best
    }

    /// As [`ObstacleIndex::segment_nearest_below`] (the same clearance; of obstacles
    /// equally near, any one), found by a walk of the tree nearest branch first that does
    /// not enter a branch whose box is farther from the segment's box than the nearest
    /// primitive so far: `O(log n)` primitives however far the bound reaches, where a query
    /// of the box grown by the bound lists every edge of a coast within it (a route 13 Nm
    /// off a coast of 10⁶ vertices: 10⁵ edges per segment).
    ///
    /// The query is chosen by what the bound holds: a finite bound's box (the segment's,
    /// grown by the bound) is listed first, and when it holds no more than
    /// [`WALK_AFTER`] primitives they are the answer (a route among small circles: a
    /// plain box query costs a third of the walk); the walk only past that.
    pub fn segment_nearest_walk(&self, a: Vec2, b: Vec2, bound_nm: f64) -> Option<ClearanceTo> {
        if let Some(i) = self.containing(a).or_else(|| self.containing(b)) {
            return Some(ClearanceTo {
                clearance_nm: 0.0,
                obstacle: i,
            });
        }
        if bound_nm.is_finite() {
            // A primitive nearer than the bound to some point of the segment has a point
            // within the bound of it, so inside the grown box (grown by a hair more).
            let r = bound_nm * (1.0 + 1e-9) + 1e-12 * (1.0 + a.norm().max(b.norm()));
            let env = AABB::from_corners(
                [a.x.min(b.x) - r, a.y.min(b.y) - r],
                [a.x.max(b.x) + r, a.y.max(b.y) + r],
            );
            let mut best: Option<ClearanceTo> = None;
            let mut listed = 0;
            for prim in self.primitives.locate_in_envelope_intersecting(&env) {
                listed += 1;
                if listed > WALK_AFTER {
                    best = None;
                    break;
                }
                let c = prim.segment_clearance_nm(a, b);
                if c < best.map_or(bound_nm, |x| x.clearance_nm) {
                    best = Some(ClearanceTo {
                        clearance_nm: c,
                        obstacle: prim.obstacle,
                    });
                }
            }
            if listed <= WALK_AFTER {
                return best;
            }
        }
        let mut walk = SegmentWalk {
            a,
            b,
            lo: Vec2::new(a.x.min(b.x), a.y.min(b.y)),
            hi: Vec2::new(a.x.max(b.x), a.y.max(b.y)),
            // Box distances are exact to rounding and a segment's distance is computed to
            // a few ulps of the coordinates: a branch is left out only when farther than
            // that.
            slack: 1e-12 * (1.0 + a.norm().max(b.norm())),
            best: bound_nm,
            found: None,
        };
        walk.visit(self.primitives.root());
        walk.found.map(|obstacle| ClearanceTo {
            clearance_nm: walk.best,
            obstacle,
        })
    }

    /// The closest approach of the polyline `points` to any obstacle, and the first segment
    /// that has it (`None` without segments or obstacles): for each segment in turn, what
    /// [`ObstacleIndex::segment_nearest_walk`] finds below the closest approach so far.
    ///
    /// Once that bound is known, runs of [`POLYLINE_RUN`] segments share one query: the
    /// primitives in the run's box grown by the bound (every one nearer than the bound to
    /// some segment of the run is among them) are listed once and measured against each
    /// segment, where a query per segment cost five times as much on a route of short
    /// steps. A box of more than [`WALK_AFTER`] primitives (a coast) is left to the walk.
    pub fn polyline_nearest(&self, points: &[Vec2]) -> Option<(ClearanceTo, usize)> {
        let segments = points.len().saturating_sub(1);
        let mut best: Option<(ClearanceTo, usize)> = None;
        let mut listed: Vec<&Primitive> = Vec::new();
        // Whether the last segment's end is inside a polygon: the next segment's start.
        let mut inside_prev: Option<Option<usize>> = None;
        let mut i = 0;
        while i < segments {
            let end = (i + POLYLINE_RUN).min(segments);
            let bound = best.map_or(f64::INFINITY, |(c, _)| c.clearance_nm);
            if bound <= 0.0 {
                // Nothing is nearer than inside.
                break;
            }
            if !(bound.is_finite() && self.list_near(&points[i..=end], bound, &mut listed)) {
                for s in i..end {
                    let bound = best.map_or(f64::INFINITY, |(c, _)| c.clearance_nm);
                    if let Some(c) = self.segment_nearest_walk(points[s], points[s + 1], bound) {
                        if c.clearance_nm < bound {
                            best = Some((c, s));
                        }
                    }
                }
                inside_prev = None;
                i = end;
                continue;
            }
            for s in i..end {
                let (a, b) = (points[s], points[s + 1]);
                let bound = best.map_or(f64::INFINITY, |(c, _)| c.clearance_nm);
                let inside_a = inside_prev.unwrap_or_else(|| self.containing(a));
                let inside_b = self.containing(b);
                inside_prev = Some(inside_b);
                if let Some(o) = inside_a.or(inside_b) {
                    if bound > 0.0 {
                        best = Some((
                            ClearanceTo {
                                clearance_nm: 0.0,
                                obstacle: o,
                            },
                            s,
                        ));
                    }
                    continue;
                }
                let mut found: Option<ClearanceTo> = None;
                for prim in &listed {
                    let c = prim.segment_clearance_nm(a, b);
                    if c < found.map_or(bound, |f| f.clearance_nm) {
                        found = Some(ClearanceTo {
                            clearance_nm: c,
                            obstacle: prim.obstacle,
                        });
                    }
                }
                if let Some(c) = found {
                    best = Some((c, s));
                }
            }
            i = end;
        }
        if segments == 0 {
            if let Some(&p) = points.first() {
                return self.nearest(p).map(|c| (c, 0));
            }
        }
        best
    }

    /// Lists into `out` the primitives whose boxes meet the box of `points` grown by
    /// `bound_nm` (and a hair): false, and `out` cleared, when they are more than
    /// [`WALK_AFTER`].
    fn list_near<'s>(
        &'s self,
        points: &[Vec2],
        bound_nm: f64,
        out: &mut Vec<&'s Primitive>,
    ) -> bool {
        out.clear();
        let (mut lo, mut hi) = (points[0], points[0]);
        let mut far: f64 = 0.0;
        for p in points {
            lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
            far = far.max(p.norm());
        }
        let r = bound_nm * (1.0 + 1e-9) + 1e-12 * (1.0 + far);
        let env = AABB::from_corners([lo.x - r, lo.y - r], [hi.x + r, hi.y + r]);
        for prim in self.primitives.locate_in_envelope_intersecting(&env) {
            if out.len() == WALK_AFTER {
                out.clear();
                return false;
            }
            out.push(prim);
        }
        true
    }

    /// Number of primitives (circles plus polygon edges).
    pub fn len(&self) -> usize {
        self.primitives.size()
    }

    /// True when there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.primitives.size() == 0
    }
}

/// Segments of a polyline that [`ObstacleIndex::polyline_nearest`] measures against one
/// listing of the primitives near them.
pub const POLYLINE_RUN: usize = 32;

/// Primitives in the box of a bounded [`ObstacleIndex::segment_nearest_walk`] beyond
/// which the box query gives up for the walk: a box that holds more is most likely a
/// stretch of coast, where the walk's `O(log n)` wins.
pub const WALK_AFTER: usize = 32;

/// The walk of [`ObstacleIndex::segment_nearest_walk`].
struct SegmentWalk {
    a: Vec2,
    b: Vec2,
    /// The segment's box.
    lo: Vec2,
    hi: Vec2,
    slack: f64,
    /// The nearest clearance so far (at first the bound), and whose.
    best: f64,
    found: Option<usize>,
}

impl SegmentWalk {
    /// The distance from the segment's box to `e`: no point of the segment is nearer.
    fn box_distance(&self, e: &AABB<[f64; 2]>) -> f64 {
        let (lo, hi) = (e.lower(), e.upper());
        let dx = (lo[0] - self.hi.x).max(self.lo.x - hi[0]).max(0.0);
        let dy = (lo[1] - self.hi.y).max(self.lo.y - hi[1]).max(0.0);
        dx.hypot(dy)
    }

    fn visit(&mut self, node: &ParentNode<Primitive>) {
        // Nearest children first, so that the bound falls quickly; a node's few children
        // are ordered on the stack (a heap buffer per node cost more than the walk).
        const INLINE: usize = 8;
        let children = node.children();
        let mut inline: [(f64, Option<&RTreeNode<Primitive>>); INLINE] = [(0.0, None); INLINE];
        let mut spill = Vec::new();
        let order = if children.len() <= INLINE {
            &mut inline[..children.len()]
        } else {
            spill.resize(children.len(), (0.0, None));
            &mut spill[..]
        };
        for (slot, c) in order.iter_mut().zip(children) {
            // A leaf is measured exactly when reached: at most a node's few children.
            let d = match c {
                RTreeNode::Leaf(_) => 0.0,
                RTreeNode::Parent(inner) => self.box_distance(&inner.envelope()),
            };
            *slot = (d, Some(c));
        }
        order.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        for &(d, child) in order.iter() {
            let Some(child) = child else { continue };
            if d - self.slack >= self.best {
                break;
            }
            match child {
                RTreeNode::Leaf(prim) => {
                    let c = prim.segment_clearance_nm(self.a, self.b);
                    if c < self.best {
                        self.best = c;
                        self.found = Some(prim.obstacle);
                    }
                }
                RTreeNode::Parent(inner) => self.visit(inner),
            }
        }
    }
}

/// The walk of [`ObstacleIndex::nearest_each`].
struct NearestEach {
    p: Vec2,
    q: [f64; 2],
    range_nm: f64,
    /// Obstacles whose boxes come within the range: when each has been met, the walk
    /// is bounded by the farthest nearest point so far instead of the range.
    candidates: usize,
}

impl NearestEach {
    /// Squared distance beyond which a branch holds nothing nearer than what `out` has
    /// (with a margin far above rounding: the bound only prunes).
    fn bound_2(&self, out: &[(usize, Nearest)]) -> f64 {
        let d = if out.len() >= self.candidates {
            out.iter().map(|(_, n)| n.clearance_nm).fold(0.0, f64::max)
        } else {
            self.range_nm
        };
        d * d * (1.0 + 1e-9)
    }

    /// Children last to first, depth first: the order of rstar's own iterators, so that
    /// ties go as they would over a query's results.
    fn visit(&self, node: &ParentNode<Primitive>, out: &mut Vec<(usize, Nearest)>) {
        for child in node.children().iter().rev() {
            match child {
                RTreeNode::Leaf(prim) => {
                    let n = prim.nearest(self.p);
                    if n.clearance_nm >= self.range_nm {
                        continue;
                    }
                    match out.iter_mut().find(|(i, _)| *i == prim.obstacle) {
                        Some((_, best)) if n.clearance_nm < best.clearance_nm => *best = n,
                        Some(_) => {}
                        None => out.push((prim.obstacle, n)),
                    }
                }
                RTreeNode::Parent(inner) => {
                    if inner.envelope().distance_2(&self.q) <= self.bound_2(out) {
                        self.visit(inner, out);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::point_segment_distance;
    use crate::obstacle::{Circle, Polygon, Polyline};

    #[test]
    fn a_primitive_is_small_and_its_box_holds_it() {
        // The bulk load's cost is moving primitives (see `Primitive`).
        assert!(std::mem::size_of::<Primitive>() <= 48);
        let e = Primitive::new(
            0,
            Shape::Edge {
                a: Vec2::new(3.0, -1.0),
                b: Vec2::new(-2.0, 4.0),
            },
        )
        .envelope();
        assert_eq!((e.lower(), e.upper()), ([-2.0, -1.0], [3.0, 4.0]));
        let c = Primitive::new(
            1,
            Shape::Circle {
                center: Vec2::new(1.0, 2.0),
                radius_nm: 0.5,
            },
        )
        .envelope();
        assert_eq!((c.lower(), c.upper()), ([0.5, 1.5], [1.5, 2.5]));
    }

    /// Seeded pseudo-random numbers in [0, 1) for tests (xorshift).
    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn field(seed: u64) -> Vec<Obstacle> {
        let mut s = seed;
        (0..200)
            .map(|i| {
                let c = Vec2::new(rng(&mut s) * 40.0, rng(&mut s) * 40.0);
                if i % 3 == 0 {
                    Obstacle::Polygon(Polygon::new(vec![
                        c,
                        c + Vec2::new(1.0, 0.2),
                        c + Vec2::new(0.3, 1.1),
                    ]))
                } else {
                    Obstacle::Circle(Circle {
                        center: c,
                        radius_nm: rng(&mut s),
                    })
                }
            })
            .collect()
    }

    #[test]
    fn primitives_near_at_most_lists_them_all_or_none() {
        let obstacles = field(3);
        let index = ObstacleIndex::new(&obstacles);
        let mut s = 5u64;
        for _ in 0..100 {
            let p = Vec2::new(rng(&mut s) * 40.0, rng(&mut s) * 40.0);
            let r = rng(&mut s) * 6.0;
            let mut all = Vec::new();
            index.primitives_near(p, r, &mut all);
            for max in [0, 1, all.len().saturating_sub(1), all.len(), all.len() + 5] {
                let mut out = Vec::new();
                let listed = index.primitives_near_at_most(p, r, max, &mut out);
                assert_eq!(listed, all.len() <= max, "{p:?} {r} {max}");
                if listed {
                    assert_eq!(out, all);
                } else {
                    assert!(out.is_empty());
                }
            }
        }
    }

    #[test]
    fn indexed_queries_match_a_linear_scan() {
        let obstacles = field(7);
        let index = ObstacleIndex::new(&obstacles);
        let mut s = 99u64;
        for _ in 0..300 {
            let a = Vec2::new(rng(&mut s) * 44.0 - 2.0, rng(&mut s) * 44.0 - 2.0);
            let b = a + Vec2::new(rng(&mut s) * 4.0 - 2.0, rng(&mut s) * 4.0 - 2.0);
            let brute = obstacles
                .iter()
                .map(|o| o.clearance_nm(a))
                .fold(f64::INFINITY, f64::min);
            let got = index.nearest(a).unwrap().clearance_nm;
            assert!((brute - got).abs() < 1e-12, "point {a:?}: {brute} vs {got}");
            let brute_seg = obstacles
                .iter()
                .map(|o| o.segment_clearance_nm(a, b))
                .fold(f64::INFINITY, f64::min);
            let got_seg = index.segment_nearest(a, b).unwrap().clearance_nm;
            assert!(
                (brute_seg - got_seg).abs() < 1e-12,
                "segment {a:?}-{b:?}: {brute_seg} vs {got_seg}"
            );
            // The bounded query finds it when the bound is above it, nothing when below.
            let above = index
                .segment_nearest_below(a, b, brute_seg + 0.5)
                .unwrap()
                .clearance_nm;
            assert!((brute_seg - above).abs() < 1e-12);
            if brute_seg > 0.01 {
                assert_eq!(index.segment_nearest_below(a, b, brute_seg - 0.01), None);
            }
            // The walk gives the same clearance, bounded or not (a box of few primitives
            // listed, a box of many walked).
            for bound in [f64::INFINITY, brute_seg + 0.5, brute_seg + 30.0] {
                let walked = index.segment_nearest_walk(a, b, bound).unwrap();
                assert!(
                    (brute_seg - walked.clearance_nm).abs() < 1e-12,
                    "walk {a:?}-{b:?}"
                );
                let o = &obstacles[walked.obstacle];
                assert!((o.segment_clearance_nm(a, b) - brute_seg).abs() < 1e-12);
            }
            if brute_seg > 0.01 {
                assert_eq!(index.segment_nearest_walk(a, b, brute_seg - 0.01), None);
            }
            // primitives_near finds every obstacle within 1.5 Nm.
            let mut near = Vec::new();
            index.primitives_near(a, 1.5, &mut near);
            for (i, o) in obstacles.iter().enumerate() {
                if o.clearance_nm(a) < 1.5 && index.containing(a) != Some(i) {
                    assert!(
                        near.iter().any(|p| p.obstacle == i),
                        "obstacle {i} missed near {a:?}"
                    );
                }
            }
        }
    }

    /// A chart with a long coast (a wobbly ring of 4 000 edges), a lagoon's hole in it,
    /// a long line, and the small obstacles of [`field`].
    fn chart(seed: u64) -> Vec<Obstacle> {
        let ring = |c: Vec2, r: f64, n: usize| -> Vec<Vec2> {
            (0..n)
                .map(|k| {
                    let t = std::f64::consts::TAU * k as f64 / n as f64;
                    let w = 1.0 + 0.2 * (7.0 * t).sin() + 0.05 * (91.0 * t).sin();
                    c + Vec2::new(t.cos(), t.sin()) * (r * w)
                })
                .collect()
        };
        let mut obstacles = field(seed);
        obstacles.push(Obstacle::Polygon(Polygon::with_holes(
            ring(Vec2::new(20.0, 20.0), 12.0, 4000),
            vec![ring(Vec2::new(20.0, 20.0), 4.0, 300)],
        )));
        obstacles.push(Obstacle::Line(Polyline::new(
            (0..500)
                .map(|k| Vec2::new(k as f64 * 0.08, 42.0 + (k as f64 * 0.3).sin()))
                .collect(),
        )));
        obstacles
    }

    /// The distance from `p` to each obstacle's boundary by a scan of its parts.
    fn boundary_distance(o: &Obstacle, p: Vec2) -> f64 {
        match o {
            Obstacle::Circle(c) => (p.distance(c.center) - c.radius_nm).max(0.0),
            Obstacle::Polygon(poly) => poly
                .edges()
                .map(|(a, b)| point_segment_distance(p, a, b))
                .fold(f64::INFINITY, f64::min),
            Obstacle::Line(l) => l
                .segments()
                .map(|(a, b)| point_segment_distance(p, a, b))
                .fold(f64::INFINITY, f64::min),
        }
    }

    #[test]
    fn polyline_nearest_is_the_least_of_a_scan_of_every_segment() {
        // Random walks of short steps among small circles (listed per run), past a coast
        // and into a lagoon's polygon (walked), starting inside a polygon.
        for (seed, obstacles) in [(1u64, field(4)), (2, chart(5)), (3, chart(6))] {
            let index = ObstacleIndex::new(&obstacles);
            let mut s = seed;
            for walk in 0..12 {
                let mut p = Vec2::new(rng(&mut s) * 44.0 - 2.0, rng(&mut s) * 44.0 - 2.0);
                let mut points = vec![p];
                let steps = [0, 1, 5, 33, 200][walk % 5];
                for _ in 0..steps {
                    p += Vec2::new(rng(&mut s) - 0.5, rng(&mut s) - 0.5) * 0.4;
                    points.push(p);
                }
                let scan = |a: Vec2, b: Vec2| {
                    obstacles
                        .iter()
                        .map(|o| o.segment_clearance_nm(a, b))
                        .fold(f64::INFINITY, f64::min)
                };
                let got = index.polyline_nearest(&points).unwrap();
                if points.len() == 1 {
                    let brute = obstacles
                        .iter()
                        .map(|o| o.clearance_nm(points[0]))
                        .fold(f64::INFINITY, f64::min);
                    assert!((got.0.clearance_nm - brute).abs() < 1e-12);
                    continue;
                }
                let each: Vec<f64> = points.windows(2).map(|w| scan(w[0], w[1])).collect();
                let least = each.iter().copied().fold(f64::INFINITY, f64::min);
                assert!(
                    (got.0.clearance_nm - least).abs() < 1e-12,
                    "{seed} {walk}: {} vs {least}",
                    got.0.clearance_nm
                );
                // The first segment that comes that near, and an obstacle that does.
                let first = each.iter().position(|&c| c <= least + 1e-12).unwrap();
                assert_eq!(got.1, first, "{seed} {walk}");
                let (a, b) = (points[got.1], points[got.1 + 1]);
                assert!(
                    (obstacles[got.0.obstacle].segment_clearance_nm(a, b) - least).abs() < 1e-12
                );
            }
        }
    }

    #[test]
    fn nearest_each_matches_a_scan_of_every_obstacle() {
        // A chart, and circles alone (counted through the primitives' tree).
        let circles: Vec<Obstacle> = field(8)
            .into_iter()
            .filter(|o| matches!(o, Obstacle::Circle(_)))
            .collect();
        for obstacles in [chart(3), circles] {
            nearest_each_matches_a_scan_of(&obstacles);
        }
    }

    fn nearest_each_matches_a_scan_of(obstacles: &[Obstacle]) {
        let index = ObstacleIndex::new(obstacles);
        assert_eq!(
            index.boxes.is_none(),
            obstacles.iter().all(|o| matches!(o, Obstacle::Circle(_)))
        );
        let mut s = 5u64;
        let mut got = Vec::new();
        let mut within = Vec::new();
        for k in 0..400 {
            let p = Vec2::new(rng(&mut s) * 48.0 - 4.0, rng(&mut s) * 50.0 - 4.0);
            let range = [0.3, 1.5, 4.0][k % 3];
            index.nearest_each(p, range, &mut got);
            // Brute force: every obstacle whose boundary is nearer than the range, once,
            // in order, at its distance.
            let brute: Vec<(usize, f64)> = obstacles
                .iter()
                .enumerate()
                .map(|(i, o)| (i, boundary_distance(o, p)))
                .filter(|&(_, d)| d < range)
                .collect();
            assert_eq!(got.len(), brute.len(), "at {p:?} within {range}");
            // The nearest primitive of all: the least boundary distance; and whether any
            // is within a range.
            let least = obstacles
                .iter()
                .map(|o| boundary_distance(o, p))
                .fold(f64::INFINITY, f64::min);
            let nearest = index.nearest_primitive_nm(p);
            assert!(
                (nearest - least).abs() < 1e-12,
                "nearest primitive at {p:?}"
            );
            for r in [0.5 * least, least * (1.0 + 1e-9) + 1e-12, 2.0 * least + 0.1] {
                assert_eq!(
                    index.any_within(p, r),
                    r >= least,
                    "any within {r} of {p:?}"
                );
            }
            let free = index.clear_within_nm(p, 0.0, 0.05);
            assert!(
                free <= least && (free >= 0.5 * least || free == 0.0),
                "free {free}, nearest {least}"
            );
            for (&(i, n), &(j, d)) in got.iter().zip(&brute) {
                assert_eq!(i, j, "at {p:?}");
                assert!((n.clearance_nm - d).abs() < 1e-12, "obstacle {i} at {p:?}");
                assert!((n.point.distance(p) - n.clearance_nm).abs() < 1e-12 || d == 0.0);
            }
            // The same primitive as the nearest of each obstacle among a query's results,
            // in their order (the first of equals): ties go as before the walk.
            within.clear();
            index.primitives_within(p, range, &mut within);
            for q in &within {
                assert!(q.nearest(p).clearance_nm <= range * (1.0 + 1e-12));
            }
            within.sort_by_key(|q| q.obstacle);
            let scanned: Vec<(usize, Nearest)> = within
                .chunk_by(|a, b| a.obstacle == b.obstacle)
                .filter_map(|g| {
                    let mut best: Option<Nearest> = None;
                    for q in g {
                        let n = q.nearest(p);
                        if best.is_none_or(|b| n.clearance_nm < b.clearance_nm) {
                            best = Some(n);
                        }
                    }
                    best.filter(|b| b.clearance_nm < range)
                        .map(|b| (g[0].obstacle, b))
                })
                .collect();
            assert_eq!(got, scanned, "at {p:?} within {range}");
        }
    }

    #[test]
    fn nearest_each_breaks_ties_in_the_order_of_the_tree() {
        // A U whose arms are equally far from a point on its axis: one polygon, two
        // nearest edges. The walk takes the one a query's results give first.
        let u = Obstacle::Polygon(Polygon::new(vec![
            Vec2::new(-3.0, 0.0),
            Vec2::new(3.0, 0.0),
            Vec2::new(3.0, 6.0),
            Vec2::new(2.0, 6.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(-2.0, 1.0),
            Vec2::new(-2.0, 6.0),
            Vec2::new(-3.0, 6.0),
        ]));
        let obstacles = vec![u];
        let index = ObstacleIndex::new(&obstacles);
        let p = Vec2::new(0.0, 4.0);
        let mut got = Vec::new();
        index.nearest_each(p, 3.0, &mut got);
        let mut within = Vec::new();
        index.primitives_within(p, 3.0, &mut within);
        let first = within
            .iter()
            .map(|q| q.nearest(p))
            .fold(None, |best: Option<Nearest>, n| match best {
                Some(b) if b.clearance_nm <= n.clearance_nm => Some(b),
                _ => Some(n),
            })
            .unwrap();
        assert_eq!(got, vec![(0, first)]);
        assert!((first.clearance_nm - 2.0).abs() < 1e-12);
    }

    #[test]
    fn segment_near_and_annulus_near_match_a_scan_of_every_primitive() {
        let obstacles = chart(9);
        let index = ObstacleIndex::new(&obstacles);
        let mut all = Vec::new();
        for (i, o) in obstacles.iter().enumerate() {
            primitives_of(i, o, &mut all);
        }
        let mut s = 17u64;
        let (mut near_segments, mut near_annuli) = (0, 0);
        for k in 0..500 {
            let a = Vec2::new(rng(&mut s) * 48.0 - 4.0, rng(&mut s) * 50.0 - 4.0);
            let b = a + Vec2::new(rng(&mut s) - 0.5, rng(&mut s) - 0.5) * [0.2, 3.0][k % 2];
            let c = [0.1, 1.0, 2.5][k % 3];
            let brute = all.iter().any(|q| q.segment_clearance_nm(a, b) < c);
            assert_eq!(index.segment_near(a, b, c), brute, "{a:?}-{b:?} within {c}");
            near_segments += usize::from(brute);
            let outer = 0.2 + 2.0 * rng(&mut s);
            let inner = outer * rng(&mut s);
            let brute = all
                .iter()
                .any(|q| q.annulus_distance_nm(a, inner, outer) < c);
            assert_eq!(
                index.annulus_near(a, inner, outer, c),
                brute,
                "annulus at {a:?}"
            );
            near_annuli += usize::from(brute);
            // The bound is some near primitive's distance: at least the least one's.
            let least = all
                .iter()
                .map(|q| q.annulus_distance_nm(a, inner, outer))
                .fold(f64::INFINITY, f64::min);
            match index.annulus_near_bound(a, inner, outer, c) {
                None => assert!(!brute),
                Some(d) => assert!(brute && d >= least && d < c, "{d} {least} {c}"),
            }
        }
        // Both answers are exercised.
        assert!((100..450).contains(&near_segments), "{near_segments}");
        assert!((100..450).contains(&near_annuli), "{near_annuli}");
    }

    #[test]
    fn primitives_along_are_those_of_a_scan_in_the_order_of_the_box_query() {
        let obstacles = chart(5);
        let index = ObstacleIndex::new(&obstacles);
        let mut s = 29u64;
        let mut listed = 0;
        for k in 0..300 {
            // Long slanted legs across the big ring, and short ones.
            let a = Vec2::new(rng(&mut s) * 48.0 - 4.0, rng(&mut s) * 50.0 - 4.0);
            let b = a + Vec2::new(rng(&mut s) - 0.5, rng(&mut s) - 0.5) * [1.0, 40.0][k % 2];
            let c = [0.1, 1.0, 2.5][k % 3];
            // The box query lists them all (and more), in the tree's order.
            let (mid, reach) = ((a + b) * 0.5, 0.5 * a.distance(b) + c);
            let mut boxed = Vec::new();
            index.primitives_near(mid, reach, &mut boxed);
            let want: Vec<Primitive> = boxed
                .into_iter()
                .filter(|q| q.segment_clearance_nm(a, b) < c)
                .collect();
            let got: Vec<Primitive> = index.primitives_along(a, b, c).copied().collect();
            assert_eq!(got, want, "{a:?}-{b:?} within {c}");
            listed += got.len();
            // Within a box: the same, less those whose boxes miss it.
            let (lo, hi) = (a - Vec2::new(1.0, 2.0), a + Vec2::new(3.0, 0.5));
            let env = AABB::from_corners([lo.x, lo.y], [hi.x, hi.y]);
            let inside: Vec<Primitive> = want
                .iter()
                .filter(|q| q.envelope().intersects(&env))
                .copied()
                .collect();
            let got: Vec<Primitive> = index
                .primitives_along_in(a, b, c, lo, hi)
                .copied()
                .collect();
            assert_eq!(got, inside, "{a:?}-{b:?} in {lo:?}-{hi:?}");
        }
        assert!(listed > 10_000, "{listed}");
        // A box apart from the corridor holds nothing.
        let (a, b) = (Vec2::new(8.0, 20.0), Vec2::new(32.0, 20.0));
        assert!(index.primitives_along(a, b, 1.0).next().is_some());
        let far = index.primitives_along_in(a, b, 1.0, Vec2::new(40.0, 0.0), Vec2::new(50.0, 5.0));
        assert_eq!(far.count(), 0);
    }
}
