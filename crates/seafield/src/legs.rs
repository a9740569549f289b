//! Legs: a planned trajectory simplified to a few waypoints for a chart or an ECDIS, and the
//! check of any route's legs against the obstacles.
//!
//! The planner's trajectory has a point every time step. A route to sail by has a waypoint
//! only where the course changes materially. [`simplify`] keeps the trajectory's start and
//! end and as few of its points in between as it can, such that **every leg is checked**:
//! a leg that skips trajectory points is only taken when its whole length, as it is sailed
//! ([`LegGeometry`]), keeps at least `required_nm + slack_nm` from every obstacle, so a leg
//! never cuts a corner the trajectory went round. A leg between two consecutive trajectory
//! points is the trajectory's own step and is always allowed (the planner checked it); its
//! clearance is measured and returned all the same.
//!
//! # How legs are sailed
//! In the plane ([`LegGeometry::Plane`]) a leg is the straight segment. In a geographic
//! frame ([`LegGeometry::Loxodrome`]) it is the **rhumb line** (loxodrome, constant course
//! true, what RTZ's `geometryType="Loxodrome"` and most charting programs draw) between the
//! two waypoints' latitudes and longitudes on the WGS84 ellipsoid, projected into the
//! frame's plane at points at most [`LOXODROME_SAMPLE_NM`] apart and checked chord by chord.
//! The projected rhumb line bends by well under 1e-3 per Nm within the frame's reach, so a
//! chord of 0.05 Nm is within about 3e-7 Nm of the curve it stands for. The lengths to keep
//! are the planned ones ([`crate::Frame::for_planning`]): a leg that keeps them in the plane
//! keeps the written safety distance on the Earth.
//!
//! # Vessels
//! Legs are for static charts: they are checked against obstacles only. Timing against
//! other vessels holds for the trajectory (each step at its time), not for the legs, which
//! are sailed at other times than the trajectory's points.
//!
//! # Units
//! Nm in the local plane; degrees for latitudes and longitudes.

use crate::frame::{Frame, wrap_lon};
use crate::geometry::{Vec2, closest_on_segment, segments_intersect};
use crate::index::{ClearanceTo, ObstacleIndex};
use crate::obstacle::Obstacle;

/// The longest chord a rhumb line is cut into for checking, Nm (about 93 m).
pub const LOXODROME_SAMPLE_NM: f64 = 0.05;

/// The most chords one leg is cut into; a longer leg gets longer chords.
pub const MAX_LEG_SAMPLES: usize = 200_000;

/// The default margin a leg that skips trajectory points keeps beyond the safety distance,
/// Nm (18.5 m): room for rounding the waypoints' latitudes and longitudes in a file.
pub const DEFAULT_SLACK_NM: f64 = 0.01;

/// How a leg between two waypoints is sailed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LegGeometry {
    /// The straight segment in the local plane.
    Plane,
    /// The rhumb line on the WGS84 ellipsoid between the waypoints' latitudes and
    /// longitudes in this frame.
    Loxodrome(Frame),
}

/// The first eccentricity squared of WGS84.
const WGS84_E2: f64 = 0.006_694_379_990_141_317;

/// The isometric latitude ψ of `lat_deg` on WGS84 (Mercator's northing on the unit
/// sphere), radians.
fn isometric(lat_deg: f64) -> f64 {
    let e = WGS84_E2.sqrt();
    let phi = lat_deg.to_radians();
    phi.tan().asinh() - e * (e * phi.sin()).atanh()
}

/// The latitude of isometric latitude `psi`, degrees (fixed-point iteration; e² is small,
/// so each step gains about two digits).
fn from_isometric(psi: f64) -> f64 {
    let e = WGS84_E2.sqrt();
    let mut phi = psi.sinh().atan();
    for _ in 0..30 {
        let next = (psi + e * (e * phi.sin()).atanh()).sinh().atan();
        if (next - phi).abs() < 1e-15 {
            phi = next;
            break;
        }
        phi = next;
    }
    phi.to_degrees()
}

