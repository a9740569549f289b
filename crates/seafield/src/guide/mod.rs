//! The global guide: the shortest safe path around the obstacles inflated by the safety
//! distance.
//!
//! [`shortest_safe_path`] (or a [`Guide`] built once and asked several times) returns the
//! shortest polyline from a start to a goal along which **every point** keeps at least the
//! clearance from every obstacle, or proves that there is none.
//!
//! # Method
//! 1. **Fast path.** When the straight segment is already safe it is the answer.
//! 2. **Separation test** (exact, `O(n log n)`). The obstacles inflated by the clearance
//!    are split into convex pieces (circles, and one capsule per polygon edge). Two
//!    overlapping pieces are joined by a short polyline inside their union, and every
//!    polyline is counted as it crosses the start–goal segment, with exact orientation
//!    predicates (obstacles dead on the straight track put polyline vertices on that
//!    segment's line). A weighted union-find looks for a cycle of overlapping pieces that
//!    winds around the goal but not the start (or the reverse). If it finds one, the goal
//!    is enclosed and the answer is [`GuidePath::Unreachable`]. Otherwise a path exists
//!    (nerve theorem), so the search below never has to exhaust a large graph to prove
//!    that none does. Pieces that only just touch (within rounding) are not counted as
//!    overlapping, so a claimed separation is certain; such a hair-thin gap is then left
//!    to the search, which finds it closed.
//! 3. **Visibility graph.** Circles of radius `r + c` are replaced by circumscribed regular
//!    polygons: 24 to 128 sides by size, so that a vertex lies at most about 1 % of the
//!    clearance outside the inflated circle. Polygon obstacles get circumscribed arcs at
//!    their convex vertices (concave vertices are not corners of the inflated outline).
//!    Both use a small margin (`c·1.001` plus 1e-12 of the largest coordinate), so the graph's outline lies outside
//!    the true inflated obstacles. The nodes are the outline's convex vertices, plus start
//!    and goal. A vertex that lies within the clearance of another obstacle is swallowed:
//!    it is not a node (checked lazily, once, through an R-tree).
//! 4. **Tangent rule and culling.** Every edge is tangent at both ends. A node state also
//!    remembers which side of the path its obstacle is on (left or right), so it only looks
//!    for neighbours inside the narrow wedge of directions that keep wrapping the same way:
//!    one exterior angle, about 15°. The wedge is queried in an R-tree of vertex groups,
//!    nearest distance band first. The candidate vertices of a circle are found from the
//!    analytic tangent angle, in `O(1)`. Nearer obstacles shadow the wedge: their true
//!    inflated discs, slightly shrunk, are binned by angle. A candidate farther than the
//!    disc in its bin is surely blocked and is never queued, and the farther bands are not
//!    queried once the whole wedge is shadowed.
//! 5. **Search.** A* from the `pathfinding` crate, with a Euclidean heuristic and integer
//!    micro-Nm costs (costs rounded up, heuristic down, so it stays consistent). Edges are
//!    evaluated *lazily*: an edge first enters the queue as an unverified state. Only when
//!    it is popped (that is, when it could be on a shortest path) is it checked exactly:
//!    the segment's clearance against the real obstacles, through an R-tree of circles and
//!    polygon edges, must be at least `c`. So every returned segment is exactly safe. The
//!    margins only affect which edges are tried.
//! 6. **Smoothing.** A waypoint is dropped when the segment joining its neighbours is
//!    exactly safe. This only shortens the path.
//!
//! If step 2 finds the goal reachable but the search fails, the passage is narrower than
//! the approximation tolerance (about 2 % of `c` over `2c`). The graph is then rebuilt
//! with 4× more vertices and a 10× smaller margin, up to twice.
//!
//! A start or goal that keeps the clearance but lies inside a circumscribed outline (the
//! ship re-planning from the safety boundary) is handled: its tangent tests are widened by
//! the angle that the outline's excess subtends, and the exact check decides.
//!
//! # Complexity
//! For `n` obstacle primitives (circles and polygon edges) and `V` ≈ 28·n graph vertices:
//! building is `O(n log n)`, and the separation test is `O(n log n + p)` for `p`
//! overlapping pairs. The search expands `E` states, those with `g + h` below the shortest
//! length. Each expansion costs an R-tree wedge query plus `O(1)` per group in the wedge,
//! and each popped edge costs one exact R-tree segment query. `E` is a few states per
//! obstacle near the ellipse with the start and goal as foci. An unreachable goal costs no
//! search at all.
//!
//! # Units
//! Nm in the local plane (x east, y north).

use std::fmt;
use std::sync::{Arc, OnceLock};

use pathfinding::prelude::astar;
use rstar::{AABB, RTree, RTreeObject};

mod level;
mod search;
#[cfg(test)]
mod tests;
mod topology;
mod visibility;

use level::*;
use search::*;
use topology::*;
use visibility::*;

use crate::geometry::Vec2;
use crate::index::{ObstacleBox, ObstacleIndex, Primitive, Shape, primitives_of};
use crate::obstacle::Obstacle;
use crate::plan::{Endpoint, UnreachableReason};

