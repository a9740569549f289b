//! Witness routes: an explicit route, built by design, that proves a scenario feasible for
//! the ship as it is (step length, turn-rate limit, initial course), where the grid cannot.
//!
//! A design is a [`Path`] of straight [`Piece::Line`]s and circular [`Piece::Arc`]s, joined
//! with a continuous tangent where the ship is turn-limited. [`walk`] discretises it the way
//! a ship sails: from the ship's position, the next point of the path at a distance of
//! exactly one step (V·dt) is aimed at, and the ship moves one step along that course; so
//! rounding never accumulates. [`check`] then proves the result, knowing nothing of how it
//! was built nor of the planner: every step is V·dt long, turns at most rate·dt/60 from the
//! course before it (the first from the ship's initial course), every segment keeps at
//! least the safety distance from every circle and polygon edge (its own point–segment and
//! segment–segment distances), and the last point is within the goal radius of the goal.

use std::f64::consts::TAU;

use crate::geometry::{Vec2, closest_on_segment};
use crate::model::Scenario;
use crate::obstacle::Obstacle;
use crate::units::{course_to_unit, distance_nm, turn_deg, unit_to_course_deg};

/// A piece of a designed route.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Piece {
    /// The segment from `a` to `b`.
    Line { a: Vec2, b: Vec2 },
    /// The arc of the circle (`center`, `radius`) from the angle `from` (radians, counter-
    /// clockwise from +x) through the signed angle `sweep` (positive: counter-clockwise).
    Arc {
        center: Vec2,
        radius: f64,
        from: f64,
        sweep: f64,
    },
}

/// Roots a little outside a piece's parameter range still count (joints round).
const JOINT: f64 = 1e-12;

impl Piece {
    fn at(&self, t: f64) -> Vec2 {
        match *self {
            Piece::Line { a, b } => a + (b - a) * t,
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => {
                let phi = from + sweep * t;
                center + Vec2::new(phi.cos(), phi.sin()) * radius
            }
        }
    }

    /// The smallest parameter `t` in (`lo`, 1] whose point is exactly `d` from `p`.
    fn first_at_distance(&self, p: Vec2, d: f64, lo: f64) -> Option<f64> {
        let ok = |t: f64| t > lo && t <= 1.0 + JOINT;
        let mut best: Option<f64> = None;
        let mut take = |t: f64| {
            if ok(t) && best.is_none_or(|b| t < b) {
                best = Some(t);
            }
        };
        match *self {
            Piece::Line { a, b } => {
                let ab = b - a;
                let qa = ab.norm_2();
                if qa <= 0.0 {
                    return None;
                }
                let qb = (a - p).dot(ab);
                let qc = (a - p).norm_2() - d * d;
                let disc = qb * qb - qa * qc;
                if disc < 0.0 {
                    return None;
                }
                let sq = disc.sqrt();
                take((-qb - sq) / qa);
                take((-qb + sq) / qa);
            }
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => {
                if radius <= 0.0 || sweep == 0.0 {
                    return None;
                }
                let w = center - p;
                let dist = w.norm();
                if dist <= 0.0 {
                    return None;
                }
                let k = (d * d - w.norm_2() - radius * radius) / (2.0 * radius) / dist;
                if !(-1.0..=1.0).contains(&k) {
                    return None;
                }
                let beta = w.y.atan2(w.x);
                let half = k.acos();
                let sign = sweep.signum();
                for phi in [beta + half, beta - half] {
                    let u = ((phi - from) * sign).rem_euclid(TAU);
                    take(u / sweep.abs());
                    take((u - TAU) / sweep.abs());
                }
            }
        }
        best
    }

    /// Distance from `p` to the piece.
    pub(super) fn distance(&self, p: Vec2) -> f64 {
        match *self {
            Piece::Line { a, b } => seg_point(p, a, b),
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => {
                let w = p - center;
                let u = ((w.y.atan2(w.x) - from) * sweep.signum()).rem_euclid(TAU);
                if u <= sweep.abs() {
                    (w.norm() - radius).abs()
                } else {
                    p.distance(self.at(0.0)).min(p.distance(self.at(1.0)))
                }
            }
        }
    }