/// The point at fraction `t` (0 to 1) of the rhumb line from `a` to `b` on WGS84, both
/// `(lat, lon)`: linear in longitude (the shorter way round) and in isometric latitude, so
/// on the rhumb line; `t` is not exactly the fraction of its length. A rhumb line with an
/// end at a pole is a meridian.
///
/// # Units
/// Degrees; the longitude out is in `[-180, 180)`.
pub fn loxodrome_point(a: (f64, f64), b: (f64, f64), t: f64) -> (f64, f64) {
    if t <= 0.0 {
        return (a.0, wrap_lon(a.1));
    }
    if t >= 1.0 {
        return (b.0, wrap_lon(b.1));
    }
    let mut dlon = (b.1 - a.1).rem_euclid(360.0);
    if dlon > 180.0 {
        dlon -= 360.0;
    }
    let lon = wrap_lon(a.1 + t * dlon);
    if a.0.abs() >= 90.0 || b.0.abs() >= 90.0 {
        return (a.0 + t * (b.0 - a.0), lon);
    }
    let psi = isometric(a.0) + t * (isometric(b.0) - isometric(a.0));
    (from_isometric(psi), lon)
}

/// The leg from `a` to `b` as a polyline in the local plane: `[a, b]` in the plane; in a
/// frame, the rhumb line between their latitudes and longitudes, cut at most
/// [`LOXODROME_SAMPLE_NM`] apart (at most [`MAX_LEG_SAMPLES`] chords), from exactly `a` to
/// exactly `b`.
///
/// # Units
/// Nm.
pub fn leg_path(a: Vec2, b: Vec2, geometry: LegGeometry) -> Vec<Vec2> {
    match geometry {
        LegGeometry::Plane => vec![a, b],
        LegGeometry::Loxodrome(frame) => {
            let (ga, gb) = (frame.to_geo(a), frame.to_geo(b));
            // The planar length is within the scale error of the rhumb line's, and the
            // rhumb line is at most a few per cent longer than the geodesic over a leg.
            let len = a.distance(b) * 1.1;
            let n = ((len / LOXODROME_SAMPLE_NM).ceil() as usize).clamp(1, MAX_LEG_SAMPLES);
            let mut out = Vec::with_capacity(n + 1);
            out.push(a);
            for k in 1..n {
                let (lat, lon) = loxodrome_point(ga, gb, k as f64 / n as f64);
                out.push(frame.to_local(lat, lon));
            }
            out.push(b);
            out
        }
    }
}

/// The closest approach of a polyline to any obstacle: the smallest clearance over its
/// chords and the obstacle; `None` without obstacles or points.
///
/// # Units
/// Nm.
pub fn path_clearance(path: &[Vec2], index: &ObstacleIndex) -> Option<ClearanceTo> {
    let mut best: Option<ClearanceTo> = match path {
        [] => return None,
        [p] => return index.nearest(*p),
        _ => None,
    };
    for w in path.windows(2) {
        let bound = best.map_or(f64::INFINITY, |b| b.clearance_nm);
        let c = if bound.is_finite() {
            index.segment_nearest_below(w[0], w[1], bound)
        } else {
            index.segment_nearest(w[0], w[1])
        };
        if let Some(c) = c {
            if best.is_none_or(|b| c.clearance_nm < b.clearance_nm) {
                best = Some(c);
            }
        }
    }
    best
}

/// True when every chord of `path` keeps at least `bound_nm` from every obstacle.
pub fn path_keeps(path: &[Vec2], index: &ObstacleIndex, bound_nm: f64) -> bool {
    match path {
        [] => true,
        [p] => index.nearest(*p).is_none_or(|c| c.clearance_nm >= bound_nm),
        _ => path
            .windows(2)
            .all(|w| index.segment_nearest_below(w[0], w[1], bound_nm).is_none()),
    }
}

/// How close a leg comes to one obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// Index of the obstacle.
    pub obstacle: usize,
    /// The smallest distance between the leg and the obstacle (0 when it touches or
    /// enters it), Nm.
    pub clearance_nm: f64,
    /// The leg's point that comes closest, in the local plane, Nm.
    pub point: Vec2,
}