/// The answer of the global guide.
#[derive(Clone, Debug, PartialEq)]
pub enum GuidePath {
    /// A safe polyline from start to goal, Nm.
    Path(Vec<Vec2>),
    /// No safe path exists.
    Unreachable {
        /// Why.
        reason: UnreachableReason,
    },
}

impl GuidePath {
    /// The waypoints, start and goal included, or `None` when unreachable.
    pub fn points(&self) -> Option<&[Vec2]> {
        match self {
            GuidePath::Path(p) => Some(p),
            GuidePath::Unreachable { .. } => None,
        }
    }
    /// Length of the polyline in Nm, or `None` when unreachable.
    pub fn length_nm(&self) -> Option<f64> {
        self.points()
            .map(|p| p.windows(2).map(|w| w[0].distance(w[1])).sum())
    }
    /// True for [`GuidePath::Path`].
    pub fn is_path(&self) -> bool {
        matches!(self, GuidePath::Path(_))
    }
}

/// Shortest path from `start` to `goal` keeping at least `clearance_nm` from every obstacle.
///
/// A one-shot wrapper around [`Guide`]. When the straight segment is safe it is returned
/// without building anything. To query the same obstacles several times (for example to
/// re-plan from the ship's current position), build a [`Guide`] once instead.
pub fn shortest_safe_path(
    obstacles: &[Obstacle],
    start: Vec2,
    goal: Vec2,
    clearance_nm: f64,
) -> GuidePath {
    if clearance_nm.is_finite() && clearance_nm >= 0.0 && start.is_finite() && goal.is_finite() {
        let check = check_clearance(clearance_nm);
        if obstacles
            .iter()
            .all(|o| o.segment_clearance_nm(start, goal) >= check)
        {
            return GuidePath::Path(vec![start, goal]);
        }
    }
    Guide::new(obstacles, clearance_nm).path(start, goal)
}

/// What one query did, for diagnostics and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GuideStats {
    /// The straight segment was safe and was returned as it is.
    pub straight: bool,
    /// The separation test proved the goal unreachable.
    pub separated: bool,
    /// Approximation level whose graph gave the path (0 is the coarsest), if any.
    pub level: Option<usize>,
    /// Graph states expanded by A*, over all levels tried.
    pub expansions: usize,
    /// Exact segment-clearance checks of graph edges, over all levels tried.
    pub edge_checks: usize,
    /// Candidate edges queued (before their exact check), over all levels tried.
    pub edges_queued: usize,
    /// The path came from the coarse outline's graph ([`GuideChart::coarse`]).
    pub coarse: bool,
}

/// The obstacles a guide avoids, with the R-trees of their primitives and polygon boxes:
/// built once and shared (cheaply cloned) by the guides of every clearance over them, and,
/// from [`GuideChart::from_index`], with the planner's [`ObstacleIndex`], so that a chart's
/// primitives are bulk-loaded once per scenario.
///
/// The guide's outline (circles and rings) and its list of primitives for the separation
/// test are made from the obstacles on the first query that needs a graph: a query whose
/// straight segment is safe costs only the trees.
#[derive(Clone)]
pub struct GuideChart<'a> {
    inner: Arc<ChartInner<'a>>,
}

struct ChartInner<'a> {
    obstacles: Obstacles<'a>,
    /// The obstacles the guide avoids, as indices into `obstacles` in their order (when
    /// `keep` is `None`: all the finite ones).
    ids: Vec<usize>,
    /// For a chart of some of the index's obstacles: which it keeps, by index. The trees
    /// hold all of them; queries pass over the others.
    keep: Option<Vec<bool>>,
    primitives: Arc<RTree<Primitive>>,
    polygons: Arc<RTree<ObstacleBox>>,
    /// The first non-finite obstacle, by its position among those kept.
    invalid: Option<UnreachableReason>,
    /// The largest coordinate magnitude (at least 1), for rounding slacks.
    scale: f64,
    shapes: OnceLock<Shapes>,
    coarse: Option<Coarse>,
}

/// A coarser outline of the large obstacles for a first search ([`GuideChart::coarse`]).
struct Coarse {
    /// How far the outline may be from the obstacles' boundaries, Nm.
    tolerance: f64,
    /// Obstacles of more edges than this are simplified.
    min_edges: usize,
    shapes: OnceLock<Shapes>,
}

/// The obstacles, borrowed (a scenario's) or owned (a local guide's lines near a stall).
enum Obstacles<'a> {
    Borrowed(&'a [Obstacle]),
    Owned(Vec<Obstacle>),
}

impl std::ops::Deref for Obstacles<'_> {
    type Target = [Obstacle];
    fn deref(&self) -> &[Obstacle] {
        match self {
            Obstacles::Borrowed(o) => o,
            Obstacles::Owned(o) => o,
        }
    }
}

/// What the graph and the separation test are made of, by the guide's own obstacle
/// numbering (position among the chart's kept obstacles).
struct Shapes {
    circles: Vec<(Vec2, f64)>,
    rings: Vec<Vec<Vec2>>,
    primitives: Vec<Primitive>,
    /// The rings and polylines among `primitives`, for the separation test.
    runs: Vec<Run>,
}