    /// The piece with every point mapped by `map`, which turns by `angle` radians
    /// counter-clockwise and scales by `scale`.
    pub(super) fn mapped(&self, map: impl Fn(Vec2) -> Vec2, angle: f64, scale: f64) -> Piece {
        match *self {
            Piece::Line { a, b } => Piece::Line {
                a: map(a),
                b: map(b),
            },
            Piece::Arc {
                center,
                radius,
                from,
                sweep,
            } => Piece::Arc {
                center: map(center),
                radius: radius * scale,
                from: from + angle,
                sweep,
            },
        }
    }
}

/// A designed route: pieces from the start to the goal.
pub(super) type Path = Vec<Piece>;

/// Distance from `p` to the path.
pub(super) fn path_distance(path: &[Piece], p: Vec2) -> f64 {
    path.iter()
        .map(|q| q.distance(p))
        .fold(f64::INFINITY, f64::min)
}

/// The polyline `points` with each interior corner rounded by an arc of radius `radius`
/// (0: sharp corners). `None` when a corner turns by more than 170° or two roundings do not
/// fit on the leg between them.
pub(super) fn filleted(points: &[Vec2], radius: f64) -> Option<Path> {
    let n = points.len();
    if n < 2 {
        return None;
    }
    // For each interior corner: the tangent length and the arc.
    let mut cut = vec![0.0; n];
    let mut arcs: Vec<Option<Piece>> = vec![None; n];
    for i in 1..n - 1 {
        let d_in = (points[i] - points[i - 1]).normalized()?;
        let d_out = (points[i + 1] - points[i]).normalized()?;
        let alpha = d_in.cross(d_out).atan2(d_in.dot(d_out));
        if alpha.abs() > 170f64.to_radians() {
            return None;
        }
        if radius <= 0.0 || alpha.abs() < 1e-12 {
            continue;
        }
        let tangent = radius * (alpha.abs() / 2.0).tan();
        cut[i] = tangent;
        let entry = points[i] - d_in * tangent;
        let side = alpha.signum();
        let center = entry + d_in.perp() * (side * radius);
        let r = entry - center;
        arcs[i] = Some(Piece::Arc {
            center,
            radius,
            from: r.y.atan2(r.x),
            sweep: alpha,
        });
    }
    let mut path = Vec::with_capacity(2 * n);
    for i in 0..n - 1 {
        let len = points[i].distance(points[i + 1]);
        if cut[i] + cut[i + 1] > len {
            return None;
        }
        let dir = (points[i + 1] - points[i]) * (1.0 / len);
        let a = points[i] + dir * cut[i];
        let b = points[i + 1] - dir * cut[i + 1];
        if cut[i] > 0.0 {
            let Some(arc) = arcs[i] else { unreachable!() };
            path.push(arc);
        }
        if a != b {
            path.push(Piece::Line { a, b });
        }
    }
    Some(path)
}

/// The route a ship sailing `path` from `start` takes: steps of exactly `step`, each aimed
/// at the next point of the path that far away, until within `goal_radius` of `goal`.
/// `None` when the path ends first, or after `max_steps`.
pub(super) fn walk(
    path: &[Piece],
    start: Vec2,
    step: f64,
    goal: Vec2,
    goal_radius: f64,
    max_steps: usize,
) -> Option<Vec<Vec2>> {
    let mut points = vec![start];
    let mut p = start;
    let (mut piece, mut t) = (0, -JOINT);
    while p.distance(goal) > goal_radius {
        if points.len() > max_steps {
            return None;
        }
        let (j, tt) = (piece..path.len()).find_map(|j| {
            let lo = if j == piece { t } else { -JOINT };
            path[j].first_at_distance(p, step, lo).map(|tt| (j, tt))
        })?;
        (piece, t) = (j, tt);
        let course = unit_to_course_deg(path[j].at(tt.clamp(0.0, 1.0)) - p);
        p += course_to_unit(course) * step;
        points.push(p);
    }
    Some(points)
}

// ---------------------------------------------------------------------------------------
// The proof.