/// The point of segment `a`–`b` closest to `obstacle` and its clearance (0 and a point
/// inside or on the boundary when the segment touches or enters it).
///
/// # Units
/// Nm.
pub fn segment_approach(a: Vec2, b: Vec2, obstacle: &Obstacle) -> (Vec2, f64) {
    match obstacle {
        Obstacle::Circle(c) => {
            let q = closest_on_segment(c.center, a, b);
            (q, (q.distance(c.center) - c.radius_nm).max(0.0))
        }
        Obstacle::Polygon(poly) => {
            if poly.contains(a) {
                return (a, 0.0);
            }
            if poly.contains(b) {
                return (b, 0.0);
            }
            edges_approach(a, b, poly.edges())
        }
        Obstacle::Line(line) => edges_approach(a, b, line.segments()),
    }
}

/// The point of segment `a`–`b` closest to any of `edges`, and the distance (0 where it
/// crosses one).
fn edges_approach(a: Vec2, b: Vec2, edges: impl Iterator<Item = (Vec2, Vec2)>) -> (Vec2, f64) {
    let mut best = (a, f64::INFINITY);
    let mut consider = |p: Vec2, d: f64| {
        if d < best.1 {
            best = (p, d);
        }
    };
    for (p, q) in edges {
        if segments_intersect(a, b, p, q) {
            consider(crossing(a, b, p, q), 0.0);
            continue;
        }
        consider(a, a.distance(closest_on_segment(a, p, q)));
        consider(b, b.distance(closest_on_segment(b, p, q)));
        let pa = closest_on_segment(p, a, b);
        consider(pa, pa.distance(p));
        let qa = closest_on_segment(q, a, b);
        consider(qa, qa.distance(q));
    }
    best
}

/// The point where segment `a`–`b` meets segment `p`–`q` (known to share a point): the
/// lines' intersection, or for overlapping collinear segments the first of `a`, `b`, `p`,
/// `q` that lies on both.
fn crossing(a: Vec2, b: Vec2, p: Vec2, q: Vec2) -> Vec2 {
    let r = b - a;
    let s = q - p;
    let den = r.cross(s);
    if den != 0.0 {
        let t = ((p - a).cross(s) / den).clamp(0.0, 1.0);
        return a + r * t;
    }
    [a, b, p, q]
        .into_iter()
        .min_by(|x, y| {
            let dx =
                x.distance(closest_on_segment(*x, p, q)) + x.distance(closest_on_segment(*x, a, b));
            let dy =
                y.distance(closest_on_segment(*y, p, q)) + y.distance(closest_on_segment(*y, a, b));
            dx.total_cmp(&dy)
        })
        .unwrap_or(a)
}

/// Every obstacle that a polyline comes closer to than `below_nm`, each once with its
/// closest approach, in the order of the obstacles.
///
/// # Units
/// Nm.
pub fn path_approaches(
    path: &[Vec2],
    index: &ObstacleIndex,
    obstacles: &[Obstacle],
    below_nm: f64,
) -> Vec<Approach> {
    let mut found: Vec<Option<Approach>> = vec![None; obstacles.len()];
    let chords: Vec<(Vec2, Vec2)> = match path {
        [] => vec![],
        [p] => vec![(*p, *p)],
        _ => path.windows(2).map(|w| (w[0], w[1])).collect(),
    };
    for (a, b) in chords {
        // The index tells cheaply whether anything is near; only then every obstacle is
        // measured against the chord.
        if index.segment_nearest_below(a, b, below_nm).is_none() {
            continue;
        }
        for (i, o) in obstacles.iter().enumerate() {
            if o.segment_clearance_nm(a, b) >= below_nm {
                continue;
            }
            let (point, clearance_nm) = segment_approach(a, b, o);
            if found[i].is_none_or(|f| clearance_nm < f.clearance_nm) {
                found[i] = Some(Approach {
                    obstacle: i,
                    clearance_nm,
                    point,
                });
            }
        }
    }
    found.into_iter().flatten().collect()
}