impl fmt::Debug for GuideChart<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GuideChart")
            .field("obstacles", &self.inner.ids.len())
            .field("primitives", &self.inner.primitives.size())
            .field("shared", &self.inner.keep.is_some())
            .finish_non_exhaustive()
    }
}

fn finite(o: &Obstacle) -> bool {
    o.vertices().all(|v| v.is_finite())
        && match o {
            Obstacle::Circle(c) => c.center.is_finite() && c.radius_nm.is_finite(),
            _ => true,
        }
}

impl<'a> GuideChart<'a> {
    /// A chart of `obstacles` with trees of its own (non-finite obstacles left out of
    /// them: every query then answers [`GuidePath::Unreachable`]).
    pub fn new(obstacles: &'a [Obstacle]) -> GuideChart<'a> {
        Self::build(Obstacles::Borrowed(obstacles))
    }

    /// [`GuideChart::new`] of obstacles it keeps.
    pub fn owned(obstacles: Vec<Obstacle>) -> GuideChart<'a> {
        Self::build(Obstacles::Owned(obstacles))
    }

    fn build(obstacles: Obstacles<'a>) -> GuideChart<'a> {
        let mut prims = Vec::new();
        let mut boxes = Vec::new();
        let mut ids = Vec::new();
        for (i, o) in obstacles.iter().enumerate() {
            if !finite(o) {
                continue;
            }
            ids.push(i);
            primitives_of(i, o, &mut prims);
            if matches!(o, Obstacle::Polygon(_)) {
                boxes.push(ObstacleBox::of(i, o));
            }
        }
        let invalid = (ids.len() < obstacles.len()).then(|| {
            let index = (0..obstacles.len())
                .find(|&i| !finite(&obstacles[i]))
                .unwrap_or(0);
            UnreachableReason::NonFiniteObstacle { index }
        });
        let scale = scale_of(&obstacles, &ids);
        GuideChart {
            inner: Arc::new(ChartInner {
                obstacles,
                ids,
                keep: None,
                primitives: Arc::new(RTree::bulk_load(prims)),
                polygons: Arc::new(RTree::bulk_load(boxes)),
                invalid,
                scale,
                shapes: OnceLock::new(),
                coarse: None,
            }),
        }
    }

    /// The chart of all the obstacles of `index`, sharing its trees: nothing is loaded.
    /// The obstacles are expected finite (a validated scenario's).
    pub fn from_index(index: &ObstacleIndex<'a>) -> GuideChart<'a> {
        let obstacles = index.obstacles();
        Self::shared(index, (0..obstacles.len()).collect(), None)
    }

    /// The chart of the obstacles `ids` of `index` (indices into its obstacles, in
    /// increasing order), sharing its trees: queries pass over the other obstacles'
    /// primitives, and the answers are those of a guide over these obstacles alone.
    pub fn from_index_subset(index: &ObstacleIndex<'a>, ids: Vec<usize>) -> GuideChart<'a> {
        let mut keep = vec![false; index.obstacles().len()];
        for &i in &ids {
            keep[i] = true;
        }
        Self::shared(index, ids, Some(keep))
    }

    fn shared(index: &ObstacleIndex<'a>, ids: Vec<usize>, keep: Option<Vec<bool>>) -> Self {
        let obstacles = index.obstacles();
        let (primitives, polygons) = index.shared_trees();
        let invalid = ids
            .iter()
            .position(|&i| !finite(&obstacles[i]))
            .map(|index| UnreachableReason::NonFiniteObstacle { index });
        let scale = scale_of(obstacles, &ids);
        GuideChart {
            inner: Arc::new(ChartInner {
                obstacles: Obstacles::Borrowed(obstacles),
                ids,
                keep,
                primitives,
                polygons,
                invalid,
                scale,
                shapes: OnceLock::new(),
                coarse: None,
            }),
        }
    }

    /// Number of obstacles the guide avoids.
    pub fn len(&self) -> usize {
        self.inner.ids.len()
    }

    /// True when the guide avoids no obstacle.
    pub fn is_empty(&self) -> bool {
        self.inner.ids.is_empty()
    }

    /// The chart with a coarse outline for a first search: every obstacle of more than
    /// `min_edges` edges (a coast) is outlined by its Douglas–Peucker simplification
    /// within `tolerance_nm` ([`crate::geometry::simplify`]), inflated by the clearance
    /// plus the tolerance, so that the outline still lies outside the true inflated
    /// obstacles. The graph's nodes then number in proportion to the coast's shape, not
    /// to its vertices (a coast of 10⁶ vertices gives thousands). Only the nodes come from
    /// it: every node and edge is still checked exactly against the true primitives, so a
    /// path found is exactly safe. When the coarse graph has no path (a passage narrower
    /// than the tolerance allows), the exact graph and the separation test answer as
    /// without it, so "unreachable" stays a proof. A chart with no such obstacle, or one
    /// already shared with a guide, is returned as it is.
    pub fn coarse(mut self, tolerance_nm: f64, min_edges: usize) -> GuideChart<'a> {
        if !(tolerance_nm > 0.0 && tolerance_nm.is_finite()) {
            return self;
        }
        if let Some(inner) = Arc::get_mut(&mut self.inner) {
            let big = inner
                .ids
                .iter()
                .any(|&i| edges_of(&inner.obstacles[i]) > min_edges);
            if big {
                inner.coarse = Some(Coarse {
                    tolerance: tolerance_nm,
                    min_edges,
                    shapes: OnceLock::new(),
                });
            }
        }
        self
    }

    fn kept(&self, obstacle: usize) -> bool {
        self.inner.keep.as_ref().is_none_or(|k| k[obstacle])
    }
}

/// Number of boundary edges (segments) of an obstacle; 0 for a circle.
fn edges_of(o: &Obstacle) -> usize {
    match o {
        Obstacle::Circle(_) => 0,
        Obstacle::Polygon(p) => p.edge_count(),
        Obstacle::Line(l) => l.points().len().saturating_sub(1),
    }
}

/// The largest coordinate magnitude of the obstacles `ids` (at least the smallest normal f64).
fn scale_of(obstacles: &[Obstacle], ids: &[usize]) -> f64 {
    ids.iter().fold(f64::MIN_POSITIVE, |scale, &i| {
        let (lo, hi) = obstacles[i].bounds();
        scale
            .max(lo.x.abs())
            .max(lo.y.abs())
            .max(hi.x.abs())
            .max(hi.y.abs())
    })
}

impl ChartInner<'_> {
    fn shapes(&self) -> &Shapes {
        self.shapes.get_or_init(|| self.make_shapes(None))
    }

    /// The coarse outline's shapes and its tolerance, if the chart has one.
    fn coarse_shapes(&self) -> Option<(&Shapes, f64)> {
        let c = self.coarse.as_ref()?;
        let shapes = c
            .shapes
            .get_or_init(|| self.make_shapes(Some((c.tolerance, c.min_edges))));
        Some((shapes, c.tolerance))
    }

    /// The outline and the separation test's inputs; with `coarse`, `(tolerance,
    /// min_edges)`, the rings of the large obstacles simplified (only the outline is used
    /// then: no separation test is made of it).
    fn make_shapes(&self, coarse: Option<(f64, usize)>) -> Shapes {
        let mut circles = Vec::new();
        let mut rings = Vec::new();
        let mut primitives = Vec::new();
        let mut runs = Vec::new();
        for (i, &id) in self.ids.iter().enumerate() {
            let o = &self.obstacles[id];
            if !finite(o) {
                continue;
            }
            let simplify = |pts: &[Vec2], closed: bool| -> Vec<Vec2> {
                match coarse {
                    Some((tol, min)) if edges_of(o) > min => {
                        crate::geometry::simplify(pts, tol, closed)
                    }
                    _ => pts.to_vec(),
                }
            };
            match o {
                Obstacle::Circle(c) => {
                    let r = c.radius_nm.max(0.0);
                    circles.push((c.center, r));
                    primitives.push(Primitive::new(
                        i,
                        Shape::Circle {
                            center: c.center,
                            radius_nm: r,
                        },
                    ));
                }
                Obstacle::Polygon(p) => {
                    if coarse.is_none() {
                        let mut start = primitives.len();
                        for ring in std::iter::once(p).chain(p.holes()) {
                            let len = ring.vertices().len();
                            runs.push(Run {
                                start,
                                len,
                                closed: true,
                            });
                            start += len;
                        }
                        primitives_of(i, o, &mut primitives);
                        debug_assert_eq!(start, primitives.len());
                    }
                    let outer = simplify(p.vertices(), true);
                    push_ring(&mut rings, &mut circles, outer.into_iter());
                    // A hole's water is inside its ring: walked clockwise, the water is on
                    // the right as it is outside the outer ring, so its water-side convex
                    // corners (the polygon's reflex corners) become nodes.
                    for h in p.holes() {
                        let hole = simplify(h.vertices(), true);
                        push_ring(&mut rings, &mut circles, hole.into_iter().rev());
                    }
                }
                Obstacle::Line(l) => {
                    let pts = l.points();
                    if coarse.is_none() {
                        if pts.len() != 1 {
                            runs.push(Run {
                                start: primitives.len(),
                                len: pts.len() - 1,
                                closed: false,
                            });
                        }
                        primitives_of(i, o, &mut primitives);
                    }
                    let pts = simplify(pts, false);
                    // A zero-width ring, out along the line and back: its ends are spikes
                    // that turn by π, and each bend is a convex corner on one of the passes.
                    let back = pts.iter().rev().skip(1).take(pts.len().saturating_sub(2));
                    push_ring(&mut rings, &mut circles, pts.iter().chain(back).copied());
                }
            }
        }
        Shapes {
            circles,
            rings,
            primitives,
            runs,
        }
    }
}

/// The obstacles prepared for shortest-safe-path queries at one clearance.
///
/// Building it is cheap: it holds a [`GuideChart`] (the R-trees, built once and shared).
/// The visibility graph and the separation test are built on the first query that needs
/// them, then shared by later queries. `Guide` is `Send + Sync`.
pub struct Guide<'a> {
    clearance: f64,
    /// The clearance every segment is checked against: `clearance`, or a tiny positive
    /// value when it is 0, so that a path never passes through an obstacle.
    check: f64,
    invalid: Option<UnreachableReason>,
    chart: GuideChart<'a>,
    scale: f64,
    topology: OnceLock<Topology>,
    levels: [OnceLock<Level>; LEVELS],
    /// The coarse outline's graph ([`GuideChart::coarse`]), searched first.
    coarse_level: OnceLock<Level>,
}

