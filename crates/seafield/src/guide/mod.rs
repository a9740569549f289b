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
use std::sync::OnceLock;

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
use crate::index::{Primitive, Shape, primitives_of};
use crate::obstacle::{Obstacle, Polygon};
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
}

/// The obstacles prepared for shortest-safe-path queries at one clearance.
///
/// Building it is cheap (`O(n log n)` R-trees). The visibility graph and the separation
/// test are built on the first query that needs them, then shared by later queries.
/// `Guide` is `Send + Sync`.
pub struct Guide {
    clearance: f64,
    /// The clearance every segment is checked against: `clearance`, or a tiny positive
    /// value when it is 0, so that a path never passes through an obstacle.
    check: f64,
    invalid: Option<UnreachableReason>,
    circles: Vec<(Vec2, f64)>,
    rings: Vec<Vec<Vec2>>,
    /// The polygons with their index among the obstacles (their primitives' `obstacle`).
    polygons: Vec<(usize, Polygon)>,
    polygon_tree: RTree<BoxEntry>,
    primitives: Vec<Primitive>,
    /// The rings and polylines among `primitives`, for the separation test.
    runs: Vec<Run>,
    primitive_tree: RTree<Primitive>,
    scale: f64,
    topology: OnceLock<Topology>,
    levels: [OnceLock<Level>; LEVELS],
}

impl fmt::Debug for Guide {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Guide")
            .field("clearance_nm", &self.clearance)
            .field("circles", &self.circles.len())
            .field("polygons", &self.polygons.len())
            .field("primitives", &self.primitives.len())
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

pub(super) fn check_clearance(c: f64) -> f64 {
    if c > 0.0 { c } else { MIN_CLEARANCE }
}

impl Guide {
    /// Prepares `obstacles` for paths keeping at least `clearance_nm` from them.
    ///
    /// Polygons are expected to be valid (see [`crate::Scenario::validate`]). A non-finite
    /// obstacle or clearance makes every query answer [`GuidePath::Unreachable`].
    pub fn new(obstacles: &[Obstacle], clearance_nm: f64) -> Guide {
        let mut invalid = None;
        if !(clearance_nm.is_finite() && clearance_nm >= 0.0) {
            invalid = Some(UnreachableReason::InvalidClearance { clearance_nm });
        }
        let mut circles = Vec::new();
        let mut rings = Vec::new();
        let mut polygons = Vec::new();
        let mut primitives = Vec::new();
        let mut runs = Vec::new();
        let mut boxes = Vec::new();
        let mut scale: f64 = 1.0;
        for (i, o) in obstacles.iter().enumerate() {
            let (lo, hi) = o.bounds();
            let finite = o.vertices().all(|v| v.is_finite())
                && match o {
                    Obstacle::Circle(c) => c.center.is_finite() && c.radius_nm.is_finite(),
                    _ => true,
                };
            if !finite {
                invalid.get_or_insert(UnreachableReason::NonFiniteObstacle { index: i });
                continue;
            }
            scale = scale
                .max(lo.x.abs())
                .max(lo.y.abs())
                .max(hi.x.abs())
                .max(hi.y.abs());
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
                    boxes.push(BoxEntry {
                        envelope: AABB::from_corners([lo.x, lo.y], [hi.x, hi.y]),
                        id: polygons.len() as u32,
                    });
                    polygons.push((i, p.clone()));
                    push_ring(&mut rings, &mut circles, p.vertices().iter().copied());
                    // A hole's water is inside its ring: walked clockwise, the water is on
                    // the right as it is outside the outer ring, so its water-side convex
                    // corners (the polygon's reflex corners) become nodes.
                    for h in p.holes() {
                        push_ring(&mut rings, &mut circles, h.vertices().iter().rev().copied());
                    }
                }
                Obstacle::Line(l) => {
                    let pts = l.points();
                    if pts.len() != 1 {
                        runs.push(Run {
                            start: primitives.len(),
                            len: pts.len() - 1,
                            closed: false,
                        });
                    }
                    primitives_of(i, o, &mut primitives);
                    // A zero-width ring, out along the line and back: its ends are spikes
                    // that turn by π, and each bend is a convex corner on one of the passes.
                    let back = pts.iter().rev().skip(1).take(pts.len().saturating_sub(2));
                    push_ring(&mut rings, &mut circles, pts.iter().chain(back).copied());
                }
            }
        }
        Guide {
            clearance: clearance_nm,
            check: check_clearance(clearance_nm),
            invalid,
            circles,
            rings,
            polygons,
            polygon_tree: RTree::bulk_load(boxes),
            primitive_tree: RTree::bulk_load(primitives.clone()),
            primitives,
            runs,
            scale,
            topology: OnceLock::new(),
            levels: std::array::from_fn(|_| OnceLock::new()),
        }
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
            let cl = self.clearance_at(p);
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
            let lv = self.levels[level].get_or_init(|| Level::build(self, level));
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
    /// finer graph), and the caller asks [`Guide::path`].
    ///
    /// A search of a long open corridor otherwise looks down each node's wedge to the
    /// far end: 115 000 instructions per expansion on a 300 Nm route past 3 000 circles.
    pub fn path_within_length(&self, start: Vec2, goal: Vec2, bound_nm: f64) -> Option<Vec<Vec2>> {
        if self.invalid.is_some() || !start.is_finite() || !goal.is_finite() {
            return None;
        }
        if self.clearance_at(start) < self.check || self.clearance_at(goal) < self.check {
            return None;
        }
        if self.segment_clear(start, goal) {
            return Some(vec![start, goal]);
        }
        let lv = self.levels[0].get_or_init(|| Level::build(self, 0));
        let points = self.search(lv, start, goal, bound_nm, &mut GuideStats::default())?;
        let points = self.smooth(points);
        (crate::geometry::polyline_length_nm(&points) <= bound_nm).then_some(points)
    }

    /// Clearance of point `p` from the nearest obstacle, Nm (0 inside).
    fn clearance_at(&self, p: Vec2) -> f64 {
        if self.inside_polygon(p) {
            return 0.0;
        }
        self.primitive_tree
            .nearest_neighbor(&[p.x, p.y])
            .map_or(f64::INFINITY, |q| q.nearest(p).clearance_nm)
    }

    fn inside_polygon(&self, p: Vec2) -> bool {
        self.polygon_tree
            .locate_in_envelope_intersecting(&AABB::from_point([p.x, p.y]))
            .any(|b| {
                let (i, poly) = &self.polygons[b.id as usize];
                crate::index::polygon_contains(
                    &self.primitive_tree,
                    *i,
                    poly,
                    b.envelope.upper()[0],
                    p,
                )
            })
    }

    /// True when no obstacle is within `distance` of point `p` (nor contains it).
    fn point_clear(&self, p: Vec2, distance: f64) -> bool {
        self.primitive_tree
            .locate_within_distance([p.x, p.y], distance * distance)
            .next()
            .is_none()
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
        };
        self.primitive_tree
            .locate_with_selection_function(sel)
            .next()
            .is_none()
    }

    fn topology(&self) -> &Topology {
        self.topology
            .get_or_init(|| Topology::new(&self.primitives, &self.runs, self.check, self.scale))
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
        let depth = |p: Vec2| 2.0 * (self.check + level.max_excess - self.clearance_at(p)).max(0.0);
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