/// How [`simplify`] works.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegsOptions {
    /// The distance every leg must keep from every obstacle (in a frame: the planned
    /// safety distance, [`crate::FramedScenario::planned`]), Nm.
    pub required_nm: f64,
    /// The margin beyond `required_nm` that a leg skipping trajectory points keeps, Nm
    /// ([`DEFAULT_SLACK_NM`]).
    pub slack_nm: f64,
    /// How legs are sailed.
    pub geometry: LegGeometry,
}

/// A trajectory simplified to legs.
#[derive(Clone, Debug, PartialEq)]
pub struct Legs {
    /// Indices into the trajectory of the waypoints, increasing, from 0 to the last point
    /// (one index for a trajectory of one point, none for an empty one).
    pub waypoints: Vec<usize>,
    /// The waypoints' positions, Nm.
    pub positions: Vec<Vec2>,
    /// For each leg (from waypoint k to k + 1) its closest approach to an obstacle as
    /// sailed; `None` without obstacles.
    pub clearances: Vec<Option<ClearanceTo>>,
}

impl Legs {
    /// The number of legs (waypoints minus one).
    pub fn len(&self) -> usize {
        self.waypoints.len().saturating_sub(1)
    }

    /// True when there is no leg.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The sum of the legs' planar lengths, Nm.
    pub fn length_nm(&self) -> f64 {
        self.positions.windows(2).map(|w| w[0].distance(w[1])).sum()
    }
}