impl fmt::Debug for Guide<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Guide")
            .field("clearance_nm", &self.clearance)
            .field("chart", &self.chart)
            .field("invalid", &self.invalid)
            .finish_non_exhaustive()
    }
}

/// Number of approximation levels tried (each 4× finer than the previous one).
pub(super) const LEVELS: usize = 3;
/// Costs are integer micro-Nm.
pub(super) const MICRO: f64 = 1e6;
/// Clearance used instead of 0, Nm.
pub(super) const MIN_CLEARANCE: f64 = 1e-9;
/// Angular tolerance of the tangent tests, rad.
pub(super) const ANGLE_TOL: f64 = 1e-9;
pub(super) const NONE: u32 = u32::MAX;
pub(super) const UNSEEN: u64 = u64::MAX;
pub(super) const START: u32 = 0;
pub(super) const GOAL: u32 = 1;

/// `points`, a path from the lifted ends `s2` to `g2` ([`Guide::lift`]), with the legs
/// from `start` and to `goal` where they were lifted.
fn with_legs(start: Vec2, goal: Vec2, s2: Vec2, g2: Vec2, mut points: Vec<Vec2>) -> Vec<Vec2> {
    if s2 != start {
        points.insert(0, start);
    }
    if g2 != goal {
        points.push(goal);
    }
    points
}