/// Distance from `p` to the segment `a`–`b`.
fn seg_point(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_2();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

/// Distance between the segments `a`–`b` and `c`–`d`: 0 when they cross properly,
/// else the smallest of the four endpoint distances (a touching or collinear overlap puts
/// an endpoint on the other segment).
fn seg_seg(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> f64 {
    let o1 = (b - a).cross(c - a);
    let o2 = (b - a).cross(d - a);
    let o3 = (d - c).cross(a - c);
    let o4 = (d - c).cross(b - c);
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return 0.0;
    }
    seg_point(a, c, d)
        .min(seg_point(b, c, d))
        .min(seg_point(c, a, b))
        .min(seg_point(d, a, b))
}

/// A primitive of an obstacle: a circle or a polygon edge.
#[derive(Clone, Copy)]
enum Prim {
    Circle(Vec2, f64),
    Edge(Vec2, Vec2),
}

impl Prim {
    /// The point of the primitive nearest `p`, by the formulas of
    /// [`Obstacle::clearance_nm`], and the radius to take off the distance to it.
    fn nearest(&self, p: Vec2) -> (Vec2, f64) {
        match *self {
            Prim::Circle(c, r) => (c, r),
            Prim::Edge(a, b) => (closest_on_segment(p, a, b), 0.0),
        }
    }

    /// Smallest distance from the segment `a`–`b` to the primitive.
    fn segment_clearance(&self, a: Vec2, b: Vec2) -> f64 {
        match *self {
            Prim::Circle(c, r) => seg_point(c, a, b) - r,
            Prim::Edge(p, q) => seg_seg(a, b, p, q),
        }
    }

    fn bounds(&self) -> (Vec2, Vec2) {
        match *self {
            Prim::Circle(c, r) => (c - Vec2::new(r, r), c + Vec2::new(r, r)),
            Prim::Edge(a, b) => (
                Vec2::new(a.x.min(b.x), a.y.min(b.y)),
                Vec2::new(a.x.max(b.x), a.y.max(b.y)),
            ),
        }
    }
}

/// Buckets of primitives on a uniform grid, each primitive in every bucket its bounds grown
/// by `grow` touch.
struct Buckets {
    lo: Vec2,
    cell: f64,
    nx: usize,
    ny: usize,
    items: Vec<Vec<usize>>,
}

impl Buckets {
    fn new(prims: &[Prim], lo: Vec2, hi: Vec2, cell: f64, grow: f64) -> Buckets {
        let nx = (((hi.x - lo.x) / cell).ceil() as usize).max(1);
        let ny = (((hi.y - lo.y) / cell).ceil() as usize).max(1);
        let mut b = Buckets {
            lo,
            cell,
            nx,
            ny,
            items: vec![Vec::new(); nx * ny],
        };
        for (k, p) in prims.iter().enumerate() {
            let (pl, ph) = p.bounds();
            let g = Vec2::new(grow, grow);
            let ((i0, j0), (i1, j1)) = (b.cell_of(pl - g), b.cell_of(ph + g));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    b.items[j * nx + i].push(k);
                }
            }
        }
        b
    }

    fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let i = ((p.x - self.lo.x) / self.cell)
            .floor()
            .clamp(0.0, self.nx as f64 - 1.0);
        let j = ((p.y - self.lo.y) / self.cell)
            .floor()
            .clamp(0.0, self.ny as f64 - 1.0);
        (i as usize, j as usize)
    }

    /// The primitives in the buckets the box `lo`–`hi` touches, each once.
    fn near(&self, lo: Vec2, hi: Vec2, seen: &mut [u32], mark: u32, out: &mut Vec<usize>) {
        out.clear();
        let ((i0, j0), (i1, j1)) = (self.cell_of(lo), self.cell_of(hi));
        for j in j0..=j1 {
            for i in i0..=i1 {
                for &k in &self.items[j * self.nx + i] {
                    if seen[k] != mark {
                        seen[k] = mark;
                        out.push(k);
                    }
                }
            }
        }
    }
}