/// Simplifies trajectory `points` to legs that keep the distance, as described in the
/// module's documentation.
///
/// A Douglas–Peucker split: the leg from the first point to the last is tried; when it
/// does not keep `required_nm + slack_nm` it is split at the point farthest from it, and
/// each half tried the same way, down to single steps, which are always taken. Then each
/// waypoint is dropped where the leg joining its neighbours keeps the distance too. Every
/// leg returned was checked as sailed: one that skips points keeps at least
/// `required_nm + slack_nm`; one that does not is a step of the trajectory. So the legs'
/// least clearance is at least the smaller of the trajectory's own (as sailed) and
/// `required_nm + slack_nm`.
///
/// # Units
/// Nm.
pub fn simplify(points: &[Vec2], index: &ObstacleIndex, options: &LegsOptions) -> Legs {
    let n = points.len();
    if n < 2 {
        return Legs {
            waypoints: (0..n).collect(),
            positions: points.to_vec(),
            clearances: vec![],
        };
    }
    let bound = options.required_nm + options.slack_nm.max(0.0);
    let keeps = |i: usize, j: usize| {
        j == i + 1
            || path_keeps(
                &leg_path(points[i], points[j], options.geometry),
                index,
                bound,
            )
    };
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0usize, n - 1)];
    while let Some((i, j)) = stack.pop() {
        if keeps(i, j) {
            continue;
        }
        let (a, b) = (points[i], points[j]);
        let far = (i + 1..j)
            .max_by(|&p, &q| {
                let dp = closest_on_segment(points[p], a, b).distance(points[p]);
                let dq = closest_on_segment(points[q], a, b).distance(points[q]);
                dp.total_cmp(&dq)
            })
            .unwrap_or(i + 1);
        keep[far] = true;
        stack.push((far, j));
        stack.push((i, far));
    }
    let mut waypoints: Vec<usize> = (0..n).filter(|&k| keep[k]).collect();
    // Drop a waypoint whose neighbours can be joined directly.
    let mut k = 1;
    while k + 1 < waypoints.len() {
        if keeps(waypoints[k - 1], waypoints[k + 1]) {
            waypoints.remove(k);
        } else {
            k += 1;
        }
    }
    let positions: Vec<Vec2> = waypoints.iter().map(|&k| points[k]).collect();
    let clearances = positions
        .windows(2)
        .map(|w| path_clearance(&leg_path(w[0], w[1], options.geometry), index))
        .collect();
    Legs {
        waypoints,
        positions,
        clearances,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::obstacle::{Circle, Polygon};

    #[test]
    fn a_loxodrome_keeps_its_course() {
        // A rhumb line's course is the same all along: the azimuth between successive
        // close points does not change.
        use geographiclib_rs::{Geodesic, InverseGeodesic};
        let g = Geodesic::wgs84();
        let (a, b) = ((60.0, 4.0), (60.3, 5.2));
        let mut courses = Vec::new();
        for k in 0..10 {
            let p = loxodrome_point(a, b, k as f64 / 10.0);
            let q = loxodrome_point(a, b, (k as f64 + 1e-4) / 10.0);
            let (_s, az1, _az2, _a): (f64, f64, f64, f64) = g.inverse(p.0, p.1, q.0, q.1);
            courses.push(az1);
        }
        for c in &courses {
            assert!((c - courses[0]).abs() < 1e-3, "{courses:?}");
        }
        assert_eq!(loxodrome_point(a, b, 0.0), a);
        let end = loxodrome_point(a, b, 1.0);
        assert!((end.0 - b.0).abs() < 1e-12 && (end.1 - b.1).abs() < 1e-12);
        // Across the antimeridian the shorter way round.
        let m = loxodrome_point((0.0, 179.0), (0.0, -179.0), 0.5);
        assert!((m.1.abs() - 180.0).abs() < 1e-9, "{m:?}");
        // Along a parallel.
        let m = loxodrome_point((45.0, 0.0), (45.0, 2.0), 0.5);
        assert!((m.0 - 45.0).abs() < 1e-12 && (m.1 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_straight_route_is_one_leg_and_a_corner_is_kept() {
        let index = ObstacleIndex::new(&[]);
        let pts: Vec<Vec2> = (0..50)
            .map(|k| Vec2::new(0.0, f64::from(k) * 0.1))
            .collect();
        let options = LegsOptions {
            required_nm: 1.0,
            slack_nm: DEFAULT_SLACK_NM,
            geometry: LegGeometry::Plane,
        };
        let legs = simplify(&pts, &index, &options);
        assert_eq!(legs.waypoints, vec![0, 49]);
        assert_eq!(legs.clearances, vec![None]);
        // A square island at the inside of an L-shaped route: the corner must stay.
        let island = vec![Obstacle::Polygon(Polygon::new(vec![
            Vec2::new(1.5, 0.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(4.0, 3.5),
            Vec2::new(1.5, 3.5),
        ]))];
        let index = ObstacleIndex::new(&island);
        let mut pts: Vec<Vec2> = (0..=50)
            .map(|k| Vec2::new(0.0, f64::from(k) * 0.1))
            .collect();
        pts.extend((1..=50).map(|k| Vec2::new(f64::from(k) * 0.1, 5.0)));
        let legs = simplify(&pts, &index, &options);
        assert!(legs.len() >= 2, "{:?}", legs.waypoints);
        for c in &legs.clearances {
            assert!(c.unwrap().clearance_nm >= 1.0, "{c:?}");
        }
    }

    #[test]
    fn the_closest_point_is_on_the_leg() {
        let c = Obstacle::Circle(Circle {
            center: Vec2::new(1.0, 1.0),
            radius_nm: 0.5,
        });
        let (p, d) = segment_approach(Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), &c);
        assert!((p.x - 1.0).abs() < 1e-12 && p.y == 0.0 && (d - 0.5).abs() < 1e-12);
        let sq = Obstacle::Polygon(Polygon::new(vec![
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 2.0),
        ]));
        let (p, d) = segment_approach(Vec2::new(-1.0, 0.0), Vec2::new(3.0, 0.0), &sq);
        assert!((d - 1.0).abs() < 1e-12 && (0.0..=1.0).contains(&p.x) && p.y == 0.0);
        let (p, d) = segment_approach(Vec2::new(0.5, 0.0), Vec2::new(0.5, 3.0), &sq);
        assert_eq!(d, 0.0);
        assert!((p.y - 1.0).abs() < 1e-12, "{p:?}");
    }
}