pub(super) fn check_clearance(c: f64) -> f64 {
    if c > 0.0 { c } else { MIN_CLEARANCE }
}

impl<'a> Guide<'a> {
    /// Prepares `obstacles` for paths keeping at least `clearance_nm` from them (a chart
    /// of their own: [`GuideChart::new`]).
    ///
    /// Polygons are expected to be valid (see [`crate::Scenario::validate`]). A non-finite
    /// obstacle or clearance makes every query answer [`GuidePath::Unreachable`].
    pub fn new(obstacles: &'a [Obstacle], clearance_nm: f64) -> Guide<'a> {
        Guide::on(GuideChart::new(obstacles), clearance_nm)
    }

    /// A guide over `chart` (shared, not copied) keeping at least `clearance_nm`.
    pub fn on(chart: GuideChart<'a>, clearance_nm: f64) -> Guide<'a> {
        let mut invalid = None;
        if !(clearance_nm.is_finite() && clearance_nm >= 0.0) {
            invalid = Some(UnreachableReason::InvalidClearance { clearance_nm });
        }
        if let Some(reason) = &chart.inner.invalid {
            invalid.get_or_insert(reason.clone());
        }
        Guide {
            clearance: clearance_nm,
            check: check_clearance(clearance_nm),
            invalid,
            scale: chart.inner.scale,
            chart,
            topology: OnceLock::new(),
            levels: std::array::from_fn(|_| OnceLock::new()),
            coarse_level: OnceLock::new(),
        }
    }

    /// The chart the guide avoids.
    pub fn chart(&self) -> &GuideChart<'a> {
        &self.chart
    }

    fn shapes(&self) -> &Shapes {
        self.chart.inner.shapes()
    }

    /// The clearance the guide keeps, Nm.
    pub fn clearance_nm(&self) -> f64 {
        self.clearance
    }

    /// Shortest safe path from `start` to `goal`.
    ///
    /// Start and goal must themselves have the clearance. Otherwise the answer is
    /// [`GuidePath::Unreachable`], and its reason says which one is too close.
    pub fn path(&self, start: Vec2, goal: Vec2) -> GuidePath {
        self.path_with_stats(start, goal).0
    }

    /// [`Guide::path`] and what the query did.
    pub fn path_with_stats(&self, start: Vec2, goal: Vec2) -> (GuidePath, GuideStats) {
        let mut stats = GuideStats::default();
        let unreachable = |reason: UnreachableReason| GuidePath::Unreachable { reason };
        if let Some(reason) = &self.invalid {
            return (unreachable(reason.clone()), stats);
        }
        for (end, p) in [(Endpoint::Start, start), (Endpoint::Goal, goal)] {
            if !p.is_finite() {
                return (
                    unreachable(UnreachableReason::NonFiniteEnd { end, at: p }),
                    stats,
                );
            }
            let cl = self.clearance_below(p, self.check);
            if cl < self.check {
                return (
                    unreachable(UnreachableReason::EndTooClose {
                        end,
                        at: p,
                        distance_nm: cl,
                        clearance_nm: self.clearance,
                    }),
                    stats,
                );
            }
        }
        if self.segment_clear(start, goal) {
            stats.straight = true;
            return (GuidePath::Path(vec![start, goal]), stats);
        }
        // An end on (or just off) an obstacle's safety boundary is inside the graph's
        // outline there, whose corners stand off the boundary: from it, only the edges to
        // a corner within a fraction of the outline's side clear the obstacle, and the
        // search may find the way round the far side (a stall at the safety distance, a
        // start on the boundary: 2.4 times the shortest length found). The search then
        // goes from the point a little way straight out, the first (or last) leg joining
        // the two; they are connected, so when it finds nothing the answer is the end's own.
        let (s2, g2) = (self.lift(start), self.lift(goal));
        if (s2, g2) != (start, goal) {
            let (lifted, lifted_stats) = self.path_between(s2, g2, stats);
            if let GuidePath::Path(points) = lifted {
                let points = with_legs(start, goal, s2, g2, points);
                return (GuidePath::Path(points), lifted_stats);
            }
            stats = lifted_stats;
        }
        self.path_between(start, goal, stats)
    }

    /// `p`, or when it is within the coarsest graph's outline of an obstacle (closer to
    /// it than the clearance plus the outline's largest excess), the point straight out
    /// from the nearest obstacle point just beyond that outline: `p` itself when the way
    /// out is not clear.
    fn lift(&self, p: Vec2) -> Vec2 {
        // No outline stands farther off than a circle's of radius 0 or a ring's corner
        // (a circle's grows with its radius: the nearest obstacle's own is taken).
        let circle0 = crate::index::Shape::Circle {
            center: p,
            radius_nm: 0.0,
        };
        let corner = crate::index::Shape::Edge { a: p, b: p };
        let first = level::outline_excess(self, &circle0).max(level::outline_excess(self, &corner));
        let Some((near, band)) = self
            .chart
            .inner
            .primitives
            // A little more than the smallest outline's reach: circles up to ~20
            // clearances across stand off more, and their own excess is taken.
            .locate_within_distance([p.x, p.y], (1.05 * self.check + first).powi(2))
            .filter(|q| self.chart.kept(q.obstacle))
            .map(|q| (q.nearest(p), level::outline_excess(self, &q.shape)))
            .min_by(|a, b| a.0.clearance_nm.total_cmp(&b.0.clearance_nm))
        else {
            return p;
        };
        let reach = self.check + band;
        if near.clearance_nm >= reach {
            return p;
        }
        let Some(out) = (p - near.point).normalized() else {
            return p;
        };
        // Twice the excess out: past the outline's corners, so that every tangent edge
        // from there clears the obstacle.
        let lifted = near.point + out * (self.check + 2.0 * band);
        if lifted.is_finite()
            && self.clearance_below(lifted, reach) >= reach
            && self.segment_clear(p, lifted)
        {
            lifted
        } else {
            p
        }
    }

    /// [`Guide::path_with_stats`] past the checks of the ends and the straight segment.
    fn path_between(
        &self,
        start: Vec2,
        goal: Vec2,
        mut stats: GuideStats,
    ) -> (GuidePath, GuideStats) {
        let unreachable = |reason: UnreachableReason| GuidePath::Unreachable { reason };
        if let Some((shapes, tolerance)) = self.chart.inner.coarse_shapes() {
            let lv = self
                .coarse_level
                .get_or_init(|| Level::build(self, shapes, 0, tolerance));
            if let Some(points) = self.search(lv, start, goal, f64::INFINITY, &mut stats) {
                stats.coarse = true;
                return (GuidePath::Path(self.smooth(points)), stats);
            }
        }
        if self.topology().separates(start, goal) {
            stats.separated = true;
            return (
                unreachable(UnreachableReason::Separated {
                    clearance_nm: self.clearance,
                }),
                stats,
            );
        }
        for level in 0..LEVELS {
            let lv =
                self.levels[level].get_or_init(|| Level::build(self, self.shapes(), level, 0.0));
            let found = self.search(lv, start, goal, f64::INFINITY, &mut stats);
            if let Some(points) = found {
                stats.level = Some(level);
                return (GuidePath::Path(self.smooth(points)), stats);
            }
        }
        let finest = self.levels[LEVELS - 1].get().map_or(0.0, |l| l.max_excess);
        (
            unreachable(UnreachableReason::NoGap {
                clearance_nm: self.clearance,
                tolerance_nm: 2.0 * finest,
            }),
            stats,
        )
    }

    /// The shortest safe path from `start` to `goal` when it is at most `bound_nm` long:
    /// what [`Guide::path`] answers then (up to ties between paths of the same length),
    /// found by a search that never looks at a node farther than `bound_nm` by way of it
    /// (a node `q` with `|start − q| + |q − goal| > bound_nm`). `None` when the coarsest
    /// graph has no path that short: that proves nothing (the path may be longer, or need a
    /// finer graph), and the caller asks [`Guide::path`]. A chart with a coarse outline
    /// ([`GuideChart::coarse`]) is searched on it first, as [`Guide::path`] does: a path
    /// from it is exactly safe but may be a little longer than the shortest.
    ///
    /// A search of a long open corridor otherwise looks down each node's wedge to the
    /// far end: 115 000 instructions per expansion on a 300 Nm route past 3 000 circles.
    pub fn path_within_length(&self, start: Vec2, goal: Vec2, bound_nm: f64) -> Option<Vec<Vec2>> {
        if !self.ends_searchable(start, goal) {
            return None;
        }
        if self.segment_clear(start, goal) {
            return Some(vec![start, goal]);
        }
        self.lifted(start, goal, bound_nm, |s, g, b| {
            // As in `path_with_stats`, a chart with a coarse outline is searched on it first.
            if let Some((shapes, tolerance)) = self.chart.inner.coarse_shapes() {
                let lv = self
                    .coarse_level
                    .get_or_init(|| Level::build(self, shapes, 0, tolerance));
                if let Some(points) = self.search(lv, s, g, b, &mut GuideStats::default()) {
                    let points = self.smooth(points);
                    if crate::geometry::polyline_length_nm(&points) <= b {
                        return Some(points);
                    }
                }
            }
            self.within_length_at(0, s, g, b)
        })
    }

    /// `search(start, goal, bound_nm)` from the ends lifted off the obstacles' outlines
    /// ([`Guide::lift`]), with the legs to them and the bound less their lengths; from the
    /// ends themselves when that finds nothing.
    fn lifted(
        &self,
        start: Vec2,
        goal: Vec2,
        bound_nm: f64,
        search: impl Fn(Vec2, Vec2, f64) -> Option<Vec<Vec2>>,
    ) -> Option<Vec<Vec2>> {
        let (s2, g2) = (self.lift(start), self.lift(goal));
        if (s2, g2) != (start, goal) {
            let legs = start.distance(s2) + goal.distance(g2);
            if let Some(points) = search(s2, g2, bound_nm - legs) {
                return Some(with_legs(start, goal, s2, g2, points));
            }
        }
        search(start, goal, bound_nm)
    }

    /// [`Guide::path_within_length`], trying the finer graphs in turn when the coarsest
    /// has no path that short: for a bound that a known safe route meets (a plan that
    /// reached), where the coarsest graph's corners can close a gap the route went
    /// through, and its answer (the way round) is then no shortest path at all. The
    /// finer graphs are built only then.
    pub fn path_within_length_refined(
        &self,
        start: Vec2,
        goal: Vec2,
        bound_nm: f64,
    ) -> Option<Vec<Vec2>> {
        self.path_within_length(start, goal, bound_nm).or_else(|| {
            if !self.ends_searchable(start, goal) {
                return None;
            }
            self.lifted(start, goal, bound_nm, |s, g, b| {
                (1..LEVELS).find_map(|level| self.within_length_at(level, s, g, b))
            })
        })
    }

    /// A valid chart, and both ends finite and at the clearance: else no search answers.
    fn ends_searchable(&self, start: Vec2, goal: Vec2) -> bool {
        self.invalid.is_none()
            && start.is_finite()
            && goal.is_finite()
            && self.clearance_below(start, self.check) >= self.check
            && self.clearance_below(goal, self.check) >= self.check
    }

    /// The bounded search of [`Guide::path_within_length`] on the exact graph of `level`.
    fn within_length_at(
        &self,
        level: usize,
        start: Vec2,
        goal: Vec2,
        bound_nm: f64,
    ) -> Option<Vec<Vec2>> {
        let lv = self.levels[level].get_or_init(|| Level::build(self, self.shapes(), level, 0.0));
        let points = self.search(lv, start, goal, bound_nm, &mut GuideStats::default())?;
        let points = self.smooth(points);
        (crate::geometry::polyline_length_nm(&points) <= bound_nm).then_some(points)
    }

    /// Clearance of point `p` from the nearest obstacle, Nm (0 inside), when it is below
    /// `bound`; otherwise some value at least `bound` (infinity). Only the primitives
    /// within `bound` are looked at, so that a chart shared with other obstacles needs no
    /// nearest-neighbour search past them.
    fn clearance_below(&self, p: Vec2, bound: f64) -> f64 {
        if self.inside_polygon(p) {
            return 0.0;
        }
        // A clearance below the bound has its square at most the bound's (rounding is
        // monotone), so the query finds it.
        self.chart
            .inner
            .primitives
            .locate_within_distance([p.x, p.y], bound * bound)
            .filter(|q| self.chart.kept(q.obstacle))
            .map(|q| q.nearest(p).clearance_nm)
            .fold(f64::INFINITY, f64::min)
    }

    fn inside_polygon(&self, p: Vec2) -> bool {
        let chart = &*self.chart.inner;
        chart
            .polygons
            .locate_in_envelope_intersecting(&AABB::from_point([p.x, p.y]))
            .any(|b| {
                if !self.chart.kept(b.obstacle) {
                    return false;
                }
                let Obstacle::Polygon(poly) = &chart.obstacles[b.obstacle] else {
                    return false;
                };
                crate::index::polygon_contains(
                    &chart.primitives,
                    b.obstacle,
                    poly,
                    b.envelope.upper()[0],
                    p,
                )
            })
    }

    /// True when no obstacle is within `distance` of point `p` (nor contains it).
    fn point_clear(&self, p: Vec2, distance: f64) -> bool {
        !self
            .chart
            .inner
            .primitives
            .locate_within_distance([p.x, p.y], distance * distance)
            .any(|q| self.chart.kept(q.obstacle))
            && !self.inside_polygon(p)
    }

    /// The exact test: every point of segment `a`–`b` keeps at least the clearance from
    /// every obstacle. The ends are assumed outside polygons (start, goal and graph nodes
    /// are), so polygon edges are enough.
    fn segment_clear(&self, a: Vec2, b: Vec2) -> bool {
        let sel = SegmentNear {
            a,
            b,
            clearance: self.check,
            slack: 1e-9 * self.scale,
            keep: self.chart.inner.keep.as_deref(),
        };
        self.chart
            .inner
            .primitives
            .locate_with_selection_function(sel)
            .next()
            .is_none()
    }

    fn topology(&self) -> &Topology {
        self.topology.get_or_init(|| {
            let shapes = self.shapes();
            Topology::new(&shapes.primitives, &shapes.runs, self.check, self.scale)
        })
    }

    /// Drops every waypoint whose neighbours see each other safely.
    fn smooth(&self, points: Vec<Vec2>) -> Vec<Vec2> {
        let n = points.len();
        if n <= 2 {
            return points;
        }
        let mut out = vec![points[0]];
        for i in 1..n - 1 {
            let last = *out.last().unwrap_or(&points[0]);
            if points[i] == last {
                continue;
            }
            if !self.segment_clear(last, points[i + 1]) {
                out.push(points[i]);
            }
        }
        out.push(points[n - 1]);
        out
    }

    /// A* over the visibility graph of `level`; the waypoints, or `None` when it exhausts.
    fn search(
        &self,
        level: &Level,
        start: Vec2,
        goal: Vec2,
        limit_nm: f64,
        stats: &mut GuideStats,
    ) -> Option<Vec<Vec2>> {
        // Only a clearance below `check + max_excess` gives a depth.
        let deep = self.check + level.max_excess;
        let depth = |p: Vec2| 2.0 * (deep - self.clearance_below(p, deep)).max(0.0);
        let scale = self
            .scale
            .max(start.x.abs())
            .max(start.y.abs())
            .max(goal.x.abs())
            .max(goal.y.abs());
        let ctx = Search {
            guide: self,
            level,
            start,
            goal,
            eps: 1e-12 * scale,
            start_depth: depth(start),
            goal_depth: depth(goal),
            // Costs are rounded up by under a micro-Nm per edge: the limit allows for it.
            limit: if limit_nm.is_finite() {
                ((limit_nm + 1e-9 * scale) * MICRO).ceil() as u64 + 1024
            } else {
                u64::MAX
            },
        };
        let ids = 2 + 2 * level.nodes.len();
        let mut st = SearchState {
            g_exp: vec![UNSEEN; ids],
            g_conf: vec![UNSEEN; ids],
            expansions: 0,
            edge_checks: 0,
            queued: 0,
            cands: Vec::new(),
            groups: Vec::new(),
            shadow: Shadow::default(),
        };
        st.g_conf[START as usize] = 0;
        let found = astar(
            &St::At(START),
            |s| match *s {
                St::At(id) => ctx.expand(id, &mut st),
                St::Via(from, to) => ctx.verify(from, to, &mut st),
            },
            |s| match *s {
                St::At(id) | St::Via(_, id) => ctx.heuristic(id),
            },
            |s| *s == St::At(GOAL),
        );
        stats.expansions += st.expansions;
        stats.edge_checks += st.edge_checks;
        stats.edges_queued += st.queued;
        let (states, _cost) = found?;
        let points: Vec<Vec2> = states
            .iter()
            .filter_map(|s| match *s {
                St::At(id) => Some(ctx.pos(id)),
                St::Via(..) => None,
            })
            .collect();
        Some(points)
    }
}

/// Adds a ring (open, the solid on its left) to the guide's rings, repeats dropped; one
/// left point becomes a point obstacle.
pub(super) fn push_ring(
    rings: &mut Vec<Vec<Vec2>>,
    circles: &mut Vec<(Vec2, f64)>,
    v: impl Iterator<Item = Vec2>,
) {
    let mut ring: Vec<Vec2> = Vec::new();
    for v in v {
        if ring.last() != Some(&v) {
            ring.push(v);
        }
    }
    while ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    match ring.len() {
        0 => {}
        1 => circles.push((ring[0], 0.0)), // a point: nodes around it
        _ => rings.push(ring),
    }
}

/// An axis-aligned box with an id, for R-trees of polygons and vertex groups.
#[derive(Clone, Debug)]
pub(super) struct BoxEntry {
    envelope: AABB<[f64; 2]>,
    id: u32,
}

impl RTreeObject for BoxEntry {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        self.envelope
    }
}