/// Proves that `route` is a safe route of `scenario`'s ship, or says why it is not: it
/// starts at the ship's position; every step is V·dt long (to 1e-9 of it); with a turn-rate
/// limit, every step's course is within rate·dt/60 of the one before (the first of the
/// ship's initial course); every segment keeps at least the safety distance from every
/// obstacle; and the last point is within the goal radius of the goal.
///
/// The first segment may start exactly on the safety boundary: a primitive (circle or
/// polygon edge) the computed segment distance puts below the safety distance still passes
/// if the start's own clearance to it (the formula of [`Obstacle::clearance_nm`]) is at
/// least the safety distance and the step leaves it (the step's direction has a positive
/// component away from its nearest point): the distance to a convex set is convex along a
/// line, so it then only grows along the step. The route cannot enter a polygon without
/// crossing an edge, and it starts outside every obstacle.
pub fn check(scenario: &Scenario, route: &[Vec2]) -> Result<(), WitnessFault> {
    let ship = &scenario.ship;
    let cfg = &scenario.planner;
    let safety = cfg.safety_distance_nm;
    let step = distance_nm(ship.speed_kn, cfg.time_step_s);
    let max_turn_deg = ship
        .max_turn_rate_deg_per_min
        .map(|r| r * cfg.time_step_s / 60.0)
        .filter(|&d| d < 180.0);
    let (Some(&first), Some(&last)) = (route.first(), route.last()) else {
        return Err(WitnessFault::Empty);
    };
    if first != ship.position {
        return Err(WitnessFault::StartsOffShip { at: first });
    }
    if last.distance(scenario.goal.position) > scenario.goal.radius_nm {
        return Err(WitnessFault::EndsOffGoal { at: last });
    }
    for (i, o) in scenario.obstacles.iter().enumerate() {
        let c = o.clearance_nm(first);
        if c.is_nan() || c < safety {
            return Err(WitnessFault::StartTooClose {
                obstacle: i,
                clearance_nm: c,
            });
        }
    }
    let mut course = ship.course_deg;
    for (k, w) in route.windows(2).enumerate() {
        let d = w[1] - w[0];
        let off = (d.norm() - step).abs();
        if off.is_nan() || off > 1e-9 * step {
            return Err(WitnessFault::StepLength {
                step: k,
                length_nm: d.norm(),
                expected_nm: step,
            });
        }
        let c = unit_to_course_deg(d);
        if let Some(max) = max_turn_deg {
            let turn = turn_deg(course, c);
            if turn.is_nan() || turn.abs() > max {
                return Err(WitnessFault::TurnTooSharp {
                    step: k,
                    turn_deg: turn,
                    max_deg: max,
                });
            }
        }
        course = c;
    }

    // Every primitive, bucketed.
    let mut prims = Vec::new();
    for o in &scenario.obstacles {
        match o {
            Obstacle::Circle(c) => prims.push(Prim::Circle(c.center, c.radius_nm)),
            Obstacle::Polygon(p) => prims.extend(p.edges().map(|(a, b)| Prim::Edge(a, b))),
            Obstacle::Line(l) => match l.points() {
                [only] => prims.push(Prim::Circle(*only, 0.0)),
                _ => prims.extend(l.segments().map(|(a, b)| Prim::Edge(a, b))),
            },
        }
    }
    let (mut lo, mut hi) = (first, first);
    for p in route {
        lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let extent = (hi.x - lo.x).max(hi.y - lo.y);
    let cell = (4.0 * step).max(safety).max(extent / 512.0);
    let margin = Vec2::new(safety + step, safety + step);
    let buckets = Buckets::new(&prims, lo - margin, hi + margin, cell, safety);
    let mut seen = vec![u32::MAX; prims.len()];
    let mut near = Vec::new();
    let s = Vec2::new(safety, safety);
    for (k, w) in route.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let bl = Vec2::new(a.x.min(b.x), a.y.min(b.y)) - s;
        let bh = Vec2::new(a.x.max(b.x), a.y.max(b.y)) + s;
        buckets.near(bl, bh, &mut seen, k as u32, &mut near);
        for &i in &near {
            let prim = prims[i];
            let c = prim.segment_clearance(a, b);
            if c >= safety {
                continue;
            }
            if k == 0 {
                let (q, r) = prim.nearest(a);
                let own = (a - q).norm() - r;
                if own >= safety && (b - a).dot(a - q) > 0.0 {
                    continue;
                }
            }
            return Err(WitnessFault::TooClose {
                step: k,
                clearance_nm: c,
                safety_nm: safety,
            });
        }
    }
    Ok(())
}

/// Why a route is not a witness: the first thing [`check_witness`](super::check_witness) found wrong with it.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum WitnessFault {
    /// The route has no point.
    #[error("the route is empty")]
    Empty,
    /// The first point is not the ship's position.
    #[error("the route starts at ({}, {}), not at the ship", at.x, at.y)]
    StartsOffShip {
        /// The route's first point.
        at: Vec2,
    },
    /// The last point is outside the goal radius.
    #[error("the route ends at ({}, {}), outside the goal radius", at.x, at.y)]
    EndsOffGoal {
        /// The route's last point.
        at: Vec2,
    },
    /// The start is closer than the safety distance to an obstacle.
    #[error("the start is {clearance_nm} Nm from obstacles[{obstacle}]")]
    StartTooClose {
        /// Index of the obstacle in the scenario.
        obstacle: usize,
        /// The start's clearance from it, Nm.
        clearance_nm: f64,
    },
    /// A step is not V·dt long.
    #[error("step {step} is {length_nm} Nm, not {expected_nm}")]
    StepLength {
        /// Index of the step (0 is the first).
        step: usize,
        /// Its length, Nm.
        length_nm: f64,
        /// V·dt, Nm.
        expected_nm: f64,
    },
    /// A step turns more than the ship's turn-rate limit allows in one time step.
    #[error("step {step} turns {turn_deg}°, more than {max_deg}°")]
    TurnTooSharp {
        /// Index of the step.
        step: usize,
        /// Its course change, degrees (positive clockwise).
        turn_deg: f64,
        /// The most the ship can turn in one time step, degrees.
        max_deg: f64,
    },
    /// A step comes closer than the safety distance to an obstacle.
    #[error("step {step} comes {clearance_nm} Nm from an obstacle, closer than {safety_nm}")]
    TooClose {
        /// Index of the step.
        step: usize,
        /// The step's least clearance, Nm.
        clearance_nm: f64,
        /// The safety distance, Nm.
        safety_nm: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walking_a_filleted_path_keeps_the_step_and_the_turn() {
        let pts = [
            Vec2::ZERO,
            Vec2::new(5.0, 0.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(10.0, 8.0),
        ];
        let radius = 0.8;
        let path = filleted(&pts, radius).unwrap();
        let step = 0.1;
        let route = walk(&path, Vec2::ZERO, step, pts[3], 0.2, 10_000).unwrap();
        let max_turn = 2.0 * (step / (2.0 * radius)).asin().to_degrees();
        let mut course = 90.0;
        for w in route.windows(2) {
            assert!(((w[1] - w[0]).norm() - step).abs() < 1e-12);
            let c = unit_to_course_deg(w[1] - w[0]);
            assert!(turn_deg(course, c).abs() <= max_turn + 1e-9, "{course} {c}");
            course = c;
            assert!(path_distance(&path, w[1]) < 0.01);
        }
        assert!(route.last().unwrap().distance(pts[3]) <= 0.2);
    }

    #[test]
    fn sharp_corners_and_arcs_from_the_start() {
        let path = filleted(&[Vec2::ZERO, Vec2::new(0.0, 3.0), Vec2::new(3.0, 3.0)], 0.0).unwrap();
        assert_eq!(path.len(), 2);
        let route = walk(&path, Vec2::ZERO, 0.25, Vec2::new(3.0, 3.0), 0.2, 100).unwrap();
        assert!(route.iter().all(|p| path_distance(&path, *p) < 0.25));
        let arc = Piece::Arc {
            center: Vec2::new(0.0, 1.0),
            radius: 1.0,
            from: -std::f64::consts::FRAC_PI_2,
            sweep: std::f64::consts::PI,
        };
        let route = walk(&[arc], Vec2::ZERO, 0.1, Vec2::new(0.0, 2.0), 0.05, 100).unwrap();
        for p in &route {
            assert!((p.distance(Vec2::new(0.0, 1.0)) - 1.0).abs() < 0.01);
        }
    }
}
